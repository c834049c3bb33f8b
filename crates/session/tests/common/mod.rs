//! What the session tests share: driving a session frame by frame as the page does.

use carausius_session::{Command, Session};

/// One page frame of elapsed time, s.
pub const FRAME: f64 = 1.0 / 60.0;

/// Plays `session` frame by frame until simulated time `until`, giving each command when its
/// time has come.
pub fn play(session: &mut Session, script: &[(f64, Command)], until: f64) {
    let mut next = 0;
    while session.sim().t < until {
        while next < script.len() && script[next].0 <= session.sim().t {
            session.apply(script[next].1.clone());
            next += 1;
        }
        session.advance(FRAME);
    }
}

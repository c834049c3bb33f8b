//! The page's state as the page's tests and the console read it (`carausius_state`,
//! `carausius_classroom`): plain values, serialised by the page.

use serde::Serialize;

use super::Page;
use crate::Session;

/// The walk, and the page's own figures (only the document has them: the page fills them in).
#[derive(Default, Serialize)]
pub struct State {
    pub t: f64,
    pub playing: bool,
    pub metrics: Option<carausius_sim::GaitMetrics>,
    pub held: Vec<&'static str>,
    pub fingerprint: Option<String>,
    pub link: String,
    pub explained: Option<String>,
    pub shown_t: f64,
    pub scrubbing: bool,
    pub history: (f64, f64),
    pub history_bytes: usize,
    pub renderer: Option<String>,
    pub first_insect_frame_ms: Option<f64>,
    pub frame_ms_p95: f64,
    pub frames: usize,
    /// 3D frames drawn (a frame that would draw the same is skipped).
    pub frames_drawn: u64,
    /// Mean main-thread ms per frame: simulating, drawing in 3D, plotting.
    pub frame_mean_ms: [f64; 3],
    /// In the last 3D frame: rule arrows drawn, and support polygon edges.
    pub rule_arrows: usize,
    pub support_edges: usize,
}

/// One insect of the classroom.
#[derive(Serialize)]
pub struct Insect {
    pub t: f64,
    pub link: String,
    /// The digest of its whole run kept.
    pub digest: String,
    pub gait: Option<String>,
    pub ipsilateral_overlaps: Option<usize>,
    pub text: String,
}

impl Insect {
    fn of(s: &Session) -> Insect {
        Insect {
            t: s.sim().t,
            link: s.link(),
            digest: format!("{:016x}", s.history().since(0.0).digest()),
            gait: s.metrics().map(|m| m.gait.clone()),
            ipsilateral_overlaps: s.metrics().map(|m| m.ipsilateral_overlaps),
            text: s.step_pattern_text(),
        }
    }
}

/// Compare mode, the lesson, the embed.
#[derive(Serialize)]
pub struct Classroom {
    pub a: Insect,
    pub b: Option<Insect>,
    pub side: String,
    pub lesson: Option<String>,
    /// The lesson's step, from 1.
    pub step: Option<usize>,
    pub watching: Option<bool>,
    pub embed: bool,
    pub url: String,
}

impl Page {
    /// The walk's state; the page's figures are left for the page to fill in.
    pub fn report(&self) -> State {
        let a = &self.a;
        State {
            t: a.sim().t,
            playing: a.clock().playing,
            metrics: a.metrics().cloned(),
            held: a.held().iter().map(|l| l.name()).collect(),
            fingerprint: a.fingerprint().map(|f| format!("{f:016x}")),
            link: a.link(),
            explained: self.why.clone(),
            shown_t: a.shown_time(),
            scrubbing: a.scrubbing(),
            history: a.history_range(),
            history_bytes: a.history_bytes(),
            ..State::default()
        }
    }

    pub fn classroom(&self) -> Classroom {
        let l = self.lesson.as_ref();
        Classroom {
            a: Insect::of(&self.a),
            b: self.b.as_ref().map(Insect::of),
            side: self.side.to_string(),
            lesson: l.map(|l| l.lesson.id.clone()),
            step: l.map(|l| l.step + 1),
            watching: l.map(|l| l.current().watching(self.a.sim().t)),
            embed: self.embed,
            url: self.address(),
        }
    }
}

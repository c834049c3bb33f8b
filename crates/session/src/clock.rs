//! The playback clock: how much simulated time a span of real time is worth.

use serde::Serialize;

/// Playing or paused, and at which rate. Two sessions on one clock walk in step.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Clock {
    pub playing: bool,
    /// Simulated seconds per real second (see [`carausius_sim::controls::RATE`]).
    pub rate: f64,
}

impl Default for Clock {
    fn default() -> Self {
        Clock {
            playing: true,
            rate: carausius_sim::controls::RATE.default,
        }
    }
}

impl Clock {
    /// At most this much simulated time per animation frame, s: a slow machine or a hidden tab
    /// falls behind real time instead of freezing the page.
    pub const MAX_PER_FRAME: f64 = 0.25;

    /// Simulated seconds for `real_seconds` of elapsed real time.
    pub fn simulated(&self, real_seconds: f64) -> f64 {
        if self.playing && real_seconds.is_finite() {
            (real_seconds.max(0.0) * self.rate).min(Self::MAX_PER_FRAME)
        } else {
            0.0
        }
    }
}

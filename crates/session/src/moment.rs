//! A preset's key moment played: the walk goes at the user's rate up to the moment the caption
//! names ([`KeyMoment`]), slowed to [`SLOW`] through it, and pauses at its end with a line
//! saying what to look at and that play goes on. The event is then in the step pattern's window
//! (and marked on the timeline). Any change to the experiment, a press of play, a scrub back
//! through the history, or a jump past the moment (a fast-forward) ends it, and the user's rate
//! comes back.

use carausius_sim::presets::KeyMoment;

use crate::Session;

/// The playback rate through a key moment, simulated seconds per real second.
pub const SLOW: f64 = 0.25;

/// Where the walk is with respect to its key moment.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Not there yet: playing at the user's rate.
    Before,
    /// In it: playing slowed.
    Slowed,
    /// At its end: paused until the user presses play.
    Paused,
}

/// A key moment being played.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Playing {
    pub moment: KeyMoment,
    pub stage: Stage,
    /// The user's playback rate, given back after the moment.
    rate: f64,
}

impl Playing {
    pub fn new(moment: KeyMoment) -> Playing {
        Playing {
            moment,
            stage: Stage::Before,
            rate: 1.0,
        }
    }
}

impl Session {
    /// The key moment being played, if any.
    pub fn moment(&self) -> Option<&Playing> {
        self.moment.as_ref()
    }

    /// The line under the caption about the key moment: what comes and when, that it plays
    /// slowed, or (paused at its end) what to look at and that play goes on.
    pub fn moment_note(&self) -> Option<String> {
        let p = self.moment.as_ref()?;
        let m = &p.moment;
        Some(match p.stage {
            Stage::Before => format!(
                "At {:.1} s: {}, played at {SLOW}× and paused at {:.1} s.",
                m.from, m.what, m.to
            ),
            Stage::Slowed => format!("Slowed to {SLOW}× through {}.", m.what),
            Stage::Paused => format!("Paused at {:.1} s. {} Press play to go on.", m.to, m.look),
        })
    }

    /// Simulates the clock's worth of `real_seconds` with the key moment in view:
    /// enters it slowed, stops at its end and pauses there.
    pub(crate) fn play_moment(&mut self, real_seconds: f64) {
        let Some(mut p) = self.moment else {
            let s = self.clock.simulated(real_seconds);
            return self.run_for(s);
        };
        let dt = self.sim().settings().dt;
        let t = self.sim().t;
        let m = p.moment;
        if p.stage != Stage::Paused && t > m.to + 0.5 * dt {
            // Jumped past it: it is gone.
            return self.end_moment_then(real_seconds);
        }
        if p.stage == Stage::Paused && self.clock.playing {
            return self.end_moment_then(real_seconds);
        }
        if p.stage == Stage::Before && t >= m.from - 0.5 * dt {
            p.stage = Stage::Slowed;
            p.rate = self.clock.rate;
            self.clock.rate = SLOW;
            self.revision += 1;
        }
        let s = self.clock.simulated(real_seconds);
        match p.stage {
            Stage::Before if t + s >= m.from => self.run_to(m.from),
            Stage::Slowed if t + s >= m.to - 0.5 * dt => {
                self.run_to(m.to);
                p.stage = Stage::Paused;
                self.clock.playing = false;
                if self.clock.rate == SLOW {
                    self.clock.rate = p.rate;
                }
                self.revision += 1;
            }
            Stage::Paused => {}
            _ => self.run_for(s),
        }
        self.moment = Some(p);
    }

    fn end_moment_then(&mut self, real_seconds: f64) {
        self.end_moment();
        let s = self.clock.simulated(real_seconds);
        self.run_for(s);
    }

    /// Ends the key moment, giving back the user's rate if it was slowed.
    pub(crate) fn end_moment(&mut self) {
        if let Some(p) = self.moment.take() {
            if p.stage == Stage::Slowed && self.clock.rate == SLOW {
                self.clock.rate = p.rate;
            }
            self.revision += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Command, WINDOW};
    use carausius_plot::history::MarkKind;
    use carausius_sim::presets::{self, KEY_MOMENT_SPAN};
    use carausius_sim::{EventKind, LegId};

    const FRAME: f64 = 1.0 / 60.0;

    /// Opens `id` and plays it frame by frame until it pauses at its moment; returns the real
    /// seconds it took.
    fn play_into(s: &mut Session, id: &str) -> f64 {
        s.apply(Command::ApplyPreset { id: id.into() });
        let mut real = 0.0;
        while s.clock().playing {
            s.advance(FRAME);
            real += FRAME;
            assert!(real < 120.0, "{id}: no pause");
        }
        real
    }

    #[test]
    fn each_key_moment_is_played_slowed_and_paused_at_its_end() {
        for p in presets::PRESETS {
            let Some(m) = p.moment else { continue };
            let mut s = Session::new();
            s.apply(Command::SetRate { rate: 2.0 });
            s.apply(Command::ApplyPreset { id: p.id.into() });
            assert!(s.moment_note().unwrap().contains(m.what), "{}", p.id);
            let mut slowed = 0.0;
            let mut real = 0.0;
            while s.clock().playing {
                let t = s.sim().t;
                s.advance(FRAME);
                real += FRAME;
                if s.moment().unwrap().stage == Stage::Slowed {
                    assert_eq!(s.clock().rate, SLOW);
                    assert!(s.sim().t >= m.from - 1e-9, "{}", p.id);
                    assert!(s.sim().t - t <= SLOW * FRAME + 1e-3, "{}", p.id);
                    slowed += FRAME;
                }
                assert!(real < 120.0, "{}: no pause", p.id);
            }
            // Paused at the end, the user's rate back, the note says what to look at.
            assert!((s.sim().t - m.to).abs() < 1e-6, "{}: {}", p.id, s.sim().t);
            assert_eq!(s.clock().rate, 2.0);
            assert!(slowed >= (m.to - m.from) / SLOW - 0.1, "{}: {slowed}", p.id);
            let note = s.moment_note().unwrap();
            assert!(note.contains(m.look) && note.ends_with("Press play to go on."));
            // The whole moment is in the step pattern's window.
            assert!(s.window_samples()[0].t <= m.from + 1e-9);
            assert!(m.to - m.from <= KEY_MOMENT_SPAN && KEY_MOMENT_SPAN < WINDOW);
            // Play goes on at the user's rate, and the moment is over.
            s.apply(Command::Play);
            let t = s.sim().t;
            s.advance(0.1);
            assert!(s.moment().is_none() && s.moment_note().is_none());
            assert!((s.sim().t - t - 0.2).abs() < 2e-3, "{}", s.sim().t - t);
        }
    }

    #[test]
    fn a_change_a_jump_or_another_preset_ends_the_moment_and_gives_the_rate_back() {
        let mut s = Session::new();
        s.apply(Command::ApplyPreset { id: "fig4b".into() });
        s.advance(FRAME);
        assert_eq!(s.moment().unwrap().stage, Stage::Slowed);
        s.apply(Command::SetSpeed { speed: 50.0 });
        assert!(s.moment().is_none());
        assert_eq!(s.clock().rate, 1.0);

        s.apply(Command::ApplyPreset { id: "fig4a".into() });
        s.fast_forward(9.0);
        s.advance(FRAME);
        assert!(s.moment().is_none() && s.clock().playing && s.clock().rate == 1.0);

        // Opened while paused (at another moment's end), a preset with a moment plays into it.
        s.apply(Command::Pause);
        s.apply(Command::ApplyPreset { id: "fig4b".into() });
        assert!(s.clock().playing);
        s.advance(FRAME);
        s.apply(Command::ApplyPreset { id: "fig3a".into() });
        assert!(s.moment().is_none());
        assert_eq!(s.clock().rate, 1.0);
    }

    /// A leg asked to be held while it swings is held when it touches down, in its power
    /// stroke as in Fig. 4a, and the link replays the hold where it was made.
    #[test]
    fn a_swinging_leg_is_held_when_it_touches_down() {
        let mut s = Session::new();
        s.fast_forward(3.0);
        while s.sim().legs[LegId::R2.index()].contact {
            s.run_for(0.001);
        }
        let asked = s.sim().t;
        s.apply(Command::Hold {
            leg: LegId::R2,
            duration: 0.5,
        });
        assert!(
            s.status().contains("will be held when it touches down"),
            "{}",
            s.status()
        );
        assert!(s.sim().scenario().timeline.is_empty());
        s.fast_forward(0.4);
        let hold = s.sim().scenario().timeline[0];
        assert!(
            hold.t > asked && hold.t < asked + 0.3,
            "{} after {asked}",
            hold.t
        );
        assert!(s.status().starts_with("R2 held for 0.5 s"));
        // Held in stance: on the ground through the hold.
        let during: Vec<_> = s
            .history()
            .samples
            .iter()
            .filter(|x| x.t > hold.t + 0.02 && x.t <= s.sim().t)
            .collect();
        assert!(!during.is_empty() && during.iter().all(|x| x.legs[LegId::R2.index()].contact));
        // The link replays it.
        let mut again = Session::from_link(&s.link());
        again.run_to(s.sim().t);
        assert_eq!(again.history().digest(), s.history().digest());
    }

    /// Reduced motion: paused, and the status line says why, until Play.
    #[test]
    fn reduced_motion_pauses_and_says_why() {
        let mut s = Session::new();
        s.apply(Command::ReducedMotion);
        assert!(!s.clock().playing);
        assert_eq!(s.status(), crate::REDUCED_MOTION);
        s.apply(Command::Play);
        assert!(s.clock().playing && s.status().is_empty());
    }

    /// Every preset plays when chosen after any other, paused at that one's key moment or by
    /// hand.
    #[test]
    fn every_preset_plays_after_any_other() {
        for first in presets::PRESETS {
            for next in presets::PRESETS {
                let mut s = Session::new();
                s.apply(Command::ApplyPreset {
                    id: first.id.into(),
                });
                match first.moment {
                    Some(m) => s.run_to(m.to),
                    None => s.apply(Command::Pause),
                }
                s.apply(Command::Pause);
                s.apply(Command::ApplyPreset { id: next.id.into() });
                assert!(s.clock().playing, "{} after {}", next.id, first.id);
                let t = s.sim().t;
                s.advance(FRAME);
                assert!(s.sim().t > t, "{} after {}: walks", next.id, first.id);
            }
        }
    }

    #[test]
    fn in_compare_mode_b_keeps_to_the_clock_of_a_key_moment() {
        let mut a = Session::new();
        a.apply(Command::ApplyPreset { id: "fig5".into() });
        let mut b = crate::compare::begin(&mut a);
        a.apply(Command::ApplyPreset { id: "fig5".into() });
        crate::compare::follow_clock(&a, &mut b);
        let mut frames = 0;
        while a.clock().playing {
            crate::compare::advance(&mut a, &mut b, FRAME);
            assert_eq!(a.sim().t, b.sim().t);
            frames += 1;
            assert!(frames < 10_000);
        }
        assert!(!b.clock().playing);
        assert_eq!(a.clock().rate, b.clock().rate);
    }

    #[test]
    fn at_the_pause_the_event_the_caption_names_is_on_screen() {
        // fig4a: R2's row flat through the hold, in the window, while the others stepped.
        let mut s = Session::new();
        play_into(&mut s, "fig4a");
        let r2 = |x: &carausius_sim::Sample| x.legs[LegId::R2.index()].pos[0];
        let held: Vec<_> = s
            .window_samples()
            .iter()
            .filter(|x| x.t > 6.45 && x.t < 6.92)
            .collect();
        assert!(held.len() > 40);
        assert!(held.iter().all(|x| (r2(x) - r2(held[0])).abs() < 1e-9));
        let stepped = |from: f64, to: f64, leg: LegId| {
            s.window_events()
                .iter()
                .any(|e| e.leg == leg && e.kind == EventKind::LiftOff && e.t > from && e.t < to)
        };
        assert!(stepped(6.45, 6.92, LegId::L2), "the others walk on");
        assert!(
            stepped(6.93, 7.6, LegId::R2),
            "R2 steps again after release"
        );
        // The moment is marked on the timeline, from its start to its end.
        let key: Vec<f64> = s
            .marks()
            .iter()
            .filter(|m| m.kind == MarkKind::KeyMoment)
            .map(|m| m.t)
            .collect();
        assert_eq!(key, [6.0, 7.6]);
        assert!(
            s.timeline_svg()
                .contains(r#"data-kind="key moment" data-t="6.000""#)
        );

        // fig4b: every leg's first steps are in the window.
        let mut s = Session::new();
        play_into(&mut s, "fig4b");
        assert!(s.window_samples()[0].t < 0.02);
        for leg in LegId::ALL {
            let lifts = s
                .window_events()
                .iter()
                .filter(|e| e.leg == leg && e.kind == EventKind::LiftOff)
                .count();
            assert!(lifts >= 5, "{leg}: {lifts}");
        }

        // fig5: every leg's touchdown on the box and the body's rise, in the window.
        let mut s = Session::new();
        play_into(&mut s, "fig5");
        let t0 = s.window_samples()[0].t;
        let on_box: Vec<_> = s
            .marks()
            .into_iter()
            .filter(|m| m.kind == MarkKind::TerrainContact && m.t >= t0)
            .filter_map(|m| m.leg)
            .collect();
        for leg in LegId::ALL {
            assert!(on_box.contains(&leg), "{leg} on the box: {on_box:?}");
        }
        let z: Vec<f64> = s.window_samples().iter().map(|x| x.body_z).collect();
        let rise = z.iter().cloned().fold(f64::MIN, f64::max) - z[0];
        assert!((1.5..3.5).contains(&rise), "the body rises {rise} mm");
    }
}

//! What the session shows to explain the walk: why a lift-off or touchdown on the step pattern
//! happened, the stability margin of the window, and the timeline of the whole history with
//! its marks. Pure functions of the session's state, so that the page and the tests ask the
//! same.

use carausius_plot::explain::{Why, why};
use carausius_plot::history::{Mark, MarkKind, marks, timeline, timeline_time};
use carausius_plot::{Figure, step_pattern_at};
use carausius_sim::Change;

use crate::{HISTORY, Session, WINDOW};

/// The step pattern's size on the page, px.
pub const STEP_PATTERN: (f64, f64) = (720.0, 330.0);
/// The stability-margin trace's size on the page, px.
pub const MARGIN: (f64, f64) = (720.0, 150.0);
/// The timeline's size on the page, px.
pub const TIMELINE: (f64, f64) = (720.0, 130.0);
/// How far from a click a lift-off or touchdown may be and still be the one meant, s.
pub const CLICK_REACH: f64 = 0.15;

impl Session {
    pub(crate) fn step_pattern_figure() -> Figure {
        Figure::new(
            STEP_PATTERN.0,
            STEP_PATTERN.1,
            "Step pattern: leg-tip x, return stroke up",
        )
    }

    /// Why the lift-off or touchdown under the point (`x`, `y`) of the step pattern (its own
    /// pixels, as drawn by [`Session::step_pattern_svg`]) happened then; None where there is
    /// none within [`CLICK_REACH`].
    pub fn why_at(&self, x: f64, y: f64) -> Option<Why> {
        let (leg, t) = step_pattern_at(&self.plot_samples(), &Self::step_pattern_figure(), (x, y))?;
        why(
            self.window_events(),
            &self.settings().step,
            leg,
            t,
            CLICK_REACH,
        )
    }

    /// The stability margin of the window, red where support is lost.
    pub fn margin_svg(&self) -> String {
        carausius_plot::stability_margin(
            &self.plot_samples(),
            &Figure::new(
                MARGIN.0,
                MARGIN.1,
                "Stability margin: red where support is lost",
            ),
        )
    }

    /// The marks of the history: those the run shows by itself (holds of the settings, speed
    /// changes, terrain contacts, lost support), those of the experiment's timeline (rule
    /// changes, holds) and the start and end of the preset's key moment.
    pub fn marks(&self) -> Vec<Mark> {
        let kept = self.history();
        let mut out = marks(&kept.samples, &kept.events, self.settings());
        let t0 = kept.samples.first().map_or(0.0, |s| s.t);
        for i in self
            .scenario()
            .timeline
            .iter()
            .filter(|i| i.t >= t0 && i.t <= self.sim().t)
        {
            let (kind, leg) = match i.change {
                Change::Off { .. }
                | Change::On { .. }
                | Change::Gain { .. }
                | Change::Load { .. } => (MarkKind::RuleChange, None),
                Change::Hold { leg, .. } => (MarkKind::Hold, Some(leg)),
                Change::Speed { .. } => continue,
            };
            let mark = Mark { t: i.t, kind, leg };
            if !out.contains(&mark) {
                out.push(mark);
            }
        }
        if let Some(m) = self.preset().and_then(|p| p.moment) {
            for t in [m.from, m.to]
                .into_iter()
                .filter(|t| (t0..=self.sim().t).contains(t))
            {
                out.push(Mark {
                    t,
                    kind: MarkKind::KeyMoment,
                    leg: None,
                });
            }
        }
        carausius_sim::order::sort_by(&mut out, |a, b| a.t.total_cmp(&b.t));
        out
    }

    /// The timeline of the history kept (up to [`HISTORY`] s), the window of the live plots
    /// shaded.
    pub fn timeline_svg(&self) -> String {
        let kept = self.history().samples_since(self.sim().t - HISTORY);
        let t = self.shown_time();
        timeline(
            kept,
            &self.settings().step,
            &self.marks(),
            (t - WINDOW, t),
            &Figure::new(
                TIMELINE.0,
                TIMELINE.1,
                "History: the whole run kept, marks at its moments",
            ),
        )
    }

    /// The time under abscissa `x` of the timeline.
    pub fn timeline_time(&self, x: f64) -> Option<f64> {
        let kept = self.history().samples_since(self.sim().t - HISTORY);
        timeline_time(kept, &Figure::new(TIMELINE.0, TIMELINE.1, ""), x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Command;
    use carausius_plot::explain::Switch;
    use carausius_sim::{EventKind, LegId};

    #[test]
    fn a_click_on_the_step_pattern_explains_the_switch_under_it() {
        let mut s = Session::new();
        s.fast_forward(8.0);
        let samples = s.plot_samples();
        let fig = Session::step_pattern_figure();
        let (t0, t1) = (samples[0].t, samples.last().unwrap().t);
        let px = |t: f64| 56.0 + (t - t0) / (t1 - t0) * (fig.width - 56.0 - 16.0);
        let band = (fig.height - 28.0 - 40.0) / 6.0;
        let mut explained = 0;
        for e in s
            .window_events()
            .iter()
            .filter(|e| e.t > t0 + 0.2 && e.t < t1 - 0.2)
        {
            let sw = match e.kind {
                EventKind::LiftOff | EventKind::ExtendedLiftOff => Switch::LiftOff,
                EventKind::TouchDown => Switch::TouchDown,
                _ => continue,
            };
            let row = LegId::ALL.iter().position(|l| *l == e.leg).unwrap() as f64;
            let y = 28.0 + band * (row + 0.5);
            // A click 2 px beside it.
            let w = s.why_at(px(e.t) + 2.0, y).expect("an explanation");
            assert_eq!(w.leg, e.leg);
            // The nearest switch of that leg: this one, unless another is nearer the click.
            if (w.switch, w.t) == (sw, e.t) {
                explained += 1;
            }
        }
        assert!(explained > 20, "{explained}");
        assert!(s.why_at(5.0, 5.0).is_none());
    }

    #[test]
    fn the_timeline_marks_holds_and_rule_changes_made_live() {
        let mut s = Session::new();
        s.fast_forward(3.0);
        s.apply(Command::Hold {
            leg: LegId::R2,
            duration: 0.5,
        });
        s.fast_forward(2.0);
        s.apply(Command::SetRule { path: 0, on: false });
        s.fast_forward(2.0);
        let m = s.marks();
        let hold = m.iter().find(|m| m.kind == MarkKind::Hold).unwrap();
        assert_eq!(hold.leg, Some(LegId::R2));
        assert!((hold.t - 3.0).abs() < 0.02);
        let rule = m.iter().find(|m| m.kind == MarkKind::RuleChange).unwrap();
        assert!((rule.t - 5.0).abs() < 0.02);
        let svg = s.timeline_svg();
        assert!(svg.contains(r#"data-kind="hold""#) && svg.contains(r#"data-kind="rule change""#));
        assert!(s.margin_svg().starts_with("<svg"));
        assert_eq!(s.timeline_time(-1.0), Some(0.0));
    }
}

//! What the session shows to explain the walk: why a lift-off or touchdown on the step pattern
//! happened, the stability margin of the window, and the timeline of the whole history with
//! its marks. Pure functions of the session's state, so that the page and the tests ask the
//! same.

use carausius_plot::explain::{Why, why};
use carausius_plot::history::{Mark, MarkKind, marks, timeline, timeline_time};
use carausius_plot::{Figure, step_pattern_switch_at};
use carausius_sim::Change;

/// The key of the 3D view's rule arrows (see `carausius_plot::arrow_key`).
pub use carausius_plot::arrow_key;

use crate::{HISTORY, Session};

/// The step pattern's size on the page, px.
/// Wide and low, so that at 12 px text it fits under the 3D view on a laptop's first screen
/// (about a third of its height, see the page's style sheet).
pub const STEP_PATTERN: (f64, f64) = (720.0, 250.0);
/// The step pattern's size in compare mode, px: lower, so that A's and B's, one above the
/// other, both fit the first screen of a laptop at 12 px text.
pub const STEP_PATTERN_COMPARED: (f64, f64) = (720.0, 176.0);
/// The stability-margin trace's size on the page, px.
pub const MARGIN: (f64, f64) = (720.0, 150.0);
/// The timeline's size on the page, px.
pub const TIMELINE: (f64, f64) = (720.0, 130.0);
/// How far from a click a drawn lift-off or touchdown may be and still be the one meant, CSS
/// pixels on screen (whatever the plot's size there).
pub const CLICK_REACH: f64 = 10.0;

/// The point of a plot `size` units wide and high, drawn into a box on screen (`left`, `top`,
/// `width`, `height`, CSS pixels) as SVG fits its view box by default (`xMidYMid meet`: scaled
/// to fit, centred), that a click at (`cx`, `cy`) falls on; and the plot's units per CSS pixel.
pub fn plot_point(
    (left, top, width, height): (f64, f64, f64, f64),
    size: (f64, f64),
    (cx, cy): (f64, f64),
) -> ((f64, f64), f64) {
    let scale = (width / size.0).min(height / size.1);
    if !(scale.is_finite() && scale > 0.0) {
        return ((f64::NAN, f64::NAN), 1.0);
    }
    let (dx, dy) = (
        (width - size.0 * scale) / 2.0,
        (height - size.1 * scale) / 2.0,
    );
    (
        ((cx - left - dx) / scale, (cy - top - dy) / scale),
        1.0 / scale,
    )
}

/// A figure's time axis over the window that starts with `samples`, `span` seconds long at
/// least.
trait OverWindow {
    fn over_window(self, samples: &[carausius_sim::Sample], span: f64) -> Self;
}

impl OverWindow for Figure {
    fn over_window(self, samples: &[carausius_sim::Sample], span: f64) -> Self {
        let t0 = samples.first().map_or(0.0, |s| s.t);
        let t1 = samples.last().map_or(0.0, |s| s.t).max(t0 + span);
        self.over(t0, t1)
    }
}

impl Session {
    /// Marks this session as one of two compared (or no longer): its step pattern is drawn at
    /// [`STEP_PATTERN_COMPARED`].
    pub fn set_compared(&mut self, on: bool) {
        self.compared = on;
    }

    /// The step pattern's size, px: [`STEP_PATTERN`], or [`STEP_PATTERN_COMPARED`] in compare
    /// mode.
    pub fn step_pattern_size(&self) -> (f64, f64) {
        if self.compared {
            STEP_PATTERN_COMPARED
        } else {
            STEP_PATTERN
        }
    }

    /// The step pattern's figure for `samples` (the window's): its time axis always spans the
    /// window, so that it does not stretch while the first seconds fill it.
    pub(crate) fn step_pattern_figure(&self, samples: &[carausius_sim::Sample]) -> Figure {
        let (width, height) = self.step_pattern_size();
        Figure::new(width, height, "Step pattern: leg-tip x, return stroke up")
            .over_window(samples, self.plot_span())
    }

    /// Why the lift-off or touchdown drawn nearest the point (`x`, `y`) of the step pattern
    /// (its own units, as drawn by [`Session::step_pattern_svg`]) happened then, if one is
    /// within `reach` units; None otherwise.
    pub fn why_at(&self, x: f64, y: f64, reach: f64) -> Option<Why> {
        let samples = self.plot_samples();
        let step = &self.settings().step;
        let figure = self.step_pattern_figure(&samples);
        let drawn =
            step_pattern_switch_at(&samples, self.window_events(), step, &figure, (x, y), reach)?;
        let dt = self.settings().dt;
        let w = why(
            self.window_events(),
            step,
            dt,
            drawn.leg,
            drawn.t - 0.005,
            0.006,
        )?;
        (w.switch == drawn.switch).then_some(w)
    }

    /// [`Session::why_at`] for a click at (`cx`, `cy`) on a step pattern drawn into the box
    /// `bbox` on screen (CSS pixels, see [`plot_point`]), within [`CLICK_REACH`] pixels.
    pub fn why_at_click(&self, bbox: (f64, f64, f64, f64), cx: f64, cy: f64) -> Option<Why> {
        let ((x, y), units) = plot_point(bbox, self.step_pattern_size(), (cx, cy));
        self.why_at(x, y, CLICK_REACH * units)
    }

    /// The stability margin of the window, red where support is lost.
    pub fn margin_svg(&self) -> String {
        self.margins_svg(None)
    }

    /// [`Session::margin_svg`], and in compare mode insect `b`'s on the same axes (dashed,
    /// each named at its end).
    pub fn margins_svg(&self, b: Option<&Session>) -> String {
        let a = self.plot_samples();
        let figure = Figure::new(
            MARGIN.0,
            MARGIN.1,
            match b {
                None => "Stability margin: red where support is lost",
                Some(_) => "Stability margin of A and B (dashed): red where support is lost",
            },
        )
        .over_window(&a, self.plot_span());
        match b {
            None => carausius_plot::stability_margin(&a, &figure),
            Some(b) => {
                let b = b.plot_samples();
                carausius_plot::stability_margins(&[("A", &a), ("B", &b)], &figure)
            }
        }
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
                Change::Speed { .. } | Change::Turn { .. } => continue,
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
            (t - self.plot_span(), t),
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
    use crate::{Command, WINDOW};
    use carausius_sim::LegId;
    use carausius_sim::coordination::PathId;

    #[test]
    fn compare_draws_both_margins_on_one_pair_of_axes() {
        let mut a = Session::new();
        let mut b = Session::new();
        b.apply(Command::SetRule {
            path: PathId::Rule1,
            on: false,
        });
        a.fast_forward(8.0);
        b.fast_forward(8.0);
        let both = a.margins_svg(Some(&b));
        assert!(both.contains(">A</text>") && both.contains(">B</text>"));
        assert!(both.contains(r#"stroke-dasharray="6 3""#));
        assert!(!a.margin_svg().contains(">B</text>"));
    }

    #[test]
    fn a_click_on_the_step_pattern_explains_the_switch_under_it() {
        let mut s = Session::new();
        s.fast_forward(8.0);
        let drawn = carausius_plot::step_pattern_switches(
            &s.plot_samples(),
            s.window_events(),
            &s.settings().step,
            &s.step_pattern_figure(&s.plot_samples()),
        );
        assert!(drawn.len() > 40, "{}", drawn.len());
        // Drawn into boxes of several shapes: the plot at its size, shrunk and centred in a
        // wider box (a height limit), and stretched to a wide screen.
        let boxes: [(f64, f64, f64, f64); 3] = [
            (0.0, 0.0, 720.0, 330.0),
            (40.0, 300.0, 1053.0, 270.0),
            (8.0, 90.0, 1400.0, 641.7),
        ];
        for bbox in boxes {
            let (w, h) = STEP_PATTERN;
            let scale = (bbox.2 / w).min(bbox.3 / h);
            let dx = (bbox.2 - w * scale) / 2.0;
            let dy = (bbox.3 - h * scale) / 2.0;
            for d in &drawn {
                let (cx, cy) = (bbox.0 + dx + d.x * scale, bbox.1 + dy + d.y * scale);
                // On it, and 4 pixels beside it.
                for (ox, oy) in [(0.0, 0.0), (-4.0, 0.0), (3.0, 2.5)] {
                    let w = s
                        .why_at_click(bbox, cx + ox, cy + oy)
                        .unwrap_or_else(|| panic!("no explanation of {d:?} at {ox} {oy}"));
                    let near = carausius_plot::step_pattern_switch_at(
                        &s.plot_samples(),
                        s.window_events(),
                        &s.settings().step,
                        &s.step_pattern_figure(&s.plot_samples()),
                        (
                            (cx + ox - bbox.0 - dx) / scale,
                            (cy + oy - bbox.1 - dy) / scale,
                        ),
                        CLICK_REACH / scale,
                    )
                    .unwrap();
                    // The switch explained is the one drawn nearest the click.
                    assert_eq!((w.leg, w.switch), (near.leg, near.switch));
                    assert!(
                        near.t - w.t >= -1e-9 && near.t - w.t <= 0.0101,
                        "{w:?} {near:?}"
                    );
                    if (ox, oy) == (0.0, 0.0) {
                        assert_eq!((near.leg, near.t), (d.leg, d.t));
                    }
                }
            }
        }
        assert!(s.why_at(5.0, 5.0, 10.0).is_none());
        assert!(s.why_at_click((0.0, 0.0, 0.0, 0.0), 5.0, 5.0).is_none());
    }

    /// The step pattern's time axis is the window's from the start: it does not stretch while
    /// the first seconds fill it, and then it moves with the walk.
    #[test]
    fn the_time_axis_spans_the_window_from_the_start() {
        let mut s = Session::new();
        for t in [0.5, 2.0, 5.0] {
            s.fast_forward(t - s.sim().t);
            let fig = s.step_pattern_figure(&s.plot_samples());
            assert_eq!(fig.time, Some((0.0, WINDOW)), "at {t} s");
        }
        s.fast_forward(10.0);
        let (t0, t1) = s.step_pattern_figure(&s.plot_samples()).time.unwrap();
        assert!((t1 - s.sim().t).abs() < 0.05 && (t1 - t0 - WINDOW).abs() < 0.05);
    }

    #[test]
    fn a_click_maps_through_the_plots_fit_on_screen() {
        // A 720 × 330 plot in a 1053 × 270 box: scaled by 270/330, centred across.
        let ((x, y), units) = plot_point(
            (100.0, 50.0, 1053.0, 270.0),
            (720.0, 330.0),
            (100.0 + 526.5, 50.0 + 135.0),
        );
        assert!((x - 360.0).abs() < 1e-9 && (y - 165.0).abs() < 1e-9);
        assert!((units - 330.0 / 270.0).abs() < 1e-12);
        let ((x, _), _) = plot_point(
            (0.0, 0.0, 1053.0, 270.0),
            (720.0, 330.0),
            ((1053.0 - 720.0 * 270.0 / 330.0) / 2.0, 0.0),
        );
        assert!(x.abs() < 1e-9);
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
        s.apply(Command::SetRule {
            path: PathId::Rule1,
            on: false,
        });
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

//! # carausius-plot: SVG figures of a run
//!
//! Pure functions from samples of a trace to SVG strings, in the style of the paper's figures:
//! - [`step_pattern`]: leg-tip x against time, one trace per leg, the return stroke upward
//!   (Müller-Wilm et al. 1992, Figs. 3 and 4);
//! - [`podogram`]: stance as black bars, one row per leg;
//! - [`tarsus_path`]: the tarsus path of one leg in side view (Fig. 2b; over terrain, Fig. 5);
//! - [`joint_angles`]: α, β, γ of one leg against time (Fig. 6);
//! - [`stability_margin`]: the static stability margin against time, red where negative;
//! - [`history::timeline`]: the whole run at a glance, with the window shown and marks at
//!   holds, rule and speed changes, terrain contacts and lost support;
//! - [`explain::why`]: not a figure but the question behind one: why a leg lifted off or
//!   touched down when it did.
//!
//! They take a slice of samples, so the same functions draw a whole trace in the CLI and a
//! scrolling window in the page.

pub mod explain;
pub mod history;
pub mod svg;

use carausius_sim::step_generator::StepParams;
use carausius_sim::{EventKind, LegId, Sample, StepEvent, Terrain};

use carausius_sim::coordination::{ACTING_SHIFT, PathId};
use explain::Switch;
use svg::{LEG_COLOURS, MARGINS, RULE_COLOURS, Scale, Svg};

/// Size and title of a figure.
#[derive(Clone, Debug)]
pub struct Figure {
    pub width: f64,
    pub height: f64,
    pub title: String,
    /// The time axis of a plot against time, s; the samples' own span if None.
    pub time: Option<(f64, f64)>,
}

impl Figure {
    pub fn new(width: f64, height: f64, title: impl Into<String>) -> Self {
        Figure {
            width,
            height,
            title: title.into(),
            time: None,
        }
    }

    /// This figure with its time axis from `t0` to `t1` s, whatever the samples cover.
    pub fn over(self, t0: f64, t1: f64) -> Self {
        Figure {
            time: Some((t0, t1)),
            ..self
        }
    }
}

fn time_scale(samples: &[Sample], fig: &Figure) -> Scale {
    let t0 = samples.first().map_or(0.0, |s| s.t);
    let t1 = samples.last().map_or(1.0, |s| s.t);
    let span = fig.time.unwrap_or((t0, t1));
    Scale::new(span, (MARGINS.left, fig.width - MARGINS.right))
}

fn heading(svg: &mut Svg, fig: &Figure) {
    svg.text(MARGINS.left, 18.0, "start", 13.0, &fig.title);
}

/// Row order, top to bottom, as in the paper's step patterns: left legs front to back, then
/// right legs.
pub(crate) const ROWS: [LegId; 6] = LegId::ALL;

/// The step pattern (Figs. 3, 4): for each leg the tarsus x in the body frame against time,
/// scaled within its own band from its plan's thPEP − L/3 to thAEP + L/3, so that the return
/// stroke is an upward deflection and the power stroke a downward one.
///
/// Each band also shows the leg's two thresholds over time, as its neighbours shift them: thAEP
/// dotted and thPEP dashed, in grey. The power stroke ends where the trace meets the thPEP line,
/// the return stroke where it meets the thAEP line, so a threshold that jumps when a neighbour
/// lifts off or touches down shows the coordination at work. Where a rule path moves a
/// threshold by more than `coordination::ACTING_SHIFT`, the threshold is drawn in that path's
/// colour ([`svg::RULE_COLOURS`]; the path that moves it most, if several do). A threshold
/// shifted beyond the band is drawn on its edge.
pub fn step_pattern(
    samples: &[Sample],
    events: &[StepEvent],
    step: &StepParams,
    fig: &Figure,
) -> String {
    let mut svg = Svg::new(fig.width, fig.height, &fig.title);
    heading(&mut svg, fig);
    let time = time_scale(samples, fig);
    let top = MARGINS.top;
    let band = (fig.height - MARGINS.top - MARGINS.bottom) / ROWS.len() as f64;
    for (row, leg) in ROWS.iter().enumerate() {
        let y0 = top + band * row as f64;
        let y = leg_band(step, *leg, y0, band);
        if row > 0 {
            svg.line(
                MARGINS.left,
                y0,
                fig.width - MARGINS.right,
                y0,
                r##"stroke="#ddd""##,
            );
        }
        svg.text(
            MARGINS.left - 8.0,
            y0 + 0.5 * band + 4.0,
            "end",
            12.0,
            leg.name(),
        );
        let i = leg.index();
        if samples.first().is_some_and(|s| s.legs[i].state == 0) {
            // A lost leg (`amputation`): no trace, no thresholds.
            let x = 0.5 * (MARGINS.left + fig.width - MARGINS.right);
            svg.text(x, y0 + 0.5 * band + 4.0, "middle", 12.0, "lost");
            continue;
        }
        let inside = |v: f64| v.clamp(y.d0, y.d1);
        for (k, (name, dash)) in [("thAEP", "1 2"), ("thPEP", "4 2")].into_iter().enumerate() {
            svg.polyline(
                samples
                    .iter()
                    .map(|s| (time.at(s.t), y.at(inside(s.legs[i].thresholds[k])))),
                &format!(
                    r##"stroke="#666" stroke-width="0.8" stroke-dasharray="{dash}" class="threshold" data-leg="{leg}" data-name="{name}""##
                ),
            );
        }
        // Where a rule path moves a threshold, that threshold in the colour of the path that
        // moves it most: paths 1 … 3c shift thPEP, rule 4 thAEP.
        for (path, colour) in RULE_COLOURS.iter().enumerate() {
            let (k, rivals) = if path == 6 { (0, 6..7) } else { (1, 0..6) };
            let dominant = |s: &Sample| {
                let shifts = &s.legs[i].rule_shifts;
                let mine = (shifts[path] as f64).abs();
                mine > ACTING_SHIFT
                    && rivals
                        .clone()
                        .all(|r| r == path || (shifts[r] as f64).abs() <= mine)
            };
            svg.polyline(
                samples.iter().map(|s| {
                    let v = if dominant(s) {
                        y.at(inside(s.legs[i].thresholds[k]))
                    } else {
                        f64::NAN
                    };
                    (time.at(s.t), v)
                }),
                &format!(
                    r#"stroke="{colour}" stroke-width="1.6" class="rule-shift" data-leg="{leg}" data-path="{}""#,
                    PathId::ALL[path].key()
                ),
            );
        }
        let colour = LEG_COLOURS[i];
        svg.polyline(
            samples
                .iter()
                .map(|s| (time.at(s.t), y.at(s.legs[i].pos[0]))),
            &format!(r#"stroke="{colour}" stroke-width="1.5" class="leg-trace" data-leg="{leg}""#),
        );
    }
    // Each lift-off (open) and touchdown (filled): what a click on the pattern explains.
    for d in step_pattern_switches(samples, events, step, fig) {
        let colour = LEG_COLOURS[d.leg.index()];
        let (class, fill) = match d.switch {
            Switch::LiftOff => ("lift-off", "white"),
            Switch::TouchDown => ("touch-down", colour),
        };
        svg.circle(
            d.x,
            d.y,
            2.5,
            &format!(
                r#"stroke="{colour}" stroke-width="1.2" fill="{fill}" class="switch {class}" data-leg="{}" data-t="{:.3}""#,
                d.leg, d.t
            ),
        );
    }
    // A leg its load held in stance (it reached thPEP, but the others could not yet carry the
    // body): an orange square on its trace. Support lost: a red tick over the plot.
    let band = (fig.height - MARGINS.top - MARGINS.bottom) / ROWS.len() as f64;
    let (t0, t1) = (time.d0, time.d1);
    for e in events.iter().filter(|e| e.t >= t0 && e.t <= t1) {
        match e.kind {
            EventKind::LoadHeld => {
                let row = ROWS.iter().position(|l| *l == e.leg).unwrap_or(0);
                let y = leg_band(step, e.leg, top + band * row as f64, band);
                svg.rect(
                    time.at(e.t) - 3.0,
                    y.at(e.pos.x) - 3.0,
                    6.0,
                    6.0,
                    &format!(
                        r##"fill="#f28e2b" stroke="#8a4b00" stroke-width="0.8" class="load-held" data-leg="{}" data-t="{:.3}""##,
                        e.leg, e.t
                    ),
                );
            }
            EventKind::SupportLost => svg.line(
                time.at(e.t),
                top - 6.0,
                time.at(e.t),
                fig.height - MARGINS.bottom,
                &format!(
                    r##"stroke="#d62728" stroke-width="1.5" stroke-opacity="0.7" class="support-lost" data-t="{:.3}""##,
                    e.t
                ),
            ),
            _ => {}
        }
    }
    rule_legend(&mut svg, fig.width - MARGINS.right, 18.0);
    svg.x_axis(&time, fig.height - MARGINS.bottom, "time (s)");
    svg.finish()
}

/// The key of the 3D view's arrows: each rule path's colour, as the step pattern shows them.
pub fn arrow_key() -> String {
    let mut svg = Svg::new(238.0, 20.0, "Key of the rule arrows in the 3D view");
    svg.text(0.0, 14.0, "start", 12.0, "arrows by rule");
    let mut x = 92.0;
    for (key, colour) in PathId::ALL.map(PathId::key).iter().zip(RULE_COLOURS) {
        svg.line(
            x,
            10.0,
            x + 8.0,
            10.0,
            &format!(r#"stroke="{colour}" stroke-width="3""#),
        );
        svg.text(x + 9.0, 14.0, "start", 12.0, key);
        x += 21.0;
    }
    svg.finish()
}

/// A one-line key of the rule colours, ending at `right`.
fn rule_legend(svg: &mut Svg, right: f64, y: f64) {
    let mut x = right - PathId::COUNT as f64 * 30.0 - 96.0;
    svg.text(x, y, "start", 12.0, "shifted by rule");
    x += 96.0;
    for (key, colour) in PathId::ALL.map(PathId::key).iter().zip(RULE_COLOURS) {
        svg.line(
            x,
            y - 4.0,
            x + 12.0,
            y - 4.0,
            &format!(r#"stroke="{colour}" stroke-width="3""#),
        );
        svg.text(x + 14.0, y, "start", 12.0, key);
        x += 30.0;
    }
}

/// A lift-off or touchdown as [`step_pattern`] draws it: at its event's time and tarsus x.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrawnSwitch {
    pub leg: LegId,
    pub switch: Switch,
    /// The event's time, s.
    pub t: f64,
    /// Where it is drawn, in the figure's units.
    pub x: f64,
    pub y: f64,
}

/// Every lift-off and touchdown among `events` within the time of `samples`, as a step
/// pattern drawn from them and `fig` shows it.
pub fn step_pattern_switches(
    samples: &[Sample],
    events: &[StepEvent],
    step: &StepParams,
    fig: &Figure,
) -> Vec<DrawnSwitch> {
    let time = time_scale(samples, fig);
    let band = (fig.height - MARGINS.top - MARGINS.bottom) / ROWS.len() as f64;
    let (t0, t1) = (time.d0, time.d1);
    let mut out: Vec<DrawnSwitch> = Vec::new();
    for e in events.iter().filter(|e| e.t >= t0 && e.t <= t1) {
        let switch = match e.kind {
            EventKind::LiftOff | EventKind::ExtendedLiftOff => Switch::LiftOff,
            EventKind::TouchDown => Switch::TouchDown,
            _ => continue,
        };
        // A lift-off at full extension is noted twice in its step; it is drawn once.
        if out
            .iter()
            .any(|d| d.leg == e.leg && d.switch == switch && d.t == e.t)
        {
            continue;
        }
        let row = ROWS.iter().position(|l| *l == e.leg).unwrap_or(0);
        let y = leg_band(step, e.leg, MARGINS.top + band * row as f64, band);
        out.push(DrawnSwitch {
            leg: e.leg,
            switch,
            t: e.t,
            x: time.at(e.t),
            y: y.at(e.pos.x),
        });
    }
    out
}

/// The lift-off or touchdown drawn nearest to the point (`x`, `y`) of a step pattern, if one
/// is within `reach` (the figure's units).
pub fn step_pattern_switch_at(
    samples: &[Sample],
    events: &[StepEvent],
    step: &StepParams,
    fig: &Figure,
    (x, y): (f64, f64),
    reach: f64,
) -> Option<DrawnSwitch> {
    let distance = |d: &DrawnSwitch| (d.x - x).hypot(d.y - y);
    step_pattern_switches(samples, events, step, fig)
        .into_iter()
        .filter(|d| distance(d) <= reach)
        .min_by(|a, b| distance(a).total_cmp(&distance(b)))
}

/// The vertical scale of `leg`'s band in a step pattern whose band starts at `y0` and is `band`
/// pixels high: body x from the plan's thPEP − L/3 (bottom) to thAEP + L/3 (top).
pub(crate) fn leg_band(step: &StepParams, leg: LegId, y0: f64, band: f64) -> Scale {
    let plan = step.plan(leg.segment());
    let pad = plan.length() / 3.0;
    Scale::new(
        (plan.pep - pad, plan.aep + pad),
        (y0 + band - 2.0, y0 + 2.0),
    )
}

/// The static stability margin against time (mm): the distance of the centre of mass inside
/// the support polygon of the stance legs. Where it is negative (the centre of mass outside the
/// polygon, or fewer than three legs on the ground) the trace is red; a margin of −∞ is drawn
/// at the bottom of the axes.
pub fn stability_margin(samples: &[Sample], fig: &Figure) -> String {
    stability_margins(&[("", samples)], fig)
}

/// [`stability_margin`] of several insects on one pair of axes (compare mode): the first solid,
/// the others dashed, each named by its label at its trace's end.
pub fn stability_margins(series: &[(&str, &[Sample])], fig: &Figure) -> String {
    let mut svg = Svg::new(fig.width, fig.height, &fig.title);
    heading(&mut svg, fig);
    let first = series.first().map_or(&[][..], |(_, s)| *s);
    let time = time_scale(first, fig);
    let finite = series
        .iter()
        .flat_map(|(_, s)| s.iter().map(|s| s.stability_margin))
        .filter(|m| m.is_finite());
    let (lo, hi) = finite.fold((0.0f64, 1.0f64), |(a, b), m| (a.min(m), b.max(m)));
    let pad = 0.05 * (hi - lo);
    let y = Scale::new(
        (lo - pad, hi + pad),
        (fig.height - MARGINS.bottom, MARGINS.top),
    );
    let at = |s: &Sample| {
        let m = s.stability_margin;
        (time.at(s.t), y.at(if m.is_nan() { m } else { m.max(y.d0) }))
    };
    svg.line(
        MARGINS.left,
        y.at(0.0),
        fig.width - MARGINS.right,
        y.at(0.0),
        r##"stroke="#999" stroke-dasharray="3 3""##,
    );
    for (k, (label, samples)) in series.iter().enumerate() {
        let dash = if k == 0 {
            ""
        } else {
            r#" stroke-dasharray="6 3""#
        };
        // Runs of samples on one side of zero, each drawn in its colour; a run includes the
        // first sample of the next, so that the trace is unbroken.
        let mut start = 0;
        for j in 1..=samples.len() {
            let negative = |i: usize| samples[i].stability_margin < 0.0;
            if j == samples.len() || negative(j) != negative(start) {
                let style = if negative(start) {
                    format!(r##"stroke="#d7191c" stroke-width="2" class="margin-negative"{dash}"##)
                } else {
                    format!(
                        r##"stroke="#1a9641" stroke-width="1.5" class="margin-positive"{dash}"##
                    )
                };
                svg.polyline(
                    samples[start..(j + 1).min(samples.len())].iter().map(at),
                    &style,
                );
                start = j;
            }
        }
        if let Some(last) = samples.last().filter(|_| !label.is_empty()) {
            let (px, py) = at(last);
            if py.is_finite() {
                svg.text(px + 4.0, py + 4.0, "start", 12.0, label);
            }
        }
    }
    svg.x_axis(&time, fig.height - MARGINS.bottom, "time (s)");
    svg.y_axis(&y, MARGINS.left, "stability margin (mm)");
    svg.finish()
}

/// The podogram: one row per leg, a black bar while the tarsus is on the ground.
pub fn podogram(samples: &[Sample], fig: &Figure) -> String {
    let mut svg = Svg::new(fig.width, fig.height, &fig.title);
    heading(&mut svg, fig);
    let time = time_scale(samples, fig);
    let band = (fig.height - MARGINS.top - MARGINS.bottom) / ROWS.len() as f64;
    for (row, leg) in ROWS.iter().enumerate() {
        let y0 = MARGINS.top + band * row as f64;
        svg.text(
            MARGINS.left - 8.0,
            y0 + 0.5 * band + 4.0,
            "end",
            12.0,
            leg.name(),
        );
        let mut start: Option<f64> = None;
        let close = |svg: &mut Svg, a: f64, b: f64| {
            svg.rect(
                time.at(a),
                y0 + 0.15 * band,
                time.at(b) - time.at(a),
                0.7 * band,
                r#"fill="black""#,
            );
        };
        for s in samples {
            match (s.legs[leg.index()].contact, start) {
                (true, None) => start = Some(s.t),
                (false, Some(a)) => {
                    close(&mut svg, a, s.t);
                    start = None;
                }
                _ => {}
            }
        }
        if let (Some(a), Some(last)) = (start, samples.last()) {
            close(&mut svg, a, last.t);
        }
    }
    svg.x_axis(&time, fig.height - MARGINS.bottom, "time (s)");
    svg.finish()
}

/// Which frame a tarsus path is drawn in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathFrame {
    /// Relative to the body (Fig. 2b): the step cycle as a closed loop.
    Body,
    /// In the world, with the ground profile (Fig. 5): the tarsus stepping along the ground.
    World,
}

/// The tarsus path of `leg` in side view (x against z). Lift-offs (PEP) are marked by open
/// circles, touchdowns (AEP) by filled ones; in the body frame the mean thresholds in force at
/// the switches (thPEP at the lift-offs, thAEP where the return stroke ended, from `events`)
/// are dashed lines, always inside the axes; in the world frame the ground is drawn from
/// `terrain`.
pub fn tarsus_path(
    samples: &[Sample],
    events: &[StepEvent],
    leg: LegId,
    frame: PathFrame,
    terrain: &Terrain,
    fig: &Figure,
) -> String {
    let mut svg = Svg::new(fig.width, fig.height, &fig.title);
    heading(&mut svg, fig);
    let i = leg.index();
    let point = |s: &Sample| match frame {
        PathFrame::Body => (s.legs[i].pos[0], s.legs[i].pos[2]),
        PathFrame::World => (s.legs[i].world[0], s.legs[i].world[2]),
    };
    // The thresholds in force when the leg switched, over the samples' time span.
    let span = samples.first().zip(samples.last()).map(|(a, b)| (a.t, b.t));
    let mean_threshold = |kind: EventKind| {
        let (n, sum) = events
            .iter()
            .filter(|e| e.leg == leg && e.kind == kind && e.threshold.is_finite())
            .filter(|e| span.is_some_and(|(t0, t1)| (t0..=t1).contains(&e.t)))
            .fold((0usize, 0.0), |(n, sum), e| (n + 1, sum + e.threshold));
        (n > 0).then(|| sum / n as f64)
    };
    let thresholds = match frame {
        PathFrame::Body => vec![
            (mean_threshold(EventKind::AepReached), "thAEP"),
            (mean_threshold(EventKind::LiftOff), "thPEP"),
        ],
        PathFrame::World => Vec::new(),
    };
    let (mut x0, mut x1, mut z0, mut z1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for s in samples {
        let (x, z) = point(s);
        x0 = x0.min(x);
        x1 = x1.max(x);
        z0 = z0.min(z);
        z1 = z1.max(z);
    }
    if samples.is_empty() {
        (x0, x1, z0, z1) = (0.0, 1.0, 0.0, 1.0);
    }
    for v in thresholds.iter().filter_map(|(v, _)| *v) {
        x0 = x0.min(v);
        x1 = x1.max(v);
    }
    if frame == PathFrame::World {
        z0 = z0.min(terrain_min(terrain, x0, x1));
        z1 = z1.max(0.0);
    }
    let (px, pz) = (0.05 * (x1 - x0) + 0.5, 0.1 * (z1 - z0) + 0.5);
    let x = Scale::new(
        (x0 - px, x1 + px),
        (MARGINS.left, fig.width - MARGINS.right),
    );
    let z = Scale::new(
        (z0 - pz, z1 + pz),
        (fig.height - MARGINS.bottom, MARGINS.top),
    );
    if frame == PathFrame::World {
        let n = 400;
        svg.polyline(
            (0..=n).map(|k| {
                let wx = x.d0 + (x.d1 - x.d0) * k as f64 / n as f64;
                (x.at(wx), z.at(terrain.height(wx, samples_y(samples, i))))
            }),
            r##"stroke="#8c6d31" stroke-width="2""##,
        );
    }
    for (value, name) in thresholds {
        if let Some(v) = value {
            let px = x.at(v);
            svg.line(
                px,
                z.p1,
                px,
                z.p0,
                &format!(
                    r##"stroke="#777" stroke-dasharray="4 3" class="threshold" data-name="{name}""##
                ),
            );
            svg.text(px, z.p1 + 10.0, "middle", 10.0, name);
        }
    }
    let colour = LEG_COLOURS[i];
    svg.polyline(
        samples.iter().map(|s| {
            let (a, b) = point(s);
            (x.at(a), z.at(b))
        }),
        &format!(r#"stroke="{colour}" stroke-width="1.2""#),
    );
    // A lift-off where the foot last stood, a touchdown where it first stands: both on the
    // ground, however far apart the samples are.
    for w in samples.windows(2) {
        let (a, b) = (w[0].legs[i].contact, w[1].legs[i].contact);
        if a && !b {
            let (px, pz) = point(&w[0]);
            svg.circle(
                x.at(px),
                z.at(pz),
                3.0,
                &format!(r#"fill="white" stroke="{colour}""#),
            );
        } else if !a && b {
            let (px, pz) = point(&w[1]);
            svg.circle(x.at(px), z.at(pz), 3.0, &format!(r#"fill="{colour}""#));
        }
    }
    let axis = match frame {
        PathFrame::Body => ("x, body frame (mm)", "z, body frame (mm)"),
        PathFrame::World => ("x, world (mm)", "z, world (mm)"),
    };
    svg.x_axis(&x, fig.height - MARGINS.bottom, axis.0);
    svg.y_axis(&z, MARGINS.left, axis.1);
    svg.finish()
}

fn samples_y(samples: &[Sample], leg: usize) -> f64 {
    samples.first().map_or(0.0, |s| s.legs[leg].world[1])
}

fn terrain_min(terrain: &Terrain, x0: f64, x1: f64) -> f64 {
    (0..=100)
        .map(|k| terrain.height(x0 + (x1 - x0) * k as f64 / 100.0, 0.0))
        .fold(0.0, f64::min)
}

/// The joint angles α, β, γ of `leg` against time, radians (Fig. 6).
pub fn joint_angles(samples: &[Sample], leg: LegId, fig: &Figure) -> String {
    let mut svg = Svg::new(fig.width, fig.height, &fig.title);
    heading(&mut svg, fig);
    let time = time_scale(samples, fig);
    let i = leg.index();
    let (mut lo, mut hi) = (f64::MAX, f64::MIN);
    for s in samples {
        for a in s.legs[i].angles {
            lo = lo.min(a);
            hi = hi.max(a);
        }
    }
    if samples.is_empty() {
        (lo, hi) = (-1.0, 1.0);
    }
    let pad = 0.05 * (hi - lo) + 0.05;
    let y = Scale::new(
        (lo - pad, hi + pad),
        (fig.height - MARGINS.bottom, MARGINS.top),
    );
    let colours = ["#1b9e77", "#d95f02", "#7570b3"];
    for (k, name) in ["α", "β", "γ"].iter().enumerate() {
        svg.polyline(
            samples
                .iter()
                .map(|s| (time.at(s.t), y.at(s.legs[i].angles[k]))),
            &format!(r#"stroke="{}" stroke-width="1.5""#, colours[k]),
        );
        let lx = fig.width - MARGINS.right - 90.0 + 30.0 * k as f64;
        svg.line(
            lx,
            12.0,
            lx + 12.0,
            12.0,
            &format!(r#"stroke="{}" stroke-width="2""#, colours[k]),
        );
        svg.text(lx + 15.0, 16.0, "start", 12.0, name);
    }
    svg.x_axis(&time, fig.height - MARGINS.bottom, "time (s)");
    svg.y_axis(&y, MARGINS.left, &format!("{leg} joint angle (rad)"));
    svg.finish()
}

/// One run of a speed sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepPoint {
    pub speed: f64,
    /// The value of the sweep's second axis, if any (one colour per group).
    pub group: String,
    /// Mean swing and stance durations, s.
    pub swing: f64,
    pub stance: f64,
    /// Tripod coordination strength.
    pub tcs: f64,
}

/// A measure of a sweep point, and whether its markers are filled.
type Series = (fn(&SweepPoint) -> f64, bool);

const GROUP_COLOURS: [&str; 6] = [
    "#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02",
];

/// The speed–gait relation in the style of Graham (1972): stance (filled) and swing (open)
/// duration against walking speed, and TCS against speed; one colour per group.
pub fn sweep(points: &[SweepPoint], fig: &Figure) -> String {
    let mut svg = Svg::new(fig.width, fig.height, &fig.title);
    heading(&mut svg, fig);
    let mut groups: Vec<&str> = Vec::new();
    for p in points {
        if !groups.contains(&p.group.as_str()) {
            groups.push(&p.group);
        }
    }
    let finite = |v: f64| if v.is_finite() { v } else { 0.0 };
    let (v0, v1) = points.iter().fold((f64::MAX, f64::MIN), |(a, b), p| {
        (a.min(p.speed), b.max(p.speed))
    });
    let (v0, v1) = if points.is_empty() {
        (0.0, 100.0)
    } else {
        (v0, v1)
    };
    let dmax = points
        .iter()
        .map(|p| finite(p.stance).max(finite(p.swing)))
        .fold(0.1, f64::max);
    let half = 0.5 * fig.width;
    let bottom = fig.height - MARGINS.bottom;
    let panels = [
        (
            MARGINS.left,
            half - 20.0,
            (0.0, dmax * 1.05),
            "duration (s)",
        ),
        (
            half + MARGINS.left,
            fig.width - MARGINS.right,
            (0.0, 1.0),
            "TCS",
        ),
    ];
    for (k, (x0, x1, range, label)) in panels.into_iter().enumerate() {
        let x = Scale::new((v0, v1), (x0, x1));
        let y = Scale::new(range, (bottom, MARGINS.top));
        svg.x_axis(&x, bottom, "walking speed (mm/s)");
        let cy = 0.5 * (y.p0 + y.p1);
        svg.line(x0, y.p0, x0, y.p1, r#"stroke="black""#);
        for t in y.ticks(5) {
            svg.line(x0 - 4.0, y.at(t), x0, y.at(t), r#"stroke="black""#);
            svg.text(x0 - 6.0, y.at(t) + 4.0, "end", 11.0, &svg::label(t));
        }
        svg.raw(&format!(
            r#"<text x="{:.2}" y="{cy:.2}" text-anchor="middle" font-size="12" transform="rotate(-90 {:.2} {cy:.2})">{label}</text>"#,
            x0 - 40.0,
            x0 - 40.0
        ));
        for (g, name) in groups.iter().enumerate() {
            let colour = GROUP_COLOURS[g % GROUP_COLOURS.len()];
            let mine: Vec<&SweepPoint> = points.iter().filter(|p| p.group == *name).collect();
            let series: Vec<Series> = if k == 0 {
                vec![(|p| p.stance, true), (|p| p.swing, false)]
            } else {
                vec![(|p| p.tcs, true)]
            };
            for (value, filled) in series {
                let mut sorted = mine.clone();
                carausius_sim::order::sort_by(&mut sorted, |a, b| a.speed.total_cmp(&b.speed));
                svg.polyline(
                    sorted.iter().map(|p| (x.at(p.speed), y.at(value(p)))),
                    &format!(r#"stroke="{colour}" stroke-width="1""#),
                );
                for p in &sorted {
                    let fill = if filled { colour } else { "white" };
                    svg.circle(
                        x.at(p.speed),
                        y.at(value(p)),
                        3.0,
                        &format!(r#"fill="{fill}" stroke="{colour}""#),
                    );
                }
            }
        }
    }
    svg.text(
        MARGINS.left + 10.0,
        MARGINS.top + 12.0,
        "start",
        11.0,
        "● stance  ○ swing",
    );
    for (g, name) in groups.iter().enumerate().filter(|(_, n)| !n.is_empty()) {
        let colour = GROUP_COLOURS[g % GROUP_COLOURS.len()];
        svg.text(
            fig.width - MARGINS.right - 4.0,
            MARGINS.top + 12.0 + 14.0 * g as f64,
            "end",
            11.0,
            name,
        );
        svg.circle(
            fig.width - MARGINS.right - 8.0 - 7.0 * name.len() as f64,
            MARGINS.top + 8.0 + 14.0 * g as f64,
            3.0,
            &format!(r#"fill="{colour}""#),
        );
    }
    svg.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use carausius_sim::{Scenario, Trace};
    use svg::MARGINS;

    fn trace() -> (Scenario, Trace) {
        let s = Scenario {
            duration: 3.0,
            ..Scenario::default()
        };
        let t = Trace::record(&s, 0.01).unwrap();
        (s, t)
    }

    #[test]
    fn sweep_draws_a_point_per_run_and_value() {
        let points: Vec<SweepPoint> = (1..=5)
            .map(|i| SweepPoint {
                speed: 20.0 * i as f64,
                group: String::new(),
                swing: 0.12,
                stance: 1.6 / i as f64,
                tcs: 0.2 * i as f64,
            })
            .collect();
        let out = sweep(&points, &Figure::new(900.0, 360.0, "sweep"));
        // Stance, swing and TCS: three circles per run.
        assert_eq!(out.matches("<circle").count(), 15);
        assert!(!out.contains("NaN"));
        assert!(!sweep(&[], &Figure::new(900.0, 360.0, "empty")).contains("NaN"));
    }

    #[test]
    fn step_pattern_has_six_labelled_leg_traces() {
        let (s, t) = trace();
        let out = step_pattern(
            &t.samples,
            &t.events,
            &s.step,
            &Figure::new(800.0, 400.0, "Fig. 3"),
        );
        assert_eq!(out.matches("class=\"leg-trace\"").count(), 6);
        for leg in LegId::ALL {
            assert!(out.contains(&format!(">{leg}</text>")));
        }
        assert!(!out.contains("NaN") && out.starts_with("<svg"));
    }

    #[test]
    fn podogram_draws_stance_bars_for_every_leg() {
        let (_, t) = trace();
        let out = podogram(&t.samples, &Figure::new(800.0, 300.0, "podogram"));
        // Every leg has at least two stance bars in 3 s of walking.
        assert!(out.matches("fill=\"black\"").count() >= 12);
    }

    #[test]
    fn paths_and_angles_render_without_nan_even_when_empty() {
        let (_, t) = trace();
        for samples in [&t.samples[..], &[][..]] {
            let fig = Figure::new(400.0, 300.0, "x");
            for frame in [PathFrame::Body, PathFrame::World] {
                let out = tarsus_path(samples, &t.events, LegId::R3, frame, &Terrain::Flat, &fig);
                assert!(!out.contains("NaN"));
            }
            assert!(!joint_angles(samples, LegId::L3, &fig).contains("NaN"));
        }
    }

    /// The `x1` of every threshold line named `name` in a tarsus path.
    fn threshold_x(svg: &str, name: &str) -> Vec<f64> {
        svg.split("<line ")
            .filter(|l| l.contains(&format!(r#"data-name="{name}""#)))
            .map(|l| {
                let v = l.split(r#"x1=""#).nth(1).unwrap();
                v[..v.find('"').unwrap()].parse().unwrap()
            })
            .collect()
    }

    #[test]
    fn tarsus_thresholds_are_drawn_inside_the_axes_for_every_window() {
        // The presets the thresholds went missing or astray in, and rough ground of several
        // seeds; each cut into 6 s windows of every third sample, as the page shows them.
        let mut scenarios: Vec<(String, Scenario, LegId)> = ["fig2", "fig5", "rough", "fig3a"]
            .iter()
            .map(|id| {
                let p = carausius_sim::presets::find(id).unwrap();
                (id.to_string(), (p.scenario)(), p.leg)
            })
            .collect();
        for seed in 0..6 {
            let s = Scenario {
                terrain: Terrain::Rough {
                    amplitude: 2.5,
                    wavelength: 12.0,
                    seed,
                },
                speed: 20.0 + 15.0 * seed as f64,
                ..Scenario::default()
            };
            scenarios.push((format!("rough seed {seed}"), s, LegId::ALL[seed as usize]));
        }
        let fig = Figure::new(360.0, 260.0, "x");
        let mut windows = 0;
        for (name, mut s, leg) in scenarios {
            s.duration = 24.0;
            let t = Trace::record(&s, 0.01).unwrap();
            for w in t.samples[..2400].chunks(600) {
                let plot: Vec<Sample> = w.iter().step_by(3).copied().collect();
                let out = tarsus_path(&plot, &t.events, leg, PathFrame::Body, &s.terrain, &fig);
                for th in ["thAEP", "thPEP"] {
                    let xs = threshold_x(&out, th);
                    assert_eq!(xs.len(), 1, "{name} at {}: one {th} line", w[0].t);
                    assert!(
                        xs[0] > MARGINS.left + 1.0 && xs[0] < fig.width - MARGINS.right - 1.0,
                        "{name} at {}: {th} at x = {} px, outside the axes",
                        w[0].t,
                        xs[0]
                    );
                }
                windows += 1;
            }
        }
        assert_eq!(windows, 10 * 4);
    }

    /// Fig. 2's circles stand on the ground: each lift-off where the foot last stood, each
    /// touchdown where it first stands (at the plot's sampling, one sample in three), over
    /// the preset's walk and rough ground.
    #[test]
    fn tarsus_path_marks_lift_offs_and_touchdowns_where_the_foot_stands() {
        let fig = Figure::new(360.0, 260.0, "x");
        let fig2 = carausius_sim::presets::find("fig2").unwrap();
        let rough = Scenario {
            terrain: Terrain::Rough {
                amplitude: 2.5,
                wavelength: 12.0,
                seed: 3,
            },
            ..Scenario::default()
        };
        let mut marks = 0;
        for (mut s, leg) in [((fig2.scenario)(), fig2.leg), (rough, LegId::L2)] {
            s.duration = 12.0;
            let t = Trace::record(&s, 0.01).unwrap();
            let plot: Vec<Sample> = t.samples.iter().step_by(3).copied().collect();
            let out = tarsus_path(&plot, &t.events, leg, PathFrame::Body, &s.terrain, &fig);
            let colour = LEG_COLOURS[leg.index()];
            let trace = out
                .split("<path ")
                .find(|p| p.contains(&format!(r#"stroke="{colour}" stroke-width="1.2""#)))
                .unwrap();
            let d = trace.split(r#"d=""#).nth(1).unwrap();
            let vertices: Vec<(f64, f64)> = d[..d.find('"').unwrap()]
                .split(['M', 'L'])
                .filter(|p| !p.is_empty())
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect();
            assert_eq!(vertices.len(), plot.len());
            for c in out.split("<circle ").skip(1) {
                let at = |k: &str| -> f64 {
                    let v = c.split(&format!(r#"{k}=""#)).nth(1).unwrap();
                    v[..v.find('"').unwrap()].parse().unwrap()
                };
                let (cx, cy) = (at("cx"), at("cy"));
                let k = vertices
                    .iter()
                    .position(|(x, y)| (x - cx).abs() < 0.06 && (y - cy).abs() < 0.06)
                    .unwrap_or_else(|| panic!("a circle at ({cx}, {cy}) off the path"));
                assert!(
                    plot[k].legs[leg.index()].contact,
                    "a circle in the air at {}",
                    plot[k].t
                );
                marks += 1;
            }
        }
        assert!(marks > 20, "{marks}");
    }

    #[test]
    fn step_pattern_thresholds_stay_in_their_band() {
        let (s, t) = trace();
        let fig = Figure::new(800.0, 400.0, "Fig. 3");
        let out = step_pattern(&t.samples, &t.events, &s.step, &fig);
        let band = (fig.height - MARGINS.top - MARGINS.bottom) / 6.0;
        for (row, leg) in LegId::ALL.iter().enumerate() {
            for name in ["thAEP", "thPEP"] {
                let tag = format!(r#"class="threshold" data-leg="{leg}" data-name="{name}""#);
                let path = out
                    .split("<path ")
                    .find(|p| p.contains(&tag))
                    .unwrap_or_else(|| panic!("no {name} line for {leg}"));
                let d = path.split(r#"d=""#).nth(1).unwrap();
                let d = &d[..d.find('"').unwrap()];
                let top = MARGINS.top + band * row as f64;
                for point in d.split(['M', 'L']).filter(|p| !p.is_empty()) {
                    let y: f64 = point.split(',').nth(1).unwrap().parse().unwrap();
                    assert!(
                        (top..=top + band).contains(&y),
                        "{leg} {name} at y = {y} outside its band"
                    );
                }
            }
        }
    }

    #[test]
    fn stability_margin_is_red_exactly_where_negative() {
        let (_, t) = trace();
        let fig = Figure::new(600.0, 200.0, "margin");
        let walking = stability_margin(&t.samples, &fig);
        let negative = t.samples.iter().any(|s| s.stability_margin < 0.0);
        assert_eq!(walking.contains("margin-negative"), negative);
        // Made negative in the middle, and −∞ (fewer than three legs) at the end.
        let mut samples = t.samples.clone();
        let n = samples.len();
        for s in &mut samples[n / 3..n / 2] {
            s.stability_margin = -2.0;
        }
        samples[n - 1].stability_margin = f64::NEG_INFINITY;
        let out = stability_margin(&samples, &fig);
        let runs = samples
            .windows(2)
            .filter(|w| w[1].stability_margin < 0.0 && w[0].stability_margin >= 0.0)
            .count()
            + (samples[0].stability_margin < 0.0) as usize;
        assert!(runs >= 2);
        assert_eq!(out.matches("margin-negative").count(), runs);
        assert!(!out.contains("NaN") && !out.contains("inf"));
        assert!(!stability_margin(&[], &fig).contains("NaN"));
        // Two insects on one pair of axes: each named at its end, the second dashed.
        let both = stability_margins(&[("A", &t.samples), ("B", &samples)], &fig);
        assert!(both.contains(">A</text>") && both.contains(">B</text>"));
        assert!(both.contains(r#"stroke-dasharray="6 3""#));
        assert!(!both.contains("NaN"));
    }

    #[test]
    fn step_pattern_marks_the_shifts_of_exactly_the_paths_switched_on() {
        let (s, t) = trace();
        let out = step_pattern(
            &t.samples,
            &t.events,
            &s.step,
            &Figure::new(800.0, 400.0, "Fig. 3"),
        );
        let on = s.coordination.paths().map(|p| p.enabled);
        for (key, (on, colour)) in PathId::ALL
            .map(PathId::key)
            .iter()
            .zip(on.iter().zip(RULE_COLOURS))
        {
            let tag = format!(r#"stroke="{colour}" stroke-width="1.6" class="rule-shift""#);
            let drawn = out
                .split("<path ")
                .any(|p| p.contains(&tag) && p.contains(&format!(r#"data-path="{key}""#)));
            assert_eq!(drawn, *on, "rule path {key}");
        }
        let mut off = s.clone();
        off.coordination.enable_only(&[]);
        let quiet = Trace::record(&off, 0.01).unwrap();
        let out = step_pattern(
            &quiet.samples,
            &quiet.events,
            &off.step,
            &Figure::new(800.0, 400.0, "x"),
        );
        assert!(!out.contains("class=\"rule-shift\""));
    }

    /// Legs held by their load and lost support are marked where they happen.
    #[test]
    fn the_step_pattern_marks_load_holds_and_lost_support() {
        let mut s = Scenario {
            speed: 20.0,
            duration: 10.0,
            ..Scenario::default()
        };
        s.coordination.rule1.enabled = false;
        let t = Trace::record(&s, 0.01).unwrap();
        let fig = Figure::new(800.0, 400.0, "x");
        let held = t
            .events
            .iter()
            .filter(|e| e.kind == EventKind::LoadHeld)
            .count();
        assert!(held > 0);
        let svg = step_pattern(&t.samples, &t.events, &s.step, &fig);
        assert_eq!(svg.matches("class=\"load-held\"").count(), held);
        s.step.load_gate.enabled = false;
        let t = Trace::record(&s, 0.01).unwrap();
        let lost = t
            .events
            .iter()
            .filter(|e| e.kind == EventKind::SupportLost)
            .count();
        assert!(lost > 0);
        let svg = step_pattern(&t.samples, &t.events, &s.step, &fig);
        assert_eq!(svg.matches("class=\"support-lost\"").count(), lost);
        assert_eq!(svg.matches("class=\"load-held\"").count(), 0);
    }

    #[test]
    fn the_step_pattern_draws_each_switch_where_a_click_finds_it() {
        let (s, t) = trace();
        let fig = Figure::new(800.0, 400.0, "Fig. 3");
        let drawn = step_pattern_switches(&t.samples, &t.events, &s.step, &fig);
        let svg = step_pattern(&t.samples, &t.events, &s.step, &fig);
        assert_eq!(svg.matches("class=\"switch ").count(), drawn.len());
        // As many as the trace has lift-offs and touchdowns, each within a sample of its event.
        let events: Vec<_> = t
            .events
            .iter()
            .filter(|e| {
                matches!(
                    e.kind,
                    EventKind::LiftOff | EventKind::ExtendedLiftOff | EventKind::TouchDown
                )
            })
            .collect();
        assert_eq!(drawn.len(), events.len());
        for d in &drawn {
            assert!(
                events
                    .iter()
                    .any(|e| e.leg == d.leg && d.t - e.t >= 0.0 && d.t - e.t <= 0.0101)
            );
            // A click a few units beside it finds it, and nothing else nearer.
            let near = step_pattern_switch_at(
                &t.samples,
                &t.events,
                &s.step,
                &fig,
                (d.x + 2.0, d.y - 1.0),
                6.0,
            );
            let found = near.unwrap();
            assert!(found == *d || (found.x - d.x - 2.0).hypot(found.y - d.y + 1.0) <= 5.0);
        }
        assert!(
            step_pattern_switch_at(&t.samples, &t.events, &s.step, &fig, (5.0, 5.0), 6.0).is_none()
        );
        assert!(
            step_pattern_switch_at(&t.samples, &t.events, &s.step, &fig, (f64::NAN, 100.0), 6.0)
                .is_none()
        );
    }
}

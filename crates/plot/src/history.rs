//! The history of a run as a timeline: a compact step pattern of the whole run (a minute or
//! more), the window the other plots show, and marks at the moments worth going back to:
//! holds, rule changes, speed changes, terrain contacts and lost support.

use carausius_sim::step_generator::StepParams;
use carausius_sim::{EventKind, LegId, Sample, Scenario, StepEvent};

use crate::svg::{LEG_COLOURS, MARGINS, Scale, Svg};
use crate::{Figure, ROWS, leg_band};

/// What a mark on the timeline is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MarkKind {
    /// A leg held in its power stroke (Fig. 4a).
    Hold,
    /// A rule path switched or its gain changed.
    RuleChange,
    /// The walking speed changed.
    SpeedChange,
    /// A tarsus touched down on raised or sunken ground (an obstacle's top, a hole's floor).
    TerrainContact,
    /// The centre of mass left the support polygon.
    SupportLost,
    /// The start or the end of a preset's key moment (the event its caption names).
    KeyMoment,
}

impl MarkKind {
    pub const ALL: [MarkKind; 6] = [
        MarkKind::Hold,
        MarkKind::RuleChange,
        MarkKind::SpeedChange,
        MarkKind::TerrainContact,
        MarkKind::SupportLost,
        MarkKind::KeyMoment,
    ];

    /// Its name in the timeline's key and in the `data-kind` of its marks.
    pub fn name(self) -> &'static str {
        match self {
            MarkKind::Hold => "hold",
            MarkKind::RuleChange => "rule change",
            MarkKind::SpeedChange => "speed change",
            MarkKind::TerrainContact => "terrain contact",
            MarkKind::SupportLost => "support lost",
            MarkKind::KeyMoment => "key moment",
        }
    }

    fn colour(self) -> &'static str {
        match self {
            MarkKind::Hold => "#e6ab02",
            MarkKind::RuleChange => "#7570b3",
            MarkKind::SpeedChange => "#1b9e77",
            MarkKind::TerrainContact => "#8c6d31",
            MarkKind::SupportLost => "#d7191c",
            MarkKind::KeyMoment => "#2b83ba",
        }
    }
}

/// A moment on the timeline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mark {
    pub t: f64,
    pub kind: MarkKind,
    /// The leg it concerns, if one.
    pub leg: Option<LegId>,
}

/// Height above or below the plane that counts as raised or sunken ground, mm.
const TERRAIN_STEP: f64 = 0.5;

/// The marks a run's samples, events and scenario show by themselves: the holds of the
/// scenario, each start of a change of the walking speed, touchdowns on an obstacle or in a
/// hole (not on rough ground, where every step is one), and every loss of support. Rule
/// changes come from the experiment's timeline and are added by whoever keeps it.
pub fn marks(samples: &[Sample], events: &[StepEvent], scenario: &Scenario) -> Vec<Mark> {
    let (t0, t1) = samples
        .first()
        .zip(samples.last())
        .map_or((0.0, 0.0), |(a, b)| (a.t, b.t));
    let within = |t: f64| (t0..=t1).contains(&t);
    let mut out: Vec<Mark> = scenario
        .holds
        .iter()
        .filter(|h| within(h.start))
        .map(|h| Mark {
            t: h.start,
            kind: MarkKind::Hold,
            leg: Some(h.leg),
        })
        .collect();
    let changing = |w: &[Sample]| (w[1].speed - w[0].speed).abs() > 1e-9;
    for (k, w) in samples.windows(2).enumerate() {
        let started = k == 0 || !changing(&samples[k - 1..k + 1]);
        if changing(w) && started {
            out.push(Mark {
                t: w[0].t,
                kind: MarkKind::SpeedChange,
                leg: None,
            });
        }
    }
    let stepped = scenario.terrain.edges()[0].is_some();
    for e in events.iter().filter(|e| within(e.t)) {
        let kind = match e.kind {
            EventKind::TouchDown
                if stepped
                    && scenario.terrain.height(e.world.x, e.world.y).abs() > TERRAIN_STEP =>
            {
                MarkKind::TerrainContact
            }
            EventKind::SupportLost => MarkKind::SupportLost,
            _ => continue,
        };
        let leg = (kind == MarkKind::TerrainContact).then_some(e.leg);
        out.push(Mark { t: e.t, kind, leg });
    }
    carausius_sim::order::sort_by(&mut out, |a, b| a.t.total_cmp(&b.t));
    out
}

/// The timeline of a whole run: for each leg a thin step-pattern trace (tarsus x, return
/// stroke up) over all `samples`, a shaded `window` (the time span the other plots show, or
/// the moment scrubbed to), and a tick per mark in its kind's colour, with a key. At most
/// about 800 points per leg are drawn, however long the history.
pub fn timeline(
    samples: &[Sample],
    step: &StepParams,
    marks: &[Mark],
    window: (f64, f64),
    fig: &Figure,
) -> String {
    let mut svg = Svg::new(fig.width, fig.height, &fig.title);
    svg.text(MARGINS.left, 14.0, "start", 12.0, &fig.title);
    let t0 = samples.first().map_or(0.0, |s| s.t);
    let t1 = samples.last().map_or(1.0, |s| s.t);
    let time = Scale::new((t0, t1), (MARGINS.left, fig.width - MARGINS.right));
    let (top, bottom) = (20.0, fig.height - 28.0);
    let band = (bottom - top) / ROWS.len() as f64;
    let (w0, w1) = (window.0.max(t0), window.1.min(t1));
    if w1 >= w0 {
        svg.rect(
            time.at(w0),
            top,
            (time.at(w1) - time.at(w0)).max(2.0),
            bottom - top,
            r##"fill="#cfe3f7" class="history-window""##,
        );
        // The cursor: the moment the other plots end at.
        svg.line(
            time.at(w1),
            top - 4.0,
            time.at(w1),
            bottom,
            &format!(
                r##"stroke="#08306b" stroke-width="2" class="history-cursor" data-t="{:.3}""##,
                window.1
            ),
        );
    }
    let stride = (samples.len() / 800).max(1);
    for (row, leg) in ROWS.iter().enumerate() {
        let y = leg_band(step, *leg, top + band * row as f64, band);
        svg.text(
            MARGINS.left - 6.0,
            top + band * (row as f64 + 0.5) + 3.0,
            "end",
            9.0,
            leg.name(),
        );
        let i = leg.index();
        svg.polyline(
            samples
                .iter()
                .step_by(stride)
                .map(|s| (time.at(s.t), y.at(s.legs[i].pos[0]))),
            &format!(
                r#"stroke="{}" stroke-width="1" class="history-trace" data-leg="{leg}""#,
                LEG_COLOURS[i]
            ),
        );
    }
    for m in marks.iter().filter(|m| (t0..=t1).contains(&m.t)) {
        let x = time.at(m.t);
        // A leg's marks in its row; losses of support, which can be many, as short ticks on
        // the axis; the others across all rows.
        let (y0, y1, width) = match (m.leg, m.kind) {
            (Some(leg), _) => {
                let row = ROWS.iter().position(|l| *l == leg).unwrap_or(0) as f64;
                (top + band * row, top + band * (row + 1.0), 2.0)
            }
            (None, MarkKind::SupportLost) => (bottom - 6.0, bottom, 1.0),
            (None, _) => (top, bottom, 2.0),
        };
        svg.line(
            x,
            y0,
            x,
            y1,
            &format!(
                r#"stroke="{}" stroke-width="{width}" class="mark" data-kind="{}" data-t="{:.3}""#,
                m.kind.colour(),
                m.kind.name(),
                m.t
            ),
        );
    }
    // Axis: whole seconds (or coarser), and the key of the marks.
    svg.line(time.p0, bottom, time.p1, bottom, r#"stroke="black""#);
    for t in time.ticks(10) {
        svg.line(
            time.at(t),
            bottom,
            time.at(t),
            bottom + 3.0,
            r#"stroke="black""#,
        );
        svg.text(
            time.at(t),
            bottom + 12.0,
            "middle",
            9.0,
            &crate::svg::label(t),
        );
    }
    let mut x = MARGINS.left;
    for kind in MarkKind::ALL {
        svg.line(
            x,
            fig.height - 6.0,
            x + 10.0,
            fig.height - 6.0,
            &format!(r#"stroke="{}" stroke-width="3""#, kind.colour()),
        );
        svg.text(x + 13.0, fig.height - 2.5, "start", 9.0, kind.name());
        x += 20.0 + 5.5 * kind.name().len() as f64;
    }
    svg.finish()
}

/// The time under abscissa `x` of a timeline drawn from `samples` in `fig`, clamped to the
/// run (for scrubbing); None if there are no samples or `x` is not finite.
pub fn timeline_time(samples: &[Sample], fig: &Figure, x: f64) -> Option<f64> {
    let (a, b) = (samples.first()?.t, samples.last()?.t);
    if !x.is_finite() {
        return None;
    }
    let (p0, p1) = (MARGINS.left, fig.width - MARGINS.right);
    let f = ((x - p0) / (p1 - p0)).clamp(0.0, 1.0);
    Some(a + f * (b - a))
}

#[cfg(test)]
mod tests {
    use super::*;
    use carausius_sim::scenario::SpeedPoint;
    use carausius_sim::{Hold, Terrain, Trace};

    fn kinds(marks: &[Mark], kind: MarkKind) -> Vec<&Mark> {
        marks.iter().filter(|m| m.kind == kind).collect()
    }

    #[test]
    fn a_long_run_has_its_holds_speed_changes_contacts_and_losses_marked() {
        let s = Scenario {
            duration: 70.0,
            holds: vec![Hold {
                leg: LegId::R2,
                start: 6.43,
                duration: 0.5,
            }],
            speed_schedule: vec![
                SpeedPoint {
                    t: 0.0,
                    speed: 40.0,
                },
                SpeedPoint {
                    t: 30.0,
                    speed: 40.0,
                },
                SpeedPoint {
                    t: 30.05,
                    speed: 80.0,
                },
            ],
            terrain: Terrain::Obstacle {
                x0: 60.0,
                length: 20.0,
                height: 4.0,
            },
            ..Scenario::default()
        };
        let trace = Trace::record(&s, 0.01).unwrap();
        let m = marks(&trace.samples, &trace.events, &s);
        let holds = kinds(&m, MarkKind::Hold);
        assert_eq!(holds.len(), 1);
        assert_eq!((holds[0].t, holds[0].leg), (6.43, Some(LegId::R2)));
        let speed = kinds(&m, MarkKind::SpeedChange);
        assert_eq!(speed.len(), 1, "{speed:?}");
        assert!((speed[0].t - 30.0).abs() < 0.011, "{speed:?}");
        // Touchdowns on the box's top, only while the legs pass over it.
        let contacts = kinds(&m, MarkKind::TerrainContact);
        assert!(!contacts.is_empty());
        for c in &contacts {
            let e = trace
                .events
                .iter()
                .find(|e| e.t == c.t && Some(e.leg) == c.leg && e.kind == EventKind::TouchDown)
                .unwrap();
            assert!((60.0..=80.0).contains(&e.world.x));
        }
        let lost = trace
            .events
            .iter()
            .filter(|e| e.kind == EventKind::SupportLost)
            .count();
        assert_eq!(kinds(&m, MarkKind::SupportLost).len(), lost);
        assert!(m.windows(2).all(|w| w[0].t <= w[1].t));

        // The whole 70 s drawn, at bounded size, with the window and every mark.
        let fig = Figure::new(900.0, 150.0, "history");
        let out = timeline(&trace.samples, &s.step, &m, (60.0, 66.0), &fig);
        assert_eq!(out.matches("class=\"history-trace\"").count(), 6);
        assert_eq!(out.matches("class=\"history-window\"").count(), 1);
        assert!(out.contains(r#"class="history-cursor" data-t="66.000""#));
        assert_eq!(out.matches("class=\"mark\"").count(), m.len());
        assert!(out.len() < 200_000, "{} bytes", out.len());
        assert!(!out.contains("NaN"));
        // Scrubbing: the left and right ends of the axis are the run's ends.
        assert_eq!(timeline_time(&trace.samples, &fig, 0.0), Some(0.0));
        assert_eq!(timeline_time(&trace.samples, &fig, 1e4), Some(70.0));
        assert_eq!(timeline_time(&[], &fig, 10.0), None);
    }

    #[test]
    fn rough_ground_and_a_flat_walk_mark_no_terrain_contacts() {
        for terrain in [
            Terrain::Flat,
            Terrain::Rough {
                amplitude: 2.5,
                wavelength: 12.0,
                seed: 4,
            },
        ] {
            let s = Scenario {
                duration: 10.0,
                terrain,
                ..Scenario::default()
            };
            let trace = Trace::record(&s, 0.01).unwrap();
            let m = marks(&trace.samples, &trace.events, &s);
            assert!(kinds(&m, MarkKind::TerrainContact).is_empty());
            assert!(kinds(&m, MarkKind::SpeedChange).is_empty());
        }
        let fig = Figure::new(900.0, 150.0, "empty");
        let empty = timeline(&[], &StepParams::default(), &[], (0.0, 1.0), &fig);
        assert!(!empty.contains("NaN"));
    }
}

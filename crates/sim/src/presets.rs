//! Presets: one per figure of the paper, each with a one-line caption of what to look for, and a
//! few teaching experiments.

use crate::geometry::LegId;
use crate::rng::SplitMix64;
use crate::scenario::{Hold, Scenario, StartPosture};
use crate::terrain::Terrain;

/// How a preset is best looked at in 3D.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ViewHint {
    /// Free orbit around the insect.
    Orbit,
    /// From the side, as the lower part of Fig. 5.
    Side,
    /// From above, as the upper part of Fig. 5.
    Top,
}

/// The plot a preset's caption is about: the page shows it first, under the 3D view.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlotHint {
    /// The step pattern (Fig. 3): the gait.
    StepPattern,
    /// The tarsus path of the preset's leg in side view (Fig. 2): one step cycle.
    TarsusPath,
}

/// The moment of a preset its caption is about (a leg held, the first steps from a hard start,
/// the climb over an obstacle): the page plays into it slowed and pauses at its end, so that
/// the event is on screen, in the step pattern's last seconds, when the walk stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KeyMoment {
    /// Simulated time the event begins, s (from here the walk is slowed).
    pub from: f64,
    /// Simulated time it is over, s (here the walk pauses). At most [`KEY_MOMENT_SPAN`] after
    /// `from`, so that the whole event fits the step pattern's window.
    pub to: f64,
    /// What happens, as a short phrase ("R2 held").
    pub what: &'static str,
    /// What to look at when the walk pauses, one sentence.
    pub look: &'static str,
}

/// The longest key moment, s: the step pattern shows the last 6 s.
pub const KEY_MOMENT_SPAN: f64 = 5.0;

/// A ready-made experiment.
pub struct Preset {
    pub id: &'static str,
    pub name: &'static str,
    pub caption: &'static str,
    /// The scenario to start.
    pub scenario: fn() -> Scenario,
    /// The leg whose tarsus path and joint angles are plotted.
    pub leg: LegId,
    pub view: ViewHint,
    /// The 3D view's footprints (the last touchdowns) shown: where the caption is about where
    /// the legs touch down.
    pub footprints: bool,
    /// The plot the caption is about.
    pub plot: PlotHint,
    /// The moment the caption names, where it is a moment and not the whole walk.
    pub moment: Option<KeyMoment>,
}

fn walk(speed: f64) -> Scenario {
    Scenario {
        speed,
        ..Scenario::default()
    }
}

pub const PRESETS: &[Preset] = &[
    Preset {
        id: "fig2",
        name: "Fig. 2: one step of a leg",
        caption: "Follow R1's tarsus: at thPEP (dashed) the leg switches to its return stroke and, its movement smoothed, the foot leaves the ground (\u{25cb}) a little behind it; it swings forward, turns beyond thAEP, touches down (\u{25cf}) slower than the body and glides; over the hole it reaches down until it finds the floor.",
        scenario: || Scenario {
            terrain: Terrain::Hole {
                x0: 80.0,
                length: 40.0,
                depth: 3.0,
            },
            ..walk(20.0)
        },
        leg: LegId::R1,
        view: ViewHint::Side,
        footprints: false,
        plot: PlotHint::TarsusPath,
        moment: None,
    },
    Preset {
        id: "fig3a",
        name: "Fig. 3a: fast walking, tripod",
        caption: "At 100 mm/s L1, R2 and L3 swing together, then R1, L2 and R3: a tripod (TCS about 0.7: the legs' step-to-step variability keeps the three from swinging exactly together).",
        scenario: || walk(100.0),
        leg: LegId::R2,
        view: ViewHint::Orbit,
        footprints: false,
        plot: PlotHint::StepPattern,
        moment: None,
    },
    Preset {
        id: "fig3b",
        name: "Fig. 3b: middle speed",
        caption: "At 60 mm/s the legs swing in a back-to-front wave on each side, mostly two at a time and for moments three (the metrics' most in swing): a tetrapod.",
        scenario: || walk(60.0),
        leg: LegId::R2,
        view: ViewHint::Orbit,
        footprints: false,
        plot: PlotHint::StepPattern,
        moment: None,
    },
    Preset {
        id: "fig4a",
        name: "Fig. 4a: a leg held",
        caption: "R2 is held for 0.5 s in its power stroke (its trace goes flat); normal coordination is back right after release.",
        scenario: || Scenario {
            holds: vec![Hold {
                leg: LegId::R2,
                start: 6.43,
                duration: 0.5,
            }],
            ..walk(40.0)
        },
        leg: LegId::R2,
        view: ViewHint::Orbit,
        footprints: false,
        plot: PlotHint::StepPattern,
        // From a step before the hold to a step after its release at 6.93 s.
        moment: Some(KeyMoment {
            from: 6.0,
            to: 7.6,
            what: "R2 held from 6.43 to 6.93 s",
            look: "R2's row of the step pattern is flat from 6.43 to 6.93 s, where it was held; after its release it steps again and the others keep their rhythm.",
        }),
    },
    Preset {
        id: "fig4b",
        name: "Fig. 4b: walking from a hard start",
        caption: "Contralateral legs start at the same x, so left and right would lift together; the rules have them lift in turn from the first step on, in a tetrapod (the paper's model needed a few steps).",
        // 50 mm/s: at 40 mm/s, with the two sides alternating, the gait is at the edge between
        // the wave and the tetrapod (see `tests/speed_and_gait.rs`).
        scenario: || Scenario {
            start: StartPosture::ContralateralEqual,
            seed: 3,
            ..walk(50.0)
        },
        leg: LegId::L2,
        view: ViewHint::Top,
        footprints: false,
        plot: PlotHint::StepPattern,
        // The first six or so steps of each leg.
        moment: Some(KeyMoment {
            from: 0.0,
            to: 3.0,
            what: "the first steps from the hard start",
            look: "The first steps from the hard start: though left and right legs began at the same x, rows L and R lift in turn from the first step on, and the slow tetrapod holds.",
        }),
    },
    Preset {
        id: "fig5",
        name: "Fig. 5: over an obstacle",
        caption: "A box 4 mm high: the front legs step onto it early and high, the springs of the stance legs lift the body over it, and it walks on.",
        scenario: || Scenario {
            terrain: Terrain::Obstacle {
                x0: 60.0,
                length: 20.0,
                height: 4.0,
            },
            ..walk(20.0)
        },
        leg: LegId::R1,
        view: ViewHint::Side,
        footprints: false,
        plot: PlotHint::StepPattern,
        // The front legs touch the box's top at about 1.7 s, the hind legs at about 4.4 s.
        moment: Some(KeyMoment {
            from: 1.4,
            to: 4.6,
            what: "the climb over the box",
            look: "The climb: front, middle, then hind legs touch down on the box (the brown marks of the history), and the body rises by about 2.5 mm as the stance springs carry it.",
        }),
    },
    Preset {
        id: "fig6",
        name: "Fig. 6: hind-leg joint angles",
        caption: "The three joint angles of L3 during an undisturbed walk: smooth, periodic, within their limits.",
        scenario: || walk(40.0),
        leg: LegId::L3,
        view: ViewHint::Orbit,
        footprints: false,
        plot: PlotHint::StepPattern,
        moment: None,
    },
    Preset {
        id: "rule1-off",
        name: "Experiment: rule 1 off",
        caption: "Without rule 1 nothing stops a leg from lifting while the leg behind it swings but its load: legs are held on the ground past their thPEP until the others can carry the body.",
        // 20 mm/s, the slow wave: there, without rule 1, legs are held in stance by their
        // load (the load condition of lift-off, `LoadGate`) within a few seconds, about 16
        // times in 20 s (seeds 3000–3019), and never with rule 1 on. Without the load
        // condition ipsilateral neighbours would swing together instead. At 40–50 mm/s rule
        // 3 alone keeps the order most of the time, so the experiment shows less there.
        scenario: || {
            let mut s = walk(20.0);
            s.coordination.rule1.enabled = false;
            s.coordination.rule1_contra.enabled = false;
            s
        },
        leg: LegId::L2,
        view: ViewHint::Orbit,
        footprints: false,
        plot: PlotHint::StepPattern,
        moment: None,
    },
    Preset {
        id: "no-targeting",
        name: "Experiment: no targeting",
        caption: "Rule 4 off: the middle and hind legs no longer aim at where the leg in front stands; their touchdown points spread.",
        scenario: || {
            let mut s = walk(40.0);
            s.coordination.rule4.enabled = false;
            s
        },
        leg: LegId::L3,
        view: ViewHint::Top,
        footprints: true,
        plot: PlotHint::StepPattern,
        moment: None,
    },
    Preset {
        id: "curve",
        name: "Experiment: walking a curve",
        caption: "A left curve of 250 mm radius: the stance tarsi stand still while the body turns over them, so in the body's frame they move on arcs about the turning centre; the inner (left) legs make shorter steps than the outer ones at the same step frequency, and the outer legs lift a little earlier in the cycle than on a straight walk.",
        // 40 mm/s and 4 1/m: the inner steps about 1.2 mm shorter than the outer ones
        // (tests/turning.rs), well inside the range.
        scenario: || Scenario {
            turn: 4.0,
            ..walk(40.0)
        },
        leg: LegId::L2,
        view: ViewHint::Top,
        footprints: true,
        plot: PlotHint::StepPattern,
        moment: None,
    },
    Preset {
        id: "four-legs",
        name: "Experiment: both middle legs lost",
        caption: "L2 and R2 are removed (their rows read \"lost\"): the front and hind leg of each side now coordinate as neighbours, one leg in the air at a time, on each side the hind leg and then the front leg, the two sides half a cycle apart; the body waits for its legs where four cannot carry it on.",
        // 30 mm/s: the four legs step evenly there (tests/amputation.rs: fewest over most
        // steps of a leg 0.8 or more over the grid) and the body seldom waits.
        scenario: || Scenario {
            without: crate::amputation::Lost::of(&[LegId::L2, LegId::R2]).unwrap_or_default(),
            ..walk(30.0)
        },
        leg: LegId::L3,
        view: ViewHint::Top,
        footprints: false,
        plot: PlotHint::StepPattern,
        moment: None,
    },
    Preset {
        id: "rough",
        name: "Experiment: rough ground",
        caption: "Uneven ground: no leg is told the height; the stance springs level the body and each swing leg searches down for the surface.",
        scenario: || Scenario {
            terrain: Terrain::Rough {
                amplitude: 2.0,
                wavelength: 12.0,
                seed: 5,
            },
            ..walk(30.0)
        },
        leg: LegId::R1,
        view: ViewHint::Side,
        footprints: false,
        plot: PlotHint::StepPattern,
        moment: None,
    },
];

/// The scenario of the preset `id`, or a message listing the ids there are.
pub fn scenario(id: &str) -> Result<Scenario, String> {
    find(id.trim()).map(|p| (p.scenario)()).ok_or_else(|| {
        let ids: Vec<&str> = PRESETS.iter().map(|p| p.id).collect();
        format!("preset must be one of {}", ids.join(", "))
    })
}

pub fn find(id: &str) -> Option<&'static Preset> {
    PRESETS.iter().find(|p| p.id == id)
}

/// A random valid scenario (speed, terrain, start, holds, seed), the same for the same `seed`
/// on every platform: for tests that compare runs across platforms, and for the curious.
pub fn random(seed: u64) -> Scenario {
    let mut r = SplitMix64::new(seed);
    let terrain = match (r.next_f64() * 4.0) as u32 {
        0 => Terrain::Flat,
        1 => Terrain::Obstacle {
            x0: r.range(40.0, 200.0),
            length: r.range(5.0, 60.0),
            height: r.range(0.0, crate::terrain::MAX_STEP_HEIGHT),
        },
        2 => Terrain::Hole {
            x0: r.range(40.0, 200.0),
            length: r.range(5.0, 60.0),
            depth: r.range(0.0, crate::terrain::MAX_HOLE_DEPTH),
        },
        _ => Terrain::Rough {
            amplitude: r.range(0.0, crate::terrain::MAX_ROUGH_AMPLITUDE),
            wavelength: r.range(6.0, 40.0),
            seed: r.next_u64(),
        },
    };
    let start = match (r.next_f64() * 3.0) as u32 {
        0 => StartPosture::Default,
        1 => StartPosture::Random,
        _ => StartPosture::ContralateralEqual,
    };
    let holds = (0..(r.next_f64() * 3.0) as usize)
        .map(|_| Hold {
            leg: LegId::from_index((r.next_f64() * 6.0) as usize),
            start: r.range(0.0, 25.0),
            duration: r.range(0.0, 3.0),
        })
        .collect();
    Scenario {
        speed: r.range(
            crate::scenario::SPEED_RANGE.0,
            crate::scenario::SPEED_RANGE.1,
        ),
        duration: 30.0,
        terrain,
        start,
        holds,
        seed: r.next_u64(),
        ..Scenario::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn random_scenarios_are_valid_and_seeded() {
        for seed in 0..200 {
            random(seed).validate().unwrap();
        }
        assert_eq!(random(7), random(7));
        assert_ne!(random(7), random(8));
    }

    #[test]
    fn every_preset_is_a_valid_scenario_with_a_unique_id() {
        for (i, p) in PRESETS.iter().enumerate() {
            (p.scenario)().validate().unwrap();
            assert!(PRESETS[i + 1..].iter().all(|q| q.id != p.id));
            assert!(find(p.id).is_some());
            if let Some(m) = p.moment {
                assert!(0.0 <= m.from && m.from < m.to, "{}", p.id);
                assert!(m.to - m.from <= KEY_MOMENT_SPAN, "{}", p.id);
                assert!(m.to <= (p.scenario)().duration, "{}", p.id);
            }
        }
    }

    #[test]
    fn the_captions_of_moments_have_their_moment_and_targeting_shows_its_footprints() {
        for id in ["fig4a", "fig4b", "fig5"] {
            assert!(find(id).unwrap().moment.is_some(), "{id}");
        }
        let p = find("no-targeting").unwrap();
        assert!(p.caption.contains("touchdown") && p.footprints);
    }
}

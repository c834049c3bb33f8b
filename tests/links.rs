//! Scenario links: encode then decode is the identity over random valid scenarios; decoding
//! any string never panics and always gives a valid scenario; the golden links of every preset
//! keep decoding to the same scenario.

use carausius_sim::controls::TURN;
use carausius_sim::coordination::PathId;
use carausius_sim::link::{decode, encode};
use carausius_sim::presets::{self, PRESETS};
use carausius_sim::scenario::SPEED_RANGE;
use carausius_sim::{Change, Hold, Intervention, LegId, Scenario, StartPosture, Terrain};
use proptest::prelude::*;

/// The links of the presets as version 1 wrote them. Links already sent must keep opening to
/// the same experiment: v1 links are read over the defaults of their time.
const GOLDEN_V1: &[(&str, &str)] = &[
    ("fig2", "v1&s=20&t=hole:80:40:3"),
    ("fig3a", "v1&s=100"),
    ("fig3b", "v1&s=60"),
    ("fig4a", "v1&h=R2:6.43:0.5"),
    // Fig. 4b walks at 50 mm/s since the two sides alternate at every speed (at 40 mm/s, as
    // before, the gait is at the edge of the wave); links to the old preset still open it.
    ("fig4b", "v1&s=50&seed=3&st=contra"),
    ("fig5", "v1&s=20&t=obstacle:60:20:4"),
    ("fig6", "v1"),
    // The rule 1 experiment walks at 20 mm/s, where its effect shows (see the preset); links
    // to the old preset still open it.
    ("rule1-off", "v1&s=20&off=1"),
    ("no-targeting", "v1&off=4"),
    ("curve", "v1&turn=4"),
    ("four-legs", "v1&s=30&without=L2+R2"),
    ("rough", "v1&s=30&t=rough:2:12:5"),
];

/// The links of the presets as this version writes them: if one of these changes, the links
/// already sent must be upgraded, not broken.
const GOLDEN: &[(&str, &str)] = &[
    ("fig2", "v2&s=20&t=hole:80:40:3"),
    ("fig3a", "v2&s=100"),
    ("fig3b", "v2&s=60"),
    ("fig4a", "v2&h=R2:6.43:0.5"),
    ("fig4b", "v2&s=50&seed=3&st=contralateral-equal"),
    ("fig5", "v2&s=20&t=obstacle:60:20:4"),
    ("fig6", "v2"),
    ("rule1-off", "v2&s=20&off=1"),
    ("no-targeting", "v2&off=4"),
    ("curve", "v2&turn=4"),
    ("four-legs", "v2&s=30&without=L2+R2"),
    ("rough", "v2&s=30&t=rough:2:12:5"),
];

#[test]
fn golden_links_of_every_preset_decode_to_the_same_scenario() {
    assert_eq!(GOLDEN.len(), PRESETS.len());
    assert_eq!(GOLDEN_V1.len(), PRESETS.len());
    for ((id, link), (id1, link1)) in GOLDEN.iter().zip(GOLDEN_V1) {
        assert_eq!(id, id1);
        let p = presets::find(id).unwrap();
        let s = (p.scenario)();
        let d = decode(link);
        assert!(d.warnings.is_empty(), "{id}: {:?}", d.warnings);
        assert_eq!(d.scenario, s, "{id}: {link}");
        assert_eq!(&encode(&s), link, "{id}: the link format changed");
        // The v1 link opens the preset as it was when v1 links were written: the legs without
        // scatter and every rule path on that the link does not switch off.
        let mut then = s.clone();
        then.variability = 0.0;
        then.coordination.rule1_contra.enabled = !link1.contains("1c");
        let d = decode(link1);
        assert!(d.warnings.is_empty(), "{id}: {:?}", d.warnings);
        assert_eq!(d.scenario, then, "{id}: {link1}");
    }
}

#[test]
fn a_v1_link_means_the_defaults_of_its_time() {
    let all_on = |s: &Scenario| s.coordination.paths().iter().all(|p| p.enabled);
    let old = decode("v1&s=70").scenario;
    assert!(all_on(&old));
    assert_eq!(old.variability, 0.0);
    assert!(
        !all_on(&decode("v2&s=70").scenario),
        "1c is off by default now"
    );
    let d = decode("v1&off=1c");
    assert!(d.warnings.is_empty());
    let on: Vec<bool> = d
        .scenario
        .coordination
        .paths()
        .iter()
        .map(|p| p.enabled)
        .collect();
    assert_eq!(on, [true, false, true, true, true, true, true]);
    // The same experiment, written as v2, opens to the same scenario.
    assert_eq!(decode(&encode(&d.scenario)).scenario, d.scenario);
}

fn finite(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    lo..hi
}

fn scenario() -> impl Strategy<Value = Scenario> {
    (
        any::<u64>(),
        finite(SPEED_RANGE.0, SPEED_RANGE.1),
        finite(1.0, 100.0),
        prop::collection::vec((0usize..6, finite(0.0, 50.0), finite(0.0, 5.0)), 0..4),
        prop::collection::vec(any::<bool>(), 7),
        prop::collection::vec(finite(0.0, 2.0), 7),
        (finite(80.0, 300.0), finite(0.005, 0.05), finite(1.0, 8.0)),
        (finite(8.0, 12.0), finite(2.0, 6.0), finite(-8.0, 0.0)),
    )
        .prop_map(|(seed, speed, duration, holds, on, gains, step, body)| {
            let mut s = presets::random(seed);
            s.speed = speed;
            s.duration = duration;
            s.holds = holds
                .into_iter()
                .map(|(l, start, d)| Hold {
                    leg: LegId::from_index(l),
                    start,
                    duration: d,
                })
                .collect();
            let c = &mut s.coordination;
            for ((p, on), g) in [
                &mut c.rule1,
                &mut c.rule1_contra,
                &mut c.rule2_ipsi,
                &mut c.rule2_contra,
                &mut c.rule3_ipsi,
                &mut c.rule3_contra,
                &mut c.rule4,
            ]
            .into_iter()
            .zip(on)
            .zip(gains)
            {
                p.enabled = on;
                p.gain = g;
            }
            (s.step.swing_speed, s.step.tau_x, s.step.swing_height) = step;
            (s.body.rest_length, s.body.weight, s.body.centre_of_mass_x) = body;
            if seed % 5 == 0 {
                s.start = StartPosture::Explicit {
                    x: [25.0, -2.0, -24.0, 20.0, 0.0, -30.0],
                };
            }
            if seed % 7 == 0 {
                s.terrain = Terrain::Flat;
            }
            s
        })
}

/// A valid scenario with a timeline of up to five interventions of every kind.
fn experiment() -> impl Strategy<Value = Scenario> {
    let change = prop_oneof![
        finite(SPEED_RANGE.0, SPEED_RANGE.1).prop_map(|speed| Change::Speed { speed }),
        prop::array::uniform::<_, { PathId::COUNT }>(any::<bool>())
            .prop_map(|paths| Change::Off { paths }),
        prop::array::uniform::<_, { PathId::COUNT }>(any::<bool>())
            .prop_map(|paths| Change::On { paths }),
        (0..PathId::COUNT, finite(0.0, 2.0)).prop_map(|(path, gain)| Change::Gain {
            path: PathId::ALL[path],
            gain
        }),
        (0usize..6, finite(0.0, 5.0)).prop_map(|(l, duration)| Change::Hold {
            leg: LegId::from_index(l),
            duration
        }),
        finite(TURN.range.0, TURN.range.1).prop_map(|turn| Change::Turn { turn }),
    ];
    (
        scenario(),
        prop::collection::vec((finite(0.0, 60.0), change), 0..5),
    )
        .prop_map(|(mut s, changes)| {
            s.timeline = changes
                .into_iter()
                .map(|(t, change)| Intervention { t, change })
                .collect();
            s.timeline.sort_by(|a, b| a.t.total_cmp(&b.t));
            s
        })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 2000,
        // A fixed seed: CI runs the same cases every time (failures found are kept in
        // proptest-regressions/ and replayed first).
        rng_seed: proptest::test_runner::RngSeed::Fixed(3),
        ..ProptestConfig::default()
    })]

    #[test]
    fn encode_then_decode_is_the_identity(s in experiment()) {
        prop_assume!(s.validate().is_ok());
        let link = encode(&s);
        let d = decode(&link);
        prop_assert!(d.warnings.is_empty(), "{}: {:?}", link, d.warnings);
        prop_assert_eq!(d.scenario, s, "{}", link);
    }

    #[test]
    fn decoding_any_string_never_panics_and_gives_a_valid_scenario(text in ".{0,200}") {
        let d = decode(&text);
        prop_assert!(d.scenario.validate().is_ok());
    }

    #[test]
    fn decoding_mangled_links_names_what_was_wrong(
        key in prop::sample::select(vec!["at", "s", "d", "dt", "seed", "t", "st", "h", "sp", "off", "g2", "g3c", "step.swing_speed", "body.weight", "coordination.graph.ipsilateral", "geometry.legs.0.femur", "x.y"]),
        value in "[-+.:,a-zA-Z0-9%\\[\\]]{0,24}",
    ) {
        let d = decode(&format!("v2&{key}={value}"));
        prop_assert!(d.scenario.validate().is_ok());
        // Every warning names the key it is about, or the field it clamped ("FIELD must be
        // …: clamped to …"), or says the default walk was opened.
        for w in &d.warnings {
            let clamped = w.contains(" must be ") && w.contains("clamped");
            prop_assert!(w.contains(key) || clamped || w.contains("default walk"), "{}={}: {:?}", key, value, d.warnings);
        }

    }
}

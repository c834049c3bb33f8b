//! The timeline of interventions: a live change is recorded at its simulated time, and the
//! experiment it leaves (initial settings plus timeline), run afresh or opened from its link,
//! replays the live run bit for bit; the fingerprint covers every change.

use carausius_sim::coordination::PathId;
use carausius_sim::link::{decode, encode};
use carausius_sim::trace::Recorder;
use carausius_sim::{Change, Intervention, LegId, Scenario, Simulation, Trace};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

/// Runs `base` live for `until` s, making each change when its time comes (as a page would:
/// between steps, at whatever time the user acts), and returns the recorder.
fn live(base: &Scenario, changes: &[(f64, Change)], until: f64) -> Recorder {
    let mut r = Recorder::windowed(base, 0.01, 1e9).unwrap();
    let dt = base.dt;
    let mut next = 0;
    while r.sim().t < until - dt / 2.0 {
        while next < changes.len() && changes[next].0 <= r.sim().t {
            r.intervene(changes[next].1);
            next += 1;
        }
        r.advance(1);
    }
    r
}

/// The same experiment recorded afresh, to the same time.
fn replay(s: &Scenario, until: f64) -> Trace {
    let mut r = Recorder::windowed(s, 0.01, 1e9).unwrap();
    let steps = libm_round(until / s.dt);
    r.advance(steps);
    r.finish()
}

fn libm_round(v: f64) -> u64 {
    v.round() as u64
}

fn changes() -> Vec<(f64, Change)> {
    vec![
        (2.5, Change::Speed { speed: 80.0 }),
        (
            4.0,
            Change::Off {
                paths: [true, false, false, false, false, false, false],
            },
        ),
        (
            5.3,
            Change::Gain {
                path: PathId::Rule4,
                gain: 0.8,
            },
        ),
        (
            6.4,
            Change::Hold {
                leg: LegId::R2,
                duration: 0.5,
            },
        ),
        (8.0, Change::Speed { speed: 30.0 }),
    ]
}

#[test]
fn a_live_run_replays_bit_for_bit_from_its_experiment_and_its_link() {
    for (k, base) in [
        Scenario::default(),
        carausius_sim::presets::random(11),
        carausius_sim::presets::random(12),
    ]
    .into_iter()
    .enumerate()
    {
        let r = live(&base, &changes(), 12.0);
        let experiment = r.sim().scenario().clone();
        assert_eq!(experiment.timeline.len(), 5, "{k}");
        assert_eq!(experiment.without_timeline(), base, "{k}");
        let live_digest = r.trace().digest();
        assert_eq!(replay(&experiment, 12.0).digest(), live_digest, "{k}");
        let link = encode(&experiment);
        assert!(link.contains("&at=2.5:s=80"), "{link}");
        let opened = decode(&link);
        assert!(opened.warnings.is_empty(), "{:?}", opened.warnings);
        assert_eq!(opened.scenario, experiment, "{link}");
        assert_eq!(replay(&opened.scenario, 12.0).digest(), live_digest, "{k}");
        // Without the timeline it is another run.
        assert_ne!(replay(&base, 12.0).digest(), live_digest, "{k}");
    }
}

#[test]
fn interventions_change_the_walk_from_their_time_on() {
    let r = live(&Scenario::default(), &changes(), 9.0);
    let sim = r.sim();
    assert_eq!(sim.speed(), 30.0);
    let on: Vec<bool> = sim
        .settings()
        .coordination
        .paths()
        .iter()
        .map(|p| p.enabled)
        .collect();
    assert_eq!(
        on,
        [false, false, true, true, true, true, true],
        "1c off by default"
    );
    assert_eq!(sim.settings().coordination.rule4.gain, 0.8);
    let samples = &r.trace().samples;
    let speed_at = |t: f64| samples.iter().find(|s| s.t >= t).unwrap().speed;
    assert_eq!(speed_at(2.0), 40.0);
    assert_eq!(speed_at(3.0), 80.0);
    let held = samples
        .iter()
        .filter(|s| s.t > 6.45 && s.t < 6.85)
        .map(|s| s.legs[LegId::R2.index()].pos[0]);
    let xs: Vec<f64> = held.collect();
    assert!(xs.windows(2).all(|w| w[0] == w[1]), "R2 is held: {xs:?}");
}

#[test]
fn the_fingerprint_covers_a_late_change() {
    let base = Scenario::default();
    let mut late = base.clone();
    late.timeline.push(Intervention {
        t: 12.0,
        change: Change::Speed { speed: 41.0 },
    });
    assert_eq!(late.fingerprint_time(), 22.0);
    assert_eq!(base.fingerprint_time(), 10.0);
    assert_ne!(
        Trace::fingerprint(&late).unwrap(),
        Trace::fingerprint(&base).unwrap()
    );
    assert_eq!(
        Trace::fingerprint(&late).unwrap(),
        Trace::fingerprint(&decode(&encode(&late)).scenario).unwrap()
    );
}

#[test]
fn a_change_between_planned_ones_keeps_the_timeline_in_order() {
    let mut s = Scenario::default();
    s.timeline.push(Intervention {
        t: 3.0,
        change: Change::Speed { speed: 90.0 },
    });
    let mut sim = Simulation::new(&s).unwrap();
    for _ in 0..1000 {
        sim.step();
    }
    let e = sim.intervene(Change::Speed { speed: 500.0 });
    assert_eq!(e.t, 1.0);
    assert_eq!(e.change, Change::Speed { speed: 100.0 }, "clamped");
    let times: Vec<f64> = sim.scenario().timeline.iter().map(|e| e.t).collect();
    assert_eq!(times, [1.0, 3.0]);
    assert!(sim.scenario().validate().is_ok());
}

#[test]
fn interventions_read_and_write_their_text_form() {
    for text in [
        "10:s=80",
        "8:off=1,1c",
        "6.4:h=R2:0.5",
        "3:g2c=0.2",
        "0:off=",
    ] {
        let e: Intervention = text.parse().unwrap();
        assert_eq!(e.to_string(), text);
    }
    for bad in [
        "10", "x:s=1", "1:s=fast", "1:off=9", "1:on=x", "1:h=R7:1", "1:q=1",
    ] {
        assert!(bad.parse::<Intervention>().is_err(), "{bad}");
    }
}

/// A copy of a run taken earlier catches up with the changes made since (`set_future`), and a
/// recorder rewound to it goes on as the run of the truncated timeline.
#[test]
fn an_earlier_copy_with_the_later_changes_is_the_run_and_a_rewound_recorder_goes_on_from_it() {
    let base = Scenario::default();
    let early = live(&base, &changes()[..1], 3.0).sim().clone();
    let r = live(&base, &changes(), 14.0);
    let k = r.sim().step_index();
    // Caught up: the same state, bit for bit.
    let mut copy = early.clone();
    copy.set_future(r.sim().scenario().timeline[early.interventions_applied()..].to_vec());
    while copy.step_index() < k {
        copy.step();
    }
    assert_eq!(format!("{copy:?}"), format!("{:?}", r.sim()));
    // Not caught up: another run.
    let mut stale = early.clone();
    while stale.step_index() < k {
        stale.step();
    }
    assert_ne!(format!("{stale:?}"), format!("{:?}", r.sim()));
    // Rewound to 7 s, without the changes after it: the run of that timeline.
    let mut at7 = early;
    at7.set_future(r.sim().scenario().timeline[at7.interventions_applied()..].to_vec());
    while at7.step_index() < 7000 {
        at7.step();
    }
    let kept: Vec<Intervention> = at7
        .future()
        .iter()
        .copied()
        .filter(|i| i.t <= 7.0)
        .collect();
    at7.set_future(kept);
    let mut rewound = r.clone();
    rewound.rewind(at7);
    assert!(rewound.trace().samples.last().unwrap().t <= 7.0);
    rewound.advance(5000);
    let truncated = rewound.sim().scenario().clone();
    assert!(truncated.timeline.iter().all(|i| i.t <= 7.0));
    assert!(truncated.timeline.len() < r.sim().scenario().timeline.len());
    let fresh = replay(&truncated, 12.0);
    assert_eq!(rewound.trace().digest(), fresh.digest());
}

//! The session, driven as a user drives the page: commands at chosen times, frames of elapsed
//! time in between; then its link, a fresh session from that link alone, and the same run.

use carausius_session::{Command, HISTORY, SAMPLE, Session};
use carausius_sim::coordination::PathId;
use carausius_sim::sweep::SweepRun;
use carausius_sim::{LegId, Scenario, StartPosture, Terrain};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

mod common;
use common::{FRAME, play};

/// The digest of what both sessions keep of the run since `from`.
fn digest_since(s: &Session, from: f64) -> u64 {
    s.history().since(from).digest()
}

fn script() -> Vec<(f64, Command)> {
    vec![
        (1.005, Command::SetSpeed { speed: 70.0 }),
        (
            2.21,
            Command::SetRule {
                path: PathId::Rule2,
                on: false,
            },
        ),
        (
            3.1,
            Command::SetGain {
                path: PathId::Rule3,
                gain: 0.4,
            },
        ),
        (
            4.05,
            Command::Hold {
                leg: LegId::R2,
                duration: 0.5,
            },
        ),
        (5.0, Command::SetRate { rate: 2.0 }),
        (
            6.01,
            Command::SetRule {
                path: PathId::Rule2,
                on: true,
            },
        ),
        (7.3, Command::SetSpeed { speed: 25.0 }),
        (9.0, Command::Pause),
        (9.0, Command::Step),
        (9.0, Command::Play),
    ]
}

#[test]
fn a_scripted_session_replays_from_its_link_alone() {
    for start in [
        Command::Reset,
        Command::ApplyPreset { id: "fig5".into() },
        Command::SetStart {
            start: StartPosture::Random,
        },
        Command::OpenLink {
            link: "https://example.org/#v1&seed=3&st=contra".into(),
        },
    ] {
        let mut live = Session::new();
        live.apply(start.clone());
        play(&mut live, &script(), 12.0);
        let t = live.sim().t;
        let link = live.link();
        assert!(link.contains("&at=1.016:s=70&"), "{start:?}: {link}");
        assert_eq!(live.scenario().timeline.len(), 6, "{start:?}: {link}");

        let mut fresh = Session::from_link(&format!("http://127.0.0.1:8080/#{link}"));
        assert!(fresh.warnings().is_empty(), "{:?}", fresh.warnings());
        assert_eq!(fresh.scenario(), live.scenario(), "{start:?}");
        fresh.run_to(t);
        assert_eq!(fresh.sim().t, t);
        assert_eq!(fresh.settings(), live.settings(), "{start:?}");
        assert_eq!(
            digest_since(&fresh, t - 11.0),
            digest_since(&live, t - 11.0),
            "{start:?}: the same run"
        );
        assert_eq!(fresh.link(), link);
        let f = live.finish_fingerprint();
        assert!(f.is_some());
        assert_eq!(
            fresh.finish_fingerprint(),
            f,
            "{start:?}: the same fingerprint"
        );
    }
}

#[test]
fn a_late_change_changes_the_fingerprint_and_reset_starts_afresh() {
    let mut s = Session::new();
    play(&mut s, &[], 12.0);
    let before = s.finish_fingerprint().unwrap();
    s.apply(Command::SetSpeed { speed: 41.0 });
    assert_eq!(s.fingerprint(), None, "recomputed for the new timeline");
    let after = s.finish_fingerprint().unwrap();
    assert_ne!(before, after);
    s.apply(Command::SetRule {
        path: PathId::Rule4,
        on: false,
    });
    s.apply(Command::Reset);
    assert_eq!(s.sim().t, 0.0);
    assert!(s.scenario().timeline.is_empty());
    assert_eq!(
        s.scenario().speed,
        41.0,
        "restarted from the settings in force"
    );
    assert!(!s.scenario().coordination.rule4.enabled);
    assert_eq!(s.link(), "v2&s=41&off=4");
}

#[test]
fn bad_values_are_clamped_and_said() {
    let mut s = Session::new();
    s.apply(Command::SetSpeed { speed: 900.0 });
    assert_eq!(s.settings().speed, 100.0);
    assert!(s.status().contains("speed"), "{}", s.status());
    s.apply(Command::SetGain {
        path: PathId::Rule1Contra,
        gain: f64::NAN,
    });
    assert!(s.status().contains("gain"), "{}", s.status());
    assert!(s.settings().coordination.rule1_contra.gain.is_finite());
    s.apply(Command::SetRate { rate: 99.0 });
    assert_eq!(s.clock().rate, 4.0);
    s.apply(Command::SetTerrain {
        terrain: Terrain::Obstacle {
            x0: 60.0,
            length: 20.0,
            height: 99.0,
        },
    });
    assert!(s.status().contains("terrain.height"), "{}", s.status());
    assert!(s.scenario().validate().is_ok());
    s.apply(Command::OpenLink {
        link: "#v2&s=abc&at=1:s=fast".into(),
    });
    assert_eq!(s.warnings().len(), 2, "{:?}", s.warnings());
    assert_eq!(s.scenario(), &Scenario::default());
    s.apply(Command::ApplyPreset { id: "nope".into() });
    assert!(s.status().contains("nope"));
    s.advance(f64::NAN);
    s.advance(-1.0);
    assert_eq!(s.sim().t, 0.0);
}

#[test]
fn the_windows_stay_bounded_over_a_long_walk() {
    let mut s = Session::new();
    s.apply(Command::ShowFootprints { on: true });
    for _ in 0..10 {
        s.fast_forward(60.0);
    }
    assert!((s.sim().t - 600.0).abs() < 1e-6);
    let kept = s.history().samples.len() as f64;
    assert!(kept <= 1.1 * HISTORY / SAMPLE + 2.0, "{kept} samples kept");
    assert!(s.history().samples[0].t <= s.sim().t - HISTORY);
    let window = s.window_samples();
    assert!(
        (window.len() as f64 - 600.0).abs() <= 1.0,
        "{}",
        window.len()
    );
    assert_eq!(s.footprints().len(), carausius_session::FOOTPRINTS);
    let csv = s.csv();
    assert_eq!(csv.lines().count(), 6002, "header and 60 s of samples");
    let m = s.metrics().unwrap();
    assert!(m.swing_duration > 0.0);
}

#[test]
/// The page's sweep, spread over frames, gives each point the figures of `sim::sweep::SweepRun`,
/// the run the CLI's and Python's sweeps make of each grid point (`carausius_batch`).
fn the_page_sweep_measures_what_a_grid_point_of_the_cli_sweep_measures() {
    let mut s = Session::new();
    s.apply(Command::ApplyPreset { id: "fig3b".into() });
    s.apply(Command::ToggleSweep);
    let mut frames = 0;
    while !s.sweep().unwrap().done() {
        s.advance(FRAME);
        frames += 1;
        assert!(frames < 100_000);
    }
    assert!(frames > 10, "spread over frames: {frames}");
    let points = s.sweep().unwrap().points();
    assert_eq!(points.len(), 10);
    let mut base = s.scenario().clone();
    base.duration = 20.0;
    for p in [points[0].clone(), points[9].clone()] {
        let m = SweepRun::run(&base, p.speed, 5.0).unwrap();
        assert_eq!((m.swing_duration, m.tcs), (p.swing, p.tcs), "{}", p.speed);
    }
    assert!(s.sweep_svg().unwrap().contains("<svg"));
}

#[test]
fn commands_have_a_text_form_for_lessons() {
    for (_, c) in script() {
        let json = serde_json::to_string(&c).unwrap();
        let back: Command = serde_json::from_str(&json).unwrap();
        assert_eq!(back, c, "{json}");
    }
    let c: Command = serde_json::from_str(r#"{"command":"hold","leg":"R2","duration":0.5}"#)
        .expect("a hand-written command");
    assert_eq!(
        c,
        Command::Hold {
            leg: LegId::R2,
            duration: 0.5
        }
    );
}

#[test]
fn the_load_switch_is_a_change_that_the_link_replays_and_reset_keeps() {
    use carausius_sim::EventKind;
    // Rule 1 off at 20 mm/s: legs are held by their load (`tests/rules.rs`) until the load
    // condition is switched off at 6 s; after that none is, and neighbours of one side swing
    // together (as the page's e2e test `the load switch …` expects, made the same way).
    let mut live = Session::from_link("v2&s=20&off=1");
    live.run_to(6.0);
    assert!(
        live.metrics().unwrap().load_holds > 0,
        "held before the switch"
    );
    live.apply(Command::SetLoad { on: false });
    assert_eq!(live.link(), "v2&s=20&off=1&at=6:load=off");
    live.run_to(12.0);
    assert!(!live.settings().step.load_gate.enabled);
    let m = live.metrics().unwrap();
    assert_eq!(
        m.load_holds,
        0,
        "none held in the last {} s",
        carausius_session::WINDOW
    );
    assert!(m.ipsilateral_overlaps > 0, "{m:?}");
    let held_after = live
        .history()
        .events
        .iter()
        .filter(|e| e.kind == EventKind::LoadHeld && e.t >= 6.0)
        .count();
    assert_eq!(held_after, 0);

    let link = live.link();
    let mut fresh = Session::from_link(&link);
    assert!(fresh.warnings().is_empty(), "{:?}", fresh.warnings());
    fresh.run_to(live.sim().t);
    assert_eq!(fresh.settings(), live.settings());
    assert_eq!(digest_since(&fresh, 0.0), digest_since(&live, 0.0));

    // Reset restarts from the settings in force: the load condition stays off.
    live.apply(Command::Reset);
    assert_eq!(live.link(), "v2&s=20&off=1&load=off");
    live.apply(Command::SetLoad { on: true });
    assert!(live.settings().step.load_gate.enabled);
    let c: Command = serde_json::from_str(r#"{"command":"set_load","on":false}"#).unwrap();
    assert_eq!(c, Command::SetLoad { on: false });
}

/// The live plots show a readable number of steps at every speed: from 50 mm/s up, where six
/// seconds would crowd a fast tripod's steps together (18 of them at 100 mm/s), the window
/// narrows with speed (see `plot_window`) and holds 6 to 16 steps of every leg (a step cycle
/// at least 41 px wide of the step pattern's 664; the default walk at 40 mm/s shows 13), from
/// several seeds.
#[test]
fn the_plots_show_a_readable_number_of_steps_at_every_speed() {
    let (_, top) = carausius_sim::controls::SPEED.range;
    let mut counts = Vec::new();
    let mut speed = 50.0;
    while speed <= top {
        for seed in [21, 22, 23] {
            let mut s = Session::from_link(&format!("v2&s={speed}&seed={seed}"));
            s.fast_forward(12.0);
            for leg in LegId::ALL {
                let n = s
                    .window_events()
                    .iter()
                    .filter(|e| e.leg == leg && e.kind == carausius_sim::EventKind::LiftOff)
                    .count();
                assert!(
                    (6..=16).contains(&n),
                    "{speed} mm/s, seed {seed}: {leg} steps {n} times in {} s",
                    s.plot_span()
                );
                counts.push(n);
            }
        }
        speed += 10.0;
    }
    println!(
        "steps of a leg in the window: {} to {}",
        counts.iter().min().unwrap(),
        counts.iter().max().unwrap()
    );
}

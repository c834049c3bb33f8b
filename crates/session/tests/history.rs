//! Going back through the history: the moment shown is the run's state then, bit for bit;
//! going on from it is the run of the truncated timeline; back to live is the live run as it
//! was; and the history stays bounded however long the walk.

use carausius_session::{Command, HISTORY, SAMPLE, Session};
use carausius_sim::coordination::PathId;
use carausius_sim::{LegId, Sample, Simulation, presets};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

mod common;
use common::{FRAME, play};

/// Changes of every kind, spread over the run.
fn script() -> Vec<(f64, Command)> {
    vec![
        (2.003, Command::SetSpeed { speed: 60.0 }),
        (
            4.5,
            Command::Hold {
                leg: LegId::R2,
                duration: 0.8,
            },
        ),
        (
            6.2,
            Command::SetRule {
                path: PathId::Rule2,
                on: false,
            },
        ),
        (
            9.1,
            Command::SetGain {
                path: PathId::Rule3,
                gain: 0.3,
            },
        ),
        (
            11.0,
            Command::SetRule {
                path: PathId::Rule2,
                on: true,
            },
        ),
        (13.4, Command::SetSpeed { speed: 30.0 }),
    ]
}

/// The whole state, every number in its shortest round-trip form.
fn bits(sim: &Simulation) -> String {
    format!("{sim:?}")
}

/// Sessions of several experiments, with the script's changes: the default walk, two presets
/// and a random one.
fn sessions() -> Vec<Session> {
    let mut out = Vec::new();
    for start in [
        Command::Reset,
        Command::ApplyPreset { id: "fig4a".into() },
        Command::ApplyPreset { id: "fig5".into() },
        Command::OpenLink {
            link: carausius_sim::link::encode(&presets::random(7)),
        },
    ] {
        let mut s = Session::new();
        s.apply(start);
        out.push(s);
    }
    out
}

#[test]
fn the_moment_shown_is_the_runs_state_then_bit_for_bit() {
    // In the wasm debug build (a hundred times slower) the first experiment only.
    let n = if cfg!(target_arch = "wasm32") { 1 } else { 4 };
    for mut s in sessions().into_iter().take(n) {
        play(&mut s, &script(), 20.0);
        let live = bits(s.sim());
        let dt = s.settings().dt;
        // Moments across the whole run, in an order that goes back and forth (as a drag
        // does), and the two ends.
        let mut moments: Vec<f64> = (0..40)
            .map(|i| (i * 17 % 40) as f64 * 0.5 + 0.013)
            .collect();
        moments.extend([0.0, s.sim().t]);
        // The run's state at each of those moments, from one fresh replay of its experiment.
        let mut steps: Vec<u64> = moments
            .iter()
            .map(|t| ((t / SAMPLE).round() * SAMPLE / dt).round() as u64)
            .map(|k| k.min(s.sim().step_index()))
            .collect();
        steps.sort();
        let mut then = std::collections::BTreeMap::new();
        let mut sim = Simulation::new(s.scenario()).unwrap();
        for k in steps {
            while sim.step_index() < k {
                sim.step();
            }
            then.insert(k, bits(&sim));
        }
        for t in moments {
            s.apply(Command::Scrub { t });
            assert!(s.scrubbing());
            let shown = s.shown();
            // The nearest sample's moment.
            let want = (t / SAMPLE).round() * SAMPLE;
            assert!(
                (shown.t - want.min(s.sim().t)).abs() < dt / 2.0,
                "{t}: {}",
                shown.t
            );
            assert_eq!(bits(shown), then[&shown.step_index()], "t = {t}");
            // The plots' window ends at the sample recorded live at that moment.
            let recorded = s.window_samples().last().unwrap();
            assert_eq!(*recorded, Sample::of(shown), "t = {t}");
            assert!(s.window_events().iter().all(|e| e.t < shown.t));
            assert!(s.status().starts_with("Viewing t = "), "{}", s.status());
        }
        // The live run was left alone.
        assert_eq!(bits(s.sim()), live);
    }
}

// Natively only, as the ten minutes below: several minutes in the wasm debug build, and the logic
// is the same on both; that the moments shown have the same bits in wasm is the first test's.
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn going_on_from_a_moment_is_the_run_of_the_truncated_timeline() {
    let mut checked = 0;
    for mut s in sessions() {
        play(&mut s, &script(), 16.0);
        let before = s.scenario().timeline.len();
        // Between changes, exactly at one (6.2 s: the change at that moment is kept, as it had
        // not acted yet), and before all.
        for (k, t) in [7.73, 6.2, 1.0].into_iter().enumerate() {
            let mut s = Session::from_link(&s.link());
            s.fast_forward(16.0);
            s.apply(Command::Scrub { t });
            let at = s.shown_time();
            s.apply(Command::GoOn);
            assert!(!s.scrubbing() && s.clock().playing);
            assert_eq!(s.sim().t, at);
            let timeline = &s.scenario().timeline;
            assert!(timeline.iter().all(|i| i.t <= at + 1e-9), "{timeline:?}");
            assert!(timeline.len() < before, "{t}: nothing dropped");
            // Changes made from there on are the new run's.
            if k == 0 {
                s.apply(Command::SetSpeed { speed: 80.0 });
            }
            s.fast_forward(9.0);
            let mut fresh = Session::from_link(&s.link());
            fresh.fast_forward(s.sim().t);
            assert_eq!(bits(s.sim()), bits(fresh.sim()), "{t}");
            let from = s.sim().t - 15.0;
            assert_eq!(
                s.history().since(from).digest(),
                fresh.history().since(from).digest()
            );
            assert_eq!(s.finish_fingerprint(), fresh.finish_fingerprint());
            assert_eq!(
                s.finish_fingerprint(),
                carausius_sim::Trace::fingerprint(s.scenario()).ok()
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 12);
}

#[test]
fn a_change_while_viewing_the_past_is_made_at_the_moment_shown() {
    let mut s = Session::new();
    play(&mut s, &script(), 16.0);
    s.apply(Command::Scrub { t: 5.0 });
    s.apply(Command::Hold {
        leg: LegId::L2,
        duration: 0.5,
    });
    assert!(!s.scrubbing());
    let last = s.scenario().timeline.last().unwrap();
    assert_eq!(last.t, 5.0);
    assert!(s.scenario().timeline.iter().all(|i| i.t <= 5.0));
    s.fast_forward(3.0);
    let mut fresh = Session::from_link(&s.link());
    fresh.fast_forward(s.sim().t);
    assert_eq!(bits(s.sim()), bits(fresh.sim()));
}

#[test]
fn back_to_live_is_the_live_run_as_it_was() {
    for playing in [true, false] {
        let mut s = Session::new();
        let mut twin = Session::new();
        for x in [&mut s, &mut twin] {
            play(x, &script(), 14.0);
            if !playing {
                x.apply(Command::Pause);
            }
        }
        let live = bits(s.sim());
        let digest = s.history().digest();
        for t in [3.0, 12.5, 7.0, -5.0, 1e9] {
            s.apply(Command::Scrub { t });
        }
        s.apply(Command::Step);
        s.apply(Command::Live);
        assert!(!s.scrubbing());
        assert_eq!(s.clock().playing, playing);
        assert_eq!(bits(s.sim()), live);
        assert_eq!(bits(s.shown()), live);
        assert_eq!(s.history().digest(), digest);
        assert!(s.status().starts_with("back to live"));
        // ... and walks on as if it had never been left.
        s.apply(Command::Play);
        twin.apply(Command::Play);
        for x in [&mut s, &mut twin] {
            play(x, &[], 16.0);
        }
        assert_eq!(bits(s.sim()), bits(twin.sim()));
    }
    // Play while viewing the past also returns to live (and plays).
    let mut s = Session::new();
    s.fast_forward(5.0);
    s.apply(Command::Scrub { t: 2.0 });
    assert!(!s.clock().playing);
    s.apply(Command::TogglePlay);
    assert!(!s.scrubbing() && s.clock().playing);
    assert_eq!(s.shown_time(), s.sim().t);
}

#[test]
fn a_moment_beyond_the_history_is_clamped_with_a_note() {
    let mut s = Session::new();
    s.fast_forward(70.0);
    let (first, last) = s.history_range();
    assert!(last - first >= HISTORY, "{first} {last}");
    assert!(first > 0.0);
    s.apply(Command::Scrub { t: 1.0 });
    assert_eq!(s.shown_time(), first);
    assert!(s.status().contains("only the last 60 s"), "{}", s.status());
    // The moments shown are the samples recorded live then.
    let recorded = |s: &Session, t: f64| {
        let k = s.history().samples.partition_point(|x| x.t < t - 1e-9);
        s.history().samples[k]
    };
    assert_eq!(Sample::of(s.shown()), recorded(&s, first));
    s.apply(Command::Scrub { t: 200.0 });
    assert_eq!(s.shown_time(), last);
    assert!(s.status().contains("not happened yet"), "{}", s.status());
    s.apply(Command::Scrub { t: f64::NAN });
    assert_eq!(s.shown_time(), last);
    assert!(s.status().contains("no moment"), "{}", s.status());
    // A moment in the middle of the minute kept, and the step forward from it.
    s.apply(Command::Scrub { t: 50.004 });
    assert_eq!(s.shown().step_index(), 50_000);
    assert_eq!(Sample::of(s.shown()), recorded(&s, 50.0));
    s.apply(Command::Step);
    assert_eq!(s.shown().step_index(), 50_050);
    assert_eq!(Sample::of(s.shown()), recorded(&s, 50.05));
    // Going on, or anything that restarts, leaves the past.
    s.apply(Command::Reset);
    assert!(!s.scrubbing() && s.sim().t == 0.0);
    // Commands that do not change the walk keep the moment shown; GoOn and Live outside of
    // scrubbing do nothing.
    s.apply(Command::GoOn);
    s.apply(Command::Live);
    assert!(!s.scrubbing());
}

#[cfg(not(target_arch = "wasm32"))]
#[test]
fn the_history_stays_bounded_over_ten_minutes() {
    let mut s = Session::new();
    s.apply(Command::SetSpeed { speed: 80.0 });
    let mut bytes = Vec::new();
    for minute in 1..=10 {
        s.fast_forward(60.0);
        // A frame's worth too, so that the recorder's batches are not always aligned.
        s.advance(FRAME);
        assert!(s.snapshots() <= 70, "{}", s.snapshots());
        assert!(s.history().samples.len() <= 6700);
        bytes.push(s.history_bytes());
        if minute == 5 {
            s.apply(Command::Scrub { t: 250.0 });
            s.apply(Command::Live);
        }
    }
    println!(
        "history bytes at 1..10 min: {bytes:?}; snapshots {}; a Simulation is {} bytes",
        s.snapshots(),
        std::mem::size_of::<Simulation>()
    );
    let (lo, hi) = (
        bytes[1..].iter().min().unwrap(),
        bytes.iter().max().unwrap(),
    );
    assert!(*hi as f64 <= *lo as f64 * 1.05, "{bytes:?}");
    assert!(*hi < 16 << 20, "{bytes:?}");
}

#[test]
fn keys_on_the_timeline_move_the_moment_shown() {
    let mut s = Session::new();
    s.fast_forward(20.0);
    let (first, last) = s.history_range();
    let key = |s: &mut Session, k: &str, shift: bool| {
        let c = s.scrub_key(k, shift).expect("a key of the slider");
        s.apply(c);
        s.shown_time()
    };
    assert!(s.history_text().contains("live"));
    assert!((key(&mut s, "ArrowLeft", false) - (last - 0.1)).abs() < 1e-9);
    assert!((key(&mut s, "ArrowLeft", true) - (last - 1.1)).abs() < 1e-9);
    assert!((key(&mut s, "PageDown", false) - (last - 6.1)).abs() < 1e-9);
    assert!((key(&mut s, "ArrowRight", false) - (last - 6.0)).abs() < 1e-9);
    assert_eq!(key(&mut s, "Home", false), first);
    assert_eq!(key(&mut s, "ArrowLeft", false), first);
    assert_eq!(key(&mut s, "End", false), last);
    assert_eq!(key(&mut s, "PageUp", false), last);
    assert!(s.history_text().contains("viewing the past"));
    assert!(s.scrub_key("x", false).is_none());
    // The timeline's cursor is at the moment shown.
    s.apply(Command::Scrub { t: 15.0 });
    assert!(
        s.timeline_svg()
            .contains(r#"class="history-cursor" data-t="15.000""#)
    );
}

#[test]
fn both_insects_of_a_comparison_go_back_and_on_together() {
    use carausius_session::compare::{self, Side};
    let mut a = Session::new();
    let mut b = compare::begin(&mut a);
    compare::apply(
        &mut a,
        &mut b,
        Side::B,
        Command::SetRule {
            path: PathId::Rule1,
            on: false,
        },
    );
    while a.sim().t < 10.0 {
        compare::advance(&mut a, &mut b, FRAME);
    }
    compare::apply(&mut a, &mut b, Side::A, Command::Scrub { t: 4.0 });
    assert!(a.scrubbing() && b.scrubbing());
    assert_eq!((a.shown_time(), b.shown_time()), (4.0, 4.0));
    compare::apply(&mut a, &mut b, Side::A, Command::GoOn);
    assert_eq!((a.sim().t, b.sim().t), (4.0, 4.0));
    assert!(a.clock().playing && b.clock().playing);
    // B keeps its own experiment's change, made before that moment.
    assert!(b.link().contains("off=1"), "{}", b.link());
}

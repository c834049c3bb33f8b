//! Compare mode, lessons and the step pattern in words, driven natively as the page drives them.

use carausius_session::compare::{self, Side};
use carausius_session::lesson::{self, Lesson, Place};
use carausius_session::{Command, Session, describe};
use carausius_sim::coordination::PathId;
use carausius_sim::link;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

const FRAME: f64 = 1.0 / 60.0;

fn play_both(a: &mut Session, b: &mut Session, until: f64) {
    while a.sim().t < until {
        compare::advance(a, b, FRAME);
    }
}

fn digest(s: &Session) -> u64 {
    s.history().since(0.0).digest()
}

/// Rule 1 off on B, mid-run and from the start, over several seeds: A walks exactly as it
/// would alone, B differs, both share one clock, and the link reopens both runs.
#[test]
fn compare_changes_only_b_and_its_link_reopens_both() {
    for seed in [2, 7, 11] {
        let mut a = Session::new();
        a.apply(Command::SetSeed { seed });
        let mut b = compare::begin(&mut a);
        play_both(&mut a, &mut b, 2.0);
        for path in [PathId::Rule1, PathId::Rule1Contra] {
            compare::apply(
                &mut a,
                &mut b,
                Side::B,
                Command::SetRule { path, on: false },
            );
        }
        compare::apply(
            &mut a,
            &mut b,
            Side::Both,
            Command::SetSpeed { speed: 50.0 },
        );
        play_both(&mut a, &mut b, 14.0);
        assert_eq!(a.sim().t, b.sim().t, "one clock");
        // A alone with A's own timeline (the speed change) walks as A did.
        let mut solo = Session::from_link(&a.link());
        solo.fast_forward(a.sim().t);
        assert_eq!(
            digest(&solo),
            digest(&a),
            "seed {seed}: A is unchanged by B"
        );
        assert_ne!(digest(&a), digest(&b), "seed {seed}: B differs");
        assert!(compare::difference(&a, &b).contains("B:"));
        let link = compare::link(&a, &b);
        assert!(link.contains(compare::JOIN));
        let (mut a2, b2) = compare::open(&format!("https://host/page/#{link}"));
        let mut b2 = b2.expect("a comparison link opens B");
        play_both(&mut a2, &mut b2, a.sim().t);
        assert_eq!(digest(&a2), digest(&a), "seed {seed}: A reopens");
        assert_eq!(digest(&b2), digest(&b), "seed {seed}: B reopens");
        assert_eq!(link::part(&link, link::Insect::B), b.link());
        assert_eq!(link::part(&link, link::Insect::A), a.link());
    }
}

#[test]
fn a_restart_of_one_side_restarts_both_and_the_clock_is_shared() {
    let mut a = Session::new();
    let mut b = compare::begin(&mut a);
    play_both(&mut a, &mut b, 3.0);
    compare::apply(&mut a, &mut b, Side::B, Command::Reset);
    assert_eq!((a.sim().t, b.sim().t), (0.0, 0.0));
    compare::apply(&mut a, &mut b, Side::A, Command::Pause);
    assert!(!b.clock().playing, "pause is for both");
    compare::apply(&mut a, &mut b, Side::B, Command::SetRate { rate: 2.0 });
    assert_eq!(a.clock().rate, 2.0);
    compare::apply(&mut a, &mut b, Side::A, Command::Step);
    assert_eq!(a.sim().t, b.sim().t);
    assert_eq!("b".parse::<Side>(), Ok(Side::B));
    assert!("c".parse::<Side>().is_err());
    assert_eq!(compare::split("v2&s=40"), ("v2&s=40", None));
}

#[test]
fn every_lesson_file_reads_and_sets_up_its_steps() {
    assert!(!lesson::FILES.is_empty());
    for (name, text) in lesson::FILES {
        let l = Lesson::parse(text).unwrap_or_else(|e| panic!("lessons/{name}.json: {e}"));
        assert_eq!(&l.id, name, "a lesson's id is its file name");
        for (k, step) in l.steps.iter().enumerate() {
            let (mut a, mut b) = (Session::new(), None);
            step.set_up(&mut a, &mut b);
            assert!(
                a.status().is_empty(),
                "{name} step {}: {}",
                k + 1,
                a.status()
            );
            assert!(
                a.warnings().is_empty(),
                "{name} step {}: {:?}",
                k + 1,
                a.warnings()
            );
            assert_eq!(a.sim().t, 0.0);
            if let Some(p) = &step.preset {
                assert_eq!(a.preset().map(|p| p.id), Some(p.as_str()));
            }
            assert_eq!(b.is_some(), step.b.is_some());
            if let Some(b) = &b {
                assert!(
                    b.warnings().is_empty(),
                    "{name} step {}: B {:?}",
                    k + 1,
                    b.warnings()
                );
                assert_ne!(a.link(), b.link(), "a comparison compares something");
            }
            assert!(!step.watching(step.watch_at - 0.01) && step.watching(step.watch_at));
        }
    }
    let paper = lesson::find("paper").expect("the paper's lesson");
    assert!(paper.len() >= 6);
}

#[test]
fn a_place_in_a_lesson_travels_in_the_query() {
    let p = Place::from_query("?lesson=paper&step=3").expect("step 3");
    assert_eq!(p.step, 2);
    assert_eq!(p.query(), "lesson=paper&step=3");
    assert_eq!(Place::from_query(&p.query()), Some(p.clone()));
    let last = Place::from_query("lesson=paper&step=999").unwrap();
    assert_eq!(
        last.step,
        last.lesson.len() - 1,
        "out of range: the nearest step"
    );
    assert_eq!(Place::from_query("lesson=paper&step=x").unwrap().step, 0);
    assert!(Place::from_query("lesson=nope").is_none());
    assert!(Place::from_query("embed").is_none());
    let mut q = Place::from_query("lesson=paper").unwrap();
    assert!(!q.go(-1));
    assert!(q.go(1));
    assert_eq!(q.progress(), format!("step 2 of {}", q.lesson.len()));
}

#[test]
fn bad_lesson_files_say_why() {
    for (text, why) in [
        ("{", "EOF"),
        (
            r#"{"id":"x","title":"t","goal":"g","minutes":5,"steps":[]}"#,
            "no steps",
        ),
        (
            r#"{"id":"x","title":"t","goal":"g","minutes":5,"steps":[{"title":"a","question":"q","preset":"nope","watch":"w","seen":"s"}]}"#,
            "no preset nope",
        ),
        (
            r#"{"id":"x","title":"t","goal":"g","minutes":5,"steps":[{"title":"a","question":"q","watch":"w","seen":"s"}]}"#,
            "either a preset or a link",
        ),
        (
            r#"{"id":"x","title":"t","goal":"g","minutes":5,"steps":[{"title":"a","question":"q","link":"v2","watch_at":-1,"watch":"w","seen":"s"}]}"#,
            "watch_at",
        ),
    ] {
        let e = Lesson::parse(text).unwrap_err();
        assert!(e.contains(why), "{text}: {e}");
    }
}

/// The text alternative names the gait the metrics name, and every leg once, over speeds and
/// seeds of the whole range where the model walks.
#[test]
fn the_step_pattern_in_words_names_the_gait_and_every_leg() {
    let mut tripods = 0;
    for speed in [20.0, 40.0, 60.0, 80.0, 100.0] {
        for seed in [3, 4] {
            let mut s = Session::new();
            s.apply(Command::SetSeed { seed });
            s.apply(Command::SetSpeed { speed });
            s.fast_forward(12.0);
            let m = s.metrics().expect("metrics");
            let text = s.step_pattern_text();
            assert!(text.starts_with(&format!("{} gait", m.gait)), "{text}");
            let order = describe::lift_order(m);
            let legs: Vec<&str> = order.iter().flat_map(|g| g.split(' ')).collect();
            let mut sorted = legs.clone();
            sorted.sort();
            assert_eq!(
                sorted,
                ["L1", "L2", "L3", "R1", "R2", "R3"],
                "{speed} mm/s: {text}"
            );
            if m.gait == "tripod" {
                tripods += 1;
                assert_eq!(order.len(), 2, "a tripod lifts in two groups: {text}");
            }
        }
    }
    assert!(tripods > 0, "the fast walks are tripods");
}

/// The paper's lesson's step on rule 1 with the load condition off shows what its text says:
/// A (every rule) keeps its wave, B (rule 1 off) lifts neighbours of one side together and
/// loses its support for moments, from the moment to watch on.
#[test]
fn rule_1_with_the_load_condition_off_shows_neighbours_swinging_together() {
    let paper = lesson::find("paper").expect("the paper's lesson");
    let step = paper
        .steps
        .iter()
        .find(|s| s.b.as_deref().is_some_and(|b| b.contains("load=off")))
        .expect("a step with the load condition off");
    let mut a = Session::new();
    let mut b = None;
    step.set_up(&mut a, &mut b);
    let mut b = b.expect("a comparison");
    assert!(!a.settings().step.load_gate.enabled && !b.settings().step.load_gate.enabled);
    // The page's e2e lesson test reads the links back as the step writes them.
    assert_eq!(Some(a.link()), step.link);
    assert_eq!(Some(b.link()), step.b);
    play_both(&mut a, &mut b, step.watch_at + 4.0);
    let (ma, mb) = (a.metrics().unwrap(), b.metrics().unwrap());
    assert_eq!(ma.ipsilateral_overlaps, 0, "A: {ma:?}");
    assert_eq!(ma.support_losses, 0, "A: {ma:?}");
    assert!(mb.ipsilateral_overlaps > 0, "B: {mb:?}");
    assert!(mb.support_losses > 0, "B: {mb:?}");
    assert_eq!(mb.load_holds, 0);
}

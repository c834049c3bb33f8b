//! The page's behaviour without a browser: commands in, views out. The e2e suite checks only
//! that the document and the GPU follow the view.

use carausius_session::compare::Side;
use carausius_session::page::{
    self, BUTTONS, INPUTS, Input, NUMBERS, Page, PageCommand, PageView, Prop, RULE_INPUTS,
    Renderer, Value,
};
use carausius_session::{Command, lesson};
use carausius_sim::coordination::PathId;
use carausius_sim::{LegId, Terrain, controls};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

const FRAME: f64 = 1.0 / 60.0;

fn input(p: &mut Page, id: &str, value: Input) {
    p.apply(PageCommand::Input {
        id: id.into(),
        value,
    });
}

fn frames(p: &mut Page, n: usize) {
    for _ in 0..n {
        p.frame(FRAME);
    }
}

fn value(v: &PageView, id: &str) -> Value {
    v.get(id, Prop::Value).cloned().expect(id)
}

#[test]
fn the_controls_give_their_commands_and_show_what_is_in_force() {
    let mut p = Page::default();
    input(&mut p, "speed", Input::Number(60.0));
    assert_eq!(p.a().sim().speed(), 60.0);
    let v = p.view();
    assert_eq!(value(&v, "speed"), Value::Number(60.0));
    assert_eq!(v.text_of("speed-value"), "60 mm/s");
    input(&mut p, "speed", Input::Number(250.0));
    assert_eq!(p.a().sim().speed(), controls::SPEED.range.1);
    assert!(
        p.view().text_of("status").contains("speed"),
        "a clamp says so"
    );
    // A rule path off, its gain; the load condition.
    input(&mut p, "rule2-contra", Input::Checked(false));
    input(&mut p, "gain-rule4", Input::Number(0.5));
    input(&mut p, "load", Input::Checked(false));
    let now = p.a().settings();
    assert!(!now.coordination.path(PathId::Rule2Contra).enabled);
    assert_eq!(now.coordination.path(PathId::Rule4).gain, 0.5);
    assert!(!now.step.load_gate.enabled);
    let v = p.view();
    assert_eq!(
        v.get("rule2-contra", Prop::Checked),
        Some(&Value::Bool(false))
    );
    assert_eq!(v.get("rule2", Prop::Checked), Some(&Value::Bool(true)));
    // Every numeric input takes its range and step from its control.
    for (id, c) in NUMBERS {
        assert_eq!(
            v.get(id, Prop::Attr("max")),
            Some(&Value::Text(c.range.1.to_string()))
        );
        assert_eq!(
            v.get(id, Prop::Attr("step")),
            Some(&Value::Text(c.step.to_string()))
        );
    }
}

#[test]
fn terrain_fields_change_one_value_of_the_ground_in_force() {
    let mut p = Page::default();
    let v = p.view();
    assert_eq!(
        v.get("terrain-x0", Prop::Disabled),
        Some(&Value::Bool(true))
    );
    input(&mut p, "terrain", Input::Text("obstacle".into()));
    let obstacle = |p: &Page| match p.a().settings().terrain {
        Terrain::Obstacle { x0, length, height } => (x0, length, height),
        ref t => panic!("{t:?}"),
    };
    assert_eq!(
        obstacle(&p),
        (
            controls::TERRAIN_X0.default,
            controls::TERRAIN_LENGTH.default,
            controls::OBSTACLE_HEIGHT.default
        )
    );
    input(&mut p, "terrain-x0", Input::Number(42.0));
    input(&mut p, "terrain-size", Input::Number(2.5));
    assert_eq!(obstacle(&p), (42.0, controls::TERRAIN_LENGTH.default, 2.5));
    let v = p.view();
    assert_eq!(
        v.get("terrain-x0", Prop::Disabled),
        Some(&Value::Bool(false))
    );
    assert_eq!(v.text_of("terrain-size-name"), "height");
    assert_eq!(p.a().sim().t, 0.0, "a change of ground restarts the walk");
    input(&mut p, "terrain", Input::Text("hole".into()));
    assert!(
        matches!(
            p.a().settings().terrain,
            Terrain::Hole {
                x0: 42.0,
                depth: 2.5,
                ..
            }
        ),
        "the fields it shares keep their values"
    );
}

#[test]
fn a_hold_takes_the_leg_and_the_duration_of_the_controls() {
    let mut p = Page::default();
    frames(&mut p, 60);
    input(&mut p, "hold-duration", Input::Number(1.5));
    input(&mut p, "leg", Input::Text("L2".into()));
    p.apply(PageCommand::HoldChosen);
    frames(&mut p, 60);
    let holds = &p.a().settings().holds;
    assert_eq!(holds.len(), 1, "{}", p.view().text_of("status"));
    assert_eq!((holds[0].leg, holds[0].duration), (LegId::L2, 1.5));
    assert_eq!(value(&p.view(), "hold-duration"), Value::Number(1.5));
}

#[test]
fn a_link_s_warnings_go_with_the_first_change_and_come_back_with_the_next_link() {
    let mut p = Page::default();
    p.apply(PageCommand::OpenLink("v2&s=fast&zz=1".into()));
    assert!(!p.view().is_hidden("warning-box"));
    assert!(p.view().text_of("warning").contains("s="));
    p.apply(PageCommand::Walk(Command::TogglePlay));
    frames(&mut p, 5);
    assert!(!p.view().is_hidden("warning-box"), "watching keeps them");
    input(&mut p, "speed", Input::Number(30.0));
    assert!(p.view().is_hidden("warning-box"), "a change dismisses them");
    p.apply(PageCommand::OpenLink("v2&s=fast".into()));
    assert!(!p.view().is_hidden("warning-box"));
    p.apply(PageCommand::DismissWarnings);
    assert!(p.view().is_hidden("warning-box"));
}

#[test]
fn plots_are_drawn_in_turn_and_all_at_once_after_a_restart() {
    let mut p = Page::default();
    let first = p.view();
    for plot in page::Plot::ALL {
        let svg = first
            .get(plot.id(), Prop::Plot)
            .and_then(Value::text)
            .unwrap();
        assert!(svg.starts_with("<svg"), "{plot:?} drawn at once");
    }
    // Each frame redraws at most one plot; within a few frames the step pattern is new again.
    let mut last = p.view();
    let mut redrawn = Vec::new();
    for _ in 0..30 {
        p.frame(FRAME);
        let v = p.view();
        let changed: Vec<_> = page::Plot::ALL
            .into_iter()
            .filter(|plot| v.get(plot.id(), Prop::Plot) != last.get(plot.id(), Prop::Plot))
            .collect();
        assert!(changed.len() <= 1, "{changed:?}");
        redrawn.extend(changed);
        last = v;
    }
    for plot in [
        page::Plot::StepPattern,
        page::Plot::Tarsus,
        page::Plot::Angles,
    ] {
        assert!(redrawn.contains(&plot), "{plot:?} in {redrawn:?}");
    }
    // The timeline at most once a simulated second.
    let timeline = redrawn
        .iter()
        .filter(|p| **p == page::Plot::Timeline)
        .count();
    assert!(timeline <= 1, "{timeline}");
    // A restart draws every plot of the fresh walk.
    p.apply(PageCommand::Walk(Command::Reset));
    let v = p.view();
    assert!(v.text_of("clock").starts_with("t = 0.00 s"));
    assert_ne!(
        v.get("step-pattern", Prop::Plot),
        last.get("step-pattern", Prop::Plot)
    );
}

#[test]
fn the_link_is_written_at_most_every_link_every_of_real_time() {
    let mut p = Page::new("http://127.0.0.1:8080/");
    p.frame(FRAME);
    let first = p.view().url;
    assert!(first.starts_with("http://127.0.0.1:8080/#v2"), "{first}");
    input(&mut p, "speed", Input::Number(70.0));
    p.frame(FRAME);
    assert_eq!(p.view().url, first, "not yet");
    let mut waited = FRAME;
    while p.view().url == first {
        p.frame(FRAME);
        waited += FRAME;
        assert!(waited < 1.0, "never written");
    }
    assert!(waited >= page::LINK_EVERY - 1e-9, "{waited}");
    assert!(p.view().url.contains("s=70"));
    // Written now on asking (before a copy).
    input(&mut p, "speed", Input::Number(20.0));
    p.apply(PageCommand::WriteLink);
    assert!(p.view().url.contains("s=20"));
    assert_eq!(value(&p.view(), "link"), Value::Text(p.view().url));
}

#[test]
fn the_query_keeps_its_keys_and_the_share_link_drops_the_machine_s() {
    let base = "https://example.org/carausius/";
    let p = Page::open(base, "?embed&renderer=webgl&lesson=paper&step=2", "", false);
    assert!(p.embedded());
    assert_eq!(p.lesson().map(|l| l.step), Some(1));
    let address = p.address();
    assert!(address.starts_with(&format!(
        "{base}?embed&renderer=webgl&lesson=paper&step=2#v2"
    )));
    let v = p.view();
    let Value::Text(share) = value(&v, "share-link") else {
        panic!()
    };
    assert!(
        share.starts_with(&format!("{base}?lesson=paper&step=2#v2")),
        "{share}"
    );
    let Value::Text(code) = value(&v, "embed-code") else {
        panic!()
    };
    assert!(code.contains(&format!("{base}?embed#v2")), "{code}");
    assert_eq!(
        v.get("body", Prop::Class("embed")),
        Some(&Value::Bool(true))
    );
    let p = Page::open(base, "?projector", "", false);
    let projector = p.view().get("body", Prop::Class("projector")).cloned();
    assert_eq!(projector, Some(Value::Bool(true)));
    assert!(
        p.address().starts_with(&format!("{base}?projector#")),
        "the link keeps it"
    );
    // A link's experiment wins over the lesson's step (what its sender saw).
    let p = Page::open(base, "?lesson=paper&step=2", "#v2&s=77", false);
    assert_eq!(p.a().sim().speed(), 77.0);
    // A preset by the query; reduced motion pauses, saying why.
    let p = Page::open(base, "?preset=fig4a", "", true);
    assert_eq!(p.a().preset().map(|p| p.id), Some("fig4a"));
    assert!(!p.a().clock().playing);
    assert_eq!(
        p.view().text_of("status"),
        carausius_session::REDUCED_MOTION
    );
}

#[test]
fn keys_give_commands_but_not_while_typing_or_pressing_a_button() {
    let p = Page::default();
    let key = |k: &str, tag: &str| page::key_command(p.a(), k, tag);
    assert_eq!(key(" ", "BODY"), Some(Command::TogglePlay));
    assert_eq!(key(" ", "BUTTON"), None);
    assert_eq!(key("r", "INPUT"), None);
    assert_eq!(key("ArrowRight", "CANVAS"), Some(Command::Step));
    assert!(matches!(key("a", "DIV"), Some(Command::SetTurn { turn }) if turn > 0.0));
}

#[test]
fn compare_mode_shows_b_and_the_side_chooses_whose_controls_show() {
    let mut p = Page::default();
    p.apply(PageCommand::ToggleCompare);
    let v = p.view();
    assert!(!v.is_hidden("compare-b") && !v.is_hidden("side-label"));
    assert_eq!(
        v.get("compare", Prop::Attr("aria-pressed")),
        Some(&Value::Text("true".into()))
    );
    assert!(v.text_of("step-pattern-text").starts_with("A: "));
    assert_eq!(v.text_of("compare-difference"), "the same experiment");
    input(&mut p, "side", Input::Text("b".into()));
    assert_eq!(p.side(), Side::B);
    input(&mut p, "rule1", Input::Checked(false));
    let v = p.view();
    assert_eq!(
        v.get("rule1", Prop::Checked),
        Some(&Value::Bool(false)),
        "B's shown"
    );
    assert!(v.text_of("compare-difference").contains("B: rule 1 off"));
    assert!(p.a().settings().coordination.path(PathId::Rule1).enabled);
    input(&mut p, "side", Input::Text("a".into()));
    assert_eq!(
        p.view().get("rule1", Prop::Checked),
        Some(&Value::Bool(true))
    );
    assert!(p.fragment().contains("&vs&"));
    // The link opens both; the toggle ends it.
    let mut q = Page::default();
    q.apply(PageCommand::OpenLink(p.fragment()));
    assert!(q.b().is_some());
    q.apply(PageCommand::ToggleCompare);
    assert!(q.b().is_none() && q.view().is_hidden("compare-b"));
}

#[test]
fn a_lesson_steps_through_its_experiments() {
    let id = lesson::lessons()[0].id.clone();
    let mut p = Page::default();
    p.apply(PageCommand::OpenLesson(id.clone()));
    let v = p.view();
    assert!(!v.is_hidden("lesson-panel"));
    assert!(v.text_of("lesson-step").starts_with("step 1 of"));
    assert_eq!(
        v.get("lesson-back", Prop::Disabled),
        Some(&Value::Bool(true))
    );
    let closed = v.get("lesson-answer", Prop::CloseOn).cloned();
    p.apply(PageCommand::LessonStep(1));
    let v = p.view();
    assert!(v.text_of("lesson-step").starts_with("step 2 of"));
    assert_ne!(
        v.get("lesson-answer", Prop::CloseOn).cloned(),
        closed,
        "the answer closes"
    );
    assert!(p.address().contains(&format!("lesson={id}&step=2")));
    p.apply(PageCommand::CloseLesson);
    assert!(p.view().is_hidden("lesson-panel"));
    assert!(!p.address().contains("lesson="));
}

#[test]
fn notes_close_and_come_back_when_they_change() {
    let mut p = Page::default();
    p.apply(PageCommand::Explain {
        bbox: (0.0, 0.0, 720.0, 176.0),
        x: -50.0,
        y: -50.0,
    });
    let v = p.view();
    assert_eq!(v.text_of("why"), page::NOTHING_THERE);
    assert!(!v.is_hidden("why-box"));
    p.apply(PageCommand::CloseWhy);
    assert!(p.view().is_hidden("why-box"));
    // The readout of a rule switched off, closed until the experiment changes again.
    p.fast_forward(4.0);
    input(&mut p, "rule1", Input::Checked(false));
    p.fast_forward(2.0);
    p.frame(FRAME);
    assert!(
        !p.view().is_hidden("readout-box"),
        "{}",
        p.view().text_of("readout")
    );
    p.apply(PageCommand::CloseReadout);
    assert!(p.view().is_hidden("readout-box"));
    input(&mut p, "rule1", Input::Checked(true));
    p.fast_forward(1.0);
    assert!(!p.view().is_hidden("readout-box"));
    // The copy's note stands over the status until the next command.
    p.apply(PageCommand::Copied(true));
    assert_eq!(p.view().text_of("status"), "link copied");
    p.apply(PageCommand::Walk(Command::Pause));
    assert_ne!(p.view().text_of("status"), "link copied");
}

#[test]
fn the_3d_view_says_when_it_cannot_start() {
    let mut p = Page::default();
    assert_eq!(p.view().camera, None, "no camera before a view");
    p.apply(PageCommand::AdapterTimeout);
    let v = p.view();
    assert!(matches!(p.renderer(), Renderer::Failed(_)));
    assert!(
        v.text_of("renderer")
            .contains(&format!("{} s", page::ADAPTER_TIMEOUT))
    );
    assert!(v.is_hidden("view"));
    let mut p = Page::default();
    p.apply(PageCommand::RendererReady("WebGL2".into()));
    p.apply(PageCommand::AdapterTimeout);
    assert_eq!(p.view().text_of("renderer"), "3D view: WebGL2");
    let camera = p.view().camera.unwrap();
    p.apply(PageCommand::Walk(Command::SetView {
        view: carausius_sim::presets::ViewHint::Orbit,
    }));
    assert_ne!(
        p.view().camera,
        Some(camera),
        "set again, though its values stay"
    );
}

/// The document's ids, from `web/index.html`.
fn document_ids() -> Vec<String> {
    let html = include_str!("../../../web/index.html");
    html.split(" id=\"")
        .skip(1)
        .filter_map(|s| s.split('"').next())
        .map(String::from)
        .collect()
}

#[test]
fn every_element_the_view_and_the_inputs_name_is_in_the_document() {
    let ids = document_ids();
    let mut p = Page::default();
    p.apply(PageCommand::ToggleCompare);
    p.apply(PageCommand::OpenLesson(lesson::lessons()[0].id.clone()));
    let v = p.view();
    let generated: Vec<&str> = RULE_INPUTS.iter().flat_map(|(a, b)| [*a, *b]).collect();
    let mut named: Vec<&str> = v
        .changes(&PageView::default())
        .map(|(id, _, _)| id)
        .collect();
    named.extend(INPUTS.map(|(id, _)| id));
    named.extend(BUTTONS.map(|(id, _)| id));
    for id in named {
        assert!(
            id == "body" || ids.iter().any(|i| i == id) || generated.contains(&id),
            "#{id} is not in web/index.html"
        );
    }
}

#[test]
fn the_document_states_no_value_the_control_table_owns() {
    let html = include_str!("../../../web/index.html");
    for (id, _) in NUMBERS {
        let tag = html
            .split(&format!("id=\"{id}\""))
            .nth(1)
            .and_then(|s| s.split('>').next())
            .unwrap_or_else(|| panic!("#{id}"));
        for attr in ["min=", "max=", "step=", "value="] {
            assert!(!tag.contains(attr), "#{id} states {attr} in index.html");
        }
    }
    for c in controls::ALL {
        if !c.unit.is_empty() {
            let text = c.text(c.default);
            assert!(
                !html.contains(&format!(">{text}<")),
                "index.html states {text}"
            );
        }
    }
    for path in PathId::ALL {
        let switch = format!("{} {}", path.rule(), path.role());
        assert!(!html.contains(&switch), "index.html names rule path {path}");
    }
    for id in ["speed-value", "turn-value", "sweep-hint", "renderer"] {
        assert!(
            html.contains(&format!("id=\"{id}\"></"))
                || html.contains(&format!("id=\"{id}\" class=\"hint\"></")),
            "#{id} ships text in index.html"
        );
    }
}

#[test]
fn a_mystery_insect_hides_its_change_from_the_controls_and_the_link_until_named() {
    use carausius_session::mystery::{KEY, Mystery};
    let m = Mystery::find("rule1").unwrap();
    let mut p = Page::new("http://127.0.0.1:8080/");
    p.apply(PageCommand::OpenLink(format!(
        "v2&s=20&{KEY}={}",
        m.token()
    )));
    assert!(
        !p.a().settings().coordination.path(PathId::Rule1).enabled,
        "it walks with it"
    );
    let v = p.view();
    assert!(!v.is_hidden("mystery-panel"));
    assert_eq!(
        v.get("rule1", Prop::Checked),
        Some(&Value::Bool(true)),
        "the controls hide it"
    );
    let address = p.address();
    assert!(
        address.ends_with(&format!("#v2&s=20&{KEY}={}", m.token())),
        "{address}"
    );
    assert!(p.a().warnings().is_empty());
    // The run is the plain link's, bit for bit.
    let mut plain = carausius_session::Session::from_link("v2&s=20&off=1");
    while p.a().fingerprint().is_none() {
        p.frame(FRAME);
    }
    assert_eq!(p.a().fingerprint(), plain.finish_fingerprint());
    p.apply(PageCommand::ToggleCompare);
    assert!(p.b().is_none(), "no comparison that would show it");
    p.apply(PageCommand::Guess("rule2".into()));
    assert!(
        p.view()
            .text_of("mystery-verdict")
            .starts_with("Not rule 2 is off")
    );
    assert!(p.hidden().is_some());
    p.apply(PageCommand::Guess("rule1".into()));
    let v = p.view();
    assert!(
        v.text_of("mystery-verdict")
            .starts_with("Right: rule 1 is off")
    );
    assert_eq!(
        v.get("rule1", Prop::Checked),
        Some(&Value::Bool(false)),
        "shown once named"
    );
    assert!(p.address().contains("off=1") && !p.address().contains(KEY));
    // Revealed without a guess, too; a new link ends the mystery.
    p.apply(PageCommand::OpenLink(format!(
        "v2&{KEY}={}",
        Mystery::find("load").unwrap().token()
    )));
    p.apply(PageCommand::Reveal);
    assert!(
        p.view()
            .text_of("mystery-verdict")
            .starts_with("It was: the load condition is off")
    );
    p.apply(PageCommand::OpenLink("v2".into()));
    assert!(p.view().is_hidden("mystery-panel"));
}

#[test]
fn the_live_region_says_nothing_of_what_the_page_opened_with() {
    let mut p = Page::open("", "", "#v2&s=70", false);
    p.frame(FRAME);
    assert_eq!(p.view().text_of("live"), "");
    p.apply(PageCommand::Walk(Command::Reset));
    p.frame(FRAME);
    assert_eq!(p.view().text_of("live"), "The walk starts again.");
}

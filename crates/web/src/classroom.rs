//! The classroom on the page: compare mode (insect B walking beside A), a lesson's step, the
//! embedded view (`?embed`), the share panel, the drawer of a narrow screen, the keys of the
//! focused 3D view and reduced motion. The logic is the session crate's
//! ([`carausius_session::compare`], [`carausius_session::lesson`],
//! [`carausius_session::describe`]); this module only turns DOM events into its calls and its
//! state into DOM.

use std::cell::RefCell;
use std::rc::Rc;

use carausius_render::{Scene, SceneOptions};
use carausius_session::compare::{self, Side};
use carausius_session::lesson::{self, Place};
use carausius_session::{Command, Session};
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{Document, KeyboardEvent};

use crate::app::Page;
use crate::dom::*;
use crate::page::on;

type Shared = Rc<RefCell<Page>>;

/// A finger must rest this long on a leg to hold it, ms (a tap only turns the view).
pub const LONG_PRESS_MS: f64 = 500.0;
/// The query keys the classroom writes itself.
const OWN_KEYS: [&str; 2] = ["lesson", "step"];

/// Whether a press of `pointer_type` lasting `pressed_ms` holds the leg under it: a click of a
/// mouse or pen, a long press of a finger.
pub fn holds(pointer_type: &str, pressed_ms: f64) -> bool {
    pointer_type != "touch" || pressed_ms >= LONG_PRESS_MS
}

/// What the page keeps of the classroom.
#[derive(Default)]
pub struct Classroom {
    /// Insect B, in compare mode.
    pub b: Option<Session>,
    /// Which insect the controls change.
    pub side: Side,
    pub lesson: Option<Place>,
    pub embed: bool,
    /// The page's query keys other than the lesson's (`embed`, `renderer=webgl`).
    query: Vec<String>,
    /// The readout was closed at this revision of A's experiment (it comes back with the next
    /// change).
    readout_closed: Option<u64>,
    shown: Shown,
}

/// What was last shown.
#[derive(Default, PartialEq)]
struct Shown {
    a_metrics: Option<f64>,
    b_metrics: Option<f64>,
    compare: Option<bool>,
    lesson: Option<(String, usize)>,
    watching: Option<bool>,
    /// The revisions of A and B the difference was shown for.
    difference: Option<(u64, u64)>,
}

impl Classroom {
    /// B's clock follows A's.
    pub fn follow_clock(&mut self, a: &Session) {
        if let Some(b) = self.b.as_mut() {
            compare::follow_clock(a, b);
        }
    }

    /// Changes whenever the page's link or the insect the controls show does.
    pub fn revision(&self, a: &Session) -> u64 {
        let b = self.b.as_ref().map_or(0, |b| b.revision() + 1);
        let step = self.lesson.as_ref().map_or(0, |p| p.step as u64 + 1);
        let side = self.side as u64;
        a.revision() ^ b.rotate_left(21) ^ step.rotate_left(42) ^ side.rotate_left(60)
    }

    /// The insect whose settings the controls show: B when they change B only, else A.
    pub fn controlled<'s>(&'s self, a: &'s Session) -> &'s Session {
        match (self.side, self.b.as_ref()) {
            (Side::B, Some(b)) => b,
            _ => a,
        }
    }

    /// The link's fragment: A's experiment, or both of a comparison.
    pub fn fragment(&self, a: &Session) -> String {
        match self.b.as_ref() {
            Some(b) => compare::link(a, b),
            None => a.link(),
        }
    }

    /// The query with `keys` (and the lesson's place), as `?…` or nothing.
    fn query_with(&self, keep: impl Fn(&str) -> bool) -> String {
        let mut keys: Vec<String> = self.query.iter().filter(|k| keep(k)).cloned().collect();
        if let Some(p) = self.lesson.as_ref() {
            keys.push(p.query());
        }
        if keys.is_empty() {
            String::new()
        } else {
            format!("?{}", keys.join("&"))
        }
    }

    /// The page's whole link now.
    pub fn url(&self, a: &Session) -> String {
        format!(
            "{}{}#{}",
            page_base(),
            self.query_with(|_| true),
            self.fragment(a)
        )
    }
}

/// The page's address without query and fragment.
fn page_base() -> String {
    web_sys::window()
        .map(|w| {
            let l = w.location();
            format!(
                "{}{}",
                l.origin().unwrap_or_default(),
                l.pathname().unwrap_or_default()
            )
        })
        .unwrap_or_default()
}

/// Adds insect B to the scene of A, beside it (see [`carausius_render::scene::BESIDE`]).
pub fn add_b(scene: &mut Scene, b: &Session, options: &SceneOptions) {
    scene.add_beside(carausius_render::scene(b.shown(), options));
}

/// The share panel: the link and the code that embeds this experiment in another page.
pub fn show_share(doc: &Document, url: &str) {
    let (base, fragment) = url.split_once('#').unwrap_or((url, ""));
    let (path, query) = base.split_once('?').unwrap_or((base, ""));
    let mut keys: Vec<&str> = query
        .split('&')
        // The renderer a machine was forced to is its own, not the experiment's.
        .filter(|k| !k.is_empty() && *k != "embed" && !k.starts_with("renderer="))
        .collect();
    let full = format!(
        "{path}{}#{fragment}",
        if keys.is_empty() {
            String::new()
        } else {
            format!("?{}", keys.join("&"))
        }
    );
    keys.retain(|k| !OWN_KEYS.iter().any(|o| k.starts_with(&format!("{o}="))));
    keys.insert(0, "embed");
    let embedded = format!("{path}?{}#{fragment}", keys.join("&"));
    if let Some(i) = input(doc, "share-link") {
        i.set_value(&full);
    }
    if let Some(t) = element::<web_sys::HtmlTextAreaElement>(doc, "embed-code") {
        t.set_value(&format!(
            r#"<iframe src="{}" width="720" height="560" style="border:0" title="Carausius: a stick insect that walks" allow="fullscreen"></iframe>"#,
            embedded.replace('&', "&amp;").replace('"', "&quot;")
        ));
    }
    if let Some(a) = element::<web_sys::HtmlAnchorElement>(doc, "full-page") {
        a.set_href(&full);
    }
}

/// Shows what changed: compare mode, the plots' text alternatives, the lesson's step.
pub fn show_page(p: &mut Page) {
    let d = &p.doc;
    let c = &mut p.class;
    let comparing = c.b.is_some();
    if c.shown.compare != Some(comparing) {
        c.shown.compare = Some(comparing);
        c.shown.a_metrics = None;
        show(d, "compare-b", comparing);
        show(d, "side-label", comparing);
        show(d, "label-a", comparing);
        if let Some(body) = d.body() {
            let _ = body.class_list().toggle_with_force("comparing", comparing);
        }
        if let Some(e) = d.get_element_by_id("compare") {
            let _ = e.set_attribute("aria-pressed", if comparing { "true" } else { "false" });
        }
        if let Some(e) = d.get_element_by_id("step-pattern") {
            let name = if comparing {
                "step pattern of insect A"
            } else {
                "step pattern"
            };
            let _ = e.set_attribute("aria-label", name);
        }
    }
    let a_time = p.session.metrics_time();
    if c.shown.a_metrics != Some(a_time) {
        c.shown.a_metrics = Some(a_time);
        let prefix = if comparing { "A: " } else { "" };
        let text = format!("{prefix}{}", p.session.step_pattern_text());
        set_text(d, "step-pattern-text", &text);
        let readout = p.session.readout();
        set_text(d, "readout", readout.unwrap_or(""));
        let closed = c.readout_closed == Some(p.session.revision());
        show(d, "readout-box", readout.is_some() && !closed);
    }
    if let Some(b) = c.b.as_ref() {
        if c.shown.b_metrics != Some(b.metrics_time()) {
            c.shown.b_metrics = Some(b.metrics_time());
            set_text(
                d,
                "step-pattern-b-text",
                &format!("B: {}", b.step_pattern_text()),
            );
        }
        let revision = (p.session.revision(), b.revision());
        if c.shown.difference != Some(revision) {
            c.shown.difference = Some(revision);
            set_text(d, "compare-difference", &compare::difference(&p.session, b));
        }
    }
    let place = c.lesson.as_ref().map(|l| (l.lesson.id.clone(), l.step));
    if c.shown.lesson != place {
        c.shown.lesson = place;
        c.shown.watching = None;
        show(d, "lesson-panel", c.lesson.is_some());
        set_select(d, "lesson", c.lesson.as_ref().map_or("", |l| &l.lesson.id));
        if let Some(l) = c.lesson.as_ref() {
            let step = l.current();
            set_text(d, "lesson-title", &l.lesson.title);
            set_text(
                d,
                "lesson-step",
                &format!("{}: {}", l.progress(), step.title),
            );
            set_text(d, "lesson-question", &step.question);
            set_text(d, "lesson-seen", &step.seen);
            if let Some(e) = element::<web_sys::HtmlDetailsElement>(d, "lesson-answer") {
                e.set_open(false);
            }
            set_disabled(d, "lesson-back", l.step == 0);
            set_disabled(d, "lesson-next", l.step + 1 == l.lesson.len());
        }
    }
    if let Some(l) = c.lesson.as_ref() {
        let step = l.current();
        let watching = step.watching(p.session.sim().t);
        if c.shown.watching != Some(watching) {
            c.shown.watching = Some(watching);
            let text = if watching {
                format!("Watch now: {}", step.watch)
            } else {
                format!("From t = {} s, watch {}", step.watch_at, step.watch)
            };
            set_text(d, "lesson-watch", &text);
            if let Some(e) = d.get_element_by_id("lesson-watch") {
                let _ = e.set_attribute("class", if watching { "watch now" } else { "watch" });
            }
        }
    }
    let play = if p.session.clock().playing {
        "Pause"
    } else {
        "Play"
    };
    set_text(d, "embed-play", play);
}

fn set_disabled(doc: &Document, id: &str, disabled: bool) {
    if let Some(b) = element::<web_sys::HtmlButtonElement>(doc, id) {
        b.set_disabled(disabled);
    }
}

/// Sets up the step the lesson is at: its experiment (and B for a comparison), from t = 0.
fn set_up_step(p: &mut Page) {
    let Some(place) = p.class.lesson.as_ref() else {
        return;
    };
    let step = place.current().clone();
    step.set_up(&mut p.session, &mut p.class.b);
    set_select(&p.doc, "preset", step.preset.as_deref().unwrap_or(""));
    p.draw_plots();
    p.show();
}

/// Starts or stops comparing.
fn toggle_compare(p: &mut Page) {
    p.class.b = match p.class.b.take() {
        Some(_) => None,
        None => Some(compare::begin(&mut p.session)),
    };
    p.draw_plots();
    p.show();
}

/// Wires the classroom's controls and reads the page's query: `embed`, `lesson=ID&step=N`. A
/// lesson's step is set up unless the link carries an experiment already (what its sender saw).
pub fn start(
    app: &Shared,
    doc: &Document,
    query: &str,
    has_experiment: bool,
) -> Result<(), JsValue> {
    if let Some(select) = doc.get_element_by_id("lesson") {
        for l in lesson::lessons() {
            let option = doc.create_element("option")?;
            option.set_attribute("value", &l.id)?;
            option.set_text_content(Some(&l.title));
            select.append_child(&option)?;
        }
    }
    on(app, "compare", "click", toggle_compare);
    on(app, "side", "change", |p| {
        p.class.side = select_value(&p.doc, "side").parse().unwrap_or_default();
        p.show();
    });
    on(app, "lesson", "change", |p| {
        let id = select_value(&p.doc, "lesson");
        p.class.lesson = lesson::find(&id).map(|lesson| Place { lesson, step: 0 });
        set_up_step(p);
    });
    for (id, by) in [("lesson-back", -1), ("lesson-next", 1)] {
        on(app, id, "click", move |p| {
            if p.class.lesson.as_mut().is_some_and(|l| l.go(by)) {
                set_up_step(p);
            }
        });
    }
    on(app, "lesson-close", "click", |p| {
        p.class.lesson = None;
        p.show();
    });
    on(app, "why-close", "click", |p| {
        show(&p.doc, "why-box", false)
    });
    on(app, "readout-close", "click", |p| {
        p.class.readout_closed = Some(p.session.revision());
        show(&p.doc, "readout-box", false);
    });
    on(app, "embed-play", "click", |p| {
        p.command(Command::TogglePlay)
    });
    on(app, "drawer", "click", |p| {
        let Some(body) = p.doc.body() else { return };
        let open = body.class_list().toggle("drawer-open").unwrap_or(false);
        if let Some(b) = p.doc.get_element_by_id("drawer") {
            let _ = b.set_attribute("aria-expanded", if open { "true" } else { "false" });
        }
        // The drawer opens under the view and the plots: brought into sight, or nothing would
        // seem to happen.
        if open && let Some(c) = p.doc.get_element_by_id("controls") {
            c.scroll_into_view();
        }
    });
    wire_view_keys(app, doc)?;
    let keys: Vec<String> = query
        .trim_start_matches('?')
        .split('&')
        .filter(|k| !k.is_empty())
        .map(String::from)
        .collect();
    let mut p = app.borrow_mut();
    p.class.embed = keys.iter().any(|k| k == "embed" || k.starts_with("embed="));
    p.class.query = keys
        .iter()
        .filter(|k| !OWN_KEYS.iter().any(|o| k.starts_with(&format!("{o}="))))
        .cloned()
        .collect();
    p.class.lesson = Place::from_query(query);
    if p.class.embed
        && let Some(body) = doc.body()
    {
        body.class_list().add_1("embed")?;
    }
    if p.class.lesson.is_some() && !has_experiment {
        set_up_step(&mut p);
    }
    let reduced = web_sys::window()
        .and_then(|w| {
            w.match_media("(prefers-reduced-motion: reduce)")
                .ok()
                .flatten()
        })
        .is_some_and(|m| m.matches());
    if reduced {
        p.command(Command::ReducedMotion);
    }
    p.show();
    Ok(())
}

/// Keys of the focused 3D view: arrows turn it, + and − zoom, shift-arrows pan.
fn wire_view_keys(app: &Shared, doc: &Document) -> Result<(), JsValue> {
    let Some(canvas) = doc.get_element_by_id("view") else {
        return Ok(());
    };
    let app = app.clone();
    let keys = Closure::<dyn Fn(KeyboardEvent)>::new(move |e: KeyboardEvent| {
        let mut p = app.borrow_mut();
        let Some(view) = p.view.as_mut() else { return };
        let h = view.css_size().y;
        let step = 12.0;
        let (dx, dy) = match e.key().as_str() {
            "ArrowLeft" => (-step, 0.0),
            "ArrowRight" => (step, 0.0),
            "ArrowUp" => (0.0, -step),
            "ArrowDown" => (0.0, step),
            "+" | "=" => {
                view.camera.zoom(0.9);
                (0.0, 0.0)
            }
            "-" | "_" => {
                view.camera.zoom(1.0 / 0.9);
                (0.0, 0.0)
            }
            _ => return,
        };
        if e.shift_key() {
            view.camera.pan(dx, dy, h);
        } else {
            view.camera.orbit(dx, dy);
        }
        e.prevent_default();
        e.stop_propagation();
    });
    canvas.add_event_listener_with_callback("keydown", keys.as_ref().unchecked_ref())?;
    keys.forget();
    Ok(())
}

/// The classroom's state, for tests: compare mode, the digests of both runs so far, the lesson.
#[wasm_bindgen]
pub fn carausius_classroom() -> JsValue {
    #[derive(serde::Serialize)]
    struct Insect {
        t: f64,
        link: String,
        digest: String,
        gait: Option<String>,
        ipsilateral_overlaps: Option<usize>,
        text: String,
    }
    #[derive(serde::Serialize)]
    struct State {
        a: Insect,
        b: Option<Insect>,
        side: String,
        lesson: Option<String>,
        step: Option<usize>,
        watching: Option<bool>,
        embed: bool,
        url: String,
    }
    let insect = |s: &Session| Insect {
        t: s.sim().t,
        link: s.link(),
        digest: format!("{:016x}", s.history().since(0.0).digest()),
        gait: s.metrics().map(|m| m.gait.clone()),
        ipsilateral_overlaps: s.metrics().map(|m| m.ipsilateral_overlaps),
        text: s.step_pattern_text(),
    };
    crate::page::with_app(|p| {
        let c = &p.class;
        let state = State {
            a: insect(&p.session),
            b: c.b.as_ref().map(insect),
            side: c.side.to_string(),
            lesson: c.lesson.as_ref().map(|l| l.lesson.id.clone()),
            step: c.lesson.as_ref().map(|l| l.step + 1),
            watching: c
                .lesson
                .as_ref()
                .map(|l| l.current().watching(p.session.sim().t)),
            embed: c.embed,
            url: c.url(&p.session),
        };
        serde_wasm_bindgen::to_value(&state).unwrap_or(JsValue::NULL)
    })
    .unwrap_or(JsValue::NULL)
}

/// Runs A and, in compare mode, B to simulated time `t` at once, whatever the clock says (tests).
#[wasm_bindgen]
pub fn carausius_classroom_run_to(t: f64) {
    crate::page::with_app(|p| {
        p.session.run_to(t);
        if let Some(b) = p.class.b.as_mut() {
            b.run_to(t);
        }
        p.show();
        p.draw_plots();
    });
}

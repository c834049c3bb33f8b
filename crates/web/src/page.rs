//! The page's events as commands of its state, the animation loop, and the functions exported
//! to JavaScript.

use std::cell::RefCell;
use std::rc::Rc;

use carausius_session::page::{self, Input, InputKind, Page, PageCommand, gesture};
use carausius_sim::coordination::PathId;
use carausius_sim::{amputation::Lost, presets};
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{Document, HtmlCanvasElement, KeyboardEvent, MouseEvent, PointerEvent, WheelEvent};

use crate::app::{App, now_ms};
use crate::dom::{self, element};
use crate::view3d::View3d;

type Shared = Rc<RefCell<App>>;

thread_local! {
    /// The running page, for the functions exported to JavaScript (tests, the console).
    static APP: RefCell<Option<Shared>> = const { RefCell::new(None) };
}

/// Calls `handler` with the event whenever `target` fires `event`.
fn listen<E: JsCast + 'static>(
    target: &web_sys::EventTarget,
    event: &str,
    handler: impl Fn(E) + 'static,
) {
    let closure = Closure::<dyn Fn(web_sys::Event)>::new(move |e: web_sys::Event| {
        if let Ok(e) = e.dyn_into::<E>() {
            handler(e);
        }
    });
    let _ = target.add_event_listener_with_callback(event, closure.as_ref().unchecked_ref());
    closure.forget();
}

/// Calls `handler` on the page when element `id` fires `event`.
fn on(app: &Shared, id: &str, event: &str, handler: impl Fn(&mut App) + 'static) {
    let Some(target) = app.borrow().doc.get_element_by_id(id) else {
        return;
    };
    let app = app.clone();
    listen(&target, event, move |_: web_sys::Event| {
        handler(&mut app.borrow_mut())
    });
}

/// The menus and the rule switches, from their one home each.
fn fill(doc: &Document) {
    for p in presets::PRESETS {
        dom::append(doc, "preset", "option", &[("value", p.id)], p.name);
    }
    for l in carausius_session::lesson::lessons() {
        dom::append(doc, "lesson", "option", &[("value", &l.id)], &l.title);
    }
    for m in &carausius_session::mystery::MYSTERIES {
        dom::append(
            doc,
            "mystery-answer",
            "option",
            &[("value", m.id)],
            m.answer,
        );
    }
    for leg in carausius_sim::LegId::ALL {
        dom::append(doc, "leg", "option", &[("value", leg.name())], leg.name());
    }
    for lost in Lost::CHOICES {
        let value = lost.to_string();
        dom::append(
            doc,
            "without",
            "option",
            &[("value", &value)],
            &lost.label(),
        );
    }
    for path in PathId::ALL {
        let (on, gain) = page::RULE_INPUTS[path.index()];
        let label = format!(
            r#"<input id="{on}" type="checkbox"> {} {}"#,
            path.rule(),
            path.role()
        );
        dom::append(doc, "rules", "label", &[], &label);
        let name = format!("{} gain", path.label());
        let attrs = [("id", gain), ("type", "number"), ("aria-label", &name)];
        dom::append(doc, "rules", "input", &attrs, "");
    }
    if let Some(key) = doc.get_element_by_id("view-key") {
        key.set_inner_html(&carausius_session::explain::arrow_key());
    }
}

/// What input `id` holds now: a number, a checkbox's state or a menu's choice.
fn read(doc: &Document, id: &str, kind: InputKind) -> Input {
    let Some(e) = doc.get_element_by_id(id) else {
        return Input::Text(String::new());
    };
    let prop = |name: &str| js_sys::Reflect::get(&e, &name.into()).unwrap_or_default();
    match kind {
        InputKind::Slider | InputKind::Number => {
            Input::Number(prop("valueAsNumber").as_f64().unwrap_or(f64::NAN))
        }
        InputKind::Checkbox => Input::Checked(prop("checked").as_bool().unwrap_or(false)),
        InputKind::Menu => Input::Text(prop("value").as_string().unwrap_or_default()),
    }
}

/// Gives the state input `id`'s value whenever it changes (a slider: as it moves).
fn on_input(app: &Shared, id: &'static str, kind: InputKind) {
    let event = if kind == InputKind::Slider {
        "input"
    } else {
        "change"
    };
    on(app, id, event, move |a| {
        let value = read(&a.doc, id, kind);
        a.page.apply(PageCommand::Input {
            id: id.into(),
            value,
        });
        a.rewrite(id);
    });
}

fn wire_controls(app: &Shared) {
    for (id, kind) in page::INPUTS {
        on_input(app, id, kind);
    }
    for (on_id, gain) in page::RULE_INPUTS {
        on_input(app, on_id, InputKind::Checkbox);
        on_input(app, gain, InputKind::Number);
    }
    for (id, command) in page::BUTTONS {
        on(app, id, "click", move |a| a.command(command.clone()));
    }
    on(app, "drawer", "click", |a| {
        // The drawer opens under the view and the plots: brought into sight, or nothing would
        // seem to happen.
        if a.doc
            .body()
            .is_some_and(|b| b.class_list().contains("drawer-open"))
            && let Some(c) = a.doc.get_element_by_id("controls")
        {
            c.scroll_into_view();
        }
    });
    // The first Tab stop: past the header and the controls, to the 3D view and its keys.
    on(app, "skip", "click", |a| {
        if let Some(v) = element::<web_sys::HtmlElement>(&a.doc, "view") {
            let _ = v.focus();
        }
    });
    on(app, "copy-link", "click", |a| {
        let url = a.page.address();
        // Called by its name: navigator.clipboard is missing outside secure contexts.
        let copied = web_sys::window()
            .map(|w| w.navigator())
            .and_then(|n| js_sys::Reflect::get(&n, &"clipboard".into()).ok())
            .and_then(|c| {
                let write = js_sys::Reflect::get(&c, &"writeText".into()).ok()?;
                let f: js_sys::Function = write.dyn_into().ok()?;
                f.call1(&c, &url.into()).ok()
            })
            .is_some();
        if !copied && let Some(i) = element::<web_sys::HtmlInputElement>(&a.doc, "link") {
            i.select();
        }
        a.command(PageCommand::Copied(copied));
    });
    type Plot = fn(&carausius_session::Session) -> String;
    let files: [(&str, &str, &str, Plot); 4] = [
        ("download-steps", "step-pattern.svg", "image/svg+xml", |s| {
            s.step_pattern_svg()
        }),
        ("download-tarsus", "tarsus-path.svg", "image/svg+xml", |s| {
            s.tarsus_svg()
        }),
        (
            "download-angles",
            "joint-angles.svg",
            "image/svg+xml",
            |s| s.angles_svg(),
        ),
        ("download-csv", "carausius-run.csv", "text/csv", |s| s.csv()),
    ];
    for (id, name, mime, contents) in files {
        on(app, id, "click", move |a| {
            let _ = dom::download(&a.doc, name, mime, &contents(a.page.a()));
        });
    }
    on(app, "mystery-check", "click", |a| {
        let guess = read(&a.doc, "mystery-answer", InputKind::Menu);
        a.command(PageCommand::Guess(guess.text().unwrap_or("").into()));
    });
    // The audio context is made in the click itself (the gesture browsers ask for).
    on(app, "sound", "click", |a| {
        if a.page.sound() {
            dom::sound("start", &JsValue::UNDEFINED);
        }
    });
    on(app, "download-png", "click", |a| {
        // Drawn and read in the same task, while the canvas still holds the frame.
        a.draw_3d();
        if let Some(url) = a.view.as_ref().and_then(|v| v.canvas.to_data_url().ok()) {
            let _ = dom::download_url(&a.doc, "carausius-3d.png", &url);
        }
    });
}

/// The box a plot's drawing fills on screen: left, top, width, height.
fn drawn_box(plot: &web_sys::Element) -> Option<(f64, f64, f64, f64)> {
    let r = plot
        .query_selector("svg")
        .ok()
        .flatten()?
        .get_bounding_client_rect();
    Some((r.left(), r.top(), r.width(), r.height()))
}

/// Clicks on the step pattern, the timeline as a slider over the history, the page's keys.
fn wire_plots(app: &Shared, doc: &Document) {
    if let Some(plot) = doc.get_element_by_id("step-pattern") {
        let (app, target) = (app.clone(), plot.clone());
        listen(&plot, "click", move |e: MouseEvent| {
            if let Some(bbox) = drawn_box(&target) {
                let (x, y) = (e.client_x() as f64, e.client_y() as f64);
                app.borrow_mut()
                    .command(PageCommand::Explain { bbox, x, y });
            }
        });
    }
    if let Some(timeline) = doc.get_element_by_id("timeline") {
        let dragging = Rc::new(std::cell::Cell::new(false));
        let scrub = {
            let (app, timeline) = (app.clone(), timeline.clone());
            move |e: &PointerEvent| {
                if let Some((left, _, width, _)) = drawn_box(&timeline) {
                    let x = e.client_x() as f64;
                    app.borrow_mut()
                        .page
                        .apply(PageCommand::ScrubAt { left, width, x });
                }
            }
        };
        let scrub = Rc::new(scrub);
        let (d, s, t) = (dragging.clone(), scrub.clone(), timeline.clone());
        listen(&timeline, "pointerdown", move |e: PointerEvent| {
            let _ = t.set_pointer_capture(e.pointer_id());
            d.set(true);
            s(&e);
        });
        let (d, s) = (dragging.clone(), scrub);
        listen(&timeline, "pointermove", move |e: PointerEvent| {
            if d.get() {
                s(&e);
            }
        });
        for name in ["pointerup", "pointercancel"] {
            let d = dragging.clone();
            listen(&timeline, name, move |_: PointerEvent| d.set(false));
        }
        let app = app.clone();
        listen(&timeline, "keydown", move |e: KeyboardEvent| {
            let mut a = app.borrow_mut();
            if let Some(c) = a.page.a().scrub_key(&e.key(), e.shift_key()) {
                e.prevent_default();
                e.stop_propagation();
                a.command(PageCommand::Walk(c));
            }
        });
    }
    let app = app.clone();
    listen(doc, "keydown", move |e: KeyboardEvent| {
        let tag = e
            .target()
            .and_then(|t| t.dyn_into::<web_sys::Element>().ok())
            .map(|el| el.tag_name())
            .unwrap_or_default();
        let mut a = app.borrow_mut();
        if let Some(c) = page::key_command(a.page.a(), &e.key(), &tag) {
            if e.key() == " " {
                e.prevent_default();
            }
            a.command(PageCommand::Walk(c));
        }
    });
}

/// Mouse, touch and keys on the canvas: the camera's moves of [`gesture`], and a click (with a
/// finger: a long press) on a leg holds it.
fn wire_canvas(app: &Shared, canvas: &HtmlCanvasElement) {
    let a = app.clone();
    let c = canvas.clone();
    listen(canvas, "pointerdown", move |e: PointerEvent| {
        let _ = c.set_pointer_capture(e.pointer_id());
        let (x, y) = (e.offset_x() as f32, e.offset_y() as f32);
        a.borrow_mut()
            .gesture
            .down(e.pointer_id(), x, y, e.time_stamp());
    });
    let a = app.clone();
    listen(canvas, "pointermove", move |e: PointerEvent| {
        let mut a = a.borrow_mut();
        let (x, y) = (e.offset_x() as f32, e.offset_y() as f32);
        let pan = e.shift_key() || e.buttons() & 2 != 0;
        let moves = a.gesture.moved(e.pointer_id(), x, y, pan);
        if let Some(view) = a.view.as_mut() {
            moves.into_iter().for_each(|m| view.turn(m));
        }
    });
    for name in ["pointerup", "pointercancel"] {
        let (a, released) = (app.clone(), name == "pointerup");
        listen(canvas, name, move |e: PointerEvent| {
            let mut a = a.borrow_mut();
            let touch = e.pointer_type() == "touch";
            if a.gesture
                .up(e.pointer_id(), touch, e.time_stamp(), released)
                && let Some((side, leg)) = a.leg_at(e.offset_x() as f32, e.offset_y() as f32)
            {
                a.command(PageCommand::HoldLeg { side, leg });
            }
        });
    }
    let a = app.clone();
    listen(canvas, "wheel", move |e: WheelEvent| {
        e.prevent_default();
        if let Some(v) = a.borrow_mut().view.as_mut() {
            v.turn(gesture::wheel(e.delta_y()));
        }
    });
    listen(canvas, "contextmenu", |e: web_sys::Event| {
        e.prevent_default()
    });
    let a = app.clone();
    listen(canvas, "keydown", move |e: KeyboardEvent| {
        if let Some(m) = gesture::view_key(&e.key(), e.shift_key())
            && let Some(v) = a.borrow_mut().view.as_mut()
        {
            v.turn(m);
            e.prevent_default();
            e.stop_propagation();
        }
    });
}

fn start_loop(app: Shared) -> Result<(), JsValue> {
    type FrameCallback = Rc<RefCell<Option<Closure<dyn Fn(f64)>>>>;
    let window = web_sys::window().ok_or("no window")?;
    let tick: FrameCallback = Rc::new(RefCell::new(None));
    let again = tick.clone();
    *tick.borrow_mut() = Some(Closure::new(move |now: f64| {
        let started = now_ms();
        let mut a = app.borrow_mut();
        a.frame(now);
        a.frame_ms.push_back(now_ms() - started);
        if a.frame_ms.len() > 600 {
            a.frame_ms.pop_front();
        }
        drop(a);
        if let (Some(w), Some(cb)) = (web_sys::window(), again.borrow().as_ref()) {
            let _ = w.request_animation_frame(cb.as_ref().unchecked_ref());
        }
    }));
    if let Some(cb) = tick.borrow().as_ref() {
        window.request_animation_frame(cb.as_ref().unchecked_ref())?;
    }
    Ok(())
}

/// Panics go to the console and to the page's status line, instead of a bare "unreachable".
fn report_panics() {
    std::panic::set_hook(Box::new(|info| {
        let message = format!("carausius: {info}");
        web_sys::console::error_1(&JsValue::from_str(&message));
        if let Some(e) = web_sys::window()
            .and_then(|w| w.document())
            .and_then(|d| d.get_element_by_id("status"))
        {
            e.set_text_content(Some(&message));
        }
    }));
}

/// Starts the 3D view on the canvas, and says so if no graphics adapter comes in time.
fn start_view(app: &Shared, doc: &Document, force_webgl: bool) -> Result<(), JsValue> {
    let Some(canvas) = element::<HtmlCanvasElement>(doc, "view") else {
        return Ok(());
    };
    wire_canvas(app, &canvas);
    let view_app = app.clone();
    wasm_bindgen_futures::spawn_local(async move {
        let view = View3d::new(canvas, force_webgl).await;
        let mut a = view_app.borrow_mut();
        match view {
            Ok(view) => {
                let backend = view.backend.clone();
                a.view = Some(view);
                a.command(PageCommand::RendererReady(backend));
                a.draw_3d();
            }
            Err(e) => {
                web_sys::console::warn_1(&format!("carausius 3D view: {e}").into());
                a.command(PageCommand::RendererFailed);
            }
        }
    });
    // The adapter may never come (another tab may hold it): say so rather than wait.
    let waiting = app.clone();
    let timeout = Closure::once(move || waiting.borrow_mut().command(PageCommand::AdapterTimeout));
    let ms = (page::ADAPTER_TIMEOUT * 1000.0) as i32;
    web_sys::window()
        .ok_or("no window")?
        .set_timeout_with_callback_and_timeout_and_arguments_0(
            timeout.as_ref().unchecked_ref(),
            ms,
        )?;
    timeout.forget();
    Ok(())
}

#[wasm_bindgen(start)]
pub fn start() -> Result<(), JsValue> {
    report_panics();
    let window = web_sys::window().ok_or("no window")?;
    let doc = window.document().ok_or("no document")?;
    fill(&doc);
    let l = window.location();
    let base = format!("{}{}", l.origin()?, l.pathname()?);
    let query = l.search().unwrap_or_default();
    let reduced = window
        .match_media("(prefers-reduced-motion: reduce)")
        .ok()
        .flatten()
        .is_some_and(|m| m.matches());
    let page = Page::open(&base, &query, &l.hash().unwrap_or_default(), reduced);
    let app: Shared = Rc::new(RefCell::new(App::new(doc.clone(), page)));
    APP.with(|a| *a.borrow_mut() = Some(app.clone()));
    wire_controls(&app);
    wire_plots(&app, &doc);
    // Messages of the page the embed is in (the state hears only its host's).
    let host = app.clone();
    listen(&window, "message", move |e: web_sys::MessageEvent| {
        let data = e.data();
        let field = |name: &str| js_sys::Reflect::get(&data, &name.into()).unwrap_or_default();
        let message = page::host::Message {
            version: field("carausius").as_f64(),
            kind: field("type").as_string(),
            value: field("value").as_f64(),
            path: field("path").as_string(),
            on: field("on").as_bool(),
            leg: field("leg").as_string(),
            duration: field("duration").as_f64(),
            t: field("t").as_f64(),
            link: field("link").as_string(),
            steps: field("steps").as_bool(),
        };
        if let Some(own) = web_sys::window().and_then(|w| w.location().origin().ok()) {
            let origin = e.origin();
            host.borrow_mut().command(PageCommand::Message {
                origin,
                own,
                message,
            });
        }
    });
    let changed = app.clone();
    listen(&window, "hashchange", move |_: web_sys::Event| {
        let hash = web_sys::window().and_then(|w| w.location().hash().ok());
        let link = hash.unwrap_or_default().trim_start_matches('#').to_string();
        changed.borrow_mut().command(PageCommand::OpenLink(link));
    });
    start_view(&app, &doc, query.contains("renderer=webgl"))?;
    start_loop(app)?;
    if let Some(loading) = doc.get_element_by_id("loading") {
        loading.remove();
    }
    Ok(())
}

fn with_app<T>(f: impl FnOnce(&mut App) -> T) -> Option<T> {
    APP.with(|a| a.borrow().as_ref().map(|app| f(&mut app.borrow_mut())))
}

fn json(value: &impl serde::Serialize) -> JsValue {
    let json = serde_wasm_bindgen::Serializer::json_compatible();
    value.serialize(&json).unwrap_or(JsValue::NULL)
}

/// The page's state, for tests and the curious: the walk's (see
/// [`carausius_session::page::Page::report`]), the backend and the page's own timing figures.
#[wasm_bindgen]
pub fn carausius_state() -> JsValue {
    with_app(|a| {
        let mut frames: Vec<f64> = a.frame_ms.iter().copied().collect();
        carausius_sim::order::sort_by(&mut frames, f64::total_cmp);
        let [sim, view, plots, n] = a.frame_parts;
        let n = n.max(1.0);
        json(&page::report::State {
            renderer: a.view.as_ref().map(|v| v.backend.clone()),
            first_insect_frame_ms: a.first_insect_frame,
            frame_ms_p95: frames.get(frames.len() * 95 / 100).copied().unwrap_or(0.0),
            frames: frames.len(),
            frames_drawn: a.view.as_ref().map_or(0, |v| v.frames_drawn),
            frame_mean_ms: [sim / n, view / n, plots / n],
            rule_arrows: a.drawn.0,
            support_edges: a.drawn.1,
            ..a.page.report()
        })
    })
    .unwrap_or(JsValue::NULL)
}

/// The classroom's state, for tests: compare mode, the digests of both runs, the lesson.
#[wasm_bindgen]
pub fn carausius_classroom() -> JsValue {
    with_app(|a| json(&a.page.classroom())).unwrap_or(JsValue::NULL)
}

/// Runs A and, comparing, B to simulated time `t` at once (to the nearest step).
#[wasm_bindgen]
pub fn carausius_run_to(t: f64) {
    with_app(|a| {
        a.page.run_to(t);
        a.show();
    });
}

/// Simulates `seconds` at once (tests of long runs).
#[wasm_bindgen]
pub fn carausius_fast_forward(seconds: f64) {
    with_app(|a| {
        a.page.fast_forward(seconds);
        a.show();
    });
}

/// Where something is drawn on the canvas, CSS pixels `[x, y]`, or null (see
/// [`App::screen_position`]).
#[wasm_bindgen]
pub fn carausius_screen_position(what: &str) -> JsValue {
    with_app(|a| a.screen_position(what).map(|p| json(&[p.x, p.y])))
        .flatten()
        .unwrap_or(JsValue::NULL)
}

/// Draws the scene with or without the insect (image tests compare the two).
#[wasm_bindgen]
pub fn carausius_show_insect(on: bool) {
    with_app(|a| {
        a.insect_shown = on;
        a.draw_3d();
    });
}

/// Benchmark: `frames` animation frames at once of the page's walk played afresh from `t0`,
/// with or without what explains the walk: mean main-thread ms per frame `[simulating, drawing
/// in 3D, the rest]` (see [`App::time_frames`]).
#[wasm_bindgen]
pub fn carausius_bench_frames(t0: f64, frames: u32, explain: bool) -> JsValue {
    with_app(|a| json(&a.time_frames(t0, frames, explain))).unwrap_or(JsValue::NULL)
}

/// Size of the WebAssembly memory, bytes (the page's heap figure).
#[wasm_bindgen]
pub fn carausius_memory_bytes() -> f64 {
    (core::arch::wasm32::memory_size(0) * 65536) as f64
}

/// Benchmark: nanoseconds per time step of the walk of `carausius_sim::bench`, the same walk
/// and rounds as `carausius bench-step` natively: `{fastest_ns, median_ns, rounds_ns}`.
#[wasm_bindgen]
pub fn carausius_bench_step() -> JsValue {
    let Some(perf) = web_sys::window().and_then(|w| w.performance()) else {
        return JsValue::NULL;
    };
    carausius_sim::bench::time_steps(|| perf.now()).map_or(JsValue::NULL, |t| json(&t))
}

/// The touchdowns of A's run kept in `[t0, t1)` s, and the tones played for touchdowns in it:
/// `[touchdowns, tones]` (tests compare the two).
#[wasm_bindgen]
pub fn carausius_footfalls(t0: f64, t1: f64) -> JsValue {
    with_app(|a| {
        let model = page::announce::touchdowns(a.page.a(), t0, t1).count();
        let tones = a.tones.iter().filter(|t| (t0..t1).contains(*t)).count();
        json(&[model, tones])
    })
    .unwrap_or(JsValue::NULL)
}

//! The page: wiring of controls, input, the animation loop, and the functions exported to
//! JavaScript.

use std::cell::RefCell;
use std::rc::Rc;

use carausius_session::Command;
use carausius_sim::LegId;
use carausius_sim::presets::ViewHint;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{HtmlCanvasElement, PointerEvent, WheelEvent};

use crate::app::Page;
use crate::controls;
use crate::dom::*;
use crate::view3d;
use carausius_sim::presets;

type Shared = Rc<RefCell<Page>>;
type FrameCallback = Rc<RefCell<Option<Closure<dyn Fn(f64)>>>>;

thread_local! {
    /// The running page, for the functions exported to JavaScript (tests, the console).
    static APP: RefCell<Option<Shared>> = const { RefCell::new(None) };
}

/// Calls `handler` on the page when element `id` fires `event`.
pub(crate) fn on(app: &Shared, id: &str, event: &str, handler: impl Fn(&mut Page) + 'static) {
    let doc = app.borrow().doc.clone();
    let Some(target) = doc.get_element_by_id(id) else {
        return;
    };
    let app = app.clone();
    let closure = Closure::<dyn Fn()>::new(move || handler(&mut app.borrow_mut()));
    let _ = target.add_event_listener_with_callback(event, closure.as_ref().unchecked_ref());
    closure.forget();
}

/// Gives the session the command of input `id` whenever it fires `event`.
fn on_input(app: &Shared, id: &'static str, event: &str) {
    on(app, id, event, move |p| {
        if let Some(c) = controls::command(&p.doc, &p.session, id) {
            p.command(c);
        }
    });
}

fn wire_controls(app: &Shared) {
    on(app, "play", "click", |p| p.command(Command::TogglePlay));
    on(app, "step", "click", |p| p.command(Command::Step));
    on(app, "reset", "click", |p| p.command(Command::Reset));
    on(app, "warning-close", "click", |p| p.dismiss_warnings());
    // The first Tab stop: past the header and the controls, to the 3D view and its keys.
    on(app, "skip", "click", |p| {
        if let Some(v) = element::<web_sys::HtmlElement>(&p.doc, "view") {
            let _ = v.focus();
        }
    });
    on(app, "sweep-run", "click", |p| {
        p.command(Command::ToggleSweep)
    });
    on_input(app, "speed", "input");
    on_input(app, "turn", "input");
    for id in controls::RULES.iter().flat_map(|(on, gain)| [*on, *gain]) {
        on_input(app, id, "change");
    }
    on_input(app, controls::LOAD, "change");
    for id in controls::RESTARTING {
        on_input(app, id, "change");
    }
    for id in ["rate", "leg", "preset", "follow", "contacts", "trails"] {
        on_input(app, id, "change");
    }
    on_input(app, "hold", "click");
    on(app, "copy-link", "click", |a| {
        a.write_link();
        let url = input(&a.doc, "link").map(|i| i.value()).unwrap_or_default();
        let copied = web_sys::window()
            .map(|w| w.navigator())
            .and_then(|n| js_sys::Reflect::get(&n, &"clipboard".into()).ok())
            .and_then(|c| {
                let write = js_sys::Reflect::get(&c, &"writeText".into()).ok()?;
                let f: js_sys::Function = write.dyn_into().ok()?;
                f.call1(&c, &url.into()).ok()
            })
            .is_some();
        if !copied && let Some(i) = input(&a.doc, "link") {
            i.select();
        }
        set_text(
            &a.doc,
            "status",
            if copied {
                "link copied"
            } else {
                "select the link and copy it"
            },
        );
    });
    for (id, view) in [
        ("view-orbit", ViewHint::Orbit),
        ("view-side", ViewHint::Side),
        ("view-top", ViewHint::Top),
    ] {
        on(app, id, "click", move |p| {
            p.command(Command::SetView { view })
        });
    }
    on(app, "download-steps", "click", |a| {
        let svg = a.session.step_pattern_svg();
        let _ = download(&a.doc, "step-pattern.svg", "image/svg+xml", &svg);
    });
    on(app, "download-tarsus", "click", |a| {
        let svg = a.session.tarsus_svg();
        let _ = download(&a.doc, "tarsus-path.svg", "image/svg+xml", &svg);
    });
    on(app, "download-angles", "click", |a| {
        let svg = a.session.angles_svg();
        let _ = download(&a.doc, "joint-angles.svg", "image/svg+xml", &svg);
    });
    on(app, "download-csv", "click", |a| {
        let _ = download(&a.doc, "carausius-run.csv", "text/csv", &a.session.csv());
    });
    on(app, "download-png", "click", |a| {
        // Drawn and read in the same task, while the canvas still holds the frame.
        a.draw_3d();
        if let Some(url) = a.view.as_ref().and_then(|v| v.canvas.to_data_url().ok()) {
            let _ = download_url(&a.doc, "carausius-3d.png", &url);
        }
    });
}

/// A click on the step pattern: why the lift-off or touchdown under it happened then.
fn wire_explain(app: &Shared, doc: &web_sys::Document) -> Result<(), JsValue> {
    let Some(plot) = doc.get_element_by_id("step-pattern") else {
        return Ok(());
    };
    let app = app.clone();
    let target = plot.clone();
    let click = Closure::<dyn Fn(web_sys::MouseEvent)>::new(move |e: web_sys::MouseEvent| {
        let Some(svg) = target.query_selector("svg").ok().flatten() else {
            return;
        };
        let r = svg.get_bounding_client_rect();
        let bbox = (r.left(), r.top(), r.width(), r.height());
        let mut a = app.borrow_mut();
        let text = match a
            .session
            .why_at_click(bbox, e.client_x() as f64, e.client_y() as f64)
        {
            Some(why) => why.to_string(),
            None => "No lift-off or touchdown there: click on one of the small circles, open where a leg lifts off, filled where it touches down.".to_string(),
        };
        set_text(&a.doc, "why", &text);
        show(&a.doc, "why-box", true);
        a.explained = Some(text);
    });
    plot.add_event_listener_with_callback("click", click.as_ref().unchecked_ref())?;
    click.forget();
    Ok(())
}

/// The timeline as a slider over the history: a click or a drag scrubs to the moment under
/// the pointer, the keys of [`carausius_session::Session::scrub_key`] move it; the buttons
/// beside it go on from there or back to live.
fn wire_history(app: &Shared, doc: &web_sys::Document) -> Result<(), JsValue> {
    on(app, "go-on", "click", |p| p.command(Command::GoOn));
    on(app, "back-to-live", "click", |p| p.command(Command::Live));
    let Some(timeline) = doc.get_element_by_id("timeline") else {
        return Ok(());
    };
    let dragging = Rc::new(std::cell::Cell::new(false));
    let listen = |name: &str, f: Box<dyn Fn(PointerEvent)>| -> Result<(), JsValue> {
        let c = Closure::<dyn Fn(PointerEvent)>::new(f);
        timeline.add_event_listener_with_callback(name, c.as_ref().unchecked_ref())?;
        c.forget();
        Ok(())
    };
    // The moment under the pointer, in the drawing's own pixels.
    let moment = {
        let timeline = timeline.clone();
        move |p: &Page, e: &PointerEvent| {
            let svg = timeline.query_selector("svg").ok().flatten()?;
            let r = svg.get_bounding_client_rect();
            let w = carausius_session::explain::TIMELINE.0;
            let x = (e.client_x() as f64 - r.left()) * w / r.width().max(1.0);
            p.session.timeline_time(x)
        }
    };
    let moment = Rc::new(moment);
    {
        let (app, dragging, moment, target) = (
            app.clone(),
            dragging.clone(),
            moment.clone(),
            timeline.clone(),
        );
        listen(
            "pointerdown",
            Box::new(move |e: PointerEvent| {
                let _ = target.set_pointer_capture(e.pointer_id());
                dragging.set(true);
                let mut a = app.borrow_mut();
                a.pending_scrub = moment(&a, &e).or(a.pending_scrub);
            }),
        )?;
    }
    {
        let (app, dragging, moment) = (app.clone(), dragging.clone(), moment.clone());
        listen(
            "pointermove",
            Box::new(move |e: PointerEvent| {
                if dragging.get() {
                    let mut a = app.borrow_mut();
                    a.pending_scrub = moment(&a, &e).or(a.pending_scrub);
                }
            }),
        )?;
    }
    for name in ["pointerup", "pointercancel"] {
        let dragging = dragging.clone();
        listen(name, Box::new(move |_| dragging.set(false)))?;
    }
    let app = app.clone();
    let keys = Closure::<dyn Fn(web_sys::KeyboardEvent)>::new(move |e: web_sys::KeyboardEvent| {
        let mut a = app.borrow_mut();
        if let Some(c) = a.session.scrub_key(&e.key(), e.shift_key()) {
            e.prevent_default();
            e.stop_propagation();
            a.pending_scrub = None;
            a.command(c);
        }
    });
    timeline.add_event_listener_with_callback("keydown", keys.as_ref().unchecked_ref())?;
    keys.forget();
    Ok(())
}

fn wire_keys(app: &Shared, doc: &web_sys::Document) -> Result<(), JsValue> {
    let app = app.clone();
    let keys = Closure::<dyn Fn(web_sys::KeyboardEvent)>::new(move |e: web_sys::KeyboardEvent| {
        let tag = e
            .target()
            .and_then(|t| t.dyn_into::<web_sys::HtmlElement>().ok())
            .map(|el| el.tag_name());
        let typing = tag
            .as_deref()
            .is_some_and(|t| matches!(t, "INPUT" | "SELECT" | "TEXTAREA"));
        // Space and Enter on a focused button or summary press it, as everywhere else.
        let pressing = tag
            .as_deref()
            .is_some_and(|t| matches!(t, "BUTTON" | "SUMMARY"))
            && matches!(e.key().as_str(), " " | "Enter");
        if (typing && e.key() != "Escape") || pressing {
            return;
        }
        let mut a = app.borrow_mut();
        if let Some(c) = a.session.key_command(&e.key()) {
            if e.key() == " " {
                e.prevent_default();
            }
            a.command(c);
        }
    });
    doc.add_event_listener_with_callback("keydown", keys.as_ref().unchecked_ref())?;
    keys.forget();
    Ok(())
}

/// Mouse and touch on the canvas: drag to orbit, shift- or two-finger drag to pan, wheel or
/// pinch to zoom, a click (with a finger: a long press) on a leg to hold it.
fn wire_pointer(app: &Shared, canvas: &HtmlCanvasElement) -> Result<(), JsValue> {
    #[derive(Default)]
    struct Drag {
        pointers: Vec<(i32, f32, f32)>,
        moved: f32,
        spread: Option<f32>,
        /// When the last pointer went down, ms (a touch holds a leg only on a long press).
        down_at: f64,
    }
    let drag = Rc::new(RefCell::new(Drag::default()));
    let listen = |name: &str, f: Box<dyn Fn(PointerEvent)>| -> Result<(), JsValue> {
        let c = Closure::<dyn Fn(PointerEvent)>::new(f);
        canvas.add_event_listener_with_callback(name, c.as_ref().unchecked_ref())?;
        c.forget();
        Ok(())
    };
    {
        let drag = drag.clone();
        let canvas = canvas.clone();
        listen(
            "pointerdown",
            Box::new(move |e: PointerEvent| {
                let _ = canvas.set_pointer_capture(e.pointer_id());
                let mut d = drag.borrow_mut();
                d.pointers
                    .push((e.pointer_id(), e.offset_x() as f32, e.offset_y() as f32));
                d.moved = 0.0;
                d.spread = None;
                d.down_at = e.time_stamp();
            }),
        )?;
    }
    {
        let drag = drag.clone();
        let app = app.clone();
        listen(
            "pointermove",
            Box::new(move |e: PointerEvent| {
                let mut d = drag.borrow_mut();
                let Some(k) = d.pointers.iter().position(|p| p.0 == e.pointer_id()) else {
                    return;
                };
                let (x, y) = (e.offset_x() as f32, e.offset_y() as f32);
                let (dx, dy) = (x - d.pointers[k].1, y - d.pointers[k].2);
                d.pointers[k] = (e.pointer_id(), x, y);
                d.moved += dx.abs() + dy.abs();
                let mut a = app.borrow_mut();
                let Some(view) = a.view.as_mut() else { return };
                if d.pointers.len() >= 2 {
                    let (p, q) = (d.pointers[0], d.pointers[1]);
                    let spread = ((p.1 - q.1).powi(2) + (p.2 - q.2).powi(2)).sqrt();
                    if let Some(old) = d.spread {
                        view.camera.zoom(old / spread.max(1.0));
                    }
                    d.spread = Some(spread);
                    let h = view.css_size().y;
                    view.camera.pan(dx / 2.0, dy / 2.0, h);
                } else if e.shift_key() || e.buttons() & 2 != 0 {
                    let h = view.css_size().y;
                    view.camera.pan(dx, dy, h);
                } else {
                    view.camera.orbit(dx, dy);
                }
            }),
        )?;
    }
    for name in ["pointerup", "pointercancel"] {
        let drag = drag.clone();
        let app = app.clone();
        let is_up = name == "pointerup";
        listen(
            name,
            Box::new(move |e: PointerEvent| {
                let mut d = drag.borrow_mut();
                // A touch must stay still: a finger wobbles more than a mouse.
                let still = d.moved
                    < if e.pointer_type() == "touch" {
                        10.0
                    } else {
                        4.0
                    };
                let was_click = d.pointers.len() == 1
                    && still
                    && crate::classroom::holds(&e.pointer_type(), e.time_stamp() - d.down_at);
                d.pointers.retain(|p| p.0 != e.pointer_id());
                if is_up && was_click {
                    let mut a = app.borrow_mut();
                    let duration = number(&a.doc, "hold-duration").unwrap_or(f64::NAN);
                    a.hold_at(e.offset_x() as f32, e.offset_y() as f32, duration);
                }
            }),
        )?;
    }
    let app = app.clone();
    let wheel = Closure::<dyn Fn(WheelEvent)>::new(move |e: WheelEvent| {
        e.prevent_default();
        if let Some(v) = app.borrow_mut().view.as_mut() {
            v.camera.zoom((e.delta_y() as f32 * 0.001).exp());
        }
    });
    canvas.add_event_listener_with_callback("wheel", wheel.as_ref().unchecked_ref())?;
    wheel.forget();
    let menu = Closure::<dyn Fn(web_sys::Event)>::new(|e: web_sys::Event| e.prevent_default());
    canvas.add_event_listener_with_callback("contextmenu", menu.as_ref().unchecked_ref())?;
    menu.forget();
    Ok(())
}

fn start_loop(app: Shared) -> Result<(), JsValue> {
    let window = web_sys::window().ok_or("no window")?;
    let tick: FrameCallback = Rc::new(RefCell::new(None));
    let again = tick.clone();
    *tick.borrow_mut() = Some(Closure::new(move |now: f64| {
        let started = web_sys::window()
            .and_then(|w| w.performance())
            .map(|p| p.now());
        let mut a = app.borrow_mut();
        a.frame(now);
        if let (Some(t0), Some(t1)) = (
            started,
            web_sys::window()
                .and_then(|w| w.performance())
                .map(|p| p.now()),
        ) {
            a.frame_ms.push_back(t1 - t0);
            if a.frame_ms.len() > 600 {
                a.frame_ms.pop_front();
            }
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
        if let Some(doc) = web_sys::window().and_then(|w| w.document()) {
            set_text(&doc, "status", &message);
        }
    }));
}

/// How long the page waits for a graphics adapter, ms.
const ADAPTER_TIMEOUT_MS: i32 = 8000;

/// No 3D view: a plain message in its place, the canvas and its buttons hidden.
fn no_view(doc: &web_sys::Document, message: &str) {
    set_text(doc, "renderer", message);
    show(doc, "view", false);
    show(doc, "view-tools", false);
}

#[wasm_bindgen(start)]
pub fn start() -> Result<(), JsValue> {
    report_panics();
    let window = web_sys::window().ok_or("no window")?;
    let doc = window.document().ok_or("no document")?;
    if let Some(select) = doc.get_element_by_id("preset") {
        for p in presets::PRESETS {
            let option = doc.create_element("option")?;
            option.set_attribute("value", p.id)?;
            option.set_text_content(Some(p.name));
            select.append_child(&option)?;
        }
    }
    if let Some(key) = doc.get_element_by_id("view-key") {
        key.set_inner_html(&carausius_session::explain::arrow_key());
    }
    let app: Shared = Rc::new(RefCell::new(Page::new(doc.clone())));
    APP.with(|a| *a.borrow_mut() = Some(app.clone()));
    wire_controls(&app);
    wire_keys(&app, &doc)?;
    wire_explain(&app, &doc)?;
    wire_history(&app, &doc)?;
    let query = window.location().search().unwrap_or_default();
    let hash = window.location().hash().unwrap_or_default();
    let has_experiment = !hash.trim_start_matches('#').is_empty();
    if has_experiment {
        app.borrow_mut().open_link(&hash);
    }
    crate::classroom::start(&app, &doc, &query, has_experiment)?;
    {
        let app = app.clone();
        let changed = Closure::<dyn Fn()>::new(move || {
            let hash = web_sys::window()
                .and_then(|w| w.location().hash().ok())
                .unwrap_or_default();
            app.borrow_mut().open_link(&hash);
        });
        window.add_event_listener_with_callback("hashchange", changed.as_ref().unchecked_ref())?;
        changed.forget();
    }
    let force_webgl = query.contains("renderer=webgl");
    if let Some(id) = query
        .trim_start_matches('?')
        .split('&')
        .find_map(|kv| kv.strip_prefix("preset="))
    {
        app.borrow_mut()
            .command(Command::ApplyPreset { id: id.to_string() });
    }
    if let Some(canvas) = element::<HtmlCanvasElement>(&doc, "view") {
        wire_pointer(&app, &canvas)?;
        let view_app = app.clone();
        wasm_bindgen_futures::spawn_local(async move {
            match view3d::View3d::new(canvas, force_webgl).await {
                Ok(view) => {
                    let mut a = view_app.borrow_mut();
                    set_text(&a.doc, "renderer", &format!("3D view: {}", view.backend));
                    show(&a.doc, "view", true);
                    show(&a.doc, "view-tools", true);
                    a.view = Some(view);
                    a.show();
                    a.draw_3d();
                }
                Err(e) => {
                    web_sys::console::warn_1(&format!("carausius 3D view: {e}").into());
                    no_view(
                        &view_app.borrow().doc,
                        "This browser gives the page no 3D graphics (neither WebGPU nor WebGL2), so there is no 3D view. The plots and controls still work.",
                    );
                }
            }
        });
        // The adapter may never come (another tab may hold it): say so rather than wait.
        let waiting = app.clone();
        let timeout = Closure::once(move || {
            let a = waiting.borrow();
            if a.view.is_none()
                && a.doc
                    .get_element_by_id("renderer")
                    .and_then(|r| r.text_content())
                    .is_some_and(|t| t.contains("starting"))
            {
                no_view(
                    &a.doc,
                    "The 3D view did not start: the browser gave no graphics adapter within 8 s (another tab may be using it). The plots and controls still work; reload the page to try again.",
                );
            }
        });
        window.set_timeout_with_callback_and_timeout_and_arguments_0(
            timeout.as_ref().unchecked_ref(),
            ADAPTER_TIMEOUT_MS,
        )?;
        timeout.forget();
    }
    start_loop(app)?;
    if let Some(loading) = doc.get_element_by_id("loading") {
        loading.remove();
    }
    Ok(())
}

pub(crate) fn with_app<T>(f: impl FnOnce(&mut Page) -> T) -> Option<T> {
    APP.with(|a| a.borrow().as_ref().map(|app| f(&mut app.borrow_mut())))
}

/// The page's state, for tests and the curious: time, backend, gait metrics, the page's own
/// timing figures.
#[wasm_bindgen]
pub fn carausius_state() -> JsValue {
    with_app(|a| {
        let mut frames: Vec<f64> = a.frame_ms.iter().copied().collect();
        carausius_sim::order::sort_by(&mut frames, f64::total_cmp);
        let p95 = frames.get(frames.len() * 95 / 100).copied().unwrap_or(0.0);
        #[derive(serde::Serialize)]
        struct State<'a> {
            t: f64,
            playing: bool,
            renderer: Option<&'a str>,
            first_insect_frame_ms: Option<f64>,
            frame_ms_p95: f64,
            frames: usize,
            /// 3D frames drawn (a frame that would draw the same is skipped).
            frames_drawn: u64,
            metrics: Option<&'a carausius_sim::GaitMetrics>,
            held: Vec<&'static str>,
            fingerprint: Option<String>,
            /// The link of the experiment (a fragment).
            link: String,
            /// Mean main-thread ms per frame: simulating, drawing in 3D, plotting.
            frame_mean_ms: [f64; 3],
            /// In the last 3D frame: rule arrows drawn, and support polygon edges.
            rule_arrows: usize,
            support_edges: usize,
            /// The last explanation shown for a click on the step pattern.
            explained: Option<&'a str>,
            /// The moment on screen (the live time `t` unless scrubbing), and the history
            /// one can scrub through.
            shown_t: f64,
            scrubbing: bool,
            history: (f64, f64),
            history_bytes: usize,
        }
        let state = State {
            t: a.session.sim().t,
            playing: a.session.clock().playing,
            renderer: a.view.as_ref().map(|v| v.backend.as_str()),
            first_insect_frame_ms: a.first_insect_frame,
            frame_ms_p95: p95,
            frames: frames.len(),
            frames_drawn: a.view.as_ref().map_or(0, |v| v.frames_drawn),
            metrics: a.session.metrics(),
            held: a.session.held().iter().map(|l| l.name()).collect(),
            fingerprint: a.session.fingerprint().map(|f| format!("{f:016x}")),
            link: a.session.link(),
            frame_mean_ms: {
                let [sim, view, plots, n] = a.frame_parts;
                let n = n.max(1.0);
                [sim / n, view / n, plots / n]
            },
            rule_arrows: a.drawn.0,
            support_edges: a.drawn.1,
            explained: a.explained.as_deref(),
            shown_t: a.session.shown_time(),
            scrubbing: a.session.scrubbing(),
            history: a.session.history_range(),
            history_bytes: a.session.history_bytes(),
        };
        let json = serde_wasm_bindgen::Serializer::json_compatible();
        serde::Serialize::serialize(&state, &json).unwrap_or(JsValue::NULL)
    })
    .unwrap_or(JsValue::NULL)
}

/// Simulates `seconds` at once (tests of long runs).
#[wasm_bindgen]
pub fn carausius_fast_forward(seconds: f64) {
    with_app(|a| {
        a.session.fast_forward(seconds);
        a.show();
        a.draw_plots();
    });
}

/// Simulates up to simulated time `t` (to the nearest step), to compare pages at one moment.
#[wasm_bindgen]
pub fn carausius_run_to(t: f64) {
    with_app(|a| {
        a.session.run_to(t);
        a.show();
        a.draw_plots();
    });
}

/// Where something is drawn on the canvas, CSS pixels `[x, y]`, or null: `"body"` for the
/// middle of the body, a leg name (`"R2"`) for the middle of that leg's tibia, and with
/// `.tarsus` (`"R2.tarsus"`) for its tarsus.
#[wasm_bindgen]
pub fn carausius_screen_position(what: &str) -> JsValue {
    with_app(|a| {
        let p = if what == "body" {
            a.body_position()
        } else if let Some(leg) = what.strip_suffix(".tarsus") {
            LegId::parse(leg).and_then(|l| a.joint_position(l, 3))
        } else if let Some(leg) = what.strip_suffix(".knee") {
            LegId::parse(leg).and_then(|l| a.joint_position(l, 2))
        } else {
            LegId::parse(what).and_then(|l| a.leg_position(l))
        }?;
        Some(serde_wasm_bindgen::to_value(&[p.x, p.y]).unwrap_or(JsValue::NULL))
    })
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

/// Benchmark: `frames` animation frames run at once, as at 60 per second, of the page's walk
/// played afresh from simulated time `t0`, with or without what explains the walk (support
/// polygon, shadows, rule arrows, the margin and timeline plots): the mean main-thread ms per
/// frame `[simulating, drawing in 3D, the rest]`, or null before the page has started. The
/// walk on screen is kept.
#[wasm_bindgen]
pub fn carausius_bench_frames(t0: f64, frames: u32, explain: bool) -> JsValue {
    with_app(|a| serde_wasm_bindgen::to_value(&a.time_frames(t0, frames, explain)).ok())
        .flatten()
        .unwrap_or(JsValue::NULL)
}

/// Size of the WebAssembly memory, bytes (the page's heap figure).
#[wasm_bindgen]
pub fn carausius_memory_bytes() -> f64 {
    (core::arch::wasm32::memory_size(0) * 65536) as f64
}

/// Benchmark: nanoseconds per time step of the whole insect (six legs, all rules) in rounds on
/// the walk of `carausius_sim::bench` (40 mm/s on flat ground, after 5 s of walking), the same
/// walk and rounds as `carausius bench-step` natively: `{fastest_ns, median_ns, rounds_ns}`, or
/// null without a clock.
#[wasm_bindgen]
pub fn carausius_bench_step() -> JsValue {
    let Some(perf) = web_sys::window().and_then(|w| w.performance()) else {
        return JsValue::NULL;
    };
    carausius_sim::bench::time_steps(|| perf.now())
        .and_then(|t| serde_wasm_bindgen::to_value(&t).ok())
        .unwrap_or(JsValue::NULL)
}

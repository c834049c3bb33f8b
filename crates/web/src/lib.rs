//! # carausius-web: the walking model live in the page
//!
//! A thin wasm-bindgen layer over `carausius-sim` and `carausius-plot`: it owns time (a
//! `requestAnimationFrame` loop stepping the simulation at its fixed time step, in real time
//! times the playback rate), reads the controls of `web/index.html`, and draws the live step
//! pattern and gait metrics. Nothing here changes the model.

use std::cell::RefCell;
use std::collections::VecDeque;
use std::rc::Rc;

use carausius_plot::Figure;
use carausius_sim::{
    GaitMetrics, LegId, Sample, Scenario, Simulation, StartPosture, StepEvent, Terrain, Trace,
};
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{Document, HtmlElement, HtmlInputElement, HtmlSelectElement};

/// Seconds of walking the live plot shows.
const WINDOW: f64 = 6.0;
/// Time between plotted samples, s.
const SAMPLE: f64 = 0.01;
/// At most this much simulated time per animation frame, s: a slow machine or a hidden tab
/// falls behind real time instead of freezing the page.
const MAX_PER_FRAME: f64 = 0.25;

struct App {
    doc: Document,
    sim: Simulation,
    samples: VecDeque<Sample>,
    events: VecDeque<StepEvent>,
    playing: bool,
    last_frame: Option<f64>,
    owed: f64,
    since_sample: f64,
    since_metrics: f64,
}

fn element<T: JsCast>(doc: &Document, id: &str) -> Option<T> {
    doc.get_element_by_id(id)?.dyn_into::<T>().ok()
}

fn input(doc: &Document, id: &str) -> Option<HtmlInputElement> {
    element(doc, id)
}

fn select_value(doc: &Document, id: &str) -> String {
    element::<HtmlSelectElement>(doc, id).map_or_else(String::new, |s| s.value())
}

fn set_text(doc: &Document, id: &str, text: &str) {
    if let Some(e) = doc.get_element_by_id(id) {
        e.set_text_content(Some(text));
    }
}

impl App {
    fn new(doc: Document) -> App {
        let scenario = Scenario {
            duration: 3600.0,
            ..Scenario::default()
        };
        let sim = Simulation::new(&scenario).expect("the default scenario is valid");
        let mut app = App {
            doc,
            sim,
            samples: VecDeque::new(),
            events: VecDeque::new(),
            playing: true,
            last_frame: None,
            owed: 0.0,
            since_sample: 0.0,
            since_metrics: 0.0,
        };
        app.reset();
        app
    }

    /// The scenario the controls describe. Values outside their range fall back to the
    /// default, with a message in the status line.
    fn scenario_from_controls(&self) -> (Scenario, Vec<String>) {
        let d = &self.doc;
        let mut warnings = Vec::new();
        let mut s = Scenario {
            duration: 3600.0,
            ..Scenario::default()
        };
        if let Some(v) = input(d, "speed").map(|i| i.value_as_number()) {
            s.speed = v;
        }
        s.start = match select_value(d, "start").as_str() {
            "random" => StartPosture::Random,
            "contralateral-equal" => StartPosture::ContralateralEqual,
            _ => StartPosture::Default,
        };
        match input(d, "seed").map(|i| i.value_as_number()) {
            Some(v) if v.is_finite() && v >= 0.0 && v <= 1e15 => s.seed = v as u64,
            Some(_) => warnings.push("seed must be a whole number from 0: using 1".to_string()),
            None => {}
        }
        s.terrain = match select_value(d, "terrain").as_str() {
            "obstacle" => Terrain::Obstacle {
                x0: 60.0,
                length: 20.0,
                height: 4.0,
            },
            "hole" => Terrain::Hole {
                x0: 60.0,
                length: 30.0,
                depth: 3.0,
            },
            "rough" => Terrain::Rough {
                amplitude: 1.5,
                wavelength: 12.0,
                seed: s.seed,
            },
            _ => Terrain::Flat,
        };
        s.coordination = self.coordination_from_controls();
        if let Err(e) = s.validate() {
            warnings.push(format!("{e}: using the default"));
            s = Scenario {
                duration: 3600.0,
                ..Scenario::default()
            };
        }
        (s, warnings)
    }

    fn coordination_from_controls(&self) -> carausius_sim::coordination::Coordination {
        let on: Vec<u8> = (1..=4)
            .filter(|n| input(&self.doc, &format!("rule{n}")).is_none_or(|i| i.checked()))
            .collect();
        let mut c = carausius_sim::coordination::Coordination::default();
        c.enable_only(&on);
        c
    }

    fn reset(&mut self) {
        let (scenario, warnings) = self.scenario_from_controls();
        match Simulation::new(&scenario) {
            Ok(sim) => self.sim = sim,
            Err(e) => {
                set_text(&self.doc, "status", &format!("cannot start: {e}"));
                return;
            }
        }
        self.samples.clear();
        self.events.clear();
        self.samples.push_back(Sample::of(&self.sim));
        self.owed = 0.0;
        self.since_sample = 0.0;
        self.since_metrics = f64::INFINITY;
        set_text(&self.doc, "status", &warnings.join("; "));
        self.draw();
    }

    /// Steps the simulation through `seconds` of simulated time.
    fn advance(&mut self, seconds: f64) {
        let dt = self.sim.scenario().dt;
        self.owed += seconds.min(MAX_PER_FRAME);
        while self.owed >= dt {
            self.owed -= dt;
            self.sim.step();
            self.events.extend(self.sim.events().copied());
            self.since_sample += dt;
            self.since_metrics += dt;
            if self.since_sample >= SAMPLE - 1e-9 {
                self.since_sample = 0.0;
                self.samples.push_back(Sample::of(&self.sim));
            }
        }
        let oldest = self.sim.t - WINDOW;
        while self.samples.front().is_some_and(|s| s.t < oldest) {
            self.samples.pop_front();
        }
        while self.events.front().is_some_and(|e| e.t < oldest) {
            self.events.pop_front();
        }
    }

    fn frame(&mut self, now_ms: f64) {
        let rate = input(&self.doc, "rate")
            .map(|i| i.value_as_number())
            .filter(|r| r.is_finite())
            .unwrap_or(1.0)
            .clamp(0.1, 4.0);
        if let (true, Some(last)) = (self.playing, self.last_frame) {
            self.advance(((now_ms - last) / 1000.0).max(0.0) * rate);
            self.draw();
        }
        self.last_frame = Some(now_ms);
    }

    fn draw(&mut self) {
        let samples: Vec<Sample> = self.samples.iter().copied().collect();
        let plot = carausius_plot::step_pattern(
            &samples,
            &self.sim.scenario().step,
            &Figure::new(720.0, 360.0, "Step pattern (leg-tip x; return stroke up)"),
        );
        if let Some(e) = self.doc.get_element_by_id("step-pattern") {
            e.set_inner_html(&plot);
        }
        set_text(
            &self.doc,
            "clock",
            &format!("t = {:.2} s, {:.0} mm/s", self.sim.t, self.sim.speed()),
        );
        if self.since_metrics >= 0.5 {
            self.since_metrics = 0.0;
            self.show_metrics(samples);
        }
    }

    fn show_metrics(&self, samples: Vec<Sample>) {
        let from = samples.first().map_or(0.0, |s| s.t);
        let trace = Trace {
            dt: self.sim.scenario().dt,
            sample_interval: SAMPLE,
            samples,
            events: self.events.iter().copied().collect(),
        };
        let m = GaitMetrics::compute(&trace, from);
        let phases: Vec<String> = m
            .legs
            .iter()
            .map(|l| format!("{} {:.2}", l.leg, l.phase))
            .collect();
        set_text(&self.doc, "gait", &m.gait);
        set_text(&self.doc, "tcs", &format!("{:.2}", m.tcs));
        set_text(&self.doc, "swing", &format!("{:.3} s", m.swing_duration));
        set_text(&self.doc, "stance", &format!("{:.3} s", m.stance_duration));
        set_text(&self.doc, "in-swing", &m.max_legs_in_swing.to_string());
        set_text(&self.doc, "phases", &phases.join(", "));
    }

    fn toggle(&mut self) {
        self.playing = !self.playing;
        self.last_frame = None;
        if let Some(b) = element::<HtmlElement>(&self.doc, "play") {
            b.set_text_content(Some(if self.playing { "Pause" } else { "Play" }));
        }
    }

    fn single_step(&mut self) {
        if self.playing {
            self.toggle();
        }
        self.advance(SAMPLE);
        self.since_metrics = f64::INFINITY;
        self.draw();
    }
}

type Shared = Rc<RefCell<App>>;

/// Calls `handler` on the app when element `id` fires `event`.
fn on(app: &Shared, id: &str, event: &str, handler: impl Fn(&mut App) + 'static) {
    let doc = app.borrow().doc.clone();
    let Some(target) = doc.get_element_by_id(id) else {
        return;
    };
    let app = app.clone();
    let closure = Closure::<dyn Fn()>::new(move || handler(&mut app.borrow_mut()));
    let _ = target.add_event_listener_with_callback(event, closure.as_ref().unchecked_ref());
    closure.forget();
}

#[wasm_bindgen(start)]
pub fn start() -> Result<(), JsValue> {
    let window = web_sys::window().ok_or("no window")?;
    let doc = window.document().ok_or("no document")?;
    let app: Shared = Rc::new(RefCell::new(App::new(doc.clone())));

    on(&app, "play", "click", App::toggle);
    on(&app, "step", "click", App::single_step);
    on(&app, "reset", "click", App::reset);
    for id in ["start", "seed", "terrain"] {
        on(&app, id, "change", App::reset);
    }
    on(&app, "speed", "input", |a| {
        let v = input(&a.doc, "speed").map_or(40.0, |i| i.value_as_number());
        a.sim.set_speed(v);
        set_text(&a.doc, "speed-value", &format!("{v:.0} mm/s"));
    });
    for n in 1..=4 {
        on(&app, &format!("rule{n}"), "change", |a| {
            let c = a.coordination_from_controls();
            if let Err(e) = a.sim.set_coordination(c) {
                set_text(&a.doc, "status", &e.to_string());
            }
        });
    }
    on(&app, "hold", "click", |a| {
        let leg = LegId::parse(&select_value(&a.doc, "hold-leg")).unwrap_or(LegId::R2);
        a.sim.hold(leg, 0.5);
    });
    {
        let app = app.clone();
        let keys =
            Closure::<dyn Fn(web_sys::KeyboardEvent)>::new(move |e: web_sys::KeyboardEvent| {
                let target_is_field = e
                    .target()
                    .and_then(|t| t.dyn_into::<HtmlInputElement>().ok())
                    .is_some_and(|i| i.type_() == "number");
                if target_is_field {
                    return;
                }
                let mut a = app.borrow_mut();
                match e.key().as_str() {
                    " " => {
                        e.prevent_default();
                        a.toggle();
                    }
                    "ArrowRight" => a.single_step(),
                    "r" => a.reset(),
                    _ => {}
                }
            });
        doc.add_event_listener_with_callback("keydown", keys.as_ref().unchecked_ref())?;
        keys.forget();
    }

    // The animation loop.
    let tick: Rc<RefCell<Option<Closure<dyn Fn(f64)>>>> = Rc::new(RefCell::new(None));
    let again = tick.clone();
    *tick.borrow_mut() = Some(Closure::new(move |now: f64| {
        app.borrow_mut().frame(now);
        if let (Some(w), Some(cb)) = (web_sys::window(), again.borrow().as_ref()) {
            let _ = w.request_animation_frame(cb.as_ref().unchecked_ref());
        }
    }));
    if let Some(cb) = tick.borrow().as_ref() {
        window.request_animation_frame(cb.as_ref().unchecked_ref())?;
    }
    if let Some(loading) = doc.get_element_by_id("loading") {
        loading.remove();
    }
    Ok(())
}

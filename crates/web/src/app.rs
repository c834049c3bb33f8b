//! The page's state: the running simulation, the bounded windows the plots draw from, the
//! controls, and the 3D view. The app owns time; the model knows nothing of it.

use std::collections::VecDeque;

use carausius_plot::{Figure, PathFrame};
use carausius_render::{SceneOptions, View};
use carausius_sim::coordination::Coordination;
use carausius_sim::scenario::GAIN_RANGE;
use carausius_sim::{
    GaitMetrics, LegId, Sample, Scenario, Simulation, StartPosture, StepEvent, Terrain, Trace,
};
use web_sys::Document;

use crate::dom::*;
use crate::view3d::View3d;
use carausius_sim::presets::{self, Preset, ViewHint};

/// Seconds of walking the live plots show.
pub const WINDOW: f64 = 6.0;
/// Seconds of the run kept for the CSV download.
pub const CSV_WINDOW: f64 = 60.0;
/// Time between plotted samples, s.
pub const SAMPLE: f64 = 0.01;
/// At most this much simulated time per animation frame, s: a slow machine or a hidden tab
/// falls behind real time instead of freezing the page.
const MAX_PER_FRAME: f64 = 0.25;

/// The rule paths' controls, in the order of `coordination::PATHS`: (checkbox id, gain input
/// id).
pub const PATHS: [(&str, &str); 7] = [
    ("rule1", "gain-rule1"),
    ("rule1-contra", "gain-rule1-contra"),
    ("rule2", "gain-rule2"),
    ("rule2-contra", "gain-rule2-contra"),
    ("rule3", "gain-rule3"),
    ("rule3-contra", "gain-rule3-contra"),
    ("rule4", "gain-rule4"),
];

pub struct App {
    pub doc: Document,
    pub sim: Simulation,
    samples: VecDeque<Sample>,
    history: VecDeque<Sample>,
    events: VecDeque<StepEvent>,
    pub playing: bool,
    last_frame: Option<f64>,
    owed: f64,
    since_sample: f64,
    since_plots: f64,
    since_metrics: f64,
    /// Which plot the next frame redraws: one per frame, so no frame pays for all three.
    next_plot: usize,
    pub leg: LegId,
    pub view: Option<View3d>,
    /// Main-thread milliseconds of the last frames (for the page's own figures).
    pub frame_ms: VecDeque<f64>,
    /// `performance.now()` when the first frame with the insect was drawn.
    pub first_insect_frame: Option<f64>,
    pub metrics: Option<GaitMetrics>,
    warnings: Vec<String>,
    /// The link needs rewriting (the scenario changed); done at most a few times a second.
    link_dirty: bool,
    since_link: f64,
    /// Run fingerprint of the scenario in the link.
    pub fingerprint: Option<String>,
    pub sweep: Option<SweepJob>,
    /// Main-thread milliseconds spent, summed over frames: simulating, drawing in 3D, plotting
    /// (with the sweep), and the number of frames.
    pub frame_parts: [f64; 4],
    /// The last touchdowns, for the trails: (leg, world position).
    footprints: VecDeque<(LegId, glam::Vec3)>,
}

/// How many footprints the trails keep.
const FOOTPRINTS: usize = 72;

/// A speed sweep running in the background of the page, a few milliseconds per frame.
pub struct SweepJob {
    base: Scenario,
    speeds: Vec<f64>,
    next: usize,
    current: Option<carausius_sim::trace::Recorder>,
    pub points: Vec<carausius_plot::SweepPoint>,
}

/// Main-thread milliseconds a frame may spend on a sweep.
const SWEEP_BUDGET_MS: f64 = 4.0;
/// Simulated time of each run of a sweep, and the start of its measuring window, s.
const SWEEP_RUN: f64 = 20.0;
const SWEEP_SETTLE: f64 = 5.0;

impl App {
    pub fn new(doc: Document) -> App {
        let sim =
            Simulation::new(&Self::default_scenario()).expect("the default scenario is valid");
        let mut app = App {
            doc,
            sim,
            samples: VecDeque::new(),
            history: VecDeque::new(),
            events: VecDeque::new(),
            playing: true,
            last_frame: None,
            owed: 0.0,
            since_sample: 0.0,
            since_plots: 0.0,
            since_metrics: 0.0,
            next_plot: 0,
            leg: LegId::R1,
            view: None,
            frame_ms: VecDeque::new(),
            first_insect_frame: None,
            metrics: None,
            warnings: Vec::new(),
            link_dirty: true,
            since_link: 0.0,
            fingerprint: None,
            sweep: None,
            frame_parts: [0.0; 4],
            footprints: VecDeque::new(),
        };
        app.reset();
        app
    }

    /// The page walks on past a scenario's duration: it owns time, and the duration only
    /// bounds recorded runs (and so the link leaves it at its default).
    fn default_scenario() -> Scenario {
        Scenario::default()
    }

    /// The number in `id`, clamped to `range`; a warning names the field when it was not
    /// usable as given.
    fn read(&mut self, id: &str, range: (f64, f64), default: f64) -> f64 {
        match number(&self.doc, id) {
            Some(v) if v >= range.0 && v <= range.1 => v,
            Some(v) => {
                let c = v.clamp(range.0, range.1);
                self.warnings.push(format!(
                    "{id}: {v} is outside {}–{}, using {c}",
                    range.0, range.1
                ));
                set_number(&self.doc, id, c);
                c
            }
            None => {
                self.warnings
                    .push(format!("{id}: not a number, using {default}"));
                set_number(&self.doc, id, default);
                default
            }
        }
    }

    pub fn coordination_from_controls(&mut self) -> Coordination {
        let mut c = Coordination::default();
        let defaults: Vec<f64> = c.paths().iter().map(|p| p.gain).collect();
        let values: Vec<(bool, f64)> = PATHS
            .iter()
            .zip(&defaults)
            .map(|((on, gain), d)| (checked(&self.doc, on), self.read(gain, GAIN_RANGE, *d)))
            .collect();
        for (p, (on, gain)) in c.paths_mut().into_iter().zip(values) {
            p.enabled = on;
            p.gain = gain;
        }
        c
    }

    /// The scenario the controls describe: the running one (which may hold fields from a link
    /// that no control shows) with the controls' values.
    pub fn scenario_from_controls(&mut self) -> Scenario {
        let mut s = self.sim.scenario().clone();
        s.speed = self.read("speed", carausius_sim::scenario::SPEED_RANGE, 40.0);
        s.start = match select_value(&self.doc, "start").as_str() {
            "random" => StartPosture::Random,
            "contralateral-equal" => StartPosture::ContralateralEqual,
            _ => StartPosture::Default,
        };
        s.seed = self.read("seed", (0.0, 1e9), 1.0) as u64;
        let x0 = self.read("terrain-x0", (-1e3, 1e4), 60.0);
        let length = self.read("terrain-length", (0.5, 1e4), 20.0);
        s.terrain = match select_value(&self.doc, "terrain").as_str() {
            "obstacle" => Terrain::Obstacle {
                x0,
                length,
                height: self.read(
                    "terrain-size",
                    (0.0, carausius_sim::terrain::MAX_STEP_HEIGHT),
                    4.0,
                ),
            },
            "hole" => Terrain::Hole {
                x0,
                length,
                depth: self.read(
                    "terrain-size",
                    (0.0, carausius_sim::terrain::MAX_HOLE_DEPTH),
                    3.0,
                ),
            },
            "rough" => Terrain::Rough {
                amplitude: self.read(
                    "terrain-size",
                    (0.0, carausius_sim::terrain::MAX_ROUGH_AMPLITUDE),
                    1.5,
                ),
                wavelength: 12.0,
                seed: s.seed,
            },
            _ => Terrain::Flat,
        };
        s.coordination = self.coordination_from_controls();
        s
    }

    /// Sets the controls to show `s`.
    fn show_scenario(&self, s: &Scenario) {
        let d = &self.doc;
        set_number(d, "speed", s.speed);
        set_text(d, "speed-value", &format!("{:.0} mm/s", s.speed));
        set_select(
            d,
            "start",
            match s.start {
                StartPosture::Random => "random",
                StartPosture::ContralateralEqual => "contralateral-equal",
                _ => "default",
            },
        );
        set_number(d, "seed", s.seed as f64);
        let (kind, x0, length, size) = match s.terrain {
            Terrain::Flat => ("flat", 60.0, 20.0, 4.0),
            Terrain::Obstacle { x0, length, height } => ("obstacle", x0, length, height),
            Terrain::Hole { x0, length, depth } => ("hole", x0, length, depth),
            Terrain::Rough { amplitude, .. } => ("rough", 60.0, 20.0, amplitude),
        };
        set_select(d, "terrain", kind);
        set_number(d, "terrain-x0", x0);
        set_number(d, "terrain-length", length);
        set_number(d, "terrain-size", size);
        for ((on, gain), p) in PATHS.iter().zip(s.coordination.paths()) {
            set_checked(d, on, p.enabled);
            set_number(d, gain, p.gain);
        }
        set_select(d, "leg", self.leg.name());
    }

    /// Restarts from the controls.
    pub fn reset(&mut self) {
        self.warnings.clear();
        let s = self.scenario_from_controls();
        self.start(s);
    }

    /// Starts `scenario`; an invalid one gives a warning and the default walk.
    pub fn start(&mut self, scenario: Scenario) {
        match Simulation::new(&scenario) {
            Ok(sim) => self.sim = sim,
            Err(e) => {
                self.warnings.push(format!("{e}: using the default walk"));
                self.sim = Simulation::new(&Self::default_scenario()).expect("valid default");
            }
        }
        self.show_scenario(&self.sim.scenario().clone());
        self.samples.clear();
        self.history.clear();
        self.events.clear();
        self.footprints.clear();
        let first = Sample::of(&self.sim);
        self.samples.push_back(first);
        self.history.push_back(first);
        self.owed = 0.0;
        self.since_sample = 0.0;
        self.since_plots = f64::INFINITY;
        self.since_metrics = f64::INFINITY;
        set_text(&self.doc, "status", &self.warnings.join("; "));
        self.changed();
        self.draw_plots();
    }

    /// The scenario changed: the link and the fingerprint follow.
    pub fn changed(&mut self) {
        self.link_dirty = true;
    }

    /// Rewrites the page's link (`history.replaceState`) and the run fingerprint.
    pub fn update_link(&mut self) {
        self.link_dirty = false;
        self.since_link = 0.0;
        let fragment = carausius_sim::link::encode(self.sim.scenario());
        if let Some(w) = web_sys::window() {
            let href = w.location().href().unwrap_or_default();
            let base = href.split('#').next().unwrap_or_default().to_string();
            let url = format!("{base}#{fragment}");
            if let Ok(h) = w.history() {
                let _ = h.replace_state_with_url(&wasm_bindgen::JsValue::NULL, "", Some(&url));
            }
            if let Some(i) = input(&self.doc, "link") {
                i.set_value(&url);
            }
        }
        self.fingerprint = carausius_sim::Trace::fingerprint(self.sim.scenario())
            .ok()
            .map(|f| format!("{f:016x}"));
        set_text(
            &self.doc,
            "fingerprint",
            self.fingerprint.as_deref().unwrap_or("–"),
        );
    }

    /// Opens a link: its scenario, every control set from it, and a visible warning for
    /// anything that could not be read as it was.
    pub fn open_link(&mut self, link: &str) {
        let d = carausius_sim::link::decode(link);
        set_text(&self.doc, "warning", &d.warnings.join(" · "));
        show(&self.doc, "warning", !d.warnings.is_empty());
        set_text(&self.doc, "caption", "");
        set_select(&self.doc, "preset", "");
        self.warnings.clear();
        self.start(d.scenario);
    }

    pub fn apply_preset(&mut self, preset: &Preset) {
        self.warnings.clear();
        self.leg = preset.leg;
        if let Some(v) = self.view.as_mut() {
            v.camera.view = match preset.view {
                ViewHint::Orbit => View::Orbit,
                ViewHint::Side => View::Side,
                ViewHint::Top => View::Top,
            };
            v.camera.follow = true;
        }
        set_text(&self.doc, "caption", preset.caption);
        set_select(&self.doc, "preset", preset.id);
        self.start((preset.scenario)());
    }

    pub fn apply_preset_id(&mut self, id: &str) {
        if let Some(p) = presets::find(id) {
            self.apply_preset(p);
        } else {
            set_text(&self.doc, "caption", "");
        }
    }

    /// Steps the simulation through `seconds` of simulated time (at most `MAX_PER_FRAME` unless
    /// `unbounded`).
    pub fn advance(&mut self, seconds: f64, unbounded: bool) {
        let dt = self.sim.scenario().dt;
        self.owed += if unbounded {
            seconds
        } else {
            seconds.min(MAX_PER_FRAME)
        };
        while self.owed >= dt {
            self.owed -= dt;
            self.sim.step();
            self.events.extend(self.sim.events().copied());
            for e in self
                .sim
                .events()
                .filter(|e| e.kind == carausius_sim::EventKind::TouchDown)
            {
                self.footprints.push_back((e.leg, e.world.as_vec3()));
                if self.footprints.len() > FOOTPRINTS {
                    self.footprints.pop_front();
                }
            }
            self.since_sample += dt;
            self.since_plots += dt;
            self.since_metrics += dt;
            if self.since_sample >= SAMPLE - 1e-9 {
                self.since_sample = 0.0;
                let s = Sample::of(&self.sim);
                self.samples.push_back(s);
                self.history.push_back(s);
            }
            let t = self.sim.t;
            while self.samples.front().is_some_and(|s| s.t < t - WINDOW) {
                self.samples.pop_front();
            }
            while self.history.front().is_some_and(|s| s.t < t - CSV_WINDOW) {
                self.history.pop_front();
            }
            while self.events.front().is_some_and(|e| e.t < t - WINDOW) {
                self.events.pop_front();
            }
        }
    }

    /// One animation frame at `now_ms`.
    pub fn frame(&mut self, now_ms: f64) {
        let perf = web_sys::window().and_then(|w| w.performance());
        let clock = || perf.as_ref().map_or(0.0, |p| p.now());
        let t0 = clock();
        let rate = number(&self.doc, "rate").unwrap_or(1.0).clamp(0.1, 4.0);
        if let (true, Some(last)) = (self.playing, self.last_frame) {
            self.advance(((now_ms - last) / 1000.0).max(0.0) * rate, false);
        }
        self.last_frame = Some(now_ms);
        self.since_link += 1.0 / 60.0;
        if self.link_dirty && self.since_link >= 0.3 {
            self.update_link();
        }
        let t1 = clock();
        self.draw_3d();
        let t2 = clock();
        self.work_on_sweep();
        if self.since_plots >= 0.05 {
            self.since_plots = 0.0;
            self.draw_plot(self.next_plot);
            self.next_plot = (self.next_plot + 1) % 3;
        }
        let t3 = clock();
        for (part, ms) in self
            .frame_parts
            .iter_mut()
            .zip([t1 - t0, t2 - t1, t3 - t2, 1.0])
        {
            *part += ms;
        }
    }

    pub fn draw_3d(&mut self) {
        let options = SceneOptions {
            contacts: checked(&self.doc, "contacts"),
            highlight: Some(self.leg),
            ..SceneOptions::default()
        };
        if let Some(view) = self.view.as_mut() {
            let mut scene = carausius_render::scene(&self.sim, &options);
            if checked(&self.doc, "trails") {
                let prints: Vec<_> = self.footprints.iter().copied().collect();
                carausius_render::scene::add_footprints(&mut scene, &prints);
            }
            view.draw(&scene);
            if self.first_insect_frame.is_none() {
                self.first_insect_frame = web_sys::window()
                    .and_then(|w| w.performance())
                    .map(|p| p.now());
            }
        }
    }

    fn window_samples(&self) -> Vec<Sample> {
        self.samples.iter().copied().collect()
    }

    /// Every third sample of the window: 33 points a second is smooth at plot size and cuts
    /// the work of drawing to a third.
    fn plot_samples(&self) -> Vec<Sample> {
        self.samples.iter().step_by(3).copied().collect()
    }

    pub fn step_pattern_svg(&self) -> String {
        carausius_plot::step_pattern(
            &self.plot_samples(),
            &self.sim.scenario().step,
            &Figure::new(720.0, 330.0, "Step pattern: leg-tip x, return stroke up"),
        )
    }

    pub fn tarsus_svg(&self) -> String {
        let events: Vec<_> = self.events.iter().copied().collect();
        carausius_plot::tarsus_path(
            &self.plot_samples(),
            &events,
            self.leg,
            PathFrame::Body,
            &self.sim.scenario().terrain,
            &Figure::new(360.0, 260.0, format!("{} tarsus, side view", self.leg)),
        )
    }

    pub fn angles_svg(&self) -> String {
        carausius_plot::joint_angles(
            &self.plot_samples(),
            self.leg,
            &Figure::new(360.0, 260.0, format!("{} joint angles", self.leg)),
        )
    }

    pub fn csv(&self) -> String {
        let mut out = String::new();
        carausius_sim::trace::csv_header(&mut out);
        for s in &self.history {
            carausius_sim::trace::csv_row(&mut out, s);
        }
        out
    }

    /// Redraws all plots and the metrics.
    pub fn draw_plots(&mut self) {
        for k in 0..3 {
            self.draw_plot(k);
        }
    }

    /// Redraws plot `k` (0 step pattern, 1 tarsus path, 2 joint angles) and the clock; the
    /// metrics twice a second.
    fn draw_plot(&mut self, k: usize) {
        match k {
            0 => set_html(&self.doc, "step-pattern", &self.step_pattern_svg()),
            1 => set_html(&self.doc, "tarsus-path", &self.tarsus_svg()),
            _ => set_html(&self.doc, "joint-angles", &self.angles_svg()),
        }
        set_text(
            &self.doc,
            "clock",
            &format!("t = {:.2} s · {:.0} mm/s", self.sim.t, self.sim.speed()),
        );
        if self.since_metrics >= 0.5 {
            self.since_metrics = 0.0;
            self.show_metrics();
        }
    }

    fn show_metrics(&mut self) {
        let samples = self.window_samples();
        let from = samples.first().map_or(0.0, |s| s.t) + 1.0;
        let trace = Trace {
            dt: self.sim.scenario().dt,
            sample_interval: SAMPLE,
            samples,
            events: self.events.iter().copied().collect(),
        };
        let m = GaitMetrics::compute(&trace, from);
        let d = &self.doc;
        set_text(d, "gait", &m.gait);
        set_text(d, "tcs", &format!("{:.2}", m.tcs));
        set_text(d, "swing", &format!("{:.3} s", m.swing_duration));
        set_text(d, "stance", &format!("{:.3} s", m.stance_duration));
        set_text(d, "in-swing", &m.max_legs_in_swing.to_string());
        let phases: Vec<String> = m
            .legs
            .iter()
            .map(|l| format!("{} {:.2}", l.leg, l.phase))
            .collect();
        set_text(d, "phases", &phases.join("  "));
        self.metrics = Some(m);
    }

    pub fn toggle(&mut self) {
        self.playing = !self.playing;
        self.last_frame = None;
        set_text(
            &self.doc,
            "play",
            if self.playing { "Pause" } else { "Play" },
        );
    }

    pub fn single_step(&mut self) {
        if self.playing {
            self.toggle();
        }
        self.advance(SAMPLE, false);
        self.since_plots = f64::INFINITY;
        self.since_metrics = f64::INFINITY;
        self.draw_plots();
    }

    /// Holds `leg` for the duration in the hold control, from now.
    pub fn hold(&mut self, leg: LegId) {
        self.warnings.clear();
        let d = self.read("hold-duration", (0.0, 60.0), 0.5);
        self.sim.hold(leg, d);
        self.changed();
        self.leg = leg;
        set_select(&self.doc, "leg", leg.name());
        set_text(
            &self.doc,
            "status",
            &if self.warnings.is_empty() {
                format!("{leg} held for {d} s at t = {:.2} s", self.sim.t)
            } else {
                self.warnings.join("; ")
            },
        );
    }

    /// The leg drawn under the canvas pixel (x, y) in CSS pixels, if any.
    pub fn leg_at(&self, x: f32, y: f32) -> Option<LegId> {
        let view = self.view.as_ref()?;
        let size = view.css_size();
        let joints = carausius_render::scene::leg_joints(&self.sim);
        carausius_render::pick_leg(
            &joints,
            |p| view.camera.project(p, size),
            glam::Vec2::new(x, y),
            14.0,
        )
    }

    /// Where the middle of `leg`'s tibia is drawn, CSS pixels on the canvas.
    pub fn leg_position(&self, leg: LegId) -> Option<glam::Vec2> {
        let view = self.view.as_ref()?;
        let j = carausius_render::scene::leg_joints(&self.sim)[leg.index()];
        view.camera.project((j[2] + j[3]) * 0.5, view.css_size())
    }

    /// Starts a speed sweep of the current scenario: 10 to 100 mm/s in steps of 10.
    pub fn start_sweep(&mut self) {
        let mut base = self.sim.scenario().clone();
        base.duration = SWEEP_RUN;
        base.holds.clear();
        base.speed_schedule.clear();
        self.sweep = Some(SweepJob {
            base,
            speeds: (1..=10).map(|k| 10.0 * k as f64).collect(),
            next: 0,
            current: None,
            points: Vec::new(),
        });
        set_text(&self.doc, "sweep-progress", "0 of 10 runs");
        set_text(&self.doc, "sweep-run", "Stop");
    }

    pub fn toggle_sweep(&mut self) {
        if self.sweep.as_ref().is_some_and(|s| s.next < s.speeds.len()) {
            self.sweep = None;
            set_text(&self.doc, "sweep-progress", "stopped");
            set_text(&self.doc, "sweep-run", "Run speed sweep");
        } else {
            self.start_sweep();
        }
    }

    /// Works on the sweep for at most `SWEEP_BUDGET_MS` of this frame.
    fn work_on_sweep(&mut self) {
        let Some(job) = self.sweep.as_mut() else {
            return;
        };
        if job.next >= job.speeds.len() {
            return;
        }
        let Some(perf) = web_sys::window().and_then(|w| w.performance()) else {
            return;
        };
        let t0 = perf.now();
        let mut finished_run = false;
        while perf.now() - t0 < SWEEP_BUDGET_MS && job.next < job.speeds.len() {
            if job.current.is_none() {
                let mut s = job.base.clone();
                s.speed = job.speeds[job.next];
                match carausius_sim::trace::Recorder::new(&s, 0.05) {
                    Ok(r) => job.current = Some(r),
                    Err(_) => {
                        job.next += 1;
                        continue;
                    }
                }
            }
            let done = job.current.as_mut().is_some_and(|r| r.advance(500));
            if done && let Some(r) = job.current.take() {
                let m = GaitMetrics::compute(&r.finish(), SWEEP_SETTLE);
                job.points.push(carausius_plot::SweepPoint {
                    speed: job.speeds[job.next],
                    group: String::new(),
                    swing: m.swing_duration,
                    stance: m.stance_duration,
                    tcs: m.tcs,
                });
                job.next += 1;
                finished_run = true;
            }
        }
        if finished_run {
            let (done, total) = (job.next, job.speeds.len());
            let svg = carausius_plot::sweep(
                &job.points,
                &Figure::new(720.0, 280.0, "Speed sweep: stance and swing duration, TCS"),
            );
            set_html(&self.doc, "sweep", &svg);
            set_text(
                &self.doc,
                "sweep-progress",
                &format!("{done} of {total} runs"),
            );
            if done == total {
                set_text(&self.doc, "sweep-run", "Run speed sweep");
            }
        }
    }

    /// Where the middle of the body is drawn, CSS pixels on the canvas.
    pub fn body_position(&self) -> Option<glam::Vec2> {
        let view = self.view.as_ref()?;
        let p = self.sim.frame().to_world(glam::DVec3::new(-15.0, 0.0, 0.0));
        view.camera.project(p.as_vec3(), view.css_size())
    }

    pub fn set_view(&mut self, v: View) {
        if let Some(view) = self.view.as_mut() {
            view.camera.view = v;
            view.camera.follow = true;
        }
    }
}

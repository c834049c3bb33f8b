//! The page over its session: the session's state shown as DOM, SVG and frames, each in one
//! place. The page keeps nothing of the experiment itself; it keeps what only a page has (the
//! document, the canvas and its camera, its own timing figures) and what it has last shown.

use std::collections::VecDeque;

use carausius_render::{SceneOptions, View};
use carausius_session::compare::{self, Side};
use carausius_session::{Command, Session, ViewState};
use carausius_sim::LegId;
use carausius_sim::presets::{PlotHint, ViewHint};
use web_sys::Document;

use crate::classroom::{self, Classroom};
use crate::controls;
use crate::dom::*;
use crate::view3d::View3d;

/// Simulated time between two redraws of a plot, s (one plot per redraw, in turn, so no frame
/// pays for all three).
const PLOT_EVERY: f64 = 0.05;
/// The plots redrawn in turn: step pattern, tarsus path, joint angles, stability margin,
/// timeline.
const PLOTS: usize = 5;
/// Simulated time between two redraws of the timeline, s.
const TIMELINE_EVERY: f64 = 1.0;
/// What the page says until a preset is chosen.
const FIRST_HINT: &str = "Try: choose Fig. 4a to see a leg held and the others wait, the experiment \u{201c}rule 1 off\u{201d} to see legs kept on the ground by their load instead, or click a small circle on the step pattern (open: a lift-off, filled: a touchdown) to see what timed it.";
/// Real time between two rewrites of the address bar's link, s.
const LINK_EVERY: f64 = 0.3;

pub struct Page {
    pub doc: Document,
    pub session: Session,
    pub view: Option<View3d>,
    last_frame: Option<f64>,
    /// What was last shown: the session's revision, restart, view, fingerprint, metrics and
    /// sweep progress.
    shown_revision: Option<u64>,
    shown_restarts: u64,
    shown_view: Option<ViewState>,
    shown_fingerprint: Option<Option<u64>>,
    shown_metrics: Option<f64>,
    shown_sweep: Option<(usize, usize)>,
    shown_status: String,
    shown_playing: Option<bool>,
    /// The key moment's line last shown under the caption.
    shown_moment: Option<String>,
    link_written: Option<u64>,
    since_link: f64,
    last_plot_t: f64,
    pub next_plot: usize,
    last_timeline_t: f64,
    /// Main-thread milliseconds of the last frames (for the page's own figures).
    pub frame_ms: VecDeque<f64>,
    /// What the last 3D frame drew: rule arrows, support polygon edges.
    pub drawn: (usize, usize),
    /// The explanation last shown for a click on the step pattern.
    pub explained: Option<String>,
    /// Compare mode, the lesson, the embedded view.
    pub class: Classroom,
    /// The user dismissed the warnings of the link last opened.
    warnings_dismissed: bool,
    /// Draw the insect (off: the empty scene, for the image tests).
    pub insect_shown: bool,
    /// Draw what explains the walk: support polygon, shadows, rule arrows, the margin and
    /// timeline plots (off: the page's drawing before them, to measure their cost).
    pub explain_drawing: bool,
    /// The last 3D frame showed insect B beside A (compare mode): the view is framed again
    /// when that changes.
    framed_b: bool,
    /// `performance.now()` when the first frame with the insect was drawn.
    pub first_insect_frame: Option<f64>,
    /// Main-thread milliseconds spent, summed over frames: simulating (with the background
    /// jobs), drawing in 3D, showing the rest, and the number of frames.
    pub frame_parts: [f64; 4],
    /// The moment a drag on the timeline last pointed at, scrubbed to on the next frame (so
    /// that a fast drag costs one scrub a frame).
    pub pending_scrub: Option<f64>,
    shown_scrubbing: Option<bool>,
    /// The plot last shown first under the 3D view.
    shown_plot: Option<PlotHint>,
    /// Where each of the 3D view's labels was last placed (whole CSS pixels; None: hidden).
    shown_labels: Vec<Option<(i32, i32)>>,
}

fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

impl Page {
    pub fn new(doc: Document) -> Page {
        controls::init(&doc);
        let mut page = Page {
            doc,
            session: Session::new(),
            view: None,
            last_frame: None,
            shown_revision: None,
            shown_restarts: 0,
            shown_view: None,
            shown_fingerprint: None,
            shown_metrics: None,
            shown_sweep: None,
            shown_status: String::new(),
            shown_playing: None,
            shown_moment: None,
            link_written: None,
            since_link: 0.0,
            last_plot_t: f64::NEG_INFINITY,
            last_timeline_t: f64::NEG_INFINITY,
            next_plot: 0,
            frame_ms: VecDeque::new(),
            drawn: (0, 0),
            explained: None,
            class: Classroom::default(),
            warnings_dismissed: false,
            insect_shown: true,
            explain_drawing: true,
            framed_b: false,
            first_insect_frame: None,
            frame_parts: [0.0; 4],
            pending_scrub: None,
            shown_scrubbing: None,
            shown_labels: Vec::new(),
            shown_plot: None,
        };
        page.show();
        page
    }

    /// Hides the warnings until the next link is opened.
    pub fn dismiss_warnings(&mut self) {
        self.warnings_dismissed = true;
        show(&self.doc, "warning-box", false);
    }

    /// Does what the user asked, and shows the result. The warnings of a link go with the
    /// first change made after opening it.
    pub fn command(&mut self, c: Command) {
        if matches!(c, Command::OpenLink { .. }) {
            self.warnings_dismissed = false;
        } else if !matches!(
            c,
            Command::Play
                | Command::Pause
                | Command::ReducedMotion
                | Command::TogglePlay
                | Command::Step
                | Command::Scrub { .. }
                | Command::GoOn
                | Command::Live
        ) && !self.session.warnings().is_empty()
        {
            self.dismiss_warnings();
        }
        let scrubbing = self.session.scrubbing();
        let redraw = matches!(
            c,
            Command::Step
                | Command::SelectLeg { .. }
                | Command::Scrub { .. }
                | Command::GoOn
                | Command::Live
        );
        // The camera may have been turned by hand since: these set it again.
        if matches!(
            c,
            Command::SetView { .. } | Command::SetFollow { .. } | Command::ApplyPreset { .. }
        ) {
            self.shown_view = None;
        }
        let restarts = self.session.restarts();
        match self.class.b.as_mut() {
            Some(b) => compare::apply(&mut self.session, b, self.class.side, c),
            None => self.session.apply(c),
        }
        if redraw || restarts != self.session.restarts() || scrubbing != self.session.scrubbing() {
            self.draw_plots();
        }
        self.show();
    }

    /// Opens a link: the session replays its experiment, the controls follow it.
    pub fn open_link(&mut self, link: &str) {
        set_select(&self.doc, "preset", "");
        let (a, b) = compare::split(link);
        self.class.b = None;
        self.command(Command::OpenLink { link: a.into() });
        if let Some(b) = b {
            self.class.b = Some(Session::from_link(b));
            self.class.follow_clock(&self.session);
            self.draw_plots();
        }
    }

    /// One animation frame at `now` (ms).
    pub fn frame(&mut self, now: f64) {
        let t0 = now_ms();
        let playing = self.session.clock().playing;
        if let Some(t) = self.pending_scrub.take() {
            self.command(Command::Scrub { t });
        }
        if let Some(last) = self.last_frame {
            let real = (now - last) / 1000.0;
            match self.class.b.as_mut() {
                Some(b) => compare::advance(&mut self.session, b, real),
                None => self.session.advance(real),
            }
        }
        self.last_frame = Some(now);
        if playing && !self.session.clock().playing {
            // Paused by the session (at a key moment): every plot shows that moment.
            self.draw_plots();
        }
        self.since_link += 1.0 / 60.0;
        let t1 = now_ms();
        self.draw_3d();
        let t2 = now_ms();
        self.show();
        let t = self.session.sim().t;
        if t - self.last_plot_t >= PLOT_EVERY || t < self.last_plot_t {
            self.last_plot_t = t;
            self.draw_plot(self.next_plot);
            let plots = if self.explain_drawing { PLOTS } else { 3 };
            self.next_plot = (self.next_plot + 1) % plots;
            // The timeline covers a minute: redrawn once a simulated second is enough.
            if self.next_plot == PLOTS - 1 && (t - self.last_timeline_t).abs() < TIMELINE_EVERY {
                self.next_plot = 0;
            }
            if self.next_plot == PLOTS - 1 {
                self.last_timeline_t = t;
            }
        }
        let t3 = now_ms();
        for (part, ms) in self
            .frame_parts
            .iter_mut()
            .zip([t1 - t0, t2 - t1, t3 - t2, 1.0])
        {
            *part += ms;
        }
    }

    /// Runs `frames` animation frames at once, as at 60 frames per second of real time, of the
    /// page's walk (its link) played afresh from simulated time `t0`, with or without what
    /// explains the walk, and gives their mean main-thread ms per frame `[simulating, drawing
    /// in 3D, the rest]`: the frame budget's measure (at most a minute of frames). Every call
    /// does the same work, whatever frame rate the machine manages; the walk on screen, and the
    /// figures of its frames, are kept as they were.
    pub fn time_frames(&mut self, t0: f64, frames: u32, explain: bool) -> [f64; 3] {
        let mut fresh = Session::from_link(&self.session.link());
        fresh.run_to(if t0.is_finite() { t0.max(0.0) } else { 0.0 });
        fresh.apply(Command::Play);
        let kept = std::mem::replace(&mut self.session, fresh);
        let b = self.class.b.take();
        let explained = std::mem::replace(&mut self.explain_drawing, explain);
        self.next_plot = 0;
        self.last_plot_t = f64::NEG_INFINITY;
        self.last_timeline_t = f64::NEG_INFINITY;
        let live_parts = std::mem::take(&mut self.frame_parts);
        let start = now_ms();
        self.last_frame = Some(start);
        for k in 1..=frames.min(3600) {
            self.frame(start + f64::from(k) * 1000.0 / 60.0);
        }
        let [sim, view, rest, n] = std::mem::replace(&mut self.frame_parts, live_parts);
        let n = n.max(1.0);
        self.session = kept;
        self.class.b = b;
        self.explain_drawing = explained;
        self.last_frame = None;
        // What is shown is compared by value with the walk's state, but for the revision
        // counters: the walk kept is shown again whole on the next frame.
        self.shown_revision = None;
        self.link_written = None;
        self.last_plot_t = f64::NEG_INFINITY;
        [sim / n, view / n, rest / n]
    }

    /// Shows what changed in the session since it was last shown: controls, link, status,
    /// fingerprint, metrics, sweep, and the camera's view.
    pub fn show(&mut self) {
        self.mark_compared();
        let s = &self.session;
        let d = &self.doc;
        let revision = self.class.revision(s);
        if self.shown_revision != Some(revision) {
            self.shown_revision = Some(revision);
            controls::show(d, self.class.controlled(s));
            let warnings = carausius_session::notes::bounded_warnings(s.warnings());
            set_text(d, "warning", &warnings.join(" · "));
            show(
                d,
                "warning-box",
                !warnings.is_empty() && !self.warnings_dismissed,
            );
            set_text(d, "caption", s.preset().map_or(FIRST_HINT, |p| p.caption));
            if let Some(p) = s.preset() {
                set_select(d, "preset", p.id);
            }
        }
        let moment = s.moment_note();
        if self.shown_moment != moment {
            set_text(d, "moment", moment.as_deref().unwrap_or(""));
            show(d, "moment", moment.is_some());
            self.shown_moment = moment;
        }
        if self.shown_playing != Some(s.clock().playing) {
            self.shown_playing = Some(s.clock().playing);
            set_text(d, "play", if s.clock().playing { "Pause" } else { "Play" });
        }
        if self.shown_scrubbing != Some(s.scrubbing()) {
            self.shown_scrubbing = Some(s.scrubbing());
            show(d, "history-bar", s.scrubbing());
        }
        if self.shown_status != s.status() {
            self.shown_status = s.status().to_string();
            set_text(d, "status", s.status());
        }
        if self.shown_restarts != s.restarts() {
            self.shown_restarts = s.restarts();
            self.last_plot_t = f64::NEG_INFINITY;
        }
        if self.shown_fingerprint != Some(s.fingerprint()) {
            self.shown_fingerprint = Some(s.fingerprint());
            let text = s
                .fingerprint()
                .map_or("…".to_string(), |f| format!("{f:016x}"));
            set_text(d, "fingerprint", &text);
        }
        if let Some(m) = s.metrics()
            && self.shown_metrics != Some(s.metrics_time())
        {
            self.shown_metrics = Some(s.metrics_time());
            let text = carausius_session::notes::MetricsText::of(m);
            set_text(d, "gait", &text.gait);
            set_text(d, "tcs", &text.tcs);
            set_text(d, "swing", &text.swing);
            set_text(d, "stance", &text.stance);
            set_text(d, "in-swing", &m.max_legs_in_swing.to_string());
            let phases: Vec<String> = m
                .legs
                .iter()
                .map(|l| format!("{} {:.2}", l.leg, l.phase))
                .collect();
            set_text(d, "phases", &phases.join("  "));
        }
        let sweep = s.sweep().map(|j| j.progress());
        if self.shown_sweep != sweep {
            let was_running = self.shown_sweep.is_some_and(|(done, total)| done < total);
            self.shown_sweep = sweep;
            match (sweep, s.sweep_svg()) {
                (Some((done, total)), Some(svg)) => {
                    set_plot(d, "sweep", &svg);
                    set_text(d, "sweep-progress", &format!("{done} of {total} runs"));
                    let label = if done < total {
                        "Stop"
                    } else {
                        "Run speed sweep"
                    };
                    set_text(d, "sweep-run", label);
                }
                _ => {
                    if was_running {
                        set_text(d, "sweep-progress", "stopped");
                    }
                    set_text(d, "sweep-run", "Run speed sweep");
                }
            }
        }
        if self.shown_view.as_ref() != Some(s.view()) {
            let v = s.view().clone();
            if let Some(view) = self.view.as_mut() {
                let old = self.shown_view.as_ref();
                if old.is_none_or(|o| o.view != v.view || o.follow != v.follow) {
                    view.camera.view = match v.view {
                        ViewHint::Orbit => View::Orbit,
                        ViewHint::Side => View::Side,
                        ViewHint::Top => View::Top,
                    };
                    view.camera.follow = v.follow;
                    view.reframe();
                }
                self.shown_view = Some(v);
            }
        }
        let plot = s.view().plot;
        if self.shown_plot != Some(plot) {
            self.shown_plot = Some(plot);
            if let Some(body) = d.body() {
                let _ = body
                    .class_list()
                    .toggle_with_force("tarsus-first", plot == PlotHint::TarsusPath);
            }
        }
        classroom::show_page(self);
        if self.link_written != Some(self.class.revision(&self.session))
            && self.since_link >= LINK_EVERY
        {
            self.write_link();
        }
    }

    /// Rewrites the page's link (`history.replaceState`) to the session's.
    pub fn write_link(&mut self) {
        self.link_written = Some(self.class.revision(&self.session));
        self.since_link = 0.0;
        if let Some(w) = web_sys::window() {
            let url = self.class.url(&self.session);
            if let Ok(h) = w.history() {
                let _ = h.replace_state_with_url(&wasm_bindgen::JsValue::NULL, "", Some(&url));
            }
            if let Some(i) = input(&self.doc, "link") {
                i.set_value(&url);
            }
            classroom::show_share(&self.doc, &url);
        }
    }

    pub fn draw_3d(&mut self) {
        let s = &self.session;
        let options = SceneOptions {
            contacts: s.view().contacts,
            highlight: Some(s.view().leg),
            support: self.explain_drawing,
            shadows: self.explain_drawing,
            rule_arrows: self.explain_drawing,
        };
        if let Some(view) = self.view.as_mut() {
            let mut scene = carausius_render::scene(s.shown(), &options);
            if !self.insect_shown {
                scene.parts.clear();
            }
            self.drawn = (scene.arrows.len(), scene.support_edges);
            if s.view().footprints {
                carausius_render::scene::add_footprints(&mut scene, &s.footprints());
            }
            if let Some(b) = self.class.b.as_ref() {
                classroom::add_b(&mut scene, b, &options);
            }
            if self.framed_b != self.class.b.is_some() {
                self.framed_b = self.class.b.is_some();
                view.reframe();
            }
            view.draw(scene);
            if self.first_insect_frame.is_none() {
                self.first_insect_frame = Some(now_ms());
            }
        }
        self.place_labels();
    }

    /// Moves the 3D view's labels (`#view-labels`: the six legs, the head, then A and B) to
    /// where their points are drawn; a label whose point is off the view, or A and B outside
    /// compare mode, is hidden. Only labels that moved by a pixel are written.
    fn place_labels(&mut self) {
        let Some(view) = self.view.as_ref() else {
            return;
        };
        let Some(box_) = self.doc.get_element_by_id("view-labels") else {
            return;
        };
        let size = view.css_size();
        let a = carausius_render::scene::label_points(self.session.shown());
        let mut points: Vec<Option<glam::Vec3>> = a.iter().map(|(_, p)| Some(*p)).collect();
        let head = a[6].1;
        let b_head = self.class.b.as_ref().map(|b| {
            carausius_render::scene::label_points(b.shown())[6].1 + carausius_render::scene::BESIDE
        });
        points.push(b_head.map(|_| head + glam::Vec3::Z * 8.0));
        points.push(b_head.map(|p| p + glam::Vec3::Z * 8.0));
        let children = box_.children();
        self.shown_labels.resize(points.len(), Some((i32::MIN, 0)));
        for (k, p) in points.into_iter().enumerate() {
            // A point in the view, its label kept inside it (a label stands above its point).
            let at = p
                .and_then(|p| view.camera.project(p, size))
                .filter(|q| q.x >= 0.0 && q.y >= 0.0 && q.x <= size.x && q.y <= size.y)
                .map(|q| {
                    let x = q.x.clamp(16.0, (size.x - 16.0).max(16.0));
                    (x as i32, q.y.max(22.0) as i32)
                });
            if self.shown_labels[k] == at {
                continue;
            }
            self.shown_labels[k] = at;
            let Some(e) = children
                .item(k as u32)
                .and_then(|e| wasm_bindgen::JsCast::dyn_into::<web_sys::HtmlElement>(e).ok())
            else {
                continue;
            };
            e.set_hidden(at.is_none());
            if let Some((x, y)) = at {
                let _ = e.style().set_property(
                    "transform",
                    &format!("translate({x}px, {y}px) translate(-50%, -120%)"),
                );
            }
        }
    }

    /// Tells A and B whether they are compared, however B came or went (the button, a link, a
    /// lesson's step): their step patterns' size follows.
    fn mark_compared(&mut self) {
        let on = self.class.b.is_some();
        self.session.set_compared(on);
        if let Some(b) = self.class.b.as_mut() {
            b.set_compared(true);
        }
    }

    /// Redraws every plot.
    pub fn draw_plots(&mut self) {
        for k in 0..PLOTS {
            self.draw_plot(k);
        }
    }

    /// Redraws plot `k` (0 step pattern, 1 tarsus path, 2 joint angles, 3 stability margin,
    /// 4 timeline) and the clock.
    fn draw_plot(&mut self, k: usize) {
        self.mark_compared();
        let s = &self.session;
        match k {
            0 => {
                set_plot(&self.doc, "step-pattern", &s.step_pattern_svg());
                if let Some(b) = self.class.b.as_ref() {
                    set_plot(&self.doc, "step-pattern-b", &b.step_pattern_svg());
                }
            }
            1 => set_plot(&self.doc, "tarsus-path", &s.tarsus_svg()),
            2 => set_plot(&self.doc, "joint-angles", &s.angles_svg()),
            3 => set_plot(&self.doc, "margin", &s.margins_svg(self.class.b.as_ref())),
            _ => {
                set_plot(&self.doc, "timeline", &s.timeline_svg());
                if let Some(e) = self.doc.get_element_by_id("timeline") {
                    let (first, last) = s.history_range();
                    for (name, value) in [
                        ("aria-valuemin", format!("{first:.2}")),
                        ("aria-valuemax", format!("{last:.2}")),
                        ("aria-valuenow", format!("{:.2}", s.shown_time())),
                        ("aria-valuetext", s.history_text()),
                    ] {
                        let _ = e.set_attribute(name, &value);
                    }
                }
            }
        }
        set_text(&self.doc, "clock", &s.clock_text());
    }

    /// The leg drawn under the canvas pixel (x, y) in CSS pixels, if any, and whose it is (A's,
    /// or in compare mode B's).
    pub fn leg_at(&self, x: f32, y: f32) -> Option<(Side, LegId)> {
        let view = self.view.as_ref()?;
        let size = view.css_size();
        let pick = |sim: &carausius_sim::Simulation, shift: glam::Vec3| {
            let joints = carausius_render::scene::leg_joints(sim).map(|l| l.map(|p| p + shift));
            let body: Vec<_> = carausius_render::body_segments(sim)
                .into_iter()
                .map(|(a, b, r)| (a + shift, b + shift, r))
                .collect();
            carausius_render::pick_leg(
                &joints,
                &body,
                |p| view.camera.project(p, size),
                view.camera.eye(),
                glam::Vec2::new(x, y),
                14.0,
            )
        };
        let a = pick(self.session.shown(), glam::Vec3::ZERO).map(|l| (Side::A, l));
        let b = self
            .class
            .b
            .as_ref()
            .and_then(|b| pick(b.sim(), carausius_render::scene::BESIDE));
        a.or(b.map(|l| (Side::B, l)))
    }

    /// Holds the leg under the canvas pixel (x, y), if any, for the duration in the controls.
    pub fn hold_at(&mut self, x: f32, y: f32, duration: f64) {
        if let Some((side, leg)) = self.leg_at(x, y) {
            let chosen = std::mem::replace(&mut self.class.side, side);
            self.command(Command::Hold { leg, duration });
            self.class.side = chosen;
        }
    }

    /// Where the middle of `leg`'s tibia is drawn, CSS pixels on the canvas.
    pub fn leg_position(&self, leg: LegId) -> Option<glam::Vec2> {
        let view = self.view.as_ref()?;
        let j = carausius_render::scene::leg_joints(self.session.shown())[leg.index()];
        view.camera.project((j[2] + j[3]) * 0.5, view.css_size())
    }

    /// Where joint `k` of `leg` is drawn (0 insertion, 1 coxa end, 2 knee, 3 tarsus), CSS
    /// pixels on the canvas.
    pub fn joint_position(&self, leg: LegId, k: usize) -> Option<glam::Vec2> {
        let view = self.view.as_ref()?;
        let j = carausius_render::scene::leg_joints(self.session.shown())[leg.index()];
        view.camera.project(*j.get(k)?, view.css_size())
    }

    /// Where the middle of the body is drawn, CSS pixels on the canvas.
    pub fn body_position(&self) -> Option<glam::Vec2> {
        let view = self.view.as_ref()?;
        let p = self
            .session
            .shown()
            .frame()
            .to_world(glam::DVec3::new(-15.0, 0.0, 0.0));
        view.camera.project(p.as_vec3(), view.css_size())
    }
}

//! The page over its state ([`carausius_session::page::Page`]): each frame the state is
//! advanced, its view written where it differs from the last, and the 3D view drawn. What is
//! kept here only the document has: the canvas and its camera, the pointers on it, the page's
//! own timing figures.

use std::collections::VecDeque;

use carausius_render::{SceneOptions, View};
use carausius_session::compare::Side;
use carausius_session::page::gesture::Gesture;
use carausius_session::page::{Page, PageCommand, PageView, Prop, Value};
use carausius_sim::LegId;
use carausius_sim::presets::ViewHint;
use web_sys::Document;

use crate::dom;
use crate::view3d::View3d;

/// The 3D view's labels (`#view-labels`): the six legs, the head, then insects A and B.
const LABELS: [&str; 9] = [
    "tag-L1", "tag-L2", "tag-L3", "tag-R1", "tag-R2", "tag-R3", "tag-head", "tag-A", "tag-B",
];

pub struct App {
    pub doc: Document,
    pub page: Page,
    /// The view last written to the document.
    shown: PageView,
    pub view: Option<View3d>,
    pub gesture: Gesture,
    last_frame: Option<f64>,
    /// Main-thread milliseconds of the last frames (for the page's own figures).
    pub frame_ms: VecDeque<f64>,
    /// Main-thread milliseconds spent, summed over frames: simulating, drawing in 3D, showing
    /// the rest, and the number of frames.
    pub frame_parts: [f64; 4],
    /// What the last 3D frame drew: rule arrows, support polygon edges.
    pub drawn: (usize, usize),
    /// Draw the insect (off: the empty scene, for the image tests).
    pub insect_shown: bool,
    /// `performance.now()` when the first frame with the insect was drawn.
    pub first_insect_frame: Option<f64>,
    /// The simulated times of the touchdowns played as tones (tests count them).
    pub tones: Vec<f64>,
}

pub fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

impl App {
    pub fn new(doc: Document, page: Page) -> App {
        let mut app = App {
            doc,
            page,
            shown: PageView::default(),
            view: None,
            gesture: Gesture::default(),
            last_frame: None,
            frame_ms: VecDeque::new(),
            frame_parts: [0.0; 4],
            drawn: (0, 0),
            insect_shown: true,
            first_insect_frame: None,
            tones: Vec::new(),
        };
        app.show();
        app
    }

    /// Does what the user asked, and shows the result.
    pub fn command(&mut self, c: PageCommand) {
        self.page.apply(c);
        self.show();
    }

    /// Shows the state after a change of input `id`, that input written again from the state
    /// (which may have clamped what the user typed).
    pub fn rewrite(&mut self, id: &str) {
        self.shown.forget(id);
        self.show();
    }

    /// One animation frame at `now` (ms).
    pub fn frame(&mut self, now: f64) {
        let t0 = now_ms();
        let real = self.last_frame.map_or(0.0, |last| (now - last) / 1000.0);
        self.last_frame = Some(now);
        self.page.frame(real);
        self.play_tones();
        self.post_messages();
        let t1 = now_ms();
        self.draw_3d();
        let t2 = now_ms();
        self.show();
        let t3 = now_ms();
        for (part, ms) in self
            .frame_parts
            .iter_mut()
            .zip([t1 - t0, t2 - t1, t3 - t2, 1.0])
        {
            *part += ms;
        }
    }

    /// Posts the messages for the host page (an embed's; see `session::page::host`).
    fn post_messages(&mut self) {
        let Some(w) = web_sys::window() else { return };
        let own = w.location().origin().unwrap_or_default();
        let (messages, target) = self.page.take_messages(&own);
        let Some(parent) = w.parent().ok().flatten() else {
            return;
        };
        for m in messages {
            if let Ok(m) = js_sys::JSON::parse(&m) {
                let _ = parent.post_message(&m, &target);
            }
        }
    }

    /// Plays the touchdowns heard since the last frame (`web/sound.js`), one tone each.
    fn play_tones(&mut self) {
        for (leg, t) in self.page.take_tones() {
            let hz = carausius_session::page::announce::PITCHES[leg.index()];
            if dom::sound("tone", &hz.into()) {
                self.tones.push(t);
            }
        }
    }

    /// Runs `frames` animation frames at once, as at 60 frames per second of real time, of the
    /// page's walk played afresh from simulated time `t0`, with or without what explains the
    /// walk, and gives their mean main-thread ms per frame `[simulating, drawing in 3D, the
    /// rest]` (at most a minute of frames). The walk on screen is kept.
    pub fn time_frames(&mut self, t0: f64, frames: u32, explain: bool) -> [f64; 3] {
        let fresh = self.page.replay_from(t0, explain);
        let kept = std::mem::replace(&mut self.page, fresh);
        let live_parts = std::mem::take(&mut self.frame_parts);
        let start = now_ms();
        self.last_frame = Some(start);
        for k in 1..=frames.min(3600) {
            self.frame(start + f64::from(k) * 1000.0 / 60.0);
        }
        let [sim, view, rest, n] = std::mem::replace(&mut self.frame_parts, live_parts);
        let n = n.max(1.0);
        self.page = kept;
        self.last_frame = None;
        // Everything is written again from the walk kept.
        self.shown = PageView::default();
        [sim / n, view / n, rest / n]
    }

    /// Writes what changed since the last view: the document, the camera, the address bar.
    pub fn show(&mut self) {
        let mut v = self.page.view();
        self.place_labels(&mut v);
        if let Some(view) = self.view.as_mut()
            && v.camera != self.shown.camera
            && let Some(c) = v.camera
        {
            view.camera.view = match c.view {
                ViewHint::Orbit => View::Orbit,
                ViewHint::Side => View::Side,
                ViewHint::Top => View::Top,
            };
            view.camera.follow = c.follow;
            view.reframe();
        }
        for (id, prop, value) in v.changes(&self.shown) {
            dom::write(&self.doc, id, prop, value);
        }
        if v.url != self.shown.url
            && !v.url.is_empty()
            && let Some(h) = web_sys::window().and_then(|w| w.history().ok())
        {
            let _ = h.replace_state_with_url(&wasm_bindgen::JsValue::NULL, "", Some(&v.url));
        }
        self.shown = v;
    }

    pub fn draw_3d(&mut self) {
        let (a, b) = (self.page.a(), self.page.b());
        let explain = self.page.explain_drawing();
        let options = SceneOptions {
            contacts: a.view().contacts,
            highlight: Some(a.view().leg),
            support: explain,
            shadows: explain,
            rule_arrows: explain,
        };
        let Some(view) = self.view.as_mut() else {
            return;
        };
        let mut scene = carausius_render::scene(a.shown(), &options);
        if !self.insect_shown {
            scene.parts.clear();
        }
        self.drawn = (scene.arrows.len(), scene.support_edges);
        if a.view().footprints {
            carausius_render::scene::add_footprints(&mut scene, &a.footprints());
        }
        if let Some(b) = b {
            scene.add_beside(carausius_render::scene(b.shown(), &options));
        }
        view.draw(scene);
        self.first_insect_frame.get_or_insert_with(now_ms);
    }

    /// Places the 3D view's labels where their points are drawn; a label whose point is off
    /// the view, or A and B outside compare mode, is hidden.
    fn place_labels(&self, v: &mut PageView) {
        let Some(view) = self.view.as_ref() else {
            return;
        };
        let size = view.css_size();
        let a = carausius_render::scene::label_points(self.page.a().shown());
        let mut points: Vec<Option<glam::Vec3>> = a.iter().map(|(_, p)| Some(*p)).collect();
        let head = a[6].1;
        let b_head = self.page.b().map(|b| {
            carausius_render::scene::label_points(b.shown())[6].1 + carausius_render::scene::BESIDE
        });
        points.push(b_head.map(|_| head + glam::Vec3::Z * 8.0));
        points.push(b_head.map(|p| p + glam::Vec3::Z * 8.0));
        for (id, p) in LABELS.into_iter().zip(points) {
            // A point in the view, its label kept inside it (a label stands above its point).
            let at = p
                .and_then(|p| view.camera.project(p, size))
                .filter(|q| q.x >= 0.0 && q.y >= 0.0 && q.x <= size.x && q.y <= size.y)
                .map(|q| {
                    let x = q.x.clamp(16.0, (size.x - 16.0).max(16.0)) as i32;
                    format!(
                        "translate({x}px, {}px) translate(-50%, -120%)",
                        q.y.max(22.0) as i32
                    )
                });
            v.hidden(id, at.is_none());
            if let Some(at) = at {
                v.set(id, Prop::Transform, Value::Text(at));
            }
        }
    }

    /// The leg drawn under the canvas pixel (x, y) in CSS pixels, if any, and whose it is (A's,
    /// or comparing, B's).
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
        let a = pick(self.page.a().shown(), glam::Vec3::ZERO).map(|l| (Side::A, l));
        let b = self
            .page
            .b()
            .and_then(|b| pick(b.sim(), carausius_render::scene::BESIDE));
        a.or(b.map(|l| (Side::B, l)))
    }

    /// Where point `what` is drawn on the canvas, CSS pixels: `"body"` the middle of the body,
    /// `"R2"` the middle of that leg's tibia, `"R2.knee"` and `"R2.tarsus"` its joints.
    pub fn screen_position(&self, what: &str) -> Option<glam::Vec2> {
        let view = self.view.as_ref()?;
        let sim = self.page.a().shown();
        let (leg, joint) = what.split_once('.').unwrap_or((what, ""));
        let p = if what == "body" {
            sim.frame()
                .to_world(glam::DVec3::new(-15.0, 0.0, 0.0))
                .as_vec3()
        } else {
            let j = carausius_render::scene::leg_joints(sim)[LegId::parse(leg)?.index()];
            match joint {
                "knee" => j[2],
                "tarsus" => j[3],
                _ => (j[2] + j[3]) * 0.5,
            }
        };
        view.camera.project(p, view.css_size())
    }
}

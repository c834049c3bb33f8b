//! # The page, without the page
//!
//! [`Page`] is all the page keeps: insect A and, comparing, insect B (each a [`Session`]),
//! which of them the controls change, the lesson's place, the embedded view, the warnings and
//! notes a user closed, the hold's duration, the plots drawn and when the next is due, and when
//! the link was last written. Every user action is a [`PageCommand`]; once a frame
//! [`Page::frame`] advances it by the real time elapsed, and [`Page::view`] gives everything
//! the page shows as a [`PageView`], which the page writes to the document where it differs
//! from the last. So the page's behaviour is tested natively, commands in and views out.

pub mod announce;
pub mod gesture;
pub mod host;
mod input;
pub mod report;
mod view;

use carausius_sim::LegId;
use carausius_sim::controls;
use carausius_sim::presets::{PlotHint, ViewHint};

use crate::compare::{self, Side};
use crate::lesson::{self, Place};
use crate::mystery;
use crate::notes::{MetricsText, bounded_warnings, capitalised};
use crate::{Command, Session};

pub use input::{
    Action, INPUTS, Input, InputKind, NUMBERS, RULE_INPUTS, action, key_command, rule_input,
    start_shown, terrain_with,
};
pub use view::{CameraView, PageView, Prop, Value};

/// Simulated time between two redraws of a plot, s (one plot per redraw, in turn, so that no
/// frame pays for all of them).
pub const PLOT_EVERY: f64 = 0.05;
/// Simulated time between two redraws of the timeline (it covers a minute), s.
pub const TIMELINE_EVERY: f64 = 1.0;
/// Real time between two rewrites of the address bar's link, s.
pub const LINK_EVERY: f64 = 0.3;
/// How long the page waits for a graphics adapter, s.
pub const ADAPTER_TIMEOUT: f64 = 8.0;
/// What the page says until a preset is chosen.
pub const FIRST_HINT: &str = "Try: choose Fig. 4a to see a leg held and the others wait, the experiment \u{201c}rule 1 off\u{201d} to see legs kept on the ground by their load instead, or click a small circle on the step pattern (open: a lift-off, filled: a touchdown) to see what timed it.";
/// The answer to a click on the step pattern away from its circles.
pub const NOTHING_THERE: &str = "No lift-off or touchdown there: click on one of the small circles, open where a leg lifts off, filled where it touches down.";
/// The query keys the page writes itself (the lesson's place).
const OWN_KEYS: [&str; 2] = ["lesson", "step"];

/// The page's buttons and the command of a click on each.
pub const BUTTONS: [(&str, PageCommand); 22] = [
    ("play", PageCommand::Walk(Command::TogglePlay)),
    ("embed-play", PageCommand::Walk(Command::TogglePlay)),
    ("step", PageCommand::Walk(Command::Step)),
    ("reset", PageCommand::Walk(Command::Reset)),
    ("sweep-run", PageCommand::Walk(Command::ToggleSweep)),
    ("go-on", PageCommand::Walk(Command::GoOn)),
    ("back-to-live", PageCommand::Walk(Command::Live)),
    (
        "view-orbit",
        PageCommand::Walk(Command::SetView {
            view: ViewHint::Orbit,
        }),
    ),
    (
        "view-side",
        PageCommand::Walk(Command::SetView {
            view: ViewHint::Side,
        }),
    ),
    (
        "view-top",
        PageCommand::Walk(Command::SetView {
            view: ViewHint::Top,
        }),
    ),
    ("hold", PageCommand::HoldChosen),
    ("warning-close", PageCommand::DismissWarnings),
    ("compare", PageCommand::ToggleCompare),
    ("lesson-back", PageCommand::LessonStep(-1)),
    ("lesson-next", PageCommand::LessonStep(1)),
    ("lesson-close", PageCommand::CloseLesson),
    ("why-close", PageCommand::CloseWhy),
    ("readout-close", PageCommand::CloseReadout),
    ("drawer", PageCommand::ToggleDrawer),
    ("copy-link", PageCommand::WriteLink),
    ("sound", PageCommand::ToggleSound),
    ("mystery-reveal", PageCommand::Reveal),
];

/// A parameter of the page's query (after `?`; the teacher's guide lists them).
pub struct QueryKey {
    /// The parameter as written.
    pub form: &'static str,
    pub does: &'static str,
    /// A query that uses it.
    pub example: &'static str,
}

/// Every parameter the page reads from its query ([`Page::open`]).
pub const QUERY: [QueryKey; 6] = [
    QueryKey {
        form: "embed",
        does: "the experiment only, sized for another page's <iframe> (the Share panel gives the code)",
        example: "embed#v2&s=60",
    },
    QueryKey {
        form: "lesson=ID&step=N",
        does: "opens a lesson at its step N (from 1); an experiment after the # is shown instead of the step's own",
        example: "lesson=paper&step=2",
    },
    QueryKey {
        form: "preset=ID",
        does: "opens one of the experiment menu's presets",
        example: "preset=fig4a",
    },
    QueryKey {
        form: "projector",
        does: "large text, thick lines and full contrast, for a projector",
        example: "projector",
    },
    QueryKey {
        form: "renderer=webgl",
        does: "draws the 3D view with WebGL2 even where the browser has WebGPU",
        example: "renderer=webgl",
    },
    QueryKey {
        form: "host=ORIGIN",
        does: "with embed: the page of that origin (percent-encoded) may drive the embed with postMessage (docs/host.md)",
        example: "embed&host=https%3A%2F%2Fschool.example",
    },
];

/// The plots, redrawn in turn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Plot {
    StepPattern,
    Tarsus,
    Angles,
    /// What explains the walk: the stability margin and the history's timeline.
    Margin,
    Timeline,
}

impl Plot {
    pub const ALL: [Plot; 5] = [
        Plot::StepPattern,
        Plot::Tarsus,
        Plot::Angles,
        Plot::Margin,
        Plot::Timeline,
    ];

    /// The element that shows it.
    pub fn id(self) -> &'static str {
        match self {
            Plot::StepPattern => "step-pattern",
            Plot::Tarsus => "tarsus-path",
            Plot::Angles => "joint-angles",
            Plot::Margin => "margin",
            Plot::Timeline => "timeline",
        }
    }
}

/// The 3D view's state.
#[derive(Clone, Debug, PartialEq)]
pub enum Renderer {
    Starting,
    /// Drawing, on this backend.
    Ready(String),
    /// No 3D view, and why.
    Failed(String),
}

/// What a user does on the page (and what the page's graphics tell it).
#[derive(Clone, Debug, PartialEq)]
pub enum PageCommand {
    /// A command of the walk, for the insects the controls change.
    Walk(Command),
    /// An input changed (see [`INPUTS`]).
    Input {
        id: String,
        value: Input,
    },
    /// Opens a link (a whole URL or its fragment; a comparison's opens both insects).
    OpenLink(String),
    /// Starts comparing, or stops.
    ToggleCompare,
    OpenLesson(String),
    /// Moves through the lesson by this many steps.
    LessonStep(isize),
    CloseLesson,
    CloseWhy,
    CloseReadout,
    DismissWarnings,
    ToggleDrawer,
    /// Holds the leg chosen in the controls, for the duration there.
    HoldChosen,
    /// Holds a leg clicked in the 3D view (A's or B's), for the duration in the controls.
    HoldLeg {
        side: Side,
        leg: LegId,
    },
    /// A click on the step pattern drawn into `bbox` (left, top, width, height; CSS pixels) at
    /// (x, y): why the lift-off or touchdown under it happened then.
    Explain {
        bbox: (f64, f64, f64, f64),
        x: f64,
        y: f64,
    },
    /// Scrubs to the moment under `x` of the timeline drawn from `left` over `width` pixels,
    /// on the next frame (so that a fast drag costs one scrub a frame).
    ScrubAt {
        left: f64,
        width: f64,
        x: f64,
    },
    /// Writes the link now (before it is copied).
    WriteLink,
    /// Footfalls heard, or not (off to begin with).
    ToggleSound,
    /// The student names the mystery insect's change (a [`mystery::MYSTERIES`] id).
    Guess(String),
    /// Shows the mystery insect's change.
    Reveal,
    /// Shows simulated time `t`: walks on to it, or shows it from the history kept.
    Seek(f64),
    /// A message posted to the embed from `origin` (the page's own origin is `own`): heard only
    /// from its host ([`host::Host::accepts`]).
    Message {
        origin: String,
        own: String,
        message: host::Message,
    },
    /// The link was copied to the clipboard, or could not be.
    Copied(bool),
    RendererReady(String),
    RendererFailed,
    /// [`ADAPTER_TIMEOUT`] has passed since the page asked for a graphics adapter.
    AdapterTimeout,
}

/// The page's state.
pub struct Page {
    a: Session,
    b: Option<Session>,
    side: Side,
    lesson: Option<Place>,
    embed: bool,
    /// Large text, thick lines, full contrast (`?projector`).
    projector: bool,
    /// The page's address without query and fragment, and its query keys other than the
    /// lesson's (`embed`, `renderer=webgl`).
    base: String,
    query: Vec<String>,
    warnings_dismissed: bool,
    /// The readout was closed at this revision of A's experiment (it comes back with the next
    /// change).
    readout_closed: Option<u64>,
    /// The last answer to a click on the step pattern, and whether it is shown.
    why: Option<String>,
    why_open: bool,
    /// What the page has to say over the session's status (the link copied), until the next
    /// command.
    note: Option<String>,
    hold_duration: f64,
    drawer_open: bool,
    sweep_stopped: bool,
    renderer: Renderer,
    /// Counts the commands that set the camera again.
    camera_epoch: u64,
    pending_scrub: Option<f64>,
    /// Draw what explains the walk (off: the page's drawing before it, to measure its cost).
    explain_drawing: bool,
    plots: Plots,
    announcer: announce::Announcer,
    sound: bool,
    /// The page the embed is embedded in (embedded only).
    host: Option<host::Host>,
    /// The change the link hid, whether it is hidden still, and the last verdict.
    mystery: Option<(&'static mystery::Mystery, bool)>,
    verdict: Option<mystery::Verdict>,
    /// The touchdowns to be heard, and the simulated time heard up to.
    tones: Vec<(LegId, f64)>,
    heard_to: f64,
    /// The link last written, its revision, and the real time since.
    url: String,
    url_revision: Option<u64>,
    since_link: f64,
}

/// The plots as last drawn, and when the next is due.
#[derive(Default)]
struct Plots {
    svg: [String; 5],
    b: String,
    /// The timeline's slider values: min, max, now, text.
    timeline: [String; 4],
    next: usize,
    last_t: f64,
    last_timeline_t: f64,
    restarts: u64,
}

impl Default for Page {
    fn default() -> Self {
        Page::new("")
    }
}

impl Page {
    /// The page at address `base` (without query and fragment), with the default walk.
    pub fn new(base: &str) -> Page {
        let mut page = Page {
            a: Session::new(),
            b: None,
            side: Side::Both,
            lesson: None,
            embed: false,
            projector: false,
            base: base.into(),
            query: Vec::new(),
            warnings_dismissed: false,
            readout_closed: None,
            why: None,
            why_open: false,
            note: None,
            hold_duration: controls::HOLD_DURATION.default,
            drawer_open: false,
            sweep_stopped: false,
            renderer: Renderer::Starting,
            camera_epoch: 0,
            pending_scrub: None,
            explain_drawing: true,
            plots: Plots {
                last_t: f64::NEG_INFINITY,
                last_timeline_t: f64::NEG_INFINITY,
                ..Plots::default()
            },
            url: String::new(),
            url_revision: None,
            since_link: LINK_EVERY,
            announcer: announce::Announcer::default(),
            sound: false,
            host: None,
            mystery: None,
            verdict: None,
            tones: Vec::new(),
            heard_to: 0.0,
        };
        page.announcer = announce::Announcer::new(&page.a);
        page.draw_all();
        page
    }

    /// The page opened at `base` with `query` (`embed`, `lesson=ID&step=N`, `preset=ID`,
    /// `renderer=webgl`) and `fragment` (an experiment's link). A lesson's step is set up
    /// unless the link carries an experiment (what its sender saw); `reduced_motion` pauses the
    /// walk, saying why.
    pub fn open(base: &str, query: &str, fragment: &str, reduced_motion: bool) -> Page {
        let mut p = Page::new(base);
        let keys: Vec<String> = query
            .trim_start_matches('?')
            .split('&')
            .filter(|k| !k.is_empty())
            .map(String::from)
            .collect();
        p.embed = keys.iter().any(|k| k == "embed" || k.starts_with("embed="));
        p.host = p.embed.then(|| host::Host::new(&keys));
        p.projector = keys.iter().any(|k| k == "projector");
        p.query = keys.iter().filter(|k| !own_key(k)).cloned().collect();
        p.lesson = Place::from_query(query);
        let fragment = fragment.trim_start_matches('#');
        if !fragment.is_empty() {
            p.apply(PageCommand::OpenLink(fragment.into()));
        } else if p.lesson.is_some() {
            p.set_up_step();
        }
        if let Some(id) = keys.iter().find_map(|k| k.strip_prefix("preset=")) {
            p.apply(PageCommand::Walk(Command::ApplyPreset { id: id.into() }));
        }
        if reduced_motion {
            p.apply(PageCommand::Walk(Command::ReducedMotion));
        }
        // What the page opened with is known, not news for the live region.
        p.announcer = announce::Announcer::new(&p.a);
        p
    }

    // ----- what the page keeps -----

    /// Insect A: the page's walk.
    pub fn a(&self) -> &Session {
        &self.a
    }

    /// Insect B, comparing.
    pub fn b(&self) -> Option<&Session> {
        self.b.as_ref()
    }

    pub fn side(&self) -> Side {
        self.side
    }

    pub fn lesson(&self) -> Option<&Place> {
        self.lesson.as_ref()
    }

    pub fn embedded(&self) -> bool {
        self.embed
    }

    /// The last answer to a click on the step pattern.
    pub fn explained(&self) -> Option<&str> {
        self.why.as_deref()
    }

    pub fn explain_drawing(&self) -> bool {
        self.explain_drawing
    }

    pub fn renderer(&self) -> &Renderer {
        &self.renderer
    }

    /// The insect whose settings the controls show: B when they change B only, else A.
    pub fn controlled(&self) -> &Session {
        match (self.side, self.b.as_ref()) {
            (Side::B, Some(b)) => b,
            _ => &self.a,
        }
    }

    /// The link's fragment: A's experiment (its hidden change as a token), or both of a
    /// comparison.
    pub fn fragment(&self) -> String {
        match (self.b.as_ref(), self.hidden()) {
            (Some(b), _) => compare::link(&self.a, b),
            (None, Some(m)) => {
                let plain = carausius_sim::link::encode(&m.undone(self.a.scenario()));
                format!("{plain}&{}={}", mystery::KEY, m.token())
            }
            (None, None) => self.a.link(),
        }
    }

    /// The mystery insect's change while it is hidden.
    pub fn hidden(&self) -> Option<&'static mystery::Mystery> {
        self.mystery.and_then(|(m, hidden)| hidden.then_some(m))
    }

    /// The page's whole address now: its query (with the lesson's place) and the fragment.
    pub fn address(&self) -> String {
        let mut keys = self.query.clone();
        keys.extend(self.lesson.as_ref().map(Place::query));
        format!("{}{}#{}", self.base, query(&keys), self.fragment())
    }

    /// Changes whenever the page's link or the insect the controls show does.
    fn revision(&self) -> u64 {
        let b = self.b.as_ref().map_or(0, |b| b.revision() + 1);
        let step = self.lesson.as_ref().map_or(0, |p| p.step as u64 + 1);
        self.a.revision() ^ b.rotate_left(21) ^ step.rotate_left(42) ^ (self.side as u64) << 60
    }

    // ----- commands -----

    /// Does what the user asked.
    pub fn apply(&mut self, c: PageCommand) {
        self.note = None;
        match c {
            PageCommand::Walk(c) => self.walk(c),
            PageCommand::Input { id, value } => match action(self.controlled(), &id, value) {
                Some(Action::Walk(c)) => self.walk(c),
                Some(Action::HoldDuration(d)) => self.hold_duration = d,
                Some(Action::Side(side)) => self.side = side,
                Some(Action::OpenLesson(id)) => self.apply(PageCommand::OpenLesson(id)),
                None => {}
            },
            PageCommand::OpenLink(link) => {
                let (a, b) = compare::split(&link);
                let (a, hidden) = mystery::split(a.rsplit('#').next().unwrap_or(a));
                self.b = None;
                self.mystery = hidden.map(|m| (m, true));
                self.verdict = None;
                match hidden {
                    Some(m) => {
                        let mut d = carausius_sim::link::decode(&a);
                        m.hide_in(&mut d.scenario);
                        self.warnings_dismissed = false;
                        self.a.open(d);
                        self.draw_all();
                    }
                    None => self.walk(Command::OpenLink { link: a }),
                }
                if let Some(b) = b {
                    let mut b = Session::from_link(b);
                    compare::follow_clock(&self.a, &mut b);
                    self.b = Some(b);
                    self.draw_all();
                }
            }
            PageCommand::ToggleCompare if self.hidden().is_some() => {
                self.note = Some("first name the mystery insect's change, or reveal it".into());
            }
            PageCommand::Guess(id) => {
                if let Some((m, hidden)) = self.mystery.as_mut() {
                    let right = id == m.id;
                    *hidden &= !right;
                    let guess = mystery::Mystery::find(&id).map_or("that", |g| g.answer);
                    self.verdict = Some(if right {
                        mystery::Verdict::Right
                    } else {
                        mystery::Verdict::Wrong(guess)
                    });
                }
            }
            PageCommand::Reveal => {
                if let Some((_, hidden)) = self.mystery.as_mut() {
                    *hidden = false;
                    self.verdict = Some(mystery::Verdict::Revealed);
                }
            }
            PageCommand::ToggleCompare => {
                self.b = match self.b.take() {
                    Some(_) => None,
                    None => Some(compare::begin(&mut self.a)),
                };
                self.camera_epoch += 1;
                self.draw_all();
            }
            PageCommand::OpenLesson(id) => {
                self.lesson = lesson::find(&id).map(|lesson| Place { lesson, step: 0 });
                self.set_up_step();
            }
            PageCommand::LessonStep(by) => {
                if self.lesson.as_mut().is_some_and(|l| l.go(by)) {
                    self.set_up_step();
                }
            }
            PageCommand::CloseLesson => self.lesson = None,
            PageCommand::CloseWhy => self.why_open = false,
            PageCommand::CloseReadout => self.readout_closed = Some(self.a.revision()),
            PageCommand::DismissWarnings => self.warnings_dismissed = true,
            PageCommand::ToggleDrawer => self.drawer_open = !self.drawer_open,
            PageCommand::HoldChosen => {
                let leg = self.controlled().view().leg;
                self.walk(Command::Hold {
                    leg,
                    duration: self.hold_duration,
                });
            }
            PageCommand::HoldLeg { side, leg } => {
                let chosen = std::mem::replace(&mut self.side, side);
                self.walk(Command::Hold {
                    leg,
                    duration: self.hold_duration,
                });
                self.side = chosen;
            }
            PageCommand::Explain { bbox, x, y } => {
                let why = self.a.why_at_click(bbox, x, y);
                self.why = Some(why.map_or(NOTHING_THERE.into(), |w| w.to_string()));
                self.why_open = true;
            }
            PageCommand::ScrubAt { left, width, x } => {
                let w = crate::explain::TIMELINE.0;
                let t = self.a.timeline_time((x - left) * w / width.max(1.0));
                self.pending_scrub = t.or(self.pending_scrub);
            }
            PageCommand::WriteLink => self.write_link(),
            PageCommand::Seek(t) => {
                if t < self.a.sim().t {
                    self.walk(Command::Scrub { t });
                } else {
                    self.run_to(t);
                }
            }
            PageCommand::Message {
                origin,
                own,
                message,
            } => {
                let heard = self.host.as_mut().filter(|h| h.accepts(&origin, &own));
                match heard.and_then(|h| h.read(&message)) {
                    Some(host::Order::Walk(c)) => self.walk(c),
                    Some(host::Order::Seek(t)) => self.apply(PageCommand::Seek(t)),
                    Some(host::Order::Load(link)) => self.apply(PageCommand::OpenLink(link)),
                    None => {}
                }
            }
            PageCommand::ToggleSound => {
                self.sound = !self.sound;
                self.heard_to = self.a.shown_time();
            }
            PageCommand::Copied(ok) => {
                self.note = Some(
                    if ok {
                        "link copied"
                    } else {
                        "select the link and copy it"
                    }
                    .into(),
                );
            }
            PageCommand::RendererReady(backend) => {
                self.renderer = Renderer::Ready(backend);
                self.camera_epoch += 1;
            }
            PageCommand::RendererFailed => {
                self.renderer = Renderer::Failed("This browser gives the page no 3D graphics (neither WebGPU nor WebGL2), so there is no 3D view. The plots and controls still work.".into());
            }
            PageCommand::AdapterTimeout => {
                if self.renderer == Renderer::Starting {
                    self.renderer = Renderer::Failed(format!(
                        "The 3D view did not start: the browser gave no graphics adapter within {ADAPTER_TIMEOUT} s (another tab may be using it). The plots and controls still work; reload the page to try again."
                    ));
                }
            }
        }
        self.mark_compared();
    }

    /// A command of the walk, to A or to the insects of the side chosen. The warnings of a
    /// link go with the first change made after opening it.
    fn walk(&mut self, c: Command) {
        if matches!(c, Command::OpenLink { .. }) {
            self.warnings_dismissed = false;
        } else if !c.watches() {
            self.warnings_dismissed |= !self.a.warnings().is_empty();
        }
        if matches!(
            c,
            Command::SetView { .. } | Command::SetFollow { .. } | Command::ApplyPreset { .. }
        ) {
            self.camera_epoch += 1;
        }
        if matches!(c, Command::ApplyPreset { .. } | Command::OpenLink { .. }) {
            self.mystery = None;
        }
        if let Command::ToggleSweep = c {
            self.sweep_stopped = self.a.sweep().is_some_and(|s| !s.done());
        }
        let redraw = matches!(
            c,
            Command::Step
                | Command::SelectLeg { .. }
                | Command::Scrub { .. }
                | Command::GoOn
                | Command::Live
        );
        let (restarts, scrubbing) = (self.a.restarts(), self.a.scrubbing());
        match self.b.as_mut() {
            Some(b) => compare::apply(&mut self.a, b, self.side, c),
            None => self.a.apply(c),
        }
        if redraw || restarts != self.a.restarts() || scrubbing != self.a.scrubbing() {
            self.draw_all();
        }
    }

    /// Sets up the step the lesson is at: its experiment (and B for a comparison), from t = 0.
    fn set_up_step(&mut self) {
        if let Some(place) = self.lesson.as_ref() {
            let step = place.current().clone();
            step.set_up(&mut self.a, &mut self.b);
            self.mystery = step.mystery().map(|m| (m, true));
            self.verdict = None;
            self.camera_epoch += 1;
            self.mark_compared();
            self.draw_all();
        }
    }

    /// Tells A and B whether they are compared, however B came or went: their step patterns'
    /// size follows.
    fn mark_compared(&mut self) {
        self.a.set_compared(self.b.is_some());
        if let Some(b) = self.b.as_mut() {
            b.set_compared(true);
        }
    }

    // ----- time -----

    /// One frame, `real_seconds` after the last: a scrub asked for since, the walk (both
    /// insects on one clock), the plot due, and the link when it changed.
    pub fn frame(&mut self, real_seconds: f64) {
        if let Some(t) = self.pending_scrub.take() {
            self.walk(Command::Scrub { t });
        }
        let playing = self.a.clock().playing;
        match self.b.as_mut() {
            Some(b) => compare::advance(&mut self.a, b, real_seconds),
            None => self.a.advance(real_seconds),
        }
        if playing && !self.a.clock().playing {
            // Paused by the session (at a key moment): every plot shows that moment.
            self.draw_all();
        }
        self.draw_due();
        self.announcer.frame(&self.a, real_seconds);
        if let Some(h) = self.host.as_mut() {
            h.frame(&self.a, real_seconds);
        }
        let now = self.a.shown_time();
        if self.sound && now > self.heard_to {
            let heard: Vec<_> = announce::touchdowns(&self.a, self.heard_to, now).collect();
            self.tones.extend(heard);
        }
        self.heard_to = now;
        self.since_link += real_seconds.max(0.0);
        if self.url_revision != Some(self.revision()) && self.since_link >= LINK_EVERY {
            self.write_link();
        }
    }

    /// Runs A and, comparing, B to simulated time `t` at once (tests), every plot redrawn.
    pub fn run_to(&mut self, t: f64) {
        self.a.run_to(t);
        if let Some(b) = self.b.as_mut() {
            b.run_to(t);
        }
        self.draw_all();
    }

    /// Simulates `seconds` of A at once (tests of long runs), every plot redrawn.
    pub fn fast_forward(&mut self, seconds: f64) {
        self.a.fast_forward(seconds);
        self.draw_all();
    }

    /// A page of this one's walk played afresh from simulated time `t0`, with or without what
    /// explains the walk: the frame budget's measure runs its frames.
    pub fn replay_from(&self, t0: f64, explain: bool) -> Page {
        let mut p = Page::new(&self.base);
        p.a = Session::from_link(&self.a.link());
        p.a.run_to(if t0.is_finite() { t0.max(0.0) } else { 0.0 });
        p.a.apply(Command::Play);
        p.explain_drawing = explain;
        p.renderer = self.renderer.clone();
        p
    }

    /// The touchdowns to be heard since this was last asked (none while the sound is off):
    /// the leg, and the simulated time it touched down.
    pub fn take_tones(&mut self) -> Vec<(LegId, f64)> {
        std::mem::take(&mut self.tones)
    }

    /// The messages for the host since this was last asked, and the origin to send them to
    /// (`own`: the page's own origin); none outside an embed.
    pub fn take_messages(&mut self, own: &str) -> (Vec<String>, String) {
        match self.host.as_mut() {
            Some(h) => (h.take(), h.target(own).to_string()),
            None => (Vec::new(), String::new()),
        }
    }

    pub fn sound(&self) -> bool {
        self.sound
    }

    fn write_link(&mut self) {
        self.url = self.address();
        self.url_revision = Some(self.revision());
        self.since_link = 0.0;
    }

    // ----- plots -----

    /// Redraws the plot due: one per [`PLOT_EVERY`] of simulated time, in turn (the timeline
    /// once per [`TIMELINE_EVERY`]), and all of them after a restart.
    fn draw_due(&mut self) {
        if self.plots.restarts != self.a.restarts() {
            self.plots.restarts = self.a.restarts();
            self.plots.last_t = f64::NEG_INFINITY;
        }
        let t = self.a.sim().t;
        let p = &mut self.plots;
        if t - p.last_t < PLOT_EVERY && t >= p.last_t {
            return;
        }
        p.last_t = t;
        let plot = Plot::ALL[p.next];
        let count = if self.explain_drawing {
            Plot::ALL.len()
        } else {
            3
        };
        p.next = (p.next + 1) % count;
        if Plot::ALL.get(p.next) == Some(&Plot::Timeline) {
            if (t - p.last_timeline_t).abs() < TIMELINE_EVERY {
                p.next = 0;
            } else {
                p.last_timeline_t = t;
            }
        }
        self.draw(plot);
    }

    fn draw_all(&mut self) {
        for plot in Plot::ALL {
            self.draw(plot);
        }
    }

    fn draw(&mut self, plot: Plot) {
        let (a, b) = (&self.a, self.b.as_ref());
        let svg = match plot {
            Plot::StepPattern => {
                self.plots.b = b.map(Session::step_pattern_svg).unwrap_or_default();
                a.step_pattern_svg()
            }
            Plot::Tarsus => a.tarsus_svg(),
            Plot::Angles => a.angles_svg(),
            Plot::Margin => a.margins_svg(b),
            Plot::Timeline => {
                let (first, last) = a.history_range();
                self.plots.timeline = [
                    format!("{first:.2}"),
                    format!("{last:.2}"),
                    format!("{:.2}", a.shown_time()),
                    a.history_text(),
                ];
                a.timeline_svg()
            }
        };
        self.plots.svg[plot as usize] = svg;
    }

    // ----- the view -----

    /// Everything the page shows now.
    pub fn view(&self) -> PageView {
        let mut v = PageView::default();
        let shown = self.controlled();
        // The settings as the controls show them: without a mystery's change, which only a
        // mystery copies them for.
        let masked;
        let settings = match self.hidden() {
            Some(m) if self.side != Side::B => {
                masked = m.undone(shown.settings());
                &masked
            }
            _ => shown.settings(),
        };
        input::show(shown, settings, self.hold_duration, &mut v);
        self.show_mystery(&mut v);
        self.show_walk(&mut v);
        self.show_classroom(&mut v);
        self.show_plots(&mut v);
        v.camera = matches!(self.renderer, Renderer::Ready(_)).then(|| CameraView {
            view: self.a.view().view,
            follow: self.a.view().follow,
            two: self.b.is_some(),
            epoch: self.camera_epoch,
        });
        v.url = self.url.clone();
        v
    }

    fn show_walk(&self, v: &mut PageView) {
        let s = &self.a;
        let c = self.controlled();
        let warnings = bounded_warnings(c.warnings());
        v.text("warning", warnings.join(" · "));
        v.hidden(
            "warning-box",
            warnings.is_empty() || self.warnings_dismissed,
        );
        v.text("caption", c.preset().map_or(FIRST_HINT, |p| p.caption));
        v.set(
            "preset",
            Prop::Value,
            Value::Text(c.preset().map_or("", |p| p.id).into()),
        );
        v.note("moment", s.moment_note().as_deref());
        let play = if s.clock().playing { "Pause" } else { "Play" };
        v.text("play", play);
        v.text("embed-play", play);
        v.hidden("history-bar", !s.scrubbing());
        v.text("status", self.note.as_deref().unwrap_or(s.status()));
        let fingerprint = s.fingerprint().map_or("…".into(), |f| format!("{f:016x}"));
        v.text("fingerprint", fingerprint);
        if let Some(m) = s.metrics() {
            let text = MetricsText::of(m);
            v.text("gait", text.gait);
            v.text("tcs", text.tcs);
            v.text("swing", text.swing);
            v.text("stance", text.stance);
            v.text("in-swing", m.max_legs_in_swing.to_string());
            let phases: Vec<String> = m
                .legs
                .iter()
                .map(|l| format!("{} {:.2}", l.leg, l.phase))
                .collect();
            v.text("phases", phases.join("  "));
        }
        let running = s.sweep().is_some_and(|j| !j.done());
        v.text(
            "sweep-run",
            if running { "Stop" } else { "Run speed sweep" },
        );
        v.text("sweep-hint", crate::jobs::SweepJob::hint());
        match (s.sweep(), s.sweep_svg()) {
            (Some(j), Some(svg)) => {
                let (done, total) = j.progress();
                v.text("sweep-progress", format!("{done} of {total} runs"));
                v.set("sweep", Prop::Plot, Value::Text(svg));
            }
            _ => v.text(
                "sweep-progress",
                if self.sweep_stopped { "stopped" } else { "" },
            ),
        }
        let tarsus_first = s.view().plot == PlotHint::TarsusPath;
        v.set(
            "body",
            Prop::Class("tarsus-first"),
            Value::Bool(tarsus_first),
        );
        v.note("why", self.why.as_deref().filter(|_| self.why_open));
        v.hidden("why-box", !self.why_open);
        let readout = s.readout();
        v.text("readout", readout.unwrap_or(""));
        let closed = self.readout_closed == Some(s.revision());
        v.hidden("readout-box", readout.is_none() || closed);
        v.text(
            "renderer",
            match &self.renderer {
                Renderer::Starting => "3D view: starting…".into(),
                Renderer::Ready(backend) => format!("3D view: {backend}"),
                Renderer::Failed(why) => why.clone(),
            },
        );
        let failed = matches!(self.renderer, Renderer::Failed(_));
        v.hidden("view", failed);
        v.hidden("view-tools", failed);
        v.text("live", self.announcer.said());
        v.text("view-text", announce::on_ground(s.shown()));
        v.text(
            "sound",
            if self.sound {
                "Sound: on"
            } else {
                "Sound: off"
            },
        );
        v.attr("sound", "aria-pressed", self.sound.to_string());
    }

    fn show_mystery(&self, v: &mut PageView) {
        v.hidden("mystery-panel", self.mystery.is_none());
        let Some((m, _)) = self.mystery else { return };
        let verdict = match self.verdict {
            None => String::new(),
            Some(mystery::Verdict::Right) => {
                format!("Right: {}. {}.", m.answer, capitalised(m.clue))
            }
            Some(mystery::Verdict::Wrong(guess)) => {
                format!(
                    "Not {guess}. Watch the step pattern and the 3D view again, and click a lift-off to see what timed it."
                )
            }
            Some(mystery::Verdict::Revealed) => {
                format!(
                    "It was: {}. {}. The controls now show it.",
                    m.answer,
                    capitalised(m.clue)
                )
            }
        };
        v.text("mystery-verdict", verdict);
        let open = self.hidden().is_some();
        v.set("mystery-check", Prop::Disabled, Value::Bool(!open));
        v.set("mystery-reveal", Prop::Disabled, Value::Bool(!open));
    }

    fn show_classroom(&self, v: &mut PageView) {
        let comparing = self.b.is_some();
        v.hidden("compare-b", !comparing);
        v.hidden("side-label", !comparing);
        v.hidden("label-a", !comparing);
        v.set("body", Prop::Class("comparing"), Value::Bool(comparing));
        v.set("body", Prop::Class("embed"), Value::Bool(self.embed));
        v.set(
            "body",
            Prop::Class("projector"),
            Value::Bool(self.projector),
        );
        v.set(
            "body",
            Prop::Class("drawer-open"),
            Value::Bool(self.drawer_open),
        );
        v.attr("drawer", "aria-expanded", self.drawer_open.to_string());
        v.attr("compare", "aria-pressed", comparing.to_string());
        v.set("side", Prop::Value, Value::Text(self.side.to_string()));
        let name = if comparing {
            "step pattern of insect A"
        } else {
            "step pattern"
        };
        v.attr("step-pattern", "aria-label", name);
        let prefix = if comparing { "A: " } else { "" };
        v.text(
            "step-pattern-text",
            format!("{prefix}{}", self.a.step_pattern_text()),
        );
        if let Some(b) = self.b.as_ref() {
            v.text(
                "step-pattern-b-text",
                format!("B: {}", b.step_pattern_text()),
            );
            v.text("compare-difference", compare::difference(&self.a, b));
        }
        let l = self.lesson.as_ref();
        v.hidden("lesson-panel", l.is_none());
        let id = l.map_or("", |l| &l.lesson.id);
        v.set("lesson", Prop::Value, Value::Text(id.into()));
        if let Some(l) = l {
            let step = l.current();
            v.text("lesson-title", l.lesson.title.clone());
            v.text("lesson-step", format!("{}: {}", l.progress(), step.title));
            v.text("lesson-question", step.question.clone());
            v.text("lesson-seen", step.seen.clone());
            v.set("lesson-answer", Prop::CloseOn, Value::Text(l.query()));
            v.set("lesson-back", Prop::Disabled, Value::Bool(l.step == 0));
            let last = l.step + 1 == l.lesson.len();
            v.set("lesson-next", Prop::Disabled, Value::Bool(last));
            let watching = step.watching(self.a.sim().t);
            v.text(
                "lesson-watch",
                if watching {
                    format!("Watch now: {}", step.watch)
                } else {
                    format!("From t = {} s, watch {}", step.watch_at, step.watch)
                },
            );
            let class = if watching { "watch now" } else { "watch" };
            v.attr("lesson-watch", "class", class);
        }
        // The share panel: the link, and the code that embeds this experiment in a page.
        let (full, embedded) = self.share();
        v.set("link", Prop::Value, Value::Text(self.url.clone()));
        v.set("share-link", Prop::Value, Value::Text(full.clone()));
        v.attr("full-page", "href", full);
        let code = format!(
            r#"<iframe src="{}" width="720" height="560" style="border:0" title="Carausius: a stick insect that walks" allow="fullscreen"></iframe>"#,
            embedded.replace('&', "&amp;").replace('"', "&quot;")
        );
        v.set("embed-code", Prop::Value, Value::Text(code));
    }

    /// The link to share (without the machine's own renderer, or the embed) and the embed's.
    fn share(&self) -> (String, String) {
        let (base, fragment) = (&self.base, self.fragment());
        let mut keys: Vec<String> = self
            .query
            .iter()
            .filter(|k| *k != "embed" && !k.starts_with("embed=") && !k.starts_with("renderer="))
            .cloned()
            .collect();
        let lesson: Vec<String> = self.lesson.iter().map(Place::query).collect();
        let full = format!(
            "{base}{}#{fragment}",
            query(&[keys.clone(), lesson].concat())
        );
        keys.insert(0, "embed".into());
        (full, format!("{base}{}#{fragment}", query(&keys)))
    }

    fn show_plots(&self, v: &mut PageView) {
        for plot in Plot::ALL {
            let svg = self.plots.svg[plot as usize].clone();
            v.set(plot.id(), Prop::Plot, Value::Text(svg));
        }
        if self.b.is_some() {
            v.set(
                "step-pattern-b",
                Prop::Plot,
                Value::Text(self.plots.b.clone()),
            );
        }
        let [min, max, now, text] = self.plots.timeline.clone();
        v.attr("timeline", "aria-valuemin", min);
        v.attr("timeline", "aria-valuemax", max);
        v.attr("timeline", "aria-valuenow", now);
        v.attr("timeline", "aria-valuetext", text);
        v.text("clock", self.a.clock_text());
    }
}

fn own_key(k: &str) -> bool {
    OWN_KEYS
        .iter()
        .any(|o| k.strip_prefix(o).is_some_and(|r| r.starts_with('=')))
}

/// `keys` as a query, `?a&b`, or nothing.
fn query(keys: &[String]) -> String {
    if keys.is_empty() {
        String::new()
    } else {
        format!("?{}", keys.join("&"))
    }
}

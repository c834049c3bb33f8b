//! # carausius-session: the page as a session you can test natively
//!
//! A [`Session`] is everything the page shows, without the page: the running experiment (a
//! [`Recorder`] with a bounded window of its latest seconds), the gait metrics of the window, the
//! run fingerprint, a background speed sweep, the view state and the playback [`Clock`]. It
//! takes [`Command`]s (what a user does) and is advanced by elapsed time; whoever shows it (the
//! page, a test) turns input into commands and the session's state into pixels.
//!
//! Every change a user makes to a running walk (speed, curvature, a rule path, a gain, the load
//! condition, a held leg) is an intervention on the experiment's timeline
//! ([`carausius_sim::Change`]); start posture, legs lost, seed and terrain restart the walk from
//! the settings in force. So
//! [`Session::link`] always describes the run on screen, and a session opened from it replays
//! that run bit for bit.
//!
//! The run kept (at least the last [`HISTORY`] seconds) can be gone back through
//! ([`history`]): [`Command::Scrub`] shows a past moment, bit for bit as it was, and every view
//! of the session ([`Session::shown`], the plots' window) follows it until [`Command::GoOn`] or
//! [`Command::Live`].
//!
//! No web, no clock of its own: the same session runs under `cargo test` and in the browser.

mod clock;
pub mod compare;
pub mod describe;
pub mod explain;
pub mod guide;
pub mod history;
mod jobs;
pub mod lesson;
pub mod moment;
pub mod mystery;
pub mod notes;
pub mod page;
pub mod readout;

use carausius_plot::{Figure, PathFrame};
use carausius_sim::controls::{self, Control};
use carausius_sim::coordination::PathId;
use carausius_sim::presets::{self, PlotHint, ViewHint};
use carausius_sim::trace::{Recorder, samples_csv};
use carausius_sim::{
    Change, EventKind, GaitMetrics, LegId, Sample, Scenario, Simulation, StartPosture, StepEvent,
    Terrain, Trace,
};
use serde::{Deserialize, Serialize};

pub use clock::Clock;
pub use jobs::{FingerprintJob, SweepJob};

/// Seconds of walking the gait metrics measure, and the live plots show at most.
pub const WINDOW: f64 = 6.0;

/// Seconds of walking the live plots show at `speed` (mm/s): about nine step cycles, so that a
/// fast tripod's steps stay apart on screen (a step cycle lasts about a third of a second at
/// 100 mm/s), [`WINDOW`] from 50 mm/s down.
pub fn plot_window(speed: f64) -> f64 {
    (300.0 / speed.max(1.0)).clamp(3.0, WINDOW)
}
/// Seconds of the run kept (for the CSV download and a history to go back through; up to a
/// tenth more before older samples are dropped).
pub const HISTORY: f64 = 60.0;
/// Time between recorded samples, s: as the CLI's traces.
pub const SAMPLE: f64 = controls::SAMPLE_INTERVAL.default;
/// What one press of Step (or →) walks, s: five samples, enough to see a swinging leg move.
pub const STEP: f64 = 0.05;
/// The status line of a walk paused because the system asks for reduced motion.
pub const REDUCED_MOTION: &str =
    "Paused, as your system asks for reduced motion: press Play to start the walk.";

/// Simulated time between two updates of the gait metrics, s.
const METRICS_EVERY: f64 = 0.5;
/// How many footprints the trails show.
pub const FOOTPRINTS: usize = 72;
/// Snapshots the history holds at most: one every [`history::SNAPSHOT_EVERY`] s of the
/// [`HISTORY`] and its tenth more, and one before.
pub(crate) const HISTORY_SNAPSHOTS: usize = (1.1 * HISTORY / history::SNAPSHOT_EVERY) as usize + 2;

/// What a user does. Values out of range are clamped, with a note in [`Session::status`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "command", rename_all = "snake_case")]
pub enum Command {
    /// Walking speed from now on, mm/s.
    SetSpeed {
        speed: f64,
    },
    /// Switches rule path `path` on or off from now on.
    SetRule {
        path: PathId,
        on: bool,
    },
    /// Switches the load condition of lift-off ([`controls::LOAD`]) on or off from now on.
    SetLoad {
        on: bool,
    },
    /// The gain of rule path `path` from now on.
    SetGain {
        path: PathId,
        gain: f64,
    },
    /// The curvature of the path from now on, 1/m ([`controls::TURN`]).
    SetTurn {
        turn: f64,
    },
    /// Holds a leg for `duration` s from now.
    Hold {
        leg: LegId,
        duration: f64,
    },
    /// Restarts from the settings in force, with this start posture.
    SetStart {
        start: StartPosture,
    },
    /// Restarts from the settings in force, with these legs lost (holds of them dropped).
    SetWithout {
        without: carausius_sim::amputation::Lost,
    },
    /// Restarts from the settings in force, with this seed.
    SetSeed {
        seed: u64,
    },
    /// Restarts from the settings in force, on this ground.
    SetTerrain {
        terrain: Terrain,
    },
    /// Restarts from the settings in force: a fresh experiment without a timeline.
    Reset,
    /// Opens a link (a whole URL or its fragment): its experiment, replayed from t = 0.
    OpenLink {
        link: String,
    },
    /// Opens a preset by its id.
    ApplyPreset {
        id: String,
    },
    /// Pauses and walks on by [`STEP`] (or, viewing the past, shows the moment [`STEP`] later).
    Step,
    Play,
    Pause,
    /// The system asks for reduced motion: paused, with a status line that says why.
    ReducedMotion,
    TogglePlay,
    /// Playback rate, simulated seconds per real second.
    SetRate {
        rate: f64,
    },
    /// The leg whose tarsus path and joint angles are plotted.
    SelectLeg {
        leg: LegId,
    },
    SetView {
        view: ViewHint,
    },
    SetFollow {
        follow: bool,
    },
    ShowContacts {
        on: bool,
    },
    ShowFootprints {
        on: bool,
    },
    /// Starts a speed sweep of the experiment, or stops the one running.
    ToggleSweep,
    /// Shows the moment `t` s of the history kept (paused): the 3D view and every plot show
    /// the run as it was then. Clamped to the history, with a note.
    Scrub {
        t: f64,
    },
    /// Goes on from the moment shown: the run restored to it, the interventions after it
    /// dropped from the timeline (so the link replays the new run exactly), playing.
    GoOn,
    /// Back to the live run's end, as it was, playing or paused as before scrubbing.
    Live,
}

impl Command {
    /// True for the commands that only watch the walk (the clock, the history): they change
    /// no experiment.
    pub fn watches(&self) -> bool {
        matches!(
            self,
            Command::Play
                | Command::Pause
                | Command::ReducedMotion
                | Command::TogglePlay
                | Command::Step
                | Command::Scrub { .. }
                | Command::GoOn
                | Command::Live
        )
    }
}

/// How the page shows the insect: the page's camera follows these.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ViewState {
    pub leg: LegId,
    pub view: ViewHint,
    pub follow: bool,
    pub contacts: bool,
    pub footprints: bool,
    /// The plot shown first under the 3D view: the one the preset's caption is about.
    pub plot: PlotHint,
}

impl Default for ViewState {
    fn default() -> Self {
        ViewState {
            leg: LegId::R1,
            view: ViewHint::Orbit,
            follow: true,
            contacts: true,
            footprints: false,
            plot: PlotHint::StepPattern,
        }
    }
}

/// The page's state, free of the page.
pub struct Session {
    recorder: Recorder,
    clock: Clock,
    view: ViewState,
    /// The preset opened last, while its experiment is unchanged.
    preset: Option<&'static presets::Preset>,
    /// What the last command had to say (a clamped value, a held leg).
    status: String,
    /// What could not be read as it was in the last link opened.
    warnings: Vec<String>,
    metrics: Option<GaitMetrics>,
    /// The readout of the last rule change (see [`readout`]), at the metrics' pace.
    readout: Option<String>,
    /// A hold asked of a leg in its return stroke, made when it touches down: leg, duration.
    pending_hold: Option<(LegId, f64)>,
    /// Simulated time of the metrics.
    metrics_t: f64,
    since_metrics: f64,
    fingerprint: FingerprintJob,
    sweep: Option<SweepJob>,
    /// Bumped whenever the experiment changes (a command) or an intervention of it takes
    /// effect: the controls and the link are shown again.
    revision: u64,
    /// Bumped whenever the walk starts again from t = 0.
    restarts: u64,
    /// One of two insects compared (compare mode): its step pattern is drawn lower.
    compared: bool,
    applied: usize,
    /// Simulated time owed to the clock, less than one time step.
    owed: f64,
    /// The preset's key moment, while it is being played.
    moment: Option<moment::Playing>,
    /// Snapshots of the run over its history, to show any moment of it.
    snapshots: history::Snapshots,
    /// The moment of the past on screen, while scrubbing.
    scrub: Option<history::Scrub>,
}

impl Default for Session {
    fn default() -> Self {
        Session::new()
    }
}

impl Session {
    /// The default walk, playing.
    pub fn new() -> Session {
        let recorder = Recorder::windowed(&Scenario::default(), SAMPLE, HISTORY)
            .expect("the default scenario is valid");
        Session {
            fingerprint: FingerprintJob::new(recorder.sim().scenario()),
            snapshots: history::Snapshots::new(recorder.sim()),
            scrub: None,
            recorder,
            clock: Clock::default(),
            view: ViewState::default(),
            preset: None,
            status: String::new(),
            warnings: Vec::new(),
            metrics: None,
            readout: None,
            pending_hold: None,
            metrics_t: f64::NAN,
            since_metrics: f64::INFINITY,
            sweep: None,
            revision: 0,
            compared: false,
            restarts: 0,
            applied: 0,
            owed: 0.0,
            moment: None,
        }
    }

    /// A session of the experiment in `link` (as a fresh page opened from it).
    pub fn from_link(link: &str) -> Session {
        let mut s = Session::new();
        s.apply(Command::OpenLink { link: link.into() });
        s
    }

    /// The command of a key pressed on the page (outside its inputs): Space plays or pauses,
    /// → walks one step, `r` restarts; `a` and `d` steer left and right by
    /// [`controls::TURN_KEY_STEP`], `s` walks straight on. None for any other key.
    pub fn key_command(&self, key: &str) -> Option<Command> {
        let turn = self.sim().settings().turn;
        let steer = |by: f64| Command::SetTurn {
            turn: controls::TURN.clamp(turn + by),
        };
        Some(match key {
            " " => Command::TogglePlay,
            "ArrowRight" => Command::Step,
            "r" => Command::Reset,
            "a" => steer(controls::TURN_KEY_STEP),
            "d" => steer(-controls::TURN_KEY_STEP),
            "s" => Command::SetTurn { turn: 0.0 },
            _ => return None,
        })
    }

    /// Does what a user asked.
    pub fn apply(&mut self, command: Command) {
        self.status.clear();
        if self.scrub.is_some() {
            match command {
                // A change to the walk while viewing the past is made at the moment shown.
                Command::SetSpeed { .. }
                | Command::SetTurn { .. }
                | Command::SetRule { .. }
                | Command::SetLoad { .. }
                | Command::SetGain { .. }
                | Command::Hold { .. } => self.go_on(),
                Command::Step => {
                    let t = self.shown_time() + STEP;
                    return self.scrub_to(t);
                }
                Command::Play | Command::TogglePlay => return self.live(true),
                _ => {}
            }
        }
        match command {
            Command::SetSpeed { speed } => {
                let speed = self.checked(&controls::SPEED, speed);
                self.intervene(Change::Speed { speed });
            }
            Command::SetTurn { turn } => {
                let turn = self.checked(&controls::TURN, turn);
                self.intervene(Change::Turn { turn });
            }
            Command::SetRule { path, on } => {
                let mut paths = [false; PathId::COUNT];
                paths[path.index()] = true;
                self.intervene(if on {
                    Change::On { paths }
                } else {
                    Change::Off { paths }
                });
            }
            Command::SetLoad { on } => {
                self.intervene(Change::Load { on });
            }
            Command::SetGain { path, gain } => {
                let gain = self.checked(&controls::GAIN, gain);
                self.intervene(Change::Gain { path, gain });
            }
            Command::Hold { leg, duration } => {
                let duration = self.checked(&controls::HOLD_DURATION, duration);
                self.view.leg = leg;
                // A leg is held in its power stroke, as in Fig. 4a: one in its return stroke
                // is held when it touches down. A lost leg cannot be held.
                if self.sim().legs[leg.index()].lost {
                    self.status = format!("{leg} is lost: there is no leg to hold");
                } else if self.sim().legs[leg.index()].contact {
                    self.hold_now(leg, duration);
                } else {
                    self.pending_hold = Some((leg, duration));
                    self.status =
                        format!("{leg} is swinging: it will be held when it touches down");
                }
            }
            Command::SetStart { start } => {
                let s = Scenario {
                    start,
                    ..self.sim().settings_as_start()
                };
                self.start(s);
            }
            Command::SetWithout { without } => {
                let mut s = Scenario {
                    without,
                    ..self.sim().settings_as_start()
                };
                s.holds.retain(|h| !without.contains(h.leg));
                self.start(s);
            }
            Command::SetSeed { seed } => {
                let seed = self.checked(&controls::SEED, seed as f64) as u64;
                let mut s = self.sim().settings_as_start();
                s.seed = seed;
                if let Terrain::Rough { seed: rough, .. } = &mut s.terrain {
                    *rough = seed;
                }
                self.start(s);
            }
            Command::SetTerrain { terrain } => {
                let s = Scenario {
                    terrain,
                    ..self.sim().settings_as_start()
                };
                self.start(s);
            }
            Command::Reset => {
                let s = self.sim().settings_as_start();
                self.start(s);
            }
            Command::OpenLink { link } => self.open(carausius_sim::link::decode(&link)),
            Command::ApplyPreset { id } => match presets::find(&id) {
                Some(p) => {
                    self.view.leg = p.leg;
                    self.view.view = p.view;
                    self.view.follow = true;
                    self.view.footprints = p.footprints;
                    self.view.plot = p.plot;
                    self.start((p.scenario)());
                    self.preset = Some(p);
                    self.moment = p.moment.map(moment::Playing::new);
                    // A preset is what was asked to be seen: it plays (into its key moment, if it
                    // has one), whether the page was paused or not.
                    self.clock.playing = true;
                }
                None => self.status = format!("no preset {id:.20}"),
            },
            Command::Step => {
                self.clock.playing = false;
                self.run_for(STEP);
            }
            Command::Play => self.clock.playing = true,
            Command::Pause => self.clock.playing = false,
            Command::ReducedMotion => {
                self.clock.playing = false;
                self.status = REDUCED_MOTION.into();
            }
            Command::TogglePlay => self.clock.playing = !self.clock.playing,
            Command::SetRate { rate } => self.clock.rate = self.checked(&controls::RATE, rate),
            Command::SelectLeg { leg } => self.view.leg = leg,
            Command::SetView { view } => {
                self.view.view = view;
                self.view.follow = true;
            }
            Command::SetFollow { follow } => self.view.follow = follow,
            Command::ShowContacts { on } => self.view.contacts = on,
            Command::ShowFootprints { on } => self.view.footprints = on,
            Command::ToggleSweep => {
                if self.sweep.as_ref().is_some_and(|s| !s.done()) {
                    self.sweep = None;
                    self.status = "sweep stopped".into();
                } else {
                    self.sweep = Some(SweepJob::new(self.sim().scenario()));
                }
            }
            Command::Scrub { t } => {
                // Going back through the history ends a key moment being played.
                self.end_moment();
                self.scrub_to(t);
            }
            Command::GoOn => {
                if self.scrub.is_some() {
                    self.go_on();
                    self.clock.playing = true;
                }
            }
            Command::Live => {
                let playing = self.scrub.as_ref().map(|s| s.was_playing);
                if let Some(playing) = playing {
                    self.live(playing);
                }
            }
        }
    }

    /// Opens a decoded link: its experiment from t = 0, its warnings shown.
    pub fn open(&mut self, d: carausius_sim::link::Decoded) {
        self.status.clear();
        self.preset = None;
        self.view.plot = PlotHint::StepPattern;
        self.start(d.scenario);
        self.warnings = d.warnings;
    }

    /// `v` if `control` allows it; otherwise the nearest allowed value (the default for a
    /// non-number), with a note.
    fn checked(&mut self, control: &Control, v: f64) -> f64 {
        if control.contains(v) {
            return v;
        }
        let fixed = if v.is_finite() {
            control.clamp(v)
        } else {
            control.default
        };
        self.status = format!(
            "{}: {v} is not {}, using {fixed}",
            control.label,
            control.allowed()
        );
        fixed
    }

    fn intervene(&mut self, change: Change) -> carausius_sim::Intervention {
        let e = self.recorder.intervene(change);
        self.changed();
        e
    }

    /// The experiment changed: the link, the fingerprint and the controls follow.
    fn changed(&mut self) {
        self.revision += 1;
        self.preset = None;
        self.end_moment();
        self.fingerprint = FingerprintJob::new(self.sim().scenario());
    }

    /// Starts `scenario` from t = 0 (clamped into its ranges, with notes; an experiment that
    /// cannot start gives the default walk and says why).
    fn start(&mut self, mut scenario: Scenario) {
        let notes = scenario.clamp();
        let recorder = Recorder::windowed(&scenario, SAMPLE, HISTORY).unwrap_or_else(|e| {
            self.status = format!("{e}: using the default walk");
            Recorder::windowed(&Scenario::default(), SAMPLE, HISTORY).expect("valid default")
        });
        if !notes.is_empty() {
            self.status = notes.join("; ");
        }
        self.snapshots = history::Snapshots::new(recorder.sim());
        if let Some(s) = self.scrub.take() {
            self.clock.playing = s.was_playing;
        }
        self.recorder = recorder;
        self.warnings.clear();
        self.pending_hold = None;
        self.metrics = None;
        self.since_metrics = f64::INFINITY;
        self.applied = 0;
        self.owed = 0.0;
        self.restarts += 1;
        self.changed();
        self.update_metrics();
    }

    /// Advances by `real_seconds` of elapsed real time: the walk by that times the playback
    /// rate (at most [`Clock::MAX_PER_FRAME`], so a slow machine falls behind instead of
    /// freezing), and the fingerprint and the sweep by a fixed share of work. A preset's key
    /// moment is played slowed and paused at (see [`moment`]).
    pub fn advance(&mut self, real_seconds: f64) {
        self.play_moment(real_seconds);
        self.work();
    }

    /// Simulates `seconds` at once, whatever the clock says (tests of long runs).
    pub fn fast_forward(&mut self, seconds: f64) {
        self.run_for(seconds.clamp(0.0, controls::DURATION.range.1));
    }

    /// Simulates up to simulated time `t` (to the nearest step; nothing if it has passed),
    /// whatever the clock says.
    pub fn run_to(&mut self, t: f64) {
        let dt = self.sim().settings().dt;
        let t = t.min(self.sim().t + controls::DURATION.range.1);
        self.owed = 0.0;
        self.run_steps(libm_round((t - self.sim().t) / dt));
    }

    /// The background jobs' share of one frame.
    fn work(&mut self) {
        self.fingerprint.work(jobs::FINGERPRINT_STEPS);
        if let Some(s) = self.sweep.as_mut() {
            s.work(jobs::SWEEP_STEPS);
        }
    }

    /// Simulates `seconds` (whole time steps; the rest is owed to the next call). Two sessions
    /// on one [`Clock`] run the same seconds.
    pub fn run_for(&mut self, seconds: f64) {
        let dt = self.sim().settings().dt;
        self.owed += seconds.max(0.0);
        let steps = libm_floor((self.owed + 1e-9) / dt);
        self.owed = (self.owed - steps as f64 * dt).max(0.0);
        self.run_steps(steps);
    }

    /// Holds `leg` for `duration` s from now, and says so.
    fn hold_now(&mut self, leg: LegId, duration: f64) {
        let e = self.intervene(Change::Hold { leg, duration });
        if self.status.is_empty() || self.pending_hold.is_some() {
            self.status = format!("{leg} held for {duration} s at t = {:.2} s", e.t);
        }
        self.pending_hold = None;
    }

    fn run_steps(&mut self, steps: u64) {
        // Whole sample intervals at a time, so the metrics keep their pace.
        let chunk = (libm_round(METRICS_EVERY / self.sim().settings().dt)).max(1);
        let mut left = steps;
        while left > 0 {
            // ... and never past a snapshot due; a step at a time while a hold waits for its
            // leg to touch down.
            let n = left
                .min(chunk)
                .min(self.snapshots.steps_to_next(self.sim()))
                .min(if self.pending_hold.is_some() {
                    1
                } else {
                    u64::MAX
                });
            self.recorder.advance(n);
            if let Some((leg, duration)) = self.pending_hold
                && self.sim().legs[leg.index()].contact
            {
                self.hold_now(leg, duration);
            }
            let kept_from = self.history().samples.first().map_or(0.0, |s| s.t);
            self.snapshots.take(self.recorder.sim(), kept_from);
            left -= n;
            self.since_metrics += n as f64 * self.sim().settings().dt;
            if self.since_metrics >= METRICS_EVERY {
                self.update_metrics();
            }
        }
        let applied = self.sim().interventions_applied();
        if applied != self.applied {
            self.applied = applied;
            self.revision += 1;
        }
    }

    fn update_metrics(&mut self) {
        self.since_metrics = 0.0;
        let window = self.window();
        let from = window.samples.first().map_or(0.0, |s| s.t) + 1.0;
        self.metrics = Some(GaitMetrics::compute(&window, from));
        self.metrics_t = self.shown_time();
        self.readout = readout::readout(
            self.history(),
            &self.sim().scenario().timeline,
            self.metrics_t,
        );
    }

    /// What the last rule change did, before and since (see [`readout`]); None while every
    /// rule path is as the experiment began.
    pub fn readout(&self) -> Option<&str> {
        self.readout.as_deref()
    }

    /// Finishes the fingerprint now (tests, the CLI's equal).
    pub fn finish_fingerprint(&mut self) -> Option<u64> {
        self.fingerprint.work(u64::MAX);
        self.fingerprint.value()
    }

    /// Runs the sweep to its end now (tests).
    pub fn finish_sweep(&mut self) {
        if let Some(s) = self.sweep.as_mut() {
            s.work(u64::MAX);
        }
    }

    // ----- the state the page shows -----

    pub fn sim(&self) -> &Simulation {
        self.recorder.sim()
    }

    /// The experiment: initial settings and every intervention so far.
    pub fn scenario(&self) -> &Scenario {
        self.sim().scenario()
    }

    /// The settings in force now.
    pub fn settings(&self) -> &Scenario {
        self.sim().settings()
    }

    /// What is kept of the run (at least the last [`HISTORY`] seconds).
    pub fn history(&self) -> &Trace {
        self.recorder.trace()
    }

    /// The [`WINDOW`] seconds ending at the time shown (see [`Session::shown_time`]): what
    /// the gait metrics measure.
    pub fn window(&self) -> Trace {
        let h = self.history();
        Trace {
            dt: h.dt,
            sample_interval: h.sample_interval,
            samples: self.samples_over(WINDOW).to_vec(),
            events: self.events_over(WINDOW).to_vec(),
        }
    }

    /// The seconds the live plots show now: [`plot_window`] at the speed shown.
    pub fn plot_span(&self) -> f64 {
        plot_window(self.shown().speed())
    }

    /// The samples the live plots show: the [`Session::plot_span`] ending at the time shown.
    pub fn window_samples(&self) -> &[Sample] {
        self.samples_over(self.plot_span())
    }

    /// The events the live plots show (those of the steps up to the time shown: an event
    /// carries the time its step started from).
    pub fn window_events(&self) -> &[StepEvent] {
        self.events_over(self.plot_span())
    }

    fn samples_over(&self, span: f64) -> &[Sample] {
        let t = self.shown_time();
        let s = self.history().samples_since(t - span);
        &s[..s.partition_point(|s| s.t <= t)]
    }

    fn events_over(&self, span: f64) -> &[StepEvent] {
        let t = self.shown_time();
        let e = self.history().events_since(t - span);
        &e[..e.partition_point(|e| e.t < t)]
    }

    /// The last [`HISTORY`] seconds as CSV (see [`Trace::to_csv`]).
    pub fn csv(&self) -> String {
        samples_csv(self.history().samples_since(self.sim().t - HISTORY))
    }

    /// The last [`FOOTPRINTS`] touchdowns kept up to the time shown, oldest first: (leg, world
    /// position).
    pub fn footprints(&self) -> Vec<(LegId, glam::Vec3)> {
        let t = self.shown_time();
        let events = &self.history().events;
        let mut prints: Vec<_> = events[..events.partition_point(|e| e.t < t)]
            .iter()
            .rev()
            .filter(|e| e.kind == EventKind::TouchDown)
            .take(FOOTPRINTS)
            .map(|e| (e.leg, e.world.as_vec3()))
            .collect();
        prints.reverse();
        prints
    }

    pub fn metrics(&self) -> Option<&GaitMetrics> {
        self.metrics.as_ref()
    }

    /// Simulated time the metrics were measured at (they change when it does).
    pub fn metrics_time(&self) -> f64 {
        self.metrics_t
    }

    /// The run fingerprint of the experiment once computed (see [`Trace::fingerprint`]).
    pub fn fingerprint(&self) -> Option<u64> {
        self.fingerprint.value()
    }

    /// The fingerprint's work done, 0 to 1.
    pub fn fingerprint_progress(&self) -> f64 {
        self.fingerprint.progress()
    }

    /// The link of the experiment: a fragment, without the `#`.
    pub fn link(&self) -> String {
        carausius_sim::link::encode(self.scenario())
    }

    pub fn clock(&self) -> &Clock {
        &self.clock
    }

    pub fn view(&self) -> &ViewState {
        &self.view
    }

    pub fn status(&self) -> &str {
        &self.status
    }

    /// What could not be read as it was in the last link opened.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// The preset on screen, while its experiment is unchanged.
    pub fn preset(&self) -> Option<&'static presets::Preset> {
        self.preset
    }

    pub fn sweep(&self) -> Option<&SweepJob> {
        self.sweep.as_ref()
    }

    /// Changes whenever the experiment or the settings in force change.
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// Changes whenever the walk starts again from t = 0.
    pub fn restarts(&self) -> u64 {
        self.restarts
    }

    /// Held legs of the experiment (those of its settings and of its timeline).
    pub fn held(&self) -> Vec<LegId> {
        self.settings().holds.iter().map(|h| h.leg).collect()
    }

    /// The clock line under the view.
    pub fn clock_text(&self) -> String {
        let shown = self.shown();
        match self.scrubbing() {
            false => format!("t = {:.2} s · {}", shown.t, describe::walking(shown)),
            true => format!(
                "t = {:.2} s of {:.2} s · {} · viewing the past",
                shown.t,
                self.sim().t,
                describe::walking(shown)
            ),
        }
    }

    /// Every third sample of the window: 33 points a second is smooth at plot size and cuts
    /// the work of drawing to a third.
    fn plot_samples(&self) -> Vec<Sample> {
        self.window_samples().iter().step_by(3).copied().collect()
    }

    /// What the step pattern shows now, in words (its text alternative), at the metrics' pace.
    pub fn step_pattern_text(&self) -> String {
        self.metrics()
            .map_or_else(|| "no steps yet".into(), describe::step_pattern)
    }

    pub fn step_pattern_svg(&self) -> String {
        let samples = self.plot_samples();
        carausius_plot::step_pattern(
            &samples,
            self.window_events(),
            &self.settings().step,
            &self.step_pattern_figure(&samples),
        )
    }

    pub fn tarsus_svg(&self) -> String {
        let leg = self.view.leg;
        carausius_plot::tarsus_path(
            &self.plot_samples(),
            self.window_events(),
            leg,
            PathFrame::Body,
            &self.settings().terrain,
            &Figure::new(360.0, 260.0, format!("{leg} tarsus, side view")),
        )
    }

    pub fn angles_svg(&self) -> String {
        let leg = self.view.leg;
        carausius_plot::joint_angles(
            &self.plot_samples(),
            leg,
            &Figure::new(360.0, 260.0, format!("{leg} joint angles")),
        )
    }

    pub fn sweep_svg(&self) -> Option<String> {
        let s = self.sweep.as_ref()?;
        Some(carausius_plot::sweep(
            s.points(),
            &Figure::new(720.0, 280.0, "Speed sweep: stance and swing duration, TCS"),
        ))
    }
}

fn libm_round(v: f64) -> u64 {
    libm_floor(v + 0.5)
}

fn libm_floor(v: f64) -> u64 {
    if v.is_finite() && v > 0.0 {
        v as u64
    } else {
        0
    }
}

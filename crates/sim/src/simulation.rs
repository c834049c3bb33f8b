//! One time step of the whole insect, as a fixed pipeline of named stages:
//!
//! 1. **coordinate and step**: for each leg in the order L1 … R3, its thresholds are shifted by
//!    its neighbours' signals (rules 1–4), then its step generator advances: state switches at
//!    thPEP / thAEP, the filtered references, the new tarsus position in the body frame, and the
//!    reach strategies. A leg reads the signals of the legs before it as they are *after* their
//!    update in this step (a Gauss–Seidel sweep, as in sequential Walknet code). A leg lifts
//!    only if the other stance tarsi carry the body meanwhile (the load condition,
//!    [`crate::step_generator::LoadGate`]); until then it goes on pushing. This fixed
//!    order is the only asymmetry between left and right: it is what lets a perfectly
//!    symmetric start (contralateral neighbours at the same x) break its symmetry.
//! 2. **walk**: the body advances at the commanded speed, or, with the load condition, as far as
//!    its legs carry it ([`body::walking_speed`], [`Wait`]): the stance legs then move back as
//!    fast as the body moves on. The speed is taken at the start of the step, from the support
//!    as the last step left it.
//! 3. **balance**: the stance springs set height, pitch and roll ([`crate::body`]); stance tarsi
//!    stay on the surface.
//! 4. **touch**: swing tarsi that meet the surface while descending touch down (the touchdown
//!    signal); while rising they are kept above it. The body is kept above the ground.
//! 5. **support**: whether the centre of mass projects inside the polygon of the tarsi on the
//!    ground; a change is an event ([`EventKind::SupportLost`], [`EventKind::SupportRegained`]).
//!
//! **When support is lost** the body has no standing pose on its legs. The model is
//! quasi-static and does not simulate a fall; its documented choice is that the body sinks
//! towards the ground with the settling time of its balance ([`crate::body::BodyParams`]),
//! pitch and roll held, until it rests on its belly or a touchdown restores support, and then
//! rises back onto its legs. Nothing is hidden: the trace carries the flag and the events, the
//! metrics the time unsupported and the worst margin.
//!
//! A step allocates nothing; events of the step are kept in a fixed buffer.

use glam::DVec3;

use crate::body::{self, Frame, Pose, Support};
use crate::coordination::{AtSpeed, Neighbours, PathId, PerPath, Signal};
use crate::geometry::{JointAngles, LegId, LegKinematics, ReachBall, all_legs};
use crate::minmax::{max, min};
use crate::rng::{self, SplitMix64};
use crate::scenario::{Change, Hold, Intervention, Scenario, ScenarioError, StartPosture};
use crate::step_generator::{Filters, StepPlan, Stroke};
use crate::terrain::Terrain;

/// The state of one leg.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegState {
    /// Removed at the coxa ([`crate::amputation`]): never on the ground, never stepping.
    pub lost: bool,
    pub stroke: Stroke,
    /// Tarsus on the ground.
    pub contact: bool,
    /// Tarsus, body frame.
    pub pos: DVec3,
    /// Tarsus, world frame.
    pub world: DVec3,
    pub filters: Filters,
    /// Body-frame height of the tarsus at the last lift-off: the return stroke's zero level.
    pub lift_level: f64,
    /// Current, shifted thresholds.
    pub th_aep: f64,
    pub th_pep: f64,
    pub since_touchdown: f64,
    /// Fully extended in stance and waiting for a neighbour: dragged along the ground.
    pub dragging: bool,
    /// Held in stance by its load in this power stroke ([`EventKind::LoadHeld`]).
    pub load_held: bool,
    /// Past its thPEP, it waits for a neighbour held by its load to lift and land first.
    pub yielded: bool,
    /// Held by a perturbation this step.
    pub held: bool,
    /// How far the tarsus has risen along a wall in this return stroke, mm (the elevator
    /// reflex, `Simulation::touch`).
    pub climb: f64,
    /// How much further ahead than thAEP this swing now steps, mm: it grows each time the
    /// search for the ground finds none within reach (`SEARCH_STEP`).
    pub reach_ahead: f64,
    /// The leg cannot follow the body further, which waits for it in the next step
    /// ([`Wait::Extended`]): at full extension in its power stroke and held there by its load,
    /// or held at an edge of the ground at the end of its reach.
    pub extended: bool,
    /// Held in the world at an edge of the ground this step (`Simulation::touch`,
    /// `stand_on_ground`): where the leg could not follow the body further from there, the
    /// body waits for it ([`Wait::Extended`]).
    pub pinned: bool,
    /// This step's random offsets of thPEP and thAEP (step-to-step variability), mm.
    pub pep_noise: f64,
    pub aep_noise: f64,
    /// Where the tarsus stands, or stood at its last lift-off (rule 4's target), body x.
    pub foothold: f64,
    /// Where the tarsus lifted off at the end of its last power stroke, body x (+∞ before its
    /// first lift-off): with its thPEP, the end of the stroke its progress is read against
    /// ([`crate::coordination::stance_progress`]).
    pub last_pep: f64,
}

impl LegState {
    /// Its progress through its power stroke, as rule 3 reads it
    /// ([`crate::coordination::stance_progress`]).
    fn progress(&self) -> f64 {
        crate::coordination::stance_progress(self.pos.x, self.th_aep, self.th_pep, self.last_pep)
    }
}

/// What happened to a leg during a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    /// The tarsus left the ground (PEP). `threshold` is the thPEP in force.
    LiftOff,
    /// The return stroke reached thAEP (or full extension): state → power stroke.
    /// `threshold` is the thAEP in force.
    AepReached,
    /// The tarsus touched the ground (AEP).
    TouchDown,
    /// The x movement turned from backward to forward (aPEP).
    PosteriorTurn,
    /// The x movement turned from forward to backward (aAEP).
    AnteriorTurn,
    /// A stance leg reached full extension and started its return stroke.
    ExtendedLiftOff,
    /// The centre of mass left the support polygon (static support lost). `leg` is the leg
    /// whose lift-off or touchdown in this step changed the support (L1 if none did),
    /// `threshold` the stability margin, mm.
    SupportLost,
    /// The centre of mass is back inside the support polygon; fields as for `SupportLost`.
    SupportRegained,
    /// The leg would begin its return stroke (it reached thPEP, or full extension), but its
    /// load holds it in stance: the other tarsi would not carry the body
    /// ([`crate::step_generator::LoadGate`]). Once per power stroke; `threshold` is the thPEP
    /// in force.
    LoadHeld,
}

impl EventKind {
    /// Every kind, in the order of their names' table.
    pub const ALL: [EventKind; 9] = [
        EventKind::LiftOff,
        EventKind::AepReached,
        EventKind::TouchDown,
        EventKind::PosteriorTurn,
        EventKind::AnteriorTurn,
        EventKind::ExtendedLiftOff,
        EventKind::SupportLost,
        EventKind::SupportRegained,
        EventKind::LoadHeld,
    ];

    /// The kind's name in tables (Python's events): `lift_off`, `touch_down`, ….
    pub fn name(self) -> &'static str {
        match self {
            EventKind::LiftOff => "lift_off",
            EventKind::AepReached => "aep_reached",
            EventKind::TouchDown => "touch_down",
            EventKind::PosteriorTurn => "posterior_turn",
            EventKind::AnteriorTurn => "anterior_turn",
            EventKind::ExtendedLiftOff => "extended_lift_off",
            EventKind::SupportLost => "support_lost",
            EventKind::SupportRegained => "support_regained",
            EventKind::LoadHeld => "load_held",
        }
    }
}

/// Why the body walked slower than commanded in the last time step: with the load condition
/// the body walks only as far as its legs carry it ([`body::walking_speed`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Wait {
    /// It walked as commanded.
    #[default]
    No,
    /// The legs on the ground carry it no further: a step on would take the centre of mass
    /// within [`body::BodyParams::wait_margin`] of their polygon's edge (a leg held up, the
    /// neighbours of a swinging leg near the end of their power strokes).
    Support,
    /// This leg cannot follow the body further: at full extension in its power stroke, held
    /// there by its load (the others would not carry the body without it) until another leg
    /// lands; or held at an edge of the ground (a foot at a wall's foot) at the end of its
    /// reach.
    Extended(LegId),
}

/// One event of one leg.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepEvent {
    pub leg: LegId,
    pub kind: EventKind,
    pub t: f64,
    /// Tarsus, body frame.
    pub pos: DVec3,
    /// Tarsus, world frame.
    pub world: DVec3,
    /// The threshold that applied (see [`EventKind`]); NaN-free: the leg's plan value otherwise.
    pub threshold: f64,
    /// The leg's rule-path shifts in this step, mm, as [`Simulation::rule_shifts`]: for a
    /// lift-off or the end of a return stroke, the rules' parts of `threshold`.
    pub shifts: PerPath<f64>,
    /// Tarsus x velocity relative to the body, mm/s.
    pub vx: f64,
    /// Walking speed, mm/s.
    pub speed: f64,
}

const MAX_EVENTS: usize = 36;

/// One leg's events of a time step, as [`Simulation::step_leg`] notes them before they are
/// pushed (at most three: a state switch and a turn, or a lift-off at full extension): kind,
/// threshold and tarsus position. Three plain arrays (a tuple array's padding made its set-up
/// slow), set up once per time step for the six legs.
struct LegEvents {
    kinds: [EventKind; 3],
    thresholds: [f64; 3],
    places: [DVec3; 3],
}

/// Speed of the downward search of a tarsus whose descent ended above the ground, mm/s.
const SEARCH_SPEED: f64 = 50.0;

/// How much further ahead a leg steps each time its search finds no ground within reach, mm
/// (the model's choice: an eighth of a step).
const SEARCH_STEP: f64 = 2.0;

/// Largest pitch or roll the small-angle balance is trusted for, radians (about 20°).
const MAX_TILT: f64 = 0.35;

/// A running simulation of one scenario.
#[derive(Clone, Debug)]
pub struct Simulation {
    /// The settings in force (the initial ones as changed by the interventions so far).
    scenario: Scenario,
    /// The experiment as given, with every intervention made so far.
    experiment: Scenario,
    /// The next intervention of the experiment's timeline to apply.
    next_event: usize,
    kinematics: [LegKinematics; 6],
    /// Where each leg's tarsus is known to be within reach (a cache of the reach test).
    reach: [ReachBall; 6],
    neighbours: Neighbours,
    gain_x: f64,
    gain_z: f64,
    /// Low-pass gain of the body's settling into its balance.
    gain_body: f64,
    step_index: u64,
    /// The run's length in time steps ([`Scenario::steps`]; interventions never change it).
    steps: u64,
    pub t: f64,
    pub pose: Pose,
    pub legs: [LegState; 6],
    events: [Option<StepEvent>; MAX_EVENTS],
    n_events: usize,
    /// The body frame of the last pose whose angles were evaluated (a cache: the
    /// trigonometry of pitch and roll is the costliest part of a step).
    frame: Frame,
    /// Each rule path's current shift of each leg's threshold, mm (see [`Self::rule_shifts`];
    /// kept here rather than in [`LegState`], which a step copies).
    shifts: [PerPath<f64>; 6],
    /// Each leg's signal as the legs are now (a cache: its progress, thresholds and foothold
    /// change only in its own step; its stroke and its time since touchdown are kept where
    /// they change: after a leg's step, at a touchdown and at the end of a time step).
    signals: [Signal; 6],
    /// The legs off the ground (in their return stroke) as the signals have them, a bit mask
    /// over `LegId::index`.
    swinging: u8,
    /// The rules' parts of the walking speed they were last taken at (a cache: taken again
    /// when the speed changes and after any intervention; NaN: not yet taken).
    at_speed: (f64, AtSpeed),
    /// Each leg's own stream of step-to-step variability, from the scenario's seed.
    noise: [SplitMix64; 6],
    /// Each leg's fixed thPEP offset (its own step length), mm.
    leg_offset: [f64; 6],
    /// Each leg's reach into the gap of a lost neighbour, (thAEP, thPEP) shifts, mm
    /// ([`crate::amputation::Lost::widen`]).
    gap: [(f64, f64); 6],
    /// The centre of mass projects inside the support polygon (stage 5 of the last step).
    supported: bool,
    /// The body's speed in the last step, mm/s, and why it was below the commanded one.
    body_speed: f64,
    wait: Wait,
    /// Static stability margin, mm, as last computed exactly, with the pose and the tarsi on
    /// the ground at that moment (see `support_may_change`).
    margin: f64,
    margin_pose: Pose,
    margin_contacts: u8,
    /// Where the centre of mass and each leg's tarsus were (world x, y) when the margin was
    /// last computed exactly (see [`Self::stability_margin_unless_above`]).
    margin_com: (f64, f64),
    margin_tarsi: [(f64, f64); 6],
}

/// Why a simulation cannot start.
#[derive(Clone, Debug, PartialEq)]
pub enum StartError {
    Invalid(ScenarioError),
    /// A leg's start position lies outside its reach.
    OutOfReach(LegId),
}

impl std::fmt::Display for StartError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StartError::Invalid(e) => e.fmt(f),
            StartError::OutOfReach(leg) => {
                write!(
                    f,
                    "start.x[{}] ({leg}) is out of the leg's reach",
                    leg.index()
                )
            }
        }
    }
}

impl std::error::Error for StartError {}

impl From<ScenarioError> for StartError {
    fn from(e: ScenarioError) -> Self {
        StartError::Invalid(e)
    }
}

/// Stance progress of each leg in the default start (0 at thAEP, 1 at thPEP; negative: ahead
/// of thAEP, where rule 4 put the touchdown): the moment L1 is about to lift in the model's
/// own noise-free walk at 20 mm/s, L2 having just touched down, L3 before it and R1 before
/// that (read off a run of `Scenario { speed: 20.0, variability: 0.0, .. }` after 10 s; read
/// again whenever the rules change the walk: started from it, the walk repeats it).
const DEFAULT_START: [f64; 6] = [0.74, -0.11, 0.03, 0.28, 0.36, 0.49];

impl Simulation {
    /// Sets up the scenario at t = 0: every leg in its power stroke on the ground at its start
    /// position, the body balanced on them.
    pub fn new(scenario: &Scenario) -> Result<Self, StartError> {
        scenario.validate()?;
        let mut s = scenario.without_timeline();
        let holds = scenario
            .timeline
            .iter()
            .filter(|e| matches!(e.change, Change::Hold { .. }))
            .count();
        s.holds.reserve(holds);
        let s_dt = s.dt;
        let kinematics = all_legs(&s.geometry);
        let mut rng = SplitMix64::new(s.seed);
        let start_x: [f64; 6] = match &s.start {
            StartPosture::Default => LegId::ALL.map(|l| {
                let p = s.step.plan(l.segment());
                p.aep - DEFAULT_START[l.index()] * p.length()
            }),
            StartPosture::Explicit { x } => *x,
            StartPosture::Random => LegId::ALL.map(|l| {
                let p = s.step.plan(l.segment());
                p.aep - rng.next_f64() * p.length()
            }),
            StartPosture::ContralateralEqual => {
                let progress = [rng.next_f64(), rng.next_f64(), rng.next_f64()];
                LegId::ALL.map(|l| {
                    let p = s.step.plan(l.segment());
                    p.aep - progress[l.segment() as usize] * p.length()
                })
            }
        };
        let h0 = s.body.nominal_height();
        // Each leg's own noise stream: the seed hashed with the leg's number, so that legs,
        // seeds and the random start draw independent sequences.
        let mut noise = LegId::ALL
            .map(|l| SplitMix64::new(rng::mix(s.seed ^ (0xA5A5_0000 + l.index() as u64))));
        let vary = s.variability;
        let leg_offset =
            LegId::ALL.map(|l| vary * s.step.leg_scatter * gauss(&mut noise[l.index()]));
        let legs = LegId::ALL.map(|l| {
            let plan = s.step.plan(l.segment());
            let pos = DVec3::new(start_x[l.index()], l.sign() * plan.lateral, -h0);
            let lost = s.without.contains(l);
            LegState {
                lost,
                stroke: Stroke::Power,
                contact: !lost,
                pos,
                world: pos + DVec3::Z * h0,
                filters: Filters { rx: -1.0, rz: -1.0 },
                lift_level: -h0,
                th_aep: plan.aep,
                th_pep: plan.pep,
                since_touchdown: 1e3,
                dragging: false,
                load_held: false,
                yielded: false,
                held: false,
                extended: false,
                pinned: false,
                climb: 0.0,
                reach_ahead: 0.0,
                pep_noise: vary * s.step.pep_scatter * gauss(&mut noise[l.index()]),
                aep_noise: vary * s.step.aep_scatter * gauss(&mut noise[l.index()]),
                foothold: pos.x,
                last_pep: f64::INFINITY,
            }
        });
        let mut sim = Simulation {
            gain_x: 1.0 - libm::exp(-s.dt / s.step.tau_x),
            gain_z: 1.0 - libm::exp(-s.dt / s.step.tau_z),
            gain_body: 1.0,
            neighbours: s.without.neighbours(&s.coordination.graph),
            kinematics,
            reach: [ReachBall::EMPTY; 6],
            step_index: 0,
            steps: s.steps(),
            t: 0.0,
            pose: Pose {
                height: h0,
                ..Pose::default()
            },
            legs,
            events: [None; MAX_EVENTS],
            n_events: 0,
            frame: Frame::new(Pose::default()),
            scenario: s,
            experiment: scenario.clone(),
            next_event: 0,
            shifts: [[0.0; PathId::COUNT]; 6],
            signals: [Signal::default(); 6],
            swinging: 0,
            at_speed: (f64::NAN, scenario.coordination.at_speed(0.0)),
            noise,
            leg_offset,
            gap: LegId::ALL.map(|l| scenario.without.widen(l)),
            supported: true,
            body_speed: scenario.speed_at(0.0),
            wait: Wait::No,
            margin: 0.0,
            margin_pose: Pose::default(),
            margin_contacts: 0,
            margin_com: (0.0, 0.0),
            margin_tarsi: [(0.0, 0.0); 6],
        };
        // Settle the body on its legs (the equilibrium depends on where the tarsi stand, which
        // depends on the pose; two rounds converge to well below a micrometre).
        for _ in 0..3 {
            sim.balance();
        }
        sim.gain_body = 1.0 - libm::exp(-s_dt / sim.scenario.body.settling_time);
        for (i, leg) in sim.legs.iter().enumerate() {
            if !leg.lost && !sim.kinematics[i].within_reach(leg.pos) {
                return Err(StartError::OutOfReach(LegId::from_index(i)));
            }
        }
        sim.update_margin();
        sim.supported = sim.margin >= 0.0;
        sim.signals = std::array::from_fn(|i| sim.signal(i));
        sim.swinging = (0..6).fold(0, |m, i| m | ((sim.signals[i].swinging as u8) << i));
        Ok(sim)
    }

    /// The experiment: the initial settings and every intervention so far (what a link of
    /// this run holds). The field `scenario` holds the settings in force instead.
    #[allow(clippy::misnamed_getters)]
    pub fn scenario(&self) -> &Scenario {
        &self.experiment
    }

    /// The settings in force now: the initial ones as changed by the interventions so far
    /// (without the timeline).
    pub fn settings(&self) -> &Scenario {
        &self.scenario
    }

    /// How many interventions of the timeline have taken effect.
    pub fn interventions_applied(&self) -> usize {
        self.next_event
    }

    /// The settings in force now as a fresh experiment, without a timeline ("restart from
    /// these settings"): speed, rules and the load condition as they are now, holds and
    /// everything else as given.
    pub fn settings_as_start(&self) -> Scenario {
        let now = &self.scenario;
        let mut s = Scenario {
            speed: now.speed,
            speed_schedule: now.speed_schedule.clone(),
            coordination: now.coordination.clone(),
            ..self.experiment.without_timeline()
        };
        s.step.load_gate.enabled = now.step.load_gate.enabled;
        s
    }

    /// A live change, from now on: it is added to the experiment's timeline at the current
    /// time (rounded to the microsecond, which never moves it off this step), so that a
    /// replay of the experiment makes it at the same step. Out-of-range values are clamped
    /// (see [`crate::controls`]). Returns the intervention as recorded.
    pub fn intervene(&mut self, change: Change) -> Intervention {
        use crate::controls::{GAIN, HOLD_DURATION, SPEED};
        let change = match change {
            Change::Speed { speed } => Change::Speed {
                speed: SPEED.clamp(speed),
            },
            Change::Gain { path, gain } => Change::Gain {
                path,
                gain: GAIN.clamp(gain),
            },
            Change::Hold { leg, duration } => Change::Hold {
                leg,
                duration: HOLD_DURATION.clamp(duration),
            },
            Change::Turn { turn } => Change::Turn {
                turn: crate::controls::TURN.clamp(turn),
            },
            other => other,
        };
        let e = Intervention {
            t: libm::round(self.t * 1e6) / 1e6,
            change,
        };
        // Interventions still to come (from a link) stay after this one.
        self.experiment.timeline.insert(self.next_event, e);
        self.apply_due();
        e
    }

    /// The interventions of the experiment's timeline still to come (not yet applied).
    pub fn future(&self) -> &[Intervention] {
        &self.experiment.timeline[self.next_event..]
    }

    /// Replaces the interventions still to come by `future` (in time order; any due before
    /// the current step are left out, as they could no longer act at their time). The
    /// interventions already applied stay. So a copy of this run taken earlier catches up
    /// with the changes made to it since, or a run goes on without those it had planned:
    /// either way it is the run of its new timeline, bit for bit.
    pub fn set_future(&mut self, future: impl IntoIterator<Item = Intervention>) {
        let (dt, now) = (self.scenario.dt, self.step_index);
        self.experiment.timeline.truncate(self.next_event);
        self.experiment
            .timeline
            .extend(future.into_iter().filter(|e| e.step_index(dt) >= now));
    }

    /// Applies the interventions due before the next step.
    fn apply_due(&mut self) {
        let dt = self.scenario.dt;
        while let Some(&e) = self.experiment.timeline.get(self.next_event) {
            if e.step_index(dt) > self.step_index {
                break;
            }
            self.next_event += 1;
            // Any change may alter what the rules' speed parts are taken from: taken again.
            self.at_speed.0 = f64::NAN;
            let s = &mut self.scenario;
            match e.change {
                Change::Speed { speed } => {
                    s.speed = speed;
                    s.speed_schedule.clear();
                }
                Change::Off { paths } | Change::On { paths } => {
                    let on = matches!(e.change, Change::On { .. });
                    for (p, marked) in s.coordination.paths_mut().into_iter().zip(paths) {
                        if marked {
                            p.enabled = on;
                        }
                    }
                }
                Change::Gain { path, gain } => {
                    s.coordination.path_mut(path).gain = gain;
                }
                Change::Hold { leg, duration } => s.holds.push(Hold {
                    leg,
                    start: self.t,
                    duration,
                }),
                Change::Load { on } => s.step.load_gate.enabled = on,
                Change::Turn { turn } => s.turn = turn,
            }
        }
    }

    pub fn kinematics(&self) -> &[LegKinematics; 6] {
        &self.kinematics
    }

    /// Number of steps taken.
    pub fn step_index(&self) -> u64 {
        self.step_index
    }

    /// True once the scenario's duration is simulated.
    pub fn finished(&self) -> bool {
        self.step_index >= self.steps
    }

    /// Events of the last step.
    pub fn events(&self) -> impl Iterator<Item = &StepEvent> {
        self.events[..self.n_events].iter().flatten()
    }

    /// The commanded walking speed now.
    pub fn speed(&self) -> f64 {
        self.scenario.speed_at(self.t)
    }

    /// The commanded curvature of the body's path now, 1/mm (the scenario's `turn` is 1/m).
    pub fn curvature(&self) -> f64 {
        self.scenario.turn / 1000.0
    }

    /// The speed the body walked at in the last time step, mm/s: the commanded one, or less
    /// where it waited for its legs ([`Self::wait`]).
    pub fn body_speed(&self) -> f64 {
        self.body_speed
    }

    /// Why the body walked slower than commanded in the last time step.
    pub fn wait(&self) -> Wait {
        self.wait
    }

    /// Joint angles of a leg now, by inverse kinematics of its tarsus. Always finite: a
    /// position the leg cannot reach exactly (a stance leg pulled by the body beyond its
    /// extension for a step) gives the nearest extended or folded posture.
    pub fn joint_angles(&self, leg: LegId) -> JointAngles {
        let k = &self.kinematics[leg.index()];
        let p = self.legs[leg.index()].pos;
        k.inverse(p).unwrap_or_else(|_| k.inverse_nearest(p))
    }

    /// The body frame now.
    pub fn frame(&self) -> Frame {
        self.frame.moved_to(self.pose)
    }

    /// Each rule path's current shift of `leg`'s threshold, mm, in the order of
    /// [`PathId::ALL`]: rule 4's is its shift of thAEP, the others' of thPEP
    /// (before thPEP is kept L/6 behind thAEP).
    pub fn rule_shifts(&self, leg: LegId) -> PerPath<f64> {
        self.shifts[leg.index()]
    }

    /// True while the centre of mass projects inside the support polygon (as of the end of the
    /// last step).
    pub fn supported(&self) -> bool {
        self.supported
    }

    /// Static stability margin now (see [`body::stability_margin`]).
    pub fn stability_margin(&self) -> f64 {
        self.margin_and_centre().0
    }

    /// The stability margin now, and the centre of mass's world (x, y).
    fn margin_and_centre(&self) -> (f64, (f64, f64)) {
        let mut pts = [(0.0, 0.0); 6];
        let mut n = 0;
        // Hind legs first, front legs last: the polygon's sort by x then finds the points
        // nearly in order (the polygon is the same in any order).
        for i in [2, 5, 1, 4, 0, 3] {
            let leg = &self.legs[i];
            if leg.contact {
                pts[n] = (leg.world.x, leg.world.y);
                n += 1;
            }
        }
        let c = self.centre_of_mass();
        (body::stability_margin((c.x, c.y), &pts[..n]), (c.x, c.y))
    }

    /// The stability margin now where it may be at or below `floor`; where it is surely above
    /// both `floor` and 0, a lower bound of it that is too (a reader of the least margin gets
    /// the same least without the polygon: the costliest part of a sample).
    ///
    /// The bound is from the margin as last computed exactly, with the same tarsi on the
    /// ground: the centre of mass inside the polygon, its distance to the polygon's edge
    /// shrinks by at most how far the centre moved plus how far the farthest tarsus moved
    /// (every edge's support moves by at most that much), each taken as |Δx| + |Δy|, less
    /// 1e-6 mm for the rounding of the exact margin.
    pub fn stability_margin_unless_above(&self, floor: f64) -> f64 {
        if self.margin > 0.0
            && self.margin.is_finite()
            && self.contact_mask() == self.margin_contacts
        {
            let c = self.centre_of_mass();
            let (cx, cy) = self.margin_com;
            let mut moved = (c.x - cx).abs() + (c.y - cy).abs();
            let mut tarsi = 0.0;
            for (leg, &(x, y)) in self.legs.iter().zip(&self.margin_tarsi) {
                if leg.contact {
                    tarsi = max(tarsi, (leg.world.x - x).abs() + (leg.world.y - y).abs());
                }
            }
            moved += tarsi;
            let bound = self.margin - moved - 1e-6;
            if bound > floor && bound > 0.0 {
                return bound;
            }
        }
        self.stability_margin()
    }

    fn contact_mask(&self) -> u8 {
        (0..6).fold(0, |m, i| m | ((self.legs[i].contact as u8) << i))
    }

    fn update_margin(&mut self) {
        (self.margin, self.margin_com) = self.margin_and_centre();
        self.margin_pose = self.pose;
        self.margin_contacts = self.contact_mask();
        self.margin_tarsi = self.legs.map(|l| (l.world.x, l.world.y));
    }

    /// False when the sign of the margin cannot have changed since it was last computed: the
    /// same tarsi on the ground, and the body moved too little. (An optimisation: the hull is
    /// the costliest part of the support stage.) The bound: the centre of mass moves by the
    /// body's travel; stance tarsi stay put in the world, but a held or dragged one moves with
    /// the body (hence twice the travel); a tilt moves the projections of points up to 50 mm
    /// from the body's origin, and a change of height does so on a tilted body.
    fn support_may_change(&self) -> bool {
        if !self.margin.is_finite() || self.contact_mask() != self.margin_contacts {
            return true;
        }
        let (a, b) = (self.pose, self.margin_pose);
        let moved = 2.0 * ((a.x - b.x).abs() + (a.y - b.y).abs())
            + MAX_TILT * (a.height - b.height).abs()
            + 50.0 * ((a.pitch - b.pitch).abs() + (a.roll - b.roll).abs() + (a.yaw - b.yaw).abs());
        moved >= self.margin.abs() - 1e-9
    }

    /// The centre of mass now, world mm.
    pub fn centre_of_mass(&self) -> DVec3 {
        self.frame()
            .to_world(DVec3::new(self.scenario.body.centre_of_mass_x, 0.0, 0.0))
    }

    fn is_held(&self, leg: usize, t: f64) -> bool {
        self.scenario
            .holds
            .iter()
            .any(|h| h.leg.index() == leg && t >= h.start && t < h.start + h.duration)
    }

    fn signal(&self, i: usize) -> Signal {
        let leg = &self.legs[i];
        let plan = self.scenario.step.plan(LegId::from_index(i).segment());
        Signal {
            swinging: !leg.contact && !leg.lost,
            since_touchdown: leg.since_touchdown,
            progress: leg.progress(),
            pep: plan.pep,
            foothold: leg.foothold,
        }
    }

    /// Records an event of `leg` with its tarsus at body position `pos`.
    fn push(
        &mut self,
        leg: usize,
        kind: EventKind,
        pos: DVec3,
        threshold: f64,
        vx: f64,
        speed: f64,
    ) {
        if self.n_events < MAX_EVENTS {
            self.events[self.n_events] = Some(StepEvent {
                leg: LegId::from_index(leg),
                kind,
                t: self.t,
                pos,
                world: self.legs[leg].world,
                threshold,
                shifts: self.shifts[leg],
                vx,
                speed,
            });
            self.n_events += 1;
        }
    }

    /// Advances the simulation by one fixed time step.
    pub fn step(&mut self) {
        self.apply_due();
        self.n_events = 0;
        let dt = self.scenario.dt;
        let v = self.speed();
        if v != self.at_speed.0 {
            self.at_speed = (v, self.scenario.coordination.at_speed(v));
        }
        let vb = self.walking_speed(v);
        // The signals are as the legs' last steps left them, with what changed since (touchdowns
        // and time, kept where they change): the same as taken afresh from the legs.
        let mut swinging = self.swinging;
        // 1. coordinate and step
        let mut events = LegEvents {
            kinds: [EventKind::LiftOff; 3],
            thresholds: [0.0; 3],
            places: [DVec3::ZERO; 3],
        };
        for i in 0..6 {
            let held = self.is_held(i, self.t);
            self.legs[i].held = held;
            if !held && !self.legs[i].lost {
                self.step_leg(i, v, vb, swinging, &mut events);
            }
            // Its signal after its step: what a step changes of it (its time since touchdown and
            // its plan's thPEP change only outside the legs' steps).
            let (leg, s) = (&self.legs[i], &mut self.signals[i]);
            s.swinging = !leg.contact && !leg.lost;
            s.progress = leg.progress();
            s.foothold = leg.foothold;
            swinging = (swinging & !(1 << i)) | ((s.swinging as u8) << i);
        }
        self.swinging = swinging;
        // 2. walk: along the heading, turning by the curvature commanded (the heading at the
        // step's middle: the path is then the circle of that curvature to second order).
        let kappa = self.curvature();
        if kappa == 0.0 && self.pose.yaw == 0.0 {
            self.pose.x += vb * dt;
        } else {
            let turn = kappa * vb * dt;
            let (s, c) = libm::sincos(self.pose.yaw + 0.5 * turn);
            self.pose.x += vb * dt * c;
            self.pose.y += vb * dt * s;
            self.pose.yaw += turn;
        }
        // 3. balance
        self.balance();
        // 4. touch
        self.touch(vb);
        self.keep_body_above_ground();
        self.wait_for_pinned(v);
        // 5. support
        if self.support_may_change() {
            self.update_margin();
        }
        let supported = self.margin >= 0.0;
        if supported != self.supported {
            self.supported = supported;
            let leg = self.events[..self.n_events]
                .iter()
                .flatten()
                .rev()
                .find(|e| {
                    matches!(
                        e.kind,
                        EventKind::LiftOff | EventKind::ExtendedLiftOff | EventKind::TouchDown
                    )
                })
                .map_or(0, |e| e.leg.index());
            let kind = if supported {
                EventKind::SupportRegained
            } else {
                EventKind::SupportLost
            };
            let (pos, margin) = (self.legs[leg].pos, self.margin.max(-1e3));
            self.push(leg, kind, pos, margin, 0.0, vb);
        }
        for (leg, s) in self.legs.iter_mut().zip(&mut self.signals) {
            leg.since_touchdown += dt;
            s.since_touchdown = leg.since_touchdown;
        }
        self.step_index += 1;
        self.t = self.step_index as f64 * dt;
    }

    /// The body's speed in this step for the commanded `v` (stage 2, taken first): zero while
    /// a leg cannot follow it ([`Wait::Extended`]), and with the load condition as far as the
    /// tarsi on the ground carry it ([`body::walking_speed`]); in both cases only while some
    /// leg is in the air.
    fn walking_speed(&mut self, v: f64) -> f64 {
        self.wait = Wait::No;
        self.body_speed = v;
        // It waits only for a leg in the air to land: with every foot down and the body
        // still, nothing would change (two legs at full extension would wait for each other).
        if v <= 0.0 || self.legs.iter().all(|l| l.contact || l.lost) {
            return v;
        }
        if let Some(i) = self.legs.iter().position(|l| l.extended) {
            self.wait = Wait::Extended(LegId::from_index(i));
            self.body_speed = 0.0;
            return 0.0;
        }
        if !self.scenario.step.load_gate.enabled {
            return v;
        }
        let w = self.scenario.body.wait_margin;
        let ahead = v * self.scenario.dt;
        // Surely far enough inside: no polygon (the bound is the margin less what moved).
        if self.stability_margin_unless_above(w + ahead) > w + ahead {
            return v;
        }
        let ahead = ahead_of(&self.frame(), ahead);
        let (now, next) = margins_on(self.legs.iter(), self.centre_of_mass(), ahead);
        let vb = body::walking_speed(v, now, next, w);
        if vb < v {
            self.wait = Wait::Support;
        }
        self.body_speed = vb;
        vb
    }

    /// Stage 1 for one leg: thresholds from the neighbours, state switches, filters, movement
    /// in the body frame and the reach strategies. `v` is the commanded speed, `vb` the body's
    /// in this step (the stance legs move back at it).
    /// `swinging`: the legs in their return stroke, a bit mask over `LegId::index` (as in
    /// the signals).
    fn step_leg(&mut self, i: usize, v: f64, vb: f64, swinging: u8, events: &mut LegEvents) {
        let leg_id = LegId::from_index(i);
        let plan = *self.scenario.step.plan(leg_id.segment());
        // This leg's own plan for this step: its fixed offset and this step's scatter.
        let (gap_aep, gap_pep) = self.gap[i];
        let own = StepPlan {
            aep: plan.aep + gap_aep + self.legs[i].aep_noise,
            pep: plan.pep + gap_pep + self.leg_offset[i] + self.legs[i].pep_noise,
            ..plan
        };
        let (aep, pep) = self.scenario.coordination.thresholds(
            i,
            &own,
            &self.neighbours,
            &self.signals,
            &self.at_speed.1,
            &mut self.shifts[i],
        );
        // The load condition of lift-off (`LoadGate`): whether the other stance tarsi carry
        // the body now and over the next return stroke. Evaluated only when the leg would lift.
        // Only a leg in its power stroke on the ground can lift.
        let gate = self.scenario.step.load_gate;
        let gated = gate.enabled && self.legs[i].contact && self.legs[i].stroke == Stroke::Power;
        // On fewer than six legs a neighbour held by its load lifts first (`amputation`).
        let yields = gated && !self.scenario.without.is_empty();
        let neighbours = self.neighbours.all(i);
        // The body turns, or has turned (its legs' lateral places then matter); on a straight
        // walk the lateral terms are left out, which leaves every bit as it was without them.
        let kappa = self.curvature();
        let turning = kappa != 0.0 || self.pose.yaw != 0.0;
        let com_x = self.scenario.body.centre_of_mass_x;
        // This leg, and the others as they stand in this step (read only when it would lift).
        let (before, rest) = self.legs.split_at_mut(i);
        let (leg, after) = rest.split_at_mut(1);
        let leg = &mut leg[0];
        let others = [&*before, &*after];
        let swing_speed = self.scenario.step.swing_speed;
        let (gain_x, gain_z) = (self.gain_x, self.gain_z);
        let dt = self.scenario.dt;
        let neighbour_swinging = neighbours & swinging != 0;
        let kin = &self.kinematics[i];
        // Events of this leg in this step, with the tarsus position at the moment they happen.
        let LegEvents {
            kinds,
            thresholds,
            places,
        } = events;
        let mut n_events = 0;
        let mut note = |kind, threshold, at| {
            if n_events < kinds.len() {
                kinds[n_events] = kind;
                thresholds[n_events] = threshold;
                places[n_events] = at;
                n_events += 1;
            }
        };
        // A new return stroke began in this step.
        let mut lifted = false;
        leg.th_aep = aep;
        leg.th_pep = pep;
        leg.dragging = false;
        leg.extended = false;
        leg.pinned = false;
        let vx_before = leg.filters.velocity(swing_speed, vb);

        // State switches at the thresholds.
        let mut load_held = false;
        match leg.stroke {
            Stroke::Power if leg.pos.x <= pep => {
                let frame = self.frame.moved_to(self.pose);
                // A neighbour held by its load, asked only here, where the leg would lift.
                let neighbour_held = || {
                    let after = others[1].iter().enumerate().map(|(k, l)| (k + i + 1, l));
                    (others[0].iter().enumerate().chain(after))
                        .any(|(k, l)| neighbours & (1 << k) != 0 && l.load_held && l.contact)
                };
                if yields && ((leg.yielded && neighbour_swinging) || neighbour_held()) {
                    // A neighbour held by its load lifts first, and lands, while this leg stays
                    // on the ground.
                    leg.yielded = true;
                } else if gated && !carried(others, &frame, com_x, v * gate.horizon, gate.margin) {
                    load_held = true;
                } else if lift_off(leg) {
                    note(EventKind::LiftOff, pep, leg.pos);
                    lifted = true;
                }
            }
            Stroke::Return if leg.pos.x >= aep + leg.reach_ahead => {
                leg.stroke = Stroke::Power;
                note(EventKind::AepReached, aep, leg.pos);
            }
            _ => {}
        }

        leg.filters.advance(leg.stroke, gain_x, gain_z);
        let vx = leg.filters.velocity(swing_speed, vb);
        let mut next = leg.pos;
        next.x += vx * dt;
        if turning {
            if leg.contact {
                // The body turns over the tarsus, which stands still in the world: in the body
                // frame it moves about the turning centre (by −ω × p for the turning rate ω).
                let omega = kappa * vb;
                next.x += omega * leg.pos.y * dt;
                next.y -= omega * leg.pos.x * dt;
            } else {
                // In the air the leg comes back to its own lateral place, as fast as it swings
                // forward (the x filter's time constant).
                next.y += (plan.lateral * leg_id.sign() - leg.pos.y) * gain_x;
            }
        }
        if !leg.contact {
            next.z = leg.lift_level + self.scenario.step.swing_height * leg.filters.rz;
            if leg.climb != 0.0 {
                next.z += leg.climb;
            }
            if leg.stroke == Stroke::Power && leg.filters.rz < -0.95 {
                // The descent has run its course without finding the ground (the body was
                // lower at lift-off, or the ground fell away): the tarsus keeps searching
                // downward until it touches.
                next.z = min(next.z, leg.pos.z - SEARCH_SPEED * dt);
            }
        }
        // Whether a stance leg is at full extension is asked of the commanded walk: a leg the
        // body waits for still tries to lift each step.
        let mut probe = next;
        if leg.contact && vb != v {
            probe.x = leg.pos.x + leg.filters.velocity(swing_speed, v) * dt;
            if turning {
                probe.x += kappa * v * leg.pos.y * dt;
                probe.y = leg.pos.y - kappa * v * leg.pos.x * dt;
            }
        }
        if !self.reach[i].within_reach(kin, probe) {
            if leg.contact {
                // Full extension in stance: start the return stroke if no neighbour is in its
                // return stroke; otherwise drag along the ground until it may.
                if neighbour_swinging {
                    leg.dragging = true;
                } else if gated
                    && !carried(
                        others,
                        &self.frame.moved_to(self.pose),
                        com_x,
                        0.0,
                        gate.margin,
                    )
                {
                    leg.dragging = true;
                    leg.extended = true;
                    load_held = true;
                } else {
                    lift_off(leg);
                    note(EventKind::ExtendedLiftOff, leg.pos.x, leg.pos);
                    lifted = true;
                }
            } else if leg.stroke == Stroke::Return {
                // Full extension in the return stroke: thAEP is set to where the leg is.
                leg.th_aep = leg.pos.x;
                leg.stroke = Stroke::Power;
                note(EventKind::AepReached, leg.pos.x, leg.pos);
            } else if leg.stroke == Stroke::Power && leg.filters.rz < -0.95 {
                // The search found no ground within reach (a hole deeper than the leg reaches,
                // a gap): the leg lifts and steps again, further ahead each time, as the stick
                // insect's searching movements do (Dürr 2001; Bläsing & Cruse 2004, gap
                // crossing). Its height reference starts where the tarsus is: no jump.
                leg.stroke = Stroke::Return;
                let height = leg.pos.z - leg.climb - leg.lift_level;
                leg.filters.rz = height / self.scenario.step.swing_height;
                leg.reach_ahead += SEARCH_STEP;
            }
            next.x = leg.pos.x;
            if !kin.within_reach(next) {
                next = leg.pos;
                if !leg.contact && !kin.within_reach(next) {
                    // Lost outside the workspace (the body moved under a lifted leg): the leg
                    // draws back towards the middle of its step.
                    let home = DVec3::new(0.5 * (plan.aep + plan.pep), leg.pos.y, leg.lift_level);
                    next += (home - next) * 0.1;
                }
            }
        }
        if load_held && !leg.load_held {
            note(EventKind::LoadHeld, pep, leg.pos);
        }
        leg.load_held = load_held || (leg.load_held && leg.contact);
        if vx_before < 0.0 && vx >= 0.0 {
            note(EventKind::PosteriorTurn, pep, next);
        }
        if vx_before > 0.0 && vx <= 0.0 {
            note(EventKind::AnteriorTurn, aep, next);
        }
        leg.pos = next;
        if leg.contact {
            leg.foothold = leg.pos.x;
        }
        if lifted {
            // `foothold` is still where the tarsus last stood: the stroke's end.
            leg.last_pep = leg.foothold;
            // A new return stroke: where it will end scatters afresh.
            let sd = self.scenario.variability * self.scenario.step.aep_scatter;
            leg.aep_noise = sd * gauss(&mut self.noise[i]);
        }
        for k in 0..n_events {
            self.push(i, kinds[k], places[k], thresholds[k], vx, vb);
        }
    }

    /// Stage 3: the pose where the stance springs balance the weight; stance tarsi follow onto
    /// the surface.
    fn balance(&mut self) {
        let frame = self.frame();
        let terrain = &self.scenario.terrain;
        let mut supports = [Support::default(); 6];
        let mut n = 0;
        for leg in &self.legs {
            if leg.contact {
                supports[n] = Support {
                    x: leg.pos.x,
                    y: leg.pos.y,
                    ground: ground_under(terrain, &frame, leg.pos),
                };
                n += 1;
            }
        }
        // Without static support (the centre of mass outside the polygon of the tarsi, stage 5
        // of the last step) the body sinks towards the ground (see the module's doc); it stops
        // on its belly (`keep_body_above_ground`). Where a standing pose exists (see
        // `body::equilibrium`) the body settles into it; tilts beyond the small-angle range
        // are not trusted and keep the last pose.
        let b = &self.scenario.body;
        if !self.supported {
            self.pose.height -= self.pose.height * self.gain_body;
        } else if let Some((h, pitch, roll)) = body::equilibrium(b, &supports[..n]) {
            let sane = (0.3 * b.rest_length..=1.5 * b.rest_length).contains(&h)
                && pitch.abs() <= MAX_TILT
                && roll.abs() <= MAX_TILT;
            if sane {
                let g = self.gain_body;
                self.pose.height += (h - self.pose.height) * g;
                self.pose.pitch += (pitch - self.pose.pitch) * g;
                self.pose.roll += (roll - self.pose.roll) * g;
            }
        }
        self.frame = self.frame.moved_to(self.pose);
        let frame = self.frame;
        let terrain = &self.scenario.terrain;
        if let Terrain::Flat = terrain {
            // The same as `place_on_ground`, without its call for each leg.
            for leg in &mut self.legs {
                if leg.contact {
                    place_on_flat(&frame, leg);
                }
            }
        } else {
            for leg in &mut self.legs {
                if leg.contact {
                    stand_on_ground(terrain, &frame, leg);
                }
            }
        }
    }

    /// Stage 4: swing tarsi against the surface. A tarsus that comes down onto the ground
    /// touches down there in its power stroke (the touchdown signal) and is kept on it in its
    /// return stroke. One that meets a wall of a box or a trench from the side (the ground under
    /// its new place is above where the tarsus was) is stopped there, in front of the wall: it
    /// goes on with its own height movement and, in its return stroke, rises along the wall at
    /// its swing speed until it clears it (the elevator reflex of insects walking over
    /// obstacles: Pearson & Franklin 1984, in the locust); it touches down at the wall's foot
    /// if it comes down there.
    fn touch(&mut self, v: f64) {
        // The pose as balanced (stage 3), whose frame `balance` keeps.
        let frame = self.frame;
        let swing_speed = self.scenario.step.swing_speed;
        let terrain = &self.scenario.terrain.clone();
        let walls = terrain.has_edges();
        let climb = swing_speed * self.scenario.dt;
        for i in 0..6 {
            let leg = &mut self.legs[i];
            if leg.contact || leg.lost {
                continue;
            }
            let w = frame.to_world(leg.pos);
            let g = terrain.height(w.x, w.y);
            if w.z > g {
                leg.world = w;
                continue;
            }
            let was = leg.world;
            let at_wall = walls && g > was.z;
            let ground = if at_wall {
                // Stopped in front of the wall, where it was.
                let low = terrain.height(was.x, was.y);
                leg.pinned = true;
                if w.z > low {
                    leg.world = DVec3::new(was.x, was.y, w.z);
                    leg.pos = frame.to_body(leg.world);
                    if leg.stroke == Stroke::Return {
                        leg.climb += climb;
                    }
                    continue;
                }
                leg.world = DVec3::new(was.x, was.y, low);
                leg.pos = frame.to_body(leg.world);
                false
            } else {
                place_on_ground(terrain, &frame, leg)
            };
            if !ground && !at_wall {
                // At an edge (see `place_on_ground`): on the surface where it came down.
                leg.world = DVec3::new(w.x, w.y, g);
                leg.pos = frame.to_body(leg.world);
            }
            if leg.stroke == Stroke::Power {
                leg.contact = true;
                leg.since_touchdown = 0.0;
                leg.reach_ahead = 0.0;
                let s = &mut self.signals[i];
                (s.swinging, s.since_touchdown) = (false, 0.0);
                self.swinging &= !(1 << i);
                // A new power stroke: where it will end scatters afresh.
                let sd = self.scenario.variability * self.scenario.step.pep_scatter;
                leg.pep_noise = sd * gauss(&mut self.noise[i]);
                let vx = leg.filters.velocity(swing_speed, v);
                let (th, at) = (leg.th_aep, leg.pos);
                self.push(i, EventKind::TouchDown, at, th, vx, v);
            }
        }
    }

    /// A leg held at an edge of the ground (`pinned`) that could not follow the body one more
    /// step at the commanded speed `v` makes the body wait for it: a foot is never left behind
    /// beyond its reach.
    fn wait_for_pinned(&mut self, v: f64) {
        let back = DVec3::X * (v * self.scenario.dt);
        for (leg, kin) in self.legs.iter_mut().zip(&self.kinematics) {
            if leg.pinned && !kin.within_reach(leg.pos - back) {
                leg.extended = true;
            }
        }
    }

    /// The body never passes through the ground: if a point of its long axis would come within
    /// its radius of the surface, the body rests on it (it is lifted just enough).
    fn keep_body_above_ground(&mut self) {
        // The pose as balanced (stage 3, after touch: the same), whose frame `balance` keeps.
        let frame = self.frame;
        let terrain = &self.scenario.terrain;
        let morph = &self.scenario.geometry.body;
        let (front, back) = morph.extent();
        let clearance = |x: f64| {
            let w = frame.to_world(DVec3::new(x, 0.0, 0.0));
            w.z - morph.radius - terrain.height(w.x, w.y)
        };
        // The body is a straight segment. Over ground that is flat in pieces its clearance is
        // least at an end of the body or above an edge of the ground; rough ground is sampled.
        // On flat ground (no edges) the ends' clearances are their heights less the radius.
        if let Terrain::Flat = terrain {
            let clearance = |x: f64| frame.axis_height(x) - morph.radius;
            let deficit = max(-clearance(front), -clearance(back));
            if deficit > 0.0 {
                self.rest_body_on_ground(deficit);
            }
            return;
        }
        let mut deficit = max(-clearance(front), -clearance(back));
        let cos_pitch = frame.cos_pitch();
        // The edges cross the body's axis where they cross world x, unless the body is turned
        // (then it is sampled, as over rough ground).
        let turned = self.pose.yaw != 0.0;
        for edge in terrain.edges().into_iter().flatten().filter(|_| !turned) {
            let x = (edge - self.pose.x) / cos_pitch;
            if x > back && x < front {
                deficit = max(deficit, -clearance(x));
            }
        }
        if turned || matches!(terrain, Terrain::Rough { .. }) {
            const N: usize = 48;
            for k in 1..N {
                deficit = max(
                    deficit,
                    -clearance(front + (back - front) * (k as f64 / N as f64)),
                );
            }
        }
        if deficit > 0.0 {
            self.rest_body_on_ground(deficit);
        }
    }

    /// The body lifted by `deficit` (its clearance over the ground), the tarsi with it: the
    /// stance tarsi onto the ground again.
    fn rest_body_on_ground(&mut self, deficit: f64) {
        let terrain = &self.scenario.terrain;
        self.pose.height += deficit;
        let frame = self.frame();
        for leg in self.legs.iter_mut() {
            if leg.contact {
                stand_on_ground(terrain, &frame, leg);
            } else {
                leg.world = frame.to_world(leg.pos);
            }
        }
    }
}

/// How far a tarsus may be from the surface and still stand on it, mm: the rounding of the
/// search below.
const ON_SURFACE: f64 = 1e-6;

/// Puts a tarsus on the surface below (or above) its body-frame x, y: finds its body-frame z
/// such that its world height is the ground's at its world position. The world position moves
/// a little with z when the body is tilted, so the search repeats; a last correction keeps the
/// tarsus from ending a hair below the surface. Returns false where no such z was found: at an
/// edge of a box or a trench, where the tilt moves the tarsus over another level as it rises
/// or sinks; it is then at the height of the last level tried.
fn place_on_ground(terrain: &Terrain, frame: &Frame, leg: &mut LegState) -> bool {
    if let Terrain::Flat = terrain {
        place_on_flat(frame, leg);
        return true;
    }
    // Up to three rounds. A round whose ground height is the last round's gives the same z
    // (`body_z_at` depends only on x, y and that height), so the search has settled without
    // evaluating it again; the world position of the last round is then the tarsus's.
    let mut world = frame.to_world(leg.pos);
    let mut ground = terrain.height(world.x, world.y);
    // The ground height under `world`, where known.
    let mut under = Some(ground);
    for round in 0..3 {
        let z = frame.body_z_at(leg.pos.x, leg.pos.y, ground);
        if z == leg.pos.z {
            break;
        }
        leg.pos.z = z;
        world = frame.to_world(leg.pos);
        if round == 2 {
            under = None;
            break;
        }
        let next = terrain.height(world.x, world.y);
        under = Some(next);
        if next == ground {
            break;
        }
        ground = next;
    }
    leg.world = world;
    let g = under.unwrap_or_else(|| terrain.height(world.x, world.y));
    // Boxes and trenches are level between their edges; rough ground is smooth, and the
    // correction below settles it.
    if terrain.has_edges() && (g - world.z).abs() > ON_SURFACE {
        return false;
    }
    // Raising the tarsus in the body frame moves it a little sideways when the body is tilted,
    // onto ground of another height: repeat, overshooting, until it is not below.
    let mut g = Some(g);
    for _ in 0..12 {
        let g = g
            .take()
            .unwrap_or_else(|| terrain.height(leg.world.x, leg.world.y));
        let below = g - leg.world.z;
        if below <= 0.0 {
            break;
        }
        leg.pos.z += 1.5 * below + 1e-12;
        leg.world = frame.to_world(leg.pos);
    }
    true
}

/// Keeps a stance tarsus on the surface under it ([`place_on_ground`]). At an edge of the
/// ground, where its body-frame place would be over another level than the one it stands on
/// (a box's top or its foot, a trench's floor: the tarsus slid across the edge early in its
/// power stroke, the body drags it at full extension, or a tilt of the body moved it), it
/// stays where it stood, in the world, and its body-frame position follows: a foot on a box's
/// rim or at a wall's foot neither floats nor sinks into the box, nor jumps onto it or off it.
/// Where the leg could not follow the body from there, the body waits for it
/// ([`Simulation::wait_for_pinned`]).
fn stand_on_ground(terrain: &Terrain, frame: &Frame, leg: &mut LegState) {
    let stood = leg.world;
    let placed = place_on_ground(terrain, frame, leg);
    // Boxes and trenches are level between their edges: a change of level is an edge.
    if placed && !(terrain.has_edges() && (leg.world.z - stood.z).abs() > ON_SURFACE) {
        return;
    }
    leg.world = DVec3::new(stood.x, stood.y, terrain.height(stood.x, stood.y));
    leg.pos = frame.to_body(leg.world);
    leg.pinned = true;
}

/// [`place_on_ground`] on flat ground (height 0 everywhere), the same steps without reading the
/// ground: one round finds z, and the world position is transformed once rather than twice.
#[inline(always)]
fn place_on_flat(frame: &Frame, leg: &mut LegState) {
    let z = frame.body_z_at(leg.pos.x, leg.pos.y, 0.0);
    // As `place_on_ground`: an equal z (0.0 and -0.0 included) leaves the position as it is.
    if z != leg.pos.z {
        leg.pos.z = z;
    }
    leg.world = frame.to_world(leg.pos);
    for _ in 0..12 {
        let below = 0.0 - leg.world.z;
        if below <= 0.0 {
            break;
        }
        leg.pos.z += 1.5 * below + 1e-12;
        leg.world = frame.to_world(leg.pos);
    }
}

/// The ground height under the body-frame point `p`; on flat ground without transforming `p`.
fn ground_under(terrain: &Terrain, frame: &Frame, p: DVec3) -> f64 {
    if let Terrain::Flat = terrain {
        return 0.0;
    }
    let w = frame.to_world(p);
    terrain.height(w.x, w.y)
}

/// The load condition of lift-off ([`crate::step_generator::LoadGate`]) for a leg that would
/// lift: whether the tarsi on the ground of the other legs (`others`) carry the body, its
/// centre of mass (body x `com_x` in `frame`) at least `margin` inside their polygon, now and
/// `ahead` mm further on.
fn carried(others: [&[LegState]; 2], frame: &Frame, com_x: f64, ahead: f64, margin: f64) -> bool {
    let com = frame.to_world(DVec3::new(com_x, 0.0, 0.0));
    let (now, later) = margins_on(
        others[0].iter().chain(others[1]),
        com,
        ahead_of(frame, ahead),
    );
    min(now, later) >= margin
}

/// `ahead` mm along the body's heading, as a world (x, y) displacement.
fn ahead_of(frame: &Frame, ahead: f64) -> (f64, f64) {
    let (c, s) = frame.heading();
    (ahead * c, ahead * s)
}

/// The stability margins of the world point `com` in the polygon of the tarsi on the ground of
/// `legs`, where it is and moved by `ahead` (world x, y, mm).
fn margins_on<'a>(
    legs: impl Iterator<Item = &'a LegState>,
    com: DVec3,
    ahead: (f64, f64),
) -> (f64, f64) {
    let mut stance = [(0.0, 0.0); 6];
    let mut n_stance = 0;
    for l in legs.filter(|l| l.contact) {
        stance[n_stance] = (l.world.x, l.world.y);
        n_stance += 1;
    }
    let mut hull = [(0.0, 0.0); 6];
    let n = body::convex_hull(&stance[..n_stance], &mut hull);
    (
        body::hull_margin((com.x, com.y), &hull[..n]),
        body::hull_margin((com.x + ahead.0, com.y + ahead.1), &hull[..n]),
    )
}

/// A standard normal deviate, approximated by the sum of four uniform ones (Irwin–Hall;
/// bounded at ±3.5): cheap, and the same bits on every platform.
fn gauss(rng: &mut SplitMix64) -> f64 {
    let sum = rng.next_f64() + rng.next_f64() + rng.next_f64() + rng.next_f64();
    (sum - 2.0) * 1.732_050_807_568_877_2
}

/// The power → return change: the height filter is rectified and the tarsus leaves the ground.
/// True if it was on the ground (a lift-off, PEP).
fn lift_off(leg: &mut LegState) -> bool {
    leg.stroke = Stroke::Return;
    leg.yielded = false;
    leg.climb = 0.0;
    leg.reach_ahead = 0.0;
    leg.filters.rectify_for_lift_off();
    let was_down = leg.contact;
    if was_down {
        leg.contact = false;
        leg.lift_level = leg.pos.z;
    } else {
        // A leg already off the ground (searching below its lift-off level, in a hole) steps
        // again from where it is, not from above.
        leg.lift_level = min(leg.lift_level, leg.pos.z);
    }
    was_down
}

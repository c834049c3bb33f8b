//! # carausius-sim: the walking model of Müller-Wilm, Cruse, Dean et al. (1992)
//!
//! A six-legged stick insect (*Carausius morosus*) with three-joint legs of natural geometry.
//! Its gait is not programmed: each leg has its own step generator, a relaxation oscillator in
//! tarsus coordinates ([`step_generator`]), whose thresholds are shifted by signals from its
//! neighbours ([`coordination`]); joint angles come from closed-form inverse kinematics of the
//! tarsus ([`geometry`]); body height, pitch and roll result from spring-like height control in
//! the stance legs ([`body`]) over the ground ([`terrain`]). A [`Scenario`] holds everything that
//! determines a run, a [`Simulation`] steps it, a [`Trace`] records it and [`metrics`] measure it;
//! [`link`] writes a scenario as a URL fragment and reads it back, [`presets`] holds the paper's
//! figures as scenarios.
//!
//! U. Müller-Wilm, H. Cruse, J. Dean, H.-J. Weidemann, J. Eltze, F. Pfeiffer (1992). Kinematic
//! model of a stick insect as an example of a six-legged walking system. *Adaptive Behavior*
//! 1(2).
//!
//! No I/O, no web, no GPU: the crate runs natively and in WebAssembly, and gives the same bits
//! on both (fixed time step, seeded randomness, `libm` for every transcendental function;
//! square root and floor, exactly rounded by IEEE 754, from `std`).

pub mod amputation;
pub mod bench;
pub mod body;
pub mod controls;
pub mod coordination;
pub mod geometry;
pub mod link;
pub mod metrics;
pub mod minmax;
pub mod order;
pub mod presets;
pub mod rng;
pub mod scenario;
pub mod simulation;
pub mod step_generator;
pub mod stream;
pub mod sweep;
mod tagged;
pub mod terrain;
pub mod trace;

pub use geometry::{Geometry, JointAngles, LegId};
pub use metrics::GaitMetrics;
pub use scenario::{Change, Hold, Intervention, Scenario, ScenarioError, StartPosture};
pub use simulation::{EventKind, Simulation, StartError, StepEvent, Wait};
pub use terrain::Terrain;
pub use trace::{Sample, Trace};

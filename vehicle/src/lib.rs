//! Vehicle plant physics for pathfmu (pure Rust, no C symbols).
//!
//! Two models behind one [`Plant`]:
//! - `model = 1` ([`ModelKind::SingleTrack`]): the paper's single-track model, eq. (1)–(4),
//!   linear tyres Cf, Cr, ground-frame pose ([`single_track`]);
//! - `model = 2` ([`ModelKind::TwoTrack`], default): planar two-track body, four wheel-spin
//!   states, MF 5.2 (PAC2002) combined-slip tyres with relaxation, lagged load transfer, drag,
//!   rolling resistance, grade ([`two_track`], [`tyre`]).
//!
//! Both share the actuators ([`actuators`]: dead time, lag, rate and angle limit) and fixed
//! substeps ([`integrator`]: the explicit midpoint rule by default, classical RK4 with
//! `integrator = 1`).
//! Equations, parameters and verification: `docs/plant.md`.
#![deny(unsafe_code)]

pub mod actuators;
pub mod chassis;
pub mod drivetrain;
pub mod fast_math;
pub mod integrator;
pub mod load_transfer;
pub mod params;
pub mod plant;
pub mod plant_io;
pub mod single_track;
pub mod two_track;
pub mod tyre;

pub use params::{G, Integrator, ModelKind, ParamError, PlantParams};
pub use plant::{Plant, PlantInputs, PlantOutputs, StateError, StepError};
pub use tyre::TyreParams;

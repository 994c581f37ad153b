//! Path-following controller maths for pathfmu (pure Rust, no C symbols).
#![deny(unsafe_code)]

pub mod aware;
pub mod controller;
pub mod feedforward;
pub mod gains;
pub mod limits;
pub mod lmi;
pub mod lqr;
pub mod params;
pub mod path;
pub mod rbf_smc;
pub mod smc;
pub mod speed_profile;
pub mod stanley;

pub use controller::{Command, ControlError, Measurement, PathController};
pub use params::{ControllerKind, ControllerParams, ParamError};
pub use path::{Path, PathError};

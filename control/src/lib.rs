//! Path-following controller maths for pathfmu (pure Rust, no C symbols).
//!
//! Module map (the controller of the paper's Fig. 3, its two loops and their design):
//! - [`params`]: every controller parameter as plain data, which controller reads which, their
//!   validation (of what the selected controller reads) and the parameter groups of the
//!   components;
//! - [`design`]: parameters + path → a ready [`PathController`]; the only caller of the LMI
//!   synthesis and the LQR design;
//! - [`controller`]: [`PathController`], one sample = projection → references → lateral and
//!   longitudinal laws; its saved state;
//! - [`signals`]: the controller's [`Measurement`] and [`Command`];
//! - [`lateral`]: feedforward (eq. 7–9), the feedback laws (LMI-scheduled eq. 36, LQR, Stanley)
//!   behind [`lateral::LateralLaw`], speed scheduling (eq. 18–19, 22, 36), limits (eq. 37–39);
//! - [`longitudinal`]: safe speed profile (eq. 51–57), sliding surface (eq. 44), RBF-SMC
//!   (eq. 40–50), exponential reaching (eq. 58);
//! - [`model`]: the error model (eq. 11–13) and steady-state cornering (eq. 5–6) the designs share;
//! - [`eigen`], [`expm`]: eigenvalues with bounded work, the matrix exponential of the exact
//!   zero-order holds;
//! - [`lmi`]: the robust LMI synthesis (Sect. 3.2, eq. 14–36, errata 4–14), verified a posteriori;
//! - [`path`]: the reference path: samples, interpolation, projection (eq. 10), readers.
#![deny(unsafe_code)]

pub mod aware;
pub mod controller;
pub mod design;
pub mod eigen;
pub mod expm;
pub mod lateral;
pub mod lmi;
pub mod longitudinal;
pub mod model;
pub mod params;
pub mod path;
pub mod signals;

pub use controller::{ControlError, PathController};
pub use design::{Design, DesignError, DesignOptions};
pub use params::{ControllerKind, ControllerParams, ParamError};
pub use path::{Path, PathError};
pub use signals::{Command, Measurement};

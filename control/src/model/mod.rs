//! The single-track models that several designs share: the path-following error model
//! (eq. 11–13, [`error_model`]) and steady-state cornering (eq. 5–6, [`steady_state`]).

pub mod actuator;
pub mod error_model;
pub mod steady_state;

/// Gravitational acceleration g \[m/s²\].
pub const G_ACC: f64 = 9.81;

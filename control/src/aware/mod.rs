//! The actuator-aware robust lateral design (issue 11): the controller's own copy of the
//! steering actuator, the inverse-model feedforward with steady-state-compensated reference
//! states, and the online cornering-stiffness estimate.

pub mod actuator;
pub mod certificate;
pub mod design_model;
pub mod estimator;
pub mod inversion;
pub mod sampled;
pub mod synthesis;

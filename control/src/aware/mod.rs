//! The actuator-aware robust design of controllers 1 and 2 (`lateral_design = 2`, issue 11):
//! the design model (the error model in deviations from the reference, with the integral of e_y
//! and the steering actuator the controller is told about, [`design_model`]), the two-step H∞
//! synthesis over the uncertainty box and the triangle speed polytope ([`synthesis`]), and its
//! a-posteriori verification ([`certificate`], [`sampled`], [`radius`]). The law it designs runs in
//! [`crate::lateral::aware`].

pub mod blocks;
pub mod certificate;
pub mod design_model;
pub mod radius;
pub mod sampled;
pub mod synthesis;
mod vertex_lmi;

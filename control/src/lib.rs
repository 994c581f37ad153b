//! Path-following controller maths for pathfmu (pure Rust, no C symbols).
#![deny(unsafe_code)]

pub mod gains;
pub mod lmi;

//! Vehicle plant physics for pathfmu (pure Rust, no C symbols).
#![deny(unsafe_code)]

//! `PathController`: the paper's integrated path-following controller (and the baselines) as an
//! FMI 2.0 Co-Simulation FMU.
//!
//! This crate holds only the interface declaration ([`declaration`]) and the glue to the `control`
//! crate ([`model`]): the robust gains are synthesised (clarabel SDP, verified a posteriori) at
//! `fmi2ExitInitializationMode` from the FMU's parameters.

pub mod declaration;
pub mod model;

pub use model::ControllerModel;

fmi2::export_fmi2!(ControllerModel);

/// The generated `modelDescription.xml`.
pub fn model_description_xml() -> &'static str {
    &<ControllerModel as fmi2::CoSimModel>::interface().xml
}

//! `VehiclePlant`: the vehicle plant as an FMI 2.0 Co-Simulation FMU.
//!
//! This crate holds only the FMU's interface declaration ([`declaration`]) and the glue between
//! the FMI layer and the `vehicle` crate ([`model`]); the physics lives in `vehicle`, the FMI
//! machinery in `fmi2`.

pub mod declaration;
pub mod model;

pub use model::PlantModel;

fmi2::export_fmi2!(PlantModel);

/// The generated `modelDescription.xml`.
pub fn model_description_xml() -> &'static str {
    &<PlantModel as fmi2::CoSimModel>::interface().xml
}

//! `VehiclePlant`: the vehicle plant as an FMI 2.0 Co-Simulation FMU.
//!
//! This crate holds only the FMU's interface declaration ([`declaration`]) and the glue between
//! the FMI layer and the `vehicle` crate ([`model`]); the physics lives in `vehicle`, the FMI
//! machinery in `fmi2`.

pub mod declaration;
pub mod model;

pub use model::PlantModel;

fmi2::export_fmi2!(PlantModel);

/// All Rust allocations of the FMU: the system allocator, except that the runtime's lazily
/// created process-wide buffers live in library memory and go away with an unload.
#[global_allocator]
static ALLOCATOR: fmi2::abi::LibraryAllocator = fmi2::abi::LibraryAllocator;

/// The generated `modelDescription.xml`.
pub fn model_description_xml() -> String {
    <PlantModel as fmi2::CoSimModel>::interface().xml
}

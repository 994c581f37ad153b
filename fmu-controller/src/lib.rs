//! `PathController`: the paper's integrated path-following controller (and the baselines) as an
//! FMI 2.0 Co-Simulation FMU.
//!
//! This crate holds only the interface declaration ([`declaration`]) and the glue to the `control`
//! crate ([`model`]): the robust gains are synthesised (clarabel SDP, verified a posteriori) at
//! `fmi2ExitInitializationMode` from the FMU's parameters.

pub mod declaration;
pub mod late;
pub mod model;

pub use model::ControllerModel;

fmi2::export_fmi2!(ControllerModel);

/// All Rust allocations of the FMU: the system allocator, except that the runtime's lazily
/// created process-wide buffers live in library memory and go away with an unload.
#[global_allocator]
static ALLOCATOR: fmi2::abi::LibraryAllocator = fmi2::abi::LibraryAllocator;

/// The generated `modelDescription.xml`.
pub fn model_description_xml() -> String {
    <ControllerModel as fmi2::CoSimModel>::interface().xml
}

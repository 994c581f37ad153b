//! Generic FMI 2.0 Co-Simulation export layer, written once and used by every pathfmu FMU.
//!
//! - [`state_machine`]: the call-sequence state machine as data (allowed states per function).
//! - [`logger`]: messages through the importer's callback, with `"%s"` as the format.
//! - [`values`]: instance storage derived from the declaration (start values, typed access).
//! - [`model`]: what an FMU crate implements ([`CoSimModel`]) and what it sees ([`Context`]).
//! - [`instance`]: the safe implementation of every FMI function for one instance of a
//!   [`CoSimModel`] (lifecycle, get/set, stepping, FMU state, status queries).
//! - [`clock`]: the communication-time bookkeeping (`t = time base + n · h`, never summed).
//! - [`fmu_state`]: FMU state snapshots and their versioned, pointer-free byte format.
//! - [`uri`]: `fmuResourceLocation` parsing.
//! - [`interface`]: the interface (declaration, GUID, XML) a loaded library shares between its
//!   instances, released when the library is unloaded.
//! - [`exported`]: the table of an FMU's 34 exported functions (for in-process drivers).
//! - [`abi`]: the only module with `unsafe`: pointer checks, slices, `catch_unwind` at every
//!   exported function, and the FMU's global allocator (`abi::LibraryAllocator`: the runtime's
//!   lazily built buffers live in library memory). [`export_fmi2!`] generates the 34
//!   `#[no_mangle]` functions of an FMU and its unload hook.
//! - `testing` (cargo feature `testing`): one in-process driver for tests, calling the exported
//!   functions of the FMU linked into the test binary.
//!
//! An FMU built on this layer can be loaded and unloaded any number of times (fmpy's
//! `simulate_fmu` loads a fresh copy per call): an unload leaves no memory and no thread behind.
//!
//! Every module but [`abi`] forbids `unsafe` code (`#![forbid(unsafe_code)]` in each file; the
//! crate root denies it).

#![deny(unsafe_code)]

#[allow(unsafe_code)]
pub mod abi;
pub mod clock;
mod export;
pub mod exported;
pub mod fmu_state;
pub mod instance;
pub mod interface;
pub mod logger;
pub mod model;
pub mod state_machine;
pub mod status;
pub mod uri;
pub mod values;

#[cfg(feature = "testing")]
pub use abi::testing;
pub use exported::{ExportedModel, Functions};
pub use fmi_sys::fmi2 as sys;
pub use interface::{Interface, InterfaceCell};
pub use logger::{Logger, STANDARD_LOG_CATEGORIES};
pub use model::{CoSimModel, Context, ModelError, StepLimit};
pub use state_machine::{Function, MachineState};
pub use status::Status;
pub use values::{Value, Values};

#[doc(hidden)]
pub use model_description;

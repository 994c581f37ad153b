//! What an FMU crate implements: a [`CoSimModel`] over its declaration.

#![forbid(unsafe_code)]

use crate::Status;
pub use crate::interface::Interface;
use crate::logger::Logger;
use crate::values::Values;
use model_description::ModelInfo;
use std::path::Path;

/// What the model sees of its instance besides the values.
pub struct Context<'a> {
    /// The instance name given to `fmi2Instantiate`.
    pub instance_name: &'a str,
    /// The resource directory, if the importer gave a usable `fmuResourceLocation`.
    pub resource_dir: Option<&'a Path>,
    /// The instance's logger.
    pub logger: &'a Logger,
}

/// A failed model computation: the status to return and the message to log.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelError {
    /// `Discard` (step rejected, state as before; the master may retry or stop), `Error` or `Fatal`.
    pub status: Status,
    /// What went wrong, with the values seen.
    pub message: String,
    /// With `Discard` from `fmi2DoStep`: the model wants the simulation to end
    /// (`fmi2GetBooleanStatus(fmi2Terminated)` answers true).
    pub terminate: bool,
}

impl ModelError {
    /// An `fmi2Error` with a message.
    pub fn error(message: impl Into<String>) -> Self {
        ModelError {
            status: Status::Error,
            message: message.into(),
            terminate: false,
        }
    }
    /// An `fmi2Discard` with a message (state unchanged by the failed call).
    pub fn discard(message: impl Into<String>) -> Self {
        ModelError {
            status: Status::Discard,
            message: message.into(),
            terminate: false,
        }
    }
    /// An `fmi2Discard` that also asks the master to terminate (e.g. end of the path).
    pub fn terminate(message: impl Into<String>) -> Self {
        ModelError {
            status: Status::Discard,
            message: message.into(),
            terminate: true,
        }
    }
}

/// A Co-Simulation model. The export layer owns the [`Values`] (derived from the declaration)
/// and calls these hooks at the matching points of the FMI call sequence.
pub trait CoSimModel: Sized + Send + 'static {
    /// The FMU's declaration, from which the layer derives variables, start values, XML and
    /// GUID (once per loaded library; see [`InterfaceCell`](crate::interface::InterfaceCell)).
    fn model_info() -> ModelInfo;

    /// The interface derived from [`model_info`](Self::model_info), built anew on each call
    /// (for tools and tests; the exported functions share one per loaded library).
    fn interface() -> Interface {
        Interface::new(Self::model_info())
    }

    /// Creates the model at `fmi2Instantiate` and `fmi2Reset`; values are at their start values.
    fn instantiate(values: &Values, ctx: &Context<'_>) -> Result<Self, String>;

    /// Updates outputs/calculated values that a `fmi2Get*` in initialization mode should see,
    /// from the current parameters and inputs. Default: nothing.
    fn initialization_outputs(&mut self, _values: &mut Values, _ctx: &Context<'_>) {}

    /// `fmi2ExitInitializationMode`: validate parameters, build the model, compute calculated
    /// parameters and initial outputs.
    fn exit_initialization(
        &mut self,
        values: &mut Values,
        ctx: &Context<'_>,
    ) -> Result<(), ModelError>;

    /// `fmi2DoStep` from `t` to `t + h` with the inputs in `values`; writes outputs into `values`.
    /// On `Err`, the model must leave its state as before the call (the layer restores `values`).
    fn do_step(
        &mut self,
        values: &mut Values,
        t: f64,
        h: f64,
        ctx: &Context<'_>,
    ) -> Result<(), ModelError>;

    /// A tunable parameter `vr` was set after initialization (the new value is in `values`).
    /// Returning `Err` rejects the change (the layer restores the old value).
    fn tunable_changed(
        &mut self,
        _values: &Values,
        _vr: u32,
        _ctx: &Context<'_>,
    ) -> Result<(), String> {
        Ok(())
    }

    /// Appends the model's internal state (beyond `values`) for an FMU state snapshot.
    fn save_state(&self, out: &mut Vec<u8>);

    /// Restores from [`CoSimModel::save_state`] bytes; `values` are the snapshot's values and
    /// `initialized` tells whether the snapshot was taken after initialization. On `Err` the
    /// model must be unchanged.
    fn restore_state(
        &mut self,
        values: &Values,
        initialized: bool,
        data: &[u8],
        ctx: &Context<'_>,
    ) -> Result<(), String>;
}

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

/// The largest communication step size `h` a model accepts per `fmi2DoStep`, so that the work
/// of one call is bounded whatever the master passes (a master that passes milliseconds for
/// seconds must get an error, not a call that runs for hours). Above it `fmi2DoStep` returns
/// `fmi2Error` naming `h` and the limit, and the instance stays as it was.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepLimit {
    /// No limit beyond `h` being finite and positive.
    Unlimited,
    /// A fixed limit in seconds.
    Fixed(f64),
    /// The current value (seconds) of the Real parameter with this value reference, so that a
    /// user can raise or lower the limit; read at every `fmi2DoStep` (a tunable parameter's new
    /// value applies from the next step).
    Parameter(u32),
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

    /// The largest communication step the model accepts (see [`StepLimit`]). Default: no limit.
    /// A [`StepLimit::Parameter`] must name a Real parameter of the declaration, else
    /// `fmi2Instantiate` fails with that reason.
    fn step_limit() -> StepLimit {
        StepLimit::Unlimited
    }

    /// Run when the library is unloaded (after the interface is released): frees what the
    /// model keeps process-wide, e.g. caches in statics, so that load/unload cycles leave no
    /// memory behind. Must not assume any instance exists. Default: nothing.
    fn unload() {}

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

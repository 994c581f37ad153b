//! The safe implementation of every FMI 2.0 Co-Simulation function for one instance.
//!
//! The ABI layer ([`crate::abi`]) turns raw pointers into slices and strings and calls these
//! methods; everything here is safe Rust. Every method first checks the call-sequence table; an
//! illegal call or an invalid argument is logged and returns `fmi2Error` without changing
//! anything (the instance stays usable). A failed computation (`fmi2ExitInitializationMode`,
//! `fmi2DoStep`) moves the instance to the `error` state as the standard prescribes, from which
//! `fmi2Reset`, `fmi2SetFMUstate` or `fmi2FreeInstance` recover.
//!
//! Files: `mod.rs` the instance, its creation and the call-sequence check; `lifecycle.rs`
//! setup, initialization, terminate, reset; `get.rs` `fmi2Get*`; `set.rs` `fmi2Set*` (validate
//! every value, then apply); `step.rs` `fmi2DoStep`; `state.rs` FMU state snapshot and restore;
//! `status.rs` the status queries.

#![forbid(unsafe_code)]

mod get;
mod lifecycle;
mod set;
mod state;
mod status;
mod step;

pub use set::MAX_STRING_LEN;
pub(crate) use set::SetValue;
pub(crate) use status::{StatusAnswer, StatusKind};

use crate::Status;
use crate::clock::Clock;
use crate::interface::Interface;
use crate::logger::Logger;
use crate::model::{CoSimModel, Context, StepLimit};
use crate::state_machine::{Function, MachineState};
use crate::values::Values;
use model_description::{Causality, ScalarType};
use std::ffi::CString;
use std::path::PathBuf;
use std::sync::Arc;

/// One FMU instance.
pub(crate) struct Instance<M: CoSimModel> {
    /// The FMU's interface (shared with the library's other instances).
    pub(crate) iface: Arc<Interface>,
    /// Instance name from `fmi2Instantiate`.
    pub(crate) name: String,
    /// The instance's logger.
    pub(crate) logger: Logger,
    /// The resource directory resolved at `fmi2Instantiate`, if any.
    pub(crate) resource_dir: Option<PathBuf>,
    /// Current state-machine state.
    pub(crate) state: MachineState,
    /// Current values of every variable.
    pub(crate) values: Values,
    /// The model.
    pub(crate) model: M,
    /// Communication time.
    pub(crate) clock: Clock,
    /// Strings handed out by the last `fmi2GetString` (valid until the next call).
    pub(crate) string_out: Vec<CString>,
    /// Addresses of the FMU states this instance allocated and has not freed yet: only these
    /// are accepted by the FMU-state functions, and `fmi2FreeInstance` releases what is left.
    pub(crate) live_states: Vec<usize>,
}

/// A [`StepLimit::Parameter`] must name a Real parameter of the declaration.
fn check_step_limit<M: CoSimModel>(iface: &Interface) -> Result<(), String> {
    let StepLimit::Parameter(vr) = M::step_limit() else {
        return Ok(());
    };
    match iface.info.variable(vr) {
        Some(v) if v.scalar_type == ScalarType::Real && v.causality == Causality::Parameter => {
            Ok(())
        }
        _ => Err(format!(
            "the model's step limit names value reference {vr}, which is not a Real parameter \
             of {}",
            iface.info.model_name
        )),
    }
}

impl<M: CoSimModel> Instance<M> {
    /// `fmi2Instantiate` after the ABI checks (type, GUID, name); `Err` is logged by the caller.
    pub(crate) fn new(
        iface: Arc<Interface>,
        name: &str,
        logger: Logger,
        resource_dir: Option<PathBuf>,
    ) -> Result<Self, String> {
        if let Err(e) = check_step_limit::<M>(&iface) {
            logger.error(&format!("fmi2Instantiate: {e}"));
            return Err(e);
        }
        let values = Values::from_start(&iface.info);
        let model = {
            let ctx = Context {
                instance_name: name,
                resource_dir: resource_dir.as_deref(),
                logger: &logger,
            };
            M::instantiate(&values, &ctx)
                .inspect_err(|e| logger.error(&format!("fmi2Instantiate: {e}")))?
        };
        Ok(Instance {
            iface,
            name: name.to_string(),
            logger,
            resource_dir,
            state: MachineState::Instantiated,
            values,
            model,
            clock: Clock::default(),
            string_out: Vec::new(),
            live_states: Vec::new(),
        })
    }

    /// The FMU's interface.
    pub(crate) fn interface(&self) -> &Interface {
        &self.iface
    }

    /// What the model sees of the instance.
    pub(crate) fn ctx(&self) -> Context<'_> {
        Context {
            instance_name: &self.name,
            resource_dir: self.resource_dir.as_deref(),
            logger: &self.logger,
        }
    }

    /// The model, the values and the context at once (disjoint borrows, for the model's hooks).
    pub(crate) fn parts(&mut self) -> (&mut M, &mut Values, Context<'_>) {
        let ctx = Context {
            instance_name: &self.name,
            resource_dir: self.resource_dir.as_deref(),
            logger: &self.logger,
        };
        (&mut self.model, &mut self.values, ctx)
    }

    /// Logs an error and returns `fmi2Error`.
    pub(crate) fn fail(&self, msg: &str) -> Status {
        self.logger.error(msg);
        Status::Error
    }

    /// The call-sequence check: `Err(fmi2Error)` (logged) when `f` is illegal in the current state.
    pub(crate) fn check(&self, f: Function) -> Result<(), Status> {
        if f.allowed_in(self.state) {
            Ok(())
        } else {
            Err(self.fail(&format!(
                "{}: illegal call sequence: not allowed in state {}",
                f.c_name(),
                self.state.name()
            )))
        }
    }

    /// `fmi2SetDebugLogging`.
    pub(crate) fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        if let Err(s) = self.check(Function::SetDebugLogging) {
            return s;
        }
        match self.logger.set_debug_logging(on, categories) {
            Ok(()) => Status::Ok,
            Err(e) => self.fail(&format!("fmi2SetDebugLogging: {e}")),
        }
    }

    /// Unsupported optional functions: logged error.
    pub(crate) fn unsupported(&mut self, f: Function, why: &str) -> Status {
        if let Err(s) = self.check(f) {
            return s;
        }
        self.fail(&format!("{}: not supported ({why})", f.c_name()))
    }

    /// After a caught panic: fatal, logged.
    pub(crate) fn fatal(&mut self, f: Function, what: &str) -> Status {
        self.state = MachineState::Fatal;
        self.logger.log(
            Status::Fatal,
            "logStatusFatal",
            &format!("{}: internal error (panic): {what}", f.c_name()),
        );
        Status::Fatal
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ModelError;
    use model_description::{DefaultExperiment, ModelInfo, Variable};

    /// A model whose step limit names value reference `VR` (0: a Real parameter, 1: a Real
    /// output, 2: an Integer parameter, 3: none).
    struct Limited<const VR: u32>;

    impl<const VR: u32> CoSimModel for Limited<VR> {
        fn model_info() -> ModelInfo {
            ModelInfo::from_handles(
                "Limited",
                "Limited",
                "step limit declaration test",
                "0.1",
                crate::STANDARD_LOG_CATEGORIES.to_vec(),
                DefaultExperiment {
                    start_time: 0.0,
                    stop_time: 1.0,
                    tolerance: 1e-6,
                    step_size: 0.1,
                },
                &[0u32, 1, 2],
                |i| match i {
                    0 => Variable::parameter("h_max", 1.0, "s", "limit"),
                    1 => Variable::output("y", "1", "output"),
                    _ => Variable::parameter_integer("n", 1, "integer"),
                },
            )
            .expect("valid declaration")
        }
        fn step_limit() -> StepLimit {
            StepLimit::Parameter(VR)
        }
        fn instantiate(_: &Values, _: &Context<'_>) -> Result<Self, String> {
            Ok(Limited)
        }
        fn exit_initialization(
            &mut self,
            _: &mut Values,
            _: &Context<'_>,
        ) -> Result<(), ModelError> {
            Ok(())
        }
        fn do_step(
            &mut self,
            _: &mut Values,
            _: f64,
            _: f64,
            _: &Context<'_>,
        ) -> Result<(), ModelError> {
            Ok(())
        }
        fn save_state(&self, _: &mut Vec<u8>) {}
        fn restore_state(
            &mut self,
            _: &Values,
            _: bool,
            _: &[u8],
            _: &Context<'_>,
        ) -> Result<(), String> {
            Ok(())
        }
    }

    fn instantiate<M: CoSimModel>() -> Result<Instance<M>, String> {
        Instance::<M>::new(Arc::new(M::interface()), "limited", Logger::silent(), None)
    }

    #[test]
    fn a_step_limit_must_name_a_real_parameter() {
        assert!(instantiate::<Limited<0>>().is_ok());
        for e in [
            instantiate::<Limited<1>>().err(),
            instantiate::<Limited<2>>().err(),
            instantiate::<Limited<3>>().err(),
        ] {
            let e = e.expect("refused");
            assert!(
                e.contains("which is not a Real parameter of Limited"),
                "{e}"
            );
        }
    }
}

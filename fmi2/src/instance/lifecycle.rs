//! `fmi2SetupExperiment`, `fmi2EnterInitializationMode`, `fmi2ExitInitializationMode`,
//! `fmi2Terminate` and `fmi2Reset`.

#![forbid(unsafe_code)]

use super::Instance;
use crate::Status;
use crate::clock::Clock;
use crate::model::CoSimModel;
use crate::state_machine::{Function, MachineState};
use crate::values::Values;

impl<M: CoSimModel> Instance<M> {
    /// `fmi2SetupExperiment`.
    pub(crate) fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Status {
        if let Err(s) = self.check(Function::SetupExperiment) {
            return s;
        }
        if !start.is_finite() {
            return self.fail(&format!(
                "fmi2SetupExperiment: startTime must be finite, got {start}"
            ));
        }
        if let Some(t) = tolerance
            && !(t.is_finite() && t > 0.0)
        {
            return self.fail(&format!(
                "fmi2SetupExperiment: tolerance must be finite and > 0, got {t}"
            ));
        }
        if let Some(s) = stop
            && !(s.is_finite() && s >= start)
        {
            return self.fail(&format!(
                "fmi2SetupExperiment: stopTime must be finite and >= startTime {start}, got {s}"
            ));
        }
        self.clock = Clock::starting_at(start, stop);
        self.logger
            .call(|| format!("fmi2SetupExperiment: startTime {start}, stopTime {stop:?}"));
        Status::Ok
    }

    /// `fmi2EnterInitializationMode`.
    pub(crate) fn enter_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.check(Function::EnterInitializationMode) {
            return s;
        }
        self.state = MachineState::InitializationMode;
        Status::Ok
    }

    /// `fmi2ExitInitializationMode`: the model validates and builds itself; on failure the
    /// instance enters the error state.
    pub(crate) fn exit_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.check(Function::ExitInitializationMode) {
            return s;
        }
        let mut values = self.values.clone();
        let (model, _, ctx) = self.parts();
        match model.exit_initialization(&mut values, &ctx) {
            Ok(()) => {
                self.values = values;
                self.state = MachineState::StepComplete;
                Status::Ok
            }
            Err(e) => {
                let status = e.status.max(Status::Error);
                self.logger.log(
                    status,
                    "logStatusError",
                    &format!("fmi2ExitInitializationMode: {}", e.message),
                );
                self.state = if status == Status::Fatal {
                    MachineState::Fatal
                } else {
                    MachineState::Error
                };
                status
            }
        }
    }

    /// `fmi2Terminate`.
    pub(crate) fn terminate(&mut self) -> Status {
        if let Err(s) = self.check(Function::Terminate) {
            return s;
        }
        self.state = MachineState::Terminated;
        Status::Ok
    }

    /// `fmi2Reset`: back to the just-instantiated state with start values.
    pub(crate) fn reset(&mut self) -> Status {
        if let Err(s) = self.check(Function::Reset) {
            return s;
        }
        let values = Values::from_start(&self.iface.info);
        let model = match M::instantiate(&values, &self.ctx()) {
            Ok(m) => m,
            Err(e) => return self.fail(&format!("fmi2Reset: {e}")),
        };
        self.values = values;
        self.model = model;
        self.clock = Clock::default();
        self.state = MachineState::Instantiated;
        self.string_out.clear();
        Status::Ok
    }
}

//! `fmi2DoStep`: the arguments are checked against the clock (communication point, step size,
//! stop time) and the model's step limit ([`StepLimit`]) before the model runs; a step whose outputs are not finite is an error of the
//! computation; a model error enters `stepFailed` (Discard), `error` or `fatal`.

#![forbid(unsafe_code)]

use super::Instance;
use crate::Status;
use crate::model::{CoSimModel, ModelError, StepLimit};
use crate::state_machine::{Function, MachineState};
use crate::values::{Value, Values};

impl<M: CoSimModel> Instance<M> {
    /// `fmi2DoStep` from `t` by `h`.
    pub(crate) fn do_step(&mut self, t: f64, h: f64) -> Status {
        if let Err(s) = self.check(Function::DoStep) {
            return s;
        }
        if let Err(s) = self.check_step(t, h) {
            return s;
        }
        let now = self.clock.time();
        let mut values = self.values.clone();
        let (model, _, ctx) = self.parts();
        match model.do_step(&mut values, now, h, &ctx) {
            Ok(()) => self.finish_step(values, now, h),
            Err(e) => self.failed_step(e, now),
        }
    }

    /// The argument checks (a logged `fmi2Error` changes nothing).
    fn check_step(&self, t: f64, h: f64) -> Result<(), Status> {
        let now = self.clock.time();
        let tol = self.clock.tolerance();
        if !t.is_finite() || (t - now).abs() > tol {
            return Err(self.fail(&format!(
                "fmi2DoStep: currentCommunicationPoint {t} does not match the FMU time {now}"
            )));
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(self.fail(&format!(
                "fmi2DoStep: communicationStepSize must be finite and > 0, got {h}"
            )));
        }
        if let Some(stop) = self.clock.stop_time
            && now + h > stop + tol
        {
            return Err(self.fail(&format!(
                "fmi2DoStep: step to {} would pass stopTime {stop}",
                now + h
            )));
        }
        if !self.clock.step_end(h).is_finite() {
            return Err(self.fail(&format!(
                "fmi2DoStep: the step from {now} by {h} ends at a non-finite time"
            )));
        }
        if let Some((limit, source)) = self.step_limit()
            && h > limit
        {
            return Err(self.fail(&format!(
                "fmi2DoStep: communicationStepSize {h} s exceeds the largest step this FMU \
                 accepts, {limit} s ({source}); take smaller steps"
            )));
        }
        Ok(())
    }

    /// The model's current step limit and where it comes from (None: unlimited).
    fn step_limit(&self) -> Option<(f64, String)> {
        match M::step_limit() {
            StepLimit::Unlimited => None,
            StepLimit::Fixed(limit) => Some((limit, "fixed by the FMU".to_string())),
            StepLimit::Parameter(vr) => {
                let name = &self.iface.info.variables[vr as usize].name;
                let limit = self.values.real(vr);
                Some((limit, format!("parameter '{name}'")))
            }
        }
    }

    /// After the model's successful step: commit, unless an output is not finite (never
    /// reported with fmi2OK; the model has advanced, so this is an error of the computation).
    fn finish_step(&mut self, values: Values, now: f64, h: f64) -> Status {
        let bad = self
            .iface
            .info
            .variables
            .iter()
            .zip(values.slots())
            .find_map(|(var, v)| match v {
                Value::Real(x) if !x.is_finite() => Some((var.name.as_str(), *x)),
                _ => None,
            });
        if let Some((name, x)) = bad {
            self.logger.error(&format!(
                "fmi2DoStep at t = {now}: the model computed {name} = {x}; the instance is in the error state"
            ));
            self.clock.last_successful_time = now;
            self.state = MachineState::Error;
            return Status::Error;
        }
        self.values = values;
        self.clock.advance(h);
        Status::Ok
    }

    /// The model refused the step: logged, and the state the status prescribes.
    fn failed_step(&mut self, e: ModelError, now: f64) -> Status {
        let cat = if e.status == Status::Discard {
            "logStatusDiscard"
        } else {
            "logStatusError"
        };
        self.logger.log(
            e.status,
            cat,
            &format!("fmi2DoStep at t = {now}: {}", e.message),
        );
        self.clock.last_successful_time = now;
        self.clock.terminate = e.terminate;
        self.state = match e.status {
            Status::Discard => MachineState::StepFailed,
            Status::Fatal => MachineState::Fatal,
            _ => MachineState::Error,
        };
        e.status.max(Status::Discard)
    }
}

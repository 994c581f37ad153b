//! The safe implementation of every FMI 2.0 Co-Simulation function for one instance.
//!
//! The ABI layer (`abi.rs`) turns raw pointers into slices and strings and calls these methods;
//! everything here is safe Rust. Every method first checks the call-sequence table; an illegal
//! call or an invalid argument is logged and returns `fmi2Error` without changing anything
//! (the instance stays usable). A failed computation (`fmi2ExitInitializationMode`,
//! `fmi2DoStep`) moves the instance to the `error` state as the standard prescribes, from which
//! `fmi2Reset`, `fmi2SetFMUstate` or `fmi2FreeInstance` recover.

use crate::Status;
use crate::fmu_state::{Clock, Snapshot};
use crate::interface::Interface;
use crate::logger::Logger;
use crate::model::{CoSimModel, Context};
use crate::state_machine::{Function, MachineState};
use crate::values::{Value, Values};
use model_description::{ScalarType, Variable};
use std::ffi::CString;
use std::path::PathBuf;
use std::sync::Arc;

/// Longest string accepted by `fmi2SetString` (bytes).
pub const MAX_STRING_LEN: usize = 1 << 16;

/// `fmi2StatusKind` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StatusKind {
    /// `fmi2DoStepStatus`
    DoStep,
    /// `fmi2PendingStatus`
    Pending,
    /// `fmi2LastSuccessfulTime`
    LastSuccessfulTime,
    /// `fmi2Terminated`
    Terminated,
}

impl StatusKind {
    /// From the raw `fmi2StatusKind`.
    pub fn from_raw(k: u32) -> Option<StatusKind> {
        match k {
            0 => Some(StatusKind::DoStep),
            1 => Some(StatusKind::Pending),
            2 => Some(StatusKind::LastSuccessfulTime),
            3 => Some(StatusKind::Terminated),
            _ => None,
        }
    }
}

/// One FMU instance.
pub struct Instance<M: CoSimModel> {
    /// The FMU's interface (shared with the library's other instances).
    iface: Arc<Interface>,
    /// Instance name from `fmi2Instantiate`.
    pub name: String,
    /// The instance's logger.
    pub logger: Logger,
    resource_dir: Option<PathBuf>,
    /// Current state-machine state.
    pub state: MachineState,
    values: Values,
    model: M,
    clock: Clock,
    /// Strings handed out by the last `fmi2GetString` (valid until the next call).
    pub string_out: Vec<CString>,
    /// Addresses of the FMU states this instance allocated and has not freed yet: only these
    /// are accepted by the FMU-state functions, and `fmi2FreeInstance` releases what is left.
    pub live_states: Vec<usize>,
}

/// A value to set, already converted from C.
pub enum SetValue<'a> {
    /// Real
    Real(f64),
    /// Integer
    Integer(i32),
    /// Boolean
    Boolean(bool),
    /// String (UTF-8 checked by the caller)
    Str(&'a str),
}

fn type_name(t: ScalarType) -> &'static str {
    match t {
        ScalarType::Real => "Real",
        ScalarType::Integer => "Integer",
        ScalarType::Boolean => "Boolean",
        ScalarType::String => "String",
    }
}

impl<M: CoSimModel> Instance<M> {
    /// The FMU's interface.
    pub fn interface(&self) -> &Interface {
        &self.iface
    }

    /// `fmi2Instantiate` after the ABI checks (type, GUID, name); `Err` is logged by the caller.
    pub fn new(
        iface: Arc<Interface>,
        name: &str,
        logger: Logger,
        resource_dir: Option<PathBuf>,
    ) -> Result<Self, String> {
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

    fn ctx(&self) -> Context<'_> {
        Context {
            instance_name: &self.name,
            resource_dir: self.resource_dir.as_deref(),
            logger: &self.logger,
        }
    }

    /// Logs an error and returns `fmi2Error`.
    pub fn fail(&self, msg: &str) -> Status {
        self.logger.error(msg);
        Status::Error
    }

    /// The call-sequence check: `Err(fmi2Error)` (logged) when `f` is illegal in the current state.
    pub fn check(&self, f: Function) -> Result<(), Status> {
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

    /// Current communication time.
    pub fn time(&self) -> f64 {
        self.clock.time()
    }

    /// Current values (tests, state inspection).
    pub fn values(&self) -> &Values {
        &self.values
    }

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        if let Err(s) = self.check(Function::SetDebugLogging) {
            return s;
        }
        match self.logger.set_debug_logging(on, categories) {
            Ok(()) => Status::Ok,
            Err(e) => self.fail(&format!("fmi2SetDebugLogging: {e}")),
        }
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(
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
        self.clock = Clock {
            start_time: start,
            time_base: start,
            last_successful_time: start,
            stop_time: stop,
            ..Clock::default()
        };
        self.logger
            .call(|| format!("fmi2SetupExperiment: startTime {start}, stopTime {stop:?}"));
        Status::Ok
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.check(Function::EnterInitializationMode) {
            return s;
        }
        self.state = MachineState::InitializationMode;
        Status::Ok
    }

    /// `fmi2ExitInitializationMode`: the model validates and builds itself; on failure the
    /// instance enters the error state.
    pub fn exit_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.check(Function::ExitInitializationMode) {
            return s;
        }
        let mut values = self.values.clone();
        let ctx = Context {
            instance_name: &self.name,
            resource_dir: self.resource_dir.as_deref(),
            logger: &self.logger,
        };
        match self.model.exit_initialization(&mut values, &ctx) {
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
    pub fn terminate(&mut self) -> Status {
        if let Err(s) = self.check(Function::Terminate) {
            return s;
        }
        self.state = MachineState::Terminated;
        Status::Ok
    }

    /// `fmi2Reset`: back to the just-instantiated state with start values.
    pub fn reset(&mut self) -> Status {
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

    fn variable(&self, f: Function, vr: u32, t: ScalarType) -> Result<&Variable, Status> {
        match self.iface.info.variable(vr) {
            None => Err(self.fail(&format!("{}: unknown value reference {vr}", f.c_name()))),
            Some(v) if v.scalar_type != t => Err(self.fail(&format!(
                "{}: value reference {vr} ('{}') is a {}, not a {}",
                f.c_name(),
                v.name,
                type_name(v.scalar_type),
                type_name(t)
            ))),
            Some(v) => Ok(v),
        }
    }

    fn refresh_init_outputs(&mut self) {
        if self.state == MachineState::InitializationMode {
            let ctx = Context {
                instance_name: &self.name,
                resource_dir: self.resource_dir.as_deref(),
                logger: &self.logger,
            };
            self.model.initialization_outputs(&mut self.values, &ctx);
        }
    }

    /// `fmi2Get*`: checks every value reference first, then calls `out(i, value)`.
    pub fn get(
        &mut self,
        f: Function,
        t: ScalarType,
        vrs: &[u32],
        mut out: impl FnMut(usize, &Value),
    ) -> Status {
        if let Err(s) = self.check(f) {
            return s;
        }
        for &vr in vrs {
            if let Err(s) = self.variable(f, vr, t) {
                return s;
            }
        }
        self.refresh_init_outputs();
        for (i, &vr) in vrs.iter().enumerate() {
            let v = self.values.get(vr).expect("checked value reference");
            out(i, v);
        }
        Status::Ok
    }

    /// `fmi2GetString`: fills `string_out` with the values (pointers stay valid until the next call).
    pub fn get_strings(&mut self, vrs: &[u32]) -> Status {
        let mut strings = Vec::with_capacity(vrs.len());
        let s = self.get(Function::GetString, ScalarType::String, vrs, |_, v| {
            if let Value::String(s) = v {
                // Interior NULs cannot be set through the C API; strip defensively.
                strings.push(CString::new(s.replace('\0', "")).expect("no NUL"));
            }
        });
        if s == Status::Ok {
            self.string_out = strings;
        }
        s
    }

    /// `fmi2Set*`: all values are validated (reference, type, causality/variability in this
    /// state, finiteness, declared range) before any is applied, so a rejected call changes nothing.
    pub fn set(
        &mut self,
        f: Function,
        t: ScalarType,
        vrs: &[u32],
        values: &[SetValue<'_>],
    ) -> Status {
        if let Err(s) = self.check(f) {
            return s;
        }
        let initialized = self.state == MachineState::StepComplete;
        for (&vr, val) in vrs.iter().zip(values) {
            let var = match self.variable(f, vr, t) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if !var.settable(initialized) {
                return self.fail(&format!(
                    "{}: '{}' ({:?} {:?}) cannot be set in state {}",
                    f.c_name(),
                    var.name,
                    var.causality,
                    var.variability,
                    self.state.name()
                ));
            }
            let x = match val {
                SetValue::Real(x) => {
                    if !x.is_finite() {
                        return self.fail(&format!(
                            "{}: '{}' must be finite, got {x}",
                            f.c_name(),
                            var.name
                        ));
                    }
                    Some(*x)
                }
                SetValue::Integer(i) => Some(f64::from(*i)),
                SetValue::Str(s) if s.len() > MAX_STRING_LEN => {
                    return self.fail(&format!(
                        "{}: '{}' is {} bytes long, at most {MAX_STRING_LEN} are accepted",
                        f.c_name(),
                        var.name,
                        s.len()
                    ));
                }
                _ => None,
            };
            if let Some(x) = x
                && !var.in_range(x)
            {
                return self.fail(&format!(
                    "{}: '{}' = {x} is outside its declared range [{}, {}]",
                    f.c_name(),
                    var.name,
                    var.min.map_or("-inf".into(), |m| m.to_string()),
                    var.max.map_or("inf".into(), |m| m.to_string())
                ));
            }
        }
        let before = self.values.clone();
        let mut tunables = Vec::new();
        for (&vr, val) in vrs.iter().zip(values) {
            let slot = self.values.get_mut(vr).expect("checked value reference");
            *slot = match val {
                SetValue::Real(x) => Value::Real(*x),
                SetValue::Integer(i) => Value::Integer(*i),
                SetValue::Boolean(b) => Value::Boolean(*b),
                SetValue::Str(s) => Value::String((*s).to_string()),
            };
            let var = &self.iface.info.variables[vr as usize];
            if initialized && var.causality == model_description::Causality::Parameter {
                tunables.push(vr);
            }
        }
        for vr in tunables {
            let ctx = Context {
                instance_name: &self.name,
                resource_dir: self.resource_dir.as_deref(),
                logger: &self.logger,
            };
            if let Err(e) = self.model.tunable_changed(&self.values, vr, &ctx) {
                self.values = before;
                let name = &self.iface.info.variables[vr as usize].name;
                return self.fail(&format!("{}: change of '{name}' rejected: {e}", f.c_name()));
            }
        }
        Status::Ok
    }

    /// `fmi2DoStep`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        if let Err(s) = self.check(Function::DoStep) {
            return s;
        }
        let now = self.clock.time();
        let tol = 1e-9 * now.abs().max(1.0);
        if !t.is_finite() || (t - now).abs() > tol {
            return self.fail(&format!(
                "fmi2DoStep: currentCommunicationPoint {t} does not match the FMU time {now}"
            ));
        }
        if !(h.is_finite() && h > 0.0) {
            return self.fail(&format!(
                "fmi2DoStep: communicationStepSize must be finite and > 0, got {h}"
            ));
        }
        if let Some(stop) = self.clock.stop_time
            && now + h > stop + tol
        {
            return self.fail(&format!(
                "fmi2DoStep: step to {} would pass stopTime {stop}",
                now + h
            ));
        }
        let end = if h == self.clock.step_size {
            self.clock.time_base + (self.clock.n_steps + 1) as f64 * h
        } else {
            now + h
        };
        if !end.is_finite() {
            return self.fail(&format!(
                "fmi2DoStep: the step from {now} by {h} ends at a non-finite time"
            ));
        }
        let mut values = self.values.clone();
        let ctx = Context {
            instance_name: &self.name,
            resource_dir: self.resource_dir.as_deref(),
            logger: &self.logger,
        };
        match self.model.do_step(&mut values, now, h, &ctx) {
            Ok(()) => {
                // Never report a non-finite value with fmi2OK (the model has advanced, so this
                // is an error of the computation, not a rejected argument).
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
                if h == self.clock.step_size {
                    self.clock.n_steps += 1;
                } else {
                    self.clock.time_base = now;
                    self.clock.step_size = h;
                    self.clock.n_steps = 1;
                }
                self.clock.last_successful_time = self.clock.time();
                Status::Ok
            }
            Err(e) => {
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
    }

    /// `fmi2GetFMUstate`.
    pub fn snapshot(&mut self) -> Result<Snapshot, Status> {
        self.check(Function::GetFMUstate)?;
        let mut model = Vec::new();
        self.model.save_state(&mut model);
        Ok(Snapshot {
            guid: self.iface.guid.clone(),
            machine: self.state,
            clock: self.clock,
            values: self.values.clone(),
            model,
        })
    }

    /// `fmi2SetFMUstate` (also the last step of `fmi2DeSerializeFMUstate` + set).
    pub fn restore(&mut self, s: &Snapshot) -> Status {
        if let Err(st) = self.check(Function::SetFMUstate) {
            return st;
        }
        if s.guid != self.iface.guid {
            return self.fail(&format!(
                "fmi2SetFMUstate: the state belongs to another FMU or version (GUID {}, expected {})",
                s.guid,
                self.iface.guid
            ));
        }
        if s.values.slots().len() != self.iface.info.variables.len() {
            return self.fail("fmi2SetFMUstate: the state does not match this FMU's variables");
        }
        let initialized = !matches!(
            s.machine,
            MachineState::Instantiated | MachineState::InitializationMode
        );
        let ctx = Context {
            instance_name: &self.name,
            resource_dir: self.resource_dir.as_deref(),
            logger: &self.logger,
        };
        if let Err(e) = self
            .model
            .restore_state(&s.values, initialized, &s.model, &ctx)
        {
            return self.fail(&format!("fmi2SetFMUstate: {e}"));
        }
        self.values = s.values.clone();
        self.clock = s.clock;
        self.state = s.machine;
        Status::Ok
    }

    /// `fmi2GetStatus` etc.: only `fmi2LastSuccessfulTime` (Real) and `fmi2Terminated`
    /// (Boolean) are defined for a synchronous FMU; everything else is `fmi2Discard`.
    pub fn status_query(
        &mut self,
        f: Function,
        kind: Option<StatusKind>,
    ) -> Result<StatusAnswer, Status> {
        self.check(f)?;
        let answer = match (f, kind) {
            (Function::GetRealStatus, Some(StatusKind::LastSuccessfulTime)) => {
                Some(StatusAnswer::Real(self.clock.last_successful_time))
            }
            (Function::GetBooleanStatus, Some(StatusKind::Terminated)) => {
                Some(StatusAnswer::Boolean(self.clock.terminate))
            }
            _ => None,
        };
        match answer {
            Some(a) => Ok(a),
            None => {
                self.logger.log(
                    Status::Discard,
                    "logStatusDiscard",
                    &format!(
                        "{}: status kind {kind:?} is not available (fmi2DoStep is synchronous)",
                        f.c_name()
                    ),
                );
                Err(Status::Discard)
            }
        }
    }

    /// Unsupported optional functions: logged error.
    pub fn unsupported(&mut self, f: Function, why: &str) -> Status {
        if let Err(s) = self.check(f) {
            return s;
        }
        self.fail(&format!("{}: not supported ({why})", f.c_name()))
    }

    /// After a caught panic: fatal, logged.
    pub fn fatal(&mut self, f: Function, what: &str) -> Status {
        self.state = MachineState::Fatal;
        self.logger.log(
            Status::Fatal,
            "logStatusFatal",
            &format!("{}: internal error (panic): {what}", f.c_name()),
        );
        Status::Fatal
    }
}

/// Answer of a status query.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StatusAnswer {
    /// Real answer.
    Real(f64),
    /// Boolean answer.
    Boolean(bool),
}

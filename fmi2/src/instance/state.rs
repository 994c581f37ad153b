//! `fmi2GetFMUstate` and `fmi2SetFMUstate` on the safe side: a [`Snapshot`] of the machine
//! state, clock, values and the model's own bytes, and its restore (the ABI keeps the boxes).

#![forbid(unsafe_code)]

use super::Instance;
use crate::Status;
use crate::fmu_state::Snapshot;
use crate::model::CoSimModel;
use crate::state_machine::{Function, MachineState};

impl<M: CoSimModel> Instance<M> {
    /// `fmi2GetFMUstate`.
    pub(crate) fn snapshot(&mut self) -> Result<Snapshot, Status> {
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
    pub(crate) fn restore(&mut self, s: &Snapshot) -> Status {
        if let Err(st) = self.check(Function::SetFMUstate) {
            return st;
        }
        if s.guid != self.iface.guid {
            return self.fail(&format!(
                "fmi2SetFMUstate: the state belongs to another FMU or version (GUID {}, expected {})",
                s.guid, self.iface.guid
            ));
        }
        if s.values.slots().len() != self.iface.info.variables.len() {
            return self.fail("fmi2SetFMUstate: the state does not match this FMU's variables");
        }
        let initialized = !matches!(
            s.machine,
            MachineState::Instantiated | MachineState::InitializationMode
        );
        let (model, _, ctx) = self.parts();
        if let Err(e) = model.restore_state(&s.values, initialized, &s.model, &ctx) {
            return self.fail(&format!("fmi2SetFMUstate: {e}"));
        }
        self.values = s.values.clone();
        self.clock = s.clock;
        self.state = s.machine;
        Status::Ok
    }
}

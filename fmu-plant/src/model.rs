//! The FMI model over `vehicle::Plant`: parameters and inputs from the values, outputs back.
//!
//! At `fmi2ExitInitializationMode` each parameter set away from its default that the selected
//! model does not use (`vehicle::PlantParams::ignored`, e.g. `Cf`, `Cr` with `model = 2`) is
//! reported as a warning (category `logStatusWarning`) naming what to use instead.
//!
//! A communication step above the parameter `h_max` is refused by the FMI layer
//! ([`StepLimit::Parameter`]) with `fmi2Error` before any substep runs.

use crate::declaration::{END_PARAMETERS, H_MAX_VR, PARAMETERS, PlantVar, model_info};
use fmi2::fmu_state::f64s;
use fmi2::model_description::ModelInfo;
use fmi2::{CoSimModel, Context, ModelError, StepLimit, Value, Values};
use vehicle::{Plant, PlantInputs, PlantOutputs, PlantParams};

/// VehiclePlant's model state: the plant once initialised.
pub struct PlantModel {
    plant: Option<Plant>,
}

/// The plant parameters from the FMU's parameter values: every entry of [`PARAMETERS`] and
/// [`END_PARAMETERS`] writes its field (value checked against its declared range), then the
/// cross-parameter rules of `PlantParams::validate`.
pub fn params_from(v: &Values) -> Result<PlantParams, String> {
    let mut p = PlantParams::default();
    for table in [&PARAMETERS, &END_PARAMETERS] {
        table
            .apply(&mut p, |vr| v.get(vr).map(Value::as_param))
            .map_err(|e| e.to_string())?;
    }
    p.validate().map_err(|e| e.to_string())?;
    Ok(p)
}

fn inputs_from(v: &Values) -> PlantInputs {
    use PlantVar::*;
    PlantInputs {
        delta_cmd: v.real(DeltaCmd),
        fx_cmd: v.real(FxCmd),
        mu: v.real(Mu),
        grade: v.real(Grade),
    }
}

/// Writes the plant outputs into the values.
pub fn write_outputs(v: &mut Values, o: &PlantOutputs) {
    use PlantVar::*;
    for (h, x) in [
        (X, o.x),
        (Y, o.y),
        (Psi, o.psi),
        (Vx, o.vx),
        (Vy, o.vy),
        (R, o.r),
        (Ax, o.ax),
        (Ay, o.ay),
        (Delta, o.delta),
        (Beta, o.beta),
        (Fx, o.fx_actual),
        (UtilMax, o.util_max),
    ] {
        v.set_real(h, x);
    }
    for i in 0..4 {
        let at = |first: PlantVar| first.vr() + i as u32;
        v.set_real(at(FzFl), o.fz[i]);
        v.set_real(at(KappaFl), o.kappa[i]);
        v.set_real(at(AlphaFl), o.alpha[i]);
        v.set_real(at(UtilFl), o.util[i]);
        v.set_real(at(OmegaFl), o.omega[i]);
    }
}

impl CoSimModel for PlantModel {
    fn model_info() -> ModelInfo {
        model_info()
    }

    fn step_limit() -> StepLimit {
        StepLimit::Parameter(H_MAX_VR)
    }

    fn instantiate(_values: &Values, _ctx: &Context<'_>) -> Result<Self, String> {
        Ok(PlantModel { plant: None })
    }

    fn initialization_outputs(&mut self, values: &mut Values, _ctx: &Context<'_>) {
        // Outputs in initialization mode: the initial state of a plant built from the current
        // parameters (left at their previous values while the parameters are invalid).
        if let Ok(p) = params_from(values)
            && let Ok(mut plant) = Plant::new(&p)
            && plant.preset_inputs(&inputs_from(values)).is_ok()
        {
            write_outputs(values, &plant.outputs());
        }
    }

    fn exit_initialization(
        &mut self,
        values: &mut Values,
        ctx: &Context<'_>,
    ) -> Result<(), ModelError> {
        let p = params_from(values).map_err(ModelError::error)?;
        let mut plant = Plant::new(&p).map_err(|e| ModelError::error(e.to_string()))?;
        // Inputs given during initialization are the actuators' history (steady state).
        plant
            .preset_inputs(&inputs_from(values))
            .map_err(|e| ModelError::error(e.to_string()))?;
        write_outputs(values, &plant.outputs());
        for ignored in p.ignored() {
            ctx.logger.warning(&format!("VehiclePlant: {ignored}"));
        }
        ctx.logger.log(
            fmi2::Status::Ok,
            "logPlant",
            &format!(
                "VehiclePlant initialised: model {:?}, m {} kg, Iz {} kg.m2, lf {} m, lr {} m, vx0 {} m/s, dt_max {} s, integrator {:?}",
                p.model, p.m, p.iz, p.lf, p.lr, p.vx0, p.dt_max, p.integrator
            ),
        );
        self.plant = Some(plant);
        Ok(())
    }

    fn do_step(
        &mut self,
        values: &mut Values,
        _t: f64,
        h: f64,
        _ctx: &Context<'_>,
    ) -> Result<(), ModelError> {
        let plant = self
            .plant
            .as_mut()
            .ok_or_else(|| ModelError::error("plant not initialised"))?;
        plant
            .step(&inputs_from(values), h)
            .map_err(|e| ModelError::discard(e.to_string()))?;
        write_outputs(values, &plant.outputs());
        Ok(())
    }

    fn save_state(&self, out: &mut Vec<u8>) {
        let mut xs = Vec::new();
        if let Some(p) = &self.plant {
            p.save(&mut xs);
        }
        f64s::write(out, &xs);
    }

    fn restore_state(
        &mut self,
        values: &Values,
        initialized: bool,
        data: &[u8],
        _ctx: &Context<'_>,
    ) -> Result<(), String> {
        let xs = f64s::read_exact(data)?;
        if !initialized {
            if !xs.is_empty() {
                return Err("VehiclePlant state before initialization must be empty".into());
            }
            self.plant = None;
            return Ok(());
        }
        let p = params_from(values)?;
        let mut plant = Plant::new(&p).map_err(|e| e.to_string())?;
        plant.restore(&xs).map_err(|e| e.to_string())?;
        self.plant = Some(plant);
        Ok(())
    }
}

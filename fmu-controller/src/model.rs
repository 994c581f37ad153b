//! The FMI model over `control::PathController`.
//!
//! - `fmi2ExitInitializationMode`: parameters ([`setup_from`], through the parameter table) →
//!   a warning for each parameter set away from its default that the selected controller does
//!   not read (`control::design::uses`; category `logStatusWarning`) → validation of what it
//!   reads → path → `control::design` (LMI synthesis for controllers 1 and 2, verified a
//!   posteriori inside `control::lmi`; LQR design for 3) → controller. Any failure is an
//!   `fmi2Error` with the reason (e.g. which LMI failed and by how much); there is no fallback to
//!   fixed gains. The synthesis results are exposed as calculated parameters and logged.
//! - `fmi2DoStep(t, h)`: one control sample from the inputs at t (sample-and-hold: the outputs
//!   are the commands for [t, t + h]). After the step that reaches the path end, the next
//!   `fmi2DoStep` returns `fmi2Discard` with `fmi2Terminated = true`.
//! - FMU state: the controller's internal state (∫e_x, RBF weights, τ̂, last s, …); a restore
//!   rebuilds the controller from the snapshot's parameters and its calculated gains
//!   (`control::design::from_gains`, no new synthesis), so a restored instance continues
//!   bit-identically.

use crate::declaration::{
    ControllerSetup, CtrlVar, DEFAULT_STEP_SIZE, PARAMETERS, model_info, parameters,
};
use control::design;
use control::lateral::scheduling::{ScheduledGains, SpeedPolytope};
use control::lmi::SynthesisResult;
use control::params::ControllerParams;
use control::path::{BUILTIN_PATHS, LaneChoice};
use control::{Command, Measurement, Path, PathController};
use fmi2::fmu_state::f64s;
use fmi2::model_description::{ModelInfo, Start};
use fmi2::{CoSimModel, Context, ModelError, Status, Value, Values};

/// PathController's model state.
pub struct ControllerModel {
    ctrl: Option<PathController>,
}

/// The parameters from the FMU's values: every entry of [`PARAMETERS`] writes its field (value
/// checked against its declared range). What the selected controller reads is validated by the
/// design step.
pub fn setup_from(v: &Values) -> Result<ControllerSetup, String> {
    let mut s = ControllerSetup::default();
    for table in &PARAMETERS {
        table
            .apply(&mut s, |vr| v.get(vr).map(Value::as_param))
            .map_err(|e| e.to_string())?;
    }
    Ok(s)
}

fn shown(x: &Start) -> String {
    match x {
        Start::Real(x) => x.to_string(),
        Start::Integer(x) => x.to_string(),
        Start::Boolean(x) => x.to_string(),
        Start::String(x) => format!("'{x}'"),
    }
}

/// One message per parameter set away from its default that the selected controller does not
/// read (it has no effect on the run), naming the controllers that read it. None for an invalid
/// `controller` (refused by the validation).
pub fn ignored(setup: &ControllerSetup) -> Vec<String> {
    let defaults = ControllerSetup::default();
    let Some(kind) = setup.params.kind() else {
        return Vec::new();
    };
    parameters()
        .filter(|(_, p)| !design::uses(&setup.params, p.name))
        .filter_map(|(_, p)| {
            let value = p.value_in(setup);
            (value != p.value_in(&defaults)).then(|| {
                let users: Vec<String> = design::users(p.name)
                    .into_iter()
                    .map(|k| k.index().to_string())
                    .collect();
                let hint = match users.len() {
                    0 => "no controller of this version reads it".to_string(),
                    1 => format!("only controller {} reads it", users[0]),
                    _ => format!("only controllers {} read it", users.join(", ")),
                };
                format!(
                    "parameter `{}` = {} has no effect with controller = {}: {hint}",
                    p.name,
                    shown(&value),
                    kind.index()
                )
            })
        })
        .collect()
}

/// Resolves the `path` parameter: built-in names, then a file in the resources, then as given;
/// an OpenDRIVE file (`*.xodr`) follows the lane `lane` chooses (`road_id`, `lane_id`).
pub fn load_path(spec: &str, lane: &LaneChoice, ctx: &Context<'_>) -> Result<Path, String> {
    let trimmed = spec.trim();
    let resolved = match (trimmed, ctx.resource_dir) {
        (b, _) if b.is_empty() || BUILTIN_PATHS.contains(&b) => trimmed.to_string(),
        (f, Some(dir)) if std::path::Path::new(f).is_relative() && dir.join(f).is_file() => {
            dir.join(f).to_string_lossy().into_owned()
        }
        (f, _) => f.to_string(),
    };
    Path::from_spec_in(&resolved, lane).map_err(|e| format!("path '{spec}': {e}"))
}

fn measurement(v: &Values) -> Measurement {
    use CtrlVar::*;
    Measurement {
        x: v.real(X),
        y: v.real(Y),
        psi: v.real(Psi),
        vx: v.real(Vx),
        vy: v.real(Vy),
        r: v.real(R),
    }
}

fn write_command(v: &mut Values, c: &Command) {
    use CtrlVar::*;
    for (h, x) in [
        (DeltaCmd, c.delta_cmd),
        (FxCmd, c.fx_cmd),
        (EY, c.e_y),
        (EPsi, c.e_psi),
        (S, c.s),
        (Kappa, c.kappa),
        (KappaPreview, c.kappa_preview),
        (VxRef, c.vx_ref),
        (AxRef, c.ax_ref),
        (Ex, c.e_x),
        (DeltaFfw, c.delta_ffw),
        (DeltaFb, c.delta_fb),
        (DeltaLimit, c.delta_limit),
        (MHat, c.m_hat),
        (W5Hat, c.w5_hat),
        (Sliding, c.sliding),
        (IntEx, c.int_ex),
    ] {
        v.set_real(h, x);
    }
    v.set_boolean(PathEnd, c.path_end_reached);
}

fn write_synthesis(v: &mut Values, r: &SynthesisResult) {
    use CtrlVar::*;
    v.set_real(GammaStar, r.gamma_star);
    v.set_real(Gamma, r.gamma);
    v.set_real(SynthesisTime, r.solve_time_s);
    v.set_real(SynthesisIterations, f64::from(r.iterations));
    v.set_real(LmiMaxEig, r.verification.lmi_max_eig);
    v.set_real(ClosedLoopMaxRe, r.verification.closed_loop_max_re);
    for (i, k) in r.gains.k.iter().enumerate() {
        for (j, x) in k.iter().enumerate() {
            v.set_real(K1Ey.vr() + (4 * i + j) as u32, *x);
        }
    }
}

fn gains_from(v: &Values, p: &ControllerParams) -> ScheduledGains {
    let mut k = [[0.0; 4]; 4];
    for (i, row) in k.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = v.real(CtrlVar::K1Ey.vr() + (4 * i + j) as u32);
        }
    }
    ScheduledGains {
        polytope: SpeedPolytope {
            vx_min: p.vx_min,
            vx_max: p.vx_max,
        },
        k,
    }
}

fn build(values: &mut Values, ctx: &Context<'_>) -> Result<PathController, ModelError> {
    let setup = setup_from(values).map_err(ModelError::error)?;
    let p = setup.params;
    // Parameters are checked before the path is read, so a bad parameter is reported first.
    p.validate().map_err(|e| ModelError::error(e.to_string()))?;
    for message in ignored(&setup) {
        ctx.logger.warning(&format!("PathController: {message}"));
    }
    let lane = LaneChoice {
        road_id: setup.road_id.clone(),
        lane_id: setup.lane_id,
    };
    if !lane.is_default() && !control::path::readers::is_xodr(&setup.path) {
        ctx.logger.warning(&format!(
            "PathController: road_id '{}' / lane_id {} have no effect: path '{}' is not an OpenDRIVE file",
            lane.road_id, lane.lane_id, setup.path
        ));
    }
    let path = load_path(&setup.path, &lane, ctx).map_err(ModelError::error)?;
    let opts = setup.design;
    let d = design::build_with(p, path, &opts).map_err(|e| ModelError::error(e.to_string()))?;
    if let Some(r) = &d.synthesis {
        ctx.logger.log(
            Status::Ok,
            "logSynthesis",
            &format!(
                "LMI synthesis ({:?}, controller {}): {} in {} iterations, {:.1} ms; gamma* = {:.6}, gamma = {:.6}; max LMI eigenvalue {:.3e}, closed-loop max Re {:.4} 1/s over {} frozen points; K = {:?}",
                opts.formulation,
                p.controller,
                r.status,
                r.iterations,
                1e3 * r.solve_time_s,
                r.gamma_star,
                r.gamma,
                r.verification.lmi_max_eig,
                r.verification.closed_loop_max_re,
                r.verification.grid_points,
                r.gains.k
            ),
        );
        write_synthesis(values, r);
    }
    Ok(d.controller)
}

impl CoSimModel for ControllerModel {
    fn model_info() -> ModelInfo {
        model_info()
    }

    fn instantiate(_values: &Values, _ctx: &Context<'_>) -> Result<Self, String> {
        Ok(ControllerModel { ctrl: None })
    }

    fn exit_initialization(
        &mut self,
        values: &mut Values,
        ctx: &Context<'_>,
    ) -> Result<(), ModelError> {
        let ctrl = build(values, ctx)?;
        // Initial outputs: the command the first sample would give for the initial inputs (a
        // preview on a copy; the controller's state is untouched), so that masters reading the
        // outputs before the first doStep see a meaningful command.
        let h = DEFAULT_STEP_SIZE;
        if let Ok(c) = ctrl.clone().step(&measurement(values), h) {
            write_command(values, &c);
        }
        self.ctrl = Some(ctrl);
        Ok(())
    }

    fn do_step(
        &mut self,
        values: &mut Values,
        _t: f64,
        h: f64,
        _ctx: &Context<'_>,
    ) -> Result<(), ModelError> {
        let ctrl = self
            .ctrl
            .as_mut()
            .ok_or_else(|| ModelError::error("controller not initialised"))?;
        if values.boolean(CtrlVar::PathEnd) {
            return Err(ModelError::terminate(format!(
                "end of the path reached at s = {:.3} m",
                values.real(CtrlVar::S)
            )));
        }
        let c = ctrl
            .step(&measurement(values), h)
            .map_err(|e| ModelError::discard(e.to_string()))?;
        write_command(values, &c);
        Ok(())
    }

    fn save_state(&self, out: &mut Vec<u8>) {
        let mut xs = Vec::new();
        if let Some(c) = &self.ctrl {
            c.save(&mut xs);
        }
        f64s::write(out, &xs);
    }

    fn restore_state(
        &mut self,
        values: &Values,
        initialized: bool,
        data: &[u8],
        ctx: &Context<'_>,
    ) -> Result<(), String> {
        let xs = f64s::read_exact(data)?;
        if !initialized {
            if !xs.is_empty() {
                return Err("PathController state before initialization must be empty".into());
            }
            self.ctrl = None;
            return Ok(());
        }
        let setup = setup_from(values)?;
        let p = setup.params;
        p.kind().ok_or("invalid controller in the state")?;
        let lane = LaneChoice {
            road_id: setup.road_id.clone(),
            lane_id: setup.lane_id,
        };
        let path = load_path(&setup.path, &lane, ctx)?;
        let mut ctrl =
            design::from_gains(p, path, gains_from(values, &p)).map_err(|e| e.to_string())?;
        ctrl.restore(&xs).map_err(|e| e.to_string())?;
        self.ctrl = Some(ctrl);
        Ok(())
    }
}

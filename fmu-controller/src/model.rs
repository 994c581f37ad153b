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
//!   are the commands for [t, t + h]). Once a step reports the path end (`path_end`), per
//!   `path_end_mode`: 1 (default) from the next step on, the controller keeps following the end
//!   tangent and brakes to a stop (`control::PathController::set_stop_past_end`), every step
//!   `fmi2OK`; 2 the next `fmi2DoStep` returns `fmi2Discard` with `fmi2Terminated = true`.
//! - Controller 5 (MPC): a sample whose QP fails uses the law's fallback command; the count is
//!   the output `mpc_fallbacks` and a warning is logged at most once per 100 samples.
//! - FMU state: the controller's internal state (∫e_x, RBF weights, τ̂, last s, …, and the MPC's
//!   command history, actuator estimate and previous plan); a restore
//!   rebuilds the controller from the snapshot's parameters and its calculated gains
//!   (`control::design::from_gains`, no new synthesis), so a restored instance continues
//!   bit-identically.

use crate::declaration::{
    ControllerSetup, CtrlVar, DEFAULT_STEP_SIZE, END_PARAMETERS, PARAMETERS, PATH_END_DISCARD,
    model_info, parameters,
};
use crate::late::{AWARE_STATES, LateVar, aware_gain_vr, late_vr};
use control::aware::design_model::SpeedTriangle;
use control::aware::synthesis::AwareGains;
use control::design::{self, AwareReport};
use control::lateral::LateralLaw;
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
    /// Warnings of the actuator-aware law already logged (each once per initialization).
    warned: Warned,
}

/// The once-only warnings of the actuator-aware law.
#[derive(Debug, Default, Clone, Copy)]
struct Warned {
    outside_box: bool,
    sample_time: bool,
}

/// The parameters from the FMU's values: every entry of [`PARAMETERS`] writes its field (value
/// checked against its declared range). What the selected controller reads is validated by the
/// design step.
pub fn setup_from(v: &Values) -> Result<ControllerSetup, String> {
    let mut s = ControllerSetup::default();
    for table in PARAMETERS.iter().chain(std::iter::once(&END_PARAMETERS)) {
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
                let hint = if users.contains(&kind.index().to_string()) {
                    format!(
                        "controller {} reads it only with another lateral design \
                         (lateral_design = {} now; lqr_actuator = {})",
                        kind.index(),
                        setup.params.lateral_design,
                        setup.params.lqr_actuator
                    )
                } else {
                    match users.len() {
                        0 => "no controller of this version reads it".to_string(),
                        1 => format!("only controller {} reads it", users[0]),
                        _ => format!("only controllers {} read it", users.join(", ")),
                    }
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

/// The `path_end_mode` parameter.
fn path_end_mode(v: &Values) -> i32 {
    v.integer(END_PARAMETERS.first_vr())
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

/// The MPC's outputs (`mpc_fallbacks`, `mpc_iterations`; 0 for controllers 1–4) and its
/// fallback warning, which the law raises at most once per `control::lateral::mpc::WARN_EVERY`
/// samples so that a long failure does not flood the log.
fn write_mpc(v: &mut Values, ctrl: &PathController, ctx: &Context<'_>) {
    let (fallbacks, iterations) = match ctrl.lateral() {
        LateralLaw::Mpc(m) => {
            if let Some(w) = m.warning() {
                ctx.logger.warning(&w.to_string());
            }
            let st = m.stats();
            (st.fallbacks as f64, f64::from(st.iterations))
        }
        _ => (0.0, 0.0),
    };
    v.set_real(late_vr(LateVar::MpcFallbacks), fallbacks);
    v.set_real(late_vr(LateVar::MpcIterations), iterations);
}

/// The actuator-aware synthesis' results as calculated parameters (docs/controller.md §7).
fn write_aware_synthesis(v: &mut Values, r: &AwareReport, p: &ControllerParams) {
    use CtrlVar::*;
    let (s, ver) = (&r.solution, &r.verification);
    v.set_real(GammaStar, s.gamma_star);
    v.set_real(Gamma, s.gamma);
    v.set_real(SynthesisTime, r.synthesis_time_s);
    v.set_real(SynthesisIterations, f64::from(s.iterations));
    v.set_real(LmiMaxEig, ver.lmi_max_eig);
    v.set_real(
        late_vr(LateVar::AwareBackoff),
        s.gamma / (p.aware_gamma_factor * s.gamma_star),
    );
    v.set_real(late_vr(LateVar::AwareQMinEig), ver.q_min_eig);
    v.set_real(
        late_vr(LateVar::AwareSampledMaxRadius),
        ver.sampled_max_radius,
    );
    let (tau, delay) = ver
        .actuator_box
        .as_ref()
        .map_or(([p.steer_tau; 2], [p.steer_delay; 2]), |b| (b.tau, b.delay));
    v.set_real(late_vr(LateVar::AwareCertTauMin), tau[0]);
    v.set_real(late_vr(LateVar::AwareCertTauMax), tau[1]);
    v.set_real(late_vr(LateVar::AwareCertDelayMin), delay[0]);
    v.set_real(late_vr(LateVar::AwareCertDelayMax), delay[1]);
    let coverage = if ver.actuator_box.is_some() {
        ver.coverage_radius
    } else {
        ver.sampled_max_radius
    };
    v.set_real(late_vr(LateVar::AwareCoverageRadius), coverage);
    for (i, k) in s.gains.k.iter().enumerate() {
        for (j, x) in k.iter().enumerate() {
            v.set_real(aware_gain_vr(i, j), *x);
        }
    }
}

/// The actuator-aware gains stored in the calculated parameters (the FMU state restore).
fn aware_gains_from(v: &Values, p: &ControllerParams) -> AwareGains {
    let mut k = [[0.0; AWARE_STATES.len()]; 3];
    for (i, row) in k.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = v.real(aware_gain_vr(i, j));
        }
    }
    AwareGains {
        speeds: SpeedTriangle {
            vx_min: p.aware_vx_min,
            vx_max: p.aware_vx_max,
        },
        k,
    }
}

/// The actuator-aware law's outputs of this sample (0 / false for the other laws) and its
/// once-only warnings: a stiffness estimate outside the certified box, a communication step
/// other than the certified sample time.
fn write_aware(
    v: &mut Values,
    c: &Command,
    p: &ControllerParams,
    warned: &mut Warned,
    ctx: &Context<'_>,
) {
    let d = c.aware.unwrap_or_default();
    let th = d.theta;
    v.set_real(late_vr(LateVar::AwareIntEy), d.int_ey);
    v.set_real(late_vr(LateVar::CfHat), th[0] * p.m_nom);
    v.set_real(late_vr(LateVar::CrHat), th[1] * p.m_nom);
    v.set_real(late_vr(LateVar::CfHatYaw), th[2] * p.iz_nom);
    v.set_real(late_vr(LateVar::CrHatYaw), th[3] * p.iz_nom);
    v.set_real(
        late_vr(LateVar::KUsHat),
        if c.aware.is_some() { d.k_us } else { 0.0 },
    );
    v.set_boolean(late_vr(LateVar::StiffnessOutsideBox), d.outside_box);
    v.set_boolean(late_vr(LateVar::SampleTimeMismatch), d.dt_mismatch);
    if d.outside_box && !warned.outside_box {
        warned.outside_box = true;
        ctx.logger.warning(&format!(
            "PathController: at s = {:.1} m the cornering-stiffness estimate (Cf = {:.0}, Cr = {:.0} N/rad with m_nom; Cf = {:.0}, Cr = {:.0} N/rad with Iz_nom) left the box the feedback is certified for (C_unc, m and Iz ranges): the plant looks outside the certificate",
            c.s,
            th[0] * p.m_nom,
            th[1] * p.m_nom,
            th[2] * p.iz_nom,
            th[3] * p.iz_nom
        ));
    }
    if d.dt_mismatch && !warned.sample_time {
        warned.sample_time = true;
        ctx.logger.warning(&format!(
            "PathController: the communication step differs from sample_time = {} s, the step the actuator-aware design is certified for; the controller's actuator copies follow the actual step, the certificate does not",
            p.sample_time
        ));
    }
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
    values.set_real(
        late_vr(LateVar::SynthesisReused),
        f64::from(u8::from(d.reused)),
    );
    if d.reused {
        ctx.logger.log(
            Status::Ok,
            "logSynthesis",
            "reused the verified synthesis of an earlier instance of this process with bit-identical design inputs (reuse_synthesis = true): the same gains, not solved again",
        );
    }
    if let Some(r) = &d.synthesis {
        ctx.logger.log(
            Status::Ok,
            "logSynthesis",
            &format!(
                "LMI synthesis ({:?}, {:?}, controller {}): {} in {} iterations, {:.1} ms; gamma* = {:.6}, gamma = {:.6}; max LMI eigenvalue {:.3e}, closed-loop max Re {:.4} 1/s over {} frozen points; K = {:?}",
                opts.formulation,
                opts.lmi_solver,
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
    if let Some(r) = &d.aware {
        let (s, ver) = (&r.solution, &r.verification);
        ctx.logger.log(
            Status::Ok,
            "logSynthesis",
            &format!(
                "actuator-aware synthesis (controller {}): {} iterations, {:.1} ms; gamma* = {:.6}, gamma = {:.6} (back-off {:.4}); max LMI eigenvalue {:.3e}, min eig Q {:.3e}, sampled closed loop max radius {:.6} over {} grid points (worst {}); actuator box {:?}; K = {:?}",
                p.controller,
                s.iterations,
                1e3 * r.synthesis_time_s,
                s.gamma_star,
                s.gamma,
                s.gamma / (p.aware_gamma_factor * s.gamma_star),
                ver.lmi_max_eig,
                ver.q_min_eig,
                ver.sampled_max_radius,
                ver.grid_points,
                ver.sampled_worst,
                ver.actuator_box,
                s.gains.k
            ),
        );
        write_aware_synthesis(values, r, &p);
    }
    Ok(d.controller)
}

impl CoSimModel for ControllerModel {
    fn model_info() -> ModelInfo {
        model_info()
    }

    /// The stored syntheses (`control::design::reuse`) go with the library.
    fn unload() {
        control::design::reuse::clear();
    }

    fn instantiate(_values: &Values, _ctx: &Context<'_>) -> Result<Self, String> {
        Ok(ControllerModel {
            ctrl: None,
            warned: Warned::default(),
        })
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
        self.warned = Warned::default();
        if let Ok(c) = ctrl.clone().step(&measurement(values), h) {
            write_command(values, &c);
            // The preview warns of nothing (its step is the default one, not the master's).
            let mut silent = Warned {
                outside_box: true,
                sample_time: true,
            };
            write_aware(values, &c, ctrl.params(), &mut silent, ctx);
            values.set_boolean(late_vr(LateVar::SampleTimeMismatch), false);
        }
        self.ctrl = Some(ctrl);
        Ok(())
    }

    fn do_step(
        &mut self,
        values: &mut Values,
        _t: f64,
        h: f64,
        ctx: &Context<'_>,
    ) -> Result<(), ModelError> {
        let ctrl = self
            .ctrl
            .as_mut()
            .ok_or_else(|| ModelError::error("controller not initialised"))?;
        let past_end = values.boolean(CtrlVar::PathEnd);
        if past_end && path_end_mode(values) == PATH_END_DISCARD {
            return Err(ModelError::terminate(format!(
                "end of the path reached at s = {:.3} m",
                values.real(CtrlVar::S)
            )));
        }
        // The stop reference applies from the step after the one that first reported the end
        // (the previous step's `path_end`, part of the values and of an FMU state), so that the
        // step reporting it is the same in both modes.
        ctrl.set_stop_past_end(past_end);
        let c = ctrl
            .step(&measurement(values), h)
            .map_err(|e| ModelError::discard(e.to_string()))?;
        write_command(values, &c);
        write_mpc(values, ctrl, ctx);
        let p = *ctrl.params();
        write_aware(values, &c, &p, &mut self.warned, ctx);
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
        let aware = p.lateral_design == 2
            && matches!(
                p.kind(),
                Some(control::ControllerKind::Integrated | control::ControllerKind::Comparison)
            );
        let mut ctrl = if aware {
            design::from_aware_gains(p, path, aware_gains_from(values, &p))
        } else {
            design::from_gains(p, path, gains_from(values, &p))
        }
        .map_err(|e| e.to_string())?;
        ctrl.restore(&xs).map_err(|e| e.to_string())?;
        self.ctrl = Some(ctrl);
        Ok(())
    }
}

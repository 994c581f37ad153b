//! PathController's interface: one declaration from which the variables, start values, get/set
//! dispatch, `modelDescription.xml` and GUID are all derived.
//!
//! Inputs are the plant's outputs of the same names; `delta_cmd` and `Fx_cmd` connect to the
//! plant's inputs. The parameters are one table, [`PARAMETERS`], over the fields of
//! [`ControllerSetup`] (`control::ControllerParams`, the path and the LMI formulation): each entry
//! gives the FMU name, unit, declared range and description, the start value is the field's
//! default (its doc comment says why, see `docs/controller.md` §4), and the values reach the
//! struct through the same entry ([`crate::model::setup_from`]). Variable names, units and value
//! references are a contract.

use control::design::DesignOptions;
use control::params::ControllerParams;
use model_description::param_table::{Param, ParamTable};
use model_description::{DefaultExperiment, LogCategory, ModelInfo, Variable, param};

model_description::variables! {
    /// Handles of PathController's variables; the discriminant is the value reference. The four
    /// selection parameters (`Controller` … `Smc2Literal`) are declared by the first block of
    /// [`PARAMETERS`]; the other parameters follow the last handle.
    pub enum CtrlVar {
        // inputs
        X, Y, Psi, Vx, Vy, R,
        // outputs
        DeltaCmd, FxCmd, EY, EPsi, S, Kappa, KappaPreview, VxRef, AxRef, Ex, DeltaFfw, DeltaFb, DeltaLimit,
        MHat, W5Hat, Sliding, IntEx, PathEnd,
        // selection parameters (PARAMETERS[0])
        Controller, PathSpec, Formulation, Smc2Literal,
        // calculated parameters: synthesis results
        GammaStar, Gamma, SynthesisTime, SynthesisIterations, LmiMaxEig, ClosedLoopMaxRe,
        K1Ey, K1Epsi, K1Vy, K1R, K2Ey, K2Epsi, K2Vy, K2R, K3Ey, K3Epsi, K3Vy, K3R, K4Ey, K4Epsi, K4Vy, K4R,
    }
}

/// Everything PathController's parameters set: the design step's inputs other than the
/// measurements.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerSetup {
    /// The controller parameters (defaults and reasons on the fields of `ControllerParams`).
    pub params: ControllerParams,
    /// `path`: the reference path, a built-in name (`dlc`, `ramp`, `iso3888_2`, `slalom`), a
    /// CSV file or an OpenDRIVE file (`crate::model::load_path`). Default `dlc`, the paper's first case (Sect. 4.1).
    pub path: String,
    /// `formulation`: the LMI formulation of controllers 1 and 2. Default 1, the exact vertex
    /// LMIs (errata 11); 2 is the paper's Theorem 1 as printed, infeasible (errata 10).
    pub design: DesignOptions,
    /// `road_id`: the road of an OpenDRIVE `path` to follow. Default "": the reader's default
    /// (the first road outside junctions).
    pub road_id: String,
    /// `lane_id`: the lane of that road whose centre line is the path (< 0 right of the
    /// reference line, > 0 left). Default 0: the reader's default (the outermost driving lane
    /// on the traffic side).
    pub lane_id: i32,
    /// `path_end_mode`: what the FMU does once the vehicle has passed the end of the path
    /// (`path_end` true). Default [`PATH_END_STOP`]: keep following the end tangent and brake to a
    /// stop, every `fmi2DoStep` returning `fmi2OK`, so that a master that steps to a fixed stop
    /// time past the end (e.g. `fmpy.simulate_fmu`) finishes its run; [`PATH_END_DISCARD`]: the
    /// next `fmi2DoStep` returns `fmi2Discard` with `fmi2Terminated` = true (the first release's
    /// behaviour).
    pub path_end_mode: i32,
}

/// `path_end_mode` = 1: past the end, follow the end tangent and brake to a stop (fmi2OK).
pub const PATH_END_STOP: i32 = 1;
/// `path_end_mode` = 2: past the end, `fmi2DoStep` returns `fmi2Discard`, `fmi2Terminated`.
pub const PATH_END_DISCARD: i32 = 2;

impl Default for ControllerSetup {
    fn default() -> Self {
        ControllerSetup {
            params: ControllerParams::default(),
            path: "dlc".into(),
            design: DesignOptions::default(),
            road_id: String::new(),
            lane_id: 0,
            path_end_mode: PATH_END_STOP,
        }
    }
}

/// PathController's parameters, in two blocks of value references: the selection parameters at
/// the handles `Controller` … `Smc2Literal`, the others after the last [`CtrlVar`] (the layout of
/// the first release). A new parameter goes at the end of the second block, as one line:
/// `param!(Real "name" => params.field, "unit", [min, max], "description"),` (also
/// `param!(Integer "name" => params.field, [min, max], "description")`,
/// `param!(Boolean "name" => params.field, "description")`); its field, doc comment and default
/// go in `control::params::ControllerParams`, its rule in `ControllerParams::rules` under the
/// `control::params::Part` that reads it, so it is validated only when the selection reads it
/// and reported as ignored otherwise (`tests/parameters.rs`, `tests/docs.rs` check all three).
///
/// Declared ranges are what initialization accepts for the controllers that read the parameter
/// (`control::design::uses`; each bound is tested) apart from the rules across parameters
/// (`m_min <= m_max`, `Iz_min <= Iz_max`, `vx_min < vx_max`, `eta` and `k_s` not both 0) and the
/// feasibility of the designs (an LMI synthesis can be infeasible for a combination of values;
/// `docs/controller.md` §4).
pub const PARAMETERS: [ParamTable<ControllerSetup>; 2] = [
    ParamTable::new(
        CtrlVar::Controller.vr(),
        &[
            param!(Integer "controller" => params.controller, [1, 5], "1 = the paper's integrated controller (robust LMI + RBF-SMC), 2 = the paper's controller 2 (LMI with Cf/Cr uncertainty only + exponential-reaching SMC, eq. 58), 3 = LQR + feedforward, 4 = Stanley + feedforward, 5 = linear time-varying MPC of the steering (QP per sample, curvature preview, steering actuator model) + the RBF-SMC speed loop"),
            param!(String "path" => path, "Reference path: 'dlc' (double lane change), 'ramp' (highway exit), 'iso3888_2' (ISO 3888-2 obstacle-avoidance lane change), 'slalom' (18 m slalom), a CSV file (columns x,y with header) or an OpenDRIVE file (*.xodr, lane chosen by road_id and lane_id); relative file names are looked up in the FMU's resources, then the working directory"),
            param!(Integer "formulation" => design.formulation, [1, 2], "LMI formulation: 1 = exact vertex LMIs (errata 11), 2 = the paper's Theorem 1 as printed (eq. 28; infeasible for the paper's uncertainty set, errata 10)"),
            param!(Boolean "smc2_literal" => params.smc2_literal, "Controller 2 uses eq. 58 literally (eta, k_s in N) instead of the fair reading scaled by m_nom (errata 21)"),
        ],
    ),
    ParamTable::new(
        CtrlVar::ALL.len() as u32,
        &[
            param!(Real "v_cruise" => params.v_cruise, "m/s", [0.5, 60.0], "Desired speed where curvature and friction allow (safe speed profile cap, eq. 53)"),
            param!(Real "mu_est" => params.mu_est, "1", [0.05, 1.5], "Friction estimate for the feedforward yaw-rate limit (eq. 9) and the safe speed profile (eq. 51-57)"),
            param!(Real "m_nom" => params.m_nom, "kg", [200.0, 10000.0], "Design mass: feedforward gradient G (eq. 6), initial mass estimate, controller 2's eq. 58"),
            param!(Real "Iz_nom" => params.iz_nom, "kg.m2", [100.0, 20000.0], "Design yaw inertia (controller 2 and LQR design model)"),
            param!(Real "m_min" => params.m_min, "kg", [200.0, 10000.0], "Smallest mass of the robust design box (eq. 15, errata 5) and of the mass estimate's band (errata 19); must be <= m_max (controller 1)"),
            param!(Real "m_max" => params.m_max, "kg", [200.0, 10000.0], "Largest mass of the robust design box (eq. 15, errata 5) and of the mass estimate's band (errata 19)"),
            param!(Real "Iz_min" => params.iz_min, "kg.m2", [100.0, 20000.0], "Smallest yaw inertia of the robust design box (eq. 16, errata 5); must be <= Iz_max (controller 1)"),
            param!(Real "Iz_max" => params.iz_max, "kg.m2", [100.0, 20000.0], "Largest yaw inertia of the robust design box (eq. 16, errata 5)"),
            param!(Real "lf" => params.lf, "m", [0.2, 5.0], "Design distance CG to front axle (eq. 4, 12)"),
            param!(Real "lr" => params.lr, "m", [0.2, 5.0], "Design distance CG to rear axle (eq. 4, 12)"),
            param!(Real "Cf0" => params.cf0, "N/rad", [1000.0, 1.0e6], "Nominal front axle cornering stiffness (eq. 14)"),
            param!(Real "Cr0" => params.cr0, "N/rad", [1000.0, 1.0e6], "Nominal rear axle cornering stiffness (eq. 14)"),
            param!(Real "C_unc" => params.c_unc, "1", [0.0, 0.9], "Relative cornering-stiffness uncertainty C~/C0 (eq. 14)"),
            param!(Real "h_g" => params.h_g, "m", [0.05, 3.0], "CG height for the rollover steering limit (eq. 38, errata 16)"),
            param!(Real "track" => params.track, "m", [0.5, 3.0], "Track width b for the rollover steering limit (eq. 38, errata 16)"),
            param!(Real "vx_min" => params.vx_min, "m/s", [0.5, 79.5], "Lower end of the speed-scheduling polytope (eq. 18); must be < vx_max (controllers 1-3)"),
            param!(Real "vx_max" => params.vx_max, "m/s", [1.0, 80.0], "Upper end of the speed-scheduling polytope (eq. 18); must be > vx_min (controllers 1-3)"),
            param!(Real "gamma_factor" => params.gamma_factor, "1", [1.01, 20.0], "gamma = gamma_factor * gamma* in the regularised synthesis (errata 12); raised automatically (x1.25 up to 20) until the loop is stable with the 0.1 s steering lag and 0.05 s dead time (errata 14)"),
            param!(Real "t_preview" => params.t_preview, "s", [0.0, 5.0], "Feedforward preview time (eq. 7-8, errata 2)"),
            param!(Real "S_delta" => params.s_delta, "1", [0.1, 1.0], "Steering safety factor (eq. 39)"),
            param!(Real "sf_v" => params.sf_v, "1", [0.1, 1.0], "Speed safety factor (eq. 53)"),
            param!(Real "sf_ax" => params.sf_ax, "1", [0.1, 1.0], "Acceleration safety factor (eq. 55)"),
            param!(Real "delta_max" => params.delta_max, "rad", [0.01, 1.2], "Steering-system limit (eq. 39)"),
            param!(Real "drive_share" => params.drive_share, "1", [0.05, 1.0], "Load share of the driven axle for traction in the speed profile (errata 23)"),
            param!(Real "ax_max" => params.ax_max, "m/s2", [0.1, 15.0], "Comfort cap on the speed profile's |ax|"),
            param!(Real "Fx_max" => params.fx_max, "N", [0.0, 1.0e5], "Largest drive force command (0: no drive force)"),
            param!(Real "Fx_min" => params.fx_min, "N", [-1.0e5, 0.0], "Most negative (braking) force command (0: no braking)"),
            param!(Real "xi" => params.xi, "1/s", [0.0, 100.0], "xi of the sliding surface S = e_x + xi * int(e_x) (eq. 44; 0: S = e_x)"),
            param!(Real "eta" => params.eta, "m/s2", [0.0, 100.0], "Reaching term eta (eq. 45; eq. 58 per smc2_literal); eta and k_s must not both be 0"),
            param!(Real "k_s" => params.k_s, "1/s", [0.0, 100.0], "Proportional reaching gain k_s (eq. 45); eta and k_s must not both be 0"),
            param!(Real "phi" => params.phi, "m/s", [1.0e-4, 10.0], "Boundary layer of sat(S/phi) replacing sgn (errata 20)"),
            param!(Real "int_max" => params.int_max, "m", [0.0, 1000.0], "Anti-windup clamp of |int(e_x)| (0: no integral)"),
            param!(Real "sigma_w" => params.sigma_w, "1", [0.0, 1.0e4], "w5 adaptation gain sigma_w (eq. 49), per m"),
            param!(Real "sigma_m" => params.sigma_m, "1", [0.0, 1.0], "tau adaptation gain sigma_m (eq. 49 with Fx, errata 19), s2/(kg2.m)"),
            param!(Real "rbf_step_e" => params.rbf_step_e, "m/s", [1.0e-3, 100.0], "Spacing of the RBF node centres along e_x (eq. 42)"),
            param!(Real "rbf_step_i" => params.rbf_step_i, "m", [1.0e-3, 100.0], "Spacing of the RBF node centres along int(e_x) (eq. 42)"),
            param!(Real "rbf_width" => params.rbf_width, "1", [1.0e-3, 100.0], "Gaussian width b of the RBF nodes (eq. 42, errata 17)"),
            param!(Real "dead_zone" => params.dead_zone, "m/s", [0.0, 10.0], "No adaptation while |S| <= dead_zone (errata 20)"),
            param!(Real "leakage" => params.leakage, "1/s", [0.0, 100.0], "Leakage of the adaptive weights towards their initial values"),
            param!(Real "w_max" => params.w_max, "m/s2", [0.0, 100.0], "Projection bound of the w5 weights (0: no disturbance estimate)"),
            param!(Real "lqr_q_ey" => params.lqr_q_ey, "1", [1.0e-6, 1.0e6], "LQR baseline weight on e_y^2 (controller 3), 1/m2"),
            param!(Real "lqr_q_epsi" => params.lqr_q_epsi, "1", [1.0e-6, 1.0e6], "LQR baseline weight on e_psi^2 (controller 3), 1/rad2"),
            param!(Real "lqr_q_vy" => params.lqr_q_vy, "1", [0.0, 1.0e6], "LQR baseline weight on v_y^2 (controller 3), s2/m2"),
            param!(Real "lqr_q_r" => params.lqr_q_r, "1", [0.0, 1.0e6], "LQR baseline weight on r^2 (controller 3), s2/rad2"),
            param!(Real "lqr_r" => params.lqr_r, "1", [1.0e-6, 1.0e6], "LQR baseline weight on delta_fb^2 (controller 3), 1/rad2"),
            param!(Real "k_stanley" => params.k_stanley, "1/s", [1.0e-3, 100.0], "Stanley baseline cross-track gain (controller 4)"),
            param!(Real "k_soft" => params.k_soft, "m/s", [1.0e-3, 100.0], "Stanley baseline softening speed (controller 4)"),
            param!(Real "k_yaw" => params.k_yaw, "s", [0.0, 10.0], "Stanley baseline yaw-rate damping (controller 4)"),
            // Appended after the first release of the table: value references of existing parameters stay.
            param!(Real "profile_smoothing" => params.profile_smoothing, "m", [0.0, 200.0], "Window of the safe speed profile's smoothing (moving minimum then moving average; never above the unsmoothed profile)"),
            param!(Real "steer_tau" => params.steer_tau, "s", [0.001, 2.0], "First-order lag of the steering actuator the controller is told about (read by the actuator-aware designs and the MPC, controller 5; default = the plant's)"),
            param!(Real "steer_delay" => params.steer_delay, "s", [0.0, 1.0], "Dead time of the steering actuator the controller is told about (read by the actuator-aware designs and the MPC, controller 5; default = the plant's)"),
            param!(Real "steer_rate_max" => params.steer_rate_max, "rad/s", [0.01, 10.0], "Road-wheel steering-rate limit the controller is told about (30 deg/s = the plant's)"),
            param!(Integer "lateral_design" => params.lateral_design, [1, 2], "Lateral design of controllers 1 and 2: 1 = the paper's robust LMI state feedback (errata-corrected), 2 = the actuator-aware design (docs/controller.md section 7)"),
            param!(Real "aware_vx_min" => params.aware_vx_min, "m/s", [0.5, 79.5], "Lower end of the actuator-aware design's speed triangle (lateral_design = 2, lqr_actuator)"),
            param!(Real "aware_vx_max" => params.aware_vx_max, "m/s", [1.0, 80.0], "Upper end of the actuator-aware design's speed triangle; must exceed aware_vx_min"),
            param!(Real "aware_gamma_factor" => params.aware_gamma_factor, "1", [1.01, 20.0], "f in gamma = f * gamma* of the actuator-aware synthesis' minimum-gain-energy step (errata 12), before the back-off"),
            param!(Real "aware_tol_ey" => params.aware_tol_ey, "m", [1.0e-4, 10.0], "Lateral-error tolerance of the actuator-aware design's performance output (Bryson's rule)"),
            param!(Real "aware_tol_epsi" => params.aware_tol_epsi, "rad", [1.0e-5, 1.0], "Heading-error tolerance of the actuator-aware design (Bryson's rule; 0.5 deg)"),
            param!(Real "aware_tol_delta" => params.aware_tol_delta, "rad", [1.0e-4, 1.0], "Feedback-steering tolerance of the actuator-aware design (Bryson's rule)"),
            param!(Real "aware_tol_tint" => params.aware_tol_tint, "s", [0.01, 100.0], "Time scale of the integral of e_y in the actuator-aware design's performance output"),
            param!(Boolean "adapt_stiffness" => params.adapt_stiffness, "The actuator-aware design estimates the cornering stiffness online for its feedforward"),
            param!(Real "adapt_min" => params.adapt_min, "1", [0.01, 1.0], "Lower bound of the stiffness estimate as a factor of the nominal ratios (below the certified box on purpose)"),
            param!(Real "adapt_max" => params.adapt_max, "1", [1.0, 10.0], "Upper bound of the stiffness estimate as a factor of the nominal ratios"),
            param!(Real "adapt_t_forget" => params.adapt_t_forget, "s", [0.1, 1000.0], "Forgetting time constant of the stiffness estimate"),
            param!(Real "adapt_alpha_min" => params.adapt_alpha_min, "rad", [0.0, 0.5], "Smallest filtered slip angle that updates the stiffness estimate (excitation gate)"),
            param!(Boolean "ff_inverse" => params.ff_inverse, "The actuator-aware feedforward inverts the single-track model along the path (false: steady state of the previewed curvature)"),
            param!(Boolean "lqr_actuator" => params.lqr_actuator, "Controller 3 is the LQR on the actuator-augmented error model with steady-state-compensated errors (false: the plain LQR)"),
            param!(Real "sample_time" => params.sample_time, "s", [1.0e-4, 1.0], "Sample time the actuator-aware design is certified for (the communication step)"),
            // The MPC (controller 5); ranges = control::params::MPC_RANGES.
            param!(Real "mpc_q_ey" => params.mpc_q_ey, "1", [1.0e-6, 1.0e9], "MPC (controller 5) weight on e_y^2 per prediction step, 1/m2; default 1/(0.05 m)^2 (Bryson's rule)"),
            param!(Real "mpc_q_epsi" => params.mpc_q_epsi, "1", [0.0, 1.0e9], "MPC weight on (e_psi - e_psi_ref)^2 per step, e_psi_ref = -beta_ss, 1/rad2; default 1/(0.125 deg)^2"),
            param!(Real "mpc_r" => params.mpc_r, "1", [1.0e-6, 1.0e9], "MPC weight on (u - delta_ref)^2 per step, delta_ref = (L + K_us vx^2) rho, 1/rad2; default 1/(0.05 rad)^2"),
            param!(Real "mpc_r_rate" => params.mpc_r_rate, "1", [0.0, 1.0e9], "MPC weight on the planned steering rate ((u_k - u_k-1)/mpc_dt)^2 per step, s2/rad2; default 1/(30 deg/s)^2"),
            param!(Real "mpc_horizon" => params.mpc_horizon, "1", [1.0, 200.0], "MPC prediction horizon N in steps of mpc_dt (a whole number)"),
            param!(Real "mpc_dt" => params.mpc_dt, "s", [0.005, 0.5], "MPC prediction step (exact zero-order-hold discretisation per speed)"),
            param!(Real "mpc_max_iter" => params.mpc_max_iter, "1", [1.0, 1000.0], "MPC interior-point iteration budget per sample (a whole number); a QP not solved within it gives the fallback command"),
            param!(Real "mpc_time_limit" => params.mpc_time_limit, "s", [0.0, 10.0], "MPC wall-clock budget per QP, 0 = none (a simulation's result then does not depend on the machine's load)"),
            // OpenDRIVE paths: which lane of which road `path` = "*.xodr" follows (read by every controller).
            param!(String "road_id" => road_id, "Road of an OpenDRIVE path (path = '*.xodr') to follow: the id attribute of a <road>; '' = the first road outside junctions"),
            param!(Integer "lane_id" => lane_id, [-100, 100], "Lane of that road whose centre line is the path (< 0 right of the reference line, > 0 left); 0 = the outermost driving lane on the traffic side"),
            // Reuse of verified syntheses inside the process (control::design::reuse).
            param!(Boolean "reuse_synthesis" => design.reuse_synthesis, "Reuse a verified synthesis of an earlier instance in this process whose design inputs are bit-identical (same gains, no new solve; calculated parameter synthesis_reused); false: always solve"),
            // The SDP solver of the paper's design (control::lmi::LmiSolver).
            param!(Integer "lmi_solver" => design.lmi_solver, [1, 2], "SDP solver of the paper's LMI design (lateral_design = 1, controllers 1 and 2): 1 = clarabel, 2 = the native dense interior-point solver of the actuator-aware design (the same LMIs and verification, several times faster; gamma* and gains agree with clarabel's to the solver tolerance)"),
        ],
    ),
];

/// First value reference after the late variables (`crate::late`: the fixed ones, then three
/// vertices of actuator-aware gains).
const AFTER_LATE: u32 = PARAMETERS[1].first_vr()
    + PARAMETERS[1].params().len() as u32
    + crate::late::LateVar::ALL.len() as u32
    + 3 * crate::late::AWARE_STATES.len() as u32;

/// The parameters added after the late variables (so that every earlier value reference stays):
/// the FMU's own behaviour, read by every controller, then later additions.
pub const END_PARAMETERS: ParamTable<ControllerSetup> = ParamTable::new(
    AFTER_LATE,
    &[
        param!(Integer "path_end_mode" => path_end_mode, [1, 2], "Behaviour past the end of the path (output path_end true): 1 = keep following the end tangent and brake to a stop at the speed profile's deceleration limit, fmi2DoStep returns fmi2OK (a master stepping to a fixed stop time past the end finishes); 2 = the next fmi2DoStep returns fmi2Discard with fmi2Terminated = true"),
        // The MPC's QP solver (control::lateral::mpc::QpSolver).
        param!(Integer "mpc_qp_solver" => params.mpc_qp_solver, [1, 2], "QP solver of the MPC (controller 5): 1 = clarabel, 2 = the native dense interior-point solver (default: the same QP in its dense form; no heap allocation per sample; plans within 5e-4 rad of clarabel's, docs/controller.md section 2.10)"),
    ],
);

/// Every parameter with its value reference, in declaration order of the blocks.
pub fn parameters() -> impl Iterator<Item = (u32, &'static Param<ControllerSetup>)> {
    PARAMETERS
        .iter()
        .flat_map(ParamTable::iter)
        .chain(END_PARAMETERS.iter())
}

const STATES: [&str; 4] = ["ey", "epsi", "vy", "r"];

/// The variable declared for a handle.
pub fn declare(v: CtrlVar) -> Variable {
    use CtrlVar::*;
    match v {
        X => Variable::input(
            "X",
            0.0,
            "m",
            "Measured ground x position of the CG (plant output X)",
        )
        .range(-1.0e7, 1.0e7),
        Y => Variable::input(
            "Y",
            0.0,
            "m",
            "Measured ground y position of the CG (plant output Y)",
        )
        .range(-1.0e7, 1.0e7),
        Psi => Variable::input(
            "psi",
            0.0,
            "rad",
            "Measured yaw angle (plant output psi, not wrapped)",
        )
        .range(-1.0e6, 1.0e6),
        Vx => Variable::input(
            "vx",
            0.0,
            "m/s",
            "Measured longitudinal velocity (plant output vx)",
        )
        .range(-100.0, 100.0),
        Vy => Variable::input(
            "vy",
            0.0,
            "m/s",
            "Measured lateral velocity, + left (plant output vy)",
        )
        .range(-100.0, 100.0),
        R => Variable::input("r", 0.0, "rad/s", "Measured yaw rate (plant output r)")
            .range(-50.0, 50.0),
        DeltaCmd => Variable::output(
            "delta_cmd",
            "rad",
            "Front road-wheel angle command after the limits (eq. 37-39), to the plant's delta_cmd",
        ),
        FxCmd => Variable::output(
            "Fx_cmd",
            "N",
            "Total longitudinal force command (eq. 45 / 58), to the plant's Fx_cmd",
        ),
        EY => Variable::output(
            "e_y",
            "m",
            "Lateral error to the closest path point, + vehicle left of the path (eq. 10)",
        ),
        EPsi => Variable::output(
            "e_psi",
            "rad",
            "Heading error psi - psi_d wrapped to (-pi, pi] (eq. 10)",
        ),
        S => Variable::output("s", "m", "Arc length of the closest path point"),
        Kappa => Variable::output("kappa", "1/m", "Path curvature at s"),
        KappaPreview => Variable::output(
            "kappa_preview",
            "1/m",
            "Mean curvature over the preview window used by the feedforward (eq. 8, errata 2)",
        ),
        VxRef => Variable::output(
            "vx_ref",
            "m/s",
            "Reference speed from the safe speed profile (eq. 51-57)",
        ),
        AxRef => Variable::output(
            "ax_ref",
            "m/s2",
            "Reference acceleration from the safe speed profile",
        ),
        Ex => Variable::output("e_x", "m/s", "Speed error vx_ref - vx (eq. 44)"),
        DeltaFfw => Variable::output(
            "delta_ffw",
            "rad",
            "Feedforward steering angle (eq. 9, errata 1-3)",
        ),
        DeltaFb => Variable::output(
            "delta_fb",
            "rad",
            "Feedback steering angle (eq. 36, or the baseline's law)",
        ),
        DeltaLimit => Variable::output(
            "delta_limit",
            "rad",
            "Magnitude bound on the steering command (eq. 38-39, errata 16)",
        ),
        MHat => Variable::output(
            "m_hat",
            "kg",
            "Mass estimate 1/tau_hat (eq. 41; controller 2: m_nom)",
        ),
        W5Hat => Variable::output(
            "w5_hat",
            "m/s2",
            "Disturbance estimate w5_hat (eq. 41; controller 2: 0)",
        ),
        Sliding => Variable::output(
            "S",
            "m/s",
            "Sliding variable S = e_x + xi * int(e_x) (eq. 44)",
        ),
        IntEx => Variable::output(
            "int_ex",
            "m",
            "Integral of the speed error (anti-windup clamped)",
        ),
        PathEnd => Variable::output_boolean(
            "path_end",
            "The vehicle has reached the end of the path (then, per path_end_mode: 1 = it follows the end tangent and brakes to a stop; 2 = the next doStep returns fmi2Discard with fmi2Terminated = true)",
        ),
        Controller | PathSpec | Formulation | Smc2Literal => {
            let block = &PARAMETERS[0];
            let i = (v.vr() - block.first_vr()) as usize;
            block.params()[i].variable(&ControllerSetup::default(), v.vr())
        }
        GammaStar => Variable::calculated(
            "gamma_star",
            "1",
            "Optimal H-infinity level gamma* of the LMI synthesis, the paper's (lateral_design = 1) or the actuator-aware one (lateral_design = 2) (0 for controllers 3-5)",
        ),
        Gamma => Variable::calculated(
            "gamma",
            "1",
            "H-infinity level certified by the gains: gamma_factor * gamma* (lateral_design = 1) or aware_gamma_factor * aware_backoff * gamma* (lateral_design = 2)",
        ),
        SynthesisTime => Variable::calculated(
            "synthesis_time",
            "s",
            "Wall-clock time of the synthesis including verification",
        ),
        SynthesisIterations => Variable::calculated(
            "synthesis_iterations",
            "1",
            "Interior-point iterations of the synthesis",
        ),
        LmiMaxEig => Variable::calculated(
            "lmi_max_eig",
            "1",
            "Largest eigenvalue over all rebuilt LMIs (a posteriori check, must be < 0; scaled units with lateral_design = 2)",
        ),
        ClosedLoopMaxRe => Variable::calculated(
            "closed_loop_max_re",
            "1/s",
            "Largest closed-loop eigenvalue real part over the frozen parameter grid (must be < 0; lateral_design = 1: the sampled check of lateral_design = 2 is aware_sampled_max_radius)",
        ),
        _ => {
            let k = (v.vr() - K1Ey.vr()) as usize;
            let (vertex, state) = (k / 4, k % 4);
            let vtx = [
                "(vx_min, 1/vx_min)",
                "(vx_min, 1/vx_max)",
                "(vx_max, 1/vx_min)",
                "(vx_max, 1/vx_max)",
            ][vertex];
            Variable::calculated(
                &format!("K{}_{}", vertex + 1, STATES[state]),
                "1",
                &format!(
                    "Vertex gain K{} {vtx} on {} (eq. 36; delta_fb = sum h_i K_i x; lateral_design = 1, see aware_K* for 2)",
                    vertex + 1,
                    STATES[state]
                ),
            )
        }
    }
}

/// Every variable, in value-reference order.
pub fn variables() -> Vec<Variable> {
    CtrlVar::ALL
        .iter()
        .map(|&v| {
            let mut var = declare(v);
            var.value_reference = v.vr();
            var
        })
        .chain(PARAMETERS[1].variables(&ControllerSetup::default()))
        .chain(crate::late::variables())
        .chain(END_PARAMETERS.variables(&ControllerSetup::default()))
        .collect()
}

/// Communication step of the default experiment [s] (the controller's sample time in the paper's
/// setup).
pub const DEFAULT_STEP_SIZE: f64 = 0.01;

/// The whole interface.
pub fn model_info() -> ModelInfo {
    let mut cats = fmi2::STANDARD_LOG_CATEGORIES.to_vec();
    cats.push(LogCategory { name: "logSynthesis", description: "LMI synthesis summary: status, iterations, time, gamma, gains, verification margins" });
    ModelInfo::new(
        "PathController",
        "PathController",
        "Integrated lateral + longitudinal path-following controller: curvature-preview feedforward, robust H-infinity LMI state feedback synthesised in the FMU, steering/rollover limits, RBF-NN adaptive sliding-mode speed control, safe speed profile; and baselines",
        env!("CARGO_PKG_VERSION"),
        cats,
        DefaultExperiment { start_time: 0.0, stop_time: 12.0, tolerance: 1e-6, step_size: DEFAULT_STEP_SIZE },
        variables(),
    )
    .expect("PathController's declaration is valid (checked by the declaration test)")
}

//! PathController's interface: one declaration from which the variables, start values, get/set
//! dispatch, `modelDescription.xml` and GUID are all derived.
//!
//! Inputs are the plant's outputs of the same names; `delta_cmd` and `Fx_cmd` connect to the
//! plant's inputs. Real parameters are one table ([`REAL_PARAMETERS`]) over the fields of
//! `control::ControllerParams`, whose defaults are the start values (see `docs/controller.md`).

use control::params::ControllerParams;
use model_description::{DefaultExperiment, LogCategory, ModelInfo, Variable};

model_description::variables! {
    /// Handles of PathController's variables other than the Real parameter table.
    pub enum CtrlVar {
        // inputs
        X, Y, Psi, Vx, Vy, R,
        // outputs
        DeltaCmd, FxCmd, EY, EPsi, S, Kappa, KappaPreview, VxRef, AxRef, Ex, DeltaFfw, DeltaFb, DeltaLimit,
        MHat, W5Hat, Sliding, IntEx, PathEnd,
        // non-Real parameters
        Controller, PathSpec, Formulation, Smc2Literal,
        // calculated parameters: synthesis results
        GammaStar, Gamma, SynthesisTime, SynthesisIterations, LmiMaxEig, ClosedLoopMaxRe,
        K1Ey, K1Epsi, K1Vy, K1R, K2Ey, K2Epsi, K2Vy, K2R, K3Ey, K3Epsi, K3Vy, K3R, K4Ey, K4Epsi, K4Vy, K4R,
    }
}

/// One Real parameter: FMU name, unit, range, description, and the field it sets.
pub struct RealParam {
    /// FMU variable name.
    pub name: &'static str,
    /// Unit.
    pub unit: &'static str,
    /// Declared minimum.
    pub min: f64,
    /// Declared maximum.
    pub max: f64,
    /// Description (cites the paper's equation / errata item).
    pub description: &'static str,
    /// The `ControllerParams` field.
    pub field: fn(&mut ControllerParams) -> &mut f64,
}

macro_rules! p {
    ($name:literal, $field:ident, $unit:literal, $min:expr, $max:expr, $desc:literal) => {
        RealParam {
            name: $name,
            unit: $unit,
            min: $min,
            max: $max,
            description: $desc,
            field: |p| &mut p.$field,
        }
    };
}

/// The Real parameters, in value-reference order after [`CtrlVar`].
pub const REAL_PARAMETERS: &[RealParam] = &[
    p!(
        "v_cruise",
        v_cruise,
        "m/s",
        0.5,
        60.0,
        "Desired speed where curvature and friction allow (safe speed profile cap, eq. 53)"
    ),
    p!(
        "mu_est",
        mu_est,
        "1",
        0.05,
        1.5,
        "Friction estimate for the feedforward yaw-rate limit (eq. 9) and the safe speed profile (eq. 51-57)"
    ),
    p!(
        "m_nom",
        m_nom,
        "kg",
        200.0,
        10000.0,
        "Design mass: feedforward gradient G (eq. 6), initial mass estimate, controller 2's eq. 58"
    ),
    p!(
        "Iz_nom",
        iz_nom,
        "kg.m2",
        100.0,
        20000.0,
        "Design yaw inertia (controller 2 and LQR design model)"
    ),
    p!(
        "m_min",
        m_min,
        "kg",
        200.0,
        10000.0,
        "Smallest mass of the robust design box (eq. 15, errata 5)"
    ),
    p!(
        "m_max",
        m_max,
        "kg",
        200.0,
        10000.0,
        "Largest mass of the robust design box (eq. 15, errata 5)"
    ),
    p!(
        "Iz_min",
        iz_min,
        "kg.m2",
        100.0,
        20000.0,
        "Smallest yaw inertia of the robust design box (eq. 16, errata 5)"
    ),
    p!(
        "Iz_max",
        iz_max,
        "kg.m2",
        100.0,
        20000.0,
        "Largest yaw inertia of the robust design box (eq. 16, errata 5)"
    ),
    p!(
        "lf",
        lf,
        "m",
        0.2,
        5.0,
        "Design distance CG to front axle (eq. 4, 12)"
    ),
    p!(
        "lr",
        lr,
        "m",
        0.2,
        5.0,
        "Design distance CG to rear axle (eq. 4, 12)"
    ),
    p!(
        "Cf0",
        cf0,
        "N/rad",
        1000.0,
        1.0e6,
        "Nominal front axle cornering stiffness (eq. 14)"
    ),
    p!(
        "Cr0",
        cr0,
        "N/rad",
        1000.0,
        1.0e6,
        "Nominal rear axle cornering stiffness (eq. 14)"
    ),
    p!(
        "C_unc",
        c_unc,
        "1",
        0.0,
        0.9,
        "Relative cornering-stiffness uncertainty C~/C0 (eq. 14)"
    ),
    p!(
        "h_g",
        h_g,
        "m",
        0.05,
        3.0,
        "CG height for the rollover steering limit (eq. 38, errata 16)"
    ),
    p!(
        "track",
        track,
        "m",
        0.5,
        3.0,
        "Track width b for the rollover steering limit (eq. 38, errata 16)"
    ),
    p!(
        "vx_min",
        vx_min,
        "m/s",
        0.5,
        80.0,
        "Lower end of the speed-scheduling polytope (eq. 18)"
    ),
    p!(
        "vx_max",
        vx_max,
        "m/s",
        0.5,
        80.0,
        "Upper end of the speed-scheduling polytope (eq. 18)"
    ),
    p!(
        "gamma_factor",
        gamma_factor,
        "1",
        1.01,
        20.0,
        "gamma = gamma_factor * gamma* in the regularised synthesis (errata 12); raised automatically (x1.25 up to 20) until the loop is stable with the 0.1 s steering lag and 0.05 s dead time (errata 14)"
    ),
    p!(
        "t_preview",
        t_preview,
        "s",
        0.0,
        5.0,
        "Feedforward preview time (eq. 7-8, errata 2)"
    ),
    p!(
        "S_delta",
        s_delta,
        "1",
        0.1,
        1.0,
        "Steering safety factor (eq. 39)"
    ),
    p!("sf_v", sf_v, "1", 0.1, 1.0, "Speed safety factor (eq. 53)"),
    p!(
        "sf_ax",
        sf_ax,
        "1",
        0.1,
        1.0,
        "Acceleration safety factor (eq. 55)"
    ),
    p!(
        "delta_max",
        delta_max,
        "rad",
        0.01,
        1.2,
        "Steering-system limit (eq. 39)"
    ),
    p!(
        "drive_share",
        drive_share,
        "1",
        0.05,
        1.0,
        "Load share of the driven axle for traction in the speed profile (errata 23)"
    ),
    p!(
        "ax_max",
        ax_max,
        "m/s2",
        0.1,
        15.0,
        "Comfort cap on the speed profile's |ax|"
    ),
    p!(
        "Fx_max",
        fx_max,
        "N",
        0.0,
        1.0e5,
        "Largest drive force command"
    ),
    p!(
        "Fx_min",
        fx_min,
        "N",
        -1.0e5,
        0.0,
        "Most negative (braking) force command"
    ),
    p!(
        "xi",
        xi,
        "1/s",
        0.0,
        100.0,
        "xi of the sliding surface S = e_x + xi * int(e_x) (eq. 44)"
    ),
    p!(
        "eta",
        eta,
        "m/s2",
        0.0,
        100.0,
        "Reaching term eta (eq. 45; eq. 58 per smc2_literal)"
    ),
    p!(
        "k_s",
        k_s,
        "1/s",
        0.0,
        100.0,
        "Proportional reaching gain k_s (eq. 45)"
    ),
    p!(
        "phi",
        phi,
        "m/s",
        1.0e-4,
        10.0,
        "Boundary layer of sat(S/phi) replacing sgn (errata 20)"
    ),
    p!(
        "int_max",
        int_max,
        "m",
        0.0,
        1000.0,
        "Anti-windup clamp of |int(e_x)|"
    ),
    p!(
        "sigma_w",
        sigma_w,
        "1",
        0.0,
        1.0e4,
        "w5 adaptation gain sigma_w (eq. 49), per m"
    ),
    p!(
        "sigma_m",
        sigma_m,
        "1",
        0.0,
        1.0,
        "tau adaptation gain sigma_m (eq. 49 with Fx, errata 19), s2/(kg2.m)"
    ),
    p!(
        "rbf_step_e",
        rbf_step_e,
        "m/s",
        1.0e-3,
        100.0,
        "Spacing of the RBF node centres along e_x (eq. 42)"
    ),
    p!(
        "rbf_step_i",
        rbf_step_i,
        "m",
        1.0e-3,
        100.0,
        "Spacing of the RBF node centres along int(e_x) (eq. 42)"
    ),
    p!(
        "rbf_width",
        rbf_width,
        "1",
        1.0e-3,
        100.0,
        "Gaussian width b of the RBF nodes (eq. 42, errata 17)"
    ),
    p!(
        "dead_zone",
        dead_zone,
        "m/s",
        0.0,
        10.0,
        "No adaptation while |S| <= dead_zone (errata 20)"
    ),
    p!(
        "leakage",
        leakage,
        "1/s",
        0.0,
        100.0,
        "Leakage of the adaptive weights towards their initial values"
    ),
    p!(
        "w_max",
        w_max,
        "m/s2",
        0.0,
        100.0,
        "Projection bound of the w5 weights"
    ),
    p!(
        "lqr_q_ey",
        lqr_q_ey,
        "1",
        0.0,
        1.0e6,
        "LQR baseline weight on e_y^2 (controller 3), 1/m2"
    ),
    p!(
        "lqr_q_epsi",
        lqr_q_epsi,
        "1",
        0.0,
        1.0e6,
        "LQR baseline weight on e_psi^2 (controller 3), 1/rad2"
    ),
    p!(
        "lqr_q_vy",
        lqr_q_vy,
        "1",
        0.0,
        1.0e6,
        "LQR baseline weight on v_y^2 (controller 3), s2/m2"
    ),
    p!(
        "lqr_q_r",
        lqr_q_r,
        "1",
        0.0,
        1.0e6,
        "LQR baseline weight on r^2 (controller 3), s2/rad2"
    ),
    p!(
        "lqr_r",
        lqr_r,
        "1",
        1.0e-6,
        1.0e6,
        "LQR baseline weight on delta_fb^2 (controller 3), 1/rad2"
    ),
    p!(
        "k_stanley",
        k_stanley,
        "1/s",
        0.0,
        100.0,
        "Stanley baseline cross-track gain (controller 4)"
    ),
    p!(
        "k_soft",
        k_soft,
        "m/s",
        0.0,
        100.0,
        "Stanley baseline softening speed (controller 4)"
    ),
    p!(
        "k_yaw",
        k_yaw,
        "s",
        0.0,
        10.0,
        "Stanley baseline yaw-rate damping (controller 4)"
    ),
    // Appended after the first release of the table: value references of existing parameters stay.
    p!(
        "profile_smoothing",
        profile_smoothing,
        "m",
        0.0,
        200.0,
        "Window of the safe speed profile's smoothing (moving minimum then moving average; never above the unsmoothed profile)"
    ),
    p!(
        "steer_tau",
        steer_tau,
        "s",
        0.001,
        2.0,
        "First-order lag of the steering actuator the controller is told about (designs that model the actuator; default = the plant's)"
    ),
    p!(
        "steer_delay",
        steer_delay,
        "s",
        0.0,
        1.0,
        "Dead time of the steering actuator the controller is told about (default = the plant's)"
    ),
    p!(
        "steer_rate_max",
        steer_rate_max,
        "rad/s",
        0.01,
        10.0,
        "Road-wheel steering-rate limit the controller is told about (30 deg/s = the plant's)"
    ),
];

/// Value reference of the i-th Real parameter.
pub fn real_param_vr(i: usize) -> u32 {
    (CtrlVar::ALL.len() + i) as u32
}

const STATES: [&str; 4] = ["ey", "epsi", "vy", "r"];

/// The variable declared for a handle.
pub fn declare(v: CtrlVar) -> Variable {
    use CtrlVar::*;
    let d = ControllerParams::default();
    match v {
        X => Variable::input("X", 0.0, "m", "Measured ground x position of the CG (plant output X)").range(-1.0e7, 1.0e7),
        Y => Variable::input("Y", 0.0, "m", "Measured ground y position of the CG (plant output Y)").range(-1.0e7, 1.0e7),
        Psi => Variable::input("psi", 0.0, "rad", "Measured yaw angle (plant output psi, not wrapped)").range(-1.0e6, 1.0e6),
        Vx => Variable::input("vx", 0.0, "m/s", "Measured longitudinal velocity (plant output vx)").range(-100.0, 100.0),
        Vy => Variable::input("vy", 0.0, "m/s", "Measured lateral velocity, + left (plant output vy)").range(-100.0, 100.0),
        R => Variable::input("r", 0.0, "rad/s", "Measured yaw rate (plant output r)").range(-50.0, 50.0),
        DeltaCmd => Variable::output("delta_cmd", "rad", "Front road-wheel angle command after the limits (eq. 37-39), to the plant's delta_cmd"),
        FxCmd => Variable::output("Fx_cmd", "N", "Total longitudinal force command (eq. 45 / 58), to the plant's Fx_cmd"),
        EY => Variable::output("e_y", "m", "Lateral error to the closest path point, + vehicle left of the path (eq. 10)"),
        EPsi => Variable::output("e_psi", "rad", "Heading error psi - psi_d wrapped to (-pi, pi] (eq. 10)"),
        S => Variable::output("s", "m", "Arc length of the closest path point"),
        Kappa => Variable::output("kappa", "1/m", "Path curvature at s"),
        KappaPreview => Variable::output("kappa_preview", "1/m", "Mean curvature over the preview window used by the feedforward (eq. 8, errata 2)"),
        VxRef => Variable::output("vx_ref", "m/s", "Reference speed from the safe speed profile (eq. 51-57)"),
        AxRef => Variable::output("ax_ref", "m/s2", "Reference acceleration from the safe speed profile"),
        Ex => Variable::output("e_x", "m/s", "Speed error vx_ref - vx (eq. 44)"),
        DeltaFfw => Variable::output("delta_ffw", "rad", "Feedforward steering angle (eq. 9, errata 1-3)"),
        DeltaFb => Variable::output("delta_fb", "rad", "Feedback steering angle (eq. 36, or the baseline's law)"),
        DeltaLimit => Variable::output("delta_limit", "rad", "Magnitude bound on the steering command (eq. 38-39, errata 16)"),
        MHat => Variable::output("m_hat", "kg", "Mass estimate 1/tau_hat (eq. 41; controller 2: m_nom)"),
        W5Hat => Variable::output("w5_hat", "m/s2", "Disturbance estimate w5_hat (eq. 41; controller 2: 0)"),
        Sliding => Variable::output("S", "m/s", "Sliding variable S = e_x + xi * int(e_x) (eq. 44)"),
        IntEx => Variable::output("int_ex", "m", "Integral of the speed error (anti-windup clamped)"),
        PathEnd => Variable::output_boolean("path_end", "The vehicle has reached the end of the path (the next doStep returns fmi2Discard with fmi2Terminated = true)"),
        Controller => Variable::parameter_integer("controller", d.controller, "1 = the paper's integrated controller (robust LMI + RBF-SMC), 2 = the paper's controller 2 (LMI with Cf/Cr uncertainty only + exponential-reaching SMC, eq. 58), 3 = LQR + feedforward, 4 = Stanley + feedforward").range(1.0, 4.0),
        PathSpec => Variable::parameter_string("path", "dlc", "Reference path: 'dlc' (double lane change), 'ramp' (highway exit), or a CSV file (columns x,y with header; relative names are looked up in the FMU's resources, then the working directory)"),
        Formulation => Variable::parameter_integer("formulation", 1, "LMI formulation: 1 = exact vertex LMIs (errata 11), 2 = the paper's Theorem 1 as printed (eq. 28; infeasible for the paper's uncertainty set, errata 10)").range(1.0, 2.0),
        Smc2Literal => Variable::parameter_boolean("smc2_literal", d.smc2_literal, "Controller 2 uses eq. 58 literally (eta, k_s in N) instead of the fair reading scaled by m_nom (errata 21)"),
        GammaStar => Variable::calculated("gamma_star", "1", "Optimal H-infinity level gamma* of the LMI synthesis (0 for controllers 3, 4)"),
        Gamma => Variable::calculated("gamma", "1", "H-infinity level gamma = gamma_factor * gamma* certified by the gains"),
        SynthesisTime => Variable::calculated("synthesis_time", "s", "Wall-clock time of the synthesis including verification"),
        SynthesisIterations => Variable::calculated("synthesis_iterations", "1", "Interior-point iterations of the synthesis"),
        LmiMaxEig => Variable::calculated("lmi_max_eig", "1", "Largest eigenvalue over all rebuilt LMIs (a posteriori check, must be < 0)"),
        ClosedLoopMaxRe => Variable::calculated("closed_loop_max_re", "1/s", "Largest closed-loop eigenvalue real part over the frozen parameter grid (must be < 0)"),
        _ => {
            let k = (v.vr() - K1Ey.vr()) as usize;
            let (vertex, state) = (k / 4, k % 4);
            let vtx = ["(vx_min, 1/vx_min)", "(vx_min, 1/vx_max)", "(vx_max, 1/vx_min)", "(vx_max, 1/vx_max)"][vertex];
            Variable::calculated(
                &format!("K{}_{}", vertex + 1, STATES[state]),
                "1",
                &format!("Vertex gain K{} {vtx} on {} (eq. 36; delta_fb = sum h_i K_i x)", vertex + 1, STATES[state]),
            )
        }
    }
}

/// Every variable, in value-reference order.
pub fn variables() -> Vec<Variable> {
    let d = ControllerParams::default();
    let mut vars: Vec<Variable> = CtrlVar::ALL.iter().map(|&v| declare(v)).collect();
    for rp in REAL_PARAMETERS {
        let mut dd = d;
        let start = *(rp.field)(&mut dd);
        vars.push(
            Variable::parameter(rp.name, start, rp.unit, rp.description).range(rp.min, rp.max),
        );
    }
    vars
}

/// Communication step of the default experiment [s] (the controller's sample time in the paper's
/// setup).
pub const DEFAULT_STEP_SIZE: f64 = 0.01;

/// The whole interface.
pub fn model_info() -> ModelInfo {
    let mut cats = fmi2::STANDARD_LOG_CATEGORIES.to_vec();
    cats.push(LogCategory { name: "logSynthesis", description: "LMI synthesis summary: status, iterations, time, gamma, gains, verification margins" });
    let vars = variables();
    let idx: Vec<usize> = (0..vars.len()).collect();
    ModelInfo::from_handles(
        "PathController",
        "PathController",
        "Integrated lateral + longitudinal path-following controller: curvature-preview feedforward, robust H-infinity LMI state feedback synthesised in the FMU, steering/rollover limits, RBF-NN adaptive sliding-mode speed control, safe speed profile; and baselines",
        env!("CARGO_PKG_VERSION"),
        cats,
        DefaultExperiment { start_time: 0.0, stop_time: 12.0, tolerance: 1e-6, step_size: DEFAULT_STEP_SIZE },
        &idx,
        |i| vars[i].clone(),
    )
    .expect("PathController's declaration is valid (checked by the declaration test)")
}

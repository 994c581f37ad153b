//! All controller parameters with documented defaults and reasons ([`ControllerParams`]), as
//! plain data; which controller reads which of them (`usage.rs`: the [`Part`]s of each
//! controller), their validation, only of what the selected controller reads
//! ([`ControllerParams::validate`], in `validate.rs`), and the parameter groups of each
//! component (`groups.rs`: feedforward, limits, speed profile, longitudinal laws). The design
//! step ([`crate::design`]) maps them to the design models.
//!
//! The FMU exposes each field as a parameter of the same name (`Cf0` for `cf0`, `Iz_nom` for
//! `iz_nom`, `S_delta` for `s_delta`, …); plain Rust sets them with struct-update syntax
//! (`ControllerParams { v_cruise: 15.0, ..ControllerParams::default() }`). Defaults describe the
//! paper's DLC case (Sect. 4.1) on the C-class plant of the `vehicle` crate; the ramp case changes
//! `v_cruise` and `mu_est`.

mod groups;
mod usage;
mod validate;

pub use usage::Part;
pub use validate::{MPC_RANGES, Rule};

use std::fmt;

/// Which controller `PathController` runs (`controller` parameter).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControllerKind {
    /// 1: the paper's integrated controller: robust LMI feedback designed for Cf, Cr, m and Iz
    /// uncertainty + RBF-NN adaptive SMC.
    Integrated = 1,
    /// 2: the paper's comparison: LMI feedback with Cf, Cr uncertainty only (m, Iz at nominal) +
    /// SMC with exponential reaching law (eq. 58).
    Comparison = 2,
    /// 3: LQR on the same error model (nominal parameters), speed-scheduled, + feedforward.
    Lqr = 3,
    /// 4: Stanley steering law + feedforward.
    Stanley = 4,
    /// 5: linear time-varying MPC on the error model with the steering actuator (QP per sample)
    /// + the RBF-SMC speed loop ([`crate::lateral::mpc`]).
    Mpc = 5,
}

impl ControllerKind {
    /// From the integer `controller` parameter.
    pub fn from_index(i: i32) -> Option<Self> {
        match i {
            1 => Some(Self::Integrated),
            2 => Some(Self::Comparison),
            3 => Some(Self::Lqr),
            4 => Some(Self::Stanley),
            5 => Some(Self::Mpc),
            _ => None,
        }
    }

    /// Whether this controller's lateral law needs LMI-synthesised gains
    /// ([`crate::lateral::scheduling::ScheduledGains`]).
    pub fn needs_lmi_gains(self) -> bool {
        matches!(self, Self::Integrated | Self::Comparison)
    }
}

/// An invalid or inconsistent parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamError {
    /// Parameter name (as in the FMU).
    pub name: &'static str,
    /// Value seen.
    pub value: f64,
    /// What is required.
    pub requirement: String,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "parameter {} = {}: {}",
            self.name, self.value, self.requirement
        )
    }
}

impl std::error::Error for ParamError {}

/// Controller parameters (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerParams {
    /// `controller`: 1 integrated (paper), 2 comparison (paper eq. 58), 3 LQR, 4 Stanley,
    /// 5 MPC. Default 1.
    pub controller: i32,
    /// `v_cruise`: desired speed where curvature allows \[m/s\]. Default 25 (paper Sect. 4.1 DLC).
    pub v_cruise: f64,
    /// `mu_est`: friction estimate for the feedforward limit (eq. 9) and the speed profile
    /// (eq. 51–57) \[-\]. Default 0.75 (paper Sect. 4.1).
    pub mu_est: f64,
    /// `m_nom`: design mass for the feedforward gradient G, the initial τ̂ and controller 2's
    /// eq. (58) \[kg\]. Default 1200 (paper Sect. 4).
    pub m_nom: f64,
    /// `Iz_nom`: design yaw inertia (controller 2's and the LQR's model) \[kg·m²\]. Default 1081
    /// (paper Sect. 4).
    pub iz_nom: f64,
    /// `m_min`: smallest mass of the robust design (eq. 15) \[kg\]. Default 1200 (errata 10).
    pub m_min: f64,
    /// `m_max`: largest mass of the robust design (eq. 15) \[kg\]. Default 1600 (errata 10).
    pub m_max: f64,
    /// `Iz_min`: smallest yaw inertia (eq. 16) \[kg·m²\]. Default 1081 (errata 10).
    pub iz_min: f64,
    /// `Iz_max`: largest yaw inertia (eq. 16) \[kg·m²\]. Default 1900 (errata 10).
    pub iz_max: f64,
    /// `lf`: CG to front axle \[m\]. Default 1.06 (the plant's C-class value).
    pub lf: f64,
    /// `lr`: CG to rear axle \[m\]. Default 1.85 (the plant's C-class value; L = 2.91 m).
    pub lr: f64,
    /// `Cf0`: nominal front axle cornering stiffness (eq. 14) \[N/rad\]. Default 160000 (the
    /// plant's tyre at the static front load).
    pub cf0: f64,
    /// `Cr0`: nominal rear axle cornering stiffness (eq. 14) \[N/rad\]. Default 103500.
    pub cr0: f64,
    /// `C_unc`: relative cornering-stiffness uncertainty C̃/C0 (eq. 14) \[-\]. Default 0.3 (paper
    /// Sect. 4: 30 %).
    pub c_unc: f64,
    /// `h_g`: CG height for the rollover limit (eq. 38) \[m\]. Default 0.54 (C-class).
    pub h_g: f64,
    /// `track`: track width b for the rollover limit (eq. 38, errata 16) \[m\]. Default 1.675.
    pub track: f64,
    /// `vx_min`: lower end of the scheduling polytope (eq. 18) \[m/s\]. Default 5.
    pub vx_min: f64,
    /// `vx_max`: upper end of the scheduling polytope (eq. 18) \[m/s\]. Default 30.
    pub vx_max: f64,
    /// `gamma_factor`: γ = f·γ* for the regularised synthesis (errata 12) \[-\]. Default 2.5, the
    /// synthesis default: errata 12 suggests 1.2–1.5, but with 1.3 the minimum-energy gains
    /// destabilise the loop with the plant's 0.1 s steering lag + 0.05 s dead time (errata 14;
    /// see [`crate::lmi`]).
    pub gamma_factor: f64,
    /// `t_preview`: feedforward preview time Δt (eq. 7–8) \[s\]. Default 0.3: the mean-curvature
    /// window leads by ≈ t_preview/2 = 0.15 s, about the plant's steering dead time + lag. In the
    /// closed-loop DLC (controller 1) RMS e_y was 0.252 m at 0, 0.245 m at 0.2–0.3 and 0.29 m at
    /// 0.9 s: a weak optimum, not tuned further.
    pub t_preview: f64,
    /// `S_delta`: steering safety factor S_δ (eq. 39) \[-\]. Default 0.9 (paper).
    pub s_delta: f64,
    /// `sf_v`: speed safety factor (eq. 53) \[-\]. Default 0.9: the profile plans at most
    /// sf_v² = 81 % of μ g laterally. The paper's 0.95 (90 %, kept in the paper's design set,
    /// `pathfmu.designs.PAPER`) left the plant's tyres saturated (utilisation 1.28–1.37) on the
    /// ISO 3888-2 lane change, the mixed road's R 60 m bends and the μ ≈ 0.5 Monte Carlo draws;
    /// 0.9 is the largest value of the grid 0.95/0.93/0.92/0.91/0.90/0.87 for which all 300
    /// nominal-actuator draws of the study (seeds 1, 2) settle within 0.3 m (docs/controller.md §2.2).
    pub sf_v: f64,
    /// `sf_ax`: acceleration safety factor (eq. 55) \[-\]. Default 0.85 (paper).
    pub sf_ax: f64,
    /// `delta_max`: steering-system limit δ_flim (eq. 39) \[rad\]. Default 0.6 (the plant's lock).
    pub delta_max: f64,
    /// `drive_share`: static load share of the driven axle for traction in the speed profile
    /// (errata 23) \[-\]. Default 0.64 = lr/L, front-wheel drive as the plant.
    pub drive_share: f64,
    /// `ax_max`: comfort cap on the profile's |a_x| \[m/s²\]. Default 3.0.
    pub ax_max: f64,
    /// `profile_smoothing`: window of the speed profile's jerk smoothing \[m\] (not in the paper,
    /// see [`crate::longitudinal::speed_profile`]). Default 10: the deceleration ramps in over ≈ 0.7 s at 15 m/s.
    pub profile_smoothing: f64,
    /// `Fx_max`: largest force command \[N\] (0: no drive force). Default 8000 (≈ 0.58 g at
    /// 1410 kg; beyond any friction-limited traction of the test cases).
    pub fx_max: f64,
    /// `Fx_min`: most negative (braking) force command \[N\] (0: no braking). Default −15000
    /// (≈ 1.1 g).
    pub fx_min: f64,
    /// `xi`: ξ of the sliding surface S = e_x + ξ∫e_x (eq. 44) \[1/s\] (0: S = e_x). Default 1.0.
    pub xi: f64,
    /// `eta`: reaching term η (eq. 45; eq. 58 per `smc2_literal`) \[m/s²\]. Default 0.2. May be
    /// 0 while `k_s` > 0.
    pub eta: f64,
    /// `k_s`: proportional reaching gain k_s (eq. 45) \[1/s\]. Default 1.5. May be 0 while
    /// `eta` > 0.
    pub k_s: f64,
    /// `phi`: boundary layer Φ of sat(S/Φ) (errata 20) \[m/s\]. Default 0.05 (errata: 0.05–0.1).
    pub phi: f64,
    /// `int_max`: anti-windup clamp of |∫e_x| \[m\] (0: no integral). Default 5.
    pub int_max: f64,
    /// `sigma_w`: ŵ5 adaptation gain σ_w (eq. 49) \[1/m\]. Default 5: learns a 0.3 m/s² resistance
    /// within a few seconds at S ≈ 0.03 m/s.
    pub sigma_w: f64,
    /// `sigma_m`: τ̂ adaptation gain σ_m (eq. 49 with F_x, errata 19) \[s²/(kg²·m)\]. Default 1e-6:
    /// σ_m F_x² ≈ 3 1/s at 1.8 kN, so mass dominates the adaptation while accelerating hard and the
    /// disturbance (σ_w) at cruise. 3e-6 learned faster on a point mass but, with the plant's
    /// 0.15 s force lag, read the lag at the braking onset as mass (m̂ up to 1840 kg on the `ramp`,
    /// tyre utilisation > 1).
    pub sigma_m: f64,
    /// `rbf_step_e`: spacing of the node centres along e_x \[m/s\]. Default 0.5.
    pub rbf_step_e: f64,
    /// `rbf_step_i`: spacing of the node centres along ∫e_x \[m\]. Default 0.5.
    pub rbf_step_i: f64,
    /// `rbf_width`: Gaussian width b (eq. 42). Default 1.0.
    pub rbf_width: f64,
    /// `dead_zone`: no adaptation while |S| ≤ dead_zone (errata 20) \[m/s\]. Default 0.005 (0.1 Φ).
    /// Larger zones hide small mass errors: the steady boundary-layer offset of S at cruise
    /// (≈ 0.02 m/s) then sits inside the zone and a 10 % lighter point mass stops adapting.
    pub dead_zone: f64,
    /// `leakage`: σ-modification rate towards the initial weights \[1/s\]. Default 0.
    pub leakage: f64,
    /// `w_max`: projection bound of the ŵ5 weights \[m/s²\] (0: no ŵ5). Default 3.
    pub w_max: f64,
    /// `smc2_literal`: controller 2 uses eq. (58) literally (η, k_s in N) instead of the fair
    /// reading (×m_nom, errata 21). Default false.
    pub smc2_literal: bool,
    /// `lqr_q_ey`: LQR weight on e_y² \[1/m²\]. Default 0.05 (Apollo's default lateral weight).
    pub lqr_q_ey: f64,
    /// `lqr_q_epsi`: LQR weight on Δψ² \[1/rad²\]. Default 1.0 (Apollo's default heading weight).
    pub lqr_q_epsi: f64,
    /// `lqr_q_vy`: LQR weight on v_y² \[s²/m²\]. Default 0.
    pub lqr_q_vy: f64,
    /// `lqr_q_r`: LQR weight on r² \[s²/rad²\]. Default 0.
    pub lqr_q_r: f64,
    /// `lqr_r`: LQR weight on δ_fb² \[1/rad²\]. Default 10: with Apollo's R = 1 the gains ignore the
    /// plant's 0.05 s steering dead time + 0.1 s lag and the DLC at 25 m/s oscillates out of the
    /// lane (errata 14); R = 10 is the smallest of {1, 5, 10, 20, 50} that was well damped.
    pub lqr_r: f64,
    /// `k_stanley`: Stanley cross-track gain k in atan(k e/(k_soft + v)) \[1/s\]. Default 1.0.
    pub k_stanley: f64,
    /// `k_soft`: Stanley softening speed \[m/s\]. Default 1.0.
    pub k_soft: f64,
    /// `k_yaw`: Stanley yaw-rate damping on r − vx ρ \[s\]. Default 0.05.
    pub k_yaw: f64,
    /// `steer_tau`: first-order lag τ of the steering actuator the controller is told about
    /// \[s\] (issue 10 item 5; read by the designs that model the actuator: `lateral_design` =
    /// 2, `lqr_actuator`, the MPC). Default 0.1 = the plant's `steer_tau`.
    pub steer_tau: f64,
    /// `steer_delay`: dead time d of the steering actuator the controller is told about \[s\].
    /// Default 0.05 = the plant's `steer_delay`.
    pub steer_delay: f64,
    /// `steer_rate_max`: road-wheel steering-rate limit the controller is told about \[rad/s\].
    /// Default 30°/s (0.5236) = the plant's `steer_rate_max`.
    pub steer_rate_max: f64,
    /// `lateral_design`: the lateral design of controllers 1 and 2: 1 = the paper's robust LMI
    /// state feedback as corrected by the errata ([`crate::lmi`]), 2 = the actuator-aware design
    /// ([`crate::aware`], issue 11). Default 2, the best certified design (docs/controller.md
    /// §7); 1 reproduces the paper.
    pub lateral_design: i32,
    /// `aware_vx_min`: lower end of design 2's speed polytope \[m/s\]. Default 8: over
    /// [5, 30] m/s no gains of design 2 are both accurate and robust (γ* 88 instead of 15;
    /// measured with `cargo run -p control --example aware_synthesis`).
    pub aware_vx_min: f64,
    /// `aware_vx_max`: upper end of design 2's speed polytope \[m/s\]. Default 30.
    pub aware_vx_max: f64,
    /// `aware_gamma_factor`: f in γ = f·γ* of design 2's minimum-gain-energy step (errata 12).
    /// Default 1.8: the smallest factor of the scan in docs/controller.md §7.1 with which every
    /// draw of the nominal-actuator Monte Carlo settles.
    pub aware_gamma_factor: f64,
    /// `aware_tol_ey`: lateral-error tolerance of design 2's performance output (Bryson's rule)
    /// \[m\]. Default 0.05.
    pub aware_tol_ey: f64,
    /// `aware_tol_epsi`: heading-error tolerance (Bryson's rule) \[rad\]. Default 0.008727
    /// (0.5°).
    pub aware_tol_epsi: f64,
    /// `aware_tol_delta`: feedback-steering tolerance (Bryson's rule) \[rad\]. Default 0.05.
    pub aware_tol_delta: f64,
    /// `aware_tol_tint`: time scale of the integral of e_y in the performance output \[s\].
    /// Default 1.
    pub aware_tol_tint: f64,
    /// `adapt_stiffness`: design 2 estimates the cornering stiffness online for its feedforward
    /// ([`crate::lateral::stiffness_estimator`]). Default true.
    pub adapt_stiffness: bool,
    /// `adapt_min`: lower bound of the stiffness estimate as a factor of the nominal ratios
    /// (C_f0/m_nom, …) \[-\]. Default 0.15: reaches below the certified box, see
    /// [`crate::lateral::aware`].
    pub adapt_min: f64,
    /// `adapt_max`: upper bound of the stiffness estimate as a factor of the nominal ratios
    /// \[-\]. Default 1.5.
    pub adapt_max: f64,
    /// `adapt_t_forget`: forgetting time constant of the stiffness estimate \[s\]. Default 1.5: the
    /// estimate then follows the tyres' effective (secant) stiffness as the operating point
    /// moves through a manoeuvre (docs/controller.md §7.1 has the scan it was chosen from).
    pub adapt_t_forget: f64,
    /// `adapt_alpha_min`: smallest filtered slip angle that updates the estimate \[rad\].
    /// Default 0.004.
    pub adapt_alpha_min: f64,
    /// `ff_inverse`: design 2's feedforward inverts the single-track model along the path
    /// (transient and steady state); false: the steady state of the previewed curvature only.
    /// Default true.
    pub ff_inverse: bool,
    /// `lqr_actuator`: controller 3 is the LQR "made fair" (issue 10 item 3): designed on the
    /// error model augmented with the told actuator and the integral of e_y, fed back on
    /// steady-state-compensated errors ([`crate::lateral::lqr_aware`]); false: the plain LQR on
    /// the 4-state error model with the `lqr_*` weights. Default true (the baseline a user would
    /// pick); false reproduces the paper-era LQR baseline.
    pub lqr_actuator: bool,
    /// `sample_time`: the sample time (communication step) design 2 is certified for \[s\].
    /// Default 0.01.
    pub sample_time: f64,
    /// `mpc_q_ey`: MPC weight on e_y² per prediction step \[1/m²\]. Default 400 = 1/(0.05 m)²
    /// (Bryson's rule, tolerance 0.05 m; see [`crate::lateral::mpc`]).
    pub mpc_q_ey: f64,
    /// `mpc_q_epsi`: MPC weight on (Δψ − Δψ_ref)² per step \[1/rad²\]. Default 1/(0.125°)² ≈
    /// 210100 (Bryson, tolerance 0.125°: chosen once on the DLC, the ramp and the 150-draw Monte
    /// Carlo, see [`crate::lateral::mpc`]; 0.5° lets the heading lag behind under model mismatch).
    pub mpc_q_epsi: f64,
    /// `mpc_r`: MPC weight on (u − u_ref)² per step \[1/rad²\]. Default 400 = 1/(0.05 rad)²
    /// (Bryson, tolerance 0.05 rad).
    pub mpc_r: f64,
    /// `mpc_r_rate`: MPC weight on the planned steering rate ((u_k − u_{k−1})/dt_p)² per step
    /// \[s²/rad²\]. Default 1/(30°/s)² ≈ 3.648 (Bryson, tolerance = the actuator's rate limit).
    pub mpc_r_rate: f64,
    /// `mpc_horizon`: prediction horizon N \[steps\] (a whole number). Default 40 (2 s at
    /// `mpc_dt` = 0.05 s).
    pub mpc_horizon: f64,
    /// `mpc_dt`: prediction step dt_p \[s\]. Default 0.05 (= the default dead time, half the
    /// lag).
    pub mpc_dt: f64,
    /// `mpc_max_iter`: interior-point iteration budget of one QP (a whole number). Default 50;
    /// a QP not solved within it gives the fallback command.
    pub mpc_max_iter: f64,
    /// `mpc_time_limit`: wall-clock budget of one QP \[s\]; 0 = none. Default 0: a simulation's
    /// result must not depend on the machine's load; a real-time target sets it (e.g. to the
    /// sample time).
    pub mpc_time_limit: f64,
    /// `mpc_qp_solver`: the QP solver of the MPC: 1 = clarabel, 2 = the native dense
    /// interior-point solver ([`crate::lateral::mpc::dense_qp`]: the same QP, no heap allocation
    /// per sample). Default 2: allocation-free after initialisation, its plans closer to the
    /// exact optimum than clarabel's and the same closed-loop results (docs/controller.md §2.10
    /// compares the two); 1 selects clarabel, the solver the MPC's figures were first measured
    /// with.
    pub mpc_qp_solver: i32,
}

impl Default for ControllerParams {
    fn default() -> Self {
        ControllerParams {
            controller: 1,
            v_cruise: 25.0,
            mu_est: 0.75,
            m_nom: 1200.0,
            iz_nom: 1081.0,
            m_min: 1200.0,
            m_max: 1600.0,
            iz_min: 1081.0,
            iz_max: 1900.0,
            lf: 1.06,
            lr: 1.85,
            cf0: 160_000.0,
            cr0: 103_500.0,
            c_unc: 0.3,
            h_g: 0.54,
            track: 1.675,
            vx_min: 5.0,
            vx_max: 30.0,
            gamma_factor: 2.5,
            t_preview: 0.3,
            s_delta: 0.9,
            sf_v: 0.9,
            sf_ax: 0.85,
            delta_max: 0.6,
            drive_share: 0.64,
            ax_max: 3.0,
            profile_smoothing: 10.0,
            fx_max: 8000.0,
            fx_min: -15000.0,
            xi: 1.0,
            eta: 0.2,
            k_s: 1.5,
            phi: 0.05,
            int_max: 5.0,
            sigma_w: 5.0,
            sigma_m: 1e-6,
            rbf_step_e: 0.5,
            rbf_step_i: 0.5,
            rbf_width: 1.0,
            dead_zone: 0.005,
            leakage: 0.0,
            w_max: 3.0,
            smc2_literal: false,
            lqr_q_ey: 0.05,
            lqr_q_epsi: 1.0,
            lqr_q_vy: 0.0,
            lqr_q_r: 0.0,
            lqr_r: 10.0,
            k_stanley: 1.0,
            k_soft: 1.0,
            k_yaw: 0.05,
            steer_tau: 0.1,
            steer_delay: 0.05,
            steer_rate_max: 30f64.to_radians(),
            lateral_design: 2,
            aware_vx_min: 8.0,
            aware_vx_max: 30.0,
            aware_gamma_factor: 1.8,
            aware_tol_ey: 0.05,
            aware_tol_epsi: 0.008727,
            aware_tol_delta: 0.05,
            aware_tol_tint: 1.0,
            adapt_stiffness: true,
            adapt_min: 0.15,
            adapt_max: 1.5,
            adapt_t_forget: 1.5,
            adapt_alpha_min: 0.004,
            ff_inverse: true,
            lqr_actuator: true,
            sample_time: 0.01,
            mpc_q_ey: bryson(0.05),
            mpc_q_epsi: bryson(0.125f64.to_radians()),
            mpc_r: bryson(0.05),
            mpc_r_rate: bryson(30f64.to_radians()),
            mpc_horizon: 40.0,
            mpc_dt: 0.05,
            mpc_max_iter: 50.0,
            mpc_time_limit: 0.0,
            mpc_qp_solver: 2,
        }
    }
}

/// Bryson's rule: the weight 1/x_max² of a quantity whose largest acceptable value is `x_max`.
pub fn bryson(x_max: f64) -> f64 {
    1.0 / (x_max * x_max)
}

impl ControllerParams {
    /// The controller kind, if `controller` is valid.
    pub fn kind(&self) -> Option<ControllerKind> {
        ControllerKind::from_index(self.controller)
    }
}

//! Two-track model (`model = 2`): planar body, four wheel-spin states, relaxed MF 5.2 slips,
//! lagged load transfer.
//!
//! State x (20): \[X, Y, ψ, vx, vy, r, ω₁..₄, κ'₁..₄, t'₁..₄, ΣFx_lag, ΣFy_lag\], wheel order
//! fl, fr, rl, rr; t' = tan α' is the relaxed slip angle (paper eq. 4 sign).
//!
//! Per wheel i at (xᵢ, yᵢ) from the CG, steer δᵢ (δ front, parallel steer; 0 rear):
//! - contact velocity in body axes (vx − r yᵢ, vy + r xᵢ), rotated by −δᵢ into wheel axes
//!   (vxw, vyw); longitudinal slip velocity Vsx = vxw − ω R;
//! - relaxation (Pacejka Ch. 7, single-contact-point transient model, first order, in slip form): σκ κ̇' + |vxw| κ' = −Vsx,
//!   σα ṫ' + |vxw| t' = −vyw. In steady state κ' = −Vsx/|vxw| and t' = −vyw/|vxw|; at
//!   standstill these are tyre deflections (springs), so there is no 1/v singularity. The
//!   relaxation lengths are σ = max(σ0·g, σ_min) with g the pure-slip secant ratio
//!   F0(s)/(K s) ∈ (0, 1] of the MF curve (nonlinear relaxation: the carcass deflection σ·s
//!   = F/C stays bounded when the tyre slides, so a stopped car does not spring back);
//! - low-speed damping (below `v_low`, weight w = ½(1 + cos(π|vxw|/v_low))):
//!   κ = κ' − w c_low Vsx / Kxκ, tan α = t' − w c_low vyw / Kyα;
//! - forces (Fx, Fy) = MF 5.2 combined slip (κ, tan α, Fz, μ) ([`crate::tyre`]), rotated by δᵢ
//!   into body axes;
//! - wheel spin: Iw ω̇ = T_drive − T_brake tanh(ω/ε) − R Fx − f_roll Fz R tanh(ωR/v_roll).
//!
//! Body (ISO 8855): m(v̇x − r vy) = ΣFx,b − ½ρCdA vx|vx| − m g sin θ; m(v̇y + r vx) = ΣFy,b;
//! Iz ṙ = Σ(xᵢ Fy,b,i − yᵢ Fx,b,i); τ_load Ḟ_lag = ΣF_b − F_lag for both load-transfer lags.

use crate::chassis::{aero_drag, grade_force, normal_force, pose_rates_from, smooth_sign};
use crate::drivetrain::wheel_torques;
use crate::fast_math::{self, F4};
use crate::load_transfer::{static_axle_loads, wheel_loads_from_static};
use crate::params::PlantParams;
use crate::tyre::SIGMA_MIN;
use nalgebra::SVector;
use std::f64::consts::PI;

/// Number of states.
pub const N: usize = 20;
/// State vector (see module docs for the layout).
pub type State = SVector<f64, N>;

/// Index of the first wheel speed.
pub const I_OMEGA: usize = 6;
/// Index of the first relaxed longitudinal slip κ'.
pub const I_KAPPA: usize = 10;
/// Index of the first relaxed slip angle tangent t'.
pub const I_ALPHA: usize = 14;
/// Index of the lagged total tyre force along body x.
pub const I_FX_LAG: usize = 18;
/// Index of the lagged total tyre force along body y.
pub const I_FY_LAG: usize = 19;

/// Inputs held over one substep, with the input-only terms evaluated once.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Held {
    /// sin of the front road-wheel angle after the actuator.
    pub sin_delta: f64,
    /// cos of the front road-wheel angle after the actuator.
    pub cos_delta: f64,
    /// Longitudinal force command after the actuator \[N\] (+ drive, − brake).
    pub fx: f64,
    /// Road friction coefficient \[-\].
    pub mu: f64,
    /// Normal force m g cos(grade) \[N\].
    pub normal: f64,
    /// Grade force −m g sin(grade) \[N\].
    pub grade_force: f64,
    /// Static axle loads (front, rear) under `normal` \[N\].
    pub axle_static: (f64, f64),
}

impl Held {
    /// Held inputs from the actuator outputs and road inputs.
    pub fn new(p: &PlantParams, delta: f64, fx: f64, mu: f64, grade: f64) -> Held {
        let (sin_delta, cos_delta) = fast_math::sin_cos(delta);
        let normal = normal_force(p, grade);
        Held {
            sin_delta,
            cos_delta,
            fx,
            mu,
            normal,
            grade_force: grade_force(p, grade),
            axle_static: static_axle_loads(p, normal),
        }
    }

    /// The same road inputs with other actuator outputs (front road-wheel angle `delta`,
    /// force `fx`).
    pub fn with_actuators(&self, delta: f64, fx: f64) -> Held {
        let (sin_delta, cos_delta) = fast_math::sin_cos(delta);
        Held {
            sin_delta,
            cos_delta,
            fx,
            ..*self
        }
    }
}

/// Derivative and the per-wheel quantities the outputs need.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Eval {
    /// ẋ.
    pub dx: State,
    /// Wheel loads \[N\].
    pub fz: [f64; 4],
    /// Tyre longitudinal forces, wheel axes \[N\].
    pub fx: [f64; 4],
    /// Tyre lateral forces, wheel axes \[N\].
    pub fy: [f64; 4],
    /// Sum of the tyre forces along body x \[N\].
    pub fx_body: f64,
    /// Sum of the tyre forces along body y \[N\].
    pub fy_body: f64,
}

/// Wheel positions (x, y) from the CG \[m\], order fl, fr, rl, rr.
#[inline]
pub fn wheel_positions(p: &PlantParams) -> [(f64, f64); 4] {
    let (tf, tr) = (0.5 * p.track_f, 0.5 * p.track_r);
    [(p.lf, tf), (p.lf, -tf), (-p.lr, tr), (-p.lr, -tr)]
}

/// Initial state: pose from the parameters, straight at vx0, wheels rolling freely, no slip.
pub fn initial_state(p: &PlantParams) -> State {
    let mut x = State::zeros();
    x[0] = p.x0;
    x[1] = p.y0;
    x[2] = p.psi0;
    x[3] = p.vx0;
    for i in 0..4 {
        x[I_OMEGA + i] = p.vx0 / p.r_wheel;
    }
    x
}

/// Evaluates the two-track equations (module docs).
///
/// Written with [`F4`] (one lane per wheel, fl, fr, rl, rr), so that the four wheels are
/// evaluated side by side.
#[inline]
pub fn eval(p: &PlantParams, x: &State, u: &Held) -> Eval {
    let (psi, vx, vy, r) = (x[2], x[3], x[4], x[5]);
    let lanes = |first: usize| F4(std::array::from_fn(|i| x[first + i]));
    let (omega, kappa_rel, tan_rel) = (lanes(I_OMEGA), lanes(I_KAPPA), lanes(I_ALPHA));
    let fz = wheel_loads_from_static(p, u.axle_static, x[I_FX_LAG], x[I_FY_LAG]);
    let torques = wheel_torques(p, u.fx, &fz);
    let fz = F4(fz);
    let pos = wheel_positions(p);
    let (px, py) = (F4(pos.map(|(x, _)| x)), F4(pos.map(|(_, y)| y)));
    // Steer of each wheel: δ at the front pair, 0 at the rear.
    let sin_steer = F4([u.sin_delta, u.sin_delta, 0.0, 0.0]);
    let cos_steer = F4([u.cos_delta, u.cos_delta, 1.0, 1.0]);
    // Contact-point velocities in wheel axes, slip velocity, speed.
    let vxb = vx - r * py;
    let vyb = vy + r * px;
    let vxw = vxb * cos_steer + vyb * sin_steer;
    let vyw = -vxb * sin_steer + vyb * cos_steer;
    let vsx = vxw - omega * p.r_wheel;
    let speed = vxw.abs();
    let (sin_psi, cos_psi) = fast_math::sin_cos(psi);
    let (xd, yd) = pose_rates_from(sin_psi, cos_psi, vx, vy);
    // All four tyres side by side (see `TyreParams::forces_and_secants_4`).
    let tyre = &p.tyre;
    let lt = tyre.load_terms_4(fz);
    let mut kappa_in = kappa_rel;
    let mut tan_in = tan_rel;
    let slow = speed.lt(F4::splat(p.v_low));
    if slow.any() {
        let [c] = fast_math::cos([PI * speed / p.v_low]);
        let w = 0.5 * (1.0 + c);
        let one = F4::splat(1.0);
        kappa_in -= slow.and(w * p.c_low * vsx / lt.kx.max(one));
        tan_in -= slow.and(w * p.c_low * vyw / lt.ky.max(one));
    }
    let f = tyre.forces_and_secants_4(&lt, kappa_in, tan_in, u.mu);
    let sigma_min = F4::splat(SIGMA_MIN);
    let sigma_k = (lt.sigma_kappa * f.gx).max(sigma_min);
    let sigma_a = (lt.sigma_alpha * f.gy).max(sigma_min);
    let d_kappa = (-vsx - speed * kappa_rel) / sigma_k;
    let d_tan = (-vyw - speed * tan_rel) / sigma_a;
    let fxb = f.fx * cos_steer - f.fy * sin_steer;
    let fyb = f.fx * sin_steer + f.fy * cos_steer;
    let mz = px * fyb - py * fxb;
    let t_brake = F4(std::array::from_fn(|i| {
        if torques.brake[i] > 0.0 {
            torques.brake[i] * smooth_sign(omega.0[i], p.brake_omega_eps)
        } else {
            0.0
        }
    }));
    let roll_sign = F4(std::array::from_fn(|i| {
        smooth_sign(omega.0[i] * p.r_wheel, p.v_roll)
    }));
    let t_roll = p.f_roll * fz * p.r_wheel * roll_sign;
    let d_omega = (F4(torques.drive) - t_brake - p.r_wheel * f.fx - t_roll) / p.iw;
    // Left/right pairs first, so that mirrored states give exactly mirrored sums.
    let sum_fx = fxb.pair_sum();
    let sum_fy = fyb.pair_sum();
    let sum_mz = mz.pair_sum();
    let mut dx = State::zeros();
    dx[0] = xd;
    dx[1] = yd;
    dx[2] = r;
    dx[3] = r * vy + (sum_fx + aero_drag(p, vx) + u.grade_force) / p.m;
    dx[4] = -r * vx + sum_fy / p.m;
    dx[5] = sum_mz / p.iz;
    for i in 0..4 {
        dx[I_OMEGA + i] = d_omega.0[i];
        dx[I_KAPPA + i] = d_kappa.0[i];
        dx[I_ALPHA + i] = d_tan.0[i];
    }
    dx[I_FX_LAG] = (sum_fx - x[I_FX_LAG]) / p.tau_load;
    dx[I_FY_LAG] = (sum_fy - x[I_FY_LAG]) / p.tau_load;
    Eval {
        dx,
        fz: fz.0,
        fx: f.fx.0,
        fy: f.fy.0,
        fx_body: sum_fx,
        fy_body: sum_fy,
    }
}

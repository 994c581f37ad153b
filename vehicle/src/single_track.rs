//! Single-track model (`model = 1`), paper eq. (1)–(4), with ground-frame pose.
//!
//! State x = \[X, Y, ψ, vx, vy, r\]:
//! - m(v̇x − r vy) = Fx + F_roll + F_aero − m g sin θ        (eq. 1 plus resistances)
//! - m(v̇y + r vx) = Fyf + Fyr                                 (eq. 2)
//! - Iz ṙ = lf Fyf − lr Fyr                                    (eq. 3)
//! - Fyf = Cf αf, Fyr = Cr αr, αf = δ − (vy + lf r)/vx, αr = −(vy − lr r)/vx   (eq. 4)
//!
//! Extensions, all documented in `docs/plant.md`:
//! - low speed: αf = (δ|vx| − (vy + lf r))/max(|vx|, v_low), αr = −(vy − lr r)/max(|vx|, v_low);
//!   identical to eq. (4) for |vx| ≥ v_low, and below it the steady state is kinematic steering
//!   (r = vx δ / L) with no 1/vx singularity;
//! - friction: each axle's lateral force is clamped to ±μ Fz,axle (static axle loads), the total
//!   longitudinal force to ±μ m g cos θ;
//! - braking: a negative Fx acts as Fx·tanh(vx/(ε R)) (ε = `brake_omega_eps`, R = `r_wheel`,
//!   the same scale as the two-track brakes), so braking stops the car instead of reversing it;
//!   the factor is > 0.995 above 2 m/s with the defaults and exactly 1 above 20 ε R;
//! - grade θ: −m g sin θ along x, normal force m g cos θ;
//! - rolling resistance −f_roll m g cos θ tanh(vx/v_roll) and drag −½ ρ CdA vx|vx| (set
//!   `f_roll = CdA = 0` for eq. 1 literally).

use crate::chassis::{aero_drag, grade_force, normal_force, pose_rates, smooth_sign};
use crate::load_transfer::static_axle_loads;
use crate::params::PlantParams;
use nalgebra::SVector;

/// Number of states.
pub const N: usize = 6;
/// State vector \[X, Y, ψ, vx, vy, r\].
pub type State = SVector<f64, N>;

/// Inputs held over one substep, with the grade terms evaluated once.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Held {
    /// Road-wheel steering angle after the actuator \[rad\].
    pub delta: f64,
    /// Longitudinal force after the actuator \[N\].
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
    /// Held inputs from the actuator outputs and road inputs (`grade` \[rad\]).
    pub fn new(p: &PlantParams, delta: f64, fx: f64, mu: f64, grade: f64) -> Held {
        let normal = normal_force(p, grade);
        Held {
            delta,
            fx,
            mu,
            normal,
            grade_force: grade_force(p, grade),
            axle_static: static_axle_loads(p, normal),
        }
    }

    /// The same road inputs with other actuator outputs.
    pub fn with_actuators(&self, delta: f64, fx: f64) -> Held {
        Held { delta, fx, ..*self }
    }
}

/// Derivative and the intermediate quantities the outputs need.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Eval {
    /// ẋ.
    pub dx: State,
    /// Front/rear slip angles \[rad\].
    pub alpha: [f64; 2],
    /// Front/rear axle lateral forces \[N\].
    pub fy: [f64; 2],
    /// Longitudinal force applied (after the friction clamp) \[N\].
    pub fx: f64,
    /// Static axle loads front/rear \[N\].
    pub fz_axle: [f64; 2],
}

/// Initial state: pose from the parameters, straight at vx0.
pub fn initial_state(p: &PlantParams) -> State {
    State::from([p.x0, p.y0, p.psi0, p.vx0, 0.0, 0.0])
}

/// Evaluates paper eq. (1)–(4) with the extensions listed in the module docs.
#[inline]
pub fn eval(p: &PlantParams, x: &State, u: &Held) -> Eval {
    let (psi, vx, vy, r) = (x[2], x[3], x[4], x[5]);
    let normal = u.normal;
    let (fzf, fzr) = u.axle_static;
    let vden = vx.abs().max(p.v_low);
    let alpha_f = (u.delta * vx.abs() - (vy + p.lf * r)) / vden;
    let alpha_r = -(vy - p.lr * r) / vden;
    let fyf = (p.cf * alpha_f).clamp(-u.mu * fzf, u.mu * fzf);
    let fyr = (p.cr * alpha_r).clamp(-u.mu * fzr, u.mu * fzr);
    let fx = u.fx.clamp(-u.mu * normal, u.mu * normal);
    // A negative command is a brake: it opposes the motion and cannot reverse the car.
    let fx = if fx < 0.0 {
        fx * smooth_sign(vx, p.brake_omega_eps * p.r_wheel)
    } else {
        fx
    };
    let f_roll = -p.f_roll * normal * smooth_sign(vx, p.v_roll);
    let fx_total = fx + f_roll + aero_drag(p, vx) + u.grade_force;
    let (xd, yd) = pose_rates(psi, vx, vy);
    let dx = State::from([
        xd,
        yd,
        r,
        r * vy + fx_total / p.m,
        -r * vx + (fyf + fyr) / p.m,
        (p.lf * fyf - p.lr * fyr) / p.iz,
    ]);
    Eval {
        dx,
        alpha: [alpha_f, alpha_r],
        fy: [fyf, fyr],
        fx,
        fz_axle: [fzf, fzr],
    }
}

//! Chassis terms shared by both models: ground-frame pose kinematics, aerodynamic drag,
//! rolling resistance and road grade.

use crate::params::{G, PlantParams};

/// Ground-frame pose rates (Ẋ, Ẏ) from body velocities and yaw angle (ISO 8855, z up).
#[inline]
pub fn pose_rates(psi: f64, vx: f64, vy: f64) -> (f64, f64) {
    let (s, c) = psi.sin_cos();
    pose_rates_from(s, c, vx, vy)
}

/// [`pose_rates`] from (sin ψ, cos ψ).
#[inline]
pub fn pose_rates_from(sin_psi: f64, cos_psi: f64, vx: f64, vy: f64) -> (f64, f64) {
    (vx * cos_psi - vy * sin_psi, vx * sin_psi + vy * cos_psi)
}

/// Aerodynamic drag along body x \[N\]: −½ ρ CdA vx |vx| (drag acts at CG height: no pitch
/// moment; no lift, no side force).
#[inline]
pub fn aero_drag(p: &PlantParams, vx: f64) -> f64 {
    -0.5 * p.rho_air * p.cd_a * vx * vx.abs()
}

/// Grade force along body x \[N\]: −m g sin(grade) (grade > 0 uphill, pitch of the road).
#[inline]
pub fn grade_force(p: &PlantParams, grade: f64) -> f64 {
    -p.m * G * grade.sin()
}

/// Total normal force on the road \[N\]: m g cos(grade).
#[inline]
pub fn normal_force(p: &PlantParams, grade: f64) -> f64 {
    p.m * G * grade.cos()
}

/// Smooth sign used for Coulomb-like resistances: tanh(v/scale).
///
/// For |v/scale| > 20, tanh rounds to ±1 in f64, which is returned without evaluating it.
#[inline]
pub fn smooth_sign(v: f64, scale: f64) -> f64 {
    let x = v / scale;
    if x.abs() > 20.0 { x.signum() } else { x.tanh() }
}

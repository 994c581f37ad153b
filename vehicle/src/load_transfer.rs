//! Wheel loads with longitudinal and lateral load transfer.
//!
//! Steady moment balance about the CG (tyre forces act at the ground, h below the CG; gravity
//! and drag act at the CG): the longitudinal transfer to the rear axle is h·ΣFx/L, the lateral
//! transfer to the outer wheels is h·ΣFy, shared between the axles by the roll stiffness
//! distribution (front share χ): ΔFz,f = χ h ΣFy / t_f, ΔFz,r = (1−χ) h ΣFy / t_r.
//! ΣFx and ΣFy are the tyre forces in body axes, passed through a first-order lag (states of the
//! two-track model) that stands in for pitch and roll dynamics. Loads are clamped at ≥ 0.

use crate::params::PlantParams;

/// Wheel loads \[N\] in the order fl, fr, rl, rr.
///
/// `normal`: total normal force m g cos(grade) \[N\]; `fx_lag`, `fy_lag`: lagged total tyre
/// forces in body axes \[N\].
#[inline]
pub fn wheel_loads(p: &PlantParams, normal: f64, fx_lag: f64, fy_lag: f64) -> [f64; 4] {
    wheel_loads_from_static(p, static_axle_loads(p, normal), fx_lag, fy_lag)
}

/// [`wheel_loads`] from the static axle loads `(front, rear)` = [`static_axle_loads`] \[N\],
/// for callers that hold the normal force over many evaluations.
#[inline]
pub fn wheel_loads_from_static(
    p: &PlantParams,
    (front_static, rear_static): (f64, f64),
    fx_lag: f64,
    fy_lag: f64,
) -> [f64; 4] {
    let l = p.wheelbase();
    let dlong = p.h_cg * fx_lag / l;
    let front = front_static - dlong;
    let rear = rear_static + dlong;
    let dfl = p.roll_share_f * p.h_cg * fy_lag / p.track_f;
    let drl = (1.0 - p.roll_share_f) * p.h_cg * fy_lag / p.track_r;
    [
        (0.5 * front - dfl).max(0.0),
        (0.5 * front + dfl).max(0.0),
        (0.5 * rear - drl).max(0.0),
        (0.5 * rear + drl).max(0.0),
    ]
}

/// Static axle loads \[N\] (front, rear) for a total normal force `normal`.
#[inline]
pub fn static_axle_loads(p: &PlantParams, normal: f64) -> (f64, f64) {
    let l = p.wheelbase();
    (normal * p.lr / l, normal * p.lf / l)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loads_sum_to_normal_force_and_shift() {
        let p = PlantParams::default();
        let n = 13_000.0;
        let fz = wheel_loads(&p, n, -5000.0, 4000.0);
        assert!((fz.iter().sum::<f64>() - n).abs() < 1e-9);
        // Braking (ΣFx < 0) loads the front; a left turn (ΣFy > 0) loads the right wheels.
        assert!(fz[0] + fz[1] > n * p.lr / p.wheelbase());
        assert!(fz[1] > fz[0] && fz[3] > fz[2]);
    }
}

//! Issue 3 check 1: steady-state cornering at 20 m/s, δ sweep 0.5–4°.
//!
//! The understeer gradient at low a_y must match K = m/L (lr/Cf − lf/Cr) (paper eq. 6, errata 1)
//! computed from the MF tyre's own cornering stiffness at the static wheel loads (within 15 %),
//! and it must rise with a_y (load sensitivity under lateral load transfer).

mod common;
use common::*;
use vehicle::{ModelKind, Plant, PlantInputs};

/// Steady state at road-wheel angle `deg` and 20 m/s: (δ − L r/vx, a_y) averaged over the last
/// 0.5 s of a 5 s run with the speed held.
fn steady_point(deg: f64) -> (f64, f64, f64) {
    let v = 20.0;
    let p = params(ModelKind::TwoTrack, v);
    let mut plant = Plant::new(&p).unwrap();
    let mut hold = SpeedHold::new(v);
    let (mut ys, mut ays, mut rs) = (vec![], vec![], vec![]);
    let l = p.lf + p.lr;
    run(
        &mut plant,
        500,
        |_, o| PlantInputs {
            delta_cmd: deg.to_radians(),
            fx_cmd: hold.fx(&p, o),
            mu: 1.0,
            grade: 0.0,
        },
        |o| {
            if o.time > 4.5 {
                ys.push(o.delta - l * o.r / o.vx);
                ays.push(o.ay);
                rs.push(o.r);
            }
        },
    );
    (mean(&ys), mean(&ays), mean(&rs))
}

#[test]
fn understeer_gradient_matches_theory_and_rises_with_ay() {
    let p = params(ModelKind::TwoTrack, 20.0);
    let (cf, cr) = static_axle_stiffness(&p);
    let k_theory = understeer_gradient(&p, cf, cr);
    let degs = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0];
    let pts: Vec<(f64, f64, f64)> = degs.iter().map(|&d| steady_point(d)).collect();
    println!("Cf = {cf:.0} N/rad, Cr = {cr:.0} N/rad, K_theory = {k_theory:.4e} rad/(m/s^2)");
    println!(
        "delta[deg]  a_y[m/s^2]  K_secant[rad/(m/s^2)]  r_sim[rad/s]  r_steady_algebraic[rad/s]"
    );
    for (d, &(y, ay, r)) in degs.iter().zip(&pts) {
        let (_, r_alg) = steady_state(&p, 20.0, d.to_radians(), 1.0);
        println!(
            "{d:9.1}  {ay:10.3}  {:21.4e}  {r:12.5}  {r_alg:12.5}",
            y / ay
        );
    }
    // Gradient at a_y → 0: least-squares fit of the odd polynomial y = K a + c a³ to the four
    // lowest points (y is odd in a_y by symmetry).
    let (mut s11, mut s13, mut s33, mut s1y, mut s3y) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for &(y, a, _) in &pts[..4] {
        s11 += a * a;
        s13 += a.powi(4);
        s33 += a.powi(6);
        s1y += a * y;
        s3y += a.powi(3) * y;
    }
    let k_low = (s1y * s33 - s3y * s13) / (s11 * s33 - s13 * s13);
    let rel = k_low / k_theory - 1.0;
    println!(
        "K at low a_y (fit) = {k_low:.4e} rad/(m/s^2), {:+.1} % vs theory",
        100.0 * rel
    );
    // Explanation of the remaining difference: the drive force that holds the speed moves
    // h·F/L of load from the front to the rear axle, and K is a small difference of two
    // load-sensitive terms.
    let shift = p.h_cg * resistance(&p, 20.0) / (p.lf + p.lr);
    let n = p.m * vehicle::G;
    let l = p.lf + p.lr;
    let cf2 = 2.0 * p.tyre.cornering_stiffness(0.5 * (n * p.lr / l - shift));
    let cr2 = 2.0 * p.tyre.cornering_stiffness(0.5 * (n * p.lf / l + shift));
    let k_shift = understeer_gradient(&p, cf2, cr2);
    println!(
        "K with the drive-force load transfer ({shift:.0} N to the rear) = {k_shift:.4e} ({:+.1} % vs theory)",
        100.0 * (k_shift / k_theory - 1.0)
    );
    assert!(rel.abs() < 0.15, "K_low {k_low:e} vs theory {k_theory:e}");
    // Rises with a_y: every secant gradient larger than the previous one, and at the top of
    // the sweep at least twice the low-a_y value.
    let sec: Vec<f64> = pts.iter().map(|&(y, a, _)| y / a).collect();
    for w in sec.windows(2) {
        assert!(w[1] > w[0], "secant gradient not rising: {sec:?}");
    }
    assert!(sec[7] > 2.0 * k_low, "{sec:?}");
}

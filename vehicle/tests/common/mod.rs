//! Helpers shared by the verification tests: running the plant, a PI speed holder, and the
//! first-principles steady-state cornering solution of the two-track equations.
#![allow(dead_code)]

use vehicle::{G, ModelKind, Plant, PlantInputs, PlantOutputs, PlantParams};

/// Communication step used by the tests [s] (10 RK4 substeps of 1 ms).
pub const H: f64 = 0.01;

/// Default parameters with the given model and initial speed.
pub fn params(model: ModelKind, vx0: f64) -> PlantParams {
    PlantParams {
        model,
        vx0,
        ..PlantParams::default()
    }
}

/// Steady driving resistance at speed v on a flat road [N]: ½ρ CdA v² + f_roll m g.
pub fn resistance(p: &PlantParams, v: f64) -> f64 {
    0.5 * p.rho_air * p.cd_a * v * v + p.f_roll * p.m * G
}

/// A PI speed holder on Fx_cmd (feed-forward of the straight-line resistance), used so that
/// cornering tests run at the stated speed.
pub struct SpeedHold {
    pub v_ref: f64,
    integral: f64,
}

impl SpeedHold {
    pub fn new(v_ref: f64) -> SpeedHold {
        SpeedHold {
            v_ref,
            integral: 0.0,
        }
    }

    pub fn fx(&mut self, p: &PlantParams, o: &PlantOutputs) -> f64 {
        let e = self.v_ref - o.vx;
        self.integral += e * H;
        resistance(p, self.v_ref) + p.m * (1.0 * e + 0.5 * self.integral)
    }
}

/// Runs `n` steps of `H` with inputs from `u(t, outputs)`, calling `each` after every step.
pub fn run(
    plant: &mut Plant,
    n: usize,
    mut u: impl FnMut(f64, &PlantOutputs) -> PlantInputs,
    mut each: impl FnMut(&PlantOutputs),
) {
    for _ in 0..n {
        let o = plant.outputs();
        let inp = u(o.time, &o);
        plant.step(&inp, H).expect("step");
        each(&plant.outputs());
    }
}

/// Mean of a slice.
pub fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// Axle cornering stiffness of the MF tyre at the static wheel loads [N/rad] (front, rear).
pub fn static_axle_stiffness(p: &PlantParams) -> (f64, f64) {
    let l = p.lf + p.lr;
    let n = p.m * G;
    let fzf = 0.5 * n * p.lr / l;
    let fzr = 0.5 * n * p.lf / l;
    (
        2.0 * p.tyre.cornering_stiffness(fzf),
        2.0 * p.tyre.cornering_stiffness(fzr),
    )
}

/// Understeer gradient of paper eq. (6) / errata 1, K = m/L (lr/Cf − lf/Cr) [rad/(m/s²)].
pub fn understeer_gradient(p: &PlantParams, cf: f64, cr: f64) -> f64 {
    p.m / (p.lf + p.lr) * (p.lr / cf - p.lf / cr)
}

/// Steady-state cornering of the two-track model solved algebraically (no time integration):
/// speed `v`, road-wheel angle `delta`, friction `mu`. Unknowns vy, r. Uses the tyre law
/// (MF 5.2 combined slip) and the steady balances written out here:
/// - ΣFy,b = m r v, Mz = 0 (residuals), ΣFx,b = −m r vy + ½ρCdA v² (v̇x = 0, speed held);
/// - wheel loads from the steady moment balance (h ΣFx,b / L, χ h ΣFy,b / t per axle);
/// - slip angles from the contact-point velocities, tan α = −vyw/vxw;
/// - rear wheels free rolling (Fx = −f_roll Fz), front wheels share the drive torque equally
///   (Fx = T/R − f_roll Fz); κ of each tyre solved from its Fx.
///
/// Returns (vy, r).
pub fn steady_state(p: &PlantParams, v: f64, delta: f64, mu: f64) -> (f64, f64) {
    let residual = |vy: f64, r: f64| -> (f64, f64) {
        let l = p.lf + p.lr;
        let n = p.m * G;
        let fyb_total = p.m * r * v;
        let fxb_total = -p.m * r * vy + 0.5 * p.rho_air * p.cd_a * v * v;
        let dl = p.h_cg * fxb_total / l;
        let (front, rear) = (n * p.lr / l - dl, n * p.lf / l + dl);
        let df = p.roll_share_f * p.h_cg * fyb_total / p.track_f;
        let dr = (1.0 - p.roll_share_f) * p.h_cg * fyb_total / p.track_r;
        let fz = [
            0.5 * front - df,
            0.5 * front + df,
            0.5 * rear - dr,
            0.5 * rear + dr,
        ];
        let pos = [
            (p.lf, 0.5 * p.track_f),
            (p.lf, -0.5 * p.track_f),
            (-p.lr, 0.5 * p.track_r),
            (-p.lr, -0.5 * p.track_r),
        ];
        let tan_a: Vec<f64> = (0..4)
            .map(|i| {
                let (x, y) = pos[i];
                let d = if i < 2 { delta } else { 0.0 };
                let (vxb, vyb) = (v - r * y, vy + r * x);
                let vxw = vxb * d.cos() + vyb * d.sin();
                let vyw = -vxb * d.sin() + vyb * d.cos();
                -vyw / vxw
            })
            .collect();
        // Tyre forces for a given front drive force per wheel.
        let forces = |fdrive: f64| -> Vec<(f64, f64)> {
            (0..4)
                .map(|i| {
                    let target = if i < 2 { fdrive } else { 0.0 } - p.f_roll * fz[i];
                    let lt = p.tyre.load_terms(fz[i]);
                    let (mut lo, mut hi) = (-0.2, 0.2);
                    for _ in 0..80 {
                        let mid = 0.5 * (lo + hi);
                        if p.tyre.forces(&lt, mid, tan_a[i], mu).fx < target {
                            lo = mid;
                        } else {
                            hi = mid;
                        }
                    }
                    let f = p.tyre.forces(&lt, 0.5 * (lo + hi), tan_a[i], mu);
                    (f.fx, f.fy)
                })
                .collect()
        };
        let body = |f: &[(f64, f64)]| -> (f64, f64, f64) {
            let (mut sx, mut sy, mut mz) = (0.0, 0.0, 0.0);
            for i in 0..4 {
                let d = if i < 2 { delta } else { 0.0 };
                let fx = f[i].0 * d.cos() - f[i].1 * d.sin();
                let fy = f[i].0 * d.sin() + f[i].1 * d.cos();
                sx += fx;
                sy += fy;
                mz += pos[i].0 * fy - pos[i].1 * fx;
            }
            (sx, sy, mz)
        };
        // Drive force such that ΣFx,b matches (secant iteration).
        let mut fd = 0.5 * fxb_total;
        for _ in 0..30 {
            let (sx, _, _) = body(&forces(fd));
            let (sx2, _, _) = body(&forces(fd + 1.0));
            let step = (fxb_total - sx) / (sx2 - sx);
            fd += step;
            if step.abs() < 1e-9 {
                break;
            }
        }
        let (_, sy, mz) = body(&forces(fd));
        (sy - fyb_total, mz)
    };
    // Newton on (vy, r), started from the linear single-track solution.
    let mut r = v * delta / (p.lf + p.lr);
    let mut vy = 0.0;
    for _ in 0..50 {
        let (f1, f2) = residual(vy, r);
        let e = 1e-7;
        let (a1, a2) = residual(vy + e, r);
        let (b1, b2) = residual(vy, r + e);
        let (j11, j21) = ((a1 - f1) / e, (a2 - f2) / e);
        let (j12, j22) = ((b1 - f1) / e, (b2 - f2) / e);
        let det = j11 * j22 - j12 * j21;
        let dvy = (-f1 * j22 + f2 * j12) / det;
        let dr = (-j11 * f2 + j21 * f1) / det;
        vy += dvy;
        r += dr;
        if dvy.abs() < 1e-12 && dr.abs() < 1e-12 {
            break;
        }
    }
    (vy, r)
}

//! A-posteriori verification of the actuator-aware design (issue 11 item 2): a `Solved` status
//! is never trusted alone.
//!
//! 1. **Rebuilt LMIs**: Q and every vertex bounded-real LMI rebuilt in physical units from the
//!    returned Q, K_i and γ, then brought to the solver's scaled units by the fixed congruence
//!    diag(S, I, I) (S the state scales; congruence preserves definiteness), where each must hold
//!    with at least half the imposed margin ε (max eigenvalue < −ε/2; Q's min > ε/2). In physical
//!    units the same margin would be up to 10⁴ times smaller (the scales reach 0.01), which no
//!    fixed threshold could judge.
//! 2. **Sampled loop with the told actuator**: the loop as implemented — plant (exact dead time,
//!    zero-order hold), integral, the controller's copy of the actuator — in discrete time
//!    ([`super::sampled`]) must have spectral radius < 1 on a grid of 5 speeds over
//!    [v_min, v_max] × C_f, C_r, m, I_z at the ends and the middle of their ranges (405 points).
//! 3. **How far the actuator may be off** (measured, reported, not required): the largest of the
//!    nested boxes [`COVERAGE_STEPS`] around the told τ, d over which the same loop with the
//!    true actuator *mismatched* stays stable on the grid (C_f and C_r scaled together, as a
//!    tyre or road change scales both axles and as the plant's `tyre_lky` does).
//!
//! What is *certified* (for any variation inside the box, by the common Q of the LMIs) is the
//! design model with the told actuator; with the told actuator the implemented loop is the design
//! loop plus the copy's error dynamics, which are the actuator's own and decay (block-triangular),
//! so the certificate carries over. A mismatched actuator is *verified* on a grid (frozen
//! parameters), not certified: a common Lyapunov matrix for the implemented loop over an actuator
//! box does not exist for this design even at ±10 % (measured with
//! [`implemented_certificate`], which stays available for analysis).

use nalgebra::DMatrix;
use sdp::{Lmi, ProblemBuilder, Status};

use super::design_model::{AwareModel, Corner, NX};
use super::sampled::{FrozenPlant, closed_loop_with, spectral_radius};
use super::synthesis::{
    AwareError, AwareOptions, AwareSolution, brl_physical, max_eig, state_scale,
};
use crate::model::actuator::SteeringActuator;

/// The actuator range the implemented loop is certified for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorBox {
    /// Lag range [τ_lo, τ_hi] \[s\].
    pub tau: [f64; 2],
    /// Dead-time range [d_lo, d_hi] \[s\].
    pub delay: [f64; 2],
}

/// What the verification measured.
#[derive(Debug, Clone, PartialEq)]
pub struct AwareVerification {
    /// Number of rebuilt vertex LMIs.
    pub lmi_count: usize,
    /// Largest eigenvalue over them, scaled units (< −ε/2).
    pub lmi_max_eig: f64,
    /// Smallest eigenvalue of Q, scaled units (> ε/2).
    pub q_min_eig: f64,
    /// Largest spectral radius of the sampled loop over the grid (< 1).
    pub sampled_max_radius: f64,
    /// The grid point attaining it.
    pub sampled_worst: String,
    /// Grid points.
    pub grid_points: usize,
    /// The largest actuator box of [`COVERAGE_STEPS`] verified with the actuator mismatched
    /// (`None`: only the told actuator).
    pub actuator_box: Option<ActuatorBox>,
    /// Largest spectral radius inside that box.
    pub coverage_radius: f64,
}

/// Runs the three checks; `Err` names the first that fails.
pub fn verify(
    model: &AwareModel,
    told: &SteeringActuator,
    h: f64,
    opts: &AwareOptions,
    sol: &AwareSolution,
) -> Result<AwareVerification, AwareError> {
    let tol_eig = 0.5 * opts.margin;
    // 1. Rebuilt LMIs, judged in scaled units.
    let sc = state_scale(&opts.tolerances);
    let sinv = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
        NX,
        sc.iter().map(|s| 1.0 / s),
    ));
    let q_scaled = &sinv * &sol.q * &sinv;
    let q_min_eig = -max_eig(&(-&q_scaled));
    if q_min_eig.is_nan() || q_min_eig <= tol_eig {
        return Err(AwareError::Verification(format!(
            "Q is not positive definite (min eigenvalue {q_min_eig:e})"
        )));
    }
    let mut lmi_max_eig = f64::NEG_INFINITY;
    let mut lmi_count = 0;
    for (i, &(v, w)) in model.speeds.vertices().iter().enumerate() {
        for c in model.corners() {
            let m = brl_physical(
                model,
                told,
                h,
                &opts.tolerances,
                &sol.q,
                &sol.gains.k[i],
                sol.gamma,
                v,
                w,
                &c,
            );
            // diag(S⁻¹, I, I) M diag(S⁻¹, I, I).
            let n = m.nrows();
            let mut t = DMatrix::identity(n, n);
            t.view_mut((0, 0), (NX, NX)).copy_from(&sinv);
            let e = max_eig(&(&t * m * &t));
            lmi_count += 1;
            if e.is_nan() || e >= -tol_eig {
                return Err(AwareError::Verification(format!(
                    "bounded-real LMI at speed vertex {} (v = {v:.3} m/s, 1/v = {w:.4}), corner {c:?}: max eigenvalue {e:e} in scaled units (must be < {:e}, half the solver margin)",
                    i + 1,
                    -tol_eig
                )));
            }
            lmi_max_eig = lmi_max_eig.max(e);
        }
    }
    // 2. Sampled grid with the told actuator.
    let (sampled_max_radius, sampled_worst, grid_points) = sampled_told(model, told, h, sol)?;
    // 3. How far the actuator may be off.
    let (actuator_box, coverage_radius) = actuator_coverage(model, told, h, sol);
    Ok(AwareVerification {
        lmi_count,
        lmi_max_eig,
        q_min_eig,
        sampled_max_radius,
        sampled_worst,
        grid_points,
        actuator_box,
        coverage_radius,
    })
}

/// State of the implemented loop: [∫e_y, e_y, Δψ, v_y, r, p_t, δ_t, p̂, δ̂].
const NI: usize = 9;

/// A_cl of the implemented loop (continuous time) at one vertex.
pub fn implemented_matrix(
    model: &AwareModel,
    v: f64,
    w: f64,
    c: &Corner,
    k: &[f64; NX],
    true_act: (f64, f64),
    told: (f64, f64),
) -> DMatrix<f64> {
    let (tau_t, t_t) = true_act;
    // The design model with the true actuator gives rows of [∫, e_y, Δψ, v_y, r, p_t, δ_t].
    let (a_t, b_t) = model.matrices(v, w, c, tau_t, t_t);
    let (a_c, b_c) = model.matrices(v, w, c, told.0, told.1);
    let mut a = DMatrix::zeros(NI, NI);
    for i in 0..NX {
        for j in 0..NX {
            a[(i, j)] = a_t[(i, j)];
        }
    }
    // u = K_x [∫, e_y, Δψ, v_y, r] + K_p p̂ + K_δ δ̂ enters the true actuator (rows 5, 6) and the
    // copy (rows 7, 8).
    let u_row = |j: usize| -> f64 {
        match j {
            0..=4 => k[j],
            7 => k[5],
            8 => k[6],
            _ => 0.0,
        }
    };
    for (row, bi) in [(5, b_t[5]), (6, b_t[6])] {
        for j in 0..NI {
            a[(row, j)] += bi * u_row(j);
        }
    }
    // The copy: its own 2×2 dynamics (told τ, T) plus its input.
    for r in 0..2 {
        for s in 0..2 {
            a[(7 + r, 7 + s)] = a_c[(5 + r, 5 + s)];
        }
        for j in 0..NI {
            a[(7 + r, j)] += b_c[5 + r] * u_row(j);
        }
    }
    a
}

/// A common Lyapunov matrix for the implemented loop over the speed triangle, the parameter box
/// and the actuator box `abox` (one SDP, vertex-exact): `Ok((max eigenvalue of He(P A)/λ_max(P),
/// vertices))` if one exists. Not part of [`verify`] (see the module doc).
pub fn implemented_certificate(
    model: &AwareModel,
    told: &SteeringActuator,
    h: f64,
    sol: &AwareSolution,
    abox: &ActuatorBox,
) -> Result<(f64, usize), AwareError> {
    let told_pt = (told.tau, told.pade_time(h));
    let mut mats = Vec::new();
    for (i, &(v, w)) in model.speeds.vertices().iter().enumerate() {
        for c in model.corners() {
            for &tau in &abox.tau {
                for &d in &abox.delay {
                    mats.push(implemented_matrix(
                        model,
                        v,
                        w,
                        &c,
                        &sol.gains.k[i],
                        (tau, d + 0.5 * h),
                        told_pt,
                    ));
                }
            }
        }
    }
    // Find P ⪰ I, He(P A) ⪯ −2αP... here: He(P A_j) ⪯ −ε I, minimise t with P ⪯ t I.
    let np = NI * (NI + 1) / 2;
    let nv = np + 1;
    let p_of = |x: &[f64]| {
        DMatrix::from_fn(NI, NI, |i, j| {
            let (i, j) = if i <= j { (i, j) } else { (j, i) };
            x[j * (j + 1) / 2 + i]
        })
    };
    let mut pb = ProblemBuilder::new();
    let _ = pb.vars(nv);
    pb.minimise(sdp::Var(np), 1.0);
    let eps = 1e-6;
    for a in &mats {
        pb.lmi(Lmi::from_affine(nv, |x| {
            let p = p_of(x);
            let he = &p * a + a.transpose() * &p;
            -he - DMatrix::identity(NI, NI) * eps
        }));
    }
    pb.lmi(Lmi::from_affine(nv, |x| {
        p_of(x) - DMatrix::identity(NI, NI)
    }));
    pb.lmi(Lmi::from_affine(nv, |x| {
        DMatrix::identity(NI, NI) * x[np] - p_of(x)
    }));
    let prob = pb
        .build()
        .map_err(|e| AwareError::Invalid(format!("implemented-loop certificate: {e}")))?;
    let s = sdp::Backend::Native
        .solve(&prob, &sdp::Settings::default())
        .map_err(|e| AwareError::Invalid(format!("implemented-loop certificate: {e}")))?;
    match s.status {
        Status::Solved | Status::AlmostSolved => {}
        st => {
            return Err(AwareError::Verification(format!(
                "no common Lyapunov matrix proves the implemented loop stable over the actuator box τ ∈ [{}, {}] s, d ∈ [{}, {}] s (solver status {st:?})",
                abox.tau[0], abox.tau[1], abox.delay[0], abox.delay[1]
            )));
        }
    }
    let p = p_of(&s.x);
    let pmax = max_eig(&p);
    let mut worst = f64::NEG_INFINITY;
    for a in &mats {
        let he = &p * a + a.transpose() * &p;
        worst = worst.max(max_eig(&he) / pmax);
    }
    if worst.is_nan() || worst >= 0.0 {
        return Err(AwareError::Verification(format!(
            "implemented-loop certificate rebuilt: max eigenvalue of He(P A) {worst:e} (must be < 0)"
        )));
    }
    Ok((worst, mats.len()))
}

/// The grid of one check: speeds, the stiffness pairs (independent corners, or scaled together),
/// masses, inertias and actuators.
struct Grid {
    speeds: Vec<f64>,
    stiffness: Vec<(f64, f64)>,
    inv_m: [f64; 3],
    inv_iz: [f64; 3],
    actuators: Vec<SteeringActuator>,
}

impl Grid {
    /// The grid over `speeds`, the `stiffness` pairs and `actuators`, with the model's masses
    /// and inertias at three levels each.
    fn new(
        model: &AwareModel,
        speeds: Vec<f64>,
        stiffness: Vec<(f64, f64)>,
        actuators: Vec<SteeringActuator>,
    ) -> Self {
        Grid {
            speeds,
            stiffness,
            inv_m: three(model.inv_m),
            inv_iz: three(model.inv_iz),
            actuators,
        }
    }
}

fn three(iv: [f64; 2]) -> [f64; 3] {
    [iv[0], 0.5 * (iv[0] + iv[1]), iv[1]]
}

fn grid_speeds(model: &AwareModel) -> Vec<f64> {
    let tri = model.speeds;
    (0..5)
        .map(|i| tri.vx_min + (tri.vx_max - tri.vx_min) * i as f64 / 4.0)
        .collect()
}

/// Largest spectral radius over the grid and where. With `stop_unstable` the walk ends at the
/// first point with radius ≥ 1 (or not computable), whose radius is then returned: enough for a
/// check that only asks whether the whole grid is stable.
fn worst_radius(
    model: &AwareModel,
    told: &SteeringActuator,
    h: f64,
    sol: &AwareSolution,
    g: &Grid,
    stop_unstable: bool,
) -> (f64, String, usize) {
    let mut worst = 0.0f64;
    let mut worst_pt = String::new();
    let mut n = 0;
    let copy = crate::model::actuator::ActuatorModel::new(told, h).discrete();
    for &v in &g.speeds {
        let k = sol.gains.gain(v);
        for &(cf, cr) in &g.stiffness {
            for &a in &g.inv_m {
                for &b in &g.inv_iz {
                    for act in &g.actuators {
                        let p = FrozenPlant {
                            vx: v,
                            m: 1.0 / a,
                            iz: 1.0 / b,
                            cf,
                            cr,
                            lf: model.lf,
                            lr: model.lr,
                            actuator: *act,
                        };
                        let r = spectral_radius(&closed_loop_with(&p, &k, &copy, h));
                        n += 1;
                        if stop_unstable && (r.is_nan() || r >= 1.0) {
                            return (r, String::new(), n);
                        }
                        if r > worst {
                            worst = r;
                            worst_pt = format!(
                                "v = {v:.2} m/s, Cf = {cf:.0}, Cr = {cr:.0}, m = {:.0}, Iz = {:.0}, tau = {:.3} s, delay = {:.3} s",
                                1.0 / a,
                                1.0 / b,
                                act.tau,
                                act.delay
                            );
                        }
                    }
                }
            }
        }
    }
    (worst, worst_pt, n)
}

/// Item 2 with the told actuator over the independent corners (must pass).
fn sampled_told(
    model: &AwareModel,
    told: &SteeringActuator,
    h: f64,
    sol: &AwareSolution,
) -> Result<(f64, String, usize), AwareError> {
    let stiffness = three(model.cf)
        .iter()
        .flat_map(|&cf| three(model.cr).map(|cr| (cf, cr)))
        .collect();
    let g = Grid::new(model, grid_speeds(model), stiffness, vec![*told]);
    let (worst, pt, n) = worst_radius(model, told, h, sol, &g, false);
    if worst.is_nan() || worst >= 1.0 {
        return Err(AwareError::Verification(format!(
            "sampled loop with the told actuator unstable at {pt}: spectral radius {worst:.6} (must be < 1)"
        )));
    }
    Ok((worst, pt, n))
}

/// The candidate actuator boxes around the told actuator, smallest first: lag within a factor r,
/// dead time within ±Δd (never below 0).
pub const COVERAGE_STEPS: [(f64, f64); 4] = [(1.1, 0.01), (1.25, 0.025), (1.5, 0.05), (2.0, 0.1)];

/// Item 3: the largest candidate box ([`COVERAGE_STEPS`]) over which the sampled loop with the
/// actuator *mismatched* (true τ_t, d_t at the box's ends and middle; C_f and C_r scaled
/// together) stays stable; `None` if not even the smallest. Also the worst radius inside it.
pub fn actuator_coverage(
    model: &AwareModel,
    told: &SteeringActuator,
    h: f64,
    sol: &AwareSolution,
) -> (Option<ActuatorBox>, f64) {
    let stiffness = three(model.cf)
        .into_iter()
        .zip(three(model.cr))
        .collect::<Vec<_>>();
    let mut best = None;
    let mut best_radius = 0.0;
    for (r, dd) in COVERAGE_STEPS {
        let abox = ActuatorBox {
            tau: [told.tau / r, told.tau * r],
            delay: [(told.delay - dd).max(0.0), told.delay + dd],
        };
        // The box's worst radius is the maximum over its points, whatever the order they are
        // visited in; a box with one unstable point is rejected whatever the others give, so the
        // walk stops there. It visits one actuator at a time, the largest mismatches first (the
        // box's corners, then its edges' middles, then the centre; longer dead time, then
        // faster lag first), and the speeds from the top, so that a rejected box is found early
        // (the default design's third box: after 12 points instead of 912).
        let (taus, delays) = (three(abox.tau), three(abox.delay));
        let mut actuators: Vec<(usize, SteeringActuator)> = (0..3)
            .flat_map(|i| (0..3).map(move |j| (i, j)))
            .map(|(i, j)| {
                let inner = usize::from(i == 1) + usize::from(j == 1);
                (
                    inner,
                    SteeringActuator {
                        tau: taus[i],
                        delay: delays[j],
                    },
                )
            })
            .collect();
        actuators.sort_by(|a, b| {
            a.0.cmp(&b.0)
                .then(b.1.delay.total_cmp(&a.1.delay))
                .then(a.1.tau.total_cmp(&b.1.tau))
        });
        let mut speeds = grid_speeds(model);
        speeds.reverse();
        let mut worst = 0.0f64;
        for (_, act) in &actuators {
            let g = Grid::new(model, speeds.clone(), stiffness.clone(), vec![*act]);
            let (w, _, _) = worst_radius(model, told, h, sol, &g, true);
            worst = if w < 1.0 { worst.max(w) } else { w };
            if worst.is_nan() || worst >= 1.0 {
                break;
            }
        }
        if worst < 1.0 {
            best = Some(abox);
            best_radius = worst;
        } else {
            break;
        }
    }
    (best, best_radius)
}

/// The largest spectral radius of the sampled loop, and where, with the true actuator each of
/// `actuators` while the controller's copy keeps `told`, over the grid of item 3 (five speeds,
/// C_f and C_r scaled together, m and I_z at the ends and the middle of their ranges).
pub fn mismatched_radius(
    model: &AwareModel,
    told: &SteeringActuator,
    h: f64,
    sol: &AwareSolution,
    actuators: &[SteeringActuator],
) -> (f64, String) {
    let g = Grid::new(
        model,
        grid_speeds(model),
        three(model.cf).into_iter().zip(three(model.cr)).collect(),
        actuators.to_vec(),
    );
    let (worst, at, _) = worst_radius(model, told, h, sol, &g, false);
    (worst, at)
}

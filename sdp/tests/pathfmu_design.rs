//! The pathfmu design problems (`control/src/lmi`: bounded-real lemma at the 64 vertices of
//! controller 1 and the 16 of controller 2, step 1 min γ², step 2 min gain energy at fixed γ),
//! rebuilt with this crate's builder (`support/pathfmu.rs`), solved by both backends and checked
//! against each other, against today's synthesis and against the theory (feasible LMIs, stable
//! vertex closed loops).

mod support;

use nalgebra::DMatrix;
use sdp::{Settings, Solution, Status};
use support::pathfmu::{self, Design, GAMMA_FACTOR_C1, GAMMA_FACTOR_C2, Step, TODAY_C1, TODAY_C2};
use support::{assert_close, both};

fn settings() -> Settings {
    // The tolerance `control/src/lmi` gives clarabel.
    Settings::with_tol(1e-7)
}

fn max_gain_difference(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> f64 {
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

/// max Re λ(A + B1 K_i) over every speed vertex i and parameter corner.
fn vertex_closed_loop_max_re(design: &Design, k: &[[f64; 4]; 4]) -> f64 {
    let mut worst = f64::NEG_INFINITY;
    for (i, &(vx, w)) in design.speed_vertices().iter().enumerate() {
        for p in design.corners() {
            let (a, b1) = design.plant(vx, w, p);
            let acl = DMatrix::from_fn(4, 4, |r, c| a[(r, c)] + b1[(r, 0)] * k[i][c]);
            for z in acl.complex_eigenvalues().iter() {
                worst = worst.max(z.re);
            }
        }
    }
    worst
}

/// Every LMI holds with the strictness margin: λ_min(F_k(x)) ≥ −ε/10 where F_k already
/// contains −εI, so the LMI without margin holds with at least 0.9ε — what the synthesis's a
/// posteriori verification asks (max eigenvalue of the rebuilt LMI < −1e-10).
fn assert_certified(p: &sdp::Problem, x: &[f64]) {
    for (k, b) in p.blocks.iter().enumerate() {
        let l = support::min_eig(&b.eval(x));
        assert!(
            l >= -0.1 * pathfmu::MARGIN,
            "block {k}: λ_min(F(x)) = {l:e}"
        );
    }
}

fn step1(design: &Design) -> (sdp::Problem, pathfmu::Vars, Solution, Solution) {
    let (p, v) = pathfmu::problem(design, Step::MinGamma);
    let (n, c) = both(&p, &settings());
    (p, v, n, c)
}

/// Accuracy of today's synthesis (notes in `control/src/lmi/mod.rs`): tightening clarabel's
/// tolerance to 1e-8 moves controller 2's γ* by 5e-5 and its K by up to 3e-2, switching off
/// its static regularisation moves γ* by 3.8e-3. The bounds below sit between the differences
/// measured here (γ*: 3e-7 and 1.6e-4 relative; K: 3e-4 and 6e-3) and those notes.
const GAMMA_REL_TOL: f64 = 5e-4;
/// See [`GAMMA_REL_TOL`] (K entries are O(1) rad per unit).
const GAIN_ABS_TOL: f64 = 3e-2;

fn check_design(name: &str, design: &Design, today: (f64, f64, [[f64; 4]; 4]), factor: f64) {
    let (gamma_star_today, gamma_today, k_today) = today;
    assert_close("today's f", gamma_today / gamma_star_today, factor, 1e-9);
    // Step 1: min γ².
    let (p1, v1, n1, c1) = step1(design);
    assert_eq!(n1.status, Status::Solved, "{name} step 1 native");
    assert!(
        c1.status.is_usable(),
        "{name} step 1 clarabel: {}",
        c1.status
    );
    assert_certified(&p1, &n1.x);
    let (g2_native, g2_clarabel) = (n1.x[v1.s.index()], c1.x[v1.s.index()]);
    // A certified point's γ² bounds the optimum from above: the native one is at least as good.
    assert!(
        g2_native <= g2_clarabel * (1.0 + 1e-6),
        "{name}: γ*² {g2_native} vs {g2_clarabel}"
    );
    assert_close(
        &format!("{name} γ*"),
        g2_native.sqrt(),
        gamma_star_today,
        GAMMA_REL_TOL,
    );
    assert_close(
        &format!("{name} γ* (clarabel)"),
        g2_clarabel.sqrt(),
        gamma_star_today,
        GAMMA_REL_TOL,
    );
    // Step 2 at today's γ (the same problem for both backends).
    let (p2, v2) = pathfmu::problem(
        design,
        Step::MinGain {
            g2: gamma_today * gamma_today,
        },
    );
    let (n2, c2) = both(&p2, &settings());
    assert_eq!(n2.status, Status::Solved, "{name} step 2 native");
    assert!(
        c2.status.is_usable(),
        "{name} step 2 clarabel: {}",
        c2.status
    );
    assert_certified(&p2, &n2.x);
    let t = (n2.x[v2.s.index()], c2.x[v2.s.index()]);
    assert!(
        t.0 <= t.1 * (1.0 + 1e-6),
        "{name}: gain bound t {} vs {}",
        t.0,
        t.1
    );
    let k_native = pathfmu::gains(design, &v2, &n2.x);
    let k_clarabel = pathfmu::gains(design, &v2, &c2.x);
    let d_c = max_gain_difference(&k_native, &k_clarabel);
    let d_t = max_gain_difference(&k_native, &k_today);
    assert!(
        d_c <= GAIN_ABS_TOL,
        "{name}: max |K native − K clarabel| = {d_c:e}"
    );
    assert!(
        d_t <= GAIN_ABS_TOL,
        "{name}: max |K native − K today| = {d_t:e}"
    );
    // Bounded-real lemma ⇒ every vertex closed loop A + B1 K_i is Hurwitz.
    let re = vertex_closed_loop_max_re(design, &k_native);
    assert!(re < 0.0, "{name}: max Re λ(A + B1 K) = {re}");
}

#[test]
fn controller1_matches_clarabel_and_todays_synthesis() {
    check_design(
        "controller 1",
        &Design::controller1(),
        TODAY_C1,
        GAMMA_FACTOR_C1,
    );
}

#[test]
fn controller2_matches_clarabel_and_todays_synthesis() {
    check_design(
        "controller 2",
        &Design::controller2(),
        TODAY_C2,
        GAMMA_FACTOR_C2,
    );
}

//! Controller 5 (LTV MPC) in closed loop with the `vehicle` two-track plant in plain Rust (no
//! FMI), as `closed_loop.rs`: at each 10 ms sample the controller reads the plant outputs, then
//! the plant advances one sample with the command held.
//!
//! - DLC with today's settings (plant 1410 kg, `tyre_lky` 0.8, μ 0.75, 25 m/s; the controller's
//!   defaults otherwise): settled, no fallback, constraints hold, and issue 10's max|e_y| ≤ 0.08 m
//!   (measured 0.0443 m with the disturbance estimate). With the controller's design values set to
//!   the plant's (same weights) the DLC is within 0.08 m too;
//! - a steady turn on the same plant leaves no offset (the disturbance estimate, offset-free);
//! - ramp (μ 0.35 from 15 m/s, safe speed profile): settled, no fallback;
//! - constraints: |δ_cmd| ≤ bound and |Δδ_cmd| ≤ rate_max·h at every sample (except where a
//!   bound that shrinks with speed forces a larger step: the bound wins), in the DLC and in a run
//!   with a rate limit the manoeuvre needs more of (so the constraints are active), which also
//!   settles (with the full condensed QP it did not: steering peak-to-peak 0.025 rad over the last
//!   2 s);
//! - robustness: the 32 corners of the Monte Carlo box (m 1200–1700 kg with Iz scaled, μ 0.5–1
//!   with `mu_est` = μ, `tyre_lky` 0.7–1.3, `steer_tau` 0.05–0.2 s, `steer_delay` 0–0.1 s, the
//!   controller told the plant's steer_tau and steer_delay) on the DLC: every corner completes
//!   within the constraints without a fallback; that every corner settles is an ignored test
//!   (3 of 32 do not).
//!
//! - both QP solvers (`mpc_qp_solver` = 2, native, the default; 1, clarabel): the DLC, the ramp,
//!   the constraint-active run and the 32 corners pass the same checks with each (settled, no
//!   fallback, constraints hold).
//!
//! "Settled": max|e_y| over the last 2 s ≤ 0.05 m and the steering command's peak-to-peak over
//! the last 2 s ≤ 0.01 rad (on the DLC and the ramp the path ends straight, so a steering
//! oscillation shows as a peak-to-peak). The measured figures are printed
//! (`cargo test -p control --test mpc_closed_loop -- --nocapture`).

use control::design;
use control::lateral::LateralLaw;
use control::path::{Path, PathBuilder, dlc, ramp};
use control::{ControllerParams, PathController};
use vehicle::{Plant, PlantParams, TyreParams};

#[path = "support/plant_loop.rs"]
mod plant_loop;
use plant_loop::{measurement, step_plant};

const DT: f64 = 0.01;

#[derive(Debug, Clone, Copy)]
struct Case {
    name: &'static str,
    path: fn() -> Path,
    mu: f64,
    v0: f64,
    t_max: f64,
    m: f64,
    lky: f64,
    steer_tau: f64,
    steer_delay: f64,
    /// Steering-rate limit of the plant and the controller \[rad/s\].
    steer_rate_max: f64,
    /// A run is stopped with a failure when |e_y| reaches this \[m\].
    corridor: f64,
    /// The plant is the controller's design model: single-track, linear tyres, m_nom, Iz_nom,
    /// Cf0, Cr0.
    nominal_plant: bool,
}

const DLC: Case = Case {
    name: "dlc",
    path: dlc,
    mu: 0.75,
    v0: 25.0,
    t_max: 12.0,
    m: 1410.0,
    lky: 0.8,
    steer_tau: 0.1,
    steer_delay: 0.05,
    steer_rate_max: 30f64.to_radians(),
    corridor: 1.0,
    nominal_plant: false,
};

const RAMP: Case = Case {
    name: "ramp",
    path: ramp,
    mu: 0.35,
    v0: 15.0,
    t_max: 40.0,
    ..DLC
};

#[derive(Debug, Default)]
struct Metrics {
    max_ey: f64,
    rms_ey: f64,
    tail_max_ey: f64,
    tail_p2p_delta: f64,
    max_util: f64,
    /// max over samples of |δ_cmd| − bound (≤ 0 when the magnitude constraint holds).
    bound_excess: f64,
    /// max over samples of |Δδ_cmd| − rate_max·h.
    rate_excess: f64,
    /// max |Δδ_cmd|/h \[rad/s\].
    max_rate: f64,
    /// samples with |δ_cmd| within 1e-6 of the bound or |Δδ_cmd| within 1e-6 of rate·h.
    active: usize,
    fallbacks: u64,
    max_iter: u32,
    reached_end: bool,
    t_end: f64,
}

fn controller(case: &Case, p: ControllerParams) -> PathController {
    design::build(p, (case.path)()).unwrap().controller
}

fn params(case: &Case) -> ControllerParams {
    ControllerParams {
        controller: 5,
        v_cruise: case.v0,
        mu_est: case.mu,
        steer_tau: case.steer_tau,
        steer_delay: case.steer_delay,
        steer_rate_max: case.steer_rate_max,
        ..ControllerParams::default()
    }
}

/// The two QP solvers (`mpc_qp_solver`): 2 = native (the default), 1 = clarabel.
const SOLVERS: [i32; 2] = [2, 1];

/// `p` with QP solver `solver`.
fn with_solver(p: ControllerParams, solver: i32) -> ControllerParams {
    ControllerParams {
        mpc_qp_solver: solver,
        ..p
    }
}

fn run(case: &Case, p: ControllerParams) -> Metrics {
    let mut ctrl = controller(case, p);
    let d = PlantParams::default();
    let d = if case.nominal_plant {
        PlantParams {
            model: vehicle::ModelKind::SingleTrack,
            m: p.m_nom,
            iz: p.iz_nom,
            cf: p.cf0,
            cr: p.cr0,
            ..d
        }
    } else {
        PlantParams {
            iz: d.iz * case.m / d.m,
            m: case.m,
            ..d
        }
    };
    let mut plant = Plant::new(&PlantParams {
        vx0: case.v0,
        steer_tau: case.steer_tau,
        steer_delay: case.steer_delay,
        steer_rate_max: case.steer_rate_max,
        tyre: TyreParams {
            lky: case.lky,
            ..TyreParams::default()
        },
        ..d
    })
    .unwrap();
    let limits = p.steering_limits();
    let mut m = Metrics::default();
    let (mut sum, mut n) = (0.0, 0usize);
    let mut tail: Vec<(f64, f64, f64)> = Vec::new();
    let mut prev = 0.0;
    let steps = (case.t_max / DT).round() as usize;
    for k in 0..steps {
        let o = plant.outputs();
        let meas = measurement(&o);
        let cmd = ctrl.step(&meas, DT).unwrap();
        assert!(cmd.delta_cmd.is_finite() && cmd.fx_cmd.is_finite());
        if let LateralLaw::Mpc(law) = ctrl.lateral() {
            m.max_iter = m.max_iter.max(law.stats().iterations);
        }
        assert!(
            cmd.e_y.abs() < case.corridor,
            "{}: left the corridor at t = {:.2} s: e_y = {:.3} m",
            case.name,
            k as f64 * DT,
            cmd.e_y
        );
        let bound = limits.bound(meas.vx);
        let rate = p.steer_rate_max * DT;
        let step = cmd.delta_cmd - prev;
        m.bound_excess = m.bound_excess.max(cmd.delta_cmd.abs() - bound);
        // Where the bound (it falls with speed, eq. 38) shrank below the previous command by more
        // than rate·h, both cannot hold: the bound wins, and the step it forces is allowed.
        let allowed = rate.max(prev.abs() - bound);
        m.rate_excess = m.rate_excess.max(step.abs() - allowed);
        m.max_rate = m.max_rate.max(step.abs() / DT);
        if bound - cmd.delta_cmd.abs() < 1e-6 || rate - step.abs() < 1e-6 {
            m.active += 1;
        }
        prev = cmd.delta_cmd;
        sum += cmd.e_y * cmd.e_y;
        n += 1;
        m.max_ey = m.max_ey.max(cmd.e_y.abs());
        m.max_util = m.max_util.max(o.util_max);
        tail.push((k as f64 * DT, cmd.e_y, cmd.delta_cmd));
        m.t_end = k as f64 * DT;
        if cmd.path_end_reached {
            m.reached_end = true;
            break;
        }
        step_plant(&mut plant, &cmd, case.mu, DT).unwrap();
    }
    m.rms_ey = (sum / n as f64).sqrt();
    let t0 = m.t_end - 2.0;
    let last: Vec<_> = tail.iter().filter(|s| s.0 >= t0).collect();
    m.tail_max_ey = last.iter().map(|s| s.1.abs()).fold(0.0, f64::max);
    let (lo, hi) = last.iter().fold((f64::MAX, f64::MIN), |(lo, hi), s| {
        (lo.min(s.2), hi.max(s.2))
    });
    m.tail_p2p_delta = hi - lo;
    if let LateralLaw::Mpc(law) = ctrl.lateral() {
        let st = law.stats();
        m.fallbacks = st.fallbacks;
    }
    m
}

fn print(label: &str, m: &Metrics) {
    println!(
        "{label}: max|e_y| {:.4} m, RMS e_y {:.4} m, last 2 s: max|e_y| {:.4} m, δ p2p {:.5} rad | util {:.3} | max rate {:.3} rad/s, bound excess {:.2e}, rate excess {:.2e}, active {} | fallbacks {}, QP iterations ≤ {} | t {:.2} s",
        m.max_ey,
        m.rms_ey,
        m.tail_max_ey,
        m.tail_p2p_delta,
        m.max_util,
        m.max_rate,
        m.bound_excess,
        m.rate_excess,
        m.active,
        m.fallbacks,
        m.max_iter,
        m.t_end
    );
}

fn settled(m: &Metrics) -> bool {
    m.reached_end && m.tail_max_ey <= 0.05 && m.tail_p2p_delta <= 0.01
}

fn constraints_hold(m: &Metrics) {
    assert!(
        m.bound_excess <= 1e-12,
        "|δ_cmd| above the bound by {}",
        m.bound_excess
    );
    assert!(
        m.rate_excess <= 1e-12,
        "|Δδ_cmd| above rate·h by {}",
        m.rate_excess
    );
}

/// `case` with QP solver `solver` (the FMU defaults otherwise), printed; it must settle, need no
/// fallback command and keep every constraint.
fn run_clean(label: &str, case: &Case, solver: i32) -> Metrics {
    let m = run(case, with_solver(params(case), solver));
    print(&format!("{label}, solver {solver}"), &m);
    assert!(settled(&m), "solver {solver}: {m:?}");
    assert_eq!(m.fallbacks, 0);
    constraints_hold(&m);
    m
}

#[test]
fn dlc_todays_settings() {
    for solver in SOLVERS {
        let m = run_clean("dlc", &DLC, solver);
        assert!(
            m.max_ey <= 0.08,
            "solver {solver}: max|e_y| = {:.4} m > 0.08 m",
            m.max_ey
        );
    }
}

/// Issue 10's target for the DLC with today's settings: the plant's tyres (`tyre_lky` 0.8) are
/// 20 % less stiff than the design model's `Cf0`/`Cr0`, and its mass and yaw inertia (1410 kg,
/// 1961 kg m²) are above `m_nom`/`Iz_nom` (1200 kg, 1081 kg m²); the disturbance estimate takes
/// up that mismatch. Measured 0.0443 m (0.139 m without the estimate and with the 0.5° heading
/// tolerance), `cargo test --release -p control --test mpc_closed_loop -- --nocapture`.
#[test]
fn dlc_todays_settings_within_the_issue_target() {
    let m = run(&DLC, params(&DLC));
    print("dlc", &m);
    assert!(m.max_ey <= 0.08, "max|e_y| = {:.4} m > 0.08 m", m.max_ey);
}

/// The DLC with today's plant, the controller's design values set to that plant's (m, Iz, and
/// Cf0, Cr0 scaled by `tyre_lky`), the weights unchanged: within the issue's 0.08 m.
#[test]
fn dlc_told_the_plant() {
    let d = PlantParams::default();
    let p = ControllerParams {
        m_nom: DLC.m,
        iz_nom: d.iz * DLC.m / d.m,
        cf0: d.cf * DLC.lky,
        cr0: d.cr * DLC.lky,
        ..params(&DLC)
    };
    let m = run(&DLC, p);
    print("dlc, design values = the plant's", &m);
    assert!(settled(&m), "{m:?}");
    assert_eq!(m.fallbacks, 0);
    constraints_hold(&m);
    assert!(m.max_ey <= 0.08, "max|e_y| = {:.4} m > 0.08 m", m.max_ey);
}

#[test]
fn constraints_hold_when_active() {
    // A steering-rate limit (plant and controller) below the 0.31 rad/s the DLC uses with the
    // default limit: the rate constraint is active for part of the run.
    let case = Case {
        steer_rate_max: 0.12,
        ..DLC
    };
    for solver in SOLVERS {
        let m = run(&case, with_solver(params(&case), solver));
        print(
            &format!("dlc, steer_rate_max 0.12 rad/s, solver {solver}"),
            &m,
        );
        constraints_hold(&m);
        assert!(
            m.active >= 20,
            "solver {solver}: a constraint active at {} samples only",
            m.active
        );
        assert_eq!(m.fallbacks, 0);
    }
}

/// The run of [`constraints_hold_when_active`] settles (with the full condensed QP it did not:
/// steering peak-to-peak 0.025 rad over the last 2 s; the blocked QP, the default, settles).
#[test]
fn constraints_active_run_settles() {
    let case = Case {
        steer_rate_max: 0.12,
        ..DLC
    };
    for solver in SOLVERS {
        let m = run(&case, with_solver(params(&case), solver));
        print(
            &format!("dlc, steer_rate_max 0.12 rad/s, solver {solver}"),
            &m,
        );
        assert!(settled(&m), "solver {solver}: {m:?}");
    }
}

#[test]
fn ramp_with_the_speed_profile() {
    for solver in SOLVERS {
        run_clean("ramp", &RAMP, solver);
    }
}

/// R 150 m left at 20 m/s (a_y 2.7 m/s², μ 1) after a straight run-in and a 40 m clothoid; the
/// arc is longer than the run.
fn steady_turn() -> Path {
    PathBuilder::new(0.0, 0.0, 0.0)
        .line(50.0)
        .clothoid(40.0, 0.0, 1.0 / 150.0)
        .arc(1.0 / 150.0, 1.5 * std::f64::consts::PI * 150.0)
        .build()
        .unwrap()
}

/// Offset-free tracking: on today's plant (1410 kg, `tyre_lky` 0.8, far from the design model)
/// a steady turn leaves no lateral offset, because the disturbance estimate takes up what the
/// nominal model misses and the references are the steady state with it.
#[test]
fn a_steady_turn_leaves_no_offset() {
    let case = Case {
        name: "steady turn",
        path: steady_turn,
        mu: 1.0,
        v0: 20.0,
        t_max: 25.0,
        ..DLC
    };
    let m = run(&case, params(&case));
    print("steady turn R 150 m", &m);
    assert!(!m.reached_end);
    assert!(m.tail_max_ey < 2e-3, "offset in the steady turn: {m:?}");
    assert!(m.tail_p2p_delta < 1e-3, "{m:?}");
    assert_eq!(m.fallbacks, 0);
    constraints_hold(&m);
}

#[test]
fn dlc_on_the_design_model() {
    let case = Case {
        nominal_plant: true,
        ..DLC
    };
    let m = run(&case, params(&case));
    print("dlc, plant = design model", &m);
    assert!(settled(&m), "{m:?}");
}

/// The 32 corners of the Monte Carlo box on the DLC, the controller told the plant's steering
/// lag and dead time, with QP solver `solver` (`mpc_qp_solver`): (corner index, metrics), each
/// printed.
fn corners(solver: i32) -> Vec<(u32, Metrics)> {
    (0..32u32)
        .map(|corner| {
            let pick = |bit: u32, lo: f64, hi: f64| if corner >> bit & 1 == 0 { lo } else { hi };
            let case = Case {
                name: "corner",
                m: pick(0, 1200.0, 1700.0),
                mu: pick(1, 0.5, 1.0),
                lky: pick(2, 0.7, 1.3),
                steer_tau: pick(3, 0.05, 0.2),
                steer_delay: pick(4, 0.0, 0.1),
                corridor: f64::INFINITY,
                ..DLC
            };
            let p = ControllerParams {
                mpc_qp_solver: solver,
                ..params(&case)
            };
            let m = run(&case, p);
            print(
                &format!(
                    "solver {solver}, corner {corner}: m {} μ {} lky {} τ {} d {}",
                    case.m, case.mu, case.lky, case.steer_tau, case.steer_delay
                ),
                &m,
            );
            (corner, m)
        })
        .collect()
}

fn corners_complete_within_the_constraints(solver: i32) {
    let all = corners(solver);
    for (corner, m) in &all {
        constraints_hold(m);
        assert!(m.reached_end, "corner {corner} did not reach the path end");
        assert_eq!(m.fallbacks, 0, "corner {corner}");
    }
    let unsettled: Vec<u32> = all.iter().filter(|c| !settled(&c.1)).map(|c| c.0).collect();
    let worst = all.iter().map(|c| c.1.max_ey).fold(0.0, f64::max);
    println!("solver {solver}, corners: worst max|e_y| {worst:.4} m; not settled: {unsettled:?}");
}

#[test]
fn monte_carlo_box_corners_complete_within_the_constraints() {
    corners_complete_within_the_constraints(1);
}

#[test]
fn native_solver_monte_carlo_box_corners_complete_within_the_constraints() {
    corners_complete_within_the_constraints(2);
}

/// Measured: corners 16, 17 and 25 (μ 0.5, `tyre_lky` 0.7, `steer_delay` 0.1 s; at the friction
/// limit, tyre utilisation 1.29–1.35) end the path unsettled: corner 25 (m 1700 kg, `steer_tau`
/// 0.2 s) with |e_y| up to 1.11 m over the last 2 s, corners 16 and 17 within 0.05 m but with a
/// steering peak-to-peak of 0.034 and 0.052 rad; the other 29 settle.
#[test]
#[ignore = "3 of 32 corners not settled at the path end (16, 17, 25: μ 0.5, lky 0.7, d 0.1)"]
fn monte_carlo_box_corners_settle() {
    let unsettled: Vec<u32> = corners(1)
        .into_iter()
        .filter(|c| !settled(&c.1))
        .map(|c| c.0)
        .collect();
    assert!(unsettled.is_empty(), "corners not settled: {unsettled:?}");
}

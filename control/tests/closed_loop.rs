//! Closed loop in plain Rust: `PathController` ↔ `vehicle::Plant` (two-track, MF 5.2 tyres,
//! steering dead time + lag + rate limit), no FMI. Coupling: at each 10 ms sample the controller
//! reads the plant outputs, then the plant advances one sample with the command held (the
//! controller acts first; no extra delay beyond sample-and-hold).
//!
//! Scenarios (paper Sect. 4): `dlc` at 25 m/s, μ = 0.75; `ramp` from 15 m/s, μ = 0.35 with the
//! safe speed profile; plant mass 1410 kg (the controllers' design mass is 1200 kg), the plant's
//! other parameters at their C-class defaults (Iz 1964 kg·m², tyre stiffness 160/103.5 kN/rad at
//! static load). Controllers 1 and 2 use gains synthesised by `design::synthesis` for their design
//! models.
//! Assertions: no NaN, the run reaches the path end, |e_y| stays inside a corridor, speed error
//! bounded. RMS errors are printed (`cargo test -p control --test closed_loop -- --nocapture`),
//! not asserted to the paper's numbers.

use std::sync::OnceLock;

use control::design::{self, DesignOptions};
use control::lateral::scheduling::ScheduledGains;
use control::path::{Path, dlc, ramp};
use control::{ControllerKind, ControllerParams, PathController};
use vehicle::{Plant, PlantParams};

#[path = "support/plant_loop.rs"]
mod plant_loop;
use plant_loop::{measurement, step_plant};

const DT: f64 = 0.01;

struct Scenario {
    name: &'static str,
    path: fn() -> Path,
    mu: f64,
    v0: f64,
    t_max: f64,
    corridor: f64,
}

const DLC: Scenario = Scenario {
    name: "dlc",
    path: dlc,
    mu: 0.75,
    v0: 25.0,
    t_max: 12.0,
    corridor: 1.0,
};
const RAMP: Scenario = Scenario {
    name: "ramp",
    path: ramp,
    mu: 0.35,
    v0: 15.0,
    t_max: 40.0,
    corridor: 1.0,
};

#[derive(Debug, Default)]
struct Metrics {
    rms_ey: f64,
    max_ey: f64,
    rms_epsi: f64,
    rms_ex: f64,
    max_ex: f64,
    max_util: f64,
    max_delta: f64,
    m_hat_end: f64,
    t_end: f64,
    reached_end: bool,
}

fn params(controller: i32, sc: &Scenario) -> ControllerParams {
    ControllerParams {
        controller,
        v_cruise: sc.v0,
        mu_est: sc.mu,
        // The paper's design (the default actuator-aware design has its own tests,
        // tests/aware_closed_loop.rs).
        lateral_design: 1,
        lqr_actuator: false,
        ..ControllerParams::default()
    }
}

/// Gains per controller kind, synthesised once (they do not depend on the scenario).
fn gains(controller: i32) -> Option<ScheduledGains> {
    static G1: OnceLock<ScheduledGains> = OnceLock::new();
    static G2: OnceLock<ScheduledGains> = OnceLock::new();
    let p = params(controller, &DLC);
    let cell = match p.kind().unwrap() {
        ControllerKind::Integrated => &G1,
        ControllerKind::Comparison => &G2,
        _ => return None,
    };
    Some(*cell.get_or_init(|| {
        let r = design::synthesis(&p, &DesignOptions::default())
            .unwrap_or_else(|e| panic!("synthesis for controller {controller}: {e}"))
            .expect("controllers 1 and 2 are synthesised");
        println!(
            "controller {controller}: γ* = {:.4}, γ = {:.4}, {} in {} iterations, {:.1} ms, K1 = {:?}, K4 = {:?}",
            r.gamma_star,
            r.gamma,
            r.status,
            r.iterations,
            r.solve_time_s * 1e3,
            r.gains.k[0],
            r.gains.k[3]
        );
        // Sign convention: e_y > 0 (left of the path) must steer right (δ < 0) at every vertex,
        // and so must a heading error to the left.
        for (i, k) in r.gains.k.iter().enumerate() {
            assert!(k[0] < 0.0 && k[1] < 0.0, "controller {controller} K{}: {k:?}", i + 1);
        }
        r.gains
    }))
}

/// Controllers 1 and 2 from the cached gains (no new synthesis), 3 and 4 designed.
fn controller_for(controller: i32, sc: &Scenario) -> PathController {
    let (p, path) = (params(controller, sc), (sc.path)());
    match gains(controller) {
        Some(g) => design::from_gains(p, path, g).unwrap(),
        None => design::build(p, path).unwrap().controller,
    }
}

fn run(controller: i32, sc: &Scenario) -> Metrics {
    let mut ctrl = controller_for(controller, sc);
    let mut plant = Plant::new(&PlantParams {
        m: 1410.0,
        vx0: sc.v0,
        ..PlantParams::default()
    })
    .unwrap();
    let (mut sum_ey, mut sum_epsi, mut sum_ex, mut n) = (0.0, 0.0, 0.0, 0usize);
    let mut m = Metrics::default();
    let steps = (sc.t_max / DT).round() as usize;
    for k in 0..steps {
        let o = plant.outputs();
        let meas = measurement(&o);
        let cmd = ctrl
            .step(&meas, DT)
            .unwrap_or_else(|e| panic!("{} ctrl {controller} t {}: {e}", sc.name, k as f64 * DT));
        for v in [cmd.delta_cmd, cmd.fx_cmd, cmd.e_y, cmd.e_psi, cmd.vx_ref] {
            assert!(
                v.is_finite(),
                "{} ctrl {controller}: non-finite command {cmd:?}",
                sc.name
            );
        }
        assert!(
            cmd.e_y.abs() < sc.corridor,
            "{} ctrl {controller}: left the {} m corridor at t = {:.2} s, s = {:.1} m: e_y = {:.3} m",
            sc.name,
            sc.corridor,
            k as f64 * DT,
            cmd.s,
            cmd.e_y
        );
        sum_ey += cmd.e_y * cmd.e_y;
        sum_epsi += cmd.e_psi * cmd.e_psi;
        sum_ex += cmd.e_x * cmd.e_x;
        n += 1;
        m.max_ey = m.max_ey.max(cmd.e_y.abs());
        m.max_ex = m.max_ex.max(cmd.e_x.abs());
        m.max_util = m.max_util.max(o.util_max);
        m.max_delta = m.max_delta.max(o.delta.abs());
        m.m_hat_end = cmd.m_hat;
        m.t_end = k as f64 * DT;
        if cmd.path_end_reached {
            m.reached_end = true;
            break;
        }
        step_plant(&mut plant, &cmd, sc.mu, DT)
            .unwrap_or_else(|e| panic!("{} ctrl {controller}: plant step: {e}", sc.name));
    }
    let nf = n as f64;
    m.rms_ey = (sum_ey / nf).sqrt();
    m.rms_epsi = (sum_epsi / nf).sqrt();
    m.rms_ex = (sum_ex / nf).sqrt();
    println!(
        "{:4} controller {controller}: RMS e_x {:.4} m/s, e_y {:.4} m, e_psi {:.5} rad | max |e_x| {:.3}, |e_y| {:.3}, util {:.3}, |δ| {:.4} | m̂ end {:.0} kg | t {:.2} s",
        sc.name,
        m.rms_ex,
        m.rms_ey,
        m.rms_epsi,
        m.max_ex,
        m.max_ey,
        m.max_util,
        m.max_delta,
        m.m_hat_end,
        m.t_end
    );
    m
}

fn check(m: &Metrics, sc: &Scenario, controller: i32) {
    assert!(
        m.reached_end,
        "{} ctrl {controller}: did not reach the path end in {} s",
        sc.name, sc.t_max
    );
    assert!(
        m.max_ex < 2.0,
        "{} ctrl {controller}: speed error {}",
        sc.name,
        m.max_ex
    );
}

#[test]
fn dlc_controller_1() {
    let m = run(1, &DLC);
    check(&m, &DLC, 1);
    // The RBF mass estimate moves from the design 1200 kg towards the plant's 1410 kg.
    assert!(m.m_hat_end > 1200.0, "m̂ {}", m.m_hat_end);
}

#[test]
fn dlc_controller_2() {
    check(&run(2, &DLC), &DLC, 2);
}

#[test]
fn ramp_controller_1() {
    let m = run(1, &RAMP);
    check(&m, &RAMP, 1);
    // The safe speed profile keeps the tyres inside the friction limit.
    assert!(m.max_util < 1.0, "tyre utilisation {}", m.max_util);
}

#[test]
fn ramp_controller_2() {
    check(&run(2, &RAMP), &RAMP, 2);
}

#[test]
fn baselines_lqr_and_stanley_on_both_scenarios() {
    for c in [3, 4] {
        for sc in [&DLC, &RAMP] {
            check(&run(c, sc), sc, c);
        }
    }
}

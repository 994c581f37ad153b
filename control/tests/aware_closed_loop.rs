//! The actuator-aware design (`lateral_design = 2`, `lqr_actuator`) in closed loop with `vehicle::Plant` (two-track, MF 5.2
//! tyres, the steering dead time + lag + rate limit), no FMI, coupled as in
//! `tests/closed_loop.rs` (10 ms sample-and-hold, the controller acts first).
//!
//! - The scenarios of the product (`dlc` 25 m/s μ 0.75, `ramp` 15 m/s μ 0.35; plant 1410 kg,
//!   `tyre_lky` 0.8) against the targets of the design (docs/controller.md §7): DLC max|e_y| ≤
//!   0.05 m, RMS e_y ≤ 0.015 m, RMS e_ψ ≤ 0.5°; ramp max|e_y| ≤ 0.05 m with tyre utilisation < 1.
//! - A steady turn leaves no offset (the feedback acts on deviations from steady cornering and
//!   integrates e_y).
//! - Rebuilding from the certified gains (the FMU's restore) and saving/restoring the law's state
//!   mid-run continue bit for bit.
//! - Controller 3 with `lqr_actuator` (the LQR on the same actuator-augmented model) on the DLC.
//! - Draws of the robustness study that the former γ factor 1.5 left unsettled settle with the
//!   default, told only the nominal actuator.

use std::sync::OnceLock;

use control::aware::synthesis::AwareGains;
use control::design::{self, AwareReport};
use control::path::{Path, PathBuilder, dlc, ramp};
use control::{ControllerParams, Measurement, PathController};
use vehicle::{Plant, PlantParams};

#[path = "support/plant_loop.rs"]
mod plant_loop;
use plant_loop::{measurement, steering_reversals, step_plant, study_plant};

const DT: f64 = 0.01;

#[derive(Debug, Default)]
struct Metrics {
    max_ey: f64,
    rms_ey: f64,
    rms_epsi: f64,
    max_util: f64,
    ey_end: f64,
    reached_end: bool,
}

fn params(controller: i32, v0: f64, mu: f64) -> ControllerParams {
    ControllerParams {
        controller,
        v_cruise: v0,
        mu_est: mu,
        ..aware()
    }
}

/// The actuator-aware design for every controller that has one (selected explicitly: the
/// default of this version is the paper's design).
fn aware() -> ControllerParams {
    ControllerParams {
        lateral_design: 2,
        lqr_actuator: true,
        ..ControllerParams::default()
    }
}

/// The default design of controller 1, synthesised once (it does not depend on the scenario).
fn report() -> &'static AwareReport {
    static R: OnceLock<AwareReport> = OnceLock::new();
    R.get_or_init(|| {
        design::aware_synthesis(&aware(), control::ControllerKind::Integrated)
            .expect("the default design synthesises and verifies")
    })
}

fn controller(p: ControllerParams, path: Path) -> PathController {
    if p.controller == 1 {
        design::from_aware_gains(p, path, report().solution.gains).unwrap()
    } else {
        design::build(p, path).unwrap().controller
    }
}

fn plant(v0: f64) -> Plant {
    let mut pl = PlantParams {
        m: 1410.0,
        vx0: v0,
        ..PlantParams::default()
    };
    pl.tyre.lky = 0.8;
    Plant::new(&pl).unwrap()
}

fn measure(plant: &Plant) -> Measurement {
    measurement(&plant.outputs())
}

fn run(mut ctrl: PathController, mut plant: Plant, mu: f64, t_max: f64) -> Metrics {
    let mut m = Metrics::default();
    let (mut sum_ey, mut sum_epsi, mut n) = (0.0, 0.0, 0usize);
    for _ in 0..(t_max / DT).round() as usize {
        let cmd = ctrl.step(&measure(&plant), DT).unwrap();
        assert!(cmd.delta_cmd.is_finite() && cmd.fx_cmd.is_finite());
        sum_ey += cmd.e_y * cmd.e_y;
        sum_epsi += cmd.e_psi * cmd.e_psi;
        n += 1;
        m.max_ey = m.max_ey.max(cmd.e_y.abs());
        m.max_util = m.max_util.max(plant.outputs().util_max);
        m.ey_end = cmd.e_y;
        if cmd.path_end_reached {
            m.reached_end = true;
            break;
        }
        step_plant(&mut plant, &cmd, mu, DT).unwrap();
    }
    m.rms_ey = (sum_ey / n as f64).sqrt();
    m.rms_epsi = (sum_epsi / n as f64).sqrt();
    m
}

#[test]
fn aware_design_is_verified_without_back_off() {
    let r = report();
    let s = &r.solution;
    assert!(s.gamma_star > 0.0 && s.gamma_star.is_finite());
    // The told actuator is the nominal one: the first rung of the ladder is accepted.
    assert!(
        (s.gamma / s.gamma_star - aware().aware_gamma_factor).abs() < 1e-12,
        "γ/γ* = {}",
        s.gamma / s.gamma_star
    );
    let v = &r.verification;
    assert!(v.lmi_max_eig < 0.0 && v.q_min_eig > 0.0);
    assert!(v.sampled_max_radius < 1.0, "{v:?}");
    assert!(
        v.actuator_box.is_some(),
        "no actuator mismatch covered: {v:?}"
    );
    // Sign convention: left of the path (e_y > 0) steers right at every speed vertex.
    for k in &s.gains.k {
        assert!(k[1] < 0.0, "{k:?}");
    }
    // The reported synthesis time (the FMU's `synthesis_time`) spans the solve and the
    // verification after it.
    assert!(
        r.synthesis_time_s > s.solve_time_s && s.solve_time_s > 0.0,
        "synthesis {} s, solve {} s",
        r.synthesis_time_s,
        s.solve_time_s
    );
}

#[test]
fn dlc_meets_the_design_targets() {
    let p = params(1, 25.0, 0.75);
    let m = run(controller(p, dlc()), plant(25.0), 0.75, 12.0);
    println!("dlc controller 1 (aware): {m:?}");
    assert!(m.reached_end);
    assert!(m.max_ey <= 0.05, "max|e_y| {}", m.max_ey);
    assert!(m.rms_ey <= 0.015, "RMS e_y {}", m.rms_ey);
    assert!(
        m.rms_epsi <= 0.5f64.to_radians(),
        "RMS e_psi {}",
        m.rms_epsi
    );
}

#[test]
fn ramp_meets_the_design_targets_inside_the_friction_limit() {
    let p = params(1, 15.0, 0.35);
    let m = run(controller(p, ramp()), plant(15.0), 0.35, 40.0);
    println!("ramp controller 1 (aware): {m:?}");
    assert!(m.reached_end);
    assert!(m.max_ey <= 0.05, "max|e_y| {}", m.max_ey);
    assert!(m.max_util < 1.0, "tyre utilisation {}", m.max_util);
}

#[test]
fn a_steady_turn_leaves_no_offset() {
    // R 150 m left at 20 m/s (a_y 2.7 m/s², linear tyres at μ 1), after a straight run-in and a
    // 40 m clothoid; the arc is longer than the run (≈ 500 m ahead of the vehicle at the end).
    let path = PathBuilder::new(0.0, 0.0, 0.0)
        .line(50.0)
        .clothoid(40.0, 0.0, 1.0 / 150.0)
        .arc(1.0 / 150.0, 1.5 * std::f64::consts::PI * 150.0)
        .build()
        .unwrap();
    let p = params(1, 20.0, 1.0);
    let m = run(controller(p, path), plant(20.0), 1.0, 25.0);
    println!("steady turn: {m:?}");
    assert!(m.max_ey < 0.1, "{m:?}");
    assert!(
        m.ey_end.abs() < 2e-3,
        "offset in the steady turn: {} m",
        m.ey_end
    );
}

/// The FMU's restore: a controller rebuilt from the certified gains (no new synthesis) steps like
/// the designed one, and a state saved mid-run and restored into a fresh rebuild continues bit for
/// bit (the estimator, the actuator copies and the integral included).
#[test]
fn rebuild_and_state_restore_continue_bit_for_bit() {
    let p = params(1, 25.0, 0.75);
    let d = design::build(p, dlc()).unwrap();
    let gains: AwareGains = d.aware.as_ref().expect("the default design").solution.gains;
    let mut a = d.controller;
    let mut b = design::from_aware_gains(p, dlc(), gains).unwrap();
    let mut pa = plant(25.0);
    let mut pb = plant(25.0);
    let mut saved = Vec::new();
    for k in 0..600 {
        let (ma, mb) = (measure(&pa), measure(&pb));
        let (ca, cb) = (a.step(&ma, DT).unwrap(), b.step(&mb, DT).unwrap());
        assert_eq!(ca, cb, "step {k}");
        if k == 300 {
            saved.clear();
            a.save(&mut saved);
            let mut fresh = design::from_aware_gains(p, dlc(), gains).unwrap();
            fresh.restore(&saved).unwrap();
            b = fresh;
        }
        for (pl, c) in [(&mut pa, &ca), (&mut pb, &cb)] {
            step_plant(pl, c, 0.75, DT).unwrap();
        }
    }
    // A state of another length is refused, not half-read.
    let mut c = design::from_aware_gains(p, dlc(), gains).unwrap();
    assert!(c.restore(&saved[..saved.len() - 1]).is_err());
}

#[test]
fn lqr_on_the_actuator_augmented_model_beats_the_plain_lqr_on_the_dlc() {
    let p = params(3, 25.0, 0.75);
    let plain = ControllerParams {
        lqr_actuator: false,
        ..p
    };
    let fair = run(controller(p, dlc()), plant(25.0), 0.75, 12.0);
    let old = run(controller(plain, dlc()), plant(25.0), 0.75, 12.0);
    println!("dlc controller 3: actuator-aware {fair:?}, plain {old:?}");
    assert!(fair.reached_end && old.reached_end);
    assert!(
        fair.max_ey < old.max_ey && fair.rms_ey < old.rms_ey,
        "{fair:?} vs {old:?}"
    );
}

/// The DLC from 25 m/s with plant `pl` at μ 1: the steering's peak-to-peak over the last 2 s
/// before the path end \[rad\] and the largest |e_y| there \[m\].
fn steering_swing_at_the_end(mut ctrl: PathController, mut plant: Plant) -> (f64, f64) {
    let mut hist = Vec::new();
    for _ in 0..1400 {
        let cmd = ctrl.step(&measure(&plant), DT).unwrap();
        hist.push((cmd.delta_cmd, cmd.e_y.abs()));
        if cmd.path_end_reached {
            break;
        }
        step_plant(&mut plant, &cmd, 1.0, DT).unwrap();
    }
    let tail = &hist[hist.len().saturating_sub(200)..];
    let (lo, hi, ey) = tail
        .iter()
        .fold((f64::MAX, f64::MIN, 0.0f64), |(a, b, e), &(d, y)| {
            (a.min(d), b.max(d), e.max(y))
        });
    (hi - lo, ey)
}

/// Issue-10 item 3: the plain LQR falls into a steering limit cycle in parts of the Monte Carlo
/// box of the DLC; the actuator-aware LQR, told the plant's actuator, settles after the DLC at
/// the corners of the box (m 1700 kg with Iz scaled, `tyre_lky` 0.7 and 1.3, lag 0.05 and
/// 0.2 s, dead time 0 and 0.1 s; μ 1).
#[test]
fn actuator_aware_lqr_settles_at_the_corners_of_the_monte_carlo_box() {
    for lky in [0.7, 1.3] {
        for tau in [0.05, 0.2] {
            for delay in [0.0, 0.1] {
                let pl = study_plant(1700.0, lky, tau, delay);
                let p = ControllerParams {
                    steer_tau: tau,
                    steer_delay: delay,
                    ..params(3, 25.0, 1.0)
                };
                let plant = Plant::new(&pl).unwrap();
                let (swing, ey) = steering_swing_at_the_end(controller(p, dlc()), plant);
                println!(
                    "lky {lky} tau {tau} delay {delay}: swing {swing:.2e} rad, |e_y| {ey:.2e} m"
                );
                assert!(
                    swing < 1f64.to_radians() && ey < 0.05,
                    "lky {lky} tau {tau} delay {delay}: swing {swing} rad, e_y {ey} m"
                );
            }
        }
    }
}

/// Draws of the nominal-actuator Monte Carlo (`study -- mc 150 1 nominal`, draws 6, 140 and 18,
/// the plant's values as the study prints them) that the former `aware_gamma_factor` 1.5 left
/// unsettled (`study -- one M MU LKY TAU DELAY nominal aware_gamma_factor=1.5
/// adapt_t_forget=1`): a faster lag with a longer dead time than told (≈ 2 Hz, growing), and a
/// wet road at the friction limit with a slow lag (ringing). With the default (docs/controller.md
/// §7.1) each settles by the FMU study's test: path end reached, |e_y| ≤ 0.05 m and fewer than 3
/// reversals of the road-wheel angle (swings ≥ 0.1°) over the last 2 s.
#[test]
fn actuator_mismatch_draws_of_the_monte_carlo_settle_with_the_default() {
    for (m, mu, lky, tau, delay, ey_max) in [
        (1437.0, 0.767, 1.173, 0.058, 0.091, 0.05),
        (1417.0, 0.861, 1.257, 0.057, 0.087, 0.05),
        (1436.0, 0.509, 0.817, 0.192, 0.098, 0.35),
    ] {
        let mut plant = Plant::new(&study_plant(m, lky, tau, delay)).unwrap();
        let mut ctrl = controller(params(1, 25.0, mu), dlc());
        let (mut hist, mut reached, mut max_ey) = (Vec::new(), false, 0.0f64);
        for k in 0..1400 {
            let cmd = ctrl.step(&measure(&plant), DT).unwrap();
            hist.push((k as f64 * DT, cmd.e_y, plant.outputs().delta));
            max_ey = max_ey.max(cmd.e_y.abs());
            if cmd.path_end_reached {
                reached = true;
                break;
            }
            step_plant(&mut plant, &cmd, mu, DT).unwrap();
        }
        let t_end = hist.last().unwrap().0;
        let tail: Vec<_> = hist.iter().filter(|h| h.0 > t_end - 2.0).collect();
        let ey_tail = tail.iter().map(|h| h.1.abs()).fold(0.0, f64::max);
        let deltas: Vec<f64> = tail.iter().map(|h| h.2).collect();
        let reversals = steering_reversals(&deltas, 0.1f64.to_radians());
        println!(
            "m {m} mu {mu} lky {lky} tau {tau} d {delay}: max|e_y| {max_ey:.4} m, last 2 s \
             |e_y| {ey_tail:.4} m, {reversals} reversals"
        );
        assert!(reached, "m {m} mu {mu}: the path end was not reached");
        assert!(
            ey_tail <= 0.05 && reversals < 3,
            "m {m} mu {mu} tau {tau} d {delay}: not settled (|e_y| {ey_tail} m, {reversals} reversals)"
        );
        assert!(max_ey <= ey_max, "m {m} mu {mu}: max|e_y| {max_ey} m");
    }
}

/// A told actuator whose verification once never finished: one of the sampled closed loops of
/// the certificate's grid made nalgebra's unbounded real-Schur iteration run for minutes
/// (Monte Carlo seed 2, draw 72 of the `study` example). With the eigenvalues capped
/// (`control::eigen`) the design finishes, and what it accepts is verified.
#[test]
fn a_told_actuator_whose_eigenvalues_once_did_not_converge_designs_in_bounded_time() {
    let p = ControllerParams {
        steer_tau: 0.08093275439343003,
        steer_delay: 0.08886158712874209,
        ..aware()
    };
    let r = design::aware_synthesis(&p, control::ControllerKind::Integrated)
        .expect("the design synthesises and verifies");
    let v = &r.verification;
    assert!(v.lmi_max_eig < 0.0 && v.q_min_eig > 0.0, "{v:?}");
    assert!(v.sampled_max_radius < 1.0, "{v:?}");
}

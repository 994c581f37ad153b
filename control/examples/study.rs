//! Closed-loop design study in plain Rust (`PathController` ↔ `vehicle::Plant`, no FMI): the DLC
//! and the ramp of the scenario files (plant 1410 kg, `tyre_lky` 0.8), or a seeded Monte Carlo
//! over the box of the robustness study (m 1200–1700 kg with Iz scaled, μ 0.5–1 with
//! mu_est = μ, tyre_lky 0.7–1.3, steer_tau 0.05–0.2 s, steer_delay 0–0.1 s). Used to choose
//! design weights on the whole box, not on one manoeuvre; the product's own study runs through
//! both FMUs (`pathfmu`).
//!
//! ```text
//! cargo run --release -p control --example study -- suite [all] [key=value ...]
//! cargo run --release -p control --example study -- mc N SEED told|nominal [key=value ...]
//! cargo run --release -p control --example study -- one M MU LKY TAU DELAY told|nominal [key=value ...]
//! ```
//! `all`: besides the DLC and the ramp, the other five scenarios of `scripts/scenarios/`
//! (dlc_mu1, dlc_mu05, iso3888_2, slalom, mixed_road; same μ, speeds, plant and start).
//! `key=value` override design parameters (`controller=3`, `aware_gamma_factor=2`, …; see
//! `apply`); the base is the actuator-aware design (`lateral_design=2`, `lqr_actuator=true`).

use control::ControllerParams;
use control::design;
use control::path::{Path, dlc, ramp};
use vehicle::{Plant, PlantParams};

#[path = "../tests/support/plant_loop.rs"]
mod plant_loop;
use plant_loop::{measurement, steering_reversals, step_plant, study_plant};

const DT: f64 = 0.01;

#[derive(Debug, Default, Clone)]
struct Metrics {
    max_ey: f64,
    rms_ey: f64,
    rms_epsi: f64,
    max_util: f64,
    settled: bool,
    completed: bool,
    gamma_ratio: f64,
}

struct Case {
    path: Path,
    mu: f64,
    t_max: f64,
    plant: PlantParams,
}

fn run(p: &ControllerParams, case: &Case) -> Result<Metrics, String> {
    let d = design::build(*p, case.path.clone()).map_err(|e| e.to_string())?;
    let mut ctrl = d.controller;
    let mut plant = Plant::new(&case.plant).map_err(|e| e.to_string())?;
    let steps = (case.t_max / DT).round() as usize;
    let (mut sum_ey, mut sum_epsi, mut n) = (0.0, 0.0, 0usize);
    let mut m = Metrics {
        gamma_ratio: d
            .aware
            .as_ref()
            .map_or(0.0, |a| a.solution.gamma / a.solution.gamma_star),
        ..Metrics::default()
    };
    let mut hist: Vec<(f64, f64, f64)> = Vec::new();
    for k in 0..steps {
        let o = plant.outputs();
        let meas = measurement(&o);
        let cmd = ctrl.step(&meas, DT).map_err(|e| e.to_string())?;
        sum_ey += cmd.e_y * cmd.e_y;
        sum_epsi += cmd.e_psi * cmd.e_psi;
        n += 1;
        m.max_ey = m.max_ey.max(cmd.e_y.abs());
        m.max_util = m.max_util.max(o.util_max);
        hist.push((k as f64 * DT, cmd.e_y, o.delta));
        if std::env::var("TRACE").is_ok() && k % 25 == 0 {
            let a = cmd.aware.unwrap_or_default();
            eprintln!(
                "t {:6.2} s {:7.2} vx {:6.3} vref {:6.3} ey {:+.4} epsi {:+.4} ff {:+.4} fb {:+.4} kap {:+.5} util {:.3} int {:+.4} th {:.1} {:.1} {:.1} {:.1}",
                k as f64 * DT,
                cmd.s,
                o.vx,
                cmd.vx_ref,
                cmd.e_y,
                cmd.e_psi,
                cmd.delta_ffw,
                cmd.delta_fb,
                cmd.kappa,
                o.util_max,
                a.int_ey,
                a.theta[0],
                a.theta[1],
                a.theta[2],
                a.theta[3]
            );
        }
        if cmd.path_end_reached {
            m.completed = true;
            break;
        }
        if cmd.e_y.abs() > 8.0 {
            break;
        }
        step_plant(&mut plant, &cmd, case.mu, DT).map_err(|e| e.to_string())?;
    }
    m.rms_ey = (sum_ey / n as f64).sqrt();
    m.rms_epsi = (sum_epsi / n as f64).sqrt();
    let t_end = hist.last().map_or(0.0, |h| h.0);
    let last: Vec<_> = hist.iter().filter(|h| h.0 > t_end - 2.0).collect();
    let ey_last = last.iter().map(|h| h.1.abs()).fold(0.0, f64::max);
    let delta_tail: Vec<f64> = last.iter().map(|h| h.2).collect();
    let osc = steering_reversals(&delta_tail, 0.1f64.to_radians()) >= 3;
    m.settled = m.completed && ey_last <= 0.05 && !osc;
    Ok(m)
}

/// `key=value` overrides of the design parameters this study varies.
fn apply(p: &mut ControllerParams, kv: &str) {
    let (k, v) = kv.split_once('=').expect("key=value");
    let x: f64 = match v {
        "true" => 1.0,
        "false" => 0.0,
        _ => v.parse().expect("number"),
    };
    match k {
        "controller" => p.controller = x as i32,
        "lateral_design" => p.lateral_design = x as i32,
        "lqr_actuator" => p.lqr_actuator = x != 0.0,
        "adapt_stiffness" => p.adapt_stiffness = x != 0.0,
        "ff_inverse" => p.ff_inverse = x != 0.0,
        "aware_gamma_factor" => p.aware_gamma_factor = x,
        "aware_vx_min" => p.aware_vx_min = x,
        "aware_vx_max" => p.aware_vx_max = x,
        "aware_tol_ey" => p.aware_tol_ey = x,
        "aware_tol_epsi" => p.aware_tol_epsi = x,
        "aware_tol_delta" => p.aware_tol_delta = x,
        "aware_tol_tint" => p.aware_tol_tint = x,
        "adapt_min" => p.adapt_min = x,
        "adapt_max" => p.adapt_max = x,
        "adapt_t_forget" => p.adapt_t_forget = x,
        "adapt_alpha_min" => p.adapt_alpha_min = x,
        "steer_tau" => p.steer_tau = x,
        "steer_delay" => p.steer_delay = x,
        "gamma_factor" => p.gamma_factor = x,
        "c_unc" => p.c_unc = x,
        "track" => p.track = x,
        "sf_v" => p.sf_v = x,
        "mpc_q_ey" => p.mpc_q_ey = x,
        "mpc_q_epsi" => p.mpc_q_epsi = x,
        "mpc_r" => p.mpc_r = x,
        "mpc_r_rate" => p.mpc_r_rate = x,
        "mpc_horizon" => p.mpc_horizon = x,
        "mpc_dt" => p.mpc_dt = x,
        "mpc_qp_solver" => p.mpc_qp_solver = x as i32,
        _ => panic!("unknown parameter {k} (see apply() for those this study varies)"),
    }
}

/// The study's base: the actuator-aware design for every controller that has one.
fn base() -> ControllerParams {
    ControllerParams {
        lateral_design: 2,
        lqr_actuator: true,
        ..ControllerParams::default()
    }
}

fn nominal_plant(v0: f64) -> PlantParams {
    let mut pl = PlantParams {
        m: 1410.0,
        vx0: v0,
        ..PlantParams::default()
    };
    pl.tyre.lky = 0.8;
    pl
}

/// One draw of the robustness box: the plant's parameters, and the controller told the drawn
/// actuator when `told`.
fn draw_case(
    base: &ControllerParams,
    told: bool,
    m: f64,
    mu: f64,
    lky: f64,
    tau: f64,
    delay: f64,
) -> (ControllerParams, Case) {
    let pl = study_plant(m, lky, tau, delay);
    let mut p = *base;
    p.v_cruise = 25.0;
    p.mu_est = mu;
    if told {
        p.steer_tau = tau;
        p.steer_delay = delay;
    }
    let case = Case {
        path: dlc(),
        mu,
        t_max: 14.0,
        plant: pl,
    };
    (p, case)
}

/// xorshift64*: deterministic uniform draws.
struct Rng(u64);
impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mode = args.first().map(String::as_str).unwrap_or("suite");
    match mode {
        "suite" => {
            let mut p = base();
            for kv in args[1..].iter().filter(|a| *a != "all") {
                apply(&mut p, kv);
            }
            let all = args[1..].iter().any(|a| a == "all");
            let xodr = concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../fmu-controller/resources/mixed_road.xodr"
            );
            let mut cases = vec![
                ("dlc", dlc(), 0.75, 25.0, 12.0, 0.0),
                ("ramp", ramp(), 0.35, 15.0, 40.0, 0.0),
            ];
            if all {
                // The other scenarios of scripts/scenarios/ (speeds, μ, durations, start).
                let road = control::path::readers::from_xodr_file(xodr, &Default::default())
                    .expect("mixed_road.xodr");
                cases.extend([
                    ("dlc_mu1", dlc(), 1.0, 25.0, 12.0, 0.0),
                    ("dlc_mu05", dlc(), 0.5, 20.0, 16.0, 0.0),
                    (
                        "iso3888_2",
                        control::path::readers::iso3888_2(),
                        1.0,
                        19.444,
                        20.0,
                        0.0,
                    ),
                    (
                        "slalom",
                        control::path::readers::slalom(),
                        1.0,
                        12.5,
                        30.0,
                        0.0,
                    ),
                    ("mixed_road", road, 1.0, 25.0, 160.0, -5.25),
                ]);
            }
            for (name, path, mu, v0, t, y0) in cases {
                let mut q = p;
                q.v_cruise = v0;
                q.mu_est = mu;
                let mut plant = nominal_plant(v0);
                plant.y0 = y0;
                let case = Case {
                    path,
                    mu,
                    t_max: t,
                    plant,
                };
                match run(&q, &case) {
                    Ok(m) => println!(
                        "{name:10} max|e_y| {:.4} m  RMS e_y {:.4} m  RMS e_psi {:.5} rad ({:.3} deg)  util {:.3}  settled {}",
                        m.max_ey,
                        m.rms_ey,
                        m.rms_epsi,
                        m.rms_epsi.to_degrees(),
                        m.max_util,
                        m.settled
                    ),
                    Err(e) => println!("{name:5} failed: {e}"),
                }
            }
        }
        "mc" => {
            let n: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(150);
            let seed: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
            let told = args.get(3).map(String::as_str) != Some("nominal");
            let mut base = base();
            for kv in args.iter().skip(4) {
                apply(&mut base, kv);
            }
            let mut rng = Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
            let mut res = Vec::new();
            for i in 0..n {
                let m = rng.uniform(1200.0, 1700.0);
                let mu = rng.uniform(0.5, 1.0);
                let lky = rng.uniform(0.7, 1.3);
                let tau = rng.uniform(0.05, 0.2);
                let delay = rng.uniform(0.0, 0.1);
                let (p, case) = draw_case(&base, told, m, mu, lky, tau, delay);
                if std::env::var("ONLY").is_ok_and(|s| s != i.to_string()) {
                    continue;
                }
                if std::env::var("ONLY").is_ok() {
                    eprintln!(
                        "draw {i}: m {m:?} mu {mu:?} tyre_lky {lky:?} steer_tau {tau:?} steer_delay {delay:?}"
                    );
                }
                let r = run(&p, &case);
                match &r {
                    Ok(x) => println!(
                        "{i:3} m {m:6.0} mu {mu:.3} lky {lky:.3} tau {tau:.3} d {delay:.3}: max|e_y| {:.3} util {:.2} settled {} gamma/gamma* {:.2}",
                        x.max_ey, x.max_util, x.settled, x.gamma_ratio
                    ),
                    Err(e) => println!(
                        "{i:3} m {m:6.0} mu {mu:.3} lky {lky:.3} tau {tau:.3} d {delay:.3}: FAILED {e}"
                    ),
                }
                res.push(r.unwrap_or_default());
            }
            let nn = res.len() as f64;
            let mut me: Vec<f64> = res.iter().map(|r| r.max_ey).collect();
            me.sort_by(|a, b| a.partial_cmp(b).unwrap());
            let frac =
                |f: &dyn Fn(&Metrics) -> bool| res.iter().filter(|r| f(r)).count() as f64 / nn;
            println!(
                "completed {:.3} settled {:.3} <=0.15 {:.3} <=0.3 {:.3} <=0.5 {:.3} median {:.3} p95 {:.3} worst {:.3}",
                frac(&|r| r.completed),
                frac(&|r| r.settled),
                frac(&|r| r.completed && r.max_ey <= 0.15),
                frac(&|r| r.completed && r.max_ey <= 0.3),
                frac(&|r| r.completed && r.max_ey <= 0.5),
                me[me.len() / 2],
                me[(0.95 * (me.len() - 1) as f64).round() as usize],
                me[me.len() - 1]
            );
        }
        "one" => {
            let x: Vec<f64> = (1..=5)
                .map(|i| {
                    args.get(i)
                        .and_then(|s| s.parse().ok())
                        .expect("one M MU LKY TAU DELAY")
                })
                .collect();
            let told = args.get(6).map(String::as_str) != Some("nominal");
            let mut base = base();
            for kv in args.iter().skip(7) {
                apply(&mut base, kv);
            }
            let (p, case) = draw_case(&base, told, x[0], x[1], x[2], x[3], x[4]);
            match run(&p, &case) {
                Ok(r) => println!(
                    "max|e_y| {:.4} RMS {:.4} util {:.2} settled {}",
                    r.max_ey, r.rms_ey, r.max_util, r.settled
                ),
                Err(e) => println!("FAILED {e}"),
            }
        }
        _ => eprintln!("usage: study suite|mc|one …"),
    }
}

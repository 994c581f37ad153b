//! Run one closed-loop scenario (`PathController` ↔ `vehicle::Plant`, no FMI) and print a CSV
//! trace to stdout and the RMS errors to stderr.
//!
//! `cargo run -p control --example closed_loop -- <dlc|ramp> <controller 1..4> \[every_n_samples\]`
//!
//! The other controller parameters are the defaults: change them with struct-update syntax
//! below, or run the FMUs with `pathfmu run <scenario> --set controller.NAME=VALUE` (by FMU name,
//! through the FMU's parameter table).
//!
//! Same coupling and scenario set-up as `tests/closed_loop.rs`: 10 ms sample, controller first,
//! plant mass 1410 kg, other plant parameters at their defaults.

use control::ControllerParams;
use control::design;
use control::path::Path;
use vehicle::{Plant, PlantParams};

#[path = "../tests/support/plant_loop.rs"]
mod plant_loop;
use plant_loop::{measurement, step_plant};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scenario = args.get(1).map(String::as_str).unwrap_or("dlc");
    let controller: i32 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let every: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(10);
    let (mu, v0, t_max) = match scenario {
        "dlc" => (0.75, 25.0, 12.0),
        "ramp" => (0.35, 15.0, 40.0),
        other => {
            eprintln!("unknown scenario {other} (dlc | ramp)");
            std::process::exit(2);
        }
    };
    let p = ControllerParams {
        controller,
        v_cruise: v0,
        mu_est: mu,
        ..ControllerParams::default()
    };
    if args.len() > 4 {
        eprintln!("usage: closed_loop <dlc|ramp> <controller 1..4> [every_n_samples]");
        std::process::exit(2);
    }
    p.validate().unwrap_or_else(|e| panic!("{e}"));
    let path = Path::from_spec(scenario).unwrap();
    let designed = design::build(p, path).unwrap_or_else(|e| {
        eprintln!("design failed: {e}");
        std::process::exit(1);
    });
    if let Some(r) = &designed.synthesis {
        eprintln!(
            "γ* = {:.4}, γ = {:.4}, {} ({} iterations, {:.1} ms)",
            r.gamma_star,
            r.gamma,
            r.status,
            r.iterations,
            r.solve_time_s * 1e3
        );
        for (i, k) in r.gains.k.iter().enumerate() {
            eprintln!("K{} = {:?}", i + 1, k);
        }
    }
    let mut ctrl = designed.controller;
    let mut plant = Plant::new(&PlantParams {
        m: 1410.0,
        vx0: v0,
        ..PlantParams::default()
    })
    .unwrap();
    let dt = 0.01;
    println!(
        "time,X,Y,psi,vx,vy,r,delta,util_max,s,kappa,e_y,e_psi,vx_ref,ax_ref,delta_ffw,delta_fb,delta_cmd,Fx_cmd,m_hat,w5_hat,S"
    );
    let (mut sy, mut sp, mut sx, mut n) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..(t_max / dt) as usize {
        let o = plant.outputs();
        let meas = measurement(&o);
        let c = ctrl.step(&meas, dt).unwrap();
        sy += c.e_y * c.e_y;
        sp += c.e_psi * c.e_psi;
        sx += c.e_x * c.e_x;
        n += 1.0;
        if k % every == 0 {
            println!(
                "{:.2},{:.3},{:.3},{:.5},{:.4},{:.4},{:.5},{:.5},{:.3},{:.3},{:.5},{:.4},{:.5},{:.4},{:.4},{:.5},{:.5},{:.5},{:.1},{:.1},{:.4},{:.4}",
                k as f64 * dt,
                o.x,
                o.y,
                o.psi,
                o.vx,
                o.vy,
                o.r,
                o.delta,
                o.util_max,
                c.s,
                c.kappa,
                c.e_y,
                c.e_psi,
                c.vx_ref,
                c.ax_ref,
                c.delta_ffw,
                c.delta_fb,
                c.delta_cmd,
                c.fx_cmd,
                c.m_hat,
                c.w5_hat,
                c.sliding
            );
        }
        if c.path_end_reached {
            break;
        }
        step_plant(&mut plant, &c, mu, dt).unwrap();
    }
    eprintln!(
        "{scenario} controller {controller}: RMS e_x {:.4} m/s, e_y {:.4} m, e_psi {:.5} rad",
        (sx / n).sqrt(),
        (sy / n).sqrt(),
        (sp / n).sqrt()
    );
}

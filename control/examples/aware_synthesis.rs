//! Prints the actuator-aware design for the default box: γ*, γ, the vertex gains, K at a few
//! speeds, the verification margins and the time. `cargo run --release -p control --example
//! aware_synthesis [native|clarabel]`. Environment: `TAU`, `DELAY` (told actuator), `VMIN`, `GF`
//! (γ factor, default the FMU's `aware_gamma_factor`), `TOL_PSI`, `TINT`, `VEHICLE_ONLY`,
//! `ACT_BOX`, and `REQ_BOX=τ_lo,τ_hi,d_lo,d_hi` (the worst sampled-loop radius with the true
//! actuator at each point of a 3×3 grid of that box).
use control::aware::certificate::{mismatched_radius, verify};
use control::aware::design_model::{AwareModel, SpeedTriangle};
use control::aware::synthesis::{AwareOptions, synthesize};
use control::model::actuator::SteeringActuator;

fn main() {
    let backend = match std::env::args().nth(1).as_deref() {
        Some("clarabel") => sdp::Backend::Clarabel,
        _ => sdp::Backend::Native,
    };
    let (cf0, cr0, c_unc) = (160000.0, 103500.0, 0.3);
    let model = AwareModel {
        lf: 1.06,
        lr: 1.85,
        cf: [cf0 * (1.0 - c_unc), cf0 * (1.0 + c_unc)],
        cr: [cr0 * (1.0 - c_unc), cr0 * (1.0 + c_unc)],
        inv_m: [1.0 / 1700.0, 1.0 / 1200.0],
        inv_iz: [1.0 / 2000.0, 1.0 / 1081.0],
        speeds: SpeedTriangle {
            vx_min: std::env::var("VMIN")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(8.0),
            vx_max: 30.0,
        },
    };
    let act = SteeringActuator {
        tau: std::env::var("TAU")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(0.1),
        delay: std::env::var("DELAY")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(0.05),
    };
    let structure = if std::env::var("VEHICLE_ONLY").is_ok() {
        control::aware::synthesis::GainStructure::VehicleOnly
    } else {
        control::aware::synthesis::GainStructure::Full
    };
    let actuator_box = std::env::var("ACT_BOX").ok().map(|s| {
        let v: Vec<f64> = s.split(',').map(|x| x.parse().unwrap()).collect();
        ([v[0], v[1]], [v[2], v[3]])
    });
    let opts = AwareOptions {
        backend,
        structure,
        actuator_box,
        gamma_factor: std::env::var("GF")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(control::ControllerParams::default().aware_gamma_factor),
        tolerances: control::aware::synthesis::Tolerances {
            e_psi: std::env::var("TOL_PSI")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(0.5f64.to_radians()),
            t_int: std::env::var("TINT")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(1.0),
            ..Default::default()
        },
        ..AwareOptions::default()
    };
    let t0 = std::time::Instant::now();
    let sol = synthesize(&model, &act, 0.01, &opts).expect("synthesis");
    let t_syn = t0.elapsed().as_secs_f64();
    println!(
        "gamma* = {:.6}, gamma = {:.6}, {} iterations, {:.1} ms",
        sol.gamma_star,
        sol.gamma,
        sol.iterations,
        1e3 * t_syn
    );
    for (i, k) in sol.gains.k.iter().enumerate() {
        println!("K{} = {:?}", i + 1, k.map(|x| (x * 1e4).round() / 1e4));
    }
    for v in [8.0, 15.0, 25.0, 30.0] {
        println!(
            "K({v}) = {:?}",
            sol.gains.gain(v).map(|x| (x * 1e4).round() / 1e4)
        );
    }
    required_box_report(&model, &act, &sol);
    let t1 = std::time::Instant::now();
    match verify(&model, &act, 0.01, &opts, &sol) {
        Ok(v) => println!(
            "verification {:.1} ms: {v:#?}",
            1e3 * t1.elapsed().as_secs_f64()
        ),
        Err(e) => println!(
            "verification failed after {:.1} ms: {e}",
            1e3 * t1.elapsed().as_secs_f64()
        ),
    }
}

/// `REQ_BOX=tau_lo,tau_hi,d_lo,d_hi`: worst spectral radius of the sampled loop with the actuator
/// mismatched at every (τ, d) of a 3×3 grid of that box (over the verification's speeds, masses,
/// inertias and the stiffness scaled together, [`mismatched_radius`]).
fn required_box_report(
    model: &AwareModel,
    told: &SteeringActuator,
    sol: &control::aware::synthesis::AwareSolution,
) {
    let Ok(s) = std::env::var("REQ_BOX") else {
        return;
    };
    let v: Vec<f64> = s.split(',').map(|x| x.parse().unwrap()).collect();
    let three = |a: f64, b: f64| [a, 0.5 * (a + b), b];
    for tau in three(v[0], v[1]) {
        for delay in three(v[2], v[3]) {
            let (worst, at) =
                mismatched_radius(model, told, 0.01, sol, &[SteeringActuator { tau, delay }]);
            println!("tau {tau:.3} d {delay:.3}: worst radius {worst:.5} at {at}");
        }
    }
}

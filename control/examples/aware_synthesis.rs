//! Prints the actuator-aware design for the default box: γ*, γ, the vertex gains, K at a few
//! speeds, the verification margins and the time. `cargo run --release -p control --example
//! aware_synthesis [native|clarabel]`.
use control::aware::actuator::SteeringActuator;
use control::aware::certificate::{ActuatorBox, verify};
use control::aware::design_model::{AwareModel, SpeedTriangle};
use control::aware::synthesis::{AwareOptions, synthesize};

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
            vx_min: 8.0,
            vx_max: 30.0,
        },
    };
    let act = SteeringActuator {
        tau: 0.1,
        delay: 0.05,
    };
    let opts = AwareOptions {
        backend,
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
    let arg = |i: usize, d: f64| -> f64 {
        std::env::args()
            .nth(i)
            .and_then(|s| s.parse().ok())
            .unwrap_or(d)
    };
    let abox = ActuatorBox {
        tau: [arg(2, 0.05), arg(3, 0.2)],
        delay: [arg(4, 0.0), arg(5, 0.1)],
    };
    let t1 = std::time::Instant::now();
    match verify(&model, &act, 0.01, &opts, &sol, &abox) {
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

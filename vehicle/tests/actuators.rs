//! Actuator responses seen at the plant outputs: steering dead time, lag, rate and angle
//! limits; longitudinal force dead time and lag.

use vehicle::{ModelKind, Plant, PlantInputs, PlantParams};

fn trace(p: &PlantParams, u: PlantInputs, n: usize) -> Vec<(f64, f64, f64)> {
    let mut plant = Plant::new(p).unwrap();
    (0..n)
        .map(|_| {
            plant.step(&u, 0.001).unwrap();
            let o = plant.outputs();
            (o.time, o.delta, o.fx_actual)
        })
        .collect()
}

#[test]
fn steering_dead_time_lag_and_rate_limit() {
    let p = PlantParams {
        model: ModelKind::SingleTrack,
        ..PlantParams::default()
    };
    // Small step (0.5°): the lag dominates, the rate limit (30°/s) is not reached.
    let d = 0.5f64.to_radians();
    let tr = trace(
        &p,
        PlantInputs {
            delta_cmd: d,
            ..PlantInputs::default()
        },
        400,
    );
    let first_move = tr.iter().find(|x| x.1 > 0.0).unwrap().0;
    let at = |t: f64| tr.iter().find(|x| x.0 >= t - 1e-9).unwrap().1;
    let lag_theory = d * (1.0 - (-(0.15 - p.steer_delay) / p.steer_tau).exp());
    println!(
        "0.5 deg step: first movement at {first_move:.3} s, delta(0.15 s) = {:.6} rad (first-order theory {lag_theory:.6})",
        at(0.15)
    );
    assert!((first_move - p.steer_delay - 0.001).abs() < 1.5e-3);
    assert!((at(0.15) / lag_theory - 1.0).abs() < 0.01);
    // Large step (20°): rate limited at 30°/s, then held at the command; 60° is clipped at
    // the angle limit.
    let tr = trace(
        &p,
        PlantInputs {
            delta_cmd: 60f64.to_radians(),
            ..PlantInputs::default()
        },
        3000,
    );
    let max_rate = tr
        .windows(2)
        .map(|w| (w[1].1 - w[0].1) / (w[1].0 - w[0].0))
        .fold(0.0, f64::max);
    let final_delta = tr.last().unwrap().1;
    println!(
        "60 deg command: largest rate {:.3} deg/s, final angle {:.3} deg (limit {:.3} deg)",
        max_rate.to_degrees(),
        final_delta.to_degrees(),
        p.steer_max.to_degrees()
    );
    assert!(max_rate <= p.steer_rate_max * (1.0 + 1e-9));
    assert!(max_rate > 0.99 * p.steer_rate_max);
    assert!((final_delta - p.steer_max).abs() < 1e-6);
}

#[test]
fn force_dead_time_and_lag() {
    let p = PlantParams {
        model: ModelKind::SingleTrack,
        ..PlantParams::default()
    };
    let tr = trace(
        &p,
        PlantInputs {
            fx_cmd: 1000.0,
            ..PlantInputs::default()
        },
        400,
    );
    let at = |t: f64| tr.iter().find(|x| x.0 >= t - 1e-9).unwrap().2;
    let theory = 1000.0 * (1.0 - (-(0.25 - p.fx_delay) / p.fx_tau).exp());
    println!("Fx after 0.25 s: {:.3} N (theory {theory:.3} N)", at(0.25));
    assert_eq!(at(p.fx_delay - 0.002), 0.0);
    assert!((at(0.25) / theory - 1.0).abs() < 0.01);
}

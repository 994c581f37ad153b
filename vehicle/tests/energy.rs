//! Issue 3 check 7 and issue 2: with no input on a flat road the total kinetic energy
//! (translation, yaw, wheel spin) decreases monotonically, for both models. Also after a turn
//! (non-zero vy, r, slips) once the steering is back at zero; for that case the steering
//! actuator is made instantaneous (no dead time or lag), because a held non-zero road-wheel
//! angle can do work on the single-track model of paper eq. (1)-(4).

mod common;
use common::*;
use vehicle::{ModelKind, Plant, PlantInputs, PlantOutputs, PlantParams};

fn kinetic_energy(p: &PlantParams, o: &PlantOutputs, model: ModelKind) -> f64 {
    let body = 0.5 * p.m * (o.vx * o.vx + o.vy * o.vy) + 0.5 * p.iz * o.r * o.r;
    let wheels = match model {
        ModelKind::TwoTrack => o.omega.iter().map(|w| 0.5 * p.iw * w * w).sum(),
        ModelKind::SingleTrack => 0.0,
    };
    body + wheels
}

fn check_monotonic(model: ModelKind, turn_first: bool) {
    let mut p = params(model, 30.0);
    if turn_first {
        p.steer_delay = 0.0;
        p.steer_tau = 0.0;
        p.steer_rate_max = 1e6;
    }
    let mut plant = Plant::new(&p).unwrap();
    if turn_first {
        // 2 s in a 0.03 rad turn, then one step with zero inputs (steering back at zero).
        run(
            &mut plant,
            200,
            |_, _| PlantInputs {
                delta_cmd: 0.03,
                ..PlantInputs::default()
            },
            |_| {},
        );
        run(&mut plant, 1, |_, _| PlantInputs::default(), |_| {});
        let o = plant.outputs();
        assert!(
            o.delta == 0.0 && o.r.abs() > 0.05,
            "delta {} r {}",
            o.delta,
            o.r
        );
    }
    let mut e_prev = kinetic_energy(&p, &plant.outputs(), model);
    let e0 = e_prev;
    let mut worst: f64 = f64::MIN;
    run(
        &mut plant,
        1000,
        |_, _| PlantInputs::default(),
        |o| {
            let e = kinetic_energy(&p, o, model);
            worst = worst.max(e - e_prev);
            e_prev = e;
        },
    );
    println!(
        "{model:?} (turn first: {turn_first}): E {e0:.1} J -> {e_prev:.1} J in 10 s, largest step change {worst:.3e} J"
    );
    assert!(worst < 0.0, "energy increased by {worst} J in one step");
    assert!(e_prev < e0);
}

#[test]
fn energy_decreases_straight() {
    check_monotonic(ModelKind::SingleTrack, false);
    check_monotonic(ModelKind::TwoTrack, false);
}

#[test]
fn energy_decreases_after_a_turn() {
    check_monotonic(ModelKind::SingleTrack, true);
    check_monotonic(ModelKind::TwoTrack, true);
}

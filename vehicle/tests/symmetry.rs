//! Issue 3 check 6: δ = 0 straight line keeps |Y| < 1 mm over 1 km; mirrored inputs give
//! mirrored responses (both models).

mod common;
use common::*;
use vehicle::{ModelKind, Plant, PlantInputs, PlantOutputs};

#[test]
fn straight_line_over_one_km_stays_on_the_line() {
    for model in [ModelKind::SingleTrack, ModelKind::TwoTrack] {
        let v = 30.0;
        let p = params(model, v);
        let mut plant = Plant::new(&p).unwrap();
        let mut hold = SpeedHold::new(v);
        let mut y_max: f64 = 0.0;
        while plant.outputs().x < 1000.0 {
            let o = plant.outputs();
            let u = PlantInputs {
                fx_cmd: hold.fx(&p, &o),
                ..PlantInputs::default()
            };
            plant.step(&u, H).unwrap();
            y_max = y_max.max(plant.outputs().y.abs());
        }
        println!("{model:?}: max |Y| over 1 km at 30 m/s = {y_max:.3e} m");
        assert!(y_max < 1e-3);
    }
}

fn sine_steer(model: ModelKind, sign: f64) -> Vec<PlantOutputs> {
    let v = 25.0;
    let p = params(model, v);
    let mut plant = Plant::new(&p).unwrap();
    let mut hold = SpeedHold::new(v);
    let mut out = vec![];
    run(
        &mut plant,
        400,
        |t, o| PlantInputs {
            delta_cmd: sign * 0.05 * (2.0 * std::f64::consts::PI * 0.5 * t).sin(),
            fx_cmd: hold.fx(&p, o) - 800.0 * (t - 2.0).max(0.0),
            mu: 1.0,
            grade: 0.0,
        },
        |o| out.push(*o),
    );
    out
}

#[test]
fn mirrored_inputs_give_mirrored_responses() {
    for model in [ModelKind::SingleTrack, ModelKind::TwoTrack] {
        let a = sine_steer(model, 1.0);
        let b = sine_steer(model, -1.0);
        let mut err: f64 = 0.0;
        let mut scale: f64 = 0.0;
        for (p, m) in a.iter().zip(&b) {
            for (x, y) in [
                (p.y, m.y),
                (p.psi, m.psi),
                (p.vy, m.vy),
                (p.r, m.r),
                (p.ay, m.ay),
            ] {
                err = err.max((x + y).abs());
                scale = scale.max(x.abs());
            }
            err = err.max((p.x - m.x).abs()).max((p.vx - m.vx).abs());
            for i in 0..4 {
                let j = i ^ 1; // fl <-> fr, rl <-> rr
                err = err.max((p.fz[i] - m.fz[j]).abs() / 1e4);
                err = err.max((p.alpha[i] + m.alpha[j]).abs());
            }
        }
        println!("{model:?}: largest mirror error {err:.3e} (signal scale {scale:.3})");
        assert!(err < 1e-9 * scale.max(1.0));
    }
}

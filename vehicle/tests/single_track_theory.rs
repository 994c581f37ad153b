//! Issue 2 checks of the single-track model (`model = 1`, paper eq. 1–4):
//! - steady-state yaw-rate gain r/δ = vx/(L + K vx²) (paper eq. 6, errata 1) at several speeds;
//! - straight-line force balance m v̇x = Fx − f_roll m g cos θ − ½ρ CdA vx² − m g sin θ;
//! - (energy with zero input: see `energy.rs`).

mod common;
use common::*;
use vehicle::{G, ModelKind, Plant, PlantInputs};

#[test]
fn steady_state_yaw_rate_gain_matches_eq_6() {
    let p = params(ModelKind::SingleTrack, 0.0);
    let k = understeer_gradient(&p, p.cf, p.cr);
    let l = p.lf + p.lr;
    let delta = 0.01;
    for v in [5.0, 10.0, 20.0, 30.0] {
        let pv = params(ModelKind::SingleTrack, v);
        let mut plant = Plant::new(&pv).unwrap();
        let mut hold = SpeedHold::new(v);
        let (mut r, mut vx) = (vec![], vec![]);
        run(
            &mut plant,
            500,
            |_, o| PlantInputs {
                delta_cmd: delta,
                fx_cmd: hold.fx(&pv, o),
                mu: 1.0,
                grade: 0.0,
            },
            |o| {
                if o.time > 4.5 {
                    r.push(o.r);
                    vx.push(o.vx);
                }
            },
        );
        let (r, vx) = (mean(&r), mean(&vx));
        let gain = r / delta;
        let theory = vx / (l + k * vx * vx);
        println!(
            "vx = {vx:.3} m/s: r/delta = {gain:.5} 1/s, eq. 6 {theory:.5} 1/s ({:+.3} %)",
            100.0 * (gain / theory - 1.0)
        );
        assert!((gain / theory - 1.0).abs() < 0.002);
    }
}

#[test]
fn straight_line_force_balance() {
    for grade in [0.0f64, 0.05, -0.05] {
        let p = params(ModelKind::SingleTrack, 20.0);
        let mut plant = Plant::new(&p).unwrap();
        let fx = 3000.0;
        let u = PlantInputs {
            fx_cmd: fx,
            grade,
            ..PlantInputs::default()
        };
        // Let the force actuator settle (dead time 0.05 s, lag 0.1 s), then compare.
        run(&mut plant, 200, |_, _| u, |_| {});
        plant.step(&u, H).unwrap();
        let o = plant.outputs();
        let f_act = o.fx_actual;
        let theory = (f_act
            - p.f_roll * p.m * G * grade.cos() * (o.vx / p.v_roll).tanh()
            - 0.5 * p.rho_air * p.cd_a * o.vx * o.vx
            - p.m * G * grade.sin())
            / p.m;
        println!(
            "grade {grade:+.2}: F_act = {f_act:.3} N (cmd {fx}), ax = {:.6} m/s^2, balance {theory:.6}",
            o.ax
        );
        assert!((f_act / fx - 1.0).abs() < 1e-6, "actuator settled");
        assert!((o.ax - theory).abs() < 1e-9);
    }
}

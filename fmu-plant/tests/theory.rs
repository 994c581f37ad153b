//! VehiclePlant through its C ABI, checked against single-track theory (paper eq. 1-6).

use fmi2::testing::Fmu;
use fmu_plant::PlantModel;

/// VehiclePlant driven through its exported C functions.
type Plant = Fmu<PlantModel>;

/// An instance with logging off (errors are logged regardless).
fn plant() -> Plant {
    Plant::with("plant", false, None)
}

const G: f64 = 9.80665;

/// Model 1 without resistances (eq. 1 literally).
fn single_track() -> Plant {
    let p = plant();
    p.set_integer("model", 1);
    p.set_real("f_roll", 0.0);
    p.set_real("CdA", 0.0);
    p
}

#[test]
fn steady_state_yaw_rate_gain_matches_eq6() {
    let p = single_track();
    let (m, lf, lr, cf, cr) = (1412.0, 1.06, 1.85, 160_000.0, 103_500.0);
    p.set_real("vx0", 20.0);
    assert_eq!(p.try_init(), 0);
    let delta = 0.01;
    // Speed held by a proportional force loop; the steady state is read at the measured vx.
    p.run(0.0, 0.01, 1500, |p, _| {
        p.set_real("delta_cmd", delta);
        p.set_real(
            "Fx_cmd",
            20_000.0 * (20.0 - p.real("vx")) + m * p.real("r") * -p.real("vy"),
        );
    });
    let (vx, r, d) = (p.real("vx"), p.real("r"), p.real("delta"));
    let l = lf + lr;
    let g_us = m * (cr * lr - cf * lf) / (cf * cr * l); // eq. 6 (errata 1)
    let expected = vx / (l + g_us * vx * vx);
    assert!((d - delta).abs() < 1e-9, "actuator settled: {d}");
    let gain = r / d;
    assert!(
        (gain / expected - 1.0).abs() < 2e-3,
        "r/delta {gain} vs eq. 6 {expected} at vx {vx}"
    );
}

#[test]
fn straight_line_force_balance() {
    // Drive force equal to the grade resistance keeps vx constant (eq. 1 with grade).
    let p = single_track();
    let m = 1412.0;
    let grade: f64 = 0.05;
    p.set_real("vx0", 15.0);
    p.set_real("fx_delay", 0.0);
    p.set_real("fx_tau", 0.0);
    // Inputs set before initialization are the actuator's history (no start-up transient).
    p.set_real("grade", grade);
    p.set_real("Fx_cmd", m * G * grade.sin());
    assert_eq!(p.try_init(), 0);
    p.run(0.0, 0.01, 500, |p, _| {
        p.set_real("grade", grade);
        p.set_real("Fx_cmd", m * G * grade.sin());
    });
    assert!((p.real("vx") - 15.0).abs() < 1e-6, "vx {}", p.real("vx"));
    assert!(p.real("ax").abs() < 1e-6, "ax {}", p.real("ax"));
    // A net force F accelerates at F/m.
    p.run(5.0, 0.01, 100, |p, _| {
        p.set_real("grade", 0.0);
        p.set_real("Fx_cmd", 2824.0);
    });
    assert!((p.real("ax") - 2.0).abs() < 1e-6, "ax {}", p.real("ax"));
    assert!((p.real("vx") - 17.0).abs() < 1e-6, "vx {}", p.real("vx"));
    assert!(p.real("Y").abs() < 1e-12 && p.real("psi").abs() < 1e-12);
}

#[test]
fn kinetic_energy_is_conserved_without_input_and_decreases_with_resistances() {
    let m = 1412.0;
    let iz = 1964.0;
    let energy = |p: &Plant| {
        0.5 * m * (p.real("vx").powi(2) + p.real("vy").powi(2)) + 0.5 * iz * p.real("r").powi(2)
    };
    // A transient first (steer, then release), then free motion without input.
    let p = single_track();
    assert_eq!(p.try_init(), 0);
    p.run(0.0, 0.01, 100, |p, _| {
        p.set_real("delta_cmd", 0.02);
    });
    let e0 = energy(&p);
    let mut prev = e0;
    p.run(1.0, 0.01, 300, |p, _| {
        p.set_real("delta_cmd", 0.02);
        let e = energy(p);
        // With steering held, the lateral tyre forces dissipate energy: never increases.
        assert!(e <= prev * (1.0 + 1e-12), "energy rose from {prev} to {e}");
        prev = e;
    });
    // Straight running, no force, no resistances: energy constant.
    let q = single_track();
    assert_eq!(q.try_init(), 0);
    let e0 = energy(&q);
    q.run(0.0, 0.01, 500, |_, _| {});
    assert!((energy(&q) / e0 - 1.0).abs() < 1e-12);
    // With the default rolling resistance and drag the energy decreases strictly.
    let d = plant();
    d.set_integer("model", 1);
    assert_eq!(d.try_init(), 0);
    let mut prev = energy(&d);
    d.run(0.0, 0.01, 200, |p, _| {
        let e = energy(p);
        assert!(e <= prev, "energy rose");
        prev = e;
    });
    assert!(energy(&d) < 0.99 * e0);
}

#[test]
fn two_track_default_runs_straight_and_rolls_down() {
    let p = plant();
    assert_eq!(p.try_init(), 0);
    let v0 = p.real("vx");
    p.run(0.0, 0.01, 300, |_, _| {});
    // Coasting: speed falls, no lateral drift on a straight with zero steering.
    assert!(p.real("vx") < v0 && p.real("vx") > v0 - 3.0);
    assert!(p.real("Y").abs() < 1e-6, "Y {}", p.real("Y"));
    let fz: f64 = ["Fz_fl", "Fz_fr", "Fz_rl", "Fz_rr"]
        .iter()
        .map(|n| p.real(n))
        .sum();
    assert!((fz / (1412.0 * G) - 1.0).abs() < 0.01, "sum Fz {fz}");
}

//! Robustness: 60 s of harsh, deterministic pseudo-random inputs (full steering, wheel-spinning
//! drive, locking brakes, μ from 0.1 to 1.2, grades up to ±0.3 rad, standstill and reversing)
//! never produce a refused step or a non-finite output, for both models.

use vehicle::{ModelKind, Plant, PlantInputs, PlantParams};

/// Deterministic linear congruential generator in [0, 1).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn harsh_random_inputs_stay_finite() {
    for model in [ModelKind::SingleTrack, ModelKind::TwoTrack] {
        let p = PlantParams {
            model,
            vx0: 15.0,
            ..PlantParams::default()
        };
        let mut plant = Plant::new(&p).unwrap();
        let mut rng = Lcg(42);
        let mut u = PlantInputs::default();
        let (mut vmin, mut vmax, mut rmax): (f64, f64, f64) = (0.0, 0.0, 0.0);
        for k in 0..6000 {
            // New inputs every 0.5 s.
            if k % 50 == 0 {
                u = PlantInputs {
                    delta_cmd: (rng.next() - 0.5) * 1.2,
                    fx_cmd: (rng.next() - 0.55) * 40_000.0,
                    mu: 0.1 + 1.1 * rng.next(),
                    grade: (rng.next() - 0.5) * 0.6,
                };
            }
            plant
                .step(&u, 0.01)
                .unwrap_or_else(|e| panic!("{model:?} at step {k}: {e}"));
            let o = plant.outputs();
            let all = [
                o.x, o.y, o.psi, o.vx, o.vy, o.r, o.ax, o.ay, o.delta, o.beta,
            ]
            .into_iter()
            .chain(o.fz)
            .chain(o.kappa)
            .chain(o.alpha)
            .chain(o.util)
            .chain(o.omega)
            .chain([o.fx_actual, o.util_max]);
            for v in all {
                assert!(v.is_finite(), "{model:?} at step {k}: {o:?}");
            }
            vmin = vmin.min(o.vx);
            vmax = vmax.max(o.vx);
            rmax = rmax.max(o.r.abs());
        }
        println!("{model:?}: vx in [{vmin:.2}, {vmax:.2}] m/s, max |r| {rmax:.3} rad/s");
    }
}

#[test]
fn single_track_brake_stops_without_reversing() {
    let p = PlantParams {
        model: ModelKind::SingleTrack,
        vx0: 10.0,
        ..PlantParams::default()
    };
    let mut plant = Plant::new(&p).unwrap();
    let u = PlantInputs {
        fx_cmd: -8000.0,
        ..PlantInputs::default()
    };
    let mut vmin: f64 = f64::MAX;
    for _ in 0..500 {
        plant.step(&u, 0.01).unwrap();
        vmin = vmin.min(plant.outputs().vx);
    }
    let v_end = plant.outputs().vx;
    println!("single-track brake from 10 m/s: min vx {vmin:.2e} m/s, vx(5 s) {v_end:.2e} m/s");
    assert!(vmin > -1e-3 && v_end.abs() < 1e-3);
}

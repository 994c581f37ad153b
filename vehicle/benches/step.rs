//! One 10 ms communication step (10 RK4 substeps of 1 ms) of each model.
// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, black_box, criterion_group, criterion_main};
use vehicle::{ModelKind, Plant, PlantInputs, PlantParams};

fn bench_step(c: &mut Criterion) {
    for (name, model) in [
        ("single_track_10ms", ModelKind::SingleTrack),
        ("two_track_10ms", ModelKind::TwoTrack),
    ] {
        let p = PlantParams {
            model,
            ..PlantParams::default()
        };
        let mut plant = Plant::new(&p).expect("default parameters are valid");
        let u = PlantInputs {
            delta_cmd: 0.02,
            fx_cmd: 400.0,
            mu: 1.0,
            grade: 0.0,
        };
        // Warm up into a steady turn so the tyres are loaded and slipping.
        for _ in 0..300 {
            plant.step(&u, 0.01).expect("step");
        }
        c.bench_function(name, |b| {
            b.iter(|| {
                plant.step(black_box(&u), black_box(0.01)).expect("step");
                black_box(plant.outputs().r)
            })
        });
    }
}

criterion_group!(benches, bench_step);
criterion_main!(benches);

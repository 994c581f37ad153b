//! One 10 ms communication step (10 substeps of 1 ms, the default explicit midpoint rule) of
//! each model, and of model 2 with classical RK4 substeps (`integrator` = 1).
//!
//! Criterion reports wall-clock time, which on a shared machine includes time the thread
//! waited for a core. After the criterion run the bench also prints the thread's CPU time per
//! step (`clock_gettime(CLOCK_THREAD_CPUTIME_ID)`, Linux), which excludes that waiting.
// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, black_box, criterion_group};
use vehicle::{Integrator, ModelKind};

#[path = "support/mod.rs"]
mod support;
use support::{inputs, thread_cpu_ns, warm_plant_with};

const MODELS: [(&str, ModelKind, Integrator); 3] = [
    (
        "single_track_10ms",
        ModelKind::SingleTrack,
        Integrator::Midpoint,
    ),
    ("two_track_10ms", ModelKind::TwoTrack, Integrator::Midpoint),
    ("two_track_10ms_rk4", ModelKind::TwoTrack, Integrator::Rk4),
];

fn bench_step(c: &mut Criterion) {
    for (name, model, integrator) in MODELS {
        let mut plant = warm_plant_with(model, integrator);
        let u = inputs();
        c.bench_function(name, |b| {
            b.iter(|| {
                plant.step(black_box(&u), black_box(0.01)).expect("step");
                black_box(plant.outputs().r)
            })
        });
    }
}

criterion_group!(benches, bench_step);

fn cpu_time_table() {
    let n = 20_000;
    println!(
        "\nCPU time per 10 ms step (thread CPU time / {n} steps, 1 ms substeps, midpoint (the default); _rk4: RK4):"
    );
    for (name, model, integrator) in MODELS {
        let mut plant = warm_plant_with(model, integrator);
        let u = inputs();
        let (Some(t0), w0) = (thread_cpu_ns(), std::time::Instant::now()) else {
            println!("  {name}: thread CPU time not available on this system");
            continue;
        };
        for _ in 0..n {
            plant.step(black_box(&u), black_box(0.01)).expect("step");
            black_box(plant.outputs().r);
        }
        let cpu = (thread_cpu_ns().unwrap() - t0) as f64 / n as f64 / 1000.0;
        let wall = w0.elapsed().as_secs_f64() / n as f64 * 1e6;
        println!("  {name:18} cpu {cpu:7.2} us   wall {wall:7.2} us");
    }
}

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    cpu_time_table();
}

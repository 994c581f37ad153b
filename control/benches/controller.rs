//! Controller doStep time (target ≤ 2 µs, issue 4): one `PathController::step` on the `dlc` path
//! with a vehicle moving along it, for each controller kind. Controllers 1 and 2 use fixed test
//! gains (the synthesis is benchmarked in `synthesis.rs`; gains do not change the step's cost).

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use std::hint::black_box;
use std::time::{Duration, Instant};

use control::gains::ScheduledGains;
use control::path::dlc;
use control::{ControllerParams, Measurement, PathController};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let gains = ScheduledGains {
        vx_min: 5.0,
        vx_max: 30.0,
        k: [[-0.05, -0.6, -0.01, -0.05]; 4],
    };
    for kind in 1..=4 {
        let p = ControllerParams {
            controller: kind,
            ..ControllerParams::default()
        };
        let mut ctrl = PathController::new(p, dlc(), Some(gains)).unwrap();
        let path = ctrl.path().clone();
        // Positions along the path with a small offset, cycled through.
        let meas: Vec<Measurement> = (0..1000)
            .map(|i| {
                let s = 50.0 + 0.25 * i as f64;
                let (x, y) = path.point_at(s);
                Measurement {
                    x,
                    y: y + 0.1,
                    psi: path.heading_at(s) + 0.01,
                    vx: 24.8,
                    vy: 0.1,
                    r: 0.05,
                }
            })
            .collect();
        // Time only the steps: the reset at the end of each pass along the path (and the first
        // step's global projection and speed-profile forward pass) are outside the timing.
        c.bench_function(&format!("controller_{kind}_step"), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                let mut done = 0;
                while done < iters {
                    ctrl.reset();
                    ctrl.step(&meas[0], 0.01).unwrap();
                    let n = (iters - done).min(meas.len() as u64 - 1) as usize;
                    let t0 = Instant::now();
                    for m in &meas[1..=n] {
                        black_box(ctrl.step(black_box(m), 0.01).unwrap());
                    }
                    total += t0.elapsed();
                    done += n as u64;
                }
                total
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);

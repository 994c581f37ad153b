//! Controller doStep time (target ≤ 2 µs, issue 4): one `PathController::step` on the `dlc` path
//! with a vehicle moving along it, for each controller kind. Controllers 1 and 2 use fixed test
//! gains (the synthesis is benchmarked in `synthesis.rs`; gains do not change the step's cost).

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};

#[path = "../tests/support/mod.rs"]
mod support;

fn bench(c: &mut Criterion) {
    for kind in 1..=4 {
        let (mut ctrl, meas) = support::dlc_setup(kind, 1000);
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

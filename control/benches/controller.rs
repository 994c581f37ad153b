//! Controller doStep time (target ≤ 2 µs for controllers 1–4, issue 4; ≤ 200 µs for the MPC of
//! controller 5, issue 10): one `PathController::step` on the `dlc` path with a vehicle moving
//! along it, for each controller kind (controller 5 with its default blocked QP and clarabel), and
//! controller 5 with its QP in the sparse form and with the native QP solver
//! (`mpc_qp_solver` = 2) too.
//! Controllers 1 and 2 use fixed test gains (the synthesis is benchmarked in `synthesis.rs`; gains
//! do not change the step's cost). After criterion's figures, a table of controller 5's single
//! steps timed one by one (min, median, p99, max over 20 passes along the path; blocked, full
//! condensed and sparse QP with clarabel, blocked and full condensed with the native solver): the QP's
//! iteration count varies from sample to sample, so its distribution matters.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use std::hint::black_box;
use std::time::{Duration, Instant};

use control::lateral::LateralLaw;
use control::lateral::mpc::{MpcLaw, QpForm, QpSolver};
use control::{ControllerParams, Measurement, PathController};
use criterion::{Criterion, criterion_group, criterion_main};

#[path = "../tests/support/mod.rs"]
mod support;

/// Controller 5 with its QP posed in `form` and solved by `solver`, and the measurements of
/// [`support::dlc_setup`].
fn mpc_setup(form: QpForm, solver: QpSolver) -> (PathController, Vec<Measurement>) {
    let (ctrl, meas) = support::dlc_setup(5, 1000);
    let p = ControllerParams {
        controller: 5,
        mpc_qp_solver: solver.into(),
        ..ControllerParams::default()
    };
    let law = MpcLaw::design(&p, form).unwrap();
    let ctrl = PathController::new(p, ctrl.path().clone(), LateralLaw::Mpc(Box::new(law))).unwrap();
    (ctrl, meas)
}

/// Each step of 20 passes timed alone: (min, median, p99, max) \[µs\].
fn single_steps(ctrl: &mut PathController, meas: &[Measurement]) -> [f64; 4] {
    let mut t = Vec::with_capacity(20 * meas.len());
    for _ in 0..20 {
        ctrl.reset();
        ctrl.step(&meas[0], 0.01).unwrap();
        for m in &meas[1..] {
            let t0 = Instant::now();
            black_box(ctrl.step(black_box(m), 0.01).unwrap());
            t.push(t0.elapsed().as_secs_f64() * 1e6);
        }
    }
    t.sort_by(f64::total_cmp);
    let q = |f: f64| t[((t.len() - 1) as f64 * f).round() as usize];
    [t[0], q(0.5), q(0.99), t[t.len() - 1]]
}

fn bench(c: &mut Criterion) {
    let setups: Vec<(String, (PathController, Vec<Measurement>))> = (1..=5)
        .map(|kind| {
            (
                format!("controller_{kind}_step"),
                support::dlc_setup(kind, 1000),
            )
        })
        .chain([
            (
                "controller_5_sparse_step".to_string(),
                mpc_setup(QpForm::Sparse, QpSolver::Clarabel),
            ),
            (
                "controller_5_native_step".to_string(),
                mpc_setup(QpForm::Blocked, QpSolver::Native),
            ),
        ])
        .collect();
    for (name, (mut ctrl, meas)) in setups {
        // Time only the steps: the reset at the end of each pass along the path (and the first
        // step's global projection and speed-profile forward pass) are outside the timing.
        c.bench_function(&name, |b| {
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

fn table(_: &mut Criterion) {
    println!(
        "controller 5, single steps [µs]:  form      solver       min   median    p99      max"
    );
    for (form, solver) in [
        (QpForm::Blocked, QpSolver::Clarabel),
        (QpForm::Condensed, QpSolver::Clarabel),
        (QpForm::Sparse, QpSolver::Clarabel),
        (QpForm::Blocked, QpSolver::Native),
        (QpForm::Condensed, QpSolver::Native),
    ] {
        let (mut ctrl, meas) = mpc_setup(form, solver);
        let [lo, med, p99, hi] = single_steps(&mut ctrl, &meas);
        println!(
            "                                  {form:<9?} {solver:<9?} {lo:7.1} {med:7.1} {p99:7.1} {hi:8.1}"
        );
    }
}

criterion_group!(benches, bench, table);
criterion_main!(benches);

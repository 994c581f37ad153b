//! Instance life cycle through the exported C ABI: the reset loop of parameter sweeps, panics
//! turned into fmi2Fatal, freeing in every state, many instances in one process, and instances
//! stepped concurrently on threads giving bit-identical results to sequential runs.

mod common;

use common::*;
use fmi2::CoSimModel;
use fmi2::fmu_state::{Clock, Snapshot};
use fmi2::{MachineState, Values};
use std::ptr::null_mut;

/// The snapshot of a just-instantiated (or reset) instance.
fn start_snapshot() -> Snapshot {
    let iface = Demo::interface();
    Snapshot {
        guid: iface.guid.clone(),
        machine: MachineState::Instantiated,
        clock: Clock::default(),
        values: Values::from_start(&iface.info),
        model: {
            let mut m = Vec::new();
            fmi2::fmu_state::f64s::write(&mut m, &[0.0]);
            m
        },
    }
}

/// One run of a parameter sweep: set parameters, initialize, step; returns x as bits.
fn sweep_run(f: &Fmu, x0: f64, k: f64, steps: usize) -> Vec<u64> {
    assert_eq!(f.set_reals(&[X0, K, U], &[x0, k, 0.75]), OK);
    f.init_with(0.0, Some(10.0));
    let mut out = Vec::with_capacity(steps);
    for n in 0..steps {
        assert_eq!(f.step(n as f64 * 0.01, 0.01), OK);
        out.push(f.real(X).to_bits());
    }
    out
}

#[test]
fn reset_loop_gives_identical_runs_and_start_values() {
    let f = Fmu::new("life");
    assert_eq!(f.snapshot().unwrap(), start_snapshot());
    let first = sweep_run(&f, 1.5, -2.0, 50);
    for i in 0..100 {
        assert_eq!(f.terminate(), OK, "run {i}");
        assert_eq!(f.reset(), OK, "run {i}");
        assert_eq!(
            f.snapshot().unwrap(),
            start_snapshot(),
            "run {i}: reset restores the start values"
        );
        assert_eq!(sweep_run(&f, 1.5, -2.0, 50), first, "run {i}");
    }
    // Reset also works from the middle of a run and from the error state.
    assert_eq!(f.reset(), OK);
    assert_eq!(f.snapshot().unwrap(), start_snapshot());
    assert_eq!(f.set_string(LABEL, ""), OK);
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter_init(), OK);
    assert_eq!(f.exit_init(), ERROR);
    assert_eq!(f.reset(), OK);
    assert_eq!(f.snapshot().unwrap(), start_snapshot());
    assert_eq!(sweep_run(&f, 1.5, -2.0, 50), first);
}

#[test]
fn different_parameters_after_reset_give_their_own_results() {
    let f = Fmu::new("life");
    let a = sweep_run(&f, 1.0, 2.0, 10);
    assert_eq!(f.reset(), OK);
    let b = sweep_run(&f, -1.0, 2.0, 10);
    assert_ne!(a, b);
    assert_eq!(f.reset(), OK);
    assert_eq!(sweep_run(&f, 1.0, 2.0, 10), a);
}

#[test]
fn panic_becomes_fatal_and_only_free_is_accepted() {
    for logging_on in [true, false] {
        let f = Fmu::with("life-panic", logging_on, None);
        assert_eq!(f.set_real(PANIC_AT, 0.25), OK);
        assert_eq!(f.set_real(U, 1.0), OK);
        f.init();
        for n in 0..5 {
            assert_eq!(f.step(f64::from(n) * 0.05, 0.05), OK);
        }
        f.clear_logs();
        assert_eq!(f.step(0.25, 0.05), FATAL, "the demo panics at t >= 0.25");
        let logs = f.logs();
        assert!(
            has(
                &logs,
                log::Level::Error,
                &[
                    "fmi2DoStep: internal error (panic)",
                    "deliberate test panic at t = 0.25"
                ]
            ),
            "fatal is always logged (logging {logging_on}): {logs:?}"
        );
        // Everything is refused now, naming the fatal state.
        let mut r = [0.0];
        let mut st: fmi2FMUstate = null_mut();
        let mut b = 0;
        // SAFETY: valid pointers.
        let statuses = unsafe {
            [
                fmi2GetReal(f.c(), &X, 1, r.as_mut_ptr()),
                fmi2SetReal(f.c(), &U, 1, &0.0),
                fmi2DoStep(f.c(), 0.25, 0.05, 1),
                fmi2Reset(f.c()),
                fmi2Terminate(f.c()),
                fmi2GetFMUstate(f.c(), &mut st),
                fmi2SetDebugLogging(f.c(), 1, 0, std::ptr::null()),
                fmi2GetBooleanStatus(f.c(), fmi2StatusKind_fmi2Terminated, &mut b),
            ]
        };
        assert_eq!(statuses, [ERROR; 8]);
        let errors = f.errors();
        assert_eq!(errors.len(), 8, "{errors:?}");
        assert!(
            errors.iter().all(|e| e.contains("in state fatal")),
            "{errors:?}"
        );
        assert!(st.is_null());
        f.free();
    }
}

#[test]
fn panic_in_the_first_step_and_in_a_fresh_instance_afterwards() {
    // A panic in one instance does not affect another one.
    let bad = Fmu::new("life-panic");
    let good = Fmu::new("life-good");
    assert_eq!(bad.set_real(PANIC_AT, 0.0), OK);
    bad.init();
    good.init();
    assert_eq!(bad.step(0.0, 0.1), FATAL);
    assert_eq!(good.step(0.0, 0.1), OK);
    assert_eq!(good.real(X), 0.0);
}

/// Drives an instance into a state.
type Drive = fn(&Fmu);

#[test]
fn free_in_every_state() {
    let states: [(&str, Drive); 7] = [
        ("instantiated", |_| {}),
        ("initializationMode", |f| {
            assert_eq!(f.setup(0.0, None), OK);
            assert_eq!(f.enter_init(), OK);
        }),
        ("stepComplete", |f| f.init()),
        ("stepFailed", |f| {
            f.init();
            assert_eq!(f.set_real(U, 1e9), OK);
            assert_eq!(f.step(0.0, 1.0), DISCARD);
        }),
        ("terminated", |f| {
            f.init();
            assert_eq!(f.terminate(), OK);
        }),
        ("error", |f| {
            assert_eq!(f.set_string(LABEL, ""), OK);
            assert_eq!(f.enter_init(), OK);
            assert_eq!(f.exit_init(), ERROR);
        }),
        ("fatal", |f| {
            assert_eq!(f.set_real(PANIC_AT, 0.0), OK);
            f.init();
            assert_eq!(f.step(0.0, 0.1), FATAL);
        }),
    ];
    for (name, drive) in states {
        let f = Fmu::new(&format!("life-free-{name}"));
        drive(&f);
        f.free();
    }
    // Freeing NULL is a no-op.
    // SAFETY: NULL is explicitly allowed.
    unsafe { fmi2FreeInstance(null_mut()) };
}

#[test]
fn many_instances_in_one_process() {
    let fmus: Vec<Fmu> = (0..200)
        .map(|_| Fmu::with("life-many", false, None))
        .collect();
    for (i, f) in fmus.iter().enumerate() {
        assert_eq!(f.set_reals(&[X0, U], &[i as f64 * 0.1, 1.0]), OK);
        f.init();
    }
    // Interleaved stepping: each instance only sees its own values.
    for n in 0..20 {
        for (i, f) in fmus.iter().enumerate() {
            assert_eq!(f.set_real(K, (i % 7) as f64 - 3.0), OK);
            assert_eq!(f.step(f64::from(n) * 0.05, 0.05), OK);
        }
    }
    for (i, f) in fmus.iter().enumerate() {
        let expected = {
            let mut x = i as f64 * 0.1;
            for _ in 0..20 {
                x += 0.05 * ((i % 7) as f64 - 3.0) * 1.0;
            }
            x
        };
        assert_eq!(f.real(X).to_bits(), expected.to_bits(), "instance {i}");
    }
}

/// The trajectory of one instance with parameters depending on `seed` (x as bits each step).
fn trajectory(f: &Fmu, seed: usize, steps: usize) -> Vec<u64> {
    let k = (seed % 19) as f64 * 0.5 - 4.5;
    assert_eq!(f.set_reals(&[X0, K], &[seed as f64 * 0.37 - 20.0, k]), OK);
    f.init_with(0.0, None);
    let mut out = Vec::with_capacity(steps);
    for n in 0..steps {
        // A varying input, so that every step matters.
        assert_eq!(
            f.set_real(U, ((n * (seed + 1)) % 11) as f64 * 0.1 - 0.5),
            OK
        );
        assert_eq!(f.step(n as f64 * 1e-3, 1e-3), OK);
        out.push(f.real(X).to_bits());
    }
    out
}

#[test]
fn concurrent_instances_match_sequential_runs_bit_for_bit() {
    const N: usize = 8;
    const STEPS: usize = 2_000;
    let sequential: Vec<Vec<u64>> = (0..N)
        .map(|i| {
            let f = Fmu::with("life-seq", false, None);
            trajectory(&f, i, STEPS)
        })
        .collect();
    // Instances created on the main thread, moved to one thread each (a component pointer
    // wrapped in `Fmu`, which is Send), stepped concurrently, and freed on their thread.
    let fmus: Vec<Fmu> = (0..N).map(|_| Fmu::with("life-par", false, None)).collect();
    let barrier = std::sync::Arc::new(std::sync::Barrier::new(N));
    let handles: Vec<_> = fmus
        .into_iter()
        .enumerate()
        .map(|(i, f)| {
            let barrier = barrier.clone();
            std::thread::spawn(move || {
                barrier.wait();
                let t = trajectory(&f, i, STEPS);
                f.free();
                t
            })
        })
        .collect();
    let concurrent: Vec<Vec<u64>> = handles
        .into_iter()
        .map(|h| h.join().expect("thread"))
        .collect();
    for i in 0..N {
        assert_eq!(concurrent[i], sequential[i], "instance {i}");
    }
    assert_ne!(
        sequential[0], sequential[1],
        "the runs differ from each other"
    );
}

#[test]
fn instances_created_and_freed_on_other_threads() {
    let handles: Vec<_> = (0..4)
        .map(|i| {
            std::thread::spawn(move || {
                let mut last = Vec::new();
                for _ in 0..25 {
                    let f = Fmu::with("life-thread", false, None);
                    last = trajectory(&f, i, 20);
                }
                last
            })
        })
        .collect();
    for (i, h) in handles.into_iter().enumerate() {
        let f = Fmu::with("life-thread-check", false, None);
        assert_eq!(h.join().expect("thread"), trajectory(&f, i, 20));
    }
}

//! Regression of both models against stored trajectories.
//!
//! `reference/manoeuvre.csv` holds every output at every 20th step (0.2 s) of the open-loop
//! manoeuvre in `reference/manoeuvre.rs` (sine steer, double-lane-change-like steer with
//! throttle, a friction drop with locking brakes, full throttle, grade, stop to standstill),
//! written with round-trip precision by the plant as of commit e6a3a87, before the two-track
//! evaluation was restructured for speed, with classical RK4 substeps (`integrator` = 1, the
//! default then). It is checked with `integrator` = 1 set explicitly: the regression of the RK4
//! path. Rewrites that only reorder independent work or hoist constants reproduce it bit for bit
//! on the same platform.
//!
//! `reference/manoeuvre_midpoint.csv` is the same manoeuvre with the default parameters, i.e.
//! explicit midpoint substeps (`integrator` = 2, the default since issue 12), written by
//! [`write_midpoint_reference`] (ignored; `cargo test -p vehicle --release --test
//! reference_trajectory -- --ignored write_midpoint_reference`) in the format of the first
//! file. Rewrite it only after an intended change of the model or of the midpoint path, and
//! review the diff; its difference from the RK4 file is the integration error measured in
//! `tests/integration_error.rs`.
//!
//! Tolerance: each output may differ by 1e-10 times the largest magnitude of that output in
//! the reference run. Changing the rounding of a single operation of the equations (e.g.
//! dividing by the mass through a precomputed reciprocal) moves the trajectory by ≈ 5e-14 on
//! that scale, so the margin covers another libm's last-bit differences; any change of an
//! equation, a coefficient or the integration moves it by many orders of magnitude more.

#[path = "reference/manoeuvre.rs"]
mod manoeuvre;

use vehicle::{Integrator, ModelKind, PlantParams};

/// The RK4 (`integrator` = 1) reference.
const REFERENCE: &str = include_str!("reference/manoeuvre.csv");
/// The default's (explicit midpoint, `integrator` = 2) reference.
const REFERENCE_MIDPOINT: &str = include_str!("reference/manoeuvre_midpoint.csv");
/// Path of [`REFERENCE_MIDPOINT`], for [`write_midpoint_reference`].
const REFERENCE_MIDPOINT_PATH: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/reference/manoeuvre_midpoint.csv"
);
/// Sampling of the stored rows [steps].
const EVERY: usize = 20;
/// Allowed difference relative to each output's largest reference magnitude.
const RTOL: f64 = 1e-10;

/// Parameters of a reference run: the defaults with `model` and `integrator`.
fn params(model: ModelKind, integrator: Integrator) -> PlantParams {
    PlantParams {
        model,
        integrator,
        ..PlantParams::default()
    }
}

/// Runs the manoeuvre with `p` and checks it against the rows of model `id` in `reference`.
fn check(reference: &str, p: &PlantParams, id: &str) {
    let mut lines = reference.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let cols = manoeuvre::columns();
    assert_eq!(
        header[2..],
        cols.iter().map(String::as_str).collect::<Vec<_>>()[..]
    );
    let rows: Vec<(usize, Vec<f64>)> = lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|f| f[0] == id)
        .map(|f| {
            let step = f[1].parse().expect("step");
            let v = f[2..].iter().map(|s| s.parse().expect("number")).collect();
            (step, v)
        })
        .collect();
    assert_eq!(rows.len(), manoeuvre::STEPS / EVERY);
    let scale: Vec<f64> = (0..cols.len())
        .map(|j| rows.iter().map(|(_, v)| v[j].abs()).fold(0.0, f64::max))
        .collect();
    let mut next = rows.iter();
    let mut worst = (0.0, "", 0);
    manoeuvre::run_with(p, |k, o| {
        if k % EVERY != 0 {
            return;
        }
        let (step, want) = next.next().expect("reference row");
        assert_eq!(*step, k);
        for (j, (got, want)) in manoeuvre::row(o).iter().zip(want).enumerate() {
            let d = (got - want).abs();
            assert!(
                d <= RTOL * scale[j],
                "model {id}, step {k}, {}: {got} vs reference {want}",
                cols[j]
            );
            if scale[j] > 0.0 && d / scale[j] > worst.0 {
                worst = (d / scale[j], cols[j].as_str(), k);
            }
        }
    });
    assert!(next.next().is_none());
    println!(
        "model {id}, {:?}: largest relative difference {:e} ({} at step {})",
        p.integrator, worst.0, worst.1, worst.2
    );
}

#[test]
fn single_track_with_rk4_matches_the_rk4_reference() {
    check(
        REFERENCE,
        &params(ModelKind::SingleTrack, Integrator::Rk4),
        "1",
    );
}

#[test]
fn two_track_with_rk4_matches_the_rk4_reference() {
    check(
        REFERENCE,
        &params(ModelKind::TwoTrack, Integrator::Rk4),
        "2",
    );
}

#[test]
fn the_default_integrator_is_the_midpoint_rule() {
    assert_eq!(PlantParams::default().integrator, Integrator::Midpoint);
    assert_eq!(Integrator::try_from(1), Ok(Integrator::Rk4));
}

#[test]
fn single_track_with_the_defaults_matches_the_midpoint_reference() {
    let p = PlantParams {
        model: ModelKind::SingleTrack,
        ..PlantParams::default()
    };
    check(REFERENCE_MIDPOINT, &p, "1");
}

#[test]
fn two_track_with_the_defaults_matches_the_midpoint_reference() {
    let p = PlantParams {
        model: ModelKind::TwoTrack,
        ..PlantParams::default()
    };
    check(REFERENCE_MIDPOINT, &p, "2");
}

/// The rows of both models with `integrator`, in the stored files' format (`{:?}`: shortest
/// round-trip decimal).
fn reference_text(integrator: Integrator) -> String {
    let mut out = format!("model,step,{}\n", manoeuvre::columns().join(","));
    for (model, id) in [(ModelKind::SingleTrack, "1"), (ModelKind::TwoTrack, "2")] {
        manoeuvre::run_with(&params(model, integrator), |k, o| {
            if k % EVERY == 0 {
                let values: Vec<String> =
                    manoeuvre::row(o).iter().map(|v| format!("{v:?}")).collect();
                out.push_str(&format!("{id},{k},{}\n", values.join(",")));
            }
        });
    }
    out
}

/// Rewrites `reference/manoeuvre_midpoint.csv` (run explicitly, then review the diff).
#[test]
#[ignore = "writes the stored midpoint reference; run explicitly after an intended change"]
fn write_midpoint_reference() {
    std::fs::write(
        REFERENCE_MIDPOINT_PATH,
        reference_text(Integrator::Midpoint),
    )
    .expect("write the midpoint reference");
    println!("wrote {REFERENCE_MIDPOINT_PATH}");
}

/// The writer's format is the stored RK4 file's: model 1, whose arithmetic has not changed
/// since that file was written, comes out byte for byte.
#[test]
fn the_writer_reproduces_the_stored_rk4_rows_of_model_1() {
    let text = reference_text(Integrator::Rk4);
    let model_1 = |t: &str| -> Vec<String> {
        t.lines()
            .filter(|l| l.starts_with("model,") || l.starts_with("1,"))
            .map(str::to_string)
            .collect()
    };
    assert_eq!(model_1(&text), model_1(REFERENCE));
}

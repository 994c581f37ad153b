//! Regression of both models against a stored trajectory.
//!
//! `reference/manoeuvre.csv` holds every output at every 20th step (0.2 s) of the open-loop
//! manoeuvre in `reference/manoeuvre.rs` (sine steer, double-lane-change-like steer with
//! throttle, a friction drop with locking brakes, full throttle, grade, stop to standstill),
//! written with round-trip precision by the plant as of commit e6a3a87, before the two-track
//! evaluation was restructured for speed. Rewrites that only reorder independent work or hoist
//! constants reproduce it bit for bit on the same platform.
//!
//! Tolerance: each output may differ by 1e-10 times the largest magnitude of that output in
//! the reference run. Changing the rounding of a single operation of the equations (e.g.
//! dividing by the mass through a precomputed reciprocal) moves the trajectory by ≈ 5e-14 on
//! that scale, so the margin covers another libm's last-bit differences; any change of an
//! equation, a coefficient or the integration moves it by many orders of magnitude more.

#[path = "reference/manoeuvre.rs"]
mod manoeuvre;

use vehicle::ModelKind;

const REFERENCE: &str = include_str!("reference/manoeuvre.csv");
/// Sampling of the stored rows [steps].
const EVERY: usize = 20;
/// Allowed difference relative to each output's largest reference magnitude.
const RTOL: f64 = 1e-10;

fn check(model: ModelKind, id: &str) {
    let mut lines = REFERENCE.lines();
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
    manoeuvre::run(model, |k, o| {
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
        "model {id}: largest relative difference {:e} ({} at step {})",
        worst.0, worst.1, worst.2
    );
}

#[test]
fn single_track_matches_reference() {
    check(ModelKind::SingleTrack, "1");
}

#[test]
fn two_track_matches_reference() {
    check(ModelKind::TwoTrack, "2");
}

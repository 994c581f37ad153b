//! Geometry of the test-track paths (`iso3888_2`, `slalom`) against their layouts and closed
//! forms, and OpenDRIVE roads as paths (the shipped road, bad road and lane ids).

use super::manoeuvres::*;
use super::*;
use std::f64::consts::{PI, TAU};

/// Largest jump of the sampled curvature between neighbouring samples, and the largest |ρ|.
fn curvature_steps(p: &Path) -> (f64, f64) {
    let k = p.kappa_samples();
    let step = k
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max);
    (step, k.iter().map(|k| k.abs()).fold(0.0, f64::max))
}

/// y of the path at X (by projecting a point of that X far off the path is unsafe on the weave:
/// walk the samples instead, the paths are graphs over X).
fn y_at(p: &Path, x: f64) -> f64 {
    let xs = p.x_samples();
    let i = xs.partition_point(|&v| v <= x).clamp(1, xs.len() - 1);
    let (x0, x1) = (xs[i - 1], xs[i]);
    let (y0, y1) = (p.y_samples()[i - 1], p.y_samples()[i]);
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

#[test]
fn iso3888_2_layout() {
    let g = iso3888_2_gates();
    let total: f64 = ISO_SECTION_LENGTHS.iter().sum();
    assert_eq!(total, 61.0, "the standard's track length");
    assert!((g[0].width - 2.23).abs() < 1e-12);
    assert!((g[1].width - 2.8).abs() < 1e-12);
    assert!((g[2].width - 2.59).abs() < 1e-12);
    // Section 3's right cone line is 1 m left of section 1's left cone line.
    let gap = (g[1].centre - 0.5 * g[1].width) - (g[0].centre + 0.5 * g[0].width);
    assert!((gap - 1.0).abs() < 1e-12, "lateral offset {gap}");
    assert!((g[1].centre - 3.515).abs() < 1e-12);
    assert_eq!(g[2].x_end - g[0].x_start, 61.0);
}

#[test]
fn iso3888_2_vehicle_fits_every_gate() {
    let p = iso3888_2();
    let half_car = 0.5 * ISO_VEHICLE_WIDTH;
    for gate in iso3888_2_gates() {
        let n = 200;
        for j in 0..=n {
            let x = gate.x_start + (gate.x_end - gate.x_start) * j as f64 / n as f64;
            let (y, _, _) = iso3888_2_y(x);
            let clearance = 0.5 * gate.width - ((y - gate.centre).abs() + half_car);
            assert!(
                clearance >= 0.0,
                "X {x}: the car's side is {clearance} m outside"
            );
            // The sampled path agrees with the closed form between samples (linear in X).
            assert!((y_at(&p, x) - y).abs() < 2e-3, "X {x}");
        }
    }
    // On the side lane's centre exactly at the ramps' joint; back on y = 0 after the second ramp.
    let joint = ISO_X_SECTION1 + ISO_RAMPS[0].1;
    assert!((iso3888_2_y(joint).0 - iso3888_2_gates()[1].centre).abs() < 1e-12);
    assert_eq!(iso3888_2_y(ISO_X_SECTION1 + ISO_RAMPS[1].1).0, 0.0);
    assert_eq!(iso3888_2_y(ISO_X_SECTION1 + ISO_RAMPS[0].0).0, 0.0);
}

#[test]
fn iso3888_2_curvature_is_continuous_and_as_the_closed_form() {
    let p = iso3888_2();
    let a = iso3888_2_gates()[1].centre;
    // Curvature is zero at every joint of ramps and straights, from both sides.
    for x in [7.0, 31.0, 54.0].map(|u| ISO_X_SECTION1 + u) {
        for dx in [-1e-7, 1e-7] {
            let (_, _, dd) = iso3888_2_y(x + dx);
            assert!(dd.abs() < 1e-6, "X {x}{dx:+}: y'' {dd}");
        }
    }
    // Curvature steps between samples ≤ max |dρ/ds| · Δs: for the cycloid |y‴| ≤ 4π²A/L³
    // (the shorter ramp, L = 23 m) and Δs ≤ 0.2·√(1 + y′²) m; 1.5× covers the slope factors.
    let l = ISO_RAMPS[1].1 - ISO_RAMPS[1].0;
    let (step, kmax) = curvature_steps(&p);
    let bound = 1.5 * 4.0 * PI * PI * a / l.powi(3) * 0.2 * (1.0 + (2.0 * a / l).powi(2)).sqrt();
    assert!(step <= bound, "curvature step {step} > {bound}");
    // Peak curvature: where y″ = 2πA/L² (ξ = 1/4), ρ = y″/(1 + y′²)^{3/2} with y′ = A/L.
    let peak = TAU * a / (l * l) / (1.0 + (a / l).powi(2)).powf(1.5);
    assert!((kmax - peak).abs() < 0.01 * peak, "peak ρ {kmax} vs {peak}");
    // ρ = dψ/ds on the path (heading and curvature agree).
    // At a sample, over ±0.1 m: |mean − ρ| ≤ max|ρ″|·0.1²/6 ≈ 5e-6 1/m (|ρ″| ≤ (2π)³A/L⁴).
    let i = p
        .x_samples()
        .partition_point(|&x| x < ISO_X_SECTION1 + 40.0);
    let s = p.s_samples()[i];
    let err = (p.mean_kappa(s - 0.1, s + 0.1) - p.kappa_samples()[i]).abs();
    assert!(err < 2e-5, "mean curvature vs curvature: {err}");
    // Straight lead-in and lead-out.
    for (i, &x) in p.x_samples().iter().enumerate() {
        if !(ISO_X_SECTION1 + 7.0..=ISO_X_SECTION1 + 54.0).contains(&x) {
            assert_eq!(p.kappa_samples()[i], 0.0, "X {x}");
            assert_eq!(p.y_samples()[i], 0.0, "X {x}");
        }
    }
    // A vehicle at the origin starts 20 m along the path.
    assert!((p.project(0.0, 0.0).s - 20.0).abs() < 1e-9);
    assert!((p.x_samples()[p.len() - 1] - ISO_X_END).abs() < 1e-9);
}

#[test]
fn slalom_passes_each_cone_at_the_amplitude() {
    let p = slalom();
    let a = SLALOM_AMPLITUDE;
    let w = PI / SLALOM_SPACING;
    for k in 0..SLALOM_CONES {
        let x = SLALOM_X_FIRST_CONE + SLALOM_SPACING * k as f64;
        let (y, dy, ddy) = slalom_y(x);
        let side = if k % 2 == 0 { 1.0 } else { -1.0 };
        assert!((y - side * a).abs() < 1e-12, "cone {k}: y {y}");
        assert!(
            dy.abs() < 1e-12,
            "cone {k}: the path is parallel to the cone row"
        );
        // At a cone ρ = y″ = −a·(π/18)²·(±1) exactly.
        assert!(
            (ddy + side * a * w * w).abs() < 1e-12,
            "cone {k}: y'' {ddy}"
        );
        assert!((y_at(&p, x) - y).abs() < 1e-9, "cone {k}: sampled");
        // Between two cones the path crosses the cone row (it weaves).
        if k + 1 < SLALOM_CONES {
            let mid = slalom_y(x + 0.5 * SLALOM_SPACING).0;
            assert!(mid.abs() < 1e-12, "between cones {k}, {}: y {mid}", k + 1);
        }
    }
    let (step, kmax) = curvature_steps(&p);
    // The cones set the peak curvature; the envelope's entry and exit add < 3 % (1.9 %).
    assert!(
        kmax >= a * w * w - 1e-12 && kmax < 1.03 * a * w * w,
        "peak ρ {kmax}"
    );
    // Continuity: a jump would be of the order of ρ itself (0.046 1/m); the smooth curve's
    // steps are |ρ′|·Δs with |ρ′| ≈ a·w³ at the cones (the envelope adds terms of that order).
    let bound = 2.0 * a * w.powi(3) * 0.2;
    assert!(step < bound, "curvature step {step} > {bound}");
    let first = SLALOM_X_FIRST_CONE - SLALOM_RAMP;
    let last = SLALOM_X_FIRST_CONE + SLALOM_SPACING * (SLALOM_CONES as f64 - 1.0) + SLALOM_RAMP;
    for x in [first, last] {
        for dx in [-1e-7, 1e-7] {
            let (y, dy, ddy) = slalom_y(x + dx);
            assert!(
                y.abs() < 1e-9 && dy.abs() < 1e-6 && ddy.abs() < 1e-6,
                "X {x}{dx:+}"
            );
        }
    }
    for (i, &x) in p.x_samples().iter().enumerate() {
        if !(first..=last).contains(&x) {
            assert_eq!(p.kappa_samples()[i], 0.0, "X {x}");
        }
    }
}

#[test]
fn builtin_names_build() {
    for name in BUILTIN_PATHS {
        let p = Path::from_spec(name).unwrap();
        assert!(p.length() > 100.0, "{name}");
    }
    assert!(matches!(Path::from_spec("  "), Err(PathError::EmptySpec)));
}

fn shipped_road() -> String {
    concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../fmu-controller/resources/mixed_road.xodr"
    )
    .into()
}

#[test]
fn the_shipped_road_is_the_readers_lane_line() {
    let file = shipped_road();
    let p = Path::from_spec(&file).unwrap();
    let line =
        opendrive::read_lane_centre_line(std::path::Path::new(&file), None, None, DS_MAX_TEST)
            .unwrap();
    assert!(p.length() >= 2000.0, "length {}", p.length());
    assert_eq!(p.len(), line.samples.len());
    for (i, q) in line.samples.iter().enumerate() {
        assert!((p.s_samples()[i] - (q.s - line.samples[0].s)).abs() < 1e-9);
        assert_eq!((p.x_samples()[i], p.y_samples()[i]), (q.x, q.y));
        assert_eq!(p.kappa_samples()[i], q.kappa);
        assert!((p.psi_samples()[i] - q.psi).abs() < 1e-9, "sample {i}");
    }
    // Explicit road and lane equal to the defaults give the same path.
    let same = LaneChoice {
        road_id: line.road_id.clone(),
        lane_id: line.lane_id,
    };
    assert_eq!(Path::from_spec_in(&file, &same).unwrap(), p);
}

const DS_MAX_TEST: f64 = crate::path::DS_MAX;

#[test]
fn bad_road_or_lane_ids_are_clear_errors() {
    let file = shipped_road();
    let bad_road = LaneChoice {
        road_id: "no-such-road".into(),
        lane_id: 0,
    };
    let e = Path::from_spec_in(&file, &bad_road)
        .unwrap_err()
        .to_string();
    assert!(e.contains("OpenDRIVE") && e.contains("no-such-road"), "{e}");
    let bad_lane = LaneChoice {
        road_id: String::new(),
        lane_id: -9,
    };
    let e = Path::from_spec_in(&file, &bad_lane)
        .unwrap_err()
        .to_string();
    assert!(e.contains("lane_id -9") && e.contains("absent"), "{e}");
    let e = Path::from_spec("/no/such/road.xodr")
        .unwrap_err()
        .to_string();
    assert!(e.contains("/no/such/road.xodr"), "{e}");
    // Text that is not OpenDRIVE names the problem, not a panic.
    let e = from_xodr_str("<OpenDRIVE>", "inline", &LaneChoice::default()).unwrap_err();
    assert!(matches!(e, PathError::OpenDrive { .. }), "{e}");
}

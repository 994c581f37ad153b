use super::*;
use std::f64::consts::{FRAC_PI_2, PI};

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol, "{what}: {a} vs {b} (tol {tol})");
}

#[test]
fn wrap_angle_range() {
    close(wrap_angle(PI), PI, 1e-12, "π stays");
    close(wrap_angle(-PI), PI, 1e-12, "−π maps to π");
    close(wrap_angle(3.0 * PI / 2.0), -FRAC_PI_2, 1e-12, "3π/2");
    close(wrap_angle(-7.0), -7.0 + 2.0 * PI, 1e-12, "−7");
    close(wrap_angle(0.3), 0.3, 0.0, "0.3");
}

#[test]
fn projection_on_straight_line() {
    let psi0: f64 = 0.3;
    let p = PathBuilder::new(1.0, 2.0, psi0)
        .line(100.0)
        .build()
        .unwrap();
    close(p.length(), 100.0, 1e-9, "length");
    let (t, n) = ((psi0.cos(), psi0.sin()), (-psi0.sin(), psi0.cos()));
    for &(s0, d) in &[(0.0, 0.0), (12.3, 1.5), (50.0, -2.0), (99.9, 0.4)] {
        let (px, py) = (1.0 + s0 * t.0 + d * n.0, 2.0 + s0 * t.1 + d * n.1);
        let pr = p.project(px, py);
        close(pr.s, s0, 1e-9, "s");
        close(pr.e_y, d, 1e-9, "e_y");
        close(pr.psi_d, psi0, 1e-12, "psi_d");
        close(pr.kappa, 0.0, 0.0, "kappa");
    }
    // Beyond the end: clamped to the end, e_y against the tangent extension, flagged.
    let pr = p.project(1.0 + 110.0 * t.0 + 0.7 * n.0, 2.0 + 110.0 * t.1 + 0.7 * n.1);
    assert!(pr.beyond_end && !pr.before_start);
    close(pr.s, 100.0, 1e-9, "clamped s");
    close(pr.e_y, 0.7, 1e-9, "e_y beyond end");
    let pr = p.project(1.0 - 3.0 * t.0, 2.0 - 3.0 * t.1);
    assert!(pr.before_start && !pr.beyond_end);
    close(pr.s, 0.0, 0.0, "clamped s at start");
}

#[test]
fn projection_on_arc_matches_geometry() {
    // Left arc, R = 45 m, from the origin heading +x: centre (0, 45).
    let r = 45.0;
    let p = PathBuilder::new(0.0, 0.0, 0.0)
        .arc(1.0 / r, r * PI)
        .build()
        .unwrap();
    for &(theta, d) in &[
        (0.1_f64, 0.5_f64),
        (1.0, -1.2),
        (2.5, 2.0),
        (FRAC_PI_2, 0.0),
    ] {
        // Point at angle θ along the arc, d to the left (towards the centre).
        let rad = r - d;
        let (px, py) = (rad * theta.sin(), r - rad * theta.cos());
        let pr = p.project(px, py);
        close(pr.s, r * theta, 2e-6, "s");
        close(pr.e_y, d, 2e-6, "e_y");
        close(pr.psi_d, theta, 1e-9, "psi_d");
        close(pr.kappa, 1.0 / r, 1e-12, "kappa");
        // Heading error of a vehicle heading θ + 0.05 is 0.05.
        close(wrap_angle(theta + 0.05 - pr.psi_d), 0.05, 1e-9, "Δψ");
    }
    close(
        p.mean_kappa(10.0, 30.0),
        1.0 / r,
        1e-12,
        "mean curvature on the arc",
    );
}

/// Clothoid from the origin: ψ(σ) = a σ²/2 with a = κ1/L. Reference positions by composite
/// Simpson with 20 000 intervals (independent of the builder's quadrature).
#[test]
fn projection_on_clothoid_matches_fresnel() {
    let (len, k1) = (40.0, 1.0 / 45.0);
    let a = k1 / len;
    let p = PathBuilder::new(0.0, 0.0, 0.0)
        .clothoid(len, 0.0, k1)
        .build()
        .unwrap();
    let fresnel = |s: f64| {
        let n = 20_000;
        let h = s / n as f64;
        let (mut x, mut y) = (0.0, 0.0);
        for i in 0..=n {
            let t = i as f64 * h;
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            x += w * (0.5 * a * t * t).cos();
            y += w * (0.5 * a * t * t).sin();
        }
        (x * h / 3.0, y * h / 3.0)
    };
    for &(s0, d) in &[(5.0, 0.3), (20.0, -0.8), (33.3, 1.0), (39.0, -0.2)] {
        let (cx, cy) = fresnel(s0);
        let psi = 0.5 * a * s0 * s0;
        let (px, py) = (cx - d * psi.sin(), cy + d * psi.cos());
        let pr = p.project(px, py);
        close(pr.s, s0, 1e-5, "s");
        close(pr.e_y, d, 1e-5, "e_y");
        close(pr.psi_d, psi, 1e-6, "psi_d");
        close(pr.kappa, a * s0, 1e-9, "kappa");
    }
    let (ex, ey) = fresnel(len);
    let n = p.len() - 1;
    close(p.x_samples()[n], ex, 1e-8, "end x");
    close(p.y_samples()[n], ey, 1e-8, "end y");
}

/// A hairpin whose return leg passes 6 m from the outgoing leg: a point 3.1 m left of the
/// outgoing leg is globally closer to the return leg, but the warm-started projection stays on the
/// outgoing leg.
#[test]
fn warm_started_projection_does_not_jump_on_self_approaching_path() {
    let p = PathBuilder::new(0.0, 0.0, 0.0)
        .line(100.0)
        .arc(1.0 / 3.0, 3.0 * PI)
        .line(100.0)
        .build()
        .unwrap();
    let global = p.project(50.0, 3.1);
    assert!(
        global.s > 100.0,
        "global projection picks the return leg: s = {}",
        global.s
    );
    let near = p.project_near(50.0, 3.1, 49.5, 1.0, 6.0);
    close(near.s, 50.0, 1e-9, "warm-started s");
    close(near.e_y, 3.1, 1e-9, "warm-started e_y");
    // Walking along the outgoing leg with the warm start never leaves it.
    let mut s = 0.0;
    for k in 0..100 {
        let pr = p.project_near(k as f64, 2.9, s, 1.0, 6.0);
        assert!(
            pr.s >= s - 1e-9 && pr.s <= 100.0 + 1e-9,
            "step {k}: s {} after {s}",
            pr.s
        );
        s = pr.s;
    }
}

#[test]
fn dlc_shape() {
    let p = dlc();
    let ys = p.y_samples();
    let ymax = ys.iter().cloned().fold(f64::MIN, f64::max);
    assert!((3.0..3.2).contains(&ymax), "peak offset {ymax}");
    let kmax = p
        .kappa_samples()
        .iter()
        .map(|k| k.abs())
        .fold(0.0, f64::max);
    assert!((0.0075..0.0085).contains(&kmax), "peak curvature {kmax}");
    // Straight lead-in and lead-out, back in the original lane.
    for (i, &x) in p.x_samples().iter().enumerate() {
        if !(0.0..=160.0).contains(&x) {
            assert!(
                p.kappa_samples()[i].abs() < 3e-5,
                "x {x}: kappa {}",
                p.kappa_samples()[i]
            );
        }
    }
    assert!(ys[ys.len() - 1].abs() < 1e-4 && ys[0].abs() < 1e-4);
    // The origin is on the path at s ≈ 50 m.
    let pr = p.project(0.0, 0.0);
    close(pr.s, 50.0, 0.01, "s at origin");
    // Curvature agrees with the heading derivative.
    close(
        p.mean_kappa(100.0, 101.0),
        p.kappa_at(100.5),
        1e-5,
        "ρ = dψ/ds",
    );
}

#[test]
fn ramp_shape() {
    let p = ramp();
    let arc = RAMP_RADIUS * FRAC_PI_2;
    close(p.length(), 280.0 + arc, 1e-9, "length");
    close(p.kappa_at(50.0), 0.0, 0.0, "straight");
    close(p.kappa_at(120.0), 0.5 / RAMP_RADIUS, 1e-12, "mid clothoid");
    close(
        p.kappa_at(140.0 + arc / 2.0),
        1.0 / RAMP_RADIUS,
        1e-12,
        "arc",
    );
    let turn = FRAC_PI_2 + 2.0 * 40.0 / (2.0 * RAMP_RADIUS);
    close(
        p.heading_at(p.length()),
        turn,
        1e-12,
        "total heading change",
    );
}

#[test]
fn from_xy_reproduces_a_circle() {
    let r = 30.0;
    let pts: Vec<(f64, f64)> = (0..=60)
        .map(|i| {
            let th = i as f64 * 0.04;
            (r * th.sin(), r - r * th.cos())
        })
        .collect();
    let p = Path::from_xy(&pts).unwrap();
    close(p.length(), r * 2.4, 2e-3, "arc length");
    for &s in &[10.0, 30.0, 50.0] {
        close(p.kappa_at(s), 1.0 / r, 2e-4, "curvature");
    }
    let th: f64 = 1.0;
    let pr = p.project(0.99 * r * th.sin() + 0.0, r - 0.99 * r * th.cos());
    close(pr.e_y, 0.01 * r, 1e-3, "e_y");
    close(pr.s, r * th, 1e-3, "s");
}

#[test]
fn csv_valid_with_comments_and_extra_columns() {
    let text = "# my path\nkappa, Y ,x\n0,0,0\n\n0,0,10\n# note\n0,1,20\n0,2,30\n";
    let p = from_csv_str(text).unwrap();
    close(p.x_samples()[0], 0.0, 0.0, "x0");
    close(p.x_samples()[p.len() - 1], 30.0, 1e-12, "x end");
    close(p.y_samples()[p.len() - 1], 2.0, 1e-12, "y end");
}

/// Issue 14 item 6: spreadsheet programs start a UTF-8 CSV with a byte-order mark.
#[test]
fn csv_with_a_utf8_byte_order_mark_reads_as_without() {
    let text = "x,y\n0,0\n10,0\n20,1\n30,2\n";
    let with_bom = from_csv_str(&format!("\u{feff}{text}")).unwrap();
    let without = from_csv_str(text).unwrap();
    assert_eq!(with_bom.x_samples(), without.x_samples());
    assert_eq!(with_bom.y_samples(), without.y_samples());
}

#[test]
fn csv_errors_are_precise() {
    assert_eq!(from_csv_str(""), Err(PathError::MissingHeader));
    assert_eq!(
        from_csv_str("# only comment\n"),
        Err(PathError::MissingHeader)
    );
    assert_eq!(
        from_csv_str("0,0\n1,1\n2,2\n"),
        Err(PathError::MissingHeader)
    );
    assert!(matches!(
        from_csv_str("x,z\n0,0\n"),
        Err(PathError::MissingColumn { name: "y", .. })
    ));
    assert_eq!(
        from_csv_str("x,y\n0,0\n1,abc\n2,0\n"),
        Err(PathError::Garbled {
            line: 3,
            column: "y".into(),
            text: "abc".into()
        })
    );
    assert_eq!(
        from_csv_str("x,y\n0,0\n1,nan\n2,0\n"),
        Err(PathError::Garbled {
            line: 3,
            column: "y".into(),
            text: "nan".into()
        })
    );
    assert_eq!(
        from_csv_str("x,y\n0,0\n1\n2,0\n"),
        Err(PathError::WrongFieldCount {
            line: 3,
            expected: 2,
            found: 1
        })
    );
    assert!(matches!(
        from_csv_str("x,y\n0,0\n5,0\n"),
        Err(PathError::TooShort { points: 2, .. })
    ));
    assert!(matches!(
        from_csv_str("x,y\n0,0\n0.2,0\n0.4,0\n"),
        Err(PathError::TooShort { points: 3, .. })
    ));
    assert_eq!(
        from_csv_str("x,y\n0,0\n1,0\n1,0\n2,0\n"),
        Err(PathError::DuplicatePoint {
            line: 4,
            x: 1.0,
            y: 0.0
        })
    );
    assert_eq!(
        from_csv_str("x,y\n0,0\n10,0\n5,0\n"),
        Err(PathError::Reversal { line: 3 })
    );
    assert!(matches!(
        from_csv_file("/nonexistent/path.csv"),
        Err(PathError::Io { .. })
    ));
    assert_eq!(Path::from_spec("  "), Err(PathError::EmptySpec));
    assert!(Path::from_spec("dlc").is_ok() && Path::from_spec("ramp").is_ok());
    // Messages name the problem and the value.
    let msg = from_csv_str("x,y\n0,0\n1,abc\n2,0\n")
        .unwrap_err()
        .to_string();
    assert!(msg.contains("line 3") && msg.contains("abc"), "{msg}");
}

#[test]
fn csv_file_round_trip() {
    let dir = std::env::temp_dir().join(format!("pathfmu-path-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("p.csv");
    std::fs::write(&f, "x,y\n0,0\n10,0\n20,1\n30,3\n").unwrap();
    let p = Path::from_spec(f.to_str().unwrap()).unwrap();
    assert!(
        p.length() > 30.0 && p.length() < 31.0,
        "length {}",
        p.length()
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn resampled_paths_are_bounded_in_samples_and_memory() {
    // A 3-point path of 1e6 m would need 4e6 samples at DS_MAX (issue 14: 663 MB in the
    // controller): refused with the size and the limit before anything is allocated.
    let long = [(0.0, 0.0), (5.0e5, 1.0), (1.0e6, 0.0)];
    let e = Path::from_xy(&long).unwrap_err();
    assert!(matches!(e, PathError::TooManySamples { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(
        msg.contains("more than the limit of 400000 samples"),
        "{msg}"
    );
    // Finite coordinates whose distances overflow or are astronomically long: the same.
    for big in [1.0e150, 1.0e200, 1.0e300] {
        let pts = [(0.0, 0.0), (big, 1.0), (2.0 * big, 0.0)];
        let e = Path::from_xy(&pts).unwrap_err();
        assert!(
            matches!(e, PathError::TooManySamples { .. }),
            "{big}: {e:?}"
        );
    }
    // Just under the limit it is built, with exactly the samples counted.
    let l = (MAX_SAMPLES - 10) as f64 * DS_MAX;
    let ok = Path::from_xy(&[(0.0, 0.0), (0.5 * l, 0.0), (l, 1.0e-3)]).unwrap();
    assert!(ok.len() <= MAX_SAMPLES, "{}", ok.len());
    assert!((ok.length() - l).abs() < 1e-3 * l);
}

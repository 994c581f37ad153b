//! Lane centre lines against hand-derived offsets: constant widths on a line and on arcs (circles
//! of radius R ∓ t), cubic laneOffset and widths on a line (y = t(x)), a varying offset on an arc
//! (polar curve r(φ) = R − t(Rφ)) and on a clothoid (vector derivatives of r + t·n), driving
//! direction and default lane. Figures: `cargo test -p opendrive --test lanes -- --nocapture`.

mod common;

use common::*;
use opendrive::{Limit, Limits, Road};
use std::f64::consts::PI;

const SPACING: f64 = 0.25;

#[test]
fn constant_widths_on_a_line() {
    let xml = doc(&road(
        "1",
        100.0,
        &geometry(0.0, 0.0, 0.0, 0.0, 100.0, "<line/>"),
        &simple_lanes(&[3.0, 3.25], &[3.5, 3.75]),
    ));
    // Default: the rightmost driving lane.
    let line = opendrive::lane_centre_line(&xml, None, None, SPACING).unwrap();
    assert_eq!((line.lane_id, line.reversed), (-2, false));
    for (lane, t, reversed) in [
        (-1, -1.75, false),
        (-2, -5.375, false),
        (1, 1.5, true),
        (2, 4.625, true),
    ] {
        let line = opendrive::lane_centre_line(&xml, Some("1"), Some(lane), SPACING).unwrap();
        assert_eq!(line.reversed, reversed);
        check_spacing(&line.samples, SPACING);
        let mut e = MaxErr::default();
        for p in &line.samples {
            let (x, psi, s) = if reversed {
                (100.0 - p.s, PI, 100.0 - p.s_road)
            } else {
                (p.s, 0.0, p.s_road)
            };
            e.add(
                (p.x - x).hypot(p.y - t),
                wrap(p.psi - psi),
                p.kappa,
                p.s - s,
            );
        }
        e.check(&format!("line, lane {lane}"), 1e-12, 1e-15, 0.0, 1e-12);
    }
}

#[test]
fn constant_widths_on_arcs_are_concentric_circles() {
    let mut e = MaxErr::default();
    for k in [1.0 / 100.0, -1.0 / 100.0, 1.0 / 30.0] {
        let len = 150.0;
        let xml = doc(&road(
            "a",
            len,
            &geometry(
                0.0,
                0.0,
                0.0,
                0.0,
                len,
                &format!("<arc curvature=\"{k}\"/>"),
            ),
            &simple_lanes(&[3.5, 3.5], &[3.5, 3.5]),
        ));
        for (lane, t) in [(-1, -1.75), (-2, -5.25), (1, 1.75), (2, 5.25)] {
            let line = opendrive::lane_centre_line(&xml, None, Some(lane), SPACING).unwrap();
            check_spacing(&line.samples, SPACING);
            let r = 1.0 / k - t; // signed radius of the lane circle (centre at (0, 1/k))
            let reversed = lane > 0;
            let length = len * (1.0 - t * k);
            for p in &line.samples {
                let phi = k * p.s_road;
                let (x, y) = (r * phi.sin(), 1.0 / k - r * phi.cos());
                let (psi, kappa, s) = if reversed {
                    (phi + PI, -1.0 / r, length - p.s_road * (1.0 - t * k))
                } else {
                    (phi, 1.0 / r, p.s_road * (1.0 - t * k))
                };
                e.add(
                    (p.x - x).hypot(p.y - y),
                    wrap(p.psi - psi),
                    p.kappa - kappa,
                    p.s - s,
                );
            }
            assert!((line.length() - length).abs() < 1e-9);
        }
    }
    e.check("arcs R 30/100 m, lanes ±1 ±2", 1e-9, 1e-12, 1e-14, 1e-9);
}

#[test]
fn cubic_offset_and_widths_on_a_line() {
    // laneOffset: 0 up to s = 20, then a cubic; lane −1: two width records; lane −2 cubic.
    let off = [0.3, 0.02, -4e-4, 2e-6];
    let w1a = [3.5, 0.0, 0.0, 0.0];
    let w1b = [3.5, 0.01, -2e-4, 1e-6];
    let w2 = [3.0, -0.005, 1e-4, -4e-7];
    let lanes = format!(
        "{}{}",
        lane_offset(20.0, off),
        section(
            0.0,
            &lane(1, 3.0),
            &format!(
                "{}{}",
                lane_typed(
                    -1,
                    "driving",
                    &(width_record(0.0, w1a) + &width_record(30.0, w1b))
                ),
                lane_typed(-2, "driving", &width_record(0.0, w2)),
            ),
        ),
    );
    let len = 120.0;
    let xml = doc(&road(
        "c",
        len,
        &geometry(0.0, 0.0, 0.0, 0.0, len, "<line/>"),
        &lanes,
    ));
    // The offset jumps by 0.3 m at s = 20 (a = 0.3): refused; from a = 0 it is continuous.
    let err = opendrive::lane_centre_line(&xml, None, Some(-2), SPACING).unwrap_err();
    assert!(
        matches!(*err.kind, opendrive::ErrorKind::Lane { s, .. } if s == 20.0),
        "{err}"
    );
    let off = [0.0, off[1], off[2], off[3]];
    let xml = xml.replace(
        "laneOffset s=\"20\" a=\"0.3\"",
        "laneOffset s=\"20\" a=\"0\"",
    );
    let t = |x: f64| -> [f64; 3] {
        let o = if x < 20.0 {
            [0.0; 3]
        } else {
            cubic(off, x - 20.0)
        };
        let a = if x < 30.0 {
            cubic(w1a, x)
        } else {
            cubic(w1b, x - 30.0)
        };
        let b = cubic(w2, x);
        [0, 1, 2].map(|j| o[j] - (a[j] + 0.5 * b[j]))
    };
    // The width record at sOffset 30 starts at the value of the first (3.5), slope 0 → 0.01:
    // continuous offset, kink in heading.
    let line = opendrive::lane_centre_line(&xml, None, Some(-2), SPACING).unwrap();
    check_spacing(&line.samples, SPACING);
    for s in [20.0, 30.0] {
        assert!(
            line.samples.iter().any(|p| p.s_road == s),
            "no sample at the breakpoint {s}"
        );
    }
    let mut e = MaxErr::default();
    let mut prev_s = 0.0;
    let mut arc = 0.0;
    for p in &line.samples {
        let [y, dy, ddy] = t(p.s_road);
        // Arc length ∫√(1 + t′²), piecewise between the breakpoints (20, 30).
        let mut a = prev_s;
        for b in [20.0, 30.0, p.s_road] {
            if b > a && b <= p.s_road {
                // Evaluated inside [a, b]: at a breakpoint t′ takes the piece's own limit.
                let inside = |x: f64| x.clamp(a + 1e-9, b - 1e-9);
                arc += simpson(a, b, 200, |x| t(inside(x))[1].hypot(1.0));
                a = b;
            }
        }
        prev_s = p.s_road;
        e.add(
            (p.x - p.s_road).hypot(p.y - y),
            wrap(p.psi - dy.atan()),
            p.kappa - ddy / (1.0 + dy * dy).powf(1.5),
            p.s - arc,
        );
    }
    e.check(
        "line, cubic laneOffset and widths, lane -2",
        1e-12,
        1e-12,
        1e-12,
        1e-9,
    );
}

#[test]
fn varying_offset_on_an_arc_is_the_polar_curve() {
    // Reference: circle of radius R about (0, R); lane centre r(φ) = R − t(Rφ) from the centre.
    let rr = 80.0;
    let off = [0.0, 0.03, -3e-4, 1e-6];
    let len = 120.0;
    let lanes = lane_offset(0.0, off) + &simple_lanes(&[3.5], &[3.5]);
    let xml = doc(&road(
        "p",
        len,
        &geometry(
            0.0,
            0.0,
            0.0,
            0.0,
            len,
            &format!("<arc curvature=\"{}\"/>", 1.0 / rr),
        ),
        &lanes,
    ));
    let line = opendrive::lane_centre_line(&xml, None, Some(-1), SPACING).unwrap();
    check_spacing(&line.samples, SPACING);
    let polar = |phi: f64| -> [f64; 3] {
        let [t, dt, ddt] = cubic(off, rr * phi);
        [rr - (t - 1.75), -rr * dt, -rr * rr * ddt]
    };
    let mut e = MaxErr::default();
    for p in &line.samples {
        let phi = p.s_road / rr;
        let [r, dr, ddr] = polar(phi);
        let (x, y) = (r * phi.sin(), rr - r * phi.cos());
        // Tangent d/dφ of (r sin φ, R − r cos φ).
        let (tx, ty) = (
            dr * phi.sin() + r * phi.cos(),
            -dr * phi.cos() + r * phi.sin(),
        );
        let kappa = (r * r + 2.0 * dr * dr - r * ddr) / (r * r + dr * dr).powf(1.5);
        let arc = simpson(0.0, phi, 2000, |f| {
            let [r, dr, _] = polar(f);
            r.hypot(dr)
        });
        e.add(
            (p.x - x).hypot(p.y - y),
            wrap(p.psi - ty.atan2(tx)),
            p.kappa - kappa,
            p.s - arc,
        );
    }
    e.check(
        "arc R 80 m, cubic laneOffset, lane -1",
        1e-9,
        1e-12,
        1e-12,
        1e-9,
    );
}

#[test]
fn varying_offset_on_a_clothoid_matches_vector_derivatives() {
    // p = r + t·n with n = (−sin θ, cos θ): p′ = r′ + t′n − tθ′r′ (|r′| = 1),
    // p″ = r″ + t″n − 2t′θ′r′ − t(θ″r′ + θ′r″), r″ = θ′n, θ′ = κ, θ″ = κ′.
    let (k0, k1, len) = (0.0, 1.0 / 40.0, 90.0);
    let w = [3.5, 0.02, -2e-4, 0.0];
    let lanes = section(
        0.0,
        &lane(1, 3.5),
        &lane_typed(-1, "driving", &width_record(0.0, w)),
    );
    let curve = format!("<spiral curvStart=\"{k0}\" curvEnd=\"{k1}\"/>");
    let xml = doc(&road(
        "s",
        len,
        &geometry(0.0, 2.0, 1.0, 0.5, len, &curve),
        &lanes,
    ));
    let road = Road::parse(&xml, None).unwrap();
    for lane in [-1, 1] {
        let line = road
            .lane_centre_line(Some(lane), SPACING, &Limits::default())
            .unwrap();
        check_spacing(&line.samples, SPACING);
        let t = |s: f64| -> [f64; 3] {
            if lane == 1 {
                [1.75, 0.0, 0.0]
            } else {
                cubic(w, s).map(|v| -0.5 * v)
            }
        };
        let speed = |s: f64| {
            let r = road.reference_pose(s, Limit::After).unwrap();
            let [tt, dt, _] = t(s);
            (1.0 - tt * r.kappa).hypot(dt)
        };
        let mut e = MaxErr::default();
        // Arc length along increasing s, sample to sample.
        let stations: Vec<f64> = line.samples.iter().map(|p| p.s_road).collect();
        let (lo, hi) = (stations.iter().cloned().fold(f64::INFINITY, f64::min), len);
        let mut sorted = stations.clone();
        sorted.sort_by(f64::total_cmp);
        let mut arc_at = vec![0.0];
        for w in sorted.windows(2) {
            let last = arc_at[arc_at.len() - 1];
            arc_at.push(last + simpson(w[0], w[1], 8, speed));
        }
        assert_eq!((lo, sorted[sorted.len() - 1]), (0.0, hi));
        let total = arc_at[arc_at.len() - 1];
        let arc_to = |s: f64| arc_at[sorted.partition_point(|&v| v < s)];
        for p in &line.samples {
            let r = road.reference_pose(p.s_road, Limit::After).unwrap();
            let [tt, dt, ddt] = t(p.s_road);
            let (c, sn) = (r.theta.cos(), r.theta.sin());
            let (rp, n) = ([c, sn], [-sn, c]);
            let rpp = [r.kappa * n[0], r.kappa * n[1]];
            let d1: Vec<f64> = (0..2)
                .map(|i| rp[i] + dt * n[i] - tt * r.kappa * rp[i])
                .collect();
            let d2: Vec<f64> = (0..2)
                .map(|i| {
                    rpp[i] + ddt * n[i]
                        - 2.0 * dt * r.kappa * rp[i]
                        - tt * (r.dkappa * rp[i] + r.kappa * rpp[i])
                })
                .collect();
            let speed = d1[0].hypot(d1[1]);
            let mut kappa = (d1[0] * d2[1] - d1[1] * d2[0]) / speed.powi(3);
            let mut psi = d1[1].atan2(d1[0]);
            let mut s = arc_to(p.s_road);
            if lane > 0 {
                (kappa, psi, s) = (-kappa, psi + PI, total - s);
            }
            let (x, y) = (r.x + tt * n[0], r.y + tt * n[1]);
            e.add(
                (p.x - x).hypot(p.y - y),
                wrap(p.psi - psi),
                p.kappa - kappa,
                p.s - s,
            );
        }
        e.check(
            &format!("clothoid 0→1/40, lane {lane}"),
            1e-12,
            1e-12,
            1e-12,
            1e-9,
        );
    }
}

#[test]
fn lane_types_choose_the_default_lane() {
    // Right side: −1 driving, −2 driving, −3 shoulder: the default is −2.
    let right = lane(-1, 3.5)
        + &lane(-2, 3.5)
        + &lane_typed(-3, "shoulder", &width_record(0.0, [2.0, 0.0, 0.0, 0.0]));
    let xml = doc(&road(
        "t",
        50.0,
        &geometry(0.0, 0.0, 0.0, 0.0, 50.0, "<line/>"),
        &section(0.0, &lane(1, 3.5), &right),
    ));
    assert_eq!(Road::parse(&xml, None).unwrap().default_lane().unwrap(), -2);
    // A shoulder can still be followed when asked for.
    let line = opendrive::lane_centre_line(&xml, None, Some(-3), SPACING).unwrap();
    assert!((line.samples[0].y + 8.0).abs() < 1e-12);
}

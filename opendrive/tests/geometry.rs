//! Reference-line geometry against closed forms: line and arc exactly, clothoids against Fresnel
//! integrals (scipy values in tests/data/clothoid_fresnel.csv, see python/pathfmu/make_xodr_fixtures.py),
//! poly3 and paramPoly3 against direct evaluation of their polynomials with an independent
//! Simpson arc length. Each test prints its largest errors (`cargo test -p opendrive --test
//! geometry -- --nocapture`).

mod common;

use common::*;
use opendrive::{Limit, Limits, Road};

const SPACING: f64 = 0.25;

fn single(length: f64, geometry_xml: &str) -> String {
    doc(&road(
        "g",
        length,
        geometry_xml,
        &simple_lanes(&[3.5], &[3.5]),
    ))
}

#[test]
fn line_is_exact() {
    let (x0, y0, h0, len) = (3.0, -2.0, 0.7, 120.4);
    let xml = single(len, &geometry(0.0, x0, y0, h0, len, "<line/>"));
    let line = opendrive::reference_line(&xml, None, SPACING).unwrap();
    check_spacing(&line.samples, SPACING);
    let mut e = MaxErr::default();
    for p in &line.samples {
        let (x, y) = (x0 + p.s_road * h0.cos(), y0 + p.s_road * h0.sin());
        e.add(
            (p.x - x).hypot(p.y - y),
            p.psi - h0,
            p.kappa,
            p.s - p.s_road,
        );
    }
    assert!((line.length() - len).abs() < 1e-9);
    e.check("line", 1e-12, 1e-15, 0.0, 1e-9);
}

#[test]
fn arcs_are_exact_circles() {
    let mut e = MaxErr::default();
    for (r, sign) in [(30.0, 1.0), (30.0, -1.0), (500.0, 1.0), (500.0, -1.0)] {
        let k: f64 = sign / r;
        let (x0, y0, h0, len) = (10.0, 5.0, -1.2, 250.0);
        let xml = single(
            len,
            &geometry(0.0, x0, y0, h0, len, &format!("<arc curvature=\"{k}\"/>")),
        );
        let line = opendrive::reference_line(&xml, None, SPACING).unwrap();
        check_spacing(&line.samples, SPACING);
        for p in &line.samples {
            let h = h0 + k * p.s_road;
            let (x, y) = (x0 + (h.sin() - h0.sin()) / k, y0 - (h.cos() - h0.cos()) / k);
            // The heading is unwrapped: R = 30 m over 250 m turns 8.3 rad.
            e.add(
                (p.x - x).hypot(p.y - y),
                p.psi - h,
                p.kappa - k,
                p.s - p.s_road,
            );
        }
    }
    e.check("arc R 30/500 m", 1e-9, 1e-12, 1e-15, 1e-9);
}

struct FresnelRow {
    case: usize,
    start: [f64; 6],
    u: f64,
    x: f64,
    y: f64,
    theta: f64,
    kappa: f64,
}

fn fresnel_rows() -> Vec<FresnelRow> {
    let text = data("clothoid_fresnel.csv");
    text.lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|f| f.parse().unwrap()).collect();
            FresnelRow {
                case: v[0] as usize,
                start: [v[1], v[2], v[3], v[4], v[5], v[6]],
                u: v[7],
                x: v[8],
                y: v[9],
                theta: v[10],
                kappa: v[11],
            }
        })
        .collect()
}

fn spiral_xml(c: &[f64; 6]) -> String {
    let [x0, y0, h0, k0, k1, len] = *c;
    single(
        len,
        &geometry(
            0.0,
            x0,
            y0,
            h0,
            len,
            &format!("<spiral curvStart=\"{k0:e}\" curvEnd=\"{k1:e}\"/>"),
        ),
    )
}

#[test]
fn clothoids_match_fresnel_integrals() {
    let rows = fresnel_rows();
    assert!(rows.len() >= 5 * 17);
    let (mut direct, mut sampled) = (MaxErr::default(), MaxErr::default());
    let mut matched = 0;
    for case in 0..5 {
        let case_rows: Vec<&FresnelRow> = rows.iter().filter(|r| r.case == case).collect();
        let xml = spiral_xml(&case_rows[0].start);
        let road = Road::parse(&xml, None).unwrap();
        // Evaluated directly at each reference station (integrated from the spiral's start).
        for r in &case_rows {
            let p = road.reference_pose(r.u, Limit::Before).unwrap();
            direct.add(
                (p.x - r.x).hypot(p.y - r.y),
                p.theta - r.theta,
                p.kappa - r.kappa,
                0.0,
            );
        }
        // Sampled (integrated sample to sample): the samples that fall on reference stations.
        let line = road.reference_line(SPACING, &Limits::default()).unwrap();
        check_spacing(&line.samples, SPACING);
        for p in &line.samples {
            if let Some(r) = case_rows.iter().find(|r| (r.u - p.s_road).abs() < 1e-9) {
                matched += 1;
                sampled.add(
                    (p.x - r.x).hypot(p.y - r.y),
                    wrap(p.psi - r.theta),
                    p.kappa - r.kappa,
                    p.s - r.u,
                );
            }
        }
    }
    assert!(
        matched >= 4 * 17,
        "only {matched} samples on reference stations"
    );
    direct.check("clothoid vs Fresnel (direct)", 1e-9, 1e-12, 1e-14, 0.0);
    sampled.check("clothoid vs Fresnel (sampled)", 1e-9, 1e-12, 1e-14, 1e-9);
}

#[test]
fn poly3_matches_direct_evaluation() {
    let (x0, y0, h0, len) = (-20.0, 7.0, 2.2, 60.0);
    let c = [0.2, 0.1, 0.004, -6e-5];
    let xml = single(
        len,
        &geometry(
            0.0,
            x0,
            y0,
            h0,
            len,
            &format!(
                "<poly3 a=\"{}\" b=\"{}\" c=\"{}\" d=\"{:e}\"/>",
                c[0], c[1], c[2], c[3]
            ),
        ),
    );
    let line = opendrive::reference_line(&xml, None, SPACING).unwrap();
    check_spacing(&line.samples, SPACING);
    let mut e = MaxErr::default();
    for p in &line.samples {
        // Local frame: u along hdg, v to the left.
        let (dx, dy) = (p.x - x0, p.y - y0);
        let u = dx * h0.cos() + dy * h0.sin();
        let v = -dx * h0.sin() + dy * h0.cos();
        let [pv, dv, ddv] = cubic(c, u);
        let arc = simpson(0.0, u, 4000, |t| cubic(c, t)[1].hypot(1.0));
        e.add(
            v - pv,
            wrap(p.psi - (h0 + dv.atan())),
            p.kappa - ddv / (1.0 + dv * dv).powf(1.5),
            p.s - arc,
        );
    }
    assert!((line.length() - len).abs() < 1e-9);
    e.check("poly3", 1e-12, 1e-12, 1e-12, 1e-9);
}

/// Checks a sampled paramPoly3 (local cubics `cu`, `cv`, parameter range [0, p_end]) against
/// direct evaluation: each sample's closest curve point by Newton in p, the heading and curvature
/// there, and the Simpson arc length up to it.
fn check_param_poly3(
    what: &str,
    xml: &str,
    frame: [f64; 3],
    cu: [f64; 4],
    cv: [f64; 4],
    p_end: f64,
) {
    let [x0, y0, h0] = frame;
    let line = opendrive::reference_line(xml, None, SPACING).unwrap();
    check_spacing(&line.samples, SPACING);
    let total = line.length();
    let mut e = MaxErr::default();
    for q in &line.samples {
        let (dx, dy) = (q.x - x0, q.y - y0);
        let (lu, lv) = (
            dx * h0.cos() + dy * h0.sin(),
            -dx * h0.sin() + dy * h0.cos(),
        );
        let mut p = q.s / total * p_end;
        for _ in 0..50 {
            let ([u, du, ddu], [v, dv, ddv]) = (cubic(cu, p), cubic(cv, p));
            let f = (u - lu) * du + (v - lv) * dv;
            let df = du * du + dv * dv + (u - lu) * ddu + (v - lv) * ddv;
            p -= f / df;
        }
        let ([u, du, ddu], [v, dv, ddv]) = (cubic(cu, p), cubic(cv, p));
        let sp = du.hypot(dv);
        let arc = simpson(0.0, p, 4000, |t| cubic(cu, t)[1].hypot(cubic(cv, t)[1]));
        e.add(
            (u - lu).hypot(v - lv),
            wrap(q.psi - (h0 + dv.atan2(du))),
            q.kappa - (du * ddv - dv * ddu) / sp.powi(3),
            q.s - arc,
        );
    }
    e.check(what, 1e-10, 1e-10, 1e-10, 1e-9);
}

#[test]
fn param_poly3_normalized_matches_direct_evaluation() {
    let (cu, cv) = ([0.0, 30.0, 4.0, -1.0], [0.0, 2.0, 6.0, -3.0]);
    let arc = simpson(0.0, 1.0, 20_000, |t| cubic(cu, t)[1].hypot(cubic(cv, t)[1]));
    let curve = "<paramPoly3 aU=\"0\" bU=\"30\" cU=\"4\" dU=\"-1\" aV=\"0\" bV=\"2\" cV=\"6\" dV=\"-3\" pRange=\"normalized\"/>";
    let xml = single(arc, &geometry(0.0, 1.0, 2.0, 0.4, arc, curve));
    check_param_poly3("paramPoly3 normalized", &xml, [1.0, 2.0, 0.4], cu, cv, 1.0);
}

#[test]
fn param_poly3_arc_length_range_matches_direct_evaluation() {
    // Nearly arc-length parameterised (a circle of curvature 0.005 1/m to third order):
    // its arc length exceeds p_end = 40 m by 1.6 mm, which the reader spreads over the stations.
    let k: f64 = 0.005;
    let (cu, cv) = ([0.0, 1.0, 0.0, -k * k / 6.0], [0.0, 0.0, k / 2.0, 0.0]);
    let curve = format!(
        "<paramPoly3 aU=\"0\" bU=\"1\" cU=\"0\" dU=\"{:e}\" aV=\"0\" bV=\"0\" cV=\"{}\" dV=\"0\" pRange=\"arcLength\"/>",
        cu[3], cv[2]
    );
    let xml = single(40.0, &geometry(0.0, -5.0, 0.0, -0.3, 40.0, &curve));
    check_param_poly3(
        "paramPoly3 arcLength",
        &xml,
        [-5.0, 0.0, -0.3],
        cu,
        cv,
        40.0,
    );
}

#[test]
fn default_spacing_and_requested_spacing_are_respected() {
    let xml = single(
        100.0,
        &geometry(0.0, 0.0, 0.0, 0.0, 100.0, "<arc curvature=\"0.02\"/>"),
    );
    for spacing in [0.05, 0.25, 0.7, 1.0] {
        let line = opendrive::reference_line(&xml, None, spacing).unwrap();
        check_spacing(&line.samples, spacing);
        assert_eq!(line.samples.len(), (100.0 / spacing).ceil() as usize + 1);
    }
}

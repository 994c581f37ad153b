//! Files written by an independent tool (PyPI scenariogeneration, via
//! python/pathfmu/make_xodr_fixtures.py): the tool places every geometry after the previous one with its
//! own computations (pyclothoids for spirals, scipy quadrature for paramPoly3 lengths), so its
//! x, y, hdg at each joint check our end of the previous geometry; lane centres lie at the
//! designed offsets from the reference line. Figures: `cargo test -p opendrive --test fixtures
//! -- --nocapture`.

mod common;

use common::*;
use opendrive::{ErrorKind, Limit, Limits, Road};
use quick_xml::events::Event;

const SPACING: f64 = 0.25;

/// (s, x, y, hdg, length) of every `<geometry>` of road `id` as the tool wrote them.
fn tool_geometries(xml: &str, id: &str) -> Vec<[f64; 5]> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let (mut inside, mut out) = (false, Vec::new());
    loop {
        match reader.read_event().unwrap() {
            Event::Start(e) | Event::Empty(e) => {
                let attr = |n: &str| {
                    e.try_get_attribute(n)
                        .unwrap()
                        .map(|a| a.unescape_value().unwrap().into_owned())
                };
                match e.name().as_ref() {
                    b"road" => inside = attr("id").as_deref() == Some(id),
                    b"geometry" if inside => out.push(
                        ["s", "x", "y", "hdg", "length"].map(|n| attr(n).unwrap().parse().unwrap()),
                    ),
                    _ => {}
                }
            }
            Event::Eof => return out,
            _ => {}
        }
    }
}

/// Our pose at the end of each geometry vs the tool's start of the next; our line length vs the
/// sum of the tool's lengths.
fn check_joints(file: &str, id: &str) -> MaxErr {
    let xml = data(file);
    let road = Road::parse(&xml, Some(id)).unwrap();
    let geoms = tool_geometries(&xml, id);
    let mut e = MaxErr::default();
    for w in geoms.windows(2) {
        let [s, x, y, hdg, _] = w[1];
        let p = road.reference_pose(s, Limit::Before).unwrap();
        e.add((p.x - x).hypot(p.y - y), wrap(p.theta - hdg), 0.0, 0.0);
    }
    let line = road.reference_line(SPACING, &Limits::default()).unwrap();
    let total: f64 = geoms.iter().map(|g| g[4]).sum();
    e.add(0.0, 0.0, 0.0, line.length() - total);
    e
}

#[test]
fn joints_match_the_tool() {
    // sg_road: line, clothoids (one through an inflection), arc, normalized paramPoly3.
    check_joints("sg_road.xodr", "1").check("sg_road joints", 1e-9, 1e-12, 0.0, 1e-9);
    check_joints("sg_offset.xodr", "2").check("sg_offset joints", 1e-9, 1e-12, 0.0, 1e-9);
    check_joints("sg_lht.xodr", "5").check("sg_lht joints", 1e-9, 1e-12, 0.0, 1e-9);
    // pRange="arcLength": the tool ends the curve at p = length; our stations run over the true
    // arc length (1.6 mm longer), so the line is that much longer than the tool's lengths.
    let e = check_joints("sg_arclength.xodr", "3");
    assert!(
        (e.s - 1.5999e-3).abs() < 1e-6,
        "arc length difference {}",
        e.s
    );
    MaxErr { s: 0.0, ..e }.check("sg_arclength joints", 1e-9, 1e-12, 0.0, 0.0);
}

/// Lateral offset of each sample from the reference line (> 0 left) and the along-road
/// residual, which must vanish: the sample lies on the normal at its station.
fn offsets(road: &Road, line: &opendrive::LaneLine) -> Vec<(f64, f64, f64)> {
    line.samples
        .iter()
        .map(|p| {
            let r = road.reference_pose(p.s_road, Limit::After).unwrap();
            let (dx, dy) = (p.x - r.x, p.y - r.y);
            let (c, s) = (r.theta.cos(), r.theta.sin());
            (p.s_road, -dx * s + dy * c, dx * c + dy * s)
        })
        .collect()
}

#[test]
fn lanes_of_the_mixed_road_are_at_their_widths() {
    let xml = data("sg_road.xodr");
    let road = Road::parse(&xml, None).unwrap();
    assert_eq!((road.id(), road.default_lane().unwrap()), ("1", -2));
    let mut worst: f64 = 0.0;
    for (lane, t) in [(-2, -5.25), (-1, -1.75), (1, 1.75), (2, 5.25)] {
        let line = road
            .lane_centre_line(Some(lane), SPACING, &Limits::default())
            .unwrap();
        assert_eq!(line.reversed, lane > 0);
        check_spacing(&line.samples, SPACING);
        for (_, lateral, along) in offsets(&road, &line) {
            worst = worst.max((lateral - t).abs()).max(along.abs());
        }
    }
    eprintln!("sg_road lanes: max |offset error| {worst:.3e} m");
    assert!(worst < 1e-9);
}

#[test]
fn varying_offsets_of_the_tool_file_are_followed() {
    // Designed in python/pathfmu/make_xodr_fixtures.py: laneOffset 0 → 0.5 over s = 30…80 and lane −1
    // 3.5 → 3.0 over s = 40…80 (cubics with zero end slopes), lane −2 3.5 m; second section
    // at s = 120 continues the same widths.
    let step = |a0: f64, a1: f64, s0: f64, len: f64, s: f64| {
        let x = ((s - s0) / len).clamp(0.0, 1.0);
        a0 + (a1 - a0) * x * x * (3.0 - 2.0 * x)
    };
    let xml = data("sg_offset.xodr");
    let road = Road::parse(&xml, None).unwrap();
    let line = road
        .lane_centre_line(None, SPACING, &Limits::default())
        .unwrap();
    assert_eq!(line.lane_id, -2);
    check_spacing(&line.samples, SPACING);
    for s in [30.0, 40.0, 80.0, 100.0, 120.0, 140.0] {
        assert!(
            line.samples.iter().any(|p| p.s_road == s),
            "no sample at breakpoint {s}"
        );
    }
    let mut worst: f64 = 0.0;
    for (s, lateral, along) in offsets(&road, &line) {
        let t = step(0.0, 0.5, 30.0, 50.0, s) - (step(3.5, 3.0, 40.0, 40.0, s) + 1.75);
        worst = worst.max((lateral - t).abs()).max(along.abs());
    }
    eprintln!("sg_offset lane -2: max |offset error| {worst:.3e} m");
    assert!(worst < 1e-9);
}

#[test]
fn left_hand_traffic_runs_left_lanes_along_s() {
    let xml = data("sg_lht.xodr");
    let road = Road::parse(&xml, None).unwrap();
    assert!(road.left_hand_traffic());
    let left = road
        .lane_centre_line(None, SPACING, &Limits::default())
        .unwrap();
    assert_eq!((left.lane_id, left.reversed), (1, false));
    let right = road
        .lane_centre_line(Some(-1), SPACING, &Limits::default())
        .unwrap();
    assert!(right.reversed);
    // The right lane reversed starts at the road's end and ends at its start.
    let (first, last) = (right.samples[0], right.samples[right.samples.len() - 1]);
    assert_eq!((first.s_road, last.s_road), (road.end(), road.start()));
    assert!((first.s, left.samples[0].s) == (0.0, 0.0));
    // Turning right along s (arc R = 60): ρ < 0 along s, > 0 for the reversed lane.
    let mid = |l: &opendrive::LaneLine| l.samples[l.samples.len() / 2].kappa;
    assert!(mid(&left) < 0.0 && mid(&right) > 0.0);
    for (_, lateral, _) in offsets(&road, &left) {
        assert!((lateral - 1.5).abs() < 1e-9);
    }
}

#[test]
fn junction_roads_are_skipped_or_refused() {
    let xml = data("sg_junction.xodr");
    // The connecting road 100 comes first; the default is the first ordinary road.
    let line = opendrive::lane_centre_line(&xml, None, None, SPACING).unwrap();
    assert_eq!((line.road_id.as_str(), line.lane_id), ("10", -2));
    let e = opendrive::lane_centre_line(&xml, Some("100"), None, SPACING).unwrap_err();
    assert!(matches!(&*e.kind, ErrorKind::JunctionRoad { junction } if junction == "1"));
    let msg = e.to_string();
    assert!(
        msg.contains("road '100'") && msg.contains("line 4") && msg.contains("junction '1'"),
        "{msg}"
    );
    let e = opendrive::lane_centre_line(&xml, Some("12"), None, SPACING).unwrap_err();
    assert_eq!(
        e.to_string(),
        "OpenDRIVE: no road with id '12' (the file has 3 roads: '100', '10', '11')"
    );
    // Road 11 turns right (R = 40 m): its left lane (t = 1.5 m) is on the outside.
    let line = opendrive::lane_centre_line(&xml, Some("11"), Some(1), SPACING).unwrap();
    assert!(line.reversed && (line.length() - (20.0 + 30.0 * (1.0 + 1.5 / 40.0))).abs() < 1e-9);
}

#[test]
fn files_are_read_from_disk() {
    let line =
        opendrive::read_lane_centre_line(&data_path("sg_road.xodr"), None, None, 0.5).unwrap();
    assert_eq!(line.lane_id, -2);
    check_spacing(&line.samples, 0.5);
}

/// The long mixed road shipped in PathController.fmu's resources (python/pathfmu/make_mixed_road.py).
fn mixed_road() -> String {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fmu-controller/resources/mixed_road.xodr");
    std::fs::read_to_string(file).expect("mixed road readable")
}

#[test]
fn the_shipped_mixed_road_loads_with_its_designed_features() {
    let xml = mixed_road();
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fmu-controller/resources/mixed_road.xodr");
    assert!(opendrive::read_lane_centre_line(&file, None, None, SPACING).is_ok());
    let road = Road::parse(&xml, None).unwrap();
    // Joints against the tool's placement (its clothoids computed by pyclothoids).
    let mut e = MaxErr::default();
    let geoms = tool_geometries(&xml, "1");
    for w in geoms.windows(2) {
        let p = road.reference_pose(w[1][0], Limit::Before).unwrap();
        e.add(
            (p.x - w[1][1]).hypot(p.y - w[1][2]),
            wrap(p.theta - w[1][3]),
            0.0,
            0.0,
        );
    }
    e.check("mixed road joints", 1e-9, 1e-12, 0.0, 0.0);
    let reference = road.reference_line(SPACING, &Limits::default()).unwrap();
    assert!(reference.length() > 2000.0);
    // Constant-curvature stretches: R 500 left, 250 right, 120 left and right, 30 left, 60 right.
    let radii: Vec<f64> = [
        1.0 / 500.0,
        -1.0 / 250.0,
        1.0 / 120.0,
        -1.0 / 120.0,
        1.0 / 30.0,
        -1.0 / 60.0,
    ]
    .into_iter()
    .filter(|&k| {
        reference
            .samples
            .iter()
            .filter(|p| (p.kappa - k).abs() < 1e-12)
            .count()
            > 100
    })
    .collect();
    assert_eq!(radii.len(), 6, "arcs found: {radii:?}");
    let line = road
        .lane_centre_line(None, SPACING, &Limits::default())
        .unwrap();
    assert_eq!((line.lane_id, line.reversed), (-2, false));
    check_spacing(&line.samples, SPACING);
    // Lane −2 (5.25 m right) runs outside the R 30 m hairpin: ρ = 1/35.25.
    let kmax = line
        .samples
        .iter()
        .map(|p| p.kappa)
        .fold(f64::MIN, f64::max);
    assert!((kmax - 1.0 / 35.25).abs() < 1e-12, "{kmax}");
    for lane in [-1, 1, 2] {
        let l = road
            .lane_centre_line(Some(lane), SPACING, &Limits::default())
            .unwrap();
        assert_eq!(l.reversed, lane > 0);
    }
}

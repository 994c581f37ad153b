//! Roads that cannot be followed: geometry joints, records out of order, lanes that are absent,
//! of zero width, discontinuous or beyond the centre of curvature, unusable reference lines, and
//! the limits on work and memory; each error names the road and the line of the file.

mod common;

use common::broken::*;
use common::*;
use opendrive::{ErrorKind, Joint, LaneProblem, Limits};

#[test]
fn geometry_joints_and_road_length() {
    let two = |second: &str| {
        with(
            Some(&(geometry(0.0, 0.0, 0.0, 0.0, 50.0, "<line/>") + second)),
            None,
        )
    };
    for (second, joint) in [
        (geometry(50.5, 50.5, 0.0, 0.0, 50.0, "<line/>"), Joint::Gap),
        (
            geometry(49.0, 49.0, 0.0, 0.0, 51.0, "<line/>"),
            Joint::Overlap,
        ),
        (
            geometry(50.0, 50.0, 0.2, 0.0, 50.0, "<line/>"),
            Joint::Position,
        ),
        (
            geometry(50.0, 50.0, 0.0, 0.05, 50.0, "<line/>"),
            Joint::Heading,
        ),
    ] {
        let e = err(&two(&second));
        assert!(
            matches!(*e.kind, ErrorKind::GeometryJoint { index: 1, joint: j, .. } if j == joint),
            "{e}"
        );
        says(&e, &["road 'r1'", "planView geometry 1", "line 7"]);
    }
    // Within the tolerance (5 mm): accepted.
    assert!(
        opendrive::lane_centre_line(
            &two(&geometry(50.0, 50.005, 0.0, 0.0, 50.0, "<line/>")),
            None,
            None,
            SPACING
        )
        .is_ok()
    );
    let xml = with(None, None).replace(
        "junction=\"-1\" length=\"100\"",
        "junction=\"-1\" length=\"120\"",
    );
    let e = err(&xml);
    assert!(matches!(*e.kind, ErrorKind::RoadLength { .. }), "{e}");
}

#[test]
fn records_out_of_order() {
    let sections = section(0.0, &lane(1, 3.5), &lane(-1, 3.5))
        + &section(60.0, &lane(1, 3.5), &lane(-1, 3.5))
        + &section(30.0, &lane(1, 3.5), &lane(-1, 3.5));
    says(
        &err(&with(None, Some(&sections))),
        &["<laneSection>: s = 30 m is before the previous laneSection's s = 60 m"],
    );
    let late = section(5.0, &lane(1, 3.5), &lane(-1, 3.5));
    says(
        &err(&with(None, Some(&late))),
        &["the first laneSection starts at s = 5 m"],
    );
    let beyond = section(0.0, &lane(1, 3.5), &lane(-1, 3.5))
        + &section(150.0, &lane(1, 3.5), &lane(-1, 3.5));
    says(&err(&with(None, Some(&beyond))), &["beyond the road end"]);
    let w = width_record(0.0, [3.5, 0.0, 0.0, 0.0])
        + &width_record(50.0, [3.5, 0.0, 0.0, 0.0])
        + &width_record(20.0, [3.5, 0.0, 0.0, 0.0]);
    let lanes = section(0.0, &lane(1, 3.5), &lane_typed(-1, "driving", &w));
    says(
        &err(&with(None, Some(&lanes))),
        &["<width>: sOffset = 20 m of lane -1"],
    );
    let lanes = section(
        0.0,
        &lane(1, 3.5),
        &lane_typed(-1, "driving", &width_record(2.0, [3.5, 0.0, 0.0, 0.0])),
    );
    says(
        &err(&with(None, Some(&lanes))),
        &["first width of lane -1 in laneSection 0 starts at sOffset = 2 m"],
    );
    let lanes =
        lane_offset(50.0, [0.0; 4]) + &lane_offset(10.0, [0.0; 4]) + &simple_lanes(&[3.5], &[3.5]);
    says(&err(&with(None, Some(&lanes))), &["<laneOffset>: s = 10 m"]);
}

#[test]
fn lane_selection_errors() {
    let xml = with(None, None);
    says(&err_lane(&xml, 0), &["lane 0 is the centre lane"]);
    let e = err_lane(&xml, -2);
    assert!(
        matches!(
            *e.kind,
            ErrorKind::LaneAbsent {
                lane: -2,
                section: 0,
                ..
            }
        ),
        "{e}"
    );
    says(
        &e,
        &["road 'r1'", "lane -2 is absent in laneSection 0", "line 9"],
    );
    // Lane −2 exists in the second section only: −2 is absent in section 0.
    let sections = section(0.0, &lane(1, 3.5), &lane(-1, 3.5))
        + &section(50.0, &lane(1, 3.5), &(lane(-1, 3.5) + &lane(-2, 3.5)));
    assert!(matches!(
        *err_lane(&with(None, Some(&sections)), -2).kind,
        ErrorKind::LaneAbsent {
            lane: -2,
            section: 0,
            ..
        }
    ));
    // No driving lane on the right.
    let lanes = section(
        0.0,
        &lane(1, 3.5),
        &lane_typed(-1, "sidewalk", &width_record(0.0, [2.0, 0.0, 0.0, 0.0])),
    );
    says(
        &err(&with(None, Some(&lanes))),
        &["no lane of type 'driving' on the right side"],
    );
    // A lane with border records only.
    let lanes = section(
        0.0,
        &lane(1, 3.5),
        "          <lane id=\"-1\" type=\"driving\"><border sOffset=\"0\" a=\"3.5\" b=\"0\" c=\"0\" d=\"0\"/></lane>\n",
    );
    says(
        &err(&with(None, Some(&lanes))),
        &["lane -1 in laneSection 0 has no <width> record (<border> is not supported)"],
    );
}

fn lane_problem(xml: &str, lane: i32) -> (LaneProblem, String) {
    let e = err_lane(xml, lane);
    match &*e.kind {
        ErrorKind::Lane { problem, .. } => (problem.clone(), e.to_string()),
        _ => panic!("not a lane error: {e}"),
    }
}

#[test]
fn lane_geometry_errors() {
    // Zero width: the followed lane narrows to 0 at s = 50.
    let w = lane_typed(-1, "driving", &width_record(0.0, [3.5, -0.07, 0.0, 0.0]));
    let (p, msg) = lane_problem(&with(None, Some(&section(0.0, &lane(1, 3.5), &w))), -1);
    assert!(matches!(p, LaneProblem::Narrow { .. }), "{msg}");
    assert!(
        msg.contains("road 'r1'") && msg.contains("zero width"),
        "{msg}"
    );
    // An inner lane of negative width.
    let right =
        lane_typed(-1, "driving", &width_record(0.0, [-1.0, 0.0, 0.0, 0.0])) + &lane(-2, 3.5);
    let (p, _) = lane_problem(&with(None, Some(&section(0.0, &lane(1, 3.5), &right))), -2);
    assert!(matches!(p, LaneProblem::NegativeWidth { lane: -1, .. }));
    // Far from the reference line.
    let lanes = lane_offset(0.0, [2000.0, 0.0, 0.0, 0.0]) + &simple_lanes(&[3.5], &[3.5]);
    assert!(matches!(
        lane_problem(&with(None, Some(&lanes)), -1).0,
        LaneProblem::Offset { .. }
    ));
    // A left lane centre 6 m left of an arc of radius 5 m turning left.
    let arc = geometry(0.0, 0.0, 0.0, 0.0, 20.0, "<arc curvature=\"0.2\"/>");
    let xml = doc(&road("r1", 20.0, &arc, &simple_lanes(&[12.0], &[3.5])));
    let (p, msg) = lane_problem(&xml, 1);
    assert!(
        matches!(p, LaneProblem::BeyondCentreOfCurvature { .. }),
        "{msg}"
    );
    // R = 1.2 m, lane centre 0.5 m inside: radius 0.7 m > the curvature limit.
    let arc = geometry(0.0, 0.0, 0.0, 0.0, 3.0, "<arc curvature=\"0.8333333\"/>");
    let xml = doc(&road("r1", 3.0, &arc, &simple_lanes(&[1.0], &[1.0])));
    assert!(matches!(
        lane_problem(&xml, 1).0,
        LaneProblem::Curvature { .. }
    ));
    // A width that jumps from 3.5 to 3.0 m at sOffset 50.
    let w = width_record(0.0, [3.5, 0.0, 0.0, 0.0]) + &width_record(50.0, [3.0, 0.0, 0.0, 0.0]);
    let lanes = section(0.0, &lane(1, 3.5), &lane_typed(-1, "driving", &w));
    let (p, msg) = lane_problem(&with(None, Some(&lanes)), -1);
    assert!(
        matches!(p, LaneProblem::Jump { jump } if (jump - 0.25).abs() < 1e-12),
        "{msg}"
    );
    assert!(
        msg.contains("s = 50.000") && msg.contains("line 15"),
        "{msg}"
    );
    // Coefficients so large that the width overflows.
    let w = lane_typed(-1, "driving", &width_record(0.0, [3.5, 0.0, 0.0, 1e307]));
    assert!(matches!(
        lane_problem(&with(None, Some(&section(0.0, &lane(1, 3.5), &w))), -1).0,
        LaneProblem::NotFinite
    ));
}

#[test]
fn reference_line_errors() {
    // A paramPoly3 with no tangent at p = 0.
    let cusp = geometry(
        0.0,
        0.0,
        0.0,
        0.0,
        100.0,
        "<paramPoly3 aU=\"0\" bU=\"0\" cU=\"0\" dU=\"100\" aV=\"0\" bV=\"0\" cV=\"0\" dV=\"0\"/>",
    );
    says(&err(&with(Some(&cusp), None)), &["cusp", "road 'r1'"]);
    let short = geometry(
        0.0,
        0.0,
        0.0,
        0.0,
        100.0,
        "<paramPoly3 aU=\"0\" bU=\"90\" cU=\"0\" dU=\"0\" aV=\"0\" bV=\"0\" cV=\"0\" dV=\"0\"/>",
    );
    says(
        &err(&with(Some(&short), None)),
        &["paramPoly3 has arc length 90.000000 m but length=\"100\""],
    );
    let sharp = geometry(
        0.0,
        0.0,
        0.0,
        0.0,
        100.0,
        "<poly3 a=\"0\" b=\"0\" c=\"5\" d=\"0\"/>",
    );
    let e = opendrive::reference_line(&with(Some(&sharp), None), None, SPACING).unwrap_err();
    says(
        &e,
        &["reference line at s = 0.000 m", "curvature 10", "line 6"],
    );
}

#[test]
fn limits_on_work_and_memory() {
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, 1.5] {
        let e = opendrive::lane_centre_line(&with(None, None), None, None, bad).unwrap_err();
        assert!(matches!(*e.kind, ErrorKind::InvalidSpacing { .. }), "{bad}");
    }
    // A 3-record file of a 2e6 m road: refused before any sampling work (at 0.25 m it would
    // need 8e6 samples).
    let long = doc(&road(
        "r1",
        2e6,
        &geometry(0.0, 0.0, 0.0, 0.0, 2e6, "<line/>"),
        &simple_lanes(&[3.5], &[3.5]),
    ));
    let e = err(&long);
    assert!(
        matches!(*e.kind, ErrorKind::TooManySamples { limit: 800_001, .. }),
        "{e}"
    );
    says(
        &e,
        &["needs 8000000 samples, more than the limit of 800001"],
    );
    // A poly3 of 9e7 m (its end is found by integrating its arc length): refused at parsing,
    // before that work, as too long even at the largest spacing.
    let poly = geometry(
        0.0,
        0.0,
        0.0,
        0.0,
        9e7,
        "<poly3 a=\"0\" b=\"0\" c=\"1e-9\" d=\"0\"/>",
    );
    let e = err(&doc(&road("r1", 9e7, &poly, &simple_lanes(&[3.5], &[3.5]))));
    says(
        &e,
        &[
            "road 'r1'",
            "a line of 90000000.0 m at spacing ≤ 1 m needs 90000000 samples",
        ],
    );
    let small = Limits {
        max_samples: 100,
        ..Limits::default()
    };
    let e = opendrive::lane_centre_line_with_limits(&with(None, None), None, None, SPACING, &small)
        .unwrap_err();
    assert!(
        matches!(*e.kind, ErrorKind::TooManySamples { needed, .. } if needed == 401.0),
        "{e}"
    );
    let tiny = Limits {
        max_input_bytes: 100,
        ..Limits::default()
    };
    let e = opendrive::lane_centre_line_with_limits(&with(None, None), None, None, SPACING, &tiny)
        .unwrap_err();
    assert!(
        matches!(*e.kind, ErrorKind::TooLarge { limit: 100, .. }),
        "{e}"
    );
}

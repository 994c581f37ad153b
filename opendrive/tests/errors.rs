//! Broken and unsupported files: every error kind, with the element, the road and the line of the
//! file in the message, and no panic.

mod common;

use common::*;
use opendrive::{ErrorKind, Joint, LaneProblem, Limits};

const SPACING: f64 = 0.25;

fn err(xml: &str) -> opendrive::Error {
    opendrive::lane_centre_line(xml, None, None, SPACING).unwrap_err()
}

fn err_lane(xml: &str, lane: i32) -> opendrive::Error {
    opendrive::lane_centre_line(xml, None, Some(lane), SPACING).unwrap_err()
}

/// A one-road document: a 100 m line (or `geometries`) and one 3.5 m lane each side (or `lanes`).
fn with(geometries: Option<&str>, lanes: Option<&str>) -> String {
    let line = geometry(0.0, 0.0, 0.0, 0.0, 100.0, "<line/>");
    let simple = simple_lanes(&[3.5], &[3.5]);
    doc(&road(
        "r1",
        100.0,
        geometries.unwrap_or(&line),
        lanes.unwrap_or(&simple),
    ))
}

/// Checks the message mentions each of `parts`.
fn says(e: &opendrive::Error, parts: &[&str]) {
    let msg = e.to_string();
    for p in parts {
        assert!(msg.contains(p), "message {msg:?} lacks {p:?}");
    }
}

#[test]
fn not_xml_empty_and_not_opendrive() {
    for text in ["", "  \n\t", "<?xml version=\"1.0\"?>\n<!-- nothing -->\n"] {
        assert!(matches!(*err(text).kind, ErrorKind::Empty), "{text:?}");
    }
    let e = err("this is not XML");
    assert!(matches!(*e.kind, ErrorKind::Xml { .. }));
    says(&e, &["line 1", "not well-formed XML"]);
    let e = err("<OpenDRIVE><header revMajor=\"1\" revMinor=\"6\"/><road id=\"1\"");
    assert!(matches!(*e.kind, ErrorKind::Xml { .. }), "{e}");
    let e = err(
        "<OpenDRIVE>\n<header revMajor=\"1\" revMinor=\"6\"/>\n<road id=\"1\" junction=\"-1\" length=\"1\"><planView></lanes></road></OpenDRIVE>",
    );
    assert!(matches!(*e.kind, ErrorKind::Xml { .. }), "{e}");
    says(&e, &["line 3"]);
    let truncated = with(None, None);
    let e = err(&truncated[..truncated.len() / 2]);
    assert!(matches!(*e.kind, ErrorKind::Xml { .. }), "{e}");
    let e = err(&(with(None, None) + "<OpenDRIVE/>"));
    assert!(matches!(*e.kind, ErrorKind::Xml { .. }), "{e}");
    let e = err("<?xml version=\"1.0\"?>\n<svg width=\"1\"/>");
    assert!(matches!(&*e.kind, ErrorKind::NotOpenDrive { root } if root == "svg"));
    says(&e, &["<svg>", "line 2, column 1"]);
    let e = err(
        "<OpenDRIVE><header revMajor=\"1\" revMinor=\"6\"/><road id=\"1\" junction=\"-1\" length=\"1\" x=\"&bogus;\"/></OpenDRIVE>",
    );
    assert!(matches!(*e.kind, ErrorKind::Xml { .. }), "{e}");
}

#[test]
fn versions_outside_1_4_to_1_7_are_refused() {
    for (major, minor) in [("1", "3"), ("1", "8"), ("2", "0"), ("1", "x")] {
        let xml = with(None, None).replace(
            "revMajor=\"1\" revMinor=\"6\"",
            &format!("revMajor=\"{major}\" revMinor=\"{minor}\""),
        );
        let e = err(&xml);
        assert!(
            matches!(*e.kind, ErrorKind::UnsupportedVersion { .. }),
            "{e}"
        );
        says(&e, &[&format!("version {major}.{minor}"), "line 3"]);
    }
    for minor in ["4", "5", "7"] {
        let xml = with(None, None).replace("revMinor=\"6\"", &format!("revMinor=\"{minor}\""));
        assert!(opendrive::lane_centre_line(&xml, None, None, SPACING).is_ok());
    }
    let xml = with(None, None).replace("  <header revMajor=\"1\" revMinor=\"6\"/>\n", "");
    let e = err(&xml);
    assert!(
        matches!(
            *e.kind,
            ErrorKind::MissingElement {
                element: "header",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn missing_and_unsupported_elements() {
    let no_plan = with(None, None)
        .replace("<planView>", "<elevationProfile>")
        .replace("</planView>", "</elevationProfile>");
    let e = err(&no_plan);
    assert!(
        matches!(
            *e.kind,
            ErrorKind::MissingElement {
                element: "planView",
                ..
            }
        ),
        "{e}"
    );
    says(&e, &["road 'r1'", "<road> has no <planView>"]);
    let e = err(&with(Some(""), None));
    assert!(
        matches!(
            *e.kind,
            ErrorKind::MissingElement {
                element: "geometry",
                ..
            }
        ),
        "{e}"
    );
    let e = err(&with(Some(&geometry(0.0, 0.0, 0.0, 0.0, 100.0, "")), None));
    assert!(
        matches!(&*e.kind, ErrorKind::MissingElement { parent, .. } if parent == "geometry"),
        "{e}"
    );
    let e = err(&with(
        Some(&geometry(0.0, 0.0, 0.0, 0.0, 100.0, "<clothoid a=\"1\"/>")),
        None,
    ));
    assert!(
        matches!(&*e.kind, ErrorKind::UnsupportedElement { element, .. } if element == "clothoid")
    );
    says(&e, &["<clothoid> in <geometry>", "road 'r1'", "line 6"]);
    let inc =
        geometry(0.0, 0.0, 0.0, 0.0, 100.0, "<line/>") + "      <include file=\"more.xodr\"/>\n";
    let e = err(&with(Some(&inc), None));
    says(&e, &["<include> in <planView>"]);
    let lanes = simple_lanes(&[3.5], &[3.5]).replace("<left>", "<left><foo/>");
    says(&err(&with(None, Some(&lanes))), &["<foo> in <left>"]);
    // No lanes at all: fine for the reference line, an error for a lane.
    let xml = with(None, None);
    let start = xml.find("    <lanes>").unwrap();
    let end = xml.find("</lanes>\n").unwrap() + 9;
    let no_lanes = format!("{}{}", &xml[..start], &xml[end..]);
    assert!(opendrive::reference_line(&no_lanes, None, SPACING).is_ok());
    let e = err(&no_lanes);
    assert!(
        matches!(
            *e.kind,
            ErrorKind::MissingElement {
                element: "lanes",
                ..
            }
        ),
        "{e}"
    );
    let e = err(&with(None, Some("")));
    assert!(
        matches!(
            *e.kind,
            ErrorKind::MissingElement {
                element: "laneSection",
                ..
            }
        ),
        "{e}"
    );
    // Elevation, superelevation, objects, user data: ignored.
    let extra = with(None, None).replace(
        "    <lanes>",
        "    <elevationProfile><elevation s=\"0\" a=\"1\" b=\"0\" c=\"0\" d=\"0\"/></elevationProfile>\n    <lateralProfile><superelevation s=\"0\" a=\"0.1\" b=\"0\" c=\"0\" d=\"0\"/></lateralProfile>\n    <objects/><userData><x/></userData>\n    <lanes>",
    );
    assert!(opendrive::lane_centre_line(&extra, None, None, SPACING).is_ok());
}

#[test]
fn duplicate_elements() {
    let two = geometry(0.0, 0.0, 0.0, 0.0, 100.0, "<line/><arc curvature=\"0.1\"/>");
    says(
        &err(&with(Some(&two), None)),
        &["<geometry> has more than one <arc>"],
    );
    let xml = with(None, None).replace("    <lanes>", "    <planView></planView>\n    <lanes>");
    says(&err(&xml), &["<road> has more than one <planView>"]);
    let lanes = section(0.0, &lane(1, 3.5), &(lane(-1, 3.5) + &lane(-1, 3.0)));
    says(
        &err(&with(None, Some(&lanes))),
        &["<laneSection> has more than one <lane>"],
    );
    let xml = with(None, None).replace(
        "<OpenDRIVE>\n",
        "<OpenDRIVE>\n<header revMajor=\"1\" revMinor=\"6\"/>\n",
    );
    says(&err(&xml), &["more than one <header>"]);
}

#[test]
fn attributes_missing_malformed_or_out_of_range() {
    let g = |attrs: &str| {
        with(
            Some(&format!("      <geometry {attrs}><line/></geometry>\n")),
            None,
        )
    };
    let e = err(&g("s=\"0\" x=\"0\" y=\"0\" length=\"100\""));
    assert!(
        matches!(
            *e.kind,
            ErrorKind::MissingAttribute {
                attribute: "hdg",
                ..
            }
        ),
        "{e}"
    );
    says(
        &e,
        &[
            "<geometry> has no attribute 'hdg'",
            "road 'r1'",
            "line 6, column 7",
        ],
    );
    for bad in ["1,5", "NaN", "inf", "", "-infinity", "0x10"] {
        let e = err(&g(&format!(
            "s=\"0\" x=\"{bad}\" y=\"0\" hdg=\"0\" length=\"100\""
        )));
        assert!(
            matches!(*e.kind, ErrorKind::BadNumber { attribute: "x", .. }),
            "{bad}: {e}"
        );
        says(&e, &[&format!("x=\"{bad}\""), "not a finite number"]);
    }
    for (attrs, name) in [
        ("s=\"0\" x=\"0\" y=\"0\" hdg=\"0\" length=\"-1\"", "length"),
        ("s=\"0\" x=\"0\" y=\"0\" hdg=\"0\" length=\"0\"", "length"),
        ("s=\"0\" x=\"1e150\" y=\"0\" hdg=\"0\" length=\"100\"", "x"),
        ("s=\"-5\" x=\"0\" y=\"0\" hdg=\"0\" length=\"100\"", "s"),
        (
            "s=\"0\" x=\"0\" y=\"0\" hdg=\"1e300\" length=\"100\"",
            "hdg",
        ),
    ] {
        let e = err(&g(attrs));
        assert!(
            matches!(*e.kind, ErrorKind::OutOfRange { attribute, .. } if attribute == name),
            "{e}"
        );
    }
    let arc = geometry(0.0, 0.0, 0.0, 0.0, 100.0, "<arc curvature=\"2\"/>");
    says(
        &err(&with(Some(&arc), None)),
        &["<arc curvature=\"2\">: must be in [-1, 1] 1/m"],
    );
    let lanes = section(
        0.0,
        &lane(1, 3.5),
        "          <lane id=\"-1\" type=\"driving\"><width sOffset=\"0\" a=\"3.5\" b=\"0\" c=\"0\"/></lane>\n",
    );
    says(
        &err(&with(None, Some(&lanes))),
        &["<width> has no attribute 'd'"],
    );
    let lanes = section(
        0.0,
        &lane(1, 3.5),
        "          <lane id=\"-1\"><width sOffset=\"0\" a=\"3.5\" b=\"0\" c=\"0\" d=\"0\"/></lane>\n",
    );
    says(
        &err(&with(None, Some(&lanes))),
        &["<lane> has no attribute 'type'"],
    );
    let xml = with(None, None).replace("road id=\"r1\" ", "road ");
    says(&err(&xml), &["<road> has no attribute 'id'"]);
}

#[test]
fn values_of_the_wrong_kind() {
    let lanes = simple_lanes(&[3.5], &[3.5]).replace("lane id=\"-1\"", "lane id=\"-1.5\"");
    says(
        &err(&with(None, Some(&lanes))),
        &["<lane id=\"-1.5\">: expected an integer"],
    );
    let lanes = simple_lanes(&[3.5], &[3.5]).replace("lane id=\"-1\"", "lane id=\"2\"");
    says(
        &err(&with(None, Some(&lanes))),
        &["<lane id=\"2\">: expected a negative id in <right>"],
    );
    let xml = with(None, None).replace("junction=\"-1\"", "junction=\"-1\" rule=\"XYZ\"");
    says(&err(&xml), &["rule=\"XYZ\"", "RHT or LHT"]);
    let pp = geometry(
        0.0,
        0.0,
        0.0,
        0.0,
        100.0,
        "<paramPoly3 aU=\"0\" bU=\"100\" cU=\"0\" dU=\"0\" aV=\"0\" bV=\"0\" cV=\"0\" dV=\"0\" pRange=\"meters\"/>",
    );
    says(
        &err(&with(Some(&pp), None)),
        &["pRange=\"meters\"", "arcLength or normalized"],
    );
}

#[test]
fn road_selection() {
    let junction_only = with(None, None).replace("junction=\"-1\"", "junction=\"4\"");
    assert!(matches!(*err(&junction_only).kind, ErrorKind::NoRoad));
    let e = opendrive::lane_centre_line(&junction_only, Some("r1"), None, SPACING).unwrap_err();
    says(
        &e,
        &["road 'r1'", "connecting road of junction '4'", "line 4"],
    );
    let e = opendrive::lane_centre_line(&with(None, None), Some("r2"), None, SPACING).unwrap_err();
    assert_eq!(
        e.to_string(),
        "OpenDRIVE: no road with id 'r2' (the file has 1 roads: 'r1')"
    );
    let body = road(
        "r1",
        100.0,
        &geometry(0.0, 0.0, 0.0, 0.0, 100.0, "<line/>"),
        &simple_lanes(&[3.5], &[3.5]),
    );
    let e = err(&doc(&format!("{body}{body}")));
    assert!(matches!(*e.kind, ErrorKind::DuplicateRoad));
    says(&e, &["road 'r1'", "line 20", "two roads have this id"]);
}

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
    says(&e, &["reference line at s = 0.000 m", "curvature 10"]);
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

#[test]
fn files_too_large_unreadable_or_not_utf8() {
    let dir = std::env::temp_dir().join(format!("opendrive-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let big = dir.join("big.xodr");
    std::fs::write(&big, with(None, None)).unwrap();
    let tiny = Limits {
        max_input_bytes: 64,
        ..Limits::default()
    };
    let e = opendrive::read_file(&big, &tiny).unwrap_err();
    assert!(
        matches!(*e.kind, ErrorKind::TooLarge { limit: 64, .. }),
        "{e}"
    );
    assert!(opendrive::read_file(&big, &Limits::default()).is_ok());
    let latin1 = dir.join("latin1.xodr");
    std::fs::write(&latin1, b"<OpenDRIVE name=\"Stra\xdfe\"/>").unwrap();
    let e = opendrive::read_file(&latin1, &Limits::default()).unwrap_err();
    assert!(matches!(*e.kind, ErrorKind::NotUtf8 { byte: 21 }), "{e}");
    let e = opendrive::read_lane_centre_line(&dir.join("missing.xodr"), None, None, SPACING)
        .unwrap_err();
    assert!(matches!(*e.kind, ErrorKind::Io { .. }));
    says(&e, &["missing.xodr"]);
    // A byte-order mark, as editors write it, is accepted.
    let bom = format!("\u{feff}{}", with(None, None));
    assert!(opendrive::lane_centre_line(&bom, None, None, SPACING).is_ok());
    std::fs::remove_dir_all(&dir).unwrap();
}

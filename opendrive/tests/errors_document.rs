//! Broken and unsupported documents: not XML, empty, not OpenDRIVE, versions, missing,
//! unsupported and duplicate elements, attributes and values, road selection, files; each error
//! names the element, the road and the line of the file, and nothing panics.

mod common;

use common::broken::*;
use common::*;
use opendrive::{ErrorKind, Limits};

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
    // A road without `junction` first: the default cannot skip or take it; asked for by id, the
    // other road is followed.
    let other = body.replace("id=\"r1\" junction=\"-1\"", "id=\"r0\"");
    let xml = doc(&format!("{other}{body}"));
    says(
        &err(&xml),
        &["road 'r0'", "<road> has no attribute 'junction'", "line 4"],
    );
    assert!(opendrive::lane_centre_line(&xml, Some("r1"), None, SPACING).is_ok());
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

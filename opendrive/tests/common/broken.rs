//! Helpers of the broken-file tests: a small valid document to break, and error checks.
#![allow(dead_code)]

use super::{doc, geometry, road, simple_lanes};

/// Spacing of the broken-file tests \[m\].
pub const SPACING: f64 = 0.25;

/// The error of following the default lane of the default road.
pub fn err(xml: &str) -> opendrive::Error {
    opendrive::lane_centre_line(xml, None, None, SPACING).unwrap_err()
}

/// The error of following `lane` of the default road.
pub fn err_lane(xml: &str, lane: i32) -> opendrive::Error {
    opendrive::lane_centre_line(xml, None, Some(lane), SPACING).unwrap_err()
}

/// A one-road document: a 100 m line (or `geometries`) and one 3.5 m lane each side (or `lanes`).
pub fn with(geometries: Option<&str>, lanes: Option<&str>) -> String {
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
pub fn says(e: &opendrive::Error, parts: &[&str]) {
    let msg = e.to_string();
    for p in parts {
        assert!(msg.contains(p), "message {msg:?} lacks {p:?}");
    }
}

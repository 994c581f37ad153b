//! The messages of the reader's errors: the road and the location first, then what is wrong,
//! naming the element and attribute and the value found.

use super::{Error, ErrorKind, Joint, LaneProblem, Location};
use std::fmt;

impl fmt::Display for LaneProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LaneProblem::Narrow { width } => write!(
                f,
                "the lane has width {width:.6} m (zero width; need at least {} m)",
                crate::MIN_LANE_WIDTH
            ),
            LaneProblem::NegativeWidth { lane, width } => {
                write!(f, "inner lane {lane} has negative width {width:.6} m")
            }
            LaneProblem::Offset { offset } => write!(
                f,
                "the lane centre is {offset:.3} m from the reference line (limit {} m)",
                crate::MAX_LANE_OFFSET
            ),
            LaneProblem::BeyondCentreOfCurvature { offset, curvature } => write!(
                f,
                "the lane centre (offset {offset:.3} m) lies beyond the reference line's centre \
                 of curvature (curvature {curvature:.6} 1/m, radius {:.3} m)",
                1.0 / curvature.abs()
            ),
            LaneProblem::Curvature { curvature } => write!(
                f,
                "the lane centre line has curvature {curvature:.6} 1/m (limit {} 1/m)",
                crate::MAX_CURVATURE
            ),
            LaneProblem::Jump { jump } => write!(
                f,
                "the lane centre jumps sideways by {jump:.4} m (laneOffset or lane widths are \
                 discontinuous; tolerance {} m)",
                crate::JOINT_TOLERANCE
            ),
            LaneProblem::NotFinite => write!(f, "a computed value is not finite"),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "OpenDRIVE")?;
        if let Some(r) = &self.road {
            write!(f, " road '{r}'")?;
        }
        if let Some(Location { line, column }) = self.at {
            write!(f, " (line {line}, column {column})")?;
        }
        write!(f, ": ")?;
        match &*self.kind {
            ErrorKind::Io { file, message } => write!(f, "cannot read '{file}': {message}"),
            ErrorKind::TooLarge { bytes, limit } => {
                write!(
                    f,
                    "input of {bytes} bytes exceeds the limit of {limit} bytes"
                )
            }
            ErrorKind::NotUtf8 { byte } => {
                write!(f, "not UTF-8 text (invalid byte at offset {byte})")
            }
            ErrorKind::Empty => write!(f, "empty input (no root element)"),
            ErrorKind::Xml { message } => write!(f, "not well-formed XML: {message}"),
            ErrorKind::NotOpenDrive { root } => {
                write!(f, "root element is <{root}>, expected <OpenDRIVE>")
            }
            ErrorKind::UnsupportedVersion { major, minor } => write!(
                f,
                "version {major}.{minor} is not supported (supported: 1.4 to 1.7)"
            ),
            ErrorKind::MissingElement { element, parent } => {
                write!(f, "<{parent}> has no <{element}>")
            }
            ErrorKind::UnsupportedElement { element, parent } => write!(
                f,
                "<{element}> in <{parent}> is not supported (it would change the geometry)"
            ),
            ErrorKind::DuplicateElement { element, parent } => {
                write!(f, "<{parent}> has more than one <{element}>")
            }
            ErrorKind::MissingAttribute { element, attribute } => {
                write!(f, "<{element}> has no attribute '{attribute}'")
            }
            ErrorKind::BadNumber {
                element,
                attribute,
                text,
            } => write!(f, "<{element} {attribute}=\"{text}\">: not a finite number"),
            ErrorKind::OutOfRange {
                element,
                attribute,
                value,
                range,
            } => write!(f, "<{element} {attribute}=\"{value}\">: must be {range}"),
            ErrorKind::BadValue {
                element,
                attribute,
                text,
                expected,
            } => write!(f, "<{element} {attribute}=\"{text}\">: expected {expected}"),
            ErrorKind::NoRoad => write!(f, "the file has no road outside junctions"),
            ErrorKind::UnknownRoad { id, known, count } => {
                write!(f, "no road with id '{id}' (the file has {count} roads")?;
                if !known.is_empty() {
                    write!(f, ": '{}'", known.join("', '"))?;
                    if *count > known.len() {
                        write!(f, ", …")?;
                    }
                }
                write!(f, ")")
            }
            ErrorKind::DuplicateRoad => write!(f, "two roads have this id"),
            ErrorKind::JunctionRoad { junction } => write!(
                f,
                "the road is a connecting road of junction '{junction}'; junctions are not \
                 followed (choose a road with junction=\"-1\")"
            ),
            ErrorKind::GeometryJoint {
                index,
                joint,
                amount,
            } => {
                let what = match joint {
                    Joint::Gap => "leaves an s gap of",
                    Joint::Overlap => "overlaps the previous one in s by",
                    Joint::Position => "starts away from the previous one's end by",
                    Joint::Heading => {
                        "starts at a heading differing from the previous one's end by"
                    }
                };
                let unit = if *joint == Joint::Heading { "rad" } else { "m" };
                let tol = if *joint == Joint::Heading {
                    crate::HEADING_TOLERANCE
                } else {
                    crate::JOINT_TOLERANCE
                };
                write!(
                    f,
                    "planView geometry {index} {what} {amount:.6} {unit} (tolerance {tol} {unit})"
                )
            }
            ErrorKind::RoadLength {
                attribute,
                plan_view,
            } => write!(
                f,
                "length=\"{attribute}\" differs from the planView length {plan_view:.6} m by more \
                 than {} m",
                crate::JOINT_TOLERANCE
            ),
            ErrorKind::Order { element, what } => write!(f, "<{element}>: {what}"),
            ErrorKind::LaneZero => write!(
                f,
                "lane 0 is the centre lane (no width); choose a lane id < 0 (right) or > 0 (left)"
            ),
            ErrorKind::NoDrivingLane { side } => write!(
                f,
                "no lane of type 'driving' on the {side} side in every lane section; give a lane id"
            ),
            ErrorKind::LaneAbsent { lane, section, s } => {
                write!(
                    f,
                    "lane {lane} is absent in laneSection {section} (s = {s} m)"
                )
            }
            ErrorKind::NoWidth { lane, section } => write!(
                f,
                "lane {lane} in laneSection {section} has no <width> record (<border> is not supported)"
            ),
            ErrorKind::Lane { lane, s, problem } => {
                write!(f, "lane {lane} at s = {s:.3} m: {problem}")
            }
            ErrorKind::Reference { s, what } => {
                write!(f, "reference line at s = {s:.3} m: {what}")
            }
            ErrorKind::TooManySamples {
                needed,
                limit,
                length,
                spacing,
            } => write!(
                f,
                "a line of {length:.1} m at spacing ≤ {spacing} m needs {needed:.0} samples, more \
                 than the limit of {limit}"
            ),
            ErrorKind::Allocation { bytes, what } => {
                write!(f, "cannot allocate {bytes} bytes for {what}")
            }
            ErrorKind::InvalidSpacing { value } => write!(
                f,
                "maximum sample spacing {value} m is not in (0, {}] m",
                crate::MAX_SPACING
            ),
        }
    }
}

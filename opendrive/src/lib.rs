//! OpenDRIVE (`.xodr`, versions 1.4–1.7) roads as paths: reads one road of a file and returns
//! the centre line of one of its lanes as dense samples (s, x, y, ψ, ρ), the form of
//! `control::Path`.
//!
//! ```
//! let xml = r#"<OpenDRIVE><header revMajor="1" revMinor="6"/>
//!   <road id="7" junction="-1" length="100"><planView>
//!     <geometry s="0" x="0" y="0" hdg="0" length="100"><line/></geometry></planView>
//!   <lanes><laneSection s="0"><center><lane id="0" type="none"/></center>
//!     <right><lane id="-1" type="driving"><width sOffset="0" a="3.5" b="0" c="0" d="0"/></lane></right>
//!   </laneSection></lanes></road></OpenDRIVE>"#;
//! let line = opendrive::lane_centre_line(xml, None, None, 0.25).unwrap();
//! assert_eq!((line.road_id.as_str(), line.lane_id, line.reversed), ("7", -1, false));
//! assert!((line.samples[0].y + 1.75).abs() < 1e-12); // half a lane right of the reference line
//! ```
//!
//! What is read (see `docs/opendrive.md`): `planView` geometries `line`, `arc`, `spiral`,
//! `poly3`, `paramPoly3`; `lanes` with `laneOffset`, `laneSection`s and lane `width` records.
//! Elevation, superelevation, lateral shape, road marks, objects and signals do not change the
//! plan-view line and are ignored; `<border>` lane records, and any other element inside
//! `planView`, `geometry`, `lanes` or `laneSection`, are refused. Junctions are not followed.
//!
//! Conventions: the lane centre of lane L at station s is the reference line offset along its
//! left normal by laneOffset(s) ± (Σ widths of the lanes between 0 and L + ½ width of L), + for
//! left lanes (L > 0), − for right lanes. Driving direction: with right-hand traffic (`rule`
//! absent or `RHT`) right lanes run along increasing s and left lanes against it (their line is
//! reversed); with `rule="LHT"` the other way round. The default lane is the lane on the traffic
//! side farthest from the centre that has type `driving` in every lane section (the rightmost
//! driving lane in right-hand traffic); the default road is the first road outside junctions.
#![forbid(unsafe_code)]

mod attrs;
mod error;
mod geometry;
mod lanes;
mod model;
mod parse;
mod quad;
mod road;
mod sample;

pub use error::{Error, ErrorKind, Joint, LaneProblem, Location};
pub use geometry::{Limit, Pose};
pub use road::Road;

use std::f64::consts::PI;
use std::io::Read;

/// Largest accepted maximum sample spacing \[m\] (the controller's path interpolation wants
/// samples ≤ 1 m apart).
pub const MAX_SPACING: f64 = 1.0;
/// Largest gap or overlap in s, and largest distance, between the end of one geometry and the
/// start of the next, and largest sideways jump of a lane centre \[m\].
pub const JOINT_TOLERANCE: f64 = 0.01;
/// Largest heading difference between the end of one geometry and the start of the next \[rad\].
pub const HEADING_TOLERANCE: f64 = 0.01;
/// Largest |curvature| of an arc, spiral, sampled reference line or lane centre line \[1/m\]
/// (radius ≥ 1 m).
pub const MAX_CURVATURE: f64 = 1.0;
/// Largest |x|, |y|, s and length accepted \[m\].
pub const MAX_COORDINATE: f64 = 1e8;
/// Largest |hdg| accepted \[rad\].
pub const MAX_HEADING: f64 = 1e4;
/// Smallest width of the followed lane \[m\]: narrower is a lane of zero width.
pub const MIN_LANE_WIDTH: f64 = 0.01;
/// Largest distance of a lane centre from the reference line \[m\].
pub const MAX_LANE_OFFSET: f64 = 1000.0;

/// Bounds on the work and memory one call may take.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Largest input accepted \[bytes\] (default 256 MiB).
    pub max_input_bytes: usize,
    /// Largest number of samples returned (default 800 001: a 200 km line at 0.25 m, 38 MB).
    pub max_samples: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_input_bytes: 256 << 20,
            max_samples: 800_001,
        }
    }
}

/// One sample of a line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Arc length along the line from its start, in the driving direction \[m\].
    pub s: f64,
    /// Position x \[m\].
    pub x: f64,
    /// Position y \[m\].
    pub y: f64,
    /// Heading ψ \[rad\], unwrapped (continuous along the line).
    pub psi: f64,
    /// Curvature ρ \[1/m\], > 0 turning left in the driving direction.
    pub kappa: f64,
    /// Station s of the road's reference line at this sample \[m\].
    pub s_road: f64,
}

/// A sampled line of one road.
#[derive(Debug, Clone, PartialEq)]
pub struct LaneLine {
    /// Id of the road, as written in the file.
    pub road_id: String,
    /// Lane id followed (0 for the reference line).
    pub lane_id: i32,
    /// Whether the line runs against increasing station s.
    pub reversed: bool,
    /// The samples, spaced equally in arc length on each piece between breakpoints, ≤ the
    /// requested spacing; every geometry joint and lane record start is a sample.
    pub samples: Vec<Sample>,
}

impl LaneLine {
    /// Length of the line \[m\].
    pub fn length(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.s)
    }
}

/// Wraps an angle to (−π, π\].
pub fn wrap_angle(a: f64) -> f64 {
    let w = a.rem_euclid(2.0 * PI);
    if w > PI { w - 2.0 * PI } else { w }
}

/// The centre line of lane `lane` of road `road` in OpenDRIVE text `xml`, sampled at ≤
/// `max_spacing` metres (default [`Limits`]). `None` selects the default road or lane (see the
/// crate documentation).
pub fn lane_centre_line(
    xml: &str,
    road: Option<&str>,
    lane: Option<i32>,
    max_spacing: f64,
) -> Result<LaneLine, Error> {
    lane_centre_line_with_limits(xml, road, lane, max_spacing, &Limits::default())
}

/// [`lane_centre_line`] with explicit limits.
pub fn lane_centre_line_with_limits(
    xml: &str,
    road: Option<&str>,
    lane: Option<i32>,
    max_spacing: f64,
    limits: &Limits,
) -> Result<LaneLine, Error> {
    Road::parse_with_limits(xml, road, limits)?.lane_centre_line(lane, max_spacing, limits)
}

/// The reference line (lane id 0, along increasing s) of road `road`, sampled at ≤ `max_spacing`.
pub fn reference_line(xml: &str, road: Option<&str>, max_spacing: f64) -> Result<LaneLine, Error> {
    let limits = Limits::default();
    Road::parse_with_limits(xml, road, &limits)?.reference_line(max_spacing, &limits)
}

/// Reads an OpenDRIVE file as text: refuses files larger than `limits.max_input_bytes` (before
/// reading them) and files that are not UTF-8.
pub fn read_file(file: &std::path::Path, limits: &Limits) -> Result<String, Error> {
    let io = |e: std::io::Error| {
        Error::new(ErrorKind::Io {
            file: file.display().to_string(),
            message: e.to_string(),
        })
    };
    let f = std::fs::File::open(file).map_err(io)?;
    let limit = limits.max_input_bytes as u64;
    let size = f.metadata().map_err(io)?.len();
    if size > limit {
        return Err(Error::new(ErrorKind::TooLarge { bytes: size, limit }));
    }
    let mut bytes = Vec::new();
    bytes.try_reserve_exact(size as usize).map_err(|_| {
        Error::new(ErrorKind::Allocation {
            bytes: size as usize,
            what: "the file's contents",
        })
    })?;
    f.take(limit + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(Error::new(ErrorKind::TooLarge {
            bytes: bytes.len() as u64,
            limit,
        }));
    }
    String::from_utf8(bytes).map_err(|e| {
        Error::new(ErrorKind::NotUtf8 {
            byte: e.utf8_error().valid_up_to(),
        })
    })
}

/// [`lane_centre_line`] of an OpenDRIVE file (read with [`read_file`], default limits).
pub fn read_lane_centre_line(
    file: &std::path::Path,
    road: Option<&str>,
    lane: Option<i32>,
    max_spacing: f64,
) -> Result<LaneLine, Error> {
    let limits = Limits::default();
    let text = read_file(file, &limits)?;
    lane_centre_line_with_limits(&text, road, lane, max_spacing, &limits)
}

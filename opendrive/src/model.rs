//! The parts of one `<road>` that shape its lanes, as read from the file (no evaluation yet).

use crate::error::{Error, ErrorKind};

/// A cubic record a + b·ds + c·ds² + d·ds³ starting at `start` (laneOffset: road station s;
/// lane width: `sOffset` from the lane section's start).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Cubic {
    /// Where the record starts \[m\].
    pub start: f64,
    /// Coefficients a, b, c, d.
    pub coef: [f64; 4],
    /// Byte offset of the element in the file.
    pub byte: usize,
}

impl Cubic {
    /// Value, first and second derivative at ds from the record's start.
    pub fn eval(&self, ds: f64) -> [f64; 3] {
        let [a, b, c, d] = self.coef;
        [
            a + ds * (b + ds * (c + ds * d)),
            b + ds * (2.0 * c + 3.0 * ds * d),
            2.0 * c + 6.0 * ds * d,
        ]
    }
}

/// The curve of one `<geometry>` in its local frame (u along `hdg`, v to the left).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum CurveKind {
    /// `<line>`.
    Line,
    /// `<arc curvature>` \[1/m\], > 0 turning left.
    Arc {
        /// Curvature \[1/m\].
        curvature: f64,
    },
    /// `<spiral curvStart curvEnd>`: curvature linear in arc length.
    Spiral {
        /// Curvature at the start \[1/m\].
        start: f64,
        /// Curvature at the end \[1/m\].
        end: f64,
    },
    /// `<poly3 a b c d>`: v(u) = a + b·u + c·u² + d·u³, the geometry length is arc length.
    Poly3 {
        /// Coefficients a, b, c, d.
        coef: [f64; 4],
    },
    /// `<paramPoly3>`: u(p), v(p) cubic, p ∈ \[0, length\] (`arcLength`) or \[0, 1\] (`normalized`).
    ParamPoly3 {
        /// aU, bU, cU, dU.
        u: [f64; 4],
        /// aV, bV, cV, dV.
        v: [f64; 4],
        /// `pRange="normalized"`.
        normalized: bool,
    },
}

/// One `<geometry>` element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GeometryRecord {
    /// Start station s \[m\].
    pub s: f64,
    /// Start of the local frame, x \[m\].
    pub x: f64,
    /// Start of the local frame, y \[m\].
    pub y: f64,
    /// Heading of the local frame \[rad\].
    pub hdg: f64,
    /// Length along the reference line \[m\].
    pub length: f64,
    /// The curve.
    pub kind: CurveKind,
    /// Byte offset of the `<geometry>` element.
    pub byte: usize,
}

/// One `<lane>` of a lane section (left or right; the centre lane is not kept).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LaneRecord {
    /// Lane id (> 0 left, < 0 right).
    pub id: i32,
    /// The `type` attribute (`driving`, `shoulder`, …).
    pub lane_type: String,
    /// `<width>` records in file order.
    pub widths: Vec<Cubic>,
    /// Byte offset of the `<lane>` element.
    pub byte: usize,
}

/// One `<laneSection>`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SectionRecord {
    /// Start station s \[m\].
    pub s: f64,
    /// Left and right lanes.
    pub lanes: Vec<LaneRecord>,
    /// Byte offset of the `<laneSection>` element.
    pub byte: usize,
}

impl SectionRecord {
    /// The lane with this id.
    pub fn lane(&self, id: i32) -> Option<&LaneRecord> {
        self.lanes.iter().find(|l| l.id == id)
    }
}

/// The selected `<road>`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RoadRecord {
    /// The `id` attribute.
    pub id: String,
    /// The `length` attribute \[m\].
    pub length: f64,
    /// `rule="LHT"` (left-hand traffic); RHT when absent.
    pub left_hand_traffic: bool,
    /// `<planView>` geometries in file order.
    pub geometries: Vec<GeometryRecord>,
    /// `<laneOffset>` records in file order.
    pub lane_offsets: Vec<Cubic>,
    /// `<laneSection>`s in file order.
    pub sections: Vec<SectionRecord>,
    /// Whether the road has a `<lanes>` element.
    pub has_lanes: bool,
    /// Byte offset of the `<road>` element.
    pub byte: usize,
}

/// Pushes onto `v`, turning an allocation failure into [`ErrorKind::Allocation`].
pub(crate) fn push<T>(v: &mut Vec<T>, item: T, what: &'static str) -> Result<(), Error> {
    if v.len() == v.capacity() {
        let extra = v.len().max(4);
        v.try_reserve(extra).map_err(|_| {
            Error::new(ErrorKind::Allocation {
                bytes: (v.len() + extra).saturating_mul(std::mem::size_of::<T>()),
                what,
            })
        })?;
    }
    v.push(item);
    Ok(())
}

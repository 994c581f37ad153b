//! Errors of the reader: what is wrong, in which road, and where in the file (line and column).
//! The messages are in `display.rs`.

mod display;

/// A position in the input text: 1-based line and column (the column counts characters).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    /// 1-based line number.
    pub line: usize,
    /// 1-based column, in characters.
    pub column: usize,
}

impl Location {
    /// The location of byte offset `byte` in `text` (clamped to the text's end).
    pub fn of_byte(text: &str, byte: usize) -> Location {
        let mut end = byte.min(text.len());
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        let head = &text[..end];
        let line = head.bytes().filter(|&b| b == b'\n').count() + 1;
        let line_start = head.rfind('\n').map_or(0, |i| i + 1);
        let column = head[line_start..].chars().count() + 1;
        Location { line, column }
    }
}

/// Why a lane centre line cannot be built at some station s (see [`ErrorKind::Lane`]).
#[derive(Debug, Clone, PartialEq)]
pub enum LaneProblem {
    /// The selected lane is narrower than [`crate::MIN_LANE_WIDTH`] (zero width).
    Narrow {
        /// Width of the selected lane \[m\].
        width: f64,
    },
    /// A lane between the centre lane and the selected one has a negative width.
    NegativeWidth {
        /// Id of the lane with the negative width.
        lane: i32,
        /// Its width \[m\].
        width: f64,
    },
    /// The lateral offset of the lane centre from the reference line exceeds
    /// [`crate::MAX_LANE_OFFSET`].
    Offset {
        /// Offset t \[m\] (> 0 left of the reference line).
        offset: f64,
    },
    /// The lane centre lies on or beyond the reference line's centre of curvature
    /// (1 − t·κ ≤ 0: the offset curve would have a cusp or run backwards).
    BeyondCentreOfCurvature {
        /// Offset t \[m\].
        offset: f64,
        /// Reference-line curvature κ \[1/m\].
        curvature: f64,
    },
    /// The lane centre line's curvature exceeds [`crate::MAX_CURVATURE`].
    Curvature {
        /// Curvature of the lane centre line \[1/m\].
        curvature: f64,
    },
    /// The lane centre jumps sideways (laneOffset or widths discontinuous) by more than
    /// [`crate::JOINT_TOLERANCE`].
    Jump {
        /// Size of the jump \[m\].
        jump: f64,
    },
    /// A computed value is NaN or infinite (coefficients too large).
    NotFinite,
}

/// Which continuity condition between two consecutive `<geometry>` elements fails.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Joint {
    /// The next geometry's `s` is beyond the end of this one (s gap).
    Gap,
    /// The next geometry's `s` is before the end of this one (s overlap).
    Overlap,
    /// The next geometry's start point is away from this one's end point.
    Position,
    /// The next geometry's start heading differs from this one's end heading (a corner).
    Heading,
}

/// What went wrong (the road and the location are in [`Error`]).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The file could not be read.
    Io {
        /// File name as given.
        file: String,
        /// The operating system's message.
        message: String,
    },
    /// The input is larger than [`crate::Limits::max_input_bytes`].
    TooLarge {
        /// Size of the input \[bytes\].
        bytes: u64,
        /// The limit \[bytes\].
        limit: u64,
    },
    /// The file is not UTF-8 text.
    NotUtf8 {
        /// Byte offset of the first invalid byte.
        byte: usize,
    },
    /// The input is empty or holds only white space, comments or declarations.
    Empty,
    /// The input is not well-formed XML.
    Xml {
        /// The XML parser's message.
        message: String,
    },
    /// The root element is not `<OpenDRIVE>`.
    NotOpenDrive {
        /// Name of the root element found.
        root: String,
    },
    /// `revMajor.revMinor` in `<header>` is outside 1.4–1.7.
    UnsupportedVersion {
        /// `revMajor` as written.
        major: String,
        /// `revMinor` as written.
        minor: String,
    },
    /// A required element is missing.
    MissingElement {
        /// The element (or alternatives) that was looked for.
        element: &'static str,
        /// The element it should be in.
        parent: String,
    },
    /// An element that would change the geometry is not supported.
    UnsupportedElement {
        /// The element found.
        element: String,
        /// The element it is in.
        parent: String,
    },
    /// An element that may occur once occurs twice.
    DuplicateElement {
        /// The repeated element.
        element: String,
        /// The element it is in.
        parent: String,
    },
    /// A required attribute is missing.
    MissingAttribute {
        /// The element.
        element: String,
        /// The attribute.
        attribute: &'static str,
    },
    /// An attribute that should be a finite number is not one (malformed, NaN, inf).
    BadNumber {
        /// The element.
        element: String,
        /// The attribute.
        attribute: &'static str,
        /// The text found.
        text: String,
    },
    /// A numeric attribute is outside the range this reader accepts.
    OutOfRange {
        /// The element.
        element: String,
        /// The attribute.
        attribute: &'static str,
        /// The value found.
        value: f64,
        /// The accepted range, in words.
        range: &'static str,
    },
    /// An attribute has a value of the wrong kind (not an integer, unknown keyword, …).
    BadValue {
        /// The element.
        element: String,
        /// The attribute.
        attribute: &'static str,
        /// The text found.
        text: String,
        /// What was expected.
        expected: &'static str,
    },
    /// The file has no road outside junctions (needed when no road id is given).
    NoRoad,
    /// No road has the requested id.
    UnknownRoad {
        /// The id asked for.
        id: String,
        /// The first road ids in the file.
        known: Vec<String>,
        /// How many road ids the file has in all.
        count: usize,
    },
    /// Two roads have the requested id.
    DuplicateRoad,
    /// The road is a connecting road inside a junction (junctions are not followed).
    JunctionRoad {
        /// The `junction` attribute of the road.
        junction: String,
    },
    /// Two consecutive `<geometry>` elements do not join.
    GeometryJoint {
        /// 0-based index of the second geometry in `<planView>`.
        index: usize,
        /// Which condition fails.
        joint: Joint,
        /// Size of the mismatch \[m or rad\].
        amount: f64,
    },
    /// The road's `length` attribute differs from the length of its `<planView>`.
    RoadLength {
        /// The `length` attribute \[m\].
        attribute: f64,
        /// Sum of the geometry lengths \[m\].
        plan_view: f64,
    },
    /// The records of an element are out of order or do not cover the road.
    Order {
        /// The element (`laneSection`, `width`, `laneOffset`).
        element: &'static str,
        /// What is wrong.
        what: String,
    },
    /// Lane id 0 was requested (the centre lane has no width and is not driven).
    LaneZero,
    /// No lane id was given and no lane of type `driving` exists on the traffic side in every
    /// lane section.
    NoDrivingLane {
        /// `right` or `left`: the side that was searched.
        side: &'static str,
    },
    /// The lane (or a lane between it and the centre) is missing in a lane section.
    LaneAbsent {
        /// The missing lane id.
        lane: i32,
        /// 0-based index of the lane section.
        section: usize,
        /// Start s of the lane section \[m\].
        s: f64,
    },
    /// A lane that is needed has no `<width>` record (`<border>` is not supported).
    NoWidth {
        /// The lane id.
        lane: i32,
        /// 0-based index of the lane section.
        section: usize,
    },
    /// The lane centre line cannot be built at station s.
    Lane {
        /// The selected lane id.
        lane: i32,
        /// Road station s \[m\].
        s: f64,
        /// What is wrong.
        problem: LaneProblem,
    },
    /// The reference line is unusable at station s (a cusp, too high a curvature, a value that
    /// is not finite).
    Reference {
        /// Road station s \[m\].
        s: f64,
        /// What is wrong.
        what: String,
    },
    /// More samples would be needed than [`crate::Limits::max_samples`] allows.
    TooManySamples {
        /// Samples needed (estimated from the road length when it is far too many).
        needed: f64,
        /// The limit.
        limit: usize,
        /// Length of the line \[m\].
        length: f64,
        /// The requested maximum spacing \[m\].
        spacing: f64,
    },
    /// An allocation failed.
    Allocation {
        /// Bytes requested.
        bytes: usize,
        /// What the memory was for.
        what: &'static str,
    },
    /// The requested maximum sample spacing is not in (0, [`crate::MAX_SPACING`]\] m.
    InvalidSpacing {
        /// The value given.
        value: f64,
    },
}

/// An error of the reader: what went wrong, the road id concerned (when known) and the
/// location in the file (when one element is to blame).
#[derive(Debug, Clone, PartialEq)]
pub struct Error {
    /// What went wrong (boxed: errors travel through every evaluation's `Result`).
    pub kind: Box<ErrorKind>,
    /// Id of the road concerned, as written in the file.
    pub road: Option<String>,
    /// Line and column of the element to blame.
    pub at: Option<Location>,
    /// Byte offset of the element to blame (turned into `at` before the error is returned).
    pub(crate) byte: Option<usize>,
}

impl Error {
    /// An error without road or location.
    pub(crate) fn new(kind: ErrorKind) -> Error {
        Error {
            kind: Box::new(kind),
            road: None,
            at: None,
            byte: None,
        }
    }

    /// An error about `road`, blamed on the element starting at byte offset `byte`.
    pub(crate) fn at(kind: ErrorKind, road: Option<&str>, byte: Option<usize>) -> Error {
        Error {
            kind: Box::new(kind),
            road: road.map(str::to_string),
            at: None,
            byte,
        }
    }

    /// Fills `at` from the byte offset.
    pub(crate) fn locate(mut self, text: &str) -> Error {
        if let Some(b) = self.byte {
            self.at = Some(Location::of_byte(text, b));
        }
        self
    }
}

impl std::error::Error for Error {}

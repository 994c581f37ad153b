//! Why a path could not be built or read.

use std::fmt;

use super::MIN_LENGTH;

/// Why a path could not be built or read.
#[derive(Debug, Clone, PartialEq)]
pub enum PathError {
    /// The path specification string was empty.
    EmptySpec,
    /// The CSV file could not be read.
    Io {
        /// File name as given.
        file: String,
        /// The operating system's message.
        message: String,
    },
    /// The CSV text has no header line.
    MissingHeader,
    /// The CSV header lacks a required column.
    MissingColumn {
        /// The column name that was looked for.
        name: &'static str,
        /// The header line as read.
        header: String,
    },
    /// A data line has fewer fields than the header needs.
    WrongFieldCount {
        /// 1-based line number.
        line: usize,
        /// Number of fields needed (up to the last required column).
        expected: usize,
        /// Number of fields found.
        found: usize,
    },
    /// A field is not a finite number.
    Garbled {
        /// 1-based line number.
        line: usize,
        /// Column name.
        column: String,
        /// The text that was not a number.
        text: String,
    },
    /// Too few points or too short a path.
    TooShort {
        /// Number of distinct points found.
        points: usize,
        /// Total length found \[m\].
        length: f64,
    },
    /// Two consecutive points coincide (closer than 1e-6 m).
    DuplicatePoint {
        /// 1-based line number (CSV) or 0-based sample index (in-memory samples) of the second point.
        line: usize,
        /// The repeated x \[m\].
        x: f64,
        /// The repeated y \[m\].
        y: f64,
    },
    /// Consecutive points turn by more than 90°: not a drivable path sampling.
    Reversal {
        /// 1-based line number (CSV) or 0-based sample index of the middle point.
        line: usize,
    },
    /// A sample value is not finite or arc length is not increasing.
    InvalidSample {
        /// Sample index.
        index: usize,
        /// What is wrong.
        what: &'static str,
    },
    /// A path piece has a non-positive or non-finite length or curvature.
    InvalidPiece {
        /// What is wrong.
        what: String,
    },
    /// An OpenDRIVE file could not be read as a path (the reader's message names the road, the
    /// line and column in the file and the element).
    OpenDrive {
        /// File name as given.
        file: String,
        /// The `opendrive` crate's one-line message.
        message: String,
    },
    /// Resampling at [`super::DS_MAX`] would need more than [`super::MAX_SAMPLES`] samples.
    TooManySamples {
        /// Length of the polyline through the points \[m\] (may be infinite).
        length: f64,
        /// Samples it would need (may be infinite).
        samples: f64,
    },
    /// The memory for the samples could not be reserved.
    OutOfMemory {
        /// Samples asked for.
        samples: usize,
        /// Bytes asked for.
        bytes: usize,
    },
}

impl fmt::Display for PathError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PathError::EmptySpec => write!(
                f,
                "path: empty path specification (use \"dlc\", \"ramp\", \"iso3888_2\", \"slalom\", a CSV or an OpenDRIVE .xodr file name)"
            ),
            PathError::Io { file, message } => {
                write!(f, "path: cannot read CSV file '{file}': {message}")
            }
            PathError::MissingHeader => {
                write!(f, "path CSV: no header line (expected e.g. \"x,y\")")
            }
            PathError::MissingColumn { name, header } => {
                write!(f, "path CSV: header '{header}' has no column '{name}'")
            }
            PathError::WrongFieldCount {
                line,
                expected,
                found,
            } => {
                write!(
                    f,
                    "path CSV line {line}: expected at least {expected} fields, found {found}"
                )
            }
            PathError::Garbled { line, column, text } => {
                write!(
                    f,
                    "path CSV line {line}: column '{column}' is not a finite number: '{text}'"
                )
            }
            PathError::TooShort { points, length } => write!(
                f,
                "path: too short ({points} distinct points, {length:.3} m; need at least 3 points and {MIN_LENGTH} m)"
            ),
            PathError::DuplicatePoint { line, x, y } => {
                write!(
                    f,
                    "path: point at line/index {line} repeats the previous point ({x}, {y})"
                )
            }
            PathError::Reversal { line } => {
                write!(
                    f,
                    "path: direction reverses (turn > 90°) at line/index {line}"
                )
            }
            PathError::InvalidSample { index, what } => write!(f, "path: sample {index}: {what}"),
            PathError::InvalidPiece { what } => write!(f, "path piece: {what}"),
            PathError::OpenDrive { file, message } => {
                write!(f, "path: OpenDRIVE file '{file}': {message}")
            }
            PathError::TooManySamples { length, samples } => write!(
                f,
                "path: {length:.6e} m long, it would need {samples:.6e} samples at {} m spacing, more than the limit of {} samples ({} km); split the path",
                super::DS_MAX,
                super::MAX_SAMPLES,
                super::MAX_SAMPLES as f64 * super::DS_MAX / 1000.0
            ),
            PathError::OutOfMemory { samples, bytes } => write!(
                f,
                "path: cannot allocate {bytes} bytes for {samples} samples (the system refused the memory)"
            ),
        }
    }
}

impl std::error::Error for PathError {}

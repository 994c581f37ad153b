//! The ways to make a [`Path`]: the built-in paths and analytic pieces ([`builtin`]), CSV files
//! ([`csv`]) and smooth curves through (x, y) points ([`points`]). [`Path::from_spec`] reads the
//! FMU's `path` parameter.

pub mod builtin;
pub mod csv;
pub mod points;

pub use builtin::{DLC_X_END, DLC_X_START, PathBuilder, RAMP_RADIUS, dlc, ramp};
pub use csv::{CSV_FORMAT, from_csv_file, from_csv_str};

use super::{Path, PathError};

impl Path {
    /// Build a path from a built-in name (`dlc`, `ramp`) or a CSV file name (see [`CSV_FORMAT`]).
    pub fn from_spec(spec: &str) -> Result<Self, PathError> {
        match spec.trim() {
            "" => Err(PathError::EmptySpec),
            "dlc" => Ok(dlc()),
            "ramp" => Ok(ramp()),
            file => from_csv_file(file),
        }
    }
}

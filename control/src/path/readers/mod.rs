//! The ways to make a [`Path`]: the built-in paths and analytic pieces ([`builtin`]), the
//! built-in test-track manoeuvres ([`manoeuvres`]), CSV files ([`csv`]), OpenDRIVE roads
//! ([`xodr`]) and smooth curves through (x, y) points ([`points`]). [`Path::from_spec`] and
//! [`Path::from_spec_in`] read the FMU's `path` parameter (with `road_id`, `lane_id`).

pub mod builtin;
pub mod csv;
pub mod manoeuvres;
pub mod points;
pub mod xodr;

pub use builtin::{DLC_X_END, DLC_X_START, PathBuilder, RAMP_RADIUS, dlc, ramp};
pub use csv::{CSV_FORMAT, from_csv_file, from_csv_str};
pub use manoeuvres::{iso3888_2, slalom};
pub use xodr::{LaneChoice, from_xodr_file, from_xodr_str, is_xodr};

use super::{Path, PathError};

/// The names of the built-in paths, in the order of the `path` parameter's description.
pub const BUILTIN_PATHS: [&str; 4] = ["dlc", "ramp", "iso3888_2", "slalom"];

impl Path {
    /// Build a path from a built-in name ([`BUILTIN_PATHS`]), an OpenDRIVE file (a name ending
    /// in `.xodr`: its default road and lane) or a CSV file name (see [`CSV_FORMAT`]).
    pub fn from_spec(spec: &str) -> Result<Self, PathError> {
        Self::from_spec_in(spec, &LaneChoice::default())
    }

    /// [`Path::from_spec`] with the lane to follow when `spec` is an OpenDRIVE file (`lane` is
    /// not read otherwise).
    pub fn from_spec_in(spec: &str, lane: &LaneChoice) -> Result<Self, PathError> {
        match spec.trim() {
            "" => Err(PathError::EmptySpec),
            "dlc" => Ok(dlc()),
            "ramp" => Ok(ramp()),
            "iso3888_2" => Ok(iso3888_2()),
            "slalom" => Ok(slalom()),
            file if is_xodr(file) => from_xodr_file(file, lane),
            file => from_csv_file(file),
        }
    }
}

#[cfg(test)]
mod tests;

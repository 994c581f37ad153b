//! OpenDRIVE roads as paths: the centre line of one lane of one road of an `.xodr` file, read by
//! the `opendrive` crate and sampled at ≤ [`DS_MAX`] (docs/opendrive.md). The lane is chosen by
//! [`LaneChoice`] (the FMU's `road_id` and `lane_id`); its empty/zero values select the reader's
//! default road (the first road outside junctions) and lane (the outermost driving lane on the
//! traffic side).

use crate::path::{DS_MAX, Path, PathError};

/// Which lane of which road of an OpenDRIVE file the path follows.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct LaneChoice {
    /// `id` of the `<road>`; empty: the reader's default road.
    pub road_id: String,
    /// Lane id (< 0 right of the reference line, > 0 left); 0: the reader's default lane.
    pub lane_id: i32,
}

impl LaneChoice {
    /// Whether both values are the defaults (road and lane chosen by the reader).
    pub fn is_default(&self) -> bool {
        self.road_id.trim().is_empty() && self.lane_id == 0
    }

    /// The reader's error with what was asked for (`road_id`, `lane_id`) appended.
    fn error(&self, file: &str, e: &opendrive::Error) -> PathError {
        let road = self
            .road()
            .map_or("the default road".to_string(), |r| format!("road_id '{r}'"));
        let lane = self
            .lane()
            .map_or("the default lane".to_string(), |l| format!("lane_id {l}"));
        PathError::OpenDrive {
            file: file.to_string(),
            message: format!("{e} (asked for {road}, {lane})"),
        }
    }

    fn road(&self) -> Option<&str> {
        Some(self.road_id.trim()).filter(|r| !r.is_empty())
    }

    fn lane(&self) -> Option<i32> {
        (self.lane_id != 0).then_some(self.lane_id)
    }
}

/// Whether a path specification names an OpenDRIVE file (it ends in `.xodr`, any case).
pub fn is_xodr(spec: &str) -> bool {
    spec.trim().to_ascii_lowercase().ends_with(".xodr")
}

/// The path along `lane`'s centre line in the OpenDRIVE text `xml` (`file` names it in errors).
pub fn from_xodr_str(xml: &str, file: &str, lane: &LaneChoice) -> Result<Path, PathError> {
    let fail = |e: opendrive::Error| lane.error(file, &e);
    let line = opendrive::lane_centre_line(xml, lane.road(), lane.lane(), DS_MAX).map_err(fail)?;
    path_from_line(&line, file)
}

/// The path along `lane`'s centre line in the OpenDRIVE file `file`.
pub fn from_xodr_file(file: &str, lane: &LaneChoice) -> Result<Path, PathError> {
    let fail = |e: opendrive::Error| lane.error(file, &e);
    let line = opendrive::read_lane_centre_line(
        std::path::Path::new(file),
        lane.road(),
        lane.lane(),
        DS_MAX,
    )
    .map_err(fail)?;
    path_from_line(&line, file)
}

/// The samples of a lane line as a [`Path`] (s, x, y, ψ, ρ taken as they are).
fn path_from_line(line: &opendrive::LaneLine, file: &str) -> Result<Path, PathError> {
    let col = |f: fn(&opendrive::Sample) -> f64| line.samples.iter().map(f).collect::<Vec<_>>();
    Path::from_samples(
        col(|p| p.s),
        col(|p| p.x),
        col(|p| p.y),
        col(|p| p.psi),
        col(|p| p.kappa),
    )
    .map_err(|e| PathError::OpenDrive {
        file: file.to_string(),
        message: format!(
            "road '{}' lane {}: the lane's centre line is not a valid path: {e}",
            line.road_id, line.lane_id
        ),
    })
}

//! Reference path: arc length s, heading ψ_d(s), curvature ρ(s) and the closest-point projection
//! that gives the path-following errors of the paper's Sect. 3.2.1 (eq. 10–11, Fig. 5).
//!
//! A [`Path`] is a dense table of samples (s_i, x_i, y_i, ψ_i, ρ_i) with spacing ≤ 0.25 m for the
//! built-in and CSV paths. Between samples the position is a cubic Hermite curve through the two
//! samples with the sampled headings as tangents (position error O(Δs⁴)); ψ_d is the cubic Hermite
//! in s with the sampled curvatures as slopes (exact on lines, arcs and clothoids), ρ is linear in s.
//! The stored heading is unwrapped (continuous), so ψ_d(s₂) − ψ_d(s₁) = ∫ρ ds, which the
//! feedforward uses for its preview mean curvature (errata 2).
//!
//! Sign conventions (ISO 8855): x forward, y left, ψ counter-clockwise; ρ > 0 for a left turn;
//! e_y > 0 when the vehicle is left of the path; Δψ = ψ − ψ_d wrapped to (−π, π].
//!
//! Layout: the [`Path`] type and its samples here; [`PathError`] in `error.rs`; evaluation between
//! samples (position, heading, curvature, mean curvature) in `interpolation.rs`; the closest-point
//! projection in `projection.rs`; the ways to make a path in `readers/` (built-in paths and
//! analytic pieces, test-track manoeuvres, CSV files, OpenDRIVE roads, smoothing of (x, y) points; [`Path::from_spec`] picks one).
//!
//! Beyond either end the path continues as the straight line tangent at that end; a projection
//! there is clamped to the end and flagged (`before_start`, `beyond_end`).

mod error;
mod interpolation;
mod projection;
pub mod readers;

pub use error::PathError;
pub use projection::Projection;
pub use readers::{
    BUILTIN_PATHS, CSV_FORMAT, DLC_X_END, DLC_X_START, LaneChoice, PathBuilder, RAMP_RADIUS, dlc,
    from_csv_file, from_csv_str, from_xodr_file, from_xodr_str, iso3888_2, ramp, slalom,
};

use std::f64::consts::PI;

/// Maximum sample spacing used when paths are generated or resampled \[m\].
pub const DS_MAX: f64 = 0.25;

/// Largest number of samples of a path resampled from points (CSV files, [`Path::from_xy`]):
/// 400,000 samples at [`DS_MAX`] = 100 km of path. The controller's memory grows with the
/// samples (the path's five arrays and the speed profile's), so a longer path is refused with
/// [`PathError::TooManySamples`] before anything is allocated; the sample arrays are reserved
/// fallibly ([`PathError::OutOfMemory`]), so a failed allocation is an error, not an abort.
pub const MAX_SAMPLES: usize = 400_000;

/// An empty vector with room for `count` samples, reserved fallibly: a refused allocation is
/// [`PathError::OutOfMemory`], not an abort (the path's arrays and the speed profile's).
pub(crate) fn reserve_samples(count: usize) -> Result<Vec<f64>, PathError> {
    let mut v = Vec::new();
    v.try_reserve_exact(count)
        .map_err(|_| PathError::OutOfMemory {
            samples: count,
            bytes: count.saturating_mul(std::mem::size_of::<f64>()),
        })?;
    Ok(v)
}

/// Minimum path length accepted \[m\].
pub const MIN_LENGTH: f64 = 1.0;

/// A reference path sampled densely along its arc length.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    s: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    psi: Vec<f64>,
    kappa: Vec<f64>,
}

/// Wrap an angle to (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let mut w = a.rem_euclid(2.0 * PI);
    if w > PI {
        w -= 2.0 * PI;
    }
    w
}

impl Path {
    /// Build a path from samples (s_i, x_i, y_i, ψ_i, ρ_i): s strictly increasing from any start
    /// (shifted to start at 0), ψ the tangent direction (unwrapped here), ρ the curvature.
    /// The samples must be dense enough for the cubic Hermite interpolation (≤ 1 m, turn ≤ 30°
    /// per sample is a safe rule).
    pub fn from_samples(
        s: Vec<f64>,
        x: Vec<f64>,
        y: Vec<f64>,
        psi: Vec<f64>,
        kappa: Vec<f64>,
    ) -> Result<Self, PathError> {
        let n = s.len();
        if x.len() != n || y.len() != n || psi.len() != n || kappa.len() != n {
            return Err(PathError::InvalidSample {
                index: 0,
                what: "sample vectors differ in length",
            });
        }
        if n < 3 {
            return Err(PathError::TooShort {
                points: n,
                length: 0.0,
            });
        }
        for i in 0..n {
            if !(s[i].is_finite()
                && x[i].is_finite()
                && y[i].is_finite()
                && psi[i].is_finite()
                && kappa[i].is_finite())
            {
                return Err(PathError::InvalidSample {
                    index: i,
                    what: "value is not finite",
                });
            }
            if i > 0 && s[i] <= s[i - 1] {
                return Err(PathError::InvalidSample {
                    index: i,
                    what: "arc length is not strictly increasing",
                });
            }
        }
        let s0 = s[0];
        let s: Vec<f64> = s.iter().map(|v| v - s0).collect();
        let length = s[n - 1];
        if length < MIN_LENGTH {
            return Err(PathError::TooShort { points: n, length });
        }
        let mut psi = psi;
        for i in 1..n {
            psi[i] = psi[i - 1] + wrap_angle(psi[i] - psi[i - 1]);
        }
        Ok(Path {
            s,
            x,
            y,
            psi,
            kappa,
        })
    }

    /// Total length \[m\].
    pub fn length(&self) -> f64 {
        self.s[self.s.len() - 1]
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.s.len()
    }

    /// Always false: a path has at least 3 samples.
    pub fn is_empty(&self) -> bool {
        self.s.is_empty()
    }

    /// Sample arc lengths \[m\].
    pub fn s_samples(&self) -> &[f64] {
        &self.s
    }

    /// Sample x \[m\].
    pub fn x_samples(&self) -> &[f64] {
        &self.x
    }

    /// Sample y \[m\].
    pub fn y_samples(&self) -> &[f64] {
        &self.y
    }

    /// Sample headings ψ_d \[rad\], unwrapped.
    pub fn psi_samples(&self) -> &[f64] {
        &self.psi
    }

    /// Sample curvatures ρ \[1/m\].
    pub fn kappa_samples(&self) -> &[f64] {
        &self.kappa
    }
}

#[cfg(test)]
mod tests;

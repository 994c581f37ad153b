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
//! Beyond either end the path continues as the straight line tangent at that end; a projection
//! there is clamped to the end and flagged (`before_start`, `beyond_end`).

mod builtin;
mod csv;

pub use builtin::{DLC_X_END, DLC_X_START, PathBuilder, RAMP_RADIUS, dlc, ramp};
pub use csv::{CSV_FORMAT, from_csv_file, from_csv_str};

use std::f64::consts::PI;
use std::fmt;

/// Maximum sample spacing used when paths are generated or resampled \[m\].
pub const DS_MAX: f64 = 0.25;

/// Minimum path length accepted \[m\].
pub const MIN_LENGTH: f64 = 1.0;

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
}

impl fmt::Display for PathError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PathError::EmptySpec => write!(
                f,
                "path: empty path specification (use \"dlc\", \"ramp\" or a CSV file name)"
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
        }
    }
}

impl std::error::Error for PathError {}

/// Result of projecting a point onto the path (paper Fig. 5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// Arc length of the closest point d \[m\], clamped to \[0, length\].
    pub s: f64,
    /// Closest point on the path, x \[m\].
    pub x: f64,
    /// Closest point on the path, y \[m\].
    pub y: f64,
    /// Desired heading ψ_d(s) \[rad\], unwrapped (continuous along the path).
    pub psi_d: f64,
    /// Curvature ρ(d) \[1/m\] (> 0 turning left).
    pub kappa: f64,
    /// Signed lateral error e_y \[m\], > 0 when the point is left of the path.
    pub e_y: f64,
    /// The point lies before the start (projection clamped to s = 0).
    pub before_start: bool,
    /// The point lies beyond the end (projection clamped to s = length).
    pub beyond_end: bool,
}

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

    /// Build a path from a built-in name (`dlc`, `ramp`) or a CSV file name (see [`CSV_FORMAT`]).
    pub fn from_spec(spec: &str) -> Result<Self, PathError> {
        match spec.trim() {
            "" => Err(PathError::EmptySpec),
            "dlc" => Ok(dlc()),
            "ramp" => Ok(ramp()),
            file => from_csv_file(file),
        }
    }

    /// Build a smooth path through (x, y) points (at least 3, no repeated consecutive points,
    /// no reversal). Tangents at the points come from the three-point parabola through each point
    /// and its neighbours (chord-length parameterised); the cubic Hermite curve through the points is
    /// resampled at ≤ [`DS_MAX`] with arc length by 5-point Gauss–Legendre quadrature; ρ is the
    /// central difference of the heading over s.
    pub fn from_xy(points: &[(f64, f64)]) -> Result<Self, PathError> {
        from_xy_lines(points, None)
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

    /// Index i of the segment \[s_i, s_{i+1}\] containing s (clamped to the first/last segment).
    pub fn segment_index(&self, s: f64) -> usize {
        let n = self.s.len();
        if s <= self.s[0] {
            return 0;
        }
        if s >= self.s[n - 1] {
            return n - 2;
        }
        // partition_point: first index with s_i > s.
        let k = self.s.partition_point(|&v| v <= s);
        (k - 1).min(n - 2)
    }

    /// Heading on segment i at u: cubic Hermite in s with the sampled curvatures as slopes, so it
    /// is exact on lines, arcs and clothoids (ψ quadratic in s) and C¹ across samples.
    fn heading_hermite(&self, i: usize, u: f64) -> f64 {
        let h = self.s[i + 1] - self.s[i];
        let u2 = u * u;
        let u3 = u2 * u;
        (2.0 * u3 - 3.0 * u2 + 1.0) * self.psi[i]
            + (u3 - 2.0 * u2 + u) * h * self.kappa[i]
            + (-2.0 * u3 + 3.0 * u2) * self.psi[i + 1]
            + (u3 - u2) * h * self.kappa[i + 1]
    }

    fn lerp(&self, v: &[f64], s: f64) -> f64 {
        let i = self.segment_index(s);
        let u = ((s - self.s[i]) / (self.s[i + 1] - self.s[i])).clamp(0.0, 1.0);
        v[i] + u * (v[i + 1] - v[i])
    }

    /// Curvature ρ(s) \[1/m\]; 0 beyond either end (straight continuation).
    pub fn kappa_at(&self, s: f64) -> f64 {
        if s < 0.0 || s > self.length() {
            return 0.0;
        }
        self.lerp(&self.kappa, s)
    }

    /// Heading ψ_d(s) \[rad\], unwrapped; constant beyond either end.
    pub fn heading_at(&self, s: f64) -> f64 {
        let s = s.clamp(0.0, self.length());
        let i = self.segment_index(s);
        let u = ((s - self.s[i]) / (self.s[i + 1] - self.s[i])).clamp(0.0, 1.0);
        self.heading_hermite(i, u)
    }

    /// Mean curvature over \[s0, s1\] \[1/m\] = (ψ_d(s1) − ψ_d(s0))/(s1 − s0) (the straight
    /// continuation beyond the ends contributes 0); ρ(s0) when the interval is shorter than 1 mm.
    pub fn mean_kappa(&self, s0: f64, s1: f64) -> f64 {
        let d = s1 - s0;
        if d.abs() < 1e-3 {
            return self.kappa_at(s0);
        }
        (self.heading_at(s1) - self.heading_at(s0)) / d
    }

    /// Position on the path at arc length s (Hermite interpolation; straight continuation beyond
    /// the ends).
    pub fn point_at(&self, s: f64) -> (f64, f64) {
        let len = self.length();
        if s < 0.0 {
            let p = self.psi[0];
            return (self.x[0] + s * p.cos(), self.y[0] + s * p.sin());
        }
        if s > len {
            let n = self.s.len() - 1;
            let p = self.psi[n];
            return (
                self.x[n] + (s - len) * p.cos(),
                self.y[n] + (s - len) * p.sin(),
            );
        }
        let i = self.segment_index(s);
        let u = (s - self.s[i]) / (self.s[i + 1] - self.s[i]);
        let (c, _, _) = self.hermite(i, u);
        c
    }

    /// Hermite curve on segment i at parameter u ∈ \[0,1\]: position, d/du, d²/du².
    #[allow(clippy::type_complexity)]
    fn hermite(&self, i: usize, u: f64) -> ((f64, f64), (f64, f64), (f64, f64)) {
        let h = self.s[i + 1] - self.s[i];
        let (t0x, t0y) = (h * self.psi[i].cos(), h * self.psi[i].sin());
        let (t1x, t1y) = (h * self.psi[i + 1].cos(), h * self.psi[i + 1].sin());
        let (p0x, p0y, p1x, p1y) = (self.x[i], self.y[i], self.x[i + 1], self.y[i + 1]);
        let u2 = u * u;
        let u3 = u2 * u;
        let h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
        let h10 = u3 - 2.0 * u2 + u;
        let h01 = -2.0 * u3 + 3.0 * u2;
        let h11 = u3 - u2;
        let d00 = 6.0 * u2 - 6.0 * u;
        let d10 = 3.0 * u2 - 4.0 * u + 1.0;
        let d01 = -6.0 * u2 + 6.0 * u;
        let d11 = 3.0 * u2 - 2.0 * u;
        let e00 = 12.0 * u - 6.0;
        let e10 = 6.0 * u - 4.0;
        let e01 = -12.0 * u + 6.0;
        let e11 = 6.0 * u - 2.0;
        let c = (
            h00 * p0x + h10 * t0x + h01 * p1x + h11 * t1x,
            h00 * p0y + h10 * t0y + h01 * p1y + h11 * t1y,
        );
        let d = (
            d00 * p0x + d10 * t0x + d01 * p1x + d11 * t1x,
            d00 * p0y + d10 * t0y + d01 * p1y + d11 * t1y,
        );
        let e = (
            e00 * p0x + e10 * t0x + e01 * p1x + e11 * t1x,
            e00 * p0y + e10 * t0y + e01 * p1y + e11 * t1y,
        );
        (c, d, e)
    }

    /// Closest point on the chord of segment i: (u ∈ \[0,1\], squared distance).
    fn chord_projection(&self, i: usize, px: f64, py: f64) -> (f64, f64) {
        let (ax, ay) = (self.x[i], self.y[i]);
        let (dx, dy) = (self.x[i + 1] - ax, self.y[i + 1] - ay);
        let l2 = dx * dx + dy * dy;
        let u = (((px - ax) * dx + (py - ay) * dy) / l2).clamp(0.0, 1.0);
        let (qx, qy) = (ax + u * dx - px, ay + u * dy - py);
        (u, qx * qx + qy * qy)
    }

    /// Global closest-point projection (searches every segment). Use for the first projection;
    /// afterwards use [`Path::project_near`] so the result cannot jump to another part of a path
    /// that comes back close to itself.
    pub fn project(&self, px: f64, py: f64) -> Projection {
        self.project_segments(px, py, 0, self.s.len() - 2)
    }

    /// Closest-point projection restricted to s ∈ \[s_prev − back, s_prev + fwd\] (warm start from the
    /// previous projection). With `back` small (≈ 1 m) the projection never jumps back to an
    /// earlier part of a self-approaching path, and with `fwd` ≥ the distance travelled per step
    /// plus a margin it follows the vehicle.
    pub fn project_near(&self, px: f64, py: f64, s_prev: f64, back: f64, fwd: f64) -> Projection {
        let i0 = self.segment_index(s_prev - back.max(0.0));
        let i1 = self.segment_index(s_prev + fwd.max(0.0));
        self.project_segments(px, py, i0, i1)
    }

    fn project_segments(&self, px: f64, py: f64, i0: usize, i1: usize) -> Projection {
        let last = self.s.len() - 2;
        let (mut best_i, mut best_u, mut best_d2) = (i0, 0.0, f64::INFINITY);
        for i in i0..=i1.min(last) {
            let (u, d2) = self.chord_projection(i, px, py);
            if d2 < best_d2 {
                best_d2 = d2;
                best_i = i;
                best_u = u;
            }
        }
        // Newton refinement of g(u) = (p − c(u))·c'(u) = 0 on the Hermite curve, moving to a
        // neighbouring segment (within [i0, i1]) when u leaves [0, 1].
        let (mut i, mut u) = (best_i, best_u);
        let (mut before, mut beyond) = (false, false);
        for _ in 0..8 {
            let ((cx, cy), (dx, dy), (ex, ey)) = self.hermite(i, u);
            let (rx, ry) = (px - cx, py - cy);
            let g = rx * dx + ry * dy;
            let dg = -(dx * dx + dy * dy) + rx * ex + ry * ey;
            let step = if dg < 0.0 {
                -g / dg
            } else {
                g / (dx * dx + dy * dy)
            };
            let mut un = u + step;
            before = false;
            beyond = false;
            if un < 0.0 {
                if i > i0 {
                    i -= 1;
                    un = (un + 1.0).clamp(0.0, 1.0);
                } else {
                    un = 0.0;
                    before = i == 0;
                }
            } else if un > 1.0 {
                if i < i1.min(last) {
                    i += 1;
                    un = (un - 1.0).clamp(0.0, 1.0);
                } else {
                    un = 1.0;
                    beyond = i == last;
                }
            }
            let done = (un - u).abs() < 1e-10;
            u = un;
            if done {
                break;
            }
        }
        let h = self.s[i + 1] - self.s[i];
        let s = self.s[i] + u * h;
        let ((cx, cy), _, _) = self.hermite(i, u);
        let psi_d = self.heading_hermite(i, u);
        let kappa = self.kappa[i] + u * (self.kappa[i + 1] - self.kappa[i]);
        let (tx, ty) = (psi_d.cos(), psi_d.sin());
        let e_y = tx * (py - cy) - ty * (px - cx);
        let at_start = s <= 0.0 && ((px - cx) * tx + (py - cy) * ty) < 0.0;
        let at_end = s >= self.length() && ((px - cx) * tx + (py - cy) * ty) > 0.0;
        Projection {
            s,
            x: cx,
            y: cy,
            psi_d,
            kappa,
            e_y,
            before_start: before || at_start,
            beyond_end: beyond || at_end,
        }
    }
}

/// Shared by [`Path::from_xy`] and the CSV reader: `lines` maps point index to a CSV line number
/// for error messages.
pub(crate) fn from_xy_lines(
    points: &[(f64, f64)],
    lines: Option<&[usize]>,
) -> Result<Path, PathError> {
    let line_of = |k: usize| lines.map_or(k, |l| l[k]);
    for (k, &(x, y)) in points.iter().enumerate() {
        if !(x.is_finite() && y.is_finite()) {
            return Err(PathError::InvalidSample {
                index: line_of(k),
                what: "point is not finite",
            });
        }
    }
    let mut total = 0.0;
    for k in 1..points.len() {
        let d = ((points[k].0 - points[k - 1].0).powi(2) + (points[k].1 - points[k - 1].1).powi(2))
            .sqrt();
        if d < 1e-6 {
            return Err(PathError::DuplicatePoint {
                line: line_of(k),
                x: points[k].0,
                y: points[k].1,
            });
        }
        total += d;
    }
    if points.len() < 3 || total < MIN_LENGTH {
        return Err(PathError::TooShort {
            points: points.len(),
            length: total,
        });
    }
    for k in 1..points.len() - 1 {
        let (ax, ay) = (points[k].0 - points[k - 1].0, points[k].1 - points[k - 1].1);
        let (bx, by) = (points[k + 1].0 - points[k].0, points[k + 1].1 - points[k].1);
        if ax * bx + ay * by <= 0.0 {
            return Err(PathError::Reversal { line: line_of(k) });
        }
    }
    let n = points.len();
    // Chord lengths and three-point tangents (derivative of the parabola through neighbours).
    let h: Vec<f64> = (1..n)
        .map(|k| {
            ((points[k].0 - points[k - 1].0).powi(2) + (points[k].1 - points[k - 1].1).powi(2))
                .sqrt()
        })
        .collect();
    let mut tang = vec![(0.0, 0.0); n];
    for k in 0..n {
        let (d0, d1) = if k == 0 {
            // one-sided three-point formula
            let (h0, h1) = (h[0], h[1]);
            let a = -(2.0 * h0 + h1) / (h0 * (h0 + h1));
            let b = (h0 + h1) / (h0 * h1);
            let c = -h0 / (h1 * (h0 + h1));
            (
                a * points[0].0 + b * points[1].0 + c * points[2].0,
                a * points[0].1 + b * points[1].1 + c * points[2].1,
            )
        } else if k == n - 1 {
            let (h0, h1) = (h[n - 3], h[n - 2]);
            let a = h1 / (h0 * (h0 + h1));
            let b = -(h0 + h1) / (h0 * h1);
            let c = (2.0 * h1 + h0) / (h1 * (h0 + h1));
            (
                a * points[n - 3].0 + b * points[n - 2].0 + c * points[n - 1].0,
                a * points[n - 3].1 + b * points[n - 2].1 + c * points[n - 1].1,
            )
        } else {
            let (h0, h1) = (h[k - 1], h[k]);
            let a = -h1 / (h0 * (h0 + h1));
            let b = (h1 - h0) / (h0 * h1);
            let c = h0 / (h1 * (h0 + h1));
            (
                a * points[k - 1].0 + b * points[k].0 + c * points[k + 1].0,
                a * points[k - 1].1 + b * points[k].1 + c * points[k + 1].1,
            )
        };
        let norm = (d0 * d0 + d1 * d1).sqrt();
        tang[k] = (d0 / norm, d1 / norm);
    }
    // Resample each chord-parameterised Hermite segment.
    let (mut s, mut xs, mut ys, mut ps) = (
        vec![0.0],
        vec![points[0].0],
        vec![points[0].1],
        vec![tang[0].1.atan2(tang[0].0)],
    );
    for k in 0..n - 1 {
        let hk = h[k];
        let m = (hk / DS_MAX).ceil().max(1.0) as usize;
        let seg = |u: f64| {
            let u2 = u * u;
            let u3 = u2 * u;
            let (h00, h10, h01, h11) = (
                2.0 * u3 - 3.0 * u2 + 1.0,
                u3 - 2.0 * u2 + u,
                -2.0 * u3 + 3.0 * u2,
                u3 - u2,
            );
            let (d00, d10, d01, d11) = (
                6.0 * u2 - 6.0 * u,
                3.0 * u2 - 4.0 * u + 1.0,
                -6.0 * u2 + 6.0 * u,
                3.0 * u2 - 2.0 * u,
            );
            let (p0, p1, t0, t1) = (points[k], points[k + 1], tang[k], tang[k + 1]);
            let c = (
                h00 * p0.0 + h10 * hk * t0.0 + h01 * p1.0 + h11 * hk * t1.0,
                h00 * p0.1 + h10 * hk * t0.1 + h01 * p1.1 + h11 * hk * t1.1,
            );
            let d = (
                d00 * p0.0 + d10 * hk * t0.0 + d01 * p1.0 + d11 * hk * t1.0,
                d00 * p0.1 + d10 * hk * t0.1 + d01 * p1.1 + d11 * hk * t1.1,
            );
            (c, d)
        };
        for j in 1..=m {
            let (ua, ub) = ((j - 1) as f64 / m as f64, j as f64 / m as f64);
            let ds = gauss_legendre5(ua, ub, |u| {
                let (_, d) = seg(u);
                (d.0 * d.0 + d.1 * d.1).sqrt()
            });
            let (c, d) = seg(ub);
            s.push(s[s.len() - 1] + ds);
            xs.push(c.0);
            ys.push(c.1);
            ps.push(d.1.atan2(d.0));
        }
    }
    let nn = s.len();
    for i in 1..nn {
        ps[i] = ps[i - 1] + wrap_angle(ps[i] - ps[i - 1]);
    }
    let mut ks = vec![0.0; nn];
    for (i, k) in ks.iter_mut().enumerate() {
        let (a, b) = (i.saturating_sub(1), (i + 1).min(nn - 1));
        *k = (ps[b] - ps[a]) / (s[b] - s[a]);
    }
    Path::from_samples(s, xs, ys, ps, ks)
}

/// 5-point Gauss–Legendre quadrature of f over \[a, b\].
pub(crate) fn gauss_legendre5(a: f64, b: f64, f: impl Fn(f64) -> f64) -> f64 {
    const X: [f64; 5] = [
        0.0,
        -0.538_469_310_105_683_1,
        0.538_469_310_105_683_1,
        -0.906_179_845_938_664,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.568_888_888_888_888_9,
        0.478_628_670_499_366_47,
        0.478_628_670_499_366_47,
        0.236_926_885_056_189_08,
        0.236_926_885_056_189_08,
    ];
    let (m, r) = (0.5 * (a + b), 0.5 * (b - a));
    X.iter()
        .zip(W.iter())
        .map(|(x, w)| w * f(m + r * x))
        .sum::<f64>()
        * r
}

#[cfg(test)]
mod tests;

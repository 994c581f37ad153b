//! Smooth paths through (x, y) points ([`Path::from_xy`], and the CSV reader): three-point
//! tangents, a cubic Hermite curve through the points, resampled at ≤ [`DS_MAX`].

use crate::path::interpolation::gauss_legendre5;
use crate::path::{DS_MAX, MAX_SAMPLES, MIN_LENGTH, Path, PathError, reserve_samples, wrap_angle};

impl Path {
    /// Build a smooth path through (x, y) points (at least 3, no repeated consecutive points,
    /// no reversal). Tangents at the points come from the three-point parabola through each point
    /// and its neighbours (chord-length parameterised); the cubic Hermite curve through the points is
    /// resampled at ≤ [`DS_MAX`] with arc length by 5-point Gauss–Legendre quadrature; ρ is the
    /// central difference of the heading over s.
    pub fn from_xy(points: &[(f64, f64)]) -> Result<Self, PathError> {
        from_xy_lines(points, None)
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
    // Resample each chord-parameterised Hermite segment: first the count, bounded by
    // MAX_SAMPLES, and the memory for it, reserved fallibly.
    let needed = 1.0
        + h.iter()
            .map(|hk| (hk / DS_MAX).ceil().max(1.0))
            .sum::<f64>();
    if needed.is_nan() || needed > MAX_SAMPLES as f64 {
        return Err(PathError::TooManySamples {
            length: h.iter().sum(),
            samples: needed,
        });
    }
    let count = needed as usize;
    let reserve = |first: f64| -> Result<Vec<f64>, PathError> {
        let mut v = reserve_samples(count)?;
        v.push(first);
        Ok(v)
    };
    let (mut s, mut xs, mut ys, mut ps) = (
        reserve(0.0)?,
        reserve(points[0].0)?,
        reserve(points[0].1)?,
        reserve(tang[0].1.atan2(tang[0].0))?,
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
    let mut ks = reserve(0.0)?;
    ks.resize(nn, 0.0);
    for (i, k) in ks.iter_mut().enumerate() {
        let (a, b) = (i.saturating_sub(1), (i + 1).min(nn - 1));
        *k = (ps[b] - ps[a]) / (s[b] - s[a]);
    }
    Path::from_samples(s, xs, ys, ps, ks)
}

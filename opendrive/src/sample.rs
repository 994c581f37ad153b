//! Sampling a line (the reference line, or a lane centre offset from it) at equal steps of its
//! own arc length, ≤ the requested spacing, with heading and curvature of the offset curve.
//!
//! The lane centre is p(s) = r(s) + t(s)·n(s), n the reference line's left normal. With
//! a = α′(1 − tκ) and b = t′ (α′ = arc length per station, 1 except on a rescaled paramPoly3):
//! p′ = a·T + b·n, so the heading is ψ = θ + atan2(b, a), the arc length per station
//! σ = √(a² + b²), and the curvature of the offset curve is
//! ρ = [α′κ(a² + b²) + a·t″ − b·a′]/σ³ with a′ = −α′(t′κ + t·κ′): exact for any smooth t(s)
//! (for t′ = 0 it reduces to κ/(1 − tκ), a circle of radius R − t).
//!
//! The stations are split at every breakpoint (geometry joints, lane sections, width and
//! laneOffset records); on each piece everything is smooth, its arc length is integrated by
//! Gauss–Legendre on panels ≤ the spacing, and the n = ⌈length/spacing⌉ samples are placed at equal
//! arc-length steps by Newton's method on ∫σ ds. Every breakpoint is a sample.

use crate::error::{Error, ErrorKind, LaneProblem};
use crate::geometry::{Limit, ReferenceLine, Walker};
use crate::lanes::LaneProfile;
use crate::model::push;
use crate::quad::{gauss5, solve_increasing};
use crate::{Limits, MAX_CURVATURE, MAX_LANE_OFFSET, MIN_LANE_WIDTH, Sample};

/// Breakpoints closer than this to the previous one are merged into it \[m\].
const MIN_INTERVAL: f64 = 1e-3;
/// Inner lanes may be this much negative (rounding of cubics that end at zero width) \[m\].
const NEGATIVE_WIDTH_SLACK: f64 = 1e-6;

/// One point of the sampled line.
struct Point {
    x: f64,
    y: f64,
    psi: f64,
    kappa: f64,
    /// Arc length of the line per station.
    sigma: f64,
}

/// The line being sampled: the reference line, offset by a lane profile if any.
struct Line<'a, 'r> {
    walker: Walker<'a>,
    lane: Option<&'a LaneProfile<'r>>,
}

impl Line<'_, '_> {
    fn point(&mut self, s: f64, limit: Limit, commit: bool, check: bool) -> Result<Point, Error> {
        let pose = if commit {
            self.walker.commit(s, limit)?
        } else {
            self.walker.peek(s, limit)?
        };
        let Some(lane) = self.lane else {
            let p = Point {
                x: pose.x,
                y: pose.y,
                psi: pose.theta,
                kappa: pose.kappa,
                sigma: pose.speed,
            };
            if check && !(p.kappa.abs() <= MAX_CURVATURE && p.x.is_finite() && p.y.is_finite()) {
                return Err(Error::at(
                    ErrorKind::Reference {
                        s,
                        what: format!(
                            "curvature {} 1/m exceeds the limit of {MAX_CURVATURE} 1/m or a value is not finite",
                            p.kappa
                        ),
                    },
                    None,
                    Some(self.walker.curve_byte(s, limit)),
                ));
            }
            return Ok(p);
        };
        let off = lane.at(s, limit);
        let [t, dt, ddt] = off.t;
        let fail = |problem| {
            Error::at(
                ErrorKind::Lane {
                    lane: lane.lane,
                    s,
                    problem,
                },
                None,
                Some(lane.section_byte(s, limit)),
            )
        };
        let (k, dk, sp) = (pose.kappa, pose.dkappa, pose.speed);
        let a = sp * (1.0 - t * k);
        if a.is_nan() || a <= 0.0 {
            return Err(fail(LaneProblem::BeyondCentreOfCurvature {
                offset: t,
                curvature: k,
            }));
        }
        let b = dt;
        let sigma = a.hypot(b);
        let da = -sp * (dt * k + t * dk);
        let (sin, cos) = pose.theta.sin_cos();
        let p = Point {
            x: pose.x - t * sin,
            y: pose.y + t * cos,
            psi: pose.theta + b.atan2(a),
            kappa: (sp * k * sigma * sigma + a * ddt - b * da) / sigma.powi(3),
            sigma,
        };
        if !(p.x.is_finite() && p.y.is_finite() && p.psi.is_finite() && p.kappa.is_finite()) {
            return Err(fail(LaneProblem::NotFinite));
        }
        if check {
            if off.width.is_nan() || off.width < MIN_LANE_WIDTH {
                return Err(fail(LaneProblem::Narrow { width: off.width }));
            }
            if let Some((id, w)) = off
                .narrowest_inner
                .filter(|&(_, w)| w < -NEGATIVE_WIDTH_SLACK)
            {
                return Err(fail(LaneProblem::NegativeWidth { lane: id, width: w }));
            }
            if t.abs() > MAX_LANE_OFFSET {
                return Err(fail(LaneProblem::Offset { offset: t }));
            }
            if p.kappa.abs() > MAX_CURVATURE {
                return Err(fail(LaneProblem::Curvature { curvature: p.kappa }));
            }
        }
        Ok(p)
    }

    /// ∫σ over \[s0, s1\] (one Gauss–Legendre panel per `panel` metres of stations).
    fn arc(&mut self, s0: f64, s1: f64, panel: f64) -> Result<f64, Error> {
        let n = ((s1 - s0) / panel).ceil().max(1.0) as usize;
        gauss5(s0, s1, n, |s| {
            Ok(self.point(s, Limit::After, false, false)?.sigma)
        })
    }
}

/// One piece between breakpoints: stations, arc length, number of steps, σ constant on it.
struct Piece {
    a: f64,
    b: f64,
    length: f64,
    steps: usize,
    uniform: bool,
}

fn too_many(needed: f64, limits: &Limits, length: f64, spacing: f64) -> Error {
    Error::new(ErrorKind::TooManySamples {
        needed,
        limit: limits.max_samples,
        length,
        spacing,
    })
}

/// Samples the reference line, or the lane centre of `lane` (its offset breakpoints given), at
/// equal arc-length steps ≤ `spacing` along increasing station.
pub(crate) fn sample(
    reference: &ReferenceLine,
    lane: Option<(&LaneProfile<'_>, &[(f64, usize)])>,
    spacing: f64,
    limits: &Limits,
) -> Result<Vec<Sample>, Error> {
    let (start, end) = (reference.start(), reference.end());
    // A lane centre shorter than a quarter of its reference line would need 1 − tκ < 1/4 along
    // the whole road: far longer roads are refused before any work is done.
    let estimate = (end - start) / spacing;
    if estimate > 4.0 * limits.max_samples as f64 {
        return Err(too_many(estimate, limits, end - start, spacing));
    }
    let mut cuts = Vec::new();
    for s in reference.joints() {
        push(&mut cuts, s, "breakpoints")?;
    }
    for &(s, _) in lane.map_or(&[][..], |l| l.1) {
        push(&mut cuts, s, "breakpoints")?;
    }
    cuts.sort_by(f64::total_cmp);
    let mut line = Line {
        walker: Walker::new(reference),
        lane: lane.map(|l| l.0),
    };
    // Pre-pass: the arc length of each piece, hence the number of samples.
    let mut pieces: Vec<Piece> = Vec::new();
    let mut a = start;
    let mut total = 0.0;
    let mut count = 1usize;
    for b in cuts
        .iter()
        .copied()
        .filter(|&s| s > start && s < end - MIN_INTERVAL)
        .chain(std::iter::once(end))
    {
        if b - a < MIN_INTERVAL && b < end {
            continue;
        }
        let panels = ((b - a) / spacing).ceil().max(1.0) as usize;
        let h = (b - a) / panels as f64;
        let (mut length, mut lo, mut hi) = (0.0, f64::INFINITY, 0.0f64);
        for j in 0..panels {
            let (p0, p1) = (
                a + j as f64 * h,
                if j + 1 == panels {
                    b
                } else {
                    a + (j + 1) as f64 * h
                },
            );
            length += gauss5(p0, p1, 1, |s| {
                let sg = line.point(s, Limit::After, false, false)?.sigma;
                lo = lo.min(sg);
                hi = hi.max(sg);
                Ok(sg)
            })?;
            line.walker.commit(p1, Limit::Before)?;
        }
        // A step may exceed the spacing by rounding only (relative 1e-9).
        let ratio = length / spacing;
        let steps = (ratio - 1e-9 * ratio).ceil().max(1.0) as usize;
        count = count.saturating_add(steps);
        total += length;
        let uniform = hi - lo <= 1e-12 * hi;
        push(
            &mut pieces,
            Piece {
                a,
                b,
                length,
                steps,
                uniform,
            },
            "line pieces",
        )?;
        a = b;
    }
    if count > limits.max_samples {
        return Err(too_many(count as f64, limits, total, spacing));
    }
    let mut out = alloc_samples(count)?;
    // Sampling pass.
    line.walker = Walker::new(reference);
    let mut s_line = 0.0;
    for (k, piece) in pieces.iter().enumerate() {
        let delta = piece.length / piece.steps as f64;
        let mut prev = piece.a;
        for j in 0..piece.steps {
            let s = if j == 0 {
                piece.a
            } else if piece.uniform {
                piece.a + (piece.b - piece.a) * j as f64 / piece.steps as f64
            } else {
                let guess = prev + delta / line.point(prev, Limit::After, false, false)?.sigma;
                solve_increasing(
                    prev,
                    piece.b,
                    guess,
                    4.0 * f64::EPSILON * (1.0 + prev.abs()),
                    |s| {
                        let v = line.arc(prev, s, spacing)? - delta;
                        Ok((v, line.point(s, Limit::After, false, false)?.sigma))
                    },
                )?
            };
            if j > 0 {
                s_line += line.arc(prev, s, spacing)?;
            }
            let p = line.point(s, Limit::After, true, true)?;
            out.push(Sample {
                s: s_line,
                x: p.x,
                y: p.y,
                psi: p.psi,
                kappa: p.kappa,
                s_road: s,
            });
            prev = s;
        }
        s_line += line.arc(prev, piece.b, spacing)?;
        if k + 1 == pieces.len() {
            let p = line.point(piece.b, Limit::Before, true, true)?;
            out.push(Sample {
                s: s_line,
                x: p.x,
                y: p.y,
                psi: p.psi,
                kappa: p.kappa,
                s_road: piece.b,
            });
        }
    }
    for i in 1..out.len() {
        out[i].psi = out[i - 1].psi + crate::wrap_angle(out[i].psi - out[i - 1].psi);
    }
    Ok(out)
}

/// An empty vector with room for `count` samples; an allocation failure is an error.
fn alloc_samples(count: usize) -> Result<Vec<Sample>, Error> {
    let mut out: Vec<Sample> = Vec::new();
    out.try_reserve_exact(count).map_err(|_| {
        Error::new(ErrorKind::Allocation {
            bytes: count.saturating_mul(std::mem::size_of::<Sample>()),
            what: "line samples",
        })
    })?;
    Ok(out)
}

/// Reverses a sampled line in place: the last sample first, s measured from the new start,
/// heading turned by π, curvature negated (a left turn one way is a right turn the other).
pub(crate) fn reverse(samples: &mut [Sample]) {
    samples.reverse();
    let length = samples.first().map_or(0.0, |s| s.s);
    for p in samples.iter_mut() {
        p.s = length - p.s;
        p.psi += std::f64::consts::PI;
        p.kappa = -p.kappa;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_allocation_is_an_error_with_its_size() {
        let count = usize::MAX / 64;
        let e = alloc_samples(count).unwrap_err();
        assert_eq!(
            *e.kind,
            ErrorKind::Allocation {
                bytes: count * std::mem::size_of::<Sample>(),
                what: "line samples"
            }
        );
        assert!(e.to_string().contains("cannot allocate"));
        assert_eq!(alloc_samples(10).unwrap().capacity(), 10);
    }
}

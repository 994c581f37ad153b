//! The reference line of a road: each `<geometry>` as a curve with exact heading and curvature,
//! evaluated at any station s, and the joints between consecutive geometries checked.
//!
//! - `line`, `arc`: closed forms (the arc's chord written with sin(z)/z, stable as κ → 0).
//! - `spiral`: heading θ(u) = hdg + κ₀u + ½κ′u² is exact; the position ∫(cos θ, sin θ)du is
//!   integrated by 5-point Gauss–Legendre on panels of h = 0.25 m/max(1, √|κ′|), continuing from
//!   the last point evaluated. The Gauss–Legendre remainder with a Cauchy bound on a disc of radius
//!   1 m gives an error ≤ h¹⁰·(5!)⁴/(11·(10!)³)·10!·e^{|κ|+|κ′|/2} per metre, ≤ 1e-11 m per metre
//!   for |κ| ≤ 1 1/m and |κ′| ≤ 1 1/m²; `tests/geometry.rs` measures it against Fresnel integrals.
//! - `poly3` and `paramPoly3`: evaluated in their parameter (u or p), which is found from the
//!   station by Newton's method on the arc length ∫|P′|dp (Gauss–Legendre, panels ≈ 0.25 m).
//!   A `poly3` ends where its arc length reaches `length`. A `paramPoly3` spans its whole
//!   parameter range; when its arc length differs from `length` (by at most
//!   [`JOINT_TOLERANCE`]) the stations are mapped onto it proportionally.

use crate::error::{Error, ErrorKind, Joint};
use crate::model::{CurveKind, GeometryRecord};
use crate::quad::{gauss5, gauss5_pair, solve_increasing};
use crate::{HEADING_TOLERANCE, JOINT_TOLERANCE};

/// Panel length of the arc-length and spiral quadratures \[m\].
const PANEL: f64 = 0.25;

/// The reference line at one station (see [`crate::Road::reference_pose`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Position x \[m\].
    pub x: f64,
    /// Position y \[m\].
    pub y: f64,
    /// Heading θ \[rad\].
    pub theta: f64,
    /// Curvature κ \[1/m\] (per arc length, > 0 turning left).
    pub kappa: f64,
    /// dκ/ds, derivative of the curvature per station \[1/m²\].
    pub dkappa: f64,
    /// dα/ds, arc length per station (1 except on a paramPoly3 whose `length` is not its arc length).
    pub speed: f64,
}

/// Where on a curve the last evaluation was: later evaluations continue from here.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Anchor {
    s: f64,
    p: f64,
    x: f64,
    y: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Shape {
    Line,
    Arc {
        k: f64,
    },
    Spiral {
        k0: f64,
        dk: f64,
        panel: f64,
    },
    /// u(p), v(p) cubic in the local frame; `scale` = arc length per station, `panel` in p.
    Param {
        u: [f64; 4],
        v: [f64; 4],
        p_end: f64,
        scale: f64,
        panel: f64,
    },
}

/// One geometry, ready to evaluate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Curve {
    /// Start station \[m\].
    pub s0: f64,
    /// Length in stations \[m\].
    pub length: f64,
    x0: f64,
    y0: f64,
    hdg: f64,
    cos: f64,
    sin: f64,
    shape: Shape,
    /// Byte offset of the `<geometry>` element.
    pub byte: usize,
}

fn cubic(c: &[f64; 4], p: f64) -> [f64; 4] {
    let [a, b, cc, d] = *c;
    [
        a + p * (b + p * (cc + p * d)),
        b + p * (2.0 * cc + 3.0 * p * d),
        2.0 * cc + 6.0 * p * d,
        6.0 * d,
    ]
}

fn sinc(z: f64) -> f64 {
    if z.abs() < 1e-4 {
        1.0 - z * z / 6.0
    } else {
        z.sin() / z
    }
}

impl Curve {
    /// Prepares a geometry record (solves the poly3 end, measures the paramPoly3 arc length).
    pub fn new(r: &GeometryRecord) -> Result<Curve, Error> {
        let mut c = Curve {
            s0: r.s,
            length: r.length,
            x0: r.x,
            y0: r.y,
            hdg: r.hdg,
            cos: r.hdg.cos(),
            sin: r.hdg.sin(),
            shape: Shape::Line,
            byte: r.byte,
        };
        let panels = (r.length / PANEL).ceil().max(1.0);
        c.shape = match r.kind {
            CurveKind::Line => Shape::Line,
            CurveKind::Arc { curvature } => Shape::Arc { k: curvature },
            CurveKind::Spiral { start, end } => {
                let dk = (end - start) / r.length;
                Shape::Spiral {
                    k0: start,
                    dk,
                    panel: PANEL / dk.abs().sqrt().max(1.0),
                }
            }
            CurveKind::Poly3 { coef } => {
                let u = [0.0, 1.0, 0.0, 0.0];
                // |P′| ≥ 1, so the end parameter lies in [0, length]; panels of ≤ 0.25 in u.
                let mut shape = Shape::Param {
                    u,
                    v: coef,
                    p_end: r.length,
                    scale: 1.0,
                    panel: PANEL,
                };
                let p_end = solve_increasing(0.0, r.length, r.length, 1e-13 * r.length, |p| {
                    Ok::<_, Error>((c.arc(&shape, 0.0, p)? - r.length, c.speed_at(&shape, p)?))
                })?;
                if let Shape::Param { p_end: e, .. } = &mut shape {
                    *e = p_end;
                }
                shape
            }
            CurveKind::ParamPoly3 { u, v, normalized } => {
                let p_end = if normalized { 1.0 } else { r.length };
                let mut shape = Shape::Param {
                    u,
                    v,
                    p_end,
                    scale: 1.0,
                    panel: p_end / panels,
                };
                let arc = c.arc(&shape, 0.0, p_end)?;
                if (arc - r.length).abs() > JOINT_TOLERANCE {
                    return Err(Error::at(
                        ErrorKind::Reference {
                            s: r.s,
                            what: format!(
                                "paramPoly3 has arc length {arc:.6} m but length=\"{}\" (tolerance {JOINT_TOLERANCE} m)",
                                r.length
                            ),
                        },
                        None,
                        Some(r.byte),
                    ));
                }
                if let Shape::Param { scale, .. } = &mut shape {
                    *scale = arc / r.length;
                }
                shape
            }
        };
        Ok(c)
    }

    fn error(&self, s: f64, what: String) -> Error {
        Error::at(
            ErrorKind::Reference {
                s: self.s0 + s,
                what,
            },
            None,
            Some(self.byte),
        )
    }

    /// |P′(p)| of a parametric shape; an error at a cusp (P′ = 0).
    fn speed_at(&self, shape: &Shape, p: f64) -> Result<f64, Error> {
        let Shape::Param {
            u, v, p_end, scale, ..
        } = shape
        else {
            return Ok(1.0);
        };
        let (du, dv) = (cubic(u, p)[1], cubic(v, p)[1]);
        let sp = du.hypot(dv);
        // The mean |P′| is length/p_end; a tangent 1e9 times shorter is a cusp.
        if sp.is_nan() || sp <= 1e-9 * self.length * scale / p_end {
            return Err(self.error(
                0.0,
                format!("the curve has no tangent (cusp) at parameter p = {p}"),
            ));
        }
        Ok(sp)
    }

    /// Arc length of a parametric shape between parameters p0 ≤ p1.
    fn arc(&self, shape: &Shape, p0: f64, p1: f64) -> Result<f64, Error> {
        let Shape::Param { panel, .. } = shape else {
            return Ok(p1 - p0);
        };
        let n = ((p1 - p0) / panel).ceil().max(1.0) as usize;
        gauss5(p0, p1, n, |p| self.speed_at(shape, p))
    }

    /// The anchor at the start of the curve.
    pub fn start_anchor(&self) -> Anchor {
        Anchor {
            s: 0.0,
            p: 0.0,
            x: self.x0,
            y: self.y0,
        }
    }

    /// Pose at local station `s` ∈ \[0, length\], continuing from `from` when it lies before `s`.
    /// Returns the pose and the anchor at `s`.
    pub fn pose(&self, from: Anchor, s: f64) -> Result<(Pose, Anchor), Error> {
        let from = if from.s <= s {
            from
        } else {
            self.start_anchor()
        };
        let (c, sn) = (self.cos, self.sin);
        let pose = |x: f64, y: f64, theta: f64, kappa: f64, dkappa: f64, speed: f64| Pose {
            x,
            y,
            theta,
            kappa,
            dkappa,
            speed,
        };
        match self.shape {
            Shape::Line => {
                let p = pose(self.x0 + s * c, self.y0 + s * sn, self.hdg, 0.0, 0.0, 1.0);
                Ok((
                    p,
                    Anchor {
                        s,
                        p: s,
                        x: p.x,
                        y: p.y,
                    },
                ))
            }
            Shape::Arc { k } => {
                let half = 0.5 * k * s;
                let chord = s * sinc(half);
                let mid = self.hdg + half;
                let (x, y) = (self.x0 + chord * mid.cos(), self.y0 + chord * mid.sin());
                let p = pose(x, y, self.hdg + k * s, k, 0.0, 1.0);
                Ok((p, Anchor { s, p: s, x, y }))
            }
            Shape::Spiral { k0, dk, panel } => {
                let theta = |u: f64| self.hdg + u * (k0 + 0.5 * dk * u);
                let n = ((s - from.s) / panel).ceil().max(1.0) as usize;
                let (dx, dy) = gauss5_pair(from.s, s, n, |u| {
                    let t = theta(u);
                    (t.cos(), t.sin())
                });
                let (x, y) = (from.x + dx, from.y + dy);
                let p = pose(x, y, theta(s), k0 + dk * s, dk, 1.0);
                Ok((p, Anchor { s, p: s, x, y }))
            }
            Shape::Param {
                u, v, p_end, scale, ..
            } => {
                let target = s * scale;
                let base = from.s * scale;
                let shape = self.shape;
                let guess = from.p + (target - base) / self.speed_at(&shape, from.p)?;
                let p = solve_increasing(from.p, p_end, guess, 1e-14 * p_end.max(1.0), |p| {
                    Ok::<_, Error>((
                        base + self.arc(&shape, from.p, p)? - target,
                        self.speed_at(&shape, p)?,
                    ))
                })?;
                let (cu, cv) = (cubic(&u, p), cubic(&v, p));
                let sp = self.speed_at(&shape, p)?;
                let cross = cu[1] * cv[2] - cv[1] * cu[2];
                let kappa = cross / sp.powi(3);
                // dκ/dp = [(u′v‴ − v′u‴)|P′|² − 3(u′v″ − v′u″)(u′u″ + v′v″)]/|P′|⁵.
                let dkdp = ((cu[1] * cv[3] - cv[1] * cu[3]) * sp * sp
                    - 3.0 * cross * (cu[1] * cu[2] + cv[1] * cv[2]))
                    / sp.powi(5);
                let (x, y) = (
                    self.x0 + c * cu[0] - sn * cv[0],
                    self.y0 + sn * cu[0] + c * cv[0],
                );
                let theta = self.hdg + cv[1].atan2(cu[1]);
                // dκ/ds = dκ/dp · dp/dα · dα/ds.
                let p_pose = pose(x, y, theta, kappa, dkdp / sp * scale, scale);
                Ok((p_pose, Anchor { s, p, x, y }))
            }
        }
    }
}

/// Which side of a breakpoint an evaluation exactly at the breakpoint belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limit {
    /// The piece ending here (left limit).
    Before,
    /// The piece starting here (right limit).
    After,
}

/// The reference line: the road's curves, their joints checked.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ReferenceLine {
    curves: Vec<Curve>,
}

impl ReferenceLine {
    /// Builds the curves and checks that consecutive geometries join within
    /// [`JOINT_TOLERANCE`] (s and position) and [`HEADING_TOLERANCE`] (heading).
    pub fn new(records: &[GeometryRecord]) -> Result<ReferenceLine, Error> {
        let mut curves = Vec::new();
        curves.try_reserve_exact(records.len()).map_err(|_| {
            Error::new(ErrorKind::Allocation {
                bytes: records.len() * std::mem::size_of::<Curve>(),
                what: "reference line curves",
            })
        })?;
        for r in records {
            curves.push(Curve::new(r)?);
        }
        for (i, w) in curves.windows(2).enumerate() {
            let (a, b) = (&w[0], &w[1]);
            let fail = |joint, amount| {
                Error::at(
                    ErrorKind::GeometryJoint {
                        index: i + 1,
                        joint,
                        amount,
                    },
                    None,
                    Some(b.byte),
                )
            };
            let ds = b.s0 - (a.s0 + a.length);
            if ds > JOINT_TOLERANCE {
                return Err(fail(Joint::Gap, ds));
            }
            if ds < -JOINT_TOLERANCE {
                return Err(fail(Joint::Overlap, -ds));
            }
            let (end, _) = a.pose(a.start_anchor(), a.length)?;
            let (start, _) = b.pose(b.start_anchor(), 0.0)?;
            let gap = (start.x - end.x).hypot(start.y - end.y);
            if gap > JOINT_TOLERANCE {
                return Err(fail(Joint::Position, gap));
            }
            let turn = crate::wrap_angle(start.theta - end.theta).abs();
            if turn > HEADING_TOLERANCE {
                return Err(fail(Joint::Heading, turn));
            }
        }
        Ok(ReferenceLine { curves })
    }

    /// First station \[m\].
    pub fn start(&self) -> f64 {
        self.curves[0].s0
    }

    /// Last station \[m\].
    pub fn end(&self) -> f64 {
        let c = &self.curves[self.curves.len() - 1];
        c.s0 + c.length
    }

    /// Start stations of the geometries after the first (the reference line's breakpoints).
    pub fn joints(&self) -> impl Iterator<Item = f64> + '_ {
        self.curves.iter().skip(1).map(|c| c.s0)
    }

    /// Index of the curve holding station s.
    fn index(&self, s: f64, limit: Limit) -> usize {
        let k = match limit {
            Limit::After => self.curves.partition_point(|c| c.s0 <= s),
            Limit::Before => self.curves.partition_point(|c| c.s0 < s),
        };
        k.saturating_sub(1)
    }
}

/// Evaluates a reference line at increasing stations, continuing each curve's integration from
/// the last committed point (so walking a road costs time proportional to its length).
pub(crate) struct Walker<'l> {
    line: &'l ReferenceLine,
    index: usize,
    anchor: Anchor,
}

impl<'l> Walker<'l> {
    /// A walker at the start of the line.
    pub fn new(line: &'l ReferenceLine) -> Walker<'l> {
        Walker {
            line,
            index: 0,
            anchor: line.curves[0].start_anchor(),
        }
    }

    fn locate(&self, s: f64, limit: Limit) -> (usize, &'l Curve, f64, Anchor) {
        let i = self.line.index(s, limit);
        let c = &self.line.curves[i];
        let local = (s - c.s0).clamp(0.0, c.length);
        let from = if i == self.index {
            self.anchor
        } else {
            c.start_anchor()
        };
        (i, c, local, from)
    }

    /// Byte offset of the `<geometry>` holding station s (to locate errors).
    pub fn curve_byte(&self, s: f64, limit: Limit) -> usize {
        self.line.curves[self.line.index(s, limit)].byte
    }

    /// Pose at station s without moving the walker.
    pub fn peek(&self, s: f64, limit: Limit) -> Result<Pose, Error> {
        let (_, c, local, from) = self.locate(s, limit);
        Ok(c.pose(from, local)?.0)
    }

    /// Pose at station s; later evaluations continue from here.
    pub fn commit(&mut self, s: f64, limit: Limit) -> Result<Pose, Error> {
        let (i, c, local, from) = self.locate(s, limit);
        let (pose, anchor) = c.pose(from, local)?;
        self.index = i;
        self.anchor = anchor;
        Ok(pose)
    }
}

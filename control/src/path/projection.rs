//! Closest-point projection onto a [`Path`] (paper Sect. 3.2.1, Fig. 5): arc length s, ψ_d(s),
//! ρ(s) and the signed lateral error e_y, globally or warm-started near the previous s.

use super::Path;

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

impl Path {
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

//! Evaluation of a [`Path`] between its samples: position by cubic Hermite curves through the
//! samples with the sampled headings as tangents, heading ψ_d by a cubic Hermite in s with the
//! sampled curvatures as slopes (exact on lines, arcs and clothoids), curvature linear in s, and
//! the mean curvature over an interval from the unwrapped heading (used by the feedforward's
//! preview, errata 2). Also the Gauss–Legendre quadrature used to integrate arc length.

use super::Path;

impl Path {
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
    pub(super) fn heading_hermite(&self, i: usize, u: f64) -> f64 {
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

    /// Curvature slope dρ/ds(s) \[1/m²\] of the linear interpolation (constant on a segment);
    /// 0 beyond either end.
    pub fn kappa_slope_at(&self, s: f64) -> f64 {
        if s < 0.0 || s > self.length() {
            return 0.0;
        }
        let i = self.segment_index(s);
        (self.kappa[i + 1] - self.kappa[i]) / (self.s[i + 1] - self.s[i])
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
    pub(super) fn hermite(&self, i: usize, u: f64) -> ((f64, f64), (f64, f64), (f64, f64)) {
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

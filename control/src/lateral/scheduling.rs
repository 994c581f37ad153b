//! Speed scheduling of the lateral state feedback (paper eq. 18–19, 22, 36, with the 1/vx weights
//! corrected per errata 8): the (vx, 1/vx) polytope, the order of its vertices, the weights
//! h_i(vx) and the scheduled law δ_fb = Σ h_i(vx) K_i x.
//!
//! This module owns the vertex order: the LMI synthesis ([`crate::lmi`]) imposes its LMIs at
//! [`SpeedPolytope::vertices`] and returns K_1..K_4 in that order, and [`ScheduledGains`]
//! interpolates them with [`SpeedPolytope::weights`]. (`scripts/pathfmu_report.py` repeats
//! eq. 18–19 in Python for its plots.)
//!
//! The error-model state is x = \[e_y, Δψ, v_y, r\] (eq. 13). The four vertices of the
//! (vx, 1/vx) box are, in the order of eq. (19) (h1 = h11, h2 = h12, h3 = h21, h4 = h22 with
//! h_ij = h̃_i ĥ_j):
//!
//! | i | vx vertex | 1/vx vertex |
//! |---|-----------|-------------|
//! | 1 | vx_min    | 1/vx_min    |
//! | 2 | vx_min    | 1/vx_max    |
//! | 3 | vx_max    | 1/vx_min    |
//! | 4 | vx_max    | 1/vx_max    |
//!
//! with h̃1 = (vx_max − vx)/(vx_max − vx_min), h̃2 = (vx − vx_min)/(vx_max − vx_min) and (errata 8)
//! ĥ1 = (1/vx − 1/vx_max)/(1/vx_min − 1/vx_max), ĥ2 = (1/vx_min − 1/vx)/(1/vx_min − 1/vx_max), so
//! that Σ h_i = 1, h_i ≥ 0, Σ h_i ϑ̃(i) = vx and Σ h_i ϑ̂(i) = 1/vx exactly inside the box
//! (eq. 18–19). At each vertex the law is u = K_i x (eq. 22).

use crate::model::error_model::NX;

/// Number of vertices of the (vx, 1/vx) polytope (eq. 18–19).
pub const VERTICES: usize = 4;

/// The scheduling polytope: the box \[vx_min, vx_max\] × \[1/vx_max, 1/vx_min\] (eq. 18).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedPolytope {
    /// Lower end of the scheduling speed range \[m/s\] (`vx_min`).
    pub vx_min: f64,
    /// Upper end of the scheduling speed range \[m/s\] (`vx_max`).
    pub vx_max: f64,
}

impl SpeedPolytope {
    /// The (vx, 1/vx) coordinates of vertex `i` (0-based) in the order of eq. (19).
    pub fn vertex(&self, i: usize) -> (f64, f64) {
        let v = if i < 2 { self.vx_min } else { self.vx_max };
        let w = if i.is_multiple_of(2) {
            1.0 / self.vx_min
        } else {
            1.0 / self.vx_max
        };
        (v, w)
    }

    /// All four vertices in the order of eq. (19).
    pub fn vertices(&self) -> [(f64, f64); VERTICES] {
        std::array::from_fn(|i| self.vertex(i))
    }

    /// Scheduling weights h_1..h_4 (eq. 18–19, errata 8). `vx` is clamped into
    /// \[vx_min, vx_max\] first, so the weights stay a convex combination outside the box.
    pub fn weights(&self, vx: f64) -> [f64; VERTICES] {
        let v = vx.clamp(self.vx_min, self.vx_max);
        let span = self.vx_max - self.vx_min;
        let (ht1, ht2) = if span > 0.0 {
            ((self.vx_max - v) / span, (v - self.vx_min) / span)
        } else {
            (1.0, 0.0)
        };
        let inv_span = 1.0 / self.vx_min - 1.0 / self.vx_max;
        let (hh1, hh2) = if inv_span > 0.0 {
            (
                (1.0 / v - 1.0 / self.vx_max) / inv_span,
                (1.0 / self.vx_min - 1.0 / v) / inv_span,
            )
        } else {
            (1.0, 0.0)
        };
        [ht1 * hh1, ht1 * hh2, ht2 * hh1, ht2 * hh2]
    }
}

/// Vertex gains of the speed-scheduled feedback law (eq. 22, 36).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScheduledGains {
    /// The polytope the gains are scheduled over.
    pub polytope: SpeedPolytope,
    /// K_1..K_4, one row gain per vertex in the order of [`SpeedPolytope::vertex`]
    /// \[rad per state unit\].
    pub k: [[f64; NX]; VERTICES],
}

impl ScheduledGains {
    /// The interpolated gain Σ h_i K_i at speed `vx`.
    pub fn gain(&self, vx: f64) -> [f64; NX] {
        let h = self.polytope.weights(vx);
        let mut g = [0.0; NX];
        for (hi, ki) in h.iter().zip(self.k.iter()) {
            for (gj, kj) in g.iter_mut().zip(ki.iter()) {
                *gj += hi * kj;
            }
        }
        g
    }

    /// δ_fb = Σ h_i(vx) K_i x (eq. 36).
    pub fn feedback(&self, vx: f64, x: &[f64; NX]) -> f64 {
        self.gain(vx)
            .iter()
            .zip(x.iter())
            .map(|(g, xi)| g * xi)
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const POLYTOPE: SpeedPolytope = SpeedPolytope {
        vx_min: 5.0,
        vx_max: 30.0,
    };

    fn gains() -> ScheduledGains {
        ScheduledGains {
            polytope: POLYTOPE,
            k: [
                [1.0, 0.0, 0.0, 0.0],
                [0.0, 1.0, 0.0, 0.0],
                [0.0, 0.0, 1.0, 0.0],
                [0.0, 0.0, 0.0, 1.0],
            ],
        }
    }

    #[test]
    fn weights_are_convex_and_reproduce_vx_and_inverse() {
        for &vx in &[5.0, 7.5, 12.0, 25.0, 30.0] {
            let h = POLYTOPE.weights(vx);
            let sum: f64 = h.iter().sum();
            assert!((sum - 1.0).abs() < 1e-12);
            assert!(h.iter().all(|&x| x >= -1e-15));
            let (mut v, mut w) = (0.0, 0.0);
            for (hi, (vi, wi)) in h.iter().zip(POLYTOPE.vertices()) {
                v += hi * vi;
                w += hi * wi;
            }
            assert!((v - vx).abs() < 1e-12, "vx {vx}: {v}");
            assert!((w - 1.0 / vx).abs() < 1e-12, "1/vx {vx}: {w}");
        }
    }

    #[test]
    fn vertex_order_is_that_of_eq_19() {
        assert_eq!(
            POLYTOPE.vertices(),
            [
                (5.0, 1.0 / 5.0),
                (5.0, 1.0 / 30.0),
                (30.0, 1.0 / 5.0),
                (30.0, 1.0 / 30.0)
            ]
        );
    }

    #[test]
    fn vertices_select_their_gain() {
        let g = gains();
        assert_eq!(g.gain(5.0), [1.0, 0.0, 0.0, 0.0]);
        assert_eq!(g.gain(30.0), [0.0, 0.0, 0.0, 1.0]);
    }
}

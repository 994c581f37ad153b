//! The design model of the actuator-aware synthesis (issue 11 item 2): the error model of
//! eq. (11)–(13) in deviations from the reference of [`crate::lateral::inverse_feedforward`], augmented with the
//! integral of e_y and the steering actuator the controller is told about
//! ([`crate::model::actuator`]), and the polytope it is certified over.
//!
//! State x = [∫e_y, e_y, Δψ̃, ṽ_y, r̃, p, δ̃] (tildes: deviations from the reference states; p, δ̃:
//! the actuator's Padé and lag states of the feedback part of the command), input u = δ_fb:
//!
//! ```text
//! d/dt ∫e_y = e_y
//! ė_y  = v Δψ̃ + ṽ_y                       Δψ̃' = r̃                       (eq. 11 in deviations)
//! ṽ_y' = −(C_f + C_r) a w ṽ_y + (−v − (C_f l_f − C_r l_r) a w) r̃ + C_f a δ̃       (eq. 12)
//! r̃'   = (C_r l_r − C_f l_f) b w ṽ_y − (C_f l_f² + C_r l_r²) b w r̃ + C_f l_f b δ̃
//! ṗ    = (2/T)(u − p),   δ̃' = (2p − u − δ̃)/τ,   T = d + h/2                     (actuator)
//! ```
//!
//! with a = 1/m, b = 1/I_z and w = 1/v a coordinate of its own (errata 8, 11). A and B are
//! multi-affine in (v, w), (C_f, C_r, a, b) and (1/τ, 1/T), so LMIs that are affine in (A, B) hold
//! on the whole polytope when they hold at its vertices (errata 11).
//!
//! **Speed polytope** (errata 11): the triangle with vertices (v_min, 1/v_min), (v_max, 1/v_max)
//! and the intersection (2 v_min v_max/(v_min + v_max), 2/(v_min + v_max)) of the tangents to
//! w = 1/v at both ends. It contains the curve and leaves out the box's non-physical corner
//! (v_max, 1/v_min). The scheduled gain is K(v) = Σ λ_i K_i with λ the barycentric coordinates of
//! (v, 1/v) (v clamped into [v_min, v_max]), so Σ λ_i (v_i, w_i) = (v, 1/v) exactly and the scheduled
//! loop is the convex combination the LMIs certify (B does not depend on v).

use nalgebra::{SMatrix, SVector};

use crate::model::error_model::{ErrorModel, FrozenParams};

/// State dimension of the design model.
pub const NX: usize = 7;

/// 7×7 matrix.
pub type M7 = SMatrix<f64, NX, NX>;
/// 7-vector.
pub type V7 = SVector<f64, NX>;

/// A closed interval [lo, hi].
pub type Interval = [f64; 2];

/// One vertex of the parameter box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corner {
    /// Front axle cornering stiffness \[N/rad\].
    pub cf: f64,
    /// Rear axle cornering stiffness \[N/rad\].
    pub cr: f64,
    /// 1/m \[1/kg\].
    pub a: f64,
    /// 1/I_z \[1/(kg·m²)\].
    pub b: f64,
}

/// The triangle speed polytope.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedTriangle {
    /// Lower speed \[m/s\].
    pub vx_min: f64,
    /// Upper speed \[m/s\].
    pub vx_max: f64,
}

impl SpeedTriangle {
    /// The vertices (v_i, w_i): lower end, upper end, tangent intersection.
    pub fn vertices(&self) -> [(f64, f64); 3] {
        let (a, b) = (self.vx_min, self.vx_max);
        [
            (a, 1.0 / a),
            (b, 1.0 / b),
            (2.0 * a * b / (a + b), 2.0 / (a + b)),
        ]
    }

    /// Barycentric weights of (v, 1/v), v clamped into [v_min, v_max]: λ_i ≥ 0, Σ λ_i = 1 and
    /// Σ λ_i (v_i, w_i) = (v, 1/v).
    pub fn weights(&self, vx: f64) -> [f64; 3] {
        let v = vx.clamp(self.vx_min, self.vx_max);
        let [p1, p2, p3] = self.vertices();
        let w = 1.0 / v;
        // Solve [v1 v2 v3; w1 w2 w3; 1 1 1] λ = [v; w; 1] by Cramer's rule.
        let det = |a: (f64, f64), b: (f64, f64), c: (f64, f64)| {
            a.0 * (b.1 - c.1) - b.0 * (a.1 - c.1) + c.0 * (a.1 - b.1)
        };
        let d = det(p1, p2, p3);
        let q = (v, w);
        let l1 = det(q, p2, p3) / d;
        let l2 = det(p1, q, p3) / d;
        let l3 = 1.0 - l1 - l2;
        // On the curve every λ_i ≥ 0 up to round-off.
        let l = [l1.max(0.0), l2.max(0.0), l3.max(0.0)];
        let s = l[0] + l[1] + l[2];
        [l[0] / s, l[1] / s, l[2] / s]
    }
}

/// The uncertainty box and the fixed data of the design.
#[derive(Debug, Clone, PartialEq)]
pub struct AwareModel {
    /// CG to front axle \[m\].
    pub lf: f64,
    /// CG to rear axle \[m\].
    pub lr: f64,
    /// C_f interval \[N/rad\].
    pub cf: Interval,
    /// C_r interval \[N/rad\].
    pub cr: Interval,
    /// 1/m interval \[1/kg\] (from [m_max, m_min], errata 5).
    pub inv_m: Interval,
    /// 1/I_z interval \[1/(kg·m²)\].
    pub inv_iz: Interval,
    /// Speed polytope.
    pub speeds: SpeedTriangle,
}

impl AwareModel {
    /// The 2⁴ corners of (C_f, C_r, 1/m, 1/I_z); degenerate intervals give one value.
    pub fn corners(&self) -> Vec<Corner> {
        let vals = |iv: Interval| -> Vec<f64> {
            if iv[0] == iv[1] {
                vec![iv[0]]
            } else {
                vec![iv[0], iv[1]]
            }
        };
        let mut out = Vec::with_capacity(16);
        for &cf in &vals(self.cf) {
            for &cr in &vals(self.cr) {
                for &a in &vals(self.inv_m) {
                    for &b in &vals(self.inv_iz) {
                        out.push(Corner { cf, cr, a, b });
                    }
                }
            }
        }
        out
    }

    /// (A, B) at speed coordinates (v, w), parameters `c` and actuator (τ, T): the vehicle block
    /// is the error model's A and B1 (eq. 12–13, [`crate::model::error_model`], in the same
    /// multi-affine coordinates), bordered by the integral of e_y and the actuator.
    pub fn matrices(&self, v: f64, w: f64, c: &Corner, tau: f64, t_pade: f64) -> (M7, V7) {
        let em = ErrorModel {
            lf: self.lf,
            lr: self.lr,
        }
        .matrices(
            v,
            w,
            &FrozenParams {
                cf: c.cf,
                cr: c.cr,
                a: c.a,
                b: c.b,
            },
        );
        let mut am = M7::zeros();
        am[(0, 1)] = 1.0;
        for i in 0..4 {
            for j in 0..4 {
                am[(1 + i, 1 + j)] = em.A[(i, j)];
            }
            // δ̃ (the actuator's output) enters where δ_fb enters the error model.
            am[(1 + i, 6)] = em.B1[i];
        }
        am[(5, 5)] = -2.0 / t_pade;
        am[(6, 5)] = 2.0 / tau;
        am[(6, 6)] = -1.0 / tau;
        let mut bm = V7::zeros();
        bm[5] = 2.0 / t_pade;
        bm[6] = -1.0 / tau;
        (am, bm)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangle_weights_reproduce_speed_and_inverse_speed() {
        let tri = SpeedTriangle {
            vx_min: 8.0,
            vx_max: 30.0,
        };
        let vs = tri.vertices();
        for v in [8.0, 9.5, 12.0, 17.0, 23.3, 29.9, 30.0] {
            let l = tri.weights(v);
            assert!(l.iter().all(|&x| x >= 0.0));
            assert!((l.iter().sum::<f64>() - 1.0).abs() < 1e-14);
            let (sv, sw) = (0..3).fold((0.0, 0.0), |(a, b), i| {
                (a + l[i] * vs[i].0, b + l[i] * vs[i].1)
            });
            assert!((sv - v).abs() < 1e-12, "v {v}: {sv}");
            assert!((sw - 1.0 / v).abs() < 1e-14, "1/v {}: {sw}", 1.0 / v);
        }
        // Clamped outside.
        assert_eq!(tri.weights(3.0), tri.weights(8.0));
    }

    #[test]
    fn the_curve_lies_inside_the_triangle() {
        let tri = SpeedTriangle {
            vx_min: 5.0,
            vx_max: 30.0,
        };
        let [p1, p2, p3] = tri.vertices();
        // Tangent at v_min passes through p1 and p3, tangent at v_max through p2 and p3.
        for (p, q, v0) in [(p1, p3, 5.0f64), (p2, p3, 30.0)] {
            for pt in [p, q] {
                assert!((pt.1 - (2.0 / v0 - pt.0 / (v0 * v0))).abs() < 1e-14);
            }
        }
    }
}

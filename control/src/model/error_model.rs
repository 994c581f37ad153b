//! The path-following error model (paper eq. 11–13, errata 4 and 7): the one definition of the
//! state x, the input u, the disturbance w and the matrices A, B1, B2. Used by the LMI synthesis
//! and its verification ([`crate::lmi`]), by the LQR ([`crate::lateral::lqr`]) and by the
//! actuator-aware design model ([`crate::aware::design_model`], the vehicle block of its A).
//!
//! x = \[e_y, Δψ, v_y, r\], u = δ_fb, w = \[w1, ρ, w2, w3, δ_ffw\]. With a small heading error
//! (eq. 11) ė_y = vx Δψ + v_y + w1 and Δψ̇ = r − vx ρ; with the single-track lateral and yaw
//! dynamics of linear tyres (eq. 12) ẋ = A x + B1 u + B2 w (eq. 13):
//!
//! ```text
//!     ⎡0  vx  1                        0                            ⎤       ⎡0       ⎤
//! A = ⎢0  0   0                        1                            ⎥  B1 = ⎢0       ⎥
//!     ⎢0  0   −(Cf + Cr)/(m vx)        −vx − (Cf lf − Cr lr)/(m vx)  ⎥       ⎢Cf/m    ⎥
//!     ⎣0  0   (Cr lr − Cf lf)/(Iz vx)  −(Cf lf² + Cr lr²)/(Iz vx)    ⎦       ⎣Cf lf/Iz⎦
//! ```
//!
//! and B2 = \[e₁, −vx e₂, e₃, e₄, B1\]: errata 4, the ρ column is −vx
//! (Δψ̇ = r − vx ρ); errata 7, δ_ffw enters exactly like δ_fb.
//!
//! The same entries are evaluated in two coordinate sets:
//! - [`ErrorModel::matrices`]: the robust design's (vx, w = 1/vx, Cf, Cr, a = 1/m, b = 1/Iz), in
//!   which A, B1 and B2 are affine in each coordinate separately (multi-affine), which is what
//!   makes the vertex LMIs of errata 11 exact;
//! - [`ErrorModel::at_nominal`]: a physical point (m, Iz, Cf, Cr) at speed vx, dividing by m·vx
//!   and Iz·vx as eq. (13) is printed (the LQR's nominal model).
//!
//! Both read the entries from one function; they agree up to rounding.
#![allow(non_snake_case)]

use nalgebra::SMatrix;

/// State dimension: x = \[e_y, Δψ, v_y, r\] (eq. 13).
pub const NX: usize = 4;
/// Disturbance dimension: w = \[w1, ρ, w2, w3, δ_ffw\] (eq. 13, errata 4).
pub const NW: usize = 5;

/// The geometry of the single-track model; the uncertain parameters are given per evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorModel {
    /// Distance centre of gravity → front axle lf \[m\].
    pub lf: f64,
    /// Distance centre of gravity → rear axle lr \[m\].
    pub lr: f64,
}

/// One frozen point of the uncertain parameters in the robust design's coordinates: cornering
/// stiffnesses and the inverse mass and inertia (errata 5–6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrozenParams {
    /// Front axle cornering stiffness Cf \[N/rad\].
    pub cf: f64,
    /// Rear axle cornering stiffness Cr \[N/rad\].
    pub cr: f64,
    /// a = 1/m \[1/kg\].
    pub a: f64,
    /// b = 1/Iz \[1/(kg·m²)\].
    pub b: f64,
}

/// A nominal point in physical units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NominalParams {
    /// Mass m \[kg\].
    pub m: f64,
    /// Yaw moment of inertia Iz \[kg·m²\].
    pub iz: f64,
    /// Front axle cornering stiffness Cf \[N/rad\].
    pub cf: f64,
    /// Rear axle cornering stiffness Cr \[N/rad\].
    pub cr: f64,
}

/// The matrices of eq. (13) at one frozen point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorMatrices {
    /// System matrix A.
    pub A: SMatrix<f64, NX, NX>,
    /// Control input matrix B1; the input is δ_fb \[rad\].
    pub B1: SMatrix<f64, NX, 1>,
    /// Disturbance input matrix B2 (errata 4 and 7).
    pub B2: SMatrix<f64, NX, NW>,
}

impl ErrorModel {
    /// A, B1, B2 at speed coordinates (vx, 1/vx) = (`vx`, `w`) and the frozen point `p`
    /// (multi-affine in vx, w, Cf, Cr, a, b; the coordinates of the LMI synthesis).
    pub fn matrices(&self, vx: f64, w: f64, p: &FrozenParams) -> ErrorMatrices {
        let c = PolytopeCoordinates { a: p.a, b: p.b, w };
        self.assemble(vx, p.cf, p.cr, &c)
    }

    /// A, B1, B2 at speed `vx` and the physical point `p`, with the divisions of eq. (13).
    pub fn at_nominal(&self, vx: f64, p: &NominalParams) -> ErrorMatrices {
        let c = PhysicalCoordinates {
            m: p.m,
            iz: p.iz,
            vx,
        };
        self.assemble(vx, p.cf, p.cr, &c)
    }

    /// The entries of eq. (13), with x/(m vx), x/(Iz vx), x/m and x/Iz evaluated in `c`.
    fn assemble(&self, vx: f64, cf: f64, cr: f64, c: &impl Coordinates) -> ErrorMatrices {
        let (lf, lr) = (self.lf, self.lr);
        // Rows 3 and 4 of A: lateral-force and yaw-moment balance (eq. 12).
        let a22 = -c.per_mass_speed(cf + cr);
        let a23 = -vx - c.per_mass_speed(cf * lf - cr * lr);
        let a32 = c.per_inertia_speed(cr * lr - cf * lf);
        let a33 = -c.per_inertia_speed(cf * lf * lf + cr * lr * lr);
        #[rustfmt::skip]
        let A = SMatrix::<f64, NX, NX>::new(
            0.0, vx,  1.0, 0.0,
            0.0, 0.0, 0.0, 1.0,
            0.0, 0.0, a22, a23,
            0.0, 0.0, a32, a33,
        );
        let B1 = SMatrix::<f64, NX, 1>::new(0.0, 0.0, c.per_mass(cf), c.per_inertia(cf * lf));
        let mut B2 = SMatrix::<f64, NX, NW>::zeros();
        B2[(0, 0)] = 1.0;
        B2[(1, 1)] = -vx;
        B2[(2, 2)] = 1.0;
        B2[(3, 3)] = 1.0;
        B2[(2, 4)] = B1[2];
        B2[(3, 4)] = B1[3];
        ErrorMatrices { A, B1, B2 }
    }
}

/// How the parameter-dependent factors of eq. (13) are evaluated.
trait Coordinates {
    /// x/(m vx).
    fn per_mass_speed(&self, x: f64) -> f64;
    /// x/(Iz vx).
    fn per_inertia_speed(&self, x: f64) -> f64;
    /// x/m.
    fn per_mass(&self, x: f64) -> f64;
    /// x/Iz.
    fn per_inertia(&self, x: f64) -> f64;
}

/// a = 1/m, b = 1/Iz, w = 1/vx: products, affine in each.
struct PolytopeCoordinates {
    a: f64,
    b: f64,
    w: f64,
}

impl Coordinates for PolytopeCoordinates {
    fn per_mass_speed(&self, x: f64) -> f64 {
        x * self.a * self.w
    }
    fn per_inertia_speed(&self, x: f64) -> f64 {
        x * self.b * self.w
    }
    fn per_mass(&self, x: f64) -> f64 {
        x * self.a
    }
    fn per_inertia(&self, x: f64) -> f64 {
        x * self.b
    }
}

/// m, Iz, vx: the divisions as eq. (13) prints them.
struct PhysicalCoordinates {
    m: f64,
    iz: f64,
    vx: f64,
}

impl Coordinates for PhysicalCoordinates {
    fn per_mass_speed(&self, x: f64) -> f64 {
        x / (self.m * self.vx)
    }
    fn per_inertia_speed(&self, x: f64) -> f64 {
        x / (self.iz * self.vx)
    }
    fn per_mass(&self, x: f64) -> f64 {
        x / self.m
    }
    fn per_inertia(&self, x: f64) -> f64 {
        x / self.iz
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MODEL: ErrorModel = ErrorModel { lf: 1.06, lr: 1.85 };
    const NOMINAL: NominalParams = NominalParams {
        m: 1200.0,
        iz: 1081.0,
        cf: 160_000.0,
        cr: 103_500.0,
    };

    #[test]
    fn entries_match_the_single_track_model() {
        let (vx, p) = (20.0, NOMINAL);
        let g = MODEL.at_nominal(vx, &p);
        // Lateral-force balance of eq. (12): v̇y = −(Cf+Cr)/(m vx) vy + …
        assert_eq!(g.A[(2, 2)], -(p.cf + p.cr) / (p.m * vx));
        assert_eq!(g.A[(0, 1)], vx);
        assert_eq!(g.A[(0, 2)], 1.0);
        assert_eq!(g.A[(1, 3)], 1.0);
        assert_eq!(g.B1[3], p.cf * 1.06 / p.iz);
        // Errata 4 and 7.
        assert_eq!(g.B2[(1, 1)], -vx);
        assert_eq!(g.B2.column(4), g.B1.column(0));
    }

    #[test]
    fn both_coordinate_sets_agree_up_to_rounding() {
        let p = NOMINAL;
        let frozen = FrozenParams {
            cf: p.cf,
            cr: p.cr,
            a: 1.0 / p.m,
            b: 1.0 / p.iz,
        };
        for vx in [5.0, 17.3, 30.0] {
            let x = MODEL.at_nominal(vx, &p);
            let y = MODEL.matrices(vx, 1.0 / vx, &frozen);
            assert!((x.A - y.A).amax() <= 1e-12 * x.A.amax(), "vx {vx}");
            assert!((x.B1 - y.B1).amax() <= 1e-12 * x.B1.amax(), "vx {vx}");
            assert!((x.B2 - y.B2).amax() <= 1e-12 * x.B2.amax(), "vx {vx}");
        }
    }
}

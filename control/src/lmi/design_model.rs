//! The design model of the robust feedback: the path-following error model (eq. 11–13,
//! [`crate::model::error_model`]) with the uncertainty description of eq. (14)–(17) as corrected
//! by errata items 4–8, over the speed polytope of eq. (18)–(19)
//! ([`crate::lateral::scheduling`]). Built from the controller's parameters by
//! [`crate::design::design_model`].
#![allow(non_snake_case)]

use nalgebra::{DMatrix, SMatrix};

use super::SynthesisError;
use crate::lateral::scheduling::SpeedPolytope;
use crate::model::error_model::{ErrorMatrices, ErrorModel, FrozenParams};

/// Parameters of the design model and its uncertainty set (Sect. 3.2.2, errata 5–6).
///
/// Mass and yaw inertia enter through 1/m ∈ [1/m_max, 1/m_min] and 1/Iz ∈ [1/Iz_max, 1/Iz_min]
/// as *separate* uncertainties (errata 6); the cornering stiffnesses vary independently in
/// C·(1 ± c_unc) (eq. 14). Degenerate intervals (m_min = m_max, Iz_min = Iz_max, c_unc = 0) are
/// allowed: that is the paper's controller 2 (Sect. 4, only cornering-stiffness uncertainty).
/// Controller 1's and controller 2's designs of the FMU come from [`crate::design::design_model`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignModel {
    /// Smallest vehicle mass [kg].
    pub m_min: f64,
    /// Largest vehicle mass [kg].
    pub m_max: f64,
    /// Smallest yaw moment of inertia [kg·m²].
    pub iz_min: f64,
    /// Largest yaw moment of inertia [kg·m²].
    pub iz_max: f64,
    /// Distance centre of gravity → front axle [m].
    pub lf: f64,
    /// Distance centre of gravity → rear axle [m].
    pub lr: f64,
    /// Nominal front-axle cornering stiffness C_f0 [N/rad] (eq. 14).
    pub cf0: f64,
    /// Nominal rear-axle cornering stiffness C_r0 [N/rad] (eq. 14).
    pub cr0: f64,
    /// Relative cornering-stiffness uncertainty C̃/C0 (eq. 14), e.g. 0.3 for ±30 % [-].
    pub c_unc: f64,
    /// Lower end of the scheduling speed range [m/s] (eq. 18).
    pub vx_min: f64,
    /// Upper end of the scheduling speed range [m/s] (eq. 18).
    pub vx_max: f64,
}

impl DesignModel {
    /// Checks every parameter and returns `InvalidParameters` naming the first bad one.
    pub fn validate(&self) -> Result<(), SynthesisError> {
        let named = [
            ("m_min", self.m_min),
            ("m_max", self.m_max),
            ("iz_min", self.iz_min),
            ("iz_max", self.iz_max),
            ("lf", self.lf),
            ("lr", self.lr),
            ("cf0", self.cf0),
            ("cr0", self.cr0),
            ("c_unc", self.c_unc),
            ("vx_min", self.vx_min),
            ("vx_max", self.vx_max),
        ];
        for (name, v) in named {
            if !v.is_finite() {
                return Err(SynthesisError::InvalidParameters(format!(
                    "{name} = {v} is not finite"
                )));
            }
        }
        for (name, v) in named {
            let ok = if name == "c_unc" { v >= 0.0 } else { v > 0.0 };
            if !ok {
                return Err(SynthesisError::InvalidParameters(format!(
                    "{name} = {v} must be {}",
                    if name == "c_unc" { "≥ 0" } else { "> 0" }
                )));
            }
        }
        if self.c_unc >= 1.0 {
            return Err(SynthesisError::InvalidParameters(format!(
                "c_unc = {} must be < 1 (cornering stiffness C0·(1 − c_unc) must stay positive)",
                self.c_unc
            )));
        }
        for (lo, hi, a, b) in [
            ("m_min", "m_max", self.m_min, self.m_max),
            ("iz_min", "iz_max", self.iz_min, self.iz_max),
            ("vx_min", "vx_max", self.vx_min, self.vx_max),
        ] {
            if a > b {
                return Err(SynthesisError::InvalidParameters(format!(
                    "{lo} = {a} > {hi} = {b}"
                )));
            }
        }
        Ok(())
    }

    /// Midpoint and (positive) half-range of 1/m (errata 5): ((m_min+m_max)/(2 m_min m_max),
    /// (m_max−m_min)/(2 m_min m_max)).
    pub fn inv_mass_mid_half(&self) -> (f64, f64) {
        let p = 2.0 * self.m_min * self.m_max;
        ((self.m_min + self.m_max) / p, (self.m_max - self.m_min) / p)
    }

    /// Midpoint and (positive) half-range of 1/Iz (errata 5).
    pub fn inv_inertia_mid_half(&self) -> (f64, f64) {
        let p = 2.0 * self.iz_min * self.iz_max;
        (
            (self.iz_min + self.iz_max) / p,
            (self.iz_max - self.iz_min) / p,
        )
    }

    /// The nominal parameter point (C0, 1/m midpoint, 1/Iz midpoint).
    pub fn nominal(&self) -> FrozenParams {
        FrozenParams {
            cf: self.cf0,
            cr: self.cr0,
            a: self.inv_mass_mid_half().0,
            b: self.inv_inertia_mid_half().0,
        }
    }

    /// The corners of the uncertainty box in (Cf, Cr, 1/m, 1/Iz) (errata 11), with coinciding
    /// corners of degenerate intervals removed: 16 for the default design, 4 for controller 2.
    pub fn corners(&self) -> Vec<FrozenParams> {
        let ends = |lo: f64, hi: f64| if lo == hi { vec![lo] } else { vec![lo, hi] };
        let cf = ends(self.cf0 * (1.0 - self.c_unc), self.cf0 * (1.0 + self.c_unc));
        let cr = ends(self.cr0 * (1.0 - self.c_unc), self.cr0 * (1.0 + self.c_unc));
        let a = ends(1.0 / self.m_max, 1.0 / self.m_min);
        let b = ends(1.0 / self.iz_max, 1.0 / self.iz_min);
        let mut out = Vec::with_capacity(cf.len() * cr.len() * a.len() * b.len());
        for &cf in &cf {
            for &cr in &cr {
                for &a in &a {
                    for &b in &b {
                        out.push(FrozenParams { cf, cr, a, b });
                    }
                }
            }
        }
        out
    }

    /// The error model's geometry (lf, lr).
    pub fn error_model(&self) -> ErrorModel {
        ErrorModel {
            lf: self.lf,
            lr: self.lr,
        }
    }

    /// The scheduling polytope \[vx_min, vx_max\] (eq. 18), whose vertex order the LMIs follow.
    pub fn polytope(&self) -> SpeedPolytope {
        SpeedPolytope {
            vx_min: self.vx_min,
            vx_max: self.vx_max,
        }
    }

    /// The matrices of eq. (13) at speed coordinates (vx, 1/vx) = (`vx`, `w`) and the frozen
    /// point `p` ([`ErrorModel::matrices`], multi-affine, which is what makes the vertex LMIs of
    /// errata 11 exact).
    pub fn matrices(&self, vx: f64, w: f64, p: &FrozenParams) -> ErrorMatrices {
        self.error_model().matrices(vx, w, p)
    }
}

/// Dense copy of a fixed-size matrix (for assembling LMI blocks).
pub(crate) fn dense<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_fn(R, C, |i, j| m[(i, j)])
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The FMU's default design of controller 1 (the C-class plant's lf, lr, Cf0, Cr0 with the
    /// paper's ranges m ∈ \[1200, 1600\] kg, Iz ∈ \[1081, 1900\] kg·m², ±30 % cornering
    /// stiffness, vx ∈ \[5, 30\] m/s). A test of `design` checks that the parameters' defaults
    /// give exactly this model.
    pub(crate) const FMU_DEFAULT: DesignModel = DesignModel {
        m_min: 1200.0,
        m_max: 1600.0,
        iz_min: 1081.0,
        iz_max: 1900.0,
        lf: 1.06,
        lr: 1.85,
        cf0: 160_000.0,
        cr0: 103_500.0,
        c_unc: 0.3,
        vx_min: 5.0,
        vx_max: 30.0,
    };

    #[test]
    fn corners_cover_the_box_and_collapse_when_degenerate() {
        let m = FMU_DEFAULT;
        assert_eq!(m.corners().len(), 16);
        let c2 = DesignModel {
            m_min: 1400.0,
            m_max: 1400.0,
            iz_min: 1500.0,
            iz_max: 1500.0,
            ..m
        };
        assert_eq!(c2.corners().len(), 4);
        let (a0, ah) = m.inv_mass_mid_half();
        assert!((a0 + ah - 1.0 / 1200.0).abs() < 1e-15 && (a0 - ah - 1.0 / 1600.0).abs() < 1e-15);
    }

    #[test]
    fn matrices_are_the_error_model_and_vertices_the_polytope() {
        let m = FMU_DEFAULT;
        let p = m.nominal();
        let g = m.matrices(20.0, 1.0 / 20.0, &p);
        // Lateral-force balance of eq. (12): v̇y = −(Cf+Cr)/(m vx) vy + …
        assert!((g.A[(2, 2)] + (p.cf + p.cr) * p.a / 20.0).abs() < 1e-12);
        assert_eq!(g.B2[(1, 1)], -20.0);
        assert_eq!(g.B2.column(4), g.B1.column(0));
        assert_eq!(m.polytope().vertex(1), (5.0, 1.0 / 30.0));
    }
}

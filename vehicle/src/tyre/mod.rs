//! Magic Formula 5.2 (PAC2002) tyre: pure and combined slip with load sensitivity.
//!
//! Equations after H. B. Pacejka, *Tire and Vehicle Dynamics*, 2nd/3rd ed., Ch. 4 (the full
//! set of Magic Formula equations, MF 5.2 pure and combined slip), for zero camber. Equation
//! references below are to the quantities of that set, not to equation numbers. Coefficients are kept
//! in the TNO/ISO sign convention of the `.tir` files (so `PKY1 < 0`: a positive ISO slip angle
//! gives a negative side force). The functions of this module take the slip angle in the
//! convention of paper eq. (4) instead (`alpha = delta - atan(v_y / v_x)` at the wheel, so a
//! positive `alpha` gives a positive, leftward force) and convert once, at the top.
//!
//! Left/right asymmetry terms (ply-steer and conicity shifts `PHX*`, `PVX*`, `PHY*`, `PVY*`, the
//! sign-dependent curvature `PEY3`/`PEY4`, the combined-slip shifts `RHX1`, `RHY*`, `RBY3` and the
//! κ-induced side force `RVY*`) are deliberately left out (= zero), so that the car drives
//! straight and mirrored inputs give mirrored responses. Camber is zero, so `PDY3`, `PKY3`,
//! `PEY4` have no effect either.
//!
//! The arc tangents, sines, cosines and exponentials are those of [`crate::fast_math`] (within
//! 2 ulp of libm), evaluated for all wheels side by side.

use crate::fast_math::{self, F4, M4};

mod coefficients;

pub use coefficients::TyreParams;

/// Smallest relaxation length used \[m\], so that an unloaded wheel (Fz → 0) keeps a finite
/// relaxation rate.
pub const SIGMA_MIN: f64 = 0.05;

/// Loads below this \[N\] produce no tyre force (wheel lifted off).
pub const FZ_MIN: f64 = 1.0;

/// Load-dependent tyre quantities of one wheel.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LoadTerms {
    /// Vertical load Fz \[N\] (≥ 0).
    pub fz: f64,
    /// Normalised load change dfz = (Fz − Fz0')/Fz0' \[-\].
    pub dfz: f64,
    /// Longitudinal slip stiffness Kxκ \[N\], > 0.
    pub kx: f64,
    /// Cornering stiffness Kyα \[N/rad\], > 0 (magnitude; ISO sign dropped).
    pub ky: f64,
    /// Longitudinal relaxation length σκ \[m\] (MF 5.2 transient terms, `PTX*`).
    pub sigma_kappa: f64,
    /// Lateral relaxation length σα \[m\] (MF 5.2 transient terms, `PTY*`).
    pub sigma_alpha: f64,
}

/// [`LoadTerms`] of four wheels, one lane each.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LoadTerms4 {
    /// Vertical loads Fz \[N\] (≥ 0).
    pub fz: F4,
    /// Normalised load changes dfz \[-\].
    pub dfz: F4,
    /// Longitudinal slip stiffnesses Kxκ \[N\].
    pub kx: F4,
    /// Cornering stiffnesses Kyα \[N/rad\] (magnitude).
    pub ky: F4,
    /// Longitudinal relaxation lengths σκ \[m\].
    pub sigma_kappa: F4,
    /// Lateral relaxation lengths σα \[m\].
    pub sigma_alpha: F4,
}

impl LoadTerms4 {
    /// The same wheel in all four lanes.
    fn splat(lt: &LoadTerms) -> LoadTerms4 {
        LoadTerms4 {
            fz: F4::splat(lt.fz),
            dfz: F4::splat(lt.dfz),
            kx: F4::splat(lt.kx),
            ky: F4::splat(lt.ky),
            sigma_kappa: F4::splat(lt.sigma_kappa),
            sigma_alpha: F4::splat(lt.sigma_alpha),
        }
    }
}

/// Tyre forces in the wheel frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TyreForces {
    /// Longitudinal force Fx \[N\], + forward (drive).
    pub fx: f64,
    /// Lateral force Fy \[N\], + to the left (ISO 8855 wheel axes).
    pub fy: f64,
}

/// Combined-slip forces and pure-slip secant ratios of four wheels
/// ([`TyreParams::forces_and_secants_4`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TyreForces4 {
    /// Longitudinal forces Fx \[N\], wheel axes.
    pub fx: F4,
    /// Lateral forces Fy \[N\], wheel axes.
    pub fy: F4,
    /// Secant ratios gx = Fx0/(Kxκ κ) \[-\], in \[0, 1\].
    pub gx: F4,
    /// Secant ratios gy = Fy0/(Kyα tan α) \[-\], in \[0, 1\].
    pub gy: F4,
}

impl TyreParams {
    fn fz0(&self) -> f64 {
        self.fnomin * self.lfzo
    }

    /// Load-dependent terms at vertical load `fz` \[N\] (clamped at ≥ 0).
    pub fn load_terms(&self, fz: f64) -> LoadTerms {
        let lt = self.load_terms_4(F4::splat(fz));
        LoadTerms {
            fz: lt.fz.0[0],
            dfz: lt.dfz.0[0],
            kx: lt.kx.0[0],
            ky: lt.ky.0[0],
            sigma_kappa: lt.sigma_kappa.0[0],
            sigma_alpha: lt.sigma_alpha.0[0],
        }
    }

    /// [`TyreParams::load_terms`] of four wheels at once, lane by lane.
    #[inline]
    pub fn load_terms_4(&self, fz: F4) -> LoadTerms4 {
        let fz0 = self.fz0();
        let fz = fz.max(F4::splat(0.0));
        let fzn = fz / fz0;
        let dfz = fzn - 1.0;
        let [exp_kx, exp_tx] = fast_math::exp([self.pkx3 * dfz, -self.ptx3 * dfz]);
        // γ = 0: Kyα = pKy1 Fz0' sin(2 atan(Fz / (pKy2 Fz0'))) λKy, with
        // sin(2 atan q) = 2q / (1 + q²).
        let q = fzn / self.pky2;
        let qa = fzn / self.pty2;
        LoadTerms4 {
            fz,
            dfz,
            // Kxκ = Fz (pKx1 + pKx2 dfz) exp(pKx3 dfz) λKx.
            kx: fz * (self.pkx1 + self.pkx2 * dfz) * exp_kx * self.lkx,
            ky: (self.pky1 * fz0 * 2.0 * q / (1.0 + q * q) * self.lky).abs(),
            // Relaxation lengths (MF 5.2 transient): σκ = Fz (pTx1 + pTx2 dfz) exp(−pTx3 dfz) R0/Fz0,
            // σα = pTy1 sin(2 atan(Fz / (pTy2 Fz0'))) R0.
            sigma_kappa: (fzn * (self.ptx1 + self.ptx2 * dfz) * exp_tx * self.r0)
                .max(F4::splat(SIGMA_MIN)),
            sigma_alpha: (self.pty1 * 2.0 * qa / (1.0 + qa * qa) * self.r0)
                .max(F4::splat(SIGMA_MIN)),
        }
    }

    /// Cornering stiffness Kyα at zero slip and load `fz` \[N/rad\] (positive).
    pub fn cornering_stiffness(&self, fz: f64) -> f64 {
        self.load_terms(fz).ky
    }

    /// Longitudinal slip stiffness Kxκ at zero slip and load `fz` \[N\] (per unit slip).
    pub fn slip_stiffness(&self, fz: f64) -> f64 {
        self.load_terms(fz).kx
    }

    /// Pure-slip peak longitudinal force Dx = μx Fz at road friction `mu` \[N\].
    pub fn peak_fx(&self, fz: f64, mu: f64) -> f64 {
        let lt = self.load_terms(fz);
        (self.pdx1 + self.pdx2 * lt.dfz) * self.lmux * mu * lt.fz
    }

    /// Pure-slip peak lateral force Dy = μy Fz at road friction `mu` \[N\].
    pub fn peak_fy(&self, fz: f64, mu: f64) -> f64 {
        let lt = self.load_terms(fz);
        (self.pdy1 + self.pdy2 * lt.dfz) * self.lmuy * mu * lt.fz
    }

    /// The four Magic Formula curves of four wheels, no shifts, zero camber.
    #[inline(always)]
    fn curves(&self, lt: &LoadTerms4, kappa: F4, tan_alpha: F4, mu: f64) -> Curves {
        let dfz = lt.dfz;
        let one = F4::splat(1.0);
        // Fx0: D = (pDx1 + pDx2 dfz) λμx Fz, E ≤ 1, B = Kxκ/(C D), x = κ.
        let dx = (self.pdx1 + self.pdx2 * dfz) * self.lmux * mu * lt.fz;
        let ex = ((self.pex1 + self.pex2 * dfz + self.pex3 * dfz * dfz)
            * (1.0 - self.pex4 * kappa.map(f64::signum)))
        .min(one);
        // Fy0: ISO α* = −tan α(paper); By = Kyα(ISO, < 0)/(Cy Dy), so
        // Fy = −MF(|By|, α*) = MF(|By|, tan α).
        let dy = (self.pdy1 + self.pdy2 * dfz) * self.lmuy * mu * lt.fz;
        let ey = (self.pey1 + self.pey2 * dfz).min(one);
        // Gxα: Bxα = rBx1 cos(atan(rBx2 κ)), cos(atan z) = 1/√(1+z²), x = tan α.
        let z = self.rbx2 * kappa;
        let w = self.rby2 * tan_alpha;
        let bx = [
            lt.kx / (self.pcx1 * dx) * kappa,
            lt.ky / (self.pcy1 * dy) * tan_alpha,
            self.rbx1 / (1.0 + z * z).sqrt() * tan_alpha,
            // Gyκ: Byκ = rBy1 cos(atan(rBy2 tan α)), x = κ.
            self.rby1 / (1.0 + w * w).sqrt() * kappa,
        ];
        // A lifted wheel (D = 0 makes B x undefined) has no force; a finite argument keeps the
        // curve arithmetic on its fast path.
        let loaded = lt.fz.lt(F4::splat(FZ_MIN)).map_not();
        Curves {
            bx: bx.map(|b| loaded.and(b)),
            c: [self.pcx1, self.pcy1, self.rcx1, self.rcy1],
            e: [
                ex,
                ey,
                (self.rex1 + self.rex2 * dfz).min(one),
                (self.rey1 + self.rey2 * dfz).min(one),
            ],
            d: [dx, dy],
        }
    }

    /// Pure longitudinal force Fx0(κ) \[N\] (no shifts).
    pub fn fx_pure(&self, lt: &LoadTerms, kappa: f64, mu: f64) -> f64 {
        if lt.fz < FZ_MIN {
            return 0.0;
        }
        let c = self.curves(&LoadTerms4::splat(lt), F4::splat(kappa), F4::splat(0.0), mu);
        (c.d[0] * c.sin_cos()[0]).0[0]
    }

    /// Pure lateral force Fy0 \[N\] for `tan_alpha` = tan α in the convention of paper eq. (4)
    /// (zero camber, no shifts). Positive α → positive (leftward) Fy.
    pub fn fy_pure(&self, lt: &LoadTerms, tan_alpha: f64, mu: f64) -> f64 {
        if lt.fz < FZ_MIN {
            return 0.0;
        }
        let c = self.curves(
            &LoadTerms4::splat(lt),
            F4::splat(0.0),
            F4::splat(tan_alpha),
            mu,
        );
        (c.d[1] * c.sin_cos()[1]).0[0]
    }

    /// Combined-slip forces (no shifts): Fx = Gxα Fx0, Fy = Gyκ Fy0.
    ///
    /// `kappa`: longitudinal slip \[-\], `tan_alpha`: tan α (paper eq. 4 sign), `mu`: road
    /// friction, applied as λμx = λμy = μ.
    pub fn forces(&self, lt: &LoadTerms, kappa: f64, tan_alpha: f64, mu: f64) -> TyreForces {
        self.forces_and_secants(lt, kappa, tan_alpha, mu).0
    }

    /// [`TyreParams::forces`] plus the pure-slip secant ratios gx = Fx0/(Kxκ κ) and
    /// gy = Fy0/(Kyα tan α), each in (0, 1] (1 at zero slip). They scale the relaxation lengths
    /// (σ = σ0·g, Pacejka Ch. 7, single-contact-point transient model: the carcass deflection σ·slip equals F/C_carcass and so
    /// stays bounded when the tyre slides).
    pub fn forces_and_secants(
        &self,
        lt: &LoadTerms,
        kappa: f64,
        tan_alpha: f64,
        mu: f64,
    ) -> (TyreForces, f64, f64) {
        let f = self.forces_and_secants_4(
            &LoadTerms4::splat(lt),
            F4::splat(kappa),
            F4::splat(tan_alpha),
            mu,
        );
        (
            TyreForces {
                fx: f.fx.0[0],
                fy: f.fy.0[0],
            },
            f.gx.0[0],
            f.gy.0[0],
        )
    }

    /// [`TyreParams::forces_and_secants`] of four wheels at once, with the same arithmetic.
    ///
    /// Each wheel needs four Magic Formula curves (Fx0, Fy0, Gxα, Gyκ), each a chain of
    /// atan → atan → sin/cos. They are evaluated stage by stage for all curves of all wheels
    /// with [`crate::fast_math`] (16 arc tangents at a time), so that the processor overlaps
    /// the independent evaluations.
    #[inline]
    pub fn forces_and_secants_4(
        &self,
        lt: &LoadTerms4,
        kappa: F4,
        tan_alpha: F4,
        mu: f64,
    ) -> TyreForces4 {
        let c = self.curves(lt, kappa, tan_alpha, mu);
        let [sin_x, sin_y, cos_x, cos_y] = c.sin_cos();
        let zero = F4::splat(0.0);
        let one = F4::splat(1.0);
        let fx0 = c.d[0] * sin_x;
        let fy0 = c.d[1] * sin_y;
        let secant = |f: F4, k: F4, s: F4| {
            let lin = k * s;
            let ratio = (f / lin).max(zero).min(one);
            lin.abs().lt(1e-9 * lt.fz).select(one, ratio)
        };
        let loaded = lt.fz.lt(F4::splat(FZ_MIN)).map_not();
        TyreForces4 {
            fx: loaded.and(cos_x.max(zero) * fx0),
            fy: loaded.and(cos_y.max(zero) * fy0),
            gx: loaded.select(secant(fx0, lt.kx, kappa), one),
            gy: loaded.select(secant(fy0, lt.ky, tan_alpha), one),
        }
    }
}

/// Four Magic Formula curves of four wheels, \[Fx0(κ), Fy0(tan α), Gxα(tan α), Gyκ(κ)\]:
/// y = D sin(C atan(B x − E (B x − atan(B x)))) (Pacejka Ch. 4) for Fx0 and Fy0; the
/// combined-slip weighting functions Gxα, Gyκ (zero shift) use cos instead of sin and D = 1,
/// kept ≥ 0.
#[derive(Debug, Clone, Copy)]
struct Curves {
    /// B x.
    bx: [F4; 4],
    /// C of each curve (a coefficient of the tyre).
    c: [f64; 4],
    /// E.
    e: [F4; 4],
    /// D of Fx0 and Fy0.
    d: [F4; 2],
}

impl Curves {
    /// \[sin φ of Fx0, sin φ of Fy0, cos φ of Gxα, cos φ of Gyκ\] with
    /// φ = C atan(B x − E (B x − atan(B x))).
    #[inline(always)]
    fn sin_cos(&self) -> [F4; 4] {
        let inner = fast_math::atan(self.bx);
        let outer: [F4; 4] = fast_math::atan(std::array::from_fn(|j| {
            self.bx[j] - self.e[j] * (self.bx[j] - inner[j])
        }));
        let angle = std::array::from_fn(|j| self.c[j] * outer[j]);
        let (sin, cos) = (M4::default(), M4([!0; 4]));
        fast_math::sin_or_cos(angle, [sin, sin, cos, cos])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_at_zero_slip_equals_stiffness() {
        let t = TyreParams::default();
        let lt = t.load_terms(4000.0);
        let e = 1e-7;
        let dfy = (t.fy_pure(&lt, e, 1.0) - t.fy_pure(&lt, -e, 1.0)) / (2.0 * e);
        let dfx = (t.fx_pure(&lt, e, 1.0) - t.fx_pure(&lt, -e, 1.0)) / (2.0 * e);
        assert!((dfy / lt.ky - 1.0).abs() < 1e-6, "{dfy} vs {}", lt.ky);
        assert!((dfx / lt.kx - 1.0).abs() < 1e-6, "{dfx} vs {}", lt.kx);
    }

    #[test]
    fn pure_slip_peaks_equal_d() {
        // With C > 1 the Magic Formula's sine reaches 1, so the curve's maximum is D = μ Fz.
        let t = TyreParams::default();
        for fz in [2000.0, 4850.0, 7000.0] {
            let lt = t.load_terms(fz);
            let max_fx = (0..4000)
                .map(|i| t.fx_pure(&lt, i as f64 * 1e-4, 1.0))
                .fold(0.0, f64::max);
            let max_fy = (0..4000)
                .map(|i| t.fy_pure(&lt, (i as f64 * 2e-4).tan(), 1.0))
                .fold(0.0, f64::max);
            assert!((max_fx / t.peak_fx(fz, 1.0) - 1.0).abs() < 1e-6, "{fz}");
            assert!((max_fy / t.peak_fy(fz, 1.0) - 1.0).abs() < 1e-6, "{fz}");
        }
        // Load sensitivity: μ falls with load (PDX2, PDY2 < 0).
        assert!(t.peak_fy(2000.0, 1.0) / 2000.0 > t.peak_fy(7000.0, 1.0) / 7000.0);
    }

    #[test]
    fn odd_in_alpha() {
        let t = TyreParams::default();
        let lt = t.load_terms(3500.0);
        for &(k, a) in &[(0.0, 0.05), (-0.1, 0.1), (0.05, 0.3)] {
            let p = t.forces(&lt, k, a, 1.0);
            let m = t.forces(&lt, k, -a, 1.0);
            assert_eq!(p.fx, m.fx);
            assert_eq!(p.fy, -m.fy);
        }
    }

    #[test]
    fn relaxation_lengths_in_published_band() {
        let t = TyreParams::default();
        for fz in [2600.0, 4400.0] {
            let lt = t.load_terms(fz);
            assert!(
                (0.36..=0.66).contains(&lt.sigma_alpha),
                "{}",
                lt.sigma_alpha
            );
            assert!((0.2..=1.0).contains(&lt.sigma_kappa), "{}", lt.sigma_kappa);
        }
    }
}

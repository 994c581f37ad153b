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

/// PAC2002 coefficient set (subset used with zero camber and zero asymmetry terms).
///
/// Default: the public 205/60R15 PAC2002 example set (`FNOMIN` 4850 N, `UNLOADED_RADIUS`
/// 0.344 m), as distributed with MF-Tyre/Adams examples; scale factors `L*` = 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TyreParams {
    /// `FNOMIN` nominal wheel load Fz0 \[N\]. Default 4850.
    pub fnomin: f64,
    /// `UNLOADED_RADIUS` R0 \[m\], used to scale the relaxation lengths. Default 0.344.
    pub r0: f64,
    /// `LFZO` scale factor of the nominal load \[-\]. Default 1.
    pub lfzo: f64,
    /// `LMUX` scale factor of the longitudinal peak friction \[-\]; the road friction input μ
    /// multiplies it. Default 1.
    pub lmux: f64,
    /// `LMUY` scale factor of the lateral peak friction \[-\]; the road friction input μ
    /// multiplies it. Default 1.
    pub lmuy: f64,
    /// `LKX` scale factor of the longitudinal slip stiffness \[-\]. Default 1.
    pub lkx: f64,
    /// `LKY` scale factor of the cornering stiffness \[-\]. Default 1.
    pub lky: f64,
    /// `PCX1` shape factor Cx \[-\]. Default 1.6411.
    pub pcx1: f64,
    /// `PDX1` longitudinal friction μx at Fz0 \[-\]. Default 1.1739.
    pub pdx1: f64,
    /// `PDX2` variation of μx with load \[-\]. Default −0.16395.
    pub pdx2: f64,
    /// `PEX1` curvature Ex at Fz0 \[-\]. Default 0.46403.
    pub pex1: f64,
    /// `PEX2` variation of Ex with load \[-\]. Default 0.25022.
    pub pex2: f64,
    /// `PEX3` variation of Ex with load squared \[-\]. Default 0.067842.
    pub pex3: f64,
    /// `PEX4` drive/brake asymmetry of Ex \[-\]. Default −3.7604e-5.
    pub pex4: f64,
    /// `PKX1` slip stiffness Kxκ/Fz at Fz0 \[-\]. Default 22.303.
    pub pkx1: f64,
    /// `PKX2` variation of Kxκ/Fz with load \[-\]. Default 0.48896.
    pub pkx2: f64,
    /// `PKX3` exponent of Kxκ/Fz with load \[-\]. Default 0.21253.
    pub pkx3: f64,
    /// `RBX1` slope factor of the combined-slip Fx reduction \[-\]. Default 13.276.
    pub rbx1: f64,
    /// `RBX2` variation of that slope with κ \[-\]. Default −13.778.
    pub rbx2: f64,
    /// `RCX1` shape factor of the combined-slip Fx reduction \[-\]. Default 1.2568.
    pub rcx1: f64,
    /// `REX1` curvature of the combined-slip Fx reduction \[-\]. Default 0.65225.
    pub rex1: f64,
    /// `REX2` variation of that curvature with load \[-\]. Default −0.24948.
    pub rex2: f64,
    /// `PCY1` shape factor Cy \[-\]. Default 1.3507.
    pub pcy1: f64,
    /// `PDY1` lateral friction μy at Fz0 \[-\]. Default 1.0489.
    pub pdy1: f64,
    /// `PDY2` variation of μy with load \[-\]. Default −0.18033.
    pub pdy2: f64,
    /// `PEY1` curvature Ey at Fz0 \[-\]. Default −0.0074722.
    pub pey1: f64,
    /// `PEY2` variation of Ey with load \[-\]. Default −0.0063208.
    pub pey2: f64,
    /// `PKY1` maximum of Kyα/Fz0 \[-\] (negative in the ISO convention). Default −21.92.
    pub pky1: f64,
    /// `PKY2` load (÷ Fz0) at which Kyα peaks \[-\]. Default 2.0012.
    pub pky2: f64,
    /// `RBY1` slope factor of the combined-slip Fy reduction \[-\]. Default 7.1433.
    pub rby1: f64,
    /// `RBY2` variation of that slope with α \[-\]. Default 9.1916.
    pub rby2: f64,
    /// `RCY1` shape factor of the combined-slip Fy reduction \[-\]. Default 1.0719.
    pub rcy1: f64,
    /// `REY1` curvature of the combined-slip Fy reduction \[-\]. Default −0.27572.
    pub rey1: f64,
    /// `REY2` variation of that curvature with load \[-\]. Default 0.32802.
    pub rey2: f64,
    /// `PTX1` longitudinal relaxation length σκ/R0 at Fz0 \[-\]. Default 2.3657.
    pub ptx1: f64,
    /// `PTX2` variation of σκ with load \[-\]. Default 1.4112.
    pub ptx2: f64,
    /// `PTX3` exponent of σκ with load \[-\]. Default 0.56626.
    pub ptx3: f64,
    /// `PTY1` peak of the lateral relaxation length σα/R0 \[-\]. Default 2.1439.
    pub pty1: f64,
    /// `PTY2` load (÷ Fz0) at which σα peaks \[-\]. Default 1.9829.
    pub pty2: f64,
}

impl Default for TyreParams {
    fn default() -> Self {
        TyreParams {
            fnomin: 4850.0,
            r0: 0.344,
            lfzo: 1.0,
            lmux: 1.0,
            lmuy: 1.0,
            lkx: 1.0,
            lky: 1.0,
            pcx1: 1.6411,
            pdx1: 1.1739,
            pdx2: -0.16395,
            pex1: 0.46403,
            pex2: 0.25022,
            pex3: 0.067842,
            pex4: -3.7604e-5,
            pkx1: 22.303,
            pkx2: 0.48896,
            pkx3: 0.21253,
            rbx1: 13.276,
            rbx2: -13.778,
            rcx1: 1.2568,
            rex1: 0.65225,
            rex2: -0.24948,
            pcy1: 1.3507,
            pdy1: 1.0489,
            pdy2: -0.18033,
            pey1: -0.0074722,
            pey2: -0.0063208,
            pky1: -21.92,
            pky2: 2.0012,
            rby1: 7.1433,
            rby2: 9.1916,
            rcy1: 1.0719,
            rey1: -0.27572,
            rey2: 0.32802,
            ptx1: 2.3657,
            ptx2: 1.4112,
            ptx3: 0.56626,
            pty1: 2.1439,
            pty2: 1.9829,
        }
    }
}

/// Smallest relaxation length used \[m\], so that an unloaded wheel (Fz → 0) keeps a finite
/// relaxation rate.
pub const SIGMA_MIN: f64 = 0.05;

/// Loads below this \[N\] produce no tyre force (wheel lifted off).
pub const FZ_MIN: f64 = 1.0;

/// Load-dependent tyre quantities, evaluated once per wheel and derivative evaluation.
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

/// Tyre forces in the wheel frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TyreForces {
    /// Longitudinal force Fx \[N\], + forward (drive).
    pub fx: f64,
    /// Lateral force Fy \[N\], + to the left (ISO 8855 wheel axes).
    pub fy: f64,
}

impl TyreParams {
    fn fz0(&self) -> f64 {
        self.fnomin * self.lfzo
    }

    /// Load-dependent terms at vertical load `fz` \[N\] (clamped at ≥ 0).
    pub fn load_terms(&self, fz: f64) -> LoadTerms {
        self.load_terms_n(&[fz])[0]
    }

    /// [`TyreParams::load_terms`] of `N` wheels at once: the same arithmetic, but the
    /// exponentials of all wheels are evaluated one after the other, so that the processor
    /// overlaps these independent calls instead of waiting for each result.
    pub fn load_terms_n<const N: usize>(&self, fz: &[f64; N]) -> [LoadTerms; N] {
        let fz0 = self.fz0();
        let fz = fz.map(|f| f.max(0.0));
        let fzn = fz.map(|f| f / fz0);
        let dfz = fzn.map(|f| f - 1.0);
        let exp_kx = dfz.map(|d| (self.pkx3 * d).exp());
        let exp_tx = dfz.map(|d| (-self.ptx3 * d).exp());
        std::array::from_fn(|i| {
            let (fz, fzn, dfz) = (fz[i], fzn[i], dfz[i]);
            // Kxκ = Fz (pKx1 + pKx2 dfz) exp(pKx3 dfz) λKx.
            let kx = fz * (self.pkx1 + self.pkx2 * dfz) * exp_kx[i] * self.lkx;
            // γ = 0: Kyα = pKy1 Fz0' sin(2 atan(Fz / (pKy2 Fz0'))) λKy, with
            // sin(2 atan q) = 2q / (1 + q²).
            let q = fzn / self.pky2;
            let ky = (self.pky1 * fz0 * 2.0 * q / (1.0 + q * q) * self.lky).abs();
            // Relaxation lengths (MF 5.2 transient): σκ = Fz (pTx1 + pTx2 dfz) exp(−pTx3 dfz) R0/Fz0,
            // σα = pTy1 sin(2 atan(Fz / (pTy2 Fz0'))) R0.
            let sigma_kappa =
                (fzn * (self.ptx1 + self.ptx2 * dfz) * exp_tx[i] * self.r0).max(SIGMA_MIN);
            let qa = fzn / self.pty2;
            let sigma_alpha = (self.pty1 * 2.0 * qa / (1.0 + qa * qa) * self.r0).max(SIGMA_MIN);
            LoadTerms {
                fz,
                dfz,
                kx,
                ky,
                sigma_kappa,
                sigma_alpha,
            }
        })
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

    /// Magic Formula coefficients of the pure longitudinal force Fx0(κ) (no shifts).
    fn fx_curve(&self, lt: &LoadTerms, kappa: f64, mu: f64) -> Curve {
        let cx = self.pcx1;
        let dx = (self.pdx1 + self.pdx2 * lt.dfz) * self.lmux * mu * lt.fz;
        let ex = ((self.pex1 + self.pex2 * lt.dfz + self.pex3 * lt.dfz * lt.dfz)
            * (1.0 - self.pex4 * kappa.signum()))
        .min(1.0);
        let bx = lt.kx / (cx * dx);
        Curve {
            bx: bx * kappa,
            c: cx,
            e: ex,
            d: dx,
        }
    }

    /// Magic Formula coefficients of the pure lateral force Fy0(tan α) (zero camber, no shifts).
    fn fy_curve(&self, lt: &LoadTerms, tan_alpha: f64, mu: f64) -> Curve {
        let cy = self.pcy1;
        let dy = (self.pdy1 + self.pdy2 * lt.dfz) * self.lmuy * mu * lt.fz;
        let ey = (self.pey1 + self.pey2 * lt.dfz).min(1.0);
        // ISO: α* = −tan α(paper); By = Kyα(ISO, < 0)/(Cy Dy). Fy = −MF(|By|, α*) = MF(|By|, tanα).
        let by = lt.ky / (cy * dy);
        Curve {
            bx: by * tan_alpha,
            c: cy,
            e: ey,
            d: dy,
        }
    }

    /// Pure longitudinal force Fx0(κ) \[N\] (no shifts).
    pub fn fx_pure(&self, lt: &LoadTerms, kappa: f64, mu: f64) -> f64 {
        if lt.fz < FZ_MIN {
            return 0.0;
        }
        self.fx_curve(lt, kappa, mu).sin_value()
    }

    /// Pure lateral force Fy0 \[N\] for `tan_alpha` = tan α in the convention of paper eq. (4)
    /// (zero camber, no shifts). Positive α → positive (leftward) Fy.
    pub fn fy_pure(&self, lt: &LoadTerms, tan_alpha: f64, mu: f64) -> f64 {
        if lt.fz < FZ_MIN {
            return 0.0;
        }
        self.fy_curve(lt, tan_alpha, mu).sin_value()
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
        self.forces_and_secants_n(&[*lt], &[kappa], &[tan_alpha], mu)[0]
    }

    /// [`TyreParams::forces_and_secants`] of `N` wheels at once, with the same arithmetic.
    ///
    /// Each wheel needs four Magic Formula curves (Fx0, Fy0, Gxα, Gyκ), each a chain of
    /// atan → atan → sin/cos. Evaluated wheel by wheel, every call waits for the previous one;
    /// here all inner `atan`s are evaluated first, then all outer ones, then the sines and
    /// cosines, so that the processor overlaps independent calls.
    pub fn forces_and_secants_n<const N: usize>(
        &self,
        lt: &[LoadTerms; N],
        kappa: &[f64; N],
        tan_alpha: &[f64; N],
        mu: f64,
    ) -> [(TyreForces, f64, f64); N] {
        // Curves per wheel: [Fx0(κ), Fy0(tan α), Gxα(tan α), Gyκ(κ)].
        let curves: [[Curve; 4]; N] = std::array::from_fn(|i| {
            let (lt, kappa, tan_alpha) = (&lt[i], kappa[i], tan_alpha[i]);
            // Bxα = rBx1 cos(atan(rBx2 κ)), cos(atan z) = 1/√(1+z²).
            let z = self.rbx2 * kappa;
            let bxa = self.rbx1 / (1.0 + z * z).sqrt();
            let exa = (self.rex1 + self.rex2 * lt.dfz).min(1.0);
            let w = self.rby2 * tan_alpha;
            let byk = self.rby1 / (1.0 + w * w).sqrt();
            let eyk = (self.rey1 + self.rey2 * lt.dfz).min(1.0);
            [
                self.fx_curve(lt, kappa, mu),
                self.fy_curve(lt, tan_alpha, mu),
                Curve::weight(bxa, self.rcx1, exa, tan_alpha),
                Curve::weight(byk, self.rcy1, eyk, kappa),
            ]
        });
        let inner = curves.map(|w| w.map(|c| c.bx.atan()));
        let angle: [[f64; 4]; N] =
            std::array::from_fn(|i| std::array::from_fn(|j| curves[i][j].angle(inner[i][j])));
        let sin = angle.map(|a| [a[0].sin(), a[1].sin()]);
        let cos = angle.map(|a| [a[2].cos(), a[3].cos()]);
        std::array::from_fn(|i| {
            let lt = &lt[i];
            if lt.fz < FZ_MIN {
                return (TyreForces::default(), 1.0, 1.0);
            }
            let fx0 = curves[i][0].d * sin[i][0];
            let fy0 = curves[i][1].d * sin[i][1];
            let gxa = cos[i][0].max(0.0);
            let gyk = cos[i][1].max(0.0);
            let secant = |f: f64, k: f64, s: f64| {
                let lin = k * s;
                if lin.abs() < 1e-9 * lt.fz {
                    1.0
                } else {
                    (f / lin).clamp(0.0, 1.0)
                }
            };
            (
                TyreForces {
                    fx: gxa * fx0,
                    fy: gyk * fy0,
                },
                secant(fx0, lt.kx, kappa[i]),
                secant(fy0, lt.ky, tan_alpha[i]),
            )
        })
    }
}

/// One Magic Formula curve at one slip value x, y = D sin(C atan(B x − E (B x − atan(B x))))
/// (Pacejka Ch. 4), split into its stages so that several curves can be evaluated side by side.
///
/// The combined-slip weighting functions (Gxα, Gyκ, zero shift) use the same form with cos
/// instead of sin and D = 1, kept ≥ 0.
#[derive(Debug, Clone, Copy)]
struct Curve {
    /// B x.
    bx: f64,
    /// C.
    c: f64,
    /// E.
    e: f64,
    /// D (unused by the weighting functions).
    d: f64,
}

impl Curve {
    fn weight(b: f64, c: f64, e: f64, x: f64) -> Curve {
        Curve {
            bx: b * x,
            c,
            e,
            d: 1.0,
        }
    }

    /// C atan(B x − E (B x − atan(B x))), given `inner` = atan(B x).
    #[inline]
    fn angle(&self, inner: f64) -> f64 {
        self.c * (self.bx - self.e * (self.bx - inner)).atan()
    }

    /// D sin(angle), all stages at once.
    fn sin_value(&self) -> f64 {
        self.d * self.angle(self.bx.atan()).sin()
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

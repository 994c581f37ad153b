//! The MF 5.2 (PAC2002) coefficient set of the tyre and its defaults.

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

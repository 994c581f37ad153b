//! Plant parameters: one documented struct, C-Class hatchback defaults, validation, and the
//! parameters the selected model ignores.
//!
//! Sources named in the field docs:
//! - **CarSim C-Class**: the CarSim "C-Class Hatchback" data set as cited across open sources
//!   (total mass 1412 kg, sprung yaw inertia 1536.7 kg·m², wheelbase 2.91 m, track 1.675 m,
//!   CG height 0.54 m, wheel radius 0.325 m).
//! - **PAC2002 205/60R15**: the public MF 5.2 example tyre set (see [`TyreParams`]).
//! - **assumed**: engineering values for a C-segment car chosen here, not taken from a data set.

use crate::tyre::TyreParams;
use std::fmt;

mod ignored;
pub use ignored::IgnoredParam;

/// Standard gravity \[m/s²\].
pub const G: f64 = 9.80665;

/// Which vehicle model the plant integrates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[repr(i32)]
pub enum ModelKind {
    /// Single-track model of paper eq. (1)–(4): linear tyres Cf, Cr (`model = 1`).
    SingleTrack = 1,
    /// Two-track model with MF 5.2 combined-slip tyres, wheel spin, load transfer (`model = 2`).
    #[default]
    TwoTrack = 2,
}

impl TryFrom<i32> for ModelKind {
    type Error = ParamError;
    fn try_from(v: i32) -> Result<Self, ParamError> {
        match v {
            1 => Ok(ModelKind::SingleTrack),
            2 => Ok(ModelKind::TwoTrack),
            _ => Err(ParamError {
                name: "model",
                value: f64::from(v),
                allowed: "1 (single-track, paper eq. 1-4) or 2 (two-track, MF 5.2 tyres)",
            }),
        }
    }
}

impl From<ModelKind> for i32 {
    /// The `model` code: 1 = single-track, 2 = two-track.
    fn from(m: ModelKind) -> i32 {
        m as i32
    }
}

/// The fixed-step method of each substep (`integrator`).
///
/// Both advance the chassis, wheel, tyre-relaxation and load-transfer states over the same
/// substep grid (`dt_max`) with the inputs held and the actuators advanced per substep as before;
/// they differ in the derivative evaluations per substep and the order of the local error.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[repr(i32)]
pub enum Integrator {
    /// Classical fourth-order Runge–Kutta, 4 evaluations per substep (`integrator = 1`; issue 3's
    /// method, the default until issue 12).
    Rk4 = 1,
    /// Explicit midpoint rule (second order), 2 evaluations per substep (`integrator = 2`, the
    /// default): half the arithmetic of model 2, which meets issue 12's 12 µs per 10 ms step;
    /// its error against RK4 is measured in `docs/plant.md`, "Performance".
    #[default]
    Midpoint = 2,
}

impl TryFrom<i32> for Integrator {
    type Error = ParamError;
    fn try_from(v: i32) -> Result<Self, ParamError> {
        match v {
            1 => Ok(Integrator::Rk4),
            2 => Ok(Integrator::Midpoint),
            _ => Err(ParamError {
                name: "integrator",
                value: f64::from(v),
                allowed: "1 (classical RK4) or 2 (explicit midpoint, second order)",
            }),
        }
    }
}

impl From<Integrator> for i32 {
    /// The `integrator` code: 1 = RK4, 2 = explicit midpoint.
    fn from(m: Integrator) -> i32 {
        m as i32
    }
}

/// An invalid parameter: which one, the value seen, and what is allowed.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamError {
    /// Parameter name as exposed by the FMU (e.g. `"m"`, `"Iz"`, `"steer_delay"`).
    pub name: &'static str,
    /// The value that was rejected.
    pub value: f64,
    /// What is allowed, in words.
    pub allowed: &'static str,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "parameter `{}` = {} is invalid: must be {}",
            self.name, self.value, self.allowed
        )
    }
}

impl std::error::Error for ParamError {}

/// All plant parameters (SI units). Field docs give unit, default and source; the FMU name of
/// each parameter is given in backticks where it differs from the field name.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantParams {
    /// `model`: 1 = single-track (paper eq. 1–4), 2 = two-track. Default 2.
    pub model: ModelKind,
    /// `m`: total vehicle mass \[kg\]. Default 1412 (CarSim C-Class; the paper's run uses 1410).
    pub m: f64,
    /// `Iz`: yaw moment of inertia of the whole vehicle \[kg·m²\]. Default 1964 (CarSim C-Class
    /// sprung 1536.7 plus the unsprung corner masses at the wheel positions; the planar body
    /// carries the total mass, so it needs the total inertia).
    pub iz: f64,
    /// `lf`: CG to front axle \[m\]. Default 1.06 (CarSim C-Class, range 1.015–1.06 cited).
    pub lf: f64,
    /// `lr`: CG to rear axle \[m\]. Default 1.85 (CarSim C-Class, wheelbase 2.91 m).
    pub lr: f64,
    /// `Cf`: front axle cornering stiffness for `model = 1` \[N/rad\]. Default 160000 (= 2 Kyα of
    /// the default PAC2002 tyre at the static front wheel load, 159 988 rounded). `model = 2`
    /// ignores it (see [`PlantParams::ignored`]): its tyres' cornering stiffness scales with
    /// `tyre_lky`.
    pub cf: f64,
    /// `Cr`: rear axle cornering stiffness for `model = 1` \[N/rad\]. Default 103500 (= 2 Kyα at
    /// the static rear wheel load, 103 539 rounded). `model = 2` ignores it, as `Cf`.
    pub cr: f64,
    /// `X0`: initial ground x position of the CG \[m\]. Default 0.
    pub x0: f64,
    /// `Y0`: initial ground y position of the CG \[m\]. Default 0.
    pub y0: f64,
    /// `psi0`: initial yaw angle \[rad\]. Default 0.
    pub psi0: f64,
    /// `vx0`: initial longitudinal speed \[m/s\] (wheels rolling freely at vx0). Default 20.
    pub vx0: f64,
    /// `dt_max`: largest integration substep \[s\]; also the sample period of the dead-time buffers.
    /// Default 1e-3 (issue 3: ≤ 1 ms); in [1e-5, 0.01].
    pub dt_max: f64,
    /// `integrator`: the method of each substep. Default [`Integrator::Midpoint`] (2);
    /// [`Integrator::Rk4`] (1) is issue 3's classical RK4.
    pub integrator: Integrator,
    /// `track_f`: front track width \[m\]. Default 1.675 (CarSim C-Class).
    pub track_f: f64,
    /// `track_r`: rear track width \[m\]. Default 1.675 (CarSim C-Class).
    pub track_r: f64,
    /// `h_cg`: CG height above ground \[m\]. Default 0.54 (CarSim C-Class).
    pub h_cg: f64,
    /// `r_wheel`: effective rolling radius, also the torque arm \[m\]. Default 0.325 (CarSim
    /// C-Class).
    pub r_wheel: f64,
    /// `Iw`: spin inertia of one wheel (wheel, tyre, brake disc) \[kg·m²\]. Default 0.9 (assumed,
    /// typical for a 15" steel wheel with tyre; driveline inertia not included).
    pub iw: f64,
    /// `rho_air`: air density \[kg/m³\]. Default 1.206 (ISO standard atmosphere at 20 °C).
    pub rho_air: f64,
    /// `CdA`: drag coefficient times frontal area \[m²\]. Default 0.66 (assumed: Cd 0.30,
    /// A 2.2 m², typical C-segment hatchback).
    pub cd_a: f64,
    /// `f_roll`: rolling resistance coefficient My/(Fz R) \[-\]. Default 0.01 (PAC2002 205/60R15
    /// `QSY1`).
    pub f_roll: f64,
    /// `v_roll`: speed scale of the smooth sign in the rolling resistance \[m/s\]: the moment is
    /// f_roll Fz R tanh(v/v_roll). Default 0.1 (assumed; avoids a discontinuity at standstill).
    pub v_roll: f64,
    /// `tau_load`: first-order lag of the load transfer, standing in for pitch and roll
    /// dynamics \[s\], ≥ `dt_max`. Default 0.1 (assumed; ≈ 1/(2π·1.5 Hz) body roll mode).
    pub tau_load: f64,
    /// `roll_share_f`: front share of the lateral load transfer (roll stiffness distribution)
    /// \[-\]. Default 0.55 (assumed, typical front-biased FWD hatchback).
    pub roll_share_f: f64,
    /// `drive_share_f`: share of the drive torque on the front axle \[-\]. Default 1.0
    /// (front-wheel drive, as the C-Class hatchback). Open differentials: equal torque left/right.
    pub drive_share_f: f64,
    /// `steer_delay`: steering dead time \[s\]. Default 0.05 (issue 3).
    pub steer_delay: f64,
    /// `steer_tau`: steering first-order lag \[s\]. Default 0.10 (issue 3).
    pub steer_tau: f64,
    /// `steer_rate_max`: road-wheel steering rate limit \[rad/s\]. Default 0.5236 (30 °/s, issue 3).
    pub steer_rate_max: f64,
    /// `steer_max`: road-wheel angle limit \[rad\]. Default 0.6 (≈ 34°, assumed typical lock).
    pub steer_max: f64,
    /// `fx_delay`: dead time of the longitudinal force command \[s\]. Default 0.05 (assumed, as
    /// the steering).
    pub fx_delay: f64,
    /// `fx_tau`: first-order lag of the longitudinal force command \[s\]. Default 0.10 (assumed,
    /// brake pressure build-up / engine torque response).
    pub fx_tau: f64,
    /// `brake_omega_eps`: wheel speed scale of the smooth brake-torque sign \[rad/s\]; brake
    /// torque = Tb tanh(ω/ε). Default 2.0 (assumed; keeps the locked-wheel equation non-stiff
    /// for 1 ms substeps, a locked wheel creeps at ω ≲ ε).
    pub brake_omega_eps: f64,
    /// `v_low`: below this speed \[m/s\] the tyres get extra slip-velocity damping (two-track) and
    /// the single-track slip angles blend to kinematic steering. Default 1.0 (assumed).
    pub v_low: f64,
    /// `c_low`: tyre slip-velocity damping at standstill \[N·s/m\], faded out at `v_low`.
    /// Default 3000 (assumed; ≈ critical damping of the wheel-spin/relaxation mode).
    pub c_low: f64,
    /// MF 5.2 tyre coefficients (all four tyres alike). Default PAC2002 205/60R15.
    pub tyre: TyreParams,
}

impl Default for PlantParams {
    fn default() -> Self {
        PlantParams {
            model: ModelKind::TwoTrack,
            m: 1412.0,
            iz: 1964.0,
            lf: 1.06,
            lr: 1.85,
            cf: 160_000.0,
            cr: 103_500.0,
            x0: 0.0,
            y0: 0.0,
            psi0: 0.0,
            vx0: 20.0,
            dt_max: 1e-3,
            integrator: Integrator::Midpoint,
            track_f: 1.675,
            track_r: 1.675,
            h_cg: 0.54,
            r_wheel: 0.325,
            iw: 0.9,
            rho_air: 1.206,
            cd_a: 0.66,
            f_roll: 0.01,
            v_roll: 0.1,
            tau_load: 0.1,
            roll_share_f: 0.55,
            drive_share_f: 1.0,
            steer_delay: 0.05,
            steer_tau: 0.10,
            steer_rate_max: 30f64.to_radians(),
            steer_max: 0.6,
            fx_delay: 0.05,
            fx_tau: 0.10,
            brake_omega_eps: 2.0,
            v_low: 1.0,
            c_low: 3000.0,
            tyre: TyreParams::default(),
        }
    }
}

fn check(name: &'static str, v: f64, ok: bool, allowed: &'static str) -> Result<(), ParamError> {
    if v.is_finite() && ok {
        Ok(())
    } else {
        Err(ParamError {
            name,
            value: v,
            allowed,
        })
    }
}

impl PlantParams {
    /// Wheelbase L = lf + lr \[m\].
    pub fn wheelbase(&self) -> f64 {
        self.lf + self.lr
    }

    /// Checks every parameter; the first invalid one is reported.
    pub fn validate(&self) -> Result<(), ParamError> {
        const POS: &str = "finite and > 0";
        const NONNEG: &str = "finite and >= 0";
        const ANY: &str = "finite";
        let pos = |n, v: f64| check(n, v, v > 0.0, POS);
        let nonneg = |n, v: f64| check(n, v, v >= 0.0, NONNEG);
        let any = |n, v: f64| check(n, v, true, ANY);
        pos("m", self.m)?;
        pos("Iz", self.iz)?;
        pos("lf", self.lf)?;
        pos("lr", self.lr)?;
        pos("Cf", self.cf)?;
        pos("Cr", self.cr)?;
        any("X0", self.x0)?;
        any("Y0", self.y0)?;
        any("psi0", self.psi0)?;
        any("vx0", self.vx0)?;
        check(
            "dt_max",
            self.dt_max,
            (1e-5..=0.01).contains(&self.dt_max),
            "in [1e-5, 0.01] s",
        )?;
        pos("track_f", self.track_f)?;
        pos("track_r", self.track_r)?;
        nonneg("h_cg", self.h_cg)?;
        pos("r_wheel", self.r_wheel)?;
        pos("Iw", self.iw)?;
        nonneg("rho_air", self.rho_air)?;
        nonneg("CdA", self.cd_a)?;
        nonneg("f_roll", self.f_roll)?;
        pos("v_roll", self.v_roll)?;
        check(
            "tau_load",
            self.tau_load,
            self.tau_load >= self.dt_max,
            "finite and >= dt_max (the lag is integrated with the substeps)",
        )?;
        check(
            "roll_share_f",
            self.roll_share_f,
            (0.0..=1.0).contains(&self.roll_share_f),
            "in [0, 1]",
        )?;
        check(
            "drive_share_f",
            self.drive_share_f,
            (0.0..=1.0).contains(&self.drive_share_f),
            "in [0, 1]",
        )?;
        check(
            "steer_delay",
            self.steer_delay,
            (0.0..=1.0).contains(&self.steer_delay),
            "in [0, 1] s",
        )?;
        nonneg("steer_tau", self.steer_tau)?;
        pos("steer_rate_max", self.steer_rate_max)?;
        check(
            "steer_max",
            self.steer_max,
            self.steer_max > 0.0 && self.steer_max <= 1.2,
            "in (0, 1.2] rad",
        )?;
        check(
            "fx_delay",
            self.fx_delay,
            (0.0..=1.0).contains(&self.fx_delay),
            "in [0, 1] s",
        )?;
        nonneg("fx_tau", self.fx_tau)?;
        pos("brake_omega_eps", self.brake_omega_eps)?;
        pos("v_low", self.v_low)?;
        nonneg("c_low", self.c_low)?;
        let t = &self.tyre;
        pos("tyre_fnomin", t.fnomin)?;
        pos("tyre_r0", t.r0)?;
        pos("tyre_lfzo", t.lfzo)?;
        pos("tyre_lmux", t.lmux)?;
        pos("tyre_lmuy", t.lmuy)?;
        pos("tyre_lkx", t.lkx)?;
        pos("tyre_lky", t.lky)?;
        pos("tyre_pcx1", t.pcx1)?;
        pos("tyre_pdx1", t.pdx1)?;
        pos("tyre_pcy1", t.pcy1)?;
        pos("tyre_pdy1", t.pdy1)?;
        pos("tyre_pkx1", t.pkx1)?;
        check("tyre_pky1", t.pky1, t.pky1 != 0.0, "finite and non-zero")?;
        pos("tyre_pky2", t.pky2)?;
        pos("tyre_rbx1", t.rbx1)?;
        pos("tyre_rcx1", t.rcx1)?;
        pos("tyre_rby1", t.rby1)?;
        pos("tyre_rcy1", t.rcy1)?;
        pos("tyre_ptx1", t.ptx1)?;
        pos("tyre_pty1", t.pty1)?;
        pos("tyre_pty2", t.pty2)?;
        for (n, v) in [
            ("tyre_pdx2", t.pdx2),
            ("tyre_pex1", t.pex1),
            ("tyre_pex2", t.pex2),
            ("tyre_pex3", t.pex3),
            ("tyre_pex4", t.pex4),
            ("tyre_pkx2", t.pkx2),
            ("tyre_pkx3", t.pkx3),
            ("tyre_rbx2", t.rbx2),
            ("tyre_rex1", t.rex1),
            ("tyre_rex2", t.rex2),
            ("tyre_pdy2", t.pdy2),
            ("tyre_pey1", t.pey1),
            ("tyre_pey2", t.pey2),
            ("tyre_rby2", t.rby2),
            ("tyre_rey1", t.rey1),
            ("tyre_rey2", t.rey2),
            ("tyre_ptx2", t.ptx2),
            ("tyre_ptx3", t.ptx3),
        ] {
            any(n, v)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        PlantParams::default().validate().unwrap();
    }

    #[test]
    fn error_names_parameter_and_value() {
        let p = PlantParams {
            m: -3.0,
            ..PlantParams::default()
        };
        let e = p.validate().unwrap_err();
        assert_eq!(e.name, "m");
        assert_eq!(
            e.to_string(),
            "parameter `m` = -3 is invalid: must be finite and > 0"
        );
        let e = ModelKind::try_from(7).unwrap_err();
        assert!(e.to_string().contains("`model` = 7"), "{e}");
    }

    #[test]
    fn model_codes_round_trip() {
        for m in [ModelKind::SingleTrack, ModelKind::TwoTrack] {
            assert_eq!(ModelKind::try_from(i32::from(m)), Ok(m));
        }
        assert_eq!(i32::from(ModelKind::SingleTrack), 1);
    }
}

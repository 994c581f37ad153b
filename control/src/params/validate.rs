//! [`ControllerParams::validate`]: ranges and consistency of every parameter, whatever the
//! controller. The rule for `gamma_factor` is the synthesis's own
//! ([`crate::lmi::SynthesisOptions::check_gamma_factor`]), so both give the same words.

use super::{ControllerParams, ParamError};
use crate::lmi::SynthesisOptions;

fn check(name: &'static str, value: f64, ok: bool, requirement: &str) -> Result<(), ParamError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(ParamError {
            name,
            value,
            requirement: requirement.to_string(),
        })
    }
}

impl ControllerParams {
    /// Check ranges and consistency; the first violation is returned with the value seen.
    pub fn validate(&self) -> Result<(), ParamError> {
        let p = self;
        check(
            "controller",
            p.controller as f64,
            p.kind().is_some(),
            "must be 1, 2, 3 or 4",
        )?;
        check(
            "v_cruise",
            p.v_cruise,
            p.v_cruise > 0.0 && p.v_cruise <= 100.0,
            "must be in (0, 100] m/s",
        )?;
        check(
            "mu_est",
            p.mu_est,
            p.mu_est > 0.0 && p.mu_est <= 2.0,
            "must be in (0, 2]",
        )?;
        for (n, v) in [("m_nom", p.m_nom), ("m_min", p.m_min), ("m_max", p.m_max)] {
            check(n, v, v > 0.0, "must be > 0 kg")?;
        }
        for (n, v) in [
            ("Iz_nom", p.iz_nom),
            ("Iz_min", p.iz_min),
            ("Iz_max", p.iz_max),
        ] {
            check(n, v, v > 0.0, "must be > 0 kg·m²")?;
        }
        check(
            "m_min",
            p.m_min,
            p.m_min <= p.m_max,
            &format!("must be ≤ m_max = {}", p.m_max),
        )?;
        check(
            "Iz_min",
            p.iz_min,
            p.iz_min <= p.iz_max,
            &format!("must be ≤ Iz_max = {}", p.iz_max),
        )?;
        for (n, v) in [
            ("lf", p.lf),
            ("lr", p.lr),
            ("h_g", p.h_g),
            ("track", p.track),
        ] {
            check(n, v, v > 0.0 && v < 10.0, "must be in (0, 10) m")?;
        }
        for (n, v) in [("Cf0", p.cf0), ("Cr0", p.cr0)] {
            check(n, v, v > 0.0, "must be > 0 N/rad")?;
        }
        check(
            "C_unc",
            p.c_unc,
            (0.0..1.0).contains(&p.c_unc),
            "must be in [0, 1)",
        )?;
        check(
            "vx_min",
            p.vx_min,
            p.vx_min > 0.0,
            "must be > 0 m/s (1/vx is a scheduling variable)",
        )?;
        check(
            "vx_max",
            p.vx_max,
            p.vx_max > p.vx_min,
            &format!("must be > vx_min = {}", p.vx_min),
        )?;
        let synthesis = SynthesisOptions {
            gamma_factor: p.gamma_factor,
            ..SynthesisOptions::default()
        };
        if let Err(requirement) = synthesis.check_gamma_factor() {
            return Err(ParamError {
                name: "gamma_factor",
                value: p.gamma_factor,
                requirement,
            });
        }
        check(
            "t_preview",
            p.t_preview,
            (0.0..=5.0).contains(&p.t_preview),
            "must be in [0, 5] s",
        )?;
        for (n, v) in [
            ("S_delta", p.s_delta),
            ("sf_v", p.sf_v),
            ("sf_ax", p.sf_ax),
            ("drive_share", p.drive_share),
        ] {
            check(n, v, v > 0.0 && v <= 1.0, "must be in (0, 1]")?;
        }
        check(
            "delta_max",
            p.delta_max,
            p.delta_max > 0.0 && p.delta_max < 1.5,
            "must be in (0, 1.5) rad",
        )?;
        check("ax_max", p.ax_max, p.ax_max > 0.0, "must be > 0 m/s²")?;
        check("Fx_max", p.fx_max, p.fx_max > 0.0, "must be > 0 N")?;
        check("Fx_min", p.fx_min, p.fx_min < 0.0, "must be < 0 N")?;
        for (n, v) in [
            ("xi", p.xi),
            ("eta", p.eta),
            ("k_s", p.k_s),
            ("phi", p.phi),
            ("int_max", p.int_max),
            ("rbf_step_e", p.rbf_step_e),
            ("rbf_step_i", p.rbf_step_i),
            ("rbf_width", p.rbf_width),
            ("w_max", p.w_max),
            ("lqr_r", p.lqr_r),
            ("k_stanley", p.k_stanley),
            ("k_soft", p.k_soft),
        ] {
            check(n, v, v > 0.0, "must be > 0")?;
        }
        for (n, v) in [
            ("sigma_w", p.sigma_w),
            ("sigma_m", p.sigma_m),
            ("dead_zone", p.dead_zone),
            ("leakage", p.leakage),
            ("profile_smoothing", p.profile_smoothing),
            ("lqr_q_vy", p.lqr_q_vy),
            ("lqr_q_r", p.lqr_q_r),
            ("k_yaw", p.k_yaw),
        ] {
            check(n, v, v >= 0.0, "must be ≥ 0")?;
        }
        for (n, v, lo, hi) in [
            ("steer_tau", p.steer_tau, 0.001, 2.0),
            ("steer_delay", p.steer_delay, 0.0, 1.0),
            ("steer_rate_max", p.steer_rate_max, 0.01, 10.0),
        ] {
            check(
                n,
                v,
                (lo..=hi).contains(&v),
                &format!("must be in [{lo}, {hi}]"),
            )?;
        }
        for (n, v) in [("lqr_q_ey", p.lqr_q_ey), ("lqr_q_epsi", p.lqr_q_epsi)] {
            check(
                n,
                v,
                v > 0.0,
                "must be > 0 (the LQR needs e_y and Δψ weighted to be detectable)",
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        ControllerParams::default().validate().unwrap();
    }

    #[test]
    fn precise_errors() {
        let d = ControllerParams::default();
        let e = ControllerParams { m_min: 1700.0, ..d }
            .validate()
            .unwrap_err();
        assert_eq!(e.name, "m_min");
        assert!(
            e.to_string().contains("1700") && e.to_string().contains("m_max = 1600"),
            "{e}"
        );
        let e = ControllerParams { vx_min: 0.0, ..d }
            .validate()
            .unwrap_err();
        assert_eq!((e.name, e.value), ("vx_min", 0.0));
        let e = ControllerParams { vx_max: 4.0, ..d }
            .validate()
            .unwrap_err();
        assert_eq!(e.name, "vx_max");
        let e = ControllerParams { controller: 7, ..d }
            .validate()
            .unwrap_err();
        assert_eq!((e.name, e.value), ("controller", 7.0));
        let e = ControllerParams {
            mu_est: f64::NAN,
            ..d
        }
        .validate()
        .unwrap_err();
        assert_eq!(e.name, "mu_est");
        let e = ControllerParams {
            iz_min: 2000.0,
            ..d
        }
        .validate()
        .unwrap_err();
        assert_eq!(e.name, "Iz_min");
        let e = ControllerParams { s_delta: 1.2, ..d }
            .validate()
            .unwrap_err();
        assert_eq!(e.name, "S_delta");
        let e = ControllerParams { fx_min: 10.0, ..d }
            .validate()
            .unwrap_err();
        assert_eq!(e.name, "Fx_min");
    }
}

//! The controller's inputs and outputs of one sample: [`Measurement`] (the plant's outputs) and
//! [`Command`] (the FMU's outputs, commands and diagnostics).

/// Measured vehicle state (the plant's outputs `X`, `Y`, `psi`, `vx`, `vy`, `r`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measurement {
    /// Global x of the CG \[m\].
    pub x: f64,
    /// Global y of the CG \[m\].
    pub y: f64,
    /// Yaw angle ψ \[rad\].
    pub psi: f64,
    /// Longitudinal speed v_x (body frame) \[m/s\].
    pub vx: f64,
    /// Lateral speed v_y (body frame, + left) \[m/s\].
    pub vy: f64,
    /// Yaw rate r \[rad/s\].
    pub r: f64,
}

/// Controller outputs of one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Command {
    /// Front wheel steering command δ_f after the limits (eq. 39) \[rad\].
    pub delta_cmd: f64,
    /// Longitudinal force command F_x (eq. 45 / 58) \[N\].
    pub fx_cmd: f64,
    /// Lateral error e_y (+ left of the path) \[m\].
    pub e_y: f64,
    /// Heading error Δψ = ψ − ψ_d in (−π, π] \[rad\].
    pub e_psi: f64,
    /// Arc length of the closest path point \[m\].
    pub s: f64,
    /// Path curvature ρ at s \[1/m\].
    pub kappa: f64,
    /// Mean preview curvature used by the feedforward \[1/m\].
    pub kappa_preview: f64,
    /// Reference speed v_xd from the safe speed profile \[m/s\].
    pub vx_ref: f64,
    /// Reference acceleration v̇_xd \[m/s²\].
    pub ax_ref: f64,
    /// Speed error e_x = v_xd − v_x \[m/s\].
    pub e_x: f64,
    /// Feedforward angle δ_ffw (eq. 9) \[rad\].
    pub delta_ffw: f64,
    /// Feedback angle δ_fb \[rad\].
    pub delta_fb: f64,
    /// Magnitude bound applied to δ_ffw + δ_fb (eq. 39) \[rad\].
    pub delta_limit: f64,
    /// Mass estimate 1/τ̂ \[kg\] (controller 2: m_nom).
    pub m_hat: f64,
    /// Disturbance estimate ŵ5 \[m/s²\] (controller 2: 0).
    pub w5_hat: f64,
    /// Sliding variable S (eq. 44) \[m/s\].
    pub sliding: f64,
    /// ∫e_x \[m\].
    pub int_ex: f64,
    /// The vehicle has reached (or passed) the end of the path.
    pub path_end_reached: bool,
    /// Diagnostics of the actuator-aware law (controllers 1 and 2 with `lateral_design = 2`).
    pub aware: Option<crate::lateral::aware::AwareDiagnostics>,
}

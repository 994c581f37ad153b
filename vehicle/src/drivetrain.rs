//! Drivetrain and brakes: longitudinal force command → wheel torques.
//!
//! A positive actuator force F goes to the wheels as drive torque F·R, split `drive_share_f`
//! front / rest rear, equal left/right (open differentials). A negative F becomes brake torque
//! |F|·R split between the axles in proportion to their current (dynamic) loads, equal
//! left/right. Brake torque opposes wheel rotation through tanh(ω/ε) (see
//! [`crate::PlantParams::brake_omega_eps`]).

use crate::params::PlantParams;

/// Per-wheel drive torques and brake torque magnitudes \[N·m\], order fl, fr, rl, rr.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelTorques {
    /// Drive torque per wheel \[N·m\], + forward.
    pub drive: [f64; 4],
    /// Brake torque capacity per wheel \[N·m\], ≥ 0.
    pub brake: [f64; 4],
}

/// Splits the actuator force `f_act` \[N\] into wheel torques given the wheel loads `fz`.
#[inline]
pub fn wheel_torques(p: &PlantParams, f_act: f64, fz: &[f64; 4]) -> WheelTorques {
    let r = p.r_wheel;
    let drive = f_act.max(0.0) * r;
    let brake = (-f_act).max(0.0) * r;
    let df = 0.5 * drive * p.drive_share_f;
    let dr = 0.5 * drive * (1.0 - p.drive_share_f);
    let front = fz[0] + fz[1];
    let total = front + fz[2] + fz[3];
    let share_f = if total > 0.0 { front / total } else { 0.5 };
    let bf = 0.5 * brake * share_f;
    let br = 0.5 * brake * (1.0 - share_f);
    WheelTorques {
        drive: [df, df, dr, dr],
        brake: [bf, bf, br, br],
    }
}

//! The glue of a plain-Rust closed loop (`PathController` ↔ `vehicle::Plant`, no FMI), shared by
//! the closed-loop tests and the `study` / `closed_loop` examples (each includes this file with
//! `#[path]`): what the controller measures of the plant, one plant step under a command on
//! a level road, the plant of a robustness-study draw, and the settled test's count of steering
//! reversals.

use control::{Command, Measurement};
use vehicle::{Plant, PlantInputs, PlantOutputs, PlantParams, StepError};

/// The controller's measurement of the plant's outputs (position, heading, body velocities,
/// yaw rate).
pub fn measurement(o: &PlantOutputs) -> Measurement {
    Measurement {
        x: o.x,
        y: o.y,
        psi: o.psi,
        vx: o.vx,
        vy: o.vy,
        r: o.r,
    }
}

/// One plant step of `dt` under the command's steering and drive force, road friction `mu`,
/// no grade.
pub fn step_plant(plant: &mut Plant, cmd: &Command, mu: f64, dt: f64) -> Result<(), StepError> {
    plant.step(
        &PlantInputs {
            delta_cmd: cmd.delta_cmd,
            fx_cmd: cmd.fx_cmd,
            mu,
            grade: 0.0,
        },
        dt,
    )
}

/// The settled test of `python/pathfmu/metrics.py` (the FMU study's): the number of reversals
/// of the road-wheel angle `x` between swings of at least `amplitude` (hysteresis turning
/// points). A run is settled when the last 2 s have fewer than 3 at 0.1° (and |e_y| ≤ 0.05 m).
#[allow(dead_code)] // not every crate that includes this file counts reversals
pub fn steering_reversals(x: &[f64], amplitude: f64) -> usize {
    let Some(&x0) = x.first() else { return 0 };
    let (mut lo, mut hi, mut dir, mut ext, mut n) = (x0, x0, 0i8, 0.0, 0usize);
    for &v in &x[1..] {
        match dir {
            0 => {
                lo = lo.min(v);
                hi = hi.max(v);
                if v - lo >= amplitude {
                    (dir, ext) = (1, v);
                } else if hi - v >= amplitude {
                    (dir, ext) = (-1, v);
                }
            }
            1 if v > ext => ext = v,
            1 if ext - v >= amplitude => (n, dir, ext) = (n + 1, -1, v),
            -1 if v < ext => ext = v,
            -1 if v - ext >= amplitude => (n, dir, ext) = (n + 1, 1, v),
            _ => {}
        }
    }
    n
}

/// The plant of one draw of the robustness study (`scripts/sweeps/robustness.toml`): mass `m`
/// with the yaw inertia scaled from 1964 kg·m² at 1410 kg, tyre stiffness scale `lky`, steering
/// lag `tau` and dead time `delay`, entering the DLC at 25 m/s; the rest default.
#[allow(dead_code)] // not every crate that includes this file runs study draws
pub fn study_plant(m: f64, lky: f64, tau: f64, delay: f64) -> PlantParams {
    let mut pl = PlantParams {
        m,
        iz: 1964.0 * m / 1410.0,
        vx0: 25.0,
        steer_tau: tau,
        steer_delay: delay,
        ..PlantParams::default()
    };
    pl.tyre.lky = lky;
    pl
}

//! The glue of a plain-Rust closed loop (`PathController` ↔ `vehicle::Plant`, no FMI), shared by
//! the closed-loop tests and the `study` / `closed_loop` examples (each includes this file with
//! `#[path]`): what the controller measures of the plant, and one plant step under a command on
//! a level road.

use control::{Command, Measurement};
use vehicle::{Plant, PlantInputs, PlantOutputs, StepError};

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

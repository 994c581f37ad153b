//! Closed-loop step setup shared by `tests/alloc_free.rs` and `benches/controller.rs` (included
//! there with `#[path]`): a controller on the `dlc` path and measurements of a vehicle moving
//! along it with a small offset.

use control::design::from_gains;
use control::lateral::scheduling::{ScheduledGains, SpeedPolytope};
use control::path::dlc;
use control::{ControllerParams, Measurement, PathController};

/// Fixed vertex gains for controllers 1 and 2 (no synthesis; the gains do not change the step's
/// cost or its allocations).
pub const TEST_GAINS: ScheduledGains = ScheduledGains {
    polytope: SpeedPolytope {
        vx_min: 5.0,
        vx_max: 30.0,
    },
    k: [[-0.05, -0.6, -0.01, -0.05]; 4],
};

/// Controller `kind` (1..=5, FMU defaults otherwise) on the `dlc` path with [`TEST_GAINS`], and
/// `n` measurements 0.25 m apart from s = 50 m on: 0.1 m left of the path, 0.01 rad heading
/// error, vx = 24.8 m/s, vy = 0.1 m/s, r = 0.05 rad/s.
pub fn dlc_setup(kind: i32, n: usize) -> (PathController, Vec<Measurement>) {
    let p = ControllerParams {
        controller: kind,
        lateral_design: 1,
        lqr_actuator: false,
        ..ControllerParams::default()
    };
    with_measurements(from_gains(p, dlc(), TEST_GAINS).unwrap(), n)
}

/// Controller `kind` with the actuator-aware design (`lateral_design = 2`, `lqr_actuator`),
/// synthesised, on the `dlc` path, with the measurements of [`dlc_setup`].
#[allow(dead_code)]
pub fn aware_setup(kind: i32, n: usize) -> (PathController, Vec<Measurement>) {
    let p = ControllerParams {
        controller: kind,
        lateral_design: 2,
        lqr_actuator: true,
        ..ControllerParams::default()
    };
    with_measurements(control::design::build(p, dlc()).unwrap().controller, n)
}

/// Controller 5 with `mpc_qp_solver` = `solver` (FMU defaults otherwise) on the `dlc` path,
/// with the measurements of [`dlc_setup`].
#[allow(dead_code)]
pub fn mpc_setup(solver: i32, n: usize) -> (PathController, Vec<Measurement>) {
    let p = ControllerParams {
        controller: 5,
        mpc_qp_solver: solver,
        ..ControllerParams::default()
    };
    with_measurements(control::design::build(p, dlc()).unwrap().controller, n)
}

fn with_measurements(ctrl: PathController, n: usize) -> (PathController, Vec<Measurement>) {
    let path = ctrl.path();
    let meas = (0..n)
        .map(|i| {
            let s = 50.0 + 0.25 * i as f64;
            let (x, y) = path.point_at(s);
            Measurement {
                x,
                y: y + 0.1,
                psi: path.heading_at(s) + 0.01,
                vx: 24.8,
                vy: 0.1,
                r: 0.05,
            }
        })
        .collect();
    (ctrl, meas)
}

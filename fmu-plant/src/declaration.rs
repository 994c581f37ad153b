//! VehiclePlant's interface: one declaration from which the variables, start values, get/set
//! dispatch, `modelDescription.xml` and GUID are all derived.
//!
//! Axes and signs follow ISO 8855: x forward, y left, z up, yaw counter-clockwise; the road-wheel
//! angle is positive to the left. Inputs and outputs are the handles of [`PlantVar`]; the
//! parameters are one table, [`PARAMETERS`], over the fields of `vehicle::PlantParams`: each
//! entry gives the FMU name, unit, declared range and description, the start value is the
//! field's `PlantParams::default()` (see `docs/plant.md` for each default's source), and the
//! values reach the struct through the same entry (`crate::model::params_from`). After the table
//! comes `h_max` ([`H_MAX_VR`]), the largest communication step per `fmi2DoStep`, which is the
//! FMU's and not the vehicle's (it bounds the work of one call), then the parameters added later
//! ([`END_PARAMETERS`]: `integrator`). Variable names, units and value references are a
//! contract.

use model_description::param_table::ParamTable;
use model_description::{DefaultExperiment, LogCategory, ModelInfo, Variable, param};
use vehicle::PlantParams;

model_description::variables! {
    /// Handles of VehiclePlant's inputs and outputs; the discriminant is the value reference.
    /// The parameters follow them ([`PARAMETERS`]).
    pub enum PlantVar {
        // inputs
        DeltaCmd, FxCmd, Mu, Grade,
        // outputs
        X, Y, Psi, Vx, Vy, R, Ax, Ay, Delta, Beta, Fx,
        FzFl, FzFr, FzRl, FzRr,
        KappaFl, KappaFr, KappaRl, KappaRr,
        AlphaFl, AlphaFr, AlphaRl, AlphaRr,
        UtilFl, UtilFr, UtilRl, UtilRr, UtilMax,
        OmegaFl, OmegaFr, OmegaRl, OmegaRr,
    }
}

/// VehiclePlant's parameters, in value-reference order after the last [`PlantVar`]. Declared
/// ranges are the ranges initialization accepts (each bound is accepted, tested); the one rule
/// across parameters is `tau_load >= dt_max`.
pub const PARAMETERS: ParamTable<PlantParams> = ParamTable::new(
    PlantVar::ALL.len() as u32,
    &[
        param!(Integer "model" => model, [1, 2], "Vehicle model: 1 = single-track with linear tyres (paper eq. 1-4), 2 = two-track with MF 5.2 combined-slip tyres"),
        param!(Real "m" => m, "kg", [200.0, 10000.0], "Total vehicle mass (CarSim C-Class 1412 kg; the paper's runs use 1410 kg)"),
        param!(Real "Iz" => iz, "kg.m2", [100.0, 20000.0], "Yaw moment of inertia of the whole vehicle (C-Class sprung 1536.7 plus unsprung masses)"),
        param!(Real "lf" => lf, "m", [0.2, 5.0], "Distance from the centre of gravity to the front axle"),
        param!(Real "lr" => lr, "m", [0.2, 5.0], "Distance from the centre of gravity to the rear axle"),
        param!(Real "Cf" => cf, "N/rad", [1000.0, 1.0e6], "Front axle cornering stiffness of the single-track model (model = 1, paper eq. 4); model 2 ignores it (warning at initialization): scale its tyres' cornering stiffness with tyre_lky"),
        param!(Real "Cr" => cr, "N/rad", [1000.0, 1.0e6], "Rear axle cornering stiffness of the single-track model (model = 1, paper eq. 4); model 2 ignores it (warning at initialization): scale its tyres' cornering stiffness with tyre_lky"),
        param!(Real "X0" => x0, "m", [-1.0e6, 1.0e6], "Initial ground x position"),
        param!(Real "Y0" => y0, "m", [-1.0e6, 1.0e6], "Initial ground y position"),
        param!(Real "psi0" => psi0, "rad", [-10.0, 10.0], "Initial yaw angle"),
        param!(Real "vx0" => vx0, "m/s", [0.0, 80.0], "Initial longitudinal speed (wheels rolling freely)"),
        param!(Real "dt_max" => dt_max, "s", [1.0e-5, 0.01], "Largest internal substep (explicit midpoint by default, RK4 with integrator = 1); each doStep uses ceil(h/dt_max) equal substeps"),
        param!(Real "track_f" => track_f, "m", [0.5, 3.0], "Front track width (model 2)"),
        param!(Real "track_r" => track_r, "m", [0.5, 3.0], "Rear track width (model 2)"),
        param!(Real "h_cg" => h_cg, "m", [0.0, 2.0], "Height of the centre of gravity (load transfer, model 2)"),
        param!(Real "r_wheel" => r_wheel, "m", [0.1, 1.0], "Effective wheel rolling radius"),
        param!(Real "Iw" => iw, "kg.m2", [0.05, 20.0], "Spin inertia of one wheel (model 2)"),
        param!(Real "rho_air" => rho_air, "kg/m3", [0.0, 2.0], "Air density"),
        param!(Real "CdA" => cd_a, "m2", [0.0, 10.0], "Drag coefficient times frontal area (aero drag 0.5 rho CdA v|v|)"),
        param!(Real "f_roll" => f_roll, "1", [0.0, 0.1], "Rolling resistance coefficient"),
        param!(Real "v_roll" => v_roll, "m/s", [0.01, 5.0], "Speed scale of the smooth sign of rolling resistance"),
        param!(Real "tau_load" => tau_load, "s", [0.001, 2.0], "First-order lag of the load transfer (stands in for roll/pitch dynamics, model 2); must be >= dt_max"),
        param!(Real "roll_share_f" => roll_share_f, "1", [0.0, 1.0], "Front share of the lateral load transfer (model 2)"),
        param!(Real "drive_share_f" => drive_share_f, "1", [0.0, 1.0], "Front share of the drive torque (1 = front-wheel drive; model 2)"),
        param!(Real "steer_delay" => steer_delay, "s", [0.0, 1.0], "Steering actuator dead time"),
        param!(Real "steer_tau" => steer_tau, "s", [0.0, 2.0], "Steering actuator first-order lag"),
        param!(Real "steer_rate_max" => steer_rate_max, "rad/s", [0.01, 10.0], "Road-wheel steering rate limit (30 deg/s)"),
        param!(Real "steer_max" => steer_max, "rad", [0.01, 1.2], "Road-wheel angle limit"),
        param!(Real "fx_delay" => fx_delay, "s", [0.0, 1.0], "Dead time of the longitudinal force command"),
        param!(Real "fx_tau" => fx_tau, "s", [0.0, 2.0], "First-order lag of the longitudinal force command"),
        param!(Real "brake_omega_eps" => brake_omega_eps, "rad/s", [0.01, 100.0], "Wheel speed scale eps of the smooth brake sign: brake torque Tb tanh(omega/eps) (model 2), brake force Fx tanh(vx/(eps r_wheel)) (model 1)"),
        param!(Real "v_low" => v_low, "m/s", [0.01, 5.0], "Below this speed the low-speed tyre treatment blends in (no 1/v singularity)"),
        param!(Real "c_low" => c_low, "N.s/m", [0.0, 1.0e5], "Tyre slip-velocity damping at standstill (model 2)"),
        param!(Real "tyre_lmux" => tyre.lmux, "1", [0.1, 3.0], "MF 5.2 scale factor LMUX of the longitudinal friction (multiplied by the input mu; model 2)"),
        param!(Real "tyre_lmuy" => tyre.lmuy, "1", [0.1, 3.0], "MF 5.2 scale factor LMUY of the lateral friction (multiplied by the input mu; model 2)"),
        param!(Real "tyre_lkx" => tyre.lkx, "1", [0.1, 5.0], "MF 5.2 scale factor LKX of the longitudinal slip stiffness (model 2)"),
        param!(Real "tyre_lky" => tyre.lky, "1", [0.1, 5.0], "MF 5.2 scale factor LKY of the cornering stiffness (model 2)"),
    ],
);

/// Value reference of `h_max`, declared after the last entry of [`PARAMETERS`] (appended after
/// the first release, so every earlier value reference stays).
pub const H_MAX_VR: u32 = PARAMETERS.first_vr() + PARAMETERS.params().len() as u32;

/// Parameters appended after `h_max` (value references from [`H_MAX_VR`] + 1, so every earlier
/// one stays): entries over `vehicle::PlantParams` as in [`PARAMETERS`].
pub const END_PARAMETERS: ParamTable<PlantParams> = ParamTable::new(
    H_MAX_VR + 1,
    &[
        param!(Integer "integrator" => integrator, [1, 2], "Method of each internal substep: 1 = classical RK4 (4 derivative evaluations per substep), 2 = explicit midpoint, second order, the default (2 evaluations: half the cost of model 2; error against RK4 in docs/plant.md, Performance)"),
    ],
);

/// Default of `h_max` [s]. Each `fmi2DoStep(t, h)` runs `ceil(h / dt_max)` substeps, so the
/// work of one call grows with `h`; above `h_max` the step is refused with `fmi2Error` before any
/// work. 1000 s is above the output interval `fmpy.simulate_fmu` picks by default (the default
/// experiment's 0.01 s, doubled until at most 1000 intervals fill the run: at most 655.36 s for
/// stop times up to 655,360 s) and bounds one call to 10^6 substeps with the default `dt_max`
/// (1 ms).
pub const H_MAX_DEFAULT: f64 = 1000.0;

/// Declared range of `h_max` [s].
pub const H_MAX_RANGE: (f64, f64) = (1.0e-3, 1.0e5);

/// The declaration of `h_max` (tunable: a new value applies from the next step).
pub fn h_max_variable() -> Variable {
    let mut v = Variable::parameter(
        "h_max",
        H_MAX_DEFAULT,
        "s",
        "Largest communication step per fmi2DoStep; a larger step is refused with fmi2Error before any work (each doStep runs ceil(h/dt_max) substeps, so this bounds the work of one call)",
    )
    .range(H_MAX_RANGE.0, H_MAX_RANGE.1)
    .tunable();
    v.value_reference = H_MAX_VR;
    v
}

const WHEELS: [&str; 4] = ["fl", "fr", "rl", "rr"];
const WHEEL_NAMES: [&str; 4] = ["front left", "front right", "rear left", "rear right"];

fn wheel(v: PlantVar, first: PlantVar) -> usize {
    (v.vr() - first.vr()) as usize
}

/// The variable declared for an input or output handle.
pub fn declare(v: PlantVar) -> Variable {
    use PlantVar::*;
    match v {
        DeltaCmd => Variable::input("delta_cmd", 0.0, "rad", "Commanded front road-wheel angle, + left (before the steering actuator)").range(-1.0, 1.0),
        FxCmd => Variable::input("Fx_cmd", 0.0, "N", "Commanded total longitudinal force, + drive, - brake (before the powertrain/brake actuator)").range(-60000.0, 60000.0),
        Mu => Variable::input("mu", 1.0, "1", "Road friction coefficient (scales the tyres' LMUX/LMUY; may change during a run)").range(0.05, 1.5),
        Grade => Variable::input("grade", 0.0, "rad", "Road grade angle, + uphill").range(-0.35, 0.35),
        X => Variable::output("X", "m", "Ground x position of the centre of gravity"),
        Y => Variable::output("Y", "m", "Ground y position of the centre of gravity"),
        Psi => Variable::output("psi", "rad", "Yaw angle (counter-clockwise from ground x), not wrapped"),
        Vx => Variable::output("vx", "m/s", "Longitudinal velocity in body axes"),
        Vy => Variable::output("vy", "m/s", "Lateral velocity in body axes, + left"),
        R => Variable::output("r", "rad/s", "Yaw rate, + counter-clockwise"),
        Ax => Variable::output("ax", "m/s2", "Longitudinal acceleration in body axes (dvx/dt - r*vy)"),
        Ay => Variable::output("ay", "m/s2", "Lateral acceleration in body axes (dvy/dt + r*vx)"),
        Delta => Variable::output("delta", "rad", "Actual front road-wheel angle after the steering actuator"),
        Beta => Variable::output("beta", "rad", "Body side-slip angle atan2(vy, vx)"),
        Fx => Variable::output("Fx", "N", "Actual total longitudinal tyre force (after actuator and friction)"),
        FzFl | FzFr | FzRl | FzRr => {
            let i = wheel(v, FzFl);
            Variable::output(&format!("Fz_{}", WHEELS[i]), "N", &format!("Vertical load of the {} wheel", WHEEL_NAMES[i]))
        }
        KappaFl | KappaFr | KappaRl | KappaRr => {
            let i = wheel(v, KappaFl);
            Variable::output(&format!("kappa_{}", WHEELS[i]), "1", &format!("Longitudinal slip of the {} tyre (relaxed; 0 for model 1)", WHEEL_NAMES[i]))
        }
        AlphaFl | AlphaFr | AlphaRl | AlphaRr => {
            let i = wheel(v, AlphaFl);
            Variable::output(&format!("alpha_{}", WHEELS[i]), "rad", &format!("Slip angle of the {} tyre, + gives a leftward force (paper eq. 4 sign)", WHEEL_NAMES[i]))
        }
        UtilFl | UtilFr | UtilRl | UtilRr => {
            let i = wheel(v, UtilFl);
            Variable::output(&format!("util_{}", WHEELS[i]), "1", &format!("Tyre utilisation |F|/(mu Fz) of the {} tyre", WHEEL_NAMES[i]))
        }
        UtilMax => Variable::output("util_max", "1", "Largest tyre utilisation of the four tyres"),
        OmegaFl | OmegaFr | OmegaRl | OmegaRr => {
            let i = wheel(v, OmegaFl);
            Variable::output(&format!("omega_{}", WHEELS[i]), "rad/s", &format!("Spin speed of the {} wheel", WHEEL_NAMES[i]))
        }
    }
}

/// The whole interface.
pub fn model_info() -> ModelInfo {
    let mut cats = fmi2::STANDARD_LOG_CATEGORIES.to_vec();
    cats.push(LogCategory {
        name: "logPlant",
        description: "Plant parameter summary at initialization",
    });
    let variables = PlantVar::ALL
        .iter()
        .map(|&v| {
            let mut var = declare(v);
            var.value_reference = v.vr();
            var
        })
        .chain(PARAMETERS.variables(&PlantParams::default()))
        .chain(std::iter::once(h_max_variable()))
        .chain(END_PARAMETERS.variables(&PlantParams::default()))
        .collect();
    ModelInfo::new(
        "VehiclePlant",
        "VehiclePlant",
        "Vehicle plant for path-following studies: single-track (paper eq. 1-4) or two-track with MF 5.2 combined-slip tyres, load transfer, aero, grade and actuators",
        env!("CARGO_PKG_VERSION"),
        cats,
        DefaultExperiment { start_time: 0.0, stop_time: 10.0, tolerance: 1e-6, step_size: 0.01 },
        variables,
    )
    .expect("VehiclePlant's declaration is valid (checked by the declaration test)")
}

//! VehiclePlant's interface: one declaration from which the variables, start values, get/set
//! dispatch, `modelDescription.xml` and GUID are all derived.
//!
//! Axes and signs follow ISO 8855: x forward, y left, z up, yaw counter-clockwise; the road-wheel
//! angle is positive to the left. Start values of the parameters are `PlantParams::default()`
//! (see `docs/plant.md` for each default's source). Variable names and units are a contract.

use model_description::{DefaultExperiment, LogCategory, ModelInfo, Variable};
use vehicle::PlantParams;

model_description::variables! {
    /// Handles of VehiclePlant's variables; the discriminant is the value reference.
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
        // parameters
        Model, M, Iz, Lf, Lr, Cf, Cr, X0, Y0, Psi0, Vx0, DtMax,
        TrackF, TrackR, HCg, RWheel, Iw, RhoAir, CdA, FRoll, VRoll, TauLoad, RollShareF, DriveShareF,
        SteerDelay, SteerTau, SteerRateMax, SteerMax, FxDelay, FxTau, BrakeOmegaEps, VLow, CLow,
        TyreLmux, TyreLmuy, TyreLkx, TyreLky,
    }
}

const WHEELS: [&str; 4] = ["fl", "fr", "rl", "rr"];
const WHEEL_NAMES: [&str; 4] = ["front left", "front right", "rear left", "rear right"];

fn wheel(v: PlantVar, first: PlantVar) -> usize {
    (v.vr() - first.vr()) as usize
}

/// The variable declared for a handle.
pub fn declare(v: PlantVar) -> Variable {
    use PlantVar::*;
    let d = PlantParams::default();
    let t = &d.tyre;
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
        Model => Variable::parameter_integer("model", d.model as i32, "Vehicle model: 1 = single-track with linear tyres (paper eq. 1-4), 2 = two-track with MF 5.2 combined-slip tyres").range(1.0, 2.0),
        M => Variable::parameter("m", d.m, "kg", "Total vehicle mass (CarSim C-Class 1412 kg; the paper's runs use 1410 kg)").range(200.0, 10000.0),
        Iz => Variable::parameter("Iz", d.iz, "kg.m2", "Yaw moment of inertia of the whole vehicle (C-Class sprung 1536.7 plus unsprung masses)").range(100.0, 20000.0),
        Lf => Variable::parameter("lf", d.lf, "m", "Distance from the centre of gravity to the front axle").range(0.2, 5.0),
        Lr => Variable::parameter("lr", d.lr, "m", "Distance from the centre of gravity to the rear axle").range(0.2, 5.0),
        Cf => Variable::parameter("Cf", d.cf, "N/rad", "Front axle cornering stiffness of the single-track model (model = 1, paper eq. 4)").range(1000.0, 1.0e6),
        Cr => Variable::parameter("Cr", d.cr, "N/rad", "Rear axle cornering stiffness of the single-track model (model = 1, paper eq. 4)").range(1000.0, 1.0e6),
        X0 => Variable::parameter("X0", d.x0, "m", "Initial ground x position").range(-1.0e6, 1.0e6),
        Y0 => Variable::parameter("Y0", d.y0, "m", "Initial ground y position").range(-1.0e6, 1.0e6),
        Psi0 => Variable::parameter("psi0", d.psi0, "rad", "Initial yaw angle").range(-10.0, 10.0),
        Vx0 => Variable::parameter("vx0", d.vx0, "m/s", "Initial longitudinal speed (wheels rolling freely)").range(0.0, 80.0),
        DtMax => Variable::parameter("dt_max", d.dt_max, "s", "Largest internal RK4 substep; each doStep uses ceil(h/dt_max) equal substeps").range(1.0e-5, 0.01),
        TrackF => Variable::parameter("track_f", d.track_f, "m", "Front track width (model 2)").range(0.5, 3.0),
        TrackR => Variable::parameter("track_r", d.track_r, "m", "Rear track width (model 2)").range(0.5, 3.0),
        HCg => Variable::parameter("h_cg", d.h_cg, "m", "Height of the centre of gravity (load transfer)").range(0.0, 2.0),
        RWheel => Variable::parameter("r_wheel", d.r_wheel, "m", "Effective wheel rolling radius").range(0.1, 1.0),
        Iw => Variable::parameter("Iw", d.iw, "kg.m2", "Spin inertia of one wheel (model 2)").range(0.05, 20.0),
        RhoAir => Variable::parameter("rho_air", d.rho_air, "kg/m3", "Air density").range(0.0, 2.0),
        CdA => Variable::parameter("CdA", d.cd_a, "m2", "Drag coefficient times frontal area (aero drag 0.5 rho CdA v|v|)").range(0.0, 10.0),
        FRoll => Variable::parameter("f_roll", d.f_roll, "1", "Rolling resistance coefficient").range(0.0, 0.1),
        VRoll => Variable::parameter("v_roll", d.v_roll, "m/s", "Speed scale of the smooth sign of rolling resistance").range(0.01, 5.0),
        TauLoad => Variable::parameter("tau_load", d.tau_load, "s", "First-order lag of the load transfer (stands in for roll/pitch dynamics), >= dt_max").range(0.001, 2.0),
        RollShareF => Variable::parameter("roll_share_f", d.roll_share_f, "1", "Front share of the lateral load transfer").range(0.0, 1.0),
        DriveShareF => Variable::parameter("drive_share_f", d.drive_share_f, "1", "Front share of the drive torque (1 = front-wheel drive)").range(0.0, 1.0),
        SteerDelay => Variable::parameter("steer_delay", d.steer_delay, "s", "Steering actuator dead time").range(0.0, 1.0),
        SteerTau => Variable::parameter("steer_tau", d.steer_tau, "s", "Steering actuator first-order lag").range(0.0, 2.0),
        SteerRateMax => Variable::parameter("steer_rate_max", d.steer_rate_max, "rad/s", "Road-wheel steering rate limit (30 deg/s)").range(0.01, 10.0),
        SteerMax => Variable::parameter("steer_max", d.steer_max, "rad", "Road-wheel angle limit").range(0.01, 1.2),
        FxDelay => Variable::parameter("fx_delay", d.fx_delay, "s", "Dead time of the longitudinal force command").range(0.0, 1.0),
        FxTau => Variable::parameter("fx_tau", d.fx_tau, "s", "First-order lag of the longitudinal force command").range(0.0, 2.0),
        BrakeOmegaEps => Variable::parameter("brake_omega_eps", d.brake_omega_eps, "rad/s", "Wheel speed scale of the smooth brake-torque sign (model 2)").range(0.01, 100.0),
        VLow => Variable::parameter("v_low", d.v_low, "m/s", "Below this speed the low-speed tyre treatment blends in (no 1/v singularity)").range(0.01, 5.0),
        CLow => Variable::parameter("c_low", d.c_low, "N.s/m", "Tyre slip-velocity damping at standstill (model 2)").range(0.0, 1.0e5),
        TyreLmux => Variable::parameter("tyre_lmux", t.lmux, "1", "MF 5.2 scale factor LMUX of the longitudinal friction (multiplied by the input mu)").range(0.1, 3.0),
        TyreLmuy => Variable::parameter("tyre_lmuy", t.lmuy, "1", "MF 5.2 scale factor LMUY of the lateral friction (multiplied by the input mu)").range(0.1, 3.0),
        TyreLkx => Variable::parameter("tyre_lkx", t.lkx, "1", "MF 5.2 scale factor LKX of the longitudinal slip stiffness").range(0.1, 5.0),
        TyreLky => Variable::parameter("tyre_lky", t.lky, "1", "MF 5.2 scale factor LKY of the cornering stiffness (model 2)").range(0.1, 5.0),
    }
}

/// The whole interface.
pub fn model_info() -> ModelInfo {
    let mut cats = fmi2::STANDARD_LOG_CATEGORIES.to_vec();
    cats.push(LogCategory {
        name: "logPlant",
        description: "Plant parameter summary at initialization",
    });
    ModelInfo::from_handles(
        "VehiclePlant",
        "VehiclePlant",
        "Vehicle plant for path-following studies: single-track (paper eq. 1-4) or two-track with MF 5.2 combined-slip tyres, load transfer, aero, grade and actuators",
        env!("CARGO_PKG_VERSION"),
        cats,
        DefaultExperiment { start_time: 0.0, stop_time: 10.0, tolerance: 1e-6, step_size: 0.01 },
        PlantVar::ALL,
        declare,
    )
    .expect("VehiclePlant's declaration is valid (checked by the declaration test)")
}

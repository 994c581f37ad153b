//! PathController through its C ABI: synthesis at exit of initialization, its results as
//! calculated parameters, clear errors for bad parameters and the paper's infeasible Theorem 1,
//! golden XML, and bit-exact FMU state restore into another instance.
#![allow(unsafe_code)]

use fmi2::sys::*;
use fmu_controller::*;
use std::ffi::CString;

fn vr(name: &str) -> u32 {
    fmu_controller::declaration::model_info()
        .by_name(name)
        .unwrap_or_else(|| panic!("no {name}"))
        .value_reference
}

struct Ctrl {
    c: fmi2Component,
    _cb: Box<fmi2CallbackFunctions>,
}

impl Ctrl {
    fn new() -> Ctrl {
        let cb = Box::new(fmi2CallbackFunctions {
            logger: Some(fmi2::sys::logger::callback_logger_handler),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        });
        let guid = CString::new(
            <ControllerModel as fmi2::CoSimModel>::interface()
                .guid
                .clone(),
        )
        .unwrap();
        let c = unsafe {
            fmi2Instantiate(
                c"ctrl".as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                std::ptr::null(),
                &*cb,
                0,
                0,
            )
        };
        assert!(!c.is_null());
        Ctrl { c, _cb: cb }
    }
    fn set(&self, n: &str, x: f64) -> fmi2Status {
        let r = vr(n);
        unsafe { fmi2SetReal(self.c, &r, 1, &x) }
    }
    fn set_int(&self, n: &str, x: i32) -> fmi2Status {
        let r = vr(n);
        unsafe { fmi2SetInteger(self.c, &r, 1, &x) }
    }
    fn get(&self, n: &str) -> f64 {
        let r = vr(n);
        let mut x = f64::NAN;
        assert_eq!(
            unsafe { fmi2GetReal(self.c, &r, 1, &mut x) },
            fmi2Status_fmi2OK
        );
        x
    }
    fn init(&self) -> fmi2Status {
        assert_eq!(fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(fmi2EnterInitializationMode(self.c), 0);
        fmi2ExitInitializationMode(self.c)
    }
    /// Feeds a vehicle driving straight along y = offset at 25 m/s.
    fn feed(&self, t: f64, offset: f64) {
        for (n, x) in [
            ("X", 25.0 * t),
            ("Y", offset),
            ("psi", 0.0),
            ("vx", 25.0),
            ("vy", 0.0),
            ("r", 0.0),
        ] {
            assert_eq!(self.set(n, x), 0);
        }
    }
}

impl Drop for Ctrl {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) };
    }
}

#[test]
fn golden_model_description() {
    let golden = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../modelDescription/golden/PathController.xml"
    ))
    .expect("golden file (create with `cargo xtask golden`)");
    assert!(
        model_description_xml() == golden,
        "PathController's interface changed: review and run `cargo xtask golden`"
    );
}

#[test]
fn synthesis_results_are_exposed_and_the_loop_steers_back() {
    let c = Ctrl::new();
    c.feed(0.0, 0.0);
    assert_eq!(c.init(), fmi2Status_fmi2OK);
    let (gs, g) = (c.get("gamma_star"), c.get("gamma"));
    assert!(gs > 0.0 && gs.is_finite(), "gamma* {gs}");
    assert!(
        (g / gs - 2.5).abs() < 1e-6,
        "gamma = gamma_factor * gamma*: {g} vs {gs}"
    );
    assert!(c.get("lmi_max_eig") < 0.0, "verified LMIs");
    assert!(c.get("closed_loop_max_re") < 0.0, "verified closed loop");
    let k1_ey = c.get("K1_ey");
    assert!(k1_ey.is_finite() && k1_ey != 0.0);
    // A vehicle 0.5 m left of the straight lead-in of the DLC must be steered right (delta < 0).
    c.feed(0.0, 0.5);
    assert_eq!(fmi2DoStep(c.c, 0.0, 0.01, 1), 0);
    assert!(
        c.get("e_y") > 0.49 && c.get("e_y") < 0.51,
        "e_y {}",
        c.get("e_y")
    );
    assert!(
        c.get("delta_fb") < 0.0 && c.get("delta_cmd") < 0.0,
        "delta_fb {}",
        c.get("delta_fb")
    );
    assert!((c.get("vx_ref") - 25.0).abs() < 1e-9);
}

#[test]
fn paper_theorem1_is_reported_infeasible() {
    let c = Ctrl::new();
    c.feed(0.0, 0.0);
    assert_eq!(c.set_int("formulation", 2), 0);
    assert_eq!(c.init(), fmi2Status_fmi2Error);
    // The instance is in the error state; reset makes it usable again with the default formulation.
    assert_eq!(fmi2Reset(c.c), 0);
    c.feed(0.0, 0.0);
    assert_eq!(c.init(), fmi2Status_fmi2OK);
}

#[test]
fn inconsistent_parameters_fail_exit_initialization() {
    let c = Ctrl::new();
    assert_eq!(c.set("m_min", 1700.0), 0);
    assert_eq!(c.set("m_max", 1600.0), 0);
    assert_eq!(c.init(), fmi2Status_fmi2Error);
    let d = Ctrl::new();
    let p = vr("path");
    let bad = CString::new("/nonexistent/path.csv").unwrap();
    assert_eq!(unsafe { fmi2SetString(d.c, &p, 1, &bad.as_ptr()) }, 0);
    assert_eq!(d.init(), fmi2Status_fmi2Error);
    // Out of the declared range: rejected at set time, value unchanged.
    assert_eq!(d.set("mu_est", -1.0), fmi2Status_fmi2Error);
    assert_eq!(d.get("mu_est"), 0.75);
}

#[test]
fn fmu_state_restores_into_another_instance_bit_exactly() {
    let a = Ctrl::new();
    a.feed(0.0, 0.3);
    assert_eq!(a.init(), 0);
    let h = 0.01;
    for i in 0..50 {
        a.feed(i as f64 * h, 0.3);
        assert_eq!(fmi2DoStep(a.c, i as f64 * h, h, 1), 0);
    }
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(a.c, &mut st) }, 0);
    let mut n = 0usize;
    assert_eq!(unsafe { fmi2SerializedFMUstateSize(a.c, st, &mut n) }, 0);
    let mut bytes = vec![0 as fmi2Byte; n];
    assert_eq!(
        unsafe { fmi2SerializeFMUstate(a.c, st, bytes.as_mut_ptr(), n) },
        0
    );
    assert_eq!(unsafe { fmi2FreeFMUstate(a.c, &mut st) }, 0);
    let b = Ctrl::new();
    let mut st2: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(
        unsafe { fmi2DeSerializeFMUstate(b.c, bytes.as_ptr(), n, &mut st2) },
        0
    );
    assert_eq!(unsafe { fmi2SetFMUstate(b.c, st2) }, 0);
    assert_eq!(unsafe { fmi2FreeFMUstate(b.c, &mut st2) }, 0);
    for i in 50..120 {
        let t = i as f64 * h;
        a.feed(t, 0.3 - 0.002 * i as f64);
        b.feed(t, 0.3 - 0.002 * i as f64);
        assert_eq!(fmi2DoStep(a.c, t, h, 1), 0);
        assert_eq!(fmi2DoStep(b.c, t, h, 1), 0);
        for n in ["delta_cmd", "Fx_cmd", "m_hat", "w5_hat", "S", "s"] {
            assert_eq!(a.get(n).to_bits(), b.get(n).to_bits(), "{n} at step {i}");
        }
    }
}

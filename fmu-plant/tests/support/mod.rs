//! In-process driver of VehiclePlant's exported C functions (the same ABI an importer uses).
#![allow(dead_code, unsafe_code)]

use fmi2::sys::*;
use fmu_plant::*;
use std::ffi::{CStr, CString};

/// Instance handle over the exported functions.
pub struct Plant {
    c: fmi2Component,
    _name: CString,
    _cb: Box<fmi2CallbackFunctions>,
}

fn callbacks() -> Box<fmi2CallbackFunctions> {
    Box::new(fmi2CallbackFunctions {
        logger: Some(fmi2::sys::logger::callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    })
}

/// Value reference of a variable by name.
pub fn vr(name: &str) -> u32 {
    fmu_plant::declaration::model_info()
        .by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

impl Plant {
    /// Instantiates with the right GUID.
    pub fn new() -> Plant {
        let guid =
            CString::new(<PlantModel as fmi2::CoSimModel>::interface().guid.clone()).unwrap();
        Self::with_guid(&guid).expect("instantiate")
    }

    /// Instantiates with a given GUID (None if the FMU refused).
    pub fn with_guid(guid: &CStr) -> Option<Plant> {
        let name = CString::new("plant").unwrap();
        let cb = callbacks();
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                std::ptr::null(),
                &*cb,
                0,
                0,
            )
        };
        (!c.is_null()).then_some(Plant {
            c,
            _name: name,
            _cb: cb,
        })
    }

    pub fn raw(&self) -> fmi2Component {
        self.c
    }

    pub fn set(&self, name: &str, x: f64) -> fmi2Status {
        let r = vr(name);
        unsafe { fmi2SetReal(self.c, &r, 1, &x) }
    }

    pub fn set_int(&self, name: &str, x: i32) -> fmi2Status {
        let r = vr(name);
        unsafe { fmi2SetInteger(self.c, &r, 1, &x) }
    }

    pub fn get(&self, name: &str) -> f64 {
        let r = vr(name);
        let mut x = f64::NAN;
        assert_eq!(
            unsafe { fmi2GetReal(self.c, &r, 1, &mut x) },
            fmi2Status_fmi2OK,
            "get {name}"
        );
        x
    }

    /// setupExperiment(0, no stop) + enter + exit initialization.
    pub fn init(&self) -> fmi2Status {
        assert_eq!(
            fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0),
            fmi2Status_fmi2OK
        );
        assert_eq!(fmi2EnterInitializationMode(self.c), fmi2Status_fmi2OK);
        fmi2ExitInitializationMode(self.c)
    }

    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        fmi2DoStep(self.c, t, h, 1)
    }

    /// Steps n times with h from t0, calling `f(t)` before each step.
    pub fn run(&self, t0: f64, h: f64, n: usize, mut f: impl FnMut(&Plant, f64)) -> f64 {
        let mut t = t0;
        for i in 0..n {
            f(self, t);
            assert_eq!(self.step(t, h), fmi2Status_fmi2OK, "step at t = {t}");
            t = t0 + (i + 1) as f64 * h;
        }
        t
    }
}

impl Drop for Plant {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) };
    }
}

//! Cost of one `fmi2DoStep` of VehiclePlant through the exported C ABI (10 ms communication
//! step, default 1 ms RK4 substeps), per model, including the set of the four inputs and the get
//! of the six outputs a controller reads — what a master pays per step.
#![allow(unsafe_code, missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use fmi2::sys::*;
use fmu_plant::*;
use std::ffi::CString;

fn vr(name: &str) -> u32 {
    fmu_plant::declaration::model_info()
        .by_name(name)
        .expect("declared")
        .value_reference
}

fn bench(c: &mut Criterion) {
    let cb = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let guid =
        CString::new(<PlantModel as fmi2::CoSimModel>::interface().guid.clone()).expect("guid");
    let inputs = [vr("delta_cmd"), vr("Fx_cmd"), vr("mu"), vr("grade")];
    let outputs: Vec<u32> = ["X", "Y", "psi", "vx", "vy", "r"]
        .iter()
        .map(|n| vr(n))
        .collect();
    for model in [1, 2] {
        let inst = unsafe {
            fmi2Instantiate(
                c"bench".as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                std::ptr::null(),
                &cb,
                0,
                0,
            )
        };
        assert!(!inst.is_null());
        let m = vr("model");
        assert_eq!(unsafe { fmi2SetInteger(inst, &m, 1, &model) }, 0);
        assert_eq!(fmi2SetupExperiment(inst, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(fmi2EnterInitializationMode(inst), 0);
        assert_eq!(fmi2ExitInitializationMode(inst), 0);
        let h = 0.01;
        let mut k = 0u64;
        let mut y = [0.0; 6];
        c.bench_function(
            &format!(
                "VehiclePlant model {model}: fmi2DoStep 10 ms (+ set 4 inputs, get 6 outputs)"
            ),
            |b| {
                b.iter(|| {
                    // A gentle sine steer keeps the car turning without running away.
                    let t = k as f64 * h;
                    let u = [0.02 * (0.5 * t).sin(), 300.0, 1.0, 0.0];
                    unsafe {
                        fmi2SetReal(inst, inputs.as_ptr(), 4, u.as_ptr());
                        assert_eq!(fmi2DoStep(inst, t, h, 1), 0);
                        fmi2GetReal(inst, outputs.as_ptr(), 6, y.as_mut_ptr());
                    }
                    k += 1;
                    y[3]
                })
            },
        );
        unsafe { fmi2FreeInstance(inst) };
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);

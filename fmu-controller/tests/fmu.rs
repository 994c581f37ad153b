//! PathController through its C ABI: synthesis at exit of initialization, its results as
//! calculated parameters, clear errors for bad parameters and the paper's infeasible Theorem 1,
//! golden XML, and bit-exact FMU state restore into another instance.

use fmi2::sys::*;
use fmi2::testing::{Fmu, Level, has};
use fmu_controller::*;

/// PathController driven through its exported C functions.
type Ctrl = Fmu<ControllerModel>;

/// An instance with logging off (errors are logged regardless).
fn ctrl() -> Ctrl {
    Ctrl::with("ctrl", false, None)
}

/// Feeds a vehicle driving straight along y = offset at 25 m/s.
fn feed(c: &Ctrl, t: f64, offset: f64) {
    for (n, x) in [
        ("X", 25.0 * t),
        ("Y", offset),
        ("psi", 0.0),
        ("vx", 25.0),
        ("vy", 0.0),
        ("r", 0.0),
    ] {
        assert_eq!(c.set_real(n, x), 0);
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
    let c = ctrl();
    feed(&c, 0.0, 0.0);
    assert_eq!(c.try_init(), fmi2Status_fmi2OK);
    let (gs, g) = (c.real("gamma_star"), c.real("gamma"));
    assert!(gs > 0.0 && gs.is_finite(), "gamma* {gs}");
    assert!(
        (g / gs - 2.5).abs() < 1e-6,
        "gamma = gamma_factor * gamma*: {g} vs {gs}"
    );
    assert!(c.real("lmi_max_eig") < 0.0, "verified LMIs");
    assert!(c.real("closed_loop_max_re") < 0.0, "verified closed loop");
    let k1_ey = c.real("K1_ey");
    assert!(k1_ey.is_finite() && k1_ey != 0.0);
    // A vehicle 0.5 m left of the straight lead-in of the DLC must be steered right (delta < 0).
    feed(&c, 0.0, 0.5);
    assert_eq!(c.step(0.0, 0.01), 0);
    assert!(
        c.real("e_y") > 0.49 && c.real("e_y") < 0.51,
        "e_y {}",
        c.real("e_y")
    );
    assert!(
        c.real("delta_fb") < 0.0 && c.real("delta_cmd") < 0.0,
        "delta_fb {}",
        c.real("delta_fb")
    );
    assert!((c.real("vx_ref") - 25.0).abs() < 1e-9);
}

#[test]
fn paper_theorem1_is_reported_infeasible() {
    let c = ctrl();
    feed(&c, 0.0, 0.0);
    assert_eq!(c.set_integer("formulation", 2), 0);
    assert_eq!(c.try_init(), fmi2Status_fmi2Error);
    // The instance is in the error state; reset makes it usable again with the default formulation.
    assert_eq!(c.reset(), 0);
    feed(&c, 0.0, 0.0);
    assert_eq!(c.try_init(), fmi2Status_fmi2OK);
}

#[test]
fn inconsistent_parameters_fail_exit_initialization() {
    let c = ctrl();
    assert_eq!(c.set_real("m_min", 1700.0), 0);
    assert_eq!(c.set_real("m_max", 1600.0), 0);
    assert_eq!(c.try_init(), fmi2Status_fmi2Error);
    let d = ctrl();
    assert_eq!(d.set_string("path", "/nonexistent/path.csv"), 0);
    assert_eq!(d.try_init(), fmi2Status_fmi2Error);
    // Out of the declared range: rejected at set time, value unchanged.
    assert_eq!(d.set_real("mu_est", -1.0), fmi2Status_fmi2Error);
    assert_eq!(d.real("mu_est"), 0.75);
}

#[test]
fn fmu_state_restores_into_another_instance_bit_exactly() {
    let a = ctrl();
    feed(&a, 0.0, 0.3);
    assert_eq!(a.try_init(), 0);
    let h = 0.01;
    for i in 0..50 {
        feed(&a, i as f64 * h, 0.3);
        assert_eq!(a.step(i as f64 * h, h), 0);
    }
    // fmi2GetFMUstate, fmi2SerializedFMUstateSize, fmi2SerializeFMUstate, fmi2FreeFMUstate:
    // each asserted fmi2OK by the driver.
    let st = a.get_state();
    let bytes = a.serialize(st);
    a.free_state(st);
    let b = ctrl();
    let (s, st2) = b.deserialize(&bytes);
    assert_eq!(s, 0);
    assert_eq!(b.set_state(st2), 0);
    b.free_state(st2);
    for i in 50..120 {
        let t = i as f64 * h;
        feed(&a, t, 0.3 - 0.002 * i as f64);
        feed(&b, t, 0.3 - 0.002 * i as f64);
        assert_eq!(a.step(t, h), 0);
        assert_eq!(b.step(t, h), 0);
        for n in ["delta_cmd", "Fx_cmd", "m_hat", "w5_hat", "S", "s"] {
            assert_eq!(a.real(n).to_bits(), b.real(n).to_bits(), "{n} at step {i}");
        }
    }
}

/// PathController's resources are optional (a relative `path` file is looked up there, then in
/// the working directory): instantiated with the location an importer passes for an extracted
/// FMU without a `resources/` folder, it logs no warning.
#[test]
fn an_absent_resources_folder_is_not_a_warning() {
    let extracted = std::env::temp_dir().join(format!("pathfmu-ctrl-{}", std::process::id()));
    let uri = format!("file://{}/resources", extracted.display());
    let c = Ctrl::with("ctrl", true, Some(&uri));
    let logs = c.logs();
    assert!(!logs.iter().any(|r| r.level <= Level::Warn), "{logs:?}");
    assert!(
        has(
            &logs,
            Level::Info,
            &["resource directory", "does not exist"]
        ),
        "{logs:?}"
    );
}

//! PathController through its C ABI: synthesis at exit of initialization, its results as
//! calculated parameters, clear errors for bad parameters and the paper's infeasible Theorem 1,
//! golden XML, and bit-exact FMU state restore into another instance.

use fmi2::sys::*;
use fmi2::testing::{Level, has};
use fmu_controller::*;

mod common;
use common::{Ctrl, feed};

/// An instance with logging off (errors are logged regardless).
fn ctrl() -> Ctrl {
    Ctrl::with("ctrl", false, None)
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

/// An instance with the paper's design (`lateral_design = 1`, the default before version 0.2).
fn paper_ctrl() -> Ctrl {
    let c = ctrl();
    assert_eq!(c.set_integer("lateral_design", 1), 0);
    c
}

#[test]
fn synthesis_results_are_exposed_and_the_loop_steers_back() {
    let c = paper_ctrl();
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
    assert_eq!(
        c.real("aware_K1_ey"),
        0.0,
        "no actuator-aware gains with design 1"
    );
}

/// The default design (`lateral_design = 2`) reports its certificate: γ and the back-off rung,
/// the a-posteriori checks, the actuator box the sampled loop was verified for (containing the
/// told actuator), the vertex gains, and the stiffness in use.
#[test]
fn the_actuator_aware_certificate_is_exposed_and_the_loop_steers_back() {
    let c = ctrl();
    feed(&c, 0.0, 0.0);
    assert_eq!(c.try_init(), fmi2Status_fmi2OK);
    let (gs, g, backoff) = (
        c.real("gamma_star"),
        c.real("gamma"),
        c.real("aware_backoff"),
    );
    assert!(gs > 0.0 && gs.is_finite(), "gamma* {gs}");
    // The told actuator is the nominal one: the first rung (γ = aware_gamma_factor·γ*) is
    // accepted.
    assert!((backoff - 1.0).abs() < 1e-9, "back-off {backoff}");
    let f = c.real("aware_gamma_factor");
    assert_eq!(f, control::ControllerParams::default().aware_gamma_factor);
    assert!((g / gs - f).abs() < 1e-9, "gamma {g} vs gamma* {gs}");
    assert!(c.real("synthesis_time") > 0.0 && c.real("synthesis_iterations") > 0.0);
    assert!(c.real("lmi_max_eig") < 0.0 && c.real("aware_q_min_eig") > 0.0);
    assert!(c.real("aware_sampled_max_radius") < 1.0);
    assert!(c.real("aware_coverage_radius") < 1.0);
    let (t0, t1) = (c.real("aware_cert_tau_min"), c.real("aware_cert_tau_max"));
    let (d0, d1) = (
        c.real("aware_cert_delay_min"),
        c.real("aware_cert_delay_max"),
    );
    assert!(t0 <= 0.1 && 0.1 <= t1 && t0 < t1, "tau box [{t0}, {t1}]");
    assert!(
        d0 <= 0.05 && 0.05 <= d1 && d0 < d1,
        "delay box [{d0}, {d1}]"
    );
    assert!(c.real("aware_K1_ey") < 0.0 && c.real("aware_K3_ey") < 0.0);
    assert_eq!(c.real("K1_ey"), 0.0, "no paper gains with design 2");
    // Before any excitation the stiffness in use is the nominal one.
    assert!(
        (c.real("Cf_hat") - 160000.0).abs() < 1e-6,
        "{}",
        c.real("Cf_hat")
    );
    assert!(
        (c.real("Cr_hat") - 103500.0).abs() < 1e-6,
        "{}",
        c.real("Cr_hat")
    );
    assert!(
        c.real("K_us_hat") > 0.0,
        "understeer with the nominal stiffness"
    );
    feed(&c, 0.0, 0.5);
    assert_eq!(c.step(0.0, 0.01), 0);
    assert!(c.real("delta_fb") < 0.0 && c.real("delta_cmd") < 0.0);
    assert!(
        c.real("aware_int_ey") == 0.0,
        "|e_y| = 0.5 m is outside the integral band"
    );
}

/// A communication step other than the certified `sample_time` is reported (output and one
/// warning), not silently accepted.
#[test]
fn a_step_other_than_the_certified_sample_time_is_reported_once() {
    let c = Ctrl::with("ctrl", true, None);
    feed(&c, 0.0, 0.0);
    assert_eq!(c.try_init(), fmi2Status_fmi2OK);
    let vr = fmu_controller::declaration::model_info()
        .variables
        .iter()
        .find(|v| v.name == "sample_time_mismatch")
        .map(|v| v.value_reference)
        .unwrap();
    assert_eq!(c.get_booleans(&[vr]).1, [0]);
    for i in 0..3 {
        feed(&c, 0.02 * i as f64, 0.0);
        assert_eq!(c.step(0.02 * i as f64, 0.02), 0);
    }
    assert_eq!(c.get_booleans(&[vr]).1, [1]);
    let logs = c.logs();
    let n = logs
        .iter()
        .filter(|r| r.level == Level::Warn && r.message.contains("certified for"))
        .count();
    assert_eq!(n, 1, "{logs:?}");
}

#[test]
fn paper_theorem1_is_reported_infeasible() {
    let c = paper_ctrl();
    feed(&c, 0.0, 0.0);
    assert_eq!(c.set_integer("formulation", 2), 0);
    assert_eq!(c.try_init(), fmi2Status_fmi2Error);
    // The instance is in the error state; reset makes it usable again with the default formulation.
    assert_eq!(c.reset(), 0);
    assert_eq!(c.set_integer("lateral_design", 1), 0);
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

/// Both designs: the restore rebuilds the controller from the stored gains (the paper's K_i or
/// the actuator-aware aware_K_i), no new synthesis.
#[test]
fn fmu_state_restores_into_another_instance_bit_exactly() {
    for design in [1, 2] {
        restores_bit_exactly(design);
    }
}

fn restores_bit_exactly(design: i32) {
    let a = ctrl();
    assert_eq!(a.set_integer("lateral_design", design), 0);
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
    assert_eq!(b.set_integer("lateral_design", design), 0);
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
            assert_eq!(
                a.real(n).to_bits(),
                b.real(n).to_bits(),
                "design {design}: {n} at step {i}"
            );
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

/// `formulation` belongs to the paper's design: with the default (actuator-aware) design it has
/// no effect, and the FMU says so instead of accepting it silently.
#[test]
fn the_papers_formulation_with_the_default_design_is_reported_as_without_effect() {
    let c = Ctrl::with("ctrl", true, None);
    assert_eq!(c.set_integer("formulation", 2), 0);
    feed(&c, 0.0, 0.0);
    assert_eq!(c.try_init(), fmi2Status_fmi2OK);
    let logs = c.logs();
    assert!(
        has(
            &logs,
            Level::Warn,
            &[
                "`formulation` = 2 has no effect with controller = 1",
                "reads it only with another lateral design (lateral_design = 2 now"
            ]
        ),
        "{logs:?}"
    );
}

fn synthesised(design: i32, c_unc: f64, reuse: bool) -> Ctrl {
    let c = ctrl();
    assert_eq!(c.set_integer("lateral_design", design), 0);
    assert_eq!(c.set_real("C_unc", c_unc), 0);
    let vr = c.vr("reuse_synthesis");
    assert_eq!(c.set_booleans(&[vr], &[i32::from(reuse)]), 0);
    feed(&c, 0.0, 0.0);
    assert_eq!(c.try_init(), fmi2Status_fmi2OK);
    c
}

/// Issue 12 item 2: a second instance with bit-identical design inputs reuses the verified
/// synthesis (the same gains bit for bit, `synthesis_reused` = 1); a changed design input or
/// `reuse_synthesis = false` solves again. The `C_unc` values are used by no other test, so
/// tests running in parallel cannot have stored them first.
#[test]
fn identical_designs_reuse_the_verified_synthesis() {
    for (design, c_unc, gain) in [(1, 0.2871, "K1_ey"), (2, 0.2873, "aware_K1_ey")] {
        let a = synthesised(design, c_unc, true);
        assert_eq!(
            a.real("synthesis_reused"),
            0.0,
            "design {design}: first of its kind"
        );
        let b = synthesised(design, c_unc, true);
        assert_eq!(b.real("synthesis_reused"), 1.0, "design {design}");
        for n in [gain, "gamma", "gamma_star", "lmi_max_eig"] {
            assert_eq!(
                a.real(n).to_bits(),
                b.real(n).to_bits(),
                "design {design}: {n}"
            );
        }
        let off = synthesised(design, c_unc, false);
        assert_eq!(
            off.real("synthesis_reused"),
            0.0,
            "design {design}: reuse off"
        );
        assert_eq!(
            off.real(gain).to_bits(),
            a.real(gain).to_bits(),
            "deterministic"
        );
        let other = synthesised(design, c_unc + 1e-12, true);
        assert_eq!(
            other.real("synthesis_reused"),
            0.0,
            "design {design}: changed C_unc"
        );
        // fmi2Reset and a new initialization with the same inputs: reused.
        assert_eq!(b.reset(), 0);
        assert_eq!(b.set_integer("lateral_design", design), 0);
        assert_eq!(b.set_real("C_unc", c_unc), 0);
        feed(&b, 0.0, 0.0);
        assert_eq!(b.try_init(), fmi2Status_fmi2OK);
        assert_eq!(
            b.real("synthesis_reused"),
            1.0,
            "design {design}: after reset"
        );
    }
}

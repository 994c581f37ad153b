//! VehiclePlant's bounded work per `fmi2DoStep` (issue 14 item 1): the tunable parameter
//! `h_max`, declared after the parameter table, is the largest communication step accepted;
//! a larger step is `fmi2Error` naming `h` and `h_max` before any substep runs (state, time and
//! outputs unchanged), so a master that passes milliseconds for seconds gets an answer at once.

use fmi2::model_description::Causality;
use fmi2::testing::{Fmu, Level, has};
use fmu_plant::PlantModel;
use fmu_plant::declaration::{
    END_PARAMETERS, H_MAX_DEFAULT, H_MAX_RANGE, H_MAX_VR, PARAMETERS, model_info,
};

type Plant = Fmu<PlantModel>;

const OK: u32 = 0;
const ERROR: u32 = 3;

/// An initialised plant rolling at 20 m/s with a small steering command.
fn rolling() -> Plant {
    let p = Plant::with("plant", true, None);
    assert_eq!(p.set_real("vx0", 20.0), OK);
    p.init();
    assert_eq!(p.set_real("delta_cmd", 0.01), OK);
    p
}

#[test]
fn h_max_is_declared_after_the_table_with_its_range() {
    let info = model_info();
    let v = info.by_name("h_max").expect("h_max is declared");
    assert_eq!(v.value_reference, H_MAX_VR);
    assert_eq!(
        H_MAX_VR,
        PARAMETERS.first_vr() + PARAMETERS.params().len() as u32,
        "appended after the last parameter: earlier value references stay"
    );
    assert_eq!(v.causality, Causality::Parameter);
    assert_eq!((v.min, v.max), (Some(H_MAX_RANGE.0), Some(H_MAX_RANGE.1)));
    // Parameters added since come after it, so h_max keeps its value reference too.
    assert_eq!(END_PARAMETERS.first_vr(), H_MAX_VR + 1);
    let last = info.variables.iter().map(|v| v.value_reference).max();
    assert_eq!(
        last,
        Some(H_MAX_VR + END_PARAMETERS.params().len() as u32),
        "only the later parameters follow h_max"
    );
}

#[test]
fn a_step_above_h_max_is_refused_before_any_work() {
    let p = rolling();
    assert_eq!(p.real("h_max"), H_MAX_DEFAULT);
    for _ in 0..10 {
        assert_eq!(p.step(p.last_successful_time(), 0.01), OK);
    }
    let before = p.snapshot().expect("snapshot");
    let x = p.real("X");
    // What a master that passes milliseconds for seconds sends: 1e10 s would be 1e12 substeps
    // (months of CPU); it must be refused at once.
    for h in [H_MAX_DEFAULT.next_up(), 1.0e4, 1.0e10, 1.0e17] {
        p.clear_logs();
        assert_eq!(p.step(0.1, h), ERROR, "h = {h}");
        assert!(
            has(
                &p.logs(),
                Level::Error,
                &[
                    "exceeds the largest step this FMU accepts",
                    "(parameter 'h_max')"
                ]
            ),
            "h = {h}: {:?}",
            p.logs()
        );
    }
    assert_eq!(p.snapshot().expect("snapshot"), before, "nothing changed");
    assert_eq!(p.real("X"), x);
    assert_eq!(p.last_successful_time(), 0.1);
    // The instance stays usable.
    assert_eq!(p.step(0.1, 0.01), OK);
    assert!(p.real("X") > x);
}

#[test]
fn a_tuned_h_max_applies_from_the_next_step() {
    let p = rolling();
    assert_eq!(p.set_real("h_max", 0.5), OK, "h_max is tunable");
    p.clear_logs();
    assert_eq!(p.step(0.0, 0.75), ERROR);
    assert!(has(
        &p.logs(),
        Level::Error,
        &[
            "communicationStepSize 0.75 s exceeds",
            "0.5 s (parameter 'h_max')"
        ]
    ));
    assert_eq!(p.step(0.0, 0.5), OK);
    assert_eq!(p.last_successful_time(), 0.5);
    // Outside its declared range it is refused like every parameter, not clamped.
    assert_eq!(p.set_real("h_max", H_MAX_RANGE.1.next_up()), ERROR);
    assert_eq!(p.set_real("h_max", H_MAX_RANGE.0.next_down()), ERROR);
    assert_eq!(p.real("h_max"), 0.5);
}

#[test]
fn a_step_of_h_max_itself_is_accepted_and_is_the_sum_of_small_steps() {
    // h = h_max works, and one step of 2 s gives the same state as 200 steps of 0.01 s up to
    // the substep partition (ceil(h / dt_max) equal substeps: both use dt_max = 0.01 exactly).
    let one = rolling();
    assert_eq!(one.set_real("h_max", 2.0), OK);
    assert_eq!(one.step(0.0, 2.0), OK);
    let many = rolling();
    let t = many.run(0.0, 0.01, 200, |_, _| {});
    assert!((t - 2.0).abs() < 1e-9);
    for name in ["X", "Y", "psi", "vx"] {
        let (a, b) = (one.real(name), many.real(name));
        assert!(
            (a - b).abs() <= 1e-6 * (1.0 + b.abs()),
            "{name}: {a} vs {b}"
        );
    }
}

#[test]
fn both_declared_bounds_of_h_max_are_accepted() {
    for bound in [H_MAX_RANGE.0, H_MAX_RANGE.1] {
        let p = Plant::with("plant", false, None);
        assert_eq!(p.set_real("h_max", bound), OK, "before initialization");
        assert_eq!(p.try_init(), OK, "h_max = {bound}");
        let h = bound.min(0.01);
        assert_eq!(p.step(0.0, h), OK, "h_max = {bound}, h = {h}");
        assert_eq!(p.step(h, h.next_up().max(bound.next_up())), ERROR);
    }
}

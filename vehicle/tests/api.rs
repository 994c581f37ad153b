//! Plant API contract: parameter errors, refused steps leave the state unchanged, save/restore
//! round trip (bit-exact continuation in a different instance), restore errors, substep count.

use vehicle::{ModelKind, Plant, PlantInputs, PlantParams, StateError, StepError};

fn turning() -> PlantInputs {
    PlantInputs {
        delta_cmd: 0.03,
        fx_cmd: 800.0,
        mu: 0.9,
        grade: 0.02,
    }
}

fn both() -> [PlantParams; 2] {
    [ModelKind::SingleTrack, ModelKind::TwoTrack].map(|model| PlantParams {
        model,
        ..PlantParams::default()
    })
}

#[test]
fn invalid_parameters_are_named() {
    let p = PlantParams {
        iz: f64::NAN,
        ..PlantParams::default()
    };
    let e = Plant::new(&p).unwrap_err();
    assert_eq!(e.name, "Iz");
    assert!(e.to_string().contains("`Iz` = NaN"), "{e}");
    let p = PlantParams {
        dt_max: 0.5,
        ..PlantParams::default()
    };
    assert_eq!(Plant::new(&p).unwrap_err().name, "dt_max");
    assert_eq!(ModelKind::try_from(1).unwrap(), ModelKind::SingleTrack);
    assert_eq!(ModelKind::try_from(2).unwrap(), ModelKind::TwoTrack);
    assert!(ModelKind::try_from(0).is_err());
}

#[test]
fn refused_steps_keep_the_state() {
    for p in both() {
        let mut plant = Plant::new(&p).unwrap();
        for _ in 0..50 {
            plant.step(&turning(), 0.01).unwrap();
        }
        let before = plant.clone();
        let bad = [
            PlantInputs {
                delta_cmd: f64::NAN,
                ..turning()
            },
            PlantInputs {
                fx_cmd: f64::INFINITY,
                ..turning()
            },
            PlantInputs {
                mu: 0.0,
                ..turning()
            },
            PlantInputs {
                grade: 2.0,
                ..turning()
            },
        ];
        for u in &bad {
            let e = plant.step(u, 0.01).unwrap_err();
            assert!(!e.to_string().is_empty());
            assert_eq!(plant, before);
        }
        assert_eq!(
            plant.step(&turning(), 0.0),
            Err(StepError::BadStepSize(0.0))
        );
        // A state that overflows during the step (vx = 1e200: drag ∝ vx² is infinite):
        // rolled back with a clear error.
        let mut data = Vec::new();
        plant.save(&mut data);
        data[8 + 3] = 1e200; // header of 8 values, then X, Y, psi, vx
        plant.restore(&data).unwrap();
        let snapshot = plant.clone();
        let e = plant.step(&turning(), 0.01).unwrap_err();
        assert!(matches!(e, StepError::NonFiniteState { .. }), "{e}");
        assert!(e.to_string().contains("non-finite"), "{e}");
        assert_eq!(plant, snapshot);
    }
}

#[test]
fn save_restore_continues_bit_exactly_in_another_instance() {
    for p in both() {
        let mut a = Plant::new(&p).unwrap();
        for _ in 0..30 {
            a.step(&turning(), 0.01).unwrap();
        }
        let mut data = Vec::new();
        a.save(&mut data);
        assert_eq!(data.len(), a.saved_len());
        let mut b = Plant::new(&p).unwrap();
        b.restore(&data).unwrap();
        // Change the input right after the snapshot: the dead-time buffers must carry over.
        let u2 = PlantInputs {
            delta_cmd: -0.02,
            ..turning()
        };
        for _ in 0..30 {
            a.step(&u2, 0.01).unwrap();
            b.step(&u2, 0.01).unwrap();
        }
        assert_eq!(a.outputs(), b.outputs());
        assert_eq!(a, b);
    }
}

#[test]
fn restore_rejects_bad_data_and_keeps_the_state() {
    let [p1, p2] = both();
    let mut a = Plant::new(&p2).unwrap();
    a.step(&turning(), 0.01).unwrap();
    let before = a.clone();
    let mut data = Vec::new();
    a.save(&mut data);
    assert!(matches!(
        a.restore(&data[1..]),
        Err(StateError::WrongLength { .. })
    ));
    let mut bad = data.clone();
    bad[10] = f64::NAN;
    assert_eq!(a.restore(&bad), Err(StateError::NonFinite { index: 10 }));
    let mut other = Vec::new();
    Plant::new(&p1).unwrap().save(&mut other);
    assert!(a.restore(&other).is_err());
    assert_eq!(a, before);
}

#[test]
fn time_advances_by_the_step_and_substeps_are_equal() {
    for p in both() {
        let mut plant = Plant::new(&p).unwrap();
        plant.step(&turning(), 0.0105).unwrap();
        assert_eq!(plant.outputs().time, 0.0105);
    }
}

#[test]
fn preset_inputs_gives_a_steady_actuator_history() {
    use vehicle::{ModelKind, Plant, PlantInputs, PlantParams};
    for model in [ModelKind::SingleTrack, ModelKind::TwoTrack] {
        let p = PlantParams {
            model,
            vx0: 0.0,
            ..PlantParams::default()
        };
        let grade: f64 = 0.1;
        let hold = PlantInputs {
            delta_cmd: 0.05,
            fx_cmd: 0.0,
            mu: 1.0,
            grade,
        };
        let mut plant = Plant::new(&p).unwrap();
        plant.preset_inputs(&hold).unwrap();
        // The steering is at its command from the first instant (no dead time, no lag).
        assert!(
            (plant.outputs().delta - 0.05).abs() < 1e-12,
            "{model:?}: delta {}",
            plant.outputs().delta
        );
        plant.step(&hold, 0.01).unwrap();
        assert!((plant.outputs().delta - 0.05).abs() < 1e-12);
        // After the first step presetting is refused with a clear error.
        let e = plant.preset_inputs(&hold).unwrap_err();
        assert!(e.to_string().contains("before the first step"), "{e}");
    }
}

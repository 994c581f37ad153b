//! VehiclePlant's parameter table: every parameter reaches its own `PlantParams` field, the
//! declared ranges are exactly what initialization accepts (both models, each bound), and
//! parameters the selected model ignores are reported at initialization (issue 14 items 3, 5).

use fmi2::model_description::{Causality, ScalarType, Start, Variable};
use fmi2::{CoSimModel, Context, Logger, Status, Value, Values};
use fmu_plant::PlantModel;
use fmu_plant::declaration::{END_PARAMETERS, H_MAX_VR, PARAMETERS, model_info};
use fmu_plant::model::params_from;
use std::sync::{Arc, Mutex};
use vehicle::PlantParams;

/// VehiclePlant driven through its exported C functions.
type Plant = fmi2::testing::Fmu<PlantModel>;

/// The parameters of the two tables (`h_max`, the FMU's step limit between them, is tested in
/// `tests/step_limit.rs`).
fn parameters() -> Vec<Variable> {
    model_info()
        .variables
        .into_iter()
        .filter(|v| v.causality == Causality::Parameter && v.value_reference != H_MAX_VR)
        .collect()
}

/// Entries of [`PARAMETERS`] and [`END_PARAMETERS`].
fn table_len() -> usize {
    PARAMETERS.params().len() + END_PARAMETERS.params().len()
}

/// `field.path = value` of every leaf of a `{:#?}` rendering (nested structs joined with `.`).
fn fields(p: &PlantParams) -> Vec<(String, String)> {
    let text = format!("{p:#?}");
    let mut stack: Vec<String> = Vec::new();
    let mut out = Vec::new();
    for line in text.lines().skip(1) {
        let line = line.trim().trim_end_matches(',');
        if line == "}" {
            stack.pop();
        } else if let Some((name, value)) = line.split_once(": ") {
            let path: String = stack.iter().map(|s| format!("{s}.")).collect::<String>() + name;
            if value.ends_with('{') {
                stack.push(name.to_string());
            } else {
                out.push((path, value.to_string()));
            }
        }
    }
    out
}

/// The FMU name and a field path compared without case, `_` and `.` (`CdA` ~ `cd_a`,
/// `tyre_lky` ~ `tyre.lky`).
fn same_name(fmu_name: &str, field: &str) -> bool {
    let norm = |s: &str| {
        s.chars()
            .filter(|c| *c != '_' && *c != '.')
            .collect::<String>()
            .to_lowercase()
    };
    norm(fmu_name) == norm(field)
}

/// A value of the parameter inside its declared range, other than the start value, and
/// different for each `k`.
fn distinct_value(v: &Variable, k: usize, n: usize) -> Value {
    let (lo, hi) = (v.min.unwrap(), v.max.unwrap());
    match v.start.as_ref().unwrap() {
        Start::Integer(s) => Value::Integer(if *s == lo as i32 {
            hi as i32
        } else {
            lo as i32
        }),
        Start::Real(s) => {
            let mut frac = (k + 1) as f64 / (n + 2) as f64;
            if lo + (hi - lo) * frac == *s {
                frac *= 0.5;
            }
            assert_ne!(lo + (hi - lo) * frac, *s, "{}", v.name);
            Value::Real(lo + (hi - lo) * frac)
        }
        other => panic!("{}: no distinct value for {other:?}", v.name),
    }
}

fn with_values(changes: &[(u32, Value)]) -> Values {
    let info = model_info();
    let mut values = Values::from_start(&info);
    for (vr, x) in changes {
        *values.get_mut(*vr).unwrap() = x.clone();
    }
    values
}

#[test]
fn every_parameter_reaches_its_own_field() {
    let params = parameters();
    assert_eq!(params.len(), table_len());
    let default = fields(&PlantParams::default());
    let n = params.len();
    let mut seen: Vec<String> = Vec::new();
    let mut all = Vec::new();
    for (k, var) in params.iter().enumerate() {
        let x = distinct_value(var, k, n);
        all.push((var.value_reference, x.clone()));
        let p = params_from(&with_values(&[(var.value_reference, x.clone())]))
            .unwrap_or_else(|e| panic!("{} = {x:?}: {e}", var.name));
        let changed: Vec<_> = fields(&p)
            .into_iter()
            .zip(&default)
            .filter(|(now, before)| now.1 != before.1)
            .map(|(now, _)| now)
            .collect();
        assert_eq!(changed.len(), 1, "{} = {x:?} changed {changed:?}", var.name);
        let (field, shown) = &changed[0];
        assert!(
            same_name(&var.name, field),
            "{} sets the field {field}",
            var.name
        );
        if let Value::Real(x) = x {
            assert_eq!(shown, &format!("{x:?}"), "{}", var.name);
        }
        assert!(!seen.contains(field), "{field} is set by two parameters");
        seen.push(field.clone());
    }
    // All at once: each field holds its own parameter's value (no entry overwrites another).
    let p = params_from(&with_values(&all)).unwrap();
    let now = fields(&p);
    for ((vr, x), field) in all.iter().zip(&seen) {
        let shown = &now.iter().find(|(f, _)| f == field).unwrap().1;
        if let Value::Real(x) = x {
            assert_eq!(shown, &format!("{x:?}"), "value reference {vr}");
        }
    }
}

#[test]
fn values_outside_the_declared_range_are_refused_at_initialization_too() {
    // fmi2Set* refuses them; a values set that bypasses it (e.g. built from a snapshot) meets
    // the same bounds when the parameters are read.
    for var in parameters() {
        let (lo, hi) = (var.min.unwrap(), var.max.unwrap());
        let beyond = match var.scalar_type {
            ScalarType::Real => vec![
                Value::Real(lo.next_down()),
                Value::Real(hi.next_up()),
                Value::Real(f64::NAN),
            ],
            _ => vec![Value::Integer(lo as i32 - 1), Value::Integer(hi as i32 + 1)],
        };
        for x in beyond {
            let e = params_from(&with_values(&[(var.value_reference, x.clone())])).unwrap_err();
            let needle = format!("parameter `{}` = ", var.name);
            assert!(e.starts_with(&needle), "{} = {x:?}: {e}", var.name);
            assert!(
                e.contains("outside its declared range") || e.contains("must be finite"),
                "{e}"
            );
        }
    }
}

#[test]
fn every_declared_bound_initialises_and_steps_in_both_models() {
    let info = model_info();
    let outputs: Vec<&str> = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.name.as_str())
        .collect();
    let mut checked = 0;
    for var in parameters() {
        for bound in [var.min.unwrap(), var.max.unwrap()] {
            for model in [1, 2] {
                let p = Plant::with("plant", false, None);
                assert_eq!(p.set_integer("model", model), 0);
                let status = match var.scalar_type {
                    ScalarType::Real => p.set_real(var.name.as_str(), bound),
                    _ => p.set_integer(var.name.as_str(), bound as i32),
                };
                assert_eq!(status, 0, "set {} = {bound}", var.name);
                let init = p.try_init();
                assert_eq!(init, 0, "model {model}: {} = {bound} refused", var.name);
                assert_eq!(
                    p.step(0.0, 0.01),
                    0,
                    "model {model}: {} = {bound}",
                    var.name
                );
                for o in &outputs {
                    let x = p.real(*o);
                    assert!(
                        x.is_finite(),
                        "model {model}, {} = {bound}: {o} = {x}",
                        var.name
                    );
                }
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 4 * table_len());
}

/// Runs the model directly with a logger that keeps every message; returns the messages and
/// the values after `steps` steps of 0.01 s with a steering step.
fn run_logged(changes: &[(&str, f64)], steps: usize) -> (Vec<(Status, String)>, Values) {
    let info = model_info();
    let mut values = Values::from_start(&info);
    for (name, x) in changes {
        let vr = info.by_name(name).unwrap().value_reference;
        match values.get_mut(vr).unwrap() {
            Value::Integer(slot) => *slot = *x as i32,
            Value::Real(slot) => *slot = *x,
            other => panic!("{name}: {other:?}"),
        }
    }
    let log = Arc::new(Mutex::new(Vec::new()));
    let sink = log.clone();
    let logger = Logger::new(
        Some(Box::new(move |status, _category: &str, message: &str| {
            sink.lock().unwrap().push((status, message.to_string()));
        })),
        &info.log_categories,
        true,
    );
    let ctx = Context {
        instance_name: "plant",
        resource_dir: None,
        logger: &logger,
    };
    let mut model = PlantModel::instantiate(&values, &ctx).unwrap();
    model.exit_initialization(&mut values, &ctx).unwrap();
    values.set_real(info.by_name("delta_cmd").unwrap().value_reference, 0.02);
    for k in 0..steps {
        model
            .do_step(&mut values, k as f64 * 0.01, 0.01, &ctx)
            .unwrap();
    }
    let messages = log.lock().unwrap().clone();
    (messages, values)
}

fn output(values: &Values, name: &str) -> f64 {
    values.real(model_info().by_name(name).unwrap().value_reference)
}

fn warnings(log: &[(Status, String)]) -> Vec<&str> {
    log.iter()
        .filter(|(s, _)| *s == Status::Warning)
        .map(|(_, m)| m.as_str())
        .collect()
}

#[test]
fn cf_and_cr_with_model_2_are_reported_and_change_nothing() {
    let (log, nominal) = run_logged(&[], 100);
    assert_eq!(warnings(&log), Vec::<&str>::new());
    let (log, with_cf) = run_logged(&[("Cf", 50_000.0), ("Cr", 60_000.0)], 100);
    let w = warnings(&log);
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(
        w[0].contains("`Cf` = 50000 has no effect with model = 2") && w[0].contains("`tyre_lky`"),
        "{}",
        w[0]
    );
    assert!(w[1].contains("`Cr` = 60000"), "{}", w[1]);
    // Ignored means ignored: every output is the nominal one, bit for bit.
    for v in model_info().variables {
        if v.causality == Causality::Output {
            let (a, b) = (output(&with_cf, &v.name), output(&nominal, &v.name));
            assert_eq!(a.to_bits(), b.to_bits(), "{}: {a} vs {b}", v.name);
        }
    }
    // tyre_lky is the way to change model 2's cornering stiffness: a softer tyre turns less.
    let (log, soft) = run_logged(&[("tyre_lky", 0.5)], 100);
    assert_eq!(warnings(&log), Vec::<&str>::new());
    let (r_soft, r_nominal) = (output(&soft, "r"), output(&nominal, "r"));
    assert!(
        r_soft < 0.95 * r_nominal,
        "yaw rate {r_soft} vs {r_nominal}"
    );
}

#[test]
fn model_1_reports_the_two_track_parameters_it_ignores() {
    let (log, _) = run_logged(&[("model", 1.0), ("Cf", 50_000.0)], 1);
    assert_eq!(warnings(&log), Vec::<&str>::new(), "Cf is model 1's");
    let (log, _) = run_logged(&[("model", 1.0), ("h_cg", 0.7), ("tyre_lky", 2.0)], 1);
    let w = warnings(&log);
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(
        w[0].contains("`h_cg` = 0.7 has no effect with model = 1"),
        "{}",
        w[0]
    );
    assert!(w[1].contains("`tyre_lky` = 2"), "{}", w[1]);
}

/// `vehicle::Plant` with `integrator` and otherwise default parameters, stepped as
/// [`run_logged`] steps the FMU: (X, Y, psi, vx, vy, r) after `steps` steps.
fn run_direct(integrator: vehicle::Integrator, steps: usize) -> [f64; 6] {
    let p = PlantParams {
        integrator,
        ..PlantParams::default()
    };
    let mut plant = vehicle::Plant::new(&p).unwrap();
    let u = vehicle::PlantInputs {
        delta_cmd: 0.02,
        fx_cmd: 0.0,
        mu: 1.0,
        grade: 0.0,
    };
    for _ in 0..steps {
        plant.step(&u, 0.01).unwrap();
    }
    let o = plant.outputs();
    [o.x, o.y, o.psi, o.vx, o.vy, o.r]
}

#[test]
fn integrator_defaults_to_midpoint_and_1_selects_rk4() {
    let info = model_info();
    let v = info.by_name("integrator").unwrap();
    assert_eq!(
        v.start,
        Some(Start::Integer(2)),
        "explicit midpoint is the declared default"
    );
    let names = ["X", "Y", "psi", "vx", "vy", "r"];
    let outputs = |values: &Values| names.map(|n| output(values, n));
    let (_, default) = run_logged(&[], 100);
    let (_, midpoint) = run_logged(&[("integrator", 2.0)], 100);
    let (_, rk4) = run_logged(&[("integrator", 1.0)], 100);
    let bits = |a: [f64; 6]| a.map(f64::to_bits);
    assert_eq!(bits(outputs(&default)), bits(outputs(&midpoint)));
    assert_eq!(
        bits(outputs(&default)),
        bits(run_direct(vehicle::Integrator::Midpoint, 100))
    );
    assert_eq!(
        bits(outputs(&rk4)),
        bits(run_direct(vehicle::Integrator::Rk4, 100))
    );
    // The two methods are different arithmetic (≈ 1e-6 apart after 1 s, not bit for bit).
    assert_ne!(bits(outputs(&rk4)), bits(outputs(&midpoint)));
    let dy = (output(&rk4, "Y") - output(&midpoint, "Y")).abs();
    assert!(dy < 1e-4, "Y differs by {dy} m");
}

//! PathController's parameter table: every parameter reaches its own field, the declared ranges
//! are what initialization accepts for the controllers that read the parameter (each bound), and
//! a parameter the selected controller does not read is neither checked nor silently taken: it
//! is reported at initialization (issue 14 item 3, issue 15 item 2).

use control::aware::design_model::SpeedTriangle;
use control::aware::synthesis::AwareGains;
use control::design;
use control::lateral::scheduling::{ScheduledGains, SpeedPolytope};
use control::{Measurement, Path};
use fmi2::model_description::{Causality, ScalarType, Start, Variable};
use fmi2::testing::{Fmu, Level, Rec, has};
use fmi2::{Value, Values};
use fmu_controller::ControllerModel;
use fmu_controller::declaration::{CtrlVar, PARAMETERS, model_info, parameters};
use fmu_controller::model::setup_from;

/// PathController driven through its exported C functions.
type Ctrl = Fmu<ControllerModel>;

fn declared() -> Vec<Variable> {
    model_info()
        .variables
        .into_iter()
        .filter(|v| v.causality == Causality::Parameter)
        .collect()
}

/// `field.path = value` of every leaf of a `{:#?}` rendering (nested structs joined with `.`).
fn fields(text: &str) -> Vec<(String, String)> {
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

/// The FMU name and the last part of a field path compared without case and `_`
/// (`Iz_nom` ~ `params.iz_nom`, `formulation` ~ `design.formulation`).
fn same_name(fmu_name: &str, field: &str) -> bool {
    let norm = |s: &str| s.replace('_', "").to_lowercase();
    norm(fmu_name) == norm(field.rsplit('.').next().unwrap())
}

/// A value other than the start value, inside the declared range, different for each `k`.
fn distinct_value(v: &Variable, k: usize, n: usize) -> Value {
    match v.start.as_ref().unwrap() {
        Start::Integer(s) => {
            let (lo, hi) = (v.min.unwrap() as i32, v.max.unwrap() as i32);
            Value::Integer(if *s == lo { hi } else { lo })
        }
        Start::Real(s) => {
            let (lo, hi) = (v.min.unwrap(), v.max.unwrap());
            let mut frac = (k + 1) as f64 / (n + 2) as f64;
            if lo + (hi - lo) * frac == *s {
                frac *= 0.5;
            }
            assert_ne!(lo + (hi - lo) * frac, *s, "{}", v.name);
            Value::Real(lo + (hi - lo) * frac)
        }
        Start::Boolean(s) => Value::Boolean(!s),
        Start::String(_) => Value::String("ramp".into()),
    }
}

fn with_values(changes: &[(u32, Value)]) -> Values {
    let mut values = Values::from_start(&model_info());
    for (vr, x) in changes {
        *values.get_mut(*vr).unwrap() = x.clone();
    }
    values
}

#[test]
fn the_table_is_the_design_steps_parameters_at_unchanged_value_references() {
    let names: Vec<&str> = parameters().map(|(_, p)| p.name).collect();
    let mut want = design::parameter_names();
    let mut have = names.clone();
    want.sort_unstable();
    have.sort_unstable();
    assert_eq!(have, want, "table vs control::design::parameter_names");
    // The selection block sits at its handles; the rest follows the last handle.
    let selection: Vec<(u32, &str)> = PARAMETERS[0].iter().map(|(vr, p)| (vr, p.name)).collect();
    assert_eq!(
        selection,
        [
            (CtrlVar::Controller.vr(), "controller"),
            (CtrlVar::PathSpec.vr(), "path"),
            (CtrlVar::Formulation.vr(), "formulation"),
            (CtrlVar::Smc2Literal.vr(), "smc2_literal"),
        ]
    );
    assert_eq!(PARAMETERS[1].first_vr(), CtrlVar::ALL.len() as u32);
    assert_eq!(
        parameters().find(|(_, p)| p.name == "v_cruise").unwrap().0,
        50
    );
    assert_eq!(declared().len(), names.len());
}

#[test]
fn every_parameter_reaches_its_own_field() {
    let params = declared();
    let default = fields(&format!("{:#?}", setup_from(&with_values(&[])).unwrap()));
    let n = params.len();
    let mut seen: Vec<String> = Vec::new();
    let mut all = Vec::new();
    for (k, var) in params.iter().enumerate() {
        let x = distinct_value(var, k, n);
        all.push((var.value_reference, x.clone()));
        let s = setup_from(&with_values(&[(var.value_reference, x.clone())]))
            .unwrap_or_else(|e| panic!("{} = {x:?}: {e}", var.name));
        let changed: Vec<_> = fields(&format!("{s:#?}"))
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
    let now = fields(&format!("{:#?}", setup_from(&with_values(&all)).unwrap()));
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
    for var in declared() {
        let (Some(lo), Some(hi)) = (var.min, var.max) else {
            continue;
        };
        let beyond = match var.scalar_type {
            ScalarType::Real => vec![
                Value::Real(lo.next_down()),
                Value::Real(hi.next_up()),
                Value::Real(f64::NAN),
            ],
            _ => vec![Value::Integer(lo as i32 - 1), Value::Integer(hi as i32 + 1)],
        };
        for x in beyond {
            let e = setup_from(&with_values(&[(var.value_reference, x.clone())])).unwrap_err();
            assert!(
                e.starts_with(&format!("parameter `{}` = ", var.name)),
                "{} = {x:?}: {e}",
                var.name
            );
            assert!(
                e.contains("outside its declared range") || e.contains("must be finite"),
                "{e}"
            );
        }
    }
}

/// The rules across parameters: walking one of a pair to a bound moves its partner to the bound
/// of its own range that keeps the pair consistent (`m_min <= m_max`, `Iz_min <= Iz_max`,
/// `vx_min < vx_max`).
const PAIRS: [(&str, &str); 4] = [
    ("m_min", "m_max"),
    ("Iz_min", "Iz_max"),
    ("vx_min", "vx_max"),
    ("aware_vx_min", "aware_vx_max"),
];

/// The parameter values of a walk step: `name = value` and the partner moved if needed.
fn walk_step(name: &str, value: &Value) -> Vec<(String, Value)> {
    let info = model_info();
    let real = |n: &str| info.by_name(n).unwrap().clone();
    let mut out = vec![(name.to_string(), value.clone())];
    let Value::Real(x) = *value else { return out };
    for (low, high) in PAIRS {
        let start = |v: &Variable| match v.start {
            Some(Start::Real(s)) => s,
            _ => unreachable!(),
        };
        if name == low && x >= start(&real(high)) {
            out.push((high.into(), Value::Real(real(high).max.unwrap())));
        }
        if name == high && x <= start(&real(low)) {
            out.push((low.into(), Value::Real(real(low).min.unwrap())));
        }
    }
    out
}

/// The declared bounds of a parameter (both values of a Boolean; no String has a range).
fn bounds(var: &Variable) -> Vec<Value> {
    match var.scalar_type {
        ScalarType::Real => vec![Value::Real(var.min.unwrap()), Value::Real(var.max.unwrap())],
        ScalarType::Integer => vec![
            Value::Integer(var.min.unwrap() as i32),
            Value::Integer(var.max.unwrap() as i32),
        ],
        ScalarType::Boolean => vec![Value::Boolean(false), Value::Boolean(true)],
        ScalarType::String => vec![],
    }
}

/// Whether `x` is the declared start value of `var`.
fn is_start(var: &Variable, x: &Value) -> bool {
    match (var.start.as_ref().unwrap(), x) {
        (Start::Real(s), Value::Real(x)) => s == x,
        (Start::Integer(s), Value::Integer(x)) => s == x,
        (Start::Boolean(s), Value::Boolean(x)) => s == x,
        (Start::String(s), Value::String(x)) => s == x,
        _ => false,
    }
}

fn set(c: &Ctrl, name: &str, x: &Value) -> u32 {
    match x {
        Value::Real(x) => c.set_real(name, *x),
        Value::Integer(x) => c.set_integer(name, *x),
        Value::Boolean(x) => c.set_booleans(&[c.vr(name)], &[i32::from(*x)]),
        Value::String(x) => c.set_string(name, x),
    }
}

/// A vehicle at the start of the DLC, at 20 m/s, 0.2 m left of the path.
fn feed(c: &Ctrl) {
    for (n, x) in [("X", 0.0), ("Y", 0.2), ("psi", 0.0), ("vx", 20.0)] {
        assert_eq!(c.set_real(n, x), 0);
    }
}

fn warnings(logs: &[Rec]) -> Vec<&str> {
    logs.iter()
        .filter(|r| r.level == Level::Warn)
        .map(|r| r.message.as_str())
        .collect()
}

/// Controllers 3 and 4 through the C ABI at every bound of every parameter, whether they read it
/// or not: initialization succeeds, a first step gives finite outputs, and a bound away from the
/// default that the controller does not read is reported. A value the controller reads is
/// validated, so acceptance is the declared range (apart from the pairs above).
///
/// Controllers 1 and 2 at every bound of the parameters they read, in-process: the parameters
/// from the FMU's values (`setup_from`, as at initialization), the validation and the controller
/// built around test gains step to finite commands. Their LMI synthesis is not run here (≈ 0.5 s
/// each): whether it is feasible depends on the whole set, not on one declared range (see
/// `docs/controller.md` §4), and `formulation = 2` is infeasible by design (the paper's
/// Theorem 1 as printed, `fmu.rs`).
#[test]
fn every_declared_bound_initialises_with_the_controllers_that_read_it() {
    let outputs: Vec<String> = model_info()
        .variables
        .into_iter()
        .filter(|v| v.causality == Causality::Output && v.scalar_type == ScalarType::Real)
        .map(|v| v.name)
        .collect();
    let path = Path::from_spec("dlc").unwrap();
    let (mut abi, mut in_process) = (0, 0);
    for var in declared() {
        let users = design::users(&var.name);
        for bound in bounds(&var) {
            let step = walk_step(&var.name, &bound);
            let (abi_kinds, lmi_kinds): (Vec<i32>, Vec<i32>) = match bound {
                Value::Integer(k) if var.name == "controller" => match k {
                    3 | 4 => (vec![k], vec![]),
                    _ => (vec![], vec![k]),
                },
                _ => (
                    vec![3, 4],
                    users
                        .iter()
                        .filter(|k| k.needs_lmi_gains())
                        .map(|k| k.index())
                        .collect(),
                ),
            };
            for kind in abi_kinds {
                let c = Ctrl::with("walk", true, None);
                assert_eq!(c.set_integer("controller", kind), 0);
                for (n, x) in &step {
                    assert_eq!(set(&c, n, x), 0, "set {n} = {x:?}");
                }
                feed(&c);
                let what = format!("controller {kind}, {step:?}");
                assert_eq!(c.try_init(), 0, "{what}: {:?}", c.errors());
                assert_eq!(c.step(0.0, 0.01), 0, "{what}: {:?}", c.errors());
                for o in &outputs {
                    let x = c.real(o.as_str());
                    assert!(x.is_finite(), "{what}: {o} = {x}");
                }
                let logs = c.logs();
                let reported = has(
                    &logs,
                    Level::Warn,
                    &[&format!("`{}` = ", var.name), "has no effect"],
                );
                // Whether this selection (the controller and any selection parameter the step
                // moved) reads the parameter.
                let mut changes: Vec<(u32, Value)> = step
                    .iter()
                    .map(|(n, x)| (model_info().by_name(n).unwrap().value_reference, x.clone()))
                    .collect();
                changes.push((CtrlVar::Controller.vr(), Value::Integer(kind)));
                let selected = setup_from(&with_values(&changes)).unwrap().params;
                let reads = design::uses(&selected, &var.name);
                let moved = !is_start(&var, &bound);
                assert_eq!(reported, moved && !reads, "{what}: {logs:?}");
                abi += 1;
            }
            for kind in lmi_kinds {
                let mut changes: Vec<(u32, Value)> = step
                    .iter()
                    .map(|(n, x)| (model_info().by_name(n).unwrap().value_reference, x.clone()))
                    .collect();
                changes.push((CtrlVar::Controller.vr(), Value::Integer(kind)));
                let what = format!("controller {kind}, {step:?}");
                let p = setup_from(&with_values(&changes))
                    .unwrap_or_else(|e| panic!("{what}: {e}"))
                    .params;
                p.validate().unwrap_or_else(|e| panic!("{what}: {e}"));
                let gains = ScheduledGains {
                    polytope: SpeedPolytope {
                        vx_min: p.vx_min,
                        vx_max: p.vx_max,
                    },
                    k: [[-0.05, -0.6, -0.01, -0.05]; 4],
                };
                let aware = AwareGains {
                    speeds: SpeedTriangle {
                        vx_min: p.aware_vx_min,
                        vx_max: p.aware_vx_max,
                    },
                    k: [[0.05, -0.3, -0.6, -0.01, -0.05, 0.1, 0.1]; 3],
                };
                let built = if p.lateral_design == 2 {
                    design::from_aware_gains(p, path.clone(), aware)
                } else {
                    design::from_gains(p, path.clone(), gains)
                };
                let mut ctrl = built.unwrap_or_else(|e| panic!("{what}: {e}"));
                let m = Measurement {
                    x: 0.0,
                    y: 0.2,
                    psi: 0.0,
                    vx: 20.0,
                    vy: 0.0,
                    r: 0.0,
                };
                let cmd = ctrl.step(&m, 0.01).unwrap();
                for x in [
                    cmd.delta_cmd,
                    cmd.fx_cmd,
                    cmd.vx_ref,
                    cmd.delta_fb,
                    cmd.m_hat,
                ] {
                    assert!(x.is_finite(), "{what}: {cmd:?}");
                }
                in_process += 1;
            }
        }
    }
    assert!(
        abi > 200 && in_process > 80,
        "{abi} through the ABI, {in_process} in-process"
    );
}

/// Issue 14 item 3: what the selected controller does not read is not checked, and each value
/// set away from its default is reported (it has no effect); what it reads is checked.
#[test]
fn parameters_the_controller_does_not_read_are_reported_not_refused() {
    let init = |kind: i32, changes: &[(&str, Value)]| {
        let c = Ctrl::with("ignored", true, None);
        assert_eq!(c.set_integer("controller", kind), 0);
        for (n, x) in changes {
            assert_eq!(set(&c, n, x), 0, "{n}");
        }
        feed(&c);
        let status = c.try_init();
        (status, c.logs())
    };
    let (status, logs) = init(4, &[]);
    assert_eq!(
        (status, warnings(&logs)),
        (0, vec![]),
        "defaults: no warning"
    );
    let changes = [
        ("vx_min", Value::Real(40.0)),
        ("vx_max", Value::Real(35.0)),
        ("lqr_q_ey", Value::Real(5.0)),
        ("formulation", Value::Integer(2)),
        ("steer_tau", Value::Real(0.2)),
        ("k_stanley", Value::Real(2.0)),
    ];
    let (status, logs) = init(4, &changes);
    assert_eq!(status, 0, "{logs:?}");
    let w = warnings(&logs);
    assert_eq!(w.len(), 5, "{w:?}");
    let expect = [
        "parameter `vx_min` = 40 has no effect with controller = 4: only controllers 1, 2, 3, 5 read it",
        "parameter `vx_max` = 35 has no effect",
        "parameter `lqr_q_ey` = 5 has no effect with controller = 4: only controller 3 reads it",
        "parameter `formulation` = 2 has no effect with controller = 4: only controllers 1, 2 read it",
        "parameter `steer_tau` = 0.2 has no effect with controller = 4: only controllers 1, 2, 3, 5 read it",
    ];
    for e in expect {
        assert!(w.iter().any(|m| m.contains(e)), "{e} not in {w:?}");
    }
    // The same vx pair with a controller that reads it is refused, naming the rule.
    let (status, logs) = init(3, &changes[..2]);
    assert_ne!(status, 0);
    assert!(
        has(
            &logs,
            Level::Error,
            &["parameter vx_max = 35", "must be > vx_min = 40"]
        ),
        "{logs:?}"
    );
    // m_min > m_max: the robust box of controller 1 only; the RBF-SMC of controller 3 reads the
    // two masses (its τ̂ band) without an order.
    let masses = [
        ("m_min", Value::Real(1700.0)),
        ("m_max", Value::Real(1600.0)),
    ];
    let (status, logs) = init(3, &masses);
    assert_eq!((status, warnings(&logs)), (0, vec![]), "{logs:?}");
    let (status, logs) = init(1, &masses);
    assert_ne!(status, 0);
    assert!(
        has(&logs, Level::Error, &["m_min = 1700", "m_max = 1600"]),
        "{logs:?}"
    );
}

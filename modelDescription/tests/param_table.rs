//! Parameter tables: the declared variables come from the entries and the struct's defaults,
//! values reach their fields through the same entries, and values outside the declared range,
//! of the wrong type or failing the field's conversion are refused with the parameter's name.

use model_description::param_table::{ParamTable, ParamValue};
use model_description::{DefaultExperiment, ModelInfo, ScalarType, Start, Variable, param};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    Slow = 1,
    Fast = 2,
}

impl From<Mode> for i32 {
    fn from(m: Mode) -> i32 {
        m as i32
    }
}

impl TryFrom<i32> for Mode {
    type Error = String;
    fn try_from(x: i32) -> Result<Mode, String> {
        match x {
            1 => Ok(Mode::Slow),
            2 => Ok(Mode::Fast),
            _ => Err(format!("parameter `mode` = {x} is invalid: must be 1 or 2")),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
struct Inner {
    gain: f64,
}

#[derive(Debug, Clone, PartialEq)]
struct Settings {
    mass: f64,
    mode: Mode,
    count: i32,
    on: bool,
    label: String,
    inner: Inner,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            mass: 1000.0,
            mode: Mode::Fast,
            count: 3,
            on: true,
            label: "dlc".into(),
            inner: Inner { gain: 0.5 },
        }
    }
}

const TABLE: ParamTable<Settings> = ParamTable::new(
    1,
    &[
        param!(Real "m" => mass, "kg", [100.0, 5000.0], "mass"),
        param!(Integer "mode" => mode, [1, 3], "mode (3 is in range but no mode)"),
        param!(Integer "count" => count, [0, 10], "count"),
        param!(Boolean "on" => on, "switch"),
        param!(String "label" => label, "label"),
        param!(Real "inner_gain" => inner.gain, "1", [0.0, 1.0], "nested field"),
    ],
);

fn info(variables: Vec<Variable>) -> Result<ModelInfo, model_description::ModelInfoError> {
    ModelInfo::new(
        "T",
        "T",
        "test",
        "1",
        vec![],
        DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            tolerance: 1e-6,
            step_size: 0.01,
        },
        variables,
    )
}

fn with_input(table: &ParamTable<Settings>) -> Vec<Variable> {
    let mut vars = vec![Variable::input("u", 0.0, "1", "input")];
    vars[0].value_reference = 0;
    vars.extend(table.variables(&Settings::default()));
    vars
}

#[test]
fn variables_derive_from_the_entries_and_the_defaults() {
    let info = info(with_input(&TABLE)).expect("valid declaration");
    let v = info.by_name("m").unwrap();
    assert_eq!(
        (v.value_reference, v.scalar_type, v.unit, v.min, v.max),
        (1, ScalarType::Real, Some("kg"), Some(100.0), Some(5000.0))
    );
    assert_eq!(v.start, Some(Start::Real(1000.0)));
    let starts: Vec<_> = info.variables[2..]
        .iter()
        .map(|v| v.start.clone().unwrap())
        .collect();
    assert_eq!(
        starts,
        [
            Start::Integer(2),
            Start::Integer(3),
            Start::Boolean(true),
            Start::String("dlc".into()),
            Start::Real(0.5),
        ]
    );
    assert_eq!(info.by_name("mode").unwrap().min, Some(1.0));
    assert_eq!(TABLE.by_name("inner_gain").unwrap().0, 6);
}

#[test]
fn a_table_placed_elsewhere_than_it_says_is_refused() {
    // Table says the block starts at 1; without the input in front it would start at 0.
    let e = info(TABLE.variables(&Settings::default())).unwrap_err();
    assert!(e.to_string().contains("value reference"), "{e}");
}

fn values(over: &[(u32, ParamValue<'static>)]) -> impl Fn(u32) -> Option<ParamValue<'static>> {
    let d = Settings::default();
    let mut all: Vec<(u32, ParamValue<'static>)> = vec![
        (1, ParamValue::Real(d.mass)),
        (2, ParamValue::Integer(2)),
        (3, ParamValue::Integer(d.count)),
        (4, ParamValue::Boolean(d.on)),
        (5, ParamValue::String("dlc")),
        (6, ParamValue::Real(d.inner.gain)),
    ];
    for (vr, x) in over {
        all.iter_mut().find(|(v, _)| v == vr).unwrap().1 = *x;
    }
    move |vr| all.iter().find(|(v, _)| *v == vr).map(|(_, x)| *x)
}

#[test]
fn apply_writes_every_field() {
    let mut s = Settings::default();
    TABLE
        .apply(
            &mut s,
            values(&[
                (1, ParamValue::Real(1500.0)),
                (2, ParamValue::Integer(1)),
                (3, ParamValue::Integer(7)),
                (4, ParamValue::Boolean(false)),
                (5, ParamValue::String("ramp")),
                (6, ParamValue::Real(0.25)),
            ]),
        )
        .unwrap();
    assert_eq!(
        s,
        Settings {
            mass: 1500.0,
            mode: Mode::Slow,
            count: 7,
            on: false,
            label: "ramp".into(),
            inner: Inner { gain: 0.25 },
        }
    );
}

fn refusal(over: &[(u32, ParamValue<'static>)]) -> String {
    let mut s = Settings::default();
    let e = TABLE.apply(&mut s, values(over)).unwrap_err();
    e.to_string()
}

#[test]
fn bad_values_are_refused_with_the_parameter_name() {
    assert_eq!(
        refusal(&[(1, ParamValue::Real(5000.5))]),
        "parameter `m` = 5000.5 is outside its declared range [100, 5000]"
    );
    assert_eq!(
        refusal(&[(1, ParamValue::Real(f64::NAN))]),
        "parameter `m` = NaN is invalid: must be finite"
    );
    assert_eq!(
        refusal(&[(3, ParamValue::Integer(-1))]),
        "parameter `count` = -1 is outside its declared range [0, 10]"
    );
    // In range, refused by the field's own conversion (its message names the parameter).
    assert_eq!(
        refusal(&[(2, ParamValue::Integer(3))]),
        "parameter `mode` = 3 is invalid: must be 1 or 2"
    );
    assert_eq!(
        refusal(&[(6, ParamValue::Integer(1))]),
        "parameter `inner_gain`: the table says Real, the value is of type Integer (declaration and table disagree)"
    );
    // Bounds themselves are accepted.
    let mut s = Settings::default();
    for b in [100.0, 5000.0] {
        TABLE
            .apply(&mut s, values(&[(1, ParamValue::Real(b))]))
            .unwrap();
        assert_eq!(s.mass, b);
    }
}

#[test]
fn a_missing_value_reference_is_an_error() {
    let mut s = Settings::default();
    let e = TABLE
        .apply(&mut s, |vr| values(&[])(vr).filter(|_| vr != 4))
        .unwrap_err();
    assert_eq!(e.name, "on");
    assert!(
        e.message.contains("value reference 4 does not exist"),
        "{e}"
    );
}

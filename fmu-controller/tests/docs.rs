//! The parameter tables of `docs/controller.md` §4 agree with the FMU's parameter table and the
//! design step: the same parameters, each once; each default the start value (rounded as
//! printed); each range the declared one; "read by" the controllers that read it
//! (`control::design::users`).

use control::design;
use fmi2::model_description::{Causality, Start};
use fmu_controller::declaration::model_info;

/// One row: names, defaults, range cell, "read by" cell.
struct Row {
    names: Vec<String>,
    defaults: Vec<String>,
    range: String,
    read_by: String,
}

/// The rows of every table in section 4 (between `## 4 Parameters` and `## 5`).
fn doc_rows() -> Vec<Row> {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../docs/controller.md"
    ))
    .expect("docs/controller.md");
    let section = text
        .split("\n## 4 Parameters\n")
        .nth(1)
        .expect("a section 4")
        .split("\n## 5 ")
        .next()
        .unwrap();
    let mut rows = Vec::new();
    for table in section
        .split("\n\n")
        .filter(|b| b.starts_with("| parameter | default | range | read by |"))
    {
        for line in table.lines().skip(2) {
            let cells: Vec<&str> = line.split('|').map(str::trim).collect();
            // Names are the backticked words of the first cell (units in brackets follow them).
            let names = cells[1]
                .split('`')
                .skip(1)
                .step_by(2)
                .map(str::to_string)
                .collect();
            let defaults = cells[2]
                .split(", ")
                .map(|d| d.trim_matches('`').replace('−', "-"))
                .collect();
            rows.push(Row {
                names,
                defaults,
                range: cells[3].to_string(),
                read_by: cells[4].to_string(),
            });
        }
    }
    rows
}

/// Whether `printed` is `x` rounded to the digits printed.
fn rounds_to(x: f64, printed: &str) -> bool {
    let shown: f64 = printed
        .parse()
        .unwrap_or_else(|_| panic!("number {printed}"));
    let (mantissa, exponent) = match printed.split_once('e') {
        Some((m, e)) => (m, e.parse::<i32>().unwrap()),
        None => (printed, 0),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    let half_ulp = 0.5 * 10f64.powi(exponent - decimals);
    (x - shown).abs() <= half_ulp * (1.0 + 1e-12)
}

fn read_by(name: &str) -> String {
    let users: Vec<String> = design::users(name)
        .into_iter()
        .map(|k| k.index().to_string())
        .collect();
    match users.len() {
        0 => "none".into(),
        n if n == control::params::ControllerKind::ALL.len() => "all".into(),
        _ => users.join(", "),
    }
}

#[test]
fn docs_parameter_tables_match_the_declaration() {
    let info = model_info();
    let mut documented: Vec<String> = Vec::new();
    for row in doc_rows() {
        let names = &row.names;
        assert!(!names.is_empty(), "a row without a backticked name");
        assert_eq!(
            row.defaults.len(),
            names.len(),
            "{names:?}: one default each"
        );
        for (name, default) in names.iter().zip(&row.defaults) {
            let v = info
                .by_name(name)
                .unwrap_or_else(|| panic!("docs list {name}, the FMU has no such variable"));
            assert_eq!(v.causality, Causality::Parameter, "{name}");
            match v.start.as_ref().unwrap() {
                Start::Real(x) => {
                    assert!(rounds_to(*x, default), "{name}: docs {default}, code {x}")
                }
                Start::Integer(x) => assert_eq!(default, &x.to_string(), "{name}"),
                Start::Boolean(x) => assert_eq!(default, &x.to_string(), "{name}"),
                Start::String(x) => assert_eq!(default, x, "{name}"),
            }
            let declared = match (v.min, v.max) {
                (Some(lo), Some(hi)) => Some((lo, hi)),
                _ => None,
            };
            let printed = row
                .range
                .strip_prefix('[')
                .and_then(|r| r.strip_suffix(']'))
                .and_then(|r| r.split_once(", "))
                .map(|(lo, hi)| (lo.parse().unwrap(), hi.parse().unwrap()));
            if printed.is_none() {
                assert_eq!(row.range, "—", "{name}: range cell");
            }
            assert_eq!(printed, declared, "{name}: docs range {}", row.range);
            assert_eq!(row.read_by, read_by(name), "{name}: read by");
            assert!(!documented.contains(name), "{name} documented twice");
            documented.push(name.clone());
        }
    }
    let mut declared: Vec<String> = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
        .map(|v| v.name.clone())
        .collect();
    documented.sort();
    declared.sort();
    assert_eq!(documented, declared, "docs §4: every parameter");
}

#[test]
fn rounding_rule() {
    assert!(rounds_to(30f64.to_radians(), "0.5236"));
    assert!(!rounds_to(30f64.to_radians(), "0.5235"));
    assert!(rounds_to(1e-6, "1e-6") && rounds_to(160_000.0, "160000"));
    assert!(!rounds_to(160_001.0, "160000"));
}

//! The parameter table of `docs/plant.md` agrees with the FMU's parameter table: the same
//! parameters, each default the start value (rounded as printed), each range the declared one.

use fmi2::model_description::{Causality, Start};
use fmu_plant::declaration::model_info;

/// Rows `(names, defaults, range)` of the table under `## Parameters`.
fn doc_rows() -> Vec<(Vec<String>, Vec<String>, String)> {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/plant.md"))
        .expect("docs/plant.md");
    let section = text
        .split("\n## Parameters\n")
        .nth(1)
        .expect("a Parameters section");
    let table = section
        .split("\n\n")
        .find(|block| block.starts_with("| FMU name | unit | default | range |"))
        .expect("the parameter table");
    table
        .lines()
        .skip(2)
        .map(|line| {
            let cells: Vec<&str> = line.split('|').map(str::trim).collect();
            let names = cells[1]
                .split(',')
                .map(|n| n.trim().trim_matches('`').to_string())
                .collect();
            let defaults = cells[3].split(", ").map(str::to_string).collect();
            (names, defaults, cells[4].to_string())
        })
        .collect()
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

#[test]
fn docs_parameter_table_matches_the_declaration() {
    let info = model_info();
    let mut documented = Vec::new();
    for (names, defaults, range) in doc_rows() {
        assert_eq!(defaults.len(), names.len(), "{names:?}: one default each");
        let (lo, hi) = range
            .trim_start_matches('[')
            .trim_end_matches(']')
            .split_once(", ")
            .unwrap_or_else(|| panic!("{names:?}: range {range}"));
        for (name, default) in names.iter().zip(&defaults) {
            let v = info
                .by_name(name)
                .unwrap_or_else(|| panic!("docs list {name}, the FMU has no such variable"));
            assert_eq!(v.causality, Causality::Parameter, "{name}");
            let start = match v.start {
                Some(Start::Real(x)) => x,
                Some(Start::Integer(x)) => f64::from(x),
                ref other => panic!("{name}: {other:?}"),
            };
            assert!(
                rounds_to(start, default),
                "{name}: docs {default}, code {start}"
            );
            assert_eq!(
                (v.min, v.max),
                (Some(lo.parse().unwrap()), Some(hi.parse().unwrap())),
                "{name}: docs range {range}"
            );
            documented.push(name.clone());
        }
    }
    let declared: Vec<&str> = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
        .map(|v| v.name.as_str())
        .collect();
    assert_eq!(
        documented, declared,
        "docs table: every parameter, in declaration order"
    );
}

#[test]
fn rounding_rule() {
    assert!(rounds_to(30f64.to_radians(), "0.5236"));
    assert!(!rounds_to(30f64.to_radians(), "0.5235"));
    assert!(rounds_to(1e-3, "0.001") && rounds_to(1e6, "1e6") && rounds_to(160_000.0, "160000"));
    assert!(!rounds_to(160_001.0, "160000"));
}

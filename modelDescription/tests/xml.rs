//! The generated modelDescription.xml parsed back and checked against the declaration and the
//! FMI 2.0 schema rules pathfmu relies on.

use model_description::xml::{fmt_real, model_description, write};
use model_description::{
    DefaultExperiment, LogCategory, ModelInfo, Variable, guid::interface_guid,
};
use quick_xml::Reader;
use quick_xml::events::Event;

model_description::variables! {
    enum V { U, Y, P, N, S, C }
}

fn declare(v: V) -> Variable {
    match v {
        V::U => Variable::input("u", 0.5, "m/s", "input"),
        V::Y => Variable::output("y", "m", "output"),
        V::P => Variable::parameter("p", 0.1, "1/s", "parameter").range(0.0, 1.0),
        V::N => Variable::parameter_integer("n", 2, "integer").range(1.0, 3.0),
        V::S => Variable::parameter_string("s", "a&b<c>", "string with XML specials"),
        V::C => Variable::calculated("c", "m", "calculated parameter"),
    }
}

fn info() -> ModelInfo {
    ModelInfo::from_handles(
        "T",
        "T",
        "test",
        "1",
        vec![LogCategory {
            name: "logX",
            description: "x",
        }],
        DefaultExperiment {
            start_time: 0.0,
            stop_time: 2.0,
            tolerance: 1e-6,
            step_size: 0.01,
        },
        V::ALL,
        declare,
    )
    .unwrap()
}

/// (element name, attributes) of every start/empty element, in document order.
fn elements(xml: &str) -> Vec<(String, Vec<(String, String)>)> {
    let mut r = Reader::from_str(xml);
    let mut out = Vec::new();
    loop {
        match r.read_event().unwrap() {
            Event::Start(e) | Event::Empty(e) => {
                let name = String::from_utf8(e.name().as_ref().to_vec()).unwrap();
                let attrs = e
                    .attributes()
                    .map(|a| {
                        let a = a.unwrap();
                        (
                            String::from_utf8(a.key.as_ref().to_vec()).unwrap(),
                            a.unescape_value().unwrap().into_owned(),
                        )
                    })
                    .collect();
                out.push((name, attrs));
            }
            Event::Eof => break,
            _ => {}
        }
    }
    out
}

fn attr<'a>(a: &'a [(String, String)], k: &str) -> Option<&'a str> {
    a.iter().find(|(n, _)| n == k).map(|(_, v)| v.as_str())
}

#[test]
fn element_order_follows_the_xsd() {
    let xml = model_description(&info());
    let top: Vec<String> = elements(&xml)
        .into_iter()
        .map(|(n, _)| n)
        .filter(|n| {
            [
                "CoSimulation",
                "UnitDefinitions",
                "LogCategories",
                "DefaultExperiment",
                "ModelVariables",
                "ModelStructure",
                "Outputs",
                "InitialUnknowns",
            ]
            .contains(&n.as_str())
        })
        .collect();
    assert_eq!(
        top,
        [
            "CoSimulation",
            "UnitDefinitions",
            "LogCategories",
            "DefaultExperiment",
            "ModelVariables",
            "ModelStructure",
            "Outputs",
            "InitialUnknowns"
        ]
    );
}

#[test]
fn variables_parse_back_to_the_declaration() {
    let i = info();
    let xml = model_description(&i);
    let els = elements(&xml);
    let svs: Vec<_> = els
        .iter()
        .enumerate()
        .filter(|(_, (n, _))| n == "ScalarVariable")
        .collect();
    assert_eq!(svs.len(), i.variables.len());
    for ((k, (_, a)), v) in svs.iter().zip(&i.variables) {
        assert_eq!(attr(a, "name"), Some(v.name.as_str()));
        assert_eq!(
            attr(a, "valueReference").unwrap().parse::<u32>().unwrap(),
            v.value_reference
        );
        let (tn, ta) = &els[k + 1];
        match v.name.as_str() {
            "u" => {
                assert_eq!(tn, "Real");
                assert_eq!(attr(a, "initial"), None, "no initial on inputs");
                assert_eq!(attr(ta, "start"), Some("0.5"));
                assert_eq!(attr(ta, "unit"), Some("m/s"));
            }
            "y" => {
                assert_eq!(attr(a, "initial"), Some("calculated"));
                assert_eq!(attr(ta, "start"), None);
            }
            "p" => {
                assert_eq!(
                    (attr(ta, "min"), attr(ta, "max"), attr(ta, "start")),
                    (Some("0"), Some("1"), Some("0.1"))
                );
                assert_eq!(attr(a, "variability"), Some("fixed"));
            }
            "n" => assert_eq!(
                (tn.as_str(), attr(ta, "start"), attr(ta, "min")),
                ("Integer", Some("2"), Some("1"))
            ),
            "s" => assert_eq!((tn.as_str(), attr(ta, "start")), ("String", Some("a&b<c>"))),
            "c" => assert_eq!(attr(a, "causality"), Some("calculatedParameter")),
            other => panic!("unexpected {other}"),
        }
    }
}

#[test]
fn model_structure_uses_one_based_indices() {
    let xml = model_description(&info());
    let els = elements(&xml);
    let pos = |tag: &str| els.iter().position(|(n, _)| n == tag).unwrap();
    let unknowns = |from: usize| -> Vec<usize> {
        els[from + 1..]
            .iter()
            .take_while(|(n, _)| n == "Unknown")
            .map(|(_, a)| attr(a, "index").unwrap().parse().unwrap())
            .collect()
    };
    assert_eq!(unknowns(pos("Outputs")), vec![2]);
    assert_eq!(unknowns(pos("InitialUnknowns")), vec![2, 6]);
}

#[test]
fn every_used_unit_is_defined_and_no_empty_initial_unknowns() {
    let xml = model_description(&info());
    let els = elements(&xml);
    let defined: Vec<&str> = els
        .iter()
        .filter(|(n, _)| n == "Unit")
        .filter_map(|(_, a)| attr(a, "name"))
        .collect();
    for u in ["m/s", "m", "1/s"] {
        assert!(defined.contains(&u), "unit {u} not defined");
    }
    assert!(!xml.contains("<InitialUnknowns/>"));
    // A model without outputs writes neither Outputs nor InitialUnknowns.
    let only_params = ModelInfo::from_handles(
        "Q",
        "Q",
        "q",
        "1",
        vec![],
        info().default_experiment,
        &[V::P],
        |_| declare(V::P),
    )
    .unwrap();
    let x = model_description(&only_params);
    assert!(
        !x.contains("Outputs") && !x.contains("InitialUnknowns"),
        "{x}"
    );
}

#[test]
fn guid_hashes_the_interface() {
    let a = info();
    let g = interface_guid(&a);
    assert_eq!(g, interface_guid(&info()), "deterministic");
    assert_eq!(g.len(), 38);
    let mut b = info();
    b.variables[2].start = Some(model_description::Start::Real(0.2));
    assert_ne!(
        g,
        interface_guid(&b),
        "a changed start value changes the GUID"
    );
    let mut c = info();
    c.variables[0].name = "u2".into();
    assert_ne!(g, interface_guid(&c));
    assert!(model_description(&a).contains(&format!("guid=\"{g}\"")));
    assert!(!write(&a, "").contains(&g));
}

#[test]
fn reals_round_trip() {
    for x in [
        0.0,
        0.1,
        -1.5e-7,
        1412.0,
        1e20,
        30f64.to_radians(),
        f64::MIN_POSITIVE,
        123456.789,
    ] {
        assert_eq!(fmt_real(x).parse::<f64>().unwrap(), x, "{x}");
    }
}

#[test]
fn invalid_declarations_are_rejected() {
    let bad = |v: Variable| {
        ModelInfo::from_handles(
            "B",
            "B",
            "b",
            "1",
            vec![],
            info().default_experiment,
            &[V::U],
            move |_| v.clone(),
        )
    };
    let mut v = Variable::input("u", 0.0, "m", "x");
    v.initial = Some(model_description::Initial::Exact);
    assert!(bad(v).unwrap_err().0.contains("inputs must not declare"));
    assert!(
        bad(Variable::input("u", 0.0, "furlong", "x"))
            .unwrap_err()
            .0
            .contains("unit")
    );
    assert!(
        bad(Variable::parameter("p", 5.0, "m", "x").range(0.0, 1.0))
            .unwrap_err()
            .0
            .contains("outside")
    );
    assert!(
        bad(Variable::parameter("p", f64::NAN, "m", "x"))
            .unwrap_err()
            .0
            .contains("finite")
    );
    assert!(
        bad(Variable::output("y", "m", " "))
            .unwrap_err()
            .0
            .contains("description")
    );
}

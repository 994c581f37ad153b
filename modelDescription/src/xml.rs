//! `modelDescription.xml` writer (quick-xml), following the FMI 2.0 XSD element order:
//! `CoSimulation`, `UnitDefinitions`, `LogCategories`, `DefaultExperiment`, `ModelVariables`,
//! `ModelStructure` (`Outputs`, `InitialUnknowns`, each written only when non-empty).
//! No timestamp is written, so the output is reproducible.

use crate::info::ModelInfo;
use crate::units;
use crate::variable::{Causality, Initial, ScalarType, Start, Variability, Variable};
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};

/// Formats a real so that it parses back to the same f64 (shortest round-trip representation).
pub fn fmt_real(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && !(1e-5..1e15).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn initial(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

fn type_element(t: ScalarType) -> &'static str {
    match t {
        ScalarType::Real => "Real",
        ScalarType::Integer => "Integer",
        ScalarType::Boolean => "Boolean",
        ScalarType::String => "String",
    }
}

struct Xml(Writer<Vec<u8>>);

impl Xml {
    fn event(&mut self, e: Event<'_>) {
        // Writing into a Vec<u8> cannot fail.
        self.0.write_event(e).expect("writing XML into memory");
    }
    fn empty(&mut self, name: &str, attrs: &[(&str, String)]) {
        let mut s = BytesStart::new(name);
        for (k, v) in attrs {
            s.push_attribute((*k, v.as_str()));
        }
        self.event(Event::Empty(s));
    }
    fn start(&mut self, name: &str, attrs: &[(&str, String)]) {
        let mut s = BytesStart::new(name);
        for (k, v) in attrs {
            s.push_attribute((*k, v.as_str()));
        }
        self.event(Event::Start(s));
    }
    fn end(&mut self, name: &str) {
        self.event(Event::End(BytesEnd::new(name)));
    }
}

fn type_attrs(v: &Variable) -> Vec<(&'static str, String)> {
    let mut a = Vec::new();
    if v.scalar_type == ScalarType::Real
        && let Some(u) = v.unit
    {
        a.push(("unit", u.to_string()));
    }
    if matches!(v.scalar_type, ScalarType::Real | ScalarType::Integer) {
        let f = |x: f64| {
            if v.scalar_type == ScalarType::Integer {
                format!("{}", x as i64)
            } else {
                fmt_real(x)
            }
        };
        if let Some(m) = v.min {
            a.push(("min", f(m)));
        }
        if let Some(m) = v.max {
            a.push(("max", f(m)));
        }
    }
    if let Some(s) = &v.start {
        let text = match s {
            Start::Real(x) => fmt_real(*x),
            Start::Integer(i) => i.to_string(),
            Start::Boolean(b) => b.to_string(),
            Start::String(s) => s.clone(),
        };
        a.push(("start", text));
    }
    a
}

/// The units used by the model's variables, in table order.
pub fn used_units(info: &ModelInfo) -> Vec<&'static str> {
    units::UNITS
        .iter()
        .map(|(n, _)| *n)
        .filter(|n| info.variables.iter().any(|v| v.unit == Some(*n)))
        .collect()
}

/// Writes the model description with the given GUID.
pub fn write(info: &ModelInfo, guid: &str) -> String {
    let mut x = Xml(Writer::new_with_indent(Vec::new(), b' ', 2));
    x.event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
    x.start(
        "fmiModelDescription",
        &[
            ("fmiVersion", "2.0".into()),
            ("modelName", info.model_name.into()),
            ("guid", guid.into()),
            ("description", info.description.into()),
            ("author", "pathfmu developers".into()),
            ("version", info.version.into()),
            ("license", "MIT OR Apache-2.0".into()),
            ("generationTool", "pathfmu".into()),
            ("variableNamingConvention", "flat".into()),
            ("numberOfEventIndicators", "0".into()),
        ],
    );
    let f = |b: bool| b.to_string();
    x.empty(
        "CoSimulation",
        &[
            ("modelIdentifier", info.model_identifier.into()),
            ("needsExecutionTool", f(false)),
            ("canHandleVariableCommunicationStepSize", f(true)),
            ("canInterpolateInputs", f(false)),
            ("maxOutputDerivativeOrder", "0".into()),
            ("canRunAsynchronuously", f(false)),
            ("canBeInstantiatedOnlyOncePerProcess", f(false)),
            ("canNotUseMemoryManagementFunctions", f(true)),
            ("canGetAndSetFMUstate", f(true)),
            ("canSerializeFMUstate", f(true)),
            ("providesDirectionalDerivative", f(false)),
        ],
    );
    let used = used_units(info);
    if !used.is_empty() {
        x.start("UnitDefinitions", &[]);
        for u in used {
            let b = units::lookup(u).expect("validated unit");
            let mut attrs = Vec::new();
            for (k, e) in [("kg", b.kg), ("m", b.m), ("s", b.s), ("rad", b.rad)] {
                if e != 0 {
                    attrs.push((k, e.to_string()));
                }
            }
            if attrs.is_empty() {
                x.empty("Unit", &[("name", u.into())]);
            } else {
                x.start("Unit", &[("name", u.into())]);
                x.empty("BaseUnit", &attrs);
                x.end("Unit");
            }
        }
        x.end("UnitDefinitions");
    }
    if !info.log_categories.is_empty() {
        x.start("LogCategories", &[]);
        for c in &info.log_categories {
            x.empty(
                "Category",
                &[
                    ("name", c.name.into()),
                    ("description", c.description.into()),
                ],
            );
        }
        x.end("LogCategories");
    }
    let d = info.default_experiment;
    x.empty(
        "DefaultExperiment",
        &[
            ("startTime", fmt_real(d.start_time)),
            ("stopTime", fmt_real(d.stop_time)),
            ("tolerance", fmt_real(d.tolerance)),
            ("stepSize", fmt_real(d.step_size)),
        ],
    );
    x.start("ModelVariables", &[]);
    for (i, v) in info.variables.iter().enumerate() {
        x.event(Event::Comment(quick_xml::events::BytesText::new(&format!(
            " index {} ",
            i + 1
        ))));
        let mut attrs = vec![
            ("name", v.name.clone()),
            ("valueReference", v.value_reference.to_string()),
            ("description", v.description.clone()),
            ("causality", causality(v.causality).into()),
            ("variability", variability(v.variability).into()),
        ];
        if let Some(ini) = v.initial {
            attrs.push(("initial", initial(ini).into()));
        }
        x.start("ScalarVariable", &attrs);
        x.empty(type_element(v.scalar_type), &type_attrs(v));
        x.end("ScalarVariable");
    }
    x.end("ModelVariables");
    x.start("ModelStructure", &[]);
    for (tag, idx) in [
        ("Outputs", info.output_indices()),
        ("InitialUnknowns", info.initial_unknown_indices()),
    ] {
        if idx.is_empty() {
            continue;
        }
        x.start(tag, &[]);
        for i in idx {
            x.empty("Unknown", &[("index", i.to_string())]);
        }
        x.end(tag);
    }
    x.end("ModelStructure");
    x.end("fmiModelDescription");
    let mut s = String::from_utf8(x.0.into_inner()).expect("quick-xml writes UTF-8");
    s.push('\n');
    s
}

/// The model description with its interface GUID filled in.
pub fn model_description(info: &ModelInfo) -> String {
    write(info, &crate::guid::interface_guid(info))
}

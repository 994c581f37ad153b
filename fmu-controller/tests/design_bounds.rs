//! Controllers 1 and 2 with their LMI synthesis at every declared bound that changes the
//! synthesis problem (the design model or the synthesis options differ from the defaults'),
//! through the C ABI, one parameter at a time: a declared value is never refused as a
//! parameter; the synthesis may still be infeasible for it, which is reported as such (see
//! `docs/controller.md` §4, "Declared ranges and the LMI synthesis"). It prints one table row per
//! synthesis: the values set, the controller, and γ/γ* or the synthesis error.
//!
//! About 100 syntheses (≈ 2 min): not part of the suite. Run with
//! `cargo test -p fmu-controller --test design_bounds -- --ignored --nocapture`.

use control::ControllerKind;
use control::design::{self, DesignOptions};
use fmi2::model_description::{Causality, ScalarType, Variable};
use fmi2::testing::Fmu;
use fmi2::{Value, Values};
use fmu_controller::ControllerModel;
use fmu_controller::declaration::{CtrlVar, model_info};
use fmu_controller::model::setup_from;

type Ctrl = Fmu<ControllerModel>;

/// `name = bound` plus the partner of a pair moved to keep `m_min <= m_max`,
/// `Iz_min <= Iz_max`, `vx_min < vx_max` (as in `parameters.rs`).
fn step(var: &Variable, bound: f64) -> Vec<(String, f64)> {
    let info = model_info();
    let start = |n: &str| match info.by_name(n).unwrap().start {
        Some(fmi2::model_description::Start::Real(s)) => s,
        _ => unreachable!(),
    };
    let mut out = vec![(var.name.clone(), bound)];
    for (low, high) in [
        ("m_min", "m_max"),
        ("Iz_min", "Iz_max"),
        ("vx_min", "vx_max"),
    ] {
        if var.name == low && bound >= start(high) {
            out.push((high.into(), info.by_name(high).unwrap().max.unwrap()));
        }
        if var.name == high && bound <= start(low) {
            out.push((low.into(), info.by_name(low).unwrap().min.unwrap()));
        }
    }
    out
}

/// Whether the values change controller `kind`'s synthesis problem.
fn changes_synthesis(kind: ControllerKind, changes: &[(String, f64)]) -> bool {
    let info = model_info();
    let mut values = Values::from_start(&info);
    *values.get_mut(CtrlVar::Controller.vr()).unwrap() = Value::Integer(kind.index());
    for (n, x) in changes {
        let vr = info.by_name(n).unwrap().value_reference;
        *values.get_mut(vr).unwrap() = Value::Real(*x);
    }
    let p = setup_from(&values).unwrap().params;
    let d = setup_from(&Values::from_start(&info)).unwrap().params;
    let o = DesignOptions::default();
    design::design_model(&p, kind) != design::design_model(&d, kind)
        || design::synthesis_options(&p, &o) != design::synthesis_options(&d, &o)
}

#[test]
#[ignore = "about 100 LMI syntheses (≈ 2 min); run explicitly"]
fn lmi_synthesis_at_the_declared_bounds() {
    let mut rows = Vec::new();
    for var in model_info().variables {
        if var.causality != Causality::Parameter || var.scalar_type != ScalarType::Real {
            continue;
        }
        for bound in [var.min.unwrap(), var.max.unwrap()] {
            let changes = step(&var, bound);
            for kind in design::users(&var.name) {
                if !kind.needs_lmi_gains() || !changes_synthesis(kind, &changes) {
                    continue;
                }
                let c = Ctrl::with("bounds", false, None);
                assert_eq!(c.set_integer("controller", kind.index()), 0);
                for (n, x) in &changes {
                    assert_eq!(c.set_real(n.as_str(), *x), 0);
                }
                let status = c.try_init();
                let outcome = if status == 0 {
                    format!(
                        "gamma = {:.3} gamma*",
                        c.real("gamma") / c.real("gamma_star")
                    )
                } else {
                    let e = c.errors().join("; ");
                    assert!(
                        e.contains("LMI synthesis for controller"),
                        "{changes:?}, controller {}: not a synthesis failure: {e}",
                        kind.index()
                    );
                    e
                };
                let set: Vec<String> = changes.iter().map(|(n, x)| format!("{n} = {x}")).collect();
                rows.push(format!(
                    "| {} | {} | {} |",
                    set.join(", "),
                    kind.index(),
                    outcome
                ));
            }
        }
    }
    println!("| values | controller | outcome |\n|---|---|---|");
    for r in &rows {
        println!("{r}");
    }
    assert!(rows.len() > 30, "{} syntheses", rows.len());
}

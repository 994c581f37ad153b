//! Issue 3 check 3: coast-down 30 → 10 m/s, no torque, flat road.
//!
//! Analytic solution of m_eff v̇ = −(F_r + c v²) with F_r = f_roll m g, c = ½ρ CdA and
//! m_eff = m + 4 Iw/R² (rotating wheels):
//! t = m_eff/√(F_r c) · [atan(v₁√(c/F_r)) − atan(v₂√(c/F_r))]. Must agree within 1 %.

mod common;
use common::*;
use vehicle::{G, ModelKind, Plant, PlantInputs};

#[test]
fn coast_down_time_matches_analytic_solution() {
    let p = params(ModelKind::TwoTrack, 30.0);
    let mut plant = Plant::new(&p).unwrap();
    let u = PlantInputs::default();
    // Linear interpolation of the crossing of 10 m/s between two steps.
    let mut prev = (0.0, 30.0);
    let t_sim = loop {
        plant.step(&u, H).unwrap();
        let o = plant.outputs();
        if o.vx <= 10.0 {
            break prev.0 + (prev.1 - 10.0) / (prev.1 - o.vx) * (o.time - prev.0);
        }
        prev = (o.time, o.vx);
        assert!(o.time < 200.0);
    };
    let fr = p.f_roll * p.m * G;
    let c = 0.5 * p.rho_air * p.cd_a;
    let m_eff = p.m + 4.0 * p.iw / (p.r_wheel * p.r_wheel);
    let s = (c / fr).sqrt();
    let t_theory = m_eff / (fr * c).sqrt() * ((30.0 * s).atan() - (10.0 * s).atan());
    let rel = t_sim / t_theory - 1.0;
    println!(
        "coast-down 30 -> 10 m/s: simulated {t_sim:.3} s, analytic {t_theory:.3} s ({:+.3} %)",
        100.0 * rel
    );
    assert!(rel.abs() < 0.01);
}

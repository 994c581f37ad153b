//! Synthesis time of the FMU's default designs of controllers 1 and 2 (issue 4, Performance:
//! ≤ 20 ms, ≥ 10× faster than cvxpy + Clarabel on the same LMIs; compare with
//! `python scripts/lmi_cvxpy.py --bench`).
// `criterion_group!` generates an undocumented `pub fn`.
#![allow(missing_docs)]

use control::ControllerParams;
use control::design::{self, DesignOptions};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench_synthesis(c: &mut Criterion) {
    let opts = DesignOptions::default();
    for (name, controller) in [
        ("synthesize_default_vertex_exact", 1),
        ("synthesize_controller2_vertex_exact", 2),
    ] {
        let p = ControllerParams {
            controller,
            ..ControllerParams::default()
        };
        c.bench_function(name, |b| {
            b.iter(|| design::synthesis(std::hint::black_box(&p), &opts).expect("synthesis"))
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench_synthesis
}
criterion_main!(benches);

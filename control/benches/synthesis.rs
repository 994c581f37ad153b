//! Synthesis time of the FMU's default designs of controllers 1 and 2 (issue 4, Performance:
//! ≤ 20 ms, ≥ 10× faster than cvxpy + Clarabel on the same LMIs; compare with
//! `python scripts/lmi_cvxpy.py --bench`).
// `criterion_group!` generates an undocumented `pub fn`.
#![allow(missing_docs)]

use control::lmi::{DesignModel, SynthesisOptions, synthesize};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench_synthesis(c: &mut Criterion) {
    let model = DesignModel::default();
    let opts = SynthesisOptions::default();
    c.bench_function("synthesize_default_vertex_exact", |b| {
        b.iter(|| synthesize(std::hint::black_box(&model), &opts).expect("synthesis"))
    });
    let c2 = DesignModel::controller2();
    c.bench_function("synthesize_controller2_vertex_exact", |b| {
        b.iter(|| synthesize(std::hint::black_box(&c2), &opts).expect("synthesis"))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench_synthesis
}
criterion_main!(benches);

//! Cost of reading the shipped long mixed road (2.87 km, 24 geometries, 2+2 lanes) and sampling
//! a lane centre line from it at 0.25 m (what the controller would do at initialisation):
//! `cargo bench -p opendrive --bench sampling`.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use opendrive::{Limits, Road};
use std::hint::black_box;

fn mixed_road() -> String {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fmu-controller/resources/mixed_road.xodr");
    std::fs::read_to_string(file).expect("mixed road readable")
}

fn sampling(c: &mut Criterion) {
    let xml = mixed_road();
    let limits = Limits::default();
    c.bench_function("parse mixed road", |b| {
        b.iter(|| Road::parse(black_box(&xml), None).unwrap())
    });
    let road = Road::parse(&xml, None).unwrap();
    c.bench_function("reference line at 0.25 m", |b| {
        b.iter(|| road.reference_line(black_box(0.25), &limits).unwrap())
    });
    c.bench_function("lane -2 centre line at 0.25 m", |b| {
        b.iter(|| {
            road.lane_centre_line(Some(-2), black_box(0.25), &limits)
                .unwrap()
        })
    });
    c.bench_function("lane_centre_line (parse + default lane) at 0.25 m", |b| {
        b.iter(|| opendrive::lane_centre_line(black_box(&xml), None, None, 0.25).unwrap())
    });
}

criterion_group!(benches, sampling);
criterion_main!(benches);

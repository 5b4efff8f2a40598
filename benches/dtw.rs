//! Cyclic DTW with its path at growing sizes, fast (divide and conquer) against every shift,
//! plain and with the pipeline's default step penalty.

use contourmaps::dtw::{align_cyclic_brute_force, CyclicDtw};
use contourmaps::pipeline::DEFAULT_STEP_PENALTY;
use contourmaps::{curvature, io, resample};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::path::Path;

fn signal(class: &str, number: usize, points: usize) -> Vec<f64> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data/mpeg7")
        .join(class)
        .join(format!("{class}-{number:02}.csv"));
    let contour = io::read_polyline(&path).expect("mpeg7 outline");
    curvature(&resample(&contour, points), 0.01)
}

fn bench_dtw(c: &mut Criterion) {
    let mut group = c.benchmark_group("cyclic_dtw");
    group.sample_size(10);
    for points in [64, 128, 256, 512, 1024] {
        let a = signal("apple", 1, points);
        let b = signal("bat", 4, points);
        let mut dtw = CyclicDtw::new();
        group.bench_with_input(
            BenchmarkId::new("divide_and_conquer", points),
            &points,
            |bench, _| bench.iter(|| dtw.align(&a, &b)),
        );
        let mut penalized = CyclicDtw::new().with_step_penalty(DEFAULT_STEP_PENALTY);
        group.bench_with_input(
            BenchmarkId::new("divide_and_conquer_penalized", points),
            &points,
            |bench, _| bench.iter(|| penalized.align(&a, &b)),
        );
        if points <= 256 {
            group.bench_with_input(
                BenchmarkId::new("every_shift", points),
                &points,
                |bench, _| bench.iter(|| align_cyclic_brute_force(&a, &b)),
            );
        }
    }
    group.finish();
}

criterion_group!(benches, bench_dtw);
criterion_main!(benches);

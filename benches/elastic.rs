//! The elastic refinement of one DTW map pair (`contourmaps::refine_pair`, default band and
//! alternations) at growing sizes, beside the cyclic DTW that produces the maps it starts
//! from (the same pair, in the same run, so a loaded machine slows both alike); and the mean
//! over the 190 pairs of 20 varied MPEG-7 outlines at 256 points, refinement and DTW.

#[path = "../tests/common/mod.rs"]
mod common;

use contourmaps::dtw::CyclicDtw;
use contourmaps::{curvature, refine_pair, resample, ContourMap, ElasticOptions, Shape};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

/// The default step penalty of a run.
const DEFAULT_STEP_PENALTY: f64 = 2.0;

fn outline(class: &str, number: usize, points: usize) -> Shape {
    resample(&common::mpeg7(class, number), points)
}

fn dtw_maps(a: &Shape, b: &Shape) -> (ContourMap, ContourMap) {
    CyclicDtw::new()
        .with_step_penalty(DEFAULT_STEP_PENALTY)
        .align(&curvature(a, 0.01), &curvature(b, 0.01))
        .maps()
}

fn bench_refine(c: &mut Criterion) {
    let mut group = c.benchmark_group("elastic_refine");
    group.sample_size(10);
    let options = ElasticOptions::default();
    for points in [64, 128, 256, 512, 1024] {
        // Two outlines of one class, so the DTW maps are right and the band matters.
        let (a, b) = (outline("apple", 1, points), outline("apple", 2, points));
        let (forward, backward) = dtw_maps(&a, &b);
        group.bench_with_input(BenchmarkId::new("apple", points), &points, |bench, _| {
            bench.iter(|| refine_pair(&a.points, &b.points, &forward, &backward, false, &options))
        });
        let (a, b) = (outline("apple", 1, points), outline("bat", 4, points));
        let (forward, backward) = dtw_maps(&a, &b);
        group.bench_with_input(
            BenchmarkId::new("apple_bat", points),
            &points,
            |bench, _| {
                bench.iter(|| {
                    refine_pair(&a.points, &b.points, &forward, &backward, false, &options)
                })
            },
        );
        // The DTW the refinement starts from, on the same pair.
        let (sa, sb) = (curvature(&a, 0.01), curvature(&b, 0.01));
        let mut dtw = CyclicDtw::new().with_step_penalty(DEFAULT_STEP_PENALTY);
        group.bench_with_input(
            BenchmarkId::new("dtw_apple_bat", points),
            &points,
            |bench, _| bench.iter(|| dtw.align(&sa, &sb)),
        );
    }
    group.finish();
}

/// Every pair of the first 20 MPEG-7 outlines (classes round-robin) at 256 points: 190
/// refinements per iteration, so criterion's time divided by 190 is the mean per pair.
fn bench_refine_pairs(c: &mut Criterion) {
    let collection = common::mpeg7_subset(20);
    let shapes: Vec<Shape> = collection
        .shapes
        .iter()
        .map(|s| resample(&s.contour, 256))
        .collect();
    let signals: Vec<Vec<f64>> = shapes.iter().map(|s| curvature(s, 0.01)).collect();
    let mut pairs = Vec::new();
    for i in 0..shapes.len() {
        for j in i + 1..shapes.len() {
            let (forward, backward) = dtw_maps(&shapes[i], &shapes[j]);
            pairs.push((i, j, forward, backward));
        }
    }
    let options = ElasticOptions::default();
    let mut group = c.benchmark_group("elastic_refine_190_pairs");
    group.sample_size(10);
    group.throughput(Throughput::Elements(pairs.len() as u64));
    group.bench_function("256", |bench| {
        bench.iter(|| {
            for (i, j, forward, backward) in &pairs {
                let (a, b) = (&shapes[*i].points, &shapes[*j].points);
                refine_pair(a, b, forward, backward, false, &options);
            }
        })
    });
    let mut dtw = CyclicDtw::new().with_step_penalty(DEFAULT_STEP_PENALTY);
    group.bench_function("dtw_256", |bench| {
        bench.iter(|| {
            for (i, j, _, _) in &pairs {
                dtw.align(&signals[*i], &signals[*j]);
            }
        })
    });
    group.finish();
}

criterion_group!(benches, bench_refine, bench_refine_pairs);
criterion_main!(benches);

//! Annotate a few, get the rest: on collections whose every shape carries labels and
//! landmarks, keep them on k shapes only (k = 1, 3, 5; several seeded draws), carry them to the
//! other shapes through the final maps ([`contourmaps::propagate_labels`],
//! [`contourmaps::propagate_landmarks`]) and measure them against the hidden truth, beside the
//! mean error of one final map (docs/morphometrics.md).
//!
//! ```text
//! cargo run --release --example propagation -- [--draws 5] [--points 256] [--rows] COLLECTION...
//! ```
//!
//! Prints a markdown table of the means over the collections: the label error (the share of
//! points that get another part's label) and the landmark error (the arc-length distance from
//! the true landmark, a fraction of the perimeter) of the propagated annotations for each k,
//! and of all final maps (`all pairs`). With `--rows`, one row per collection as well.

#[path = "common/splitmix.rs"]
mod splitmix;

use contourmaps::{
    load_collection, propagate_labels, propagate_landmarks, run, AlignOptions, LoadOptions,
    NoProgress, RunOptions, RunResult,
};
use splitmix::Rng;
use std::collections::BTreeMap;
use std::path::PathBuf;

const KS: [usize; 3] = [1, 3, 5];

fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / values.len().max(1) as f64
}

/// The label and landmark error of annotations propagated from `sources` to every other shape.
fn propagated(result: &RunResult, sources: &[usize]) -> (f64, f64) {
    let n = result.shapes.len();
    let is_source = |s: usize| sources.contains(&s);
    let labels: Vec<Option<&[u32]>> = (0..n)
        .map(|s| {
            is_source(s)
                .then(|| result.shapes[s].truth.labels.as_deref())
                .flatten()
        })
        .collect();
    let empty = BTreeMap::new();
    let landmarks: Vec<&BTreeMap<String, u32>> = (0..n)
        .map(|s| {
            if is_source(s) {
                &result.shapes[s].truth.landmarks
            } else {
                &empty
            }
        })
        .collect();
    let sizes: Vec<usize> = result.shapes.iter().map(|s| s.shape.len()).collect();
    let map = |i: usize, j: usize| result.final_map(i, j);
    let mut label_errors = Vec::new();
    for t in propagate_labels(&labels, &sizes, &map).expect("final maps") {
        let truth = result.shapes[t.shape]
            .truth
            .labels
            .as_ref()
            .expect("labelled");
        let wrong = t.labels.iter().zip(truth).filter(|(a, b)| a != b).count();
        label_errors.push(wrong as f64 / truth.len() as f64);
    }
    let mut landmark_errors: BTreeMap<usize, Vec<f64>> = BTreeMap::new();
    for t in propagate_landmarks(&landmarks, &result.metrics, &map).expect("final maps") {
        if let Some(&truth) = result.shapes[t.shape].truth.landmarks.get(&t.name) {
            let d = result.metrics[t.shape].distance(t.point, truth);
            landmark_errors.entry(t.shape).or_default().push(d);
        }
    }
    // Per shape, the mean over its landmarks (as a map's landmark error is), then over shapes.
    let per_shape: Vec<f64> = landmark_errors.values().map(|e| mean(e)).collect();
    (mean(&label_errors), mean(&per_shape))
}

fn main() {
    let mut args = std::env::args().skip(1);
    let mut draws = 5;
    let mut points = 256;
    let mut rows = false;
    let mut collections: Vec<PathBuf> = Vec::new();
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--draws" => draws = args.next().and_then(|v| v.parse().ok()).expect("--draws N"),
            "--points" => {
                points = args
                    .next()
                    .and_then(|v| v.parse().ok())
                    .expect("--points N")
            }
            "--rows" => rows = true,
            _ => collections.push(PathBuf::from(arg)),
        }
    }
    if rows {
        println!("| collection | label error: all pairs, k = 1, 3, 5 | landmark error: all pairs, k = 1, 3, 5 |");
        println!("|---|---|---|");
    }
    // Per collection: [all pairs, k = 1, 3, 5] for labels and landmarks.
    let mut all: Vec<([f64; 4], [f64; 4])> = Vec::new();
    for (c, dir) in collections.iter().enumerate() {
        let collection = load_collection(dir, &LoadOptions::default()).expect("collection reads");
        let options = RunOptions::default().with_align(AlignOptions::default().with_points(points));
        let result = run(&collection, &options, &NoProgress).expect("run");
        let last = result.accuracy.last().expect("evaluated");
        let pick = |f: fn(&contourmaps::Accuracy) -> Option<f64>| {
            mean(&last.values().filter_map(f).collect::<Vec<_>>())
        };
        let mut labels = [pick(|a| a.label), 0.0, 0.0, 0.0];
        let mut landmarks = [pick(|a| a.landmark), 0.0, 0.0, 0.0];
        let n = result.shapes.len();
        for (slot, &k) in KS.iter().enumerate() {
            let mut l = Vec::new();
            let mut m = Vec::new();
            for d in 0..draws {
                let mut rng = Rng(1_000_003 * c as u64 + 1009 * k as u64 + d as u64);
                let mut order: Vec<usize> = (0..n).collect();
                rng.shuffle(&mut order);
                let (label, landmark) = propagated(&result, &order[..k.min(n - 1)]);
                l.push(label);
                m.push(landmark);
            }
            labels[slot + 1] = mean(&l);
            landmarks[slot + 1] = mean(&m);
        }
        if rows {
            let show = |v: &[f64; 4], digits: usize| {
                v.iter()
                    .map(|x| format!("{x:.digits$}"))
                    .collect::<Vec<_>>()
                    .join(" / ")
            };
            println!(
                "| {} | {} | {} |",
                dir.display(),
                show(&labels, 3),
                show(&landmarks, 4)
            );
        }
        all.push((labels, landmarks));
    }
    let average = |slot: usize, labels: bool| {
        mean(
            &all.iter()
                .map(|(l, m)| if labels { l[slot] } else { m[slot] })
                .collect::<Vec<_>>(),
        )
    };
    println!();
    println!(
        "Mean over {} collections, {draws} draws of the annotated shapes each:",
        all.len()
    );
    println!();
    println!("| annotated shapes | label error | landmark error |");
    println!("|---|---|---|");
    println!(
        "| all (one final map, all pairs) | {:.3} | {:.4} |",
        average(0, true),
        average(0, false)
    );
    for (slot, k) in KS.iter().enumerate() {
        println!(
            "| k = {k} | {:.3} | {:.4} |",
            average(slot + 1, true),
            average(slot + 1, false)
        );
    }
}

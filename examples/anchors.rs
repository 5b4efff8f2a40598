//! What anchors buy: every collection run three times, without anchors, with the first anchor
//! and with both, and the final maps' landmark error measured on the landmarks that are
//! anchors in none of the runs, so the gain shown is the gain on what was not given
//! (docs/morphometrics.md).
//!
//! ```text
//! cargo run --release --example anchors -- --anchors FIRST,SECOND [--points 256] [--features NAME] [--rows] COLLECTION...
//! ```
//!
//! Each COLLECTION is a folder whose shapes carry landmarks named FIRST and SECOND (and
//! others). Prints a markdown table: the mean over the collections of the DTW and the final
//! maps' landmark error on the other landmarks, the share of final maps whose error is 0.05
//! or more, and the final label error; with `--rows`, one row per collection as well.

use contourmaps::{
    evaluate, load_collection, run, AlignOptions, Features, LoadOptions, Metric, NoProgress,
    PairTable, RunOptions, RunResult, Truth,
};
use std::path::PathBuf;

/// One run's numbers on the landmarks outside `excluded`.
#[derive(Clone, Copy, Default)]
struct Numbers {
    dtw: f64,
    last: f64,
    wrong: f64,
    label: f64,
}

fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / values.len().max(1) as f64
}

/// Mean landmark error of `maps` against the truth without `excluded`, and the share of maps at
/// 0.05 or more.
fn landmark_error(
    result: &RunResult,
    maps: &contourmaps::MapCollection,
    excluded: &[String],
) -> (f64, f64) {
    let truth: Vec<Truth> = result
        .shapes
        .iter()
        .map(|s| s.truth.without_landmarks(excluded))
        .collect();
    let metrics: Vec<Metric> = result.metrics.clone();
    let accuracy = evaluate(maps, &truth, &metrics);
    let errors: Vec<f64> = accuracy.values().filter_map(|a| a.landmark).collect();
    let wrong = errors.iter().filter(|&&e| e >= 0.05).count() as f64 / errors.len().max(1) as f64;
    (mean(&errors), wrong)
}

fn label_error(accuracy: &PairTable<contourmaps::Accuracy>) -> f64 {
    mean(
        &accuracy
            .values()
            .filter_map(|a| a.label)
            .collect::<Vec<_>>(),
    )
}

fn main() {
    let mut args = std::env::args().skip(1);
    let mut anchors: Vec<String> = Vec::new();
    let mut points = 256;
    let mut features = Features::Auto;
    let mut rows = false;
    let mut collections: Vec<PathBuf> = Vec::new();
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--anchors" => {
                anchors = args
                    .next()
                    .expect("--anchors FIRST,SECOND")
                    .split(',')
                    .map(str::to_string)
                    .collect()
            }
            "--points" => {
                points = args
                    .next()
                    .and_then(|v| v.parse().ok())
                    .expect("--points N")
            }
            "--features" => {
                features = match args.next().as_deref() {
                    Some("curvature") => Features::Curvature,
                    Some("multiscale") => Features::MultiScale,
                    Some("turning") => Features::Turning,
                    Some("auto") => Features::Auto,
                    other => panic!("--features curvature|multiscale|turning|auto, not {other:?}"),
                }
            }
            "--rows" => rows = true,
            _ => collections.push(PathBuf::from(arg)),
        }
    }
    assert!(anchors.len() == 2, "--anchors FIRST,SECOND");
    let configs: [Vec<String>; 3] = [vec![], vec![anchors[0].clone()], anchors.clone()];
    let mut all: Vec<[Numbers; 3]> = Vec::new();
    if rows {
        println!(
            "| collection | no anchor: DTW → final | {}: DTW → final | {}: DTW → final | maps ≥ 0.05 | label error |",
            configs[1].join(","),
            configs[2].join(",")
        );
        println!("|---|---|---|---|---|---|");
    }
    for dir in &collections {
        let collection = load_collection(dir, &LoadOptions::default()).expect("collection reads");
        let mut numbers = [Numbers::default(); 3];
        for (k, given) in configs.iter().enumerate() {
            let options = RunOptions::default().with_align(
                AlignOptions::default()
                    .with_points(points)
                    .with_features(features)
                    .with_anchors(given.clone()),
            );
            let result = run(&collection, &options, &NoProgress).expect("run");
            let (dtw, _) = landmark_error(&result, &result.initial, &anchors);
            let (last, wrong) = landmark_error(&result, result.final_maps(), &anchors);
            numbers[k] = Numbers {
                dtw,
                last,
                wrong,
                label: label_error(result.accuracy.last().expect("evaluated")),
            };
        }
        if rows {
            println!(
                "| {} | {:.4} → {:.4} | {:.4} → {:.4} | {:.4} → {:.4} | {:.0}% / {:.0}% / {:.0}% | {:.3} / {:.3} / {:.3} |",
                dir.display(),
                numbers[0].dtw,
                numbers[0].last,
                numbers[1].dtw,
                numbers[1].last,
                numbers[2].dtw,
                numbers[2].last,
                100.0 * numbers[0].wrong,
                100.0 * numbers[1].wrong,
                100.0 * numbers[2].wrong,
                numbers[0].label,
                numbers[1].label,
                numbers[2].label,
            );
        }
        all.push(numbers);
    }
    let average = |k: usize, pick: fn(&Numbers) -> f64| {
        mean(&all.iter().map(|n| pick(&n[k])).collect::<Vec<_>>())
    };
    println!();
    println!(
        "Mean over {} collections, landmark error on the landmarks other than {}:",
        all.len(),
        anchors.join(" and ")
    );
    println!();
    println!("| anchors | DTW maps | final maps | final maps ≥ 0.05 | final label error |");
    println!("|---|---|---|---|---|");
    for (k, given) in configs.iter().enumerate() {
        println!(
            "| {} | {:.4} | {:.4} | {:.1}% | {:.3} |",
            if given.is_empty() {
                "none".to_string()
            } else {
                given.join(", ")
            },
            average(k, |n| n.dtw),
            average(k, |n| n.last),
            100.0 * average(k, |n| n.wrong),
            average(k, |n| n.label),
        );
    }
}

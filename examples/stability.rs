//! How the outcome depends on the point count, under several rules for Algorithm 1's noise
//! tolerance (docs/quality.md, collections left worse than their input).
//!
//! ```text
//! cargo run --release --example stability -- [--points 64,128,256,512] [--rules NAME,...] [--out DIR] COLLECTION...
//! ```
//!
//! For each collection and point count the DTW maps are computed once (the defaults' front end,
//! `--features auto`), then Algorithm 1 runs on them under each rule; each rule is the
//! defaults with one change:
//!
//! - `before`: main's defaults before issue 23: `--features auto` decided by the warp
//!   residual alone ([`contourmaps::front_end::choose`]; the DTW maps are computed again for
//!   its choice where it differs) and the tolerance in points alone;
//! - `points`: the tolerance in points alone (3 points, `--noise-resolution 0`: the defaults);
//! - `floor_F`: at least the fraction F of the perimeter (`--noise-resolution F`), e.g.
//!   `floor_0.02`;
//! - `floor_256`: at least 3/256 of the perimeter (3 points at 256; acts only above 256);
//! - `perimeter_F`: the fraction F of the perimeter at every point count
//!   (`--noise-tolerance 0 --noise-resolution F`); `perimeter_256` is F = 3/256;
//!
//! Writes `stability.csv` (one row per collection, point count and rule) into DIR (default
//! `stability/`) and prints, per rule and point count, the mean landmark error of the DTW and
//! final maps over the collections and how many collections end worse than their DTW maps
//! (final mean above 1.02 × the DTW maps' mean + 0.0001, as `quality` counts them).

use contourmaps::front_end::choose;
use contourmaps::{
    load_collection, match_pairs, neighbor_pairs, prepare, run_on_maps, AlignOptions,
    ImproveOptions, LoadOptions, NoProgress, RunOptions, RunResult,
};
use std::fmt::Write as _;
use std::path::PathBuf;

/// The rule's Algorithm 1 options.
fn rule(name: &str) -> ImproveOptions {
    let defaults = ImproveOptions::default();
    let fraction = |text: &str| -> f64 {
        text.parse()
            .ok()
            .filter(|f: &f64| f.is_finite() && *f >= 0.0)
            .unwrap_or_else(|| panic!("rule {name:?}: {text:?} is not a fraction"))
    };
    match name {
        "points" | "before" => defaults.with_noise_resolution(0.0),
        "floor_256" => defaults.with_noise_resolution(3.0 / 256.0),
        "perimeter_256" => defaults
            .with_noise_tolerance(0.0)
            .with_noise_resolution(3.0 / 256.0),
        other => {
            if let Some(f) = other.strip_prefix("floor_") {
                defaults.with_noise_resolution(fraction(f))
            } else if let Some(f) = other.strip_prefix("perimeter_") {
                defaults
                    .with_noise_tolerance(0.0)
                    .with_noise_resolution(fraction(f))
            } else {
                panic!("unknown rule {other:?}: before, points, floor_F, floor_256, perimeter_F, perimeter_256")
            }
        }
    }
}

fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / values.len().max(1) as f64
}

/// Mean landmark error (label error without landmarks) of the DTW and the final maps.
fn errors(result: &RunResult) -> (f64, f64, bool) {
    let landmarks = result.accuracy[0].values().any(|a| a.landmark.is_some());
    let pick = |k: usize| -> Vec<f64> {
        result.accuracy[k]
            .values()
            .filter_map(|a| if landmarks { a.landmark } else { a.label })
            .collect()
    };
    let last = result.accuracy.len() - 1;
    (mean(&pick(0)), mean(&pick(last)), landmarks)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut points = vec![64, 128, 256, 512];
    let mut rules: Vec<String> = ["before", "points", "floor_256", "floor_0.02"]
        .map(String::from)
        .to_vec();
    let mut out = PathBuf::from("stability");
    let mut folders = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--points" => {
                points = it
                    .next()
                    .expect("--points N,N")
                    .split(',')
                    .map(|v| v.parse().expect("--points N,N"))
                    .collect()
            }
            "--rules" => {
                rules = it
                    .next()
                    .expect("--rules NAME,NAME")
                    .split(',')
                    .map(String::from)
                    .collect()
            }
            "--out" => out = PathBuf::from(it.next().expect("--out DIR")),
            _ => folders.push(PathBuf::from(a)),
        }
    }
    assert!(
        !folders.is_empty(),
        "usage: stability [--points N,...] [--rules NAME,...] [--out DIR] COLLECTION..."
    );
    for name in &rules {
        rule(name);
    }
    std::fs::create_dir_all(&out).expect("output folder");
    let mut table = String::from(
        "collection,points,rule,front_end,landmarks,error_initial,error_final,rounds,\
         maps_changed,shapes_flagged\n",
    );
    // (rule, points) → per collection (initial, final).
    let mut summary: Vec<Vec<Vec<(f64, f64)>>> = vec![vec![Vec::new(); points.len()]; rules.len()];
    for folder in &folders {
        let name = folder
            .components()
            .rev()
            .take(2)
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
            .collect::<Vec<_>>()
            .join("/");
        let collection = load_collection(folder, &LoadOptions::default())
            .unwrap_or_else(|e| panic!("{}: {}", folder.display(), e.full_message()));
        for (p, &n_points) in points.iter().enumerate() {
            let align = AlignOptions::default().with_points(n_points);
            let mut prepared = prepare(&collection, &align);
            let pairs = neighbor_pairs(&prepared.shapes, None);
            let matching = match_pairs(&mut prepared.shapes, &pairs, &align, &NoProgress)
                .unwrap_or_else(|e| panic!("{name}: {}", e.full_message()));
            // Main's choice of front end, and its DTW maps where it differs.
            let main_choice = if matching.front_end.candidates.is_empty() {
                matching.front_end.features
            } else {
                choose(&matching.front_end.candidates)
            };
            let main_matching = (main_choice != matching.front_end.features).then(|| {
                let align = align.clone().with_features(main_choice);
                let mut prepared = prepare(&collection, &align);
                let matching = match_pairs(&mut prepared.shapes, &pairs, &align, &NoProgress)
                    .unwrap_or_else(|e| panic!("{name}: {}", e.full_message()));
                (prepared, matching)
            });
            for (r, rule_name) in rules.iter().enumerate() {
                let options = RunOptions::default()
                    .with_align(align.clone())
                    .with_improve(rule(rule_name));
                let (prepared, matching) = match &main_matching {
                    Some((p, m)) if rule_name == "before" => (p, m),
                    _ => (&prepared, &matching),
                };
                let front_end = matching.front_end.features.name();
                let result = run_on_maps(
                    prepared.clone(),
                    matching.maps.clone(),
                    Some(matching.costs.clone()),
                    &options,
                    &NoProgress,
                )
                .unwrap_or_else(|e| panic!("{name}: {}", e.full_message()));
                let (initial, last, landmarks) = errors(&result);
                let changed: usize = result
                    .improvement
                    .iterations
                    .iter()
                    .map(|i| i.maps_changed)
                    .sum();
                let _ = writeln!(
                    table,
                    "{name},{n_points},{rule_name},{},{landmarks},{initial},{last},{},{changed},{}",
                    front_end,
                    result.improvement.iterations.len(),
                    result.trust.flagged_count(),
                );
                summary[r][p].push((initial, last));
            }
        }
        eprintln!("{name} done");
    }
    println!("| rule | points | DTW → final (mean over collections) | collections worse than their DTW maps |");
    println!("|---|---|---|---|");
    for (r, rule_name) in rules.iter().enumerate() {
        for (p, &n_points) in points.iter().enumerate() {
            let rows = &summary[r][p];
            let worse = rows.iter().filter(|(a, b)| *b > 1.02 * a + 1e-4).count();
            println!(
                "| {rule_name} | {n_points} | {:.4} → {:.4} | {worse} of {} |",
                mean(&rows.iter().map(|r| r.0).collect::<Vec<_>>()),
                mean(&rows.iter().map(|r| r.1).collect::<Vec<_>>()),
                rows.len()
            );
        }
    }
    std::fs::write(out.join("stability.csv"), table).expect("write stability.csv");
    eprintln!("wrote stability.csv in {}", out.display());
}

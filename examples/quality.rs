//! Measures how right the maps are, not only how consistent: every configuration of the
//! front end and the optimizer on collections with ground truth, and, for the paper's own
//! configuration, where its errors are and what the LP does with them (docs/quality.md).
//!
//! ```text
//! cargo run --release --example quality -- [--points 256] [--out DIR] [--only NAME,...] [--trust-grid] [--dump FILE] COLLECTION...
//! ```
//!
//! `--only` runs only the named configurations (as the tables spell them). `--trust-grid` also
//! scores the flags of `shapes.csv` under a grid of [`TrustOptions`] on the defaults' runs.
//! `--dump FILE` writes the defaults' evidence per final map (its errors, its pair's second
//! solution, its disagreement, how far the optimization moved it, its DTW cost) and, on
//! `#shape` lines, each shape's trust, for analysing the flags outside.
//!
//! The flags are scored against the truth: recall is the share of wrong final maps that touch
//! a flagged shape, precision the share of flagged shapes that have wrong maps (at least a
//! quarter of their final maps, from and to them, wrong).
//!
//! Each COLLECTION is a folder with labels and/or landmarks (`data/airplanes`, `data/morph`,
//! or the warped MPEG-7 sets of `examples/make_warped.rs`). Prints two markdown tables and
//! writes `quality.csv`, `analysis.csv` and `quality_cumulative.png` into DIR (default
//! `quality/`).
//!
//! A map counts as wrong when its landmark error is 0.05 or more (its label error 0.1 or more
//! without landmarks), an edge {i, j} as wrong when either of its maps is.

use contourmaps::consistency::consensus::disagreements;
use contourmaps::front_end::choose;
use contourmaps::render::{category, cumulative, LineChart, Series};
use contourmaps::{
    load_collection, run, Accuracy, AlignOptions, ElasticOptions, Features, ImproveOptions,
    LoadOptions, Method, NoProgress, Refine, RunOptions, RunResult, ShapeTrust, TrustOptions,
    OVERTURNED,
};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;

/// A configuration: its name and its options at `points` points.
fn configurations(points: usize) -> Vec<(&'static str, RunOptions)> {
    let align = |features: Features, step_penalty: f64| {
        AlignOptions::default()
            .with_points(points)
            .with_features(features)
            .with_step_penalty(step_penalty)
    };
    let with = |align: AlignOptions, improve: ImproveOptions| {
        RunOptions::default()
            .with_align(align)
            .with_improve(improve)
    };
    let plain = ImproveOptions::default();
    // The paper's DTW and Algorithm 1: no step penalty, every map rerouted.
    let paper = plain
        .clone()
        .with_noise_tolerance(0.0)
        .with_noise_resolution(0.0);
    // The tolerance in points alone (the defaults: ImproveOptions::noise_resolution is off).
    let points_only = plain.clone().with_noise_resolution(0.0);
    let floor = points_only.clone().with_noise_floor(Some(0.25));
    let curvature = |penalty| align(Features::Curvature, penalty);
    vec![
        ("paper", with(curvature(0.0), paper.clone())),
        (
            "paper + noise floor",
            with(
                curvature(0.0),
                floor
                    .clone()
                    .with_noise_tolerance(0.0)
                    .with_noise_resolution(0.0),
            ),
        ),
        ("step penalty 2", with(curvature(2.0), plain.clone())),
        (
            "step penalty 2 + consensus",
            with(
                curvature(2.0),
                plain.clone().with_method(Method::LpConsensus),
            ),
        ),
        ("step penalty 2 + noise floor", with(curvature(2.0), floor)),
        (
            "multiscale + step penalty 2",
            with(align(Features::MultiScale, 2.0), plain.clone()),
        ),
        (
            "turning + step penalty 2",
            with(align(Features::Turning, 2.0), plain.clone()),
        ),
        (
            "auto with tolerance in points",
            with(align(Features::Auto, 2.0), points_only.clone()),
        ),
        (
            "auto + step penalty 2",
            with(align(Features::Auto, 2.0), plain.clone()),
        ),
        (
            "auto + step penalty 2 + elastic",
            with(
                align(Features::Auto, 2.0).with_refine(Refine::Elastic),
                plain.clone(),
            ),
        ),
        (
            "auto + step penalty 2 + elastic without warp check",
            with(
                align(Features::Auto, 2.0)
                    .with_refine(Refine::Elastic)
                    .with_elastic(ElasticOptions::default().with_warp_check(false)),
                plain.clone(),
            ),
        ),
        (
            "auto + step penalty 2 + elastic field",
            with(
                align(Features::Auto, 2.0)
                    .with_refine(Refine::Elastic)
                    .with_elastic(ElasticOptions::default().with_rotation_field()),
                plain,
            ),
        ),
        // Main's defaults before issue 23: auto decided by the warp residual alone
        // (front_end::choose), the tolerance in points alone. Run after the defaults, whose
        // DTW maps it reuses when it picks the same front end.
        ("before", with(align(Features::Auto, 2.0), points_only)),
    ]
}

/// The error a map is judged by: landmark error when the collection has landmarks, else label.
fn error(a: &Accuracy, landmarks: bool) -> Option<f64> {
    if landmarks {
        a.landmark
    } else {
        a.label
    }
}

#[path = "common/stats.rs"]
mod stats;
use stats::{mean, median};

/// P(score of a random wrong edge > score of a random right one): 1 is perfect blame, 0.5 none;
/// NaN when either kind is missing.
fn auc(wrong: &[f64], right: &[f64]) -> f64 {
    if wrong.is_empty() || right.is_empty() {
        return f64::NAN;
    }
    let mut total = 0.0;
    for &w in wrong {
        for &r in right {
            total += if w > r {
                1.0
            } else if w == r {
                0.5
            } else {
                0.0
            };
        }
    }
    total / (wrong.len() * right.len()) as f64
}

/// One collection under one configuration.
struct Row {
    errors_initial: Vec<f64>,
    errors_final: Vec<f64>,
    /// The final errors had every map touching a flagged shape that the optimization
    /// overturned kept its DTW map instead (a fallback measured, not adopted).
    errors_fallback: Vec<f64>,
    labels_initial: Vec<f64>,
    labels_final: Vec<f64>,
    consistency: (f64, f64),
    seconds: f64,
}

impl Row {
    fn of(result: &RunResult, landmarks: bool) -> Row {
        let pick = |k: usize, lm: bool| -> Vec<f64> {
            result.accuracy[k]
                .values()
                .filter_map(|a| error(a, lm))
                .collect()
        };
        let last = result.accuracy.len() - 1;
        let iterations = &result.improvement.iterations;
        let flagged = |i: usize| result.trust.shapes[i].flagged();
        let errors_fallback = result.accuracy[last]
            .iter()
            .filter_map(|((i, j), a)| {
                let overturned = result
                    .trust
                    .moved
                    .get(i, j)
                    .is_some_and(|&d| d >= OVERTURNED);
                let initial = result.accuracy[0].get(i, j);
                match initial {
                    Some(b) if overturned && (flagged(i) || flagged(j)) => error(b, landmarks),
                    _ => error(a, landmarks),
                }
            })
            .collect();
        Row {
            errors_initial: pick(0, landmarks),
            errors_final: pick(last, landmarks),
            errors_fallback,
            labels_initial: pick(0, false),
            labels_final: pick(last, false),
            consistency: (
                iterations[0].consistency,
                iterations.last().expect("one iteration").consistency,
            ),
            seconds: result.timings.dtw + result.timings.optimize,
        }
    }
}

/// Where the paper's configuration goes wrong on one collection.
struct Analysis {
    wrong_maps: f64,
    /// AUC of each DTW map's disagreement with its two-step routes (`confidence.csv`) for
    /// telling wrong maps from right ones.
    confidence_auc: f64,
    triangles: [(usize, f64); 4],
    blame_auc: f64,
    reroutes: (usize, usize, usize),
}

fn analyse(result: &RunResult, landmarks: bool) -> Analysis {
    let n = result.shapes.len();
    let threshold = if landmarks { 0.05 } else { 0.1 };
    let wrong_map = |k: usize, i: usize, j: usize| {
        result.accuracy[k]
            .get(i, j)
            .and_then(|a| error(a, landmarks))
            .is_some_and(|e| e >= threshold)
    };
    let wrong_edge = |i: usize, j: usize| wrong_map(0, i, j) || wrong_map(0, j, i);
    let maps = n * (n - 1);
    let wrong = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .filter(|&(i, j)| i != j && wrong_map(0, i, j))
        .count();
    let confidence = disagreements(&result.initial, &result.metrics);
    let (mut flagged_wrong, mut flagged_right) = (Vec::new(), Vec::new());
    for i in 0..n {
        for j in (0..n).filter(|&j| j != i) {
            let d = confidence[(i, j)];
            if wrong_map(0, i, j) {
                flagged_wrong.push(d);
            } else {
                flagged_right.push(d);
            }
        }
    }
    let first = &result.improvement.iterations[0];
    let mut by_wrong: [Vec<f64>; 4] = Default::default();
    for t in &first.triangles {
        let [i, j, k] = t.shapes;
        let count = [wrong_edge(i, j), wrong_edge(j, k), wrong_edge(i, k)]
            .iter()
            .filter(|&&w| w)
            .count();
        by_wrong[count].push(t.cost);
    }
    let (mut blame_wrong, mut blame_right) = (Vec::new(), Vec::new());
    for i in 0..n {
        for j in i + 1..n {
            let cost = first.lp.cost(i, j);
            if wrong_edge(i, j) {
                blame_wrong.push(cost);
            } else {
                blame_right.push(cost);
            }
        }
    }
    let mut reroutes = (0, 0, 0);
    if result.accuracy.len() > 1 {
        for i in 0..n {
            for j in 0..n {
                if i == j || first.paths.get(i, j).is_none_or(|p| p.len() <= 2) {
                    continue;
                }
                let at = |k: usize| {
                    result.accuracy[k]
                        .get(i, j)
                        .and_then(|a| error(a, landmarks))
                        .unwrap_or(0.0)
                };
                let (before, after) = (at(0), at(1));
                if after < before - 0.01 {
                    reroutes.0 += 1;
                } else if after > before + 0.01 {
                    reroutes.2 += 1;
                } else {
                    reroutes.1 += 1;
                }
            }
        }
    }
    Analysis {
        wrong_maps: wrong as f64 / maps as f64,
        confidence_auc: auc(&flagged_wrong, &flagged_right),
        triangles: std::array::from_fn(|k| (by_wrong[k].len(), median(&by_wrong[k]))),
        blame_auc: auc(&blame_wrong, &blame_right),
        reroutes,
    }
}

fn below(values: &[f64], limit: f64) -> f64 {
    values.iter().filter(|&&e| e < limit).count() as f64 / values.len().max(1) as f64
}

/// The part of the mean error that the wrong maps (error ≥ `limit`) contribute: their errors'
/// sum over the number of all maps.
fn wrong_part(values: &[f64], limit: f64) -> f64 {
    values
        .iter()
        .filter(|&&e| e >= limit)
        .fold(0.0, |sum, e| sum + e)
        / values.len().max(1) as f64
}

/// The mean error of the right maps (error < `limit`) alone.
fn right_mean(values: &[f64], limit: f64) -> f64 {
    mean(&right(values, limit))
}

/// The right maps' errors (error < `limit`).
fn right(values: &[f64], limit: f64) -> Vec<f64> {
    values.iter().copied().filter(|&e| e < limit).collect()
}

/// The median error of the right maps (error < `limit`) alone.
fn right_median(values: &[f64], limit: f64) -> f64 {
    median(&right(values, limit))
}

/// The flags against the truth on one collection: (wrong final maps, of them touching a
/// flagged shape, flagged shapes, of them with wrong maps). A shape has wrong maps when at
/// least a quarter of its final maps, from it and to it, are wrong.
fn flag_score(
    result: &RunResult,
    trust: &[ShapeTrust],
    landmarks: bool,
) -> (usize, usize, usize, usize) {
    let n = result.shapes.len();
    let threshold = if landmarks { 0.05 } else { 0.1 };
    let last = result.accuracy.last().expect("final maps evaluated");
    let wrong = |i: usize, j: usize| {
        last.get(i, j)
            .and_then(|a| error(a, landmarks))
            .is_some_and(|e| e >= threshold)
    };
    let flagged = |i: usize| trust[i].flagged();
    let (mut wrong_maps, mut covered) = (0, 0);
    let mut per_shape = vec![(0usize, 0usize); n];
    for i in 0..n {
        for j in (0..n).filter(|&j| j != i && last.get(i, j).is_some()) {
            let w = wrong(i, j);
            for k in [i, j] {
                per_shape[k].0 += w as usize;
                per_shape[k].1 += 1;
            }
            if w {
                wrong_maps += 1;
                covered += (flagged(i) || flagged(j)) as usize;
            }
        }
    }
    let marked = (0..n).filter(|&i| flagged(i)).count();
    let right = (0..n)
        .filter(|&i| flagged(i) && 4 * per_shape[i].0 >= per_shape[i].1.max(1))
        .count();
    (wrong_maps, covered, marked, right)
}

/// Recall and precision from summed [`flag_score`]s, "–" where undefined.
fn recall_precision(s: (usize, usize, usize, usize)) -> (String, String) {
    let ratio = |a: usize, b: usize| {
        if b == 0 {
            "–".to_string()
        } else {
            format!("{:.2}", a as f64 / b as f64)
        }
    };
    (ratio(s.1, s.0), ratio(s.3, s.2))
}

/// A flag score ([`flag_score`]).
type Score = (usize, usize, usize, usize);

fn add(a: Score, b: Score) -> Score {
    (a.0 + b.0, a.1 + b.1, a.2 + b.2, a.3 + b.3)
}

/// The trust options a `--trust-grid` run scores besides the defaults: the thresholds that
/// judge a run's evidence ([`contourmaps::Trust::judged`], no alignment again), at the default
/// coarse resolution and far distance.
fn trust_grid() -> Vec<TrustOptions> {
    let mut grid = Vec::new();
    for ratio in [1.35, 1.5, 1.75] {
        for coherence in [0.7, 0.8, 0.9] {
            for contested in [0.0, 0.1, 0.2, 0.3] {
                for unlike in [1.3, 1.5, 2.0] {
                    grid.push(
                        TrustOptions::default()
                            .with_second_solution(ratio)
                            .with_coherence(coherence)
                            .with_contested(contested)
                            .with_unlike(unlike),
                    );
                }
            }
        }
    }
    grid
}

/// The flags as they were before the contested share, the unlike flag and the k-fold turns:
/// every ambiguous shape flagged, one turn only.
fn earlier_trust() -> TrustOptions {
    TrustOptions::default()
        .with_contested(0.0)
        .with_unlike(f64::MAX)
        .with_symmetry_orders(1)
}

/// One row per final map of a run with its evidence: the pair's second solution, the final
/// map's disagreement with its two-step routes, how far the optimization moved it from the DTW
/// map (mean distance on the target), the DTW cost, and both maps' errors against the truth.
fn dump_maps(csv: &mut String, name: &str, result: &RunResult, landmarks: bool) {
    let (first, last) = (&result.accuracy[0], result.accuracy.last().expect("final"));
    for (i, t) in result.trust.shapes.iter().enumerate() {
        let _ = writeln!(
            csv,
            "#shape,{name},{i},{},{},{},{},{},{},{},{:?}",
            result.shapes[i].name,
            t.ambiguity,
            t.coherence,
            t.group,
            t.disagreement,
            t.overturned,
            t.cost_ratio,
            t.flags
        );
    }
    let finals = result.final_maps();
    for ((i, j), map) in finals.table().iter() {
        let Some(initial) = result.initial.get(i, j) else {
            continue;
        };
        let e = |t: &contourmaps::PairTable<Accuracy>| {
            t.get(i, j)
                .and_then(|a| error(a, landmarks))
                .unwrap_or(f64::NAN)
        };
        let points = map.len() as u32;
        let moved = (0..points)
            .map(|p| result.metrics[j].distance(map.apply(p), initial.apply(p)))
            .sum::<f64>()
            / points.max(1) as f64;
        let second = result.trust.pairs.get(i, j);
        let cost = result
            .alignment_costs
            .as_ref()
            .and_then(|c| c.get(i, j).copied())
            .unwrap_or(f64::NAN);
        let _ = writeln!(
            csv,
            "{name},{i},{j},{},{},{},{},{},{},{},{},{moved},{cost}",
            result.shapes[i].name,
            result.shapes[j].name,
            e(first),
            e(last),
            second.map_or(f64::NAN, |s| s.ratio),
            second.map_or(f64::NAN, |s| s.offset),
            second.map_or(f64::NAN, |s| s.excess),
            result
                .trust
                .disagreements
                .get(i, j)
                .copied()
                .unwrap_or(f64::NAN),
        );
    }
}

/// A shape with no flag.
fn unflagged() -> ShapeTrust {
    ShapeTrust {
        ambiguity: 0.0,
        coherence: 0.0,
        overturned: 0.0,
        cost_ratio: 1.0,
        group: 1,
        disagreement: 0.0,
        flags: Vec::new(),
        reason: String::new(),
    }
}

/// Main's defaults before issue 23 (configuration "before"): `--features auto` decided by the
/// warp residual alone ([`choose`]), and the noise tolerance in points alone. Reuses the
/// defaults' run where the choice is the same (the tolerance is: the defaults have no floor).
fn before(
    collection: &contourmaps::Collection,
    options: &RunOptions,
    defaults: Option<RunResult>,
) -> contourmaps::Result<RunResult> {
    if let Some(result) = defaults {
        let front_end = result.front_end.as_ref().expect("a run has a front end");
        let chosen = if front_end.candidates.is_empty() {
            front_end.features
        } else {
            choose(&front_end.candidates)
        };
        if chosen == front_end.features && options.improve == result.options.improve {
            return Ok(result);
        }
        let align = options.align.clone().with_features(chosen);
        return run(collection, &options.clone().with_align(align), &NoProgress);
    }
    run(collection, options, &NoProgress)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut points = 256;
    let mut out = PathBuf::from("quality");
    let mut folders = Vec::new();
    let mut only: Option<Vec<String>> = None;
    let mut grid = false;
    let mut dump: Option<PathBuf> = None;
    let mut dump_csv = String::from(
        "collection,i,j,name_i,name_j,error_initial,error_final,ratio,offset,excess,\
         disagreement,moved,cost\n",
    );
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--points" => points = it.next().and_then(|v| v.parse().ok()).expect("--points N"),
            "--out" => out = PathBuf::from(it.next().expect("--out DIR")),
            "--trust-grid" => grid = true,
            "--dump" => dump = Some(PathBuf::from(it.next().expect("--dump FILE"))),
            "--only" => {
                only = Some(
                    it.next()
                        .expect("--only NAME,NAME")
                        .split(',')
                        .map(str::to_string)
                        .collect::<Vec<_>>(),
                )
            }
            _ => folders.push(PathBuf::from(a)),
        }
    }
    assert!(
        !folders.is_empty(),
        "usage: quality [--points N] [--out DIR] [--only NAME,...] COLLECTION..."
    );
    std::fs::create_dir_all(&out).expect("output folder");
    let all = configurations(points);
    let names = all
        .iter()
        .map(|(name, _)| *name)
        .collect::<Vec<_>>()
        .join(", ");
    let configs: Vec<_> = all
        .into_iter()
        .filter(|(name, _)| only.as_ref().is_none_or(|o| o.iter().any(|n| n == name)))
        .collect();
    assert!(!configs.is_empty(), "--only names none of: {names}");
    let mut table = String::from(
        "collection,configuration,maps,landmarks,error_initial,error_final,below_0_05_initial,\
         below_0_05_final,wrong_part_initial,wrong_part_final,right_mean_initial,\
         right_mean_final,label_error_initial,label_error_final,consistency_initial,\
         consistency_final,seconds,front_end,error_median_initial,error_median_final,\
         right_median_initial,right_median_final,wrong_final_maps,wrong_maps_flagged,\
         shapes_flagged,flagged_with_wrong_maps,error_fallback\n",
    );
    let mut analysis_csv = String::from(
        "collection,wrong_maps,triangles_0_wrong,median_cost_0_wrong,triangles_1_wrong,\
         median_cost_1_wrong,triangles_2_wrong,median_cost_2_wrong,triangles_3_wrong,\
         median_cost_3_wrong,blame_auc,confidence_auc,reroutes_better,reroutes_same,\
         reroutes_worse\n",
    );
    let mut pooled: Vec<(Vec<f64>, Vec<f64>)> = vec![(Vec::new(), Vec::new()); configs.len()];
    let mut per_config: Vec<Vec<Row>> = (0..configs.len()).map(|_| Vec::new()).collect();
    let mut flags: Vec<(usize, usize, usize, usize)> = vec![(0, 0, 0, 0); configs.len()];
    let mut earlier_flags = flags.clone();
    // Per family (the collection's parent folder), the defaults' collections: their mean
    // errors (DTW, final, with the fallback), flag scores now and as earlier.
    type FamilyRow = (f64, f64, f64, Score, Score);
    let mut families: BTreeMap<String, Vec<FamilyRow>> = BTreeMap::new();
    let grid_options = if grid { trust_grid() } else { Vec::new() };
    let mut grid_scores = vec![(0, 0, 0, 0); grid_options.len()];
    println!("| collection | wrong DTW maps | C_γ median, triangles with 0 / 1 / 2 / 3 wrong edges | LP blame AUC | disagreement AUC | first reroutes better / same / worse |");
    println!("|---|---|---|---|---|---|");
    for folder in &folders {
        // The folder and its parent: warped sets of one class at two strengths share a name.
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
        let mut defaults_run: Option<RunResult> = None;
        for (c, (config, options)) in configs.iter().enumerate() {
            let result = if *config == "before" {
                before(&collection, options, defaults_run.take())
            } else {
                run(&collection, options, &NoProgress)
            }
            .unwrap_or_else(|e| panic!("{name}: {}", e.full_message()));
            if !result.has_truth() {
                eprintln!("{name}: no labels or landmarks, skipped");
                break;
            }
            let landmarks = result.accuracy[0].values().any(|a| a.landmark.is_some());
            let row = Row::of(&result, landmarks);
            if *config == "paper" {
                let a = analyse(&result, landmarks);
                let t = a.triangles;
                let shown = |v: f64, digits: usize| {
                    if v.is_nan() {
                        "–".to_string()
                    } else {
                        format!("{v:.digits$}")
                    }
                };
                println!(
                    "| {name} | {:.0}% | {} / {} / {} / {} ({} / {} / {} / {}) | {} | {} | {} / {} / {} |",
                    100.0 * a.wrong_maps,
                    shown(t[0].1, 4), shown(t[1].1, 4), shown(t[2].1, 4), shown(t[3].1, 4),
                    t[0].0, t[1].0, t[2].0, t[3].0,
                    shown(a.blame_auc, 2),
                    shown(a.confidence_auc, 2),
                    a.reroutes.0, a.reroutes.1, a.reroutes.2
                );
                let _ = writeln!(
                    analysis_csv,
                    "{name},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                    a.wrong_maps,
                    t[0].0,
                    t[0].1,
                    t[1].0,
                    t[1].1,
                    t[2].0,
                    t[2].1,
                    t[3].0,
                    t[3].1,
                    a.blame_auc,
                    a.confidence_auc,
                    a.reroutes.0,
                    a.reroutes.1,
                    a.reroutes.2
                );
            }
            // Main had no flags before issue 23: "before" scores none.
            let score = if *config == "before" {
                flag_score(&result, &vec![unflagged(); result.shapes.len()], landmarks)
            } else {
                flag_score(&result, &result.trust.shapes, landmarks)
            };
            flags[c] = add(flags[c], score);
            let earlier = result.trust.judged(&earlier_trust());
            let earlier = flag_score(&result, &earlier, landmarks);
            earlier_flags[c] = add(earlier_flags[c], earlier);
            if *config == "auto + step penalty 2" {
                let family = name.split('/').next().unwrap_or("").to_string();
                families.entry(family).or_default().push((
                    mean(&row.errors_initial),
                    mean(&row.errors_final),
                    mean(&row.errors_fallback),
                    score,
                    earlier,
                ));
            }
            if *config == "auto + step penalty 2" && dump.is_some() {
                dump_maps(&mut dump_csv, &name, &result, landmarks);
            }
            if *config == "auto + step penalty 2" {
                for (k, options) in grid_options.iter().enumerate() {
                    let trust = result.trust.judged(options);
                    grid_scores[k] = add(grid_scores[k], flag_score(&result, &trust, landmarks));
                }
            }
            let _ = writeln!(
                table,
                "{name},{config},{},{landmarks},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                row.errors_final.len(),
                mean(&row.errors_initial),
                mean(&row.errors_final),
                below(&row.errors_initial, 0.05),
                below(&row.errors_final, 0.05),
                wrong_part(&row.errors_initial, 0.05),
                wrong_part(&row.errors_final, 0.05),
                right_mean(&row.errors_initial, 0.05),
                right_mean(&row.errors_final, 0.05),
                mean(&row.labels_initial),
                mean(&row.labels_final),
                row.consistency.0,
                row.consistency.1,
                row.seconds,
                result.front_end.as_ref().map_or("", |f| f.features.name()),
                median(&row.errors_initial),
                median(&row.errors_final),
                right_median(&row.errors_initial, 0.05),
                right_median(&row.errors_final, 0.05),
                score.0,
                score.1,
                score.2,
                score.3,
                mean(&row.errors_fallback)
            );
            pooled[c].0.extend(&row.errors_initial);
            pooled[c].1.extend(&row.errors_final);
            per_config[c].push(row);
            if *config == "auto + step penalty 2" {
                defaults_run = Some(result);
            }
        }
    }
    println!();
    println!("| configuration | error, DTW maps → final (mean over collections) | part of it from maps ≥ 0.05 | mean error of maps < 0.05 | maps < 0.05 | label error | collections made worse | seconds | flags: recall, precision (shapes flagged) | earlier flags: recall, precision (shapes flagged) | flagged shapes' overturned maps kept: final error, collections made worse |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for ((((config, _), rows), score), earlier) in configs
        .iter()
        .zip(&per_config)
        .zip(&flags)
        .zip(&earlier_flags)
    {
        let (recall, precision) = recall_precision(*score);
        let (earlier_recall, earlier_precision) = recall_precision(*earlier);
        let m = |f: &dyn Fn(&Row) -> f64| mean(&rows.iter().map(f).collect::<Vec<_>>());
        let worse_with = |errors: &dyn Fn(&Row) -> &Vec<f64>| {
            rows.iter()
                .filter(|r| mean(errors(r)) > 1.02 * mean(&r.errors_initial) + 1e-4)
                .count()
        };
        let worse = worse_with(&|r| &r.errors_final);
        let worse_fallback = worse_with(&|r| &r.errors_fallback);
        println!(
            "| {config} | {:.4} → {:.4} | {:.4} → {:.4} | {:.4} → {:.4} | {:.1}% → {:.1}% | {:.3} → {:.3} | {worse} of {} | {:.2} | {recall}, {precision} ({}) | {earlier_recall}, {earlier_precision} ({}) | {:.4}, {worse_fallback} |",
            m(&|r| mean(&r.errors_initial)),
            m(&|r| mean(&r.errors_final)),
            m(&|r| wrong_part(&r.errors_initial, 0.05)),
            m(&|r| wrong_part(&r.errors_final, 0.05)),
            m(&|r| right_mean(&r.errors_initial, 0.05)),
            m(&|r| right_mean(&r.errors_final, 0.05)),
            100.0 * m(&|r| below(&r.errors_initial, 0.05)),
            100.0 * m(&|r| below(&r.errors_final, 0.05)),
            m(&|r| mean(&r.labels_initial)),
            m(&|r| mean(&r.labels_final)),
            rows.len(),
            m(&|r| r.seconds),
            score.2,
            earlier.2,
            m(&|r| mean(&r.errors_fallback)),
        );
    }
    println!();
    println!("Every map of the collections pooled (initial maps → final maps):");
    println!();
    println!("| configuration | maps | all maps, mean | all maps, median | maps < 0.05 | right maps (< 0.05), mean | right maps, median |");
    println!("|---|---|---|---|---|---|---|");
    for ((config, _), (initial, last)) in configs.iter().zip(&pooled) {
        println!(
            "| {config} | {} | {:.4} → {:.4} | {:.4} → {:.4} | {:.1}% → {:.1}% | {:.4} → {:.4} | {:.4} → {:.4} |",
            last.len(),
            mean(initial),
            mean(last),
            median(initial),
            median(last),
            100.0 * below(initial, 0.05),
            100.0 * below(last, 0.05),
            right_mean(initial, 0.05),
            right_mean(last, 0.05),
            right_median(initial, 0.05),
            right_median(last, 0.05),
        );
    }
    if !families.is_empty() {
        println!();
        println!("The defaults per family (the collections' parent folder):");
        println!();
        println!("| family | collections | DTW → final | ended worse | flags: recall, precision (shapes flagged) | earlier flags | overturned maps of flagged shapes kept: final, ended worse |");
        println!("|---|---|---|---|---|---|---|");
        for (family, rows) in &families {
            let m = |f: &dyn Fn(&FamilyRow) -> f64| mean(&rows.iter().map(f).collect::<Vec<_>>());
            let worse = |f: &dyn Fn(&FamilyRow) -> f64| {
                rows.iter().filter(|r| f(r) > 1.02 * r.0 + 1e-4).count()
            };
            let sum = |f: &dyn Fn(&FamilyRow) -> Score| rows.iter().map(f).fold((0, 0, 0, 0), add);
            let (now, before) = (sum(&|r| r.3), sum(&|r| r.4));
            let shown = |s: Score| {
                let (recall, precision) = recall_precision(s);
                format!("{recall} ({}/{}), {precision} ({}/{})", s.1, s.0, s.3, s.2)
            };
            println!(
                "| {family} | {} | {:.4} → {:.4} | {} | {} | {} | {:.4}, {} |",
                rows.len(),
                m(&|r| r.0),
                m(&|r| r.1),
                worse(&|r| r.1),
                shown(now),
                shown(before),
                m(&|r| r.2),
                worse(&|r| r.2),
            );
        }
    }
    if grid {
        println!();
        println!("| second solution | coherence | contested | unlike | recall | precision | shapes flagged |");
        println!("|---|---|---|---|---|---|---|");
        for (options, score) in grid_options.iter().zip(&grid_scores) {
            let (recall, precision) = recall_precision(*score);
            println!(
                "| {} | {} | {} | {} | {recall} | {precision} | {} |",
                options.second_solution,
                options.coherence,
                options.contested,
                options.unlike,
                score.2
            );
        }
    }
    // Curves are cut at the top of the axes (the chart does not clip), and the noise-floor
    // variants, which lie on top of their plain twins, are left out.
    let top = 0.2;
    let clip = |errors: &[f64]| -> Vec<(f64, f64)> {
        cumulative(errors)
            .into_iter()
            .map(|(x, y)| (x, y.min(top)))
            .collect()
    };
    let mut chart = LineChart::new(
        format!("maps of {} collections, by configuration", folders.len()),
        "fraction of maps",
        "landmark error",
    )
    .with_x_range(0.0, 1.0)
    .with_y_range(0.0, top);
    for (k, ((config, _), (initial, last))) in configs.iter().zip(&pooled).enumerate() {
        if config.contains("noise floor") {
            continue;
        }
        if k == 0 || k == 2 {
            chart = chart.with_series(
                Series::new(format!("{config}, DTW maps"), category(k), clip(initial)).dashed(),
            );
        }
        chart = chart.with_series(Series::new(*config, category(k), clip(last)));
    }
    if let Some(path) = &dump {
        std::fs::write(path, dump_csv).expect("write --dump file");
    }
    for (file, bytes) in [
        ("quality.csv", table.into_bytes()),
        ("analysis.csv", analysis_csv.into_bytes()),
        ("quality_cumulative.png", chart.to_image(1100, 600).to_png()),
    ] {
        std::fs::write(out.join(file), bytes).expect("write output");
    }
    eprintln!(
        "wrote quality.csv, analysis.csv, quality_cumulative.png in {}",
        out.display()
    );
}

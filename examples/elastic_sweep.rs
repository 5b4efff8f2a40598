//! Where and when to refine: the DTW maps of collections with truth against their elastic
//! refinement (`contourmaps::refine_pairs`) at several bands and numbers of alternations,
//! before and after Algorithm 1, and under rules that keep a refined map only where a
//! smooth warp of the plane explains it at least as well as the DTW map: the measurements
//! behind `--refine elastic` (docs/elastic.md, docs/experiments/elastic-*.md).
//!
//! ```text
//! cargo run --release --example elastic_sweep -- [--points 256] [--bands 0.1:2,...]
//!     [--variants NAME,...] [--csv FILE] COLLECTION...
//! ```
//!
//! The front end is the pipeline's default (`--features auto`, step penalty 2), Algorithm 1
//! the default one. The variants (all by default):
//!
//! - `dtw`: today's default, Algorithm 1 on the DTW maps;
//! - `before`: Algorithm 1 on the refined maps, every pair's kept (`warp_check` off);
//! - `before-pair`: on each pair's refined maps where their summed warp residual (both
//!   directions) is at most the DTW maps', else on the DTW maps (`--refine elastic`, with
//!   `ElasticOptions::warp_check`);
//! - `before-collection`: on the refined maps where the collection's mean warp residual is at
//!   most the DTW maps', else on the DTW maps;
//! - `paths`: Algorithm 1 on the DTW maps, then every final map recomposed along its path
//!   (`pairs.csv`'s `path`) from the refined maps instead of the DTW maps;
//! - `paths-pair`: the same from the `before-pair` maps;
//! - `after`: Algorithm 1 on the DTW maps, then every final map refined;
//! - `after-pair`: the same, each final pair's refinement kept by the pair rule.
//!
//! Each `--bands` entry `BAND:ALTERNATIONS` runs every refining variant with those settings
//! (default `0.1:2`). Prints, pooled over every map of the collections, the landmark error of
//! all maps and of the right ones (error < 0.05) before and after the optimization, the final
//! maps' consistency (mean 3-cycle cost) and the seconds the refinements took; `--csv` writes
//! one row per collection and variant, and `--pairs` one row per ordered pair and band with
//! the DTW and refined maps' landmark errors, warp residuals and costs.

use contourmaps::consistency::cycles::{mean_cost, triangle_costs};
use contourmaps::front_end::warp_residual;
use contourmaps::{
    evaluate, improve, load_collection, match_pairs, neighbor_pairs, prepare, refine_pairs,
    AlignOptions, ElasticOptions, ImproveOptions, LoadOptions, MapCollection, Metric, NoProgress,
    PairTable, Truth,
};
use nalgebra::Point2;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

const VARIANTS: [&str; 8] = [
    "dtw",
    "before",
    "before-pair",
    "before-collection",
    "paths",
    "paths-pair",
    "after",
    "after-pair",
];

#[path = "common/stats.rs"]
mod stats;
use stats::{mean, median};

fn right(x: &[f64]) -> Vec<f64> {
    x.iter().copied().filter(|&e| e < 0.05).collect()
}

/// Pooled errors of one variant.
#[derive(Default, Clone)]
struct Pool {
    initial: Vec<f64>,
    last: Vec<f64>,
    consistency: Vec<f64>,
    seconds: f64,
}

/// Each map of `refined` where its pair's summed warp residual is at most that of the same
/// pair in `plain`, else `plain`'s; and how many pairs kept the refinement.
fn keep_by_pair(
    points: &[&[Point2<f64>]],
    plain: &MapCollection,
    refined: &MapCollection,
) -> (MapCollection, usize, usize) {
    let mut out = plain.clone();
    let (mut kept, mut pairs) = (0, 0);
    for (i, j) in plain.pairs().filter(|&(i, j)| i < j) {
        let residual = |maps: &MapCollection| {
            warp_residual(points[i], points[j], maps.get(i, j).unwrap())
                + warp_residual(points[j], points[i], maps.get(j, i).unwrap())
        };
        pairs += 1;
        if residual(refined) <= residual(plain) {
            kept += 1;
            out.insert(i, j, refined.get(i, j).unwrap().clone())
                .unwrap();
            out.insert(j, i, refined.get(j, i).unwrap().clone())
                .unwrap();
        }
    }
    (out, kept, pairs)
}

/// The alternations column: the count, and the rotation field's σ and limit when it has one.
fn label((_, alternations, sigma, limit): (f64, usize, f64, f64)) -> String {
    if sigma > 0.0 {
        format!("{alternations} field {sigma} {:.0}", limit.to_degrees())
    } else {
        alternations.to_string()
    }
}

fn mean_residual(points: &[&[Point2<f64>]], maps: &MapCollection) -> f64 {
    contourmaps::front_end::mean_warp_residual(points, maps)
}

fn main() {
    let mut points = 256;
    let mut bands = vec![(0.1, 2, 0.0, 0.0)];
    let mut variants: Vec<String> = VARIANTS.iter().map(|v| v.to_string()).collect();
    let mut csv_path: Option<PathBuf> = None;
    let mut pairs_path: Option<PathBuf> = None;
    let mut folders = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--points" => {
                points = args
                    .next()
                    .and_then(|v| v.parse().ok())
                    .expect("--points N")
            }
            "--bands" => {
                bands = args
                    .next()
                    .expect("--bands BAND:ALTERNATIONS,...")
                    .split(',')
                    .map(|v| {
                        let parts: Vec<f64> = v
                            .split(':')
                            .map(|x| x.parse().expect("BAND:ALTERNATIONS[:SIGMA:DEGREES]"))
                            .collect();
                        let field = parts.get(2).copied().unwrap_or(0.0);
                        let limit = parts.get(3).copied().unwrap_or(0.0).to_radians();
                        (parts[0], parts[1] as usize, field, limit)
                    })
                    .collect()
            }
            "--variants" => {
                variants = args
                    .next()
                    .expect("--variants NAME,...")
                    .split(',')
                    .map(str::to_string)
                    .collect();
                for v in &variants {
                    assert!(VARIANTS.contains(&v.as_str()), "unknown variant {v}");
                }
            }
            "--csv" => csv_path = Some(PathBuf::from(args.next().expect("--csv FILE"))),
            "--pairs" => pairs_path = Some(PathBuf::from(args.next().expect("--pairs FILE"))),
            _ => folders.push(PathBuf::from(a)),
        }
    }
    assert!(
        !folders.is_empty(),
        "usage: elastic_sweep [--points N] [--bands B:A,...] [--variants V,...] COLLECTION..."
    );
    let options = AlignOptions::default().with_points(points);
    // (variant, band index) → pool; `dtw` has one entry.
    let labels: Vec<(String, Option<usize>)> = variants
        .iter()
        .flat_map(|v| {
            if v == "dtw" {
                vec![(v.clone(), None)]
            } else {
                (0..bands.len()).map(|b| (v.clone(), Some(b))).collect()
            }
        })
        .collect();
    let mut pools = vec![Pool::default(); labels.len()];
    let mut csv = String::from(
        "collection,variant,band,alternations,maps,error_initial,error_final,right_initial,\
         right_final,right_share_initial,right_share_final,consistency_final,pairs_kept\n",
    );
    let mut pairs_csv = String::from(
        "collection,source,target,band,alternations,error_dtw,error_refined,residual_dtw,\
         residual_refined,dtw_cost,elastic_cost\n",
    );
    let mut maps_total = 0;
    for folder in &folders {
        let collection = load_collection(folder, &LoadOptions::default())
            .unwrap_or_else(|e| panic!("{}: {e}", folder.display()));
        let mut prepared = prepare(&collection, &options);
        let pairs = neighbor_pairs(&prepared.shapes, None);
        let matching = match_pairs(&mut prepared.shapes, &pairs, &options, &NoProgress)
            .expect("the pairs align");
        let shapes = &prepared.shapes;
        let truth: Vec<Truth> = shapes.iter().map(|s| s.truth.clone()).collect();
        let metrics: Vec<Metric> = shapes
            .iter()
            .map(|s| Metric::Uniform { len: s.shape.len() })
            .collect();
        let outlines: Vec<&[Point2<f64>]> =
            shapes.iter().map(|s| s.shape.points.as_slice()).collect();
        let errors = |maps: &MapCollection| -> Vec<f64> {
            let accuracy: PairTable<_> = evaluate(maps, &truth, &metrics);
            accuracy.values().filter_map(|a| a.landmark).collect()
        };
        let consistency = |maps: &MapCollection| mean_cost(&triangle_costs(maps, &metrics));
        let optimize = |maps: &MapCollection| {
            improve(
                maps,
                &metrics,
                None,
                &ImproveOptions::default(),
                &NoProgress,
            )
            .expect("Algorithm 1 runs")
        };
        let dtw = &matching.maps;
        let base = optimize(dtw);
        maps_total += dtw.len();
        let name = folder.display().to_string();
        if pairs_path.is_some() {
            let before = evaluate(dtw, &truth, &metrics);
            for &(band, alternations, sigma, limit) in &bands {
                let elastic = ElasticOptions::default()
                    .with_band(band)
                    .with_alternations(alternations)
                    .with_field(sigma, limit);
                let refinement =
                    refine_pairs(&outlines, dtw, &elastic.with_warp_check(false), &NoProgress);
                let (refined, costs) = (refinement.maps, refinement.costs);
                let after = evaluate(&refined, &truth, &metrics);
                for (i, j) in dtw.pairs() {
                    let residual = |maps: &MapCollection| {
                        warp_residual(outlines[i], outlines[j], maps.get(i, j).unwrap())
                    };
                    let landmark = |a: &PairTable<contourmaps::Accuracy>| {
                        a.get(i, j).and_then(|a| a.landmark).unwrap_or(f64::NAN)
                    };
                    let _ = writeln!(
                        pairs_csv,
                        "{name},{},{},{band},{},{},{},{},{},{},{}",
                        shapes[i].name,
                        shapes[j].name,
                        label((band, alternations, sigma, limit)),
                        landmark(&before),
                        landmark(&after),
                        residual(dtw),
                        residual(&refined),
                        matching.costs[(i, j)],
                        costs[(i, j)],
                    );
                }
            }
        }
        for (k, (variant, band)) in labels.iter().enumerate() {
            let elastic = band.map(|b| {
                ElasticOptions::default()
                    .with_band(bands[b].0)
                    .with_alternations(bands[b].1)
                    .with_field(bands[b].2, bands[b].3)
            });
            let start = Instant::now();
            // Every refinement; `before-pair` alone through the library's own check.
            let refine = |maps: &MapCollection| {
                let every = elastic.clone().unwrap().with_warp_check(false);
                refine_pairs(&outlines, maps, &every, &NoProgress).maps
            };
            let mut kept = String::new();
            let (initial, last): (MapCollection, MapCollection) = match variant.as_str() {
                "dtw" => (dtw.clone(), base.maps.clone()),
                "before" => {
                    let r = refine(dtw);
                    let last = optimize(&r).maps;
                    (r, last)
                }
                "before-pair" => {
                    let checked = elastic.clone().unwrap().with_warp_check(true);
                    let refinement = refine_pairs(&outlines, dtw, &checked, &NoProgress);
                    kept = format!("{}/{}", refinement.refined_pairs(), dtw.len() / 2);
                    let last = optimize(&refinement.maps).maps;
                    (refinement.maps, last)
                }
                "before-collection" => {
                    let r = refine(dtw);
                    let r = if mean_residual(&outlines, &r) <= mean_residual(&outlines, dtw) {
                        kept = "all".into();
                        r
                    } else {
                        kept = "none".into();
                        dtw.clone()
                    };
                    let last = optimize(&r).maps;
                    (r, last)
                }
                "paths" | "paths-pair" => {
                    let r = refine(dtw);
                    let r = if variant == "paths" {
                        r
                    } else {
                        let (r, k, p) = keep_by_pair(&outlines, dtw, &r);
                        kept = format!("{k}/{p}");
                        r
                    };
                    let paths = base.expanded_paths();
                    let mut last = base.maps.clone();
                    for ((i, j), path) in paths.iter() {
                        last.insert(i, j, r.compose_path(path).expect("paths compose"))
                            .unwrap();
                    }
                    (r, last)
                }
                "after" => (dtw.clone(), refine(&base.maps)),
                "after-pair" => {
                    let (last, k, p) = keep_by_pair(&outlines, &base.maps, &refine(&base.maps));
                    kept = format!("{k}/{p}");
                    (dtw.clone(), last)
                }
                other => unreachable!("{other}"),
            };
            pools[k].seconds += start.elapsed().as_secs_f64();
            let (e0, e1) = (errors(&initial), errors(&last));
            let c = consistency(&last);
            let (b, a) = band.map_or((String::new(), String::new()), |b| {
                (bands[b].0.to_string(), label(bands[b]))
            });
            let share = |x: &[f64]| right(x).len() as f64 / x.len().max(1) as f64;
            let _ = writeln!(
                csv,
                "{name},{variant},{b},{a},{},{},{},{},{},{},{},{c},{kept}",
                e1.len(),
                mean(&e0),
                mean(&e1),
                mean(&right(&e0)),
                mean(&right(&e1)),
                share(&e0),
                share(&e1),
            );
            pools[k].initial.extend(e0);
            pools[k].last.extend(e1);
            pools[k].consistency.push(c);
        }
        eprintln!("{name} done");
    }
    println!(
        "{} collections, {maps_total} maps, {points} points",
        folders.len()
    );
    println!();
    println!("| variant | all maps, mean | right maps, share | right maps, mean | right maps, median | C_γ final (collection mean) | seconds |");
    println!("|---|---|---|---|---|---|---|");
    for ((variant, band), pool) in labels.iter().zip(&pools) {
        let label = match band {
            Some(b) if bands.len() > 1 => {
                let (band, alternations, sigma, limit) = bands[*b];
                if sigma > 0.0 {
                    format!(
                        "{variant} ({band}:{alternations}, field {sigma} ±{:.0}°)",
                        limit.to_degrees()
                    )
                } else {
                    format!("{variant} ({band}:{alternations})")
                }
            }
            _ => variant.clone(),
        };
        let (r0, r1) = (right(&pool.initial), right(&pool.last));
        println!(
            "| {label} | {:.4} → {:.4} | {:.1}% → {:.1}% | {:.4} → {:.4} | {:.4} → {:.4} | {:.4} | {:.1} |",
            mean(&pool.initial),
            mean(&pool.last),
            100.0 * r0.len() as f64 / pool.initial.len().max(1) as f64,
            100.0 * r1.len() as f64 / pool.last.len().max(1) as f64,
            mean(&r0),
            mean(&r1),
            median(&r0),
            median(&r1),
            mean(&pool.consistency),
            pool.seconds,
        );
    }
    if let Some(path) = pairs_path {
        std::fs::write(&path, pairs_csv).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
    if let Some(path) = csv_path {
        std::fs::write(&path, csv).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
}

//! Times the whole pipeline on growing collections and prints seconds per stage and peak
//! memory as a table.
//!
//! ```text
//! cargo run --release --example scale -- [--points 256] [--sizes 20,50,100] [--max-iter 10]
//!     [--neighbors 20] [--dense-up-to 100] [--noise-tolerance 3] [--export-lp DIR]
//! cargo run --release --features highs --example scale -- --lp-solver highs --sizes 100
//! cargo run --release --example scale -- --warped 10400 [--out DIR] [--neighbors 20]
//!     [--no-repeat]
//! ```
//!
//! `--sizes`: subsets of the MPEG-7 outlines of the repository (`data/mpeg7`), taken
//! round-robin over the classes (first shape of every class, then the second, …), so every
//! subset mixes classes as a real collection would. Sizes above `--dense-up-to` match each
//! shape with its `--neighbors` nearest only (a sparse map graph); the others match every pair.
//!
//! `--warped N` (one or more sizes, comma-separated): a collection of N outlines made in
//! memory from the 1,300 MPEG-7 outlines, each used up to ⌈N / 1300⌉ times: copy c of an
//! outline is bent by one smooth Gaussian bump of the plane (redrawn until the outline stays
//! simple), turned by a random angle, scaled by 2^u for u uniform in [−1, 1] and re-started at
//! a random vertex, all from a fixed seed (`examples/common/warp.rs`, as `make_warped`), so
//! 10,400 is every outline eight times. Always a `--neighbors` graph. Besides the run's
//! stages (the neighbour graph, DTW, Algorithm 1, order.csv, evaluation, writing every file
//! into `--out DIR`, default a temporary folder that is removed), it times one round of
//! Algorithm 1 on the DTW maps stage by stage (cycle costs, the LP, the reroute searches, the
//! compositions, usage.csv's counts) and measures the LP's sparse normal matrix and its
//! Cholesky factor ([`normal_fill`]). `--no-repeat` leaves out the two parts of that round
//! that repeat the run's own work at length, the LP solve and usage.csv's counts (their
//! columns say `–`). Run one size per process: peak memory (VmHWM) is the process's.
//!
//! `--export-lp DIR` also writes every round's LP as `DIR/nN-round-K.mps` (free MPS), solves
//! each once more, timed on its own, and writes the optima and those seconds to
//! `DIR/nN-objectives.csv`: to solve with another LP solver and compare, e.g.
//! `highs --model_file DIR/n100-round-0.mps --solver ipm`.

use contourmaps::consistency::cycles::triangle_costs;
use contourmaps::consistency::lp::{normal_fill, solve_problem2, write_mps, LpOptions, LpSolver};
use contourmaps::consistency::{point_spacing, ImproveOptions, Iteration, PathTrees};
use contourmaps::{
    load_collection, match_pairs, neighbor_pairs, prepare, run, run_on_maps, write_run,
    AlignOptions, Collection, Contour, InputShape, LoadOptions, NoProgress, PairTable, RunOptions,
    RunResult, Staging,
};
use rayon::prelude::*;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[path = "common/splitmix.rs"]
mod splitmix;
#[path = "common/warp.rs"]
mod warp;
use splitmix::Rng;

/// Peak resident memory of this process so far, in MiB (Linux; 0 elsewhere).
fn peak_memory_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        })
        .map_or(0.0, |kib| kib / 1024.0)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let flag = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1).cloned())
    };
    let points: usize = flag("--points").map_or(256, |v| v.parse().expect("--points N"));
    let max_iter: usize = flag("--max-iter").map_or(10, |v| v.parse().expect("--max-iter K"));
    let sizes: Vec<usize> = flag("--sizes")
        .unwrap_or_else(|| "20,50,100".into())
        .split(',')
        .map(|s| s.parse().expect("--sizes a,b,c"))
        .collect();
    let solver = match flag("--lp-solver").as_deref() {
        None => LpSolver::default(),
        Some("native") => LpSolver::Native,
        Some("clarabel") => LpSolver::Clarabel,
        Some("microlp") => LpSolver::Microlp,
        #[cfg(feature = "highs")]
        Some("highs") => LpSolver::Highs,
        Some(other) => panic!("--lp-solver {other}: not in this build"),
    };
    let noise: f64 =
        flag("--noise-tolerance").map_or(3.0, |v| v.parse().expect("--noise-tolerance P"));
    let neighbors: usize = flag("--neighbors").map_or(20, |v| v.parse().expect("--neighbors K"));
    let dense_up_to: usize =
        flag("--dense-up-to").map_or(100, |v| v.parse().expect("--dense-up-to N"));
    let export = flag("--export-lp").map(PathBuf::from);
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/mpeg7");
    let all = load_collection(&root, &LoadOptions::default().with_recursive(true))
        .unwrap_or_else(|e| panic!("{}", e.full_message()));
    if let Some(warped) = flag("--warped") {
        let out = flag("--out").map(PathBuf::from);
        let options = |_: usize| {
            RunOptions::default()
                .with_align(AlignOptions::default().with_points(points))
                .with_neighbors(Some(neighbors))
                .with_improve(
                    ImproveOptions::default()
                        .with_max_iterations(max_iter)
                        .with_noise_tolerance(noise)
                        .with_lp(LpOptions::default().with_solver(solver)),
                )
        };
        let repeat = !args.iter().any(|a| a == "--no-repeat");
        for n in warped.split(',').map(|v| v.parse().expect("--warped N,M")) {
            scale_warped(&all, n, &options(n), out.as_deref(), repeat);
        }
        return;
    }
    println!(
        "| n | points | graph | maps | front end | LP solver | read+prepare s | DTW s | optimize s | LP rows (first) | LP variables | rounds | stop | total s | peak MiB |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for n in sizes {
        let start = Instant::now();
        let collection = all.interleaved(n);
        let read = start.elapsed().as_secs_f64();
        let sparse = (n > dense_up_to).then_some(neighbors);
        let options = RunOptions::default()
            .with_align(AlignOptions::default().with_points(points))
            .with_neighbors(sparse)
            .with_improve(
                ImproveOptions::default()
                    .with_max_iterations(max_iter)
                    .with_noise_tolerance(noise)
                    .with_lp(LpOptions::default().with_solver(solver)),
            );
        let result = run(&collection, &options, &NoProgress).expect("pipeline runs");
        let t = result.timings;
        for (k, it) in result.improvement.iterations.iter().enumerate() {
            eprintln!(
                "n = {n}, M{k}: consistency {:.5}, LP objective {:.4}, {} maps changed",
                it.consistency, it.lp.objective, it.maps_changed
            );
        }
        if let Some(dir) = &export {
            export_lps(dir, n, &result.improvement.iterations, &options.improve)
                .unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
        }
        let first = &result.improvement.iterations[0].lp;
        println!(
            "| {n} | {points} | {} | {} | {} | {} | {:.2} | {:.2} | {:.2} | {} | {} | {} | {} | {:.2} | {:.0} |",
            sparse.map_or("complete".to_string(), |k| format!("{k} neighbours")),
            result.initial.pairs().count() / 2,
            result.front_end.as_ref().map_or("", |f| f.features.name()),
            solver.name(),
            read + t.prepare,
            t.dtw,
            t.optimize,
            first.constraints,
            first.variables,
            result.improvement.iterations.len() - 1,
            result.improvement.stop.as_str(),
            start.elapsed().as_secs_f64(),
            peak_memory_mib()
        );
    }
}

/// Writes each round's LP and its optimum (see the module doc).
fn export_lps(
    dir: &Path,
    n: usize,
    iterations: &[Iteration],
    improve: &ImproveOptions,
) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let mut objectives = String::from("round,rows,variables,objective,seconds\n");
    for (k, it) in iterations.iter().enumerate() {
        let triangles = improve.lp_triangles(&it.triangles);
        let mut out = BufWriter::new(File::create(dir.join(format!("n{n}-round-{k}.mps")))?);
        write_mps(&triangles, &mut out)?;
        out.flush()?;
        let start = Instant::now();
        let again = solve_problem2(n, &triangles, &improve.lp).expect("the LP solves again");
        let seconds = start.elapsed().as_secs_f64();
        assert_eq!(
            again.objective, it.lp.objective,
            "round {k}: a second solve differs"
        );
        objectives += &format!(
            "{k},{},{},{},{seconds:.3}\n",
            it.lp.constraints, it.lp.variables, it.lp.objective
        );
    }
    std::fs::write(dir.join(format!("n{n}-objectives.csv")), objectives)
}

/// `n` outlines from the MPEG-7 collection `all`, each outline used up to ⌈n / 1300⌉ times,
/// copy c of each bent, turned, scaled and re-started from a seed of its own (see the module
/// docs); named `CLASS-NN~c`.
fn warped_collection(all: &Collection, n: usize) -> Collection {
    let base = &all.shapes;
    let copies = n.div_ceil(base.len());
    let made: Vec<InputShape> = (0..copies)
        .flat_map(|c| base.iter().enumerate().map(move |(k, s)| (c, k, s)))
        .take(n)
        .collect::<Vec<_>>()
        .into_par_iter()
        .map(|(c, k, shape)| {
            let mut rng = Rng(0x5CA1E ^ ((c as u64) << 32) ^ k as u64);
            let outline = warp::densify(shape.contour.points(), 400);
            let (lo, hi) = warp::bounds(&outline);
            loop {
                let bend = warp::Warp::random(&mut rng, lo, hi, 0.5, 1);
                let angle = rng.range(-std::f64::consts::PI, std::f64::consts::PI);
                let scale = 2f64.powf(rng.range(-1.0, 1.0));
                let (sin, cos) = angle.sin_cos();
                let points: Vec<nalgebra::Point2<f64>> = outline
                    .iter()
                    .map(|&p| {
                        let q = bend.apply(p);
                        nalgebra::Point2::new(
                            scale * (cos * q.x - sin * q.y),
                            scale * (sin * q.x + cos * q.y),
                        )
                    })
                    .collect();
                let contour = Contour::new(points);
                if contour.is_simple() {
                    let start = rng.below(outline.len());
                    return InputShape::new(
                        format!("{}~{c}", shape.name),
                        contour.rotate_start(start),
                    );
                }
            }
        })
        .collect();
    Collection::from_shapes(made)
}

/// Bytes and files under `dir`.
fn folder_size(dir: &Path) -> (u64, usize) {
    let mut total = (0, 0);
    if let Ok(entries) = std::fs::read_dir(dir) {
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                let (b, f) = folder_size(&path);
                total = (total.0 + b, total.1 + f);
            } else if let Ok(meta) = entry.metadata() {
                total = (total.0 + meta.len(), total.1 + 1);
            }
        }
    }
    total
}

/// The whole run on [`warped_collection`]`(n)`, stage by stage, then one round of Algorithm 1
/// on its DTW maps stage by stage (with the LP solve and usage.csv's counts when `repeat`);
/// prints both as Markdown tables.
fn scale_warped(
    all: &Collection,
    n: usize,
    options: &RunOptions,
    out: Option<&Path>,
    repeat: bool,
) {
    let clock = Instant::now();
    let start = Instant::now();
    let collection = warped_collection(all, n);
    let make = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let mut prepared = prepare(&collection, &options.align);
    let prepare_s = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let pairs = neighbor_pairs(&prepared.shapes, options.neighbors);
    let neighbours_s = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let matching = match_pairs(&mut prepared.shapes, &pairs, &options.align, &NoProgress)
        .expect("matching runs");
    let dtw_s = start.elapsed().as_secs_f64();
    let front_end = matching.front_end.clone();
    let mut result: RunResult = run_on_maps(
        prepared,
        matching.maps,
        Some(matching.costs),
        options,
        &NoProgress,
    )
    .expect("Algorithm 1 runs");
    result.front_end = Some(front_end);
    for (k, it) in result.improvement.iterations.iter().enumerate() {
        eprintln!(
            "n = {n}, M{k}: consistency {:.5}, LP objective {:.4}, {} maps changed",
            it.consistency, it.lp.objective, it.maps_changed
        );
    }
    let t = result.timings;
    let temporary =
        std::env::temp_dir().join(format!("contourmaps-scale-{n}-{}", std::process::id()));
    let target = out.map_or(temporary.clone(), Path::to_path_buf);
    let start = Instant::now();
    let staging = Staging::new(&target, &[]).expect("output folder");
    write_run(&result, &staging, &[], &NoProgress).expect("writing");
    staging.commit().expect("writing");
    let write_s = start.elapsed().as_secs_f64();
    let (bytes, files) = folder_size(&target);
    if out.is_none() {
        let _ = std::fs::remove_dir_all(&temporary);
    }
    let total = clock.elapsed().as_secs_f64();
    let peak = peak_memory_mib();
    println!(
        "| n | maps matched | make s | prepare s | neighbours s | DTW s | optimize s | rounds | stop | order s | evaluate s | write s | output MB (files) | total s | peak MiB |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    println!(
        "| {n} | {} | {make:.1} | {prepare_s:.1} | {neighbours_s:.1} | {dtw_s:.1} | {:.1} | {} | {} | {:.1} | {:.1} | {write_s:.1} | {:.0} ({files}) | {total:.1} | {peak:.0} |",
        result.initial.len() / 2,
        t.optimize,
        result.improvement.iterations.len() - 1,
        result.improvement.stop.as_str(),
        t.order,
        t.evaluate,
        bytes as f64 / 1e6,
    );
    // One round on M⁰, stage by stage.
    let maps = &result.initial;
    let start = Instant::now();
    let triangles = triangle_costs(maps, &result.metrics);
    let triangles_s = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let lp = if repeat {
        solve_problem2(n, &triangles, &options.improve.lp).expect("the LP solves")
    } else {
        result.improvement.iterations[0].lp.clone()
    };
    let lp_s = repeat.then(|| format!("{:.1}", start.elapsed().as_secs_f64()));
    let fill = normal_fill(&triangles).expect("symbolic factorisation");
    let weights: PairTable<f64> = maps.table().map(|(i, j), _| lp.cost(i, j));
    let largest = weights.values().copied().fold(0.0, f64::max);
    let trees = PathTrees::new(&weights, options.improve.path_tolerance * largest);
    let keep = options.improve.noise_tolerance * point_spacing(maps);
    let start = Instant::now();
    let found: Vec<Vec<(usize, Vec<usize>)>> = (0..n)
        .into_par_iter()
        .map_init(
            || trees.searcher(),
            |searcher, i| {
                let targets: Vec<usize> = maps
                    .table()
                    .row(i)
                    .map(|(j, _)| j)
                    .filter(|&j| weights[(i, j)] > keep)
                    .collect();
                let paths = searcher.paths(i, &targets);
                targets.into_iter().zip(paths).collect()
            },
        )
        .collect();
    let paths_s = start.elapsed().as_secs_f64();
    let rerouted: Vec<(usize, usize, &Vec<usize>)> = found
        .iter()
        .enumerate()
        .flat_map(|(i, row)| row.iter().map(move |(j, p)| (i, *j, p)))
        .collect();
    let hops =
        rerouted.iter().map(|r| r.2.len() - 1).sum::<usize>() as f64 / rerouted.len().max(1) as f64;
    let start = Instant::now();
    let composed: usize = rerouted
        .par_iter()
        .map(|(_, _, p)| maps.compose_path(p).map_or(0, |m| m.len()))
        .sum();
    let compose_s = start.elapsed().as_secs_f64();
    assert!(composed > 0 || rerouted.is_empty());
    let start = Instant::now();
    let usage_s = repeat.then(|| {
        let (usage, _) = result.usage();
        assert_eq!(usage.len(), result.improvement.maps.len());
        format!("{:.1}", start.elapsed().as_secs_f64())
    });
    println!();
    println!(
        "| n | triangles | C_γ s | LP s | LP variables | M entries | factor entries (f64 MB) | fill of dense | rerouted maps | mean hops | searches s | compose s | usage.csv s |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let dense = fill.variables as f64 * (fill.variables as f64 + 1.0) / 2.0;
    println!(
        "| {n} | {} | {triangles_s:.2} | {} | {} | {} | {} ({:.0}) | {:.2}% | {} | {hops:.2} | {paths_s:.2} | {compose_s:.2} | {} |",
        triangles.len(),
        lp_s.as_deref().unwrap_or("–"),
        fill.variables,
        fill.matrix_entries,
        fill.factor_entries,
        fill.factor_entries as f64 * 8.0 / 1e6,
        100.0 * fill.factor_entries as f64 / dense.max(1.0),
        rerouted.len(),
        usage_s.as_deref().unwrap_or("–"),
    );
}

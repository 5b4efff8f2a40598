//! The `contourmaps` command line: a thin layer over the library.

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use contourmaps::consistency::lp::{LpOptions, LpSolver};
use contourmaps::front_end::FrontEnd;
use contourmaps::output::{
    write_compare, write_eval, write_matching, write_run_folder, OutputOptions, SkippedShape,
};
use contourmaps::render::{check_pair_names, compare_chart, stack_svg, RenderOptions};
use contourmaps::{
    check_improvable, evaluate, load_collection, read_maps, read_points_folder, run_on_maps,
    shapes_from_points, write_maps_csv, AlignOptions, Collection, ElasticOptions, Features,
    FinalMaps, ImproveOptions, LoadOptions, MapCollection, Method, Metric, MorphometricsOptions,
    Prepared, Progress, Refine, RunOptions, RunResult, Staging,
};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Mutex;

/// Dense, consistent correspondences across a collection of closed 2D outlines.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Everything: read, prepare, pairwise DTW maps, consistency optimization, evaluation,
    /// pictures.
    Run(RunArgs),
    /// Read, prepare and match only: points/, maps/initial.csv and .npy, pairs.csv.
    Maps(MapsArgs),
    /// The consistency optimization on maps from any method (CSV or .npy).
    Improve(ImproveArgs),
    /// Accuracy of any maps against a folder's labels and landmarks.
    Eval(EvalArgs),
    /// Every --method on one collection: compare.csv and one plot.
    Compare(CompareArgs),
    /// Final maps from a run's output folder, as `source,target,point,image` CSV: the graph's
    /// own, or for a --neighbors run any other pair composed along its path
    /// (graph_costs.csv), the same map the run would have written with --all-pairs.
    Compose(ComposeArgs),
}

#[derive(Args)]
struct ComposeArgs {
    /// A run's output folder (of `run` or `improve`).
    dir: PathBuf,
    /// The map from shape A to shape B (repeatable), e.g. `--pair a,b`.
    #[arg(long, value_name = "A,B", value_parser = parse_pair)]
    pair: Vec<(String, String)>,
    /// Every map from shape A to the other shapes.
    #[arg(long, value_name = "A")]
    from: Option<String>,
    /// Write the CSV to this file instead of standard output.
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(Args)]
struct InputArgs {
    /// Collection folder: NAME.svg / .svgz / .csv / .txt / .png / .gif / .bmp / .jpg outlines,
    /// optional NAME.labels.csv and NAME.landmarks.csv.
    dir: PathBuf,
    /// Leave out shapes whose files cannot be read (listed in summary.json) instead of failing.
    #[arg(long)]
    skip_bad: bool,
    /// Also read every subfolder, taking its name as its shapes' class (shapes.csv); shape
    /// names (file stems) must be unique over the whole tree.
    #[arg(long)]
    recursive: bool,
    /// Silhouette images without transparency are light shapes on a dark background.
    #[arg(long)]
    invert: bool,
    /// Points per shape after arc-length resampling.
    #[arg(long, default_value_t = 256)]
    points: usize,
    /// Curvature smoothing: Gaussian sigma as a fraction of the perimeter.
    #[arg(long, default_value_t = AlignOptions::default().smoothing)]
    smoothing: f64,
    /// Also match each shape's mirror image and keep the cheaper orientation (for collections
    /// that mix mirrored specimens); maps may then reverse orientation.
    #[arg(long)]
    reflections: bool,
    /// The signal DTW aligns: the paper's curvature, curvature at two scales, curvature with
    /// the turning function, or whichever of them a smooth warp of the plane explains best.
    #[arg(long, value_enum, default_value_t = FeaturesArg::Auto)]
    features: FeaturesArg,
    /// DTW step penalty: added to every cell of a warping path (in units of curvature ×
    /// perimeter / 2π), so warps that stall on one point cost more; 0 is the paper's plain DTW.
    #[arg(long, default_value_t = AlignOptions::default().step_penalty)]
    step_penalty: f64,
    /// Landmarks (of NAME.landmarks.csv) that are fixed correspondences: between two shapes
    /// that share some, the maps send each onto its counterpart exactly. The landmark error
    /// is then measured on the other landmarks.
    #[arg(long, value_name = "NAME[,NAME...]", value_delimiter = ',')]
    anchors: Vec<String>,
    /// Match each shape only with its K nearest neighbours (by a Fourier descriptor of its
    /// outline) and optimize that sparse map graph; every other pair gets the composition
    /// along its shortest path. For collections of hundreds of shapes or more.
    #[arg(long, value_name = "K")]
    neighbors: Option<usize>,
    /// Refine each pair's DTW maps once the front end is chosen: `elastic` moves every point
    /// to where the outlines' own shape puts it (the square-root-velocity distance after the
    /// best rotation, in a band around the DTW path) and writes an elastic_cost column;
    /// `elastic-field` does the same under a rotation field.
    #[arg(long, value_enum, default_value_t = RefineArg::None)]
    refine: RefineArg,
}

#[derive(Clone, Copy, ValueEnum)]
enum RefineArg {
    /// DTW's maps as they are.
    None,
    /// The elastic refinement (docs/elastic.md).
    Elastic,
    /// The elastic refinement under a rotation field (each edge turned by its own
    /// neighbourhood's rotation, 4 passes): a little more precise on warped outlines, a
    /// little less on designed ones, twice the time (docs/elastic.md).
    ElasticField,
}

impl RefineArg {
    fn refine(self) -> Refine {
        match self {
            RefineArg::None => Refine::None,
            RefineArg::Elastic | RefineArg::ElasticField => Refine::Elastic,
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum FeaturesArg {
    /// Curvature smoothed at --smoothing (the paper).
    Curvature,
    /// Curvature at --smoothing and at 4x it, compared by the L1 distance (better on
    /// part-based outlines such as planforms).
    Multiscale,
    /// Curvature and the turning function (total turning up to each point less a circle's),
    /// compared by the L1 distance (the best on planforms; worse on bent organic outlines).
    Turning,
    /// Each of the three, keeping curvature unless another's DTW maps are clearly better
    /// explained by a smooth warp of the plane (a cubic polynomial in x and y).
    Auto,
}

impl FeaturesArg {
    fn features(self) -> Features {
        match self {
            FeaturesArg::Curvature => Features::Curvature,
            FeaturesArg::Multiscale => Features::MultiScale,
            FeaturesArg::Turning => Features::Turning,
            FeaturesArg::Auto => Features::Auto,
        }
    }
}

#[derive(Args)]
struct OptimizeArgs {
    /// Most rounds of Algorithm 1 (LP + rerouting).
    #[arg(long, default_value_t = 10)]
    max_iter: usize,
    /// Stop when the mean 3-cycle cost falls below this.
    #[arg(long, default_value_t = 1e-3)]
    threshold: f64,
    /// Keep a map whose LP cost is within this many points' spacing (1/--points of the
    /// perimeter each), the maps' sampling noise, rather than reroute it (0: the paper's
    /// Algorithm 1, which reroutes every map along its shortest path).
    #[arg(long, default_value_t = 3.0, value_name = "POINTS")]
    noise_tolerance: f64,
    /// Also keep a map whose LP cost is within this fraction of the perimeter, at any point
    /// count (0, the default: the tolerance in points alone; with --noise-tolerance 0 it gives
    /// the paper's Algorithm 1).
    #[arg(long, default_value_t = 0.0, value_name = "FRACTION")]
    noise_resolution: f64,
    /// Stop when a round lowers the mean 3-cycle cost by less than this fraction (0: never).
    #[arg(long, default_value_t = 1e-3, value_name = "FRACTION")]
    stall_tolerance: f64,
    /// LP backend for Problem 2.
    #[arg(long, value_enum, default_value_t = Solver::Native)]
    lp_solver: Solver,
    /// Solve the LP by constraint generation (same optimum; faster with microlp, slower with
    /// clarabel).
    #[arg(long)]
    lp_generate: bool,
    /// Subtract the discretisation noise, the Q-quantile of the triangle costs, from every
    /// C_γ before the LP (the paper's (n − 1)ε term); off by default (the paper's LP).
    #[arg(long, value_name = "Q")]
    noise_floor: Option<f64>,
}

/// What a run writes beside its tables.
#[derive(Args)]
struct OutputArgs {
    /// Skip the pictures (plots/, transfer/, report.html).
    #[arg(long)]
    no_render: bool,
    /// How many label-transfer pictures to draw (the pairs whose error changed most), plus one
    /// onto each shape to check; 0 draws only the --pair ones.
    #[arg(long, default_value_t = 12)]
    transfer: usize,
    /// Also draw the label transfer from shape A to shape B (repeatable), e.g. `--pair a,b`.
    #[arg(long, value_name = "A,B", value_parser = parse_pair)]
    pair: Vec<(String, String)>,
    /// Also write each round's LP of Problem 2 as lp/round-K.mps (free MPS), to solve with
    /// any LP solver and check against iterations.csv's lp_objective.
    #[arg(long)]
    export_lp: bool,
    /// With --neighbors, write every pair's final map (maps/final.*, pairs.csv) and evaluate
    /// them all, however many: n(n - 1) maps in memory. Without it, that happens up to 2^27
    /// point images (about 700 shapes of 256 points); past that, the graph's maps are written
    /// with graph_costs.csv, `contourmaps compose` gives any other pair, and the accuracy is
    /// estimated from a fixed random sample of pairs.
    #[arg(long)]
    all_pairs: bool,
    /// The shape whose point order corresponded/ and semilandmarks.tps use (default: the
    /// medoid under the final maps).
    #[arg(long, value_name = "NAME")]
    reference: Option<String>,
    /// Semilandmarks per shape in semilandmarks.tps, after the anchors: evenly spaced along the
    /// reference's outline, carried to each shape by its final map (at most --points).
    #[arg(long, value_name = "K", default_value_t = MorphometricsOptions::default().tps_points)]
    tps_points: usize,
}

impl OutputArgs {
    fn morphometrics(&self) -> MorphometricsOptions {
        MorphometricsOptions::default()
            .with_reference(self.reference.clone())
            .with_tps_points(self.tps_points)
    }

    /// `options` with every pair's final map kept under --all-pairs.
    fn limits(&self, options: RunOptions) -> RunOptions {
        if self.all_pairs {
            options.with_complete_limit(usize::MAX)
        } else {
            options
        }
    }
}

#[derive(Args)]
struct RunArgs {
    #[command(flatten)]
    input: InputArgs,
    /// Output folder (replaced if it holds an earlier output).
    #[arg(long, default_value = "results")]
    out: PathBuf,
    /// How maps are improved: the paper's Algorithm 1 (with --noise-tolerance), or a baseline.
    #[arg(long, value_enum, default_value_t = MethodArg::Lp)]
    method: MethodArg,
    #[command(flatten)]
    optimize: OptimizeArgs,
    #[command(flatten)]
    output: OutputArgs,
    /// Worker threads (default: one per core; more than 4 per core is refused). Results do
    /// not depend on it.
    #[arg(long)]
    threads: Option<usize>,
}

#[derive(Args)]
struct MapsArgs {
    #[command(flatten)]
    input: InputArgs,
    /// Output folder.
    #[arg(long, default_value = "results")]
    out: PathBuf,
    /// Worker threads (default: one per core; more than 4 per core is refused).
    #[arg(long)]
    threads: Option<usize>,
}

#[derive(Args)]
struct ImproveArgs {
    /// A points/ folder: NAME.csv with x,y rows, points equally spaced by arc length.
    #[arg(long)]
    points: PathBuf,
    /// The maps: a source,target,point,image CSV or an n × n × N .npy array.
    #[arg(long)]
    maps: PathBuf,
    /// Folder with NAME.labels.csv / NAME.landmarks.csv to evaluate against (optional).
    #[arg(long)]
    truth: Option<PathBuf>,
    /// Output folder.
    #[arg(long, default_value = "results")]
    out: PathBuf,
    /// How maps are improved (charpiat needs DTW costs, which maps from elsewhere lack).
    #[arg(long, value_enum, default_value_t = MethodArg::Lp)]
    method: MethodArg,
    #[command(flatten)]
    optimize: OptimizeArgs,
    #[command(flatten)]
    output: OutputArgs,
    /// Worker threads (default: one per core; more than 4 per core is refused).
    #[arg(long)]
    threads: Option<usize>,
}

#[derive(Args)]
struct EvalArgs {
    /// A points/ folder: NAME.csv with x,y rows.
    #[arg(long)]
    points: PathBuf,
    /// The maps: a source,target,point,image CSV or an n × n × N .npy array.
    #[arg(long)]
    maps: PathBuf,
    /// Folder with NAME.labels.csv / NAME.landmarks.csv in the points' coordinates.
    #[arg(long)]
    truth: PathBuf,
    /// Output folder.
    #[arg(long, default_value = "results")]
    out: PathBuf,
}

#[derive(Args)]
struct CompareArgs {
    #[command(flatten)]
    input: InputArgs,
    /// Output folder.
    #[arg(long, default_value = "results")]
    out: PathBuf,
    #[command(flatten)]
    optimize: OptimizeArgs,
    /// Worker threads (default: one per core; more than 4 per core is refused).
    #[arg(long)]
    threads: Option<usize>,
}

#[derive(Clone, Copy, ValueEnum)]
enum Solver {
    /// The crate's own interior point for this LP (the default; pure Rust).
    Native,
    /// Pure-Rust interior point through good_lp.
    Clarabel,
    /// Pure-Rust simplex: a vertex of the optimal face; slow past ~30 shapes.
    Microlp,
    /// HiGHS interior point (build with `--features highs`; needs cmake).
    Highs,
}

#[derive(Clone, Copy, ValueEnum)]
enum MethodArg {
    /// The input maps unchanged.
    Direct,
    /// Shortest paths under each map's own DTW cost (Charpiat 2009).
    Charpiat,
    /// Shortest paths under the sum of the 3-cycle costs through each edge (paper Fig. 4).
    CycleSum,
    /// The paper: Algorithm 1 with the LP of Problem 2.
    Lp,
    /// Algorithm 1, keeping a rerouted map only when it agrees better than the old one with
    /// the two-step routes through every other shape.
    LpConsensus,
}

impl MethodArg {
    fn method(self) -> Method {
        match self {
            MethodArg::Direct => Method::Direct,
            MethodArg::Charpiat => Method::Charpiat,
            MethodArg::CycleSum => Method::CycleSum,
            MethodArg::Lp => Method::Lp,
            MethodArg::LpConsensus => Method::LpConsensus,
        }
    }
}

fn parse_pair(text: &str) -> Result<(String, String), String> {
    match text.split_once(',') {
        Some((a, b)) if !a.is_empty() && !b.is_empty() => Ok((a.to_string(), b.to_string())),
        _ => Err(format!("expected two shape names as A,B, found {text:?}")),
    }
}

impl OptimizeArgs {
    fn improve_options(&self, method: Method) -> Result<ImproveOptions> {
        let solver = match self.lp_solver {
            Solver::Native => LpSolver::Native,
            Solver::Clarabel => LpSolver::Clarabel,
            Solver::Microlp => LpSolver::Microlp,
            #[cfg(feature = "highs")]
            Solver::Highs => LpSolver::Highs,
            #[allow(unreachable_patterns)]
            _ => anyhow::bail!(
                "--lp-solver highs: this build lacks it; rebuild with `--features highs`"
            ),
        };
        let options = ImproveOptions::default()
            .with_method(method)
            .with_noise_floor(self.noise_floor)
            .with_max_iterations(self.max_iter)
            .with_consistency_threshold(self.threshold)
            .with_noise_tolerance(self.noise_tolerance)
            .with_noise_resolution(self.noise_resolution)
            .with_stall_tolerance(self.stall_tolerance)
            .with_lp(
                LpOptions::default()
                    .with_solver(solver)
                    .with_generation(self.lp_generate),
            );
        options.validate()?;
        Ok(options)
    }
}

impl InputArgs {
    fn align_options(&self) -> AlignOptions {
        AlignOptions::default()
            .with_points(self.points)
            .with_smoothing(self.smoothing)
            .with_reflections(self.reflections)
            .with_features(self.features.features())
            .with_step_penalty(self.step_penalty)
            .with_anchors(self.anchors.clone())
            .with_refine(self.refine.refine())
            .with_elastic(match self.refine {
                RefineArg::ElasticField => ElasticOptions::default().with_rotation_field(),
                _ => ElasticOptions::default(),
            })
    }

    fn run_options(&self, improve: ImproveOptions) -> Result<RunOptions> {
        let options = RunOptions::default()
            .with_align(self.align_options())
            .with_neighbors(self.neighbors)
            .with_improve(improve);
        options.validate()?;
        Ok(options)
    }

    /// Reads the collection, reporting skipped files on stderr.
    fn load(&self) -> Result<(Collection, Vec<SkippedShape>)> {
        let load = LoadOptions::default()
            .with_skip_bad(self.skip_bad)
            .with_invert(self.invert)
            .with_recursive(self.recursive);
        let collection = load_collection(&self.dir, &load)?;
        let skipped = collection
            .skipped
            .iter()
            .map(|(path, error)| {
                eprintln!("skipped {}: {error}", path.display());
                SkippedShape {
                    file: path.display().to_string(),
                    error: error.clone(),
                }
            })
            .collect();
        Ok((collection, skipped))
    }
}

/// The flags that set library options, for error messages in the user's words.
const FLAGS: [(&str, &str); 17] = [
    ("AlignOptions::points", "--points"),
    ("AlignOptions::smoothing", "--smoothing"),
    ("AlignOptions::step_penalty", "--step-penalty"),
    ("AlignOptions::anchors", "--anchors"),
    ("AlignOptions::refine", "--refine"),
    ("RunOptions::neighbors", "--neighbors"),
    ("ImproveOptions::consistency_threshold", "--threshold"),
    ("ImproveOptions::noise_tolerance", "--noise-tolerance"),
    ("ImproveOptions::noise_resolution", "--noise-resolution"),
    ("ImproveOptions::stall_tolerance", "--stall-tolerance"),
    ("ImproveOptions::noise_floor", "--noise-floor"),
    ("ImproveOptions::method", "--method"),
    ("RenderOptions::pairs", "--pair"),
    ("LoadOptions::recursive", "--recursive"),
    ("LoadOptions::invert", "--invert"),
    ("MorphometricsOptions::reference", "--reference"),
    ("MorphometricsOptions::tps_points", "--tps-points"),
];

/// `text` with every library option it names replaced by its flag: errors in the user's
/// words.
fn in_flags(text: &str) -> String {
    FLAGS.iter().fold(text.to_string(), |text, (option, flag)| {
        text.replace(option, flag)
    })
}

/// "1 round", "3 rounds".
fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

/// Progress bars on stderr, drawn only when stderr is a terminal. A finished bar stays on
/// screen with the count it reached.
struct Bars {
    bar: Mutex<Option<ProgressBar>>,
}

impl Bars {
    fn new() -> Self {
        Bars {
            bar: Mutex::new(None),
        }
    }
}

impl Progress for Bars {
    fn start(&self, stage: &str, total: u64) {
        let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template("{msg:>44} [{bar:30}] {pos}/{len} {elapsed}")
                .expect("valid template")
                .progress_chars("=> "),
        );
        bar.set_message(stage.to_string());
        *self.bar.lock().expect("progress lock") = Some(bar);
    }
    fn advance(&self, steps: u64) {
        if let Some(bar) = &*self.bar.lock().expect("progress lock") {
            bar.inc(steps);
        }
    }
    fn finish(&self) {
        if let Some(bar) = self.bar.lock().expect("progress lock").take() {
            // A stage that ends early (Algorithm 1 converging before its cap) is done, not cut
            // short: the bar ends full at the count it reached.
            bar.set_length(bar.position());
            bar.finish();
        }
    }
}

/// `--export-lp` needs a method that solves LPs: checked before any work.
fn check_lp_export(method: Method) -> Result<()> {
    anyhow::ensure!(
        method.solves_lp(),
        "--export-lp: --method {} solves no LP; --method lp or lp-consensus does",
        method.name()
    );
    Ok(())
}

/// A staging folder for `out`, which must not be or hold any of `inputs`.
fn stage(out: &Path, inputs: &[&Path]) -> Result<Staging> {
    Ok(Staging::new(out, inputs)?)
}

/// The files and folders `improve` and `eval` read.
fn inputs_of<'a>(points: &'a Path, maps: &'a Path, truth: Option<&'a Path>) -> Vec<&'a Path> {
    [Some(points), Some(maps), truth]
        .into_iter()
        .flatten()
        .collect()
}

/// The most worker threads `--threads` may ask for, per core: results do not depend on the
/// count, and each thread costs its stack and a start; 100,000 threads took over a minute to
/// start and stop.
const MAX_THREADS_PER_CORE: usize = 4;

fn set_threads(threads: Option<usize>) -> Result<()> {
    if let Some(threads) = threads {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        anyhow::ensure!(
            threads <= MAX_THREADS_PER_CORE * cores,
            "--threads {threads}: at most {} on this machine ({MAX_THREADS_PER_CORE} per core, \
             {cores} cores)",
            MAX_THREADS_PER_CORE * cores
        );
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads.max(1))
            .build_global()
            .context("starting worker threads")?;
    }
    Ok(())
}

/// Writes a run's tables and, unless told not to, its pictures; then moves them into place.
fn finish_run(
    result: &RunResult,
    staging: Staging,
    skipped: &[SkippedShape],
    output: &OutputArgs,
) -> Result<()> {
    let render = (!output.no_render).then(|| {
        RenderOptions::default()
            .with_transfer(output.transfer)
            .with_pairs(output.pair.clone())
    });
    let options = OutputOptions::default()
        .with_render(render)
        .with_export_lp(output.export_lp);
    let out = staging.target().to_path_buf();
    write_run_folder(result, staging, skipped, &options, &Bars::new())?;
    if let Some(warning) = result.trust.warning() {
        eprintln!("warning: {warning}");
    }
    let rows = &result.improvement.iterations;
    let features = result.front_end.as_ref().map_or(String::new(), |f| {
        format!("features {}, ", front_end_text(f))
    });
    eprintln!(
        "{}, {features}{} ({}, {}), consistency {:.4} → {:.4}{}, {} to check; wrote {}",
        count(result.shapes.len(), "shape"),
        result.options.improve.method.name(),
        result.improvement.stop.as_str(),
        count(rows.len() - 1, "round"),
        rows[0].consistency,
        rows.last().expect("one row").consistency,
        anchors_text(result),
        count(result.trust.flagged_count(), "shape"),
        out.display()
    );
    Ok(())
}

/// With anchors, what the landmark error is measured on: ", anchors nose: landmark error on
/// the 5 other landmarks 0.0761 → 0.0035"; empty without.
fn anchors_text(result: &RunResult) -> String {
    let anchors = &result.options.align.anchors;
    if anchors.is_empty() {
        return String::new();
    }
    let mut others: Vec<&String> = result
        .shapes
        .iter()
        .flat_map(|s| s.truth.landmarks.keys())
        .filter(|name| !anchors.contains(name))
        .collect();
    others.sort();
    others.dedup();
    let mean = |k: usize| {
        let values: Vec<f64> = result.accuracy[k]
            .values()
            .filter_map(|a| a.landmark)
            .collect();
        (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
    };
    let error = match (mean(0), mean(result.accuracy.len() - 1)) {
        (Some(a), Some(b)) => format!(" {a:.4} → {b:.4}"),
        _ => " (none)".to_string(),
    };
    format!(
        ", anchors {}: landmark error on the {} other landmark{}{error}",
        anchors.join(","),
        others.len(),
        if others.len() == 1 { "" } else { "s" },
    )
}

/// "multiscale (auto: warp residual curvature 0.021, multiscale 0.013, turning 0.015)", or the
/// given front end's name.
fn front_end_text(front_end: &FrontEnd) -> String {
    let name = front_end.features.name();
    if front_end.candidates.is_empty() {
        return name.to_string();
    }
    let scores: Vec<String> = front_end
        .candidates
        .iter()
        .map(|c| format!("{} {:.3}", c.features.name(), c.residual))
        .collect();
    let twins = if front_end.self_ambiguous >= contourmaps::front_end::SELF_AMBIGUOUS_SHARE {
        format!(
            "; kept curvature: {:.0}% of the shapes are their own near twins",
            100.0 * front_end.self_ambiguous
        )
    } else {
        String::new()
    };
    format!("{name} (auto: warp residual {}{twins})", scores.join(", "))
}

fn run(args: &RunArgs) -> Result<()> {
    let improve = args.optimize.improve_options(args.method.method())?;
    let options = args
        .output
        .limits(args.input.run_options(improve)?)
        .with_morphometrics(args.output.morphometrics());
    options.validate()?;
    if args.output.export_lp {
        check_lp_export(options.improve.method)?;
    }
    set_threads(args.threads)?;
    let staging = stage(&args.out, &[&args.input.dir])?;
    let (collection, skipped) = args.input.load()?;
    let names: Vec<String> = collection.shapes.iter().map(|s| s.name.clone()).collect();
    check_pair_names(&names, &args.output.pair)?;
    let result = contourmaps::run(&collection, &options, &Bars::new())?;
    finish_run(&result, staging, &skipped, &args.output)
}

fn maps(args: &MapsArgs) -> Result<()> {
    let options = args.input.align_options();
    options.validate()?;
    set_threads(args.threads)?;
    let staging = stage(&args.out, &[&args.input.dir])?;
    let (collection, _) = args.input.load()?;
    let mut prepared = contourmaps::prepare(&collection, &options);
    let pairs = contourmaps::neighbor_pairs(&prepared.shapes, args.input.neighbors);
    let matching = contourmaps::match_pairs(&mut prepared.shapes, &pairs, &options, &Bars::new())?;
    write_matching(&prepared.shapes, &matching, &staging)?;
    staging.commit()?;
    eprintln!(
        "{} matched, features {}; wrote {}",
        count(prepared.shapes.len(), "shape"),
        front_end_text(&matching.front_end),
        args.out.display()
    );
    Ok(())
}

/// The shapes of a points folder and maps between them.
fn read_points_and_maps(
    points: &Path,
    maps: &Path,
    truth: Option<&Path>,
) -> Result<(Prepared, MapCollection)> {
    let points = read_points_folder(points)?;
    let names: Vec<String> = points.iter().map(|(n, _)| n.clone()).collect();
    let sizes: Vec<usize> = points.iter().map(|(_, p)| p.len()).collect();
    let maps = read_maps(maps, &names, &sizes)?;
    let prepared = shapes_from_points(points, truth)?;
    Ok((prepared, maps))
}

fn improve(args: &ImproveArgs) -> Result<()> {
    let improve = args.optimize.improve_options(args.method.method())?;
    let options = args
        .output
        .limits(RunOptions::default().with_improve(improve))
        .with_morphometrics(args.output.morphometrics());
    options.validate()?;
    if args.output.export_lp {
        check_lp_export(options.improve.method)?;
    }
    set_threads(args.threads)?;
    let inputs = inputs_of(&args.points, &args.maps, args.truth.as_deref());
    let staging = stage(&args.out, &inputs)?;
    let (prepared, maps) = read_points_and_maps(&args.points, &args.maps, args.truth.as_deref())?;
    let names: Vec<String> = prepared.shapes.iter().map(|s| s.name.clone()).collect();
    check_pair_names(&names, &args.output.pair)?;
    check_improvable(&maps, &names, &args.maps)?;
    let result = run_on_maps(prepared, maps, None, &options, &Bars::new())?;
    finish_run(&result, staging, &[], &args.output)
}

fn eval(args: &EvalArgs) -> Result<()> {
    let staging = stage(
        &args.out,
        &inputs_of(&args.points, &args.maps, Some(&args.truth)),
    )?;
    let (prepared, maps) = read_points_and_maps(&args.points, &args.maps, Some(&args.truth))?;
    let shapes = &prepared.shapes;
    if !shapes.iter().any(|s| s.truth.is_some()) {
        anyhow::bail!(
            "{}: no NAME.labels.csv or NAME.landmarks.csv for these shapes",
            args.truth.display()
        );
    }
    let truth: Vec<_> = shapes.iter().map(|s| s.truth.clone()).collect();
    let metrics: Vec<Metric> = shapes
        .iter()
        .map(|s| Metric::Uniform { len: s.shape.len() })
        .collect();
    let names: Vec<String> = shapes.iter().map(|s| s.name.clone()).collect();
    write_eval(&names, &maps, &evaluate(&maps, &truth, &metrics), &staging)?;
    staging.commit()?;
    eprintln!(
        "evaluated {}; wrote {}",
        count(maps.len(), "map"),
        args.out.display()
    );
    Ok(())
}

fn compare(args: &CompareArgs) -> Result<()> {
    let improve = args.optimize.improve_options(Method::default())?;
    let options = args.input.run_options(improve)?;
    set_threads(args.threads)?;
    let staging = stage(&args.out, &[&args.input.dir])?;
    let (collection, _) = args.input.load()?;
    let comparisons = contourmaps::compare(&collection, &options, &Bars::new())?;
    write_compare(&comparisons, &staging)?;
    if let Some(chart) = compare_chart(&comparisons) {
        staging.write("compare.png", &chart.to_image(640, 480).to_png())?;
        staging.write("compare.svg", stack_svg(&[chart], 640, 480).as_bytes())?;
    }
    staging.commit()?;
    eprintln!(
        "compared {}; wrote {}",
        count(comparisons.len(), "method"),
        args.out.display()
    );
    Ok(())
}

fn compose(args: &ComposeArgs) -> Result<()> {
    anyhow::ensure!(
        !args.pair.is_empty() || args.from.is_some(),
        "compose: name the maps with --pair A,B or --from A"
    );
    let run = FinalMaps::open(&args.dir)?;
    let sizes: Vec<usize> = (0..run.names().len())
        .map(|i| run.stored().size(i))
        .collect();
    let mut maps = MapCollection::new(sizes);
    let shape = |name: &str| {
        run.shape(name).map_err(|_| {
            anyhow::anyhow!("compose: no shape named {name:?} in {}", args.dir.display())
        })
    };
    for (a, b) in &args.pair {
        let (i, j) = (shape(a)?, shape(b)?);
        anyhow::ensure!(i != j, "compose --pair {a},{b}: a shape and itself");
        maps.insert(i, j, run.map(i, j)?)?;
    }
    if let Some(a) = &args.from {
        let i = shape(a)?;
        for (j, map) in run.maps_from(i)? {
            maps.insert(i, j, map)?;
        }
    }
    let names = run.names().to_vec();
    let write = |out: &mut dyn std::io::Write| {
        write_maps_csv(&maps, &names, out).and_then(|()| out.flush())
    };
    match &args.out {
        Some(path) => {
            let file = std::fs::File::create(path)
                .with_context(|| format!("creating {}", path.display()))?;
            write(&mut std::io::BufWriter::new(file))
                .with_context(|| format!("writing {}", path.display()))?;
        }
        None => write(&mut std::io::BufWriter::new(std::io::stdout().lock()))
            .context("writing to standard output")?,
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let outcome = match &cli.command {
        Command::Run(args) => run(args),
        Command::Maps(args) => maps(args),
        Command::Improve(args) => improve(args),
        Command::Eval(args) => eval(args),
        Command::Compare(args) => compare(args),
        Command::Compose(args) => compose(args),
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {}", in_flags(&format!("{err:#}")));
            ExitCode::FAILURE
        }
    }
}

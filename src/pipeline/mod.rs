//! The whole method on a collection: prepare shapes, match pairs, Algorithm 1, evaluation.

mod matching;
mod shapes;

pub use matching::{auto_sample, match_pairs, neighbor_pairs, Matching, AUTO_SAMPLE};
pub use shapes::{prepare, shapes_from_points, Prepared, PreparedShape};

use crate::consistency::paths::Tree;
use crate::consistency::{improve, ImproveOptions, Improvement, Method};
use crate::eval::{evaluate, Accuracy, Truth};
use crate::front_end::FrontEnd;
use crate::io::Collection;
use crate::morphometrics::{
    propagate_labels, propagate_landmarks, Corresponded, Morphometrics, MorphometricsOptions,
    Procrustes, TransferredLabels, TransferredLandmark,
};
use crate::trust::{assess_trust, Trust, TrustOptions};
use crate::{AlignOptions, ContourMap, Error, MapCollection, Metric, PairTable, Progress, Result};
use nalgebra::Point2;
use std::borrow::Cow;
use std::sync::{Mutex, OnceLock};
use std::time::Instant;

/// Settings of a whole run: one options struct per stage.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct RunOptions {
    /// How the shapes are resampled and matched.
    ///
    /// Default value: [`AlignOptions::default`].
    pub align: AlignOptions,
    /// Match each shape only with its K nearest neighbours under a cheap descriptor
    /// ([`neighbor_pairs`]) and improve that sparse map graph; the other pairs get the
    /// composition along their shortest paths. `None` (or K ≥ n − 1) matches every pair, as
    /// the paper does.
    ///
    /// Default value: `None`.
    pub neighbors: Option<usize>,
    /// How the maps are improved: the method (Algorithm 1 by default) and its settings.
    ///
    /// Default value: [`ImproveOptions::default`].
    pub improve: ImproveOptions,
    /// With a sparse map graph, the final maps of all n(n − 1) pairs are materialised (for
    /// the outputs, the evaluation and the pictures) when they hold at most this many point
    /// images; beyond, only the graph's maps are kept and any other pair is composed on
    /// demand ([`Improvement::final_map`]).
    ///
    /// Default value: [`DEFAULT_COMPLETE_LIMIT`] (2²⁷ images, 512 MiB).
    pub complete_limit: usize,
    /// How the corresponded outlines, their Procrustes analysis and the semilandmarks are made
    /// from the final maps ([`RunResult::morphometrics`]).
    ///
    /// Default value: [`MorphometricsOptions::default`].
    pub morphometrics: MorphometricsOptions,
    /// How the shapes to check are found ([`crate::assess_trust`]).
    ///
    /// Default value: [`TrustOptions::default`].
    pub trust: TrustOptions,
}

/// The default [`RunOptions::complete_limit`]: 2²⁷ point images (512 MiB), e.g. 700 shapes
/// of 256 points.
pub const DEFAULT_COMPLETE_LIMIT: usize = 1 << 27;

/// How many ordered pairs the accuracy of a sparse graph's final maps is estimated from when
/// they are not all materialised ([`RunOptions::complete_limit`]): a fixed random sample
/// ([`accuracy_sample`]). Its standard error on a mean label error is at most 0.5/√10,000 =
/// 0.005.
pub const ACCURACY_SAMPLE: usize = 10_000;

/// Past this many shapes, a sparse graph's `usage.csv` is estimated from the final maps of a
/// fixed random sample of this many source shapes ([`RunResult::usage`]), since the exact
/// counts take one whole search of the graph per shape, n · E log E in all. Each map's
/// estimate is its count over the sample's final maps times n / 2,000, rounded.
pub const USAGE_SAMPLE: usize = 2_000;

/// Which source shapes a run's `usage.csv` counts the final maps of ([`RunResult::usage`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UsageSources {
    /// Every shape: the exact counts.
    All,
    /// A fixed random sample of this many shapes ([`usage_sample`]), the counts scaled by
    /// n over it.
    Sampled(usize),
}

/// `count` distinct shapes among `n`, drawn at random from a fixed seed (the same shapes on
/// every run of the same number of shapes), in increasing order; all when `count` ≥ n.
pub fn usage_sample(n: usize, count: usize) -> Vec<usize> {
    if count >= n {
        return (0..n).collect();
    }
    let mut state = 0x05A6_E5A3_F1E5_u64 ^ n as u64;
    let mut chosen = std::collections::BTreeSet::new();
    while chosen.len() < count {
        chosen.insert((splitmix64(&mut state) % n as u64) as usize);
    }
    chosen.into_iter().collect()
}

/// The next number of the splitmix64 stream at `state`.
pub(crate) fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Which final maps the last accuracy table of a run covers ([`RunResult::final_accuracy`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AccuracyPairs {
    /// Every ordered pair's final map.
    All,
    /// A fixed random sample of this many ordered pairs ([`accuracy_sample`]).
    Sampled(usize),
}

/// `count` distinct ordered pairs of distinct shapes among `n`, drawn uniformly at random
/// from a fixed seed (splitmix64), in row-major order: the same pairs on every run of the same
/// number of shapes. All pairs when `count` ≥ n(n − 1).
///
/// # Complexity
/// O(count log count).
pub fn accuracy_sample(n: usize, count: usize) -> Vec<(usize, usize)> {
    let total = n.saturating_mul(n.saturating_sub(1));
    if count >= total {
        return (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .collect();
    }
    let mut state = 0x5EED_0FC0_2700_u64 ^ n as u64;
    let mut next = move || splitmix64(&mut state);
    let mut chosen = std::collections::BTreeSet::new();
    while chosen.len() < count {
        // A pair index in [0, n(n − 1)): source, then the target among the other n − 1.
        let k = (next() % total as u64) as usize;
        let (i, t) = (k / (n - 1), k % (n - 1));
        chosen.insert((i, if t >= i { t + 1 } else { t }));
    }
    chosen.into_iter().collect()
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            align: AlignOptions::default(),
            neighbors: None,
            improve: ImproveOptions::default(),
            complete_limit: DEFAULT_COMPLETE_LIMIT,
            morphometrics: MorphometricsOptions::default(),
            trust: TrustOptions::default(),
        }
    }
}

impl RunOptions {
    /// Sets [`RunOptions::align`].
    pub fn with_align(mut self, value: AlignOptions) -> Self {
        self.align = value;
        self
    }

    /// Sets [`RunOptions::neighbors`].
    pub fn with_neighbors(mut self, value: Option<usize>) -> Self {
        self.neighbors = value;
        self
    }

    /// Sets [`RunOptions::improve`].
    pub fn with_improve(mut self, value: ImproveOptions) -> Self {
        self.improve = value;
        self
    }

    /// Sets [`RunOptions::trust`].
    pub fn with_trust(mut self, value: TrustOptions) -> Self {
        self.trust = value;
        self
    }

    /// Sets [`RunOptions::complete_limit`].
    pub fn with_complete_limit(mut self, value: usize) -> Self {
        self.complete_limit = value;
        self
    }

    /// Sets [`RunOptions::morphometrics`].
    pub fn with_morphometrics(mut self, value: MorphometricsOptions) -> Self {
        self.morphometrics = value;
        self
    }

    /// Checks the values are usable.
    ///
    /// # Errors
    /// [`Error::InvalidOption`] for options that fail [`AlignOptions::validate`],
    /// [`ImproveOptions::validate`] or [`MorphometricsOptions::validate`], or fewer than 2
    /// neighbours (a graph needs triangles for the LP to see anything).
    pub fn validate(&self) -> Result<()> {
        if let Some(k) = self.neighbors.filter(|&k| k < 2) {
            return Err(Error::InvalidOption {
                option: "RunOptions::neighbors",
                reason: format!("{k} is below 2: every map needs triangles to be checked"),
            });
        }
        self.align.validate()?;
        self.morphometrics.validate()?;
        self.trust.validate()?;
        self.improve.validate()
    }

    /// The index of [`MorphometricsOptions::reference`] among `shapes`, `None` for the medoid.
    ///
    /// # Errors
    /// [`Error::InvalidOption`] when no shape has that name.
    fn reference(&self, shapes: &[PreparedShape]) -> Result<Option<usize>> {
        let Some(name) = &self.morphometrics.reference else {
            return Ok(None);
        };
        shapes
            .iter()
            .position(|s| &s.name == name)
            .map(Some)
            .ok_or_else(|| Error::InvalidOption {
                option: "MorphometricsOptions::reference",
                reason: format!("no shape named {name:?}"),
            })
    }
}

/// Seconds spent in each stage.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct Timings {
    /// Resampling and curvature.
    pub prepare: f64,
    /// The matching stage: pairwise cyclic DTW, the front-end choice and any
    /// [`crate::AlignOptions::refine`].
    pub dtw: f64,
    /// Algorithm 1, and for a sparse graph within [`RunOptions::complete_limit`] the
    /// completion of every pair.
    pub optimize: f64,
    /// The seriation of `order.csv` ([`RunResult::order`]).
    pub order: f64,
    /// Accuracy evaluation.
    pub evaluate: f64,
}

/// Everything a run computes.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// The shapes, sorted by name.
    pub shapes: Vec<PreparedShape>,
    /// Label names, numbered as in [`Truth::labels`].
    pub label_names: Vec<String>,
    /// The metric of each shape.
    pub metrics: Vec<Metric>,
    /// The input maps M⁰ (the DTW maps, for a whole run).
    pub initial: MapCollection,
    /// Each input map's own alignment cost, when known (the DTW cost).
    pub alignment_costs: Option<PairTable<f64>>,
    /// Each aligned pair's elastic distance when the maps were refined
    /// ([`Matching::elastic_costs`]).
    pub elastic_costs: Option<PairTable<f64>>,
    /// Whether each aligned pair's maps are its refined ones, when the maps were refined
    /// ([`Matching::refined`]).
    pub refined: Option<PairTable<bool>>,
    /// Algorithm 1's result.
    pub improvement: Improvement,
    /// For a sparse map graph, every pair's final map
    /// ([`Improvement::complete_maps`]) when it fits [`RunOptions::complete_limit`].
    pub completed: Option<MapCollection>,
    /// Accuracy of every map of every iterate, `accuracy[k]` for Mᵏ (the last: of every
    /// final map of [`RunResult::final_maps`], also the completed ones of a sparse graph
    /// within [`RunOptions::complete_limit`]). Landmark errors leave out the anchors
    /// ([`AlignOptions::anchors`]): the maps were given those.
    pub accuracy: Vec<PairTable<Accuracy>>,
    /// For a sparse graph whose final maps were not all materialised, and that has truth: the
    /// accuracy of the final maps of a fixed random sample of [`ACCURACY_SAMPLE`] ordered
    /// pairs (all of them when there are no more), composed for it ([`accuracy_sample`]).
    pub sampled_accuracy: Option<PairTable<Accuracy>>,
    /// Which pairs the final accuracy (`summary.json`'s) is over: all, or the sample.
    pub accuracy_pairs: AccuracyPairs,
    /// The shapes seriated by how much their original maps distort them (`order.csv`: spectral
    /// seriation of the maps' curvature misfit and Procrustes distance): a morph's frames in order, up to reversal.
    pub order: Vec<usize>,
    /// Seconds per stage.
    pub timings: Timings,
    /// The options the run used.
    pub options: RunOptions,
    /// The front end whose DTW maps the run started from (under [`crate::Features::Auto`],
    /// the one chosen and every candidate's score); `None` for maps given from elsewhere
    /// ([`run_on_maps`] alone).
    pub front_end: Option<FrontEnd>,
    /// [`RunResult::morphometrics`], once computed.
    morphometrics: OnceLock<Morphometrics>,
    /// Which shapes to check, and why ([`crate::assess_trust`] on the DTW and final maps).
    pub trust: Trust,
}

impl RunResult {
    /// The final maps: every pair's, or only the sparse graph's when the complete set did
    /// not fit [`RunOptions::complete_limit`] (then see [`Improvement::final_map`]).
    pub fn final_maps(&self) -> &MapCollection {
        self.completed.as_ref().unwrap_or(&self.improvement.maps)
    }

    /// The accuracy of the final maps that `summary.json` reports: every pair's, or, past
    /// [`RunOptions::complete_limit`], the sample's ([`RunResult::accuracy_pairs`]).
    pub fn final_accuracy(&self) -> &PairTable<Accuracy> {
        self.sampled_accuracy
            .as_ref()
            .unwrap_or_else(|| self.accuracy.last().expect("at least M⁰ is evaluated"))
    }

    /// How many final maps use each original map (`usage.csv`, the paper's Fig. 7c), and
    /// which sources that counts: the exact counts ([`Improvement::usage`]) for a complete
    /// graph, or a sparse one of at most [`USAGE_SAMPLE`] shapes; past that, estimated from
    /// the final maps of [`usage_sample`]'s sources, scaled by n over their number.
    ///
    /// # Complexity
    /// A sparse graph's exact counts take one whole search per shape; the estimate one per
    /// sampled source: O(min(n, [`USAGE_SAMPLE`]) · E log E) in all.
    pub fn usage(&self) -> (PairTable<usize>, UsageSources) {
        let n = self.shapes.len();
        match self.usage_sources() {
            UsageSources::All => (self.improvement.usage(), UsageSources::All),
            UsageSources::Sampled(k) => {
                let counts = self
                    .improvement
                    .usage_from(&usage_sample(n, k))
                    .map(|_, &count| (count * n + k / 2) / k);
                (counts, UsageSources::Sampled(k))
            }
        }
    }

    /// Which sources [`RunResult::usage`] counts, without counting.
    pub fn usage_sources(&self) -> UsageSources {
        if self.improvement.completion.is_none() || self.shapes.len() <= USAGE_SAMPLE {
            UsageSources::All
        } else {
            UsageSources::Sampled(USAGE_SAMPLE)
        }
    }

    /// True when any shape has labels or landmarks.
    pub fn has_truth(&self) -> bool {
        self.shapes.iter().any(|s| s.truth.is_some())
    }

    /// The shapes' names, in shape order.
    pub fn names(&self) -> Vec<String> {
        self.shapes.iter().map(|s| s.name.clone()).collect()
    }

    /// The final map from shape `i` to shape `j`: borrowed from [`RunResult::final_maps`], or
    /// composed along its path when a sparse graph's maps were not all kept
    /// ([`Improvement::final_map`]).
    ///
    /// # Errors
    /// [`Error::InvalidMaps`] when the pair has no final map.
    pub fn final_map(&self, i: usize, j: usize) -> Result<Cow<'_, ContourMap>> {
        match self.final_maps().get(i, j) {
            Some(map) => Ok(Cow::Borrowed(map)),
            None => self.improvement.final_map(i, j).map(Cow::Owned),
        }
    }

    /// The shapes' points, in shape order.
    fn points(&self) -> Vec<&[Point2<f64>]> {
        self.shapes
            .iter()
            .map(|s| s.shape.points.as_slice())
            .collect()
    }

    /// Every shape in one reference shape's point order through the final maps (the reference
    /// of [`MorphometricsOptions::reference`], else the medoid, [`Corresponded::medoid`]) and
    /// the generalized Procrustes analysis and PCA of those configurations
    /// ([`Corresponded::procrustes`]); computed on the first call and kept.
    ///
    /// # Errors
    /// [`Error::InvalidOption`] for a reference that is no shape's name; [`Error::InvalidMaps`]
    /// when a final map is missing.
    pub fn morphometrics(&self) -> Result<&Morphometrics> {
        if let Some(done) = self.morphometrics.get() {
            return Ok(done);
        }
        let reference = self.options.reference(&self.shapes)?;
        // The medoid asks for the maps of one source at a time on each thread (its judges),
        // and the configurations for the maps of one source: for pairs outside a sparse
        // graph, each thread keeps the shortest-path tree of its last source, so there is one
        // search per source and thread instead of one per pair.
        let slots: Vec<Mutex<Option<Tree>>> = (0..rayon::current_num_threads() + 1)
            .map(|_| Mutex::new(None))
            .collect();
        let map = |i: usize, j: usize| -> Result<Cow<'_, ContourMap>> {
            let trees = match (self.final_maps().get(i, j), &self.improvement.completion) {
                (Some(map), _) => return Ok(Cow::Borrowed(map)),
                (None, Some(trees)) => trees,
                (None, None) => return self.final_map(i, j),
            };
            let slot = &slots[rayon::current_thread_index().map_or(0, |t| t + 1)];
            let mut last = slot.lock().unwrap_or_else(|e| e.into_inner());
            if last.as_ref().is_none_or(|t| t.source() != i) {
                *last = Some(trees.tree(i));
            }
            let tree = last.as_ref().expect("just kept");
            tree.compose(&self.improvement.maps, j).map(Cow::Owned)
        };
        let corresponded = Corresponded::from_final_maps(&self.points(), reference, &map)?;
        let procrustes = corresponded.procrustes();
        let _ = self.morphometrics.set(Morphometrics {
            corresponded,
            procrustes,
        });
        Ok(self.morphometrics.get().expect("just set"))
    }

    /// [`RunResult::morphometrics`]' corresponded outlines.
    ///
    /// # Errors
    /// As [`RunResult::morphometrics`].
    pub fn corresponded(&self) -> Result<&Corresponded> {
        Ok(&self.morphometrics()?.corresponded)
    }

    /// [`RunResult::morphometrics`]' Procrustes analysis.
    ///
    /// # Errors
    /// As [`RunResult::morphometrics`].
    pub fn procrustes(&self) -> Result<&Procrustes> {
        Ok(&self.morphometrics()?.procrustes)
    }

    /// Part labels for the shapes without them, by majority over the labelled shapes through
    /// the final maps ([`propagate_labels`]); empty when every shape or none is labelled.
    ///
    /// # Errors
    /// [`Error::InvalidMaps`] when a final map is missing.
    pub fn transferred_labels(&self) -> Result<Vec<TransferredLabels>> {
        let labels: Vec<Option<&[u32]>> = self
            .shapes
            .iter()
            .map(|s| s.truth.labels.as_deref())
            .collect();
        let sizes: Vec<usize> = self.shapes.iter().map(|s| s.shape.len()).collect();
        propagate_labels(&labels, &sizes, &|i, j| self.final_map(i, j))
    }

    /// Landmarks for the shapes that lack some, at the median of their images from the shapes
    /// that carry them ([`propagate_landmarks`]); empty when every shape carries every
    /// landmark.
    ///
    /// # Errors
    /// [`Error::InvalidMaps`] when a final map is missing.
    pub fn transferred_landmarks(&self) -> Result<Vec<TransferredLandmark>> {
        let landmarks: Vec<&std::collections::BTreeMap<String, u32>> =
            self.shapes.iter().map(|s| &s.truth.landmarks).collect();
        propagate_landmarks(&landmarks, &self.metrics, &|i, j| self.final_map(i, j))
    }
}

/// Runs the whole method on a collection: prepare, match, improve, evaluate.
///
/// # Errors
/// [`Error::InvalidOption`] for bad options, [`Error::Lp`] when the LP backend fails,
/// [`Error::Cancelled`] when `progress` asks to stop ([`Progress::cancelled`]).
pub fn run(
    collection: &Collection,
    options: &RunOptions,
    progress: &dyn Progress,
) -> Result<RunResult> {
    options.validate()?;
    let start = Instant::now();
    let mut prepared = prepare(collection, &options.align);
    options.reference(&prepared.shapes)?;
    let prepare_seconds = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let pairs = neighbor_pairs(&prepared.shapes, options.neighbors);
    let matching = match_pairs(&mut prepared.shapes, &pairs, &options.align, progress)?;
    let dtw_seconds = start.elapsed().as_secs_f64();
    let mut result = run_on_maps(
        prepared,
        matching.maps,
        Some(matching.costs),
        options,
        progress,
    )?;
    result.timings.prepare = prepare_seconds;
    result.timings.dtw = dtw_seconds;
    result.front_end = Some(matching.front_end);
    result.elastic_costs = matching.elastic_costs;
    result.refined = matching.refined;
    Ok(result)
}

/// A [`Progress`] that passes everything on and evaluates every iterate against the truth.
struct Evaluating<'a> {
    inner: &'a dyn Progress,
    truth: &'a [Truth],
    metrics: &'a [Metric],
    /// The accuracy of each iterate so far, and the seconds spent on it.
    evaluated: Mutex<(Vec<PairTable<Accuracy>>, f64)>,
}

impl Progress for Evaluating<'_> {
    fn start(&self, stage: &str, total: u64) {
        self.inner.start(stage, total);
    }
    fn advance(&self, steps: u64) {
        self.inner.advance(steps);
    }
    fn finish(&self) {
        self.inner.finish();
    }
    fn cancelled(&self) -> bool {
        self.inner.cancelled()
    }
    fn iterate(&self, iteration: usize, maps: &MapCollection) {
        let start = Instant::now();
        let accuracy = evaluate(maps, self.truth, self.metrics);
        let mut evaluated = self.evaluated.lock().expect("evaluation lock");
        evaluated.0.push(accuracy);
        evaluated.1 += start.elapsed().as_secs_f64();
        self.inner.iterate(iteration, maps);
    }
}

/// The part of a run after matching: improves the maps `initial` between prepared shapes
/// with [`RunOptions::improve`] and evaluates every iterate against the shapes' truth (its
/// landmarks less the anchors of [`AlignOptions::anchors`], which the maps were given). For
/// maps computed by any method.
///
/// # Errors
/// As [`crate::improve`].
pub fn run_on_maps(
    prepared: Prepared,
    initial: MapCollection,
    alignment_costs: Option<PairTable<f64>>,
    options: &RunOptions,
    progress: &dyn Progress,
) -> Result<RunResult> {
    let Prepared {
        shapes,
        label_names,
    } = prepared;
    options.reference(&shapes)?;
    let metrics: Vec<Metric> = shapes
        .iter()
        .map(|s| Metric::Uniform { len: s.shape.len() })
        .collect();
    // Anchors are given to the matching, so the accuracy is judged on the other landmarks.
    let anchors = &options.align.anchors;
    let truth: Vec<Truth> = shapes
        .iter()
        .map(|s| s.truth.without_landmarks(anchors))
        .collect();
    let start = Instant::now();
    let evaluating = Evaluating {
        inner: progress,
        truth: &truth,
        metrics: &metrics,
        evaluated: Mutex::new((Vec::new(), 0.0)),
    };
    let improvement = improve(
        &initial,
        &metrics,
        alignment_costs.as_ref(),
        &options.improve,
        &evaluating,
    )?;
    let (mut accuracy, mut evaluate_seconds) =
        evaluating.evaluated.into_inner().expect("evaluation lock");
    let images = initial.sizes().iter().sum::<usize>() * initial.shape_count().saturating_sub(1);
    let completed = match &improvement.completion {
        Some(_) if images <= options.complete_limit => {
            let complete = improvement.complete_maps()?;
            // The last row describes the final maps: now every pair's, not only the graph's.
            let started = Instant::now();
            *accuracy.last_mut().expect("M̂ was evaluated") = evaluate(&complete, &truth, &metrics);
            evaluate_seconds += started.elapsed().as_secs_f64();
            Some(complete)
        }
        _ => None,
    };
    let (accuracy_pairs, sampled_accuracy) = match (&improvement.completion, &completed) {
        (Some(_), None) => {
            let n = initial.shape_count();
            let pairs = accuracy_sample(n, ACCURACY_SAMPLE);
            let sampled = if truth.iter().any(Truth::is_some) {
                let maps = improvement.final_maps_of(&pairs)?;
                let started = Instant::now();
                let accuracy = evaluate(&maps, &truth, &metrics);
                evaluate_seconds += started.elapsed().as_secs_f64();
                Some(accuracy)
            } else {
                None
            };
            let all = pairs.len() == n * (n - 1);
            let which = if all {
                AccuracyPairs::All
            } else {
                AccuracyPairs::Sampled(pairs.len())
            };
            (which, sampled)
        }
        _ => (AccuracyPairs::All, None),
    };
    let optimize_seconds = start.elapsed().as_secs_f64() - evaluate_seconds;
    let start = Instant::now();
    let points: Vec<&[Point2<f64>]> = shapes.iter().map(|s| s.shape.points.as_slice()).collect();
    let order = crate::structure::collection_order(&points, &initial);
    let trust = assess_trust(
        &shapes,
        &initial,
        completed.as_ref().unwrap_or(&improvement.maps),
        &metrics,
        options.align.step_penalty,
        &options.trust,
    );
    let timings = Timings {
        evaluate: evaluate_seconds,
        optimize: optimize_seconds,
        order: start.elapsed().as_secs_f64(),
        ..Timings::default()
    };
    Ok(RunResult {
        shapes,
        label_names,
        metrics,
        initial,
        alignment_costs,
        elastic_costs: None,
        refined: None,
        improvement,
        completed,
        accuracy,
        sampled_accuracy,
        accuracy_pairs,
        order,
        timings,
        options: options.clone(),
        front_end: None,
        morphometrics: OnceLock::new(),
        trust,
    })
}

/// One method's outcome in [`compare`].
#[derive(Debug, Clone)]
pub struct Comparison {
    /// The method.
    pub method: Method,
    /// Its run (shared DTW maps, its own improvement).
    pub result: RunResult,
    /// Seconds the method itself took (the shared preparation and DTW excluded).
    pub seconds: f64,
}

/// Runs every [`Method`] on the same DTW maps of a collection.
///
/// # Errors
/// As [`run`].
pub fn compare(
    collection: &Collection,
    options: &RunOptions,
    progress: &dyn Progress,
) -> Result<Vec<Comparison>> {
    options.validate()?;
    let mut prepared = prepare(collection, &options.align);
    let pairs = neighbor_pairs(&prepared.shapes, options.neighbors);
    let matching = match_pairs(&mut prepared.shapes, &pairs, &options.align, progress)?;
    Method::ALL
        .iter()
        .map(|&method| {
            let start = Instant::now();
            let options = options
                .clone()
                .with_improve(options.improve.clone().with_method(method));
            let mut result = run_on_maps(
                prepared.clone(),
                matching.maps.clone(),
                Some(matching.costs.clone()),
                &options,
                progress,
            )?;
            result.front_end = Some(matching.front_end.clone());
            result.elastic_costs = matching.elastic_costs.clone();
            result.refined = matching.refined.clone();
            Ok(Comparison {
                method,
                result,
                seconds: start.elapsed().as_secs_f64(),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_accuracy_sample_is_fixed_distinct_and_uniform() {
        let sample = accuracy_sample(300, 2_000);
        assert_eq!(
            sample,
            accuracy_sample(300, 2_000),
            "the same pairs every time"
        );
        assert_eq!(sample.len(), 2_000);
        assert!(
            sample.windows(2).all(|w| w[0] < w[1]),
            "distinct, row-major"
        );
        assert!(sample.iter().all(|&(i, j)| i != j && i < 300 && j < 300));
        // Uniform: about a third of the sources in each third, targets too (± 5 σ).
        for pick in [|p: &(usize, usize)| p.0, |p: &(usize, usize)| p.1] {
            let low = sample.iter().filter(|p| pick(p) < 100).count() as f64;
            assert!((low - 2_000.0 / 3.0).abs() < 5.0 * 21.1, "{low}");
        }
        // No more pairs than there are: all of them.
        assert_eq!(accuracy_sample(4, 100).len(), 12);
        assert_eq!(accuracy_sample(4, 12), accuracy_sample(4, 1_000));
    }
}

//! Which shapes to check: the places where cycle consistency is blind.
//!
//! Algorithm 1 makes a collection consistent, and a consistent collection can still be wrong
//! in a way no cycle shows: a symmetric outline (a bone, an S, an O) can be matched turned by
//! half to every other shape, and a group of shapes (two propeller planes whose propeller bar
//! looks like a tailplane) can be matched nose-to-tail to the rest and right to each other.
//! Both leave every cycle closed. What they do leave is in the DTW itself: the pair's cost over
//! every rotation ([`CyclicDtw::rotation_costs`]) has a *second solution*, a local minimum far
//! from the best one that costs almost as little. This module reads that for every aligned
//! pair and flags three kinds of shapes:
//!
//! - **ambiguous**: most of its alignments have a second solution (a symmetry, or a part that
//!   looks like another part), *and* the optimization overturned a fair share of its DTW maps:
//!   the evidence about it conflicts. An ambiguous shape whose DTW maps the collection kept
//!   (the pairs chose solutions the collection agrees on) is not flagged: on the families
//!   measured (`docs/quality.md`) flagging those cost more precision than it gained recall;
//! - **a group apart**: shapes that match each other unambiguously while every alignment
//!   between them and the rest of the collection has a second solution: a world in which the
//!   group is turned against the rest is as consistent as the one the maps settled on (the
//!   groups are the connected components of the unambiguous alignments; the largest is the
//!   reference); contested as for an ambiguous shape;
//! - **unlike the rest**: its alignments cost far more than the collection's typical one and
//!   most have a second solution: a minority design (a twin-boom plane among business jets)
//!   matched to nothing like it, so no cycle through similar shapes checks its maps;
//! - **disagreeing**: its final maps disagree with the collection's two-step routes
//!   ([`crate::consistency::consensus`]): the optimization left them inconsistent.
//!
//! Each flag comes with a reason in plain words. Where a shape has named landmarks, the reason
//! names the one that the two solutions place furthest apart: pinning it (an anchor) would
//! settle the ambiguity ([`settling_landmark`]).

use crate::dtw::CyclicDtw;
use crate::features::Signal;
use crate::pipeline::PreparedShape;
use crate::{ContourMap, Error, MapCollection, Metric, PairTable, Result};
use rayon::prelude::*;
use std::collections::BTreeMap;

/// How shapes are judged.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct TrustOptions {
    /// A pair's alignment is ambiguous when its second solution costs at most this many times
    /// the best, both less the step penalty's floor (the cost of a perfect diagonal match).
    ///
    /// Default value: 1.5.
    pub second_solution: f64,
    /// A second solution must start at least this far (a fraction of the outline) from the
    /// best: nearer local minima are the same match warped a little.
    ///
    /// Default value: 0.2.
    pub far: f64,
    /// A shape is ambiguous when at least this share of its alignments are.
    ///
    /// Default value: 0.5.
    pub ambiguous_share: f64,
    /// The second solutions of a shape's ambiguous alignments point one way when the mean of
    /// their offsets on its outline, as unit vectors (e^{2πi·offset}), is at least this long:
    /// then turning the shape by that offset is one consistent alternative for all its maps
    /// (a symmetry, or a part that looks like another), whereas second solutions scattered
    /// along the outline are each pair's own and cannot all be taken at once. 1 is every
    /// offset the same, 0.81 a spread of about ±0.1 of the outline.
    ///
    /// Default value: 0.8.
    pub coherence: f64,
    /// The offsets point one way when, for some k from 1 to this, they do as k-fold turns
    /// (unit vectors e^{2πik·offset}): a k-fold symmetry (a brick, a cross) puts the second
    /// solutions at multiples of 1/k of the outline, each pair picking one, and at k = 1 they
    /// cancel. 1 counts only one turn.
    ///
    /// Default value: 4.
    pub symmetry_orders: usize,
    /// An ambiguous shape, or a group apart, is flagged only when the optimization overturned at
    /// least this share of its maps (from and to it): moved each at least [`OVERTURNED`] of
    /// the outline away from its DTW map. A shape whose second solutions no map took, and
    /// whose DTW maps the collection kept, is left unflagged (its `ambiguity` still says it).
    ///
    /// Default value: 0.2.
    pub contested: f64,
    /// A shape is unlike the rest when the median cost of its alignments (per point, above the
    /// step penalty's floor, at the coarse resolution) is at least this many times the median
    /// over the collection's shapes of the same, and at least
    /// [`TrustOptions::unlike_ambiguity`] of its alignments are ambiguous.
    ///
    /// Default value: 1.5.
    pub unlike: f64,
    /// The share of ambiguous alignments a shape unlike the rest must have to be flagged
    /// ([`TrustOptions::unlike`]).
    ///
    /// Default value: 0.7.
    pub unlike_ambiguity: f64,
    /// A shape is disagreeing when the median disagreement of its final maps with their
    /// two-step routes (a fraction of the outline) is at least this. A wrong map is 0.05 off.
    ///
    /// Default value: 0.03.
    pub disagreement: f64,
    /// Points the signals are averaged down to for the rotation costs: ambiguity is a coarse
    /// property, and 64 points make every pair's full rotation profile cost a sixtieth of a
    /// 256-point alignment.
    ///
    /// Default value: 64.
    pub coarse_points: usize,
}

impl Default for TrustOptions {
    fn default() -> Self {
        TrustOptions {
            second_solution: 1.5,
            far: 0.2,
            ambiguous_share: 0.5,
            coherence: 0.8,
            symmetry_orders: 4,
            disagreement: 0.03,
            contested: 0.2,
            unlike: 1.5,
            unlike_ambiguity: 0.7,
            coarse_points: 64,
        }
    }
}

impl TrustOptions {
    /// Sets [`TrustOptions::second_solution`].
    pub fn with_second_solution(mut self, value: f64) -> Self {
        self.second_solution = value;
        self
    }

    /// Sets [`TrustOptions::far`].
    pub fn with_far(mut self, value: f64) -> Self {
        self.far = value;
        self
    }

    /// Sets [`TrustOptions::ambiguous_share`].
    pub fn with_ambiguous_share(mut self, value: f64) -> Self {
        self.ambiguous_share = value;
        self
    }

    /// Sets [`TrustOptions::coherence`].
    pub fn with_coherence(mut self, value: f64) -> Self {
        self.coherence = value;
        self
    }

    /// Sets [`TrustOptions::symmetry_orders`].
    pub fn with_symmetry_orders(mut self, value: usize) -> Self {
        self.symmetry_orders = value;
        self
    }

    /// Sets [`TrustOptions::disagreement`].
    pub fn with_disagreement(mut self, value: f64) -> Self {
        self.disagreement = value;
        self
    }

    /// Sets [`TrustOptions::contested`].
    pub fn with_contested(mut self, value: f64) -> Self {
        self.contested = value;
        self
    }

    /// Sets [`TrustOptions::unlike`].
    pub fn with_unlike(mut self, value: f64) -> Self {
        self.unlike = value;
        self
    }

    /// Sets [`TrustOptions::unlike_ambiguity`].
    pub fn with_unlike_ambiguity(mut self, value: f64) -> Self {
        self.unlike_ambiguity = value;
        self
    }

    /// Sets [`TrustOptions::coarse_points`].
    pub fn with_coarse_points(mut self, value: usize) -> Self {
        self.coarse_points = value;
        self
    }

    /// Checks the values are usable.
    ///
    /// # Errors
    /// [`Error::InvalidOption`] for a second-solution factor below 1 or not finite, a far
    /// distance outside (0, 0.5], a share or coherence outside (0, 1] and [0, 1], a negative
    /// disagreement, a contested share or unlike ambiguity outside [0, 1], an unlike factor
    /// below 1 or not finite, symmetry orders outside 1 … [`MAX_SYMMETRY_ORDERS`], or fewer
    /// than 8 coarse points.
    pub fn validate(&self) -> Result<()> {
        let invalid = |option, reason: String| Err(Error::InvalidOption { option, reason });
        if !(self.second_solution.is_finite() && self.second_solution >= 1.0) {
            return invalid(
                "TrustOptions::second_solution",
                format!("{} is not a factor ≥ 1", self.second_solution),
            );
        }
        if !(self.far > 0.0 && self.far <= 0.5) {
            return invalid(
                "TrustOptions::far",
                format!("{} is not a fraction of the outline in (0, 0.5]", self.far),
            );
        }
        if !(self.ambiguous_share > 0.0 && self.ambiguous_share <= 1.0) {
            return invalid(
                "TrustOptions::ambiguous_share",
                format!("{} is not a share in (0, 1]", self.ambiguous_share),
            );
        }
        if !(0.0..=1.0).contains(&self.coherence) {
            return invalid(
                "TrustOptions::coherence",
                format!("{} is not a length in [0, 1]", self.coherence),
            );
        }
        if !(self.disagreement.is_finite() && self.disagreement >= 0.0) {
            return invalid(
                "TrustOptions::disagreement",
                format!("{} is not a fraction ≥ 0", self.disagreement),
            );
        }
        for (option, value) in [
            ("TrustOptions::contested", self.contested),
            ("TrustOptions::unlike_ambiguity", self.unlike_ambiguity),
        ] {
            if !(0.0..=1.0).contains(&value) {
                return invalid(option, format!("{value} is not a share in [0, 1]"));
            }
        }
        if !(self.unlike.is_finite() && self.unlike >= 1.0) {
            return invalid(
                "TrustOptions::unlike",
                format!("{} is not a factor ≥ 1", self.unlike),
            );
        }
        if !(1..=MAX_SYMMETRY_ORDERS).contains(&self.symmetry_orders) {
            return invalid(
                "TrustOptions::symmetry_orders",
                format!(
                    "{} is not an order from 1 to {MAX_SYMMETRY_ORDERS}",
                    self.symmetry_orders
                ),
            );
        }
        if self.coarse_points < 8 {
            return invalid(
                "TrustOptions::coarse_points",
                format!("{} is below 8", self.coarse_points),
            );
        }
        Ok(())
    }
}

/// Why a shape is flagged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flag {
    /// Most of its alignments have a second solution.
    Ambiguous,
    /// It belongs to a group that matches itself but is ambiguous against the rest.
    GroupApart,
    /// Its alignments cost far more than the collection's typical one and most are ambiguous:
    /// a shape unlike the rest.
    Unlike,
    /// Its final maps disagree with the two-step routes.
    Disagreeing,
}

/// One pair's second solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SecondSolution {
    /// Its cost over the best one's, both less the step penalty's floor; infinite when the
    /// rotation costs have no local minimum far from the best.
    pub ratio: f64,
    /// Where it starts relative to the best, as a fraction of the target's outline, in
    /// [0, 1).
    pub offset: f64,
    /// The best alignment's mean cost per point above the step penalty's floor, in the
    /// signal's units: near 0 for congruent outlines.
    pub excess: f64,
}

/// What the run says about one shape.
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeTrust {
    /// The share of its alignments with a second solution within
    /// [`TrustOptions::second_solution`] of the best.
    pub ambiguity: f64,
    /// How much its ambiguous alignments' second solutions agree on where they turn it
    /// ([`TrustOptions::coherence`], [`TrustOptions::symmetry_orders`]); 0 when none is
    /// ambiguous.
    pub coherence: f64,
    /// The share of its final maps (from and to it, those with a DTW map) that the
    /// optimization moved at least [`OVERTURNED`] of the outline from their DTW maps.
    pub overturned: f64,
    /// The median cost of its alignments over the collection's median of the same
    /// ([`TrustOptions::unlike`]); 1 when unknown.
    pub cost_ratio: f64,
    /// Its group: the connected component of the unambiguous alignments it belongs to,
    /// numbered from 1 by size (1 is the largest, the reference).
    pub group: usize,
    /// The median, over its final maps from and to it, of their mean distance to the two-step
    /// routes, as a fraction of the outline.
    pub disagreement: f64,
    /// Why it is flagged; empty when it is not.
    pub flags: Vec<Flag>,
    /// The flags in plain words, "; "-separated; empty when it is not flagged.
    pub reason: String,
}

impl ShapeTrust {
    /// True when the shape should be checked.
    pub fn flagged(&self) -> bool {
        !self.flags.is_empty()
    }
}

/// Every shape's [`ShapeTrust`], and every aligned pair's [`SecondSolution`].
#[derive(Debug, Clone, PartialEq)]
pub struct Trust {
    /// One per shape, in shape order.
    pub shapes: Vec<ShapeTrust>,
    /// One per aligned pair, both ways (the offset seen from each side).
    pub pairs: PairTable<SecondSolution>,
    /// Each final map's disagreement with its two-step routes: the median over up to 16
    /// routes of the mean distance between their images, a fraction of the outline.
    pub disagreements: PairTable<f64>,
    /// Each final map with a DTW map: the mean distance between their images, a fraction of
    /// the outline (how far the optimization moved it).
    pub moved: PairTable<f64>,
    /// True when every aligned pair's best alignment is within [`CONGRUENT_EXCESS`] of a
    /// perfect match: the outlines are all one shape up to position, size, rotation and start
    /// point, and the maps say nothing about a collection (often a sign of a wrong input, such
    /// as the same file copied, or image frames traced instead of shapes).
    pub congruent: bool,
}

/// The largest mean cost per point (above the step penalty's floor, in curvature units: a
/// circle's curvature is 1) at which two outlines count as congruent. Copies of one outline
/// moved, scaled and turned stay far below it; different outlines of one kind (data/morph's
/// neighbouring frames) are above. Copies re-started a fraction of a sample apart can be above
/// it too, where the curvature changes fast between samples (up to 0.11 for a three-lobed
/// outline at 64 points, tests/trust.rs): the check catches a file copied or frames of one
/// picture, not every congruent collection.
pub const CONGRUENT_EXCESS: f64 = 0.02;

impl Trust {
    /// The warning a run gives about its collection, if any: all outlines congruent.
    pub fn warning(&self) -> Option<String> {
        self.congruent.then(|| {
            format!(
                "all {} outlines are congruent (one shape up to position, size, rotation and \
                 start point): the maps are exact but say nothing about a collection; is the \
                 same outline repeated, or were image frames traced instead of shapes?",
                self.shapes.len()
            )
        })
    }
}

impl Trust {
    /// Every shape judged anew from this run's evidence (its pairs' second solutions and its
    /// final maps' disagreements) under other thresholds, without reasons: for tuning the
    /// thresholds without aligning again. [`TrustOptions::far`] and
    /// [`TrustOptions::coarse_points`] shape the evidence itself and are not re-applied.
    pub fn judged(&self, options: &TrustOptions) -> Vec<ShapeTrust> {
        judge(
            self.shapes.len(),
            &self.pairs,
            &self.disagreements,
            &self.moved,
            options,
        )
    }

    /// How many shapes are flagged (`shapes.csv`'s `flagged`, "N shapes to check").
    pub fn flagged_count(&self) -> usize {
        self.shapes.iter().filter(|s| s.flagged()).count()
    }
}

/// A signal as vectors of two channels whose L1 distance is the signal's own cost: curvature
/// with a zero second channel, the two scales, or curvature and the weighted turning function.
fn samples(signal: &Signal) -> Vec<[f64; 2]> {
    if let Some(values) = signal.as_curvature() {
        values.iter().map(|&c| [c, 0.0]).collect()
    } else if let Some(values) = signal.as_turning() {
        values.iter().map(|s| [s.curvature, s.turning]).collect()
    } else {
        signal.to_multi_scale()
    }
}

/// `values` averaged over `count` equal runs of consecutive samples (all of them when there
/// are no more than `count`).
fn coarsen(values: &[[f64; 2]], count: usize) -> Vec<[f64; 2]> {
    let n = values.len();
    if n <= count {
        return values.to_vec();
    }
    (0..count)
        .map(|k| {
            let (from, to) = (k * n / count, ((k + 1) * n / count).max(k * n / count + 1));
            let mut sum = [0.0; 2];
            for v in &values[from..to] {
                sum[0] += v[0];
                sum[1] += v[1];
            }
            let len = (to - from) as f64;
            [sum[0] / len, sum[1] / len]
        })
        .collect()
}

/// The cheapest rotation and the second solution of one rotation-cost profile: the cheapest
/// local minimum at least `far` × M rotations from the best, its cost over the best's (both
/// less `floor`), its offset from the best as a fraction of M, and the best's excess over the
/// floor per point (of `points`).
fn second_solution(costs: &[f64], floor: f64, points: usize, far: f64) -> (usize, SecondSolution) {
    let m = costs.len();
    let best = (0..m)
        .min_by(|&a, &b| costs[a].total_cmp(&costs[b]))
        .unwrap_or(0);
    let reach = (far * m as f64).ceil() as usize;
    let distance = |s: usize| {
        let d = s.abs_diff(best);
        d.min(m - d)
    };
    let local_minimum =
        |s: usize| costs[s] <= costs[(s + m - 1) % m] && costs[s] <= costs[(s + 1) % m];
    let second = (0..m)
        .filter(|&s| distance(s) >= reach && local_minimum(s))
        .min_by(|&a, &b| costs[a].total_cmp(&costs[b]));
    // A tiny constant keeps two perfect matches (a symmetric outline with itself) at 1.
    let eps = 1e-9 * (1.0 + floor);
    let above = |c: f64| (c - floor).max(0.0) + eps;
    let excess = (costs[best] - floor).max(0.0) / points as f64;
    let solution = match second {
        Some(s) => SecondSolution {
            ratio: above(costs[s]) / above(costs[best]),
            offset: ((s + m - best) % m) as f64 / m as f64,
            excess,
        },
        None => SecondSolution {
            ratio: f64::INFINITY,
            offset: 0.0,
            excess,
        },
    };
    (best, solution)
}

/// The landmark of a shape that two maps from it send furthest apart, and how far (on the
/// target's `metric`): the one whose placement would tell the two solutions apart. `None`
/// when the shape has no landmarks.
pub fn settling_landmark(
    landmarks: &BTreeMap<String, u32>,
    map: &ContourMap,
    other: &ContourMap,
    metric: &Metric,
) -> Option<(String, f64)> {
    landmarks
        .iter()
        .filter(|(_, &p)| (p as usize) < map.len() && (p as usize) < other.len())
        .map(|(name, &p)| (name, metric.distance(map.apply(p), other.apply(p))))
        // The first name of the largest distance.
        .fold(None, |best: Option<(&String, f64)>, (name, d)| match best {
            Some((_, b)) if b >= d => best,
            _ => Some((name, d)),
        })
        .map(|(name, d)| (name.clone(), d))
}

/// The mean distance on shape j between `map`'s image of each point of shape i and its image
/// along the two-step routes through up to `limit` other shapes (evenly spread), their median.
fn route_disagreement(
    maps: &MapCollection,
    metrics: &[Metric],
    (i, j): (usize, usize),
    limit: usize,
) -> f64 {
    let n = maps.shape_count();
    let map = maps.get(i, j).expect("pair has a map");
    let through: Vec<usize> = (0..n)
        .filter(|&k| k != i && k != j)
        .filter(|&k| maps.get(i, k).is_some() && maps.get(k, j).is_some())
        .collect();
    let step = through.len().div_ceil(limit.max(1)).max(1);
    let points = maps.size(i) as u32;
    let mut distances: Vec<f64> = through
        .iter()
        .step_by(step)
        .map(|&k| {
            let (ik, kj) = (maps.get(i, k).expect("map"), maps.get(k, j).expect("map"));
            (0..points)
                .map(|p| metrics[j].distance(map.apply(p), kj.apply(ik.apply(p))))
                .sum::<f64>()
                / points.max(1) as f64
        })
        .collect();
    median(&mut distances)
}

fn median(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    values.sort_by(f64::total_cmp);
    let mid = values.len() / 2;
    if values.len() % 2 == 1 {
        values[mid]
    } else {
        0.5 * (values[mid - 1] + values[mid])
    }
}

/// For each shape, whether it is *self-ambiguous*: turned to its own second solution (the
/// cheapest local minimum of its rotation costs against itself at least `far` of the outline
/// from the identity), it matches itself at least as well as it matches every other shape it
/// is aligned with, its nearest included. Such a shape's symmetry (a half-turn, or a part like another part) is
/// within the collection's own variation, so no score of its maps can tell a map from its
/// turned twin. `signals` are the shapes' samples (two channels), `pairs` the aligned pairs.
///
/// # Complexity
/// One rotation profile per shape and per pair at `coarse` points: O((n + pairs) C² log C).
pub(crate) fn self_ambiguous(
    signals: &[Vec<[f64; 2]>],
    pairs: &[(usize, usize)],
    step_penalty: f64,
    coarse: usize,
    far: f64,
) -> Vec<bool> {
    let coarse: Vec<Vec<[f64; 2]>> = signals.iter().map(|s| coarsen(s, coarse)).collect();
    let profile = |dtw: &mut CyclicDtw, i: usize, j: usize| {
        let (a, b) = (&coarse[i], &coarse[j]);
        let costs = dtw.rotation_costs(a, b);
        let points = a.len().max(b.len());
        let floor = step_penalty * points as f64;
        let (best, solution) = second_solution(&costs, floor, points, far);
        // The second solution's own excess per point, from its ratio to the best's.
        let eps = 1e-9 * (1.0 + floor);
        let second = solution.ratio * ((costs[best] - floor).max(0.0) + eps) - eps;
        (solution.excess, second.max(0.0) / points as f64)
    };
    let new = || CyclicDtw::new().with_step_penalty(step_penalty);
    let own: Vec<f64> = (0..coarse.len())
        .into_par_iter()
        .map_init(new, |dtw, i| profile(dtw, i, i).1)
        .collect();
    let excess: Vec<((usize, usize), f64)> = pairs
        .par_iter()
        .map_init(new, |dtw, &(i, j)| ((i, j), profile(dtw, i, j).0))
        .collect();
    let mut by_shape: Vec<Vec<f64>> = vec![Vec::new(); coarse.len()];
    for ((i, j), e) in excess {
        by_shape[i].push(e);
        by_shape[j].push(e);
    }
    own.iter()
        .zip(&mut by_shape)
        .map(|(&e, others)| !others.is_empty() && others.iter().all(|&o| e <= o))
        .collect()
}

/// [`self_ambiguous`] on prepared signals.
pub(crate) fn self_ambiguous_signals(
    signals: &[&Signal],
    pairs: &[(usize, usize)],
    step_penalty: f64,
) -> Vec<bool> {
    let options = TrustOptions::default();
    let samples: Vec<Vec<[f64; 2]>> = signals.iter().map(|s| samples(s)).collect();
    self_ambiguous(
        &samples,
        pairs,
        step_penalty,
        options.coarse_points,
        options.far,
    )
}

/// A final map is overturned when the optimization moved it at least this far (mean distance
/// between its images and its DTW map's, a fraction of the outline) from its DTW map: as far
/// as a wrong map is from the truth.
pub const OVERTURNED: f64 = 0.05;

/// The largest [`TrustOptions::symmetry_orders`].
pub const MAX_SYMMETRY_ORDERS: usize = 8;

/// Unit vectors of `offset` as k-fold turns, k = 1 … [`MAX_SYMMETRY_ORDERS`], added to `sum`.
fn add_turn(sum: &mut Turns, offset: f64) {
    for (k, (c, s)) in sum.0.iter_mut().enumerate() {
        let angle = std::f64::consts::TAU * (k + 1) as f64 * offset;
        *c += angle.cos();
        *s += angle.sin();
    }
    sum.1 += 1;
}

/// Summed unit vectors per symmetry order, and how many offsets were added.
#[derive(Debug, Clone, Copy, Default)]
struct Turns([(f64, f64); MAX_SYMMETRY_ORDERS], usize);

impl Turns {
    /// The longest mean vector over the orders 1 … `orders`; 0 with no offsets.
    fn coherence(&self, orders: usize) -> f64 {
        if self.1 == 0 {
            return 0.0;
        }
        self.0[..orders.clamp(1, MAX_SYMMETRY_ORDERS)]
            .iter()
            .map(|&(c, s)| (c * c + s * s).sqrt() / self.1 as f64)
            .fold(0.0, f64::max)
    }
}

/// Two-step routes through at most this many shapes judge a map's disagreement: enough for a
/// stable median, and the cost stays n² · 16 · N however large the collection.
const ROUTES: usize = 16;

/// The flags of every shape from a run's evidence: each aligned pair's second solution (both
/// ways, `pairs`) and each final map's disagreement with its two-step routes
/// (`disagreements`), under `options`' thresholds; reasons left empty. Cheap (no alignment):
/// [`Trust::judged`] reuses a run's evidence under other thresholds.
fn judge(
    n: usize,
    pairs: &PairTable<SecondSolution>,
    disagreements: &PairTable<f64>,
    moved: &PairTable<f64>,
    options: &TrustOptions,
) -> Vec<ShapeTrust> {
    let solved: Vec<((usize, usize), SecondSolution)> = pairs
        .iter()
        .filter(|&((i, j), _)| i < j)
        .map(|(pair, &solution)| (pair, solution))
        .collect();
    let table = pairs;
    let ambiguous = |s: &SecondSolution| s.ratio <= options.second_solution;
    // Shares of ambiguous alignments, and the groups: union-find over unambiguous ones.
    let mut degree = vec![(0usize, 0usize); n];
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut x: usize) -> usize {
        while parent[x] != x {
            parent[x] = parent[parent[x]];
            x = parent[x];
        }
        x
    }
    for &((i, j), solution) in &solved {
        let amb = ambiguous(&solution);
        for k in [i, j] {
            degree[k].0 += amb as usize;
            degree[k].1 += 1;
        }
        if !amb {
            let (a, b) = (root(&mut parent, i), root(&mut parent, j));
            parent[a.max(b)] = a.min(b);
        }
    }
    let roots: Vec<usize> = (0..n).map(|i| root(&mut parent, i)).collect();
    let mut sizes: BTreeMap<usize, usize> = BTreeMap::new();
    for &r in &roots {
        *sizes.entry(r).or_default() += 1;
    }
    // Largest first, then by the smallest member (a root is its component's smallest index).
    let mut order: Vec<(usize, usize)> = sizes.iter().map(|(&r, &s)| (r, s)).collect();
    order.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let number: BTreeMap<usize, usize> = order
        .iter()
        .enumerate()
        .map(|(k, &(r, _))| (r, k + 1))
        .collect();
    let reference = order.first().map_or(0, |&(_, s)| s);
    // Where the second solutions turn each shape, seen on its own outline (the offset of
    // the pair into it), summed as unit vectors: per shape, and per group against the reference
    // (with the group's alignments to the reference counted).
    let mut turn = vec![Turns::default(); n];
    let mut group_turn: BTreeMap<usize, (Turns, usize)> = BTreeMap::new();
    let reference_root = order.first().map_or(0, |&(r, _)| r);
    for &((i, j), solution) in &solved {
        for (from, to) in [(i, j), (j, i)] {
            let into = table.get(from, to).expect("both ways stored");
            let apart = roots[to] != reference_root && roots[from] == reference_root;
            if apart {
                group_turn.entry(roots[to]).or_default().1 += 1;
            }
            if !ambiguous(&solution) {
                continue;
            }
            add_turn(&mut turn[to], into.offset);
            if apart {
                add_turn(&mut group_turn.entry(roots[to]).or_default().0, into.offset);
            }
        }
    }
    // The share of each shape's maps the optimization overturned.
    let mut overturned = vec![(0usize, 0usize); n];
    for ((i, j), &d) in moved.iter() {
        for k in [i, j] {
            overturned[k].0 += (d >= OVERTURNED) as usize;
            overturned[k].1 += 1;
        }
    }
    // Each shape's median alignment cost, over the collection's median of those.
    let mut costs: Vec<Vec<f64>> = vec![Vec::new(); n];
    for &((i, j), solution) in &solved {
        if solution.excess.is_finite() {
            costs[i].push(solution.excess);
            costs[j].push(solution.excess);
        }
    }
    let own_cost: Vec<Option<f64>> = costs
        .iter_mut()
        .map(|c| (!c.is_empty()).then(|| median(c)))
        .collect();
    let typical = median(&mut own_cost.iter().flatten().copied().collect::<Vec<_>>());
    (0..n)
        .map(|i| {
            let (amb, total) = degree[i];
            let ambiguity = amb as f64 / total.max(1) as f64;
            let group = number[&roots[i]];
            let size = sizes[&roots[i]];
            let mut own: Vec<f64> = (0..n)
                .filter(|&j| j != i)
                .flat_map(|j| [disagreements.get(i, j), disagreements.get(j, i)])
                .flatten()
                .copied()
                .collect();
            let disagreement = median(&mut own);
            let coherence = turn[i].coherence(options.symmetry_orders);
            let overturned = overturned[i].0 as f64 / overturned[i].1.max(1) as f64;
            let contested = overturned >= options.contested;
            let cost_ratio = match own_cost[i] {
                Some(c) if typical > 0.0 => c / typical,
                _ => 1.0,
            };
            let mut flags = Vec::new();
            // A group other than the reference is apart from it when most of its alignments to
            // the reference are ambiguous, all turning the group the same way: the world in
            // which the group is turned is as consistent. (Everything ambiguous leaves only
            // single shapes, and then each is judged on its own.)
            let apart = group_turn.get(&roots[i]).is_some_and(|&(turns, all)| {
                turns.1 as f64 >= options.ambiguous_share * all as f64
                    && turns.coherence(options.symmetry_orders) >= options.coherence
            });
            if group > 1 && size > 1 && reference > 1 && apart {
                if contested {
                    flags.push(Flag::GroupApart);
                }
            } else if total > 0
                && ambiguity >= options.ambiguous_share
                && coherence >= options.coherence
                && contested
            {
                flags.push(Flag::Ambiguous);
            }
            if total > 0 && ambiguity >= options.unlike_ambiguity && cost_ratio >= options.unlike {
                flags.push(Flag::Unlike);
            }
            if disagreement >= options.disagreement {
                flags.push(Flag::Disagreeing);
            }
            ShapeTrust {
                ambiguity,
                coherence,
                overturned,
                cost_ratio,
                group,
                disagreement,
                flags,
                reason: String::new(),
            }
        })
        .collect()
}

/// Judges every shape of a run: the second solutions of its aligned pairs (on the shapes'
/// signals, averaged down to [`TrustOptions::coarse_points`], DTW with `step_penalty`), its
/// group, and its final maps' disagreement with their two-step routes; flags and reasons as
/// the module describes. `initial` holds the DTW maps (its pairs are the aligned ones),
/// `final_maps` the maps the run ended with.
///
/// # Complexity
/// One full rotation profile per aligned pair at the coarse resolution (O(C² log C), C the
/// coarse points), 16 two-step routes per final map (O(16 N) each), and one linear DTW at full
/// resolution per flagged shape for its reason.
pub fn assess_trust(
    shapes: &[PreparedShape],
    initial: &MapCollection,
    final_maps: &MapCollection,
    metrics: &[Metric],
    step_penalty: f64,
    options: &TrustOptions,
) -> Trust {
    let n = shapes.len();
    let full: Vec<Vec<[f64; 2]>> = shapes.iter().map(|s| samples(&s.signal)).collect();
    let coarse: Vec<Vec<[f64; 2]>> = full
        .iter()
        .map(|s| coarsen(s, options.coarse_points))
        .collect();
    let pairs: Vec<(usize, usize)> = initial.pairs().filter(|&(i, j)| i < j).collect();
    let solved: Vec<((usize, usize), usize, SecondSolution)> = pairs
        .par_iter()
        .map_init(
            || CyclicDtw::new().with_step_penalty(step_penalty),
            |dtw, &(i, j)| {
                let (a, b) = (&coarse[i], &coarse[j]);
                if a.is_empty() || b.is_empty() {
                    // Maps given without signals (`improve`): nothing to read.
                    let none = SecondSolution {
                        ratio: f64::INFINITY,
                        offset: 0.0,
                        excess: f64::INFINITY,
                    };
                    return ((i, j), 0, none);
                }
                let costs = dtw.rotation_costs(a, b);
                let points = a.len().max(b.len());
                let floor = step_penalty * points as f64;
                let (best, solution) = second_solution(&costs, floor, points, options.far);
                ((i, j), best, solution)
            },
        )
        .collect();
    let mut table = PairTable::new(n);
    let mut shifts = BTreeMap::new();
    for &((i, j), best, solution) in &solved {
        table.insert(i, j, solution);
        let back = SecondSolution {
            offset: (1.0 - solution.offset) % 1.0,
            ..solution
        };
        table.insert(j, i, back);
        shifts.insert((i, j), (best, solution));
    }
    let disagreements: PairTable<f64> =
        final_maps.par_map(|pair, _| route_disagreement(final_maps, metrics, pair, ROUTES));
    let mut moved = PairTable::new(n);
    for ((i, j), map) in final_maps.table().iter() {
        if let Some(dtw) = initial.get(i, j) {
            let points = map.len().min(dtw.len()) as u32;
            let distance = (0..points)
                .map(|p| metrics[j].distance(map.apply(p), dtw.apply(p)))
                .sum::<f64>()
                / points.max(1) as f64;
            moved.insert(i, j, distance);
        }
    }
    let mut trusts = judge(n, &table, &disagreements, &moved, options);
    // Reasons, with the landmark that would settle each ambiguity.
    let reasons: Vec<String> = (0..n)
        .into_par_iter()
        .map_init(
            || CyclicDtw::new().with_step_penalty(step_penalty),
            |dtw, i| {
                let trust = &trusts[i];
                if !trust.flagged() {
                    return String::new();
                }
                let partners = |j: usize| table.get(i, j).map(|s: &SecondSolution| s.ratio);
                let closest = (0..n)
                    .filter(|&j| j != i)
                    .filter(|&j| trust.flags[0] != Flag::GroupApart || trusts[j].group == 1)
                    .filter_map(|j| Some((j, partners(j)?)))
                    .filter(|(_, r)| r.is_finite())
                    .min_by(|a, b| a.1.total_cmp(&b.1));
                let settle = closest.and_then(|(j, _)| {
                    let (lo, hi) = (i.min(j), i.max(j));
                    let &(best, solution) = shifts.get(&(lo, hi))?;
                    let (a, b) = (&full[lo], &full[hi]);
                    let m = coarse[hi].len();
                    let second = (best as f64 + solution.offset * m as f64).round() as usize % m;
                    let shift = second * b.len() / m;
                    let (ab, ba) = dtw.align_at(a, b, shift).maps();
                    let alternative = if lo == i { ab } else { ba };
                    let current = initial.get(i, j)?;
                    settling_landmark(
                        &shapes[i].truth.landmarks,
                        current,
                        &alternative,
                        &metrics[j],
                    )
                });
                reason(trust, &trusts, closest.map(|c| c.1), settle, options)
            },
        )
        .collect();
    for (trust, reason) in trusts.iter_mut().zip(reasons) {
        trust.reason = reason;
    }
    let congruent =
        !solved.is_empty() && solved.iter().all(|(_, _, s)| s.excess <= CONGRUENT_EXCESS);
    Trust {
        shapes: trusts,
        pairs: table,
        disagreements,
        moved,
        congruent,
    }
}

/// The plain words for a flagged shape's flags.
fn reason(
    trust: &ShapeTrust,
    all: &[ShapeTrust],
    closest: Option<f64>,
    settle: Option<(String, f64)>,
    options: &TrustOptions,
) -> String {
    let settle_words = match &settle {
        Some((name, d)) => format!(
            "placing landmark {name} would settle it (the two solutions put it {d:.2} of the \
             outline apart)"
        ),
        None => "one landmark placed on it would settle it".to_string(),
    };
    let mut parts = Vec::new();
    for flag in &trust.flags {
        parts.push(match flag {
            Flag::Ambiguous => format!(
                "{:.0}% of its alignments have a second solution that costs at most {:.2}× the \
                 best{}, all turning it about the same way (a symmetry, or a part that looks like \
                 another part), and the optimization overturned {:.0}% of its maps; \
                 {settle_words}",
                100.0 * trust.ambiguity,
                options.second_solution,
                closest.map_or(String::new(), |r| format!(", one only {r:.2}×")),
                100.0 * trust.overturned,
            ),
            Flag::Unlike => format!(
                "its alignments cost {:.1}× the collection's typical one and {:.0}% of them have \
                 a second solution: a shape unlike the rest (a minority design), whose maps no \
                 cycle through similar shapes checks; {settle_words}",
                trust.cost_ratio,
                100.0 * trust.ambiguity,
            ),
            Flag::GroupApart => {
                let size = all.iter().filter(|s| s.group == trust.group).count();
                let rest = all.iter().filter(|s| s.group == 1).count();
                format!(
                    "one of a group of {size} shapes (group {}) that match each other, while \
                     their alignments to the {rest} shapes of group 1 have second solutions that \
                     turn the group one way: the group may be matched the wrong way round to \
                     the rest, as consistently (the optimization overturned {:.0}% of its maps); \
                     {settle_words}",
                    trust.group,
                    100.0 * trust.overturned,
                )
            }
            Flag::Disagreeing => format!(
                "its final maps disagree with the two-step routes by {:.3} of the outline \
                 (median), more than {:.3}",
                trust.disagreement, options.disagreement
            ),
        });
    }
    parts.join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_profile_with_two_valleys_has_a_close_second_solution() {
        // Two valleys half a turn apart, the second 1.2× the first above a floor of 10.
        let costs: Vec<f64> = (0..16)
            .map(|s| {
                let d = |c: usize| {
                    (s as f64 - c as f64)
                        .abs()
                        .min(16.0 - (s as f64 - c as f64).abs())
                };
                10.0 + (5.0 + d(3)).min(6.0 + d(11))
            })
            .collect();
        let (best, second) = second_solution(&costs, 10.0, 16, 0.2);
        assert_eq!(best, 3);
        assert!((second.ratio - 1.2).abs() < 1e-6, "{second:?}");
        assert_eq!(second.offset, 0.5);
        // One valley: no second solution far away.
        let single: Vec<f64> = (0..16).map(|s| 10.0 + (s as f64 - 3.0).abs()).collect();
        assert!(second_solution(&single, 10.0, 16, 0.2)
            .1
            .ratio
            .is_infinite());
        assert!((second.excess - 5.0 / 16.0).abs() < 1e-12);
    }

    #[test]
    fn turns_see_a_k_fold_symmetry() {
        let turns = |offsets: &[f64]| {
            let mut t = Turns::default();
            for &o in offsets {
                add_turn(&mut t, o);
            }
            t.coherence(4)
        };
        assert!((turns(&[0.5, 0.5, 0.5]) - 1.0).abs() < 1e-12);
        // A four-fold symmetry: each pair picks a quarter, a half or three quarters. At k = 1
        // they cancel; as four-fold turns they agree.
        let quarters = [0.25, 0.5, 0.75, 0.25, 0.5, 0.75];
        assert!((turns(&quarters) - 1.0).abs() < 1e-9);
        let mut one = Turns::default();
        for &o in &quarters {
            add_turn(&mut one, o);
        }
        assert!(one.coherence(1) < 0.35);
        // Offsets spread along the outline agree at no order.
        assert!(turns(&[0.21, 0.33, 0.47, 0.58, 0.69, 0.8]) < 0.8);
        assert_eq!(turns(&[]), 0.0);
    }

    /// Evidence for `n` shapes: every pair's second solution from `solution(i, j)` (seen from
    /// i; the offset turned round from j), no disagreement, and each final map moved
    /// `moved(i, j)` from its DTW map.
    fn evidence(
        n: usize,
        solution: impl Fn(usize, usize) -> SecondSolution,
        moved: impl Fn(usize, usize) -> f64,
    ) -> (PairTable<SecondSolution>, PairTable<f64>, PairTable<f64>) {
        let (mut pairs, mut disagreements, mut distances) =
            (PairTable::new(n), PairTable::new(n), PairTable::new(n));
        for i in 0..n {
            for j in (0..n).filter(|&j| j != i) {
                let s = solution(i.min(j), i.max(j));
                let offset = if i < j {
                    s.offset
                } else {
                    (1.0 - s.offset) % 1.0
                };
                pairs.insert(i, j, SecondSolution { offset, ..s });
                disagreements.insert(i, j, 0.0);
                distances.insert(i, j, moved(i, j));
            }
        }
        (pairs, disagreements, distances)
    }

    #[test]
    fn an_ambiguous_shape_is_flagged_only_where_its_maps_were_overturned() {
        let half_turn = |_, _| SecondSolution {
            ratio: 1.1,
            offset: 0.5,
            excess: 1.0,
        };
        let options = TrustOptions::default();
        // Every pair ambiguous, every DTW map kept: ambiguous, but nothing conflicts.
        let (pairs, dis, moved) = evidence(8, half_turn, |_, _| 0.0);
        let kept = judge(8, &pairs, &dis, &moved, &options);
        assert!(kept
            .iter()
            .all(|t| t.ambiguity == 1.0 && t.coherence > 0.99 && !t.flagged()));
        // Shape 0's maps overturned: 14 of its 14 maps, 2 of every other shape's 14.
        let touches_0 = |i: usize, j: usize| if i == 0 || j == 0 { 0.5 } else { 0.0 };
        let (pairs, dis, moved) = evidence(8, half_turn, touches_0);
        let judged = judge(8, &pairs, &dis, &moved, &options);
        assert_eq!(judged[0].flags, vec![Flag::Ambiguous]);
        assert_eq!(judged[0].overturned, 1.0);
        for t in &judged[1..] {
            assert!((t.overturned - 2.0 / 14.0).abs() < 1e-12);
            assert!(!t.flagged(), "{t:?}");
        }
        // With no contested share required, every ambiguous shape is flagged.
        let all = judge(
            8,
            &pairs,
            &dis,
            &moved,
            &options.clone().with_contested(0.0),
        );
        assert!(all.iter().all(|t| t.flags == vec![Flag::Ambiguous]));
    }

    #[test]
    fn a_costly_ambiguous_shape_is_unlike_the_rest() {
        // Shapes 0-6 match each other well and unambiguously; shape 7 matches each of them at
        // three times the cost, with second solutions scattered along the outline.
        let solution = |i: usize, j: usize| {
            if j == 7 {
                SecondSolution {
                    ratio: 1.05,
                    offset: 0.2 + 0.085 * i as f64,
                    excess: 3.0,
                }
            } else {
                SecondSolution {
                    ratio: f64::INFINITY,
                    offset: 0.0,
                    excess: 1.0,
                }
            }
        };
        let (pairs, dis, moved) = evidence(8, solution, |_, _| 0.0);
        let judged = judge(8, &pairs, &dis, &moved, &TrustOptions::default());
        assert_eq!(judged[7].flags, vec![Flag::Unlike]);
        assert!((judged[7].cost_ratio - 3.0).abs() < 1e-12);
        assert_eq!(judged[7].ambiguity, 1.0);
        for t in &judged[..7] {
            assert!(!t.flagged(), "{t:?}");
            assert_eq!(t.cost_ratio, 1.0);
        }
        // As costly but unambiguous: nothing to flag.
        let clear = |i: usize, j: usize| SecondSolution {
            ratio: f64::INFINITY,
            ..solution(i, j)
        };
        let (pairs, dis, moved) = evidence(8, clear, |_, _| 0.0);
        let judged = judge(8, &pairs, &dis, &moved, &TrustOptions::default());
        assert!(judged.iter().all(|t| !t.flagged()));
    }

    #[test]
    fn coarsening_averages_runs() {
        let v: Vec<[f64; 2]> = (0..8).map(|k| [k as f64, 1.0]).collect();
        assert_eq!(
            coarsen(&v, 4),
            vec![[0.5, 1.0], [2.5, 1.0], [4.5, 1.0], [6.5, 1.0]]
        );
        assert_eq!(coarsen(&v, 16), v);
    }

    #[test]
    fn the_settling_landmark_is_the_one_moved_most() {
        let landmarks: BTreeMap<String, u32> =
            [("nose".to_string(), 0), ("tail".to_string(), 4)].into();
        let id = ContourMap::identity(8);
        // Point 0 goes to 0 or 4 (half a turn), point 4 to 4 or 5.
        let other = ContourMap::new(vec![4, 1, 2, 3, 5, 5, 6, 7]);
        let metric = Metric::Uniform { len: 8 };
        assert_eq!(
            settling_landmark(&landmarks, &id, &other, &metric),
            Some(("nose".to_string(), 0.5))
        );
        assert_eq!(
            settling_landmark(&BTreeMap::new(), &id, &other, &metric),
            None
        );
    }
}

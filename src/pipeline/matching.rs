//! The matching stage: which pairs to align, and their DTW maps under the chosen front end.

use super::PreparedShape;
use crate::dtw::{align_pairs, align_pairs_anchored, all_pairs, AnchorOrder, PairwiseMaps};
use crate::elastic::refine_pairs;
use crate::features::{Features, Signal, TurningSample};
use crate::front_end::{choose_front_end, self_ambiguous_share, Candidate, FrontEnd};
use crate::planar_fit::mean_warp_residual;
use crate::{AlignOptions, Error, MapCollection, PairTable, Progress, Refine, Result};
use nalgebra::Point2;

/// The pairs (i < j) a run aligns: every pair, or, with `neighbors` K, the graph that joins each
/// shape with its K nearest neighbours under a cheap descriptor (the magnitudes of the outline's first Fourier coefficients,
/// which do not depend on pose, size or start point), so a
/// collection of n shapes needs about n·K alignments instead of n²/2. K ≥ n − 1 is every pair.
pub fn neighbor_pairs(shapes: &[PreparedShape], neighbors: Option<usize>) -> Vec<(usize, usize)> {
    let n = shapes.len();
    match neighbors {
        Some(k) if k + 1 < n => {
            let descriptors: Vec<crate::neighbors::Descriptor> = shapes
                .iter()
                .map(|s| crate::neighbors::descriptor(&s.shape))
                .collect();
            crate::neighbors::neighbor_graph(&descriptors, k)
        }
        _ => all_pairs(n),
    }
}

/// The maps of a collection's aligned pairs (DTW's, refined under [`Refine::Elastic`]) and
/// the front end they came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Matching {
    /// m_ij and m_ji for every aligned pair {i, j}.
    pub maps: MapCollection,
    /// Each aligned pair's DTW cost, the same both ways.
    pub costs: PairTable<f64>,
    /// The front end whose maps these are, and under [`Features::Auto`] every candidate's
    /// score.
    pub front_end: FrontEnd,
    /// Under [`Refine::Elastic`], each aligned pair's elastic distance after the refinement
    /// ([`crate::ElasticAlignment::cost`], the same both ways; NaN for a pair whose maps could
    /// not be refined and were kept); `None` without refinement.
    pub elastic_costs: Option<PairTable<f64>>,
    /// Under [`Refine::Elastic`], whether each aligned pair's maps are the refined ones
    /// ([`crate::Refinement::refined`]); `None` without refinement.
    pub refined: Option<PairTable<bool>>,
}

/// Aligns the unordered `pairs` (i < j) of `shapes` by exact cyclic DTW, in parallel.
///
/// With [`AlignOptions::anchors`], each pair that shares anchors (landmarks of those names on
/// both shapes, as [`crate::Truth::landmarks`] placed them) is aligned through them
/// ([`crate::dtw::align_pairs_anchored`]), under every front end tried.
///
/// With a given [`AlignOptions::features`] the shapes' own signals are aligned. Under
/// [`Features::Auto`] the pairs (up to [`AlignOptions::auto_sample`] of them; past that, a
/// fixed random sample of that many) are aligned once per candidate of
/// [`Features::CANDIDATES`] (the signals computed from the shapes), each candidate's maps are
/// scored by their mean warp residual ([`crate::front_end::warp_residual`]), the choice rule
/// ([`crate::front_end`]) picks one, the pairs left out of the sample are aligned with it,
/// and the shapes take that front end's signals. Under
/// [`Refine::Elastic`] the chosen maps are then refined ([`refine_pairs`] with
/// [`AlignOptions::elastic`]): the front end is chosen on the DTW maps.
///
/// # Errors
/// [`Error::InvalidOption`] for options that fail [`AlignOptions::validate`];
/// [`Error::InvalidMaps`] for a pair that is not of two distinct shapes `i < j` of `shapes`;
/// [`Error::InvalidOption`] for an anchor that no shape carries; [`Error::Anchors`] for a pair
/// whose shared anchors lie in different cyclic orders on its two outlines;
/// [`Error::Cancelled`] when `progress` asks to stop ([`Progress::cancelled`], polled between
/// pairs).
///
/// # Complexity
/// One cyclic alignment per scored pair and candidate and per other pair
/// ([`crate::dtw::align_cyclic`]), plus
/// O(pairs · N) for the scores, plus one [`crate::refine_pair`] per pair under
/// [`Refine::Elastic`]. The result does not depend on the number of threads.
pub fn match_pairs(
    shapes: &mut [PreparedShape],
    pairs: &[(usize, usize)],
    options: &AlignOptions,
    progress: &dyn Progress,
) -> Result<Matching> {
    options.validate()?;
    let n = shapes.len();
    if let Some(&(i, j)) = pairs.iter().find(|&&(i, j)| !(i < j && j < n)) {
        return Err(Error::InvalidMaps(format!(
            "pair ({i}, {j}) is not two shapes i < j among {n}"
        )));
    }
    let anchors = anchor_points(shapes, &options.anchors)?;
    let anchors = anchors.as_deref();
    let candidates: &[Features] = match options.features {
        Features::Auto => &Features::CANDIDATES,
        _ => &[],
    };
    let (scored_pairs, rest) = if candidates.is_empty() {
        (Vec::new(), pairs.to_vec())
    } else {
        auto_sample(pairs, options.auto_sample)
    };
    let what = match candidates.len() {
        0 => format!("pairwise DTW ({} pairs)", pairs.len()),
        c if rest.is_empty() => format!("pairwise DTW ({c} front ends × {} pairs)", pairs.len()),
        c => format!(
            "pairwise DTW ({c} front ends × {} pairs, then {} pairs)",
            scored_pairs.len(),
            rest.len()
        ),
    };
    progress.start(
        &what,
        (scored_pairs.len() * candidates.len() + rest.len()) as u64,
    );
    let matching = if candidates.is_empty() {
        let signals: Vec<&Signal> = shapes.iter().map(|s| &s.signal).collect();
        let PairwiseMaps { maps, costs } =
            align_signals(&signals, anchors, pairs, options, progress)
                .map_err(|e| order_error(shapes, options, e))?;
        if progress.cancelled() {
            progress.finish();
            return Err(Error::Cancelled);
        }
        Matching {
            maps,
            costs,
            front_end: FrontEnd {
                features: options.features,
                candidates: Vec::new(),
                self_ambiguous: 0.0,
                scored_pairs: 0,
            },
            elastic_costs: None,
            refined: None,
        }
    } else {
        let points: Vec<&[Point2<f64>]> =
            shapes.iter().map(|s| s.shape.points.as_slice()).collect();
        // `pairs` aligned on `signals`, unless asked to stop.
        let align = |signals: &[Signal], pairs: &[Pair]| -> Result<PairwiseMaps> {
            let borrowed: Vec<&Signal> = signals.iter().collect();
            let maps = align_signals(&borrowed, anchors, pairs, options, progress)
                .map_err(|e| order_error(shapes, options, e))?;
            if progress.cancelled() {
                progress.finish();
                return Err(Error::Cancelled);
            }
            Ok(maps)
        };
        let mut scored: Vec<(Candidate, PairwiseMaps, Vec<Signal>)> = Vec::new();
        for &features in candidates {
            let signals: Vec<Signal> = shapes
                .iter()
                .map(|s| Signal::of(&s.shape, features, options.smoothing))
                .collect();
            let maps = align(&signals, &scored_pairs)?;
            let residual = mean_warp_residual(&points, &maps.maps);
            scored.push((Candidate { features, residual }, maps, signals));
        }
        let scores: Vec<Candidate> = scored.iter().map(|(c, _, _)| *c).collect();
        // Where most shapes are their own near twins, the residual cannot see which twin a map
        // took: curvature's own signals judge the symmetry, and curvature is kept.
        let curvature: Vec<&Signal> = scored[0].2.iter().collect();
        let self_ambiguous = self_ambiguous_share(&curvature, pairs, options.step_penalty);
        let chosen = choose_front_end(&scores, self_ambiguous);
        let at = scores.iter().position(|c| c.features == chosen);
        let (_, mut maps, signals) = scored.swap_remove(at.expect("the choice is a candidate"));
        if !rest.is_empty() {
            let others = align(&signals, &rest)?;
            for ((i, j), map) in others.maps.table().iter() {
                maps.maps.insert(i, j, map.clone())?;
            }
            for ((i, j), &cost) in others.costs.iter() {
                maps.costs.insert(i, j, cost);
            }
        }
        for (shape, signal) in shapes.iter_mut().zip(signals) {
            shape.signal = signal;
        }
        Matching {
            maps: maps.maps,
            costs: maps.costs,
            front_end: FrontEnd {
                features: chosen,
                candidates: scores,
                self_ambiguous,
                scored_pairs: scored_pairs.len(),
            },
            elastic_costs: None,
            refined: None,
        }
    };
    progress.finish();
    Ok(match options.refine {
        Refine::None => matching,
        Refine::Elastic => refine(shapes, matching, options, progress),
    })
}

/// The default [`AlignOptions::auto_sample`]: past this many pairs, [`Features::Auto`] scores
/// its candidates on the maps of a fixed random sample of this many pairs ([`auto_sample`])
/// and aligns the others with the chosen front end only, instead of every pair under every
/// candidate: at 138,375 pairs (10,400 shapes, `--neighbors 20`) that is 178,375
/// alignments instead of 415,125 (docs/performance.md). The choice compares the candidates'
/// mean residuals with a 15% margin ([`crate::front_end::SWITCH_MARGIN`]); a mean over 20,000
/// maps of one collection estimates its graph's mean far more closely than that.
pub const AUTO_SAMPLE: usize = 20_000;

/// Two shapes `(i, j)`, `i < j`.
type Pair = (usize, usize);

/// `pairs` split into a fixed random sample of `count` of them, drawn from a seed (the same
/// sample on every run of the same pairs), and the others, each in the order of `pairs`; all
/// in the sample when there are at most `count`.
pub fn auto_sample(pairs: &[Pair], count: usize) -> (Vec<Pair>, Vec<Pair>) {
    if pairs.len() <= count {
        return (pairs.to_vec(), Vec::new());
    }
    let mut state = 0xF0E7_A570_5A3E_u64 ^ pairs.len() as u64;
    let mut chosen = vec![false; pairs.len()];
    let mut left = count;
    while left > 0 {
        let k = (super::splitmix64(&mut state) % pairs.len() as u64) as usize;
        if !chosen[k] {
            chosen[k] = true;
            left -= 1;
        }
    }
    let (sample, rest): (Vec<_>, Vec<_>) = pairs.iter().zip(&chosen).partition(|(_, &c)| c);
    let strip = |v: Vec<(&Pair, &bool)>| v.into_iter().map(|(&p, _)| p).collect();
    (strip(sample), strip(rest))
}

/// The elastic refinement of a matching's maps.
fn refine(
    shapes: &[PreparedShape],
    matching: Matching,
    options: &AlignOptions,
    progress: &dyn Progress,
) -> Matching {
    let points: Vec<&[Point2<f64>]> = shapes.iter().map(|s| s.shape.points.as_slice()).collect();
    progress.start(
        &format!("elastic refinement ({} pairs)", matching.maps.len() / 2),
        (matching.maps.len() / 2) as u64,
    );
    let refinement = refine_pairs(&points, &matching.maps, &options.elastic, progress);
    progress.finish();
    Matching {
        maps: refinement.maps,
        elastic_costs: Some(refinement.costs),
        refined: Some(refinement.refined),
        ..matching
    }
}

/// Where each anchor of `names` falls on each shape (`None` where a shape lacks it); `None`
/// without anchors.
///
/// # Errors
/// [`Error::InvalidOption`] for an anchor that no shape carries.
fn anchor_points(
    shapes: &[PreparedShape],
    names: &[String],
) -> Result<Option<Vec<Vec<Option<u32>>>>> {
    if names.is_empty() {
        return Ok(None);
    }
    if let Some(missing) = names
        .iter()
        .find(|name| !shapes.iter().any(|s| s.truth.landmarks.contains_key(*name)))
    {
        return Err(Error::InvalidOption {
            option: "AlignOptions::anchors",
            reason: format!("no shape has a landmark named {missing:?} (NAME.landmarks.csv)"),
        });
    }
    Ok(Some(
        shapes
            .iter()
            .map(|s| {
                names
                    .iter()
                    .map(|name| s.truth.landmarks.get(name).copied())
                    .collect()
            })
            .collect(),
    ))
}

/// An [`AnchorOrder`] in the user's words: both shapes' files and the anchors' names.
fn order_error(shapes: &[PreparedShape], options: &AlignOptions, order: AnchorOrder) -> Error {
    let file = |k: usize| {
        let shape = &shapes[k];
        if shape.source.as_os_str().is_empty() {
            std::path::PathBuf::from(&shape.name)
        } else {
            shape.source.clone()
        }
    };
    let names: Vec<&str> = order
        .anchors
        .iter()
        .map(|&k| options.anchors[k].as_str())
        .collect();
    let (i, j) = order.pair;
    let orientation = if options.reflections {
        ", in either orientation"
    } else {
        ""
    };
    Error::Anchors {
        first: file(i),
        second: file(j),
        problem: format!(
            "anchors {} lie in a different order along the two outlines{orientation}, so no \
             correspondence can keep them all; check these landmarks, or anchor fewer of them",
            names.join(", ")
        ),
    }
}

/// Pairwise DTW of one kind of signal (every shape's must be of the same kind), through the
/// shapes' shared `anchors` when given.
fn align_signals(
    signals: &[&Signal],
    anchors: Option<&[Vec<Option<u32>>]>,
    pairs: &[(usize, usize)],
    options: &AlignOptions,
    progress: &dyn Progress,
) -> std::result::Result<PairwiseMaps, AnchorOrder> {
    fn go<S: crate::dtw::Sample>(
        signals: &[Vec<S>],
        anchors: Option<&[Vec<Option<u32>>]>,
        pairs: &[(usize, usize)],
        options: &AlignOptions,
        progress: &dyn Progress,
    ) -> std::result::Result<PairwiseMaps, AnchorOrder> {
        match anchors {
            None => Ok(align_pairs(signals, pairs, options, progress)),
            Some(anchors) => align_pairs_anchored(signals, anchors, pairs, options, progress),
        }
    }
    let scalar: Option<Vec<Vec<f64>>> = signals
        .iter()
        .map(|s| s.as_curvature().map(<[f64]>::to_vec))
        .collect();
    let turning: Option<Vec<Vec<TurningSample>>> = signals
        .iter()
        .map(|s| s.as_turning().map(<[TurningSample]>::to_vec))
        .collect();
    match (scalar, turning) {
        (Some(signals), _) => go(&signals, anchors, pairs, options, progress),
        (None, Some(signals)) => go(&signals, anchors, pairs, options, progress),
        (None, None) => {
            let signals: Vec<_> = signals.iter().map(|s| s.to_multi_scale()).collect();
            go(&signals, anchors, pairs, options, progress)
        }
    }
}

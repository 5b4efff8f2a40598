//! Cyclic DTW between many pairs of signals, in parallel: a collection's pairwise maps.

use super::{CyclicDtw, Sample};
use crate::{AlignOptions, ContourMap, MapCollection, PairTable, Progress};
use rayon::prelude::*;

/// The maps between the aligned pairs of a collection and the cost of each alignment.
#[derive(Debug, Clone, PartialEq)]
pub struct PairwiseMaps {
    /// m_ij and m_ji for every aligned pair {i, j}.
    pub maps: MapCollection,
    /// The alignment cost of each aligned pair, the same both ways.
    pub costs: PairTable<f64>,
}

/// Cyclic DTW between the given unordered `pairs` (i < j) of `signals`, in parallel, with
/// [`AlignOptions::step_penalty`] and [`AlignOptions::reflections`] (the other options are the
/// caller's business: the signals are already computed).
///
/// Each pair {i, j} is aligned once with `signals[i]` fixed and `signals[j]` rotated, and both
/// m_ij and m_ji come from that one path ([`super::Alignment::maps`]). With reflections, each
/// target's mirror image is aligned too and the cheaper orientation kept (straight wins ties):
/// a mirrored outline, re-oriented counter-clockwise, runs backwards with the same curvature,
/// so its signal is the target's read in reverse (each sample [`Sample::mirrored`]), and a
/// path found against it is turned back into indices of the target, giving an
/// orientation-reversing map. Pairs not listed get no map and no cost. `progress` advances by
/// one per pair; once it reports [`Progress::cancelled`], the pairs not yet started are left
/// without a map (the caller, seeing the cancellation, discards the result:
/// [`crate::match_pairs`] returns [`crate::Error::Cancelled`]).
///
/// # Panics
/// When a pair is not of two distinct shapes with `i < j < signals.len()`.
///
/// # Complexity
/// One cyclic alignment per pair (two with reflections), see [`super::align_cyclic`]. The
/// result does not depend on the number of threads.
pub fn align_pairs<S: Sample>(
    signals: &[Vec<S>],
    pairs: &[(usize, usize)],
    options: &AlignOptions,
    progress: &dyn Progress,
) -> PairwiseMaps {
    let n = signals.len();
    assert!(
        pairs.iter().all(|&(i, j)| i < j && j < n),
        "pairs (i, j) with i < j < n"
    );
    let aligned: Vec<_> = pairs
        .par_iter()
        .map_init(
            || CyclicDtw::new().with_step_penalty(options.step_penalty),
            |dtw, &(i, j)| {
                if progress.cancelled() {
                    return None;
                }
                let straight = dtw.align(&signals[i], &signals[j]);
                let best = if options.reflections {
                    let reversed: Vec<S> = signals[j].iter().rev().map(|s| s.mirrored()).collect();
                    let mirrored = dtw.align(&signals[i], &reversed);
                    if mirrored.cost < straight.cost {
                        let (forward, backward) = mirrored.maps();
                        let m = signals[j].len() as u32;
                        let forward =
                            ContourMap::new(forward.image().iter().map(|&q| m - 1 - q).collect());
                        let backward =
                            ContourMap::new((0..m).map(|q| backward.apply(m - 1 - q)).collect());
                        (mirrored.cost, (forward, backward))
                    } else {
                        (straight.cost, straight.maps())
                    }
                } else {
                    (straight.cost, straight.maps())
                };
                progress.advance(1);
                Some(best)
            },
        )
        .collect();
    let mut maps = MapCollection::new(signals.iter().map(Vec::len).collect());
    let mut costs = PairTable::new(n);
    for (&(i, j), (cost, (forward, backward))) in pairs
        .iter()
        .zip(aligned)
        .filter_map(|(pair, best)| Some((pair, best?)))
    {
        costs.insert(i, j, cost);
        costs.insert(j, i, cost);
        maps.insert(i, j, forward)
            .expect("an alignment's maps fit its shapes");
        maps.insert(j, i, backward)
            .expect("an alignment's maps fit its shapes");
    }
    PairwiseMaps { maps, costs }
}

/// Every unordered pair (i, j), i < j, of `n` shapes, in order.
pub fn all_pairs(n: usize) -> Vec<(usize, usize)> {
    (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::NoProgress;

    fn aligned(signals: &[Vec<f64>], reflections: bool) -> PairwiseMaps {
        let options = AlignOptions::default()
            .with_step_penalty(0.0)
            .with_reflections(reflections);
        align_pairs(signals, &all_pairs(signals.len()), &options, &NoProgress)
    }

    #[test]
    fn reflections_find_mirror_images_and_compose_to_straight() {
        // b is a read backwards: with reflections the map is orientation-reversing and exact.
        let a = vec![0.0, 1.0, 5.0, 2.0, 3.0, 7.0, 4.0];
        let b: Vec<f64> = a.iter().rev().copied().collect();
        let c = a.clone();
        let p = aligned(&[a.clone(), b, c], true);
        assert_eq!(p.costs[(0, 1)], 0.0);
        let ab = p.maps.get(0, 1).unwrap();
        for i in 0..7u32 {
            assert_eq!(ab.apply(i), 6 - i);
        }
        assert!(!ab.preserves_orientation(7));
        // mirror ∘ mirror = straight: a → b → c is the identity, like the direct a → c.
        let abc = p.maps.compose_path(&[0, 1, 2]).unwrap();
        assert!(abc.is_identity());
        assert!(p.maps.get(0, 2).unwrap().is_identity());
        assert!(p.maps.compose_path(&[0, 1, 0]).unwrap().is_identity());
        // Without reflections the same pair costs more.
        let plain = aligned(&[a.clone(), a.iter().rev().copied().collect(), a], false);
        assert!(plain.costs[(0, 1)] > 0.0);
    }

    #[test]
    fn every_ordered_pair_gets_a_map_and_the_cost_both_ways() {
        let signals = vec![
            vec![0.0, 1.0, 3.0, 1.0],
            vec![3.0, 1.0, 0.0, 1.0, 0.5],
            vec![1.0, 0.0, 2.0],
        ];
        let p = aligned(&signals, false);
        assert!(p.maps.is_complete());
        assert_eq!(p.costs[(0, 1)], p.costs[(1, 0)]);
        assert_eq!(p.maps.get(1, 0).unwrap().len(), 5);
        // A sparse graph leaves the other pairs out.
        let options = AlignOptions::default();
        let sparse = align_pairs(&signals, &[(0, 2)], &options, &NoProgress);
        assert_eq!(sparse.maps.pairs().collect::<Vec<_>>(), [(0, 2), (2, 0)]);
        assert_eq!(sparse.costs.get(0, 1), None);
    }
}

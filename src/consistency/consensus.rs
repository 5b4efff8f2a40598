//! A check on Algorithm 1's reroutes: keep a composed map only when it agrees better than the
//! map it replaces with what the rest of the collection says about the pair.
//!
//! The LP spreads blame over every edge of an inconsistent triangle, and with DTW maps every
//! triangle carries some discretisation noise, so shortest paths also reroute maps that were
//! already right; the composition then adds the noise of every step it takes. The two-step
//! routes i → k → j are n − 2 independent opinions on the pair (i, j): the median of a
//! candidate's distance to them is small for a right map whenever most routes are right, and
//! is not moved by the few wrong ones. A reroute is kept only when it lowers that median.

use crate::{ContourMap, MapCollection, Metric, PairTable};
use rayon::prelude::*;

/// The median, over the shapes k other than i and j that have maps i → k and k → j (all of
/// them in a complete collection), of the mean distance on shape j between `map`'s image of
/// each point of shape i and that point sent through m_kj ∘ m_ik; 0 when there is no such k.
pub fn disagreement(
    maps: &MapCollection,
    metrics: &[Metric],
    (i, j): (usize, usize),
    map: &ContourMap,
) -> f64 {
    let metric = &metrics[j];
    let points = maps.size(i) as u32;
    // The shapes k that i has a map to, increasing: for a sparse graph only its neighbours.
    let mut distances: Vec<f64> = maps
        .table()
        .row(i)
        .filter(|&(k, _)| k != j)
        .filter_map(|(k, ik)| Some((ik, maps.get(k, j)?)))
        .map(|(ik, kj)| {
            (0..points)
                .map(|p| metric.distance(map.apply(p), kj.apply(ik.apply(p))))
                .sum::<f64>()
                / points as f64
        })
        .collect();
    if distances.is_empty() {
        return 0.0;
    }
    distances.sort_by(f64::total_cmp);
    let mid = distances.len() / 2;
    if distances.len() % 2 == 1 {
        distances[mid]
    } else {
        0.5 * (distances[mid - 1] + distances[mid])
    }
}

/// [`disagreement`] of every map of `maps` with the collection's own two-step routes. A map that most routes
/// contradict is likely wrong, so this is a confidence per map that needs no ground truth.
///
/// # Complexity
/// 2 N map lookups per map and shape that both its shapes have a map with (n − 2 in a
/// complete collection, at most the degree of a sparse graph), in parallel: O(E · degree · N).
/// The result does not depend on the thread count.
pub fn disagreements(maps: &MapCollection, metrics: &[Metric]) -> PairTable<f64> {
    maps.par_map(|pair, map| disagreement(maps, metrics, pair, map))
}

/// The pairs of `next` whose map differs from `current`'s and agrees worse (or no better) with
/// `current`'s two-step routes than the map it replaces: the reroutes to undo.
///
/// # Complexity
/// 2 N map lookups per changed pair and common neighbour, twice, in parallel; the result does
/// not depend on the thread count.
pub fn rejected_reroutes(
    current: &MapCollection,
    next: &MapCollection,
    metrics: &[Metric],
) -> Vec<(usize, usize)> {
    let changed: Vec<(usize, usize)> = current
        .pairs()
        .filter(|&(i, j)| current.get(i, j) != next.get(i, j))
        .collect();
    changed
        .par_iter()
        .filter(|&&pair| {
            let old = current.get(pair.0, pair.1).expect("pair has a map");
            let new = next.get(pair.0, pair.1).expect("pair has a map");
            disagreement(current, metrics, pair, new) >= disagreement(current, metrics, pair, old)
        })
        .copied()
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Four shapes of `len` points, every map the identity except m_01, shifted by `shift`.
    fn identities_but_one(len: usize, shift: u32) -> MapCollection {
        let mut maps = MapCollection::new(vec![len; 4]);
        for i in 0..4 {
            for j in 0..4 {
                if i != j {
                    maps.insert(i, j, ContourMap::identity(len)).unwrap();
                }
            }
        }
        let shifted = ContourMap::new((0..len as u32).map(|p| (p + shift) % len as u32).collect());
        maps.insert(0, 1, shifted).unwrap();
        maps
    }

    #[test]
    fn disagreement_is_the_median_route_distance() {
        let maps = identities_but_one(8, 2);
        let metrics = vec![Metric::Uniform { len: 8 }; 4];
        // Routes 0 → 2 → 1 and 0 → 3 → 1 are the identity; the shifted map is 2/8 off both.
        let bad = maps.get(0, 1).unwrap().clone();
        assert_eq!(disagreement(&maps, &metrics, (0, 1), &bad), 0.25);
        assert_eq!(
            disagreement(&maps, &metrics, (0, 1), &ContourMap::identity(8)),
            0.0
        );
    }

    #[test]
    fn every_map_gets_its_disagreement() {
        let maps = identities_but_one(8, 2);
        let metrics = vec![Metric::Uniform { len: 8 }; 4];
        let d = disagreements(&maps, &metrics);
        assert_eq!(d.len(), 12);
        // m_01 is 2/8 off both routes; every other map agrees with the median of its routes
        // (m_02 has routes 0 → 1 → 2, off, and 0 → 3 → 2, exact: median 1/8).
        assert_eq!(d[(0, 1)], 0.25);
        assert_eq!(d[(0, 2)], 0.125);
        assert_eq!(d[(1, 0)], 0.0);
        assert_eq!(d.get(0, 0), None);
    }

    #[test]
    fn only_reroutes_that_agree_better_survive() {
        let current = identities_but_one(8, 2);
        let metrics = vec![Metric::Uniform { len: 8 }; 4];
        // Repairing m_01 agrees better; breaking m_23 agrees worse.
        let mut next = current.clone();
        next.insert(0, 1, ContourMap::identity(8)).unwrap();
        let broken = ContourMap::new((0..8).map(|p| (p + 1) % 8).collect());
        next.insert(2, 3, broken).unwrap();
        assert_eq!(rejected_reroutes(&current, &next, &metrics), vec![(2, 3)]);
    }
}

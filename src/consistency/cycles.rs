//! 3-cycle costs C_γ: how far going around a triangle of maps lands from where it started.

use crate::{MapCollection, Metric};
use rayon::prelude::*;

/// The cost C_γ of one triangle {i, j, k} of shapes, i < j < k.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriangleCost {
    /// The three shapes, in increasing order.
    pub shapes: [usize; 3],
    /// max of E_cons over the 3 starting shapes and 2 orientations.
    pub cost: f64,
}

/// E_cons of the cycle `cycle[0] → cycle[1] → … → cycle[0]`: the mean, over the points p of
/// the first shape, of d(p, m_γ(p)) on that shape.
///
/// # Panics
/// When a map of the cycle is missing or `cycle` is empty.
pub fn cycle_error(maps: &MapCollection, metrics: &[Metric], cycle: &[usize]) -> f64 {
    let start = cycle[0];
    let steps: Vec<_> = (0..cycle.len())
        .map(|t| {
            maps.get(cycle[t], cycle[(t + 1) % cycle.len()])
                .expect("every map of a cycle exists")
        })
        .collect();
    let metric = &metrics[start];
    let total: f64 = (0..maps.size(start) as u32)
        .map(|p| metric.distance(p, steps.iter().fold(p, |q, m| m.apply(q))))
        .sum();
    total / maps.size(start) as f64
}

/// C_γ for the triangle {i, j, k}: the largest cycle error over its six directed 3-cycles
/// (discrete maps are not exact inverses, so both orientations count).
///
/// The same values, bit for bit, as [`cycle_error`] of each cycle, without its per-cycle
/// allocation and generic walk: this runs n³/6 · 6 · N times per round.
pub fn triangle_cost(maps: &MapCollection, metrics: &[Metric], [i, j, k]: [usize; 3]) -> f64 {
    let map = |a: usize, b: usize| {
        maps.get(a, b)
            .expect("every map of a triangle exists")
            .image()
    };
    let (ij, jk, ki) = (map(i, j), map(j, k), map(k, i));
    let (ik, kj, ji) = (map(i, k), map(k, j), map(j, i));
    [
        (i, [ij, jk, ki]),
        (j, [jk, ki, ij]),
        (k, [ki, ij, jk]),
        (i, [ik, kj, ji]),
        (k, [kj, ji, ik]),
        (j, [ji, ik, kj]),
    ]
    .iter()
    .map(|&(start, [first, second, third])| {
        let back = |p: usize| third[second[first[p] as usize] as usize];
        let points = first.len();
        let metric = &metrics[start];
        let total: f64 = (0..points)
            .map(|p| metric.distance(p as u32, back(p)))
            .sum();
        total / points as f64
    })
    .fold(0.0, f64::max)
}

/// The triangles {i, j, k}, i < j < k, whose six maps exist, in lexicographic order: from the
/// adjacency lists of the map graph, so a sparse graph costs its own triangles, not n³/6.
pub fn triangles(maps: &MapCollection) -> Vec<[usize; 3]> {
    let n = maps.shape_count();
    let has = |a: usize, b: usize| maps.get(a, b).is_some() && maps.get(b, a).is_some();
    // later[i]: the shapes after i that i has both maps with, increasing (read off i's row,
    // so O(E log E) in all, not n²).
    let later: Vec<Vec<usize>> = (0..n)
        .map(|i| {
            maps.table()
                .row(i)
                .map(|(j, _)| j)
                .filter(|&j| j > i && has(i, j))
                .collect()
        })
        .collect();
    let mut out = Vec::new();
    for (i, after_i) in later.iter().enumerate() {
        for (a, &j) in after_i.iter().enumerate() {
            out.extend(
                after_i[a + 1..]
                    .iter()
                    .filter(|&&k| has(j, k))
                    .map(|&k| [i, j, k]),
            );
        }
    }
    out
}

/// C_γ for every triangle whose six maps exist ([`triangles`]), in lexicographic order of
/// (i, j, k), computed in parallel (the order and values do not depend on the thread count).
///
/// # Complexity
/// 6 · N gathers per triangle, n³/6 triangles for a complete collection.
pub fn triangle_costs(maps: &MapCollection, metrics: &[Metric]) -> Vec<TriangleCost> {
    triangles(maps)
        .par_iter()
        .map(|&shapes| TriangleCost {
            shapes,
            cost: triangle_cost(maps, metrics, shapes),
        })
        .collect()
}

/// The collection's consistency: the mean C_γ over `triangles` (0 when there are none).
pub fn mean_cost(triangles: &[TriangleCost]) -> f64 {
    if triangles.is_empty() {
        return 0.0;
    }
    triangles.iter().map(|t| t.cost).sum::<f64>() / triangles.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ContourMap;

    #[test]
    fn triangle_cost_is_the_largest_cycle_error_bit_for_bit() {
        // Pseudo-random maps between shapes of different sizes, one with an arc-length metric.
        let sizes = [7usize, 9, 12];
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        let mut next = move |m: usize| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % m as u64) as u32
        };
        let mut maps = MapCollection::new(sizes.to_vec());
        for a in 0..3 {
            for b in (0..3).filter(|&b| b != a) {
                let image = (0..sizes[a]).map(|_| next(sizes[b])).collect();
                maps.insert(a, b, ContourMap::new(image)).unwrap();
            }
        }
        let arc = Metric::ArcLength {
            position: (0..12).map(|p| (p * p) as f64).collect(),
            perimeter: 150.0,
        };
        let metrics = vec![Metric::Uniform { len: 7 }, Metric::Uniform { len: 9 }, arc];
        let expected = [
            [0, 1, 2],
            [1, 2, 0],
            [2, 0, 1],
            [0, 2, 1],
            [2, 1, 0],
            [1, 0, 2],
        ]
        .iter()
        .map(|c| cycle_error(&maps, &metrics, c))
        .fold(0.0, f64::max);
        assert!(expected > 0.0);
        assert_eq!(
            triangle_cost(&maps, &metrics, [0, 1, 2]).to_bits(),
            expected.to_bits()
        );
    }

    #[test]
    fn a_shifted_map_shows_in_every_cycle_through_it() {
        let n_points = 8;
        let metrics = vec![Metric::Uniform { len: n_points }; 3];
        let mut maps = MapCollection::new(vec![n_points; 3]);
        for (a, b) in [(0, 1), (1, 0), (1, 2), (2, 1), (0, 2), (2, 0)] {
            maps.insert(a, b, ContourMap::identity(n_points)).unwrap();
        }
        assert_eq!(triangle_cost(&maps, &metrics, [0, 1, 2]), 0.0);
        // Shift 0 → 1 by two points: every cycle through that edge moves points by 2/8.
        maps.insert(
            0,
            1,
            ContourMap::identity(n_points).shift_target(6, n_points),
        )
        .unwrap();
        assert_eq!(cycle_error(&maps, &metrics, &[0, 1, 2]), 0.25);
        assert_eq!(cycle_error(&maps, &metrics, &[0, 2, 1]), 0.0);
        assert_eq!(triangle_cost(&maps, &metrics, [0, 1, 2]), 0.25);
        let all = triangle_costs(&maps, &metrics);
        assert_eq!(all.len(), 1);
        assert_eq!(mean_cost(&all), 0.25);
    }
}

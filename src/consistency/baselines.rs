//! The paper's method beside the baselines it is measured against: the input maps, Charpiat's
//! shortest paths under each map's own alignment cost, and the "sum of cycle costs" straw man
//! of the paper's Fig. 4.

use super::cycles::{mean_cost, triangle_costs};
use super::lp::LpSolution;
use super::{
    algorithm1, check_inputs, graph_costs, reroute, ImproveOptions, Improvement, Iteration,
    StopReason,
};
use crate::{Error, MapCollection, Metric, PairTable, Progress, Result};

/// How a collection of maps is improved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Method {
    /// The input maps, unchanged.
    Direct,
    /// Charpiat (2009): every map replaced by the composition along the shortest path whose
    /// edges weigh each map's own alignment cost (no consistency involved).
    Charpiat,
    /// Shortest paths whose edges weigh the sum of C_γ over the triangles through them: the
    /// paper's Fig. 4 straw man, which spreads blame over good and bad edges alike.
    CycleSum,
    /// Algorithm 1 with the LP of Problem 2 (the paper's with
    /// [`ImproveOptions::noise_tolerance`] 0; the default).
    #[default]
    Lp,
    /// Algorithm 1 with a check on every reroute: a composed map replaces the old one only when
    /// it agrees better with the two-step routes through the other shapes
    /// ([`super::consensus`]).
    LpConsensus,
}

impl Method {
    /// Every method, in the order `compare` lists them.
    pub const ALL: [Method; 5] = [
        Method::Direct,
        Method::Charpiat,
        Method::CycleSum,
        Method::Lp,
        Method::LpConsensus,
    ];

    /// The method's name as the CLI spells it.
    pub fn name(self) -> &'static str {
        match self {
            Method::Direct => "direct",
            Method::Charpiat => "charpiat",
            Method::CycleSum => "cycle-sum",
            Method::Lp => "lp",
            Method::LpConsensus => "lp-consensus",
        }
    }

    /// True for the methods that solve Problem 2 every round (Algorithm 1 and its variant);
    /// the baselines reroute once under other costs.
    pub fn solves_lp(self) -> bool {
        matches!(self, Method::Lp | Method::LpConsensus)
    }
}

/// Improves `maps` with [`ImproveOptions::method`]: the paper's Algorithm 1 (3-cycle costs,
/// the LP of Problem 2, shortest paths, composition, iterated), its consensus variant, or a
/// baseline.
///
/// # Arguments
/// * `maps` — the input collection M⁰: every ordered pair of distinct shapes, or a sparse map
///   graph (both directions of each of its edges); see [`Improvement::completion`] for maps
///   between the other pairs.
/// * `metrics` — one [`Metric`] per shape, on that shape's points.
/// * `alignment_costs` — each map's own matching cost (e.g. its DTW cost); needed by
///   [`Method::Charpiat`] only.
/// * `progress` — told of each round, and shown each collection Mᵏ
///   ([`Progress::iterate`]).
///
/// # Errors
/// [`Error::InvalidOption`] for options that fail [`ImproveOptions::validate`];
/// [`Error::InvalidMaps`] when a map lacks its reverse, the metrics do not fit, or
/// [`Method::Charpiat`] has no alignment cost for a map; [`Error::Lp`] when the LP backend
/// fails; [`Error::Cancelled`] when `progress` asks to stop ([`Progress::cancelled`], polled
/// before each round).
pub fn improve(
    maps: &MapCollection,
    metrics: &[Metric],
    alignment_costs: Option<&PairTable<f64>>,
    options: &ImproveOptions,
    progress: &dyn Progress,
) -> Result<Improvement> {
    options.validate()?;
    check_inputs(maps, metrics)?;
    let (stage, rounds) = match options.method {
        Method::Lp | Method::LpConsensus => (
            format!(
                "Algorithm 1 ({}): rounds, at most {}",
                options.method.name(),
                options.max_iterations
            ),
            options.max_iterations as u64,
        ),
        other => (format!("{}: one rerouting pass", other.name()), 1),
    };
    progress.start(&stage, rounds);
    let result = improve_with(maps, metrics, alignment_costs, options, progress);
    progress.finish();
    result
}

/// The work of [`improve`], between its progress report's start and finish.
fn improve_with(
    maps: &MapCollection,
    metrics: &[Metric],
    alignment_costs: Option<&PairTable<f64>>,
    options: &ImproveOptions,
    progress: &dyn Progress,
) -> Result<Improvement> {
    if progress.cancelled() {
        return Err(Error::Cancelled);
    }
    let n = maps.shape_count();
    let method = options.method;
    let weights = match method {
        Method::Lp => return algorithm1(maps, metrics, options, false, progress),
        Method::LpConsensus => return algorithm1(maps, metrics, options, true, progress),
        Method::Direct => None,
        Method::Charpiat => {
            let costs = alignment_costs.ok_or_else(|| {
                Error::InvalidMaps(
                    "Method::Charpiat needs each map's own alignment cost, and none was given"
                        .into(),
                )
            })?;
            Some(symmetric(maps, costs)?)
        }
        Method::CycleSum => None,
    };
    progress.iterate(0, maps);
    let triangles = triangle_costs(maps, metrics);
    let consistency = mean_cost(&triangles);
    let weights = match (method, weights) {
        (Method::CycleSum, _) => {
            let mut sums = maps.table().map(|_, _| 0.0);
            for t in &triangles {
                let [i, j, k] = t.shapes;
                for (a, b) in [(i, j), (j, k), (i, k)] {
                    *sums.get_mut(a, b).expect("triangle edges have maps") += t.cost;
                    *sums.get_mut(b, a).expect("triangle edges have maps") += t.cost;
                }
            }
            Some(sums)
        }
        (_, w) => w,
    };
    let edge_costs = |costs: PairTable<f64>| LpSolution {
        costs,
        objective: 0.0,
        constraints: 0,
        rows_solved: 0,
        variables: 0,
    };
    let mut first = Iteration {
        triangles,
        consistency,
        lp: edge_costs(PairTable::new(n)),
        paths: PairTable::new(n),
        maps_changed: 0,
    };
    let Some(weights) = weights else {
        return Ok(Improvement::new(
            maps.clone(),
            vec![first],
            StopReason::SinglePass,
            None,
            options.path_tolerance,
        ));
    };
    let graph = graph_costs(maps, |i, j| weights[(i, j)]);
    let (_, paths, next, changed) = reroute(maps, &graph, options.path_tolerance, None)?;
    first.lp = edge_costs(weights);
    first.paths = paths;
    first.maps_changed = changed;
    progress.iterate(1, &next);
    progress.advance(1);
    let triangles = triangle_costs(&next, metrics);
    let last = Iteration {
        consistency: mean_cost(&triangles),
        triangles,
        lp: edge_costs(PairTable::new(n)),
        paths: PairTable::new(n),
        maps_changed: 0,
    };
    Ok(Improvement::new(
        next,
        vec![first, last],
        StopReason::SinglePass,
        None,
        options.path_tolerance,
    ))
}

/// The mean of the costs of m_ij and m_ji on every pair of `maps`, so the shortest paths see
/// one weight per edge.
///
/// # Errors
/// [`Error::InvalidMaps`] when a map has no cost.
fn symmetric(maps: &MapCollection, costs: &PairTable<f64>) -> Result<PairTable<f64>> {
    let cost = |i: usize, j: usize| {
        costs.get(i, j).copied().ok_or_else(|| {
            Error::InvalidMaps(format!(
                "the map from shape {i} to {j} has no alignment cost"
            ))
        })
    };
    let mut out = PairTable::new(maps.shape_count());
    for (i, j) in maps.pairs() {
        out.insert(i, j, 0.5 * (cost(i, j)? + cost(j, i)?));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ContourMap;
    use crate::NoProgress;

    const N: usize = 16;

    /// `n` shapes with identity maps except m_01 shifted by 4 points (and m_10 by −4).
    fn one_bad_map(n: usize) -> (MapCollection, Vec<Metric>) {
        let mut maps = MapCollection::new(vec![N; n]);
        for i in 0..n {
            for j in (0..n).filter(|&j| j != i) {
                maps.insert(i, j, ContourMap::identity(N)).unwrap();
            }
        }
        let shifted = ContourMap::identity(N).shift_target(N - 4, N);
        maps.insert(0, 1, shifted.clone()).unwrap();
        maps.insert(1, 0, ContourMap::identity(N).shift_target(4, N))
            .unwrap();
        (maps, vec![Metric::Uniform { len: N }; n])
    }

    fn run(method: Method, n: usize, costs: Option<&PairTable<f64>>) -> Improvement {
        let (maps, metrics) = one_bad_map(n);
        improve(
            &maps,
            &metrics,
            costs,
            &ImproveOptions::default().with_method(method),
            &NoProgress,
        )
        .unwrap()
    }

    #[test]
    fn direct_keeps_the_input() {
        let (maps, _) = one_bad_map(5);
        let result = run(Method::Direct, 5, None);
        assert_eq!(result.maps, maps);
        assert_eq!(result.stop, StopReason::SinglePass);
        assert_eq!(result.iterations.len(), 1);
    }

    #[test]
    fn cycle_sum_repairs_with_five_shapes_but_ties_with_four() {
        // Five shapes: the bad edge sums three triangle costs, a detour through shape 2 only
        // two, so the map is replaced by the exact composition 0 → 2 → 1.
        let five = run(Method::CycleSum, 5, None);
        assert!(five.maps.get(0, 1).unwrap().is_identity());
        assert_eq!(five.iterations[0].paths[(0, 1)], vec![0, 2, 1]);
        assert_eq!(five.iterations.last().unwrap().consistency, 0.0);
        // Four shapes: every detour costs as much as the bad edge (two triangles each), the
        // tie goes to the direct edge, and the bad map stays: the straw man's weakness.
        let four = run(Method::CycleSum, 4, None);
        assert!(!four.maps.get(0, 1).unwrap().is_identity());
        assert_eq!(four.iterations[0].maps_changed, 0);
    }

    #[test]
    fn charpiat_follows_the_alignment_costs() {
        let n = 4;
        let flat_costs = PairTable::complete(n, |_, _| 0.1);
        let mut costs = flat_costs.clone();
        costs.insert(0, 1, 1.0); // m_01 matched badly
        costs.insert(1, 0, 1.0); // and m_10
        let result = run(Method::Charpiat, n, Some(&costs));
        assert!(result.maps.get(0, 1).unwrap().is_identity());
        assert_eq!(result.iterations[0].paths[(0, 1)], vec![0, 2, 1]);
        // Equal costs everywhere: every detour is longer, nothing changes.
        let flat = run(Method::Charpiat, n, Some(&flat_costs));
        assert_eq!(flat.iterations[0].maps_changed, 0);
        let (maps, metrics) = one_bad_map(n);
        let missing = improve(
            &maps,
            &metrics,
            None,
            &ImproveOptions::default().with_method(Method::Charpiat),
            &NoProgress,
        );
        assert!(matches!(missing, Err(Error::InvalidMaps(_))));
    }
}

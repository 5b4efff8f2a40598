//! Sparse map graphs (`--neighbors K`): Algorithm 1 on the triangles of a graph that lacks
//! most pairs, and every pair's map completed along shortest paths.

use contourmaps::{
    improve, load_collection, neighbor_pairs, prepare, run, write_run, AccuracyPairs, AlignOptions,
    ContourMap, Error, Features, FinalMaps, ImproveOptions, MapCollection, Metric, NoProgress,
    RunOptions, Staging,
};
use std::path::Path;

const POINTS: usize = 32;

/// `n` shapes on a ring, each with identity maps to the next `width`; the map {0, 1} (both
/// directions) shifted by `shift` points.
fn ring_graph(n: usize, width: usize, shift: u32) -> (MapCollection, Vec<Metric>) {
    let mut maps = MapCollection::new(vec![POINTS; n]);
    for i in 0..n {
        for d in 1..=width {
            let j = (i + d) % n;
            maps.insert(i, j, ContourMap::identity(POINTS)).unwrap();
            maps.insert(j, i, ContourMap::identity(POINTS)).unwrap();
        }
    }
    let p = POINTS as u32;
    let forward = ContourMap::new((0..p).map(|q| (q + shift) % p).collect());
    let backward = ContourMap::new((0..p).map(|q| (q + p - shift) % p).collect());
    maps.insert(0, 1, forward).unwrap();
    maps.insert(1, 0, backward).unwrap();
    (maps, vec![Metric::Uniform { len: POINTS }; n])
}

#[test]
fn a_bad_map_in_a_sparse_graph_is_repaired_and_every_pair_completed() {
    let (n, width) = (12, 3);
    let (maps, metrics) = ring_graph(n, width, 5);
    assert!(!maps.is_complete());
    let result = improve(
        &maps,
        &metrics,
        None,
        &ImproveOptions::default(),
        &NoProgress,
    )
    .unwrap();
    // The bad edge lies in triangles with good ones only: the LP blames it alone and it is
    // rerouted through a common neighbour, which gives the exact identity.
    assert!(result.maps.get(0, 1).unwrap().is_identity());
    assert_eq!(result.iterations.last().unwrap().consistency, 0.0);
    // The graph keeps its edges; no map appears for a pair outside it.
    assert_eq!(result.maps.pairs().count(), maps.pairs().count());
    assert!(result.maps.get(0, 6).is_none());
    // Every pair is completed through the graph: composed identities are the identity.
    let trees = result
        .completion
        .as_ref()
        .expect("a sparse graph is completed");
    assert!(trees.is_connected());
    let path = trees.path(0, 6);
    assert_eq!(path.len(), 3, "0 → 6 takes two hops of width 3: {path:?}");
    assert!(path.windows(2).all(|e| maps.get(e[0], e[1]).is_some()));
    let complete = result.complete_maps().unwrap();
    assert!(complete.is_complete());
    for (i, j) in complete.pairs() {
        assert!(complete.get(i, j).unwrap().is_identity(), "{i} → {j}");
        assert_eq!(
            &result.final_map(i, j).unwrap(),
            complete.get(i, j).unwrap()
        );
    }
    // Expanded paths run over original maps only, for every pair.
    let expanded = result.expanded_paths();
    for i in 0..n {
        for j in (0..n).filter(|&j| j != i) {
            let p = &expanded[(i, j)];
            assert_eq!((p[0], *p.last().unwrap()), (i, j));
            assert!(p.windows(2).all(|e| maps.get(e[0], e[1]).is_some()));
        }
    }
    assert!(result.usage().values().sum::<usize>() >= n * (n - 1));
    assert_eq!(result.usage(), usage_from_paths(&result));
}

/// Usage as the paper defines it, counted from every final map's expanded path: for each
/// original map, the final maps whose path runs through it (once each).
fn usage_from_paths(result: &contourmaps::Improvement) -> contourmaps::PairTable<usize> {
    let n = result.maps.shape_count();
    usage_from_paths_of(result, &(0..n).collect::<Vec<_>>())
}

/// [`usage_from_paths`] over the final maps from `sources` only (a source listed twice counts
/// twice).
fn usage_from_paths_of(
    result: &contourmaps::Improvement,
    sources: &[usize],
) -> contourmaps::PairTable<usize> {
    let mut uses = result.maps.table().map(|_, _| 0usize);
    let expanded = result.expanded_paths();
    let paths = sources.iter().flat_map(|&i| expanded.row(i));
    for (_, path) in paths {
        let mut edges: Vec<(usize, usize)> = path.windows(2).map(|e| (e[0], e[1])).collect();
        edges.sort_unstable();
        edges.dedup();
        for (a, b) in edges {
            *uses.get_mut(a, b).unwrap() += 1;
        }
    }
    uses
}

#[test]
fn usage_counted_per_tree_equals_usage_counted_per_path() {
    // A ring with several bad maps, so that rounds reroute and the final paths of far pairs
    // run through rerouted maps.
    let (n, width) = (14, 2);
    let (mut maps, metrics) = ring_graph(n, width, 3);
    let p = POINTS as u32;
    for (a, b, shift) in [(4, 5, 7), (9, 11, 2)] {
        let forward = ContourMap::new((0..p).map(|q| (q + shift) % p).collect());
        let backward = ContourMap::new((0..p).map(|q| (q + p - shift) % p).collect());
        maps.insert(a, b, forward).unwrap();
        maps.insert(b, a, backward).unwrap();
    }
    for options in [
        ImproveOptions::default(),
        ImproveOptions::default().with_noise_tolerance(0.0),
    ] {
        let result = improve(&maps, &metrics, None, &options, &NoProgress).unwrap();
        assert!(result.iterations[0].maps_changed > 0);
        assert_eq!(result.usage(), usage_from_paths(&result));
        // Counted over some sources only, as a sampled usage.csv is.
        for sources in [
            vec![3],
            vec![0, 5, 13],
            vec![2, 2, 7],
            contourmaps::usage_sample(n, 4),
        ] {
            assert_eq!(
                result.usage_from(&sources),
                usage_from_paths_of(&result, &sources),
                "{sources:?}"
            );
        }
    }
    let sample = contourmaps::usage_sample(1000, 50);
    assert_eq!(sample.len(), 50);
    assert!(sample.windows(2).all(|w| w[0] < w[1]) && sample[49] < 1000);
    assert_eq!(contourmaps::usage_sample(1000, 50), sample);
    assert_eq!(contourmaps::usage_sample(5, 9), vec![0, 1, 2, 3, 4]);
    // A complete collection: only M̂'s own maps.
    let mut complete = MapCollection::new(vec![POINTS; 6]);
    for i in 0..6 {
        for j in (0..6).filter(|&j| j != i) {
            complete.insert(i, j, ContourMap::identity(POINTS)).unwrap();
        }
    }
    let shifted = ContourMap::new((0..p).map(|q| (q + 5) % p).collect());
    complete.insert(0, 1, shifted).unwrap();
    let metrics = vec![Metric::Uniform { len: POINTS }; 6];
    let options = ImproveOptions::default();
    let result = improve(&complete, &metrics, None, &options, &NoProgress).unwrap();
    assert_eq!(result.usage(), usage_from_paths(&result));
}

#[test]
fn a_map_without_its_reverse_is_refused() {
    let (mut maps, metrics) = ring_graph(6, 2, 0);
    maps.insert(0, 3, ContourMap::identity(POINTS)).unwrap();
    match improve(
        &maps,
        &metrics,
        None,
        &ImproveOptions::default(),
        &NoProgress,
    ) {
        Err(Error::InvalidMaps(message)) => {
            assert!(message.contains("shape 0 maps to shape 3"), "{message}")
        }
        other => panic!("expected InvalidMaps, got {other:?}"),
    }
}

#[test]
fn a_disconnected_graph_has_no_map_between_its_parts() {
    // Two separate triangles.
    let mut maps = MapCollection::new(vec![POINTS; 6]);
    for (a, b) in [(0, 1), (1, 2), (0, 2), (3, 4), (4, 5), (3, 5)] {
        maps.insert(a, b, ContourMap::identity(POINTS)).unwrap();
        maps.insert(b, a, ContourMap::identity(POINTS)).unwrap();
    }
    let metrics = vec![Metric::Uniform { len: POINTS }; 6];
    let result = improve(
        &maps,
        &metrics,
        None,
        &ImproveOptions::default(),
        &NoProgress,
    )
    .unwrap();
    assert!(result.final_map(0, 2).unwrap().is_identity());
    assert!(matches!(result.final_map(0, 4), Err(Error::InvalidMaps(_))));
    assert!(result.complete_maps().is_err());
}

fn airplanes() -> contourmaps::io::Collection {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/airplanes");
    load_collection(&dir, &Default::default()).unwrap()
}

#[test]
fn nearest_neighbour_graph_of_the_airplanes() {
    let collection = airplanes();
    let shapes = prepare(&collection, &AlignOptions::default().with_points(64)).shapes;
    let n = shapes.len();
    let pairs = neighbor_pairs(&shapes, Some(4));
    // Each shape's 4 nearest at least, far fewer than every pair.
    let mut degree = vec![0; n];
    for &(i, j) in &pairs {
        assert!(i < j);
        degree[i] += 1;
        degree[j] += 1;
    }
    assert!(degree.iter().all(|&d| d >= 4), "{degree:?}");
    assert!(pairs.len() < n * (n - 1) / 4);
    // K ≥ n − 1 is every pair.
    let all = neighbor_pairs(&shapes, Some(n - 1));
    assert_eq!(all.len(), n * (n - 1) / 2);
}

#[test]
fn airplanes_with_eight_neighbours_end_to_end() {
    let collection = airplanes();
    // Curvature: with multiscale, which `--features auto` picks here, a cluster of designs
    // settles off against the rest in this sparse graph (final mean 0.088, README, Known
    // limits), which is not what this test is about.
    let options = RunOptions::default()
        .with_align(AlignOptions::default().with_features(Features::Curvature))
        .with_neighbors(Some(8));
    let result = run(&collection, &options, &NoProgress).unwrap();
    let n = result.shapes.len();
    let graph = result.initial.pairs().count();
    assert!(graph < n * (n - 1), "a sparse graph: {graph} maps");
    // Every pair has a final map, materialised (it fits the default limit).
    let complete = result.final_maps();
    assert!(complete.is_complete());
    // The final maps of all pairs, most composed through the graph, are accurate (measured
    // 0.003; the same collection matched densely ends at 0.004, README), while the graph's
    // own DTW maps start at 0.06.
    let last = result.accuracy.last().unwrap();
    let errors: Vec<f64> = complete
        .pairs()
        .filter_map(|(i, j)| last[(i, j)].landmark)
        .collect();
    assert_eq!(errors.len(), n * (n - 1));
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    assert!(mean < 0.01, "mean landmark error of all final maps: {mean}");

    // The written run: final maps for every pair, DTW costs only for the graph's.
    let out = tempfile::tempdir().unwrap();
    let target = out.path().join("run");
    let staging = Staging::new(&target, &[]).unwrap();
    write_run(&result, &staging, &[], &NoProgress).unwrap();
    staging.commit().unwrap();
    let count_rows = |file: &str| {
        csv::Reader::from_path(target.join(file))
            .unwrap()
            .records()
            .count()
    };
    assert_eq!(count_rows("maps/final.csv"), n * (n - 1) * 256);
    assert_eq!(count_rows("maps/initial.csv"), graph * 256);
    let mut reader = csv::Reader::from_path(target.join("pairs.csv")).unwrap();
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), n * (n - 1));
    let with_cost = rows.iter().filter(|r| !r[2].is_empty()).count();
    assert_eq!(with_cost, graph);

    // Past the completion limit only the graph's maps are kept, and any other pair is
    // composed on demand to the same map.
    let lazy = run(
        &collection,
        &options.clone().with_complete_limit(0),
        &NoProgress,
    )
    .unwrap();
    assert!(lazy.completed.is_none());
    assert_eq!(lazy.final_maps().pairs().count(), graph);
    for (i, j) in complete.pairs().step_by(7) {
        assert_eq!(
            &lazy.improvement.final_map(i, j).unwrap(),
            complete.get(i, j).unwrap()
        );
    }
    // Its accuracy: from the fixed sample, here every pair (380 < ACCURACY_SAMPLE), so the
    // same as the materialised run's.
    assert_eq!(lazy.accuracy_pairs, AccuracyPairs::All);
    assert_eq!(lazy.final_accuracy(), last);
    // The morphometrics compose the pairs outside the graph from one tree per source and
    // thread: the same medoid, configurations and Procrustes fit as from every pair's map.
    assert_eq!(
        lazy.morphometrics().unwrap(),
        result.morphometrics().unwrap()
    );
    assert_eq!(result.accuracy_pairs, AccuracyPairs::All);
    // Written, the graph's maps and costs give back every pair's final map.
    let lazy_out = out.path().join("lazy");
    let staging = Staging::new(&lazy_out, &[]).unwrap();
    write_run(&lazy, &staging, &[], &NoProgress).unwrap();
    staging.commit().unwrap();
    let read = FinalMaps::open(&lazy_out).unwrap();
    assert!(read.is_sparse());
    assert_eq!(read.stored(), &lazy.improvement.maps);
    for i in [0, 7, 19] {
        for (j, map) in read.maps_from(i).unwrap() {
            assert_eq!(&map, complete.get(i, j).unwrap(), "{i} → {j}");
            assert_eq!(read.map(i, j).unwrap(), map);
        }
    }
    assert!(read.shape("no such shape").is_err());
}

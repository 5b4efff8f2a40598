//! `--features auto`: the warp residual that scores a map ([`planar_fit`]) on known answers and
//! invariants, and the pipeline keeping exactly the chosen front end's maps.

mod common;

use contourmaps::dtw::all_pairs;
use contourmaps::features::Features;
use contourmaps::front_end::{mean_warp_residual, warp_residual};
use contourmaps::io::{load_collection, LoadOptions};
use contourmaps::{match_pairs, prepare, run, AlignOptions, NoProgress, RunOptions};
use contourmaps::{resample, ContourMap, MapCollection};
use nalgebra::Point2;
use std::path::Path;

/// A real, asymmetric outline (an MPEG-7 bird) at 128 points.
fn bird() -> Vec<Point2<f64>> {
    resample(&common::mpeg7("bird", 1), 128).points
}

#[test]
fn similar_and_cubic_images_are_explained_exactly() {
    let source = bird();
    let (c, s) = (0.6f64.cos(), 0.6f64.sin());
    let similar: Vec<Point2<f64>> = source
        .iter()
        .map(|p| {
            Point2::new(
                3.0 * (c * p.x - s * p.y) + 40.0,
                3.0 * (s * p.x + c * p.y) - 7.0,
            )
        })
        .collect();
    assert!(warp_residual(&source, &similar, &ContourMap::identity(128)) < 1e-20);
    // A cubic bend of the plane is inside the fitted space, whatever the coordinates' frame.
    let scale = source
        .iter()
        .map(|p| p.x.abs().max(p.y.abs()))
        .fold(0.0, f64::max);
    let bent: Vec<Point2<f64>> = source
        .iter()
        .map(|p| {
            let (x, y) = (p.x / scale, p.y / scale);
            Point2::new(x + 0.4 * y * y - 0.3 * x * x * y, y + 0.5 * x * x * x)
        })
        .collect();
    assert!(warp_residual(&source, &bent, &ContourMap::identity(128)) < 1e-18);
}

#[test]
fn a_wrong_map_folds_the_plane_and_a_noisy_right_one_does_not() {
    let source = bird();
    let n = source.len() as u32;
    // The first quarter of the outline sent onto the third, the rest right: one part matched to
    // another, as a wrong DTW map sends a wing to a stabilizer.
    let folded = ContourMap::new(
        (0..n)
            .map(|p| if p < n / 4 { p + n / 2 } else { p })
            .collect(),
    );
    let wrong = warp_residual(&source, &source, &folded);
    // Each point sent up to 2 points off along the outline, as DTW's jogs do.
    let jitter = [0, 1, 2, 1, 0, -1, -2, -1];
    let noisy = ContourMap::new(
        (0..n)
            .map(|p| (p as i64 + jitter[p as usize % 8]).rem_euclid(n as i64) as u32)
            .collect(),
    );
    let right = warp_residual(&source, &source, &noisy);
    assert!(wrong > 0.1, "folded map residual {wrong}");
    assert!(right < 0.01, "jittered right map residual {right}");
    assert!(wrong > 10.0 * right, "{wrong} against {right}");
}

#[test]
fn the_residual_does_not_depend_on_where_the_outlines_start() {
    let source = bird();
    let target: Vec<Point2<f64>> = source.iter().map(|p| Point2::new(p.x, 2.0 * p.y)).collect();
    let n = source.len();
    let map = ContourMap::new((0..n as u32).map(|p| (p * 3 / 2) % n as u32).collect());
    let base = warp_residual(&source, &target, &map);
    for shift in [1, 17, 64] {
        let shifted: Vec<Point2<f64>> = (0..n).map(|k| source[(k + shift) % n]).collect();
        let renumbered = ContourMap::new(
            (0..n)
                .map(|k| map.apply(((k + shift) % n) as u32))
                .collect(),
        );
        let residual = warp_residual(&shifted, &target, &renumbered);
        assert!(
            (residual - base).abs() < 1e-9 * base.max(1e-12),
            "{residual} vs {base}"
        );
    }
}

#[test]
fn a_collapsed_map_explains_nothing() {
    let source = bird();
    let collapsed = ContourMap::new(vec![5; source.len()]);
    assert_eq!(warp_residual(&source, &source, &collapsed), 1.0);
    let empty = MapCollection::new(vec![128, 128]);
    assert_eq!(mean_warp_residual(&[&source, &source], &empty), 1.0);
}

/// The defaults at 64 points, so that three front ends' DTW stays quick.
fn quick_options() -> AlignOptions {
    AlignOptions::default().with_points(64)
}

#[test]
fn auto_keeps_exactly_the_chosen_front_ends_maps() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/airplanes");
    let collection = load_collection(&dir, &LoadOptions::default()).expect("data/airplanes loads");
    let options = quick_options();
    assert_eq!(options.features, Features::Auto, "auto is the default");
    let mut shapes = prepare(&collection, &options).shapes;
    let pairs = all_pairs(shapes.len());
    let matching = match_pairs(&mut shapes, &pairs, &options, &NoProgress).unwrap();
    let front_end = matching.front_end.clone();
    let scored: Vec<Features> = front_end.candidates.iter().map(|c| c.features).collect();
    assert_eq!(scored, Features::CANDIDATES);
    assert!(front_end
        .candidates
        .iter()
        .all(|c| c.residual > 0.0 && c.residual < 1.0));
    assert_eq!(
        contourmaps::front_end::choose(&front_end.candidates),
        front_end.features
    );
    let given = options.clone().with_features(front_end.features);
    let mut shapes = prepare(&collection, &given).shapes;
    let direct = match_pairs(&mut shapes, &pairs, &given, &NoProgress).unwrap();
    assert!(direct.front_end.candidates.is_empty());
    assert_eq!(
        (&matching.maps, &matching.costs),
        (&direct.maps, &direct.costs)
    );
    // The whole run reports the same choice and starts from the same maps.
    let run_options = RunOptions::default().with_align(options);
    let result = run(&collection, &run_options, &NoProgress).expect("run");
    assert_eq!(result.front_end, Some(front_end));
    assert_eq!(result.initial, direct.maps);
}

#[test]
fn auto_scored_on_a_sample_keeps_the_maps_of_every_pair() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/airplanes");
    let collection = load_collection(&dir, &LoadOptions::default()).expect("data/airplanes loads");
    let options = quick_options().with_auto_sample(60);
    let mut shapes = prepare(&collection, &options).shapes;
    let pairs = all_pairs(shapes.len());
    assert!(pairs.len() > 60);
    let sampled = match_pairs(&mut shapes, &pairs, &options, &NoProgress).unwrap();
    assert_eq!(sampled.front_end.scored_pairs, 60);
    // Every pair has its map, as the chosen front end aligns it on its own.
    let given = options.clone().with_features(sampled.front_end.features);
    let mut shapes = prepare(&collection, &given).shapes;
    let direct = match_pairs(&mut shapes, &pairs, &given, &NoProgress).unwrap();
    assert_eq!(direct.front_end.scored_pairs, 0);
    assert_eq!(
        (&sampled.maps, &sampled.costs),
        (&direct.maps, &direct.costs)
    );
    // The sample is fixed, and its scores are of its own maps only.
    let (sample, rest) = contourmaps::auto_sample(&pairs, 60);
    assert_eq!((sample.len(), rest.len()), (60, pairs.len() - 60));
    assert_eq!(contourmaps::auto_sample(&pairs, 60).0, sample);
    let points: Vec<&[Point2<f64>]> = shapes.iter().map(|s| s.shape.points.as_slice()).collect();
    let mut sample_maps = MapCollection::new(direct.maps.sizes().to_vec());
    for &(i, j) in &sample {
        for (a, b) in [(i, j), (j, i)] {
            let map = direct.maps.get(a, b).expect("a map").clone();
            sample_maps.insert(a, b, map).expect("fits");
        }
    }
    let chosen = sampled
        .front_end
        .candidates
        .iter()
        .find(|c| c.features == sampled.front_end.features)
        .expect("the choice was scored");
    assert_eq!(chosen.residual, mean_warp_residual(&points, &sample_maps));
    // Past the whole set, nothing is sampled.
    let mut shapes = prepare(&collection, &quick_options()).shapes;
    let whole = match_pairs(&mut shapes, &pairs, &quick_options(), &NoProgress).unwrap();
    assert_eq!(whole.front_end.scored_pairs, pairs.len());
    assert!(AlignOptions::default()
        .with_auto_sample(0)
        .validate()
        .is_err());
}

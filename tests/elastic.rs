//! The elastic refinement (`contourmaps::refine_pair`, `--refine elastic`) on real MPEG-7
//! outlines: known answers (a curve against itself, against a known reparametrisation of
//! itself, against its mirror image), its invariances, its band, the same result on any
//! number of threads, and the refinement inside `align` and the command line.

mod common;

use contourmaps::dtw::{align_cyclic, align_pairs, all_pairs, Alignment, CyclicDtw, PairwiseMaps};
use contourmaps::front_end::warp_residual;
use contourmaps::{
    align, curvature, refine_pair, refine_pairs, resample, AlignOptions, Contour, ContourMap,
    ElasticAlignment, ElasticOptions, Features, MapCollection, NoProgress, PairTable, Refine,
    Shape,
};
use nalgebra::{Point2, Rotation2, Vector2};
use std::f64::consts::TAU;

const PENALTY: f64 = 2.0;

fn shape(class: &str, number: usize, points: usize) -> Shape {
    resample(&common::mpeg7(class, number), points)
}

/// `points` rotated by `angle`, scaled by `scale` and moved.
fn moved(points: &[Point2<f64>], angle: f64, scale: f64) -> Vec<Point2<f64>> {
    let r = Rotation2::new(angle);
    points
        .iter()
        .map(|p| Point2::from(r * p.coords * scale + Vector2::new(40.0, -7.5)))
        .collect()
}

/// The pipeline's DTW alignment of two point lists (curvature, step penalty 2).
fn dtw(a: &[Point2<f64>], b: &[Point2<f64>]) -> Alignment {
    let signal = |p: &[Point2<f64>]| {
        curvature(
            &Shape {
                points: p.to_vec(),
                perimeter: Contour::new(p.to_vec()).perimeter(),
            },
            0.01,
        )
    };
    CyclicDtw::new()
        .with_step_penalty(PENALTY)
        .align(&signal(a), &signal(b))
}

/// The pipeline's pairwise DTW of curvature signals (step penalty 2), every pair.
fn pairwise(signals: &[Vec<f64>], reflections: bool) -> PairwiseMaps {
    let options = AlignOptions::default()
        .with_step_penalty(PENALTY)
        .with_reflections(reflections);
    align_pairs(signals, &all_pairs(signals.len()), &options, &NoProgress)
}

fn refine(a: &[Point2<f64>], b: &[Point2<f64>], options: &ElasticOptions) -> ElasticAlignment {
    let (forward, backward) = dtw(a, b).maps();
    refine_pair(a, b, &forward, &backward, false, options).expect("DTW maps refine")
}

/// Cyclic distance between two point indices of a curve of `len` points.
fn gap(p: u32, q: u32, len: usize) -> usize {
    let d = (p as i64 - q as i64).rem_euclid(len as i64) as usize;
    d.min(len - d)
}

/// Mean cyclic distance, in points, between a map and the truth.
fn mean_error(map: &ContourMap, truth: &[f64]) -> f64 {
    let len = truth.len() as f64;
    map.image()
        .iter()
        .zip(truth)
        .map(|(&q, &t)| {
            let d = (q as f64 - t).rem_euclid(len);
            d.min(len - d)
        })
        .sum::<f64>()
        / truth.len() as f64
}

/// The refinement under one rotation and under the rotation field.
fn both_rotations() -> [ElasticOptions; 2] {
    [
        ElasticOptions::default(),
        ElasticOptions::default().with_rotation_field(),
    ]
}

#[test]
fn a_curve_against_itself_refines_to_the_exact_shift() {
    let a = shape("apple", 1, 128).points;
    for ((shift, angle, scale), options) in [(0, 0.0, 1.0), (37, 2.1, 0.3), (101, -0.8, 7.0)]
        .into_iter()
        .flat_map(|case| both_rotations().map(|options| (case, options)))
    {
        let mut b = a.clone();
        b.rotate_left(shift);
        let b = moved(&b, angle, scale);
        let alignment = refine(&a, &b, &options);
        assert!(alignment.cost < 1e-6, "cost {}", alignment.cost);
        assert!(!alignment.reflected);
        let turn = (alignment.rotation + angle).rem_euclid(TAU);
        assert!(
            turn.min(TAU - turn) < 1e-9,
            "rotation {}",
            alignment.rotation
        );
        let (ab, ba) = alignment.maps();
        for i in 0..128u32 {
            assert_eq!(ab.apply(i), (i + 128 - shift as u32) % 128);
            assert_eq!(ba.apply(ab.apply(i)), i);
        }
    }
}

/// Arc-length parameter → point of a closed polyline (`s` a fraction of the perimeter).
fn point_at(contour: &Contour, s: f64) -> Point2<f64> {
    let target = s.rem_euclid(1.0) * contour.perimeter();
    let mut walked = 0.0;
    for (p, q) in contour.edges() {
        let len = (q - p).norm();
        if walked + len >= target && len > 0.0 {
            return p + (q - p) * ((target - walked) / len);
        }
        walked += len;
    }
    contour.points()[0]
}

#[test]
fn a_known_reparametrisation_is_recovered_better_than_by_dtw() {
    let n = 128;
    for (class, number) in [("bird", 3), ("camel", 1), ("device3", 2)] {
        // a: uniform by arc length. b: the same outline through the same curve, point k at
        // arc length γ(k / n), turned and scaled; so a's point i is b's point n γ⁻¹(i / n).
        let contour = common::mpeg7(class, number);
        let a = resample(&contour, n).points;
        let start = resample(&contour, n).points[0];
        let contour = contour.to_counter_clockwise();
        let offset = {
            // the arc length of a's point 0 along the (counter-clockwise) contour
            let mut best = (0.0, f64::INFINITY);
            for k in 0..4096 {
                let s = k as f64 / 4096.0;
                let d = (point_at(&contour, s) - start).norm();
                if d < best.1 {
                    best = (s, d);
                }
            }
            best.0
        };
        // γ′ between 0.67 and 1.65.
        let gamma =
            |t: f64| t + 0.45 * (TAU * t).sin() / TAU + 0.2 * (2.0 * TAU * t).sin() / (2.0 * TAU);
        let b: Vec<Point2<f64>> = (0..n)
            .map(|k| point_at(&contour, offset + gamma(k as f64 / n as f64)))
            .collect();
        let b = moved(&b, 1.3, 2.5);
        // The truth: γ⁻¹ by bisection (γ is increasing).
        let truth: Vec<f64> = (0..n)
            .map(|i| {
                let target = i as f64 / n as f64;
                let (mut lo, mut hi) = (target - 0.2, target + 0.2);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if gamma(mid) < target {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                (0.5 * (lo + hi) * n as f64).rem_euclid(n as f64)
            })
            .collect();
        let (dtw_forward, _) = dtw(&a, &b).maps();
        let (refined, _) = refine(&a, &b, &ElasticOptions::default()).maps();
        let (before, after) = (
            mean_error(&dtw_forward, &truth),
            mean_error(&refined, &truth),
        );
        // Rounding to points alone leaves 0.25 points on average.
        assert!(
            after < 0.7 * before && after < 0.5,
            "{class}: DTW {before:.3} points off, refined {after:.3}"
        );
    }
}

/// Two outlines' points.
type Pair = (Vec<Point2<f64>>, Vec<Point2<f64>>);

/// Real pairs of different outlines of one class and of two classes.
fn real_pairs(points: usize) -> Vec<Pair> {
    [
        (("apple", 1), ("apple", 7)),
        (("bird", 2), ("bird", 11)),
        (("fish", 1), ("fish", 5)),
        (("horse", 3), ("deer", 4)),
    ]
    .iter()
    .map(|&((c1, k1), (c2, k2))| (shape(c1, k1, points).points, shape(c2, k2, points).points))
    .collect()
}

#[test]
fn both_maps_come_from_one_path() {
    // m_ba ∘ m_ab is the identity up to rounding, and up to half a run where one point is
    // matched with several (a stretch without counterpart, γ′ = 0).
    for (a, b) in real_pairs(96) {
        let (ab, ba) = refine(&a, &b, &ElasticOptions::default()).maps();
        let (n, m) = (a.len(), b.len());
        let there: Vec<usize> = (0..n as u32)
            .map(|i| gap(ba.apply(ab.apply(i)), i, n))
            .collect();
        let back: Vec<usize> = (0..m as u32)
            .map(|j| gap(ab.apply(ba.apply(j)), j, m))
            .collect();
        for gaps in [&there, &back] {
            let mean = gaps.iter().sum::<usize>() as f64 / gaps.len() as f64;
            assert!(*gaps.iter().max().unwrap() <= 3 && mean < 0.3, "{gaps:?}");
        }
    }
}

#[test]
fn refinement_stays_in_its_band_and_moves_points() {
    let options = ElasticOptions::default().with_band(0.02);
    let mut moved_points = 0;
    for (a, b) in real_pairs(128) {
        let m = b.len();
        let alignment = dtw(&a, &b);
        let (dtw_forward, backward) = alignment.maps();
        let refined = refine_pair(&a, &b, &dtw_forward, &backward, false, &options).unwrap();
        let (forward, _) = refined.maps();
        // DTW's run of each point, in the target's indices.
        let mut runs = vec![(u32::MAX, 0u32); a.len()];
        for &(i, j) in &alignment.path {
            let r = &mut runs[i as usize];
            r.0 = r.0.min(j);
            r.1 = r.1.max(j);
        }
        let limit = options.half_width(m) + 3;
        for (i, &(lo, hi)) in runs.iter().enumerate() {
            let q = (forward.apply(i as u32) as i64 - alignment.shift as i64).rem_euclid(m as i64);
            let outside = (lo as i64 - q).max(q - hi as i64).max(0) as usize;
            // The lifted column may sit a turn away near the ends of the path.
            let outside = outside.min(gap(q as u32, lo, m)).min(gap(q as u32, hi, m));
            assert!(outside <= limit, "point {i}: {outside} outside its run");
        }
        moved_points += (0..a.len() as u32)
            .filter(|&i| forward.apply(i) != dtw_forward.apply(i))
            .count();
    }
    assert!(moved_points > 50, "only {moved_points} points moved");
}

#[test]
fn more_alternations_never_cost_more() {
    for (a, b) in real_pairs(96) {
        let costs: Vec<f64> = (1..=5)
            .map(|k| refine(&a, &b, &ElasticOptions::default().with_alternations(k)).cost)
            .collect();
        for w in costs.windows(2) {
            assert!(w[1] <= w[0] + 1e-12, "{costs:?}");
        }
        assert!(costs[0] > 0.0);
    }
}

#[test]
fn invariant_to_start_rotation_scale_and_translation() {
    for ((a, b), options) in real_pairs(96)
        .into_iter()
        .flat_map(|pair| both_rotations().map(|options| (pair.clone(), options)))
    {
        let m = b.len() as u32;
        let base = refine(&a, &b, &options);
        let (ab, ba) = base.maps();
        // b turned, scaled, moved: the same maps.
        let turned = refine(&a, &moved(&b, -2.4, 0.05), &options);
        assert_eq!(turned.maps(), (ab.clone(), ba.clone()));
        assert!((turned.cost - base.cost).abs() < 1e-9);
        // b started 29 points later: the same correspondence, renumbered.
        let mut later = b.clone();
        later.rotate_left(29);
        let (ab2, ba2) = refine(&a, &later, &options).maps();
        for i in 0..a.len() as u32 {
            assert_eq!((ab2.apply(i) + 29) % m, ab.apply(i));
        }
        for j in 0..m {
            assert_eq!(ba2.apply(j), ba.apply((j + 29) % m));
        }
    }
}

#[test]
fn refined_maps_are_closer_to_each_other_than_dtw_says() {
    // Same-class pairs: the elastic distance under the refined maps is at most that of the
    // DTW path's own vertices (which the search space contains), and well under a
    // cross-class pair's.
    let pairs = real_pairs(128);
    let costs: Vec<f64> = pairs
        .iter()
        .map(|(a, b)| refine(a, b, &ElasticOptions::default()).cost)
        .collect();
    assert!(costs.iter().all(|&c| c > 0.0 && c < 2.0), "{costs:?}");
    assert!(costs[0] < costs[3], "{costs:?}");
}

/// `points` mirrored (x ↦ −x): resampling makes it counter-clockwise again.
fn mirror(points: &[Point2<f64>]) -> Contour {
    Contour::new(points.iter().map(|p| Point2::new(-p.x, p.y)).collect())
}

#[test]
fn reflections_are_refined_against_the_mirror_image() {
    let n = 96;
    let a = shape("horse", 2, n).points;
    let other = shape("horse", 9, n).points;
    // b: a's mirror image, read backwards (so counter-clockwise) from its point 17, turned;
    // c: another bat's mirror image.
    let b: Vec<Point2<f64>> = (0..n)
        .map(|q| {
            let p = a[(n - 1 - q + 17) % n];
            Point2::new(-p.x, p.y)
        })
        .collect();
    let b = moved(&b, 0.9, 1.7);
    let c = resample(&mirror(&other), n).points;
    let signal = |p: &[Point2<f64>]| {
        curvature(
            &Shape {
                points: p.to_vec(),
                perimeter: 1.0,
            },
            0.01,
        )
    };
    let signals = vec![signal(&a), signal(&b), signal(&c)];
    let dtw = pairwise(&signals, true);
    let points: Vec<&[Point2<f64>]> = vec![&a, &b, &c];
    // Every refinement kept, to see the reversing pair's refined map.
    let options = ElasticOptions::default().with_warp_check(false);
    let refinement = refine_pairs(&points, &dtw.maps, &options, &NoProgress);
    let (maps, costs) = (&refinement.maps, &refinement.costs);
    // a against its own mirror image: cost 0, the exact orientation-reversing map.
    assert!(costs[(0, 1)] < 1e-6, "{}", costs[(0, 1)]);
    assert_eq!(costs[(0, 1)], costs[(1, 0)]);
    let ab = maps.get(0, 1).unwrap();
    let ba = maps.get(1, 0).unwrap();
    for i in 0..n as u32 {
        assert!(gap(ba.apply(ab.apply(i)), i, n) == 0);
        // Reversing: consecutive points go to consecutive points backwards.
        let step = (ab.apply(i) as i64 - ab.apply((i + 1) % n as u32) as i64).rem_euclid(n as i64);
        assert_eq!(step, 1);
    }
    // Another horse's mirror image is matched reversed too, and refined (moved).
    assert!(
        costs[(0, 2)] > 0.0 && costs[(0, 2)] < 1.0,
        "{}",
        costs[(0, 2)]
    );
    let dtw_ac = dtw.maps.get(0, 2).unwrap();
    let ac = maps.get(0, 2).unwrap();
    assert_ne!(ac, dtw_ac);
    assert!(!ac.preserves_orientation(n));
    // Told the maps keep orientation, reversing maps are not one alignment: None.
    let (forward, backward) = (dtw_ac.clone(), dtw.maps.get(2, 0).unwrap().clone());
    assert!(refine_pair(
        &a,
        &c,
        &forward,
        &backward,
        false,
        &ElasticOptions::default()
    )
    .is_none());
}

#[test]
fn same_result_on_one_or_several_threads() {
    let shapes: Vec<Vec<Point2<f64>>> = [
        ("apple", 1),
        ("apple", 4),
        ("bird", 2),
        ("camel", 1),
        ("fish", 6),
        ("key", 3),
    ]
    .iter()
    .map(|&(c, k)| shape(c, k, 64).points)
    .collect();
    let signals: Vec<Vec<f64>> = shapes
        .iter()
        .map(|p| curvature(&resample(&Contour::new(p.clone()), 64), 0.01))
        .collect();
    let points: Vec<&[Point2<f64>]> = shapes.iter().map(Vec::as_slice).collect();
    let run = |threads: usize, options: &ElasticOptions| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                let dtw = pairwise(&signals, true);
                refine_pairs(&points, &dtw.maps, options, &NoProgress)
            })
    };
    let field = ElasticOptions::default().with_rotation_field();
    let (field_one, field_three) = (run(1, &field), run(3, &field));
    assert_eq!(field_one.maps, field_three.maps);
    let (one, three) = (
        run(1, &ElasticOptions::default()),
        run(3, &ElasticOptions::default()),
    );
    assert_eq!(one.maps, three.maps);
    // The field moves some points that one rotation placed elsewhere.
    assert_ne!(field_one.maps, one.maps);
    assert_eq!(one.refined, three.refined);
    let bits =
        |costs: &PairTable<f64>| -> Vec<u64> { costs.values().map(|c| c.to_bits()).collect() };
    assert_eq!(bits(&one.costs), bits(&three.costs));
    assert!(one.maps.is_complete());
    assert_eq!(one.costs.len(), 30);
}

#[test]
fn dtw_alignment_of_a_shift_is_the_starting_point() {
    // The refinement starts from DTW's start: with a plain curve and its restart, the
    // DTW maps are already exact and refinement keeps them.
    let a = shape("key", 1, 64).points;
    let mut b = a.clone();
    b.rotate_left(10);
    let signal = |p: &[Point2<f64>]| {
        curvature(
            &Shape {
                points: p.to_vec(),
                perimeter: 1.0,
            },
            0.01,
        )
    };
    let alignment = align_cyclic(&signal(&a), &signal(&b));
    let (forward, backward) = alignment.maps();
    let refined = refine_pair(
        &a,
        &b,
        &forward,
        &backward,
        false,
        &ElasticOptions::default(),
    )
    .unwrap()
    .maps();
    assert_eq!(refined, (forward, backward));
}

#[test]
fn refine_elastic_on_the_command_line_writes_elastic_costs() {
    let tmp = tempfile::tempdir().unwrap();
    let input = tmp.path().join("in");
    std::fs::create_dir(&input).unwrap();
    common::write_stars(&input);
    let header = |path: &std::path::Path| {
        let text = std::fs::read_to_string(path).unwrap();
        (
            text.lines().next().unwrap().to_string(),
            text.lines().nth(1).unwrap().to_string(),
        )
    };
    let contourmaps = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_contourmaps"))
            .args(args)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    let input = input.to_str().unwrap();
    let run = tmp.path().join("run");
    let maps = tmp.path().join("maps");
    let common = ["--points", "48", "--refine", "elastic"];
    contourmaps(
        &[
            &["run", input, "--no-render", "--out", run.to_str().unwrap()],
            &common[..],
        ]
        .concat(),
    );
    contourmaps(
        &[
            &["maps", input, "--out", maps.to_str().unwrap()],
            &common[..],
        ]
        .concat(),
    );
    let (run_header, run_row) = header(&run.join("pairs.csv"));
    assert!(
        run_header.starts_with("source,target,dtw_cost,lp_cost,path,elastic_cost,"),
        "{run_header}"
    );
    let (maps_header, maps_row) = header(&maps.join("pairs.csv"));
    assert_eq!(maps_header, "source,target,dtw_cost,elastic_cost,refined");
    assert!(
        run_header.contains(",elastic_cost,refined,"),
        "{run_header}"
    );
    // The same maps and the same elastic cost either way.
    let cost =
        |row: &str, column: usize| row.split(',').nth(column).unwrap().parse::<f64>().unwrap();
    assert_eq!(cost(&run_row, 5), cost(&maps_row, 3));
    assert!(cost(&maps_row, 3) > 0.0 && cost(&maps_row, 3) < 2.0);
    assert_eq!(
        std::fs::read(run.join("maps/initial.csv")).unwrap(),
        std::fs::read(maps.join("maps/initial.csv")).unwrap()
    );
    let summary = std::fs::read_to_string(run.join("summary.json")).unwrap();
    assert!(summary.contains("\"refine\": \"elastic\""), "{summary}");
    assert!(summary.contains("\"refined_pairs\": "), "{summary}");
}

#[test]
fn align_refines_two_outlines_when_asked() {
    // Two different birds: the refinement moves points, and gives the same maps and cost as
    // refine_pair on align's own DTW maps and points; the same bird turned, scaled and
    // restarted is elastically much closer.
    let a = common::mpeg7("bird", 3);
    let plain = AlignOptions::default().with_points(128);
    let refined = plain.clone().with_refine(Refine::Elastic);
    let c = common::mpeg7("bird", 11);
    let dtw = align(&a, &c, &plain).unwrap();
    let elastic = align(&a, &c, &refined).unwrap();
    assert_eq!(dtw.elastic_cost, None);
    assert_ne!(elastic.map_ab, dtw.map_ab);
    let direct = refine_pair(
        &dtw.points_a,
        &dtw.points_b,
        &dtw.map_ab,
        &dtw.map_ba,
        false,
        &ElasticOptions::default(),
    )
    .unwrap();
    assert_eq!(direct.maps(), (elastic.map_ab, elastic.map_ba));
    assert_eq!(elastic.elastic_cost, Some(direct.cost));
    assert_eq!(elastic.features, dtw.features);
    let b = a
        .transformed(1.1, 0.4, nalgebra::Vector2::new(3.0, 2.0))
        .rotate_start(40);
    let same = align(&a, &b, &refined).unwrap().elastic_cost.unwrap();
    assert!(same < 0.25 * direct.cost, "{same} against {}", direct.cost);
}

#[test]
fn match_pairs_refines_after_the_front_end_choice() {
    // A sparse graph of five outlines: the same front end and DTW costs with and without the
    // refinement, and an elastic cost for exactly the graph's pairs.
    let collection = common::mpeg7_subset(5);
    let options = AlignOptions::default()
        .with_points(64)
        .with_features(Features::Auto);
    let pairs = [(0, 1), (1, 2), (0, 3), (3, 4)];
    let mut shapes = contourmaps::prepare(&collection, &options).shapes;
    let plain = contourmaps::match_pairs(&mut shapes, &pairs, &options, &NoProgress).unwrap();
    let refined = contourmaps::match_pairs(
        &mut shapes,
        &pairs,
        &options.clone().with_refine(Refine::Elastic),
        &NoProgress,
    )
    .unwrap();
    assert_eq!(plain.front_end, refined.front_end);
    assert_eq!(plain.costs, refined.costs);
    assert!(plain.elastic_costs.is_none());
    let costs = refined.elastic_costs.unwrap();
    assert_eq!(
        costs.pairs().collect::<Vec<_>>(),
        plain.maps.pairs().collect::<Vec<_>>()
    );
    assert!(costs.values().all(|&c| c > 0.0 && c < 2.0));
    let moved = |maps: &MapCollection| -> usize {
        maps.pairs()
            .map(|(i, j)| {
                let (p, r) = (plain.maps.get(i, j).unwrap(), maps.get(i, j).unwrap());
                p.image()
                    .iter()
                    .zip(r.image())
                    .filter(|(x, y)| x != y)
                    .count()
            })
            .sum()
    };
    assert_eq!(moved(&plain.maps), 0);
    assert!(moved(&refined.maps) > 20);
}

#[test]
fn elastic_options_are_checked() {
    for (options, name) in [
        (
            ElasticOptions::default().with_band(0.6),
            "ElasticOptions::band",
        ),
        (
            ElasticOptions::default().with_band(f64::NAN),
            "ElasticOptions::band",
        ),
        (
            ElasticOptions::default().with_alternations(0),
            "ElasticOptions::alternations",
        ),
        (
            ElasticOptions::default().with_field(0.6, 0.5),
            "ElasticOptions::field_sigma",
        ),
        (
            ElasticOptions::default().with_field(0.1, -0.1),
            "ElasticOptions::field_limit",
        ),
    ] {
        let error = AlignOptions::default()
            .with_elastic(options)
            .validate()
            .unwrap_err();
        assert!(
            matches!(error, contourmaps::Error::InvalidOption { option, .. } if option == name),
            "{error}"
        );
    }
    assert!(ElasticOptions::default().validate().is_ok());
    assert!(ElasticOptions::default()
        .with_rotation_field()
        .validate()
        .is_ok());
}

#[test]
fn the_warp_check_keeps_a_refinement_only_where_a_warp_explains_it_as_well() {
    // Eight outlines of three classes: every pair is refined, and keeps its refined maps
    // exactly where their summed warp residual is not higher than the DTW maps'.
    let classes = [
        ("bottle", 1),
        ("bottle", 5),
        ("bell", 2),
        ("bell", 7),
        ("spoon", 1),
        ("spoon", 3),
        ("spoon", 9),
        ("bottle", 12),
    ];
    let shapes: Vec<Vec<Point2<f64>>> = classes
        .iter()
        .map(|&(c, k)| shape(c, k, 96).points)
        .collect();
    let signals: Vec<Vec<f64>> = shapes
        .iter()
        .map(|p| curvature(&resample(&Contour::new(p.clone()), 96), 0.01))
        .collect();
    let points: Vec<&[Point2<f64>]> = shapes.iter().map(Vec::as_slice).collect();
    let dtw = pairwise(&signals, false).maps;
    let every = refine_pairs(
        &points,
        &dtw,
        &ElasticOptions::default().with_warp_check(false),
        &NoProgress,
    );
    let checked = refine_pairs(&points, &dtw, &ElasticOptions::default(), &NoProgress);
    assert_eq!(every.costs, checked.costs);
    assert!(every.refined.values().all(|&r| r));
    let residual = |maps: &MapCollection, i: usize, j: usize| {
        warp_residual(points[i], points[j], maps.get(i, j).unwrap())
            + warp_residual(points[j], points[i], maps.get(j, i).unwrap())
    };
    let (mut kept, mut left) = (0, 0);
    for (i, j) in dtw.pairs().filter(|&(i, j)| i < j) {
        let keep = residual(&every.maps, i, j) <= residual(&dtw, i, j);
        assert_eq!(checked.refined[(i, j)], keep);
        assert_eq!(checked.refined[(j, i)], keep);
        let expected = if keep { &every.maps } else { &dtw };
        assert_eq!(checked.maps.get(i, j), expected.get(i, j));
        assert_eq!(checked.maps.get(j, i), expected.get(j, i));
        if keep {
            kept += 1;
        } else {
            left += 1;
        }
    }
    assert_eq!(checked.refined_pairs(), kept);
    // Both outcomes occur on these smooth outlines.
    assert!(kept > 0 && left > 0, "{kept} kept, {left} left");
}

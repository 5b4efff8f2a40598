//! The shapes to check (`shapes.csv`'s trust columns, [`contourmaps::assess_trust`]): a
//! collection of half-turn-symmetric outlines is ambiguous shape by shape, keeps curvature
//! under `--features auto` and is flagged where the optimization overturned its maps, one
//! without symmetry is not flagged, and a collection of one outline copied says so.

mod common;

use common::star;
use contourmaps::{
    run, Collection, Features, Flag, InputShape, NoProgress, RunOptions, TrustOptions,
};

/// An outline r(t) = 3 + Σ harmonics of 80 vertices, re-started at vertex `start`.
fn outline(harmonics: &[(f64, f64, f64)], start: usize) -> contourmaps::Contour {
    outline_of(harmonics, 80, start)
}

/// An outline r(t) = 3 + Σ harmonics of `vertices` vertices, re-started at vertex `start`.
fn outline_of(
    harmonics: &[(f64, f64, f64)],
    vertices: usize,
    start: usize,
) -> contourmaps::Contour {
    let radii: Vec<f64> = (0..vertices)
        .map(|k| {
            let t = k as f64 / vertices as f64 * std::f64::consts::TAU;
            3.0 + harmonics
                .iter()
                .map(|&(order, amplitude, phase)| amplitude * (order * t + phase).cos())
                .sum::<f64>()
        })
        .collect();
    star(&radii).rotate_start(start)
}

fn collection(shapes: Vec<contourmaps::Contour>) -> Collection {
    Collection::from_shapes(
        shapes
            .into_iter()
            .enumerate()
            .map(|(k, c)| InputShape::new(format!("s{k:02}"), c))
            .collect(),
    )
}

fn options() -> RunOptions {
    RunOptions::default().with_align(contourmaps::AlignOptions::default().with_points(64))
}

#[test]
fn half_turn_symmetric_outlines_are_ambiguous_keep_curvature_and_are_flagged_where_contested() {
    // Even harmonics only: every outline is its own half-turn, differently in each shape.
    let shapes: Vec<_> = (0..8)
        .map(|s| {
            let v = s as f64;
            outline(&[(2.0, 1.0, 0.0), (4.0, 0.25 + 0.03 * v, 0.2 * v)], 7 * s)
        })
        .collect();
    let result = run(&collection(shapes.clone()), &options(), &NoProgress).unwrap();
    let front_end = result.front_end.as_ref().unwrap();
    assert!(front_end.self_ambiguous >= 0.5, "{front_end:?}");
    assert_eq!(front_end.features, Features::Curvature);
    let contested = TrustOptions::default().contested;
    for trust in &result.trust.shapes {
        assert!(
            trust.ambiguity >= 0.5 && trust.coherence >= 0.8,
            "{trust:?}"
        );
        // Flagged exactly where the optimization overturned enough of its maps.
        let overturned = trust.overturned >= contested;
        assert_eq!(
            trust.flags.contains(&Flag::Ambiguous),
            overturned,
            "{trust:?}"
        );
        if overturned {
            assert!(trust.reason.contains("overturned"), "{}", trust.reason);
        }
    }
    assert!(!result.trust.congruent);
    // Asking for no contest flags every shape, each with the landmark that would settle it.
    let all = options().with_trust(TrustOptions::default().with_contested(0.0));
    let result = run(&collection(shapes), &all, &NoProgress).unwrap();
    for trust in &result.trust.shapes {
        assert!(trust.flags.contains(&Flag::Ambiguous), "{trust:?}");
        assert!(
            trust.reason.contains("second solution") && trust.reason.contains("landmark"),
            "{}",
            trust.reason
        );
    }
    assert_eq!(result.trust.flagged_count(), 8);
}

#[test]
fn outlines_without_symmetry_are_not_flagged() {
    // A first harmonic tells the two ends apart.
    let shapes = (0..8)
        .map(|s| {
            let v = s as f64;
            outline(
                &[
                    (1.0, 0.6, 0.0),
                    (2.0, 0.8, 0.1),
                    (3.0, 0.3 + 0.02 * v, 0.15 * v),
                ],
                5 * s,
            )
        })
        .collect();
    let result = run(&collection(shapes), &options(), &NoProgress).unwrap();
    assert_eq!(result.trust.flagged_count(), 0, "{:?}", result.trust.shapes);
    assert!(result
        .trust
        .shapes
        .iter()
        .all(|t| t.group == 1 && t.reason.is_empty()));
    assert!(result.trust.warning().is_none());
}

#[test]
fn a_collection_of_one_outline_says_so() {
    // One outline copied, moved, scaled and turned (the same file copied, or frames of one
    // picture). Not re-started: a start point a fraction of a sample away puts this
    // three-lobed outline's curvature peaks between samples at 64 points, and such copies
    // differ by up to 0.11 per point, above CONGRUENT_EXCESS (its doc).
    let shapes = (0..5)
        .map(|s| {
            let v = s as f64;
            outline(&[(1.0, 0.6, 0.0), (3.0, 0.4, 0.5)], 0).transformed(
                0.7 * v,
                1.0 + 0.5 * v,
                nalgebra::Vector2::new(10.0 * v, -3.0 * v),
            )
        })
        .collect();
    let result = run(&collection(shapes), &options(), &NoProgress).unwrap();
    assert!(result.trust.congruent);
    let warning = result.trust.warning().unwrap();
    assert!(
        warning.contains("all 5 outlines are congruent"),
        "{warning}"
    );
}

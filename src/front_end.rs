//! [`Features::Auto`]: choosing the front end per collection by how well a smooth warp of the
//! plane explains its DTW maps ([`warp_residual`]).
//!
//! Every candidate's DTW maps are computed and scored by their mean warp residual; a wrong
//! map folds the plane, so the front end with fewer wrong maps scores lower. The paper's
//! curvature is kept unless another candidate's score is below [`SWITCH_MARGIN`] times its
//! own: near ties are noise, and a wrong switch costs more than a missed one.

use crate::features::Features;
pub use crate::planar_fit::{mean_warp_residual, warp_residual, WARP_DEGREE};

/// Another front end replaces curvature only when its mean warp residual is below this
/// fraction of curvature's. Chosen on the tuning collections (docs/quality.md): 0.85 and 0.9
/// gave the same, best, results there, and 0.85 is the more cautious.
pub const SWITCH_MARGIN: f64 = 0.85;

/// One candidate front end and the mean warp residual of its DTW maps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// The front end.
    pub features: Features,
    /// [`crate::planar_fit::mean_warp_residual`] of its DTW maps.
    pub residual: f64,
}

/// The front end a run used, and how it was chosen.
#[derive(Debug, Clone, PartialEq)]
pub struct FrontEnd {
    /// The front end whose maps the run kept (never [`Features::Auto`]).
    pub features: Features,
    /// Under [`Features::Auto`], every candidate's score, in [`Features::CANDIDATES`] order;
    /// empty when the front end was given.
    pub candidates: Vec<Candidate>,
    /// Under [`Features::Auto`], the share of shapes that are *self-ambiguous*: turned to their
    /// own second solution they match themselves as well as they match the median other shape
    /// (a half-turn symmetry, or a part like another part). At [`SELF_AMBIGUOUS_SHARE`] or
    /// more, the warp residual cannot see which of two solutions a map took (a half-turn is a
    /// rigid motion, which every warp explains), so it does not decide alone: curvature, the
    /// paper's front end, is kept. 0 when the front end was given.
    pub self_ambiguous: f64,
    /// Under [`Features::Auto`], how many pairs the candidates were scored on: every pair
    /// aligned, up to [`crate::AUTO_SAMPLE`]; a fixed random sample of that many
    /// past it. 0 when the front end was given.
    pub scored_pairs: usize,
}

/// The share of self-ambiguous shapes ([`FrontEnd::self_ambiguous`]) from which
/// [`Features::Auto`] keeps curvature whatever the warp residuals say.
pub const SELF_AMBIGUOUS_SHARE: f64 = 0.5;

/// The share of shapes that are self-ambiguous ([`FrontEnd::self_ambiguous`]), judged on
/// every shape's curvature signal over the pairs a run aligns, as [`Features::Auto`] measures
/// it in [`crate::match_pairs`].
///
/// # Complexity
/// One cyclic DTW per shape against itself turned, on the pairs' signals (see `trust`).
pub fn self_ambiguous_share(
    curvature: &[&crate::features::Signal],
    pairs: &[(usize, usize)],
    step_penalty: f64,
) -> f64 {
    let twins = crate::trust::self_ambiguous_signals(curvature, pairs, step_penalty);
    twins.iter().filter(|&&t| t).count() as f64 / curvature.len().max(1) as f64
}

/// The front end [`Features::Auto`] keeps given the candidates' scores and the collection's
/// [`self_ambiguous_share`]: curvature from [`SELF_AMBIGUOUS_SHARE`] on, else [`choose`].
///
/// # Panics
/// When `candidates` is empty.
pub fn choose_front_end(candidates: &[Candidate], self_ambiguous: f64) -> Features {
    if self_ambiguous >= SELF_AMBIGUOUS_SHARE {
        Features::CANDIDATES[0]
    } else {
        choose(candidates)
    }
}

/// The front end [`Features::Auto`] keeps: the first candidate (curvature) unless the
/// lowest-scoring other is below [`SWITCH_MARGIN`] times its score. Ties go to the earlier
/// candidate.
///
/// # Panics
/// When `candidates` is empty.
pub fn choose(candidates: &[Candidate]) -> Features {
    let (first, others) = candidates.split_first().expect("at least one candidate");
    // `min_by` keeps the first of equal minima.
    let best = others
        .iter()
        .min_by(|a, b| a.residual.total_cmp(&b.residual));
    match best {
        Some(b) if b.residual < SWITCH_MARGIN * first.residual => b.features,
        _ => first.features,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn candidates(scores: [f64; 3]) -> Vec<Candidate> {
        Features::CANDIDATES
            .iter()
            .zip(scores)
            .map(|(&features, residual)| Candidate { features, residual })
            .collect()
    }

    #[test]
    fn curvature_is_kept_unless_another_is_clearly_better() {
        assert_eq!(
            choose(&candidates([0.10, 0.09, 0.095])),
            Features::Curvature
        );
        assert_eq!(choose(&candidates([0.10, 0.086, 0.2])), Features::Curvature);
        assert_eq!(
            choose(&candidates([0.10, 0.084, 0.2])),
            Features::MultiScale
        );
        assert_eq!(choose(&candidates([0.10, 0.08, 0.05])), Features::Turning);
        // Equal scores among the others: the earlier one.
        assert_eq!(
            choose(&candidates([0.10, 0.05, 0.05])),
            Features::MultiScale
        );
        assert_eq!(choose(&candidates([0.0, 0.0, 0.0])), Features::Curvature);
    }
}

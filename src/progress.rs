//! `Progress`: how long stages report their progress, how Algorithm 1 shows its iterates, and
//! how a caller asks a run to stop.

use crate::MapCollection;

/// Told of the progress of long stages (the CLI draws bars; [`NoProgress`] is silent), and
/// shown every collection Algorithm 1 produces.
///
/// Every method has a default that does nothing. Stages are not nested: each `start` is
/// followed by `advance`s and one `finish`. Methods take `&self` and may be called from worker
/// threads, so implementations keep their state behind a lock or atomics.
pub trait Progress: Sync {
    /// A stage with `total` steps begins (`stage` says what a step is, e.g. "pairwise DTW
    /// (3 front ends × 190 pairs)").
    fn start(&self, _stage: &str, _total: u64) {}
    /// `steps` more steps of the current stage are done.
    fn advance(&self, _steps: u64) {}
    /// The current stage is done.
    fn finish(&self) {}
    /// Algorithm 1 (or a baseline) produced the collection Mᵏ (`iteration` k, M⁰ first, before
    /// its LP is solved): for evaluating every iterate as it appears.
    fn iterate(&self, _iteration: usize, _maps: &MapCollection) {}
    /// True once the caller wants the work stopped (an interactive user pressed Ctrl-C, say).
    /// Polled between pairs of the matching stage and between rounds of the optimization,
    /// which then return [`crate::Error::Cancelled`] instead of finishing: a stop waits at
    /// most for the pairs in flight or the round's LP. Cheap to call, from any thread.
    fn cancelled(&self) -> bool {
        false
    }
}

/// A [`Progress`] that reports nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoProgress;

impl Progress for NoProgress {}

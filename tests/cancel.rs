//! `Progress::cancelled`: a run stops between pairs and between rounds with
//! `Error::Cancelled`, and a progress that never cancels changes nothing.

mod common;

use common::mpeg7_subset;
use contourmaps::{
    improve, run, AlignOptions, Error, Features, ImproveOptions, MapCollection, Metric, NoProgress,
    Progress, RunOptions,
};
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};

/// Cancels once `after` pairs have been aligned; counts the pairs aligned and the iterates
/// shown.
struct StopAfter {
    after: u64,
    aligned: AtomicU64,
    iterates: AtomicUsize,
    /// Cancel once this many iterates were shown (usize::MAX: never).
    rounds: usize,
}

impl StopAfter {
    fn new(after: u64, rounds: usize) -> Self {
        StopAfter {
            after,
            aligned: AtomicU64::new(0),
            iterates: AtomicUsize::new(0),
            rounds,
        }
    }
}

impl Progress for StopAfter {
    fn advance(&self, steps: u64) {
        self.aligned.fetch_add(steps, Ordering::SeqCst);
    }
    fn iterate(&self, _iteration: usize, _maps: &MapCollection) {
        self.iterates.fetch_add(1, Ordering::SeqCst);
    }
    fn cancelled(&self) -> bool {
        self.aligned.load(Ordering::SeqCst) >= self.after
            || self.iterates.load(Ordering::SeqCst) >= self.rounds
    }
}

fn options() -> RunOptions {
    RunOptions::default().with_align(
        AlignOptions::default()
            .with_points(64)
            .with_features(Features::Curvature),
    )
}

#[test]
fn a_cancelled_matching_stops_between_pairs() {
    // 12 shapes: 66 pairs; stop after 5.
    let collection = mpeg7_subset(12);
    let progress = StopAfter::new(5, usize::MAX);
    let error = run(&collection, &options(), &progress).unwrap_err();
    assert!(matches!(error, Error::Cancelled), "{error}");
    // The pairs already started finish (at most one per worker thread); the rest are skipped.
    let aligned = progress.aligned.load(Ordering::SeqCst);
    let threads = rayon::current_num_threads() as u64;
    assert!(aligned >= 5 && aligned < 5 + threads, "{aligned} aligned");
    assert_eq!(progress.iterates.load(Ordering::SeqCst), 0);
    // Under auto, too: no second front end is tried.
    let auto = options().with_align(AlignOptions::default().with_points(64));
    let progress = StopAfter::new(70, usize::MAX);
    assert!(matches!(
        run(&collection, &auto, &progress),
        Err(Error::Cancelled)
    ));
    assert!(progress.aligned.load(Ordering::SeqCst) < 70 + threads);
}

#[test]
fn a_cancelled_optimization_stops_between_rounds() {
    let collection = mpeg7_subset(8);
    let maps = common::curvature_maps(&collection, 64, None);
    let metrics = vec![Metric::Uniform { len: 64 }; 8];
    let improve_options = ImproveOptions::default();
    let whole = improve(&maps, &metrics, None, &improve_options, &NoProgress).unwrap();
    assert!(whole.iterations.len() >= 2, "the test needs two rounds");
    // Cancelled once M¹ was shown: M⁰'s round ran, M¹'s did not.
    let progress = StopAfter::new(u64::MAX, 2);
    let error = improve(&maps, &metrics, None, &improve_options, &progress).unwrap_err();
    assert!(matches!(error, Error::Cancelled), "{error}");
    assert_eq!(progress.iterates.load(Ordering::SeqCst), 2);
    // Through run's evaluating wrapper too.
    let progress = StopAfter::new(u64::MAX, 1);
    assert!(matches!(
        run(&collection, &options(), &progress),
        Err(Error::Cancelled)
    ));
    assert_eq!(progress.iterates.load(Ordering::SeqCst), 1);
}

#[test]
fn a_progress_that_never_cancels_changes_nothing() {
    let collection = mpeg7_subset(6);
    let quiet = run(&collection, &options(), &NoProgress).unwrap();
    let watched = run(
        &collection,
        &options(),
        &StopAfter::new(u64::MAX, usize::MAX),
    )
    .unwrap();
    assert_eq!(quiet.initial, watched.initial);
    assert_eq!(quiet.final_maps(), watched.final_maps());
}

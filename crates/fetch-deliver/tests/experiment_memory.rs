//! Regression test: an experiment's memory does not grow with its runs.
//!
//! `run_experiment` used to keep every scenario run whole, with its task
//! tree and every rollout's tree: 1000 runs peaked at 11.7 GB. It now keeps
//! each run's transport results only. A counting allocator measures the peak
//! of live heap bytes of 4 runs and of 24 runs; with the trees kept, the
//! second would be about six times the first.

#![allow(clippy::unwrap_used)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use prospect_fetch_deliver::experiment::{ExperimentConfig, run_experiment};
use prospect_fetch_deliver::{Domain, ProjectionSettings, Scene};

struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator and only counts bytes.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let now = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// The peak of live heap bytes above the level before, over an experiment
/// of `runs` runs on one thread.
fn peak_bytes(domain: &std::sync::Arc<Domain>, runs: usize) -> usize {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let before = LIVE.load(Ordering::Relaxed);
    PEAK.store(before, Ordering::Relaxed);
    let config = ExperimentConfig {
        runs,
        seed: 3,
        projection: ProjectionSettings::default(),
        reprojection: None,
    };
    let report = pool.install(|| run_experiment(domain, &config, &|| {}).unwrap());
    assert_eq!(report.runs, runs);
    PEAK.load(Ordering::Relaxed).saturating_sub(before)
}

#[test]
fn experiment_memory_does_not_grow_with_runs() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/breakfast.toml");
    let domain = Domain::new(Scene::load(&path).unwrap()).unwrap();
    let few = peak_bytes(&domain, 4);
    let many = peak_bytes(&domain, 24);
    eprintln!("peak live heap: 4 runs {few} B, 24 runs {many} B");
    assert!(
        (many as f64) < 2.0 * few as f64,
        "24 runs peaked at {many} B, 4 runs at {few} B: runs are being kept"
    );
}

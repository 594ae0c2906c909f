//! Benchmarks of the designator hot paths a rollout uses.
//!
//! Run with `cargo bench -p prospect-designators --bench designators`.

use std::sync::Arc;

use divan::Bencher;
use prospect_designators::{Designator, Kind, Resolver, Rules, Solutions};

fn main() {
    divan::main();
}

const TEXT: &str = "(an action (type picking-up) (object (the object (type cup) \
    (pose #pose(1.2 0.4 0.9 0.0 0.0 0.7071 0.7071)))) (arm left) (grasp front) \
    (trajectory [#pose(1 0 1 0 0 0 1) #pose(1.1 0 1 0 0 0 1)]))";

#[divan::bench]
fn parse(bencher: Bencher) {
    bencher.bench(|| divan::black_box(TEXT).parse::<Designator>());
}

#[divan::bench]
fn print(bencher: Bencher) {
    let d: Designator = TEXT.parse().unwrap_or_else(|_| Designator::action("x"));
    bencher.bench(|| divan::black_box(&d).to_string());
}

/// Building `(an action (type picking-up) (arm left))` with one more key.
#[divan::bench]
fn with_key(bencher: Bencher) {
    let d = Designator::action("picking-up").with("arm", "left");
    bencher.bench(|| divan::black_box(&d).clone().with("grasp", "front"));
}

/// A fresh resolver per iteration: first solution, then four next ones.
#[divan::bench]
fn resolve_five_solutions(bencher: Bencher) {
    let mut rules: Rules<u64> = Rules::default();
    rules.register(Kind::Location, "base", |d: &Designator, _: &mut u64| {
        let d = d.clone();
        Solutions::from_fn(move |rng: &mut u64| {
            *rng = rng.wrapping_mul(6364136223846793005).wrapping_add(1);
            Some(d.clone().with("x", (*rng >> 11) as f64 * 1e-16))
        })
    });
    let rules = Arc::new(rules);
    let loc = Designator::of(Kind::Location, "base");
    bencher.bench(|| {
        let mut resolver = Resolver::new(rules.clone());
        let mut rng = 7u64;
        let mut d = resolver.reference(&loc, &mut rng).ok().flatten();
        for _ in 0..4 {
            d = d.and_then(|g| resolver.next_solution(&g, &mut rng).ok().flatten());
        }
        d
    });
}

//! Replays every input of the seed corpora `fuzz/corpus/<target>/` (the
//! `crash-*` regression inputs among them) through the check of its target,
//! so `cargo test` on stable keeps them passing between fuzzing runs. The
//! inputs fuzzing found later (`fuzz/target/corpus/`, not in git) are not
//! replayed.

// A failed replay fails its test by a panic naming the inputs.
#![allow(clippy::panic)]

use std::any::Any;
use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::path::{Path, PathBuf};

use prospect_fuzz_checks::{Scratch, repo_root};

/// Runs `check` on every file of `fuzz/corpus/<target>/` (hidden files,
/// which are not in git, aside) and fails naming each input that panicked.
fn replay(target: &str, check: impl Fn(&[u8])) {
    let dir = repo_root().join("fuzz/corpus").join(target);
    let inputs = corpus(&dir);
    assert!(!inputs.is_empty(), "{}: no inputs", dir.display());
    let mut failures = Vec::new();
    for input in &inputs {
        let data = match std::fs::read(input) {
            Ok(d) => d,
            Err(e) => panic!("{}: {e}", input.display()),
        };
        if let Err(payload) = catch_unwind(AssertUnwindSafe(|| check(&data))) {
            failures.push(format!("{}: {}", input.display(), message(&*payload)));
        }
    }
    let crashes = inputs
        .iter()
        .filter(|p| name(p).starts_with("crash-"))
        .count();
    eprintln!(
        "{target}: replayed {} inputs ({crashes} crash-*) of {}",
        inputs.len(),
        dir.display()
    );
    assert!(
        failures.is_empty(),
        "{target}: {} of {} inputs break the contract:\n{}",
        failures.len(),
        inputs.len(),
        failures.join("\n")
    );
}

/// The files of a corpus directory, sorted; anything else in it fails.
fn corpus(dir: &Path) -> Vec<PathBuf> {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) => panic!("{}: {e}", dir.display()),
    };
    let mut files = Vec::new();
    for entry in entries {
        let path = match entry {
            Ok(e) => e.path(),
            Err(e) => panic!("{}: {e}", dir.display()),
        };
        if name(&path).starts_with('.') {
            continue;
        }
        assert!(path.is_file(), "{}: not a file", path.display());
        files.push(path);
    }
    files.sort();
    files
}

fn name(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// The message of a panic's payload.
fn message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "(panic without a message)".to_owned()
    }
}

/// Replays `target`'s corpus through a check that needs a scratch
/// directory: one of this test's own under cargo's scratch space, removed
/// afterwards (whether the replay passed or not).
fn replay_in(target: &str, check: fn(&Scratch, &[u8])) {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("fuzz-scratch-{target}-{}", std::process::id()));
    let scratch = match Scratch::create(&dir) {
        Ok(s) => s,
        Err(e) => panic!("fuzz scratch setup: {e}"),
    };
    let replayed = catch_unwind(AssertUnwindSafe(|| {
        replay(target, |data| check(&scratch, data));
    }));
    // Links are removed, not followed.
    let _ = std::fs::remove_dir_all(&dir);
    if let Err(payload) = replayed {
        resume_unwind(payload);
    }
}

#[test]
fn designator_corpus() {
    replay("designator", prospect_fuzz_checks::designator);
}

#[test]
fn query_corpus() {
    replay("query", prospect_fuzz_checks::query);
}

#[test]
fn scene_corpus() {
    replay_in("scene", prospect_fuzz_checks::scene_in);
}

#[test]
fn urdf_corpus() {
    replay_in("urdf", prospect_fuzz_checks::urdf_in);
}

/// The replay goes on past a broken contract and fails naming the input.
#[test]
fn a_broken_contract_names_the_input() {
    let first = std::cell::Cell::new(true);
    let failed = catch_unwind(AssertUnwindSafe(|| {
        replay("query", |_| assert!(!first.replace(false), "broken"));
    }));
    let Err(payload) = failed else {
        panic!("a panicking check passed the replay");
    };
    let message = message(&*payload);
    assert!(
        message.contains(" 1 of ") && message.contains("fuzz/corpus/query/"),
        "{message}"
    );
    assert!(message.contains(".txt: broken"), "{message}");
}

/// The scratch layout reaches the assets the seed scenes refer to.
#[test]
fn the_scratch_directory_links_to_the_assets() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("fuzz-scratch-layout-{}", std::process::id()));
    let scratch = match Scratch::create(&dir) {
        Ok(s) => s,
        Err(e) => panic!("fuzz scratch setup: {e}"),
    };
    // As a scene file in `scenes/` sees them (`../kitchen/kitchen.urdf`).
    let reached = [
        "kitchen/kitchen.urdf",
        "robots/pr2/pr2.toml",
        "objects/milk.urdf",
    ]
    .map(|f| (f, scratch.dir().join("scenes/..").join(f).is_file()));
    let urdf_dir = scratch.dir().join("scenes/urdf").is_dir();
    let _ = std::fs::remove_dir_all(&dir);
    assert!(reached.iter().all(|(_, ok)| *ok), "{reached:?}");
    assert!(urdf_dir, "scenes/urdf is no directory");
}

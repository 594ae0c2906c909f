//! What the fuzz targets share: a scratch directory per process, laid out so
//! that the relative paths of the seed scenes resolve to the real assets.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The repository root (the parent of `fuzz/`).
pub fn repo_root() -> &'static Path {
    static ROOT: OnceLock<PathBuf> = OnceLock::new();
    ROOT.get_or_init(|| {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .parent()
            .map_or_else(|| PathBuf::from(".."), Path::to_path_buf)
    })
}

/// A scratch directory of this process, under `$PROSPECT_FUZZ_SCRATCH` (set
/// by `scripts/fuzz`) or else `fuzz/target/scratch/`:
///
/// ```text
/// <scratch>/scenes/          fuzzed scene files are written here
/// <scratch>/scenes/urdf   -> tests/scenes/urdf
/// <scratch>/kitchen       -> assets/kitchen
/// <scratch>/objects       -> assets/objects
/// <scratch>/robots        -> assets/robots
/// <scratch>/urdf/            fuzzed URDF files are written here
/// ```
///
/// so a scene of `assets/scenes/` (`../kitchen/kitchen.urdf`) or of
/// `tests/scenes/` with `../../assets/` replaced by `../` loads as it is.
pub fn scratch() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let root = repo_root();
        let base = std::env::var_os("PROSPECT_FUZZ_SCRATCH")
            .map_or_else(|| root.join("fuzz/target/scratch"), PathBuf::from);
        let dir = base.join(std::process::id().to_string());
        let must = |r: std::io::Result<()>, what: &Path| {
            if let Err(e) = r {
                panic!("fuzz scratch setup: {}: {e}", what.display());
            }
        };
        for sub in ["scenes", "urdf"] {
            let d = dir.join(sub);
            must(std::fs::create_dir_all(&d), &d);
        }
        for (link, target) in [
            ("kitchen", "assets/kitchen"),
            ("objects", "assets/objects"),
            ("robots", "assets/robots"),
            ("scenes/urdf", "tests/scenes/urdf"),
        ] {
            let l = dir.join(link);
            if !l.exists() {
                must(std::os::unix::fs::symlink(root.join(target), &l), &l);
            }
        }
        dir
    })
}

/// Writes `bytes` to `<scratch>/<name>` and returns the path.
pub fn write_scratch(name: &str, bytes: &[u8]) -> PathBuf {
    let path = scratch().join(name);
    if let Err(e) = std::fs::write(&path, bytes) {
        panic!("fuzz scratch write {}: {e}", path.display());
    }
    path
}

//! The built-in breakfast scene, embedded in every binary that links this
//! crate: the scene file and every file it refers to (kitchen, PR2 URDF and
//! description, the objects) are compiled in, so `prospect experiment` and
//! `prospect.Scene.breakfast()` work without the repository's `assets/`.
//!
//! The scene loader reads files ([`crate::scene`] is this crate's one
//! loader), so the embedded files are written once to a folder of the
//! system's temporary directory named after their content hash, and loaded
//! from there like any scene. A folder is written under a temporary name and
//! renamed into place, so concurrent processes never see half a scene.
//!
//! ```
//! let scene = prospect_fetch_deliver::builtin::breakfast()?;
//! assert_eq!(scene.transports.len(), 5);
//! # Ok::<(), prospect_fetch_deliver::FetchDeliverError>(())
//! ```

use std::hash::{Hash, Hasher};
use std::path::{Path, PathBuf};

use crate::error::FetchDeliverError;
use crate::scene::Scene;

/// The embedded files, by path relative to `assets/`.
const FILES: &[(&str, &str)] = &[
    (
        "scenes/breakfast.toml",
        include_str!("../../../assets/scenes/breakfast.toml"),
    ),
    (
        "kitchen/kitchen.urdf",
        include_str!("../../../assets/kitchen/kitchen.urdf"),
    ),
    (
        "robots/pr2/pr2.urdf",
        include_str!("../../../assets/robots/pr2/pr2.urdf"),
    ),
    (
        "robots/pr2/pr2.toml",
        include_str!("../../../assets/robots/pr2/pr2.toml"),
    ),
    (
        "objects/milk.urdf",
        include_str!("../../../assets/objects/milk.urdf"),
    ),
    (
        "objects/cup.urdf",
        include_str!("../../../assets/objects/cup.urdf"),
    ),
    (
        "objects/breakfast_cereal.urdf",
        include_str!("../../../assets/objects/breakfast_cereal.urdf"),
    ),
    (
        "objects/bowl.urdf",
        include_str!("../../../assets/objects/bowl.urdf"),
    ),
    (
        "objects/spoon.urdf",
        include_str!("../../../assets/objects/spoon.urdf"),
    ),
    (
        "kitchen/boxes12.urdf",
        include_str!("../../../assets/kitchen/boxes12.urdf"),
    ),
];

/// The path of the embedded scene file inside the written folder.
const SCENE: &str = "scenes/breakfast.toml";

/// The built-in breakfast scene: the PR2 in the kitchen, milk, cup,
/// breakfast cereal, bowl and spoon on the counter, transported one by one
/// to the table in the paper's order.
pub fn breakfast() -> Result<Scene, FetchDeliverError> {
    Scene::load(&breakfast_path()?)
}

/// Where the built-in scene's file is, writing the embedded files first if
/// they are not there yet (e.g. to print it or to start a scene of one's own
/// from it).
pub fn breakfast_path() -> Result<PathBuf, FetchDeliverError> {
    Ok(assets_dir()?.join(SCENE))
}

/// The folder of the embedded assets (`scenes/`, `kitchen/` with the scene's
/// kitchen and a kitchen of 12 boxes, `robots/pr2/`, `objects/`), written
/// first if it is not there yet.
pub fn assets_dir() -> Result<PathBuf, FetchDeliverError> {
    let root = std::env::temp_dir().join(format!("prospect-builtin-{:016x}", content_hash()));
    let scene = root.join(SCENE);
    if scene.is_file() {
        return Ok(root);
    }
    let staging = root.with_extension(format!(
        "partial-{}-{}",
        std::process::id(),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos())
    ));
    write_all(&staging)?;
    if let Err(e) = std::fs::rename(&staging, &root) {
        // Another process may have put the same files there first.
        let _ = std::fs::remove_dir_all(&staging);
        if !scene.is_file() {
            return Err(io_error(&root, &e));
        }
    }
    Ok(root)
}

fn write_all(dir: &Path) -> Result<(), FetchDeliverError> {
    for (relative, text) in FILES {
        let path = dir.join(relative);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| io_error(parent, &e))?;
        }
        std::fs::write(&path, text).map_err(|e| io_error(&path, &e))?;
    }
    Ok(())
}

fn io_error(path: &Path, e: &std::io::Error) -> FetchDeliverError {
    FetchDeliverError::Io {
        file: path.to_path_buf(),
        message: format!("cannot write the built-in scene there: {e}"),
    }
}

/// A hash of the embedded files (stable within one build, which is all the
/// folder name needs).
fn content_hash() -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for (relative, text) in FILES {
        relative.hash(&mut h);
        text.hash(&mut h);
    }
    h.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_scene_is_the_one_in_assets() {
        let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets");
        for (relative, text) in FILES {
            let on_disk = std::fs::read_to_string(assets.join(relative)).unwrap_or_default();
            assert_eq!(&on_disk, text, "{relative} differs from assets/");
        }
    }

    #[test]
    fn the_built_in_scene_loads_twice_from_the_same_folder() {
        let a = breakfast_path().unwrap_or_default();
        let b = breakfast_path().unwrap_or_default();
        assert_eq!(a, b);
        assert!(a.is_file());
        let scene = breakfast();
        assert!(scene.is_ok(), "{:?}", scene.err());
    }
}

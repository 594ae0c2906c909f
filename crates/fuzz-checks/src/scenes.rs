//! Scene loading (crates/fetch-deliver).

use prospect_fetch_deliver::{FetchDeliverError, Scene};

use crate::scratch::{Scratch, scratch};

/// [`scene_in`] the process's [`scratch`] directory.
///
/// # Panics
///
/// As [`scene_in`], and if the scratch directory cannot be laid out.
pub fn scene(data: &[u8]) {
    scene_in(scratch(), data);
}

/// Checks scene loading on `data`: any bytes, written to a scene file in
/// `scratch` (`<dir>/scenes/`, whose relative paths reach the real assets),
/// either load with `Scene::load` or are a `FetchDeliverError`, never a
/// panic; a loaded scene has one object in its initial world per scene
/// object; the scene's own errors (I/O, syntax, invalid) name the scene
/// file, while errors of the files it refers to name those files. (Scenes
/// have no printer, so there is no round trip.)
///
/// # Panics
///
/// If loading panics or breaks the contract, or the file cannot be written.
pub fn scene_in(scratch: &Scratch, data: &[u8]) {
    let file = match scratch.write("scenes", "toml", data) {
        Ok(f) => f,
        Err(e) => panic!("fuzz scratch write: {e}"),
    };
    let path = file.path();
    match Scene::load(path) {
        Ok(scene) => {
            assert_eq!(scene.objects.len(), scene.initial.statics().objects().len());
        }
        Err(
            FetchDeliverError::Io { file, .. }
            | FetchDeliverError::SceneSyntax { file, .. }
            | FetchDeliverError::SceneInvalid { file, .. },
        ) => assert_eq!(file, path, "the error names another file"),
        // Errors of the files the scene refers to name those files.
        Err(_) => {}
    }
}

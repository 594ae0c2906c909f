//! Scene loading (crates/fetch-deliver `Scene::load`): any TOML text, written
//! to a scene file whose relative paths reach the real assets (see
//! `prospect_fuzz::scratch`), either loads or is a `FetchDeliverError`,
//! never a panic; the scene's own errors name the scene file.
//! (Scenes have no printer, so there is no round trip.)
#![no_main]

use libfuzzer_sys::fuzz_target;
use prospect_fetch_deliver::{FetchDeliverError, Scene};

fuzz_target!(|data: &[u8]| {
    let path = prospect_fuzz::write_scratch("scenes/fuzz.toml", data);
    match Scene::load(&path) {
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
});

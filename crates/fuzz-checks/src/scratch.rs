//! Scratch directories for the checks that load files.

use std::io;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

/// The repository root (two levels above this crate's manifest).
pub fn repo_root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest
        .ancestors()
        .nth(2)
        .map_or_else(|| manifest.join("../.."), Path::to_path_buf)
}

/// A directory for the inputs of the [`scene`](crate::scene) and
/// [`urdf`](crate::urdf) checks, laid out so that the relative paths of the
/// seed scenes reach the real assets:
///
/// ```text
/// <dir>/scenes/          scene inputs are written here
/// <dir>/scenes/urdf   -> tests/scenes/urdf
/// <dir>/kitchen       -> assets/kitchen
/// <dir>/objects       -> assets/objects
/// <dir>/robots        -> assets/robots
/// <dir>/urdf/            URDF inputs are written here
/// ```
///
/// so a scene of `assets/scenes/` (`../kitchen/kitchen.urdf`) or of
/// `tests/scenes/` with `../../assets/` replaced by `../` loads as it is.
/// Every input gets a file name of its own ([`Scratch::write`]), so many
/// threads can use one scratch directory at once.
#[derive(Debug)]
pub struct Scratch {
    dir: PathBuf,
    /// The number of the next input file.
    next: AtomicU64,
}

impl Scratch {
    /// Lays out `dir` as a scratch directory, creating it and its
    /// subdirectories and links as needed (links already there are kept).
    ///
    /// # Errors
    ///
    /// The I/O error of a directory or link that could not be created,
    /// with its path.
    pub fn create(dir: impl Into<PathBuf>) -> io::Result<Scratch> {
        let dir = dir.into();
        for sub in ["scenes", "urdf"] {
            let d = dir.join(sub);
            std::fs::create_dir_all(&d).map_err(with_path(&d))?;
        }
        let root = repo_root();
        for (link, target) in [
            ("kitchen", "assets/kitchen"),
            ("objects", "assets/objects"),
            ("robots", "assets/robots"),
            ("scenes/urdf", "tests/scenes/urdf"),
        ] {
            let l = dir.join(link);
            if std::fs::symlink_metadata(&l).is_err() {
                std::os::unix::fs::symlink(root.join(target), &l).map_err(with_path(&l))?;
            }
        }
        Ok(Scratch {
            dir,
            next: AtomicU64::new(0),
        })
    }

    /// The directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Writes `bytes` to a new file `<dir>/<sub>/fuzz-<n>.<extension>`, `n`
    /// counting the files this `Scratch` wrote; the file is removed when the
    /// returned [`ScratchFile`] is dropped.
    ///
    /// # Errors
    ///
    /// The I/O error of writing the file, with its path.
    pub fn write(&self, sub: &str, extension: &str, bytes: &[u8]) -> io::Result<ScratchFile> {
        let n = self.next.fetch_add(1, Ordering::Relaxed);
        let path = self.dir.join(sub).join(format!("fuzz-{n}.{extension}"));
        std::fs::write(&path, bytes).map_err(with_path(&path))?;
        Ok(ScratchFile { path })
    }
}

/// Puts `path` in front of an I/O error's message.
fn with_path(path: &Path) -> impl FnOnce(io::Error) -> io::Error + '_ {
    move |e| io::Error::new(e.kind(), format!("{}: {e}", path.display()))
}

/// An input written by [`Scratch::write`]; dropping it removes the file.
#[derive(Debug)]
pub struct ScratchFile {
    path: PathBuf,
}

impl ScratchFile {
    /// The file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for ScratchFile {
    fn drop(&mut self) {
        // A file left behind (say, the scratch directory was removed) does
        // no harm: the next input gets another name.
        let _ = std::fs::remove_file(&self.path);
    }
}

/// The scratch directory of this process, which [`scene`](crate::scene) and
/// [`urdf`](crate::urdf) use: `<base>/<process id>`, `<base>` being
/// `$PROSPECT_FUZZ_SCRATCH` (set by `scripts/fuzz`) or else
/// `fuzz/target/scratch/` of the repository. Created at the first call and
/// never removed (cargo-fuzz calls the checks many times per process and
/// ends it by exiting).
///
/// # Panics
///
/// If the directory cannot be laid out.
pub fn scratch() -> &'static Scratch {
    static SCRATCH: OnceLock<Scratch> = OnceLock::new();
    SCRATCH.get_or_init(|| {
        let base = std::env::var_os("PROSPECT_FUZZ_SCRATCH")
            .map_or_else(|| repo_root().join("fuzz/target/scratch"), PathBuf::from);
        match Scratch::create(base.join(std::process::id().to_string())) {
            Ok(s) => s,
            Err(e) => panic!("fuzz scratch setup: {e}"),
        }
    })
}

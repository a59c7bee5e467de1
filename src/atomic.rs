//! Files written whole: to a temporary name beside the target, synced, then renamed, so a
//! reader never sees a half-written file. A leaf: it imports nothing of the crate but
//! [`crate::error`], so every layer may use it (the study journal, the output, the figures).
//!
//! ```no_run
//! use wecstudy::atomic::{write_atomic, write_atomic_with};
//! write_atomic("summary.md".as_ref(), b"# study\n")?;
//! write_atomic_with("big.bin".as_ref(), |f| {
//!     use std::io::Write;
//!     f.write_all(&[0u8; 16]).map_err(|e| wecstudy::Error::file("big.bin", e.to_string()))
//! })?;
//! # Ok::<(), wecstudy::Error>(())
//! ```

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::{Error, Result};

/// The temporary name beside `path`: `.<name>.tmp-<pid>`.
fn tmp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

/// Writes `bytes` to `path` through a temporary file and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path, |f| {
        f.write_all(bytes)
            .and_then(|_| f.sync_all())
            .map_err(|e| Error::file(path.display(), format!("cannot write: {e}")))
    })
}

/// Creates a temporary file beside `path`, lets `write` fill it, and renames it into place;
/// on any error the temporary file is removed and `path` is left as it was.
pub fn write_atomic_with(path: &Path, write: impl FnOnce(&mut File) -> Result<()>) -> Result<()> {
    let tmp = tmp_path(path);
    let res = File::create(&tmp)
        .map_err(|e| Error::file(tmp.display(), format!("cannot create: {e}")))
        .and_then(|mut f| write(&mut f));
    if let Err(e) = res {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    std::fs::rename(&tmp, path)
        .map_err(|e| Error::file(path.display(), format!("cannot rename into place: {e}")))
}

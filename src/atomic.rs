//! Files written whole: to a temporary name beside the target, synced, then renamed, so a
//! reader never sees a half-written file. No symbolic link is followed for a file this crate
//! replaces, removes or locks ([`open_no_follow`], [`refuse_link`]): a link planted in a
//! results folder must not turn a write into the overwriting of the file it points to. A leaf: it imports nothing of the crate but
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

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::os::unix::fs::OpenOptionsExt;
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

/// Errors, naming `path`, when it is a symbolic link: `what` is what the crate would have
/// used it for (removed, replaced or written through, the link's target would be changed).
pub fn refuse_link(path: &Path, what: &str) -> Result<()> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => {
            let to = std::fs::read_link(path)
                .map(|t| t.display().to_string())
                .unwrap_or_else(|_| "?".into());
            Err(Error::file(
                path.display(),
                format!(
                    "is a symbolic link (to {to}): wecstudy follows no link for its {what}; \
                     remove the link"
                ),
            ))
        }
        _ => Ok(()),
    }
}

/// Opens `path` with `opts` without following a symbolic link in its last component
/// (`O_NOFOLLOW`), and only if it is a regular file; `what` names its use in the error.
pub fn open_no_follow(opts: &mut OpenOptions, path: &Path, what: &str) -> Result<File> {
    refuse_link(path, what)?;
    // O_NONBLOCK: a FIFO planted under the name must not block the open (it is refused below).
    let f = opts
        .custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK)
        .open(path)
        .map_err(|e| match e.raw_os_error() {
            Some(libc::ELOOP) => Error::file(
                path.display(),
                format!("is a symbolic link: wecstudy follows no link for its {what}"),
            ),
            _ => Error::file(path.display(), format!("cannot open the {what}: {e}")),
        })?;
    let meta = f
        .metadata()
        .map_err(|e| Error::file(path.display(), format!("cannot stat the {what}: {e}")))?;
    if !meta.is_file() {
        return Err(Error::file(
            path.display(),
            format!("is not a regular file: refused as the {what}"),
        ));
    }
    Ok(f)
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
    // A stale temporary file of a killed run with this pid, or a link planted under its
    // name: removed (a link itself, never its target), then the file created anew.
    if std::fs::symlink_metadata(&tmp).is_ok_and(|m| !m.is_dir()) {
        let _ = std::fs::remove_file(&tmp);
    }
    let res = OpenOptions::new()
        .write(true)
        .create_new(true)
        .custom_flags(libc::O_NOFOLLOW)
        .open(&tmp)
        .map_err(|e| Error::file(tmp.display(), format!("cannot create: {e}")))
        .and_then(|mut f| write(&mut f));
    if let Err(e) = res {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        let why = if path.is_dir() {
            "is a directory: give a file name".to_string()
        } else {
            format!("cannot rename into place: {e}")
        };
        Error::file(path.display(), why)
    })
}

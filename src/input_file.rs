//! Input files read with bounds: a regular file only (a FIFO would block the read forever,
//! `/dev/zero` would fill the memory), at most [`MAX_INPUT_BYTES`]. A leaf like
//! `atomic`: every reader of user files (the BEM readers, the inputs' hashes) goes
//! through it.
//!
//! ```no_run
//! use wecstudy::input_file::{read_bytes, read_text};
//! let bytes = read_bytes("sphere.nc".as_ref())?;   // an error naming the file for a FIFO
//! let text = read_text("sphere.1".as_ref())?;
//! # Ok::<(), wecstudy::Error>(())
//! ```

use std::fs::OpenOptions;
use std::io::Read;
use std::os::unix::fs::OpenOptionsExt;
use std::path::Path;

use crate::{Error, Result};

/// The largest input file read, bytes: 1 GiB, 500 times the largest shared BEM dataset
/// (the 2.1 MB Capytaine cylinder), well under the memory of the machine it runs on.
pub const MAX_INPUT_BYTES: u64 = 1 << 30;

/// The bytes of the regular file `path` (a link to one is followed: the user's own links
/// are fine); an error naming the file for a directory, a device, a FIFO or a socket, or a
/// file above [`MAX_INPUT_BYTES`].
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    let err = |m: String| Error::file(path.display(), m);
    let meta = std::fs::metadata(path).map_err(|e| err(format!("cannot read: {e}")))?;
    check_kind(&meta, &err)?;
    // O_NONBLOCK: should a FIFO replace the file between the check and the open, the open
    // returns at once (and the type check below refuses it).
    let f = OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)
        .map_err(|e| err(format!("cannot read: {e}")))?;
    let meta = f.metadata().map_err(|e| err(format!("cannot read: {e}")))?;
    check_kind(&meta, &err)?;
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len()).unwrap_or(0));
    f.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| err(format!("cannot read: {e}")))?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(err(too_large()));
    }
    Ok(bytes)
}

/// The text of the regular file `path` (see [`read_bytes`]); an error naming the file when
/// it is not UTF-8.
pub fn read_text(path: &Path) -> Result<String> {
    String::from_utf8(read_bytes(path)?).map_err(|e| {
        Error::file(
            path.display(),
            format!(
                "cannot read: not UTF-8 text (byte {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

fn too_large() -> String {
    format!(
        "is larger than {} MiB: not a BEM output file this tool reads",
        MAX_INPUT_BYTES >> 20
    )
}

fn check_kind(meta: &std::fs::Metadata, err: &impl Fn(String) -> Error) -> Result<()> {
    if meta.is_dir() {
        return Err(err("is a directory, not a file".into()));
    }
    if !meta.is_file() {
        return Err(err(
            "is not a regular file (a device, a FIFO or a socket): give the data file itself"
                .into(),
        ));
    }
    if meta.len() > MAX_INPUT_BYTES {
        return Err(err(too_large()));
    }
    Ok(())
}

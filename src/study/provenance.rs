//! Provenance: the SHA-256 of every file a study reads (the study file and the BEM data it
//! points to), recorded in the results' metadata, the journal and each shard, and compared
//! by `--resume` and `merge`, which refuse to mix results of different inputs.
//!
//! ```no_run
//! use wecstudy::study::provenance::{Input, check_same};
//! # fn demo(recorded: &[Input], now: &[Input]) -> wecstudy::Result<()> {
//! let text = Input::format_list(now);          // "sha256  path" lines, as `sha256sum` prints
//! check_same(&Input::parse_list(&text), now, "results/x/journal.tsv")?; // names a file that changed
//! # Ok(()) }
//! ```
//!
//! The hydrodynamic source's files are the ones its reader opens: a WAMIT stem (or one of its
//! files) is its `.1`, `.2`, `.3`, `.hst` and `.out` that exist; a single file is itself; a
//! folder (a NEMOH run) is every file under it. The built-in buoy is part of the binary (its
//! version is in the metadata) and has no file.

use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

use crate::{Error, Result};

/// One input file and the SHA-256 of its bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Input {
    /// The path as the study resolves it (relative to the current directory, or absolute).
    pub path: String,
    /// SHA-256, lower-case hex.
    pub sha256: String,
}

/// SHA-256 of `bytes`, lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

impl Input {
    /// Hashes the file at `path`.
    pub fn of_file(path: &Path) -> Result<Input> {
        let bytes = crate::input_file::read_bytes(path)?;
        Ok(Input {
            path: path.display().to_string(),
            sha256: sha256_hex(&bytes),
        })
    }

    /// The list as `sha256  path` lines (the format of `sha256sum`, so that
    /// `sha256sum -c` checks it).
    pub fn format_list(inputs: &[Input]) -> String {
        inputs
            .iter()
            .map(|i| format!("{}  {}\n", i.sha256, i.path))
            .collect()
    }

    /// Parses [`Input::format_list`]; lines that are not `<64 hex>  <path>` are skipped.
    pub fn parse_list(text: &str) -> Vec<Input> {
        text.lines()
            .filter_map(|l| {
                let (h, p) = l.split_once("  ")?;
                (h.len() == 64 && h.bytes().all(|b| b.is_ascii_hexdigit())).then(|| Input {
                    path: p.to_string(),
                    sha256: h.to_string(),
                })
            })
            .collect()
    }
}

/// The files a hydrodynamic source (`device.hydro`, already resolved to a path) is read from,
/// sorted; empty for the built-in buoy.
pub fn hydro_files(source: &str) -> Vec<PathBuf> {
    if source == "builtin" || source.starts_with("builtin:") {
        return Vec::new();
    }
    let p = Path::new(source);
    if p.is_dir() {
        let mut out = Vec::new();
        let mut stack = vec![p.to_path_buf()];
        while let Some(d) = stack.pop() {
            let Ok(entries) = std::fs::read_dir(&d) else {
                continue;
            };
            for e in entries.flatten() {
                let path = e.path();
                if path.is_dir() {
                    stack.push(path);
                } else if path.is_file() {
                    out.push(path);
                }
            }
        }
        out.sort();
        return out;
    }
    let wamit = ["1", "2", "3", "hst", "out"];
    let ext = p.extension().and_then(|e| e.to_str());
    let stem = match ext {
        Some(e) if wamit.contains(&e) => p.with_extension(""),
        _ if p.is_file() => return vec![p.to_path_buf()],
        _ => p.to_path_buf(),
    };
    if ext == Some("out") {
        return vec![p.to_path_buf()];
    }
    wamit
        .iter()
        .filter(|e| **e != "out")
        .map(|e| PathBuf::from(format!("{}.{e}", stem.display())))
        .filter(|f| f.is_file())
        .collect()
}

/// Checks that the inputs `recorded` (by a journal or a shard, named `by`) are the files
/// `now` read, byte for byte; the error names the first file that changed.
pub fn check_same(recorded: &[Input], now: &[Input], by: &str) -> Result<()> {
    for n in now {
        match recorded.iter().find(|r| r.path == n.path) {
            Some(r) if r.sha256 == n.sha256 => {}
            Some(r) => {
                return Err(Error::file(
                    &n.path,
                    format!(
                        "changed since {by} was written (SHA-256 then {}…, now {}…): results of \
                         different inputs cannot be mixed: restore the file, or recompute (a sweep \
                         without --resume, or the shard again)",
                        &r.sha256[..12],
                        &n.sha256[..12]
                    ),
                ));
            }
            None => {
                return Err(Error::file(
                    &n.path,
                    format!(
                        "is an input now but not of {by} (its inputs: {}): results of different \
                         inputs cannot be mixed",
                        recorded
                            .iter()
                            .map(|r| r.path.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            }
        }
    }
    if let Some(r) = recorded
        .iter()
        .find(|r| !now.iter().any(|n| n.path == r.path))
    {
        return Err(Error::file(
            &r.path,
            format!(
                "was an input of {by} but is not one now: results of different inputs cannot be mixed"
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inp(p: &str, h: char) -> Input {
        Input {
            path: p.into(),
            sha256: std::iter::repeat_n(h, 64).collect(),
        }
    }

    #[test]
    fn the_list_round_trips_and_a_changed_file_is_named() {
        let a = vec![inp("s.toml", 'a'), inp("d/x.hst", 'b')];
        assert_eq!(Input::parse_list(&Input::format_list(&a)), a);
        check_same(&a, &a, "j").unwrap();
        let b = vec![inp("s.toml", 'a'), inp("d/x.hst", 'c')];
        let e = check_same(&a, &b, "the journal").unwrap_err().to_string();
        assert!(e.starts_with("d/x.hst: changed since the journal"), "{e}");
        let e = check_same(&a, &a[..1], "j").unwrap_err().to_string();
        assert!(e.starts_with("d/x.hst: was an input"), "{e}");
    }
}

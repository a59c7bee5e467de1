//! A results folder written as a unit: a run writes every file into a staging folder beside
//! the target and swaps it in whole at the end, under a lock, so that the folder always holds
//! the complete set of one run — never files of two runs, never a stale matrix of a renamed
//! strategy, never a temporary file of a killed run.
//!
//! ```no_run
//! use wecstudy::output::unit::Unit;
//! # fn demo() -> wecstudy::Result<()> {
//! let unit = Unit::begin("results/north_sea".as_ref(), None, false)?; // refuses a second writer
//! std::fs::write(unit.staging().join("summary.md"), "…").unwrap();
//! let files = unit.commit()?;                                          // the swap
//! # Ok(()) }
//! ```
//!
//! Layout for a target `D = <dir>/<name>`: the lock `<dir>/.<name>.lock`, the staging folder
//! `<dir>/.<name>.staging` (which also holds the journal while the run goes on, so that
//! `--resume` finds it), and during the swap the previous set as `<dir>/.<name>.old`.
//!
//! The swap is two renames (`D` → `.old`, staging → `D`): a reader sees the old set, the new
//! set, or, for the instant between them, no folder — never a mixture. A kill between them is
//! repaired by the next run (under the lock) before it does anything else. The shard folders
//! `shard-K-of-N/` inside a study's folder are not part of its set: they are carried over.
//!
//! The lock is an OS file lock (`flock`), so it dies with its process: a lock file left by a
//! killed run is not held and is taken over at once (it only says who had it). A shard takes
//! its study folder's lock shared and its own exclusively: the shards of an array run side by
//! side, while a whole-study sweep or a merge of the same folder waits for none of them but
//! refuses to start.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

use crate::{Error, Result};

/// Names inside a study folder that belong to its shards, not to its own set of results.
fn carried(name: &str) -> bool {
    name.starts_with("shard-") || name.starts_with(".shard-")
}

fn sibling(dest: &Path, suffix: &str) -> PathBuf {
    let name = dest
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    dest.with_file_name(format!(".{name}.{suffix}"))
}

fn io(path: &Path, what: &str, e: std::io::Error) -> Error {
    Error::file(path.display(), format!("cannot {what}: {e}"))
}

/// Who holds a lock: written into the lock file for the message of a refused run.
fn holder() -> String {
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|h| h.trim().to_string())
        .or_else(|_| std::env::var("HOSTNAME"))
        .unwrap_or_else(|_| "?".into());
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    format!(
        "pid {} on host {host}, since {}",
        std::process::id(),
        super::iso_utc(secs)
    )
}

/// Takes the lock of `dest` (shared or exclusive); the error says who holds it.
fn lock(dest: &Path, shared: bool) -> Result<File> {
    let path = sibling(dest, "lock");
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| io(dir, "create", e))?;
    }
    let mut f = crate::atomic::open_no_follow(
        OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false),
        &path,
        "lock",
    )?;
    let got = if shared {
        f.try_lock_shared()
    } else {
        f.try_lock()
    };
    match got {
        Ok(()) => {}
        Err(TryLockError::WouldBlock) => {
            let mut who = String::new();
            let _ = f.read_to_string(&mut who);
            let who = who.trim();
            return Err(Error::file(
                dest.display(),
                format!(
                    "another wecstudy run is writing these results ({}; lock {}): wait for \
                     it to end, or give this run another output folder",
                    if who.is_empty() {
                        "its pid is not known yet"
                    } else {
                        who
                    },
                    path.display()
                ),
            ));
        }
        Err(TryLockError::Error(e)) => return Err(io(&path, "lock", e)),
    }
    if !shared {
        let _ = f.set_len(0);
        let _ = f.rewind();
        let _ = f.write_all(holder().as_bytes());
    }
    Ok(f)
}

/// Finishes a swap a kill interrupted: the previous set `.old` goes back to `dest` when the
/// new one never arrived, else its shard folders move into the new one; `.old` is removed.
fn repair(dest: &Path) -> Result<()> {
    let old = sibling(dest, "old");
    crate::atomic::refuse_link(&old, "previous results being swapped out")?;
    if !old.exists() {
        return Ok(());
    }
    if !dest.exists() {
        return std::fs::rename(&old, dest).map_err(|e| io(&old, "restore", e));
    }
    carry(&old, dest)?;
    std::fs::remove_dir_all(&old).map_err(|e| io(&old, "remove", e))
}

/// Moves the shard folders of `from` into `to` (those `to` does not have yet).
fn carry(from: &Path, to: &Path) -> Result<()> {
    let entries = std::fs::read_dir(from).map_err(|e| io(from, "list", e))?;
    for e in entries.flatten() {
        let name = e.file_name();
        if carried(&name.to_string_lossy()) && !to.join(&name).exists() {
            std::fs::rename(e.path(), to.join(&name)).map_err(|err| io(&e.path(), "move", err))?;
        }
    }
    Ok(())
}

/// The staging folder of the results folder `dest` (where a running sweep's journal grows).
pub fn staging_dir(dest: &Path) -> PathBuf {
    sibling(dest, "staging")
}

/// A results folder being written (see the module docs).
#[derive(Debug)]
pub struct Unit {
    dest: PathBuf,
    staging: PathBuf,
    _lock: File,
    _parent: Option<File>,
}

impl Unit {
    /// Starts writing the results folder `dest`: takes its lock (and `parent`'s shared: a
    /// shard's study folder), repairs an interrupted swap, and prepares the staging folder —
    /// empty, or with `resume` holding only the journal (the one of the staging folder, else
    /// the one of the finished set in `dest`).
    pub fn begin(dest: &Path, parent: Option<&Path>, resume: bool) -> Result<Unit> {
        let parent_lock = parent.map(|p| lock(p, true)).transpose()?;
        let own = lock(dest, false)?;
        // The results folder is replaced at the end, the staging folder emptied now: a link
        // in either place would hand another folder's content to the removal.
        crate::atomic::refuse_link(dest, "results folder (it is replaced as a whole)")?;
        repair(dest)?;
        let staging = staging_dir(dest);
        crate::atomic::refuse_link(&staging, "staging folder (it is emptied and renamed)")?;
        if staging.exists() {
            if !staging.is_dir() {
                return Err(Error::file(
                    staging.display(),
                    "is not a folder: remove it (it is the staging folder of these results)",
                ));
            }
            let entries = std::fs::read_dir(&staging).map_err(|e| io(&staging, "list", e))?;
            for e in entries.flatten() {
                let p = e.path();
                // The entry's own type: a link is removed itself, never followed.
                let is_dir = e.file_type().is_ok_and(|t| t.is_dir());
                if resume && e.file_name() == "journal.tsv" {
                    crate::atomic::refuse_link(&p, "journal")?;
                    continue;
                }
                let res = if is_dir {
                    std::fs::remove_dir_all(&p)
                } else {
                    std::fs::remove_file(&p)
                };
                res.map_err(|err| io(&p, "remove a stale file", err))?;
            }
        } else {
            std::fs::create_dir_all(&staging).map_err(|e| io(&staging, "create", e))?;
        }
        let journal = staging.join("journal.tsv");
        let finished = dest.join("journal.tsv");
        if resume && !journal.exists() && finished.is_file() {
            std::fs::copy(&finished, &journal).map_err(|e| io(&finished, "copy", e))?;
        }
        Ok(Unit {
            dest: dest.to_path_buf(),
            staging,
            _lock: own,
            _parent: parent_lock,
        })
    }

    /// The folder to write the files into.
    pub fn staging(&self) -> &Path {
        &self.staging
    }

    /// The folder the files end up in.
    pub fn dest(&self) -> &Path {
        &self.dest
    }

    /// Swaps the staging folder in as `dest` (carrying the shard folders over), releases the
    /// lock, and returns the files now in `dest`, sorted.
    pub fn commit(self) -> Result<Vec<PathBuf>> {
        let old = sibling(&self.dest, "old");
        if self.dest.exists() {
            std::fs::rename(&self.dest, &old).map_err(|e| io(&self.dest, "move aside", e))?;
        }
        std::fs::rename(&self.staging, &self.dest)
            .map_err(|e| io(&self.staging, "move into place", e))?;
        repair(&self.dest)?;
        let mut files: Vec<PathBuf> = std::fs::read_dir(&self.dest)
            .map_err(|e| io(&self.dest, "list", e))?
            .flatten()
            .filter(|e| !carried(&e.file_name().to_string_lossy()) && e.path().is_file())
            .map(|e| e.path())
            .collect();
        files.sort();
        Ok(files)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("wecstudy-unit-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_second_writer_is_refused_naming_the_first_and_a_dead_ones_lock_is_taken_over() {
        let d = tmp("lock").join("study");
        let first = Unit::begin(&d, None, false).unwrap();
        let e = Unit::begin(&d, None, false).unwrap_err().to_string();
        assert!(
            e.contains("another wecstudy run is writing")
                && e.contains(&format!("pid {}", std::process::id())),
            "{e}"
        );
        // A shard of the same study cannot start either while the study is written.
        let e = Unit::begin(&d.join("shard-1-of-2"), Some(&d), false).unwrap_err();
        assert!(e.to_string().contains("another wecstudy run"), "{e}");
        drop(first);
        // The lock file is still there (as a killed run leaves it) but nobody holds it.
        assert!(sibling(&d, "lock").exists());
        let a = Unit::begin(&d.join("shard-1-of-2"), Some(&d), false).unwrap();
        let b = Unit::begin(&d.join("shard-2-of-2"), Some(&d), false).unwrap();
        a.commit().unwrap();
        b.commit().unwrap();
    }

    #[test]
    fn the_folder_holds_one_runs_set_and_an_interrupted_run_changes_nothing() {
        let d = tmp("swap").join("study");
        let u = Unit::begin(&d, None, false).unwrap();
        for f in [
            "cells.parquet",
            "power_w_iec_old_name.parquet",
            "summary.md",
        ] {
            std::fs::write(u.staging().join(f), "run 1").unwrap();
        }
        u.commit().unwrap();
        let s = Unit::begin(&d.join("shard-1-of-1"), Some(&d), false).unwrap();
        std::fs::write(s.staging().join("cells.parquet"), "shard").unwrap();
        s.commit().unwrap();
        // A run killed while writing: its files stay in staging, the folder is run 1's.
        let u = Unit::begin(&d, None, false).unwrap();
        std::fs::write(u.staging().join("cells.parquet"), "run 2, half").unwrap();
        std::fs::write(u.staging().join(".x.tmp-99"), "").unwrap();
        drop(u);
        assert_eq!(
            std::fs::read_to_string(d.join("cells.parquet")).unwrap(),
            "run 1"
        );
        // The next run starts clean and replaces the whole set; shards are kept.
        let u = Unit::begin(&d, None, false).unwrap();
        assert_eq!(std::fs::read_dir(u.staging()).unwrap().count(), 0);
        std::fs::write(u.staging().join("cells.parquet"), "run 3").unwrap();
        let files = u.commit().unwrap();
        assert_eq!(files, vec![d.join("cells.parquet")]);
        assert_eq!(
            std::fs::read_to_string(d.join("shard-1-of-1/cells.parquet")).unwrap(),
            "shard"
        );
        // A kill between the two renames of the swap is repaired by the next run.
        std::fs::rename(&d, sibling(&d, "old")).unwrap();
        let u = Unit::begin(&d, None, false).unwrap();
        assert_eq!(
            std::fs::read_to_string(d.join("cells.parquet")).unwrap(),
            "run 3"
        );
        drop(u);
    }
}

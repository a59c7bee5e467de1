//! A sweep started from the page: `wecstudy sweep FILE --resume --quiet` in a child process.
//! Its progress is the count of records in its journal, which grows in the results folder's
//! staging folder while it runs ([`crate::output::unit::staging_dir`]); killing it cancels
//! and keeps the finished cells for `--resume`. Only study files the server was given may be
//! swept: the `--study` file and the `.toml` files of the studies folder, regular files of at
//! most [`MAX_STUDY_BYTES`], read off the request threads; a file that is not a study is
//! refused without a word of its contents.
//!
//! ```no_run
//! use wecstudy::serve::sweep::{read_study, start_sweep};
//! let (path, study) = read_study("north_sea.toml", "studies".as_ref(), None)?;
//! let mut sweep = start_sweep("wecstudy".as_ref(), &path, &study)?;
//! println!("{:?}", sweep.poll());
//! # Ok::<(), wecstudy::Error>(())
//! ```

use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};

use serde_json::{Value, json};

use crate::study::Study;
use crate::{Error, Result};

/// Largest study file the page reads.
pub const MAX_STUDY_BYTES: u64 = 1 << 20;
/// The sweep's output kept for the page (its end).
const OUTPUT_TAIL: usize = 64 << 10;

fn refused(request: &str, why: &str) -> Error {
    Error::invalid("study", format!("`{request}`: {why}"))
}

/// The study files the page may sweep: the `.toml` files directly in `folder`, and `given`.
pub fn study_files(folder: &Path, given: Option<&Path>) -> Vec<String> {
    let mut out: Vec<String> = std::fs::read_dir(folder)
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    out.sort();
    if let Some(g) = given {
        let in_folder = g.parent().and_then(|p| p.canonicalize().ok())
            == folder.canonicalize().ok()
            && g.file_name()
                .is_some_and(|n| out.contains(&n.to_string_lossy().into_owned()));
        if !in_folder {
            out.insert(0, g.display().to_string());
        }
    }
    out
}

/// The study file the page asked for (`request`: a name in `folder`, or a path) and its
/// study, when it is one the server may sweep: `given` (the `--study` file) or a `.toml`
/// file inside `folder`; a regular file of at most [`MAX_STUDY_BYTES`] holding a `[study]`
/// table. Errors name the request, never the contents of a file that is not a study.
pub fn read_study(request: &str, folder: &Path, given: Option<&Path>) -> Result<(PathBuf, Study)> {
    let request = request.trim();
    let p = Path::new(request);
    let candidate = if p.is_absolute() {
        p.to_path_buf()
    } else {
        folder.join(p)
    };
    let not_here = || {
        refused(
            request,
            &format!(
                "not a study file of the studies folder `{}`{}",
                folder.display(),
                given
                    .map(|g| format!(" or `{}`", g.display()))
                    .unwrap_or_default()
            ),
        )
    };
    let real = candidate.canonicalize().map_err(|_| not_here())?;
    let is_given = given
        .and_then(|g| g.canonicalize().ok())
        .is_some_and(|g| g == real);
    let in_folder = folder.canonicalize().is_ok_and(|f| real.starts_with(&f))
        && real.extension().is_some_and(|e| e == "toml");
    if !is_given && !in_folder {
        return Err(not_here());
    }
    let meta = std::fs::metadata(&real).map_err(|_| not_here())?;
    if !meta.is_file() {
        return Err(refused(request, "not a regular file"));
    }
    if meta.len() > MAX_STUDY_BYTES {
        return Err(refused(
            request,
            &format!(
                "{} bytes: longer than a study file ({MAX_STUDY_BYTES} bytes at most)",
                meta.len()
            ),
        ));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(&real)
        .and_then(|f| f.take(MAX_STUDY_BYTES + 1).read_to_end(&mut bytes))
        .map_err(|_| refused(request, "cannot be read"))?;
    if bytes.len() as u64 > MAX_STUDY_BYTES {
        return Err(refused(request, "longer than a study file"));
    }
    let text = String::from_utf8(bytes).map_err(|_| refused(request, "not a text file"))?;
    // A file that is not a study is refused without quoting it (a TOML error quotes its line).
    match toml::from_str::<toml::Table>(&text) {
        Ok(t) if t.get("study").is_some_and(|s| s.is_table()) => {}
        Ok(_) => return Err(refused(request, "not a study file (no [study] table)")),
        Err(_) => return Err(refused(request, "not a study file (not TOML)")),
    }
    let shown = if p.is_absolute() {
        real.clone()
    } else {
        candidate.clone()
    };
    let study = Study::parse(&text, &shown.display().to_string())?;
    Ok((shown, study))
}

/// A sweep started from the page.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepState {
    /// Running: cells finished of the total.
    Running {
        /// Finished (journalled) cells.
        done: usize,
        /// All cells.
        total: usize,
    },
    /// Finished, results written; `exit` 0, or 3 (some cells failed) or 4 (some flagged):
    /// partial successes (see `src/cli/outcome.rs`).
    Finished {
        /// Cells in the finished study's journal.
        done: usize,
        /// All cells.
        total: usize,
        /// The sweep's exit status.
        exit: i32,
        /// Its report.
        message: String,
    },
    /// Failed; the message is its error.
    Failed(String),
    /// Cancelled from the page.
    Cancelled {
        /// Cells finished (kept in the journal for `--resume`).
        done: usize,
        /// All cells.
        total: usize,
    },
}

impl SweepState {
    /// As JSON for the page.
    pub fn to_json(&self, study: &str) -> Value {
        match self {
            SweepState::Running { done, total } => {
                json!({"study": study, "state": "running", "done": done, "total": total})
            }
            SweepState::Finished {
                done,
                total,
                exit,
                message,
            } => {
                let note = match exit {
                    3 => "some cells failed (exit status 3): the other cells' results are written",
                    4 => {
                        "some cells were flagged by a physics check (exit status 4): the results are written, to be checked"
                    }
                    _ => "",
                };
                json!({"study": study, "state": "finished", "done": done, "total": total,
                       "exit": exit, "note": note, "message": message})
            }
            SweepState::Failed(m) => json!({"study": study, "state": "failed", "message": m}),
            SweepState::Cancelled { done, total } => {
                json!({"study": study, "state": "cancelled", "done": done, "total": total})
            }
        }
    }

    /// Whether the sweep has ended.
    pub fn ended(&self) -> bool {
        !matches!(self, SweepState::Running { .. })
    }
}

/// Counts a journal's records as it grows, reading only what was appended.
#[derive(Debug)]
struct Counter {
    path: PathBuf,
    pos: u64,
    records: usize,
    line: Vec<u8>,
}

impl Counter {
    fn new(path: PathBuf) -> Counter {
        Counter {
            path,
            pos: 0,
            records: 0,
            line: Vec::new(),
        }
    }

    /// Records (complete lines ending in `END` and a checksum) now.
    fn update(&mut self) -> usize {
        let Ok(mut f) = std::fs::File::open(&self.path) else {
            return self.records;
        };
        let len = f.metadata().map(|m| m.len()).unwrap_or(0);
        if len < self.pos {
            // A new journal (the staging folder was made afresh).
            *self = Counter::new(self.path.clone());
        }
        if f.seek(SeekFrom::Start(self.pos)).is_err() {
            return self.records;
        }
        let mut buf = Vec::new();
        // Bounded per poll: a journal grows by a few hundred bytes a cell.
        let _ = f.take(16 << 20).read_to_end(&mut buf);
        self.pos += buf.len() as u64;
        for &b in &buf {
            if b == b'\n' {
                if self.line.windows(5).any(|w| w == b"\tEND\t") {
                    self.records += 1;
                }
                self.line.clear();
            } else if self.line.len() < 1 << 16 {
                self.line.push(b);
            }
        }
        self.records
    }
}

/// The one sweep the page may run at a time.
pub struct Sweep {
    /// The study's name.
    pub study: String,
    staging: Counter,
    finished: PathBuf,
    total: usize,
    child: Child,
    state: SweepState,
    output: Arc<Mutex<String>>,
    readers: Vec<std::thread::JoinHandle<()>>,
}

/// Starts `program sweep <file> --resume --quiet` of `study` (read from `file`).
pub fn start_sweep(program: &Path, file: &Path, study: &Study) -> Result<Sweep> {
    let total = study.cells().len();
    let mut child = Command::new(program)
        .arg("sweep")
        .arg(file)
        .args(["--resume", "--quiet"])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| Error::file(program.display(), format!("cannot start the sweep: {e}")))?;
    let output = Arc::new(Mutex::new(String::new()));
    let mut readers = Vec::new();
    let pipes: [Option<Box<dyn Read + Send>>; 2] = [
        child
            .stdout
            .take()
            .map(|p| Box::new(p) as Box<dyn Read + Send>),
        child
            .stderr
            .take()
            .map(|p| Box::new(p) as Box<dyn Read + Send>),
    ];
    for mut pipe in pipes.into_iter().flatten() {
        let out = output.clone();
        readers.push(std::thread::spawn(move || {
            let mut buf = [0u8; 8192];
            while let Ok(n) = pipe.read(&mut buf) {
                if n == 0 {
                    break;
                }
                if let Ok(mut o) = out.lock() {
                    o.push_str(&String::from_utf8_lossy(&buf[..n]));
                    if o.len() > 2 * OUTPUT_TAIL {
                        let mut cut = o.len() - OUTPUT_TAIL;
                        while !o.is_char_boundary(cut) {
                            cut += 1;
                        }
                        o.replace_range(..cut, "…");
                    }
                }
            }
        }));
    }
    let dest = &study.output_dir;
    Ok(Sweep {
        study: study.name.clone(),
        staging: Counter::new(crate::output::unit::staging_dir(dest).join("journal.tsv")),
        finished: dest.join("journal.tsv"),
        total,
        child,
        state: SweepState::Running { done: 0, total },
        output,
        readers,
    })
}

impl Sweep {
    /// The state now (polls the child and its journal; may block briefly when it has ended).
    pub fn poll(&mut self) -> SweepState {
        if let SweepState::Running { total, .. } = self.state {
            match self.child.try_wait() {
                Ok(None) => {
                    self.state = SweepState::Running {
                        done: self.staging.update().min(total),
                        total,
                    }
                }
                Ok(Some(status)) => {
                    // The pipes close with the child: its output is all read.
                    for r in self.readers.drain(..) {
                        let _ = r.join();
                    }
                    let message = self.output.lock().map(|o| o.clone()).unwrap_or_default();
                    self.state = match status.code() {
                        Some(exit @ (0 | 3 | 4)) => SweepState::Finished {
                            done: Counter::new(self.finished.clone()).update().min(total),
                            total,
                            exit,
                            message,
                        },
                        _ => SweepState::Failed(message),
                    };
                }
                Err(e) => {
                    self.state = SweepState::Failed(format!("cannot wait for the sweep: {e}"))
                }
            }
        }
        self.state.clone()
    }

    /// Kills the sweep; the journal keeps its finished cells (their count is reported).
    pub fn cancel(&mut self) -> SweepState {
        // A sweep that has just ended is reported as it ended, not as cancelled.
        if !self.poll().ended() {
            if self.staging.update() >= self.total {
                // Every cell is in the journal: the child is writing the outputs (a fraction
                // of a second). Killing it now would report "cancelled after N of N cells"
                // over a study whose results are already complete, so it is let finish.
                let _ = self.child.wait();
                return self.poll();
            }
            let _ = self.child.kill();
            let _ = self.child.wait();
            self.state = SweepState::Cancelled {
                done: self.staging.update().min(self.total),
                total: self.total,
            };
        }
        self.state.clone()
    }
}

impl Drop for Sweep {
    fn drop(&mut self) {
        self.cancel();
    }
}

//! The page's runs, each in a child process (`wecstudy serve --worker`): the server holds no
//! run's series in memory (the child writes them to a Parquet file in its own folder and
//! prints the page's JSON, decimated), a run that runs out of memory ends only itself, and a
//! run whose request goes away — the page's Cancel, a closed tab — or that passes
//! [`limits::MAX_WALL_S`] is killed. At most [`WORKERS`] run at once and [`QUEUE`] wait; the
//! [`KEEP`] last runs' files are kept for download, no more than [`KEEP_BYTES`] of them.
//!
//! ```no_run
//! # async fn demo() -> wecstudy::Result<()> {
//! use wecstudy::serve::runner::{Job, Runner};
//! let runner = Runner::start("wecstudy".into())?;
//! let job = Job { text: String::new(), file: "defaults".into(), fields: Default::default(),
//!                 label: "a run".into(), served: vec![] };
//! let json = runner.run(job).await; // the page's JSON, or why not
//! # let _ = json; Ok(()) }
//! ```

use std::collections::{BTreeMap, VecDeque};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::serve::runs::{RunError, checked_case, limits, reported_settings, run_case, run_json};
use crate::{Error, Result};

/// Runs waiting at most (beyond those running): a further one is refused as busy.
pub const QUEUE: usize = 4;
/// Runs at once (each is one single-threaded process).
pub const WORKERS: usize = 2;
/// Finished runs kept for download and comparison.
pub const KEEP: usize = 16;
/// Bytes of kept runs' files at most (the oldest go first).
pub const KEEP_BYTES: u64 = 256 << 20;
/// Bytes of a worker's answer at most (the page's JSON is decimated: a few MB).
const MAX_ANSWER: u64 = 64 << 20;

/// One run: the study file's text (`file` names it), the form's fields and label, and the
/// folders its data may come from.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Job {
    /// The prefill study file's text.
    pub text: String,
    /// Its name (for errors and relative paths).
    pub file: String,
    /// The form's fields (dotted study-file paths).
    pub fields: BTreeMap<String, String>,
    /// The run's label.
    pub label: String,
    /// Folders the hydrodynamic data may be read from.
    pub served: Vec<PathBuf>,
}

/// What the worker is given on its standard input.
#[derive(Debug, Serialize, Deserialize)]
struct WorkerInput {
    job: Job,
    id: u64,
    dir: PathBuf,
}

/// What the worker answers on its standard output.
#[derive(Debug, Serialize, Deserialize)]
enum WorkerAnswer {
    Done(serde_json::Value),
    Invalid {
        field: Option<String>,
        message: String,
    },
    Failed(String),
}

/// A finished run's files.
#[derive(Debug, Clone)]
pub struct Kept {
    /// Its number.
    pub id: u64,
    /// Its folder (`series.parquet`).
    pub dir: PathBuf,
    /// Its label.
    pub label: String,
    /// How long it took, s (waiting for a worker excluded).
    pub run_s: f64,
    bytes: u64,
}

/// A run the server has not finished: waiting for a worker, or running since `started`.
#[derive(Debug, Clone)]
struct Active {
    ticket: u64,
    label: String,
    queued: Instant,
    started: Option<Instant>,
}

/// Takes a run off the list of active runs when it ends, however it ends (finished,
/// failed, cancelled: its request went away).
struct Listed<'a>(&'a Mutex<Vec<Active>>, u64);

impl Drop for Listed<'_> {
    fn drop(&mut self) {
        if let Ok(mut a) = self.0.lock() {
            a.retain(|r| r.ticket != self.1);
        }
    }
}

impl Kept {
    /// The run's series file.
    pub fn parquet(&self) -> PathBuf {
        self.dir.join("series.parquet")
    }
}

/// The runs of one server.
pub struct Runner {
    program: PathBuf,
    tmp: PathBuf,
    slots: Arc<tokio::sync::Semaphore>,
    pending: AtomicUsize,
    next: AtomicU64,
    tickets: AtomicU64,
    active: Mutex<Vec<Active>>,
    kept: Mutex<VecDeque<Kept>>,
}

struct Pending<'a>(&'a AtomicUsize);

impl Drop for Pending<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

/// Kills the child when the run's request goes away (or the run ends: then it is a no-op).
struct KillOnDrop(Arc<Mutex<Child>>);

impl Drop for KillOnDrop {
    fn drop(&mut self) {
        if let Ok(mut c) = self.0.lock()
            && matches!(c.try_wait(), Ok(None))
        {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

fn read_bounded(r: &mut dyn Read, max: u64) -> Vec<u8> {
    let mut out = Vec::new();
    let _ = r.take(max).read_to_end(&mut out);
    // The rest is drained, so that the child is never stuck on a full pipe.
    let _ = std::io::copy(r, &mut std::io::sink());
    out
}

impl Runner {
    /// A runner whose workers are `program serve --worker`, its files under the temporary folder.
    pub fn start(program: PathBuf) -> Result<Runner> {
        remove_stale(&std::env::temp_dir());
        let tmp = std::env::temp_dir().join(format!("wecstudy-serve-{}", std::process::id()));
        std::fs::create_dir_all(&tmp)
            .map_err(|e| Error::file(tmp.display(), format!("cannot create: {e}")))?;
        Ok(Runner {
            program,
            tmp,
            slots: Arc::new(tokio::sync::Semaphore::new(WORKERS)),
            pending: AtomicUsize::new(0),
            next: AtomicU64::new(1),
            tickets: AtomicU64::new(1),
            active: Mutex::new(Vec::new()),
            kept: Mutex::new(VecDeque::new()),
        })
    }

    /// Runs `job` in a worker; the page's JSON (text) or why not. Dropping the future
    /// (the request went away) kills the worker.
    pub async fn run(&self, job: Job) -> std::result::Result<String, RunError> {
        if self.pending.fetch_add(1, Ordering::SeqCst) >= WORKERS + QUEUE {
            self.pending.fetch_sub(1, Ordering::SeqCst);
            return Err(RunError::Busy);
        }
        let _pending = Pending(&self.pending);
        let ticket = self.tickets.fetch_add(1, Ordering::SeqCst);
        if let Ok(mut a) = self.active.lock() {
            a.push(Active {
                ticket,
                label: job.label.clone(),
                queued: Instant::now(),
                started: None,
            });
        }
        let _listed = Listed(&self.active, ticket);
        let _slot = self
            .slots
            .clone()
            .acquire_owned()
            .await
            .map_err(|_| RunError::Failed("the server is stopping".into()))?;
        let started = Instant::now();
        if let Ok(mut a) = self.active.lock()
            && let Some(r) = a.iter_mut().find(|r| r.ticket == ticket)
        {
            r.started = Some(started);
        }
        let label = job.label.clone();
        let id = self.next.fetch_add(1, Ordering::SeqCst);
        let dir = self.tmp.join(format!("run-{id}"));
        std::fs::create_dir_all(&dir)
            .map_err(|e| RunError::Failed(format!("{}: cannot create: {e}", dir.display())))?;
        let input = serde_json::to_vec(&WorkerInput {
            job,
            id,
            dir: dir.clone(),
        })
        .map_err(|e| RunError::Failed(e.to_string()))?;
        let mut child = Command::new(&self.program)
            .args(["serve", "--worker"])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| RunError::Failed(format!("cannot start a run: {e}")))?;
        let (stdin, stdout, stderr) =
            (child.stdin.take(), child.stdout.take(), child.stderr.take());
        let child = Arc::new(Mutex::new(child));
        let guard = KillOnDrop(child.clone());
        let work = tokio::task::spawn_blocking(move || {
            let err = std::thread::spawn(move || {
                stderr
                    .map(|mut e| read_bounded(&mut e, 16 << 10))
                    .unwrap_or_default()
            });
            if let Some(mut i) = stdin {
                let _ = i.write_all(&input);
            }
            let out = stdout
                .map(|mut o| read_bounded(&mut o, MAX_ANSWER))
                .unwrap_or_default();
            let err = err.join().unwrap_or_default();
            let status = child.lock().ok().and_then(|mut c| c.wait().ok());
            (out, err, status)
        });
        let res = tokio::time::timeout(Duration::from_secs(limits::MAX_WALL_S), work).await;
        drop(guard);
        let answer = match res {
            Err(_) => Err(RunError::Failed(format!(
                "the run took longer than {} s and was stopped: use `wecstudy simulate` for it",
                limits::MAX_WALL_S
            ))),
            Ok(Err(e)) => Err(RunError::Failed(e.to_string())),
            Ok(Ok((out, err, status))) => match serde_json::from_slice::<WorkerAnswer>(&out) {
                Ok(WorkerAnswer::Done(v)) => Ok(v.to_string()),
                Ok(WorkerAnswer::Invalid { field, message }) => {
                    Err(RunError::Invalid { field, message })
                }
                Ok(WorkerAnswer::Failed(m)) => Err(RunError::Failed(m)),
                Err(_) => {
                    let tail = String::from_utf8_lossy(&err);
                    let tail = tail.trim();
                    Err(RunError::Failed(format!(
                        "the run stopped ({}){}",
                        status.map_or("killed".to_string(), |s| s.to_string()),
                        if tail.is_empty() {
                            String::new()
                        } else {
                            format!(": {}", &tail[tail.len().saturating_sub(400)..])
                        }
                    )))
                }
            },
        };
        match answer {
            Ok(json) => {
                self.keep(id, &dir, label, started.elapsed().as_secs_f64());
                Ok(json)
            }
            Err(e) => {
                let _ = std::fs::remove_dir_all(&dir);
                Err(e)
            }
        }
    }

    fn keep(&self, id: u64, dir: &Path, label: String, run_s: f64) {
        let bytes = std::fs::read_dir(dir)
            .into_iter()
            .flatten()
            .flatten()
            .filter_map(|e| e.metadata().ok())
            .map(|m| m.len())
            .sum();
        let Ok(mut k) = self.kept.lock() else { return };
        k.push_back(Kept {
            id,
            dir: dir.to_path_buf(),
            label,
            run_s,
            bytes,
        });
        while k.len() > KEEP || (k.len() > 1 && k.iter().map(|r| r.bytes).sum::<u64>() > KEEP_BYTES)
        {
            if let Some(old) = k.pop_front() {
                let _ = std::fs::remove_dir_all(&old.dir);
            }
        }
    }

    /// The server's runs for the page's queue view: those running (label, seconds since
    /// they started), those waiting for a worker (label, seconds waited), and the kept
    /// finished ones, newest first (number, label, seconds they took).
    pub fn queue(&self) -> serde_json::Value {
        let now = Instant::now();
        let active = self.active.lock().map(|a| a.clone()).unwrap_or_default();
        let running: Vec<serde_json::Value> = active
            .iter()
            .filter_map(|r| {
                r.started.map(|t| {
                    serde_json::json!({"label": r.label, "for_s": now.duration_since(t).as_secs_f64()})
                })
            })
            .collect();
        let waiting: Vec<serde_json::Value> = active
            .iter()
            .filter(|r| r.started.is_none())
            .map(|r| serde_json::json!({"label": r.label, "for_s": now.duration_since(r.queued).as_secs_f64()}))
            .collect();
        let done: Vec<serde_json::Value> = self
            .kept
            .lock()
            .map(|k| {
                k.iter()
                    .rev()
                    .map(|r| serde_json::json!({"id": r.id, "label": r.label, "run_s": r.run_s}))
                    .collect()
            })
            .unwrap_or_default();
        serde_json::json!({
            "running": running,
            "waiting": waiting,
            "done": done,
            "workers": WORKERS,
            "queue": QUEUE,
        })
    }

    /// A finished run still kept.
    pub fn get(&self, id: u64) -> Option<Kept> {
        self.kept.lock().ok()?.iter().find(|r| r.id == id).cloned()
    }

    /// Bytes of the kept runs' files.
    pub fn kept_bytes(&self) -> u64 {
        self.kept
            .lock()
            .map(|k| k.iter().map(|r| r.bytes).sum())
            .unwrap_or(0)
    }
}

/// Removes the run folders of servers that were killed (their process is gone), so that
/// their kept runs do not stay on the disk.
fn remove_stale(tmp: &Path) {
    for e in std::fs::read_dir(tmp).into_iter().flatten().flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(pid) = name
            .strip_prefix("wecstudy-serve-")
            .and_then(|p| p.parse::<u32>().ok())
        else {
            continue;
        };
        // Only where /proc tells which processes live (Linux).
        let gone = Path::new("/proc/self").exists() && !Path::new(&format!("/proc/{pid}")).exists();
        if pid != std::process::id() && gone {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}

impl Drop for Runner {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.tmp);
    }
}

/// `wecstudy serve --worker`: reads a run from standard input, runs it, writes its series to
/// its folder and the page's JSON to standard output.
pub fn worker_main() -> Result<()> {
    let mut input = Vec::new();
    std::io::stdin()
        .take(64 << 20)
        .read_to_end(&mut input)
        .map_err(|e| Error::numerical(format!("reading the run: {e}")))?;
    let w: WorkerInput = serde_json::from_slice(&input)
        .map_err(|e| Error::numerical(format!("reading the run: {e}")))?;
    let answer = match work(&w) {
        Ok(v) => WorkerAnswer::Done(v),
        Err(RunError::Invalid { field, message }) => WorkerAnswer::Invalid { field, message },
        Err(RunError::Failed(m)) => WorkerAnswer::Failed(m),
        Err(RunError::Busy) => WorkerAnswer::Failed("busy".into()),
    };
    let text = serde_json::to_vec(&answer).map_err(|e| Error::numerical(e.to_string()))?;
    std::io::stdout()
        .write_all(&text)
        .map_err(|e| Error::numerical(format!("writing the answer: {e}")))
}

fn work(w: &WorkerInput) -> std::result::Result<serde_json::Value, RunError> {
    let j = &w.job;
    let (case, sea) = checked_case(&j.text, &j.file, &j.fields, &j.served)?;
    let (resp, warnings) = run_case(&case, &sea, &j.fields)?;
    if let Some(series) = &resp.series {
        crate::output::write_series(series, &w.dir.join("series.parquet"))
            .map_err(|e| RunError::Failed(e.to_string()))?;
    }
    let settings = reported_settings(&case, &sea, &j.fields);
    let mut v = run_json(w.id, &j.label, &resp, &warnings, &settings);
    // The speed limit the summary's "time at the speed limit" is at (as `simulate` prints it).
    if let crate::simulation::PtoConfig::Thesis(p) = &case.device.pto {
        v["summary"]["speed_limit_rad_s"] = serde_json::json!(p.generator.max_speed());
    }
    Ok(v)
}

/// A kept run's series as CSV (header of column names, one row per sample, shortest
/// round-trip numbers), read from its Parquet file.
pub fn series_csv(parquet: &Path) -> Result<Vec<u8>> {
    let (df, _) = crate::output::read_parquet(parquet)?;
    let names: Vec<String> = df
        .get_column_names()
        .iter()
        .map(|n| n.to_string())
        .collect();
    let cols: Vec<Vec<Option<f64>>> = names
        .iter()
        .map(|n| crate::output::parquet::f64_column(&df, n, parquet))
        .collect::<Result<_>>()?;
    let mut s = names.join(",").into_bytes();
    s.push(b'\n');
    for i in 0..df.height() {
        for (k, c) in cols.iter().enumerate() {
            if k > 0 {
                s.push(b',');
            }
            if let Some(v) = c[i] {
                s.extend_from_slice(v.to_string().as_bytes());
            }
        }
        s.push(b'\n');
    }
    Ok(s)
}

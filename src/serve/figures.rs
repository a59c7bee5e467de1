//! The thesis's figures in the app (the `/figures` page): each drawn on demand by
//! `wecstudy figures --only ID` — the same code, so the same SVG, PNG and CSV files and the
//! same headline the command prints — in a worker process, one figure at a time, at most
//! [`MAX_FIGURE_S`] s each, and kept for the server's life in a folder of its own.
//!
//! ```no_run
//! use wecstudy::serve::figures::Figures;
//! let figs = Figures::new("wecstudy".into())?;
//! let drawn = figs.draw("4.7").expect("drawn");
//! println!("{}: {:?}", drawn.headline, drawn.files); // fig4_7_power_curves.svg, .png, .csv
//! # Ok::<(), wecstudy::Error>(())
//! ```

use std::collections::HashMap;
use std::io::Read;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use crate::reproduce::FIGURES;
use crate::{Error, Result};

/// Longest a figure may take to draw before its worker is stopped, s (the slowest, fig. 4.7's
/// power curves, takes about a second here).
pub const MAX_FIGURE_S: u64 = 300;

/// A figure drawn: its headline as `wecstudy figures` prints it and its files' names.
#[derive(Debug, Clone, PartialEq)]
pub struct Drawn {
    /// The headline numbers, one line.
    pub headline: String,
    /// The files written (SVG, PNG, CSV), by name.
    pub files: Vec<String>,
}

/// Why a figure is not there.
#[derive(Debug, Clone, PartialEq)]
pub enum FigureError {
    /// No figure of that number.
    Unknown,
    /// Another figure is being drawn: ask again.
    Busy,
    /// The drawing failed (its message).
    Failed(String),
}

/// The figures of one server: drawn once each, on demand.
pub struct Figures {
    dir: PathBuf,
    program: PathBuf,
    /// Held while a figure is drawn (one at a time).
    drawing: Mutex<()>,
    /// The figures drawn (held only to look one up or add one).
    made: Mutex<HashMap<String, std::result::Result<Drawn, String>>>,
}

impl Figures {
    /// Figures drawn by `program` into a fresh folder under the temporary directory.
    pub fn new(program: PathBuf) -> Result<Figures> {
        let stamp = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0);
        let dir = std::env::temp_dir().join(format!(
            "wecstudy-serve-figures-{}-{stamp}",
            std::process::id()
        ));
        std::fs::create_dir_all(&dir)
            .map_err(|e| Error::file(dir.display(), format!("cannot create: {e}")))?;
        Ok(Figures {
            dir,
            program,
            drawing: Mutex::new(()),
            made: Mutex::new(HashMap::new()),
        })
    }

    /// The catalogue: (number, what the figure shows).
    pub fn catalogue() -> &'static [(&'static str, &'static str)] {
        FIGURES
    }

    /// Figure `id`, drawn now if it was not yet (one drawing at a time: `Busy` meanwhile).
    pub fn draw(&self, id: &str) -> std::result::Result<Drawn, FigureError> {
        if !FIGURES.iter().any(|f| f.0 == id) {
            return Err(FigureError::Unknown);
        }
        if let Some(r) = self.made(id) {
            return r.map_err(FigureError::Failed);
        }
        let _drawing = self.drawing.try_lock().map_err(|_| FigureError::Busy)?;
        // (Drawn by the request that held the lock before this one took it.)
        if let Some(r) = self.made(id) {
            return r.map_err(FigureError::Failed);
        }
        let r = self.run(id);
        if let Ok(mut m) = self.made.lock() {
            m.insert(id.to_string(), r.clone());
        }
        r.map_err(FigureError::Failed)
    }

    /// The path of file `name` of figure `id`, when drawn and `name` is one of its files.
    pub fn file(&self, id: &str, name: &str) -> Option<PathBuf> {
        let drawn = self.made(id)?.ok()?;
        drawn
            .files
            .iter()
            .any(|f| f == name)
            .then(|| self.dir.join(id).join(name))
    }

    fn made(&self, id: &str) -> Option<std::result::Result<Drawn, String>> {
        self.made.lock().ok()?.get(id).cloned()
    }

    fn run(&self, id: &str) -> std::result::Result<Drawn, String> {
        let out = self.dir.join(id);
        let mut child = Command::new(&self.program)
            .args(["figures", "--only", id, "--out"])
            .arg(&out)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot start {}: {e}", self.program.display()))?;
        let read = |p: Option<Box<dyn Read + Send>>| {
            std::thread::spawn(move || {
                let mut s = String::new();
                if let Some(mut p) = p {
                    let _ = p.by_ref().take(1 << 20).read_to_string(&mut s);
                }
                s
            })
        };
        let stdout = read(
            child
                .stdout
                .take()
                .map(|p| Box::new(p) as Box<dyn Read + Send>),
        );
        let stderr = read(
            child
                .stderr
                .take()
                .map(|p| Box::new(p) as Box<dyn Read + Send>),
        );
        let start = Instant::now();
        let status = loop {
            match child.try_wait() {
                Ok(Some(s)) => break s,
                Ok(None) if start.elapsed() > Duration::from_secs(MAX_FIGURE_S) => {
                    let _ = child.kill();
                    let _ = child.wait();
                    return Err(format!(
                        "figure {id} took longer than {MAX_FIGURE_S} s and was stopped"
                    ));
                }
                Ok(None) => std::thread::sleep(Duration::from_millis(50)),
                Err(e) => return Err(e.to_string()),
            }
        };
        let text = stdout.join().unwrap_or_default();
        let err = stderr.join().unwrap_or_default();
        if !status.success() {
            return Err(format!(
                "`wecstudy figures --only {id}` failed: {}",
                err.trim()
            ));
        }
        let head = format!("fig {id}: ");
        let headline = text
            .lines()
            .find_map(|l| l.strip_prefix(&head))
            .unwrap_or("")
            .to_string();
        let mut files: Vec<String> = std::fs::read_dir(&out)
            .map_err(|e| format!("cannot read {}: {e}", out.display()))?
            .filter_map(|e| e.ok())
            .filter(|e| e.path().is_file())
            .filter_map(|e| e.file_name().to_str().map(str::to_string))
            .collect();
        files.sort();
        Ok(Drawn { headline, files })
    }
}

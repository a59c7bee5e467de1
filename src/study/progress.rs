//! A sweep's progress on stderr: indicatif's bar on a terminal; elsewhere (a batch job's
//! log under Slurm, a pipe) the cell count at the start and a plain line every
//! [`PLAIN_EVERY`] (or `$WECSTUDY_PROGRESS_SECONDS`), which a log keeps readable where a
//! redrawn bar would not.
//!
//! ```
//! use wecstudy::study::progress::Progress;
//! let p = Progress::new(3, false); // hidden: nothing is printed
//! for _ in 0..3 {
//!     p.inc();
//! }
//! p.finish();
//! ```
//!
//! A plain line: `wecstudy: 1200/5000 cells (24.0 %) in 310 s, 3.9 cells/s, ETA 980 s`.

use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// How often a plain progress line is printed when stderr is not a terminal.
pub const PLAIN_EVERY: Duration = Duration::from_secs(60);

/// The progress of `total` cells (see the module docs).
pub struct Progress {
    bar: ProgressBar,
    plain: Option<Plain>,
}

struct Plain {
    total: usize,
    start: Instant,
    every: Duration,
    /// Cells done, and when the last line was printed.
    state: Mutex<(usize, Instant)>,
}

impl Progress {
    /// Progress of `total` cells, `shown` or not at all (`--quiet`).
    pub fn new(total: usize, shown: bool) -> Progress {
        if shown && std::io::stderr().is_terminal() {
            let bar =
                ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
            if let Ok(style) = ProgressStyle::with_template(
                "{bar:40} {pos}/{len} cells  {per_sec}  ETA {eta}  {msg}",
            ) {
                bar.set_style(style);
            }
            return Progress { bar, plain: None };
        }
        let plain = shown.then(|| {
            eprintln!("wecstudy: {total} cells to run");
            let every = std::env::var("WECSTUDY_PROGRESS_SECONDS")
                .ok()
                .and_then(|s| s.trim().parse::<f64>().ok())
                .filter(|s| s.is_finite() && *s >= 0.0)
                .map_or(PLAIN_EVERY, Duration::from_secs_f64);
            let now = Instant::now();
            Plain {
                total,
                start: now,
                every,
                state: Mutex::new((0, now)),
            }
        });
        Progress {
            bar: ProgressBar::hidden(),
            plain,
        }
    }

    /// One more cell done.
    pub fn inc(&self) {
        self.bar.inc(1);
        let Some(p) = &self.plain else { return };
        let Ok(mut s) = p.state.lock() else { return };
        s.0 += 1;
        let now = Instant::now();
        if now.duration_since(s.1) >= p.every && s.0 < p.total {
            s.1 = now;
            eprintln!("{}", p.line(s.0, now));
        }
    }

    /// The end: the bar is cleared (the sweep's report follows).
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl Plain {
    fn line(&self, done: usize, now: Instant) -> String {
        let secs = now.duration_since(self.start).as_secs_f64();
        let rate = done as f64 / secs.max(1e-9);
        let left = self.total.saturating_sub(done) as f64 / rate.max(1e-12);
        format!(
            "wecstudy: {done}/{} cells ({:.1} %) in {secs:.0} s, {rate:.3} cells/s, ETA {left:.0} s",
            self.total,
            100.0 * done as f64 / self.total.max(1) as f64
        )
    }
}

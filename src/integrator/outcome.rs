//! The integrator's settings ([`Options`]) and what a run returns ([`Outcome`]: how it
//! ended, [`Status`], and its work counters, [`Stats`]).
//!
//! ```
//! use wecstudy::integrator::Options;
//! let o = Options::with_tolerances(1e-6, 1e-7);
//! assert_eq!((o.rtol, o.atol), (1e-6, 1e-7));
//! ```

/// Solver settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Relative tolerance (thesis: 1e-4).
    pub rtol: f64,
    /// Absolute tolerance (thesis: 1e-5).
    pub atol: f64,
    /// First step; `None` chooses it from the problem (Hairer's estimate).
    pub initial_step: Option<f64>,
    /// Largest step allowed, s.
    pub max_step: f64,
    /// A step needed below this ends the run with [`Status::StepSizeTooSmall`], s.
    pub min_step: f64,
    /// Accepted plus rejected steps before [`Status::MaxSteps`].
    pub max_steps: usize,
    /// Events are located to this width of time bracket, s.
    pub event_time_tol: f64,
    /// Two events closer than this in time count as a chattering pair, s.
    pub chatter_window: f64,
    /// This many consecutive chattering events end the run with [`Status::Chattering`].
    pub chatter_max_events: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            rtol: 1e-4,
            atol: 1e-5,
            initial_step: None,
            max_step: f64::INFINITY,
            min_step: 1e-12,
            max_steps: 10_000_000,
            event_time_tol: 1e-10,
            chatter_window: 1e-6,
            chatter_max_events: 20,
        }
    }
}

impl Options {
    /// Default options with the given tolerances.
    pub fn with_tolerances(rtol: f64, atol: f64) -> Self {
        Options {
            rtol,
            atol,
            ..Options::default()
        }
    }
}

/// How a run ended. Every variant carries the time it ended at.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// Reached `t_end`.
    Finished,
    /// An event handler returned [`EventAction::Stop`](super::EventAction::Stop).
    Stopped {
        /// Time of the event.
        t: f64,
        /// Which switching function fired.
        switch: usize,
    },
    /// The step size needed fell below [`Options::min_step`].
    StepSizeTooSmall {
        /// Time reached.
        t: f64,
        /// The step that was needed.
        h: f64,
    },
    /// Too many events in a vanishing interval (Zeno behaviour or a mode that cannot settle).
    Chattering {
        /// Time of the last event.
        t: f64,
        /// How many events happened within the chatter window of each other.
        events: usize,
    },
    /// The right-hand side or the state became NaN or infinite and could not be avoided by smaller steps.
    NonFinite {
        /// Time reached.
        t: f64,
    },
    /// [`Options::max_steps`] were taken.
    MaxSteps {
        /// Time reached.
        t: f64,
    },
}

impl Status {
    /// True for [`Status::Finished`] and [`Status::Stopped`] (ended as asked).
    pub fn is_success(&self) -> bool {
        matches!(self, Status::Finished | Status::Stopped { .. })
    }
    /// A short machine-readable name: `finished`, `stopped`, `step_too_small`, `chattering`, `non_finite`, `max_steps`.
    pub fn name(&self) -> &'static str {
        match self {
            Status::Finished => "finished",
            Status::Stopped { .. } => "stopped",
            Status::StepSizeTooSmall { .. } => "step_too_small",
            Status::Chattering { .. } => "chattering",
            Status::NonFinite { .. } => "non_finite",
            Status::MaxSteps { .. } => "max_steps",
        }
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Status::Finished => write!(f, "finished"),
            Status::Stopped { t, switch } => write!(f, "stopped by event {switch} at t = {t:.6} s"),
            Status::StepSizeTooSmall { t, h } => {
                write!(f, "step size collapsed to {h:.3e} s at t = {t:.6} s")
            }
            Status::Chattering { t, events } => {
                write!(
                    f,
                    "chattering: {events} events in a vanishing interval ending at t = {t:.6} s"
                )
            }
            Status::NonFinite { t } => write!(f, "state became non-finite at t = {t:.6} s"),
            Status::MaxSteps { t } => write!(f, "maximum number of steps reached at t = {t:.6} s"),
        }
    }
}

/// Work counters of a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps (a step cut at an event counts once).
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
    /// Events handled.
    pub events: usize,
    /// Switching-function evaluations.
    pub switch_evals: usize,
}

/// The result of [`Dopri5::integrate`](super::Dopri5::integrate).
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// How the run ended.
    pub status: Status,
    /// The time the state was left at.
    pub t: f64,
    /// Work counters.
    pub stats: Stats,
}

//! The contract between a hybrid system and the integrator ([`HybridSystem`]): its state
//! and right-hand side, its switching functions with the direction each must cross in,
//! and what it does at an event. See the [`crate::integrator`] module docs for the
//! guarantees the integrator gives.
//!
//! ```
//! use wecstudy::integrator::{Direction, EventAction, HybridSystem};
//! /// A ball falling from 1 m that stops when it reaches the floor.
//! struct Ball;
//! impl HybridSystem for Ball {
//!     fn dim(&self) -> usize { 2 }
//!     fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) { dy[0] = y[1]; dy[1] = -9.81; }
//!     fn n_switches(&self) -> usize { 1 }
//!     fn switches(&mut self, _t: f64, y: &[f64], g: &mut [f64]) { g[0] = y[0]; }
//!     fn direction(&self, _k: usize) -> Direction { Direction::Falling }
//!     fn on_event(&mut self, _k: usize, _t: f64, _y: &mut [f64]) -> EventAction { EventAction::Stop }
//! }
//! assert_eq!(Ball.dim(), 2);
//! ```

/// The direction in which a switching function must cross zero for its event to fire.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// From negative to positive.
    Rising,
    /// From positive to negative.
    Falling,
    /// Either way.
    Either,
}

impl Direction {
    pub(super) fn fires(self, before: f64, after: f64) -> bool {
        match self {
            Direction::Rising => before < 0.0 && after >= 0.0,
            Direction::Falling => before > 0.0 && after <= 0.0,
            Direction::Either => (before < 0.0 && after >= 0.0) || (before > 0.0 && after <= 0.0),
        }
    }
}

impl Direction {
    /// With g of one sign at both ends of a step and rates dg0, dg1 there: does g turn
    /// inside the step (an extremum) on the side from which this direction crosses?
    pub(super) fn may_graze(self, g0: f64, g1: f64, dg0: f64, dg1: f64) -> bool {
        let from_below = g0 < 0.0 && g1 < 0.0 && dg0 > 0.0 && dg1 < 0.0;
        let from_above = g0 > 0.0 && g1 > 0.0 && dg0 < 0.0 && dg1 > 0.0;
        match self {
            Direction::Rising => from_below,
            Direction::Falling => from_above,
            Direction::Either => from_below || from_above,
        }
    }
}

/// What the integrator does after an event has been handled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventAction {
    /// Restart integration in the (possibly new) mode.
    Continue,
    /// End the run here with [`Status::Stopped`](super::Status::Stopped).
    Stop,
}

/// A hybrid dynamical system: a right-hand side per mode, switching functions, and a
/// handler that switches mode at an event. All methods are called with slices of length
/// [`HybridSystem::dim`]; implementations should not allocate.
pub trait HybridSystem {
    /// Length of the state vector.
    fn dim(&self) -> usize;
    /// The first this-many components are error-controlled; the rest (quadratures,
    /// e.g. energy accumulators) are integrated but do not steer the step size.
    fn error_controlled(&self) -> usize {
        self.dim()
    }
    /// ẏ = f(t, y) in the current mode.
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]);
    /// How many switching functions the current mode has (may change at an event).
    fn n_switches(&self) -> usize;
    /// The switching functions g_k(t, y), k < [`HybridSystem::n_switches`], of the current mode.
    fn switches(&mut self, t: f64, y: &[f64], g: &mut [f64]);
    /// Switching function `k` alone at (t, y), what event location calls at each iterate;
    /// `scratch` has room for all of them. The default evaluates them all
    /// ([`HybridSystem::switches`]); a system whose functions differ in cost (one needs the
    /// whole right-hand side, another only a position) may evaluate just `k`, to the same
    /// bits as `switches` gives it.
    fn switch(&mut self, k: usize, t: f64, y: &[f64], scratch: &mut [f64]) -> f64 {
        self.switches(t, y, scratch);
        scratch[k]
    }
    /// dg_k/dt along the solution at (t, y), with ẏ = `dy` already evaluated, into `dg`
    /// (k < [`HybridSystem::n_switches`]); returns whether rates are given at all.
    ///
    /// Optional, and what makes grazing safe: with rates, a switching function that
    /// crosses its threshold and comes back within one step (equal signs at both ends,
    /// an extremum between them) is still found, at the first of its two crossings,
    /// whatever the step size. A component left NaN opts that function out. The default
    /// gives none, so only sign changes between step ends fire.
    fn switch_rates(&mut self, _t: f64, _y: &[f64], _dy: &[f64], _dg: &mut [f64]) -> bool {
        false
    }
    /// The crossing direction that makes switching function `k` fire.
    fn direction(&self, k: usize) -> Direction;
    /// Switching function `k` fired at `t` with state `y`: change mode, optionally
    /// modify `y` (e.g. an impact), and say whether to go on.
    fn on_event(&mut self, k: usize, t: f64, y: &mut [f64]) -> EventAction;
    /// Sees each accepted (sub)step, after the integrator's observer and before the event
    /// that ends it (if any) is handled, so the system is still in the step's mode. For what
    /// must be taken at the integrator's steps rather than on an output grid (a PTO's
    /// extremes). `step.t1` is the last point [`HybridSystem::rhs`] was called at unless an
    /// event cut the step (Dormand–Prince evaluates its last stage at the step's end).
    /// The default does nothing.
    fn observe(&mut self, _step: &super::Step) {}
}

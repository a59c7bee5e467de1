//! Bounded tuning of a strategy's parameters for the highest mean power: in 1-D Brent's
//! method (argmin's `BrentOpt`), on log(damping) for a damping (better conditioned: the
//! power curve is nearly symmetric in log µ around its optimum); in 2-D — a latching or
//! declutching parameter with its damping — Nelder–Mead (argmin's `NelderMead`) on the
//! unit square of the two bounded axes ([`maximise_joint`]).
//!
//! ```
//! use wecstudy::study::tuning::{maximise, TuneSpec};
//! // A smooth curve with its maximum at x = 3.
//! let spec = TuneSpec { lower: 0.1, upper: 100.0, log: true, max_evaluations: 40, tolerance: 1e-6 };
//! let out = maximise(&spec, |x| Ok((x / (1.0 + (x / 3.0).powi(2)), ()))).unwrap();
//! assert!((out.param - 3.0).abs() < 1e-3 && !out.on_bound);
//! ```
//!
//! Every evaluation of one tuning uses the same seed (common random numbers), so the
//! objective is a smooth function of the parameter and Brent's parabolic steps apply.
//!
//! ```
//! use wecstudy::study::tuning::{maximise_joint, JointSpec, TuneSpec};
//! // A ridge with its maximum at (0.4, 3e5), the two parameters coupled.
//! let axis = |lower, upper, log| TuneSpec { lower, upper, log, max_evaluations: 0, tolerance: 0.0 };
//! let spec = JointSpec { axes: [axis(0.0, 1.0, false), axis(1e4, 1e7, true)], start: [0.5, 2e5], step: 0.25,
//!                        max_evaluations: 60, tolerance: 1e-6 };
//! let f = |x: f64, b: f64| { let l = (b / 3e5).ln(); Ok((1.0 - (x - 0.4 - 0.1 * l).powi(2) - 0.2 * l * l, ())) };
//! let out = maximise_joint(&spec, f).unwrap();
//! assert!((out.params[0] - 0.4).abs() < 1e-2 && (out.params[1] / 3e5 - 1.0).abs() < 0.05);
//! assert!(out.evaluations <= 60 && out.on_bound == [false, false]);
//! ```

use std::cell::RefCell;

use argmin::core::{CostFunction, Executor};
use argmin::solver::brent::BrentOpt;
use argmin::solver::neldermead::NelderMead;

use crate::{Error, Result};

/// The search: bounds (in the parameter's unit), scale, budget and tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TuneSpec {
    /// Lower bound, > 0 when `log`.
    pub lower: f64,
    /// Upper bound, > `lower`.
    pub upper: f64,
    /// Search on ln(parameter).
    pub log: bool,
    /// Most evaluations of the objective (≥ 3).
    pub max_evaluations: usize,
    /// Tolerance on the searched variable: absolute on ln(x) when `log`, else relative to
    /// the bounds' span.
    pub tolerance: f64,
}

/// What a tuning found.
#[derive(Debug, Clone, PartialEq)]
pub struct TuneOutcome<M> {
    /// The best parameter evaluated.
    pub param: f64,
    /// The objective (mean power, W) there.
    pub power: f64,
    /// What the evaluation returned there.
    pub best: M,
    /// Evaluations made.
    pub evaluations: usize,
    /// Whether the optimum sits within 1 % of the searched span from a bound
    /// (the true optimum may lie outside the bounds).
    pub on_bound: bool,
}

struct Objective<'a, M, F: FnMut(f64) -> Result<(f64, M)>> {
    f: RefCell<F>,
    log: bool,
    best: &'a RefCell<Option<(f64, f64, M)>>,
    evaluations: &'a RefCell<usize>,
    error: &'a RefCell<Option<Error>>,
}

impl<M, F: FnMut(f64) -> Result<(f64, M)>> CostFunction for Objective<'_, M, F> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, u: &f64) -> std::result::Result<f64, argmin::core::Error> {
        let x = if self.log { u.exp() } else { *u };
        *self.evaluations.borrow_mut() += 1;
        let result = (self.f.borrow_mut())(x);
        match result {
            Ok((power, metrics)) => {
                if !power.is_finite() {
                    let e = Error::numerical(format!("mean power is {power} at parameter {x}"));
                    *self.error.borrow_mut() = Some(e);
                    return Err(argmin::core::Error::msg("objective not finite"));
                }
                let mut best = self.best.borrow_mut();
                if best.as_ref().is_none_or(|(_, p, _)| power > *p) {
                    *best = Some((x, power, metrics));
                }
                Ok(-power)
            }
            Err(e) => {
                let e = Error::numerical(format!("at parameter {x:.6e}: {e}"));
                *self.error.borrow_mut() = Some(e);
                Err(argmin::core::Error::msg("evaluation failed"))
            }
        }
    }
}

/// Maximises `f(x) = (power, metrics)` over `spec`'s bounds with Brent's method.
/// An error of `f` stops the tuning and is returned (with the parameter it happened at).
pub fn maximise<M, F: FnMut(f64) -> Result<(f64, M)>>(
    spec: &TuneSpec,
    f: F,
) -> Result<TuneOutcome<M>> {
    if !(spec.lower.is_finite() && spec.upper.is_finite()) || spec.lower >= spec.upper {
        return Err(Error::invalid(
            "tune",
            format!("bounds [{}, {}] need lower < upper", spec.lower, spec.upper),
        ));
    }
    if spec.log && spec.lower <= 0.0 {
        return Err(Error::invalid(
            "tune.lower",
            "must be > 0 for a search on the logarithm",
        ));
    }
    if spec.max_evaluations < 3 {
        return Err(Error::invalid("tune.max_evaluations", "must be at least 3"));
    }
    let (a, b) = if spec.log {
        (spec.lower.ln(), spec.upper.ln())
    } else {
        (spec.lower, spec.upper)
    };
    let t = if spec.log {
        spec.tolerance
    } else {
        spec.tolerance * (b - a)
    };
    let solver = BrentOpt::new(a, b).set_tolerance(f64::EPSILON.sqrt(), t.max(1e-12));
    let (best, evaluations, error) = (RefCell::new(None), RefCell::new(0), RefCell::new(None));
    let problem = Objective {
        f: RefCell::new(f),
        log: spec.log,
        best: &best,
        evaluations: &evaluations,
        error: &error,
    };
    let max_iters = (spec.max_evaluations - 1) as u64;
    let run = Executor::new(problem, solver)
        .configure(|s| s.max_iters(max_iters))
        .run()
        .map(|_| ());
    if let Some(e) = error.into_inner() {
        return Err(e);
    }
    if let Err(e) = run {
        return Err(Error::numerical(format!("tuning failed: {e}")));
    }
    let evaluations = evaluations.into_inner();
    let Some((param, power, best)) = best.into_inner() else {
        return Err(Error::numerical("tuning made no evaluation"));
    };
    let u = if spec.log { param.ln() } else { param };
    let margin = 0.01 * (b - a);
    let on_bound = u - a <= margin || b - u <= margin;
    Ok(TuneOutcome {
        param,
        power,
        best,
        evaluations,
        on_bound,
    })
}

/// A joint 2-D search: each parameter's bounds and scale as in [`TuneSpec`] (its own
/// `max_evaluations` and `tolerance` unused), a start point, the budget and the tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointSpec {
    /// The two parameters' bounds and scales.
    pub axes: [TuneSpec; 2],
    /// Where the first simplex is centred (clamped into the bounds).
    pub start: [f64; 2],
    /// The first simplex's step along each axis, as a fraction of its span, in (0, 0.5]: a
    /// quarter from a guess, less from an estimate of the optimum (a smaller simplex needs
    /// fewer contractions, but stops early on a flat patch if it starts far away).
    pub step: f64,
    /// Most evaluations of the objective (≥ 4: the first simplex takes 3).
    pub max_evaluations: usize,
    /// Stop when the spread (standard deviation) of the three best powers evaluated falls
    /// below this fraction of the best (once it is positive).
    pub tolerance: f64,
}

/// What a joint tuning found.
#[derive(Debug, Clone, PartialEq)]
pub struct JointOutcome<M> {
    /// The best parameters evaluated.
    pub params: [f64; 2],
    /// The objective (mean power, W) there.
    pub power: f64,
    /// What the evaluation returned there.
    pub best: M,
    /// Evaluations made (distinct points: a point clamped onto one already evaluated is free).
    pub evaluations: usize,
    /// Per parameter, whether the optimum sits within 1 % of its searched span from a bound.
    pub on_bound: [bool; 2],
}

/// The unit square's coordinate of a parameter and back.
fn to_unit(s: &TuneSpec, x: f64) -> f64 {
    if s.log {
        (x.ln() - s.lower.ln()) / (s.upper.ln() - s.lower.ln())
    } else {
        (x - s.lower) / (s.upper - s.lower)
    }
}
fn from_unit(s: &TuneSpec, u: f64) -> f64 {
    if s.log {
        (s.lower.ln() + u * (s.upper.ln() - s.lower.ln())).exp()
    } else {
        s.lower + u * (s.upper - s.lower)
    }
}

type Memo<M> = Vec<([f64; 2], f64, M)>;

struct JointObjective<'a, M, F: FnMut(f64, f64) -> Result<(f64, M)>> {
    f: RefCell<F>,
    spec: &'a JointSpec,
    memo: &'a RefCell<Memo<M>>,
    reference: RefCell<Option<f64>>,
    error: &'a RefCell<Option<Error>>,
}

const BUDGET_SPENT: &str = "evaluation budget spent";
const CONVERGED: &str = "converged";

/// Whether the search has converged: after the first simplex, the three best powers
/// evaluated have a standard deviation below `tolerance` times the best, and the best is
/// positive. Not argmin's test on its simplex's costs, which are scaled by the power at the
/// start: from a start outside the linear model's validity (score ≤ 0, see
/// `CellMetrics::tuning_score`) that test stops among scores that all tend to 0 at the
/// validity limit, before any valid point is found.
fn converged<M>(memo: &Memo<M>, tolerance: f64) -> bool {
    if memo.len() <= 3 {
        return false;
    }
    let mut p: Vec<f64> = memo.iter().map(|m| m.1).collect();
    p.sort_by(|a, b| b.total_cmp(a));
    let mean = (p[0] + p[1] + p[2]) / 3.0;
    let sd = (p[..3].iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 2.0).sqrt();
    p[0] > 0.0 && sd < tolerance * p[0]
}

impl<M: Clone, F: FnMut(f64, f64) -> Result<(f64, M)>> CostFunction for JointObjective<'_, M, F> {
    type Param = Vec<f64>;
    type Output = f64;
    /// −P(clamped point)/P_start plus the distance outside the unit square: a point outside
    /// the bounds costs more than its projection, so the simplex comes back.
    fn cost(&self, u: &Vec<f64>) -> std::result::Result<f64, argmin::core::Error> {
        let c = [u[0].clamp(0.0, 1.0), u[1].clamp(0.0, 1.0)];
        let outside = ((u[0] - c[0]).powi(2) + (u[1] - c[1]).powi(2)).sqrt();
        let known = self
            .memo
            .borrow()
            .iter()
            .find(|(p, ..)| *p == c)
            .map(|m| m.1);
        let power = match known {
            Some(p) => p,
            None => {
                // argmin's Nelder–Mead unwraps the costs of its first simplex: those three
                // evaluations answer +∞ after a failure instead of an error.
                let first_simplex = self.memo.borrow().len() < 3;
                if self.error.borrow().is_some()
                    || self.memo.borrow().len() >= self.spec.max_evaluations
                {
                    if first_simplex {
                        return Ok(f64::INFINITY);
                    }
                    return Err(argmin::core::Error::msg(BUDGET_SPENT));
                }
                let x = [
                    from_unit(&self.spec.axes[0], c[0]),
                    from_unit(&self.spec.axes[1], c[1]),
                ];
                let failure = match (self.f.borrow_mut())(x[0], x[1]) {
                    Ok((p, m)) if p.is_finite() => {
                        self.memo.borrow_mut().push((c, p, m));
                        None
                    }
                    Ok((p, _)) => Some(format!("mean power is {p}")),
                    Err(e) => Some(e.to_string()),
                };
                if let Some(why) = failure {
                    *self.error.borrow_mut() = Some(Error::numerical(format!(
                        "at parameters ({:.6e}, {:.6e}): {why}",
                        x[0], x[1]
                    )));
                    return if first_simplex {
                        Ok(f64::INFINITY)
                    } else {
                        Err(argmin::core::Error::msg("evaluation failed"))
                    };
                }
                if converged(&self.memo.borrow(), self.spec.tolerance) {
                    return Err(argmin::core::Error::msg(CONVERGED));
                }
                self.memo.borrow().last().map_or(f64::NAN, |m| m.1)
            }
        };
        let reference = *self
            .reference
            .borrow_mut()
            .get_or_insert(power.abs().max(1.0));
        Ok(-power / reference + outside)
    }
}

/// Maximises `f(x₁, x₂) = (power, metrics)` over `spec`'s box with argmin's Nelder–Mead on
/// the unit square (each axis linear or logarithmic as its [`TuneSpec`] says; a point
/// outside is evaluated at its projection and penalised by its distance). It stops when the
/// three best powers agree to `spec.tolerance` or the budget is spent, and returns the best
/// point evaluated. An error of `f` stops the tuning and is returned.
pub fn maximise_joint<M: Clone, F: FnMut(f64, f64) -> Result<(f64, M)>>(
    spec: &JointSpec,
    f: F,
) -> Result<JointOutcome<M>> {
    for (i, a) in spec.axes.iter().enumerate() {
        if !(a.lower.is_finite() && a.upper.is_finite()) || a.lower >= a.upper {
            return Err(Error::invalid(
                "tune",
                format!(
                    "parameter {}: bounds [{}, {}] need lower < upper",
                    i + 1,
                    a.lower,
                    a.upper
                ),
            ));
        }
        if a.log && a.lower <= 0.0 {
            return Err(Error::invalid(
                "tune.lower",
                "must be > 0 for a search on the logarithm",
            ));
        }
    }
    if spec.max_evaluations < 4 {
        return Err(Error::invalid(
            "tune.max_evaluations",
            "must be at least 4 for a joint tuning",
        ));
    }
    if !(spec.step > 0.0 && spec.step <= 0.5) {
        return Err(Error::invalid(
            "tune",
            format!("first step {} must be in (0, 0.5]", spec.step),
        ));
    }
    if !(spec.tolerance > 0.0 && spec.tolerance.is_finite()) {
        return Err(Error::invalid("tune.tolerance", "must be finite and > 0"));
    }
    let u0: Vec<f64> = (0..2)
        .map(|i| {
            let u = to_unit(&spec.axes[i], spec.start[i]);
            if u.is_finite() {
                u.clamp(0.0, 1.0)
            } else {
                0.5
            }
        })
        .collect();
    // The first simplex: the start and a step of `spec.step` along each axis, inwards.
    let st = spec.step;
    let step = |u: f64| if u + st <= 1.0 { u + st } else { u - st };
    let simplex = vec![
        u0.clone(),
        vec![step(u0[0]), u0[1]],
        vec![u0[0], step(u0[1])],
    ];
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(0.0)
        .map_err(|e| Error::numerical(format!("tuning: {e}")))?;
    let (memo, error) = (RefCell::new(Vec::new()), RefCell::new(None));
    let problem = JointObjective {
        f: RefCell::new(f),
        spec,
        memo: &memo,
        reference: RefCell::new(None),
        error: &error,
    };
    // Every iteration evaluates at least one new point or re-uses a clamped one, so the
    // budget, not the iteration count, ends a search that does not converge.
    let run = Executor::new(problem, solver)
        .configure(|s| s.max_iters(4 * spec.max_evaluations as u64))
        .run()
        .map(|_| ());
    if let Some(e) = error.into_inner() {
        return Err(e);
    }
    if let Err(e) = run
        && !e.to_string().contains(BUDGET_SPENT)
        && !e.to_string().contains(CONVERGED)
    {
        return Err(Error::numerical(format!("tuning failed: {e}")));
    }
    let memo = memo.into_inner();
    let evaluations = memo.len();
    let Some((u, power, best)) = memo
        .into_iter()
        .max_by(|a, b| a.1.partial_cmp(&b.1).unwrap_or(std::cmp::Ordering::Equal))
    else {
        return Err(Error::numerical("tuning made no evaluation"));
    };
    let on_bound = [u[0] <= 0.01 || u[0] >= 0.99, u[1] <= 0.01 || u[1] >= 0.99];
    Ok(JointOutcome {
        params: [
            from_unit(&spec.axes[0], u[0]),
            from_unit(&spec.axes[1], u[1]),
        ],
        power,
        best,
        evaluations,
        on_bound,
    })
}

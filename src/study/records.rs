//! A cell's record from its outcome, with the notes its measurements call for (a tuned
//! optimum on a bound, the buoy outside the linear model, a physical bound exceeded, a sea
//! beyond breaking, an energy balance that does not close), and the join of shards' records.
//!
//! ```no_run
//! use wecstudy::study::{Study, sweep::merge_records};
//! # fn demo(study: &Study, a: Vec<wecstudy::study::CellRecord>, b: Vec<wecstudy::study::CellRecord>) -> wecstudy::Result<()> {
//! let all = merge_records(study, vec![a, b])?; // refuses a cell twice or not the study's
//! # Ok(()) }
//! ```

use std::collections::BTreeMap;

use crate::control::Strategy;
use crate::simulation::response::energy_balance_closes;
use crate::study::Study;
use crate::study::grid::{Cell, CellKey};
use crate::study::sweep::{CellEvaluator, CellRecord, OUTSIDE_VALIDITY_LIMIT, Outcome, Status};
use crate::{Error, Result};

/// The record of a cell from its outcome, with the notes its measurements call for.
pub(crate) fn record<E: CellEvaluator>(
    study: &Study,
    evaluator: &E,
    cell: &Cell,
    outcome: Outcome,
) -> CellRecord {
    let strategy = &study.strategies[cell.key.strategy];
    let grid = &study.grids[cell.key.grid];
    let mut rec = CellRecord {
        key: cell.key,
        grid: grid.name.clone(),
        wave_kind: grid.kind,
        hs_m: cell.sea.height(),
        te_s: cell.sea.period(),
        tp_s: cell.sea.peak_period(),
        strategy: strategy.name.clone(),
        seed: cell.seed,
        duration_s: study.simulation.duration_s,
        damping_n_s_per_m: None,
        latch_threshold_m: None,
        latch_duration_s: None,
        horizon_s: None,
        metrics: None,
        wave_power_flux_w_per_m: evaluator.wave_power_flux(&cell.sea),
        evaluations: 0,
        on_bound: None,
        damping_on_bound: None,
        control_on_bound: None,
        status: Status::Failed,
        message: String::new(),
    };
    match outcome {
        Ok((params, metrics, evaluations, [control_on_bound, damping_on_bound])) => {
            // A switching strategy without its own damping uses the ideal PTO's.
            let pto_damping = match &study.device.pto {
                crate::simulation::PtoConfig::Ideal(p) => Some(p.damping_n_s_per_m),
                _ => None,
            };
            match params {
                Strategy::LinearDamping { damping_n_s_per_m } => {
                    rec.damping_n_s_per_m = Some(damping_n_s_per_m)
                }
                Strategy::LatchThreshold { threshold_m, .. } => {
                    rec.latch_threshold_m = threshold_m.or(metrics.threshold_used_m)
                }
                Strategy::LatchDuration { duration_s, .. }
                | Strategy::DeclutchDuration { duration_s, .. } => {
                    rec.latch_duration_s = Some(duration_s)
                }
                Strategy::LatchPredictive { horizon_s, .. }
                | Strategy::LatchOptimal { horizon_s, .. } => rec.horizon_s = horizon_s,
                Strategy::None => {}
            }
            if params.latches() || matches!(params, Strategy::DeclutchDuration { .. }) {
                rec.damping_n_s_per_m = params.engaged_damping().or(pto_damping);
            }
            let on_bound = match (control_on_bound, damping_on_bound) {
                (None, None) => None,
                (a, b) => Some(a.unwrap_or(false) || b.unwrap_or(false)),
            };
            rec.metrics = Some(metrics);
            rec.evaluations = evaluations;
            rec.on_bound = on_bound;
            rec.damping_on_bound = damping_on_bound;
            rec.control_on_bound = control_on_bound;
            rec.status = Status::Ok;
            if on_bound == Some(true) {
                rec.message = "tuned optimum on a bound of the search".to_string();
            }
            let mut note = |text: String| {
                if !rec.message.is_empty() {
                    rec.message.push_str("; ");
                }
                rec.message.push_str(&text);
            };
            if metrics.outside_validity_fraction > 0.0 {
                note(format!(
                    "buoy outside the linear model's validity {:.1} % of the time",
                    100.0 * metrics.outside_validity_fraction
                ));
            }
            if let Some(v) = metrics.bound_violation() {
                note(v);
            }

            let finite = [
                Some(metrics.mean_power_mech_w),
                metrics.mean_power_elec_w,
                Some(metrics.max_stroke_m),
                Some(metrics.energy_residual),
            ]
            .into_iter()
            .flatten()
            .all(f64::is_finite);
            if !finite {
                rec.status = Status::Failed;
                note("a measured value is not finite (NaN or infinite)".to_string());
            }
            if metrics.outside_validity_fraction > OUTSIDE_VALIDITY_LIMIT {
                rec.status = Status::Failed;
                note(format!(
                    "failed: above the limit of {:.0} % outside the linear model (fully \
                     submerged or out of the water): its power is not a result of this model",
                    100.0 * OUTSIDE_VALIDITY_LIMIT
                ));
            }
            if metrics.settled == Some(false) {
                note(format!(
                    "the run did not settle: its window's halves or its stored energy differ by \
                     more than {:.0} % (a mean power of a transient; lengthen the run or check \
                     the drivetrain's limits)",
                    100.0 * crate::simulation::run::SETTLE_TOLERANCE
                ));
            }
            if let Some(t) = metrics.time_at_speed_limit.filter(|t| *t > 0.0) {
                note(format!(
                    "speed limit binds {t:.1} s, {:.3} MJ curtailed",
                    metrics.curtailed_energy.unwrap_or(0.0) / 1e6
                ));
            }
            if !energy_balance_closes(metrics.energy_residual) {
                note(format!(
                    "energy balance closes only to {:.1e} of the absorbed energy (integration \
                     error: tighten simulation.rtol)",
                    metrics.energy_residual
                ));
            }
        }
        Err(e) => rec.message = e,
    }
    // Whatever the outcome: the sea state is not one that exists.
    if let Some(b) = cell.sea.breaking_note() {
        if !rec.message.is_empty() {
            rec.message.push_str("; ");
        }
        rec.message.push_str(&b);
    }
    rec
}

/// Joins the records of several shards: refuses a cell that appears twice, or cells that are
/// not the study's; returns them sorted by key. Completeness is checked by the caller
/// (which knows which shards it read).
pub fn merge_records(study: &Study, parts: Vec<Vec<CellRecord>>) -> Result<Vec<CellRecord>> {
    let wanted: std::collections::BTreeSet<CellKey> = study.cells().iter().map(|c| c.key).collect();
    let mut all: BTreeMap<CellKey, CellRecord> = BTreeMap::new();
    for (i, part) in parts.into_iter().enumerate() {
        for r in part {
            if !wanted.contains(&r.key) {
                return Err(Error::invalid(
                    "merge",
                    format!(
                        "part {}: cell ({}) is not in the study `{}`",
                        i + 1,
                        r.key,
                        study.name
                    ),
                ));
            }
            let key = r.key;
            if all.insert(key, r).is_some() {
                return Err(Error::invalid(
                    "merge",
                    format!("cell ({key}) appears twice (part {})", i + 1),
                ));
            }
        }
    }
    Ok(all.into_values().collect())
}

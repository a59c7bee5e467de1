//! `summary.md`: the Markdown summary of a study a person reads in a terminal (the matrices
//! as tables, the AEP, the share of the bound ([`super::bound_share`]), the failed cells,
//! the line on the physical bounds).
//!
//! ```no_run
//! # fn demo(study: &wecstudy::study::Study, records: &[wecstudy::study::CellRecord]) {
//! let m = wecstudy::study::matrix::Matrices::build(study, records);
//! print!("{}", wecstudy::output::summary::summary_markdown(study, records, &m));
//! # }
//! ```

use crate::study::Study;
use crate::study::matrix::{Matrices, Matrix};
use crate::study::schema::GridKind;
use crate::study::sweep::{CellMetrics, CellRecord, Status};

fn fmt_cell(v: Option<f64>, scale: f64, prec: usize) -> String {
    v.map(|x| format!("{:.*}", prec, x * scale))
        .unwrap_or_else(|| "—".into())
}

fn markdown_matrix(m: &Matrix, scale: f64, prec: usize, unit: &str) -> String {
    let (rl, cl) = if m.kind == GridKind::Regular {
        ("H (m)", "T (s)")
    } else {
        ("Hs (m)", "Te (s)")
    };
    let mut s = format!("{rl} \\ {cl} [{unit}] |");
    for t in &m.periods {
        s.push_str(&format!(" {t} |"));
    }
    s.push_str("\n---|");
    s.push_str(&"---:|".repeat(m.periods.len()));
    s.push('\n');
    for (i, h) in m.heights.iter().enumerate() {
        s.push_str(&format!("{h} |"));
        for v in &m.values[i] {
            s.push_str(&format!(" {} |", fmt_cell(*v, scale, prec)));
        }
        s.push('\n');
    }
    s
}

/// The Markdown summary a person reads in a terminal.
pub fn summary_markdown(study: &Study, records: &[CellRecord], m: &Matrices) -> String {
    let failed = records
        .iter()
        .filter(|r| r.status == Status::Failed)
        .count();
    let on_bound = records.iter().filter(|r| r.on_bound == Some(true)).count();
    let evals: usize = records.iter().map(|r| r.evaluations).sum();
    let mut s = format!("# {}\n\n{}\n\n", study.name, study.description);
    s.push_str(&format!(
        "{} cells ({} failed, {} tuned on a bound), {} simulations; {} hydrostatics; {} mean power; {} (Te/Tp = {:.4}), {} s records, seeds {:?}; integrator rtol {:e}, atol {:e}; worst energy-balance residual {:.1e}.\n\n",
        records.len(),
        failed,
        on_bound,
        evals,
        match (study.device.hydrostatics, study.device.hull.evaluation()) {
            (crate::simulation::hull::Hydrostatics::Nonlinear, Ok(e)) =>
                format!("nonlinear ({} evaluation)", e.name()),
            (h, _) => h.name().to_string(),
        },
        study.objective.name(),
        study.spectrum.describe(),
        study.te_over_tp,
        study.simulation.duration_s,
        study.seeds,
        study.simulation.rtol,
        study.simulation.atol,
        records
            .iter()
            .filter_map(|r| r.metrics.map(|m| m.energy_residual))
            .fold(0.0, f64::max)
    ));
    s.push_str(&bounds_line(records));
    s.push_str(&fit_line(study, records));
    for p in &m.power {
        s.push_str(&format!(
            "## Power matrix `{}` — grid `{}` (kW)\n\n",
            p.strategy, p.grid
        ));
        s.push_str(&markdown_matrix(p, 1e-3, 1, "kW"));
        s.push('\n');
    }
    for r in &m.ratio {
        s.push_str(&format!(
            "## Ratio `{}` — grid `{}`\n\n",
            r.strategy, r.grid
        ));
        s.push_str(&markdown_matrix(r, 1.0, 2, "-"));
        s.push('\n');
    }
    if let Some(o) = &m.occurrence {
        s.push_str(&format!(
            "## Occurrence (% of the year) — grid `{}`\n\n",
            o.grid
        ));
        s.push_str(&markdown_matrix(o, 100.0, 2, "%"));
        s.push('\n');
    }
    if !m.aep.is_empty() {
        s.push_str("## AEP\n\nstrategy | AEP (MWh/yr) | occurrence covered | occurrence missing (failed cells)\n---|---:|---:|---:\n");
        for a in &m.aep {
            s.push_str(&format!(
                "{} | {:.1} | {:.4} | {:.4}\n",
                a.strategy,
                a.aep_wh / 1e6,
                a.occurrence_covered,
                a.occurrence_missing
            ));
        }
        s.push('\n');
    }
    if let Some(bound) = super::bound_share::bound_strategy(study) {
        let hours = study.site.as_ref().map_or(0.0, |site| site.hours_per_year);
        s.push_str(&super::bound_share::share_markdown(
            &super::bound_share::share_summary(&m.power, m.occurrence.as_ref(), bound, hours),
        ));
    }
    if failed > 0 {
        s.push_str("## Failed cells\n\n");
        for r in records
            .iter()
            .filter(|r| r.status == Status::Failed)
            .take(50)
        {
            s.push_str(&format!("- {}: {}\n", r.describe(), r.message));
        }
    }
    s
}

/// The summary's line on the radiation fit per cell: how many cells it misses by more than
/// the tolerance in their own band ([`CellMetrics::fit_flagged`]) and the worst of them, by
/// name, error and frequency; empty when no cell was checked.
pub fn fit_line(study: &Study, records: &[CellRecord]) -> String {
    let checked: Vec<(&CellRecord, f64, f64, bool)> = records
        .iter()
        .filter_map(|r| {
            let m = r.metrics?;
            Some((
                r,
                m.fit_power_error?,
                m.fit_error_omega_rad_s?,
                m.fit_flagged?,
            ))
        })
        .collect();
    let Some(worst) = checked
        .iter()
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
    else {
        return String::new();
    };
    let flagged = checked.iter().filter(|c| c.3).count();
    format!(
        "Radiation fit per cell: {flagged} of {} checked cells flagged (the fit's optimal-damper \
         power error over the cell's band above {:.2} %: their power is off by about as much; \
         column `fit_power_error`); worst {:+.2} % at ω = {:.4} rad/s in {}.\n\n",
        checked.len(),
        100.0 * study.device.radiation.power_tolerance,
        100.0 * worst.1,
        worst.2,
        worst.0.describe()
    )
}

/// The summary's line on the physical bounds: how many cells exceed the Falnes or the
/// stroke bound (a model error: 0 in a correct run) and how close the closest comes.
pub fn bounds_line(records: &[CellRecord]) -> String {
    let with: Vec<&CellMetrics> = records.iter().filter_map(|r| r.metrics.as_ref()).collect();
    let above = with
        .iter()
        .filter(|m| m.bound_violation().is_some())
        .count();
    let closest = |f: fn(&CellMetrics) -> Option<f64>| {
        with.iter()
            .filter_map(|m| f(m).map(|b| m.mean_power_mech_w / b))
            .fold(f64::NAN, f64::max)
    };
    let checked = with
        .iter()
        .filter(|m| m.radiation_limit_w.is_some() || m.stroke_limit_w.is_some())
        .count();
    format!(
        "Physical bounds: {above} of {checked} checked cells above the radiation (Falnes) or \
         stroke (Budal) bound (must be 0); highest mean power / Falnes limit {:.3}, / stroke \
         bound {:.3}.\n\n",
        closest(|m| m.radiation_limit_w),
        closest(|m| m.stroke_limit_w)
    )
}

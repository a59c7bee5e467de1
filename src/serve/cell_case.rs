//! A study's cell as a case of the run form ("open this cell as a case"): the study's device
//! and numerics, the cell's sea state and seed, its strategy with the parameters the cell
//! used (the tuned threshold, duration or damping), as the form's dotted study-file fields.
//! Run on the page, the case is the simulation the sweep made for the cell: the same power.
//!
//! ```
//! use wecstudy::serve::cell_case::value_text;
//! assert_eq!(value_text(&toml::Value::Float(2.0e5)), "200000.0");
//! assert_eq!(value_text(&toml::Value::String("builtin".into())), "builtin");
//! let dofs = toml::Value::Array(vec![toml::Value::String("heave".into())]);
//! assert_eq!(value_text(&dofs), "[\"heave\"]");
//! ```

use std::collections::BTreeMap;

use crate::control::StrategyKind;
use crate::report::StudyResults;
use crate::study::Study;
use crate::study::schema::GridKind;
use crate::waves::SeaState;
use crate::{Error, Result};

/// A value as a form field holds it (what [`crate::simulation::case::Setting::new`] reads
/// back to the same value): a string bare, numbers in Rust's shortest round-trip form, lists
/// and tables as TOML.
pub fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Float(f) => format!("{f:?}"),
        other => other.to_string(),
    }
}

fn flatten(prefix: &str, v: &toml::Value, out: &mut BTreeMap<String, String>) {
    match v {
        toml::Value::Table(t) => {
            for (k, v) in t {
                flatten(&format!("{prefix}.{k}"), v, out);
            }
        }
        other => {
            out.insert(prefix.to_string(), value_text(other));
        }
    }
}

/// `v` (a table of `prefix`) flattened into `out` as the form's fields.
pub(crate) fn add(
    out: &mut BTreeMap<String, String>,
    prefix: &str,
    v: std::result::Result<toml::Value, toml::ser::Error>,
) -> Result<()> {
    let v = v.map_err(|e| Error::invalid(prefix, e.to_string()))?;
    flatten(prefix, &v, out);
    Ok(())
}

/// The form's fields of the cell (`grid`, `strategy`, row `i`, column `j`) of the study `r`,
/// for the record of `seed` (`None`: the cell's first), and a label naming it. Refused when
/// the study file is no longer the one swept, or for a record that does not hold its
/// strategy's parameter (a `cells.parquet` written before the `horizon_s` column).
pub fn cell_fields(
    r: &StudyResults,
    grid: &str,
    strategy: &str,
    i: usize,
    j: usize,
    seed: Option<u64>,
) -> Result<(BTreeMap<String, String>, String)> {
    let text = r.study_text.as_deref().ok_or_else(|| {
        Error::invalid(
            "study",
            "the study file is not where the sweep read it, or has changed since: its device and numerics are unknown",
        )
    })?;
    let file = crate::output::parquet::metadata_value(&r.meta, "wecstudy.study_file")
        .unwrap_or("study.toml");
    let study = Study::parse(text, file)?;
    let recs = r.cell_records(grid, strategy, i, j);
    let rec = match seed {
        Some(s) => recs.iter().find(|c| c.seed == Some(s)),
        None => recs.first(),
    }
    .ok_or_else(|| {
        Error::invalid(
            "cell",
            format!("no record of `{strategy}` at ({i}, {j}) in grid `{grid}`"),
        )
    })?;
    let spec = study
        .strategies
        .iter()
        .find(|s| s.name == strategy)
        .ok_or_else(|| {
            Error::invalid(
                "strategy",
                format!("no strategy `{strategy}` in the study file"),
            )
        })?;

    let mut out = BTreeMap::new();
    add(&mut out, "device", toml::Value::try_from(&study.device))?;
    add(
        &mut out,
        "simulation",
        toml::Value::try_from(&study.simulation),
    )?;
    out.remove("simulation.keep_series");
    out.remove("simulation.seed");
    let sea = match rec.wave_kind {
        GridKind::Regular => SeaState::Regular {
            height: rec.hs_m,
            period: rec.te_s,
        },
        GridKind::Irregular => {
            if let Some(s) = rec.seed {
                out.insert("simulation.seed".into(), s.to_string());
            }
            SeaState::irregular(study.spectrum.clone(), rec.hs_m, rec.te_s)
        }
    };
    add(&mut out, "sea", toml::Value::try_from(&sea))?;

    let f = |v: Option<f64>, what: &str| {
        v.map(|x| format!("{x:?}")).ok_or_else(|| {
            Error::invalid(
                "cell",
                format!("the record of `{strategy}` holds no {what}"),
            )
        })
    };
    out.insert("control.kind".into(), spec.kind.name().to_string());
    match spec.kind {
        StrategyKind::None => {}
        StrategyKind::LinearDamping => {
            out.insert(
                "control.damping_n_s_per_m".into(),
                f(rec.damping_n_s_per_m, "damping")?,
            );
        }
        StrategyKind::LatchThreshold => {
            out.insert(
                "control.threshold_m".into(),
                f(rec.latch_threshold_m, "threshold")?,
            );
        }
        StrategyKind::LatchDuration | StrategyKind::DeclutchDuration => {
            out.insert(
                "control.duration_s".into(),
                f(rec.latch_duration_s, "duration")?,
            );
        }
        StrategyKind::LatchPredictive | StrategyKind::LatchOptimal => {
            // The cell's horizon (tuned or fixed) with the strategy's own settings, as the
            // `[control]` keys of the same name.
            let planned = spec
                .plan
                .strategy(spec.kind, None, None)
                .ok_or_else(|| Error::invalid("strategy", "not a planned kind"))?;
            add(&mut out, "control", toml::Value::try_from(planned))?;
            out.insert("control.horizon_s".into(), f(rec.horizon_s, "horizon")?);
        }
    }
    // A damping tuned with the switching: the cell's own (else the PTO's, already in device).
    if spec.joint_damping.is_some() && spec.kind != StrategyKind::LinearDamping {
        out.insert(
            "control.damping_n_s_per_m".into(),
            f(rec.damping_n_s_per_m, "damping")?,
        );
    }
    let seed_note = rec.seed.map(|s| format!(", seed {s}")).unwrap_or_default();
    let label = format!(
        "{} cell {strategy} {} {} {} {}{seed_note}",
        r.name,
        if rec.wave_kind == GridKind::Regular {
            "H"
        } else {
            "Hs"
        },
        rec.hs_m,
        if rec.wave_kind == GridKind::Regular {
            "T"
        } else {
            "Te"
        },
        rec.te_s
    );
    Ok((out, label))
}

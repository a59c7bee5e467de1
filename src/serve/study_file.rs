//! The run form's case as a study file: one cell — the form's sea state, its strategy with
//! the form's fixed parameter, its seed — that `wecstudy sweep` runs to the page's numbers
//! (the same device, numerics and record), so that a case made on the page becomes a study.
//!
//! ```
//! use std::collections::BTreeMap;
//! use wecstudy::serve::{runs::case_from_fields, study_file::study_file};
//! let mut f = BTreeMap::new();
//! for (k, v) in [("sea.kind", "regular"), ("sea.height", "1.5"), ("sea.period", "8"),
//!                ("control.kind", "latch_threshold")] {
//!     f.insert(k.to_string(), v.to_string());
//! }
//! let (case, sea) = case_from_fields("", "defaults", &f).unwrap();
//! let text = study_file(&case, &sea, "H 1.5 T 8").unwrap();
//! let study = wecstudy::study::Study::parse(&text, "case.toml").unwrap();
//! assert_eq!(study.name, "H_1_5_T_8");
//! ```

use toml::{Table, Value};

use crate::control::Strategy;
use crate::simulation::case::Case;
use crate::waves::{SeaState, SpectrumShape};
use crate::{Error, Result};

/// The study name made of a run's label: letters, digits, `_` and `-` (the rest become `_`),
/// at most 40 characters; `page_case` when nothing is left.
pub fn study_name(label: &str) -> String {
    let mut s: String = label
        .trim()
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .take(40)
        .collect();
    while s.contains("__") {
        s = s.replace("__", "_");
    }
    let s = s.trim_matches('_').to_string();
    if s.is_empty() { "page_case".into() } else { s }
}

fn table(v: std::result::Result<Value, toml::ser::Error>, what: &str) -> Result<Table> {
    match v {
        Ok(Value::Table(t)) => Ok(t),
        Ok(_) => Err(Error::invalid(what, "is not a table")),
        Err(e) => Err(Error::invalid(what, e.to_string())),
    }
}

/// The study file (TOML text) of one case: `[device]` and `[simulation]` as the case has them
/// (every key written out, the seed moved to `[waves] seeds`), one grid of one sea state and
/// one strategy with the case's fixed parameter (a planned kind's predictor, order, window,
/// planning steps and horizon, its default horizon written out). A strategy's own damping
/// while engaged becomes the ideal PTO's damping (a study's latching strategies use the
/// PTO's); a sea the study schema cannot state (a measured record, a spectrum other than
/// JONSWAP with its default σ or Pierson–Moskowitz) is refused, naming the field.
pub fn study_file(case: &Case, sea: &SeaState, label: &str) -> Result<String> {
    let name = study_name(label);
    let mut device = table(Value::try_from(&case.device), "device")?;
    let mut simulation = table(Value::try_from(&case.simulation), "simulation")?;
    simulation.remove("seed");
    simulation.remove("keep_series");

    let mut strategy = Table::new();
    strategy.insert("name".into(), Value::from(case.strategy.name()));
    strategy.insert("kind".into(), Value::from(case.strategy.name()));
    let mut engaged = None;
    match &case.strategy {
        Strategy::None => {}
        Strategy::LinearDamping { damping_n_s_per_m } => {
            strategy.insert("damping_n_s_per_m".into(), Value::from(*damping_n_s_per_m));
        }
        Strategy::LatchThreshold {
            threshold_m,
            rule,
            damping_n_s_per_m,
        } => {
            match threshold_m {
                Some(t) => strategy.insert("threshold_m".into(), Value::from(*t)),
                None => strategy.insert(
                    "rule".into(),
                    Value::try_from(rule).map_err(|e| Error::invalid("control.rule", e))?,
                ),
            };
            engaged = *damping_n_s_per_m;
        }
        Strategy::LatchDuration {
            duration_s,
            damping_n_s_per_m,
        }
        | Strategy::DeclutchDuration {
            duration_s,
            damping_n_s_per_m,
        } => {
            strategy.insert("duration_s".into(), Value::from(*duration_s));
            engaged = *damping_n_s_per_m;
        }
        Strategy::LatchPredictive {
            damping_n_s_per_m, ..
        }
        | Strategy::LatchOptimal {
            damping_n_s_per_m, ..
        } => {
            // The case's settings under the same keys; a study states its horizon, so an
            // unset one is written as the default the run resolves for this sea's period.
            let mut keys = table(Value::try_from(case.strategy), "control")?;
            keys.remove("kind");
            keys.remove("damping_n_s_per_m");
            if !keys.contains_key("horizon_s") {
                let t = match sea {
                    SeaState::Regular { period, .. } => *period,
                    SeaState::Irregular { te, .. } => *te,
                    SeaState::Measured(_) => f64::NAN, // refused with the sea below
                };
                let h = crate::control::plan_settings::resolve(&case.strategy, t).horizon_s;
                keys.insert("horizon_s".into(), Value::from(h));
            }
            strategy.extend(keys);
            engaged = *damping_n_s_per_m;
        }
    }
    if let Some(d) = engaged {
        match device.get_mut("pto").and_then(Value::as_table_mut) {
            Some(pto) if pto.get("kind").and_then(Value::as_str) == Some("ideal") => {
                pto.insert("damping_n_s_per_m".into(), Value::from(d));
            }
            _ => {
                return Err(Error::invalid(
                    "control.damping_n_s_per_m",
                    "a study's strategy uses the PTO's own damping while engaged, and only the ideal PTO has one: leave this empty",
                ));
            }
        }
    }

    let mut waves = Table::new();
    let mut grid = Table::new();
    grid.insert("name".into(), Value::from("case"));
    let one = |x: f64| Value::Array(vec![Value::from(x)]);
    match sea {
        SeaState::Regular { height, period } => {
            grid.insert("kind".into(), Value::from("regular"));
            grid.insert("height_m".into(), one(*height));
            grid.insert("period_s".into(), one(*period));
        }
        SeaState::Irregular {
            spectrum, hs, te, ..
        } => {
            let (shape, gamma) = match spectrum {
                SpectrumShape::Jonswap { gamma, .. } => ("jonswap", Some(*gamma)),
                _ => ("pierson_moskowitz", None),
            };
            let restated = SeaState::irregular(
                gamma.map_or(SpectrumShape::PiersonMoskowitz, SpectrumShape::jonswap),
                *hs,
                *te,
            );
            if &restated != sea {
                return Err(Error::invalid(
                    "sea.spectrum",
                    "a study file states JONSWAP by its γ (σ 0.07 / 0.09) or Pierson–Moskowitz: this sea is neither",
                ));
            }
            waves.insert("spectrum".into(), Value::from(shape));
            if let Some(g) = gamma {
                waves.insert("gamma".into(), Value::from(g));
            }
            grid.insert("kind".into(), Value::from("irregular"));
            grid.insert("hs_m".into(), one(*hs));
            grid.insert("te_s".into(), one(*te));
        }
        SeaState::Measured(_) => {
            return Err(Error::invalid(
                "sea.kind",
                "a measured record cannot be a study's sea state",
            ));
        }
    }
    let seed = i64::try_from(case.simulation.seed)
        .map_err(|_| Error::invalid("simulation.seed", "is too large for a study file"))?;
    waves.insert("seeds".into(), Value::Array(vec![Value::from(seed)]));

    let mut study = Table::new();
    study.insert("name".into(), Value::from(name.as_str()));
    study.insert(
        "description".into(),
        Value::from(format!(
            "{} from the web app's run form",
            label.trim().chars().take(200).collect::<String>()
        )),
    );
    study.insert("output_dir".into(), Value::from("results"));
    study.insert("objective".into(), Value::from("mechanical"));
    study.insert("characteristic_width_m".into(), Value::from(8.0));

    let mut doc = Table::new();
    doc.insert("study".into(), Value::Table(study));
    doc.insert("device".into(), Value::Table(device));
    doc.insert("simulation".into(), Value::Table(simulation));
    doc.insert("waves".into(), Value::Table(waves));
    doc.insert("grid".into(), Value::Array(vec![Value::Table(grid)]));
    doc.insert(
        "strategy".into(),
        Value::Array(vec![Value::Table(strategy)]),
    );
    let body = toml::to_string(&doc).map_err(|e| Error::invalid("study file", e.to_string()))?;
    Ok(format!(
        "# A study of one cell: the case of wecstudy serve's run form ({}).\n\
         # `wecstudy sweep {name}.toml` runs it and writes results/{name}/ (cells.parquet, the\n\
         # power matrix): the same numbers as the page's run. Widen the grid ([[grid]] hs_m, te_s or\n\
         # height_m, period_s) or add strategies to make it a study (docs/study-file.md).\n\
         # characteristic_width_m = 8.0 is the built-in buoy's diameter: set your device's.\n\n{body}",
        label.trim().chars().take(200).collect::<String>()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::serve::runs::case_from_fields;
    use std::collections::BTreeMap;

    fn fields(pairs: &[(&str, &str)]) -> BTreeMap<String, String> {
        pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect()
    }

    #[test]
    fn the_study_file_of_a_case_reads_back_as_that_case() {
        let f = fields(&[
            ("device.mass_kg", "30000"),
            ("device.pto.kind", "ideal"),
            ("sea.kind", "irregular"),
            ("sea.hs", "2"),
            ("sea.te", "7"),
            ("sea.spectrum.shape", "jonswap"),
            ("sea.spectrum.gamma", "2"),
            ("simulation.seed", "7"),
            ("simulation.rtol", "1e-6"),
            ("control.kind", "latch_duration"),
            ("control.duration_s", "1.5"),
            ("control.damping_n_s_per_m", "3e5"),
        ]);
        let (case, sea) = case_from_fields("", "form", &f).unwrap();
        let text = study_file(&case, &sea, "my case").unwrap();
        let study = crate::study::Study::parse(&text, "case.toml").unwrap();
        assert_eq!(study.name, "my_case");
        // The file's device is the case's with the strategy's damping as the PTO's.
        let doc: toml::Table = toml::from_str(&text).unwrap();
        assert_eq!(
            doc["device"]["pto"]["damping_n_s_per_m"].as_float(),
            Some(3e5)
        );
        assert_eq!(doc["device"]["mass_kg"].as_float(), Some(30000.0));
        assert_eq!(doc["simulation"]["rtol"].as_float(), Some(1e-6));
        assert_eq!(doc["waves"]["seeds"][0].as_integer(), Some(7));
        assert_eq!(doc["waves"]["gamma"].as_float(), Some(2.0));
        assert_eq!(doc["grid"][0]["te_s"][0].as_float(), Some(7.0));
        assert_eq!(doc["strategy"][0]["duration_s"].as_float(), Some(1.5));
    }

    #[test]
    fn a_thesis_pto_with_a_strategy_damping_is_refused_at_the_field() {
        let f = fields(&[
            ("device.pto.kind", "thesis"),
            ("sea.kind", "regular"),
            ("sea.height", "1"),
            ("sea.period", "8"),
            ("control.kind", "latch_threshold"),
        ]);
        let (mut case, sea) = case_from_fields("", "form", &f).unwrap();
        case.strategy = Strategy::LatchThreshold {
            threshold_m: None,
            rule: Default::default(),
            damping_n_s_per_m: Some(1e5),
        };
        let e = study_file(&case, &sea, "x").unwrap_err();
        assert!(
            matches!(&e, Error::Invalid { field, .. } if field == "control.damping_n_s_per_m"),
            "{e}"
        );
    }

    #[test]
    fn a_label_becomes_a_study_name() {
        assert_eq!(study_name("H 1.5, T 8 (latching)"), "H_1_5_T_8_latching");
        assert_eq!(study_name("  ///  "), "page_case");
    }
}

//! "Load study file" on the run form: a study file (or a `simulate` case file) read into the
//! form's fields — its device and numerics, and of a study its first grid's first sea state,
//! its first seed and its first strategy with that strategy's fixed value — so that a file
//! saved from the page ([`super::study_file`]) loads back as the case it was made of.
//!
//! Nothing on disk is touched: a file's `device.hydro` and hull mesh are kept as the text
//! says (a run checks them as every run of the page does), and its other values are checked
//! here as `wecstudy sweep` and `simulate` check them, errors naming the file and line.
//!
//! ```
//! use wecstudy::serve::load_study::file_fields;
//! let text = "[device]\nmass_kg = 30000.0\ndofs = [\"heave\"]\n\
//!             [sea]\nkind = \"regular\"\nheight = 1.5\nperiod = 8.0\n";
//! let loaded = file_fields(text, "case.toml").unwrap();
//! assert_eq!(loaded.fields["device.mass_kg"], "30000.0");
//! assert_eq!(loaded.fields["device.dofs"], "[\"heave\"]");
//! assert_eq!(loaded.fields["sea.height"], "1.5");
//! ```

use std::collections::BTreeMap;

use crate::control::StrategyKind;
use crate::serve::cell_case::add;
use crate::simulation::case::Case;
use crate::study::{ParamSpec, Study};
use crate::waves::SeaState;
use crate::{Error, Result};

/// A file read into the form.
#[derive(Debug, Clone, PartialEq)]
pub struct Loaded {
    /// The form's fields (dotted study-file paths), every setting of the case.
    pub fields: BTreeMap<String, String>,
    /// What the form did not take from the file (other grids, strategies, seeds; a tuned
    /// parameter), one sentence each.
    pub notes: Vec<String>,
}

/// The `hydro` a study is parsed with here: the built-in data (the file's own source is put
/// back in the fields, unread), so that loading reads nothing but the text it was given.
const UNREAD_HYDRO: &str = "builtin";

/// The form's fields of the study file or case file `text` (named `name` in errors).
pub fn file_fields(text: &str, name: &str) -> Result<Loaded> {
    let doc: toml::Table = toml::from_str(text)
        .map_err(|e| Error::file(name, format!("not a TOML file: {}", e.message().trim())))?;
    let device = doc.get("device").and_then(|d| d.as_table());
    let hydro = device
        .and_then(|d| d.get("hydro"))
        .and_then(|h| h.as_str())
        .map(str::to_string);
    let mesh = device
        .and_then(|d| d.get("hull"))
        .and_then(|h| h.get("mesh"))
        .and_then(|m| m.as_str())
        .map(str::to_string);
    // The file's own lines in its errors, unless its data or mesh had to be set aside.
    let parse_text = if hydro.as_deref().is_some_and(|h| h != UNREAD_HYDRO) || mesh.is_some() {
        let mut d = doc.clone();
        if let Some(toml::Value::Table(dev)) = d.get_mut("device") {
            dev.insert("hydro".into(), toml::Value::from(UNREAD_HYDRO));
            if let Some(toml::Value::Table(hull)) = dev.get_mut("hull") {
                hull.remove("mesh");
            }
        }
        toml::to_string(&d).map_err(|e| Error::file(name, e.to_string()))?
    } else {
        text.to_string()
    };
    let mut loaded = if doc.contains_key("study") {
        study_fields(&Study::parse(&parse_text, name)?)?
    } else {
        case_fields(&Case::from_text(&parse_text, name, &[])?)?
    };
    if let Some(h) = hydro {
        loaded.fields.insert("device.hydro".into(), h);
    }
    if let Some(m) = mesh {
        loaded.fields.insert("device.hull.mesh".into(), m);
    }
    Ok(loaded)
}

fn numerics(
    device: &crate::simulation::DeviceConfig,
    simulation: &crate::simulation::SimulationConfig,
) -> Result<BTreeMap<String, String>> {
    let mut out = BTreeMap::new();
    add(&mut out, "device", toml::Value::try_from(device))?;
    add(&mut out, "simulation", toml::Value::try_from(simulation))?;
    out.remove("simulation.keep_series");
    Ok(out)
}

fn case_fields(case: &Case) -> Result<Loaded> {
    let mut fields = numerics(&case.device, &case.simulation)?;
    add(&mut fields, "control", toml::Value::try_from(case.strategy))?;
    if let Some(sea) = &case.sea {
        add(&mut fields, "sea", toml::Value::try_from(sea))?;
    }
    Ok(Loaded {
        fields,
        notes: Vec::new(),
    })
}

fn study_fields(study: &Study) -> Result<Loaded> {
    let mut fields = numerics(&study.device, &study.simulation)?;
    fields.remove("simulation.seed");
    let mut notes = Vec::new();
    let grid = study
        .grids
        .first()
        .ok_or_else(|| Error::invalid("grid", "the study has no grid"))?;
    let (h, t) = match (grid.heights.first(), grid.periods.first()) {
        (Some(h), Some(t)) => (*h, *t),
        _ => return Err(Error::invalid("grid", "the first grid has no sea state")),
    };
    let cells = grid.heights.len() * grid.periods.len();
    if study.grids.len() > 1 || cells > 1 {
        notes.push(format!(
            "the study has {} grid(s); the form holds the first sea state of `{}` ({cells} sea states)",
            study.grids.len(),
            grid.name
        ));
    }
    let sea = match grid.kind {
        crate::study::schema::GridKind::Regular => SeaState::Regular {
            height: h,
            period: t,
        },
        crate::study::schema::GridKind::Irregular => {
            if let Some(s) = study.seeds.first() {
                fields.insert("simulation.seed".into(), s.to_string());
            }
            if study.seeds.len() > 1 {
                notes.push(format!(
                    "the study has {} seeds; the form holds the first",
                    study.seeds.len()
                ));
            }
            SeaState::irregular(study.spectrum.clone(), h, t)
        }
    };
    add(&mut fields, "sea", toml::Value::try_from(&sea))?;

    let spec = study
        .strategies
        .first()
        .ok_or_else(|| Error::invalid("strategy", "the study has no strategy"))?;
    if study.strategies.len() > 1 {
        notes.push(format!(
            "the study has {} strategies; the form holds the first, `{}`",
            study.strategies.len(),
            spec.name
        ));
    }
    fields.insert("control.kind".into(), spec.kind.name().to_string());
    // A planned kind's own settings (predictor, order, window, planning steps).
    if let Some(planned) = spec.plan.strategy(spec.kind, None, None) {
        add(&mut fields, "control", toml::Value::try_from(planned))?;
    }
    let key = match spec.kind {
        StrategyKind::None => None,
        StrategyKind::LinearDamping => Some("control.damping_n_s_per_m"),
        StrategyKind::LatchThreshold => Some("control.threshold_m"),
        StrategyKind::LatchDuration | StrategyKind::DeclutchDuration => Some("control.duration_s"),
        StrategyKind::LatchPredictive | StrategyKind::LatchOptimal => Some("control.horizon_s"),
    };
    match (&spec.param, key) {
        (ParamSpec::Fixed(v), Some(k)) => {
            fields.insert(k.into(), format!("{v:?}"));
        }
        (ParamSpec::Rule(r), _) => {
            if let Ok(toml::Value::String(r)) = toml::Value::try_from(r) {
                fields.insert("control.rule".into(), r);
            }
        }
        (ParamSpec::Tuned { .. }, Some(k)) => notes.push(format!(
            "`{}` tunes `{k}` in each cell: the form leaves it to its default; open a swept cell as a case for its tuned value",
            spec.name
        )),
        _ => {}
    }
    if spec.joint_damping.is_some() && spec.kind != StrategyKind::LinearDamping {
        notes.push(format!(
            "`{}` tunes its damping with its switching: the form takes the PTO's",
            spec.name
        ));
    }
    Ok(Loaded { fields, notes })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::serve::runs::case_from_fields;
    use crate::serve::study_file::study_file;

    #[test]
    fn a_saved_study_file_loads_back_as_the_case_it_was_made_of() {
        let f: BTreeMap<String, String> = [
            ("device.pto.kind", "thesis"),
            ("device.dofs", "[\"surge\", \"heave\"]"),
            (
                "device.hull.profile",
                "[[-6.0, 0.0], [-6.0, 4.0], [3.0, 4.0], [3.0, 0.0]]",
            ),
            ("device.radiation.check_band_rad_s", "[0.5, 1.5]"),
            ("device.pto.free_decay_s", "none"),
            ("sea.kind", "irregular"),
            ("sea.hs", "2"),
            ("sea.te", "7"),
            ("sea.spectrum.shape", "jonswap"),
            ("simulation.seed", "3"),
            ("control.kind", "latch_duration"),
            ("control.duration_s", "1.5"),
        ]
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
        let (case, sea) = case_from_fields("", "form", &f).unwrap();
        let text = study_file(&case, &sea, "round trip").unwrap();
        let loaded = file_fields(&text, "round_trip.toml").unwrap();
        assert!(loaded.notes.is_empty(), "{:?}", loaded.notes);
        let (back, back_sea) = case_from_fields("", "form", &loaded.fields).unwrap();
        assert_eq!(back.device, case.device);
        assert_eq!(back.simulation, case.simulation);
        assert_eq!(back.strategy, case.strategy);
        assert_eq!(back_sea, sea);
        assert_eq!(loaded.fields["device.pto.free_decay_s"], "none");
    }

    #[test]
    fn a_bad_file_is_refused_naming_its_line_and_nothing_on_disk_is_read() {
        let e = file_fields("[device]\nmass_kg = -1.0\n", "bad.toml").unwrap_err();
        assert!(e.to_string().contains("mass_kg"), "{e}");
        let e = file_fields("[study]\nname = \"x\"\nwat = 1\n", "bad.toml").unwrap_err();
        assert!(e.to_string().contains("bad.toml:3"), "{e}");
        // A data file elsewhere is not opened: its name is handed to the form as written.
        let l = file_fields("[device]\nhydro = \"/etc/shadow\"\n", "c.toml").unwrap();
        assert_eq!(l.fields["device.hydro"], "/etc/shadow");
    }
}

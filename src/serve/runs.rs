//! Single runs for the web app: the run form's fields → a [`Case`] (the same reading and
//! validation as `wecstudy simulate` and study files) → a run on a worker thread, off the
//! request threads, through a bounded queue.
//!
//! ```
//! use std::collections::BTreeMap;
//! use wecstudy::serve::runs::case_from_fields;
//! let mut f = BTreeMap::new();
//! f.insert("sea.kind".to_string(), "regular".to_string());
//! f.insert("sea.height".to_string(), "-1".to_string());
//! f.insert("sea.period".to_string(), "8".to_string());
//! let (case, sea) = case_from_fields("", "defaults", &f).unwrap();
//! let err = wecstudy::serve::runs::field_error(&sea.validate().unwrap_err(), &f);
//! assert_eq!(err.0.as_deref(), Some("sea.height"));
//! # let _ = case;
//! ```

use std::collections::BTreeMap;

use serde_json::{Value, json};

use crate::simulation::Response;
use crate::simulation::case::{Case, Setting};
use crate::waves::SeaState;
use crate::{Error, Result};

/// The series a page plots (when the run has them).
pub const PLOTTED: [&str; 12] = [
    "t",
    "eta",
    "q_heave",
    "v_heave",
    "f_pto_heave",
    "p_pto",
    "latched",
    "v_osc",
    "flywheel_up_rad_s",
    "flywheel_down_rad_s",
    "wire_tension",
    "p_elec",
];

/// Reads the case of the run form: the study file's text (`file` names it) with the form's
/// fields (dotted study-file paths, e.g. `device.mass_kg`) set on top. A field `X.kind`
/// that changes the kind of table `X` from the file's starts `X` afresh (its other keys
/// belong to the old kind); a field sent empty is not set (taken out of the file's case:
/// the page sends its optional fields left empty so). Returns the case and its sea.
pub fn case_from_fields(
    text: &str,
    file: &str,
    fields: &BTreeMap<String, String>,
) -> Result<(Case, SeaState)> {
    let mut doc: toml::Table = toml::from_str(text).unwrap_or_default();
    let cleared: Vec<&str> = fields
        .iter()
        .filter(|(_, v)| v.trim().is_empty())
        .map(|(k, _)| k.as_str())
        .collect();
    let unset: Vec<bool> = cleared.iter().map(|k| remove_path(&mut doc, k)).collect();
    let rewritten;
    let text = if unset.contains(&true) {
        rewritten = toml::to_string(&doc).map_err(|e| Error::invalid(file, e.to_string()))?;
        rewritten.as_str()
    } else {
        text
    };
    let mut settings = Vec::new();
    for (key, value) in fields {
        // (A spectrum's `shape` tags its table as `kind` does: its σ, γ belong to JONSWAP.)
        if let Some(prefix) = key.strip_suffix(".kind").or(key.strip_suffix(".shape")) {
            let mut t = &doc;
            let mut old = None;
            let parts: Vec<&str> = prefix.split('.').collect();
            for (n, p) in parts.iter().enumerate() {
                match t.get(*p) {
                    Some(toml::Value::Table(next)) if n + 1 < parts.len() => t = next,
                    Some(toml::Value::Table(last)) => {
                        let tag = if key.ends_with(".shape") {
                            "shape"
                        } else {
                            "kind"
                        };
                        old = last.get(tag).and_then(|k| k.as_str())
                    }
                    _ => break,
                }
            }
            if old != Some(value.as_str()) {
                settings.push(Setting {
                    path: prefix.to_string(),
                    value: toml::Value::Table(toml::Table::new()),
                });
            }
        }
    }
    for (key, value) in fields {
        let v = value.trim();
        if v.is_empty() {
            continue;
        }
        if !key.contains('.') {
            return Err(Error::invalid(key, "not a study-file path"));
        }
        settings.push(Setting::new(key, v));
    }
    // Sorted so that a table is started afresh before its keys are set.
    settings.sort_by_key(|s| !s.value.is_table());
    let case = Case::from_text(text, file, &settings)?;
    let sea = case
        .sea
        .clone()
        .ok_or_else(|| Error::invalid("sea.kind", "no sea state: choose regular or irregular"))?;
    Ok((case, sea))
}

/// Takes the dotted `path` out of `doc`; whether it was there.
fn remove_path(doc: &mut toml::Table, path: &str) -> bool {
    match path.split_once('.') {
        None => doc.remove(path).is_some(),
        Some((head, rest)) => match doc.get_mut(head) {
            Some(toml::Value::Table(t)) => remove_path(t, rest),
            _ => false,
        },
    }
}

/// The form field an error is about, and its message: `invalid \`height\`` is the field
/// `sea.height` when the form has it; a type error on a string value (`invalid type:
/// string "heavy", expected f64`) is the field holding that string.
pub fn field_error(e: &Error, fields: &BTreeMap<String, String>) -> (Option<String>, String) {
    match e {
        Error::File { message, .. } if message.contains("invalid type: string") => {
            let f = fields
                .iter()
                .find(|(_, v)| message.contains(&format!("string \"{}\"", v.trim())))
                .map(|(k, _)| k.clone());
            let m = message
                .split_once("): ")
                .map_or(message.as_str(), |(_, m)| m)
                .to_string();
            (f, m)
        }
        Error::Invalid { field, message } => {
            // A list's item (`device.dofs[1]`) is its list's field.
            let field = match field.split_once('[') {
                Some((list, _)) if fields.contains_key(list) => list,
                _ => field.as_str(),
            };
            let f = if fields.contains_key(field) {
                Some(field.to_string())
            } else {
                let suffix = format!(".{field}");
                fields
                    .keys()
                    .filter(|k| k.ends_with(&suffix))
                    .min_by_key(|k| !k.starts_with("sea."))
                    .cloned()
            };
            (f, message.clone())
        }
        other => (None, other.to_string()),
    }
}

/// The limits of one run from the page: its record, its samples, its wall time.
pub mod limits {
    /// Longest record a page may ask for, s (5.6 h of sea; an irregular sea of this length takes
    /// 150 MB in its worker).
    pub const MAX_DURATION_S: f64 = 20_000.0;
    /// Most output samples per series a run may keep (duration / output step).
    pub const MAX_POINTS: f64 = 200_000.0;
    /// Longest a run may take before it is stopped, s.
    pub const MAX_WALL_S: u64 = 600;
    /// Samples per series sent to the page (the rest are in the downloads).
    pub const SENT_POINTS: usize = 4_000;
    /// Latched intervals sent to the page (closer ones are merged for shading).
    pub const SENT_INTERVALS: usize = 2_000;
}

/// Refuses a case whose record or samples are beyond what the page runs ([`limits`]),
/// naming the field.
pub fn check_limits(case: &Case) -> Result<()> {
    use limits::*;
    let s = &case.simulation;
    if s.duration_s.is_nan() || s.duration_s > MAX_DURATION_S {
        return Err(Error::invalid(
            "simulation.duration_s",
            format!(
                "{} s is longer than the page runs ({MAX_DURATION_S} s): use `wecstudy simulate` for longer records",
                s.duration_s
            ),
        ));
    }
    if s.output_dt_s.is_nan() || s.output_dt_s <= 0.0 {
        return Err(Error::invalid(
            "simulation.output_dt_s",
            "the page needs a positive output step".to_string(),
        ));
    }
    let points = s.duration_s / s.output_dt_s;
    if points > MAX_POINTS {
        return Err(Error::invalid(
            "simulation.output_dt_s",
            format!(
                "{} s every {} s is {points:.3e} samples per series; the page keeps at most {MAX_POINTS:.0}: use an output step of at least {:.3} s",
                s.duration_s,
                s.output_dt_s,
                s.duration_s / MAX_POINTS
            ),
        ));
    }
    Ok(())
}

/// What the command line would warn about after this run (`wecstudy simulate` prints the
/// same facts): the model's own warnings (a deep-water anchor), an energy balance that does
/// not close, time fully submerged or out of the water, a slack wire.
pub fn warnings(model_warnings: &[String], rtol: f64, r: &Response) -> Vec<String> {
    use crate::simulation::response::{ENERGY_RESIDUAL_LIMIT, energy_balance_closes};
    let s = &r.summary;
    let mut out: Vec<String> = model_warnings.to_vec();
    if !energy_balance_closes(s.energy_residual) {
        out.push(format!(
            "the energy balance closes only to {:.1e} (> {ENERGY_RESIDUAL_LIMIT:.0e}): this is the integration error; tighten simulation.rtol (now {rtol:e})",
            s.energy_residual
        ));
    }
    // With nonlinear hydrostatics the buoy submerged or out of the water is in the model
    // (`simulate` reports it as its "wetting" line, not as a warning): the summary shows it.
    let linear = s.hydrostatics != "nonlinear";
    if linear && s.submerged_time_s > 0.0 {
        out.push(format!(
            "the buoy is fully submerged for {:.2} s of the window: the model (linear hydrostatics of the floating buoy) does not hold there; the power is not to be trusted",
            s.submerged_time_s
        ));
    }
    if linear && s.emerged_time_s > 0.0 {
        out.push(format!(
            "the buoy is out of the water for {:.2} s of the window: the model does not hold there; the power is not to be trusted",
            s.emerged_time_s
        ));
    }
    // `simulate` prints "NOT settled" on its settling line: a run that did not settle is
    // flagged here, its mean power a transient's.
    if s.settled == Some(false) {
        out.push(format!(
            "the run did NOT settle (its window's halves or its stored energy apart by more than {:.0} %): the mean power is a transient's; run longer or check the drivetrain's limits",
            100.0 * crate::simulation::run::SETTLE_TOLERANCE
        ));
    }
    if let Some(slack) = s.slack_fraction.filter(|&f| f > 0.0) {
        out.push(format!(
            "the wire goes slack {:.1} % of the window ({} retightening impacts; least taut tension {:.1} kN)",
            100.0 * slack,
            s.retightenings.unwrap_or(0),
            s.min_taut_tension_n.unwrap_or(f64::NAN) / 1e3
        ));
    }
    out
}

/// The page's JSON of a finished run: summary, warnings, the settings as the run read them
/// (dotted study-file paths, [`case_settings`]), the plotted series (decimated to
/// [`limits::SENT_POINTS`] samples each, the envelope kept) and the latched intervals.
pub fn run_json(
    id: u64,
    label: &str,
    response: &Response,
    warnings: &[String],
    settings: &BTreeMap<String, Value>,
) -> Value {
    let sr = response.series.as_ref();
    let cols: Vec<(&str, &[f64])> = sr
        .into_iter()
        .flat_map(|sr| sr.columns.iter())
        .filter(|(n, _)| PLOTTED.contains(&n.as_str()))
        .map(|(n, v)| (n.as_str(), v.as_slice()))
        .collect();
    let samples = cols.first().map_or(0, |(_, v)| v.len());
    let sent = crate::serve::decimate::envelope(&cols, limits::SENT_POINTS);
    let series: serde_json::Map<String, Value> = sent
        .into_iter()
        .map(|(n, v)| (n.to_string(), json!(v)))
        .collect();
    let s = &response.summary;
    let intervals: Vec<(f64, f64)> = response
        .latches
        .iter()
        .map(|l| (l.start, l.end.unwrap_or(s.window_end_s)))
        .collect();
    let latches: Vec<Value> =
        crate::serve::decimate::merge_intervals(&intervals, limits::SENT_INTERVALS)
            .into_iter()
            .map(|(a, b)| json!([a, b]))
            .collect();
    let e = &s.energy;
    // As `simulate` divides it: over the averaging window.
    let window = (s.window_end_s - s.window_start_s).max(f64::MIN_POSITIVE);
    let mut v = json!({
        "ok": true,
        "id": id,
        "label": label,
        "warnings": warnings,
        "settings": settings,
        "samples": samples,
        "summary": {
            "mean_power_mech_w": s.mean_power_mech_w,
            "mean_power_elec_w": s.mean_power_elec_w,
            "heave_amplitude_m": s.heave_amplitude_m,
            "heave_std_m": s.heave_std_m,
            "max_stroke_m": s.max_stroke_m,
            "peak_velocity_m_per_s": s.peak_velocity_m_per_s,
            "latched_fraction": s.latched_fraction,
            "latches": s.latches,
            "slack_fraction": s.slack_fraction,
            "retightenings": s.retightenings,
            "max_wire_tension_n": s.max_wire_tension_n,
            "min_taut_tension_n": s.min_taut_tension_n,
            "freewheel_share": s.freewheel_share,
            "submerged_time_s": s.submerged_time_s,
            "emerged_time_s": s.emerged_time_s,
            "reentry_speed_m_per_s": s.reentry_speed_m_per_s,
            "hydrostatics": s.hydrostatics,
            "threshold_m": s.threshold_m,
            "latch_duration_s": s.latch_duration_s,
            "pto_damping_n_s_per_m": s.pto_damping_n_s_per_m,
            "natural_period_s": s.natural_period_s,
            "window_start_s": s.window_start_s,
            "window_end_s": s.window_end_s,
            "energy_excitation_j": e.excitation,
            "energy_stored_change_j": e.stored_change,
            "energy_radiation_j": e.radiation,
            "energy_drag_j": e.drag,
            "energy_pto_j": e.pto,
            "energy_residual": s.energy_residual,
            "status": s.status_detail,
            "steps": s.steps,
            "events": s.events,
            "wall_time_s": s.wall_time_s,
        },
        "series": series,
        "latched_intervals": latches,
    });
    // Issue 30's fields (the thesis PTO's speed limit and the settling), as `simulate` prints.
    for (k, x) in [
        ("curtailed_energy_j", json!(s.curtailed_energy_j)),
        (
            "curtailed_power_w",
            json!(s.curtailed_energy_j.map(|c| c / window)),
        ),
        ("time_at_speed_limit_s", json!(s.time_at_speed_limit_s)),
        ("settled", json!(s.settled)),
        ("power_halves_w", json!(s.power_halves_w)),
        ("absorbed_halves_w", json!(s.absorbed_halves_w)),
        ("stored_drift", json!(s.stored_drift)),
    ] {
        v["summary"][k] = x;
    }
    v
}

/// Why a run did not give a result.
#[derive(Debug, Clone, PartialEq)]
pub enum RunError {
    /// A form value is wrong (`field` when it is one field's).
    Invalid {
        /// The form field (a dotted study-file path).
        field: Option<String>,
        /// What is wrong.
        message: String,
    },
    /// The run failed (the model or the integration).
    Failed(String),
    /// The queue is full.
    Busy,
}

/// The hydrodynamic data a page's run may read: `builtin`, or a file or NEMOH folder inside
/// one of the `served` folders (a path is resolved against the study file's folder first).
pub fn check_hydro(hydro: &str, file: &str, served: &[std::path::PathBuf]) -> Result<String> {
    let resolved = crate::study::resolve_hydro_source(hydro, file)
        .map_err(|e| Error::invalid("device.hydro", e))?;
    if resolved == "builtin" || resolved.starts_with("builtin:") {
        return Ok(resolved);
    }
    let p = std::path::Path::new(&resolved).canonicalize().ok();
    let ok = p.as_ref().is_some_and(|p| {
        served
            .iter()
            .filter_map(|d| d.canonicalize().ok())
            .any(|d| p.starts_with(d))
    });
    if ok {
        Ok(resolved)
    } else {
        Err(Error::invalid(
            "device.hydro",
            format!(
                "`{hydro}` is not a file inside the served folders (the studies and results folders)"
            ),
        ))
    }
}

/// A hull mesh a page's run may read: a file inside one of the `served` folders (resolved
/// against the study file's folder first), as [`check_hydro`].
fn check_mesh(mesh: &str, file: &str, served: &[std::path::PathBuf]) -> Result<String> {
    let resolved = crate::simulation::hull::resolve_mesh_path(mesh, file)
        .map_err(|e| Error::invalid("device.hull.mesh", e))?;
    let p = std::path::Path::new(&resolved).canonicalize().ok();
    let inside = p.as_ref().is_some_and(|p| {
        served
            .iter()
            .filter_map(|d| d.canonicalize().ok())
            .any(|d| p.starts_with(d))
    });
    if inside {
        Ok(resolved)
    } else {
        Err(Error::invalid(
            "device.hull.mesh",
            format!(
                "`{mesh}` is not a file inside the served folders (the studies and results folders)"
            ),
        ))
    }
}

/// The case of a form, checked as the page runs it: read ([`case_from_fields`]), its sea
/// valid, within [`limits`], its hydrodynamic data inside the `served` folders.
pub fn checked_case(
    text: &str,
    file: &str,
    fields: &BTreeMap<String, String>,
    served: &[std::path::PathBuf],
) -> std::result::Result<(Case, SeaState), RunError> {
    let invalid = |e: Error| {
        let (field, message) = field_error(&e, fields);
        RunError::Invalid { field, message }
    };
    let (mut case, sea) = case_from_fields(text, file, fields).map_err(invalid)?;
    sea.validate().map_err(invalid)?;
    case.simulation.validate().map_err(invalid)?;
    check_limits(&case).map_err(invalid)?;
    case.device.hydro = check_hydro(&case.device.hydro, file, served).map_err(invalid)?;
    if let Some(m) = &case.device.hull.mesh {
        case.device.hull.mesh = Some(check_mesh(m, file, served).map_err(invalid)?);
    }
    Ok((case, sea))
}

/// One run of the form's case, as `wecstudy simulate` runs it: the result and its warnings.
pub fn run_case(
    case: &Case,
    sea: &SeaState,
    fields: &BTreeMap<String, String>,
) -> std::result::Result<(Response, Vec<String>), RunError> {
    let (model, resp) = case.run(sea).map_err(|e| match e {
        e @ Error::Invalid { .. } => {
            let (field, message) = field_error(&e, fields);
            RunError::Invalid { field, message }
        }
        e => RunError::Failed(e.to_string()),
    })?;
    if !resp.outcome.status.is_success() {
        return Err(RunError::Failed(format!(
            "the integration did not finish: {}",
            resp.outcome.status
        )));
    }
    let w = warnings(&model.warnings(), case.simulation.rtol, &resp);
    Ok((resp, w))
}

/// A case's settings as dotted study-file paths (`device.mass_kg`, `simulation.rtol`,
/// `sea.hs`, `control.kind`, …): what a run of it reads, whatever the form sent.
pub fn case_settings(case: &Case, sea: &SeaState) -> BTreeMap<String, Value> {
    let mut out = BTreeMap::new();
    let mut add = |name: &str, v: std::result::Result<toml::Value, toml::ser::Error>| {
        if let Ok(v) = v {
            flatten(name, &v, &mut out);
        }
    };
    add("device", toml::Value::try_from(&case.device));
    add("simulation", toml::Value::try_from(&case.simulation));
    add("control", toml::Value::try_from(case.strategy));
    add("sea", toml::Value::try_from(sea));
    out
}

/// The settings a run reports to its page: those of `fields` (what the form sent) and the
/// few that say what kind of run it was, each as the run read it ([`case_settings`]; null
/// for a field the case does not have, such as a kind's key after its kind changed).
pub fn reported_settings(
    case: &Case,
    sea: &SeaState,
    fields: &BTreeMap<String, String>,
) -> BTreeMap<String, Value> {
    const ALWAYS: [&str; 8] = [
        "device.hydrostatics",
        "device.pto.kind",
        "sea.kind",
        "control.kind",
        "simulation.duration_s",
        "simulation.rtol",
        "simulation.atol",
        "simulation.max_step_s",
    ];
    let all = case_settings(case, sea);
    ALWAYS
        .iter()
        .map(|k| k.to_string())
        .chain(fields.keys().cloned())
        .map(|k| {
            let v = all.get(&k).cloned().unwrap_or(Value::Null);
            (k, v)
        })
        // (An optional field left empty and not set is not a row: the form says what it is.)
        .filter(|(k, v)| {
            !(v.is_null()
                && (k == "simulation.max_step_s"
                    || fields.get(k).is_some_and(|f| f.trim().is_empty())))
        })
        .collect()
}

/// The form's initial values: the case of the study file (or the defaults) as dotted paths.
pub fn form_defaults(text: &str, file: &str) -> Result<BTreeMap<String, Value>> {
    let case = Case::from_text(text, file, &[])?;
    let sea = case.sea.clone().unwrap_or(SeaState::Regular {
        height: 2.0,
        period: 8.0,
    });
    let mut out = case_settings(&case, &sea);
    // The fields of the kinds the case does not have show their defaults too (a switch to
    // the thesis PTO or to an irregular sea starts from them, not from blanks).
    let mut other = BTreeMap::new();
    let mut add_other = |name: &str, v: std::result::Result<toml::Value, toml::ser::Error>| {
        if let Ok(v) = v {
            flatten(name, &v, &mut other);
        }
    };
    add_other(
        "device.pto",
        // (`kind` too, which the case's own `device.pto.kind` keeps out.)
        toml::Value::try_from(crate::simulation::config::PtoConfig::Thesis(
            Default::default(),
        )),
    );
    add_other(
        "device.pto",
        toml::Value::try_from(crate::simulation::config::IdealPtoConfig::default()),
    );
    add_other(
        "sea",
        toml::Value::try_from(SeaState::irregular(
            crate::waves::SpectrumShape::jonswap(3.3),
            2.0,
            8.0,
        )),
    );
    add_other(
        "sea",
        toml::Value::try_from(SeaState::Regular {
            height: 2.0,
            period: 8.0,
        }),
    );
    for (k, v) in other {
        if k != "sea.kind" {
            out.entry(k).or_insert(v);
        }
    }
    Ok(out)
}

fn flatten(prefix: &str, v: &toml::Value, out: &mut BTreeMap<String, Value>) {
    match v {
        toml::Value::Table(t) => {
            for (k, v) in t {
                flatten(&format!("{prefix}.{k}"), v, out);
            }
        }
        toml::Value::String(s) => {
            out.insert(prefix.into(), json!(s));
        }
        toml::Value::Integer(i) => {
            out.insert(prefix.into(), json!(i));
        }
        toml::Value::Float(f) => {
            out.insert(prefix.into(), json!(f));
        }
        toml::Value::Boolean(b) => {
            out.insert(prefix.into(), json!(b));
        }
        // A list (the DOFs, a hull profile, a band) as the study file writes it.
        a @ toml::Value::Array(_) => {
            out.insert(prefix.into(), json!(a.to_string()));
        }
        toml::Value::Datetime(_) => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fields(pairs: &[(&str, &str)]) -> BTreeMap<String, String> {
        pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect()
    }

    #[test]
    fn a_form_case_equals_the_study_file_case_it_spells_out() {
        let file =
            "[device]\nmass_kg = 30000.0\n[sea]\nkind = \"regular\"\nheight = 1.0\nperiod = 8.0\n";
        let (from_file, sea_file) = case_from_fields(file, "f", &BTreeMap::new()).unwrap();
        let f = fields(&[
            ("device.mass_kg", "30000"),
            ("sea.kind", "regular"),
            ("sea.height", "1"),
            ("sea.period", "8"),
        ]);
        let (from_form, sea_form) = case_from_fields("", "form", &f).unwrap();
        assert_eq!(from_file.device, from_form.device);
        assert_eq!(from_file.simulation, from_form.simulation);
        assert_eq!(from_file.strategy, from_form.strategy);
        assert_eq!(sea_file, sea_form);
    }

    #[test]
    fn changing_a_tables_kind_drops_the_old_kinds_keys() {
        let file = "[sea]\nkind = \"irregular\"\nhs = 2.0\nte = 8.0\nspectrum = { shape = \"pierson_moskowitz\" }\n";
        let f = fields(&[
            ("sea.kind", "regular"),
            ("sea.height", "1"),
            ("sea.period", "7"),
        ]);
        let (_, sea) = case_from_fields(file, "f", &f).unwrap();
        assert_eq!(
            sea,
            SeaState::Regular {
                height: 1.0,
                period: 7.0
            }
        );
    }

    #[test]
    fn a_bad_value_is_reported_at_its_field() {
        let f = fields(&[("device.mass_kg", "heavy"), ("sea.kind", "regular")]);
        let e = case_from_fields("", "form", &f).unwrap_err();
        assert_eq!(field_error(&e, &f).0.as_deref(), Some("device.mass_kg"));
        let f = fields(&[
            ("device.mass_kg", "-5"),
            ("sea.kind", "regular"),
            ("sea.height", "1"),
            ("sea.period", "8"),
        ]);
        let e = case_from_fields("", "form", &f).unwrap_err();
        assert_eq!(
            field_error(&e, &f),
            (
                Some("device.mass_kg".to_string()),
                "-5 must be finite and > 0".to_string()
            )
        );
    }

    #[test]
    fn the_form_shows_the_defaults_of_the_kinds_it_hides() {
        let d = form_defaults("", "defaults").unwrap();
        assert_eq!(d["device.pto.kind"], json!("ideal"));
        assert_eq!(d["device.pto.m_osc_kg"], json!(2000.0));
        assert_eq!(d["sea.kind"], json!("regular"));
        assert_eq!(d["sea.spectrum.gamma"], json!(3.3));
    }

    #[test]
    fn the_form_defaults_read_back_as_the_same_case() {
        let d = form_defaults("", "defaults").unwrap();
        let f: BTreeMap<String, String> = d
            .iter()
            .filter(|(k, _)| {
                [
                    "device.mass_kg",
                    "device.pto.kind",
                    "device.pto.damping_n_s_per_m",
                    "simulation.duration_s",
                    "simulation.rtol",
                    "simulation.atol",
                    "simulation.seed",
                    "control.kind",
                    // The page sends the visible fields: those of the regular sea.
                    "sea.kind",
                    "sea.height",
                    "sea.period",
                ]
                .contains(&k.as_str())
            })
            .map(|(k, v)| {
                let s = match v {
                    Value::String(s) => s.clone(),
                    other => other.to_string(),
                };
                (k.clone(), s)
            })
            .collect();
        let (case, _) = case_from_fields("", "form", &f).unwrap();
        let (base, _) = case_from_fields(
            "[sea]\nkind = \"regular\"\nheight = 2.0\nperiod = 8.0\n",
            "f",
            &BTreeMap::new(),
        )
        .unwrap();
        assert_eq!(case.device, base.device);
        assert_eq!(case.simulation, base.simulation);
    }
}

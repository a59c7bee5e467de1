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

use std::collections::{BTreeMap, VecDeque};
use std::sync::mpsc::{Receiver, SyncSender, TrySendError, sync_channel};
use std::sync::{Arc, Mutex};

use serde_json::{Value, json};

use crate::simulation::case::{Case, Setting};
use crate::simulation::{Response, Series};
use crate::waves::SeaState;
use crate::{Error, Result};

/// Runs waiting at most (beyond those running): a further one is refused as busy.
pub const QUEUE: usize = 4;
/// Worker threads running simulations (each run is single-threaded).
pub const WORKERS: usize = 2;
/// Finished runs kept for download and comparison.
pub const KEEP: usize = 16;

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
/// belong to the old kind). Returns the case and its sea.
pub fn case_from_fields(
    text: &str,
    file: &str,
    fields: &BTreeMap<String, String>,
) -> Result<(Case, SeaState)> {
    let doc: toml::Table = toml::from_str(text).unwrap_or_default();
    let mut settings = Vec::new();
    for (key, value) in fields {
        if let Some(prefix) = key.strip_suffix(".kind") {
            let mut t = &doc;
            let mut old = None;
            let parts: Vec<&str> = prefix.split('.').collect();
            for (n, p) in parts.iter().enumerate() {
                match t.get(*p) {
                    Some(toml::Value::Table(next)) if n + 1 < parts.len() => t = next,
                    Some(toml::Value::Table(last)) => {
                        old = last.get("kind").and_then(|k| k.as_str())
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
            let f = if fields.contains_key(field) {
                Some(field.clone())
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

/// A finished run.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// Its number.
    pub id: u64,
    /// The page's label for it.
    pub label: String,
    /// The result.
    pub response: Response,
}

impl RunOutput {
    /// The series (empty when the run kept none).
    pub fn series(&self) -> Series {
        self.response.series.clone().unwrap_or_default()
    }

    /// The page's JSON: summary, plotted series, latched intervals.
    pub fn to_json(&self) -> Value {
        let series: serde_json::Map<String, Value> = self
            .response
            .series
            .iter()
            .flat_map(|sr| sr.columns.iter())
            .filter(|(n, _)| PLOTTED.contains(&n.as_str()))
            .map(|(n, v)| (n.clone(), json!(v)))
            .collect();
        let s = &self.response.summary;
        let latches: Vec<Value> = self
            .response
            .latches
            .iter()
            .map(|l| json!([l.start, l.end.unwrap_or(s.window_end_s)]))
            .collect();
        let e = &s.energy;
        json!({
            "ok": true,
            "id": self.id,
            "label": self.label,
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
        })
    }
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

struct Job {
    text: String,
    file: String,
    fields: BTreeMap<String, String>,
    label: String,
    reply: tokio::sync::oneshot::Sender<std::result::Result<RunOutput, RunError>>,
}

/// The worker threads and the finished runs.
pub struct Runner {
    queue: SyncSender<Job>,
    done: Arc<Mutex<VecDeque<Arc<RunOutput>>>>,
}

impl Runner {
    /// Starts [`WORKERS`] threads serving a queue of [`QUEUE`] runs.
    pub fn start() -> Runner {
        let (tx, rx) = sync_channel::<Job>(QUEUE);
        let rx = Arc::new(Mutex::new(rx));
        let done = Arc::new(Mutex::new(VecDeque::new()));
        let next = Arc::new(std::sync::atomic::AtomicU64::new(1));
        for _ in 0..WORKERS {
            let (rx, done, next) = (rx.clone(), done.clone(), next.clone());
            std::thread::spawn(move || worker(&rx, &done, &next));
        }
        Runner { queue: tx, done }
    }

    /// Queues a run; the receiver gets its result.
    pub fn submit(
        &self,
        text: String,
        file: String,
        fields: BTreeMap<String, String>,
        label: String,
    ) -> std::result::Result<
        tokio::sync::oneshot::Receiver<std::result::Result<RunOutput, RunError>>,
        RunError,
    > {
        let (reply, rx) = tokio::sync::oneshot::channel();
        let job = Job {
            text,
            file,
            fields,
            label,
            reply,
        };
        match self.queue.try_send(job) {
            Ok(()) => Ok(rx),
            Err(TrySendError::Full(_)) => Err(RunError::Busy),
            Err(TrySendError::Disconnected(_)) => {
                Err(RunError::Failed("the run workers have stopped".into()))
            }
        }
    }

    /// A finished run still kept.
    pub fn get(&self, id: u64) -> Option<Arc<RunOutput>> {
        self.done.lock().ok()?.iter().find(|r| r.id == id).cloned()
    }
}

fn worker(
    rx: &Mutex<Receiver<Job>>,
    done: &Mutex<VecDeque<Arc<RunOutput>>>,
    next: &std::sync::atomic::AtomicU64,
) {
    loop {
        let job = match rx.lock() {
            Ok(r) => match r.recv() {
                Ok(j) => j,
                Err(_) => return,
            },
            Err(_) => return,
        };
        let Job {
            text,
            file,
            fields,
            label,
            reply,
        } = job;
        // A panic in a run is that run's failure, not the worker's end.
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            run_fields(&text, &file, &fields)
        }))
        .unwrap_or_else(|_| {
            Err(RunError::Failed(
                "the run panicked (a bug: please report)".into(),
            ))
        });
        let result = result.map(|response| {
            let out = RunOutput {
                id: next.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
                label,
                response,
            };
            if let Ok(mut d) = done.lock() {
                d.push_back(Arc::new(out.clone()));
                while d.len() > KEEP {
                    d.pop_front();
                }
            }
            out
        });
        let _ = reply.send(result);
    }
}

/// One run of the form's case, as `wecstudy simulate` runs it.
fn run_fields(
    text: &str,
    file: &str,
    fields: &BTreeMap<String, String>,
) -> std::result::Result<Response, RunError> {
    let invalid = |e: Error| {
        let (field, message) = field_error(&e, fields);
        RunError::Invalid { field, message }
    };
    let (case, sea) = case_from_fields(text, file, fields).map_err(invalid)?;
    sea.validate().map_err(invalid)?;
    let (_, resp) = case.run(&sea).map_err(|e| match e {
        e @ Error::Invalid { .. } => invalid(e),
        e => RunError::Failed(e.to_string()),
    })?;
    if !resp.outcome.status.is_success() {
        return Err(RunError::Failed(format!(
            "the integration did not finish: {}",
            resp.outcome.status
        )));
    }
    Ok(resp)
}

/// The form's initial values: the case of the study file (or the defaults) as dotted paths.
pub fn form_defaults(text: &str, file: &str) -> Result<BTreeMap<String, Value>> {
    let case = Case::from_text(text, file, &[])?;
    let sea = case.sea.clone().unwrap_or(SeaState::Regular {
        height: 2.0,
        period: 8.0,
    });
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
        _ => {}
    }
}

/// The series as CSV (header of column names, one row per sample, shortest round-trip numbers).
pub fn series_csv(series: &Series) -> String {
    let mut s = series
        .columns
        .iter()
        .map(|(n, _)| n.as_str())
        .collect::<Vec<_>>()
        .join(",");
    s.push('\n');
    for i in 0..series.len() {
        let row: Vec<String> = series
            .columns
            .iter()
            .map(|(_, v)| v[i].to_string())
            .collect();
        s.push_str(&row.join(","));
        s.push('\n');
    }
    s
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
                ]
                .contains(&k.as_str())
                    || k.starts_with("sea.")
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

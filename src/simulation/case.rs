//! One run as a study file describes it: `[device]`, `[simulation]`, an optional `[control]`
//! and `[sea]`, with `key=value` settings on top. `wecstudy simulate` and the web app's run
//! form both read a case here and run it with [`Case::run`], so the same inputs give the
//! same numbers.
//!
//! ```
//! use wecstudy::simulation::case::{Case, Setting};
//! let settings = [
//!     Setting::parse("sea.kind=regular").unwrap(),
//!     Setting::parse("sea.height=1").unwrap(),
//!     Setting::parse("sea.period=8").unwrap(),
//!     Setting::parse("threshold_m=0.3").unwrap(), // a bare key is the strategy's
//! ];
//! let case = Case::from_text("", "form", &settings).unwrap();
//! assert_eq!(case.strategy.name(), "latch_threshold");
//! assert!(case.sea.is_some());
//! ```

use serde::Deserialize;

use crate::control::Strategy;
use crate::simulation::config::{DeviceConfig, SimulationConfig};
use crate::simulation::{Model, Response};
use crate::waves::SeaState;
use crate::{Error, Result};

/// A `key=value` setting: a dotted path into the study file (`simulation.duration_s`,
/// `device.pto.damping_n_s_per_m`), or a bare key, which is the strategy's (`control.key`).
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    /// The dotted path.
    pub path: String,
    /// The value, read as TOML (a number, `true`, a string; anything else is a string).
    pub value: toml::Value,
}

impl Setting {
    /// Reads `KEY=VALUE`.
    pub fn parse(text: &str) -> Result<Setting> {
        let (k, v) = text
            .split_once('=')
            .ok_or_else(|| Error::invalid(format!("--param {text}"), "expected KEY=VALUE"))?;
        Ok(Setting::new(k, v))
    }

    /// The setting of `key` (bare or dotted) to `value` (read as TOML).
    pub fn new(key: &str, value: &str) -> Setting {
        let key = key.trim();
        let path = if key.contains('.') {
            key.to_string()
        } else {
            format!("control.{key}")
        };
        Setting {
            path,
            value: parse_value(value.trim()),
        }
    }
}

/// The tables of a study file that one run needs (the rest of the file is ignored).
#[derive(Debug, Clone, Deserialize)]
struct RunFile {
    #[serde(default)]
    device: DeviceConfig,
    #[serde(default)]
    simulation: SimulationConfig,
    #[serde(default)]
    control: Option<Strategy>,
    #[serde(default)]
    sea: Option<SeaState>,
}

/// One run: the device, the numerics, the strategy and (when given) the sea, validated.
#[derive(Debug, Clone)]
pub struct Case {
    /// `[device]`.
    pub device: DeviceConfig,
    /// `[simulation]`.
    pub simulation: SimulationConfig,
    /// `[control]`, or the default strategy.
    pub strategy: Strategy,
    /// `[sea]`, when the file or the settings give one.
    pub sea: Option<SeaState>,
}

impl Case {
    /// Reads the case of study-file text `text` (named `file` in errors) with `settings` applied,
    /// and validates the device and the numerics as a study file's are (the sea in [`Case::run`]).
    pub fn from_text(text: &str, file: &str, settings: &[Setting]) -> Result<Case> {
        let mut doc: toml::Table = toml::from_str(text).map_err(|e| toml_error(file, text, &e))?;
        for s in settings {
            set_path(&mut doc, &s.path, s.value.clone());
        }
        // A [control] table without `kind` (e.g. only `threshold_m=…`) is the default strategy.
        if let Some(toml::Value::Table(c)) = doc.get_mut("control")
            && !c.contains_key("kind")
        {
            c.insert(
                "kind".into(),
                toml::Value::String(Strategy::default().name().into()),
            );
        }
        let rf = match toml::from_str::<RunFile>(text) {
            // Errors in the file as written carry their line.
            Err(e) if settings.is_empty() => return Err(toml_error(file, text, &e)),
            _ => RunFile {
                device: table(&doc, "device", file)?.unwrap_or_default(),
                simulation: table(&doc, "simulation", file)?.unwrap_or_default(),
                control: table(&doc, "control", file)?,
                sea: table(&doc, "sea", file)?,
            },
        };
        rf.device.validate()?;
        rf.simulation.validate()?;
        Ok(Case {
            device: rf.device,
            simulation: rf.simulation,
            strategy: rf.control.unwrap_or_default(),
            sea: rf.sea,
        })
    }

    /// Loads the device's model and runs it in `sea` (validated here too).
    pub fn run(&self, sea: &SeaState) -> Result<(Model, Response)> {
        sea.validate()?;
        // The radiation fit is checked (and refitted if need be) on the band this sea spans.
        let mut device = self.device.clone();
        if device.radiation.check_band_rad_s.is_none()
            && let Some((lo, hi)) = super::fit_check::sea_band(sea)?
        {
            device.radiation.check_band_rad_s = Some([lo, hi]);
        }
        let model = Model::load(&device)?;
        let resp = model.simulate(sea, &self.strategy, &self.simulation)?;
        Ok((model, resp))
    }
}

/// Deserialises table `name` of `doc` (after the settings), naming it in errors.
fn table<T: serde::de::DeserializeOwned>(
    doc: &toml::Table,
    name: &str,
    file: &str,
) -> Result<Option<T>> {
    match doc.get(name) {
        None => Ok(None),
        Some(v) => v
            .clone()
            .try_into()
            .map(Some)
            .map_err(|e: toml::de::Error| {
                Error::file(
                    file,
                    format!(
                        "[{name}] (with the command line's settings): {}",
                        e.message()
                    ),
                )
            }),
    }
}

fn toml_error(file: &str, text: &str, e: &toml::de::Error) -> Error {
    match e.span() {
        Some(span) => {
            let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
            Error::parse(file, line, e.message())
        }
        None => Error::file(file, e.message()),
    }
}

fn parse_value(v: &str) -> toml::Value {
    toml::from_str::<toml::Table>(&format!("x = {v}"))
        .ok()
        .and_then(|mut t| t.remove("x"))
        .unwrap_or_else(|| toml::Value::String(v.to_string()))
}

fn set_path(doc: &mut toml::Table, path: &str, value: toml::Value) {
    let mut parts: Vec<&str> = path.split('.').collect();
    let last = parts.pop().unwrap_or(path);
    let mut t = doc;
    for p in parts {
        let entry = t
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        if !entry.is_table() {
            *entry = toml::Value::Table(toml::Table::new());
        }
        let toml::Value::Table(next) = entry else {
            return;
        };
        t = next;
    }
    t.insert(last.to_string(), value);
}

//! `cells.parquet`, one row per sea state × strategy × seed: its columns are one table,
//! [`COLUMNS`] (name, type, unit, getter), which the writer ([`cells_frame`]), the reader
//! ([`read_cells`]) and the documentation (`docs/study-file.md`, checked by a test) share.
//!
//! ```no_run
//! use wecstudy::output::cells::{COLUMNS, read_cells};
//! for c in COLUMNS { println!("{} ({}, {})", c.name, c.kind().name(), c.unit); }
//! let (records, meta) = read_cells("results/north_sea/cells.parquet".as_ref())?;
//! # Ok::<(), wecstudy::Error>(())
//! ```
//!
//! Two columns are derived and not read back: `capture_width_m` (of the study's objective
//! power) and `capture_width_ratio` (over the study's characteristic width).

use std::collections::HashMap;
use std::path::Path;

use polars::prelude::*;

use super::parquet::{Metadata, pl, read_parquet};
use crate::study::Study;
use crate::study::grid::CellKey;
use crate::study::schema::GridKind;
use crate::study::sweep::{CellMetrics, CellRecord, Status};
use crate::{Error, Result};

/// How a column's value is taken from a record (and so its Parquet type).
#[derive(Clone, Copy)]
pub enum Getter {
    /// Text, never null.
    Text(fn(&CellRecord) -> &str),
    /// A float, never null.
    F64(fn(&CellRecord) -> f64),
    /// A float, null where not available; the study gives what derived columns need.
    OptF64(fn(&CellRecord, &Study) -> Option<f64>),
    /// An unsigned 64-bit integer, null where not available.
    OptU64(fn(&CellRecord) -> Option<u64>),
    /// An unsigned 32-bit integer, never null.
    U32(fn(&CellRecord) -> u32),
    /// A boolean, null where not available.
    OptBool(fn(&CellRecord) -> Option<bool>),
}

/// The Parquet type of a column, as the documentation names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// UTF-8 text.
    Text,
    /// 64-bit float.
    F64,
    /// 64-bit float or null.
    OptF64,
    /// Unsigned 64-bit integer or null.
    OptU64,
    /// Unsigned 32-bit integer.
    U32,
    /// Boolean or null.
    OptBool,
}

impl Kind {
    /// The name used in the documentation's column table.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Text => "text",
            Kind::F64 => "f64",
            Kind::OptF64 => "f64?",
            Kind::OptU64 => "u64?",
            Kind::U32 => "u32",
            Kind::OptBool => "bool?",
        }
    }
    fn dtype(self) -> DataType {
        match self {
            Kind::Text => DataType::String,
            Kind::F64 | Kind::OptF64 => DataType::Float64,
            Kind::OptU64 => DataType::UInt64,
            Kind::U32 => DataType::UInt32,
            Kind::OptBool => DataType::Boolean,
        }
    }
}

/// One column of `cells.parquet`.
#[derive(Clone, Copy)]
pub struct CellColumn {
    /// The column's name.
    pub name: &'static str,
    /// Its unit (empty for text, flags, counts and indices; `-` for a ratio).
    pub unit: &'static str,
    /// How the writer takes it from a record.
    pub get: Getter,
    /// Written from the record and the study, not read back into the record.
    pub derived: bool,
}

impl CellColumn {
    /// The column's Parquet type.
    pub fn kind(&self) -> Kind {
        match self.get {
            Getter::Text(_) => Kind::Text,
            Getter::F64(_) => Kind::F64,
            Getter::OptF64(_) => Kind::OptF64,
            Getter::OptU64(_) => Kind::OptU64,
            Getter::U32(_) => Kind::U32,
            Getter::OptBool(_) => Kind::OptBool,
        }
    }

    fn column(&self, records: &[CellRecord], study: &Study) -> Column {
        let name = self.name.into();
        match self.get {
            Getter::Text(f) => Column::new(name, records.iter().map(f).collect::<Vec<_>>()),
            Getter::F64(f) => Column::new(name, records.iter().map(f).collect::<Vec<_>>()),
            Getter::OptF64(f) => Column::new(
                name,
                records.iter().map(|r| f(r, study)).collect::<Vec<_>>(),
            ),
            Getter::OptU64(f) => Column::new(name, records.iter().map(f).collect::<Vec<_>>()),
            Getter::U32(f) => Column::new(name, records.iter().map(f).collect::<Vec<_>>()),
            Getter::OptBool(f) => Column::new(name, records.iter().map(f).collect::<Vec<_>>()),
        }
    }
}

const fn c(name: &'static str, unit: &'static str, get: Getter) -> CellColumn {
    CellColumn {
        name,
        unit,
        get,
        derived: false,
    }
}

/// A metric of a finished cell (null for a failed one).
macro_rules! metric {
    ($name:literal, $unit:literal, $field:ident) => {
        c(
            $name,
            $unit,
            Getter::OptF64(|r, _| r.metrics.map(|m| m.$field)),
        )
    };
    ($name:literal, $unit:literal, $field:ident?) => {
        c(
            $name,
            $unit,
            Getter::OptF64(|r, _| r.metrics.and_then(|m| m.$field)),
        )
    };
}

fn wave_kind_name(k: GridKind) -> &'static str {
    match k {
        GridKind::Regular => "regular",
        GridKind::Irregular => "irregular",
    }
}

/// The columns of `cells.parquet`, in file order.
pub const COLUMNS: &[CellColumn] = &[
    c("grid", "", Getter::Text(|r| &r.grid)),
    c(
        "wave_kind",
        "",
        Getter::Text(|r| wave_kind_name(r.wave_kind)),
    ),
    c("hs_m", "m", Getter::F64(|r| r.hs_m)),
    c("te_s", "s", Getter::F64(|r| r.te_s)),
    c("tp_s", "s", Getter::F64(|r| r.tp_s)),
    c("strategy", "", Getter::Text(|r| &r.strategy)),
    c("seed", "", Getter::OptU64(|r| r.seed)),
    c("duration_s", "s", Getter::F64(|r| r.duration_s)),
    c(
        "damping_n_s_per_m",
        "N·s/m",
        Getter::OptF64(|r, _| r.damping_n_s_per_m),
    ),
    c(
        "latch_threshold_m",
        "m",
        Getter::OptF64(|r, _| r.latch_threshold_m),
    ),
    c(
        "latch_duration_s",
        "s",
        Getter::OptF64(|r, _| r.latch_duration_s),
    ),
    c("horizon_s", "s", Getter::OptF64(|r, _| r.horizon_s)),
    metric!("mean_power_mech_w", "W", mean_power_mech_w),
    metric!("mean_power_elec_w", "W", mean_power_elec_w?),
    c(
        "wave_power_flux_w_per_m",
        "W/m",
        Getter::F64(|r| r.wave_power_flux_w_per_m),
    ),
    CellColumn {
        derived: true,
        ..c(
            "capture_width_m",
            "m",
            Getter::OptF64(|r, s| r.capture_width_m(s.objective)),
        )
    },
    CellColumn {
        derived: true,
        ..c(
            "capture_width_ratio",
            "-",
            Getter::OptF64(|r, s| {
                r.capture_width_m(s.objective)
                    .map(|w| w / s.characteristic_width_m)
            }),
        )
    },
    metric!("max_stroke_m", "m", max_stroke_m),
    metric!("max_wire_tension_n", "N", max_wire_tension_n?),
    metric!("latched_fraction", "-", latched_fraction),
    metric!("slack_fraction", "-", slack_fraction?),
    c(
        "retightenings",
        "",
        Getter::OptU64(|r| r.metrics.and_then(|m| m.retightenings)),
    ),
    metric!("curtailed_energy", "J", curtailed_energy?),
    metric!("time_at_speed_limit", "s", time_at_speed_limit?),
    c(
        "settled",
        "",
        Getter::OptBool(|r| r.metrics.and_then(|m| m.settled)),
    ),
    metric!("outside_validity_fraction", "-", outside_validity_fraction),
    metric!("submerged_fraction", "-", submerged_fraction),
    metric!("emerged_fraction", "-", emerged_fraction),
    metric!("reentry_speed_m_per_s", "m/s", reentry_speed_m_per_s?),
    metric!("fit_power_error", "-", fit_power_error?),
    metric!("fit_error_omega_rad_s", "rad/s", fit_error_omega_rad_s?),
    c(
        "fit_flagged",
        "",
        Getter::OptBool(|r| r.metrics.and_then(|m| m.fit_flagged)),
    ),
    metric!("threshold_used_m", "m", threshold_used_m?),
    metric!("energy_residual", "-", energy_residual),
    metric!("radiation_limit_w", "W", radiation_limit_w?),
    metric!("stroke_limit_w", "W", stroke_limit_w?),
    c("evaluations", "", Getter::U32(|r| r.evaluations as u32)),
    c("on_bound", "", Getter::OptBool(|r| r.on_bound)),
    c(
        "damping_on_bound",
        "",
        Getter::OptBool(|r| r.damping_on_bound),
    ),
    c(
        "control_on_bound",
        "",
        Getter::OptBool(|r| r.control_on_bound),
    ),
    c("status", "", Getter::Text(|r| r.status.name())),
    c("message", "", Getter::Text(|r| &r.message)),
    c("grid_index", "", Getter::U32(|r| r.key.grid as u32)),
    c("height_index", "", Getter::U32(|r| r.key.i_height as u32)),
    c("period_index", "", Getter::U32(|r| r.key.i_period as u32)),
    c("strategy_index", "", Getter::U32(|r| r.key.strategy as u32)),
    c("seed_index", "", Getter::U32(|r| r.key.i_seed as u32)),
];

/// Columns added after files were written without them (all `f64?`): a file without one
/// reads as null there. Every other column is required.
const ADDED: &[&str] = &["horizon_s"];

/// The `cells.parquet` frame: one row per record, in the records' order.
pub fn cells_frame(records: &[CellRecord], study: &Study) -> Result<DataFrame> {
    let cols = COLUMNS.iter().map(|c| c.column(records, study)).collect();
    DataFrame::new_infer_height(cols)
        .map_err(|e| Error::numerical(format!("building cells frame: {e}")))
}

/// The read-back columns of a `cells.parquet` frame, by name; every name is one of
/// [`COLUMNS`] (a name outside the table is a programming error, reported as one).
struct Frame<'a> {
    path: &'a Path,
    text: HashMap<&'static str, Vec<Option<String>>>,
    float: HashMap<&'static str, Vec<Option<f64>>>,
    uint: HashMap<&'static str, Vec<Option<u64>>>,
    flag: HashMap<&'static str, Vec<Option<bool>>>,
}

impl<'a> Frame<'a> {
    /// Takes every non-derived column of [`COLUMNS`] from `df`, checking its type.
    fn new(df: &DataFrame, path: &'a Path) -> Result<Frame<'a>> {
        let mut f = Frame {
            path,
            text: HashMap::new(),
            float: HashMap::new(),
            uint: HashMap::new(),
            flag: HashMap::new(),
        };
        for c in COLUMNS.iter().filter(|c| !c.derived) {
            if ADDED.contains(&c.name) && df.column(c.name).is_err() {
                // A file written before the column was: null in every row.
                f.float.insert(c.name, vec![None; df.height()]);
                continue;
            }
            let col = df.column(c.name).map_err(|e| pl(path, e))?;
            if col.dtype() != &c.kind().dtype() {
                return Err(Error::file(
                    path.display(),
                    format!(
                        "column `{}` is {}, the cells schema has {}",
                        c.name,
                        col.dtype(),
                        c.kind().dtype()
                    ),
                ));
            }
            let e = |e| pl(path, e);
            match c.kind() {
                Kind::Text => {
                    let v = col.str().map_err(e)?.iter().map(|s| s.map(str::to_string));
                    f.text.insert(c.name, v.collect());
                }
                Kind::F64 | Kind::OptF64 => {
                    f.float
                        .insert(c.name, col.f64().map_err(e)?.iter().collect());
                }
                Kind::OptU64 => {
                    f.uint
                        .insert(c.name, col.u64().map_err(e)?.iter().collect());
                }
                Kind::U32 => {
                    let v = col.u32().map_err(e)?.iter().map(|v| v.map(u64::from));
                    f.uint.insert(c.name, v.collect());
                }
                Kind::OptBool => {
                    f.flag
                        .insert(c.name, col.bool().map_err(e)?.iter().collect());
                }
            }
        }
        Ok(f)
    }

    fn get<'m, T>(
        &self,
        map: &'m HashMap<&'static str, Vec<Option<T>>>,
        name: &str,
        row: usize,
    ) -> Result<&'m Option<T>> {
        map.get(name)
            .map(|v| &v[row])
            .ok_or_else(|| Error::invalid(name, "not a read-back column of output::cells::COLUMNS"))
    }

    fn missing(&self, row: usize, name: &str) -> Error {
        Error::file(
            self.path.display(),
            format!("row {row}: {name} missing or invalid"),
        )
    }

    fn opt_f64(&self, name: &str, row: usize) -> Result<Option<f64>> {
        self.get(&self.float, name, row).copied()
    }
    fn f64(&self, name: &str, row: usize) -> Result<f64> {
        self.opt_f64(name, row)?
            .ok_or_else(|| self.missing(row, name))
    }
    fn text(&self, name: &str, row: usize) -> Result<Option<String>> {
        self.get(&self.text, name, row).cloned()
    }
    fn opt_u64(&self, name: &str, row: usize) -> Result<Option<u64>> {
        self.get(&self.uint, name, row).copied()
    }
    fn index(&self, name: &str, row: usize) -> Result<usize> {
        self.opt_u64(name, row)?
            .map(|v| v as usize)
            .ok_or_else(|| self.missing(row, name))
    }
    fn flag(&self, name: &str, row: usize) -> Result<Option<bool>> {
        self.get(&self.flag, name, row).copied()
    }

    fn metrics(&self, i: usize) -> Result<Option<CellMetrics>> {
        let Some(mech) = self.opt_f64("mean_power_mech_w", i)? else {
            return Ok(None);
        };
        Ok(Some(CellMetrics {
            mean_power_mech_w: mech,
            mean_power_elec_w: self.opt_f64("mean_power_elec_w", i)?,
            max_stroke_m: self.f64("max_stroke_m", i)?,
            max_wire_tension_n: self.opt_f64("max_wire_tension_n", i)?,
            latched_fraction: self.f64("latched_fraction", i)?,
            slack_fraction: self.opt_f64("slack_fraction", i)?,
            retightenings: self.opt_u64("retightenings", i)?,
            curtailed_energy: self.opt_f64("curtailed_energy", i)?,
            time_at_speed_limit: self.opt_f64("time_at_speed_limit", i)?,
            settled: self.flag("settled", i)?,
            outside_validity_fraction: self.f64("outside_validity_fraction", i)?,
            submerged_fraction: self.f64("submerged_fraction", i)?,
            emerged_fraction: self.f64("emerged_fraction", i)?,
            reentry_speed_m_per_s: self.opt_f64("reentry_speed_m_per_s", i)?,
            fit_power_error: self.opt_f64("fit_power_error", i)?,
            fit_error_omega_rad_s: self.opt_f64("fit_error_omega_rad_s", i)?,
            fit_flagged: self.flag("fit_flagged", i)?,
            threshold_used_m: self.opt_f64("threshold_used_m", i)?,
            energy_residual: self.f64("energy_residual", i)?,
            radiation_limit_w: self.opt_f64("radiation_limit_w", i)?,
            stroke_limit_w: self.opt_f64("stroke_limit_w", i)?,
        }))
    }

    fn record(&self, i: usize) -> Result<CellRecord> {
        let status = self
            .text("status", i)?
            .as_deref()
            .and_then(Status::parse)
            .ok_or_else(|| self.missing(i, "status"))?;
        let wave_kind = match self.text("wave_kind", i)?.as_deref() {
            Some("regular") => GridKind::Regular,
            Some("irregular") => GridKind::Irregular,
            _ => return Err(self.missing(i, "wave_kind")),
        };
        Ok(CellRecord {
            key: CellKey {
                grid: self.index("grid_index", i)?,
                i_height: self.index("height_index", i)?,
                i_period: self.index("period_index", i)?,
                strategy: self.index("strategy_index", i)?,
                i_seed: self.index("seed_index", i)?,
            },
            grid: self
                .text("grid", i)?
                .ok_or_else(|| self.missing(i, "grid"))?,
            wave_kind,
            hs_m: self.f64("hs_m", i)?,
            te_s: self.f64("te_s", i)?,
            tp_s: self.f64("tp_s", i)?,
            strategy: self
                .text("strategy", i)?
                .ok_or_else(|| self.missing(i, "strategy"))?,
            seed: self.opt_u64("seed", i)?,
            duration_s: self.f64("duration_s", i)?,
            damping_n_s_per_m: self.opt_f64("damping_n_s_per_m", i)?,
            latch_threshold_m: self.opt_f64("latch_threshold_m", i)?,
            latch_duration_s: self.opt_f64("latch_duration_s", i)?,
            horizon_s: self.opt_f64("horizon_s", i)?,
            metrics: self.metrics(i)?,
            wave_power_flux_w_per_m: self.f64("wave_power_flux_w_per_m", i)?,
            evaluations: self.index("evaluations", i)?,
            on_bound: self.flag("on_bound", i)?,
            damping_on_bound: self.flag("damping_on_bound", i)?,
            control_on_bound: self.flag("control_on_bound", i)?,
            status,
            message: self.text("message", i)?.unwrap_or_default(),
        })
    }
}

/// Reads `cells.parquet` back into records (for `merge`, `report`, `serve`), with the file's
/// metadata; an error names the file and the column or row that does not fit [`COLUMNS`].
pub fn read_cells(path: &Path) -> Result<(Vec<CellRecord>, Metadata)> {
    let (df, kv) = read_parquet(path)?;
    let frame = Frame::new(&df, path)?;
    let records = (0..df.height())
        .map(|i| frame.record(i))
        .collect::<Result<Vec<_>>>()?;
    Ok((records, kv))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The `cells.parquet` table of docs/study-file.md: (name, type, unit) per row.
    fn documented() -> Vec<(String, String, String)> {
        let doc =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/study-file.md"))
                .expect("docs/study-file.md");
        let start = doc
            .find("<!-- cells.parquet columns -->")
            .expect("the column table's marker");
        doc[start..]
            .lines()
            .skip_while(|l| !l.starts_with("| `"))
            .take_while(|l| l.starts_with('|'))
            .map(|l| {
                let f: Vec<String> = l
                    .split('|')
                    .map(|f| f.trim().trim_matches('`').to_string())
                    .collect();
                (f[1].clone(), f[2].clone(), f[3].clone())
            })
            .collect()
    }

    #[test]
    fn the_documented_columns_are_the_written_columns() {
        let schema: Vec<(String, String, String)> = COLUMNS
            .iter()
            .map(|c| (c.name.into(), c.kind().name().into(), c.unit.into()))
            .collect();
        assert_eq!(documented(), schema);
    }
}

//! `wecstudy fit --out FILE`: a radiation fit's data and fit as one long-format Parquet table,
//! columns `pair` (e.g. `heave-heave`), `domain` = `frequency` | `time` | `grid`, `x` (rad/s
//! or s), `quantity` = `B` | `A_minus_Ainf` | `K` | `ReK`, `data` (null where there is none)
//! and `fit`.
//!
//! ```no_run
//! use wecstudy::hydro::HydroData;
//! use wecstudy::radiation::{FitOptions, fit};
//! let rf = fit(&HydroData::builtin()?, &FitOptions::default())?;
//! wecstudy::output::fit::write_fit(&rf, "fit.parquet".as_ref())?;
//! # Ok::<(), wecstudy::Error>(())
//! ```

use std::path::Path;

use polars::prelude::{Column, DataFrame};

use super::parquet::write_parquet;
use crate::radiation::RadiationFit;
use crate::{Error, Result};

/// Writes data and fit of every pair to `path` as Parquet (long format, module docs), through
/// a temporary file in the same directory that is renamed at the end.
pub fn write_fit(rf: &RadiationFit, path: &Path) -> Result<()> {
    let (mut pair, mut domain, mut qty) = (Vec::new(), Vec::new(), Vec::new());
    let (mut x, mut data, mut fitv): (Vec<f64>, Vec<Option<f64>>, Vec<f64>) =
        (Vec::new(), Vec::new(), Vec::new());
    for p in &rf.pairs {
        let name = format!("{}-{}", rf.dofs[p.i], rf.dofs[p.j]);
        let mut push = |d: &str, q: &str, xv: f64, dv: Option<f64>, fv: f64| {
            pair.push(name.clone());
            domain.push(d.to_string());
            qty.push(q.to_string());
            x.push(xv);
            data.push(dv);
            fitv.push(fv);
        };
        for (k, &w) in p.data.omega.iter().enumerate() {
            push("frequency", "B", w, Some(p.data.damping[k]), p.damping(w));
            push(
                "frequency",
                "A_minus_Ainf",
                w,
                Some(p.data.added_mass_rel[k]),
                p.added_mass_rel(w),
            );
        }
        for (k, &t) in p.t.iter().enumerate() {
            push("time", "K", t, Some(p.k_data[k]), p.impulse(t));
        }
        for &w in &p.grid {
            push("grid", "ReK", w, None, p.damping(w));
        }
    }
    let height = x.len();
    let mut df = DataFrame::new(
        height,
        vec![
            Column::new("pair".into(), pair),
            Column::new("domain".into(), domain),
            Column::new("x".into(), x),
            Column::new("quantity".into(), qty),
            Column::new("data".into(), data),
            Column::new("fit".into(), fitv),
        ],
    )
    .map_err(|e| Error::numerical(format!("building the fit frame: {e}")))?;
    write_parquet(path, &mut df, &[])
}

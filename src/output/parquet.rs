//! Parquet files through polars: a frame written whole (atomically) with key-value
//! metadata, read back with its metadata; a run's time series as one frame.
//!
//! ```no_run
//! use polars::prelude::*;
//! use wecstudy::output::parquet::{metadata_value, read_parquet, write_parquet};
//! let mut df = df!("hs_m" => [1.0, 2.0]).unwrap();
//! write_parquet("t.parquet".as_ref(), &mut df, &[("wecstudy.version".into(), "0.1".into())])?;
//! let (back, kv) = read_parquet("t.parquet".as_ref())?;
//! assert_eq!(metadata_value(&kv, "wecstudy.version"), Some("0.1"));
//! # Ok::<(), wecstudy::Error>(())
//! ```

use std::fs::File;
use std::path::Path;

use polars::prelude::*;

use crate::atomic::write_atomic_with;
use crate::{Error, Result};

/// Parquet key-value metadata as (key, value) pairs.
pub type Metadata = Vec<(String, String)>;

/// A polars error on `path` as the crate's error naming the file.
pub(crate) fn pl(path: &Path, e: PolarsError) -> Error {
    Error::file(path.display(), format!("parquet: {e}"))
}

/// A named column from a vector (of f64, `Option<f64>`, &str, u32, …).
pub(crate) fn col<T, P>(name: &str, v: T) -> Column
where
    Series: NamedFrom<T, P>,
    P: ?Sized,
{
    Column::new(name.into(), v)
}

/// Writes `df` as Parquet with key-value metadata `meta`, atomically.
pub fn write_parquet(path: &Path, df: &mut DataFrame, meta: &[(String, String)]) -> Result<()> {
    write_atomic_with(path, |f| {
        ParquetWriter::new(f)
            .with_key_value_metadata(Some(KeyValueMetadata::from_static(meta.to_vec())))
            .finish(df)
            .map_err(|e| pl(path, e))?;
        Ok(())
    })
}

/// Writes a run's time series to `path` as Parquet (one column per series), atomically.
pub fn write_series(series: &crate::simulation::Series, path: &Path) -> Result<()> {
    let cols: Vec<Column> = series
        .columns
        .iter()
        .map(|(n, v)| Column::new(n.as_str().into(), v.as_slice()))
        .collect();
    let mut df = DataFrame::new(series.len(), cols)
        .map_err(|e| Error::numerical(format!("building the series frame: {e}")))?;
    write_parquet(path, &mut df, &[])
}

/// Reads a Parquet file into a DataFrame, with its key-value metadata.
pub fn read_parquet(path: &Path) -> Result<(DataFrame, Metadata)> {
    let f =
        File::open(path).map_err(|e| Error::file(path.display(), format!("cannot open: {e}")))?;
    let mut reader = ParquetReader::new(f);
    let kv = reader
        .get_metadata()
        .map_err(|e| pl(path, e))?
        .key_value_metadata()
        .clone()
        .unwrap_or_default()
        .into_iter()
        .filter_map(|kv| kv.value.map(|v| (kv.key, v)))
        .collect();
    let df = reader.finish().map_err(|e| pl(path, e))?;
    Ok((df, kv))
}

/// The value of `key` in key-value metadata.
pub fn metadata_value<'a>(meta: &'a [(String, String)], key: &str) -> Option<&'a str> {
    meta.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
}

/// Column `name` of `df` as f64 values (any numeric type is cast; null stays `None`), or an
/// error naming the file and the column.
pub(crate) fn f64_column(df: &DataFrame, name: &str, path: &Path) -> Result<Vec<Option<f64>>> {
    let bad = |e: PolarsError| Error::file(path.display(), format!("column `{name}`: {e}"));
    let c = df
        .column(name)
        .and_then(|c| c.cast(&DataType::Float64))
        .map_err(bad)?;
    Ok(c.f64().map_err(bad)?.iter().collect())
}

/// Column `name` of `df` as text (null stays `None`), or an error naming the file and column.
pub(crate) fn str_column(df: &DataFrame, name: &str, path: &Path) -> Result<Vec<Option<String>>> {
    let bad = |e: PolarsError| Error::file(path.display(), format!("column `{name}`: {e}"));
    let c = df
        .column(name)
        .and_then(|c| c.cast(&DataType::String))
        .map_err(bad)?;
    Ok(c.str()
        .map_err(bad)?
        .iter()
        .map(|s| s.map(str::to_string))
        .collect())
}

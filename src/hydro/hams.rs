//! HAMS runs written in WAMIT's numeric format (`Output/Wamit_format/*.1`, `.3`, `.hst`): what
//! their first column is. HAMS writes there the frequency variable its control file
//! `Input/ControlFile.in` asks for with `Output_frequency_type` — 1 the deep-water wave number,
//! 2 the finite-depth wave number, 3 the frequency, 4 the period (WAMIT's own), 5 the wave
//! length — so the same numbers read as periods are other frequencies (a wave number of
//! 0.75 rad/m read as a 0.75 s period is ω = 8.4 rad/s instead of 2.7 rad/s). The WAMIT
//! reader looks for the control file beside the numeric files and converts the column; a
//! HAMS output folder (`Wamit_format`) without one is refused, since nothing in the numeric
//! files tells a wave number from a period.
//!
//! ```no_run
//! use wecstudy::hydro::hams;
//! # fn main() -> wecstudy::Result<()> {
//! let stem = std::path::Path::new("hywind_spar/Output/Wamit_format/Buoy");
//! if let Some(ctl) = hams::control_for(stem)? {
//!     let period = ctl.period(0.75, 9.81)?;        // s, of the column value 0.75
//!     println!("{}: {:?}, T = {period:.3} s", ctl.file, ctl.column);
//! }
//! # Ok(()) }
//! ```

use std::path::{Path, PathBuf};

use crate::{Error, Result};

/// What the first column of HAMS's WAMIT-format output holds (`Output_frequency_type`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Column {
    /// 1: the deep-water wave number k∞ = ω²/g, rad/m.
    DeepWaveNumber,
    /// 2: the finite-depth wave number k, ω² = g k tanh(k h), rad/m.
    WaveNumber,
    /// 3: the wave frequency ω, rad/s.
    Frequency,
    /// 4: the wave period T, s (WAMIT's convention).
    Period,
    /// 5: the wave length λ = 2π/k, m.
    WaveLength,
}

/// The parts of a HAMS control file that say how to read its output.
#[derive(Debug, Clone, PartialEq)]
pub struct Control {
    /// The control file, for messages.
    pub file: String,
    /// The line of `Output_frequency_type`.
    pub line: usize,
    /// What the first column holds.
    pub column: Column,
    /// Water depth, m; `None` for deep water (HAMS writes `Waterdepth -1`).
    pub depth: Option<f64>,
    /// The line of `Waterdepth`.
    pub depth_line: usize,
}

impl Control {
    /// The period (s) of a first-column value `x`, with gravity `g`; WAMIT's special rows
    /// (−1: ω = 0, 0: ω = ∞), which HAMS writes in every convention, are returned unchanged.
    pub fn period(&self, x: f64, g: f64) -> Result<f64> {
        if x <= 0.0 {
            return Ok(x);
        }
        let tau = std::f64::consts::TAU;
        let omega = |k: f64| match self.depth {
            None => (g * k).sqrt(),
            Some(h) => (g * k * (k * h).tanh()).sqrt(),
        };
        let w = match self.column {
            Column::Period => return Ok(x),
            Column::Frequency => x,
            Column::DeepWaveNumber => (g * x).sqrt(),
            Column::WaveNumber => omega(x),
            Column::WaveLength => omega(tau / x),
        };
        if !(w.is_finite() && w > 0.0) {
            return Err(Error::parse(
                &self.file,
                self.line,
                format!("the first-column value {x} gives no wave frequency"),
            ));
        }
        Ok(tau / w)
    }
}

/// Parses the text of a HAMS `ControlFile.in` (`file` names it in errors).
pub fn parse_control(file: &str, text: &str) -> Result<Control> {
    let mut column = None;
    let mut depth = None;
    for (k, l) in text.lines().enumerate() {
        let line = k + 1;
        if l.contains("End HAMS Control file") {
            // What follows is HAMS's own help text (`Output_frequency_type options: …`).
            break;
        }
        let toks: Vec<&str> = l.split_whitespace().collect();
        match toks.as_slice() {
            ["Output_frequency_type", v, ..] => {
                let c = match *v {
                    "1" => Column::DeepWaveNumber,
                    "2" => Column::WaveNumber,
                    "3" => Column::Frequency,
                    "4" => Column::Period,
                    "5" => Column::WaveLength,
                    _ => {
                        return Err(Error::parse(
                            file,
                            line,
                            format!("Output_frequency_type `{v}`: expected 1 to 5"),
                        ));
                    }
                };
                column = Some((c, line));
            }
            ["Waterdepth", v, ..] => {
                let h = super::wamit::num(v, file, line, "the water depth")?;
                depth = Some((if h <= 0.0 { None } else { Some(h) }, line));
            }
            _ => {}
        }
    }
    let Some((column, line)) = column else {
        return Err(Error::file(
            file,
            "no `Output_frequency_type` line: not a HAMS control file, or truncated",
        ));
    };
    let Some((depth, depth_line)) = depth else {
        return Err(Error::file(
            file,
            "no `Waterdepth` line: not a HAMS control file, or truncated",
        ));
    };
    Ok(Control {
        file: file.to_string(),
        line,
        column,
        depth,
        depth_line,
    })
}

/// The control file of the HAMS run whose numeric files have the stem `stem`
/// (`…/Output/Wamit_format/Buoy`): `ControlFile.in` in the stem's folder or up to two above
/// it, directly or in an `Input` folder. `None` when there is none and the folder is not
/// HAMS's `Wamit_format` (then the files are WAMIT's own); an error when it is (see the
/// module docs).
pub fn control_for(stem: &Path) -> Result<Option<Control>> {
    let dir = stem.parent().unwrap_or(Path::new("."));
    let mut candidates: Vec<PathBuf> = Vec::new();
    for up in dir.ancestors().take(3) {
        candidates.push(up.join("ControlFile.in"));
        candidates.push(up.join("Input").join("ControlFile.in"));
    }
    if let Some(f) = candidates.iter().find(|p| p.is_file()) {
        let file = f.display().to_string();
        let text = std::fs::read_to_string(f)
            .map_err(|e| Error::file(&file, format!("cannot read: {e}")))?;
        return parse_control(&file, &text).map(Some);
    }
    let hams_folder = dir
        .file_name()
        .is_some_and(|n| n.eq_ignore_ascii_case("Wamit_format"));
    if hams_folder {
        return Err(Error::file(
            stem.display().to_string(),
            "HAMS output (a `Wamit_format` folder) without its `Input/ControlFile.in`: the \
             first column of these files is what `Output_frequency_type` says (a wave number, \
             a frequency or a period), and nothing in them tells which; put the run's control \
             file back beside its output",
        ));
    }
    Ok(None)
}

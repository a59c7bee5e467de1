//! The sweep's journal: one finished cell a line, appended and flushed as each cell ends,
//! so that an interrupted sweep resumes (`--resume`) without recomputing finished cells.
//!
//! ```no_run
//! use wecstudy::study::journal::Journal;
//! # fn demo(study: &wecstudy::study::Study) -> wecstudy::Result<()> {
//! let (finished, mut journal) = Journal::open("results/x/journal.tsv".as_ref(), &study.inputs, true)?;
//! println!("{} cells already done", finished.len());
//! # Ok(()) }
//! ```
//!
//! Format: a header `wecstudy-journal 8`, one `input <sha256> <path>` line per input file
//! (the study file and its BEM data, [`crate::study::provenance`]), then one record a line:
//! tab-separated fields, `END`, and a checksum (the first 16 hex digits of the SHA-256 of the
//! line before it). Numbers are written with Rust's shortest round-trip formatting, so a
//! resumed record is bit-identical to the one computed. A torn last line (killed mid-write)
//! is dropped; any other line that does not check (edited, damaged, a non-finite number, a
//! cell twice) is an error naming its line, and so is a journal of other input files (the
//! error names the file that changed).
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::study::grid::CellKey;
use crate::study::provenance::{Input, check_same, sha256_hex};
use crate::study::schema::GridKind;
use crate::study::sweep::{CellMetrics, CellRecord, Status};
use crate::{Error, Result};

const MAGIC: &str = "wecstudy-journal";
const VERSION: &str = "8";
/// Fields of a record, `END` included (the checksum follows).
const FIELDS: usize = 47;
/// Hex digits of the per-line checksum.
const CHECK: usize = 16;

/// An open journal, appending.
#[derive(Debug)]
pub struct Journal {
    path: PathBuf,
    file: std::fs::File,
}

fn esc(s: &str) -> String {
    s.replace('\\', "\\\\")
        .replace('\t', "\\t")
        .replace('\n', "\\n")
        .replace('\r', "\\r")
}

fn unesc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut it = s.chars();
    while let Some(c) = it.next() {
        if c == '\\' {
            match it.next() {
                Some('t') => out.push('\t'),
                Some('n') => out.push('\n'),
                Some('r') => out.push('\r'),
                Some(o) => out.push(o),
                None => {}
            }
        } else {
            out.push(c);
        }
    }
    out
}

fn opt<T: std::fmt::Display>(v: Option<T>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}

/// One record as a journal line (without the newline), checksum included.
pub fn encode(r: &CellRecord) -> String {
    let body = fields(r);
    let sum = &sha256_hex(body.as_bytes())[..CHECK];
    format!("{body}\t{sum}")
}

fn fields(r: &CellRecord) -> String {
    let m = r.metrics;
    let f: Vec<String> = vec![
        r.key.grid.to_string(),
        r.key.i_height.to_string(),
        r.key.i_period.to_string(),
        r.key.strategy.to_string(),
        r.key.i_seed.to_string(),
        esc(&r.grid),
        match r.wave_kind {
            GridKind::Regular => "regular".into(),
            GridKind::Irregular => "irregular".into(),
        },
        r.hs_m.to_string(),
        r.te_s.to_string(),
        r.tp_s.to_string(),
        esc(&r.strategy),
        opt(r.seed),
        r.duration_s.to_string(),
        opt(r.damping_n_s_per_m),
        opt(r.latch_threshold_m),
        opt(r.latch_duration_s),
        if m.is_some() { "1".into() } else { "0".into() },
        opt(m.map(|m| m.mean_power_mech_w)),
        opt(m.and_then(|m| m.mean_power_elec_w)),
        opt(m.map(|m| m.max_stroke_m)),
        opt(m.and_then(|m| m.max_wire_tension_n)),
        opt(m.map(|m| m.latched_fraction)),
        opt(m.and_then(|m| m.slack_fraction)),
        opt(m.map(|m| m.outside_validity_fraction)),
        opt(m.and_then(|m| m.threshold_used_m)),
        opt(m.map(|m| m.energy_residual)),
        r.wave_power_flux_w_per_m.to_string(),
        r.evaluations.to_string(),
        opt(r.on_bound),
        r.status.name().into(),
        esc(&r.message),
        opt(m.and_then(|m| m.radiation_limit_w)),
        opt(m.and_then(|m| m.stroke_limit_w)),
        opt(r.damping_on_bound),
        opt(r.control_on_bound),
        opt(m.and_then(|m| m.retightenings)),
        opt(m.and_then(|m| m.curtailed_energy)),
        opt(m.and_then(|m| m.time_at_speed_limit)),
        opt(m.and_then(|m| m.settled)),
        opt(m.map(|m| m.submerged_fraction)),
        opt(m.map(|m| m.emerged_fraction)),
        opt(m.and_then(|m| m.reentry_speed_m_per_s)),
        opt(m.and_then(|m| m.fit_power_error)),
        opt(m.and_then(|m| m.fit_error_omega_rad_s)),
        opt(m.and_then(|m| m.fit_flagged)),
        opt(r.horizon_s),
        "END".into(),
    ];
    debug_assert_eq!(f.len(), FIELDS);
    f.join("\t")
}

/// Parses a journal line; `None` for a torn, damaged or foreign line (wrong checksum, a
/// missing field, a number that is not finite).
pub fn decode(line: &str) -> Option<CellRecord> {
    let (body, sum) = line.rsplit_once('\t')?;
    if sum.len() != CHECK || sha256_hex(body.as_bytes())[..CHECK] != *sum {
        return None;
    }
    let f: Vec<&str> = body.split('\t').collect();
    if f.len() != FIELDS || f[FIELDS - 1] != "END" {
        return None;
    }
    let u = |s: &str| s.parse::<usize>().ok();
    let x = |s: &str| s.parse::<f64>().ok().filter(|v| v.is_finite());
    let ox = |s: &str| -> Option<Option<f64>> {
        if s.is_empty() {
            Some(None)
        } else {
            x(s).map(Some)
        }
    };
    let ou = |s: &str| -> Option<Option<u64>> {
        if s.is_empty() {
            Some(None)
        } else {
            s.parse::<u64>().ok().map(Some)
        }
    };
    let ob = |s: &str| -> Option<Option<bool>> {
        match s {
            "" => Some(None),
            "true" => Some(Some(true)),
            "false" => Some(Some(false)),
            _ => None,
        }
    };
    let has_metrics = f[16] == "1";
    let metrics = if has_metrics {
        Some(CellMetrics {
            mean_power_mech_w: x(f[17])?,
            mean_power_elec_w: ox(f[18])?,
            max_stroke_m: x(f[19])?,
            max_wire_tension_n: ox(f[20])?,
            latched_fraction: x(f[21])?,
            slack_fraction: ox(f[22])?,
            retightenings: ou(f[35])?,
            curtailed_energy: ox(f[36])?,
            time_at_speed_limit: ox(f[37])?,
            settled: ob(f[38])?,
            outside_validity_fraction: x(f[23])?,
            threshold_used_m: ox(f[24])?,
            energy_residual: x(f[25])?,
            radiation_limit_w: ox(f[31])?,
            stroke_limit_w: ox(f[32])?,
            submerged_fraction: x(f[39])?,
            emerged_fraction: x(f[40])?,
            reentry_speed_m_per_s: ox(f[41])?,
            fit_power_error: ox(f[42])?,
            fit_error_omega_rad_s: ox(f[43])?,
            fit_flagged: ob(f[44])?,
        })
    } else {
        None
    };
    Some(CellRecord {
        key: CellKey {
            grid: u(f[0])?,
            i_height: u(f[1])?,
            i_period: u(f[2])?,
            strategy: u(f[3])?,
            i_seed: u(f[4])?,
        },
        grid: unesc(f[5]),
        wave_kind: match f[6] {
            "regular" => GridKind::Regular,
            "irregular" => GridKind::Irregular,
            _ => return None,
        },
        hs_m: x(f[7])?,
        te_s: x(f[8])?,
        tp_s: x(f[9])?,
        strategy: unesc(f[10]),
        seed: if f[11].is_empty() {
            None
        } else {
            Some(f[11].parse().ok()?)
        },
        duration_s: x(f[12])?,
        damping_n_s_per_m: ox(f[13])?,
        latch_threshold_m: ox(f[14])?,
        latch_duration_s: ox(f[15])?,
        horizon_s: ox(f[45])?,
        metrics,
        wave_power_flux_w_per_m: x(f[26])?,
        evaluations: u(f[27])?,
        on_bound: ob(f[28])?,
        damping_on_bound: ob(f[33])?,
        control_on_bound: ob(f[34])?,
        status: Status::parse(f[29])?,
        message: unesc(f[30]),
    })
}

impl Journal {
    /// Opens the journal at `path` for a study reading `inputs`. With `resume`, returns the
    /// records already in it (an error if its inputs differ, naming the file that changed, or
    /// if a line does not check); without, starts it afresh.
    pub fn open(
        path: &Path,
        inputs: &[Input],
        resume: bool,
    ) -> Result<(BTreeMap<CellKey, CellRecord>, Journal)> {
        let name = path.display().to_string();
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)
                .map_err(|e| Error::file(dir.display(), format!("cannot create: {e}")))?;
        }
        let mut header = format!("{MAGIC} {VERSION}\n");
        for i in inputs {
            header.push_str(&format!("input\t{}\t{}\n", i.sha256, esc(&i.path)));
        }
        let mut done = BTreeMap::new();
        let mut keep = header.clone();
        // The journal is rewritten and appended to: never through a link.
        crate::atomic::refuse_link(path, "journal")?;
        if resume && path.exists() {
            let text = std::fs::read_to_string(path)
                .map_err(|e| Error::file(&name, format!("cannot read: {e}")))?;
            let mut lines = text.lines().enumerate().peekable();
            match lines.next() {
                Some((_, h)) if h == format!("{MAGIC} {VERSION}") => {}
                Some((_, h)) if h.starts_with(MAGIC) => {
                    return Err(Error::parse(
                        &name,
                        1,
                        format!(
                            "a journal of another version (`{h}`, this is {VERSION}): remove it or run without --resume"
                        ),
                    ));
                }
                _ => return Err(Error::parse(&name, 1, "not a wecstudy journal")),
            }
            let mut recorded = Vec::new();
            while let Some((_, l)) = lines.next_if(|(_, l)| l.starts_with("input\t")) {
                let mut it = l.splitn(3, '\t').skip(1);
                if let (Some(h), Some(p)) = (it.next(), it.next()) {
                    recorded.push(Input {
                        sha256: h.to_string(),
                        path: unesc(p),
                    });
                }
            }
            check_same(&recorded, inputs, &format!("the journal {name}"))?;
            // A record is kept only when its line ended with a newline (fully written).
            let n = text.lines().count();
            let complete = if text.ends_with('\n') { n } else { n - 1 };
            let mut first_line: BTreeMap<CellKey, usize> = BTreeMap::new();
            for (k, line) in lines.take_while(|(k, _)| *k < complete) {
                let Some(r) = decode(line) else {
                    return Err(Error::parse(
                        &name,
                        k + 1,
                        "a record that does not check (wrong checksum, a missing field or a \
                         number that is not finite): the journal was edited or damaged; delete \
                         this line (its cell is then recomputed) or run without --resume",
                    ));
                };
                if let Some(first) = first_line.insert(r.key, k + 1) {
                    return Err(Error::parse(
                        &name,
                        k + 1,
                        format!(
                            "cell ({}) is recorded a second time (first on line {first}): the \
                             journal was edited or two runs wrote it; run without --resume",
                            r.key
                        ),
                    ));
                }
                keep.push_str(line);
                keep.push('\n');
                done.insert(r.key, r);
            }
        }
        // Rewrite the clean part (drops a torn tail), then append.
        crate::atomic::write_atomic(path, keep.as_bytes())?;
        let file = crate::atomic::open_no_follow(
            std::fs::OpenOptions::new().append(true),
            path,
            "journal",
        )?;
        Ok((
            done,
            Journal {
                path: path.to_path_buf(),
                file,
            },
        ))
    }

    /// Appends one finished cell and flushes it to the file.
    pub fn append(&mut self, r: &CellRecord) -> Result<()> {
        let mut line = encode(r);
        line.push('\n');
        self.file
            .write_all(line.as_bytes())
            .and_then(|_| self.file.flush())
            .map_err(|e| Error::file(self.path.display(), format!("cannot append: {e}")))
    }
}

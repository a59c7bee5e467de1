//! The run's provenance written into every Parquet file of a study: tool version, git
//! commit when known, the study file's and inputs' SHA-256, tolerances, seeds, spectrum,
//! duration, objective and start time.
//!
//! ```no_run
//! # fn demo(study: &wecstudy::study::Study) {
//! let meta = wecstudy::output::metadata::study_metadata(study, "2026-12-14T05:00:00Z", None);
//! assert!(meta.iter().any(|(k, _)| k == "wecstudy.study_sha256"));
//! # }
//! ```

use crate::study::Study;

/// The commit of the source tree this binary was built from, when it is a git checkout.
pub fn git_commit() -> Option<String> {
    let out = std::process::Command::new("git")
        .args(["-C", env!("CARGO_MANIFEST_DIR"), "rev-parse", "HEAD"])
        .stderr(std::process::Stdio::null())
        .output()
        .ok()?;
    let s = String::from_utf8(out.stdout).ok()?.trim().to_string();
    (out.status.success() && !s.is_empty()).then_some(s)
}

/// The current UTC time, ISO 8601.
pub fn now_utc() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    iso_utc(secs)
}

/// UTC time `secs` after the Unix epoch as `YYYY-MM-DDThh:mm:ssZ`.
pub fn iso_utc(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    // Civil from days (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

/// The run's metadata: written into every Parquet file of the study.
pub fn study_metadata(
    study: &Study,
    started: &str,
    git_commit: Option<&str>,
) -> Vec<(String, String)> {
    let seeds: Vec<String> = study.seeds.iter().map(|s| s.to_string()).collect();
    vec![
        ("wecstudy.version".into(), env!("CARGO_PKG_VERSION").into()),
        (
            "wecstudy.git_commit".into(),
            git_commit.unwrap_or("unknown").into(),
        ),
        ("wecstudy.study_name".into(), study.name.clone()),
        ("wecstudy.study_file".into(), study.file.clone()),
        ("wecstudy.study_sha256".into(), study.hash.clone()),
        (
            "wecstudy.inputs".into(),
            crate::study::provenance::Input::format_list(&study.inputs),
        ),
        ("wecstudy.started_utc".into(), started.into()),
        ("wecstudy.objective".into(), study.objective.name().into()),
        (
            "wecstudy.hydrostatics".into(),
            study.device.hydrostatics.name().into(),
        ),
        (
            "wecstudy.hydrostatics_evaluation".into(),
            match study.device.hydrostatics {
                crate::simulation::hull::Hydrostatics::Linear => "none".into(),
                crate::simulation::hull::Hydrostatics::Nonlinear => study
                    .device
                    .hull
                    .evaluation()
                    .map(|e| e.name())
                    .unwrap_or("invalid")
                    .into(),
            },
        ),
        ("wecstudy.rtol".into(), study.simulation.rtol.to_string()),
        ("wecstudy.atol".into(), study.simulation.atol.to_string()),
        ("wecstudy.seeds".into(), seeds.join(",")),
        ("wecstudy.spectrum".into(), study.spectrum.describe()),
        ("wecstudy.te_over_tp".into(), study.te_over_tp.to_string()),
        (
            "wecstudy.duration_s".into(),
            study.simulation.duration_s.to_string(),
        ),
        (
            "wecstudy.ramp_s".into(),
            study.simulation.ramp_s.to_string(),
        ),
        (
            "wecstudy.transient_s".into(),
            study.simulation.transient_s.to_string(),
        ),
        (
            "wecstudy.wave_components".into(),
            study
                .simulation
                .wave_components
                .map_or("auto (record does not repeat)".to_string(), |n| {
                    n.to_string()
                }),
        ),
    ]
}

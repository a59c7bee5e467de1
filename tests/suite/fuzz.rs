//! Fuzzing the readers with mutations of real inputs: the shared WAMIT and Capytaine files
//! through `HydroData::load` (the public entry point, whatever reader sits behind it), and the
//! shipped study files through `Study::parse`. Each mutant is truncated, has bytes flipped,
//! a number edited (NaN, ∞, a sign, a power of ten, cut digits, 1e4 / 1e8 / 1e300), a
//! frequency edited (the first column of a line: ω or a period made absurd), a declared size
//! raised (a NetCDF dimension or an HDF5 extent declared 10⁷ or more, the data unchanged), or
//! lines deleted or duplicated; and every reader is given a FIFO and `/dev/zero`. A reader must then return within a time limit, without panicking, either data
//! or an error that says where the problem is (it names the file, or the field).
//!
//! The cases are seeded (a failure prints the seed and the mutation, and is reproduced by
//! `WECSTUDY_FUZZ_SEED`). `cargo test` runs a few per input (seconds); a longer run:
//! `WECSTUDY_FUZZ_CASES=2000 cargo test --release --test suite fuzz:: -- --nocapture`.

use crate::common;

use std::panic::AssertUnwindSafe;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wecstudy::hydro::{HydroData, LoadOptions};
use wecstudy::study::Study;

/// Cases per input in a plain `cargo test`.
const DEFAULT_CASES: usize = 6;
/// Each case must end within this (debug build, two cores shared: a healthy load of the
/// largest file takes well under a second).
const TIME_LIMIT: Duration = Duration::from_secs(20);

fn cases() -> usize {
    std::env::var("WECSTUDY_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(DEFAULT_CASES)
}

fn base_seed() -> u64 {
    std::env::var("WECSTUDY_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0x5eed)
}

/// One mutation of `bytes`, with a description of what was done.
fn mutate(bytes: &[u8], rng: &mut ChaCha8Rng) -> (Vec<u8>, String) {
    let mut b = bytes.to_vec();
    let n = b.len().max(1);
    match rng.random_range(0..8u32) {
        6 => frequency_edit(&b, rng),
        7 => declared_size(&b, rng),
        0 => {
            let at = rng.random_range(0..n);
            b.truncate(at);
            (b, format!("truncated at byte {at} of {n}"))
        }
        1 => {
            let k = rng.random_range(1..=8usize);
            let mut at = Vec::new();
            for _ in 0..k {
                let i = rng.random_range(0..n);
                if i < b.len() {
                    b[i] ^= 1 << rng.random_range(0..8u32);
                    at.push(i);
                }
            }
            (b, format!("bits flipped at bytes {at:?}"))
        }
        2 | 3 => number_edit(&b, rng),
        4 => {
            let mut lines = split_lines(&b);
            if lines.is_empty() {
                return (b, "nothing to delete".into());
            }
            let i = rng.random_range(0..lines.len());
            let k = rng.random_range(1..=3usize).min(lines.len() - i);
            lines.drain(i..i + k);
            (
                lines.concat(),
                format!("lines {}..{} deleted", i + 1, i + k),
            )
        }
        _ => {
            let mut lines = split_lines(&b);
            if lines.is_empty() {
                return (b, "nothing to duplicate".into());
            }
            let i = rng.random_range(0..lines.len());
            let j = rng.random_range(0..lines.len());
            let l = lines[i].clone();
            lines.insert(j, l);
            (
                lines.concat(),
                format!("line {} duplicated before line {}", i + 1, j + 1),
            )
        }
    }
}

/// The lines of `b`, each with its `\n` (bytes: binary files are cut the same way).
fn split_lines(b: &[u8]) -> Vec<Vec<u8>> {
    b.split_inclusive(|&c| c == b'\n')
        .map(<[u8]>::to_vec)
        .collect()
}

/// Replaces one number of a text file (binary files get a flipped byte instead).
fn number_edit(b: &[u8], rng: &mut ChaCha8Rng) -> (Vec<u8>, String) {
    let Ok(text) = std::str::from_utf8(b) else {
        let mut b = b.to_vec();
        let i = rng.random_range(0..b.len().max(1));
        if i < b.len() {
            b[i] = rng.random();
        }
        return (b, format!("byte {i} replaced (binary file)"));
    };
    // Spans of number-like tokens.
    let mut spans = Vec::new();
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i].is_ascii_digit() {
            let start = i;
            while i < bytes.len()
                && (bytes[i].is_ascii_alphanumeric() || matches!(bytes[i], b'.' | b'+' | b'-'))
            {
                i += 1;
            }
            spans.push(start..i);
        } else {
            i += 1;
        }
    }
    if spans.is_empty() {
        return (b.to_vec(), "no number to edit".into());
    }
    let s = spans[rng.random_range(0..spans.len())].clone();
    let old = &text[s.clone()];
    let new = match rng.random_range(0..10u32) {
        7 => "1e4".to_string(),
        8 => "1e8".to_string(),
        9 => "1e300".to_string(),
        0 => "NaN".to_string(),
        1 => "inf".to_string(),
        2 => format!("-{old}"),
        3 => format!("{old}e30"),
        4 => old[..old.len() / 2].to_string(),
        5 => "0".to_string(),
        _ => "1e999".to_string(),
    };
    let out = format!("{}{new}{}", &text[..s.start], &text[s.end..]);
    let line = text[..s.start].matches('\n').count() + 1;
    (out.into_bytes(), format!("line {line}: `{old}` → `{new}`"))
}

/// Replaces the first number of a random line (the frequency, or WAMIT's period, in the
/// readers' tables) by an absurd one; binary files get a declared size raised instead.
fn frequency_edit(b: &[u8], rng: &mut ChaCha8Rng) -> (Vec<u8>, String) {
    let Ok(text) = std::str::from_utf8(b) else {
        return declared_size(b, rng);
    };
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let numbered: Vec<usize> = (0..lines.len())
        .filter(|&i| {
            lines[i]
                .split_whitespace()
                .next()
                .is_some_and(|t| t.parse::<f64>().is_ok())
        })
        .collect();
    if numbered.is_empty() {
        return (b.to_vec(), "no line starting with a number".into());
    }
    let i = numbered[rng.random_range(0..numbered.len())];
    let old = lines[i].split_whitespace().next().unwrap_or_default();
    let new = ["1e4", "1e8", "1e300", "6.283185E-300", "1e-8", "0", "-8.4"][rng.random_range(0..7)];
    let mut out: String = lines[..i].concat();
    out.push_str(&lines[i].replacen(old, new, 1));
    out.push_str(&lines[i + 1..].concat());
    (
        out.into_bytes(),
        format!("line {}: first number `{old}` → `{new}`", i + 1),
    )
}

/// Raises one declared size of a NetCDF file, its data left as they are: a NetCDF-3
/// dimension's length in the header (4 bytes, big endian), or an HDF5 dataspace extent
/// (`declare_extent`, with the headers' checksums made good). Text files are left alone.
fn declared_size(b: &[u8], rng: &mut ChaCha8Rng) -> (Vec<u8>, String) {
    let sizes: Vec<u64> = netcdf_reader::NcFile::from_bytes(b)
        .ok()
        .and_then(|nc| {
            nc.dimensions()
                .ok()
                .map(|d| d.iter().map(|d| d.size).collect::<Vec<u64>>())
        })
        .unwrap_or_default()
        .into_iter()
        .filter(|&s| s >= 2)
        .collect();
    if sizes.is_empty() {
        return (b.to_vec(), "no declared size to raise".into());
    }
    let from = sizes[rng.random_range(0..sizes.len())];
    let to = [10_000_000u64, 1 << 31, u32::MAX as u64][rng.random_range(0..3)];
    let what = format!("a declared size {from} → {to}");
    if b.starts_with(b"\x89HDF") {
        return (crate::reliability_data::declare_extent(b, from, to), what);
    }
    let mut out = b.to_vec();
    let head = out.len().min(8192);
    let pat = (from as u32).to_be_bytes();
    match out[..head].windows(4).position(|w| w == pat) {
        Some(i) => {
            out[i..i + 4].copy_from_slice(&(to as u32).to_be_bytes());
            (out, format!("{what} at byte {i}"))
        }
        None => (out, "no declared size found in the header".into()),
    }
}

/// Runs `f` on another thread; `Err` for a panic or when it exceeds [`TIME_LIMIT`].
fn bounded<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> Result<T, String> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let r = std::panic::catch_unwind(AssertUnwindSafe(f));
        let _ = tx.send(r);
    });
    match rx.recv_timeout(TIME_LIMIT) {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(p)) => Err(format!(
            "panicked: {}",
            p.downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default()
        )),
        Err(_) => Err(format!("did not return within {TIME_LIMIT:?} (hang)")),
    }
}

/// Whether an error message says where the problem is: a file it names, or a field.
fn is_clear(msg: &str, names: &[String]) -> bool {
    let names_a_place = names.iter().any(|n| msg.contains(n.as_str()))
        || msg.starts_with("invalid `")
        || msg.starts_with("numerical failure: ");
    // Debug output of a library error is not a message for a person.
    let raw_debug =
        msg.contains("{ ") && msg.contains(" }") && msg.contains(": ") && msg.contains("Error");
    names_a_place && !raw_debug && msg.len() < 2000
}

struct Tally {
    accepted: usize,
    rejected: usize,
    slowest: Duration,
}

/// Fuzzes a dataset made of `files` (copied into a temp folder, one mutated per case), loaded
/// through `HydroData::load(<folder>/<entry>)`; with `require_clear`, every error must say
/// where the problem is (else only: no panic, no hang).
fn fuzz_hydro(name: &str, files: &[PathBuf], entry: &str, require_clear: bool) -> Tally {
    let dir = common::temp_dir(&format!("fuzz-{name}-{require_clear}"));
    let originals: Vec<(String, Vec<u8>)> = files
        .iter()
        .map(|f| {
            (
                f.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(f).unwrap(),
            )
        })
        .collect();
    let mut t = Tally {
        accepted: 0,
        rejected: 0,
        slowest: Duration::ZERO,
    };
    for case in 0..cases() {
        let seed = base_seed() ^ (case as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ hash(name);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let k = rng.random_range(0..originals.len());
        for (n, b) in &originals {
            std::fs::write(dir.join(n), b).unwrap();
        }
        let (bytes, what) = mutate(&originals[k].1, &mut rng);
        std::fs::write(dir.join(&originals[k].0), &bytes).unwrap();
        let path = dir.join(entry).display().to_string();
        let t0 = Instant::now();
        let p = path.clone();
        let r = bounded(move || HydroData::load(&p, &LoadOptions::default()).map(|h| h.n_dofs()));
        t.slowest = t.slowest.max(t0.elapsed());
        let ctx = format!(
            "{name} case {case} (seed {seed}): {} {what}",
            originals[k].0
        );
        match r {
            Err(e) => panic!("{ctx}: {e}"),
            Ok(Ok(_)) => t.accepted += 1,
            Ok(Err(e)) => {
                let msg = e.to_string();
                let names: Vec<String> = originals.iter().map(|(n, _)| n.clone()).collect();
                if require_clear {
                    assert!(is_clear(&msg, &names), "{ctx}: unclear error: {msg}");
                }
                t.rejected += 1;
            }
        }
    }
    eprintln!(
        "fuzz {name}: {} cases, {} accepted, {} rejected with a clear error, slowest {:.2?}",
        t.accepted + t.rejected,
        t.accepted,
        t.rejected,
        t.slowest
    );
    t
}

fn hash(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
    })
}

fn shared(rel: &str) -> Option<PathBuf> {
    common::shared_data().map(|d| d.join(rel))
}

#[test]
fn mutated_wamit_numeric_files_load_or_fail_clearly_in_bounded_time() {
    let Some(d) = shared("wamit/sphere_r5_h50") else {
        return;
    };
    let files: Vec<PathBuf> = ["sphere.1", "sphere.3", "sphere.hst"]
        .iter()
        .map(|f| d.join(f))
        .collect();
    let t = fuzz_hydro("wamit-numeric", &files, "sphere", true);
    assert!(
        t.rejected > 0 || cases() < 3,
        "no mutation was rejected: the harness is not biting"
    );
}

#[test]
fn mutated_wamit_out_reports_load_or_fail_clearly_in_bounded_time() {
    let Some(d) = shared("wamit/cylinder") else {
        return;
    };
    fuzz_hydro("wamit-out", &[d.join("cyl.out")], "cyl.out", true);
}

fn fuzz_capytaine(require_clear: bool) {
    let Some(d) = shared("capytaine") else { return };
    fuzz_hydro(
        "capytaine-nc3",
        &[d.join("sphere_r5_h50/sphere_hydrodynamics.nc")],
        "sphere_hydrodynamics.nc",
        require_clear,
    );
    fuzz_hydro(
        "capytaine-nc4",
        &[d.join("cylinder_netcdf4/cylinder_hydrodynamics.nc")],
        "cylinder_hydrodynamics.nc",
        require_clear,
    );
}

#[test]
fn mutated_capytaine_datasets_neither_panic_nor_hang() {
    fuzz_capytaine(false);
}

#[test]
fn mutated_capytaine_datasets_load_or_fail_clearly_in_bounded_time() {
    fuzz_capytaine(true);
}

#[test]
fn mutated_study_files_validate_or_fail_clearly_in_bounded_time() {
    let studies = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&studies)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    let (mut accepted, mut rejected) = (0, 0);
    for f in &files {
        let text = std::fs::read(f).unwrap();
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        for case in 0..cases() * 4 {
            let seed =
                base_seed() ^ (case as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ hash(&name);
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let (bytes, what) = mutate(&text, &mut rng);
            let file = f.display().to_string();
            let r = bounded(move || {
                let text = String::from_utf8_lossy(&bytes).into_owned();
                Study::parse(&text, &file).map(|s| s.cells().len())
            });
            let ctx = format!("{name} case {case} (seed {seed}): {what}");
            match r {
                Err(e) => panic!("{ctx}: {e}"),
                Ok(Ok(_)) => accepted += 1,
                Ok(Err(e)) => {
                    let msg = e.to_string();
                    assert!(
                        is_clear(&msg, std::slice::from_ref(&name)),
                        "{ctx}: unclear error: {msg}"
                    );
                    rejected += 1;
                }
            }
        }
    }
    eprintln!(
        "fuzz studies: {} cases, {accepted} accepted, {rejected} rejected with a clear error",
        accepted + rejected
    );
    assert!(
        rejected > 0,
        "no mutation was rejected: the harness is not biting"
    );
}

#[test]
fn every_reader_refuses_a_fifo_or_dev_zero_in_bounded_time() {
    let Some(d) = common::shared_data() else {
        return;
    };
    // Each reader's entry point, then the file in it replaced by a FIFO or a link to /dev/zero
    // (the old readers blocked on the first and read the second until the memory ran out).
    let cases: [(&str, &[&str], &str); 5] = [
        (
            "wamit/sphere_r5_h50",
            &["sphere.1", "sphere.3", "sphere.hst"],
            "sphere",
        ),
        ("wamit/cylinder", &["cyl.out"], "cyl.out"),
        (
            "capytaine/sphere_r5_h50",
            &["sphere_hydrodynamics.nc"],
            "sphere_hydrodynamics.nc",
        ),
        ("aqwa/sphere", &["sphere.AH1"], "sphere.AH1"),
        ("nemoh/v2.3/sphere", &[], "."),
    ];
    let mut n = 0;
    let t0 = Instant::now();
    for (folder, files, entry) in cases {
        let targets: Vec<String> = if files.is_empty() {
            ["Nemoh.cal", "Results/RadiationCoefficients.tec"]
                .map(String::from)
                .to_vec()
        } else {
            files.iter().map(|s| s.to_string()).collect()
        };
        for target in &targets {
            for special in ["fifo", "zero"] {
                let dir = common::temp_dir(&format!("fuzz-special-{n}"));
                n += 1;
                let src = d.join(folder);
                let ok = std::process::Command::new("cp")
                    .arg("-r")
                    .arg(format!("{}/.", src.display()))
                    .arg(&dir)
                    .status()
                    .unwrap()
                    .success();
                assert!(ok);
                let _ = std::process::Command::new("chmod")
                    .args(["-R", "u+w"])
                    .arg(&dir)
                    .status();
                let f = dir.join(target);
                std::fs::remove_file(&f).unwrap();
                if special == "fifo" {
                    assert!(
                        std::process::Command::new("mkfifo")
                            .arg(&f)
                            .status()
                            .unwrap()
                            .success()
                    );
                } else {
                    std::os::unix::fs::symlink("/dev/zero", &f).unwrap();
                }
                let path = dir.join(entry).display().to_string();
                let r = bounded(move || {
                    HydroData::load(&path, &LoadOptions::default()).map(|h| h.n_dofs())
                });
                let ctx = format!("{folder}/{target} as a {special}");
                match r {
                    Err(e) => panic!("{ctx}: {e}"),
                    Ok(Ok(_)) => panic!("{ctx}: accepted"),
                    Ok(Err(e)) => {
                        let msg = e.to_string();
                        // Refused as such, or (NEMOH, which looks its files up by type) as a
                        // file that is not there, by name.
                        let name = target.rsplit('/').next().unwrap_or(target);
                        assert!(
                            msg.contains("not a regular file") || msg.contains(name),
                            "{ctx}: {msg}"
                        );
                    }
                }
            }
        }
    }
    eprintln!(
        "fuzz special files: {n} cases refused in {:.2?}",
        t0.elapsed()
    );
}

//! Reliability, round 3 (issue 26), the BEM data: negative radiation damping in real BEM
//! output never fails a sweep's cells, frequencies and declared sizes are bounded at load,
//! what a file does not state is said, and a file cut inside its last number is refused.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use wecstudy::hydro::{Dof, HydroData, LoadOptions};
use wecstudy::study::bounds::PowerBounds;
use wecstudy::waves::WaveComponents;

const BIN: &str = env!("CARGO_BIN_EXE_wecstudy");

/// The shared datasets: path, displaced mass (kg), and a sea state (Hs, Te) and a damping
/// (N·s/m) in the body's scale (the 10 m sphere, the 0.24 m³ cylinder).
const DATASETS: [(&str, f64, f64, f64, f64); 10] = [
    ("wamit/sphere_r5_h50/sphere.out", 267_897.0, 1.0, 6.0, 1e5),
    ("wamit/cylinder/cyl.out", 248.0, 0.05, 2.0, 200.0),
    (
        "capytaine/sphere_r5_h50/sphere_hydrodynamics.nc",
        261_364.0,
        1.0,
        6.0,
        1e5,
    ),
    (
        "capytaine/cylinder/cylinder_hydrodynamics.nc",
        242.0,
        0.05,
        2.0,
        200.0,
    ),
    (
        "capytaine/cylinder_netcdf4/cylinder_hydrodynamics.nc",
        242.0,
        0.05,
        2.0,
        200.0,
    ),
    ("nemoh/v2.3/sphere", 261_364.0, 1.0, 6.0, 1e5),
    ("nemoh/v2.3/cylinder", 242.0, 0.05, 2.0, 200.0),
    ("nemoh/v3.0.2/cylinder", 242.0, 0.05, 2.0, 200.0),
    ("aqwa/sphere/sphere.AH1", 267_074.0, 1.0, 6.0, 1e5),
    ("aqwa/cylinder/cylinder.AH1", 248.0, 0.05, 2.0, 200.0),
];

/// A one-cell study of `hydro` (heave only) in `dir`, named `name`.
fn one_cell_study(
    dir: &Path,
    name: &str,
    hydro: &str,
    m: f64,
    hs: f64,
    te: f64,
    b: f64,
) -> PathBuf {
    let f = dir.join(format!("{name}.toml"));
    std::fs::write(
        &f,
        format!(
            "[study]\nname = \"{name}\"\noutput_dir = \"{out}\"\ncharacteristic_width_m = 1.0\n\
             [device]\nhydro = \"{hydro}\"\ndofs = [\"heave\"]\nmass_kg = {m}\n\
             [simulation]\nduration_s = 200.0\nramp_s = 20.0\ntransient_s = 50.0\n\
             [waves]\nseeds = [1]\n\
             [[grid]]\nname = \"g\"\nkind = \"irregular\"\nhs_m = [{hs}]\nte_s = [{te}]\n\
             [[strategy]]\nname = \"damping\"\nkind = \"linear_damping\"\ndamping_n_s_per_m = {b}\n",
            out = dir.join("results").display()
        ),
    )
    .unwrap();
    f
}

#[test]
fn a_sweep_on_every_shared_bem_dataset_runs_its_cell_despite_negative_damping() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let dir = common::temp_dir("rel3-datasets");
    let mut noted = Vec::new();
    for (i, (path, m, hs, te, b)) in DATASETS.iter().enumerate() {
        let name = format!("d{i}");
        let hydro = d.join(path).display().to_string();
        let f = one_cell_study(&dir, &name, &hydro, *m, *hs, *te, *b);
        let o = Command::new(BIN)
            .args(["sweep", &f.display().to_string(), "--quiet"])
            .output()
            .unwrap();
        let out = format!(
            "{}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        );
        // The cell is computed (exit 0: ok and not flagged), whatever the data's B33 does at
        // the record's highest components.
        assert_eq!(o.status.code(), Some(0), "{path}: {out}");
        assert!(out.contains("1 cells (0 failed)"), "{path}: {out}");
        let journal =
            std::fs::read_to_string(dir.join(format!("results/{name}/journal.tsv"))).unwrap();
        if journal.contains("radiation limit") {
            assert!(journal.contains("B33 ≤ 0"), "{path}: {journal}");
            noted.push(*path);
        }
    }
    eprintln!("radiation limit noted on: {noted:?}");
    // The five datasets of the issue have B33 < 0 within their records.
    for p in [
        "wamit/sphere_r5_h50/sphere.out",
        "nemoh/v2.3/sphere",
        "nemoh/v3.0.2/cylinder",
        "capytaine/cylinder_netcdf4/cylinder_hydrodynamics.nc",
        "aqwa/cylinder/cylinder.AH1",
    ] {
        assert!(noted.contains(&p), "{p} has no note: {noted:?}");
    }
}

fn sphere_heave() -> Option<HydroData> {
    let d = common::shared_data()?;
    let src = d
        .join("wamit/sphere_r5_h50/sphere.out")
        .display()
        .to_string();
    Some(
        HydroData::load(&src, &LoadOptions::default())
            .unwrap()
            .select_dofs(&[Dof::Heave])
            .unwrap(),
    )
}

fn record(omega: &[f64], amplitude: &[f64]) -> WaveComponents {
    WaveComponents {
        omega: omega.to_vec(),
        amplitude: amplitude.to_vec(),
        phase: vec![0.0; omega.len()],
    }
}

#[test]
fn the_radiation_limit_leaves_out_negative_damping_or_is_empty_with_its_reason() {
    let Some(h) = sphere_heave() else { return };
    let w_bad = 8.4; // B33 = −2 % of its peak in the WAMIT sphere's data
    assert!(h.damping_at(w_bad).unwrap()[(0, 0)] < 0.0);
    // A regular wave there: no bound exists, and the note says why.
    let b = PowerBounds::of_record(&h, &record(&[w_bad], &[0.5]), true)
        .unwrap()
        .unwrap();
    assert_eq!(b.radiation_limit_w, None);
    let note = b.note.unwrap();
    assert!(
        note.starts_with("no radiation limit") && note.contains("B33 ≤ 0"),
        "{note}"
    );
    // A record whose energy is at 1 rad/s with a trace at 8.4: the limit is the one of its
    // good component, to the bit, and the note says what it left out.
    let alone = PowerBounds::of_record(&h, &record(&[1.0], &[1.0]), false)
        .unwrap()
        .unwrap();
    assert_eq!(alone.note, None);
    let both = PowerBounds::of_record(&h, &record(&[1.0, w_bad], &[1.0, 1e-3]), false)
        .unwrap()
        .unwrap();
    assert_eq!(both.radiation_limit_w, alone.radiation_limit_w);
    let note = both.note.unwrap();
    assert!(note.starts_with("radiation limit leaves out"), "{note}");
    // The same trace carrying most of the energy: empty.
    let big = PowerBounds::of_record(&h, &record(&[1.0, w_bad], &[1.0, 1.0]), false)
        .unwrap()
        .unwrap();
    assert_eq!(big.radiation_limit_w, None, "{:?}", big.note);
}

/// The shared sphere's numeric files in `dir` with the last period (ω = 8.4 rad/s) replaced by
/// `per`; the stem.
fn sphere_with_last_period(dir: &Path, per: &str) -> Option<String> {
    let d = common::shared_data()?;
    std::fs::create_dir_all(dir).unwrap();
    for ext in ["1", "3", "hst"] {
        let text =
            std::fs::read_to_string(d.join(format!("wamit/sphere_r5_h50/sphere.{ext}"))).unwrap();
        std::fs::write(
            dir.join(format!("sphere.{ext}")),
            text.replace("  7.479981E-01", &format!("  {per}")),
        )
        .unwrap();
    }
    Some(dir.join("sphere").display().to_string())
}

/// Runs the binary with `args`; its exit code, output, and wall time.
fn run(args: &[&str], dir: &Path) -> (Option<i32>, String, Duration) {
    let t0 = Instant::now();
    let o = Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    (
        o.status.code(),
        format!(
            "{}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        ),
        t0.elapsed(),
    )
}

#[test]
fn an_absurd_frequency_is_refused_at_load_and_fit_simulate_and_sweep_stop_at_once() {
    let root = common::temp_dir("rel3-omega");
    // ω = 1e4, 1e8, 1e300 rad/s for 8.4 (periods 2π/ω).
    for (w, per) in [
        ("1e4", "6.283185E-04"),
        ("1e8", "6.283185E-08"),
        ("1e300", "6.283185E-300"),
    ] {
        let dir = root.join(w);
        let Some(stem) = sphere_with_last_period(&dir, per) else {
            return;
        };
        let e = HydroData::load(&stem, &LoadOptions::default())
            .map(|h| h.omega_range())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("not a wave frequency") && e.contains(&stem) && e.len() < 300,
            "ω = {w}: {e}"
        );
        std::fs::write(
            dir.join("s.toml"),
            "[study]\nname = \"s\"\noutput_dir = \"results\"\ncharacteristic_width_m = 10.0\n\
             [device]\nhydro = \"sphere\"\nmass_kg = 2.68e5\n\
             [simulation]\nduration_s = 60.0\nramp_s = 5.0\ntransient_s = 10.0\n\
             [waves]\nseeds = [1]\n\
             [[grid]]\nname = \"g\"\nkind = \"irregular\"\nhs_m = [1.0]\nte_s = [6.0]\n\
             [[strategy]]\nname = \"damping\"\nkind = \"linear_damping\"\ndamping_n_s_per_m = 1e5\n",
        )
        .unwrap();
        for args in [
            &["fit", "sphere"][..],
            &[
                "simulate",
                "s.toml",
                "--height",
                "1",
                "--period",
                "8",
                "--strategy",
                "linear_damping",
                "--param",
                "damping_n_s_per_m=1e5",
            ],
            &["sweep", "s.toml", "--quiet"],
        ] {
            let (code, out, t) = run(args, &dir);
            // An error (exit 1, not a panic's 101 or an abort's signal) naming the problem,
            // in well under the 20 s the issue measured.
            assert_eq!(code, Some(1), "ω = {w}, {args:?}: {out}");
            assert!(
                out.contains("not a wave frequency"),
                "ω = {w}, {args:?}: {out}"
            );
            assert!(t < Duration::from_secs(10), "ω = {w}, {args:?}: {t:?}");
        }
    }
}

/// Bob Jenkins' lookup3 `hashlittle`, the checksum of HDF5's version-2 object headers.
fn lookup3(k: &[u8]) -> u32 {
    let rot = |x: u32, r: u32| x.rotate_left(r);
    let word = |b: &[u8]| u32::from_le_bytes([b[0], b[1], b[2], b[3]]);
    let mut a = 0xdead_beefu32.wrapping_add(k.len() as u32);
    let (mut b, mut c) = (a, a);
    let mut rest = k;
    while rest.len() > 12 {
        a = a.wrapping_add(word(&rest[0..]));
        b = b.wrapping_add(word(&rest[4..]));
        c = c.wrapping_add(word(&rest[8..]));
        a = a.wrapping_sub(c) ^ rot(c, 4);
        c = c.wrapping_add(b);
        b = b.wrapping_sub(a) ^ rot(a, 6);
        a = a.wrapping_add(c);
        c = c.wrapping_sub(b) ^ rot(b, 8);
        b = b.wrapping_add(a);
        a = a.wrapping_sub(c) ^ rot(c, 16);
        c = c.wrapping_add(b);
        b = b.wrapping_sub(a) ^ rot(a, 19);
        a = a.wrapping_add(c);
        c = c.wrapping_sub(b) ^ rot(b, 4);
        b = b.wrapping_add(a);
        rest = &rest[12..];
    }
    if rest.is_empty() {
        return c;
    }
    let mut tail = [0u8; 12];
    tail[..rest.len()].copy_from_slice(rest);
    a = a.wrapping_add(word(&tail[0..]));
    b = b.wrapping_add(word(&tail[4..]));
    c = c.wrapping_add(word(&tail[8..]));
    c ^= b;
    c = c.wrapping_sub(rot(b, 14));
    a ^= c;
    a = a.wrapping_sub(rot(c, 11));
    b ^= a;
    b = b.wrapping_sub(rot(a, 25));
    c ^= b;
    c = c.wrapping_sub(rot(b, 16));
    a ^= c;
    a = a.wrapping_sub(rot(c, 4));
    b ^= a;
    b = b.wrapping_sub(rot(a, 14));
    c ^= b;
    c.wrapping_sub(rot(b, 24))
}

/// The HDF5 file `bytes` with every multi-dimensional dataspace extent `from` (8 bytes, little
/// endian, in a version-2 object header) declared `to`, the headers' checksums made good: the
/// data stay as they are, so the declared extent is sparse.
pub fn declare_extent(bytes: &[u8], from: u64, to: u64) -> Vec<u8> {
    let mut b = bytes.to_vec();
    let (pat, new) = (from.to_le_bytes(), to.to_le_bytes());
    let mut at = 0;
    while let Some(i) = b[at..]
        .windows(4)
        .position(|w| w == b"OHDR")
        .map(|i| i + at)
    {
        at = i + 4;
        let flags = b[i + 5];
        let mut p =
            i + 6 + if flags & 0x20 != 0 { 16 } else { 0 } + if flags & 0x10 != 0 { 4 } else { 0 };
        let width = [1usize, 2, 4, 8][(flags & 3) as usize];
        let mut size = [0u8; 8];
        size[..width].copy_from_slice(&b[p..p + width]);
        p += width;
        let end = p + u64::from_le_bytes(size) as usize;
        let mut touched = false;
        let mut j = p;
        while j + 16 <= end {
            // A 1-D extent is followed by its equal maximum (the coordinate `omega`): kept, so
            // that it still reads and the reader goes on to the variables.
            if b[j..j + 8] == pat && b[j + 8..j + 16] != pat && b[j - 8..j] != pat {
                b[j..j + 8].copy_from_slice(&new);
                touched = true;
                j += 8;
            } else {
                j += 1;
            }
        }
        if touched {
            let sum = lookup3(&b[i..end]);
            b[end..end + 4].copy_from_slice(&sum.to_le_bytes());
        }
    }
    b
}

/// Peak resident memory (VmHWM, kB) of the child `cmd`, polled from /proc while it runs; with
/// its exit code, output and wall time.
pub fn peak_rss(cmd: &mut Command) -> (Option<i32>, String, u64, Duration) {
    let t0 = Instant::now();
    let mut child = cmd
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let status = format!("/proc/{}/status", child.id());
    let mut peak = 0u64;
    // The output is read after the end: these runs print a few lines only.
    let code = loop {
        if let Ok(s) = std::fs::read_to_string(&status)
            && let Some(kb) = s
                .lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse::<u64>().ok())
        {
            peak = peak.max(kb);
        }
        if let Some(st) = child.try_wait().unwrap() {
            break st.code();
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let o = child.wait_with_output().unwrap();
    let out = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    (code, out, peak, t0.elapsed())
}

#[test]
fn a_netcdf4_declaring_ten_million_frequencies_is_refused_without_the_allocation() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let src = d.join("capytaine/cylinder_netcdf4/cylinder_hydrodynamics_zlib.nc");
    let bytes = std::fs::read(&src).unwrap();
    // Its 525 frequencies declared 10⁷ by the (chunked, compressed) variables: 2.9 GB decoded.
    let big = declare_extent(&bytes, 525, 10_000_000);
    assert_ne!(big, bytes, "no extent was found to declare");
    let dir = common::temp_dir("rel3-nc4-extent");
    let f = dir.join("big.nc");
    std::fs::write(&f, &big).unwrap();
    let (code, out, peak_kb, t) =
        peak_rss(Command::new(BIN).args(["hydro", &f.display().to_string()]));
    eprintln!(
        "hydro on a {}-byte file declaring 10^7 frequencies: exit {code:?}, peak {peak_kb} kB, {t:?}",
        big.len()
    );
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains("big.nc"), "{out}");
    // The old reader reached 5.6 GB and 55 s; the file could hold ~370 MB decoded at most.
    assert!(peak_kb < 400_000, "peak {peak_kb} kB: {out}");
    assert!(t < Duration::from_secs(10), "{t:?}");
}

#[test]
fn a_fifo_or_dev_zero_behind_a_bem_file_name_is_refused_at_once() {
    let dir = common::temp_dir("rel3-special");
    let fifo = dir.join("buoy.nc");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let fifo_ah1 = dir.join("buoy.AH1");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo_ah1)
            .status()
            .unwrap()
            .success()
    );
    std::os::unix::fs::symlink("/dev/zero", dir.join("zero.out")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", dir.join("zero.1")).unwrap();
    for name in ["buoy.nc", "buoy.AH1", "zero.out", "zero.1"] {
        let src = dir.join(name).display().to_string();
        // In a child process: the old readers blocked on the FIFO or read /dev/zero until the
        // memory ran out.
        let (code, out, peak_kb, t) = peak_rss(Command::new(BIN).args(["hydro", &src]));
        assert_eq!(code, Some(1), "{name}: {out}");
        assert!(
            out.contains("not a regular file") && out.contains(name),
            "{name}: {out}"
        );
        assert!(
            t < Duration::from_secs(5) && peak_kb < 100_000,
            "{name}: {t:?}, {peak_kb} kB"
        );
    }
    // A study naming one: refused at load (its inputs are hashed there), not read forever.
    let study = dir.join("s.toml");
    std::fs::write(&study, "[device]\nhydro = \"zero.out\"\n").unwrap();
    let (code, out, _, t) = peak_rss(Command::new(BIN).args([
        "simulate",
        &study.display().to_string(),
        "--height",
        "1",
        "--period",
        "8",
    ]));
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains("not a regular file"), "{out}");
    assert!(t < Duration::from_secs(5), "{t:?}");
}

/// A one-mode (heave) Capytaine NetCDF-3 dataset, with `rho` and `water_depth` or without.
fn capytaine_heave(path: &Path, with_constants: bool) {
    use netcdf3::{DataSet, DataType, FileWriter, Version};
    let omegas = [0.5, 1.0, 1.5, 2.0];
    let nw = omegas.len();
    let mut ds = DataSet::new();
    for (d, n) in [
        ("omega", nw),
        ("radiating_dof", 1),
        ("influenced_dof", 1),
        ("wave_direction", 1),
        ("complex", 2),
        ("string5", 5),
    ] {
        ds.add_fixed_dim(d, n).unwrap();
    }
    ds.add_var_f64("omega", &["omega"]).unwrap();
    ds.add_var_f64("wave_direction", &["wave_direction"])
        .unwrap();
    for v in ["radiating_dof", "influenced_dof"] {
        ds.add_var(v, &[v, "string5"], DataType::U8).unwrap();
    }
    for v in ["added_mass", "radiation_damping"] {
        ds.add_var_f64(v, &["omega", "radiating_dof", "influenced_dof"])
            .unwrap();
    }
    ds.add_var_f64(
        "excitation_force",
        &["omega", "wave_direction", "influenced_dof", "complex"],
    )
    .unwrap();
    ds.add_var_f64(
        "hydrostatic_stiffness",
        &["influenced_dof", "radiating_dof"],
    )
    .unwrap();
    let scalars: &[&str] = if with_constants {
        &["g", "rho", "water_depth"]
    } else {
        &["g"]
    };
    for s in scalars {
        ds.add_var_f64(s, &[] as &[&str]).unwrap();
    }
    let mut w = FileWriter::open(path).unwrap();
    w.set_def(&ds, Version::Offset64Bit, 0).unwrap();
    w.write_var_f64("omega", &omegas).unwrap();
    w.write_var_f64("wave_direction", &[0.0]).unwrap();
    w.write_var_u8("radiating_dof", b"Heave").unwrap();
    w.write_var_u8("influenced_dof", b"Heave").unwrap();
    w.write_var_f64("added_mass", &[2.0e5, 1.8e5, 1.7e5, 1.65e5])
        .unwrap();
    w.write_var_f64("radiation_damping", &[2.0e4, 4.0e4, 3.0e4, 1.5e4])
        .unwrap();
    let ex: Vec<f64> = omegas
        .iter()
        .flat_map(|w| [7.0e5 / (1.0 + w), -1.0e4])
        .collect();
    w.write_var_f64("excitation_force", &ex).unwrap();
    w.write_var_f64("hydrostatic_stiffness", &[7.9e5]).unwrap();
    w.write_var_f64("g", &[9.81]).unwrap();
    if with_constants {
        w.write_var_f64("rho", &[1000.0]).unwrap();
        w.write_var_f64("water_depth", &[50.0]).unwrap();
    }
    w.close().unwrap();
}

#[test]
fn a_capytaine_file_without_rho_or_depth_says_what_it_assumed() {
    let dir = common::temp_dir("rel3-capy-rho");
    let (without, with) = (dir.join("without.nc"), dir.join("with.nc"));
    capytaine_heave(&without, false);
    capytaine_heave(&with, true);
    let h = HydroData::load(&without.display().to_string(), &LoadOptions::default()).unwrap();
    assert_eq!((h.rho, h.depth), (1025.0, None));
    let warned = |h: &HydroData, what: &str| {
        h.checks
            .iter()
            .any(|c| !c.passed && !c.fatal && c.detail.contains(what))
    };
    assert!(
        warned(&h, "no `rho`") && warned(&h, "1025"),
        "{:?}",
        h.checks
    );
    assert!(
        warned(&h, "no `water_depth`") && warned(&h, "deep water"),
        "{:?}",
        h.checks
    );
    let h = HydroData::load(&with.display().to_string(), &LoadOptions::default()).unwrap();
    assert_eq!((h.rho, h.depth), (1000.0, Some(50.0)));
    assert!(!warned(&h, "no `rho`") && !warned(&h, "no `water_depth`"));
    // What `wecstudy hydro` prints.
    let (code, out, _) = run(&["hydro", &without.display().to_string()], &dir);
    assert_eq!(code, Some(0), "{out}");
    assert!(out.contains("1025 kg/m³ (not in the source"), "{out}");
    assert!(out.contains("deep water is assumed"), "{out}");
}

#[test]
fn a_nemoh_tec_cut_inside_its_last_number_is_refused() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let dir = common::temp_dir("rel3-nemoh-cut");
    let src = d.join("nemoh/v2.3/sphere");
    let run_dir = dir.join("sphere");
    assert!(
        Command::new("cp")
            .arg("-r")
            .arg(&src)
            .arg(&run_dir)
            .status()
            .unwrap()
            .success()
    );
    assert!(
        Command::new("chmod")
            .args(["-R", "u+w"])
            .arg(&run_dir)
            .status()
            .unwrap()
            .success()
    );
    let tec = run_dir.join("Results/RadiationCoefficients.tec");
    let text = std::fs::read_to_string(&tec).unwrap();
    // `0.1194817E-04\n` cut to `0.11`: still a number, a wrong one.
    let cut = &text[..text.trim_end().len() - 9];
    assert!(cut.ends_with("0.11"), "{}", &cut[cut.len() - 20..]);
    std::fs::write(&tec, cut).unwrap();
    let e = HydroData::load(&run_dir.display().to_string(), &LoadOptions::default())
        .map(|h| h.n_dofs())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("RadiationCoefficients.tec") && e.contains("cut short"),
        "{e}"
    );
}

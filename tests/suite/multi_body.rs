//! One body out of a multi-body NEMOH run, AQWA database and Capytaine dataset (`device.body`),
//! and the WAMIT `.3fk` of a chosen body. No multi-body file of these formats is in
//! `../shared/data`: the tests write two-body files in each format from a single-body file's
//! numbers — body 1 the file's own values, body 2 twice them, and the couplings between them
//! `COUPLING` times body 1's (or zero) — into a temporary folder, never into the repository.
//! Each body read back must be that body's single-body data (the coupling dropped), the note
//! must state the coupling dropped, and a multi-body file read without a choice is refused,
//! listing its bodies.

use crate::common;

use std::path::{Path, PathBuf};

use nalgebra::DMatrix;
use num_complex::Complex64;
use wecstudy::hydro::{Dof, HydroData, LoadOptions};

/// The coupling blocks of the two-body files, as a share of body 1's own block.
const COUPLING: f64 = 0.25;

fn load_body(p: &Path, body: Option<&str>, opts: &LoadOptions) -> wecstudy::Result<HydroData> {
    HydroData::load_body(&p.display().to_string(), opts, body)
}

/// `x` printed so that it reads back as the same f64 (Rust's shortest round trip).
fn f(x: f64) -> String {
    format!("{x:e}")
}

/// The largest |a − b| over the pairs, relative to the largest |b|: 0 when `a` is `b`.
fn rel_diff<'a>(pairs: impl Iterator<Item = (&'a DMatrix<f64>, &'a DMatrix<f64>)>) -> f64 {
    let (mut d, mut peak) = (0.0f64, 0.0f64);
    for (a, b) in pairs {
        d = d.max((a - b).abs().max());
        peak = peak.max(b.abs().max());
    }
    d / peak.max(f64::MIN_POSITIVE)
}

/// Asserts `h` is `single` with every coefficient times `scale` (1: the same body), to
/// `tol` of each quantity's peak (0 for body 1, whose numbers are the file's own text).
fn assert_scaled(h: &HydroData, single: &HydroData, scale: f64, tol: f64, what: &str) {
    assert_eq!(h.dofs, single.dofs, "{what}: modes");
    assert_eq!(h.omega, single.omega, "{what}: frequencies");
    let s = |m: &DMatrix<f64>| m * scale;
    let a: Vec<DMatrix<f64>> = single.added_mass.iter().map(s).collect();
    let b: Vec<DMatrix<f64>> = single.damping.iter().map(s).collect();
    let ea = rel_diff(h.added_mass.iter().zip(&a));
    let eb = rel_diff(h.damping.iter().zip(&b));
    let ec = rel_diff(std::iter::once((&h.hydrostatic, &s(&single.hydrostatic))));
    let ex = {
        let (mut d, mut p) = (0.0f64, 0.0f64);
        for (x, y) in h.excitation.iter().zip(&single.excitation) {
            for (u, v) in x.iter().zip(y.iter()) {
                d = d.max((u - v * scale).norm());
                p = p.max(v.norm() * scale);
            }
        }
        d / p
    };
    for (e, q) in [(ea, "A"), (eb, "B"), (ec, "C"), (ex, "F")] {
        assert!(e <= tol, "{what}: {q} differs by {e:e} of its peak");
    }
    assert_eq!(
        h.froude_krylov.is_some(),
        single.froude_krylov.is_some(),
        "{what}: FK"
    );
}

/// The note of the body chosen: which of how many, and the coupling dropped.
fn note(h: &HydroData) -> String {
    h.checks
        .iter()
        .find(|c| c.name == "one body of several")
        .map(|c| c.detail.clone())
        .expect("the body choice is noted")
}

/// What the note says of a dropped coupling of `COUPLING` × body 1 against body 2 = 2 × body
/// 1: max|B_ij'| / √(max B_ii · max B_j'j') = COUPLING / √2 on a mode and its copy.
fn coupling_text(coupling: f64) -> String {
    if coupling == 0.0 {
        "no damping couples them".into()
    } else {
        format!("= {:.3} (modes", coupling / 2f64.sqrt())
    }
}

// ------------------------------------------------------------------------------ NEMOH

/// A two-body NEMOH 2.3 run made from the shared sphere's: body 2 (`spar`) twice body 1
/// (`sphere`), `coupling` × body 1 between them; `KH_0/1.dat` and `Hydrostatics_0/1.dat`.
fn two_body_nemoh(shared: &Path, coupling: f64, tag: &str) -> PathBuf {
    let src = shared.join("nemoh/v2.3/sphere");
    let out = common::temp_dir(tag);
    std::fs::create_dir_all(out.join("Results")).unwrap();
    std::fs::create_dir_all(out.join("Mesh")).unwrap();
    let read = |p: &str| std::fs::read_to_string(src.join(p)).unwrap();
    // Nemoh.cal: the count 2, and body 1's section repeated as body 2.
    let cal = read("Nemoh.cal");
    let lines: Vec<&str> = cal.lines().collect();
    let b0 = lines
        .iter()
        .position(|l| l.starts_with("--- Body 1"))
        .unwrap();
    let b1 = lines
        .iter()
        .position(|l| l.starts_with("--- Load"))
        .unwrap();
    let mut text = String::new();
    for (k, l) in lines.iter().enumerate() {
        if k == b1 {
            text.push_str("--- Body 2 ---\nmesh\\spar.dat ! Name of mesh file\n");
            for m in &lines[b0 + 2..b1] {
                text.push_str(m);
                text.push('\n');
            }
        }
        if l.contains("! Number of bodies") {
            text.push_str("2 ! Number of bodies\n");
        } else {
            text.push_str(l);
            text.push('\n');
        }
    }
    std::fs::write(out.join("Nemoh.cal"), text).unwrap();
    // RadiationCoefficients.tec: zones per (body, DoF), columns A, B per (body, force).
    let rad = read("Results/RadiationCoefficients.tec");
    let (head, zones) = tec(&rad);
    let n = zones.len();
    let mut t = head_for(&head, n, "A", "B");
    for body in 1..=2 {
        for (j, (_, rows)) in zones.iter().enumerate() {
            t.push_str(&format!(
                "Zone t=\"Motion of body {body} in DoF {}\",I= {},F=POINT\n",
                j + 1,
                rows.len()
            ));
            for r in rows {
                let v: Vec<f64> = r.iter().map(|s| s.parse().unwrap()).collect();
                let mut row = vec![r[0].clone()];
                for force_body in 1..=2 {
                    let scale = match (body, force_body) {
                        (1, 1) => 1.0,
                        (2, 2) => 2.0,
                        _ => coupling,
                    };
                    for k in 1..v.len() {
                        row.push(if scale == 1.0 {
                            r[k].clone()
                        } else {
                            f(scale * v[k])
                        });
                    }
                }
                t.push_str(&row.join(" "));
                t.push('\n');
            }
        }
    }
    std::fs::write(out.join("Results/RadiationCoefficients.tec"), t).unwrap();
    // The force files: |F| and arg F per (body, force); body 2's moduli doubled.
    for name in ["ExcitationForce.tec", "DiffractionForce.tec", "FKForce.tec"] {
        let (head, zones) = tec(&read(&format!("Results/{name}")));
        let n = (zones[0].1[0].len() - 1) / 2;
        let mut t = head_for(&head, n, "abs(F", "angle(F");
        for (title, rows) in &zones {
            t.push_str(&format!("{title}\n"));
            for r in rows {
                let mut row = r.clone();
                for k in 0..n {
                    let m: f64 = r[1 + 2 * k].parse().unwrap();
                    row.push(f(2.0 * m));
                    row.push(r[2 + 2 * k].clone());
                }
                t.push_str(&row.join(" "));
                t.push('\n');
            }
        }
        std::fs::write(out.join("Results").join(name), t).unwrap();
    }
    let kh = read("Mesh/KH.dat");
    std::fs::write(out.join("Mesh/KH_0.dat"), &kh).unwrap();
    let doubled: String = kh
        .lines()
        .map(|l| {
            let v: Vec<String> = l
                .split_whitespace()
                .map(|s| f(2.0 * s.parse::<f64>().unwrap()))
                .collect();
            v.join(" ") + "\n"
        })
        .collect();
    std::fs::write(out.join("Mesh/KH_1.dat"), doubled).unwrap();
    for k in 0..2 {
        std::fs::copy(
            src.join("Mesh/Hydrostatics.dat"),
            out.join(format!("Mesh/Hydrostatics_{k}.dat")),
        )
        .unwrap();
    }
    out
}

/// A Tecplot file's header lines (before the first zone) and its zones: (title line, rows).
type Zones = Vec<(String, Vec<Vec<String>>)>;
fn tec(text: &str) -> (Vec<String>, Zones) {
    let mut head = Vec::new();
    let mut zones: Zones = Vec::new();
    for l in text.lines() {
        if l.trim_start().to_ascii_lowercase().starts_with("zone") {
            zones.push((l.to_string(), Vec::new()));
        } else if let Some(z) = zones.last_mut() {
            if !l.trim().is_empty() {
                z.1.push(l.split_whitespace().map(str::to_string).collect());
            }
        } else {
            head.push(l.to_string());
        }
    }
    (head, zones)
}

/// The `VARIABLES=` header for two bodies of `n` forces each: `"<p> b i" "<q> b i"` per force.
fn head_for(head: &[String], n: usize, p: &str, q: &str) -> String {
    let close = if p.ends_with('(') { ")" } else { "" };
    let mut t = format!("{}\n", head[0]);
    for b in 1..=2 {
        for i in 1..=n {
            t.push_str(&format!("\"{p} {b} {i}{close}\" \"{q} {b} {i}{close}\"\n"));
        }
    }
    t
}

#[test]
fn one_body_of_a_two_body_nemoh_run_is_that_bodys_single_body_data() {
    let Some(shared) = common::shared_data() else {
        return;
    };
    let single = load_body(
        &shared.join("nemoh/v2.3/sphere"),
        None,
        &LoadOptions::default(),
    )
    .unwrap();
    for coupling in [0.0, COUPLING] {
        let dir = two_body_nemoh(&shared, coupling, &format!("nemoh-two-{coupling}"));
        let e = load_body(&dir, None, &LoadOptions::default())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("2 bodies") && e.contains("`sphere`") && e.contains("`spar`"),
            "{e}"
        );
        for (choice, scale, tol) in [("sphere", 1.0, 0.0), ("1", 1.0, 0.0), ("spar", 2.0, 1e-15)] {
            let h = load_body(&dir, Some(choice), &LoadOptions::default()).unwrap();
            assert_scaled(&h, &single, scale, tol, &format!("NEMOH body {choice}"));
            assert_eq!(h.displaced_volume, single.displaced_volume);
            let n = note(&h);
            assert!(n.contains(&coupling_text(coupling)), "{n}");
        }
    }
    // A body that is not there is refused, naming the field and listing the bodies.
    let dir = two_body_nemoh(&shared, COUPLING, "nemoh-two-bad");
    let e = load_body(&dir, Some("3"), &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("device.body") && e.contains("`spar`"), "{e}");
}

#[test]
fn malformed_two_body_nemoh_runs_give_errors_naming_the_file() {
    let Some(shared) = common::shared_data() else {
        return;
    };
    // Body 2's hydrostatics missing: the file it looked for is named.
    let dir = two_body_nemoh(&shared, COUPLING, "nemoh-two-nokh");
    std::fs::remove_file(dir.join("Mesh/KH_1.dat")).unwrap();
    let e = load_body(&dir, Some("spar"), &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("KH_1.dat"), "{e}");
    // A zone of a body Nemoh.cal does not list: the file and the zone's line.
    let dir = two_body_nemoh(&shared, COUPLING, "nemoh-two-body3");
    let rad = dir.join("Results/RadiationCoefficients.tec");
    let t = std::fs::read_to_string(&rad).unwrap();
    let line = t
        .lines()
        .position(|l| l.contains("body 2 in DoF 1"))
        .unwrap()
        + 1;
    std::fs::write(&rad, t.replacen("body 2 in DoF 1", "body 3 in DoF 1", 1)).unwrap();
    let e = load_body(&dir, Some("1"), &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(&format!("{}:{line}:", rad.display())) && e.contains("body 3"),
        "{e}"
    );
    // A force file with one body's columns only: a missing DOF, at the file.
    let dir = two_body_nemoh(&shared, COUPLING, "nemoh-two-exc");
    std::fs::copy(
        shared.join("nemoh/v2.3/sphere/Results/ExcitationForce.tec"),
        dir.join("Results/ExcitationForce.tec"),
    )
    .unwrap();
    let e = load_body(&dir, Some("1"), &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("ExcitationForce.tec:1:"), "{e}");
}

// ------------------------------------------------------------------------------- AQWA

/// A two-body AQWA 2020 `.AH1` from the shared sphere's: the header repeated for body 2, per
/// body rows repeated, body 2's matrices and forces twice body 1's, the coupling blocks of
/// `ADDEDMASS`/`DAMPING` and their limits `coupling` × body 1's.
fn two_body_aqwa(shared: &Path, coupling: f64, tag: &str) -> PathBuf {
    let text = std::fs::read_to_string(shared.join("aqwa/sphere/sphere.AH1")).unwrap();
    let mut out = String::new();
    let mut header: Vec<&str> = Vec::new();
    let mut sections: Vec<(String, Vec<Vec<String>>)> = Vec::new();
    for l in text.lines() {
        let s = l.trim();
        if s.starts_with('*') {
            out.push_str(l);
            out.push('\n');
        } else if s.starts_with(|c: char| c.is_ascii_alphabetic()) {
            sections.push((s.to_string(), Vec::new()));
        } else if let Some(sec) = sections.last_mut() {
            sec.1
                .push(s.split_whitespace().map(str::to_string).collect());
        } else if !s.is_empty() {
            header.push(l);
        }
    }
    let scaled = |r: &[String], from: usize, by: f64| -> Vec<String> {
        r.iter()
            .enumerate()
            .map(|(k, s)| {
                if k < from || by == 1.0 {
                    s.clone()
                } else {
                    f(by * s.parse::<f64>().unwrap())
                }
            })
            .collect()
    };
    let with_bodies = |r: &[String], ids: &[&str]| -> Vec<String> {
        ids.iter()
            .map(|s| s.to_string())
            .chain(r[ids.len()..].iter().cloned())
            .collect()
    };
    for b in ["1", "2"] {
        for (k, l) in header.iter().enumerate() {
            let t: Vec<&str> = l.split_whitespace().collect();
            let t: Vec<&str> = if k == 0 {
                std::iter::once(b).chain(t[1..].iter().copied()).collect()
            } else {
                t
            };
            out.push_str(&t.join(" "));
            out.push('\n');
        }
    }
    let push = |rows: &mut String, r: Vec<String>| {
        rows.push_str(&r.join(" "));
        rows.push('\n');
    };
    for (name, rows) in &sections {
        let mut body = String::new();
        match name.as_str() {
            "GENERAL" | "COG" | "DRAFT" | "COB" | "DISPLACEMENT" | "FIDD" => {
                for b in ["1", "2"] {
                    for r in rows {
                        push(&mut body, with_bodies(r, &[b]));
                    }
                }
            }
            "MASS" | "HYDSTIFFNESS" => {
                for (b, by) in [("1", 1.0), ("2", 2.0)] {
                    for (k, r) in rows.iter().enumerate() {
                        let r = scaled(r, usize::from(k == 0), by);
                        push(&mut body, if k == 0 { with_bodies(&r, &[b]) } else { r });
                    }
                }
            }
            "ADDEDMASS" | "DAMPING" | "ADDEDMASS_LF" | "DAMPING_LF" | "ADDEDMASS_HF" => {
                let prefix = if rows[0].len() == 9 { 3 } else { 2 };
                for rec in rows.chunks(6) {
                    for (b, c, by) in [
                        ("1", "1", 1.0),
                        ("1", "2", coupling),
                        ("2", "1", coupling),
                        ("2", "2", 2.0),
                    ] {
                        for (k, r) in rec.iter().enumerate() {
                            let r = scaled(r, if k == 0 { prefix } else { 0 }, by);
                            push(&mut body, if k == 0 { with_bodies(&r, &[b, c]) } else { r });
                        }
                    }
                }
            }
            "FORCERAO" => {
                for (b, by) in [("1", 1.0), ("2", 2.0)] {
                    for rec in rows.chunks(2) {
                        push(&mut body, with_bodies(&scaled(&rec[0], 3, by), &[b]));
                        push(&mut body, rec[1].clone());
                    }
                }
            }
            _ => continue,
        }
        out.push_str(name);
        out.push('\n');
        out.push_str(&body);
    }
    let dir = common::temp_dir(tag);
    let p = dir.join("two.AH1");
    std::fs::write(&p, out).unwrap();
    p
}

#[test]
fn one_body_of_a_two_body_aqwa_database_is_that_bodys_single_body_data() {
    let Some(shared) = common::shared_data() else {
        return;
    };
    let single = load_body(
        &shared.join("aqwa/sphere/sphere.AH1"),
        None,
        &LoadOptions::default(),
    )
    .unwrap();
    for coupling in [0.0, COUPLING] {
        let p = two_body_aqwa(&shared, coupling, &format!("aqwa-two-{coupling}"));
        let e = load_body(&p, None, &LoadOptions::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("2 bodies") && e.contains("`body2`"), "{e}");
        for (choice, scale, tol) in [("1", 1.0, 0.0), ("body1", 1.0, 0.0), ("2", 2.0, 1e-15)] {
            let h = load_body(&p, Some(choice), &LoadOptions::default()).unwrap();
            assert_scaled(&h, &single, scale, tol, &format!("AQWA body {choice}"));
            let sa = |m: &Option<DMatrix<f64>>| m.as_ref().map(|m| m * scale);
            assert_eq!(h.added_mass_zero, sa(&single.added_mass_zero));
            assert_eq!(h.added_mass_inf, &single.added_mass_inf * scale);
            assert_eq!(h.mass_matrix, sa(&single.mass_matrix));
            assert_eq!(h.displaced_volume, single.displaced_volume);
            let n = note(&h);
            assert!(n.contains(&coupling_text(coupling)), "{n}");
        }
    }
}

#[test]
fn malformed_two_body_aqwa_databases_give_errors_naming_the_file_and_line() {
    let Some(shared) = common::shared_data() else {
        return;
    };
    let p = two_body_aqwa(&shared, COUPLING, "aqwa-two-bad");
    let text = std::fs::read_to_string(&p).unwrap();
    let line_of = |t: &str, pat: &str| t.lines().position(|l| l.starts_with(pat)).unwrap() + 1;
    let err = |t: &str| {
        std::fs::write(&p, t).unwrap();
        load_body(&p, Some("2"), &LoadOptions::default())
            .unwrap_err()
            .to_string()
    };
    let at = |e: &str, line: usize| e.contains(&format!("{}:{line}:", p.display()));
    // The second header numbered 3: the bodies' headers go 1, 2, ….
    let l = line_of(&text, "2 3 50");
    let e = err(&text.replacen("\n2 3 50", "\n3 3 50", 1));
    assert!(at(&e, l) && e.contains("body 2"), "{e}");
    // The second header cut short: its last line of frequencies gone.
    let mut lines: Vec<&str> = text.lines().collect();
    let last = lines
        .iter()
        .rposition(|x| x.starts_with("4.9243741"))
        .unwrap();
    lines.remove(last);
    let cut = lines.join("\n") + "\n";
    let e = err(&cut);
    assert!(
        e.contains("truncated") && e.contains(&p.display().to_string()),
        "{e}"
    );
    // A body pair naming a third body.
    let l = line_of(&text, "2 1 1 ");
    let e = err(&text.replacen("\n2 1 1 ", "\n3 1 1 ", 1));
    assert!(at(&e, l) && e.contains("body 3"), "{e}");
    // No excitation for body 2.
    let start = text.find("FORCERAO").unwrap();
    let body1_only: String = text[start..]
        .lines()
        .take(1 + 2 * 150)
        .map(|x| format!("{x}\n"))
        .collect();
    let e = err(&format!("{}{body1_only}", &text[..start]));
    assert!(e.contains("FORCERAO") && e.contains("of body 2"), "{e}");
    // Body 2's mass matrix missing.
    let m = text.find("MASS\n").unwrap();
    let mut lines: Vec<&str> = text[m..].lines().collect();
    lines.drain(7..13);
    let e = err(&format!("{}{}\n", &text[..m], lines.join("\n")));
    assert!(e.contains("`MASS` has no matrix of body 2"), "{e}");
}

// -------------------------------------------------------------------------- Capytaine

/// A two-body Capytaine dataset (NetCDF-3) of the shared sphere: DOFs `float__Surge` … and
/// `spar__Surge` …, spar twice float, `coupling` × float between them; ω = ∞ holds A∞.
fn two_body_capytaine(
    single: &HydroData,
    coupling: f64,
    dof_names: &[String],
    tag: &str,
) -> PathBuf {
    use netcdf3::{DataSet, DataType, FileWriter, Version};
    let n = single.n_dofs();
    let nd = dof_names.len();
    let nb = nd / n;
    let path = common::temp_dir(tag).join("two.nc");
    let mut omegas = single.omega.clone();
    omegas.push(f64::INFINITY);
    let nw = omegas.len();
    let width = dof_names.iter().map(String::len).max().unwrap();
    let mut ds = DataSet::new();
    for (d, len) in [
        ("omega", nw),
        ("radiating_dof", nd),
        ("influenced_dof", nd),
        ("wave_direction", 1),
        ("complex", 2),
        ("strlen", width),
    ] {
        ds.add_fixed_dim(d, len).unwrap();
    }
    ds.add_var_f64("omega", &["omega"]).unwrap();
    ds.add_var_f64("wave_direction", &["wave_direction"])
        .unwrap();
    for c in ["radiating_dof", "influenced_dof"] {
        ds.add_var(c, &[c, "strlen"], DataType::U8).unwrap();
    }
    let rad = ["omega", "radiating_dof", "influenced_dof"];
    ds.add_var_f64("added_mass", &rad).unwrap();
    ds.add_var_f64("radiation_damping", &rad).unwrap();
    let exc = ["omega", "wave_direction", "influenced_dof", "complex"];
    ds.add_var_f64("excitation_force", &exc).unwrap();
    ds.add_var_f64(
        "hydrostatic_stiffness",
        &["influenced_dof", "radiating_dof"],
    )
    .unwrap();
    for s in ["rho", "g", "water_depth"] {
        ds.add_var_f64(s, &[] as &[&str]).unwrap();
    }
    // Block (body of the force bi, body of the motion bj): bi = bj = 0 body 1, 1 body 2.
    let scale = |bi: usize, bj: usize| match (bi, bj) {
        (0, 0) => 1.0,
        (1, 1) => 2.0,
        _ => coupling,
    };
    let block = |m: &DMatrix<f64>, r: usize, i: usize| {
        // Capytaine's [radiating r, influenced i] is our (force i, motion r).
        let (bi, bj) = (i / n, r / n);
        if bi >= nb || bj >= nb || (bi != bj && coupling == 0.0) {
            return 0.0;
        }
        m[(i % n, r % n)] * scale(bi, bj)
    };
    let mut am = Vec::new();
    let mut bm = Vec::new();
    let mut ex = Vec::new();
    for k in 0..nw {
        let (a, b, x) = if k + 1 < nw {
            (
                &single.added_mass[k],
                single.damping[k].clone(),
                single.excitation[k].clone(),
            )
        } else {
            (
                &single.added_mass_inf,
                DMatrix::zeros(n, n),
                nalgebra::DVector::from_element(n, Complex64::new(0.0, 0.0)),
            )
        };
        for r in 0..nd {
            for i in 0..nd {
                am.push(block(a, r, i));
                bm.push(block(&b, r, i));
            }
        }
        for i in 0..nd {
            // e^{+iωt} back to Capytaine's e^{−iωt}.
            let v = x[i % n].conj() * if i / n == 0 { 1.0 } else { 2.0 };
            ex.push(v.re);
            ex.push(v.im);
        }
    }
    let mut c = Vec::new();
    for i in 0..nd {
        for r in 0..nd {
            c.push(if i / n == r / n {
                block(&single.hydrostatic, r, i)
            } else {
                0.0
            });
        }
    }
    let names: Vec<u8> = dof_names
        .iter()
        .flat_map(|s| {
            let mut b = s.as_bytes().to_vec();
            b.resize(width, 0);
            b
        })
        .collect();
    let mut w = FileWriter::open(&path).unwrap();
    w.set_def(&ds, Version::Offset64Bit, 0).unwrap();
    w.write_var_f64("omega", &omegas).unwrap();
    w.write_var_f64("wave_direction", &[0.0]).unwrap();
    w.write_var_u8("radiating_dof", &names).unwrap();
    w.write_var_u8("influenced_dof", &names).unwrap();
    w.write_var_f64("added_mass", &am).unwrap();
    w.write_var_f64("radiation_damping", &bm).unwrap();
    w.write_var_f64("excitation_force", &ex).unwrap();
    w.write_var_f64("hydrostatic_stiffness", &c).unwrap();
    w.write_var_f64("rho", &[single.rho]).unwrap();
    w.write_var_f64("g", &[single.g]).unwrap();
    w.write_var_f64("water_depth", &[single.depth.unwrap_or(f64::INFINITY)])
        .unwrap();
    w.close().unwrap();
    path
}

fn dof_names(bodies: &[&str], dofs: &[Dof]) -> Vec<String> {
    bodies
        .iter()
        .flat_map(|b| {
            dofs.iter().map(move |d| {
                let mut s = d.name().to_string();
                s[..1].make_ascii_uppercase();
                format!("{b}__{s}")
            })
        })
        .collect()
}

#[test]
fn one_body_of_a_two_body_capytaine_dataset_is_that_bodys_single_body_data() {
    let Some(shared) = common::shared_data() else {
        return;
    };
    let mut single = load_body(
        &shared.join("capytaine/sphere_r5_h50/sphere_hydrodynamics.nc"),
        None,
        &LoadOptions::default(),
    )
    .unwrap();
    // The dataset written holds the excitation alone.
    single.froude_krylov = None;
    let names = dof_names(&["float", "spar"], &single.dofs);
    for coupling in [0.0, COUPLING] {
        let p = two_body_capytaine(&single, coupling, &names, &format!("capy-two-{coupling}"));
        let e = load_body(&p, None, &LoadOptions::default())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("2 bodies") && e.contains("`float`") && e.contains("`spar`"),
            "{e}"
        );
        for (choice, scale) in [("float", 1.0), ("1", 1.0), ("spar", 2.0)] {
            let h = load_body(&p, Some(choice), &LoadOptions::default()).unwrap();
            assert_scaled(&h, &single, scale, 0.0, &format!("Capytaine body {choice}"));
            assert_eq!(h.added_mass_inf, &single.added_mass_inf * scale);
            let n = note(&h);
            assert!(n.contains(&coupling_text(coupling)), "{n}");
        }
    }
}

#[test]
fn generalized_modes_in_a_capytaine_dataset_are_called_generalized_not_multi_body() {
    let Some(shared) = common::shared_data() else {
        return;
    };
    let single = load_body(
        &shared.join("capytaine/sphere_r5_h50/sphere_hydrodynamics.nc"),
        None,
        &LoadOptions::default(),
    )
    .unwrap()
    .select_dofs(&[Dof::Heave, Dof::Pitch])
    .unwrap();
    // One body with a flexible mode beside heave: refused as a generalized mode.
    let names = vec!["Heave".to_string(), "Bending".to_string()];
    let p = two_body_capytaine(&single, 0.0, &names, "capy-generalized");
    let e = load_body(&p, None, &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(&p.display().to_string())
            && e.contains("`Bending`")
            && e.contains("generalized mode")
            && !e.contains("multi-body")
            && !e.contains("bodies"),
        "{e}"
    );
    // A DOF of `influenced_dof` missing from `radiating_dof`: the file and both names.
    let names = dof_names(&["float", "spar"], &single.dofs);
    let p = two_body_capytaine(&single, COUPLING, &names, "capy-two-mismatch");
    let mut bytes = std::fs::read(&p).unwrap();
    // The radiating names come first in the file: rename its first `float__Heave`.
    let at = bytes
        .windows(12)
        .position(|w| w == b"float__Heave")
        .unwrap();
    bytes[at..at + 5].copy_from_slice(b"flaot");
    std::fs::write(&p, bytes).unwrap();
    let e = load_body(&p, Some("float"), &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(&p.display().to_string()) && e.contains("not in `radiating_dof`"),
        "{e}"
    );
}

// ------------------------------------------------------------------------------ WAMIT

#[test]
fn the_froude_krylov_part_of_a_chosen_rm3_body_is_its_own_modes_of_the_3fk_file() {
    let Some(shared) = common::shared_data() else {
        return;
    };
    let stem = shared.join("wamit/rm3/rm3");
    let fk = std::fs::read_to_string(stem.with_extension("3fk")).unwrap();
    let rho = 1025.0;
    for (body, offset) in [("1", 0), ("2", 6)] {
        let h = load_body(&stem, Some(body), &LoadOptions::default()).unwrap();
        let x = h.froude_krylov.as_ref().expect("the .3fk part kept");
        let k = h.dof_index(Dof::Heave).unwrap();
        // The .3fk row of this body's heave at the middle period, heading 0, dimensionalised.
        let kk = h.omega.len() / 2;
        let per = std::f64::consts::TAU / h.omega[kk];
        // The file prints the period with 6 digits.
        let row = fk
            .lines()
            .map(|l| l.split_whitespace().collect::<Vec<_>>())
            .find(|t| {
                t.len() == 7
                    && (t[0].parse::<f64>().unwrap() - per).abs() < 1e-5 * per
                    && t[1].parse::<f64>().unwrap() == 0.0
                    && t[2] == (3 + offset).to_string()
            })
            .expect("the row is in the file");
        let want = Complex64::new(row[5].parse().unwrap(), row[6].parse().unwrap()) * rho * h.g;
        let got = x[kk][k];
        assert!(
            (got - want).norm() <= 1e-12 * want.norm(),
            "body {body}: FK heave {got} against the file's {want}"
        );
        // The part is not the whole excitation (the scattering part is not zero).
        assert!((h.excitation[kk][k] - got).norm() > 1e-3 * got.norm());
    }
}

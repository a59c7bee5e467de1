//! WEC-Sim BEMIO `.h5` files: the RM3 float and spar written as BEMIO's `writeBEMIOH5` writes
//! them from the shared WAMIT run (by `h5_writer`, from the raw `.1`/`.3`/`.3fk`/`.hst` numbers,
//! not from our WAMIT reader), read back one body at a time and equal to the WAMIT reader's
//! read of the same body; and the errors on bad files, each naming the file and the dataset.

use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::path::Path;

use crate::common::{shared_data, temp_dir};
use crate::h5_writer::{Node, file};
use wecstudy::hydro::{Dof, HydroData, LoadOptions};

/// The raw numbers of a WAMIT numeric file: rows of floats after the header line.
fn rows(path: &Path) -> Vec<Vec<f64>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split_whitespace().map(|t| t.parse().unwrap()).collect())
        .collect()
}

/// RM3 as BEMIO holds it: ω (descending, a WAMIT run's periods ascending), and per
/// (i, j, ω) the non-dimensional Ā, B̄ (equal to BEMIO's normalisation at ULEN 1), A∞, X̄ per
/// (i, heading, ω) at 0° (and a made-up 90°: twice the 0° values), the FK part, C̄.
struct Rm3 {
    w: Vec<f64>,
    a: BTreeMap<(usize, usize, usize), f64>,
    b: BTreeMap<(usize, usize, usize), f64>,
    ainf: BTreeMap<(usize, usize), f64>,
    x: BTreeMap<(usize, usize), (f64, f64)>,
    fk: BTreeMap<(usize, usize), (f64, f64)>,
    c: BTreeMap<(usize, usize), f64>,
}

fn rm3(dir: &Path) -> Rm3 {
    let one = rows(&dir.join("rm3.1"));
    let mut pers: Vec<f64> = one.iter().map(|r| r[0]).filter(|&p| p > 0.0).collect();
    pers.sort_by(f64::total_cmp);
    pers.dedup();
    let w: Vec<f64> = pers.iter().map(|p| TAU / p).collect();
    let k_of = |per: f64| {
        pers.iter()
            .position(|&p| (p - per).abs() <= 1e-5 * per)
            .unwrap_or_else(|| {
                panic!("period {per} of the .3 files not in rm3.1 (to the 6 digits printed)")
            })
    };
    let mut m = Rm3 {
        w,
        a: BTreeMap::new(),
        b: BTreeMap::new(),
        ainf: BTreeMap::new(),
        x: BTreeMap::new(),
        fk: BTreeMap::new(),
        c: BTreeMap::new(),
    };
    for r in &one {
        let (i, j) = (r[1] as usize, r[2] as usize);
        if r[0] == 0.0 {
            m.ainf.insert((i, j), r[3]);
        } else if r[0] > 0.0 {
            m.a.insert((i, j, k_of(r[0])), r[3]);
            m.b.insert((i, j, k_of(r[0])), r[4]);
        }
    }
    for (name, into) in [("rm3.3", &mut m.x), ("rm3.3fk", &mut m.fk)] {
        for r in rows(&dir.join(name)) {
            assert_eq!(r[1], 0.0, "one heading in {name}");
            into.insert((r[2] as usize, k_of(r[0])), (r[5], r[6]));
        }
    }
    for r in rows(&dir.join("rm3.hst")) {
        m.c.insert((r[0] as usize, r[1] as usize), r[2]);
    }
    m
}

/// The `.h5` of `m` as `writeBEMIOH5` lays it out (dof × 6·bodies × ω, C order).
fn bemio_file(m: &Rm3, rho: f64, g: f64) -> Node {
    let nw = m.w.len();
    let body = |k: usize, name: &str| -> Node {
        let off = 6 * (k - 1);
        let a3 = |src: &BTreeMap<(usize, usize, usize), f64>| {
            let mut v = Vec::new();
            for i in 1..=6 {
                for j in 1..=12 {
                    for kw in (0..nw).rev() {
                        v.push(src.get(&(off + i, j, kw)).copied().unwrap_or(0.0));
                    }
                }
            }
            Node::F64(vec![6, 12, nw as u64], v)
        };
        let exc = |src: &BTreeMap<(usize, usize), (f64, f64)>, part: fn((f64, f64)) -> f64| {
            let mut v = Vec::new();
            for i in 1..=6 {
                for scale in [1.0, 2.0] {
                    for kw in (0..nw).rev() {
                        v.push(scale * part(src[&(off + i, kw)]));
                    }
                }
            }
            Node::F64(vec![6, 2, nw as u64], v)
        };
        let re = |x: (f64, f64)| x.0;
        let im = |x: (f64, f64)| x.1;
        let ainf: Vec<f64> = (1..=6)
            .flat_map(|i| (1..=12).map(move |j| (i, j)))
            .map(|(i, j)| m.ainf.get(&(off + i, j)).copied().unwrap_or(0.0))
            .collect();
        let c: Vec<f64> = (1..=6)
            .flat_map(|i| (1..=6).map(move |j| (i, j)))
            .map(|(i, j)| m.c.get(&(off + i, off + j)).copied().unwrap_or(0.0))
            .collect();
        Node::group([
            (
                "properties",
                Node::group([
                    ("name", Node::Str(name.into())),
                    ("body_number", Node::scalar(k as f64)),
                    ("dof", Node::I32(6)),
                    ("dof_start", Node::scalar((off + 1) as f64)),
                    ("dof_end", Node::scalar((off + 6) as f64)),
                    ("disp_vol", Node::scalar([725.834, 886.691][k - 1])),
                    ("cg", Node::F64(vec![1, 3], vec![0.0; 3])),
                    ("cb", Node::F64(vec![1, 3], vec![0.0; 3])),
                ]),
            ),
            (
                "hydro_coeffs",
                Node::group([
                    ("linear_restoring_stiffness", Node::F64(vec![6, 6], c)),
                    (
                        "added_mass",
                        Node::group([
                            ("all", a3(&m.a)),
                            ("inf_freq", Node::F64(vec![6, 12], ainf)),
                        ]),
                    ),
                    ("radiation_damping", Node::group([("all", a3(&m.b))])),
                    (
                        "excitation",
                        Node::group([
                            ("re", exc(&m.x, re)),
                            ("im", exc(&m.x, im)),
                            (
                                "froude-krylov",
                                Node::group([("re", exc(&m.fk, re)), ("im", exc(&m.fk, im))]),
                            ),
                        ]),
                    ),
                ]),
            ),
        ])
    };
    let w_desc: Vec<f64> = m.w.iter().rev().copied().collect();
    let t_desc: Vec<f64> = w_desc.iter().map(|w| TAU / w).collect();
    Node::group([
        (
            "bem_data",
            Node::group([("code", Node::Str("WAMIT".into()))]),
        ),
        (
            "simulation_parameters",
            Node::group([
                ("scaled", Node::scalar(0.0)),
                ("rho", Node::scalar(rho)),
                ("g", Node::scalar(g)),
                ("w", Node::F64(vec![1, nw as u64], w_desc)),
                ("T", Node::F64(vec![1, nw as u64], t_desc)),
                ("water_depth", Node::Str("infinite".into())),
                ("wave_dir", Node::vector(vec![0.0, 90.0])),
            ]),
        ),
        ("body1", body(1, "float")),
        ("body2", body(2, "spar")),
    ])
}

/// max over ω and the 6 × 6 entries of |d| / max |y|, for the (d, y) = (x − y, y) given.
fn worst<T: Fn(usize, usize, usize) -> (f64, f64)>(n: usize, f: T) -> f64 {
    let (mut err, mut peak) = (0.0f64, 0.0f64);
    for k in 0..n {
        for i in 0..6 {
            for j in 0..6 {
                let (d, y) = f(k, i, j);
                err = err.max(d.abs());
                peak = peak.max(y.abs());
            }
        }
    }
    err / peak
}

fn write_rm3(tag: &str, edit: impl FnOnce(&mut Node)) -> Option<(std::path::PathBuf, String)> {
    let dir = shared_data()?.join("wamit/rm3");
    let mut root = bemio_file(&rm3(&dir), 1025.0, 9.81);
    edit(&mut root);
    let out = temp_dir(tag).join("rm3.h5");
    std::fs::write(&out, file(&root)).unwrap();
    Some((dir, out.display().to_string()))
}

#[test]
fn each_body_of_a_bemio_rm3_file_equals_the_wamit_read_of_that_body() {
    let Some((dir, h5)) = write_rm3("bemio-rm3", |_| {}) else {
        return;
    };
    let stem = dir.join("rm3").display().to_string();
    let raw = rm3(&dir);
    let opts = LoadOptions::default();
    let e = HydroData::load(&h5, &opts).unwrap_err().to_string();
    assert!(
        e.contains("2 bodies") && e.contains("`float`") && e.contains("`spar`"),
        "{e}"
    );
    for (name, number) in [("float", "1"), ("spar", "2")] {
        let t0 = std::time::Instant::now();
        let h = HydroData::load_body(&h5, &opts, Some(name)).unwrap();
        eprintln!(
            "{name}: BEMIO .h5 read in {:.3} s",
            t0.elapsed().as_secs_f64()
        );
        let by_number = HydroData::load_body(&h5, &opts, Some(number)).unwrap();
        assert_eq!(h.damping, by_number.damping);
        let w = HydroData::load_body(&stem, &opts, Some(number)).unwrap();
        assert_eq!(h.dofs, Dof::ALL.to_vec());
        assert_eq!(w.dofs, h.dofs);
        assert_eq!(h.omega.len(), w.omega.len());
        let n = h.omega.len();
        for k in 0..n {
            assert!((h.omega[k] / w.omega[k] - 1.0).abs() < 1e-12);
        }
        let da = worst(n, |k, i, j| {
            (
                h.added_mass[k][(i, j)] - w.added_mass[k][(i, j)],
                w.added_mass[k][(i, j)],
            )
        });
        let db = worst(n, |k, i, j| {
            (
                h.damping[k][(i, j)] - w.damping[k][(i, j)],
                w.damping[k][(i, j)],
            )
        });
        let dx = worst(n, |k, i, _| {
            let d = h.excitation[k][i] - w.excitation[k][i];
            (d.norm(), w.excitation[k][i].norm())
        });
        // The WAMIT reader keeps no FK part for one body of several: against rm3.3fk itself.
        let off = if name == "float" { 0 } else { 6 };
        let hf = h.froude_krylov.as_ref().unwrap();
        let dfk = worst(n, |k, i, _| {
            let (re, im) = raw.fk[&(off + i + 1, n - 1 - k)];
            let want = num_complex::Complex64::new(re, im) * (1025.0 * 9.81);
            ((hf[k][i] - want).norm(), want.norm())
        });
        let dc = worst(1, |_, i, j| {
            (
                h.hydrostatic[(i, j)] - w.hydrostatic[(i, j)],
                w.hydrostatic[(i, j)],
            )
        });
        let dinf = worst(1, |_, i, j| {
            (
                h.added_mass_inf[(i, j)] - w.added_mass_inf[(i, j)],
                w.added_mass_inf[(i, j)],
            )
        });
        eprintln!(
            "{name}: .h5 vs WAMIT, of the peak: A {da:.1e}, B {db:.1e}, X {dx:.1e}, FK {dfk:.1e}, C {dc:.1e}, A∞ {dinf:.1e}"
        );
        // Both are the same printed numbers times ρ, ρω or ρg: equal to rounding.
        for (what, d) in [
            ("A", da),
            ("B", db),
            ("X", dx),
            ("FK", dfk),
            ("C", dc),
            ("A∞", dinf),
        ] {
            assert!(d < 1e-12, "{name} {what}: {d:e}");
        }
        assert!(!h.added_mass_inf_estimated);
        assert_eq!(h.heading_deg, 0.0);
        assert_eq!(h.depth, None);
        assert_eq!(h.rho, 1025.0);
        let k3 = h.dof_index(Dof::Heave).unwrap();
        assert!(h.hydrostatic[(k3, k3)] > 0.0);
        // The same largest dropped coupling as the WAMIT reader finds in the same B.
        let note = |x: &HydroData| {
            x.checks
                .iter()
                .find(|c| c.name == "one body of several")
                .map(|c| c.detail.clone())
                .unwrap()
        };
        // (the numeric files name no bodies, the .h5 does)
        assert_eq!(note(&h).replace(&format!(" `{name}`"), ""), note(&w));
    }
    // The made-up 90° heading is twice the 0° excitation.
    let at = LoadOptions {
        heading_deg: 90.0,
        ..LoadOptions::default()
    };
    let h90 = HydroData::load_body(&h5, &at, Some("float")).unwrap();
    let h0 = HydroData::load_body(&h5, &opts, Some("float")).unwrap();
    let k = h0.omega.len() / 2;
    assert_eq!(h90.excitation[k][2], h0.excitation[k][2] * 2.0);
}

/// Replaces the dataset at `path` (slash-separated) in `root`.
fn set(root: &mut Node, path: &str, value: Node) {
    let mut node = root;
    let parts: Vec<&str> = path.split('/').collect();
    for (n, part) in parts.iter().enumerate() {
        let Node::Group(members) = node else {
            panic!("{path}")
        };
        let pos = members.iter().position(|(m, _)| m == part);
        if n + 1 == parts.len() {
            match (pos, value) {
                (Some(p), Node::Group(v)) if v.is_empty() => {
                    members.remove(p);
                }
                (Some(p), v) => members[p].1 = v,
                (None, v) => members.push((part.to_string(), v)),
            }
            return;
        }
        node = &mut members[pos.unwrap()].1;
    }
}

/// A change to a good file.
type Edit = Box<dyn Fn(&mut Node)>;

#[test]
fn a_bad_bemio_file_is_refused_naming_the_file_and_the_dataset() {
    let cases: Vec<(&str, Edit, Vec<&str>)> = vec![
        (
            "no damping",
            Box::new(|r| {
                set(
                    r,
                    "body1/hydro_coeffs/radiation_damping/all",
                    Node::Group(Vec::new()),
                )
            }),
            vec!["`/body1/hydro_coeffs/radiation_damping/all`", "missing"],
        ),
        (
            "wrong shape",
            Box::new(|r| {
                set(
                    r,
                    "body1/hydro_coeffs/added_mass/all",
                    Node::F64(vec![6, 6], vec![0.0; 36]),
                )
            }),
            vec![
                "`/body1/hydro_coeffs/added_mass/all`",
                "shape [6, 6]",
                "expected [6, 12, 260]",
            ],
        ),
        (
            "NaN stiffness",
            Box::new(|r| {
                let mut c = vec![0.0; 36];
                c[14] = f64::NAN;
                set(
                    r,
                    "body1/hydro_coeffs/linear_restoring_stiffness",
                    Node::F64(vec![6, 6], c),
                )
            }),
            vec![
                "`/body1/hydro_coeffs/linear_restoring_stiffness`",
                "value 15 of 36 is NaN",
            ],
        ),
        (
            "a depth that is text",
            Box::new(|r| {
                set(
                    r,
                    "simulation_parameters/water_depth",
                    Node::Str("deep".into()),
                )
            }),
            vec!["`/simulation_parameters/water_depth`", "`deep`"],
        ),
        (
            "generalized modes",
            Box::new(|r| set(r, "body2/properties/dof", Node::I32(9))),
            vec!["`/body2/properties/dof`", "generalized modes"],
        ),
        (
            "no bodies",
            Box::new(|r| {
                set(r, "body1", Node::Group(Vec::new()));
                set(r, "body2", Node::Group(Vec::new()));
            }),
            vec!["no group `/body1`"],
        ),
    ];
    for (what, edit, want) in cases {
        let Some((_, h5)) = write_rm3("bemio-bad", |r| edit(r)) else {
            return;
        };
        let e = HydroData::load_body(&h5, &LoadOptions::default(), Some("float"))
            .unwrap_err()
            .to_string();
        assert!(e.contains(&h5), "{what}: {e}");
        for w in want {
            assert!(e.contains(w), "{what}: `{w}` not in: {e}");
        }
    }
    let Some((_, h5)) = write_rm3("bemio-cut", |_| {}) else {
        return;
    };
    // A body that is not there lists those that are; a ρ other than the file's is refused.
    let e = HydroData::load_body(&h5, &LoadOptions::default(), Some("flap"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("device.body") && e.contains("`float`") && e.contains("`spar`"),
        "{e}"
    );
    let rho = LoadOptions {
        rho: Some(1000.0),
        ..LoadOptions::default()
    };
    let e = HydroData::load_body(&h5, &rho, Some("float"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("rho") && e.contains("1025") && e.contains("/simulation_parameters/rho"),
        "{e}"
    );
    // A file cut short is refused as damaged, not read.
    let bytes = std::fs::read(&h5).unwrap();
    std::fs::write(&h5, &bytes[..bytes.len() / 2]).unwrap();
    let e = HydroData::load_body(&h5, &LoadOptions::default(), Some("float"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(&h5) && (e.contains("damaged") || e.contains("truncated")),
        "{e}"
    );
}

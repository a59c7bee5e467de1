//! Cross-format consistency of the BEM readers (Capytaine's `test_consistency_with_*`
//! style): one body computed by WAMIT, NEMOH, AQWA and Capytaine must give, through
//! each reader, the same dimensional A(ω), B(ω), F̂exc(ω), C33, displaced volume and
//! optimal-damping power, to within the solvers' own differences.
//!
//! Run `cargo test --release --test suite consistency:: -- --nocapture` to print the table of
//! maximum deviations per quantity and format pair.
//!
//! Everything is scaled to ρ = 1000 kg/m³ and g = 9.81 m/s² (A, B ∝ ρ; F̂, C ∝ ρg).
//! A deviation is max_ω |x_a(ω) − x_b(ω)| over the band, divided by the largest
//! |x| of the pair over it (relative to the peak: B and F̂ pass through small values
//! where a pointwise relative error means nothing); for the phase it is the largest
//! angle between the two F̂ in degrees where |F̂| is at least 10 % of its peak. The
//! frequencies compared are those of the coarser grid of the pair inside the band;
//! the finer one is interpolated (linear, modulus and phase for F̂).
//!
//! Bands, and why:
//! - sphere (r = 5 m, 50 m depth): ω = 0.3 … 2.0 rad/s. Above: NEMOH 2.3 and AQWA do
//!   not remove irregular frequencies (WAMIT ran with IRR = 1, Capytaine with a lid);
//!   NEMOH's B33 jumps by 40 % of its peak at ω = 2.24 rad/s (Ka = 2.56, the first
//!   axisymmetric irregular frequency of the hemisphere) and its B11 at 2.78 rad/s
//!   (m = 1), with more above. Below 0.3 rad/s (kh < 0.5 at 50 m) NEMOH 2.3's
//!   finite-depth Green function is off by 4 % of the peak in A33 at its first
//!   frequency 0.02 rad/s, where all the others agree: a tabulation limit of that
//!   code, not of the reader.
//! - cylinder (r = 0.35 m, draft 0.63 m, 3 m depth): ω = 0.1 … 7.5 rad/s, below its
//!   first irregular frequency K = (j₀₁/a) coth(j₀₁T/a) = 6.9 m⁻¹, ω = 8.2 rad/s.
//!   The Capytaine dataset is at 50 m: it is compared only for ω ≥ 3.5 rad/s, where
//!   kh ≥ 3.7 at 3 m depth, so tanh(kh) > 0.999 and the bottom is felt by neither.
//!
//! Tolerances: 4 % of the peak for A, B and |F̂| between codes, 4° for the phase.
//! Each code discretises the hull with its own mesh (the displaced volumes differ
//! by up to 0.3 %, the panel counts by a factor of 2–4), and a low-order panel
//! method's error is first order in the panel size on a curved hull: the radiation
//! coefficients, which depend on the hull's normals and curvature, carry several
//! times the volume's error. The two NEMOH versions share the cylinder's mesh but
//! not the Green function (NEMOH 3 rewrote its tabulation and finite-depth part):
//! they differ by up to 2.8 % in B33, so they get the same tolerance. What the
//! tolerances catch: a wrong sign convention (180°, or 2 × the phase), a wrong
//! frequency unit (2π), ω missing from B, a DOF mix-up (A11 and A33 of the sphere
//! differ by 60 %), the wrong heading (surge changes sign); a wrong ρ or g shows in
//! C33 and the volume, integrals of the mesh that must agree to 1 % (a 1025/1000
//! mix-up is 2.5 %). The frequency-domain optimal power
//! (heave alone, B_pto = |Z|, thesis eq. 2.48 with the PTO) is
//! P = |F̂ a|² / (4(|Z| + B)), so δP/P = 2 δ|F̂|/|F̂| − δ(|Z| + B)/(|Z| + B) with
//! *local* relative differences. At and above the natural period T_N (eq. 2.59,
//! from the WAMIT data and the displaced mass) P approaches the heave capture
//! limit, set by the wave and by B/|F̂|² (the Haskind ratio, which each code
//! satisfies on its own): 2 %. Below T_N the power falls with |F̂|², whose local
//! relative differences grow to ~1 % in the decaying tail while the peak-relative
//! ones stay below 1 %: 3 %.

use crate::common;

use std::f64::consts::TAU;
use std::path::Path;

use wecstudy::hydro::{Dof, HydroData, LoadOptions};
use wecstudy::simulation::frequency_domain::{heave_optimal_damping, heave_power};

const RHO: f64 = 1000.0;
const G: f64 = 9.81;

/// Tolerances (see the module docs).
const TOL_CODES: f64 = 0.04;
const TOL_PHASE_DEG: f64 = 4.0;
const TOL_HYDROSTATICS: f64 = 0.01;
const TOL_POWER: f64 = 0.03;
const TOL_POWER_RESONANCE: f64 = 0.02;

/// One dataset of a body, and the band where it is compared.
struct Set {
    label: &'static str,
    h: HydroData,
    /// Frequencies below this are not compared (rad/s).
    from: f64,
}

fn load(d: &Path, rel: &str, rho: Option<f64>) -> HydroData {
    let opts = LoadOptions {
        rho,
        ..LoadOptions::default()
    };
    let p = d.join(rel).display().to_string();
    HydroData::load(&p, &opts).unwrap_or_else(|e| panic!("{p}: {e}"))
}

fn sphere(d: &Path) -> Vec<Set> {
    vec![
        Set {
            label: "WAMIT",
            h: load(d, "wamit/sphere_r5_h50/sphere.out", Some(RHO)),
            from: 0.0,
        },
        Set {
            label: "NEMOH 2.3",
            h: load(d, "nemoh/v2.3/sphere", None),
            from: 0.0,
        },
        Set {
            label: "AQWA",
            h: load(d, "aqwa/sphere/sphere.AH1", None),
            from: 0.0,
        },
        Set {
            label: "Capytaine",
            h: load(d, "capytaine/sphere_r5_h50/sphere_hydrodynamics.nc", None),
            from: 0.0,
        },
    ]
}

fn cylinder(d: &Path) -> Vec<Set> {
    vec![
        Set {
            label: "WAMIT",
            h: load(d, "wamit/cylinder/cyl.out", Some(RHO)),
            from: 0.0,
        },
        Set {
            label: "NEMOH 2.3",
            h: load(d, "nemoh/v2.3/cylinder", None),
            from: 0.0,
        },
        Set {
            label: "NEMOH 3.0.2",
            h: load(d, "nemoh/v3.0.2/cylinder/Nemoh.cal", None),
            from: 0.0,
        },
        Set {
            label: "AQWA",
            h: load(d, "aqwa/cylinder/cylinder.AH1", None),
            from: 0.0,
        },
        Set {
            label: "Capytaine (50 m)",
            h: load(d, "capytaine/cylinder/cylinder_hydrodynamics.nc", None),
            from: 3.5,
        },
    ]
}

/// What is compared for every body: heave, surge and pitch (the files' pitch is
/// about the same point for each body: (0, 0, −2) m for the sphere, the origin for
/// the cylinder, as WAMIT's XBODY, NEMOH's rotation point and AQWA's COG say).
const QUANTITIES: [Q; 12] = [
    Q::A(Dof::Heave),
    Q::B(Dof::Heave),
    Q::AbsF(Dof::Heave),
    Q::ArgF(Dof::Heave),
    Q::A(Dof::Surge),
    Q::B(Dof::Surge),
    Q::AbsF(Dof::Surge),
    Q::ArgF(Dof::Surge),
    Q::A(Dof::Pitch),
    Q::B(Dof::Pitch),
    Q::AbsF(Dof::Pitch),
    Q::ArgF(Dof::Pitch),
];

#[derive(Clone, Copy, Debug)]
enum Q {
    A(Dof),
    B(Dof),
    AbsF(Dof),
    ArgF(Dof),
}

impl Q {
    fn name(self) -> String {
        match self {
            Q::A(d) => format!("A{0}{0}", d.wamit()),
            Q::B(d) => format!("B{0}{0}", d.wamit()),
            Q::AbsF(d) => format!("|F{}|", d.wamit()),
            Q::ArgF(d) => format!("arg F{} (°)", d.wamit()),
        }
    }
}

/// The excitation of `dof` at ω scaled to ρ = RHO, g = G.
fn force(h: &HydroData, dof: Dof, w: f64) -> num_complex::Complex64 {
    let k = h.require_dof(dof).unwrap();
    h.excitation_at(w).unwrap()[k] * (RHO * G / (h.rho * h.g))
}

fn value(h: &HydroData, q: Q, w: f64) -> f64 {
    match q {
        Q::A(d) => {
            h.added_mass_at(w).unwrap()[(h.dof_index(d).unwrap(), h.dof_index(d).unwrap())] * RHO
                / h.rho
        }
        Q::B(d) => {
            h.damping_at(w).unwrap()[(h.dof_index(d).unwrap(), h.dof_index(d).unwrap())] * RHO
                / h.rho
        }
        Q::AbsF(d) | Q::ArgF(d) => force(h, d, w).norm(),
    }
}

/// The frequencies where `a` and `b` are compared: the coarser grid inside both
/// datasets' ranges and the band.
fn grid(a: &Set, b: &Set, band: (f64, f64)) -> Vec<f64> {
    let lo = a.h.omega[0]
        .max(b.h.omega[0])
        .max(band.0)
        .max(a.from)
        .max(b.from);
    let hi = a.h.omega_range().1.min(b.h.omega_range().1).min(band.1);
    let inside = |s: &Set| -> Vec<f64> {
        s.h.omega
            .iter()
            .copied()
            .filter(|&w| w >= lo && w <= hi)
            .collect()
    };
    let (ga, gb) = (inside(a), inside(b));
    if ga.len() <= gb.len() { ga } else { gb }
}

/// Largest deviation of `q` between `a` and `b` on `ws`, and the ω where it is.
fn deviation(a: &HydroData, b: &HydroData, q: Q, ws: &[f64]) -> (f64, f64) {
    let mut worst = (0.0, f64::NAN);
    match q {
        Q::ArgF(d) => {
            let peak = ws
                .iter()
                .map(|&w| force(a, d, w).norm().max(force(b, d, w).norm()))
                .fold(0.0, f64::max);
            for &w in ws {
                let (fa, fb) = (force(a, d, w), force(b, d, w));
                if fa.norm().min(fb.norm()) < 0.1 * peak {
                    continue;
                }
                let ang = (fa * fb.conj()).arg().to_degrees().abs();
                if ang > worst.0 {
                    worst = (ang, w);
                }
            }
        }
        _ => {
            let peak = ws
                .iter()
                .map(|&w| value(a, q, w).abs().max(value(b, q, w).abs()))
                .fold(0.0, f64::max);
            for &w in ws {
                let dev = (value(a, q, w) - value(b, q, w)).abs() / peak;
                if dev > worst.0 {
                    worst = (dev, w);
                }
            }
        }
    }
    worst
}

fn c33(h: &HydroData) -> f64 {
    let k = h.require_dof(Dof::Heave).unwrap();
    h.hydrostatic[(k, k)] * RHO * G / (h.rho * h.g)
}

/// The displaced volume: the source's, else Capytaine's inertia matrix / ρ.
fn volume(h: &HydroData) -> f64 {
    h.displaced_volume
        .or_else(|| h.mass_matrix.as_ref().map(|m| m[(0, 0)] / h.rho))
        .unwrap()
}

/// Heave-alone optimal-damping power in a regular wave of height `height`
/// (frequency_domain::heave_power at B_pto = heave_optimal_damping), with the body's
/// mass the displaced mass `mass` (the same for every format).
fn optimal_power(h: &HydroData, mass: f64, period: f64, height: f64) -> f64 {
    let w = TAU / period;
    let a = value(h, Q::A(Dof::Heave), w);
    let b = value(h, Q::B(Dof::Heave), w);
    let f = force(h, Dof::Heave, w);
    let c = c33(h);
    let b_opt = heave_optimal_damping(mass, a, b, c, 0.0, w);
    heave_power(mass, a, b, c, f, b_opt, 0.0, w, height / 2.0)
}

/// One row of the table.
struct Row {
    body: &'static str,
    quantity: String,
    pair: String,
    dev: f64,
    at: String,
    tol: f64,
}

/// Compares every pair of `sets` on `quantities` within `band`, then C33, the
/// volume and the optimal power at `periods`; returns the table rows.
fn compare_body(
    body: &'static str,
    sets: &[Set],
    quantities: &[Q],
    band: (f64, f64),
    periods: &[f64],
    height: f64,
) -> Vec<Row> {
    let mut rows = Vec::new();
    for (i, a) in sets.iter().enumerate() {
        for b in &sets[i + 1..] {
            let pair = format!("{} – {}", a.label, b.label);
            let ws = grid(a, b, band);
            assert!(
                ws.len() >= 5,
                "{body} {pair}: only {} common frequencies",
                ws.len()
            );
            for &q in quantities {
                let (dev, w) = deviation(&a.h, &b.h, q, &ws);
                let tol = match q {
                    Q::ArgF(_) => TOL_PHASE_DEG,
                    _ => TOL_CODES,
                };
                rows.push(Row {
                    body,
                    quantity: q.name(),
                    pair: pair.clone(),
                    dev,
                    at: format!("ω = {w:.2}"),
                    tol,
                });
            }
            let rel = |x: f64, y: f64| (x - y).abs() / x.abs().max(y.abs());
            rows.push(Row {
                body,
                quantity: "C33".into(),
                pair: pair.clone(),
                dev: rel(c33(&a.h), c33(&b.h)),
                at: String::new(),
                tol: TOL_HYDROSTATICS,
            });
            rows.push(Row {
                body,
                quantity: "volume".into(),
                pair: pair.clone(),
                dev: rel(volume(&a.h), volume(&b.h)),
                at: String::new(),
                tol: TOL_HYDROSTATICS,
            });
            let mass = RHO * volume(&sets[0].h);
            let t_n = sets[0].h.heave_natural_period(mass).unwrap();
            for &t in periods {
                if TAU / t < a.from.max(b.from) {
                    continue;
                }
                let (pa, pb) = (
                    optimal_power(&a.h, mass, t, height),
                    optimal_power(&b.h, mass, t, height),
                );
                rows.push(Row {
                    body,
                    quantity: format!("P_opt, H = {height} m, T = {t} s"),
                    pair: pair.clone(),
                    dev: rel(pa, pb),
                    at: format!("{pa:.4e} / {pb:.4e} W"),
                    tol: if t >= t_n {
                        TOL_POWER_RESONANCE
                    } else {
                        TOL_POWER
                    },
                });
            }
        }
    }
    rows
}

fn print_and_check(rows: &[Row]) {
    println!("| body | quantity | formats | max deviation | where | tolerance |");
    println!("| --- | --- | --- | --- | --- | --- |");
    for r in rows {
        let (d, t) = if r.quantity.contains('°') {
            (format!("{:.2}°", r.dev), format!("{}°", r.tol))
        } else {
            (
                format!("{:.2} %", 100.0 * r.dev),
                format!("{} %", 100.0 * r.tol),
            )
        };
        println!(
            "| {} | {} | {} | {d} | {} | {t} |",
            r.body, r.quantity, r.pair, r.at
        );
    }
    let failed: Vec<String> = rows
        .iter()
        .filter(|r| r.dev.is_nan() || r.dev > r.tol)
        .map(|r| {
            format!(
                "{} {} {}: {:.4} > {}",
                r.body, r.quantity, r.pair, r.dev, r.tol
            )
        })
        .collect();
    assert!(
        failed.is_empty(),
        "outside tolerance:\n{}",
        failed.join("\n")
    );
}

#[test]
fn test_consistency_of_the_sphere_across_wamit_nemoh_aqwa_and_capytaine() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let rows = compare_body(
        "sphere",
        &sphere(&d),
        &QUANTITIES,
        (0.3, 2.0),
        &[4.0, 5.0, 6.0, 8.0],
        1.0,
    );
    print_and_check(&rows);
}

#[test]
fn test_consistency_of_the_cylinder_across_wamit_nemoh_aqwa_and_capytaine() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let rows = compare_body(
        "cylinder",
        &cylinder(&d),
        &QUANTITIES,
        (0.1, 7.5),
        &[1.5, 2.0, 2.5, 3.0],
        0.1,
    );
    print_and_check(&rows);
}

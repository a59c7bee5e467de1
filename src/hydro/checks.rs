//! Checks run on every dataset when it is loaded, and the A∞ estimate used when a
//! source has no ω = ∞ added mass.
//!
//! ```no_run
//! use wecstudy::hydro::HydroData;
//! # fn main() -> wecstudy::Result<()> {
//! let h = HydroData::load("sphere.out", &Default::default())?; // checks already run
//! for c in &h.checks {
//!     println!("[{}] {}: {}", if c.passed { "ok" } else { "!!" }, c.name, c.detail);
//! }
//! # Ok(()) }
//! ```
//!
//! | check | fatal | passes when |
//! | --- | --- | --- |
//! | finite values | yes | every A, B, F̂exc, C, A∞ (and A(0)) entry is finite |
//! | A symmetric, B symmetric | no | max_ω \|Xᵢⱼ − Xⱼᵢ\| ≤ 1 % of max(√(max\|Xᵢᵢ\| max\|Xⱼⱼ\|), 10⁻³ max\|Xₖₖ\|) |
//! | B diagonal non-negative | no | no Bₖₖ(ω) < 0 (BEM noise below zero is reported, with its size) |
//! | frequencies for the radiation fit | no | ≥ 20 frequencies, and every Bₖₖ at the highest ω ≤ 5 % of its peak |
//! | C33 positive | no | heave present and C33 > 0 |
//! | Haskind relation, heave | no | max_ω \|B₃₃ − B₃₃ᴴ\| ≤ [`HASKIND_TOL`] of max B₃₃ over the ω with B₃₃ ≥ 0, B₃₃ᴴ = k\|F̂₃\|²/(4ρg c_g) |
//!
//! # The Haskind check
//! The Haskind relations tie the radiation damping to the far field of the exciting force: for
//! mode j, B_jj(ω) = k/(8π ρ g c_g) ∫₀^{2π} |F̂_j(β)|² dβ (Newman 1962; Falnes, *Ocean waves and
//! oscillating systems*, ch. 5), with k the wave number and c_g the group velocity of the depth
//! the data were computed in (deep water: k = ω²/g, c_g = g/2ω). For heave of an axisymmetric
//! body |F̂₃| does not depend on the heading β, so the integral is 2π|F̂₃|² and
//! B₃₃ᴴ = k|F̂₃|²/(4ρ g c_g) (deep water: ω³|F̂₃|²/(2ρg³)). The same relation is the statement
//! that the largest power a heaving axisymmetric body absorbs, |F̂₃|²/(8B₃₃), is the wave power
//! flux J = ½ρg c_g |a|² times the width 1/k. A BEM code computes F̂₃ (diffraction) and B₃₃
//! (radiation) from different potentials, so their agreement measures the mesh and the solver,
//! and a wrong g, depth, or scale of either shows (ρ does not: both sides scale with it). The check
//! assumes the body is axisymmetric (the detail says so): for another hull a failure is
//! expected and means only that the one heading read is not representative.

use nalgebra::{DMatrix, DVector};

use super::dispersion::{group_velocity, wave_number};
use super::{Check, HydroData};
use crate::{Error, Result};

/// Relative asymmetry tolerated in A and B (BEM solvers' own asymmetry is ~1e-6 on smooth meshes).
pub const SYMMETRY_TOL: f64 = 0.01;
/// Fewest frequencies for a radiation fit.
pub const MIN_FREQUENCIES: usize = 20;
/// Bₖₖ at the highest frequency, as a fraction of its peak, below which B counts as decayed.
pub const DECAY_FRACTION: f64 = 0.05;
/// Largest |B₃₃ − B₃₃ᴴ| tolerated in the Haskind check, as a fraction of the peak B₃₃.
///
/// Why 3 %: on the shared datasets, each a different solver or mesh, the worst deviation is
/// 0.17 % (WAMIT hemisphere, 50 m), 0.23 % (WAMIT cylinder, 3 m), 1.24 % (Capytaine cylinder),
/// 1.29 % (the built-in buoy) and 1.51 % (Capytaine hemisphere): mesh discretisation error, so
/// twice the largest leaves room for another body's mesh. Data read with the wrong depth
/// (the WAMIT hemisphere's numeric files taken as deep water) deviate by 4.6 %, a wrong g or
/// a scaled B or F̂ by more. Frequencies where B₃₃ < 0 (already reported as not physical)
/// are not compared.
pub const HASKIND_TOL: f64 = 0.03;

fn check(name: &str, passed: bool, fatal: bool, detail: String) -> Check {
    Check {
        name: name.to_string(),
        passed,
        fatal,
        detail,
    }
}

/// The check recorded when A∞ was estimated (see [`estimate_added_mass_inf`]).
pub fn ainf_estimated_check(detail: String) -> Check {
    check(
        "A∞ given by the source",
        false,
        false,
        format!("estimated: {detail}"),
    )
}

/// Name of the check a WAMIT dataset carries when ρ is in neither the source nor the options
/// (the default [`super::DEFAULT_RHO`] was taken: every dimensional value scales with it).
pub const RHO_ASSUMED: &str = "water density assumed";
/// Name of the check a dataset carries when its report states ρ (WAMIT 7's `Water density:`).
pub const RHO_FROM_SOURCE: &str = "water density from the source";

/// Where a WAMIT dataset's ρ came from: `stated` (`"1000 kg/m³ at file:line"`) by the source,
/// else given by the user (`user`), else the default (the [`RHO_ASSUMED`] check, a note, not
/// a failure: the numeric files never state it).
pub fn rho_check(stated: Option<String>, rho: f64, user: bool) -> Check {
    match stated {
        Some(at) => check(RHO_FROM_SOURCE, true, false, at),
        None if user => check("water density given", true, false, format!("{rho} kg/m³")),
        None => check(
            RHO_ASSUMED,
            true,
            false,
            format!("not in the source: the default {rho} kg/m³ (give rho / --rho)"),
        ),
    }
}

/// Estimates A∞ from the highest frequencies by a least-squares fit of
/// A(ω) ≈ A∞ + α/ω² to each element over the top quarter of the frequencies
/// (at least 4 of them): the leading term of the high-frequency expansion of the
/// added mass. Returns the matrix and a description of the fit (window and how
/// far A at the highest frequency is from the estimate).
pub fn estimate_added_mass_inf(
    omega: &[f64],
    added_mass: &[DMatrix<f64>],
) -> Result<(DMatrix<f64>, String)> {
    let n_w = omega.len();
    if n_w < 4 || added_mass.len() != n_w {
        return Err(Error::numerical(format!(
            "A∞ is not in the data and cannot be estimated from {n_w} frequencies (need at least 4)"
        )));
    }
    let k0 = n_w - (n_w / 4).max(4);
    let (ws, ms) = (&omega[k0..], &added_mass[k0..]);
    // Normal equations of the 2-parameter linear fit in x = 1/ω².
    let xs: Vec<f64> = ws.iter().map(|w| 1.0 / (w * w)).collect();
    let m = xs.len() as f64;
    let (sx, sxx) = (
        xs.iter().sum::<f64>(),
        xs.iter().map(|x| x * x).sum::<f64>(),
    );
    let det = m * sxx - sx * sx;
    let nd = added_mass[0].nrows();
    let mut ainf = DMatrix::zeros(nd, nd);
    for r in 0..nd {
        for c in 0..nd {
            let sy: f64 = ms.iter().map(|a| a[(r, c)]).sum();
            let sxy: f64 = ms.iter().zip(&xs).map(|(a, x)| a[(r, c)] * x).sum();
            ainf[(r, c)] = if det.abs() > 0.0 {
                (sxx * sy - sx * sxy) / det
            } else {
                sy / m
            };
        }
    }
    let last = &added_mass[n_w - 1];
    let big = (0..nd).map(|k| ainf[(k, k)].abs()).fold(0.0, f64::max);
    let rel = (0..nd)
        .filter(|&k| ainf[(k, k)].abs() > 1e-3 * big)
        .map(|k| (last[(k, k)] - ainf[(k, k)]).abs() / ainf[(k, k)].abs().max(f64::MIN_POSITIVE))
        .fold(0.0, f64::max);
    let detail = format!(
        "A(ω) ≈ A∞ + α/ω² fitted over ω = {:.3}…{:.3} rad/s ({} frequencies); A at the highest ω differs from it by ≤ {:.2} % on the diagonal (modes with non-negligible added mass)",
        ws[0],
        ws[ws.len() - 1],
        ws.len(),
        100.0 * rel
    );
    Ok((ainf, detail))
}

fn all_finite_mat(ms: &[DMatrix<f64>]) -> bool {
    ms.iter().all(|m| m.iter().all(|v| v.is_finite()))
}

fn asymmetry(ms: &[DMatrix<f64>]) -> (f64, usize, usize, usize) {
    let n = ms.first().map_or(0, |m| m.nrows());
    let peak: Vec<f64> = (0..n)
        .map(|k| ms.iter().map(|m| m[(k, k)].abs()).fold(0.0, f64::max))
        .collect();
    let overall = peak.iter().copied().fold(0.0, f64::max);
    let mut worst = (0.0, 0, 0, 0);
    for (w, m) in ms.iter().enumerate() {
        for i in 0..n {
            for j in (i + 1)..n {
                // Modes with a negligible diagonal (e.g. yaw of an axisymmetric body) are
                // judged against 1e-3 of the largest diagonal, not against their own noise.
                let scale = (peak[i] * peak[j])
                    .sqrt()
                    .max(1e-3 * overall)
                    .max(f64::MIN_POSITIVE);
                let r = (m[(i, j)] - m[(j, i)]).abs() / scale;
                if r > worst.0 {
                    worst = (r, w, i, j);
                }
            }
        }
    }
    worst
}

/// Runs the checks on `h`, appending them to `h.checks`. Returns an error (naming
/// the source) when a fatal check fails; the other failures are only recorded.
pub fn run(h: &mut HydroData) -> Result<()> {
    let mut out = Vec::new();
    let dof_name = |k: usize| h.dofs.get(k).map_or("?", |d| d.name());

    // Finite values.
    let finite = all_finite_mat(&h.added_mass)
        && all_finite_mat(&h.damping)
        && h.excitation
            .iter()
            .all(|v: &DVector<_>| v.iter().all(|x| x.re.is_finite() && x.im.is_finite()))
        && h.hydrostatic.iter().all(|v| v.is_finite())
        && h.added_mass_inf.iter().all(|v| v.is_finite())
        && h.added_mass_zero
            .as_ref()
            .is_none_or(|m| m.iter().all(|v| v.is_finite()))
        && h.omega.iter().all(|w| w.is_finite() && *w > 0.0);
    out.push(check(
        "finite values",
        finite,
        true,
        if finite {
            "all coefficients are finite".into()
        } else {
            "some coefficients are NaN or infinite".into()
        },
    ));

    // Symmetry.
    for (name, ms) in [("A symmetric", &h.added_mass), ("B symmetric", &h.damping)] {
        let (r, w, i, j) = asymmetry(ms);
        let passed = r <= SYMMETRY_TOL;
        let detail = if h.n_dofs() < 2 {
            "one mode only".to_string()
        } else {
            format!(
                "largest |X_ij − X_ji| is {:.2e} of the diagonal scale ({}–{} at ω = {:.3} rad/s; tolerance {:.0e})",
                r,
                dof_name(i),
                dof_name(j),
                h.omega.get(w).copied().unwrap_or(f64::NAN),
                SYMMETRY_TOL
            )
        };
        out.push(check(name, passed, false, detail));
    }

    // B diagonal ≥ 0.
    let mut negatives = 0usize;
    let mut worst = (0.0f64, 0usize, 0usize); // (fraction of peak, k, ω index)
    for k in 0..h.n_dofs() {
        let peak = h
            .damping
            .iter()
            .map(|m| m[(k, k)])
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        for (w, m) in h.damping.iter().enumerate() {
            if m[(k, k)] < 0.0 {
                negatives += 1;
                let f = -m[(k, k)] / peak;
                if f > worst.0 {
                    worst = (f, k, w);
                }
            }
        }
    }
    out.push(check(
        "B diagonal non-negative",
        negatives == 0,
        false,
        if negatives == 0 {
            "B_kk(ω) ≥ 0 at every frequency".into()
        } else {
            format!(
                "{negatives} negative value(s); most negative: B({0}, {0}) at ω = {1:.3} rad/s is −{2:.2e} of its peak",
                dof_name(worst.1),
                h.omega[worst.2],
                worst.0
            )
        },
    ));

    // Enough frequencies for a radiation fit.
    let nw = h.omega.len();
    let mut undecayed = Vec::new();
    for k in 0..h.n_dofs() {
        let series: Vec<f64> = h.damping.iter().map(|m| m[(k, k)]).collect();
        let peak = series.iter().copied().fold(0.0, f64::max);
        // Modes with no damping to speak of (e.g. yaw of an axisymmetric body) are not judged.
        let scale = h
            .damping
            .iter()
            .flat_map(|m| (0..m.nrows()).map(move |d| m[(d, d)].abs()))
            .fold(0.0, f64::max);
        if peak <= 1e-6 * scale {
            continue;
        }
        let tail = series[nw - 1] / peak;
        if tail > DECAY_FRACTION {
            undecayed.push(format!("{} ({:.0} % of peak)", dof_name(k), 100.0 * tail));
        }
    }
    let (lo, hi) = h.omega_range();
    out.push(check(
        "frequencies for the radiation fit",
        nw >= MIN_FREQUENCIES && undecayed.is_empty(),
        false,
        format!(
            "{nw} frequencies, ω = {lo:.3}…{hi:.3} rad/s (need ≥ {MIN_FREQUENCIES}); {}",
            if undecayed.is_empty() {
                format!(
                    "B has decayed below {:.0} % of its peak at the highest ω",
                    100.0 * DECAY_FRACTION
                )
            } else {
                format!(
                    "B has not decayed at the highest ω for {}",
                    undecayed.join(", ")
                )
            }
        ),
    ));

    // Heave stiffness.
    if let Some(k) = h.dof_index(super::Dof::Heave) {
        let c33 = h.hydrostatic[(k, k)];
        out.push(check(
            "C33 positive",
            c33 > 0.0,
            false,
            format!("C33 = {c33:.4e} N/m"),
        ));
    }

    if let Some(k) = h.dof_index(super::Dof::Heave) {
        out.push(haskind_heave(h, k));
    }

    let fatal: Vec<String> = out
        .iter()
        .filter(|c| c.fatal && !c.passed)
        .map(|c| format!("{}: {}", c.name, c.detail))
        .collect();
    h.checks.extend(out);
    if !fatal.is_empty() {
        return Err(Error::file(
            &h.source,
            format!("failed check(s): {}", fatal.join("; ")),
        ));
    }
    Ok(())
}

/// The heave damping the Haskind relation gives from the excitation force, kg/s, at each data
/// frequency: B₃₃ᴴ = k|F̂₃|²/(4ρ g c_g) (module docs; an axisymmetric body).
pub fn haskind_heave_damping(h: &HydroData, k: usize) -> Vec<f64> {
    h.omega
        .iter()
        .zip(&h.excitation)
        .map(|(&w, x)| {
            let kw = wave_number(w, h.g, h.depth);
            let cg = group_velocity(w, h.g, h.depth);
            kw * x[k].norm_sqr() / (4.0 * h.rho * h.g * cg)
        })
        .collect()
}

/// The Haskind check of heave (module docs): the worst deviation and where it is.
fn haskind_heave(h: &HydroData, k: usize) -> Check {
    let hk = haskind_heave_damping(h, k);
    let peak = h.damping.iter().map(|m| m[(k, k)]).fold(0.0, f64::max);
    let name = "Haskind relation, heave";
    if peak.is_nan() || peak <= 0.0 {
        return check(
            name,
            false,
            false,
            "B33 is nowhere positive: the relation cannot be checked".into(),
        );
    }
    let (mut worst, mut at, mut skipped) = (0.0f64, 0usize, 0usize);
    for (i, (m, bh)) in h.damping.iter().zip(&hk).enumerate() {
        if m[(k, k)] < 0.0 {
            skipped += 1; // not physical: reported by "B diagonal non-negative"
            continue;
        }
        let e = (m[(k, k)] - bh).abs() / peak;
        if e > worst || !e.is_finite() {
            worst = e;
            at = i;
        }
    }
    let b = h.damping[at][(k, k)];
    check(
        name,
        worst <= HASKIND_TOL,
        false,
        format!(
            "B33 vs k|F3|²/(4ρg c_g) (axisymmetric body, {} water): worst |ΔB| = {:.2} % of peak B33 at ω = {:.3} rad/s (B33 {:.4e}, Haskind {:.4e} kg/s; tolerance {:.0} %){}",
            match h.depth {
                Some(d) => format!("{d} m"),
                None => "deep".to_string(),
            },
            100.0 * worst,
            h.omega[at],
            b,
            hk[at],
            100.0 * HASKIND_TOL,
            if skipped > 0 {
                format!("; {skipped} frequency(ies) with B33 < 0 not compared")
            } else {
                String::new()
            }
        ),
    )
}

//! Radiation force: impulse response, passive state-space fit, stacked model, convolution.
//!
//! Synthetic tests use a `HydroData` built from a closed-form passive kernel
//! K̂(s) = Σ kₙ s/(s² + 2ζₙωₙ s + ωₙ²) (4 states, K̂(0) = 0, Re K̂(iω) ≥ 0), so that
//! A(ω) − A∞ = Im K̂/ω, B(ω) = Re K̂ and K(t) are known exactly.

use crate::common;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use wecstudy::hydro::{Dof, HydroData, LoadOptions};
use wecstudy::radiation::*;

/// (k, ω₀, ζ) of the synthetic terms.
const TERMS: [(f64, f64, f64); 2] = [(2.0e4, 0.8, 0.4), (5.0e3, 2.0, 0.3)];
const A_INF: f64 = 1.0e5;

fn khat(s: Complex64) -> Complex64 {
    TERMS
        .iter()
        .map(|&(k, w0, z)| k * s / (s * s + 2.0 * z * w0 * s + w0 * w0))
        .sum()
}

/// K(t) of the synthetic kernel: inverse Laplace of k s/(s² + 2ζω₀s + ω₀²).
fn k_exact(t: f64) -> f64 {
    TERMS
        .iter()
        .map(|&(k, w0, z)| {
            let wd = w0 * (1.0 - z * z).sqrt();
            k * (-z * w0 * t).exp() * ((wd * t).cos() - z * w0 / wd * (wd * t).sin())
        })
        .sum()
}

fn synthetic(omega: Vec<f64>) -> HydroData {
    let m = |x: f64| DMatrix::from_element(1, 1, x);
    HydroData {
        name: "synthetic".into(),
        source: "synthetic".into(),
        rho: 1025.0,
        g: 9.81,
        depth: None,
        dofs: vec![Dof::Heave],
        added_mass: omega
            .iter()
            .map(|&w| m(A_INF + khat(Complex64::new(0.0, w)).im / w))
            .collect(),
        damping: omega
            .iter()
            .map(|&w| m(khat(Complex64::new(0.0, w)).re))
            .collect(),
        excitation: omega
            .iter()
            .map(|_| DVector::from_element(1, Complex64::new(0.0, 0.0)))
            .collect(),
        omega,
        heading_deg: 0.0,
        added_mass_zero: None,
        added_mass_inf: m(A_INF),
        added_mass_inf_estimated: false,
        hydrostatic: m(1.0e5),
        displaced_volume: None,
        froude_krylov: None,
        mass_matrix: None,
        checks: vec![],
    }
}

fn synthetic_default() -> HydroData {
    synthetic((1..=200).map(|k| 0.025 * k as f64).collect())
}

/// An irregular velocity (sum of sines in the wave band, smooth start), m/s, at spacing dt.
fn irregular_velocity(dt: f64, t_end: f64) -> Vec<f64> {
    let n = (t_end / dt) as usize + 1;
    let comps: Vec<(f64, f64, f64)> = (0..25)
        .map(|k| {
            (
                0.3 + 0.07 * k as f64,
                0.3 / (1.0 + 0.2 * k as f64),
                1.7 * k as f64 * k as f64,
            )
        })
        .collect();
    (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            let ramp = if t < 20.0 {
                0.5 * (1.0 - (std::f64::consts::PI * t / 20.0).cos())
            } else {
                1.0
            };
            ramp * comps
                .iter()
                .map(|&(w, a, p)| a * (w * t + p).sin())
                .sum::<f64>()
        })
        .collect()
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

fn rel_rms(a: &[f64], b: &[f64]) -> f64 {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    rms(&d) / rms(b)
}

fn assert_stable_with_floor(p: &PairFit, zeta: f64) {
    for pole in &p.poles {
        assert!(pole.re < 0.0, "unstable pole {pole}");
        assert!(
            -pole.re >= zeta * pole.norm() * (1.0 - 1e-9),
            "pole {pole} below the damping floor {zeta}"
        );
    }
}

#[test]
fn impulse_response_matches_closed_form_kernel() {
    // Data to 40 rad/s (B ~ ω⁻¹ there is what the ω⁻² tail continues only roughly): the
    // remaining error is the tail, bounded by (2/π)∫_{ω_N}^∞ B ≈ 1 % of K(0).
    let hydro = synthetic((1..=1600).map(|k| 0.025 * k as f64).collect());
    let t: Vec<f64> = (0..400).map(|k| 0.05 * k as f64).collect();
    let kt = impulse_response(&hydro, 0, 0, &t, &KernelOptions::default()).unwrap();
    let k0 = k_exact(0.0);
    for (tt, k) in t.iter().zip(&kt) {
        assert!(
            (k - k_exact(*tt)).abs() < 0.01 * k0,
            "K({tt}) = {k}, exact {}",
            k_exact(*tt)
        );
    }
    // Away from t = 0 the truncation acts as a smooth low-pass and the error is far smaller.
    for (tt, k) in t.iter().zip(&kt).filter(|(t, _)| **t >= 1.0) {
        assert!(
            (k - k_exact(*tt)).abs() < 1e-3 * k0,
            "K({tt}) = {k}, exact {}",
            k_exact(*tt)
        );
    }
}

#[test]
fn synthetic_kernel_is_recovered_at_its_own_order() {
    let hydro = synthetic_default();
    let rf = fit(
        &hydro,
        &FitOptions {
            r2_target: 0.9999,
            ..Default::default()
        },
    )
    .unwrap();
    let p = &rf.pairs[0];
    println!(
        "synthetic: order {} poles {:?} R² A {:.6} B {:.6} K {:.6}",
        p.order, p.poles, p.r2_a, p.r2_b, p.r2_k
    );
    assert!(p.order <= 4, "a 4-state kernel needed {} states", p.order);
    assert!(
        p.r2_a > 0.9999 && p.r2_b > 0.9999,
        "R² A {} B {}",
        p.r2_a,
        p.r2_b
    );
    // True poles −ζω₀ ± iω₀√(1−ζ²).
    for &(_, w0, z) in &TERMS {
        let truth = Complex64::new(-z * w0, w0 * (1.0 - z * z).sqrt());
        let best = p
            .poles
            .iter()
            .map(|q| (q - truth).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(
            best < 1e-3 * w0,
            "pole {truth} not recovered (nearest at {best})"
        );
    }
}

#[test]
fn fitted_kernel_is_zero_at_dc_stable_and_certified_passive() {
    let hydro = synthetic_default();
    for order in [2, 3, 4, 6] {
        let rf = fit(
            &hydro,
            &FitOptions {
                order: Some(order),
                ..Default::default()
            },
        )
        .unwrap();
        let p = &rf.pairs[0];
        assert_eq!(p.order, order);
        assert_eq!(p.ss.n_states(), order);
        let scale = p.transfer(1.0).norm();
        assert!(
            p.ss.transfer(Complex64::new(0.0, 0.0)).norm() < 1e-6 * scale,
            "K̂(0) ≠ 0 at order {order}"
        );
        assert!(p.passivity_certified, "order {order} not certified");
        assert!(
            p.passivity_margin > -1e-6 * scale,
            "margin {} at order {order}",
            p.passivity_margin
        );
        assert!(
            p.hf_coefficient >= -1e-9 * scale,
            "Re K̂ ~ {}/ω² at high frequency",
            p.hf_coefficient
        );
        assert_stable_with_floor(p, FitOptions::default().min_damping_ratio);
    }
}

#[test]
fn state_space_realisation_matches_pole_residue_form() {
    let hydro = synthetic_default();
    let p = fit(
        &hydro,
        &FitOptions {
            order: Some(5),
            ..Default::default()
        },
    )
    .unwrap()
    .pairs
    .remove(0);
    for w in [0.01, 0.3, 1.0, 3.0, 30.0] {
        let a = p.ss.transfer(Complex64::new(0.0, w));
        let b = p.transfer(w);
        assert!(
            (a - b).norm() <= 1e-9 * b.norm().max(1.0),
            "ω = {w}: {a} vs {b}"
        );
    }
    // K̂(t) = cᵀ e^{At} b against the poles and residues.
    for t in [0.0, 0.7, 3.0] {
        let pr: f64 = p
            .poles
            .iter()
            .zip(&p.residues)
            .map(|(q, r)| (r * (q * t).exp()).re)
            .sum();
        assert!(
            (pr - p.impulse(t)).abs() <= 1e-9 * p.k0.abs(),
            "t = {t}: {pr} vs {}",
            p.impulse(t)
        );
    }
}

#[test]
fn stacked_model_derivatives_equal_the_dense_state_space() {
    let hydro = synthetic_default();
    let rf = fit(
        &hydro,
        &FitOptions {
            order: Some(5),
            ..Default::default()
        },
    )
    .unwrap();
    let model = RadiationModel::from_fit(&rf);
    let ss = &rf.pairs[0].ss;
    assert_eq!(model.n_states(), 5);
    let z: Vec<f64> = (0..5).map(|k| 0.3 * k as f64 - 0.5).collect();
    let u = [0.7];
    let mut dz = vec![0.0; 5];
    model.derivatives(&z, &u, &mut dz);
    let dense = &ss.a * DVector::from_column_slice(&z) + &ss.b * u[0];
    for k in 0..5 {
        assert!((dz[k] - dense[k]).abs() < 1e-12 * dense.norm(), "state {k}");
    }
    let mut f = [123.0];
    model.force(&z, &u, &mut f);
    let y: f64 = ss.c.iter().zip(&z).map(|(c, z)| c * z).sum();
    assert!(
        (f[0] + y).abs() < 1e-12 * y.abs().max(1.0),
        "µ = {} but −cᵀz = {}",
        f[0],
        -y
    );
}

#[test]
fn state_space_force_matches_direct_convolution_within_one_percent_synthetic() {
    let hydro = synthetic_default();
    let dt = 0.01;
    let v = irregular_velocity(dt, 200.0);
    let rf = fit(
        &hydro,
        &FitOptions {
            r2_target: 0.9999,
            ..Default::default()
        },
    )
    .unwrap();
    let ss_force = RadiationModel::from_fit(&rf).force_history(dt, &v).unwrap();
    let conv_force = Convolution::new(&hydro, dt, 60.0, &KernelOptions::default())
        .unwrap()
        .force_history(&v)
        .unwrap();
    let e = rel_rms(&ss_force, &conv_force);
    println!(
        "synthetic: state-space vs convolution RMS error {:.3} %",
        100.0 * e
    );
    assert!(e < 0.01, "RMS difference {e}");
}

#[test]
fn fixed_two_state_order_gives_two_states() {
    let hydro = synthetic_default();
    let rf = fit(
        &hydro,
        &FitOptions {
            order: Some(2),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(rf.pairs[0].order, 2);
    assert_eq!(RadiationModel::from_fit(&rf).n_states(), 2);
}

#[test]
fn bad_options_give_errors_naming_the_field() {
    let hydro = synthetic_default();
    let e = fit(
        &hydro,
        &FitOptions {
            order: Some(0),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("order"), "{e}");
    let e = fit(
        &hydro,
        &FitOptions {
            pairs: PairSelection::Listed(vec![(0, 3)]),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("pairs"), "{e}");
    let e = fit(
        &hydro,
        &FitOptions {
            min_damping_ratio: 1.5,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("min_damping_ratio"), "{e}");
    let e = Convolution::new(&hydro, -0.1, 10.0, &KernelOptions::default()).unwrap_err();
    assert!(e.to_string().contains("dt"), "{e}");
    let e = impulse_response(&hydro, 0, 0, &[f64::NAN], &KernelOptions::default()).unwrap_err();
    assert!(e.to_string().contains("`t`"), "{e}");
}

#[test]
fn spikes_and_negative_damping_are_cleaned_before_the_transform() {
    let mut hydro = synthetic_default();
    let peak = hydro.damping.iter().map(|m| m[(0, 0)]).fold(0.0, f64::max);
    hydro.damping[80][(0, 0)] += 3.0 * peak; // an irregular-frequency spike
    hydro.damping[199][(0, 0)] = -0.01 * peak; // BEM noise at the top
    let d = pair_data(&hydro, 0, 0, &KernelOptions::default()).unwrap();
    assert_eq!(d.spikes, vec![80]);
    assert_eq!(d.clipped, 1);
    let clean = synthetic_default();
    let expected = 0.5 * (clean.damping[79][(0, 0)] + clean.damping[81][(0, 0)]);
    assert!((d.damping[80] - expected).abs() < 1e-9 * peak);
    assert_eq!(d.damping[199], 0.0);
}

// ---------------------------------------------------------------------------------------------
// Real data: the shared WAMIT hemisphere (r = 5 m, h = 50 m) and the built-in buoy, heave.

fn sphere_heave() -> Option<HydroData> {
    let dir = common::shared_data()?;
    let path = dir.join("wamit/sphere_r5_h50/sphere.out");
    let hydro = HydroData::load(&path.to_string_lossy(), &LoadOptions::default()).unwrap();
    Some(hydro.select_dofs(&[Dof::Heave]).unwrap())
}

/// The built-in buoy: its data is compiled in, so failing to load it is a failure.
fn builtin_full() -> HydroData {
    HydroData::builtin().expect("the built-in buoy is compiled into the crate")
}

fn builtin_heave() -> HydroData {
    builtin_full().select_dofs(&[Dof::Heave]).unwrap()
}

/// Every BEM dataset at hand, full DOF set: the built-in buoy and the WAMIT hemisphere.
fn bem_full() -> Vec<(&'static str, HydroData)> {
    let mut v = Vec::new();
    v.push(("built-in buoy", builtin_full()));
    if let Some(dir) = common::shared_data() {
        let path = dir.join("wamit/sphere_r5_h50/sphere.out");
        v.push((
            "WAMIT hemisphere",
            HydroData::load(&path.to_string_lossy(), &LoadOptions::default()).unwrap(),
        ));
    }
    v
}

fn bem_heave() -> Vec<(&'static str, HydroData)> {
    bem_full()
        .into_iter()
        .map(|(n, h)| (n, h.select_dofs(&[Dof::Heave]).unwrap()))
        .collect()
}

fn assert_heave_fit_meets_the_issue(name: &str, hydro: &HydroData) -> PairFit {
    let opts = FitOptions::default();
    let p = fit(hydro, &opts).unwrap().pairs.remove(0);
    println!(
        "{name} heave: order {} R² A {:.5} B {:.5} K {:.5} margin {:.3e} certified {} poles {:?}",
        p.order, p.r2_a, p.r2_b, p.r2_k, p.passivity_margin, p.passivity_certified, p.poles
    );
    assert!(
        p.r2_a >= 0.99 && p.r2_b >= 0.99 && p.r2_k >= 0.99,
        "{name}: R² below 0.99"
    );
    assert!(p.order <= 10, "{name}: {} states is not a handful", p.order);
    assert!(p.passivity_certified, "{name}: not certified passive");
    let bmax = p.data.damping.iter().fold(0.0f64, |a, v| a.max(*v));
    assert!(
        p.passivity_margin >= -1e-6 * bmax,
        "{name}: margin {}",
        p.passivity_margin
    );
    assert_stable_with_floor(&p, opts.min_damping_ratio);
    p
}

#[test]
fn wamit_hemisphere_heave_fit_reaches_r2_099_passive_and_stable() {
    let Some(hydro) = sphere_heave() else { return };
    assert_heave_fit_meets_the_issue("WAMIT hemisphere", &hydro);
}

#[test]
fn builtin_buoy_heave_fit_reaches_r2_099_passive_and_stable() {
    let hydro = builtin_heave();
    assert_heave_fit_meets_the_issue("built-in buoy", &hydro);
}

fn non_passive_unconstrained_is_repaired(name: &str, hydro: &HydroData) {
    // Some order's unconstrained least-squares residues are non-passive …
    let mut found = None;
    for order in 2..=12 {
        let free = fit(
            hydro,
            &FitOptions {
                order: Some(order),
                passivity: false,
                ..Default::default()
            },
        )
        .unwrap();
        if free.pairs[0].passivity_margin < 0.0 && !free.pairs[0].passivity_certified {
            found = Some((order, free.pairs[0].passivity_margin));
            break;
        }
    }
    let (order, free_margin) =
        found.unwrap_or_else(|| panic!("{name}: every unconstrained fit was passive"));
    // … and the constrained fit of that order is certified passive.
    let p = fit(
        hydro,
        &FitOptions {
            order: Some(order),
            ..Default::default()
        },
    )
    .unwrap()
    .pairs
    .remove(0);
    let bmax = p.data.damping.iter().fold(0.0f64, |a, v| a.max(*v));
    println!(
        "{name}: order {order} unconstrained margin {free_margin:.3e}, constrained {:.3e} (peak B {bmax:.3e})",
        p.passivity_margin
    );
    assert!(
        free_margin < -1e-4 * bmax,
        "{name}: violation {free_margin} too small to prove anything"
    );
    assert!(
        p.passivity_certified && p.passivity_margin >= -1e-6 * bmax,
        "{name}: margin {}",
        p.passivity_margin
    );
}

#[test]
fn unconstrained_fit_can_be_non_passive_and_the_constraint_removes_it() {
    for (name, h) in bem_heave() {
        non_passive_unconstrained_is_repaired(name, &h);
    }
}

fn ss_vs_convolution(name: &str, hydro: &HydroData) {
    // An irregular velocity in the wave band; fit at R² ≥ 0.999 (the automatic order at the
    // default 0.99 is reported beside it: R² 0.99 on K means a few % on the force).
    let dt = 0.01;
    let v = irregular_velocity(dt, 200.0);
    let conv = Convolution::new(hydro, dt, 100.0, &KernelOptions::default())
        .unwrap()
        .force_history(&v)
        .unwrap();
    let mut errs = Vec::new();
    for target in [0.99, 0.999] {
        let rf = fit(
            hydro,
            &FitOptions {
                r2_target: target,
                ..Default::default()
            },
        )
        .unwrap();
        let ss = RadiationModel::from_fit(&rf).force_history(dt, &v).unwrap();
        let e = rel_rms(&ss, &conv);
        println!(
            "{name}: R² target {target}: order {} → RMS difference to convolution {:.3} %",
            rf.pairs[0].order,
            100.0 * e
        );
        errs.push(e);
    }
    assert!(
        errs[1] < 0.01,
        "{name}: state-space vs convolution {:.3} %",
        100.0 * errs[1]
    );
}

#[test]
fn state_space_force_matches_direct_convolution_within_one_percent_on_bem_data() {
    for (name, h) in bem_heave() {
        ss_vs_convolution(name, &h);
    }
}

#[test]
fn figure_4_5_forces_are_produced_for_a_latched_motion() {
    // A latched heave motion: the buoy is held (q̇ = 0) after each velocity zero and released
    // for a half-natural-period stroke, twice per 8 s wave period.
    for (name, hydro) in bem_full() {
        figure_4_5_for(name, &hydro);
    }
}

fn figure_4_5_for(name: &str, hydro: &HydroData) {
    let dt = 0.02;
    let (tw, ts) = (8.0, 1.5);
    let v: Vec<f64> = (0..(80.0 / dt) as usize)
        .map(|n| {
            let t = n as f64 * dt;
            let phase = t % (tw / 2.0);
            let sign = if ((t / (tw / 2.0)) as usize).is_multiple_of(2) {
                1.0
            } else {
                -1.0
            };
            if phase < ts {
                sign * 1.5 * (std::f64::consts::PI * phase / ts).sin()
            } else {
                0.0
            }
        })
        .collect();
    // The high-order model at R² ≥ 0.999 (the thesis compared 2 states with 21).
    let opts = FitOptions {
        r2_target: 0.999,
        ..Default::default()
    };
    let f = heave_radiation_forces(hydro, dt, &v, 2, &opts).unwrap();
    assert_eq!(f.low_fit.order, 2);
    assert_eq!(f.convolution.len(), v.len());
    let e_high = rel_rms(&f.high_order, &f.convolution);
    let e_low = rel_rms(&f.low_order, &f.convolution);
    println!(
        "figure 4.5 ({name}, latched): 2-state error {:.2} %, {}-state error {:.2} %",
        100.0 * e_low,
        f.high_fit.order,
        100.0 * e_high
    );
    assert!(
        e_high < e_low,
        "the high-order model should be closer to the convolution"
    );
    assert!(e_high < 0.02, "high-order error {e_high}");
}

#[test]
fn couplings_are_fitted_and_the_stacked_matrix_is_passive_on_the_grid() {
    for (name, full) in bem_full() {
        let hydro = full
            .select_dofs(&[Dof::Surge, Dof::Heave, Dof::Pitch])
            .unwrap();
        couplings_for(name, &hydro);
    }
}

fn couplings_for(name: &str, hydro: &HydroData) {
    let rf = fit(
        hydro,
        &FitOptions {
            pairs: PairSelection::Couplings { threshold: 0.01 },
            ..Default::default()
        },
    )
    .unwrap();
    let n = hydro.n_dofs();
    assert!(
        rf.pairs.len() > n,
        "no coupling fitted for {:?}",
        hydro.dofs
    );
    let model = RadiationModel::from_fit(&rf);
    let coupled: usize = rf
        .pairs
        .iter()
        .filter(|p| p.i != p.j)
        .map(|p| 2 * p.order)
        .sum();
    let diag: usize = rf
        .pairs
        .iter()
        .filter(|p| p.i == p.j)
        .map(|p| p.order)
        .sum();
    assert_eq!(model.n_states(), diag + coupled);
    let scale = rf
        .pairs
        .iter()
        .map(|p| p.data.damping.iter().fold(0.0f64, |a, v| a.max(v.abs())))
        .fold(0.0, f64::max);
    println!(
        "{name} coupled fit: {} pairs, {} states, matrix margin {:.3e} (peak B {scale:.3e})",
        rf.pairs.len(),
        model.n_states(),
        rf.matrix_passivity_margin
    );
    assert!(
        rf.matrix_passivity_margin > -1e-6 * scale,
        "stacked Re K̂ has eigenvalue {}",
        rf.matrix_passivity_margin
    );
}

#[test]
fn coarse_grid_fit_is_certified_passive_on_an_independent_dense_grid() {
    let Some(hydro) = sphere_heave() else { return };
    let opts = FitOptions {
        order: Some(4),
        grid_points: 4,
        ..Default::default()
    };
    let p = fit(&hydro, &opts).unwrap().pairs.remove(0);
    let initial = 4 + p.data.omega.len();
    let bmax = p.data.damping.iter().fold(0.0f64, |a, v| a.max(*v));
    // An independent dense check, far beyond the data on both sides.
    let dense = (0..20000).map(|k| 1e-4 * 1e8f64.powf(k as f64 / 19999.0));
    let worst = dense.map(|w| p.damping(w)).fold(f64::INFINITY, f64::min);
    println!(
        "coarse grid: {} → {} points, certified {}, dense min Re K̂ {worst:.3e}",
        initial,
        p.grid.len(),
        p.passivity_certified
    );
    assert!(p.passivity_certified);
    assert!(
        worst >= -1e-6 * bmax,
        "Re K̂ = {worst} somewhere on the dense grid"
    );
}

#[test]
fn fit_parquet_holds_data_and_fit_and_leaves_no_temporary_file() {
    use polars::prelude::{ParquetReader, SerReader};
    let hydro = synthetic_default();
    let rf = fit(&hydro, &FitOptions::default()).unwrap();
    let dir = common::temp_dir("radiation-fit-parquet");
    let path = dir.join("fit.parquet");
    wecstudy::output::fit::write_fit(&rf, &path).unwrap();
    let df = ParquetReader::new(std::fs::File::open(&path).unwrap())
        .finish()
        .unwrap();
    let p = &rf.pairs[0];
    assert_eq!(
        df.height(),
        2 * p.data.omega.len() + p.t.len() + p.grid.len()
    );
    let names: Vec<String> = df
        .get_column_names()
        .iter()
        .map(|s| s.to_string())
        .collect();
    assert_eq!(names, ["pair", "domain", "x", "quantity", "data", "fit"]);
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name())
        .collect();
    assert_eq!(leftovers.len(), 1, "{leftovers:?}");
    // A directory that does not exist: an error, and nothing written.
    let bad = dir.join("missing/fit.parquet");
    assert!(wecstudy::output::fit::write_fit(&rf, &bad).is_err());
    assert!(!bad.exists());
}

/// `wecstudy simulate` (through `Model::load`) and `wecstudy fit` with its defaults
/// (`FitOptions::default()`: automatic order to R² 0.9999, diagonal pairs, at most 20 states,
/// then the power check on 0.5–2 ω_N of the same body, `simulation::fit_check`) fit a
/// heave-only body identically: the same order, poles and residues.
#[test]
fn the_simulation_and_the_fit_command_choose_the_same_radiation_model() {
    use wecstudy::simulation::Model;
    use wecstudy::simulation::config::DeviceConfig;
    let mut sources = vec!["builtin".to_string()];
    if let Some(dir) = common::shared_data() {
        sources.push(
            dir.join("wamit/sphere_r5_h50/sphere.out")
                .to_string_lossy()
                .into_owned(),
        );
    }
    for src in sources {
        let model = Model::load(&DeviceConfig {
            hydro: src.clone(),
            ..DeviceConfig::default()
        })
        .unwrap();
        let hydro = HydroData::load(&src, &LoadOptions::default())
            .unwrap()
            .select_dofs(&[Dof::Heave])
            .unwrap();
        assert_eq!(
            FitOptions::for_body(None, wecstudy::radiation::fit::DEFAULT_R2_TARGET, 1),
            FitOptions::default()
        );
        // `wecstudy fit SRC --mass 25000`: the device's mass, the band a model without a sea takes.
        let body = wecstudy::cli::fit::check_body(&hydro, Some(25_000.0))
            .unwrap()
            .unwrap();
        let band = wecstudy::cli::fit::default_band(&body, &hydro);
        let (cli, _) = wecstudy::simulation::fit_check::fit_checked(
            &body,
            &hydro,
            &FitOptions::default(),
            band,
            0.0,
            wecstudy::simulation::fit_check::DEFAULT_POWER_TOLERANCE,
        )
        .unwrap();
        let (a, b) = (&model.fit.pairs[0], &cli.pairs[0]);
        println!("{src}: simulation order {}, fit order {}", a.order, b.order);
        assert_eq!(a.order, b.order, "{src}");
        assert_eq!(a.poles, b.poles, "{src}");
        assert_eq!(a.residues, b.residues, "{src}");
    }
}

//! Sea states, spectra, discretisation and the excitation force in time (issue 4).

use crate::common;

use std::f64::consts::{PI, TAU};

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use wecstudy::hydro::{Dof, HydroData};
use wecstudy::waves::synthesis::{FFT_TOL, synthesise};
use wecstudy::waves::{
    Discretisation, Normalisation, Ramp, SeaState, Spectrum, SpectrumShape, WaveComponents,
    WaveExcitation, seed_from_f64, te_over_tp,
};

pub(crate) const RHO: f64 = 1025.0;
pub(crate) const G: f64 = 9.81;

/// A heave + pitch body whose F̂exc(ω) is known in closed form on 0.05…`w_max` rad/s:
/// heave 1e5/(1+ω²) e^{−0.4iω} N/m, pitch 3e5 ω/(1+ω²) e^{+1.1i} N·m/m.
pub(crate) fn hydro(w_max: f64) -> HydroData {
    let omega: Vec<f64> = (0..400)
        .map(|i| 0.05 + i as f64 * (w_max - 0.05) / 399.0)
        .collect();
    let n = 2;
    HydroData {
        name: "test".into(),
        source: "test:closed-form".into(),
        rho: RHO,
        g: G,
        depth: None,
        dofs: vec![Dof::Heave, Dof::Pitch],
        added_mass: vec![DMatrix::zeros(n, n); omega.len()],
        damping: vec![DMatrix::zeros(n, n); omega.len()],
        excitation: omega
            .iter()
            .map(|&w| DVector::from_vec(vec![fexc_heave(w), fexc_pitch(w)]))
            .collect(),
        omega,
        heading_deg: 0.0,
        added_mass_zero: None,
        added_mass_inf: DMatrix::zeros(n, n),
        added_mass_inf_estimated: true,
        hydrostatic: DMatrix::zeros(n, n),
        displaced_volume: None,
        froude_krylov: None,
        mass_matrix: None,
        checks: Vec::new(),
    }
}
fn fexc_heave(w: f64) -> Complex64 {
    Complex64::from_polar(1e5 / (1.0 + w * w), -0.4 * w)
}
fn fexc_pitch(w: f64) -> Complex64 {
    Complex64::from_polar(3e5 * w / (1.0 + w * w), 1.1)
}

/// MHKiT's `jonswap_spectrum(f, Tp, Hs, gamma)` (mhkit.wave.resource), written out:
/// S(f) = C · A_PM f⁻⁵ exp(−B_PM f⁻⁴) · γ^exp(−(f−fp)²/(2σ²fp²)), B_PM = (5/4) Tp⁻⁴,
/// A_PM = B_PM (Hs/2)², C = 1 − 0.287 ln γ, σ = 0.07 for f ≤ fp else 0.09; m²/Hz.
fn mhkit_jonswap(f: f64, tp: f64, hs: f64, gamma: f64) -> f64 {
    let b_pm = 1.25 * (1.0 / tp).powi(4);
    let a_pm = b_pm * (hs / 2.0).powi(2);
    let s_f = a_pm * f.powi(-5) * (-b_pm * f.powi(-4)).exp();
    let fp = 1.0 / tp;
    let sig = if f <= fp { 0.07 } else { 0.09 };
    let gf = gamma.powf((-(f - fp).powi(2) / (2.0 * sig * sig * fp * fp)).exp());
    (1.0 - 0.287 * gamma.ln()) * s_f * gf
}

#[test]
fn jonswap_iec_form_equals_mhkit_jonswap_spectrum() {
    for &(f, tp, hs, gamma) in &[
        (0.08, 10.0, 2.0, 3.3),
        (0.1, 10.0, 2.0, 3.3),
        (0.15, 8.0, 3.0, 2.0),
        (0.06, 12.0, 1.5, 5.0),
        (0.3, 6.0, 1.0, 1.0),
    ] {
        let s = Spectrum::new(SpectrumShape::jonswap(gamma), hs, tp, Normalisation::Iec).unwrap();
        // S(ω) dω = S(f) df with ω = 2πf.
        let ours = s.density(TAU * f) * TAU;
        let theirs = mhkit_jonswap(f, tp, hs, gamma);
        assert!(
            (ours / theirs - 1.0).abs() < 1e-12,
            "f={f} Tp={tp} Hs={hs} γ={gamma}: {ours} vs {theirs}"
        );
    }
}

#[test]
fn exact_normalisation_has_the_mhkit_shape_and_m0_hs2_over_16() {
    let (hs, tp) = (2.5, 9.0);
    let exact = Spectrum::new(SpectrumShape::jonswap(3.3), hs, tp, Normalisation::Exact).unwrap();
    let iec = Spectrum::new(SpectrumShape::jonswap(3.3), hs, tp, Normalisation::Iec).unwrap();
    assert!((exact.moment(0).unwrap() / (hs * hs / 16.0) - 1.0).abs() < 1e-10);
    let ratio = exact.density(0.6) / iec.density(0.6);
    for w in [0.4, 0.7, 0.75, 1.0, 2.0] {
        assert!(
            (exact.density(w) / iec.density(w) / ratio - 1.0).abs() < 1e-12,
            "shape differs at ω = {w}"
        );
    }
    // model.md: the literal A_γ gives Hm0 ≈ 1.0012 Hs at γ = 3.3.
    let r = iec.hm0() / hs;
    assert!(
        (r - 1.0012).abs() < 5e-4,
        "Hm0/Hs with the IEC constant = {r}"
    );
}

#[test]
fn te_over_tp_is_computed_for_the_shape() {
    // Pierson–Moskowitz analytically: Te/Tp = 1.25^{−1/4} Γ(5/4), Tz/Tp = (1.25 π)^{−1/4}.
    let gamma_5_4 = 0.906_402_477_055_477;
    let pm = te_over_tp(&SpectrumShape::PiersonMoskowitz).unwrap();
    assert!(
        (pm - 1.25f64.powf(-0.25) * gamma_5_4).abs() < 1e-9,
        "PM Te/Tp = {pm}"
    );
    let j1 = te_over_tp(&SpectrumShape::jonswap(1.0)).unwrap();
    assert!((j1 - pm).abs() < 1e-12);
    let s = Spectrum::new(
        SpectrumShape::PiersonMoskowitz,
        1.0,
        10.0,
        Normalisation::Exact,
    )
    .unwrap();
    assert!(
        (s.tz() / 10.0 - (1.25 * PI).powf(-0.25)).abs() < 1e-9,
        "PM Tz/Tp = {}",
        s.tz() / 10.0
    );
    let j33 = te_over_tp(&SpectrumShape::jonswap(3.3)).unwrap();
    assert!(
        (j33 - 0.90).abs() < 0.01 && j33 > pm,
        "JONSWAP 3.3 Te/Tp = {j33}"
    );
    // Peakier spectra have Te closer to Tp.
    assert!(te_over_tp(&SpectrumShape::jonswap(7.0)).unwrap() > j33);
}

#[test]
fn tp_and_tz_inputs_give_the_same_sea_state_as_te() {
    let shape = SpectrumShape::jonswap(3.3);
    let s = Spectrum::from_te(shape.clone(), 2.0, 8.0, Normalisation::Exact).unwrap();
    assert!((s.te() - 8.0).abs() < 1e-9 && (s.hm0() - 2.0).abs() < 1e-9);
    let SeaState::Irregular { te, .. } =
        SeaState::irregular_from_tp(shape.clone(), 2.0, s.tp()).unwrap()
    else {
        panic!("not irregular")
    };
    assert!((te - 8.0).abs() < 1e-9);
    let SeaState::Irregular { te, .. } = SeaState::irregular_from_tz(shape, 2.0, s.tz()).unwrap()
    else {
        panic!("not irregular")
    };
    assert!((te - 8.0).abs() < 1e-9);
}

#[test]
fn discrete_spectrum_has_m0_hs2_over_16_and_te_to_1e6() {
    for shape in [
        SpectrumShape::jonswap(3.3),
        SpectrumShape::PiersonMoskowitz,
        SpectrumShape::jonswap(1.5),
    ] {
        let (hs, te) = (3.0, 7.5);
        let sea = SeaState::irregular(shape, hs, te);
        // A band wide enough that the ω⁻⁵ tail beyond it holds < 10⁻⁷ of m₀.
        let d = sea
            .components((0.05, 60.0), &Discretisation::new(1200.0, 1))
            .unwrap();
        let c = &d.components;
        assert!(
            d.m0_fraction_lost < 1e-7 && d.warnings.is_empty(),
            "lost {}",
            d.m0_fraction_lost
        );
        assert!(
            (c.m0() / (hs * hs / 16.0) - 1.0).abs() < 1e-6,
            "m0 = {}",
            c.m0()
        );
        assert!((c.te() / te - 1.0).abs() < 1e-6, "Te = {}", c.te());
        // No repetition within the duration: every spacing is ≤ 2π/1200.
        let max_gap = c.omega.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
        assert!(max_gap < 1.02 * TAU / 1200.0, "max Δω = {max_gap}");
    }
}

#[test]
fn same_seed_gives_the_same_sea_and_another_seed_another() {
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), 2.0, 7.0);
    let a = sea
        .components((0.1, 5.0), &Discretisation::new(600.0, 9))
        .unwrap()
        .components;
    let b = sea
        .components((0.1, 5.0), &Discretisation::new(600.0, 9))
        .unwrap()
        .components;
    let c = sea
        .components((0.1, 5.0), &Discretisation::new(600.0, 10))
        .unwrap()
        .components;
    assert_eq!(a, b);
    assert_eq!(a.omega, c.omega);
    assert_ne!(a.phase, c.phase);
    assert!(a.phase.iter().all(|&p| (0.0..TAU).contains(&p)));
}

#[test]
fn excitation_grid_is_identical_for_any_thread_count() {
    let h = hydro(5.0);
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), 2.0, 7.0);
    let c = sea
        .components((0.1, 5.0), &Discretisation::new(300.0, 3))
        .unwrap()
        .components;
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let e1 = one.install(|| WaveExcitation::new(&c, &h, 300.0, Ramp::default()).unwrap());
    let e2 = WaveExcitation::new(&c, &h, 300.0, Ramp::default()).unwrap();
    let (mut f1, mut f2) = ([0.0; 2], [0.0; 2]);
    for i in 0..1000 {
        let t = i as f64 * 0.2917;
        assert_eq!(e1.eval(t, &mut f1).to_bits(), e2.eval(t, &mut f2).to_bits());
        assert_eq!(f1, f2);
    }
}

/// The FFT synthesis [`synthesise`] against the direct sum Σ Re cₙ e^{iωₙt} and its
/// derivative at every grid point, for η and two force signals of an irregular sea whose
/// m₋₁-preserving frequencies lie off any uniform grid: within its stated ε (≤ 10⁻⁹) of
/// Σ|cₙ| and ω_max Σ|cₙ|. A wrong kernel normalisation, centre shift or packing of value
/// and derivative errs by O(1) here.
#[test]
fn fft_synthesis_equals_the_direct_sum_at_every_grid_point_within_its_bound() {
    let h = hydro(5.0);
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), 2.0, 7.0);
    let c = sea
        .components((0.1, 5.0), &Discretisation::new(300.0, 4))
        .unwrap()
        .components;
    let (n_sig, dt) = (3, 0.028);
    let n_points = (300.0 / dt) as usize + 3;
    let mut coef = Vec::new();
    for n in 0..c.len() {
        let z = Complex64::from_polar(c.amplitude[n], c.phase[n]);
        let f = h.excitation_at(c.omega[n]).unwrap();
        coef.extend([z, f[0] * z, f[1] * z]);
    }
    let mut grid = vec![0.0; 2 * n_sig * n_points];
    let eps = synthesise(&c.omega, &coef, n_sig, dt, n_points, &mut grid);
    assert!(eps <= FFT_TOL, "stated bound {eps:e}");
    let w_max = c.omega.iter().cloned().fold(0.0, f64::max);
    let mut worst: f64 = 0.0;
    for sig in 0..n_sig {
        let sum_abs: f64 = (0..c.len()).map(|n| coef[n * n_sig + sig].norm()).sum();
        for j in (0..n_points).step_by(7).chain([n_points - 1]) {
            let t = j as f64 * dt;
            let (mut x, mut dx) = (0.0, 0.0);
            for n in 0..c.len() {
                let v = coef[n * n_sig + sig] * Complex64::from_polar(1.0, c.omega[n] * t);
                x += v.re;
                dx -= c.omega[n] * v.im;
            }
            let ex = (grid[j * 2 * n_sig + 2 * sig] - x).abs() / sum_abs;
            let ed = (grid[j * 2 * n_sig + 2 * sig + 1] - dx).abs() / (w_max * sum_abs);
            assert!(
                ex <= eps && ed <= eps,
                "signal {sig}, t = {t}: {ex:e}, {ed:e} > {eps:e}"
            );
            worst = worst.max(ex).max(ed);
        }
    }
    // The bound is not vacuous: the synthesis does err, at round-off level times the
    // deconvolution's gain.
    assert!(worst > 0.0);
}

/// The FFT form keeps the m₋₁-preserving component frequencies (nothing is moved onto a
/// uniform grid; their Te is `discrete_spectrum_has_m0_hs2_over_16_and_te_to_1e6`'s): the
/// record built from them has the direct sum's mean square (so m₀) within what the grid's
/// error bound allows.
#[test]
fn fft_record_has_the_mean_square_of_the_direct_sum() {
    let h = hydro(5.0);
    let (hs, te, t_end) = (2.0, 7.0, 600.0);
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), hs, te);
    let d = sea
        .components((0.2, 4.0), &Discretisation::new(t_end, 12))
        .unwrap();
    let c = &d.components;
    let exc = WaveExcitation::new(c, &h, t_end, Ramp::default()).unwrap();
    let n = 20_000;
    let (mut grid_ms, mut direct_ms) = (0.0, 0.0);
    for i in 0..n {
        let t = i as f64 * t_end / n as f64;
        grid_ms += exc.elevation(t).powi(2);
        direct_ms += c.elevation_direct(t).powi(2);
    }
    let rel = grid_ms / direct_ms - 1.0;
    // |Δη| ≤ ε Σaₙ and |η| ≤ Σaₙ, so mean η² moves by ≤ 2ε (Σaₙ)² (ε the stated bound).
    let bound = 2.0
        * exc.relative_error_bound()
        * c.amplitude.iter().sum::<f64>()
        * c.amplitude.iter().sum::<f64>()
        / (direct_ms / n as f64);
    assert!(
        rel.abs() <= bound,
        "mean η² grid / direct − 1 = {rel:e} (bound {bound:e})"
    );
    let m0_sample = direct_ms / n as f64;
    assert!(
        (m0_sample / c.m0() - 1.0).abs() < 0.05,
        "sample m0 {m0_sample} vs Σa²/2 {}",
        c.m0()
    );
}

#[test]
fn random_amplitudes_are_rayleigh_with_the_spectral_mean_square() {
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), 2.0, 7.0);
    let mut disc = Discretisation::new(4000.0, 5);
    let det = sea.components((0.3, 3.0), &disc).unwrap().components;
    disc.random_amplitudes = true;
    let ray = sea.components((0.3, 3.0), &disc).unwrap().components;
    assert_eq!(det.omega, ray.omega);
    assert_ne!(det.amplitude, ray.amplitude);
    // E[a²] is the deterministic a²: the ratio of sums over ~1700 components is 1 ± 3/√1700·…
    let r = ray.m0() / det.m0();
    assert!(
        (r - 1.0).abs() < 0.1,
        "Σa²(Rayleigh)/Σa²(deterministic) = {r}"
    );
}

#[test]
fn regular_wave_excitation_has_amplitude_and_phase_of_fexc_times_amplitude() {
    let h = hydro(4.0);
    let (height, period) = (2.0, 7.0);
    let sea = SeaState::Regular { height, period };
    let d = sea
        .components(h.omega_range(), &Discretisation::new(200.0, 0))
        .unwrap();
    let exc = WaveExcitation::new(&d.components, &h, 200.0, Ramp::default()).unwrap();
    let w = TAU / period;
    let a = height / 2.0;
    // What HydroData interpolates at ω (linear in modulus and phase) is the F̂ the sea sees.
    let fh = h.excitation_at(w).unwrap();
    let mut f = [0.0; 2];
    for i in 0..500 {
        let t = i as f64 * 0.3791;
        let eta = exc.eval(t, &mut f);
        assert!((eta - a * (w * t).cos()).abs() < 1e-6 * a, "η at t = {t}");
        for k in 0..2 {
            let expect = fh[k].norm() * a * (w * t + fh[k].arg()).cos();
            assert!(
                (f[k] - expect).abs() < 1e-6 * fh[k].norm() * a,
                "τ{k} at t = {t}: {} vs {expect}",
                f[k]
            );
        }
        assert_eq!(eta, exc.elevation(t));
    }
    // And that F̂ is the closed form the data were made from, to interpolation accuracy.
    assert!((fh[0] - fexc_heave(w)).norm() < 1e-4 * fexc_heave(w).norm());
}

#[test]
fn interpolated_excitation_matches_the_direct_sum_within_the_stated_bound() {
    let h = hydro(6.0);
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), 2.0, 6.0);
    let d = sea
        .components((0.1, 6.0), &Discretisation::new(400.0, 11))
        .unwrap();
    let c = &d.components;
    let exc = WaveExcitation::new(c, &h, 400.0, Ramp::default()).unwrap();
    assert!(exc.relative_error_bound() <= 1e-6);
    let f: Vec<[Complex64; 2]> = c
        .omega
        .iter()
        .map(|&w| {
            let v = h.excitation_at(w).unwrap();
            [v[0], v[1]]
        })
        .collect();
    let sum_abs = |k: usize| {
        (0..c.len())
            .map(|n| f[n][k].norm() * c.amplitude[n])
            .sum::<f64>()
    };
    let (sa_eta, sa0, sa1) = (c.amplitude.iter().sum::<f64>(), sum_abs(0), sum_abs(1));
    let bound = exc.relative_error_bound();
    let mut out = [0.0; 2];
    for i in 0..300 {
        let t = 0.77 + i as f64 * 1.3113;
        let eta = exc.eval(t, &mut out);
        let mut direct = [0.0; 2];
        for (n, fn_) in f.iter().enumerate() {
            let z = Complex64::from_polar(c.amplitude[n], c.omega[n] * t + c.phase[n]);
            direct[0] += (fn_[0] * z).re;
            direct[1] += (fn_[1] * z).re;
        }
        assert!(
            (eta - c.elevation_direct(t)).abs() <= bound * sa_eta,
            "η at {t}"
        );
        assert!((out[0] - direct[0]).abs() <= bound * sa0, "heave at {t}");
        assert!((out[1] - direct[1]).abs() <= bound * sa1, "pitch at {t}");
    }
}

#[test]
fn long_record_variance_is_within_2_percent_of_hs2_over_16() {
    let h = hydro(5.0);
    let (hs, te, t_end) = (2.0, 7.0, 1800.0);
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), hs, te);
    let d = sea
        .components((0.3, 5.0), &Discretisation::new(t_end, 2024))
        .unwrap();
    let exc = WaveExcitation::new(&d.components, &h, t_end, Ramp::default()).unwrap();
    let n = 36_000;
    let var = (0..n)
        .map(|i| exc.elevation(i as f64 * t_end / n as f64).powi(2))
        .sum::<f64>()
        / n as f64;
    let rel = var / (hs * hs / 16.0) - 1.0;
    assert!(rel.abs() < 0.02, "variance / (Hs²/16) − 1 = {rel}");
}

#[test]
fn ramp_scales_elevation_and_force_alike_from_zero() {
    let h = hydro(4.0);
    let d = SeaState::Regular {
        height: 1.0,
        period: 6.0,
    }
    .components(h.omega_range(), &Discretisation::new(100.0, 0));
    let c = d.unwrap().components;
    let ramped = WaveExcitation::new(&c, &h, 100.0, Ramp { duration: 20.0 }).unwrap();
    let plain = WaveExcitation::new(&c, &h, 100.0, Ramp::default()).unwrap();
    let (mut fr, mut fp) = ([0.0; 2], [0.0; 2]);
    assert_eq!(ramped.eval(0.0, &mut fr), 0.0);
    assert_eq!(fr, [0.0, 0.0]);
    let eta_r = ramped.eval(10.0, &mut fr);
    let eta_p = plain.eval(10.0, &mut fp);
    assert!(
        (eta_r - 0.5 * eta_p).abs() < 1e-12
            && (fr[0] - 0.5 * fp[0]).abs() < 1e-9 * fp[0].abs().max(1.0)
    );
    assert_eq!(ramped.eval(50.0, &mut fr), plain.eval(50.0, &mut fp));
}

/// dη/dt is the derivative of the interpolant η itself (what event location relies on to
/// find where η turns): central differences of `elevation` agree to their own O(δ²) error,
/// through the ramp and in an irregular sea, and for a regular wave it is −aω sin(ωt + θ).
#[test]
fn elevation_rate_is_the_derivative_of_the_interpolated_elevation() {
    let h = hydro(4.0);
    let irr = SeaState::irregular(SpectrumShape::jonswap(3.3), 2.0, 7.0)
        .components(h.omega_range(), &Discretisation::new(300.0, 1))
        .unwrap()
        .components;
    let exc = WaveExcitation::new(&irr, &h, 300.0, Ramp { duration: 20.0 }).unwrap();
    let d = 1e-5;
    let mut worst: f64 = 0.0;
    for j in 0..3000 {
        let t = 0.1 * j as f64 + 0.0123;
        let fd = (exc.elevation(t + d) - exc.elevation(t - d)) / (2.0 * d);
        worst = worst.max((exc.elevation_rate(t) - fd).abs());
    }
    // The third derivative of η is about Σ aₙωₙ³ ≈ 1 m/s³ here: the difference's own error
    // d²/6 · 1 ≈ 2e-11 m/s, plus round-off 1e-16 / d ≈ 1e-11 m/s.
    assert!(worst < 1e-8, "worst |dη/dt − FD| = {worst}");

    let (a, period) = (0.5, 6.0);
    let reg = SeaState::Regular {
        height: 2.0 * a,
        period,
    }
    .components(h.omega_range(), &Discretisation::new(100.0, 0))
    .unwrap()
    .components;
    let exc = WaveExcitation::new(&reg, &h, 100.0, Ramp::default()).unwrap();
    let w = 2.0 * PI / period;
    // Cubic Hermite's derivative error bound: (√3/216) Δt³ max|η⁗| = (√3/216) Δt³ a ω⁴.
    let bound = 3f64.sqrt() / 216.0 * exc.dt().powi(3) * a * w.powi(4) * (1.0 + 1e-9);
    for j in 0..200 {
        let t = 0.37 * j as f64;
        let exact = -a * w * (w * t + reg.phase[0]).sin();
        assert!(
            (exc.elevation_rate(t) - exact).abs() <= bound,
            "t {t}: {} vs {exact} ({:?})",
            exc.elevation_rate(t),
            reg
        );
    }
}

#[test]
fn evaluation_past_t_end_holds_the_last_grid_value() {
    let h = hydro(4.0);
    let c = WaveComponents {
        omega: vec![1.0],
        amplitude: vec![1.0],
        phase: vec![0.3],
    };
    let exc = WaveExcitation::new(&c, &h, 50.0, Ramp::default()).unwrap();
    // Up to t_end + Δt the grid still holds the true signal.
    let t = 50.0 + 0.5 * exc.dt();
    assert!((exc.elevation(t) - (t + 0.3).cos()).abs() < 1e-6);
    assert_eq!(exc.elevation(1e6), exc.elevation(2e6));
    assert!(exc.elevation(-5.0).is_finite());
}

#[test]
fn bad_sea_states_are_rejected_naming_the_field() {
    let band = (0.1, 5.0);
    let disc = Discretisation::new(600.0, 1);
    let err = |s: SeaState| s.components(band, &disc).unwrap_err().to_string();
    let j = SpectrumShape::jonswap(3.3);
    assert!(err(SeaState::irregular(j.clone(), 0.0, 7.0)).contains("`hs`"));
    assert!(err(SeaState::irregular(j.clone(), -1.0, 7.0)).contains("`hs`"));
    assert!(err(SeaState::irregular(j.clone(), f64::NAN, 7.0)).contains("`hs`"));
    assert!(err(SeaState::irregular(j.clone(), 2.0, 0.0)).contains("`te`"));
    assert!(err(SeaState::irregular(j.clone(), 2.0, f64::NAN)).contains("`te`"));
    assert!(err(SeaState::irregular(SpectrumShape::jonswap(0.5), 2.0, 7.0)).contains("`gamma`"));
    assert!(
        err(SeaState::Regular {
            height: -1.0,
            period: 7.0
        })
        .contains("`height`")
    );
    assert!(
        err(SeaState::Regular {
            height: 1.0,
            period: f64::INFINITY
        })
        .contains("`period`")
    );
    // A regular wave whose frequency has no BEM data.
    assert!(
        err(SeaState::Regular {
            height: 1.0,
            period: 100.0
        })
        .contains("`period`")
    );
    // Seeds: integers only.
    assert!(
        seed_from_f64("sea.seed", 1.5)
            .unwrap_err()
            .to_string()
            .contains("`sea.seed`")
    );
    assert!(
        seed_from_f64("sea.seed", f64::NAN).is_err() && seed_from_f64("sea.seed", -3.0).is_err()
    );
    assert_eq!(seed_from_f64("sea.seed", 42.0).unwrap(), 42);
    let e = toml::from_str::<Discretisation>("duration = 600.0\nseed = 1.5\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("seed"), "{e}");
}

#[test]
fn energy_outside_the_bem_band_warns_or_is_rejected_with_the_fraction() {
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), 2.0, 7.0);
    let disc = Discretisation::new(600.0, 1);
    let s = sea.spectrum().unwrap().unwrap();
    let m0 = s.moment(0).unwrap();
    // Up to 6 rad/s the tail beyond holds ~1e-4…1e-3 of m₀: a warning stating the fraction.
    let d = sea.components((0.2, 4.0), &disc).unwrap();
    let expect = 1.0 - d.components.m0() / m0;
    assert!(
        d.m0_fraction_lost > 1e-4 && d.m0_fraction_lost < 1e-2,
        "lost {}",
        d.m0_fraction_lost
    );
    assert!((d.m0_fraction_lost - expect).abs() < 1e-9);
    assert_eq!(d.warnings.len(), 1);
    assert!(
        d.warnings[0].contains(&format!("{:.4} %", 100.0 * d.m0_fraction_lost)),
        "{}",
        d.warnings[0]
    );
    // A band that misses the peak: rejected, with the fraction in the message.
    let e = sea.components((1.2, 4.0), &disc).unwrap_err().to_string();
    assert!(e.contains("% of m0") && e.contains("rejected"), "{e}");
}

#[test]
fn sea_states_read_from_toml() {
    let s: SeaState = toml::from_str(
        "kind = \"irregular\"\nhs = 2.0\nte = 7.0\nspectrum = { shape = \"jonswap\" }\n",
    )
    .unwrap();
    assert_eq!(
        s,
        SeaState::irregular(SpectrumShape::jonswap(3.3), 2.0, 7.0)
    );
    let r: SeaState = toml::from_str("kind = \"regular\"\nheight = 1.0\nperiod = 6.0\n").unwrap();
    assert_eq!(
        r,
        SeaState::Regular {
            height: 1.0,
            period: 6.0
        }
    );
    assert!(
        toml::from_str::<SeaState>("kind = \"regular\"\nheight = 1.0\nperiod = 6.0\nhs = 2\n")
            .is_err()
    );
}

/// τexc from real BEM data: the direct sum Σ Re F̂ₖ(ωₙ) aₙ e^{i(ωₙt+θₙ)} [3.5] within the bound.
fn check_against_direct_sum(h: &HydroData, sea: &SeaState, t_end: f64) -> (usize, Vec<String>) {
    let d = sea
        .components(h.omega_range(), &Discretisation::new(t_end, 77))
        .unwrap();
    let c = &d.components;
    let exc = WaveExcitation::new(c, h, t_end, Ramp { duration: 10.0 }).unwrap();
    let nd = exc.n_dofs();
    let f: Vec<_> = c
        .omega
        .iter()
        .map(|&w| h.excitation_at(w).unwrap())
        .collect();
    let mut out = vec![0.0; nd];
    for i in 0..50 {
        let t = 12.5 + i as f64 * (t_end - 13.0) / 50.0;
        let eta = exc.eval(t, &mut out);
        assert!(
            (eta - c.elevation_direct(t)).abs()
                <= exc.relative_error_bound() * c.amplitude.iter().sum::<f64>()
        );
        for k in 0..nd {
            let (mut direct, mut sum_abs) = (0.0, 0.0);
            for (n, fk) in f.iter().enumerate() {
                direct +=
                    (fk[k] * Complex64::from_polar(c.amplitude[n], c.omega[n] * t + c.phase[n])).re;
                sum_abs += fk[k].norm() * c.amplitude[n];
            }
            assert!(
                (out[k] - direct).abs() <= exc.relative_error_bound() * sum_abs,
                "DOF {k} at t = {t}"
            );
        }
    }
    (c.len(), d.warnings)
}

#[test]
fn wamit_sphere_excitation_matches_the_direct_sum() {
    let Some(dir) = common::shared_data() else {
        return;
    };
    let src = dir.join("wamit/sphere_r5_h50/sphere.out");
    let h = HydroData::load(src.to_str().unwrap(), &Default::default()).unwrap();
    let (lo, hi) = h.omega_range();
    let sea = SeaState::Regular {
        height: 1.0,
        period: TAU / (0.5 * (lo + hi)),
    };
    let (n, warnings) = check_against_direct_sum(&h, &sea, 200.0);
    assert_eq!((n, warnings.len()), (1, 0));
}

#[test]
fn averaging_window_starts_after_ramp_and_transient() {
    let w = wecstudy::waves::AveragingWindow::after_ramp(Ramp { duration: 30.0 }, 60.0, 1200.0)
        .unwrap();
    assert_eq!((w.start, w.end, w.length()), (90.0, 1200.0, 1110.0));
    let e = wecstudy::waves::AveragingWindow::after_ramp(Ramp { duration: 30.0 }, 60.0, 80.0)
        .unwrap_err();
    assert!(e.to_string().contains("`duration`"));
}

//! The radiation impulse response K(t) = (2/π) ∫₀^∞ B(ω) cos(ωt) dω [2.38], with
//! the treatment of BEM data that a transform needs: noise, spikes and the tail.
//!
//! ```no_run
//! use wecstudy::hydro::{Dof, HydroData};
//! use wecstudy::radiation::{KernelOptions, impulse_response};
//! # fn main() -> wecstudy::Result<()> {
//! let hydro = HydroData::builtin()?;
//! let k = hydro.require_dof(Dof::Heave)?;
//! let t: Vec<f64> = (0..400).map(|n| 0.05 * n as f64).collect();
//! let kt = impulse_response(&hydro, k, k, &t, &KernelOptions::default())?; // N/m per s
//! # Ok(()) }
//! ```
//!
//! # Data treatment (documented choices)
//! - **Quadrature.** B(ω) is taken as piecewise linear between the data frequencies and
//!   the integral of each linear piece times cos(ωt) is done exactly, so the result has
//!   no aliasing at long times whatever the frequency spacing.
//! - **Below the first frequency** B rises linearly from B(0) = 0 (a radiating body has no
//!   damping at zero frequency) to its first data value.
//! - **Beyond the last frequency ω_N** (the tail) the default, [`Tail::PowerLaw`], continues
//!   B(ω) = B(ω_N) (ω_N/ω)^p with p = 2 up to `extend_to`·ω_N, then stops. The exponent 2
//!   matches the ω⁻² decay of Re K̂ of any strictly proper rational kernel, so the tail of the
//!   data transform and of the fitted state-space model agree. [`Tail::Truncate`] stops at ω_N
//!   (and rings at ω_N if B(ω_N) is not small).
//! - **Negative damping** on a diagonal element (BEM noise) is clipped to zero when
//!   `clean` is set; off-diagonal elements may be negative and are left alone. Negative
//!   values beyond noise, down to more than [`NEGATIVE_DAMPING_NOISE`] of the positive peak
//!   (or no positive value at all), are not noise: the data are refused, since a body that
//!   radiates has B_kk(ω) ≥ 0 (the power it radiates is ½B_kk|v|²).
//! - **Irregular-frequency spikes**: an interior point whose B or A departs from the median of
//!   itself and its two neighbours by more than `spike_threshold` × (the element's range) is
//!   replaced, in both A and B, by the average of its neighbours.

use crate::hydro::HydroData;
use crate::{Error, Result};

/// The most negative diagonal damping taken as BEM noise (and clipped), as a fraction of the
/// element's positive peak. The largest noise in the shared datasets is −2 % of the peak
/// (WAMIT hemisphere heave at its highest frequency, beyond its mesh's resolution); a sign
/// error or a failed solve gives −100 %.
pub const NEGATIVE_DAMPING_NOISE: f64 = 0.05;

/// How the damping is continued beyond the last data frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tail {
    /// Stop the integral at the last data frequency.
    Truncate,
    /// B(ω) = B(ω_N) (ω_N/ω)^exponent for ω_N < ω ≤ extend_to · ω_N.
    PowerLaw {
        /// Decay exponent p (2 by default).
        exponent: f64,
        /// Where the continued tail stops, as a multiple of ω_N (10 by default).
        extend_to: f64,
    },
}

/// Options of [`impulse_response`] and of the data cleaning done before a fit.
#[derive(Debug, Clone, PartialEq)]
pub struct KernelOptions {
    /// Continuation of B(ω) beyond the data.
    pub tail: Tail,
    /// Clip negative diagonal damping and remove irregular-frequency spikes.
    pub clean: bool,
    /// Relative size (of the element's range) above which an isolated point is a spike.
    pub spike_threshold: f64,
}

impl Default for KernelOptions {
    fn default() -> Self {
        KernelOptions {
            tail: Tail::PowerLaw {
                exponent: 2.0,
                extend_to: 10.0,
            },
            clean: true,
            spike_threshold: 0.25,
        }
    }
}

/// One cleaned element of the database: ω, B_ij(ω) and A_ij(ω) − A∞,ij.
#[derive(Debug, Clone, PartialEq)]
pub struct PairData {
    /// Frequencies, rad/s (strictly increasing).
    pub omega: Vec<f64>,
    /// B_ij(ω) after cleaning.
    pub damping: Vec<f64>,
    /// A_ij(ω) − A∞,ij after cleaning.
    pub added_mass_rel: Vec<f64>,
    /// Indices of the frequencies that were replaced as spikes.
    pub spikes: Vec<usize>,
    /// Number of diagonal damping values clipped to zero.
    pub clipped: usize,
}

/// Extracts and cleans element (i, j) of `hydro` as the fit and the transform use it.
pub fn pair_data(hydro: &HydroData, i: usize, j: usize, opts: &KernelOptions) -> Result<PairData> {
    let n = hydro.n_dofs();
    if i >= n || j >= n {
        return Err(Error::invalid(
            "dof",
            format!(
                "pair ({i}, {j}) is outside the {n} modes of {}",
                hydro.source
            ),
        ));
    }
    if hydro.omega.len() < 3 {
        return Err(Error::file(
            &hydro.source,
            "at least 3 frequencies are needed for a radiation kernel",
        ));
    }
    let omega = hydro.omega.clone();
    let mut b = hydro.damping_series(i, j);
    let ainf = hydro.added_mass_inf[(i, j)];
    let mut a: Vec<f64> = hydro
        .added_mass_series(i, j)
        .iter()
        .map(|x| x - ainf)
        .collect();
    if b.iter().chain(a.iter()).any(|x| !x.is_finite()) || !ainf.is_finite() {
        return Err(Error::file(
            &hydro.source,
            format!("non-finite A or B in element ({i}, {j})"),
        ));
    }
    let mut spikes = Vec::new();
    let mut clipped = 0;
    if opts.clean {
        let flag = |v: &[f64]| -> Vec<usize> {
            let (lo, hi) = v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                    (l.min(x), h.max(x))
                });
            let range = (hi - lo).max(f64::MIN_POSITIVE);
            (1..v.len() - 1)
                .filter(|&k| {
                    let mut w = [v[k - 1], v[k], v[k + 1]];
                    w.sort_by(f64::total_cmp);
                    let nb = 0.5 * (v[k - 1] + v[k + 1]);
                    (v[k] - w[1]).abs() > opts.spike_threshold * range
                        && (v[k] - nb).abs() > opts.spike_threshold * range
                })
                .collect()
        };
        let mut idx = flag(&b);
        idx.extend(flag(&a));
        idx.sort_unstable();
        idx.dedup();
        for &k in &idx {
            b[k] = 0.5 * (b[k - 1] + b[k + 1]);
            a[k] = 0.5 * (a[k - 1] + a[k + 1]);
        }
        spikes = idx;
        if i == j {
            refuse_negative_damping(hydro, i, &b)?;
            for x in b.iter_mut().filter(|x| **x < 0.0) {
                *x = 0.0;
                clipped += 1;
            }
        }
    }
    Ok(PairData {
        omega,
        damping: b,
        added_mass_rel: a,
        spikes,
        clipped,
    })
}

/// An error naming the source when the diagonal damping `b` of mode `k` is negative beyond
/// noise (module docs).
fn refuse_negative_damping(hydro: &HydroData, k: usize, b: &[f64]) -> Result<()> {
    let peak = b.iter().copied().fold(0.0, f64::max);
    let (low, at) =
        b.iter().enumerate().fold(
            (0.0f64, 0usize),
            |acc, (i, &x)| if x < acc.0 { (x, i) } else { acc },
        );
    if low < 0.0 && (peak <= 0.0 || -low > NEGATIVE_DAMPING_NOISE * peak) {
        let dof = hydro.dofs.get(k).map_or("?", |d| d.name());
        let negative = b.iter().filter(|x| **x < 0.0).count();
        return Err(Error::file(
            &hydro.source,
            format!(
                "B({dof}, {dof}) is negative at {negative} of {} frequencies, down to {low:.4e} at ω = {:.4} rad/s against a positive peak of {peak:.4e}: a radiating body has B ≥ 0, so these data are not physical (a sign convention or a failed solve?) and no radiation model is fitted to them",
                b.len(),
                hydro.omega[at]
            ),
        ));
    }
    Ok(())
}

/// ∫ₐᵇ f(ω) cos(ωt) dω for f linear from fa to fb, exactly, given (sin, cos) of a·t and b·t
/// (each node's pair is shared by the two segments that meet there).
#[inline]
fn segment_cos(a: f64, b: f64, fa: f64, fb: f64, t: f64, at: (f64, f64), bt: (f64, f64)) -> f64 {
    let h = b - a;
    if (t * h).abs() < 1e-3 {
        // Trapezoid on the product: error ~ h³ t² |f|, negligible at t·h < 1e-3.
        return 0.5 * h * (fa * at.1 + fb * bt.1);
    }
    let s = (fb - fa) / h;
    (fb * bt.0 - fa * at.0) / t + s * (bt.1 - at.1) / (t * t)
}

/// K(t) from a damping series on ascending `omega` (already cleaned), with the
/// low-frequency ramp and the tail of `tail` (module docs). Pure; one value per `t`.
pub fn kernel_from_damping(omega: &[f64], damping: &[f64], t: &[f64], tail: Tail) -> Vec<f64> {
    let n = omega.len();
    // The tail as extra piecewise-linear nodes (fine enough for the linear pieces to follow ω⁻ᵖ).
    let mut tail_w = Vec::new();
    let mut tail_b = Vec::new();
    if let Tail::PowerLaw {
        exponent,
        extend_to,
    } = tail
        && n > 0
        && extend_to > 1.0
    {
        let (wn, bn) = (omega[n - 1], damping[n - 1]);
        let m = 400usize;
        let r = extend_to.powf(1.0 / m as f64);
        let mut w = wn;
        for _ in 0..m {
            w *= r;
            tail_w.push(w);
            tail_b.push(bn * (wn / w).powf(exponent));
        }
    }
    t.iter()
        .map(|&tt| {
            let sc = |w: f64| (w * tt).sin_cos();
            let mut sum = 0.0;
            let (mut wp, mut bp, mut scp) = (0.0, 0.0, sc(0.0));
            for (&w, &b) in omega.iter().zip(damping).chain(tail_w.iter().zip(&tail_b)) {
                let scw = sc(w);
                sum += segment_cos(wp, w, bp, b, tt, scp, scw);
                (wp, bp, scp) = (w, b, scw);
            }
            std::f64::consts::FRAC_2_PI * sum
        })
        .collect()
}

/// The radiation impulse response K_ij(t) = (2/π) ∫₀^∞ B_ij(ω) cos(ωt) dω [2.38] at the times
/// `t` (s), for the modes at positions `i`, `j` of `hydro.dofs`; in N/m/s (or the rotational
/// equivalents). Data treatment as in the module docs.
pub fn impulse_response(
    hydro: &HydroData,
    i: usize,
    j: usize,
    t: &[f64],
    opts: &KernelOptions,
) -> Result<Vec<f64>> {
    if let Some(bad) = t.iter().find(|x| !x.is_finite()) {
        return Err(Error::invalid(
            "t",
            format!("impulse response asked at a non-finite time {bad}"),
        ));
    }
    let d = pair_data(hydro, i, j, opts)?;
    Ok(kernel_from_damping(&d.omega, &d.damping, t, opts.tail))
}

//! Sums of sinusoids at arbitrary frequencies on a uniform time grid, by one inverse FFT
//! per signal (a non-uniform FFT by Gaussian gridding): O(M log M) instead of
//! O(components × points), for the grid [`super::WaveExcitation`] interpolates.
//!
//! ```
//! use num_complex::Complex64;
//! use wecstudy::waves::synthesis::synthesise;
//! let omega = [0.7, 1.3];
//! let coef = [Complex64::new(1.0, 0.0), Complex64::new(0.0, 0.5)]; // one signal, 2 components
//! let (h, n) = (0.05, 200);
//! let mut grid = vec![0.0; 2 * n]; // per point: value, derivative
//! let eps = synthesise(&omega, &coef, 1, h, n, &mut grid);
//! let (j, t) = (100, 5.0); // t = j h
//! let direct = (coef[0] * Complex64::from_polar(1.0, 0.7 * t)).re
//!     + (coef[1] * Complex64::from_polar(1.0, 1.3 * t)).re;
//! assert!((grid[2 * j] - direct).abs() <= eps * 1.5); // Σ|cₙ| = 1.5
//! ```
//!
//! What it computes, for each signal σ with coefficients cₙ: x(t) = Re Σₙ cₙ e^{iωₙt} and
//! x'(t) at tⱼ = j h. Value and derivative share one complex transform: with rₙ = ωₙ/ω_max,
//! z(t) = x(t) + i x'(t)/ω_max = Σₙ ½(1 − rₙ) cₙ e^{iωₙt} + ½(1 + rₙ) c̄ₙ e^{−iωₙt}.
//!
//! Method (Dutt & Rokhlin 1993; Greengard & Lee 2004, "Accelerating the nonuniform FFT",
//! SIAM Rev. 46): each term b e^{iωt} is spread onto the DFT frequencies Ω_k = k Δ,
//! Δ = 2π/(M h), with the Gaussian weights g(Ω_k − ω) = e^{−(Ω_k − ω)²/4τ}, modulated so the
//! window is centred at t_c. By Poisson summation
//! Σ_k g(Ω_k − ω) e^{−i(Ω_k−ω)t_c} e^{iΩ_k t} = e^{iωt} (√(4πτ)/Δ) Σ_p e^{−τ(s − pT_F)²} e^{−iωpT_F},
//! s = t − t_c, T_F = M h. The p = 0 term is the wanted e^{iωt} times a known Gaussian in s,
//! divided out after the transform; the p ≠ 0 terms (aliases) and the kernel cut at ±W
//! bins are the error, bounded in closed form below and kept under [`FFT_TOL`] relative to
//! Σₙ|cₙ| (value) and ω_max Σₙ|cₙ| (derivative). The FFT length is M ≥ 1.5 × points.
//!
//! Deterministic: the same inputs give the same bits for any thread count (each signal is
//! transformed on its own; rayon only distributes whole signals).

use std::f64::consts::PI;
use std::sync::{Arc, Mutex, OnceLock};

use num_complex::Complex64;
use rayon::prelude::*;
use rustfft::{Fft, FftPlanner};

/// The synthesis error kept, relative to Σₙ|cₙ| (value) and ω_max Σₙ|cₙ| (derivative).
pub const FFT_TOL: f64 = 1e-9;
/// FFT length over grid points (oversampling): 1.5 keeps the kernel at ~31 bins.
const OVERSAMPLING: f64 = 1.5;

/// Fills `grid` (per point j: [x₀, x₀', x₁, x₁', …], stride 2 `n_signals`) with each signal's
/// value and derivative at tⱼ = j `h`, j < `n_points`; `coef` holds cₙ of every signal per
/// component (row n: signals 0…n_signals−1). Returns the error bound ε: |error| ≤ ε Σₙ|cₙ|
/// on values and ≤ ε ω_max Σₙ|cₙ| on derivatives, ε ≤ [`FFT_TOL`] (round-off included).
///
/// Requires ωₙ > 0 finite, h > 0, `n_points` ≥ 1, ω_max h ≤ π/2 (the grid resolves every
/// component), `coef.len()` = n_components × n_signals, `grid.len()` = 2 n_signals n_points.
pub fn synthesise(
    omega: &[f64],
    coef: &[Complex64],
    n_signals: usize,
    h: f64,
    n_points: usize,
    grid: &mut [f64],
) -> f64 {
    assert_eq!(
        grid.len(),
        2 * n_signals * n_points,
        "grid per point and signal"
    );
    let s = Setup::new(omega, coef, n_signals, h, n_points);
    let transformed: Vec<Vec<Complex64>> = (0..n_signals)
        .into_par_iter()
        .map(|sig| {
            let mut buf = vec![Complex64::new(0.0, 0.0); s.k.m];
            let mut scratch = s.scratch();
            s.transform(coef, sig, &mut buf, &mut scratch);
            buf
        })
        .collect();
    let stride = 2 * n_signals;
    for (j, row) in grid.chunks_exact_mut(stride).enumerate() {
        let (idx, inv_main) = s.output(j);
        for (sig, z) in transformed.iter().enumerate() {
            let v = z[idx] * inv_main;
            row[2 * sig] = v.re;
            row[2 * sig + 1] = v.im * s.w_max;
        }
    }
    s.k.bound
}

/// [`synthesise`] with the signals taken in pairs (signals 2p and 2p + 1; `n_signals` even)
/// and laid out pair by pair: pair p's value and derivative of both signals at tⱼ are
/// `grid[4(p n_points + j)..][..4]` = [x₂ₚ, x₂ₚ', x₂ₚ₊₁, x₂ₚ₊₁'], each passed through
/// `store` (`|x| x`: the same numbers as [`synthesise`]'s to the bit). For a record read one
/// pair at a time in time order (the Froude–Krylov node signals of
/// [`super::WaveExcitation`]): each pair's block is written by one thread, with no
/// intermediate point-major copy.
pub fn synthesise_pairs<T: Copy + Send>(
    omega: &[f64],
    coef: &[Complex64],
    n_signals: usize,
    h: f64,
    n_points: usize,
    grid: &mut [T],
    store: impl Fn(f64) -> T + Sync,
) -> f64 {
    assert!(n_signals.is_multiple_of(2), "signals in pairs");
    assert_eq!(
        grid.len(),
        2 * n_signals * n_points,
        "grid per point and signal"
    );
    let s = Setup::new(omega, coef, n_signals, h, n_points);
    let outputs: Vec<(usize, f64)> = (0..n_points).map(|j| s.output(j)).collect();
    let zero = Complex64::new(0.0, 0.0);
    grid.par_chunks_mut(4 * n_points).enumerate().for_each_init(
        || (vec![zero; s.k.m], vec![zero; s.k.m], s.scratch()),
        |(a, b, scratch), (p, block)| {
            a.fill(zero);
            b.fill(zero);
            s.transform(coef, 2 * p, a, scratch);
            s.transform(coef, 2 * p + 1, b, scratch);
            for (out, &(idx, inv_main)) in block.chunks_exact_mut(4).zip(&outputs) {
                let (va, vb) = (a[idx] * inv_main, b[idx] * inv_main);
                out.copy_from_slice(&[
                    store(va.re),
                    store(va.im * s.w_max),
                    store(vb.re),
                    store(vb.im * s.w_max),
                ]);
            }
        },
    );
    s.k.bound
}

/// What every signal of one synthesis shares: the kernel, the components' spreading weights
/// and the FFT plan.
struct Setup<'a> {
    omega: &'a [f64],
    n_signals: usize,
    h: f64,
    w_max: f64,
    k: Kernel,
    spread: Vec<Spread>,
    plan: Arc<dyn Fft<f64>>,
}

impl<'a> Setup<'a> {
    fn new(
        omega: &'a [f64],
        coef: &[Complex64],
        n_signals: usize,
        h: f64,
        n_points: usize,
    ) -> Setup<'a> {
        assert_eq!(
            coef.len(),
            omega.len() * n_signals,
            "coef per component and signal"
        );
        let w_max = omega.iter().cloned().fold(0.0, f64::max);
        assert!(
            w_max > 0.0 && w_max * h <= 0.5 * PI,
            "ω_max h = {}",
            w_max * h
        );
        let k = Kernel::new(h, n_points);
        // Spreading weights per component: the bins of +ω and of −ω, shared by all signals.
        let spread: Vec<Spread> = omega.iter().map(|&w| k.spread(w)).collect();
        let plan = inverse_plan(k.m);
        Setup {
            omega,
            n_signals,
            h,
            w_max,
            k,
            spread,
            plan,
        }
    }

    fn scratch(&self) -> Vec<Complex64> {
        vec![Complex64::new(0.0, 0.0); self.plan.get_inplace_scratch_len()]
    }

    /// Signal `sig`'s spread coefficients, transformed, into the zeroed `buf` (length M).
    fn transform(
        &self,
        coef: &[Complex64],
        sig: usize,
        buf: &mut [Complex64],
        scratch: &mut [Complex64],
    ) {
        for (n, s) in self.spread.iter().enumerate() {
            let c = coef[n * self.n_signals + sig] * s.shift;
            let r = self.omega[n] / self.w_max;
            self.k.add(buf, s.k_plus, &s.g_plus, 0.5 * (1.0 - r) * c);
            self.k
                .add(buf, s.k_minus, &s.g_minus, 0.5 * (1.0 + r) * c.conj());
        }
        self.plan.process_with_scratch(buf, scratch);
    }

    /// Where grid point j's value sits in a transformed buffer, and the factor that divides
    /// the kernel's Gaussian out there.
    #[inline]
    fn output(&self, j: usize) -> (usize, f64) {
        let k = &self.k;
        let s = j as f64 - k.centre as f64;
        let inv_main = k.delta_over_root * (k.tau * self.h * self.h * s * s).exp();
        // Output index of time tⱼ: s = (j − centre) h, taken modulo M.
        ((j + k.m - k.centre) % k.m, inv_main)
    }
}

/// The Gaussian kernel's parameters for one grid, and its error bound.
struct Kernel {
    m: usize,
    /// Δ, rad/s: the DFT frequency spacing 2π/(M h).
    delta: f64,
    /// τ, s²: the kernel e^{−u²/4τ} in frequency is √(4πτ) e^{−τs²}/Δ per bin in time.
    tau: f64,
    /// Bins each side of a component's nearest bin.
    w: usize,
    /// Index of the grid's centre point t_c.
    centre: usize,
    t_c: f64,
    /// Δ/√(4πτ): the p = 0 term's inverse amplitude at s = 0.
    delta_over_root: f64,
    /// e^{−j²Δ²/4τ} for j = −W…W.
    gauss: Vec<f64>,
    bound: f64,
}

/// One component's bins and weights (+ω and −ω), and e^{iωt_c}.
struct Spread {
    k_plus: usize,
    g_plus: Vec<f64>,
    k_minus: usize,
    g_minus: Vec<f64>,
    shift: Complex64,
}

impl Kernel {
    fn new(h: f64, n_points: usize) -> Kernel {
        let centre = (n_points - 1) / 2;
        // The farthest grid point from the centre, s_max.
        let s_max = (n_points - 1 - centre) as f64 * h;
        let mut m = good_size((OVERSAMPLING * n_points as f64).ceil() as usize + 1);
        loop {
            let t_f = m as f64 * h;
            let delta = 2.0 * PI / t_f;
            // Aliases p ≠ 0 relative to the p = 0 term at |s| ≤ s_max:
            // Σ_{p≠0} e^{−τ(p²T_F² − 2|p| s_max T_F)} ≤ 2.01 e^{−τT_F(T_F − 2 s_max)}: p = ±1
            // give at most 2 e^{−τT_F(T_F − 2 s_max)}, |p| ≥ 2 less by e^{−τT_F(3T_F − 2 s_max)}.
            let gap = t_f * (t_f - 2.0 * s_max);
            let tau = (2.01 * 3.0 / FFT_TOL).ln() / gap;
            let alias = 2.01 * (-tau * gap).exp();
            // Round-off: the FFT's ~ε log₂M Σ|F_k| (Σ|F_k| ≤ (√(4πτ)/Δ + 1) Σ|b|), divided by
            // the p = 0 term's smallest amplitude √(4πτ) e^{−τ s_max²}/Δ.
            let delta_over_root = delta / (4.0 * PI * tau).sqrt();
            let amp = (tau * s_max * s_max).exp();
            let roundoff = 4.0 * f64::EPSILON * (m as f64).log2() * amp * (1.0 + delta_over_root);
            // The cut: |Ω_k − ω| ≥ (W + ½)Δ left out; a geometric tail each side.
            let cut = |w: usize| {
                let x = (w as f64 + 0.5) * delta;
                let q = (-(x * delta) / (2.0 * tau)).exp();
                2.0 * (-(x * x) / (4.0 * tau)).exp() / (1.0 - q) * amp * delta_over_root
            };
            let mut w = 1usize;
            while cut(w) > FFT_TOL / 3.0 && w < m / 4 {
                w += 1;
            }
            let bound = alias + cut(w) + roundoff;
            if bound <= FFT_TOL || m > 64 * n_points {
                let gauss = (-(w as i64)..=w as i64)
                    .map(|j| (-((j as f64 * delta).powi(2)) / (4.0 * tau)).exp())
                    .collect();
                return Kernel {
                    m,
                    delta,
                    tau,
                    w,
                    centre,
                    t_c: centre as f64 * h,
                    delta_over_root,
                    gauss,
                    bound,
                };
            }
            m = good_size(m + m / 4);
        }
    }

    /// Bins and weights g(Ω_k − ω) e^{−i(Ω_k−ω)t_c} of +ω and −ω, and e^{iωt_c}.
    fn spread(&self, w: f64) -> Spread {
        let one = |w: f64| -> (usize, Vec<f64>) {
            let k0 = (w / self.delta).round();
            let x0 = k0 * self.delta - w; // |x0| ≤ Δ/2
            let a = (-(x0 * x0) / (4.0 * self.tau)).exp();
            let b = (-(x0 * self.delta) / (2.0 * self.tau)).exp();
            // g_j = e^{−(x0 + jΔ)²/4τ} = a b^j e^{−j²Δ²/4τ}
            let mut bj = b.powi(-(self.w as i32));
            let g = self
                .gauss
                .iter()
                .map(|&e| {
                    let v = a * bj * e;
                    bj *= b;
                    v
                })
                .collect();
            let first = (k0 as i64 - self.w as i64).rem_euclid(self.m as i64) as usize;
            (first, g)
        };
        let (k_plus, g_plus) = one(w);
        let (k_minus, g_minus) = one(-w);
        Spread {
            k_plus,
            g_plus,
            k_minus,
            g_minus,
            shift: Complex64::from_polar(1.0, w * self.t_c),
        }
    }

    /// Adds b g_j e^{−i(Ω_k−ω)t_c} to bins first, first+1, … (mod M). The modulation
    /// e^{−iΩ_k t_c} = e^{−2πi k c/M} (c the centre index) is applied instead as the output
    /// index shift, and e^{iωt_c} is in b.
    fn add(&self, buf: &mut [Complex64], first: usize, g: &[f64], b: Complex64) {
        let m = self.m;
        if first + g.len() <= m {
            for (slot, &gj) in buf[first..first + g.len()].iter_mut().zip(g) {
                *slot += b * gj;
            }
        } else {
            for (j, &gj) in g.iter().enumerate() {
                buf[(first + j) % m] += b * gj;
            }
        }
    }
}

/// The smallest n' ≥ n of the form 2^a 3^b 5^c (fast FFT lengths).
fn good_size(n: usize) -> usize {
    let mut m = n.max(1);
    loop {
        let mut r = m;
        for p in [2, 3, 5] {
            while r.is_multiple_of(p) {
                r /= p;
            }
        }
        if r == 1 {
            return m;
        }
        m += 1;
    }
}

/// An inverse FFT plan of length m, planned once per length for the whole process.
fn inverse_plan(m: usize) -> Arc<dyn Fft<f64>> {
    static PLANNER: OnceLock<Mutex<FftPlanner<f64>>> = OnceLock::new();
    let planner = PLANNER.get_or_init(|| Mutex::new(FftPlanner::new()));
    // A panic elsewhere while planning leaves the planner's cache usable.
    let mut p = planner.lock().unwrap_or_else(|e| e.into_inner());
    p.plan_fft_inverse(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pairwise_layout_holds_the_point_major_synthesis_to_the_bit() {
        let omega = [0.31, 0.7, 1.3, 2.9];
        let n_sig = 6;
        let coef: Vec<Complex64> = (0..omega.len() * n_sig)
            .map(|i| Complex64::from_polar(1.0 + 0.1 * i as f64, 0.37 * i as f64))
            .collect();
        let (h, n) = (0.05, 1001);
        let mut point_major = vec![0.0; 2 * n_sig * n];
        let mut pairs = vec![0.0; 2 * n_sig * n];
        let e1 = synthesise(&omega, &coef, n_sig, h, n, &mut point_major);
        let e2 = synthesise_pairs(&omega, &coef, n_sig, h, n, &mut pairs, |x| x);
        assert_eq!(e1, e2);
        for j in 0..n {
            for sig in 0..n_sig {
                let (p, q) = (sig / 2, sig % 2);
                for d in 0..2 {
                    let a = point_major[j * 2 * n_sig + 2 * sig + d];
                    let b = pairs[4 * (p * n + j) + 2 * q + d];
                    assert_eq!(a.to_bits(), b.to_bits(), "point {j} signal {sig}");
                }
            }
        }
    }

    #[test]
    fn good_sizes_have_only_factors_2_3_5() {
        assert_eq!(good_size(7), 8);
        assert_eq!(good_size(77), 80);
        assert_eq!(good_size(76_951), 77_760);
        assert_eq!(good_size(1), 1);
    }
}

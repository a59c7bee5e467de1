//! Short-term prediction of the excitation force from its past (the thesis's first future
//! study, chapter 5): an autoregressive model fitted by least squares on a window of past
//! samples, F̂(t + h) from F(t), F(t − Δ), …, F(t − (p−1)Δ); a Kalman filter on the same
//! model (the AR model as a state-space companion form, measurement noise R); or the true
//! future (`perfect`, the ceiling of prediction). Pure: samples in, forecast out.
//!
//! ```
//! use wecstudy::control::predictor::ArModel;
//! // A sinusoid is an AR(2) process: x_k = 2 cos(ωΔ) x_{k−1} − x_{k−2}.
//! let dt = 0.5;
//! let past: Vec<f64> = (0..200).map(|k| (0.7 * k as f64 * dt).sin()).collect();
//! let ar = ArModel::fit(&past, 4).unwrap();
//! let f = ar.forecast(&past, 10);
//! let truth = (0.7 * 209.0 * dt).sin();
//! assert!((f[9] - truth).abs() < 1e-6);
//! ```

use serde::{Deserialize, Serialize};

use super::kalman::Covariance;

/// Where the predictive controller's forecast of the excitation comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PredictorKind {
    /// An autoregressive model fitted on a past window, refitted at every latch (the default).
    #[default]
    Ar,
    /// A Kalman filter on the same AR model, through the window's samples (with measurement noise).
    Kalman,
    /// The true future of the record (not causal: the ceiling of the method).
    Perfect,
}

impl PredictorKind {
    /// Its name in files.
    pub fn name(self) -> &'static str {
        match self {
            PredictorKind::Ar => "ar",
            PredictorKind::Kalman => "kalman",
            PredictorKind::Perfect => "perfect",
        }
    }
}

/// An AR(p) model x_k = Σᵢ aᵢ x_{k−i} + e_k on samples Δ apart, with the variance of e.
#[derive(Debug, Clone, PartialEq)]
pub struct ArModel {
    /// a₁ … a_p.
    pub coefficients: Vec<f64>,
    /// Variance of the one-step residual over the fitting window.
    pub residual_variance: f64,
}

impl ArModel {
    /// Least-squares fit of order `p` on `x` (oldest first); a tiny ridge (1e-9 of the
    /// signal's energy) keeps the normal equations regular on a pure sinusoid. `None` when
    /// the window is shorter than 2p + 1 samples or the signal is zero.
    pub fn fit(x: &[f64], p: usize) -> Option<ArModel> {
        let n = x.len();
        if p == 0 || n < 2 * p + 1 {
            return None;
        }
        let mut eq = NormalEquations::new(p);
        for k in p..n {
            eq.row(x, k, 1.0);
        }
        eq.solve()
    }

    /// The order p.
    pub fn order(&self) -> usize {
        self.coefficients.len()
    }

    /// x̂_{n}, …, x̂_{n+steps−1} after the samples `past` (oldest first, at least p of them),
    /// by iterating the model on its own predictions.
    pub fn forecast(&self, past: &[f64], steps: usize) -> Vec<f64> {
        let p = self.order();
        let mut buf: Vec<f64> = past[past.len().saturating_sub(p)..].to_vec();
        let mut out = Vec::with_capacity(steps);
        for _ in 0..steps {
            let m = buf.len();
            let x: f64 = (0..p.min(m))
                .map(|i| self.coefficients[i] * buf[m - 1 - i])
                .sum();
            out.push(x);
            buf.push(x);
        }
        out
    }

    /// The Kalman filter's forecast on this model: the state [x_k, …, x_{k−p+1}] (companion
    /// form, process noise the residual variance on its first component) is filtered
    /// through the measurements `measured` (oldest first) with measurement-noise variance
    /// `r`, from a broad prior (the measurements' mean square on every component), then
    /// propagated `steps` ahead without measurements. With r → 0 it is
    /// [`ArModel::forecast`] of the measurements. O(p²) per measurement without allocation
    /// ([`Covariance`]); the planner runs the steady-state filter instead
    /// ([`super::kalman::steady_forecast`]).
    pub fn kalman_forecast(&self, measured: &[f64], r: f64, steps: usize) -> Vec<f64> {
        let p = self.order();
        let a = &self.coefficients;
        let q = self.residual_variance.max(0.0);
        let mut x = vec![0.0; p];
        // A broad prior: the signal's own variance on every component.
        let var = measured.iter().map(|v| v * v).sum::<f64>() / measured.len().max(1) as f64;
        let mut cov = Covariance::broad(p, var);
        let step = |x: &mut [f64]| {
            let x0: f64 = (0..p).map(|j| a[j] * x[j]).sum();
            x.copy_within(0..p - 1, 1);
            x[0] = x0;
        };
        for (i, &z) in measured.iter().enumerate() {
            step(&mut x);
            let innov = z - x[0];
            for (xi, g) in x.iter_mut().zip(cov.step(a, q, r, i > 0)) {
                *xi += g * innov;
            }
        }
        let mut out = Vec::with_capacity(steps);
        for _ in 0..steps {
            step(&mut x);
            out.push(x[0]);
        }
        out
    }
}

/// The least-squares normal equations of an AR(p) fit — AᵀA, Aᵀb and bᵀb over its rows,
/// one row per predicted sample x_k from x_{k−1}, …, x_{k−p} — kept as sums, so that rows
/// can be added and removed as a window slides ([`SlidingFit`]).
#[derive(Debug, Clone, PartialEq)]
pub struct NormalEquations {
    p: usize,
    /// AᵀA, lower triangle (row-major p × p).
    ata: Vec<f64>,
    atb: Vec<f64>,
    bb: f64,
    rows: usize,
}

impl NormalEquations {
    /// No rows yet, order `p`.
    pub fn new(p: usize) -> NormalEquations {
        NormalEquations {
            p,
            ata: vec![0.0; p * p],
            atb: vec![0.0; p],
            bb: 0.0,
            rows: 0,
        }
    }

    /// Adds (`sign` 1) or removes (−1) the row predicting `x[k]` (k ≥ p).
    pub fn row(&mut self, x: &[f64], k: usize, sign: f64) {
        let p = self.p;
        let xk = x[k];
        // x_{k−p} … x_{k−1}: read newest first, x_{k−1−j} is lags' j-th from the end.
        let lags = &x[k - p..k];
        for (i, &l) in lags.iter().rev().enumerate() {
            let xi = sign * l;
            self.atb[i] += xi * xk;
            let r = &mut self.ata[i * p..i * p + i + 1];
            for (v, lj) in r.iter_mut().zip(lags.iter().rev()) {
                *v += xi * lj;
            }
        }
        self.bb += sign * xk * xk;
        if sign > 0.0 {
            self.rows += 1;
        } else {
            self.rows = self.rows.saturating_sub(1);
        }
    }

    /// The least-squares AR model with a ridge of 1e-9 of the mean diagonal (regular on a
    /// pure sinusoid), its residual variance bᵀb − 2aᵀAᵀb + aᵀAᵀAa over the rows; `None`
    /// without rows or signal.
    pub fn solve(&self) -> Option<ArModel> {
        let p = self.p;
        if p == 0 || self.rows == 0 {
            return None;
        }
        let ata = &self.ata;
        let energy: f64 = (0..p).map(|i| ata[i * p + i]).sum::<f64>() / p as f64;
        if !(energy.is_finite() && energy > 0.0) {
            return None;
        }
        // Cholesky L Lᵀ of the ridged AᵀA (row-major lower triangle), by rows.
        let ridge = 1e-9 * energy;
        let mut l = vec![0.0; p * p];
        for i in 0..p {
            for j in 0..=i {
                let (li, lj) = (&l[i * p..i * p + j], &l[j * p..j * p + j]);
                let s = ata[i * p + j] - li.iter().zip(lj).map(|(u, v)| u * v).sum::<f64>();
                if i == j {
                    let s = s + ridge;
                    if !(s.is_finite() && s > 0.0) {
                        return None;
                    }
                    l[i * p + i] = s.sqrt();
                } else {
                    l[i * p + j] = s / l[j * p + j];
                }
            }
        }
        // L y = Aᵀb, then Lᵀ a = y.
        let mut a = self.atb.clone();
        for i in 0..p {
            let s: f64 = l[i * p..i * p + i].iter().zip(&a).map(|(u, v)| u * v).sum();
            a[i] = (a[i] - s) / l[i * p + i];
        }
        for i in (0..p).rev() {
            let s: f64 = (i + 1..p).map(|k| l[k * p + i] * a[k]).sum();
            a[i] = (a[i] - s) / l[i * p + i];
        }
        // aᵀ AᵀA a from the lower triangle.
        let mut quad = 0.0;
        for i in 0..p {
            let row = &ata[i * p..i * p + i];
            let off: f64 = row.iter().zip(&a).map(|(u, v)| u * v).sum();
            quad += a[i] * (ata[i * p + i] * a[i] + 2.0 * off);
        }
        let atb_a: f64 = a.iter().zip(&self.atb).map(|(u, v)| u * v).sum();
        let ss = self.bb - 2.0 * atb_a + quad;
        Some(ArModel {
            coefficients: a,
            residual_variance: ss.max(0.0) / self.rows as f64,
        })
    }
}

/// An AR fit on a window sliding along one record sampled on a fixed grid: samples are
/// read once and the normal equations move with the window (rows in, rows out), so a refit
/// costs O(p²) per new sample instead of O(N p²) for the whole window.
///
/// ```
/// use wecstudy::control::predictor::{ArModel, SlidingFit};
/// let x: Vec<f64> = (0..400).map(|k| (0.3 * k as f64).sin() + 0.2 * (0.71 * k as f64).cos()).collect();
/// let mut s = SlidingFit::new(4);
/// s.fit(0, 300, &mut |k| x[k]).unwrap();
/// let slid = s.fit(40, 360, &mut |k| x[k]).unwrap();
/// let direct = ArModel::fit(&x[40..360], 4).unwrap();
/// for (a, b) in slid.coefficients.iter().zip(&direct.coefficients) {
///     assert!((a - b).abs() < 1e-9, "{a} {b}");
/// }
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SlidingFit {
    eq: NormalEquations,
    samples: Vec<f64>,
    /// The window [lo, hi) of the equations, in samples.
    lo: usize,
    hi: usize,
    /// Moves since the equations were last summed afresh (bounds the rounding drift).
    moves: usize,
}

impl SlidingFit {
    /// Order `p`, no samples yet.
    pub fn new(p: usize) -> SlidingFit {
        SlidingFit {
            eq: NormalEquations::new(p),
            samples: Vec::new(),
            lo: 0,
            hi: 0,
            moves: 0,
        }
    }

    /// The fit on samples [lo, hi) of the record, `sample(k)` its k-th sample (read once
    /// each); as [`ArModel::fit`] on them (to rounding), `None` on fewer than 2p + 1.
    pub fn fit(
        &mut self,
        lo: usize,
        hi: usize,
        sample: &mut dyn FnMut(usize) -> f64,
    ) -> Option<ArModel> {
        let p = self.eq.p;
        if p == 0 || hi < lo + 2 * p + 1 {
            return None;
        }
        while self.samples.len() < hi {
            let k = self.samples.len();
            self.samples.push(sample(k));
        }
        let x = &self.samples;
        // Rows predict samples [lo + p, hi).
        let (a0, b0, a1, b1) = (self.lo + p, self.hi, lo + p, hi);
        if b0 > a0 && a1 >= a0 && b1 >= b0 && a1 <= b0 && self.moves < 256 {
            for k in a0..a1 {
                self.eq.row(x, k, -1.0);
            }
            for k in b0..b1 {
                self.eq.row(x, k, 1.0);
            }
            self.moves += 1;
        } else {
            self.eq = NormalEquations::new(p);
            for k in a1..b1 {
                self.eq.row(x, k, 1.0);
            }
            self.moves = 0;
        }
        (self.lo, self.hi) = (lo, hi);
        self.eq.solve()
    }

    /// The mean square of the samples the last fit predicted (0 before any).
    pub fn mean_square(&self) -> f64 {
        if self.eq.rows == 0 {
            0.0
        } else {
            self.eq.bb / self.eq.rows as f64
        }
    }
}

/// The classic goodness of fit of a forecast against the truth, 1 − ‖x̂ − x‖² / ‖x‖²
/// (1 perfect, 0 no better than predicting zero).
pub fn goodness_of_fit(forecast: &[f64], truth: &[f64]) -> f64 {
    let (mut e, mut s) = (0.0, 0.0);
    for (f, x) in forecast.iter().zip(truth) {
        e += (f - x).powi(2);
        s += x * x;
    }
    if s > 0.0 { 1.0 - e / s } else { f64::NAN }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn an_ar_fit_recovers_a_known_ar2_process_and_kalman_without_noise_agrees() {
        // x_k = 1.6 x_{k-1} − 0.8 x_{k-2} + e_k with a deterministic pseudo-random e.
        let mut x = vec![0.0, 1.0];
        let mut s: u64 = 12345;
        for _ in 0..4000 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let e = ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5;
            let n = x.len();
            x.push(1.6 * x[n - 1] - 0.8 * x[n - 2] + e);
        }
        let ar = ArModel::fit(&x, 2).unwrap();
        assert!(
            (ar.coefficients[0] - 1.6).abs() < 0.03,
            "{:?}",
            ar.coefficients
        );
        assert!(
            (ar.coefficients[1] + 0.8).abs() < 0.03,
            "{:?}",
            ar.coefficients
        );
        // uniform(−0.5, 0.5) has variance 1/12
        assert!((ar.residual_variance - 1.0 / 12.0).abs() < 0.01);
        let a = ar.forecast(&x, 5);
        let k = ar.kalman_forecast(&x[x.len() - 200..], 1e-12, 5);
        for (u, v) in a.iter().zip(&k) {
            assert!((u - v).abs() < 1e-6 * (1.0 + u.abs()), "{a:?} {k:?}");
        }
        assert!(ArModel::fit(&x[..4], 2).is_none());
        assert_eq!(goodness_of_fit(&[1.0, 2.0], &[1.0, 2.0]), 1.0);
    }

    /// The AR model's companion matrix F (first row the coefficients, ones below the diagonal),
    /// dense (the Kalman tests' too).
    pub(crate) fn companion(ar: &ArModel) -> DMatrix<f64> {
        let p = ar.order();
        let mut f = DMatrix::<f64>::zeros(p, p);
        for j in 0..p {
            f[(0, j)] = ar.coefficients[j];
        }
        for i in 1..p {
            f[(i, i - 1)] = 1.0;
        }
        f
    }

    /// The textbook Kalman filter on dense matrices (F P Fᵀ + Q, K = P Hᵀ / (H P Hᵀ + r),
    /// P ← (I − K H) P), the reference for the companion-form shortcuts.
    fn dense_kalman(ar: &ArModel, measured: &[f64], r: f64, steps: usize) -> Vec<f64> {
        let p = ar.order();
        let f = companion(ar);
        let mut qm = DMatrix::<f64>::zeros(p, p);
        qm[(0, 0)] = ar.residual_variance;
        let var = measured.iter().map(|v| v * v).sum::<f64>() / measured.len() as f64;
        let mut pm = DMatrix::<f64>::identity(p, p) * var;
        let mut x = DVector::<f64>::zeros(p);
        for &z in measured {
            x = &f * &x;
            pm = &f * &pm * f.transpose() + &qm;
            let s = pm[(0, 0)] + r;
            let k = pm.column(0) / s;
            x += &k * (z - x[0]);
            let hp = pm.row(0).clone_owned();
            pm -= &k * hp;
        }
        (0..steps)
            .map(|_| {
                x = &f * &x;
                x[0]
            })
            .collect()
    }

    /// A two-peaked sea-like signal sampled at T/12 (900 samples) with a little noise, as the
    /// planner's AR(12) fits (the Kalman tests' too).
    pub(crate) fn sea_like_signal() -> Vec<f64> {
        let mut s: u64 = 99;
        (0..900)
            .map(|k| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let e = ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5;
                let t = k as f64 * 0.6667;
                1e5 * ((0.785 * t).sin() + 0.5 * (0.93 * t + 1.0).sin() + 0.3 * (0.6 * t).cos())
                    + 2e3 * e
            })
            .collect()
    }

    #[test]
    fn the_companion_form_kalman_filter_forecasts_as_the_textbook_filter() {
        let x = sea_like_signal();
        let ar = ArModel::fit(&x[..600], 12).unwrap();
        let ms = x[..600].iter().map(|v| v * v).sum::<f64>() / 600.0;
        for (tail, noise) in [(48, 1e-3), (400, 1e-3), (48, 1e-1), (48, 1e-6)] {
            let past = &x[600 - tail..600];
            let fast = ar.kalman_forecast(past, noise * ms, 40);
            let dense = dense_kalman(&ar, past, noise * ms, 40);
            let scale = dense.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let worst = fast
                .iter()
                .zip(&dense)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(
                worst <= 1e-9 * scale,
                "tail {tail}, noise {noise}: {worst} of {scale}"
            );
        }
    }
}

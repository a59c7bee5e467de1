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

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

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
        let mut ata = DMatrix::<f64>::zeros(p, p);
        let mut atb = DVector::<f64>::zeros(p);
        for k in p..n {
            for i in 0..p {
                let xi = x[k - 1 - i];
                atb[i] += xi * x[k];
                for j in 0..=i {
                    ata[(i, j)] += xi * x[k - 1 - j];
                }
            }
        }
        for i in 0..p {
            for j in 0..i {
                ata[(j, i)] = ata[(i, j)];
            }
        }
        let energy: f64 = (0..p).map(|i| ata[(i, i)]).sum::<f64>() / p as f64;
        if !(energy.is_finite() && energy > 0.0) {
            return None;
        }
        for i in 0..p {
            ata[(i, i)] += 1e-9 * energy;
        }
        let a = ata.cholesky()?.solve(&atb);
        let coefficients: Vec<f64> = a.iter().copied().collect();
        let mut ss = 0.0;
        for k in p..n {
            let pred: f64 = (0..p).map(|i| coefficients[i] * x[k - 1 - i]).sum();
            ss += (x[k] - pred).powi(2);
        }
        Some(ArModel {
            coefficients,
            residual_variance: ss / (n - p) as f64,
        })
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
    /// `r`, then propagated `steps` ahead without measurements. With r → 0 it is
    /// [`ArModel::forecast`] of the measurements.
    pub fn kalman_forecast(&self, measured: &[f64], r: f64, steps: usize) -> Vec<f64> {
        let p = self.order();
        let a = &self.coefficients;
        let q = self.residual_variance.max(0.0);
        let mut x = vec![0.0; p];
        // A broad prior: the signal's own variance on every component.
        let var = measured.iter().map(|v| v * v).sum::<f64>() / measured.len().max(1) as f64;
        let mut pm = DMatrix::<f64>::identity(p, p) * var.max(1e-300);
        let mut f = DMatrix::<f64>::zeros(p, p);
        for j in 0..p {
            f[(0, j)] = a[j];
        }
        for i in 1..p {
            f[(i, i - 1)] = 1.0;
        }
        let step = |x: &[f64]| -> Vec<f64> {
            let mut n = vec![0.0; p];
            n[0] = (0..p).map(|j| a[j] * x[j]).sum();
            n[1..p].copy_from_slice(&x[..(p - 1)]);
            n
        };
        for &z in measured {
            // predict
            x = step(&x);
            pm = &f * &pm * f.transpose();
            pm[(0, 0)] += q;
            // update with z = x₀ + v
            let s = pm[(0, 0)] + r;
            if s > 0.0 {
                let k: Vec<f64> = (0..p).map(|i| pm[(i, 0)] / s).collect();
                let innov = z - x[0];
                for i in 0..p {
                    x[i] += k[i] * innov;
                }
                let row0: Vec<f64> = (0..p).map(|j| pm[(0, j)]).collect();
                for i in 0..p {
                    for j in 0..p {
                        pm[(i, j)] -= k[i] * row0[j];
                    }
                }
            }
        }
        let mut out = Vec::with_capacity(steps);
        for _ in 0..steps {
            x = step(&x);
            out.push(x[0]);
        }
        out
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
mod tests {
    use super::*;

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
}

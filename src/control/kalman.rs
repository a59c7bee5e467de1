//! The Kalman filter on an AR(p) model of the excitation ([`super::predictor::ArModel`] as a
//! state-space companion form, state [x_k, …, x_{k−p+1}], process noise the residual variance
//! q on its first component, measurement z = x₀ + v of noise variance r): its covariance
//! recursion ([`Covariance`], O(p²) a step by the companion form) and the steady-state
//! filter's forecast ([`steady_forecast`]), with the gain of a covariance carried along the
//! record (the predictive planner advances it one step per sample of the record's grid, so
//! the gain costs O(p²) per sample instead of per sample of every forecast).
//!
//! ```
//! use wecstudy::control::kalman::{Covariance, steady_forecast};
//! use wecstudy::control::predictor::ArModel;
//! // x_k = 2 cos(ωΔ) x_{k−1} − x_{k−2}: a sinusoid, predicted exactly once filtered.
//! let (w, dt) = (0.7f64, 0.5f64);
//! let ar = ArModel { coefficients: vec![2.0 * (w * dt).cos(), -1.0], residual_variance: 1e-6 };
//! let mut cov = Covariance::broad(2, 0.5);
//! cov.advance(&ar.coefficients, 1e-6, 1e-9, 200);
//! let gain = cov.gain(&ar.coefficients, 1e-6, 1e-9);
//! let past: Vec<f64> = (0..20).map(|k| (w * k as f64 * dt).sin()).collect();
//! let f = steady_forecast(&ar.coefficients, &gain, &past, 5);
//! assert!((f[4] - (w * 24.0 * dt).sin()).abs() < 1e-6);
//! ```

/// The filtered covariance P (p × p) of the companion-form state, carried from measurement to
/// measurement, with u = P a of the model it was last advanced with.
///
/// A step is O(p²) without allocation: with u = P a, (F P Fᵀ)₀₀ = aᵀu, (F P Fᵀ)₀ₖ = u_{k−1}
/// and (F P Fᵀ)ᵢₖ = P_{i−1,k−1} for i, k ≥ 1 (the whole matrix moved by one row and one
/// column: one shift of the row-major array by p + 1), and the next u = P a summed row by row
/// as the update forms P (tested against the textbook filter on dense matrices).
#[derive(Debug, Clone, PartialEq)]
pub struct Covariance {
    p: usize,
    /// P, row-major.
    pm: Vec<f64>,
    /// P a.
    u: Vec<f64>,
    row0: Vec<f64>,
    gain: Vec<f64>,
}

impl Covariance {
    /// The broad prior `var` I of order `p` (the signal's own variance on every component).
    pub fn broad(p: usize, var: f64) -> Covariance {
        let var = var.max(1e-300);
        let mut pm = vec![0.0; p * p];
        for i in 0..p {
            pm[i * p + i] = var;
        }
        Covariance {
            p,
            pm,
            u: vec![0.0; p],
            row0: vec![0.0; p],
            gain: vec![0.0; p],
        }
    }

    /// u = P a for the model `a` (when the model changed since the last step).
    fn rebase(&mut self, a: &[f64]) {
        self.u.fill(0.0);
        for (row, aj) in self.pm.chunks_exact(self.p).zip(a) {
            for (ui, v) in self.u.iter_mut().zip(row) {
                *ui += aj * v;
            }
        }
    }

    /// One measurement of the model `a` (process noise `q`, measurement noise `r`): predicts
    /// P, returns the gain K = P⁻ Hᵀ / (H P⁻ Hᵀ + r) the state update uses, and updates P.
    /// `rebased`: u = P a is already of this model (it is after a step with the same `a`).
    pub fn step(&mut self, a: &[f64], q: f64, r: f64, rebased: bool) -> &[f64] {
        // The planner's order, compiled with its loops' lengths known (the same sums).
        if self.p == 12 {
            self.step_of_order(12, a, q, r, rebased);
        } else {
            self.step_of_order(self.p, a, q, r, rebased);
        }
        &self.gain
    }

    #[inline(always)]
    fn step_of_order(&mut self, p: usize, a: &[f64], q: f64, r: f64, rebased: bool) {
        if !rebased {
            self.rebase(a);
        }
        let (pm, u, a) = (&mut self.pm[..p * p], &mut self.u[..p], &a[..p]);
        // predict
        if p > 1 {
            pm.copy_within(0..p * p - p - 1, p + 1);
        }
        pm[0] = a.iter().zip(u.iter()).map(|(a, u)| a * u).sum::<f64>() + q.max(0.0);
        for k in 1..p {
            pm[k] = u[k - 1];
            pm[k * p] = u[k - 1];
        }
        // update with z = x₀ + v; P symmetric, so P a = Σ_j a_j P_j.
        let s = pm[0] + r;
        u.fill(0.0);
        let gain = &mut self.gain[..p];
        if s > 0.0 {
            let row0 = &mut self.row0[..p];
            row0.copy_from_slice(&pm[..p]);
            for i in 0..p {
                let g = row0[i] / s;
                gain[i] = g;
                let (row, aj) = (&mut pm[i * p..(i + 1) * p], a[i]);
                for c in 0..p {
                    row[c] -= g * row0[c];
                    u[c] += aj * row[c];
                }
            }
        } else {
            gain.fill(0.0);
            for i in 0..p {
                let (row, aj) = (&pm[i * p..(i + 1) * p], a[i]);
                for c in 0..p {
                    u[c] += aj * row[c];
                }
            }
        }
    }

    /// `steps` measurements of the model `a` (their values do not enter the covariance).
    pub fn advance(&mut self, a: &[f64], q: f64, r: f64, steps: usize) {
        for i in 0..steps {
            self.step(a, q, r, i > 0);
        }
    }

    /// The gain the next measurement of the model `a` would get: the first column of
    /// F P Fᵀ + Q over its first element plus `r` (P unchanged).
    pub fn gain(&mut self, a: &[f64], q: f64, r: f64) -> Vec<f64> {
        self.rebase(a);
        let p00 = a.iter().zip(&self.u).map(|(a, u)| a * u).sum::<f64>() + q.max(0.0);
        let s = p00 + r;
        if s.is_nan() || s <= 0.0 {
            return vec![0.0; self.p];
        }
        let mut k = Vec::with_capacity(self.p);
        k.push(p00 / s);
        k.extend(self.u[..self.p - 1].iter().map(|u| u / s));
        k
    }
}

/// The steady-state Kalman filter's forecast x̂_{n}, …, x̂_{n+steps−1} on the model `a` with
/// the constant gain `gain`, after the measurements `measured` (oldest first, at least p): the
/// state starts as the first p measurements (what they determine without noise), and each
/// further one is filtered, x̂ ← F x̂ + K (z − (F x̂)₀); then the model runs on alone. O(p) a
/// measurement.
pub fn steady_forecast(a: &[f64], gain: &[f64], measured: &[f64], steps: usize) -> Vec<f64> {
    let p = a.len();
    let mut x = vec![0.0; p];
    let m = measured.len();
    let start = p.min(m);
    // x = [z_{start−1}, …, z_0]
    for (xi, z) in x.iter_mut().zip(measured[..start].iter().rev()) {
        *xi = *z;
    }
    let step = |x: &mut [f64]| {
        let x0: f64 = a.iter().zip(x.iter()).map(|(a, x)| a * x).sum();
        x.copy_within(0..p - 1, 1);
        x[0] = x0;
    };
    for &z in &measured[start..] {
        step(&mut x);
        let innov = z - x[0];
        for (xi, g) in x.iter_mut().zip(gain) {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::predictor::ArModel;
    use crate::control::predictor::tests::companion;
    use nalgebra::{DMatrix, DVector};

    /// A two-peaked sea-like signal sampled at T/12 with a little noise, and AR(12) models
    /// fitted on two of its windows (the planner's order).
    fn signal() -> (Vec<f64>, ArModel, ArModel) {
        let x = crate::control::predictor::tests::sea_like_signal();
        let a = ArModel::fit(&x[..600], 12).unwrap();
        let b = ArModel::fit(&x[200..800], 12).unwrap();
        (x, a, b)
    }

    /// The textbook step on dense matrices: P⁻ = F P Fᵀ + Q, K = P⁻ Hᵀ / (H P⁻ Hᵀ + r),
    /// P ← (I − K H) P⁻; returns K.
    fn dense_step(ar: &ArModel, pm: &mut DMatrix<f64>, r: f64) -> DVector<f64> {
        let f = companion(ar);
        let mut pred = &f * &*pm * f.transpose();
        pred[(0, 0)] += ar.residual_variance;
        let k = pred.column(0) / (pred[(0, 0)] + r);
        let hp = pred.row(0).clone_owned();
        *pm = &pred - &k * hp;
        k
    }

    #[test]
    fn the_carried_covariance_is_the_textbook_riccati_recursion_through_a_model_change() {
        let (x, a, b) = signal();
        let ms = x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64;
        let r = 1e-3 * ms;
        let mut dense = DMatrix::<f64>::identity(12, 12) * ms;
        let mut cov = Covariance::broad(12, ms);
        for (ar, steps) in [(&a, 60), (&b, 40), (&a, 7)] {
            for i in 0..steps {
                let k = dense_step(ar, &mut dense, r);
                let g = cov.step(&ar.coefficients, ar.residual_variance, r, i > 0);
                for (u, v) in g.iter().zip(k.iter()) {
                    assert!((u - v).abs() < 1e-9, "gain {g:?} vs {k}");
                }
            }
        }
        let scale = dense.amax();
        for i in 0..12 {
            for j in 0..12 {
                let d = (cov.pm[i * 12 + j] - dense[(i, j)]).abs();
                assert!(d < 1e-9 * scale, "P[{i}, {j}]: {d} of {scale}");
            }
        }
        // The next gain without a step is the next step's.
        let g = cov.gain(&b.coefficients, b.residual_variance, r);
        let k = dense_step(&b, &mut dense, r);
        for (u, v) in g.iter().zip(k.iter()) {
            assert!((u - v).abs() < 1e-9, "gain {g:?} vs {k}");
        }
    }

    #[test]
    fn the_steady_state_filter_forecasts_as_the_textbook_steady_state_filter() {
        let (x, a, _) = signal();
        let ms = x[..600].iter().map(|v| v * v).sum::<f64>() / 600.0;
        for noise in [1e-3, 1e-1, 1e-6] {
            let r = noise * ms;
            // The textbook: the discrete Riccati equation iterated densely to its fixed point.
            let mut pm = DMatrix::<f64>::identity(12, 12) * ms;
            let mut k = dense_step(&a, &mut pm, r);
            for it in 0.. {
                let next = dense_step(&a, &mut pm, r);
                let moved = (&next - &k).amax();
                k = next;
                if moved < 1e-15 {
                    break;
                }
                assert!(it < 100_000, "the Riccati iteration does not converge");
            }
            let f = companion(&a);
            let past = &x[600 - 48..600];
            let mut xs = DVector::<f64>::zeros(12);
            for i in 0..12 {
                xs[i] = past[11 - i];
            }
            for &z in &past[12..] {
                xs = &f * &xs;
                let innov = z - xs[0];
                xs += &k * innov;
            }
            let dense: Vec<f64> = (0..40)
                .map(|_| {
                    xs = &f * &xs;
                    xs[0]
                })
                .collect();
            // Carried along a record of 1800 samples (a 1200 s run at T/12 of 8 s).
            let mut cov = Covariance::broad(12, ms);
            cov.advance(&a.coefficients, a.residual_variance, r, 1800);
            let gain = cov.gain(&a.coefficients, a.residual_variance, r);
            let fast = steady_forecast(&a.coefficients, &gain, past, 40);
            let scale = dense.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let worst = fast
                .iter()
                .zip(&dense)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(worst <= 1e-9 * scale, "noise {noise}: {worst} of {scale}");
        }
    }
}

//! The planner's search over holds ([`Planner::plan`], module docs of
//! [`super`]): the held states and the forced response over the horizon, the value of each
//! candidate hold (its first stroke, then the better of the two continuations) and the
//! parabola through the best. The loops run over the model's state, d = 2 + n_r numbers:
//! they are compiled for each common d ([`Fixed`], d ≤ 12: unrolled, without index checks)
//! and for any other ([`Runtime`]), one body for both. The sums are those of a plain loop
//! (each dot product in order from its first term), so every d computes the same numbers
//! to the bit.
//!
//! A latch forms the state Φᵐ y column by column, all d rows at once (the powers are stored
//! by columns), and a hold that reaches the horizon does not propagate the radiation states
//! no stroke will read.

use super::Planner;

/// The state size d of a plan.
pub(super) trait Dim: Copy {
    /// d.
    fn get(self) -> usize;
}

/// A state size known when compiling.
#[derive(Debug, Clone, Copy)]
pub(super) struct Fixed<const D: usize>;

impl<const D: usize> Dim for Fixed<D> {
    #[inline(always)]
    fn get(self) -> usize {
        D
    }
}

/// A state size known at run time only.
#[derive(Debug, Clone, Copy)]
pub(super) struct Runtime(pub usize);

impl Dim for Runtime {
    #[inline(always)]
    fn get(self) -> usize {
        self.0
    }
}

/// aᵀb over the first `n` numbers, summed in order from the first term.
#[inline(always)]
fn dot(a: &[f64], b: &[f64], n: usize) -> f64 {
    let (a, b) = (&a[..n], &b[..n]);
    let mut s = -0.0;
    for i in 0..n {
        s += a[i] * b[i];
    }
    s
}

/// `out` ← Φ x (row-major Φ of size n).
#[inline(always)]
fn matvec(phi: &[f64], x: &[f64], out: &mut [f64], n: usize) {
    let (phi, x, out) = (&phi[..n * n], &x[..n], &mut out[..n]);
    for i in 0..n {
        out[i] = dot(&phi[i * n..], x, n);
    }
}

/// aᵀb over the shorter of the two in four running sums, whose additions do not wait on
/// each other's (the drag's sum over a stroke's kicks, up to a horizon long).
#[inline]
fn dot4(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    let mut s = [0.0; 4];
    for (x, y) in ca.zip(cb) {
        s[0] += x[0] * y[0];
        s[1] += x[1] * y[1];
        s[2] += x[2] * y[2];
        s[3] += x[3] * y[3];
    }
    let mut t = (s[0] + s[1]) + (s[2] + s[3]);
    for (x, y) in ra.iter().zip(rb) {
        t += x * y;
    }
    t
}

impl Planner {
    /// The best hold, s, over `n` ≥ 2 steps from the latched state `x0` (the forecast and
    /// the base policy filled), compiled for the planner's state size.
    pub(super) fn search_holds(&mut self, x0: &[f64], n: usize) -> f64 {
        macro_rules! sizes {
            ($($d:literal)*) => {
                match self.d {
                    $($d => self.search(Fixed::<$d>, x0, n),)*
                    d => self.search(Runtime(d), x0, n),
                }
            };
        }
        sizes!(2 3 4 5 6 7 8 9 10 11 12)
    }

    fn search<D: Dim>(&mut self, dim: D, x0: &[f64], n: usize) -> f64 {
        let d = dim.get();
        // Held states: q, q̇ frozen, z decaying.
        let nr = d - 2;
        let nn = nr * nr;
        for j in 0..=n {
            let h = &mut self.held[j * d..(j + 1) * d];
            h[0] = x0[0];
            h[1] = 0.0;
            matvec(&self.pow_h[j * nn..], &x0[2..d], &mut h[2..d], nr);
        }
        // The forced response from rest: P₀ = 0, P_{k+1} = Φ P_k + Γ f_k.
        self.part[..d].fill(0.0);
        for k in 0..n {
            let (a, b) = self.part.split_at_mut((k + 1) * d);
            matvec(&self.phi_f, &a[k * d..], &mut b[..d], d);
            for (v, g) in b[..d].iter_mut().zip(&self.gam_f) {
                *v += g * self.forecast[k];
            }
        }
        let terminal = n == self.steps;
        let stride = self.stride;
        if stride > 1 {
            self.values[..n].fill(f64::NEG_INFINITY);
        }
        for j in (0..n).step_by(stride) {
            self.values[j] = self.value_of(dim, j as f64, n, terminal);
        }
        let (mut best, mut bv) = (0, f64::NEG_INFINITY);
        for (j, &v) in self.values[..n].iter().enumerate() {
            if v > bv {
                (best, bv) = (j, v);
            }
        }
        if stride > 1 {
            // The fine pass: every hold between the best coarse one's neighbours.
            let lo = best.saturating_sub(stride - 1);
            let hi = (best + stride).min(n);
            for j in lo..hi {
                if j % stride != 0 {
                    self.values[j] = self.value_of(dim, j as f64, n, terminal);
                    if self.values[j] > bv {
                        (best, bv) = (j, self.values[j]);
                    }
                }
            }
        }
        let mut frac = 0.0;
        if best > 0 && best + 1 < n {
            let (a, b, c) = (self.values[best - 1], bv, self.values[best + 1]);
            let den = a - 2.0 * b + c;
            if den < 0.0 {
                frac = (0.5 * (a - c) / den).clamp(-0.5, 0.5);
            }
        }
        ((best as f64 + frac) * self.settings.dt_s).max(0.0)
    }

    /// The value of holding `j` steps now over `n` steps, with the better of the two
    /// continuations (module docs); the energy left at the end counts when `terminal`.
    /// Both continuations share the first stroke, which is propagated once.
    fn value_of<D: Dim>(&mut self, dim: D, j: f64, n: usize, terminal: bool) -> f64 {
        let d = dim.get();
        let mut x = std::mem::take(&mut self.x);
        let mut x1 = std::mem::take(&mut self.x1);
        let start = (j.floor() as usize).min(n - 1);
        x[..d].copy_from_slice(&self.held[start * d..(start + 1) * d]);
        let mut k = start;
        let (first, latch) = self.stroke(dim, &mut x, &mut k, n, terminal);
        let v = match latch {
            None => first + self.left(&x, terminal),
            Some(at) => {
                let mut best = f64::NEG_INFINITY;
                for same in [false, true] {
                    x1[..d].copy_from_slice(&x[..d]);
                    let mut kk = k;
                    let mut at = at;
                    let mut e = first;
                    loop {
                        self.hold(dim, &mut x1, &mut kk, at, j, same, n);
                        if kk >= n {
                            break;
                        }
                        let (de, next) = self.stroke(dim, &mut x1, &mut kk, n, terminal);
                        e += de;
                        match next {
                            Some(a) => at = a,
                            None => break,
                        }
                    }
                    best = best.max(e + self.left(&x1, terminal));
                }
                best
            }
        };
        self.x = x;
        self.x1 = x1;
        v
    }

    /// The mechanical energy ½(M+A∞)q̇² + ½(C+K)q² of `x` when `terminal`, else 0.
    fn left(&self, x: &[f64], terminal: bool) -> f64 {
        if terminal {
            0.5 * self.mass * x[1] * x[1] + 0.5 * self.stiffness * x[0] * x[0]
        } else {
            0.0
        }
    }

    /// The free stroke released at step `k` from `x`, to its next velocity zero or the
    /// `n`th step: returns the damper's work B∫q̇² and, at a velocity zero, the fraction θ
    /// of its step where it fell and the stroke's direction; `x` and `k` are left at the
    /// stroke's end (latched: velocity 0), `x` formed only when needed (at a latch, or at
    /// the end when `terminal`).
    ///
    /// The stroke is propagated in closed form: with y = x_r − P_r (r the release step),
    /// x_{r+m} = P_{r+m} + Φᵐ y + Σ_{i ≤ m} Φ^{m−i} e₂ δ_i (δ_i the drag's kicks to the
    /// velocity), so each step costs a d-long dot product for the velocity (and an m-long
    /// one, of adjacent numbers, for the drag).
    fn stroke<D: Dim>(
        &mut self,
        dim: D,
        x: &mut [f64],
        k: &mut usize,
        n: usize,
        terminal: bool,
    ) -> (f64, Option<(f64, f64)>) {
        let d = dim.get();
        let dd = d * d;
        let dt = self.settings.dt_s;
        let mut y = std::mem::take(&mut self.y);
        let mut kicks = std::mem::take(&mut self.kicks);
        let r = *k;
        {
            let (pr, x, y) = (&self.part[r * d..(r + 1) * d], &x[..d], &mut y[..d]);
            for i in 0..d {
                y[i] = x[i] - pr[i];
            }
        }
        kicks.clear();
        kicks.push(0.0);
        let mut energy = 0.0;
        let mut v_prev = x[1];
        let mut dir = 0.0;
        let mut m = 0;
        let mut latched = None;
        let s = self.steps;
        let s1 = s + 1;
        // (Φ_f^{s−j})₁₁, j = 0 … s: the kicks' effect on the velocity, reversed.
        let h_rev = &self.col_rev[s1..2 * s1];
        while *k < n {
            m += 1;
            *k += 1;
            let mut v = self.part[*k * d + 1] + dot(&self.pow_v[m * d..], &y, d);
            if self.drag_step > 0.0 {
                // Σ_{l=1}^{m−1} (Φ_f^{m−l})₁₁ δ_l (kicks holds δ_0 = 0 … δ_{m−1}).
                v += dot4(&h_rev[s1 - m..s], &kicks[1..m]);
                let vk = v / (1.0 + self.drag_step * v.abs());
                kicks.push(vk - v);
                v = vk;
            }
            energy += 0.5 * self.damping * dt * (v_prev * v_prev + v * v);
            if dir == 0.0 {
                dir = v.signum();
            } else if v * dir < 0.0 {
                latched = Some((v_prev / (v_prev - v), dir));
                break;
            }
            v_prev = v;
        }
        if latched.is_some() || terminal {
            // Φᵐ y column by column (the powers are stored so), every row's sum in order.
            let pm = &self.pow_f[m * dd..(m + 1) * dd];
            let pk = &self.part[(r + m) * d..(r + m + 1) * d];
            let xs = &mut x[..d];
            xs.fill(-0.0);
            for c in 0..d {
                let (col, yc) = (&pm[c * d..(c + 1) * d], y[c]);
                for i in 0..d {
                    xs[i] += col[i] * yc;
                }
            }
            // δ_1 … δ_m (none without drag).
            let dl = kicks.get(1..m + 1).unwrap_or(&[]);
            for i in 0..d {
                let mut v = pk[i] + xs[i];
                if !dl.is_empty() {
                    let c = &self.col_rev[i * s1..(i + 1) * s1];
                    v += dot4(&c[s1 - dl.len()..], dl);
                }
                xs[i] = v;
            }
            if latched.is_some() {
                xs[1] = 0.0;
            }
        }
        self.y = y;
        self.kicks = kicks;
        (energy, latched)
    }

    /// The latch at step `k` (θ, direction `at` from [`Planner::stroke`]) held by a
    /// continuation: as long as the first hold `hold` (`same`, to ±Δ/2: the zero falls at
    /// θ of its step, so the hold ends round(hold − 1 + θ) steps after the step's end) or
    /// released by the base policy ([`Planner::fill_base_policy`]); `x`'s radiation states
    /// decay meanwhile (unless the hold reaches the horizon, where no stroke reads them)
    /// and `k` moves to the release (at most `n`).
    #[allow(clippy::too_many_arguments)]
    fn hold<D: Dim>(
        &mut self,
        dim: D,
        x: &mut [f64],
        k: &mut usize,
        at: (f64, f64),
        hold: f64,
        same: bool,
        n: usize,
    ) {
        let (theta, dir) = at;
        let d = dim.get();
        let nr = d - 2;
        let next = if dir > 0.0 {
            &self.release_down
        } else {
            &self.release_up
        };
        let until = if same {
            *k + (hold - 1.0 + theta).round().max(0.0) as usize
        } else {
            next[(*k).min(n - 1)].max(*k)
        };
        let l = until.min(n) - *k;
        if l > 0 {
            if *k + l < n {
                self.y[..nr].copy_from_slice(&x[2..d]);
                matvec(&self.pow_h[l * nr * nr..], &self.y, &mut x[2..d], nr);
            }
            *k += l;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::plan_settings::PlannerSettings;
    use crate::control::predictive::LinearHeave;
    use crate::control::predictor::PredictorKind;
    use nalgebra::{DMatrix, DVector};

    /// A buoy with five radiation states (d = 7, as the built-in buoy's fit), drag `drag`.
    fn model(drag: f64) -> LinearHeave {
        let mut rad_a = DMatrix::<f64>::zeros(5, 5);
        for i in 0..5 {
            rad_a[(i, i)] = -0.4 - 0.3 * i as f64;
            if i + 1 < 5 {
                rad_a[(i, i + 1)] = 0.9 - 0.2 * i as f64;
                rad_a[(i + 1, i)] = -(0.9 - 0.2 * i as f64);
            }
        }
        LinearHeave {
            mass: 85e3,
            stiffness: 5e5,
            damping: 1e5,
            rad_a,
            rad_b: DVector::from_vec(vec![1.0, 0.5, -0.3, 0.2, 0.1]),
            rad_c: DVector::from_vec(vec![2e4, -1e4, 5e3, 3e3, -2e3]),
            drag,
        }
    }

    #[test]
    fn the_search_compiled_for_the_state_size_releases_as_the_run_time_one_to_the_bit() {
        let force = |t: f64| 1e5 * (0.785 * t).sin() + 4e4 * (1.1 * t + 0.3).cos();
        for (drag, stride) in [(0.0, 1), (0.0, 4), (400.0, 1)] {
            let s = PlannerSettings::for_period(PredictorKind::Perfect, 8.0, 1.0, 32.0);
            let mut p = Planner::new(&model(drag), s)
                .unwrap()
                .with_coarse_stride(stride);
            assert_eq!(p.dim(), 7);
            let mut inside = 0;
            for i in 0..40 {
                let t0 = 3.0 + 0.77 * i as f64;
                let z = 0.05 * (i as f64).sin();
                let x0 = [0.6 * (0.4 * i as f64).cos(), 0.0, z, -z, 0.5 * z, 0.0, z];
                p.fill_forecast(t0, &force);
                let n = p.horizon_steps(t0);
                p.fill_base_policy(n);
                let fixed = p.search(Fixed::<7>, &x0, n);
                let any = p.search(Runtime(7), &x0, n);
                assert_eq!(fixed.to_bits(), any.to_bits(), "t0 {t0}: {fixed} vs {any}");
                if fixed > 0.0 && fixed < 7.5 {
                    inside += 1;
                }
            }
            // Releases inside the horizon, not only its ends: the comparison sees the values.
            assert!(inside >= 20, "drag {drag}, stride {stride}: {inside} of 40");
        }
    }
}

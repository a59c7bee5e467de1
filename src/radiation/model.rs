//! The radiation state-space model used in a simulation: every fitted pair stacked
//! block-diagonally [B.15–B.20], stored in real modal form so that a right-hand-side call is
//! O(states) and allocation-free.
//!
//! ```no_run
//! use wecstudy::hydro::HydroData;
//! use wecstudy::radiation::{FitOptions, RadiationModel, fit};
//! # fn main() -> wecstudy::Result<()> {
//! let hydro = HydroData::builtin()?;
//! let model = RadiationModel::from_fit(&fit(&hydro, &FitOptions::default())?);
//! let z = vec![0.0; model.n_states()];
//! let qdot = vec![0.0; hydro.n_dofs()];
//! let mut dz = vec![0.0; model.n_states()];
//! let mut mu = vec![0.0; hydro.n_dofs()];
//! model.derivatives(&z, &qdot, &mut dz);   // ż = Ã z + B̃ q̇  [2.40]
//! model.force(&z, &qdot, &mut mu);         // µrad = −C̃ z     [2.41] (D̃ = 0)
//! # Ok(()) }
//! ```

use super::fit::{RadiationFit, StateSpace};
use crate::{Error, Result};

/// A 1×1 or 2×2 modal block of one pair.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ModalBlock {
    /// First state.
    offset: usize,
    /// 1 or 2 states.
    two: bool,
    /// Real block: a = [p]; pair: [[α, β], [−β, α]] stored as (α, β).
    alpha: f64,
    beta: f64,
    b: [f64; 2],
    c: [f64; 2],
}

/// The consecutive blocks of one fitted pair: driven by q̇_input, feeding µ_output.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Group {
    /// Velocity index j.
    input: usize,
    /// Force index k.
    output: usize,
    /// Its blocks, `blocks[start..end]`.
    start: usize,
    end: usize,
    /// The first group feeding its output: µ_output starts from 0 there.
    first: bool,
}

/// All radiation states of a body: µrad,k = −Σⱼ yₖⱼ, yₖⱼ = K̂ₖⱼ ∗ q̇ⱼ [2.40–2.41, B.15–B.20].
#[derive(Debug, Clone, PartialEq)]
pub struct RadiationModel {
    blocks: Vec<ModalBlock>,
    groups: Vec<Group>,
    /// DOFs no group feeds (their µ is 0).
    unfed: Vec<usize>,
    n_states: usize,
    n_dofs: usize,
    max_rate: f64,
}

fn split_blocks(ss: &StateSpace, offset: &mut usize, out: &mut Vec<ModalBlock>) {
    let n = ss.n_states();
    let mut k = 0;
    while k < n {
        let two = k + 1 < n && (ss.a[(k, k + 1)] != 0.0 || ss.a[(k + 1, k)] != 0.0);
        if two {
            out.push(ModalBlock {
                offset: *offset,
                two: true,
                alpha: ss.a[(k, k)],
                beta: ss.a[(k, k + 1)],
                b: [ss.b[k], ss.b[k + 1]],
                c: [ss.c[k], ss.c[k + 1]],
            });
            *offset += 2;
            k += 2;
        } else {
            out.push(ModalBlock {
                offset: *offset,
                two: false,
                alpha: ss.a[(k, k)],
                beta: 0.0,
                b: [ss.b[k], 0.0],
                c: [ss.c[k], 0.0],
            });
            *offset += 1;
            k += 1;
        }
    }
}

impl ModalBlock {
    /// ż of this block into `dz` for the input `u`; returns its output C̃ z.
    #[inline(always)]
    fn step(&self, z: &[f64], u: f64, dz: &mut [f64]) -> f64 {
        let o = self.offset;
        if self.two {
            let (z0, z1) = (z[o], z[o + 1]);
            dz[o] = self.alpha * z0 + self.beta * z1 + self.b[0] * u;
            dz[o + 1] = -self.beta * z0 + self.alpha * z1 + self.b[1] * u;
            self.c[0] * z0 + self.c[1] * z1
        } else {
            let z0 = z[o];
            dz[o] = self.alpha * z0 + self.b[0] * u;
            self.c[0] * z0
        }
    }

    /// Its output C̃ z alone.
    #[inline(always)]
    fn output(&self, z: &[f64]) -> f64 {
        let o = self.offset;
        if self.two {
            self.c[0] * z[o] + self.c[1] * z[o + 1]
        } else {
            self.c[0] * z[o]
        }
    }
}

impl RadiationModel {
    /// Stacks every pair of `fit` (a coupling (i, j), i ≠ j, appears twice: driven by q̇ⱼ into
    /// µᵢ and by q̇ᵢ into µⱼ, since K_ij = K_ji).
    pub fn from_fit(fit: &RadiationFit) -> RadiationModel {
        let n_dofs = fit.dofs.len();
        let mut blocks = Vec::new();
        let mut groups: Vec<Group> = Vec::new();
        let mut offset = 0;
        let mut fed = vec![false; n_dofs];
        for p in &fit.pairs {
            let mut directions = vec![(p.j, p.i)];
            if p.i != p.j {
                directions.push((p.i, p.j));
            }
            for (input, output) in directions {
                let start = blocks.len();
                split_blocks(&p.ss, &mut offset, &mut blocks);
                let first = output >= n_dofs || !fed[output];
                if let Some(f) = fed.get_mut(output) {
                    *f = true;
                }
                groups.push(Group {
                    input,
                    output,
                    start,
                    end: blocks.len(),
                    first,
                });
            }
        }
        let max_rate = blocks
            .iter()
            .map(|b| b.alpha.hypot(b.beta))
            .fold(0.0, f64::max);
        RadiationModel {
            blocks,
            groups,
            unfed: (0..n_dofs).filter(|&k| !fed[k]).collect(),
            n_states: offset,
            n_dofs,
            max_rate,
        }
    }

    /// Total number of radiation states.
    pub fn n_states(&self) -> usize {
        self.n_states
    }

    /// Number of DOFs (length of q̇ and µ).
    pub fn n_dofs(&self) -> usize {
        self.n_dofs
    }

    /// Largest pole modulus, rad/s (the stiffest rate an integrator must follow).
    pub fn max_rate(&self) -> f64 {
        self.max_rate
    }

    /// ż = Ã z + B̃ q̇ [2.40]: writes `dz` (length [`RadiationModel::n_states`]). Allocation-free.
    #[inline]
    pub fn derivatives(&self, z: &[f64], qdot: &[f64], dz: &mut [f64]) {
        for g in &self.groups {
            let u = qdot[g.input];
            for b in &self.blocks[g.start..g.end] {
                b.step(z, u, dz);
            }
        }
    }

    /// µrad,k = −Σⱼ yₖⱼ = −C̃ z [2.41] (strictly proper: no q̇ feed-through). Overwrites `f`
    /// (length [`RadiationModel::n_dofs`]). Allocation-free.
    #[inline]
    pub fn force(&self, z: &[f64], _qdot: &[f64], f: &mut [f64]) {
        for g in &self.groups {
            let mut mu = if g.first { 0.0 } else { f[g.output] };
            for b in &self.blocks[g.start..g.end] {
                mu -= b.output(z);
            }
            f[g.output] = mu;
        }
        for &k in &self.unfed {
            f[k] = 0.0;
        }
    }

    /// Both at once, in one pass over the blocks: `dz` as [`RadiationModel::derivatives`] and
    /// `f` as [`RadiationModel::force`] write them (the same arithmetic), what a right-hand
    /// side needs. Allocation-free.
    #[inline(always)]
    pub fn eval(&self, z: &[f64], qdot: &[f64], dz: &mut [f64], f: &mut [f64]) {
        for g in &self.groups {
            let u = qdot[g.input];
            let mut mu = if g.first { 0.0 } else { f[g.output] };
            for b in &self.blocks[g.start..g.end] {
                mu -= b.step(z, u, dz);
            }
            f[g.output] = mu;
        }
        for &k in &self.unfed {
            f[k] = 0.0;
        }
    }

    /// The radiation force for a sampled velocity history (row-major: sample n, DOF j at
    /// `qdot[n * n_dofs + j]`, spacing `dt`, z(0) = 0), by RK4 with the velocity interpolated
    /// linearly between samples and sub-steps short against the fastest pole. Returns µ in the
    /// same layout. For checks and figures, not for the simulation loop.
    pub fn force_history(&self, dt: f64, qdot: &[f64]) -> Result<Vec<f64>> {
        let nd = self.n_dofs.max(1);
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(Error::invalid(
                "dt",
                format!("time step must be positive and finite, got {dt}"),
            ));
        }
        if !qdot.len().is_multiple_of(nd) {
            return Err(Error::invalid(
                "qdot",
                format!("length {} is not a multiple of {} DOFs", qdot.len(), nd),
            ));
        }
        let nt = qdot.len() / nd;
        let nsub = ((self.max_rate * dt / 0.25).ceil() as usize).max(1);
        let h = dt / nsub as f64;
        let ns = self.n_states;
        let mut z = vec![0.0; ns];
        let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (
            vec![0.0; ns],
            vec![0.0; ns],
            vec![0.0; ns],
            vec![0.0; ns],
            vec![0.0; ns],
        );
        let mut u = vec![0.0; nd];
        let mut out = vec![0.0; qdot.len()];
        let mut f = vec![0.0; nd];
        self.force(&z, &u, &mut f);
        out[..nd].copy_from_slice(&f);
        for n in 1..nt {
            let (u0, u1) = (&qdot[(n - 1) * nd..n * nd], &qdot[n * nd..(n + 1) * nd]);
            for s in 0..nsub {
                let at = |frac: f64, u: &mut [f64]| {
                    for j in 0..nd {
                        u[j] = u0[j] + frac * (u1[j] - u0[j]);
                    }
                };
                let f0 = s as f64 / nsub as f64;
                let fm = (s as f64 + 0.5) / nsub as f64;
                let f1 = (s as f64 + 1.0) / nsub as f64;
                at(f0, &mut u);
                self.derivatives(&z, &u, &mut k1);
                at(fm, &mut u);
                for i in 0..ns {
                    tmp[i] = z[i] + 0.5 * h * k1[i];
                }
                self.derivatives(&tmp, &u, &mut k2);
                for i in 0..ns {
                    tmp[i] = z[i] + 0.5 * h * k2[i];
                }
                self.derivatives(&tmp, &u, &mut k3);
                at(f1, &mut u);
                for i in 0..ns {
                    tmp[i] = z[i] + h * k3[i];
                }
                self.derivatives(&tmp, &u, &mut k4);
                for i in 0..ns {
                    z[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
            }
            self.force(&z, u1, &mut f);
            out[n * nd..(n + 1) * nd].copy_from_slice(&f);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{DMatrix, DVector};

    use super::*;
    use crate::hydro::{Dof, HydroData};
    use crate::radiation::{FitOptions, PairSelection, fit};

    /// A deterministic spread of values in (−1, 1).
    fn values(n: usize, seed: f64) -> Vec<f64> {
        (0..n).map(|k| (seed * (k as f64 + 1.0)).sin()).collect()
    }

    /// The stacked model as dense matrices Ã, B̃, C̃ straight from each pair's state space
    /// (the layout of [`RadiationModel::from_fit`]: pairs in order, a coupling twice).
    fn dense(fit: &RadiationFit) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let nd = fit.dofs.len();
        let mut parts = Vec::new();
        for p in &fit.pairs {
            parts.push((p.j, p.i, &p.ss));
            if p.i != p.j {
                parts.push((p.i, p.j, &p.ss));
            }
        }
        let ns: usize = parts.iter().map(|(_, _, ss)| ss.n_states()).sum();
        let (mut a, mut b, mut c) = (
            DMatrix::zeros(ns, ns),
            DMatrix::zeros(ns, nd),
            DMatrix::zeros(nd, ns),
        );
        let mut o = 0;
        for (input, output, ss) in parts {
            let m = ss.n_states();
            a.view_mut((o, o), (m, m)).copy_from(&ss.a);
            b.view_mut((o, input), (m, 1)).copy_from(&ss.b);
            c.view_mut((output, o), (1, m)).copy_from(&ss.c.transpose());
            o += m;
        }
        (a, b, c)
    }

    /// On the built-in buoy in surge, heave and pitch with its couplings (so that some DOF
    /// is fed by more than one pair), the modal blocks give ż = Ã z + B̃ q̇ and µ = −C̃ z of
    /// the fitted state spaces to round-off, and `eval` writes exactly what `derivatives`
    /// and `force` write.
    #[test]
    fn test_consistency_of_the_modal_blocks_with_the_fitted_state_spaces() {
        let dofs = [Dof::Surge, Dof::Heave, Dof::Pitch];
        let hydro = HydroData::builtin().unwrap().select_dofs(&dofs).unwrap();
        let opts = FitOptions {
            pairs: PairSelection::Couplings { threshold: 0.01 },
            ..FitOptions::default()
        };
        let rf = fit(&hydro, &opts).unwrap();
        assert!(
            rf.pairs.iter().any(|p| p.i != p.j),
            "the test needs a coupled pair"
        );
        let model = RadiationModel::from_fit(&rf);
        let (a, b, c) = dense(&rf);
        let (ns, nd) = (model.n_states(), model.n_dofs());
        assert_eq!((ns, nd), (a.nrows(), 3));
        for seed in [0.37, 1.91, 2.53] {
            let z = values(ns, seed);
            let v = values(nd, seed + 0.11);
            let (mut dz, mut mu) = (vec![f64::NAN; ns], vec![f64::NAN; nd]);
            model.eval(&z, &v, &mut dz, &mut mu);
            let (zv, vv) = (
                DVector::from_column_slice(&z),
                DVector::from_column_slice(&v),
            );
            let dz_ref = &a * &zv + &b * &vv;
            let mu_ref = -(&c * &zv);
            // Round-off of a sum relative to the sum of the magnitudes of its terms.
            let dz_scale = a.abs() * zv.abs() + b.abs() * vv.abs();
            let mu_scale = c.abs() * zv.abs();
            for k in 0..ns {
                assert!((dz[k] - dz_ref[k]).abs() <= 1e-14 * dz_scale[k], "ż[{k}]");
            }
            for k in 0..nd {
                assert!((mu[k] - mu_ref[k]).abs() <= 1e-14 * mu_scale[k], "µ[{k}]");
            }
            let (mut dz2, mut mu2) = (vec![f64::NAN; ns], vec![f64::NAN; nd]);
            model.derivatives(&z, &v, &mut dz2);
            model.force(&z, &v, &mut mu2);
            assert_eq!((dz, mu), (dz2, mu2));
        }
    }
}

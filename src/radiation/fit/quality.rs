//! What a fit is where it is used: the fitted radiation as a dataset ([`fitted_hydro`]), on
//! which the frequency-domain power of the optimal damper can be compared with the data's
//! (`simulation::fit_check`), and the band weighting ([`BandWeight`]) that makes the least
//! squares fit the impedance in that band rather than the R² of B and A − A∞ alone.
//!
//! ```no_run
//! use wecstudy::hydro::HydroData;
//! use wecstudy::radiation::{FitOptions, fit, fit::fitted_hydro};
//! # fn main() -> wecstudy::Result<()> {
//! let hydro = HydroData::builtin()?;
//! let rf = fit(&hydro, &FitOptions::default())?;
//! let seen = fitted_hydro(&hydro, &rf, &hydro.omega)?; // A and B as the state-space model has them
//! println!("B(ω₀): data {:.4e}, fit {:.4e}", hydro.damping[0][(0, 0)], seen.damping[0][(0, 0)]);
//! # Ok(()) }
//! ```
//!
//! # Why R² is not enough
//! R² measures the misfit against the spread of B(ω) over all frequencies. Near a lightly
//! damped resonance B is a tiny part of its peak (the NEMOH COER float: 0.1 %) while the
//! intrinsic impedance Z = B + i(ω(m + A) − C/ω) is almost B alone, so an error of B that
//! R² does not see (a part in 10⁴ of the spread) is a large error of Z, of the body's
//! velocity and of the absorbed power. The weight of [`BandWeight`] counts an error of K̂ at
//! frequency ω against |Z(ω)| instead: the row of B at ω is scaled by
//! max(1, κ · spread(B)/|Z(ω)|), that of A − A∞ by max(1, κ · ω · spread(A − A∞)/|Z(ω)|), so
//! that where |Z| is small against the data's spread the residual becomes the relative
//! error of the impedance.

use nalgebra::DMatrix;

use super::RadiationFit;
use crate::hydro::HydroData;
use crate::{Error, Result};

/// Extra weight on the rows of one pair's least squares inside a band (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct BandWeight {
    /// The pair weighted (positions in `hydro.dofs`), normally heave's diagonal.
    pub pair: (usize, usize),
    /// (ω, |Z(ω)|) in the band, ω ascending, rad/s and N·s/m: the scale an error of K̂ counts against.
    pub impedance: Vec<(f64, f64)>,
    /// κ: how strongly the band counts (1: a relative error of Z weighs as a unit of the
    /// data's spread).
    pub strength: f64,
}

impl BandWeight {
    /// |Z| at ω (linear between the given points), `None` outside the band.
    fn impedance_at(&self, w: f64) -> Option<f64> {
        let z = &self.impedance;
        let (first, last) = (z.first()?, z.last()?);
        if w < first.0 * (1.0 - 1e-12) || w > last.0 * (1.0 + 1e-12) {
            return None;
        }
        let k = z.partition_point(|p| p.0 < w);
        if k == 0 {
            return Some(first.1);
        }
        if k >= z.len() {
            return Some(last.1);
        }
        let (a, b) = (z[k - 1], z[k]);
        let t = if b.0 > a.0 {
            (w - a.0) / (b.0 - a.0)
        } else {
            0.0
        };
        Some(a.1 + t * (b.1 - a.1))
    }

    /// The row factors (rb, ra) of pair (i, j) at the data frequencies `omega`, for data whose
    /// B and A − A∞ have the spreads `spread_b`, `spread_a` (physical units): 1 outside the
    /// band or for another pair.
    pub(super) fn rows(
        &self,
        i: usize,
        j: usize,
        omega: &[f64],
        spread_b: f64,
        spread_a: f64,
    ) -> (Vec<f64>, Vec<f64>) {
        let ones = vec![1.0; omega.len()];
        if self.pair != (i, j) {
            return (ones.clone(), ones);
        }
        omega
            .iter()
            .map(|&w| match self.impedance_at(w) {
                Some(z) if z > 0.0 && z.is_finite() => (
                    (self.strength * spread_b / z).max(1.0),
                    (self.strength * w * spread_a / z).max(1.0),
                ),
                _ => (1.0, 1.0),
            })
            .unzip()
    }
}

/// The dataset the state-space model of `rf` amounts to at the frequencies `omega` (rad/s,
/// ascending, inside the data): Â = A∞ + Im K̂(iω)/ω and B̂ = Re K̂(iω) for the fitted pairs
/// (both triangles of a coupling), A∞ and B = 0 for pairs not fitted (the model has no
/// radiation memory there); the excitation interpolated from the data, the hydrostatics the
/// data's.
pub fn fitted_hydro(hydro: &HydroData, rf: &RadiationFit, omega: &[f64]) -> Result<HydroData> {
    if rf.dofs != hydro.dofs {
        return Err(Error::invalid(
            "dofs",
            format!(
                "the fit is of {:?}, the data hold {:?}",
                rf.dofs, hydro.dofs
            ),
        ));
    }
    if omega.is_empty() || omega.windows(2).any(|w| w[1] <= w[0]) {
        return Err(Error::invalid(
            "omega",
            "the frequencies of a fitted dataset must be ascending and not empty",
        ));
    }
    let n = hydro.n_dofs();
    let mut out = hydro.clone();
    out.omega = omega.to_vec();
    out.added_mass = Vec::with_capacity(omega.len());
    out.damping = Vec::with_capacity(omega.len());
    out.excitation = Vec::with_capacity(omega.len());
    for &w in omega {
        let mut a = hydro.added_mass_inf.clone();
        let mut b = DMatrix::zeros(n, n);
        for p in &rf.pairs {
            let t = p.transfer(w);
            for (r, c) in [(p.i, p.j), (p.j, p.i)] {
                a[(r, c)] = hydro.added_mass_inf[(r, c)] + t.im / w;
                b[(r, c)] = t.re;
            }
        }
        out.added_mass.push(a);
        out.damping.push(b);
        out.excitation.push(hydro.excitation_at(w)?);
    }
    Ok(out)
}

/// The data frequencies (rad/s) of `rf`'s pairs that the data cleaning replaced as
/// irregular-frequency spikes, ascending, without repeats.
pub fn spike_frequencies(rf: &RadiationFit) -> Vec<f64> {
    let mut w: Vec<f64> = rf
        .pairs
        .iter()
        .flat_map(|p| p.data.spikes.iter().map(|&k| p.data.omega[k]))
        .collect();
    w.sort_by(f64::total_cmp);
    w.dedup();
    w
}

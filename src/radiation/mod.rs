//! The radiation force µrad = −∫ K(t − s) q̇(s) ds (model.md section 3, thesis [2.37–2.41],
//! appendix B): the impulse response K(t), a stable and passive state-space fit by
//! vector fitting + a clarabel QP, the stacked model a simulation integrates, and direct
//! convolution as the ground truth.
//!
//! ```no_run
//! use wecstudy::hydro::HydroData;
//! use wecstudy::radiation::{FitOptions, RadiationModel, fit};
//! # fn main() -> wecstudy::Result<()> {
//! let hydro = HydroData::builtin()?;
//! let rf = fit(&hydro, &FitOptions::default())?;          // per pair: order, poles, R², margin
//! let model = RadiationModel::from_fit(&rf);               // ż = Ã z + B̃ q̇, µ = −C̃ z
//! println!("{} radiation states", model.n_states());
//! # Ok(()) }
//! ```
//!
//! - [`kernel`] — K(t), data cleaning and the high-frequency tail.
//! - the `fit` module — [`fit()`] and its certification.
//! - [`model`] — [`RadiationModel`], allocation-free right-hand side.
//! - [`convolution`] — [`Convolution`].
//! - [`heave_radiation_forces`] — the data of the thesis's figure 4.5.

pub mod convolution;
pub mod fit;
pub mod kernel;
pub mod model;

pub use convolution::Convolution;
pub use fit::{
    FitOptions, MIN_R2, PairFit, PairSelection, RadiationFit, StateSpace, fit, fit_pair, r_squared,
};
pub use kernel::{KernelOptions, PairData, Tail, impulse_response, pair_data};
pub use model::RadiationModel;

use crate::hydro::{Dof, HydroData};
use crate::{Error, Result};

/// The heave radiation force for one velocity history, three ways (the thesis's figure 4.5).
#[derive(Debug, Clone, PartialEq)]
pub struct HeaveRadiationForces {
    /// Sample times, s.
    pub t: Vec<f64>,
    /// Direct convolution with K(t) from the data (the ground truth), N.
    pub convolution: Vec<f64>,
    /// The 2-state state-space model (the thesis's choice), N.
    pub low_order: Vec<f64>,
    /// The automatically selected (high-order) state-space model, N.
    pub high_order: Vec<f64>,
    /// The 2-state fit.
    pub low_fit: PairFit,
    /// The high-order fit.
    pub high_fit: PairFit,
}

/// Heave radiation force for the heave velocity `velocity` sampled at spacing `dt` from rest
/// (e.g. a latched motion): by direct convolution, by a fit of `low_order` states (2 in the
/// thesis) and by the fit `opts` selects. Heave only (other DOFs' velocities taken as zero).
pub fn heave_radiation_forces(
    hydro: &HydroData,
    dt: f64,
    velocity: &[f64],
    low_order: usize,
    opts: &FitOptions,
) -> Result<HeaveRadiationForces> {
    if velocity.iter().any(|v| !v.is_finite()) {
        return Err(Error::invalid(
            "velocity",
            "the velocity history has non-finite values",
        ));
    }
    let heave = hydro.select_dofs(&[Dof::Heave])?;
    let high = fit(&heave, opts)?;
    let low = fit(
        &heave,
        &FitOptions {
            order: Some(low_order),
            ..opts.clone()
        },
    )?;
    let memory = high.pairs[0].t.last().copied().unwrap_or(60.0).max(dt) * 2.0;
    let mut conv = Convolution::new(&heave, dt, memory, &opts.kernel)?;
    let convolution = conv.force_history(velocity)?;
    let high_order = RadiationModel::from_fit(&high).force_history(dt, velocity)?;
    let low_order = RadiationModel::from_fit(&low).force_history(dt, velocity)?;
    let t = (0..velocity.len()).map(|n| n as f64 * dt).collect();
    let take = |f: RadiationFit| {
        f.pairs
            .into_iter()
            .next()
            .ok_or_else(|| Error::numerical("fit returned no pair"))
    };
    Ok(HeaveRadiationForces {
        t,
        convolution,
        low_order,
        high_order,
        low_fit: take(low)?,
        high_fit: take(high)?,
    })
}

//! Planned releases in a run: the linear heave model the planner of predictive latching and
//! of the bound predicts with ([`linear_heave`], from the device's body and its radiation
//! fit), and the one step at a latch that asks it when to release ([`plan_release`]).
//!
//! ```no_run
//! use wecstudy::control::Strategy;
//! use wecstudy::control::predictor::PredictorKind;
//! use wecstudy::simulation::{Model, config::{DeviceConfig, SimulationConfig}};
//! use wecstudy::waves::SeaState;
//! # fn main() -> wecstudy::Result<()> {
//! let model = Model::load(&DeviceConfig::default())?;
//! let sea = SeaState::Regular { height: 2.0, period: 8.0 };
//! let s = Strategy::LatchPredictive { predictor: PredictorKind::Perfect, horizon_s: None,
//!     order: None, window_s: None, damping_n_s_per_m: None };
//! let r = model.simulate(&sea, &s, &SimulationConfig::default())?;
//! println!("{:.1} kW", r.summary.mean_power_mech_w / 1e3);
//! # Ok(()) }
//! ```

use nalgebra::{DMatrix, DVector};

use super::buoy::{Buoy, Excitation};
use crate::body::Body;
use crate::control::predictive::{LinearHeave, Planner};
use crate::control::{Controller, Latch};
use crate::radiation::RadiationModel;
use crate::{Error, Result};

/// A planned hold shorter than this is no latch (the buoy stays free), s.
pub const MIN_HOLD_S: f64 = 1e-3;

/// The heave-only linear model of `body` with radiation `rad`, a spring `k_pto` and the
/// damper `damping` on heave: M + A∞,33, C33 + K, and the radiation states as driven by
/// q̇₃ alone (their heave output), column by column from the model itself; with the body's
/// heave drag when `drag` (the bound's model), without (predictive latching's linear model).
pub fn linear_heave(
    body: &Body,
    rad: &RadiationModel,
    k_pto: f64,
    damping: f64,
    drag: bool,
) -> Result<LinearHeave> {
    let h = body.heave;
    let n = body.n_dofs();
    let nr = rad.n_states();
    let mass = body.inertia[(h, h)];
    let stiffness = body.stiffness[(h, h)] + k_pto;
    if !(mass.is_finite() && mass > 0.0 && stiffness.is_finite()) {
        return Err(Error::invalid(
            "device",
            "heave inertia and stiffness must be finite",
        ));
    }
    let mut rad_a = DMatrix::zeros(nr, nr);
    let mut rad_b = DVector::zeros(nr);
    let mut rad_c = DVector::zeros(nr);
    let (mut v, mut z) = (vec![0.0; n], vec![0.0; nr]);
    let (mut dz, mut mu) = (vec![0.0; nr], vec![0.0; n]);
    // ż = Ã z + b̃ q̇₃: b̃ from a unit velocity, Ã's columns from unit states.
    v[h] = 1.0;
    rad.derivatives(&z, &v, &mut dz);
    rad_b.copy_from_slice(&dz);
    v[h] = 0.0;
    for j in 0..nr {
        z.fill(0.0);
        z[j] = 1.0;
        rad.derivatives(&z, &v, &mut dz);
        for i in 0..nr {
            rad_a[(i, j)] = dz[i];
        }
        rad.force(&z, &v, &mut mu);
        rad_c[j] = -mu[h];
    }
    Ok(LinearHeave {
        mass,
        stiffness,
        damping,
        rad_a,
        rad_b,
        rad_c,
        drag: if drag { body.drag[h] } else { 0.0 },
    })
}

/// At a latch the controller took at `t` with the buoy's state `y` (its first
/// [`Buoy::dim`] components): asks `planner` when to release and returns the latch with
/// its release time, or `None` when the best hold is shorter than [`MIN_HOLD_S`] (stay free).
/// The planner reads the heave excitation the linear model sees through `buoy`'s excitation
/// ([`Excitation::linear_heave_excitation`]).
pub fn plan_release(
    planner: &mut Planner,
    controller: &Controller,
    buoy: &Buoy,
    t: f64,
    y: &[f64],
    mut latch: Latch,
) -> Option<Latch> {
    if controller.planner_settings().is_none() {
        return Some(latch);
    }
    let n = buoy.n_dofs();
    let h = buoy.heave();
    let d = planner.dim();
    let mut x0 = vec![0.0; d];
    x0[0] = y[h];
    let nr = buoy.n_radiation_states();
    if nr + 2 == d {
        x0[2..].copy_from_slice(&y[2 * n..2 * n + nr]);
    }
    // The linear model's excitation: with nonlinear hydrostatics the record's heave τexc is
    // the diffraction force alone, and a plan on it misses the Froude–Krylov force.
    let exc: &dyn Excitation = buoy.excitation().as_ref();
    let force = |s: f64| exc.linear_heave_excitation(s, h);
    let hold = planner.plan(t, &x0, &force);
    (hold >= MIN_HOLD_S).then(|| {
        latch.until = Some(t + hold);
        latch
    })
}

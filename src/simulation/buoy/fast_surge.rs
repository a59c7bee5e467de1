//! The buoy's side of the fast evaluation in surge + heave (docs/nonlinear-hydrostatics.md,
//! "Surge on the fast path"): which DOF is surge, and η on the axis displaced to the body's
//! surge for the wetting switches (the right-hand side itself is in [`super::Buoy`]'s loads:
//! the record's per-component force, [`crate::waves::fk_surge`]).

use super::Buoy;
use crate::body::Body;
use crate::hydro::Dof;
use crate::waves::WaveExcitation;
use crate::{Error, Result};

/// Surge's position among `body`'s DOFs where the fast evaluation runs surge + heave, after
/// checking that the record `grid` carries the per-component force it needs (`calm`: no
/// wave, nothing to check).
pub(super) fn surge_position(
    body: &Body,
    grid: Option<&WaveExcitation>,
    calm: bool,
) -> Result<Option<usize>> {
    let surge = match (
        &body.nonlinear,
        body.dofs.iter().position(|d| *d == Dof::Surge),
    ) {
        (Some(_), Some(x)) => x,
        _ => return Ok(None),
    };
    match grid {
        Some(w) if w.plane_froude_krylov().is_none() => Err(Error::invalid(
            "device.hydrostatics",
            "the fast evaluation in surge + heave needs the record built with the hull's surge \
             table (Model::excitation)",
        )),
        None if !calm => Err(Error::invalid(
            "device.hydrostatics",
            "the fast evaluation in surge + heave needs the crate's record (Model::excitation)",
        )),
        _ => Ok(Some(surge)),
    }
}

impl Buoy {
    /// η at time `t` on the hull's axis at surge `x`, m (0 in calm water): the last
    /// right-hand side's where it was at the same (t, x).
    pub(super) fn displaced_elevation(&self, t: f64, x: f64) -> f64 {
        if t == self.last_eta.0 && x == self.last_x {
            return self.last_eta.1;
        }
        self.grid
            .as_ref()
            .and_then(|w| w.plane_froude_krylov())
            .map_or(0.0, |f| f.elevation(t, x))
    }

    /// dη/dt on the displaced axis along the surge velocity `x_dot`, m/s (0 in calm water).
    pub(super) fn displaced_elevation_rate(&self, t: f64, x: f64, x_dot: f64) -> f64 {
        self.grid
            .as_ref()
            .and_then(|w| w.plane_froude_krylov())
            .map_or(0.0, |f| f.elevation_rate(t, x, x_dot))
    }
}

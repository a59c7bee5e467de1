//! The fast evaluation's tables for the DOFs a run has: heave's G(ω, s)
//! ([`super::froude_krylov::HullTransfer`]) and, for a device that surges, the surge table
//! G₁(ω, s) on the same nodes ([`super::froude_krylov_surge::SurgeTransfer`]), as one
//! [`FroudeKrylovTransfer`] that a record is built with
//! (docs/nonlinear-hydrostatics.md, "Surge on the fast path").
//!
//! ```
//! use wecstudy::geometry::fast_transfer::FastTransfer;
//! use wecstudy::geometry::profile::HullProfile;
//! use wecstudy::waves::excitation::FroudeKrylovTransfer;
//! # fn main() -> wecstudy::Result<()> {
//! let hull = HullProfile::builtin();
//! let heave = FastTransfer::new(&hull, 3.0, 1025.0, 9.81, None, false)?;
//! let both = FastTransfer::new(&hull, 3.0, 1025.0, 9.81, None, true)?;
//! assert!(!heave.has_surge() && both.has_surge());
//! // The same heave table either way.
//! assert_eq!(heave.linear_heave(0.7), both.linear_heave(0.7));
//! assert!(both.linear_surge(0.7) > 0.0 && heave.linear_surge(0.7) == 0.0);
//! # Ok(()) }
//! ```

use super::froude_krylov::HullTransfer;
use super::froude_krylov_surge::SurgeTransfer;
use super::profile::HullProfile;
use crate::Result;
use crate::waves::excitation::FroudeKrylovTransfer;

/// Heave's table and, with surge, the surge table (module docs).
#[derive(Debug, Clone)]
pub struct FastTransfer {
    heave: HullTransfer,
    surge: Option<SurgeTransfer>,
}

impl FastTransfer {
    /// The tables of `profile` for 0 ≤ ω ≤ `omega_max` in water of `depth` (None: deep), with
    /// ρ and g; the surge table too when `surge`.
    pub fn new(
        profile: &HullProfile,
        omega_max: f64,
        rho: f64,
        g: f64,
        depth: Option<f64>,
        surge: bool,
    ) -> Result<FastTransfer> {
        let heave = HullTransfer::new(profile, omega_max, rho, g, depth)?;
        let surge = match surge {
            true => Some(SurgeTransfer::new(profile, omega_max, rho, g, depth)?),
            false => None,
        };
        Ok(FastTransfer { heave, surge })
    }

    /// Heave's table.
    pub fn heave(&self) -> &HullTransfer {
        &self.heave
    }

    /// The surge table, where built.
    pub fn surge(&self) -> Option<&SurgeTransfer> {
        self.surge.as_ref()
    }
}

impl FroudeKrylovTransfer for FastTransfer {
    fn heights(&self) -> &[f64] {
        self.heave.heights()
    }

    fn node_values(&self, omega: f64, out: &mut [f64]) {
        self.heave.node_values(omega, out)
    }

    fn linear_heave(&self, omega: f64) -> f64 {
        self.heave.linear_heave(omega)
    }

    fn has_surge(&self) -> bool {
        self.surge.is_some()
    }

    fn surge_node_values(&self, omega: f64, out: &mut [f64]) {
        if let Some(s) = &self.surge {
            s.node_values(omega, out)
        }
    }

    fn linear_surge(&self, omega: f64) -> f64 {
        self.surge
            .as_ref()
            .map_or(0.0, |s| s.linear_surge(omega).im)
    }
}

//! Which hydrostatics a device runs with (`device.hydrostatics`) and the hull's shape they
//! need (`[device.hull]`), checked against the BEM data at load.
//!
//! ```
//! use wecstudy::simulation::config::DeviceConfig;
//! use wecstudy::simulation::hull::Hydrostatics;
//! let dev: DeviceConfig = toml::from_str(r#"
//!     hydrostatics = "nonlinear"
//!     [hull]
//!     profile = [[-6.0, 0.0], [-6.0, 4.0], [3.0, 4.0], [3.0, 0.0]]
//! "#).unwrap();
//! assert_eq!(dev.hydrostatics, Hydrostatics::Nonlinear);
//! let hull = dev.hull.profile().unwrap();
//! assert_eq!((hull.z_bottom(), hull.z_top()), (-6.0, 3.0));
//! ```

use serde::{Deserialize, Serialize};

use crate::body::Body;
use crate::body::hydrostatics::NonlinearHydrostatics;
use crate::geometry::profile::HullProfile;
use crate::hydro::{Dof, HydroData};
use crate::{Error, Result};

/// The largest relative mismatch between the hull's displaced volume or waterplane
/// stiffness and the BEM data's before the hull is refused: 1 %.
pub const GEOMETRY_TOLERANCE: f64 = 0.01;

/// Heave's hydrostatic and Froude–Krylov forces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Hydrostatics {
    /// −C₃₃ q₃ [2.45] and the BEM excitation [3.5]: valid while the waterline stays on the hull.
    #[default]
    Linear,
    /// The pressure of the still water and of the incident wave integrated over the hull
    /// below the incident free surface at its instantaneous position (body::hydrostatics),
    /// with the diffraction force linear; fully submerged or out of the water are states of
    /// the model, not its limits.
    Nonlinear,
}

impl Hydrostatics {
    /// "linear" or "nonlinear", as the study file spells it.
    pub fn name(self) -> &'static str {
        match self {
            Hydrostatics::Linear => "linear",
            Hydrostatics::Nonlinear => "nonlinear",
        }
    }
}

/// The hull's shape: the built-in hull unless a profile is given.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HullConfig {
    /// The generator of an axisymmetric hull as (z, r) points in metres from the keel on the
    /// axis to the top on the axis, z up from the still waterline at equilibrium, joined by
    /// straight lines (unset: the built-in hull, a hemisphere r = 4 m under a cylinder to 3 m
    /// above the waterline).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile: Option<Vec<[f64; 2]>>,
}

impl HullConfig {
    /// The hull as a profile.
    pub fn profile(&self) -> Result<HullProfile> {
        match &self.profile {
            None => Ok(HullProfile::builtin()),
            Some(points) => {
                let p: Vec<(f64, f64)> = points.iter().map(|p| (p[0], p[1])).collect();
                HullProfile::from_points(&p)
            }
        }
    }

    /// `body` with heave's nonlinear hydrostatics on this hull, after checking the hull
    /// against `hydro`: its displaced volume (where the data give one) and its waterplane
    /// stiffness ρ g A(0) against C₃₃ within [`GEOMETRY_TOLERANCE`].
    pub fn attach(&self, hydro: &HydroData, body: Body) -> Result<Body> {
        let profile = self.profile()?;
        check_against_data(&profile, hydro)?;
        body.with_nonlinear_hydrostatics(NonlinearHydrostatics::new(profile, hydro.rho, hydro.g))
    }
}

/// The hull's V₀ and ρ g A_wp against the data's volume and C₃₃ (module docs).
pub fn check_against_data(profile: &HullProfile, hydro: &HydroData) -> Result<()> {
    let h = hydro.require_dof(Dof::Heave)?;
    let v_hull = profile.volume_below(0.0);
    let c_hull = hydro.rho * hydro.g * profile.area(0.0);
    let c_data = hydro.hydrostatic[(h, h)];
    let mut pairs = vec![("waterplane stiffness C33", c_data, c_hull, "N/m")];
    if let Some(v) = hydro.displaced_volume {
        pairs.push(("displaced volume", v, v_hull, "m³"));
    }
    for (what, data, hull, unit) in pairs {
        let rel = (hull - data).abs() / data.abs().max(f64::MIN_POSITIVE);
        if rel.is_nan() || rel > GEOMETRY_TOLERANCE {
            return Err(Error::invalid(
                "device.hull",
                format!(
                    "{what} {hull:.6e} {unit} of the hull against {data:.6e} {unit} in {} ({:.2} % apart, \
                     more than {} %): the hull is not the body the data describe",
                    hydro.source,
                    100.0 * rel,
                    100.0 * GEOMETRY_TOLERANCE
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_builtin_hull_matches_the_builtin_data_and_another_is_refused_naming_both_numbers() {
        let hydro = HydroData::builtin().unwrap();
        check_against_data(&HullProfile::builtin(), &hydro).unwrap();
        let wide = HullConfig {
            profile: Some(vec![[-6.0, 0.0], [-6.0, 4.2], [3.0, 4.2], [3.0, 0.0]]),
        };
        let e = check_against_data(&wide.profile().unwrap(), &hydro)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("device.hull") && e.contains("C33") && e.contains("builtin"),
            "{e}"
        );
    }
}

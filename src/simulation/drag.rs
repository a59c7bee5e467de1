//! Quadratic drag settings (`[device.drag]`, [2.46]): C_D and the reference area per DOF, with
//! the areas the built-in hull or the data's waterplane give when none is set.
//!
//! ```
//! use wecstudy::hydro::{builtin, Dof};
//! use wecstudy::simulation::config::DragConfig;
//! let hydro = builtin::load("corpower").unwrap();
//! let (s, from) = DragConfig::default().area(Dof::Heave, &hydro).unwrap();
//! assert!((s - std::f64::consts::PI * 16.0).abs() < 1e-9, "{from}");
//! ```

use serde::{Deserialize, Serialize};

use super::config::{BUILTIN_HULL_RADIUS_M, non_negative};
use crate::hydro::{Dof, HydroData};
use crate::{Error, Result};

/// Values per DOF of the buoy's plane of motion; a missing entry means "not set".
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PerDof {
    /// Surge value.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub surge: Option<f64>,
    /// Heave value.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heave: Option<f64>,
    /// Pitch value.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pitch: Option<f64>,
}

impl PerDof {
    /// The value for `dof` (`None` when unset or out of plane).
    pub fn get(&self, dof: Dof) -> Option<f64> {
        match dof {
            Dof::Surge => self.surge,
            Dof::Heave => self.heave,
            Dof::Pitch => self.pitch,
            _ => None,
        }
    }
}

/// Quadratic drag τ_k = −½ ρ C_D,k S_k |q̇ₖ| q̇ₖ [2.46], translations only.
///
/// Defaults: C_D = 0.2 in surge and heave (the thesis's value), none in pitch (a
/// rotational drag needs a lever arm the thesis does not give). S, when not given, comes
/// from the body the data describe ([`DragConfig::area`]): for the built-in hull its areas,
/// heave the waterplane π r² (50.3 m²) and surge the submerged projection, a half-disc π r²/2
/// under 2 r × 2 m of submerged cylinder (41.1 m²), r = [`BUILTIN_HULL_RADIUS_M`]; for a
/// user's data the heave area is the
/// waterplane area C33/(ρg) of the data and the surge area half of it, as for a hemisphere
/// (BEM coefficients do not tell the projected area: give it for another hull; the
/// summaries print which was used).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DragConfig {
    /// Drag coefficient C_D per DOF (dimensionless).
    pub cd: PerDof,
    /// Reference area S per DOF, m².
    pub area_m2: PerDof,
}

impl Default for DragConfig {
    fn default() -> Self {
        DragConfig {
            cd: PerDof {
                surge: Some(0.2),
                heave: Some(0.2),
                pitch: None,
            },
            area_m2: PerDof::default(),
        }
    }
}

impl DragConfig {
    /// The reference area S of `dof` on the body of `hydro`, m², and where it comes from:
    /// `device.drag.area_m2`, else the defaults of the type docs. An error when C_D > 0 and
    /// the data have no C33 > 0 to take a waterplane area from.
    pub fn area(&self, dof: Dof, hydro: &HydroData) -> Result<(f64, &'static str)> {
        if let Some(s) = self.area_m2.get(dof) {
            return Ok((s, "given"));
        }
        let cd = self.cd.get(dof).unwrap_or(0.0);
        let builtin = hydro.source.starts_with("builtin");
        let wp = std::f64::consts::PI * BUILTIN_HULL_RADIUS_M * BUILTIN_HULL_RADIUS_M;
        match dof {
            Dof::Heave if builtin => Ok((wp, "the built-in hull's waterplane")),
            Dof::Surge if builtin => Ok((
                0.5 * wp + 2.0 * BUILTIN_HULL_RADIUS_M * crate::hydro::builtin::SUBMERGED_CYLINDER,
                "the built-in hull's submerged projection (half-disc and cylinder)",
            )),
            Dof::Heave | Dof::Surge => {
                let c33 = hydro
                    .dof_index(Dof::Heave)
                    .map_or(f64::NAN, |k| hydro.hydrostatic[(k, k)]);
                let wp = c33 / (hydro.rho * hydro.g);
                if !(wp.is_finite() && wp > 0.0) {
                    return if cd == 0.0 {
                        Ok((0.0, "no drag"))
                    } else {
                        Err(Error::invalid(
                            format!("device.drag.area_m2.{}", dof.name()),
                            format!(
                                "C33 = {c33} N/m in {} gives no waterplane area: give the {dof} drag area",
                                hydro.source
                            ),
                        ))
                    };
                }
                Ok(if dof == Dof::Heave {
                    (wp, "waterplane area C33/(ρg) of the data")
                } else {
                    (
                        0.5 * wp,
                        "half the waterplane area, a hemisphere's submerged section: give area_m2.surge for another hull",
                    )
                })
            }
            _ => Ok((0.0, "no drag")),
        }
    }

    /// The product C_D S for `dof` on the body of `hydro`, m² (0 without C_D); see [`DragConfig::area`].
    pub fn cd_area(&self, dof: Dof, hydro: &HydroData) -> Result<f64> {
        match self.cd.get(dof) {
            Some(c) if c != 0.0 => Ok(c * self.area(dof, hydro)?.0),
            _ => Ok(0.0),
        }
    }

    /// One line saying which C_D and S each DOF of `hydro` gets, and where S came from.
    pub fn describe(&self, hydro: &HydroData) -> Result<String> {
        let mut parts = Vec::new();
        for &d in &hydro.dofs {
            let cd = self.cd.get(d).unwrap_or(0.0);
            if cd == 0.0 {
                parts.push(format!("{d} none"));
                continue;
            }
            let (s, from) = self.area(d, hydro)?;
            parts.push(format!("{d} C_D {cd} × S {s:.3} m² ({from})"));
        }
        Ok(parts.join(", "))
    }

    /// Checks non-negative values, and that pitch drag is not asked for.
    pub fn validate(&self, dofs: &[Dof]) -> Result<()> {
        for (name, v) in [
            ("surge", self.cd.surge),
            ("heave", self.cd.heave),
            ("pitch", self.cd.pitch),
        ] {
            if let Some(v) = v {
                non_negative(&format!("device.drag.cd.{name}"), v)?;
            }
        }
        for (name, v) in [
            ("surge", self.area_m2.surge),
            ("heave", self.area_m2.heave),
            ("pitch", self.area_m2.pitch),
        ] {
            if let Some(v) = v {
                non_negative(&format!("device.drag.area_m2.{name}"), v)?;
            }
        }
        if dofs.contains(&Dof::Pitch) && self.cd.pitch.is_some_and(|c| c > 0.0) {
            return Err(Error::invalid(
                "device.drag.cd.pitch",
                "pitch drag is not modelled: leave it unset",
            ));
        }
        Ok(())
    }
}

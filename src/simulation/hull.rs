//! Which hydrostatics a device runs with (`device.hydrostatics`), the hull's shape they need
//! (`[device.hull]`: the built-in hull, a profile or a mesh file) and which of the two
//! evaluations runs them (`device.hull.evaluation`), checked against the BEM data at load.
//!
//! ```
//! use wecstudy::simulation::config::DeviceConfig;
//! use wecstudy::simulation::hull::{Evaluation, Hydrostatics};
//! let dev: DeviceConfig = toml::from_str(r#"
//!     hydrostatics = "nonlinear"
//!     [hull]
//!     profile = [[-6.0, 0.0], [-6.0, 4.0], [3.0, 4.0], [3.0, 0.0]]
//! "#).unwrap();
//! assert_eq!(dev.hydrostatics, Hydrostatics::Nonlinear);
//! assert_eq!(dev.hull.evaluation().unwrap(), Evaluation::Fast); // a profile's default
//! let hull = dev.hull.profile().unwrap();
//! assert_eq!((hull.z_bottom(), hull.z_top()), (-6.0, 3.0));
//! // A mesh file runs the panel evaluation; asking it for the fast one is refused.
//! let mesh: DeviceConfig = toml::from_str(r#"
//!     hydrostatics = "nonlinear"
//!     hull = { mesh = "hull.stl", evaluation = "fast" }
//! "#).unwrap();
//! assert!(mesh.hull.evaluation().unwrap_err().to_string().contains("device.hull.evaluation"));
//! ```

use serde::{Deserialize, Serialize};

use crate::body::Body;
use crate::body::hydrostatics::NonlinearHydrostatics;
use crate::body::panel_hydrostatics::PanelHydrostatics;
use crate::geometry::mesh::Mesh;
use crate::geometry::profile::HullProfile;
use crate::hydro::{Dof, HydroData};
use crate::{Error, Result};

/// The largest relative mismatch between the hull's displaced volume or waterplane
/// stiffness and the BEM data's before the hull is refused: 1 %.
pub const GEOMETRY_TOLERANCE: f64 = 0.01;

/// Sectors around the axis of the panel mesh made from a profile, unless
/// `device.hull.sectors` says otherwise (docs/nonlinear-hydrostatics.md: measured on the
/// built-in hull, fast and panel agree to 0.092 % / 0.031 % of the force range at 48 / 96
/// sectors in the design wave, 0.37 % / 0.33 % in H 6 m; 64 lies between).
pub const DEFAULT_SECTORS: usize = 64;

/// Heave's hydrostatic and Froude–Krylov forces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Hydrostatics {
    /// −C₃₃ q₃ [2.45] and the BEM excitation [3.5]: valid while the waterline stays on the hull.
    #[default]
    Linear,
    /// The pressure of the still water and of the incident wave integrated over the hull
    /// below the incident free surface at its instantaneous position (body::hydrostatics,
    /// body::panel_hydrostatics), with the diffraction force linear; fully submerged or out
    /// of the water are states of the model, not its limits.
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

/// How nonlinear hydrostatics are evaluated (docs/nonlinear-hydrostatics.md, "Two evaluations").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Evaluation {
    /// Per wave component, tabulated integrals over an axisymmetric profile
    /// ([`crate::geometry::froude_krylov`]): what studies use.
    Fast,
    /// The pressure at every panel of a mesh, clipped at the incident surface
    /// ([`crate::body::panel_hydrostatics`]): the reference.
    Panel,
}

impl Evaluation {
    /// "fast" or "panel", as the study file spells it.
    pub fn name(self) -> &'static str {
        match self {
            Evaluation::Fast => "fast",
            Evaluation::Panel => "panel",
        }
    }
}

/// The hull's shape: the built-in hull unless a profile or a mesh is given.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HullConfig {
    /// The generator of an axisymmetric hull as (z, r) points in metres from the keel on the
    /// axis to the top on the axis, z up from the still waterline at equilibrium, joined by
    /// straight lines (unset: the built-in hull, a hemisphere r = 4 m under a cylinder to 3 m
    /// above the waterline).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile: Option<Vec<[f64; 2]>>,
    /// A closed triangulated or quadrilateral mesh of the whole hull in the body frame (z up
    /// from the still waterline at equilibrium, x along the waves), m: STL (ASCII or binary),
    /// WAMIT `.gdf` or NEMOH `.dat` ([`crate::geometry::mesh_io`]); a relative path is
    /// relative to the study file's folder. Runs the panel evaluation.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mesh: Option<String>,
    /// `"fast"` (a profile's default) or `"panel"` (a mesh's, and its only one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub evaluation: Option<Evaluation>,
    /// Sectors around the axis of the panel mesh of a profile (default [`DEFAULT_SECTORS`]);
    /// the panels along the generator are as long as they are wide.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sectors: Option<usize>,
}

impl HullConfig {
    /// The evaluation that runs (field docs), after checking the fields go together.
    pub fn evaluation(&self) -> Result<Evaluation> {
        if self.mesh.is_some() && self.profile.is_some() {
            return Err(Error::invalid(
                "device.hull",
                "give the hull as a profile or as a mesh file, not both",
            ));
        }
        let e = match (self.evaluation, &self.mesh) {
            (Some(Evaluation::Fast), Some(m)) => {
                return Err(Error::invalid(
                    "device.hull.evaluation",
                    format!(
                        "the fast evaluation needs an axisymmetric profile (device.hull.profile); \
                         the mesh {m} runs the panel evaluation: set evaluation = \"panel\" or leave it out"
                    ),
                ));
            }
            (Some(e), _) => e,
            (None, Some(_)) => Evaluation::Panel,
            (None, None) => Evaluation::Fast,
        };
        match self.sectors {
            Some(_) if self.mesh.is_some() || e == Evaluation::Fast => Err(Error::invalid(
                "device.hull.sectors",
                "sets the panel mesh made from a profile: it needs evaluation = \"panel\" and no mesh file",
            )),
            Some(n) if !(3..=4096).contains(&n) => Err(Error::invalid(
                "device.hull.sectors",
                format!("{n} sectors: give 3 to 4096"),
            )),
            _ => Ok(e),
        }
    }

    /// The hull as a profile (an error for a mesh hull).
    pub fn profile(&self) -> Result<HullProfile> {
        if let Some(m) = &self.mesh {
            return Err(Error::invalid(
                "device.hull.mesh",
                format!("{m} is a mesh, not an axisymmetric profile"),
            ));
        }
        match &self.profile {
            None => Ok(HullProfile::builtin()),
            Some(points) => {
                let p: Vec<(f64, f64)> = points.iter().map(|p| (p[0], p[1])).collect();
                HullProfile::from_points(&p)
            }
        }
    }

    /// The hull as a panel mesh in the body frame: the mesh file, or the profile revolved
    /// ([`HullProfile::mesh`] with [`HullConfig::sectors`]), and the name the checks give it.
    pub fn mesh(&self) -> Result<(Mesh, String)> {
        match &self.mesh {
            Some(path) => Ok((crate::geometry::mesh_io::read(path)?, path.clone())),
            None => {
                let n = self.sectors.unwrap_or(DEFAULT_SECTORS);
                let name = match self.profile {
                    Some(_) => format!("the profile's {n}-sector mesh"),
                    None => format!("the built-in hull's {n}-sector mesh"),
                };
                Ok((self.profile()?.mesh(n)?, name))
            }
        }
    }

    /// `body` with nonlinear hydrostatics on this hull, after checking the hull against
    /// `hydro`: its displaced volume (where the data give one) and its waterplane stiffness
    /// ρ g A(0) against C₃₃ within [`GEOMETRY_TOLERANCE`]. `reference_depth` is the data's
    /// reference point's depth below the waterline, m (the panel evaluation's moments).
    pub fn attach(&self, hydro: &HydroData, body: Body, reference_depth: f64) -> Result<Body> {
        match self.evaluation()? {
            Evaluation::Fast => {
                let profile = self.profile()?;
                let v = profile.volume_below(0.0);
                check_against_data(v, profile.area(0.0), "the hull", hydro)?;
                body.with_nonlinear_hydrostatics(NonlinearHydrostatics::new(
                    profile, hydro.rho, hydro.g,
                ))
            }
            Evaluation::Panel => {
                let (mesh, name) = self.mesh()?;
                let h = mesh.hydrostatics();
                check_against_data(h.volume, h.waterplane_area, &name, hydro)?;
                let ph = PanelHydrostatics::new(mesh, -reference_depth, hydro.rho, hydro.g)?;
                body.with_panel_hydrostatics(ph)
            }
        }
    }
}

/// Where `device.hull.mesh = path` of the study file `study_file` points: a relative path is
/// relative to the study file's folder, as `device.hydro`'s is. Checks that it is a regular
/// file; the error says what is wrong with it.
pub fn resolve_mesh_path(path: &str, study_file: &str) -> std::result::Result<String, String> {
    let base = std::path::Path::new(study_file)
        .parent()
        .unwrap_or(std::path::Path::new(""));
    let p = std::path::Path::new(path.trim());
    let p = if p.is_relative() {
        base.join(p)
    } else {
        p.to_path_buf()
    };
    match std::fs::metadata(&p) {
        Ok(m) if m.is_file() => Ok(p.display().to_string()),
        Ok(_) => Err(format!(
            "{} is not a regular file: give the mesh file itself (.stl, .gdf or a NEMOH .dat)",
            p.display()
        )),
        Err(e) => Err(format!("cannot read the mesh {}: {e}", p.display())),
    }
}

/// A hull's displaced volume `volume` and waterplane area `area` (as ρ g A) against the
/// data's volume and C₃₃; `what` names the hull (a mesh: its file) in the error.
pub fn check_against_data(volume: f64, area: f64, what: &str, hydro: &HydroData) -> Result<()> {
    let h = hydro.require_dof(Dof::Heave)?;
    let c_hull = hydro.rho * hydro.g * area;
    let c_data = hydro.hydrostatic[(h, h)];
    let mut pairs = vec![("waterplane stiffness C33", c_data, c_hull, "N/m")];
    if let Some(v) = hydro.displaced_volume {
        pairs.push(("displaced volume", v, volume, "m³"));
    }
    for (quantity, data, hull, unit) in pairs {
        let rel = (hull - data).abs() / data.abs().max(f64::MIN_POSITIVE);
        if rel.is_nan() || rel > GEOMETRY_TOLERANCE {
            return Err(Error::invalid(
                "device.hull",
                format!(
                    "{quantity} {hull:.6e} {unit} of {what} against {data:.6e} {unit} in {} ({:.2} % apart, \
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
        let p = HullProfile::builtin();
        check_against_data(p.volume_below(0.0), p.area(0.0), "the hull", &hydro).unwrap();
        let wide = HullConfig {
            profile: Some(vec![[-6.0, 0.0], [-6.0, 4.2], [3.0, 4.2], [3.0, 0.0]]),
            ..Default::default()
        };
        let w = wide.profile().unwrap();
        let e = check_against_data(w.volume_below(0.0), w.area(0.0), "the hull", &hydro)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("device.hull") && e.contains("C33") && e.contains("builtin"),
            "{e}"
        );
    }

    #[test]
    fn a_mesh_runs_the_panel_evaluation_and_a_profile_either() {
        let mesh = HullConfig {
            mesh: Some("a.stl".into()),
            ..Default::default()
        };
        assert_eq!(mesh.evaluation().unwrap(), Evaluation::Panel);
        let both = HullConfig {
            profile: Some(vec![[-1.0, 0.0], [-1.0, 1.0], [1.0, 1.0], [1.0, 0.0]]),
            ..mesh.clone()
        };
        assert!(both.evaluation().is_err());
        let sectors = HullConfig {
            sectors: Some(32),
            ..mesh
        };
        assert!(
            sectors
                .evaluation()
                .unwrap_err()
                .to_string()
                .contains("sectors")
        );
        let panel = HullConfig {
            evaluation: Some(Evaluation::Panel),
            sectors: Some(32),
            ..Default::default()
        };
        assert_eq!(panel.evaluation().unwrap(), Evaluation::Panel);
        assert_eq!(
            HullConfig::default().evaluation().unwrap(),
            Evaluation::Fast
        );
    }
}

//! The hull's geometry: its axisymmetric profile with closed-form volumes and the fast
//! Froude–Krylov transfer that studies use, panel meshes in the body frame with their readers,
//! and the reference integration of the pressure over the instantaneous wetted surface
//! (nonlinear hydrostatics and Froude–Krylov forces, docs/nonlinear-hydrostatics.md).
//!
//! ```
//! use wecstudy::geometry::mesh::Mesh;
//! use wecstudy::geometry::panel::{PanelIntegrator, Pose, StillWater};
//! use wecstudy::geometry::profile::HullProfile;
//! # fn main() -> wecstudy::Result<()> {
//! let hull = Mesh::revolve(&[(0.0, -3.0), (2.0, -3.0), (2.0, 1.0), (0.0, 1.0)], 128)?;
//! let mut p = PanelIntegrator::new(hull, 0.0);
//! let water = StillWater { rho: 1025.0, g: 9.81 };
//! let loads = p.loads(&Pose { surge: 0.0, heave: -0.5, pitch: 0.0 }, &water, 0.0);
//! assert!(loads.force[2] > 0.0); // buoyancy of 3.5 m of draft
//! let builtin = HullProfile::builtin();
//! assert!(builtin.volume_below(0.0) > 234.0 && builtin.volume_below(0.0) < 235.0);
//! # Ok(()) }
//! ```
//!
//! - [`profile`]: an axisymmetric generator r(z), its volumes in closed form.
//! - [`froude_krylov`]: the incident pressure integrated over a profile per frequency and
//!   surface height (the fast path).
//! - [`froude_krylov_surge`]: the same for the horizontal force on an upright hull (J₁
//!   integrals over the profile: the surge table of the fast path).
//! - [`fast_transfer`]: the two tables a run of the fast path needs (heave's, and surge's for
//!   a device that surges), as one transfer a record is built with.
//! - [`mesh`]: the [`mesh::Mesh`] of panels, surfaces of revolution, the hydrostatics below z = 0.
//! - [`mesh_io`]: WAMIT GDF, NEMOH and STL meshes read into a [`mesh::Mesh`].
//! - [`volume_table`]: V(s) and A(s) of a profile as a cubic per piece (the right-hand
//!   side's lookups).
//! - [`panel`]: the reference integration of −∫ p n dS over the part below the incident
//!   free surface, and the linear Froude–Krylov force on the mean wetted surface.

pub mod froude_krylov;
pub mod froude_krylov_surge;
pub mod fast_transfer;
pub mod mesh;
pub mod mesh_io;
pub mod panel;
pub mod profile;
pub mod volume_table;

//! Nonlinear hydrostatics and Froude–Krylov force of any hull by the panel integration (the
//! reference evaluation, `device.hull.evaluation = "panel"`, docs/nonlinear-hydrostatics.md):
//! the pressure −ρ g z + p_incident integrated over the part of a panel mesh below the local
//! incident surface at the body's instantaneous position ([`crate::geometry::panel`]), split
//! as the fast evaluation ([`super::hydrostatics`]) splits it.
//!
//! ```
//! use wecstudy::body::panel_hydrostatics::PanelHydrostatics;
//! use wecstudy::geometry::profile::HullProfile;
//! use wecstudy::waves::field::IncidentWave;
//! use wecstudy::waves::{Ramp, WaveComponents};
//! # fn main() -> wecstudy::Result<()> {
//! let mesh = HullProfile::builtin().mesh(64)?;            // the built-in hull, 64 sectors
//! let mut ph = PanelHydrostatics::new(mesh, -2.5, 1025.0, 9.81)?;
//! // At rest the still-water force vanishes; lifted 7 m the whole buoyancy is lost.
//! assert_eq!(ph.still_water_force(0.0), 0.0);
//! let b0 = 1025.0 * 9.81 * ph.equilibrium_volume();
//! assert!((ph.still_water_force(7.0) + b0).abs() < 1e-9 * b0);
//! // In a wave: the still-water part and what the wave adds to it (state in, force out).
//! let c = WaveComponents { omega: vec![0.785], amplitude: vec![1.13], phase: vec![0.0] };
//! let sea = IncidentWave::new(&c, 0.0, None, 1025.0, 9.81, Ramp::default())?;
//! let (still, wave) = ph.heave_forces(0.0, 0.2, &sea);      // t = 0 s, q₃ = 0.2 m, a crest
//! assert!(still < 0.0 && wave > 0.0);
//! # Ok(()) }
//! ```
//!
//! # Split of the force (heave)
//! With V(s) and W(s) = ∫V the volume of the mesh below body height s and its integral,
//! F = −∫_{S_wet(t, q)} p n_z dS − ρ g V₀ is written as
//! - F_still(q₃) = ρ g [V(−q₃) − V₀], potential U(q₃) = ρ g [W(−q₃) − W(0) + V₀ q₃]
//!   (the fast path's, [`super::hydrostatics`]), booked by a run as stored energy;
//! - F_wave(t, q₃) = −∫_{S_wet} p n_z dS − ρ g V(−q₃), 0 in still water, booked with the
//!   waves' work.
//!
//! V and W are the polyhedron's own (divergence theorem, the fields (0, 0, z − s) and
//! (0, 0, −½ (z − s)²), which vanish on the cut z = s): V(s) = ∫_{z<s} (z − s) n_z dS,
//! W(s) = −½ ∫_{z<s} (z − s)² n_z dS, integrated exactly by [`TRIANGLE_RULE`] (degree 4),
//! so F_still = −dU/dq₃ to round-off and the energy balance closes. V₀ is the mesh's own
//! displaced volume (the weight and the pretension balance it, as in the linear model).
//! The panel integral of −ρ g z over the same triangles is ρ g V exactly, so F_wave is 0 in
//! still water to round-off.
//!
//! # Surge and pitch
//! A body that also surges or pitches takes [`PanelHydrostatics::plane_loads`] at its pose
//! (surge x, heave z, pitch θ about the reference point, the data's centre of gravity): the
//! still water's (F_x, F_z − ρ g V₀, M_y), the potential's −∇U with
//! U = −ρ g ∫_{V_sub} z dV + ρ g V₀ z ([`PanelHydrostatics::pose_potential`], exact for the
//! polyhedron as V and W are), and what the wave adds at the same pose.
//!
//! Cost: one pass over the mesh for V (no transcendental function) and one for the pressure
//! (per quadrature point of each wet triangle, O(wave components)); allocation-free. At a
//! pose, a still-water pass in place of the V pass.

use crate::geometry::mesh::{Mesh, TRIANGLE_RULE, area_vector, barycentric};
use crate::geometry::panel::{
    PanelIntegrator, Pose, PressureField, StillWater, linear_froude_krylov,
};
use crate::hydro::HydroData;
use crate::hydro::dispersion::wave_number;
use crate::{Error, Result};

/// `hydro` with its excitation reduced to the diffraction force: at every data frequency
/// the BEM excitation [3.5] less the linear Froude–Krylov force on the mean wetted surface
/// of `mesh` ([`linear_froude_krylov`], moments about body (0, 0, `z_ref`)), at the data's
/// heading and depth, in each of its DOFs. What a run with the panel evaluation adds the
/// nonlinear Froude–Krylov force to, so that in small waves the two sum back to the BEM
/// excitation (docs/nonlinear-hydrostatics.md).
pub fn diffraction_data(hydro: &HydroData, mesh: &Mesh, z_ref: f64) -> Result<HydroData> {
    let mut out = hydro.clone();
    let depth = hydro.depth.filter(|d| d.is_finite());
    let heading = hydro.heading_deg.to_radians();
    for (w, x) in hydro.omega.iter().zip(out.excitation.iter_mut()) {
        let k = wave_number(*w, hydro.g, depth);
        let fk = linear_froude_krylov(
            mesh,
            k,
            heading,
            depth,
            hydro.rho,
            hydro.g,
            [0.0, 0.0, z_ref],
        )?;
        for (j, d) in hydro.dofs.iter().enumerate() {
            x[j] -= fk[d.wamit() - 1];
        }
    }
    // The file's own FK part (where it has one) no longer pairs with this excitation.
    out.froude_krylov = None;
    Ok(out)
}

/// The panel evaluation of a hull's nonlinear hydrostatics (module docs); owns its scratch.
#[derive(Debug, Clone)]
pub struct PanelHydrostatics {
    integrator: PanelIntegrator,
    water: StillWater,
    rho_g: f64,
    /// V₀ = V(0), m³.
    v0: f64,
    /// W(0), m⁴.
    w0: f64,
    /// Waterplane area at rest, m².
    awp: f64,
    /// Height of the reference point (moments) in the body frame, m.
    z_ref: f64,
    /// (z_min, z_max) of the mesh, m.
    extent: (f64, f64),
    heights: Vec<f64>,
}

/// (V(s), W(s)) of `mesh` (module docs), with `heights` scratch of one entry per vertex.
fn volumes_below(mesh: &Mesh, s: f64, heights: &mut [f64]) -> (f64, f64) {
    for (h, v) in heights.iter_mut().zip(mesh.vertices()) {
        *h = v[2] - s;
    }
    let (mut vol, mut w) = (0.0, 0.0);
    mesh.for_each_wet_triangle(mesh.vertices(), heights, |tri| {
        let nz = area_vector(tri)[2];
        for (wt, l) in &TRIANGLE_RULE {
            let d = barycentric(tri, l)[2] - s;
            vol += wt * nz * d;
            w -= 0.5 * wt * nz * d * d;
        }
    });
    (vol, w)
}

impl PanelHydrostatics {
    /// The hydrostatics of the closed `mesh` (body frame, z = 0 the still waterline at rest)
    /// with its reference point at body (0, 0, `z_ref`), in water of density `rho`, gravity
    /// `g`. Errors: a mesh that displaces nothing at rest.
    pub fn new(mesh: Mesh, z_ref: f64, rho: f64, g: f64) -> Result<PanelHydrostatics> {
        let mut heights = vec![0.0; mesh.vertices().len()];
        let (v0, w0) = volumes_below(&mesh, 0.0, &mut heights);
        if !(v0.is_finite() && v0 > 0.0) {
            return Err(Error::invalid(
                "device.hull.mesh",
                format!(
                    "the mesh displaces {v0} m³ at rest: it must be closed, its normals outward, and z = 0 its waterline"
                ),
            ));
        }
        let awp = mesh.hydrostatics().waterplane_area;
        let zs = mesh.vertices().iter().map(|v| v[2]);
        let extent = (
            zs.clone().fold(f64::INFINITY, f64::min),
            zs.fold(f64::NEG_INFINITY, f64::max),
        );
        Ok(PanelHydrostatics {
            integrator: PanelIntegrator::new(mesh, z_ref),
            water: StillWater { rho, g },
            rho_g: rho * g,
            v0,
            w0,
            awp,
            z_ref,
            extent,
            heights,
        })
    }

    /// The water at rest this hull floats in (free decay's pressure field).
    pub fn still_water(&self) -> StillWater {
        self.water
    }

    /// The mesh.
    pub fn mesh(&self) -> &Mesh {
        self.integrator.mesh()
    }

    /// The reference point's height in the body frame, m.
    pub fn reference_height(&self) -> f64 {
        self.z_ref
    }

    /// The mesh's lowest and highest points (−draft, freeboard), m.
    pub fn extent(&self) -> (f64, f64) {
        self.extent
    }

    /// The displaced volume at equilibrium V₀, m³.
    pub fn equilibrium_volume(&self) -> f64 {
        self.v0
    }

    /// ρ g A_wp, N/m: the linear C₃₃ of the same mesh.
    pub fn stiffness_at_rest(&self) -> f64 {
        self.rho_g * self.awp
    }

    /// F_still(q₃) = ρ g [V(−q₃) − V₀], N (module docs). Allocates its scratch: for the
    /// right-hand side use [`Self::heave_forces`].
    pub fn still_water_force(&self, q3: f64) -> f64 {
        let mut h = vec![0.0; self.heights.len()];
        self.rho_g * (volumes_below(self.mesh(), -q3, &mut h).0 - self.v0)
    }

    /// U(q₃) = ρ g [W(−q₃) − W(0) + V₀ q₃], J: the potential of [`Self::still_water_force`].
    pub fn potential(&self, q3: f64) -> f64 {
        let mut h = vec![0.0; self.heights.len()];
        let w = volumes_below(self.mesh(), -q3, &mut h).1;
        self.rho_g * (w - self.w0 + self.v0 * q3)
    }

    /// (F_still, F_wave) in heave at time `t` s and heave `q3` m in the pressure `field`,
    /// N (module docs). Allocation-free.
    pub fn heave_forces(&mut self, t: f64, q3: f64, field: &impl PressureField) -> (f64, f64) {
        let (v, _) = volumes_below(self.integrator.mesh(), -q3, &mut self.heights);
        let pose = Pose {
            surge: 0.0,
            heave: q3,
            pitch: 0.0,
        };
        let total = self.integrator.loads(&pose, field, t).force[2];
        (self.rho_g * (v - self.v0), total - self.rho_g * v)
    }
}

/// ∫ z dV over the part of `mesh` in `pose` (reference point body (0, 0, `z_ref`)) below the
/// still water z = 0, m⁴: by the divergence theorem with the field (0, 0, ½ z²), which
/// vanishes on the cut, ∫_{S_wet} ½ z² n_z dS over the clipped triangles, exact by
/// [`TRIANGLE_RULE`] (degree 4) for the polyhedron. Allocates its scratch.
fn first_moment_below(mesh: &Mesh, z_ref: f64, pose: &Pose) -> f64 {
    let placed: Vec<_> = mesh
        .vertices()
        .iter()
        .map(|v| pose.place(z_ref, *v))
        .collect();
    let heights: Vec<f64> = placed.iter().map(|x| x[2]).collect();
    let mut m = 0.0;
    mesh.for_each_wet_triangle(&placed, &heights, |tri| {
        let nz = area_vector(tri)[2];
        for (wt, l) in &TRIANGLE_RULE {
            let z = barycentric(tri, l)[2];
            m += 0.5 * wt * nz * z * z;
        }
    });
    m
}

/// The generalised loads in the plane of motion at a pose (surge, heave, pitch), split as in
/// the module docs: (F_x, F_z, M_y), N and N·m, moments about the displaced reference point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlaneLoads {
    /// The still water's: −∇U of [`PanelHydrostatics::pose_potential`] (F_z less ρ g V₀).
    pub still: [f64; 3],
    /// What the wave adds: the incident field's loads less the still water's at the same pose.
    pub wave: [f64; 3],
}

impl PanelHydrostatics {
    /// The loads at `pose` and time `t` in `field` (surge, heave and pitch; [`PlaneLoads`]):
    /// the still water's pressure −ρ g z on the hull below z = 0 less the equilibrium
    /// buoyancy ρ g V₀ in heave (the weight at the reference point, the centre of gravity,
    /// and the pretension balance it and make no moment about it), and the incident field's
    /// pressure on the hull below the local incident surface less the former. Two passes over
    /// the mesh (the still water's has no transcendental function); allocation-free.
    pub fn plane_loads(&mut self, t: f64, pose: &Pose, field: &impl PressureField) -> PlaneLoads {
        let water = self.water;
        let s = self.integrator.loads(pose, &water, t);
        let w = self.integrator.loads(pose, field, t);
        PlaneLoads {
            still: [s.force[0], s.force[2] - self.rho_g * self.v0, s.moment[1]],
            wave: [
                w.force[0] - s.force[0],
                w.force[2] - s.force[2],
                w.moment[1] - s.moment[1],
            ],
        }
    }

    /// U(pose) = −ρ g ∫_{V_sub} z dV + ρ g V₀ q₃, less its value at rest, J: the potential of
    /// [`PlaneLoads::still`] over surge x, heave q₃ and pitch θ (a translation in x leaves the
    /// submerged volume's height unchanged: no surge force; ∂/∂θ moves each point by
    /// (z − z_ref, 0, −(x − x_ref)), so −∂U/∂θ = −ρ g V_sub (x_B − x_ref), the buoyancy's moment).
    /// In heave alone it is [`Self::potential`]. Allocates its scratch.
    pub fn pose_potential(&self, pose: &Pose) -> f64 {
        let m = first_moment_below(self.mesh(), self.z_ref, pose);
        let m0 = first_moment_below(self.mesh(), self.z_ref, &Pose::default());
        self.rho_g * (-(m - m0) + self.v0 * pose.heave)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::hydrostatics::NonlinearHydrostatics;
    use crate::geometry::profile::HullProfile;

    const RHO: f64 = 1025.0;
    const G: f64 = 9.81;

    #[test]
    fn the_still_water_force_derives_from_its_potential_and_the_wave_part_vanishes_in_still_water()
    {
        let mut ph =
            PanelHydrostatics::new(HullProfile::builtin().mesh(32).unwrap(), -2.5, RHO, G).unwrap();
        let scale = ph.stiffness_at_rest();
        let water = StillWater { rho: RHO, g: G };
        for q in [-4.0, -2.9, -1.0, 0.0, 0.5, 2.5, 3.9, 5.5, 6.5] {
            let d = 1e-5;
            let f = -(ph.potential(q + d) - ph.potential(q - d)) / (2.0 * d);
            assert!((f - ph.still_water_force(q)).abs() < 1e-6 * scale, "q {q}");
            let (still, wave) = ph.heave_forces(3.0, q, &water);
            assert_eq!(still, ph.still_water_force(q));
            assert!(wave.abs() < 1e-9 * scale, "q {q}: {wave}");
        }
    }

    #[test]
    fn the_revolved_builtin_hull_converges_to_the_profiles_closed_forms() {
        // Inscribed polygons around the axis and along the arc (pieces of the same angle):
        // the volume falls short by ~2 (2π/n)²/6, a quarter per doubling.
        let fast = NonlinearHydrostatics::new(HullProfile::builtin(), RHO, G);
        let mut last = f64::INFINITY;
        for n in [32, 64, 128] {
            let ph = PanelHydrostatics::new(HullProfile::builtin().mesh(n).unwrap(), -2.5, RHO, G)
                .unwrap();
            let err = (ph.potential(1.7) - fast.potential(1.7)).abs() / fast.potential(1.7);
            let bound = (std::f64::consts::TAU / n as f64).powi(2) / 3.0;
            assert!(err < 1.2 * bound, "n {n}: {err} vs {bound}");
            assert!(err < 0.3 * last, "n {n}: {err} after {last}");
            last = err;
            let rel_v = ph.equilibrium_volume() / fast.equilibrium_volume() - 1.0;
            assert!(rel_v < 0.0 && -rel_v < 1.2 * bound, "n {n}: {rel_v}");
        }
    }

    #[test]
    fn the_plane_still_water_loads_derive_from_their_potential_at_any_pose() {
        let mut ph =
            PanelHydrostatics::new(HullProfile::builtin().mesh(32).unwrap(), -2.5, RHO, G).unwrap();
        let water = StillWater { rho: RHO, g: G };
        let c33 = ph.stiffness_at_rest();
        for (x, z, th) in [
            (0.0, 0.0, 0.0),
            (1.3, 0.4, 0.2),
            (-0.7, -2.9, -0.35),
            (0.2, 4.0, 0.5),
            (0.0, -4.0, 0.1),
        ] {
            let pose = Pose {
                surge: x,
                heave: z,
                pitch: th,
            };
            let l = ph.plane_loads(1.0, &pose, &water);
            let u = |dx: f64, dz: f64, dt: f64| {
                ph.pose_potential(&Pose {
                    surge: x + dx,
                    heave: z + dz,
                    pitch: th + dt,
                })
            };
            let (d, a) = (1e-5, 1e-6);
            let fx = -(u(d, 0.0, 0.0) - u(-d, 0.0, 0.0)) / (2.0 * d);
            let fz = -(u(0.0, d, 0.0) - u(0.0, -d, 0.0)) / (2.0 * d);
            let my = -(u(0.0, 0.0, a) - u(0.0, 0.0, -a)) / (2.0 * a);
            let tol = 1e-6 * c33;
            assert!((fx - l.still[0]).abs() < tol, "{pose:?}: {fx} vs {l:?}");
            assert!(l.still[0].abs() < 1e-9 * c33, "{pose:?}: {l:?}");
            assert!((fz - l.still[1]).abs() < tol, "{pose:?}: {fz} vs {l:?}");
            assert!(
                (my - l.still[2]).abs() < tol * 10.0,
                "{pose:?}: {my} vs {l:?}"
            );
            assert!(l.wave.iter().all(|w| w.abs() < 1e-9 * c33), "{l:?}");
            // In heave alone the plane split is the heave split.
            let (still, _) = ph.heave_forces(1.0, z, &water);
            let uz = ph.pose_potential(&Pose {
                heave: z,
                ..Pose::default()
            });
            assert!(
                (uz - ph.potential(z)).abs() < 1e-9 * c33 * (1.0 + z * z),
                "{z}"
            );
            let lz = ph.plane_loads(
                1.0,
                &Pose {
                    heave: z,
                    ..Pose::default()
                },
                &water,
            );
            assert!((lz.still[1] - still).abs() < 1e-9 * c33, "{z}");
        }
    }
}

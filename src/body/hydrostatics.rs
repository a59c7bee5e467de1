//! Nonlinear hydrostatics of an axisymmetric hull in heave: the pressure −ρ g z integrated
//! over the part of the hull below the incident free surface at its instantaneous position
//! (docs/nonlinear-hydrostatics.md), in place of the linear −C₃₃ q₃ [2.45].
//!
//! ```
//! use wecstudy::body::hydrostatics::NonlinearHydrostatics;
//! use wecstudy::geometry::profile::HullProfile;
//! let nl = NonlinearHydrostatics::new(HullProfile::builtin(), 1025.0, 9.81);
//! // At rest the stiffness is ρ g A_wp = C33, and the still-water force vanishes.
//! assert_eq!(nl.still_water_force(0.0), 0.0);
//! let c33 = 1025.0 * 9.81 * std::f64::consts::PI * 16.0;
//! assert!((nl.stiffness_at_rest() - c33).abs() < 1e-6 * c33);
//! // Lifted 7 m the buoy is out of the water: the whole equilibrium buoyancy is lost.
//! assert!((nl.still_water_force(7.0) + 1025.0 * 9.81 * nl.equilibrium_volume()).abs() < 1e-6);
//! ```
//!
//! # Split of the force
//! The hull's pressure force less its equilibrium buoyancy ρ g V₀ (which the weight and the
//! PTO's pretension balance, as in the linear model) is
//! F(q₃, η) = ρ g [V(s) − η A(s) − V₀] + F_FK(t, s), s = η − q₃ (the surface height on the
//! hull), V and A the profile's volume below and cross-section at a height, F_FK the
//! incident wave's dynamic pressure ([`crate::waves::WaveExcitation::froude_krylov`]). It is
//! written as a still-water part, conservative with the potential below, plus what the waves
//! add:
//! - F_still(q₃) = ρ g [V(−q₃) − V₀], potential U(q₃) = ρ g [W(−q₃) − W(0) + V₀ q₃]
//!   (W = ∫V; ½ C₃₃ q₃² for small q₃);
//! - F_wave = ρ g [V(s) − η A(s) − V(−q₃)] + F_FK(t, s), 0 in still water.
//!
//! The energy balance books F_wave's work with the waves' and U with the stored energy.
//! Fully submerged the buoyancy is ρ g V (the whole hull); out of the water it is 0.

use crate::geometry::profile::HullProfile;
use crate::geometry::volume_table::VolumeTable;

/// The still-water and surface parts of the nonlinear heave force (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct NonlinearHydrostatics {
    profile: HullProfile,
    /// The profile's V and A as a cubic per piece: the right-hand side's lookups.
    table: VolumeTable,
    rho_g: f64,
    /// V₀ = V(0), m³.
    v0: f64,
    /// W(0), m⁴.
    w0: f64,
}

impl NonlinearHydrostatics {
    /// The hydrostatics of `profile` in water of density `rho`, gravity `g`.
    pub fn new(profile: HullProfile, rho: f64, g: f64) -> NonlinearHydrostatics {
        let table = VolumeTable::new(&profile);
        // From the table the forces use, so that the still-water force is 0 at rest exactly.
        let v0 = table.volume_below(0.0);
        let w0 = profile.volume_integral(0.0);
        NonlinearHydrostatics {
            table,
            profile,
            rho_g: rho * g,
            v0,
            w0,
        }
    }

    /// The hull.
    pub fn profile(&self) -> &HullProfile {
        &self.profile
    }

    /// The heights in the body frame where the waterline s = η − q₃ changes the wetted
    /// surface's topology, ascending: the keel, the top and every flat disc or annulus
    /// between. There the waterplane area A(s) jumps (to or from a flat face), so the surface
    /// force ρ g [V(s) − η A(s) − V(−q₃)] jumps by ρ g η ΔA: a run places a switching function
    /// at each ([`crate::body::Body`] users: the PTO systems' wetting events), so that no
    /// integration step straddles a jump and the energy accumulators stay exact.
    pub fn wetting_levels(&self) -> Vec<f64> {
        let mut levels = vec![self.profile.z_bottom(), self.profile.z_top()];
        for seg in self.profile.segments() {
            if let crate::geometry::profile::Segment::Line { z0, z1, .. } = *seg
                && z0 == z1
            {
                levels.push(z0);
            }
        }
        levels.sort_by(f64::total_cmp);
        levels.dedup();
        levels
    }

    /// The displaced volume at equilibrium V₀, m³.
    pub fn equilibrium_volume(&self) -> f64 {
        self.v0
    }

    /// ρ g A(0), N/m: the linear C₃₃ of the same hull.
    pub fn stiffness_at_rest(&self) -> f64 {
        self.rho_g * self.profile.area(0.0)
    }

    /// F_still(q₃) = ρ g [V(−q₃) − V₀], N (module docs).
    #[inline]
    pub fn still_water_force(&self, q3: f64) -> f64 {
        self.rho_g * (self.table.volume_below(-q3) - self.v0)
    }

    /// U(q₃) = ρ g [W(−q₃) − W(0) + V₀ q₃], J: the potential of [`Self::still_water_force`].
    #[inline]
    pub fn potential(&self, q3: f64) -> f64 {
        self.rho_g * (self.profile.volume_integral(-q3) - self.w0 + self.v0 * q3)
    }

    /// ρ g [V(s) − η A(s) − V(−q₃)], s = η − q₃, N: the hydrostatic pressure's force on the
    /// wetted surface under the wave beyond the still-water force (the dynamic pressure's part,
    /// F_FK, comes from the record).
    #[inline]
    pub fn surface_correction(&self, q3: f64, eta: f64) -> f64 {
        self.forces(q3, eta).1
    }

    /// ([`Self::still_water_force`], [`Self::surface_correction`]) with V(−q₃) looked up once.
    #[inline]
    pub fn forces(&self, q3: f64, eta: f64) -> (f64, f64) {
        let s = eta - q3;
        let v_still = self.table.volume_below(-q3);
        let (v_s, a_s) = self.table.volume_and_area(s);
        (
            self.rho_g * (v_still - self.v0),
            self.rho_g * (v_s - eta * a_s - v_still),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn builtin() -> NonlinearHydrostatics {
        NonlinearHydrostatics::new(HullProfile::builtin(), 1025.0, 9.81)
    }

    #[test]
    fn the_surface_force_jumps_only_at_the_wetting_levels() {
        let nl = builtin();
        // Built-in hull: keel at -6 m (a hemisphere's pole: A -> 0 there), flat top at +3 m.
        assert_eq!(nl.wetting_levels(), vec![-6.0, 3.0]);
        let jump = |s: f64| {
            let (q3, d) = (-0.7, 1e-9);
            let f = |s: f64| nl.forces(q3, s + q3).1;
            (f(s + d) - f(s - d)).abs()
        };
        // At the top, the lid's area (π 4² m²) times ρ g η with η = 3 - 0.7 = 2.3 m.
        let expected = 1025.0 * 9.81 * 2.3 * std::f64::consts::PI * 16.0;
        assert!(
            (jump(3.0) - expected).abs() < 1e-3 * expected,
            "{}",
            jump(3.0)
        );
        for s in [-5.0, -2.0, 0.0, 1.0, 2.9] {
            assert!(jump(s) < 1.0, "a jump at s = {s}: {}", jump(s));
        }
    }

    #[test]
    fn the_still_water_force_derives_from_its_potential() {
        let nl = builtin();
        for q in [-4.0, -2.9, -1.0, 0.0, 0.5, 2.5, 3.9, 5.5, 6.5] {
            let d = 1e-5;
            let f = -(nl.potential(q + d) - nl.potential(q - d)) / (2.0 * d);
            let scale = nl.stiffness_at_rest();
            assert!((f - nl.still_water_force(q)).abs() < 1e-6 * scale, "q {q}");
        }
        // Small motions: ½ C33 q².
        let q = 1e-3;
        let c = nl.stiffness_at_rest();
        assert!((nl.potential(q) - 0.5 * c * q * q).abs() < 1e-9 * c * q * q);
    }

    #[test]
    fn buoyancy_is_the_whole_hull_submerged_and_nothing_out_of_the_water() {
        let nl = builtin();
        let rho_g = 1025.0 * 9.81;
        let v_total = nl.profile().total_volume();
        assert!((nl.still_water_force(-3.5) - rho_g * (v_total - nl.v0)).abs() < 1e-6);
        assert!((nl.still_water_force(6.5) + rho_g * nl.v0).abs() < 1e-6);
    }

    #[test]
    fn the_surface_correction_vanishes_in_still_water_and_is_second_order_in_waves() {
        let nl = builtin();
        for q in [-1.0, 0.0, 2.0] {
            assert_eq!(nl.surface_correction(q, 0.0), 0.0);
        }
        // With the waterline on the vertical wall V(s) − ηA = V(−q₃) exactly: no correction.
        assert!(nl.surface_correction(0.3, 0.8).abs() < 1e-6);
        // On the hemisphere it is O(η²): halving η quarters it.
        let (a, b) = (
            nl.surface_correction(4.5, 0.1),
            nl.surface_correction(4.5, 0.05),
        );
        assert!(a.abs() > 0.0 && (a / b - 4.0).abs() < 0.15, "{a} {b}");
    }
}

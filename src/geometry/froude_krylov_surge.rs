//! The incident wave's horizontal pressure force on an upright axisymmetric hull's wetted
//! surface, per frequency and per height of the local free surface on the hull: the surge
//! table of the fast path (docs/nonlinear-hydrostatics.md, "Surge on the fast path",
//! [NL-5]–[NL-7]) and its slope table [NL-11], on the same node heights as the heave table
//! ([`super::froude_krylov::HullTransfer`]).
//!
//! ```
//! use wecstudy::geometry::profile::HullProfile;
//! use wecstudy::geometry::froude_krylov_surge::SurgeTransfer;
//! # fn main() -> wecstudy::Result<()> {
//! let hull = HullProfile::builtin();
//! let t = SurgeTransfer::new(&hull, 3.0, 1025.0, 9.81, None)?;
//! // Long waves: G₁(ω, 0) → k V₀ (the surge FK force per metre of amplitude is ρ g k V₀,
//! // a quarter period ahead of the crest).
//! let (w, rho_g) = (0.05_f64, 1025.0 * 9.81);
//! let k = w * w / 9.81;
//! let f = t.linear_surge(w);
//! assert!((f.im / (rho_g * k * hull.volume_below(0.0)) - 1.0).abs() < 1e-3 && f.re == 0.0);
//! # Ok(()) }
//! ```
//!
//! # The force
//! With the pressure of a component p = ρ g a Z(z′ − s) cos(ψ − k x) (the heave table's
//! stretched Airy pressure, waves along x) on the hull's side, where n dS = (r cos φ,
//! r sin φ, −r r′) dφ dz′, the pressure's cos φ harmonic around each circle,
//! ∮ cos(ψ − k r cos φ) cos φ dφ = 2π J₁(k r) sin ψ, gives the surge force
//! F_x = −ρ g a sin ψ · G₁(s), G₁(s) = ∫_{keel}^{s} Z(z′ − s) 2π r(z′) J₁(k r(z′)) dz′ [NL-5]
//! (flat faces have no horizontal normal and add nothing). Its linear part, at s = 0, is
//! F̂₁ = i ρ g G₁(ω, 0) per metre of amplitude in the e^{+iωt} convention [NL-6], which
//! [`crate::geometry::panel::linear_froude_krylov`] gives on a mesh of the same hull. G₁ is
//! continuous in s (no flat face enters it); dG₁/ds kinks where the wall's radius does, at the
//! profile's corners and the top, which the node heights resolve from both sides [NL-7].
//!
//! # The slope table
//! The pressure above is stretched to the surface height s on the axis; the water stretches
//! it to the local surface, s + η_x r cos φ across the hull to first order in the surface slope
//! η_x (waves along x). The difference, −ρ g a Z′(z′ − s) η_x r cos φ cos(ψ − k r cos φ), has a
//! cos φ harmonic, and with ∮ cos(k r cos φ) cos² φ dφ = π [J₀ − J₂](k r) it adds
//! F_x = ρ g η_x a cos ψ · H(s), H(s) = ∫_{keel}^{s} Z′(z′ − s) π r(z′)² [J₀ − J₂](k r(z′)) dz′
//! [NL-11]; the band between s and the local surface adds only O(η_x²) (the total pressure is
//! 0 at the surface). Long waves: H → k V(s), as G₁. dH/ds = Z′(0) π r(s)² [J₀ − J₂](k r(s))
//! − ∫ Z″(z′ − s) π r² [J₀ − J₂] dz′, Z″ = k² Z.

use num_complex::Complex64;

use super::froude_krylov::{DepthProfile, OmegaGrid, gauss_legendre, node_heights};
use super::profile::HullProfile;
use crate::hydro::dispersion::wave_number;
use crate::{Error, Result};
use std::f64::consts::PI;

/// Gauss–Legendre points per generator piece (and per partial piece), as in heave.
const GAUSS_POINTS: usize = 16;

/// G₁(ω, s) and dG₁/ds of a hull (module docs) on a uniform frequency grid.
#[derive(Debug, Clone)]
pub struct SurgeTransfer {
    heights: Vec<f64>,
    grid: OmegaGrid,
    rho_g: f64,
}

impl SurgeTransfer {
    /// Tabulates `profile`'s surge integrals for 0 ≤ ω ≤ `omega_max` in water of `depth`
    /// (None: deep), with ρ and g (N per metre of wave amplitude), at the heave table's node
    /// heights.
    pub fn new(
        profile: &HullProfile,
        omega_max: f64,
        rho: f64,
        g: f64,
        depth: Option<f64>,
    ) -> Result<SurgeTransfer> {
        if let Some(h) = depth
            && !(h.is_finite() && h > -profile.z_bottom())
        {
            return Err(Error::invalid(
                "device.hydro",
                format!(
                    "the water depth {h} m must be larger than the hull's draft {} m",
                    -profile.z_bottom()
                ),
            ));
        }
        let nodes = node_heights(profile);
        let (xg, wg) = gauss_legendre(GAUSS_POINTS);
        let grid = OmegaGrid::tabulate(omega_max, 4 * nodes.len() + 1, |w, row| {
            let z = DepthProfile {
                k: wave_number(w, g, depth),
                depth,
            };
            for node in &nodes {
                row.extend(surge_integrals(profile, &z, node.s, node.below, &xg, &wg));
            }
            row.push(surge_integrals(profile, &z, 0.0, false, &xg, &wg)[0]);
        })?;
        Ok(SurgeTransfer {
            heights: nodes.iter().map(|n| n.s).collect(),
            grid,
            rho_g: rho * g,
        })
    }

    /// The node heights s, m, ascending (those of the heave table).
    pub fn heights(&self) -> &[f64] {
        &self.heights
    }

    /// i ρ g G₁(ω, 0), N/m: the linear FK surge force on the mean wetted surface per metre of
    /// amplitude, waves along x, in the e^{+iωt} convention [NL-6].
    pub fn linear_surge(&self, omega: f64) -> Complex64 {
        let c = 4 * self.heights.len();
        Complex64::new(0.0, self.rho_g * self.grid.interpolate(omega, c))
    }

    /// ρ g G₁(ω, s_m), ρ g dG₁/ds(ω, s_m), ρ g H(ω, s_m) and ρ g dH/ds(ω, s_m) [NL-11] for
    /// every node m, into `out` (length 4 × nodes).
    pub fn node_values(&self, omega: f64, out: &mut [f64]) {
        for (c, o) in out.iter_mut().enumerate() {
            *o = self.rho_g * self.grid.interpolate(omega, c);
        }
    }
}

/// J₁(x).
#[inline]
fn j1(x: f64) -> f64 {
    libm::j1(x)
}

/// π r² [J₀ − J₂](k r): ∮ cos(k r cos φ) r² cos² φ dφ, the slope term's weight [NL-11].
#[inline]
fn slope_weight(k: f64, r: f64) -> f64 {
    let x = k * r;
    PI * r * r * (libm::j0(x) - libm::jn(2, x))
}

/// [G₁(s), dG₁/ds, H(s), dH/ds] of `profile` ([NL-5], [NL-7], [NL-11]); at a height where
/// the derivatives kink `below` picks the limit from below (the wall above s excluded).
fn surge_integrals(
    profile: &HullProfile,
    z: &DepthProfile,
    s: f64,
    below: bool,
    xg: &[f64],
    wg: &[f64],
) -> [f64; 4] {
    let (mut gv, mut gd, mut hv, mut hd) = (0.0, 0.0, 0.0, 0.0);
    let k = z.k;
    let side = |zz: f64, seg: &super::profile::Segment| {
        let r = seg.radius_at(zz);
        (2.0 * PI * r * j1(k * r), slope_weight(k, r))
    };
    for seg in profile.segments() {
        let (z0, z1) = seg.heights();
        if z0 > s || (below && z0 >= s) {
            break;
        }
        if z1 <= z0 {
            // A flat face: no horizontal normal.
            continue;
        }
        let top = z1.min(s);
        let half = 0.5 * (top - z0);
        let mid = 0.5 * (top + z0);
        for (x, w) in xg.iter().zip(wg) {
            let zz = mid + half * x;
            let (zf, dzf) = z.eval(zz - s);
            let (a, b) = side(zz, seg);
            let (a, b) = (a * w * half, b * w * half);
            gv += zf * a;
            gd -= dzf * a;
            // Z″ = k² Z (deep water and finite depth alike).
            hv += dzf * b;
            hd -= k * k * zf * b;
        }
        if s < z1 || (below && s <= z1) {
            // The surface cuts this piece: dG₁/ds gains Z(0) 2π r(s) J₁(k r(s)), dH/ds
            // Z′(0) π r(s)² [J₀ − J₂](k r(s)).
            let (a, b) = side(s, seg);
            gd += a;
            hd += z.eval(0.0).1 * b;
            break;
        }
    }
    [gv, gd, hv, hd]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::panel::linear_froude_krylov;

    #[test]
    fn the_linear_surge_force_is_the_panel_integral_on_a_mesh_of_the_same_hull() {
        // The built-in hull revolved with 256 sectors (its inscribed polygon is 1e-4 short in
        // area), deep water and 30 m: i ρ g G₁(ω, 0) against −∫ p̂ n_x dS on the mean wetted
        // surface.
        let hull = HullProfile::builtin();
        let mesh = hull.mesh(256).unwrap();
        for depth in [None, Some(30.0)] {
            let t = SurgeTransfer::new(&hull, 3.0, 1025.0, 9.81, depth).unwrap();
            for w in [0.3, 0.6, 0.9, 1.3, 2.0] {
                let k = wave_number(w, 9.81, depth);
                let panel =
                    linear_froude_krylov(&mesh, k, 0.0, depth, 1025.0, 9.81, [0.0; 3]).unwrap()[0];
                let fast = t.linear_surge(w);
                assert!(
                    (fast - panel).norm() < 1e-3 * panel.norm(),
                    "ω {w}, depth {depth:?}: {fast} against {panel}"
                );
            }
        }
    }

    #[test]
    fn the_tabulated_surge_and_slope_derivatives_in_s_are_the_derivatives_of_the_integrals() {
        let hull = HullProfile::builtin();
        let (xg, wg) = gauss_legendre(GAUSS_POINTS);
        for depth in [None, Some(30.0)] {
            let z = DepthProfile {
                k: wave_number(0.9, 9.81, depth),
                depth,
            };
            for s in [-5.5, -3.0, -1.0, 0.7, 2.5, 4.0, 9.0] {
                let d = 1e-5;
                let p = surge_integrals(&hull, &z, s + d, false, &xg, &wg);
                let m = surge_integrals(&hull, &z, s - d, false, &xg, &wg);
                let c = surge_integrals(&hull, &z, s, false, &xg, &wg);
                for (v, dv) in [(0, 1), (2, 3)] {
                    let fd = (p[v] - m[v]) / (2.0 * d);
                    assert!(
                        (fd - c[dv]).abs() < 1e-6 * c[dv].abs().max(1.0),
                        "s {s}, column {v}: {fd} vs {}",
                        c[dv]
                    );
                }
            }
        }
    }

    #[test]
    fn the_slope_table_is_the_surge_force_of_the_pressure_stretched_to_a_tilted_surface() {
        // [NL-11] by its definition, without the Bessel identity: the surge force −∫∮ p n_x dS
        // of one component at ψ = 0 with the pressure stretched to s + ε r cos φ, by Gauss in
        // z′ (48 points per piece) and the trapezoid rule in φ (64 points: exponentially
        // convergent for a smooth periodic integrand), differentiated in ε at 0; against H(s).
        let hull = HullProfile::builtin();
        let (xg, wg) = gauss_legendre(GAUSS_POINTS);
        let (xq, wq) = gauss_legendre(48);
        let n_phi = 64;
        for depth in [None, Some(30.0)] {
            for w in [0.4, 0.9, 1.6] {
                let z = DepthProfile {
                    k: wave_number(w, 9.81, depth),
                    depth,
                };
                let force = |s: f64, eps: f64| {
                    let mut f = 0.0;
                    for seg in hull.segments() {
                        let (z0, z1) = seg.heights();
                        if z1 <= z0 || z0 >= s {
                            continue;
                        }
                        let top = z1.min(s);
                        let (half, mid) = (0.5 * (top - z0), 0.5 * (top + z0));
                        for (x, wz) in xq.iter().zip(&wq) {
                            let zz = mid + half * x;
                            let r = seg.radius_at(zz);
                            for j in 0..n_phi {
                                let phi = 2.0 * PI * j as f64 / n_phi as f64;
                                let p = z.eval(zz - s - eps * r * phi.cos()).0
                                    * (z.k * r * phi.cos()).cos();
                                f -= p * r * phi.cos() * wz * half * 2.0 * PI / n_phi as f64;
                            }
                        }
                    }
                    f
                };
                for s in [-4.5, -1.0, 0.0, 2.5, 4.0] {
                    let e = 1e-4;
                    let direct = (force(s, e) - force(s, -e)) / (2.0 * e);
                    let h = surge_integrals(&hull, &z, s, false, &xg, &wg)[2];
                    assert!(
                        (direct - h).abs() < 1e-6 * h.abs(),
                        "ω {w}, depth {depth:?}, s {s}: {direct} against {h}"
                    );
                }
            }
        }
    }

    #[test]
    fn long_waves_give_k_times_the_volume_below_the_surface_at_every_node() {
        // k → 0: Z → 1 and 2π r J₁(k r) → π k r², so G₁(s) → k V(s); Z(z′ − s) ≥
        // e^{−k (s − keel)} and J₁(x) = x/2 (1 − x²/8 …) bound what is left. The slope table
        // likewise: Z′ → k Z and π r² [J₀ − J₂](k r) = π r² (1 − 3 (k r)²/8 …), H(s) → k V(s).
        let hull = HullProfile::builtin();
        let t = SurgeTransfer::new(&hull, 3.0, 1025.0, 9.81, None).unwrap();
        let w: f64 = 0.03;
        let k = w * w / 9.81;
        let mut v = vec![0.0; 4 * t.heights().len()];
        t.node_values(w, &mut v);
        let rho_g = 1025.0 * 9.81;
        for (m, &s) in t.heights().iter().enumerate() {
            let expect = rho_g * k * hull.volume_below(s);
            let scale = rho_g * k * hull.total_volume();
            let tol = k * (s - hull.z_bottom()) + 3.0 * (k * 4.0).powi(2) / 8.0 + 1e-9;
            for c in [4 * m, 4 * m + 2] {
                assert!(
                    (v[c] - expect).abs() < tol * scale,
                    "s {s}, column {c}: {} against {expect}",
                    v[c]
                );
            }
        }
    }
}

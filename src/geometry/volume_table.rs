//! The volume below a height V(s) and the cross-section A(s) of an axisymmetric hull as
//! one cubic polynomial per piece of its generator: what a nonlinear right-hand side looks up
//! at every call (twice: at the still waterline −q₃ and at the surface height s = η − q₃),
//! in a few multiply-adds instead of [`HullProfile`]'s per-segment search.
//!
//! ```
//! use wecstudy::geometry::profile::HullProfile;
//! use wecstudy::geometry::volume_table::VolumeTable;
//! let hull = HullProfile::builtin();
//! let t = VolumeTable::new(&hull);
//! for s in [-7.0, -5.0, -2.0, 0.0, 2.9, 3.0, 5.0] {
//!     let (v, a) = t.volume_and_area(s);
//!     assert!((v - hull.volume_below(s)).abs() < 1e-12 * hull.total_volume());
//!     assert!((a - hull.area(s)).abs() < 1e-12 * 16.0 * std::f64::consts::PI);
//! }
//! ```
//!
//! # The polynomials
//! Every piece has A(z) = π r(z)² quadratic in u = z − z₀ (its lower end): a straight
//! generator r = r₀ + m u gives A = π (r₀² + 2 r₀ m u + m² u²), a spherical zone of radius R
//! centred at z_c (w₀ = z₀ − z_c) A = π (R² − w₀² − 2 w₀ u − u²). So V(z₀ + u) =
//! V(z₀) + c₁ u + c₂ u² + c₃ u³ with (c₁, c₂, c₃) = π (r₀², r₀ m, m²/3) or
//! π (R² − w₀², −w₀, −1/3), and A = c₁ + 2 c₂ u + 3 c₃ u²: the same closed forms as the
//! profile's, in Horner form (they agree to round-off, ~10⁻¹⁶ of the volume). Flat pieces
//! (discs, annuli) hold no volume and have no polynomial: at their height the piece above
//! holds, and A is 0 at the keel and the top, as in [`HullProfile::volume_and_area`].

use super::profile::{HullProfile, Segment};
use std::f64::consts::PI;

/// Pieces searched by a branch-free count; longer profiles take a bisection.
const LINEAR_SEARCH: usize = 8;

/// V(s) and A(s) of a hull (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct VolumeTable {
    /// The lower end of every piece with height, ascending.
    starts: Vec<f64>,
    /// Per piece: [V(z₀), c₁, c₂, c₃].
    coef: Vec<[f64; 4]>,
    z_bottom: f64,
    z_top: f64,
    total: f64,
}

impl VolumeTable {
    /// The table of `profile`.
    pub fn new(profile: &HullProfile) -> VolumeTable {
        let (mut starts, mut coef) = (Vec::new(), Vec::new());
        for seg in profile.segments() {
            let (z0, z1) = seg.heights();
            if z1 <= z0 {
                continue;
            }
            let (c1, c2, c3) = match *seg {
                Segment::Line { r0, r1, .. } => {
                    let m = (r1 - r0) / (z1 - z0);
                    (PI * r0 * r0, PI * r0 * m, PI * m * m / 3.0)
                }
                Segment::Sphere { zc, radius, .. } => {
                    let w0 = z0 - zc;
                    (PI * (radius * radius - w0 * w0), -PI * w0, -PI / 3.0)
                }
            };
            starts.push(z0);
            coef.push([profile.volume_below(z0), c1, c2, c3]);
        }
        VolumeTable {
            starts,
            coef,
            z_bottom: profile.z_bottom(),
            z_top: profile.z_top(),
            total: profile.total_volume(),
        }
    }

    /// The piece holding z_bottom < `s` < z_top.
    #[inline(always)]
    fn piece(&self, s: f64) -> usize {
        let n = self.starts.len();
        if n <= LINEAR_SEARCH {
            // The pieces above the first whose lower end is at or below s.
            self.starts[1..].iter().map(|&z| usize::from(z <= s)).sum()
        } else {
            self.starts.partition_point(|&z| z <= s).saturating_sub(1)
        }
    }

    /// V(s), m³: 0 at or below the keel, the whole volume at or above the top.
    #[inline(always)]
    pub fn volume_below(&self, s: f64) -> f64 {
        self.volume_and_area(s).0
    }

    /// (V(s), A(s)), m³ and m²: A is 0 at or below the keel and at or above the top.
    #[inline(always)]
    pub fn volume_and_area(&self, s: f64) -> (f64, f64) {
        if s <= self.z_bottom {
            return (0.0, 0.0);
        }
        if s >= self.z_top {
            return (self.total, 0.0);
        }
        let i = self.piece(s);
        let [v0, c1, c2, c3] = self.coef[i];
        let u = s - self.starts[i];
        (
            v0 + u * (c1 + u * (c2 + u * c3)),
            c1 + u * (2.0 * c2 + 3.0 * c3 * u),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_equals_the_profile_s_closed_forms_on_every_kind_of_piece() {
        // The built-in hull (a spherical zone, a cylinder, a flat top), a cone with an annulus
        // step, and a 12-piece polygon (the bisection).
        let cone = HullProfile::from_points(&[
            (-4.0, 0.0),
            (-1.0, 3.0),
            (-1.0, 2.0),
            (1.0, 2.5),
            (1.0, 0.0),
        ])
        .unwrap();
        let poly: Vec<(f64, f64)> = std::iter::once((-3.0, 0.0))
            .chain((0..=12).map(|i| {
                let z = -3.0 + 0.5 * i as f64;
                (z, 1.0 + 0.3 * (i as f64).sin().abs())
            }))
            .chain(std::iter::once((3.0, 0.0)))
            .collect();
        let poly = HullProfile::from_points(&poly).unwrap();
        for hull in [HullProfile::builtin(), cone, poly] {
            let t = VolumeTable::new(&hull);
            let (zb, zt) = (hull.z_bottom(), hull.z_top());
            let scale_v = hull.total_volume();
            let scale_a = (0..=400)
                .map(|i| hull.area(zb + (zt - zb) * i as f64 / 400.0))
                .fold(0.0, f64::max);
            let mut probes: Vec<f64> = (0..=2000)
                .map(|i| zb - 1.0 + (zt - zb + 2.0) * i as f64 / 2000.0)
                .collect();
            for z in hull.breakpoints() {
                probes.extend([z, z.next_down(), z.next_up()]);
            }
            for s in probes {
                let (v, a) = t.volume_and_area(s);
                assert!(
                    (v - hull.volume_below(s)).abs() < 1e-13 * scale_v,
                    "V({s}): {v} against {}",
                    hull.volume_below(s)
                );
                let (v_p, a_p) = hull.volume_and_area(s);
                assert!(
                    (a - a_p).abs() < 1e-13 * scale_a,
                    "A({s}): {a} against {a_p}"
                );
                assert!((v - v_p).abs() < 1e-13 * scale_v);
                assert_eq!(t.volume_below(s), v);
            }
        }
    }
}

//! The incident wave's pressure integrated over an axisymmetric hull's wetted surface, per
//! frequency and per height of the local free surface on the hull: what the nonlinear
//! Froude–Krylov heave force of a record is built from (the fast path of
//! docs/nonlinear-hydrostatics.md).
//!
//! ```
//! use wecstudy::geometry::profile::HullProfile;
//! use wecstudy::geometry::froude_krylov::HullTransfer;
//! use wecstudy::waves::excitation::FroudeKrylovTransfer;
//! # fn main() -> wecstudy::Result<()> {
//! let t = HullTransfer::new(&HullProfile::builtin(), 3.0, 1025.0, 9.81, None)?;
//! // Long waves: the linear FK heave force per metre of amplitude tends to ρ g A_wp = C33.
//! let c33 = 1025.0 * 9.81 * std::f64::consts::PI * 16.0;
//! assert!((t.linear_heave(0.02) / c33 - 1.0).abs() < 1e-3);
//! # Ok(()) }
//! ```
//!
//! # The force
//! With the body at heave q₃ and the incident elevation η at its axis, s = η − q₃ is the height
//! of the free surface in the body frame (z′ up, 0 the still waterline at rest). Linear (Airy)
//! theory with Wheeler stretching gives the dynamic pressure at body height z′ ≤ s of a
//! component of amplitude a, frequency ω, wave number k, phase ψ(t) = ωt + θ:
//! p = ρ g a Z(z′ − s) cos(ψ − k x), Z(u) = cosh k(u + h)/cosh kh (deep water e^{ku}):
//! the linear profile evaluated at the depth below the local surface (the stretched coordinate
//! z − η; over a finite depth h Wheeler's h(z − η)/(h + η) differs from it by O(η/h), which the
//! panel path resolves). Around the hull's circle of radius r the cos(ψ − k r cos φ) averages to
//! J₀(kr) cos ψ, so the heave force is F = ρ g a cos ψ · G(s) with
//! G(s) = ∫_{keel}^{s} Z(z′ − s) J₀(k r(z′)) dA(z′), dA = d(π r²) along the generator
//! (a flat bottom or top adds (2π/k)[r J₁(kr)] across it). The water surface across the
//! hull is taken at its value on the axis (the hull is small against the wave length).
//!
//! G and dG/ds are tabulated here per frequency on a uniform ω grid and per node height s;
//! [`crate::waves::WaveExcitation`] turns them into time signals per node for a record.

use std::f64::consts::PI;

use super::profile::HullProfile;
use crate::hydro::dispersion::wave_number;
use crate::waves::excitation::FroudeKrylovTransfer;
use crate::{Error, Result};

/// Gauss–Legendre points per generator piece (and per partial piece).
const GAUSS_POINTS: usize = 16;
/// The largest spacing of the node heights along the hull, m: Hermite interpolation in s errs
/// by (k L)⁴/384 relative, 5e-6 at k = 0.1 rad/m (T = 6.3 s), 2e-3 at k = 0.6 (T = 2.6 s).
const NODE_SPACING_M: f64 = 1.5;
/// Node heights above the top (fully submerged), m above it; beyond the last the table holds.
const ABOVE_TOP_M: [f64; 5] = [1.5, 3.5, 7.0, 13.0, 25.0];
/// Frequency points of the table per rad/s (cubic interpolation in ω).
const OMEGA_POINTS_PER_RAD_S: f64 = 100.0;

/// A node of the s-table: its height and, where the integral jumps or kinks there (a
/// generator corner, a flat top), which side's limit it holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Node {
    pub(super) s: f64,
    /// true: the limit from below (the last node of an interval), false: from above.
    pub(super) below: bool,
}

/// Columns of a table on a uniform ω grid from 0 (three points past the highest frequency),
/// interpolated by 4-point Lagrange: the heave and the surge tables' frequency axis.
#[derive(Debug, Clone)]
pub(super) struct OmegaGrid {
    d_omega: f64,
    n_omega: usize,
    stride: usize,
    /// Per ω point, `stride` columns.
    table: Vec<f64>,
}

impl OmegaGrid {
    /// The table of 0 ≤ ω ≤ `omega_max`, each ω point's `stride` columns pushed by `row`.
    pub(super) fn tabulate(
        omega_max: f64,
        stride: usize,
        mut row: impl FnMut(f64, &mut Vec<f64>),
    ) -> Result<OmegaGrid> {
        if !(omega_max.is_finite() && omega_max > 0.0 && omega_max < 1e3) {
            return Err(Error::invalid(
                "omega",
                format!(
                    "the highest frequency must be finite and in (0, 1000) rad/s, got {omega_max}"
                ),
            ));
        }
        let n_omega = ((omega_max * OMEGA_POINTS_PER_RAD_S).ceil() as usize).max(8) + 3;
        let d_omega = omega_max / (n_omega - 3) as f64;
        let mut table = Vec::with_capacity(n_omega * stride);
        for i in 0..n_omega {
            row(i as f64 * d_omega, &mut table);
            if table.len() != (i + 1) * stride {
                return Err(Error::numerical(
                    "a frequency table's row has the wrong length",
                ));
            }
        }
        Ok(OmegaGrid {
            d_omega,
            n_omega,
            stride,
            table,
        })
    }

    /// Column `c` at ω by 4-point Lagrange interpolation on the uniform grid.
    pub(super) fn interpolate(&self, omega: f64, c: usize) -> f64 {
        let x = (omega / self.d_omega).clamp(0.0, (self.n_omega - 1) as f64);
        let i = (x.floor() as usize).clamp(1, self.n_omega - 3);
        let u = x - i as f64;
        let f = |j: usize| self.table[j * self.stride + c];
        let (a, b, cc, d) = (f(i - 1), f(i), f(i + 1), f(i + 2));
        // Lagrange weights on the nodes −1, 0, 1, 2.
        let wa = -u * (u - 1.0) * (u - 2.0) / 6.0;
        let wb = (u + 1.0) * (u - 1.0) * (u - 2.0) / 2.0;
        let wc = -(u + 1.0) * u * (u - 2.0) / 2.0;
        let wd = (u + 1.0) * u * (u - 1.0) / 6.0;
        wa * a + wb * b + wc * cc + wd * d
    }
}

/// G(ω, s) and dG/ds of a hull (module docs) on a uniform frequency grid, with the linear FK
/// transfer on the mean wetted surface.
#[derive(Debug, Clone)]
pub struct HullTransfer {
    nodes: Vec<Node>,
    /// Node heights, ascending (a height repeated where the integral is discontinuous).
    heights: Vec<f64>,
    /// Per ω point: [G(s₀), G′(s₀), G(s₁), G′(s₁), …, G(0)] (stride 2 n_nodes + 1).
    grid: OmegaGrid,
    rho_g: f64,
}

impl HullTransfer {
    /// Tabulates `profile`'s integrals for 0 ≤ ω ≤ `omega_max` in water of `depth` (None:
    /// deep), with ρ and g (the table is in N per metre of wave amplitude).
    pub fn new(
        profile: &HullProfile,
        omega_max: f64,
        rho: f64,
        g: f64,
        depth: Option<f64>,
    ) -> Result<HullTransfer> {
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
        let grid = OmegaGrid::tabulate(omega_max, 2 * nodes.len() + 1, |w, row| {
            let k = wave_number(w, g, depth);
            let z = DepthProfile { k, depth };
            for node in &nodes {
                let (gv, gd) = integrals(profile, &z, node.s, node.below, &xg, &wg);
                row.push(gv);
                row.push(gd);
            }
            row.push(integrals(profile, &z, 0.0, false, &xg, &wg).0);
        })?;
        Ok(HullTransfer {
            heights: nodes.iter().map(|n| n.s).collect(),
            nodes,
            grid,
            rho_g: rho * g,
        })
    }
}

impl FroudeKrylovTransfer for HullTransfer {
    /// The node heights s, m, ascending (repeated where G jumps or kinks).
    fn heights(&self) -> &[f64] {
        &self.heights
    }

    /// ρ g G(ω, 0), N/m: the linear FK heave force on the mean wetted surface.
    fn linear_heave(&self, omega: f64) -> f64 {
        let stride = 2 * self.nodes.len() + 1;
        self.rho_g * self.grid.interpolate(omega, stride - 1)
    }

    /// ρ g G(ω, s_m) and ρ g dG/ds(ω, s_m) for every node m.
    fn node_values(&self, omega: f64, out: &mut [f64]) {
        for (c, o) in out.iter_mut().enumerate() {
            *o = self.rho_g * self.grid.interpolate(omega, c);
        }
    }
}

/// The depth profile Z(u) of the pressure at u ≤ 0 below the local surface, and Z′(u).
pub(super) struct DepthProfile {
    pub(super) k: f64,
    pub(super) depth: Option<f64>,
}

impl DepthProfile {
    /// (Z(u), dZ/du).
    #[inline]
    pub(super) fn eval(&self, u: f64) -> (f64, f64) {
        let k = self.k;
        match self.depth {
            None => {
                let e = (k * u).exp();
                (e, k * e)
            }
            Some(h) => {
                // cosh k(u + h)/cosh kh = e^{ku} (1 + e^{−2k(u+h)})/(1 + e^{−2kh}): no overflow.
                let e = (k * u).exp();
                let a = (-2.0 * k * (u + h)).exp();
                let b = 1.0 / (1.0 + (-2.0 * k * h).exp());
                (e * (1.0 + a) * b, k * e * (1.0 - a) * b)
            }
        }
    }
}

/// J₀(kr).
#[inline]
fn j0(x: f64) -> f64 {
    libm::j0(x)
}

/// ∫₀^r J₀(kρ) ρ dρ = r J₁(kr)/k (→ r²/2 as k → 0).
fn disc_moment(k: f64, r: f64) -> f64 {
    let x = k * r;
    if x < 1e-4 {
        0.5 * r * r * (1.0 - x * x / 8.0)
    } else {
        r * libm::j1(x) / k
    }
}

/// (G(s), dG/ds) of `profile` (module docs); at a height where the integral jumps or kinks,
/// `below` picks the limit from below (the flat piece at s and the slope above excluded).
fn integrals(
    profile: &HullProfile,
    z: &DepthProfile,
    s: f64,
    below: bool,
    xg: &[f64],
    wg: &[f64],
) -> (f64, f64) {
    let (mut gv, mut gd) = (0.0, 0.0);
    let k = z.k;
    for seg in profile.segments() {
        let (z0, z1) = seg.heights();
        if z0 > s || (below && z0 >= s) {
            break;
        }
        if z1 <= z0 {
            // A flat piece: the annulus between its radii, signed along the generator.
            let (ra, rb) = seg.end_radii();
            let (zf, dzf) = z.eval(z0 - s);
            let m = 2.0 * PI * (disc_moment(k, rb) - disc_moment(k, ra));
            gv += zf * m;
            gd -= dzf * m;
            continue;
        }
        let top = z1.min(s);
        let half = 0.5 * (top - z0);
        let mid = 0.5 * (top + z0);
        for (x, w) in xg.iter().zip(wg) {
            let zz = mid + half * x;
            let (zf, dzf) = z.eval(zz - s);
            let a = seg.area_slope(zz) * j0(k * seg.radius_at(zz)) * w * half;
            gv += zf * a;
            gd -= dzf * a;
        }
        if s < z1 || (below && s <= z1) {
            // The surface cuts this piece: dG/ds gains Z(0) J₀(k r(s)) A′(s).
            gd += seg.area_slope(s) * j0(k * seg.radius_at(s));
            break;
        }
    }
    // Fully submerged (s above the top): no cut, the loop ran over every piece.
    (gv, gd)
}

/// The node heights of `profile`'s s-table: its breakpoints (both limits where the
/// integral may jump or kink), 0 (so that the still-water wetted surface is a node), at most
/// [`NODE_SPACING_M`] apart between them, and [`ABOVE_TOP_M`] above the top.
pub(super) fn node_heights(profile: &HullProfile) -> Vec<Node> {
    let mut b = profile.breakpoints();
    let (zb, zt) = (profile.z_bottom(), profile.z_top());
    if 0.0 > zb && 0.0 < zt && !b.contains(&0.0) {
        b.push(0.0);
        b.sort_by(f64::total_cmp);
    }
    let corners = profile.breakpoints();
    let mut nodes = vec![Node {
        s: zb,
        below: false,
    }];
    for w in b.windows(2) {
        let (a, c) = (w[0], w[1]);
        let n = ((c - a) / NODE_SPACING_M).ceil().max(1.0) as usize;
        for i in 1..n {
            nodes.push(Node {
                s: a + (c - a) * i as f64 / n as f64,
                below: false,
            });
        }
        nodes.push(Node { s: c, below: true });
        if corners.contains(&c) {
            // Both limits at a corner or the top: the interval above starts afresh.
            nodes.push(Node { s: c, below: false });
        }
    }
    for d in ABOVE_TOP_M {
        nodes.push(Node {
            s: zt + d,
            below: false,
        });
    }
    nodes
}

/// Gauss–Legendre points and weights on [−1, 1] (Newton on Pₙ from Chebyshev guesses).
pub(super) fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let (mut x, mut w) = (vec![0.0; n], vec![0.0; n]);
    for i in 0..n {
        let mut t = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, t);
            for j in 2..=n {
                let p2 = ((2 * j - 1) as f64 * t * p1 - (j - 1) as f64 * p0) / j as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (t * p1 - p0) / (t * t - 1.0);
            let step = p1 / dp;
            t -= step;
            if step.abs() < 1e-15 {
                break;
            }
        }
        x[i] = t;
        w[i] = 2.0 / ((1.0 - t * t) * dp * dp);
    }
    (x, w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::waves::excitation::locate_height;

    fn builtin(depth: Option<f64>) -> HullTransfer {
        HullTransfer::new(&HullProfile::builtin(), 3.0, 1025.0, 9.81, depth).unwrap()
    }

    #[test]
    fn gauss_legendre_integrates_polynomials_of_degree_2n_minus_1_exactly() {
        let (x, w) = gauss_legendre(16);
        let integral: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(30)).sum();
        assert!((integral - 2.0 / 31.0).abs() < 1e-14);
        assert!((w.iter().sum::<f64>() - 2.0).abs() < 1e-14);
    }

    #[test]
    fn the_flat_bottom_of_a_vertical_cylinder_gives_the_closed_form_fk_force() {
        // Cylinder R = 2 m, draft 3 m, deep water: F/a = ρ g e^{−k d} 2π R J₁(kR)/k.
        let hull =
            HullProfile::from_points(&[(-3.0, 0.0), (-3.0, 2.0), (2.0, 2.0), (2.0, 0.0)]).unwrap();
        let t = HullTransfer::new(&hull, 2.0, 1000.0, 9.81, None).unwrap();
        for w in [0.3, 0.8, 1.2, 1.9] {
            let k: f64 = w * w / 9.81;
            let exact = 1000.0 * 9.81 * (-3.0 * k).exp() * 2.0 * PI * 2.0 * libm::j1(2.0 * k) / k;
            assert!((t.linear_heave(w) / exact - 1.0).abs() < 1e-6, "ω {w}");
        }
    }

    #[test]
    fn the_tabulated_derivative_in_s_is_the_derivative_of_the_tabulated_integral() {
        let hull = HullProfile::builtin();
        let (xg, wg) = gauss_legendre(GAUSS_POINTS);
        for depth in [None, Some(30.0)] {
            let z = DepthProfile {
                k: wave_number(0.9, 9.81, depth),
                depth,
            };
            for s in [-5.5, -3.0, -1.0, 0.7, 2.5, 4.0, 9.0] {
                let d = 1e-5;
                let (gp, _) = integrals(&hull, &z, s + d, false, &xg, &wg);
                let (gm, _) = integrals(&hull, &z, s - d, false, &xg, &wg);
                let (_, gd) = integrals(&hull, &z, s, false, &xg, &wg);
                let fd = (gp - gm) / (2.0 * d);
                assert!(
                    (fd - gd).abs() < 1e-6 * gd.abs().max(1.0),
                    "s {s}: {fd} vs {gd}"
                );
            }
        }
    }

    #[test]
    fn long_waves_give_the_wetted_cross_section_and_the_submerged_hull_nothing_net() {
        // k → 0: Z → 1, J₀ → 1, G(s) → A(s) (the flat top closes it: 0 above the top).
        let t = builtin(None);
        let mut v = vec![0.0; 2 * t.heights().len()];
        t.node_values(1e-3, &mut v);
        let hull = HullProfile::builtin();
        for (m, &s) in t.heights().iter().enumerate() {
            let expect = 1025.0 * 9.81 * if s < hull.z_top() { hull.area(s) } else { 0.0 };
            // The flat-top node from below still holds the cylinder's section.
            let below_top = m + 1 < t.heights().len() && t.heights()[m + 1] == s;
            let expect = if below_top && s == hull.z_top() {
                1025.0 * 9.81 * PI * 16.0
            } else {
                expect
            };
            assert!(
                (v[2 * m] - expect).abs() < 1e-3 * 1025.0 * 9.81 * PI * 16.0,
                "s {s}"
            );
        }
    }

    #[test]
    fn heights_are_located_in_their_interval_with_jumps_resolved_from_above() {
        let h = [-6.0, -4.0, -2.0, -2.0, 0.0, 3.0, 3.0, 4.5];
        assert_eq!(locate_height(&h, -7.0), None);
        assert_eq!(locate_height(&h, -5.0), Some((0, 0.5, 2.0)));
        assert_eq!(locate_height(&h, -2.0).map(|x| x.0), Some(3));
        assert_eq!(locate_height(&h, 2.999).map(|x| x.0), Some(4));
        assert_eq!(locate_height(&h, 3.0).map(|x| x.0), Some(6));
        assert_eq!(locate_height(&h, 9.0), Some((6, 1.0, 1.5)));
    }
}

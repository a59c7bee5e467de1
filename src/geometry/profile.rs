//! An axisymmetric hull as its generator: the radius r(z) from the keel to the top, in the
//! body frame (z up, z = 0 the still waterline at equilibrium), made of straight pieces
//! (cone frusta, cylinders, discs) and spherical zones. What the nonlinear hydrostatics
//! need of it comes in closed form: the cross-section A(z) = π r(z)², the volume below a
//! height V(s) = ∫ A dz, and its integral W(s) = ∫ V ds (the still-water potential energy).
//!
//! ```
//! use wecstudy::geometry::profile::HullProfile;
//! // The built-in hull: a hemisphere r = 4 m (centre 2 m below the waterline) under a
//! // cylinder r = 4 m up to 3 m above it, with a flat top.
//! let hull = HullProfile::builtin();
//! let v0 = hull.volume_below(0.0);
//! let v_exact = 2.0 / 3.0 * std::f64::consts::PI * 64.0 + std::f64::consts::PI * 16.0 * 2.0;
//! assert!((v0 - v_exact).abs() < 1e-9 * v_exact);
//! assert_eq!(hull.area(0.0), std::f64::consts::PI * 16.0);  // the waterplane
//! assert_eq!((hull.z_bottom(), hull.z_top()), (-6.0, 3.0));
//! // A user's profile: a table of (z, r) points from the keel to the top.
//! let cyl = HullProfile::from_points(&[(-2.0, 0.0), (-2.0, 1.0), (1.0, 1.0), (1.0, 0.0)]).unwrap();
//! assert!((cyl.volume_below(0.0) - 2.0 * std::f64::consts::PI).abs() < 1e-12);
//! ```

use std::f64::consts::PI;

use crate::{Error, Result};

/// One piece of the generator, ordered from the keel up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Segment {
    /// The straight generator from (r0, z0) to (r1, z1), z0 ≤ z1: a frustum, a cylinder
    /// (r0 = r1) or a flat disc or annulus (z0 = z1).
    Line {
        /// Radius and height at the lower end, m.
        r0: f64,
        /// Height of the lower end, m.
        z0: f64,
        /// Radius at the upper end, m.
        r1: f64,
        /// Height of the upper end, m.
        z1: f64,
    },
    /// The zone z0 ≤ z ≤ z1 of the sphere of radius `radius` centred on the axis at height
    /// `zc`: r(z) = √(R² − (z − zc)²).
    Sphere {
        /// Height of the sphere's centre, m.
        zc: f64,
        /// The sphere's radius, m.
        radius: f64,
        /// Lower end, m.
        z0: f64,
        /// Upper end, m.
        z1: f64,
    },
}

impl Segment {
    /// (z0, z1).
    pub fn heights(&self) -> (f64, f64) {
        match *self {
            Segment::Line { z0, z1, .. } | Segment::Sphere { z0, z1, .. } => (z0, z1),
        }
    }

    /// Radii at the lower and the upper end, m.
    pub fn end_radii(&self) -> (f64, f64) {
        match *self {
            Segment::Line { r0, r1, .. } => (r0, r1),
            Segment::Sphere { .. } => (
                self.radius_at(self.heights().0),
                self.radius_at(self.heights().1),
            ),
        }
    }

    /// r(z) on the segment (z clamped to it); a disc's outer radius.
    #[inline]
    pub fn radius_at(&self, z: f64) -> f64 {
        match *self {
            Segment::Line { r0, z0, r1, z1 } => {
                if z1 > z0 {
                    let u = ((z - z0) / (z1 - z0)).clamp(0.0, 1.0);
                    r0 + u * (r1 - r0)
                } else {
                    r0.max(r1)
                }
            }
            Segment::Sphere { zc, radius, z0, z1 } => {
                let w = z.clamp(z0, z1) - zc;
                (radius * radius - w * w).max(0.0).sqrt()
            }
        }
    }

    /// ∫_{z0}^{z} π r² dz for z0 ≤ z ≤ z1, m³ (0 for a disc).
    #[inline]
    fn volume_to(&self, z: f64) -> f64 {
        match *self {
            Segment::Line { r0, z0, r1, z1 } => {
                if z1 <= z0 {
                    return 0.0;
                }
                let m = (r1 - r0) / (z1 - z0);
                let u = z - z0;
                PI * (r0 * r0 * u + r0 * m * u * u + m * m * u * u * u / 3.0)
            }
            Segment::Sphere { zc, radius, z0, .. } => {
                let (w0, w) = (z0 - zc, z - zc);
                PI * (radius * radius * (w - w0) - (w * w * w - w0 * w0 * w0) / 3.0)
            }
        }
    }

    /// ∫_{z0}^{z} (∫_{z0}^{ζ} π r² dz') dζ for z0 ≤ z ≤ z1, m⁴.
    fn volume_integral_to(&self, z: f64) -> f64 {
        match *self {
            Segment::Line { r0, z0, r1, z1 } => {
                if z1 <= z0 {
                    return 0.0;
                }
                let m = (r1 - r0) / (z1 - z0);
                let u = z - z0;
                let u2 = u * u;
                PI * (r0 * r0 * u2 / 2.0 + r0 * m * u2 * u / 3.0 + m * m * u2 * u2 / 12.0)
            }
            Segment::Sphere { zc, radius, z0, .. } => {
                let (w0, w) = (z0 - zc, z - zc);
                let d = w - w0;
                let quartic = (w.powi(4) - w0.powi(4)) / 12.0 - w0.powi(3) * d / 3.0;
                PI * (radius * radius * d * d / 2.0 - quartic)
            }
        }
    }

    /// dA/dz = 2π r r'(z) inside the segment, m (A = π r²).
    pub fn area_slope(&self, z: f64) -> f64 {
        match *self {
            Segment::Line { r0, z0, r1, z1 } => {
                if z1 <= z0 {
                    return 0.0;
                }
                let m = (r1 - r0) / (z1 - z0);
                2.0 * PI * self.radius_at(z) * m
            }
            Segment::Sphere { zc, .. } => -2.0 * PI * (z - zc),
        }
    }
}

/// An axisymmetric hull (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct HullProfile {
    segments: Vec<Segment>,
    /// V and W at each segment's lower end.
    v_start: Vec<f64>,
    w_start: Vec<f64>,
}

impl HullProfile {
    /// A hull from its segments, keel first: each starts where the previous ends, heights
    /// never decrease, radii are ≥ 0, and the generator starts and ends on the axis (a
    /// closed hull).
    pub fn new(segments: Vec<Segment>) -> Result<HullProfile> {
        const FIELD: &str = "device.hull";
        if segments.is_empty() {
            return Err(Error::invalid(FIELD, "a hull needs at least one segment"));
        }
        let scale = segments
            .iter()
            .map(|s| {
                let (a, b) = s.heights();
                a.abs()
                    .max(b.abs())
                    .max(s.end_radii().0)
                    .max(s.end_radii().1)
            })
            .fold(0.0, f64::max);
        let tol = 1e-9 * scale.max(1.0);
        for (i, s) in segments.iter().enumerate() {
            let (z0, z1) = s.heights();
            let (ra, rb) = s.end_radii();
            let finite = [z0, z1, ra, rb].iter().all(|x| x.is_finite());
            if !finite || z1 < z0 || ra < 0.0 || rb < 0.0 {
                return Err(Error::invalid(
                    FIELD,
                    format!(
                        "segment {}: heights must increase upwards and radii be ≥ 0 (z {z0} → {z1}, r {ra} → {rb})",
                        i + 1
                    ),
                ));
            }
            if let Segment::Sphere { zc, radius, .. } = *s
                && !(radius > 0.0 && z0 >= zc - radius - tol && z1 <= zc + radius + tol)
            {
                return Err(Error::invalid(
                    FIELD,
                    format!("segment {}: a spherical zone must lie on its sphere", i + 1),
                ));
            }
            if i > 0 {
                let prev = &segments[i - 1];
                let (pz, pr) = (prev.heights().1, prev.end_radii().1);
                if (pz - z0).abs() > tol || (pr - ra).abs() > tol {
                    return Err(Error::invalid(
                        FIELD,
                        format!(
                            "segment {} starts at (z {z0}, r {ra}), not where segment {i} ends (z {pz}, r {pr})",
                            i + 1
                        ),
                    ));
                }
            }
        }
        let (first, last) = (
            segments[0].end_radii().0,
            segments[segments.len() - 1].end_radii().1,
        );
        if first > tol || last > tol {
            return Err(Error::invalid(
                FIELD,
                format!(
                    "the profile must start and end on the axis (r = 0), got r {first} and {last}"
                ),
            ));
        }
        let top = segments[segments.len() - 1].heights().1;
        if top <= segments[0].heights().0 {
            return Err(Error::invalid(FIELD, "the hull has no height"));
        }
        Ok(HullProfile::assemble(segments))
    }

    /// The running volumes of segments already checked.
    fn assemble(segments: Vec<Segment>) -> HullProfile {
        let (mut v_start, mut w_start) = (Vec::new(), Vec::new());
        let (mut v, mut w) = (0.0, 0.0);
        for s in &segments {
            v_start.push(v);
            w_start.push(w);
            let (z0, z1) = s.heights();
            w += v * (z1 - z0) + s.volume_integral_to(z1);
            v += s.volume_to(z1);
        }
        HullProfile {
            segments,
            v_start,
            w_start,
        }
    }

    /// A hull from a table of (z, r) points, keel first, joined by straight lines (the
    /// study file's `device.hull.profile`).
    pub fn from_points(points: &[(f64, f64)]) -> Result<HullProfile> {
        if points.len() < 3 {
            return Err(Error::invalid(
                "device.hull.profile",
                "at least 3 (z, r) points, from the keel on the axis to the top on the axis",
            ));
        }
        let segments = points
            .windows(2)
            .map(|p| Segment::Line {
                z0: p[0].0,
                r0: p[0].1,
                z1: p[1].0,
                r1: p[1].1,
            })
            .collect();
        HullProfile::new(segments).map_err(|e| match e {
            Error::Invalid { message, .. } => Error::invalid("device.hull.profile", message),
            other => other,
        })
    }

    /// The built-in hull (docs/device.md, tools/bem/README.md): a hemisphere of radius 4 m
    /// centred 2 m below the waterline, a cylinder of radius 4 m from there to 3 m above the
    /// waterline, and a flat top: draft 6 m, freeboard 3 m.
    pub fn builtin() -> HullProfile {
        use crate::hydro::builtin::{DRAFT, RADIUS, SUBMERGED_CYLINDER};
        let zc = -SUBMERGED_CYLINDER;
        let top = 9.0 - DRAFT;
        let segments = vec![
            Segment::Sphere {
                zc,
                radius: RADIUS,
                z0: -DRAFT,
                z1: zc,
            },
            Segment::Line {
                r0: RADIUS,
                z0: zc,
                r1: RADIUS,
                z1: top,
            },
            Segment::Line {
                r0: RADIUS,
                z0: top,
                r1: 0.0,
                z1: top,
            },
        ];
        // Valid by construction (the test `the_builtin_hull_passes_its_own_checks` holds it).
        HullProfile::assemble(segments)
    }

    /// The segments, keel first.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// Height of the keel, m (−draft).
    pub fn z_bottom(&self) -> f64 {
        self.segments[0].heights().0
    }

    /// Height of the top, m (+freeboard).
    pub fn z_top(&self) -> f64 {
        self.segments[self.segments.len() - 1].heights().1
    }

    /// The heights where the generator's pieces meet, keel and top included, ascending and
    /// distinct.
    pub fn breakpoints(&self) -> Vec<f64> {
        let mut z: Vec<f64> = vec![self.z_bottom()];
        for s in &self.segments {
            let b = s.heights().1;
            if b > z[z.len() - 1] {
                z.push(b);
            }
        }
        z
    }

    /// The hull as a closed panel mesh ([`crate::geometry::mesh::Mesh::revolve`]) of
    /// `n_theta` sectors, each piece of the generator cut into panels at most as long as the
    /// widest ring's are wide (2π r_max / n_theta; spherical zones by equal angles). The
    /// polygon is inscribed: its volume falls short by O((2π/n_theta)²) (a test in
    /// tests/suite/geometry.rs gives the rate).
    pub fn mesh(&self, n_theta: usize) -> Result<crate::geometry::mesh::Mesh> {
        let r_max = self
            .segments
            .iter()
            .map(|s| s.end_radii().0.max(s.end_radii().1))
            .chain(self.segments.iter().map(|s| match *s {
                Segment::Sphere { radius, .. } => radius,
                Segment::Line { .. } => 0.0,
            }))
            .fold(0.0, f64::max);
        let h = std::f64::consts::TAU * r_max / n_theta.max(3) as f64;
        let r0 = self.segments[0].end_radii().0;
        let mut pts: Vec<(f64, f64)> = vec![(r0, self.z_bottom())];
        for s in &self.segments {
            let (z0, z1) = s.heights();
            let (ra, rb) = s.end_radii();
            let inner: Vec<(f64, f64)> = match *s {
                Segment::Line { .. } => {
                    let len = (z1 - z0).hypot(rb - ra);
                    let n = (len / h).ceil().max(1.0) as usize;
                    (1..n)
                        .map(|i| {
                            let u = i as f64 / n as f64;
                            (ra + u * (rb - ra), z0 + u * (z1 - z0))
                        })
                        .collect()
                }
                Segment::Sphere { zc, radius, .. } => {
                    let th = |z: f64| ((z - zc) / radius).clamp(-1.0, 1.0).acos();
                    let (t0, t1) = (th(z0), th(z1));
                    let n = ((t0 - t1).abs() * radius / h).ceil().max(1.0) as usize;
                    (1..n)
                        .map(|i| {
                            let t = t0 + (t1 - t0) * i as f64 / n as f64;
                            (radius * t.sin(), zc + radius * t.cos())
                        })
                        .collect()
                }
            };
            // The ends as the profile gives them: exactly 0 on the axis.
            for p in inner.into_iter().chain(std::iter::once((rb, z1))) {
                if pts.last() != Some(&p) {
                    pts.push(p);
                }
            }
        }
        crate::geometry::mesh::Mesh::revolve(&pts, n_theta)
    }

    /// The segment holding height z with z0 ≤ z < z1 (a disc never: it has no height).
    #[inline]
    fn segment_at(&self, z: f64) -> Option<usize> {
        self.segments.iter().position(|s| {
            let (z0, z1) = s.heights();
            z1 > z0 && z >= z0 && z < z1
        })
    }

    /// Cross-section A(z) = π r(z)², m²: 0 below the keel and at or above the top.
    pub fn area(&self, z: f64) -> f64 {
        match self.segment_at(z) {
            Some(i) => {
                let r = self.segments[i].radius_at(z);
                PI * r * r
            }
            None => 0.0,
        }
    }

    /// V(s) = ∫_{keel}^{s} A(z) dz, the volume below height s, m³ (the whole volume above the top).
    #[inline(always)]
    pub fn volume_below(&self, s: f64) -> f64 {
        if s <= self.z_bottom() {
            return 0.0;
        }
        match self.segment_at(s) {
            Some(i) => self.v_start[i] + self.segments[i].volume_to(s),
            None => self.total_volume(),
        }
    }

    /// (V(s), A(s)) with one segment search.
    #[inline(always)]
    pub fn volume_and_area(&self, s: f64) -> (f64, f64) {
        if s <= self.z_bottom() {
            return (0.0, 0.0);
        }
        match self.segment_at(s) {
            Some(i) => {
                let seg = &self.segments[i];
                let r = seg.radius_at(s);
                (self.v_start[i] + seg.volume_to(s), PI * r * r)
            }
            None => (self.total_volume(), 0.0),
        }
    }

    /// The hull's whole volume, m³.
    #[inline]
    pub fn total_volume(&self) -> f64 {
        let i = self.segments.len() - 1;
        let s = &self.segments[i];
        self.v_start[i] + s.volume_to(s.heights().1)
    }

    /// W(s) = ∫_{keel}^{s} V(z) dz, m⁴ (linear in s above the top).
    pub fn volume_integral(&self, s: f64) -> f64 {
        let zb = self.z_bottom();
        if s <= zb {
            return 0.0;
        }
        match self.segment_at(s) {
            Some(i) => {
                let seg = &self.segments[i];
                let z0 = seg.heights().0;
                self.w_start[i] + self.v_start[i] * (s - z0) + seg.volume_integral_to(s)
            }
            None => {
                let i = self.segments.len() - 1;
                let seg = &self.segments[i];
                let (z0, z1) = seg.heights();
                let w_top =
                    self.w_start[i] + self.v_start[i] * (z1 - z0) + seg.volume_integral_to(z1);
                w_top + self.total_volume() * (s - self.z_top())
            }
        }
    }

    /// The centroid height of the volume below s (the centre of buoyancy), m: z_B = s − W(s)/V(s).
    pub fn centre_of_volume_below(&self, s: f64) -> Option<f64> {
        let v = self.volume_below(s);
        (v > 0.0).then(|| s.min(self.z_top()) - self.volume_integral(s.min(self.z_top())) / v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The volume of the built-in hull below s from the spherical cap and cylinder formulas
    /// (a cap of height h on a sphere of radius R: π h² (3R − h)/3), independent of the code.
    fn builtin_volume_closed_form(s: f64) -> f64 {
        let (r, zc, top) = (4.0, -2.0, 3.0);
        let cap = |h: f64| PI * h * h * (3.0 * r - h) / 3.0;
        if s <= zc - r {
            0.0
        } else if s <= zc {
            cap(s - (zc - r))
        } else {
            cap(r) + PI * r * r * (s.min(top) - zc)
        }
    }

    #[test]
    fn builtin_volume_below_any_height_equals_the_cap_and_cylinder_formulas_to_1e_9() {
        let hull = HullProfile::builtin();
        for i in 0..=200 {
            let s = -7.0 + 11.0 * i as f64 / 200.0;
            let (v, exact) = (hull.volume_below(s), builtin_volume_closed_form(s));
            assert!(
                (v - exact).abs() <= 1e-9 * exact.max(1.0),
                "s = {s}: {v} vs {exact}"
            );
        }
        let total = 2.0 / 3.0 * PI * 64.0 + PI * 16.0 * 5.0;
        assert!((hull.total_volume() - total).abs() < 1e-9 * total);
    }

    #[test]
    fn the_builtin_hull_passes_its_own_checks() {
        let hull = HullProfile::builtin();
        assert_eq!(HullProfile::new(hull.segments().to_vec()).unwrap(), hull);
    }

    #[test]
    fn the_volume_integral_is_the_antiderivative_of_the_volume() {
        // W' = V, checked by a fine trapezoid rule across every piece and beyond the top.
        let hull = HullProfile::builtin();
        let (a, b, n) = (-6.5, 4.5, 110_000);
        let h = (b - a) / n as f64;
        let mut w = 0.0;
        for i in 0..n {
            let z = a + i as f64 * h;
            w += 0.5 * h * (hull.volume_below(z) + hull.volume_below(z + h));
            if (i + 1) % 10_000 == 0 {
                let exact = hull.volume_integral(z + h);
                assert!(
                    (w - exact).abs() < 1e-6 * exact.max(1.0),
                    "{} {w} {exact}",
                    z + h
                );
            }
        }
    }

    #[test]
    fn area_is_the_derivative_of_the_volume_and_vanishes_outside_the_hull() {
        let hull = HullProfile::builtin();
        for z in [-5.9, -4.0, -2.5, -1.0, 0.0, 2.9] {
            let d = 1e-6;
            let slope = (hull.volume_below(z + d) - hull.volume_below(z - d)) / (2.0 * d);
            assert!((slope - hull.area(z)).abs() < 1e-6 * hull.area(z), "{z}");
        }
        assert_eq!(hull.area(-6.1), 0.0);
        assert_eq!(hull.area(3.0), 0.0);
        assert_eq!(hull.breakpoints(), vec![-6.0, -2.0, 3.0]);
        // Centre of buoyancy of a full hemisphere: 3R/8 below its centre.
        let zb = hull.centre_of_volume_below(-2.0).unwrap();
        assert!((zb - (-2.0 - 1.5)).abs() < 1e-12);
    }

    #[test]
    fn a_profile_table_makes_frusta_and_is_checked() {
        // A cone of base radius 2 and height 3 (apex down) under a disc: V = π r² h / 3.
        let cone = HullProfile::from_points(&[(-3.0, 0.0), (0.0, 2.0), (0.0, 0.0)]).unwrap();
        assert!((cone.volume_below(0.0) - PI * 4.0).abs() < 1e-12);
        assert!((cone.volume_below(-1.5) - PI * 4.0 / 8.0).abs() < 1e-12);
        for bad in [
            &[(-3.0, 0.0), (0.0, 2.0)][..],
            &[(-3.0, 0.0), (0.0, 2.0), (-1.0, 0.0)],
            &[(-3.0, 1.0), (0.0, 2.0), (0.0, 0.0)],
            &[(-3.0, 0.0), (0.0, -2.0), (0.0, 0.0)],
            &[(-3.0, 0.0), (f64::NAN, 2.0), (0.0, 0.0)],
        ] {
            let e = HullProfile::from_points(bad).unwrap_err().to_string();
            assert!(e.contains("device.hull.profile"), "{e}");
        }
    }
}

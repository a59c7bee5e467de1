//! A panel mesh of a hull in its body frame, and the hydrostatics of the part below z = 0.
//!
//! ```
//! use wecstudy::geometry::mesh::Mesh;
//! # fn main() -> wecstudy::Result<()> {
//! // A vertical cylinder r = 2 m from z = −3 m to z = +1 m, closed at both ends.
//! let m = Mesh::revolve(&[(0.0, -3.0), (2.0, -3.0), (2.0, 1.0), (0.0, 1.0)], 256)?;
//! let h = m.hydrostatics();
//! let exact = std::f64::consts::PI * 4.0 * 3.0;          // π r² · draft
//! assert!((h.volume / exact - 1.0).abs() < 2e-4);         // inscribed 256-gon
//! assert!((h.centre_of_buoyancy[2] + 1.5).abs() < 1e-12); // half the draft
//! # Ok(()) }
//! ```
//!
//! Frame: metres, z up, z = 0 the still waterline at rest, x along the waves' direction of
//! travel at heading 0. Panels are triangles or quadrilaterals whose vertices run
//! counter-clockwise seen from the water (WAMIT's and the STL convention), so the right-hand
//! normal points out of the body. A quadrilateral need not be planar: every panel is
//! integrated as the fan of triangles (v₀, vᵢ, vᵢ₊₁) — the same split everywhere, so a
//! clipped panel and an unclipped one agree where both are wet.
//!
//! The hydrostatics are integrals over the panels below z = 0 only (panels crossing z = 0
//! clipped there), by the divergence theorem with fields having only a z-component that
//! vanishes at z = 0, so the cut at the waterplane adds nothing and a mesh of the wetted
//! surface alone (as BEM meshes are, open at the waterline) gives the same numbers as a
//! closed one. With n the outward normal of the hull (so n_z = +1 on the waterplane face
//! of the closed displaced volume):
//!
//! - V = ∫ z n_z dS (the field (0, 0, z));
//! - V x_b = ∫ x z n_z dS, V y_b = ∫ y z n_z dS, V z_b = ∫ ½ z² n_z dS;
//! - A_wp = −∫ n_z dS (∮ n_z = 0 over the closed volume, whose waterplane face has n_z = 1),
//!   and its moments A_wp x_f = −∫ x n_z dS, I_yy = −∫ x² n_z dS, I_xx = −∫ y² n_z dS.
//!
//! The integrands are polynomials of degree ≤ 2 on flat triangles, which the rule used
//! ([`TRIANGLE_RULE`], degree 4) integrates exactly: these are the polyhedron's own numbers.
//!
//! Panels lying in the plane z = 0 — the interior "lid" that WAMIT (IRR = 1) and Capytaine
//! add against irregular frequencies — are not hull: they add nothing here (no part is
//! below z = 0) but would be wetted once the body moves; [`Mesh::without_waterplane_panels`]
//! removes them.

use crate::{Error, Result};

/// A point (x, y, z), m.
pub type Point = [f64; 3];

/// Barycentric coordinates and weights (summing to 1) of Dunavant's 6-point rule, exact for
/// polynomials of degree ≤ 4 on a triangle.
pub const TRIANGLE_RULE: [(f64, [f64; 3]); 6] = [
    (
        0.223381589678011,
        [0.108103018168070, 0.445948490915965, 0.445948490915965],
    ),
    (
        0.223381589678011,
        [0.445948490915965, 0.108103018168070, 0.445948490915965],
    ),
    (
        0.223381589678011,
        [0.445948490915965, 0.445948490915965, 0.108103018168070],
    ),
    (
        0.109951743655322,
        [0.816847572980459, 0.091576213509771, 0.091576213509771],
    ),
    (
        0.109951743655322,
        [0.091576213509771, 0.816847572980459, 0.091576213509771],
    ),
    (
        0.109951743655322,
        [0.091576213509771, 0.091576213509771, 0.816847572980459],
    ),
];

/// One panel: 3 or 4 vertex indices.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Panel {
    idx: [usize; 4],
    len: u8,
}

/// A hull's panels in the body frame (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    vertices: Vec<Point>,
    panels: Vec<Panel>,
}

/// The hydrostatics of the part of a mesh below z = 0 (module docs for the integrals).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hydrostatics {
    /// Displaced volume V, m³.
    pub volume: f64,
    /// Centre of buoyancy (x_b, y_b, z_b), m.
    pub centre_of_buoyancy: Point,
    /// Waterplane area A_wp, m².
    pub waterplane_area: f64,
    /// Centre of flotation (x_f, y_f) of the waterplane, m.
    pub centre_of_flotation: [f64; 2],
    /// Second moments of the waterplane about the x and y axes through the origin,
    /// I_xx = ∫ y² dA and I_yy = ∫ x² dA, m⁴.
    pub waterplane_inertia: [f64; 2],
    /// Wetted area (the hull below z = 0), m².
    pub wetted_area: f64,
}

fn sub(a: Point, b: Point) -> Point {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: Point, b: Point) -> Point {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(a: Point) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// The area vector ½ (b − a) × (c − a) of triangle (a, b, c): its normal times its area.
pub fn area_vector(t: &[Point; 3]) -> Point {
    let c = cross(sub(t[1], t[0]), sub(t[2], t[0]));
    [0.5 * c[0], 0.5 * c[1], 0.5 * c[2]]
}

/// The point of barycentric coordinates `l` in triangle `t`.
pub fn barycentric(t: &[Point; 3], l: &[f64; 3]) -> Point {
    std::array::from_fn(|i| l[0] * t[0][i] + l[1] * t[1][i] + l[2] * t[2][i])
}

/// Calls `f` with the part of triangle `t` where the (linearly interpolated) height `h` is
/// ≤ 0, as 0, 1 or 2 triangles: Sutherland–Hodgman against the one plane h = 0. A triangle
/// with no vertex strictly below (h < 0 nowhere) gives nothing.
pub fn clip_below(t: &[Point; 3], h: &[f64; 3], f: &mut impl FnMut(&[Point; 3])) {
    if h.iter().all(|&x| x <= 0.0) {
        if h.iter().any(|&x| x < 0.0) {
            f(t);
        }
        return;
    }
    if h.iter().all(|&x| x >= 0.0) {
        return;
    }
    let mut out = [[0.0; 3]; 4];
    let mut n = 0;
    for i in 0..3 {
        let j = (i + 1) % 3;
        let (a, b, ha, hb) = (t[i], t[j], h[i], h[j]);
        if ha <= 0.0 {
            out[n] = a;
            n += 1;
        }
        if (ha < 0.0 && hb > 0.0) || (ha > 0.0 && hb < 0.0) {
            let s = ha / (ha - hb);
            out[n] = std::array::from_fn(|k| a[k] + s * (b[k] - a[k]));
            n += 1;
        }
    }
    if n >= 3 {
        f(&[out[0], out[1], out[2]]);
    }
    if n == 4 {
        f(&[out[0], out[2], out[3]]);
    }
}

impl Mesh {
    /// A mesh from its vertices and panels (3 or 4 vertex indices each, 0-based). Repeated
    /// consecutive vertices (a triangle written as a quadrilateral, as GDF files do) are
    /// collapsed; a panel left with fewer than 3 distinct vertices has no area and is dropped.
    /// Errors name the panel (1-based) with an index out of range or a count other than 3, 4.
    pub fn new(vertices: Vec<Point>, panels: &[Vec<usize>]) -> Result<Mesh> {
        if let Some(i) = vertices
            .iter()
            .position(|v| v.iter().any(|x| !x.is_finite()))
        {
            return Err(Error::invalid(
                "mesh",
                format!("vertex {} is not finite: {:?}", i + 1, vertices[i]),
            ));
        }
        let mut out = Vec::with_capacity(panels.len());
        for (p, ids) in panels.iter().enumerate() {
            if !(3..=4).contains(&ids.len()) {
                return Err(Error::invalid(
                    "mesh",
                    format!(
                        "panel {} has {} vertices (3 or 4 expected)",
                        p + 1,
                        ids.len()
                    ),
                ));
            }
            if let Some(&i) = ids.iter().find(|&&i| i >= vertices.len()) {
                return Err(Error::invalid(
                    "mesh",
                    format!(
                        "panel {} names vertex {} of {}",
                        p + 1,
                        i + 1,
                        vertices.len()
                    ),
                ));
            }
            let mut idx = [0usize; 4];
            let mut len = 0usize;
            for (k, &i) in ids.iter().enumerate() {
                let prev = ids[(k + ids.len() - 1) % ids.len()];
                if vertices[i] != vertices[prev] {
                    idx[len] = i;
                    len += 1;
                }
            }
            if len >= 3 {
                out.push(Panel {
                    idx,
                    len: len as u8,
                });
            }
        }
        Ok(Mesh {
            vertices,
            panels: out,
        })
    }

    /// The surface of revolution about the z axis of the polyline `points` = (r, z), m, from
    /// the keel to the top, in `n_theta` equal sectors. A point with r = 0 is one vertex on
    /// the axis (so a profile starting and ending at r = 0 is closed); the others make rings
    /// of `n_theta` vertices at θ = 2π j / n_theta, joined by planar quadrilaterals
    /// (triangles at the axis). Normals point away from the region the profile encloses
    /// with the axis when it runs keel → top along the outside.
    pub fn revolve(points: &[(f64, f64)], n_theta: usize) -> Result<Mesh> {
        if points.len() < 2 {
            return Err(Error::invalid("profile", "needs at least 2 points"));
        }
        if n_theta < 3 {
            return Err(Error::invalid(
                "n_theta",
                format!("{n_theta} sectors: at least 3"),
            ));
        }
        for (i, &(r, z)) in points.iter().enumerate() {
            if !(r.is_finite() && z.is_finite() && r >= 0.0) {
                return Err(Error::invalid(
                    "profile",
                    format!("point {} = ({r}, {z}) needs r ≥ 0, both finite", i + 1),
                ));
            }
            if i > 0 && points[i - 1] == (r, z) {
                return Err(Error::invalid(
                    "profile",
                    format!("points {} and {} coincide", i, i + 1),
                ));
            }
        }
        let mut vertices = Vec::new();
        // First vertex of each point's ring (one vertex for a point on the axis).
        let mut first = Vec::with_capacity(points.len());
        for &(r, z) in points {
            first.push(vertices.len());
            if r == 0.0 {
                vertices.push([0.0, 0.0, z]);
            } else {
                for j in 0..n_theta {
                    let th = std::f64::consts::TAU * j as f64 / n_theta as f64;
                    vertices.push([r * th.cos(), r * th.sin(), z]);
                }
            }
        }
        let at = |i: usize, j: usize| {
            if points[i].0 == 0.0 {
                first[i]
            } else {
                first[i] + j % n_theta
            }
        };
        let mut panels = Vec::new();
        for i in 0..points.len() - 1 {
            let (ra, rb) = (points[i].0, points[i + 1].0);
            for j in 0..n_theta {
                // a_j, a_{j+1}, b_{j+1}, b_j: (e_θ) × (along the profile) points outwards.
                let ids = match (ra == 0.0, rb == 0.0) {
                    (true, true) => continue,
                    (true, false) => vec![at(i, j), at(i + 1, j + 1), at(i + 1, j)],
                    (false, true) => vec![at(i, j), at(i, j + 1), at(i + 1, j)],
                    (false, false) => vec![at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j)],
                };
                panels.push(ids);
            }
        }
        Mesh::new(vertices, &panels)
    }

    /// The vertices, m.
    pub fn vertices(&self) -> &[Point] {
        &self.vertices
    }

    /// Number of panels.
    pub fn n_panels(&self) -> usize {
        self.panels.len()
    }

    /// The vertex indices of panel `i` (3 or 4).
    pub fn panel(&self, i: usize) -> &[usize] {
        let p = &self.panels[i];
        &p.idx[..p.len as usize]
    }

    /// Calls `f` with each fan triangle (v₀, vᵢ, vᵢ₊₁) of each panel, taking vertex positions
    /// from `positions` (the mesh's own, or moved ones, one per vertex) together with the
    /// matching entries of `heights`.
    pub fn for_each_triangle(
        &self,
        positions: &[Point],
        heights: &[f64],
        mut f: impl FnMut(&[Point; 3], &[f64; 3]),
    ) {
        for p in &self.panels {
            let i0 = p.idx[0];
            for k in 1..p.len as usize - 1 {
                let (i1, i2) = (p.idx[k], p.idx[k + 1]);
                f(
                    &[positions[i0], positions[i1], positions[i2]],
                    &[heights[i0], heights[i1], heights[i2]],
                );
            }
        }
    }

    /// Calls `f` with the triangles of the part of the mesh where the height, given per
    /// vertex by `heights` and interpolated linearly, is ≤ 0 (see [`clip_below`]).
    pub fn for_each_wet_triangle(
        &self,
        positions: &[Point],
        heights: &[f64],
        mut f: impl FnMut(&[Point; 3]),
    ) {
        self.for_each_triangle(positions, heights, |t, h| clip_below(t, h, &mut f));
    }

    /// The mesh moved by `d`, m.
    pub fn translated(&self, d: Point) -> Mesh {
        Mesh {
            vertices: self
                .vertices
                .iter()
                .map(|v| [v[0] + d[0], v[1] + d[1], v[2] + d[2]])
                .collect(),
            panels: self.panels.clone(),
        }
    }

    /// The mesh together with its mirror image in the plane x_axis = 0 (`axis` 0: x = 0,
    /// 1: y = 0), the mirrored panels' vertex order reversed so that normals stay outward —
    /// how a file that stores half a symmetric body is completed.
    pub fn with_mirror(&self, axis: usize) -> Mesh {
        let n = self.vertices.len();
        let mut vertices = self.vertices.clone();
        vertices.extend(self.vertices.iter().map(|v| {
            let mut w = *v;
            w[axis] = -w[axis];
            w
        }));
        let mut panels = self.panels.clone();
        panels.extend(self.panels.iter().map(|p| {
            let len = p.len as usize;
            let mut idx = [0; 4];
            for (k, slot) in idx.iter_mut().take(len).enumerate() {
                *slot = p.idx[len - 1 - k] + n;
            }
            Panel { idx, len: p.len }
        }));
        Mesh { vertices, panels }
    }

    /// The mesh without its panels lying in the plane z = 0 (every vertex within `tol` m of
    /// it: an interior lid), and how many were removed.
    pub fn without_waterplane_panels(&self, tol: f64) -> (Mesh, usize) {
        let keep: Vec<Panel> = self
            .panels
            .iter()
            .filter(|p| {
                p.idx[..p.len as usize]
                    .iter()
                    .any(|&i| self.vertices[i][2].abs() > tol)
            })
            .copied()
            .collect();
        let removed = self.panels.len() - keep.len();
        (
            Mesh {
                vertices: self.vertices.clone(),
                panels: keep,
            },
            removed,
        )
    }

    /// The volume enclosed by a closed mesh, m³: Σ over fan triangles of the signed
    /// tetrahedra (1/6) a · (b × c) with the origin — a formula independent of the
    /// waterplane integrals, for checking them (meaningless for an open mesh).
    pub fn enclosed_volume(&self) -> f64 {
        let mut v = 0.0;
        self.for_each_triangle(&self.vertices, &vec![0.0; self.vertices.len()], |t, _| {
            let c = cross(t[1], t[2]);
            v += (t[0][0] * c[0] + t[0][1] * c[1] + t[0][2] * c[2]) / 6.0;
        });
        v
    }

    /// Total area of the panels, m².
    pub fn area(&self) -> f64 {
        let mut a = 0.0;
        self.for_each_triangle(&self.vertices, &vec![0.0; self.vertices.len()], |t, _| {
            a += norm(area_vector(t));
        });
        a
    }

    /// The hydrostatics of the part below z = 0 (module docs).
    pub fn hydrostatics(&self) -> Hydrostatics {
        let heights: Vec<f64> = self.vertices.iter().map(|v| v[2]).collect();
        // V, V x_b, V y_b, V z_b, −A_wp, −A x_f, −A y_f, −I_xx, −I_yy, wetted area.
        let mut s = [0.0; 10];
        self.for_each_wet_triangle(&self.vertices, &heights, |t| {
            let a = area_vector(t);
            s[9] += norm(a);
            for (w, l) in &TRIANGLE_RULE {
                let [x, y, z] = barycentric(t, l);
                let wn = w * a[2];
                s[0] += wn * z;
                s[1] += wn * x * z;
                s[2] += wn * y * z;
                s[3] += wn * 0.5 * z * z;
                s[4] += wn;
                s[5] += wn * x;
                s[6] += wn * y;
                s[7] += wn * y * y;
                s[8] += wn * x * x;
            }
        });
        let v = s[0];
        let awp = -s[4];
        let div = |a: f64, b: f64| if b != 0.0 { a / b } else { 0.0 };
        Hydrostatics {
            volume: v,
            centre_of_buoyancy: [div(s[1], v), div(s[2], v), div(s[3], v)],
            waterplane_area: awp,
            centre_of_flotation: [div(-s[5], awp), div(-s[6], awp)],
            waterplane_inertia: [-s[7], -s[8]],
            wetted_area: s[9],
        }
    }

    /// Displaced volume below z = 0, m³ ([`Mesh::hydrostatics`]).
    pub fn volume(&self) -> f64 {
        self.hydrostatics().volume
    }

    /// Waterplane area at z = 0, m².
    pub fn waterplane_area(&self) -> f64 {
        self.hydrostatics().waterplane_area
    }

    /// Centre of buoyancy of the part below z = 0, m.
    pub fn centre_of_buoyancy(&self) -> Point {
        self.hydrostatics().centre_of_buoyancy
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// A closed sphere of radius r centred at (0, 0, zc): `n_lat` meridian segments.
    fn sphere(r: f64, zc: f64, n_lat: usize, n_theta: usize) -> Mesh {
        let pts: Vec<(f64, f64)> = (0..=n_lat)
            .map(|i| {
                let phi = PI * i as f64 / n_lat as f64;
                let rr = if i == 0 || i == n_lat {
                    0.0
                } else {
                    r * phi.sin()
                };
                (rr, zc - r * phi.cos())
            })
            .collect();
        Mesh::revolve(&pts, n_theta).unwrap()
    }

    #[test]
    fn revolved_normals_point_outwards() {
        let m = sphere(3.0, -10.0, 24, 32);
        assert!(m.enclosed_volume() > 0.0);
        // Each panel's normal points away from the centre.
        for i in 0..m.n_panels() {
            let p = m.panel(i);
            let t = [m.vertices[p[0]], m.vertices[p[1]], m.vertices[p[2]]];
            let a = area_vector(&t);
            let c = barycentric(&t, &[1.0 / 3.0; 3]);
            let d = sub(c, [0.0, 0.0, -10.0]);
            assert!(a[0] * d[0] + a[1] * d[1] + a[2] * d[2] > 0.0, "panel {i}");
        }
    }

    #[test]
    fn a_submerged_closed_mesh_has_the_same_volume_by_both_formulas() {
        let m = sphere(3.0, -10.0, 24, 32);
        let h = m.hydrostatics();
        assert!((h.volume - m.enclosed_volume()).abs() < 1e-12 * h.volume);
        assert!(h.waterplane_area.abs() < 1e-12);
        assert!((h.centre_of_buoyancy[2] + 10.0).abs() < 1e-12);
        assert!((h.wetted_area - m.area()).abs() < 1e-9 * h.wetted_area);
    }

    #[test]
    fn the_open_wetted_surface_gives_the_closed_hulls_hydrostatics() {
        // Cylinder r = 2, draft 3, freeboard 1: closed, and cut at the waterline (open).
        let closed = Mesh::revolve(&[(0.0, -3.0), (2.0, -3.0), (2.0, 1.0), (0.0, 1.0)], 64)
            .unwrap()
            .hydrostatics();
        let open = Mesh::revolve(&[(0.0, -3.0), (2.0, -3.0), (2.0, 0.0)], 64)
            .unwrap()
            .hydrostatics();
        // The inscribed 64-gon's area (n/2) r² sin(2π/n), exactly, both ways.
        let n = 64.0;
        let a_poly = 0.5 * n * 4.0 * (2.0 * PI / n).sin();
        for h in [closed, open] {
            assert!((h.waterplane_area - a_poly).abs() < 1e-12 * a_poly);
            assert!((h.volume - 3.0 * a_poly).abs() < 1e-12 * h.volume);
            assert!((h.centre_of_buoyancy[2] + 1.5).abs() < 1e-12);
            assert!(h.centre_of_flotation[0].abs() < 1e-12);
        }
        assert!((closed.wetted_area - open.wetted_area).abs() < 1e-9);
    }

    #[test]
    fn sphere_hydrostatics_converge_to_the_closed_forms_at_second_order() {
        // A sphere r = 5 centred on the waterline: V = (2/3)π r³, A_wp = π r², z_b = −3r/8,
        // I_yy = π r⁴/4. The error of the inscribed mesh falls as h²: ×¼ per doubling.
        let r: f64 = 5.0;
        let exact = [
            2.0 / 3.0 * PI * r.powi(3),
            PI * r * r,
            -3.0 * r / 8.0,
            PI * r.powi(4) / 4.0,
        ];
        let mut prev: Option<[f64; 4]> = None;
        for n in [16, 32, 64, 128] {
            let h = sphere(r, 0.0, n, 2 * n).hydrostatics();
            let got = [
                h.volume,
                h.waterplane_area,
                h.centre_of_buoyancy[2],
                h.waterplane_inertia[1],
            ];
            let err: [f64; 4] = std::array::from_fn(|i| (got[i] / exact[i] - 1.0).abs());
            if let Some(p) = prev {
                for i in 0..4 {
                    let ratio = p[i] / err[i];
                    assert!(
                        (3.6..4.4).contains(&ratio),
                        "quantity {i}, n = {n}: ratio {ratio}"
                    );
                }
            }
            prev = Some(err);
        }
        assert!(prev.unwrap()[0] < 1e-3);
    }

    #[test]
    fn clipping_keeps_the_part_below_exactly() {
        // A vertical unit right triangle cut at its mid-height keeps 3/4 of its area.
        let t = [[0.0, 0.0, -1.0], [1.0, 0.0, -1.0], [0.0, 0.0, 1.0]];
        let h = [-1.0, -1.0, 1.0];
        let mut area = 0.0;
        let mut count = 0;
        clip_below(&t, &h, &mut |p| {
            area += norm(area_vector(p));
            count += 1;
        });
        assert_eq!(count, 2);
        assert!((area - 0.75).abs() < 1e-15);
        let mut n = 0;
        clip_below(&t, &[0.0, 0.0, 0.0], &mut |_| n += 1);
        clip_below(&t, &[0.0, 1.0, 2.0], &mut |_| n += 1);
        assert_eq!(n, 0);
    }

    #[test]
    fn mirroring_doubles_a_half_mesh_with_outward_normals() {
        let full = sphere(2.0, -5.0, 12, 16);
        // The half with y ≥ 0 (rings of 16 from θ = 0: sectors 0..8).
        let half: Vec<Vec<usize>> = (0..full.n_panels())
            .filter(|&i| {
                let p = full.panel(i);
                p.iter().all(|&k| full.vertices[k][1] >= -1e-12)
            })
            .map(|i| full.panel(i).to_vec())
            .collect();
        let half = Mesh::new(full.vertices.clone(), &half).unwrap();
        let whole = half.with_mirror(1);
        assert!((whole.enclosed_volume() - full.enclosed_volume()).abs() < 1e-12);
        assert!((whole.volume() - full.volume()).abs() < 1e-12);
    }

    #[test]
    fn lids_are_removed_and_degenerate_panels_dropped() {
        let v = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 0.0, -1.0],
        ];
        let m = Mesh::new(v, &[vec![0, 1, 2, 2], vec![0, 1, 3], vec![0, 0, 1]]).unwrap();
        assert_eq!(m.n_panels(), 2);
        assert_eq!(m.panel(0).len(), 3);
        let (m, removed) = m.without_waterplane_panels(1e-9);
        assert_eq!((m.n_panels(), removed), (1, 1));
        let e = Mesh::new(vec![[0.0; 3]], &[vec![0, 1, 2]]).unwrap_err();
        assert!(e.to_string().contains("panel 1"), "{e}");
        let e = Mesh::revolve(&[(0.0, 0.0), (-1.0, 1.0)], 8).unwrap_err();
        assert!(e.to_string().contains("profile"), "{e}");
    }
}

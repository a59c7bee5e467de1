//! The reference ("panel") integration of a pressure field over a hull's instantaneous
//! wetted surface — nonlinear hydrostatics and Froude–Krylov loads (issue 24) — and the
//! linear Froude–Krylov force on the mean wetted surface.
//!
//! ```
//! use wecstudy::geometry::mesh::Mesh;
//! use wecstudy::geometry::panel::{PanelIntegrator, Pose};
//! use wecstudy::waves::field::IncidentWave;
//! use wecstudy::waves::{Ramp, WaveComponents};
//! # fn main() -> wecstudy::Result<()> {
//! let hull = Mesh::revolve(&[(0.0, -3.0), (2.0, -3.0), (2.0, 1.0), (0.0, 1.0)], 64)?;
//! let c = WaveComponents { omega: vec![0.9], amplitude: vec![0.5], phase: vec![0.0] };
//! let sea = IncidentWave::new(&c, 0.0, None, 1025.0, 9.81, Ramp::default())?;
//! let mut p = PanelIntegrator::new(hull, -1.0);             // pitch about (0, 0, −1)
//! let pose = Pose { surge: 0.1, heave: -0.2, pitch: 0.05 };
//! let l = p.loads(&pose, &sea, 3.0);                        // no allocation
//! println!("F = {:?} N, M = {:?} N·m", l.force, l.moment);
//! # Ok(()) }
//! ```
//!
//! **Pose.** The body frame's point (0, 0, z_ref) is the reference point; a pose (surge x,
//! heave z, pitch θ) puts body point b at X = (x, 0, z_ref + z) + R_y(θ) (b − (0, 0, z_ref)),
//! R_y the right-handed rotation about +y — the crate's DOF 5 ([`crate::hydro::Dof::Pitch`]),
//! WAMIT's mode 5: a positive pitch puts the bow (+x) down. Forces and moments are in the
//! earth frame, moments about the displaced reference point (x, 0, z_ref + z).
//!
//! **Loads.** F = −∫ p n dS and M = ∫ (X − X_ref) × (−p n) dS over the wetted part of the
//! hull, the part below the local incident surface η(x, y, t): each fan triangle of each
//! panel is clipped where the signed height z − η, known at its vertices and interpolated
//! linearly, changes sign ([`super::mesh::clip_below`]); what is below is integrated with
//! the 6-point rule [`super::mesh::TRIANGLE_RULE`]; what is above is dropped. With the
//! pressure of [`IncidentWave`] this is the nonlinear hydrostatic + Froude–Krylov load
//! (the incident pressure on the exact wetted surface); with [`StillWater`] the nonlinear
//! hydrostatics alone.
//!
//! **Linear FK.** [`linear_froude_krylov`]: F̂ⱼ = −∫_{S₀} p̂ Nⱼ dS on the mean wetted surface
//! S₀ (z ≤ 0), with p̂ = ρ g Z(z) e^{−ik(x cos β + y sin β)} per metre of amplitude — so that
//! Re(F̂ e^{iωt}) is the force in η(0, 0, t) = cos ωt, the crate's e^{+iωt} convention of
//! [`crate::hydro::HydroData::excitation`] — and N = (n, (X − X_ref) × n).

use num_complex::Complex64;

use super::mesh::{Mesh, Point, TRIANGLE_RULE, area_vector, barycentric};
use crate::waves::field::{IncidentWave, vertical_profile};
use crate::{Error, Result};

/// A pressure field in the earth frame (z up, z = 0 the still water level).
pub trait PressureField {
    /// The free-surface elevation η at (x, y) at time t, m.
    fn elevation(&self, x: f64, y: f64, t: f64) -> f64;
    /// The gauge pressure at (x, y, z) at time t, Pa (0 above the surface).
    fn pressure(&self, x: f64, y: f64, z: f64, t: f64) -> f64;
}

impl PressureField for IncidentWave {
    fn elevation(&self, x: f64, y: f64, t: f64) -> f64 {
        IncidentWave::elevation(self, x, y, t)
    }
    fn pressure(&self, x: f64, y: f64, z: f64, t: f64) -> f64 {
        IncidentWave::pressure(self, x, y, z, t)
    }
}

/// Water at rest: η = 0, p = −ρ g z below z = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StillWater {
    /// Density, kg/m³.
    pub rho: f64,
    /// Gravity, m/s².
    pub g: f64,
}

impl PressureField for StillWater {
    fn elevation(&self, _x: f64, _y: f64, _t: f64) -> f64 {
        0.0
    }
    fn pressure(&self, _x: f64, _y: f64, z: f64, _t: f64) -> f64 {
        if z < 0.0 { -self.rho * self.g * z } else { 0.0 }
    }
}

/// A rigid-body pose in the x–z plane (module docs for the convention).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose {
    /// Surge of the reference point, m.
    pub surge: f64,
    /// Heave of the reference point, m.
    pub heave: f64,
    /// Pitch about +y through the reference point, rad (positive: bow down).
    pub pitch: f64,
}

impl Pose {
    /// The earth-frame position of body point `b`, for the reference point (0, 0, `z_ref`).
    pub fn place(&self, z_ref: f64, b: Point) -> Point {
        let (s, c) = self.pitch.sin_cos();
        let (x, z) = (b[0], b[2] - z_ref);
        [
            self.surge + c * x + s * z,
            b[1],
            z_ref + self.heave - s * x + c * z,
        ]
    }
}

/// A force and a moment, N and N·m, earth frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads {
    /// (Fx, Fy, Fz), N.
    pub force: [f64; 3],
    /// (Mx, My, Mz) about the displaced reference point, N·m.
    pub moment: [f64; 3],
}

/// Integrates pressure fields over a mesh in any pose; holds the scratch buffers so that
/// [`PanelIntegrator::loads`] allocates nothing.
#[derive(Debug, Clone)]
pub struct PanelIntegrator {
    mesh: Mesh,
    z_ref: f64,
    placed: Vec<Point>,
    heights: Vec<f64>,
}

impl PanelIntegrator {
    /// For `mesh` (body frame) with its reference point at body (0, 0, `z_ref`).
    pub fn new(mesh: Mesh, z_ref: f64) -> PanelIntegrator {
        let n = mesh.vertices().len();
        PanelIntegrator {
            mesh,
            z_ref,
            placed: vec![[0.0; 3]; n],
            heights: vec![0.0; n],
        }
    }

    /// The mesh.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// −∫ p n dS and its moment over the part of the hull in `pose` below the surface of
    /// `field` at time `t` (module docs).
    pub fn loads(&mut self, pose: &Pose, field: &impl PressureField, t: f64) -> Loads {
        for (i, v) in self.mesh.vertices().iter().enumerate() {
            let x = pose.place(self.z_ref, *v);
            self.placed[i] = x;
            self.heights[i] = x[2] - field.elevation(x[0], x[1], t);
        }
        let r0 = [pose.surge, 0.0, self.z_ref + pose.heave];
        let mut out = Loads::default();
        self.mesh
            .for_each_wet_triangle(&self.placed, &self.heights, |tri| {
                let a = area_vector(tri);
                for (w, l) in &TRIANGLE_RULE {
                    let x = barycentric(tri, l);
                    let p = field.pressure(x[0], x[1], x[2], t);
                    let f = [-p * w * a[0], -p * w * a[1], -p * w * a[2]];
                    let r = [x[0] - r0[0], x[1] - r0[1], x[2] - r0[2]];
                    for (acc, fk) in out.force.iter_mut().zip(f) {
                        *acc += fk;
                    }
                    out.moment[0] += r[1] * f[2] - r[2] * f[1];
                    out.moment[1] += r[2] * f[0] - r[0] * f[2];
                    out.moment[2] += r[0] * f[1] - r[1] * f[0];
                }
            });
        out
    }
}

/// The complex amplitude of the Froude–Krylov force and moment (surge … yaw, moments about
/// `reference`) on the mean wetted surface (z ≤ 0) of `mesh` at rest, per metre of wave
/// amplitude, for waves of wave number `k` rad/m travelling towards heading `heading` rad,
/// in `depth` m (`None`: deep water), in the e^{+iωt} convention (module docs). N, N·m.
pub fn linear_froude_krylov(
    mesh: &Mesh,
    k: f64,
    heading: f64,
    depth: Option<f64>,
    rho: f64,
    g: f64,
    reference: Point,
) -> Result<[Complex64; 6]> {
    for (field, v) in [("k", k), ("rho", rho), ("g", g)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::invalid(field, format!("{v} must be finite and > 0")));
        }
    }
    if !heading.is_finite() || reference.iter().any(|x| !x.is_finite()) {
        return Err(Error::invalid(
            "heading",
            "the heading and the reference point must be finite",
        ));
    }
    let depth = match depth {
        Some(h) if h.is_infinite() && h > 0.0 => None,
        Some(h) if !(h.is_finite() && h > 0.0) => {
            return Err(Error::invalid("depth", format!("{h} m must be > 0")));
        }
        d => d,
    };
    let (kx, ky) = (k * heading.cos(), k * heading.sin());
    let heights: Vec<f64> = mesh.vertices().iter().map(|v| v[2]).collect();
    let mut f = [Complex64::new(0.0, 0.0); 6];
    mesh.for_each_wet_triangle(mesh.vertices(), &heights, |tri| {
        let a = area_vector(tri);
        for (w, l) in &TRIANGLE_RULE {
            let x = barycentric(tri, l);
            let zs = match depth {
                Some(h) => x[2].max(-h),
                None => x[2],
            };
            let p = rho * g * vertical_profile(k, zs, depth);
            let ph = Complex64::from_polar(p * w, -(kx * x[0] + ky * x[1]));
            let r = [
                x[0] - reference[0],
                x[1] - reference[1],
                x[2] - reference[2],
            ];
            let n = [
                a[0],
                a[1],
                a[2],
                r[1] * a[2] - r[2] * a[1],
                r[2] * a[0] - r[0] * a[2],
                r[0] * a[1] - r[1] * a[0],
            ];
            for (fj, nj) in f.iter_mut().zip(n) {
                *fj -= ph * nj;
            }
        }
    });
    Ok(f)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::waves::{Ramp, WaveComponents};
    use std::f64::consts::{PI, TAU};

    const RHO: f64 = 1025.0;
    const G: f64 = 9.81;
    const WATER: StillWater = StillWater { rho: RHO, g: G };

    fn sphere(r: f64, n_lat: usize, n_theta: usize) -> Mesh {
        let pts: Vec<(f64, f64)> = (0..=n_lat)
            .map(|i| {
                let phi = PI * i as f64 / n_lat as f64;
                let rr = if i == 0 || i == n_lat {
                    0.0
                } else {
                    r * phi.sin()
                };
                (rr, -r * phi.cos())
            })
            .collect();
        Mesh::revolve(&pts, n_theta).unwrap()
    }

    fn cylinder(r: f64, draft: f64, freeboard: f64, n_theta: usize, n_z: usize) -> Mesh {
        let mut pts = vec![(0.0, -draft)];
        for i in 0..=n_z {
            pts.push((r, -draft + (draft + freeboard) * i as f64 / n_z as f64));
        }
        pts.push((0.0, freeboard));
        Mesh::revolve(&pts, n_theta).unwrap()
    }

    /// J₁(x) by its power series (|x| ≲ 10).
    fn bessel_j1(x: f64) -> f64 {
        let mut term = 0.5 * x;
        let mut sum = term;
        for m in 1..60 {
            term *= -(0.25 * x * x) / (m as f64 * (m + 1) as f64);
            sum += term;
        }
        sum
    }

    #[test]
    fn a_submerged_closed_body_in_still_water_feels_its_buoyancy_only() {
        let m = sphere(2.0, 24, 48);
        let v = m.enclosed_volume();
        let mut p = PanelIntegrator::new(m, 0.0);
        for pose in [
            Pose {
                surge: 0.0,
                heave: -10.0,
                pitch: 0.0,
            },
            Pose {
                surge: 3.0,
                heave: -7.0,
                pitch: 0.4,
            },
        ] {
            let l = p.loads(&pose, &WATER, 0.0);
            assert!((l.force[2] / (RHO * G * v) - 1.0).abs() < 1e-12, "{l:?}");
            assert!(l.force[0].abs() < 1e-9 * l.force[2], "{l:?}");
            assert!(l.force[1].abs() < 1e-9 * l.force[2], "{l:?}");
            // The buoyancy acts through the centroid, the sphere's centre = the reference point.
            assert!(
                l.moment.iter().all(|m| m.abs() < 1e-9 * l.force[2]),
                "{l:?}"
            );
        }
    }

    #[test]
    fn floating_at_rest_the_lift_is_rho_g_times_the_meshs_displaced_volume() {
        let m = cylinder(2.0, 3.0, 1.0, 64, 4);
        let h = m.hydrostatics();
        let mut p = PanelIntegrator::new(m, -1.0);
        let l = p.loads(&Pose::default(), &WATER, 0.0);
        assert!((l.force[2] / (RHO * G * h.volume) - 1.0).abs() < 1e-12);
        assert!(l.force[0].abs() < 1e-9 * l.force[2] && l.moment[1].abs() < 1e-9 * l.force[2]);
    }

    #[test]
    fn a_small_pitch_gives_the_linear_restoring_moment_of_the_waterplane() {
        // About (0, 0, z_ref): M_y = −ρ g (I_yy + V (z_b − z_ref)) θ + O(θ³), the pressure
        // part of C55 (the waterline on vertical walls, so the linearisation is exact).
        let m = cylinder(2.0, 3.0, 1.0, 64, 4);
        let h = m.hydrostatics();
        for z_ref in [0.0, -2.5] {
            let mut p = PanelIntegrator::new(m.clone(), z_ref);
            let th = 1e-3;
            let l = p.loads(
                &Pose {
                    surge: 0.0,
                    heave: 0.0,
                    pitch: th,
                },
                &WATER,
                0.0,
            );
            let c55 =
                RHO * G * (h.waterplane_inertia[1] + h.volume * (h.centre_of_buoyancy[2] - z_ref));
            assert!(
                (l.moment[1] / (-c55 * th) - 1.0).abs() < 1e-5,
                "z_ref {z_ref}: {l:?} vs {c55}"
            );
            // Positive pitch lowers the bow: the volume is unchanged to first order.
            assert!((l.force[2] / (RHO * G * h.volume) - 1.0).abs() < 1e-5);
        }
    }

    /// A regular wave of amplitude `a` and frequency `w`, deep water, heading 0.
    fn wave(a: f64, w: f64) -> IncidentWave {
        let c = WaveComponents {
            omega: vec![w],
            amplitude: vec![a],
            phase: vec![0.0],
        };
        IncidentWave::new(&c, 0.0, None, RHO, G, Ramp::default()).unwrap()
    }

    #[test]
    fn a_small_wave_on_a_vertical_cylinder_gives_the_flat_bottoms_closed_form_heave_force() {
        // F₃ = ρ g a e^{−k d} · 2π R J₁(kR)/k (the walls have n_z = 0), 1st harmonic of the
        // panel integral over one period, a = 1 cm: nonlinear terms are O((ka)²) ≈ 1e−6.
        let (r, d, a, w) = (2.0, 3.0, 0.01, 1.2);
        let k = w * w / G;
        let exact = RHO * G * a * (-k * d).exp() * TAU * r * bessel_j1(k * r) / k;
        let m = cylinder(r, d, 1.0, 256, 4);
        let v = m.hydrostatics().volume;
        let mut p = PanelIntegrator::new(m, 0.0);
        let sea = wave(a, w);
        let n = 32;
        let (mut c, mut s) = (0.0, 0.0);
        for i in 0..n {
            let ph = TAU * i as f64 / n as f64;
            let fz = p.loads(&Pose::default(), &sea, ph / w).force[2] - RHO * G * v;
            c += 2.0 / n as f64 * fz * ph.cos();
            s += 2.0 / n as f64 * fz * ph.sin();
        }
        println!("cylinder heave FK, 1 cm wave: {c:.6e} + {s:.1e} i N vs {exact:.6e} N");
        // In phase with the crest at the body's axis; the 256-gon's disk is 1e−4 short.
        assert!((c / exact - 1.0).abs() < 3e-4, "{c} vs {exact}");
        assert!(s.abs() < 1e-6 * exact, "{s}");
    }

    #[test]
    fn linear_fk_on_a_vertical_cylinder_is_the_closed_form_in_heave_and_surge() {
        let (r, d) = (2.0, 3.0);
        let m = cylinder(r, d, 1.0, 256, 32);
        for w in [0.5, 1.2, 2.0] {
            let k = w * w / G;
            let j1 = bessel_j1(k * r);
            let f = linear_froude_krylov(&m, k, 0.0, None, RHO, G, [0.0; 3]).unwrap();
            let f3 = RHO * G * (-k * d).exp() * TAU * r * j1 / k;
            // Surge: −ρ g ∫ e^{kz} dz ∮ e^{−ikR cos θ} cos θ R dθ = 2π i ρ g R J₁(kR)(1 − e^{−kd})/k.
            let f1 = Complex64::new(0.0, TAU * RHO * G * r * j1 * (1.0 - (-k * d).exp()) / k);
            println!(
                "ω {w}: heave {:.3e} rel, surge {:.3e} rel",
                (f[2] - f3).norm() / f3.abs(),
                (f[0] - f1).norm() / f1.norm()
            );
            assert!(
                (f[2] - f3).norm() < 3e-4 * f3.abs(),
                "ω {w}: {} vs {f3}",
                f[2]
            );
            // The walls' 32 panels in z carry the e^{kz} profile at O(Δz²).
            assert!(
                (f[0] - f1).norm() < 1e-3 * f1.norm(),
                "ω {w}: {} vs {f1}",
                f[0]
            );
            assert!(f[1].norm() < 1e-9 * f1.norm() && f[3].norm() < 1e-6 * f1.norm());
        }
        // Heading π/2 turns surge into sway.
        let k = 0.1;
        let f0 = linear_froude_krylov(&m, k, 0.0, None, RHO, G, [0.0; 3]).unwrap();
        let f90 = linear_froude_krylov(&m, k, PI / 2.0, None, RHO, G, [0.0; 3]).unwrap();
        assert!((f90[1] - f0[0]).norm() < 1e-3 * f0[0].norm());
    }

    #[test]
    fn linear_fk_is_the_small_wave_limit_of_the_panel_integral_in_pitch() {
        // Re(F̂₅ a e^{iωt}) against the moment the nonlinear path gives in a 1 cm wave.
        let (a, w) = (0.01, 0.9);
        let k = w * w / G;
        let m = cylinder(2.0, 3.0, 1.0, 128, 16);
        let f = linear_froude_krylov(&m, k, 0.0, None, RHO, G, [0.0, 0.0, -1.0]).unwrap();
        let mut p = PanelIntegrator::new(m, -1.0);
        let sea = wave(a, w);
        let still = p.loads(&Pose::default(), &WATER, 0.0).moment[1];
        for t in [0.0, 1.3, 2.9] {
            let my = p.loads(&Pose::default(), &sea, t).moment[1] - still;
            let lin = (f[4] * a * Complex64::from_polar(1.0, w * t)).re;
            // O(a²) from the waterline band and the stretching: ~1 % of a 1 cm wave's moment.
            assert!(
                (my - lin).abs() < 2e-2 * f[4].norm() * a,
                "t {t}: {my} vs {lin}"
            );
        }
    }

    #[test]
    fn the_pose_rotates_about_plus_y_bow_down() {
        let p = Pose {
            surge: 1.0,
            heave: 2.0,
            pitch: PI / 2.0,
        };
        let x = p.place(-1.0, [1.0, 0.5, -1.0]);
        // (1, ·, 0) from the reference point goes to (0, ·, −1): the bow dips.
        let want = [1.0, 0.5, -1.0 + 2.0 - 1.0];
        assert!(
            x.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-15),
            "{x:?}"
        );
    }
}

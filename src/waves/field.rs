//! The incident wave field in space: linear (Airy) waves' elevation and total pressure at any
//! point, with Wheeler stretching above the still waterline (model.md section 1, thesis
//! [2.21]–[2.22]).
//!
//! ```
//! use wecstudy::waves::field::IncidentWave;
//! use wecstudy::waves::{Ramp, WaveComponents};
//! # fn main() -> wecstudy::Result<()> {
//! let c = WaveComponents { omega: vec![0.8], amplitude: vec![1.0], phase: vec![0.0] };
//! let w = IncidentWave::new(&c, 0.0, None, 1025.0, 9.81, Ramp::default())?; // heading 0, deep
//! let eta = w.elevation(0.0, 0.0, 0.0);            // a crest at the origin at t = 0
//! assert!((eta - 1.0).abs() < 1e-12);
//! assert_eq!(w.pressure(0.0, 0.0, eta, 0.0), 0.0);  // 0 at the surface …
//! let p = w.pressure(0.0, 0.0, -5.0, 0.0);         // … and −ρgz + p_dyn below it
//! assert!(p > 1025.0 * 9.81 * 5.0);                 // under a crest: more than hydrostatic
//! # Ok(()) }
//! ```
//!
//! With components (ωₙ, aₙ, θₙ), wave numbers kₙ from ωₙ² = g kₙ tanh(kₙ h) [2.21], the heading
//! β (0: waves travelling towards +x) and the ramp r(t) of [`Ramp`]:
//!
//! - elevation: η(x, y, t) = r(t) Σ aₙ cos(ωₙ t + θₙ − kₙ(x cos β + y sin β)), so that at the
//!   origin it is the crate's η(t) of [2.22] ([`super::excitation`]);
//! - pressure, total (gauge, 0 in the air): p = −ρ g z + p_dyn for z < η, 0 for z ≥ η, with
//!   p_dyn = ρ g r(t) Σ aₙ Zₙ(z_s) cos(ωₙ t + θₙ − kₙ(x cos β + y sin β)),
//!   Zₙ(z_s) = cosh(kₙ(z_s + h)) / cosh(kₙ h) in depth h (e^{kₙ z_s} in deep water),
//!   evaluated at the Wheeler-stretched z_s = h (z − η)/(h + η) (deep water: z_s = z − η),
//!   which maps the wetted column [−h, η] onto the linear theory's [−h, 0]. So p = 0 at the
//!   surface (the dynamic condition, exactly), p = −ρ g z + ρ g h·… at the bed, and where
//!   η = 0 the pressure is linear theory's. Points below the bed are treated as at the bed.
//!
//! Zₙ is written as (e^{k z_s} + e^{−k(z_s + 2h)}) / (1 + e^{−2kh}), whose exponents are all
//! ≤ 0 for −h ≤ z_s ≤ 0: no overflow for large k h. Each call is O(components) and allocates
//! nothing.

use super::{Ramp, WaveComponents};
use crate::hydro::dispersion::wave_number;
use crate::{Error, Result};

/// Linear long-crested waves from a set of components, heading β, in a given depth.
#[derive(Debug, Clone, PartialEq)]
pub struct IncidentWave {
    omega: Vec<f64>,
    amplitude: Vec<f64>,
    phase: Vec<f64>,
    /// kₙ cos β, kₙ sin β and kₙ, rad/m.
    kx: Vec<f64>,
    ky: Vec<f64>,
    k: Vec<f64>,
    depth: Option<f64>,
    rho: f64,
    g: f64,
    ramp: Ramp,
}

impl IncidentWave {
    /// The field of `components` travelling towards heading `heading` (rad, 0 = +x), in water
    /// of `depth` m (`None` or infinite: deep water), density `rho` kg/m³, gravity `g` m/s²,
    /// ramped in by `ramp`. Errors name the bad field.
    pub fn new(
        components: &WaveComponents,
        heading: f64,
        depth: Option<f64>,
        rho: f64,
        g: f64,
        ramp: Ramp,
    ) -> Result<IncidentWave> {
        components.validate()?;
        ramp.validate()?;
        if !heading.is_finite() {
            return Err(Error::invalid(
                "heading",
                format!("{heading} is not a finite angle"),
            ));
        }
        for (field, v) in [("rho", rho), ("g", g)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(field, format!("{v} must be finite and > 0")));
            }
        }
        let depth = match depth {
            Some(d) if d.is_infinite() && d > 0.0 => None,
            Some(d) if !(d.is_finite() && d > 0.0) => {
                return Err(Error::invalid("depth", format!("{d} m must be > 0")));
            }
            d => d,
        };
        let k: Vec<f64> = components
            .omega
            .iter()
            .map(|&w| wave_number(w, g, depth))
            .collect();
        let (c, s) = (heading.cos(), heading.sin());
        Ok(IncidentWave {
            omega: components.omega.clone(),
            amplitude: components.amplitude.clone(),
            phase: components.phase.clone(),
            kx: k.iter().map(|k| k * c).collect(),
            ky: k.iter().map(|k| k * s).collect(),
            k,
            depth,
            rho,
            g,
            ramp,
        })
    }

    /// The wave numbers kₙ, rad/m, in the components' order.
    pub fn wave_numbers(&self) -> &[f64] {
        &self.k
    }

    /// The water depth, m (`None`: deep water).
    pub fn depth(&self) -> Option<f64> {
        self.depth
    }

    /// The phase of component `n` at (x, y, t).
    #[inline]
    fn arg(&self, n: usize, x: f64, y: f64, t: f64) -> f64 {
        self.omega[n] * t + self.phase[n] - self.kx[n] * x - self.ky[n] * y
    }

    /// η(x, y, t), m.
    pub fn elevation(&self, x: f64, y: f64, t: f64) -> f64 {
        let r = self.ramp.factor(t);
        if r == 0.0 {
            return 0.0;
        }
        let s: f64 = (0..self.k.len())
            .map(|n| self.amplitude[n] * self.arg(n, x, y, t).cos())
            .sum();
        r * s
    }

    /// The total gauge pressure at (x, y, z, t), Pa: −ρ g z + p_dyn below the local surface,
    /// 0 at or above it (see the module docs for p_dyn and the stretching).
    pub fn pressure(&self, x: f64, y: f64, z: f64, t: f64) -> f64 {
        let eta = self.elevation(x, y, t);
        if z >= eta {
            return 0.0;
        }
        let r = self.ramp.factor(t);
        if r == 0.0 {
            return -self.rho * self.g * z;
        }
        let zs = match self.depth {
            // Wheeler: z = η ↦ 0, z = −h ↦ −h; below the bed, the bed.
            Some(h) => (h * (z - eta) / (h + eta)).max(-h),
            None => z - eta,
        };
        let s: f64 = (0..self.k.len())
            .map(|n| self.amplitude[n] * self.profile(n, zs) * self.arg(n, x, y, t).cos())
            .sum();
        self.rho * self.g * (r * s - z)
    }

    /// Zₙ(z_s) (see [`vertical_profile`]).
    #[inline]
    fn profile(&self, n: usize, zs: f64) -> f64 {
        vertical_profile(self.k[n], zs, self.depth)
    }
}

/// The decay of linear waves' dynamic pressure with depth, Z(z) = cosh(k(z + h))/cosh(k h)
/// in depth h, e^{k z} in deep water (`depth` = `None`), for −h ≤ z ≤ 0; written as
/// (e^{k z} + e^{−k(z + 2h)})/(1 + e^{−2kh}), so it does not overflow for large k h.
#[inline]
pub fn vertical_profile(k: f64, z: f64, depth: Option<f64>) -> f64 {
    match depth {
        Some(h) => ((k * z).exp() + (-k * (z + 2.0 * h)).exp()) / (1.0 + (-2.0 * k * h).exp()),
        None => (k * z).exp(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RHO: f64 = 1025.0;
    const G: f64 = 9.81;

    fn regular(a: f64, w: f64, theta: f64) -> WaveComponents {
        WaveComponents {
            omega: vec![w],
            amplitude: vec![a],
            phase: vec![theta],
        }
    }

    fn two_components() -> WaveComponents {
        WaveComponents {
            omega: vec![0.6, 1.1],
            amplitude: vec![0.7, 0.4],
            phase: vec![0.3, 2.0],
        }
    }

    #[test]
    fn pressure_is_zero_on_the_surface_and_above_it() {
        for depth in [None, Some(30.0)] {
            let w =
                IncidentWave::new(&two_components(), 0.4, depth, RHO, G, Ramp::default()).unwrap();
            for &(x, y, t) in &[(0.0, 0.0, 0.0), (3.0, -2.0, 1.7), (-11.0, 5.0, 8.2)] {
                let eta = w.elevation(x, y, t);
                // Just below: −ρ g z + p_dyn → 0 continuously (stretching maps η to z_s = 0).
                let below = w.pressure(x, y, eta - 1e-9, t);
                assert!(below.abs() < 1e-4, "{depth:?} ({x},{y},{t}): {below}");
                assert_eq!(w.pressure(x, y, eta, t), 0.0);
                assert_eq!(w.pressure(x, y, eta + 0.5, t), 0.0);
            }
        }
    }

    #[test]
    fn elevation_at_the_origin_is_the_crates_eta_of_t() {
        let c = two_components();
        let ramp = Ramp { duration: 10.0 };
        let w = IncidentWave::new(&c, 1.0, Some(40.0), RHO, G, ramp).unwrap();
        for t in [0.0, 3.3, 7.0, 12.5] {
            let want = ramp.factor(t) * c.elevation_direct(t);
            assert!((w.elevation(0.0, 0.0, t) - want).abs() < 1e-14);
        }
    }

    #[test]
    fn crests_travel_along_the_heading_at_the_phase_speed() {
        let (a, wv) = (1.0, 0.9);
        for beta in [0.0, 0.7, std::f64::consts::PI] {
            let w = IncidentWave::new(&regular(a, wv, 0.0), beta, None, RHO, G, Ramp::default())
                .unwrap();
            let lambda = std::f64::consts::TAU * G / (wv * wv);
            let period = std::f64::consts::TAU / wv;
            // The crest at the origin at t = 0 is a quarter wavelength along β at T/4.
            let (x, y) = (0.25 * lambda * beta.cos(), 0.25 * lambda * beta.sin());
            assert!((w.elevation(x, y, 0.25 * period) - a).abs() < 1e-12);
            // while the origin is at a down-crossing and a quarter wavelength back, a trough.
            assert!(w.elevation(0.0, 0.0, 0.25 * period).abs() < 1e-12);
            assert!((w.elevation(-x, -y, 0.25 * period) + a).abs() < 1e-12);
        }
    }

    #[test]
    fn deep_water_pressure_is_hydrostatic_far_below() {
        let w =
            IncidentWave::new(&regular(1.0, 1.0, 0.0), 0.0, None, RHO, G, Ramp::default()).unwrap();
        // k = 1/9.81 rad/m: at z = −300 m, e^{k(z − η)} ≈ 5e−14.
        let z = -300.0;
        let p = w.pressure(0.0, 0.0, z, 0.0);
        assert!((p / (-RHO * G * z) - 1.0).abs() < 1e-12, "{p}");
        // and under a crest, at one wavelength/2π below the crest, the e^{kz} decay (1/e):
        let k = 1.0 / G;
        let p = w.pressure(0.0, 0.0, 1.0 - 1.0 / k, 0.0);
        let want = RHO * G * ((-1.0f64).exp() - (1.0 - 1.0 / k));
        assert!((p - want).abs() < 1e-9 * want, "{p} vs {want}");
    }

    #[test]
    fn stretched_pressure_is_linear_theory_where_eta_is_zero() {
        // Two components that cancel at the origin at t = 0 (η = 0) but not in depth, where
        // the shorter one decays faster: p must be linear theory's, unstretched.
        let c = WaveComponents {
            omega: vec![0.5, 1.2],
            amplitude: vec![0.8, 0.8],
            phase: vec![0.0, std::f64::consts::PI],
        };
        for depth in [None, Some(25.0)] {
            let w = IncidentWave::new(&c, 0.0, depth, RHO, G, Ramp::default()).unwrap();
            assert!(w.elevation(0.0, 0.0, 0.0).abs() < 1e-15);
            let k: Vec<f64> = c.omega.iter().map(|&o| wave_number(o, G, depth)).collect();
            for z in [-0.5, -3.0, -10.0, -24.0] {
                let zf = |k: f64| match depth {
                    Some(h) => (k * (z + h)).cosh() / (k * h).cosh(),
                    None => (k * z).exp(),
                };
                let linear = RHO * G * (0.8 * zf(k[0]) - 0.8 * zf(k[1]) - z);
                let p = w.pressure(0.0, 0.0, z, 0.0);
                assert!((p - linear).abs() < 1e-9 * linear.abs(), "{depth:?} z={z}");
                assert!((p + RHO * G * z).abs() > 100.0); // the dynamic part is really there
            }
        }
    }

    #[test]
    fn finite_depth_bed_pressure_is_the_cosh_attenuation() {
        let (a, wv, h) = (0.5, 0.7, 20.0);
        let w =
            IncidentWave::new(&regular(a, wv, 0.0), 0.0, Some(h), RHO, G, Ramp::default()).unwrap();
        let k = wave_number(wv, G, Some(h));
        // At the bed under a crest: ρ g h + ρ g a / cosh(k h), stretched or not.
        let want = RHO * G * (h + a / (k * h).cosh());
        let p = w.pressure(0.0, 0.0, -h, 0.0);
        assert!((p - want).abs() < 1e-9 * want, "{p} vs {want}");
    }

    #[test]
    fn large_kh_finite_depth_is_deep_water_without_overflow() {
        // ω = 10 rad/s in 1000 m: k h ≈ 10 000; cosh(k h) alone would overflow.
        let c = regular(0.1, 10.0, 0.2);
        let fin = IncidentWave::new(&c, 0.0, Some(1000.0), RHO, G, Ramp::default()).unwrap();
        let deep = IncidentWave::new(&c, 0.0, None, RHO, G, Ramp::default()).unwrap();
        for z in [-0.01, -0.1, -1.0, -999.0] {
            let (pf, pd) = (
                fin.pressure(1.0, 0.0, z, 0.3),
                deep.pressure(1.0, 0.0, z, 0.3),
            );
            assert!(pf.is_finite());
            // Stretching differs by the factor h/(h + η) ≈ 1 − 1e−4 in z_s.
            assert!(
                (pf - pd).abs() <= 1e-3 * pd.abs().max(1.0),
                "z={z}: {pf} vs {pd}"
            );
        }
    }

    #[test]
    fn the_ramp_multiplies_elevation_and_dynamic_pressure() {
        let ramp = Ramp { duration: 20.0 };
        let w = IncidentWave::new(&regular(1.0, 0.8, 0.0), 0.0, None, RHO, G, ramp).unwrap();
        assert_eq!(w.elevation(0.0, 0.0, 0.0), 0.0);
        assert_eq!(w.pressure(0.0, 0.0, -2.0, 0.0), RHO * G * 2.0);
        let t = 5.0;
        let r = ramp.factor(t);
        let full =
            IncidentWave::new(&regular(1.0, 0.8, 0.0), 0.0, None, RHO, G, Ramp::default()).unwrap();
        assert!((w.elevation(0.0, 0.0, t) - r * full.elevation(0.0, 0.0, t)).abs() < 1e-14);
    }

    #[test]
    fn bad_inputs_name_the_field() {
        let c = regular(1.0, 0.8, 0.0);
        let e = IncidentWave::new(&c, 0.0, Some(-3.0), RHO, G, Ramp::default()).unwrap_err();
        assert!(e.to_string().contains("depth"), "{e}");
        let e = IncidentWave::new(&c, f64::NAN, None, RHO, G, Ramp::default()).unwrap_err();
        assert!(e.to_string().contains("heading"), "{e}");
        let e = IncidentWave::new(&c, 0.0, None, 0.0, G, Ramp::default()).unwrap_err();
        assert!(e.to_string().contains("rho"), "{e}");
        assert!(
            IncidentWave::new(&c, 0.0, Some(f64::INFINITY), RHO, G, Ramp::default())
                .unwrap()
                .depth()
                .is_none()
        );
    }
}

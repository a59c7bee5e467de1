//! Wave power flux per metre of crest (IEC TS 62600-100/101), deep or finite depth.
//!
//! ```
//! use wecstudy::waves::{power_flux_regular, power_flux_irregular, Normalisation, Spectrum, SpectrumShape};
//! # fn main() -> wecstudy::Result<()> {
//! let j = power_flux_regular(1025.0, 9.81, 2.0, 8.0, None)?;          // ρ g² H² T / (32π)
//! assert!((j - 1025.0 * 9.81f64.powi(2) * 4.0 * 8.0 / (32.0 * std::f64::consts::PI)).abs() < 1e-6);
//! let s = Spectrum::from_te(SpectrumShape::jonswap(3.3), 2.0, 7.0, Normalisation::Exact)?;
//! let j_irr = power_flux_irregular(1025.0, 9.81, &s, Some(50.0))?;   // ρ g ∫ c_g S dω
//! # let _ = j_irr; Ok(()) }
//! ```

use std::f64::consts::PI;

use super::{Spectrum, WaveComponents};
pub use crate::hydro::dispersion::{group_velocity, wave_number};
use crate::{Error, Result};

fn check(rho: f64, g: f64, depth: Option<f64>) -> Result<()> {
    if !(rho.is_finite() && rho > 0.0) {
        return Err(Error::invalid(
            "rho",
            format!("must be > 0 kg/m³, got {rho}"),
        ));
    }
    if !(g.is_finite() && g > 0.0) {
        return Err(Error::invalid("g", format!("must be > 0 m/s², got {g}")));
    }
    if let Some(d) = depth
        && !(d.is_finite() && d > 0.0)
    {
        return Err(Error::invalid(
            "depth",
            format!("must be > 0 m (or absent for deep water), got {d}"),
        ));
    }
    Ok(())
}

/// Power flux of a regular wave of height `h` (m) and period `t` (s), W/m:
/// E c_g with E = ρ g H²/8; deep water ρ g² H² T / (32π).
pub fn power_flux_regular(rho: f64, g: f64, h: f64, t: f64, depth: Option<f64>) -> Result<f64> {
    check(rho, g, depth)?;
    if !(h.is_finite() && h > 0.0) {
        return Err(Error::invalid("height", format!("must be > 0 m, got {h}")));
    }
    if !(t.is_finite() && t > 0.0) {
        return Err(Error::invalid("period", format!("must be > 0 s, got {t}")));
    }
    if depth.is_none() {
        return Ok(rho * g * g * h * h * t / (32.0 * PI));
    }
    Ok(rho * g * h * h / 8.0 * group_velocity(2.0 * PI / t, g, depth))
}

/// Power flux of an irregular sea, W/m: ρ g ∫ c_g(ω) S(ω) dω (IEC TS 62600-101 eq. 9); in deep
/// water this is ρ g² Hm0² Te / (64π) with the spectrum's own Hm0 and Te.
pub fn power_flux_irregular(
    rho: f64,
    g: f64,
    spectrum: &Spectrum,
    depth: Option<f64>,
) -> Result<f64> {
    check(rho, g, depth)?;
    if depth.is_none() {
        let (h, te) = (spectrum.hm0(), spectrum.te());
        return Ok(rho * g * g * h * h * te / (64.0 * PI));
    }
    let (a, b) = spectrum.support();
    Ok(rho * g * spectrum.integrate(a, b, 4000, |w| group_velocity(w, g, depth)))
}

/// Power flux of a set of components, W/m: ρ g Σ c_g(ωₙ) aₙ²/2.
pub fn power_flux_components(rho: f64, g: f64, c: &WaveComponents, depth: Option<f64>) -> f64 {
    (0..c.len())
        .map(|n| {
            rho * g * group_velocity(c.omega[n], g, depth) * 0.5 * c.amplitude[n] * c.amplitude[n]
        })
        .sum()
}

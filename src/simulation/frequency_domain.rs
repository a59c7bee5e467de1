//! The linear frequency-domain solution of the buoy with an ideal linear PTO on
//! heave: the reference the time-domain model is validated against, and the
//! quick estimate a study can use for optimal linear damping.
//!
//! In velocity form, Z(ω) v̂ = F̂exc a with the intrinsic impedance
//! Z(ω) = B(ω) + i(ω(M + A(ω)) − C/ω) [from 2.48 with µrad → −(iωA + B)v̂]. With the
//! other DOFs free, heave sees Z_eff = Z₃₃ − Z₃f Z_ff⁻¹ Z_f₃ (+ K_pto/(iω)) and
//! F_eff = F₃ − Z₃f Z_ff⁻¹ F_f; the damper absorbs P = ½ B_pto |F_eff a / (Z_eff + B_pto)|²,
//! which for heave alone is the familiar
//! P = ½ B_pto ω² |F̂exc a / (−ω²(m + A) + iω(B + B_pto) + C + K_pto)|², largest at
//! B_opt = |Z_eff| = √(B² + (ω(m + A) − (C + K_pto)/ω)²).
//!
//! ```no_run
//! use wecstudy::hydro::HydroData;
//! use wecstudy::simulation::{config::DeviceConfig, frequency_domain::FrequencyDomain};
//! # fn main() -> wecstudy::Result<()> {
//! let fd = FrequencyDomain::new(&DeviceConfig::default(), &HydroData::builtin()?)?;
//! let w = std::f64::consts::TAU / 8.0;
//! let b = fd.optimal_damping(w, 0.0)?;              // N·s/m
//! let p = fd.power_regular(w, 1.13, b, 0.0)?;       // W, H = 2.26 m
//! # Ok(()) }
//! ```

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use crate::body::Body;
use crate::hydro::HydroData;
use crate::simulation::config::DeviceConfig;
use crate::{Error, Result};

/// Mean power of a heave-only body with a linear damper in a regular wave, W:
/// P = ½ B_pto ω² |F̂exc a / (−ω²(m + A) + iω(B + B_pto) + C + K_pto)|².
/// `a` is the wave amplitude (H/2), `fexc` the excitation per unit amplitude.
#[allow(clippy::too_many_arguments)]
pub fn heave_power(
    m: f64,
    a: f64,
    b: f64,
    c: f64,
    fexc: Complex64,
    b_pto: f64,
    k_pto: f64,
    omega: f64,
    amplitude: f64,
) -> f64 {
    let den = Complex64::new(c + k_pto - omega * omega * (m + a), omega * (b + b_pto));
    let x = fexc * amplitude / den;
    0.5 * b_pto * omega * omega * x.norm_sqr()
}

/// The damping that maximises [`heave_power`], N·s/m: B_opt = √(B² + (ω(m + A) − (C + K_pto)/ω)²).
pub fn heave_optimal_damping(m: f64, a: f64, b: f64, c: f64, k_pto: f64, omega: f64) -> f64 {
    let x = omega * (m + a) - (c + k_pto) / omega;
    (b * b + x * x).sqrt()
}

/// The frequency-domain model of one device (body + reduced hydrodynamic data).
#[derive(Debug, Clone)]
pub struct FrequencyDomain {
    body: Body,
    hydro: HydroData,
}

impl FrequencyDomain {
    /// The model of `device` on the full database `hydro` (DOFs selected and ρ, g
    /// overrides applied as the time-domain simulation does).
    pub fn new(device: &DeviceConfig, hydro: &HydroData) -> Result<FrequencyDomain> {
        device.validate()?;
        let hydro = super::prepare_hydro(device, hydro)?;
        let body = device.body(&hydro)?;
        Ok(FrequencyDomain { body, hydro })
    }

    /// From a body and data already reduced to its DOFs.
    pub fn from_parts(body: Body, hydro: HydroData) -> Result<FrequencyDomain> {
        if body.dofs != hydro.dofs {
            return Err(Error::invalid(
                "device.dofs",
                "body and hydrodynamic data disagree on the DOFs",
            ));
        }
        Ok(FrequencyDomain { body, hydro })
    }

    /// The body.
    pub fn body(&self) -> &Body {
        &self.body
    }

    /// The reduced hydrodynamic data.
    pub fn hydro(&self) -> &HydroData {
        &self.hydro
    }

    /// Heave's effective impedance (N·s/m, the PTO spring included, its damper not) and
    /// effective excitation per unit wave amplitude (N/m) at ω, with the other DOFs free.
    pub fn heave_impedance(&self, omega: f64, k_pto: f64) -> Result<(Complex64, Complex64)> {
        if !(omega.is_finite() && omega > 0.0) {
            return Err(Error::invalid(
                "omega",
                format!("{omega} rad/s must be > 0"),
            ));
        }
        let a = self.hydro.added_mass_at(omega)?;
        let b = self.hydro.damping_at(omega)?;
        let f = self.hydro.excitation_at(omega)?;
        let n = self.body.n_dofs();
        let h = self.body.heave;
        let z = DMatrix::from_fn(n, n, |i, j| {
            let mut c = self.body.stiffness[(i, j)];
            if i == h && j == h {
                c += k_pto;
            }
            Complex64::new(
                b[(i, j)],
                omega * (self.body.mass[(i, j)] + a[(i, j)]) - c / omega,
            )
        });
        if n == 1 {
            return Ok((z[(0, 0)], f[0]));
        }
        let others: Vec<usize> = (0..n).filter(|&k| k != h).collect();
        let m = others.len();
        let zff = DMatrix::from_fn(m, m, |i, j| z[(others[i], others[j])]);
        let zf3 = DVector::from_fn(m, |i, _| z[(others[i], h)]);
        let ff = DVector::from_fn(m, |i, _| f[others[i]]);
        let lu = zff.lu();
        let (s_z, s_f) = match (lu.solve(&zf3), lu.solve(&ff)) {
            (Some(sz), Some(sf)) => (sz, sf),
            _ => {
                return Err(Error::numerical(format!(
                    "the free DOFs' impedance is singular at ω = {omega} rad/s"
                )));
            }
        };
        let mut z_eff = z[(h, h)];
        let mut f_eff = f[h];
        for i in 0..m {
            z_eff -= z[(h, others[i])] * s_z[i];
            f_eff -= z[(h, others[i])] * s_f[i];
        }
        Ok((z_eff, f_eff))
    }

    /// Complex heave velocity per unit wave amplitude, m/s per m, with damper `b_pto` and spring `k_pto`.
    pub fn heave_velocity(&self, omega: f64, b_pto: f64, k_pto: f64) -> Result<Complex64> {
        let (z, f) = self.heave_impedance(omega, k_pto)?;
        Ok(f / (z + b_pto))
    }

    /// Mean absorbed power in a regular wave of amplitude `amplitude` (= H/2), W.
    pub fn power_regular(&self, omega: f64, amplitude: f64, b_pto: f64, k_pto: f64) -> Result<f64> {
        let v = self.heave_velocity(omega, b_pto, k_pto)?;
        Ok(0.5 * b_pto * v.norm_sqr() * amplitude * amplitude)
    }

    /// The damping of highest regular-wave power at ω, N·s/m: |Z_eff(ω)|.
    pub fn optimal_damping(&self, omega: f64, k_pto: f64) -> Result<f64> {
        Ok(self.heave_impedance(omega, k_pto)?.0.norm())
    }

    /// Mean absorbed power of a linear superposition of components (ωₙ, aₙ), W:
    /// Σₙ ½ B_pto |v̂(ωₙ)|² aₙ² — the spectral sum when aₙ = √(2 S(ωₙ) Δωₙ).
    pub fn power_components(
        &self,
        omega: &[f64],
        amplitude: &[f64],
        b_pto: f64,
        k_pto: f64,
    ) -> Result<f64> {
        if omega.len() != amplitude.len() {
            return Err(Error::invalid(
                "components",
                "as many amplitudes as frequencies",
            ));
        }
        let mut p = 0.0;
        for (&w, &a) in omega.iter().zip(amplitude) {
            p += self.power_regular(w, a, b_pto, k_pto)?;
        }
        Ok(p)
    }

    /// Complex heave amplitude per unit wave amplitude, m/m.
    pub fn heave_rao(&self, omega: f64, b_pto: f64, k_pto: f64) -> Result<Complex64> {
        Ok(self.heave_velocity(omega, b_pto, k_pto)? / Complex64::new(0.0, omega))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn power_peaks_at_the_optimal_damping() {
        let (m, a, b, c) = (25e3, 60e3, 3e4, 5e5);
        let f = Complex64::from_polar(4e5, 0.3);
        let w = 0.8;
        let bo = heave_optimal_damping(m, a, b, c, 0.0, w);
        let p0 = heave_power(m, a, b, c, f, bo, 0.0, w, 1.0);
        for s in [0.5, 0.9, 1.1, 2.0] {
            assert!(heave_power(m, a, b, c, f, bo * s, 0.0, w, 1.0) < p0);
        }
        // At resonance with B_pto = B, half the incident-absorbable power: |F|²/(8B).
        let wr = (c / (m + a)).sqrt();
        let pr = heave_power(m, a, b, c, f, b, 0.0, wr, 1.0);
        assert!((pr - f.norm_sqr() / (8.0 * b)).abs() < 1e-9 * pr);
    }
}

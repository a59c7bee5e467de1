//! Wave spectra: JONSWAP (DNV-RP-C205 / IEC TS 62600-2 form), Pierson–Moskowitz
//! (Bretschneider) and tabulated shapes, one-sided in ω (m²·s/rad).
//!
//! ```
//! use wecstudy::waves::{Normalisation, Spectrum, SpectrumShape};
//! # fn main() -> wecstudy::Result<()> {
//! let shape = SpectrumShape::jonswap(3.3);
//! let s = Spectrum::from_te(shape, 2.0, 7.0, Normalisation::Exact)?; // Hs = 2 m, Te = 7 s
//! assert!((s.hm0() - 2.0).abs() < 1e-9);
//! assert!((s.te() - 7.0).abs() < 1e-9);
//! let tp = s.tp();                       // Te / (Te/Tp), the ratio computed for γ = 3.3
//! assert!((7.0 / tp - 0.9).abs() < 0.01);
//! let _ = s.density(2.0 * std::f64::consts::PI / tp); // m²·s/rad at the peak
//! # Ok(()) }
//! ```
//!
//! Every shape is written as S(ω) = L · u(ω/ωp) / ωp with ωp = 2π/Tp and a
//! dimensionless shape u(ν) whose peak is at ν = 1; its integrals
//! Iₙ = ∫ νⁿ u(ν) dν are computed numerically once (Simpson in ln ν, split at
//! the peak where σ jumps, plus the analytic ν⁻⁵ tail), so that
//! mₙ = L ωpⁿ Iₙ, Te/Tp = I₋₁/I₀ and Tz/Tp = √(I₀/I₂) hold for any γ.

use serde::{Deserialize, Serialize};

use crate::{Error, Result};

use std::f64::consts::TAU;

/// The shape of a spectrum (its level and period come from [`Spectrum`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub enum SpectrumShape {
    /// JONSWAP, eq. [2.23]–[2.24] in the DNV-RP-C205 form:
    /// S(ω) = A · (5/16) Hs² ωp⁴ ω⁻⁵ exp(−5/4 (ωp/ω)⁴) γ^exp(−(ω−ωp)²/(2σ²ωp²)),
    /// σ = `sigma_low` for ω ≤ ωp and `sigma_high` above.
    Jonswap {
        /// Peak enhancement factor γ ≥ 1 (3.3 by default; 1 gives Pierson–Moskowitz).
        #[serde(default = "default_gamma")]
        gamma: f64,
        /// σ for ω ≤ ωp (0.07 by default).
        #[serde(default = "default_sigma_low")]
        sigma_low: f64,
        /// σ for ω > ωp (0.09 by default).
        #[serde(default = "default_sigma_high")]
        sigma_high: f64,
    },
    /// Pierson–Moskowitz / Bretschneider (JONSWAP with γ = 1):
    /// S(ω) = (5/16) Hs² ωp⁴ ω⁻⁵ exp(−5/4 (ωp/ω)⁴).
    PiersonMoskowitz,
    /// A user-supplied spectrum as a shape: linearly interpolated between the
    /// points, zero outside them, scaled in level to m₀ = Hs²/16 and stretched in
    /// frequency so that its peak falls at 2π/Tp. Use [`Spectrum::from_table`]
    /// to take a table at its own level and periods.
    Tabulated {
        /// Frequencies, rad/s, strictly increasing and > 0.
        omega: Vec<f64>,
        /// S(ω), m²·s/rad (any level: only the shape is used), ≥ 0.
        density: Vec<f64>,
    },
}

fn default_gamma() -> f64 {
    3.3
}
fn default_sigma_low() -> f64 {
    0.07
}
fn default_sigma_high() -> f64 {
    0.09
}

impl SpectrumShape {
    /// JONSWAP with the given γ and the standard σ = 0.07 / 0.09.
    pub fn jonswap(gamma: f64) -> SpectrumShape {
        SpectrumShape::Jonswap {
            gamma,
            sigma_low: 0.07,
            sigma_high: 0.09,
        }
    }

    /// A one-line description (for the metadata of a study's files and its summary).
    pub fn describe(&self) -> String {
        match self {
            SpectrumShape::Jonswap {
                gamma,
                sigma_low,
                sigma_high,
            } => format!(
                "JONSWAP gamma={gamma} (DNV-RP-C205, sigma {sigma_low}/{sigma_high}, m0 = Hs^2/16)"
            ),
            SpectrumShape::PiersonMoskowitz => "Pierson-Moskowitz (JONSWAP gamma=1)".to_string(),
            SpectrumShape::Tabulated { omega, .. } => format!(
                "tabulated ({} points, scaled to m0 = Hs^2/16 and peak 2 pi/Tp)",
                omega.len()
            ),
        }
    }

    /// Checks the shape's own parameters; errors name the field.
    pub fn validate(&self) -> Result<()> {
        match self {
            SpectrumShape::Jonswap {
                gamma,
                sigma_low,
                sigma_high,
            } => {
                if !(gamma.is_finite() && *gamma >= 1.0) {
                    return Err(Error::invalid(
                        "gamma",
                        format!("must be a finite number ≥ 1, got {gamma}"),
                    ));
                }
                for (name, s) in [("sigma_low", sigma_low), ("sigma_high", sigma_high)] {
                    if !(s.is_finite() && *s > 0.0 && *s < 1.0) {
                        return Err(Error::invalid(name, format!("must be in (0, 1), got {s}")));
                    }
                }
                Ok(())
            }
            SpectrumShape::PiersonMoskowitz => Ok(()),
            SpectrumShape::Tabulated { omega, density } => {
                if omega.len() != density.len() {
                    return Err(Error::invalid(
                        "density",
                        format!("{} values for {} frequencies", density.len(), omega.len()),
                    ));
                }
                if omega.len() < 3 {
                    return Err(Error::invalid(
                        "omega",
                        "a tabulated spectrum needs at least 3 points",
                    ));
                }
                for (i, w) in omega.iter().enumerate() {
                    if !(w.is_finite() && *w > 0.0) || (i > 0 && *w <= omega[i - 1]) {
                        return Err(Error::invalid(
                            "omega",
                            format!(
                                "point {}: frequencies must be finite, > 0 and strictly increasing (got {w})",
                                i + 1
                            ),
                        ));
                    }
                }
                for (i, s) in density.iter().enumerate() {
                    if !(s.is_finite() && *s >= 0.0) {
                        return Err(Error::invalid(
                            "density",
                            format!("point {}: must be finite and ≥ 0, got {s}", i + 1),
                        ));
                    }
                }
                if density.iter().all(|&s| s == 0.0) {
                    return Err(Error::invalid("density", "the spectrum is zero everywhere"));
                }
                Ok(())
            }
        }
    }
}

/// How a parametric spectrum's level is set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Normalisation {
    /// The default: the level is computed numerically so that m₀ = Hs²/16 exactly
    /// (Hm0 = Hs for every γ).
    #[default]
    Exact,
    /// The literal DNV / IEC TS 62600-2 form A_γ = 1 − 0.287 ln γ used by MHKiT and
    /// WEC-Sim: the same shape, a level off by up to a fraction of a percent
    /// (Hm0 ≈ 1.0012 Hs at γ = 3.3). Tabulated shapes are always scaled exactly.
    Iec,
}

/// A spectrum with its level and period: the density S(ω) in m²·s/rad.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    shape: SpectrumShape,
    normalisation: Normalisation,
    hs: f64,
    tp: f64,
    /// L in S(ω) = L u(ω/ωp)/ωp.
    level: f64,
    /// I₋₁, I₀, I₁, I₂ of the unit shape.
    integrals: [f64; 4],
    /// For tabulated shapes: ν = ω/ω_peak of the table.
    nu: Vec<f64>,
}

/// Simpson's rule for ∫ f(ν) dν over [a, b] in the variable ln ν with `n` (even) intervals.
fn simpson_log(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let (la, lb) = (a.ln(), b.ln());
    let h = (lb - la) / n as f64;
    let mut sum = 0.0;
    for i in 0..=n {
        let nu = (la + h * i as f64).exp();
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        sum += w * f(nu) * nu;
    }
    sum * h / 3.0
}

/// Upper end of the numerical integration of parametric shapes, in ν = ω/ωp.
const NU_MAX: f64 = 200.0;
/// Lower end: u(0.05) ∝ exp(−1.25 · 0.05⁻⁴) = exp(−2·10⁵), zero in f64.
const NU_MIN: f64 = 0.05;

/// The dimensionless parametric shape u(ν) = ν⁻⁵ exp(−5/4 ν⁻⁴) γ^r(ν) [2.23]–[2.24].
fn unit_parametric(nu: f64, gamma: f64, sigma_low: f64, sigma_high: f64) -> f64 {
    if nu <= 0.0 {
        return 0.0;
    }
    let inv4 = 1.0 / (nu * nu * nu * nu);
    let pm = inv4 / nu * (-1.25 * inv4).exp();
    if gamma == 1.0 {
        return pm;
    }
    let sigma = if nu <= 1.0 { sigma_low } else { sigma_high };
    let r = (-(nu - 1.0) * (nu - 1.0) / (2.0 * sigma * sigma)).exp();
    pm * gamma.powf(r)
}

fn interp(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len();
    if n == 0 || x < xs[0] || x > xs[n - 1] {
        return 0.0;
    }
    let i = xs.partition_point(|&v| v <= x).clamp(1, n - 1);
    let t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
    ys[i - 1] + t * (ys[i] - ys[i - 1])
}

impl Spectrum {
    /// A spectrum of significant wave height `hs` (m) and peak period `tp` (s).
    /// Errors name `hs`, `tp` or the shape's field.
    pub fn new(
        shape: SpectrumShape,
        hs: f64,
        tp: f64,
        normalisation: Normalisation,
    ) -> Result<Spectrum> {
        check_positive("hs", hs, "m")?;
        check_positive("tp", tp, "s")?;
        shape.validate()?;
        let (integrals, nu) = unit_integrals(&shape);
        let level = match (&shape, normalisation) {
            (SpectrumShape::Jonswap { gamma, .. }, Normalisation::Iec) => {
                let a = 1.0 - 0.287 * gamma.ln();
                if a <= 0.0 {
                    return Err(Error::invalid(
                        "gamma",
                        format!(
                            "the IEC normalisation 1 − 0.287 ln γ is ≤ 0 for γ = {gamma}; use the exact one"
                        ),
                    ));
                }
                5.0 / 16.0 * hs * hs * a
            }
            (SpectrumShape::PiersonMoskowitz, Normalisation::Iec) => 5.0 / 16.0 * hs * hs,
            _ => hs * hs / 16.0 / integrals[1],
        };
        Ok(Spectrum {
            shape,
            normalisation,
            hs,
            tp,
            level,
            integrals,
            nu,
        })
    }

    /// A spectrum given by Hs and the energy period Te = m₋₁/m₀ (s): Tp = Te / (Te/Tp)
    /// with the ratio of this shape.
    pub fn from_te(
        shape: SpectrumShape,
        hs: f64,
        te: f64,
        normalisation: Normalisation,
    ) -> Result<Spectrum> {
        check_positive("te", te, "s")?;
        shape.validate()?;
        let (i, _) = unit_integrals(&shape);
        Spectrum::new(shape, hs, te / (i[0] / i[1]), normalisation)
    }

    /// A spectrum given by Hs and the mean zero-crossing period Tz = 2π √(m₀/m₂) (s).
    pub fn from_tz(
        shape: SpectrumShape,
        hs: f64,
        tz: f64,
        normalisation: Normalisation,
    ) -> Result<Spectrum> {
        check_positive("tz", tz, "s")?;
        shape.validate()?;
        let (i, _) = unit_integrals(&shape);
        Spectrum::new(shape, hs, tz / (i[1] / i[3]).sqrt(), normalisation)
    }

    /// A tabulated spectrum at its own level and periods: Hs = 4√m₀ and Tp = 2π/ω at
    /// the table's maximum, so [`Spectrum::density`] reproduces the table.
    pub fn from_table(omega: Vec<f64>, density: Vec<f64>) -> Result<Spectrum> {
        let shape = SpectrumShape::Tabulated { omega, density };
        shape.validate()?;
        let SpectrumShape::Tabulated { omega, density } = &shape else {
            return Err(Error::numerical("tabulated spectrum lost its table"));
        };
        let ip = (0..density.len()).fold(0, |b, i| if density[i] > density[b] { i } else { b });
        let wp = omega[ip];
        // m₀ of the table itself (trapezoid: exact for the linear interpolation).
        let m0: f64 = (1..omega.len())
            .map(|i| 0.5 * (density[i] + density[i - 1]) * (omega[i] - omega[i - 1]))
            .sum();
        Spectrum::new(
            shape.clone(),
            4.0 * m0.sqrt(),
            TAU / wp,
            Normalisation::Exact,
        )
    }

    /// The shape.
    pub fn shape(&self) -> &SpectrumShape {
        &self.shape
    }
    /// The normalisation used.
    pub fn normalisation(&self) -> Normalisation {
        self.normalisation
    }
    /// The Hs it was built with, m (equal to [`Spectrum::hm0`] with [`Normalisation::Exact`]).
    pub fn hs(&self) -> f64 {
        self.hs
    }
    /// Peak period Tp, s.
    pub fn tp(&self) -> f64 {
        self.tp
    }
    /// Peak frequency ωp = 2π/Tp, rad/s.
    pub fn omega_peak(&self) -> f64 {
        TAU / self.tp
    }

    /// S(ω) in m²·s/rad (one-sided; 0 for ω ≤ 0).
    pub fn density(&self, omega: f64) -> f64 {
        let wp = self.omega_peak();
        self.level * self.unit(omega / wp) / wp
    }

    fn unit(&self, nu: f64) -> f64 {
        match &self.shape {
            SpectrumShape::Jonswap {
                gamma,
                sigma_low,
                sigma_high,
            } => unit_parametric(nu, *gamma, *sigma_low, *sigma_high),
            SpectrumShape::PiersonMoskowitz => unit_parametric(nu, 1.0, 0.07, 0.09),
            SpectrumShape::Tabulated { density, .. } => interp(&self.nu, density, nu),
        }
    }

    /// The spectral moment mₙ = ∫ ωⁿ S(ω) dω over (0, ∞) for n ∈ {−1, 0, 1, 2}, in m²·(rad/s)ⁿ.
    pub fn moment(&self, n: i32) -> Result<f64> {
        let k = match n {
            -1 => 0,
            0 => 1,
            1 => 2,
            2 => 3,
            _ => {
                return Err(Error::invalid(
                    "moment",
                    format!("only n = −1, 0, 1, 2 are available, got {n}"),
                ));
            }
        };
        Ok(self.level * self.omega_peak().powi(n) * self.integrals[k])
    }

    fn m(&self, k: usize) -> f64 {
        self.level * self.omega_peak().powi(k as i32 - 1) * self.integrals[k]
    }

    /// Hm0 = 4 √m₀, m.
    pub fn hm0(&self) -> f64 {
        4.0 * self.m(1).sqrt()
    }
    /// Energy period Te = 2π m₋₁/m₀ (the IEC Te = m₋₁/m₀ in Hz moments), s.
    pub fn te(&self) -> f64 {
        TAU * self.m(0) / self.m(1)
    }
    /// Mean zero-crossing period Tz = 2π √(m₀/m₂), s.
    pub fn tz(&self) -> f64 {
        TAU * (self.m(1) / self.m(3)).sqrt()
    }
    /// Te/Tp of this shape, computed numerically (≈ 0.857 for γ = 1, ≈ 0.90 for γ = 3.3).
    pub fn te_over_tp(&self) -> f64 {
        self.integrals[0] / self.integrals[1]
    }

    /// The frequencies (rad/s) outside which S is zero or negligible: the table's span, or
    /// [0.05, 200] ωp for parametric shapes (below, exp(−1.25 ν⁻⁴) underflows; above, the
    /// ν⁻⁵ tail holds < 10⁻⁹ of m₀).
    pub fn support(&self) -> (f64, f64) {
        let wp = self.omega_peak();
        match self.nu.as_slice() {
            [first, .., last] => (first * wp, last * wp),
            _ => (NU_MIN * wp, NU_MAX * wp),
        }
    }

    /// ∫ₐᵇ S(ω) w(ω) dω by Simpson's rule in ln ω (split at ωp), `n` intervals per side.
    pub(crate) fn integrate(&self, a: f64, b: f64, n: usize, w: impl Fn(f64) -> f64) -> f64 {
        if !(b > a && a > 0.0) {
            return 0.0;
        }
        let wp = self.omega_peak();
        let f = |om: f64| self.density(om) * w(om);
        let n = n + n % 2;
        if let SpectrumShape::Tabulated { .. } = self.shape {
            // Piecewise-linear density: Simpson on each table interval inside [a, b].
            let mut knots: Vec<f64> = self
                .nu
                .iter()
                .map(|v| v * wp)
                .filter(|&x| x > a && x < b)
                .collect();
            knots.insert(0, a);
            knots.push(b);
            return knots
                .windows(2)
                .map(|p| simpson_log(f, p[0], p[1], 8))
                .sum();
        }
        if a < wp && wp < b {
            simpson_log(f, a, wp, n) + simpson_log(f, wp, b, n)
        } else {
            simpson_log(f, a, b, n)
        }
    }
}

fn check_positive(field: &str, v: f64, unit: &str) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            format!("must be a finite number > 0 {unit}, got {v}"),
        ))
    }
}

/// ∫ νᵖ y(ν) dν over [x₀, x₁] for y linear between (x₀, y₀) and (x₁, y₁), in closed form.
fn linear_piece_moment(x: &[f64], y: &[f64], p: i32) -> f64 {
    let beta = (y[1] - y[0]) / (x[1] - x[0]);
    let alpha = y[0] - beta * x[0];
    // ∫ νᵖ (α + βν) dν = α F_p + β F_{p+1}, F_q = ∫ν^q dν.
    let prim = |q: i32| -> f64 {
        if q == -1 {
            (x[1] / x[0]).ln()
        } else {
            (x[1].powi(q + 1) - x[0].powi(q + 1)) / (q + 1) as f64
        }
    };
    alpha * prim(p) + beta * prim(p + 1)
}

/// I₋₁…I₂ of the unit shape, and for a table the abscissae ν = ω/ω_peak.
fn unit_integrals(shape: &SpectrumShape) -> ([f64; 4], Vec<f64>) {
    let powers = [-1.0, 0.0, 1.0, 2.0];
    match shape {
        SpectrumShape::Tabulated { omega, density } => {
            let ip = (0..density.len()).fold(0, |b, i| if density[i] > density[b] { i } else { b });
            let nu: Vec<f64> = omega.iter().map(|w| w / omega[ip]).collect();
            let mut out = [0.0; 4];
            for (k, p) in [-1i32, 0, 1, 2].into_iter().enumerate() {
                out[k] = nu
                    .windows(2)
                    .zip(density.windows(2))
                    .map(|(x, y)| linear_piece_moment(x, y, p))
                    .sum();
            }
            (out, nu)
        }
        _ => {
            let (g, sl, sh) = match shape {
                SpectrumShape::Jonswap {
                    gamma,
                    sigma_low,
                    sigma_high,
                } => (*gamma, *sigma_low, *sigma_high),
                _ => (1.0, 0.07, 0.09),
            };
            let mut out = [0.0; 4];
            for (k, p) in powers.iter().enumerate() {
                let f = |v: f64| unit_parametric(v, g, sl, sh) * v.powf(*p);
                // Beyond NU_MAX, γ^r = 1 and exp(−1.25 ν⁻⁴) = 1 − O(10⁻⁹): ∫ ν^{p−5} = ν^{p−4}/(4−p).
                let tail = NU_MAX.powf(p - 4.0) / (4.0 - p);
                out[k] =
                    simpson_log(f, NU_MIN, 1.0, 4000) + simpson_log(f, 1.0, NU_MAX, 8000) + tail;
            }
            (out, Vec::new())
        }
    }
}

/// The ratio Te/Tp of a shape, computed numerically.
pub fn te_over_tp(shape: &SpectrumShape) -> Result<f64> {
    shape.validate()?;
    let (i, _) = unit_integrals(shape);
    Ok(i[0] / i[1])
}

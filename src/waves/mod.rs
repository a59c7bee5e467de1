//! Sea states and the wave excitation in time (model.md section 1, thesis sections 2.2.2 and 3.1).
//!
//! ```
//! use wecstudy::hydro::HydroData;
//! use wecstudy::waves::{Discretisation, Ramp, SeaState, SpectrumShape, WaveExcitation};
//! fn excitation_for(hydro: &HydroData) -> wecstudy::Result<WaveExcitation> {
//!     let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), 2.0, 7.0); // Hs = 2 m, Te = 7 s
//!     let disc = Discretisation::new(1200.0, 42);                           // duration, seed
//!     let d = sea.components(hydro.omega_range(), &disc)?;                  // + d.warnings
//!     WaveExcitation::new(&d.components, hydro, 1200.0, Ramp { duration: 30.0 })
//! }
//! // then, in the integrator: let eta = exc.eval(t, &mut force); // η(t), τexc(t) per DOF
//! ```
//!
//! - [`spectrum`]: JONSWAP / Pierson–Moskowitz / tabulated spectra, Tp ↔ Te ↔ Tz.
//! - [`SeaState::components`]: the discretisation into [`WaveComponents`] with seeded
//!   random phases (ChaCha8, portable: the same seed gives the same sea everywhere).
//! - [`excitation`]: τexc(t) [3.5] and η(t) precomputed once, interpolated in O(1).
//! - [`synthesis`]: the sums of sinusoids on the excitation's grid, by inverse FFT.
//! - [`measured`]: a measured elevation record or a tabulated spectrum from CSV text.
//! - [`flux`]: the wave power flux per metre of crest.
//! - [`field`]: the incident field in space: η(x, y, t) and the pressure p(x, y, z, t).
//! - [`fk_surge`]: the Froude–Krylov force on a surging and heaving axisymmetric hull, summed
//!   per component at run time (the fast evaluation in surge + heave).
//! - [`sincos`]: sin and cos of a block of phases, vectorised (what those sums spend on).
//!
//! Warnings (energy lost outside the BEM range, …) are returned as data in
//! [`Discretised::warnings`]; nothing here prints.

pub mod excitation;
pub mod field;
pub mod fk_surge;
pub mod flux;
pub mod measured;
pub mod sincos;
pub mod spectrum;
pub mod synthesis;

pub use excitation::WaveExcitation;
pub use flux::{power_flux_irregular, power_flux_regular, wave_number};
pub use measured::ElevationRecord;
pub use spectrum::{Normalisation, Spectrum, SpectrumShape, te_over_tp};

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

use crate::{Error, Result};

/// Wave components at the body's origin: η(t) = Σ aₙ cos(ωₙ t + θₙ) [2.22] (x = 0).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WaveComponents {
    /// ωₙ, rad/s.
    pub omega: Vec<f64>,
    /// aₙ, m.
    pub amplitude: Vec<f64>,
    /// θₙ, rad.
    pub phase: Vec<f64>,
}

impl WaveComponents {
    /// Number of components.
    pub fn len(&self) -> usize {
        self.omega.len()
    }
    /// True when there is no component.
    pub fn is_empty(&self) -> bool {
        self.omega.is_empty()
    }
    /// The discrete m₀ = Σ aₙ²/2, m².
    pub fn m0(&self) -> f64 {
        self.amplitude.iter().map(|a| 0.5 * a * a).sum()
    }
    /// The discrete m₋₁ = Σ aₙ²/(2ωₙ), m²·s/rad.
    pub fn m_minus1(&self) -> f64 {
        self.amplitude
            .iter()
            .zip(&self.omega)
            .map(|(a, w)| 0.5 * a * a / w)
            .sum()
    }
    /// Hm0 = 4√m₀ of the components, m.
    pub fn hm0(&self) -> f64 {
        4.0 * self.m0().sqrt()
    }
    /// Te = 2π m₋₁/m₀ of the components, s.
    pub fn te(&self) -> f64 {
        TAU * self.m_minus1() / self.m0()
    }
    /// η(t) by the direct sum [2.22] — O(n), the reference that [`WaveExcitation`] interpolates.
    pub fn elevation_direct(&self, t: f64) -> f64 {
        (0..self.len())
            .map(|n| self.amplitude[n] * (self.omega[n] * t + self.phase[n]).cos())
            .sum()
    }
    /// Checks lengths and values; errors name the field.
    pub fn validate(&self) -> Result<()> {
        let n = self.omega.len();
        if n == 0 {
            return Err(Error::invalid("omega", "no wave components"));
        }
        if self.amplitude.len() != n || self.phase.len() != n {
            return Err(Error::invalid(
                "amplitude",
                format!(
                    "{} frequencies, {} amplitudes, {} phases",
                    n,
                    self.amplitude.len(),
                    self.phase.len()
                ),
            ));
        }
        for i in 0..n {
            if !(self.omega[i].is_finite() && self.omega[i] > 0.0) {
                return Err(Error::invalid(
                    "omega",
                    format!("component {}: ω = {} must be > 0", i + 1, self.omega[i]),
                ));
            }
            if !(self.amplitude[i].is_finite() && self.amplitude[i] >= 0.0) {
                return Err(Error::invalid(
                    "amplitude",
                    format!("component {}: a = {} must be ≥ 0", i + 1, self.amplitude[i]),
                ));
            }
            if !self.phase[i].is_finite() {
                return Err(Error::invalid(
                    "phase",
                    format!("component {}: θ = {} is not finite", i + 1, self.phase[i]),
                ));
            }
        }
        Ok(())
    }
}

/// The start-up ramp 0.5(1 − cos(π t / T_r)) for t < T_r, 1 after; it multiplies η and τexc alike.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ramp {
    /// T_r, s (0: no ramp).
    pub duration: f64,
}

impl Ramp {
    /// The ramp factor at time `t` (0 for t ≤ 0 when T_r > 0).
    pub fn factor(&self, t: f64) -> f64 {
        if self.duration <= 0.0 || t >= self.duration {
            1.0
        } else if t <= 0.0 {
            0.0
        } else {
            0.5 * (1.0 - (std::f64::consts::PI * t / self.duration).cos())
        }
    }
    /// d/dt of [`Ramp::factor`]: ½ (π/T_r) sin(π t / T_r) for 0 < t < T_r, 0 elsewhere, 1/s.
    pub fn rate(&self, t: f64) -> f64 {
        if self.duration <= 0.0 || t >= self.duration || t <= 0.0 {
            0.0
        } else {
            let w = std::f64::consts::PI / self.duration;
            0.5 * w * (w * t).sin()
        }
    }
    /// Checks that the duration is finite and ≥ 0.
    pub fn validate(&self) -> Result<()> {
        if self.duration.is_finite() && self.duration >= 0.0 {
            Ok(())
        } else {
            Err(Error::invalid(
                "ramp.duration",
                format!("must be ≥ 0 s, got {}", self.duration),
            ))
        }
    }
}

/// The time window over which averages (mean power) are taken: after the ramp and a transient.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AveragingWindow {
    /// Start, s.
    pub start: f64,
    /// End, s.
    pub end: f64,
}

impl AveragingWindow {
    /// [T_r + `transient`, `t_end`]; an error when that leaves nothing to average over.
    pub fn after_ramp(ramp: Ramp, transient: f64, t_end: f64) -> Result<AveragingWindow> {
        let start = ramp.duration.max(0.0) + transient.max(0.0);
        if !(t_end.is_finite() && t_end > start) {
            return Err(Error::invalid(
                "duration",
                format!(
                    "{t_end} s leaves no averaging window after the ramp and transient ({start} s)"
                ),
            ));
        }
        Ok(AveragingWindow { start, end: t_end })
    }
    /// Length of the window, s.
    pub fn length(&self) -> f64 {
        self.end - self.start
    }
}

/// A sea state as a study file describes one (`kind = "regular" | "irregular"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SeaState {
    /// A regular wave η = (H/2) cos(ωt) [2.21].
    Regular {
        /// Wave height H, m.
        height: f64,
        /// Period T, s.
        period: f64,
    },
    /// Long-crested irregular waves from a spectrum, named by Hs (= Hm0) and Te as in the
    /// thesis and in IEC power matrices ([`SeaState::irregular_from_tp`] / `_from_tz` convert).
    Irregular {
        /// The spectral shape.
        spectrum: SpectrumShape,
        /// Significant wave height Hs = Hm0, m.
        hs: f64,
        /// Energy period Te = m₋₁/m₀, s.
        te: f64,
        /// How the level is set ([`Normalisation::Exact`] by default).
        #[serde(default)]
        normalisation: Normalisation,
    },
    /// A measured elevation record at the buoy (built in code from [`ElevationRecord::parse_csv`]).
    #[serde(skip)]
    Measured(ElevationRecord),
}

/// How an irregular sea is cut into components.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Discretisation {
    /// The simulated time, s: with the default count the spacing satisfies 2π/Δω ≥ duration,
    /// so the record does not repeat within it.
    pub duration: f64,
    /// Seed of the ChaCha8 generator of the phases (a u64: a non-integer is rejected).
    pub seed: u64,
    /// Lowest frequency, rad/s (default: the BEM data's lowest).
    #[serde(default)]
    pub omega_min: Option<f64>,
    /// Highest frequency, rad/s (default: the BEM data's highest).
    #[serde(default)]
    pub omega_max: Option<f64>,
    /// Number of components (default ⌈(ω_max − ω_min) · duration / 2π⌉). If fewer than that,
    /// each frequency is drawn at random inside its bin (uneven spacing, no repetition).
    #[serde(default)]
    pub n_components: Option<usize>,
    /// Rayleigh-distributed amplitudes (off by default: deterministic amplitudes √(2SΔω)).
    #[serde(default)]
    pub random_amplitudes: bool,
    /// Fraction of m₀ outside the band above which a warning is returned (default 10⁻⁴).
    #[serde(default = "default_warn_loss")]
    pub warn_loss: f64,
    /// Fraction of m₀ outside the band above which the sea state is rejected (default 10⁻²).
    #[serde(default = "default_max_loss")]
    pub max_loss: f64,
}

fn default_warn_loss() -> f64 {
    1e-4
}
fn default_max_loss() -> f64 {
    1e-2
}

impl Discretisation {
    /// Defaults for a record of `duration` s and a seed.
    ///
    /// Thresholds on the energy outside the band: the mean absorbed power of a linear
    /// device scales with m₀, so losing 1 % of m₀ biases a power-matrix cell by up to ~1 %,
    /// the order of the differences a study compares (phase control vs damping) — an error.
    /// Above 0.01 % the bias is still far below the seed-to-seed scatter of a 20-min record
    /// (a few %), but worth stating — a warning.
    pub fn new(duration: f64, seed: u64) -> Discretisation {
        Discretisation {
            duration,
            seed,
            omega_min: None,
            omega_max: None,
            n_components: None,
            random_amplitudes: false,
            warn_loss: default_warn_loss(),
            max_loss: default_max_loss(),
        }
    }
}

/// Converts a seed given as a number (e.g. from JSON or a float field) to a u64, rejecting
/// non-integers, negatives and NaN with an error naming `field`.
pub fn seed_from_f64(field: &str, value: f64) -> Result<u64> {
    if value.is_finite() && value >= 0.0 && value.fract() == 0.0 && value <= u64::MAX as f64 {
        Ok(value as u64)
    } else {
        Err(Error::invalid(
            field,
            format!("a seed must be a non-negative integer, got {value}"),
        ))
    }
}

/// The components of a sea state, with what the discretisation lost.
#[derive(Debug, Clone, PartialEq)]
pub struct Discretised {
    /// The components.
    pub components: WaveComponents,
    /// The spectrum they come from (irregular seas).
    pub spectrum: Option<Spectrum>,
    /// Fraction of m₀ outside the band (0 for regular waves).
    pub m0_fraction_lost: f64,
    /// Warnings for the user (e.g. energy truncated); the library does not print them.
    pub warnings: Vec<String>,
}

impl SeaState {
    /// An irregular sea of shape `spectrum`, Hs (m) and Te (s), exactly normalised.
    pub fn irregular(spectrum: SpectrumShape, hs: f64, te: f64) -> SeaState {
        SeaState::Irregular {
            spectrum,
            hs,
            te,
            normalisation: Normalisation::Exact,
        }
    }
    /// From Hs and the peak period Tp: Te = Tp · (Te/Tp of the shape).
    pub fn irregular_from_tp(spectrum: SpectrumShape, hs: f64, tp: f64) -> Result<SeaState> {
        let s = Spectrum::new(spectrum, hs, tp, Normalisation::Exact)?;
        Ok(SeaState::irregular(s.shape().clone(), hs, s.te()))
    }
    /// From Hs and the mean zero-crossing period Tz.
    pub fn irregular_from_tz(spectrum: SpectrumShape, hs: f64, tz: f64) -> Result<SeaState> {
        let s = Spectrum::from_tz(spectrum, hs, tz, Normalisation::Exact)?;
        Ok(SeaState::irregular(s.shape().clone(), hs, s.te()))
    }

    /// Checks the values; errors name the field (`height`, `period`, `hs`, `te`, `gamma`, …).
    pub fn validate(&self) -> Result<()> {
        match self {
            SeaState::Regular { height, period } => {
                positive("height", *height, "m")?;
                positive("period", *period, "s")
            }
            SeaState::Irregular {
                spectrum,
                hs,
                te,
                normalisation,
            } => Spectrum::from_te(spectrum.clone(), *hs, *te, *normalisation).map(|_| ()),
            SeaState::Measured(r) => r.validate(),
        }
    }

    /// The spectrum of an irregular sea (`None` otherwise).
    pub fn spectrum(&self) -> Result<Option<Spectrum>> {
        match self {
            SeaState::Irregular {
                spectrum,
                hs,
                te,
                normalisation,
            } => Spectrum::from_te(spectrum.clone(), *hs, *te, *normalisation).map(Some),
            _ => {
                self.validate()?;
                Ok(None)
            }
        }
    }

    /// Wave power flux per metre of crest, W/m (see [`flux`]).
    pub fn power_flux(&self, rho: f64, g: f64, depth: Option<f64>) -> Result<f64> {
        match self {
            SeaState::Regular { height, period } => {
                power_flux_regular(rho, g, *height, *period, depth)
            }
            SeaState::Irregular { .. } => match self.spectrum()? {
                Some(s) => power_flux_irregular(rho, g, &s, depth),
                None => Err(Error::numerical("irregular sea state without a spectrum")),
            },
            SeaState::Measured(r) => {
                let c = r.to_components((0.0, f64::INFINITY), 1.0, 1.0)?.components;
                Ok(flux::power_flux_components(rho, g, &c, depth))
            }
        }
    }

    /// Cuts the sea state into components inside `band` (rad/s, usually
    /// `hydro.omega_range()`, where F̂exc is known).
    ///
    /// Irregular seas: the band is split into bins of equal width Δω; each component
    /// carries the energy of its bin, aₙ = √(2 ∫_bin S dω) (so Σ aₙ²/2 is m₀ of the band
    /// to quadrature accuracy), at the frequency ωₙ = ∫_bin S dω / ∫_bin S/ω dω (so
    /// Σ aₙ²/(2ωₙ) is m₋₁ of the band), with a phase θₙ uniform on [0, 2π) from
    /// ChaCha8 seeded with `disc.seed` [2.22]. Energy outside the band is lost: a warning
    /// above `disc.warn_loss` of m₀, an error above `disc.max_loss`.
    pub fn components(&self, band: (f64, f64), disc: &Discretisation) -> Result<Discretised> {
        let (lo, hi) = effective_band(band, disc)?;
        match self {
            SeaState::Regular { height, period } => {
                self.validate()?;
                let w = TAU / period;
                if w < lo * (1.0 - 1e-12) || w > hi * (1.0 + 1e-12) {
                    return Err(Error::invalid(
                        "period",
                        format!(
                            "ω = 2π/{period} = {w:.4} rad/s is outside the frequency band {lo:.4} … {hi:.4} rad/s"
                        ),
                    ));
                }
                Ok(Discretised {
                    components: WaveComponents {
                        omega: vec![w],
                        amplitude: vec![0.5 * height],
                        phase: vec![0.0],
                    },
                    spectrum: None,
                    m0_fraction_lost: 0.0,
                    warnings: Vec::new(),
                })
            }
            SeaState::Irregular { .. } => {
                let s = self
                    .spectrum()?
                    .ok_or_else(|| Error::numerical("irregular sea state without a spectrum"))?;
                discretise(&s, lo, hi, disc)
            }
            SeaState::Measured(r) => r.to_components((lo, hi), disc.warn_loss, disc.max_loss),
        }
    }
}

fn positive(field: &str, v: f64, unit: &str) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            format!("must be a finite number > 0 {unit}, got {v}"),
        ))
    }
}

fn effective_band(band: (f64, f64), disc: &Discretisation) -> Result<(f64, f64)> {
    let lo = disc.omega_min.map_or(band.0, |w| w.max(band.0));
    let hi = disc.omega_max.map_or(band.1, |w| w.min(band.1));
    for (f, v) in [("omega_min", lo), ("omega_max", hi)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::invalid(
                f,
                format!("must be finite and > 0 rad/s, got {v}"),
            ));
        }
    }
    if hi <= lo {
        return Err(Error::invalid(
            "omega_max",
            format!("the band {lo} … {hi} rad/s is empty"),
        ));
    }
    for (f, v) in [("warn_loss", disc.warn_loss), ("max_loss", disc.max_loss)] {
        if !(v.is_finite() && (0.0..1.0).contains(&v)) {
            return Err(Error::invalid(
                f,
                format!("must be a fraction in [0, 1), got {v}"),
            ));
        }
    }
    Ok((lo, hi))
}

/// Checks the energy lost outside the band against the thresholds; returns the warnings.
pub(crate) fn check_loss(
    lost: f64,
    lo: f64,
    hi: f64,
    warn: f64,
    max: f64,
    what: &str,
) -> Result<Vec<String>> {
    let msg = format!(
        "{:.4} % of m0 of the {what} lies outside the frequency band {lo:.4} … {hi:.4} rad/s (where the BEM data are) and is dropped",
        100.0 * lost
    );
    if lost > max {
        return Err(Error::invalid(
            "sea_state",
            format!("{msg}; more than {:.4} % is rejected", 100.0 * max),
        ));
    }
    Ok(if lost > warn { vec![msg] } else { Vec::new() })
}

fn discretise(s: &Spectrum, lo: f64, hi: f64, disc: &Discretisation) -> Result<Discretised> {
    if !(disc.duration.is_finite() && disc.duration > 0.0) {
        return Err(Error::invalid(
            "duration",
            format!("must be > 0 s, got {}", disc.duration),
        ));
    }
    let m0 = s.moment(0)?;
    let n_norepeat = ((hi - lo) * disc.duration / TAU).ceil().max(1.0);
    if n_norepeat > 5.0e6 {
        return Err(Error::invalid(
            "duration",
            format!(
                "{} s over {lo:.3} … {hi:.3} rad/s needs {n_norepeat:.0} components; shorten it",
                disc.duration
            ),
        ));
    }
    let n = match disc.n_components {
        Some(0) => return Err(Error::invalid("n_components", "must be ≥ 1")),
        Some(n) => n,
        None => n_norepeat as usize,
    };
    let uneven = (n as f64) < n_norepeat;
    let dw = (hi - lo) / n as f64;
    let mut rng = ChaCha8Rng::seed_from_u64(disc.seed);
    let mut c = WaveComponents::default();
    let mut band_m0 = 0.0;
    for i in 0..n {
        let (a, b) = (
            lo + dw * i as f64,
            if i + 1 == n {
                hi
            } else {
                lo + dw * (i + 1) as f64
            },
        );
        // Draws are made in a fixed order for every bin, so the sea depends on the seed only.
        let theta = rng.random::<f64>() * TAU;
        let rayleigh = if disc.random_amplitudes {
            (-(1.0 - rng.random::<f64>()).ln()).sqrt()
        } else {
            1.0
        };
        let jitter = if uneven {
            Some(rng.random::<f64>())
        } else {
            None
        };
        let e = s.integrate(a, b, 16, |_| 1.0);
        band_m0 += e;
        if e <= 0.0 {
            continue;
        }
        let w = match jitter {
            Some(u) => a + u * (b - a),
            None => e / s.integrate(a, b, 16, |w| 1.0 / w),
        };
        c.omega.push(w);
        c.amplitude.push((2.0 * e).sqrt() * rayleigh);
        c.phase.push(theta);
    }
    let lost = (1.0 - band_m0 / m0).max(0.0);
    let warnings = check_loss(lost, lo, hi, disc.warn_loss, disc.max_loss, "spectrum")?;
    if c.is_empty() {
        return Err(Error::invalid(
            "sea_state",
            format!("the spectrum has no energy in {lo} … {hi} rad/s"),
        ));
    }
    Ok(Discretised {
        components: c,
        spectrum: Some(s.clone()),
        m0_fraction_lost: lost,
        warnings,
    })
}

//! The radiation fit checked where it is used: the frequency-domain power of the optimal
//! damper with the fitted A and B against the same with the data's, over the band the sea
//! states span, and the fit redone (more states, then the band weighted) until that error is
//! within a tolerance — else a warning naming the frequency and the error.
//!
//! ```no_run
//! use wecstudy::hydro::HydroData;
//! use wecstudy::radiation::FitOptions;
//! use wecstudy::simulation::{config::DeviceConfig, fit_check};
//! # fn main() -> wecstudy::Result<()> {
//! let hydro = HydroData::builtin()?;
//! let body = DeviceConfig::default().body(&hydro)?;
//! let band = (0.5, 1.5);                                   // rad/s
//! let (rf, check) = fit_check::fit_checked(&body, &hydro, &FitOptions::default(), band, 0.0, 0.01)?;
//! println!("{}", check.describe());                          // worst power error and where
//! # Ok(()) }
//! ```
//!
//! # The measure
//! At each frequency ω of the band (the data frequencies inside it and its ends), with the
//! heave impedance Z(ω) of [`FrequencyDomain::heave_impedance`] (other DOFs free) and the
//! damper B_opt = |Z_data(ω)| that a frequency-domain tuning on the data chooses, the error
//! is P_fit/P_data − 1 with P = ½ B_opt |F̂/(Z + B_opt)|² per unit amplitude: the relative
//! difference between what a time-domain run (whose radiation is the fit) absorbs and what
//! the data say it should. A global R² does not bound it: near a lightly damped resonance Z
//! is almost B alone and B a tiny part of its peak (see `radiation::fit::quality`).
//!
//! Frequencies where the data cleaning replaced an irregular-frequency spike are listed and
//! left out of the worst error: the data there are the artefact, not the body.

use crate::body::Body;
use crate::hydro::HydroData;
use crate::radiation::fit::{BandWeight, fitted_hydro, spike_frequencies};
use crate::radiation::{FitOptions, RadiationFit, fit};
use crate::simulation::frequency_domain::FrequencyDomain;
use crate::waves::SeaState;
use crate::{Error, Result};

/// The default tolerance on the optimal damper's power error over the band: 1 %.
pub const DEFAULT_POWER_TOLERANCE: f64 = 0.01;

/// The band weights tried (κ of [`BandWeight`]) when more states alone do not meet the
/// tolerance.
pub const STRENGTHS: [f64; 2] = [1.0, 10.0];

/// The fit's error at one frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointError {
    /// Frequency, rad/s.
    pub omega: f64,
    /// P_fit/P_data − 1 at the data's optimal damper (module docs).
    pub power_error: f64,
    /// |Z_fit − Z_data| / |Z_data| of the heave impedance.
    pub impedance_error: f64,
}

/// The outcome of [`check`]: the fit's error over a band.
#[derive(Debug, Clone, PartialEq)]
pub struct FitCheck {
    /// The band checked, rad/s (clipped to the data).
    pub band: (f64, f64),
    /// The tolerance on |power error|.
    pub tolerance: f64,
    /// The error at each frequency checked.
    pub points: Vec<PointError>,
    /// The largest |power error| outside irregular-frequency spikes.
    pub worst: PointError,
    /// Irregular-frequency spikes (rad/s) of the data inside the band, cleaned before the fit.
    pub spikes: Vec<f64>,
    /// Total radiation states of the fit checked.
    pub states: usize,
    /// κ of the band weight the fit was made with (`None`: unweighted).
    pub weighted: Option<f64>,
}

impl FitCheck {
    /// Whether the worst power error is within the tolerance.
    pub fn passed(&self) -> bool {
        self.worst.power_error.abs() <= self.tolerance
    }

    /// One line: the worst error, where, and against what.
    pub fn describe(&self) -> String {
        let mut s = format!(
            "optimal-damper power error {:+.2} % at ω = {:.4} rad/s (impedance {:.2} %), worst over {:.4}–{:.4} rad/s ({} frequencies), tolerance {:.2} %, {} states{}",
            100.0 * self.worst.power_error,
            self.worst.omega,
            100.0 * self.worst.impedance_error,
            self.band.0,
            self.band.1,
            self.points.len(),
            100.0 * self.tolerance,
            self.states,
            self.weighted
                .map_or(String::new(), |k| format!(", band-weighted (κ = {k})"))
        );
        if !self.spikes.is_empty() {
            let w: Vec<String> = self.spikes.iter().map(|w| format!("{w:.4}")).collect();
            s.push_str(&format!(
                "; irregular-frequency spike(s) of the data at ω = {} rad/s (a BEM artefact, cleaned before the fit, not counted)",
                w.join(", ")
            ));
        }
        s
    }

    /// The flag of a study's cell whose band this check failed, for its record's message;
    /// `None` when it passed.
    pub fn cell_note(&self) -> Option<String> {
        (!self.passed()).then(|| {
            format!(
                "FIT OFF IN THIS CELL'S BAND: the radiation fit's optimal-damper power error is {:+.2} % at ω = {:.4} rad/s (over {:.4}–{:.4} rad/s; tolerance {:.2} %): the cell's power is off by about as much",
                100.0 * self.worst.power_error,
                self.worst.omega,
                self.band.0,
                self.band.1,
                100.0 * self.tolerance
            )
        })
    }

    /// The warning a run prints when the check failed, `None` when it passed.
    pub fn warning(&self) -> Option<String> {
        (!self.passed()).then(|| {
            format!(
                "the radiation fit is off where this run lives: {} — the time-domain power is off by about as much; try device.radiation.order, a cut-off (device.radiation.omega_max_rad_s) below irregular frequencies, or device.radiation.method = \"convolution\"",
                self.describe()
            )
        })
    }
}

/// The spectral density, as a fraction of its peak, above which an irregular sea's
/// frequencies count in its band: 5 % keeps 0.72–1.80 ω_p of a JONSWAP (γ = 3.3) spectrum,
/// 92 % of its m₀ (Pierson–Moskowitz: 0.67–2.32 ω_p, 96 %); the tails outside carry little
/// power, and a per-frequency tolerance there would fail fits for nothing.
pub const BAND_DENSITY_FRACTION: f64 = 0.05;

/// The band of wave frequencies (rad/s) a sea state spans: ω of a regular wave; the
/// frequencies where an irregular sea's spectral density exceeds [`BAND_DENSITY_FRACTION`] of
/// its peak; `None` for a measured record (its band is the data's).
pub fn sea_band(sea: &SeaState) -> Result<Option<(f64, f64)>> {
    match sea {
        SeaState::Regular { period, .. } => {
            let w = std::f64::consts::TAU / period;
            Ok(Some((w, w)))
        }
        SeaState::Measured(_) => Ok(None),
        SeaState::Irregular { .. } => {
            let Some(spec) = sea.spectrum()? else {
                return Ok(None);
            };
            let wp = spec.omega_peak();
            // A log grid from ω_p/10 to 10 ω_p, fine enough to place the ends to 0.5 %.
            let grid: Vec<f64> = (0..=920)
                .map(|k| wp * 10f64.powf(-1.0 + k as f64 / 460.0))
                .collect();
            let s: Vec<f64> = grid.iter().map(|&w| spec.density(w)).collect();
            let peak = s.iter().copied().fold(0.0, f64::max);
            let inside = |k: &usize| s[*k] >= BAND_DENSITY_FRACTION * peak;
            let lo = (0..grid.len()).find(inside);
            let hi = (0..grid.len()).rev().find(inside);
            Ok(lo.zip(hi).map(|(a, b)| (grid[a], grid[b])))
        }
    }
}

/// The smallest band holding both `a` and `b`.
pub fn band_union(a: Option<(f64, f64)>, b: Option<(f64, f64)>) -> Option<(f64, f64)> {
    match (a, b) {
        (Some(x), Some(y)) => Some((x.0.min(y.0), x.1.max(y.1))),
        (x, None) | (None, x) => x,
    }
}

/// The frequencies checked on `band`: its ends and the data frequencies between them.
fn band_points(hydro: &HydroData, band: (f64, f64)) -> Vec<f64> {
    let mut w: Vec<f64> = std::iter::once(band.0)
        .chain(
            hydro
                .omega
                .iter()
                .copied()
                .filter(|&w| w > band.0 && w < band.1),
        )
        .chain(std::iter::once(band.1))
        .collect();
    w.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs());
    w
}

/// `band` (rad/s) clipped to the data of `hydro`; an error naming `field` when it is not a
/// band or misses the data entirely.
pub fn clip_band(hydro: &HydroData, band: (f64, f64), field: &str) -> Result<(f64, f64)> {
    let (lo, hi) = hydro.omega_range();
    if !(band.0.is_finite() && band.1.is_finite() && band.0 > 0.0 && band.1 >= band.0) {
        return Err(Error::invalid(
            field,
            format!(
                "[{}, {}] rad/s is not a band (0 < low ≤ high)",
                band.0, band.1
            ),
        ));
    }
    if band.1 < lo || band.0 > hi {
        return Err(Error::invalid(
            field,
            format!(
                "[{:.4}, {:.4}] rad/s is outside the data of {} ({lo:.4} … {hi:.4} rad/s)",
                band.0, band.1, hydro.source
            ),
        ));
    }
    Ok((band.0.max(lo), band.1.min(hi)))
}

/// The error of `rf` over `band` (rad/s, inside the data) for `body` on `hydro` (both reduced
/// to the same DOFs) with the PTO spring `k_pto` on heave (module docs).
pub fn check(
    body: &Body,
    hydro: &HydroData,
    rf: &RadiationFit,
    band: (f64, f64),
    k_pto: f64,
    tolerance: f64,
) -> Result<FitCheck> {
    let band = clip_band(hydro, band, "band")?;
    let omega = band_points(hydro, band);
    let data = FrequencyDomain::from_parts(body.clone(), hydro.clone())?;
    let seen = FrequencyDomain::from_parts(body.clone(), fitted_hydro(hydro, rf, &omega)?)?;
    let spikes: Vec<f64> = spike_frequencies(rf)
        .into_iter()
        .filter(|&w| w >= band.0 && w <= band.1)
        .collect();
    // A spike is one data point: the linear interpolation reaches to its neighbours.
    let near_spike = |w: f64| {
        spike_frequencies(rf).iter().any(|&s| {
            let k = hydro.omega.partition_point(|&x| x < s);
            let lo = hydro.omega[k.saturating_sub(1)];
            let hi = hydro.omega[(k + 1).min(hydro.omega.len() - 1)];
            w > lo && w < hi
        })
    };
    let mut points = Vec::with_capacity(omega.len());
    for &w in &omega {
        let (zd, fd) = data.heave_impedance(w, k_pto)?;
        let (zf, ff) = seen.heave_impedance(w, k_pto)?;
        let b = zd.norm();
        let pd = 0.5 * b * (fd / (zd + b)).norm_sqr();
        let pf = 0.5 * b * (ff / (zf + b)).norm_sqr();
        points.push(PointError {
            omega: w,
            power_error: pf / pd - 1.0,
            impedance_error: (zf - zd).norm() / zd.norm(),
        });
    }
    let worst = points
        .iter()
        .filter(|p| !near_spike(p.omega))
        .copied()
        .max_by(|a, b| a.power_error.abs().total_cmp(&b.power_error.abs()))
        .or_else(|| points.first().copied())
        .ok_or_else(|| Error::numerical("no frequency to check the fit at"))?;
    Ok(FitCheck {
        band,
        tolerance,
        points,
        worst,
        spikes,
        states: rf.pairs.iter().map(|p| p.order).sum(),
        weighted: None,
    })
}

/// The error of `rf` over the band of `sea` ([`sea_band`], clipped to the data): `None` for a
/// measured sea or a band outside the data of `hydro`, where there is nothing to check.
pub fn check_sea(
    body: &Body,
    hydro: &HydroData,
    rf: &RadiationFit,
    sea: &SeaState,
    k_pto: f64,
    tolerance: f64,
) -> Result<Option<FitCheck>> {
    let (lo, hi) = hydro.omega_range();
    match sea_band(sea)? {
        Some(band) if band.1 >= lo && band.0 <= hi => {
            check(body, hydro, rf, band, k_pto, tolerance).map(Some)
        }
        _ => Ok(None),
    }
}

/// The band weight on heave's diagonal for `body` on `hydro`: |Z_data| at the data
/// frequencies of `band`.
fn heave_weight(
    body: &Body,
    hydro: &HydroData,
    band: (f64, f64),
    k_pto: f64,
    strength: f64,
) -> Result<BandWeight> {
    let data = FrequencyDomain::from_parts(body.clone(), hydro.clone())?;
    let impedance = band_points(hydro, band)
        .into_iter()
        .map(|w| Ok((w, data.heave_impedance(w, k_pto)?.0.norm())))
        .collect::<Result<Vec<_>>>()?;
    Ok(BandWeight {
        pair: (body.heave, body.heave),
        impedance,
        strength,
    })
}

/// Orders in a row without a gain of [`SIGNIFICANT_GAIN`] in the worst power error after
/// which the search of [`fit_checked`] stops (as the R² search does, `radiation::fit`).
pub const PATIENCE: usize = 3;
/// A fit counts as better when it removes this fraction of the best worst error so far.
pub const SIGNIFICANT_GAIN: f64 = 0.25;

/// Fits the radiation of `hydro` with `opts` and checks it on `band` ([`check`]). When the
/// check fails and the order is automatic, tries, order by order from the one chosen, the
/// next order unweighted and the band weighted (κ = 1, then 10, [`BandWeight`]), and keeps
/// the first fit within `tolerance`; else, when [`PATIENCE`] orders in a row bring no
/// significant gain or at `opts.max_order`, the one of least error (its check then fails,
/// for the caller to warn). A fixed `opts.order` is kept as given.
pub fn fit_checked(
    body: &Body,
    hydro: &HydroData,
    opts: &FitOptions,
    band: (f64, f64),
    k_pto: f64,
    tolerance: f64,
) -> Result<(RadiationFit, FitCheck)> {
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(Error::invalid(
            "device.radiation.power_tolerance",
            format!("{tolerance} must be a finite fraction > 0"),
        ));
    }
    let band = clip_band(hydro, band, "device.radiation.check_band_rad_s")?;
    let rf = fit(hydro, opts)?;
    let c = check(body, hydro, &rf, band, k_pto, tolerance)?;
    if c.passed() || opts.order.is_some() {
        return Ok((rf, c));
    }
    let chosen = rf
        .pairs
        .iter()
        .map(|p| p.order)
        .max()
        .unwrap_or(opts.min_order);
    let mut best = (rf, c);
    let mut stale = 0;
    for order in chosen..=opts.max_order {
        let before = best.1.worst.power_error.abs();
        let unweighted = (order > chosen).then_some(None);
        for strength in unweighted
            .into_iter()
            .chain(STRENGTHS.iter().map(|&k| Some(k)))
        {
            let band_weight = match strength {
                Some(k) => Some(heave_weight(body, hydro, band, k_pto, k)?),
                None => None,
            };
            let o = FitOptions {
                order: Some(order),
                band_weight,
                ..opts.clone()
            };
            // An order that does not fit (below the R² floor) is skipped, not fatal.
            let Ok(rf) = fit(hydro, &o) else { continue };
            let mut c = check(body, hydro, &rf, band, k_pto, tolerance)?;
            c.weighted = strength;
            if c.passed() {
                return Ok((rf, c));
            }
            if c.worst.power_error.abs() < best.1.worst.power_error.abs() {
                best = (rf, c);
            }
        }
        let gain = (before - best.1.worst.power_error.abs()) / before;
        stale = if gain >= SIGNIFICANT_GAIN {
            0
        } else {
            stale + 1
        };
        if stale >= PATIENCE {
            break;
        }
    }
    Ok(best)
}

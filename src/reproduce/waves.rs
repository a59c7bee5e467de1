//! Fig. 2.6: the JONSWAP spectrum of the thesis's design sea state and one elevation record.
//!
//! ```no_run
//! let r = wecstudy::reproduce::waves::fig_2_6(&Default::default(), &Default::default())?;
//! assert!(r.record.tp > r.record.te);
//! # Ok::<(), wecstudy::Error>(())
//! ```

use super::{Context, Options, Reproduced};
use crate::Result;
use crate::reproduce::records::SpectrumRecord;
use crate::waves::{Discretisation, Normalisation, SeaState, Spectrum, SpectrumShape};

/// Fig. 2.6: the JONSWAP spectrum of the thesis's design sea state and one elevation record.
pub fn fig_2_6(opts: &Options, _ctx: &Context) -> Result<Reproduced<SpectrumRecord>> {
    let (hs, te, gamma, seed) = (2.26, 8.0, 3.3, 1);
    let shape = SpectrumShape::jonswap(gamma);
    let spectrum = Spectrum::from_te(shape.clone(), hs, te, Normalisation::Exact)?;
    let omega: Vec<f64> = (0..=600).map(|i| 0.2 + 2.0 * i as f64 / 600.0).collect();
    let density: Vec<f64> = omega.iter().map(|w| spectrum.density(*w)).collect();
    let duration = if opts.quick { 100.0 } else { 200.0 };
    let sea = SeaState::irregular(shape, hs, te);
    // a band well beyond the spectrum's energy (0.2–4 rad/s holds all but ~1e-4 of m0)
    let d = sea.components((0.2, 4.0), &Discretisation::new(duration, seed))?;
    let dt = 0.1;
    let n = (duration / dt).round() as usize;
    let t: Vec<f64> = (0..=n).map(|i| i as f64 * dt).collect();
    let eta: Vec<f64> = t
        .iter()
        .map(|t| d.components.elevation_direct(*t))
        .collect();
    let record = SpectrumRecord {
        hs,
        te,
        tp: spectrum.tp(),
        shape: format!("JONSWAP γ = {gamma}"),
        omega,
        density,
        t,
        eta: eta.clone(),
        seed,
    };
    let rms = (eta.iter().map(|e| e * e).sum::<f64>() / eta.len() as f64).sqrt();
    Ok(Reproduced {
        record,
        headline: format!(
            "Tp = {:.2} s (Te/Tp = {:.3}); {} components: Hm0 = {:.3} m, Te = {:.2} s; record 4·rms(η) = {:.2} m over {duration} s",
            spectrum.tp(),
            te / spectrum.tp(),
            d.components.len(),
            d.components.hm0(),
            d.components.te(),
            4.0 * rms
        ),
    })
}

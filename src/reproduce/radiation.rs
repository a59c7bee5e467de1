//! Fig. 4.5: the heave radiation force of the built-in buoy for a latched-like motion, by the
//! thesis's 2-state model, the automatically selected order and direct convolution.
//!
//! ```
//! let v = wecstudy::reproduce::radiation::latched_velocity(0.1, 8.0, 1.0, 4.0, 2.0);
//! assert_eq!(v.len(), 81);
//! assert!(v[20..40].iter().all(|x| *x == 0.0)); // held between strokes
//! ```

use super::{Context, Options, Reproduced};
use crate::Result;
use crate::hydro::HydroData;
use crate::radiation::{FitOptions, heave_radiation_forces};
use crate::reproduce::records::RadiationForces;

/// A latched-like heave velocity history: from rest, strokes of `stroke_s` seconds (half-sine
/// velocity, `travel_m` metres each, alternating up and down) released every `every_s`
/// seconds, held still in between — the broadband motion latching produces, and a hard
/// case for a low-order radiation model.
pub fn latched_velocity(
    dt: f64,
    duration: f64,
    stroke_s: f64,
    every_s: f64,
    travel_m: f64,
) -> Vec<f64> {
    let n = (duration / dt).round() as usize + 1;
    let peak = std::f64::consts::FRAC_PI_2 * travel_m / stroke_s;
    (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            let k = (t / every_s).floor();
            let local = t - k * every_s;
            let sign = if (k as i64) % 2 == 0 { 1.0 } else { -1.0 };
            if local < stroke_s {
                sign * peak * (std::f64::consts::PI * local / stroke_s).sin()
            } else {
                0.0
            }
        })
        .collect()
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

/// Fig. 4.5: the heave radiation force of the built-in buoy for a latched-like motion, by
/// the thesis's 2-state model, the automatically selected order, and direct convolution.
pub fn fig_4_5(opts: &Options, _ctx: &Context) -> Result<Reproduced<RadiationForces>> {
    let hydro = HydroData::builtin()?;
    let dt = 0.02;
    let duration = if opts.quick { 24.0 } else { 40.0 };
    // strokes of 1.4 s (about half the built-in buoy's natural period in heave) every 4 s
    // (half of T = 8 s), 3.2 m each: the amplitude and speed of the thesis's fig. 4.6
    let (stroke, every, travel) = (1.4, 4.0, 3.2);
    let v = latched_velocity(dt, duration, stroke, every, travel);
    // the high-order model at R² ≥ 0.999 on K (the thesis compared 2 states with 21)
    let opts = FitOptions {
        r2_target: 0.999,
        ..FitOptions::default()
    };
    let f = heave_radiation_forces(&hydro, dt, &v, 2, &opts)?;
    let low = format!(
        "{}-state fit (R² of K = {:.3})",
        f.low_fit.order, f.low_fit.r2_k
    );
    let high = format!(
        "{}-state fit (R² of K = {:.3})",
        f.high_fit.order, f.high_fit.r2_k
    );
    let record = RadiationForces {
        motion: format!(
            "Latched-like heave motion: {travel} m strokes of {stroke} s every {every} s, from rest"
        ),
        t: f.t.clone(),
        models: vec![(low, f.low_order.clone()), (high, f.high_order.clone())],
        exact: f.convolution.clone(),
    };
    let err = |m: &[f64]| {
        let e: Vec<f64> = m.iter().zip(&f.convolution).map(|(a, b)| a - b).collect();
        rms(&e) / rms(&f.convolution)
    };
    Ok(Reproduced {
        record,
        headline: format!(
            "RMS error relative to the convolution's RMS ({:.0} kN): {}-state {:.1} %, {}-state {:.2} %",
            rms(&f.convolution) / 1e3,
            f.low_fit.order,
            100.0 * err(&f.low_order),
            f.high_fit.order,
            100.0 * err(&f.high_order)
        ),
    })
}

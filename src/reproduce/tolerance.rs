//! Fig. 4.4: the tolerance study (phase control, regular and irregular), reference atol 1e-10.
//!
//! ```no_run
//! use wecstudy::reproduce::{Context, Options, tolerance};
//! let r = tolerance::fig_4_4(&Options { quick: true }, &Context::default())?;
//! assert_eq!(r.record.atol.len(), r.record.rms_regular.len());
//! # Ok::<(), wecstudy::Error>(())
//! ```

use super::{
    Context, H_DESIGN, Options, Reproduced, T_DESIGN, irregular, latching, regular, run_config,
};
use crate::Result;
use crate::reproduce::records::ToleranceStudy;
use crate::reproduce::tolerance_study::tolerance_study;

/// Fig. 4.4: the tolerance study (phase control, regular and irregular), reference atol 1e-10.
pub fn fig_4_4(opts: &Options, ctx: &Context) -> Result<Reproduced<ToleranceStudy>> {
    let model = ctx.model()?;
    let d = if opts.quick { 40.0 } else { 120.0 };
    let base = run_config(d, d / 2.0, true);
    let atols: Vec<f64> = if opts.quick {
        vec![1e-3, 1e-5, 1e-7]
    } else {
        (3..=9).map(|k| 10f64.powi(-k)).collect()
    };
    let reference = 1e-10;
    let strategy = latching();
    let reg_sea = regular(H_DESIGN, T_DESIGN);
    let irr_sea = irregular(H_DESIGN, T_DESIGN);
    let reg = tolerance_study(&base, &atols, reference, |c| {
        model.simulate(&reg_sea, &strategy, c)
    })?;
    let irr = tolerance_study(&base, &atols, reference, |c| {
        model.simulate(&irr_sea, &strategy, c)
    })?;
    let record = ToleranceStudy {
        atol: atols.clone(),
        rms_regular: reg.iter().map(|p| p.rms_velocity_error).collect(),
        rms_irregular: irr.iter().map(|p| p.rms_velocity_error).collect(),
        time_regular: reg.iter().map(|p| p.wall_time_s).collect(),
        time_irregular: irr.iter().map(|p| p.wall_time_s).collect(),
        reference: format!("atol {reference:.0e}, rtol {:.0e}", reference / 10.0),
        duration: d,
    };
    let at = |pts: &[crate::reproduce::tolerance_study::TolerancePoint], a: f64| {
        pts.iter()
            .find(|p| (p.atol / a - 1.0).abs() < 1e-9)
            .copied()
    };
    let thesis_point = at(&reg, 1e-5).or_else(|| reg.first().copied());
    // The same switching sequence at every tolerance (the integrator's switch rates)?
    let same_events = |pts: &[crate::reproduce::tolerance_study::TolerancePoint]| {
        pts.iter().all(|p| p.events == pts[0].events)
    };
    let headline = match thesis_point {
        Some(p) => format!(
            "regular, atol {:e} (the thesis's atol): RMS error {:.2e} m/s ({:.1e} of RMS q̇₃), {} steps, {:.2} ms wall; irregular at the same atol {:.2e} m/s; {}",
            p.atol,
            p.rms_velocity_error,
            p.rms_velocity_error / p.rms_velocity,
            p.steps,
            1e3 * p.wall_time_s,
            at(&irr, p.atol).map_or(f64::NAN, |q| q.rms_velocity_error),
            if same_events(&reg) && same_events(&irr) {
                "every tolerance takes the same latch and release events".to_string()
            } else {
                format!(
                    "event counts differ between tolerances (regular {:?}, irregular {:?})",
                    reg.iter().map(|p| p.events).collect::<Vec<_>>(),
                    irr.iter().map(|p| p.events).collect::<Vec<_>>()
                )
            }
        ),
        None => "no tolerance studied".to_string(),
    };
    Ok(Reproduced { record, headline })
}

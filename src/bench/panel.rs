//! The panel evaluation of nonlinear hydrostatics (`device.hull.evaluation = "panel"`)
//! against the fast axisymmetric one, on the built-in hull revolved into 48 and 96 sectors
//! (1440 and 5760 panels): the cost of one evaluation of the water's force (the buoy's
//! right-hand side loads, [`Buoy::loads_heave`]) in the design wave (regular, H 2.26 m,
//! T 8 s) and in an irregular sea of a few hundred components (JONSWAP γ 3.3, Hs 2.26 m,
//! Te 8 s, a 200 s record), also in surge + heave + pitch (48 sectors: the still water's and
//! the wave's pass at the pose), and the cost per integration step of a heave run (threshold
//! latching, ideal PTO, the design wave, 40 s). Best of several repeats; the panel path is a reference,
//! not a study path (docs/nonlinear-hydrostatics.md).
//!
//! ```no_run
//! wecstudy::bench::panel::run().unwrap();
//! ```

use std::sync::Arc;
use std::time::Instant;

use crate::control::Strategy;
use crate::hydro::Dof;
use crate::pto::thesis::ThesisPtoConfig;
use crate::simulation::Model;
use crate::simulation::buoy::Buoy;
use crate::simulation::config::{DeviceConfig, PtoConfig, SimulationConfig};
use crate::simulation::hull::{Evaluation, HullConfig, Hydrostatics};
use crate::waves::{SeaState, SpectrumShape};

/// The nonlinear built-in buoy, fast (`sectors` None) or by the panels of `sectors` sectors;
/// `plane`: in surge, heave and pitch (with the thesis PTO, whose wire restores them).
fn device(sectors: Option<usize>, plane: bool) -> DeviceConfig {
    let (dofs, pto) = match plane {
        false => (vec!["heave".to_string()], PtoConfig::default()),
        true => (
            ["surge", "heave", "pitch"].map(String::from).to_vec(),
            PtoConfig::Thesis(ThesisPtoConfig::default()),
        ),
    };
    DeviceConfig {
        dofs,
        pto,
        hydrostatics: Hydrostatics::Nonlinear,
        hull: HullConfig {
            evaluation: sectors.map(|_| Evaluation::Panel),
            sectors,
            ..HullConfig::default()
        },
        ..DeviceConfig::default()
    }
}

/// Seconds per [`Buoy::loads_heave`] call of `m` on the record of `sea`, best of 3 passes of
/// `n` calls along a heave of 2 m amplitude (the waterline sweeping the hull's side) and,
/// where pitch is modelled, a pitch of 0.1 rad.
fn force_cost(m: &Model, sea: &SeaState, cfg: &SimulationConfig, n: usize) -> anyhow::Result<f64> {
    let comps = m.components(sea, cfg)?.components;
    let exc = Arc::new(m.excitation(&comps, cfg)?);
    let mut buoy = Buoy::new(m.body.clone(), m.radiation.clone(), exc)?;
    let mut y = vec![0.0; buoy.dim()];
    let pitch = m.body.dofs.iter().position(|&d| d == Dof::Pitch);
    let mut best = f64::INFINITY;
    let mut sink = 0.0;
    for _ in 0..3 {
        let t0 = Instant::now();
        for i in 0..n {
            let t = 30.0 + 100.0 * i as f64 / n as f64;
            y[m.body.heave] = 2.0 * (0.785 * t).sin();
            if let Some(p) = pitch {
                y[p] = 0.1 * (0.785 * t).cos();
            }
            buoy.loads_heave(t, &y, 0.0, None);
            sink += buoy.total()[0];
        }
        best = best.min(t0.elapsed().as_secs_f64() / n as f64);
    }
    std::hint::black_box(sink);
    Ok(best)
}

/// Runs the benchmark and prints its figures.
pub fn run() -> anyhow::Result<()> {
    let cases = [
        ("fast", None, false),
        ("panel 48", Some(48), false),
        ("panel 96", Some(96), false),
        ("panel 48, surge + heave + pitch", Some(48), true),
    ];
    let mut models = Vec::new();
    for (name, sectors, plane) in cases {
        let t0 = Instant::now();
        let m = Model::load(&device(sectors, plane))?;
        let panels = m.body.panel.as_ref().map_or(0, |p| p.mesh().n_panels());
        println!(
            "panel: {name}: model set-up {:.0} ms ({panels} panels)",
            1e3 * t0.elapsed().as_secs_f64()
        );
        models.push((name, m));
    }
    let design = SeaState::Regular {
        height: 2.26,
        period: 8.0,
    };
    let irregular = SeaState::irregular(SpectrumShape::jonswap(3.3), 2.26, 8.0);
    let cfg = SimulationConfig {
        duration_s: 200.0,
        ..SimulationConfig::default()
    };
    for (label, sea) in [("design wave", &design), ("irregular", &irregular)] {
        let n_comp = models[0].1.components(sea, &cfg)?.components.len();
        let mut fast = f64::NAN;
        for (name, m) in &models {
            // Per force evaluation the panel path costs O(panels × components).
            let n = match (m.body.panel.is_some(), n_comp) {
                (false, _) => 200_000,
                (true, 1) => 200,
                (true, _) => 3,
            };
            let c = force_cost(m, sea, &cfg, n)?;
            if m.body.panel.is_none() {
                fast = c;
            }
            println!(
                "panel: {label} ({n_comp} components), {name}: {:.3} µs per force evaluation ({:.0} × the fast path's)",
                c * 1e6,
                c / fast
            );
        }
    }
    let run_cfg = SimulationConfig {
        duration_s: 40.0,
        transient_s: 20.0,
        keep_series: false,
        ..SimulationConfig::default()
    };
    let mut fast = f64::NAN;
    for (name, m) in models.iter().filter(|(_, m)| m.body.n_dofs() == 1) {
        let repeats = if m.body.panel.is_some() { 1 } else { 10 };
        let mut best = f64::INFINITY;
        let mut last = None;
        for _ in 0..repeats {
            let r = m.simulate(&design, &Strategy::default(), &run_cfg)?;
            best = best.min(r.summary.wall_time_s);
            last = Some(r);
        }
        let r = last.ok_or_else(|| anyhow::anyhow!("no run"))?;
        let steps = r.outcome.stats.accepted.max(1);
        let per_step = best / steps as f64;
        if m.body.panel.is_none() {
            fast = per_step;
        }
        println!(
            "panel: design wave run, 40 s, {name}: {:.2} ms integration, {steps} steps, {:.1} right-hand sides a step, {:.3} ms per step ({:.0} × the fast path's), {:.1} kW, residual {:.1e}",
            best * 1e3,
            r.outcome.stats.rhs_evals as f64 / steps as f64,
            per_step * 1e3,
            per_step / fast,
            r.summary.mean_power_mech_w / 1e3,
            r.summary.energy_residual
        );
    }
    Ok(())
}

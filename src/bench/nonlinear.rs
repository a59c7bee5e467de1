//! Nonlinear hydrostatics against linear on the core benchmark's case (1200 s irregular,
//! JONSWAP γ 3.3, Hs 2.26 m, Te 8 s, seed 1, threshold latching, ideal PTO, default
//! tolerances) and on a large sea (Hs 5 m, Te 9 s): integration time and record build time,
//! best of 10 runs each, the two hydrostatics alternating so that both see the same load; then
//! the same in surge + heave (the thesis PTO, whose wire restores surge; the fast path's
//! per-component sums, `waves::fk_surge`), nonlinear against the linear surge + heave run.
//! Target: the fast path's integration ≤ 1.5× the linear run's (issue 24). The integration is
//! also timed in the thread's CPU time (`clock_gettime`'s thread clock), which a loaded
//! machine's waits for a core do not inflate: the whole simulation call's, so it includes
//! the run's set-up and its report (with the thesis PTO, the wire's tension re-evaluated at
//! every output sample for its extremes, a full right-hand side each: in surge + heave, where
//! that sums over the wave components, the run took 848 ms of CPU against its integration's
//! 701 ms, measured 25 Dec 2026).
//!
//! [`run_once`] (`wecstudy bench nonlinear-once`) runs each integration once, in the functions
//! [`integrate_linear`] and [`integrate_nonlinear`] (surge + heave:
//! [`integrate_surge_heave_linear`], [`integrate_surge_heave_nonlinear`]), for an instruction
//! count that does not
//! depend on the machine's load: `valgrind --tool=callgrind wecstudy bench nonlinear-once`,
//! then the two functions' inclusive counts (`callgrind_annotate --inclusive=yes`).
//!
//! ```no_run
//! wecstudy::bench::nonlinear::run().unwrap();
//! wecstudy::bench::nonlinear::run_once().unwrap();
//! ```

use std::sync::Arc;
use std::time::Instant;

use crate::control::Strategy;
use crate::pto::thesis::ThesisPtoConfig;
use crate::simulation::Model;
use crate::simulation::config::{DeviceConfig, PtoConfig, SimulationConfig};
use crate::simulation::hull::Hydrostatics;
use crate::waves::excitation::FroudeKrylovTransfer;
use crate::waves::{SeaState, SpectrumShape};

/// Runs the benchmark and prints its figures.
pub fn run() -> anyhow::Result<()> {
    let t0 = Instant::now();
    let lin = Model::load(&DeviceConfig::default())?;
    let t_lin = t0.elapsed().as_secs_f64();
    let t0 = Instant::now();
    let nl = Model::load(&nonlinear(DeviceConfig::default()))?;
    let t_nl = t0.elapsed().as_secs_f64();
    println!(
        "nonlinear: model set-up {:.1} ms linear, {:.1} ms nonlinear (the hull's FK transfer, {} node heights)",
        t_lin * 1e3,
        t_nl * 1e3,
        nl.froude_krylov.as_ref().map_or(0, |t| t.heights().len())
    );
    for (hs, te) in SEAS {
        compare(&lin, &nl, hs, te, "")?;
    }
    // Surge + heave: the thesis PTO (its wire restores surge), the per-component sums with
    // the slope term (docs/nonlinear-hydrostatics.md, "Surge on the fast path").
    let (lin, nl) = (
        Model::load(&surge_heave())?,
        Model::load(&nonlinear(surge_heave()))?,
    );
    for (hs, te) in SEAS {
        compare(&lin, &nl, hs, te, "surge + heave, ")?;
    }
    Ok(())
}

/// The benchmark's seas (Hs, Te), s.
const SEAS: [(f64, f64); 2] = [(2.26, 8.0), (5.0, 9.0)];

/// The 1200 s run's settings.
fn settings() -> SimulationConfig {
    SimulationConfig {
        duration_s: 1200.0,
        keep_series: false,
        ..SimulationConfig::default()
    }
}

/// `device` with nonlinear hydrostatics (the fast evaluation, its default).
fn nonlinear(device: DeviceConfig) -> DeviceConfig {
    DeviceConfig {
        hydrostatics: Hydrostatics::Nonlinear,
        ..device
    }
}

/// The built-in buoy in surge + heave with the thesis PTO.
fn surge_heave() -> DeviceConfig {
    DeviceConfig {
        dofs: vec!["surge".into(), "heave".into()],
        pto: PtoConfig::Thesis(ThesisPtoConfig::default()),
        ..DeviceConfig::default()
    }
}

/// Best of 10 alternating runs of `lin` and `nl` in the sea (`hs`, `te`), printed.
fn compare(lin: &Model, nl: &Model, hs: f64, te: f64, label: &str) -> anyhow::Result<()> {
    let cfg = settings();
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), hs, te);
    let comps = lin.components(&sea, &cfg)?;
    // [model][integration, record build, integration CPU]
    let mut best = [[f64::INFINITY; 3]; 2];
    let mut last = [None, None];
    for _ in 0..10 {
        for (k, m) in [lin, nl].into_iter().enumerate() {
            let b = Instant::now();
            let exc = Arc::new(m.excitation(&comps.components, &cfg)?);
            let build = b.elapsed().as_secs_f64();
            let c0 = thread_cpu_s();
            let r = m.simulate_excitation(&exc, hs, te, None, &Strategy::default(), &cfg)?;
            if let (Some(a), Some(b)) = (c0, thread_cpu_s()) {
                best[k][2] = best[k][2].min(b - a);
            }
            best[k][0] = best[k][0].min(r.summary.wall_time_s);
            best[k][1] = best[k][1].min(build);
            last[k] = Some(r.summary);
        }
    }
    for (k, name) in ["linear", "nonlinear"].into_iter().enumerate() {
        let Some(s) = &last[k] else { continue };
        println!(
            "nonlinear: {label}Hs {hs} m Te {te} s, {name:>9}: integration best {:.2} ms (the whole run {:.2} ms of thread CPU), record build best {:.2} ms; {} steps, {} events, {:.1} kW, submerged {:.1} s, out {:.1} s, residual {:.1e}",
            best[k][0] * 1e3,
            best[k][2] * 1e3,
            best[k][1] * 1e3,
            s.steps,
            s.events,
            s.mean_power_mech_w / 1e3,
            s.submerged_time_s,
            s.emerged_time_s,
            s.energy_residual
        );
    }
    println!(
        "nonlinear: {label}Hs {hs} m Te {te} s ({} components): integration ratio {:.2} (target ≤ 1.5; the whole run's CPU {:.2}), record build ratio {:.2}",
        comps.components.len(),
        best[1][0] / best[0][0],
        best[1][2] / best[0][2],
        best[1][1] / best[0][1]
    );
    Ok(())
}

/// The benchmark's two seas, each integrated once linear and once nonlinear, in heave and
/// in surge + heave (module docs).
pub fn run_once() -> anyhow::Result<()> {
    let lin = Model::load(&DeviceConfig::default())?;
    let nl = Model::load(&nonlinear(DeviceConfig::default()))?;
    let lin2 = Model::load(&surge_heave())?;
    let nl2 = Model::load(&nonlinear(surge_heave()))?;
    let cfg = settings();
    for (hs, te) in SEAS {
        let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), hs, te);
        let comps = lin.components(&sea, &cfg)?;
        let el = Arc::new(lin.excitation(&comps.components, &cfg)?);
        let en = Arc::new(nl.excitation(&comps.components, &cfg)?);
        let a = integrate_linear(&lin, &el, hs, te, &cfg)?;
        let b = integrate_nonlinear(&nl, &en, hs, te, &cfg)?;
        println!(
            "nonlinear-once: Hs {hs} m Te {te} s: linear {} steps {:.3} kW, nonlinear {} steps {:.3} kW",
            a.steps,
            a.mean_power_mech_w / 1e3,
            b.steps,
            b.mean_power_mech_w / 1e3
        );
        let el = Arc::new(lin2.excitation(&comps.components, &cfg)?);
        let en = Arc::new(nl2.excitation(&comps.components, &cfg)?);
        let a = integrate_surge_heave_linear(&lin2, &el, hs, te, &cfg)?;
        let b = integrate_surge_heave_nonlinear(&nl2, &en, hs, te, &cfg)?;
        println!(
            "nonlinear-once: surge + heave, Hs {hs} m Te {te} s: linear {} steps {:.3} kW, nonlinear {} steps {:.3} kW",
            a.steps,
            a.mean_power_mech_w / 1e3,
            b.steps,
            b.mean_power_mech_w / 1e3
        );
    }
    Ok(())
}

/// One linear surge + heave 1200 s integration (its own function, as [`integrate_linear`]).
#[inline(never)]
pub fn integrate_surge_heave_linear(
    m: &Model,
    exc: &Arc<crate::waves::WaveExcitation>,
    hs: f64,
    te: f64,
    cfg: &SimulationConfig,
) -> anyhow::Result<crate::simulation::Summary> {
    anyhow::ensure!(!exc.has_froude_krylov(), "a nonlinear record");
    Ok(
        m.simulate_excitation(exc, hs, te, None, &Strategy::default(), cfg)?
            .summary,
    )
}

/// One nonlinear (fast) surge + heave 1200 s integration (its own function, as
/// [`integrate_linear`]).
#[inline(never)]
pub fn integrate_surge_heave_nonlinear(
    m: &Model,
    exc: &Arc<crate::waves::WaveExcitation>,
    hs: f64,
    te: f64,
    cfg: &SimulationConfig,
) -> anyhow::Result<crate::simulation::Summary> {
    anyhow::ensure!(
        exc.plane_froude_krylov().is_some(),
        "not a surge + heave record"
    );
    Ok(
        m.simulate_excitation(exc, hs, te, None, &Strategy::default(), cfg)?
            .summary,
    )
}

/// One linear 1200 s integration (its own function, for a profiler's inclusive count).
#[inline(never)]
pub fn integrate_linear(
    m: &Model,
    exc: &Arc<crate::waves::WaveExcitation>,
    hs: f64,
    te: f64,
    cfg: &SimulationConfig,
) -> anyhow::Result<crate::simulation::Summary> {
    anyhow::ensure!(!exc.has_froude_krylov(), "a nonlinear record");
    Ok(
        m.simulate_excitation(exc, hs, te, None, &Strategy::default(), cfg)?
            .summary,
    )
}

/// One nonlinear 1200 s integration (as [`integrate_linear`]).
#[inline(never)]
pub fn integrate_nonlinear(
    m: &Model,
    exc: &Arc<crate::waves::WaveExcitation>,
    hs: f64,
    te: f64,
    cfg: &SimulationConfig,
) -> anyhow::Result<crate::simulation::Summary> {
    anyhow::ensure!(exc.has_froude_krylov(), "a linear record");
    Ok(
        m.simulate_excitation(exc, hs, te, None, &Strategy::default(), cfg)?
            .summary,
    )
}

/// The calling thread's CPU time so far, s (None where the platform has no thread clock).
/// `clock_gettime(CLOCK_THREAD_CPUTIME_ID)` counts to the nanosecond; the kernel's
/// /proc/thread-self/schedstat, read here before, moved only at the scheduler's ticks on some
/// kernels (0 or 3.9 ms for a 3 ms run), which made the CPU ratio read 0 or ∞.
#[cfg(unix)]
fn thread_cpu_s() -> Option<f64> {
    let t = rustix::time::clock_gettime(rustix::time::ClockId::ThreadCPUTime);
    Some(t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9)
}

/// The calling thread's CPU time: none off Unix.
#[cfg(not(unix))]
fn thread_cpu_s() -> Option<f64> {
    None
}

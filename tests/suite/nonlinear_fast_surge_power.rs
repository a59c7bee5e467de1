//! Mean power of the fast evaluation in surge + heave (built-in hull, thesis PTO, threshold
//! latching, regular waves T 8 s) against the panel evaluation, the reference: the two runs
//! latch and release alike and give the same mean power in the design wave and in H 6 m;
//! the fast run lets go of its latch where the elevation at the hull's mean position reaches
//! the threshold, as the linear and the panel runs do (the controller reads the wave there,
//! docs/nonlinear-hydrostatics.md, "Surge on the fast path"), and its mean power at the
//! default tolerance has converged; in small waves the panel run's power converges to the
//! fast run's as its mesh is refined.
//!
//! Cost: two 100 s panel runs on the 48-sector mesh (the coarsest the 1 % check against the
//! data accepts), 8–16 s each on this 2-core machine (load 1–7), and two 120 s runs on 64 and
//! 128 sectors (12 and 44 s); the fast runs take milliseconds.

use std::sync::Arc;

use wecstudy::simulation::buoy::Buoy;
use wecstudy::simulation::config::{DeviceConfig, SimulationConfig};
use wecstudy::simulation::hull::{HullConfig, Hydrostatics};
use wecstudy::simulation::{Model, Response};
use wecstudy::waves::SeaState;

use super::nonlinear_panel_dofs::{device, latch};

pub(crate) const DOFS: [&str; 2] = ["surge", "heave"];
pub(crate) const PERIOD: f64 = 8.0;

/// The surge + heave device: linear, fast (the built-in hull's profile) or panel (`sectors`).
pub(crate) fn surge_heave(h: Hydrostatics, sectors: Option<usize>) -> DeviceConfig {
    let mut d = device(&DOFS, h, sectors.unwrap_or(48));
    if sectors.is_none() {
        d.hull = HullConfig::default();
    }
    d
}

/// 100 s of phase control in the regular wave of height `h`, averaged over the last 5
/// periods, every accepted step in the series (the releases are step ends).
pub(crate) fn config(rtol: f64) -> SimulationConfig {
    SimulationConfig {
        duration_s: 100.0,
        transient_s: 100.0 - 5.0 * PERIOD,
        output_dt_s: 0.0,
        rtol,
        ..SimulationConfig::default()
    }
}

pub(crate) fn wave(h: f64) -> SeaState {
    SeaState::Regular {
        height: h,
        period: PERIOD,
    }
}

pub(crate) fn run(m: &Model, h: f64, cfg: &SimulationConfig) -> Response {
    let r = m.simulate(&wave(h), &latch(), cfg).unwrap();
    assert_eq!(r.summary.status, "finished");
    assert!(
        r.summary.energy_residual < 1e-4,
        "H {h}: energy residual {}",
        r.summary.energy_residual
    );
    r
}

/// The series' column `name`.
pub(crate) fn col<'a>(r: &'a Response, name: &str) -> &'a [f64] {
    r.series.as_ref().unwrap().column(name).unwrap()
}

/// The rows at which the latch lets go (the first row unlatched after a latched one).
fn releases(r: &Response) -> Vec<usize> {
    let l = col(r, "latched");
    (1..l.len())
        .filter(|&i| l[i - 1] == 1.0 && l[i] == 0.0)
        .collect()
}

/// Half the range of `q` over the rows from time `t0`.
fn half_range(t: &[f64], q: &[f64], t0: f64) -> f64 {
    let (lo, hi) = t
        .iter()
        .zip(q)
        .filter(|(t, _)| **t >= t0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), (_, &v)| {
            (l.min(v), h.max(v))
        });
    0.5 * (hi - lo)
}

/// η(t) at the hull's mean position (x = 0) of `m`'s record for wave `h`.
fn elevation_at_mean_position(m: &Model, h: f64, cfg: &SimulationConfig) -> impl Fn(f64) -> f64 {
    let comps = m.components(&wave(h), cfg).unwrap().components;
    let exc = Arc::new(m.excitation(&comps, cfg).unwrap());
    let buoy = Buoy::new(m.body.clone(), m.radiation.clone(), exc).unwrap();
    move |t| buoy.elevation(t)
}

#[test]
fn fast_and_panel_surge_heave_runs_give_the_same_mean_power_within_half_a_percent_in_the_design_wave_and_in_6_m()
 {
    // The must-show: fast against panel mean power within 0.5 % with phase control in
    // the design wave and in H 6 m, here in surge + heave, where the taut wire couples surge
    // (half range 2–8 m) into the heave the latch holds. The forces of the two evaluations
    // agree along one trajectory to 0.04–0.4 % of their range (nonlinear_fast_surge.rs); the
    // powers agree only if the two runs also latch and release at the same instants, which
    // they did not while the fast run's controller read η on the displaced axis (−5.9 % in
    // the design wave). What is left is mostly the 48-sector mesh (its inscribed polygon):
    // heave alone gives +0.15 % in the design wave. Each DOF's motion is held to 1 % of its
    // half range, as in small waves (surge in H 6 m: 0.32 % with the slope term [NL-11],
    // 3.8 % without), and the two runs release as often in the window.
    let fast = Model::load(&surge_heave(Hydrostatics::Nonlinear, None)).unwrap();
    let panel = Model::load(&surge_heave(Hydrostatics::Nonlinear, Some(48))).unwrap();
    let cfg = config(SimulationConfig::default().rtol);
    for h in [2.26, 6.0] {
        let rf = run(&fast, h, &cfg);
        let rp = run(&panel, h, &cfg);
        let (pf, pp) = (rf.summary.mean_power_mech_w, rp.summary.mean_power_mech_w);
        let ranges = |r: &Response| {
            DOFS.map(|d| half_range(col(r, "t"), col(r, &format!("q_{d}")), cfg.transient_s))
        };
        let (af, ap) = (ranges(&rf), ranges(&rp));
        // The releases in the window, paired in order.
        let in_window = |r: &Response| {
            let t = col(r, "t");
            releases(r)
                .into_iter()
                .map(|i| t[i])
                .filter(|&t| t >= cfg.transient_s)
                .collect::<Vec<_>>()
        };
        let (tf, tp) = (in_window(&rf), in_window(&rp));
        let shift = tf
            .iter()
            .zip(&tp)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        println!(
            "surge + heave, H {h} m T {PERIOD} s, phase control: mean power fast {:.3} kW, panel (48 sectors) {:.3} kW \
             ({:+.3} %); half ranges surge {:.3} / {:.3} m, heave {:.3} / {:.3} m; releases in the window {} / {}, \
             largest time apart {:.1e} s; steps {} / {}; wall fast {:.3} s, panel {:.1} s",
            pf / 1e3,
            pp / 1e3,
            100.0 * (pf / pp - 1.0),
            af[0],
            ap[0],
            af[1],
            ap[1],
            tf.len(),
            tp.len(),
            shift,
            rf.summary.steps,
            rp.summary.steps,
            rf.summary.wall_time_s,
            rp.summary.wall_time_s,
        );
        assert_eq!(rf.summary.hydrostatics_evaluation, Some("fast"));
        assert_eq!(rp.summary.hydrostatics_evaluation, Some("panel"));
        assert!(
            (pf / pp - 1.0).abs() <= 5e-3,
            "H {h}: {pf} W fast against {pp} W panel"
        );
        for k in 0..2 {
            assert!(
                (af[k] / ap[k] - 1.0).abs() <= 1e-2,
                "H {h}, {}: half range {} m fast against {} m panel",
                DOFS[k],
                af[k],
                ap[k]
            );
        }
        assert_eq!(tf.len(), tp.len(), "H {h}: releases {tf:?} against {tp:?}");
    }
}

#[test]
fn in_small_waves_the_panel_surge_heave_power_converges_to_the_fast_paths_as_the_mesh_is_refined() {
    // In H 0.2 m the fast surge + heave run is −0.118 % of the linear run's mean power
    // (nonlinear_fast_surge.rs holds the linear limit at H 0.1 m): the surge X shifts each
    // component's phase by k X [NL-8], a second-order effect the linear model leaves out.
    // The panel path, the reference, must show the same departure once its mesh is fine
    // enough: its inscribed polygon errs as N⁻² in the sectors N (measured 64, 96, 128, 192
    // sectors: +0.098, +0.043, +0.024, +0.010 % of the fast run's power), so the Richardson
    // extrapolation of 64 and 128 sectors must meet the fast run to within the next term,
    // O(N⁻⁴) ≈ 0.006 % (measured 0.001 %): 0.02 % is held, and the order of the convergence,
    // the ratio of the two meshes' differences (measured 4.1), is held to 3–5.5. Before this
    // was measured the departure was put down to the fast path, at 64 sectors 0.1 % apart.
    let h = 0.2;
    let cfg = SimulationConfig {
        duration_s: 120.0,
        transient_s: 80.0,
        ..SimulationConfig::default()
    };
    let power = |m: &Model| run(m, h, &cfg).summary.mean_power_mech_w;
    let pf = power(&Model::load(&surge_heave(Hydrostatics::Nonlinear, None)).unwrap());
    let pl = power(&Model::load(&surge_heave(Hydrostatics::Linear, None)).unwrap());
    let p64 = power(&Model::load(&surge_heave(Hydrostatics::Nonlinear, Some(64))).unwrap());
    let p128 = power(&Model::load(&surge_heave(Hydrostatics::Nonlinear, Some(128))).unwrap());
    let extrapolated = p128 + (p128 - p64) / 3.0;
    let (d64, d128) = (p64 / pf - 1.0, p128 / pf - 1.0);
    println!(
        "surge + heave, H {h} m T {PERIOD} s: linear {pl:.3} W, fast {pf:.3} W ({:+.4} %); panel 64 sectors \
         {p64:.3} W ({:+.4} % of fast), 128 sectors {p128:.3} W ({:+.4} %), extrapolated {extrapolated:.3} W \
         ({:+.4} %); ratio {:.2}",
        100.0 * (pf / pl - 1.0),
        100.0 * d64,
        100.0 * d128,
        100.0 * (extrapolated / pf - 1.0),
        d64 / d128
    );
    assert!(
        (extrapolated / pf - 1.0).abs() <= 2e-4,
        "extrapolated panel {extrapolated} W against fast {pf} W"
    );
    assert!(
        (3.0..=5.5).contains(&(d64 / d128)),
        "panel against fast: {d64} at 64 sectors, {d128} at 128"
    );
}

#[test]
fn the_fast_surge_heave_run_lets_go_where_the_elevation_at_the_hulls_mean_position_reaches_the_threshold()
 {
    // Threshold latching releases when η passes ±η_thres [2.60]; η is the wave at the hull's
    // mean position (x = 0), what the linear model has and the panel path reads. The fast
    // path's force and wetting switches take η on the axis displaced to the body's surge X,
    // which differs from it by up to k X a (0.33 m in the design wave, X up to 4.6 m): the
    // controller and the recorded `eta` must not. Held: the recorded `eta` is η(x = 0) at
    // every step, and at every release |η(x = 0)| is the same threshold as the linear run's
    // (located to the event tolerance, 1e-6 m here), in the design wave and in H 6 m.
    let lin = Model::load(&surge_heave(Hydrostatics::Linear, None)).unwrap();
    let fast = Model::load(&surge_heave(Hydrostatics::Nonlinear, None)).unwrap();
    let cfg = config(SimulationConfig::default().rtol);
    for h in [2.26, 6.0] {
        let eta0 = elevation_at_mean_position(&fast, h, &cfg);
        let level = |r: &Response| {
            let t = col(r, "t");
            releases(r)
                .into_iter()
                .map(|i| eta0(t[i]).abs())
                .collect::<Vec<_>>()
        };
        let threshold = level(&run(&lin, h, &cfg))[0];
        let rf = run(&fast, h, &cfg);
        let (t, eta) = (col(&rf, "t"), col(&rf, "eta"));
        let recorded = t
            .iter()
            .zip(eta)
            .map(|(&t, &e)| (e - eta0(t)).abs())
            .fold(0.0, f64::max);
        let at_release = level(&rf);
        let off = at_release
            .iter()
            .map(|l| (l - threshold).abs())
            .fold(0.0, f64::max);
        let x = col(&rf, "q_surge");
        println!(
            "surge + heave, H {h} m: threshold {threshold:.6} m; {} releases, |η(x = 0)| there within {off:.1e} m of it; \
             recorded η against η(x = 0) {recorded:.1e} m; surge half range {:.2} m",
            at_release.len(),
            half_range(t, x, cfg.transient_s)
        );
        assert!(
            at_release.len() >= 10,
            "H {h}: {} releases",
            at_release.len()
        );
        assert!(recorded <= 1e-12, "H {h}: recorded η off by {recorded} m");
        assert!(
            off <= 1e-6,
            "H {h}: releases at |η| {at_release:?}, threshold {threshold}"
        );
    }
}

#[test]
fn the_fast_surge_heave_mean_power_converges_as_the_tolerance_tightens() {
    // The integrator's error in the mean power at rtol 1e-5 (the default) and 1e-7 against
    // rtol 1e-9 (1e-8 and 1e-10 agree with it to 1e-6), in a small wave, the design wave and
    // H 6 m (the top under). A latching run's mean power carries the error of its event times,
    // which is the local error over the step sizes the latches fall in: about 10 × rtol here
    // (heave alone 0.9e-5, 0.8e-5, 3.7e-5 at 1e-5), so 30 × rtol is held at the default, and
    // the tighter tolerance must be better by at least 3× (or below 1e-6). In H 6 m it is
    // slower than in proportion (1.2e-4 at 1e-5, 1.8e-5 at 1e-7), where the force's slope
    // kinks as the hull's top goes under and its keel comes out, between the step ends. In
    // surge + heave it was 1.1e-3 in H 0.2 m and 2.1e-2 in the design wave while the release
    // switch read η on the displaced axis at the step ends and at x = 0 where the event was
    // located.
    let fast = Model::load(&surge_heave(Hydrostatics::Nonlinear, None)).unwrap();
    for h in [0.2, 2.26, 6.0] {
        let p = |rtol: f64| run(&fast, h, &config(rtol)).summary.mean_power_mech_w;
        let (p5, p7, p9) = (p(1e-5), p(1e-7), p(1e-9));
        let (e5, e7) = (p5 / p9 - 1.0, p7 / p9 - 1.0);
        println!(
            "surge + heave, H {h} m: mean power {:.4} kW at rtol 1e-5 ({e5:+.2e}), {:.4} kW at \
             1e-7 ({e7:+.2e}), {:.4} kW at 1e-9",
            p5 / 1e3,
            p7 / 1e3,
            p9 / 1e3,
        );
        assert!(e5.abs() <= 3e-4, "H {h}: {p5} W at 1e-5 against {p9} W");
        assert!(
            e7.abs() <= (0.3 * e5.abs()).max(1e-6),
            "H {h}: {p7} W at 1e-7 against {p9} W, not better than {p5} W at 1e-5"
        );
    }
}

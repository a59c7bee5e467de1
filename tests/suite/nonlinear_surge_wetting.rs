//! The time a surging hull spends fully submerged and out of the water, and its re-entry
//! speed, under nonlinear hydrostatics (built-in hull, thesis PTO, threshold latching, H 6 m,
//! T 8 s, where the top goes under and the keel comes out): the run's clock reads the surface
//! on the hull's displaced axis, η(X, t), which is what wets the hull and what its forces see,
//! on the fast path and on the panel path alike (`simulation::wetting_clock`).
//!
//! Cost: one 100 s panel run on the 48-sector mesh (8–16 s on this 2-core machine); the fast
//! run takes milliseconds.

use wecstudy::hydro::dispersion::wave_number;
use wecstudy::simulation::config::SimulationConfig;
use wecstudy::simulation::hull::Hydrostatics;
use wecstudy::simulation::{Model, Response};

use super::nonlinear_fast_surge_power::{col, config, run, surge_heave, wave};

/// The time over [t0, end] that `inside` holds of the relative heave r = q₃ − η, from the
/// series rows, each crossing placed by linear interpolation between its rows.
fn time_where(t: &[f64], r: &[f64], t0: f64, inside: impl Fn(f64) -> bool) -> f64 {
    let mut total = 0.0;
    for i in 1..t.len() {
        let (ta, tb) = (t[i - 1].max(t0), t[i]);
        if tb <= ta {
            continue;
        }
        let (ia, ib) = (inside(r[i - 1]), inside(r[i]));
        total += match (ia, ib) {
            (true, true) => tb - ta,
            (false, false) => 0.0,
            _ => {
                // Bisect the chord for the crossing of `inside`'s edge.
                let (mut lo, mut hi) = (0.0, 1.0);
                for _ in 0..60 {
                    let m = 0.5 * (lo + hi);
                    if inside(r[i - 1] + m * (r[i] - r[i - 1])) == ia {
                        lo = m;
                    } else {
                        hi = m;
                    }
                }
                let tc = t[i - 1] + lo * (t[i] - t[i - 1]);
                if ia {
                    (tc - ta).max(0.0)
                } else {
                    tb - tc.max(ta)
                }
            }
        };
    }
    total
}

#[test]
fn a_surging_hulls_time_submerged_and_out_of_the_water_follow_the_surface_on_its_displaced_axis() {
    // The clock locates each crossing of the top (r = −3 m) and the keel (r = +6 m) on the
    // step's dense output; here it is checked against the series (on a 0.01 s grid, the
    // crossings placed on the chord between rows, each within 1 ms: 0.01 s allowed in all),
    // with η(X, t) = a cos(ω t + θ − k X) taken from the wave's one component and its wave
    // number, independently of the crate's surge sums and incident field. In H 6 m the hull
    // surges by ±8.4 m, so η on its axis is up to 2 a sin(k X / 2) ≈ 1.6 m off η at x = 0;
    // with η at x = 0 (the clock before it read the displaced axis) the time submerged is
    // 7.5 s against 9.2 s, and the check that they differ by more than 0.5 s makes sure the
    // test tells the two clocks apart.
    let h = 6.0;
    let cfg = SimulationConfig {
        output_dt_s: 0.01,
        ..config(SimulationConfig::default().rtol)
    };
    let fast = Model::load(&surge_heave(Hydrostatics::Nonlinear, None)).unwrap();
    let panel = Model::load(&surge_heave(Hydrostatics::Nonlinear, Some(48))).unwrap();
    let comps = fast.components(&wave(h), &cfg).unwrap().components;
    assert_eq!(comps.omega.len(), 1);
    let (w, a, th) = (comps.omega[0], comps.amplitude[0], comps.phase[0]);
    let k = wave_number(w, fast.hydro.g, fast.hydro.depth);
    // Past the ramp (the window starts after it) η is the one component's.
    assert!(cfg.transient_s >= cfg.ramp_s);
    let (freeboard, draft) = (fast.body.freeboard_m, fast.body.draft_m);
    for (name, m) in [("fast", &fast), ("panel", &panel)] {
        let r: Response = run(m, h, &cfg);
        let (t, x, q3, eta0) = (
            col(&r, "t"),
            col(&r, "q_surge"),
            col(&r, "q_heave"),
            col(&r, "eta"),
        );
        let local: Vec<f64> = (0..t.len())
            .map(|i| q3[i] - a * (w * t[i] + th - k * x[i]).cos())
            .collect();
        let at_origin: Vec<f64> = (0..t.len()).map(|i| q3[i] - eta0[i]).collect();
        let under = |r: f64| r < -freeboard;
        let out = |r: f64| r > draft;
        let t0 = cfg.transient_s;
        let (sub, emerged) = (
            time_where(t, &local, t0, under),
            time_where(t, &local, t0, out),
        );
        let (sub0, emerged0) = (
            time_where(t, &at_origin, t0, under),
            time_where(t, &at_origin, t0, out),
        );
        let s = &r.summary;
        println!(
            "surge + heave, {name}, H {h} m T 8 s: submerged {:.3} s (series at the displaced axis {sub:.3} s, at x = 0 \
             {sub0:.3} s), out of the water {:.3} s ({emerged:.3} s, {emerged0:.3} s), re-entry speed {:?} m/s",
            s.submerged_time_s, s.emerged_time_s, s.reentry_speed_m_per_s
        );
        assert!(sub > 1.0, "{name}: {sub} s under");
        assert!(
            (s.submerged_time_s - sub).abs() <= 0.01,
            "{name}: submerged {} against {sub} s",
            s.submerged_time_s
        );
        assert!(
            (s.emerged_time_s - emerged).abs() <= 0.01,
            "{name}: out {} against {emerged} s",
            s.emerged_time_s
        );
        assert!(
            (sub0 - sub).abs() + (emerged0 - emerged).abs() > 0.5,
            "{name}: at x = 0 the times are {sub0} and {emerged0} s, too close to tell the clocks apart"
        );
        // The keel's re-entry speed −ṙ where r falls through the draft, if it comes out (the
        // wire holds this one in: none in the window, on the series too).
        let reentries = (1..t.len())
            .filter(|&i| t[i - 1] >= t0 && local[i - 1] > draft && local[i] <= draft)
            .count();
        assert_eq!(s.reentry_speed_m_per_s.is_some(), reentries > 0, "{name}");
    }
}

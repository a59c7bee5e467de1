//! Phase control against optimal damping, fairly: declutching against an exact periodic
//! orbit of the linear switching problem, the joint (threshold, damping) tuning against a
//! grid scan, and the physical bounds of every cell (a deliberately wrong run is flagged).

use std::f64::consts::TAU;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use wecstudy::Result;
use wecstudy::control::Strategy;
use wecstudy::simulation::Model;
use wecstudy::simulation::config::{DeviceConfig, DragConfig, PerDof, SimulationConfig};
use wecstudy::study::evaluator::{PreparedCell, SimulationEvaluator};
use wecstudy::study::grid::{Cell, SeaStateSpec};
use wecstudy::study::sweep::evaluate_cell;
use wecstudy::study::{CellEvaluator, CellMetrics, Params, Study};
use wecstudy::waves::SeaState;

fn no_drag(mut d: DeviceConfig) -> DeviceConfig {
    d.drag = DragConfig {
        cd: PerDof::default(),
        area_m2: PerDof::default(),
    };
    d
}

/// The heave-only linear system ẋ = A x + e_v F(t)/(M + A∞) of the model with PTO damping
/// `b` (x = [q, q̇, radiation states]), built column by column from the model's own
/// radiation state space (the same fit the simulation integrates).
fn linear_system(model: &Model, b: f64) -> (DMatrix<f64>, f64) {
    let nr = model.radiation.n_states();
    let dim = 2 + nr;
    let m = model.body.inertia[(0, 0)];
    let c = model.body.stiffness[(0, 0)];
    let mut a = DMatrix::zeros(dim, dim);
    let (mut mu, mut dz) = (vec![0.0], vec![0.0; nr]);
    for j in 0..dim {
        let mut y = vec![0.0; dim];
        y[j] = 1.0;
        model.radiation.force(&y[2..], &y[1..2], &mut mu);
        model.radiation.derivatives(&y[2..], &y[1..2], &mut dz);
        a[(0, j)] = y[1];
        a[(1, j)] = (mu[0] - c * y[0] - b * y[1]) / m;
        for i in 0..nr {
            a[(2 + i, j)] = dz[i];
        }
    }
    (a, m)
}

/// The steady response to F(t) = Re(F e^{iωt}) of ẋ = A x + e_v F/m, as a complex amplitude.
fn particular(a: &DMatrix<f64>, m: f64, w: f64, f: f64) -> DVector<Complex64> {
    let n = a.nrows();
    let lhs = DMatrix::from_fn(n, n, |i, j| {
        Complex64::new(0.0, if i == j { w } else { 0.0 }) - Complex64::new(a[(i, j)], 0.0)
    });
    let mut rhs = DVector::from_element(n, Complex64::new(0.0, 0.0));
    rhs[1] = Complex64::new(f / m, 0.0);
    lhs.lu().solve(&rhs).expect("iω is not an eigenvalue")
}

fn at(xp: &DVector<Complex64>, w: f64, t: f64) -> DVector<f64> {
    let e = Complex64::from_polar(1.0, w * t);
    xp.map(|z| (z * e).re)
}

/// The declutching controller's periodic orbit in a regular wave, exactly: from a velocity
/// zero at t0 the damper is off for `td` (A_d), then on (A_e) until the next velocity zero
/// at t0 + T/2, where the state is the negative of the start (half-period symmetry). Between
/// switches x(t) = x_p(t) + e^{A(t−tₖ)}(x(tₖ) − x_p(tₖ)). For a phase t0 the start follows
/// from one linear solve, and t0 from the start's velocity being 0. Returns the mean PTO
/// power (2/T)∫ b q̇² over the engaged part, or `None` when no orbit keeps one sign of q̇
/// between its velocity zeros.
fn declutch_orbit_power(model: &Model, b: f64, w: f64, f: f64, td: f64) -> Option<f64> {
    let (ad, m) = linear_system(model, 0.0);
    let (ae, _) = linear_system(model, b);
    let (xpd, xpe) = (particular(&ad, m, w, f), particular(&ae, m, w, f));
    let half = 0.5 * TAU / w;
    let (ed, ee) = ((&ad * td).exp(), (&ae * (half - td)).exp());
    let n = ad.nrows();
    let start = |t0: f64| -> DVector<f64> {
        let (t1, t2) = (t0 + td, t0 + half);
        let lhs = &ee * &ed + DMatrix::identity(n, n);
        let rhs = &ee * &ed * at(&xpd, w, t0) - &ee * at(&xpd, w, t1) + &ee * at(&xpe, w, t1)
            - at(&xpe, w, t2);
        lhs.lu().solve(&rhs).expect("regular orbit map")
    };
    let state = |x0: &DVector<f64>, t0: f64, t: f64| -> DVector<f64> {
        let t1 = t0 + td;
        if t <= t1 {
            at(&xpd, w, t) + (&ad * (t - t0)).exp() * (x0 - at(&xpd, w, t0))
        } else {
            let x1 = at(&xpd, w, t1) + &ed * (x0 - at(&xpd, w, t0));
            at(&xpe, w, t) + (&ae * (t - t1)).exp() * (x1 - at(&xpe, w, t1))
        }
    };
    // Roots of the start's velocity over one half period (h(t0 + T/2) = −h(t0)).
    let k = 400;
    let h = |t0: f64| start(t0)[1];
    let mut roots = Vec::new();
    for i in 0..k {
        let (mut lo, mut hi) = (half * i as f64 / k as f64, half * (i + 1) as f64 / k as f64);
        let (mut hl, hh) = (h(lo), h(hi));
        if hl * hh > 0.0 {
            continue;
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            let hm = h(mid);
            if hm * hl <= 0.0 {
                hi = mid;
            } else {
                lo = mid;
                hl = hm;
            }
        }
        roots.push(0.5 * (lo + hi));
    }
    let samples = 2000; // Simpson intervals over the engaged part
    for t0 in roots {
        let x0 = start(t0);
        let v = |t: f64| state(&x0, t0, t)[1];
        // One sign of q̇ strictly inside the half period: the controller's orbit.
        let s = v(t0 + 0.5 * half).signum();
        if !(1..200).all(|i| v(t0 + half * i as f64 / 200.0) * s > 0.0) {
            continue;
        }
        let (t1, t2) = (t0 + td, t0 + half);
        let dt = (t2 - t1) / samples as f64;
        let mut sum = 0.0;
        for i in 0..=samples {
            let wgt = if i == 0 || i == samples {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            sum += wgt * b * v(t1 + dt * i as f64).powi(2);
        }
        return Some(sum * dt / 3.0 / half);
    }
    None
}

#[test]
fn test_consistency_of_declutching_with_the_exact_periodic_orbit_of_the_switching_problem() {
    let model = Model::load(&no_drag(DeviceConfig::default())).expect("built-in buoy");
    let fd = model.frequency_domain().unwrap();
    let (h, t, b) = (1.0, 6.0, 2e5);
    let w = TAU / t;
    let f = model.hydro.excitation_at(w).unwrap()[0].norm() * 0.5 * h;
    // The reference itself, at td = 0 (a plain damper), against the frequency domain: they
    // differ by the radiation fit's own error against the BEM tables the frequency domain
    // uses (1.3e-4 in power on the built-in hull; the time-domain test against the frequency
    // domain allows 5e-3). The declutching claim proper is the orbit against the time domain.
    let p0 = declutch_orbit_power(&model, b, w, f, 0.0).unwrap();
    let p_fd = fd.power_regular(w, 0.5 * h, b, 0.0).unwrap();
    eprintln!("td = 0: orbit {p0:.3} W, frequency domain {p_fd:.3} W");
    assert!((p0 / p_fd - 1.0).abs() < 5e-4, "{p0} vs {p_fd}");
    let cfg = SimulationConfig {
        duration_s: 420.0,
        transient_s: 240.0,
        ..Default::default()
    };
    for td in [0.3, 0.6, 1.0] {
        let p_ref = declutch_orbit_power(&model, b, w, f, td).expect("a one-signed orbit");
        let s = Strategy::DeclutchDuration {
            duration_s: td,
            damping_n_s_per_m: Some(b),
        };
        let r = model
            .simulate(
                &SeaState::Regular {
                    height: h,
                    period: t,
                },
                &s,
                &cfg,
            )
            .unwrap();
        let p = r.summary.mean_power_mech_w;
        eprintln!(
            "td = {td}: time domain {p:.3} W, exact orbit {p_ref:.3} W ({:+.2e}); declutched {:.3} of the time; energy residual {:.1e}",
            p / p_ref - 1.0,
            r.summary.latched_fraction,
            r.summary.energy_residual
        );
        // The integrator's tolerance (rtol 1e-5) and the transient left after 240 s (the
        // slowest decay e^{−ζωt} of the engaged system is below 1e-6 by then) bound the
        // difference; 2e-4 is the accuracy the damper alone reaches (README: ≤ 0.007 %)
        // plus the event location's share.
        assert!((p / p_ref - 1.0).abs() < 2e-4, "td = {td}: {p} vs {p_ref}");
        assert!((r.summary.latched_fraction - 2.0 * td / t).abs() < 0.01);
    }
}

fn study(text: &str) -> Study {
    Study::parse(text, "test.toml").unwrap()
}

fn regular_study(h: f64, t: f64, strategies: &str) -> String {
    format!(
        r#"
[study]
name = "control"
characteristic_width_m = 8.0
[simulation]
duration_s = 300.0
ramp_s = 20.0
transient_s = 150.0
[waves]
seeds = [1]
[[grid]]
name = "regular"
kind = "regular"
height_m = [{h}]
period_s = [{t}]
{strategies}
"#
    )
}

#[test]
fn jointly_tuned_latching_is_at_least_as_good_as_every_point_of_a_grid_scan() {
    let tol = 0.005;
    let text = regular_study(
        2.0,
        8.0,
        &format!(
            r#"
[[strategy]]
name = "phase_control"
kind = "latch_threshold"
tune = {{ lower = 0.0, upper = 1.2, scale = "half_height", max_evaluations = 40, tolerance = {tol}, damping_n_s_per_m = [2.0e4, 2.0e6] }}
"#
        ),
    );
    let study = study(&text);
    let ev = SimulationEvaluator::new(&study).unwrap();
    let cell = &study.cells()[0];
    let rec = evaluate_cell(&study, &ev, cell);
    assert_eq!(rec.status.name(), "ok", "{}", rec.message);
    let tuned = rec.metrics.unwrap().mean_power_mech_w;
    let (b_t, thr_t) = (
        rec.damping_n_s_per_m.unwrap(),
        rec.latch_threshold_m.unwrap(),
    );
    eprintln!(
        "joint: {tuned:.0} W at B = {b_t:.4e} N·s/m, threshold {thr_t:.4} m, {} simulations, on bound (threshold, damping) = ({:?}, {:?})",
        rec.evaluations, rec.control_on_bound, rec.damping_on_bound
    );
    assert!(rec.evaluations <= 40);
    let prepared = ev.prepare(&study, cell).unwrap();
    let mut best = (0.0, 0.0, 0.0);
    for i in 0..7 {
        let b = 2e4 * (100f64).powf(i as f64 / 6.0);
        for j in 0..7 {
            let thr = 1.2 * j as f64 / 6.0;
            let s = Strategy::LatchThreshold {
                threshold_m: Some(thr),
                rule: Default::default(),
                damping_n_s_per_m: Some(b),
            };
            let p = ev.evaluate(&prepared, cell, &s).unwrap().mean_power_mech_w;
            if p > best.0 {
                best = (p, b, thr);
            }
        }
    }
    eprintln!(
        "grid 7 x 7: best {:.0} W at B = {:.4e}, threshold {:.3} m; tuned / best = {:.4}",
        best.0,
        best.1,
        best.2,
        tuned / best.0
    );
    // The search stops when its simplex's powers agree to `tol`: within that of the grid's
    // best (which is itself below the true optimum).
    assert!(tuned >= (1.0 - tol) * best.0, "{tuned} < {}", best.0);
}

/// How much the wrong run scales the excitation by.
const WRONG_FACTOR: f64 = 3.0;

/// The product's evaluator on a sea with [`WRONG_FACTOR`] times the height, its bounds taken
/// from the true sea: the excitation scaled behind the bounds' back.
struct ScaledExcitation(SimulationEvaluator);

fn scaled(cell: &Cell) -> Cell {
    let mut c = cell.clone();
    if let SeaStateSpec::Regular { height, period } = c.sea {
        c.sea = SeaStateSpec::Regular {
            height: WRONG_FACTOR * height,
            period,
        };
    }
    c
}

impl CellEvaluator for ScaledExcitation {
    type Prepared = (PreparedCell, PreparedCell);
    fn prepare(&self, study: &Study, cell: &Cell) -> Result<Self::Prepared> {
        Ok((
            self.0.prepare(study, &scaled(cell))?,
            self.0.prepare(study, cell)?,
        ))
    }
    fn evaluate(&self, p: &Self::Prepared, cell: &Cell, params: &Params) -> Result<CellMetrics> {
        let mut m = self.0.evaluate(&p.0, &scaled(cell), params)?;
        let b = p.1.bounds.as_ref().expect("heave only");
        m.radiation_limit_w = b.radiation_limit_w;
        m.stroke_limit_w = Some(b.stroke_limit_w(m.max_stroke_m));
        Ok(m)
    }
}

#[test]
fn a_run_with_its_excitation_scaled_behind_the_bounds_back_is_flagged_and_counted() {
    // Near resonance (T_N ≈ 2.8 s) both strategies absorb a fair share of the radiation
    // limit, so nine times their power is above it; a correct run is below both bounds.
    let text = regular_study(
        0.5,
        3.0,
        r#"
[[strategy]]
name = "linear_damping"
kind = "linear_damping"
tune = { lower = 1e3, upper = 1e7, max_evaluations = 20, tolerance = 0.01 }
[[strategy]]
name = "phase_control"
kind = "latch_threshold"
tune = { lower = 0.0, upper = 1.2, scale = "half_height", max_evaluations = 20, tolerance = 0.01, damping_n_s_per_m = [1e4, 1e7] }
"#,
    );
    let study = study(&text);
    let ev = SimulationEvaluator::new(&study).unwrap();
    let cells = study.cells();
    let right: Vec<_> = cells
        .iter()
        .map(|c| evaluate_cell(&study, &ev, c))
        .collect();
    for r in &right {
        let m = r.metrics.unwrap();
        let (fl, st) = (m.radiation_limit_w.unwrap(), m.stroke_limit_w.unwrap());
        eprintln!(
            "{}: {:.0} W, Falnes {fl:.0} W ({:.3}), stroke bound {st:.0} W ({:.3})",
            r.strategy,
            m.mean_power_mech_w,
            m.mean_power_mech_w / fl,
            m.mean_power_mech_w / st
        );
        assert!(!r.message.contains("PHYSICAL BOUND"), "{}", r.message);
    }
    // Scaling the excitation by f scales the power by f²: the wrong run is detectable when
    // f² times the correct power is above the Falnes limit.
    for r in &right {
        let m = r.metrics.unwrap();
        assert!(WRONG_FACTOR.powi(2) * m.mean_power_mech_w / m.radiation_limit_w.unwrap() > 1.2);
    }
    let line = wecstudy::output::bounds_line(&right);
    assert!(
        line.starts_with("Physical bounds: 0 of 2 checked cells"),
        "{line}"
    );

    let wrong = ScaledExcitation(SimulationEvaluator::new(&study).unwrap());
    let recs: Vec<_> = cells
        .iter()
        .map(|c| evaluate_cell(&study, &wrong, c))
        .collect();
    for r in &recs {
        eprintln!("scaled {}: {}", r.strategy, r.message);
        assert!(
            r.message.contains("ABOVE A PHYSICAL BOUND"),
            "{}",
            r.message
        );
    }
    let line = wecstudy::output::bounds_line(&recs);
    assert!(
        line.starts_with("Physical bounds: 2 of 2 checked cells"),
        "{line}"
    );
}

#[test]
fn joint_damping_and_declutching_keys_are_validated_naming_key_and_line() {
    let err = |strategies: &str| {
        Study::parse(&regular_study(1.0, 6.0, strategies), "s.toml")
            .unwrap_err()
            .to_string()
    };
    let e = err(
        "[[strategy]]\nname = \"d\"\nkind = \"linear_damping\"\ntune = { lower = 1e4, upper = 1e6, damping_n_s_per_m = [1e4, 1e6] }\n",
    );
    assert!(
        e.contains("s.toml:19:") && e.contains("tune.damping_n_s_per_m"),
        "{e}"
    );
    let e = err(
        "[[strategy]]\nname = \"d\"\nkind = \"declutch_duration\"\ntune = { lower = 0.0, upper = 0.3, scale = \"period\", damping_n_s_per_m = [1e6, 1e4] }\n",
    );
    assert!(
        e.contains("s.toml:19:") && e.contains("0 < lower < upper"),
        "{e}"
    );
    let e = err(
        "[[strategy]]\nname = \"d\"\nkind = \"declutch_duration\"\ntune = { lower = 0.0, upper = 0.3, damping = [1e4, 1e6] }\n",
    );
    assert!(e.contains("s.toml:19:") && e.contains("damping"), "{e}");
    let e = err("[[strategy]]\nname = \"d\"\nkind = \"declutch_duration\"\n");
    assert!(e.contains("needs `duration_s` or `tune`"), "{e}");
    let ok = Study::parse(
        &regular_study(
            1.0,
            6.0,
            "[[strategy]]\nname = \"d\"\nkind = \"declutch_duration\"\nduration_s = 0.5\n",
        ),
        "s.toml",
    );
    assert!(ok.is_ok());
}

#[test]
fn the_old_kebab_case_kinds_are_refused_naming_the_snake_case_spelling() {
    for (old, new) in [
        ("latch-threshold", "latch_threshold"),
        ("linear-damping", "linear_damping"),
        ("latch-duration", "latch_duration"),
        ("declutch-duration", "declutch_duration"),
    ] {
        // a [control] table (case files, `simulate --strategy`, the web app's form)
        let e = toml::from_str::<Strategy>(&format!("kind = \"{old}\"\nduration_s = 1.0"))
            .unwrap_err()
            .to_string();
        assert!(e.contains(&format!("spelled `{new}` now")), "{old}: {e}");
        // a study file's [[strategy]]
        let text = regular_study(
            1.0,
            6.0,
            &format!("[[strategy]]\nname = \"s\"\nkind = \"{old}\"\nduration_s = 0.5\n"),
        );
        let e = Study::parse(&text, "s.toml").unwrap_err().to_string();
        assert!(e.contains(&format!("spelled `{new}` now")), "{old}: {e}");
    }
    // the new spelling reads, and a field of another kind is named
    let s: Strategy = toml::from_str("kind = \"linear_damping\"\ndamping_n_s_per_m = 2e5").unwrap();
    assert_eq!(s.name(), "linear_damping");
    let e = toml::from_str::<Strategy>("kind = \"none\"\nduration_s = 1.0")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("`duration_s` does not apply to kind `none`"),
        "{e}"
    );
}

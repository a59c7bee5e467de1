//! The integrator against closed-form solutions: accuracy, convergence as the tolerance
//! tightens, event times, restarts that do not re-trigger, and the guards that end a run
//! with a status instead of a hang or a panic.

use wecstudy::integrator::{Direction, Dopri5, EventAction, HybridSystem, Options, Status};

/// x'' = −ω² x, with the velocity zero crossing as an event (as a latching controller uses).
struct Oscillator {
    omega: f64,
    events: Vec<f64>,
}

impl HybridSystem for Oscillator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = -self.omega * self.omega * y[0];
    }
    fn n_switches(&self) -> usize {
        1
    }
    fn switches(&mut self, _t: f64, y: &[f64], g: &mut [f64]) {
        g[0] = y[1];
    }
    fn direction(&self, _k: usize) -> Direction {
        Direction::Either
    }
    fn on_event(&mut self, _k: usize, t: f64, _y: &mut [f64]) -> EventAction {
        self.events.push(t);
        EventAction::Continue
    }
}

#[test]
fn velocity_zero_events_fall_at_the_closed_form_times() {
    // x = cos(ωt): ẋ = 0 at t = kπ/ω. Started at x = 1, ẋ = 0 (g = 0 at the start: not armed).
    let omega = 2.0 * std::f64::consts::PI / 2.7;
    let mut sys = Oscillator {
        omega,
        events: vec![],
    };
    let mut y = [1.0, 0.0];
    let mut s = Dopri5::new(2, Options::with_tolerances(1e-9, 1e-10));
    let out = s.integrate(&mut sys, 0.0, &mut y, 20.0, |_| {});
    assert_eq!(out.status, Status::Finished);
    let expected: Vec<f64> = (1..)
        .map(|k| k as f64 * std::f64::consts::PI / omega)
        .take_while(|&t| t < 20.0)
        .collect();
    assert_eq!(sys.events.len(), expected.len(), "events {:?}", sys.events);
    for (a, b) in sys.events.iter().zip(&expected) {
        assert!((a - b).abs() < 1e-8, "event at {a}, expected {b}");
    }
    // The restart after each event did not re-trigger it: one event per crossing.
    assert_eq!(out.stats.events, expected.len());
}

#[test]
fn oscillator_error_falls_as_tolerance_tightens() {
    let omega = 1.3;
    let mut prev = f64::INFINITY;
    for &atol in &[1e-3, 1e-5, 1e-7, 1e-9] {
        let mut sys = Oscillator {
            omega,
            events: vec![],
        };
        let mut y = [1.0, 0.0];
        let mut s = Dopri5::new(2, Options::with_tolerances(atol / 10.0, atol));
        let out = s.integrate(&mut sys, 0.0, &mut y, 50.0, |_| {});
        assert_eq!(out.status, Status::Finished);
        let err = (y[0] - (omega * 50.0).cos()).abs() + (y[1] + omega * (omega * 50.0).sin()).abs();
        assert!(
            err < prev,
            "error {err} at atol {atol} did not fall below {prev}"
        );
        assert!(err < 1e3 * atol, "error {err} far above atol {atol}");
        prev = err;
    }
}

/// A ball bouncing with restitution e: impact times are closed form, and the bounces
/// accumulate at a finite time (Zeno), which must end the run as chattering.
struct Ball {
    e: f64,
    impacts: Vec<f64>,
}

impl HybridSystem for Ball {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = -9.81;
    }
    fn n_switches(&self) -> usize {
        1
    }
    fn switches(&mut self, _t: f64, y: &[f64], g: &mut [f64]) {
        g[0] = y[0];
    }
    fn direction(&self, _k: usize) -> Direction {
        Direction::Falling
    }
    fn on_event(&mut self, _k: usize, t: f64, y: &mut [f64]) -> EventAction {
        self.impacts.push(t);
        y[0] = 0.0;
        y[1] *= -self.e;
        EventAction::Continue
    }
}

#[test]
fn bouncing_ball_impacts_match_closed_form_and_zeno_ends_as_chattering() {
    let g: f64 = 9.81;
    let e = 0.8;
    let mut sys = Ball { e, impacts: vec![] };
    let mut y = [1.0, 0.0];
    let mut s = Dopri5::new(2, Options::with_tolerances(1e-10, 1e-12));
    let out = s.integrate(&mut sys, 0.0, &mut y, 10.0, |_| {});
    // First impact at √(2h/g); then flights of 2 v_k / g with v_k = e^k v_0.
    let v0 = (2.0 * g).sqrt();
    let mut t = (2.0 / g).sqrt();
    let mut v = v0;
    for (k, &ti) in sys.impacts.iter().take(10).enumerate() {
        assert!(
            (ti - t).abs() < 1e-7 * (k + 1) as f64,
            "impact {k} at {ti}, expected {t}"
        );
        v *= e;
        t += 2.0 * v / g;
    }
    // Accumulation time: √(2/g) (1 + 2e/(1−e)) ≈ 4.06 s, before t_end = 10 s.
    let t_zeno = (2.0 / g).sqrt() * (1.0 + 2.0 * e / (1.0 - e));
    match out.status {
        Status::Chattering { t, .. } | Status::StepSizeTooSmall { t, .. } => {
            assert!(
                (t - t_zeno).abs() < 1e-3,
                "ended at {t}, Zeno time {t_zeno}"
            )
        }
        other => panic!("expected chattering near {t_zeno}, got {other:?}"),
    }
}

/// ẏ = y², y(0) = 1: blows up at t = 1.
struct BlowUp;
impl HybridSystem for BlowUp {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[0] * y[0];
    }
    fn n_switches(&self) -> usize {
        0
    }
    fn switches(&mut self, _t: f64, _y: &[f64], _g: &mut [f64]) {}
    fn direction(&self, _k: usize) -> Direction {
        Direction::Either
    }
    fn on_event(&mut self, _k: usize, _t: f64, _y: &mut [f64]) -> EventAction {
        EventAction::Continue
    }
}

#[test]
fn a_blow_up_ends_with_a_status_near_the_singularity_not_a_hang() {
    let mut y = [1.0];
    let mut s = Dopri5::new(1, Options::default());
    let out = s.integrate(&mut BlowUp, 0.0, &mut y, 2.0, |_| {});
    assert!(!out.status.is_success(), "{:?}", out.status);
    assert!(out.t < 1.001 && out.t > 0.99, "ended at {}", out.t);
}

#[test]
fn max_steps_guard_ends_the_run() {
    let mut y = [1.0, 0.0];
    let opts = Options {
        max_steps: 10,
        ..Options::with_tolerances(1e-10, 1e-10)
    };
    let mut s = Dopri5::new(2, opts);
    let out = s.integrate(
        &mut Oscillator {
            omega: 1.0,
            events: vec![],
        },
        0.0,
        &mut y,
        100.0,
        |_| {},
    );
    assert!(
        matches!(out.status, Status::MaxSteps { .. }),
        "{:?}",
        out.status
    );
}

#[test]
fn observer_sees_contiguous_steps_covering_the_interval() {
    let mut y = [1.0, 0.0];
    let mut s = Dopri5::new(2, Options::default());
    let mut last = 0.0;
    let mut gaps = 0;
    let out = s.integrate(
        &mut Oscillator {
            omega: 2.0,
            events: vec![],
        },
        0.0,
        &mut y,
        30.0,
        |st| {
            if (st.t0 - last).abs() > 1e-12 {
                gaps += 1;
            }
            last = st.t1;
        },
    );
    assert_eq!(out.status, Status::Finished);
    assert_eq!(gaps, 0);
    assert!((last - 30.0).abs() < 1e-9);
}

//! The thesis PTO: gas spring, converters, generator, wire and the coupled mechanics.
#![allow(clippy::needless_range_loop)] // index arithmetic over small mass matrices reads clearer

use wecstudy::pto::thesis::converter::{Converter, Direction, Drivetrain};
use wecstudy::pto::thesis::gas_spring::GasSpring;
use wecstudy::pto::thesis::generator::PowerCurve;
use wecstudy::pto::thesis::oscillator::{Mode, PtoState};
use wecstudy::pto::thesis::wire::{WireGeometry, plastic_impact, quad};
use wecstudy::pto::thesis::{BuoyStatics, ThesisPto, ThesisPtoConfig, WireModel};

// The built-in hull's (hemisphere r = 4 m under 2 m of submerged cylinder, rotation centre at
// its centre of gravity 2.5 m down): (2/3)π r³ + π r² · 2 m.
const STATICS: BuoyStatics = BuoyStatics {
    rho: 1025.0,
    g: 9.81,
    displaced_volume: 234.572,
    mass: 25_000.0,
    reference_depth: 2.5,
};

fn default_pto() -> ThesisPto {
    ThesisPto::new(&ThesisPtoConfig::default(), &STATICS, None, None, 0, None).unwrap()
}

/// [2.52] written out literally from the thesis's parameters.
fn closed_form_gas_force(gs: &GasSpring, x: f64) -> f64 {
    let a = gs.area;
    let g = gs.gamma;
    a * (gs.p0_lower * (gs.v0_lower / (gs.v0_lower + a * (x + gs.l_stroke))).powf(g)
        - gs.p0_upper * (gs.v0_upper / (gs.v0_upper - a * (x + gs.l_stroke))).powf(g))
}

#[test]
fn gas_force_matches_the_closed_form_adiabatic_expression() {
    let gs = default_pto().gas;
    for i in 0..=40 {
        let x = -2.5 + 0.15 * i as f64;
        let f = gs.force(x);
        let f_ref = closed_form_gas_force(&gs, x);
        assert!(
            (f - f_ref).abs() <= 1e-12 * f_ref.abs().max(1.0),
            "x = {x}: {f} vs {f_ref}"
        );
    }
    // p V^γ is the same at every position (adiabatic).
    let (vl0, vu0) = gs.volumes(0.0);
    let (pl0, pu0) = gs.pressures(0.0);
    let (vl, vu) = gs.volumes(1.3);
    let (pl, pu) = gs.pressures(1.3);
    assert!((pl * vl.powf(1.4) / (pl0 * vl0.powf(1.4)) - 1.0).abs() < 1e-13);
    assert!((pu * vu.powf(1.4) / (pu0 * vu0.powf(1.4)) - 1.0).abs() < 1e-13);
}

#[test]
fn gas_energy_derivative_is_minus_the_force() {
    let gs = default_pto().gas;
    let h = 1e-4;
    for i in 0..=20 {
        let x = -2.0 + 0.2 * i as f64;
        let de = (gs.energy(x + h) - gs.energy(x - h)) / (2.0 * h);
        let f = gs.force(x);
        // central difference: error ~ h² F''' ≈ 1e-8 relative; energies ~1e7 J so rounding ~1e-5 N/…
        assert!(
            (de + f).abs() < 1e-6 * f.abs(),
            "x = {x}: dE/dx = {de}, F = {f}"
        );
    }
}

#[test]
fn gas_energy_equals_the_integral_of_p_dv() {
    let gs = default_pto().gas;
    for &x in &[-2.0, -0.7, 0.5, 1.6, 2.9] {
        // Simpson's rule on −∫₀ˣ (p_l dV_l/dx' + p_u dV_u/dx') dx' = −∫₀ˣ A (p_l − p_u) dx'.
        let n = 2000;
        let h = x / n as f64;
        let mut s = 0.0;
        for k in 0..=n {
            let xi = k as f64 * h;
            let (pl, pu) = gs.pressures(xi);
            let w = if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            s += w * gs.area * (pl - pu);
        }
        let work = -s * h / 3.0;
        let de = gs.energy(x) - gs.energy(0.0);
        assert!(
            (de - work).abs() < 1e-9 * de.abs().max(1.0),
            "x = {x}: ΔE = {de}, −∫p dV = {work}"
        );
    }
}

#[test]
fn gas_stiffness_is_minus_the_force_gradient() {
    let gs = default_pto().gas;
    let h = 1e-4;
    for &x in &[-1.5, 0.0, 1.5] {
        let k = -(gs.force(x + h) - gs.force(x - h)) / (2.0 * h);
        assert!(
            (k - gs.stiffness(x)).abs() < 1e-6 * k,
            "x = {x}: {k} vs {}",
            gs.stiffness(x)
        );
    }
}

#[test]
fn gas_spring_balances_the_pretension_and_weight_for_any_buoy() {
    for &(mass, vol) in &[(25_000.0, 134.041), (40_000.0, 134.041), (25_000.0, 100.0)] {
        let st = BuoyStatics {
            mass,
            displaced_volume: vol,
            ..STATICS
        };
        let pto = ThesisPto::new(&ThesisPtoConfig::default(), &st, None, None, 0, None).unwrap();
        let residual = pto.gas.force(0.0) - pto.m_osc * pto.g + st.excess_buoyancy();
        // The equilibrium offset this residual would cause, with the gas stiffness alone (the
        // softest spring holding the oscillator), is far below 1 mm.
        let offset = residual.abs() / pto.gas.stiffness(0.0);
        assert!(
            offset < 1e-9,
            "m_b = {mass}: residual {residual} N, offset {offset} m"
        );
    }
}

#[test]
fn an_unbalanceable_charge_is_an_error_naming_the_field() {
    let cfg = ThesisPtoConfig {
        v0_upper_m3: 0.5,
        ..Default::default()
    };
    let e = ThesisPto::new(&cfg, &STATICS, None, None, 0, None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("pto.v0_upper_m3"), "{e}");
    let heavy = BuoyStatics {
        mass: 300_000.0, // more than the built-in hull's displaced 240 t
        ..STATICS
    };
    let e = ThesisPto::new(&ThesisPtoConfig::default(), &heavy, None, None, 0, None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("buoy.mass_kg"), "{e}");
    let cfg = ThesisPtoConfig {
        pfrac_up: 1.5,
        ..Default::default()
    };
    let e = ThesisPto::new(&cfg, &STATICS, None, None, 0, None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("pto.pfrac_up"), "{e}");
}

#[test]
fn config_rejects_unknown_fields_and_defaults_the_rest() {
    let cfg: ThesisPtoConfig = toml::from_str("m_osc_kg = 1500.0\n[generator]\nrated_power_w = 2e5\nrated_speed_rad_s = 90.0\nexponent = 3.0\nefficiency = 0.9\n").unwrap();
    assert_eq!(cfg.m_osc_kg, 1500.0);
    assert_eq!(cfg.generator.rated_power_w, 2e5);
    assert_eq!(cfg.d_cyl_m, ThesisPtoConfig::default().d_cyl_m);
    let err = toml::from_str::<ThesisPtoConfig>("m_osc = 1500.0\n")
        .unwrap_err()
        .to_string();
    assert!(err.contains("m_osc"), "{err}");
    let cfg: ThesisPtoConfig = toml::from_str("wire = \"always_taut\"\n").unwrap();
    assert_eq!(cfg.wire, WireModel::AlwaysTaut);
}

#[test]
fn default_device_is_consistent() {
    // A∞,33 = 76.9 t and C33 = ρgπr² of the built-in hull (r = 4 m).
    let pto = default_pto();
    let c = pto.consistency(
        25_000.0,
        76_900.0,
        1025.0 * 9.81 * std::f64::consts::PI * 16.0,
        5.0,
    );
    assert!(c.ok, "{:?}", c.problems);
    assert!(c.gas_stiffness_n_per_m < 0.5 * c.c33_n_per_m);
    assert!(c.natural_period_with_pto_s < c.natural_period_alone_s); // the gas spring stiffens heave
    // the flywheel keeps spinning for longer than half the shortest wave period
    assert!(c.free_decay_time_s >= 2.5, "{}", c.free_decay_time_s);
    // The previous default, 3 kg·m² on the bare curve: a free flywheel stops within 40 ms.
    let small_flywheel = ThesisPtoConfig {
        j_fw_kgm2: 3.0,
        free_decay_s: None,
        ..Default::default()
    };
    let pto = ThesisPto::new(&small_flywheel, &STATICS, None, None, 0, None).unwrap();
    let c = pto.consistency(25_000.0, 76_900.0, 505_000.0, 5.0);
    assert!(
        !c.ok && c.problems[0].contains("stores nothing"),
        "{:?}",
        c.problems
    );
    assert!(c.free_decay_time_s < 0.05, "{}", c.free_decay_time_s);
}

#[test]
fn generator_torque_times_speed_is_the_curve_power() {
    let g = PowerCurve::default();
    for i in 0..=50 {
        let w = 4.0 * i as f64;
        assert!((g.torque(w) * w - g.power(w)).abs() < 1e-9 * g.rated_power_w);
        assert!(g.power(w) <= g.rated_power_w);
    }
    let r = g.rated_speed_rad_s;
    assert!((g.torque(r * (1.0 - 1e-12)) - g.torque(r * (1.0 + 1e-12))).abs() < 1e-6);
    assert_eq!(g.torque(0.0), 0.0);
    assert_eq!(g.torque(-3.0), 0.0);
    assert!(PowerCurve::new(1e5, 50.0, 1.0, 0.9).is_err());
}

fn converter(direction: Direction) -> Converter {
    Converter {
        direction,
        drivetrain: Drivetrain {
            j_fw: 3.0,
            gear_ratio: 10.0,
            r_pin: 0.25,
        },
        generator: PowerCurve::new(300e3, 100.0, 3.0, 0.92).unwrap(),
        pfrac: 0.8,
        free_decay_s: None,
    }
}

#[test]
fn engaged_transmission_force_is_reflected_inertia_plus_generator_force() {
    for dir in [Direction::Up, Direction::Down] {
        let c = converter(dir);
        let x_dot = 2.0 * dir.sign();
        let xi = c.engaged_speed(x_dot);
        assert!(xi > 0.0);
        for &a in &[-3.0, 0.0, 4.0] {
            let f = c.transmission_force(xi, a);
            let expected = -c.drivetrain.reflected_mass() * a + c.generator_force(xi);
            assert!((f - expected).abs() < 1e-9 * f.abs().max(1.0));
            // the power the oscillator gives the converter equals the flywheel's power intake
            let p_osc = -f * x_dot;
            let p_fw = c.clutch_torque(xi, a) * xi;
            assert!((p_osc - p_fw).abs() < 1e-9 * p_osc.abs().max(1.0));
        }
        // the generator always resists the motion
        assert!(c.generator_force(xi) * x_dot < 0.0);
    }
}

#[test]
fn clutch_engages_when_caught_up_and_releases_when_overrun() {
    let up = converter(Direction::Up);
    let down = converter(Direction::Down);
    // Moving up at 1 m/s (40 rad/s engaged): catches a flywheel at 30 but not one at 50.
    assert!(up.engage_function(1.0, 30.0) > 0.0 && up.engage_function(1.0, 50.0) < 0.0);
    // The down converter is never caught by upward motion.
    assert!(down.engage_function(1.0, 0.0) < 0.0);
    assert!(down.engage_function(-1.0, 30.0) > 0.0);
    // Released exactly when the oscillator decelerates faster than the free flywheel would.
    let xi = 40.0;
    let a_free = up.free_acceleration(xi) / up.drivetrain.ratio();
    assert!(up.clutch_torque(xi, a_free + 1e-6) > 0.0 && up.clutch_torque(xi, a_free - 1e-6) < 0.0);
    let a_free_down = -down.free_acceleration(xi) / down.drivetrain.ratio();
    assert!(
        down.clutch_torque(xi, a_free_down - 1e-6) > 0.0
            && down.clutch_torque(xi, a_free_down + 1e-6) < 0.0
    );
}

#[test]
fn the_speed_proportional_controller_decays_a_free_flywheel_exponentially_and_caps_at_rated_power()
{
    // The default generator (500 kW rated at 80 rad/s, P ∝ ω²) under the default controller
    // (τ = 4 s): the torque asked is J ξ̇ / τ, within the curve.
    let pto = default_pto();
    let c = pto.converters[0];
    let tau = c.free_decay_s.unwrap();
    let j = c.drivetrain.j_fw;
    // Below the speed where J ξ̇²/τ reaches the rated power: J ξ̇̈ = −J ξ̇/τ, ξ̇(t) = ξ̇₀ e^{−t/τ}.
    let xi0 = 60.0;
    assert!(j * xi0 * xi0 / tau < c.generator.rated_power_w);
    let (mut xi, dt) = (xi0, 1e-3);
    for _ in 0..8000 {
        let f = |v: f64| c.free_acceleration(v);
        let k1 = f(xi);
        let k2 = f(xi + 0.5 * dt * k1);
        let k3 = f(xi + 0.5 * dt * k2);
        let k4 = f(xi + dt * k3);
        xi += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    let exact = xi0 * (-8.0 / tau).exp();
    assert!((xi - exact).abs() < 1e-9 * exact, "{xi} vs {exact}");
    // Shaft power is torque times speed, never above rated, and the controller's share
    // P_frac(ξ̇) stays within [0, Pfrac].
    for k in 1..=60 {
        let w = 5.0 * k as f64;
        let p = c.shaft_power(w);
        assert!((p - c.generator_torque(w) * w).abs() < 1e-9 * p.max(1.0));
        assert!(p <= c.generator.rated_power_w * (1.0 + 1e-12));
        let share = c.pfrac_at(w);
        assert!((0.0..=c.pfrac + 1e-12).contains(&share), "ω = {w}: {share}");
        // well above the controller's crossover the curve's rated power is what is drawn
        if j * w * w / tau > 2.0 * c.generator.rated_power_w {
            assert!((p - c.pfrac * c.generator.rated_power_w).abs() < 1e-6 * p);
        }
    }
}

#[test]
fn free_flywheel_slows_down_without_reversing() {
    let c = converter(Direction::Up);
    // J ξ̈ = −Pfrac T(ξ̇), T ∝ ξ̇² below rated: ξ̇(t) = ξ̇₀ / (1 + k ξ̇₀ t), never negative.
    let k = c.pfrac * c.generator.rated_power_w
        / c.generator.rated_speed_rad_s.powi(3)
        / c.drivetrain.j_fw;
    let (mut xi, dt) = (80.0, 1e-3);
    for _ in 0..20_000 {
        // RK4
        let f = |v: f64| c.free_acceleration(v);
        let k1 = f(xi);
        let k2 = f(xi + 0.5 * dt * k1);
        let k3 = f(xi + 0.5 * dt * k2);
        let k4 = f(xi + dt * k3);
        xi += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        assert!(xi > 0.0);
    }
    let exact = 80.0 / (1.0 + k * 80.0 * 20.0);
    assert!((xi - exact).abs() < 1e-8 * exact, "{xi} vs {exact}");
}

fn surge_heave_wire() -> WireGeometry {
    WireGeometry::new(50.0, 4.0, Some(0), 1, Some(2)).unwrap()
}

#[test]
fn wire_rate_and_curvature_match_finite_differences_of_the_span() {
    let w = surge_heave_wire();
    // a smooth trajectory q(t) of surge, heave, pitch
    let q = |t: f64| {
        [
            3.0 * (0.7 * t).sin(),
            1.5 * (0.8 * t).cos(),
            0.1 * (0.9 * t).sin(),
        ]
    };
    let qd = |t: f64| {
        [
            2.1 * (0.7 * t).cos(),
            -1.2 * (0.8 * t).sin(),
            0.09 * (0.9 * t).cos(),
        ]
    };
    let qdd = |t: f64| {
        [
            -1.47 * (0.7 * t).sin(),
            -0.96 * (0.8 * t).cos(),
            -0.081 * (0.9 * t).sin(),
        ]
    };
    let h = 1e-4;
    for i in 0..10 {
        let t = 0.7 * i as f64;
        let k = w.kinematics(&q(t), &qd(t));
        let lp = w.kinematics(&q(t + h), &qd(t + h)).length;
        let lm = w.kinematics(&q(t - h), &qd(t - h)).length;
        let rate_fd = (lp - lm) / (2.0 * h);
        let acc_fd = (lp - 2.0 * k.length + lm) / (h * h);
        assert!(
            (k.rate - rate_fd).abs() < 1e-7,
            "t = {t}: {} vs {rate_fd}",
            k.rate
        );
        let a = qdd(t);
        let acc = k.w[0] * a[0] + k.w[1] * a[1] + k.w[2] * a[2] + k.kappa;
        assert!((acc - acc_fd).abs() < 1e-4, "t = {t}: {acc} vs {acc_fd}");
    }
    // heave only: the span is the rest span plus heave, the direction vertical
    let w1 = WireGeometry::new(50.0, 4.0, None, 0, None).unwrap();
    let k = w1.kinematics(&[0.8], &[1.2]);
    assert!(
        (k.length - 46.8).abs() < 1e-12 && (k.rate - 1.2).abs() < 1e-12 && k.kappa.abs() < 1e-15
    );
}

#[test]
fn plastic_impact_conserves_momentum_and_books_the_lost_energy() {
    // Buoy (2 DOF, coupled mass matrix) hits the oscillator along a tilted wire.
    let m = [[90_000.0, 5_000.0], [5_000.0, 95_000.0]];
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let minv = [m[1][1] / det, -m[0][1] / det, -m[1][0] / det, m[0][0] / det];
    let w = [0.1, 0.995, 0.0];
    let qd = [0.3, 1.4];
    let m_osc = 2000.0;
    let x_dot = -0.5;
    let rate = w[0] * qd[0] + w[1] * qd[1];
    let beta = quad(&minv, 2, &w, &w[..2]);
    let (imp, loss) = plastic_impact(rate, x_dot, beta, 1.0 / m_osc);
    let dq = [
        -(minv[0] * w[0] + minv[1] * w[1]) * imp,
        -(minv[2] * w[0] + minv[3] * w[1]) * imp,
    ];
    let qd2 = [qd[0] + dq[0], qd[1] + dq[1]];
    let x_dot2 = x_dot + imp / m_osc;
    // after: the span's rate equals the oscillator's velocity (plastic)
    assert!((w[0] * qd2[0] + w[1] * qd2[1] - x_dot2).abs() < 1e-12);
    let ke = |v: [f64; 2], x: f64| {
        0.5 * (v[0] * (m[0][0] * v[0] + m[0][1] * v[1]) + v[1] * (m[1][0] * v[0] + m[1][1] * v[1]))
            + 0.5 * m_osc * x * x
    };
    let lost = ke(qd, x_dot) - ke(qd2, x_dot2);
    assert!((lost - loss).abs() < 1e-9 * loss, "{lost} vs {loss}");
    // momentum along the wire: the buoy's generalised momentum change is −w·I, the oscillator's +I
    let dp_buoy = [
        m[0][0] * dq[0] + m[0][1] * dq[1],
        m[1][0] * dq[0] + m[1][1] * dq[1],
    ];
    assert!(
        (dp_buoy[0] + w[0] * imp).abs() < 1e-9 * imp
            && (dp_buoy[1] + w[1] * imp).abs() < 1e-9 * imp
    );
}

/// Mass matrix and its inverse for a surge–heave–pitch buoy.
fn mass3() -> ([[f64; 3]; 3], [f64; 9]) {
    let m = [
        [95_000.0, 0.0, -20_000.0],
        [0.0, 94_000.0, 0.0],
        [-20_000.0, 0.0, 600_000.0],
    ];
    let a = nalgebra::Matrix3::from_fn(|i, j| m[i][j]);
    let inv = a.try_inverse().unwrap();
    let mut minv = [0.0; 9];
    for i in 0..3 {
        for j in 0..3 {
            minv[i * 3 + j] = inv[(i, j)];
        }
    }
    (m, minv)
}

#[test]
fn coupled_mechanics_conserve_power_in_every_mode() {
    // Pointwise power balance: d/dt (kinetic + PTO potential) = buoy force power
    // − friction − damping − generator shaft power, in every mode, at arbitrary states.
    let cfg = ThesisPtoConfig {
        friction_n_s_per_m: 3000.0,
        ..Default::default()
    };
    let pto = ThesisPto::new(&cfg, &STATICS, None, Some(0), 1, Some(2)).unwrap();
    let (m, minv) = mass3();
    let q = [2.0, 0.7, 0.05];
    let qd0 = [0.4, 1.1, 0.03];
    let fb = [5e4, pto.pretension + 2e5, -3e4];
    let wk0 = pto.wire.kinematics(&q, &qd0);
    let x = wk0.length - pto.wire.rest_length();
    let mu_damp = 5e4;
    for &(taut, latched, engaged) in &[
        (true, false, [false, false]),
        (true, false, [true, false]),
        (false, false, [true, false]),
        (true, true, [false, false]),
        (false, true, [false, false]),
        (false, false, [false, false]),
    ] {
        let mode = Mode {
            taut,
            latched,
            engaged,
            limited: [false, false],
        };
        // latched and taut: the buoy moves only across the wire (wᵀq̇ = 0)
        let mut qd = qd0;
        if latched && taut {
            let ww: f64 = wk0.w.iter().map(|v| v * v).sum();
            for i in 0..3 {
                qd[i] -= wk0.rate / ww * wk0.w[i];
            }
        }
        let wk = pto.wire.kinematics(&q, &qd);
        let x_dot = if latched {
            0.0
        } else if taut {
            wk.rate
        } else {
            0.3
        };
        let mut xi_dot = [55.0, 20.0];
        if engaged[0] {
            xi_dot[0] = pto.converters[0].engaged_speed(x_dot);
        }
        let s = PtoState { x, x_dot, xi_dot };
        let a = pto.accelerations(mode, &minv, 3, &fb, &wk, &s, pto.gas.force(s.x), mu_damp);
        let mut ke_rate = 0.0;
        for i in 0..3 {
            for j in 0..3 {
                ke_rate += qd[i] * m[i][j] * a.qdd[j];
            }
        }
        ke_rate += pto.m_osc * x_dot * a.x_ddot;
        for j in 0..2 {
            ke_rate += pto.converters[j].drivetrain.j_fw * xi_dot[j] * a.xi_ddot[j];
        }
        let pot_rate = -(a.gas_force - pto.m_osc * pto.g) * x_dot;
        let p_in: f64 = (0..3).map(|i| fb[i] * qd[i]).sum();
        let p_gen: f64 = (0..2)
            .map(|j| pto.converters[j].shaft_power(xi_dot[j]))
            .sum();
        let p_diss = (pto.friction + mu_damp) * x_dot * x_dot + p_gen;
        // wire work: the tension does work −T ḋ on the buoy and +T ẋ on the oscillator
        let p_wire = if taut {
            0.0
        } else {
            -a.tension * (wk.rate - x_dot)
        };
        let residual = ke_rate + pot_rate - (p_in - p_diss + p_wire);
        assert!(
            residual.abs() < 1e-9 * p_in.abs(),
            "{mode:?}: residual {residual} W of {p_in} W"
        );
        if latched {
            assert_eq!(a.x_ddot, 0.0, "the latched oscillator must not accelerate");
            if taut {
                let span_acc: f64 = (0..3).map(|i| wk.w[i] * a.qdd[i]).sum::<f64>() + wk.kappa;
                assert!(
                    span_acc.abs() < 1e-12,
                    "the latched span creeps: {span_acc}"
                );
            }
        }
        if engaged[0] && !latched {
            assert!((a.xi_ddot[0] - pto.converters[0].drivetrain.ratio() * a.x_ddot).abs() < 1e-12);
        }
    }
}

#[test]
fn heave_only_taut_mechanics_is_the_summed_mass_equation() {
    // [3.7] with W_T = 1 in heave: (m_b + A∞ + m_osc + m_fw) z̈ = F_b + F_PTO.
    let pto = default_pto();
    let m = 94_000.0;
    let minv = [1.0 / m];
    let fb = [pto.pretension - 3e5];
    let wk = pto.wire.kinematics(&[0.4], &[1.5]);
    let s = PtoState {
        x: 0.4,
        x_dot: 1.5,
        xi_dot: [pto.converters[0].engaged_speed(1.5), 0.0],
    };
    let mode = Mode {
        taut: true,
        latched: false,
        engaged: [true, false],
        limited: [false, false],
    };
    let a = pto.accelerations(mode, &minv, 1, &fb, &wk, &s, pto.gas.force(s.x), 0.0);
    let (f_o, ..) = pto.oscillator_forces(mode.engaged, &s, 0.0);
    let m_total = m + pto.m_osc + pto.converters[0].drivetrain.reflected_mass();
    let expected = (fb[0] + f_o) / m_total;
    assert!((a.qdd[0] - expected).abs() < 1e-12 * expected.abs());
    assert!((a.x_ddot - a.qdd[0]).abs() < 1e-15);
}

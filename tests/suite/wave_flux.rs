//! The sea's power flux (deep water by the IEC formulas, finite depth through the group
//! velocity), tabulated spectra and measured records: what a site description feeds the study.

use std::f64::consts::{PI, TAU};

use super::waves::{G, RHO, hydro};
use wecstudy::waves::flux::group_velocity;
use wecstudy::waves::measured::parse_spectrum_csv;
use wecstudy::waves::{
    Discretisation, ElevationRecord, Normalisation, Ramp, SeaState, Spectrum, SpectrumShape,
    WaveComponents, WaveExcitation, power_flux_irregular, power_flux_regular, wave_number,
};

#[test]
fn deep_water_power_flux_follows_the_iec_formulas() {
    let j = power_flux_regular(RHO, G, 2.0, 8.0, None).unwrap();
    assert!((j - RHO * G * G * 4.0 * 8.0 / (32.0 * PI)).abs() < 1e-9 * j);
    let s = Spectrum::from_te(SpectrumShape::jonswap(3.3), 2.0, 7.0, Normalisation::Exact).unwrap();
    let ji = power_flux_irregular(RHO, G, &s, None).unwrap();
    assert!((ji - RHO * G * G * 4.0 * 7.0 / (64.0 * PI)).abs() < 1e-9 * ji);
    // Finite but deep: the group-velocity integral gives the deep value.
    let jd = power_flux_irregular(RHO, G, &s, Some(2000.0)).unwrap();
    assert!((jd / ji - 1.0).abs() < 1e-6, "deep-ish {jd} vs {ji}");
    let sea = SeaState::Regular {
        height: 2.0,
        period: 8.0,
    };
    assert_eq!(sea.power_flux(RHO, G, None).unwrap(), j);
    assert!(
        power_flux_regular(RHO, G, 0.0, 8.0, None)
            .unwrap_err()
            .to_string()
            .contains("`height`")
    );
    assert!(
        power_flux_regular(RHO, G, 1.0, 8.0, Some(-3.0))
            .unwrap_err()
            .to_string()
            .contains("`depth`")
    );
}

#[test]
fn finite_depth_power_flux_uses_the_group_velocity() {
    // Independent dispersion by bisection, then c_g = ½ (ω/k)(1 + 2kd/sinh 2kd).
    let (t, d, hgt) = (12.0, 15.0, 1.5);
    let w = TAU / t;
    let (mut lo, mut hi) = (1e-6, 10.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if G * mid * (mid * d).tanh() > w * w {
            hi = mid
        } else {
            lo = mid
        }
    }
    let k = 0.5 * (lo + hi);
    assert!((wave_number(w, G, Some(d)) / k - 1.0).abs() < 1e-12);
    let cg = 0.5 * w / k * (1.0 + 2.0 * k * d / (2.0 * k * d).sinh());
    assert!((group_velocity(w, G, Some(d)) / cg - 1.0).abs() < 1e-12);
    let j = power_flux_regular(RHO, G, hgt, t, Some(d)).unwrap();
    assert!((j / (RHO * G * hgt * hgt / 8.0 * cg) - 1.0).abs() < 1e-12);
    // Shallow-water limit: c_g → √(g d) when k d ≪ 1 (here k d ≈ 0.06, c_g within 0.2 %).
    let shallow = power_flux_regular(RHO, G, hgt, 60.0, Some(2.0)).unwrap();
    assert!((shallow / (RHO * G * hgt * hgt / 8.0 * (G * 2.0f64).sqrt()) - 1.0).abs() < 2e-3);
}

#[test]
fn tabulated_spectrum_reproduces_its_table_and_scales_as_a_shape() {
    let jon = Spectrum::new(SpectrumShape::jonswap(3.3), 2.0, 9.0, Normalisation::Exact).unwrap();
    let mut csv = String::from("f,S\n");
    for i in 1..=400 {
        let f = 0.01 + i as f64 * 0.002;
        csv += &format!("{f},{}\n", jon.density(TAU * f) * TAU);
    }
    let tab = parse_spectrum_csv(&csv, "spec.csv").unwrap();
    for i in [30, 50, 200] {
        let f = 0.01 + i as f64 * 0.002; // table nodes: exact
        assert!(
            (tab.density(TAU * f) / jon.density(TAU * f) - 1.0).abs() < 1e-12,
            "f = {f}"
        );
    }
    assert!((tab.hm0() / 2.0 - 1.0).abs() < 2e-3, "Hm0 {}", tab.hm0());
    assert!(
        (tab.te() / jon.te() - 1.0).abs() < 2e-3,
        "Te {} vs {}",
        tab.te(),
        jon.te()
    );
    // As a shape: any Hs and Te.
    let sea = SeaState::irregular(tab.shape().clone(), 3.0, 6.0);
    let s = sea.spectrum().unwrap().unwrap();
    assert!((s.hm0() - 3.0).abs() < 1e-9 && (s.te() - 6.0).abs() < 1e-9);
    // Errors name the file and line.
    let e = parse_spectrum_csv("f,S\n0.1,1\n0.2,x\n", "bad.csv")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("bad.csv:3:"), "{e}");
    let e = parse_spectrum_csv("period,S\n0.1,1\n", "bad.csv")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("bad.csv:1:"), "{e}");
}

#[test]
fn measured_record_round_trips_through_its_fourier_components() {
    let h = hydro(5.0);
    let (dt, n) = (0.25, 2048usize);
    let big_t = dt * n as f64;
    // Three components on the record's own frequency grid: recovered exactly.
    let ks = [40usize, 95, 170];
    let truth = WaveComponents {
        omega: ks.iter().map(|&k| TAU * k as f64 / big_t).collect(),
        amplitude: vec![0.7, 0.4, 0.1],
        phase: vec![0.3, -2.0, 1.0],
    };
    let mut csv = String::from("# buoy\ntime_s,eta_m\n");
    for j in 0..n {
        csv += &format!(
            "{},{:.15}\n",
            j as f64 * dt,
            truth.elevation_direct(j as f64 * dt)
        );
    }
    let rec = ElevationRecord::parse_csv(&csv, "rec.csv").unwrap();
    assert_eq!(rec.eta.len(), n);
    let d = SeaState::Measured(rec)
        .components(h.omega_range(), &Discretisation::new(big_t, 0))
        .unwrap();
    let big: Vec<usize> = (0..d.components.len())
        .filter(|&i| d.components.amplitude[i] > 1e-9)
        .collect();
    assert_eq!(big.len(), 3);
    for (m, &i) in big.iter().enumerate() {
        assert!((d.components.omega[i] - truth.omega[m]).abs() < 1e-12);
        assert!((d.components.amplitude[i] - truth.amplitude[m]).abs() < 1e-9);
        assert!((d.components.phase[i] - truth.phase[m]).abs() < 1e-9);
    }
    let exc = WaveExcitation::new(&d.components, &h, big_t, Ramp::default()).unwrap();
    let t = 123.45;
    assert!((exc.elevation(t) - truth.elevation_direct(t)).abs() < 1e-6);
    let e = ElevationRecord::parse_csv("t,eta\n0,0\n1,0\n2.5,0\n3.5,0\n4.5,0\n", "r.csv")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("r.csv:4:"), "{e}");
}

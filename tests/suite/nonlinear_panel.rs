//! The panel evaluation of nonlinear hydrostatics (`device.hull.evaluation = "panel"`, a
//! mesh file as the hull), held true against the fast axisymmetric evaluation on the built-in
//! hull (with mesh refinement), by the energy balance, and by a hull file written here giving
//! the run of the mesh it was written from.
//!
//! Cost: the panel path integrates the pressure at 6 points of every wet triangle at every
//! right-hand side, so its runs here are short regular-wave records on modest meshes.

use std::sync::Arc;
use std::time::Instant;

use wecstudy::control::{Strategy, ThresholdRule};
use wecstudy::geometry::mesh::Mesh;
use wecstudy::geometry::profile::HullProfile;
use wecstudy::simulation::Model;
use wecstudy::simulation::Response;
use wecstudy::simulation::buoy::Buoy;
use wecstudy::simulation::config::{DeviceConfig, SimulationConfig};
use wecstudy::simulation::hull::{Evaluation, HullConfig, Hydrostatics};
use wecstudy::waves::SeaState;

fn device(hull: HullConfig) -> DeviceConfig {
    DeviceConfig {
        hydrostatics: Hydrostatics::Nonlinear,
        hull,
        ..Default::default()
    }
}

fn revolved(sectors: usize) -> HullConfig {
    HullConfig {
        evaluation: Some(Evaluation::Panel),
        sectors: Some(sectors),
        ..Default::default()
    }
}

/// 140 s from rest, averaged over the last 10 periods of 8 s (from 60 s; the ramp is 20 s).
fn config() -> SimulationConfig {
    SimulationConfig {
        duration_s: 140.0,
        transient_s: 60.0,
        ..SimulationConfig::default()
    }
}

/// Phase control: threshold latching at the controller's default threshold.
fn latch() -> Strategy {
    Strategy::LatchThreshold {
        threshold_m: None,
        rule: ThresholdRule::default(),
        damping_n_s_per_m: None,
    }
}

fn run(m: &Model, sea: &SeaState) -> (Response, f64) {
    let t0 = Instant::now();
    let r = m.simulate(sea, &latch(), &config()).expect("a run");
    assert_eq!(r.summary.status, "finished");
    (r, t0.elapsed().as_secs_f64())
}

/// The heave force of the water apart from radiation and drag — still water, the wave's
/// pressure on the wetted surface and diffraction — with `m`'s evaluation along the
/// trajectory (`t`, `q`) of a run of `sea` with `cfg`'s record.
pub(crate) fn hydro_force(
    m: &Model,
    sea: &SeaState,
    cfg: &SimulationConfig,
    t: &[f64],
    q: &[f64],
) -> Vec<f64> {
    let comps = m.components(sea, cfg).unwrap().components;
    let exc = Arc::new(m.excitation(&comps, cfg).unwrap());
    let mut buoy = Buoy::new(m.body.clone(), m.radiation.clone(), exc).unwrap();
    let mut y = vec![0.0; buoy.dim()];
    t.iter()
        .zip(q)
        .map(|(&ti, &qi)| {
            y[0] = qi;
            buoy.loads_heave(ti, &y, 0.0, None);
            let p = buoy.parts();
            p.excitation[0] + p.hydrostatic[0]
        })
        .collect()
}

/// RMS of a − b over the window (from `i0`), as a share of a's range there.
pub(crate) fn rms_share(a: &[f64], b: &[f64], i0: usize) -> f64 {
    let (lo, hi) = a[i0..]
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
            (l.min(x), h.max(x))
        });
    let n = (a.len() - i0) as f64;
    let ss: f64 = a[i0..]
        .iter()
        .zip(&b[i0..])
        .map(|(x, y)| (x - y).powi(2))
        .sum();
    (ss / n).sqrt() / (hi - lo)
}

#[test]
fn fast_and_panel_evaluations_agree_on_the_builtin_hull_in_the_design_wave_and_in_6_m_with_phase_control()
 {
    // The two evaluate one physics two ways: the fast one exactly on the profile but with the
    // surface across the hull at its value on the axis (the hull, 8 m wide, against a 100 m
    // wave); the panel one with the local surface but on an inscribed polygon, short of the
    // hull's volume and waterplane by O((2π/n)²). The difference falls with the mesh to what
    // the axis approximation leaves (measured, 48 → 96 sectors: in the design wave the force
    // difference 0.092 → 0.031 % of the range and the power +0.205 → +0.054 %, second order;
    // in 6 m 0.367 → 0.334 %, near that floor). 48 sectors (1440 panels) is the coarsest mesh the
    // 1 % check against the BEM data accepts; it is held to the 1 % of the force range
    // and 0.5 % of mean power, and the finer mesh must be closer.
    let fast = Model::load(&device(HullConfig::default())).unwrap();
    let t0 = Instant::now();
    let panel = Model::load(&device(revolved(48))).unwrap();
    let load = t0.elapsed().as_secs_f64();
    let fine = Model::load(&device(revolved(96))).unwrap();
    for h in [2.26, 6.0] {
        let sea = SeaState::Regular {
            height: h,
            period: 8.0,
        };
        let (rf, _) = run(&fast, &sea);
        let (rp, wall) = run(&panel, &sea);
        let s = rf.series.as_ref().unwrap();
        let (t, q) = (s.column("t").unwrap(), s.column("q_heave").unwrap());
        let i0 = t.iter().position(|&x| x >= 60.0).unwrap();
        let f_fast = hydro_force(&fast, &sea, &config(), t, q);
        let d48 = rms_share(&f_fast, &hydro_force(&panel, &sea, &config(), t, q), i0);
        let d96 = rms_share(&f_fast, &hydro_force(&fine, &sea, &config(), t, q), i0);
        let (pf, pp) = (rf.summary.mean_power_mech_w, rp.summary.mean_power_mech_w);
        let dp = pp / pf - 1.0;
        let steps = rp.outcome.stats.accepted;
        println!(
            "H {h} m T 8 s, phase control: mean power fast {:.2} kW, panel (48 sectors) {:.2} kW ({:+.3} %); \
             heave amplitude {:.3} / {:.3} m; force RMS difference {:.3} % (48 sectors), {:.3} % (96) of the range; \
             energy residual fast {:.1e}, panel {:.1e}; panel run {wall:.1} s for {steps} steps \
             ({:.1} ms/step, fast {:.3} ms/step), mesh build + diffraction {load:.2} s",
            pf / 1e3,
            pp / 1e3,
            100.0 * dp,
            rf.summary.heave_amplitude_m,
            rp.summary.heave_amplitude_m,
            100.0 * d48,
            100.0 * d96,
            rf.summary.energy_residual,
            rp.summary.energy_residual,
            1e3 * wall / steps as f64,
            1e3 * rf.summary.wall_time_s / rf.outcome.stats.accepted as f64,
        );
        assert_eq!(rp.summary.hydrostatics_evaluation, Some("panel"));
        assert_eq!(rf.summary.hydrostatics_evaluation, Some("fast"));
        assert!(d48 <= 0.01, "H {h}: force difference {d48}");
        assert!(
            d96 < d48,
            "H {h}: no convergence with the mesh: {d96} vs {d48}"
        );
        assert!(dp.abs() <= 0.005, "H {h}: mean power {pp} vs {pf} W");
        assert!(
            rp.summary.energy_residual < 1e-4,
            "{}",
            rp.summary.energy_residual
        );
    }
}

/// Writes `mesh`'s fan triangles as a binary STL file (f32 coordinates).
fn write_stl(mesh: &Mesh, path: &std::path::Path) {
    let mut tris = Vec::new();
    let zero = vec![0.0; mesh.vertices().len()];
    mesh.for_each_triangle(mesh.vertices(), &zero, |t, _| {
        let v = |p: [f64; 3]| stl_io::Vector::new([p[0] as f32, p[1] as f32, p[2] as f32]);
        tris.push(stl_io::Triangle {
            normal: stl_io::Vector::new([0.0, 0.0, 0.0]),
            vertices: [v(t[0]), v(t[1]), v(t[2])],
        });
    });
    let mut f = std::fs::File::create(path).unwrap();
    stl_io::write_stl(&mut f, tris.iter()).unwrap();
}

#[test]
fn a_hull_stl_written_here_runs_as_the_revolved_mesh_it_was_written_from() {
    let dir = std::env::temp_dir().join(format!("wecstudy-panel-stl-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let stl = dir.join("builtin48.stl");
    write_stl(&HullProfile::builtin().mesh(48).unwrap(), &stl);
    let from_file = HullConfig {
        mesh: Some(stl.display().to_string()),
        ..Default::default()
    };
    let sea = SeaState::Regular {
        height: 2.26,
        period: 8.0,
    };
    let cfg = SimulationConfig {
        duration_s: 60.0,
        transient_s: 20.0,
        ..SimulationConfig::default()
    };
    let mut p = Vec::new();
    for hull in [revolved(48), from_file] {
        let m = Model::load(&device(hull)).unwrap();
        let r = m.simulate(&sea, &latch(), &cfg).unwrap();
        assert_eq!(r.summary.hydrostatics_evaluation, Some("panel"));
        p.push((r.summary.mean_power_mech_w, r.summary.heave_amplitude_m));
    }
    println!("revolved mesh {:?}, its STL {:?}", p[0], p[1]);
    // The file holds the same triangles in f32: 1e-7 of the coordinates.
    assert!((p[1].0 / p[0].0 - 1.0).abs() < 1e-5, "{p:?}");
    assert!((p[1].1 / p[0].1 - 1.0).abs() < 1e-5, "{p:?}");

    // A hull 5 % wider is not the body of the data: refused naming both numbers and the file.
    let wide = dir.join("wide.stl");
    let pts: Vec<(f64, f64)> = [(0.0, -6.0), (4.2, -6.0), (4.2, 3.0), (0.0, 3.0)].to_vec();
    write_stl(&Mesh::revolve(&pts, 64).unwrap(), &wide);
    let e = Model::load(&device(HullConfig {
        mesh: Some(wide.display().to_string()),
        ..Default::default()
    }))
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("wide.stl") && e.contains("C33") && e.contains("builtin") && e.contains("e5"),
        "{e}"
    );
    // The fast evaluation of a mesh is refused by name.
    let e = Model::load(&device(HullConfig {
        mesh: Some(stl.display().to_string()),
        evaluation: Some(Evaluation::Fast),
        ..Default::default()
    }))
    .unwrap_err()
    .to_string();
    assert!(e.contains("device.hull.evaluation"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

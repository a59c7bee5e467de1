//! The buoy's loads against its equations of motion, and the direct (unrolled) path against
//! the trait path.

use super::*;
use crate::hydro::HydroData;
use crate::radiation::{FitOptions, PairSelection, fit};
use crate::simulation::config::DeviceConfig;
use crate::simulation::prepare_hydro;
use crate::waves::{Ramp, WaveComponents};

/// One of the crate's types behind its trait, so that a [`Buoy`] reaches it through the
/// vtable as it would a third-party implementation.
struct ViaTrait<T>(T);

impl RadiationForce for ViaTrait<RadiationModel> {
    fn n_states(&self) -> usize {
        self.0.n_states()
    }
    fn derivatives(&self, z: &[f64], qdot: &[f64], dz: &mut [f64]) {
        self.0.derivatives(z, qdot, dz)
    }
    fn force(&self, z: &[f64], qdot: &[f64], f: &mut [f64]) {
        self.0.force(z, qdot, f)
    }
}

impl Excitation for ViaTrait<WaveExcitation> {
    fn eval(&self, t: f64, force: &mut [f64]) -> f64 {
        self.0.eval(t, force)
    }
    fn elevation(&self, t: f64) -> f64 {
        self.0.elevation(t)
    }
    fn elevation_rate(&self, t: f64) -> f64 {
        self.0.elevation_rate(t)
    }
}

/// The built-in buoy in `dofs` (with its couplings), once with the radiation model and
/// the excitation called directly and once through their traits.
fn buoys(dofs: &[&str]) -> (Buoy, Buoy) {
    let dev = DeviceConfig {
        dofs: dofs.iter().map(|d| d.to_string()).collect(),
        ..Default::default()
    };
    let hydro = prepare_hydro(&dev, &HydroData::builtin().unwrap()).unwrap();
    let body = dev.body(&hydro).unwrap();
    let opts = FitOptions {
        pairs: PairSelection::Couplings { threshold: 0.01 },
        ..FitOptions::default()
    };
    let model = RadiationModel::from_fit(&fit(&hydro, &opts).unwrap());
    let comps = WaveComponents {
        omega: vec![0.5, 0.8, 1.3],
        amplitude: vec![0.4, 1.0, 0.2],
        phase: vec![0.3, 1.1, 2.0],
    };
    let exc = WaveExcitation::new(&comps, &hydro, 100.0, Ramp { duration: 10.0 }).unwrap();
    let direct = Buoy::new(body.clone(), Arc::new(model.clone()), Arc::new(exc.clone())).unwrap();
    let traits = Buoy::new(body, Arc::new(ViaTrait(model)), Arc::new(ViaTrait(exc))).unwrap();
    assert!(matches!(direct.radiation, Memory::Modal(_)) && direct.grid.is_some());
    assert!(matches!(traits.radiation, Memory::StateSpace(_)) && traits.grid.is_none());
    (direct, traits)
}

/// What a PTO with its own coupled mechanics reads ([`Buoy::loads_heave`]: the forces,
/// their sum, the radiation states' derivatives, the powers, and (M + A∞)⁻¹) is what
/// [`Buoy::rhs_heave`] integrates: the free buoy's accelerations are (M + A∞)⁻¹ times that
/// total, and the derivatives and rates are the same to the bit.
#[test]
fn test_consistency_of_the_loads_with_the_equations_of_motion() {
    for dofs in [&["heave"][..], &["surge", "heave", "pitch"]] {
        let (mut buoy, _) = buoys(dofs);
        let (d, n) = (buoy.dim(), buoy.n_dofs());
        let y: Vec<f64> = (0..d).map(|k| 0.2 * (k as f64 * 1.3).cos()).collect();
        let (t, f) = (17.3, 2.5e4);
        let mut dy = vec![f64::NAN; d];
        let rates = buoy.rhs_heave(t, &y, &mut dy, f, false);
        let mut dz = vec![f64::NAN; d - 2 * n];
        let loads = buoy.loads_heave(t, &y, f, Some(&mut dz));
        assert_eq!(rates, loads, "{dofs:?}");
        assert_eq!(&dy[2 * n..], &dz[..], "{dofs:?}");
        let p = buoy.parts();
        let inv = buoy.inertia_inverse();
        for i in 0..n {
            let sum =
                p.excitation[i] + p.hydrostatic[i] + p.radiation[i] + p.drag[i] + p.external[i];
            assert_eq!(buoy.total()[i], sum);
            let acc: f64 = (0..n).map(|j| inv[i * n + j] * buoy.total()[j]).sum();
            assert!(
                (dy[n + i] - acc).abs() <= 1e-15 * acc.abs().max(1e-12),
                "{dofs:?} {i}"
            );
        }
    }
}

/// The direct calls (and, heave-only, the loops unrolled for one DOF) are an
/// optimisation only: free or held, with the forces per DOF or on heave alone, they give
/// the trait path's derivatives, rates and forces to the last bit.
#[test]
fn test_consistency_of_the_direct_and_the_trait_paths() {
    for dofs in [&["heave"][..], &["surge", "heave", "pitch"]] {
        let (mut a, mut b) = buoys(dofs);
        let (d, n, h) = (a.dim(), a.n_dofs(), a.heave());
        for (i, t) in [0.0, 3.7, 12.5, 61.2, 99.9].into_iter().enumerate() {
            let y: Vec<f64> = (0..d)
                .map(|k| 0.3 * ((i * d + k) as f64 * 0.77).sin())
                .collect();
            let ext: Vec<f64> = (0..n).map(|k| 1e4 * (k as f64 + 1.3 * t).cos()).collect();
            let mut on_heave = vec![0.0; n];
            on_heave[h] = ext[h];
            for held in [false, true] {
                let (mut da, mut db) = (vec![f64::NAN; d], vec![f64::NAN; d]);
                let ra = a.rhs(t, &y, &mut da, &ext, held);
                let rb = b.rhs(t, &y, &mut db, &ext, held);
                assert_eq!((ra, &da), (rb, &db), "{dofs:?} t = {t} held = {held}");
                let (pa, pb) = (a.parts(), b.parts());
                assert_eq!(
                    [&pa.excitation, &pa.hydrostatic, &pa.radiation, &pa.drag],
                    [&pb.excitation, &pb.hydrostatic, &pb.radiation, &pb.drag]
                );
                let rc = a.rhs_heave(t, &y, &mut da, ext[h], held);
                let rd = b.rhs(t, &y, &mut db, &on_heave, held);
                assert_eq!(
                    (rc, &da),
                    (rd, &db),
                    "{dofs:?} t = {t} held = {held}, heave"
                );
            }
            let (mut za, mut zb) = (vec![f64::NAN; d], vec![f64::NAN; d]);
            let la = a.loads_heave(t, &y, ext[h], Some(&mut za[2 * n..]));
            let lb = b.loads_heave(t, &y, ext[h], Some(&mut zb[2 * n..]));
            let (za, zb) = (&za[2 * n..], &zb[2 * n..]);
            assert_eq!((la, za, a.total()), (lb, zb, b.total()), "{dofs:?} t = {t}");
            assert_eq!(a.elevation(t), b.elevation(t));
            assert_eq!(a.elevation_rate(t), b.elevation_rate(t));
        }
    }
}

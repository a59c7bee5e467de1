//! AQWA-LINE `.LIS` listings (issue 25): the shared cylinder run's listing read equal to its
//! `.AH1` to the listing's rounding, and a truncated listing refused naming the file.

use wecstudy::hydro::{HydroData, LoadOptions};

use crate::common::{shared_data, temp_dir};

/// |x − y| within the rounding of two values printed to `digits` significant digits.
fn rounded_eq(x: f64, y: f64, digits: i32) -> bool {
    let half_unit = 0.5 * 10f64.powi(1 - digits);
    (x - y).abs() <= half_unit * x.abs().max(y.abs()) * 1.0001 + 1e-300
}

#[test]
fn the_cylinder_listing_reads_as_its_ah1_to_the_listings_rounding() {
    let Some(shared) = shared_data() else { return };
    let dir = shared.join("aqwa/cylinder");
    let opts = LoadOptions::default();
    let lis = HydroData::load(dir.join("cylinder.LIS").to_str().unwrap(), &opts).unwrap();
    let ah1 = HydroData::load(dir.join("cylinder.AH1").to_str().unwrap(), &opts).unwrap();
    assert_eq!((lis.rho, lis.g, lis.depth), (ah1.rho, ah1.g, ah1.depth));
    assert_eq!(lis.heading_deg, ah1.heading_deg);
    assert_eq!(lis.omega.len(), ah1.omega.len());
    for (a, b) in lis.omega.iter().zip(&ah1.omega) {
        // The listing's ω: 3 decimals of the period or 4 of the frequency, the better.
        assert!((a - b).abs() < 1e-4 * b, "ω {a} against {b}");
    }
    let each = |m: &nalgebra::DMatrix<f64>, n: &nalgebra::DMatrix<f64>, digits: i32, what: &str| {
        for (x, y) in m.iter().zip(n.iter()) {
            assert!(rounded_eq(*x, *y, digits), "{what}: {x} against {y}");
        }
    };
    // A, B and C as the .AH1 prints them, to 5 digits; the volume to 5, the inertia to 4.
    for k in 0..lis.omega.len() {
        each(&lis.added_mass[k], &ah1.added_mass[k], 5, "A");
        each(&lis.damping[k], &ah1.damping[k], 5, "B");
    }
    each(&lis.hydrostatic, &ah1.hydrostatic, 5, "C");
    each(
        lis.mass_matrix.as_ref().unwrap(),
        ah1.mass_matrix.as_ref().unwrap(),
        4,
        "mass",
    );
    assert!(rounded_eq(
        lis.displaced_volume.unwrap(),
        ah1.displaced_volume.unwrap(),
        5
    ));
    // The excitation: 3 digits of |F| in the listing, phases to 0.01° in both.
    for (k, (f, g)) in lis.excitation.iter().zip(&ah1.excitation).enumerate() {
        for d in 0..6 {
            let (a, b) = (f[d], g[d]);
            assert!(
                rounded_eq(a.norm(), b.norm(), 3),
                "|F{d}| at ω {}: {} against {}",
                ah1.omega[k],
                a.norm(),
                b.norm()
            );
            let dphi = (a.arg() - b.arg()).to_degrees();
            let dphi = (dphi + 180.0).rem_euclid(360.0) - 180.0;
            assert!(
                dphi.abs() <= 0.0101,
                "arg F{d} at ω {}: {}° against {}°",
                ah1.omega[k],
                a.arg().to_degrees(),
                b.arg().to_degrees()
            );
        }
    }
    // A listing holds no A(∞): estimated, and said so.
    assert!(lis.added_mass_inf_estimated);
}

#[test]
fn a_truncated_listing_is_refused_naming_the_file() {
    let Some(shared) = shared_data() else { return };
    let text = std::fs::read_to_string(shared.join("aqwa/cylinder/cylinder.LIS")).unwrap();
    // Cut before the excitation tables: the added mass and damping are there, F̂ is not.
    let cut = text
        .find("FROUDE KRYLOV + DIFFRACTION FORCES-VARIATION WITH WAVE PERIOD")
        .unwrap();
    let dir = temp_dir("aqwa-lis-cut");
    let p = dir.join("cut.LIS");
    std::fs::write(&p, &text[..cut]).unwrap();
    let e = HydroData::load(p.to_str().unwrap(), &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("cut.LIS") && e.contains("FROUDE KRYLOV + DIFFRACTION"),
        "{e}"
    );
}

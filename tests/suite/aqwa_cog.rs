//! An AQWA body whose COG is off the global z axis (WEC-Sim's RM3 spar sits at
//! (−0.001, 0.001) m): read, placed at its COG, where AQWA refers its phases (issue 25).

use std::path::Path;

use wecstudy::hydro::{HydroData, LoadOptions};

use crate::common::{shared_data, temp_dir};

/// The shared AQWA sphere with its COG row moved to (x, y) = (`x`, `y`) m, the depth kept.
fn sphere_at(shared: &Path, x: f64, y: f64, tag: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(shared.join("aqwa/sphere/sphere.AH1")).unwrap();
    let row = "  1               0.000       0.000      -2.000";
    assert!(text.contains(row), "the sphere's COG row");
    let moved = text.replacen(row, &format!("  1  {x:>18.3}  {y:>10.3}      -2.000"), 1);
    let dir = temp_dir(tag);
    let p = dir.join("moved.AH1");
    std::fs::write(&p, moved).unwrap();
    p
}

#[test]
fn a_body_whose_cog_is_off_the_axis_reads_as_the_same_body_placed_at_its_cog() {
    let Some(shared) = shared_data() else { return };
    let at_origin = HydroData::load(
        shared.join("aqwa/sphere/sphere.AH1").to_str().unwrap(),
        &LoadOptions::default(),
    )
    .unwrap();
    for (x, y) in [(-0.001, 0.001), (30.0, -40.0)] {
        let p = sphere_at(&shared, x, y, &format!("aqwa-cog-{x}"));
        let h = HydroData::load(p.to_str().unwrap(), &LoadOptions::default()).unwrap();
        // Every value the body's own: phases too (AQWA's are relative to the wave at the
        // COG, and the run's wave is the wave there).
        assert_eq!(h.omega, at_origin.omega);
        assert_eq!(h.added_mass, at_origin.added_mass);
        assert_eq!(h.damping, at_origin.damping);
        assert_eq!(h.excitation, at_origin.excitation);
        assert_eq!(h.hydrostatic, at_origin.hydrostatic);
        assert_eq!(h.mass_matrix, at_origin.mass_matrix);
        // And the reading says what it assumed, with the COG's position.
        let note = h
            .checks
            .iter()
            .find(|c| c.name == "COG off the global axis")
            .unwrap_or_else(|| panic!("no COG note in {:?}", h.checks));
        assert!(
            note.passed
                && note.detail.contains(&format!("({x}, {y}) m"))
                && note.detail.contains("placed at its COG"),
            "{}",
            note.detail
        );
    }
    // A COG on the axis says nothing.
    assert!(
        at_origin
            .checks
            .iter()
            .all(|c| c.name != "COG off the global axis")
    );
}

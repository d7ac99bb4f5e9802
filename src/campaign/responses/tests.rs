//! Each response on a small run folder written by hand (the files' layouts of docs/outputs.md).

use super::*;
use std::fs;

fn folder(files: &[(&str, &str)]) -> tempfile::TempDir {
    let d = tempfile::tempdir().unwrap();
    for (name, text) in files {
        fs::write(d.path().join(name), text).unwrap();
    }
    d
}

fn get(spec: &str, run: &Path) -> Result<f64, ResponseError> {
    Response::parse(spec).unwrap().extract(run)
}

const SHEAR: &str = "cycle,time,shear_displacement,shear_stress,normal_stress
100,0.1,0,900000,150000
200,0.2,0.001,100000,156000
300,0.3,0.002,250000,160000
400,0.3,0.004,200000,158000
";

const HISTORY: &str = "cycle,time,kinetic_energy,contacts,blocks,max_overlap,unbalanced_force_ratio
100,0.1,5.5,10,32,0.001,0.5
200,0.2,0.25,12,31,0.001,0.1
";

const MASTERS: &str =
    "cycle,time,master,x,y,z,vx,vy,vz,wx,wy,wz,fx,fy,fz,mx,my,mz,fx_mean,fy_mean,fz_mean
100,0.1,0,0,0,1.0,0,0,0,0,0,0,0,0,0,0,0,0,3,4,0
100,0.1,2,0,0,0.5,0,0,0,0,0,0,0,0,0,0,0,0,-10,1,0
200,0.2,0,0,0,0.9,0,0,0,0,0,0,0,0,0,0,0,0,-6,0,0
200,0.2,2,0,0,0.4,0,0,0,0,0,0,0,0,0,0,0,0,2,-2,0
300,0.3,0,0,0,0.7,0,0,0,0,0,0,0,0,0,0,0,0,1,-1,0
";

#[test]
fn peak_shear_stress_and_its_displacement_skip_the_plate_impact() {
    let d = folder(&[("shear.csv", SHEAR)]);
    // The 900 kPa row is before shearing (displacement 0): not the peak.
    assert_eq!(get("peak_shear_stress", d.path()), Ok(250000.0));
    assert_eq!(get("peak_shear_displacement", d.path()), Ok(0.002));
}

/// This build's shear.csv (units in the names, a phase column) of a curve that keeps rising:
/// no peak within the travel.
const SHEAR_RISING: &str =
    "cycle,time_s,phase,shear_displacement_m,shear_stress_pa,normal_stress_pa
100,0.1,consolidating,0,900000,150000
200,0.2,shearing,0.001,100000,156000
300,0.3,shearing,0.002,250000,160000
400,0.3,shearing,0.004,252000,158000
";

/// Issue 18 point 14: a peak is a maximum followed by a drop. On a rising curve
/// `peak_shear_stress` is still the largest shear stress (so discrepancy fits keep a number),
/// and `peak_found` says it is not a peak; the renamed columns and the old ones read alike.
#[test]
fn peak_found_tells_a_peak_from_a_maximum_at_the_end_of_the_travel() {
    let d = folder(&[("shear.csv", SHEAR_RISING)]);
    assert_eq!(get("peak_shear_stress", d.path()), Ok(252000.0));
    assert_eq!(get("peak_shear_displacement", d.path()), Ok(0.004));
    assert_eq!(get("peak_found", d.path()), Ok(0.0));
    assert_eq!(get("normal_stress_mean", d.path()), Ok(158000.0));
    assert_eq!(get("shear_stress_at(mm=3)", d.path()), Ok(251000.0));
    // The older file (no units, no phase): 250 kPa at 2 mm, then a drop of 20%: a peak.
    let old = folder(&[("shear.csv", SHEAR)]);
    assert_eq!(get("peak_found", old.path()), Ok(1.0));
}

#[test]
fn shear_stress_at_interpolates_in_mm() {
    let d = folder(&[("shear.csv", SHEAR)]);
    assert_eq!(get("shear_stress_at(mm=3)", d.path()), Ok(225000.0));
    assert_eq!(get("shear_stress_at(2)", d.path()), Ok(250000.0));
    let e = get("shear_stress_at(5)", d.path()).unwrap_err().0;
    assert!(
        e.contains("never reaches 5 mm") && e.contains("largest 4 mm"),
        "{e}"
    );
}

#[test]
fn normal_stress_mean_is_over_shearing_rows() {
    let d = folder(&[("shear.csv", SHEAR)]);
    assert_eq!(get("normal_stress_mean", d.path()), Ok(158000.0));
    // A run without a shear box has no shear.csv: the error names the file.
    let e = folder(&[]);
    let m = get("normal_stress_mean", e.path()).unwrap_err().0;
    assert!(m.contains("shear.csv") && m.contains("cannot read"), "{m}");
}

#[test]
fn settlement_at_a_cycle_and_after_a_load_count() {
    let d = folder(&[("masters.csv", MASTERS)]);
    let s = get("settlement(master=0, cycle=300)", d.path()).unwrap();
    assert!((s - 0.3).abs() < 1e-12, "{s}");
    // Between prints: linear in the cycle.
    let s = get("settlement(master=0, cycle=250)", d.path()).unwrap();
    assert!((s - 0.2).abs() < 1e-12, "{s}");
    let s = get("settlement(master=0, cycle=300, from_cycle=200)", d.path()).unwrap();
    assert!((s - 0.2).abs() < 1e-12, "{s}");
    // 2 loads at 20 Hz = 0.1 s after the master's first row (t = 0.1): t = 0.2.
    let s = get("settlement(master=2, loads=2, hz=20)", d.path()).unwrap();
    assert!((s - 0.1).abs() < 1e-12, "{s}");
    // From a simulated time (a RUNT deck's stage start): z(0.15) = 0.95 for master 0, and
    // 2 loads at 20 Hz later, t = 0.25, z = 0.8.
    let s = get(
        "settlement(master=0, loads=2, hz=20, from_time=0.15)",
        d.path(),
    )
    .unwrap();
    assert!((s - 0.15).abs() < 1e-12, "{s}");
    let e = get("settlement(master=2, cycle=300)", d.path())
        .unwrap_err()
        .0;
    assert!(e.contains("cycle = 300 is outside"), "{e}");
    let e = get("settlement(master=7, cycle=100)", d.path())
        .unwrap_err()
        .0;
    assert!(e.contains("no row of master 7"), "{e}");
}

#[test]
fn lateral_resistance_is_the_peak_horizontal_reaction() {
    let d = folder(&[("masters.csv", MASTERS)]);
    assert_eq!(get("lateral_resistance(master=0)", d.path()), Ok(6.0));
    assert_eq!(
        get("lateral_resistance(master=2, axis=y)", d.path()),
        Ok(2.0)
    );
    assert_eq!(get("lateral_resistance(2, x)", d.path()), Ok(10.0));
    // Signed: the reaction against a push along the direction, −F·d (master 2: fx −10, 2;
    // fy 1, −2). A force along the push is not resistance.
    assert_eq!(get("lateral_resistance(2, axis=+x)", d.path()), Ok(10.0));
    assert_eq!(get("lateral_resistance(2, axis=-x)", d.path()), Ok(2.0));
    assert_eq!(get("lateral_resistance(2, axis=+y)", d.path()), Ok(2.0));
    assert_eq!(get("lateral_resistance(2, axis=-y)", d.path()), Ok(1.0));
    // Master 0 (fy 4, 0, −1) pushed along +y from cycle 200: only the −1 row resists.
    assert_eq!(
        get("lateral_resistance(0, axis=+y, from_cycle=200)", d.path()),
        Ok(1.0)
    );
}

#[test]
fn final_kinetic_energy_and_blocks_are_the_last_history_row() {
    let d = folder(&[("history.csv", HISTORY)]);
    assert_eq!(get("kinetic_energy_final", d.path()), Ok(0.25));
    assert_eq!(get("blocks", d.path()), Ok(31.0));
}

#[test]
fn broken_mass_is_zero_without_breakage_and_the_last_row_with_it() {
    // A run without BRKG has no breakage columns: nothing could break.
    let d = folder(&[("history.csv", HISTORY)]);
    assert_eq!(get("broken_mass", d.path()), Ok(0.0));
    let d = folder(&[("history.csv", "cycle,time,blocks\n")]);
    assert!(
        get("broken_mass", d.path())
            .unwrap_err()
            .0
            .contains("no rows")
    );
    let with = HISTORY
        .replace(
            "unbalanced_force_ratio\n",
            "unbalanced_force_ratio,broken_mass\n",
        )
        .replace("0.001,0.1\n", "0.001,0.1,1.5\n")
        .replace("0.001,0.5\n", "0.001,0.5,0\n");
    let d = folder(&[("history.csv", &with)]);
    assert_eq!(get("broken_mass", d.path()), Ok(1.5));
}

#[test]
fn air_voids_of_a_box_from_the_vtk_blocks() {
    // Two 0.1 m cubes: block 0 (a master's piece, centroid z = 0.05) and block 1 (free, z = 0.149).
    let snap = crate::io::snapshot::fixture::two_cubes();
    let d = folder(&[]);
    let vtk = d.path().join("vtk");
    fs::create_dir_all(&vtk).unwrap();
    let mut f = fs::File::create(vtk.join("blocks_000000010.vtu")).unwrap();
    crate::io::vtk::write_blocks(&mut f, &snap).unwrap();
    fs::write(
        vtk.join("blocks.pvd"),
        "<VTKFile>\n<Collection>\n<DataSet timestep=\"0\" file=\"blocks_000000010.vtu\"/>\n</Collection>\n</VTKFile>\n",
    )
    .unwrap();
    let v = get(
        "air_voids(x0=0.4, y0=0.4, z0=0.1, x1=0.6, y1=0.6, z1=0.2)",
        d.path(),
    )
    .unwrap();
    // The free cube spans z 0.099 to 0.199: 0.1 × 0.1 × 0.099 of it lies in the box (exact
    // clipping; counting by centroid gave 0.75).
    assert!((v - (1.0 - 0.1 * 0.1 * 0.099 / 0.004)).abs() < 1e-12, "{v}");
    // A box that holds part of the cube but not its centroid (x 0.52 to 0.6): 0.03 of its
    // 0.1 in x.
    let v = get("air_voids(0.52, 0.4, 0.1, 0.6, 0.6, 0.2)", d.path()).unwrap();
    assert!(
        (v - (1.0 - 0.03 * 0.1 * 0.099 / 0.0016)).abs() < 1e-12,
        "{v}"
    );
    // The master's piece does not count as aggregate.
    let v = get("air_voids(0.4, 0.4, 0, 0.6, 0.6, 0.2)", d.path()).unwrap();
    assert!((v - 0.875).abs() < 1e-12, "{v}");
    let v = get("air_voids(0.4, 0.4, 0, 0.6, 0.6, 0.2, cycle=10)", d.path()).unwrap();
    assert!((v - 0.875).abs() < 1e-12, "{v}");
    let e = get("air_voids(0.4, 0.4, 0, 0.6, 0.6, 0.2, cycle=11)", d.path())
        .unwrap_err()
        .0;
    assert!(e.contains("no blocks file at cycle 11"), "{e}");
    // A cylinder about the cube's axis: r = 0.2 holds the whole cube (z 0.1 to 0.2 of it);
    // r = 0.05 is the cube's inscribed circle, which the cube fills but for z 0.199 to 0.2.
    let v = get(
        "air_voids_cylinder(x=0.5, y=0.5, r=0.2, z0=0.1, z1=0.2)",
        d.path(),
    )
    .unwrap();
    let want = 1.0 - 0.1 * 0.1 * 0.099 / (std::f64::consts::PI * 0.04 * 0.1);
    assert!((v - want).abs() < 1e-12, "{v} against {want}");
    let v = get(
        "air_voids_cylinder(0.5, 0.5, 0.05, 0.1, 0.2, cycle=10)",
        d.path(),
    )
    .unwrap();
    assert!((v - 0.01).abs() < 1e-5, "{v}");
}

#[test]
fn polyhedron_volume_and_centroid() {
    let c = [
        [0., 0., 0.],
        [2., 0., 0.],
        [2., 1., 0.],
        [0., 1., 0.],
        [0., 0., 3.],
        [2., 0., 3.],
        [2., 1., 3.],
        [0., 1., 3.],
    ];
    let f = vec![
        vec![0, 3, 2, 1],
        vec![4, 5, 6, 7],
        vec![0, 1, 5, 4],
        vec![1, 2, 6, 5],
        vec![2, 3, 7, 6],
        vec![3, 0, 4, 7],
    ];
    let (v, g) = volume_centroid(&c, &f);
    assert!((v - 6.0).abs() < 1e-12 && (g[0] - 1.0).abs() < 1e-12 && (g[2] - 1.5).abs() < 1e-12);
}

#[test]
fn bad_specs_say_what_was_expected() {
    let cases = [
        ("peak_stress", "unknown response `peak_stress`"),
        ("shear_stress_at", "expected a value for `mm`"),
        ("shear_stress_at(mm=x)", "mm: expected a number, found `x`"),
        ("shear_stress_at(5, 6)", "extra `6`"),
        (
            "settlement(master=1)",
            "either cycle=C or both loads=N and hz=F",
        ),
        ("settlement(master=1, cycle=-3)", "whole number"),
        (
            "settlement(master=1, loads=1, hz=5, from_cycle=3, from_time=0.2)",
            "from_cycle or from_time, found both",
        ),
        (
            "settlement(master=1, cycle=3, from_time=0.2)",
            "from_time goes with loads=N and hz=F",
        ),
        (
            "settlement(master=1, loads=1, hz=5, from_time=-1)",
            "from_time ≥ 0",
        ),
        ("air_voids(1,1,1,0,2,2)", "x0 < x1"),
        (
            "air_voids_cylinder(0.5, 0.5, 0, 0, 1)",
            "r: expected a radius > 0",
        ),
        (
            "air_voids_cylinder(0.5, 0.5, 0.1, 1, 1)",
            "expected z0 < z1",
        ),
        (
            "air_voids_cylinder(0.5, 0.5, 0.1, 0)",
            "expected a value for `z1`",
        ),
        (
            "air_voids_cylinder(0.5, 0.5, x, 0, 1)",
            "r: expected a number",
        ),
        ("lateral_resistance(master=1, axis=z)", "expected x, y, +x"),
        ("blocks(x=1)", "unknown key `x`"),
        ("blocks(", "expected `)`"),
    ];
    for (spec, want) in cases {
        let e = Response::parse(spec).unwrap_err();
        assert!(e.contains(want), "{spec}: {e}");
    }
}

/// This build's full shear.csv: the ring's uplift, the totals and the largest contact's share
/// (docs/shearbox.md), with the peak at 2 mm followed by a 20% drop.
const SHEAR_FULL: &str = "cycle,time_s,phase,shear_displacement_m,shear_stress_pa,normal_stress_pa,\
ring_uplift_pa,normal_stress_total_pa,largest_contact_share,shear_stress_total_pa,vertical_displacement_m
100,0.1,consolidating,0,900000,150000,0,150000,,900000,0
200,0.2,shearing,0.001,100000,156000,20000,176000,0.5,100000,0.001
300,0.3,shearing,0.002,250000,160000,40000,200000,0.25,250000,0.002
400,0.3,shearing,0.004,200000,158000,30000,188000,,200000,0.003
";

/// Issue 15: what the campaign layer reads to tell the sample's strength from the apparatus's,
/// at the peak row and over the shearing rows; a share the file does not give is an error, not
/// a zero.
#[test]
fn ring_uplift_total_stress_and_largest_share_at_the_peak() {
    let d = folder(&[("shear.csv", SHEAR_FULL)]);
    assert_eq!(get("peak_shear_stress", d.path()), Ok(250000.0));
    assert_eq!(get("ring_uplift_at_peak", d.path()), Ok(40000.0));
    assert_eq!(get("largest_contact_share_at_peak", d.path()), Ok(0.25));
    assert_eq!(get("normal_stress_total_mean", d.path()), Ok(188000.0));
    let rising = folder(&[("shear.csv", SHEAR_RISING)]);
    let m = get("largest_contact_share_at_peak", rising.path())
        .unwrap_err()
        .0;
    assert!(m.contains("shear.csv") && m.contains("no value"), "{m}");
}

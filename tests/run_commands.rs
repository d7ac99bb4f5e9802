//! Each command's effect on a small system, run through the interpreter (deck-format.md, issue 4
//! "Done when": a copied block is where CBLK put it, EHBK removes exactly the blocks with a
//! corner above the height, EBND removes the plane, AFRC's force shows in the block's
//! acceleration from the given cycle, ZVEL zeroes velocities, ...).

use bloks3d::commands::Dialect;
use bloks3d::commands::session::{Progress, RunSettings, Session};
use bloks3d::geom::Vec3;
use bloks3d::interp::{self, Finished, RunControl};
use std::path::PathBuf;

mod common;
use common::cubes;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// INIT with one material: γ = 26000 N/m³ (ρ = 2650.36 kg/m³), kn 2e7, ks 1e7, tan φ 0.6,
/// g = −9.81 z, no global damping, a 1 m cube domain of 20³ cells.
const INIT: &str = "INIT
1
9.79e7 0.25 26000.0
2.0e7 1.0e7 0.6
0.0 0.0 -9.81
0.03 0.045 0.03 0.0375
2
0.03 0.0
0.045 1.0
0.2 0.0 0.15 1
20 20 20 0.05
";

struct Ran {
    s: Session,
    _f: Finished,
    dir: tempfile::TempDir,
}

fn run_with(commands: &[String], seed: u64, track: Vec<usize>) -> Ran {
    run_lib(commands, seed, track, "libraries/cube.lib")
}

fn run_lib(commands: &[String], seed: u64, track: Vec<usize>, lib: &str) -> Ran {
    run_in(tempfile::tempdir().unwrap(), commands, seed, track, lib)
}

/// Runs the deck `commands` as `t.deck` in `dir` (files the deck names may be put there first).
fn run_in(
    dir: tempfile::TempDir,
    commands: &[String],
    seed: u64,
    track: Vec<usize>,
    lib: &str,
) -> Ran {
    let deck = dir.path().join("t.deck");
    let text = format!("{}\n{}", commands.len(), commands.join(""));
    std::fs::write(&deck, text).unwrap();
    let mut st = RunSettings::new(&deck, &dir.path().join("out"), &root().join(lib));
    st.seed = seed;
    st.track = track;
    st.vtk = false;
    let ctl = RunControl {
        dialect: Dialect::Auto,
        progress: Progress::Quiet,
        stop_after_cycles: None,
    };
    let (s, f) = interp::run_deck_session(st, &ctl).unwrap_or_else(|e| panic!("{e}"));
    Ran { s, _f: f, dir }
}

fn run(commands: &[String]) -> Ran {
    run_with(commands, 1, Vec::new())
}

fn c(s: &str) -> String {
    s.to_string()
}

/// CBLK (deck-format.md): copies appended after the last slot, shifted by (dx, dy, dz), same mass and
/// shape, zero velocity; `<base>_0` written.
#[test]
fn cblk_copy_is_where_cblk_put_it() {
    let r = run(&[
        c(INIT),
        cubes(0.02, &[(0.3, 0.3, 0.3), (0.5, 0.3, 0.3)]),
        c("RUNN\n5 5 5 1000000\n"),
        c("CBLK\n0 1 0.0 0.2 0.0\n"),
    ]);
    let w = r.s.world.as_ref().unwrap();
    assert_eq!(w.blocks().len(), 4);
    for k in 0..2 {
        let (a, b) = (&w.blocks()[k], &w.blocks()[k + 2]);
        assert_eq!(b.position, a.position + Vec3::new(0.0, 0.2, 0.0));
        assert_eq!(b.mass, a.mass);
        assert_eq!(b.velocity, Vec3::zeros());
        assert_ne!(a.velocity, Vec3::zeros());
        for (ca, cb) in a.world_corners.iter().zip(&b.world_corners) {
            assert!((cb - ca - Vec3::new(0.0, 0.2, 0.0)).norm() < 1e-15);
        }
    }
    assert!(r.dir.path().join("out/t_0").is_file());
}

/// EHBK 2005 form (deck-format.md): deletes exactly the individual blocks with any corner at z ≥ h.
#[test]
fn ehbk_removes_exactly_the_blocks_with_a_corner_above_the_height() {
    // Cubes of half-size 0.025: tops at 0.225, 0.325, 0.425.
    let r = run(&[
        c(INIT),
        cubes(0.025, &[(0.3, 0.3, 0.2), (0.4, 0.3, 0.3), (0.5, 0.3, 0.4)]),
        c("EHBK\n0.32\n"),
    ]);
    let w = r.s.world.as_ref().unwrap();
    let alive: Vec<bool> = w.blocks().iter().map(|b| b.alive).collect();
    assert_eq!(alive, vec![true, false, false]);
}

/// EHBK later form with a direction line (x) and EBKR (deck-format.md, liwei).
#[test]
fn ehbk_direction_and_ebkr_box() {
    let r = run(&[
        format!("// bloks3d-dialect: 2017\n{INIT}"),
        cubes(
            0.025,
            &[
                (0.3, 0.3, 0.3),
                (0.4, 0.3, 0.3),
                (0.5, 0.3, 0.3),
                (0.3, 0.6, 0.3),
            ],
        ),
        c("EHBK\n0\n0.45\n"),
        c("EBKR\n0.2 0.35 0.55 0.7 0.0 1.0\n"),
    ]);
    let w = r.s.world.as_ref().unwrap();
    let alive: Vec<bool> = w.blocks().iter().map(|b| b.alive).collect();
    // Block 2 reaches x = 0.525 ≥ 0.45; block 3 has corners inside the box.
    assert_eq!(alive, vec![true, true, false, false]);
}

/// EBND (deck-format.md): the plane is gone, and a cube overlapping it gets no contact.
#[test]
fn ebnd_removes_the_plane() {
    let body = |ebnd: bool| {
        let mut v = vec![
            c(INIT),
            c("ABND\n2\n0 0.5 0.5 0.1 0 0 1 0\n0 0.9 0.5 0.5 -1 0 0 0\n"),
            cubes(0.025, &[(0.5, 0.5, 0.124)]),
        ];
        if ebnd {
            v.push(c("EBND\n1\n0\n"));
        }
        v.push(c("RUNN\n5 5 5 1000000\n"));
        run(&v)
    };
    let kept = body(false);
    assert!(kept.s.world.as_ref().unwrap().contact_count() > 0);
    let r = body(true);
    let w = r.s.world.as_ref().unwrap();
    assert!(!w.planes()[0].alive);
    assert!(w.planes()[1].alive);
    assert_eq!(w.contact_count(), 0);
}

/// AFRC (deck-format.md, §4.3): the force is added at the given cycle of a RUNN and shows in the
/// velocity from then on: Δvx = DT·Fx/m per cycle (GLDGRT 0: AA1 = AA2 = 1), zero before.
#[test]
fn afrc_force_shows_in_the_acceleration_from_the_given_cycle() {
    let r = run_with(
        &[
            c(INIT),
            cubes(0.025, &[(0.5, 0.5, 0.6)]),
            c("AFRC\n0 3 FORCE 2.0 0.0 0.0\n"),
            c("RUNN\n3 1 100 1000000\n"),
            c("RUNN\n8 1 100 1000000\n"),
        ],
        1,
        vec![0],
    );
    let w = r.s.world.as_ref().unwrap();
    let (m, dt) = (w.blocks()[0].mass, w.dt());
    let text = std::fs::read_to_string(r.dir.path().join("out/blocks.csv")).unwrap();
    let vx: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(6).unwrap().parse().unwrap())
        .collect();
    assert_eq!(vx.len(), 11);
    // RUNN 1 (c = 0..2) and c = 0..2 of RUNN 2: no x force yet.
    assert!(vx[..6].iter().all(|&v| v == 0.0), "{vx:?}");
    // From c = 3 of RUNN 2 (cumulative cycle 7) on: one DT·F/m per cycle.
    for (k, &v) in vx[6..].iter().enumerate() {
        let want = (k + 1) as f64 * dt * 2.0 / m;
        assert!(
            (v - want).abs() <= 1e-12 * want,
            "cycle {}: {v} vs {want}",
            k + 7
        );
    }
    assert_eq!(w.blocks()[0].const_force.x, 2.0);
}

/// ZVEL (deck-format.md): every velocity zero after a fall.
#[test]
fn zvel_zeroes_velocities() {
    let r = run(&[
        c(INIT),
        cubes(0.025, &[(0.5, 0.5, 0.6), (0.3, 0.5, 0.6)]),
        c("RUNN\n20 20 20 1000000\n"),
        c("ZVEL\n"),
    ]);
    let w = r.s.world.as_ref().unwrap();
    assert!(w.total_cycles() == 20);
    for b in w.blocks() {
        assert_eq!(b.velocity, Vec3::zeros());
        assert_eq!(b.angular_velocity, Vec3::zeros());
    }
}

/// Elimination (engine.md §4.2 step 7): a cube with nothing under it falls below the elimination
/// limit (half a cell inside the domain: z < 0.025 here, reached after 0.075 m of fall,
/// √(2·0.075/9.81) ≈ 0.12 s) and is eliminated; RUNN's run.log line says how many blocks went,
/// which one first, when and where. The cube at z = 0.9 is still inside after 0.2 s.
#[test]
fn runn_logs_blocks_eliminated_outside_the_domain() {
    let r = run(&[
        c(INIT),
        cubes(0.025, &[(0.5, 0.5, 0.1), (0.3, 0.5, 0.9)]),
        c("RUNN\n10000 10000 10000 1000000\n"),
    ]);
    let w = r.s.world.as_ref().unwrap();
    assert_eq!(w.eliminations().len(), 1);
    assert_eq!(w.eliminations()[0].block, 0);
    assert!(w.eliminations()[0].position.z < 0.025);
    let log = std::fs::read_to_string(r.dir.path().join("out/run.log")).unwrap();
    let line = log
        .lines()
        .find(|l| l.contains("RUNN: 10000 cycles"))
        .unwrap_or_else(|| panic!("{log}"));
    assert!(
        line.contains(
            "1 blocks eliminated outside the domain limits (the first, block 0, at cycle"
        ),
        "{line}"
    );
}

/// GENB LIBRARY (deck-format.md): sizes from the INIT gradation (a cube of size s has volume s³),
/// the same seed gives the same blocks, another seed others.
#[test]
fn genb_library_is_seeded_and_follows_the_gradation() {
    let deck = || {
        vec![
            c(INIT),
            c(
                "GENB\nLIBRARY\n6\n0\n0.2 0.2 0.5\n0.3 0.2 0.5\n0.4 0.2 0.5\n0.5 0.2 0.5\n0.6 0.2 0.5\n0.7 0.2 0.5\n",
            ),
        ]
    };
    let a = run_with(&deck(), 5, vec![]);
    let b = run_with(&deck(), 5, vec![]);
    let d = run_with(&deck(), 6, vec![]);
    let (wa, wb, wd) = (
        a.s.world.as_ref().unwrap(),
        b.s.world.as_ref().unwrap(),
        d.s.world.as_ref().unwrap(),
    );
    assert_eq!(wa.state_hash_hex(), wb.state_hash_hex());
    assert_ne!(wa.state_hash_hex(), wd.state_hash_hex());
    for bl in wa.blocks() {
        let s = bl.volume.cbrt();
        assert!((0.03 - 1e-12..=0.045 + 1e-12).contains(&s), "size {s}");
        assert_eq!(bl.prototype, Some(0));
    }
}

/// CHNG GRAVITY resets every constant force to m·g; CHNG CONTACTPROP on pair (0,0) scales DT by
/// √(kn_old/kn_new) (deck-format.md CHNG); AMAT adds a material with ρ = γ/|g| and its pair row.
#[test]
fn chng_and_amat_change_what_they_say() {
    let r = run(&[
        c(INIT),
        cubes(0.025, &[(0.5, 0.5, 0.6)]),
        c("AFRC\n0 0 FORCE 1.0 0.0 0.0\n"),
        c("RUNN\n2 2 2 1000000\n"),
        c("CHNG\nGRAVITY 0.0 0.0 -20.0\n"),
        c("CHNG\nCONTACTPROP 0 0 8.0e7 4.0e7 0.5\n"),
        c("AMAT\n1\n5e7 0.2 19600.0\n1e7 5e6 0.4\n1e7 5e6 0.3\n"),
        c("CHNG\nMATERIALTYPE BLOCK 0 0 1\n"),
    ]);
    let w = r.s.world.as_ref().unwrap();
    let b = &w.blocks()[0];
    assert_eq!(b.const_force, Vec3::new(0.0, 0.0, -20.0) * b.mass);
    let dt0 = 0.15 * 2.0 * (26000.0 / 9.81 * 0.03f64.powi(3) / 2.0e7).sqrt();
    assert!(
        (w.dt() - dt0 * 0.5).abs() < 1e-12 * dt0,
        "{} vs {}",
        w.dt(),
        dt0 * 0.5
    );
    assert_eq!(w.materials().len(), 2);
    assert_eq!(w.pairs().props.len(), 3);
    // ρ = γ/|g| with the gravity of that moment (CHNG GRAVITY made it 20 m/s²).
    assert_eq!(w.materials()[1].density, 19600.0 / 20.0);
    assert_eq!(w.pairs().props[2].tan_phi, 0.3);
    assert_eq!(b.material, 1);
}

/// MBND (deck-format.md, §4.2 step 5): new BCs move the plane by speed·DT per cycle; SKCT skips the
/// contacts of a material pair.
#[test]
fn mbnd_moves_the_plane_and_skct_skips_contacts() {
    let r = run(&[
        c(INIT),
        c("ABND\n1\n0 0.5 0.5 0.1 0 0 1 0\n"),
        c("MBND\n1\n0 1\n0 0 0 1 1.0 0.5\n"),
        c("RUNN\n10 10 10 1000000\n"),
    ]);
    let w = r.s.world.as_ref().unwrap();
    let want = 0.1 + 10.0 * 0.5 * w.dt();
    assert!(
        (w.planes()[0].point.z - want).abs() < 1e-15,
        "{}",
        w.planes()[0].point.z
    );

    let r = run(&[
        c(INIT),
        c("ABND\n1\n0 0.5 0.5 0.1 0 0 1 0\n"),
        cubes(0.025, &[(0.5, 0.5, 0.124)]),
        c("SKCT\n1\n0 0\n"),
        c("RUNN\n5 5 5 1000000\n"),
    ]);
    let w = r.s.world.as_ref().unwrap();
    assert!(w.is_skipped(0, 0));
    assert_eq!(w.contact_count(), 0);
}

/// RRST finds a restart written by an earlier stage in OUT, and WRST writes one.
#[test]
fn rrst_reads_what_an_earlier_stage_wrote() {
    let dir = tempfile::tempdir().unwrap();
    let deck = dir.path().join("two.deck");
    let text = format!(
        "3\n{INIT}{}RUNN\n4 2 2 2\n2\nRRST\nst_4\nRUNN\n3 3 3 1000000\n",
        cubes(0.025, &[(0.5, 0.5, 0.6)])
    );
    std::fs::write(&deck, text).unwrap();
    let st = RunSettings::new(
        &deck,
        &dir.path().join("out"),
        &root().join("libraries/cube.lib"),
    );
    let ctl = RunControl {
        dialect: Dialect::Auto,
        progress: Progress::Quiet,
        stop_after_cycles: None,
    };
    let (s, f) = interp::run_deck_session(st, &ctl).unwrap_or_else(|e| panic!("{e}"));
    assert!(dir.path().join("out/st_0").is_file());
    assert!(dir.path().join("out/st_2").is_file());
    assert_eq!(f.cycles, 7);
    let w = s.world.as_ref().unwrap();
    assert!(w.restarted());
    assert_eq!(w.total_cycles(), 7);
}

/// GENM LIBRARY (deck-format.md GENM): the loading plate of libraries/shearbox-poly12.lib becomes a
/// master with its slave; MBLK then moves its x DOF at 0.5 m/s with y and z locked, so after
/// n cycles it has moved n·0.5·DT in x and not at all in z (engine.md §4.4, docs/loading.md).
#[test]
fn genm_library_master_moves_by_its_mblk_bc() {
    let r = run_lib(
        &[
            c(INIT),
            c(
                "GENM\nLIBRARY\n1\n2 1 0 1.0 0 0 0\n0.5 0.5 0.5\n3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 1 0 2 0 0 1 0 0\n",
            ),
            c("MBLK\n1\n1 0 3 1 0 0 1 0 0 0.01 0.5 1 0 1 0 1 0 0 0 1 0 2 0 0 1 0 0\n"),
            c("RUNN\n10 5 10 1000000\n"),
        ],
        1,
        vec![],
        "libraries/shearbox-poly12.lib",
    );
    let w = r.s.world.as_ref().unwrap();
    assert_eq!(w.master_count(), 1);
    assert_eq!(w.blocks().len(), 1);
    assert_eq!(w.blocks()[0].master, Some(0));
    let d = w.master_displacement(0).unwrap();
    let want = 10.0 * 0.5 * w.dt();
    // Summed increments: equal to round-off (the centroid is recomputed from the slaves).
    assert!((d.x - want).abs() < 1e-9 * want, "{d:?} vs {want}");
    assert_eq!(d.z, 0.0);
    let m = std::fs::read_to_string(r.dir.path().join("out/masters.csv")).unwrap();
    assert_eq!(m.lines().count(), 3, "{m}");
    assert!(r.dir.path().join("out/t_0").is_file());
}

/// Cubes laid out as 2-D prisms: corners 0–3 the front face (y = −h), 4–7 the back (the cube
/// of [`cubes`] turned by 90° about x, so the faces stay counter-clockwise).
fn prisms(h: f64, at: &[(f64, f64, f64)]) -> String {
    let text = cubes(h, at);
    let mut out = String::new();
    for l in text.lines() {
        let v: Vec<f64> = l.split(' ').filter_map(|t| t.parse().ok()).collect();
        let corner = v.len() == 3 && l.contains('.') && v.iter().all(|x| x.abs() == h);
        if corner {
            out += &format!("{} {} {}\n", v[0], v[2], -v[1]);
        } else {
            out += l;
            out += "\n";
        }
    }
    out
}

/// CNFG PROBLEMDIMENSION 2D (engine.md §4.8): generated blocks get y = 1 and corners at y = ±0.01,
/// and they keep y and their x/z rotation fixed while falling.
#[test]
fn cnfg_2d_blocks_stay_in_the_x_z_plane() {
    let init = INIT.replace("20 20 20 0.05", "20 30 20 0.05");
    let r = run(&[
        c("CNFG\n1\nPROBLEMDIMENSION 2D\n"),
        init,
        prisms(0.025, &[(0.3, 0.5, 0.6), (0.6, 0.5, 0.6)]),
        c("RUNN\n20 20 20 1000000\n"),
    ]);
    let w = r.s.world.as_ref().unwrap();
    assert!(w.params().two_d);
    for b in w.blocks() {
        assert!((b.position.y - 1.0).abs() < 1e-12, "{}", b.position.y);
        assert_eq!(b.velocity.y, 0.0);
        assert!(b.velocity.z < 0.0);
        for p in &b.world_corners {
            assert!((p.y - 1.0).abs() < 0.0101, "{}", p.y);
        }
    }
}

/// A GENM FILE master (a 0.1 m cube) 0.5 mm above a fixed plane, x and y locked, z driven by
/// the BC record `bc`, run for `cycles`.
fn run_pressed_cube(bc: &str, cycles: u64) -> Ran {
    let master_cube = cubes(0.05, &[(0.5, 0.5, 0.1505)]).replacen(" -1 6 0", " 0 6 0", 1);
    run(&[
        c(INIT),
        c("ABND\n1\n0 0.5 0.5 0.1 0 0 1 0\n"),
        master_cube,
        format!(
            "GENM\nFILE\n1\n1 8 1 0\n0 0 1 2 3 4 5 6 7\n3\n1 0 0 1 0 0 0 0\n1 0 1 0 1 0 0 0\n{bc}\n"
        ),
        format!("RUNN\n{cycles} 1000 {cycles} 1000000\n"),
    ])
}

/// Extension bctype 10 read from a deck (docs/loading.md "bctype 10 — servo"): a GENM FILE
/// master (a 0.1 m cube) pushed down onto a fixed plane by `10 0 2 0 0 -1 1000 0 0.05` (target
/// reaction 1000 N, automatic gain, vmax 0.05 m/s; x and y locked) settles on the target: the
/// reaction R = −F_c·û of its contacts stays within 2% of 1000 N over the cycles after settling.
#[test]
fn servo_bc_from_a_deck_holds_the_target_force() {
    let target = 1000.0;
    let r = run_pressed_cube(&format!("10 0 2 0 0 -1 {target} 0 0.05"), 3000);
    let mut s = r.s;
    let w = s.world.as_mut().unwrap();
    assert_eq!(w.master_count(), 1);
    let mut worst: f64 = 0.0;
    for _ in 0..500 {
        w.step().unwrap();
        let (f, _) = w.master_contact_force(0).unwrap();
        // û = −z: the reaction is +F_c,z.
        worst = worst.max((f.z - target).abs() / target);
    }
    eprintln!(
        "servo from a deck: worst relative error {worst:.2e} (dt {}), reaction {:?}, displacement {:?}",
        w.dt(),
        w.master_contact_force(0).unwrap().0,
        w.master_displacement(0).unwrap()
    );
    assert!(worst < 0.02, "worst relative error {worst}");
    // The plate pressed into the plane (it started 0.5 mm above it) and did not move sideways.
    let d = w.master_displacement(0).unwrap();
    assert!(d.z < -0.0005 && d.x == 0.0 && d.y == 0.0, "{d:?}");
}

/// Extension bctype 13 from a deck (docs/loading.md "bctype 13"): a master cube 0.5 mm above a
/// fixed plane, x and y locked, with `13 0 2 0 0 -1 1000 0.05` (target reaction 1000 N,
/// approach 0.05 m/s). It comes down at the approach speed, and from the cycle the plane pushes
/// back with 1000 N it is free in z under 1000 N − M·g. Static equilibrium of the cube then
/// gives a contact reaction of exactly 1000 N whatever its weight (Newton's second law with
/// zero acceleration), so the mean reaction over the last 500 cycles is 1000 N to 0.1%.
#[test]
fn pressure_bc_from_a_deck_approaches_then_holds_the_target_force() {
    let target = 1000.0;
    let r = run_pressed_cube(&format!("13 0 2 0 0 -1 {target} 0.05"), 4000);
    let mut s = r.s;
    let w = s.world.as_mut().unwrap();
    // Holding: z is no longer displacement-controlled (x and y still are, by their locks).
    let ctl = w.masters()[0].control.translation;
    assert!(
        ctl[0].is_some() && ctl[1].is_some() && ctl[2].is_none(),
        "{ctl:?}"
    );
    let n = 500;
    let mut sum = 0.0;
    for _ in 0..n {
        w.step().unwrap();
        sum += w.master_contact_force(0).unwrap().0.z;
    }
    let mean = sum / n as f64;
    let d = w.master_displacement(0).unwrap();
    eprintln!("pressure BC: mean reaction {mean} N, displacement {d:?}");
    assert!(
        (mean - target).abs() / target < 1e-3,
        "mean reaction {mean}"
    );
    // It pressed into the plane (it started 0.5 mm above it) and did not move sideways.
    assert!(d.z < -0.0005 && d.x == 0.0 && d.y == 0.0, "{d:?}");
}

/// Extension bctype 12 read from a deck (docs/loading.md "bctype 12"): the FILE is found in the
/// deck's folder (here a subfolder), read when GENM is applied and kept in the BC. A whole-body
/// displacement history h = 0 → 2 mm over 0.01 s (scale 1, linear between the points) moves the
/// master by scale·(h(t) − h(0)) = 2 mm in x and then holds it there.
#[test]
fn table_bc_file_is_read_relative_to_the_deck() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("loads")).unwrap();
    std::fs::write(
        dir.path().join("loads/h.csv"),
        "time,value\n# ramp then hold\n0, 0\n0.01, 0.002\n",
    )
    .unwrap();
    let master_cube = cubes(0.05, &[(0.5, 0.5, 0.5)]).replacen(" -1 6 0", " 0 6 0", 1);
    let r = run_in(
        dir,
        &[
            c(INIT),
            master_cube,
            c("GENM\nFILE\n1\n1 8 1 0\n0 0 1 2 3 4 5 6 7\n1\n12 1 -1 1 0 0 1 loads/h.csv\n"),
            c("RUNN\n1000 1000 1000 1000000\n"),
        ],
        1,
        vec![],
        "libraries/cube.lib",
    );
    let w = r.s.world.as_ref().unwrap();
    let d = w.master_displacement(0).unwrap();
    // 1000 cycles of DT ≈ 1.8e-5 s run past the table's last time (0.01 s).
    assert!(1000.0 * w.dt() > 0.01);
    // The BC runs nsteps = trunc(0.01/DT) steps, its last at t = nsteps·DT (just short of
    // 0.01 s), and the master stays where that step put it: h(nsteps·DT).
    let nsteps = (0.01 / w.dt()).trunc();
    let want = 0.002 * nsteps * w.dt() / 0.01;
    assert!((d.x - want).abs() < 1e-12, "{d:?} vs {want}");
    assert!((d.x - 0.002).abs() < 0.002 * w.dt() / 0.01, "{d:?}");
    assert!(d.y.abs() < 1e-12 && d.z.abs() < 1e-12, "{d:?}");
}

/// A bctype 12 FILE that is not in the deck's folder stops the run at the command that needs it,
/// naming the command and the file.
#[test]
fn table_bc_missing_file_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let deck = dir.path().join("t.deck");
    let master_cube = cubes(0.05, &[(0.5, 0.5, 0.5)]).replacen(" -1 6 0", " 0 6 0", 1);
    let cmds = [
        c(INIT),
        master_cube,
        c("GENM\nFILE\n1\n1 8 1 0\n0 0 1 2 3 4 5 6 7\n1\n12 0 -1 1 0 0 1 nowhere.csv\n"),
    ];
    std::fs::write(&deck, format!("{}\n{}", cmds.len(), cmds.join(""))).unwrap();
    let st = RunSettings::new(
        &deck,
        &dir.path().join("out"),
        &root().join("libraries/cube.lib"),
    );
    let ctl = RunControl {
        dialect: Dialect::Auto,
        progress: Progress::Quiet,
        stop_after_cycles: None,
    };
    let Err(e) = interp::run_deck_session(st, &ctl) else {
        panic!("a missing history file must stop the run")
    };
    let msg = e.to_string();
    eprintln!("{msg}");
    assert!(msg.contains("GENM") && msg.contains("nowhere.csv"), "{msg}");
}

/// REST (a bloks3d extension, docs/shearbox.md): a cube dropped 2 mm onto a plane (contact
/// damping CTDGRT 0.2) runs as RUNN does until a print row has an unbalanced-force ratio and a kinetic
/// energy at or below the limits, and ends there (well before NCYCLE_MAX), logging both; the
/// last history.csv row is that row. With limits it cannot meet in 200 cycles it stops the run
/// with an error naming REST, the limits and the last row's measures.
#[test]
fn rest_runs_until_at_rest_or_fails() {
    let deck = |rest: &str| {
        vec![
            c(INIT),
            c("ABND\n1\n0 0.5 0.5 0.1 0 0 1 0\n"),
            cubes(0.025, &[(0.5, 0.5, 0.127)]),
            c(rest),
        ]
    };
    let r = run(&deck("REST\n50000 100 50000 1000000 0.01 1e-6\n"));
    let w = r.s.world.as_ref().unwrap();
    let log = std::fs::read_to_string(r.dir.path().join("out/run.log")).unwrap();
    let line = log
        .lines()
        .find(|l| l.contains("REST: at rest after"))
        .unwrap_or_else(|| panic!("{log}"));
    eprintln!("{line}");
    let n: u64 = line
        .split("at rest after ")
        .nth(1)
        .and_then(|t| t.split(' ').next())
        .and_then(|t| t.parse().ok())
        .unwrap();
    assert!(n > 100 && n < 50000 && n.is_multiple_of(100), "{n}");
    assert!(w.contact_count() > 0);
    assert_eq!(w.total_cycles(), n);
    let hist = std::fs::read_to_string(r.dir.path().join("out/history.csv")).unwrap();
    let last: Vec<f64> = hist
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(last[0] as u64, n);
    assert!(last[2] <= 1e-6 && last[6] <= 0.01, "{last:?}");
    // Not at rest within 200 cycles of the drop: a clear error.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().join("t.deck");
    let cmds = deck("REST\n200 100 200 1000000 1e-9 1e-12\n");
    std::fs::write(&d, format!("{}\n{}", cmds.len(), cmds.join(""))).unwrap();
    let st = RunSettings::new(
        &d,
        &dir.path().join("out"),
        &root().join("libraries/cube.lib"),
    );
    let ctl = RunControl {
        dialect: Dialect::Auto,
        progress: Progress::Quiet,
        stop_after_cycles: None,
    };
    let Err(e) = interp::run_deck_session(st, &ctl) else {
        panic!("REST must fail when the model is not at rest")
    };
    let msg = e.to_string();
    eprintln!("{msg}");
    assert!(
        msg.contains("REST") && msg.contains("not at rest after NCYCLE_MAX = 200 cycles"),
        "{msg}"
    );
}

/// DTBK (a bloks3d extension, deck-format.md): after the blocks, DT is the engine's
/// block-sized step, logged with the old DT, and the run goes on at it. The 50 mm cube weighs
/// more than the 30 mm BSIZMN cube, but pushed at a corner it responds with m/5.5, on four
/// points of kn + K1 and at SAFETY 0.5: DT falls to 0.46 of the BSIZMN step.
#[test]
fn dtbk_sets_the_block_sized_step_and_logs_it() {
    let r = run(&[
        c(INIT),
        c("ABND\n1\n0 0.5 0.5 0.1 0 0 1 0\n"),
        cubes(0.025, &[(0.5, 0.5, 0.127)]),
        c("DTBK\n0.5 4\n"),
        c("RUNN\n100 100 100 100\n"),
    ]);
    let w = r.s.world.as_ref().unwrap();
    let log = std::fs::read_to_string(r.dir.path().join("out/run.log")).unwrap();
    let line = log
        .lines()
        .find(|l| l.contains("DTBK: DT = "))
        .unwrap_or_else(|| panic!("{log}"));
    eprintln!("{line}");
    let init_dt = 0.15 * 2.0 * (26000.0 / 9.81 * 0.03f64.powi(3) / 2.0e7).sqrt();
    assert!(line.contains(&format!("was {init_dt:e} s")), "{line}");
    assert!(line.contains(&format!("DT = {:e} s", w.dt())), "{line}");
    assert!(w.dt() < 0.5 * init_dt, "{} against {init_dt}", w.dt());
    assert!((w.time() - 100.0 * w.dt()).abs() < 1e-15);
}

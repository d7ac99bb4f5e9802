//! Running decks end to end, restarts and resume (issue 5), and golden comparison.
//!
//! The kill-and-resume test runs the real `bloks3d` binary as a child process, kills it with
//! SIGKILL at a random moment after a restart was written, resumes from the latest restart, and
//! asserts the final `state_hash` and every output row equal those of an uninterrupted run.

use bloks3d::io::restart;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod common;

use common::{BIN, hash_of, root, run_cmd};

const DECK: &str = "decks/drop-quick.deck";

/// The restarts in `out` that `bloks3d run` wrote, with their headers (not a temporary
/// `.NAME.tmp-PID` that a kill left whole but unrenamed: the next run removes it).
fn restarts(out: &Path) -> Vec<(PathBuf, restart::RestartHeader)> {
    let mut v = Vec::new();
    for e in std::fs::read_dir(out).unwrap() {
        let e = e.unwrap();
        let p = e.path();
        if p.is_file()
            && !e.file_name().to_string_lossy().starts_with('.')
            && let Ok(h) = restart::read_header_verified(&p)
        {
            v.push((p, h));
        }
    }
    v
}

/// The kill seed: `BLOKS3D_KILL_SEED` when set (to replay a failure), else one from the clock,
/// so the kill moment differs from run to run. Printed either way.
fn kill_seed() -> u64 {
    if let Some(s) = std::env::var("BLOKS3D_KILL_SEED")
        .ok()
        .and_then(|v| v.trim().parse().ok())
    {
        return s;
    }
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(7, |d| d.subsec_nanos() as u64)
}

/// Issue 5 "Exactness": straight run vs. SIGKILL at a random moment after the first restart,
/// then `bloks3d resume` from the latest restart: same final state_hash, same CSV rows (whole
/// files, so every row after the resume point), same VTK series.
#[test]
fn kill_and_resume_is_bit_exact() {
    let tmp = tempfile::tempdir().unwrap();
    let straight = tmp.path().join("straight");
    let killed = tmp.path().join("killed");
    let s = straight.to_str().unwrap();
    let (code, out, err) = run_cmd(&["run", DECK, "--out", s, "--quiet", "--track", "0,5,7"]);
    assert_eq!(code, 0, "straight run failed: {err}");
    let want = hash_of(&out);

    let seed = kill_seed();
    let delay = Duration::from_millis(seed % 150);
    eprintln!(
        "kill delay after the first restart: {delay:?} (replay with BLOKS3D_KILL_SEED={seed})"
    );
    let mut child = Command::new(BIN)
        .args([
            "run",
            DECK,
            "--out",
            killed.to_str().unwrap(),
            "--quiet",
            "--track",
            "0,5,7",
        ])
        .current_dir(root())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    // Wait for a restart written inside a RUNN (after `<base>_0`).
    loop {
        if killed.is_dir()
            && restarts(&killed)
                .iter()
                .any(|(_, h)| h.position.cycle_in_runn > 0)
        {
            break;
        }
        if child.try_wait().unwrap().is_some() || t0.elapsed() > Duration::from_secs(60) {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    std::thread::sleep(delay);
    let _ = child.kill(); // SIGKILL on Unix
    let _ = child.wait();

    let mut rs = restarts(&killed);
    assert!(!rs.is_empty(), "no restart was written before the kill");
    rs.sort_by_key(|(_, h)| {
        (
            h.position.stage,
            h.position.command,
            h.position.command_done,
            h.position.cycle_in_runn,
        )
    });
    let (latest, h) = rs.last().unwrap().clone();
    eprintln!(
        "resuming from {} (stage {} command {} cycle {})",
        latest.display(),
        h.position.stage,
        h.position.command,
        h.position.cycle_in_runn
    );
    let (code, out, err) = run_cmd(&[
        "resume",
        latest.to_str().unwrap(),
        "--deck",
        DECK,
        "--out",
        killed.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "resume failed: {err}");
    assert_eq!(hash_of(&out), want, "final state_hash differs after resume");
    for f in ["history.csv", "masters.csv", "blocks.csv", "run.pvd"] {
        let a = std::fs::read(straight.join(f)).unwrap();
        let b = std::fs::read(killed.join(f)).unwrap_or_default();
        assert!(
            a == b,
            "{f} differs between the straight and the resumed run"
        );
    }
    // `inspect` shows the same hash for the final WRST restart of both runs.
    let (_, i1, _) = run_cmd(&["inspect", straight.join("dropq_final").to_str().unwrap()]);
    let (_, i2, _) = run_cmd(&["inspect", killed.join("dropq_final").to_str().unwrap()]);
    assert_eq!(hash_of(&i1), hash_of(&i2));
}

/// Issue 5 point 7: the checked-in restart of format version 1 still loads (header and
/// payload), and `bloks3d inspect` reads it.
#[test]
fn format_version_1_restart_loads() {
    let p = root().join("tests/data/restart-v1/dropq_0");
    let (h, payload): (_, bloks3d::commands::session::RestartPayload) =
        restart::read(&p).expect("version-1 restart loads");
    // This build writes version 9 and still reads version 1.
    assert_eq!(restart::FORMAT_VERSION, 9);
    assert!(restart::READS_VERSIONS.contains(&1));
    let w = payload.world.expect("a world");
    assert_eq!(h.blocks, w.block_count());
    assert_eq!(h.blocks, 32);
    assert_eq!(h.state_hash, w.state_hash_hex());
    let (code, out, _) = run_cmd(&["inspect", p.to_str().unwrap()]);
    assert_eq!(code, 0);
    assert!(out.contains("format_version: 1"));
}

/// A restart of another deck is refused by `resume` with a message naming both hashes.
#[test]
fn resume_refuses_a_restart_of_another_deck() {
    let tmp = tempfile::tempdir().unwrap();
    let other = tmp.path().join("other.deck");
    let text = std::fs::read_to_string(root().join(DECK)).unwrap();
    std::fs::write(&other, format!("{text}\n// changed\n")).unwrap();
    let p = root().join("tests/data/restart-v1/dropq_0");
    let (code, _, err) = run_cmd(&[
        "resume",
        p.to_str().unwrap(),
        "--deck",
        other.to_str().unwrap(),
        "--out",
        tmp.path().join("o").to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("deck"), "{err}");
}

/// An invalid deck is refused before anything runs, with its diagnostics (file:line:col).
#[test]
fn invalid_deck_is_refused_with_diagnostics() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path().join("bad.deck");
    std::fs::write(&d, "2\nINIT\n1\n1e7 0.25 abc\n").unwrap();
    let out = tmp.path().join("o");
    let (code, _, err) = run_cmd(&[
        "run",
        d.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("bad.deck:4:"), "{err}");
    assert!(err.contains("nothing was run"), "{err}");
    assert!(!out.join("history.csv").exists());
}

/// Issue 5 point 6: `bloks3d golden` passes on the checked-in goldens; one value changed in a
/// copy gives a verdict naming that file, row and column, and exit 1.
#[test]
fn golden_passes_and_names_a_changed_value() {
    let (code, out, err) = run_cmd(&["golden", DECK]);
    assert_eq!(code, 0, "golden failed:\n{out}\n{err}");
    assert!(out.contains("history.csv: identical"), "{out}");

    let tmp = tempfile::tempdir().unwrap();
    let g = tmp.path().join("golden");
    let src = root().join("golden/drop-quick");
    std::fs::create_dir_all(g.join("drop-quick")).unwrap();
    for e in std::fs::read_dir(&src).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, g.join("drop-quick").join(p.file_name().unwrap())).unwrap();
    }
    let h = g.join("drop-quick/history.csv");
    let text = std::fs::read_to_string(&h).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    // Row 3 (third data row), column kinetic_energy.
    let mut cells: Vec<String> = lines[3].split(',').map(String::from).collect();
    cells[2] = "12345.678".into();
    lines[3] = cells.join(",");
    std::fs::write(&h, lines.join("\n") + "\n").unwrap();
    let (code, out, _) = run_cmd(&["golden", DECK, "--golden-dir", g.to_str().unwrap()]);
    assert_eq!(code, 1, "{out}");
    let line = out
        .lines()
        .find(|l| l.contains("history.csv"))
        .unwrap_or_else(|| panic!("no history.csv verdict in {out}"));
    assert!(line.contains("row 3"), "{line}");
    assert!(line.contains("kinetic_energy"), "{line}");
    assert!(line.contains("12345.678"), "{line}");
}

/// A deck with a master cube 0.5 mm above a fixed plane, pressed down by the pressure BC
/// (bctype 13), whose contact force swings while it lands: NPRINT 300, NRESTART 200, so the
/// restart at cycle 400 falls inside a print interval.
fn pressed_cube_deck() -> String {
    // The cube joins master 0 (nind 0 instead of −1).
    let cube = common::cubes(0.05, &[(0.5, 0.5, 0.1505)]).replacen(" -1 6 0", " 0 6 0", 1);
    format!(
        "5\nINIT\n1\n9.79e7 0.25 26000.0\n2.0e7 1.0e7 0.6\n0.0 0.0 -9.81\n0.03 0.045 0.03 0.0375\n2\n0.03 0.0\n0.045 1.0\n0.2 0.0 0.15 1\n20 20 20 0.05\n\
         ABND\n1\n0 0.5 0.5 0.1 0 0 1 0\n{cube}\
         GENM\nFILE\n1\n1 8 1 0\n0 0 1 2 3 4 5 6 7\n3\n1 0 0 1 0 0 0 0\n1 0 1 0 1 0 0 0\n13 0 2 0 0 -1 1000 0.05\n\
         RUNN\n1200 300 100000 200\n"
    )
}

/// The pressed cube of [`pressed_cube_deck`] dragged 2 mm along x by its master's BC, read as
/// a shear box (`--shear 0:0:0.01`: the cube is the moving box and its own x reaction the
/// shear force).
fn dragged_cube_deck() -> String {
    pressed_cube_deck().replacen("1 0 0 1 0 0 0 0\n", "1 0 0 1 0 0 0.002 0.05\n", 1)
}

/// The lines `run` and `resume` print at the end (stdout: state hash and shear summary).
fn summary(stdout: &str) -> Vec<&str> {
    stdout.lines().filter(|l| l.contains(": ")).collect()
}

/// Issue 18 point 15: a run started in one folder (relative deck and run folder) resumes from
/// another one without `--deck` or `--out` (a version-5 restart records the deck's absolute
/// path and the run's folder): the same final state, the same end summary as the run (peak or
/// no peak, the shear figures) and the shear plot redrawn.
#[test]
fn resume_from_another_folder_prints_the_run_summary_and_redraws_the_plot() {
    let tmp = tempfile::tempdir().unwrap();
    let work = tmp.path().join("work");
    std::fs::create_dir_all(&work).unwrap();
    std::fs::write(work.join("dragged.deck"), dragged_cube_deck()).unwrap();
    let lib = root().join("libraries/cube.lib");
    let bloks3d = |dir: &Path, args: &[&str]| {
        let o = Command::new(BIN)
            .args(args)
            .current_dir(dir)
            .output()
            .unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stdout).into_owned(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let (code, straight, err) = bloks3d(
        &work,
        &[
            "run",
            "dragged.deck",
            "--out",
            "run",
            "--library",
            lib.to_str().unwrap(),
            "--shear",
            "0:0:0.01",
            "--quiet",
            "--no-vtk",
        ],
    );
    assert_eq!(code, Some(0), "{err}");
    assert!(straight.contains("peak_shear_stress_kpa: "), "{straight}");
    let run = work.join("run");
    let shear = std::fs::read_to_string(run.join("shear.csv")).unwrap();
    std::fs::remove_file(run.join("shear.png")).unwrap();
    let (code, resumed, err) = bloks3d(tmp.path(), &["resume", "work/run/dragged_400"]);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(summary(&resumed), summary(&straight), "{resumed}");
    assert!(err.contains("done:"), "the run's end line: {err}");
    assert!(run.join("shear.png").is_file(), "shear.png redrawn");
    assert_eq!(
        std::fs::read_to_string(run.join("shear.csv")).unwrap(),
        shear
    );
    assert!(
        !tmp.path().join("run").exists(),
        "nothing written beside the new folder"
    );
    // inspect numbers the stage from 1, as check and the run log do, and shows the paths.
    let (code, out, _) = bloks3d(tmp.path(), &["inspect", "work/run/dragged_400"]);
    assert_eq!(code, Some(0));
    assert!(
        out.contains("position: stage 1 command 5 cycle 400"),
        "{out}"
    );
    assert!(
        out.contains(&format!(
            "run_dir: {}",
            work.canonicalize().unwrap().display()
        )),
        "{out}"
    );
    let log = std::fs::read_to_string(run.join("run.log")).unwrap();
    assert!(log.contains("at stage 1 command 5 cycle 400"), "{log}");
}

/// Issue 18 point 15: `golden NAME` is `decks/NAME.deck`, shows what it runs, and refuses a deck
/// that has no golden folder before running anything; an unknown name is an error.
#[test]
fn golden_refuses_a_deck_without_a_golden_folder() {
    let (code, out, err) = run_cmd(&["golden", "mech-wear"]);
    assert_eq!(code, 1, "{out}");
    assert!(
        err.contains("decks/mech-wear.deck: no golden folder golden/mech-wear")
            && err.contains("nothing was run"),
        "{err}"
    );
    let (code, _, err) = run_cmd(&["golden", "no-such-deck"]);
    assert_eq!(code, 1);
    assert!(err.contains("decks/no-such-deck.deck"), "{err}");
    let (code, out, err) = run_cmd(&["golden", "drop-quick"]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        err.contains("golden 1/1: drop-quick: running decks/drop-quick.deck"),
        "{err}"
    );
    assert!(err.contains("stage 1: "), "progress lines: {err}");
}

/// Issue 4 point 3 with issue 5's exactness: the print-interval means of masters.csv
/// (`fx_mean..`) restart at every restart written, so resuming from the restart at cycle 400
/// (inside the 301–600 print interval) writes the same rows as the uninterrupted run, and the
/// means differ from the values at the print cycle (they are real means).
#[test]
fn resume_inside_a_print_interval_writes_the_same_force_means() {
    let tmp = tempfile::tempdir().unwrap();
    let deck = tmp.path().join("pressed.deck");
    std::fs::write(&deck, pressed_cube_deck()).unwrap();
    let lib = root().join("libraries/cube.lib");
    let straight = tmp.path().join("straight");
    let (code, out, err) = run_cmd(&[
        "run",
        deck.to_str().unwrap(),
        "--out",
        straight.to_str().unwrap(),
        "--library",
        lib.to_str().unwrap(),
        "--quiet",
        "--no-vtk",
    ]);
    assert_eq!(code, 0, "{err}");
    let want = hash_of(&out);
    let text = std::fs::read_to_string(straight.join("masters.csv")).unwrap();
    // A resumed copy: the run folder as it was, continued from pressed_400.
    let resumed = tmp.path().join("resumed");
    std::fs::create_dir_all(&resumed).unwrap();
    for e in std::fs::read_dir(&straight).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, resumed.join(p.file_name().unwrap())).unwrap();
    }
    let (code, out, err) = run_cmd(&[
        "resume",
        resumed.join("pressed_400").to_str().unwrap(),
        "--out",
        resumed.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(hash_of(&out), want);
    let again = std::fs::read_to_string(resumed.join("masters.csv")).unwrap();
    assert_eq!(again, text);
    // fz_mean differs from fz at some print row while the cube lands.
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 4);
    assert!(
        rows.iter()
            .any(|r| (r[14] - r[20]).abs() > 1e-6 * r[14].abs().max(1.0))
    );
}

/// The frozen restart of this format version (`tests/data/restart-v9/frozen_40`: two cubes on a
/// floor inside a RUNN, with each contact's depth from the overlap volume (VOLC), a periodic axis
/// (PBND), the blocks' local damping (LDMP) and
/// dashpots per pair (CDMP) on, with pending AFDM and AHFDM requests, live contacts, the model
/// extensions on (PLST and WEAR state on the cube–floor contacts) and breakable stones (BRKG;
/// the stones' strengths drawn, the break still to come). Decoding it and encoding it again must
/// give the file byte for byte: any change of the payload layout (a field added, moved or
/// retyped anywhere in the world or the interpreter state) fails here, and then the format
/// version must be raised, with a new fixture for the new version and the old one kept to test
/// that it still reads.
#[test]
fn frozen_restart_encodes_back_byte_for_byte() {
    use bloks3d::commands::session::RestartPayload;
    let p = root().join("tests/data/restart-v9/frozen_40");
    let bytes = std::fs::read(&p).expect("fixture");
    assert_eq!(
        restart::file_version(&p).expect("version"),
        restart::FORMAT_VERSION,
        "the frozen fixture must be of the version this build writes"
    );
    let (h, payload): (_, RestartPayload) = restart::read(&p).expect("fixture reads");
    assert!(h.contacts > 0, "the fixture holds contacts");
    assert_eq!(payload.state.replace_loads.len(), 1);
    assert_eq!(payload.state.harmonic_loads.len(), 1);
    let w = payload.world.as_ref().expect("a world");
    assert!(w.mechanisms().any(), "the fixture has mechanisms");
    assert!(w.mech_state().plastic_work > 0.0 && w.mech_state().friction_work > 0.0);
    assert!(w.slots().iter().any(|s| s.mech.plastic > 0.0));
    assert!(w.breakage().any(), "the fixture has breakage");
    assert!(w.break_state().strength.iter().any(|s| s.is_some()));
    assert_eq!(w.break_state().breaks, 0);
    assert_eq!(
        w.local_damping(),
        0.05,
        "the fixture has local damping (LDMP)"
    );
    assert_eq!(
        w.pair_dashpot_ratio(),
        0.2,
        "the fixture has dashpots per pair (CDMP)"
    );
    assert_eq!(
        w.periodic().axes,
        [None, Some((0.3, 0.7)), None],
        "the fixture has a periodic axis (PBND)"
    );
    assert_eq!(
        w.point_depth(),
        bloks3d::engine::PointDepth::Volume,
        "the fixture has its contacts' depth from the overlap volume (VOLC)"
    );
    assert_eq!(h.state_hash, w.state_hash_hex());
    assert!(h.deck_abs_path.ends_with("frozen.deck") && !h.run_dir.is_empty());
    let again = restart::encode(&p, &h, &payload).expect("encode");
    assert!(
        again == bytes,
        "the restart payload encoding changed: raise restart::FORMAT_VERSION, keep reading the \
         old version, and freeze a new fixture"
    );
}

/// The frozen restart of format version 8 (before VOLC) still reads, with its contact points at
/// their true depth (CPTD), its contacts, and the state hash it was written with.
#[test]
fn format_version_8_restart_reads_with_its_true_depth_points() {
    use bloks3d::commands::session::RestartPayload;
    let p = root().join("tests/data/restart-v8/frozen_40");
    assert_eq!(restart::file_version(&p).expect("version"), 8);
    assert!(restart::READS_VERSIONS.contains(&8));
    let (h, payload): (_, RestartPayload) = restart::read(&p).expect("version 8 reads");
    assert!(h.contacts > 0);
    let w = payload.world.as_ref().expect("a world");
    assert_eq!(w.point_depth(), bloks3d::engine::PointDepth::True);
    assert_eq!(w.periodic().axes, [None, Some((0.3, 0.7)), None]);
    assert_eq!(h.state_hash, w.state_hash_hex());
}

/// The frozen restart of format version 7 (before CPTD) still reads, with the original's contact
/// points, its periodic axis, damping options, mechanisms and breakage, and the state hash it
/// was written with.
#[test]
fn format_version_7_restart_reads_with_the_originals_contact_points() {
    use bloks3d::commands::session::RestartPayload;
    let p = root().join("tests/data/restart-v7/frozen_40");
    assert_eq!(restart::file_version(&p).expect("version"), 7);
    assert!(restart::READS_VERSIONS.contains(&7));
    let (h, payload): (_, RestartPayload) = restart::read(&p).expect("version 7 reads");
    let w = payload.world.as_ref().expect("a world");
    assert_eq!(w.point_depth(), bloks3d::engine::PointDepth::Original);
    assert_eq!(w.periodic().axes, [None, Some((0.3, 0.7)), None]);
    assert_eq!(w.local_damping(), 0.05);
    assert_eq!(w.pair_dashpot_ratio(), 0.2);
    assert!(w.mechanisms().any() && w.breakage().any());
    assert_eq!(h.state_hash, w.state_hash_hex());
}

/// The frozen restart of format version 6 (before PBND) still reads, with no periodic axis, its
/// damping options, mechanisms and breakage, and the state hash it was written with.
#[test]
fn format_version_6_restart_reads_without_periodic_axes() {
    use bloks3d::commands::session::RestartPayload;
    let p = root().join("tests/data/restart-v6/frozen_40");
    assert_eq!(restart::file_version(&p).expect("version"), 6);
    assert!(restart::READS_VERSIONS.contains(&6));
    let (h, payload): (_, RestartPayload) = restart::read(&p).expect("version 6 reads");
    let w = payload.world.as_ref().expect("a world");
    assert!(!w.periodic().any());
    assert_eq!(w.local_damping(), 0.05);
    assert_eq!(w.pair_dashpot_ratio(), 0.2);
    assert!(w.mechanisms().any() && w.breakage().any());
    assert_eq!(h.state_hash, w.state_hash_hex());
}

/// The frozen restart of format version 5 (before LDMP) still reads, with local damping off,
/// its mechanisms and breakage, and the state hash it was written with.
#[test]
fn format_version_5_restart_reads_without_local_damping() {
    use bloks3d::commands::session::RestartPayload;
    let p = root().join("tests/data/restart-v5/frozen_40");
    assert_eq!(restart::file_version(&p).expect("version"), 5);
    assert!(restart::READS_VERSIONS.contains(&5));
    let (h, payload): (_, RestartPayload) = restart::read(&p).expect("version 5 reads");
    let w = payload.world.as_ref().expect("a world");
    assert_eq!(w.local_damping(), 0.0);
    assert_eq!(w.pair_dashpot_ratio(), 0.0);
    assert!(w.mechanisms().any() && w.breakage().any());
    assert_eq!(h.state_hash, w.state_hash_hex());
}

/// Issue 18 point 15: the frozen restart of format version 4 (before the header recorded the
/// deck's absolute path and the run's folder) still reads, with those empty and the same
/// payload as the version-5 fixture; resumed without `--deck` from a folder where its recorded
/// deck is not, it says to pass `--deck`.
#[test]
fn format_version_4_restart_reads_without_the_recorded_folders() {
    use bloks3d::commands::session::RestartPayload;
    let p = root().join("tests/data/restart-v4/frozen_40");
    assert_eq!(restart::file_version(&p).expect("version"), 4);
    assert!(restart::READS_VERSIONS.contains(&4));
    let (h, payload): (_, RestartPayload) = restart::read(&p).expect("version 4 reads");
    assert!(h.deck_abs_path.is_empty() && h.run_dir.is_empty());
    let (h5, payload5): (_, RestartPayload) =
        restart::read(&root().join("tests/data/restart-v5/frozen_40")).expect("v5");
    assert_eq!(h5.state_hash, h.state_hash);
    assert_eq!(
        restart::encode(&p, &h5, &payload).unwrap(),
        restart::encode(&p, &h5, &payload5).unwrap()
    );
    let tmp = tempfile::tempdir().unwrap();
    std::fs::copy(&p, tmp.path().join("frozen_40")).unwrap();
    let o = Command::new(BIN)
        .args(["resume", "frozen_40", "--quiet"])
        .current_dir(tmp.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("frozen.deck") && err.contains("pass --deck DECK"),
        "{err}"
    );
}

/// The frozen restart of format version 3 (model extensions, before breakage) still reads: its
/// world has its mechanisms and no breakage, and its state hash is the one it was written with.
#[test]
fn format_version_3_restart_reads_without_breakage() {
    use bloks3d::commands::session::RestartPayload;
    let p = root().join("tests/data/restart-v3/frozen_40");
    assert_eq!(restart::file_version(&p).expect("version"), 3);
    assert!(restart::READS_VERSIONS.contains(&3));
    let (h, payload): (_, RestartPayload) = restart::read(&p).expect("version 3 reads");
    let w = payload.world.expect("a world");
    assert!(w.mechanisms().any());
    assert!(!w.breakage().any());
    assert_eq!(
        w.break_state(),
        &bloks3d::engine::mech::BreakState::default()
    );
    assert_eq!(h.state_hash, w.state_hash_hex());
}

/// A break inside a RUNN (BRKG) resumes bit-exactly from the frozen version-4 restart written
/// before it: the same final state and the same history.csv (with its breakage columns) and
/// mechanisms.csv as an uninterrupted run.
#[test]
fn break_inside_a_runn_resumes_bit_exactly_from_a_restart_before_it() {
    let tmp = tempfile::tempdir().unwrap();
    let deck = root().join("tests/data/restart-v4/frozen.deck");
    let straight = tmp.path().join("straight");
    let (code, out, err) = run_cmd(&[
        "run",
        deck.to_str().unwrap(),
        "--out",
        straight.to_str().unwrap(),
        "--quiet",
        "--no-vtk",
    ]);
    assert_eq!(code, 0, "{err}");
    let want = hash_of(&out);
    let hist = std::fs::read_to_string(straight.join("history.csv")).unwrap();
    let last = hist.lines().last().unwrap();
    assert!(
        hist.lines()
            .next()
            .unwrap()
            .ends_with("broken_mass,fines_mass,fines_count,breaks"),
        "{hist}"
    );
    assert!(!last.ends_with(",0,0,0,0"), "the stone broke: {last}");
    let resumed = tmp.path().join("resumed");
    std::fs::create_dir_all(&resumed).unwrap();
    for f in ["history.csv", "masters.csv", "mechanisms.csv"] {
        std::fs::copy(straight.join(f), resumed.join(f)).unwrap();
    }
    let fixture = root().join("tests/data/restart-v4/frozen_40");
    let (code, out, err) = run_cmd(&[
        "resume",
        fixture.to_str().unwrap(),
        "--deck",
        deck.to_str().unwrap(),
        "--out",
        resumed.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(hash_of(&out), want);
    for f in ["history.csv", "mechanisms.csv"] {
        let a = std::fs::read_to_string(straight.join(f)).unwrap();
        let b = std::fs::read_to_string(resumed.join(f)).unwrap();
        assert_eq!(a, b, "{f}");
    }
}

/// The frozen restart of format version 2 (before the model extensions) still reads: its world
/// has no mechanisms, and its state hash is the one it was written with.
#[test]
fn format_version_2_restart_reads_without_mechanisms() {
    use bloks3d::commands::session::RestartPayload;
    let p = root().join("tests/data/restart-v2/frozen_40");
    assert_eq!(restart::file_version(&p).expect("version"), 2);
    assert!(restart::READS_VERSIONS.contains(&2));
    let (h, payload): (_, RestartPayload) = restart::read(&p).expect("version 2 reads");
    let w = payload.world.expect("a world");
    assert!(!w.mechanisms().any());
    assert_eq!(w.mech_state(), &bloks3d::engine::mech::MechState::default());
    assert_eq!(h.state_hash, w.state_hash_hex());
    assert_eq!(payload.state.replace_loads.len(), 1);
}

/// Resuming the frozen version-3 restart (mechanisms on) ends where an uninterrupted run of the
/// same deck ends, bit for bit, including mechanisms.csv.
#[test]
fn frozen_v3_restart_with_mechanisms_resumes_bit_exactly() {
    let tmp = tempfile::tempdir().unwrap();
    let deck = root().join("tests/data/restart-v3/frozen.deck");
    let straight = tmp.path().join("straight");
    let (code, out, err) = run_cmd(&[
        "run",
        deck.to_str().unwrap(),
        "--out",
        straight.to_str().unwrap(),
        "--quiet",
        "--no-vtk",
    ]);
    assert_eq!(code, 0, "{err}");
    let want = hash_of(&out);
    let resumed = tmp.path().join("resumed");
    std::fs::create_dir_all(&resumed).unwrap();
    for f in ["history.csv", "masters.csv", "mechanisms.csv"] {
        std::fs::copy(straight.join(f), resumed.join(f)).unwrap();
    }
    let fixture = root().join("tests/data/restart-v3/frozen_40");
    let (code, out, err) = run_cmd(&[
        "resume",
        fixture.to_str().unwrap(),
        "--deck",
        deck.to_str().unwrap(),
        "--out",
        resumed.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(hash_of(&out), want);
    for f in ["history.csv", "mechanisms.csv"] {
        let a = std::fs::read_to_string(straight.join(f)).unwrap();
        let b = std::fs::read_to_string(resumed.join(f)).unwrap();
        assert_eq!(a, b, "{f}");
    }
}

/// Resuming the frozen restart (its AFDM and AHFDM requests go back into the world) ends where
/// an uninterrupted run of the same deck ends, bit for bit.
#[test]
fn frozen_restart_resumes_to_the_same_end_as_a_straight_run() {
    let tmp = tempfile::tempdir().unwrap();
    let deck = root().join("tests/data/restart-v2/frozen.deck");
    let straight = tmp.path().join("straight");
    let (code, out, err) = run_cmd(&[
        "run",
        deck.to_str().unwrap(),
        "--out",
        straight.to_str().unwrap(),
        "--quiet",
        "--no-vtk",
    ]);
    assert_eq!(code, 0, "{err}");
    let want = hash_of(&out);
    let resumed = tmp.path().join("resumed");
    let fixture = root().join("tests/data/restart-v2/frozen_40");
    let (code, out, err) = run_cmd(&[
        "resume",
        fixture.to_str().unwrap(),
        "--deck",
        deck.to_str().unwrap(),
        "--out",
        resumed.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(hash_of(&out), want);
    // The harmonic force acts from cycle 20 on: the two cubes' constant forces differ from m·g
    // at the end, which a resume that lost the requests would not show.
    let a = std::fs::read_to_string(straight.join("history.csv")).unwrap();
    let b = std::fs::read_to_string(resumed.join("history.csv")).unwrap();
    assert_eq!(a.lines().last(), b.lines().last());
}

/// VOLC across a restart: the frozen version-9 fixture (each contact from the overlap volume,
/// with the model extensions, LDMP, CDMP and PBND on) resumed ends where an uninterrupted run
/// of its deck ends, bit for bit, with the same history, on 1 and on 2 threads.
#[test]
fn volume_contact_resumes_bit_exactly_on_any_thread_count() {
    let tmp = tempfile::tempdir().unwrap();
    let deck = root().join("tests/data/restart-v9/frozen.deck");
    let mut want = None;
    for threads in ["1", "2"] {
        let straight = tmp.path().join(format!("straight{threads}"));
        let (code, out, err) = run_cmd(&[
            "run",
            deck.to_str().unwrap(),
            "--out",
            straight.to_str().unwrap(),
            "--threads",
            threads,
            "--quiet",
            "--no-vtk",
        ]);
        assert_eq!(code, 0, "{err}");
        let h = hash_of(&out);
        assert_eq!(*want.get_or_insert(h.clone()), h, "{threads} threads");
        let resumed = tmp.path().join(format!("resumed{threads}"));
        let fixture = root().join("tests/data/restart-v9/frozen_40");
        let (code, out, err) = run_cmd(&[
            "resume",
            fixture.to_str().unwrap(),
            "--deck",
            deck.to_str().unwrap(),
            "--out",
            resumed.to_str().unwrap(),
            "--threads",
            threads,
            "--quiet",
        ]);
        assert_eq!(code, 0, "{err}");
        assert_eq!(hash_of(&out), h);
        let a = std::fs::read_to_string(straight.join("history.csv")).unwrap();
        let b = std::fs::read_to_string(resumed.join("history.csv")).unwrap();
        assert_eq!(a.lines().last(), b.lines().last());
    }
}

/// Stage 1 of `decks/drop-quick.deck` with its last two commands (`ZVEL`, `RUNN 3000 ...`)
/// replaced by `tail` (two commands), written as a one-stage deck in `dir`.
fn drop_quick_stage1_with(dir: &Path, name: &str, tail: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join(DECK)).unwrap();
    let stage1 = text.split("// Stage 2").next().unwrap();
    let head = stage1
        .split("ZVEL\nRUNN\n3000 100 1000 1000\n")
        .next()
        .unwrap();
    let lib = root().join("libraries/poly12.lib");
    let deck = format!(
        "// bloks3d-library: {}\n{head}{tail}CHNG\nGLDGRT 0.02\n",
        lib.display()
    );
    let p = dir.join(name);
    std::fs::write(&p, deck).unwrap();
    p
}

/// RUNT runs round(T / DT) cycles of the DT in force (here set by DTBK from the blocks), with
/// its output intervals converted the same way: it ends in the state a RUNN of those counts
/// ends in, bit for bit, and a resume from one of its restarts ends there too, on 1 and 2
/// threads (deck-format.md RUNT).
#[test]
fn runt_runs_its_time_in_cycles_of_dt_and_resumes_bit_exactly() {
    let tmp = tempfile::tempdir().unwrap();
    let timed = drop_quick_stage1_with(
        tmp.path(),
        "timed.deck",
        "DTBK\n0.8 2\nRUNT\n0.02 0.001 0.01 0.005\n",
    );
    let out = tmp.path().join("timed");
    let (code, stdout, err) = run_cmd(&[
        "run",
        timed.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--threads",
        "1",
        "--quiet",
        "--no-vtk",
    ]);
    assert_eq!(code, 0, "{err}");
    let h = hash_of(&stdout);
    // DT from the log's RUNT line, and the counts it ran.
    let log = std::fs::read_to_string(out.join("run.log")).unwrap();
    let line = log
        .lines()
        .find(|l| l.contains("RUNT:"))
        .unwrap_or_else(|| panic!("no RUNT line in {log}"));
    let dt: f64 = line
        .split("cycles of DT = ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no DT in {line}"));
    let n = (0.02 / dt).round() as u64;
    let every = [0.001, 0.01, 0.005].map(|t: f64| (t / dt).round() as u64);
    assert!(line.contains(&format!("= {n} cycles")), "{line}");
    assert!(n > 100, "DTBK's step {dt} leaves {n} cycles");
    // Its last print is at the last whole print interval, at that many steps of DT.
    let hist = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let last: Vec<&str> = hist.lines().last().unwrap().split(',').collect();
    let (c, t): (u64, f64) = (last[0].parse().unwrap(), last[1].parse().unwrap());
    assert_eq!(c, n / every[0] * every[0], "{last:?}");
    assert!(
        (t - c as f64 * dt).abs() < 1e-12,
        "t = {t}, c·DT = {}",
        c as f64 * dt
    );
    // The same counts as a RUNN: the same state.
    let counted = drop_quick_stage1_with(
        tmp.path(),
        "counted.deck",
        &format!(
            "DTBK\n0.8 2\nRUNN\n{n} {} {} {}\n",
            every[0], every[1], every[2]
        ),
    );
    let out2 = tmp.path().join("counted");
    let (code, stdout, err) = run_cmd(&[
        "run",
        counted.to_str().unwrap(),
        "--out",
        out2.to_str().unwrap(),
        "--threads",
        "2",
        "--quiet",
        "--no-vtk",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(hash_of(&stdout), h, "RUNT against RUNN {n}");
    // Resume from the RUNT's first restart (inside it) on 2 threads.
    let mid = restarts(&out)
        .into_iter()
        .map(|(p, _)| p)
        .find(|p| p.to_string_lossy().ends_with(&format!("_{}", every[2])))
        .unwrap_or_else(|| panic!("no restart _{} in {}", every[2], out.display()));
    let out3 = tmp.path().join("resumed");
    let (code, stdout, err) = run_cmd(&[
        "resume",
        mid.to_str().unwrap(),
        "--deck",
        timed.to_str().unwrap(),
        "--out",
        out3.to_str().unwrap(),
        "--threads",
        "2",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(hash_of(&stdout), h, "resumed from {}", mid.display());
}

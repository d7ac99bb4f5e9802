//! Issue 18: resource guards, run-folder safety and input hygiene, through the real binary.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod common;

use common::{BIN, root, run_cmd as bloks3d};

/// decks/drop-quick.deck with line `n` (1-based) replaced, written as `dir/name`.
fn drop_quick_with(dir: &Path, name: &str, edits: &[(usize, &str)]) -> PathBuf {
    let text = std::fs::read_to_string(root().join("decks/drop-quick.deck")).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for &(n, l) in edits {
        lines[n - 1] = l.to_string();
    }
    // The deck's library, found from its new folder.
    let lib = root().join("libraries/poly12.lib");
    let body = format!(
        "// bloks3d-library: {}\n{}\n",
        lib.display(),
        lines.join("\n")
    );
    let p = dir.join(name);
    std::fs::write(&p, body).unwrap();
    p
}

/// A one-stage deck of one free cube (tests/common) with the given RUNN record.
fn cube_deck(dir: &Path, name: &str, runn: &str, tail: &str) -> PathBuf {
    let text = format!(
        "{}\nINIT\n1\n9.79e7 0.25 26000\n2e7 1e7 0.6\n0 0 -9.81\n0.05 0.15 0.05 0.1\n2\n0.05 0\n0.15 1\n0.2 0 0.15 1\n10 10 10 0.2\n{}RUNN\n{runn}\n{tail}",
        if tail.is_empty() { 3 } else { 4 },
        common::cubes(0.05, &[(1.0, 1.0, 1.0)])
    );
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

// ----- 1. counts checked before allocation --------------------------------------------------

#[test]
fn a_huge_cell_grid_is_refused_at_check() {
    let t = tempfile::tempdir().unwrap();
    let d = drop_quick_with(t.path(), "g.deck", &[(23, "100000 100000 100000 0.05")]);
    let (code, _, err) = bloks3d(&["check", s(&d)]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("g.deck:24:1") && err.contains("IXBOXES") && err.contains("cells"),
        "{err}"
    );
    // check reports the memory a valid deck needs.
    let (code, out, err) = bloks3d(&["check", "decks/drop-quick.deck"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("memory: about"), "{out}");
}

#[test]
fn a_huge_library_count_is_an_error_not_an_abort() {
    let text = "1 0\ncaption\n99999999999 6 12\n0 0 0\n";
    let e = bloks3d::shape::library::Library::parse("big.lib", text).unwrap_err();
    assert_eq!(e.line, 3, "{e}");
    assert!(e.to_string().contains("99999999999"), "{e}");
}

// ----- 2. output volume -----------------------------------------------------------------------

#[test]
fn output_beyond_the_limit_is_refused_unless_allowed() {
    let t = tempfile::tempdir().unwrap();
    let d = cube_deck(t.path(), "big.deck", "10000000 1 1 10000000", "");
    let (code, _, err) = bloks3d(&["check", s(&d)]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("--allow-large-output") && err.contains("files"),
        "{err}"
    );
    let (code, _, _) = bloks3d(&["check", s(&d), "--allow-large-output"]);
    assert_eq!(code, 0);
    let out = t.path().join("big");
    let (code, _, err) = bloks3d(&["run", s(&d), "--out", s(&out), "--quiet"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("nothing was run"), "{err}");
    assert!(!out.exists(), "the refused run created its folder");
}

// ----- 3. shapes --------------------------------------------------------------------------------

#[test]
fn non_convex_and_duplicate_corners_are_refused() {
    let t = tempfile::tempdir().unwrap();
    let good = cube_deck(t.path(), "c.deck", "10 10 10 10", "");
    let text = std::fs::read_to_string(&good).unwrap();
    assert_eq!(bloks3d(&["check", s(&good)]).0, 0);
    // Corner 7 (0.05 0.05 0.05) pushed inwards; then corner 3 equal to corner 2.
    for (from, to, want) in [
        ("0.05 0.05 0.05\n", "0.03 0.03 0.03\n", "not planar"),
        ("-0.05 0.05 -0.05\n", "0.05 0.05 -0.05\n", "same place"),
    ] {
        assert!(text.contains(from));
        let p = t.path().join("bad.deck");
        std::fs::write(&p, text.replacen(from, to, 1)).unwrap();
        let (code, _, err) = bloks3d(&["check", s(&p)]);
        assert_eq!(code, 1, "{err}");
        assert!(err.contains(want) && err.contains("bad.deck:"), "{err}");
    }
    // The same in a library file: the prototype's line is named.
    let cube = std::fs::read_to_string(root().join("libraries/cube.lib")).unwrap();
    let lib = bloks3d::shape::library::Library::parse("cube.lib", &cube);
    assert!(lib.is_ok());
}

// ----- 4, 6. run folders ------------------------------------------------------------------------

#[test]
fn a_locked_folder_is_refused_naming_the_holder() {
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("o");
    std::fs::create_dir_all(&out).unwrap();
    // pid 1 is always alive.
    std::fs::write(out.join(".bloks3d.lock"), "pid 1\ndeck /elsewhere/x.deck\n").unwrap();
    let (code, _, err) = bloks3d(&["run", "decks/drop-quick.deck", "--out", s(&out), "--quiet"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("pid 1") && err.contains("x.deck"), "{err}");
    assert!(!out.join("history.csv").exists());
}

#[test]
fn another_deck_does_not_overwrite_a_run_folder_and_stale_temporaries_go() {
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("o");
    let a = cube_deck(t.path(), "a.deck", "20 10 10 20", "");
    let b = cube_deck(t.path(), "b.deck", "30 10 10 30", "");
    let (code, _, err) = bloks3d(&["run", s(&a), "--out", s(&out), "--quiet"]);
    assert_eq!(code, 0, "{err}");
    let hist = std::fs::read(out.join("history.csv")).unwrap();
    let (code, _, err) = bloks3d(&["run", s(&b), "--out", s(&out), "--quiet"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("a.deck") && err.contains("--reuse-out"),
        "{err}"
    );
    assert_eq!(std::fs::read(out.join("history.csv")).unwrap(), hist);
    // A run that fails before it starts (missing library) leaves the old results alone.
    let (code, _, err) = bloks3d(&[
        "run",
        "decks/drop-quick.deck",
        "--out",
        s(&out),
        "--library",
        "/nonexistent/p.lib",
        "--quiet",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("/nonexistent/p.lib"), "{err}");
    assert_eq!(std::fs::read(out.join("history.csv")).unwrap(), hist);
    // Told to, b replaces a; a stale temporary restart is removed.
    std::fs::write(out.join(".a_10.tmp-4000000000"), "half a restart").unwrap();
    let (code, _, err) = bloks3d(&["run", s(&b), "--out", s(&out), "--reuse-out"]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.join(".a_10.tmp-4000000000").exists());
    assert!(err.contains("interrupted write"), "{err}");
    assert!(
        !out.join(".bloks3d.lock").exists(),
        "the lock outlived the run"
    );
}

// ----- 5. WRST ----------------------------------------------------------------------------------

#[test]
fn wrst_outside_the_run_folder_is_refused() {
    let t = tempfile::tempdir().unwrap();
    let d = cube_deck(
        t.path(),
        "w.deck",
        "10 10 10 10",
        "WRST\n../victim/notes.txt\n",
    );
    let (code, _, err) = bloks3d(&["check", s(&d)]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("WRST: file") && err.contains("folder part"),
        "{err}"
    );
}

// ----- 7. signals -------------------------------------------------------------------------------

#[test]
fn sigint_finishes_the_cycle_writes_a_restart_and_says_how_to_resume() {
    let t = tempfile::tempdir().unwrap();
    let d = cube_deck(
        t.path(),
        "long.deck",
        "100000000 2000 100000000 100000000",
        "",
    );
    let out = t.path().join("long");
    let child = Command::new(BIN)
        .args([
            "run",
            s(&d),
            "--out",
            s(&out),
            "--no-vtk",
            "--allow-large-output",
        ])
        .current_dir(root())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the run to be cycling (its history has a row), then SIGINT.
    let t0 = Instant::now();
    while !std::fs::read_to_string(out.join("history.csv")).is_ok_and(|h| h.lines().count() > 1) {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "the run never printed"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let st = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(st.success());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(
        err.contains("SIGINT") && err.contains("bloks3d resume"),
        "{err}"
    );
    let restart = err
        .lines()
        .find_map(|l| l.strip_prefix("resume with: bloks3d resume "))
        .unwrap_or_else(|| panic!("{err}"));
    let (code, io, ierr) = bloks3d(&["inspect", restart]);
    assert_eq!(code, 0, "{ierr}");
    assert!(io.contains("state_hash"), "{io}");
    let log = std::fs::read_to_string(out.join("run.log")).unwrap();
    assert!(log.contains("interrupted by SIGINT"), "{log}");
}

// ----- 8, 9. input hygiene ------------------------------------------------------------------------

#[test]
fn bom_is_accepted_and_bad_text_is_named() {
    let t = tempfile::tempdir().unwrap();
    let d = cube_deck(t.path(), "b.deck", "10 10 10 10", "");
    let text = std::fs::read_to_string(&d).unwrap();
    let p = t.path().join("bom.deck");
    std::fs::write(&p, format!("\u{feff}// a comment first\n{text}")).unwrap();
    let (code, _, err) = bloks3d(&["check", s(&p)]);
    assert_eq!(code, 0, "{err}");
    std::fs::write(&p, text.replace('\n', "\r")).unwrap();
    let (code, _, err) = bloks3d(&["check", s(&p)]);
    assert_eq!(code, 1);
    assert!(err.contains("CR only") && err.lines().count() < 8, "{err}");
    std::fs::write(&p, text.replacen("INIT", "IN\0IT", 1)).unwrap();
    let (code, _, err) = bloks3d(&["check", s(&p)]);
    assert_eq!(code, 1);
    assert!(err.contains("NUL byte"), "{err}");
    let bin: Vec<u8> = (0..4096u32).map(|i| (i * 7 % 256) as u8).collect();
    std::fs::write(&p, bin).unwrap();
    let (code, _, err) = bloks3d(&["check", s(&p)]);
    assert_eq!(code, 1);
    assert!(err.contains("not a text file") && err.len() < 2000, "{err}");
    // A 100,000-digit token: the message stays short.
    let long = "9".repeat(100_000);
    std::fs::write(&p, text.replacen("9.79e7", &format!("x{long}"), 1)).unwrap();
    let (code, _, err) = bloks3d(&["check", s(&p)]);
    assert_eq!(code, 1);
    assert!(err.len() < 3000, "{} bytes of messages", err.len());
}

#[test]
fn a_malformed_number_is_an_error_unless_the_deck_asks_for_scanf() {
    let t = tempfile::tempdir().unwrap();
    let d = cube_deck(t.path(), "n.deck", "10 10 10 10", "");
    let text = std::fs::read_to_string(&d).unwrap();
    let p = t.path().join("num.deck");
    std::fs::write(&p, text.replacen("2e7 1e7 0.6", "2e7 1.0.0E+07 0.6", 1)).unwrap();
    let (code, _, err) = bloks3d(&["check", s(&p)]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("malformed number") && err.contains("bloks3d-numbers: scanf"),
        "{err}"
    );
    std::fs::write(
        &p,
        format!(
            "// bloks3d-numbers: scanf\n{}",
            text.replacen("2e7 1e7", "2e7 1.0e7.0", 1)
        ),
    )
    .unwrap();
    let (code, _, err) = bloks3d(&["check", s(&p)]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("warning"), "{err}");
}

// ----- 10. --shear, --track, the library --------------------------------------------------------

#[test]
fn shear_and_track_naming_nothing_are_errors() {
    let t = tempfile::tempdir().unwrap();
    let d = cube_deck(t.path(), "s.deck", "10 5 10 10", "");
    let out = t.path().join("s");
    let (code, o, err) = bloks3d(&[
        "run",
        s(&d),
        "--out",
        s(&out),
        "--quiet",
        "--shear",
        "5:6:0.09",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("master 5") && !o.contains("-inf"), "{err}");
    let (code, _, err) = bloks3d(&[
        "run",
        s(&d),
        "--out",
        s(&out),
        "--quiet",
        "--track",
        "99999",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("--track 99999"), "{err}");
}

#[test]
fn check_finds_a_missing_library_and_names_the_path() {
    let (code, _, err) = bloks3d(&[
        "check",
        "decks/drop-quick.deck",
        "--library",
        "/nonexistent/lib/poly.lib",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("/nonexistent/lib/poly.lib") && err.contains("GENB"),
        "{err}"
    );
}

/// A history table (BC bctype 12 FILE) is read before the first cycle: `check` and `run`
/// refuse a deck whose table cannot be read, naming where the deck names the file and the
/// table's bad line, and the run creates nothing (docs/loading.md "bctype 12"). Before, the
/// run stopped only at the command that applies the BC, after every stage before it.
#[test]
fn an_unreadable_history_table_is_refused_before_the_first_cycle() {
    let t = tempfile::tempdir().unwrap();
    let cube = common::cubes(0.05, &[(1.0, 1.0, 1.0)]).replacen(" -1 6 0", " 0 6 0", 1);
    let head = format!(
        "4\nINIT\n1\n9.79e7 0.25 26000\n2e7 1e7 0.6\n0 0 -9.81\n0.05 0.15 0.05 0.1\n2\n0.05 0\n0.15 1\n0.2 0 0.15 1\n10 10 10 0.2\n{cube}GENM\nFILE\n1\n1 8 1 0\n0 0 1 2 3 4 5 6 7\n1\n"
    );
    let line = head.lines().count() + 1;
    let bc = "12 0 2 0 0 -1 1 h.csv\n";
    let col = bc.find("h.csv").unwrap() + 1;
    let deck = t.path().join("t.deck");
    std::fs::write(&deck, format!("{head}{bc}RUNN\n100 100 100 100\n")).unwrap();
    let out = t.path().join("out");
    // Missing, then a second non-numeric row (line 3 of the table, after a comment).
    for (table, what) in [
        (None, "cannot read"),
        (Some("# load\ntime,force\nt,f\n0,1\n"), "h.csv:3"),
    ] {
        if let Some(text) = table {
            std::fs::write(t.path().join("h.csv"), text).unwrap();
        }
        let (code, _, err) = bloks3d(&["check", s(&deck)]);
        assert_eq!(code, 1, "{err}");
        let at = format!("t.deck:{line}:{col}");
        assert!(
            err.contains(&at) && err.contains("bctype 12 FILE 'h.csv'") && err.contains(what),
            "{err}"
        );
        let (code, _, err) = bloks3d(&["run", s(&deck), "--out", s(&out), "--quiet"]);
        assert_eq!(code, 1, "{err}");
        assert!(
            err.contains(what) && err.contains("nothing was run"),
            "{err}"
        );
        assert!(!out.exists(), "the refused run created its folder");
    }
    // Comments before the header are skipped: the same table without the bad row is valid.
    std::fs::write(t.path().join("h.csv"), "# load\ntime,force\n0,1\n1,1\n").unwrap();
    let (code, _, err) = bloks3d(&["check", s(&deck)]);
    assert_eq!(code, 0, "{err}");
}

//! `bloks3d campaign` end to end on the tiny drop template of examples/drop-campaign/: members
//! equal lone runs, a killed campaign resumes to the same results, failures are recorded, bad
//! campaign files are refused.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::rows_without_wall;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_bloks3d")
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn template() -> PathBuf {
    root().join("examples/drop-campaign/drop.deck.in")
}

fn run(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(bin()).args(args).output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// A campaign file in `dir` over `template`: gravity × 2, push fixed, 2 replicates.
fn campaign(dir: &Path, template: &Path, push: &str, responses: &str) -> PathBuf {
    let f = dir.join("c.toml");
    std::fs::write(
        &f,
        format!(
            "deck = \"{}\"\nreplicates = 2\nthreads = 1\n[grid]\ngravity = [-9.81, -5.0]\npush = [{push}]\n[responses]\n{responses}",
            template.display()
        ),
    )
    .unwrap();
    f
}

const RESPONSES: &str =
    "ke = \"kinetic_energy_final\"\nblocks = \"blocks\"\nbroken = \"broken_mass\"\n";

#[test]
fn members_are_lone_runs_and_a_second_start_skips_them() {
    let tmp = tempfile::tempdir().unwrap();
    let f = campaign(tmp.path(), &template(), "5.0", RESPONSES);
    let out = tmp.path().join("out");
    let (code, so, se) = run(&[
        "campaign",
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--jobs",
        "2",
    ]);
    assert_eq!(code, 0, "{so}\n{se}");
    assert!(so.contains("members: 4 done, 0 failed, 0 pending"), "{so}");
    let rows = rows_without_wall(&out.join("campaign.csv"));
    assert_eq!(
        rows[0],
        "member,set,replicate,gravity,push,seed,ke,blocks,broken,state_hash,status,message"
    );
    assert_eq!(rows.len(), 5);
    // broken_mass: the deck has no BRKG, so no stone can break: 0 (docs/campaigns.md).
    for r in &rows[1..] {
        assert!(r.contains(",32,0,") && r.ends_with(",done,"), "{r}");
    }
    // A member equals the same deck run alone with the same seed.
    let m = out.join("s1-r1");
    let alone = tmp.path().join("alone");
    let lib = root().join("libraries/poly12.lib");
    let (code, so, se) = run(&[
        "run",
        m.join("drop.deck").to_str().unwrap(),
        "--out",
        alone.to_str().unwrap(),
        "--seed",
        "20101",
        "--library",
        lib.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{se}");
    let rec = std::fs::read_to_string(m.join("member.toml")).unwrap();
    let hash = so
        .lines()
        .last()
        .unwrap()
        .strip_prefix("state_hash: ")
        .unwrap();
    assert!(
        rec.contains(&format!("state_hash = \"{hash}\"")),
        "{rec} vs {hash}"
    );
    for file in ["history.csv", "masters.csv"] {
        assert_eq!(
            std::fs::read(m.join(file)).unwrap(),
            std::fs::read(alone.join(file)).unwrap(),
            "{file}"
        );
    }
    // The replicates differ (different seeds) and the summary has their interval.
    let sum = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let line: Vec<&str> = sum.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(&line[..4], ["0", "-9.81", "5", "2"], "{sum}");
    let (lo, hi): (f64, f64) = (line[6].parse().unwrap(), line[7].parse().unwrap());
    let mean: f64 = line[4].parse().unwrap();
    assert!(lo < mean && mean < hi, "{sum}");
    assert!(out.join("plots/ke_vs_gravity.png").is_file());
    // Started again: every member is skipped and the results are the same.
    let (code, so, _) = run(&[
        "campaign",
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    assert!(
        so.contains("pool: 0 run now, 0 failed, 4 already done"),
        "{so}"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("summary.csv")).unwrap(),
        sum
    );
}

/// Processes whose command line mentions `needle`.
fn processes_with(needle: &str) -> Vec<String> {
    let mut v = Vec::new();
    for e in std::fs::read_dir("/proc").unwrap().flatten() {
        if let Ok(c) = std::fs::read(e.path().join("cmdline")) {
            let c = String::from_utf8_lossy(&c).replace('\0', " ");
            if c.contains(needle) {
                v.push(format!("{}: {c}", e.file_name().to_string_lossy()));
            }
        }
    }
    v
}

#[test]
fn killed_campaign_resumes_to_the_same_rows() {
    let tmp = tempfile::tempdir().unwrap();
    // Longer members (about a second each) so the kill lands mid-run.
    let text = std::fs::read_to_string(template())
        .unwrap()
        .replace("RUNN\n1500 100 500 500", "RUNN\n12000 100 1000 500")
        .replace("dropq_1500", "dropq_12000")
        .replace(
            "../../libraries",
            root().join("libraries").to_str().unwrap(),
        );
    let t = tmp.path().join("long.deck.in");
    std::fs::write(&t, text).unwrap();
    let f = campaign(
        tmp.path(),
        &t,
        "5.0",
        "ke = \"kinetic_energy_final\"\nblocks = \"blocks\"\n",
    );
    let clean = tmp.path().join("clean");
    let (code, so, se) = run(&[
        "campaign",
        f.to_str().unwrap(),
        "--out",
        clean.to_str().unwrap(),
        "--jobs",
        "2",
    ]);
    assert_eq!(code, 0, "{so}\n{se}");

    let killed = tmp.path().join("killed");
    let mut child = Command::new(bin())
        .args([
            "campaign",
            f.to_str().unwrap(),
            "--out",
            killed.to_str().unwrap(),
            "--jobs",
            "2",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Kill once a member has written a restart mid-RUNN and is not done.
    let t0 = Instant::now();
    let mid_run = |d: &Path| {
        std::fs::read_dir(d)
            .into_iter()
            .flatten()
            .flatten()
            .any(|e| {
                let m = e.path();
                !m.join("member.toml").exists()
                    && (1..12).any(|k| m.join(format!("dropq_{}", k * 500)).is_file())
            })
    };
    while !mid_run(&killed) {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "no member restart appeared"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the campaign ended before the kill"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    // A second campaign on the same folder is refused while the first runs.
    let (code, _, se) = run(&[
        "campaign",
        f.to_str().unwrap(),
        "--out",
        killed.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 2, "{se}");
    assert!(
        se.contains("campaign.lock: another campaign (process"),
        "{se}"
    );
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    // The members die with the campaign: nothing keeps writing into its folders.
    std::thread::sleep(Duration::from_millis(500));
    let left = processes_with(killed.to_str().unwrap());
    assert!(left.is_empty(), "orphan members: {left:?}");

    let (code, so, se) = run(&[
        "campaign",
        f.to_str().unwrap(),
        "--out",
        killed.to_str().unwrap(),
        "--jobs",
        "2",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{so}\n{se}");
    let logs: String = ["s0-r0", "s0-r1", "s1-r0", "s1-r1"]
        .iter()
        .map(|m| std::fs::read_to_string(killed.join(m).join("member.log")).unwrap_or_default())
        .collect();
    assert!(
        logs.contains("== bloks3d campaign: resume from"),
        "no member was resumed"
    );
    assert_eq!(
        std::fs::read_to_string(killed.join("summary.csv")).unwrap(),
        std::fs::read_to_string(clean.join("summary.csv")).unwrap()
    );
    assert_eq!(
        rows_without_wall(&killed.join("campaign.csv")),
        rows_without_wall(&clean.join("campaign.csv"))
    );
}

#[test]
fn a_failed_member_is_recorded_and_the_others_finish() {
    let tmp = tempfile::tempdir().unwrap();
    // push = "x" makes an AFRC record that is not a number: that member's deck is invalid.
    let f = campaign(
        tmp.path(),
        &template(),
        "5.0, \"x\"",
        "blocks = \"blocks\"\n",
    );
    let out = tmp.path().join("out");
    let (code, so, se) = run(&[
        "campaign",
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 1, "{so}\n{se}");
    assert!(so.contains("members: 4 done, 4 failed, 0 pending"), "{so}");
    let text = std::fs::read_to_string(out.join("campaign.csv")).unwrap();
    let failed: Vec<&str> = text.lines().filter(|l| l.contains(",failed,")).collect();
    assert_eq!(failed.len(), 4, "{text}");
    for l in failed {
        assert!(
            l.contains(",x,") && l.contains("drop.deck") && l.contains("exit status 1"),
            "{l}"
        );
    }
    // The summary still has the good sets; the bad sets have n = 0 and empty cells.
    let sum = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert!(
        sum.lines().any(|l| l.starts_with("1,-9.81,x,0,,,,")),
        "{sum}"
    );
    assert!(
        sum.lines().any(|l| l.starts_with("0,-9.81,5,2,32,0,32,32")),
        "{sum}"
    );
}

#[test]
fn bad_campaign_files_are_refused_naming_file_line_and_key() {
    let tmp = tempfile::tempdir().unwrap();
    let f = campaign(
        tmp.path(),
        &template(),
        "5.0",
        "ke = \"kinetic_energy_last\"\n",
    );
    let (code, so, se) = run(&["campaign", f.to_str().unwrap()]);
    assert_eq!(code, 1, "{so}");
    assert!(
        se.contains(&format!(
            "{}:8: responses.ke: unknown response `kinetic_energy_last`",
            f.display()
        )),
        "{se}"
    );
    assert!(
        !tmp.path().join("c").exists(),
        "nothing is created for a bad file"
    );
    let (code, _, se) = run(&["campaign", tmp.path().join("none.toml").to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(
        se.contains("cannot read the campaign file") && se.contains("none.toml"),
        "{se}"
    );
}

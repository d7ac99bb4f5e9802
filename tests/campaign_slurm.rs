//! A 4-member campaign of the tiny drop template submitted to a real single-node Slurm
//! (`.ci/slurm-up`: munged, slurmctld, slurmd as root), waited for, collected, and compared
//! row for row with a local run of the same campaign. Where the daemons cannot start, the test
//! prints a loud SKIPPED message and returns.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

mod common;
use common::rows_without_wall;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The Slurm config of a running single-node cluster, started by `.ci/slurm-up` if needed.
fn slurm_conf() -> Result<String, String> {
    let o = Command::new("bash")
        .arg(root().join(".ci/slurm-up"))
        .output()
        .map_err(|e| format!("cannot run .ci/slurm-up: {e}"))?;
    let conf = String::from_utf8_lossy(&o.stdout).trim().to_string();
    if o.status.success() && Path::new(&conf).is_file() {
        Ok(conf)
    } else {
        Err(String::from_utf8_lossy(&o.stderr).trim().to_string())
    }
}

#[test]
fn slurm_array_matches_a_local_run() {
    let conf = match slurm_conf() {
        Ok(c) => c,
        Err(why) => {
            eprintln!(
                "\n*** SKIPPED slurm_array_matches_a_local_run: no single-node Slurm here ({why}).\n\
                 *** Run .ci/slurm-up --install as root to set one up. ***\n"
            );
            return;
        }
    };
    let tmp = tempfile::tempdir().unwrap();
    let f = tmp.path().join("c.toml");
    std::fs::write(
        &f,
        format!(
            "deck = \"{}\"\nreplicates = 2\n[grid]\ngravity = [-9.81, -5.0]\npush = [5.0]\n\
             [responses]\nke = \"kinetic_energy_final\"\nblocks = \"blocks\"\n\
             voids = \"air_voids(0.25, 0.25, 0.1, 0.55, 0.55, 0.2)\"\n[slurm]\ntime = \"00:05:00\"\n",
            root().join("examples/drop-campaign/drop.deck.in").display()
        ),
    )
    .unwrap();
    let bin = env!("CARGO_BIN_EXE_bloks3d");
    let out = tmp.path().join("cluster");
    let mut child = Command::new(bin)
        .args([
            "campaign",
            f.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--slurm",
        ])
        .env("SLURM_CONF", &conf)
        .output()
        .unwrap();
    let so = String::from_utf8_lossy(&child.stdout).into_owned();
    assert!(
        child.status.success(),
        "{so}{}",
        String::from_utf8_lossy(&child.stderr)
    );
    assert!(so.contains("(4 tasks)"), "{so}");
    let job = so
        .lines()
        .find_map(|l| l.strip_prefix("submitted: job "))
        .unwrap_or_else(|| panic!("no job id: {so}"))
        .trim()
        .to_string();
    let script = std::fs::read_to_string(out.join("slurm/campaign.sbatch")).unwrap();
    assert!(
        script.contains("#SBATCH --array=0-3\n") && script.contains("#SBATCH --cpus-per-task=1\n")
    );
    assert!(script.contains("#SBATCH --time=00:05:00\n"), "{script}");
    // Wait for the array to leave the queue.
    let t0 = Instant::now();
    loop {
        let q = Command::new("squeue")
            .args(["-h", "-j", &job, "-o", "%i %T"])
            .env("SLURM_CONF", &conf)
            .output()
            .unwrap();
        if !q.status.success() || q.stdout.iter().all(u8::is_ascii_whitespace) {
            break;
        }
        if t0.elapsed() > Duration::from_secs(300) {
            let _ = Command::new("scancel")
                .arg(&job)
                .env("SLURM_CONF", &conf)
                .status();
            panic!(
                "job {job} still queued after 300 s: {}",
                String::from_utf8_lossy(&q.stdout)
            );
        }
        std::thread::sleep(Duration::from_millis(500));
    }
    child = Command::new(bin)
        .args(["campaign", "collect", out.to_str().unwrap()])
        .output()
        .unwrap();
    let so = String::from_utf8_lossy(&child.stdout).into_owned();
    let logs: Vec<String> = (0..4)
        .map(|k| {
            std::fs::read_to_string(out.join(format!("slurm/{job}_{k}.out"))).unwrap_or_default()
        })
        .collect();
    assert!(child.status.success(), "{so}\narray task outputs: {logs:?}");
    assert!(so.contains("members: 4 done, 0 failed, 0 pending"), "{so}");
    assert!(logs.iter().all(|l| l.contains(": done")), "{logs:?}");

    let local = tmp.path().join("local");
    let o = Command::new(bin)
        .args([
            "campaign",
            f.to_str().unwrap(),
            "--out",
            local.to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stdout));
    assert_eq!(
        rows_without_wall(&out.join("campaign.csv")),
        rows_without_wall(&local.join("campaign.csv"))
    );
    assert_eq!(
        std::fs::read_to_string(out.join("summary.csv")).unwrap(),
        std::fs::read_to_string(local.join("summary.csv")).unwrap()
    );
}

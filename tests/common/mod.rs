//! What the integration tests share (`mod common;`): the binary, the repository root, running
//! a `bloks3d` subcommand, and deck fixtures. Each test file uses only part of it.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::Command;

/// The `bloks3d` binary under test.
pub const BIN: &str = env!("CARGO_BIN_EXE_bloks3d");

/// The repository root (decks, libraries and goldens are found from here).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs `bloks3d ARGS` in the repository root: (exit code, stdout, stderr).
pub fn run_cmd(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(BIN)
        .args(args)
        .current_dir(root())
        .output()
        .expect("spawn bloks3d");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// The `state_hash:` value a run or inspect printed.
pub fn hash_of(stdout: &str) -> String {
    stdout
        .lines()
        .find_map(|l| l.strip_prefix("state_hash: "))
        .unwrap_or_else(|| panic!("no state_hash line in {stdout:?}"))
        .to_string()
}

/// GENB FILE text for free cubes of half-size `h` at the given centroids (cube.lib topology).
pub fn cubes(h: f64, at: &[(f64, f64, f64)]) -> String {
    let mut s = format!("GENB\nFILE\n{}\n", at.len());
    for &(x, y, z) in at {
        s += "2 0 8 -1 6 0\n";
        s += &format!("{x} {y} {z}\n");
        for (sx, sy, sz) in [
            (-1, -1, -1),
            (1, -1, -1),
            (1, 1, -1),
            (-1, 1, -1),
            (-1, -1, 1),
            (1, -1, 1),
            (1, 1, 1),
            (-1, 1, 1),
        ] {
            s += &format!("{} {} {}\n", sx as f64 * h, sy as f64 * h, sz as f64 * h);
        }
        s += "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 3 7 6 2\n4 0 4 7 3\n4 1 2 6 5\n";
        s += "3 1 3 4\n3 0 2 5\n3 1 3 6\n3 0 2 7\n3 0 5 7\n3 1 4 6\n3 2 5 7\n3 3 4 6\n";
    }
    s
}

/// campaign.csv without its wall-time column (the one value that is not deterministic).
pub fn rows_without_wall(csv: &std::path::Path) -> Vec<String> {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let mut header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let w = header.iter().position(|h| *h == "wall_s").unwrap();
    header.remove(w);
    std::iter::once(header.join(","))
        .chain(lines.map(|l| {
            let mut c: Vec<&str> = l.split(',').collect();
            c.remove(w);
            c.join(",")
        }))
        .collect()
}

/// Plans the campaign `file` (a path under the repository root) with `--slurm --dry-run` into
/// `out` and returns each member's deck file and library, in plan order; asserts that planning
/// succeeds.
pub fn planned_members(file: &str, out: &std::path::Path) -> Vec<(PathBuf, String)> {
    let path = root().join(file);
    let (code, stdout, stderr) = run_cmd(&[
        "campaign",
        &path.to_string_lossy(),
        "--slurm",
        "--dry-run",
        "--out",
        &out.to_string_lossy(),
    ]);
    assert_eq!(code, 0, "{file}: {stdout}{stderr}");
    let plan: toml::Table = std::fs::read_to_string(out.join("campaign-plan.toml"))
        .unwrap()
        .parse()
        .unwrap();
    let deck = plan["deck_name"].as_str().unwrap();
    plan["members"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| {
            let id = m["id"].as_str().unwrap();
            (
                out.join(id).join(deck),
                m["library"].as_str().unwrap().to_string(),
            )
        })
        .collect()
}

/// One run of [`run_decks_in_pairs`]: a label for its messages, the deck, the output folder and
/// the arguments after `--out OUT`.
pub struct DeckRun {
    pub label: String,
    pub deck: PathBuf,
    pub out: PathBuf,
    pub args: Vec<String>,
}

/// Runs `bloks3d run DECK --out OUT ARGS…` for each run, two at a time (CI's two cores), in
/// order, and asserts that each succeeds, naming its label and printing its output otherwise.
pub fn run_decks_in_pairs(runs: &[DeckRun]) {
    for pair in runs.chunks(2) {
        let children: Vec<_> = pair
            .iter()
            .map(|r| {
                let child = Command::new(BIN)
                    .arg("run")
                    .arg(&r.deck)
                    .arg("--out")
                    .arg(&r.out)
                    .args(&r.args)
                    .stdout(std::process::Stdio::piped())
                    .stderr(std::process::Stdio::piped())
                    .spawn()
                    .expect("start bloks3d");
                (r, child)
            })
            .collect();
        for (r, child) in children {
            let o = child.wait_with_output().unwrap();
            assert!(
                o.status.success(),
                "{}: exit {:?}\n{}\n{}",
                r.label,
                o.status,
                String::from_utf8_lossy(&o.stdout),
                String::from_utf8_lossy(&o.stderr)
            );
        }
    }
}

/// A campaign response (`Response::parse` syntax, docs/campaigns.md) read from a run's output
/// folder; panics naming the spec and the folder when it cannot be read.
pub fn response(spec: &str, out: &std::path::Path) -> f64 {
    bloks3d::campaign::responses::Response::parse(spec)
        .unwrap()
        .extract(out)
        .unwrap_or_else(|e| panic!("{spec}: {}: {e}", out.display()))
}

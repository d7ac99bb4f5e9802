//! Issue 18 point 12: the README's two commands share one build. Its run command and its test
//! command use the same Cargo profile, CI runs the README's test command, and the test build
//! compiles no dependency of the run build again (the dev-dependencies switch on no feature of
//! a shared dependency that the run build lacks).

use std::collections::BTreeMap;
use std::process::Command;

mod common;

use common::root;

/// The README's first `sh` block: its command lines, comments cut off.
fn readme_commands() -> Vec<String> {
    let text = std::fs::read_to_string(root().join("README.md")).unwrap();
    let block = text
        .split("```sh\n")
        .nth(1)
        .and_then(|b| b.split("```").next())
        .expect("README has a ```sh block");
    block
        .lines()
        .map(|l| l.split('#').next().unwrap_or("").trim().to_string())
        .filter(|l| !l.is_empty())
        .collect()
}

#[test]
fn readme_commands_share_a_profile_and_ci_runs_the_readme_test_command() {
    let cmds = readme_commands();
    let run = cmds
        .iter()
        .find(|c| c.starts_with("cargo run"))
        .expect("a run command");
    let test = cmds
        .iter()
        .find(|c| c.starts_with("cargo test"))
        .expect("a test command");
    assert!(
        run.contains("--release") == test.contains("--release"),
        "the run command `{run}` and the test command `{test}` build in different profiles"
    );
    let ci = std::fs::read_to_string(root().join(".ci/run")).unwrap();
    let last = ci
        .lines()
        .map(str::trim)
        .rfind(|l| !l.is_empty() && !l.starts_with('#'))
        .unwrap();
    assert_eq!(last, test, "CI's last command is the README's test command");
}

/// `cargo tree` of the build (`-e no-dev`: what `cargo run` compiles) or of the test build:
/// each package with its features.
fn features(no_dev: bool) -> BTreeMap<String, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut c = Command::new(cargo);
    c.current_dir(root())
        .args(["tree", "--offline", "--prefix", "none", "-f", "{p}|{f}"]);
    if no_dev {
        c.args(["-e", "no-dev"]);
    }
    let o = c.output().expect("cargo tree runs");
    assert!(
        o.status.success(),
        "cargo tree: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout)
        .lines()
        .filter_map(|l| {
            let (p, f) = l.split_once('|')?;
            let f = f.trim_end_matches(" (*)").trim().to_string();
            Some((p.trim().to_string(), f))
        })
        .collect()
}

#[test]
fn the_test_build_switches_on_no_feature_of_a_shared_dependency() {
    let run = features(true);
    let test = features(false);
    let differ: Vec<String> = run
        .iter()
        .filter(|(p, _)| !p.starts_with("bloks3d "))
        .filter_map(|(p, f)| {
            let t = test.get(p)?;
            (t != f).then(|| format!("{p}: run [{f}], test [{t}]"))
        })
        .collect();
    assert!(
        differ.is_empty(),
        "these dependencies would be compiled twice (pin the features in Cargo.toml): {differ:#?}"
    );
}

//! The tie lateral pull-out of thesis §6.3 (decks/gen-tiepush.py), as a user runs it. On a rigid
//! bed (`decks/tiepush-rigid-bed-*.deck`) the reaction the measure reads
//! (`lateral_resistance(axis=+y)`, the largest −fy_mean while pushed) must be Coulomb's μN:
//! Eq. 2.10's cap Fs ≤ Fn·tan φ with the original's slipping shear dashpot on top (at most 1%,
//! engine.md §4.7), N the tie's weight plus its vertical load; and the vertical reaction must
//! carry N. On ballast: the textured tie against the smooth one (ten pairs, the direction of the
//! means), and the endless tie before against after tamping (one bed per library).

use bloks3d::campaign::responses::Response;
use bloks3d::stats::regression::t_quantile;
use std::path::Path;
use std::process::Command;

mod common;

/// tan 35°, the deck's tie–ballast friction.
const MU: f64 = 0.7002;
/// The decks' vertical load on the tie (N).
const LOAD: f64 = 475.0;
/// The tie's unit weight (N/m³, INIT material 2).
const GAMMA: f64 = 24000.0;

/// Runs `bloks3d ARGS` and asserts that it succeeds, naming `label` and its output otherwise.
fn bloks3d<S: AsRef<std::ffi::OsStr>>(label: &str, args: &[S]) {
    let o = Command::new(env!("CARGO_BIN_EXE_bloks3d"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{label}: {}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

fn value(spec: &str, out: &Path) -> f64 {
    Response::parse(spec)
        .unwrap()
        .extract(out)
        .unwrap_or_else(|e| panic!("{spec}: {}: {e}", out.display()))
}

/// Runs `decks/tiepush-rigid-bed-<kind>.deck` and returns (resistance, mean vertical reaction
/// over the push's last 40 rows, N).
fn pushed(kind: &str) -> (f64, f64) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let deck = format!(
        "{}/decks/tiepush-rigid-bed-{kind}.deck",
        env!("CARGO_MANIFEST_DIR")
    );
    let out_s = out.to_string_lossy().into_owned();
    bloks3d(
        &deck,
        &["run", &deck, "--out", &out_s, "--quiet", "--no-vtk"],
    );
    let s = value(
        "lateral_resistance(master=0, axis=+y, from_cycle=2000)",
        &out,
    );
    let text = std::fs::read_to_string(out.join("masters.csv")).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
    let (cm, cf) = (col("master"), col("fz_mean"));
    let fz: Vec<f64> = lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|r| r[cm] == "0")
        .map(|r| r[cf].parse().unwrap())
        .collect();
    let tail = &fz[fz.len() - 40..];
    (s, tail.iter().sum::<f64>() / tail.len() as f64)
}

/// The tie body (0.10 × 0.25 × 0.05 m) and, for the textured tie, 5 raised squares of
/// 0.05 × 0.05 × 0.015 m (the generator's geometry), at GAMMA.
fn weight(textured: bool) -> f64 {
    let body = 0.10 * 0.25 * 0.05;
    let squares = if textured {
        5.0 * 0.05 * 0.05 * 0.015
    } else {
        0.0
    };
    GAMMA * (body + squares)
}

#[test]
fn the_pull_out_measure_reads_coulomb_friction_on_a_rigid_bed() {
    for (kind, textured) in [("smooth", false), ("textured", true)] {
        let n = LOAD + weight(textured);
        let (s, fz) = pushed(kind);
        eprintln!(
            "{kind}: S = {s:.3} N, S/(mu N) = {:.5}, vertical {fz:.3} N against {n:.3} N",
            s / (MU * n)
        );
        assert!((fz / n - 1.0).abs() < 1e-3, "{kind}: vertical {fz} vs {n}");
        // Coulomb plus at most 1% slipping dashpot; the push's first rows add a transient of
        // a few 1e-4.
        let r = s / (MU * n);
        assert!((0.999..=1.012).contains(&r), "{kind}: S/(mu N) = {r}");
    }
}

/// Runs `examples/tie-pullout/<name>.toml` into a temporary folder and returns each member's
/// `resistance` in replicate order.
fn campaign(dir: &Path, name: &str) -> Vec<f64> {
    let out = dir.join(name);
    let file = format!(
        "{}/examples/tie-pullout/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let out_s = out.to_string_lossy().into_owned();
    bloks3d(
        &file,
        &["campaign", &file, "--jobs", "2", "--quiet", "--out", &out_s],
    );
    let text = std::fs::read_to_string(out.join("campaign.csv")).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let (cr, cs, cv) = (col("replicate"), col("status"), col("resistance"));
    let mut rows: Vec<(usize, f64)> = lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .map(|r| {
            assert_eq!(r[cs], "done", "{name}: {r:?}");
            (r[cr].parse().unwrap(), r[cv].parse().unwrap())
        })
        .collect();
    rows.sort_by_key(|r| r.0);
    rows.into_iter().map(|r| r.1).collect()
}

/// Thesis §6.3 (textured tie, Fig. 6.13): a checkerboard-textured tie resists a lateral push
/// more than a smooth one. Ten pairs (seeds 6300–6309; replicate r of both campaigns is the
/// same bed): the mean textured S exceeds the mean smooth S. The paired t-test is printed, not
/// asserted: over these ten pairs the difference is not significant at 5% (t = 1.59 against
/// t₀.₉₅(9) = 1.83), although the first five alone were (docs/experiments.md).
#[test]
fn a_textured_tie_resists_a_lateral_push_more_than_a_smooth_one() {
    let dir = tempfile::tempdir().unwrap();
    let smooth = campaign(dir.path(), "endless-smooth");
    let textured = campaign(dir.path(), "endless-textured");
    assert_eq!(smooth.len(), 10);
    assert_eq!(textured.len(), 10);
    let n = smooth.len() as f64;
    let d: Vec<f64> = textured.iter().zip(&smooth).map(|(t, s)| t - s).collect();
    let mean = d.iter().sum::<f64>() / n;
    let sd = (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let t = mean / (sd / n.sqrt());
    let crit = t_quantile(0.95, n - 1.0).unwrap();
    let (ms, mt) = (
        smooth.iter().sum::<f64>() / n,
        textured.iter().sum::<f64>() / n,
    );
    eprintln!(
        "smooth S {smooth:.0?} (mean {ms:.0} N), textured {textured:.0?} (mean {mt:.0} N), \
         ratio {:.2}; paired t = {t:.2} against {crit:.3} (thesis: 1297 and 3537 N, ratio 2.73)",
        mt / ms
    );
    assert!(mt > ms, "mean textured {mt} <= mean smooth {ms}");
}

/// Runs the tamping campaign `examples/tamping/<name>.toml` with one replicate (its first seed)
/// into `dir` and returns each library's `resistance`, in the grid's order.
fn tamping_campaign(dir: &Path, name: &str) -> Vec<(String, f64)> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/tamping");
    let text = std::fs::read_to_string(src.join(format!("{name}.toml"))).unwrap();
    assert!(text.contains("replicates = 3\n"), "{name}.toml: {text}");
    let deck_in = format!("{name}.deck.in");
    let text = text
        .replace("replicates = 3\n", "replicates = 1\n")
        .replace(
            &format!("deck = \"{deck_in}\""),
            &format!("deck = {:?}", src.join(&deck_in).to_string_lossy()),
        );
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(&file, text).unwrap();
    let out = dir.join(name);
    let (file_s, out_s) = (
        file.to_string_lossy().into_owned(),
        out.to_string_lossy().into_owned(),
    );
    bloks3d(
        &file_s,
        &[
            "campaign", &file_s, "--jobs", "2", "--quiet", "--out", &out_s,
        ],
    );
    let text = std::fs::read_to_string(out.join("campaign.csv")).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let (cl, cs, cv) = (col("lib"), col("status"), col("resistance"));
    lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .map(|r| {
            assert_eq!(r[cs], "done", "{name}: {r:?}");
            (r[cl].to_string(), r[cv].parse().unwrap())
        })
        .collect()
}

/// Thesis §6.3 (Fig. 6.12): tamping lowers the tie's lateral resistance. One bed per library
/// (seed 6300; libraries 1, AI 670, and 4, AI 390), pushed once consolidated and once after
/// the tines have squeezed and vibrated the cribs: S after < S before for both. The thesis's
/// other claim, that tamping costs angular stones more, is printed, not asserted: across 18
/// pairs of three tine designs it came out either way (docs/experiments.md).
#[test]
fn tamping_lowers_the_lateral_resistance_on_both_libraries() {
    let dir = tempfile::tempdir().unwrap();
    let before = tamping_campaign(dir.path(), "before");
    let after = tamping_campaign(dir.path(), "after");
    assert_eq!(before.len(), 2, "{before:?}");
    for ((lib, b), (lib2, a)) in before.iter().zip(&after) {
        assert_eq!(lib, lib2);
        eprintln!(
            "{lib}: S before {b:.0} N, after {a:.0} N ({:+.0}%)",
            100.0 * (a / b - 1.0)
        );
        assert!(a < b, "{lib}: after tamping {a} N, before {b} N");
    }
}

/// The pull-out and tamping campaigns (examples/tie-pullout, examples/tamping) plan members
/// whose decks `bloks3d check` finds valid with the member's library, so the campaigns that
/// are not run whole in CI (tamping: twelve runs, 8 minutes; CI runs one bed per library) still
/// start.
#[test]
fn the_pull_out_and_tamping_campaigns_plan_valid_decks() {
    let dir = tempfile::tempdir().unwrap();
    for (k, file) in [
        "examples/tie-pullout/smooth.toml",
        "examples/tie-pullout/textured.toml",
        "examples/tie-pullout/endless-smooth.toml",
        "examples/tie-pullout/endless-textured.toml",
        "examples/tamping/before.toml",
        "examples/tamping/after.toml",
    ]
    .iter()
    .enumerate()
    {
        let members = common::planned_members(file, &dir.path().join(format!("plan{k}")));
        assert!(!members.is_empty(), "{file}: no members");
        for (member, lib) in members {
            let member = member.to_string_lossy().into_owned();
            bloks3d(
                &format!("{file} {member}"),
                &["check", &member, "--library", &lib],
            );
        }
    }
}

//! Issue 15, "done when": the quick direct shear campaign (`examples/shear-campaign`: the quick
//! deck at the thesis's 158, 248 and 317 kPa, three replicates each) runs through the campaign
//! layer, and `bloks3d stats shear` prints its τ/σ at each stress, its Mohr–Coulomb envelopes
//! and the F-test of its friction angle beside the laboratory's 44° and the thesis DEM's
//! (§3.2.1, §3.2.3, Table 3.6). About 3 minutes on 2 cores (release build, nine runs of about
//! 40 s, two at a time).
//!
//! What is asserted is what must hold of any shear campaign: every member done, three runs at
//! each stress, the summary's numbers equal to an envelope fitted here from the campaign's own
//! response table, the peaks rising with the stress. How far the quick apparatus is from the
//! laboratory (τ/σ, the ring's uplift, one contact's share of the shear force) is printed, not
//! bounded: docs/shearbox.md says why these decks over-read the strength.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

mod common;

fn bloks3d(args: &[&str]) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_bloks3d"))
        .args(args)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "bloks3d {args:?}: {stdout}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    stdout
}

/// campaign.csv as one map of column to value per row.
fn table(path: &Path) -> Vec<BTreeMap<String, String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    lines
        .map(|l| {
            head.iter()
                .cloned()
                .zip(l.split(',').map(str::to_string))
                .collect()
        })
        .collect()
}

/// The number after `key` on the output line that starts with `line`.
fn number_after(out: &str, line: &str, key: &str) -> f64 {
    let l = out
        .lines()
        .find(|l| l.starts_with(line))
        .unwrap_or_else(|| panic!("no line `{line}` in\n{out}"));
    let rest = &l[l.find(key).unwrap_or_else(|| panic!("no `{key}` in `{l}`")) + key.len()..];
    rest.split_whitespace().next().unwrap().parse().unwrap()
}

#[test]
fn quick_shear_campaign_against_the_laboratory_and_the_thesis_dem() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let out_s = out.to_string_lossy().into_owned();
    let file = format!(
        "{}/examples/shear-campaign/campaign.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    bloks3d(&["campaign", &file, "--jobs", "2", "--quiet", "--out", &out_s]);
    let rows = table(&out.join("campaign.csv"));
    assert_eq!(rows.len(), 9);
    let num = |r: &BTreeMap<String, String>, k: &str| -> f64 {
        r[k].parse()
            .unwrap_or_else(|_| panic!("{k} of {}: `{}`", r["member"], r[k]))
    };
    let (mut sigma, mut tau) = (Vec::new(), Vec::new());
    let mut by_stress: BTreeMap<i64, Vec<f64>> = BTreeMap::new();
    for r in &rows {
        assert_eq!(r["status"], "done", "{r:?}");
        sigma.push(num(r, "normal") / 1e3);
        tau.push(num(r, "peak") / 1e3);
        by_stress
            .entry(num(r, "normal_stress") as i64)
            .or_default()
            .push(num(r, "peak") / 1e3);
        // The ring's uplift and the largest contact's share are reported for every run.
        assert!(num(r, "uplift").is_finite() && num(r, "share").is_finite());
        // The pressure boundary holds the plate's stress within 2% while shearing.
        let target = num(r, "normal_stress");
        assert!(
            (num(r, "normal") - target).abs() < 0.02 * target,
            "{}: {} against {target}",
            r["member"],
            num(r, "normal")
        );
    }
    let means: Vec<f64> = by_stress
        .values()
        .map(|v| {
            assert_eq!(v.len(), 3);
            v.iter().sum::<f64>() / 3.0
        })
        .collect();
    assert!(
        means.windows(2).all(|w| w[0] < w[1]),
        "mean peaks (kPa) do not rise with the normal stress: {means:?}"
    );

    let summary = bloks3d(&["stats", "shear", &out_s]);
    eprintln!("{summary}");
    assert!(summary.contains("runs: 9"), "{summary}");
    // The summary reads the members' folders; its envelope is the one fitted to the
    // campaign's own response table (peak against the mean plate stress while shearing).
    let e = bloks3d::stats::envelope::fit(&sigma, &tau, true).unwrap();
    let phi = number_after(&summary, "envelope_plate:", "phi_deg");
    assert!(
        (phi - e.phi_deg).abs() < 0.005,
        "{phi} against {}",
        e.phi_deg
    );
    let p = number_after(&summary, "ftest_plate_phi_vs_lab:", " p");
    assert!((0.0..=1.0).contains(&p));
    for line in [
        "envelope_total:",
        "ftest_total_phi_vs_lab:",
        "ftest_plate_phi_vs_thesis_dem:",
        "reference_lab: phi_deg 44",
        "reference_thesis_dem: phi_deg 45.60",
    ] {
        assert!(summary.contains(line), "no `{line}` in\n{summary}");
    }
    // Three stress rows of three runs each, between the header and the envelopes.
    let groups: Vec<&str> = summary
        .lines()
        .skip_while(|l| !l.starts_with("sigma_plate"))
        .skip(1)
        .take_while(|l| !l.starts_with("envelope"))
        .collect();
    assert_eq!(groups.len(), 3, "{summary}");
    for g in groups {
        assert_eq!(g.split_whitespace().nth(1), Some("3"), "{g}");
    }
    let over = rows.iter().filter(|r| num(r, "share") > 0.3).count();
    eprintln!("runs with more than 30% of the peak shear force on one contact: {over} of 9");
}

/// The no24 campaigns that are not run in CI (nine members of 10–30 minutes each: the CPTD one,
/// VOLC from the loading on, and VOLC with the ring free in z while shearing) plan members
/// whose decks `bloks3d check` finds valid with the member's library, so they still start;
/// the VOLC and ring-free templates differ from the no24 one only where their comments say.
#[test]
fn the_no24_campaigns_plan_valid_decks() {
    let dir = tempfile::tempdir().unwrap();
    for (k, (file, has)) in [
        ("examples/shear-campaign-no24/campaign.toml", ""),
        (
            "examples/shear-campaign-no24-volc/campaign.toml",
            "VOLC\n1\n",
        ),
        (
            "examples/shear-campaign-no24-ringfree/campaign.toml",
            "MBLK\n2\n// master 1 (upper ring): x, y held, free in z",
        ),
    ]
    .iter()
    .enumerate()
    {
        let members = common::planned_members(file, &dir.path().join(format!("plan{k}")));
        assert_eq!(members.len(), 9, "{file}");
        for (member, lib) in members {
            let text = std::fs::read_to_string(&member).unwrap();
            assert!(
                text.contains(has),
                "{file} {}: no {has:?}",
                member.display()
            );
            bloks3d(&["check", &member.to_string_lossy(), "--library", &lib]);
        }
    }
}

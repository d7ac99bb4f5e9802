//! Issue 19 point 2: ballast settlement under repeated tie loads (thesis §5.5 and §6.2) on the
//! quick settlement decks `decks/halftrack-quick-lib02-<c>.deck` (written by
//! `decks/gen-halftrack.py`; docs/experiments.md says how they are scaled) and the shape
//! campaign `examples/halftrack-shape/settle.toml`, run as a user runs them, two at a time, one
//! thread each, the first time a test needs them (about 2 minutes on 2 cores, release profile:
//! `cargo test --release --test halftrack`).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

mod common;

/// The curves run in CI: d (Fig. 5.6's least settlement, close to AREMA No. 24) and the more
/// uniform e and f (Fig. 5.6: "as it moves from d to f, the ballast produces more and more
/// settlement"). Curves a–c have too many small stones for CI; docs/experiments.md has them.
const CURVES: [char; 3] = ['d', 'e', 'f'];
const SEEDS: [u64; 2] = [19, 20];
/// The decks' static load on the tie and its pulse amplitude (N): 600 N, and 120 kN over the
/// whole tie taken over the slice (120 kN × 0.203 / 2.591; Fig. 6.3).
const STATIC: f64 = 600.0;
const PULSE: f64 = 9402.0;
/// The tie slice's weight: 0.203 × 0.203 × 0.05 m at 24 kN/m³ (INIT material 2).
const TIE_WEIGHT: f64 = 0.203 * 0.203 * 0.05 * 24000.0;
/// Its mass (kg), with the decks' g = 9.81 m/s².
const TIE_MASS: f64 = TIE_WEIGHT / 9.81;
/// One load cycle (s): a 5 Hz half-sine (0.1 s) and 0.1 s rest.
const PERIOD: f64 = 0.2;

/// The load on the tie at time t (N, down): the static load, and the half-sine pulses of
/// Fig. 6.3 from t0 on, `pulses` of them.
fn applied(t: f64, t0: f64, pulses: usize) -> f64 {
    let since = t - t0;
    let mut f = STATIC;
    if since >= 0.0 && since < pulses as f64 * PERIOD {
        let phase = since % PERIOD;
        if phase < 0.1 {
            f += PULSE * (std::f64::consts::PI * phase / 0.1).sin();
        }
    }
    f
}

struct Run {
    curve: char,
    seed: u64,
    out: PathBuf,
    /// The tie's settlement over the pulses (m), read in the rest after the last one.
    settlement: f64,
}

struct Runs {
    _dir: tempfile::TempDir,
    runs: Vec<Run>,
}

fn deck(curve: char) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("decks/halftrack-quick-lib02-{curve}.deck"))
}

/// The settlement response a deck's header names (`//   settlement(...)`): the pulses' start
/// time is the deck's, not the test's.
fn header_spec(text: &str) -> String {
    text.lines()
        .find_map(|l| l.strip_prefix("//   settlement("))
        .map(|rest| format!("settlement({rest}"))
        .expect("the deck's header names its settlement response")
}

/// Where the deck's header says the pulses start (s): "the pulses start at t = T s".
fn pulse_start(text: &str) -> f64 {
    let at = text.find("the pulses start at t = ").unwrap() + 24;
    let rest = &text[at..];
    rest[..rest.find(' ').unwrap()].parse().unwrap()
}

/// The `loads` of the settlement response read after pulse `n`, as the decks write it
/// (decks/gen-halftrack.py `reading`): from 0.02 s before the pulses to 0.05 s before the end of
/// pulse n's rest, in load cycles of 0.2 s.
fn reading(n: usize) -> f64 {
    n as f64 - 0.25 + 0.02 * 5.0
}

/// `key=value` out of a response spec.
fn spec_value(spec: &str, key: &str) -> f64 {
    let from = spec.find(&format!("{key}=")).unwrap() + key.len() + 1;
    let rest = &spec[from..];
    let end = rest.find([',', ')']).unwrap();
    rest[..end].trim().parse().unwrap()
}

fn value(spec: &str, out: &Path) -> f64 {
    common::response(spec, out)
}

fn runs() -> &'static Runs {
    static RUNS: OnceLock<Runs> = OnceLock::new();
    RUNS.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let jobs: Vec<(char, u64)> = CURVES
            .iter()
            .flat_map(|&c| SEEDS.iter().map(move |&s| (c, s)))
            .collect();
        let plan: Vec<common::DeckRun> = jobs
            .iter()
            .map(|&(c, s)| common::DeckRun {
                label: format!("curve {c} seed {s}"),
                deck: deck(c),
                out: dir.path().join(format!("{c}-{s}")),
                args: [
                    "--threads",
                    "1",
                    "--quiet",
                    "--no-vtk",
                    "--seed",
                    &s.to_string(),
                ]
                .map(String::from)
                .to_vec(),
            })
            .collect();
        common::run_decks_in_pairs(&plan);
        let mut runs = Vec::new();
        for (&(curve, seed), r) in jobs.iter().zip(&plan) {
            let spec = header_spec(&std::fs::read_to_string(deck(curve)).unwrap());
            let settlement = value(&spec, &r.out);
            eprintln!(
                "curve {curve} seed {seed}: settlement {:.2} mm",
                1000.0 * settlement
            );
            runs.push(Run {
                curve,
                seed,
                out: r.out.clone(),
                settlement,
            });
        }
        Runs { _dir: dir, runs }
    })
}

fn mean_settlement(curve: char) -> f64 {
    let s: Vec<f64> = runs()
        .runs
        .iter()
        .filter(|r| r.curve == curve)
        .map(|r| r.settlement)
        .collect();
    s.iter().sum::<f64>() / s.len() as f64
}

/// The checks every settlement run must pass, on the deck text it ran and its output folder;
/// returns the settlement after each pulse (m).
///
/// - The load is Fig. 6.3's, by the tie's momentum balance over each load cycle (Newton's second
///   law integrated): the impulse of the bed's reaction (`masters.csv` fz_mean, the mean contact
///   force over each print interval, times the interval) equals the impulse of the static load,
///   the half-sine pulse and the tie's weight, plus the tie's m·Δv, within 0.2% of the load's
///   impulse. This checks the pulse's amplitude, shape, duration and rest and that the header's
///   pulse start (the sum of the deck's RUNT spans) is where the pulses start.
/// - Permanent deformation accumulates (thesis §6.2: the rut depth of Eq. 2.3 grows with the
///   load cycles): the settlement read in the rest after each pulse is at least the one after
///   the pulse before, less 0.5 mm (the tie rises back only elastically).
fn pulse_checks(label: &str, text: &str, out: &Path) -> Vec<f64> {
    let (spec, t0) = (header_spec(text), pulse_start(text));
    let csv = std::fs::read_to_string(out.join("masters.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let (cm, ct, cf, cv) = (col("master"), col("time"), col("fz_mean"), col("vz"));
    // (time, mean contact force since the row before, vz)
    let rows: Vec<(f64, f64, f64)> = lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|f| f[cm] == "1")
        .map(|f| {
            (
                f[ct].parse().unwrap(),
                f[cf].parse().unwrap(),
                f[cv].parse().unwrap(),
            )
        })
        .collect();
    let last = spec_value(&spec, "loads");
    let pulses = last.round() as usize;
    assert!((last - reading(pulses)).abs() < 1e-9, "{label}: {spec}");
    // The row nearest a time.
    let near = |t: f64| {
        (1..rows.len())
            .min_by(|&i, &j| (rows[i].0 - t).abs().total_cmp(&(rows[j].0 - t).abs()))
            .unwrap()
    };
    for k in 0..pulses {
        let (ia, ib) = (
            near(t0 + PERIOD * k as f64),
            near(t0 + PERIOD * (k + 1) as f64),
        );
        // A stage's first row averages from the stage's start (docs/outputs.md), and the pulses
        // are a stage of their own: the first load cycle is integrated from t0.
        let ta = if k == 0 { t0 } else { rows[ia].0 };
        let tb = rows[ib].0;
        let reaction: f64 = (1..rows.len())
            .filter(|&i| rows[i].0 > ta && rows[i].0 <= tb)
            .map(|i| rows[i].1 * (rows[i].0 - rows[i - 1].0.max(ta)))
            .sum();
        let steps = 20_000;
        let h = (tb - ta) / steps as f64;
        let load: f64 = (0..steps)
            .map(|j| (applied(ta + (j as f64 + 0.5) * h, t0, pulses) + TIE_WEIGHT) * h)
            .sum();
        let inertia = TIE_MASS * (rows[ib].2 - rows[ia].2);
        assert!(
            (reaction - load - inertia).abs() < 0.002 * load,
            "{label} load cycle {}: the bed's impulse {reaction} N s, the load's {load} N s, \
             m dv {inertia} N s ({ta} to {tb} s)",
            k + 1
        );
    }
    let after = |n: usize| {
        let s = spec.replace(&format!("loads={last}"), &format!("loads={}", reading(n)));
        value(&s, out)
    };
    let series: Vec<f64> = (1..=pulses).map(after).collect();
    eprintln!(
        "{label}: settlement after each pulse (mm) {:?}",
        series
            .iter()
            .map(|v| (1e4 * v).round() / 10.0)
            .collect::<Vec<_>>()
    );
    for w in series.windows(2) {
        assert!(
            w[1] > w[0] - 5e-4,
            "{label}: settlement fell from {} to {} m",
            w[0],
            w[1]
        );
    }
    series
}

/// Every gradation run passes `pulse_checks`. Fig. 5.6's trend past curve d (more uniform,
/// more settlement) does not come out at this size: on seeds 19 and 20 the scatter between seeds
/// is as large as the differences between the curves (docs/experiments.md), so the means per
/// curve are printed, not asserted.
#[test]
fn gradation_runs_carry_the_pulses_and_settle_cumulatively() {
    for r in &runs().runs {
        let text = std::fs::read_to_string(deck(r.curve)).unwrap();
        let series = pulse_checks(&format!("curve {} seed {}", r.curve, r.seed), &text, &r.out);
        assert!((series.last().unwrap() - r.settlement).abs() < 1e-12);
    }
    let means: Vec<String> = CURVES
        .iter()
        .map(|&c| format!("{c} {:.2}", 1000.0 * mean_settlement(c)))
        .collect();
    eprintln!(
        "mean settlement over seeds {SEEDS:?} (mm): {}",
        means.join(", ")
    );
}

/// Fig. 6.5 (angular stones settle less than rounded ones) on the shape campaign
/// (examples/halftrack-shape/settle.toml: curve f, libraries 1, AI 670, and 3, AI 448, seeds
/// 19–21, replicate r of both from the same generation points and seed), run whole: every member
/// passes `pulse_checks`; the trend does not come out at this size (one member in three
/// settles 20 mm in one pulse, more than the libraries' means differ; docs/experiments.md), so the means are
/// printed, not asserted.
#[test]
fn the_shape_campaign_carries_the_pulses_and_settles_cumulatively() {
    let dir = tempfile::tempdir().unwrap();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/halftrack-shape");
    let text = std::fs::read_to_string(src.join("settle.toml")).unwrap();
    let text = text.replace(
        "deck = \"settle.deck.in\"",
        &format!("deck = {:?}", src.join("settle.deck.in").to_string_lossy()),
    );
    let file = dir.path().join("settle.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.path().join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_bloks3d"))
        .arg("campaign")
        .arg(&file)
        .args(["--jobs", "2", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    let csv = std::fs::read_to_string(out.join("campaign.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let (cm, cl, cs, cv) = (col("member"), col("lib"), col("status"), col("settlement"));
    let (mut s1, mut s3) = (Vec::new(), Vec::new());
    for r in lines.map(|l| l.split(',').collect::<Vec<_>>()) {
        assert_eq!(r[cs], "done", "{r:?}");
        let member = out.join(r[cm]);
        let text = std::fs::read_to_string(member.join("settle.deck")).unwrap();
        let series = pulse_checks(&format!("{} {}", r[cm], r[cl]), &text, &member);
        let v: f64 = r[cv].parse().unwrap();
        assert!((series.last().unwrap() - v).abs() < 1e-12);
        match r[cl] {
            "lib01" => s1.push(v),
            "lib03" => s3.push(v),
            other => panic!("unexpected library {other}"),
        }
    }
    assert_eq!((s1.len(), s3.len()), (3, 3));
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    eprintln!(
        "mean settlement (mm): library 1 (angular) {:.2}, library 3 (rounded) {:.2}",
        1000.0 * mean(&s1),
        1000.0 * mean(&s3)
    );
}

/// Every settlement deck (quick and full, curves a–f, the rigid-wall deck, the track-load
/// deck and the wide decks) and every member of the shape campaign and of the three frequency
/// campaigns (examples/halftrack-frequency: 1, 5 and 10 Hz, full size, not run in CI) is valid
/// (`bloks3d check`), so the decks CI does not run still start.
#[test]
fn the_settlement_decks_and_the_shape_and_frequency_campaigns_are_valid() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for size in ["quick-", ""] {
        // Curves a–f, and curve d closed by rigid transverse walls.
        let names = ['a', 'b', 'c', 'd', 'e', 'f']
            .map(|c| format!("lib02-{c}"))
            .into_iter()
            .chain(["rigid-lib02-d".to_string()]);
        for name in names {
            check_valid(
                &root.join(format!("decks/halftrack-{size}{name}.deck")),
                &[],
            );
        }
    }
    // Curve d under the dynamic track model's tie load (Fig. 4.4), one car per cycle, and
    // curves d-f over the thesis's ballast width of 0.61 m (Fig. 4.6).
    check_valid(&root.join("decks/halftrack-track-lib02-d.deck"), &[]);
    for c in ['d', 'e', 'f'] {
        check_valid(
            &root.join(format!("decks/halftrack-wide-lib02-{c}.deck")),
            &[],
        );
    }
    let dir = tempfile::tempdir().unwrap();
    let members = common::planned_members("examples/halftrack-shape/settle.toml", dir.path());
    assert_eq!(members.len(), 6);
    for (member, lib) in members {
        check_valid(&member, &["--library", &lib]);
    }
    for hz in [1, 5, 10] {
        let file = format!("examples/halftrack-frequency/settle-{hz}hz.toml");
        let sub = dir.path().join(format!("{hz}hz"));
        let members = common::planned_members(&file, &sub);
        assert_eq!(members.len(), 6, "{file}");
        for (member, lib) in members {
            let text = std::fs::read_to_string(&member).unwrap();
            // The pulse train at this frequency, with Fig. 6.3's rest of half a cycle.
            let rest = 0.5 / hz as f64;
            let bc = format!("9402 {hz} {rest} {}\n", 100.0 / hz as f64);
            assert!(text.contains(&bc), "{}: no `{bc}`", member.display());
            check_valid(&member, &["--library", &lib]);
        }
    }
}

/// `bloks3d check DECK ARGS…` succeeds, or the test fails with its output.
fn check_valid(deck: &Path, args: &[&str]) {
    let deck_s = deck.to_string_lossy();
    let (code, out, err) = common::run_cmd(&[&["check", deck_s.as_ref()], args].concat());
    assert_eq!(code, 0, "{}: {out}{err}", deck.display());
}

/// The track-load deck's table is the dynamic track model's tie load (thesis §4.2, Fig. 4.4):
/// `bloks3d track` with its defaults (the TTCI car of Table 4.1 at 64 km/h) writes
/// `tie_load.csv`, and `decks/halftrack-track-load.csv` is its rows over the window its header
/// names, shifted to start at 0, each force to 10⁻⁶ N. The deck applies that table once per
/// car, times the slice's share of the half tie (0.203 m of 2.591 / 2 m), with a RUNT of the
/// table's length per car.
#[test]
fn the_track_load_deck_applies_the_track_models_tie_load_once_per_car() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let (code, _, err) = common::run_cmd(&["track", "--out", &dir.path().to_string_lossy()]);
    assert_eq!(code, 0, "{err}");
    let rows = |text: &str| -> Vec<(f64, f64)> {
        text.lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with("time"))
            .map(|l| {
                let (t, f) = l.split_once(',').unwrap();
                (t.parse().unwrap(), f.parse().unwrap())
            })
            .collect()
    };
    let model = rows(&std::fs::read_to_string(dir.path().join("tie_load.csv")).unwrap());
    let table_text = std::fs::read_to_string(root.join("decks/halftrack-track-load.csv")).unwrap();
    let table = rows(&table_text);
    // "tie_load.csv from T0 to T1 s" in the header.
    let from = table_text.split("tie_load.csv from ").nth(1).unwrap();
    let t0: f64 = from.split_whitespace().next().unwrap().parse().unwrap();
    let first = model.iter().position(|r| r.0 >= t0 - 1e-9).unwrap();
    assert!(table.len() > 1000, "{} rows", table.len());
    for (k, (t, f)) in table.iter().enumerate() {
        let (mt, mf) = model[first + k];
        assert!(
            (t - (mt - model[first].0)).abs() < 1e-9,
            "row {k}: t {t} against {mt}"
        );
        assert!(
            (f - mf).abs() <= 1e-6 * mf.abs().max(1.0),
            "row {k}: {f} N against {mf} N"
        );
    }
    // The window holds the car's whole passage: both trucks' peaks (the largest force) and
    // quiet ends.
    let peak = model.iter().map(|r| r.1).fold(f64::MIN, f64::max);
    assert_eq!(table.iter().map(|r| r.1).fold(f64::MIN, f64::max), peak);
    assert!(table[0].1.abs() < 0.01 * peak && table[table.len() - 1].1.abs() < 0.01 * peak);

    let deck = std::fs::read_to_string(root.join("decks/halftrack-track-lib02-d.deck")).unwrap();
    let share = 0.203 / (2.591 / 2.0);
    let bc = format!("12 0 2 0 0 -1 {share:.5} halftrack-track-load.csv\n");
    assert_eq!(deck.matches(&bc).count(), 20, "20 cars of `{bc}`");
    let span = table[table.len() - 1].0;
    let runt = format!("RUNT\n{span} 0.01 {span} {span}\n");
    assert_eq!(deck.matches(&runt).count(), 20, "20 cycles of `{runt}`");
}

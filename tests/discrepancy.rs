//! `bloks3d discrepancy` with real runs (issue 17): an effect hidden in synthetic "measured"
//! data is found. The data are made here by running a *hidden deck* — the study's deck as this
//! file edits it by hand (a different friction, a mechanism command), never through the
//! analysis's own code — over the conditions with `bloks3d campaign`, plus Gaussian noise of a
//! stated size. The analysis sees only the baseline deck and the measured CSV. For each case it
//! must name the effect, recover the hidden parameter within 10% and cut the held-out error by
//! at least half; data from the baseline plus noise must come back `none`.
//!
//! The cases share one output folder, so a run that two analyses need (the baseline and the
//! candidates' grids) is made once.

use rand::SeedableRng;
use rand_distr_free::normal;
use std::path::{Path, PathBuf};

mod common;
use common::{root, run_cmd as run};

/// Box–Muller normal draws from the seeded ChaCha RNG (rand has no normal distribution).
mod rand_distr_free {
    use rand::Rng;
    /// One N(0, 1) draw.
    pub fn normal(rng: &mut impl Rng) -> f64 {
        let u1: f64 = rng.random::<f64>().max(1e-300);
        let u2: f64 = rng.random();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

fn template() -> PathBuf {
    root().join("tests/data/discrepancy/mini-cell.deck.in")
}

/// The response at each value of the condition `var` of the hidden deck `deck_text` (a
/// template over `${var}`), by a campaign in `dir` whose first seed is `seed` (`None`: the
/// campaign's default, which is also the study's).
fn hidden_values(
    dir: &Path,
    deck_text: &str,
    var: &str,
    values: &[f64],
    response: &str,
    seed: Option<u64>,
) -> Vec<f64> {
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join("hidden.deck.in"), deck_text).unwrap();
    let list: Vec<String> = values.iter().map(|l| format!("{l:?}")).collect();
    let seed = seed.map_or(String::new(), |s| format!("seed = {s}\n"));
    std::fs::write(
        dir.join("hidden.toml"),
        format!(
            "deck = \"hidden.deck.in\"\n{seed}[grid]\n{var} = [{}]\n[responses]\nvalue = \"{}\"\n",
            list.join(", "),
            response.replace('"', "\\\"")
        ),
    )
    .unwrap();
    let (code, so, se) = run(&[
        "campaign",
        dir.join("hidden.toml").to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{so}\n{se}");
    let csv = std::fs::read_to_string(dir.join("hidden/campaign.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let (li, vi) = (
        header.iter().position(|h| *h == var).unwrap(),
        header.iter().position(|h| *h == "value").unwrap(),
    );
    let mut out = vec![f64::NAN; values.len()];
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        let x: f64 = f[li].parse().unwrap();
        let k = values.iter().position(|v| *v == x).unwrap();
        out[k] = f[vi].parse().unwrap();
    }
    out
}

/// What a study is made of: the baseline template, its condition variable and the study file's
/// further keys.
struct Setup<'a> {
    template: PathBuf,
    var: &'a str,
    extra: &'a str,
}

/// Writes `measured.csv` (values plus N(0, sd²) noise, seeded) and a study over the baseline
/// template; runs the analysis into `out`; returns verdict.json.
#[allow(clippy::too_many_arguments)]
fn analyse(
    dir: &Path,
    out: &Path,
    setup: &Setup,
    conditions: &[f64],
    values: &[f64],
    sd: f64,
    response: &str,
    seed: u64,
) -> serde_json::Value {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut csv = format!("{},value,sd\n", setup.var);
    for (l, v) in conditions.iter().zip(values) {
        csv += &format!("{l},{},{sd}\n", v + sd * normal(&mut rng));
    }
    std::fs::write(dir.join("measured.csv"), csv).unwrap();
    let name = setup.template.file_name().unwrap().to_str().unwrap();
    std::fs::copy(&setup.template, dir.join(name)).unwrap();
    std::fs::write(
        dir.join("study.toml"),
        format!(
            "deck = \"{name}\"\nresponse = \"{}\"\nmeasured = \"measured.csv\"\n{}",
            response.replace('"', "\\\""),
            setup.extra
        ),
    )
    .unwrap();
    let (code, so, se) = run(&[
        "discrepancy",
        dir.join("study.toml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{so}\n{se}");
    eprintln!("{so}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("verdict.json")).unwrap()).unwrap();
    assert!(out.join("report.md").is_file() && out.join("plots/predictions.png").is_file());
    v
}

const LOADS: [f64; 5] = [100.0, 200.0, 300.0, 500.0, 800.0];

/// The peak lateral reaction while the stone is loaded (Coulomb: tan φ · N while it slides).
const LATERAL: &str = "lateral_resistance(master=0, axis=x, to_cycle=30000)";
/// The lateral reaction near the end of the drag (after 9 mm of sliding: worn surfaces).
const LATE_LATERAL: &str = "lateral_resistance(master=0, axis=x, from_cycle=26000, to_cycle=27000)";
/// The settlement under load (the contact's force–overlap law).
const LOADED: &str = "settlement(master=0, cycle=30000)";
/// The settlement after unloading to 20 N (what stays: plastic overlap).
const UNLOADED: &str = "settlement(master=0, cycle=40000)";

/// The template with a mechanism command inserted by hand after INIT (its job count raised).
fn with_command(base: &str, command: &str) -> String {
    assert!(base.contains("\n7\nINIT\n") && base.contains("\nABND\n"));
    base.replacen("\n7\nINIT\n", "\n8\nINIT\n", 1).replacen(
        "\nABND\n",
        &format!("\n{command}\nABND\n"),
        1,
    )
}

/// One hidden case: the hidden deck, the response that shows it, the noise, the effect the
/// analysis must name and the hidden value of its (first) parameter.
struct Case {
    name: &'static str,
    deck: String,
    response: &'static str,
    sd: f64,
    cause: &'static str,
    value: Option<f64>,
}

/// Every hidden effect, and the null case, on the one-stone cell. The cases share one output
/// folder, so each run that two of them need is made once.
#[test]
fn hidden_effects_are_named_and_recovered_and_the_null_case_is_clean() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let base = std::fs::read_to_string(template()).unwrap();
    assert!(base.contains("2.0e7 1.0e7 0.6\n"));
    let mut cases = vec![
        Case {
            name: "mis-set friction",
            deck: base.replace("2.0e7 1.0e7 0.6\n", "2.0e7 1.0e7 0.45\n"),
            response: LATERAL,
            sd: 2.0,
            cause: "friction",
            value: Some(0.45),
        },
        Case {
            name: "null",
            deck: base.clone(),
            response: LATERAL,
            sd: 2.0,
            cause: "none",
            value: None,
        },
    ];
    if bloks3d::commands::registry::lookup("HRTZ").is_some() {
        cases.extend([
            Case {
                name: "Hertz",
                deck: with_command(&base, "HRTZ\n1\n0 0 0.02"),
                response: LOADED,
                sd: 5e-6,
                cause: "hertz",
                value: Some(0.02),
            },
            Case {
                name: "plastic",
                deck: with_command(&base, "PLST\n1\n0 0 3"),
                response: UNLOADED,
                sd: 1e-6,
                cause: "plastic",
                value: Some(3.0),
            },
            Case {
                name: "wear",
                deck: with_command(&base, "WEAR\n1\n0 0 0.3 2"),
                response: LATE_LATERAL,
                sd: 2.0,
                cause: "wear",
                value: Some(2.0),
            },
        ]);
    }
    let mut failures = Vec::new();
    for (k, c) in cases.iter().enumerate() {
        let values = hidden_values(
            &tmp.path().join(format!("h{k}")),
            &c.deck,
            "load",
            &LOADS,
            c.response,
            None,
        );
        let setup = Setup {
            template: template(),
            var: "load",
            extra: "",
        };
        let v = analyse(
            tmp.path(),
            &out,
            &setup,
            &LOADS,
            &values,
            c.sd,
            c.response,
            10 + k as u64,
        );
        let got = v["cause"].as_str().unwrap_or("?").to_string();
        let p = v["parameter"]["value"].as_f64();
        let gain = v["gain"].as_f64().unwrap_or(0.0);
        eprintln!(
            "case {}: cause {got}, parameters {}, gain {gain:.3}, ranking {}",
            c.name, v["parameters"], v["ranking"]
        );
        if got != c.cause {
            failures.push(format!(
                "{}: named {got}, expected {}: {v:#}",
                c.name, c.cause
            ));
            continue;
        }
        match c.value {
            Some(want) => {
                let p = p.unwrap_or(f64::NAN);
                if (p / want - 1.0).abs() >= 0.10 {
                    failures.push(format!("{}: parameter {p}, hidden {want}", c.name));
                }
                if gain < 0.5 {
                    failures.push(format!("{}: gain {gain}", c.name));
                }
            }
            None => {
                if v["discrepancy"] != false {
                    failures.push(format!("{}: a discrepancy in noise: {v:#}", c.name));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Bad study files are refused with the file, the line and what was expected.
#[test]
fn bad_study_files_get_clear_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::copy(template(), d.join("t.deck.in")).unwrap();
    std::fs::write(d.join("m.csv"), "load,value\n100,70\n200,130\n400,250\n").unwrap();
    let study = |body: &str| {
        std::fs::write(d.join("s.toml"), body).unwrap();
        let (code, so, se) = run(&["discrepancy", d.join("s.toml").to_str().unwrap()]);
        assert_eq!(code, 1, "{so}\n{se}");
        se
    };
    let ok =
        "deck = \"t.deck.in\"\nresponse = \"lateral_resistance(master=0)\"\nmeasured = \"m.csv\"\n";
    let e = study(&format!("{ok}candidates = [\"friction\", \"magic\"]\n"));
    assert!(
        e.contains("s.toml:4") && e.contains("magic") && e.contains("friction, stiffness"),
        "{e}"
    );
    let e = study(&format!("{ok}replicates = 0\n"));
    assert!(e.contains("s.toml:4") && e.contains("replicates"), "{e}");
    let e = study(&format!("{ok}held_out = [\"load = 999\"]\n"));
    assert!(e.contains("matches no measured condition"), "{e}");
    let e = study(&format!("{ok}colour = 3\n"));
    assert!(e.contains("s.toml:4") && e.contains("colour"), "{e}");
    let e = study(&ok.replace("lateral_resistance(master=0)", "peak_magic"));
    assert!(e.contains("s.toml:2") && e.contains("peak_magic"), "{e}");
    std::fs::write(d.join("m.csv"), "load,value\n100,70\n200,x\n").unwrap();
    let e = study(ok);
    assert!(
        e.contains("m.csv:3") && e.contains("`value`") && e.contains("found `x`"),
        "{e}"
    );
    std::fs::write(d.join("m.csv"), "force,value\n100,70\n200,80\n300,90\n").unwrap();
    let e = study(ok);
    assert!(
        e.contains("force") && e.contains("not a placeholder"),
        "{e}"
    );
    std::fs::write(d.join("m.csv"), "load,val\n100,70\n").unwrap();
    let e = study(ok);
    assert!(
        e.contains("m.csv:1") && e.contains("expected a column `value`"),
        "{e}"
    );
}

/// Hidden breakage (BRKG, Weibull strengths) in a single-particle crushing series: 64 stones,
/// each squeezed alone by its platen to a peak displacement, the measured value the mass of the
/// stones that broke (`tests/data/discrepancy/mini-crush.deck.in`, written by
/// `gen-mini-crush.py`). The expected broken fraction is the Weibull failure probability
/// 1 − exp(−(F/(d²σ₀(d)))^m) at the peak force F (McDowell & Bolton 1998, Eq. 1), so the
/// measured curve fixes σ₀. The hidden stones are drawn from another seed than the analysis's
/// runs (they are other stones, as in a laboratory), so the data carry the sampling scatter of
/// 64 stones besides the stated noise.
#[test]
fn hidden_breakage_is_named_and_its_strength_recovered() {
    let tmp = tempfile::tempdir().unwrap();
    let template = root().join("tests/data/discrepancy/mini-crush.deck.in");
    let base = std::fs::read_to_string(&template).unwrap();
    assert!(base.contains("\n5\nINIT\n") && base.contains("\nABND\n"));
    // σ₀ = 2 MPa at d0 = 5 cm, m = 5; fragments under 4.5 cm leave as fines.
    let hidden = base.replacen("\n5\nINIT\n", "\n6\nINIT\n", 1).replacen(
        "\nABND\n",
        "\nBRKG\n1\n0 2e6 0.05 5 0.045\nABND\n",
        1,
    );
    const SQUEEZE: [f64; 5] = [0.45e-4, 0.55e-4, 0.65e-4, 0.75e-4, 0.85e-4];
    let response = "broken_mass";
    let values = hidden_values(
        &tmp.path().join("hidden"),
        &hidden,
        "squeeze",
        &SQUEEZE,
        response,
        Some(777),
    );
    eprintln!("hidden broken masses: {values:?}");
    let setup = Setup {
        template,
        var: "squeeze",
        extra: "replicates = 2\n",
    };
    let out = tmp.path().join("out");
    let v = analyse(
        tmp.path(),
        &out,
        &setup,
        &SQUEEZE,
        &values,
        0.4,
        response,
        5,
    );
    eprintln!("breakage: {v:#}");
    assert_eq!(v["cause"], "breakage", "{v:#}");
    let p = v["parameter"]["value"].as_f64().unwrap();
    assert!((p / 2e6 - 1.0).abs() < 0.10, "sigma0 {p}, hidden 2e6");
    assert!(v["gain"].as_f64().unwrap() >= 0.5, "{v:#}");
}

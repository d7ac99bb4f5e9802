//! The analysis subcommands as a user runs them: `bloks3d stats ...` and `bloks3d track ...`.

use std::collections::HashMap;
use std::path::Path;
use std::process::Command;

fn run(args: &[&str]) -> (i32, HashMap<String, String>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_bloks3d"))
        .args(args)
        .output()
        .expect("the bloks3d binary runs");
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    let map = stdout
        .lines()
        .filter_map(|l| l.split_once(": "))
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    (
        out.status.code().unwrap_or(-1),
        map,
        String::from_utf8_lossy(&out.stderr).to_string(),
    )
}

fn num(m: &HashMap<String, String>, k: &str) -> f64 {
    m.get(k)
        .unwrap_or_else(|| panic!("missing line {k}: in {m:?}"))
        .parse()
        .unwrap_or_else(|_| panic!("{k} is not a number: {:?}", m[k]))
}

/// The form: Table 6.2's first row, P = 1,662,042 N (Eq. 6.1).
#[test]
fn stats_buckle_form_prints_p() {
    let (rc, m, _) = run(&[
        "stats",
        "buckle",
        "--ei",
        "8e6",
        "--s",
        "1297",
        "--length",
        "16",
        "--amplitude",
        "0.025",
    ]);
    assert_eq!(rc, 0);
    assert_eq!(num(&m, "P").round(), 1_662_042.0);
}

/// The form: Table 3.6, F* = 1.618642 (to the rounding of the printed SSE(R)) and
/// p = 0.218255.
#[test]
fn stats_ftest_form_prints_f_and_p() {
    let (rc, m, _) = run(&[
        "stats",
        "ftest",
        "--sse-full",
        "55617.2091",
        "--df-full",
        "25",
        "--sse-reduced",
        "62819.16",
        "--df-reduced",
        "27",
    ]);
    assert_eq!(rc, 0);
    assert!((num(&m, "F") - 1.618642).abs() < 1e-6);
    assert!((num(&m, "p") - 0.218255).abs() < 5e-7);
}

/// Table 3.2 from the defaults; an input error names the column and line.
#[test]
fn stats_stiffness_and_csv_errors() {
    let (rc, m, _) = run(&["stats", "stiffness"]);
    assert_eq!(rc, 0);
    assert_eq!(num(&m, "table_hertz_secant").round(), 30_114_276.0);
    assert_eq!(num(&m, "table_cone_secant").round(), 10_656_028.0);
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "normal,shear\n100,90\n200,x\n300,250\n").unwrap();
    let (rc, _, err) = run(&["stats", "envelope", "--csv", bad.to_str().unwrap()]);
    assert_eq!(rc, 2);
    assert!(
        err.contains("bad.csv:3:2") && err.contains("\"x\""),
        "{err}"
    );
}

/// Envelope, replicate intervals and settlement laws from CSV files, with plots.
#[test]
fn stats_csv_forms() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n);
    // τ = 10 + σ tan 40° exactly.
    let rows: String = [100.0, 150.0, 200.0, 250.0]
        .iter()
        .map(|s: &f64| format!("{s},{}\n", 10.0 + s * 40f64.to_radians().tan()))
        .collect();
    std::fs::write(p("env.csv"), format!("normal,shear\n{rows}")).unwrap();
    let (rc, m, _) = run(&[
        "stats",
        "envelope",
        "--csv",
        p("env.csv").to_str().unwrap(),
        "--plot",
        p("env.png").to_str().unwrap(),
    ]);
    assert_eq!(rc, 0);
    assert!((num(&m, "phi_deg") - 40.0).abs() < 1e-3 && (num(&m, "cohesion") - 10.0).abs() < 1e-5);
    assert!(image::open(p("env.png")).is_ok());
    // Three replicates per displacement.
    std::fs::write(
        p("rep.csv"),
        "disp,r1,r2,r3\n0.001,50,76,102\n0.002,100,112,124\n",
    )
    .unwrap();
    let (rc, m, _) = run(&[
        "stats",
        "ci",
        "--csv",
        p("rep.csv").to_str().unwrap(),
        "--out",
        p("ci.csv").to_str().unwrap(),
        "--plot",
        p("ci.svg").to_str().unwrap(),
    ]);
    assert_eq!(rc, 0);
    assert!((num(&m, "t_over_normal_width") - 4.302652730 / 1.959963985).abs() < 1e-5);
    let ci = std::fs::read_to_string(p("ci.csv")).unwrap();
    assert!(
        ci.lines()
            .nth(1)
            .unwrap()
            .starts_with("0.001000000,76.000000000,26.000000000,29.42")
    );
    assert!(
        std::fs::read_to_string(p("ci.svg"))
            .unwrap()
            .contains("<svg")
    );
    // Settlement exactly 0.002 N^0.25 (Eq. 2.3).
    let rows: String = (1..=10)
        .map(|i| {
            let n = 100.0 * i as f64;
            format!("{n},{}\n", 0.002 * n.powf(0.25))
        })
        .collect();
    std::fs::write(p("set.csv"), format!("cycles,settlement\n{rows}")).unwrap();
    let (rc, m, _) = run(&[
        "stats",
        "settle",
        "--csv",
        p("set.csv").to_str().unwrap(),
        "--plot",
        p("set.png").to_str().unwrap(),
    ]);
    assert_eq!(rc, 0);
    assert!((num(&m, "power_b") - 0.25).abs() < 1e-9 && (num(&m, "power_r2") - 1.0).abs() < 1e-9);
    let expect = 0.002 * 678_528f64.powf(0.25);
    assert!((num(&m, "power_prediction") - expect).abs() < 1e-9 * expect);
    assert!((num(&m, "strain-rate_prediction") - expect).abs() < 1e-9 * expect);
    // Exact power-law data: Eq. 2.2 (log) extrapolates lower than Eq. 2.3.
    assert!(num(&m, "law_spread_ratio") > 1.0);
    // Raw grouped data for the F-test: two groups on the same line plus residuals.
    let rows: String = [
        ("lab", 100.0, 1.0),
        ("lab", 200.0, -2.0),
        ("lab", 300.0, 1.0),
        ("lab", 250.0, 0.5),
        ("dem", 150.0, 2.0),
        ("dem", 250.0, -1.0),
        ("dem", 320.0, -1.5),
        ("dem", 180.0, 0.5),
    ]
    .iter()
    .map(|(g, s, e)| format!("{g},{s},{}\n", 10.0 + 0.9 * s + e))
    .collect();
    std::fs::write(p("groups.csv"), format!("group,normal,shear\n{rows}")).unwrap();
    let (rc, m, _) = run(&["stats", "ftest", "--csv", p("groups.csv").to_str().unwrap()]);
    assert_eq!(rc, 0);
    assert_eq!((num(&m, "df_full"), num(&m, "df_reduced")), (4.0, 6.0));
    assert!(
        (num(&m, "sse_full") - num(&m, "lab_ss_residual") - num(&m, "dem_ss_residual")).abs()
            < 1e-5
    );
    assert!(num(&m, "p") > 0.0 && num(&m, "p") < 1.0);
}

/// `bloks3d track` with the TTCI defaults writes the tie-load table (readable as a load table),
/// the full history, and PNG/SVG plots; the printed peak is the table's maximum, and a car's
/// two trucks give two pulses. `track pulse` writes the 1 Hz half-sine of Fig. 6.3.
#[test]
fn track_writes_ttci_profile_and_pulse_table() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ttci");
    let (rc, m, err) = run(&["track", "--out", out.to_str().unwrap()]);
    assert_eq!(rc, 0, "{err}");
    for f in [
        "tie_load.csv",
        "tie_load.png",
        "tie_load.svg",
        "all_ties.csv",
    ] {
        assert!(Path::new(&out.join(f)).exists(), "{f}");
    }
    let img = image::open(out.join("tie_load.png")).unwrap();
    assert_eq!((img.width(), img.height()), (1000, 650));
    let text = std::fs::read_to_string(out.join("tie_load.csv")).unwrap();
    assert!(text.starts_with("time_s,force_n\n"));
    let max = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse::<f64>().unwrap())
        .fold(f64::NEG_INFINITY, f64::max);
    let peak = num(&m, "peak_n");
    assert!((peak - max).abs() < 0.1);
    // Less than the wheel load (the rail spreads it over several ties), more than a third of it
    // shared by the typical 5 ties.
    assert!(peak > 177_187.0 / 5.0 && peak < 177_187.0, "{peak}");
    assert_eq!(num(&m, "pulses"), 2.0);
    let pt = dir.path().join("pulse.csv");
    let (rc, m, _) = run(&[
        "track",
        "pulse",
        "--amplitude",
        "120000",
        "--hz",
        "1",
        "--cycles",
        "2",
        "--out",
        pt.to_str().unwrap(),
    ]);
    assert_eq!(rc, 0);
    assert_eq!(num(&m, "samples"), 2001.0);
    let t = std::fs::read_to_string(&pt).unwrap();
    assert!(
        t.lines()
            .nth(251)
            .unwrap()
            .starts_with("0.250000000,120000.000000")
    );
}

/// A run folder holding only a `shear.csv` (this build's layout, or the older one without units
/// when `old`): shearing at σ, rising to τ at 3 mm and dropping 10% after it when `peaked`, the
/// plate rising 1 mm over the travel.
fn shear_folder(dir: &Path, name: &str, sigma: f64, tau: f64, peaked: bool, old: bool) -> String {
    let d = dir.join(name);
    std::fs::create_dir_all(&d).unwrap();
    let mut t = if old {
        String::from("cycle,time,shear_displacement,shear_stress,normal_stress\n")
    } else {
        String::from(
            "cycle,time_s,phase,shear_displacement_m,shear_stress_pa,normal_stress_pa,ring_uplift_pa,\
             normal_stress_total_pa,largest_contact_share,shear_stress_total_pa,vertical_displacement_m\n",
        )
    };
    let pts = [
        (0.0, 0.0),
        (0.001, 0.5 * tau),
        (0.003, tau),
        (0.004, if peaked { 0.9 * tau } else { tau }),
    ];
    for (k, (x, s)) in pts.iter().enumerate() {
        let phase = if *x > 0.0 {
            "shearing"
        } else {
            "consolidating"
        };
        let z = *x / 4.0;
        t += &if old {
            format!("{k},{k},{x},{s},{sigma}\n")
        } else {
            format!("{k},{k},{phase},{x},{s},{sigma},0,{sigma},,{s},{z}\n")
        };
    }
    std::fs::write(d.join("shear.csv"), t).unwrap();
    d.to_str().unwrap().to_string()
}

/// Issue 18 point 14: `stats envelope RUN...` reads each run folder's shear.csv (both layouts):
/// τ = 10 kPa + σ tan 40° through three runs; the run without a peak is used at its maximum
/// with a note saying so.
#[test]
fn stats_envelope_takes_run_folders() {
    let dir = tempfile::tempdir().unwrap();
    let tau = |s: f64| 10e3 + s * 40f64.to_radians().tan();
    let a = shear_folder(dir.path(), "a", 100e3, tau(100e3), true, false);
    let b = shear_folder(dir.path(), "b", 200e3, tau(200e3), false, false);
    let c = shear_folder(dir.path(), "c", 300e3, tau(300e3), true, true);
    let (rc, m, err) = run(&["stats", "envelope", &a, &b, &c]);
    assert_eq!(rc, 0, "{err}");
    assert_eq!(m["units"], "kPa");
    assert_eq!(num(&m, "n"), 3.0);
    assert!((num(&m, "phi_deg") - 40.0).abs() < 1e-3, "{m:?}");
    assert!((num(&m, "cohesion") - 10.0).abs() < 1e-3, "{m:?}");
    assert!(
        err.contains("b/shear.csv: no peak within the travel of 4.00 mm"),
        "{err}"
    );
    // A folder without shear.csv is named.
    let (rc, _, err) = run(&["stats", "envelope", dir.path().to_str().unwrap()]);
    assert_ne!(rc, 0);
    assert!(err.contains("shear.csv: cannot read"), "{err}");
}

/// Issue 15: `stats shear` takes a folder of run folders (a campaign's output), groups them by
/// normal stress, and fits the same envelope as `stats envelope` (τ = 10 kPa + σ tan 40° through
/// six runs at three stresses); the F-test against the laboratory's 44° is printed. A folder
/// holding no run is named.
#[test]
fn stats_shear_summarises_a_folder_of_runs() {
    let dir = tempfile::tempdir().unwrap();
    let camp = dir.path().join("camp");
    let tau = |s: f64| 10e3 + s * 40f64.to_radians().tan();
    for (k, s) in [100e3, 100.5e3, 200e3, 201e3, 300e3, 299e3]
        .iter()
        .enumerate()
    {
        shear_folder(&camp, &format!("s{k}"), *s, tau(*s), k != 2, false);
    }
    // A member that failed before shearing has no shear.csv: left out, with a note.
    std::fs::create_dir_all(camp.join("s6")).unwrap();
    std::fs::write(camp.join("s6/run.log"), "REST: not at rest\n").unwrap();
    std::fs::create_dir_all(camp.join("plots")).unwrap();
    let csv = dir.path().join("runs.csv");
    let out = Command::new(env!("CARGO_BIN_EXE_bloks3d"))
        .args(["stats", "shear", camp.to_str().unwrap(), "--csv"])
        .arg(&csv)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("runs: 6"), "{text}");
    let note = String::from_utf8_lossy(&out.stderr);
    assert!(
        note.contains("1 of its 7 run folders hold no shear.csv"),
        "{note}"
    );
    let env = text
        .lines()
        .find(|l| l.starts_with("envelope_plate:"))
        .unwrap();
    assert!(
        env.contains("phi_deg 40.00") && env.contains("cohesion_kpa 10.0"),
        "{env}"
    );
    // Two runs per stress, one of the 200 kPa runs without a peak.
    let rows: Vec<&str> = text
        .lines()
        .skip_while(|l| !l.starts_with("sigma_plate"))
        .skip(1)
        .take(3)
        .collect();
    assert!(
        rows[1].starts_with("200.5 2 ") && rows[1].ends_with(" 1/2"),
        "{rows:?}"
    );
    assert!(text.contains("ftest_plate_phi_vs_lab: F "), "{text}");
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 7);
    let (rc, _, err) = run(&["stats", "shear", dir.path().join("none").to_str().unwrap()]);
    assert_ne!(rc, 0);
    assert!(err.contains("none: expected a run folder"), "{err}");
}

/// Issue 18 point 14: `bloks3d plot OUT` of a shear run draws stress and dilation against the
/// shear displacement (and skips the text column `phase` in its per-column charts).
#[test]
fn plot_draws_shear_stress_and_dilation() {
    let dir = tempfile::tempdir().unwrap();
    let out = shear_folder(dir.path(), "run", 100e3, 80e3, true, false);
    let (rc, _, err) = run(&["plot", &out, "--no-blocks"]);
    assert_eq!(rc, 0, "{err}");
    for f in [
        "shear_stress.png",
        "shear_stress.svg",
        "shear_dilation.png",
        "shear_dilation.svg",
        "shear_shear_stress_pa.png",
    ] {
        assert!(Path::new(&out).join("plots").join(f).is_file(), "{f}");
    }
    let svg = std::fs::read_to_string(Path::new(&out).join("plots/shear_dilation.svg")).unwrap();
    assert!(
        svg.contains("shear displacement (mm)") && svg.contains("dilation (mm)"),
        "axis labels with units"
    );
    assert!(!Path::new(&out).join("plots/shear_phase.png").exists());
}

//! Issue 4 acceptance: the quick direct shear decks `decks/shearbox-quick.deck` (158 kPa),
//! `-248` and `-317` (thesis §3.2.3's three normal stresses), run as a user runs them:
//! `bloks3d run DECK` with no flags (the decks name their library and shear box in
//! `// bloks3d-` comment lines). The three runs start together, one thread each, the first time a
//! test needs them (about 2 minutes on 2 cores in the release profile, `cargo test --release`).

use bloks3d::io::shear::ShearRow;
use std::path::{Path, PathBuf};
use std::process::{Child, Command};
use std::sync::OnceLock;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The three quick decks with their target normal stress (Pa).
const DECKS: [(&str, f64); 3] = [
    ("shearbox-quick", 158e3),
    ("shearbox-quick-248", 248e3),
    ("shearbox-quick-317", 317e3),
];

struct Run {
    stress: f64,
    rows: Vec<ShearRow>,
    stdout: String,
    out: PathBuf,
}

struct Runs {
    _dir: tempfile::TempDir,
    runs: Vec<Run>,
}

fn spawn(deck: &Path, out: &Path) -> Child {
    Command::new(env!("CARGO_BIN_EXE_bloks3d"))
        .arg("run")
        .arg(deck)
        .arg("--out")
        .arg(out)
        .args(["--threads", "1", "--quiet"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("start bloks3d")
}

/// Reads OUT/shear.csv (issue 18 point 14: units in the column names, a phase column).
fn read_shear(out: &Path) -> Vec<ShearRow> {
    let path = out.join("shear.csv");
    let text = std::fs::read_to_string(&path).expect("shear.csv");
    let head: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let want: Vec<&str> = bloks3d::io::shear::COLUMNS.iter().map(|c| c.0).collect();
    assert_eq!(head, want);
    assert!(head.contains(&"shear_stress_pa") && head.contains(&"phase"));
    bloks3d::io::shear::read_shear_csv(&path).expect("shear.csv reads")
}

fn runs() -> &'static Runs {
    static RUNS: OnceLock<Runs> = OnceLock::new();
    RUNS.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let children: Vec<(f64, PathBuf, Child)> = DECKS
            .iter()
            .map(|(name, stress)| {
                let out = dir.path().join(name);
                let deck = root().join(format!("decks/{name}.deck"));
                (*stress, out.clone(), spawn(&deck, &out))
            })
            .collect();
        let runs = children
            .into_iter()
            .map(|(stress, out, child)| {
                let o = child.wait_with_output().unwrap();
                let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
                assert!(
                    o.status.success(),
                    "{}: exit {:?}\n{stdout}\n{}",
                    out.display(),
                    o.status,
                    String::from_utf8_lossy(&o.stderr)
                );
                let rows = read_shear(&out);
                Run {
                    stress,
                    rows,
                    stdout,
                    out,
                }
            })
            .collect();
        Runs { _dir: dir, runs }
    })
}

/// The rows while the lower box moves (after the loading stage: phase `shearing`, shear
/// displacement > 0).
fn shearing(r: &Run) -> impl Iterator<Item = &ShearRow> {
    r.rows.iter().filter(|x| {
        assert_eq!(
            x.phase == bloks3d::io::shear::Phase::Shearing,
            x.displacement > 0.0
        );
        x.phase == bloks3d::io::shear::Phase::Shearing
    })
}

fn peak(r: &Run) -> f64 {
    shearing(r).map(|x| x.shear_stress).fold(f64::MIN, f64::max)
}

/// `bloks3d run decks/shearbox-quick.deck` (no flags) finishes, writes OUT/shear.csv with a
/// `shear_stress` column, OUT/shear.png and prints the peak; the lower box travels the deck's
/// 25 mm; the curve rises from about zero before shearing to a peak at least half the normal
/// stress (a friction angle above 27°: loose ballast is above 35°, thesis §2) after a few
/// millimetres of shear.
#[test]
fn quick_deck_runs_and_its_shear_curve_rises_to_a_peak() {
    let r = &runs().runs[0];
    assert!(r.out.join("shear.png").is_file());
    assert!(r.out.join("masters.csv").is_file() && r.out.join("history.csv").is_file());
    assert!(r.stdout.contains("peak_shear_stress_kpa:"), "{}", r.stdout);
    let last = r.rows.last().unwrap();
    assert!(
        (last.displacement - 0.025).abs() < 1e-4,
        "travel {}",
        last.displacement
    );
    // Before shearing (loaded, displacement 0) the ring carries almost no shear.
    let before: Vec<f64> = r
        .rows
        .iter()
        .filter(|x| x.displacement == 0.0 && x.normal_stress > 0.9 * r.stress)
        .map(|x| x.shear_stress.abs())
        .collect();
    assert!(!before.is_empty());
    assert!(
        before.iter().all(|t| *t < 0.1 * r.stress),
        "shear before shearing {before:?}"
    );
    let p = peak(r);
    let at = shearing(r)
        .find(|x| x.shear_stress == p)
        .unwrap()
        .displacement;
    eprintln!(
        "158 kPa: peak shear stress {:.1} kPa at {:.1} mm",
        p / 1e3,
        at * 1e3
    );
    assert!(p > 0.5 * r.stress, "peak {p}");
    assert!(at > 0.002, "peak at {at} m");
}

/// The pressure BC (bctype 13) holds the target normal stress within 2% throughout shearing in
/// each quick deck: every print-interval mean of the plate's reaction / 0.09 m² while the lower
/// box moves (the 7000-cycle loading stage before it is the settling time).
#[test]
fn pressure_bc_holds_the_normal_stress_within_2_percent_while_shearing() {
    for r in &runs().runs {
        let mut worst: f64 = 0.0;
        let mut n = 0;
        for x in shearing(r) {
            worst = worst.max((x.normal_stress - r.stress).abs() / r.stress);
            n += 1;
        }
        eprintln!(
            "{:.0} kPa: {n} rows while shearing, worst normal stress error {:.2}%",
            r.stress / 1e3,
            100.0 * worst
        );
        assert!(n >= 30, "{n} rows");
        assert!(worst < 0.02, "worst {worst}");
    }
}

/// Thesis §3.2.3 / Fig. 3.36: the peak shear stresses of the three quick runs increase with the
/// normal stress, and a Mohr–Coulomb envelope τ = c + σ·tan φ through them (stats::envelope, the
/// fit of Fig. 3.11) gives a friction angle; the thesis measured 44° on granite ballast
/// (Fig. 3.11). The check is a physical range for ballast, not the thesis value.
#[test]
fn quick_peaks_increase_with_normal_stress_and_give_a_friction_angle() {
    let rs = &runs().runs;
    let sigma: Vec<f64> = rs.iter().map(|r| r.stress / 1e3).collect();
    let tau: Vec<f64> = rs.iter().map(|r| peak(r) / 1e3).collect();
    eprintln!("normal stress (kPa) {sigma:?}, peak shear stress (kPa) {tau:?}");
    assert!(
        tau[0] < tau[1] && tau[1] < tau[2],
        "peaks not increasing: {tau:?}"
    );
    let e = bloks3d::stats::envelope::fit(&sigma, &tau, true).unwrap();
    let o = bloks3d::stats::envelope::fit(&sigma, &tau, false).unwrap();
    eprintln!(
        "Mohr-Coulomb: phi {:.1} deg, c {:.1} kPa, R2 {:.3}; through the origin phi {:.1} deg (thesis lab: 44 deg)",
        e.phi_deg, e.cohesion, e.r2, o.phi_deg
    );
    assert!(
        (30.0..60.0).contains(&e.phi_deg),
        "friction angle {}",
        e.phi_deg
    );
    assert!(e.r2 > 0.9, "R2 {}", e.r2);
}

/// Golden outputs of the quick deck (`bloks3d golden decks/shearbox-quick.deck`): the 158 kPa
/// run's history.csv, masters.csv and shear.csv are bit-identical to `golden/shearbox-quick/`
/// (re-bless with `bloks3d golden --bless decks/shearbox-quick.deck` after a deliberate change).
#[test]
fn quick_deck_matches_its_golden_outputs() {
    use bloks3d::io::golden::{Mode, compare_dirs};
    let r = &runs().runs[0];
    let v = compare_dirs(&root().join("golden/shearbox-quick"), &r.out, &Mode::Exact).unwrap();
    assert_eq!(
        v.len(),
        3,
        "{:?}",
        v.iter().map(|x| &x.0).collect::<Vec<_>>()
    );
    for (f, verdict) in &v {
        assert!(verdict.agrees(), "{f}: {verdict}");
    }
}

/// Issue 15 point 1: `shear.csv` reports what the plate does not see. The ring uplift is the
/// ring's vertical contact resultant over the area (masters.csv `fz_mean` of master 1 / 0.09 m²),
/// the total normal stress is plate + uplift (vertical equilibrium of the upper half), and the
/// largest single contact's share of the ring's x force (shear-contacts.csv, from the law's
/// per-point forces) is given at every shearing row (it may exceed 1 where other contacts
/// push the other way). These quick decks hold the ring in z,
/// so the stones wedged under its wall push it up: the uplift and the share are printed (see
/// docs/shearbox.md for what they mean), not bounded.
#[test]
fn ring_uplift_and_largest_contact_share_are_reported() {
    for r in &runs().runs {
        let masters = std::fs::read_to_string(r.out.join("masters.csv")).unwrap();
        let mut lines = masters.lines();
        let head: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
        let (ci, mi, fzi) = (col("cycle"), col("master"), col("fz_mean"));
        let ring: std::collections::BTreeMap<u64, f64> = lines
            .map(|l| l.split(',').collect::<Vec<_>>())
            .filter(|f| f[mi] == "1")
            .map(|f| (f[ci].parse().unwrap(), f[fzi].parse().unwrap()))
            .collect();
        // shear-contacts.csv's sum of the ring's per-contact x forces is the ring's x resultant
        // at the print cycle (masters.csv fx), up to the order of summation.
        let fxi = col("fx");
        let ring_fx: std::collections::BTreeMap<u64, f64> = masters
            .lines()
            .skip(1)
            .map(|l| l.split(',').collect::<Vec<_>>())
            .filter(|f| f[mi] == "1")
            .map(|f| (f[ci].parse().unwrap(), f[fxi].parse().unwrap()))
            .collect();
        let contacts = std::fs::read_to_string(r.out.join("shear-contacts.csv")).unwrap();
        let mut checked = 0;
        for l in contacts.lines().skip(1) {
            let f: Vec<f64> = l.split(',').map(|v| v.parse().unwrap()).collect();
            let want = ring_fx[&(f[0] as u64)];
            assert!(
                (f[4] - want).abs() <= 1e-9 * want.abs().max(1.0),
                "cycle {}: contacts sum {} vs masters.csv fx {want}",
                f[0],
                f[4]
            );
            if f[4] != 0.0 {
                assert!((f[5].abs() - f[4].abs() * f[6]).abs() <= 1e-9 * f[5].abs().max(1.0));
            }
            checked += 1;
        }
        assert!(checked >= 30);
        let mut worst_share: f64 = 0.0;
        let mut uplift_at_peak = 0.0;
        let p = peak(r);
        for x in shearing(r) {
            assert_eq!(x.ring_uplift, ring[&x.cycle] / 0.09, "cycle {}", x.cycle);
            assert_eq!(x.normal_stress_total, x.normal_stress + x.ring_uplift);
            let s = x.largest_contact_share.expect("a share at every row");
            assert!(s >= 0.0 && s.is_finite(), "share {s}");
            worst_share = worst_share.max(s);
            if x.shear_stress == p {
                uplift_at_peak = x.ring_uplift;
            }
        }
        eprintln!(
            "{:.0} kPa: peak {:.1} kPa, ring uplift at the peak {:.1} kPa, τ/(σ + uplift) {:.3}, largest single-contact share while shearing {:.2}",
            r.stress / 1e3,
            p / 1e3,
            uplift_at_peak / 1e3,
            p / (r.stress + uplift_at_peak),
            worst_share
        );
        assert!(shearing(r).count() >= 30);
    }
}

//! Issue 19 point 1: the air-void experiment of thesis §5.4 (Table 5.1) on the quick decks
//! `decks/airvoids-quick-<c>.deck` (curves a–f; written by `decks/gen-airvoids.py`,
//! docs/experiments.md says how they are scaled), two seeds each, run as a user runs them
//! (`bloks3d run DECK --seed S`), two at a time, one thread each, the first time a test needs
//! them (about 2.5 minutes on 2 cores, release profile: `cargo test --release --test airvoids`).

use bloks3d::campaign::responses::volume_centroid;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

mod common;

const CURVES: [char; 6] = ['a', 'b', 'c', 'd', 'e', 'f'];
const SEEDS: [u64; 2] = [20100, 20101];
/// The trimmed sample (the thesis's measure: everything below the cut, §5.4 step 4) and its
/// middle (5.25 cm from the wall, 3 cm from floor and cut); the decks' header comments.
const WHOLE: &str = "air_voids_cylinder(x=0.4, y=0.4, r=0.1525, z0=0.1, z1=0.25)";
const MIDDLE: &str = "air_voids_cylinder(x=0.4, y=0.4, r=0.1, z0=0.13, z1=0.22)";

struct Run {
    curve: char,
    seed: u64,
    out: PathBuf,
    whole: f64,
    middle: f64,
}

struct Runs {
    _dir: tempfile::TempDir,
    runs: Vec<Run>,
}

fn value(spec: &str, out: &Path) -> f64 {
    common::response(spec, out)
}

fn runs() -> &'static Runs {
    static RUNS: OnceLock<Runs> = OnceLock::new();
    RUNS.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
        // The slowest (curve a, the most stones) first, two at a time.
        let jobs: Vec<(char, u64)> = CURVES
            .iter()
            .flat_map(|&c| SEEDS.iter().map(move |&s| (c, s)))
            .collect();
        let plan: Vec<common::DeckRun> = jobs
            .iter()
            .map(|&(c, s)| common::DeckRun {
                label: format!("curve {c} seed {s}"),
                deck: root.join(format!("decks/airvoids-quick-{c}.deck")),
                out: dir.path().join(format!("{c}-{s}")),
                args: ["--threads", "1", "--quiet", "--seed", &s.to_string()]
                    .map(String::from)
                    .to_vec(),
            })
            .collect();
        common::run_decks_in_pairs(&plan);
        let mut runs = Vec::new();
        for (&(curve, seed), r) in jobs.iter().zip(&plan) {
            let out = r.out.clone();
            let (whole, middle) = (value(WHOLE, &out), value(MIDDLE, &out));
            eprintln!("curve {curve} seed {seed}: air voids {whole:.4} (middle {middle:.4})");
            runs.push(Run {
                curve,
                seed,
                out,
                whole,
                middle,
            });
        }
        Runs { _dir: dir, runs }
    })
}

/// One stone: its corners and faces.
type Stone = (Vec<[f64; 3]>, Vec<Vec<usize>>);

/// The free stones of a run's last VTK blocks file: corners and faces.
fn stones(out: &Path) -> Vec<Stone> {
    let pvd = std::fs::read_to_string(out.join("vtk/blocks.pvd")).unwrap();
    let last = pvd
        .lines()
        .filter_map(|l| l.split("file=\"").nth(1)?.split('"').next())
        .next_back()
        .unwrap()
        .to_string();
    let path = out.join("vtk").join(last);
    let (_, blocks) = bloks3d::io::vtk_read::read_blocks(&path).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let master = bloks3d::io::vtk_read::vtu_array(&text, "master").unwrap();
    blocks
        .iter()
        .zip(&master)
        .filter(|(_, m)| **m < 0.0)
        .map(|(b, _)| {
            (
                b.corners.iter().map(|p| [p.x, p.y, p.z]).collect(),
                b.faces.clone(),
            )
        })
        .collect()
}

/// The response is exact on the runs' own stones: a cylinder holding every stone gives the
/// total of their polyhedron volumes, and the sample cut into two halves at mid-height (and
/// into a core and a ring) gives the whole's solid volume in two parts.
#[test]
fn air_voids_of_the_runs_are_exact_volumes() {
    let pi = std::f64::consts::PI;
    for r in runs().runs.iter().filter(|r| r.seed == SEEDS[0]) {
        let all: f64 = stones(&r.out)
            .iter()
            .map(|(c, f)| volume_centroid(c, f).0)
            .sum();
        assert!(all > 0.0);
        let big = 1.0 - value("air_voids_cylinder(0.4, 0.4, 0.3, 0.0, 0.4)", &r.out);
        let vbig = pi * 0.09 * 0.4;
        assert!(
            ((big * vbig) - all).abs() < 1e-9 * all,
            "curve {}: {} against {all}",
            r.curve,
            big * vbig
        );
        let solid = |spec: &str, v: f64| (1.0 - value(spec, &r.out)) * v;
        let vw = pi * 0.1525f64.powi(2) * 0.15;
        let whole = (1.0 - r.whole) * vw;
        let lower = solid("air_voids_cylinder(0.4, 0.4, 0.1525, 0.1, 0.175)", vw / 2.0);
        let upper = solid(
            "air_voids_cylinder(0.4, 0.4, 0.1525, 0.175, 0.25)",
            vw / 2.0,
        );
        assert!(
            (lower + upper - whole).abs() < 1e-9 * whole,
            "curve {}: {lower} + {upper} against {whole}",
            r.curve
        );
        // Core r ≤ 0.1 and ring 0.1 ≤ r ≤ 0.1525 (the ring as the whole minus the core):
        // each a positive share, the core's a share of its area within the scatter.
        let core = solid(
            "air_voids_cylinder(0.4, 0.4, 0.1, 0.1, 0.25)",
            pi * 0.01 * 0.15,
        );
        assert!(core > 0.0 && core < whole, "curve {}", r.curve);
        // Stones leaning over the cut or the wall are clipped: the sample holds less than
        // the stones whose centroid lies in it.
        assert!(whole <= all * (1.0 + 1e-12));
    }
}

/// The boundaries loosen the packing (the wall effect): in every run the middle region, 5 cm
/// from the wall and 3 cm from the floor and the cut, holds less void than the whole trimmed
/// sample, whose loose layers at the floor, the wall and the cut (EHBK deletes every stone with
/// a corner above it, leaving the top layer half empty) weigh heavily in a sample only two to
/// seven stones tall. Every value is a packing of stones, between 0.25 and 0.75. (An earlier
/// form of this test asserted 0.30–0.60 on decks that dropped the stones at −50 m/s²; dropped
/// at the thesis's 9.8 m/s², §5.4 step 1, the quick samples are looser, up to 0.67 for curve e,
/// so the band was widened and the wall effect asserted instead; docs/experiments.md.)
#[test]
fn the_middle_of_every_sample_is_denser_than_the_whole() {
    let runs = &runs().runs;
    assert_eq!(runs.len(), CURVES.len() * SEEDS.len());
    for r in runs {
        assert!(
            (0.25..0.75).contains(&r.whole) && (0.25..0.75).contains(&r.middle),
            "curve {} seed {}: {} (middle {})",
            r.curve,
            r.seed,
            r.whole,
            r.middle
        );
        assert!(
            r.middle < r.whole,
            "curve {} seed {}: middle {} against whole {}",
            r.curve,
            r.seed,
            r.middle,
            r.whole
        );
    }
}

/// Table 5.1's trend from f to c: finer stones fill the voids of the coarse ones, so the
/// most uniform curve f has more air voids than curve c (the thesis's minimum); here the means
/// over the two seeds, on the whole trimmed sample. The other half of the thesis's trend, the
/// voids rising again from c to a as fines push the coarse stones apart, does not come out on
/// the quick samples: their voids fall steadily from e to a (the table printed here;
/// docs/experiments.md gives the figures and the full decks' result).
#[test]
fn the_most_uniform_curve_has_more_air_voids_than_curve_c() {
    let runs = &runs().runs;
    let mean = |c: char| {
        let v: Vec<f64> = runs
            .iter()
            .filter(|r| r.curve == c)
            .map(|r| r.whole)
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    let table: Vec<(char, f64)> = CURVES.iter().map(|&c| (c, mean(c))).collect();
    eprintln!("mean air voids by curve: {table:?}");
    assert!(mean('f') > mean('c'), "{table:?}");
}

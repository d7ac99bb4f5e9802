//! The method on a formula instead of DEM runs (fast): an effect hidden in synthetic data is
//! found, its parameter recovered, and data without one come back `none`. The integration
//! tests (tests/discrepancy.rs) do the same with real runs.

use super::analysis::analyse;
use super::candidates::{Candidate, DeckFacts};
use super::runs::{Model, Prediction, Request};
use super::study::{Condition, Study};

/// A "simulation" of a load-cell reading: y = tanφ·(load + 26) + 10·ln(kn/2e7), with the
/// friction and stiffness candidates changing tanφ and kn. The deck's values: 0.6 and 2e7.
/// With `stable`, a friction outside that range fails as an unstable run would.
#[derive(Default)]
struct Formula {
    stable: Option<(f64, f64)>,
}

impl Model for Formula {
    fn predict_each(
        &mut self,
        reqs: &[Request],
    ) -> anyhow::Result<Vec<Result<Prediction, String>>> {
        Ok(reqs
            .iter()
            .map(|r| {
                let load = LOADS[r.condition];
                let (mut tan, mut kn) = (0.6, 2e7);
                match &r.candidate {
                    Some((Candidate::Friction, v)) => tan = v[0],
                    Some((Candidate::Stiffness, v)) => kn = v[0],
                    _ => {}
                }
                if self.stable.is_some_and(|(lo, hi)| tan < lo || tan > hi) {
                    return Err(format!("stopped: unstable at tan φ = {tan}"));
                }
                Ok(Prediction::of(vec![
                    tan * (load + 26.0) + 10.0 * (kn / 2e7_f64).ln(),
                ]))
            })
            .collect())
    }
}

const LOADS: [f64; 5] = [100.0, 200.0, 300.0, 500.0, 800.0];

fn facts() -> DeckFacts {
    DeckFacts {
        nmat: 1,
        tan_phi_ref: 0.6,
        kn_ref: 2e7,
        bsizav: 0.0375,
        bsizmn: 0.03,
    }
}

/// Deterministic "noise" of about `sd` (a fixed sequence, so the test cannot flake).
const NOISE: [f64; 5] = [0.8, -1.1, 0.3, 1.4, -0.9];

fn study(values: impl Fn(f64) -> f64, sd: f64) -> Study {
    Study {
        file: "formula.toml".into(),
        deck: "formula.deck.in".into(),
        deck_text: String::new(),
        replicates: 1,
        response: "lateral_resistance(master=0, axis=x)".into(),
        variables: vec!["load".into()],
        conditions: LOADS
            .iter()
            .zip(NOISE)
            .map(|(&l, n)| Condition {
                values: vec![("load".into(), l.to_string())],
                measured: vec![values(l) + n * sd],
                sd: vec![sd],
            })
            .collect(),
        held_out: Vec::new(),
        candidates: vec![Candidate::Friction, Candidate::Stiffness],
        seed: 1,
        threads: 1,
        library: None,
        bounds: Vec::new(),
        grid: 7,
    }
}

#[test]
fn a_hidden_friction_is_named_and_recovered() {
    let s = study(|l| 0.45 * (l + 26.0), 2.0);
    let v = analyse(&s, &facts(), &mut Formula::default()).unwrap();
    assert!(v.discrepancy && v.p_value < 1e-6, "{v:?}");
    assert_eq!(v.cause, "friction");
    let p = v.parameter.as_ref().unwrap();
    assert!((p.value / 0.45 - 1.0).abs() < 0.02, "{p:?}");
    assert!(p.low < 0.45 && 0.45 < p.high, "{p:?}");
    assert!(v.gain > 0.9, "{}", v.gain);
}

#[test]
fn a_hidden_stiffness_is_named_and_recovered() {
    let s = study(|l| 0.6 * (l + 26.0) + 10.0 * 3.0_f64.ln(), 1.0);
    let v = analyse(&s, &facts(), &mut Formula::default()).unwrap();
    assert_eq!(v.cause, "stiffness", "{v:?}");
    let p = v.parameter.as_ref().unwrap();
    assert!((p.value / 6e7 - 1.0).abs() < 0.1, "{p:?}");
}

#[test]
fn noise_alone_is_no_discrepancy() {
    let s = study(|l| 0.6 * (l + 26.0), 1.0);
    let v = analyse(&s, &facts(), &mut Formula::default()).unwrap();
    assert!(!v.discrepancy, "{v:?}");
    assert_eq!(v.cause, "none");
    assert_eq!(v.gain, 0.0);
    assert!(v.parameter.is_none());
}

/// Without an `sd` column and without repeated rows the noise is unknown: the bias and trend
/// tests (t, Bonferroni) and the F test decide instead of χ².
#[test]
fn unknown_noise_uses_t_and_f_tests() {
    let mut s = study(|l| 0.45 * (l + 26.0), 2.0);
    for c in &mut s.conditions {
        c.sd.clear();
    }
    let v = analyse(&s, &facts(), &mut Formula::default()).unwrap();
    assert!(v.tests[0].method.contains("one-sample t"), "{:?}", v.tests);
    assert_eq!(v.cause, "friction");
    assert!(
        v.ranking[0]
            .improvement
            .as_ref()
            .unwrap()
            .method
            .contains("F")
    );
}

/// Runs that fail at part of the search grid (unstable above tan φ = 1.2 of the default
/// 0.2–1.8) narrow the search to the grid points that ran, and the friction is still found.
#[test]
fn failed_grid_runs_narrow_the_search_instead_of_dropping_the_candidate() {
    let s = study(|l| 0.45 * (l + 26.0), 2.0);
    let mut m = Formula {
        stable: Some((0.0, 1.2)),
    };
    let v = analyse(&s, &facts(), &mut m).unwrap();
    assert_eq!(v.cause, "friction", "{v:?}");
    let r = v
        .ranking
        .iter()
        .find(|r| r.candidate == "friction")
        .unwrap();
    assert!(r.note.is_empty(), "{}", r.note);
    assert!(
        r.bounds_note.contains("runs failed at 2 of 7 grid points")
            && r.bounds_note.contains("unstable"),
        "{}",
        r.bounds_note
    );
    let p = v.parameter.as_ref().unwrap();
    assert!((p.value / 0.45 - 1.0).abs() < 0.02, "{p:?}");
    // Nothing good enough left: the candidate is reported as failed, the others go on.
    let mut m = Formula {
        stable: Some((0.5, 0.7)),
    };
    let v = analyse(&s, &facts(), &mut m).unwrap();
    let r = v
        .ranking
        .iter()
        .find(|r| r.candidate == "friction")
        .unwrap();
    assert!(r.note.contains("leaving no box"), "{}", r.note);
}

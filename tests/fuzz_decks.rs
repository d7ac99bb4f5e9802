//! Issue 18 point 11: the deck fuzzer's property, in CI on the stable toolchain. Every input of
//! the seed corpus (`fuzz/seeds/`, the decks in `decks/`, and the crash inputs kept in
//! `fuzz/regressions/`) and a fixed budget of seeded mutations of them must satisfy what the
//! libFuzzer target `fuzz/fuzz_targets/deck.rs` checks: no panic anywhere in parse, validate,
//! render and fmt, in every dialect; and where a text parses without error, `parse(fmt(x)) ==
//! parse(x)`. The longer, coverage-guided run is
//! `cargo +nightly fuzz run deck fuzz/corpus/deck decks fuzz/seeds -- -max_total_time=600`
//! (docs/deck-format.md); an input it finds goes into `fuzz/regressions/` and is checked here.

use bloks3d::commands::registry;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};

mod common;
use common::root;

/// Mutants per CI run (a fixed budget: the same inputs on every machine).
const MUTANTS: usize = 4000;

/// The property with panics caught.
fn check(data: &[u8]) -> Result<(), String> {
    match std::panic::catch_unwind(|| registry::front_end_property(data)) {
        Ok(r) => r,
        Err(p) => Err(format!(
            "panic: {}",
            p.downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default()
        )),
    }
}

fn files_in(dir: &Path, ext: Option<&str>) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.is_file() && ext.is_none_or(|x| p.extension().is_some_and(|e| e == x)))
        .collect();
    v.sort();
    v
}

fn corpus() -> Vec<(PathBuf, Vec<u8>)> {
    let r = root();
    let mut paths = files_in(&r.join("fuzz/seeds"), None);
    paths.extend(files_in(&r.join("decks"), Some("deck")));
    paths.extend(
        files_in(&r.join("fuzz/regressions"), None)
            .into_iter()
            .filter(|p| p.file_name().is_none_or(|n| n != "README.md")),
    );
    paths
        .into_iter()
        .map(|p| {
            let b = std::fs::read(&p).expect("corpus file");
            (p, b)
        })
        .collect()
}

/// Tokens a deck is made of, for splicing.
const DICT: &[&str] = &[
    "INIT",
    "GENB",
    "GENM",
    "RUNN",
    "CHNG",
    "ABND",
    "RRST",
    "WRST",
    "EHBK",
    "CBLK",
    "AMAT",
    "CNFG",
    "AFRC",
    "AFDM",
    "AHFDM",
    "SKCT",
    "MBLK",
    "ZVEL",
    "LIBRARY",
    "FILE",
    "TIMESTEP",
    "GRAVITY",
    "-1",
    "0",
    "1",
    "2",
    "3",
    "1e400",
    "-0.0",
    "1.0.0E+07",
    "0x1",
    "99999999999",
    "//",
    "\n",
    " ",
    "\t",
    "\r",
    "nan",
];

/// One seeded mutation of `base`: byte flips, deletions, insertions, duplicated or dropped lines,
/// spliced tokens.
fn mutate(base: &[u8], rng: &mut ChaCha8Rng) -> Vec<u8> {
    let mut v = base.to_vec();
    for _ in 0..rng.random_range(1..5) {
        let n = v.len();
        match rng.random_range(0..6) {
            0 if n > 0 => {
                let i = rng.random_range(0..n);
                v[i] ^= 1 << rng.random_range(0..8);
            }
            1 if n > 0 => {
                let i = rng.random_range(0..n);
                let len = rng.random_range(1..16).min(n - i);
                v.drain(i..i + len);
            }
            2 => {
                let i = rng.random_range(0..=n);
                let t = DICT[rng.random_range(0..DICT.len())].as_bytes();
                v.splice(i..i, t.iter().copied());
            }
            3 | 4 => {
                let text = String::from_utf8_lossy(&v).into_owned();
                let mut lines: Vec<&str> = text.lines().collect();
                if !lines.is_empty() {
                    let i = rng.random_range(0..lines.len());
                    if rng.random_bool(0.5) {
                        lines.insert(i, lines[i]);
                    } else {
                        lines.remove(i);
                    }
                }
                v = lines.join("\n").into_bytes();
            }
            _ => {
                let i = rng.random_range(0..=n);
                let b: u8 = rng.random();
                v.insert(i, b);
            }
        }
    }
    v
}

#[test]
fn the_seed_corpus_keeps_the_fuzz_property() {
    let corpus = corpus();
    assert!(corpus.len() >= 10, "corpus: {} files", corpus.len());
    for (p, b) in &corpus {
        if let Err(e) = check(b) {
            panic!("{}: {e}", p.display());
        }
    }
}

#[test]
fn seeded_mutations_keep_the_fuzz_property() {
    let corpus = corpus();
    let mut rng = ChaCha8Rng::seed_from_u64(18);
    for k in 0..MUTANTS {
        let (p, base) = &corpus[rng.random_range(0..corpus.len())];
        let m = mutate(base, &mut rng);
        if let Err(e) = check(&m) {
            let keep = std::env::temp_dir().join(format!("bloks3d-fuzz-{k}.deck"));
            let _ = std::fs::write(&keep, &m);
            panic!(
                "mutant {k} of {}: {e}\nthe input is in {}: copy it into fuzz/regressions/ once fixed",
                p.display(),
                keep.display()
            );
        }
    }
}

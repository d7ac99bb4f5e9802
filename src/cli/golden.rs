//! `bloks3d golden [DECK...] [--bless]`: runs decks and compares their outputs with the trusted
//! ones in `golden/<deck>/` (io::golden), one verdict per file. Exit 0 when all agree, 1
//! otherwise. Default decks: every `decks/<name>.deck` with a folder `golden/<name>/`.
//!
//! Modes: exact (default; same build, bit-identical expected) and `--physics` (the tolerance
//! bands of `golden/<deck>/tolerances.csv` and summary figures of `summaries.csv`).

use crate::commands::Dialect;
use crate::commands::session::RunSettings;
use crate::interp::{self, RunControl};
use crate::io::golden::{self, Mode, Physics, Verdict};
use std::path::{Path, PathBuf};

/// The output files a golden folder keeps (no wall-clock values in them).
pub const BLESSED: &[&str] = &["history.csv", "masters.csv", "blocks.csv", "shear.csv"];

/// Arguments of `bloks3d golden`.
#[derive(clap::Args)]
pub struct Args {
    /// Decks to run (default: every deck with a folder in the golden folder).
    pub decks: Vec<PathBuf>,
    /// Write the outputs as the new goldens instead of comparing.
    #[arg(long)]
    pub bless: bool,
    /// Physics mode: tolerance bands and summary figures instead of bit-identity.
    #[arg(long)]
    pub physics: bool,
    /// The golden folder.
    #[arg(long, default_value = "golden")]
    pub golden_dir: PathBuf,
    /// The folder the decks are looked up in by name.
    #[arg(long, default_value = "decks")]
    pub decks_dir: PathBuf,
    /// Neither a progress bar nor progress lines.
    #[arg(long)]
    pub quiet: bool,
}

fn deck_name(p: &Path) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Runs the subcommand; returns the exit status.
pub fn run(args: Args) -> anyhow::Result<i32> {
    let mut decks = args.decks.clone();
    if decks.is_empty() {
        let mut names: Vec<String> = std::fs::read_dir(&args.golden_dir)
            .map_err(|e| anyhow::anyhow!("{}: {e}", args.golden_dir.display()))?
            .filter_map(|e| e.ok())
            .filter(|e| e.path().is_dir())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        decks = names
            .iter()
            .map(|n| args.decks_dir.join(format!("{n}.deck")))
            .collect();
    }
    // A bare name (`golden drop-quick`, or `drop-quick.deck`) is `decks/drop-quick.deck`.
    for d in &mut decks {
        if d.is_file() {
            continue;
        }
        let stem = if d.extension().is_some_and(|e| e == "deck") {
            d.with_extension("")
        } else {
            d.clone()
        };
        let by_name = args.decks_dir.join(format!("{}.deck", stem.display()));
        if by_name.is_file() {
            *d = by_name;
        } else {
            eprintln!(
                "error: no deck {} (looked for {} and {}); nothing was run",
                d.display(),
                d.display(),
                by_name.display()
            );
            return Ok(1);
        }
    }
    // Every deck has its golden folder (or --bless makes one) before anything runs.
    let mut missing = Vec::new();
    for deck in &decks {
        let gdir = args.golden_dir.join(deck_name(deck));
        if !gdir.is_dir() && !args.bless {
            missing.push(format!(
                "{}: no golden folder {}",
                deck.display(),
                gdir.display()
            ));
        }
    }
    if !missing.is_empty() {
        eprintln!(
            "error: {}: nothing to compare with, nothing was run (check a run by hand, then \
             bless it with `bloks3d golden --bless DECK`)",
            missing.join("; ")
        );
        return Ok(1);
    }
    let mut all_ok = true;
    for (k, deck) in decks.iter().enumerate() {
        let name = deck_name(deck);
        let gdir = args.golden_dir.join(&name);
        if !args.quiet {
            eprintln!(
                "golden {}/{}: {name}: running {} against {}",
                k + 1,
                decks.len(),
                deck.display(),
                gdir.display()
            );
        }
        let out =
            std::env::temp_dir().join(format!("bloks3d-golden-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&out);
        let text = std::fs::read_to_string(deck).unwrap_or_default();
        let directives = super::run::deck_directives(deck, &text)?;
        let library = directives
            .library
            .unwrap_or_else(|| super::run::default_library(deck));
        let mut settings = RunSettings::new(deck, &out, &library);
        settings.shear = directives.shear;
        settings.track = directives.track;
        let ctl = RunControl {
            dialect: Dialect::Auto,
            progress: super::run::progress(args.quiet),
            stop_after_cycles: None,
        };
        if let Err(e) = interp::run_deck(settings, &ctl) {
            println!("{name}: the run failed: {e}");
            all_ok = false;
            continue;
        }
        let result = compare_or_bless(&args, &name, &gdir, &out);
        let _ = std::fs::remove_dir_all(&out);
        all_ok &= result?;
    }
    Ok(if all_ok { 0 } else { 1 })
}

fn compare_or_bless(args: &Args, name: &str, gdir: &Path, out: &Path) -> anyhow::Result<bool> {
    let mut all_ok = true;
    {
        if args.bless {
            std::fs::create_dir_all(gdir)?;
            for f in BLESSED {
                let src = out.join(f);
                if src.is_file() {
                    std::fs::copy(&src, gdir.join(f))?;
                    println!("{name}: {f}: blessed");
                }
            }
            return Ok(true);
        }
        if !gdir.is_dir() {
            println!("{name}: no golden folder {}", gdir.display());
            return Ok(false);
        }
        let mode = if args.physics {
            Mode::Physics(Physics::load(gdir).map_err(|e| anyhow::anyhow!("{e}"))?)
        } else {
            Mode::Exact
        };
        for (file, v) in golden::compare_dirs(gdir, out, &mode)? {
            all_ok &= v.agrees();
            match &v {
                Verdict::Differs {
                    line,
                    column,
                    expected,
                    found,
                } => println!(
                    "{name}: {file}: differs at row {} (line {line}), column {column}: golden {expected}, found {found}",
                    line.saturating_sub(1)
                ),
                _ => println!("{name}: {file}: {v}"),
            }
        }
    }
    Ok(all_ok)
}

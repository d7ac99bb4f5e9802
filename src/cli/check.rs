//! `bloks3d check DECK...`: parse and validate decks; print every diagnostic (stderr) and one
//! summary line per stage (stdout). Exit status: 0 all valid, 1 some deck invalid, 2 some deck
//! unreadable.

use crate::commands::Dialect;
use crate::commands::registry::{self, ParseOptions};
use crate::deck::{SourceFile, render_all};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// Arguments of `bloks3d check`.
#[derive(clap::Args)]
pub struct Args {
    /// Deck files (a file may hold several decks one after another).
    #[arg(required = true)]
    pub decks: Vec<PathBuf>,
    /// Dialect: 2005 (thesis-era base), 2017 (with the later liwei forms) or auto.
    #[arg(long, value_enum, default_value_t = Dialect::Auto)]
    pub dialect: Dialect,
    /// Show errors only (no warnings or notes).
    #[arg(long)]
    pub errors_only: bool,
    /// The library, as `run --library` (default: the deck's `bloks3d-library` line, else as
    /// `run`).
    #[arg(long)]
    pub library: Option<PathBuf>,
    /// Accept a deck whose output is estimated beyond the limits (as `run`).
    #[arg(long)]
    pub allow_large_output: bool,
    /// Estimate the output without the VTK series (as `run --no-vtk`).
    #[arg(long)]
    pub no_vtk: bool,
}

/// Reads a deck file; invalid UTF-8 is replaced (the original reads bytes).
pub fn read_deck(path: &Path) -> std::io::Result<SourceFile> {
    let bytes = std::fs::read(path)?;
    Ok(SourceFile::new(
        path.display().to_string(),
        String::from_utf8_lossy(&bytes).into_owned(),
    ))
}

/// Runs the subcommand; returns the exit status.
pub fn run(args: Args) -> anyhow::Result<i32> {
    let color = std::io::stderr().is_terminal();
    let mut status = 0;
    for path in &args.decks {
        let src = match read_deck(path) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("{}: error: cannot read the deck: {e}", path.display());
                status = 2;
                continue;
            }
        };
        let checked = registry::check(
            &src,
            &ParseOptions {
                dialect: args.dialect,
            },
        );
        let shown: Vec<_> = checked
            .diags
            .iter()
            .filter(|d| !args.errors_only || d.is_error())
            .cloned()
            .collect();
        if !shown.is_empty() {
            eprintln!("{}", render_all(&shown, &src, color));
        }
        for s in &checked.summaries {
            println!("{}: {s}", src.name);
        }
        let mut errors = checked.errors();
        let warnings = checked.diags.len() - errors;
        if errors == 0 {
            errors += resources(path, &src, &checked.listing, &args);
        }
        if errors > 0 {
            println!(
                "{}: invalid: {errors} error(s), {warnings} warning(s) or note(s)",
                src.name
            );
            status = status.max(1);
        } else {
            println!(
                "{}: valid: {} stage(s), {warnings} warning(s) or note(s)",
                src.name,
                checked.summaries.len()
            );
        }
    }
    Ok(status)
}

/// What the deck needs beyond its text: the library it reads (error when missing), the memory
/// of its largest stage and the output of each RUNN (error beyond the limits). Prints the
/// estimates on stdout, the errors on stderr; returns the number of errors.
fn resources(path: &Path, src: &SourceFile, listing: &registry::Listing, args: &Args) -> usize {
    let mut errors = 0;
    let library = args.library.clone().unwrap_or_else(|| {
        super::run::deck_directives(path, &src.text)
            .ok()
            .and_then(|d| d.library)
            .unwrap_or_else(|| super::run::default_library(path))
    });
    if let Some(p) = super::preflight::library_problem(listing, &library) {
        eprintln!("{}: error: {p}", src.name);
        errors += 1;
    }
    if let Some(p) = super::preflight::tables_problem(listing, &crate::interp::deck_dir(path)) {
        eprintln!("{}: error: {p}", src.name);
        errors += 1;
    }
    let b = crate::cli::preflight::estimate(listing, !args.no_vtk);
    println!(
        "{}: memory: about {} (largest stage)",
        src.name,
        crate::io::budget::human_bytes(b.memory)
    );
    for r in &b.runns {
        println!("{}: {r}", src.name);
    }
    if let Some(p) =
        super::preflight::budget_problem(listing, !args.no_vtk, args.allow_large_output)
    {
        eprintln!("{}: error: {p}", src.name);
        errors += 1;
    }
    errors
}

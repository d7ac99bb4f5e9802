//! `bloks3d resume RESTART [--deck DECK] [--out OUT]`: continues a deck from exactly where a
//! restart written by `bloks3d run` left it (mid-RUNN included) to its end.

use crate::commands::Dialect;
use crate::interp::{self, RunControl};
use std::path::PathBuf;

/// Arguments of `bloks3d resume`.
#[derive(clap::Args)]
pub struct Args {
    /// The restart file (e.g. `decks/quick/quick_200`).
    pub restart: PathBuf,
    /// The deck (default: the path recorded in the restart). Its text must be the one the
    /// restart was written from.
    #[arg(long)]
    pub deck: Option<PathBuf>,
    /// The run folder (default: the one recorded in the restart).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Neither a progress bar nor progress lines.
    #[arg(long)]
    pub quiet: bool,
    /// Dialect of the deck.
    #[arg(long, value_enum, default_value_t = Dialect::Auto)]
    pub dialect: Dialect,
}

/// Runs the subcommand; returns the exit status.
pub fn run(args: Args) -> anyhow::Result<i32> {
    super::run::set_threads(args.threads);
    let ctl = RunControl {
        dialect: args.dialect,
        progress: super::run::progress(args.quiet),
        stop_after_cycles: None,
    };
    // The run folder the restart lies in (or --out): locked like a run's.
    let out = args.out.clone().unwrap_or_else(|| {
        args.restart
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .map_or_else(|| PathBuf::from("."), std::path::Path::to_path_buf)
    });
    let deck_for_lock = args.deck.clone().unwrap_or_else(|| args.restart.clone());
    let held = match super::preflight::hold(&out, &deck_for_lock, false, false) {
        Ok(h) => h,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(1);
        }
    };
    if let Err(e) = crate::io::interrupt::install() {
        eprintln!("warning: cannot handle SIGINT/SIGTERM: {e}");
    }
    let result = interp::resume(
        &args.restart,
        args.deck.as_deref(),
        args.out.as_deref(),
        &ctl,
    );
    super::run::finish(&args.restart, &out, &held, result, args.quiet)
}

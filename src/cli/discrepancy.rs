//! `bloks3d discrepancy STUDY.toml [--out DIR] [--jobs N]` (docs/discrepancy.md): what the
//! simulation gets wrong against measured data, the cause, and the gain of the extended model.

use std::path::PathBuf;

/// Arguments of `bloks3d discrepancy`.
#[derive(clap::Args)]
pub struct Args {
    /// The study file (TOML).
    study: PathBuf,
    /// Output folder (default: the study file's path without `.toml`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Runs at once (default: the core count divided by the study's threads per run).
    #[arg(long)]
    jobs: Option<usize>,
}

/// Runs the study; exit status 0 when it finished (whatever it found), 1 for a bad study file
/// or a failed run, 2 when the folder cannot be written or is in use.
pub fn run(a: Args) -> anyhow::Result<i32> {
    let out = a.out.clone().unwrap_or_else(|| a.study.with_extension(""));
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let jobs = a.jobs.unwrap_or(cores).max(1);
    match crate::discrepancy::run_study(&a.study, &out, jobs) {
        Ok(v) => {
            println!("discrepancy: {} (p = {:.3e})", v.discrepancy, v.p_value);
            match &v.parameter {
                Some(p) => println!(
                    "cause: {} ({} = {:.6e}, 95% interval {:.6e} .. {:.6e})",
                    v.cause, p.name, p.value, p.low, p.high
                ),
                None => println!("cause: none"),
            }
            println!(
                "held-out rmse: baseline {:.6e}, extended {:.6e}, gain {:.1}%",
                v.baseline_heldout_rmse,
                v.extended_heldout_rmse,
                100.0 * v.gain
            );
            println!("verdict: {}", out.join("verdict.json").display());
            println!("report: {}", out.join("report.md").display());
            Ok(0)
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            Ok(1)
        }
    }
}

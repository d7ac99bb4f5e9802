//! The command line: one file per subcommand. Each file owns its `Args` and its `run`.

use clap::{Parser, Subcommand};

pub mod bench;
pub mod campaign;
pub mod check;
pub mod discrepancy;
pub mod fmt;
pub mod golden;
pub mod gradation;
pub mod inspect;
pub mod plot;
pub mod preflight;
pub mod resume;
pub mod run;
pub mod shape;
pub mod stats;
pub mod track;

#[derive(Parser)]
#[command(
    name = "bloks3d",
    version,
    about = "Polyhedral DEM for railroad ballast (BLOKS3D in Rust)"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run a BLOKS3D deck.
    Run(run::Args),
    /// Parse and validate decks; one summary line per stage.
    Check(check::Args),
    /// Print a deck in canonical form with field comments.
    Fmt(fmt::Args),
    /// Continue a deck from a restart file.
    Resume(resume::Args),
    /// Print the header and state hash of a restart file.
    Inspect(inspect::Args),
    /// Compare a deck's outputs with golden outputs.
    Golden(golden::Args),
    /// Benchmark the engine (particle-steps per second).
    Bench(bench::Args),
    /// Particle shapes from imaging indices.
    Shape(shape::Args),
    /// Gradations: sampling and charts.
    Gradation(gradation::Args),
    /// The dynamic track model (thesis chapter 4).
    Track(track::Args),
    /// Statistics: envelopes, F-test, intervals, settlement laws, buckling, stiffness.
    Stats(stats::Args),
    /// Plot the histories of a run folder.
    Plot(plot::Args),
    /// Replicates and parameter sweeps of a deck template (local pool or Slurm array).
    Campaign(campaign::Args),
    /// Measured data against the simulation: the discrepancy, its cause, the gain.
    Discrepancy(discrepancy::Args),
}

/// Parses the command line, runs the subcommand and returns the process exit status.
pub fn main() -> i32 {
    let cli = Cli::parse();
    let result = match cli.cmd {
        Cmd::Run(a) => run::run(a),
        Cmd::Check(a) => check::run(a),
        Cmd::Fmt(a) => fmt::run(a),
        Cmd::Resume(a) => resume::run(a),
        Cmd::Inspect(a) => inspect::run(a),
        Cmd::Golden(a) => golden::run(a),
        Cmd::Bench(a) => bench::run(a),
        Cmd::Shape(a) => shape::run(a),
        Cmd::Gradation(a) => gradation::run(a),
        Cmd::Track(a) => track::run(a),
        Cmd::Stats(a) => stats::run(a),
        Cmd::Plot(a) => plot::run(a),
        Cmd::Campaign(a) => campaign::run(a),
        Cmd::Discrepancy(a) => discrepancy::run(a),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            2
        }
    }
}

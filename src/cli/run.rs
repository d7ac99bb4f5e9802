//! `bloks3d run DECK`: runs a deck into a run folder (outputs and restarts). Exit 0 when the
//! deck ran to its end, 1 when it is invalid or a command failed.

use super::preflight;
use crate::commands::Dialect;
use crate::commands::session::{DEFAULT_SEED, Progress, RunSettings};
pub use crate::interp::directives::{DeckDirectives, deck_directives, default_library};
use crate::interp::{self, RunControl};
use crate::io::shear::{self, Phase, ShearRow};
pub use crate::io::shear::{PEAK_DROP, Peak};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// Arguments of `bloks3d run`.
#[derive(clap::Args)]
pub struct Args {
    /// The deck file (one or more stages).
    pub deck: PathBuf,
    /// Run folder for outputs and restarts (default: a folder named after the deck, beside it:
    /// `decks/shearbox.deck` runs into `decks/shearbox/`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Blocks tracked into OUT/blocks.csv, e.g. `--track 0,5,7`.
    #[arg(long, value_delimiter = ',')]
    pub track: Vec<usize>,
    /// Neither a progress bar nor progress lines.
    #[arg(long)]
    pub quiet: bool,
    /// Seed of the RNG that GENB LIBRARY draws from (a bloks3d extension).
    #[arg(long, default_value_t = DEFAULT_SEED)]
    pub seed: u64,
    /// The library file (the original's 4th argument). Default: `libraries/poly12.lib` in the
    /// deck's folder or its parent, else `poly12.lib` beside the deck.
    #[arg(long)]
    pub library: Option<PathBuf>,
    /// Dialect of the deck: 2005, 2017 or auto.
    #[arg(long, value_enum, default_value_t = Dialect::Auto)]
    pub dialect: Dialect,
    /// Write the original's output and plot files (`OUT/<deck>.out`, `OUT/<deck>.plt`).
    #[arg(long)]
    pub legacy: bool,
    /// Write the appendix C MATLAB inputs `OUT/vect.txt` and `OUT/v3d.dat`.
    #[arg(long)]
    pub matlab: bool,
    /// No VTK series.
    #[arg(long)]
    pub no_vtk: bool,
    /// Direct shear box masters `LOWER:UPPER:AREA[:PLATE]` (e.g. `0:1:0.09:2`): writes
    /// OUT/shear.csv (shear displacement, shear stress, normal stress) and OUT/shear.png.
    #[arg(long)]
    pub shear: Option<crate::io::shear::ShearBox>,
    /// Run even when the deck's output is estimated beyond the limits (20,000 files or 20 GB).
    #[arg(long)]
    pub allow_large_output: bool,
    /// Run into a folder that holds the results of another deck (they are replaced).
    #[arg(long)]
    pub reuse_out: bool,
}

/// The default run folder of a deck: its path without the extension.
pub fn default_out(deck: &Path) -> PathBuf {
    deck.with_extension("")
}

/// Progress mode from `--quiet` and whether stderr is a terminal.
pub fn progress(quiet: bool) -> Progress {
    if quiet {
        Progress::Quiet
    } else if std::io::stderr().is_terminal() {
        Progress::Bar
    } else {
        Progress::Lines
    }
}

/// Sets the rayon pool size (0: default).
pub fn set_threads(n: usize) {
    if n > 0 {
        let _ = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global();
    }
}

/// Runs the subcommand; returns the exit status.
pub fn run(args: Args) -> anyhow::Result<i32> {
    set_threads(args.threads);
    // An unreadable deck is reported by the interpreter with its own message.
    let text = std::fs::read_to_string(&args.deck).unwrap_or_default();
    let directives = match deck_directives(&args.deck, &text) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(1);
        }
    };
    let shear = args.shear.or(directives.shear);
    let settings = RunSettings {
        out: args.out.clone().unwrap_or_else(|| default_out(&args.deck)),
        library: args
            .library
            .clone()
            .or(directives.library)
            .unwrap_or_else(|| default_library(&args.deck)),
        deck_path: args.deck.clone(),
        deck_hash: String::new(),
        seed: args.seed,
        track: if args.track.is_empty() {
            directives.track.clone()
        } else {
            args.track.clone()
        },
        legacy: args.legacy,
        matlab: args.matlab,
        vtk: !args.no_vtk,
        threads: args.threads,
        shear,
    };
    let ctl = RunControl {
        dialect: args.dialect,
        progress: progress(args.quiet),
        stop_after_cycles: None,
    };
    let out = settings.out.clone();
    // Everything that can be known before the run folder is touched.
    let listing = match interp::load_deck(&args.deck, args.dialect, std::io::stderr().is_terminal())
    {
        Ok(l) => l,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(if matches!(e, interp::InterpError::Read { .. }) {
                2
            } else {
                1
            });
        }
    };
    let track = settings.track.clone();
    let problem = preflight::library_problem(&listing, &settings.library)
        .or_else(|| preflight::tables_problem(&listing, &crate::interp::deck_dir(&args.deck)))
        .or_else(|| preflight::targets_problem(&listing, shear.as_ref(), &track))
        .or_else(|| preflight::budget_problem(&listing, settings.vtk, args.allow_large_output));
    if let Some(p) = problem {
        eprintln!("error: {}: {p}; nothing was run", args.deck.display());
        return Ok(1);
    }
    let held = match preflight::hold(&out, &args.deck, true, args.reuse_out) {
        Ok(h) => h,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(1);
        }
    };
    if !held.removed.is_empty() && !args.quiet {
        eprintln!(
            "{}: removed {} file(s) left by an interrupted write: {}",
            out.display(),
            held.removed.len(),
            held.removed.join(", ")
        );
    }
    if let Err(e) = crate::io::interrupt::install() {
        eprintln!("warning: cannot handle SIGINT/SIGTERM: {e}");
    }
    let result = interp::run_deck(settings, &ctl);
    finish(&args.deck, &out, &held, result, args.quiet)
}

/// Reports the end of a run or resume: the summary, the state hash, the shear summary and
/// plot (the run's `--shear`, from the restart on a resume); an error also into `OUT/run.log`;
/// an interrupted run says how to resume (exit 130 or 143).
pub fn finish(
    deck: &Path,
    out: &Path,
    held: &preflight::Held,
    result: Result<interp::Finished, interp::InterpError>,
    quiet: bool,
) -> anyhow::Result<i32> {
    match result {
        Ok(f) => {
            if !quiet {
                eprintln!(
                    "{}: done: {} cycles, {} blocks, outputs in {}",
                    deck.display(),
                    f.cycles,
                    f.blocks,
                    out.display()
                );
            }
            println!("state_hash: {}", f.state_hash);
            if let Some(p) = preflight::tracked_rows_problem(out, &f.track) {
                held.log_fatal(&p);
                eprintln!("error: {p}");
                return Ok(1);
            }
            if f.shear.is_some()
                && let Err(e) = shear_plot(out)
            {
                held.log_fatal(&e.to_string());
                eprintln!("error: {e}");
                return Ok(1);
            }
            Ok(0)
        }
        Err(interp::InterpError::Command { source, .. })
            if matches!(*source, crate::commands::RunError::Interrupted { .. }) =>
        {
            let crate::commands::RunError::Interrupted {
                signal,
                cycle,
                restart,
            } = *source
            else {
                unreachable!("matched above")
            };
            let msg = format!(
                "{}: interrupted by {} after cycle {cycle}; restart written: {}\nresume with: \
                 bloks3d resume {}",
                deck.display(),
                crate::io::interrupt::name(signal),
                restart.display(),
                restart.display()
            );
            held.log_fatal(&msg);
            eprintln!("{msg}");
            Ok(crate::io::interrupt::exit_status(signal))
        }
        Err(e) => {
            held.log_fatal(&e.to_string());
            eprintln!("error: {e}");
            Ok(1)
        }
    }
}

/// Plots OUT/shear.csv as OUT/shear.png (shear and normal stress against shear displacement,
/// kPa and mm) and prints the end summary: the peak (a maximum followed by a drop of
/// [`PEAK_DROP`]) or that there is none within the travel, and what tells whether it is the
/// sample's strength ([`shear_report`]).
pub fn shear_plot(out: &Path) -> anyhow::Result<()> {
    let path = out.join("shear.csv");
    let rows = shear::read_shear_csv(&path).map_err(anyhow::Error::msg)?;
    let Some(peak) = shear::peak(&rows) else {
        anyhow::bail!(
            "{}: no row with a shear displacement: did the LOWER master of --shear move?",
            path.display()
        );
    };
    match peak {
        Peak::At {
            displacement,
            stress,
        } => {
            println!("peak_shear_stress_kpa: {:.1}", stress / 1e3);
            println!("peak_shear_displacement_mm: {:.2}", displacement * 1e3);
        }
        Peak::NoneWithin {
            travel,
            displacement,
            max,
        } => println!(
            "peak_shear_stress_kpa: none (no peak within the travel of {:.2} mm; the largest \
             shear stress, {:.1} kPa at {:.2} mm, is not followed by a drop of {}%)",
            travel * 1e3,
            max / 1e3,
            displacement * 1e3,
            PEAK_DROP * 100.0
        ),
    }
    shear_report(out, &rows, &peak);
    let mm_kpa = |f: fn(&ShearRow) -> f64| -> Vec<(f64, f64)> {
        rows.iter()
            .map(|r| (r.displacement * 1e3, f(r) / 1e3))
            .collect()
    };
    super::plot::line_chart_png(
        &out.join("shear.png"),
        "direct shear: stress against shear displacement",
        "shear displacement (mm)",
        "stress (kPa)",
        &[
            ("shear stress".to_string(), mm_kpa(|r| r.shear_stress)),
            ("normal stress".to_string(), mm_kpa(|r| r.normal_stress)),
        ],
    )
}

/// Prints what tells whether the peak is the sample's strength (docs/shearbox.md): at the peak
/// (`..._at_peak`; at the largest shear stress, `..._at_max`, when there is no peak), the
/// plate's and the total normal stress, the ring uplift, τ/σ for both, the largest single
/// contact's share; the largest share over the shearing rows above half that stress; the
/// dilation over the travel; and, from `history.csv`, the unbalanced-force ratio and kinetic
/// energy at the last print row before shearing starts.
fn shear_report(out: &Path, rows: &[ShearRow], peak: &Peak) {
    let at = if peak.is_peak() { "peak" } else { "max" };
    let (_, tau) = peak.point();
    let shearing: Vec<&ShearRow> = rows.iter().filter(|r| r.phase == Phase::Shearing).collect();
    let Some((_, r)) = shear::peak_row(rows) else {
        return;
    };
    if r.normal_stress > 0.0 {
        println!("tau_over_sigma_at_{at}: {:.3}", tau / r.normal_stress);
    }
    println!("ring_uplift_at_{at}_kpa: {:.1}", r.ring_uplift / 1e3);
    println!(
        "normal_stress_total_at_{at}_kpa: {:.1}",
        r.normal_stress_total / 1e3
    );
    if r.normal_stress_total > 0.0 {
        println!(
            "tau_over_sigma_total_at_{at}: {:.3}",
            tau / r.normal_stress_total
        );
    }
    if let Some(s) = r.largest_contact_share {
        println!("largest_contact_share_at_{at}: {s:.3}");
    }
    // Over the shearing rows that carry at least half the largest shear stress (the share of a
    // small force says little).
    let worst = shearing
        .iter()
        .filter(|x| x.shear_stress >= 0.5 * tau)
        .filter_map(|x| x.largest_contact_share)
        .fold(0.0f64, f64::max);
    println!("largest_contact_share_max_above_half_{at}: {worst:.3}");
    // The upper half's whole horizontal reaction (ring + plate): its own maximum (not a peak test).
    if let Some(t) = shearing
        .iter()
        .max_by(|a, b| a.shear_stress_total.total_cmp(&b.shear_stress_total))
    {
        println!(
            "max_shear_stress_total_kpa: {:.1}",
            t.shear_stress_total / 1e3
        );
        if t.normal_stress_total > 0.0 {
            println!(
                "tau_total_over_sigma_total_at_its_max: {:.3}",
                t.shear_stress_total / t.normal_stress_total
            );
        }
    }
    // The last print row before the first shearing row.
    let Some(first) = rows.iter().position(|r| r.phase == Phase::Shearing) else {
        return;
    };
    let Some(start) = first.checked_sub(1).map(|k| &rows[k]) else {
        return;
    };
    if let (Some(z0), Some(z1)) = (
        start.vertical_displacement,
        rows.last().and_then(|r| r.vertical_displacement),
    ) {
        println!("dilation_over_the_travel_mm: {:.2}", (z1 - z0) * 1e3);
    }
    let start = start.cycle;
    let Ok(h) = std::fs::read_to_string(out.join("history.csv")) else {
        return;
    };
    let mut lines = h.lines();
    let head: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = |n: &str| head.iter().position(|x| *x == n);
    let (Some(ci), Some(ki), Some(ui)) = (
        col("cycle"),
        col("kinetic_energy"),
        col("unbalanced_force_ratio"),
    ) else {
        return;
    };
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        if f.get(ci).and_then(|v| v.parse::<u64>().ok()) == Some(start) {
            println!(
                "at_shear_start: cycle {start}, kinetic_energy {} J, unbalanced_force_ratio {}",
                f.get(ki).unwrap_or(&"?"),
                f.get(ui).unwrap_or(&"?")
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_peak_is_a_maximum_followed_by_a_drop() {
        use crate::io::shear::shear_peak;
        let rising = [(1.0, 100.0), (2.0, 150.0), (3.0, 180.0)];
        assert_eq!(
            shear_peak(&rising),
            Some(Peak::NoneWithin {
                travel: 3.0,
                displacement: 3.0,
                max: 180.0
            })
        );
        let peaked = [(1.0, 100.0), (2.0, 200.0), (3.0, 170.0)];
        assert_eq!(
            shear_peak(&peaked),
            Some(Peak::At {
                displacement: 2.0,
                stress: 200.0
            })
        );
        assert_eq!(shear_peak(&[]), None);
    }

    #[test]
    fn deck_directives_are_read_from_comments() {
        let text = "// a deck\n// bloks3d-library: ../libraries/x.lib\n//bloks3d-shear: 0:1:0.09:2\n  // bloks3d-track: 3, 5,7\n1\nRUNN\n";
        let d = deck_directives(Path::new("decks/a.deck"), text).unwrap();
        assert_eq!(d.library, Some(PathBuf::from("decks/../libraries/x.lib")));
        let b = d.shear.unwrap();
        assert_eq!((b.moving, b.held, b.area, b.plate), (0, 1, 0.09, Some(2)));
        assert_eq!(d.track, [3, 5, 7]);
        // A deck without directives: nothing.
        let none = deck_directives(Path::new("a.deck"), "1\nRUNN\n").unwrap();
        assert_eq!(none, DeckDirectives::default());
    }

    #[test]
    fn malformed_deck_directives_name_the_line() {
        let e = deck_directives(Path::new("a.deck"), "1\n// bloks3d-shear: 0:1\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("a.deck:2: bloks3d-shear:") && e.contains("LOWER:UPPER:AREA"),
            "{e}"
        );
        let e = deck_directives(Path::new("a.deck"), "// bloks3d-track: 1,x\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("a.deck:1") && e.contains("'x'"), "{e}");
        let e = deck_directives(Path::new("a.deck"), "// bloks3d-library:\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("a.deck:1") && e.contains("library path"), "{e}");
    }
}

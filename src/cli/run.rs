//! `bloks3d run DECK`: runs a deck into a run folder (outputs and restarts). Exit 0 when the
//! deck ran to its end, 1 when it is invalid or a command failed.

use super::preflight;
use crate::commands::Dialect;
use crate::commands::session::{DEFAULT_SEED, Progress, RunSettings};
pub use crate::interp::directives::{DeckDirectives, deck_directives, default_library};
use crate::interp::{self, RunControl};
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
    finish(
        &args.deck,
        &out,
        &held,
        result,
        args.quiet,
        shear.is_some(),
        &track,
    )
}

/// Reports the end of a run or resume: the summary, the state hash, the shear plot; an error
/// also into `OUT/run.log`; an interrupted run says how to resume (exit 130 or 143).
pub fn finish(
    deck: &Path,
    out: &Path,
    held: &preflight::Held,
    result: Result<interp::Finished, interp::InterpError>,
    quiet: bool,
    shear: bool,
    track: &[usize],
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
            if let Some(p) = preflight::tracked_rows_problem(out, track) {
                held.log_fatal(&p);
                eprintln!("error: {p}");
                return Ok(1);
            }
            if shear && let Err(e) = shear_plot(out) {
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

/// Plots OUT/shear.csv as OUT/shear.png (shear stress against shear displacement, kPa and mm)
/// and prints the peak shear stress.
pub fn shear_plot(out: &Path) -> anyhow::Result<()> {
    let text = std::fs::read_to_string(out.join("shear.csv"))?;
    let mut pts = Vec::new();
    let mut normal = Vec::new();
    // The issue-15 columns, when the file has them: (mm, uplift kPa, total normal kPa, share,
    // total shear kPa).
    let mut extra: Vec<(f64, f64, f64, Option<f64>, f64)> = Vec::new();
    let mut cycles = Vec::new();
    for l in text.lines().skip(1) {
        let f: Vec<&str> = l.split(',').collect();
        let c: Vec<f64> = f.iter().take(7).filter_map(|v| v.parse().ok()).collect();
        if c.len() >= 5 {
            pts.push((c[2] * 1e3, c[3] / 1e3));
            normal.push((c[2] * 1e3, c[4] / 1e3));
            cycles.push(c[0] as u64);
        }
        if let (true, Some(total)) = (c.len() == 7, f.get(8).and_then(|v| v.parse::<f64>().ok())) {
            extra.push((
                c[2] * 1e3,
                c[5] / 1e3,
                c[6] / 1e3,
                f.get(7).and_then(|v| v.parse().ok()),
                total / 1e3,
            ));
        }
    }
    shear_report(out, &pts, &normal, &extra, &cycles);
    // The peak while shearing (rows with a shear displacement), not the impact of the plate.
    let shearing: Vec<(f64, f64)> = pts.iter().copied().filter(|p| p.0 > 0.0).collect();
    match shear_peak(&shearing) {
        None => anyhow::bail!(
            "{}: no row with a shear displacement: did the LOWER master of --shear move?",
            out.join("shear.csv").display()
        ),
        Some(Peak::At { mm, kpa }) => {
            println!("peak_shear_stress_kpa: {kpa:.1}");
            println!("peak_shear_displacement_mm: {mm:.2}");
        }
        Some(Peak::NoneWithin { travel_mm, max_kpa }) => println!(
            "peak_shear_stress_kpa: none (no peak within the travel of {travel_mm:.2} mm; the \
             largest shear stress, {max_kpa:.1} kPa, is not followed by a drop of {}%)",
            PEAK_DROP * 100.0
        ),
    }
    super::plot::line_chart_png(
        &out.join("shear.png"),
        "direct shear: stress against shear displacement",
        "shear displacement (mm)",
        "stress (kPa)",
        &[
            ("shear stress".to_string(), pts),
            ("normal stress".to_string(), normal),
        ],
    )
}

/// Prints what tells whether the peak is the sample's strength (docs/shearbox.md): at the
/// largest shear stress while shearing, the plate's and the total normal stress, the ring
/// uplift, τ/σ for both, the largest single contact's share; the largest share over the
/// shearing rows above half that stress; and, from `history.csv`, the unbalanced-force ratio and kinetic energy at the
/// last print row before shearing starts.
fn shear_report(
    out: &Path,
    pts: &[(f64, f64)],
    normal: &[(f64, f64)],
    extra: &[(f64, f64, f64, Option<f64>, f64)],
    cycles: &[u64],
) {
    let Some(i) = pts
        .iter()
        .enumerate()
        .filter(|(_, p)| p.0 > 0.0)
        .max_by(|a, b| a.1.1.total_cmp(&b.1.1))
        .map(|(i, _)| i)
    else {
        return;
    };
    let (tau, sigma) = (pts[i].1, normal[i].1);
    if sigma > 0.0 {
        println!("tau_over_sigma_at_peak: {:.3}", tau / sigma);
    }
    if let Some(&(_, uplift, total, share, _)) = extra.get(i) {
        println!("ring_uplift_at_peak_kpa: {uplift:.1}");
        println!("normal_stress_total_at_peak_kpa: {total:.1}");
        if total > 0.0 {
            println!("tau_over_sigma_total_at_peak: {:.3}", tau / total);
        }
        if let Some(s) = share {
            println!("largest_contact_share_at_peak: {s:.3}");
        }
        // Over the shearing rows that carry at least half the largest shear stress (the share
        // of a small force says little).
        let worst = extra
            .iter()
            .zip(pts)
            .filter(|(e, p)| e.0 > 0.0 && p.1 >= 0.5 * tau)
            .filter_map(|(e, _)| e.3)
            .fold(0.0f64, f64::max);
        println!("largest_contact_share_max_above_half_peak: {worst:.3}");
        // The upper half's whole horizontal reaction (ring + plate), its own peak.
        let peak_total = extra
            .iter()
            .filter(|e| e.0 > 0.0)
            .map(|e| (e.4, e.2))
            .max_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((t, n)) = peak_total {
            println!("peak_shear_stress_total_kpa: {t:.1}");
            if n > 0.0 {
                println!("tau_total_over_sigma_total_at_its_peak: {:.3}", t / n);
            }
        }
    }
    // The last print row before the first shearing row.
    let Some(first) = pts.iter().position(|p| p.0 > 0.0) else {
        return;
    };
    let Some(&start) = first.checked_sub(1).and_then(|k| cycles.get(k)) else {
        return;
    };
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

/// The drop after the maximum that makes it a peak (a fraction of the maximum).
pub const PEAK_DROP: f64 = 0.02;

/// The peak of a shear curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Peak {
    /// The maximum, followed by a drop of at least [`PEAK_DROP`] of it.
    At {
        /// Shear displacement (mm).
        mm: f64,
        /// Shear stress (kPa).
        kpa: f64,
    },
    /// The stress never drops that much after its maximum within the travel.
    NoneWithin {
        /// The travel (mm).
        travel_mm: f64,
        /// The largest stress (kPa).
        max_kpa: f64,
    },
}

/// The peak of `(displacement mm, stress kPa)` rows in order of displacement; `None` without
/// rows.
pub fn shear_peak(rows: &[(f64, f64)]) -> Option<Peak> {
    let (i, &(mm, kpa)) = rows
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.1.total_cmp(&b.1.1).then(b.0.cmp(&a.0)))?;
    let drop = rows[i..].iter().any(|r| r.1 <= kpa - PEAK_DROP * kpa.abs());
    Some(if drop {
        Peak::At { mm, kpa }
    } else {
        Peak::NoneWithin {
            travel_mm: rows.last().map_or(0.0, |r| r.0),
            max_kpa: kpa,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_peak_is_a_maximum_followed_by_a_drop() {
        let rising = [(1.0, 100.0), (2.0, 150.0), (3.0, 180.0)];
        assert_eq!(
            shear_peak(&rising),
            Some(Peak::NoneWithin {
                travel_mm: 3.0,
                max_kpa: 180.0
            })
        );
        let peaked = [(1.0, 100.0), (2.0, 200.0), (3.0, 170.0)];
        assert_eq!(
            shear_peak(&peaked),
            Some(Peak::At {
                mm: 2.0,
                kpa: 200.0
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

//! `bloks3d bench`: the engine on a settled pile of random ~24-corner polyhedra (issue 3
//! point 9), or on whole decks (`--deck`). Prints particle-steps per second, contacts per
//! block, the time split between neighbour search, contact detection, forces and integration,
//! and bytes per block, for each thread count asked for, then the scaling of the rate against
//! the first thread count. With `--repeat R` every thread count is timed R times, the thread
//! counts taking turns (1, 2, 1, 2, ...) from the same state, and the median is reported with
//! the range, so that a machine's drift (frequency, other load) hits every count alike.

use crate::engine::World;
use crate::engine::scenario::{PileSpec, dropped_pile};
use anyhow::Context;
use std::time::Instant;

/// Arguments of `bloks3d bench`.
#[derive(clap::Args)]
pub struct Args {
    /// Number of polyhedra in the pile.
    #[arg(long, default_value_t = 2000)]
    pub blocks: usize,
    /// Timed steps per thread count.
    #[arg(long, default_value_t = 200)]
    pub steps: u64,
    /// Thread counts to time, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    pub threads: Vec<usize>,
    /// Corners per polyhedron before hulling.
    #[arg(long, default_value_t = 24)]
    pub corners: usize,
    /// Settling steps before timing (under 200 m/s² gravity with global damping, then
    /// `--settle-steps / 4` more at 9.81 m/s²).
    #[arg(long, default_value_t = 8000)]
    pub settle_steps: u64,
    /// RNG seed of the pile.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Save the settled pile to this file (bincode state) for later runs.
    #[arg(long)]
    pub save_pile: Option<std::path::PathBuf>,
    /// Load a settled pile saved with `--save-pile` instead of building one.
    #[arg(long)]
    pub load_pile: Option<std::path::PathBuf>,
    /// Library of this many random prototypes, each stone a scaled copy of one (shapes shared,
    /// as GENB LIBRARY builds them); 0 gives every stone its own shape.
    #[arg(long, default_value_t = 0)]
    pub prototypes: usize,
    /// Full check of every candidate pair every cycle (no rough update between full checks).
    #[arg(long)]
    pub full_checks: bool,
    /// Timed rounds; each round times every thread count once, in turn. The median is reported.
    #[arg(long, default_value_t = 3)]
    pub repeat: usize,
    /// Time whole decks instead of the pile (repeatable): each deck runs into a temporary run
    /// folder (no VTK, no progress), and the rate is live blocks at the end × cycles / wall
    /// time (outputs and restarts included).
    #[arg(long)]
    pub deck: Vec<std::path::PathBuf>,
    /// The library of `--deck` runs (default: as `bloks3d run` finds it).
    #[arg(long)]
    pub library: Option<std::path::PathBuf>,
}

/// The phases of the cycle as shares of `total` seconds.
fn phase_split(tm: &crate::engine::StepTimings, total: f64) -> String {
    let total = total.max(1e-12);
    let pct = |d: std::time::Duration| 100.0 * d.as_secs_f64() / total;
    format!(
        "neighbour search {:.1}%, detection {:.1}%, forces {:.1}%, integration {:.1}%, other {:.1}%",
        pct(tm.neighbour_search),
        pct(tm.detection),
        pct(tm.forces),
        pct(tm.integration),
        pct(tm.other)
    )
}

/// Median and range of a set of rates.
fn median_range(v: &[f64]) -> (f64, f64, f64) {
    let mut s = v.to_vec();
    s.sort_by(|a, b| a.total_cmp(b));
    let n = s.len();
    if n == 0 {
        return (0.0, 0.0, 0.0);
    }
    let med = if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    };
    (med, s[0], s[n - 1])
}

fn pools(threads: &[usize]) -> anyhow::Result<Vec<(usize, rayon::ThreadPool)>> {
    threads
        .iter()
        .map(|&t| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .map(|p| (t, p))
                .context("building the thread pool")
        })
        .collect()
}

/// Prints the scaling line from (threads, median rate) pairs.
fn print_scaling(rates: &[(usize, f64)]) {
    if let Some(&(t0, ps0)) = rates.first()
        && rates.len() > 1
    {
        let line: Vec<String> = rates
            .iter()
            .map(|&(t, ps)| format!("{t} threads {:.2}x", ps / ps0.max(1e-12)))
            .collect();
        println!(
            "scaling against {t0} threads (medians): {}",
            line.join(", ")
        );
    }
}

/// `--deck`: each deck run whole, per thread count, `--repeat` rounds.
fn run_decks(args: &Args) -> anyhow::Result<i32> {
    use crate::commands::session::RunSettings;
    use crate::interp::{RunControl, run_deck_session};
    let pools = pools(&args.threads)?;
    let mut status = 0;
    for deck in &args.deck {
        let text = std::fs::read_to_string(deck)
            .with_context(|| format!("reading deck {}", deck.display()))?;
        let directives = crate::interp::directives::deck_directives(deck, &text)?;
        let library = args
            .library
            .clone()
            .or(directives.library.clone())
            .unwrap_or_else(|| crate::interp::directives::default_library(deck));
        println!(
            "deck {} (library {}): {} round(s) of {:?} threads",
            deck.display(),
            library.display(),
            args.repeat.max(1),
            args.threads
        );
        let mut rates: Vec<Vec<f64>> = vec![Vec::new(); pools.len()];
        let mut hashes: Vec<String> = Vec::new();
        for round in 0..args.repeat.max(1) {
            for (k, (threads, pool)) in pools.iter().enumerate() {
                let dir = std::env::temp_dir()
                    .join(format!("bloks3d-bench-{}-{round}-{k}", std::process::id()));
                let _ = std::fs::remove_dir_all(&dir);
                let mut settings = RunSettings::new(deck, &dir, &library);
                settings.vtk = false;
                settings.threads = *threads;
                settings.shear = directives.shear;
                let ctl = RunControl {
                    dialect: crate::commands::Dialect::Auto,
                    progress: crate::commands::session::Progress::Quiet,
                    stop_after_cycles: None,
                };
                let t = Instant::now();
                let (session, fin) = pool
                    .install(|| run_deck_session(settings, &ctl))
                    .map_err(|e| anyhow::anyhow!("{}: {e}", deck.display()))?;
                let secs = t.elapsed().as_secs_f64().max(1e-12);
                let _ = std::fs::remove_dir_all(&dir);
                let ps = fin.blocks as f64 * fin.cycles as f64 / secs;
                rates[k].push(ps);
                let split = session
                    .world
                    .as_ref()
                    .map(|w| {
                        let tm = w.timings();
                        let tot = tm.integration
                            + tm.neighbour_search
                            + tm.detection
                            + tm.forces
                            + tm.other;
                        format!(
                            "; last stage: {}; contacts/block {:.2}",
                            phase_split(&tm, tot.as_secs_f64()),
                            w.contact_count() as f64 / w.block_count().max(1) as f64
                        )
                    })
                    .unwrap_or_default();
                println!(
                    "  round {} threads {threads}: {} cycles, {} blocks, {secs:.2} s, {ps:.0} particle-steps/s{split}",
                    round + 1,
                    fin.cycles,
                    fin.blocks
                );
                hashes.push(fin.state_hash);
            }
        }
        let mut med = Vec::new();
        for (k, (threads, _)) in pools.iter().enumerate() {
            let (m, lo, hi) = median_range(&rates[k]);
            println!("  threads {threads}: median {m:.0} particle-steps/s (range {lo:.0}-{hi:.0})");
            med.push((*threads, m));
        }
        print_scaling(&med);
        if hashes.windows(2).all(|w| w[0] == w[1]) {
            println!(
                "  final state_hash {} on every run",
                hashes.first().map(String::as_str).unwrap_or("-")
            );
        } else {
            eprintln!(
                "error: {}: final state hashes differ between runs",
                deck.display()
            );
            status = 1;
        }
    }
    Ok(status)
}

/// Builds and settles the pile (or loads it).
fn pile(args: &Args) -> anyhow::Result<World> {
    if let Some(path) = &args.load_pile {
        let bytes =
            std::fs::read(path).with_context(|| format!("reading pile {}", path.display()))?;
        let (mut w, _): (World, usize) =
            bincode::serde::decode_from_slice(&bytes, bincode::config::standard()).with_context(
                || {
                    format!(
                        "{}: not a pile saved by `bench --save-pile`",
                        path.display()
                    )
                },
            )?;
        w.refresh_derived();
        return Ok(w);
    }
    let mut w = dropped_pile(&PileSpec {
        blocks: args.blocks,
        corners: args.corners,
        seed: args.seed,
        gravity: 200.0,
        kn: 2e6,
        agitation: 0.05,
        drop_speed: 0.2,
        gldgrt: 0.02,
        prototypes: args.prototypes,
    })?;
    w.begin_run();
    let t = Instant::now();
    w.run(args.settle_steps, |_| true)?;
    w.set_gravity(nalgebra::Vector3::new(0.0, 0.0, -9.81));
    w.run(args.settle_steps / 4, |_| true)?;
    eprintln!(
        "settled {} blocks in {} steps ({:.1} s): {} contacts, kinetic energy {:.3e} J",
        w.block_count(),
        args.settle_steps + args.settle_steps / 4,
        t.elapsed().as_secs_f64(),
        w.contact_count(),
        w.kinetic_energy()
    );
    if let Some(path) = &args.save_pile {
        std::fs::write(path, w.state_bytes())
            .with_context(|| format!("writing pile {}", path.display()))?;
    }
    Ok(w)
}

/// Runs the subcommand; returns the exit status.
pub fn run(args: Args) -> anyhow::Result<i32> {
    if !args.deck.is_empty() {
        return run_decks(&args);
    }
    let settled = pile(&args)?;
    let n = settled.block_count();
    println!(
        "pile: {n} blocks, {:.1} corners per block, {} contacts ({:.2} per block), {} candidate pairs",
        settled
            .blocks()
            .iter()
            .filter(|b| b.alive)
            .map(|b| b.shape.corners.len())
            .sum::<usize>() as f64
            / n.max(1) as f64,
        settled.contact_count(),
        settled.contact_count() as f64 / n.max(1) as f64,
        settled.slots().len()
    );
    let pools = pools(&args.threads)?;
    let mut hashes = Vec::new();
    let mut rates: Vec<Vec<f64>> = vec![Vec::new(); pools.len()];
    for round in 0..args.repeat.max(1) {
        for (k, (threads, pool)) in pools.iter().enumerate() {
            let mut w = settled.clone();
            w.refresh_derived();
            w.set_rough_update(!args.full_checks);
            let (secs, timings) = pool.install(|| -> anyhow::Result<_> {
                // One warm-up step (lists built, caches warm), then timing.
                w.step()?;
                w.reset_timings();
                let t = Instant::now();
                w.run(args.steps, |_| true)?;
                Ok((t.elapsed().as_secs_f64(), w.timings()))
            })?;
            let ps = (n as f64 * args.steps as f64) / secs;
            println!(
                "round {} threads {threads}: {ps:.0} particle-steps/s ({:.3} ms/step); {}; {} rebuilds; contacts/block {:.2}",
                round + 1,
                1e3 * secs / args.steps as f64,
                phase_split(&timings, secs),
                timings.rebuilds,
                w.contact_count() as f64 / n.max(1) as f64
            );
            hashes.push((*threads, w.state_hash_hex()));
            rates[k].push(ps);
        }
    }
    let mut med = Vec::new();
    for (k, (threads, _)) in pools.iter().enumerate() {
        let (m, lo, hi) = median_range(&rates[k]);
        println!("threads {threads}: median {m:.0} particle-steps/s (range {lo:.0}-{hi:.0})");
        med.push((*threads, m));
    }
    print_scaling(&med);
    let m = settled.memory_breakdown();
    let per = |x: usize| x as f64 / n.max(1) as f64;
    println!(
        "memory: {:.0} bytes per block: block records and corners {:.0}, shapes {:.0}, contact state {:.0} ({} B per pair slot), neighbour search {:.0}",
        per(settled.memory_bytes()),
        per(m.blocks),
        per(m.shapes),
        per(m.contacts),
        std::mem::size_of::<crate::engine::PairSlot>(),
        per(m.scratch)
    );
    for (t, h) in hashes.iter().take(pools.len()) {
        println!(
            "state_hash after {} steps on {t} threads: {h}",
            args.steps + 1
        );
    }
    let same = hashes.windows(2).all(|w| w[0].1 == w[1].1);
    if !same {
        eprintln!("error: state hashes differ between thread counts");
        return Ok(1);
    }
    Ok(0)
}

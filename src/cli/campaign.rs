//! `bloks3d campaign CAMPAIGN.toml`: replicates and parameter sweeps of a deck template on a
//! local pool of member processes or as a Slurm job array; `campaign collect CAMPAIGN_OUT`
//! `campaign member CAMPAIGN_OUT ID` and `campaign response RUN SPEC...` (docs/campaigns.md).

use crate::campaign::{Campaign, collect, member, pool, slurm};
use clap::Subcommand;
use std::path::{Path, PathBuf};

/// Arguments of `bloks3d campaign`.
#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct Args {
    #[command(subcommand)]
    sub: Option<Sub>,
    /// The campaign file (TOML).
    #[arg(required = true)]
    campaign: Option<PathBuf>,
    /// Output folder (default: the campaign file's `out`, else its path without extension).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Member processes at once (default: the core count divided by the threads per run).
    #[arg(long)]
    jobs: Option<usize>,
    /// Write a Slurm job-array script and submit it when `sbatch` is on PATH.
    #[arg(long)]
    slurm: bool,
    /// With --slurm: write the script only.
    #[arg(long, requires = "slurm")]
    dry_run: bool,
    /// With --slurm: wait until the array has left the queue (squeue), then collect.
    #[arg(long, requires = "slurm")]
    wait: bool,
    /// No progress display.
    #[arg(long)]
    quiet: bool,
}

#[derive(Subcommand)]
enum Sub {
    /// Build campaign.csv, summary.csv and plots/ from the members' folders.
    Collect {
        /// The campaign output folder.
        out: PathBuf,
    },
    /// Run (or resume, or skip when done) one member in the foreground: what each Slurm
    /// array task runs.
    Member {
        /// The campaign output folder.
        out: PathBuf,
        /// The member id (its folder name, e.g. s0-r1).
        id: String,
    },
    /// Read responses (docs/campaigns.md "Responses") from one finished run folder, e.g.
    /// `air_voids_cylinder(x=0.4, y=0.4, r=0.1525, z0=0.1, z1=0.71)`; one `spec = value`
    /// line each.
    Response {
        /// The run folder (`bloks3d run --out`).
        run: PathBuf,
        /// The responses.
        #[arg(required = true)]
        specs: Vec<String>,
    },
}

/// `campaign response RUN SPEC...`: each response's value, or its error (exit status 1).
fn responses(run: &Path, specs: &[String]) -> anyhow::Result<i32> {
    let mut code = 0;
    for spec in specs {
        match crate::campaign::responses::Response::parse(spec) {
            Err(e) => {
                eprintln!("error: {e}");
                code = 1;
            }
            Ok(r) => match r.extract(run) {
                Ok(v) => println!("{spec} = {v}"),
                Err(e) => {
                    eprintln!("error: {spec}: {e}");
                    code = 1;
                }
            },
        }
    }
    Ok(code)
}

fn report(out: &Path) -> anyhow::Result<i32> {
    let c = collect::collect(out)?;
    let (done, failed, pending) = c.counts;
    for r in c.rows.iter().filter(|r| r.status == "failed") {
        println!("failed: {}: {}", r.id, r.message);
    }
    for r in c
        .rows
        .iter()
        .filter(|r| r.status == "done" && !r.message.is_empty())
    {
        println!("response errors: {}: {}", r.id, r.message);
    }
    println!("members: {done} done, {failed} failed, {pending} pending");
    println!("campaign: {}", out.join("campaign.csv").display());
    println!("summary: {}", out.join("summary.csv").display());
    Ok(if failed + pending > 0 { 1 } else { 0 })
}

/// Runs the subcommand; returns the exit status (0: every member done; 1: a bad campaign
/// file, or members failed or still pending).
pub fn run(args: Args) -> anyhow::Result<i32> {
    match args.sub {
        Some(Sub::Collect { out }) => return report(&out),
        Some(Sub::Member { out, id }) => {
            let r = member::run_one(&out, &id)?;
            println!("{id}: {}", r.status);
            if !r.message.is_empty() {
                println!("message: {}", r.message);
            }
            if !r.state_hash.is_empty() {
                println!("state_hash: {}", r.state_hash);
            }
            return Ok(if r.status == "done" { 0 } else { 1 });
        }
        Some(Sub::Response { run, specs }) => return responses(&run, &specs),
        None => {}
    }
    let Some(file) = args.campaign.clone() else {
        anyhow::bail!("expected a campaign file, or `collect` / `member`");
    };
    let c = match Campaign::read(&file, args.out.as_deref()) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e:#}");
            return Ok(1);
        }
    };
    // One campaign process per folder: taken before the member folders are touched.
    std::fs::create_dir_all(&c.out)?;
    pool::lock(&c.out)?;
    let r = launch(&c, &file, &args);
    pool::unlock(&c.out);
    r
}

fn launch(c: &Campaign, file: &Path, args: &Args) -> anyhow::Result<i32> {
    let out = c.prepare()?;
    let plan = &c.plan;
    println!(
        "campaign: {} members ({} parameter sets × replicates), {} thread(s) each, into {}",
        plan.members.len(),
        plan.members.iter().map(|m| m.set + 1).max().unwrap_or(0),
        plan.threads,
        out.display()
    );
    if args.slurm {
        let name = file
            .file_stem()
            .map_or("campaign".into(), |s| s.to_string_lossy().into_owned());
        let s = slurm::write(
            plan,
            &out,
            &std::env::current_exe()?,
            &format!("bloks3d-{name}"),
        )?;
        println!("sbatch script: {}", s.script.display());
        println!("member list: {} ({} tasks)", s.members.display(), s.tasks);
        if s.tasks == 0 {
            println!("every member is done: nothing to submit");
            return report(&out);
        }
        if args.dry_run {
            println!("dry run: submit with `sbatch {}`", s.script.display());
            return Ok(0);
        }
        if !slurm::on_path("sbatch") {
            println!(
                "sbatch is not on PATH: submit with `sbatch {}`, then `bloks3d campaign collect {}`",
                s.script.display(),
                out.display()
            );
            return Ok(0);
        }
        let id = slurm::submit(&s)?;
        println!("submitted: job {id}");
        if args.wait {
            slurm::wait(&id)?;
            return report(&out);
        }
        println!("when it ends: bloks3d campaign collect {}", out.display());
        return Ok(0);
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let jobs = args.jobs.unwrap_or((cores / plan.threads).max(1));
    let p = pool::run(plan, &out, jobs, args.quiet)?;
    println!(
        "pool: {} run now, {} failed, {} already done ({jobs} at a time)",
        p.done, p.failed, p.skipped
    );
    report(&out)
}

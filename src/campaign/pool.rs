//! The local pool: up to `jobs` member processes at once, started and watched from this
//! (the main) thread, with an indicatif line per running member and an overall bar with ETA.

use super::Plan;
use super::member::{self, Action, Record};
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::collections::VecDeque;
use std::io::IsTerminal;
use std::path::Path;
use std::process::Child;
use std::time::{Duration, Instant};

/// What the pool did.
#[derive(Debug, Default)]
pub struct PoolReport {
    /// Members skipped (already done).
    pub skipped: usize,
    /// Members that finished now.
    pub done: usize,
    /// Members that failed now.
    pub failed: usize,
}

struct Running {
    idx: usize,
    child: Child,
    start: Instant,
    bar: ProgressBar,
}

/// The last progress line of a member's log (`stage 1/2, RUNN 1/3, deck 45% ...: cycle ...` or
/// a command line).
fn last_progress(dir: &Path) -> String {
    use std::io::{Read, Seek, SeekFrom};
    let Ok(mut f) = std::fs::File::open(dir.join(member::LOG_FILE)) else {
        return String::new();
    };
    let len = f.metadata().map_or(0, |m| m.len());
    let _ = f.seek(SeekFrom::Start(len.saturating_sub(2048)));
    let mut buf = String::new();
    let mut bytes = Vec::new();
    if f.read_to_end(&mut bytes).is_ok() {
        buf = String::from_utf8_lossy(&bytes).into_owned();
    }
    buf.lines()
        .rev()
        .find(|l| !l.trim().is_empty())
        .map(|l| {
            // "stage 1/2, RUNN 1/3, deck 45% (...), ETA 12 s: cycle ..." → the part before ": cycle"
            let l = l.trim();
            l.split(": cycle")
                .next()
                .unwrap_or(l)
                .chars()
                .take(70)
                .collect()
        })
        .unwrap_or_default()
}

/// The lock file of a campaign output folder while a local pool runs on it.
pub const LOCK_FILE: &str = "campaign.lock";

/// Takes `OUT/campaign.lock` (this process's id). A lock left by a process that no longer runs
/// (a killed campaign) is taken over; one held by a live `bloks3d` process is an error.
pub fn lock(out: &Path) -> anyhow::Result<()> {
    let path = out.join(LOCK_FILE);
    if let Ok(text) = std::fs::read_to_string(&path)
        && let Ok(pid) = text.trim().parse::<u32>()
        && pid != std::process::id()
    {
        let cmd = std::fs::read(format!("/proc/{pid}/cmdline")).unwrap_or_default();
        let cmd = String::from_utf8_lossy(&cmd);
        if cmd.contains("bloks3d") && cmd.contains("campaign") {
            anyhow::bail!(
                "{}: another campaign (process {pid}) is running on this folder",
                path.display()
            );
        }
    }
    std::fs::write(&path, std::process::id().to_string())?;
    Ok(())
}

/// Removes the lock taken by [`lock`].
pub fn unlock(out: &Path) {
    let _ = std::fs::remove_file(out.join(LOCK_FILE));
}

/// Runs every member of `plan` in `out` that is not done, `jobs` at a time (the caller holds
/// the folder's [`lock`]). A member that fails is recorded and the others go on.
pub fn run(plan: &Plan, out: &Path, jobs: usize, quiet: bool) -> anyhow::Result<PoolReport> {
    let mut report = PoolReport::default();
    let mut queue: VecDeque<(usize, Action)> = VecDeque::new();
    for (i, m) in plan.members.iter().enumerate() {
        match member::action(m, &out.join(&m.id)) {
            Action::Skip(_) => report.skipped += 1,
            a => queue.push_back((i, a)),
        }
    }
    let tty = std::io::stderr().is_terminal() && !quiet;
    let lines = !quiet && !tty;
    let multi = MultiProgress::with_draw_target(if tty {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    });
    let total = multi.add(ProgressBar::new(queue.len() as u64));
    total.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{bar:30}] {pos}/{len} members, ETA {eta}  {msg}",
        )
        .map_err(|e| anyhow::anyhow!("{e}"))?
        .progress_chars("=> "),
    );
    if report.skipped > 0 {
        total.set_message(format!("{} already done", report.skipped));
    }
    let member_style =
        ProgressStyle::with_template("  {spinner} {prefix:.bold} {elapsed:>4} {msg}")
            .map_err(|e| anyhow::anyhow!("{e}"))?;
    let say = |s: String| {
        if lines {
            eprintln!("{s}");
        } else if tty {
            multi.suspend(|| eprintln!("{s}"));
        }
    };
    let mut running: Vec<Running> = Vec::new();
    let jobs = jobs.max(1);
    while !queue.is_empty() || !running.is_empty() {
        while running.len() < jobs
            && let Some((idx, a)) = queue.pop_front()
        {
            let m = &plan.members[idx];
            let dir = out.join(&m.id);
            let what = match &a {
                Action::Resume(r) => format!(
                    "resume from {}",
                    r.file_name()
                        .map_or(String::new(), |n| n.to_string_lossy().into_owned())
                ),
                _ => "run".to_string(),
            };
            let spawned = member::command(plan, m, &dir, &a).and_then(|mut c| Ok(c.spawn()?));
            match spawned {
                Ok(child) => {
                    let bar = multi.insert_before(&total, ProgressBar::new_spinner());
                    bar.set_style(member_style.clone());
                    bar.set_prefix(m.id.clone());
                    bar.set_message(what.clone());
                    say(format!("{}: {what} (seed {})", m.id, m.seed));
                    running.push(Running {
                        idx,
                        child,
                        start: Instant::now(),
                        bar,
                    });
                }
                Err(e) => {
                    let r = Record {
                        status: "failed".into(),
                        seed: m.seed,
                        message: format!("cannot start the member process: {e:#}"),
                        ..Record::default()
                    };
                    std::fs::write(dir.join(member::RECORD_FILE), toml::to_string(&r)?)?;
                    say(format!("{}: failed: {}", m.id, r.message));
                    report.failed += 1;
                    total.inc(1);
                }
            }
        }
        std::thread::sleep(Duration::from_millis(100));
        let mut k = 0;
        while k < running.len() {
            let r = &mut running[k];
            let m = &plan.members[r.idx];
            let dir = out.join(&m.id);
            match r.child.try_wait()? {
                None => {
                    r.bar.set_message(last_progress(&dir));
                    r.bar.tick();
                    k += 1;
                }
                Some(status) => {
                    let rec = member::finish(m, &dir, status, r.start.elapsed().as_secs_f64())?;
                    r.bar.finish_and_clear();
                    multi.remove(&r.bar);
                    if rec.status == "done" {
                        report.done += 1;
                        say(format!(
                            "{}: done in {:.1} s, state_hash {}",
                            m.id, rec.wall_s, rec.state_hash
                        ));
                    } else {
                        report.failed += 1;
                        say(format!("{}: failed: {}", m.id, rec.message));
                    }
                    total.inc(1);
                    running.swap_remove(k);
                }
            }
        }
    }
    total.finish_and_clear();
    Ok(report)
}

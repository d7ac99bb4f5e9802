//! One member of a campaign: its folder, what to do next (skip, run, resume), the child
//! process (`bloks3d run` or `bloks3d resume`, exactly as a user would start it) and the record
//! it leaves, `<member>/member.toml`.

use super::{MemberPlan, Plan};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};

/// The record file of a member folder.
pub const RECORD_FILE: &str = "member.toml";
/// The member process's stdout (its last line is `state_hash: ...`).
pub const STDOUT_FILE: &str = "stdout.txt";
/// The member process's stderr (progress lines, errors), appended over attempts.
pub const LOG_FILE: &str = "member.log";

/// What a finished attempt recorded.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// `done` or `failed`.
    pub status: String,
    /// The seed it ran with.
    pub seed: u64,
    /// The final world's `state_hash` (done members).
    pub state_hash: String,
    /// Wall time of the attempt that finished it, s.
    pub wall_s: f64,
    /// Why it failed (empty when done).
    pub message: String,
    /// Attempts so far (runs and resumes).
    pub attempts: u32,
}

/// What to do with a member.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// Finished with a recorded state_hash: nothing to do.
    Skip(Record),
    /// No restart: run the deck from the start.
    Run,
    /// Continue from its latest restart.
    Resume(PathBuf),
}

/// Reads a member's record, if any.
pub fn read_record(dir: &Path) -> Option<Record> {
    let text = std::fs::read_to_string(dir.join(RECORD_FILE)).ok()?;
    toml::from_str(&text).ok()
}

fn write_record(dir: &Path, r: &Record) -> anyhow::Result<()> {
    let text = toml::to_string(r)?;
    crate::io::restart::write_atomically(&dir.join(RECORD_FILE), text.as_bytes())?;
    Ok(())
}

/// The `state_hash:` line of a member's stdout.
pub fn stdout_hash(dir: &Path) -> Option<String> {
    let text = std::fs::read_to_string(dir.join(STDOUT_FILE)).ok()?;
    text.lines()
        .rev()
        .find_map(|l| l.strip_prefix("state_hash: "))
        .map(|h| h.trim().to_string())
}

/// The restart of `dir` furthest into the deck (by stage, command, cycle in RUNN), if any.
pub fn latest_restart(dir: &Path) -> Option<PathBuf> {
    let mut best: Option<((usize, usize, u64, bool), PathBuf)> = None;
    for e in std::fs::read_dir(dir).ok()?.flatten() {
        let p = e.path();
        // A name starting with '.' is never a restart: it is a run folder's own file, such as
        // the temporary a killed run left half-renamed (whole, but not the run's restart).
        if !p.is_file() || e.file_name().to_string_lossy().starts_with('.') {
            continue;
        }
        // Restarts start with the magic; skip other files before decoding anything.
        let mut magic = [0u8; 8];
        let ok = std::fs::File::open(&p)
            .and_then(|mut f| std::io::Read::read_exact(&mut f, &mut magic))
            .is_ok();
        if !ok || &magic != crate::io::restart::MAGIC {
            continue;
        }
        let Ok(h) = crate::io::restart::read_header_verified(&p) else {
            continue;
        };
        let key = (
            h.position.stage,
            h.position.command,
            h.position.cycle_in_runn,
            h.position.command_done,
        );
        if best.as_ref().is_none_or(|b| key > b.0) {
            best = Some((key, p));
        }
    }
    best.map(|b| b.1)
}

/// What to do next with member `m` in `dir`: a done record with the same seed whose
/// state_hash is the one the run printed is skipped; otherwise resume from the latest restart,
/// or run from the start.
pub fn action(m: &MemberPlan, dir: &Path) -> Action {
    if let Some(r) = read_record(dir)
        && r.status == "done"
        && r.seed == m.seed
        && !r.state_hash.is_empty()
        && stdout_hash(dir).as_deref() == Some(r.state_hash.as_str())
    {
        return Action::Skip(r);
    }
    match latest_restart(dir) {
        Some(p) => Action::Resume(p),
        None => Action::Run,
    }
}

/// The child process of an action (not Skip): `bloks3d run` or `bloks3d resume`, stdout into
/// `stdout.txt`, stderr appended to `member.log`. On Linux the child is killed when the
/// process that starts it dies (so start it from a thread that outlives it).
pub fn command(
    plan: &Plan,
    m: &MemberPlan,
    dir: &Path,
    action: &Action,
) -> anyhow::Result<Command> {
    // A member of a killed campaign may still be on its way out (its parent's death sends it
    // SIGKILL): give it a few seconds to let go of its run folder before starting again.
    let t0 = std::time::Instant::now();
    while crate::io::runlock::live_holder(dir).is_some()
        && t0.elapsed() < std::time::Duration::from_secs(10)
    {
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let exe = std::env::current_exe()?;
    let mut c = Command::new(exe);
    let deck = dir.join(&plan.deck_name);
    let threads = plan.threads.to_string();
    match action {
        Action::Run => {
            c.arg("run").arg(&deck).arg("--out").arg(dir);
            c.args(["--seed", &m.seed.to_string(), "--threads", &threads]);
            if let Some(l) = &m.library {
                c.arg("--library").arg(l);
            }
        }
        Action::Resume(r) => {
            c.arg("resume")
                .arg(r)
                .arg("--deck")
                .arg(&deck)
                .arg("--out")
                .arg(dir);
            c.args(["--threads", &threads]);
        }
        Action::Skip(_) => anyhow::bail!("member {} is done: nothing to start", m.id),
    }
    let stdout = std::fs::File::create(dir.join(STDOUT_FILE))?;
    let log = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(dir.join(LOG_FILE))?;
    {
        use std::io::Write;
        let mut l = &log;
        writeln!(
            l,
            "== bloks3d campaign: {}",
            match action {
                Action::Run => "run from the start".to_string(),
                Action::Resume(r) => format!("resume from {}", r.display()),
                Action::Skip(_) => String::new(),
            }
        )?;
    }
    c.stdin(Stdio::null())
        .stdout(Stdio::from(stdout))
        .stderr(Stdio::from(log));
    die_with_parent(&mut c);
    Ok(c)
}

#[cfg(target_os = "linux")]
fn die_with_parent(c: &mut Command) {
    use std::os::unix::process::CommandExt;
    // SAFETY: prctl, getppid and _exit are async-signal-safe; nothing is allocated between
    // fork and exec.
    let parent = std::process::id() as libc::pid_t;
    unsafe {
        c.pre_exec(move || {
            if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL as libc::c_ulong) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            // The parent may have died before prctl took effect.
            if libc::getppid() != parent {
                libc::_exit(137);
            }
            Ok(())
        });
    }
}

#[cfg(not(target_os = "linux"))]
fn die_with_parent(_c: &mut Command) {}

/// The error of a failed attempt: the last `error:` line of its log (with what follows), else
/// the last line, else the exit status.
fn failure_message(dir: &Path, status: ExitStatus) -> String {
    let log = std::fs::read_to_string(dir.join(LOG_FILE)).unwrap_or_default();
    let attempt = log.rsplit("== bloks3d campaign:").next().unwrap_or("");
    let lines: Vec<&str> = attempt
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .collect();
    let why = match status.code() {
        Some(c) => format!("exit status {c}"),
        None => {
            use std::os::unix::process::ExitStatusExt;
            format!("killed by signal {}", status.signal().unwrap_or(0))
        }
    };
    if let Some(i) = lines
        .iter()
        .rposition(|l| l.trim_start().starts_with("error"))
    {
        let msg: Vec<&str> = lines[i..].iter().take(6).map(|l| l.trim()).collect();
        format!("{} ({why})", msg.join(" "))
    } else if let Some(l) = lines.last() {
        format!("{} ({why})", l.trim())
    } else {
        why
    }
}

/// Records the end of an attempt and returns the record.
pub fn finish(
    m: &MemberPlan,
    dir: &Path,
    status: ExitStatus,
    wall_s: f64,
) -> anyhow::Result<Record> {
    let attempts = read_record(dir).map_or(0, |r| r.attempts) + 1;
    let hash = stdout_hash(dir);
    let r = match (status.success(), hash) {
        (true, Some(h)) => Record {
            status: "done".into(),
            seed: m.seed,
            state_hash: h,
            wall_s,
            message: String::new(),
            attempts,
        },
        (true, None) => Record {
            status: "failed".into(),
            seed: m.seed,
            state_hash: String::new(),
            wall_s,
            message: "the run ended without printing its state_hash".into(),
            attempts,
        },
        (false, _) => Record {
            status: "failed".into(),
            seed: m.seed,
            state_hash: String::new(),
            wall_s,
            message: failure_message(dir, status),
            attempts,
        },
    };
    write_record(dir, &r)?;
    Ok(r)
}

/// Runs one member to its end in this process's foreground (a Slurm array task, or
/// `bloks3d campaign member` by hand): skip, resume or run, then record.
pub fn run_one(out: &Path, id: &str) -> anyhow::Result<Record> {
    let plan = Plan::read(out)?;
    let m = plan.member(id)?;
    let dir = out.join(&m.id);
    let a = action(m, &dir);
    if let Action::Skip(r) = a {
        return Ok(r);
    }
    let t0 = std::time::Instant::now();
    let status = command(&plan, m, &dir, &a)?.status()?;
    finish(m, &dir, status, t0.elapsed().as_secs_f64())
}

//! Slurm job arrays: one array task per member not yet done, each running
//! `bloks3d campaign member CAMPAIGN_OUT ID` (which runs or resumes the member exactly as the
//! local pool does), `--cpus-per-task` = threads per run.

use super::Plan;
use super::member::{self, Action};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The files written for one submission.
#[derive(Debug)]
pub struct Script {
    /// `OUT/slurm/campaign.sbatch`.
    pub script: PathBuf,
    /// `OUT/slurm/members.txt`: line k+1 is array task k's member.
    pub members: PathBuf,
    /// How many array tasks.
    pub tasks: usize,
}

fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// Writes the member list (members not done) and the sbatch script into `OUT/slurm/`.
/// `exe` is the bloks3d binary the tasks run (it must be reachable from the compute nodes).
pub fn write(plan: &Plan, out: &Path, exe: &Path, name: &str) -> anyhow::Result<Script> {
    let dir = out.join("slurm");
    std::fs::create_dir_all(&dir)?;
    let todo: Vec<&str> = plan
        .members
        .iter()
        .filter(|m| !matches!(member::action(m, &out.join(&m.id)), Action::Skip(_)))
        .map(|m| m.id.as_str())
        .collect();
    let members = dir.join("members.txt");
    let mut list = todo.join("\n");
    list.push('\n');
    std::fs::write(&members, list)?;
    let s = &plan.slurm;
    let mut t = String::from("#!/bin/bash\n");
    t += &format!(
        "# bloks3d campaign {}: one array task per member in members.txt\n",
        plan.campaign
    );
    t += &format!("#SBATCH --job-name={name}\n");
    let throttle = s.max_running.map_or(String::new(), |n| format!("%{n}"));
    t += &format!(
        "#SBATCH --array=0-{}{throttle}\n",
        todo.len().saturating_sub(1)
    );
    t += "#SBATCH --ntasks=1\n";
    t += &format!("#SBATCH --cpus-per-task={}\n", plan.threads);
    t += &format!("#SBATCH --output={}/%A_%a.out\n", dir.display());
    for (key, v) in [
        ("partition", &s.partition),
        ("time", &s.time),
        ("mem", &s.mem),
        ("account", &s.account),
    ] {
        if let Some(v) = v {
            t += &format!("#SBATCH --{key}={v}\n");
        }
    }
    for e in &s.extra {
        t += &format!("#SBATCH {e}\n");
    }
    t += "set -euo pipefail\n";
    t += &format!(
        "ID=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" {})\n",
        quote(&members.display().to_string())
    );
    t += &format!(
        "exec {} campaign member {} \"$ID\"\n",
        quote(&exe.display().to_string()),
        quote(&out.display().to_string())
    );
    let script = dir.join("campaign.sbatch");
    std::fs::write(&script, t)?;
    Ok(Script {
        script,
        members,
        tasks: todo.len(),
    })
}

/// Whether `prog` is an executable on PATH.
pub fn on_path(prog: &str) -> bool {
    std::env::var_os("PATH").is_some_and(|p| {
        std::env::split_paths(&p).any(|d| {
            let f = d.join(prog);
            f.is_file()
        })
    })
}

/// Submits the script with `sbatch --parsable`; returns the job id.
pub fn submit(script: &Script) -> anyhow::Result<String> {
    let o = Command::new("sbatch")
        .arg("--parsable")
        .arg(&script.script)
        .output()?;
    let stdout = String::from_utf8_lossy(&o.stdout);
    let id = stdout
        .lines()
        .find(|l| !l.trim().is_empty())
        .map(|l| l.split(';').next().unwrap_or(l).trim().to_string())
        .unwrap_or_default();
    if !o.status.success() {
        anyhow::bail!(
            "sbatch {} failed ({}): {}",
            script.script.display(),
            o.status,
            String::from_utf8_lossy(&o.stderr).trim()
        );
    }
    if id.is_empty() {
        anyhow::bail!("sbatch printed no job id");
    }
    Ok(id)
}

/// Waits until `squeue` lists no task of job `id` (polling every second; `sbatch --wait` polls
/// far more slowly).
pub fn wait(id: &str) -> anyhow::Result<()> {
    loop {
        let o = Command::new("squeue")
            .args(["-h", "-j", id, "-o", "%i"])
            .output()?;
        let listed = String::from_utf8_lossy(&o.stdout);
        // A finished job leaves the queue (or squeue no longer knows the id).
        if !o.status.success() || listed.trim().is_empty() {
            return Ok(());
        }
        std::thread::sleep(std::time::Duration::from_secs(1));
    }
}

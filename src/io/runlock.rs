//! One run at a time in a run folder: `OUT/.bloks3d.lock` holds the pid and the deck of the
//! run that writes the folder; `OUT/.bloks3d-deck` names the deck that wrote it, so that a
//! second deck does not mix its results into the first one's (docs/running.md, "Run folders").

use std::path::{Path, PathBuf};

/// The lock file's name inside OUT.
pub const LOCK_NAME: &str = ".bloks3d.lock";
/// The file naming the deck that writes OUT.
pub const OWNER_NAME: &str = ".bloks3d-deck";

/// A held run-folder lock; dropping it removes the lock file.
#[derive(Debug)]
pub struct RunLock {
    path: PathBuf,
}

impl Drop for RunLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// True when process `pid` is alive (Linux: `/proc/PID` exists and the process is not a zombie
/// or dead, state `Z`/`X` in `/proc/PID/stat`: a killed run that nobody has reaped yet holds
/// nothing; elsewhere assumed alive).
fn alive(pid: u32) -> bool {
    if cfg!(target_os = "linux") {
        match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
            Ok(stat) => {
                // `pid (comm) S ...`: the state follows the last ')' (comm may hold spaces).
                let state = stat
                    .rsplit_once(')')
                    .and_then(|(_, rest)| rest.split_whitespace().next());
                !matches!(state, Some("Z") | Some("X"))
            }
            Err(_) => Path::new(&format!("/proc/{pid}")).exists(),
        }
    } else {
        true
    }
}

impl RunLock {
    /// Takes the lock of run folder `out` (created if missing) for the run of `deck`. A lock
    /// held by a live process is an error naming its pid and deck; a lock left by a process
    /// that is gone is taken over.
    pub fn acquire(out: &Path, deck: &Path) -> Result<RunLock, String> {
        std::fs::create_dir_all(out)
            .map_err(|e| format!("cannot create the run folder {}: {e}", out.display()))?;
        let path = out.join(LOCK_NAME);
        // The lock appears whole or not at all: its text goes into a file of this process, which
        // is then hard-linked to the lock name (a link fails when the name exists), so no other
        // run can read a lock without its pid.
        let mine = out.join(format!("{LOCK_NAME}.{}", std::process::id()));
        std::fs::write(
            &mine,
            format!(
                "pid {}\ndeck {}\n",
                std::process::id(),
                absolute(deck).display()
            ),
        )
        .map_err(|e| format!("{}: {e}", mine.display()))?;
        let taken = Self::take(out, &path, &mine);
        let _ = std::fs::remove_file(&mine);
        taken
    }

    fn take(out: &Path, path: &Path, mine: &Path) -> Result<RunLock, String> {
        let path = path.to_path_buf();
        for _ in 0..2 {
            match std::fs::hard_link(mine, &path) {
                Ok(()) => {
                    return Ok(RunLock { path });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let text = std::fs::read_to_string(&path).unwrap_or_default();
                    let pid = text
                        .lines()
                        .find_map(|l| l.strip_prefix("pid "))
                        .and_then(|p| p.trim().parse::<u32>().ok());
                    let holder = text
                        .lines()
                        .find_map(|l| l.strip_prefix("deck "))
                        .unwrap_or("?");
                    match pid {
                        Some(p) if p != std::process::id() && alive(p) => {
                            return Err(format!(
                                "{} is in use by another bloks3d run (pid {p}, deck {holder}); \
                                 wait for it to end or choose another --out (lock file {})",
                                out.display(),
                                path.display()
                            ));
                        }
                        // A lock of a process that is gone (killed): take it over.
                        _ => {
                            let _ = std::fs::remove_file(&path);
                        }
                    }
                }
                Err(e) => return Err(format!("cannot lock {}: {e}", path.display())),
            }
        }
        Err(format!(
            "cannot lock {}: another run keeps taking it",
            path.display()
        ))
    }
}

/// The pid of the live process that holds the lock of run folder `out`, if any.
pub fn live_holder(out: &Path) -> Option<u32> {
    let text = std::fs::read_to_string(out.join(LOCK_NAME)).ok()?;
    let pid = text
        .lines()
        .find_map(|l| l.strip_prefix("pid "))
        .and_then(|p| p.trim().parse::<u32>().ok())?;
    (pid != std::process::id() && alive(pid)).then_some(pid)
}

/// `p` made absolute against the working folder (not resolved through links).
pub fn absolute(p: &Path) -> PathBuf {
    std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf())
}

/// Checks that run folder `out` is not written by another deck than `deck` (unless `reuse`),
/// then records `deck` as its writer.
pub fn claim(out: &Path, deck: &Path, reuse: bool) -> Result<(), String> {
    let owner = out.join(OWNER_NAME);
    let me = absolute(deck);
    if let Ok(text) = std::fs::read_to_string(&owner) {
        let prev = PathBuf::from(text.trim_end_matches('\n'));
        if prev != me && !reuse {
            return Err(format!(
                "{} holds the results of another deck ({}); choose another --out, or pass \
                 --reuse-out to replace them",
                out.display(),
                prev.display()
            ));
        }
    }
    std::fs::write(&owner, format!("{}\n", me.display()))
        .map_err(|e| format!("{}: {e}", owner.display()))
}

/// Removes what interrupted writes left in `out` (`.NAME.tmp-PID` restarts, `*.pvd.tmp`
/// collections); call it with the lock held. Returns the names removed.
pub fn remove_stale_temporaries(out: &Path) -> Vec<String> {
    let mut removed = Vec::new();
    for dir in [out.to_path_buf(), out.join("vtk")] {
        let Ok(rd) = std::fs::read_dir(&dir) else {
            continue;
        };
        let mut names: Vec<_> = rd
            .flatten()
            .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| is_temporary(n) && !written_by_a_live_process(n))
            .collect();
        names.sort();
        for n in names {
            if std::fs::remove_file(dir.join(&n)).is_ok() {
                removed.push(n);
            }
        }
    }
    removed
}

/// `.NAME.tmp-PID` (an atomic restart write) or `NAME.pvd.tmp` (a collection rewrite).
/// Whether the temporary `.NAME.tmp-PID` belongs to a process that still runs (it is being
/// written now, not left behind).
fn written_by_a_live_process(name: &str) -> bool {
    name.rsplit_once(".tmp-")
        .and_then(|(_, pid)| pid.parse::<u32>().ok())
        .is_some_and(|pid| pid != std::process::id() && alive(pid))
}

fn is_temporary(name: &str) -> bool {
    let restart_tmp = name.starts_with('.')
        && name.rsplit_once(".tmp-").is_some_and(|(head, pid)| {
            head.len() > 1 && !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit())
        });
    restart_tmp || name.ends_with(".pvd.tmp")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_lock_is_refused_and_a_dead_one_taken_over() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("run");
        let a = RunLock::acquire(&out, Path::new("a.deck")).unwrap();
        // The same folder locked by a live process (this one, seen from a "different" pid
        // file: write pid 1, always alive on Linux).
        drop(a);
        std::fs::write(out.join(LOCK_NAME), "pid 1\ndeck /x/other.deck\n").unwrap();
        let e = RunLock::acquire(&out, Path::new("a.deck")).unwrap_err();
        assert!(e.contains("pid 1") && e.contains("other.deck"), "{e}");
        // A pid that does not exist: stale, taken over.
        std::fs::write(out.join(LOCK_NAME), "pid 4000000000\ndeck x\n").unwrap();
        let l = RunLock::acquire(&out, Path::new("a.deck")).unwrap();
        assert!(
            std::fs::read_to_string(out.join(LOCK_NAME))
                .unwrap()
                .contains(&std::process::id().to_string())
        );
        drop(l);
        assert!(!out.join(LOCK_NAME).exists());
    }

    #[test]
    fn temporaries_are_recognised() {
        assert!(is_temporary(".dropq_100.tmp-12345"));
        assert!(is_temporary("run.pvd.tmp"));
        assert!(!is_temporary("dropq_100"));
        assert!(!is_temporary(".bloks3d.lock"));
        assert!(!is_temporary(".x.tmp-"));
    }

    #[test]
    fn another_deck_is_refused_unless_told() {
        let dir = tempfile::tempdir().unwrap();
        claim(dir.path(), Path::new("a.deck"), false).unwrap();
        claim(dir.path(), Path::new("a.deck"), false).unwrap();
        let e = claim(dir.path(), Path::new("b.deck"), false).unwrap_err();
        assert!(e.contains("a.deck") && e.contains("--reuse-out"), "{e}");
        claim(dir.path(), Path::new("b.deck"), true).unwrap();
    }
}

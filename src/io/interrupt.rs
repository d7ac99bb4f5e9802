//! SIGINT and SIGTERM end a run cleanly: the handler only records the signal; RUNN looks at it
//! after each cycle, writes a restart and stops (exit 130 or 143, docs/running.md).

use std::sync::Arc;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};

static PENDING: OnceLock<Arc<AtomicUsize>> = OnceLock::new();

/// The signal numbers handled.
pub const SIGINT: i32 = signal_hook::consts::SIGINT;
/// See [`SIGINT`].
pub const SIGTERM: i32 = signal_hook::consts::SIGTERM;

/// Installs the handlers (once per process; later calls do nothing).
pub fn install() -> std::io::Result<()> {
    if PENDING.get().is_some() {
        return Ok(());
    }
    let flag = Arc::new(AtomicUsize::new(0));
    for sig in [SIGINT, SIGTERM] {
        signal_hook::flag::register_usize(sig, Arc::clone(&flag), sig as usize)?;
    }
    let _ = PENDING.set(flag);
    Ok(())
}

/// The signal received since [`install`], if any.
pub fn pending() -> Option<i32> {
    let v = PENDING.get()?.load(Ordering::Relaxed);
    (v != 0).then_some(v as i32)
}

/// The name of a handled signal.
pub fn name(sig: i32) -> &'static str {
    match sig {
        SIGINT => "SIGINT",
        SIGTERM => "SIGTERM",
        _ => "a signal",
    }
}

/// The exit status of a run stopped by `sig` (128 + the signal number: 130, 143).
pub fn exit_status(sig: i32) -> i32 {
    128 + sig
}

//! Runs a deck: parse and validate (an invalid deck is refused with its diagnostics), then stage
//! after stage, command after command, each command's [`Command::apply`] acting on a
//! [`Session`]. Each stage is a fresh process of the original program: its world starts empty
//! (INIT or RRST makes one) and its restarts are named `<restart base>_<n>`.
//!
//! [`Command::apply`]: crate::commands::Command::apply

pub mod directives;

use crate::commands::registry::{self, ParseOptions};
use crate::commands::session::{Progress, RestartPayload, RunError, RunSettings, Session};
use crate::commands::{Dialect, Listing};
use crate::deck::{SourceFile, render_all};
use crate::io::outputs::RunOutputs;
use crate::io::restart::{self, DeckPosition};
use std::path::{Path, PathBuf};

/// Why a run did not finish.
#[derive(Debug, thiserror::Error)]
pub enum InterpError {
    /// The deck could not be read.
    #[error("cannot read the deck {path}: {source}")]
    Read {
        /// The deck.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The deck has errors (rendered diagnostics).
    #[error("{rendered}\n{path}: invalid deck: {errors} error(s); nothing was run")]
    Invalid {
        /// The deck.
        path: PathBuf,
        /// Error count.
        errors: usize,
        /// The rendered diagnostics.
        rendered: String,
    },
    /// A command failed.
    #[error("{path}: stage {stage}, command {command} ({name}): {source}")]
    Command {
        /// The deck.
        path: PathBuf,
        /// 1-based stage.
        stage: usize,
        /// 1-based command within the stage.
        command: usize,
        /// The command name.
        name: &'static str,
        /// What went wrong.
        source: Box<RunError>,
    },
    /// Setting up the run or its outputs failed.
    #[error("{0}")]
    Setup(String),
}

impl InterpError {
    /// True when the run was stopped on purpose (tests).
    pub fn is_stopped(&self) -> bool {
        matches!(self, InterpError::Command { source, .. } if matches!(**source, RunError::Stopped(_)))
    }
}

/// What a finished run reports.
#[derive(Clone, Debug, PartialEq)]
pub struct Finished {
    /// State hash of the final world (empty without one).
    pub state_hash: String,
    /// Cycles run since the deck started.
    pub cycles: u64,
    /// Live blocks at the end.
    pub blocks: usize,
    /// The shear box of the run (`--shear`), for the end summary of a run or a resume.
    pub shear: Option<crate::io::shear::ShearBox>,
    /// The tracked blocks of the run (`--track`).
    pub track: Vec<usize>,
}

/// Reads, parses and validates a deck; refuses an invalid one.
pub fn load_deck(path: &Path, dialect: Dialect, color: bool) -> Result<Listing, InterpError> {
    let bytes = std::fs::read(path).map_err(|source| InterpError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let src = SourceFile::new(
        path.display().to_string(),
        String::from_utf8_lossy(&bytes).into_owned(),
    );
    let checked = registry::check(&src, &ParseOptions { dialect });
    let errors = checked.errors();
    if errors > 0 {
        return Err(InterpError::Invalid {
            path: path.to_path_buf(),
            errors,
            rendered: render_all(&checked.diags, &src, color),
        });
    }
    Ok(checked.listing)
}

/// Options of a run beside the [`RunSettings`].
#[derive(Clone, Debug)]
pub struct RunControl {
    /// Dialect of the deck.
    pub dialect: Dialect,
    /// Progress reporting.
    pub progress: Progress,
    /// Tests: stop after this many cycles (as if the process had been killed).
    pub stop_after_cycles: Option<u64>,
}

/// Runs a deck from its start into `settings.out`.
pub fn run_deck(settings: RunSettings, ctl: &RunControl) -> Result<Finished, InterpError> {
    run_deck_session(settings, ctl).map(|(_, f)| f)
}

/// [`run_deck`], also giving back the session at the end (tests look at its world).
pub fn run_deck_session(
    settings: RunSettings,
    ctl: &RunControl,
) -> Result<(Session, Finished), InterpError> {
    let listing = load_deck(&settings.deck_path, ctl.dialect, false)?;
    let deck_dir = deck_dir(&settings.deck_path);
    let mut s = Session::new(settings, deck_dir, ctl.progress);
    s.state.settings.deck_hash = crate::commands::session::deck_hash(&listing.source.text);
    s.stop_after_cycles = ctl.stop_after_cycles;
    let opts = s.state.settings.output_options();
    let out = s.state.settings.out.clone();
    let mut o = RunOutputs::create(&out, &opts, 0)
        .map_err(|e| InterpError::Setup(format!("cannot create {}: {e}", out.display())))?;
    o.log()
        .echo_deck(&listing.source.name, &listing.source.text)
        .map_err(|e| InterpError::Setup(format!("run log: {e}")))?;
    s.outputs = Some(o);
    let f = drive(&listing, &mut s, DeckPosition::default(), false)?;
    Ok((s, f))
}

/// Continues a deck from a restart written by `run` (mid-RUNN included). `deck` overrides the
/// deck path in the header, `out` the run folder.
pub fn resume(
    restart_path: &Path,
    deck: Option<&Path>,
    out: Option<&Path>,
    ctl: &RunControl,
) -> Result<Finished, InterpError> {
    let (header, payload): (_, RestartPayload) =
        restart::read(restart_path).map_err(|e| InterpError::Setup(e.to_string()))?;
    let (world, mut state) = payload.into_continuation();
    locate(restart_path, &header, &mut state.settings, deck, out)?;
    let listing = load_deck(&state.settings.deck_path, ctl.dialect, false)?;
    let hash = crate::commands::session::deck_hash(&listing.source.text);
    restart::check_deck(restart_path, &header, &hash)
        .map_err(|e| InterpError::Setup(e.to_string()))?;
    let deck_dir = deck_dir(&state.settings.deck_path);
    let mut s = Session::new(state.settings.clone(), deck_dir, ctl.progress);
    s.state = state;
    s.stop_after_cycles = ctl.stop_after_cycles;
    s.world = world;
    let out = s.state.settings.out.clone();
    // Cut the OTPC/OTSC files back to where the restart was written.
    for (p, len) in &s.state.extra_lengths {
        let full = out.join(p);
        if let Ok(f) = std::fs::OpenOptions::new().write(true).open(&full) {
            f.set_len(*len)
                .map_err(|e| InterpError::Setup(format!("{}: {e}", full.display())))?;
        }
    }
    let opts = s.state.settings.output_options();
    let o = RunOutputs::resume(&out, &opts, s.state.out_cycle)
        .map_err(|e| InterpError::Setup(format!("cannot reopen {}: {e}", out.display())))?;
    s.outputs = Some(o);
    let pos = header.position.clone();
    if let Some(o) = &mut s.outputs {
        let _ = o.log().note(&format!(
            "resumed from {} at stage {} command {} cycle {}",
            restart_path.display(),
            pos.stage + 1,
            pos.command + 1,
            pos.cycle_in_runn
        ));
    }
    drive(&listing, &mut s, pos, true)
}

/// Where a resume finds the deck, the run folder and the library: `deck` and `out` when given.
/// Else the run folder is the restart's folder (restarts are written into it), and the deck and
/// the library are the recorded paths; a relative one not found here is taken from the run's
/// working folder (a version-5 restart records it), and the deck at last from its recorded
/// absolute path. A deck found nowhere is an error that says to pass `--deck`.
fn locate(
    restart_path: &Path,
    header: &restart::RestartHeader,
    settings: &mut crate::commands::session::RunSettings,
    deck: Option<&Path>,
    out: Option<&Path>,
) -> Result<(), InterpError> {
    let base = (!header.run_dir.is_empty()).then(|| PathBuf::from(&header.run_dir));
    let rebase = |p: &mut PathBuf| {
        if let Some(b) = &base
            && p.is_relative()
            && !p.exists()
            && b.join(&*p).exists()
        {
            *p = b.join(&*p);
        }
    };
    rebase(&mut settings.library);
    match out {
        Some(o) => settings.out = o.to_path_buf(),
        None => {
            let here = deck_dir(restart_path);
            let same = |a: &Path| match (a.canonicalize(), here.canonicalize()) {
                (Ok(a), Ok(b)) => a == b,
                _ => false,
            };
            if !same(&settings.out) {
                settings.out = here;
            }
        }
    }
    match deck {
        Some(d) => settings.deck_path = d.to_path_buf(),
        None => {
            rebase(&mut settings.deck_path);
            let abs = Path::new(&header.deck_abs_path);
            if !settings.deck_path.is_file() && !header.deck_abs_path.is_empty() && abs.is_file() {
                settings.deck_path = abs.to_path_buf();
            }
            if !settings.deck_path.is_file() {
                return Err(InterpError::Setup(format!(
                    "{}: the deck this restart was written from, {}{}, is not found from {}: \
                     pass --deck DECK (the same deck text)",
                    restart_path.display(),
                    header.deck_path,
                    if header.deck_abs_path.is_empty() {
                        String::new()
                    } else {
                        format!(" ({})", header.deck_abs_path)
                    },
                    std::env::current_dir()
                        .map_or_else(|_| "here".to_string(), |c| c.display().to_string())
                )));
            }
        }
    }
    Ok(())
}

/// The folder a deck's relative file names (RRST restarts, BC 12 tables) are read from.
pub fn deck_dir(p: &Path) -> PathBuf {
    p.parent()
        .filter(|d| !d.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// The cycle-running commands of a deck (RUNN, and REST with its most cycles) for the
/// progress lines.
fn deck_progress(listing: &Listing) -> crate::commands::progress::DeckProgress {
    use crate::commands::{rest::Rest, runn::Runn};
    let mut runs = Vec::new();
    for (si, st) in listing.stages.iter().enumerate() {
        for (ci, node) in st.commands.iter().enumerate() {
            let cycles = match (node.get::<Runn>(), node.get::<Rest>()) {
                (Some(r), _) => Some(r.ncycle.value),
                (_, Some(r)) => Some(r.ncycle.value),
                _ => None,
            };
            if let Some(c) = cycles {
                runs.push((si, ci, node.name(), c));
            }
        }
    }
    crate::commands::progress::DeckProgress::new(listing.stages.len(), &runs)
}

/// The deck loop from `from` (the start, or a restart's position).
fn drive(
    listing: &Listing,
    s: &mut Session,
    from: DeckPosition,
    resuming: bool,
) -> Result<Finished, InterpError> {
    let path = s.state.settings.deck_path.clone();
    s.deck_progress = deck_progress(listing);
    for (si, stage) in listing.stages.iter().enumerate().skip(from.stage) {
        let continuing = resuming && si == from.stage;
        if !continuing {
            // A fresh process of the original: nothing carries over but the run folder.
            s.world = None;
            s.state.fresh_process();
        }
        s.state.restart_base = stage.restart_base.clone();
        let first = if continuing {
            if from.command_done {
                from.command + 1
            } else {
                s.resume_cycle = Some(from.cycle_in_runn);
                from.command
            }
        } else {
            0
        };
        for (ci, node) in stage.commands.iter().enumerate().skip(first) {
            s.state.pos = DeckPosition {
                stage: si,
                command: ci,
                cycle_in_runn: 0,
                command_done: false,
            };
            node.cmd.apply(s).map_err(|source| InterpError::Command {
                path: path.clone(),
                stage: si + 1,
                command: ci + 1,
                name: node.name(),
                source: Box::new(source),
            })?;
            s.note_new_blocks();
        }
    }
    let dt = s.world.as_ref().map_or(0.0, |w| w.dt());
    if let Some(o) = &mut s.outputs {
        o.finish(dt)
            .map_err(|e| InterpError::Setup(format!("output: {e}")))?;
    }
    if let Some(b) = s.state.settings.shear {
        crate::io::shear::write_shear_csv(&s.state.settings.out, &b)
            .map_err(|e| InterpError::Setup(format!("shear.csv: {e}")))?;
    }
    Ok(Finished {
        state_hash: s
            .world
            .as_ref()
            .map_or_else(String::new, |w| w.state_hash_hex()),
        cycles: s.state.out_cycle,
        blocks: s.world.as_ref().map_or(0, |w| w.block_count()),
        shear: s.state.settings.shear,
        track: s.state.settings.track.clone(),
    })
}

//! The session a command acts on ([`Command::apply`](super::Command::apply)): the world, the
//! loaded library, the seeded RNG, the run folder and its outputs, the deck position, and every
//! piece of interpreter state a restart must carry ([`SessionState`]).
//!
//! Layering: `interp` drives a `Session`; commands act on it; the session uses `engine` and `io`
//! only.

pub use super::extra_files::ExtraFile;
pub use super::force_means::ForceMeans;
pub use super::model_snapshot::snapshot_of;
use crate::engine::World;
pub use crate::engine::{ForceReplace, HarmonicForce};
use crate::geom::Vec3;
use crate::io::outputs::{OutputOptions, RunOutputs};
use crate::io::restart::{self, DeckPosition, RestartHeader};
use crate::io::snapshot::Snapshot;
use crate::shape::library::Library;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The default seed of the session RNG (a bloks3d extension: the original reseeds `rand()` with
/// the clock at every GENB LIBRARY; `bloks3d run --seed S` changes it).
pub const DEFAULT_SEED: u64 = 20100;

/// The capacities of the original when CNFG gives none: blocks, masters, boundaries (deck-format.md
/// CNFG).
pub const DEFAULT_CAPACITY: (usize, usize, usize) = (50_000, 100, 20);

/// Why a deck stopped.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// A command cannot be carried out in the present state.
    #[error("{cmd}: {msg}")]
    Command {
        /// The command name.
        cmd: &'static str,
        /// What is wrong.
        msg: String,
    },
    /// The engine refused (setup) or stopped (guards).
    #[error("{0}")]
    Engine(#[from] crate::engine::guard::EngineError),
    /// A restart could not be written or read.
    #[error("{0}")]
    Restart(#[from] restart::RestartError),
    /// An output file could not be written.
    #[error("output: {0}")]
    Io(#[from] std::io::Error),
    /// SIGINT or SIGTERM arrived: the cycle was finished and `restart` written.
    #[error("interrupted by {} after cycle {cycle}; restart {} written", crate::io::interrupt::name(*signal), restart.display())]
    Interrupted {
        /// The signal number.
        signal: i32,
        /// The deck's cumulative cycle.
        cycle: u64,
        /// The restart written.
        restart: PathBuf,
    },
    /// The run was asked to stop (tests: `stop_after_cycles`).
    #[error("stopped after {0} cycles as asked")]
    Stopped(u64),
}

impl RunError {
    /// A command error.
    pub fn cmd(cmd: &'static str, msg: impl Into<String>) -> RunError {
        RunError::Command {
            cmd,
            msg: msg.into(),
        }
    }
}

/// How a run was started: everything `bloks3d run` was given, kept in restarts so that
/// `bloks3d resume` continues with the same settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSettings {
    /// The deck file as given.
    pub deck_path: PathBuf,
    /// Hash of the deck text (its identity in restart headers).
    pub deck_hash: String,
    /// The run folder OUT.
    pub out: PathBuf,
    /// The library file (the original's 4th argument), read at the first command needing it.
    pub library: PathBuf,
    /// Seed of the session RNG.
    pub seed: u64,
    /// Blocks tracked into `blocks.csv`.
    pub track: Vec<usize>,
    /// The original's output and plot files (`--legacy`).
    pub legacy: bool,
    /// `vect.txt` and `v3d.dat` (`--matlab`).
    pub matlab: bool,
    /// The VTK series at every NPLOT (on unless `--no-vtk`).
    pub vtk: bool,
    /// Worker threads (0: rayon's default).
    pub threads: usize,
    /// The shear box whose curve goes into `OUT/shear.csv` at the end (`--shear`).
    pub shear: Option<crate::io::shear::ShearBox>,
}

impl RunSettings {
    /// Settings with the defaults of `bloks3d run` (seed [`DEFAULT_SEED`], VTK on, no legacy
    /// files, no tracked blocks).
    pub fn new(deck: &Path, out: &Path, library: &Path) -> RunSettings {
        RunSettings {
            deck_path: deck.to_path_buf(),
            deck_hash: String::new(),
            out: out.to_path_buf(),
            library: library.to_path_buf(),
            seed: DEFAULT_SEED,
            track: Vec::new(),
            legacy: false,
            matlab: false,
            vtk: true,
            threads: 0,
            shear: None,
        }
    }

    /// The output options these settings ask for.
    pub fn output_options(&self) -> OutputOptions {
        let stem = self
            .deck_path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "deck".into());
        let mut o = OutputOptions {
            vtk: self.vtk,
            track: self.track.clone(),
            shear_held: self.shear.map(|b| b.held),
            ..Default::default()
        };
        if self.legacy {
            o.legacy.output = Some(self.out.join(format!("{stem}.out")));
            o.legacy.plot = Some(self.out.join(format!("{stem}.plt")));
        }
        o.legacy.matlab = self.matlab;
        o
    }
}

/// Interpreter state a continuation needs besides the world (kept in restarts).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SessionState {
    /// How the run was started.
    pub settings: RunSettings,
    /// The seeded RNG (GENB LIBRARY draws from it).
    pub rng: ChaCha8Rng,
    /// The stage's restart base (`rsts7a`).
    pub restart_base: String,
    /// Where the deck is.
    pub pos: DeckPosition,
    /// Cycles run since the deck started (all stages; CSV and VTK cycle numbers).
    pub out_cycle: u64,
    /// Simulated time since the deck started (outputs; RRST resets the world's TIME to 0 as the
    /// original does, the outputs' clock keeps running).
    pub out_time: f64,
    /// Centroid of each block slot when it was made (for the displacement field).
    pub origin: Vec<Vec3>,
    /// INIT's gradation `(size, cumfrac)` (GENB LIBRARY draws sizes from it).
    pub gradation: Vec<(f64, f64)>,
    /// GENB FILE blocks whose `nind` names a master: (block, master), checked by GENM FILE.
    pub nind: Vec<(usize, usize)>,
    /// CNFG capacities: blocks, masters, boundaries.
    pub capacity: (usize, usize, usize),
    /// The last CNFG size keyword of this stage (0 blocks, 1 masters, 2 boundaries) and its
    /// value: the one capacity RRST takes in place of the restart file's (deck-format.md CNFG). Only
    /// meaningful before RRST in the same process, so restarts do not carry it.
    #[serde(skip)]
    pub capacity_given: Option<(usize, usize)>,
    /// CNFG PROBLEMDIMENSION 2D given before INIT/RRST (engine.md §4.8).
    pub two_d: bool,
    /// CNFG CP_METHOD given before INIT/RRST.
    pub cp_method: Option<crate::contact::CpMethod>,
    /// AFDM requests: restart layout only (the world owns and applies them; copied from it at
    /// each restart written, moved into it at resume).
    pub replace_loads: Vec<ForceReplace>,
    /// AHFDM requests: restart layout only, as `replace_loads`.
    pub harmonic_loads: Vec<HarmonicForce>,
    /// OTPC file.
    pub otpc: Option<ExtraFile>,
    /// OTSC file.
    pub otsc: Option<ExtraFile>,
    /// Lengths of the OTPC/OTSC files when the restart was written (to cut them on resume).
    pub extra_lengths: Vec<(PathBuf, u64)>,
}

/// What a restart holds: the world and the session state.
#[derive(Serialize, Deserialize)]
pub struct RestartPayload {
    /// The world (None before INIT/RRST).
    pub world: Option<World>,
    /// The interpreter state.
    pub state: SessionState,
}

impl RestartPayload {
    /// The world and state of a continuation of the same process (`bloks3d resume`): the AFDM
    /// and AHFDM requests go back into the world that applies them, and its derived data is
    /// rebuilt.
    pub fn into_continuation(self) -> (Option<World>, SessionState) {
        let RestartPayload { mut world, state } = self;
        if let Some(w) = &mut world {
            w.refresh_derived();
            w.set_force_schedule(state.replace_loads.clone(), state.harmonic_loads.clone());
        }
        (world, state)
    }
}

/// The session: what every command acts on.
pub struct Session {
    /// The simulated system (None until INIT or RRST).
    pub world: Option<World>,
    /// The library, read at first use.
    pub library: Option<Library>,
    /// Restartable interpreter state.
    pub state: SessionState,
    /// The outputs of the run folder.
    pub outputs: Option<RunOutputs>,
    /// The deck's folder (RRST looks there after OUT).
    pub deck_dir: PathBuf,
    /// When resuming inside a RUNN: the cycle to continue from.
    pub resume_cycle: Option<u64>,
    /// Progress bar (terminal), plain lines, or nothing.
    pub progress: Progress,
    /// Tests: stop (as if killed) once this many cycles ran in this process.
    pub stop_after_cycles: Option<u64>,
    /// Cycles run in this process.
    pub cycles_here: u64,
    /// Running sums of each master's contact force for the print-interval means of
    /// `masters.csv` (see [`ForceMeans`]).
    pub force_means: ForceMeans,
    /// The deck's stages and RUNNs for the progress lines (set by the interpreter).
    pub deck_progress: super::progress::DeckProgress,
}

/// How RUNN reports progress.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Progress {
    /// An indicatif bar per RUNN.
    Bar,
    /// A log line every NPRINT.
    Lines,
    /// Nothing.
    Quiet,
}

impl SessionState {
    /// A fresh process of the original (a new stage of a deck): nothing carries over but the
    /// settings, the RNG, the run folder's clock and files, and the restart base.
    pub fn fresh_process(&mut self) {
        self.capacity = DEFAULT_CAPACITY;
        self.capacity_given = None;
        self.two_d = false;
        self.cp_method = None;
        self.replace_loads.clear();
        self.harmonic_loads.clear();
        self.origin.clear();
        self.nind.clear();
    }
}

/// A command line the terminal shows under the progress bar too.
fn notable(cmd: &str, effect: &str) -> bool {
    matches!(cmd, "EHBK" | "EBKR" | "SKCT" | "MBLK" | "EBND")
        || effect.contains("eliminated")
        || effect.contains("interrupted")
        || effect.contains("warning")
}

impl Session {
    /// A new session for `settings`.
    pub fn new(settings: RunSettings, deck_dir: PathBuf, progress: Progress) -> Session {
        let rng = ChaCha8Rng::seed_from_u64(settings.seed);
        Session {
            world: None,
            library: None,
            state: SessionState {
                settings,
                rng,
                restart_base: String::new(),
                pos: DeckPosition::default(),
                out_cycle: 0,
                out_time: 0.0,
                origin: Vec::new(),
                gradation: Vec::new(),
                nind: Vec::new(),
                capacity: DEFAULT_CAPACITY,
                capacity_given: None,
                two_d: false,
                cp_method: None,
                replace_loads: Vec::new(),
                harmonic_loads: Vec::new(),
                otpc: None,
                otsc: None,
                extra_lengths: Vec::new(),
            },
            outputs: None,
            deck_dir,
            resume_cycle: None,
            progress,
            stop_after_cycles: None,
            cycles_here: 0,
            deck_progress: Default::default(),
            force_means: ForceMeans::default(),
        }
    }

    /// The world, or an error naming the command that needs INIT or RRST first.
    pub fn world(&mut self, cmd: &'static str) -> Result<&mut World, RunError> {
        self.world
            .as_mut()
            .ok_or_else(|| RunError::cmd(cmd, "needs INIT or RRST before it"))
    }

    /// The library, read on first use.
    pub fn library(&mut self, cmd: &'static str) -> Result<&Library, RunError> {
        if self.library.is_none() {
            let p = self.state.settings.library.clone();
            let lib = Library::read(&p).map_err(|e| {
                RunError::cmd(
                    cmd,
                    format!(
                        "cannot use the library {}: {e} (give one with --library FILE)",
                        p.display()
                    ),
                )
            })?;
            self.library = Some(lib);
        }
        Ok(self.library.as_ref().expect("just set"))
    }

    /// The run folder.
    pub fn out(&self) -> &Path {
        &self.state.settings.out
    }

    /// A line into the run log (command effects).
    pub fn log(&mut self, cmd: &str, effect: &str) -> Result<(), RunError> {
        let stage = self.state.pos.stage + 1;
        if let Some(o) = &mut self.outputs {
            o.log().command(stage, cmd, effect)?;
        }
        // Plain lines show every command; under the bar only what changes the sample or needs
        // a look: deletions, eliminations, trims.
        if self.progress == Progress::Lines
            || (self.progress == Progress::Bar && notable(cmd, effect))
        {
            eprintln!(
                "stage {stage}: {cmd}: {}",
                super::progress::short_numbers(effect)
            );
        }
        Ok(())
    }

    /// Records the origin of blocks added since the last call (displacement field).
    pub fn note_new_blocks(&mut self) {
        if let Some(w) = &self.world {
            let o = &mut self.state.origin;
            if o.len() > w.blocks().len() {
                o.truncate(w.blocks().len());
            }
            for b in &w.blocks()[o.len()..] {
                o.push(b.position);
            }
        }
    }

    /// Finds a restart named in RRST: in OUT first, then beside the deck, then as given.
    pub fn find_restart(&self, name: &str) -> Option<PathBuf> {
        let cands = [
            self.out().join(name),
            self.deck_dir.join(name),
            PathBuf::from(name),
        ];
        cands.into_iter().find(|p| p.is_file())
    }

    /// Writes the restart `name` (a plain name inside OUT) with the present state.
    pub fn write_restart(&mut self, name: &str) -> Result<PathBuf, RunError> {
        if let Some(why) = restart::plain_name_problem(name) {
            return Err(RunError::cmd("restart", why));
        }
        let path = self.out().join(name);
        self.state.extra_lengths = [&self.state.otpc, &self.state.otsc]
            .into_iter()
            .flatten()
            .map(|f| {
                let p = self.out().join(&f.path);
                let len = std::fs::metadata(&p).map(|m| m.len()).unwrap_or(0);
                (f.path.clone(), len)
            })
            .collect();
        if let Some(w) = &self.world {
            let (replace, harmonic) = w.force_schedule();
            self.state.replace_loads = replace.to_vec();
            self.state.harmonic_loads = harmonic.to_vec();
        }
        let header = self.header();
        let payload = RestartPayloadRef {
            world: self.world.as_ref(),
            state: &self.state,
        };
        restart::write(&path, &header, &payload)?;
        Ok(path)
    }

    /// The restart header of the present state.
    pub fn header(&self) -> RestartHeader {
        let (blocks, planes, contacts, total, time, hash) = match &self.world {
            Some(w) => (
                w.block_count(),
                w.plane_count(),
                w.contact_count(),
                w.total_cycles(),
                w.time(),
                w.state_hash_hex(),
            ),
            None => (0, 0, 0, 0, 0.0, String::new()),
        };
        RestartHeader {
            bloks3d_version: env!("CARGO_PKG_VERSION").to_string(),
            deck_path: self.state.settings.deck_path.display().to_string(),
            deck_hash: self.state.settings.deck_hash.clone(),
            position: self.state.pos.clone(),
            total_cycles: total,
            time,
            blocks,
            masters: self.world.as_ref().map_or(0, |w| w.master_count()),
            planes,
            contacts,
            state_hash: hash,
            deck_abs_path: std::path::absolute(&self.state.settings.deck_path)
                .map_or_else(|_| String::new(), |p| p.display().to_string()),
            run_dir: std::env::current_dir()
                .map_or_else(|_| String::new(), |p| p.display().to_string()),
        }
    }

    /// The plain-data picture of the model for the outputs.
    pub fn snapshot(&self) -> Snapshot {
        let mut s = Snapshot::empty();
        s.cycle = self.state.out_cycle;
        s.time = self.state.out_time;
        let Some(w) = &self.world else {
            return s;
        };
        snapshot_of(w, &self.state.origin, &mut s);
        s
    }

    /// [`Session::snapshot`] with each master's mean contact force over the print interval.
    pub fn print_snapshot(&self) -> Snapshot {
        let mut s = self.snapshot();
        if let Some(means) = self.force_means.means() {
            for m in &mut s.masters {
                m.mean_force = means.get(m.id).copied();
            }
        }
        s
    }

    /// Writes the OTPC line block of a plot event.
    pub fn extra_on_plot(&mut self) -> Result<(), RunError> {
        if let (Some(f), Some(w)) = (&mut self.state.otpc, &self.world) {
            f.on_plot(w, &self.state.settings.out)?;
        }
        Ok(())
    }

    /// Writes the OTSC record of a print event.
    pub fn extra_on_print(&mut self, snap: &Snapshot) -> Result<(), RunError> {
        if let Some(f) = &mut self.state.otsc {
            f.on_print(snap, &self.state.settings.out)?;
        }
        Ok(())
    }
}

/// Borrowing form of [`RestartPayload`] for writing (same serde layout).
#[derive(Serialize)]
struct RestartPayloadRef<'a> {
    world: Option<&'a World>,
    state: &'a SessionState,
}

/// Hash of a deck's text: its identity in restart headers (CRC-32 and length, hex).
pub fn deck_hash(text: &str) -> String {
    format!("{:08x}-{:x}", crc32fast::hash(text.as_bytes()), text.len())
}

impl Session {
    /// An index from the deck checked against `n` (0-based, as the original).
    pub fn index(cmd: &'static str, what: &str, v: i64, n: usize) -> Result<usize, RunError> {
        if v < 0 || v as usize >= n {
            return Err(RunError::cmd(
                cmd,
                format!(
                    "{what} {v} does not exist (there are {n}; indices are 0-based{})",
                    if n > 0 {
                        format!(", valid 0 to {}", n - 1)
                    } else {
                        String::new()
                    }
                ),
            ));
        }
        Ok(v as usize)
    }

    /// Writes the restart `<base>_0` after a generation command (GENB, GENM, CBLK; outputs.md (the original's files)).
    pub fn write_zero(&mut self, cmd: &'static str) -> Result<(), RunError> {
        self.note_new_blocks();
        self.state.pos.command_done = true;
        let name = format!("{}_0", self.state.restart_base);
        let p = self.write_restart(&name)?;
        self.log(cmd, &format!("wrote restart {}", p.display()))
    }

    /// Checks the CNFG block capacity before adding `n` block slots.
    pub fn check_block_capacity(&self, cmd: &'static str, n: usize) -> Result<(), RunError> {
        let have = self.world.as_ref().map_or(0, |w| w.blocks().len());
        let cap = self.state.capacity.0;
        if have + n > cap {
            return Err(RunError::cmd(
                cmd,
                format!(
                    "{} block slots would exceed the capacity {cap} (CNFG MAXBLOCKNUM)",
                    have + n
                ),
            ));
        }
        Ok(())
    }
}

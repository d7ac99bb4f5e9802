//! Every output of a run folder behind one value, so the interpreter only hands over
//! snapshots: at an NPRINT event [`RunOutputs::on_print`] (legacy contact print, `vect.txt`,
//! the CSV histories, the thermo row), at an NPLOT event [`RunOutputs::on_plot`] (the VTK
//! series, the legacy plot print, `v3d.dat`). See docs/outputs.md.

use super::csv_out::Histories;
use super::legacy::{LegacyFiles, LegacyOptions};
use super::runlog::{RateMeter, RunLog, ThermoRow};
use super::snapshot::Snapshot;
use super::vtk::VtkSeries;
use std::io;
use std::path::{Path, PathBuf};

/// What a run writes besides the log and the CSV histories, which it always writes.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputOptions {
    /// Write the VTK series at every NPLOT (default on).
    pub vtk: bool,
    /// The original's files (default: none).
    pub legacy: LegacyOptions,
    /// Blocks tracked into `blocks.csv` (default: none, no file).
    pub track: Vec<usize>,
    /// The shear box's held master (`--shear`'s UPPER): its contacts one by one go to
    /// `shear-contacts.csv` (default: none, no file).
    pub shear_held: Option<usize>,
}

impl Default for OutputOptions {
    fn default() -> Self {
        OutputOptions {
            vtk: true,
            legacy: LegacyOptions::default(),
            track: Vec::new(),
            shear_held: None,
        }
    }
}

/// The open outputs of one run folder.
pub struct RunOutputs {
    out: PathBuf,
    vtk: Option<VtkSeries>,
    legacy: LegacyFiles,
    histories: Histories,
    log: RunLog,
    rate: RateMeter,
}

impl RunOutputs {
    /// Creates the run folder's outputs (truncating earlier ones); `cycle` is the cycle the run
    /// starts from (0 for a new deck).
    pub fn create(out: &Path, opts: &OutputOptions, cycle: u64) -> io::Result<Self> {
        std::fs::create_dir_all(out)?;
        Ok(RunOutputs {
            out: out.to_path_buf(),
            vtk: if opts.vtk {
                Some(VtkSeries::create(out)?)
            } else {
                None
            },
            legacy: LegacyFiles::create(out, &opts.legacy)?,
            histories: Histories::create(out, &opts.track, opts.shear_held)?,
            log: RunLog::create(out)?,
            rate: RateMeter::start(cycle),
        })
    }

    /// Reopens the outputs of `out` after a restart at cycle `cycle`: series and CSVs lose
    /// their entries past `cycle`, the log and the legacy files are appended to.
    pub fn resume(out: &Path, opts: &OutputOptions, cycle: u64) -> io::Result<Self> {
        Ok(RunOutputs {
            out: out.to_path_buf(),
            vtk: if opts.vtk {
                Some(VtkSeries::resume(out, cycle)?)
            } else {
                None
            },
            legacy: LegacyFiles::resume(out, &opts.legacy)?,
            histories: Histories::resume(out, cycle, &opts.track, opts.shear_held)?,
            log: RunLog::resume(out, cycle)?,
            rate: RateMeter::start(cycle),
        })
    }

    /// The run folder.
    pub fn folder(&self) -> &Path {
        &self.out
    }

    /// The run log (deck echo, command lines, notes).
    pub fn log(&mut self) -> &mut RunLog {
        &mut self.log
    }

    /// The original's files (command echoes into the output file).
    pub fn legacy(&mut self) -> &mut LegacyFiles {
        &mut self.legacy
    }

    /// Restarts the cycles/s measurement (at the start of a RUNN).
    pub fn restart_rate(&mut self, cycle: u64) {
        self.rate = RateMeter::start(cycle);
    }

    /// The NPRINT event; returns the thermo row it logged.
    pub fn on_print(&mut self, s: &Snapshot) -> io::Result<ThermoRow> {
        self.legacy.on_print(s)?;
        self.histories.record(s)?;
        let row = ThermoRow::new(s, self.rate.rate(s.cycle));
        self.log.thermo(&row)?;
        Ok(row)
    }

    /// The NPLOT event.
    pub fn on_plot(&mut self, s: &Snapshot) -> io::Result<()> {
        if let Some(v) = &mut self.vtk {
            v.write(s)?;
        }
        self.legacy.on_plot(s)
    }

    /// The end of the run (the output file's `Time Step:` line).
    pub fn finish(&mut self, dt: f64) -> io::Result<()> {
        self.legacy.finish(dt)
    }
}

//! What a deck will ask of the machine before it runs: the memory of its largest stage and the
//! files and bytes each RUNN writes, with the limits beyond which `check` and `run` refuse it
//! (docs/running.md, "Resource guards"). The figures are estimates from the block counts the
//! deck states; they are meant to catch a deck that asks for 100 GB, not to be exact.

/// Most cells of the INIT neighbour-search grid (2²⁷: 1 GiB of grid).
pub const MAX_GRID_CELLS: u64 = 1 << 27;
/// Bytes of the neighbour-search grid per cell (two `u32` tables).
pub const GRID_BYTES_PER_CELL: f64 = 8.0;
/// Memory per block (shape, state, contact history), a generous mean.
pub const BYTES_PER_BLOCK: f64 = 8192.0;
/// Most files one deck may write without `--allow-large-output`.
pub const MAX_FILES: u64 = 20_000;
/// Most bytes one deck may write without `--allow-large-output` (20 GB).
pub const MAX_BYTES: f64 = 20e9;

/// VTK files per NPLOT event (blocks, contacts, masters, planes).
const VTK_FILES_PER_PLOT: u64 = 4;
/// VTK bytes per block per plot, and per plot whatever the blocks.
const VTK_BYTES_PER_BLOCK: f64 = 3000.0;
const VTK_BYTES_PER_PLOT: f64 = 4000.0;
/// Restart bytes per block, and per restart.
const RESTART_BYTES_PER_BLOCK: f64 = 2000.0;
const RESTART_BYTES: f64 = 4096.0;
/// CSV bytes per NPRINT event (history row, master rows, log line).
const PRINT_BYTES: f64 = 1000.0;

/// The estimated output of one RUNN.
#[derive(Clone, Debug, PartialEq)]
pub struct RunnOutput {
    /// 1-based stage.
    pub stage: usize,
    /// 1-based RUNN within the stage.
    pub runn: usize,
    /// Blocks assumed (the deck's count where it says it).
    pub blocks: usize,
    /// NPLOT events.
    pub plots: u64,
    /// Restart files.
    pub restarts: u64,
    /// Files in all (VTK parts and restarts).
    pub files: u64,
    /// Bytes in all.
    pub bytes: f64,
}

impl std::fmt::Display for RunnOutput {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "stage {} RUNN {}: output about {} files, {} ({} plots, {} restarts, {} blocks)",
            self.stage,
            self.runn,
            self.files,
            human_bytes(self.bytes),
            self.plots,
            self.restarts,
            self.blocks
        )
    }
}

/// What a deck will need.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Budget {
    /// Output of each RUNN, in deck order.
    pub runns: Vec<RunnOutput>,
    /// Largest memory of any stage (grid and blocks), bytes.
    pub memory: f64,
}

impl Budget {
    /// Files of the whole deck.
    pub fn files(&self) -> u64 {
        self.runns.iter().map(|r| r.files).sum()
    }
    /// Bytes of the whole deck.
    pub fn bytes(&self) -> f64 {
        self.runns.iter().map(|r| r.bytes).sum()
    }
    /// Why the deck's output is beyond the limits ([`MAX_FILES`], [`MAX_BYTES`]); `None` when
    /// it is within them.
    pub fn over_limit(&self) -> Option<String> {
        let (files, bytes) = (self.files(), self.bytes());
        if files <= MAX_FILES && bytes <= MAX_BYTES {
            return None;
        }
        let worst = self
            .runns
            .iter()
            .max_by(|a, b| a.bytes.total_cmp(&b.bytes).then(a.files.cmp(&b.files)));
        Some(format!(
            "the deck would write about {files} files and {} (limits {MAX_FILES} files, {}){}; \
             raise NPLOT and NRESTART, run with --no-vtk, or pass --allow-large-output",
            human_bytes(bytes),
            human_bytes(MAX_BYTES),
            worst.map_or(String::new(), |w| format!("; most from {w}"))
        ))
    }
}

/// `bytes` as `512 B`, `3.2 MB`, `1.4 GB`, `220 GB`.
pub fn human_bytes(bytes: f64) -> String {
    let units = [("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)];
    for (u, s) in units {
        if bytes >= s {
            let v = bytes / s;
            return if v >= 100.0 {
                format!("{v:.0} {u}")
            } else {
                format!("{v:.1} {u}")
            };
        }
    }
    format!("{bytes:.0} B")
}

/// The estimated output of one RUNN of `blocks` blocks from its record `NCYCLE NPRINT NPLOT
/// NRESTART` (`vtk`: the VTK series is written).
pub fn runn_output(
    stage: usize,
    runn: usize,
    blocks: usize,
    [ncycle, nprint, nplot, nrestart]: [i64; 4],
    vtk: bool,
) -> RunnOutput {
    let every = |v: i64| u64::try_from(v).ok().filter(|&k| k > 0);
    let n = u64::try_from(ncycle).unwrap_or(0);
    let plots = every(nplot).map_or(0, |k| n / k);
    let prints = every(nprint).map_or(0, |k| n / k);
    let restarts = every(nrestart).map_or(0, |k| n / k);
    let nb = blocks as f64;
    let plot_files = if vtk { plots * VTK_FILES_PER_PLOT } else { 0 };
    let plot_bytes = if vtk {
        plots as f64 * (VTK_BYTES_PER_PLOT + nb * VTK_BYTES_PER_BLOCK)
    } else {
        0.0
    };
    let bytes = plot_bytes
        + restarts as f64 * (RESTART_BYTES + nb * RESTART_BYTES_PER_BLOCK)
        + prints as f64 * PRINT_BYTES;
    RunnOutput {
        stage,
        runn,
        blocks,
        plots,
        restarts,
        files: plot_files + restarts,
        bytes,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn human_bytes_reads_well() {
        assert_eq!(human_bytes(512.0), "512 B");
        assert_eq!(human_bytes(3.25e6), "3.2 MB");
        assert_eq!(human_bytes(2.2e11), "220 GB");
    }
}

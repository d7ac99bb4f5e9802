//! What `run`, `resume` and `check` verify before a run folder is touched: the library a deck
//! needs exists and reads, `--shear` and `--track` name masters and blocks the deck makes, the
//! output stays within the limits (io::budget); then the run folder is locked, claimed for the
//! deck and cleared of what interrupted writes left (io::runlock).

use crate::commands::genb::Genb;
use crate::commands::genm::Genm;
use crate::commands::registry::Listing;
use crate::commands::{DeckState, Node};
use crate::io::budget;
use crate::io::runlock::{self, RunLock};
use crate::io::shear::ShearBox;
use crate::shape::library::Library;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The first command of the deck that reads the library (stage, command name), if any.
pub fn library_user(listing: &Listing) -> Option<(usize, &'static str)> {
    let uses = |n: &Node| {
        matches!(n.get::<Genb>(), Some(Genb::Library { .. }))
            || matches!(n.get::<Genm>(), Some(Genm::Library(_)))
    };
    listing.stages.iter().enumerate().find_map(|(si, st)| {
        st.commands
            .iter()
            .find(|n| uses(n))
            .map(|n| (si + 1, n.name()))
    })
}

/// Why the library `path` cannot serve the deck (`None`: the deck needs none, or it reads).
pub fn library_problem(listing: &Listing, path: &Path) -> Option<String> {
    let (stage, cmd) = library_user(listing)?;
    match Library::read(path) {
        Ok(_) => None,
        Err(e) if !path.is_file() => Some(format!(
            "stage {stage}: {cmd} LIBRARY needs a library, but {} does not exist ({}); give one \
             with --library FILE or a `// bloks3d-library: PATH` line in the deck",
            path.display(),
            e.msg
        )),
        Err(e) => Some(format!(
            "stage {stage}: {cmd} LIBRARY needs the library {}: {e}",
            path.display()
        )),
    }
}

/// The first history table (BC 12 FILE, relative to the deck's folder `deck_dir`) that cannot be
/// read, with where the deck names it; each file is read once. Read before the first cycle, so
/// that a long run does not stop at the stage that applies the BC.
pub fn tables_problem(listing: &Listing, deck_dir: &Path) -> Option<String> {
    let mut seen = std::collections::HashSet::new();
    for stage in &listing.stages {
        for node in &stage.commands {
            for file in node.cmd.tables_read() {
                if !seen.insert(file.value.clone()) {
                    continue;
                }
                if let Err(e) = crate::engine::bc::read_history_csv(&deck_dir.join(&file.value)) {
                    return Some(format!(
                        "{}: stage {}, {}: BC bctype 12 FILE '{}': {e}",
                        listing.source.location(file.span.start),
                        stage.number,
                        node.keyword.value,
                        file.value
                    ));
                }
            }
        }
    }
    None
}

/// The most block slots and masters the deck has at any point, where every stage's counts are
/// known (a deck that starts from an outside restart has unknown counts: `None`).
pub fn deck_extent(listing: &Listing) -> (Option<usize>, Option<usize>) {
    let mut prev = DeckState::default();
    let (mut blocks, mut masters) = (Some(0usize), Some(0usize));
    for stage in &listing.stages {
        let mut st = DeckState {
            blocks: prev.blocks,
            masters: prev.masters,
            ..DeckState::default()
        };
        for n in &stage.commands {
            n.cmd.track(&mut st);
            blocks = blocks.zip(st.blocks).map(|(a, b)| a.max(b));
            masters = masters.zip(st.masters).map(|(a, b)| a.max(b));
        }
        prev = st;
    }
    (blocks, masters)
}

/// Checks `--shear` and `--track` against the deck's masters and blocks, where known.
pub fn targets_problem(
    listing: &Listing,
    shear: Option<&ShearBox>,
    track: &[usize],
) -> Option<String> {
    let (blocks, masters) = deck_extent(listing);
    if let (Some(b), Some(&bad)) = (blocks, track.iter().find(|&&t| Some(t) >= blocks)) {
        return Some(format!(
            "--track {bad}: the deck makes {b} blocks (ids 0 to {})",
            b.saturating_sub(1)
        ));
    }
    if let (Some(m), Some(sb)) = (masters, shear) {
        let ids = [Some(sb.moving), Some(sb.held), sb.plate];
        if let Some(bad) = ids.into_iter().flatten().find(|&i| i >= m) {
            return Some(format!(
                "--shear names master {bad}, but the deck makes {m} master(s){}",
                if m == 0 {
                    String::new()
                } else {
                    format!(" (ids 0 to {})", m - 1)
                }
            ));
        }
    }
    None
}

/// A run folder held for one run: the lock, and where fatal errors are logged.
#[derive(Debug)]
pub struct Held {
    _lock: RunLock,
    out: PathBuf,
    /// Names of stale temporary files removed.
    pub removed: Vec<String>,
}

impl Held {
    /// Appends `error: MSG` to `OUT/run.log` (the run's own log; stderr has it too).
    pub fn log_fatal(&self, msg: &str) {
        if let Ok(mut f) = std::fs::OpenOptions::new()
            .append(true)
            .open(self.out.join("run.log"))
        {
            let _ = writeln!(f, "error: {msg}");
        }
    }
}

/// Locks run folder `out` for `deck`; for a new run (`claim`) also refuses a folder of another
/// deck unless `reuse`. Removes stale temporaries once the lock is held.
pub fn hold(out: &Path, deck: &Path, claim: bool, reuse: bool) -> Result<Held, String> {
    let lock = RunLock::acquire(out, deck)?;
    if claim {
        runlock::claim(out, deck, reuse)?;
    }
    let removed = runlock::remove_stale_temporaries(out);
    Ok(Held {
        _lock: lock,
        out: out.to_path_buf(),
        removed,
    })
}

/// The output estimate's verdict: `Err` beyond the limits unless `allow`.
pub fn budget_problem(listing: &Listing, vtk: bool, allow: bool) -> Option<String> {
    if allow {
        return None;
    }
    estimate(listing, vtk).over_limit()
}

/// Checks that every tracked block has rows in `OUT/blocks.csv` after a run that printed.
pub fn tracked_rows_problem(out: &Path, track: &[usize]) -> Option<String> {
    if track.is_empty() {
        return None;
    }
    let printed =
        std::fs::read_to_string(out.join("history.csv")).is_ok_and(|h| h.lines().nth(1).is_some());
    if !printed {
        return None;
    }
    let text = std::fs::read_to_string(out.join("blocks.csv")).unwrap_or_default();
    let seen: std::collections::BTreeSet<usize> = text
        .lines()
        .skip(1)
        .filter_map(|l| l.split(',').nth(2)?.parse().ok())
        .collect();
    track.iter().find(|t| !seen.contains(t)).map(|t| {
        format!(
            "--track {t}: the run has no block {t} (OUT/blocks.csv has no row for it; blocks \
             seen: {})",
            seen.len()
        )
    })
}

/// Estimates a deck's memory and the output of each RUNN (`vtk`: the VTK series is written),
/// from the counts the deck states (io::budget holds the figures per block and per event).
pub fn estimate(listing: &Listing, vtk: bool) -> budget::Budget {
    use crate::commands::{init::Init, runn::Runn};
    let mut b = budget::Budget::default();
    let mut blocks_before = 0usize;
    for (si, stage) in listing.stages.iter().enumerate() {
        let mut st = DeckState::default();
        let mut grid_bytes = 0.0;
        let mut runn_k = 0;
        let mut most_blocks = blocks_before;
        for node in &stage.commands {
            node.cmd.track(&mut st);
            let blocks = st.blocks.unwrap_or(blocks_before);
            most_blocks = most_blocks.max(blocks);
            if let Some(init) = node.get::<Init>() {
                let n: f64 = init.cells.iter().map(|c| c.value.max(0) as f64).product();
                grid_bytes = n * budget::GRID_BYTES_PER_CELL;
            }
            if let Some(r) = node.get::<Runn>() {
                runn_k += 1;
                let rec = [
                    r.ncycle.value,
                    r.nprint.value,
                    r.nplot.value,
                    r.nrestart.value,
                ];
                b.runns
                    .push(budget::runn_output(si + 1, runn_k, blocks, rec, vtk));
            }
        }
        blocks_before = st.blocks.unwrap_or(blocks_before);
        b.memory = b
            .memory
            .max(grid_bytes + most_blocks as f64 * budget::BYTES_PER_BLOCK);
    }
    b
}

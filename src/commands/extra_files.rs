//! The later (liwei) output files OTPC and OTSC: text appended to the run folder at each plot or
//! print event, their lengths kept in restarts so a resume cuts them back.

use crate::engine::World;
use crate::io::snapshot::{BodyKind, Snapshot};
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};

/// An appended text file of the run folder (OTPC, OTSC) with its length at the last restart.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExtraFile {
    /// Path inside OUT.
    pub path: PathBuf,
    /// For OTSC: the block whose contacts are written.
    pub block: Option<usize>,
    /// Events written (OTSC's `stage-k`).
    pub events: u64,
}

impl ExtraFile {
    /// OTPC at a plot event: one `x,y,z` line per live block's centroid.
    pub fn on_plot(&mut self, w: &World, out: &Path) -> std::io::Result<()> {
        let mut text = String::new();
        for b in w.live_blocks().map(|i| &w.blocks()[i]) {
            text.push_str(&format!(
                "{},{},{}\n",
                b.position.x, b.position.y, b.position.z
            ));
        }
        self.events += 1;
        append(&out.join(&self.path), &text)
    }

    /// OTSC at a print event: `stage-k`, then per contact of the block `A B`, `Aflag Bflag`,
    /// the point count and per point a point line and a force line.
    pub fn on_print(&mut self, snap: &Snapshot, out: &Path) -> std::io::Result<()> {
        let Some(blk) = self.block else {
            return Ok(());
        };
        self.events += 1;
        let mut text = format!("stage-{}\n", self.events);
        for c in snap.real_contacts() {
            let involves = (c.a == blk && c.a_kind != BodyKind::Wall)
                || (c.b == blk && c.b_kind != BodyKind::Wall);
            if !involves {
                continue;
            }
            text.push_str(&format!("{} {}\n", c.a, c.b));
            text.push_str(&format!("{} {}\n", c.a_kind.flag(), c.b_kind.flag()));
            text.push_str(&format!("{}\n", c.points.len()));
            for (k, p) in c.points.iter().enumerate() {
                let fb = c.force_on_b(k);
                text.push_str(&format!(
                    "{} {} {}\n{} {} {}\n",
                    p.point.x, p.point.y, p.point.z, fb.x, fb.y, fb.z
                ));
            }
        }
        append(&out.join(&self.path), &text)
    }
}

fn append(path: &Path, text: &str) -> std::io::Result<()> {
    let mut f = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)?;
    f.write_all(text.as_bytes())
}

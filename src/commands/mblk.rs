//! MBLK: move masters by boundary conditions, or delete individual blocks. Layout: `n` (line),
//! then one group of n entries `flag nb ...`: flag 0 is followed by `bctype`, which must be −1
//! (delete block nb); any other flag by `nbc` and nbc BCs, **speed always read**.

use super::bc::{MasterBc, SpeedRule};
use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned};

/// One MBLK entry.
#[derive(Clone, Debug, PartialEq)]
pub enum MblkEntry {
    /// `0 nb bctype`: delete individual block nb (bctype must be −1).
    Delete {
        /// The flag as written (0).
        flag: Spanned<i64>,
        /// The block.
        block: Spanned<i64>,
        /// Must be −1.
        bctype: Spanned<i64>,
    },
    /// `flag nb nbc BC...`: replace master nb's BCs.
    Master {
        /// The flag as written (non-zero).
        flag: Spanned<i64>,
        /// The master.
        master: Spanned<i64>,
        /// New BCs.
        bcs: Vec<MasterBc>,
    },
}

/// MBLK.
#[derive(Clone, Debug, PartialEq)]
pub struct Mblk {
    /// The entries.
    pub entries: Vec<MblkEntry>,
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec("entry count");
    let n = r.count("n", 1_000_000)?;
    r.end_line();
    let mut entries = Vec::new();
    for k in 0..n.value {
        r.rec_hint(format!("entry {} of {}", k + 1, n.value), "each entry is '0 block -1' (delete a block) or 'flag master nbc' and nbc BCs 'bctype ftype node dx dy dz value speed [duration]'");
        let flag = r.int("flag")?;
        let nb = r.int("nb")?;
        if flag.value == 0 {
            let bctype = r.int("bctype")?;
            entries.push(MblkEntry::Delete {
                flag,
                block: nb,
                bctype,
            });
        } else {
            let bcs = MasterBc::parse_list(r, SpeedRule::Always, &format!("entry {}", k + 1))?;
            entries.push(MblkEntry::Master {
                flag,
                master: nb,
                bcs,
            });
        }
        if k + 1 < n.value {
            r.end_record();
        }
    }
    r.end_line();
    Ok(Box::new(Mblk { entries }))
}

impl Command for Mblk {
    fn tables_read(&self) -> Vec<&Spanned<String>> {
        self.entries
            .iter()
            .flat_map(|e| match e {
                MblkEntry::Master { bcs, .. } => bcs.as_slice(),
                MblkEntry::Delete { .. } => &[],
            })
            .filter_map(MasterBc::table_file)
            .collect()
    }

    /// Deletes individual blocks (flag 0, bctype −1) and replaces masters' BCs (flag ≠ 0; facts
    /// §2 MBLK).
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let mut deleted = Vec::new();
        let deck_dir = s.deck_dir.clone();
        for e in &self.entries {
            match e {
                MblkEntry::Delete { block, bctype, .. } => {
                    if bctype.value != -1 {
                        return Err(RunError::cmd(
                            "MBLK",
                            format!(
                                "an individual block takes bctype -1 (delete), found {}",
                                bctype.value
                            ),
                        ));
                    }
                    let w = s.world("MBLK")?;
                    let i = Session::index("MBLK", "block", block.value, w.blocks().len())?;
                    w.delete_block(i);
                    deleted.push(i.to_string());
                }
                MblkEntry::Master { master, bcs, .. } => {
                    let w = s.world("MBLK")?;
                    let dt = w.dt();
                    let m = Session::index("MBLK", "master", master.value, w.master_count())?;
                    let list = MasterBc::list_to_engine(bcs, "MBLK", dt, &deck_dir)?;
                    w.set_master_bcs(m, list)
                        .map_err(|e| RunError::cmd("MBLK", e.to_string()))?;
                    deleted.push(format!("master {m}: {} BCs", bcs.len()));
                }
            }
        }
        s.log(
            "MBLK",
            &format!("deleted blocks / new BCs: {}", deleted.join(", ")),
        )
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if !cx.need_init() {
            return;
        }
        for e in &self.entries {
            match e {
                MblkEntry::Delete { block, bctype, .. } => {
                    cx.block(block, "nb");
                    if bctype.value != -1 {
                        cx.error_help(
                            bctype.span,
                            "bctype",
                            format!(
                                "an individual block (flag 0) takes bctype -1 (delete), found {}",
                                bctype.value
                            ),
                            "the original exits on any other value",
                        );
                    }
                }
                MblkEntry::Master { master, bcs, .. } => {
                    cx.master(master, "nb");
                    for b in bcs {
                        b.validate(cx, None);
                    }
                }
            }
        }
    }
    fn track(&self, _st: &mut DeckState) {}
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("n: number of entries");
        w.line(self.entries.len().to_string());
        fmt_entries(w, &self.entries);
    }
}

/// Writes MBLK entries (shared with CMBC's BC lists).
fn fmt_entries(w: &mut DeckWriter, entries: &[MblkEntry]) {
    for e in entries {
        match e {
            MblkEntry::Delete {
                flag,
                block,
                bctype,
            } => {
                w.comment("flag 0: delete block; 'flag block bctype(-1)'");
                w.ints(&[flag.value, block.value, bctype.value]);
            }
            MblkEntry::Master { flag, master, bcs } => {
                w.comment("flag master, then the BC list");
                w.ints(&[flag.value, master.value]);
                MasterBc::fmt_list(bcs, w);
            }
        }
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "MBLK",
    layer: Layer::Base2005,
    about: "move masters by boundary conditions, or delete individual blocks",
    parse,
    refused: None,
    unparsed: super::Unparsed::ForgetsCounts,
    leftover_help: None,
};

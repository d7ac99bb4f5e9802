//! CMBC (later, liwei): change master BCs. Layout: `n` (line), then n × (`master nbc` and nbc BCs
//! as in MBLK, speed always read).

use super::bc::{MasterBc, SpeedRule};
use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned};

/// One master's new BCs.
#[derive(Clone, Debug, PartialEq)]
pub struct MasterBcs {
    /// The master.
    pub master: Spanned<i64>,
    /// Its BCs.
    pub bcs: Vec<MasterBc>,
}

/// CMBC.
#[derive(Clone, Debug, PartialEq)]
pub struct Cmbc {
    /// The entries.
    pub entries: Vec<MasterBcs>,
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec("entry count");
    let n = r.count("n", 100_000)?;
    r.end_line();
    let mut entries = Vec::new();
    for k in 0..n.value {
        r.rec(format!("entry {} of {}", k + 1, n.value));
        let master = r.int("master")?;
        let bcs = MasterBc::parse_list(r, SpeedRule::Always, &format!("entry {}", k + 1))?;
        if k + 1 < n.value {
            r.end_record();
        }
        entries.push(MasterBcs { master, bcs });
    }
    r.end_line();
    Ok(Box::new(Cmbc { entries }))
}

impl Command for Cmbc {
    fn tables_read(&self) -> Vec<&Spanned<String>> {
        self.entries
            .iter()
            .flat_map(|e| &e.bcs)
            .filter_map(MasterBc::table_file)
            .collect()
    }

    /// Replaces the BCs of the listed masters (deck-format.md CMBC).
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let deck_dir = s.deck_dir.clone();
        let w = s.world("CMBC")?;
        let dt = w.dt();
        let mut done = Vec::new();
        for e in &self.entries {
            let m = Session::index("CMBC", "master", e.master.value, w.master_count())?;
            let list = super::bc::MasterBc::list_to_engine(&e.bcs, "CMBC", dt, &deck_dir)?;
            w.set_master_bcs(m, list)
                .map_err(|e| RunError::cmd("CMBC", e.to_string()))?;
            done.push(format!("{m} ({} BCs)", e.bcs.len()));
        }
        s.log("CMBC", &format!("new BCs on masters {}", done.join(", ")))
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if !cx.need_init() {
            return;
        }
        for e in &self.entries {
            cx.master(&e.master, "master");
            for b in &e.bcs {
                b.validate(cx, None);
            }
        }
    }
    fn track(&self, _st: &mut DeckState) {}
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("n: number of masters");
        w.line(self.entries.len().to_string());
        for e in &self.entries {
            w.comment("master, then its BC list");
            w.line(e.master.value.to_string());
            MasterBc::fmt_list(&e.bcs, w);
        }
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "CMBC",
    layer: Layer::Later2017,
    about: "(later) replace the BCs of masters",
    parse,
    refused: None,
    unparsed: super::Unparsed::ForgetsCounts,
    leftover_help: None,
};

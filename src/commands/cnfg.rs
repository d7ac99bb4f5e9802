//! CNFG: change configuration variables (capacities, common-plane method, 2-D mode).
//! Layout (C source deck-format.md CNFG): `n` (line), then n records `KEYWORD value` (line each).
//! It matters only before INIT or RRST.

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::contact::CpMethod;
use crate::deck::{DeckWriter, PResult, Reader, Spanned};

/// The CNFG keywords, in the original's spelling.
/// CNFG's keywords, in the original's spelling.
pub const KEYWORDS: [&str; 5] = [
    "MAXBLOCKNUM",
    "MAXMASTERNUM",
    "MAXBOUNDARYNUM",
    "CP_METHOD",
    "PROBLEMDIMENSION",
];

/// One CNFG record.
#[derive(Clone, Debug, PartialEq)]
pub enum CnfgEntry {
    /// Block capacity (default 50000); contact capacity becomes 20 × this.
    MaxBlockNum(Spanned<i64>),
    /// Master capacity (default 100).
    MaxMasterNum(Spanned<i64>),
    /// Boundary capacity (default 20).
    MaxBoundaryNum(Spanned<i64>),
    /// `FCP` selects the Fast Common Plane; any other word the Shortest Link Method.
    CpMethod(Spanned<String>),
    /// `2D` turns on the 2-D mode; any other word leaves 3-D.
    ProblemDimension(Spanned<String>),
}

/// CNFG.
#[derive(Clone, Debug, PartialEq)]
pub struct Cnfg {
    /// The records, in order.
    pub entries: Vec<CnfgEntry>,
}

impl Cnfg {
    /// The common-plane method this CNFG selects, if it names one (the last CP_METHOD wins).
    pub fn cp_method(&self) -> Option<CpMethod> {
        self.entries.iter().rev().find_map(|e| match e {
            CnfgEntry::CpMethod(w) => Some(if w.value == "FCP" {
                CpMethod::Fcp
            } else {
                CpMethod::Slm
            }),
            _ => None,
        })
    }
    /// True when a PROBLEMDIMENSION record selects 2-D (the last one wins).
    pub fn two_d(&self) -> Option<bool> {
        self.entries.iter().rev().find_map(|e| match e {
            CnfgEntry::ProblemDimension(w) => Some(w.value == "2D"),
            _ => None,
        })
    }
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec("record count");
    let n = r.count("n", 1000)?;
    r.end_line();
    let mut entries = Vec::new();
    for k in 0..n.value {
        r.rec(format!("record {} of {}", k + 1, n.value));
        let (i, _) = r.keyword("keyword", &KEYWORDS)?;
        let e = match i {
            0 => CnfgEntry::MaxBlockNum(r.int("MAXBLOCKNUM")?),
            1 => CnfgEntry::MaxMasterNum(r.int("MAXMASTERNUM")?),
            2 => CnfgEntry::MaxBoundaryNum(r.int("MAXBOUNDARYNUM")?),
            3 => CnfgEntry::CpMethod(r.word("CP_METHOD")?),
            _ => CnfgEntry::ProblemDimension(r.word("PROBLEMDIMENSION")?),
        };
        r.end_line();
        entries.push(e);
    }
    Ok(Box::new(Cnfg { entries }))
}

impl Command for Cnfg {
    /// Capacities and model switches (common-plane method, 2-D mode) before INIT or RRST
    /// (deck-format.md CNFG); after them the original takes no notice, and neither does bloks3d
    /// (with a log line saying so).
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        if s.world.is_some() {
            return s.log("CNFG", "after INIT/RRST: no effect (as the original)");
        }
        if let Some(t) = self.two_d() {
            s.state.two_d = t;
        }
        for e in &self.entries {
            let cap = |v: &Spanned<i64>| usize::try_from(v.value).unwrap_or(0);
            match e {
                CnfgEntry::MaxBlockNum(v) => {
                    s.state.capacity.0 = cap(v);
                    s.state.capacity_given = Some((0, cap(v)));
                }
                CnfgEntry::MaxMasterNum(v) => {
                    s.state.capacity.1 = cap(v);
                    s.state.capacity_given = Some((1, cap(v)));
                }
                CnfgEntry::MaxBoundaryNum(v) => {
                    s.state.capacity.2 = cap(v);
                    s.state.capacity_given = Some((2, cap(v)));
                }
                CnfgEntry::CpMethod(_) | CnfgEntry::ProblemDimension(_) => {}
            }
        }
        if let Some(m) = self.cp_method() {
            s.state.cp_method = Some(m);
        }
        let (b, m, p) = s.state.capacity;
        s.log(
            "CNFG",
            &format!(
                "capacities: {b} blocks, {m} masters, {p} boundaries; common plane {:?}; {}",
                s.state.cp_method.unwrap_or_default(),
                if s.state.two_d { "2-D mode" } else { "3-D" }
            ),
        )
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if cx.st.initialised {
            let at = cx.at;
            cx.warn(
                at,
                "order",
                "comes after INIT or RRST: the original applies CNFG only before them",
            );
        }
        let mut sizes = 0;
        for e in &self.entries {
            match e {
                CnfgEntry::MaxBlockNum(v) | CnfgEntry::MaxMasterNum(v) => {
                    sizes += 1;
                    cx.positive_int(v, "capacity");
                }
                CnfgEntry::MaxBoundaryNum(v) => {
                    sizes += 1;
                    cx.positive_int(v, "MAXBOUNDARYNUM");
                    if v.value > 50 {
                        cx.warn(
                            v.span,
                            "MAXBOUNDARYNUM",
                            "more than 50: the original's per-boundary plot arrays hold 50",
                        );
                    }
                }
                CnfgEntry::CpMethod(w) => {
                    if w.value != "FCP" && w.value != "SLM" {
                        cx.warn_help(
                            w.span,
                            "CP_METHOD",
                            format!("'{}' selects the Shortest Link Method (only 'FCP' selects the Fast Common Plane)", w.value),
                            "write SLM or FCP",
                        );
                    }
                }
                CnfgEntry::ProblemDimension(w) => {
                    if w.value != "2D" && w.value != "3D" {
                        cx.warn(
                            w.span,
                            "PROBLEMDIMENSION",
                            format!("'{}' leaves the 3-D mode (only '2D' selects 2-D)", w.value),
                        );
                    }
                }
            }
        }
        if sizes > 1 {
            let at = cx.at;
            cx.warn(at, "capacity", "with RRST the original remembers only the last size keyword given, so at most one of them overrides the restart file's");
        }
    }
    fn track(&self, st: &mut DeckState) {
        for e in &self.entries {
            match e {
                CnfgEntry::MaxBlockNum(v) => st.capacity.0 = v.value.max(0) as usize,
                CnfgEntry::MaxMasterNum(v) => st.capacity.1 = v.value.max(0) as usize,
                CnfgEntry::MaxBoundaryNum(v) => st.capacity.2 = v.value.max(0) as usize,
                _ => {}
            }
        }
    }
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("number of CNFG records");
        w.line(self.entries.len().to_string());
        for e in &self.entries {
            w.line(match e {
                CnfgEntry::MaxBlockNum(v) => format!("MAXBLOCKNUM {}", v.value),
                CnfgEntry::MaxMasterNum(v) => format!("MAXMASTERNUM {}", v.value),
                CnfgEntry::MaxBoundaryNum(v) => format!("MAXBOUNDARYNUM {}", v.value),
                CnfgEntry::CpMethod(v) => format!("CP_METHOD {}", v.value),
                CnfgEntry::ProblemDimension(v) => format!("PROBLEMDIMENSION {}", v.value),
            });
        }
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "CNFG",
    layer: Layer::Base2005,
    about: "change configuration variables (capacities, CP_METHOD, PROBLEMDIMENSION)",
    parse,
    refused: None,
    unparsed: super::Unparsed::ForgetsCounts,
    leftover_help: None,
};

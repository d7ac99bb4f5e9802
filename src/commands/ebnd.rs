//! EBND: eliminate boundaries. Layout: `n` (line), then n indices (one group). Boundaries are not
//! renumbered.

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned};

/// EBND.
#[derive(Clone, Debug, PartialEq)]
pub struct Ebnd {
    /// Boundary indices to remove.
    pub indices: Vec<Spanned<i64>>,
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec("boundary count");
    let n = r.count("n", 100_000)?;
    r.end_line();
    let mut indices = Vec::new();
    for k in 0..n.value {
        r.rec(format!("index {} of {}", k + 1, n.value));
        indices.push(r.int("boundary")?);
    }
    r.end_line();
    Ok(Box::new(Ebnd { indices }))
}

impl Command for Ebnd {
    /// Removes boundaries; they keep their numbers (deck-format.md EBND).
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let w = s.world("EBND")?;
        let mut done = Vec::new();
        for v in &self.indices {
            let k = Session::index("EBND", "boundary", v.value, w.planes().len())?;
            w.remove_plane(k);
            done.push(k.to_string());
        }
        s.log("EBND", &format!("removed boundaries {}", done.join(" ")))
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if !cx.need_init() {
            return;
        }
        for (k, i) in self.indices.iter().enumerate() {
            cx.boundary(i, "boundary");
            if self.indices[..k].iter().any(|j| j.value == i.value) {
                cx.warn(
                    i.span,
                    "boundary",
                    format!("boundary {} is listed twice", i.value),
                );
            }
        }
    }
    fn track(&self, _st: &mut DeckState) {}
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("n: number of boundaries to remove");
        w.line(self.indices.len().to_string());
        w.comment("boundary indices (0-based)");
        w.ints(&self.indices.iter().map(|i| i.value).collect::<Vec<_>>());
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "EBND",
    layer: Layer::Base2005,
    about: "eliminate boundaries (they keep their numbers)",
    parse,
    refused: None,
    unparsed: super::Unparsed::ForgetsCounts,
    leftover_help: None,
};

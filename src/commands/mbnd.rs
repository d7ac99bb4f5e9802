//! MBND: give boundaries new motions. Layout: `n` (line); per boundary `nb nbc`, then nbc BC
//! records in ABND form, each followed by the discard. The old BCs are replaced.

use super::bc::BoundaryBc;
use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned};

/// One moved boundary.
#[derive(Clone, Debug, PartialEq)]
pub struct Move {
    /// The boundary.
    pub boundary: Spanned<i64>,
    /// Its new BCs.
    pub bcs: Vec<BoundaryBc>,
}

/// MBND.
#[derive(Clone, Debug, PartialEq)]
pub struct Mbnd {
    /// The moves.
    pub moves: Vec<Move>,
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec("boundary count");
    let n = r.count("n", 100_000)?;
    r.end_line();
    let mut moves = Vec::new();
    for k in 0..n.value {
        r.rec_hint(format!("boundary {} of {}", k + 1, n.value), "each entry is 'nb nbc', then nbc BCs 'ftype dx dy dz value speed [duration]', one per line");
        let boundary = r.int("nb")?;
        let nbc = r.count("nbc", 10_000)?;
        r.end_record();
        let mut bcs = Vec::new();
        for b in 0..nbc.value {
            r.rec(format!(
                "boundary {} of {}: BC {} of {}",
                k + 1,
                n.value,
                b + 1,
                nbc.value
            ));
            bcs.push(BoundaryBc::parse(r)?);
            r.end_line();
        }
        moves.push(Move { boundary, bcs });
    }
    Ok(Box::new(Mbnd { moves }))
}

impl Command for Mbnd {
    /// Replaces the BCs of existing boundaries (deck-format.md MBND).
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let w = s.world("MBND")?;
        let dt = w.dt();
        let mut moved = Vec::new();
        for m in &self.moves {
            let k = Session::index("MBND", "boundary", m.boundary.value, w.planes().len())?;
            w.set_plane_bcs(k, super::abnd::plane_bcs("MBND", &m.bcs, dt)?)?;
            moved.push(format!("{k} ({} BCs)", m.bcs.len()));
        }
        s.log(
            "MBND",
            &format!("new BCs on boundaries {}", moved.join(", ")),
        )
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if !cx.need_init() {
            return;
        }
        for m in &self.moves {
            cx.boundary(&m.boundary, "nb");
            for bc in &m.bcs {
                bc.validate(cx, false);
            }
        }
    }
    fn track(&self, _st: &mut DeckState) {}
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("n: number of boundaries to move");
        w.line(self.moves.len().to_string());
        for m in &self.moves {
            w.comment("nb nbc, then BCs 'ftype dx dy dz value speed [duration]'");
            w.ints(&[m.boundary.value, m.bcs.len() as i64]);
            for bc in &m.bcs {
                w.line(bc.line());
            }
        }
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "MBND",
    layer: Layer::Base2005,
    about: "replace the motions of boundaries",
    parse,
    refused: None,
    unparsed: super::Unparsed::ForgetsCounts,
    leftover_help: None,
};

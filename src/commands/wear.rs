//! WEAR [b]: asperity wear of contact friction (docs/mechanisms.md). Layout: `n` (line), then
//! n records `mat1 mat2 tanphi_r w0`: for that material pair the friction coefficient decays
//! with the frictional work W (J) booked to the two surfaces,
//! tan φ(W) = r + (tan φ₀ − r)·e^(−W/w0), with r = `tanphi_r` and tan φ₀ the pair's INIT value.

use super::mech_records::{PairRecord, fmt_records, indices, parse_records, validate_records};
use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader};

const FIELDS: [&str; 2] = ["tanphi_r", "w0"];

/// WEAR.
#[derive(Clone, Debug, PartialEq)]
pub struct Wear {
    /// The records.
    pub records: Vec<PairRecord>,
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    Ok(Box::new(Wear {
        records: parse_records(r, &FIELDS)?,
    }))
}

impl Command for Wear {
    /// Switches wear on for the pairs (engine `set_wear`).
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let w = s.world("WEAR")?;
        let n = w.materials().len();
        let mut done = Vec::new();
        for r in &self.records {
            let (i, j) = indices("WEAR", r, n)?;
            w.set_wear(i, j, r.v(0), r.v(1))?;
            done.push(format!("({i}, {j}) r = {} w0 = {} J", r.v(0), r.v(1)));
        }
        s.log(
            "WEAR",
            &format!("friction wear for pairs {}", done.join(", ")),
        )
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if !validate_records(cx, &self.records) {
            return;
        }
        for r in &self.records {
            cx.tan_phi(&r.values[0], "tanphi_r");
            cx.positive(&r.values[1], "w0");
        }
    }
    fn track(&self, _st: &mut DeckState) {}
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("tanphi_r: residual tan φ; w0: decay work (J)");
        fmt_records(w, &FIELDS, &self.records);
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "WEAR",
    layer: Layer::Base2005,
    about: "[b] friction decaying with frictional work (asperity wear) for material pairs",
    parse,
    refused: None,
    unparsed: super::Unparsed::KeepsCounts,
    leftover_help: None,
};

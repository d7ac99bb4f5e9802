//! PLST [b]: elasto-plastic normal contact law of Walton & Braun (1986) (docs/mechanisms.md).
//! Layout: `n` (line), then n records `mat1 mat2 k_ratio`: for that material pair each contact
//! point loads with the pair's kn and unloads and reloads with k_ratio·kn (k_ratio ≥ 1; 1 is
//! elastic), so a load cycle beyond the largest load so far leaves a permanent overlap.

use super::mech_records::{
    PairRecord, check_normal_law, fmt_records, indices, parse_records, track_normal_law,
    validate_records,
};
use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader};

const FIELDS: [&str; 1] = ["k_ratio"];

/// PLST.
#[derive(Clone, Debug, PartialEq)]
pub struct Plst {
    /// The records.
    pub records: Vec<PairRecord>,
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    Ok(Box::new(Plst {
        records: parse_records(r, &FIELDS)?,
    }))
}

impl Command for Plst {
    /// Switches the pairs to the Walton & Braun law (engine `set_plastic`).
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let w = s.world("PLST")?;
        let n = w.materials().len();
        let mut done = Vec::new();
        for r in &self.records {
            let (i, j) = indices("PLST", r, n)?;
            w.set_plastic(i, j, r.v(0))?;
            done.push(format!("({i}, {j}) k_ratio = {}", r.v(0)));
        }
        s.log(
            "PLST",
            &format!("elasto-plastic contacts for pairs {}", done.join(", ")),
        )
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if !validate_records(cx, &self.records) {
            return;
        }
        for r in &self.records {
            let v = &r.values[0];
            if v.value < 1.0 {
                cx.error_help(
                    v.span,
                    "k_ratio",
                    format!("must be at least 1, found {}", v.value),
                    "k_ratio is the unloading stiffness over the loading stiffness kn; 1 is elastic",
                );
            } else if v.value == 1.0 {
                cx.warn(
                    v.span,
                    "k_ratio",
                    "k_ratio 1 is elastic: the pair's spring is kn·d (without the K1 term)",
                );
            }
        }
        check_normal_law(cx, &self.records, "HRTZ");
    }
    fn track(&self, st: &mut DeckState) {
        track_normal_law(st, &self.records, "PLST");
    }
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("k_ratio: unloading and reloading stiffness over kn (≥ 1)");
        fmt_records(w, &FIELDS, &self.records);
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "PLST",
    layer: Layer::Base2005,
    about: "[b] elasto-plastic (Walton & Braun) normal contact law for material pairs",
    parse,
    refused: None,
    unparsed: super::Unparsed::KeepsCounts,
    leftover_help: None,
};

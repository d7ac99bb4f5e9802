//! HRTZ [b]: stress-dependent contact stiffness (docs/mechanisms.md). Layout: `n` (line), then
//! n records `mat1 mat2 radius`: for that material pair the normal force follows Hertz,
//! Fn = (4/3)·E*·√R*·d^(3/2), with E* from the materials' E and ν and R* = `radius` (0: half
//! the smaller block's equivalent diameter), and the tangential stiffness follows Mindlin,
//! kt = 8·G*·√(R*·d).

use super::mech_records::{
    PairRecord, check_normal_law, fmt_records, indices, parse_records, track_normal_law,
    validate_records,
};
use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader};

const FIELDS: [&str; 1] = ["radius"];

/// HRTZ.
#[derive(Clone, Debug, PartialEq)]
pub struct Hrtz {
    /// The records.
    pub records: Vec<PairRecord>,
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    Ok(Box::new(Hrtz {
        records: parse_records(r, &FIELDS)?,
    }))
}

impl Command for Hrtz {
    /// Switches the pairs to Hertz–Mindlin contacts (engine `set_hertz`).
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let w = s.world("HRTZ")?;
        let n = w.materials().len();
        let mut done = Vec::new();
        for r in &self.records {
            let (i, j) = indices("HRTZ", r, n)?;
            w.set_hertz(i, j, r.v(0))?;
            done.push(format!("({i}, {j}) R* = {}", r.v(0)));
        }
        s.log(
            "HRTZ",
            &format!("Hertz–Mindlin contacts for pairs {}", done.join(", ")),
        )
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if !validate_records(cx, &self.records) {
            return;
        }
        for r in &self.records {
            cx.non_negative(&r.values[0], "radius");
        }
        check_normal_law(cx, &self.records, "PLST");
    }
    fn track(&self, st: &mut DeckState) {
        track_normal_law(st, &self.records, "HRTZ");
    }
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("radius: R* (m); 0 = half the smaller block's equivalent diameter");
        fmt_records(w, &FIELDS, &self.records);
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "HRTZ",
    layer: Layer::Base2005,
    about: "[b] Hertz–Mindlin (stress-dependent) contact stiffness for material pairs",
    parse,
    refused: None,
    unparsed: super::Unparsed::KeepsCounts,
    leftover_help: None,
};

//! SKCT: skip contact detection between material pairs. Layout: `m` (line, m ≤ 10), then m pairs
//! `matA matB` with **no** discard after them (the original then reads the next command name from
//! the same place; bloks3d also skips a trailing comment there).

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned};

/// SKCT.
#[derive(Clone, Debug, PartialEq)]
pub struct Skct {
    /// The material pairs (either order).
    pub pairs: Vec<(Spanned<i64>, Spanned<i64>)>,
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec("pair count");
    let m = r.count("m", 1000)?;
    r.end_line();
    let mut pairs = Vec::new();
    for k in 0..m.value {
        r.rec(format!("pair {} of {}", k + 1, m.value));
        let a = r.int("matA")?;
        let b = r.int("matB")?;
        r.end_record();
        pairs.push((a, b));
    }
    Ok(Box::new(Skct { pairs }))
}

impl Command for Skct {
    /// Skips contacts between these material pairs, in either order (deck-format.md SKCT).
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let w = s.world("SKCT")?;
        let n = w.materials().len();
        let mut pairs = Vec::new();
        for (a, b) in &self.pairs {
            pairs.push((
                Session::index("SKCT", "material", a.value, n)?,
                Session::index("SKCT", "material", b.value, n)?,
            ));
        }
        let text = format!("{pairs:?}");
        w.set_skipped_materials(pairs);
        s.log(
            "SKCT",
            &format!("contacts skipped between materials {text}"),
        )
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if !cx.need_init() {
            return;
        }
        if self.pairs.len() > 10 {
            let at = cx.at;
            cx.error(
                at,
                "m",
                format!(
                    "the original holds at most 10 pairs, found {}",
                    self.pairs.len()
                ),
            );
        }
        for (a, b) in &self.pairs {
            cx.material(a, "matA");
            cx.material(b, "matB");
        }
    }
    fn track(&self, _st: &mut DeckState) {}
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("m: number of material pairs, then 'matA matB' per pair");
        w.line(self.pairs.len().to_string());
        for (a, b) in &self.pairs {
            w.ints(&[a.value, b.value]);
        }
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "SKCT",
    layer: Layer::Base2005,
    about: "skip contact detection between material pairs",
    parse,
    refused: None,
    unparsed: super::Unparsed::KeepsCounts,
    leftover_help: None,
};

//! ZVEL: set every velocity to zero. No data.

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader};

/// ZVEL.
#[derive(Clone, Debug, PartialEq)]
pub struct Zvel;

fn parse(_r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    Ok(Box::new(Zvel))
}

impl Command for Zvel {
    /// Zeroes every velocity (deck-format.md ZVEL).
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        s.world("ZVEL")?.zero_velocities();
        s.log("ZVEL", "velocities zeroed")
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        cx.need_init();
    }
    fn track(&self, _st: &mut DeckState) {}
    fn fmt_records(&self, _w: &mut DeckWriter) {}
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "ZVEL",
    layer: Layer::Base2005,
    about: "zero all velocities",
    parse,
    refused: None,
    unparsed: super::Unparsed::KeepsCounts,
    leftover_help: None,
};

//! OTPC (later, liwei): at each plot event also write block centroids to a file. Layout: `file`
//! (line).

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned};

/// OTPC.
#[derive(Clone, Debug, PartialEq)]
pub struct Otpc {
    /// The centroid file.
    pub file: Spanned<String>,
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec("output file");
    let file = r.word("file")?;
    r.end_line();
    Ok(Box::new(Otpc { file }))
}

impl Command for Otpc {
    /// From now on each plot event writes an `x,y,z` centroid line per block to the file
    /// (in OUT; deck-format.md OTPC).
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let path = std::path::PathBuf::from(&self.file.value);
        std::fs::write(s.out().join(&path), "")?;
        s.state.otpc = Some(super::session::ExtraFile {
            path,
            block: None,
            events: 0,
        });
        s.log(
            "OTPC",
            &format!("block centroids into {} at each plot", self.file.value),
        )
    }
    fn validate(&self, _cx: &mut Validate<'_>) {}
    fn track(&self, _st: &mut DeckState) {}
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("file: centroid output (x,y,z per block at each plot)");
        w.line(&self.file.value);
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "OTPC",
    layer: Layer::Later2017,
    about: "(later) write block centroids at each plot event",
    parse,
    refused: None,
    unparsed: super::Unparsed::KeepsCounts,
    leftover_help: None,
};

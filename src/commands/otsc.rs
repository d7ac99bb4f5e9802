//! OTSC (later, liwei): at each print write the contacts of one block. Layout: `block` (line),
//! `file` (line).

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned};

/// OTSC.
#[derive(Clone, Debug, PartialEq)]
pub struct Otsc {
    /// The block.
    pub block: Spanned<i64>,
    /// The contact file (the `vect.txt` layout of appendix C, with `stage-k` lines).
    pub file: Spanned<String>,
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec("block");
    let block = r.int("block")?;
    r.end_line();
    r.rec("output file");
    let file = r.word("file")?;
    r.end_line();
    Ok(Box::new(Otsc { block, file }))
}

impl Command for Otsc {
    /// From now on each print event writes the block's contacts to the file (in OUT; deck-format.md
    /// OTSC).
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let n = s.world("OTSC")?.blocks().len();
        let block = Session::index("OTSC", "block", self.block.value, n)?;
        let path = std::path::PathBuf::from(&self.file.value);
        std::fs::write(s.out().join(&path), "")?;
        s.state.otsc = Some(super::session::ExtraFile {
            path,
            block: Some(block),
            events: 0,
        });
        s.log(
            "OTSC",
            &format!(
                "contacts of block {block} into {} at each print",
                self.file.value
            ),
        )
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if cx.need_init() {
            cx.block(&self.block, "block");
        }
    }
    fn track(&self, _st: &mut DeckState) {}
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("block whose contacts are written");
        w.line(self.block.value.to_string());
        w.comment("file");
        w.line(&self.file.value);
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "OTSC",
    layer: Layer::Later2017,
    about: "(later) write one block's contacts at each print",
    parse,
    refused: None,
    unparsed: super::Unparsed::KeepsCounts,
    leftover_help: None,
};

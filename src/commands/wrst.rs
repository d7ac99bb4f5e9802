//! WRST: write a restart file under a given name. Layout: one file name (line).

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned};

/// WRST.
#[derive(Clone, Debug, PartialEq)]
pub struct Wrst {
    /// The file to write.
    pub file: Spanned<String>,
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec("restart file");
    let file = r.word("file")?;
    r.end_line();
    Ok(Box::new(Wrst { file }))
}

impl Command for Wrst {
    /// Writes a restart with the given name into OUT (deck-format.md WRST; bloks3d's checked format).
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        s.world("WRST")?;
        s.note_new_blocks();
        s.state.pos.command_done = true;
        let p = s.write_restart(&self.file.value)?;
        s.log("WRST", &format!("wrote restart {}", p.display()))
    }
    /// The name must be a plain file name inside OUT ([`plain_name_problem`]).
    ///
    /// [`plain_name_problem`]: crate::io::restart::plain_name_problem
    fn validate(&self, cx: &mut Validate<'_>) {
        cx.need_init();
        if let Some(why) = crate::io::restart::plain_name_problem(&self.file.value) {
            cx.error_help(
                self.file.span,
                "file",
                why,
                "WRST writes into the run folder (--out); give a name such as 'rst_final'",
            );
        }
    }
    fn track(&self, _st: &mut DeckState) {}
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("restart file to write");
        w.line(&self.file.value);
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "WRST",
    layer: Layer::Base2005,
    about: "write a restart file",
    parse,
    refused: None,
    unparsed: super::Unparsed::KeepsCounts,
    leftover_help: None,
};

//! CPTD [b]: contact points at their true depth. Layout: `MODE` (line): 1 on, 0 the original's
//! rule. The original gives each contact point the mean of the two bodies' depths at the point
//! plus gap/2 (engine.md §4.6): the deepest point gets the gap, but a corner that has just
//! entered the selection band (its surfaces touching, no penetration) gets half of it, so a
//! contact's force jumps by half each time such a corner enters or leaves the band. A stone
//! held in a strong force chain then flickers between one point and two every step, and a
//! loaded sample never comes to rest (docs/shearbox.md). With CPTD each point's overlap is the
//! true penetration there (the sum of the two depths), and a stuck pair's shear force is
//! shared in proportion to depth as a slipping pair's is (engine.md §4.7), so both are
//! continuous as corners enter and leave the band. Engine: `World::set_point_depth`.

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned};
use crate::engine::PointDepth;

/// CPTD.
#[derive(Clone, Debug, PartialEq)]
pub struct Cptd {
    /// 1: true depth; 0: the original's mean depth plus gap/2.
    pub mode: Spanned<i64>,
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec_hint("cptd record", "CPTD takes 'MODE' (1 or 0) on the line after CPTD");
    let mode = r.int("MODE")?;
    r.end_line();
    Ok(Box::new(Cptd { mode }))
}

impl Command for Cptd {
    /// Sets the rule from the next detection on and logs it.
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let w = s.world("CPTD")?;
        let before = w.point_depth();
        let rule = if self.mode.value == 1 {
            PointDepth::True
        } else {
            PointDepth::Original
        };
        w.set_point_depth(rule);
        s.log(
            "CPTD",
            &format!(
                "{} (was: {})",
                super::volc::rule_name(rule),
                super::volc::rule_name(before)
            ),
        )
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        super::volc::validate_mode(
            cx,
            &self.mode,
            "1 puts every contact point at its true penetration; 0 keeps the original's rule",
        );
    }
    fn track(&self, _st: &mut DeckState) {}
    fn fmt_records(&self, w: &mut DeckWriter) {
        super::volc::fmt_mode(&self.mode, w);
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "CPTD",
    layer: Layer::Later2017,
    about: "(bloks3d) contact points at their true penetration, so a contact's force is continuous",
    parse,
    refused: None,
    unparsed: super::Unparsed::KeepsCounts,
    leftover_help: None,
};

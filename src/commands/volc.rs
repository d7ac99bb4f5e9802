//! VOLC [b]: contact depth from the overlap volume. Layout: `MODE` (line): 1 on, 0 back to the
//! original's contact points. From the next detection on, every real contact (block–block and
//! block–wall) is one point at the centroid of the two bodies' overlap, with depth
//! d = 3V/|S| (V the overlap volume, S the vector area of A's surface inside B), on the plane
//! normal to S (engine.md §4.6 "The overlap volume"). The pair's law is unchanged:
//! Fn = kn·d + K1·d^POWER2, with shear, cap, dashpots and tension cut as before. For a corner d
//! is its true penetration, so kn means what it means for the original's single point; an
//! edge on a face is 1.5 kn stiff (the original: 2 points) and a face on a face 3 kn (the
//! original: a point per corner). V, S and the centroid are continuous in the poses whichever
//! features meet, so the force no longer jumps when a corner, edge or face enters or leaves
//! the common plane's selection band (docs/shearbox.md). Engine: `World::set_point_depth`.

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned};
use crate::engine::PointDepth;

/// VOLC.
#[derive(Clone, Debug, PartialEq)]
pub struct Volc {
    /// 1: the overlap volume; 0: the original's contact points.
    pub mode: Spanned<i64>,
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec_hint("volc record", "VOLC takes 'MODE' (1 or 0) on the line after VOLC");
    let mode = r.int("MODE")?;
    r.end_line();
    Ok(Box::new(Volc { mode }))
}

/// How a contact rule reads in the log (CPTD and VOLC).
pub(super) fn rule_name(r: PointDepth) -> &'static str {
    match r {
        PointDepth::Original => "the original's contact points (mean depth plus gap/2)",
        PointDepth::True => "contact points at their true penetration (CPTD)",
        PointDepth::Volume => "one point per contact from the overlap volume (VOLC)",
    }
}

/// The checks of a contact rule's `MODE` (CPTD and VOLC): INIT or RRST before it, 0 or 1.
pub(super) fn validate_mode(cx: &mut Validate<'_>, mode: &Spanned<i64>, help: &str) {
    cx.need_init();
    if mode.value != 0 && mode.value != 1 {
        cx.error_help(
            mode.span,
            "MODE",
            format!("must be 0 or 1, found {}", mode.value),
            help,
        );
    }
}

/// How a contact rule's `MODE` is written back (CPTD and VOLC).
pub(super) fn fmt_mode(mode: &Spanned<i64>, w: &mut DeckWriter) {
    w.comment("MODE");
    w.line(mode.value.to_string());
}

impl Command for Volc {
    /// Sets the contact rule from the next detection on and logs it.
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let w = s.world("VOLC")?;
        let before = w.point_depth();
        let rule = if self.mode.value == 1 {
            PointDepth::Volume
        } else {
            PointDepth::Original
        };
        w.set_point_depth(rule);
        s.log(
            "VOLC",
            &format!("{} (was: {})", rule_name(rule), rule_name(before)),
        )
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        validate_mode(
            cx,
            &self.mode,
            "1 takes each contact's depth from the overlap volume; 0 goes back to the original's contact points",
        );
    }
    fn track(&self, _st: &mut DeckState) {}
    fn fmt_records(&self, w: &mut DeckWriter) {
        fmt_mode(&self.mode, w);
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "VOLC",
    layer: Layer::Later2017,
    about: "(bloks3d) one point per contact from the overlap volume, so a contact's force is continuous whichever features meet",
    parse,
    refused: None,
    unparsed: super::Unparsed::KeepsCounts,
    leftover_help: None,
};

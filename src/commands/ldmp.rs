//! LDMP [b]: local (non-viscous) damping of the blocks. Layout: `ALPHA` (line). From the next
//! cycle each component of a free individual block's resultant force and moment is reduced by
//! ALPHA times its magnitude against the block's motion in that component (Cundall's local
//! damping, engine `set_local_damping`, docs/engine.md §4.3). It brings a loaded sample to
//! rest where the global (mass-proportional) damping of GLDGRT only slows its creep: it acts
//! on the unbalanced force whatever the frequency of the motion, and vanishes at equilibrium.
//! `LDMP` / `0` switches it off again, e.g. before shearing.

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned, fmt_real};

/// LDMP.
#[derive(Clone, Debug, PartialEq)]
pub struct Ldmp {
    /// α, 0 ≤ α < 1.
    pub alpha: Spanned<f64>,
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec_hint("ldmp record", "LDMP takes 'ALPHA' on the line after LDMP");
    let alpha = r.real("ALPHA")?;
    r.end_line();
    Ok(Box::new(Ldmp { alpha }))
}

impl Command for Ldmp {
    /// Sets the blocks' local damping and logs it.
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let w = s.world("LDMP")?;
        let before = w.local_damping();
        w.set_local_damping(self.alpha.value)?;
        let what = if self.alpha.value == 0.0 {
            "off".to_string()
        } else {
            format!(
                "alpha = {}; it makes spring and dashpot count {} times in the stable time step (a DTBK after this LDMP accounts for it)",
                self.alpha.value,
                1.0 + self.alpha.value
            )
        };
        s.log(
            "LDMP",
            &format!("local damping of the blocks {what} (was alpha = {before})"),
        )
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        cx.need_init();
        let a = &self.alpha;
        if !(0.0..1.0).contains(&a.value) {
            cx.error_help(
                a.span,
                "ALPHA",
                format!("must be in [0, 1), found {}", a.value),
                "ALPHA is the fraction of each unbalanced force component that opposes the motion; 0.7 is the usual choice for bringing a sample to rest, 0 switches it off",
            );
        }
    }
    fn track(&self, _st: &mut DeckState) {}
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("ALPHA");
        w.line(fmt_real(self.alpha.value));
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "LDMP",
    layer: Layer::Later2017,
    about: "(bloks3d) local damping of the blocks: each force component reduced by ALPHA times its size against the motion",
    parse,
    refused: None,
    unparsed: super::Unparsed::KeepsCounts,
    leftover_help: None,
};

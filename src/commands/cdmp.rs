//! CDMP [b]: the contact dashpots of every pair from the pair's own mass. Layout: `ZETA`
//! (line). The original has one normal dashpot AA3 = CTDGRT·2√(kn·ρ·BSIZAV³) and one shear
//! dashpot AA4 for every pair: the damping ratio CTDGRT of a BSIZAV cube. A stone much lighter
//! than that cube, or pushed far off its centroid, sees the same dashpot as over-critical
//! (ζ = 2.3 for the lightest stones of perf-drop1000), and the explicit scheme then needs a step
//! about ten times shorter to bring its contacts to rest (DTBK, docs/engine.md §4.1). With CDMP
//! each point's normal dashpot is 2·ZETA·√(kn·m_pair), m_pair the pair's eccentric effective
//! mass, and the shear one that times ks/kn (engine `set_pair_dashpots`, docs/engine.md §4.7):
//! every contact has the damping ratio ZETA. `CDMP` / `0` goes back to the original's dashpots.

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned, fmt_real};

/// CDMP.
#[derive(Clone, Debug, PartialEq)]
pub struct Cdmp {
    /// The damping ratio ζ of every contact (0: the original's AA3, AA4).
    pub zeta: Spanned<f64>,
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec_hint("cdmp record", "CDMP takes 'ZETA' on the line after CDMP");
    let zeta = r.real("ZETA")?;
    r.end_line();
    Ok(Box::new(Cdmp { zeta }))
}

impl Command for Cdmp {
    /// Sets the per-pair dashpots and logs them.
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let w = s.world("CDMP")?;
        let before = w.pair_dashpot_ratio();
        w.set_pair_dashpots(self.zeta.value)?;
        let what = if self.zeta.value == 0.0 {
            "the original's dashpots AA3, AA4 for every pair".to_string()
        } else {
            format!(
                "dashpots from each pair's own mass, damping ratio {} (a DTBK after this CDMP sizes DT with them)",
                self.zeta.value
            )
        };
        s.log("CDMP", &format!("{what} (ratio before: {before})"))
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        cx.need_init();
        let z = &self.zeta;
        if !(z.value >= 0.0 && z.value.is_finite()) {
            cx.error_help(
                z.span,
                "ZETA",
                format!("must be a finite number >= 0, found {}", z.value),
                "ZETA is the damping ratio of every contact (0.2 is the original's CTDGRT default); 0 goes back to the original's dashpots",
            );
        }
    }
    fn track(&self, _st: &mut DeckState) {}
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("ZETA");
        w.line(fmt_real(self.zeta.value));
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "CDMP",
    layer: Layer::Later2017,
    about: "(bloks3d) contact dashpots from each pair's own mass, one damping ratio for every contact",
    parse,
    refused: None,
    unparsed: super::Unparsed::KeepsCounts,
    leftover_help: None,
};

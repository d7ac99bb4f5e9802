//! DTBK [b]: the time step from the blocks themselves. Layout: `SAFETY NPOINTS` (line). The
//! original sizes DT for a cube of BSIZMN on one contact point (engine.md §4.1); light, flat or
//! elongated stones touching at two or more points off their centroid respond to a contact
//! with a fraction of that mass, and the explicit scheme goes unstable on them (stones
//! launched from a resting pile, docs/performance.md). DTBK sets
//! DT = SAFETY × the stable step of the lightest eccentric response on NPOINTS points of the
//! stiffest pair, with the contact dashpots (engine `set_time_step_from_blocks`); FRAC, K1 and
//! TOLCTC stay as they are.

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned, fmt_real};

/// DTBK.
#[derive(Clone, Debug, PartialEq)]
pub struct Dtbk {
    /// The fraction of the stable step to run at (0 < SAFETY ≤ 1).
    pub safety: Spanned<f64>,
    /// Contact points acting together on the lightest block (≥ 1).
    pub points: Spanned<f64>,
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec_hint(
        "dtbk record",
        "DTBK takes 'SAFETY NPOINTS' on the line after DTBK",
    );
    let safety = r.real("SAFETY")?;
    let points = r.real("NPOINTS")?;
    r.end_line();
    Ok(Box::new(Dtbk { safety, points }))
}

impl Command for Dtbk {
    /// Sets DT from the live blocks and logs the old and new DT and what sized it.
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let w = s.world("DTBK")?;
        let r = w.set_time_step_from_blocks(self.safety.value, self.points.value)?;
        s.log(
            "DTBK",
            &format!(
                "DT = {:e} s (was {:e} s, ratio {:.4}): {} x the stable step of block {} (eccentric effective mass {:e} kg, pair mass half of it) on {} points, contact stiffness {:e} N/m, damping ratio {:.3}",
                r.dt,
                r.old_dt,
                r.dt / r.old_dt,
                self.safety.value,
                r.block,
                r.eccentric_mass,
                self.points.value,
                r.stiffness,
                r.damping_ratio
            ),
        )
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        cx.need_init();
        let s = &self.safety;
        if !(s.value > 0.0 && s.value <= 1.0) {
            cx.error_help(
                s.span,
                "SAFETY",
                format!("must be in (0, 1], found {}", s.value),
                "SAFETY is the fraction of the stable step DTBK runs at; 0.5 is a usual choice",
            );
        }
        let p = &self.points;
        if !(p.value >= 1.0 && p.value.is_finite()) {
            cx.error_help(
                p.span,
                "NPOINTS",
                format!("must be at least 1, found {}", p.value),
                "NPOINTS is how many contact points push on the lightest block at once: 2 for an edge on a face, 4 for a face on a face",
            );
        }
        if cx.st.blocks == Some(0) {
            let at = cx.at;
            cx.error_help(
                at,
                "order",
                "comes before any block is generated",
                "DTBK sizes DT from the blocks present: put it after the last GENB or CBLK",
            );
        }
    }
    fn track(&self, _st: &mut DeckState) {}
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("SAFETY NPOINTS");
        w.line(format!(
            "{} {}",
            fmt_real(self.safety.value),
            fmt_real(self.points.value)
        ));
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "DTBK",
    layer: Layer::Later2017,
    about: "(bloks3d) time step from the blocks' own eccentric masses and contact stiffness, not a BSIZMN cube",
    parse,
    refused: None,
    unparsed: super::Unparsed::KeepsCounts,
    leftover_help: None,
};

//! PBND [b]: a periodic boundary. Layout: `IAXIS LO HI` (line). From now on axis IAXIS (1 = x,
//! 2 = y, 3 = z) repeats with period HI − LO: a free block whose centroid leaves [LO, HI)
//! re-enters at the other side with its motion and contacts, and stones at the two sides
//! touch across the boundary (the nearest image; engine `set_periodic`, docs/engine.md §4.9).
//! It replaces the rigid transverse planes of a slice of track or of a sample: the deck then
//! has no ABND plane across that axis. `HI` = `LO` makes the axis non-periodic again.
//! Restarts keep it (format version 7).

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned, fmt_real};

/// PBND.
#[derive(Clone, Debug, PartialEq)]
pub struct Pbnd {
    /// The axis, 1 = x, 2 = y, 3 = z.
    pub axis: Spanned<i64>,
    /// Lower end of the periodic cell (m).
    pub lo: Spanned<f64>,
    /// Upper end (m); equal to `lo` switches the axis off.
    pub hi: Spanned<f64>,
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec_hint("pbnd record", "PBND takes 'IAXIS LO HI' on the line after PBND");
    let axis = r.int("IAXIS")?;
    let lo = r.real("LO")?;
    let hi = r.real("HI")?;
    r.end_line();
    Ok(Box::new(Pbnd { axis, lo, hi }))
}

impl Pbnd {
    fn cell(&self) -> Option<(f64, f64)> {
        (self.hi.value != self.lo.value).then_some((self.lo.value, self.hi.value))
    }
}

impl Command for Pbnd {
    /// Sets (or clears) the periodic axis and logs it.
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let w = s.world("PBND")?;
        let axis = (self.axis.value - 1) as usize;
        w.set_periodic(axis, self.cell())?;
        let name = ["x", "y", "z"][axis];
        let what = match self.cell() {
            Some((lo, hi)) => format!(
                "axis {name} periodic over [{lo}, {hi}) (period {} m): blocks leaving one side enter the other, contacts across it",
                hi - lo
            ),
            None => format!("axis {name} no longer periodic"),
        };
        s.log("PBND", &what)
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        cx.need_init();
        let a = &self.axis;
        if !(1..=3).contains(&a.value) {
            cx.error_help(
                a.span,
                "IAXIS",
                format!("must be 1, 2 or 3, found {}", a.value),
                "IAXIS names the periodic axis: 1 = x, 2 = y, 3 = z",
            );
        }
        for f in [&self.lo, &self.hi] {
            if !f.value.is_finite() {
                cx.error(f.span, "LO/HI", format!("must be finite, found {}", f.value));
            }
        }
        if self.hi.value < self.lo.value {
            cx.error_help(
                self.hi.span,
                "HI",
                format!("must be above LO = {}, found {}", self.lo.value, self.hi.value),
                "the periodic cell is [LO, HI); HI = LO switches the axis off",
            );
        }
    }
    fn track(&self, _st: &mut DeckState) {}
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("IAXIS LO HI");
        w.line(format!(
            "{} {} {}",
            self.axis.value,
            fmt_real(self.lo.value),
            fmt_real(self.hi.value)
        ));
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "PBND",
    layer: Layer::Later2017,
    about: "(bloks3d) periodic boundary along an axis: blocks leaving one side enter the other, contacts across it",
    parse,
    refused: None,
    unparsed: super::Unparsed::KeepsCounts,
    leftover_help: None,
};

//! EBKR (later, liwei): delete individual blocks with any corner inside a box. Layout:
//! `xmin xmax ymin ymax zmin zmax` (line).

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned};

/// EBKR.
#[derive(Clone, Debug, PartialEq)]
pub struct Ebkr {
    /// `xmin xmax ymin ymax zmin zmax` (m).
    pub bounds: [Spanned<f64>; 6],
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec_hint(
        "box",
        "EBKR takes 'xmin xmax ymin ymax zmin zmax' on one line",
    );
    let bounds = [
        r.real("xmin")?,
        r.real("xmax")?,
        r.real("ymin")?,
        r.real("ymax")?,
        r.real("zmin")?,
        r.real("zmax")?,
    ];
    r.end_line();
    Ok(Box::new(Ebkr { bounds }))
}

impl Command for Ebkr {
    /// Deletes individual blocks with any corner inside the box (deck-format.md EBKR).
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let b6: Vec<f64> = self.bounds.iter().map(|v| v.value).collect();
        let w = s.world("EBKR")?;
        let inside =
            |p: &crate::geom::Vec3| (0..3).all(|k| p[k] >= b6[2 * k] && p[k] <= b6[2 * k + 1]);
        let doomed: Vec<usize> = w
            .blocks()
            .iter()
            .enumerate()
            .filter(|(_, b)| b.alive && b.master.is_none())
            .filter(|(_, b)| {
                let r = b.orientation.to_rotation_matrix();
                b.shape
                    .corners
                    .iter()
                    .any(|c| inside(&(b.position + r * c)))
            })
            .map(|(i, _)| i)
            .collect();
        for &i in &doomed {
            w.delete_block(i);
        }
        s.log(
            "EBKR",
            &format!(
                "deleted {} blocks with a corner in the box {b6:?}",
                doomed.len()
            ),
        )
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if !cx.need_init() {
            return;
        }
        for (a, n) in ["x", "y", "z"].iter().enumerate() {
            let (lo, hi) = (&self.bounds[2 * a], &self.bounds[2 * a + 1]);
            if hi.value < lo.value {
                cx.error(
                    hi.span,
                    &format!("{n}max"),
                    format!("{} is below {n}min {}", hi.value, lo.value),
                );
            }
        }
    }
    fn track(&self, _st: &mut DeckState) {}
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("xmin xmax ymin ymax zmin zmax (m)");
        w.reals(&self.bounds.iter().map(|b| b.value).collect::<Vec<_>>());
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "EBKR",
    layer: Layer::Later2017,
    about: "(later) delete individual blocks with a corner inside a box",
    parse,
    refused: None,
    unparsed: super::Unparsed::ForgetsCounts,
    leftover_help: None,
};

//! CBLK: copy blocks n1..n2, translated by (dx, dy, dz). Layout: `n1 n2 dx dy dz` (line).
//! Writes `<base>_0`.

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate, v3};
use crate::deck::{DeckWriter, PResult, Reader, Spanned, fmt_real};

/// CBLK.
#[derive(Clone, Debug, PartialEq)]
pub struct Cblk {
    /// First block.
    pub n1: Spanned<i64>,
    /// Last block (inclusive).
    pub n2: Spanned<i64>,
    /// Translation (m).
    pub shift: [Spanned<f64>; 3],
}

impl Cblk {
    /// Number of copies (n2 − n1 + 1, or 0).
    pub fn copies(&self) -> usize {
        usize::try_from(self.n2.value - self.n1.value + 1).unwrap_or(0)
    }
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec_hint(
        "copy record",
        "CBLK takes 'n1 n2 dx dy dz' on the line after CBLK",
    );
    let n1 = r.int("n1")?;
    let n2 = r.int("n2")?;
    let shift = r.vec3(["dx", "dy", "dz"])?;
    r.end_line();
    Ok(Box::new(Cblk { n1, n2, shift }))
}

impl Command for Cblk {
    /// Appends translated copies of blocks n1..n2 (deck-format.md CBLK): geometry, mass, inertia and
    /// constant force (AFRC additions included) kept; velocities and contact forces zeroed;
    /// deleted slots stay deleted; contacts with both blocks in the range are duplicated and
    /// shifted. Writes `<base>_0`.
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let n = self.copies();
        s.check_block_capacity("CBLK", n)?;
        let [dx, dy, dz] = super::v3(&self.shift);
        let d = crate::geom::Vec3::new(dx, dy, dz);
        let w = s.world("CBLK")?;
        let nb = w.blocks().len();
        let n1 = Session::index("CBLK", "block n1", self.n1.value, nb)?;
        let n2 = Session::index("CBLK", "block n2", self.n2.value, nb)?;
        if n2 < n1 {
            return Err(RunError::cmd(
                "CBLK",
                format!("n2 = {n2} is below n1 = {n1}"),
            ));
        }
        w.copy_blocks(n1, n2, d)?;
        let live = (nb..nb + n).filter(|&i| w.blocks()[i].alive).count();
        s.log(
            "CBLK",
            &format!(
                "copied blocks {n1}..{n2} to {nb}..{} ({live} live), shifted by ({dx}, {dy}, {dz})",
                nb + n - 1
            ),
        )?;
        s.write_zero("CBLK")
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if !cx.need_init() {
            return;
        }
        cx.block(&self.n1, "n1");
        cx.block(&self.n2, "n2");
        if self.n2.value < self.n1.value {
            cx.error(
                self.n2.span,
                "n2",
                format!("the range {}..{} is empty", self.n1.value, self.n2.value),
            );
        }
        if let Some(b) = cx.st.blocks
            && b + self.copies() > cx.st.capacity.0
        {
            cx.error_help(
                self.n2.span,
                "n2",
                format!(
                    "{} blocks exceed the block capacity {}",
                    b + self.copies(),
                    cx.st.capacity.0
                ),
                "the original does not check this; raise it with CNFG MAXBLOCKNUM",
            );
        }
    }
    fn track(&self, st: &mut DeckState) {
        let nc: Vec<Option<usize>> = (0..self.copies())
            .map(|k| {
                usize::try_from(self.n1.value)
                    .ok()
                    .and_then(|n1| st.block_nc.get(n1 + k).copied().flatten())
            })
            .collect();
        st.add_blocks(nc);
        st.wrote_zero = true;
    }
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("n1 n2 dx dy dz: copy blocks n1..n2 shifted by (dx, dy, dz) m");
        let s = v3(&self.shift);
        w.line(format!(
            "{} {} {} {} {}",
            self.n1.value,
            self.n2.value,
            fmt_real(s[0]),
            fmt_real(s[1]),
            fmt_real(s[2])
        ));
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "CBLK",
    layer: Layer::Base2005,
    about: "copy individual blocks n1..n2, translated",
    parse,
    refused: None,
    unparsed: super::Unparsed::ForgetsCounts,
    leftover_help: None,
};

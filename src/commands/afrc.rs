//! AFRC: from a given cycle, add a constant force or moment to a rigid individual block.
//! Layout: one line `block cycle FORCE|MOMENT fx fy fz`.

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate, v3};
use crate::deck::{DeckWriter, PResult, Reader, Spanned, fmt_real};

/// AFRC.
#[derive(Clone, Debug, PartialEq)]
pub struct Afrc {
    /// The block.
    pub block: Spanned<i64>,
    /// The cycle (within a RUNN) at which the vector is added, permanently.
    pub cycle: Spanned<i64>,
    /// True for MOMENT, false for FORCE.
    pub moment: bool,
    /// The vector (N or N·m, global axes).
    pub vector: [Spanned<f64>; 3],
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec_hint(
        "force record",
        "AFRC takes 'block cycle FORCE|MOMENT fx fy fz' on one line",
    );
    let block = r.int("block")?;
    let cycle = r.int("cycle")?;
    let (k, _) = r.keyword("kind", &["FORCE", "MOMENT"])?;
    let vector = r.vec3(["fx", "fy", "fz"])?;
    r.end_line();
    Ok(Box::new(Afrc {
        block,
        cycle,
        moment: k == 1,
        vector,
    }))
}

impl Command for Afrc {
    /// At the given cycle of a RUNN the vector is added permanently to the block's constant
    /// force or moment. The original keeps one request and never clears it, so a new AFRC
    /// replaces the pending one and a later RUNN reaching the cycle adds it again (deck-format.md).
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let w = s.world("AFRC")?;
        let block = Session::index("AFRC", "block", self.block.value, w.blocks().len())?;
        let [x, y, z] = super::v3(&self.vector);
        let cycle = u64::try_from(self.cycle.value)
            .map_err(|_| RunError::cmd("AFRC", "the cycle must not be negative"))?;
        w.schedule_load(crate::engine::ScheduledLoad {
            block,
            cycle,
            moment: self.moment,
            vector: crate::geom::Vec3::new(x, y, z),
        });
        s.log(
            "AFRC",
            &format!(
                "{} ({x}, {y}, {z}) on block {block} from cycle {cycle} of each RUNN",
                if self.moment { "moment" } else { "force" }
            ),
        )
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if !cx.need_init() {
            return;
        }
        cx.block(&self.block, "block");
        if self.cycle.value < 0 {
            cx.error(
                self.cycle.span,
                "cycle",
                format!("must not be negative, found {}", self.cycle.value),
            );
        }
        if cx.st.afrc_pending {
            let at = cx.at;
            cx.warn(
                at,
                "order",
                "the original keeps only one AFRC request: this one replaces the earlier one",
            );
        }
    }
    fn track(&self, st: &mut DeckState) {
        st.afrc_pending = true;
    }
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("block cycle FORCE|MOMENT fx fy fz");
        let v = v3(&self.vector);
        w.line(format!(
            "{} {} {} {} {} {}",
            self.block.value,
            self.cycle.value,
            if self.moment { "MOMENT" } else { "FORCE" },
            fmt_real(v[0]),
            fmt_real(v[1]),
            fmt_real(v[2])
        ));
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "AFRC",
    layer: Layer::Base2005,
    about: "add a constant force or moment to a rigid individual block from a given cycle",
    parse,
    refused: None,
    unparsed: super::Unparsed::KeepsCounts,
    leftover_help: None,
};

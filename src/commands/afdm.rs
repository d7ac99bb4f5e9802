//! AFDM (later, liwei): at a cycle, replace blocks' constant forces. Layout: `n`, then n lines
//! `block cycle fx fy fz`.

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned};

/// One AFDM record.
#[derive(Clone, Debug, PartialEq)]
pub struct ForceAt {
    /// The block.
    pub block: Spanned<i64>,
    /// The cycle.
    pub cycle: Spanned<i64>,
    /// The new constant force (N).
    pub force: [Spanned<f64>; 3],
}

/// AFDM.
#[derive(Clone, Debug, PartialEq)]
pub struct Afdm {
    /// The records.
    pub records: Vec<ForceAt>,
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec("record count");
    let n = r.count("n", 1_000_000)?;
    r.end_line();
    let mut records = Vec::new();
    for k in 0..n.value {
        r.rec_hint(
            format!("record {} of {}", k + 1, n.value),
            "each record is 'block cycle fx fy fz' on one line",
        );
        let block = r.int("block")?;
        let cycle = r.int("cycle")?;
        let force = r.vec3(["fx", "fy", "fz"])?;
        r.end_line();
        records.push(ForceAt {
            block,
            cycle,
            force,
        });
    }
    Ok(Box::new(Afdm { records }))
}

impl Command for Afdm {
    /// At each record's cycle (within a RUNN) the block's constant force is replaced (deck-format.md
    /// AFDM).
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let n = s.world("AFDM")?.blocks().len();
        let mut add = Vec::new();
        for r in &self.records {
            let block = Session::index("AFDM", "block", r.block.value, n)?;
            let cycle = u64::try_from(r.cycle.value)
                .map_err(|_| RunError::cmd("AFDM", "the cycle must not be negative"))?;
            let [x, y, z] = super::v3(&r.force);
            add.push(crate::engine::ForceReplace {
                block,
                cycle,
                force: crate::geom::Vec3::new(x, y, z),
            });
        }
        s.world("AFDM")?.add_force_replacements(&add);
        s.log(
            "AFDM",
            &format!("{} force replacements scheduled", self.records.len()),
        )
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if !cx.need_init() {
            return;
        }
        for rec in &self.records {
            cx.block(&rec.block, "block");
            if rec.cycle.value < 0 {
                cx.error(
                    rec.cycle.span,
                    "cycle",
                    format!("must not be negative, found {}", rec.cycle.value),
                );
            }
        }
    }
    fn track(&self, _st: &mut DeckState) {}
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("n, then per record: block cycle fx fy fz");
        w.line(self.records.len().to_string());
        for rec in &self.records {
            w.line(format!(
                "{} {} {}",
                rec.block.value,
                rec.cycle.value,
                fmt3(&rec.force)
            ));
        }
    }
}

/// Three reals on one line.
pub fn fmt3(v: &[Spanned<f64>; 3]) -> String {
    v.iter()
        .map(|x| crate::deck::fmt_real(x.value))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "AFDM",
    layer: Layer::Later2017,
    about: "(later) replace blocks' constant forces at given cycles",
    parse,
    refused: None,
    unparsed: super::Unparsed::ForgetsCounts,
    leftover_help: None,
};

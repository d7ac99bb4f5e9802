//! AHFDM (later, liwei): from a cycle on, a harmonic force d·(F0 + A(1 − cos 2πf(c − cycle)DT)) on
//! blocks. Layout: `n`, then n lines `block cycle F0 A f dx dy dz`.

use super::afdm::fmt3;
use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned, fmt_real};

/// One AHFDM record.
#[derive(Clone, Debug, PartialEq)]
pub struct Harmonic {
    /// The block.
    pub block: Spanned<i64>,
    /// The starting cycle.
    pub cycle: Spanned<i64>,
    /// Static part F0 (N).
    pub f0: Spanned<f64>,
    /// Amplitude A (N).
    pub amplitude: Spanned<f64>,
    /// Frequency f (Hz).
    pub freq: Spanned<f64>,
    /// Direction d.
    pub dir: [Spanned<f64>; 3],
}

/// AHFDM.
#[derive(Clone, Debug, PartialEq)]
pub struct Ahfdm {
    /// The records.
    pub records: Vec<Harmonic>,
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec("record count");
    let n = r.count("n", 1_000_000)?;
    r.end_line();
    let mut records = Vec::new();
    for k in 0..n.value {
        r.rec_hint(
            format!("record {} of {}", k + 1, n.value),
            "each record is 'block cycle F0 A f dx dy dz' on one line",
        );
        let block = r.int("block")?;
        let cycle = r.int("cycle")?;
        let f0 = r.real("F0")?;
        let amplitude = r.real("A")?;
        let freq = r.real("f")?;
        let dir = r.vec3(["dx", "dy", "dz"])?;
        r.end_line();
        records.push(Harmonic {
            block,
            cycle,
            f0,
            amplitude,
            freq,
            dir,
        });
    }
    Ok(Box::new(Ahfdm { records }))
}

impl Command for Ahfdm {
    /// From each record's cycle on, the block's constant force is d·(F0 + A(1 − cos 2πf(c −
    /// cycle)DT)) (deck-format.md AHFDM).
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let n = s.world("AHFDM")?.blocks().len();
        let mut add = Vec::new();
        for r in &self.records {
            let block = Session::index("AHFDM", "block", r.block.value, n)?;
            let cycle = u64::try_from(r.cycle.value)
                .map_err(|_| RunError::cmd("AHFDM", "the cycle must not be negative"))?;
            let [x, y, z] = super::v3(&r.dir);
            add.push(crate::engine::HarmonicForce {
                block,
                cycle,
                f0: r.f0.value,
                amplitude: r.amplitude.value,
                freq: r.freq.value,
                dir: crate::geom::Vec3::new(x, y, z),
            });
        }
        s.world("AHFDM")?.add_harmonic_forces(&add);
        s.log(
            "AHFDM",
            &format!("{} harmonic forces scheduled", self.records.len()),
        )
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if !cx.need_init() {
            return;
        }
        for rec in &self.records {
            cx.block(&rec.block, "block");
            cx.non_negative(&rec.freq, "f");
            cx.nonzero_vec(&rec.dir, "direction");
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
        w.comment("n, then per record: block cycle F0 A f dx dy dz");
        w.line(self.records.len().to_string());
        for rec in &self.records {
            w.line(format!(
                "{} {} {} {} {} {}",
                rec.block.value,
                rec.cycle.value,
                fmt_real(rec.f0.value),
                fmt_real(rec.amplitude.value),
                fmt_real(rec.freq.value),
                fmt3(&rec.dir)
            ));
        }
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "AHFDM",
    layer: Layer::Later2017,
    about: "(later) harmonic forces on blocks from given cycles",
    parse,
    refused: None,
    unparsed: super::Unparsed::ForgetsCounts,
    leftover_help: None,
};

//! BRKG [b]: breakable stones (docs/mechanisms.md, BRKG). Layout: `n` (line), then n records
//! `mat sigma0 d0 m dmin`, one per line: stones of material `mat` (0-based) split when their
//! characteristic stress σ = F/d² exceeds their own strength, drawn once per stone from the
//! Weibull survival P(σ) = exp(−(σ/σ₀(d))^m) with σ₀(d) = σ₀·(d/d₀)^(−3/m) (`sigma0` in Pa at
//! size `d0` in m, modulus `m`); fragments smaller than `dmin` (m) leave as fines.

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned, fmt_real};
use crate::engine::mech::Breakage;

/// The record's value fields, in order.
const FIELDS: [&str; 4] = ["sigma0", "d0", "m", "dmin"];

/// One record: a material and its Weibull strength.
#[derive(Clone, Debug, PartialEq)]
pub struct BrkgRecord {
    /// Material (0-based).
    pub mat: Spanned<i64>,
    /// σ₀ (Pa), d₀ (m), m, dmin (m).
    pub values: Vec<Spanned<f64>>,
}

/// BRKG.
#[derive(Clone, Debug, PartialEq)]
pub struct Brkg {
    /// The records.
    pub records: Vec<BrkgRecord>,
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec("material count");
    let n = r.count("n", 10_000)?;
    r.end_line();
    let mut records = Vec::new();
    for k in 0..n.value {
        r.rec_hint(
            format!("material {} of {}", k + 1, n.value),
            "each record is 'mat sigma0 d0 m dmin' on one line",
        );
        let mat = r.int("mat")?;
        let mut values = Vec::new();
        for f in FIELDS {
            values.push(r.real(f)?);
        }
        r.end_line();
        records.push(BrkgRecord { mat, values });
    }
    Ok(Box::new(Brkg { records }))
}

impl Command for Brkg {
    /// Makes the materials' stones breakable (engine `set_breakage`), the strengths seeded by
    /// the session seed (`bloks3d run --seed`).
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let seed = s.state.settings.seed;
        let w = s.world("BRKG")?;
        let n = w.materials().len();
        let mut done = Vec::new();
        for r in &self.records {
            let mat = Session::index("BRKG", "material", r.mat.value, n)?;
            let b = Breakage {
                sigma0: r.values[0].value,
                d0: r.values[1].value,
                m: r.values[2].value,
                dmin: r.values[3].value,
            };
            w.set_breakage(mat, b, seed)?;
            done.push(format!(
                "{mat} (σ₀ = {} Pa at d₀ = {} m, m = {}, dmin = {} m)",
                b.sigma0, b.d0, b.m, b.dmin
            ));
        }
        s.log(
            "BRKG",
            &format!("breakable stones of materials {}", done.join(", ")),
        )
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if !cx.need_init() {
            return;
        }
        let mut seen: Vec<i64> = Vec::new();
        for r in &self.records {
            cx.material(&r.mat, "mat");
            if seen.contains(&r.mat.value) {
                cx.warn(
                    r.mat.span,
                    "mat",
                    format!(
                        "material {} is given twice: the later record replaces the earlier",
                        r.mat.value
                    ),
                );
            }
            seen.push(r.mat.value);
            cx.positive(&r.values[0], "sigma0");
            cx.positive(&r.values[1], "d0");
            let m = &r.values[2];
            if m.value <= 0.0 {
                cx.error_help(
                    m.span,
                    "m",
                    format!("must be positive, found {}", m.value),
                    "m is the Weibull modulus of the strengths (typically 2 to 10 for rock)",
                );
            }
            cx.non_negative(&r.values[3], "dmin");
        }
    }
    fn track(&self, _st: &mut DeckState) {}
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment(
            "sigma0: characteristic strength (Pa) at size d0 (m); m: Weibull modulus; dmin: fines below (m)",
        );
        w.comment("n: number of materials, then 'mat sigma0 d0 m dmin' per material");
        w.line(self.records.len().to_string());
        for r in &self.records {
            let mut line = r.mat.value.to_string();
            for v in &r.values {
                line.push(' ');
                line.push_str(&fmt_real(v.value));
            }
            w.line(line);
        }
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "BRKG",
    layer: Layer::Base2005,
    about: "[b] breakable stones: Weibull strength per material, split along the loading plane",
    parse,
    refused: None,
    unparsed: super::Unparsed::KeepsCounts,
    leftover_help: None,
};

//! The record layout the model-extension commands share (HRTZ, WEAR, PLST; docs/mechanisms.md):
//! a count line `n`, then n records `mat1 mat2 value...`, one per line. Parsing, the checks
//! every one of them makes (material indices, finite values) and the canonical text.

use super::Validate;
use crate::deck::{DeckWriter, PResult, Reader, Spanned, fmt_real};

/// One record: a material pair and the command's values.
#[derive(Clone, Debug, PartialEq)]
pub struct PairRecord {
    /// First material (0-based).
    pub mat1: Spanned<i64>,
    /// Second material (0-based).
    pub mat2: Spanned<i64>,
    /// The values, in the order of the command's field names.
    pub values: Vec<Spanned<f64>>,
}

impl PairRecord {
    /// Value `k`.
    pub fn v(&self, k: usize) -> f64 {
        self.values[k].value
    }
}

/// Reads `n` (line), then n records `mat1 mat2 <fields>`, one per line.
pub fn parse_records(r: &mut Reader<'_>, fields: &[&str]) -> PResult<Vec<PairRecord>> {
    r.rec("pair count");
    let n = r.count("n", 10_000)?;
    r.end_line();
    let mut out = Vec::new();
    for k in 0..n.value {
        r.rec_hint(
            format!("pair {} of {}", k + 1, n.value),
            format!(
                "each record is 'mat1 mat2 {}' on one line",
                fields.join(" ")
            ),
        );
        let mat1 = r.int("mat1")?;
        let mat2 = r.int("mat2")?;
        let mut values = Vec::new();
        for f in fields {
            values.push(r.real(f)?);
        }
        r.end_line();
        out.push(PairRecord { mat1, mat2, values });
    }
    Ok(out)
}

/// The checks of every record: INIT first, material indices in range, and a warning for a
/// pair given twice (the later record replaces the earlier, in either order of the pair).
pub fn validate_records(cx: &mut Validate<'_>, recs: &[PairRecord]) -> bool {
    if !cx.need_init() {
        return false;
    }
    let mut seen: Vec<(i64, i64)> = Vec::new();
    for r in recs {
        cx.material(&r.mat1, "mat1");
        cx.material(&r.mat2, "mat2");
        let key = (
            r.mat1.value.max(r.mat2.value),
            r.mat1.value.min(r.mat2.value),
        );
        if seen.contains(&key) {
            let span = r.mat1.span.join(r.mat2.span);
            cx.warn(
                span,
                "mat1 mat2",
                format!(
                    "material pair ({}, {}) is given twice: the later record replaces the earlier",
                    key.0, key.1
                ),
            );
        }
        seen.push(key);
    }
    true
}

/// Writes `n` and the records under a comment naming the fields.
pub fn fmt_records(w: &mut DeckWriter, fields: &[&str], recs: &[PairRecord]) {
    w.comment(format!(
        "n: number of material pairs, then 'mat1 mat2 {}' per pair",
        fields.join(" ")
    ));
    w.line(recs.len().to_string());
    for r in recs {
        let mut line = format!("{} {}", r.mat1.value, r.mat2.value);
        for v in &r.values {
            line.push(' ');
            line.push_str(&fmt_real(v.value));
        }
        w.line(line);
    }
}

/// The material indices of a record, checked against the world's NMAT.
pub fn indices(
    cmd: &'static str,
    r: &PairRecord,
    nmat: usize,
) -> Result<(usize, usize), super::RunError> {
    Ok((
        super::Session::index(cmd, "material", r.mat1.value, nmat)?,
        super::Session::index(cmd, "material", r.mat2.value, nmat)?,
    ))
}

/// Tracks the pairs given a normal law (HRTZ, PLST) in the deck, and reports a pair given both.
pub fn check_normal_law(cx: &mut Validate<'_>, recs: &[PairRecord], other: &'static str) {
    for r in recs {
        let key = (
            r.mat1.value.max(r.mat2.value),
            r.mat1.value.min(r.mat2.value),
        );
        if cx
            .st
            .normal_laws
            .iter()
            .any(|&(i, j, c)| (i, j) == key && c == other)
        {
            let span = r.mat1.span.join(r.mat2.span);
            let cmd = cx.cmd;
            cx.error_help(
                span,
                "mat1 mat2",
                format!(
                    "material pair ({}, {}) already follows {other}: a pair takes one normal law",
                    key.0, key.1
                ),
                format!("give the pair either {other} or {cmd}, not both"),
            );
        }
    }
}

/// Records the pairs of `recs` as following `cmd`'s normal law.
pub fn track_normal_law(st: &mut super::DeckState, recs: &[PairRecord], cmd: &'static str) {
    for r in recs {
        let key = (
            r.mat1.value.max(r.mat2.value),
            r.mat1.value.min(r.mat2.value),
        );
        st.normal_laws.push((key.0, key.1, cmd));
    }
}

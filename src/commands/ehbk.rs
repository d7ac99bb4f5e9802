//! EHBK: delete individual blocks with any corner at or above a height. The 2005 base reads only
//! `height` (line); the later (liwei) form reads `dir` (line: 0 = x, 1 = y, 2 = z), then
//! `height` (line). The dialect decides; in auto mode the text decides where it can.

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Dialect, Layer, ParseCx, Validate};
use crate::deck::number::{self, IntPrefix};
use crate::deck::{DeckWriter, Diag, PResult, Reader, Spanned, fmt_real};

/// EHBK.
#[derive(Clone, Debug, PartialEq)]
pub struct Ehbk {
    /// Direction (later form only): 0 = x, 1 = y, 2 = z. `None`: the 2005 form (z).
    pub dir: Option<Spanned<i64>>,
    /// The threshold (m).
    pub height: Spanned<f64>,
}

/// Which form the text after EHBK can be read as: `(2005 fits, later fits)`.
fn fits(r: &Reader<'_>) -> (bool, bool) {
    let l = r.lookahead(3);
    let first = |i: usize| l.get(i).and_then(|x| x.tokens.first()).map(|t| t.1);
    let is_num = |t: Option<&str>| t.is_some_and(number::starts_number);
    let is_cmd = |t: Option<&str>| t.is_some_and(|t| r.is_command_name(t));
    let job_count = |i: usize| {
        l.get(i).is_some_and(|x| {
            x.tokens.len() == 1 && matches!(number::int(x.tokens[0].1), IntPrefix::Ok(v, n) if v > 0 && n == x.tokens[0].1.len())
        })
    };
    let dir_ok =
        first(0).is_some_and(|t| matches!(number::int(t), IntPrefix::Ok(0..=2, n) if n == t.len()));
    let later = dir_ok && is_num(first(1));
    let base = is_num(first(0))
        && (first(1).is_none() || is_cmd(first(1)) || (job_count(1) && is_cmd(first(2))));
    (base, later)
}

fn parse(r: &mut Reader<'_>, cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    let later = match cx.dialect {
        Dialect::V2005 => false,
        Dialect::V2017 => true,
        Dialect::Auto => {
            let at = r.peek().map_or(r.here(), |t| t.0);
            match fits(r) {
                (true, false) => false,
                (false, true) => {
                    r.warnings.push(Diag::warning(at, "EHBK: read in the later (2017) form, a direction line then the height: the 2005 form does not fit this text").with_command("EHBK").with_help("pass --dialect 2017 to say so and silence this warning"));
                    true
                }
                (true, true) => {
                    let later = cx.later_evidence;
                    r.warnings.push(
                        Diag::warning(at, format!("EHBK: the text fits both the 2005 form (height only) and the later form (direction, then height); read as {}", if later { "the later form, since this deck uses later commands" } else { "the 2005 form" }))
                            .with_command("EHBK")
                            .with_help("pass --dialect 2005 or --dialect 2017, or add a comment line '// bloks3d-dialect: 2017'"),
                    );
                    later
                }
                (false, false) => cx.later_evidence,
            }
        }
    };
    let dir = if later {
        r.rec_hint("direction", "the later (2017) EHBK form: a direction line (0 = x, 1 = y, 2 = z), then the height line");
        let d = r.int("dir")?;
        r.end_line();
        Some(d)
    } else {
        None
    };
    r.rec_hint(
        "height",
        if later {
            "the later (2017) EHBK form: a direction line, then the height line"
        } else {
            "the 2005 EHBK form: the height on the line after EHBK"
        },
    );
    let height = r.real("height")?;
    r.end_line();
    Ok(Box::new(Ehbk { dir, height }))
}

impl Command for Ehbk {
    fn form_dialect(&self) -> Option<super::Dialect> {
        Some(if self.dir.is_some() {
            super::Dialect::V2017
        } else {
            super::Dialect::V2005
        })
    }
    /// Deletes individual blocks with any corner coordinate ≥ height along dir (z in the 2005
    /// form; deck-format.md EHBK).
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let d = self
            .dir
            .as_ref()
            .map_or(2, |d| d.value.clamp(0, 2) as usize);
        let h = self.height.value;
        let w = s.world("EHBK")?;
        let doomed: Vec<usize> = w
            .blocks()
            .iter()
            .enumerate()
            .filter(|(_, b)| b.alive && b.master.is_none())
            .filter(|(_, b)| {
                let r = b.orientation.to_rotation_matrix();
                b.shape.corners.iter().any(|c| (b.position + r * c)[d] >= h)
            })
            .map(|(i, _)| i)
            .collect();
        for &i in &doomed {
            w.delete_block(i);
        }
        let axis = ["x", "y", "z"][d];
        s.log(
            "EHBK",
            &format!(
                "deleted {} blocks with a corner at {axis} >= {h}",
                doomed.len()
            ),
        )
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if !cx.need_init() {
            return;
        }
        if let Some(d) = &self.dir
            && !(0..=2).contains(&d.value)
        {
            cx.error(
                d.span,
                "dir",
                format!("must be 0 (x), 1 (y) or 2 (z), found {}", d.value),
            );
        }
    }
    fn track(&self, _st: &mut DeckState) {}
    fn fmt_records(&self, w: &mut DeckWriter) {
        if let Some(d) = &self.dir {
            w.comment("dir: 0 = x, 1 = y, 2 = z (later form)");
            w.line(d.value.to_string());
        }
        w.comment("height: delete individual blocks with a corner at or above it (m)");
        // Always with a decimal point or exponent, so that the height can never be read as a
        // direction line: the canonical text fits exactly one form.
        let h = fmt_real(self.height.value);
        w.line(if h.contains(['.', 'e', 'E']) {
            h
        } else {
            format!("{h}.0")
        });
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "EHBK",
    layer: Layer::Base2005,
    about: "delete individual blocks with any corner above a height (later form: along a direction)",
    parse,
    refused: None,
    unparsed: super::Unparsed::ForgetsCounts,
    leftover_help: Some("in the 2005 dialect EHBK reads only a height; the later (2017) form reads a direction line first: see --dialect"),
};

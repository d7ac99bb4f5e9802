//! AMAT: add materials. Layout: `k` (line); k × `E nu gamma` (one group); then for
//! i = NMAT..NMAT+k−1, for j = 0..i: `kn ks tanphi` (one group). Reading the contact records
//! needs NMAT; when the deck does not tell it (RRST of a file from elsewhere), it is worked out
//! from the number of records before the next command.

use super::init::{
    ContactProp, Material, contact_specs, fmt_tables, material_specs, read_contacts,
    read_materials, validate_contacts, validate_materials,
};
use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned};

/// AMAT.
#[derive(Clone, Debug, PartialEq)]
pub struct Amat {
    /// NMAT before this command (known or worked out from the record count).
    pub first: Spanned<usize>,
    /// The new materials, numbered from `first`.
    pub materials: Vec<Material>,
    /// Their contact records, lower triangle by rows from row `first`.
    pub contacts: Vec<ContactProp>,
}

fn parse(r: &mut Reader<'_>, cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec("material count");
    let k = r.count("k", 10_000)?;
    r.end_line();
    let materials = read_materials(r, cx.state.nmat.unwrap_or(0), k.value)?;
    let first = match cx.state.nmat {
        Some(n) => n,
        None => {
            // Count the numbers up to the next command: 3·(k·NMAT + k(k+1)/2).
            let mut nums = 0usize;
            for l in r.lookahead(usize::MAX) {
                if l.tokens.first().is_some_and(|t| r.is_command_name(t.1)) {
                    break;
                }
                nums += l
                    .tokens
                    .iter()
                    .take_while(|t| crate::deck::number::starts_number(t.1))
                    .count();
            }
            let kk = k.value.max(1);
            let tri = kk * (kk + 1) / 2;
            let pairs = nums / 3;
            if !nums.is_multiple_of(3) || pairs < tri || !(pairs - tri).is_multiple_of(kk) {
                return Err(r.error(k.span, format!("NMAT is not known here (RRST of a restart this listing does not write), and the {nums} numbers before the next command do not make whole contact records for {} new materials", k.value)));
            }
            let n = (pairs - tri) / kk;
            r.warn(
                k.span,
                format!("NMAT is not known from the deck; the contact records say it is {n}"),
            );
            n
        }
    };
    let contacts = read_contacts(r, first, k.value)?;
    Ok(Box::new(Amat {
        first: Spanned::new(first, k.span),
        materials,
        contacts,
    }))
}

impl Command for Amat {
    /// Adds materials and their pair rows (lower triangle by rows, deck-format.md AMAT); DT and
    /// damping are not recomputed.
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let w = s.world("AMAT")?;
        let first = w.materials().len();
        w.add_materials(
            &material_specs(&self.materials),
            &contact_specs(&self.contacts),
        )?;
        let n = w.materials().len();
        s.log(
            "AMAT",
            &format!("materials {first}..{} added ({n} in all)", n - 1),
        )
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if !cx.need_init() {
            return;
        }
        validate_materials(cx, &self.materials);
        validate_contacts(cx, &self.contacts);
    }
    fn track(&self, st: &mut DeckState) {
        st.nmat = Some(self.first.value + self.materials.len());
        st.materials_added += self.materials.len();
    }
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment(format!(
            "k: number of new materials (numbered from {})",
            self.first.value
        ));
        w.line(self.materials.len().to_string());
        fmt_tables(w, self.first.value, &self.materials, &self.contacts);
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "AMAT",
    layer: Layer::Base2005,
    about: "add materials and their contact records",
    parse,
    refused: None,
    unparsed: super::Unparsed::ForgetsCounts,
    leftover_help: None,
};

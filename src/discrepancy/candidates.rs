//! The candidate causes of a discrepancy: a re-fit of the deck's own parameters (surface
//! friction, contact stiffness) and each model extension (docs/mechanisms.md) with its
//! parameter(s). A candidate turns a deck into the deck with its parameter set to a value, as
//! an edit of the deck's text at the spans the deck parser reports, so the comments, the
//! directives and every other value stay as the user wrote them.

use super::fit::Axis;
use crate::commands::registry::{self, ParseOptions};
use crate::commands::{
    amat::Amat, brkg::Brkg, chng::Chng, hrtz::Hrtz, init::Init, plst::Plst, wear::Wear,
};
use crate::deck::{Severity, SourceFile, Span, fmt_real};
use anyhow::{anyhow, bail};

/// A candidate cause.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Candidate {
    /// The contact table's friction coefficients (INIT, AMAT, CHNG CONTACTPROP).
    Friction,
    /// The contact table's normal and shear stiffnesses.
    Stiffness,
    /// Breakable stones (`BRKG`).
    Breakage,
    /// Hertz–Mindlin contacts (`HRTZ`).
    Hertz,
    /// Asperity wear of friction (`WEAR`).
    Wear,
    /// Elasto-plastic normal contacts (`PLST`).
    Plastic,
}

/// Every candidate, in report order.
pub const ALL: [Candidate; 6] = [
    Candidate::Friction,
    Candidate::Stiffness,
    Candidate::Breakage,
    Candidate::Hertz,
    Candidate::Wear,
    Candidate::Plastic,
];

/// One fitted parameter of a candidate.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// Its name in the verdict (`tan_phi`, `kn`, `radius`, ...).
    pub name: &'static str,
    /// Search bounds and scale.
    pub axis: Axis,
    /// What it is, with its unit.
    pub what: &'static str,
}

/// What a candidate needs to know of the deck: from the first INIT.
#[derive(Clone, Debug, PartialEq)]
pub struct DeckFacts {
    /// Number of materials.
    pub nmat: usize,
    /// The largest friction coefficient anywhere in the deck's contact tables (INIT, AMAT, CHNG
    /// CONTACTPROP: the stone–stone one, as a rule).
    pub tan_phi_ref: f64,
    /// The largest normal stiffness anywhere in the deck's contact tables.
    pub kn_ref: f64,
    /// BSIZAV, the average block size (m).
    pub bsizav: f64,
    /// BSIZMN, the smallest block size (m).
    pub bsizmn: f64,
}

impl Candidate {
    /// The name used in study files and verdicts.
    pub fn name(self) -> &'static str {
        match self {
            Candidate::Friction => "friction",
            Candidate::Stiffness => "stiffness",
            Candidate::Breakage => "breakage",
            Candidate::Hertz => "hertz",
            Candidate::Wear => "wear",
            Candidate::Plastic => "plastic",
        }
    }

    /// The candidate of a name.
    pub fn from_name(s: &str) -> Option<Candidate> {
        ALL.iter().copied().find(|c| c.name() == s)
    }

    /// The deck command that switches the mechanism on (None: a deck parameter re-fit).
    pub fn command(self) -> Option<&'static str> {
        match self {
            Candidate::Friction | Candidate::Stiffness => None,
            Candidate::Breakage => Some("BRKG"),
            Candidate::Hertz => Some("HRTZ"),
            Candidate::Wear => Some("WEAR"),
            Candidate::Plastic => Some("PLST"),
        }
    }

    /// Whether this build's engine has the mechanism (its command is in the registry).
    pub fn available(self) -> bool {
        self.command().is_none_or(|c| registry::lookup(c).is_some())
    }

    /// The fitted parameters and their default search bounds for a deck.
    pub fn params(self, f: &DeckFacts) -> Vec<Param> {
        let log = |lo: f64, hi: f64| Axis { lo, hi, log: true };
        match self {
            Candidate::Friction => vec![Param {
                name: "tan_phi",
                axis: log(f.tan_phi_ref / 3.0, f.tan_phi_ref * 3.0),
                what: "friction coefficient of the deck's stone–stone pair (the others scaled alike), –",
            }],
            Candidate::Stiffness => vec![Param {
                name: "kn",
                axis: log(f.kn_ref / 10.0, f.kn_ref * 10.0),
                what: "normal stiffness of the deck's stiffest pair (every kn and ks scaled alike), N/m",
            }],
            Candidate::Breakage => vec![Param {
                name: "sigma0",
                axis: log(1e5, 1e9),
                what: "characteristic tensile strength at size BSIZAV (Weibull modulus 5), Pa",
            }],
            Candidate::Hertz => vec![Param {
                name: "radius",
                axis: log(f.bsizav / 50.0, f.bsizav * 2.0),
                what: "contact radius R* of every material pair, m",
            }],
            Candidate::Wear => vec![
                Param {
                    name: "w0",
                    axis: log(1e-3, 1e3),
                    what: "frictional work over which friction decays by 1/e, J",
                },
                Param {
                    name: "tanphi_r",
                    axis: Axis {
                        lo: 0.1 * f.tan_phi_ref,
                        hi: f.tan_phi_ref,
                        log: false,
                    },
                    what: "residual friction coefficient of worn surfaces, –",
                },
            ],
            Candidate::Plastic => vec![Param {
                name: "k_ratio",
                axis: log(1.05, 20.0),
                what: "unloading over loading stiffness of every material pair, –",
            }],
        }
    }

    /// The deck `text` with this candidate's parameters at `values` (in [`Candidate::params`]
    /// order).
    pub fn edit(
        self,
        name: &str,
        text: &str,
        facts: &DeckFacts,
        values: &[f64],
    ) -> anyhow::Result<String> {
        Ok(apply(text, self.edits(name, text, facts, values)?))
    }

    /// The text edits of [`Candidate::edit`]: (span of `text`, replacement); an empty span
    /// inserts.
    pub fn edits(
        self,
        name: &str,
        text: &str,
        facts: &DeckFacts,
        values: &[f64],
    ) -> anyhow::Result<Vec<(Span, String)>> {
        let parsed = Parsed::new(name, text)?;
        let mut edits: Vec<(Span, String)> = Vec::new();
        match self {
            Candidate::Friction => {
                for (_, _, t) in &parsed.tables {
                    edits.push((t.1, fmt_real(scaled(t.0, values[0], facts.tan_phi_ref))));
                }
            }
            Candidate::Stiffness => {
                for (kn, ks, _) in &parsed.tables {
                    edits.push((kn.1, fmt_real(scaled(kn.0, values[0], facts.kn_ref))));
                    edits.push((ks.1, fmt_real(scaled(ks.0, values[0], facts.kn_ref))));
                }
            }
            _ if parsed
                .mechanisms
                .iter()
                .any(|m| Some(m.0) == self.command()) =>
            {
                // The deck has the mechanism already: its own records are re-fitted, each of
                // the fitted fields scaled as the first record's goes to the value (as friction
                // scales the contact tables); a second command would be read after the first.
                // Record fields (after the material numbers): HRTZ radius; WEAR tanphi_r w0;
                // PLST k_ratio; BRKG sigma0 d0 m dmin.
                let fields: Vec<(usize, f64)> = match self {
                    Candidate::Wear => vec![(1, values[0]), (0, values[1])],
                    _ => vec![(0, values[0])],
                };
                let records: Vec<&Vec<Val>> = parsed
                    .mechanisms
                    .iter()
                    .filter(|m| Some(m.0) == self.command())
                    .flat_map(|m| m.1.iter())
                    .collect();
                for (field, value) in fields {
                    let reference = records.first().and_then(|r| r.get(field)).map(|v| v.0);
                    for r in &records {
                        if let Some(&(old, span)) = r.get(field) {
                            let new = match reference {
                                Some(rf) if rf != 0.0 => scaled(old, value, rf),
                                _ => value,
                            };
                            edits.push((span, fmt_real(new)));
                        }
                    }
                }
            }
            _ => {
                let cmd = self.command().unwrap_or_default();
                let n = facts.nmat;
                let mut rec = Vec::new();
                match self {
                    Candidate::Breakage => {
                        for m in 0..n {
                            rec.push(format!(
                                "{m} {} {} 5 {}",
                                fmt_real(values[0]),
                                fmt_real(facts.bsizav),
                                fmt_real(fines_size(facts.bsizmn))
                            ));
                        }
                    }
                    _ => {
                        for i in 0..n {
                            for j in i..n {
                                rec.push(match self {
                                    Candidate::Hertz => format!("{i} {j} {}", fmt_real(values[0])),
                                    Candidate::Wear => format!(
                                        "{i} {j} {} {}",
                                        fmt_real(values[1]),
                                        fmt_real(values[0])
                                    ),
                                    _ => format!("{i} {j} {}", fmt_real(values[0])),
                                });
                            }
                        }
                    }
                }
                let block = format!(
                    "// bloks3d discrepancy: candidate {}\n{cmd}\n{}\n{}\n",
                    self.name(),
                    rec.len(),
                    rec.join("\n")
                );
                edits.push((Span::new(parsed.after_init, parsed.after_init), block));
                let (count, span) = parsed.job_count;
                edits.push((span, (count + 1).to_string()));
            }
        }
        Ok(edits)
    }
}

/// The breakage candidate's dmin: the equivalent diameter (6V/π)^(1/3) of a cube of side
/// BSIZMN, whose mass ρ·BSIZMN³ is the one the deck's time step is built for (engine.md §4.1).
/// Fragments lighter than that would need a shorter step (a split cube's halves under the
/// deck's DT grow unstable), so they leave the mechanics as fines.
pub fn fines_size(bsizmn: f64) -> f64 {
    (6.0 / std::f64::consts::PI).cbrt() * bsizmn
}

/// `old` scaled as the reference value goes from `reference` to `value` (the reference itself
/// becomes `value` exactly).
fn scaled(old: f64, value: f64, reference: f64) -> f64 {
    if old == reference {
        value
    } else {
        old * value / reference
    }
}

/// A (value, span) of the deck.
type Val = (f64, Span);

/// What the edits need of a parsed deck.
struct Parsed {
    /// Every contact-table entry (kn, ks, tanφ) of INIT, AMAT and CHNG CONTACTPROP.
    tables: Vec<(Val, Val, Val)>,
    /// The records of mechanism commands the deck already has: (command keyword, each
    /// record's values after its material numbers).
    mechanisms: Vec<(&'static str, Vec<Vec<Val>>)>,
    /// Where a command inserted after the first INIT goes (the start of the next command's
    /// line, or the end of the text).
    after_init: usize,
    /// The job count of the stage with the first INIT.
    job_count: (i64, Span),
    facts: DeckFacts,
}

impl Parsed {
    fn new(name: &str, text: &str) -> anyhow::Result<Parsed> {
        let src = SourceFile::new(name, text.to_string());
        let (listing, diags) = registry::parse(&src, &ParseOptions::default());
        if let Some(d) = diags.iter().find(|d| d.severity == Severity::Error) {
            bail!("{name}: the deck does not parse: {}", d.message);
        }
        let mut tables = Vec::new();
        let mut mechanisms: Vec<(&'static str, Vec<Vec<Val>>)> = Vec::new();
        let vals = |v: &[crate::deck::Spanned<f64>]| -> Vec<Val> {
            v.iter().map(|x| (x.value, x.span)).collect()
        };
        let mut first: Option<(usize, usize)> = None;
        let mut facts = None;
        for (si, st) in listing.stages.iter().enumerate() {
            for (ci, node) in st.commands.iter().enumerate() {
                if let Some(h) = node.get::<Hrtz>() {
                    let r = h.records.iter().map(|r| vals(&r.values)).collect();
                    mechanisms.push(("HRTZ", r));
                } else if let Some(w) = node.get::<Wear>() {
                    let r = w.records.iter().map(|r| vals(&r.values)).collect();
                    mechanisms.push(("WEAR", r));
                } else if let Some(p) = node.get::<Plst>() {
                    let r = p.records.iter().map(|r| vals(&r.values)).collect();
                    mechanisms.push(("PLST", r));
                } else if let Some(b) = node.get::<Brkg>() {
                    let r = b.records.iter().map(|r| vals(&r.values)).collect();
                    mechanisms.push(("BRKG", r));
                }
                if let Some(init) = node.get::<Init>() {
                    for c in &init.contacts {
                        tables.push((
                            (c.kn.value, c.kn.span),
                            (c.ks.value, c.ks.span),
                            (c.tan_phi.value, c.tan_phi.span),
                        ));
                    }
                    if first.is_none() {
                        first = Some((si, ci));
                        facts = Some(DeckFacts {
                            nmat: init.materials.len(),
                            tan_phi_ref: 0.0,
                            kn_ref: 0.0,
                            bsizav: init.bsizav.value,
                            bsizmn: init.bsizmn.value,
                        });
                    }
                } else if let Some(a) = node.get::<Amat>() {
                    for c in &a.contacts {
                        tables.push((
                            (c.kn.value, c.kn.span),
                            (c.ks.value, c.ks.span),
                            (c.tan_phi.value, c.tan_phi.span),
                        ));
                    }
                } else if let Some(Chng::ContactProp {
                    kn, ks, tan_phi, ..
                }) = node.get::<Chng>()
                {
                    tables.push((
                        (kn.value, kn.span),
                        (ks.value, ks.span),
                        (tan_phi.value, tan_phi.span),
                    ));
                }
            }
        }
        let (si, ci) = first.ok_or_else(|| anyhow!("{name}: the deck has no INIT"))?;
        let st = &listing.stages[si];
        let after_init = match st.commands.get(ci + 1) {
            Some(next) => {
                let at = next.keyword.span.start;
                text[..at].rfind('\n').map_or(0, |p| p + 1)
            }
            None => listing
                .stages
                .get(si + 1)
                .and_then(|s| s.job_count.as_ref())
                .map(|j| text[..j.span.start].rfind('\n').map_or(0, |p| p + 1))
                .unwrap_or(text.len()),
        };
        let job = st
            .job_count
            .as_ref()
            .ok_or_else(|| anyhow!("{name}: the stage with INIT has no job count"))?;
        let mut facts = facts.ok_or_else(|| anyhow!("{name}: the deck has no INIT"))?;
        // The references are the largest values anywhere in the deck: a shear-box deck compacts
        // frictionless and switches friction on later with CHNG CONTACTPROP.
        facts.tan_phi_ref = tables.iter().map(|t| t.2.0).fold(0.0, f64::max);
        facts.kn_ref = tables.iter().map(|t| t.0.0).fold(0.0, f64::max);
        if facts.tan_phi_ref <= 0.0 || facts.kn_ref <= 0.0 {
            bail!(
                "{name}: the deck's contact tables (INIT, AMAT, CHNG CONTACTPROP) have no positive kn and tan phi to scale"
            );
        }
        Ok(Parsed {
            tables,
            mechanisms,
            after_init,
            job_count: (job.value, job.span),
            facts,
        })
    }
}

/// The facts of a deck's first INIT.
pub fn deck_facts(name: &str, text: &str) -> anyhow::Result<DeckFacts> {
    Ok(Parsed::new(name, text)?.facts)
}

/// `text` with each span replaced (spans do not overlap; an empty span inserts).
pub fn apply(text: &str, mut edits: Vec<(Span, String)>) -> String {
    edits.sort_by_key(|e| (e.0.start, e.0.end));
    let mut out = String::with_capacity(text.len() + 256);
    let mut at = 0;
    for (span, new) in edits {
        out.push_str(&text[at..span.start]);
        out.push_str(&new);
        at = span.end;
    }
    out.push_str(&text[at..]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const DECK: &str = "// two materials\n3\nINIT\n2\n1e8 0.25 26000\n1e8 0.25 26000\n// pairs\n2e7 1e7 0.6\n2e7 1e7 0.3\n4e7 2e7 0.6\n0 0 -9.81\n0.03 0.045 0.03 0.0375\n0\n0.2 0 0.15 1\n20 20 20 0.05\nZVEL\nRUNN\n10 10 10 10\n";

    #[test]
    fn friction_scales_every_tan_phi_and_nothing_else() {
        let f = deck_facts("d", DECK).unwrap();
        assert_eq!((f.nmat, f.tan_phi_ref, f.kn_ref), (2, 0.6, 4e7));
        let t = Candidate::Friction.edit("d", DECK, &f, &[1.2]).unwrap();
        assert!(t.contains("2e7 1e7 1.2\n2e7 1e7 0.6\n4e7 2e7 1.2\n"), "{t}");
        assert!(t.starts_with("// two materials\n3\n"));
        let t = Candidate::Stiffness.edit("d", DECK, &f, &[8e7]).unwrap();
        assert!(
            t.contains("40000000 20000000 0.6\n40000000 20000000 0.3\n80000000 40000000 0.6"),
            "{t}"
        );
    }

    #[test]
    fn extensions_are_inserted_after_init_with_the_job_count_raised() {
        let f = deck_facts("d", DECK).unwrap();
        for c in [
            Candidate::Hertz,
            Candidate::Wear,
            Candidate::Plastic,
            Candidate::Breakage,
        ] {
            let vals: Vec<f64> = c.params(&f).iter().map(|p| p.axis.at(0.5)).collect();
            let t = c.edit("d", DECK, &f, &vals).unwrap();
            let cmd = c.command().unwrap();
            assert!(t.starts_with("// two materials\n4\nINIT\n"), "{t}");
            let at = t.find(&format!("\n{cmd}\n")).unwrap();
            assert!(at > t.find("20 20 20 0.05").unwrap() && at < t.find("ZVEL").unwrap());
            let n = if c == Candidate::Breakage { 2 } else { 3 };
            assert!(t.contains(&format!("{cmd}\n{n}\n")), "{t}");
        }
    }

    #[test]
    fn a_mechanism_the_deck_has_is_refitted_in_its_own_records() {
        let deck = DECK.replacen("\n3\nINIT\n", "\n5\nINIT\n", 1).replacen(
            "ZVEL\n",
            "HRTZ\n2\n0 0 0.02\n0 1 0.04\nBRKG\n1\n1 2e6 0.05 5 0.04\nZVEL\n",
            1,
        );
        let f = deck_facts("d", &deck).unwrap();
        let t = Candidate::Hertz.edit("d", &deck, &f, &[0.01]).unwrap();
        assert!(t.starts_with("// two materials\n5\nINIT\n"), "{t}");
        assert_eq!(t.matches("HRTZ").count(), 1, "{t}");
        assert!(t.contains("HRTZ\n2\n0 0 0.01\n0 1 0.02\n"), "{t}");
        let t = Candidate::Breakage.edit("d", &deck, &f, &[3e6]).unwrap();
        assert!(t.contains("BRKG\n1\n1 3000000 0.05 5 0.04\n"), "{t}");
        // WEAR is not in the deck: inserted as usual.
        let t = Candidate::Wear.edit("d", &deck, &f, &[2.0, 0.3]).unwrap();
        assert!(t.starts_with("// two materials\n6\nINIT\n") && t.contains("WEAR\n3\n"));
    }
}

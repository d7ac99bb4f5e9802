//! CHNG: change one control parameter. Layout: one line `KEYWORD values` (C source deck-format.md
//! CHNG). The keyword goes on the line **after** CHNG: the original discards the rest of the
//! command's own line. An unknown keyword is ignored by the original; bloks3d ignores it too, with
//! a warning.

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Dialect, Layer, ParseCx, Validate, v3};
use crate::deck::{DeckWriter, PResult, Reader, Spanned, fmt_real};

/// The CHNG keywords.
pub const KEYWORDS: [&str; 8] = [
    "TIMESTEP",
    "CONTACTPROP",
    "TOLERANCE",
    "CTDGRT",
    "GLDGRT",
    "GRAVITY",
    "EDISSIPATION",
    "MATERIALTYPE",
];

/// What CHNG changes.
#[derive(Clone, Debug, PartialEq)]
pub enum Chng {
    /// `TIMESTEP f`: (liwei) DT = f·2·√(ρmin·BSIZMN³/kn00), FRAC = f, TOLCTC = 0.4·f·ESIZMN.
    Timestep(Spanned<f64>),
    /// `CONTACTPROP i j kn ks tanphi`: one contact-table entry.
    ContactProp {
        /// Material i.
        i: Spanned<i64>,
        /// Material j.
        j: Spanned<i64>,
        /// Normal stiffness (N/m).
        kn: Spanned<f64>,
        /// Shear stiffness (N/m).
        ks: Spanned<f64>,
        /// tan φ.
        tan_phi: Spanned<f64>,
    },
    /// `TOLERANCE f`: TOLCTC and TOLRX are multiplied by f.
    Tolerance(Spanned<f64>),
    /// `CTDGRT v`: new contact-damping ratio.
    Ctdgrt(Spanned<f64>),
    /// `GLDGRT v`: new global damping ratio.
    Gldgrt(Spanned<f64>),
    /// `GRAVITY gx gy gz`: resets every block's gravity force to m·g.
    Gravity([Spanned<f64>; 3]),
    /// `EDISSIPATION p`: POWER2 = p.
    Edissipation(Spanned<f64>),
    /// `MATERIALTYPE BLOCK|BOUNDARY n1 n2 m`: material m for objects n1..n2.
    MaterialType {
        /// True for BOUNDARY, false for BLOCK.
        boundary: bool,
        /// First index.
        n1: Spanned<i64>,
        /// Last index.
        n2: Spanned<i64>,
        /// Material.
        m: Spanned<i64>,
    },
    /// Any other keyword: ignored, as the original ignores it.
    Ignored(Spanned<String>),
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec_hint(
        "keyword line",
        "CHNG takes 'KEYWORD values' on the line after CHNG",
    );
    let Some((span, tok)) = r.peek() else {
        return Err(r.expected("a keyword", "keyword", r.here(), None));
    };
    let c = match KEYWORDS.iter().position(|k| *k == tok) {
        Some(i) => {
            r.word("keyword")?;
            match i {
                0 => Chng::Timestep(r.real("f")?),
                1 => Chng::ContactProp {
                    i: r.int("i")?,
                    j: r.int("j")?,
                    kn: r.real("kn")?,
                    ks: r.real("ks")?,
                    tan_phi: r.real("tanphi")?,
                },
                2 => Chng::Tolerance(r.real("f")?),
                3 => Chng::Ctdgrt(r.real("CTDGRT")?),
                4 => Chng::Gldgrt(r.real("GLDGRT")?),
                5 => Chng::Gravity(r.vec3(["gx", "gy", "gz"])?),
                6 => Chng::Edissipation(r.real("POWER2")?),
                _ => {
                    let (k, _) = r.keyword("target", &["BLOCK", "BOUNDARY"])?;
                    Chng::MaterialType {
                        boundary: k == 1,
                        n1: r.int("n1")?,
                        n2: r.int("n2")?,
                        m: r.int("m")?,
                    }
                }
            }
        }
        None => {
            if r.is_command_name(tok) {
                let mut e = r.expected(
                    &format!("a keyword ({})", KEYWORDS.join(", ")),
                    "keyword",
                    span,
                    Some(tok),
                );
                e.help = Some("the original discards the rest of the CHNG line, so the keyword must be on the next line".into());
                return Err(e);
            }
            let w = r.word("keyword")?;
            let near = crate::deck::nearest(&w.value, KEYWORDS);
            r.warn(
                w.span,
                format!(
                    "unknown keyword '{}': the original ignores it, and so does bloks3d{}",
                    w.value,
                    near.map_or(String::new(), |n| format!(
                        " (did you mean '{n}'? keywords are case-sensitive)"
                    ))
                ),
            );
            Chng::Ignored(w)
        }
    };
    r.end_line();
    Ok(Box::new(c))
}

impl Command for Chng {
    /// Changes a parameter (deck-format.md CHNG, every keyword); an unknown keyword is ignored as the
    /// original ignores it, with a log line.
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        use crate::geom::Vec3;
        let w = s.world("CHNG")?;
        let effect = match self {
            Chng::Timestep(f) => {
                let f = f.value;
                let (dt, rho_min) = w.set_timestep_fraction(f);
                format!("FRAC = {f}, DT = {dt:e} s (ρmin = {rho_min})")
            }
            Chng::ContactProp {
                i,
                j,
                kn,
                ks,
                tan_phi,
            } => {
                let n = w.materials().len();
                let i = Session::index("CHNG", "material i", i.value, n)?;
                let j = Session::index("CHNG", "material j", j.value, n)?;
                let spec = crate::engine::ContactSpec {
                    kn: kn.value,
                    ks: ks.value,
                    tan_phi: tan_phi.value,
                };
                w.set_contact_props(i.max(j), i.min(j), &spec)?;
                format!(
                    "pair ({}, {}): kn {} ks {} tan φ {}; DT = {:e} s",
                    i.max(j),
                    i.min(j),
                    kn.value,
                    ks.value,
                    tan_phi.value,
                    w.dt()
                )
            }
            Chng::Tolerance(f) => {
                w.scale_tolerance(f.value);
                format!("TOLCTC = {:e} m", w.params().consts.tolctc)
            }
            Chng::Ctdgrt(v) => {
                w.set_contact_damping(v.value);
                format!("CTDGRT = {}", v.value)
            }
            Chng::Gldgrt(v) => {
                w.set_global_damping(v.value);
                format!("GLDGRT = {}", v.value)
            }
            Chng::Gravity(g) => {
                let [x, y, z] = super::v3(g);
                w.set_gravity(Vec3::new(x, y, z));
                format!("gravity ({x}, {y}, {z}); every block's constant force reset to m·g")
            }
            Chng::Edissipation(p) => {
                w.set_power2(p.value);
                format!("POWER2 = {}", p.value)
            }
            Chng::MaterialType {
                boundary,
                n1,
                n2,
                m,
            } => {
                let nm = w.materials().len();
                let m = Session::index("CHNG", "material m", m.value, nm)?;
                let what = if *boundary { "boundary" } else { "block" };
                let n = if *boundary {
                    w.planes().len()
                } else {
                    w.blocks().len()
                };
                let a = Session::index("CHNG", what, n1.value, n)?;
                let b = Session::index("CHNG", what, n2.value, n)?;
                w.set_material(*boundary, a, b, m)?;
                format!("{what}s {a}..{b} get material {m}")
            }
            Chng::Ignored(word) => format!(
                "unknown keyword '{}' ignored, as the original ignores it",
                word.value
            ),
        };
        s.log("CHNG", &effect)
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if !cx.need_init() {
            return;
        }
        match self {
            Chng::Timestep(f) => {
                cx.positive(f, "TIMESTEP");
                if cx.st.dialect == Dialect::V2005 {
                    cx.warn(f.span, "TIMESTEP", "the time-step recomputation is a later (liwei) form; the 2005 meaning is not recorded, so bloks3d uses the later one");
                }
            }
            Chng::ContactProp {
                i,
                j,
                kn,
                ks,
                tan_phi,
            } => {
                cx.material(i, "i");
                cx.material(j, "j");
                cx.positive(kn, "kn");
                cx.non_negative(ks, "ks");
                cx.tan_phi(tan_phi, "tanphi");
            }
            Chng::Tolerance(f) => cx.positive(f, "TOLERANCE"),
            Chng::Ctdgrt(v) => cx.non_negative(v, "CTDGRT"),
            Chng::Gldgrt(v) => cx.non_negative(v, "GLDGRT"),
            Chng::Gravity(_) => {}
            Chng::Edissipation(p) => cx.positive(p, "POWER2"),
            Chng::MaterialType {
                boundary,
                n1,
                n2,
                m,
            } => {
                if *boundary {
                    cx.boundary(n1, "n1");
                    cx.boundary(n2, "n2");
                } else {
                    cx.block(n1, "n1");
                    cx.block(n2, "n2");
                }
                if n2.value < n1.value {
                    cx.error(
                        n2.span,
                        "n2",
                        format!("the range {}..{} is empty", n1.value, n2.value),
                    );
                }
                cx.material(m, "m");
            }
            Chng::Ignored(_) => {}
        }
    }
    fn track(&self, _st: &mut DeckState) {}
    fn fmt_records(&self, w: &mut DeckWriter) {
        let (c, l) = match self {
            Chng::Timestep(f) => (
                "TIMESTEP f: time-step fraction",
                format!("TIMESTEP {}", fmt_real(f.value)),
            ),
            Chng::ContactProp {
                i,
                j,
                kn,
                ks,
                tan_phi,
            } => (
                "CONTACTPROP i j kn ks tanphi",
                format!(
                    "CONTACTPROP {} {} {} {} {}",
                    i.value,
                    j.value,
                    fmt_real(kn.value),
                    fmt_real(ks.value),
                    fmt_real(tan_phi.value)
                ),
            ),
            Chng::Tolerance(f) => (
                "TOLERANCE factor",
                format!("TOLERANCE {}", fmt_real(f.value)),
            ),
            Chng::Ctdgrt(v) => (
                "CTDGRT contact damping ratio",
                format!("CTDGRT {}", fmt_real(v.value)),
            ),
            Chng::Gldgrt(v) => (
                "GLDGRT global damping ratio",
                format!("GLDGRT {}", fmt_real(v.value)),
            ),
            Chng::Gravity(g) => {
                let g = v3(g);
                (
                    "GRAVITY gx gy gz (m/s2)",
                    format!(
                        "GRAVITY {} {} {}",
                        fmt_real(g[0]),
                        fmt_real(g[1]),
                        fmt_real(g[2])
                    ),
                )
            }
            Chng::Edissipation(p) => (
                "EDISSIPATION POWER2",
                format!("EDISSIPATION {}", fmt_real(p.value)),
            ),
            Chng::MaterialType {
                boundary,
                n1,
                n2,
                m,
            } => (
                "MATERIALTYPE BLOCK|BOUNDARY n1 n2 material",
                format!(
                    "MATERIALTYPE {} {} {} {}",
                    if *boundary { "BOUNDARY" } else { "BLOCK" },
                    n1.value,
                    n2.value,
                    m.value
                ),
            ),
            Chng::Ignored(wd) => (
                "unknown keyword, ignored as the original ignores it",
                wd.value.clone(),
            ),
        };
        w.comment(c);
        w.line(l);
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "CHNG",
    layer: Layer::Base2005,
    about: "change a control parameter (TIMESTEP, CONTACTPROP, TOLERANCE, CTDGRT, GLDGRT, GRAVITY, EDISSIPATION, MATERIALTYPE)",
    parse,
    refused: None,
    unparsed: super::Unparsed::KeepsCounts,
    leftover_help: None,
};

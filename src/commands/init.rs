//! INIT: initialise the global variables (materials, contact table, gravity, sizes, gradation,
//! damping, cell grid). Layout: C source deck-format.md INIT, rows 1–8.

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate, lower_triangle, v3};
use crate::deck::{DeckWriter, PResult, Reader, Spanned, fmt_real};

/// One material: `E nu gamma`.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Young's modulus E (Pa); used by deformable blocks only.
    pub e: Spanned<f64>,
    /// Poisson's ratio ν; deformable blocks only.
    pub nu: Spanned<f64>,
    /// **Unit weight** γ (N/m³): density ρ = γ/|g| (C source; the appendix calls it density).
    pub gamma: Spanned<f64>,
}

/// One contact-table entry: `kn ks tanphi`.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactProp {
    /// Normal stiffness per contact point (N/m).
    pub kn: Spanned<f64>,
    /// Shear stiffness per contact point (N/m).
    pub ks: Spanned<f64>,
    /// tan φ, used directly as the friction coefficient (not an angle).
    pub tan_phi: Spanned<f64>,
}

/// The engine's form of the material records.
pub fn material_specs(mats: &[Material]) -> Vec<crate::engine::MaterialSpec> {
    mats.iter()
        .map(|m| crate::engine::MaterialSpec {
            e: m.e.value,
            nu: m.nu.value,
            unit_weight: m.gamma.value,
        })
        .collect()
}

/// The engine's form of the contact-table records.
pub fn contact_specs(cs: &[ContactProp]) -> Vec<crate::engine::ContactSpec> {
    cs.iter()
        .map(|c| crate::engine::ContactSpec {
            kn: c.kn.value,
            ks: c.ks.value,
            tan_phi: c.tan_phi.value,
        })
        .collect()
}

/// A gradation point `size cumfrac`.
#[derive(Clone, Debug, PartialEq)]
pub struct GradPoint {
    /// Block size (m).
    pub size: Spanned<f64>,
    /// Cumulative fraction passing, 0 to 1.
    pub cumfrac: Spanned<f64>,
}

/// INIT.
#[derive(Clone, Debug, PartialEq)]
pub struct Init {
    /// Materials, 0-based.
    pub materials: Vec<Material>,
    /// Contact table, lower triangle by rows: (0,0) (1,0) (1,1) (2,0) ... (see
    /// [`super::lower_triangle`]).
    pub contacts: Vec<ContactProp>,
    /// Gravity (m/s²).
    pub gravity: [Spanned<f64>; 3],
    /// ESIZMN: minimum edge length (m).
    pub esizmn: Spanned<f64>,
    /// ESIZMX: maximum edge length (m).
    pub esizmx: Spanned<f64>,
    /// BSIZMN: minimum block size (m).
    pub bsizmn: Spanned<f64>,
    /// BSIZAV: **average** block size (m) (C source; the appendix says maximum).
    pub bsizav: Spanned<f64>,
    /// Gradation points (may be empty).
    pub gradation: Vec<GradPoint>,
    /// CTDGRT: viscous contact-damping ratio.
    pub ctdgrt: Spanned<f64>,
    /// GLDGRT: global damping ratio.
    pub gldgrt: Spanned<f64>,
    /// FRAC: time step as a fraction of the critical one (also scales TOLCTC, K1).
    pub frac: Spanned<f64>,
    /// POWER2: exponent of the nonlinear normal force.
    pub power2: Spanned<f64>,
    /// IX IY IZ: cells along x, y, z.
    pub cells: [Spanned<i64>; 3],
    /// BSIZE: cell size (m); the domain is [0, IX·BSIZE] × [0, IY·BSIZE] × [0, IZ·BSIZE].
    pub bsize: Spanned<f64>,
}

/// Reads `k` materials `E nu gamma` as one group (shared with AMAT).
pub fn read_materials(r: &mut Reader<'_>, cmd_first: usize, k: usize) -> PResult<Vec<Material>> {
    let mut out = Vec::new();
    for m in 0..k {
        r.rec_hint(
            format!(
                "material record {} of {} (material {})",
                m + 1,
                k,
                cmd_first + m
            ),
            "each material is 'E nu gamma' (gamma is the unit weight in N/m³)",
        );
        let e = r.real("E")?;
        let nu = r.real("nu")?;
        let gamma = r.real("gamma")?;
        if m + 1 < k {
            r.end_record();
        }
        out.push(Material { e, nu, gamma });
    }
    r.end_line();
    Ok(out)
}

/// Reads the contact records of materials `first..first+k` against all before them, lower
/// triangle by rows, as one group (INIT: first = 0; AMAT: first = NMAT).
pub fn read_contacts(r: &mut Reader<'_>, first: usize, k: usize) -> PResult<Vec<ContactProp>> {
    let total: usize = (first..first + k).map(|i| i + 1).sum();
    let mut out = Vec::new();
    let base = first * (first + 1) / 2;
    for n in 0..total {
        let (i, j) = lower_triangle(base + n);
        r.rec_hint(
            format!(
                "contact record {} of {} (materials {} and {})",
                n + 1,
                total,
                i,
                j
            ),
            format!(
                "{total} contact records 'kn ks tanphi' follow, a lower triangle by rows: \
                 (0,0) (1,0) (1,1) (2,0) ... (0-based materials)"
            ),
        );
        let kn = r.real("Kn")?;
        let ks = r.real("Ks")?;
        let tan_phi = r.real("tanphi")?;
        if n + 1 < total {
            r.end_record();
        }
        out.push(ContactProp { kn, ks, tan_phi });
    }
    r.end_line();
    Ok(out)
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec("material count");
    let nmat = r.count("NMAT", 10_000)?;
    r.end_line();
    let materials = read_materials(r, 0, nmat.value)?;
    let contacts = read_contacts(r, 0, nmat.value)?;
    r.rec("gravity");
    let gravity = r.vec3(["gx", "gy", "gz"])?;
    r.end_line();
    r.rec("sizes");
    let esizmn = r.real("ESIZMN")?;
    let esizmx = r.real("ESIZMX")?;
    let bsizmn = r.real("BSIZMN")?;
    let bsizav = r.real("BSIZAV")?;
    r.end_line();
    r.rec("gradation");
    let npts = r.count("NPTS", 10_000)?;
    let mut gradation = Vec::new();
    for k in 0..npts.value {
        r.rec(format!("gradation point {} of {}", k + 1, npts.value));
        let size = r.real("size")?;
        let cumfrac = r.real("cumfrac")?;
        if k + 1 < npts.value {
            r.end_record();
        }
        gradation.push(GradPoint { size, cumfrac });
    }
    r.end_line();
    r.rec("damping");
    let ctdgrt = r.real("CTDGRT")?;
    let gldgrt = r.real("GLDGRT")?;
    let frac = r.real("FRAC")?;
    let power2 = r.real("POWER2")?;
    r.end_line();
    r.rec("cell grid");
    let cells = [r.int("IXBOXES")?, r.int("IYBOXES")?, r.int("IZBOXES")?];
    let bsize = r.real("BSIZE")?;
    r.end_line();
    Ok(Box::new(Init {
        materials,
        contacts,
        gravity,
        esizmn,
        esizmx,
        bsizmn,
        bsizav,
        gradation,
        ctdgrt,
        gldgrt,
        frac,
        power2,
        cells,
        bsize,
    }))
}

/// Checks materials (shared with AMAT).
pub fn validate_materials(cx: &mut Validate<'_>, mats: &[Material]) {
    for m in mats {
        cx.positive(&m.e, "E");
        if !(-1.0..0.5).contains(&m.nu.value) {
            cx.error(
                m.nu.span,
                "nu",
                format!(
                    "Poisson's ratio must lie in (-1, 0.5), found {}",
                    m.nu.value
                ),
            );
        }
        cx.positive(&m.gamma, "gamma");
    }
}

/// Checks contact records (shared with AMAT).
pub fn validate_contacts(cx: &mut Validate<'_>, cs: &[ContactProp]) {
    for c in cs {
        cx.positive(&c.kn, "Kn");
        cx.non_negative(&c.ks, "Ks");
        cx.tan_phi(&c.tan_phi, "tanphi");
    }
}

/// Writes materials and the contact table (shared with AMAT).
pub fn fmt_tables(w: &mut DeckWriter, first: usize, mats: &[Material], cs: &[ContactProp]) {
    w.comment("E nu gamma (modulus Pa, Poisson's ratio, unit weight N/m3), one line per material");
    for m in mats {
        w.reals(&[m.e.value, m.nu.value, m.gamma.value]);
    }
    let base = first * (first + 1) / 2;
    let pairs: Vec<String> = (0..cs.len())
        .map(|n| {
            let (i, j) = lower_triangle(base + n);
            format!("({i},{j})")
        })
        .collect();
    w.comment(format!(
        "Kn Ks tanphi (N/m, N/m, friction coefficient) for material pairs {}",
        pairs.join(" ")
    ));
    for c in cs {
        w.reals(&[c.kn.value, c.ks.value, c.tan_phi.value]);
    }
}

impl Command for Init {
    /// A new world (deck-format.md INIT): materials (ρ = γ/|g|), the pair table as a lower triangle by
    /// rows, gravity, sizes, damping, the cell grid, and the gradation kept for GENB LIBRARY.
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        use crate::engine::{InitParams, World};
        let [gx, gy, gz] = super::v3(&self.gravity);
        let cell = |v: &Spanned<i64>| usize::try_from(v.value).unwrap_or(0);
        let init = InitParams {
            gravity: crate::geom::Vec3::new(gx, gy, gz),
            esizmn: self.esizmn.value,
            esizmx: self.esizmx.value,
            bsizmn: self.bsizmn.value,
            bsizav: self.bsizav.value,
            ctdgrt: self.ctdgrt.value,
            gldgrt: self.gldgrt.value,
            frac: self.frac.value,
            power2: self.power2.value,
            cells: [
                cell(&self.cells[0]),
                cell(&self.cells[1]),
                cell(&self.cells[2]),
            ],
            bsize: self.bsize.value,
        };
        let mats = material_specs(&self.materials);
        let mut w = World::new(init, &mats, &contact_specs(&self.contacts))?;
        w.set_model_choices(s.state.cp_method, s.state.two_d);
        s.state.gradation = self
            .gradation
            .iter()
            .map(|p| (p.size.value, p.cumfrac.value))
            .collect();
        s.state.origin.clear();
        let k = &w.params().consts;
        let effect = format!(
            "{} materials, DT = {:e} s, TOLCTC = {:e} m, grid {}x{}x{} cells of {} m",
            mats.len(),
            k.dt,
            k.tolctc,
            w.params().init.cells[0],
            w.params().init.cells[1],
            w.params().init.cells[2],
            w.params().init.bsize
        );
        let echo = format!(
            "DT CTDGRT GLDGRT FRAC\n{:.6} {:.6} {:.6} {:.6}",
            k.dt,
            w.params().init.ctdgrt,
            w.params().init.gldgrt,
            w.params().init.frac
        );
        s.world = Some(w);
        if let Some(o) = &mut s.outputs {
            o.legacy().echo(&echo)?;
        }
        s.log("INIT", &effect)
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if cx.st.initialised {
            let at = cx.at;
            cx.error(
                at,
                "order",
                "a second INIT or an INIT after RRST in the same deck",
            );
        }
        if self.materials.is_empty() {
            let at = cx.at;
            cx.error(at, "NMAT", "at least one material is needed");
        }
        validate_materials(cx, &self.materials);
        validate_contacts(cx, &self.contacts);
        cx.nonzero_vec(&self.gravity, "gravity");
        for (v, f) in [
            (&self.esizmn, "ESIZMN"),
            (&self.esizmx, "ESIZMX"),
            (&self.bsizmn, "BSIZMN"),
            (&self.bsizav, "BSIZAV"),
        ] {
            cx.positive(v, f);
        }
        if self.esizmn.value > self.esizmx.value {
            cx.error(
                self.esizmx.span,
                "ESIZMX",
                format!("smaller than ESIZMN ({})", self.esizmn.value),
            );
        }
        if self.bsizmn.value > self.bsizav.value {
            cx.error(
                self.bsizav.span,
                "BSIZAV",
                format!(
                    "smaller than BSIZMN ({}); BSIZAV is the average block size",
                    self.bsizmn.value
                ),
            );
        }
        for w in self.gradation.windows(2) {
            if w[1].size.value <= w[0].size.value {
                cx.error(
                    w[1].size.span,
                    "gradation size",
                    format!(
                        "sizes must increase: {} after {}",
                        w[1].size.value, w[0].size.value
                    ),
                );
            }
            if w[1].cumfrac.value < w[0].cumfrac.value {
                cx.error(
                    w[1].cumfrac.span,
                    "cumfrac",
                    format!(
                        "fractions passing must not decrease: {} after {}",
                        w[1].cumfrac.value, w[0].cumfrac.value
                    ),
                );
            }
        }
        for g in &self.gradation {
            cx.positive(&g.size, "gradation size");
            if !(0.0..=1.0).contains(&g.cumfrac.value) {
                cx.error(
                    g.cumfrac.span,
                    "cumfrac",
                    format!("must lie in [0, 1], found {}", g.cumfrac.value),
                );
            }
        }
        if let Some(last) = self.gradation.last()
            && last.cumfrac.value != 1.0
        {
            cx.error_help(
                last.cumfrac.span,
                "cumfrac",
                format!(
                    "the last fraction passing must be 1, found {}",
                    last.cumfrac.value
                ),
                "GENB LIBRARY draws p in [0, 1] and needs a point with cumfrac ≥ p",
            );
        }
        if let Some(first) = self.gradation.first()
            && first.cumfrac.value != 0.0
        {
            cx.warn(first.cumfrac.span, "cumfrac", format!("the first fraction passing is {}, not 0: draws below it all get the smallest size", first.cumfrac.value));
        }
        cx.non_negative(&self.ctdgrt, "CTDGRT");
        cx.non_negative(&self.gldgrt, "GLDGRT");
        cx.positive(&self.frac, "FRAC");
        if self.frac.value > 1.0 {
            cx.warn(
                self.frac.span,
                "FRAC",
                format!("{} is more than the critical time step", self.frac.value),
            );
        }
        cx.positive(&self.power2, "POWER2");
        for (c, f) in self.cells.iter().zip(["IXBOXES", "IYBOXES", "IZBOXES"]) {
            cx.positive_int(c, f);
        }
        let [ix, iy, iz] = self
            .cells
            .each_ref()
            .map(|c| u64::try_from(c.value).unwrap_or(0));
        let ncell = ix.checked_mul(iy).and_then(|v| v.checked_mul(iz));
        if ncell.is_none_or(|n| n > crate::io::budget::MAX_GRID_CELLS) {
            let span = self.cells[0].span.join(self.cells[2].span);
            cx.error_help(
                span,
                "IXBOXES IYBOXES IZBOXES",
                format!(
                    "{ix}×{iy}×{iz} cells need {} of memory for the neighbour-search grid; \
                     bloks3d allows at most {} cells",
                    crate::io::budget::human_bytes(
                        (ix as f64)
                            * (iy as f64)
                            * (iz as f64)
                            * crate::io::budget::GRID_BYTES_PER_CELL
                    ),
                    crate::io::budget::MAX_GRID_CELLS
                ),
                "use fewer, larger cells: BSIZE about the largest block size is enough",
            );
        }
        cx.positive(&self.bsize, "BSIZE");
        if self.bsize.value > 0.0 && self.bsize.value < self.esizmx.value {
            cx.warn(
                self.bsize.span,
                "BSIZE",
                "the cell is smaller than the largest edge; neighbour search will be slow",
            );
        }
    }
    fn track(&self, st: &mut DeckState) {
        st.initialised = true;
        st.nmat = Some(self.materials.len());
        st.materials_added += self.materials.len();
        st.grid = Some((
            self.cells[0].value,
            self.cells[1].value,
            self.cells[2].value,
            self.bsize.value,
        ));
        st.npts = Some(self.gradation.len());
        st.blocks = Some(0);
        st.block_nc.clear();
        st.block_nind.clear();
        st.masters = Some(0);
        st.boundaries = Some(0);
    }
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("NMAT: number of materials");
        w.line(self.materials.len().to_string());
        fmt_tables(w, 0, &self.materials, &self.contacts);
        w.comment("gx gy gz: gravity (m/s2)");
        w.reals(&v3(&self.gravity));
        w.comment("ESIZMN ESIZMX BSIZMN BSIZAV: min edge, max edge, min block size, average block size (m)");
        w.reals(&[
            self.esizmn.value,
            self.esizmx.value,
            self.bsizmn.value,
            self.bsizav.value,
        ]);
        w.comment("NPTS, then per point: size (m) cumfrac (fraction passing)");
        w.line(self.gradation.len().to_string());
        for g in &self.gradation {
            w.reals(&[g.size.value, g.cumfrac.value]);
        }
        w.comment("CTDGRT GLDGRT FRAC POWER2: contact damping ratio, global damping ratio, time-step fraction, normal-force exponent");
        w.reals(&[
            self.ctdgrt.value,
            self.gldgrt.value,
            self.frac.value,
            self.power2.value,
        ]);
        w.comment("IXBOXES IYBOXES IZBOXES BSIZE: cell grid and cell size (m)");
        w.line(format!(
            "{} {} {} {}",
            self.cells[0].value,
            self.cells[1].value,
            self.cells[2].value,
            fmt_real(self.bsize.value)
        ));
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "INIT",
    layer: Layer::Base2005,
    about: "initialise materials, contact table, gravity, sizes, gradation, damping and cell grid",
    parse,
    refused: None,
    unparsed: super::Unparsed::Initialises,
    leftover_help: None,
};

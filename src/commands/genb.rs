//! GENB: generate individual blocks, from records in the deck (FILE) or from library prototypes
//! (LIBRARY). Layout: C source deck-format.md GENB. Only the deck records are read here; the library
//! file itself is read by `crate::shape::library`.

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate, v3};
use crate::deck::{DeckWriter, PResult, Reader, Spanned};

/// One GENB FILE block.
#[derive(Clone, Debug, PartialEq)]
pub struct FileBlock {
    /// 1 = fixed, 2 = free.
    pub jflag: Spanned<i64>,
    /// ≥ 0: rigid, the library prototype whose topology it uses; −1: 8-node brick; −4: tetrahedron.
    pub nbtype: Spanned<i64>,
    /// −1 = individual, else the master it will belong to.
    pub nind: Spanned<i64>,
    /// Material.
    pub mattype: Spanned<i64>,
    /// Centroid (m).
    pub centroid: [Spanned<f64>; 3],
    /// Corners relative to the centroid (must be centroidal for rigid blocks).
    pub corners: Vec<[Spanned<f64>; 3]>,
    /// Faces: corner indices counter-clockwise seen from outside.
    pub faces: Vec<Vec<Spanned<i64>>>,
    /// Per corner, its neighbour corners.
    pub neighbours: Vec<Vec<Spanned<i64>>>,
}

/// The two forms of GENB.
#[derive(Clone, Debug, PartialEq)]
pub enum Genb {
    /// `FILE`: every block given in full.
    File {
        /// The blocks.
        blocks: Vec<FileBlock>,
    },
    /// `LIBRARY`: free rigid individual blocks from random prototypes, sizes from the gradation.
    Library {
        /// Material of every block.
        mattype: Spanned<i64>,
        /// Generation points (centroids).
        points: Vec<[Spanned<f64>; 3]>,
    },
}

fn read_index_lists(
    r: &mut Reader<'_>,
    n: usize,
    what: &str,
    b: usize,
) -> PResult<Vec<Vec<Spanned<i64>>>> {
    let mut out = Vec::new();
    for k in 0..n {
        r.rec_hint(
            format!("block {b}: {what} {} of {n}", k + 1),
            format!("each {what} is 'count index ...' (0-based corner indices)"),
        );
        let c = r.count("count", 10_000)?;
        let mut l = Vec::new();
        for _ in 0..c.value {
            l.push(r.int("corner index")?);
        }
        if k + 1 < n {
            r.end_record();
        }
        out.push(l);
    }
    r.end_line();
    Ok(out)
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec("form");
    let (form, _) = r.keyword("form", &["FILE", "LIBRARY"])?;
    r.end_line();
    r.rec("block count");
    let nblk = r.count("nblk", 10_000_000)?;
    r.end_line();
    if form == 1 {
        r.rec("material");
        let mattype = r.int("mattype")?;
        r.end_line();
        let mut points = Vec::new();
        for k in 0..nblk.value {
            r.rec_hint(
                format!("generation point {} of {}", k + 1, nblk.value),
                "one centroid 'x y z' per line, one per block",
            );
            points.push(r.vec3(["x", "y", "z"])?);
            r.end_line();
        }
        return Ok(Box::new(Genb::Library { mattype, points }));
    }
    let mut blocks = Vec::new();
    for b in 0..nblk.value {
        r.rec_hint(
            format!("block {b} header"),
            "'jflag nbtype nc nind nface mattype' on one line",
        );
        let jflag = r.int("jflag")?;
        let nbtype = r.int("nbtype")?;
        let nc = r.count("nc", 10_000)?;
        let nind = r.int("nind")?;
        let nface = r.count("nface", 10_000)?;
        let mattype = r.int("mattype")?;
        r.end_line();
        r.rec(format!("block {b} centroid"));
        let centroid = r.vec3(["x", "y", "z"])?;
        r.end_line();
        let mut corners = Vec::new();
        for k in 0..nc.value {
            r.rec(format!("block {b}: corner {} of {}", k + 1, nc.value));
            corners.push(r.vec3(["x", "y", "z"])?);
            if k + 1 < nc.value {
                r.end_record();
            }
        }
        r.end_line();
        let faces = read_index_lists(r, nface.value, "face", b)?;
        let neighbours = read_index_lists(r, nc.value, "neighbour list", b)?;
        blocks.push(FileBlock {
            jflag,
            nbtype,
            nind,
            mattype,
            centroid,
            corners,
            faces,
            neighbours,
        });
    }
    Ok(Box::new(Genb::File { blocks }))
}

fn check_point(cx: &mut Validate<'_>, p: &[Spanned<f64>; 3], what: &str) {
    let Some((ix, iy, iz, b)) = cx.st.grid else {
        return;
    };
    let lim = [ix as f64 * b, iy as f64 * b, iz as f64 * b];
    for (a, (c, l)) in p.iter().zip(lim).enumerate() {
        if !(c.value >= 0.0 && c.value < l) {
            let axis = ["x", "y", "z"][a];
            cx.error_help(
                c.span,
                what,
                format!("{axis} = {} is outside the cell grid [0, {l})", c.value),
                "every centroid must lie inside the INIT domain [0, IX·BSIZE) × [0, IY·BSIZE) × [0, IZ·BSIZE)",
            );
        }
    }
}

/// The original's size rule (deck-format.md GENB LIBRARY): the first gradation point i with
/// p ≤ cumfrac[i]; SIZ[0] for i = 0, else linear between points i−1 and i. A p above every
/// cumfrac (the original overruns its array) gives the last size.
pub fn size_at(grad: &[(f64, f64)], p: f64) -> f64 {
    match grad.iter().position(|&(_, f)| p <= f) {
        Some(0) => grad[0].0,
        Some(i) => {
            let (s0, f0) = grad[i - 1];
            let (s1, f1) = grad[i];
            if f1 > f0 {
                s0 + (p - f0) / (f1 - f0) * (s1 - s0)
            } else {
                s1
            }
        }
        None => grad.last().map_or(0.0, |g| g.0),
    }
}

impl Command for Genb {
    /// Generates blocks (deck-format.md GENB), then writes `<base>_0`.
    ///
    /// FILE: each block as given (jflag 1 fixed, 2 free; nbtype its prototype; corners relative
    /// to the centroid; the neighbour lists must match the faces). LIBRARY: per point, five draws
    /// from the session's seeded RNG as the original draws them: the prototype (every library
    /// prototype eligible, uniformly: the original's official-release rule `r mod NPTLIB`, not
    /// its site hack), the size from the INIT gradation (the first point with p ≤ cumfrac,
    /// linear between points), and a rotation vector of three values uniform on [0, 2π).
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        use crate::engine::BlockSpec;
        use crate::geom::{Polyhedron, Vec3};
        use nalgebra::UnitQuaternion;
        use rand::Rng;
        let n_new = match self {
            Genb::File { blocks } => blocks.len(),
            Genb::Library { points, .. } => points.len(),
        };
        s.check_block_capacity("GENB", n_new)?;
        s.world("GENB")?;
        let mut specs = Vec::with_capacity(n_new);
        match self {
            Genb::File { blocks } => {
                for (k, b) in blocks.iter().enumerate() {
                    if b.nbtype.value < 0 {
                        return Err(RunError::cmd(
                            "GENB",
                            format!(
                                "block {k}: deformable blocks (nbtype {}) are not carried out by this engine",
                                b.nbtype.value
                            ),
                        ));
                    }
                    let corners: Vec<Vec3> = b
                        .corners
                        .iter()
                        .map(|c| {
                            let [x, y, z] = super::v3(c);
                            Vec3::new(x, y, z)
                        })
                        .collect();
                    let nc = corners.len();
                    let mut faces = Vec::new();
                    for f in &b.faces {
                        let mut face = Vec::new();
                        for v in f {
                            face.push(Session::index(
                                "GENB",
                                &format!("block {k}: face corner"),
                                v.value,
                                nc,
                            )?);
                        }
                        faces.push(face);
                    }
                    let shape = Polyhedron::from_faces(corners, faces);
                    for (c, nb) in b.neighbours.iter().enumerate() {
                        let mut given: Vec<i64> = nb.iter().map(|v| v.value).collect();
                        let mut derived: Vec<i64> =
                            shape.neighbours[c].iter().map(|&v| v as i64).collect();
                        given.sort_unstable();
                        derived.sort_unstable();
                        if given != derived {
                            return Err(RunError::cmd(
                                "GENB",
                                format!(
                                    "block {k}: corner {c}: the neighbour list {given:?} does not match the faces, which join it to {derived:?}"
                                ),
                            ));
                        }
                    }
                    let [x, y, z] = super::v3(&b.centroid);
                    specs.push(BlockSpec {
                        shape,
                        position: Vec3::new(x, y, z),
                        rotation: UnitQuaternion::identity(),
                        material: usize::try_from(b.mattype.value).unwrap_or(usize::MAX),
                        fixed: b.jflag.value == 1,
                        prototype: Some(b.nbtype.value as usize),
                    });
                }
            }
            Genb::Library { mattype, points } => {
                s.library("GENB")?;
                let grad = s.state.gradation.clone();
                if grad.is_empty() {
                    return Err(RunError::cmd(
                        "GENB",
                        "LIBRARY draws sizes from the INIT gradation, which has no point (NPTS = 0)",
                    ));
                }
                let lib = s.library.as_ref().expect("loaded above");
                let np = lib.particles.len();
                if np == 0 {
                    return Err(RunError::cmd(
                        "GENB",
                        "the library has no particle prototype",
                    ));
                }
                let rng = &mut s.state.rng;
                for p in points {
                    let t = rng.random_range(0..np);
                    let u: f64 = rng.random();
                    let size = size_at(&grad, u);
                    let tau = 2.0 * std::f64::consts::PI;
                    let rv = Vec3::new(
                        rng.random_range(0.0..tau),
                        rng.random_range(0.0..tau),
                        rng.random_range(0.0..tau),
                    );
                    let proto = &lib.particles[t].shape;
                    let mut shape = proto.clone();
                    for c in &mut shape.corners {
                        *c *= size;
                    }
                    let [x, y, z] = super::v3(p);
                    specs.push(BlockSpec {
                        shape,
                        position: Vec3::new(x, y, z),
                        rotation: UnitQuaternion::from_scaled_axis(rv),
                        material: usize::try_from(mattype.value).unwrap_or(usize::MAX),
                        fixed: false,
                        prototype: Some(t),
                    });
                }
            }
        }
        if s.world("GENB")?.params().two_d {
            // engine.md §4.8: the centroid's y is 1; corners of the first half at y = −0.01, the
            // rest at +0.01 (after the rotation, which is folded into the corners).
            for sp in &mut specs {
                let half = sp.shape.corners.len() / 2;
                for (k, c) in sp.shape.corners.iter_mut().enumerate() {
                    *c = sp.rotation * *c;
                    c.y = if k < half { -0.01 } else { 0.01 };
                }
                sp.rotation = UnitQuaternion::identity();
                sp.position.y = 1.0;
            }
        }
        let first = s.world("GENB")?.blocks().len();
        if let Genb::File { blocks } = self {
            for (k, b) in blocks.iter().enumerate() {
                if let Ok(m) = usize::try_from(b.nind.value) {
                    s.state.nind.push((first + k, m));
                }
            }
        }
        let w = s.world("GENB")?;
        for spec in specs {
            w.add_block(spec)?;
        }
        let weight: f64 = w
            .blocks()
            .iter()
            .filter(|b| b.alive && !b.fixed)
            .map(|b| -b.const_force.z)
            .sum();
        let last = w.blocks().len();
        s.log(
            "GENB",
            &format!(
                "blocks {first}..{} generated; weight of the free blocks {weight:e} N",
                last.max(1) - 1
            ),
        )?;
        s.write_zero("GENB")
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if !cx.need_init() {
            return;
        }
        let n_new = match self {
            Genb::File { blocks } => blocks.len(),
            Genb::Library { points, .. } => points.len(),
        };
        if n_new == 0 {
            let at = cx.at;
            cx.warn(at, "nblk", "generates no block");
        }
        if let Some(b) = cx.st.blocks
            && b + n_new > cx.st.capacity.0
        {
            let at = cx.at;
            cx.error_help(
                at,
                "nblk",
                format!(
                    "{} blocks exceed the block capacity {}",
                    b + n_new,
                    cx.st.capacity.0
                ),
                "raise it with CNFG MAXBLOCKNUM before INIT",
            );
        }
        match self {
            Genb::Library { mattype, points } => {
                cx.material(mattype, "mattype");
                if cx.st.npts == Some(0) {
                    let at = cx.at;
                    cx.error(
                        at,
                        "gradation",
                        "GENB LIBRARY draws sizes from the INIT gradation, which has no point",
                    );
                }
                for p in points {
                    check_point(cx, p, "generation point");
                }
            }
            Genb::File { blocks } => {
                for b in blocks {
                    if !matches!(b.jflag.value, 1 | 2) {
                        cx.error(
                            b.jflag.span,
                            "jflag",
                            format!("must be 1 (fixed) or 2 (free), found {}", b.jflag.value),
                        );
                    }
                    let (nc, nf) = (b.corners.len(), b.faces.len());
                    match b.nbtype.value {
                        -1 if (nc, nf) != (8, 6) => cx.error(b.nbtype.span, "nbtype", format!("an 8-node brick needs 8 corners and 6 faces, found {nc} and {nf}")),
                        -4 if (nc, nf) != (4, 4) => cx.error(b.nbtype.span, "nbtype", format!("a tetrahedron needs 4 corners and 4 faces, found {nc} and {nf}")),
                        v if v < 0 && v != -1 && v != -4 => cx.error(b.nbtype.span, "nbtype", format!("must be a prototype index ≥ 0, -1 (brick) or -4 (tetrahedron), found {v}")),
                        _ => {}
                    }
                    if b.nind.value < -1 {
                        cx.error(
                            b.nind.span,
                            "nind",
                            format!(
                                "must be -1 (individual) or a master index, found {}",
                                b.nind.value
                            ),
                        );
                    }
                    cx.material(&b.mattype, "mattype");
                    check_point(cx, &b.centroid, "centroid");
                    if nc < 4 {
                        cx.error(
                            b.jflag.span,
                            "nc",
                            format!("a polyhedron needs at least 4 corners, found {nc}"),
                        );
                    }
                    if nf < 4 {
                        cx.error(
                            b.jflag.span,
                            "nface",
                            format!("a polyhedron needs at least 4 faces, found {nf}"),
                        );
                    }
                    for l in b.faces.iter().chain(&b.neighbours) {
                        for i in l {
                            if i.value < 0 || i.value as usize >= nc {
                                cx.error(
                                    i.span,
                                    "corner index",
                                    format!(
                                        "{} is not a corner of this block (0 to {})",
                                        i.value,
                                        nc.saturating_sub(1)
                                    ),
                                );
                            }
                        }
                    }
                    for f in &b.faces {
                        if f.len() < 3 {
                            let s = f.first().map_or(b.jflag.span, |i| i.span);
                            cx.error(
                                s,
                                "face",
                                format!("a face needs at least 3 corners, found {}", f.len()),
                            );
                        }
                    }
                    let indices_ok = b
                        .faces
                        .iter()
                        .flatten()
                        .all(|i| i.value >= 0 && (i.value as usize) < nc);
                    if nc >= 4 && nf >= 4 && indices_ok && b.faces.iter().all(|f| f.len() >= 3) {
                        let corners: Vec<crate::geom::Vec3> =
                            b.corners.iter().map(|c| super::v3(c).into()).collect();
                        let faces: Vec<Vec<usize>> = b
                            .faces
                            .iter()
                            .map(|f| f.iter().map(|i| i.value as usize).collect())
                            .collect();
                        if let Some(why) = crate::geom::validity::shape_defect(&corners, &faces) {
                            cx.error_help(
                                b.jflag.span,
                                "shape",
                                why,
                                "the engine takes convex polyhedra with planar faces and \
                                 distinct corners (docs/deck-format.md, GENB)",
                            );
                        }
                    }
                }
            }
        }
    }
    fn track(&self, st: &mut DeckState) {
        match self {
            Genb::File { blocks } => {
                st.add_blocks(blocks.iter().map(|b| Some(b.corners.len())));
                let first = st.block_nind.len() - blocks.len();
                for (k, b) in blocks.iter().enumerate() {
                    st.block_nind[first + k] = Some(b.nind.value);
                }
            }
            Genb::Library { points, .. } => st.add_blocks(points.iter().map(|_| None)),
        }
        st.wrote_zero = true;
    }
    fn fmt_records(&self, w: &mut DeckWriter) {
        match self {
            Genb::Library { mattype, points } => {
                w.line("LIBRARY");
                w.comment("nblk: number of blocks");
                w.line(points.len().to_string());
                w.comment("mattype: material of every block");
                w.line(mattype.value.to_string());
                if !points.is_empty() {
                    w.comment("x y z: generation point (centroid), one per block");
                }
                for p in points {
                    w.reals(&v3(p));
                }
            }
            Genb::File { blocks } => {
                w.line("FILE");
                w.comment("nblk: number of blocks");
                w.line(blocks.len().to_string());
                for (i, b) in blocks.iter().enumerate() {
                    w.comment(format!("block {i}: jflag nbtype nc nind nface mattype"));
                    w.ints(&[
                        b.jflag.value,
                        b.nbtype.value,
                        b.corners.len() as i64,
                        b.nind.value,
                        b.faces.len() as i64,
                        b.mattype.value,
                    ]);
                    w.comment("centroid x y z");
                    w.reals(&v3(&b.centroid));
                    w.comment("corners x y z relative to the centroid");
                    for c in &b.corners {
                        w.reals(&v3(c));
                    }
                    if b.corners.is_empty() {
                        w.line("");
                    }
                    w.comment("faces: count corner... (counter-clockwise from outside)");
                    fmt_lists(w, &b.faces);
                    w.comment("neighbours: count corner... per corner");
                    fmt_lists(w, &b.neighbours);
                }
            }
        }
    }
}

fn fmt_lists(w: &mut DeckWriter, lists: &[Vec<Spanned<i64>>]) {
    if lists.is_empty() {
        w.line("");
    }
    for l in lists {
        let mut v = vec![l.len() as i64];
        v.extend(l.iter().map(|i| i.value));
        w.ints(&v);
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "GENB",
    layer: Layer::Base2005,
    about: "generate individual blocks (FILE: given in full; LIBRARY: from library prototypes)",
    parse,
    refused: None,
    unparsed: super::Unparsed::ForgetsCounts,
    leftover_help: None,
};

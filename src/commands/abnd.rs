//! ABND: add boundary planes. Layout (C source deck-format.md ABND): `n` (line); per boundary one group
//! `mattype px py pz nx ny nz nbc`, then nbc × `ftype dx dy dz value speed [duration]`, then the
//! discard. The appendix's `1 / point / normal / 0` is material 1, a point, a normal, nbc 0.

use super::bc::BoundaryBc;
use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate, v3};
use crate::deck::{DeckWriter, PResult, Reader, Spanned};

/// One boundary plane.
#[derive(Clone, Debug, PartialEq)]
pub struct Boundary {
    /// Material (0-based; the appendix's `1` is the second material).
    pub mattype: Spanned<i64>,
    /// A point on the plane (m).
    pub point: [Spanned<f64>; 3],
    /// The normal (not normalised by the original).
    pub normal: [Spanned<f64>; 3],
    /// Motions of the whole boundary.
    pub bcs: Vec<BoundaryBc>,
}

/// ABND.
#[derive(Clone, Debug, PartialEq)]
pub struct Abnd {
    /// The new boundaries, numbered after the existing ones.
    pub boundaries: Vec<Boundary>,
}

/// Reads one boundary group (shared by nothing else, public for tests).
pub fn read_boundary(r: &mut Reader<'_>, k: usize, n: usize) -> PResult<Boundary> {
    r.rec_hint(
        format!("boundary {} of {n}", k + 1),
        "each boundary is 'mattype px py pz nx ny nz nbc' (material first, nbc last), then nbc BCs 'ftype dx dy dz value speed [duration]'",
    );
    let mattype = r.int("mattype")?;
    let point = r.vec3(["px", "py", "pz"])?;
    let normal = r.vec3(["nx", "ny", "nz"])?;
    let nbc = r.count("nbc", 10_000)?;
    let mut bcs = Vec::new();
    for b in 0..nbc.value {
        r.rec(format!(
            "boundary {} of {n}: BC {} of {}",
            k + 1,
            b + 1,
            nbc.value
        ));
        bcs.push(BoundaryBc::parse(r)?);
        if b + 1 < nbc.value {
            r.end_record();
        }
    }
    r.end_line();
    Ok(Boundary {
        mattype,
        point,
        normal,
        bcs,
    })
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec("boundary count");
    let n = r.count("n", 100_000)?;
    r.end_line();
    let mut boundaries = Vec::new();
    for k in 0..n.value {
        boundaries.push(read_boundary(r, k, n.value)?);
    }
    Ok(Box::new(Abnd { boundaries }))
}

/// The engine's plane BCs from boundary BC records (deck-format.md ABND; the rule itself is
/// [`crate::engine::PlaneBc::from_record`]): ftype 0 moves speed·DT·d per step for
/// nsteps = trunc(value/(speed·DT)), ftype 1 is a sine of amplitude `value` and frequency
/// `speed` for nsteps = trunc(duration/DT). The original's out-of-bounds write that zeroes the
/// x-direction of the second and later BCs is not reproduced.
pub fn plane_bcs(
    cmd: &'static str,
    bcs: &[BoundaryBc],
    dt: f64,
) -> Result<Vec<crate::engine::PlaneBc>, RunError> {
    bcs.iter()
        .map(|bc| {
            let [dx, dy, dz] = super::v3(&bc.dir);
            crate::engine::PlaneBc::from_record(
                bc.ftype.value,
                crate::geom::Vec3::new(dx, dy, dz),
                bc.value.value,
                bc.speed.value,
                bc.duration.as_ref().map(|d| d.value),
                dt,
            )
            .map_err(|e| RunError::cmd(cmd, e.to_string()))
        })
        .collect()
}

impl Command for Abnd {
    /// Adds infinite planes with their whole-boundary translations (deck-format.md ABND).
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let cap = s.state.capacity.2;
        let w = s.world("ABND")?;
        if w.planes().len() + self.boundaries.len() > cap {
            return Err(RunError::cmd(
                "ABND",
                format!(
                    "{} boundaries would exceed the capacity {cap} (CNFG MAXBOUNDARYNUM)",
                    w.planes().len() + self.boundaries.len()
                ),
            ));
        }
        let dt = w.dt();
        let mut added = Vec::new();
        for b in &self.boundaries {
            let mat = Session::index("ABND", "material", b.mattype.value, w.materials().len())?;
            let [px, py, pz] = super::v3(&b.point);
            let [nx, ny, nz] = super::v3(&b.normal);
            let k = w.add_plane(
                mat,
                crate::geom::Vec3::new(px, py, pz),
                crate::geom::Vec3::new(nx, ny, nz),
                plane_bcs("ABND", &b.bcs, dt)?,
            )?;
            added.push(k.to_string());
        }
        s.log("ABND", &format!("added boundaries {}", added.join(" ")))
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if !cx.need_init() {
            return;
        }
        if let Some(b) = cx.st.boundaries
            && b + self.boundaries.len() > cx.st.capacity.2
        {
            let at = cx.at;
            cx.error_help(
                at,
                "n",
                format!(
                    "{} boundaries exceed the boundary capacity {}",
                    b + self.boundaries.len(),
                    cx.st.capacity.2
                ),
                "raise it with CNFG MAXBOUNDARYNUM",
            );
        }
        for b in &self.boundaries {
            cx.material(&b.mattype, "mattype");
            cx.nonzero_vec(&b.normal, "normal");
            let len = v3(&b.normal).iter().map(|x| x * x).sum::<f64>().sqrt();
            if len > 0.0 && (len - 1.0).abs() > 1e-6 {
                cx.warn(b.normal[0].span.join(b.normal[2].span), "normal", format!("has length {len}: the original does not normalise it, so gaps scale with it"));
            }
            for (i, bc) in b.bcs.iter().enumerate() {
                bc.validate(cx, i > 0);
            }
        }
    }
    fn track(&self, st: &mut DeckState) {
        st.boundaries = st.boundaries.map(|b| b + self.boundaries.len());
    }
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("n: number of boundaries");
        w.line(self.boundaries.len().to_string());
        for (i, b) in self.boundaries.iter().enumerate() {
            w.comment(format!("boundary {i}: mattype; point px py pz; normal nx ny nz; nbc, then BCs 'ftype dx dy dz value speed [duration]'"));
            w.line(b.mattype.value.to_string());
            w.reals(&v3(&b.point));
            w.reals(&v3(&b.normal));
            w.line(b.bcs.len().to_string());
            for bc in &b.bcs {
                w.line(bc.line());
            }
        }
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "ABND",
    layer: Layer::Base2005,
    about: "add infinite boundary planes, with optional motions",
    parse,
    refused: None,
    unparsed: super::Unparsed::ForgetsCounts,
    leftover_help: None,
};

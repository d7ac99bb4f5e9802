//! GENM: generate master blocks, from records in the deck (FILE) or from library master
//! prototypes (LIBRARY). Layout: C source deck-format.md GENM and its BC list ([`super::bc`]).

use super::bc::{MasterBc, SpeedRule};
use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate, v3};
use crate::deck::{DeckWriter, Diag, PResult, Reader, SourceFile, Spanned, fmt_real};

/// A slave of a GENM FILE master: an existing block and, per corner, its master node.
#[derive(Clone, Debug, PartialEq)]
pub struct Slave {
    /// The block (must exist, with nind equal to this master's index).
    pub block: Spanned<i64>,
    /// Destination entries: per corner of the block, a 0-based master node number.
    pub dest: Vec<Spanned<i64>>,
}

/// A GENM FILE master.
#[derive(Clone, Debug, PartialEq)]
pub struct FileMaster {
    /// Master node count.
    pub nnode: Spanned<i64>,
    /// 1 = rigid, −1 = deformable.
    pub mtype: Spanned<i64>,
    /// Material.
    pub mattype: Spanned<i64>,
    /// Slaves.
    pub slaves: Vec<Slave>,
    /// Boundary conditions.
    pub bcs: Vec<MasterBc>,
}

/// A GENM LIBRARY master.
#[derive(Clone, Debug, PartialEq)]
pub struct LibraryMaster {
    /// Master prototype in the library.
    pub proto: Spanned<i64>,
    /// 1 = rigid, −1 = deformable.
    pub mtype: Spanned<i64>,
    /// Material of the master and its slaves.
    pub mattype: Spanned<i64>,
    /// Scale of the prototype coordinates.
    pub scale: Spanned<f64>,
    /// Rotation vector (rad): rotation by its length about its direction.
    pub rotation: [Spanned<f64>; 3],
    /// Centroid (m), on its own line.
    pub centroid: [Spanned<f64>; 3],
    /// Boundary conditions.
    pub bcs: Vec<MasterBc>,
}

/// The body of GENM FILE.
#[derive(Clone, Debug, PartialEq)]
pub enum FileBody {
    /// Read: every slave's corner count was known from this deck.
    Read(Vec<FileMaster>),
    /// Kept as tokens: a slave's corner count comes from the library or a restart, so the
    /// destination entries cannot be counted yet. [`FileBody::resolve`] reads them later.
    Deferred {
        /// Number of masters.
        nmst: Spanned<usize>,
        /// The body's lines, as tokens.
        lines: Vec<Vec<Spanned<String>>>,
    },
}

impl FileBody {
    /// Reads a deferred body once the corner count of every block is known.
    pub fn resolve(
        &self,
        nc_of: &dyn Fn(i64) -> Option<usize>,
    ) -> Result<Vec<FileMaster>, Box<Diag>> {
        match self {
            FileBody::Read(m) => Ok(m.clone()),
            FileBody::Deferred { nmst, lines } => {
                let text: String = lines
                    .iter()
                    .map(|l| {
                        l.iter()
                            .map(|t| t.value.as_str())
                            .collect::<Vec<_>>()
                            .join(" ")
                            + "\n"
                    })
                    .collect();
                let src = SourceFile::new("GENM FILE body", text);
                let never = |_: &str| false;
                let mut r = Reader::new(&src, &never);
                r.set_command("GENM");
                read_masters(&mut r, nmst.value, nc_of)
            }
        }
    }
}

/// GENM.
#[derive(Clone, Debug, PartialEq)]
pub enum Genm {
    /// `FILE`.
    File(FileBody),
    /// `LIBRARY`.
    Library(Vec<LibraryMaster>),
    /// Any other word: the original generates nothing (but still writes `<base>_0`).
    Other(Spanned<String>),
}

/// Reads `nmst` GENM FILE masters; `nc_of(block)` gives a block's corner count.
pub fn read_masters(
    r: &mut Reader<'_>,
    nmst: usize,
    nc_of: &dyn Fn(i64) -> Option<usize>,
) -> PResult<Vec<FileMaster>> {
    let mut out = Vec::new();
    for m in 0..nmst {
        r.rec_hint(
            format!("master {m} header"),
            "'nslave nnode mtype mattype' on one line",
        );
        let nslave = r.count("nslave", 1_000_000)?;
        let nnode = r.int("nnode")?;
        let mtype = r.int("mtype")?;
        let mattype = r.int("mattype")?;
        r.end_line();
        let mut slaves = Vec::new();
        for s in 0..nslave.value {
            r.rec(format!("master {m}: slave {} of {}", s + 1, nslave.value));
            let block = r.int("slave block")?;
            let Some(nc) = nc_of(block.value) else {
                return Err(r.error(
                    block.span,
                    format!("the corner count of block {} is not known", block.value),
                ));
            };
            let mut dest = Vec::new();
            for _ in 0..nc {
                dest.push(r.int("destination")?);
            }
            if s + 1 < nslave.value {
                r.end_record();
            }
            slaves.push(Slave { block, dest });
        }
        r.end_line();
        let bcs = MasterBc::parse_list(r, SpeedRule::Genm, &format!("master {m}"))?;
        r.end_line();
        out.push(FileMaster {
            nnode,
            mtype,
            mattype,
            slaves,
            bcs,
        });
    }
    Ok(out)
}

fn parse(r: &mut Reader<'_>, cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec("form");
    let w = r.word("form")?;
    let form = match w.value.as_str() {
        "FILE" => 0,
        "LIBRARY" => 1,
        x if x.eq_ignore_ascii_case("FILE") || x.eq_ignore_ascii_case("LIBRARY") => {
            r.warn(
                w.span,
                format!("form written '{x}': the original accepts only FILE or LIBRARY"),
            );
            if x.eq_ignore_ascii_case("FILE") { 0 } else { 1 }
        }
        _ => 2,
    };
    r.end_line();
    if form == 2 {
        r.warn(w.span, format!("'{}' is neither FILE nor LIBRARY: the original generates nothing here (but still writes <base>_0), and so does bloks3d", w.value));
        return Ok(Box::new(Genm::Other(w)));
    }
    r.rec("master count");
    let nmst = r.count("nmst", 100_000)?;
    r.end_line();
    if form == 1 {
        let mut masters = Vec::new();
        for m in 0..nmst.value {
            r.rec_hint(
                format!("master {m} of {}", nmst.value),
                "each master is 'proto mtype mattype scale r1 r2 r3', then the centroid 'x y z' on its own line, then the BC list",
            );
            let proto = r.int("proto")?;
            let mtype = r.int("mtype")?;
            let mattype = r.int("mattype")?;
            let scale = r.real("scale")?;
            let rotation = r.vec3(["r1", "r2", "r3"])?;
            r.end_line();
            r.rec(format!("master {m}: centroid"));
            let centroid = r.vec3(["x", "y", "z"])?;
            r.end_line();
            let bcs = MasterBc::parse_list(r, SpeedRule::Genm, &format!("master {m}"))?;
            r.end_line();
            masters.push(LibraryMaster {
                proto,
                mtype,
                mattype,
                scale,
                rotation,
                centroid,
                bcs,
            });
        }
        return Ok(Box::new(Genm::Library(masters)));
    }
    let body_start = r.pos();
    let st = cx.state;
    let nc_of = |b: i64| {
        usize::try_from(b)
            .ok()
            .and_then(|b| st.block_nc.get(b).copied().flatten())
    };
    // First try to read it with the corner counts this deck gives.
    let save_warn = r.warnings.len();
    match read_masters(r, nmst.value, &nc_of) {
        Ok(m) => Ok(Box::new(Genm::File(FileBody::Read(m)))),
        Err(e) if e.message.contains("corner count of block") => {
            r.warnings.truncate(save_warn);
            r.set_pos(body_start);
            let lines = r.take_lines_until_command();
            r.warn(e.span, "GENM FILE: a slave's corner count comes from the library or a restart, so the destination entries are kept unread; they are read when the run loads the library");
            Ok(Box::new(Genm::File(FileBody::Deferred { nmst, lines })))
        }
        Err(e) => Err(e),
    }
}

fn check_master_common(
    cx: &mut Validate<'_>,
    mtype: &Spanned<i64>,
    mattype: &Spanned<i64>,
    bcs: &[MasterBc],
) {
    if !matches!(mtype.value, 1 | -1) {
        cx.error(
            mtype.span,
            "mtype",
            format!(
                "must be 1 (rigid) or -1 (deformable), found {}",
                mtype.value
            ),
        );
    }
    cx.material(mattype, "mattype");
    for b in bcs {
        b.validate(cx, Some(mtype.value == 1));
    }
}

impl Genm {
    fn count(&self) -> usize {
        match self {
            Genm::File(FileBody::Read(m)) => m.len(),
            Genm::File(FileBody::Deferred { nmst, .. }) => nmst.value,
            Genm::Library(m) => m.len(),
            Genm::Other(_) => 0,
        }
    }
}

impl Command for Genm {
    /// The tables of a deferred GENM FILE body are read when it is (at apply).
    fn tables_read(&self) -> Vec<&Spanned<String>> {
        let bcs: Vec<&MasterBc> = match self {
            Genm::File(FileBody::Read(m)) => m.iter().flat_map(|m| &m.bcs).collect(),
            Genm::Library(m) => m.iter().flat_map(|m| &m.bcs).collect(),
            Genm::File(FileBody::Deferred { .. }) | Genm::Other(_) => Vec::new(),
        };
        bcs.into_iter().filter_map(MasterBc::table_file).collect()
    }

    /// Generates master blocks (deck-format.md GENM), then writes `<base>_0`. LIBRARY: each slave of
    /// the master prototype is scaled, turned by the rotation vector and placed about the given
    /// centroid, with the master's material. FILE: existing blocks (whose GENB `nind` names this
    /// master) become its slaves. Any other keyword does nothing, but `<base>_0` is still
    /// written, as in the original.
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        use crate::engine::master_bc::{MasterSpec, slave_spec};
        use crate::geom::Vec3;
        let cap = s.state.capacity.1;
        let dt = s.world("GENM")?.dt();
        let deck_dir = s.deck_dir.clone();
        let n_new = match self {
            Genm::File(FileBody::Read(m)) => m.len(),
            Genm::File(FileBody::Deferred { nmst, .. }) => nmst.value,
            Genm::Library(m) => m.len(),
            Genm::Other(_) => 0,
        };
        let have = s.world("GENM")?.master_count();
        if have + n_new > cap {
            return Err(RunError::cmd(
                "GENM",
                format!(
                    "{} masters would exceed the capacity {cap} (CNFG MAXMASTERNUM)",
                    have + n_new
                ),
            ));
        }
        let mut made = Vec::new();
        match self {
            Genm::Library(list) => {
                s.library("GENM")?;
                let lib = s.library.as_ref().expect("loaded above");
                let w = s.world.as_mut().expect("checked above");
                for (k, m) in list.iter().enumerate() {
                    let proto = Session::index(
                        "GENM",
                        "master prototype",
                        m.proto.value,
                        lib.masters.len(),
                    )?;
                    let p = &lib.masters[proto];
                    let material =
                        Session::index("GENM", "material", m.mattype.value, w.materials().len())?;
                    let [cx, cy, cz] = v3(&m.centroid);
                    let [rx, ry, rz] = v3(&m.rotation);
                    let slaves = p
                        .slaves
                        .iter()
                        .map(|sl| {
                            slave_spec(
                                &sl.shape,
                                Vec3::new(cx, cy, cz),
                                m.scale.value,
                                Vec3::new(rx, ry, rz),
                                material,
                                usize::try_from(sl.slave_type).ok(),
                            )
                        })
                        .collect();
                    let spec = MasterSpec {
                        mtype: m.mtype.value,
                        material,
                        nnode: p.nnode,
                        destinations: p.slaves.iter().map(|sl| sl.destinations.clone()).collect(),
                        bcs: MasterBc::list_to_engine(&m.bcs, "GENM", dt, &deck_dir)?,
                    };
                    let i = w
                        .add_master(spec, slaves)
                        .map_err(|e| RunError::cmd("GENM", format!("master {k}: {e}")))?;
                    made.push(i);
                }
            }
            Genm::File(body) => {
                let nind = s.state.nind.clone();
                let w = s.world.as_mut().expect("checked above");
                let ncs: Vec<usize> = w.blocks().iter().map(|b| b.shape.corners.len()).collect();
                let nc_of = |i: i64| usize::try_from(i).ok().and_then(|i| ncs.get(i).copied());
                let masters = body
                    .resolve(&nc_of)
                    .map_err(|d| RunError::cmd("GENM", d.message.clone()))?;
                for (k, m) in masters.iter().enumerate() {
                    let idx = w.master_count();
                    let mut blocks = Vec::new();
                    for sl in &m.slaves {
                        let b = Session::index(
                            "GENM",
                            "slave block",
                            sl.block.value,
                            w.blocks().len(),
                        )?;
                        let want = nind.iter().find(|(i, _)| *i == b).map(|(_, n)| *n);
                        if want != Some(idx) {
                            return Err(RunError::cmd(
                                "GENM",
                                format!(
                                    "master {idx}: slave block {b} has nind {} in GENB, not {idx}",
                                    want.map_or("-1".to_string(), |n| n.to_string())
                                ),
                            ));
                        }
                        blocks.push(b);
                    }
                    let material =
                        Session::index("GENM", "material", m.mattype.value, w.materials().len())?;
                    let spec = MasterSpec {
                        mtype: m.mtype.value,
                        material,
                        nnode: usize::try_from(m.nnode.value).unwrap_or(0),
                        destinations: m
                            .slaves
                            .iter()
                            .map(|sl| sl.dest.iter().map(|d| d.value).collect())
                            .collect(),
                        bcs: MasterBc::list_to_engine(&m.bcs, "GENM", dt, &deck_dir)?,
                    };
                    let i = w
                        .add_master_from_blocks(spec, &blocks)
                        .map_err(|e| RunError::cmd("GENM", format!("master {k}: {e}")))?;
                    made.push(i);
                }
            }
            Genm::Other(word) => {
                s.log(
                    "GENM",
                    &format!(
                        "keyword '{}': no master generated (as the original)",
                        word.value
                    ),
                )?;
            }
        }
        if !made.is_empty() {
            s.log("GENM", &format!("masters {made:?} generated"))?;
        }
        s.write_zero("GENM")
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if !cx.need_init() {
            return;
        }
        if let Some(m) = cx.st.masters
            && m + self.count() > cx.st.capacity.1
        {
            let at = cx.at;
            cx.error_help(
                at,
                "nmst",
                format!(
                    "{} masters exceed the master capacity {}",
                    m + self.count(),
                    cx.st.capacity.1
                ),
                "raise it with CNFG MAXMASTERNUM",
            );
        }
        match self {
            Genm::Library(ms) => {
                for m in ms {
                    if m.proto.value < 0 {
                        cx.error(
                            m.proto.span,
                            "proto",
                            format!("a master prototype index is ≥ 0, found {}", m.proto.value),
                        );
                    }
                    cx.positive(&m.scale, "scale");
                    check_master_common(cx, &m.mtype, &m.mattype, &m.bcs);
                }
            }
            Genm::File(FileBody::Read(ms)) => {
                // The number each master will get, where the masters before it are known.
                let mut number = cx.st.masters;
                for m in ms {
                    check_master_common(cx, &m.mtype, &m.mattype, &m.bcs);
                    for s in &m.slaves {
                        cx.block(&s.block, "slave block");
                        // A slave must have been made for this master (GENB FILE's nind), as
                        // the run requires.
                        let joins = usize::try_from(s.block.value)
                            .ok()
                            .and_then(|b| cx.st.block_nind.get(b).copied().flatten());
                        if let (Some(idx), Some(n)) = (number, joins)
                            && n != idx as i64
                        {
                            cx.error(
                                s.block.span,
                                "slave block",
                                format!(
                                    "block {} has nind {n} in GENB, so it cannot be a slave of \
                                     master {idx}",
                                    s.block.value
                                ),
                            );
                        }
                        for d in &s.dest {
                            if d.value < 0 || d.value >= m.nnode.value {
                                cx.error(
                                    d.span,
                                    "destination",
                                    format!(
                                        "master node {} is out of range (0 to {})",
                                        d.value,
                                        m.nnode.value - 1
                                    ),
                                );
                            }
                        }
                    }
                    number = number.map(|i| i + 1);
                }
            }
            Genm::File(FileBody::Deferred { .. }) | Genm::Other(_) => {}
        }
    }
    fn track(&self, st: &mut DeckState) {
        let n = self.count();
        st.masters = st.masters.map(|m| m + n);
        st.masters_generated += n;
        if matches!(self, Genm::Library(_)) && n > 0 {
            // Slaves come from the library's master prototypes: their number is not in the deck.
            st.blocks = None;
        }
        st.wrote_zero = true;
    }
    fn fmt_records(&self, w: &mut DeckWriter) {
        match self {
            Genm::Other(word) => w.line(&word.value),
            Genm::Library(ms) => {
                w.line("LIBRARY");
                w.comment("nmst: number of masters");
                w.line(ms.len().to_string());
                for (i, m) in ms.iter().enumerate() {
                    w.comment(format!(
                        "master {i}: proto mtype mattype scale r1 r2 r3 (rotation vector, rad)"
                    ));
                    w.line(format!(
                        "{} {} {} {} {} {} {}",
                        m.proto.value,
                        m.mtype.value,
                        m.mattype.value,
                        fmt_real(m.scale.value),
                        fmt_real(m.rotation[0].value),
                        fmt_real(m.rotation[1].value),
                        fmt_real(m.rotation[2].value)
                    ));
                    w.comment("centroid x y z");
                    w.reals(&v3(&m.centroid));
                    MasterBc::fmt_list(&m.bcs, w);
                }
            }
            Genm::File(body) => {
                w.line("FILE");
                match body {
                    FileBody::Deferred { nmst, lines } => {
                        w.comment("nmst: number of masters");
                        w.line(nmst.value.to_string());
                        for l in lines {
                            w.line(
                                l.iter()
                                    .map(|t| t.value.as_str())
                                    .collect::<Vec<_>>()
                                    .join(" "),
                            );
                        }
                    }
                    FileBody::Read(ms) => {
                        w.comment("nmst: number of masters");
                        w.line(ms.len().to_string());
                        for (i, m) in ms.iter().enumerate() {
                            w.comment(format!("master {i}: nslave nnode mtype mattype"));
                            w.ints(&[
                                m.slaves.len() as i64,
                                m.nnode.value,
                                m.mtype.value,
                                m.mattype.value,
                            ]);
                            w.comment("per slave: block, then a master node per corner");
                            for s in &m.slaves {
                                let mut v = vec![s.block.value];
                                v.extend(s.dest.iter().map(|d| d.value));
                                w.ints(&v);
                            }
                            if m.slaves.is_empty() {
                                w.line("");
                            }
                            MasterBc::fmt_list(&m.bcs, w);
                        }
                    }
                }
            }
        }
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "GENM",
    layer: Layer::Base2005,
    about: "generate master blocks (FILE: from existing blocks; LIBRARY: from master prototypes)",
    parse,
    refused: None,
    unparsed: super::Unparsed::ForgetsCounts,
    leftover_help: None,
};

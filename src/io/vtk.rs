//! VTK XML output for ParaView: one set of `.vtu` files per NPLOT event and `.pvd` collections
//! that open the run as one time series.
//!
//! Layout inside the run folder `OUT`:
//! - `OUT/run.pvd`: every part of every event (ParaView shows a multiblock per time step);
//! - `OUT/vtk/{blocks,contacts,masters,planes}.pvd`: one series per part;
//! - `OUT/vtk/<part>_<cycle:09>.vtu`: the files.
//!
//! Parts: `blocks` (VTK_POLYHEDRON cells, type 42, with `faces`/`faceoffsets`; cell fields id,
//! material, shape, master, fixed, velocity, angular_velocity, displacement, size, mass);
//! `contacts` (a VTK_VERTEX per contact point of each real contact; point fields: force on B and
//! its normal and shear parts with magnitudes, overlap, pair and flags); `masters` (a vertex at
//! each master centroid with its motion and contact resultant); `planes` (each boundary plane as
//! the polygon where it cuts the domain box, with unit normal, velocity and contact resultant).
//! ASCII data, numbers written shortest round-trip, so files are bit-identical for identical
//! snapshots.

use super::csv_out::fmt_real;
use super::snapshot::{BodyKind, Snapshot};
use crate::geom::Vec3;
use std::fmt::Write as _;
use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// The parts written at every event, in `run.pvd` part order.
pub const PARTS: [&str; 4] = ["blocks", "contacts", "masters", "planes"];

/// VTK cell type numbers used here.
const VTK_VERTEX: u8 = 1;
const VTK_POLYGON: u8 = 7;
const VTK_POLYHEDRON: u8 = 42;

/// An unstructured grid being assembled in memory before it is written.
struct Grid {
    points: Vec<Vec3>,
    connectivity: Vec<usize>,
    offsets: Vec<usize>,
    types: Vec<u8>,
    /// Polyhedron face stream and end offsets (only for polyhedral grids).
    faces: Option<(Vec<usize>, Vec<usize>)>,
    point_data: Vec<Field>,
    cell_data: Vec<Field>,
}

/// One named data array.
struct Field {
    name: &'static str,
    values: Values,
}

enum Values {
    Int(Vec<i64>),
    Real(Vec<f64>),
    Vector(Vec<Vec3>),
}

impl Grid {
    fn new() -> Self {
        Grid {
            points: Vec::new(),
            connectivity: Vec::new(),
            offsets: Vec::new(),
            types: Vec::new(),
            faces: None,
            point_data: Vec::new(),
            cell_data: Vec::new(),
        }
    }

    fn add_cell(&mut self, kind: u8, ids: impl IntoIterator<Item = usize>) {
        self.connectivity.extend(ids);
        self.offsets.push(self.connectivity.len());
        self.types.push(kind);
    }

    fn write(&self, w: &mut impl Write) -> io::Result<()> {
        let mut s = String::new();
        s.push_str("<?xml version=\"1.0\"?>\n");
        s.push_str(
            "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n",
        );
        s.push_str("  <UnstructuredGrid>\n");
        let _ = writeln!(
            s,
            "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">",
            self.points.len(),
            self.types.len()
        );
        s.push_str("      <Points>\n");
        array_vec(&mut s, "Points", &self.points);
        s.push_str("      </Points>\n");
        s.push_str("      <Cells>\n");
        array_int(
            &mut s,
            "connectivity",
            self.connectivity.iter().map(|&v| v as i64),
        );
        array_int(&mut s, "offsets", self.offsets.iter().map(|&v| v as i64));
        array_typed(
            &mut s,
            "UInt8",
            "types",
            1,
            self.types.iter().map(|v| v.to_string()),
        );
        if let Some((faces, faceoffsets)) = &self.faces {
            array_int(&mut s, "faces", faces.iter().map(|&v| v as i64));
            array_int(&mut s, "faceoffsets", faceoffsets.iter().map(|&v| v as i64));
        }
        s.push_str("      </Cells>\n");
        for (tag, fields) in [
            ("PointData", &self.point_data),
            ("CellData", &self.cell_data),
        ] {
            if fields.is_empty() {
                continue;
            }
            let _ = writeln!(s, "      <{tag}>");
            for f in fields {
                match &f.values {
                    Values::Int(v) => array_int(&mut s, f.name, v.iter().copied()),
                    Values::Real(v) => {
                        array_typed(&mut s, "Float64", f.name, 1, v.iter().map(|&x| fmt_real(x)))
                    }
                    Values::Vector(v) => array_vec(&mut s, f.name, v),
                }
            }
            let _ = writeln!(s, "      </{tag}>");
        }
        s.push_str("    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
        w.write_all(s.as_bytes())
    }
}

fn array_typed(
    s: &mut String,
    ty: &str,
    name: &str,
    ncomp: usize,
    values: impl Iterator<Item = String>,
) {
    // NumberOfComponents only for vectors: VTK defaults to 1, and meshio reshapes a scalar
    // array that states it into a column, which breaks its polyhedron `faces` reading.
    let comps = if ncomp > 1 {
        format!(" NumberOfComponents=\"{ncomp}\"")
    } else {
        String::new()
    };
    let _ = write!(
        s,
        "        <DataArray type=\"{ty}\" Name=\"{name}\"{comps} format=\"ascii\">"
    );
    for (n, v) in values.enumerate() {
        // Line breaks every 9 numbers keep files readable and lines short.
        if n.is_multiple_of(9) {
            s.push_str("\n          ");
        } else {
            s.push(' ');
        }
        s.push_str(&v);
    }
    s.push_str("\n        </DataArray>\n");
}

fn array_int(s: &mut String, name: &str, values: impl Iterator<Item = i64>) {
    array_typed(s, "Int64", name, 1, values.map(|v| v.to_string()));
}

fn array_vec(s: &mut String, name: &str, values: &[Vec3]) {
    array_typed(
        s,
        "Float64",
        name,
        3,
        values.iter().flat_map(|v| [v.x, v.y, v.z]).map(fmt_real),
    );
}

/// The blocks part: one VTK_POLYHEDRON per live block (corners global, faces CCW from outside).
pub fn write_blocks(w: &mut impl Write, s: &Snapshot) -> io::Result<()> {
    let mut g = Grid::new();
    let mut faces = Vec::new();
    let mut faceoffsets = Vec::new();
    for b in &s.blocks {
        let base = g.points.len();
        g.points.extend_from_slice(&b.corners);
        g.add_cell(VTK_POLYHEDRON, base..base + b.corners.len());
        faces.push(b.faces.len());
        for f in &b.faces {
            faces.push(f.len());
            faces.extend(f.iter().map(|&k| base + k));
        }
        faceoffsets.push(faces.len());
    }
    g.faces = Some((faces, faceoffsets));
    let bl = &s.blocks;
    g.cell_data = vec![
        Field {
            name: "id",
            values: Values::Int(bl.iter().map(|b| b.id as i64).collect()),
        },
        Field {
            name: "material",
            values: Values::Int(bl.iter().map(|b| b.material as i64).collect()),
        },
        Field {
            name: "shape",
            values: Values::Int(bl.iter().map(|b| b.shape as i64).collect()),
        },
        Field {
            name: "master",
            values: Values::Int(
                bl.iter()
                    .map(|b| b.master.map_or(-1, |m| m as i64))
                    .collect(),
            ),
        },
        Field {
            name: "fixed",
            values: Values::Int(bl.iter().map(|b| b.fixed as i64).collect()),
        },
        Field {
            name: "velocity",
            values: Values::Vector(bl.iter().map(|b| b.velocity).collect()),
        },
        Field {
            name: "angular_velocity",
            values: Values::Vector(bl.iter().map(|b| b.angular_velocity).collect()),
        },
        Field {
            name: "displacement",
            values: Values::Vector(bl.iter().map(|b| b.displacement).collect()),
        },
        Field {
            name: "size",
            values: Values::Real(bl.iter().map(|b| b.size).collect()),
        },
        Field {
            name: "mass",
            values: Values::Real(bl.iter().map(|b| b.mass).collect()),
        },
    ];
    g.write(w)
}

/// The contacts part: a vertex per contact point of every real contact, with the force on B
/// (Fnc·n − Fsc, outputs.md (the original's files)), its normal part Fnc·n and shear part −Fsc, their magnitudes, the
/// point's overlap, and the pair (A, B, flags, slipped) as point data.
pub fn write_contacts(w: &mut impl Write, s: &Snapshot) -> io::Result<()> {
    let mut g = Grid::new();
    let mut force = Vec::new();
    let mut normal = Vec::new();
    let mut shear = Vec::new();
    let mut overlap = Vec::new();
    let (mut contact, mut a, mut b, mut af, mut bf, mut slipped) = (
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
    );
    for (ci, c) in s.contacts.iter().enumerate().filter(|(_, c)| c.real) {
        for (k, p) in c.points.iter().enumerate() {
            let id = g.points.len();
            g.points.push(p.point);
            g.add_cell(VTK_VERTEX, [id]);
            force.push(c.force_on_b(k));
            normal.push(c.normal_force_vector(k));
            shear.push(c.shear_force_vector(k));
            overlap.push(p.overlap);
            contact.push(ci as i64);
            a.push(c.a as i64);
            b.push(c.b as i64);
            af.push(c.a_kind.flag() as i64);
            bf.push(c.b_kind.flag() as i64);
            slipped.push(c.slipped as i64);
        }
    }
    let mag = |v: &[Vec3]| Values::Real(v.iter().map(|x| x.norm()).collect());
    g.point_data = vec![
        Field {
            name: "force",
            values: mag(&force),
        },
        Field {
            name: "normal_force",
            values: mag(&normal),
        },
        Field {
            name: "shear_force",
            values: mag(&shear),
        },
        Field {
            name: "force_vector",
            values: Values::Vector(force),
        },
        Field {
            name: "normal_force_vector",
            values: Values::Vector(normal),
        },
        Field {
            name: "shear_force_vector",
            values: Values::Vector(shear),
        },
        Field {
            name: "overlap",
            values: Values::Real(overlap),
        },
        Field {
            name: "contact",
            values: Values::Int(contact),
        },
        Field {
            name: "a",
            values: Values::Int(a),
        },
        Field {
            name: "b",
            values: Values::Int(b),
        },
        Field {
            name: "a_flag",
            values: Values::Int(af),
        },
        Field {
            name: "b_flag",
            values: Values::Int(bf),
        },
        Field {
            name: "slipped",
            values: Values::Int(slipped),
        },
    ];
    g.write(w)
}

/// The masters part: a vertex at each master centroid with its motion, piece count and the
/// resultant contact force and moment (about the centroid) on its pieces.
pub fn write_masters(w: &mut impl Write, s: &Snapshot) -> io::Result<()> {
    let mut g = Grid::new();
    let (mut f, mut m) = (Vec::new(), Vec::new());
    for (k, ms) in s.masters.iter().enumerate() {
        g.points.push(ms.centroid);
        g.add_cell(VTK_VERTEX, [k]);
        let (fr, mr) = s.master_resultant(ms);
        f.push(fr);
        m.push(mr);
    }
    let ma = &s.masters;
    g.point_data = vec![
        Field {
            name: "id",
            values: Values::Int(ma.iter().map(|x| x.id as i64).collect()),
        },
        Field {
            name: "material",
            values: Values::Int(ma.iter().map(|x| x.material as i64).collect()),
        },
        Field {
            name: "pieces",
            values: Values::Int(ma.iter().map(|x| x.pieces.len() as i64).collect()),
        },
        Field {
            name: "velocity",
            values: Values::Vector(ma.iter().map(|x| x.velocity).collect()),
        },
        Field {
            name: "angular_velocity",
            values: Values::Vector(ma.iter().map(|x| x.angular_velocity).collect()),
        },
        Field {
            name: "displacement",
            values: Values::Vector(ma.iter().map(|x| x.displacement).collect()),
        },
        Field {
            name: "contact_force",
            values: Values::Vector(f),
        },
        Field {
            name: "contact_moment",
            values: Values::Vector(m),
        },
    ];
    g.write(w)
}

/// The planes part: each boundary plane as the convex polygon where it cuts the domain box
/// (see [`plane_polygon`]), with cell data id, material, unit normal, velocity and the
/// resultant contact force on the plane.
pub fn write_planes(w: &mut impl Write, s: &Snapshot) -> io::Result<()> {
    let mut g = Grid::new();
    let mut normal = Vec::new();
    let mut force = Vec::new();
    for p in &s.planes {
        let poly = plane_polygon(p.point, p.normal, s.domain_min, s.domain_max);
        let base = g.points.len();
        g.points.extend_from_slice(&poly);
        g.add_cell(VTK_POLYGON, base..base + poly.len());
        normal.push(unit(p.normal));
        force.push(s.contact_resultant(p.id, BodyKind::Wall, p.point).0);
    }
    let pl = &s.planes;
    g.cell_data = vec![
        Field {
            name: "id",
            values: Values::Int(pl.iter().map(|x| x.id as i64).collect()),
        },
        Field {
            name: "material",
            values: Values::Int(pl.iter().map(|x| x.material as i64).collect()),
        },
        Field {
            name: "normal",
            values: Values::Vector(normal),
        },
        Field {
            name: "velocity",
            values: Values::Vector(pl.iter().map(|x| x.velocity).collect()),
        },
        Field {
            name: "contact_force",
            values: Values::Vector(force),
        },
    ];
    g.write(w)
}

fn unit(v: Vec3) -> Vec3 {
    let n = v.norm();
    if n > 0.0 { v / n } else { Vec3::z() }
}

/// The polygon where the plane through `point` with normal `normal` cuts the box
/// [`lo`, `hi`], corners counter-clockwise about the normal. When the plane misses the box (or
/// only touches an edge or corner), a square of side equal to the box diagonal centred on the
/// foot of the box centre on the plane stands in, so every plane stays visible.
pub fn plane_polygon(point: Vec3, normal: Vec3, lo: Vec3, hi: Vec3) -> Vec<Vec3> {
    let n = unit(normal);
    let d = n.dot(&point);
    let corner = |i: usize| {
        Vec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        )
    };
    let diag = (hi - lo).norm();
    let tol = 1e-12 * diag.max(1.0);
    let mut pts: Vec<Vec3> = Vec::new();
    for i in 0..8 {
        for bit in [1usize, 2, 4] {
            let j = i | bit;
            if j == i {
                continue;
            }
            let (p, q) = (corner(i), corner(j));
            let (sp, sq) = (n.dot(&p) - d, n.dot(&q) - d);
            let cut = if sp.abs() <= tol {
                Some(p)
            } else if sq.abs() <= tol {
                Some(q)
            } else if (sp < 0.0) != (sq < 0.0) {
                Some(p + (q - p) * (sp / (sp - sq)))
            } else {
                None
            };
            if let Some(c) = cut
                && !pts.iter().any(|x| (x - c).norm() <= tol)
            {
                pts.push(c);
            }
        }
    }
    // An in-plane frame (u, v, n).
    let helper = if n.x.abs() < 0.9 {
        Vec3::x()
    } else {
        Vec3::y()
    };
    let u = n.cross(&helper).normalize();
    let v = n.cross(&u);
    if pts.len() < 3 {
        let centre = (lo + hi) / 2.0;
        let foot = centre - n * (n.dot(&centre) - d);
        let h = diag.max(1.0) / 2.0;
        return vec![
            foot + (-u - v) * h,
            foot + (u - v) * h,
            foot + (u + v) * h,
            foot + (-u + v) * h,
        ];
    }
    let c = pts.iter().fold(Vec3::zeros(), |s, p| s + p) / pts.len() as f64;
    pts.sort_by(|p, q| {
        let ap = (p - c).dot(&v).atan2((p - c).dot(&u));
        let aq = (q - c).dot(&v).atan2((q - c).dot(&u));
        ap.total_cmp(&aq)
    });
    pts
}

/// One event of a series.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event {
    /// Cumulative cycle.
    pub cycle: u64,
    /// Simulated time (the `.pvd` timestep).
    pub time: f64,
}

/// The VTK series of one run folder: writes the parts at each event and keeps the `.pvd`
/// collections up to date: a new last event is appended (its entries and the closing tags in
/// one write); anything else, and a resume, rewrites them whole through a temporary file and a
/// rename.
pub struct VtkSeries {
    out: PathBuf,
    events: Vec<Event>,
}

impl VtkSeries {
    /// A new, empty series in run folder `out` (creates `out/vtk`).
    pub fn create(out: &Path) -> io::Result<Self> {
        fs::create_dir_all(out.join("vtk"))?;
        let s = VtkSeries {
            out: out.to_path_buf(),
            events: Vec::new(),
        };
        s.write_collections()?;
        Ok(s)
    }

    /// Reopens the series of `out` for a restart at cycle `upto`: keeps the events of
    /// `out/vtk/blocks.pvd` with cycle ≤ `upto`, deletes the files of later ones and rewrites
    /// the collections. A missing collection starts an empty series.
    pub fn resume(out: &Path, upto: u64) -> io::Result<Self> {
        let path = out.join("vtk").join("blocks.pvd");
        let events = match fs::read_to_string(&path) {
            Ok(text) => parse_pvd(&text).map_err(|e| {
                io::Error::new(
                    io::ErrorKind::InvalidData,
                    format!("{}: {e}", path.display()),
                )
            })?,
            Err(e) if e.kind() == io::ErrorKind::NotFound => Vec::new(),
            Err(e) => return Err(e),
        };
        fs::create_dir_all(out.join("vtk"))?;
        let mut s = VtkSeries {
            out: out.to_path_buf(),
            events: Vec::new(),
        };
        for e in events {
            if e.cycle <= upto {
                s.events.push(e);
            } else {
                for part in PARTS {
                    let _ = fs::remove_file(s.out.join(file_name(part, e.cycle)));
                }
            }
        }
        s.write_collections()?;
        Ok(s)
    }

    /// Events written so far.
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// Writes every part of `snap` and adds the event to the collections. An event at a cycle
    /// already in the series replaces it.
    pub fn write(&mut self, snap: &Snapshot) -> io::Result<()> {
        type Writer = fn(&mut io::BufWriter<fs::File>, &Snapshot) -> io::Result<()>;
        let writers: [Writer; 4] = [write_blocks, write_contacts, write_masters, write_planes];
        for (part, wr) in PARTS.iter().zip(writers) {
            let path = self.out.join(file_name(part, snap.cycle));
            let mut f = io::BufWriter::new(fs::File::create(&path)?);
            wr(&mut f, snap)?;
            f.flush()?;
        }
        let ev = Event {
            cycle: snap.cycle,
            time: snap.time,
        };
        if self.events.last().is_some_and(|l| l.cycle < ev.cycle) || self.events.is_empty() {
            // The usual case, a later event: appended to each collection, not rewritten (a
            // rewrite costs as much as the series is long, so plots would slow down).
            self.events.push(ev);
            if self.append_collections(ev).is_ok() {
                return Ok(());
            }
            return self.write_collections();
        }
        self.events.retain(|e| e.cycle != snap.cycle);
        self.events.push(ev);
        self.events.sort_by_key(|e| e.cycle);
        self.write_collections()
    }

    /// Adds event `e` to the end of every collection: the closing tags are overwritten by the
    /// new entries and written again after them. Fails (and the caller rewrites the whole
    /// collections) when a file does not end with the closing tags.
    fn append_collections(&self, e: Event) -> io::Result<()> {
        let mut targets: Vec<(PathBuf, String)> = PARTS
            .iter()
            .map(|part| {
                (
                    self.out.join("vtk").join(format!("{part}.pvd")),
                    dataset(e.time, 0, part, &format!("{part}_{:09}.vtu", e.cycle)),
                )
            })
            .collect();
        let all: String = PARTS
            .iter()
            .enumerate()
            .map(|(k, part)| dataset(e.time, k, part, &file_name(part, e.cycle)))
            .collect();
        targets.push((self.out.join("run.pvd"), all));
        for (path, body) in targets {
            append_before_footer(&path, &body)?;
        }
        Ok(())
    }

    fn write_collections(&self) -> io::Result<()> {
        for part in PARTS {
            let body: Vec<String> = self
                .events
                .iter()
                .map(|e| dataset(e.time, 0, part, &format!("{part}_{:09}.vtu", e.cycle)))
                .collect();
            write_atomic(
                &self.out.join("vtk").join(format!("{part}.pvd")),
                &collection(&body),
            )?;
        }
        let mut body = Vec::new();
        for e in &self.events {
            for (k, part) in PARTS.iter().enumerate() {
                body.push(dataset(e.time, k, part, &file_name(part, e.cycle)));
            }
        }
        write_atomic(&self.out.join("run.pvd"), &collection(&body))
    }
}

/// Path of a part's file relative to the run folder.
fn file_name(part: &str, cycle: u64) -> String {
    format!("vtk/{part}_{cycle:09}.vtu")
}

fn dataset(time: f64, part: usize, name: &str, file: &str) -> String {
    format!(
        "    <DataSet timestep=\"{}\" group=\"\" part=\"{part}\" name=\"{name}\" file=\"{file}\"/>\n",
        fmt_real(time)
    )
}

/// The closing tags of a collection.
const FOOTER: &str = "  </Collection>\n</VTKFile>\n";

/// Writes `body` and the footer over the footer at the end of `path`, in one write.
fn append_before_footer(path: &Path, body: &str) -> io::Result<()> {
    use std::io::{Read, Seek, SeekFrom};
    let mut f = fs::OpenOptions::new().read(true).write(true).open(path)?;
    let len = f.metadata()?.len();
    let flen = FOOTER.len() as u64;
    let mut tail = vec![0u8; FOOTER.len()];
    if len < flen {
        return Err(io::Error::new(
            io::ErrorKind::InvalidData,
            "collection too short",
        ));
    }
    f.seek(SeekFrom::Start(len - flen))?;
    f.read_exact(&mut tail)?;
    if tail != FOOTER.as_bytes() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidData,
            "no closing tags",
        ));
    }
    f.seek(SeekFrom::Start(len - flen))?;
    f.write_all(format!("{body}{FOOTER}").as_bytes())
}

fn collection(body: &[String]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for line in body {
        s.push_str(line);
    }
    s.push_str(FOOTER);
    s
}

fn write_atomic(path: &Path, text: &str) -> io::Result<()> {
    let tmp = path.with_extension("pvd.tmp");
    fs::write(&tmp, text)?;
    fs::rename(&tmp, path)
}

/// Reads the events of a collection written by [`VtkSeries`] (timestep and the cycle in the
/// file name `<part>_<cycle>.vtu`).
fn parse_pvd(text: &str) -> Result<Vec<Event>, String> {
    let mut out = Vec::new();
    for (ln, line) in text.lines().enumerate() {
        let line = line.trim();
        if !line.starts_with("<DataSet") {
            continue;
        }
        let attr = |key: &str| -> Result<&str, String> {
            let pat = format!("{key}=\"");
            let start = line.find(&pat).ok_or_else(|| {
                format!("line {}: expected attribute {key}, found `{line}`", ln + 1)
            })? + pat.len();
            let len = line[start..]
                .find('"')
                .ok_or_else(|| format!("line {}: unterminated attribute {key}", ln + 1))?;
            Ok(&line[start..start + len])
        };
        let time: f64 = attr("timestep")?
            .parse()
            .map_err(|_| format!("line {}: expected a number for timestep", ln + 1))?;
        let file = attr("file")?;
        let cycle = file
            .rsplit('_')
            .next()
            .and_then(|t| t.strip_suffix(".vtu"))
            .and_then(|t| t.parse::<u64>().ok())
            .ok_or_else(|| {
                format!(
                    "line {}: expected a file <part>_<cycle>.vtu, found `{file}`",
                    ln + 1
                )
            })?;
        out.push(Event { cycle, time });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::snapshot::fixture::two_cubes;

    /// A horizontal plane through the unit box cuts it in the full square (4 corners, CCW
    /// about +z); an oblique plane through the centre normal to (1,1,1) gives the regular hexagon.
    #[test]
    fn plane_polygon_cuts_the_box() {
        let (lo, hi) = (Vec3::zeros(), Vec3::new(1.0, 1.0, 1.0));
        let sq = plane_polygon(Vec3::new(0.3, 0.3, 0.25), Vec3::new(0.0, 0.0, 3.0), lo, hi);
        assert_eq!(sq.len(), 4);
        assert!(sq.iter().all(|p| (p.z - 0.25).abs() < 1e-15));
        let area: f64 = (0..4).map(|k| sq[k].cross(&sq[(k + 1) % 4]).z / 2.0).sum();
        assert!(
            (area - 1.0).abs() < 1e-12,
            "CCW about +z with area 1, got {area}"
        );
        let hex = plane_polygon(Vec3::new(0.5, 0.5, 0.5), Vec3::new(1.0, 1.0, 1.0), lo, hi);
        assert_eq!(hex.len(), 6);
        // Floor plane on the box face: the face itself.
        assert_eq!(plane_polygon(Vec3::zeros(), Vec3::z(), lo, hi).len(), 4);
        // A plane outside the box still gets a stand-in square.
        assert_eq!(
            plane_polygon(Vec3::new(0.0, 0.0, 5.0), Vec3::z(), lo, hi).len(),
            4
        );
    }

    /// The blocks file holds one polyhedron per block: 16 points, 2 cells, faces stream
    /// 2 × (1 + 6 × 5) long.
    #[test]
    fn blocks_file_counts() {
        let s = two_cubes();
        let mut buf = Vec::new();
        write_blocks(&mut buf, &s).unwrap();
        let text = String::from_utf8(buf).unwrap();
        assert!(text.contains("NumberOfPoints=\"16\" NumberOfCells=\"2\""));
        let faces = text.split("Name=\"faces\"").nth(1).unwrap();
        let faces = faces.split("</DataArray>").next().unwrap();
        let n = faces.split('>').nth(1).unwrap().split_whitespace().count();
        assert_eq!(n, 62);
    }

    /// Resume keeps the events up to the restart cycle and drops later files.
    #[test]
    fn series_appends_without_rewriting() {
        use std::os::unix::fs::MetadataExt;
        let dir = tempfile::tempdir().unwrap();
        let mut s = two_cubes();
        let mut series = VtkSeries::create(dir.path()).unwrap();
        let inode = || fs::metadata(dir.path().join("run.pvd")).unwrap().ino();
        let first = inode();
        for c in [10, 20, 30] {
            s.cycle = c;
            s.time = c as f64 * 1e-4;
            series.write(&s).unwrap();
        }
        // Appended in place (a rewrite goes through a new file and a rename).
        assert_eq!(inode(), first);
        let appended = fs::read_to_string(dir.path().join("run.pvd")).unwrap();
        let blocks = fs::read_to_string(dir.path().join("vtk/blocks.pvd")).unwrap();
        series.write_collections().unwrap();
        assert_eq!(
            fs::read_to_string(dir.path().join("run.pvd")).unwrap(),
            appended
        );
        assert_eq!(
            fs::read_to_string(dir.path().join("vtk/blocks.pvd")).unwrap(),
            blocks
        );
        assert_eq!(appended.matches("<DataSet").count(), 12);
    }

    #[test]
    fn series_resume_truncates() {
        let dir = tempfile::tempdir().unwrap();
        let mut s = two_cubes();
        let mut series = VtkSeries::create(dir.path()).unwrap();
        for c in [10, 20, 30] {
            s.cycle = c;
            s.time = c as f64 * 1e-4;
            series.write(&s).unwrap();
        }
        assert_eq!(series.events().len(), 3);
        let again = VtkSeries::resume(dir.path(), 20).unwrap();
        assert_eq!(
            again.events().iter().map(|e| e.cycle).collect::<Vec<_>>(),
            vec![10, 20]
        );
        assert!(!dir.path().join("vtk/blocks_000000030.vtu").exists());
        assert!(dir.path().join("vtk/blocks_000000020.vtu").exists());
        let pvd = fs::read_to_string(dir.path().join("run.pvd")).unwrap();
        assert_eq!(pvd.matches("<DataSet").count(), 8);
    }

    /// A model with nothing in it (before GENB, or no contact yet) still writes every part as
    /// a valid empty grid (VTK 9.5 reads it as 0 points, 0 cells).
    #[test]
    fn empty_parts_are_valid_grids() {
        let s = Snapshot::empty();
        type W = fn(&mut Vec<u8>, &Snapshot) -> io::Result<()>;
        let writers: [W; 4] = [write_blocks, write_contacts, write_masters, write_planes];
        for wr in writers {
            let mut buf = Vec::new();
            wr(&mut buf, &s).unwrap();
            let text = String::from_utf8(buf).unwrap();
            assert!(text.contains("NumberOfPoints=\"0\" NumberOfCells=\"0\""));
            assert!(text.ends_with("</VTKFile>\n"));
        }
    }
}

//! Library files in the original program's layout (shapes.md §1): particle prototypes and
//! master prototypes, read with the original's free-format rules and written so the original
//! program reads them back.
//!
//! Layout, one token group after another (whitespace, including newlines, separates values):
//!
//! ```text
//! NPTLIB NMTLIB                         (rest of line discarded)
//! per particle prototype:
//!   caption line (free text, one line)
//!   ncp nfacep nedgep
//!   ncp × (x y z)                       relative to the prototype centroid, at scale 1
//!   nfacep × (count corner…)            counter-clockwise seen from outside
//!   ncp × (count neighbour…)
//!   farest                              (rest of line discarded)
//! per master prototype:
//!   caption line
//!   nslave nnode                        (rest of line discarded)
//!   per slave: nc nface slavetype; nc × (x y z) relative to the master centroid; faces;
//!              neighbours; farest; nc destination entries; slave centroid x y z
//! ```
//!
//! A line with `/` in column 1 is a comment where the original skips comments: before the
//! header, each caption, each prototype's data group and each master's `nslave nnode` line.
//! Derived topology is checked as the original checks it: the edge count (edges numbered by
//! first appearance over the faces' cyclic corner pairs) must equal `nedgep`, and each corner's
//! face count must equal its neighbour count. We also reject what the original would silently
//! mis-handle: indices out of range, neighbours not joined by an edge, faces seen clockwise from
//! outside, and non-integer values in integer fields (the original's `%d` would read `1.5` as
//! `1` and leave `.5` for the next field).

use crate::geom::{Polyhedron, Vec3};
use std::fmt::Write as _;
use std::path::Path;

/// A library-file error: where (file, line, column; 1-based) and what was expected or wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}:{col}: {msg}")]
pub struct LibraryError {
    /// File name as given.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub col: usize,
    /// What was expected and what was found.
    pub msg: String,
}

/// One particle prototype (shapes.md §1). `shape.neighbours` holds the neighbour lists as read.
#[derive(Clone, Debug, PartialEq)]
pub struct ParticlePrototype {
    /// The caption line (free text).
    pub caption: String,
    /// Corners (centroidal, scale 1), faces, edges and neighbours.
    pub shape: Polyhedron,
    /// Distance from the centroid to the farthest corner at scale 1, as stored in the file.
    pub farest: f64,
}

impl ParticlePrototype {
    /// Builds a prototype from a polyhedron: corners are shifted so the centroid is the origin,
    /// faces of more than [`MAX_FACE_CORNERS`] corners are split into coplanar pieces, neighbour
    /// lists are put in cyclic order around each corner, and `farest` is computed.
    pub fn from_polyhedron(caption: &str, shape: &Polyhedron) -> Self {
        let c = crate::geom::mass::mass_properties(shape).centroid;
        let corners: Vec<Vec3> = shape.corners.iter().map(|p| p - c).collect();
        let faces = split_faces(&shape.faces, MAX_FACE_CORNERS);
        let mut p = Polyhedron::from_faces(corners, faces);
        let nb = cyclic_neighbours(&p);
        p.set_neighbours(nb);
        let farest = p.farthest_corner();
        ParticlePrototype {
            caption: caption.replace(['\n', '\r'], " "),
            shape: p,
            farest,
        }
    }
}

/// Most corners per face in the prototypes we write. Two convex faces in contact give at most
/// as many contact points as their corner counts added, and the original has room for 20
/// (unchecked; engine.md §4.6), so faces of at most 10 corners are safe.
pub const MAX_FACE_CORNERS: usize = 10;

/// Splits every face of more than `max` corners (≥ 3) into a fan of convex, coplanar pieces
/// of at most `max` corners, each keeping the face's counter-clockwise order.
pub fn split_faces(faces: &[Vec<usize>], max: usize) -> Vec<Vec<usize>> {
    let max = max.max(3);
    let mut out = Vec::with_capacity(faces.len());
    for f in faces {
        if f.len() <= max {
            out.push(f.clone());
            continue;
        }
        let mut start = 1;
        while start < f.len() - 1 {
            let end = (start + max - 2).min(f.len() - 1);
            let mut piece = vec![f[0]];
            piece.extend_from_slice(&f[start..=end]);
            out.push(piece);
            start = end;
        }
    }
    out
}

/// One slave of a master prototype (shapes.md §1).
#[derive(Clone, Debug, PartialEq)]
pub struct MasterSlave {
    /// The slave's particle type (index of a particle prototype for rigid slaves).
    pub slave_type: i64,
    /// Corners relative to the **master** centroid, faces and neighbours as read.
    pub shape: Polyhedron,
    /// Stored `farest`.
    pub farest: f64,
    /// One destination entry (master node number) per corner.
    pub destinations: Vec<i64>,
    /// Slave centroid relative to the master centroid.
    pub centroid: Vec3,
}

/// One master prototype (shapes.md §1).
#[derive(Clone, Debug, PartialEq)]
pub struct MasterPrototype {
    /// Caption line.
    pub caption: String,
    /// Number of master nodes.
    pub nnode: usize,
    /// The slaves.
    pub slaves: Vec<MasterSlave>,
}

/// A whole library file.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Library {
    /// Particle prototypes, indexed by a block's `nbtype`.
    pub particles: Vec<ParticlePrototype>,
    /// Master prototypes, indexed by GENM LIBRARY's `proto`.
    pub masters: Vec<MasterPrototype>,
}

impl Library {
    /// Reads a library file.
    pub fn read(path: &Path) -> Result<Library, LibraryError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| LibraryError {
            file: name.clone(),
            line: 0,
            col: 0,
            msg: format!("cannot read the library file: {e}"),
        })?;
        Library::parse(&name, &text)
    }

    /// Parses library text; `file` names it in errors.
    pub fn parse(file: &str, text: &str) -> Result<Library, LibraryError> {
        let mut r = Reader::new(file, text);
        r.skip_comments();
        let nptlib = r.usize_field("NPTLIB (number of particle prototypes)")?;
        let nmtlib = r.usize_field("NMTLIB (number of master prototypes)")?;
        r.discard_line();
        let mut lib = Library::default();
        for k in 0..nptlib {
            r.skip_comments();
            let caption = r.caption(&format!("the caption of particle prototype {k}"))?;
            r.skip_comments();
            let (lc, cc) = r.here();
            let ncp = r.usize_field("ncp (corner count)")?;
            let nfacep = r.usize_field("nfacep (face count)")?;
            let nedgep = r.usize_field("nedgep (edge count)")?;
            let (shape, face_pos) = r.topology(ncp, nfacep, k)?;
            let farest = r.f64_field("farest (distance to the farthest corner)")?;
            r.discard_line();
            check_topology(&r, &shape, Some(nedgep), &face_pos, (lc, cc), k)?;
            lib.particles.push(ParticlePrototype {
                caption,
                shape,
                farest,
            });
        }
        for m in 0..nmtlib {
            r.skip_comments();
            let caption = r.caption(&format!("the caption of master prototype {m}"))?;
            r.skip_comments();
            let at = r.here();
            let nslave = r.usize_field("nslave (slave count)")?;
            r.room(nslave, 12, &format!("master prototype {m}: nslave"), at)?;
            let nnode = r.usize_field("nnode (master node count)")?;
            r.discard_line();
            r.skip_comments();
            let mut slaves = Vec::with_capacity(nslave);
            for s in 0..nslave {
                let (lc, cc) = r.here();
                let nc = r.usize_field("nc (slave corner count)")?;
                let nface = r.usize_field("nface (slave face count)")?;
                let slave_type = r.i64_field("slavetype")?;
                let (shape, face_pos) = r.topology(nc, nface, s)?;
                let farest = r.f64_field("farest")?;
                let mut destinations = Vec::with_capacity(nc);
                for _ in 0..nc {
                    destinations.push(r.i64_field("a destination entry (master node number)")?);
                }
                let centroid = r.vec3("the slave centroid")?;
                check_topology(&r, &shape, None, &face_pos, (lc, cc), s)?;
                slaves.push(MasterSlave {
                    slave_type,
                    shape,
                    farest,
                    destinations,
                    centroid,
                });
            }
            r.discard_line();
            lib.masters.push(MasterPrototype {
                caption,
                nnode,
                slaves,
            });
        }
        Ok(lib)
    }

    /// Writes the library in the original's layout (one value group per line; numbers in the
    /// shortest form that reads back exactly).
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "{} {}", self.particles.len(), self.masters.len());
        for p in &self.particles {
            let _ = writeln!(s, "{}", safe_caption(&p.caption));
            let _ = writeln!(
                s,
                "{} {} {}",
                p.shape.corners.len(),
                p.shape.faces.len(),
                p.shape.edges.len()
            );
            write_topology(&mut s, &p.shape);
            let _ = writeln!(s, "{}", fmt_f(p.farest));
        }
        for m in &self.masters {
            let _ = writeln!(s, "{}", safe_caption(&m.caption));
            let _ = writeln!(s, "{} {}", m.slaves.len(), m.nnode);
            for sl in &m.slaves {
                let _ = writeln!(
                    s,
                    "{} {} {}",
                    sl.shape.corners.len(),
                    sl.shape.faces.len(),
                    sl.slave_type
                );
                write_topology(&mut s, &sl.shape);
                let _ = writeln!(s, "{}", fmt_f(sl.farest));
                let d: Vec<String> = sl.destinations.iter().map(|d| d.to_string()).collect();
                let _ = writeln!(s, "{}", d.join(" "));
                let c = sl.centroid;
                let _ = writeln!(s, "{} {} {}", fmt_f(c.x), fmt_f(c.y), fmt_f(c.z));
            }
        }
        s
    }

    /// Writes the library file.
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        std::fs::write(path, self.to_text())
    }
}

fn fmt_f(v: f64) -> String {
    // Shortest text that reads back to the same f64 (never exponent notation, which the
    // original's %lf would also accept).
    let v = if v == 0.0 { 0.0 } else { v };
    format!("{v}")
}

/// A caption the original reads back as one caption: one line, not empty, not starting with
/// `/` (which its comment skip would throw away).
fn safe_caption(c: &str) -> String {
    let c = c.replace(['\n', '\r'], " ");
    let t = c.trim_start();
    if t.is_empty() {
        "prototype".to_string()
    } else if t.starts_with('/') {
        format!("caption {t}")
    } else {
        c
    }
}

fn write_topology(s: &mut String, p: &Polyhedron) {
    for c in &p.corners {
        let _ = writeln!(s, "{} {} {}", fmt_f(c.x), fmt_f(c.y), fmt_f(c.z));
    }
    for f in &p.faces {
        let ids: Vec<String> = f.iter().map(|i| i.to_string()).collect();
        let _ = writeln!(s, "{} {}", f.len(), ids.join(" "));
    }
    for n in &p.neighbours {
        let ids: Vec<String> = n.iter().map(|i| i.to_string()).collect();
        let _ = writeln!(s, "{} {}", n.len(), ids.join(" "));
    }
}

/// Each corner's neighbours in cyclic order around it (walking the faces that meet there).
/// Falls back to the edge order if the faces do not close a fan around the corner.
pub fn cyclic_neighbours(p: &Polyhedron) -> Vec<Vec<usize>> {
    let n = p.corners.len();
    // For each corner v: map "previous corner in a face" -> "next corner in that face".
    let mut fans: Vec<Vec<(usize, usize)>> = vec![Vec::new(); n];
    for f in &p.faces {
        let m = f.len();
        for k in 0..m {
            let v = f[k];
            let prev = f[(k + m - 1) % m];
            let next = f[(k + 1) % m];
            fans[v].push((prev, next));
        }
    }
    (0..n)
        .map(|v| {
            let fan = &fans[v];
            if fan.is_empty() {
                return p.neighbours[v].clone();
            }
            let mut order = vec![fan[0].1];
            let mut cur = fan[0].1;
            for _ in 1..fan.len() {
                // The face across edge (v, cur) has cur as its previous corner of v.
                match fan.iter().find(|(pr, _)| *pr == cur) {
                    Some(&(_, nx)) => {
                        order.push(nx);
                        cur = nx;
                    }
                    None => return p.neighbours[v].clone(),
                }
            }
            let mut sorted = order.clone();
            sorted.sort_unstable();
            let mut expect = p.neighbours[v].clone();
            expect.sort_unstable();
            if sorted == expect {
                order
            } else {
                p.neighbours[v].clone()
            }
        })
        .collect()
}

/// Position of one face record, for errors.
type Pos = (usize, usize);

fn check_topology(
    r: &Reader,
    shape: &Polyhedron,
    nedgep: Option<usize>,
    face_pos: &[Pos],
    start: Pos,
    k: usize,
) -> Result<(), LibraryError> {
    if let Some(ne) = nedgep
        && shape.edges.len() != ne
    {
        return Err(r.err_at(
            start,
            format!(
                "prototype {k}: nedgep is {ne} but the faces define {} edges \
                 (numbered by first appearance over each face's cyclic corner pairs)",
                shape.edges.len()
            ),
        ));
    }
    if let Some(e) = shape.edge_faces.iter().position(|f| f[1] == usize::MAX) {
        let [a, b] = shape.edges[e];
        return Err(r.err_at(
            start,
            format!("prototype {k}: edge {a}-{b} belongs to only one face (the surface is open)"),
        ));
    }
    let derived = Polyhedron::from_faces(shape.corners.clone(), shape.faces.clone());
    for (c, listed) in shape.neighbours.iter().enumerate() {
        let nfaces = shape.faces.iter().filter(|f| f.contains(&c)).count();
        if nfaces != listed.len() {
            return Err(r.err_at(
                start,
                format!(
                    "prototype {k}: corner {c} lies on {nfaces} faces but lists {} neighbours \
                     (the counts must be equal)",
                    listed.len()
                ),
            ));
        }
        for &nb in listed {
            if !derived.neighbours[c].contains(&nb) {
                return Err(r.err_at(
                    start,
                    format!(
                        "prototype {k}: corner {c} lists neighbour {nb}, but no edge joins them"
                    ),
                ));
            }
        }
    }
    // Faces counter-clockwise seen from outside: Newell normal points away from the centre.
    let centre =
        shape.corners.iter().fold(Vec3::zeros(), |s, c| s + c) / shape.corners.len() as f64;
    for (fi, f) in shape.faces.iter().enumerate() {
        let mut nrm = Vec3::zeros();
        let mut fc = Vec3::zeros();
        for i in 0..f.len() {
            let a = shape.corners[f[i]];
            let b = shape.corners[f[(i + 1) % f.len()]];
            nrm += a.cross(&b);
            fc += a;
        }
        fc /= f.len() as f64;
        if nrm.dot(&(fc - centre)) <= 0.0 {
            return Err(r.err_at(
                face_pos[fi],
                format!(
                    "prototype {k}: face {fi} is clockwise seen from outside (or degenerate); \
                     faces must be counter-clockwise seen from outside"
                ),
            ));
        }
    }
    // Convex, planar faces, distinct corners, not too small (geom::validity).
    if let Some(why) = crate::geom::validity::shape_defect(&shape.corners, &shape.faces) {
        return Err(r.err_at(start, format!("prototype {k}: {why}")));
    }
    Ok(())
}

/// The original's reading discipline over a text: tokens across lines, tail discards, and the
/// column-1 `/` comment skip.
struct Reader<'a> {
    file: &'a str,
    lines: Vec<&'a str>,
    /// Bytes from the start of each line to the end of the text.
    suffix: Vec<usize>,
    line: usize,
    col: usize, // byte offset in the current line
}

impl<'a> Reader<'a> {
    fn new(file: &'a str, text: &'a str) -> Self {
        let lines: Vec<&str> = text.lines().collect();
        let mut suffix = vec![0; lines.len() + 1];
        for i in (0..lines.len()).rev() {
            suffix[i] = suffix[i + 1] + lines[i].len() + 1;
        }
        Reader {
            file,
            lines,
            suffix,
            line: 0,
            col: 0,
        }
    }

    /// Checks that `count` groups of at least `per` values each can still be in the file (a
    /// value takes at least two bytes with its separator) before anything is allocated for
    /// them: a count such as 99999999999 is an error, not an allocation failure.
    fn room(&self, count: usize, per: usize, what: &str, pos: Pos) -> Result<(), LibraryError> {
        let left = self
            .suffix
            .get(self.line)
            .map_or(0, |&b| b.saturating_sub(self.col));
        let most = left / 2;
        if count.saturating_mul(per) > most {
            return Err(self.err_at(
                pos,
                format!(
                    "{what} is {count}, but the rest of the file holds at most {most} values                      ({per} per item needed)"
                ),
            ));
        }
        Ok(())
    }

    fn here(&mut self) -> Pos {
        self.skip_ws();
        (self.line + 1, self.col + 1)
    }

    fn err_at(&self, pos: Pos, msg: String) -> LibraryError {
        LibraryError {
            file: self.file.to_string(),
            line: pos.0,
            col: pos.1,
            msg,
        }
    }

    /// At a line start, drops lines whose first character is `/`.
    fn skip_comments(&mut self) {
        while self.line < self.lines.len()
            && self.col == 0
            && self.lines[self.line].starts_with('/')
        {
            self.line += 1;
        }
    }

    fn discard_line(&mut self) {
        if self.line < self.lines.len() {
            self.line += 1;
            self.col = 0;
        }
    }

    fn caption(&mut self, what: &str) -> Result<String, LibraryError> {
        if self.line >= self.lines.len() {
            return Err(self.err_at(
                (self.line + 1, 1),
                format!("expected {what}, found the end of the file"),
            ));
        }
        let c = self.lines[self.line][self.col..].trim_end().to_string();
        self.discard_line();
        Ok(c)
    }

    fn skip_ws(&mut self) {
        while self.line < self.lines.len() {
            let l = self.lines[self.line].as_bytes();
            while self.col < l.len() && l[self.col].is_ascii_whitespace() {
                self.col += 1;
            }
            if self.col < l.len() {
                return;
            }
            self.line += 1;
            self.col = 0;
        }
    }

    fn token(&mut self, what: &str) -> Result<(&'a str, Pos), LibraryError> {
        self.skip_ws();
        if self.line >= self.lines.len() {
            return Err(self.err_at(
                (self.lines.len().max(1), 1),
                format!("expected {what}, found the end of the file"),
            ));
        }
        let l = self.lines[self.line];
        let start = self.col;
        let b = l.as_bytes();
        while self.col < b.len() && !b[self.col].is_ascii_whitespace() {
            self.col += 1;
        }
        Ok((&l[start..self.col], (self.line + 1, start + 1)))
    }

    fn usize_field(&mut self, what: &str) -> Result<usize, LibraryError> {
        let (t, pos) = self.token(what)?;
        t.parse::<usize>().map_err(|_| {
            self.err_at(
                pos,
                format!("expected {what}, a non-negative integer; found `{t}`"),
            )
        })
    }

    fn i64_field(&mut self, what: &str) -> Result<i64, LibraryError> {
        let (t, pos) = self.token(what)?;
        t.parse::<i64>()
            .map_err(|_| self.err_at(pos, format!("expected {what}, an integer; found `{t}`")))
    }

    fn f64_field(&mut self, what: &str) -> Result<f64, LibraryError> {
        let (t, pos) = self.token(what)?;
        match t.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(self.err_at(pos, format!("expected {what}, a number; found `{t}`"))),
        }
    }

    fn vec3(&mut self, what: &str) -> Result<Vec3, LibraryError> {
        Ok(Vec3::new(
            self.f64_field(&format!("x of {what}"))?,
            self.f64_field(&format!("y of {what}"))?,
            self.f64_field(&format!("z of {what}"))?,
        ))
    }

    fn index(&mut self, what: &str, n: usize) -> Result<usize, LibraryError> {
        let (t, pos) = self.token(what)?;
        match t.parse::<usize>() {
            Ok(i) if i < n => Ok(i),
            _ => Err(self.err_at(
                pos,
                format!(
                    "expected {what}, a corner index from 0 to {}; found `{t}`",
                    n - 1
                ),
            )),
        }
    }

    /// Corners, faces and neighbour lists of one prototype (or slave) `k`.
    fn topology(
        &mut self,
        ncp: usize,
        nface: usize,
        k: usize,
    ) -> Result<(Polyhedron, Vec<Pos>), LibraryError> {
        if ncp < 4 || nface < 4 {
            let pos = (self.line + 1, 1);
            return Err(self.err_at(
                pos,
                format!(
                    "prototype {k}: a polyhedron needs at least 4 corners and 4 faces; \
                     found {ncp} corners and {nface} faces"
                ),
            ));
        }
        let pos = (self.line + 1, 1);
        self.room(ncp, 3, &format!("prototype {k}: the corner count"), pos)?;
        self.room(nface, 4, &format!("prototype {k}: the face count"), pos)?;
        let mut corners = Vec::with_capacity(ncp);
        for c in 0..ncp {
            corners.push(self.vec3(&format!("corner {c} of prototype {k}"))?);
        }
        let mut faces = Vec::with_capacity(nface);
        let mut face_pos = Vec::with_capacity(nface);
        for f in 0..nface {
            let pos = self.here();
            let cnt = self.usize_field(&format!("the corner count of face {f}"))?;
            if cnt < 3 {
                return Err(self.err_at(
                    pos,
                    format!("face {f} of prototype {k} needs at least 3 corners; found {cnt}"),
                ));
            }
            self.room(cnt, 1, &format!("the corner count of face {f}"), pos)?;
            let mut face = Vec::with_capacity(cnt);
            for _ in 0..cnt {
                face.push(self.index(&format!("a corner of face {f}"), ncp)?);
            }
            faces.push(face);
            face_pos.push(pos);
        }
        let mut neighbours = Vec::with_capacity(ncp);
        for c in 0..ncp {
            let pos = self.here();
            let cnt = self.usize_field(&format!("the neighbour count of corner {c}"))?;
            self.room(cnt, 1, &format!("the neighbour count of corner {c}"), pos)?;
            let mut nb = Vec::with_capacity(cnt);
            for _ in 0..cnt {
                nb.push(self.index(&format!("a neighbour of corner {c}"), ncp)?);
            }
            neighbours.push(nb);
        }
        let mut p = Polyhedron::from_faces(corners, faces);
        p.set_neighbours(neighbours);
        Ok((p, face_pos))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::mass::mass_properties;

    fn lib_path(name: &str) -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("libraries")
            .join(name)
    }

    /// Every library of the repository passes the reader's checks, the shape checks included
    /// (convex, planar faces, distinct corners: geom::validity).
    #[test]
    fn every_shipped_library_reads() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("libraries");
        let mut n = 0;
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "lib") {
                Library::read(&p).unwrap_or_else(|e| panic!("{e}"));
                n += 1;
            }
        }
        assert!(n >= 13, "{n} libraries");
    }

    /// A dented cube (one corner pushed in: three faces not planar) is refused with the line of
    /// its prototype.
    #[test]
    fn rejects_a_non_convex_prototype() {
        let t = cube_text();
        let dented = t.replacen(" 0.5  0.5  0.5", " 0.3  0.3  0.3", 1);
        assert_ne!(dented, t);
        let e = Library::parse("x.lib", &dented).unwrap_err();
        assert_eq!(e.line, 3, "{e}");
        assert!(e.msg.contains("not planar"), "{e}");
    }

    /// cube.lib (shapes.md §1 example, accepted by the original): unit cube, 12 edges, farest √3/2.
    #[test]
    fn reads_cube_lib() {
        let lib = Library::read(&lib_path("cube.lib")).unwrap();
        assert_eq!(lib.particles.len(), 1);
        assert!(lib.masters.is_empty());
        let p = &lib.particles[0];
        assert!(p.caption.starts_with("Prototype 0: unit cube"));
        assert_eq!(p.shape.edges.len(), 12);
        assert!((p.farest - 0.75f64.sqrt()).abs() < 1e-15);
        assert!((mass_properties(&p.shape).volume - 1.0).abs() < 1e-12);
        assert_eq!(p.shape.neighbours[0], vec![1, 3, 4]);
    }

    /// poly12.lib: twelve triangulated hulls; each passes the original's topology checks, its
    /// stored farest equals the computed farthest-corner distance, and Euler's V − E + F = 2.
    #[test]
    fn reads_poly12_lib() {
        let lib = Library::read(&lib_path("poly12.lib")).unwrap();
        assert_eq!(lib.particles.len(), 12);
        for p in &lib.particles {
            let s = &p.shape;
            assert_eq!(s.corners.len() + s.faces.len(), s.edges.len() + 2);
            assert!(
                (p.farest - s.farthest_corner()).abs() < 1e-9,
                "{}",
                p.caption
            );
            let m = mass_properties(s);
            assert!(
                m.centroid.norm() < 1e-6,
                "{}: centroid {}",
                p.caption,
                m.centroid
            );
        }
    }

    /// Write → read gives back the same data (12 decimals), and the text layout equals the
    /// original's: the cube re-written matches cube.lib token for token.
    #[test]
    fn round_trips_and_matches_original_layout() {
        let src = std::fs::read_to_string(lib_path("cube.lib")).unwrap();
        let lib = Library::parse("cube.lib", &src).unwrap();
        let text = lib.to_text();
        let tok = |s: &str| -> Vec<f64> {
            s.lines()
                .enumerate()
                .filter(|(i, _)| *i != 1)
                .flat_map(|(_, l)| l.split_whitespace().map(|t| t.parse::<f64>().unwrap()))
                .collect::<Vec<_>>()
        };
        assert_eq!(tok(&src), tok(&text));
        let back = Library::parse("mem", &text).unwrap();
        assert_eq!(back, lib);
        let p12 = Library::read(&lib_path("poly12.lib")).unwrap();
        let back = Library::parse("mem", &p12.to_text()).unwrap();
        for (a, b) in p12.particles.iter().zip(&back.particles) {
            assert_eq!(a.shape.faces, b.shape.faces);
            assert_eq!(a.shape.neighbours, b.shape.neighbours);
            for (x, y) in a.shape.corners.iter().zip(&b.shape.corners) {
                assert!((x - y).norm() < 1e-12);
            }
        }
    }

    fn cube_text() -> String {
        std::fs::read_to_string(lib_path("cube.lib")).unwrap()
    }

    /// nedgep must equal the derived edge count (shapes.md §1); the error names line and column.
    #[test]
    fn rejects_wrong_edge_count() {
        let t = cube_text().replace("8 6 12", "8 6 11");
        let e = Library::parse("bad.lib", &t).unwrap_err();
        assert_eq!((e.file.as_str(), e.line, e.col), ("bad.lib", 3, 1));
        assert!(
            e.msg.contains("nedgep is 11 but the faces define 12 edges"),
            "{e}"
        );
    }

    /// A corner's face count must equal its neighbour count (shapes.md §1).
    #[test]
    fn rejects_neighbour_count_mismatch() {
        let t = cube_text().replacen("3 1 3 4", "2 1 3", 1);
        let e = Library::parse("bad.lib", &t).unwrap_err();
        assert!(
            e.to_string()
                .contains("corner 0 lies on 3 faces but lists 2"),
            "{e}"
        );
    }

    /// Non-integer in an integer field, index out of range, clockwise face, comments.
    #[test]
    fn rejects_bad_values_and_honours_comments() {
        let e = Library::parse("x.lib", &cube_text().replace("8 6 12", "8 6.5 12")).unwrap_err();
        assert_eq!((e.line, e.col), (3, 3));
        assert!(e.msg.contains("found `6.5`"), "{e}");
        let e =
            Library::parse("x.lib", &cube_text().replace("4 0 3 2 1", "4 0 3 2 9")).unwrap_err();
        assert_eq!(e.line, 12);
        assert!(e.msg.contains("from 0 to 7; found `9`"), "{e}");
        let e =
            Library::parse("x.lib", &cube_text().replace("4 0 3 2 1", "4 1 2 3 0")).unwrap_err();
        assert!(e.msg.contains("face 0 is clockwise"), "{e}");
        let t = format!(
            "/ a comment\n{}",
            cube_text().replacen('\n', "\n/ another\n", 1)
        );
        assert_eq!(Library::parse("x.lib", &t).unwrap().particles.len(), 1);
        let e = Library::parse("x.lib", "1 0\ncap\n8 6").unwrap_err();
        assert!(e.msg.contains("end of the file"), "{e}");
    }

    /// Splitting a 12-corner face at 10 gives pieces of 10 and 4 corners sharing a diagonal;
    /// a prism over a 24-gon written as a prototype keeps its volume and passes the reader's
    /// topology checks.
    #[test]
    fn large_faces_are_split() {
        let f: Vec<usize> = (0..12).collect();
        assert_eq!(
            split_faces(&[f], 10),
            vec![vec![0, 1, 2, 3, 4, 5, 6, 7, 8, 9], vec![0, 9, 10, 11]]
        );
        let n = 24;
        let mut corners = Vec::new();
        for z in [-0.5, 0.5] {
            for k in 0..n {
                let t = std::f64::consts::TAU * k as f64 / n as f64;
                corners.push(Vec3::new(t.cos(), t.sin(), z));
            }
        }
        let mut faces = vec![(0..n).rev().collect::<Vec<_>>(), (n..2 * n).collect()];
        for k in 0..n {
            let k1 = (k + 1) % n;
            faces.push(vec![k, k1, n + k1, n + k]);
        }
        let prism = Polyhedron::from_faces(corners, faces);
        let v = mass_properties(&prism).volume;
        let proto = ParticlePrototype::from_polyhedron("prism", &prism);
        assert!(
            proto
                .shape
                .faces
                .iter()
                .all(|f| f.len() <= MAX_FACE_CORNERS)
        );
        let lib = Library {
            particles: vec![proto],
            masters: vec![],
        };
        let back = Library::parse("prism", &lib.to_text()).unwrap();
        assert!((mass_properties(&back.particles[0].shape).volume - v).abs() < 1e-12);
    }

    /// A master prototype (shapes.md §1) round-trips, with destinations and slave centroid.
    #[test]
    fn master_prototype_round_trip() {
        let cube = Library::parse("c", &cube_text()).unwrap().particles[0].clone();
        let mut shape = cube.shape.clone();
        for c in &mut shape.corners {
            *c += Vec3::new(1.0, 0.0, 0.0);
        }
        let lib = Library {
            particles: vec![cube.clone()],
            masters: vec![MasterPrototype {
                caption: "two cubes side by side".into(),
                nnode: 1,
                slaves: vec![
                    MasterSlave {
                        slave_type: 0,
                        shape: cube.shape.clone(),
                        farest: cube.farest,
                        destinations: vec![0; 8],
                        centroid: Vec3::zeros(),
                    },
                    MasterSlave {
                        slave_type: 0,
                        shape,
                        farest: cube.farest,
                        destinations: vec![0; 8],
                        centroid: Vec3::new(1.0, 0.0, 0.0),
                    },
                ],
            }],
        };
        let back = Library::parse("m", &lib.to_text()).unwrap();
        assert_eq!(back, lib);
    }
}

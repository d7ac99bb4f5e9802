//! Contact points on the common plane (engine.md §4.6). The corners of A lying within |gap| of A's
//! deepest corner (signed distance to the plane beyond gap/2), and likewise for B, select a
//! corner, an edge or a face on each side; the points are then placed on the plane:
//! corner–corner, corner–edge and corner–face give 1, edge–edge 1, edge–face 1–2, and
//! face–face the clipped polygon (A's corners inside B's face, edge crossings, B's corners
//! inside A's face). Each point's signed overlap is the mean of the two bodies' depths at the
//! point plus gap/2, so the deepest point has overlap = gap (negative = penetration); with
//! CPTD it is the true penetration there, the sum of the two depths (the deepest point's is
//! still gap).
//! Fixed-size buffers only: no allocation.

use super::support::{PosedBlock, plane_basis};
use super::types::FeatureKind;
use super::{CommonPlane, ContactPoint, ContactPoints, MAX_CONTACT_POINTS};
use crate::geom::Vec3;

/// Largest face (corners) handled by the polygon clipping; a larger face is treated as its
/// deepest corner.
const MAX_POLY: usize = 32;

type P2 = [f64; 2];

#[derive(Clone, Copy, Debug)]
enum Feat {
    Corner(usize),
    Edge(usize, usize),
    Face(usize),
}

impl Feat {
    fn kind(self) -> FeatureKind {
        match self {
            Feat::Corner(_) => FeatureKind::Corner,
            Feat::Edge(..) => FeatureKind::Edge,
            Feat::Face(_) => FeatureKind::Face,
        }
    }
}

struct Poly {
    n: usize,
    p: [P2; MAX_POLY],
}

#[inline]
fn sub(a: P2, b: P2) -> P2 {
    [a[0] - b[0], a[1] - b[1]]
}
#[inline]
fn cross(a: P2, b: P2) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}
#[inline]
fn dot2(a: P2, b: P2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// Contact points of a real contact with common plane `plane` and gap `gap` (< 0), with the
/// feature kinds selected on A and B. `hint_a`, `hint_b` are corners to start the support
/// walks from (the nearest corners of the plane search).
pub fn contact_points(
    a: &PosedBlock,
    b: &PosedBlock,
    plane: &CommonPlane,
    gap: f64,
    hint_a: usize,
    hint_b: usize,
) -> (ContactPoints, FeatureKind, FeatureKind) {
    let mut out = ContactPoints::new();
    let (ka, kb) = contact_points_into(a, b, plane, gap, hint_a, hint_b, false, &mut out);
    (out, ka, kb)
}

/// [`contact_points`] written into `out` (cleared first), so that the engine fills its pair
/// slot's buffer in place instead of moving a 20-point list through the return values.
/// `true_depth` (CPTD, engine.md §4.6) gives each point its true penetration instead of the
/// original's mean depth plus gap/2.
#[allow(clippy::too_many_arguments)]
pub fn contact_points_into(
    a: &PosedBlock,
    b: &PosedBlock,
    plane: &CommonPlane,
    gap: f64,
    hint_a: usize,
    hint_b: usize,
    true_depth: bool,
    out: &mut ContactPoints,
) -> (FeatureKind, FeatureKind) {
    out.clear();
    let n = plane.normal;
    let scale = (a.radius + b.radius).max(f64::MIN_POSITIVE);
    let band = gap.abs().max(1e-9 * scale);
    let (fa, sa) = select(a, &n, hint_a, band);
    let (fb, sb) = select(b, &(-n), hint_b, band);
    let (u, w) = plane_basis(&n);
    let mut bld = Builder {
        a,
        b,
        n,
        p0: plane.point,
        u,
        w,
        gap,
        true_depth,
        eps: 1e-9 * scale,
        out,
        seen: [[0.0; 2]; MAX_CONTACT_POINTS],
        plane_a: face_plane_of(a, fa),
        plane_b: face_plane_of(b, fb),
    };
    let pa = bld.polygon(a, fa);
    let pb = bld.polygon(b, fb);
    // A face too large for the buffers counts as its deepest corner.
    let fa = if matches!(fa, Feat::Face(_)) && pa.is_none() {
        Feat::Corner(sa)
    } else {
        fa
    };
    let fb = if matches!(fb, Feat::Face(_)) && pb.is_none() {
        Feat::Corner(sb)
    } else {
        fb
    };
    match (fa, fb) {
        (Feat::Corner(i), Feat::Corner(j)) => {
            let m = (a.corners[i] + b.corners[j]) * 0.5;
            bld.add(bld.proj(&m), fa, fb);
        }
        (Feat::Corner(i), _) => bld.add(bld.proj(&a.corners[i]), fa, fb),
        (_, Feat::Corner(j)) => bld.add(bld.proj(&b.corners[j]), fa, fb),
        (Feat::Edge(i, j), Feat::Edge(k, l)) => {
            let (p, q) = (bld.proj(&a.corners[i]), bld.proj(&a.corners[j]));
            let (r, s) = (bld.proj(&b.corners[k]), bld.proj(&b.corners[l]));
            let x = seg_intersect(p, q, r, s).unwrap_or_else(|| seg_closest_mid(p, q, r, s));
            bld.add(x, fa, fb);
        }
        (Feat::Edge(i, j), Feat::Face(_)) => {
            let poly = pb.as_ref().expect("face polygon present");
            let (p, q) = (bld.proj(&a.corners[i]), bld.proj(&a.corners[j]));
            bld.segment_in_polygon(p, q, poly, fa, fb);
            if bld.out.is_empty() {
                bld.add(bld.proj(&a.corners[sa]), fa, fb);
            }
        }
        (Feat::Face(_), Feat::Edge(k, l)) => {
            let poly = pa.as_ref().expect("face polygon present");
            let (r, s) = (bld.proj(&b.corners[k]), bld.proj(&b.corners[l]));
            bld.segment_in_polygon(r, s, poly, fa, fb);
            if bld.out.is_empty() {
                bld.add(bld.proj(&b.corners[sb]), fa, fb);
            }
        }
        (Feat::Face(_), Feat::Face(_)) => {
            let (qa, qb) = (
                pa.as_ref().expect("face polygon present"),
                pb.as_ref().expect("face polygon present"),
            );
            for k in 0..qa.n {
                if bld.inside(qa.p[k], qb) {
                    bld.add(qa.p[k], fa, fb);
                }
            }
            for k in 0..qa.n {
                let (p, q) = (qa.p[k], qa.p[(k + 1) % qa.n]);
                for m in 0..qb.n {
                    if let Some(x) = seg_intersect(p, q, qb.p[m], qb.p[(m + 1) % qb.n]) {
                        bld.add(x, fa, fb);
                    }
                }
            }
            for m in 0..qb.n {
                if bld.inside(qb.p[m], qa) {
                    bld.add(qb.p[m], fa, fb);
                }
            }
            if bld.out.is_empty() {
                let m = (a.corners[sa] + b.corners[sb]) * 0.5;
                bld.add(bld.proj(&m), fa, fb);
            }
        }
    }
    (fa.kind(), fb.kind())
}

/// Selects the feature of `blk` facing along `dir`: the corners within `band` of the deepest
/// one (a connected set on a convex polyhedron, found by a walk from the deepest corner) are one
/// corner, an edge, or the face holding most of them. Returns the feature and the deepest corner.
fn select(blk: &PosedBlock, dir: &Vec3, hint: usize, band: f64) -> (Feat, usize) {
    let (s, top) = blk.support(dir, hint);
    let thr = top - band;
    let c = blk.corners;
    let nb = blk.topology.adjacency();
    let in_band = |i: usize| dir.dot(&c[i]) >= thr;
    // Count the band corners (at most 3 needed to decide), walking from s.
    let mut count = 1usize;
    let mut second = usize::MAX;
    let mut best_second = f64::NEG_INFINITY;
    for &j in nb.of_corner(s) {
        let j = j as usize;
        let v = dir.dot(&c[j]);
        if v >= thr {
            count += 1;
            if v > best_second {
                best_second = v;
                second = j;
            }
        }
    }
    if count == 1 {
        // The band set is connected: no neighbour in it means s alone.
        return (Feat::Corner(s), s);
    }
    if count == 2 {
        // Unless a neighbour's neighbour is also in the band, this is the edge (s, second).
        let more = nb
            .of_corner(second)
            .iter()
            .any(|&k| k as usize != s && in_band(k as usize));
        if !more {
            return (Feat::Edge(s, second), s);
        }
    }
    // Three or more: the face holding most band corners, the best aligned on ties.
    let mut best: Option<(usize, usize, f64)> = None;
    for (f, face) in blk.topology.faces.iter().enumerate() {
        if !face.contains(&s) {
            continue;
        }
        let cnt = face.iter().filter(|&&i| in_band(i)).count();
        if cnt < 3 {
            continue;
        }
        let align = blk.face_plane(f).0.dot(dir);
        if best.is_none_or(|(_, bc, ba)| cnt > bc || (cnt == bc && align > ba)) {
            best = Some((f, cnt, align));
        }
    }
    match best {
        Some((f, _, _)) => (Feat::Face(f), s),
        None => (Feat::Edge(s, second), s),
    }
}

struct Builder<'a, 'b, 'o> {
    a: &'a PosedBlock<'b>,
    b: &'a PosedBlock<'b>,
    n: Vec3,
    p0: Vec3,
    u: Vec3,
    w: Vec3,
    gap: f64,
    /// CPTD: a point's overlap is the true penetration da + db.
    true_depth: bool,
    eps: f64,
    out: &'o mut ContactPoints,
    seen: [P2; MAX_CONTACT_POINTS],
    /// Outward normal and offset of the face feature of A (of B), computed once.
    plane_a: Option<(Vec3, f64)>,
    plane_b: Option<(Vec3, f64)>,
}

fn face_plane_of(blk: &PosedBlock, f: Feat) -> Option<(Vec3, f64)> {
    match f {
        Feat::Face(fi) => Some(blk.face_plane(fi)),
        _ => None,
    }
}

impl Builder<'_, '_, '_> {
    fn proj(&self, x: &Vec3) -> P2 {
        let r = x - self.p0;
        [r.dot(&self.u), r.dot(&self.w)]
    }
    fn lift(&self, q: P2) -> Vec3 {
        self.p0 + self.u * q[0] + self.w * q[1]
    }

    /// The face as a counter-clockwise polygon in plane coordinates, or `None` if it is not a
    /// face feature or too large.
    fn polygon(&self, blk: &PosedBlock, f: Feat) -> Option<Poly> {
        let Feat::Face(fi) = f else { return None };
        let face = &blk.topology.faces[fi];
        if face.len() > MAX_POLY || face.len() < 3 {
            return None;
        }
        let mut poly = Poly {
            n: face.len(),
            p: [[0.0; 2]; MAX_POLY],
        };
        for (k, &i) in face.iter().enumerate() {
            poly.p[k] = self.proj(&blk.corners[i]);
        }
        let mut area = 0.0;
        for k in 0..poly.n {
            area += cross(poly.p[k], poly.p[(k + 1) % poly.n]);
        }
        if area < 0.0 {
            poly.p[..poly.n].reverse();
        }
        Some(poly)
    }

    fn inside(&self, q: P2, poly: &Poly) -> bool {
        for k in 0..poly.n {
            let e = sub(poly.p[(k + 1) % poly.n], poly.p[k]);
            let len = dot2(e, e).sqrt();
            if cross(e, sub(q, poly.p[k])) < -self.eps * len {
                return false;
            }
        }
        true
    }

    /// Endpoints of segment pq inside `poly`, and pq's crossings with its edges.
    fn segment_in_polygon(&mut self, p: P2, q: P2, poly: &Poly, fa: Feat, fb: Feat) {
        if self.inside(p, poly) {
            self.add(p, fa, fb);
        }
        if self.inside(q, poly) {
            self.add(q, fa, fb);
        }
        for m in 0..poly.n {
            if let Some(x) = seg_intersect(p, q, poly.p[m], poly.p[(m + 1) % poly.n]) {
                self.add(x, fa, fb);
            }
        }
    }

    /// Height t (along n, from the plane) of `blk`'s feature surface on the line through q.
    fn height(
        &self,
        blk: &PosedBlock,
        f: Feat,
        fplane: Option<(Vec3, f64)>,
        q: P2,
        toward: f64,
    ) -> f64 {
        let c = blk.corners;
        let h = |x: &Vec3| self.n.dot(&(x - self.p0));
        match f {
            Feat::Corner(i) => h(&c[i]),
            Feat::Edge(i, j) => {
                let (pi, pj) = (self.proj(&c[i]), self.proj(&c[j]));
                let e = sub(pj, pi);
                let l2 = dot2(e, e);
                if l2 <= self.eps * self.eps {
                    // Edge seen end-on: its end nearer the plane.
                    let (hi, hj) = (h(&c[i]), h(&c[j]));
                    return if toward * hi > toward * hj { hi } else { hj };
                }
                let s = (dot2(sub(q, pi), e) / l2).clamp(0.0, 1.0);
                h(&(c[i] + (c[j] - c[i]) * s))
            }
            Feat::Face(fi) => {
                let (nf, hf) = fplane.unwrap_or_else(|| blk.face_plane(fi));
                let den = nf.dot(&self.n);
                let x = self.lift(q);
                if den.abs() < 1e-6 {
                    // Face edge-on to the plane (cannot happen for a selected face): its
                    // corner nearest the plane.
                    return blk.topology.faces[fi]
                        .iter()
                        .map(|&i| h(&c[i]))
                        .fold(f64::NEG_INFINITY, |m, v| m.max(toward * v))
                        * toward;
                }
                (hf - nf.dot(&x)) / den
            }
        }
    }

    /// Adds the point at plane coordinates q unless it repeats one already placed.
    fn add(&mut self, q: P2, fa: Feat, fb: Feat) {
        let e2 = self.eps * self.eps;
        for s in &self.seen[..self.out.len()] {
            let d = sub(q, *s);
            if dot2(d, d) <= e2 {
                return;
            }
        }
        // Depths positive on each body's own side of the plane: A lies below (−n), B above.
        // No body reaches past its own supporting plane (at gap/2 from the common plane): the
        // clamp matters only where a face's plane is extended beyond the face (deep overlaps).
        let da = (-self.height(self.a, fa, self.plane_a, q, 1.0)).max(0.5 * self.gap);
        let db = self
            .height(self.b, fb, self.plane_b, q, -1.0)
            .max(0.5 * self.gap);
        // The original's overlap is the mean of the two depths plus gap/2: equal to the true
        // penetration da + db only where da + db = gap (the deepest point), and −|gap|/2 for a
        // point where the surfaces just touch, so a corner entering the band brings half the
        // deepest overlap with it. CPTD takes the true penetration (engine.md §4.6).
        let overlap = if self.true_depth {
            da + db
        } else {
            0.5 * (da + db) + 0.5 * self.gap
        };
        let k = self.out.len();
        if self.out.push(ContactPoint {
            position: self.lift(q),
            overlap,
        }) {
            self.seen[k] = q;
        }
    }
}

/// Intersection of segments pq and rs in the plane, if they cross (endpoints included).
fn seg_intersect(p: P2, q: P2, r: P2, s: P2) -> Option<P2> {
    let d1 = sub(q, p);
    let d2 = sub(s, r);
    let den = cross(d1, d2);
    let scale = dot2(d1, d1).sqrt() * dot2(d2, d2).sqrt();
    if den.abs() <= 1e-12 * scale {
        return None;
    }
    let rp = sub(r, p);
    let t = cross(rp, d2) / den;
    let u = cross(rp, d1) / den;
    const E: f64 = 1e-12;
    if (-E..=1.0 + E).contains(&t) && (-E..=1.0 + E).contains(&u) {
        Some([p[0] + t * d1[0], p[1] + t * d1[1]])
    } else {
        None
    }
}

/// Midpoint of the closest pair of two non-crossing segments in the plane.
fn seg_closest_mid(p: P2, q: P2, r: P2, s: P2) -> P2 {
    let closest_on = |a: P2, b: P2, x: P2| -> P2 {
        let e = sub(b, a);
        let l2 = dot2(e, e);
        let t = if l2 > 0.0 {
            (dot2(sub(x, a), e) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        [a[0] + t * e[0], a[1] + t * e[1]]
    };
    let cands = [
        (p, closest_on(r, s, p)),
        (q, closest_on(r, s, q)),
        (closest_on(p, q, r), r),
        (closest_on(p, q, s), s),
    ];
    let mut best = cands[0];
    let mut bd = f64::INFINITY;
    for (x, y) in cands {
        let d = sub(x, y);
        let d2 = dot2(d, d);
        if d2 < bd {
            bd = d2;
            best = (x, y);
        }
    }
    [(best.0[0] + best.1[0]) * 0.5, (best.0[1] + best.1[1]) * 0.5]
}

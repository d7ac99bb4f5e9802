//! A block as detection sees it (global corners plus library topology) and the support mapping
//! by hill-climbing over corner neighbours (the "corner walk" of engine.md §4.5).

use crate::geom::{Polyhedron, Vec3};

/// One block posed in the global frame: its corners (same numbering as the topology's), the
/// topology (faces, edges, corner neighbours), centroid and bounding radius.
#[derive(Clone, Copy, Debug)]
pub struct PosedBlock<'a> {
    /// Faces, edges and corner neighbours (the library prototype's topology, shapes.md §1).
    pub topology: &'a Polyhedron,
    /// Global corner coordinates, indexed like `topology.corners`.
    pub corners: &'a [Vec3],
    /// Global centroid.
    pub centroid: Vec3,
    /// Bounding radius about the centroid.
    pub radius: f64,
}

impl<'a> PosedBlock<'a> {
    /// Poses `topology` with the given global corners; centroid and radius are supplied by the
    /// engine (the block's own values).
    pub fn new(topology: &'a Polyhedron, corners: &'a [Vec3], centroid: Vec3, radius: f64) -> Self {
        PosedBlock {
            topology,
            corners,
            centroid,
            radius,
        }
    }

    /// The corner maximising `dir · x`, found by steepest ascent over corner neighbours starting
    /// at `start`. On a convex polyhedron a corner with no better neighbour is a global maximum,
    /// so this is exact; it visits only the corners on the way. Returns (corner, dir · x).
    #[inline]
    pub fn support(&self, dir: &Vec3, start: usize) -> (usize, f64) {
        let c = self.corners;
        let nb = self.topology.adjacency();
        let mut best = if start < c.len() { start } else { 0 };
        let mut bv = dir.dot(&c[best]);
        if nb.len() != c.len() {
            return self.support_scan(dir);
        }
        // Each move strictly increases dir·x, so the walk cannot cycle; the bound is a guard.
        for _ in 0..c.len() {
            let mut next = best;
            let mut nv = bv;
            for &j in nb.of_corner(best) {
                let j = j as usize;
                let v = dir.dot(&c[j]);
                if v > nv {
                    nv = v;
                    next = j;
                }
            }
            if next == best {
                break;
            }
            best = next;
            bv = nv;
        }
        (best, bv)
    }

    /// The corner maximising `dir · x` by scanning every corner (reference / fallback).
    pub fn support_scan(&self, dir: &Vec3) -> (usize, f64) {
        let mut best = 0;
        let mut bv = f64::NEG_INFINITY;
        for (i, x) in self.corners.iter().enumerate() {
            let v = dir.dot(x);
            if v > bv {
                bv = v;
                best = i;
            }
        }
        (best, bv)
    }

    /// Unit outward normal of face `f` (Newell's method; faces are counter-clockwise seen from
    /// outside) and its plane offset `n · x`.
    pub fn face_plane(&self, f: usize) -> (Vec3, f64) {
        let face = &self.topology.faces[f];
        let c = self.corners;
        let mut n = Vec3::zeros();
        let mut centre = Vec3::zeros();
        for k in 0..face.len() {
            let p = c[face[k]];
            let q = c[face[(k + 1) % face.len()]];
            n.x += (p.y - q.y) * (p.z + q.z);
            n.y += (p.z - q.z) * (p.x + q.x);
            n.z += (p.x - q.x) * (p.y + q.y);
            centre += p;
        }
        centre /= face.len().max(1) as f64;
        let len = n.norm();
        let n = if len > 0.0 { n / len } else { n };
        (n, n.dot(&centre))
    }
}

/// Gap across a plane of unit normal `n` (from A to B): min over B of n·x minus max over A of
/// n·x, with the supporting corners. Negative for overlap along `n`.
#[inline]
pub fn gap_along(
    a: &PosedBlock,
    b: &PosedBlock,
    n: &Vec3,
    hint_a: usize,
    hint_b: usize,
) -> (f64, usize, usize) {
    let (ia, ha) = a.support(n, hint_a);
    let (ib, hb) = b.support(&(-n), hint_b);
    (-hb - ha, ia, ib)
}

/// An orthonormal pair (u, w) with u × w = n for a unit `n`.
pub fn plane_basis(n: &Vec3) -> (Vec3, Vec3) {
    let t = if n.x.abs() < 0.6 {
        Vec3::new(1.0, 0.0, 0.0)
    } else if n.y.abs() < 0.6 {
        Vec3::new(0.0, 1.0, 0.0)
    } else {
        Vec3::new(0.0, 0.0, 1.0)
    };
    let u = (t - n * n.dot(&t)).normalize();
    let w = n.cross(&u);
    (u, w)
}

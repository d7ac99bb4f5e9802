//! Convex hull of a point set as a [`Polyhedron`] with polygonal faces: parry's triangulated hull,
//! with coplanar triangles merged into one face each (counter-clockwise seen from outside).

use super::{Polyhedron, Vec3, parry_conv};

/// Why a hull could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HullError {
    /// Fewer than four points, or all points (nearly) coplanar.
    #[error("degenerate point set: {0} points do not span a volume")]
    Degenerate(usize),
}

impl Polyhedron {
    /// An a × b × c box centred on the origin, edges along the axes (the hull of its eight
    /// corners, corners in x, y, z loop order).
    pub fn cuboid(a: f64, b: f64, c: f64) -> Result<Polyhedron, HullError> {
        let mut pts = Vec::with_capacity(8);
        for x in [-a / 2.0, a / 2.0] {
            for y in [-b / 2.0, b / 2.0] {
                for z in [-c / 2.0, c / 2.0] {
                    pts.push(Vec3::new(x, y, z));
                }
            }
        }
        convex_hull(&pts)
    }
}

/// Convex hull of `points`. Faces whose planes agree within `rel_tol` × (hull size) are merged.
/// Corners interior to a merged face's edges are dropped, so every corner is a true vertex.
pub fn convex_hull(points: &[Vec3]) -> Result<Polyhedron, HullError> {
    convex_hull_with_tolerance(points, 1e-9)
}

/// [`convex_hull`] with an explicit relative coplanarity tolerance.
pub fn convex_hull_with_tolerance(points: &[Vec3], rel_tol: f64) -> Result<Polyhedron, HullError> {
    // Weld near-duplicate points first: parry's hull can leave slivers between them whose
    // planes are numerically meaningless.
    let welded = weld(points, rel_tol.max(1e-12));
    let (verts, tris) =
        parry_conv::convex_hull_triangles(&welded).ok_or(HullError::Degenerate(points.len()))?;
    let centre = verts.iter().fold(Vec3::zeros(), |s, v| s + v) / verts.len() as f64;
    let size = verts
        .iter()
        .map(|v| (v - centre).norm())
        .fold(0.0, f64::max);
    if size <= 0.0 {
        return Err(HullError::Degenerate(points.len()));
    }
    let tol = rel_tol.max(1e-12) * size;

    // Group triangles by supporting plane (unit normal n, offset d = n·x).
    let mut planes: Vec<(Vec3, f64, Vec<usize>)> = Vec::new();
    for t in &tris {
        let (a, b, c) = (verts[t[0]], verts[t[1]], verts[t[2]]);
        let n = (b - a).cross(&(c - a));
        let len = n.norm();
        if len <= tol * tol {
            continue; // sliver triangle: its corners belong to neighbouring faces
        }
        let n = n / len;
        let d = n.dot(&a);
        // A hull face has every vertex on or below its plane; a triangle whose plane is off
        // (numerically) is skipped: its neighbours carry the true face.
        if verts.iter().any(|v| n.dot(v) - d > 10.0 * tol) {
            continue;
        }
        let found = planes
            .iter_mut()
            .find(|(pn, pd, _)| (pn - n).norm() * size < 10.0 * tol && (pd - d).abs() < 10.0 * tol);
        match found {
            Some((_, _, ids)) => ids.extend_from_slice(t),
            None => planes.push((n, d, t.to_vec())),
        }
    }
    // For each plane: every hull vertex on it, ordered counter-clockwise about n, keeping only
    // vertices that are corners of the face polygon (2-D hull in the plane).
    let mut used = vec![false; verts.len()];
    let mut faces_raw: Vec<Vec<usize>> = Vec::with_capacity(planes.len());
    for (n, d, _) in &planes {
        let on: Vec<usize> = (0..verts.len())
            .filter(|&i| (n.dot(&verts[i]) - d).abs() < 10.0 * tol)
            .collect();
        let face = polygon_hull_ccw(&verts, &on, n);
        if face.len() >= 3 {
            for &i in &face {
                used[i] = true;
            }
            faces_raw.push(face);
        }
    }
    if faces_raw.len() < 4 {
        return Err(HullError::Degenerate(points.len()));
    }
    // Renumber corners to the used ones, in their hull order.
    let mut map = vec![usize::MAX; verts.len()];
    let mut corners = Vec::new();
    for (i, v) in verts.iter().enumerate() {
        if used[i] {
            map[i] = corners.len();
            corners.push(*v);
        }
    }
    let faces = faces_raw
        .into_iter()
        .map(|f| f.into_iter().map(|i| map[i]).collect())
        .collect();
    Ok(Polyhedron::from_faces(corners, faces))
}

/// Points with near-duplicates (closer than `rel_tol` × the set's extent) removed; the first of
/// each cluster is kept, so the result is independent of tiny perturbations.
fn weld(points: &[Vec3], rel_tol: f64) -> Vec<Vec3> {
    let (mut lo, mut hi) = (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY));
    for p in points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let eps = rel_tol * (hi - lo).norm().max(f64::MIN_POSITIVE);
    let mut out: Vec<Vec3> = Vec::with_capacity(points.len());
    for p in points {
        if !out.iter().any(|q| (q - p).norm() <= eps) {
            out.push(*p);
        }
    }
    out
}

/// Counter-clockwise (about `n`) convex polygon through the points `ids`, which lie in one plane;
/// points on the polygon's edges but not at its corners are dropped (gift wrapping in 2-D).
fn polygon_hull_ccw(verts: &[Vec3], ids: &[usize], n: &Vec3) -> Vec<usize> {
    if ids.len() < 3 {
        return Vec::new();
    }
    let u = if n.x.abs() < 0.9 {
        Vec3::x()
    } else {
        Vec3::y()
    };
    let e1 = (u - n * n.dot(&u)).normalize();
    let e2 = n.cross(&e1);
    let mut pts: Vec<(f64, f64, usize)> = ids
        .iter()
        .map(|&i| (verts[i].dot(&e1), verts[i].dot(&e2), i))
        .collect();
    // Andrew's monotone chain, counter-clockwise in (e1, e2), which is counter-clockwise about n.
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let cross = |o: &(f64, f64, usize), a: &(f64, f64, usize), b: &(f64, f64, usize)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let scale = pts
        .iter()
        .map(|p| p.0.abs().max(p.1.abs()))
        .fold(0.0, f64::max)
        .max(1e-300);
    let eps = 1e-12 * scale * scale;
    let mut hull: Vec<(f64, f64, usize)> = Vec::with_capacity(pts.len() * 2);
    for pass in 0..2 {
        let start = hull.len();
        let seq: Vec<&(f64, f64, usize)> = if pass == 0 {
            pts.iter().collect()
        } else {
            pts.iter().rev().collect()
        };
        for p in seq {
            while hull.len() >= start + 2
                && cross(&hull[hull.len() - 2], &hull[hull.len() - 1], p) <= eps
            {
                hull.pop();
            }
            hull.push(*p);
        }
        hull.pop(); // the last point of each chain starts the other
    }
    hull.into_iter().map(|p| p.2).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cube_hull_has_six_square_faces() {
        let mut pts = Vec::new();
        for &x in &[-1.0, 1.0] {
            for &y in &[-1.0, 1.0] {
                for &z in &[-1.0, 1.0] {
                    pts.push(Vec3::new(x, y, z));
                }
            }
        }
        // Interior and face-centre points must not become corners.
        pts.push(Vec3::zeros());
        pts.push(Vec3::new(1.0, 0.0, 0.0));
        let p = convex_hull(&pts).unwrap();
        assert_eq!(p.corners.len(), 8);
        assert_eq!(p.faces.len(), 6);
        assert!(p.faces.iter().all(|f| f.len() == 4));
        assert_eq!(p.edges.len(), 12);
        // Every face is counter-clockwise seen from outside: its Newell normal points away
        // from the centroid.
        for f in &p.faces {
            let mut nrm = Vec3::zeros();
            for k in 0..f.len() {
                let (a, b) = (p.corners[f[k]], p.corners[f[(k + 1) % f.len()]]);
                nrm += a.cross(&b);
            }
            assert!(nrm.dot(&p.corners[f[0]]) > 0.0);
        }
    }

    #[test]
    fn flat_points_are_degenerate() {
        let pts = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
        ];
        assert!(convex_hull(&pts).is_err());
    }
}

#[cfg(test)]
mod near_duplicates {
    use super::*;
    use crate::geom::mass::mass_properties;

    fn points() -> Vec<Vec3> {
        include_str!("../../tests/data/hull_near_duplicates.txt")
            .lines()
            .filter(|l| !l.trim().is_empty())
            .map(|l| {
                let v: Vec<f64> = l.split_whitespace().map(|s| s.parse().unwrap()).collect();
                Vec3::new(v[0], v[1], v[2])
            })
            .collect()
    }

    /// Copies of the points shifted by ~1e-16 must not change the hull (reported by the shapes
    /// work: volume 2.0301 became 1.9473).
    #[test]
    fn near_duplicate_points_do_not_change_the_hull() {
        let p = points();
        let v0 = mass_properties(&convex_hull(&p).unwrap()).volume;
        let mut q = p.clone();
        q.extend(p.iter().map(|v| v + Vec3::new(1e-16, -1e-16, 2e-16)));
        let h = convex_hull(&q).unwrap();
        let v1 = mass_properties(&h).volume;
        eprintln!("{v0} {v1} {}", h.corners.len());
        assert!((v0 - v1).abs() < 1e-9 * v0, "{v0} vs {v1}");
    }
}

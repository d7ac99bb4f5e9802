//! Is a shape one the engine can use: a convex polyhedron with planar faces, distinct corners
//! and a size above [`MIN_SIZE`]. Lengths are compared with [`REL_TOL`] times the shape's
//! extent (the largest distance between two corners), so the check does not depend on units.

use super::Vec3;

/// Relative tolerance of the planarity, convexity and duplicate-corner checks.
pub const REL_TOL: f64 = 1e-6;
/// Smallest extent (largest corner-to-corner distance) of a shape, in the file's units.
pub const MIN_SIZE: f64 = 1e-6;

/// What is wrong with a shape, with the corner and face indices (0-based, as in the file).
pub fn shape_defect(corners: &[Vec3], faces: &[Vec<usize>]) -> Option<String> {
    let mut extent: f64 = 0.0;
    for (i, a) in corners.iter().enumerate() {
        for b in &corners[i + 1..] {
            extent = extent.max((a - b).norm());
        }
    }
    if extent.is_nan() || extent < MIN_SIZE {
        return Some(format!(
            "the shape is {extent:e} across, below the smallest size {MIN_SIZE:e}"
        ));
    }
    let tol = REL_TOL * extent;
    for (i, a) in corners.iter().enumerate() {
        if let Some(j) = corners[i + 1..].iter().position(|b| (a - b).norm() <= tol) {
            return Some(format!(
                "corners {i} and {} are at the same place (closer than {tol:e}): a duplicated corner",
                i + 1 + j
            ));
        }
    }
    if faces.iter().flatten().any(|&c| c >= corners.len()) {
        return Some("a face names a corner that does not exist".into());
    }
    for (fi, f) in faces.iter().enumerate() {
        let (normal, centre) = newell(corners, f);
        let len = normal.norm();
        if len <= tol * tol {
            return Some(format!("face {fi} has no area"));
        }
        let n = normal / len;
        let off = f
            .iter()
            .map(|&c| n.dot(&(corners[c] - centre)).abs())
            .fold(0.0, f64::max);
        if off > tol {
            let list: Vec<String> = f.iter().map(|c| c.to_string()).collect();
            return Some(format!(
                "face {fi} (corners {}) is not planar: a corner is {off:e} off the face's mean \
                 plane (tolerance {tol:e})",
                list.join(" ")
            ));
        }
        if let Some(c) = (0..corners.len()).find(|&c| n.dot(&(corners[c] - centre)) > tol) {
            return Some(format!(
                "the shape is not convex: corner {c} is {:e} outside the plane of face {fi} \
                 (tolerance {tol:e})",
                n.dot(&(corners[c] - centre))
            ));
        }
    }
    None
}

/// The Newell normal (counter-clockwise seen from its tip, length twice the area) and the mean
/// corner of a face.
fn newell(corners: &[Vec3], f: &[usize]) -> (Vec3, Vec3) {
    let mut n = Vec3::zeros();
    let mut c = Vec3::zeros();
    for i in 0..f.len() {
        let a = corners[f[i]];
        let b = corners[f[(i + 1) % f.len()]];
        n += a.cross(&b);
        c += a;
    }
    (n, c / f.len().max(1) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube() -> (Vec<Vec3>, Vec<Vec<usize>>) {
        let c: Vec<Vec3> = (0..8)
            .map(|i| {
                Vec3::new(
                    f64::from(i & 1) - 0.5,
                    f64::from((i >> 1) & 1) - 0.5,
                    f64::from((i >> 2) & 1) - 0.5,
                )
            })
            .collect();
        let f = vec![
            vec![0, 2, 3, 1],
            vec![4, 5, 7, 6],
            vec![0, 1, 5, 4],
            vec![2, 6, 7, 3],
            vec![0, 4, 6, 2],
            vec![1, 3, 7, 5],
        ];
        (c, f)
    }

    #[test]
    fn cube_is_fine_and_defects_are_named() {
        let (c, f) = cube();
        assert_eq!(shape_defect(&c, &f), None);
        // One corner pushed inwards: its three faces are no longer planar.
        let mut dented = c.clone();
        dented[7] *= 0.8;
        let e = shape_defect(&dented, &f).unwrap();
        assert!(e.contains("not planar") && e.contains(" 7"), "{e}");
        let mut dup = c.clone();
        dup[3] = dup[1];
        let e = shape_defect(&dup, &f).unwrap();
        assert!(e.contains("corners 1 and 3"), "{e}");
        let tiny: Vec<Vec3> = c.iter().map(|p| p * 1e-9).collect();
        assert!(shape_defect(&tiny, &f).unwrap().contains("smallest size"));
    }
}

//! Exact mass properties of a convex polyhedron: volume, centroid, inertia tensor, principal
//! moments and axes. Faces are fan-triangulated and each triangle forms a tetrahedron with an
//! interior reference point (the divergence-theorem integrals BLOKS3D evaluates; engine.md §4.3).
//! Values are per unit density: multiply by ρ for the block's mass and inertia.

use super::{Mat3, Polyhedron, Vec3};
use serde::{Deserialize, Serialize};

/// Mass properties at unit density.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MassProperties {
    /// Volume (m³).
    pub volume: f64,
    /// Centroid, in the polyhedron's corner frame.
    pub centroid: Vec3,
    /// Inertia tensor about the centroid, axes parallel to the corner frame (per unit density).
    pub inertia: Mat3,
    /// Principal moments, ascending (per unit density).
    pub principal_moments: Vec3,
    /// Principal axes as the columns of a proper rotation (det = +1): body frame → corner frame.
    pub principal_axes: Mat3,
}

/// Computes the mass properties of `p` (faces counter-clockwise seen from outside).
pub fn mass_properties(p: &Polyhedron) -> MassProperties {
    let n = p.corners.len().max(1) as f64;
    let r = p.corners.iter().fold(Vec3::zeros(), |s, c| s + c) / n;
    let mut vol = 0.0;
    let mut first = Vec3::zeros();
    let mut second = Mat3::zeros(); // ∫ x xᵀ dV about r
    for face in &p.faces {
        if face.len() < 3 {
            continue;
        }
        let a = p.corners[face[0]] - r;
        for k in 1..face.len() - 1 {
            let b = p.corners[face[k]] - r;
            let c = p.corners[face[k + 1]] - r;
            // Tetrahedron (0, a, b, c): signed volume and moments.
            let v = a.dot(&b.cross(&c)) / 6.0;
            let s = a + b + c;
            vol += v;
            first += v * s / 4.0;
            // ∫ x xᵀ dV over a tetrahedron = V/20 (Σ vₖvₖᵀ + s sᵀ), with v₀ = 0.
            second += (v / 20.0)
                * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
        }
    }
    let cr = if vol != 0.0 {
        first / vol
    } else {
        Vec3::zeros()
    };
    // Shift the second moment to the centroid, then I = tr(C)·1 − C.
    let cov = second - vol * cr * cr.transpose();
    let inertia = Mat3::identity() * cov.trace() - cov;
    let (principal_moments, principal_axes) = principal_frame(&inertia);
    MassProperties {
        volume: vol,
        centroid: cr + r,
        inertia,
        principal_moments,
        principal_axes,
    }
}

/// Principal moments (ascending) and axes (columns, right-handed) of a symmetric inertia tensor.
pub fn principal_frame(inertia: &Mat3) -> (Vec3, Mat3) {
    let eig = nalgebra::SymmetricEigen::new(*inertia);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let moments = Vec3::new(
        eig.eigenvalues[order[0]],
        eig.eigenvalues[order[1]],
        eig.eigenvalues[order[2]],
    );
    let mut axes = Mat3::from_columns(&[
        eig.eigenvectors.column(order[0]).into_owned(),
        eig.eigenvectors.column(order[1]).into_owned(),
        eig.eigenvectors.column(order[2]).into_owned(),
    ]);
    if axes.determinant() < 0.0 {
        axes.set_column(2, &(-axes.column(2)));
    }
    (moments, axes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::hull::convex_hull;

    fn boxed(a: f64, b: f64, c: f64, shift: Vec3) -> Polyhedron {
        let mut pts = Vec::new();
        for &x in &[-a / 2.0, a / 2.0] {
            for &y in &[-b / 2.0, b / 2.0] {
                for &z in &[-c / 2.0, c / 2.0] {
                    pts.push(Vec3::new(x, y, z) + shift);
                }
            }
        }
        convex_hull(&pts).unwrap()
    }

    /// Rectangular box: V = abc, I_x = V(b² + c²)/12 (standard solid-box formula).
    #[test]
    fn box_matches_closed_form() {
        let (a, b, c) = (1.0, 2.0, 3.0);
        let m = mass_properties(&boxed(a, b, c, Vec3::new(5.0, -2.0, 1.0)));
        assert!((m.volume - 6.0).abs() < 1e-12);
        assert!((m.centroid - Vec3::new(5.0, -2.0, 1.0)).norm() < 1e-12);
        let v = 6.0;
        let expect = [
            v * (b * b + c * c) / 12.0,
            v * (a * a + c * c) / 12.0,
            v * (a * a + b * b) / 12.0,
        ];
        for (i, e) in expect.iter().enumerate() {
            assert!((m.inertia[(i, i)] - e).abs() < 1e-10, "{i}");
        }
        assert!((m.principal_moments - Vec3::new(expect[2], expect[1], expect[0])).norm() < 1e-10);
        assert!((m.principal_axes.determinant() - 1.0).abs() < 1e-12);
    }

    /// Regular tetrahedron of edge s: V = s³/(6√2), I = V s²/20 about any centroidal axis.
    #[test]
    fn regular_tetrahedron_matches_closed_form() {
        let pts = [
            Vec3::new(1.0, 1.0, 1.0),
            Vec3::new(1.0, -1.0, -1.0),
            Vec3::new(-1.0, 1.0, -1.0),
            Vec3::new(-1.0, -1.0, 1.0),
        ];
        let s = 8f64.sqrt();
        let m = mass_properties(&convex_hull(&pts).unwrap());
        let v = s.powi(3) / (6.0 * 2f64.sqrt());
        assert!((m.volume - v).abs() < 1e-12);
        for i in 0..3 {
            assert!((m.principal_moments[i] - v * s * s / 20.0).abs() < 1e-10);
        }
    }
}

//! A convex polyhedron with the topology BLOKS3D keeps for every block and library prototype
//! (shapes.md §1): corners, faces (counter-clockwise seen from outside), edges numbered by first
//! appearance, and each corner's neighbour corners.

use super::Vec3;
use serde::{Deserialize, Serialize};

/// Corners, faces and derived topology of one convex polyhedron, in the frame its corners are
/// given in (for a block or prototype: relative to its centroid).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Polyhedron {
    /// Corner coordinates.
    pub corners: Vec<Vec3>,
    /// Faces as corner indices, counter-clockwise seen from outside.
    pub faces: Vec<Vec<usize>>,
    /// Edges as corner pairs, numbered by first appearance walking each face's cyclic pairs.
    pub edges: Vec<[usize; 2]>,
    /// For each edge, the first and second face that contain it.
    pub edge_faces: Vec<[usize; 2]>,
    /// For each corner, its neighbour corners (joined by an edge).
    pub neighbours: Vec<Vec<usize>>,
}

impl Polyhedron {
    /// Builds the polyhedron from corners and faces, deriving edges, edge faces and corner
    /// neighbours the way the original derives them from a library entry (shapes.md §1).
    pub fn from_faces(corners: Vec<Vec3>, faces: Vec<Vec<usize>>) -> Self {
        let mut edges: Vec<[usize; 2]> = Vec::new();
        let mut edge_faces: Vec<[usize; 2]> = Vec::new();
        let mut index: std::collections::HashMap<(usize, usize), usize> =
            std::collections::HashMap::new();
        for (fi, face) in faces.iter().enumerate() {
            for k in 0..face.len() {
                let (a, b) = (face[k], face[(k + 1) % face.len()]);
                let key = (a.min(b), a.max(b));
                match index.get(&key) {
                    Some(&e) => edge_faces[e][1] = fi,
                    None => {
                        index.insert(key, edges.len());
                        edges.push([a, b]);
                        edge_faces.push([fi, usize::MAX]);
                    }
                }
            }
        }
        let mut neighbours = vec![Vec::new(); corners.len()];
        for &[a, b] in &edges {
            neighbours[a].push(b);
            neighbours[b].push(a);
        }
        Polyhedron {
            corners,
            faces,
            edges,
            edge_faces,
            neighbours,
        }
    }

    /// Largest distance from the origin of the corner frame to a corner (the library's `farest`
    /// when the frame is centroidal).
    pub fn farthest_corner(&self) -> f64 {
        self.corners.iter().map(|c| c.norm()).fold(0.0, f64::max)
    }
}

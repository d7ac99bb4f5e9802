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
    /// For each corner, its neighbour corners (joined by an edge). Replace it with
    /// [`Polyhedron::set_neighbours`], which also drops the flat copy below.
    pub neighbours: Vec<Vec<usize>>,
    /// `neighbours` as one flat array, built at first use (derived: never saved or compared).
    #[serde(skip)]
    pub adjacency: AdjacencyCache,
}

/// Corner neighbours in one flat array (compressed rows): the neighbours of corner `i` are
/// `list[start[i]..start[i + 1]]`, in the order of [`Polyhedron::neighbours`]. The support walk
/// reads them every GJK iteration; one contiguous block of `u32`s per shape keeps that walk in
/// a few cache lines instead of one heap block per corner.
#[derive(Clone, Debug, Default)]
pub struct Adjacency {
    start: Vec<u32>,
    list: Vec<u32>,
}

impl Adjacency {
    /// The flat form of per-corner neighbour lists.
    pub fn of(neighbours: &[Vec<usize>]) -> Self {
        let mut start = Vec::with_capacity(neighbours.len() + 1);
        let mut list = Vec::with_capacity(neighbours.iter().map(Vec::len).sum());
        start.push(0);
        for n in neighbours {
            list.extend(n.iter().map(|&j| j as u32));
            start.push(list.len() as u32);
        }
        Adjacency { start, list }
    }
    /// Number of corners.
    #[inline]
    pub fn len(&self) -> usize {
        self.start.len().saturating_sub(1)
    }
    /// Whether there are no corners.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Neighbours of corner `i`.
    #[inline]
    pub fn of_corner(&self, i: usize) -> &[u32] {
        &self.list[self.start[i] as usize..self.start[i + 1] as usize]
    }
}

/// The lazily built [`Adjacency`] of a polyhedron. Derived data: two caches always compare
/// equal, so polyhedra compare by their topology alone.
#[derive(Clone, Debug, Default)]
pub struct AdjacencyCache(std::sync::OnceLock<Adjacency>);

impl PartialEq for AdjacencyCache {
    fn eq(&self, _: &Self) -> bool {
        true
    }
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
            adjacency: AdjacencyCache::default(),
        }
    }

    /// The corner neighbours as one flat array (built at the first call).
    #[inline]
    pub fn adjacency(&self) -> &Adjacency {
        self.adjacency
            .0
            .get_or_init(|| Adjacency::of(&self.neighbours))
    }

    /// Replaces the corner neighbour lists (and drops their flat copy).
    pub fn set_neighbours(&mut self, neighbours: Vec<Vec<usize>>) {
        self.neighbours = neighbours;
        self.adjacency = AdjacencyCache::default();
    }

    /// Largest distance from the origin of the corner frame to a corner (the library's `farest`
    /// when the frame is centroidal).
    pub fn farthest_corner(&self) -> f64 {
        self.corners.iter().map(|c| c.norm()).fold(0.0, f64::max)
    }
}

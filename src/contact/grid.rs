//! Neighbour search on INIT's cell grid (IXBOXES × IYBOXES × IZBOXES cells of edge BSIZE; facts
//! §4.5 "Cells"). Cell index = ⌊x/B⌋ + ⌊y/B⌋·IX + ⌊z/B⌋·IX·IY, clamped to the grid.
//!
//! The original re-detects a cell once a block in it has moved more than TOLCTC/2 since its last
//! detection. Here the same rhythm drives a Verlet list that cannot miss a contact: candidate pairs
//! are those whose bounding spheres, each grown by `skin/2`, overlap; the list is rebuilt as soon
//! as any block's centroid has moved more than `skin/2` since the last build, so two blocks can
//! approach by at most `skin` between builds and every pair whose spheres touch is in the list.

use crate::geom::Vec3;

/// Reusable cell grid (no allocation once its buffers have grown to the problem size).
#[derive(Clone, Debug, Default)]
pub struct CellGrid {
    dims: [usize; 3],
    bsize: f64,
    /// Start of each cell's items in `items` (prefix sums; len = cells + 1).
    start: Vec<u32>,
    /// Block indices sorted by cell, ascending within a cell.
    items: Vec<u32>,
    /// Cell of each block (u32::MAX for a block not in the grid).
    cell_of: Vec<u32>,
    cursor: Vec<u32>,
}

impl CellGrid {
    /// A grid of `dims` cells of edge `bsize`.
    pub fn new(dims: [usize; 3], bsize: f64) -> Self {
        CellGrid {
            dims: [dims[0].max(1), dims[1].max(1), dims[2].max(1)],
            bsize,
            ..Default::default()
        }
    }

    /// Bytes held by the grid's buffers.
    pub fn memory_bytes(&self) -> usize {
        4 * (self.start.capacity()
            + self.items.capacity()
            + self.cell_of.capacity()
            + self.cursor.capacity())
    }

    /// Cell counts and cell edge the grid was made with.
    pub fn dims_and_size(&self) -> ([usize; 3], f64) {
        (self.dims, self.bsize)
    }

    /// Cell coordinates of a point, clamped to the grid (clamping is 1-Lipschitz, so two points
    /// are never further apart in cells than they are unclamped).
    #[inline]
    pub fn cell_coords(&self, p: &Vec3) -> [usize; 3] {
        let mut c = [0usize; 3];
        for (k, ck) in c.iter_mut().enumerate() {
            let f = (p[k] / self.bsize).floor();
            let hi = (self.dims[k] - 1) as f64;
            *ck = if f.is_nan() || f < 0.0 {
                0
            } else if f > hi {
                self.dims[k] - 1
            } else {
                f as usize
            };
        }
        c
    }

    #[inline]
    fn index(&self, c: [usize; 3]) -> usize {
        c[0] + c[1] * self.dims[0] + c[2] * self.dims[0] * self.dims[1]
    }

    /// Sorts the live blocks into cells by centroid (counting sort: deterministic order).
    pub fn build(&mut self, centres: &[Vec3], live: impl Fn(usize) -> bool) {
        let ncell = self.dims[0] * self.dims[1] * self.dims[2];
        self.start.clear();
        self.start.resize(ncell + 1, 0);
        self.cell_of.clear();
        self.cell_of.resize(centres.len(), u32::MAX);
        for (i, p) in centres.iter().enumerate() {
            if live(i) {
                let ci = self.index(self.cell_coords(p));
                self.cell_of[i] = ci as u32;
                self.start[ci + 1] += 1;
            }
        }
        for k in 0..ncell {
            self.start[k + 1] += self.start[k];
        }
        self.items.clear();
        self.items.resize(self.start[ncell] as usize, 0);
        self.cursor.clear();
        self.cursor.extend_from_slice(&self.start[..ncell]);
        for (i, &ci) in self.cell_of.iter().enumerate() {
            if ci != u32::MAX {
                let slot = &mut self.cursor[ci as usize];
                self.items[*slot as usize] = i as u32;
                *slot += 1;
            }
        }
    }

    /// Appends to `out` every pair (a, b), a < b, of built blocks whose spheres of radius
    /// `radii[i] + skin/2` overlap and that `keep(a, b)` accepts, sorted by (a, b).
    ///
    /// Blocks larger than a cell (radius > BSIZE: shear-box walls, loading plates, ties) are not
    /// searched through the cells: each is tested against every built block directly, so the
    /// cell reach of the others grows only with the largest *small* radius. The pairs and their
    /// order are the same as a search with the overall largest radius would give.
    pub fn pairs(
        &self,
        centres: &[Vec3],
        radii: &[f64],
        skin: f64,
        keep: impl Fn(usize, usize) -> bool,
        out: &mut Vec<(u32, u32)>,
    ) {
        let built = |i: usize| self.cell_of[i] != u32::MAX;
        let large = |i: usize| radii[i] > self.bsize;
        let rmax_small = (0..centres.len())
            .filter(|&i| built(i) && !large(i))
            .map(|i| radii[i])
            .fold(0.0, f64::max);
        let first = out.len();
        let close = |a: usize, b: usize| {
            let lim = radii[a] + radii[b] + skin;
            (centres[a] - centres[b]).norm_squared() <= lim * lim
        };
        for a in 0..centres.len() {
            if !built(a) || large(a) {
                continue;
            }
            let reach = radii[a] + rmax_small + skin;
            let r = (reach / self.bsize).floor() as isize + 1;
            let ca = self.cell_coords(&centres[a]);
            let lo = |k: usize| (ca[k] as isize - r).max(0) as usize;
            let hi = |k: usize| ((ca[k] as isize + r) as usize).min(self.dims[k] - 1);
            for z in lo(2)..=hi(2) {
                for y in lo(1)..=hi(1) {
                    for x in lo(0)..=hi(0) {
                        let ci = self.index([x, y, z]);
                        let (s, e) = (self.start[ci] as usize, self.start[ci + 1] as usize);
                        for &b in &self.items[s..e] {
                            let b = b as usize;
                            if b > a && !large(b) && close(a, b) && keep(a, b) {
                                out.push((a as u32, b as u32));
                            }
                        }
                    }
                }
            }
        }
        for l in (0..centres.len()).filter(|&i| built(i) && large(i)) {
            for b in (0..centres.len()).filter(|&b| built(b) && b != l) {
                // A pair of two large blocks is taken once, from the smaller index.
                if large(b) && b < l {
                    continue;
                }
                let (x, y) = if l < b { (l, b) } else { (b, l) };
                if close(x, y) && keep(x, y) {
                    out.push((x as u32, y as u32));
                }
            }
        }
        out[first..].sort_unstable();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_pairs_equal_brute_force() {
        // Pseudo-random spheres, including some outside the grid (clamped).
        let mut s = 12345u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let n = 400;
        let centres: Vec<Vec3> = (0..n)
            .map(|_| Vec3::new(rnd() * 1.2 - 0.1, rnd(), rnd() * 0.5))
            .collect();
        // Mostly small spheres, every 37th larger than a cell (searched directly).
        let radii: Vec<f64> = (0..n)
            .map(|i| {
                if i % 37 == 5 {
                    0.15 + 0.3 * rnd()
                } else {
                    0.01 + 0.04 * rnd()
                }
            })
            .collect();
        let mut g = CellGrid::new([7, 5, 3], 0.13);
        g.build(&centres, |i| i % 17 != 3);
        let mut got = Vec::new();
        g.pairs(&centres, &radii, 0.01, |_, _| true, &mut got);
        let mut want = Vec::new();
        for a in 0..n {
            for b in a + 1..n {
                if a % 17 == 3 || b % 17 == 3 {
                    continue;
                }
                let l = radii[a] + radii[b] + 0.01;
                if (centres[a] - centres[b]).norm_squared() <= l * l {
                    want.push((a as u32, b as u32));
                }
            }
        }
        assert!(want.len() > 100);
        assert_eq!(got, want);
    }
}

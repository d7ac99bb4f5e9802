//! Closest points between two posed convex polyhedra: Gilbert–Johnson–Keerthi distance on the
//! configuration-space obstacle M = (B + shift) − A, with the support mapping by corner
//! hill-climbing and the Johnson sub-problem solved by Voronoi-region tests (Ericson,
//! *Real-Time Collision Detection*, §5.1.5–5.1.6). This is the "corner/edge/face walk" that finds
//! the nearest points in the Shortest Link Method (engine.md §4.5): the final simplex names the
//! nearest corners, edge or face on each body, and warm-starts the next step.

use super::support::PosedBlock;
use crate::geom::Vec3;

/// Maximum GJK iterations; on reaching it the best point so far is returned (never aborts).
const MAX_ITER: usize = 64;
/// Relative convergence tolerance on |v|² − v·w.
const EPS_REL: f64 = 1e-13;

/// A simplex of up to four Minkowski points with the corner pair that made each.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Simplex {
    pub n: usize,
    pub w: [Vec3; 4],
    pub ia: [u32; 4],
    pub ib: [u32; 4],
    pub lam: [f64; 4],
}

impl Simplex {
    fn empty() -> Self {
        Simplex {
            n: 0,
            w: [Vec3::zeros(); 4],
            ia: [0; 4],
            ib: [0; 4],
            lam: [0.0; 4],
        }
    }
    fn contains(&self, ia: u32, ib: u32) -> bool {
        (0..self.n).any(|k| self.ia[k] == ia && self.ib[k] == ib)
    }
    fn push(&mut self, w: Vec3, ia: u32, ib: u32) {
        self.w[self.n] = w;
        self.ia[self.n] = ia;
        self.ib[self.n] = ib;
        self.lam[self.n] = 0.0;
        self.n += 1;
    }
    /// The point Σ λ w.
    fn point(&self) -> Vec3 {
        let mut v = Vec3::zeros();
        for k in 0..self.n {
            v += self.w[k] * self.lam[k];
        }
        v
    }
}

/// Result of a closest-point query.
#[derive(Clone, Copy, Debug)]
pub(crate) struct GjkOut {
    /// Nearest point on A.
    pub pa: Vec3,
    /// Nearest point on B + shift.
    pub pb: Vec3,
    /// |pb − pa|.
    pub dist: f64,
    /// False when the bodies (with the shift) touch or overlap.
    pub separated: bool,
    /// The final simplex (nearest features).
    pub simplex: Simplex,
    /// Iterations used.
    #[allow(dead_code)]
    pub iterations: u32,
}

/// Closest points between A and B + `shift`. `warm` holds corner pairs of a previous simplex;
/// without it the search starts from the supports along `dir0` (from A towards B). `scale` is a
/// length of the pair (sum of bounding radii) for the absolute tolerances.
pub(crate) fn closest_points(
    a: &PosedBlock,
    b: &PosedBlock,
    shift: &Vec3,
    warm: &[(u32, u32)],
    dir0: &Vec3,
    scale: f64,
) -> GjkOut {
    let tiny2 = (1e-10 * scale).powi(2);
    let mut s = Simplex::empty();
    let (mut ha, mut hb) = (0usize, 0usize);
    for &(ia, ib) in warm.iter().take(4) {
        let (ia_u, ib_u) = (ia as usize, ib as usize);
        if ia_u < a.corners.len() && ib_u < b.corners.len() && !s.contains(ia, ib) {
            s.push(b.corners[ib_u] + shift - a.corners[ia_u], ia, ib);
            ha = ia_u;
            hb = ib_u;
        }
    }
    if s.n == 0 {
        let (ia, _) = a.support(dir0, 0);
        let (ib, _) = b.support(&(-dir0), 0);
        s.push(b.corners[ib] + shift - a.corners[ia], ia as u32, ib as u32);
        ha = ia;
        hb = ib;
    }
    let mut inside = solve(&mut s, scale);
    let mut v = s.point();
    let mut separated = !inside;
    let mut iterations = 0u32;
    if !inside {
        for it in 0..MAX_ITER {
            iterations = it as u32 + 1;
            let vv = v.dot(&v);
            if vv <= tiny2 {
                separated = false;
                break;
            }
            let (ia, _) = a.support(&v, ha);
            let (ib, _) = b.support(&(-v), hb);
            ha = ia;
            hb = ib;
            let w = b.corners[ib] + shift - a.corners[ia];
            if vv - v.dot(&w) <= EPS_REL * vv || s.contains(ia as u32, ib as u32) {
                break;
            }
            let prev = s;
            s.push(w, ia as u32, ib as u32);
            inside = solve(&mut s, scale);
            if inside {
                separated = false;
                break;
            }
            let nv = s.point();
            if nv.dot(&nv) >= vv {
                // No progress (rounding): keep the previous simplex.
                s = prev;
                break;
            }
            v = nv;
        }
    }
    let mut pa = Vec3::zeros();
    let mut pb = Vec3::zeros();
    for k in 0..s.n {
        pa += a.corners[s.ia[k] as usize] * s.lam[k];
        pb += (b.corners[s.ib[k] as usize] + shift) * s.lam[k];
    }
    let v = s.point();
    GjkOut {
        pa,
        pb,
        dist: v.norm(),
        separated: separated && v.dot(&v) > tiny2,
        simplex: s,
        iterations,
    }
}

/// Re-evaluates a stored simplex with the current corners: the closest point of its hull to the
/// origin, and whether it is still optimal (no corner of either body gives a better support).
/// Used by the rough update; `None` means the nearest features changed (full check needed).
pub(crate) fn reevaluate(
    a: &PosedBlock,
    b: &PosedBlock,
    shift: &Vec3,
    warm: &[(u32, u32)],
    scale: f64,
) -> Option<GjkOut> {
    let mut s = Simplex::empty();
    for &(ia, ib) in warm.iter().take(4) {
        let (ia_u, ib_u) = (ia as usize, ib as usize);
        if ia_u >= a.corners.len() || ib_u >= b.corners.len() || s.contains(ia, ib) {
            return None;
        }
        s.push(b.corners[ib_u] + shift - a.corners[ia_u], ia, ib);
    }
    if s.n == 0 || solve(&mut s, scale) {
        return None;
    }
    let v = s.point();
    let vv = v.dot(&v);
    if vv <= (1e-10 * scale).powi(2) {
        return None;
    }
    let (ia, _) = a.support(&v, s.ia[0] as usize);
    let (ib, _) = b.support(&(-v), s.ib[0] as usize);
    let w = b.corners[ib] + shift - a.corners[ia];
    // "Another corner becomes nearest": a support outside the stored features that improves v.
    if vv - v.dot(&w) > 1e-9 * vv && !s.contains(ia as u32, ib as u32) {
        return None;
    }
    let mut pa = Vec3::zeros();
    let mut pb = Vec3::zeros();
    for k in 0..s.n {
        pa += a.corners[s.ia[k] as usize] * s.lam[k];
        pb += (b.corners[s.ib[k] as usize] + shift) * s.lam[k];
    }
    Some(GjkOut {
        pa,
        pb,
        dist: vv.sqrt(),
        separated: true,
        simplex: s,
        iterations: 0,
    })
}

/// Closest point of the simplex to the origin: sets the barycentric weights and drops vertices
/// with zero weight. Returns true when the origin lies inside a (non-degenerate) tetrahedron.
fn solve(s: &mut Simplex, scale: f64) -> bool {
    let mut lam = [0.0f64; 4];
    match s.n {
        1 => lam[0] = 1.0,
        2 => {
            let (l0, l1) = segment(&s.w[0], &s.w[1]);
            lam[0] = l0;
            lam[1] = l1;
        }
        3 => {
            let l = triangle(&s.w[0], &s.w[1], &s.w[2]);
            lam[..3].copy_from_slice(&l);
        }
        4 => match tetrahedron(&s.w, scale) {
            Some(l) => lam = l,
            None => return true,
        },
        _ => {}
    }
    // Compact to the vertices that carry weight.
    let mut m = 0;
    for (k, &l) in lam.iter().enumerate().take(s.n) {
        if l > 0.0 {
            s.w[m] = s.w[k];
            s.ia[m] = s.ia[k];
            s.ib[m] = s.ib[k];
            s.lam[m] = l;
            m += 1;
        }
    }
    if m == 0 {
        s.lam[0] = 1.0;
        m = 1;
    }
    s.n = m;
    false
}

/// Barycentric weights of the closest point to the origin on segment ab.
fn segment(a: &Vec3, b: &Vec3) -> (f64, f64) {
    let ab = b - a;
    let l2 = ab.dot(&ab);
    if l2 <= 0.0 {
        return (1.0, 0.0);
    }
    let t = (-a.dot(&ab) / l2).clamp(0.0, 1.0);
    (1.0 - t, t)
}

/// Barycentric weights of the closest point to the origin on triangle abc (Ericson §5.1.5).
pub(crate) fn triangle(a: &Vec3, b: &Vec3, c: &Vec3) -> [f64; 3] {
    let ab = b - a;
    let ac = c - a;
    let ap = -a;
    let d1 = ab.dot(&ap);
    let d2 = ac.dot(&ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return [1.0, 0.0, 0.0];
    }
    let bp = -b;
    let d3 = ab.dot(&bp);
    let d4 = ac.dot(&bp);
    if d3 >= 0.0 && d4 <= d3 {
        return [0.0, 1.0, 0.0];
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 && d1 - d3 > 0.0 {
        let v = d1 / (d1 - d3);
        return [1.0 - v, v, 0.0];
    }
    let cp = -c;
    let d5 = ab.dot(&cp);
    let d6 = ac.dot(&cp);
    if d6 >= 0.0 && d5 <= d6 {
        return [0.0, 0.0, 1.0];
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 && d2 - d6 > 0.0 {
        let w = d2 / (d2 - d6);
        return [1.0 - w, 0.0, w];
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 && (d4 - d3) + (d5 - d6) > 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return [0.0, 1.0 - w, w];
    }
    let denom = va + vb + vc;
    if denom > 0.0 && va >= 0.0 && vb >= 0.0 && vc >= 0.0 {
        let v = vb / denom;
        let w = vc / denom;
        return [1.0 - v - w, v, w];
    }
    // Degenerate (collinear) triangle, or rounding left no region: best of the three edges.
    let mut best = [1.0, 0.0, 0.0];
    let mut bd = a.dot(a);
    for (i, j) in [(0usize, 1usize), (0, 2), (1, 2)] {
        let p = [a, b, c];
        let (li, lj) = segment(p[i], p[j]);
        let q = p[i] * li + p[j] * lj;
        let d = q.dot(&q);
        if d < bd {
            bd = d;
            best = [0.0; 3];
            best[i] = li;
            best[j] = lj;
        }
    }
    best
}

/// Barycentric weights of the closest point to the origin on a tetrahedron, or `None` when the
/// origin is inside it (Ericson §5.1.6).
fn tetrahedron(w: &[Vec3; 4], scale: f64) -> Option<[f64; 4]> {
    // Faces as (vertex indices, opposite vertex).
    const FACES: [([usize; 3], usize); 4] = [
        ([0, 1, 2], 3),
        ([0, 2, 3], 1),
        ([0, 3, 1], 2),
        ([1, 3, 2], 0),
    ];
    let det = (w[1] - w[0]).dot(&(w[2] - w[0]).cross(&(w[3] - w[0])));
    let degenerate = det.abs() <= 1e-14 * scale.powi(3).max(f64::MIN_POSITIVE);
    let mut any_outside = false;
    let mut best: Option<([f64; 4], f64)> = None;
    for (f, opp) in FACES {
        let (p, q, r) = (&w[f[0]], &w[f[1]], &w[f[2]]);
        let nrm = (q - p).cross(&(r - p));
        let so = -p.dot(&nrm);
        let sd = (w[opp] - p).dot(&nrm);
        let outside = degenerate || so * sd < 0.0;
        if !outside {
            continue;
        }
        any_outside = true;
        let l = triangle(p, q, r);
        let pt = p * l[0] + q * l[1] + r * l[2];
        let d = pt.dot(&pt);
        if best.is_none_or(|(_, bd)| d < bd) {
            let mut lam = [0.0; 4];
            lam[f[0]] = l[0];
            lam[f[1]] = l[1];
            lam[f[2]] = l[2];
            best = Some((lam, d));
        }
    }
    if !any_outside {
        return None;
    }
    best.map(|(l, _)| l)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Triangle sub-problem: the closest point of a triangle to the origin lies on its interior,
    /// an edge or a vertex (Ericson §5.1.5): checked against a dense barycentric scan.
    #[test]
    fn triangle_matches_scan() {
        let tris = [
            [
                Vec3::new(1.0, -1.0, 0.5),
                Vec3::new(1.0, 1.0, 0.5),
                Vec3::new(1.0, 0.0, -2.0),
            ],
            [
                Vec3::new(1.0, 1.0, 1.0),
                Vec3::new(2.0, 1.0, 1.0),
                Vec3::new(1.0, 3.0, 1.0),
            ],
            [
                Vec3::new(-1.0, 2.0, 0.3),
                Vec3::new(1.0, 2.0, 0.3),
                Vec3::new(0.0, 2.0, 5.0),
            ],
        ];
        for t in tris {
            let l = triangle(&t[0], &t[1], &t[2]);
            let p = t[0] * l[0] + t[1] * l[1] + t[2] * l[2];
            let mut best = f64::INFINITY;
            let n = 400;
            for i in 0..=n {
                for j in 0..=(n - i) {
                    let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
                    let q = t[0] * (1.0 - u - v) + t[1] * u + t[2] * v;
                    best = best.min(q.norm());
                }
            }
            assert!(p.norm() <= best + 1e-9, "{} vs {}", p.norm(), best);
            assert!((l.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        }
    }
}

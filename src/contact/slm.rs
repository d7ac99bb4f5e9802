//! Shortest Link Method (Nezami et al. 2006; thesis §2.5.2; engine.md §4.5): pull the bodies apart,
//! find the shortest link between them, move back, and put the common plane through the link's
//! midpoint, normal to it. gap = 2 × (distance of B's point from the plane), negative for overlap.

use super::gjk::{self, GjkOut};
use super::support::{PosedBlock, gap_along};
use super::types::{DetectParams, FeatureKind, PairHistory, PlaneResult};
use super::{CommonPlane, CpMethod, fcp};
use crate::geom::Vec3;

/// Re-pulls along the newest normal at most this many times (the original's outer loop of 10).
const MAX_REFINE: usize = 10;
/// Doublings of the separation before giving up (the separation is also capped at a length
/// that certainly separates the bodies, so this is a guard).
const MAX_DOUBLING: usize = 60;

/// The pulled-apart search's separation for a pair (engine.md §4.5): 10·TOLCTC at the first cycle of
/// a RUNN; otherwise max(TOLCTC, s) with s the sum of the last step moves, and for a pair in real
/// contact s + |gap| when s > |gap|, else 2|gap|.
pub fn separation(warm: Option<&PairHistory>, p: &DetectParams) -> f64 {
    if p.first_cycle {
        return 10.0 * p.tolctc;
    }
    let mut s = p.tolctc.max(p.step_moves);
    if let Some(h) = warm
        && h.gap < 0.0
    {
        let g = -h.gap;
        s = if s > g { s + g } else { 2.0 * g };
    }
    s
}

fn unit_or(v: Vec3, fallback: Vec3) -> Vec3 {
    let n = v.norm();
    if n > 0.0 && n.is_finite() {
        v / n
    } else {
        fallback
    }
}

/// Full SLM search, warm-started from `warm` (old normal and nearest features) when given.
pub(crate) fn common_plane(
    a: &PosedBlock,
    b: &PosedBlock,
    warm: Option<&PairHistory>,
    p: &DetectParams,
) -> PlaneResult {
    let scale = (a.radius + b.radius).max(f64::MIN_POSITIVE);
    let link = b.centroid - a.centroid;
    let x_axis = Vec3::new(1.0, 0.0, 0.0);
    let mut d = unit_or(link, x_axis);
    let mut feats = [(0u32, 0u32); 4];
    let mut nf = 0usize;
    if let Some(h) = warm {
        if h.normal.iter().all(|c| c.is_finite()) && h.normal.norm() > 0.5 {
            d = h.normal.normalize();
        }
        if h.method == CpMethod::Slm {
            for (k, f) in h.feature_pairs().enumerate() {
                feats[k] = f;
                nf = k + 1;
            }
        }
    }

    // A pair that was apart is most likely still apart: the shortest link directly.
    if let Some(h) = warm
        && !p.first_cycle
        && h.gap >= 0.0
    {
        let g = gjk::closest_points(a, b, &Vec3::zeros(), &feats[..nf], &d, scale);
        if g.separated {
            return direct(&g);
        }
    }

    let mut search = Search {
        a,
        b,
        scale,
        s: separation(warm, p),
        // Pulling B by more than this along any direction certainly separates the bodies.
        smax: link.norm() + scale + p.tolctc,
        feats,
        nf,
    };
    let (mut best, converged) = match search.pull(d, MAX_REFINE) {
        Phase::Direct(r) => return r,
        Phase::Planes(best, converged) => (best, converged),
    };
    if (!converged || warm.is_none())
        && let Some(bst) = &best
    {
        // A new overlapping pair (pulled along the line of centroids), or re-pulls settling
        // slowly near a corner or edge of the obstacle: climb the candidate planes of the Fast
        // Common Plane from here, then pull along the best one.
        let (ha, hb) = bst.history.hints();
        let n0 = bst.plane.normal;
        let (g0, ia, ib) = gap_along(a, b, &n0, ha, hb);
        let (g2, n2, _, _) = fcp::climb(a, b, n0, g0, ia, ib, MAX_REFINE, f64::INFINITY, true);
        if g2 > bst.gap + 1e-14 * scale {
            search.s = search.s.max(-2.0 * g2);
            match search.pull(n2, 3) {
                Phase::Direct(r) => return r,
                Phase::Planes(Some(r), _) if r.gap > bst.gap => best = Some(r),
                Phase::Planes(..) => {}
            }
        }
    }
    best.unwrap_or_else(|| fallback(a, b, &d, search.s))
}

enum Phase {
    /// The bodies are apart: the exact shortest link.
    Direct(PlaneResult),
    /// The best pulled-apart plane found, and whether the normal stopped turning.
    Planes(Option<PlaneResult>, bool),
}

struct Search<'a, 'b> {
    a: &'a PosedBlock<'b>,
    b: &'a PosedBlock<'b>,
    scale: f64,
    s: f64,
    smax: f64,
    feats: [(u32, u32); 4],
    nf: usize,
}

impl Search<'_, '_> {
    /// Pull apart along `d`, find the nearest points, move back; re-pull along the new normal
    /// up to `iters` times until it stops turning. Keeps the plane with the largest gap.
    fn pull(&mut self, mut d: Vec3, iters: usize) -> Phase {
        let (a, b, scale) = (self.a, self.b, self.scale);
        let mut best: Option<PlaneResult> = None;
        for _ in 0..iters {
            let mut g = gjk::closest_points(a, b, &(d * self.s), &self.feats[..self.nf], &d, scale);
            for _ in 0..MAX_DOUBLING {
                if g.separated || self.s >= self.smax {
                    break;
                }
                self.s = (2.0 * self.s).min(self.smax);
                g = gjk::closest_points(a, b, &(d * self.s), &self.feats[..self.nf], &d, scale);
            }
            if !g.separated {
                return Phase::Planes(best, false);
            }
            let n = (g.pb - g.pa) / g.dist;
            let pb = g.pb - d * self.s;
            let gap = n.dot(&(pb - g.pa));
            self.nf = g.simplex.n;
            for k in 0..self.nf {
                self.feats[k] = (g.simplex.ia[k], g.simplex.ib[k]);
            }
            if gap > 0.0 {
                // Apart without the pull: the SLM's fixed point is the shortest link itself.
                let g2 =
                    gjk::closest_points(a, b, &Vec3::zeros(), &self.feats[..self.nf], &n, scale);
                if g2.separated {
                    return Phase::Direct(direct(&g2));
                }
            }
            let r = PlaneResult {
                plane: CommonPlane {
                    normal: n,
                    point: (g.pa + pb) * 0.5,
                },
                gap,
                history: history_of(&g, n, gap, d, self.s),
            };
            let mut turned = n.dot(&d) < 1.0 - 1e-13;
            if turned && g.simplex.n == 3 {
                // Nearest features span a face of the obstacle, which fixes n. Pulling along n
                // instead would keep n (and the gap) if the origin's foot point on that face
                // lies inside it: test the shifted triangle instead of running GJK again.
                let shift = n * self.s - d * self.s;
                let w = &g.simplex.w;
                let l = gjk::triangle(&(w[0] + shift), &(w[1] + shift), &(w[2] + shift));
                if l.iter().all(|&x| x > 0.0) {
                    turned = false;
                }
            }
            if best.as_ref().is_none_or(|bst| gap > bst.gap) {
                best = Some(r);
            }
            if !turned {
                return Phase::Planes(best, true);
            }
            // Re-pull along the new normal: the pull then no longer biases the plane.
            d = n;
        }
        Phase::Planes(best, false)
    }
}

/// Rough update: re-solve the stored features (same pull), or `None` if they no longer hold.
pub(crate) fn rough(a: &PosedBlock, b: &PosedBlock, h: &PairHistory) -> Option<PlaneResult> {
    let scale = (a.radius + b.radius).max(f64::MIN_POSITIVE);
    let mut feats = [(0u32, 0u32); 4];
    let mut nf = 0;
    for (k, f) in h.feature_pairs().enumerate() {
        feats[k] = f;
        nf = k + 1;
    }
    let shift = h.pull_dir * h.pull;
    let g = gjk::reevaluate(a, b, &shift, &feats[..nf], scale)?;
    let n = (g.pb - g.pa) / g.dist;
    let pb = g.pb - shift;
    let gap = n.dot(&(pb - g.pa));
    Some(PlaneResult {
        plane: CommonPlane {
            normal: n,
            point: (g.pa + pb) * 0.5,
        },
        gap,
        history: history_of(&g, n, gap, h.pull_dir, h.pull),
    })
}

fn direct(g: &GjkOut) -> PlaneResult {
    let n = (g.pb - g.pa) / g.dist;
    PlaneResult {
        plane: CommonPlane {
            normal: n,
            point: (g.pa + g.pb) * 0.5,
        },
        gap: g.dist,
        history: history_of(g, n, g.dist, n, 0.0),
    }
}

fn history_of(g: &GjkOut, n: Vec3, gap: f64, pull_dir: Vec3, pull: f64) -> PairHistory {
    let mut features = [[0u32; 2]; 4];
    for (k, f) in features.iter_mut().enumerate().take(g.simplex.n) {
        *f = [g.simplex.ia[k], g.simplex.ib[k]];
    }
    PairHistory {
        method: CpMethod::Slm,
        normal: n,
        gap,
        pull_dir,
        pull,
        n_features: g.simplex.n as u8,
        features,
        kind_a: FeatureKind::Unknown,
        kind_b: FeatureKind::Unknown,
    }
}

/// Last resort when no separation was found (degenerate input): the plane normal to `d`
/// bisecting the two supporting planes.
fn fallback(a: &PosedBlock, b: &PosedBlock, d: &Vec3, s: f64) -> PlaneResult {
    let (gap, ia, ib) = gap_along(a, b, d, 0, 0);
    let mid = (a.corners[ia] + b.corners[ib]) * 0.5;
    let level = (d.dot(&a.corners[ia]) + d.dot(&b.corners[ib])) * 0.5;
    let point = mid + d * (level - d.dot(&mid));
    let mut features = [[0u32; 2]; 4];
    features[0] = [ia as u32, ib as u32];
    PlaneResult {
        plane: CommonPlane { normal: *d, point },
        gap,
        history: PairHistory {
            method: CpMethod::Slm,
            normal: *d,
            gap,
            pull_dir: *d,
            pull: s,
            n_features: 1,
            features,
            kind_a: FeatureKind::Unknown,
            kind_b: FeatureKind::Unknown,
        },
    }
}

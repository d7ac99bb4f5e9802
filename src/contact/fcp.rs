//! Fast Common Plane (Nezami et al. 2004; thesis §2.5.2, Fig. 2.5; engine.md §4.5): starting from the
//! plane normal to the line of centroids (or the old plane), compare candidate planes built from
//! the two nearest corners — normal to the line between them, parallel to a face of A or of B,
//! parallel to an edge of each, or to an edge and the other corner — keep the one with the
//! largest gap, and repeat from its nearest corners up to 10 times.

use super::support::{PosedBlock, gap_along};
use super::types::{DetectParams, FeatureKind, PairHistory, PlaneResult};
use super::{CommonPlane, CpMethod};
use crate::geom::Vec3;

/// Candidate rounds (engine.md §4.5: "repeats up to 10 times").
const MAX_ROUNDS: usize = 10;

/// Full FCP search. Pairs with gap > 20·TOLCTC are reported with that gap; the caller's state
/// rule (gap ≥ 3·TOLCTC → none) then drops them.
pub(crate) fn common_plane(
    a: &PosedBlock,
    b: &PosedBlock,
    warm: Option<&PairHistory>,
    p: &DetectParams,
) -> PlaneResult {
    let link = b.centroid - a.centroid;
    let mut n = if link.norm() > 0.0 {
        link.normalize()
    } else {
        Vec3::new(1.0, 0.0, 0.0)
    };
    let (mut ha, mut hb) = (0usize, 0usize);
    if let Some(h) = warm {
        if h.normal.iter().all(|c| c.is_finite()) && h.normal.norm() > 0.5 {
            n = h.normal.normalize();
        }
        if h.method == CpMethod::Fcp {
            (ha, hb) = h.hints();
        }
    }
    let (gap, ia, ib) = gap_along(a, b, &n, ha, hb);
    let (mut gap, mut n, mut ia, mut ib) = climb(
        a,
        b,
        n,
        gap,
        ia,
        ib,
        MAX_ROUNDS,
        20.0 * p.tolctc,
        warm.is_none(),
    );
    if gap < 0.0 && warm.is_some_and(|h| h.gap >= 0.0) {
        // About to declare a new real contact: confirm with the wider candidate set.
        (gap, n, ia, ib) = climb(a, b, n, gap, ia, ib, MAX_ROUNDS, 20.0 * p.tolctc, true);
    }
    result(a, b, n, gap, ia, ib)
}

/// Rough update: the old plane normal with the stored nearest corners; `None` if another corner
/// has become nearest.
pub(crate) fn rough(a: &PosedBlock, b: &PosedBlock, h: &PairHistory) -> Option<PlaneResult> {
    let (ha, hb) = h.hints();
    if ha >= a.corners.len() || hb >= b.corners.len() || h.n_features == 0 {
        return None;
    }
    let n = h.normal;
    let (gap, ia, ib) = gap_along(a, b, &n, ha, hb);
    if ia != ha || ib != hb {
        return None;
    }
    Some(result(a, b, n, gap, ia, ib))
}

fn result(a: &PosedBlock, b: &PosedBlock, n: Vec3, gap: f64, ia: usize, ib: usize) -> PlaneResult {
    let (va, vb) = (a.corners[ia], b.corners[ib]);
    let mid = (va + vb) * 0.5;
    let level = (n.dot(&va) + n.dot(&vb)) * 0.5;
    let point = mid + n * (level - n.dot(&mid));
    let mut features = [[0u32; 2]; 4];
    features[0] = [ia as u32, ib as u32];
    PlaneResult {
        plane: CommonPlane { normal: n, point },
        gap,
        history: PairHistory {
            method: CpMethod::Fcp,
            normal: n,
            gap,
            pull_dir: n,
            pull: 0.0,
            n_features: 1,
            features,
            kind_a: FeatureKind::Unknown,
            kind_b: FeatureKind::Unknown,
        },
    }
}

/// Candidate rounds of the FCP from normal `n` (gap `gap`, nearest corners `ia`, `ib`): each
/// round compares the candidate planes of the nearest corners and moves to the one with the
/// largest gap; stops when none is better, after `rounds`, or once gap > `stop_gap`.
/// Returns (gap, normal, nearest corner of A, nearest corner of B).
#[allow(clippy::too_many_arguments)]
pub(crate) fn climb(
    a: &PosedBlock,
    b: &PosedBlock,
    mut n: Vec3,
    mut gap: f64,
    mut ia: usize,
    mut ib: usize,
    rounds: usize,
    stop_gap: f64,
    extended: bool,
) -> (f64, Vec3, usize, usize) {
    let scale = (a.radius + b.radius).max(f64::MIN_POSITIVE);
    let tol = 1e-14 * scale;
    for _ in 0..rounds {
        if gap > stop_gap {
            break;
        }
        let mut best = (gap, n, ia, ib);
        let cur = (n, ia, ib);
        let consider = |best: &mut (f64, Vec3, usize, usize), c: Vec3, face: bool| {
            let len = c.norm();
            if len <= 1e-12 * scale || !len.is_finite() {
                return;
            }
            let mut c = c / len;
            if c.dot(&cur.0) < 0.0 {
                if face {
                    return;
                }
                c = -c;
            }
            let (g, ja, jb) = gap_along(a, b, &c, cur.1, cur.2);
            if g > best.0 + tol {
                *best = (g, c, ja, jb);
            }
        };
        let va = a.corners[ia];
        let vb = b.corners[ib];
        let l = vb - va;
        // 1. normal to the line between the nearest corners.
        consider(&mut best, l, false);
        // 2. parallel to a face of A at its nearest corner, or of B at its nearest corner
        //    (faces touching the corner or one of its neighbours: the nearest corner along a
        //    tilted plane is often one edge away from the face that will carry the contact).
        let near = |blk: &PosedBlock, v: usize, face: &[usize]| {
            face.iter()
                .any(|c| *c == v || blk.topology.neighbours[v].contains(c))
        };
        for (f, face) in a.topology.faces.iter().enumerate() {
            if near(a, ia, face) {
                consider(&mut best, a.face_plane(f).0, true);
            }
        }
        for (f, face) in b.topology.faces.iter().enumerate() {
            if near(b, ib, face) {
                consider(&mut best, -b.face_plane(f).0, true);
            }
        }
        // 3. parallel to an edge of each; 4. parallel to an edge and the other nearest corner.
        for &ja in &a.topology.neighbours[ia] {
            let ea = a.corners[ja] - va;
            for &jb in &b.topology.neighbours[ib] {
                consider(&mut best, ea.cross(&(b.corners[jb] - vb)), false);
            }
            let e = ea.normalize();
            consider(&mut best, l - e * l.dot(&e), false);
        }
        for &jb in &b.topology.neighbours[ib] {
            let e = (b.corners[jb] - vb).normalize();
            consider(&mut best, l - e * l.dot(&e), false);
        }
        // Edges one step further out, against the other nearest corner's edges: only when the
        // candidates above found nothing better, and only if asked (new pairs, new contacts).
        if extended && best.0 <= gap + tol {
            for &ja in &a.topology.neighbours[ia] {
                for &ka in &a.topology.neighbours[ja] {
                    if ka == ia {
                        continue;
                    }
                    let ea = a.corners[ka] - a.corners[ja];
                    for &jb in &b.topology.neighbours[ib] {
                        consider(&mut best, ea.cross(&(b.corners[jb] - vb)), false);
                    }
                }
            }
            for &jb in &b.topology.neighbours[ib] {
                for &kb in &b.topology.neighbours[jb] {
                    if kb == ib {
                        continue;
                    }
                    let eb = b.corners[kb] - b.corners[jb];
                    for &ja in &a.topology.neighbours[ia] {
                        consider(&mut best, (a.corners[ja] - va).cross(&eb), false);
                    }
                }
            }
        }
        if best.0 <= gap + tol {
            break;
        }
        (gap, n, ia, ib) = best;
    }
    (gap, n, ia, ib)
}

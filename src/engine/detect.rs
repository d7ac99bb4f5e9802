//! Block–block detection behind one function, [`detect_blocks`]: the engine's adapter to the
//! common-plane search of `contact::pair` (Shortest Link Method or Fast Common Plane, warm-started
//! from the pair's last history; engine.md §4.5–4.6).

use super::body::Block;
use crate::contact::{
    ContactGeometry, ContactState, CpMethod, DetectParams, PairHistory, PosedBlock,
    detect_pair_into, rough_update_into,
};

/// The motion budget of a pair that a full SLM check found apart at the exact shortest-link
/// distance `dist` (`pull` = 0): 0.99 × (dist − 3·TOLCTC), never negative.
///
/// Why a skipped check cannot change a result: a rigid motion moves the points of a convex
/// block by at most its largest corner move (|t + (R − I)(x − c)| is convex in x, so its
/// maximum over the hull is at a corner), so the distance of two blocks falls by at most the
/// sum of their corner moves (`step_move`). While that sum, accumulated since the check, stays
/// below the budget, the distance stays above 3·TOLCTC, and a cold full check (no warm start:
/// the pair was discarded) pulling by s = TOLCTC < D/2 finds the bodies apart, takes the
/// direct shortest link and discards the pair again (engine.md §4.5 states). The 1% margin
/// covers GJK's relative tolerance (10⁻¹³).
pub fn separated_clearance(dist: f64, tolctc: f64) -> f64 {
    (0.99 * (dist - 3.0 * tolctc)).max(0.0)
}

/// Detects the common plane of two blocks (A = `a`, B = `b`), writing plane, gap and points
/// into `out` and the warm start for the next step into `warm`. Returns `false` when the pair
/// is discarded (engine.md §4.5 "States": not real, not potential).
///
/// The original's rhythm (engine.md §4.2 steps 4, 8, 10): a full check when the pair's blocks have
/// moved more than TOLCTC/2 in total since the pair's last full check (`moved`, reset here),
/// at c = 0, or for a new pair; otherwise the rough update from the stored nearest features,
/// which itself falls back to a full check when it cannot vouch for the result.
///
/// `clearance` is set when the pair is discarded by a full check that found the bodies apart
/// (the exact shortest link, distance D): how much further the two blocks may move before a
/// full check could find anything but "apart beyond 3·TOLCTC" ([`separated_clearance`]); 0
/// otherwise.
pub fn detect_blocks(
    a: &Block,
    b: &Block,
    warm: &mut Option<PairHistory>,
    moved: &mut f64,
    clearance: &mut f64,
    params: &DetectParams,
    out: &mut ContactGeometry,
) -> bool {
    let pa = PosedBlock::new(&a.shape, &a.world_corners, a.position, a.radius);
    let pb = PosedBlock::new(&b.shape, &b.world_corners, b.position, b.radius);
    let mut p = *params;
    p.step_moves = a.step_move + b.step_move;
    *moved += p.step_moves;
    // Both forms write the contact points straight into the slot's buffer; a rough update
    // that gives up leaves it untouched.
    let rough = match warm.as_ref() {
        Some(h) if !p.first_cycle && *moved <= 0.5 * p.tolctc => {
            rough_update_into(&pa, &pb, h, &p, &mut out.points)
        }
        _ => None,
    };
    let (r, full) = match rough {
        Some(r) => (r, false),
        None => {
            *moved = 0.0;
            (
                detect_pair_into(&pa, &pb, warm.as_ref(), &p, &mut out.points),
                true,
            )
        }
    };
    *clearance = 0.0;
    match r.state {
        ContactState::None => {
            if full && r.history.method == CpMethod::Slm && r.history.pull == 0.0 {
                *clearance = separated_clearance(r.gap, p.tolctc);
            }
            *warm = None;
            false
        }
        ContactState::Real | ContactState::Potential => {
            out.plane = r.plane;
            out.gap = r.gap;
            *warm = Some(r.history);
            true
        }
    }
}

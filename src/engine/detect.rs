//! Block–block detection behind one function, [`detect_blocks`]: the engine's adapter to the
//! common-plane search of `contact::pair` (Shortest Link Method or Fast Common Plane, warm-started
//! from the pair's last history; engine.md §4.5–4.6).

use super::body::Block;
use crate::contact::{
    ContactGeometry, ContactState, DetectParams, PairHistory, PosedBlock, detect_pair, rough_update,
};

/// Detects the common plane of two blocks (A = `a`, B = `b`), writing plane, gap and points
/// into `out` and the warm start for the next step into `warm`. Returns `false` when the pair
/// is discarded (engine.md §4.5 "States": not real, not potential).
///
/// The original's rhythm (engine.md §4.2 steps 4, 8, 10): a full check when the pair's blocks have
/// moved more than TOLCTC/2 in total since the pair's last full check (`moved`, reset here),
/// at c = 0, or for a new pair; otherwise the rough update from the stored nearest features,
/// which itself falls back to a full check when it cannot vouch for the result.
pub fn detect_blocks(
    a: &Block,
    b: &Block,
    warm: &mut Option<PairHistory>,
    moved: &mut f64,
    params: &DetectParams,
    out: &mut ContactGeometry,
) -> bool {
    let pa = PosedBlock::new(&a.shape, &a.world_corners, a.position, a.radius);
    let pb = PosedBlock::new(&b.shape, &b.world_corners, b.position, b.radius);
    let mut p = *params;
    p.step_moves = a.step_move + b.step_move;
    *moved += p.step_moves;
    let rough = match warm.as_ref() {
        Some(h) if !p.first_cycle && *moved <= 0.5 * p.tolctc => rough_update(&pa, &pb, h, &p),
        _ => None,
    };
    let r = match rough {
        Some(r) => r,
        None => {
            *moved = 0.0;
            detect_pair(&pa, &pb, warm.as_ref(), &p)
        }
    };
    match r.state {
        ContactState::None => {
            *warm = None;
            false
        }
        ContactState::Real | ContactState::Potential => {
            // Field by field, the points by their count: the same value as `*out = r.geometry`
            // without copying the 20-point room (a memcpy of ~700 bytes per pair per cycle).
            out.plane = r.geometry.plane;
            out.gap = r.geometry.gap;
            out.points.copy_from(&r.geometry.points);
            *warm = Some(r.history);
            true
        }
    }
}

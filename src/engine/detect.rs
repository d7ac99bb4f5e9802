//! Block–block detection behind one function, [`detect_blocks`]: the engine's adapter to the
//! common-plane search of `contact::pair` (Shortest Link Method or Fast Common Plane, warm-started
//! from the pair's last history; engine.md §4.5–4.6).

use super::body::Block;
use crate::contact::{
    ContactGeometry, ContactState, CpMethod, DetectParams, PairHistory, PosedBlock,
    detect_pair_into, rough_update_into,
};
use crate::geom::Vec3;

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
/// `b_shift` takes B to its image nearest to A across periodic boundaries (PBND): B's corners
/// and centroid are moved by it for the check (into a per-thread buffer, reused); detection is
/// translation invariant, so the pair's history stays valid whichever image it was found with.
///
/// `clearance` is set when the pair is discarded by a full check that found the bodies apart
/// (the exact shortest link, distance D): how much further the two blocks may move before a
/// full check could find anything but "apart beyond 3·TOLCTC" ([`separated_clearance`]); 0
/// otherwise.
#[allow(clippy::too_many_arguments)]
pub fn detect_blocks(
    a: &Block,
    b: &Block,
    b_shift: Option<Vec3>,
    warm: &mut Option<PairHistory>,
    moved: &mut f64,
    clearance: &mut f64,
    params: &DetectParams,
    out: &mut ContactGeometry,
) -> bool {
    let pa = PosedBlock::new(&a.shape, &a.world_corners, a.position, a.radius);
    let Some(sh) = b_shift else {
        let pb = PosedBlock::new(&b.shape, &b.world_corners, b.position, b.radius);
        return detect_posed(
            &pa,
            &pb,
            a.step_move + b.step_move,
            warm,
            moved,
            clearance,
            params,
            out,
        );
    };
    IMAGE_CORNERS.with_borrow_mut(|buf| {
        buf.clear();
        buf.extend(b.world_corners.iter().map(|c| c + sh));
        let pb = PosedBlock::new(&b.shape, buf, b.position + sh, b.radius);
        detect_posed(
            &pa,
            &pb,
            a.step_move + b.step_move,
            warm,
            moved,
            clearance,
            params,
            out,
        )
    })
}

thread_local! {
    /// The corners of a block's periodic image, for [`detect_blocks`] (grown once per thread).
    static IMAGE_CORNERS: std::cell::RefCell<Vec<Vec3>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// [`detect_blocks`] on the posed blocks; `step_moves` is the sum of both blocks' last step
/// moves.
#[allow(clippy::too_many_arguments)]
fn detect_posed(
    pa: &PosedBlock<'_>,
    pb: &PosedBlock<'_>,
    step_moves: f64,
    warm: &mut Option<PairHistory>,
    moved: &mut f64,
    clearance: &mut f64,
    params: &DetectParams,
    out: &mut ContactGeometry,
) -> bool {
    let (pa, pb) = (*pa, *pb);
    let mut p = *params;
    p.step_moves = step_moves;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::integrate::refresh_corners;
    use crate::engine::scenario::random_stone;
    use nalgebra::UnitQuaternion;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The skip's premise (`separated_clearance`): after random rigid motions whose largest
    /// corner moves sum to less than the budget, a cold full check still finds the pair apart
    /// beyond 3·TOLCTC and discards it (the moves approach B to A along the line of centres).
    #[test]
    fn a_pair_moved_within_its_clearance_is_still_discarded() {
        let tolctc = 1.8e-3;
        let params = DetectParams::new(tolctc, 0.15);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut tested = 0;
        for _ in 0..200 {
            let pa = random_stone(&mut rng, 0.04, 20);
            let pb = random_stone(&mut rng, 0.04, 20);
            let ra = UnitQuaternion::from_scaled_axis(Vec3::new(rng.random(), rng.random(), 1.0));
            let mut a = Block::new(&pa, Vec3::zeros(), ra, 0, 2650.0, tolctc);
            let dir = Vec3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                0.5,
            )
            .normalize();
            let sep = a.radius + rng.random_range(0.0..0.03);
            let mut b = Block::new(
                &pb,
                dir * sep,
                UnitQuaternion::identity(),
                0,
                2650.0,
                tolctc,
            );
            let (mut warm, mut moved, mut clear) = (None, 0.0, 0.0);
            let mut out = empty_geometry();
            if detect_blocks(
                &a, &b, None, &mut warm, &mut moved, &mut clear, &params, &mut out,
            ) || clear <= 0.0
            {
                continue;
            }
            tested += 1;
            // Random small rigid motions of both blocks, stopped before the budget is spent.
            let mut spent = 0.0;
            loop {
                let (mut a2, mut b2) = (a.clone(), b.clone());
                // B approaches A along the line of centres; both also wander and turn.
                b2.position -= dir * (0.03 * clear);
                for blk in [&mut a2, &mut b2] {
                    let wander = Vec3::new(
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-1.0..1.0),
                    );
                    blk.position += wander * (0.01 * clear);
                    blk.orientation = UnitQuaternion::from_scaled_axis(
                        Vec3::new(rng.random(), rng.random(), rng.random()) * 0.02,
                    ) * blk.orientation;
                    refresh_corners(blk);
                }
                let mv = a2.step_move + b2.step_move;
                if spent + mv >= clear {
                    break;
                }
                spent += mv;
                a = a2;
                b = b2;
                let (mut w2, mut m2, mut c2) = (None, 0.0, 0.0);
                let mut o2 = empty_geometry();
                assert!(
                    !detect_blocks(&a, &b, None, &mut w2, &mut m2, &mut c2, &params, &mut o2),
                    "moved {spent} within the clearance {clear}, yet the pair was kept"
                );
            }
        }
        assert!(tested > 50, "only {tested} separated pairs were drawn");
    }

    fn empty_geometry() -> ContactGeometry {
        ContactGeometry {
            plane: crate::contact::CommonPlane {
                normal: Vec3::zeros(),
                point: Vec3::zeros(),
            },
            gap: f64::INFINITY,
            points: crate::contact::ContactPoints::new(),
        }
    }

    #[test]
    fn the_clearance_is_the_distance_beyond_three_tolerances_less_one_percent() {
        assert_eq!(separated_clearance(0.01, 1e-3), 0.99 * 0.007);
        assert_eq!(separated_clearance(2e-3, 1e-3), 0.0);
    }
}

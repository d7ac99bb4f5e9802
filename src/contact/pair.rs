//! The pair-level API the engine calls: a full check ([`detect_pair`], engine.md §4.5 "full
//! detection") and the cheap per-cycle [`rough_update`] from the stored nearest features, with
//! the contact states (real, potential, none) and the history a pair carries between steps.
//! Both are pure functions of their inputs and never allocate.

use super::support::PosedBlock;
use super::types::{
    ContactState, DetectParams, FeatureKind, PairHistory, PairOutcome, PlaneResult,
};
use super::{CommonPlane, ContactGeometry, ContactPoints, CpMethod, fcp, overlap, points, slm};

/// Full check of the pair (A, B): the common plane by the chosen method (warm-started from
/// `warm` when given), the contact state (gap < 0 real, gap < 3·TOLCTC potential, else none;
/// FCP drops gap > 20·TOLCTC), and contact points for a real contact (engine.md §4.5–4.6).
pub fn detect_pair(
    a: &PosedBlock,
    b: &PosedBlock,
    warm: Option<&PairHistory>,
    params: &DetectParams,
) -> PairOutcome {
    let mut points = ContactPoints::new();
    let o = detect_pair_into(a, b, warm, params, &mut points);
    o.with_points(points)
}

/// [`detect_pair`] with the contact points written into `points` (cleared when the contact is
/// not real): the engine's form, which fills its pair slot in place.
pub fn detect_pair_into(
    a: &PosedBlock,
    b: &PosedBlock,
    warm: Option<&PairHistory>,
    params: &DetectParams,
    points: &mut ContactPoints,
) -> PlaneOutcome {
    let r = match params.method {
        CpMethod::Slm => slm::common_plane(a, b, warm, params),
        CpMethod::Fcp => fcp::common_plane(a, b, warm, params),
    };
    let state = if r.gap < 0.0 {
        ContactState::Real
    } else if r.gap < 3.0 * params.tolctc {
        ContactState::Potential
    } else {
        ContactState::None
    };
    finish(a, b, r, state, params, points)
}

/// Rough update (engine.md §4.5): moves the plane using the stored nearest features, without a
/// search. Returns `None` when a full check is needed instead: a potential contact turned real,
/// |Δgap| > `rough_dgap` while gap < `rough_gap`, another corner became nearest, or the stored
/// features no longer describe the pair. Otherwise gap < 0 is real, gap < TOLCTC potential, and
/// anything else [`ContactState::None`] (the engine deletes the pair).
pub fn rough_update(
    a: &PosedBlock,
    b: &PosedBlock,
    history: &PairHistory,
    params: &DetectParams,
) -> Option<PairOutcome> {
    let mut points = ContactPoints::new();
    rough_update_into(a, b, history, params, &mut points).map(|o| o.with_points(points))
}

/// [`rough_update`] with the contact points written into `points`; `points` is left as it was
/// when the result is `None`.
pub fn rough_update_into(
    a: &PosedBlock,
    b: &PosedBlock,
    history: &PairHistory,
    params: &DetectParams,
    points: &mut ContactPoints,
) -> Option<PlaneOutcome> {
    let r = match history.method {
        CpMethod::Slm => slm::rough(a, b, history)?,
        CpMethod::Fcp => fcp::rough(a, b, history)?,
    };
    if history.gap >= 0.0 && r.gap < 0.0 {
        return None;
    }
    if r.gap < params.rough_gap && (r.gap - history.gap).abs() > params.rough_dgap {
        return None;
    }
    let state = if r.gap < 0.0 {
        ContactState::Real
    } else if r.gap < params.tolctc {
        ContactState::Potential
    } else {
        ContactState::None
    };
    Some(finish(a, b, r, state, params, points))
}

/// A pair's outcome without its contact points (written in place by the `_into` forms).
#[derive(Clone, Copy, Debug)]
pub struct PlaneOutcome {
    /// Real, potential or none.
    pub state: ContactState,
    /// The common plane.
    pub plane: CommonPlane,
    /// Gap (negative for overlap).
    pub gap: f64,
    /// What the next step needs.
    pub history: PairHistory,
}

impl PlaneOutcome {
    fn with_points(self, points: ContactPoints) -> PairOutcome {
        PairOutcome {
            state: self.state,
            geometry: ContactGeometry {
                plane: self.plane,
                gap: self.gap,
                points,
            },
            history: self.history,
        }
    }
}

fn finish(
    a: &PosedBlock,
    b: &PosedBlock,
    r: PlaneResult,
    state: ContactState,
    params: &DetectParams,
    points: &mut ContactPoints,
) -> PlaneOutcome {
    let mut history = r.history;
    if state == ContactState::Real && params.volume {
        // VOLC (engine.md §4.6): one point at the overlap's centroid, the plane normal to S.
        points.clear();
        history.kind_a = FeatureKind::Unknown;
        history.kind_b = FeatureKind::Unknown;
        let mut plane = r.plane;
        if let Some((p, pt)) = overlap::block_overlap(a, b, r.plane.point, &r.plane.normal)
            .and_then(|o| overlap::volume_point(&o))
        {
            plane = p;
            points.push(pt);
        }
        return PlaneOutcome {
            state,
            plane,
            gap: r.gap,
            history,
        };
    }
    if state == ContactState::Real {
        let (ha, hb) = history.hints();
        let (ka, kb) =
            points::contact_points_into(a, b, &r.plane, r.gap, ha, hb, params.true_depth, points);
        history.kind_a = ka;
        history.kind_b = kb;
    } else {
        points.clear();
        history.kind_a = FeatureKind::Unknown;
        history.kind_b = FeatureKind::Unknown;
    }
    PlaneOutcome {
        state,
        plane: r.plane,
        gap: r.gap,
        history,
    }
}

//! The pair-level API the engine calls: a full check ([`detect_pair`], engine.md §4.5 "full
//! detection") and the cheap per-cycle [`rough_update`] from the stored nearest features, with
//! the contact states (real, potential, none) and the history a pair carries between steps.
//! Both are pure functions of their inputs and never allocate.

use super::support::PosedBlock;
use super::types::{
    ContactState, DetectParams, FeatureKind, PairHistory, PairOutcome, PlaneResult,
};
use super::{ContactGeometry, ContactPoints, CpMethod, fcp, points, slm};

/// Full check of the pair (A, B): the common plane by the chosen method (warm-started from
/// `warm` when given), the contact state (gap < 0 real, gap < 3·TOLCTC potential, else none;
/// FCP drops gap > 20·TOLCTC), and contact points for a real contact (engine.md §4.5–4.6).
pub fn detect_pair(
    a: &PosedBlock,
    b: &PosedBlock,
    warm: Option<&PairHistory>,
    params: &DetectParams,
) -> PairOutcome {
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
    finish(a, b, r, state)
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
    Some(finish(a, b, r, state))
}

fn finish(a: &PosedBlock, b: &PosedBlock, r: PlaneResult, state: ContactState) -> PairOutcome {
    let mut history = r.history;
    let mut pts = ContactPoints::new();
    if state == ContactState::Real {
        let (ha, hb) = history.hints();
        let (p, ka, kb) = points::contact_points(a, b, &r.plane, r.gap, ha, hb);
        pts = p;
        history.kind_a = ka;
        history.kind_b = kb;
    } else {
        history.kind_a = FeatureKind::Unknown;
        history.kind_b = FeatureKind::Unknown;
    }
    PairOutcome {
        state,
        geometry: ContactGeometry {
            plane: r.plane,
            gap: r.gap,
            points: pts,
        },
        history,
    }
}

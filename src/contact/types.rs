//! The types a pair check reads and returns (parameters, states, the history a pair carries,
//! the outcome): a leaf of `contact`, shared by the pair API and the SLM, FCP and contact-point
//! modules that produce them.

use super::{CommonPlane, ContactGeometry, CpMethod};
use crate::geom::Vec3;
use serde::{Deserialize, Serialize};

/// Parameters of one detection call (engine.md §4.1, §4.5).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DetectParams {
    /// Contact tolerance TOLCTC = 0.4·FRAC·ESIZMN (engine.md §4.1).
    pub tolctc: f64,
    /// Common-plane search (CNFG CP_METHOD).
    pub method: CpMethod,
    /// First cycle of a RUNN (c = 0): the SLM pulls the bodies apart by 10·TOLCTC.
    pub first_cycle: bool,
    /// Sum of both blocks' last step moves (largest corner displacement of each), for the SLM
    /// separation max(TOLCTC, s).
    pub step_moves: f64,
    /// Rough update: a change of gap larger than this (absolute length, 1e−4·FRAC) while the
    /// gap is below [`Self::rough_gap`] triggers a full check.
    pub rough_dgap: f64,
    /// Rough update: the gap (absolute length, −1.1e−4·FRAC) below which large gap changes
    /// trigger a full check.
    pub rough_gap: f64,
    /// Contact points at their true penetration (CPTD, engine.md §4.6) instead of the
    /// original's mean of the two depths plus gap/2.
    pub true_depth: bool,
    /// VOLC (engine.md §4.6): each real contact is one point at the centroid of the overlap
    /// volume V, with depth 3V/|S|, instead of the common-plane points.
    pub volume: bool,
}

impl DetectParams {
    /// Parameters from TOLCTC and FRAC as the original derives them (engine.md §4.1, §4.5), for the
    /// Shortest Link Method, not the first cycle, and no step moves.
    pub fn new(tolctc: f64, frac: f64) -> Self {
        DetectParams {
            tolctc,
            method: CpMethod::Slm,
            first_cycle: false,
            step_moves: 0.0,
            rough_dgap: 1e-4 * frac,
            rough_gap: -1.1e-4 * frac,
            true_depth: false,
            volume: false,
        }
    }
}

/// What a full check or rough update concluded about a pair (engine.md §4.5 "States").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ContactState {
    /// gap < 0: the bodies overlap; contact points and forces follow.
    Real,
    /// 0 ≤ gap < 3·TOLCTC at a full check (< TOLCTC at a rough update): kept, no force.
    Potential,
    /// Anything else: the engine discards the pair.
    None,
}

/// The kind of feature each body presents to the common plane (engine.md §4.6).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum FeatureKind {
    /// Not determined (no contact points computed).
    #[default]
    Unknown,
    /// A corner.
    Corner,
    /// An edge.
    Edge,
    /// A face.
    Face,
}

/// What a pair carries from one step to the next (warm start and rough update). Serialisable:
/// restart files store it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairHistory {
    /// Method that produced this history.
    pub method: CpMethod,
    /// Unit normal of the last common plane (A towards B).
    pub normal: Vec3,
    /// Last gap (negative = real contact).
    pub gap: f64,
    /// SLM: the direction the bodies were pulled apart along for the stored features.
    pub pull_dir: Vec3,
    /// SLM: the separation used; 0 when the nearest points were found without pulling apart.
    pub pull: f64,
    /// Number of valid entries in `features`.
    pub n_features: u8,
    /// Nearest features as (corner of A, corner of B) pairs: SLM the final GJK simplex (one pair
    /// = corner–corner, two = an edge's worth, three or four = a face's worth); FCP the two
    /// nearest corners in entry 0.
    pub features: [[u32; 2]; 4],
    /// Feature of A selected for the contact points.
    pub kind_a: FeatureKind,
    /// Feature of B selected for the contact points.
    pub kind_b: FeatureKind,
}

impl PairHistory {
    /// The stored nearest-feature corner pairs.
    pub fn feature_pairs(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        self.features[..(self.n_features as usize).min(4)]
            .iter()
            .map(|f| (f[0], f[1]))
    }
    /// Corner of A and corner of B to start hill-climbs from.
    pub(crate) fn hints(&self) -> (usize, usize) {
        if self.n_features > 0 {
            (self.features[0][0] as usize, self.features[0][1] as usize)
        } else {
            (0, 0)
        }
    }
}

/// Result of a full check or rough update.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairOutcome {
    /// Real, potential or none.
    pub state: ContactState,
    /// Common plane, gap and (for real contacts) contact points.
    pub geometry: ContactGeometry,
    /// What the next step needs.
    pub history: PairHistory,
}

/// A common plane found by SLM or FCP, before contact points.
pub(crate) struct PlaneResult {
    pub plane: CommonPlane,
    pub gap: f64,
    pub history: PairHistory,
}

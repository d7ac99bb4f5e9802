//! Model extensions of the contact law (issue 16; docs/mechanisms.md): stress-dependent
//! stiffness (HRTZ: Hertz 1882 normal force, Mindlin 1949 tangential stiffness), asperity wear
//! of friction with frictional work (WEAR) and the elasto-plastic normal law of Walton & Braun
//! (1986) (PLST). Each is switched on per material pair by its deck command and off otherwise:
//! a pair without any runs the unchanged law of law.rs, and a world without any never looks at
//! these tables beyond one flag per pair.
//!
//! What is here: the per-pair tables ([`MechTables`], part of the model), the world-level state
//! of the mechanisms ([`MechState`]: wear work booked to each block and plane surface, totals of
//! frictional and plastic work) and the per-pair state ([`SlotMech`], one per pair slot: the
//! plastic overlap). All of it is in restarts from format version 3 on (world.rs).

use serde::{Deserialize, Serialize};

/// HRTZ for one material pair: Hertz normal force and Mindlin tangential stiffness.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Hertz {
    /// R* (m); 0 means half the smaller block's equivalent diameter (6V/π)^(1/3) (for a block
    /// on a plane: half the block's).
    pub radius: f64,
}

/// WEAR for one material pair: tan φ(W) = r + (tan φ₀ − r)·e^(−W/w0).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Wear {
    /// r: residual friction coefficient tan φ_r (≥ 0).
    pub tan_phi_r: f64,
    /// w0: the decay work (J, > 0).
    pub w0: f64,
}

/// PLST for one material pair: Walton & Braun loading stiffness kn, unloading and reloading
/// stiffness k_ratio·kn.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plastic {
    /// k_ratio = k_unload/kn (≥ 1; 1 is elastic).
    pub k_ratio: f64,
}

/// The mechanisms switched on for one material pair.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PairMech {
    /// HRTZ.
    pub hertz: Option<Hertz>,
    /// WEAR.
    pub wear: Option<Wear>,
    /// PLST.
    pub plastic: Option<Plastic>,
}

impl PairMech {
    /// Whether no mechanism is on.
    pub fn is_off(&self) -> bool {
        self.hertz.is_none() && self.wear.is_none() && self.plastic.is_none()
    }
}

/// The mechanism table of the model: one [`PairMech`] per material pair, in the pair table's
/// lower-triangle order (`params::PairTable::index`); pairs beyond its end have none (AMAT appends
/// pairs at the end, so the indices of existing pairs never move).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MechTables {
    /// Per pair, lower triangle by rows.
    pub pairs: Vec<PairMech>,
    /// Whether any pair has a mechanism (derived from `pairs`).
    any: bool,
}

impl MechTables {
    /// Whether any material pair has a mechanism on.
    #[inline]
    pub fn any(&self) -> bool {
        self.any
    }

    /// The mechanisms of the pair (i, j), either order; `None` when none is on (one flag test
    /// when no pair has any).
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> Option<&PairMech> {
        if !self.any {
            return None;
        }
        self.pairs.get(pair_index(i, j)).filter(|m| !m.is_off())
    }

    /// Changes the mechanisms of pair (i, j) with `f`.
    pub(super) fn update(&mut self, i: usize, j: usize, f: impl FnOnce(&mut PairMech)) {
        let idx = pair_index(i, j);
        if self.pairs.len() <= idx {
            self.pairs.resize(idx + 1, PairMech::default());
        }
        f(&mut self.pairs[idx]);
        self.any = self.pairs.iter().any(|m| !m.is_off());
    }
}

/// Index of (i, j) in either order in the lower triangle (`params::PairTable::index`; this file
/// imports nothing of the engine, so that every part may use it).
fn pair_index(i: usize, j: usize) -> usize {
    let (hi, lo) = if i >= j { (i, j) } else { (j, i) };
    hi * (hi + 1) / 2 + lo
}

/// Per-pair state of the mechanisms (one per pair slot; reset when the slot loses its plane).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SlotMech {
    /// PLST: the pair's plastic overlap δp (m): each point's spring carries
    /// min(kn·d, k_ratio·kn·(d − δp)), δp = max over the past of d_max·(1 − 1/k_ratio).
    pub plastic: f64,
    /// WEAR: frictional work of this cycle (J), booked to the surfaces after the law.
    pub friction_work: f64,
    /// PLST: plastic work of this cycle (J).
    pub plastic_work: f64,
}

/// World-level state of the mechanisms.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MechState {
    /// WEAR: frictional work booked to each block's surface (J), by block index (shorter than
    /// the block list where the later blocks have none).
    pub block_wear: Vec<f64>,
    /// WEAR: frictional work booked to each plane's surface (J), by plane index.
    pub plane_wear: Vec<f64>,
    /// Total frictional work of the WEAR pairs (J).
    pub friction_work: f64,
    /// Total plastic work of the PLST pairs (J).
    pub plastic_work: f64,
}

impl MechState {
    /// Wear work of block `i`'s surface.
    #[inline]
    pub fn block(&self, i: usize) -> f64 {
        self.block_wear.get(i).copied().unwrap_or(0.0)
    }
    /// Wear work of plane `k`'s surface.
    #[inline]
    pub fn plane(&self, k: usize) -> f64 {
        self.plane_wear.get(k).copied().unwrap_or(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_are_off_until_a_pair_is_set() {
        let mut t = MechTables::default();
        assert!(!t.any() && t.get(1, 0).is_none());
        t.update(0, 1, |m| m.plastic = Some(Plastic { k_ratio: 2.0 }));
        assert!(t.any());
        assert_eq!(t.get(1, 0).map(|m| m.plastic.is_some()), Some(true));
        assert!(t.get(0, 0).is_none());
        assert_eq!(t.pairs.len(), 2);
    }
}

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
//!
//! Breakage (BRKG, per material: [`BreakTables`], [`BreakState`]; the split is breakage.rs)
//! is in restarts from format version 4 on.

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

/// BRKG for one material: Weibull strength of its stones (docs/mechanisms.md, BRKG).
///
/// A stone of size d (equivalent-sphere diameter (6V/π)^(1/3)) survives a characteristic
/// stress σ with probability P(σ) = exp(−(σ/σ₀(d))^m), σ₀(d) = σ₀·(d/d₀)^(−3/m)
/// (Weibull 1951; McDowell & Bolton 1998, Eq. 3 and 5).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Breakage {
    /// σ₀: characteristic strength (Pa, > 0) at size d₀ (37% of such stones survive σ₀).
    pub sigma0: f64,
    /// d₀: the size σ₀ is given at (m, > 0).
    pub d0: f64,
    /// m: Weibull modulus (> 0).
    pub m: f64,
    /// dmin: fragments of a smaller size leave the mechanics as fines (m, ≥ 0).
    pub dmin: f64,
}

impl Breakage {
    /// σ₀(d) = σ₀·(d/d₀)^(−3/m): the characteristic strength at size d (McDowell & Bolton
    /// 1998, Eq. 5: the Weibull size effect of a volume V ∝ d³).
    pub fn sigma0_at(&self, d: f64) -> f64 {
        self.sigma0 * (d / self.d0).powf(-3.0 / self.m)
    }

    /// The strength of a stone of size d drawn by inverting the survival function at the
    /// uniform variate u ∈ (0, 1]: P(σ_s) = u ⇔ σ_s = σ₀(d)·(−ln u)^(1/m).
    pub fn strength(&self, d: f64, u: f64) -> f64 {
        self.sigma0_at(d) * (-u.ln()).powf(1.0 / self.m)
    }
}

/// The breakage table of the model: one optional [`Breakage`] per material, and the seed of
/// the stones' strength draws.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BreakTables {
    /// Per material index (shorter than the material list where later ones have none).
    pub materials: Vec<Option<Breakage>>,
    /// Seed of the strength draws: stone i's strength comes from a ChaCha8 stream seeded by
    /// [`strength_stream_seed`]`(seed, i)` (the session seed of `bloks3d run --seed`).
    pub seed: u64,
}

impl BreakTables {
    /// Whether any material breaks.
    #[inline]
    pub fn any(&self) -> bool {
        self.materials.iter().any(|m| m.is_some())
    }
    /// The breakage of material `mat`, if on.
    #[inline]
    pub fn get(&self, mat: usize) -> Option<&Breakage> {
        self.materials.get(mat).and_then(|m| m.as_ref())
    }
    /// Sets the breakage of material `mat`.
    pub(super) fn set(&mut self, mat: usize, b: Breakage) {
        if self.materials.len() <= mat {
            self.materials.resize(mat + 1, None);
        }
        self.materials[mat] = Some(b);
    }
}

/// The seed of stone `block`'s strength stream: SplitMix64 (Steele et al. 2014) of the table
/// seed and the block index, so each stone's draw depends on nothing else (any thread count,
/// any order of checks, restarts; block slots are never reused).
pub fn strength_stream_seed(seed: u64, block: usize) -> u64 {
    let mut z = seed ^ (block as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The uniform variate u ∈ (0, 1] of stone `block`'s strength draw: the first f64 of its
/// ChaCha8 stream, 1 − U[0, 1).
pub fn strength_variate(seed: u64, block: usize) -> f64 {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(strength_stream_seed(seed, block));
    1.0 - rng.random::<f64>()
}

/// World-level state of breakage (restart format version 4).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BreakState {
    /// Each stone's drawn strength σ_s (Pa), by block index (`None`: not drawn yet; drawn at the
    /// first check of a breakable stone).
    pub strength: Vec<Option<f64>>,
    /// Whether the block is a fragment of a broken stone (by block index; shorter where none).
    pub fragment: Vec<bool>,
    /// Fragments not yet armed, by block index: a fragment may break only after a cycle in
    /// which its σ was at most its strength (breakage.rs, "Fragments"; shorter where none).
    pub fresh: Vec<bool>,
    /// Cycles left in which the energy guard is re-referenced after a split (the fragments'
    /// contacts form at the next cycle; breakage.rs).
    pub guard_rebase: u8,
    /// Splits so far.
    pub breaks: u64,
    /// Mass of the deck's own stones (not fragments) that have broken (kg).
    pub broken_mass: f64,
    /// Fragments smaller than dmin removed as fines: count and mass (kg).
    pub fines_count: u64,
    /// Mass of the fines (kg).
    pub fines_mass: f64,
}

impl BreakState {
    /// Whether block `i` is a fragment.
    pub fn is_fragment(&self, i: usize) -> bool {
        self.fragment.get(i).copied().unwrap_or(false)
    }
    /// Whether block `i` is a fragment not yet armed.
    pub fn is_fresh(&self, i: usize) -> bool {
        self.fresh.get(i).copied().unwrap_or(false)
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

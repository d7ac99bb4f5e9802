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

use super::params::{Material, PairTable};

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
/// lower-triangle order ([`PairTable::index`]); pairs beyond its end have none (AMAT appends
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
        self.pairs
            .get(PairTable::index(i, j))
            .filter(|m| !m.is_off())
    }

    /// Changes the mechanisms of pair (i, j) with `f`.
    pub(super) fn update(&mut self, i: usize, j: usize, f: impl FnOnce(&mut PairMech)) {
        let idx = PairTable::index(i, j);
        if self.pairs.len() <= idx {
            self.pairs.resize(idx + 1, PairMech::default());
        }
        f(&mut self.pairs[idx]);
        self.any = self.pairs.iter().any(|m| !m.is_off());
    }

    /// Material pairs with a mechanism, as (i, j, mechanisms) with i ≥ j.
    pub fn entries(&self) -> impl Iterator<Item = (usize, usize, &PairMech)> {
        self.pairs
            .iter()
            .enumerate()
            .filter(|(_, m)| !m.is_off())
            .map(|(k, m)| {
                let mut i = 0;
                while (i + 1) * (i + 2) / 2 <= k {
                    i += 1;
                }
                (i, k - i * (i + 1) / 2, m)
            })
    }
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

/// E* of Hertz theory: 1/E* = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂ (Johnson 1985, Eq. 4.22).
pub fn e_star(m1: &Material, m2: &Material) -> f64 {
    1.0 / ((1.0 - m1.nu * m1.nu) / m1.e + (1.0 - m2.nu * m2.nu) / m2.e)
}

/// G* of Mindlin's tangential stiffness: 1/G* = (2 − ν₁)/G₁ + (2 − ν₂)/G₂, G = E/(2(1 + ν)).
pub fn g_star(m1: &Material, m2: &Material) -> f64 {
    let g = |m: &Material| m.e / (2.0 * (1.0 + m.nu));
    1.0 / ((2.0 - m1.nu) / g(m1) + (2.0 - m2.nu) / g(m2))
}

/// Why a material cannot take part in a Hertz contact (E > 0 finite, −1 < ν < 0.5 ... 0.5
/// allowed), or `None`.
pub fn hertz_material_problem(m: &Material) -> Option<String> {
    if !(m.e > 0.0 && m.e.is_finite()) {
        Some(format!("Young's modulus E must be positive, found {}", m.e))
    } else if !(m.nu > -1.0 && m.nu <= 0.5) {
        Some(format!("Poisson's ratio must be in (−1, 0.5], found {}", m.nu))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn e_star_and_g_star_of_equal_materials() {
        // 1/E* = 2(1 − ν²)/E; 1/G* = 2(2 − ν)/G.
        let m = Material {
            e: 1e9,
            nu: 0.25,
            density: 1.0,
        };
        assert!((e_star(&m, &m) - 1e9 / (2.0 * (1.0 - 0.0625))).abs() < 1e-3);
        let g = 1e9 / 2.5;
        assert!((g_star(&m, &m) - g / (2.0 * 1.75)).abs() < 1e-3);
    }

    #[test]
    fn tables_are_off_until_a_pair_is_set() {
        let mut t = MechTables::default();
        assert!(!t.any() && t.get(1, 0).is_none());
        t.update(0, 1, |m| m.plastic = Some(Plastic { k_ratio: 2.0 }));
        assert!(t.any());
        assert_eq!(t.get(1, 0).map(|m| m.plastic.is_some()), Some(true));
        assert!(t.get(0, 0).is_none());
        assert_eq!(t.entries().map(|(i, j, _)| (i, j)).collect::<Vec<_>>(), [(1, 0)]);
    }
}

use super::error::EngineError;
use super::world::World;

impl World {
    /// Checks that (i, j) is a material pair of the world.
    fn mech_pair(&self, cmd: &str, i: usize, j: usize) -> Result<(), EngineError> {
        let n = self.model.materials.len();
        if i >= n || j >= n {
            return Err(EngineError::Setup(format!(
                "{cmd}: material pair ({i}, {j}) does not exist ({n} materials)"
            )));
        }
        Ok(())
    }

    /// HRTZ: the pair (i, j) follows Hertz's normal force and Mindlin's tangential stiffness
    /// with R* = `radius` (0: half the smaller block's equivalent diameter). E* and G* come
    /// from the materials' E and ν when the law runs.
    pub fn set_hertz(&mut self, i: usize, j: usize, radius: f64) -> Result<(), EngineError> {
        self.mech_pair("HRTZ", i, j)?;
        if !(radius >= 0.0 && radius.is_finite()) {
            return Err(EngineError::Setup(format!(
                "HRTZ: radius must be ≥ 0 and finite, found {radius}"
            )));
        }
        for m in [i, j] {
            if let Some(p) = hertz_material_problem(&self.model.materials[m]) {
                return Err(EngineError::Setup(format!("HRTZ: material {m}: {p}")));
            }
        }
        if self
            .model
            .mech
            .get(i, j)
            .is_some_and(|m| m.plastic.is_some())
        {
            return Err(EngineError::Setup(format!(
                "HRTZ: material pair ({i}, {j}) already has PLST; a pair takes one normal law"
            )));
        }
        self.model
            .mech
            .update(i, j, |m| m.hertz = Some(Hertz { radius }));
        self.energy.reset();
        Ok(())
    }

    /// WEAR: the friction of pair (i, j) decays with the frictional work W of the two
    /// surfaces, tan φ(W) = r + (tan φ₀ − r)·e^(−W/w0), tan φ₀ the pair table's.
    pub fn set_wear(
        &mut self,
        i: usize,
        j: usize,
        tan_phi_r: f64,
        w0: f64,
    ) -> Result<(), EngineError> {
        self.mech_pair("WEAR", i, j)?;
        if !(tan_phi_r >= 0.0 && tan_phi_r.is_finite()) {
            return Err(EngineError::Setup(format!(
                "WEAR: tanphi_r must be ≥ 0 and finite, found {tan_phi_r}"
            )));
        }
        if !(w0 > 0.0 && w0.is_finite()) {
            return Err(EngineError::Setup(format!(
                "WEAR: w0 must be positive and finite, found {w0}"
            )));
        }
        self.model
            .mech
            .update(i, j, |m| m.wear = Some(Wear { tan_phi_r, w0 }));
        Ok(())
    }

    /// PLST: the pair (i, j) follows Walton & Braun's law, loading stiffness kn, unloading and
    /// reloading k_ratio·kn (k_ratio ≥ 1; 1 is elastic).
    pub fn set_plastic(&mut self, i: usize, j: usize, k_ratio: f64) -> Result<(), EngineError> {
        self.mech_pair("PLST", i, j)?;
        if !(k_ratio >= 1.0 && k_ratio.is_finite()) {
            return Err(EngineError::Setup(format!(
                "PLST: k_ratio must be ≥ 1 and finite, found {k_ratio}"
            )));
        }
        if self.model.mech.get(i, j).is_some_and(|m| m.hertz.is_some()) {
            return Err(EngineError::Setup(format!(
                "PLST: material pair ({i}, {j}) already has HRTZ; a pair takes one normal law"
            )));
        }
        self.model
            .mech
            .update(i, j, |m| m.plastic = Some(Plastic { k_ratio }));
        self.energy.reset();
        Ok(())
    }

    /// The mechanism tables (HRTZ, WEAR, PLST per material pair).
    pub fn mechanisms(&self) -> &MechTables {
        &self.model.mech
    }

    /// The world state of the mechanisms: wear work per surface, work totals.
    pub fn mech_state(&self) -> &MechState {
        &self.mech
    }
}

//! The world: the model (settings, materials, pairs), the bodies, the contacts, the load
//! schedule and the clock, each a part with its own file; this file holds the struct, its
//! construction, what outputs may read, and the restart layout. One cycle is in step.rs, the
//! model changes of CHNG and friends in change.rs.
//!
//! Everything a continuation needs is in `World` and serialisable; scratch buffers (cell grid,
//! global corners) are derived and rebuilt by [`World::refresh_derived`].

use super::bodies::{Bodies, MasterLoading};
use super::body::{Block, Prototype};
use super::contacts::{ContactReport, Contacts, PairSlot};
use super::error::EngineError;
use super::guard::EnergyLedger;
use super::integrate::refresh_corners;
use super::master::Master;
#[cfg(any(test, feature = "testkit"))]
use super::master::MasterControl;
use super::mech::{BreakState, BreakTables, MechState, MechTables, SlotMech};
use super::params::{
    Constants, ContactSpec, Damping, InitParams, LawKind, Material, MaterialSpec, Model, PairProps,
    PairTable, Params, PointDepth,
};
use super::periodic::Periodic;
use super::plane::{Plane, PlaneBc};
use crate::contact::CpMethod;
use crate::geom::{Polyhedron, Vec3};
use nalgebra::UnitQuaternion;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// A pending AFRC request: at `cycle` the vector is added permanently to the block's constant
/// force or moment (deck-format.md AFRC).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScheduledLoad {
    /// Block index.
    pub block: usize,
    /// Cycle within the RUNN.
    pub cycle: u64,
    /// Added to the moment instead of the force.
    pub moment: bool,
    /// The vector (global axes).
    pub vector: Vec3,
}

/// An elimination: a block whose centroid left the elimination limits (engine.md §4.2 step 7).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Elimination {
    /// Total cycle count when it happened.
    pub cycle: u64,
    /// Block index.
    pub block: usize,
    /// Its centroid.
    pub position: Vec3,
}

/// AFDM: at `cycle` the block's constant force is replaced by `force` (deck-format.md, liwei).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ForceReplace {
    /// Block.
    pub block: usize,
    /// Cycle within the RUNN.
    pub cycle: u64,
    /// The new constant force.
    pub force: Vec3,
}

/// AHFDM: from `cycle` on, the constant force is d·(F0 + A(1 − cos 2πf(c − cycle)DT)).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HarmonicForce {
    /// Block.
    pub block: usize,
    /// First cycle (within the RUNN).
    pub cycle: u64,
    /// F0 (N).
    pub f0: f64,
    /// A (N).
    pub amplitude: f64,
    /// f (Hz).
    pub freq: f64,
    /// d (not normalised).
    pub dir: Vec3,
}

/// Description of a block to add.
#[derive(Clone, Debug)]
pub struct BlockSpec {
    /// Shape (corners in any frame; the centroid is computed).
    pub shape: Polyhedron,
    /// Where the centroid goes.
    pub position: Vec3,
    /// Rotation applied to the shape's frame.
    pub rotation: UnitQuaternion<f64>,
    /// Material index.
    pub material: usize,
    /// Fixed (jflag 1).
    pub fixed: bool,
    /// Library prototype, if any.
    pub prototype: Option<usize>,
}

/// Bytes held by the world, by part (see [`World::memory_breakdown`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MemoryBreakdown {
    /// Block structs and their global corners.
    pub blocks: usize,
    /// Shapes (shared prototypes counted once).
    pub shapes: usize,
    /// Pair slots (contact state).
    pub contacts: usize,
    /// Neighbour-search scratch.
    pub scratch: usize,
}

/// Wall-clock time spent in each phase of the cycle since the last reset (for `bloks3d bench`;
/// not part of the state).
#[derive(Clone, Copy, Debug, Default)]
pub struct StepTimings {
    /// Integration of the blocks (and the guards' finite check).
    pub integration: std::time::Duration,
    /// Neighbour search: the rebuild test and the cell-grid rebuilds.
    pub neighbour_search: std::time::Duration,
    /// Common-plane detection of every candidate pair.
    pub detection: std::time::Duration,
    /// Force law of every pair in contact.
    pub forces: std::time::Duration,
    /// Everything else: loads, planes, elimination, force accumulation, guards.
    pub other: std::time::Duration,
    /// Number of neighbour-list rebuilds.
    pub rebuilds: u64,
}

/// The world's clock.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Clock {
    /// Cycle within the current RUNN (c, from 0).
    pub cycle: u64,
    /// Cycles run in total.
    pub total_cycles: u64,
    /// Simulated time (RRST sets it back to 0, as the original does).
    pub time: f64,
    /// RRST has been run: no first-step halving for the rest of the job.
    pub restarted: bool,
}

/// The simulated system. Its parts are private to the engine: deck commands change it only
/// through its methods, and outputs read it through the accessors below.
#[derive(Clone, Debug)]
pub struct World {
    pub(super) model: Model,
    pub(super) bodies: Bodies,
    pub(super) contacts: Contacts,
    /// AFRC requests (kept after use, as the original keeps its one request).
    pub(super) loads: Vec<ScheduledLoad>,
    /// AFDM requests (not in the world's restart layout: see `commands::session`).
    pub(super) force_replacements: Vec<ForceReplace>,
    /// AHFDM requests (as `force_replacements`).
    pub(super) harmonic_forces: Vec<HarmonicForce>,
    pub(super) eliminations: Vec<Elimination>,
    pub(super) clock: Clock,
    /// Energy guard: reference total energy and work put in since.
    pub(super) energy: EnergyLedger,
    /// State of the model extensions (wear work of the surfaces, work totals; mech.rs).
    pub(super) mech: MechState,
    /// State of breakage (strengths drawn, fines; mech.rs, breakage.rs).
    pub(super) brk: BreakState,
    pub(super) timings: StepTimings,
}

/// The restart layout of a world: its parts' fields in one fixed order (format versions 1 and
/// 2 end at `energy`; version 3 appends `mech`; the in-memory grouping may change without
/// changing a restart byte).
#[derive(Serialize)]
struct WorldRef<'a> {
    params: &'a Params,
    materials: &'a Vec<Material>,
    pairs: &'a PairTable,
    blocks: &'a Vec<Block>,
    masters: &'a Vec<Master>,
    master_bcs: &'a Vec<MasterLoading>,
    planes: &'a Vec<Plane>,
    slots: &'a Vec<PairSlot>,
    skip_materials: &'a Vec<(usize, usize)>,
    loads: &'a Vec<ScheduledLoad>,
    eliminations: &'a Vec<Elimination>,
    cycle: u64,
    total_cycles: u64,
    time: f64,
    restarted: bool,
    rebuild: bool,
    energy: &'a EnergyLedger,
}

/// What format version 3 appends to [`WorldRef`]: the mechanism tables, their world state and
/// the per-slot state, one per slot in slot order.
#[derive(Serialize, Deserialize, Default)]
struct MechRepr {
    tables: MechTables,
    state: MechState,
    slots: Vec<SlotMech>,
}

/// What format version 4 appends after [`MechRepr`]: the breakage table and its state.
#[derive(Serialize, Deserialize, Default)]
struct BreakRepr {
    tables: BreakTables,
    state: BreakState,
}

/// [`WorldRef`] owned, for reading.
#[derive(Deserialize)]
struct WorldRepr {
    params: Params,
    materials: Vec<Material>,
    pairs: PairTable,
    blocks: Vec<Block>,
    masters: Vec<Master>,
    master_bcs: Vec<MasterLoading>,
    planes: Vec<Plane>,
    slots: Vec<PairSlot>,
    skip_materials: Vec<(usize, usize)>,
    loads: Vec<ScheduledLoad>,
    eliminations: Vec<Elimination>,
    cycle: u64,
    total_cycles: u64,
    time: f64,
    restarted: bool,
    rebuild: bool,
    energy: EnergyLedger,
}

impl World {
    /// The version-2 part of the layout.
    fn layout_base(&self) -> WorldRef<'_> {
        WorldRef {
            params: &self.model.params,
            materials: &self.model.materials,
            pairs: &self.model.pairs,
            blocks: &self.bodies.blocks,
            masters: &self.bodies.masters,
            master_bcs: &self.bodies.master_bcs,
            planes: &self.bodies.planes,
            slots: &self.contacts.slots,
            skip_materials: &self.contacts.skip,
            loads: &self.loads,
            eliminations: &self.eliminations,
            cycle: self.clock.cycle,
            total_cycles: self.clock.total_cycles,
            time: self.clock.time,
            restarted: self.clock.restarted,
            rebuild: self.contacts.rebuild,
            energy: &self.energy,
        }
    }

    /// The version-3 tail.
    fn layout_mech(&self) -> MechRepr {
        MechRepr {
            tables: self.model.mech.clone(),
            state: self.mech.clone(),
            slots: self.contacts.slots.iter().map(|s| s.mech).collect(),
        }
    }

    /// The version-4 tail.
    fn layout_brk(&self) -> BreakRepr {
        BreakRepr {
            tables: self.model.brk.clone(),
            state: self.brk.clone(),
        }
    }

    /// Whether the world has no breakage table or state (then the hash leaves the version-4
    /// tail out).
    fn brk_is_empty(&self) -> bool {
        self.model.brk == BreakTables::default() && self.brk == BreakState::default()
    }

    /// Whether the world has no mechanism state at all (no table entry, no wear or plastic
    /// work, no plastic overlap): then its state hash is that of the version-2 layout, so a
    /// legacy deck's fingerprints do not change with the format version.
    fn mech_is_empty(&self) -> bool {
        !self.model.mech.any()
            && self.model.mech.pairs.is_empty()
            && self.mech == MechState::default()
            && self
                .contacts
                .slots
                .iter()
                .all(|s| s.mech == SlotMech::default())
    }

    /// The bytes the state hash is taken over: the restart layout, without the version-3 tail
    /// when the world has no mechanism state (see [`World::state_hash`]).
    pub(super) fn hashed_bytes(&self) -> Vec<u8> {
        let cfg = bincode::config::standard();
        let r = if self.model.periodic.any() {
            bincode::serde::encode_to_vec(
                (
                    self.layout_base(),
                    self.layout_mech(),
                    self.layout_brk(),
                    self.model.damping,
                    self.model.periodic,
                ),
                cfg,
            )
        } else if self.model.damping != Damping::default() {
            bincode::serde::encode_to_vec(
                (
                    self.layout_base(),
                    self.layout_mech(),
                    self.layout_brk(),
                    self.model.damping,
                ),
                cfg,
            )
        } else if !self.brk_is_empty() {
            bincode::serde::encode_to_vec(
                (self.layout_base(), self.layout_mech(), self.layout_brk()),
                cfg,
            )
        } else if self.mech_is_empty() {
            bincode::serde::encode_to_vec(self.layout_base(), cfg)
        } else {
            bincode::serde::encode_to_vec((self.layout_base(), self.layout_mech()), cfg)
        };
        // Encoding into a Vec cannot fail for these types; an empty encoding would still hash.
        r.unwrap_or_default()
    }
}

impl Serialize for World {
    /// Format version 8: the version-2 fields, then the mechanisms (version 3), then breakage
    /// (version 4), then the damping options, LDMP and CDMP (version 6), then the periodic
    /// axes, PBND (version 7), then the contact points' depth rule, CPTD (version 8; version 9
    /// adds its VOLC form, same layout; a tuple in bincode is its parts one after the other).
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        (
            self.layout_base(),
            self.layout_mech(),
            self.layout_brk(),
            self.model.damping,
            self.model.periodic,
            self.model.point_depth,
        )
            .serialize(s)
    }
}

impl<'de> Deserialize<'de> for World {
    /// Reads the layout of the restart version being decoded
    /// ([`crate::io::restart::decoding_version`]): version 1 and 2 files have no mechanisms,
    /// version 3 files no breakage.
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<World, D::Error> {
        let version = crate::io::restart::decoding_version();
        let (r, m, k, ld, pb, pd) = if version >= 8 {
            <(
                WorldRepr,
                MechRepr,
                BreakRepr,
                Damping,
                Periodic,
                PointDepth,
            )>::deserialize(d)?
        } else if version >= 7 {
            let (r, m, k, ld, pb) =
                <(WorldRepr, MechRepr, BreakRepr, Damping, Periodic)>::deserialize(d)?;
            (r, m, k, ld, pb, PointDepth::Original)
        } else if version >= 6 {
            let (r, m, k, ld) = <(WorldRepr, MechRepr, BreakRepr, Damping)>::deserialize(d)?;
            (r, m, k, ld, Periodic::default(), PointDepth::Original)
        } else if version >= 4 {
            let (r, m, k) = <(WorldRepr, MechRepr, BreakRepr)>::deserialize(d)?;
            (
                r,
                m,
                k,
                Damping::default(),
                Periodic::default(),
                PointDepth::Original,
            )
        } else if version == 3 {
            let (r, m) = <(WorldRepr, MechRepr)>::deserialize(d)?;
            (
                r,
                m,
                BreakRepr::default(),
                Damping::default(),
                Periodic::default(),
                PointDepth::Original,
            )
        } else {
            (
                WorldRepr::deserialize(d)?,
                MechRepr::default(),
                BreakRepr::default(),
                Damping::default(),
                Periodic::default(),
                PointDepth::Original,
            )
        };
        let mut slots = r.slots;
        if !m.slots.is_empty() {
            if m.slots.len() != slots.len() {
                return Err(serde::de::Error::custom(format!(
                    "{} mechanism states for {} pair slots",
                    m.slots.len(),
                    slots.len()
                )));
            }
            for (s, st) in slots.iter_mut().zip(m.slots) {
                s.mech = st;
            }
        }
        Ok(World {
            model: Model {
                params: r.params,
                materials: r.materials,
                pairs: r.pairs,
                mech: m.tables,
                brk: k.tables,
                damping: ld,
                periodic: pb,
                point_depth: pd,
            },
            bodies: Bodies {
                blocks: r.blocks,
                masters: r.masters,
                master_bcs: r.master_bcs,
                planes: r.planes,
            },
            contacts: Contacts {
                slots,
                skip: r.skip_materials,
                rebuild: r.rebuild,
                scratch: Default::default(),
            },
            loads: r.loads,
            force_replacements: Vec::new(),
            harmonic_forces: Vec::new(),
            eliminations: r.eliminations,
            clock: Clock {
                cycle: r.cycle,
                total_cycles: r.total_cycles,
                time: r.time,
                restarted: r.restarted,
            },
            energy: r.energy,
            mech: m.state,
            brk: k.state,
            timings: StepTimings::default(),
        })
    }
}

impl World {
    /// A new world from INIT: materials (E, ν, unit weight γ; ρ = γ/|g|) and the pair table
    /// (kn, ks, tan φ per pair, lower triangle by rows). Derives the constants of engine.md §4.1.
    pub fn new(
        init: InitParams,
        materials: &[MaterialSpec],
        pairs: &[ContactSpec],
    ) -> Result<World, EngineError> {
        let g = init.gravity.norm();
        if g == 0.0 || !g.is_finite() {
            return Err(EngineError::Setup(format!(
                "INIT gravity must be nonzero and finite, found {:?}",
                init.gravity
            )));
        }
        let nmat = materials.len();
        if nmat == 0 {
            return Err(EngineError::Setup(
                "INIT needs at least one material".into(),
            ));
        }
        if pairs.len() != nmat * (nmat + 1) / 2 {
            return Err(EngineError::Setup(format!(
                "{nmat} materials need {} pair records (lower triangle), found {}",
                nmat * (nmat + 1) / 2,
                pairs.len()
            )));
        }
        let mats: Vec<Material> = materials
            .iter()
            .map(|m| Material::from_spec(m, g))
            .collect();
        let table = PairTable {
            nmat,
            props: pairs.iter().map(|p| PairProps::new(p, &init)).collect(),
        };
        let p00 = table.props[0];
        if !(p00.kn > 0.0 && mats[0].density > 0.0) {
            return Err(EngineError::Setup(format!(
                "pair (0,0) kn and material 0 density must be positive (kn = {}, density = {})",
                p00.kn, mats[0].density
            )));
        }
        let consts = Constants::derive(&init, mats[0].density, p00.kn, p00.ks);
        let skin = consts.tolctc;
        Ok(World {
            model: Model {
                params: Params {
                    init,
                    consts,
                    law: LawKind::default(),
                    cp_method: CpMethod::default(),
                    skin,
                    rough_update: true,
                    two_d: false,
                    guard: Default::default(),
                },
                materials: mats,
                pairs: table,
                mech: MechTables::default(),
                brk: BreakTables::default(),
                damping: Damping::default(),
                periodic: Periodic::default(),
                point_depth: PointDepth::Original,
            },
            bodies: Bodies::default(),
            contacts: Contacts {
                rebuild: true,
                ..Default::default()
            },
            loads: Vec::new(),
            force_replacements: Vec::new(),
            harmonic_forces: Vec::new(),
            eliminations: Vec::new(),
            clock: Clock::default(),
            energy: Default::default(),
            mech: MechState::default(),
            brk: BreakState::default(),
            timings: StepTimings::default(),
        })
    }

    /// Rebuilds derived data after deserialisation (global corners).
    pub fn refresh_derived(&mut self) {
        for b in &mut self.bodies.blocks {
            let m = b.step_move;
            refresh_corners(b);
            b.step_move = m;
        }
    }

    /// The model choices a deck makes before INIT or RRST (CNFG CP_METHOD, PROBLEMDIMENSION
    /// 2D): `None` and `false` leave the world's own choice.
    pub fn set_model_choices(&mut self, cp_method: Option<CpMethod>, two_d: bool) {
        if let Some(m) = cp_method {
            self.model.params.cp_method = m;
        }
        if two_d {
            self.model.params.two_d = true;
        }
    }

    /// Adds a block; returns its index. Its constant force is m·g.
    pub fn add_block(&mut self, spec: BlockSpec) -> Result<usize, EngineError> {
        let proto = Prototype::new(&spec.shape);
        self.add_block_of(
            &proto,
            1.0,
            spec.position,
            spec.rotation,
            spec.material,
            spec.fixed,
            spec.prototype,
        )
    }

    /// Adds a block of a shared prototype scaled by `scale` (GENB LIBRARY; the shape is shared,
    /// not copied); returns its index. Its constant force is m·g.
    #[allow(clippy::too_many_arguments)]
    pub fn add_block_of(
        &mut self,
        proto: &Prototype,
        scale: f64,
        position: Vec3,
        rotation: UnitQuaternion<f64>,
        material: usize,
        fixed: bool,
        prototype: Option<usize>,
    ) -> Result<usize, EngineError> {
        let mat = self.model.materials.get(material).ok_or_else(|| {
            EngineError::Setup(format!(
                "block material {material} does not exist ({} materials)",
                self.model.materials.len()
            ))
        })?;
        let mut b = Block::from_prototype(
            proto,
            scale,
            position,
            rotation,
            material,
            mat.density,
            self.model.params.consts.tolctc,
        );
        if b.mass.is_nan() || b.mass <= 0.0 || !b.moments.iter().all(|m| *m > 0.0) {
            return Err(EngineError::Setup(format!(
                "block {} has no volume or inertia (mass {}, moments {:?}); are its faces counter-clockwise from outside?",
                self.bodies.blocks.len(),
                b.mass,
                b.moments
            )));
        }
        b.fixed = fixed;
        b.prototype = prototype;
        b.const_force = self.model.params.init.gravity * b.mass;
        self.bodies.blocks.push(b);
        self.contacts.rebuild = true;
        self.energy.reset();
        Ok(self.bodies.blocks.len() - 1)
    }

    /// Makes a master block of the given individual blocks (deck-format.md GENM, §4.4); its material
    /// is `material`. Returns its index. It starts with [`MasterControl::default`].
    pub fn add_master_of_blocks(
        &mut self,
        slaves: Vec<usize>,
        material: usize,
    ) -> Result<usize, EngineError> {
        if slaves.is_empty() {
            return Err(EngineError::Setup(
                "a master needs at least one slave block".into(),
            ));
        }
        for &i in &slaves {
            match self.bodies.blocks.get(i) {
                None => {
                    return Err(EngineError::Setup(format!(
                        "master slave {i} does not exist ({} blocks)",
                        self.bodies.blocks.len()
                    )));
                }
                Some(b) if !b.alive || b.master.is_some() => {
                    return Err(EngineError::Setup(format!(
                        "master slave {i} must be a live individual block"
                    )));
                }
                _ => {}
            }
        }
        let m = self.bodies.masters.len();
        let master = Master::from_slaves(&self.bodies.blocks, slaves, material);
        for &i in &master.slaves {
            self.bodies.blocks[i].master = Some(m);
            self.bodies.blocks[i].velocity = Vec3::zeros();
            self.bodies.blocks[i].angular_velocity = Vec3::zeros();
        }
        self.bodies.masters.push(master);
        self.contacts.rebuild = true;
        self.energy.reset();
        Ok(m)
    }

    /// Sets how a master moves from the next cycle on (test support: decks drive masters through
    /// their BCs).
    #[cfg(any(test, feature = "testkit"))]
    pub fn set_master_control(&mut self, m: usize, control: MasterControl) {
        if let Some(ms) = self.bodies.masters.get_mut(m) {
            ms.control = control;
            self.energy.reset();
        }
    }

    /// Adds a plane (ABND) through `point` with normal `normal` (normalised here).
    pub fn add_plane(
        &mut self,
        material: usize,
        point: Vec3,
        normal: Vec3,
        bcs: Vec<PlaneBc>,
    ) -> Result<usize, EngineError> {
        let len = normal.norm();
        if len.is_nan() || len <= 0.0 || !len.is_finite() {
            return Err(EngineError::Setup(format!(
                "plane normal must be nonzero, found {normal:?}"
            )));
        }
        if material >= self.model.materials.len() {
            return Err(EngineError::Setup(format!(
                "plane material {material} does not exist ({} materials)",
                self.model.materials.len()
            )));
        }
        self.bodies.planes.push(Plane {
            alive: true,
            material,
            point,
            normal: normal / len,
            bcs,
            velocity: Vec3::zeros(),
            moved_since_build: 0.0,
        });
        self.contacts.rebuild = true;
        Ok(self.bodies.planes.len() - 1)
    }

    /// Removes a plane (EBND); its contacts go at the next neighbour rebuild (now).
    pub fn remove_plane(&mut self, k: usize) {
        if let Some(p) = self.bodies.planes.get_mut(k) {
            p.alive = false;
            self.contacts.rebuild = true;
        }
    }

    /// Deletes a block with its contacts (MBLK −1, EHBK, ...).
    pub fn delete_block(&mut self, i: usize) {
        if let Some(b) = self.bodies.blocks.get_mut(i) {
            b.alive = false;
            self.contacts.rebuild = true;
        }
    }

    /// Starts a RUNN: the cycle counter restarts at 0 (first-step halving unless restarted).
    /// Every shape's flat corner adjacency is built here, so that the cycles do not allocate it
    /// when a block first meets another.
    pub fn begin_run(&mut self) {
        self.clock.cycle = 0;
        for b in &self.bodies.blocks {
            b.shape.adjacency();
        }
    }

    /// Marks the world as restarted (RRST): turns off first-step halving for the rest of the
    /// job, and sets the world's TIME back to 0 as the original does.
    pub fn mark_restarted(&mut self) {
        self.clock.restarted = true;
        self.clock.time = 0.0;
        self.contacts.rebuild = true;
    }

    /// Runs `n` cycles, calling `observer(world)` after each; stops early when it returns false.
    pub fn run(
        &mut self,
        n: u64,
        mut observer: impl FnMut(&World) -> bool,
    ) -> Result<(), EngineError> {
        for _ in 0..n {
            self.step()?;
            if !observer(self) {
                break;
            }
        }
        Ok(())
    }

    /// Phase timings accumulated since the last [`World::reset_timings`].
    pub fn timings(&self) -> StepTimings {
        self.timings
    }

    /// Resets the phase timings.
    pub fn reset_timings(&mut self) {
        self.timings = StepTimings::default();
    }

    // ----- what outputs read -----

    /// Settings and derived constants.
    pub fn params(&self) -> &Params {
        &self.model.params
    }

    /// Materials by index.
    pub fn materials(&self) -> &[Material] {
        &self.model.materials
    }

    /// The pair table.
    pub fn pairs(&self) -> &PairTable {
        &self.model.pairs
    }

    /// Block slots (deleted ones stay with `alive = false`).
    pub fn blocks(&self) -> &[Block] {
        &self.bodies.blocks
    }

    /// Plane slots (removed ones stay with `alive = false`).
    pub fn planes(&self) -> &[Plane] {
        &self.bodies.planes
    }

    /// Candidate pair slots in (A, B) order.
    pub fn slots(&self) -> &[PairSlot] {
        self.contacts.slots()
    }

    /// Whether the two materials are skipped (SKCT).
    pub fn is_skipped(&self, ma: usize, mb: usize) -> bool {
        self.contacts.is_skipped(ma, mb)
    }

    /// The AFDM and AHFDM requests.
    pub fn force_schedule(&self) -> (&[ForceReplace], &[HarmonicForce]) {
        (&self.force_replacements, &self.harmonic_forces)
    }

    /// Eliminations so far.
    pub fn eliminations(&self) -> &[Elimination] {
        &self.eliminations
    }

    /// Cycle within the current RUNN.
    pub fn cycle(&self) -> u64 {
        self.clock.cycle
    }

    /// Cycles run in total.
    pub fn total_cycles(&self) -> u64 {
        self.clock.total_cycles
    }

    /// The world's simulated time (RRST sets it back to 0).
    pub fn time(&self) -> f64 {
        self.clock.time
    }

    /// Whether RRST has been run.
    pub fn restarted(&self) -> bool {
        self.clock.restarted
    }

    /// The time step.
    pub fn dt(&self) -> f64 {
        self.model.params.consts.dt
    }

    /// Live block indices.
    pub fn live_blocks(&self) -> impl Iterator<Item = usize> + '_ {
        self.bodies
            .blocks
            .iter()
            .enumerate()
            .filter(|(_, b)| b.alive)
            .map(|(i, _)| i)
    }

    /// Number of live blocks.
    pub fn block_count(&self) -> usize {
        self.bodies.blocks.iter().filter(|b| b.alive).count()
    }

    /// Number of live planes.
    pub fn plane_count(&self) -> usize {
        self.bodies.planes.iter().filter(|p| p.alive).count()
    }

    /// Number of pairs in real contact.
    pub fn contact_count(&self) -> usize {
        self.contacts.contact_count()
    }

    /// PBND: per axis (x, y, z) the normal force carried across the periodic boundary
    /// (compression positive) and the number of contacts across it; zeros where the axis is not
    /// periodic (engine.md §4.9).
    pub fn periodic_transfer(&self) -> [(f64, usize); 3] {
        self.contacts.periodic_transfer(&self.bodies, &self.model)
    }

    /// The real contacts with their forces, in (A, B) order.
    pub fn contacts(&self) -> impl Iterator<Item = ContactReport> + '_ {
        self.contacts.reports(&self.bodies, &self.model, &self.mech)
    }

    /// Total kinetic energy of the live, moving blocks (summed in index order).
    pub fn kinetic_energy(&self) -> f64 {
        self.bodies
            .blocks
            .iter()
            .filter(|b| b.alive && !b.fixed)
            .map(|b| b.kinetic_energy())
            .sum()
    }

    /// Total energy: kinetic + gravity potential + normal spring energy.
    pub fn total_energy(&self) -> f64 {
        super::guard::total_energy(&self.model, &self.bodies, &self.contacts)
    }

    /// Heap and inline bytes held by the blocks (with their shapes and global corners), the
    /// pair slots (contact state) and the neighbour-search scratch; an estimate from the
    /// containers' capacities.
    pub fn memory_bytes(&self) -> usize {
        let m = self.memory_breakdown();
        m.blocks + m.shapes + m.contacts + m.scratch
    }

    /// [`World::memory_bytes`] by part.
    pub fn memory_breakdown(&self) -> MemoryBreakdown {
        use std::mem::size_of;
        let blocks_v = &self.bodies.blocks;
        let mut shapes = 0;
        let mut blocks = blocks_v.capacity() * size_of::<Block>();
        let mut seen: Vec<(*const Polyhedron, usize)> = blocks_v
            .iter()
            .enumerate()
            .map(|(i, b)| (Arc::as_ptr(&b.shape), i))
            .collect();
        seen.sort_unstable();
        seen.dedup_by_key(|x| x.0);
        for b in blocks_v {
            blocks += b.world_corners.capacity() * size_of::<Vec3>();
        }
        for &(_, i) in &seen {
            let p = &*blocks_v[i].shape;
            shapes += p.corners.capacity() * size_of::<Vec3>()
                + p.faces.capacity() * size_of::<Vec<usize>>()
                + p.faces.iter().map(|f| f.capacity() * 8).sum::<usize>()
                + p.edges.capacity() * 16
                + p.edge_faces.capacity() * 16
                + p.neighbours.capacity() * size_of::<Vec<usize>>()
                + p.neighbours.iter().map(|n| n.capacity() * 8).sum::<usize>();
        }
        let (contacts, scratch) = self.contacts.memory();
        MemoryBreakdown {
            blocks,
            shapes,
            contacts,
            scratch,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube() -> Polyhedron {
        Polyhedron::cuboid(1.0, 1.0, 1.0).expect("cube")
    }

    fn mat() -> MaterialSpec {
        MaterialSpec {
            e: 1e9,
            nu: 0.25,
            unit_weight: 2600.0 * 9.81,
        }
    }

    fn pair(kn: f64, ks: f64, tan_phi: f64) -> ContactSpec {
        ContactSpec { kn, ks, tan_phi }
    }

    fn world() -> World {
        let init = InitParams {
            gravity: Vec3::new(0.0, 0.0, -9.81),
            esizmn: 1.0,
            esizmx: 1.0,
            bsizmn: 1.0,
            bsizav: 1.0,
            ctdgrt: 0.1,
            gldgrt: 0.0,
            frac: 0.1,
            power2: 1.0,
            cells: [10, 10, 10],
            bsize: 2.0,
        };
        World::new(
            init,
            &[mat(), mat()],
            &[
                pair(1e8, 5e7, 0.5),
                pair(1e8, 5e7, 0.5),
                pair(1e8, 5e7, 0.5),
            ],
        )
        .expect("world")
    }

    fn spec(at: Vec3, material: usize) -> BlockSpec {
        BlockSpec {
            shape: cube(),
            position: at,
            rotation: UnitQuaternion::identity(),
            material,
            fixed: false,
            prototype: None,
        }
    }

    #[test]
    fn contactprop_of_pair_00_rescales_dt_aa3_aa4() {
        // deck-format.md CHNG CONTACTPROP: s = √(kn_old/kn_new); DT·s, AA3/s, AA4·s·ks_new/ks_old.
        let mut w = world();
        let c0 = w.model.params.consts.clone();
        w.set_contact_props(0, 0, &pair(4e8, 1e8, 0.7))
            .expect("pair");
        let c = w.model.params.consts.clone();
        assert!((c.dt - c0.dt * 0.5).abs() < 1e-18);
        assert!((c.aa3 - c0.aa3 / 0.5).abs() < 1e-9);
        assert!((c.aa4 - c0.aa4 * 0.5 * 2.0).abs() < 1e-9);
        assert_eq!(c.aa1, c0.aa1);
        assert_eq!(w.model.pairs.get(0, 0).tan_phi, 0.7);
        // Another pair leaves DT alone.
        w.set_contact_props(1, 0, &pair(1e9, 1e8, 0.2))
            .expect("pair");
        assert_eq!(w.model.params.consts.dt, c.dt);
        assert_eq!(w.model.pairs.get(0, 1).kn, 1e9);
    }

    #[test]
    fn copy_keeps_mass_and_constant_force_and_zeroes_motion() {
        let mut w = world();
        let i = w
            .add_block(spec(Vec3::new(5.0, 5.0, 5.0), 0))
            .expect("block");
        w.bodies.blocks[i].velocity = Vec3::new(1.0, 0.0, 0.0);
        w.bodies.blocks[i].const_force += Vec3::new(3.0, 0.0, 0.0);
        let j = w.copy_blocks(i, i, Vec3::new(0.0, 2.0, 0.0)).expect("copy");
        let (a, b) = (&w.bodies.blocks[i], &w.bodies.blocks[j]);
        assert_eq!(b.position, Vec3::new(5.0, 7.0, 5.0));
        assert_eq!(b.mass, a.mass);
        assert_eq!(b.const_force, a.const_force);
        assert_eq!(b.velocity, Vec3::zeros());
        assert!(
            (b.world_corners[0] - a.world_corners[0] - Vec3::new(0.0, 2.0, 0.0)).norm() < 1e-12
        );
    }

    #[test]
    fn block_outside_the_limits_is_eliminated_and_logged() {
        // engine.md §4.1: limits BSIZE/2 inside each face of [0, 20]³, i.e. [1, 19]³.
        let mut w = world();
        w.add_block(spec(Vec3::new(5.0, 5.0, 5.0), 0))
            .expect("block");
        w.add_block(spec(Vec3::new(5.0, 5.0, 0.9), 0))
            .expect("block");
        w.begin_run();
        w.step().expect("step");
        assert_eq!(w.block_count(), 1);
        assert_eq!(w.eliminations.len(), 1);
        assert_eq!(w.eliminations[0].block, 1);
        assert_eq!(w.eliminations[0].cycle, 0);
    }

    #[test]
    fn afrc_load_is_added_at_its_cycle() {
        // deck-format.md AFRC: at the cycle the vector is added permanently to the constant force.
        let mut w = world();
        let i = w
            .add_block(spec(Vec3::new(5.0, 5.0, 10.0), 0))
            .expect("block");
        let m = w.bodies.blocks[i].mass;
        w.schedule_load(ScheduledLoad {
            block: i,
            cycle: 3,
            moment: false,
            vector: Vec3::new(m * 2.0, 0.0, 0.0),
        });
        w.begin_run();
        for _ in 0..3 {
            w.step().expect("step");
        }
        assert_eq!(w.bodies.blocks[i].velocity.x, 0.0);
        w.step().expect("step");
        assert!((w.bodies.blocks[i].velocity.x - 2.0 * w.dt()).abs() < 1e-15);
        assert!((w.bodies.blocks[i].const_force.x - 2.0 * m).abs() < 1e-9);
    }

    #[test]
    fn skct_skips_contacts_between_the_materials() {
        // deck-format.md SKCT: full detection skips those material pairs, in either order.
        for skip in [false, true] {
            let mut w = world();
            w.add_plane(0, Vec3::new(5.0, 5.0, 5.0), Vec3::z(), vec![])
                .expect("plane");
            w.add_block(spec(Vec3::new(5.0, 5.0, 5.49), 1))
                .expect("block");
            if skip {
                w.set_skipped_materials(vec![(0, 1)]);
            }
            w.begin_run();
            w.step().expect("step");
            assert_eq!(w.contact_count(), if skip { 0 } else { 1 });
        }
    }

    #[test]
    fn timestep_fraction_follows_chng_timestep() {
        let mut w = world();
        w.set_timestep_fraction(0.05);
        let want = 0.05 * 2.0 * (2600.0f64 * 1.0 / 1e8).sqrt();
        assert!((w.dt() - want).abs() < 1e-15);
        assert!((w.model.params.consts.tolctc - 0.4 * 0.05).abs() < 1e-15);
    }

    #[test]
    fn too_large_time_step_is_stopped_with_a_clear_message() {
        // Issue 3 point 7: DT far above 2√(m/Kn) makes a resting block blow up; the run stops
        // naming the cycle, the block and DT against √(m/Kn).
        let mut w = world();
        // A domain large enough that the block is not eliminated first.
        w.model.params.init.bsize = 200.0;
        w.model.params.consts.elim_min = Vec3::new(100.0, 100.0, 100.0);
        w.model.params.consts.elim_max = Vec3::new(1900.0, 1900.0, 1900.0);
        w.add_plane(0, Vec3::new(1000.0, 1000.0, 1000.0), Vec3::z(), vec![])
            .expect("plane");
        w.add_block(spec(Vec3::new(1000.0, 1000.0, 1000.499), 0))
            .expect("block");
        w.set_dt(w.dt() * 30.0);
        w.begin_run();
        let err = w.run(2000, |_| true).expect_err("must stop");
        let msg = err.to_string();
        assert!(msg.starts_with("cycle "), "{msg}");
        assert!(msg.contains("DT = ") && msg.contains("√(m/Kn)"), "{msg}");
        assert!(
            msg.contains("√(m_e/Kn)") && msg.contains("eccentric"),
            "{msg}"
        );
        assert!(
            matches!(
                err,
                EngineError::EnergyGrowth { .. }
                    | EngineError::Overlap { .. }
                    | EngineError::NonFinite { .. }
            ),
            "{err:?}"
        );
    }

    #[test]
    fn excessive_overlap_is_stopped() {
        // A fast block into a soft plane: penetration beyond a quarter of its size.
        let mut w = world();
        w.set_contact_props(0, 0, &pair(1e3, 1e3, 0.5))
            .expect("pair");
        w.set_dt(1e-4);
        w.add_plane(0, Vec3::new(5.0, 5.0, 5.0), Vec3::z(), vec![])
            .expect("plane");
        let i = w
            .add_block(spec(Vec3::new(5.0, 5.0, 5.6), 0))
            .expect("block");
        w.begin_run();
        w.step().expect("first step");
        w.set_block_motion(i, Vec3::new(0.0, 0.0, -20.0), Vec3::zeros());
        let err = w.run(10_000, |_| true).expect_err("must stop");
        assert!(matches!(err, EngineError::Overlap { a: 0, .. }), "{err:?}");
        assert!(err.to_string().contains("plane 0"), "{err}");
    }

    #[test]
    fn first_step_halving_at_every_runn_but_not_after_rrst() {
        // engine.md §4.3: at c = 0 of every RUNN the new velocity is halved, unless RRST was run.
        let mut w = world();
        let i = w
            .add_block(spec(Vec3::new(5.0, 5.0, 10.0), 0))
            .expect("block");
        let (g, dt) = (-9.81, w.dt());
        w.begin_run();
        w.step().expect("step");
        assert!((w.bodies.blocks[i].velocity.z - 0.5 * g * dt).abs() < 1e-15);
        w.step().expect("step");
        assert!((w.bodies.blocks[i].velocity.z - 1.5 * g * dt).abs() < 1e-15);
        // A second RUNN halves the whole updated velocity again.
        w.begin_run();
        w.step().expect("step");
        assert!((w.bodies.blocks[i].velocity.z - 0.5 * 2.5 * g * dt).abs() < 1e-15);
        // After RRST: no halving.
        w.mark_restarted();
        w.begin_run();
        let v = w.bodies.blocks[i].velocity.z;
        w.step().expect("step");
        assert!((w.bodies.blocks[i].velocity.z - (v + g * dt)).abs() < 1e-15);
    }

    #[test]
    fn two_d_mode_keeps_motion_in_the_x_z_plane() {
        // engine.md §4.8: y motion and x/z rotation are zeroed.
        let mut w = world();
        w.model.params.two_d = true;
        let i = w
            .add_block(spec(Vec3::new(5.0, 5.0, 10.0), 0))
            .expect("block");
        w.bodies.blocks[i].const_force += Vec3::new(1e3, 1e3, 0.0);
        w.bodies.blocks[i].const_moment = Vec3::new(1e3, 1e3, 1e3);
        w.begin_run();
        w.run(10, |_| true).expect("run");
        let b = &w.bodies.blocks[i];
        assert_eq!(b.position.y, 5.0);
        assert!(b.velocity.x > 0.0 && b.velocity.y == 0.0);
        assert!(b.angular_velocity.y > 0.0);
        assert_eq!((b.angular_velocity.x, b.angular_velocity.z), (0.0, 0.0));
    }
}

//! The contact state of the world: one slot per candidate pair (its common plane, points, shear
//! history and forces), the Verlet neighbour lists that decide the candidates, and the phases of
//! a cycle that work on them (engine.md §4.2 steps 8–12): rebuild the candidates, detect every pair
//! and run the force law, then hand the forces to the blocks in a fixed order.
//!
//! Every function here works on explicit parts ([`Bodies`], [`Model`]), not on the world.

use super::bodies::Bodies;
use super::body::{Block, Other};
use super::detect::detect_blocks;
use super::error::EngineError;
use super::law::{
    ContactLaw, LawConstants, MechInput, PairForce, PointForce, ShearHistory, SideMotion, e_star,
    g_star, mech_pair_force, mech_point_forces,
};
use super::mech::{MechState, PairMech, SlotMech};
use super::par::for_each_mut;
use super::params::{InitParams, Model, PairProps, pair_dashpots};
use crate::contact::grid::CellGrid;
use crate::contact::wall::{WallPlane, centroid_distance, detect_wall, wall_volume_point};
use crate::contact::{
    CommonPlane, ContactGeometry, ContactPoint, ContactPoints, DetectParams, PairHistory,
};
use crate::geom::Vec3;
use serde::{Deserialize, Serialize};

/// The persistent state of one candidate pair: its last common plane and points, and its
/// shear history (engine.md §4.5 states; §4.7 shear carried across steps).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairSlot {
    /// Body A (block index).
    pub a: u32,
    /// Body B.
    pub b: Other,
    /// Whether the last detection kept a plane (real or potential contact).
    pub has_plane: bool,
    /// Last geometry (plane, gap, points).
    pub geom: ContactGeometry,
    /// Warm start of the next common-plane search (block–block pairs).
    pub warm: Option<PairHistory>,
    /// Sum of both blocks' step moves since the pair's last full check.
    pub moved: f64,
    /// How much more the two blocks may move before a discarded, clearly separated pair needs
    /// its next full check ([`super::detect::separated_clearance`]). Derived: not saved, and a
    /// restart's first cycle checks the pair in full, which gives the same result.
    #[serde(skip)]
    pub clearance: Clearance,
    /// Shear history.
    pub hist: ShearHistory,
    /// Forces of this step.
    pub force: PairForce,
    /// State of the model extensions (docs/mechanisms.md); not in the slot's own serde form:
    /// restarts of format version 3 carry it beside the slots (world.rs).
    #[serde(skip)]
    pub mech: SlotMech,
}

impl PairSlot {
    fn new(a: u32, b: Other) -> Self {
        PairSlot {
            a,
            b,
            has_plane: false,
            geom: ContactGeometry {
                plane: CommonPlane {
                    normal: Vec3::zeros(),
                    point: Vec3::zeros(),
                },
                gap: f64::INFINITY,
                points: ContactPoints::new(),
            },
            warm: None,
            moved: 0.0,
            clearance: Clearance::default(),
            hist: ShearHistory::default(),
            force: PairForce::default(),
            mech: SlotMech::default(),
        }
    }
    /// Key for ordering: (A, B).
    fn key(&self) -> (u32, Other) {
        (self.a, self.b)
    }
    /// Whether the pair is in real contact (some point in penetration).
    pub fn touching(&self) -> bool {
        self.force.active_points > 0
    }
}

/// A derived motion budget (see [`PairSlot::clearance`]) and the TOLCTC it was computed
/// with (a CHNG that changes TOLCTC changes the discard distance, so the budget then lapses).
/// It is not physical state: two slots that differ only in it compare equal, and it is not
/// serialised.
#[derive(Clone, Copy, Debug, Default)]
pub struct Clearance(pub f64, pub f64);

impl PartialEq for Clearance {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// One contact as reported to outputs, with the per-point forces the law applied.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactReport {
    /// Body A.
    pub a: usize,
    /// Body B.
    pub b: Other,
    /// The common plane.
    pub plane: CommonPlane,
    /// Gap (negative for overlap).
    pub gap: f64,
    /// Points.
    pub points: Vec<ContactPoint>,
    /// The force the law applied at each point (same order as `points`), from
    /// [`ContactLaw::point_forces`].
    pub point_forces: Vec<PointForce>,
    /// Σ normal spring force.
    pub normal_sum: f64,
    /// Shear force on A.
    pub shear: Vec3,
    /// Slipped.
    pub slipped: bool,
    /// Total force on A (B gets the opposite).
    pub force_a: Vec3,
}

/// Neighbour-search scratch: derived, rebuilt when needed, never saved.
#[derive(Clone, Debug, Default)]
pub(super) struct Scratch {
    grid: CellGrid,
    centres: Vec<Vec3>,
    radii: Vec<f64>,
    keys: Vec<(u32, Other)>,
    block_pairs: Vec<(u32, u32)>,
    /// Periodic boundaries: the block each ghost centre (after the blocks' own) is an image of.
    ghost_of: Vec<u32>,
    shifts: Vec<Vec3>,
}

impl Scratch {
    fn grid_dims_changed(&self, init: &InitParams) -> bool {
        self.grid.dims_and_size() != (init.cells, init.bsize)
    }
}

/// The contact state: pair slots in (A, B) order, the SKCT list, and whether the candidate
/// lists must be rebuilt at the next cycle.
#[derive(Clone, Debug, Default)]
pub struct Contacts {
    /// Candidate pairs with their state, sorted by (A, B).
    pub(super) slots: Vec<PairSlot>,
    /// SKCT: material pairs whose contacts are skipped.
    pub(super) skip: Vec<(usize, usize)>,
    /// The candidate lists are rebuilt at the next cycle (blocks, planes or materials changed).
    pub(super) rebuild: bool,
    pub(super) scratch: Scratch,
}

/// Whether the material pair (ma, mb) is in the SKCT list, in either order.
fn skipped(skip: &[(usize, usize)], ma: usize, mb: usize) -> bool {
    skip.iter()
        .any(|&(x, y)| (x == ma && y == mb) || (x == mb && y == ma))
}

/// The motion of a pair's body B (a block or a plane) and its material; a block B is taken at
/// its image nearest to A (`shift`, [`Contacts::image_of_b`]).
fn side_b(bodies: &Bodies, b: Other, shift: &Option<Vec3>) -> (SideMotion, usize) {
    match b {
        Other::Plane(kp) => {
            let p = &bodies.planes[kp as usize];
            (
                SideMotion {
                    centre: p.point,
                    velocity: p.velocity,
                    angular_velocity: Vec3::zeros(),
                },
                p.material,
            )
        }
        Other::Block(j) => {
            let b = &bodies.blocks[j as usize];
            let mut m = side_of(b);
            if let Some(sh) = shift {
                m.centre += sh;
            }
            (m, b.material)
        }
    }
}

fn side_of(a: &Block) -> SideMotion {
    SideMotion {
        centre: a.position,
        velocity: a.velocity,
        angular_velocity: a.angular_velocity,
    }
}

/// What the law of a pair with mechanisms `pm` needs beyond the pair table: E*, G*, R* (HRTZ)
/// and the wear work W of both surfaces (WEAR; 0 where `state` is `None`).
pub(super) fn mech_input(
    model: &Model,
    bodies: &Bodies,
    s: &PairSlot,
    pm: &PairMech,
    state: Option<&MechState>,
) -> MechInput {
    let a = &bodies.blocks[s.a as usize];
    let mut mi = MechInput {
        mech: *pm,
        e_star: 0.0,
        g_star: 0.0,
        r_star: 0.0,
        wear_work: 0.0,
    };
    if let Some(h) = pm.hertz {
        let mb = match s.b {
            Other::Block(j) => bodies.blocks[j as usize].material,
            Other::Plane(k) => bodies.planes[k as usize].material,
        };
        let (m1, m2) = (&model.materials[a.material], &model.materials[mb]);
        mi.e_star = e_star(m1, m2);
        mi.g_star = g_star(m1, m2);
        mi.r_star = if h.radius > 0.0 {
            h.radius
        } else {
            match s.b {
                Other::Block(j) => 0.5 * a.size().min(bodies.blocks[j as usize].size()),
                Other::Plane(_) => 0.5 * a.size(),
            }
        };
    }
    if let (Some(_), Some(st)) = (pm.wear, state) {
        mi.wear_work = st.block(s.a as usize)
            + match s.b {
                Other::Block(j) => st.block(j as usize),
                Other::Plane(k) => st.plane(k as usize),
            };
    }
    mi
}

/// Periodic boundaries: the ghost centres of the blocks whose images come within reach of the
/// periodic cell, appended after the blocks' own (`ghost_of` names each one's block). A small
/// block reaches its radius + the largest small radius + the skin; a block larger than a cell
/// (searched against all, `CellGrid::pairs`) its radius + the largest radius + the skin, so
/// every pair within reach through some image is found from one side or the other.
fn add_ghosts(s: &mut Scratch, model: &Model, bodies: &Bodies) {
    let bsize = model.params.init.bsize;
    let skin = model.params.skin;
    let live = || bodies.blocks.iter().filter(|b| b.alive);
    let r_all = live().map(|b| b.radius).fold(0.0, f64::max);
    let r_small = live()
        .filter(|b| b.radius <= bsize)
        .map(|b| b.radius)
        .fold(0.0, f64::max);
    for (i, b) in bodies.blocks.iter().enumerate() {
        if !b.alive {
            continue;
        }
        let other = if b.radius > bsize { r_all } else { r_small };
        model
            .periodic
            .ghost_shifts(&b.position, b.radius + other + skin, &mut s.shifts);
        for sh in &s.shifts {
            s.centres.push(b.position + sh);
            s.radii.push(b.radius);
            s.ghost_of.push(i as u32);
        }
    }
}

/// Periodic boundaries: the minimum image is the only one that can touch when, along every
/// periodic axis, the two widest bodies that can meet reach less than half a period together
/// (half extents + skin + 3·TOLCTC, the distance a potential contact is kept at). Fails with
/// the blocks and figures otherwise.
fn check_periodic_extents(model: &Model, bodies: &Bodies) -> Result<(), EngineError> {
    let k = &model.params;
    let margin = k.skin + 3.0 * k.consts.tolctc;
    for (d, axis) in model.periodic.axes.iter().enumerate() {
        let Some((lo, hi)) = axis else { continue };
        // The widest body, and the widest of another group (a master's pieces never meet
        // each other), in one pass.
        let mut w1: Option<(f64, usize, usize)> = None;
        let mut w2: Option<(f64, usize, usize)> = None;
        for (i, b) in bodies.blocks.iter().enumerate() {
            if !b.alive {
                continue;
            }
            let e = super::periodic::half_extent(&b.world_corners, &b.position, d);
            let w = (e, b.master.map_or(i, |m| bodies.blocks.len() + m), i);
            match w1 {
                Some(top) if w.0 <= top.0 => {
                    if w.1 != top.1 && w2.is_none_or(|x| w.0 > x.0) {
                        w2 = Some(w);
                    }
                }
                Some(top) => {
                    if w.1 != top.1 {
                        w2 = Some(top);
                    }
                    w1 = Some(w);
                }
                None => w1 = Some(w),
            }
        }
        let (Some((e1, _, i1)), Some((e2, _, i2))) = (w1, w2) else {
            continue;
        };
        let half = 0.5 * (hi - lo);
        if e1 + e2 + margin >= half {
            return Err(EngineError::Setup(format!(
                "periodic axis {} (period {} m): blocks {i1} and {i2} reach {:.6e} m and {:.6e} m \
                 along it, which with the skin and contact tolerance ({margin:.3e} m) is not less \
                 than half the period ({half:.6e} m); a pair could then touch through two images. \
                 Make the period longer than 2·({:.6e} m)",
                ["x", "y", "z"][d],
                hi - lo,
                e1,
                e2,
                e1 + e2 + margin
            )));
        }
    }
    Ok(())
}

/// The law's constants for one slot: those of the cycle, with the dashpots of the pair's own
/// mass under CDMP (`Damping::pair_ratio`, [`pair_dashpots`]); two immovable sides keep the
/// cycle's. The one place the per-pair dashpots are computed: the force loop and the reports
/// both call it.
pub(super) fn slot_law_constants(
    model: &Model,
    bodies: &Bodies,
    s: &PairSlot,
    props: &PairProps,
    lk: &LawConstants,
) -> LawConstants {
    let zeta = model.damping.pair_ratio;
    if zeta <= 0.0 {
        return *lk;
    }
    let ma = bodies.blocks[s.a as usize].response_mass();
    let mb = match s.b {
        Other::Block(j) => bodies.blocks[j as usize].response_mass(),
        Other::Plane(_) => None,
    };
    let m_pair = match (ma, mb) {
        (Some(a), Some(b)) => 1.0 / (1.0 / a + 1.0 / b),
        (Some(m), None) | (None, Some(m)) => m,
        (None, None) => return *lk,
    };
    let (aa3, aa4) = pair_dashpots(zeta, props.kn, props.ks, m_pair);
    LawConstants { aa3, aa4, ..*lk }
}

/// The law's constants of this cycle (engine.md §4.1).
pub(super) fn law_constants(model: &Model) -> LawConstants {
    let k = &model.params.consts;
    LawConstants {
        dt: k.dt,
        aa3: k.aa3,
        aa4: k.aa4,
        power2: model.params.init.power2,
        share_by_depth: model.point_depth == super::params::PointDepth::True,
    }
}

impl Contacts {
    /// Candidate pair slots in (A, B) order.
    pub fn slots(&self) -> &[PairSlot] {
        &self.slots
    }

    /// Where a slot's block B is met: `Some(shift)` to its image nearest to A across periodic
    /// boundaries (PBND, periodic.rs), `None` where it is met where it is (no periodic axis,
    /// a plane, or the nearest image is B itself).
    #[inline]
    pub(super) fn image_of_b(model: &Model, bodies: &Bodies, s: &PairSlot) -> Option<Vec3> {
        let per = &model.periodic;
        match s.b {
            Other::Block(j) if per.any() => {
                let sh = per.image_shift(
                    &bodies.blocks[s.a as usize].position,
                    &bodies.blocks[j as usize].position,
                );
                (sh != Vec3::zeros()).then_some(sh)
            }
            _ => None,
        }
    }

    /// Whether the two materials are skipped (SKCT).
    pub fn is_skipped(&self, ma: usize, mb: usize) -> bool {
        skipped(&self.skip, ma, mb)
    }

    /// The properties of a slot's material pair.
    pub(super) fn props<'m>(model: &'m Model, bodies: &Bodies, s: &PairSlot) -> &'m PairProps {
        let mb = match s.b {
            Other::Block(j) => bodies.blocks[j as usize].material,
            Other::Plane(k) => bodies.planes[k as usize].material,
        };
        model.pairs.get(bodies.blocks[s.a as usize].material, mb)
    }

    /// The mechanisms of a slot's material pair, if any is on.
    pub(super) fn mech_of<'m>(
        model: &'m Model,
        bodies: &Bodies,
        s: &PairSlot,
    ) -> Option<&'m PairMech> {
        let mb = match s.b {
            Other::Block(j) => bodies.blocks[j as usize].material,
            Other::Plane(k) => bodies.planes[k as usize].material,
        };
        model.mech.get(bodies.blocks[s.a as usize].material, mb)
    }

    /// Whether the candidate lists must be rebuilt this cycle: first cycle, a change of the
    /// model, or a block or plane that moved more than half the Verlet skin since the last
    /// build.
    pub(super) fn needs_rebuild(&self, first: bool, bodies: &Bodies, skin: f64) -> bool {
        let half_skin = 0.5 * skin;
        first
            || self.rebuild
            || bodies.blocks.iter().any(|b| {
                b.alive && (b.position - b.grid_ref).norm_squared() > half_skin * half_skin
            })
            || bodies
                .planes
                .iter()
                .any(|p| p.alive && p.moved_since_build > half_skin)
    }

    /// Rebuilds the candidate pair list, carrying over the state of pairs that stay. With
    /// periodic axes (PBND) the blocks near a periodic boundary are also searched as ghosts
    /// at their images; fails when some pair could touch through two images.
    pub(super) fn rebuild_pairs(
        &mut self,
        bodies: &mut Bodies,
        model: &Model,
    ) -> Result<(), EngineError> {
        let skin = model.params.skin;
        let init = &model.params.init;
        let s = &mut self.scratch;
        if s.grid_dims_changed(init) {
            s.grid = CellGrid::new(init.cells, init.bsize);
        }
        s.centres.clear();
        s.radii.clear();
        for b in &bodies.blocks {
            s.centres.push(b.position);
            s.radii.push(b.radius);
        }
        let blocks = &bodies.blocks;
        let n = blocks.len();
        s.ghost_of.clear();
        if model.periodic.any() {
            check_periodic_extents(model, bodies)?;
            add_ghosts(s, model, bodies);
        }
        let ghost_of = &s.ghost_of;
        let orig = |i: usize| {
            if i < n { i } else { ghost_of[i - n] as usize }
        };
        s.grid.build(&s.centres, |i| blocks[orig(i)].alive);
        // Headroom of 25% over the last count, so that after warm-up the lists do not grow.
        let grow = |len: usize| len + len / 4 + 16;
        let want = grow(s.block_pairs.len());
        if s.block_pairs.capacity() < want {
            s.block_pairs.reserve(want - s.block_pairs.len());
        }
        let want = grow(s.keys.len());
        if s.keys.capacity() < want {
            s.keys.reserve(want - s.keys.len());
        }
        let want = grow(self.slots.len());
        if self.slots.capacity() < want {
            self.slots.reserve(want - self.slots.len());
        }
        s.block_pairs.clear();
        let skip = &self.skip;
        s.grid.pairs(
            &s.centres,
            &s.radii,
            skin,
            |a, b| {
                let (a, b) = (orig(a), orig(b));
                let (ba, bb) = (&blocks[a], &blocks[b]);
                let both_fixed = ba.fixed && bb.fixed;
                let same_master = ba.master.is_some() && ba.master == bb.master;
                a != b && !both_fixed && !same_master && !skipped(skip, ba.material, bb.material)
            },
            &mut s.block_pairs,
        );
        if !s.ghost_of.is_empty() {
            // A pair met through a ghost is the pair of the blocks themselves (one slot; the
            // detection takes B's nearest image).
            for p in &mut s.block_pairs {
                let (x, y) = (orig(p.0 as usize) as u32, orig(p.1 as usize) as u32);
                *p = (x.min(y), x.max(y));
            }
            s.block_pairs.sort_unstable();
            s.block_pairs.dedup();
        }
        // Keys: for each A in order, its block partners then its planes.
        s.keys.clear();
        let mut bp = 0;
        for (a, ba) in blocks.iter().enumerate() {
            while bp < s.block_pairs.len() && s.block_pairs[bp].0 as usize == a {
                s.keys.push((a as u32, Other::Block(s.block_pairs[bp].1)));
                bp += 1;
            }
            if !ba.alive || ba.fixed {
                continue;
            }
            for (k, p) in bodies.planes.iter().enumerate() {
                if p.alive
                    && !skipped(skip, ba.material, p.material)
                    && centroid_distance(
                        &WallPlane {
                            point: p.point,
                            normal: p.normal,
                        },
                        &ba.position,
                    )
                    .abs()
                        <= ba.radius + skin
                {
                    s.keys.push((a as u32, Other::Plane(k as u32)));
                }
            }
        }
        // Merge in place: slots whose key left are marked, new keys are appended, then one
        // retain and one in-place sort (no second buffer). Growth keeps 25% headroom, so after
        // warm-up rebuilds do not allocate.
        let old_len = self.slots.len();
        let mut fresh = 0;
        let mut i = 0;
        for &key in &s.keys {
            while i < old_len && self.slots[i].key() < key {
                i += 1;
            }
            if i < old_len && self.slots[i].key() == key {
                i += 1;
            } else {
                fresh += 1;
            }
        }
        let need = old_len + fresh;
        if self.slots.capacity() < need {
            self.slots.reserve(need + need / 4 - old_len);
        }
        let mut i = 0;
        for &key in &s.keys {
            while i < old_len && self.slots[i].key() < key {
                self.slots[i].a = u32::MAX;
                i += 1;
            }
            if i < old_len && self.slots[i].key() == key {
                i += 1;
            } else {
                self.slots.push(PairSlot::new(key.0, key.1));
            }
        }
        for slot in &mut self.slots[i..old_len] {
            slot.a = u32::MAX;
        }
        self.slots.retain(|slot| slot.a != u32::MAX);
        self.slots.sort_unstable_by_key(|slot| slot.key());
        for b in &mut bodies.blocks {
            b.grid_ref = b.position;
        }
        for p in &mut bodies.planes {
            p.moved_since_build = 0.0;
        }
        self.rebuild = false;
        Ok(())
    }

    /// Detection for every candidate pair, then the force law, each in parallel over pairs
    /// (each pair writes only its own slot, so the result does not depend on the threads).
    /// Returns the time spent in detection and in the law.
    pub(super) fn detect_and_force(
        &mut self,
        bodies: &Bodies,
        model: &Model,
        mech: &MechState,
        first_cycle: bool,
    ) -> (std::time::Duration, std::time::Duration) {
        let params = &model.params;
        let mut ctx = DetectParams::new(params.consts.tolctc, params.init.frac);
        ctx.first_cycle = first_cycle;
        ctx.method = params.cp_method;
        ctx.true_depth = model.point_depth == super::params::PointDepth::True;
        ctx.volume = model.point_depth == super::params::PointDepth::Volume;
        let rough = params.rough_update;
        let blocks = &bodies.blocks;
        let planes = &bodies.planes;
        let t0 = std::time::Instant::now();
        for_each_mut(&mut self.slots, |s| {
            let a = &blocks[s.a as usize];
            let found = match s.b {
                Other::Plane(kp) => {
                    let p = &planes[kp as usize];
                    let wall = WallPlane {
                        point: p.point,
                        normal: p.normal,
                    };
                    let near =
                        centroid_distance(&wall, &a.position).abs() <= a.radius + ctx.tolctc / 2.0;
                    let found = near
                        && detect_wall(
                            &a.world_corners,
                            &a.position,
                            &wall,
                            ctx.tolctc,
                            &mut s.geom,
                        );
                    if found && ctx.volume {
                        let pa = crate::contact::PosedBlock::new(
                            &a.shape,
                            &a.world_corners,
                            a.position,
                            a.radius,
                        );
                        wall_volume_point(&pa, &mut s.geom);
                    }
                    found
                }
                Other::Block(j) => {
                    let b = &blocks[j as usize];
                    let shift = Self::image_of_b(model, bodies, s);
                    let mv = a.step_move + b.step_move;
                    if rough
                        && !ctx.first_cycle
                        && mv <= ctx.tolctc
                        && mv < s.clearance.0
                        && s.clearance.1 == ctx.tolctc
                    {
                        // Apart by more than the blocks have moved since the full check that
                        // found them apart: that check's outcome again (`separated_clearance`).
                        // A discarded pair's full check left `moved` = 0 and `warm` = None.
                        s.clearance.0 -= mv;
                        false
                    } else {
                        s.clearance = Clearance(0.0, ctx.tolctc);
                        let r = a.radius + b.radius;
                        let bc = match shift {
                            Some(sh) => b.position + sh,
                            None => b.position,
                        };
                        let near = (a.position - bc).norm_squared() <= r * r;
                        if !near {
                            s.warm = None;
                        }
                        if !rough {
                            s.moved = f64::INFINITY;
                        }
                        near && detect_blocks(
                            a,
                            b,
                            shift,
                            &mut s.warm,
                            &mut s.moved,
                            &mut s.clearance.0,
                            &ctx,
                            &mut s.geom,
                        )
                    }
                }
            };
            // States (engine.md §4.5): gap < 3·TOLCTC is kept (potential or real), else discarded.
            if !found || s.geom.gap >= 3.0 * ctx.tolctc {
                s.has_plane = false;
                s.geom.points.clear();
                s.geom.gap = f64::INFINITY;
                s.hist = ShearHistory::default();
                s.force = PairForce::default();
                s.mech = SlotMech::default();
            } else {
                s.has_plane = true;
            }
        });
        let t1 = std::time::Instant::now();
        let lk = law_constants(model);
        let law = params.law;
        let pairs = &model.pairs;
        for_each_mut(&mut self.slots, |s| {
            if !s.has_plane {
                return;
            }
            let a = &blocks[s.a as usize];
            let (mb, mat_b) = side_b(bodies, s.b, &Self::image_of_b(model, bodies, s));
            let props = pairs.get(a.material, mat_b);
            let lk = slot_law_constants(model, bodies, s, props, &lk);
            match model.mech.get(a.material, mat_b) {
                None => {
                    s.force = law.pair_force(&s.geom, &side_of(a), &mb, props, &lk, &mut s.hist);
                }
                Some(pm) => {
                    let mi = mech_input(model, bodies, s, pm, Some(mech));
                    s.force = mech_pair_force(
                        law,
                        &s.geom,
                        &side_of(a),
                        &mb,
                        props,
                        &mi,
                        &lk,
                        &mut s.hist,
                        &mut s.mech,
                    );
                }
            }
        });
        let t2 = std::time::Instant::now();
        (t1 - t0, t2 - t1)
    }

    /// Step 12: the contact forces onto the blocks, in slot order (fixed, thread-independent).
    /// Returns the work the moving planes did on the blocks over the step.
    pub(super) fn apply_forces(&self, bodies: &mut Bodies, dt: f64) -> f64 {
        let mut plane_work = 0.0;
        for s in &self.slots {
            if s.force.active_points == 0 {
                continue;
            }
            let f = &s.force;
            let a = &mut bodies.blocks[s.a as usize];
            a.contact_force += f.force_a;
            a.contact_moment += f.moment_a;
            match s.b {
                Other::Block(j) => {
                    let b = &mut bodies.blocks[j as usize];
                    b.contact_force -= f.force_a;
                    b.contact_moment += f.moment_b;
                }
                Other::Plane(k) => {
                    plane_work -= f.force_a.dot(&bodies.planes[k as usize].velocity) * dt;
                }
            }
        }
        plane_work
    }

    /// After the law (serial, slot order): the frictional work of the WEAR pairs is booked
    /// half to each surface, and the frictional and plastic work to the world's totals. Only
    /// called when some pair has a mechanism.
    pub(super) fn book_mech(&self, bodies: &Bodies, state: &mut MechState) {
        if state.block_wear.len() < bodies.blocks.len() {
            state.block_wear.resize(bodies.blocks.len(), 0.0);
        }
        if state.plane_wear.len() < bodies.planes.len() {
            state.plane_wear.resize(bodies.planes.len(), 0.0);
        }
        for s in &self.slots {
            if !s.has_plane {
                continue;
            }
            let (w, p) = (s.mech.friction_work, s.mech.plastic_work);
            if w != 0.0 {
                state.block_wear[s.a as usize] += 0.5 * w;
                match s.b {
                    Other::Block(j) => state.block_wear[j as usize] += 0.5 * w,
                    Other::Plane(k) => state.plane_wear[k as usize] += 0.5 * w,
                }
                state.friction_work += w;
            }
            state.plastic_work += p;
        }
    }

    /// The real contacts with their forces, in (A, B) order; the per-point forces come from
    /// the law that produced the pair's force ([`ContactLaw::point_forces`]).
    pub(super) fn reports<'a>(
        &'a self,
        bodies: &'a Bodies,
        model: &'a Model,
        mech: &'a MechState,
    ) -> impl Iterator<Item = ContactReport> + 'a {
        let lk = law_constants(model);
        self.slots.iter().filter(|s| s.touching()).map(move |s| {
            let a = &bodies.blocks[s.a as usize];
            let (mb, mat_b) = side_b(bodies, s.b, &Self::image_of_b(model, bodies, s));
            let props = model.pairs.get(a.material, mat_b);
            let lk = slot_law_constants(model, bodies, s, props, &lk);
            let law = model.params.law;
            let point_forces = match model.mech.get(a.material, mat_b) {
                None => law.point_forces(&s.geom, &side_of(a), &mb, props, &lk, &s.hist),
                Some(pm) => {
                    let mi = mech_input(model, bodies, s, pm, Some(mech));
                    mech_point_forces(
                        law,
                        &s.geom,
                        &side_of(a),
                        &mb,
                        props,
                        &mi,
                        &lk,
                        &s.hist,
                        &s.mech,
                    )
                }
            };
            ContactReport {
                a: s.a as usize,
                b: s.b,
                plane: s.geom.plane,
                gap: s.geom.gap,
                points: s.geom.points.to_vec(),
                point_forces,
                normal_sum: s.force.normal_sum,
                shear: s.hist.shear,
                slipped: s.hist.slipped,
                force_a: s.force.force_a,
            }
        })
    }

    /// Periodic boundaries (PBND): per axis, the normal force the stones carry across the
    /// periodic boundary (compression positive: −Σ sign(n)·F_A,d over the real contacts met
    /// through an image shifted n periods along d, F_A the pair's force on A) and the number of
    /// those contacts. Zero on an axis that is not periodic. The transverse plane's reaction of
    /// a rigid-walled slice is the same measure (thesis Fig. 6.9's residual horizontal force).
    pub(super) fn periodic_transfer(&self, bodies: &Bodies, model: &Model) -> [(f64, usize); 3] {
        let mut out = [(0.0, 0); 3];
        if !model.periodic.any() {
            return out;
        }
        for s in self.slots.iter().filter(|s| s.touching()) {
            let Some(sh) = Self::image_of_b(model, bodies, s) else {
                continue;
            };
            for (d, o) in out.iter_mut().enumerate() {
                if sh[d] != 0.0 {
                    o.0 -= sh[d].signum() * s.force.force_a[d];
                    o.1 += 1;
                }
            }
        }
        out
    }

    /// Number of pairs in real contact.
    pub fn contact_count(&self) -> usize {
        self.slots.iter().filter(|s| s.touching()).count()
    }

    /// Bytes held by the slots and by the neighbour-search scratch.
    pub(super) fn memory(&self) -> (usize, usize) {
        use std::mem::size_of;
        let s = &self.scratch;
        (
            self.slots.capacity() * size_of::<PairSlot>(),
            s.centres.capacity() * 24
                + s.radii.capacity() * 8
                + s.keys.capacity() * size_of::<(u32, Other)>()
                + s.block_pairs.capacity() * 8
                + s.ghost_of.capacity() * 4
                + s.shifts.capacity() * 24
                + s.grid.memory_bytes(),
        )
    }
}

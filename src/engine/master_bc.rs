//! Master blocks built from GENM records and driven by their boundary conditions (deck-format.md
//! GENM, MBLK, CMBC; §4.4). The rigid body itself is [`Master`] (master.rs); here each cycle's
//! BCs are turned into its [`MasterControl`] (imposed velocities) and its BC force.
//!
//! Motion per cycle (engine.md §4.2 step 3, §4.4), from the contact forces of the previous cycle:
//! - **No whole-body motion BC** (including no BC at all): the master translates only. A DOF
//!   (x, y, z) named by a motion BC is displacement-controlled: it moves by the BC increment times
//!   the direction component on that DOF while the BC runs (nsteps steps), and is locked once it
//!   has run out (a BC of value 0 or speed 0 is a lock). A DOF with no motion BC moves under the
//!   summed slave forces (gravity, contacts, force BCs) with the blocks' damped update
//!   v ← (AA1·v + DT·F/M)·AA2 and its first-step halving.
//! - **A whole-body motion BC** (node −1, bctype 0 or 1): pure displacement control. Each step the
//!   active BCs' increments are summed: translations shift every slave, rotations (rotation
//!   vector increment·d, radians) turn the master about its centroid; velocities are
//!   increment/DT. Once every BC has run out the master stays where it is.
//!
//! Differences from the original (docs/differences-from-bloks3d.md, "Master BCs"): the master's
//! own velocity is used (the original uses its last slave's); sine and extension BCs run on the
//! BC's own step clock; deformable masters (mtype −1) are refused.

use super::bc::{BcLaw, BcTarget, MasterBc};
pub use super::bodies::MasterLoading;
use super::body::Other;
use super::error::EngineError;
use super::master::{Master, MasterControl};
use super::world::{BlockSpec, World};
use crate::geom::Vec3;
use nalgebra::UnitQuaternion;

/// GENM's per-master numbers: `mtype` (1 rigid; −1 deformable, refused), material, nnode,
/// destinations, and the BC list.
#[derive(Clone, Debug, PartialEq)]
pub struct MasterSpec {
    /// 1 = rigid. −1 (deformable) is refused: bloks3d has no deformable blocks.
    pub mtype: i64,
    /// Material index.
    pub material: usize,
    /// Number of master nodes (recorded).
    pub nnode: usize,
    /// Destination entries per slave (may be empty).
    pub destinations: Vec<Vec<i64>>,
    /// Boundary conditions.
    pub bcs: Vec<MasterBc>,
}

/// Where a master's slaves come from.
#[derive(Clone, Debug)]
pub enum MasterSlaves {
    /// GENM LIBRARY: new blocks (see [`slave_spec`] for the placement).
    New(Vec<BlockSpec>),
    /// GENM FILE: existing individual blocks.
    Existing(Vec<usize>),
}

/// Measured state of a master, for outputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MasterReport {
    /// Centroid.
    pub centroid: Vec3,
    /// Displacement of the centroid since the master was made.
    pub displacement: Vec3,
    /// Velocity.
    pub velocity: Vec3,
    /// Angular velocity.
    pub angular_velocity: Vec3,
    /// Resultant force of the slaves' contacts (on the master), last cycle.
    pub contact_force: Vec3,
    /// Resultant moment of the slaves' contacts about the master centroid, last cycle.
    pub contact_moment: Vec3,
}

fn check_bcs(bcs: &[MasterBc]) -> Result<(), EngineError> {
    for (i, bc) in bcs.iter().enumerate() {
        if bc.target == BcTarget::Rotation && bc.node != -1 {
            return Err(EngineError::Setup(format!(
                "master BC {i}: a rotation BC acts on the whole body and needs node -1, found {}",
                bc.node
            )));
        }
        if !(-1..=2).contains(&bc.node) {
            return Err(EngineError::Setup(format!(
                "master BC {i}: node must be -1 or 0/1/2 for a rigid master, found {}",
                bc.node
            )));
        }
    }
    Ok(())
}

fn check_spec(spec: &MasterSpec, nslave: usize) -> Result<(), EngineError> {
    if spec.mtype == -1 {
        return Err(EngineError::Setup(
            "deformable master blocks (mtype -1) are not supported: bloks3d has rigid blocks only (see docs/differences-from-bloks3d.md)".into(),
        ));
    }
    if spec.mtype != 1 {
        return Err(EngineError::Setup(format!(
            "master type must be 1 (rigid) or -1 (deformable), found {}",
            spec.mtype
        )));
    }
    if nslave == 0 {
        return Err(EngineError::Setup(
            "a master block needs at least one slave".into(),
        ));
    }
    check_bcs(&spec.bcs)
}

impl World {
    /// GENM (FILE or LIBRARY): makes a master of new or existing blocks with its BCs; returns
    /// the master index.
    pub fn add_master_spec(
        &mut self,
        spec: MasterSpec,
        slaves: MasterSlaves,
    ) -> Result<usize, EngineError> {
        let n = match &slaves {
            MasterSlaves::New(v) => v.len(),
            MasterSlaves::Existing(v) => v.len(),
        };
        check_spec(&spec, n)?;
        if spec.material >= self.model.materials.len() {
            return Err(EngineError::Setup(format!(
                "master material {} does not exist ({} materials)",
                spec.material,
                self.model.materials.len()
            )));
        }
        let first = self.bodies.blocks.len();
        let idx = match slaves {
            MasterSlaves::Existing(v) => {
                for (k, i) in v.iter().enumerate() {
                    if v[..k].contains(i) {
                        return Err(EngineError::Setup(format!(
                            "block {i} is listed twice as a slave"
                        )));
                    }
                }
                v
            }
            MasterSlaves::New(specs) => {
                let mut v = Vec::with_capacity(specs.len());
                for s in specs {
                    match self.add_block(s) {
                        Ok(i) => v.push(i),
                        Err(e) => {
                            self.bodies.blocks.truncate(first);
                            return Err(e);
                        }
                    }
                }
                v
            }
        };
        let m = match self.add_master_of_blocks(idx, spec.material) {
            Ok(m) => m,
            Err(e) => {
                self.bodies.blocks.truncate(first);
                return Err(e);
            }
        };
        self.sync_loading();
        self.bodies.master_bcs[m] = MasterLoading {
            nnode: spec.nnode,
            destinations: spec.destinations,
            origin: self.bodies.masters[m].position,
            bcs: spec.bcs,
            stiffness: 0.0,
        };
        Ok(m)
    }

    /// GENM LIBRARY: a master of new slave blocks (placed with [`slave_spec`]) with its BCs.
    pub fn add_master(
        &mut self,
        spec: MasterSpec,
        slaves: Vec<BlockSpec>,
    ) -> Result<usize, EngineError> {
        self.add_master_spec(spec, MasterSlaves::New(slaves))
    }

    /// GENM FILE: a master of existing individual blocks with its BCs.
    pub fn add_master_from_blocks(
        &mut self,
        spec: MasterSpec,
        blocks: &[usize],
    ) -> Result<usize, EngineError> {
        self.add_master_spec(spec, MasterSlaves::Existing(blocks.to_vec()))
    }

    /// The masters (slots; deleted ones stay with `alive = false`).
    pub fn masters(&self) -> &[Master] {
        &self.bodies.masters
    }

    /// Gives every master a loading record (masters made by `add_master` have no BCs).
    fn sync_loading(&mut self) {
        while self.bodies.master_bcs.len() < self.bodies.masters.len() {
            let origin = self.bodies.masters[self.bodies.master_bcs.len()].position;
            self.bodies.master_bcs.push(MasterLoading {
                origin,
                ..Default::default()
            });
        }
    }

    fn loading_mut(&mut self, m: usize) -> Result<&mut MasterLoading, EngineError> {
        if m >= self.bodies.masters.len() {
            return Err(EngineError::Setup(format!(
                "master {m} does not exist ({} masters)",
                self.bodies.masters.len()
            )));
        }
        self.sync_loading();
        Ok(&mut self.bodies.master_bcs[m])
    }

    /// MBLK / CMBC: replaces a master's BCs (their step clocks start now).
    pub fn set_master_bcs(&mut self, m: usize, bcs: Vec<MasterBc>) -> Result<(), EngineError> {
        check_bcs(&bcs)?;
        self.loading_mut(m)?.bcs = bcs;
        self.energy.reset();
        Ok(())
    }

    /// Number of masters.
    pub fn master_count(&self) -> usize {
        self.bodies.masters.len()
    }

    /// Master `m`, if it exists.
    pub fn master(&self, m: usize) -> Option<&Master> {
        self.bodies.masters.get(m)
    }

    /// Displacement of master `m`'s centroid since it was made.
    pub fn master_displacement(&self, m: usize) -> Option<Vec3> {
        let ms = self.bodies.masters.get(m)?;
        let origin = self
            .bodies
            .master_bcs
            .get(m)
            .map_or(ms.position, |l| l.origin);
        Some(ms.position - origin)
    }

    /// Resultant force (on the master) and moment about the master centroid of its slaves'
    /// contacts in the last cycle (summed in slave order).
    pub fn master_contact_force(&self, m: usize) -> Option<(Vec3, Vec3)> {
        let ms = self.bodies.masters.get(m)?;
        Some(self.bodies.slave_contacts(ms))
    }

    /// Everything an output line needs about master `m`.
    pub fn master_report(&self, m: usize) -> Option<MasterReport> {
        let ms = self.bodies.masters.get(m)?;
        let (f, t) = self.bodies.slave_contacts(ms);
        Some(MasterReport {
            centroid: ms.position,
            displacement: self.master_displacement(m)?,
            velocity: ms.velocity,
            angular_velocity: ms.angular_velocity,
            contact_force: f,
            contact_moment: t,
        })
    }

    /// Sets each master's control (imposed velocities) and BC force for this cycle from its
    /// BCs (engine.md §4.4), advancing the BC clocks. Called at the start of step 3, before the
    /// masters move; masters without BCs keep the control they have.
    pub(crate) fn apply_master_bcs(&mut self) {
        if self.bodies.master_bcs.is_empty() {
            return;
        }
        self.sync_loading();
        let dt = self.model.params.consts.dt;
        self.master_stiffness();
        for mi in 0..self.bodies.masters.len() {
            if !self.bodies.masters[mi].alive || self.bodies.master_bcs[mi].bcs.is_empty() {
                continue;
            }
            let (fc, _) = self.bodies.slave_contacts(&self.bodies.masters[mi]);
            let weight = self.model.params.init.gravity * self.bodies.masters[mi].mass;
            let stiffness = self.bodies.master_bcs[mi].stiffness;
            let bcs = &mut self.bodies.master_bcs[mi].bcs;
            let whole = bcs.iter().any(|b| b.is_whole_body_motion());
            let mut dx = Vec3::zeros();
            let mut dtheta = Vec3::zeros();
            let mut controlled = [false; 3];
            let mut fbc = Vec3::zeros();
            let mut tilt: Option<Vec3> = None;
            for bc in bcs.iter_mut() {
                if bc.law == BcLaw::Tilt {
                    tilt = Some(bc.direction / bc.direction.norm());
                    continue;
                }
                let node = bc.node;
                let on_dof = move |d: Vec3| {
                    if node < 0 {
                        d
                    } else {
                        axis(node) * d[node as usize]
                    }
                };
                if bc.target == BcTarget::Force {
                    if !whole && bc.active() {
                        fbc += on_dof(bc.direction) * bc.force_value(dt);
                    }
                    advance_clock(bc);
                    continue;
                }
                if let BcLaw::Pressure {
                    target,
                    max_speed,
                    ref mut holding,
                } = bc.law
                {
                    // The constructor guarantees a DOF (node 0..2) with a nonzero component.
                    let d = node as usize;
                    let s = bc.direction[d].signum();
                    if !*holding && -fc[d] * s >= target {
                        *holding = true;
                    }
                    bc.elapsed += 1;
                    if *holding {
                        if !whole {
                            fbc[d] += s * target - weight[d];
                        }
                    } else {
                        controlled[d] = true;
                        dx[d] += s * max_speed * dt;
                    }
                    continue;
                }
                if node >= 0 {
                    controlled[node as usize] = true;
                }
                if let BcLaw::Servo {
                    target,
                    gain,
                    max_speed,
                    ref mut integral,
                } = bc.law
                {
                    let u = bc.direction / bc.direction.norm();
                    let err = target + fc.dot(&u);
                    let v = if gain > 0.0 {
                        (gain * err).clamp(-max_speed, max_speed)
                    } else if stiffness > 0.0 {
                        // Automatic PI gain: the error shrinks by about α per step.
                        let alpha = if gain < 0.0 { -gain } else { 0.2 };
                        let beta = 0.25 * alpha * alpha;
                        let raw = (alpha * err + beta * (*integral + err)) / (stiffness * dt);
                        if raw.abs() < max_speed {
                            *integral += err;
                        }
                        raw.clamp(-max_speed, max_speed)
                    } else {
                        // No contact: approach at full speed.
                        *integral = 0.0;
                        max_speed * err.signum()
                    };
                    bc.elapsed += 1;
                    dx += on_dof(u) * (v * dt);
                    continue;
                }
                let s = if bc.active() {
                    bc.motion_increment(dt)
                } else {
                    0.0
                };
                if bc.target == BcTarget::Rotation {
                    dtheta += bc.direction * s;
                } else {
                    dx += on_dof(bc.direction) * s;
                }
                advance_clock(bc);
            }
            let ms = &mut self.bodies.masters[mi];
            if whole {
                ms.control = MasterControl {
                    translation: [Some(dx.x / dt), Some(dx.y / dt), Some(dx.z / dt)],
                    rotation: Some(dtheta / dt),
                    no_spin: None,
                };
                ms.bc_force = Vec3::zeros();
            } else {
                let mut t = [None; 3];
                for d in 0..3 {
                    if controlled[d] {
                        t[d] = Some(dx[d] / dt);
                    }
                }
                ms.control = MasterControl {
                    translation: t,
                    rotation: if tilt.is_some() {
                        None
                    } else {
                        Some(Vec3::zeros())
                    },
                    no_spin: tilt,
                };
                ms.bc_force = fbc;
            }
        }
    }

    /// Work of the BC forces over the step on masters that are not driven (a driven master is
    /// an outside agent: its work is counted through its contacts in world.rs).
    pub(crate) fn master_force_work(&self) -> f64 {
        let dt = self.model.params.consts.dt;
        self.bodies
            .masters
            .iter()
            .filter(|m| m.alive && m.control.translation.iter().all(|t| t.is_none()))
            .map(|m| m.bc_force.dot(&m.velocity) * dt)
            .sum()
    }

    /// Summed tangent normal stiffness of the active contact points of each master's slaves
    /// (the servo's automatic gain): kn, plus K1·POWER2·d^(POWER2−1) with the original's law.
    fn master_stiffness(&mut self) {
        let any_auto = self.bodies.master_bcs.iter().any(|m| {
            m.bcs
                .iter()
                .any(|b| matches!(b.law, BcLaw::Servo { gain, .. } if gain <= 0.0))
        });
        for l in &mut self.bodies.master_bcs {
            l.stiffness = 0.0;
        }
        if !any_auto {
            return;
        }
        let nonlinear = self.model.params.law == super::params::LawKind::Bloks3d;
        let p2 = self.model.params.init.power2;
        for s in &self.contacts.slots {
            if s.force.active_points == 0 {
                continue;
            }
            let a = &self.bodies.blocks[s.a as usize];
            let (mb, mat_b) = match s.b {
                Other::Block(j) => {
                    let b = &self.bodies.blocks[j as usize];
                    (b.master, b.material)
                }
                Other::Plane(p) => (None, self.bodies.planes[p as usize].material),
            };
            if a.master.is_none() && mb.is_none() {
                continue;
            }
            let pp = self.model.pairs.get(a.material, mat_b);
            let mut kn = 0.0;
            for pt in &s.geom.points {
                let d = -pt.overlap;
                if d > 0.0 {
                    kn += pp.kn;
                    if nonlinear {
                        kn += pp.k1 * p2 * d.powf(p2 - 1.0);
                    }
                }
            }
            for m in [a.master, mb].into_iter().flatten() {
                self.bodies.master_bcs[m].stiffness += kn;
            }
        }
    }
}

/// A BC's clock: one step acted; nsteps counts down (unlimited stays).
fn advance_clock(bc: &mut MasterBc) {
    if bc.nsteps > 0 {
        bc.elapsed += 1;
        if bc.nsteps != i64::MAX {
            bc.nsteps -= 1;
        }
    }
}

fn axis(node: i64) -> Vec3 {
    let mut a = Vec3::zeros();
    a[node as usize] = 1.0;
    a
}

/// GENM LIBRARY placement of one slave (deck-format.md GENM LIBRARY): the prototype's corners, given
/// relative to the master centroid, are scaled by `scale`, turned by the rotation vector
/// `rotation` (radians; a rotation by its length about its direction) and placed about the
/// master centroid `at`. The slave's material is the master's; `prototype` is its slavetype.
pub fn slave_spec(
    corners_about_master: &crate::geom::Polyhedron,
    at: Vec3,
    scale: f64,
    rotation: Vec3,
    material: usize,
    prototype: Option<usize>,
) -> BlockSpec {
    let q = UnitQuaternion::from_scaled_axis(rotation);
    let mut shape = corners_about_master.clone();
    for c in &mut shape.corners {
        *c = q.transform_vector(&(*c * scale));
    }
    let centroid = crate::geom::mass::mass_properties(&shape).centroid;
    BlockSpec {
        shape,
        position: at + centroid,
        rotation: UnitQuaternion::identity(),
        material,
        fixed: false,
        prototype,
    }
}

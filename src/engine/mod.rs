//! World state (blocks, masters, planes, materials, contacts) and one cycle: neighbour search →
//! contacts → force law → integration (engine.md §4.2).
//!
//! The engine knows no deck text, and it is the only code that changes physical state: the
//! world's parts are private to it, commands call its methods, outputs read its accessors.
//!
//! - **Setup**: [`World::new`]`(InitParams, &[MaterialSpec], &[ContactSpec])` derives DT,
//!   AA1–AA4, TOLCTC, K1 (engine.md §4.1, params.rs: the one home of each formula);
//!   `add_block(BlockSpec)`, `copy_blocks` (CBLK), `add_plane` (ABND), `set_plane_bcs` (MBND),
//!   `remove_plane` (EBND), `add_master(MasterSpec, slave BlockSpecs)` /
//!   `add_master_from_blocks` with their BCs (GENM; `set_master_bcs` for MBLK/CMBC,
//!   master_bc.rs), `delete_block`, `add_materials` (AMAT), `set_skipped_materials` (SKCT),
//!   `schedule_load` (AFRC), `set_constant_force` (AFDM/AHFDM), `set_model_choices` (CNFG),
//!   `set_law` (the linear option); the model extensions `set_hertz` (HRTZ), `set_wear` (WEAR),
//!   `set_plastic` (PLST), off unless set (mech.rs, law.rs `mech_pair_force`,
//!   docs/mechanisms.md).
//! - **Running**: `begin_run()` at each RUNN (c = 0: first-step halving unless
//!   `mark_restarted()` was called for RRST), then [`World::step`] (step.rs) or
//!   [`World::run`]`(n, observer)`; errors are [`EngineError`] (guards name cycle, blocks, cause).
//! - **CHNG** (change.rs): `set_timestep_fraction` (TIMESTEP), `set_contact_props`
//!   (CONTACTPROP), `scale_tolerance` (TOLERANCE), `set_contact_damping` (CTDGRT),
//!   `set_global_damping` (GLDGRT), `set_gravity` (GRAVITY), `set_power2` (EDISSIPATION),
//!   `set_material` (MATERIALTYPE); `zero_velocities` (ZVEL).
//! - **Outputs**: `blocks()`, `planes()`, `masters()`, `master_report`, `contacts()` (plane,
//!   gap, points and the law's per-point forces), `kinetic_energy`, `eliminations()`, `time()`,
//!   `cycle()`, `total_cycles()`, `params()`, `pairs()`.
//! - **Restarts**: `World` is serde-serialisable and complete (`state_bytes`, then
//!   `refresh_derived()` after decoding), in the fixed layout of world.rs; [`World::state_hash`]
//!   / `state_hash_hex` fingerprint it bit for bit. Thread count never changes a result.
//!
//! Parts and their files: the model (params.rs), bodies (bodies.rs, body.rs, master.rs,
//! plane.rs), contacts (contacts.rs, detect.rs, law.rs), the cycle (step.rs, integrate.rs,
//! master_bc.rs, bc.rs; par.rs, the one parallel loop, serial on one thread), guards (guard.rs,
//! error.rs), the model extensions (mech.rs; breakage.rs for BRKG: `set_breakage`,
//! `stone_strength`, `split_stone`, `break_state`).

pub mod bc;
pub mod bodies;
pub mod body;
pub mod breakage;
pub mod change;
pub mod contacts;
pub mod detect;
pub mod error;
pub mod guard;
pub mod hash;
pub mod integrate;
pub mod law;
pub mod master;
pub mod master_bc;
pub mod mech;
mod par;
pub mod params;
pub mod periodic;
pub mod plane;
pub mod scenario;
pub mod step;
pub mod world;

pub use bc::{BcLaw, BcTarget, MasterBc};
pub use bodies::MasterLoading;
pub use body::{Block, Other};
pub use contacts::{ContactReport, PairSlot};
pub use error::EngineError;
pub use law::{ContactLaw, PointForce};
pub use master::{Master, MasterControl};
pub use master_bc::{MasterReport, MasterSlaves, MasterSpec, slave_spec};
pub use params::{
    Constants, ContactSpec, Damping, GuardParams, InitParams, LawKind, Material, MaterialSpec,
    PairProps, PairTable, Params, PointDepth,
};
pub use periodic::Periodic;
pub use plane::{Plane, PlaneBc, PlaneMotionKind};
pub use world::{
    BlockSpec, Elimination, ForceReplace, HarmonicForce, ScheduledLoad, StepTimings, World,
};

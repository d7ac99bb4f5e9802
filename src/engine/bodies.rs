//! The bodies of the world: blocks, master blocks with their loading records, and planes
//! (boundaries), each kept in slots by index (deleted ones stay with `alive = false`, as the
//! original keeps its numbering).

use super::bc::MasterBc;
use super::body::Block;
use super::master::Master;
use super::plane::Plane;
use crate::geom::Vec3;
use serde::{Deserialize, Serialize};

/// What GENM records about a master beyond its rigid body, and its BCs (with their state).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MasterLoading {
    /// Number of master nodes (GENM `nnode`; recorded, rigid masters do not use it).
    pub nnode: usize,
    /// Per slave, its corners' destination entries (master node numbers), as read.
    pub destinations: Vec<Vec<i64>>,
    /// Centroid when the master was made (displacement reference).
    pub origin: Vec3,
    /// Boundary conditions, applied in order.
    pub bcs: Vec<MasterBc>,
    /// Scratch: summed tangent normal stiffness of the slaves' contact points this cycle (the
    /// servo's automatic gain); derived each cycle, not state.
    #[serde(skip)]
    pub stiffness: f64,
}

/// Blocks, masters (with their loading records, one per master once any has BCs) and planes.
#[derive(Clone, Debug, Default)]
pub struct Bodies {
    /// Block slots.
    pub(super) blocks: Vec<Block>,
    /// Master slots.
    pub(super) masters: Vec<Master>,
    /// Loading record of each master.
    pub(super) master_bcs: Vec<MasterLoading>,
    /// Plane slots (ABND).
    pub(super) planes: Vec<Plane>,
}

impl Bodies {
    /// Σ contact force on a master's slaves and its moment about the master centroid, from the
    /// forces accumulated in the last cycle (summed in slave order).
    pub(super) fn slave_contacts(&self, ms: &Master) -> (Vec3, Vec3) {
        let mut f = Vec3::zeros();
        let mut t = Vec3::zeros();
        for &i in &ms.slaves {
            let b = &self.blocks[i];
            if !b.alive {
                continue;
            }
            f += b.contact_force;
            t += b.contact_moment + (b.position - ms.position).cross(&b.contact_force);
        }
        (f, t)
    }
}

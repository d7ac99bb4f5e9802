//! The print-interval means of the masters' contact forces that `masters.csv` and the shear
//! curve read.

use crate::engine::World;
use crate::geom::Vec3;

/// Print-interval means of the masters' contact forces (`masters.csv` `fx_mean,fy_mean,fz_mean`,
/// what a load cell reads; the shear curve uses them). The sums restart at each RUNN, after
/// each print row and after each restart written, so an interrupted run resumed from a restart
/// writes the same rows as one that was not interrupted, and a restart holds no sums.
#[derive(Clone, Debug, Default)]
pub struct ForceMeans {
    sums: Vec<Vec3>,
    cycles: u64,
}

impl ForceMeans {
    /// Forgets the sums.
    pub fn reset(&mut self) {
        self.sums.clear();
        self.cycles = 0;
    }

    /// Adds one cycle's contact force of each live master (`World::master_contact_force`, the
    /// quantity a servo or pressure BC measures).
    pub fn add(&mut self, w: &World) {
        let n = w.master_count();
        if self.sums.len() != n {
            self.sums.resize(n, Vec3::zeros());
        }
        for (i, s) in self.sums.iter_mut().enumerate() {
            if w.masters()[i].alive
                && let Some((f, _)) = w.master_contact_force(i)
            {
                *s += f;
            }
        }
        self.cycles += 1;
    }

    /// The means, one per master, or `None` when no cycle was added.
    pub fn means(&self) -> Option<Vec<Vec3>> {
        (self.cycles > 0).then(|| self.sums.iter().map(|s| s / self.cycles as f64).collect())
    }
}

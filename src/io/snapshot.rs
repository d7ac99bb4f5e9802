//! A plain-data picture of the model at one moment: what every output writer reads.
//!
//! The engine fills a [`Snapshot`] at an NPRINT or NPLOT event; the writers in `io::vtk`,
//! `io::legacy`, `io::csv_out` and `io::runlog` are pure functions of it. Indices are the
//! original's, 0-based (deck-format.md): block slots, master and boundary (plane) indices, materials,
//! library prototypes. Units are SI.

use crate::geom::Vec3;
use serde::{Deserialize, Serialize};

/// What a contact's A or B is (the original's `Aflag`/`Bflag`, outputs.md (the original's files)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum BodyKind {
    /// An individual block (flag 0).
    Individual,
    /// A slave block of a master (flag 1).
    Slave,
    /// A boundary plane (flag −1); the index is the plane's.
    Wall,
}

impl BodyKind {
    /// The original's flag: 0 individual, 1 slave, −1 wall.
    pub fn flag(self) -> i32 {
        match self {
            BodyKind::Individual => 0,
            BodyKind::Slave => 1,
            BodyKind::Wall => -1,
        }
    }
}

/// One block (individual or slave) in global coordinates.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BlockView {
    /// Block slot index (0-based; the plot file writes id + 1).
    pub id: usize,
    /// Material index (0-based).
    pub material: usize,
    /// The original's `nbtype`: library prototype index for rigid blocks (≥ 0), −1 brick or −4
    /// tetrahedron for deformable ones.
    pub shape: i32,
    /// Master index when the block is a slave.
    pub master: Option<usize>,
    /// Fixed block (takes no loads).
    pub fixed: bool,
    /// Corners in global coordinates.
    pub corners: Vec<Vec3>,
    /// Faces as corner indices, counter-clockwise seen from outside.
    pub faces: Vec<Vec<usize>>,
    /// Centroid (global).
    pub centroid: Vec3,
    /// Translational velocity.
    pub velocity: Vec3,
    /// Angular velocity (global axes).
    pub angular_velocity: Vec3,
    /// Centroid displacement since the run started.
    pub displacement: Vec3,
    /// Block size (the scale it was generated at, m).
    pub size: f64,
    /// Mass (kg).
    pub mass: f64,
    /// Principal moments of inertia (kg·m²), in the order of `principal_axes`.
    pub principal_moments: Vec3,
    /// Principal axis directions in global coordinates (the rows of the original's `princpdir`).
    pub principal_axes: [Vec3; 3],
    /// Constant (gravity and AFRC) force on the block; with the contact forces of the snapshot
    /// it gives the unbalanced force.
    pub constant_force: Vec3,
}

impl BlockView {
    /// The plot file's type: nbtype + 1 for rigid blocks, |nbtype| for deformable ones (outputs.md (the original's files)).
    pub fn legacy_type(&self) -> i32 {
        if self.shape >= 0 {
            self.shape + 1
        } else {
            -self.shape
        }
    }

    /// Kinetic energy ½ m v² + ½ Σ Iₖ (ω·eₖ)² in the principal frame (thesis Eq. 2.8–2.9).
    pub fn kinetic_energy(&self) -> f64 {
        let mut e = 0.5 * self.mass * self.velocity.norm_squared();
        for k in 0..3 {
            let w = self.angular_velocity.dot(&self.principal_axes[k]);
            e += 0.5 * self.principal_moments[k] * w * w;
        }
        e
    }
}

/// One contact point of a contact.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactPointView {
    /// Position on the common plane (global).
    pub point: Vec3,
    /// Signed overlap: negative means penetration (engine.md §4.6).
    pub overlap: f64,
    /// Normal force at the point, Fnc (N, ≥ 0 when pressing).
    pub normal_force: f64,
    /// Shear force at the point, Fsc.
    pub shear_force: Vec3,
}

impl ContactPointView {
    /// True when the point penetrates (overlap < 0) and so carries force (outputs.md (the original's files)).
    pub fn penetrates(&self) -> bool {
        self.overlap < 0.0
    }
}

/// One contact (a pair and its common plane).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactView {
    /// Body A (block index, or plane index when `a_kind` is `Wall`).
    pub a: usize,
    /// Body B (block index, or plane index when `b_kind` is `Wall`).
    pub b: usize,
    /// What A is.
    pub a_kind: BodyKind,
    /// What B is.
    pub b_kind: BodyKind,
    /// A real contact (gap < 0 at the last detection); potential contacts are not written.
    pub real: bool,
    /// Gap across the common plane, negative for overlap (engine.md §4.5).
    pub gap: f64,
    /// The shear force reached the Coulomb cap (engine.md §4.7).
    pub slipped: bool,
    /// Common-plane unit normal, from A towards B.
    pub normal: Vec3,
    /// A point on the common plane.
    pub plane_point: Vec3,
    /// Total normal force Fns (N).
    pub normal_force: f64,
    /// Total shear force Fss.
    pub shear_force: Vec3,
    /// Contact points.
    pub points: Vec<ContactPointView>,
}

impl ContactView {
    /// Force on B at point `k`: Fnc·n − Fsc, or zero when the point does not penetrate
    /// (outputs.md (the original's files), §4.7: A receives Fsc − Fnc·n, B the opposite).
    pub fn force_on_b(&self, k: usize) -> Vec3 {
        let p = &self.points[k];
        if p.penetrates() {
            self.normal * p.normal_force - p.shear_force
        } else {
            Vec3::zeros()
        }
    }

    /// Normal force vector on B at point `k` (Fnc·n, zero without penetration).
    pub fn normal_force_vector(&self, k: usize) -> Vec3 {
        let p = &self.points[k];
        if p.penetrates() {
            self.normal * p.normal_force
        } else {
            Vec3::zeros()
        }
    }

    /// Shear force vector on B at point `k` (−Fsc, zero without penetration).
    pub fn shear_force_vector(&self, k: usize) -> Vec3 {
        let p = &self.points[k];
        if p.penetrates() {
            -p.shear_force
        } else {
            Vec3::zeros()
        }
    }

    /// Deepest penetration among the points (≥ 0; 0 when none penetrates).
    pub fn max_penetration(&self) -> f64 {
        self.points.iter().map(|p| -p.overlap).fold(0.0, f64::max)
    }
}

/// A master block: a rigid body made of convex pieces (slave blocks).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MasterView {
    /// Master index.
    pub id: usize,
    /// Material index.
    pub material: usize,
    /// Centroid (global).
    pub centroid: Vec3,
    /// Velocity.
    pub velocity: Vec3,
    /// Angular velocity.
    pub angular_velocity: Vec3,
    /// Centroid displacement since the run started.
    pub displacement: Vec3,
    /// Block indices of its pieces (slaves), which also appear in `Snapshot::blocks`.
    pub pieces: Vec<usize>,
    /// Mean contact force on the pieces over the cycles since the last print row (or RUNN
    /// start, or restart written); `None` outside a print event.
    #[serde(default)]
    pub mean_force: Option<Vec3>,
}

/// A boundary plane (ABND).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlaneView {
    /// Boundary index.
    pub id: usize,
    /// Material index.
    pub material: usize,
    /// A point on the plane.
    pub point: Vec3,
    /// The plane normal as given (the original does not normalise it, deck-format.md ABND).
    pub normal: Vec3,
    /// Velocity of the plane (from its boundary conditions; zero when fixed).
    pub velocity: Vec3,
}

/// The model at one moment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    /// Cycles completed since the deck started (cumulative over RUNNs).
    pub cycle: u64,
    /// Simulated time (s).
    pub time: f64,
    /// Time step DT (s).
    pub dt: f64,
    /// 2-D mode (CNFG PROBLEMDIMENSION 2D; engine.md §4.8).
    pub two_d: bool,
    /// Lower corner of the domain box (the cell grid: 0,0,0).
    pub domain_min: Vec3,
    /// Upper corner of the domain box (IX·BSIZE, IY·BSIZE, IZ·BSIZE).
    pub domain_max: Vec3,
    /// Live blocks, individual and slave, in slot order.
    pub blocks: Vec<BlockView>,
    /// Contacts in directory order (potential ones included, flagged `real == false`).
    pub contacts: Vec<ContactView>,
    /// Masters.
    pub masters: Vec<MasterView>,
    /// Live boundary planes.
    pub planes: Vec<PlaneView>,
    /// State of the model extensions (HRTZ, WEAR, PLST), where the deck switched any on.
    #[serde(default)]
    pub mech: Option<MechMeasures>,
    /// State of breakage (BRKG), where the deck made any material breakable.
    #[serde(default)]
    pub breakage: Option<BreakMeasures>,
    /// What crosses the periodic boundaries (PBND), where the deck made an axis periodic.
    #[serde(default)]
    pub periodic: Option<PeriodicMeasures>,
}

/// What the stones carry across the periodic boundaries (PBND, docs/engine.md §4.9), the row of
/// `periodic.csv`: per axis x, y, z the normal force across the boundary (N, compression
/// positive) and the number of contacts across it; zeros on an axis that is not periodic.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PeriodicMeasures {
    /// Normal force across the boundary of each axis (N).
    pub force: [f64; 3],
    /// Contacts across the boundary of each axis.
    pub contacts: [u64; 3],
}

/// Measures of breakage (docs/mechanisms.md, BRKG), the extra columns of `history.csv`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BreakMeasures {
    /// Mass of the deck's stones (not fragments) that have broken (kg).
    pub broken_mass: f64,
    /// Mass of the fragments removed as fines (kg).
    pub fines_mass: f64,
    /// Number of fragments removed as fines.
    pub fines_count: u64,
    /// Number of splits.
    pub breaks: u64,
}

/// Measures of the model extensions (docs/mechanisms.md), the row of `mechanisms.csv`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MechMeasures {
    /// Total frictional work of the WEAR pairs since the start (J).
    pub friction_work: f64,
    /// Total plastic work of the PLST pairs since the start (J).
    pub plastic_work: f64,
    /// Largest plastic overlap δp of a pair slot now (m).
    pub max_plastic_overlap: f64,
    /// Largest wear work booked to one block or plane surface (J).
    pub max_surface_wear: f64,
}

/// Global measures of a snapshot (the thermo row without the wall-clock rate).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Measures {
    /// Total kinetic energy of free blocks (J).
    pub kinetic_energy: f64,
    /// Real contacts.
    pub contacts: usize,
    /// Live blocks.
    pub blocks: usize,
    /// Deepest contact-point penetration (m, ≥ 0).
    pub max_overlap: f64,
    /// Mean unbalanced force over mean contact force (0 without contact forces).
    pub unbalanced_force_ratio: f64,
}

impl Snapshot {
    /// An empty model at cycle 0 in the unit box.
    pub fn empty() -> Self {
        Snapshot {
            cycle: 0,
            time: 0.0,
            dt: 0.0,
            two_d: false,
            domain_min: Vec3::zeros(),
            domain_max: Vec3::new(1.0, 1.0, 1.0),
            blocks: Vec::new(),
            contacts: Vec::new(),
            masters: Vec::new(),
            planes: Vec::new(),
            mech: None,
            breakage: None,
            periodic: None,
        }
    }

    /// Real contacts in directory order.
    pub fn real_contacts(&self) -> impl Iterator<Item = &ContactView> {
        self.contacts.iter().filter(|c| c.real)
    }

    /// Position of block `id` in `blocks`, if it is live.
    pub fn block_index(&self, id: usize) -> Option<usize> {
        self.blocks
            .binary_search_by_key(&id, |b| b.id)
            .ok()
            .or_else(|| self.blocks.iter().position(|b| b.id == id))
    }

    /// Sum of the real contacts' forces on one body, and their moment about `about`.
    /// A body is named as in a contact: index and kind (a slave's force is its own, not its
    /// master's; use [`Snapshot::master_resultant`] for the whole master).
    pub fn contact_resultant(&self, id: usize, kind: BodyKind, about: Vec3) -> (Vec3, Vec3) {
        let mut f = Vec3::zeros();
        let mut m = Vec3::zeros();
        for c in self.real_contacts() {
            for k in 0..c.points.len() {
                let fb = c.force_on_b(k);
                let r = c.points[k].point - about;
                if c.b == id && c.b_kind == kind {
                    f += fb;
                    m += r.cross(&fb);
                }
                if c.a == id && c.a_kind == kind {
                    f -= fb;
                    m -= r.cross(&fb);
                }
            }
        }
        (f, m)
    }

    /// Resultant contact force and moment (about the master centroid) on every piece of a
    /// master; contacts between two pieces of the same master cancel.
    pub fn master_resultant(&self, master: &MasterView) -> (Vec3, Vec3) {
        let is_piece =
            |id: usize, kind: BodyKind| kind != BodyKind::Wall && master.pieces.contains(&id);
        let mut f = Vec3::zeros();
        let mut m = Vec3::zeros();
        for c in self.real_contacts() {
            let (on_a, on_b) = (is_piece(c.a, c.a_kind), is_piece(c.b, c.b_kind));
            if on_a == on_b {
                continue;
            }
            for k in 0..c.points.len() {
                let fb = c.force_on_b(k);
                let r = c.points[k].point - master.centroid;
                let s = if on_b { 1.0 } else { -1.0 };
                f += s * fb;
                m += s * r.cross(&fb);
            }
        }
        (f, m)
    }

    /// The resultant force on the master of each real contact between one of its pieces and
    /// another body, in directory order (summed over the contact's points; contacts between two
    /// pieces of the same master are left out). They sum to [`Snapshot::master_resultant`]'s
    /// force up to rounding.
    pub fn master_contact_forces(&self, master: &MasterView) -> Vec<Vec3> {
        let is_piece =
            |id: usize, kind: BodyKind| kind != BodyKind::Wall && master.pieces.contains(&id);
        self.real_contacts()
            .filter_map(|c| {
                let (on_a, on_b) = (is_piece(c.a, c.a_kind), is_piece(c.b, c.b_kind));
                if on_a == on_b {
                    return None;
                }
                let s = if on_b { 1.0 } else { -1.0 };
                Some((0..c.points.len()).fold(Vec3::zeros(), |f, k| f + s * c.force_on_b(k)))
            })
            .collect()
    }

    /// Global measures: kinetic energy of the non-fixed blocks, real contact count, deepest
    /// penetration, and the unbalanced force ratio: the mean over free individual blocks of
    /// |constant force + contact force| divided by the mean magnitude of the contact-point
    /// forces (a convergence measure; it tends to 0 at static equilibrium).
    pub fn measures(&self) -> Measures {
        let kinetic_energy = self
            .blocks
            .iter()
            .filter(|b| !b.fixed)
            .map(BlockView::kinetic_energy)
            .sum();
        let contacts = self.real_contacts().count();
        let max_overlap = self
            .real_contacts()
            .map(ContactView::max_penetration)
            .fold(0.0, f64::max);
        // Per-block contact resultants in one pass over the contacts.
        let mut net: Vec<Vec3> = self.blocks.iter().map(|b| b.constant_force).collect();
        let pos = |id: usize| self.block_index(id);
        let (mut fsum, mut fcount) = (0.0, 0usize);
        for c in self.real_contacts() {
            for k in 0..c.points.len() {
                if !c.points[k].penetrates() {
                    continue;
                }
                let fb = c.force_on_b(k);
                fsum += fb.norm();
                fcount += 1;
                if c.b_kind != BodyKind::Wall
                    && let Some(i) = pos(c.b)
                {
                    net[i] += fb;
                }
                if c.a_kind != BodyKind::Wall
                    && let Some(i) = pos(c.a)
                {
                    net[i] -= fb;
                }
            }
        }
        let free: Vec<f64> = self
            .blocks
            .iter()
            .zip(&net)
            .filter(|(b, _)| !b.fixed && b.master.is_none())
            .map(|(_, f)| f.norm())
            .collect();
        let unbalanced_force_ratio = if fcount == 0 || free.is_empty() || fsum == 0.0 {
            0.0
        } else {
            (free.iter().sum::<f64>() / free.len() as f64) / (fsum / fcount as f64)
        };
        Measures {
            kinetic_energy,
            contacts,
            blocks: self.blocks.len(),
            max_overlap,
            unbalanced_force_ratio,
        }
    }
}

#[cfg(test)]
pub(crate) mod fixture {
    //! A small synthetic model shared by the writers' tests: two unit cubes resting one on the
    //! other (0.001 m overlap), one contact with four points, a floor plane, one master.
    use super::*;

    /// Unit-cube corners around `c` with half-size `h`, and faces CCW from outside.
    pub fn cube(c: Vec3, h: f64) -> (Vec<Vec3>, Vec<Vec<usize>>) {
        let mut corners = Vec::new();
        for &z in &[-h, h] {
            for &(x, y) in &[(-h, -h), (h, -h), (h, h), (-h, h)] {
                corners.push(c + Vec3::new(x, y, z));
            }
        }
        let faces = vec![
            vec![0, 3, 2, 1], // bottom, normal −z
            vec![4, 5, 6, 7], // top, +z
            vec![0, 1, 5, 4], // −y
            vec![1, 2, 6, 5], // +x
            vec![2, 3, 7, 6], // +y
            vec![3, 0, 4, 7], // −x
        ];
        (corners, faces)
    }

    pub fn block(id: usize, c: Vec3, v: Vec3) -> BlockView {
        let (corners, faces) = cube(c, 0.05);
        let mass = 2650.0 * 0.001;
        let i = mass * (0.01 + 0.01) / 12.0;
        BlockView {
            id,
            material: 0,
            shape: 0,
            master: None,
            fixed: false,
            corners,
            faces,
            centroid: c,
            velocity: v,
            angular_velocity: Vec3::new(0.0, 0.0, 0.5),
            displacement: Vec3::new(0.0, 0.0, -0.01 * id as f64),
            size: 0.1,
            mass,
            principal_moments: Vec3::new(i, i, i),
            principal_axes: [Vec3::x(), Vec3::y(), Vec3::z()],
            constant_force: Vec3::new(0.0, 0.0, -9.81 * mass),
        }
    }

    /// Two cubes (0 below, 1 on top), one block–block contact with four points (one of them
    /// without penetration), one floor plane, one master owning block 0.
    pub fn two_cubes() -> Snapshot {
        let b0 = block(0, Vec3::new(0.5, 0.5, 0.05), Vec3::zeros());
        let mut b1 = block(1, Vec3::new(0.5, 0.5, 0.149), Vec3::new(0.1, 0.0, -0.2));
        b1.material = 1;
        b1.shape = 2;
        let mut b0 = b0;
        b0.master = Some(0);
        let n = Vec3::new(0.0, 0.0, 1.0);
        let z = 0.0995;
        let pts = [(-0.05, -0.05), (0.05, -0.05), (0.05, 0.05), (-0.05, 0.05)];
        let points = pts
            .iter()
            .enumerate()
            .map(|(k, &(x, y))| ContactPointView {
                point: Vec3::new(0.5 + x, 0.5 + y, z),
                overlap: if k == 3 { 0.0 } else { -0.001 },
                normal_force: if k == 3 { 0.0 } else { 10.0 + k as f64 },
                shear_force: Vec3::new(0.5, -0.25, 0.0) * (k as f64),
            })
            .collect();
        let contact = ContactView {
            a: 1,
            b: 0,
            a_kind: BodyKind::Individual,
            b_kind: BodyKind::Slave,
            real: true,
            gap: -0.001,
            slipped: false,
            normal: -n,
            plane_point: Vec3::new(0.5, 0.5, z),
            normal_force: 33.0,
            shear_force: Vec3::new(1.5, -0.75, 0.0),
            points,
        };
        let potential = ContactView {
            a: 1,
            b: 0,
            a_kind: BodyKind::Individual,
            b_kind: BodyKind::Wall,
            real: false,
            gap: 0.05,
            slipped: false,
            normal: -n,
            plane_point: Vec3::new(0.5, 0.5, 0.0),
            normal_force: 0.0,
            shear_force: Vec3::zeros(),
            points: vec![],
        };
        Snapshot {
            cycle: 100,
            time: 0.01,
            dt: 1e-4,
            two_d: false,
            domain_min: Vec3::zeros(),
            domain_max: Vec3::new(1.0, 1.0, 1.0),
            blocks: vec![b0, b1],
            contacts: vec![contact, potential],
            masters: vec![MasterView {
                id: 0,
                material: 0,
                centroid: Vec3::new(0.5, 0.5, 0.05),
                velocity: Vec3::zeros(),
                angular_velocity: Vec3::zeros(),
                displacement: Vec3::zeros(),
                pieces: vec![0],
                mean_force: None,
            }],
            planes: vec![PlaneView {
                id: 0,
                material: 0,
                point: Vec3::new(0.5, 0.5, 0.0),
                normal: Vec3::new(0.0, 0.0, 2.0),
                velocity: Vec3::zeros(),
            }],
            mech: None,
            breakage: None,
            periodic: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::fixture::*;
    use super::*;

    /// Kinetic energy ½mv² + ½Iω² (thesis Eq. 2.8–2.9) for a cube with v = (0.1, 0, −0.2),
    /// ω = 0.5 about z.
    #[test]
    fn kinetic_energy_is_translational_plus_rotational() {
        let b = block(1, Vec3::zeros(), Vec3::new(0.1, 0.0, -0.2));
        let i = b.principal_moments[2];
        let expect = 0.5 * b.mass * 0.05 + 0.5 * i * 0.25;
        assert!((b.kinetic_energy() - expect).abs() < 1e-15);
    }

    /// Force on B = Fnc·n − Fsc (outputs.md (the original's files)); action and reaction cancel over A and B.
    #[test]
    fn force_on_b_and_resultants_balance() {
        let s = two_cubes();
        let c = &s.contacts[0];
        assert_eq!(c.force_on_b(0), Vec3::new(0.0, 0.0, -10.0));
        assert_eq!(c.force_on_b(1), Vec3::new(-0.5, 0.25, -11.0));
        assert_eq!(c.force_on_b(3), Vec3::zeros());
        let (fa, _) = s.contact_resultant(1, BodyKind::Individual, Vec3::zeros());
        let (fb, _) = s.contact_resultant(0, BodyKind::Slave, Vec3::zeros());
        assert!((fa + fb).norm() < 1e-12);
        assert!((fb - Vec3::new(-1.5, 0.75, -33.0)).norm() < 1e-12);
        let (fm, _) = s.master_resultant(&s.masters[0]);
        assert!((fm - fb).norm() < 1e-12);
    }

    /// Measures: one real contact (the potential one is not counted), deepest penetration
    /// 0.001 m, a ratio computed by hand from the fixture's forces.
    #[test]
    fn measures_of_the_fixture() {
        let s = two_cubes();
        let m = s.measures();
        assert_eq!(m.contacts, 1);
        assert_eq!(m.blocks, 2);
        assert!((m.max_overlap - 0.001).abs() < 1e-15);
        let ke: f64 = s.blocks.iter().map(|b| b.kinetic_energy()).sum();
        assert!((m.kinetic_energy - ke).abs() < 1e-15);
        // Only block 1 is a free individual block: its net force is gravity + force on A.
        let g = s.blocks[1].constant_force;
        let fa = -(s.contacts[0].force_on_b(0)
            + s.contacts[0].force_on_b(1)
            + s.contacts[0].force_on_b(2));
        let mean_contact = (0..3)
            .map(|k| s.contacts[0].force_on_b(k).norm())
            .sum::<f64>()
            / 3.0;
        let expect = (g + fa).norm() / mean_contact;
        assert!((m.unbalanced_force_ratio - expect).abs() < 1e-12);
    }

    /// A block–wall contact: the plane gets the force on B, the block its opposite, and the
    /// moment about the block centroid is r × F (engine.md §4.7 loads).
    #[test]
    fn wall_contact_resultants() {
        let mut s = two_cubes();
        s.contacts = vec![ContactView {
            a: 0,
            b: 0,
            a_kind: BodyKind::Slave,
            b_kind: BodyKind::Wall,
            real: true,
            gap: -0.002,
            slipped: true,
            normal: Vec3::new(0.0, 0.0, -1.0),
            plane_point: Vec3::new(0.5, 0.5, 0.0),
            normal_force: 20.0,
            shear_force: Vec3::new(1.0, 0.0, 0.0),
            points: vec![ContactPointView {
                point: Vec3::new(0.55, 0.5, 0.0),
                overlap: -0.002,
                normal_force: 20.0,
                shear_force: Vec3::new(1.0, 0.0, 0.0),
            }],
        }];
        let (fp, _) = s.contact_resultant(0, BodyKind::Wall, Vec3::zeros());
        assert_eq!(fp, Vec3::new(-1.0, 0.0, -20.0));
        let c = s.blocks[0].centroid;
        let (fb, mb) = s.contact_resultant(0, BodyKind::Slave, c);
        assert_eq!(fb, Vec3::new(1.0, 0.0, 20.0));
        let r = Vec3::new(0.55, 0.5, 0.0) - c;
        assert!((mb - r.cross(&fb)).norm() < 1e-15);
        // The individual block 0 is not the slave block 0: nothing on it.
        assert_eq!(
            s.contact_resultant(0, BodyKind::Individual, c).0,
            Vec3::zeros()
        );
        assert_eq!(s.measures().max_overlap, 0.002);
    }
}

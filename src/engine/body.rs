//! The body model: a rigid body (mass, principal moments, pose, velocities) carrying one convex
//! piece. Individual blocks are bodies of one piece; a master block (engine.md §4.4) is a rigid body
//! whose pieces are its slave blocks, each a `Block` with `master = Some(m)`.

use crate::geom::mass::mass_properties;
use crate::geom::{Polyhedron, Vec3};
use nalgebra::UnitQuaternion;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// A shape ready to be shared by many blocks: centred on its centroid, in its principal frame,
/// with its unit-density mass properties (a library prototype, shapes.md §1).
#[derive(Clone, Debug)]
pub struct Prototype {
    /// Corners about the centroid in the principal frame, with the topology.
    pub shape: Arc<Polyhedron>,
    /// Volume at scale 1.
    pub volume: f64,
    /// Principal moments at unit density and scale 1 (ascending).
    pub moments: Vec3,
    /// Rotation from the principal frame to the frame the corners were given in.
    pub frame: UnitQuaternion<f64>,
}

impl Prototype {
    /// Computes the mass properties (geom::mass) and re-expresses the corners.
    pub fn new(poly: &Polyhedron) -> Self {
        let um = mass_properties(poly);
        let frame = UnitQuaternion::from_rotation_matrix(
            &nalgebra::Rotation3::from_matrix_unchecked(um.principal_axes),
        );
        let corners: Vec<Vec3> = poly
            .corners
            .iter()
            .map(|c| frame.inverse_transform_vector(&(c - um.centroid)))
            .collect();
        Prototype {
            shape: Arc::new(Polyhedron {
                corners,
                faces: poly.faces.clone(),
                edges: poly.edges.clone(),
                edge_faces: poly.edge_faces.clone(),
                neighbours: poly.neighbours.clone(),
                adjacency: Default::default(),
            }),
            volume: um.volume,
            moments: um.principal_moments,
            frame,
        }
    }
}

/// Reference to the other body of a contact.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Other {
    /// Another block (index).
    Block(u32),
    /// A plane (ABND boundary index).
    Plane(u32),
}

/// The effective mass a contact force sees at distance `r` from a block's centroid, pushing
/// across the axis of the smallest principal moment `i_min`: 1/m_e = 1/m + r²/I_min (the
/// translational and rotational responses of the point add; docs/performance.md, the launches
/// of perf-drop1000).
pub fn eccentric_mass(mass: f64, i_min: f64, r: f64) -> f64 {
    1.0 / (1.0 / mass + r * r / i_min)
}

/// One block: a convex piece with its rigid-body state. For a slave of a master the state is
/// the master's motion evaluated at the piece.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Block {
    /// False once the block is deleted or eliminated; slots are never reused.
    pub alive: bool,
    /// jflag 1: fixed blocks never move and ignore loads.
    pub fixed: bool,
    /// Material index.
    pub material: usize,
    /// Master index for a slave; `None` for an individual block.
    pub master: Option<usize>,
    /// Library prototype index (nbtype), when the block came from one.
    pub prototype: Option<usize>,
    /// Shape in the body (principal) frame, centred on the centroid. Shared between copies.
    /// (For a prototype's block, the unscaled prototype.)
    #[serde(with = "arc_shape")]
    pub shape: Arc<Polyhedron>,
    /// Scale of the shape: body-frame corner = scale × shape corner.
    pub scale: f64,
    /// Volume.
    pub volume: f64,
    /// Mass m = ρ·V.
    pub mass: f64,
    /// Principal moments of inertia (ascending), body frame.
    pub moments: Vec3,
    /// Bounding radius: farthest corner + TOLCTC/2 (deck-format.md GENB).
    pub radius: f64,
    /// Centroid (global).
    pub position: Vec3,
    /// Body (principal) frame to global frame.
    pub orientation: UnitQuaternion<f64>,
    /// Translational velocity at the half step (global).
    pub velocity: Vec3,
    /// Angular velocity at the half step (global).
    pub angular_velocity: Vec3,
    /// Constant force: gravity m·g plus AFRC additions (global).
    pub const_force: Vec3,
    /// Constant moment: AFRC additions (global).
    pub const_moment: Vec3,
    /// Contact force accumulated for the next integration (global).
    pub contact_force: Vec3,
    /// Contact moment about the centroid accumulated for the next integration (global).
    pub contact_moment: Vec3,
    /// Largest corner move of the last step.
    pub step_move: f64,
    /// Centroid position when the neighbour lists were last built.
    pub grid_ref: Vec3,
    /// Corners in global coordinates, transformed once per step (derived from the pose).
    #[serde(skip)]
    pub world_corners: Vec<Vec3>,
}

impl Block {
    /// The mass the block responds with at a contact: its eccentric effective mass (a push at
    /// the bounding radius, [`eccentric_mass`]); `None` for a fixed block or a master's piece,
    /// taken as immovable, like a plane (CDMP's pair mass, DTBK's lightest response).
    pub fn response_mass(&self) -> Option<f64> {
        if self.fixed || self.master.is_some() {
            None
        } else {
            Some(eccentric_mass(self.mass, self.moments.min(), self.radius))
        }
    }

    /// Builds a block from corners given relative to (or around) its centroid, placed with its
    /// centroid at `position` and its given corner frame rotated by `rotation`. Mass properties
    /// are computed exactly; the corners are re-expressed in the principal frame.
    pub fn new(
        poly: &Polyhedron,
        position: Vec3,
        rotation: UnitQuaternion<f64>,
        material: usize,
        density: f64,
        tolctc: f64,
    ) -> Self {
        let proto = Prototype::new(poly);
        Self::from_prototype(&proto, 1.0, position, rotation, material, density, tolctc)
    }

    /// A block of a shared prototype scaled by `scale` (GENB LIBRARY: corner = size × rotated
    /// prototype corner): m = ρ·V·s³, I = ρ·I₁·s⁵, radius = s·farthest + TOLCTC/2. The
    /// prototype's shape is shared, not copied.
    pub fn from_prototype(
        proto: &Prototype,
        scale: f64,
        position: Vec3,
        rotation: UnitQuaternion<f64>,
        material: usize,
        density: f64,
        tolctc: f64,
    ) -> Self {
        let radius = scale * proto.shape.farthest_corner() + tolctc / 2.0;
        let mut b = Block {
            alive: true,
            fixed: false,
            material,
            master: None,
            prototype: None,
            shape: proto.shape.clone(),
            scale,
            volume: proto.volume * scale.powi(3),
            mass: density * proto.volume * scale.powi(3),
            moments: proto.moments * (density * scale.powi(5)),
            radius,
            position,
            orientation: rotation * proto.frame,
            velocity: Vec3::zeros(),
            angular_velocity: Vec3::zeros(),
            const_force: Vec3::zeros(),
            const_moment: Vec3::zeros(),
            contact_force: Vec3::zeros(),
            contact_moment: Vec3::zeros(),
            step_move: 0.0,
            grid_ref: position,
            world_corners: Vec::new(),
        };
        b.update_world_corners();
        b
    }

    /// Recomputes the global corners from the pose (once per step).
    pub fn update_world_corners(&mut self) {
        let n = self.shape.corners.len();
        if self.world_corners.len() != n {
            self.world_corners.resize(n, Vec3::zeros());
        }
        // The same arithmetic as `integrate::refresh_corners`, so corners rebuilt after a
        // restart are bit-identical to those of the running world.
        let rs = self.orientation.to_rotation_matrix().matrix() * self.scale;
        for (w, c) in self.world_corners.iter_mut().zip(self.shape.corners.iter()) {
            *w = self.position + rs * c;
        }
    }

    /// Equivalent diameter (6V/π)^(1/3), the block's size for the overlap guard.
    pub fn size(&self) -> f64 {
        equivalent_diameter(self.volume)
    }

    /// Kinetic energy ½mv² + ½ωᵀIω.
    pub fn kinetic_energy(&self) -> f64 {
        let wb = self
            .orientation
            .inverse_transform_vector(&self.angular_velocity);
        0.5 * self.mass * self.velocity.norm_squared()
            + 0.5
                * (self.moments.x * wb.x * wb.x
                    + self.moments.y * wb.y * wb.y
                    + self.moments.z * wb.z * wb.z)
    }

    /// Angular momentum about the centroid (global; test support).
    #[cfg(any(test, feature = "testkit"))]
    pub fn angular_momentum(&self) -> Vec3 {
        let wb = self
            .orientation
            .inverse_transform_vector(&self.angular_velocity);
        self.orientation
            .transform_vector(&self.moments.component_mul(&wb))
    }
}

/// Serde for a shared shape: written as the polyhedron itself.
mod arc_shape {
    use super::{Arc, Polyhedron};
    use serde::{Deserialize, Deserializer, Serialize, Serializer};
    pub fn serialize<S: Serializer>(p: &Arc<Polyhedron>, s: S) -> Result<S::Ok, S::Error> {
        p.as_ref().serialize(s)
    }
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Arc<Polyhedron>, D::Error> {
        Polyhedron::deserialize(d).map(Arc::new)
    }
}

/// The diameter of the sphere of volume `v`: (6v/π)^(1/3).
pub fn equivalent_diameter(v: f64) -> f64 {
    (6.0 * v / std::f64::consts::PI).cbrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn box_poly(a: f64, b: f64, c: f64) -> Polyhedron {
        let (x, y, z) = (a / 2.0, b / 2.0, c / 2.0);
        let corners = vec![
            Vec3::new(-x, -y, -z),
            Vec3::new(x, -y, -z),
            Vec3::new(x, y, -z),
            Vec3::new(-x, y, -z),
            Vec3::new(-x, -y, z),
            Vec3::new(x, -y, z),
            Vec3::new(x, y, z),
            Vec3::new(-x, y, z),
        ];
        let faces = vec![
            vec![0, 3, 2, 1],
            vec![4, 5, 6, 7],
            vec![0, 1, 5, 4],
            vec![1, 2, 6, 5],
            vec![2, 3, 7, 6],
            vec![3, 0, 4, 7],
        ];
        Polyhedron::from_faces(corners, faces)
    }

    #[test]
    fn block_is_placed_in_its_principal_frame() {
        // m = ρV, principal moments ρV(b² + c²)/12 ascending (cuboid closed form).
        let mut p = box_poly(1.0, 2.0, 3.0);
        for c in &mut p.corners {
            *c += Vec3::new(0.3, -0.2, 5.0);
        }
        let b = Block::new(&p, Vec3::zeros(), UnitQuaternion::identity(), 0, 2.0, 0.0);
        assert!((b.mass - 12.0).abs() < 1e-12);
        assert!((b.moments.x - 2.0 * 6.0 * 5.0 / 12.0).abs() < 1e-10);
        assert!((b.moments.z - 2.0 * 6.0 * 13.0 / 12.0).abs() < 1e-10);
        // Global corners reproduce the input shape, centred on the origin, unrotated.
        for c in &b.world_corners {
            assert!((c.x.abs() - 0.5).abs() < 1e-12, "{c:?}");
            assert!((c.y.abs() - 1.0).abs() < 1e-12);
            assert!((c.z.abs() - 1.5).abs() < 1e-12);
        }
        assert!((b.angular_momentum()).norm() == 0.0);
    }
}

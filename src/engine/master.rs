//! Master blocks (engine.md §4.4): rigid bodies made of several convex pieces, the slave blocks. A
//! master has the body model of a block (mass, principal moments, pose, half-step velocities,
//! the same damped update) and carries its slaves rigidly. Which degrees of freedom move under
//! forces and which follow an imposed velocity is the master's [`MasterControl`]; the boundary
//! condition programs of GENM/MBLK (issue 4) set it cycle by cycle.

use super::body::Block;
use super::integrate::{StepConstants, advance, refresh_corners};
use crate::geom::mass::principal_frame;
use crate::geom::{Mat3, Vec3};
use nalgebra::UnitQuaternion;
use serde::{Deserialize, Serialize};

/// How a master moves this cycle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MasterControl {
    /// Per global translational DOF: `None` moves under the forces, `Some(v)` imposes the
    /// velocity v (0 locks the DOF).
    pub translation: [Option<f64>; 3],
    /// `None` rotates under the moments (with the gyroscopic terms); `Some(ω)` imposes the
    /// angular velocity (zero: no rotation, the original's rigid master without a whole-body BC).
    pub rotation: Option<Vec3>,
    /// With `rotation` free: a unit axis the master may not spin about (the tilt BC, bctype
    /// 14). Set every cycle from the BCs, so it is not part of a restart.
    #[serde(skip)]
    pub no_spin: Option<Vec3>,
}

impl Default for MasterControl {
    /// The original's rigid master without a whole-body BC: free translation, no rotation.
    fn default() -> Self {
        MasterControl {
            translation: [None; 3],
            rotation: Some(Vec3::zeros()),
            no_spin: None,
        }
    }
}

/// A master block.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Master {
    /// False once deleted.
    pub alive: bool,
    /// Material index.
    pub material: usize,
    /// Slave block indices.
    pub slaves: Vec<usize>,
    /// Each slave's centroid offset and orientation in the master's body frame.
    pub offsets: Vec<(Vec3, UnitQuaternion<f64>)>,
    /// Total mass.
    pub mass: f64,
    /// Principal moments (ascending).
    pub moments: Vec3,
    /// Centroid (mass-weighted mean of the slave centroids).
    pub position: Vec3,
    /// Body (principal) frame to global.
    pub orientation: UnitQuaternion<f64>,
    /// Velocity (half step).
    pub velocity: Vec3,
    /// Angular velocity (half step, global).
    pub angular_velocity: Vec3,
    /// How it moves.
    pub control: MasterControl,
    /// Resultant contact force on the slaves over the last cycle (global).
    pub contact_force: Vec3,
    /// Resultant contact moment about the master centroid over the last cycle (global).
    pub contact_moment: Vec3,
    /// Force of the master's force BCs this cycle (bctype 2 and extensions; master_bc.rs).
    #[serde(default)]
    pub bc_force: Vec3,
}

impl Master {
    /// Assembles a master from its slave blocks (parallel-axis theorem over the pieces).
    pub fn from_slaves(blocks: &[Block], slaves: Vec<usize>, material: usize) -> Master {
        let mass: f64 = slaves.iter().map(|&i| blocks[i].mass).sum();
        let centre = slaves.iter().fold(Vec3::zeros(), |s, &i| {
            s + blocks[i].position * blocks[i].mass
        }) / mass;
        let mut inertia = Mat3::zeros();
        for &i in &slaves {
            let b = &blocks[i];
            let r = b.orientation.to_rotation_matrix();
            let local = Mat3::from_diagonal(&b.moments);
            let d = b.position - centre;
            inertia += r.matrix() * local * r.matrix().transpose()
                + b.mass * (Mat3::identity() * d.norm_squared() - d * d.transpose());
        }
        let (moments, axes) = principal_frame(&inertia);
        let orientation =
            UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(axes));
        let offsets = slaves
            .iter()
            .map(|&i| {
                let b = &blocks[i];
                (
                    orientation.inverse_transform_vector(&(b.position - centre)),
                    orientation.inverse() * b.orientation,
                )
            })
            .collect();
        Master {
            alive: true,
            material,
            slaves,
            offsets,
            mass,
            moments,
            position: centre,
            orientation,
            velocity: Vec3::zeros(),
            angular_velocity: Vec3::zeros(),
            control: MasterControl::default(),
            contact_force: Vec3::zeros(),
            contact_moment: Vec3::zeros(),
            bc_force: Vec3::zeros(),
        }
    }

    /// Advances the master one step from its slaves' loads, then carries the slaves.
    pub fn step(&mut self, blocks: &mut [Block], k: &StepConstants) {
        let mut f = Vec3::zeros();
        let mut t = Vec3::zeros();
        let mut fc = Vec3::zeros();
        let mut tc = Vec3::zeros();
        for &i in &self.slaves {
            let b = &blocks[i];
            let r = b.position - self.position;
            f += b.const_force + b.contact_force;
            t += b.const_moment + b.contact_moment + r.cross(&(b.const_force + b.contact_force));
            fc += b.contact_force;
            tc += b.contact_moment + r.cross(&b.contact_force);
        }
        f += self.bc_force;
        self.contact_force = fc;
        self.contact_moment = tc;
        let free_rot = self.control.rotation.is_none();
        // The tilt BC: no spin about its axis a (torque and ω lose their a components).
        let off_axis = |x: Vec3| match self.control.no_spin {
            Some(a) => x - a * a.dot(&x),
            None => x,
        };
        let (mut v, mut w, mut dq) = advance(
            self.velocity,
            if free_rot {
                off_axis(self.angular_velocity)
            } else {
                Vec3::zeros()
            },
            &self.orientation,
            self.mass,
            &self.moments,
            &f,
            &if free_rot { off_axis(t) } else { Vec3::zeros() },
            k,
        );
        if free_rot && self.control.no_spin.is_some() {
            // The gyroscopic terms may bring back a component along a: drop it, and turn by
            // what is left (the increment is in the body frame, as `advance` gives it).
            w = off_axis(w);
            let body = self.orientation.inverse_transform_vector(&w) * k.dt;
            dq = (body.norm() >= k.zero).then(|| UnitQuaternion::from_scaled_axis(body));
            if dq.is_none() {
                w = Vec3::zeros();
            }
        }
        for d in 0..3 {
            if let Some(vd) = self.control.translation[d] {
                v[d] = vd;
            }
        }
        self.velocity = v;
        self.position += v * k.dt;
        match self.control.rotation {
            None => {
                self.angular_velocity = w;
                if let Some(dq) = dq {
                    self.orientation *= dq;
                    self.orientation.renormalize();
                }
            }
            Some(wi) => {
                self.angular_velocity = wi;
                let dtheta = wi * k.dt;
                if dtheta.norm() >= k.zero {
                    self.orientation = UnitQuaternion::from_scaled_axis(dtheta) * self.orientation;
                    self.orientation.renormalize();
                }
            }
        }
        self.place_slaves(blocks);
    }

    /// Puts every slave where the master's pose says, with the master's velocities.
    pub fn place_slaves(&self, blocks: &mut [Block]) {
        for (&i, (off, rel)) in self.slaves.iter().zip(self.offsets.iter()) {
            let b = &mut blocks[i];
            let r = self.orientation * off;
            b.position = self.position + r;
            b.orientation = self.orientation * rel;
            b.velocity = self.velocity + self.angular_velocity.cross(&r);
            b.angular_velocity = self.angular_velocity;
            b.contact_force = Vec3::zeros();
            b.contact_moment = Vec3::zeros();
            refresh_corners(b);
        }
    }
}

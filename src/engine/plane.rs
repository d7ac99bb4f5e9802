//! Planes (ABND boundaries): infinite half-spaces in the contact pipeline, moved by their
//! boundary conditions (deck-format.md ABND, §4.2 step 5).

use crate::geom::Vec3;
use serde::{Deserialize, Serialize};

/// How a plane boundary condition moves it (deck-format.md ABND: ftype).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum PlaneMotionKind {
    /// ftype 0: speed·DT·d per step.
    Constant {
        /// Speed (m/s).
        speed: f64,
    },
    /// ftype 1: value·(sin 2πf(c+1)DT − sin 2πf·c·DT)·d per step.
    Sine {
        /// Amplitude (m).
        amplitude: f64,
        /// Frequency (Hz).
        frequency: f64,
    },
}

/// One whole-plane translation BC. It runs while `nsteps ≥ 0`, decrementing each step, so it
/// runs nsteps+1 steps (engine.md §4.2 step 5).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlaneBc {
    /// Direction (not normalised, as in the original).
    pub direction: Vec3,
    /// The motion.
    pub kind: PlaneMotionKind,
    /// Remaining steps (the BC stops once negative).
    pub nsteps: i64,
}

/// A plane boundary.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plane {
    /// False once removed (EBND); indices are never reused.
    pub alive: bool,
    /// Material index.
    pub material: usize,
    /// A point on the plane.
    pub point: Vec3,
    /// Unit normal (the deck's normal, normalised; either side makes contact).
    pub normal: Vec3,
    /// Boundary conditions, applied in order each step.
    pub bcs: Vec<PlaneBc>,
    /// Velocity over the last step (displacement / DT), seen by contacts.
    pub velocity: Vec3,
    /// Displacement since the neighbour lists were built.
    pub moved_since_build: f64,
}

impl Plane {
    /// Moves the plane by its BCs for cycle `c` (0-based within the RUNN); returns the step
    /// displacement.
    pub fn advance(&mut self, c: u64, dt: f64) -> Vec3 {
        let mut dx = Vec3::zeros();
        for bc in &mut self.bcs {
            if bc.nsteps < 0 {
                continue;
            }
            let s = match bc.kind {
                PlaneMotionKind::Constant { speed } => speed * dt,
                PlaneMotionKind::Sine {
                    amplitude,
                    frequency,
                } => {
                    let w = 2.0 * std::f64::consts::PI * frequency;
                    amplitude * ((w * (c + 1) as f64 * dt).sin() - (w * c as f64 * dt).sin())
                }
            };
            dx += bc.direction * s;
            bc.nsteps -= 1;
        }
        self.point += dx;
        self.velocity = dx / dt;
        self.moved_since_build += dx.norm();
        dx
    }
}

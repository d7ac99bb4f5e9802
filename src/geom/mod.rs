//! Convex polyhedra, their mass properties, and the one module that converts to and from
//! parry3d's types (`parry_conv`). Pure functions of their inputs.

pub mod clip;
pub mod hull;
pub mod mass;
pub mod parry_conv;
pub mod polyhedron;
pub mod validity;

pub use polyhedron::Polyhedron;

/// The engine's vector type.
pub type Vec3 = nalgebra::Vector3<f64>;
/// The engine's 3×3 matrix type.
pub type Mat3 = nalgebra::Matrix3<f64>;

//! Particle shapes from imaging indices (thesis §2.7, §3.1) and library files.
//!
//! - [`library`]: the original's library file format (shapes.md §1), read and write.
//! - [`indices`]: Angularity Index (Eq. 2.33–2.34) and flat & elongated ratio (Eq. 2.32) of 2-D
//!   outlines, silhouettes and polyhedra.
//! - [`silhouette`]: binary silhouette PNGs → outlines, and polyhedra → silhouettes.
//! - [`generate`]: three orthogonal outlines → extruded, intersected → convex polyhedron
//!   (§3.1 steps 1–5), and outlines that hit a target AI and F&E.
//! - [`render`]: PNG pictures of shapes (three views and an oblique view).

pub mod generate;
pub mod indices;
pub mod library;
pub mod render;
pub mod representative;
pub mod silhouette;

pub use library::{Library, LibraryError, MasterPrototype, MasterSlave, ParticlePrototype};

//! bloks3d: a Rust re-implementation of BLOKS3D, the polyhedral Discrete Element Method program
//! of the University of Illinois (Huang 2010).
//!
//! Data flow, top to bottom (nothing reaches back up):
//! `cli` → `interp` → `commands` → (`io`, `engine`) → (`contact`, `shape`, `gradation`) →
//! (`geom`, `deck`). The science tools (`shape`, `gradation`, `track`, `stats`) take plain data
//! and return plain data.

pub mod campaign;
pub mod cli;
pub mod commands;
pub mod contact;
pub mod deck;
pub mod discrepancy;
pub mod engine;
pub mod geom;
pub mod gradation;
pub mod interp;
pub mod io;
pub mod plotstyle;
pub mod shape;
pub mod stats;
pub mod track;

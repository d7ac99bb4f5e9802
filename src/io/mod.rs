//! Restarts (bincode, one module), outputs (CSV, VTK, the original's files), golden comparison.

pub mod budget;
pub mod csv_out;
pub mod golden;
pub mod interrupt;
pub mod legacy;
pub mod outputs;
pub mod restart;
pub mod runlock;
pub mod runlog;
pub mod shear;
pub mod snapshot;
pub mod vtk;
pub mod vtk_read;

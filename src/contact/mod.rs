//! Contact detection by the common plane (thesis §2.5.2; engine.md §4.5–4.6): Shortest Link Method
//! and Fast Common Plane, contact points, and the cell-grid neighbour search.
//!
//! The types below are the interface between detection and the engine's force law. The entry
//! points are [`pair::detect_pair`] (full check) and [`pair::rough_update`] (cheap per-cycle
//! update from the stored nearest features); see `docs/contact-detection.md`.

pub mod fcp;
mod gjk;
pub mod overlap;
pub mod pair;
pub mod points;
pub mod slm;
pub mod support;
pub mod types;

pub use pair::{PlaneOutcome, detect_pair, detect_pair_into, rough_update, rough_update_into};
pub use support::PosedBlock;
pub use types::{ContactState, DetectParams, FeatureKind, PairHistory, PairOutcome};

pub mod grid;
pub mod wall;

use crate::geom::Vec3;
use serde::{Deserialize, Serialize};

/// The common plane of a pair: a unit normal pointing from body A towards body B, and a point on
/// the plane.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CommonPlane {
    /// Unit normal from A towards B.
    pub normal: Vec3,
    /// A point on the plane.
    pub point: Vec3,
}

/// One contact point placed on the common plane.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactPoint {
    /// Position on the common plane (global frame).
    pub position: Vec3,
    /// Signed overlap: negative means penetration (engine.md §4.6).
    pub overlap: f64,
}

impl ContactPoint {
    const ZERO: ContactPoint = ContactPoint {
        position: Vec3::new(0.0, 0.0, 0.0),
        overlap: 0.0,
    };
}

/// Room for contact points per pair: the original keeps 20 (engine.md §4.6).
pub const MAX_CONTACT_POINTS: usize = 20;

/// A fixed-capacity list of at most [`MAX_CONTACT_POINTS`] contact points, stored inline so that
/// detection never allocates. Dereferences to a slice; serialises as a sequence.
#[derive(Clone, Copy)]
pub struct ContactPoints {
    len: u8,
    buf: [ContactPoint; MAX_CONTACT_POINTS],
}

impl ContactPoints {
    /// An empty list.
    pub const fn new() -> Self {
        ContactPoints {
            len: 0,
            buf: [ContactPoint::ZERO; MAX_CONTACT_POINTS],
        }
    }
    /// Appends a point; returns `false` (and drops it) when the list is full.
    pub fn push(&mut self, p: ContactPoint) -> bool {
        if (self.len as usize) < MAX_CONTACT_POINTS {
            self.buf[self.len as usize] = p;
            self.len += 1;
            true
        } else {
            false
        }
    }
    /// Makes this list equal to `other`, copying only its points (not the whole room).
    pub fn copy_from(&mut self, other: &ContactPoints) {
        let n = other.len as usize;
        self.buf[..n].copy_from_slice(&other.buf[..n]);
        self.len = other.len;
    }
    /// Removes every point.
    pub fn clear(&mut self) {
        self.len = 0;
    }
    /// The points as a mutable slice.
    pub fn as_mut_slice(&mut self) -> &mut [ContactPoint] {
        &mut self.buf[..self.len as usize]
    }
}

impl Default for ContactPoints {
    fn default() -> Self {
        Self::new()
    }
}

impl std::ops::Deref for ContactPoints {
    type Target = [ContactPoint];
    fn deref(&self) -> &[ContactPoint] {
        &self.buf[..self.len as usize]
    }
}

impl PartialEq for ContactPoints {
    fn eq(&self, other: &Self) -> bool {
        **self == **other
    }
}

impl std::fmt::Debug for ContactPoints {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

impl<'a> IntoIterator for &'a ContactPoints {
    type Item = &'a ContactPoint;
    type IntoIter = std::slice::Iter<'a, ContactPoint>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

impl Serialize for ContactPoints {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.iter())
    }
}

impl<'de> Deserialize<'de> for ContactPoints {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v: Vec<ContactPoint> = Vec::deserialize(d)?;
        if v.len() > MAX_CONTACT_POINTS {
            return Err(serde::de::Error::custom(format!(
                "expected at most {MAX_CONTACT_POINTS} contact points, found {}",
                v.len()
            )));
        }
        let mut out = ContactPoints::new();
        for p in v {
            out.push(p);
        }
        Ok(out)
    }
}

/// What detection reports for one pair.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactGeometry {
    /// The common plane.
    pub plane: CommonPlane,
    /// Gap between the bodies across the plane; negative for overlap (engine.md §4.5).
    pub gap: f64,
    /// Contact points (one for corner contacts, several for edge–face and face–face); filled for
    /// real contacts (gap < 0) only.
    pub points: ContactPoints,
}

/// Which common-plane search to use (CNFG CP_METHOD).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum CpMethod {
    /// Shortest Link Method (the default).
    #[default]
    Slm,
    /// Fast Common Plane.
    Fcp,
}

#[cfg(test)]
mod tests;

//! Breakable stones (BRKG, issue 16 point 1; docs/mechanisms.md "BRKG"): the criterion, the
//! strength draw and the split. Runs once per cycle after the contact forces are applied to the
//! blocks (step.rs), serially in block index order, only when some material breaks.
//!
//! **Criterion** (Jaeger 1967; McDowell & Bolton 1998, Eq. 1): a stone's characteristic tensile
//! stress is σ = F/d², with F the largest pair normal force Fns (the sum of the pair's normal
//! spring forces, law.rs) among its contacts this cycle and d its equivalent-sphere diameter
//! (6V/π)^(1/3) (`Block::size`). It splits when σ exceeds its strength σ_s, drawn once per
//! stone from the Weibull survival P(σ) = exp(−(σ/σ₀(d))^m), σ₀(d) = σ₀(d/d₀)^(−3/m)
//! (mech.rs [`Breakage`]).
//!
//! **Split**: an exact convex clip of the stone by the plane that contains the loading force's
//! line of action (the normal n of the contact through its loading point p, the depth-weighted
//! mean of the penetrating points) and the stone's centroid c. Each fragment is the convex hull
//! of the corners on its side and the crossings of the edges with the plane, so the two tile the
//! parent exactly. Each gets the parent's velocity field at its centroid, v + ω × (c_i − c), and
//! ω: then Σm_i = m, Σm_i v_i = m v, and Σ(I_i ω + m_i (c_i − c) × v_i) = I ω by the
//! parallel-axis theorem (all to round-off), and the kinetic energy is unchanged. Fragments
//! smaller than dmin leave the mechanics as fines (their mass, momentum and energy leave with
//! them). The parent's slot is marked deleted (as EBKR/MBLK −1 delete) and the fragments are
//! appended (as CBLK appends); their contacts are detected afresh at the next cycle (the
//! parent's pair slots, with their shear history, are dropped).
//!
//! **Fragments** arm before they can break: the common-plane law puts a spring on every contact
//! point, and a cut through a loaded contact face adds the cut's crossing points to it, so
//! right after a split each fragment carries about the whole parent's contact force on a
//! smaller d (σ up by up to 2^(2/3)) — an artefact of the per-point law, not a load. A fragment
//! may therefore break only after a cycle in which its σ was at most its own strength (the
//! contacts re-formed and the load redistributed); until then it is "fresh".

use super::body::{Block, Prototype};
use super::contacts::Contacts;
use super::error::EngineError;
use super::mech::{Breakage, strength_variate};
use super::world::World;
use crate::contact::CommonPlane;
use crate::geom::hull::convex_hull;
use crate::geom::mass::mass_properties;
use crate::geom::validity::shape_defect;
use crate::geom::{Polyhedron, Vec3};
use nalgebra::UnitQuaternion;

/// The load that may break a stone: the pair normal force F (N) of its most loaded contact, that
/// force's line of action (through `point`, along `normal`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StoneLoad {
    /// F: the pair's normal force Fns (N, ≥ 0).
    pub force: f64,
    /// The loading point: the depth-weighted mean of the pair's penetrating points.
    pub point: Vec3,
    /// The common plane's unit normal (the force's direction, up to sign).
    pub normal: Vec3,
}

/// The depth-weighted mean of the penetrating points of a contact (the line of action of the
/// springs' resultant for equal stiffness per point), or the plane's point if none penetrates.
fn loading_point(plane: &CommonPlane, points: &[crate::contact::ContactPoint]) -> Vec3 {
    let mut sum = Vec3::zeros();
    let mut wsum = 0.0;
    for p in points {
        if p.overlap < 0.0 {
            sum += p.position * (-p.overlap);
            wsum += -p.overlap;
        }
    }
    if wsum > 0.0 { sum / wsum } else { plane.point }
}

/// Why a split was not made.
#[derive(Clone, Debug, PartialEq)]
pub enum SplitError {
    /// The cut plane leaves (almost) nothing on one side.
    Degenerate(String),
}

/// Clips the convex polyhedron with global corners `corners` (topology of `shape`) by the plane
/// through `c` with unit normal `k`: the two convex pieces (global frame), positive side first.
/// Corners within `tol` of the plane belong to both pieces; every edge that crosses contributes
/// its crossing point to both.
pub fn clip_convex(
    corners: &[Vec3],
    shape: &Polyhedron,
    c: Vec3,
    k: Vec3,
    tol: f64,
) -> Result<[Polyhedron; 2], SplitError> {
    let s: Vec<f64> = corners.iter().map(|w| (w - c).dot(&k)).collect();
    let mut pos = Vec::new();
    let mut neg = Vec::new();
    for (w, &si) in corners.iter().zip(&s) {
        if si >= -tol {
            pos.push(*w);
        }
        if si <= tol {
            neg.push(*w);
        }
    }
    for &[a, b] in &shape.edges {
        let (sa, sb) = (s[a], s[b]);
        if (sa > tol && sb < -tol) || (sa < -tol && sb > tol) {
            let t = sa / (sa - sb);
            let x = corners[a] + (corners[b] - corners[a]) * t;
            pos.push(x);
            neg.push(x);
        }
    }
    let build = |pts: &[Vec3], side: &str| -> Result<Polyhedron, SplitError> {
        let p = convex_hull(pts).map_err(|e| SplitError::Degenerate(format!("{side}: {e}")))?;
        if let Some(d) = shape_defect(&p.corners, &p.faces) {
            return Err(SplitError::Degenerate(format!("{side}: {d}")));
        }
        Ok(p)
    };
    Ok([build(&pos, "positive side")?, build(&neg, "negative side")?])
}

/// The cut plane's unit normal for a stone with centroid `c`, principal frame `orientation` and
/// size `d` under `load`: the plane contains the force line (p + t·n) and c. Its normal is
/// n × u with u the part of p − c across n; when the force line passes through the centroid
/// (|u| < 10⁻⁶·d) u is the stone's longest principal axis (smallest moment) across n, else the
/// next one.
pub fn cut_normal(c: Vec3, orientation: &UnitQuaternion<f64>, d: f64, load: &StoneLoad) -> Vec3 {
    let n = load.normal;
    let across = |v: Vec3| v - n * v.dot(&n);
    let mut u = across(load.point - c);
    if u.norm() < 1e-6 * d {
        u = across(orientation.transform_vector(&Vec3::x()));
        if u.norm() < 1e-6 {
            u = across(orientation.transform_vector(&Vec3::y()));
        }
    }
    n.cross(&u).normalize()
}

/// The two fragments of block `b` cut by the plane through its centroid with unit normal `k`,
/// as blocks of material density `density` with the parent's velocity field v + ω × (c_i − c)
/// and ω, its gravity m_i·g and its other constant loads shared in proportion to mass.
pub fn split_block(
    b: &Block,
    k: Vec3,
    density: f64,
    tolctc: f64,
    gravity: Vec3,
) -> Result<[Block; 2], SplitError> {
    let tol = 1e-12 * b.size();
    let pieces = clip_convex(&b.world_corners, &b.shape, b.position, k, tol)?;
    let extra_f = b.const_force - gravity * b.mass;
    let mut out = Vec::with_capacity(2);
    for (poly, side) in pieces.iter().zip(["positive", "negative"]) {
        let mp = mass_properties(poly);
        if mp.volume.is_nan() || mp.volume <= 1e-9 * b.volume {
            return Err(SplitError::Degenerate(format!(
                "the {side} piece has volume {} of the stone's {}",
                mp.volume, b.volume
            )));
        }
        let proto = Prototype::new(poly);
        let mut f = Block::from_prototype(
            &proto,
            1.0,
            mp.centroid,
            UnitQuaternion::identity(),
            b.material,
            density,
            tolctc,
        );
        let share = f.mass / b.mass;
        f.velocity = b.velocity + b.angular_velocity.cross(&(f.position - b.position));
        f.angular_velocity = b.angular_velocity;
        f.const_force = gravity * f.mass + extra_f * share;
        f.const_moment = b.const_moment * share;
        out.push(f);
    }
    let second = out
        .pop()
        .ok_or_else(|| SplitError::Degenerate("no piece".into()))?;
    let first = out
        .pop()
        .ok_or_else(|| SplitError::Degenerate("no piece".into()))?;
    Ok([first, second])
}

/// What one split did: the parent, the fragments kept as blocks (new indices) and those
/// removed as fines (their masses).
#[derive(Clone, Debug, PartialEq)]
pub struct SplitReport {
    /// The broken stone's index (now deleted).
    pub parent: usize,
    /// Indices of the fragments kept.
    pub fragments: Vec<usize>,
    /// Masses of the fragments removed as fines.
    pub fines: Vec<f64>,
}

impl World {
    /// For each block, the load of its most loaded contact this cycle (largest Fns; the first
    /// slot in (A, B) order on ties).
    fn stone_loads(&self) -> Vec<Option<StoneLoad>> {
        let mut loads: Vec<Option<StoneLoad>> = vec![None; self.bodies.blocks.len()];
        for s in self.contacts.slots() {
            if s.force.active_points == 0 {
                continue;
            }
            let f = s.force.normal_sum;
            if f.is_nan() || f <= 0.0 {
                continue;
            }
            let mut ends = [Some(s.a as usize), None];
            if let super::body::Other::Block(j) = s.b {
                ends[1] = Some(j as usize);
            }
            let point = loading_point(&s.geom.plane, &s.geom.points);
            // Across a periodic boundary the points lie at B's image: B's load acts at the
            // point moved back by the image's shift.
            let b_shift = Contacts::image_of_b(&self.model, &self.bodies, s).unwrap_or_default();
            for (end, i) in ends.into_iter().enumerate() {
                let Some(i) = i else { continue };
                if loads[i].is_none_or(|l| f > l.force) {
                    loads[i] = Some(StoneLoad {
                        force: f,
                        point: if end == 1 { point - b_shift } else { point },
                        normal: s.geom.plane.normal,
                    });
                }
            }
        }
        loads
    }

    /// Whether block `i` can break: live, free, individual (master slaves and fixed blocks never
    /// break), of a BRKG material.
    fn breakable(&self, i: usize) -> Option<Breakage> {
        let b = self.bodies.blocks.get(i)?;
        if !b.alive || b.fixed || b.master.is_some() {
            return None;
        }
        self.model.brk.get(b.material).copied()
    }

    /// Stone `i`'s strength σ_s (Pa): drawn at the first call from its own stream
    /// (`mech::strength_variate`) with the size effect, then kept. `None` if it cannot break.
    pub fn stone_strength(&mut self, i: usize) -> Option<f64> {
        let br = self.breakable(i)?;
        if let Some(Some(s)) = self.brk.strength.get(i) {
            return Some(*s);
        }
        let d = self.bodies.blocks[i].size();
        let s = br.strength(d, strength_variate(self.model.brk.seed, i));
        if self.brk.strength.len() <= i {
            self.brk.strength.resize(i + 1, None);
        }
        self.brk.strength[i] = Some(s);
        Some(s)
    }

    /// The breakage phase of a cycle (step.rs, after the forces are applied): every breakable
    /// stone with σ = F/d² > σ_s splits, in index order. Returns the splits made.
    pub(super) fn break_stones(&mut self) -> Vec<SplitReport> {
        let loads = self.stone_loads();
        let mut done = Vec::new();
        for (i, load) in loads.into_iter().enumerate() {
            let Some(strength) = self.stone_strength(i) else {
                continue;
            };
            let d = self.bodies.blocks[i].size();
            let sigma = load.map_or(0.0, |l| l.force / (d * d));
            if self.brk.is_fresh(i) {
                // A fragment arms at its first cycle with σ ≤ σ_s (module docs, "Fragments").
                if sigma <= strength {
                    self.brk.fresh[i] = false;
                }
                continue;
            }
            if sigma > strength
                && let Some(load) = load
                && let Ok(r) = self.split_stone(i, &load)
            {
                done.push(r);
            }
        }
        done
    }

    /// Splits stone `i` under `load` (the clip of [`cut_normal`], [`split_block`]): the parent
    /// is deleted, fragments of size ≥ dmin are appended as new blocks (strengths drawn afresh
    /// at their first check, with the size effect), smaller ones are booked as fines. The
    /// breakage phase calls it; it is public so that tests and tools split through the same
    /// code. Errors if the block cannot break (not of a BRKG material, fixed, a slave, deleted)
    /// or the cut is degenerate.
    pub fn split_stone(&mut self, i: usize, load: &StoneLoad) -> Result<SplitReport, EngineError> {
        let br = self.breakable(i).ok_or_else(|| {
            EngineError::Setup(format!(
                "block {i} cannot break (deleted, fixed, a master's slave or not of a BRKG material)"
            ))
        })?;
        let b = &self.bodies.blocks[i];
        let density = self.model.materials[b.material].density;
        let k = cut_normal(b.position, &b.orientation, b.size(), load);
        let pieces = split_block(
            b,
            k,
            density,
            self.model.params.consts.tolctc,
            self.model.params.init.gravity,
        )
        .map_err(|SplitError::Degenerate(m)| {
            EngineError::Setup(format!("block {i} cannot be split: {m}"))
        })?;
        let parent_mass = b.mass;
        if !self.brk.is_fragment(i) {
            self.brk.broken_mass += parent_mass;
        }
        self.brk.breaks += 1;
        self.bodies.blocks[i].alive = false;
        let mut rep = SplitReport {
            parent: i,
            fragments: Vec::new(),
            fines: Vec::new(),
        };
        for f in pieces {
            if f.size() < br.dmin {
                self.brk.fines_count += 1;
                self.brk.fines_mass += f.mass;
                rep.fines.push(f.mass);
            } else {
                let j = self.bodies.blocks.len();
                self.bodies.blocks.push(f);
                if self.brk.fragment.len() <= j {
                    self.brk.fragment.resize(j + 1, false);
                }
                self.brk.fragment[j] = true;
                if self.brk.fresh.len() <= j {
                    self.brk.fresh.resize(j + 1, false);
                }
                self.brk.fresh[j] = true;
                rep.fragments.push(j);
            }
        }
        self.contacts.rebuild = true;
        self.energy.reset();
        self.brk.guard_rebase = 2;
        Ok(rep)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clip_of_a_cube_through_its_centre_halves_it() {
        // Two halves of a unit cube: volumes ½ each (exact tiling of the parent).
        let cube = Polyhedron::cuboid(1.0, 1.0, 1.0).expect("cube");
        let k = Vec3::new(1.0, 0.3, 0.0).normalize();
        let [a, b] = clip_convex(&cube.corners, &cube, Vec3::zeros(), k, 1e-12).expect("clip");
        let (va, vb) = (mass_properties(&a).volume, mass_properties(&b).volume);
        assert!(
            (va - 0.5).abs() < 1e-14 && (vb - 0.5).abs() < 1e-14,
            "{va} {vb}"
        );
        // Off-centre: the volumes still sum to 1.
        let [a, b] =
            clip_convex(&cube.corners, &cube, Vec3::new(0.2, 0.0, 0.1), k, 1e-12).expect("clip");
        let v = mass_properties(&a).volume + mass_properties(&b).volume;
        assert!((v - 1.0).abs() < 1e-14, "{v}");
    }

    #[test]
    fn a_plane_missing_the_stone_is_degenerate() {
        let cube = Polyhedron::cuboid(1.0, 1.0, 1.0).expect("cube");
        let r = clip_convex(
            &cube.corners,
            &cube,
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::x(),
            1e-12,
        );
        assert!(r.is_err());
    }

    #[test]
    fn cut_normal_contains_the_force_line() {
        // The plane through c with normal k contains p and the direction n: k·n = 0, k·(p−c) = 0.
        let load = StoneLoad {
            force: 1.0,
            point: Vec3::new(0.1, 0.2, 0.5),
            normal: Vec3::z(),
        };
        let k = cut_normal(Vec3::zeros(), &UnitQuaternion::identity(), 1.0, &load);
        assert!(k.dot(&load.normal).abs() < 1e-15);
        assert!(k.dot(&load.point).abs() < 1e-15);
        // Through the centroid: the longest principal axis (body x) lies in the plane.
        let load = StoneLoad {
            point: Vec3::new(0.0, 0.0, 0.5),
            ..load
        };
        let k = cut_normal(Vec3::zeros(), &UnitQuaternion::identity(), 1.0, &load);
        assert!(k.dot(&Vec3::x()).abs() < 1e-15 && k.dot(&Vec3::z()).abs() < 1e-15);
    }
}

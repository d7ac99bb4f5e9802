//! The plain-data picture of the model that outputs write (`io::snapshot::Snapshot`), read from
//! the world's accessors.

use crate::engine::World;
use crate::engine::body::Other;
use crate::geom::Vec3;
use crate::io::snapshot::{
    BlockView, BodyKind, BreakMeasures, ContactPointView, ContactView, MasterView, MechMeasures,
    PeriodicMeasures, PlaneView, Snapshot,
};

/// Fills `s` from the world: blocks, contacts, masters, planes.
///
/// Per-point forces are the ones the engine's law applied (`ContactReport::point_forces`):
/// spring and dashpot, the point's share of the shear, zero where the tension cut acted.
pub fn snapshot_of(w: &World, origin: &[Vec3], s: &mut Snapshot) {
    if w.mechanisms().any() {
        let m = w.mech_state();
        s.mech = Some(MechMeasures {
            friction_work: m.friction_work,
            plastic_work: m.plastic_work,
            max_plastic_overlap: w.slots().iter().map(|s| s.mech.plastic).fold(0.0, f64::max),
            max_surface_wear: m
                .block_wear
                .iter()
                .chain(&m.plane_wear)
                .copied()
                .fold(0.0, f64::max),
        });
    }
    if w.breakage().any() {
        let b = w.break_state();
        s.breakage = Some(BreakMeasures {
            broken_mass: b.broken_mass,
            fines_mass: b.fines_mass,
            fines_count: b.fines_count,
            breaks: b.breaks,
        });
    }
    if w.periodic().any() {
        let t = w.periodic_transfer();
        s.periodic = Some(PeriodicMeasures {
            force: [t[0].0, t[1].0, t[2].0],
            contacts: [t[0].1 as u64, t[1].1 as u64, t[2].1 as u64],
        });
    }
    let init = &w.params().init;
    s.dt = w.dt();
    s.two_d = w.params().two_d;
    s.domain_min = Vec3::zeros();
    s.domain_max = Vec3::new(
        init.cells[0] as f64 * init.bsize,
        init.cells[1] as f64 * init.bsize,
        init.cells[2] as f64 * init.bsize,
    );
    s.blocks = w
        .blocks()
        .iter()
        .enumerate()
        .filter(|(_, b)| b.alive)
        .map(|(i, b)| {
            let r = b.orientation.to_rotation_matrix();
            let axes = [r * Vec3::x(), r * Vec3::y(), r * Vec3::z()];
            let corners = if b.world_corners.len() == b.shape.corners.len() {
                b.world_corners.clone()
            } else {
                b.shape.corners.iter().map(|c| b.position + r * c).collect()
            };
            BlockView {
                id: i,
                material: b.material,
                shape: b.prototype.map_or(0, |p| p as i32),
                master: b.master,
                fixed: b.fixed,
                corners,
                faces: b.shape.faces.clone(),
                centroid: b.position,
                velocity: b.velocity,
                angular_velocity: b.angular_velocity,
                displacement: b.position - origin.get(i).copied().unwrap_or(b.position),
                size: b.size(),
                mass: b.mass,
                principal_moments: b.moments,
                principal_axes: axes,
                constant_force: b.const_force,
            }
        })
        .collect();
    let kind = |i: usize| {
        if w.blocks()[i].master.is_some() {
            BodyKind::Slave
        } else {
            BodyKind::Individual
        }
    };
    s.contacts = w
        .contacts()
        .map(|c| {
            let (b, b_kind) = match c.b {
                Other::Block(j) => (j as usize, kind(j as usize)),
                Other::Plane(k) => (k as usize, BodyKind::Wall),
            };
            let points = c
                .points
                .iter()
                .zip(&c.point_forces)
                .map(|(p, f)| ContactPointView {
                    point: p.position,
                    overlap: p.overlap,
                    normal_force: f.normal,
                    shear_force: f.shear,
                })
                .collect();
            ContactView {
                a: c.a,
                b,
                a_kind: kind(c.a),
                b_kind,
                real: true,
                gap: c.gap,
                slipped: c.slipped,
                normal: c.plane.normal,
                plane_point: c.plane.point,
                normal_force: c.normal_sum,
                shear_force: c.shear,
                points,
            }
        })
        .collect();
    s.masters = w
        .masters()
        .iter()
        .enumerate()
        .filter(|(_, m)| m.alive)
        .filter_map(|(i, m)| {
            let r = w.master_report(i)?;
            Some(MasterView {
                id: i,
                material: m.material,
                centroid: r.centroid,
                velocity: r.velocity,
                angular_velocity: r.angular_velocity,
                displacement: r.displacement,
                pieces: m.slaves.clone(),
                mean_force: None,
            })
        })
        .collect();
    s.planes = w
        .planes()
        .iter()
        .enumerate()
        .filter(|(_, p)| p.alive)
        .map(|(i, p)| PlaneView {
            id: i,
            material: p.material,
            point: p.point,
            normal: p.normal,
            velocity: p.velocity,
        })
        .collect();
}

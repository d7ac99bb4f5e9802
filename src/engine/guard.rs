//! Run guards (issue 3 point 7): a non-finite value, an overlap beyond a set fraction of the
//! smaller block, or energy growing with no work put in stops the run with a message naming the
//! cycle, the blocks and the likely cause.

use super::bodies::Bodies;
use super::body::Other;
use super::contacts::{Contacts, law_constants, mech_input};
pub use super::error::EngineError;
use super::law::{mech_stored_energy, volume_energy_factor};
pub use super::params::GuardParams;
use super::params::PointDepth;
use super::params::{LawKind, Model};
use serde::{Deserialize, Serialize};

/// The energy guard compares totals every this many cycles.
pub const ENERGY_CHECK_EVERY: u64 = 16;

/// Energy bookkeeping of the energy guard.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergyLedger {
    /// Reference total energy (kinetic + gravity potential + normal spring energy), if set.
    pub reference: Option<f64>,
    /// Scale of the reference (see `GuardParams::energy_factor`).
    pub scale: f64,
    /// Work put in by non-gravity loads and moving planes since the reference.
    pub work: f64,
}

impl EnergyLedger {
    /// Forgets the reference (the model changed: gravity, stiffness, law).
    pub fn reset(&mut self) {
        self.reference = None;
        self.work = 0.0;
    }
}

/// Likely cause for instabilities: the time step against √(m/Kn) of the lightest block.
fn dt_cause(model: &Model, bodies: &Bodies) -> String {
    let kn = model
        .pairs
        .props
        .iter()
        .map(|p| p.kn + p.k1)
        .fold(0.0, f64::max);
    let free = || bodies.blocks.iter().filter(|b| b.alive && !b.fixed);
    let m = free().map(|b| b.mass).fold(f64::INFINITY, f64::min);
    let m_ecc = free()
        .map(|b| eccentric_mass(b.mass, b.moments.min(), b.radius))
        .fold(f64::INFINITY, f64::min);
    format!(
        "time step DT = {:.3e} s against √(m/Kn) = {:.3e} s (lightest block {:.3e} kg, stiffest pair Kn = {:.3e} N/m) and √(m_e/Kn) = {:.3e} s for a contact at a block's bounding radius (eccentric effective mass m_e = {:.3e} kg, 1/m_e = 1/m + r²/I_min); a stable explicit step needs DT well below 2√(m_e/Kn) divided by √(points in contact); the deck command DTBK sizes DT from the blocks themselves (docs/deck-format.md)",
        model.params.consts.dt,
        (m / kn).sqrt(),
        m,
        kn,
        (m_ecc / kn).sqrt(),
        m_ecc
    )
}

pub use super::body::eccentric_mass;

/// Stops at the first live block with a non-finite position or velocity.
pub(super) fn check_finite(model: &Model, bodies: &Bodies, cycle: u64) -> Result<(), EngineError> {
    for (i, b) in bodies.blocks.iter().enumerate() {
        if !b.alive {
            continue;
        }
        let what = if !b.position.iter().all(|x| x.is_finite()) {
            "position"
        } else if !b.velocity.iter().all(|x| x.is_finite()) {
            "velocity"
        } else if !b.angular_velocity.iter().all(|x| x.is_finite()) {
            "angular velocity"
        } else {
            continue;
        };
        return Err(EngineError::NonFinite {
            cycle,
            block: i,
            what,
            cause: dt_cause(model, bodies),
        });
    }
    Ok(())
}

/// Stops at the first contact deeper than the allowed fraction of the smaller block.
pub(super) fn check_overlap(
    model: &Model,
    bodies: &Bodies,
    contacts: &Contacts,
    cycle: u64,
) -> Result<(), EngineError> {
    let frac = model.params.guard.max_overlap_fraction;
    for s in &contacts.slots {
        if s.force.active_points == 0 {
            continue;
        }
        let a = &bodies.blocks[s.a as usize];
        let vol = match s.b {
            Other::Block(j) => a.volume.min(bodies.blocks[j as usize].volume),
            Other::Plane(_) => a.volume,
        };
        // Clearly within the limit (depth³ well below frac³·6V/π): no cube root needed.
        let d = s.force.max_depth;
        if d.is_finite()
            && d * d * d < 0.999 * frac * frac * frac * 6.0 * vol / std::f64::consts::PI
        {
            continue;
        }
        // The smaller block's size: the cube root is monotone, so it is the smaller volume's.
        let size = super::body::equivalent_diameter(vol);
        let bname = || match s.b {
            Other::Block(j) => j.to_string(),
            Other::Plane(k) => format!("plane {k}"),
        };
        if !s.force.max_depth.is_finite() || s.force.max_depth > frac * size {
            return Err(EngineError::Overlap {
                cycle,
                a: s.a as usize,
                b: bname(),
                depth: s.force.max_depth,
                size,
                fraction: frac,
                cause: format!(
                    "contact stiffness too low for the load, or {}",
                    dt_cause(model, bodies)
                ),
            });
        }
    }
    Ok(())
}

/// Total energy: kinetic + gravity potential + normal spring energy (serial, fixed order).
pub(super) fn total_energy(model: &Model, bodies: &Bodies, contacts: &Contacts) -> f64 {
    let g = model.params.init.gravity;
    let mut e = 0.0;
    for b in &bodies.blocks {
        let driven = b.master.is_some_and(|m| {
            bodies.masters[m]
                .control
                .translation
                .iter()
                .any(|t| t.is_some())
        });
        if b.alive && !b.fixed && !driven {
            e += b.kinetic_energy() - b.mass * g.dot(&b.position);
        }
    }
    e + elastic_energy(model, bodies, contacts)
}

/// Normal spring energy of the contacts: Σ ½kn·d² (+ K1·d^(p+1)/(p+1) for the original law),
/// times [`volume_energy_factor`] under VOLC.
pub(super) fn elastic_energy(model: &Model, bodies: &Bodies, contacts: &Contacts) -> f64 {
    let p = model.params.init.power2;
    let mut e = 0.0;
    for s in &contacts.slots {
        if s.force.active_points == 0 {
            continue;
        }
        let pp = Contacts::props(model, bodies, s);
        let f = if model.point_depth == PointDepth::Volume {
            volume_energy_factor(&s.geom)
        } else {
            1.0
        };
        if let Some(pm) = Contacts::mech_of(model, bodies, s) {
            let mi = mech_input(model, bodies, s, pm, None);
            e += f * mech_stored_energy(
                model.params.law,
                &s.geom,
                pp,
                &mi,
                &law_constants(model),
                &s.mech,
            );
            continue;
        }
        for pt in &s.geom.points {
            let d = -pt.overlap;
            if d > 0.0 {
                e += f * 0.5 * pp.kn * d * d;
                if model.params.law == LawKind::Bloks3d {
                    e += f * pp.k1 * d.powf(p + 1.0) / (p + 1.0);
                }
            }
        }
    }
    e
}

/// The energy guard: every [`ENERGY_CHECK_EVERY`] cycles the total energy is compared with
/// the reference plus the work put in; the first call after a reset sets the reference.
pub(super) fn check_energy(
    ledger: &mut EnergyLedger,
    model: &Model,
    bodies: &Bodies,
    contacts: &Contacts,
    cycle: u64,
) -> Result<(), EngineError> {
    // Every ENERGY_CHECK_EVERY cycles (the sums are serial); work is booked every cycle.
    if !model.params.guard.energy_guard
        || (ledger.reference.is_some() && !cycle.is_multiple_of(ENERGY_CHECK_EVERY))
    {
        return Ok(());
    }
    let e = total_energy(model, bodies, contacts);
    let Some(reference) = ledger.reference else {
        let g = model.params.init.gravity.norm();
        let mut scale = 0.0;
        for b in &bodies.blocks {
            if b.alive && !b.fixed {
                scale += b.mass * g * model.params.init.bsizav + b.kinetic_energy();
            }
        }
        ledger.reference = Some(e);
        ledger.scale = scale + elastic_energy(model, bodies, contacts);
        ledger.work = 0.0;
        return Ok(());
    };
    let excess = e - reference - ledger.work;
    let scale = ledger.scale + ledger.work.abs();
    if excess > model.params.guard.energy_factor * scale {
        let block = bodies
            .blocks
            .iter()
            .enumerate()
            .filter(|(_, b)| b.alive && !b.fixed)
            .max_by(|x, y| x.1.kinetic_energy().total_cmp(&y.1.kinetic_energy()))
            .map(|(i, _)| i)
            .unwrap_or(0);
        return Err(EngineError::EnergyGrowth {
            cycle,
            excess,
            scale,
            block,
            cause: dt_cause(model, bodies),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::eccentric_mass;

    /// A force at the surface of a uniform sphere (I = 2/5·m·R², perpendicular to the radius):
    /// the point responds as a mass m/3.5 (1/m_e = 1/m + R²/I = 3.5/m).
    #[test]
    fn a_sphere_struck_at_its_surface_responds_as_two_sevenths_of_its_mass() {
        let (m, r) = (0.3, 0.02);
        let me = eccentric_mass(m, 0.4 * m * r * r, r);
        assert!((me - m / 3.5).abs() < 1e-15 * m, "{me}");
        // At the centroid the block responds with its whole mass.
        assert_eq!(eccentric_mass(m, 0.4 * m * r * r, 0.0), m);
    }
}

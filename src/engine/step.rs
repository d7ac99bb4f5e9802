//! One cycle (engine.md §4.2), as named phases over the world's parts: loads due, time, masters,
//! integration, planes, elimination, neighbour search, detection and forces, force
//! accumulation, guards.

use super::bodies::Bodies;
use super::error::EngineError;
use super::guard;
use super::integrate::{StepConstants, integrate_block};
use super::par::for_each_mut;
use super::params::Model;
use super::world::{Elimination, World};
use crate::geom::Vec3;

/// Step 1: the loads due at cycle `c` of the RUNN, in this order: AFDM replaces the block's
/// constant force at its cycle; AHFDM sets it to d·(F0 + A(1 − cos 2πf(c − cycle)DT)) from its
/// cycle on; the AFRC request is added permanently to the constant force or moment.
fn apply_scheduled_loads(w: &mut World, c: u64) {
    let dt = w.model.params.consts.dt;
    let bodies = &mut w.bodies;
    for l in &w.force_replacements {
        if l.cycle == c
            && let Some(b) = bodies.blocks.get_mut(l.block)
        {
            b.const_force = l.force;
        }
    }
    for h in &w.harmonic_forces {
        if c >= h.cycle
            && let Some(b) = bodies.blocks.get_mut(h.block)
        {
            let t = (c - h.cycle) as f64 * dt;
            let f = h.f0 + h.amplitude * (1.0 - (2.0 * std::f64::consts::PI * h.freq * t).cos());
            b.const_force = h.dir * f;
        }
    }
    for l in &w.loads {
        if l.cycle == c
            && let Some(b) = bodies.blocks.get_mut(l.block)
        {
            if l.moment {
                b.const_moment += l.vector;
            } else {
                b.const_force += l.vector;
            }
        }
    }
}

/// Step 4: the damped update of every free individual block from the forces of the previous
/// cycle, in parallel over blocks (each block writes only itself). Returns the work of the
/// non-gravity constant loads over the step (serial, fixed order).
fn integrate_blocks(bodies: &mut Bodies, model: &Model, sk: &StepConstants) -> f64 {
    for_each_mut(&mut bodies.blocks, |b| {
        if b.alive && !b.fixed && b.master.is_none() {
            integrate_block(b, sk);
        } else if b.master.is_none() {
            b.contact_force = Vec3::zeros();
            b.contact_moment = Vec3::zeros();
            b.step_move = 0.0;
        }
    });
    let g = model.params.init.gravity;
    let dt = sk.dt;
    let mut w = 0.0;
    for b in &bodies.blocks {
        if b.alive && !b.fixed && b.master.is_none() {
            let extra = b.const_force - g * b.mass;
            w += extra.dot(&b.velocity) * dt + b.const_moment.dot(&b.angular_velocity) * dt;
        }
    }
    w
}

/// Step 4b, periodic boundaries (PBND, periodic.rs): a free individual block whose centroid
/// left the periodic cell re-enters at the other side, its corners and neighbour-list
/// reference moved with it (its pairs stay; detection meets each partner at its nearest
/// image). Returns the gravity work of the jumps, −Σ m·g·w, so that the energy ledger balances
/// the potential energy the jump changes (zero when gravity is across the periodic axes).
pub(super) fn wrap_periodic(bodies: &mut Bodies, model: &Model) -> f64 {
    let per = &model.periodic;
    let g = model.params.init.gravity;
    let mut work = 0.0;
    for b in &mut bodies.blocks {
        if !b.alive || b.fixed || b.master.is_some() {
            continue;
        }
        let w = per.wrap(&b.position);
        if w == Vec3::zeros() {
            continue;
        }
        b.position += w;
        b.grid_ref += w;
        for c in &mut b.world_corners {
            *c += w;
        }
        work -= b.mass * g.dot(&w);
    }
    work
}

/// Step 7: individual blocks whose centroid left the elimination limits are deleted and
/// logged. Returns whether any was.
fn eliminate_outside(
    bodies: &mut Bodies,
    model: &Model,
    total_cycles: u64,
    log: &mut Vec<Elimination>,
) -> bool {
    let (lo, hi) = (model.params.consts.elim_min, model.params.consts.elim_max);
    let mut any = false;
    for (i, b) in bodies.blocks.iter_mut().enumerate() {
        if b.alive
            && !b.fixed
            && b.master.is_none()
            && (0..3).any(|d| b.position[d] < lo[d] || b.position[d] > hi[d])
        {
            b.alive = false;
            any = true;
            log.push(Elimination {
                cycle: total_cycles,
                block: i,
                position: b.position,
            });
        }
    }
    any
}

impl World {
    /// One cycle in the order of engine.md §4.2.
    pub fn step(&mut self) -> Result<(), EngineError> {
        let t_start = std::time::Instant::now();
        let c = self.clock.cycle;
        // 1. Scheduled loads.
        apply_scheduled_loads(self, c);
        let k = &self.model.params.consts;
        let dt = k.dt;
        // 2. Time.
        self.clock.time += dt;
        let t_int = std::time::Instant::now();
        let sk = StepConstants {
            dt,
            aa1: k.aa1,
            aa2: k.aa2,
            zero: k.zero,
            halve: c == 0 && !self.clock.restarted,
            two_d: self.model.params.two_d,
            local_damping: self.model.damping.alpha,
        };
        // 3. Masters move, in index order, from their slaves' loads of the previous cycle; their
        // BCs (master_bc.rs) set each one's control and BC force for this cycle first.
        self.apply_master_bcs();
        let mut drive_work = 0.0;
        for m in &mut self.bodies.masters {
            if m.alive {
                m.step(&mut self.bodies.blocks, &sk);
                if m.control.translation.iter().any(|t| t.is_some()) {
                    drive_work -= (m.contact_force.dot(&m.velocity)
                        + m.contact_moment.dot(&m.angular_velocity))
                        * dt;
                }
            }
        }
        self.energy.work += drive_work + self.master_force_work();
        // 4. Integration (forces of the previous cycle), in parallel over blocks.
        let work_in = integrate_blocks(&mut self.bodies, &self.model, &sk);
        self.energy.work += work_in;
        guard::check_finite(&self.model, &self.bodies, self.clock.total_cycles)?;
        if self.model.periodic.any() {
            self.energy.work += wrap_periodic(&mut self.bodies, &self.model);
        }
        let t_int_end = std::time::Instant::now();
        // 5. Planes move.
        for p in &mut self.bodies.planes {
            if p.alive {
                p.advance(c, dt);
            }
        }
        // 7. Elimination of individual blocks outside the limits.
        if eliminate_outside(
            &mut self.bodies,
            &self.model,
            self.clock.total_cycles,
            &mut self.eliminations,
        ) {
            self.contacts.rebuild = true;
        }
        // 8. Neighbour search (Verlet lists on the cell grid), then detection and forces.
        let t_ns = std::time::Instant::now();
        if self
            .contacts
            .needs_rebuild(c == 0, &self.bodies, self.model.params.skin)
        {
            self.contacts.rebuild_pairs(&mut self.bodies, &self.model)?;
            self.timings.rebuilds += 1;
        }
        let t_ns_end = std::time::Instant::now();
        let (t_det, t_law) =
            self.contacts
                .detect_and_force(&self.bodies, &self.model, &self.mech, c == 0);
        self.timings.detection += t_det;
        self.timings.forces += t_law;
        let t_df = t_ns_end.elapsed();
        // 12. Contact forces onto the blocks, in slot order (fixed, thread-independent).
        self.energy.work += self.contacts.apply_forces(&mut self.bodies, dt);
        if self.model.mech.any() {
            self.contacts.book_mech(&self.bodies, &mut self.mech);
        }
        // 12b. Breakage (BRKG, breakage.rs): stones loaded beyond their strength split; the
        // fragments' contacts are detected at the next cycle.
        if self.model.brk.any() {
            if self.brk.guard_rebase > 0 {
                // The fragments' contacts of the last split formed this cycle: the energy
                // guard takes its reference anew (breakage.rs).
                self.brk.guard_rebase -= 1;
                self.energy.reset();
            }
            self.break_stones();
        }
        let total = self.clock.total_cycles;
        guard::check_overlap(&self.model, &self.bodies, &self.contacts, total)?;
        guard::check_energy(
            &mut self.energy,
            &self.model,
            &self.bodies,
            &self.contacts,
            total,
        )?;
        self.clock.cycle += 1;
        self.clock.total_cycles += 1;
        let t_end = std::time::Instant::now();
        let tm = &mut self.timings;
        tm.integration += t_int_end - t_int;
        tm.neighbour_search += t_ns_end - t_ns;
        tm.other += (t_end - t_start)
            .saturating_sub(t_int_end - t_int)
            .saturating_sub(t_ns_end - t_ns)
            .saturating_sub(t_df);
        Ok(())
    }
}

//! What commands change in the model between cycles (CHNG and its keywords, AMAT, CBLK, SKCT,
//! AFRC, ZVEL, MBND, the law): each change in one method that keeps the derived constants, the
//! contact state and the energy guard consistent with it.

use super::body::Other;
use super::error::EngineError;
use super::mech::{BreakState, BreakTables, Breakage, Hertz, MechState, MechTables, Plastic, Wear};
#[cfg(any(test, feature = "testkit"))]
use super::params::LawKind;
use super::params::{
    ContactSpec, Material, MaterialSpec, PairProps, PairTable, contact_tolerance, critical_step,
    pair_dashpots, point_stiffness, time_step,
};
use super::plane::PlaneBc;
use super::world::{ForceReplace, HarmonicForce, ScheduledLoad, World};
use crate::geom::Vec3;

impl World {
    /// Sets DT directly, keeping AA1–AA4 (test support: analytic checks choose their step).
    #[cfg(any(test, feature = "testkit"))]
    pub fn set_dt(&mut self, dt: f64) {
        self.model.params.consts.dt = dt;
    }

    /// Sets the global damping ratio GLDGRT; AA1, AA2 recomputed with ρ0 (deck-format.md CHNG).
    pub fn set_global_damping(&mut self, gldgrt: f64) {
        self.model.params.init.gldgrt = gldgrt;
        // CHNG recomputes with the true minimum density (deck-format.md CHNG), unlike INIT's ρ0.
        let (rho_min, kn00) = (self.model.min_density(), self.model.pairs.props[0].kn);
        let (a1, a2) = super::params::global_damping(
            &self.model.params.init,
            rho_min,
            kn00,
            self.model.params.consts.dt,
        );
        self.model.params.consts.aa1 = a1;
        self.model.params.consts.aa2 = a2;
    }

    /// Sets the contact damping ratio CTDGRT; AA3, AA4 recomputed (deck-format.md CHNG).
    pub fn set_contact_damping(&mut self, ctdgrt: f64) {
        self.model.params.init.ctdgrt = ctdgrt;
        let (rho_min, p) = (self.model.min_density(), self.model.pairs.props[0]);
        let (a3, a4) = super::params::contact_damping(&self.model.params.init, rho_min, p.kn, p.ks);
        self.model.params.consts.aa3 = a3;
        self.model.params.consts.aa4 = a4;
    }

    /// Resets every block's constant force to m·g (CHNG GRAVITY; wipes AFRC additions).
    pub fn set_gravity(&mut self, g: Vec3) {
        self.model.params.init.gravity = g;
        for b in &mut self.bodies.blocks {
            b.const_force = g * b.mass;
        }
        self.energy.reset();
    }

    /// CHNG CONTACTPROP: stores the pair (either order of i, j); for pair (0,0) scales DT, AA3,
    /// AA4 as the original does (deck-format.md CHNG).
    pub fn set_contact_props(
        &mut self,
        i: usize,
        j: usize,
        spec: &ContactSpec,
    ) -> Result<(), EngineError> {
        let n = self.model.materials.len();
        if i >= n || j >= n {
            return Err(EngineError::Setup(format!(
                "material pair ({i}, {j}) does not exist ({n} materials)"
            )));
        }
        let idx = PairTable::index(i, j);
        let old = self.model.pairs.props[idx];
        self.model.pairs.props[idx] = PairProps::new(spec, &self.model.params.init);
        if idx == 0 {
            let s = (old.kn / spec.kn).sqrt();
            let c = &mut self.model.params.consts;
            c.dt *= s;
            c.aa3 /= s;
            c.aa4 *= s * spec.ks / old.ks;
        }
        self.energy.reset();
        Ok(())
    }

    /// CHNG TOLERANCE: TOLCTC and TOLRX scaled by `f` (bounding radii keep the old TOLCTC/2).
    pub fn scale_tolerance(&mut self, f: f64) {
        self.model.params.consts.tolctc *= f;
        self.model.params.consts.tolrx *= f;
    }

    /// CHNG TIMESTEP (deck-format.md CHNG): FRAC = f; DT = f·2·√(ρmin·BSIZMN³/kn00) with ρmin the
    /// smallest density; AA1 and AA2 recomputed; TOLCTC = TOLRX = 0.4·f·ESIZMN and the Verlet
    /// skin with it; AA3, AA4 unchanged; K1 of every pair follows the new FRAC; the neighbour
    /// lists are rebuilt. Returns the new DT and the ρmin used.
    pub fn set_timestep_fraction(&mut self, f: f64) -> (f64, f64) {
        let rho_min = self.model.min_density();
        let kn00 = self.model.pairs.props[0].kn;
        let params = &mut self.model.params;
        params.init.frac = f;
        let init = &params.init;
        let dt = time_step(f, rho_min, init.bsizmn, kn00);
        let (a1, a2) = super::params::global_damping(init, rho_min, kn00, dt);
        let c = &mut params.consts;
        c.dt = dt;
        c.aa1 = a1;
        c.aa2 = a2;
        c.tolctc = contact_tolerance(f, init.esizmn);
        c.tolrx = c.tolctc;
        params.skin = c.tolctc;
        for pp in &mut self.model.pairs.props {
            let spec = ContactSpec {
                kn: pp.kn,
                ks: pp.ks,
                tan_phi: pp.tan_phi,
            };
            *pp = PairProps::new(&spec, &params.init);
        }
        self.contacts.rebuild = true;
        self.energy.reset();
        (dt, rho_min)
    }

    /// AMAT: appends materials and the new pair rows (lower triangle by rows for
    /// i = NMAT..NMAT+k−1, j = 0..i). DT and damping are not recomputed (deck-format.md AMAT).
    pub fn add_materials(
        &mut self,
        materials: &[MaterialSpec],
        pairs: &[ContactSpec],
    ) -> Result<(), EngineError> {
        let n0 = self.model.materials.len();
        let n1 = n0 + materials.len();
        let want = n1 * (n1 + 1) / 2 - n0 * (n0 + 1) / 2;
        if pairs.len() != want {
            return Err(EngineError::Setup(format!(
                "{} new materials after {n0} need {want} pair records, found {}",
                materials.len(),
                pairs.len()
            )));
        }
        let g = self.model.params.init.gravity.norm();
        for m in materials {
            self.model.materials.push(Material::from_spec(m, g));
        }
        let init = &self.model.params.init;
        for p in pairs {
            self.model.pairs.props.push(PairProps::new(p, init));
        }
        self.model.pairs.nmat = n1;
        Ok(())
    }

    /// CHNG MATERIALTYPE: gives material `m` to blocks (or, with `boundary`, planes) n1..=n2
    /// (a block's mass is unchanged, as the original keeps it).
    pub fn set_material(
        &mut self,
        boundary: bool,
        n1: usize,
        n2: usize,
        m: usize,
    ) -> Result<(), EngineError> {
        let nm = self.model.materials.len();
        let n = if boundary {
            self.bodies.planes.len()
        } else {
            self.bodies.blocks.len()
        };
        if m >= nm || n1 >= n || n2 >= n {
            return Err(EngineError::Setup(format!(
                "material {m} to {} {n1}..{n2}: there are {nm} materials and {n} {}",
                if boundary { "boundaries" } else { "blocks" },
                if boundary { "boundaries" } else { "blocks" }
            )));
        }
        // n1 > n2 changes nothing, as the original's loop.
        if boundary {
            for p in self.bodies.planes.iter_mut().take(n2 + 1).skip(n1) {
                p.material = m;
            }
        } else {
            for b in self.bodies.blocks.iter_mut().take(n2 + 1).skip(n1) {
                b.material = m;
            }
        }
        self.contacts.rebuild = true;
        Ok(())
    }

    /// CBLK: appends copies of blocks n1..=n2 shifted by `shift`: same shape, mass, inertia,
    /// material and constant force (AFRC additions included); velocities, contact forces and the
    /// last step move zeroed; deleted slots stay deleted. Contacts with both blocks in the range
    /// are duplicated and shifted (their warm start dropped). Returns the first new index.
    pub fn copy_blocks(&mut self, n1: usize, n2: usize, shift: Vec3) -> Result<usize, EngineError> {
        let nb = self.bodies.blocks.len();
        if n1 > n2 || n2 >= nb {
            return Err(EngineError::Setup(format!(
                "blocks {n1}..{n2} to copy: there are {nb} blocks"
            )));
        }
        if let Some(i) = (n1..=n2).find(|&i| self.bodies.blocks[i].master.is_some()) {
            return Err(EngineError::Setup(format!(
                "block {i} belongs to a master; only individual blocks can be copied"
            )));
        }
        let off = (nb - n1) as u32;
        for i in n1..=n2 {
            let mut b = self.bodies.blocks[i].clone();
            b.position += shift;
            b.grid_ref = b.position;
            b.velocity = Vec3::zeros();
            b.angular_velocity = Vec3::zeros();
            b.contact_force = Vec3::zeros();
            b.contact_moment = Vec3::zeros();
            b.update_world_corners();
            b.step_move = 0.0;
            self.bodies.blocks.push(b);
        }
        let in_range = |j: u32| (n1..=n2).contains(&(j as usize));
        let mut copies: Vec<_> = self
            .contacts
            .slots
            .iter()
            .filter(|sl| matches!(sl.b, Other::Block(j) if in_range(j)) && in_range(sl.a))
            .cloned()
            .map(|mut sl| {
                sl.a += off;
                if let Other::Block(j) = sl.b {
                    sl.b = Other::Block(j + off);
                }
                sl.geom.plane.point += shift;
                for p in sl.geom.points.as_mut_slice() {
                    p.position += shift;
                }
                sl.warm = None;
                sl
            })
            .collect();
        copies.sort_by_key(|sl| (sl.a, sl.b));
        self.contacts.slots.extend(copies);
        self.contacts.rebuild = true;
        self.energy.reset();
        Ok(nb)
    }

    /// DTBK (deck-format.md DTBK, engine.md §4.1): DT from the blocks themselves instead of a
    /// cube of BSIZMN. The stiffest contact a free block can make is `points` points of the
    /// stiffest pair of its material ([`point_stiffness`]; or the pair's ks if larger), each
    /// with its dashpot (AA3, or under CDMP the pair's own, [`pair_dashpots`]), and the lightest
    /// response is two blocks of the smallest eccentric effective mass
    /// m_e = 1/(1/m + r²/I_min) (`Block::response_mass`, a point at the bounding radius) pushing on
    /// each other, m_e/2. DT = `safety` × [`critical_step`] of that oscillator, its stiffness
    /// and dashpot taken 1 + α times under the blocks' local damping α (LDMP scales the
    /// resultant so while a block moves away from equilibrium: put LDMP and CDMP before DTBK).
    /// AA1, AA2 follow the new DT (as CHNG TIMESTEP does, with ρmin); FRAC, K1, TOLCTC and
    /// AA3, AA4 are unchanged. Blocks added later (GENB, CBLK, fragments) are not seen: run DTBK
    /// after the last of them. Fails with no free individual block.
    pub fn set_time_step_from_blocks(
        &mut self,
        safety: f64,
        points: f64,
    ) -> Result<BlockTimeStep, EngineError> {
        let init = &self.model.params.init;
        let props = &self.model.pairs.props;
        let nmat = self.model.materials.len();
        let mut lightest: Option<(usize, f64)> = None;
        let mut k_point: f64 = 0.0;
        let mut k_shear: f64 = 0.0;
        let mut kn_max: f64 = 0.0;
        let mut seen = vec![false; nmat];
        for (i, b) in self.bodies.blocks.iter().enumerate() {
            let Some(me) = b.response_mass().filter(|_| b.alive) else {
                continue;
            };
            if lightest.is_none_or(|(_, m)| me < m) {
                lightest = Some((i, me));
            }
            if !seen[b.material] {
                seen[b.material] = true;
                for j in 0..nmat {
                    let p = &props[PairTable::index(b.material, j)];
                    k_point = k_point.max(point_stiffness(p, init));
                    k_shear = k_shear.max(p.ks);
                    kn_max = kn_max.max(p.kn);
                }
            }
        }
        let (block, m_e) = lightest.ok_or_else(|| {
            EngineError::Setup(
                "DTBK needs at least one free individual block to size the time step from"
                    .to_string(),
            )
        })?;
        let stiffness = (points * k_point).max(k_shear);
        let m_pair = 0.5 * m_e;
        // The dashpot of a point: the original's AA3, or under CDMP the pair's own.
        let zeta = self.model.damping.pair_ratio;
        let c_point = if zeta > 0.0 {
            pair_dashpots(zeta, kn_max, kn_max, m_pair).0
        } else {
            self.model.params.consts.aa3
        };
        let dashpot = points * c_point;
        // Local damping (LDMP) scales the resultant, spring and dashpot, by 1 + α while a block
        // moves away from equilibrium.
        let f = 1.0 + self.model.damping.alpha;
        let dt = safety * critical_step(m_pair, f * stiffness, f * dashpot);
        let (rho_min, kn00) = (self.model.min_density(), props[0].kn);
        let (a1, a2) = super::params::global_damping(init, rho_min, kn00, dt);
        let c = &mut self.model.params.consts;
        let old_dt = c.dt;
        c.dt = dt;
        c.aa1 = a1;
        c.aa2 = a2;
        self.energy.reset();
        Ok(BlockTimeStep {
            dt,
            old_dt,
            block,
            eccentric_mass: m_e,
            stiffness,
            damping_ratio: dashpot / (2.0 * (stiffness * m_pair).sqrt()),
        })
    }

    /// LDMP (deck-format.md LDMP, engine.md §4.3): local damping α of the free individual
    /// blocks from the next cycle on (0 switches it off). Fails unless 0 ≤ α < 1.
    pub fn set_local_damping(&mut self, alpha: f64) -> Result<(), EngineError> {
        if !(0.0..1.0).contains(&alpha) {
            return Err(EngineError::Setup(format!(
                "local damping alpha must be in [0, 1), found {alpha}"
            )));
        }
        self.model.damping.alpha = alpha;
        self.energy.reset();
        Ok(())
    }

    /// The local damping of the blocks (LDMP).
    pub fn local_damping(&self) -> f64 {
        self.model.damping.alpha
    }

    /// CDMP (deck-format.md CDMP, engine.md §4.7): the contact dashpots of every pair from its
    /// own mass with damping ratio ζ from the next cycle on (`params::pair_dashpots`); 0 goes
    /// back to the original's AA3, AA4. Fails unless ζ is finite and ≥ 0.
    pub fn set_pair_dashpots(&mut self, zeta: f64) -> Result<(), EngineError> {
        if !(zeta >= 0.0 && zeta.is_finite()) {
            return Err(EngineError::Setup(format!(
                "dashpot damping ratio must be finite and >= 0, found {zeta}"
            )));
        }
        self.model.damping.pair_ratio = zeta;
        self.energy.reset();
        Ok(())
    }

    /// CPTD (deck-format.md CPTD, engine.md §4.6): how a contact point's overlap is measured
    /// from the next detection on.
    pub fn set_point_depth(&mut self, rule: super::params::PointDepth) {
        self.model.point_depth = rule;
        self.energy.reset();
    }

    /// The contact points' depth rule (CPTD; the original's unless a deck set it).
    pub fn point_depth(&self) -> super::params::PointDepth {
        self.model.point_depth
    }

    /// The dashpot damping ratio per pair (CDMP; 0: the original's constants).
    pub fn pair_dashpot_ratio(&self) -> f64 {
        self.model.damping.pair_ratio
    }

    /// PBND (deck-format.md PBND, engine.md §4.9): makes axis `axis` (0 = x, 1 = y, 2 = z)
    /// periodic over [lo, hi) from now on, or not periodic with `None`. Free individual blocks
    /// outside the cell are brought into it at once; the candidate pairs are rebuilt at the next
    /// cycle, when the widths of the blocks are checked against the period
    /// (`contacts::check_periodic_extents`). Fails for an axis beyond z, or a cell that is not
    /// finite with lo < hi.
    pub fn set_periodic(
        &mut self,
        axis: usize,
        cell: Option<(f64, f64)>,
    ) -> Result<(), EngineError> {
        if axis > 2 {
            return Err(EngineError::Setup(format!(
                "periodic axis must be 0, 1 or 2 (x, y, z), found {axis}"
            )));
        }
        if let Some((lo, hi)) = cell
            && !(lo.is_finite() && hi.is_finite() && lo < hi)
        {
            return Err(EngineError::Setup(format!(
                "a periodic cell needs finite LO < HI, found LO = {lo}, HI = {hi}"
            )));
        }
        self.model.periodic.axes[axis] = cell;
        super::step::wrap_periodic(&mut self.bodies, &self.model);
        self.contacts.rebuild = true;
        self.energy.reset();
        Ok(())
    }

    /// The periodic axes (PBND).
    pub fn periodic(&self) -> &super::periodic::Periodic {
        &self.model.periodic
    }

    /// CHNG EDISSIPATION: POWER2 (K1 of every pair recomputed with it).
    pub fn set_power2(&mut self, p: f64) {
        self.model.params.init.power2 = p;
        let init = &self.model.params.init;
        for pp in &mut self.model.pairs.props {
            let spec = ContactSpec {
                kn: pp.kn,
                ks: pp.ks,
                tan_phi: pp.tan_phi,
            };
            *pp = PairProps::new(&spec, init);
        }
        self.energy.reset();
    }

    /// Restarts the energy guard's bookkeeping from the present state; call after editing the
    /// state directly (ZVEL, velocities set by a command).
    pub fn reset_energy_guard(&mut self) {
        self.energy.reset();
    }

    /// ZVEL: zeroes every velocity.
    pub fn zero_velocities(&mut self) {
        for b in &mut self.bodies.blocks {
            b.velocity = Vec3::zeros();
            b.angular_velocity = Vec3::zeros();
        }
        for m in &mut self.bodies.masters {
            m.velocity = Vec3::zeros();
            m.angular_velocity = Vec3::zeros();
        }
        self.energy.reset();
    }

    /// Chooses the contact law (test support: the linear law of Eq. 2.8 for analytic checks;
    /// no deck command selects it yet).
    #[cfg(any(test, feature = "testkit"))]
    pub fn set_law(&mut self, law: LawKind) {
        self.model.params.law = law;
        self.energy.reset();
    }

    /// SKCT: skip contacts between these material pairs (existing ones end at the rebuild).
    pub fn set_skipped_materials(&mut self, pairs: Vec<(usize, usize)>) {
        self.contacts.skip = pairs;
        self.contacts.rebuild = true;
    }

    /// AFRC: the pending request, replacing the one before (the original keeps one request and
    /// never clears it, so a later RUNN reaching the cycle adds it again; deck-format.md AFRC).
    pub fn schedule_load(&mut self, load: ScheduledLoad) {
        self.loads.clear();
        self.loads.push(load);
    }

    /// AFDM: more force replacements (each at its cycle of every RUNN, cycle step 1).
    pub fn add_force_replacements(&mut self, r: &[ForceReplace]) {
        self.force_replacements.extend_from_slice(r);
    }

    /// AHFDM: more harmonic forces (from their cycle on in every RUNN, cycle step 1).
    pub fn add_harmonic_forces(&mut self, h: &[HarmonicForce]) {
        self.harmonic_forces.extend_from_slice(h);
    }

    /// The AFDM and AHFDM requests of a restart being continued (`bloks3d resume`).
    pub fn set_force_schedule(&mut self, r: Vec<ForceReplace>, h: Vec<HarmonicForce>) {
        self.force_replacements = r;
        self.harmonic_forces = h;
    }

    /// Sets a block's velocity and angular velocity (initial conditions of a test or a
    /// generated pile); the energy guard starts again from the new state.
    pub fn set_block_motion(&mut self, i: usize, velocity: Vec3, angular_velocity: Vec3) {
        if let Some(b) = self.bodies.blocks.get_mut(i) {
            b.velocity = velocity;
            b.angular_velocity = angular_velocity;
            self.energy.reset();
        }
    }

    /// Full checks of every candidate pair every cycle (`false`) instead of the original's
    /// rough update between full checks (engine.md §4.5; `bloks3d bench --full-checks`).
    pub fn set_rough_update(&mut self, on: bool) {
        self.model.params.rough_update = on;
    }

    /// Fixes a block in place (jflag 1) or frees it (test support).
    #[cfg(any(test, feature = "testkit"))]
    pub fn set_block_fixed(&mut self, i: usize, fixed: bool) {
        if let Some(b) = self.bodies.blocks.get_mut(i) {
            b.fixed = fixed;
            self.contacts.rebuild = true;
            self.energy.reset();
        }
    }

    /// MBND: replaces plane `k`'s BCs (deck-format.md MBND: the old BCs are replaced).
    pub fn set_plane_bcs(&mut self, k: usize, bcs: Vec<PlaneBc>) -> Result<(), EngineError> {
        let n = self.bodies.planes.len();
        let p = self.bodies.planes.get_mut(k).ok_or_else(|| {
            EngineError::Setup(format!("boundary {k} does not exist ({n} boundaries)"))
        })?;
        p.bcs = bcs;
        self.energy.reset();
        Ok(())
    }
}

impl World {
    /// Checks that (i, j) is a material pair of the world.
    fn mech_pair(&self, cmd: &str, i: usize, j: usize) -> Result<(), EngineError> {
        let n = self.model.materials.len();
        if i >= n || j >= n {
            return Err(EngineError::Setup(format!(
                "{cmd}: material pair ({i}, {j}) does not exist ({n} materials)"
            )));
        }
        Ok(())
    }

    /// HRTZ: the pair (i, j) follows Hertz's normal force and Mindlin's tangential stiffness
    /// with R* = `radius` (0: half the smaller block's equivalent diameter). E* and G* come
    /// from the materials' E and ν when the law runs.
    pub fn set_hertz(&mut self, i: usize, j: usize, radius: f64) -> Result<(), EngineError> {
        self.mech_pair("HRTZ", i, j)?;
        if !(radius >= 0.0 && radius.is_finite()) {
            return Err(EngineError::Setup(format!(
                "HRTZ: radius must be ≥ 0 and finite, found {radius}"
            )));
        }
        for m in [i, j] {
            if let Some(p) = super::law::hertz_material_problem(&self.model.materials[m]) {
                return Err(EngineError::Setup(format!("HRTZ: material {m}: {p}")));
            }
        }
        if self
            .model
            .mech
            .get(i, j)
            .is_some_and(|m| m.plastic.is_some())
        {
            return Err(EngineError::Setup(format!(
                "HRTZ: material pair ({i}, {j}) already has PLST; a pair takes one normal law"
            )));
        }
        self.model
            .mech
            .update(i, j, |m| m.hertz = Some(Hertz { radius }));
        self.energy.reset();
        Ok(())
    }

    /// WEAR: the friction of pair (i, j) decays with the frictional work W of the two
    /// surfaces, tan φ(W) = r + (tan φ₀ − r)·e^(−W/w0), tan φ₀ the pair table's.
    pub fn set_wear(
        &mut self,
        i: usize,
        j: usize,
        tan_phi_r: f64,
        w0: f64,
    ) -> Result<(), EngineError> {
        self.mech_pair("WEAR", i, j)?;
        if !(tan_phi_r >= 0.0 && tan_phi_r.is_finite()) {
            return Err(EngineError::Setup(format!(
                "WEAR: tanphi_r must be ≥ 0 and finite, found {tan_phi_r}"
            )));
        }
        if !(w0 > 0.0 && w0.is_finite()) {
            return Err(EngineError::Setup(format!(
                "WEAR: w0 must be positive and finite, found {w0}"
            )));
        }
        self.model
            .mech
            .update(i, j, |m| m.wear = Some(Wear { tan_phi_r, w0 }));
        Ok(())
    }

    /// PLST: the pair (i, j) follows Walton & Braun's law, loading stiffness kn, unloading and
    /// reloading k_ratio·kn (k_ratio ≥ 1; 1 is elastic).
    pub fn set_plastic(&mut self, i: usize, j: usize, k_ratio: f64) -> Result<(), EngineError> {
        self.mech_pair("PLST", i, j)?;
        if !(k_ratio >= 1.0 && k_ratio.is_finite()) {
            return Err(EngineError::Setup(format!(
                "PLST: k_ratio must be ≥ 1 and finite, found {k_ratio}"
            )));
        }
        if self.model.mech.get(i, j).is_some_and(|m| m.hertz.is_some()) {
            return Err(EngineError::Setup(format!(
                "PLST: material pair ({i}, {j}) already has HRTZ; a pair takes one normal law"
            )));
        }
        self.model
            .mech
            .update(i, j, |m| m.plastic = Some(Plastic { k_ratio }));
        self.energy.reset();
        Ok(())
    }

    /// The mechanism tables (HRTZ, WEAR, PLST per material pair).
    pub fn mechanisms(&self) -> &MechTables {
        &self.model.mech
    }

    /// The world state of the mechanisms: wear work per surface, work totals.
    pub fn mech_state(&self) -> &MechState {
        &self.mech
    }

    /// BRKG: stones of material `mat` break (breakage.rs) with the Weibull strength of
    /// [`Breakage`]: σ₀ > 0 (Pa) at size d₀ > 0 (m), modulus m > 0, fines below dmin ≥ 0 (m).
    /// `seed` seeds every stone's strength stream (`mech::strength_variate`); the last BRKG's
    /// seed holds for all materials.
    pub fn set_breakage(&mut self, mat: usize, b: Breakage, seed: u64) -> Result<(), EngineError> {
        let n = self.model.materials.len();
        if mat >= n {
            return Err(EngineError::Setup(format!(
                "BRKG: material {mat} does not exist ({n} materials)"
            )));
        }
        for (name, v, ok) in [
            ("sigma0", b.sigma0, b.sigma0 > 0.0),
            ("d0", b.d0, b.d0 > 0.0),
            ("m", b.m, b.m > 0.0),
            ("dmin", b.dmin, b.dmin >= 0.0),
        ] {
            if !(ok && v.is_finite()) {
                let want = if name == "dmin" { "≥ 0" } else { "positive" };
                return Err(EngineError::Setup(format!(
                    "BRKG: {name} must be {want} and finite, found {v}"
                )));
            }
        }
        self.model.brk.set(mat, b);
        self.model.brk.seed = seed;
        Ok(())
    }

    /// The breakage table (BRKG per material, the strength seed).
    pub fn breakage(&self) -> &BreakTables {
        &self.model.brk
    }

    /// The state of breakage: strengths drawn, fragments, breaks, fines.
    pub fn break_state(&self) -> &BreakState {
        &self.brk
    }
}

/// What DTBK found ([`World::set_time_step_from_blocks`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlockTimeStep {
    /// The new DT (s).
    pub dt: f64,
    /// DT before (s).
    pub old_dt: f64,
    /// The block of the smallest eccentric effective mass.
    pub block: usize,
    /// Its eccentric effective mass m_e (kg); the pair's mass is m_e/2.
    pub eccentric_mass: f64,
    /// The contact stiffness the step is sized for: points × the stiffest point (N/m).
    pub stiffness: f64,
    /// The damping ratio ζ of that contact's dashpots.
    pub damping_ratio: f64,
}

//! INIT's numbers, the constants the original derives from them (engine.md §4.1), materials and the
//! pair table.

use crate::contact::CpMethod;
use crate::geom::Vec3;
use serde::{Deserialize, Serialize};

/// Engine settings: INIT's numbers, the derived constants, and the model choices.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// INIT's numbers (POWER2 and damping ratios updated by CHNG).
    pub init: InitParams,
    /// Derived constants (DT, AA1–AA4, TOLCTC, ...).
    pub consts: Constants,
    /// The contact force law.
    pub law: LawKind,
    /// Common-plane method (CNFG CP_METHOD).
    pub cp_method: CpMethod,
    /// Verlet skin of the neighbour lists (default TOLCTC: the original's re-detection rhythm,
    /// a cell being re-detected after TOLCTC/2 of motion).
    pub skin: f64,
    /// Use the original's rough update between full checks (engine.md §4.5); `false` runs a full,
    /// warm-started check of every candidate pair every cycle.
    pub rough_update: bool,
    /// CNFG PROBLEMDIMENSION 2D: blocks move in the x–z plane and turn about y only (the
    /// corner placement of engine.md §4.8 is the generator's business).
    pub two_d: bool,
    /// Run guards.
    pub guard: GuardParams,
}

/// Guard settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GuardParams {
    /// Largest allowed penetration as a fraction of the smaller block's equivalent diameter.
    pub max_overlap_fraction: f64,
    /// Energy guard: the run stops when energy − reference − work exceeds this many times the
    /// energy scale (Σ m·|g|·BSIZAV + reference kinetic and elastic energy + |work|).
    pub energy_factor: f64,
    /// Whether the energy guard runs.
    pub energy_guard: bool,
}

impl Default for GuardParams {
    fn default() -> Self {
        GuardParams {
            max_overlap_fraction: 0.25,
            energy_factor: 1.0,
            energy_guard: true,
        }
    }
}

/// Which law the world uses (serialisable choice; each variant implements `ContactLaw`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum LawKind {
    /// The original's law (engine.md §4.7): Fn = kn·d + K1·d^POWER2, capped dashpots. The default.
    #[default]
    Bloks3d,
    /// The thesis's linear law (Eq. 2.8) with a plain linear dashpot Fd = AA3·vn (no cap) and
    /// the same shear, cap, sharing and tension cut. A documented option.
    Linear,
}

/// The model's constants: settings, materials and the pair table (what INIT, AMAT and CHNG set).
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// Settings and derived constants.
    pub params: Params,
    /// Materials by index.
    pub materials: Vec<Material>,
    /// Contact properties per material pair.
    pub pairs: PairTable,
    /// The model extensions switched on per material pair (HRTZ, WEAR, PLST; mech.rs).
    pub mech: super::mech::MechTables,
    /// Breakable stones per material (BRKG; mech.rs, breakage.rs).
    pub brk: super::mech::BreakTables,
    /// The bloks3d damping options: local damping (LDMP) and dashpots per pair (CDMP).
    pub damping: Damping,
    /// The periodic axes (PBND, periodic.rs); none unless a deck sets them.
    pub periodic: super::periodic::Periodic,
    /// How a contact point's overlap is measured (CPTD, engine.md §4.6); the original's unless
    /// a deck sets it.
    pub point_depth: PointDepth,
}

/// How the overlap of a contact is measured (CPTD, VOLC; engine.md §4.6; format version 8,
/// `Volume` version 9).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum PointDepth {
    /// The original's: the mean of the two bodies' depths at the point plus gap/2. A corner
    /// that enters the selection band (at exactly no penetration) brings half the deepest
    /// point's overlap with it, so the force jumps as it enters or leaves.
    #[default]
    Original,
    /// The true penetration at the point: the sum of the two bodies' depths past the common
    /// plane (their surfaces' separation along the normal there). A corner entering the band
    /// brings no force, so the contact force is continuous.
    True,
    /// VOLC: one point per contact at the centroid of the two bodies' overlap, with depth
    /// 3V/|S| (V the overlap volume, S the vector area of A's surface inside B), on the plane
    /// normal to S. Depth, direction and point are continuous in the poses whichever features
    /// meet.
    Volume,
}

/// The damping options of bloks3d (format version 6), both off unless a deck switches them on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Damping {
    /// Local damping α of the free individual blocks (LDMP, engine.md §4.3; integrate.rs): each
    /// component of the resultant force and moment is reduced by α times its magnitude against
    /// the block's velocity in that component, F_i − α·|F_i|·sign(v_i) (Cundall's local
    /// damping). 0 ≤ α < 1; 0 is off.
    pub alpha: f64,
    /// The damping ratio ζ of the contact dashpots per pair (CDMP, engine.md §4.7): the normal
    /// dashpot of a point is 2ζ√(kn·m_pair), m_pair the pair's eccentric effective mass
    /// ([`pair_dashpots`]), the shear one that times ks/kn. 0: the original's AA3, AA4.
    pub pair_ratio: f64,
}

impl Model {
    /// The smallest material density (CHNG's ρmin, deck-format.md CHNG).
    pub fn min_density(&self) -> f64 {
        self.materials
            .iter()
            .map(|m| m.density)
            .fold(f64::INFINITY, f64::min)
    }
}

/// What INIT gives the engine (deck-format.md INIT, records 4, 5, 7 and 8).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct InitParams {
    /// Gravity (m/s²); |g| must be nonzero.
    pub gravity: Vec3,
    /// ESIZMN: minimum edge length.
    pub esizmn: f64,
    /// ESIZMX: maximum edge length.
    pub esizmx: f64,
    /// BSIZMN: minimum block size.
    pub bsizmn: f64,
    /// BSIZAV: average block size.
    pub bsizav: f64,
    /// CTDGRT: contact (viscous dashpot) damping ratio.
    pub ctdgrt: f64,
    /// GLDGRT: global damping ratio.
    pub gldgrt: f64,
    /// FRAC: time-step fraction (also scales TOLCTC, K1 and thresholds).
    pub frac: f64,
    /// POWER2: exponent of the nonlinear normal force term.
    pub power2: f64,
    /// Cell grid: IXBOXES, IYBOXES, IZBOXES.
    pub cells: [usize; 3],
    /// BSIZE: cell edge length; the domain is [0, IX·BSIZE] × [0, IY·BSIZE] × [0, IZ·BSIZE].
    pub bsize: f64,
}

/// Material of a block or plane (INIT record 2). Density is mass density, ρ = γ/|g|.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Material {
    /// Young's modulus (deformable blocks only).
    pub e: f64,
    /// Poisson's ratio (deformable blocks only).
    pub nu: f64,
    /// Mass density ρ (kg/m³).
    pub density: f64,
}

/// Contact properties of one material pair (INIT record 3): stiffnesses and tan φ, plus the
/// derived K1 of the nonlinear term (engine.md §4.1).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairProps {
    /// Normal stiffness kn (N/m per contact point).
    pub kn: f64,
    /// Shear stiffness ks (N/m per contact).
    pub ks: f64,
    /// tan φ, used directly as the friction coefficient.
    pub tan_phi: f64,
    /// K1 = 2·kn·(0.1·BSIZAV)^(1−POWER2)·(0.05/FRAC) (engine.md §4.1).
    pub k1: f64,
}

/// The pair table: a lower triangle indexed by (max, min) material, as the original stores it.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PairTable {
    /// Number of materials.
    pub nmat: usize,
    /// Lower triangle by rows: (0,0) (1,0) (1,1) (2,0) ...
    pub props: Vec<PairProps>,
}

impl PairTable {
    /// Index of (i, j) in either order in the lower triangle.
    pub fn index(i: usize, j: usize) -> usize {
        let (hi, lo) = if i >= j { (i, j) } else { (j, i) };
        hi * (hi + 1) / 2 + lo
    }
    /// Properties of the pair (i, j), either order.
    pub fn get(&self, i: usize, j: usize) -> &PairProps {
        &self.props[Self::index(i, j)]
    }
}

/// K1 of the original's nonlinear normal term (engine.md §4.1).
pub fn k1_of(kn: f64, bsizav: f64, power2: f64, frac: f64) -> f64 {
    2.0 * kn * (0.1 * bsizav).powf(1.0 - power2) * (0.05 / frac)
}

/// A material as a deck gives it (INIT record 2, AMAT): E, ν and the unit weight γ (N/m³).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaterialSpec {
    /// Young's modulus.
    pub e: f64,
    /// Poisson's ratio.
    pub nu: f64,
    /// Unit weight γ (N/m³).
    pub unit_weight: f64,
}

impl MaterialSpec {
    /// A material from E, ν and the unit weight γ (N/m³).
    pub const fn new(e: f64, nu: f64, unit_weight: f64) -> MaterialSpec {
        MaterialSpec { e, nu, unit_weight }
    }
}

impl ContactSpec {
    /// Contact properties from kn, ks and tan φ.
    pub const fn new(kn: f64, ks: f64, tan_phi: f64) -> ContactSpec {
        ContactSpec { kn, ks, tan_phi }
    }
}

impl Material {
    /// The material of `spec` under gravity of magnitude `g`: ρ = γ/|g|.
    pub fn from_spec(spec: &MaterialSpec, g: f64) -> Material {
        Material {
            e: spec.e,
            nu: spec.nu,
            density: spec.unit_weight / g,
        }
    }
}

/// Contact properties as a deck gives them (INIT record 3, AMAT, CHNG CONTACTPROP).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactSpec {
    /// Normal stiffness kn.
    pub kn: f64,
    /// Shear stiffness ks.
    pub ks: f64,
    /// tan φ.
    pub tan_phi: f64,
}

impl PairProps {
    /// The pair's properties with K1 derived from INIT's BSIZAV, POWER2 and FRAC (engine.md §4.1):
    /// the one place K1 is computed.
    pub fn new(spec: &ContactSpec, init: &InitParams) -> PairProps {
        PairProps {
            kn: spec.kn,
            ks: spec.ks,
            tan_phi: spec.tan_phi,
            k1: k1_of(spec.kn, init.bsizav, init.power2, init.frac),
        }
    }
}

/// The time step DT = FRAC·2·√(ρ·BSIZMN³/kn) (engine.md §4.1: INIT with ρ0; CHNG TIMESTEP with the
/// smallest density).
pub fn time_step(frac: f64, rho: f64, bsizmn: f64, kn: f64) -> f64 {
    frac * 2.0 * (rho * bsizmn.powi(3) / kn).sqrt()
}

/// The largest step at which the engine's explicit scheme brings one mass `m` on a spring `k`
/// with a dashpot `c` to rest (engine.md §4.1, DTBK). The velocity is updated from the force at
/// the present position and the dashpot at the last half-step velocity, then the position from
/// the new velocity; that recurrence has the characteristic matrix [[1−a, 1−b], [−a, 1−b]] with
/// a = k·DT²/m, b = c·DT/m, stable while a ≤ 4 − 2b, that is
/// ω·DT ≤ 2(√(1 + ζ²) − ζ), ω = √(k/m), ζ = c / (2√(k·m)) (Belytschko's limit for central
/// differences with damping). Returns that DT.
///
/// The law caps each point's dashpot at 0.9·Fn (engine.md §4.7). Above this step the cap keeps
/// an over-critical dashpot bounded, but not quiet: with b ≥ 2 the velocity changes sign every
/// step and the force chatters by up to the load, for ever (the test shows it), so ζ enters
/// uncapped.
pub fn critical_step(m: f64, k: f64, c: f64) -> f64 {
    let omega = (k / m).sqrt();
    let zeta = c / (2.0 * (k * m).sqrt());
    2.0 * ((1.0 + zeta * zeta).sqrt() - zeta) / omega
}

/// The dashpots of one contact point under CDMP (engine.md §4.7): for a pair of eccentric
/// effective mass `m_pair` and normal stiffness `kn`, the normal dashpot 2ζ√(kn·m_pair) (the
/// damping ratio ζ of the pair's own mass on one point, as CTDGRT is of a BSIZAV cube's for the
/// original's AA3) and the shear dashpot that times ks/kn (as AA4/AA3). Returns (normal, shear).
pub fn pair_dashpots(zeta: f64, kn: f64, ks: f64, m_pair: f64) -> (f64, f64) {
    let c = 2.0 * zeta * (kn * m_pair).sqrt();
    (c, c * ks / kn)
}

/// The normal stiffness of one contact point in the linear law, Fn = kn·d + K1·d^POWER2
/// (engine.md §4.7), as the tangent at the overlap K1 is scaled for, d = 0.1·BSIZAV
/// (engine.md §4.1): kn + POWER2·K1·(0.1·BSIZAV)^(POWER2−1). With POWER2 = 1 it is kn + K1 at
/// any overlap.
pub fn point_stiffness(p: &PairProps, init: &InitParams) -> f64 {
    if init.power2 == 1.0 {
        p.kn + p.k1
    } else {
        p.kn + init.power2 * p.k1 * (0.1 * init.bsizav).powf(init.power2 - 1.0)
    }
}

/// The contact tolerance TOLCTC = 0.4·FRAC·ESIZMN (engine.md §4.1).
pub fn contact_tolerance(frac: f64, esizmn: f64) -> f64 {
    0.4 * frac * esizmn
}

/// Constants derived from INIT (engine.md §4.1); CHNG changes some of them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Constants {
    /// Time step DT.
    pub dt: f64,
    /// Global damping factors: v ← (AA1·v + DT·F/m)·AA2.
    pub aa1: f64,
    /// See `aa1`.
    pub aa2: f64,
    /// Normal contact dashpot constant (N·s/m), β·kn00.
    pub aa3: f64,
    /// Shear contact dashpot constant (N·s/m), β·ks00.
    pub aa4: f64,
    /// Contact tolerance TOLCTC = 0.4·FRAC·ESIZMN.
    pub tolctc: f64,
    /// Rebox threshold TOLRX = TOLCTC.
    pub tolrx: f64,
    /// NEAR0 = 1e−4·ESIZMN.
    pub near0: f64,
    /// ZERO = 1e−8 (absolute): an angular step below it zeroes ω.
    pub zero: f64,
    /// Elimination limits: min corner and max corner, BSIZE/2 inside each face of the domain.
    pub elim_min: Vec3,
    /// See `elim_min`.
    pub elim_max: Vec3,
}

impl Constants {
    /// Derives the constants from INIT and the material/pair tables (engine.md §4.1): kn00, ks00
    /// are pair (0,0), ρ0 is material 0's density.
    pub fn derive(init: &InitParams, rho0: f64, kn00: f64, ks00: f64) -> Self {
        let dt = time_step(init.frac, rho0, init.bsizmn, kn00);
        let (aa1, aa2) = global_damping(init, rho0, kn00, dt);
        let (aa3, aa4) = contact_damping(init, rho0, kn00, ks00);
        let tolctc = contact_tolerance(init.frac, init.esizmn);
        let half = 0.5 * init.bsize;
        let size = Vec3::new(
            init.cells[0] as f64 * init.bsize,
            init.cells[1] as f64 * init.bsize,
            init.cells[2] as f64 * init.bsize,
        );
        Constants {
            dt,
            aa1,
            aa2,
            aa3,
            aa4,
            tolctc,
            tolrx: tolctc,
            near0: 1e-4 * init.esizmn,
            zero: 1e-8,
            elim_min: Vec3::new(half, half, half),
            elim_max: size - Vec3::new(half, half, half),
        }
    }
}

/// ω = √(kn00/(ρ0·BSIZAV³)) of engine.md §4.1.
fn omega_ref(init: &InitParams, rho0: f64, kn00: f64) -> f64 {
    (kn00 / (rho0 * init.bsizav.powi(3))).sqrt()
}

/// AA1, AA2 from GLDGRT (engine.md §4.1): α = 2·GLDGRT·ω, AA1 = 1 − α·DT/2, AA2 = 1/(1 + α·DT/2).
pub fn global_damping(init: &InitParams, rho0: f64, kn00: f64, dt: f64) -> (f64, f64) {
    let alpha = 2.0 * init.gldgrt * omega_ref(init, rho0, kn00);
    (1.0 - alpha * dt / 2.0, 1.0 / (1.0 + alpha * dt / 2.0))
}

/// AA3, AA4 from CTDGRT (engine.md §4.1): β = CTDGRT·2/ω, AA3 = β·kn00, AA4 = β·ks00.
pub fn contact_damping(init: &InitParams, rho0: f64, kn00: f64, ks00: f64) -> (f64, f64) {
    let beta = init.ctdgrt * 2.0 / omega_ref(init, rho0, kn00);
    (beta * kn00, beta * ks00)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pair_index_is_lower_triangle_by_rows() {
        // deck-format.md INIT record 3: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2)
        assert_eq!(PairTable::index(0, 0), 0);
        assert_eq!(PairTable::index(1, 0), 1);
        assert_eq!(PairTable::index(0, 1), 1);
        assert_eq!(PairTable::index(1, 1), 2);
        assert_eq!(PairTable::index(2, 0), 3);
        assert_eq!(PairTable::index(2, 2), 5);
    }

    #[test]
    fn constants_follow_facts_4_1() {
        let init = InitParams {
            gravity: Vec3::new(0.0, 0.0, -9.8),
            esizmn: 0.01,
            esizmx: 0.05,
            bsizmn: 0.02,
            bsizav: 0.04,
            ctdgrt: 0.1,
            gldgrt: 0.2,
            frac: 0.1,
            power2: 1.5,
            cells: [10, 10, 10],
            bsize: 0.1,
        };
        let c = Constants::derive(&init, 2600.0, 1e7, 5e6);
        let dt = 0.1 * 2.0 * (2600.0 * 0.02f64.powi(3) / 1e7).sqrt();
        assert_eq!(c.dt, dt);
        let w = (1e7 / (2600.0 * 0.04f64.powi(3))).sqrt();
        assert!((c.aa1 - (1.0 - 2.0 * 0.2 * w * dt / 2.0)).abs() < 1e-15);
        assert!((c.aa3 - 0.1 * 2.0 / w * 1e7).abs() < 1e-9);
        assert!((c.tolctc - 0.4 * 0.1 * 0.01).abs() < 1e-18);
        assert_eq!(c.elim_min, Vec3::new(0.05, 0.05, 0.05));
        assert!((c.elim_max.x - 0.95).abs() < 1e-15);
    }

    /// The contact of engine.md §4.7 as a scalar recurrence, stepped as the engine steps it: a
    /// unit mass pressed into a one-sided unit spring by a unit load, the dashpot (damping ratio
    /// ζ) from the last half-step velocity capped at 0.9·Fn, local damping α on the resultant
    /// (LDMP, integrate.rs). Returns the largest |resultant| over the last 100 of 40,000 steps:
    /// 0 once at rest, of the order of the load when it chatters, infinite when it diverges.
    fn contact_residual(omega_dt: f64, zeta: f64, alpha: f64) -> f64 {
        let (m, k): (f64, f64) = (1.0, 1.0);
        let c = 2.0 * zeta * (k * m).sqrt();
        let dt = omega_dt;
        let load = 1.0;
        let (mut x, mut v) = (1.01 * load / k, 0.0);
        let mut worst: f64 = 0.0;
        for n in 0..40_000 {
            let fs = if x > 0.0 { k * x } else { 0.0 };
            let dash = (c * v).clamp(-0.9 * fs, 0.9 * fs);
            let f = if x > 0.0 { (fs + dash).max(0.0) } else { 0.0 };
            let mut r = load - f;
            if v > 0.0 {
                r -= alpha * r.abs();
            } else if v < 0.0 {
                r += alpha * r.abs();
            }
            v += dt * r / m;
            x += dt * v;
            if x.abs() > 100.0 {
                return f64::INFINITY;
            }
            if n >= 39_900 {
                worst = worst.max(r.abs());
            }
        }
        worst
    }

    /// critical_step is the linear limit ω·DT = 2(√(1 + ζ²) − ζ) of central differences with a
    /// dashpot (Belytschko's bound), checked against the engine's own contact recurrence:
    /// - at 0.99 of it the contact comes to rest for every ζ from 0.05 to 100, and under local
    ///   damping α up to 0.9 when k and c are both taken (1 + α) times (LDMP scales the whole
    ///   resultant, spring and dashpot, by 1 + α while the mass moves away from equilibrium);
    /// - for light damping the bound is sharp (diverging 5% above it);
    /// - over-critical dashpots (ζ ≥ 2) at 1.5 times the step stay bounded by the 0.9·Fn cap but
    ///   chatter by about the load: why ζ is not capped.
    #[test]
    fn critical_step_brings_the_engine_contact_to_rest() {
        let (m, k): (f64, f64) = (1.0, 1.0);
        assert!((critical_step(m, k, 0.0) - 2.0).abs() < 1e-15);
        let zeta_c = |z: f64| 2.0 * z * (k * m).sqrt();
        let want = 2.0 * ((1.0f64 + 0.04).sqrt() - 0.2);
        assert!((critical_step(m, k, zeta_c(0.2)) - want).abs() < 1e-15);
        for alpha in [0.0, 0.3, 0.5, 0.7, 0.9] {
            let f = 1.0 + alpha;
            for z in [
                0.05, 0.1, 0.2, 0.3, 0.5, 0.62, 1.0, 1.5, 2.27, 5.0, 10.0, 100.0,
            ] {
                let dt = critical_step(m, f * k, f * zeta_c(z));
                let r = contact_residual(0.99 * dt, z, alpha);
                assert!(r < 1e-6, "α = {alpha}, ζ = {z}: residual {r} at 0.99 DT");
            }
        }
        for z in [0.0, 0.05, 0.1] {
            let dt = critical_step(m, k, zeta_c(z));
            assert!(contact_residual(1.05 * dt, z, 0.0).is_infinite(), "ζ = {z}");
        }
        for z in [2.0, 5.0, 100.0] {
            let r = contact_residual(1.5 * critical_step(m, k, zeta_c(z)), z, 0.0);
            assert!(r.is_finite() && r > 0.5, "ζ = {z}: residual {r}");
        }
        // The time step scales as √(m/k).
        let r = critical_step(4.0, 1.0, 0.0) / critical_step(1.0, 1.0, 0.0);
        assert!((r - 2.0).abs() < 1e-15);
    }

    /// point_stiffness: kn + K1 for POWER2 = 1; the tangent of K1·d^p at 0.1·BSIZAV otherwise.
    #[test]
    fn point_stiffness_is_the_tangent_of_the_law() {
        let mut init = InitParams {
            gravity: Vec3::new(0.0, 0.0, -9.81),
            esizmn: 0.03,
            esizmx: 0.045,
            bsizmn: 0.03,
            bsizav: 0.04,
            ctdgrt: 0.2,
            gldgrt: 0.0,
            frac: 0.15,
            power2: 1.0,
            cells: [4, 4, 4],
            bsize: 0.1,
        };
        let spec = ContactSpec::new(2e7, 1e7, 0.6);
        let p = PairProps::new(&spec, &init);
        assert!((point_stiffness(&p, &init) - 2e7 * (1.0 + 0.1 / 0.15)).abs() < 1e-6);
        init.power2 = 1.5;
        let p = PairProps::new(&spec, &init);
        let d = 0.1 * init.bsizav;
        let h = 1e-9;
        let f = |d: f64| p.kn * d + p.k1 * d.powf(1.5);
        let tangent = (f(d + h) - f(d - h)) / (2.0 * h);
        assert!((point_stiffness(&p, &init) - tangent).abs() / tangent < 1e-6);
    }
}

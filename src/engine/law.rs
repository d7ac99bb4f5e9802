//! Contact force laws behind one trait (engine.md §4.7; thesis Eq. 2.7–2.10). The law turns a pair's
//! geometry (common plane, points), the bodies' velocities and the pair's history (shear force)
//! into the force and moments on both bodies. Detection and integration do not know which law
//! runs, so later physics (other stiffness laws, breakage, wear) plugs in here.

use super::mech::{PairMech, SlotMech, Wear};
use super::params::{LawKind, Material, PairProps};
use crate::contact::ContactGeometry;
use crate::geom::Vec3;
use serde::{Deserialize, Serialize};

/// Rigid motion of one side of a contact: centroid, velocity, angular velocity.
#[derive(Clone, Copy, Debug)]
pub struct SideMotion {
    /// Reference point for moments (centroid; for a wall any point).
    pub centre: Vec3,
    /// Translational velocity.
    pub velocity: Vec3,
    /// Angular velocity.
    pub angular_velocity: Vec3,
}

impl SideMotion {
    /// Velocity at global point `p`.
    #[inline]
    pub fn at(&self, p: &Vec3) -> Vec3 {
        self.velocity + self.angular_velocity.cross(&(p - self.centre))
    }
}

/// Constants a law may use (engine.md §4.1).
#[derive(Clone, Copy, Debug)]
pub struct LawConstants {
    /// Time step.
    pub dt: f64,
    /// Normal dashpot constant AA3.
    pub aa3: f64,
    /// Shear dashpot constant AA4.
    pub aa4: f64,
    /// Nonlinear exponent POWER2.
    pub power2: f64,
    /// CPTD (engine.md §4.6, §4.7): the points are at their true depth, and a stuck pair's
    /// shear force is shared in proportion to depth, as a slipping pair's is, instead of
    /// equally over all points (a point at the edge of the band has no depth and takes none).
    pub share_by_depth: bool,
}

/// History a pair carries from step to step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ShearHistory {
    /// Shear force on A (global), Eq. 2.10.
    pub shear: Vec3,
    /// Whether the Coulomb cap acted this step.
    pub slipped: bool,
}

/// What a law returns for one pair.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PairForce {
    /// Total force on A (B receives the opposite).
    pub force_a: Vec3,
    /// Moment on A about A's centre.
    pub moment_a: Vec3,
    /// Moment on B about B's centre.
    pub moment_b: Vec3,
    /// Fns: the sum of the normal spring forces.
    pub normal_sum: f64,
    /// Largest penetration depth among the points.
    pub max_depth: f64,
    /// Number of points in penetration.
    pub active_points: u32,
}

/// The force the law applied at one contact point: A receives `shear − n·normal` there, B the
/// opposite (n the common plane's normal, A towards B).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointForce {
    /// Normal force (spring and dashpot; 0 where the tension cut acted or the point does not
    /// penetrate).
    pub normal: f64,
    /// Shear force on A (its share of the pair's shear plus the shear dashpot).
    pub shear: Vec3,
}

impl PointForce {
    /// The force on body A at the point.
    pub fn on_a(&self, n: &Vec3) -> Vec3 {
        self.shear - n * self.normal
    }
}

/// A contact force law.
pub trait ContactLaw {
    /// Computes the forces of one pair from its geometry and motion, updating its history.
    fn pair_force(
        &self,
        geom: &ContactGeometry,
        a: &SideMotion,
        b: &SideMotion,
        props: &PairProps,
        k: &LawConstants,
        hist: &mut ShearHistory,
    ) -> PairForce;

    /// The per-point forces behind the last [`ContactLaw::pair_force`] of the pair, from the
    /// same geometry and motion and the history it left (`hist`); they sum to its `force_a`
    /// bit for bit. Outputs take per-point forces from here and nowhere else.
    fn point_forces(
        &self,
        geom: &ContactGeometry,
        a: &SideMotion,
        b: &SideMotion,
        props: &PairProps,
        k: &LawConstants,
        hist: &ShearHistory,
    ) -> Vec<PointForce>;
}

impl ContactLaw for LawKind {
    fn pair_force(
        &self,
        geom: &ContactGeometry,
        a: &SideMotion,
        b: &SideMotion,
        props: &PairProps,
        k: &LawConstants,
        hist: &mut ShearHistory,
    ) -> PairForce {
        let law = Legacy {
            props,
            k,
            variant: self.variant(),
        };
        let mut work = 0.0;
        common_plane_law(geom, a, b, k, hist, &law, &mut work)
    }

    fn point_forces(
        &self,
        geom: &ContactGeometry,
        a: &SideMotion,
        b: &SideMotion,
        props: &PairProps,
        k: &LawConstants,
        hist: &ShearHistory,
    ) -> Vec<PointForce> {
        let law = Legacy {
            props,
            k,
            variant: self.variant(),
        };
        let dsum: f64 = geom
            .points
            .iter()
            .map(|p| -p.overlap)
            .filter(|&d| d > 0.0)
            .sum();
        let mut out = vec![PointForce::default(); geom.points.len()];
        if dsum > 0.0 {
            per_point(geom, a, b, k, hist, dsum, &law, |i, f| out[i] = f);
        }
        out
    }
}

impl LawKind {
    pub(super) fn variant(&self) -> Variant {
        match self {
            LawKind::Bloks3d => Variant::Bloks3d,
            LawKind::Linear => Variant::Linear,
        }
    }
}

/// The dashpot and spring form of a [`LawKind`].
#[derive(Clone, Copy, PartialEq, Debug)]
pub(super) enum Variant {
    Bloks3d,
    Linear,
}

/// The shared structure of both laws (engine.md §4.7):
/// 1. normal spring per point (d = −overlap > 0), Fns = ΣFn;
/// 2. one shear force per pair: the old force loses its component along the new normal, then
///    ΔFs = ks·v_s·DT from B's velocity relative to A at the |overlap|-weighted mean point
///    (Eq. 2.9–2.10), capped at Fns·tan φ (slipped when the cap acts);
/// 3. sharing: Fs/num_points if not slipped (points without penetration still count), else
///    (d_i/Σd)·Fs;
/// 4. dashpots per point from the relative velocity there;
/// 5. tension cut: a final Fn ≤ 0 zeroes the point;
/// 6. A receives Fs_i − Fn_i·n at the point, B the opposite; moments r × F about centres.
///
/// `law` gives the normal spring of a point, the shear stiffness and tan φ: [`Legacy`] for the
/// original's pair table, [`MechLaw`] for a pair with a model extension. Where
/// `L::BOOK_WORK`, `work` receives the frictional work of the step: the Coulomb cap removes
/// the slip (|Fs_trial| − cap)/ks at the force cap, so W = cap·(|Fs_trial| − cap)/ks.
#[inline]
fn common_plane_law<L: PairLaw>(
    geom: &ContactGeometry,
    a: &SideMotion,
    b: &SideMotion,
    k: &LawConstants,
    hist: &mut ShearHistory,
    law: &L,
    work: &mut f64,
) -> PairForce {
    let n = geom.plane.normal;
    let mut out = PairForce::default();
    // Normal springs and the weighted mean point.
    let mut fns = 0.0;
    let mut dsum = 0.0;
    let mut wsum = 0.0;
    let mut mean = Vec3::zeros();
    for p in &geom.points {
        let w = p.overlap.abs();
        wsum += w;
        mean += p.position * w;
        let d = -p.overlap;
        if d > 0.0 {
            fns += law.spring(d);
            dsum += d;
            out.active_points += 1;
            if d > out.max_depth {
                out.max_depth = d;
            }
        }
    }
    out.normal_sum = fns;
    if out.active_points == 0 {
        // Not touching: the shear history is released.
        hist.shear = Vec3::zeros();
        hist.slipped = false;
        return out;
    }
    let mean = if wsum > 0.0 {
        mean / wsum
    } else {
        geom.points[0].position
    };
    // Shear (one per pair).
    let mut fs = hist.shear - n * n.dot(&hist.shear);
    let vrel = b.at(&mean) - a.at(&mean);
    let vs = vrel - n * n.dot(&vrel);
    let ks = law.ks();
    fs += vs * (ks * k.dt);
    let cap = fns * law.tan_phi();
    let mag = fs.norm();
    hist.slipped = false;
    if mag > cap {
        if L::BOOK_WORK && ks > 0.0 {
            *work = cap * (mag - cap) / ks;
        }
        fs *= if mag > 0.0 { cap / mag } else { 0.0 };
        hist.slipped = true;
    }
    hist.shear = fs;
    let mut fa = Vec3::zeros();
    let mut ma = Vec3::zeros();
    let mut mb = Vec3::zeros();
    per_point(geom, a, b, k, hist, dsum, law, |i, pf| {
        let p = &geom.points[i];
        let f = pf.on_a(&n);
        fa += f;
        ma += (p.position - a.centre).cross(&f);
        mb -= (p.position - b.centre).cross(&f);
    });
    out.force_a = fa;
    out.moment_a = ma;
    out.moment_b = mb;
    out
}

/// Steps 3–5 of [`common_plane_law`] for each penetrating point: its share of the pair's shear
/// `hist.shear`, the dashpots, the tension cut. Calls `sink(index, force)` for every point that
/// carries a force, in point order. `dsum` is Σd over the penetrating points.
#[allow(clippy::too_many_arguments)]
#[inline]
fn per_point<L: PairLaw>(
    geom: &ContactGeometry,
    a: &SideMotion,
    b: &SideMotion,
    k: &LawConstants,
    hist: &ShearHistory,
    dsum: f64,
    law: &L,
    mut sink: impl FnMut(usize, PointForce),
) {
    let n = geom.plane.normal;
    let npts = geom.points.len();
    let fs = hist.shear;
    for (i, p) in geom.points.iter().enumerate() {
        let d = -p.overlap;
        if d <= 0.0 {
            continue;
        }
        let mut fn_i = law.spring(d);
        let mut fs_i = if hist.slipped || k.share_by_depth {
            fs * (d / dsum)
        } else {
            fs / npts as f64
        };
        let v = b.at(&p.position) - a.at(&p.position);
        let vn = v.dot(&n);
        let vt = v - n * vn;
        match law.variant() {
            Variant::Bloks3d => {
                let dn = (k.aa3 * vn).clamp(-0.9 * fn_i, 0.9 * fn_i);
                fn_i -= dn;
                let fsm = fs_i.norm();
                let lim = if hist.slipped { 0.01 } else { 0.9 } * fsm;
                let ds = vt * k.aa4;
                let dm = ds.norm();
                fs_i += if dm > lim { ds * (lim / dm) } else { ds };
            }
            Variant::Linear => {
                fn_i -= k.aa3 * vn;
                fs_i += vt * k.aa4;
            }
        }
        if fn_i <= 0.0 {
            continue;
        }
        sink(
            i,
            PointForce {
                normal: fn_i,
                shear: fs_i,
            },
        );
    }
}

/// Normal spring force at one point: kn·d + K1·d^POWER2 (original) or kn·d (Eq. 2.8).
#[inline]
fn normal_spring(d: f64, props: &PairProps, k: &LawConstants, variant: Variant) -> f64 {
    match variant {
        Variant::Bloks3d => props.kn * d + props.k1 * pow_power2(d, k.power2),
        Variant::Linear => props.kn * d,
    }
}

/// d^POWER2, with POWER2 = 1 (the decks' usual value) as d itself: the value libm's `pow`
/// returns for an exponent of one, without the call.
#[inline]
fn pow_power2(d: f64, power2: f64) -> f64 {
    if power2 == 1.0 { d } else { d.powf(power2) }
}

/// What [`common_plane_law`] asks of a pair's law: the normal spring force of a point at depth
/// d, the shear stiffness, the friction coefficient and the dashpot form.
pub(super) trait PairLaw {
    /// Whether the law wants the frictional work of the step.
    const BOOK_WORK: bool;
    /// Normal spring force at a point of depth d > 0.
    fn spring(&self, d: f64) -> f64;
    /// Shear stiffness of the increment ΔFs = ks·v_s·DT.
    fn ks(&self) -> f64;
    /// tan φ of the Coulomb cap.
    fn tan_phi(&self) -> f64;
    /// The dashpot form.
    fn variant(&self) -> Variant;
}

/// The law of the pair table (engine.md §4.7): every pair of a legacy deck.
pub(super) struct Legacy<'a> {
    props: &'a PairProps,
    k: &'a LawConstants,
    variant: Variant,
}

impl PairLaw for Legacy<'_> {
    const BOOK_WORK: bool = false;
    #[inline]
    fn spring(&self, d: f64) -> f64 {
        normal_spring(d, self.props, self.k, self.variant)
    }
    #[inline]
    fn ks(&self) -> f64 {
        self.props.ks
    }
    #[inline]
    fn tan_phi(&self) -> f64 {
        self.props.tan_phi
    }
    #[inline]
    fn variant(&self) -> Variant {
        self.variant
    }
}

/// What a pair with a model extension needs beyond its [`PairProps`] (docs/mechanisms.md).
#[derive(Clone, Copy, Debug)]
pub struct MechInput {
    /// The pair's mechanisms.
    pub mech: PairMech,
    /// E* of the two materials (HRTZ).
    pub e_star: f64,
    /// G* of the two materials (HRTZ).
    pub g_star: f64,
    /// R* (m) of the pair (HRTZ): the record's radius, or half the smaller block's size.
    pub r_star: f64,
    /// W: frictional work booked to the two surfaces so far (J) (WEAR).
    pub wear_work: f64,
}

/// The normal spring of a pair with a model extension.
#[derive(Clone, Copy, Debug)]
enum MechNormal {
    /// The pair table's spring (engine.md §4.7).
    Table { kn: f64, k1: f64, power2: f64 },
    /// HRTZ: the pair carries Fn = (4/3)·E*·√R*·d_max^(3/2) (Hertz 1882), shared among the
    /// penetrating points by d_i/Σd.
    Hertz { fn_pair: f64, dsum: f64 },
    /// PLST (Walton & Braun 1986): min(kn·d, k_u·(d − δp)), never negative.
    Plastic { kn: f64, ku: f64, dp: f64 },
}

/// The law of a pair with a model extension (HRTZ, WEAR, PLST).
pub(super) struct MechLaw {
    normal: MechNormal,
    ks: f64,
    tan_phi: f64,
    variant: Variant,
}

impl PairLaw for MechLaw {
    const BOOK_WORK: bool = true;
    #[inline]
    fn spring(&self, d: f64) -> f64 {
        match self.normal {
            MechNormal::Table { kn, k1, power2 } => match self.variant {
                Variant::Bloks3d => kn * d + k1 * pow_power2(d, power2),
                Variant::Linear => kn * d,
            },
            MechNormal::Hertz { fn_pair, dsum } => fn_pair * (d / dsum),
            MechNormal::Plastic { kn, ku, dp } => (kn * d).min(ku * (d - dp)).max(0.0),
        }
    }
    fn ks(&self) -> f64 {
        self.ks
    }
    fn tan_phi(&self) -> f64 {
        self.tan_phi
    }
    fn variant(&self) -> Variant {
        self.variant
    }
}

/// E* of Hertz theory: 1/E* = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂ (Johnson 1985, Eq. 4.22).
pub fn e_star(m1: &Material, m2: &Material) -> f64 {
    1.0 / ((1.0 - m1.nu * m1.nu) / m1.e + (1.0 - m2.nu * m2.nu) / m2.e)
}

/// G* of Mindlin's tangential stiffness: 1/G* = (2 − ν₁)/G₁ + (2 − ν₂)/G₂, G = E/(2(1 + ν)).
pub fn g_star(m1: &Material, m2: &Material) -> f64 {
    let g = |m: &Material| m.e / (2.0 * (1.0 + m.nu));
    1.0 / ((2.0 - m1.nu) / g(m1) + (2.0 - m2.nu) / g(m2))
}

/// Why a material cannot take part in a Hertz contact (it needs 0 < E < ∞ and −1 < ν ≤ 0.5),
/// or `None`.
pub fn hertz_material_problem(m: &Material) -> Option<String> {
    if !(m.e > 0.0 && m.e.is_finite()) {
        Some(format!("Young's modulus E must be positive, found {}", m.e))
    } else if !(m.nu > -1.0 && m.nu <= 0.5) {
        Some(format!(
            "Poisson's ratio must be in (−1, 0.5], found {}",
            m.nu
        ))
    } else {
        None
    }
}

/// Largest depth and Σd over the penetrating points.
fn depths(geom: &ContactGeometry) -> (f64, f64) {
    let (mut dmax, mut dsum) = (0.0f64, 0.0);
    for p in &geom.points {
        let d = -p.overlap;
        if d > 0.0 {
            dsum += d;
            dmax = dmax.max(d);
        }
    }
    (dmax, dsum)
}

/// Hertz's normal force of a sphere-equivalent contact: Fn = (4/3)·E*·√R*·d^(3/2)
/// (Hertz 1882; Johnson 1985, Eq. 4.23).
#[inline]
pub fn hertz_force(e_star: f64, r_star: f64, d: f64) -> f64 {
    4.0 / 3.0 * e_star * r_star.sqrt() * d * d.sqrt()
}

/// Mindlin's tangential stiffness kt = 8·G*·√(R*·d) (Mindlin 1949; a = √(R*·d)).
#[inline]
pub fn mindlin_stiffness(g_star: f64, r_star: f64, d: f64) -> f64 {
    8.0 * g_star * (r_star * d).sqrt()
}

/// The friction of a worn pair: tan φ(W) = r + (tan φ₀ − r)·e^(−W/w0) (docs/mechanisms.md).
#[inline]
pub fn worn_tan_phi(tan_phi0: f64, wear: &Wear, w: f64) -> f64 {
    wear.tan_phi_r + (tan_phi0 - wear.tan_phi_r) * (-w / wear.w0).exp()
}

/// The law of a pair with mechanisms, with the plastic overlap `dp` it uses.
fn mech_law(
    law: LawKind,
    props: &PairProps,
    k: &LawConstants,
    mi: &MechInput,
    geom: &ContactGeometry,
    dp: f64,
) -> MechLaw {
    let (dmax, dsum) = depths(geom);
    let mut ks = props.ks;
    let normal = if mi.mech.hertz.is_some() {
        if dmax > 0.0 {
            ks = mindlin_stiffness(mi.g_star, mi.r_star, dmax);
        }
        MechNormal::Hertz {
            fn_pair: hertz_force(mi.e_star, mi.r_star, dmax),
            dsum,
        }
    } else if let Some(p) = mi.mech.plastic {
        MechNormal::Plastic {
            kn: props.kn,
            ku: props.kn * p.k_ratio,
            dp,
        }
    } else {
        MechNormal::Table {
            kn: props.kn,
            k1: props.k1,
            power2: k.power2,
        }
    };
    let tan_phi = match &mi.mech.wear {
        Some(w) => worn_tan_phi(props.tan_phi, w, mi.wear_work),
        None => props.tan_phi,
    };
    MechLaw {
        normal,
        ks,
        tan_phi,
        variant: law.variant(),
    }
}

/// The plastic overlap after this step's geometry: δp = max(δp_old, d_max·(1 − 1/k_ratio))
/// (Walton & Braun 1986: unloading from d_max along k_u = k_ratio·kn reaches zero force at
/// d_max − kn·d_max/k_u).
fn plastic_overlap(mi: &MechInput, geom: &ContactGeometry, old: f64) -> f64 {
    match mi.mech.plastic {
        Some(p) => {
            let (dmax, _) = depths(geom);
            old.max(dmax * (1.0 - 1.0 / p.k_ratio))
        }
        None => old,
    }
}

/// [`ContactLaw::pair_force`] of a pair with model extensions (docs/mechanisms.md): the same
/// common-plane structure with the HRTZ or PLST spring, Mindlin's shear stiffness for HRTZ and
/// the worn friction for WEAR. Updates the pair's plastic overlap and books the step's
/// frictional work (WEAR pairs) and plastic work (PLST pairs, Fns·Δδp) into `st`.
#[allow(clippy::too_many_arguments)]
pub fn mech_pair_force(
    law: LawKind,
    geom: &ContactGeometry,
    a: &SideMotion,
    b: &SideMotion,
    props: &PairProps,
    mi: &MechInput,
    k: &LawConstants,
    hist: &mut ShearHistory,
    st: &mut SlotMech,
) -> PairForce {
    let dp_old = st.plastic;
    let dp = plastic_overlap(mi, geom, dp_old);
    let ml = mech_law(law, props, k, mi, geom, dp);
    let mut work = 0.0;
    let f = common_plane_law(geom, a, b, k, hist, &ml, &mut work);
    st.plastic = dp;
    st.plastic_work = f.normal_sum * (dp - dp_old);
    st.friction_work = if mi.mech.wear.is_some() { work } else { 0.0 };
    f
}

/// [`ContactLaw::point_forces`] of a pair with model extensions, from the state the last
/// [`mech_pair_force`] left.
#[allow(clippy::too_many_arguments)]
pub fn mech_point_forces(
    law: LawKind,
    geom: &ContactGeometry,
    a: &SideMotion,
    b: &SideMotion,
    props: &PairProps,
    mi: &MechInput,
    k: &LawConstants,
    hist: &ShearHistory,
    st: &SlotMech,
) -> Vec<PointForce> {
    let ml = mech_law(law, props, k, mi, geom, st.plastic);
    let (_, dsum) = depths(geom);
    let mut out = vec![PointForce::default(); geom.points.len()];
    if dsum > 0.0 {
        per_point(geom, a, b, k, hist, dsum, &ml, |i, f| out[i] = f);
    }
    out
}

/// VOLC (engine.md §4.6): the spring energy of a pair's one point at depth d, U(d), times this
/// factor h/d is the work its force has done, with h = −gap the penetration. While the overlap
/// keeps its shape (a corner, an edge or a face going in), d = c·h with c fixed (1, 1.5, 3),
/// so ∫ kn·c·h dh = ½·kn·d·h = U(d)·h/d, and likewise for the K1 term. 1 where d or h is 0.
pub fn volume_energy_factor(geom: &ContactGeometry) -> f64 {
    let h = -geom.gap;
    match geom.points.first() {
        Some(p) if p.overlap < 0.0 && h > 0.0 => h / -p.overlap,
        _ => 1.0,
    }
}

/// Elastic energy stored in a pair with model extensions: HRTZ (8/15)·E*·√R*·d^(5/2) =
/// (2/5)·Fn·d_max; PLST the recoverable Σ F_i²/(2·k_u) of each point; otherwise the table
/// spring's ½kn·d² (+ K1·d^(p+1)/(p+1) for the original law).
pub fn mech_stored_energy(
    law: LawKind,
    geom: &ContactGeometry,
    props: &PairProps,
    mi: &MechInput,
    k: &LawConstants,
    st: &SlotMech,
) -> f64 {
    let ml = mech_law(law, props, k, mi, geom, st.plastic);
    let (dmax, _) = depths(geom);
    match ml.normal {
        MechNormal::Hertz { fn_pair, .. } => 0.4 * fn_pair * dmax,
        MechNormal::Plastic { ku, .. } => geom
            .points
            .iter()
            .map(|p| -p.overlap)
            .filter(|&d| d > 0.0)
            .map(|d| {
                let f = ml.spring(d);
                0.5 * f * f / ku
            })
            .sum(),
        MechNormal::Table { kn, k1, power2 } => geom
            .points
            .iter()
            .map(|p| -p.overlap)
            .filter(|&d| d > 0.0)
            .map(|d| {
                0.5 * kn * d * d
                    + if law == LawKind::Bloks3d {
                        k1 * d.powf(power2 + 1.0) / (power2 + 1.0)
                    } else {
                        0.0
                    }
            })
            .sum(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{CommonPlane, ContactPoint};

    fn geom(overlaps: &[f64]) -> ContactGeometry {
        let mut points = crate::contact::ContactPoints::new();
        for (i, &o) in overlaps.iter().enumerate() {
            points.push(ContactPoint {
                position: Vec3::new(i as f64, 0.0, 0.0),
                overlap: o,
            });
        }
        ContactGeometry {
            plane: CommonPlane {
                normal: -Vec3::z(),
                point: Vec3::zeros(),
            },
            gap: overlaps.iter().cloned().fold(0.0, f64::min),
            points,
        }
    }
    fn still(c: Vec3) -> SideMotion {
        SideMotion {
            centre: c,
            velocity: Vec3::zeros(),
            angular_velocity: Vec3::zeros(),
        }
    }
    const K: LawConstants = LawConstants {
        dt: 1e-3,
        aa3: 0.0,
        aa4: 0.0,
        power2: 1.5,
        share_by_depth: false,
    };
    const P: PairProps = PairProps {
        kn: 1e6,
        ks: 5e5,
        tan_phi: 0.5,
        k1: 2e6,
    };

    #[test]
    fn normal_force_is_kn_d_plus_k1_d_power2() {
        // engine.md §4.7: Fn = kn·d + K1·d^POWER2 per point, pushing A away from B (−n).
        let g = geom(&[-1e-3, -4e-3, 2e-3]);
        let mut h = ShearHistory::default();
        let f =
            LawKind::Bloks3d.pair_force(&g, &still(Vec3::z()), &still(-Vec3::z()), &P, &K, &mut h);
        let want = 1e6 * 5e-3 + 2e6 * (1e-3f64.powf(1.5) + 4e-3f64.powf(1.5));
        assert!((f.normal_sum - want).abs() < 1e-9);
        assert!((f.force_a.z - want).abs() < 1e-9);
        assert_eq!(f.active_points, 2);
        let f =
            LawKind::Linear.pair_force(&g, &still(Vec3::z()), &still(-Vec3::z()), &P, &K, &mut h);
        assert!((f.force_a.z - 5e3).abs() < 1e-9);
    }

    #[test]
    fn shear_is_capped_and_shared_by_depth_when_slipping() {
        // engine.md §4.7: |Fs| ≤ Fns·tanφ; slipped shares (d_i/Σd)·Fs.
        let g = geom(&[-1e-3, -3e-3]);
        let mut h = ShearHistory {
            shear: Vec3::new(1e9, 0.0, 7.0),
            slipped: false,
        };
        let f =
            LawKind::Linear.pair_force(&g, &still(Vec3::z()), &still(-Vec3::z()), &P, &K, &mut h);
        assert!(h.slipped);
        assert_eq!(h.shear.z, 0.0, "normal component stripped");
        assert!((h.shear.x - 4e3 * 0.5).abs() < 1e-9);
        assert!((f.force_a.x - 2e3).abs() < 1e-9);
        // Moment about A's centre (0,0,1): points at x = 0 and 1 carry 1/4 and 3/4 of the shear
        // and 1e3, 3e3 of normal force: M_y = Σ (r_z F_x − r_x F_z) = −500 − 1500 − 3000.
        let my_expected = -5000.0;
        assert!(
            (f.moment_a.y - my_expected).abs() < 1e-6,
            "{:?}",
            f.moment_a
        );
    }

    #[test]
    fn shear_increment_follows_relative_velocity() {
        // Eq. 2.9: ΔFs = ks·v_s·Δt with v_s the tangential velocity of B relative to A.
        let g = geom(&[-1e-3, -1e-3]);
        let mut h = ShearHistory::default();
        let mut b = still(-Vec3::z());
        b.velocity = Vec3::new(0.01, 0.0, 0.0);
        let f = LawKind::Linear.pair_force(&g, &still(Vec3::z()), &b, &P, &K, &mut h);
        assert!(!h.slipped);
        assert!((h.shear.x - 5e5 * 0.01 * 1e-3).abs() < 1e-12);
        assert!((f.force_a.x - 5.0).abs() < 1e-12);
    }

    /// Issue 12 point 3: the per-point forces outputs read come from the law itself, so they sum
    /// to the force the engine applied, bit for bit, for every law — with dashpots acting
    /// (capped and uncapped), a slipping and a sticking pair, and a point out of contact.
    #[test]
    fn point_forces_sum_to_the_pair_force_for_every_law() {
        let k = LawConstants {
            dt: 1e-4,
            aa3: 3e3,
            aa4: 2e3,
            power2: 1.5,
            share_by_depth: false,
        };
        let a = SideMotion {
            centre: Vec3::new(0.2, -0.1, 1.0),
            velocity: Vec3::new(0.3, -0.2, -0.05),
            angular_velocity: Vec3::new(0.5, 1.0, -2.0),
        };
        let b = SideMotion {
            centre: Vec3::new(-0.1, 0.2, -1.0),
            velocity: Vec3::new(-0.1, 0.4, 0.02),
            angular_velocity: Vec3::new(-1.5, 0.2, 0.7),
        };
        for law in [LawKind::Bloks3d, LawKind::Linear] {
            for start in [Vec3::zeros(), Vec3::new(1e9, -3e8, 0.0)] {
                let g = geom(&[-1e-3, -4e-3, 2e-3, -2.5e-3]);
                let mut h = ShearHistory {
                    shear: start,
                    slipped: false,
                };
                let f = law.pair_force(&g, &a, &b, &P, &k, &mut h);
                let pts = law.point_forces(&g, &a, &b, &P, &k, &h);
                assert_eq!(pts.len(), g.points.len());
                assert_eq!(pts[2], PointForce::default(), "no penetration, no force");
                let n = g.plane.normal;
                let mut sum = Vec3::zeros();
                for p in &pts {
                    if p.normal > 0.0 {
                        sum += p.on_a(&n);
                    }
                }
                assert_eq!(sum, f.force_a, "{law:?}, slipped {}", h.slipped);
                assert!(f.force_a.norm() > 0.0);
            }
        }
    }

    /// engine.md §4.7 sharing: a stuck pair (no slip, no dashpots) with points at depths 1, 3 mm
    /// and one point just out of contact. The original's rule gives each penetrating point
    /// Fs / 3 (the point out of contact counts), so 2/3 of the stored shear acts; with CPTD
    /// (`share_by_depth`) the points take Fs·d_i/Σd, 1/4 and 3/4, and all of it acts.
    #[test]
    fn stuck_shear_is_shared_equally_or_by_depth() {
        let start = Vec3::new(6.0, 0.0, 0.0);
        let (a, b) = (still(Vec3::z()), still(-Vec3::z()));
        for by_depth in [false, true] {
            let k = LawConstants {
                dt: 1e-4,
                aa3: 0.0,
                aa4: 0.0,
                power2: 1.5,
                share_by_depth: by_depth,
            };
            let g = geom(&[-1e-3, -3e-3, 1e-9]);
            let mut h = ShearHistory {
                shear: start,
                slipped: false,
            };
            let f = LawKind::Linear.pair_force(&g, &a, &b, &P, &k, &mut h);
            assert!(!h.slipped);
            let pts = LawKind::Linear.point_forces(&g, &a, &b, &P, &k, &h);
            let sx: Vec<f64> = pts.iter().map(|p| p.shear.x).collect();
            let want = if by_depth {
                [1.5, 4.5, 0.0]
            } else {
                [2.0, 2.0, 0.0]
            };
            for (got, w) in sx.iter().zip(want) {
                assert!((got - w).abs() < 1e-12, "by depth {by_depth}: {sx:?}");
            }
            let applied: f64 = want.iter().sum();
            assert!((f.force_a.x - applied).abs() < 1e-9, "{:?}", f.force_a);
        }
    }

    /// The per-point forces of a pair with mechanisms sum to its force bit for bit, as for the
    /// table's law (HRTZ shares the pair's force by d_i/Σd; PLST per point).
    #[test]
    fn e_star_and_g_star_of_equal_materials() {
        // 1/E* = 2(1 − ν²)/E; 1/G* = 2(2 − ν)/G.
        let m = Material {
            e: 1e9,
            nu: 0.25,
            density: 1.0,
        };
        assert!((e_star(&m, &m) - 1e9 / (2.0 * (1.0 - 0.0625))).abs() < 1e-3);
        let g = 1e9 / 2.5;
        assert!((g_star(&m, &m) - g / (2.0 * 1.75)).abs() < 1e-3);
    }

    #[test]
    fn mech_point_forces_sum_to_the_pair_force() {
        use crate::engine::mech::{Hertz, PairMech, Plastic, SlotMech, Wear};
        let k = LawConstants {
            dt: 1e-4,
            aa3: 3e3,
            aa4: 2e3,
            power2: 1.5,
            share_by_depth: false,
        };
        let (a, b) = (still(Vec3::z()), still(-Vec3::z()));
        let mut bv = b;
        bv.velocity = Vec3::new(0.3, -0.1, 0.02);
        let mechs = [
            PairMech {
                hertz: Some(Hertz { radius: 0.1 }),
                wear: Some(Wear {
                    tan_phi_r: 0.2,
                    w0: 1.0,
                }),
                plastic: None,
            },
            PairMech {
                plastic: Some(Plastic { k_ratio: 3.0 }),
                ..Default::default()
            },
        ];
        for law in [LawKind::Bloks3d, LawKind::Linear] {
            for mech in mechs {
                let mi = MechInput {
                    mech,
                    e_star: 5e8,
                    g_star: 2e8,
                    r_star: 0.1,
                    wear_work: 0.5,
                };
                let g = geom(&[-1e-3, -4e-3, 2e-3, -2.5e-3]);
                let mut h = ShearHistory::default();
                let mut st = SlotMech::default();
                let f = mech_pair_force(law, &g, &a, &bv, &P, &mi, &k, &mut h, &mut st);
                let pts = mech_point_forces(law, &g, &a, &bv, &P, &mi, &k, &h, &st);
                let mut sum = Vec3::zeros();
                for p in &pts {
                    if p.normal > 0.0 {
                        sum += p.on_a(&g.plane.normal);
                    }
                }
                assert_eq!(sum, f.force_a, "{law:?} {mech:?}");
                if mech.hertz.is_some() {
                    // Eq.: Fn = (4/3)E*√R* d_max^(3/2), shared by d_i/Σd.
                    let want = hertz_force(5e8, 0.1, 4e-3);
                    assert!((f.normal_sum - want).abs() < 1e-9 * want);
                } else {
                    assert_eq!(st.plastic, 4e-3 * (1.0 - 1.0 / 3.0));
                }
            }
        }
    }
}

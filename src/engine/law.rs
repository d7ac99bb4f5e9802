//! Contact force laws behind one trait (facts §4.7; thesis Eq. 2.7–2.10). The law turns a pair's
//! geometry (common plane, points), the bodies' velocities and the pair's history (shear force)
//! into the force and moments on both bodies. Detection and integration do not know which law
//! runs, so later physics (other stiffness laws, breakage, wear) plugs in here.

use super::params::{LawKind, PairProps};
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

/// Constants a law may use (facts §4.1).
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
        common_plane_law(geom, a, b, props, k, hist, self.variant())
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
        let variant = self.variant();
        let dsum: f64 = geom
            .points
            .iter()
            .map(|p| -p.overlap)
            .filter(|&d| d > 0.0)
            .sum();
        let mut out = vec![PointForce::default(); geom.points.len()];
        if dsum > 0.0 {
            per_point(geom, a, b, props, k, hist, dsum, variant, |i, f| out[i] = f);
        }
        out
    }
}

impl LawKind {
    fn variant(&self) -> Variant {
        match self {
            LawKind::Bloks3d => Variant::Bloks3d,
            LawKind::Linear => Variant::Linear,
        }
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Variant {
    Bloks3d,
    Linear,
}

/// The shared structure of both laws (facts §4.7):
/// 1. normal spring per point (d = −overlap > 0), Fns = ΣFn;
/// 2. one shear force per pair: the old force loses its component along the new normal, then
///    ΔFs = ks·v_s·DT from B's velocity relative to A at the |overlap|-weighted mean point
///    (Eq. 2.9–2.10), capped at Fns·tan φ (slipped when the cap acts);
/// 3. sharing: Fs/num_points if not slipped (points without penetration still count), else
///    (d_i/Σd)·Fs;
/// 4. dashpots per point from the relative velocity there;
/// 5. tension cut: a final Fn ≤ 0 zeroes the point;
/// 6. A receives Fs_i − Fn_i·n at the point, B the opposite; moments r × F about centres.
fn common_plane_law(
    geom: &ContactGeometry,
    a: &SideMotion,
    b: &SideMotion,
    props: &PairProps,
    k: &LawConstants,
    hist: &mut ShearHistory,
    variant: Variant,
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
            fns += normal_spring(d, props, k, variant);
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
    fs += vs * (props.ks * k.dt);
    let cap = fns * props.tan_phi;
    let mag = fs.norm();
    hist.slipped = false;
    if mag > cap {
        fs *= if mag > 0.0 { cap / mag } else { 0.0 };
        hist.slipped = true;
    }
    hist.shear = fs;
    let mut fa = Vec3::zeros();
    let mut ma = Vec3::zeros();
    let mut mb = Vec3::zeros();
    per_point(geom, a, b, props, k, hist, dsum, variant, |i, pf| {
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
fn per_point(
    geom: &ContactGeometry,
    a: &SideMotion,
    b: &SideMotion,
    props: &PairProps,
    k: &LawConstants,
    hist: &ShearHistory,
    dsum: f64,
    variant: Variant,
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
        let mut fn_i = normal_spring(d, props, k, variant);
        let mut fs_i = if hist.slipped {
            fs * (d / dsum)
        } else {
            fs / npts as f64
        };
        let v = b.at(&p.position) - a.at(&p.position);
        let vn = v.dot(&n);
        let vt = v - n * vn;
        match variant {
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
        Variant::Bloks3d => props.kn * d + props.k1 * d.powf(k.power2),
        Variant::Linear => props.kn * d,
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
    };
    const P: PairProps = PairProps {
        kn: 1e6,
        ks: 5e5,
        tan_phi: 0.5,
        k1: 2e6,
    };

    #[test]
    fn normal_force_is_kn_d_plus_k1_d_power2() {
        // facts §4.7: Fn = kn·d + K1·d^POWER2 per point, pushing A away from B (−n).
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
        // facts §4.7: |Fs| ≤ Fns·tanφ; slipped shares (d_i/Σd)·Fs.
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
}

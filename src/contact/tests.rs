//! Unit tests of the common-plane detection on shapes with known answers (cubes, an octahedron):
//! gaps and normals follow from elementary geometry; contact points from engine.md §4.6.

use super::*;
use crate::geom::{Mat3, Polyhedron, hull::convex_hull};
use nalgebra::Rotation3;

const TOL: f64 = 1e-3;

fn params() -> DetectParams {
    DetectParams::new(TOL, 0.05)
}

fn cube() -> Polyhedron {
    Polyhedron::cuboid(1.0, 1.0, 1.0).expect("cube hull")
}

fn octahedron(r: f64) -> Polyhedron {
    let pts = vec![
        Vec3::new(r, 0.0, 0.0),
        Vec3::new(-r, 0.0, 0.0),
        Vec3::new(0.0, r, 0.0),
        Vec3::new(0.0, -r, 0.0),
        Vec3::new(0.0, 0.0, r),
        Vec3::new(0.0, 0.0, -r),
    ];
    convex_hull(&pts).expect("octahedron hull")
}

/// Global corners of `p` rotated by `r` then moved to `t`.
fn pose(p: &Polyhedron, r: &Mat3, t: Vec3) -> Vec<Vec3> {
    p.corners.iter().map(|c| r * c + t).collect()
}

fn block<'a>(p: &'a Polyhedron, corners: &'a [Vec3], t: Vec3) -> PosedBlock<'a> {
    let radius = corners.iter().map(|c| (c - t).norm()).fold(0.0, f64::max);
    PosedBlock::new(p, corners, t, radius)
}

fn rot(axis: Vec3, angle: f64) -> Mat3 {
    *Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle).matrix()
}

/// Face–face, apart: two unit cubes 1 + g apart along x; gap = g, n = +x (elementary).
#[test]
fn separated_cubes_gap_is_distance() {
    let c = cube();
    let id = Mat3::identity();
    for method in [CpMethod::Slm, CpMethod::Fcp] {
        for g in [0.5 * TOL, 2.0 * TOL, 10.0 * TOL] {
            let ca = pose(&c, &id, Vec3::zeros());
            let tb = Vec3::new(1.0 + g, 0.2, -0.1);
            let cb = pose(&c, &id, tb);
            let (a, b) = (block(&c, &ca, Vec3::zeros()), block(&c, &cb, tb));
            let mut p = params();
            p.method = method;
            let o = detect_pair(&a, &b, None, &p);
            assert!(
                (o.geometry.gap - g).abs() < 1e-12,
                "{method:?} gap {}",
                o.geometry.gap
            );
            assert!((o.geometry.plane.normal - Vec3::x()).norm() < 1e-9);
            // The plane bisects: it sits at x = 0.5 + g/2.
            assert!((o.geometry.plane.point.x - (0.5 + 0.5 * g)).abs() < 1e-12);
            let want = if g < 3.0 * TOL {
                ContactState::Potential
            } else {
                ContactState::None
            };
            assert_eq!(o.state, want);
            assert!(o.geometry.points.is_empty());
        }
    }
}

/// Face–face overlap δ with a lateral offset: gap = −δ; four points at the corners of the
/// overlapping rectangle, each with overlap −δ (engine.md §4.6, face–face clipping).
#[test]
fn overlapping_cubes_face_face_four_points() {
    let c = cube();
    let id = Mat3::identity();
    let delta = 0.4 * TOL;
    let ca = pose(&c, &id, Vec3::zeros());
    let tb = Vec3::new(1.0 - delta, 0.3, -0.2);
    let cb = pose(&c, &id, tb);
    let (a, b) = (block(&c, &ca, Vec3::zeros()), block(&c, &cb, tb));
    for method in [CpMethod::Slm, CpMethod::Fcp] {
        let mut p = params();
        p.method = method;
        let o = detect_pair(&a, &b, None, &p);
        assert_eq!(o.state, ContactState::Real, "{method:?}");
        assert!((o.geometry.gap + delta).abs() < 1e-12, "{}", o.geometry.gap);
        assert!((o.geometry.plane.normal - Vec3::x()).norm() < 1e-9);
        assert_eq!(o.history.kind_a, FeatureKind::Face);
        assert_eq!(o.history.kind_b, FeatureKind::Face);
        let pts = &o.geometry.points;
        assert_eq!(pts.len(), 4, "{pts:?}");
        let mut ys: Vec<f64> = pts.iter().map(|q| q.position.y).collect();
        let mut zs: Vec<f64> = pts.iter().map(|q| q.position.z).collect();
        ys.sort_by(f64::total_cmp);
        zs.sort_by(f64::total_cmp);
        // Overlap rectangle: y ∈ [−0.2, 0.5], z ∈ [−0.5, 0.3].
        assert!((ys[0] + 0.2).abs() < 1e-12 && (ys[3] - 0.5).abs() < 1e-12);
        assert!((zs[0] + 0.5).abs() < 1e-12 && (zs[3] - 0.3).abs() < 1e-12);
        for q in pts.iter() {
            assert!((q.overlap + delta).abs() < 1e-12);
            assert!((q.position.x - (0.5 - 0.5 * delta)).abs() < 1e-12);
        }
    }
}

/// Corner–face: an octahedron's lower corner 0.3·TOLCTC into a cube's top face gives one point
/// below the corner with overlap −δ (engine.md §4.6 corner–face).
#[test]
fn corner_face_one_point() {
    let (c, o8) = (cube(), octahedron(0.5));
    let id = Mat3::identity();
    let delta = 0.3 * TOL;
    let ca = pose(&c, &id, Vec3::zeros());
    let tb = Vec3::new(0.1, -0.15, 1.0 - delta);
    let cb = pose(&o8, &id, tb);
    let (a, b) = (block(&c, &ca, Vec3::zeros()), block(&o8, &cb, tb));
    for method in [CpMethod::Slm, CpMethod::Fcp] {
        let mut p = params();
        p.method = method;
        let o = detect_pair(&a, &b, None, &p);
        assert_eq!(o.state, ContactState::Real);
        assert!((o.geometry.gap + delta).abs() < 1e-12, "{}", o.geometry.gap);
        assert!((o.geometry.plane.normal - Vec3::z()).norm() < 1e-9);
        assert_eq!(
            (o.history.kind_a, o.history.kind_b),
            (FeatureKind::Face, FeatureKind::Corner)
        );
        let pts = &o.geometry.points;
        assert_eq!(pts.len(), 1);
        assert!((pts[0].position - Vec3::new(0.1, -0.15, 0.5 - 0.5 * delta)).norm() < 1e-12);
        assert!((pts[0].overlap + delta).abs() < 1e-12);
    }
}

/// Edge–face: a cube turned 45° about x rests an edge on a cube's top face, overlap δ: two
/// points at the ends of the edge's part over the face (engine.md §4.6 edge–face, 1–2 points).
#[test]
fn edge_face_two_points() {
    let c = cube();
    let delta = 0.5 * TOL;
    let ca = pose(&c, &Mat3::identity(), Vec3::zeros());
    let h = 0.5 * 2f64.sqrt();
    // B shifted by 0.7 in x: its edge spans x ∈ [0.2, 1.2], so the face clips it at x = 0.5.
    let tb = Vec3::new(0.7, 0.1, 0.5 + h - delta);
    let cb = pose(&c, &rot(Vec3::x(), std::f64::consts::FRAC_PI_4), tb);
    let (a, b) = (block(&c, &ca, Vec3::zeros()), block(&c, &cb, tb));
    let o = detect_pair(&a, &b, None, &params());
    assert_eq!(o.state, ContactState::Real);
    assert!((o.geometry.gap + delta).abs() < 1e-9, "{}", o.geometry.gap);
    assert_eq!(
        (o.history.kind_a, o.history.kind_b),
        (FeatureKind::Face, FeatureKind::Edge)
    );
    let mut xs: Vec<f64> = o.geometry.points.iter().map(|q| q.position.x).collect();
    xs.sort_by(f64::total_cmp);
    assert_eq!(xs.len(), 2, "{:?}", o.geometry.points);
    assert!((xs[0] - 0.2).abs() < 1e-9 && (xs[1] - 0.5).abs() < 1e-9);
    for q in o.geometry.points.iter() {
        assert!((q.overlap + delta).abs() < 1e-9);
        assert!((q.position.y - 0.1).abs() < 1e-9);
    }
}

/// Edge–edge: crossed edges (A's ridge along x, B's along y) give one point at the crossing
/// with overlap −δ (engine.md §4.6 edge–edge).
#[test]
fn edge_edge_one_point() {
    let c = cube();
    let delta = 0.5 * TOL;
    let h = 0.5 * 2f64.sqrt();
    let q = std::f64::consts::FRAC_PI_4;
    let ca = pose(&c, &rot(Vec3::x(), q), Vec3::zeros());
    let tb = Vec3::new(0.05, -0.1, 2.0 * h - delta);
    let cb = pose(&c, &rot(Vec3::y(), q), tb);
    let (a, b) = (block(&c, &ca, Vec3::zeros()), block(&c, &cb, tb));
    for method in [CpMethod::Slm, CpMethod::Fcp] {
        let mut p = params();
        p.method = method;
        let o = detect_pair(&a, &b, None, &p);
        assert_eq!(o.state, ContactState::Real, "{method:?}");
        assert!((o.geometry.gap + delta).abs() < 1e-9, "{}", o.geometry.gap);
        assert!((o.geometry.plane.normal - Vec3::z()).norm() < 1e-9);
        assert_eq!(
            (o.history.kind_a, o.history.kind_b),
            (FeatureKind::Edge, FeatureKind::Edge)
        );
        let pts = &o.geometry.points;
        assert_eq!(pts.len(), 1);
        assert!((pts[0].position.x - 0.05).abs() < 1e-9);
        assert!(pts[0].position.y.abs() < 1e-9);
        assert!((pts[0].overlap + delta).abs() < 1e-9);
    }
}

/// Warm start and rough update reproduce the full check after a small move, and a potential
/// contact turning real forces a full check (engine.md §4.5 rough-update triggers).
#[test]
fn warm_start_and_rough_update() {
    let c = cube();
    let o8 = octahedron(0.6);
    let r = rot(Vec3::new(0.3, 1.0, 0.2), 0.4);
    let ca = pose(&c, &Mat3::identity(), Vec3::zeros());
    let mut tb = Vec3::new(0.2, 0.1, 1.05 - 0.2 * TOL);
    let cb0 = pose(&o8, &r, tb);
    let (a, b0) = (block(&c, &ca, Vec3::zeros()), block(&o8, &cb0, tb));
    let p = params();
    let cold0 = detect_pair(&a, &b0, None, &p);
    // Small move of B (|Δgap| below rough_dgap = 1e-4·FRAC = 5e-6).
    tb += Vec3::new(1e-7, -2e-7, -1e-6);
    let r1 = rot(Vec3::z(), 1e-6) * r;
    let cb1 = pose(&o8, &r1, tb);
    let b1 = block(&o8, &cb1, tb);
    let cold = detect_pair(&a, &b1, None, &p);
    let warm = detect_pair(&a, &b1, Some(&cold0.history), &p);
    assert!((cold.geometry.gap - warm.geometry.gap).abs() < 1e-12);
    assert!((cold.geometry.plane.normal - warm.geometry.plane.normal).norm() < 1e-9);
    if cold0.state == ContactState::Real {
        let rough = rough_update(&a, &b1, &cold0.history, &p).expect("rough update holds");
        assert!((rough.geometry.gap - cold.geometry.gap).abs() < 1e-9);
        assert_eq!(rough.geometry.points.len(), cold.geometry.points.len());
    }
    // A potential contact (gap > 0) pushed into overlap must go back to a full check.
    let tb2 = Vec3::new(0.0, 0.0, 1.1 + 0.5 * TOL);
    let cb2 = pose(&o8, &Mat3::identity(), tb2);
    let b2 = block(&o8, &cb2, tb2);
    let pot = detect_pair(&a, &b2, None, &p);
    assert_eq!(pot.state, ContactState::Potential);
    let tb3 = tb2 - Vec3::new(0.0, 0.0, TOL);
    let cb3 = pose(&o8, &Mat3::identity(), tb3);
    let b3 = block(&o8, &cb3, tb3);
    assert!(rough_update(&a, &b3, &pot.history, &p).is_none());
    let full = detect_pair(&a, &b3, Some(&pot.history), &p);
    assert_eq!(full.state, ContactState::Real);
    assert!((full.geometry.gap + 0.5 * TOL).abs() < 1e-12);
}

/// Degenerate input: identical cubes at the same place. No abort (the original would abort
/// on its iteration limit); the plane is a face plane with gap = −1 (the minimum translation).
#[test]
fn coincident_blocks_do_not_abort() {
    let c = cube();
    let ca = pose(&c, &Mat3::identity(), Vec3::zeros());
    let (a, b) = (block(&c, &ca, Vec3::zeros()), block(&c, &ca, Vec3::zeros()));
    for method in [CpMethod::Slm, CpMethod::Fcp] {
        let mut p = params();
        p.method = method;
        let o = detect_pair(&a, &b, None, &p);
        assert_eq!(o.state, ContactState::Real);
        assert!(
            (o.geometry.gap + 1.0).abs() < 1e-9,
            "{method:?} {}",
            o.geometry.gap
        );
        assert!(o.geometry.gap.is_finite());
    }
}

/// Separation rule of engine.md §4.5.
#[test]
fn separation_rule() {
    let mut p = params();
    p.first_cycle = true;
    assert_eq!(slm::separation(None, &p), 10.0 * TOL);
    p.first_cycle = false;
    p.step_moves = 0.2 * TOL;
    assert_eq!(slm::separation(None, &p), TOL);
    p.step_moves = 3.0 * TOL;
    let mut h = detect_pair(
        &block(&cube(), &cube().corners, Vec3::zeros()),
        &block(&cube(), &cube().corners, Vec3::zeros()),
        None,
        &p,
    )
    .history;
    h.gap = -TOL;
    assert_eq!(slm::separation(Some(&h), &p), 4.0 * TOL);
    h.gap = -5.0 * TOL;
    assert_eq!(slm::separation(Some(&h), &p), 10.0 * TOL);
}

/// Restart files store pair histories and geometry: a bincode round trip is exact.
#[test]
fn outcome_serde_round_trip() {
    let c = cube();
    let ca = pose(&c, &Mat3::identity(), Vec3::zeros());
    let tb = Vec3::new(1.0 - 0.3 * TOL, 0.25, 0.0);
    let cb = pose(&c, &Mat3::identity(), tb);
    let o = detect_pair(
        &block(&c, &ca, Vec3::zeros()),
        &block(&c, &cb, tb),
        None,
        &params(),
    );
    let cfg = bincode::config::standard();
    let bytes = bincode::serde::encode_to_vec(&o, cfg).expect("encode");
    let (back, _): (PairOutcome, usize) =
        bincode::serde::decode_from_slice(&bytes, cfg).expect("decode");
    assert_eq!(back, o);
    assert_eq!(back.geometry.points.len(), 4);
}

/// The corner walk (steepest ascent over neighbours) finds the same support corner as a scan of
/// all corners: on a convex polyhedron a local maximum of a linear function is global.
#[test]
fn hill_climb_support_equals_scan() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    for _ in 0..200 {
        let pts: Vec<Vec3> = (0..rng.random_range(6..40))
            .map(|_| {
                Vec3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-0.5..0.5),
                )
            })
            .collect();
        let Ok(p) = convex_hull(&pts) else { continue };
        let blk = PosedBlock::new(&p, &p.corners, Vec3::zeros(), p.farthest_corner());
        for _ in 0..20 {
            let d = Vec3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            );
            let start = rng.random_range(0..p.corners.len());
            let (_, v) = blk.support(&d, start);
            let (_, w) = blk.support_scan(&d);
            assert_eq!(v, w);
        }
    }
}

/// Rough-update triggers (engine.md §4.5): a gap change above 1e−4·FRAC while the gap is below
/// −1.1e−4·FRAC needs a full check, a small change does not; with FCP a new nearest corner
/// needs a full check.
#[test]
fn rough_update_triggers() {
    let c = cube();
    let id = Mat3::identity();
    let p = params(); // FRAC = 0.05: rough_dgap = 5e-6, rough_gap = −5.5e-6
    let ca = pose(&c, &id, Vec3::zeros());
    let a = block(&c, &ca, Vec3::zeros());
    let at = |dz: f64| Vec3::new(0.1, 0.2, 1.0 - 0.5 * TOL - dz);
    let cb0 = pose(&c, &id, at(0.0));
    let h = detect_pair(&a, &block(&c, &cb0, at(0.0)), None, &p).history;
    // Small change: accepted, gap follows the move exactly (face–face).
    let cb1 = pose(&c, &id, at(1e-6));
    let r = rough_update(&a, &block(&c, &cb1, at(1e-6)), &h, &p).expect("small move");
    assert_eq!(r.state, ContactState::Real);
    assert!((r.geometry.gap + 0.5 * TOL + 1e-6).abs() < 1e-12);
    assert_eq!(r.geometry.points.len(), 4);
    // Large change of a real contact: full check.
    let cb2 = pose(&c, &id, at(1e-5));
    assert!(rough_update(&a, &block(&c, &cb2, at(1e-5)), &h, &p).is_none());
    // FCP: a rotation that makes another corner of the octahedron nearest.
    let o8 = octahedron(0.5);
    let mut pf = p;
    pf.method = CpMethod::Fcp;
    let tb = Vec3::new(0.0, 0.0, 1.0 - 0.2 * TOL);
    let cb = pose(&o8, &id, tb);
    let hf = detect_pair(&a, &block(&o8, &cb, tb), None, &pf).history;
    let cbr = pose(&o8, &rot(Vec3::x(), 1.2), tb);
    assert!(rough_update(&a, &block(&o8, &cbr, tb), &hf, &pf).is_none());
    // And a potential contact drifting beyond TOLCTC is dropped by the rough update.
    let tb3 = Vec3::new(0.0, 0.0, 1.0 + 0.5 * TOL);
    let cb3 = pose(&o8, &id, tb3);
    let h3 = detect_pair(&a, &block(&o8, &cb3, tb3), None, &p).history;
    let tb4 = tb3 + Vec3::new(0.0, 0.0, TOL);
    let cb4 = pose(&o8, &id, tb4);
    let r4 = rough_update(&a, &block(&o8, &cb4, tb4), &h3, &p).expect("features hold");
    assert_eq!(r4.state, ContactState::None);
}

/// Rotated face–face: cube B turned 10° about the contact normal on cube A; the clipped overlap
/// polygon of two equal squares turned about their common centre is an octagon (engine.md §4.6,
/// face–face clipping: no corner of either face lies inside the other, all 8 points are edge
/// crossings), every point with overlap −δ.
#[test]
fn rotated_face_face_polygon() {
    let c = cube();
    let delta = 0.5 * TOL;
    let ca = pose(&c, &Mat3::identity(), Vec3::zeros());
    let tb = Vec3::new(0.0, 0.0, 1.0 - delta);
    let cb = pose(&c, &rot(Vec3::z(), 10f64.to_radians()), tb);
    let (a, b) = (block(&c, &ca, Vec3::zeros()), block(&c, &cb, tb));
    let o = detect_pair(&a, &b, None, &params());
    assert_eq!(o.state, ContactState::Real);
    assert!((o.geometry.gap + delta).abs() < 1e-12);
    // Two equal squares turned 10° about their common centre overlap in an octagon.
    assert_eq!(o.geometry.points.len(), 8, "{:?}", o.geometry.points);
    for q in o.geometry.points.iter() {
        assert!((q.overlap + delta).abs() < 1e-12);
        assert!(q.position.x.abs() <= 0.5 + 1e-12 && q.position.y.abs() <= 0.5 + 1e-12);
    }
}

/// When the rough update accepts (same nearest features), it gives the full check's plane and
/// gap: it re-solves the same features the warm full check would converge on (engine.md §4.5).
#[test]
fn rough_update_matches_full_check_when_accepted() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut accepted = 0;
    let mut tried = 0;
    while tried < 300 {
        let mut shape = || loop {
            let pts: Vec<Vec3> = (0..rng.random_range(8..24))
                .map(|_| {
                    Vec3::new(
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-1.0..1.0),
                    )
                    .normalize()
                })
                .collect();
            if let Ok(p) = convex_hull(&pts) {
                break p;
            }
        };
        let (pa, pb) = (shape(), shape());
        let ca = pa.corners.clone();
        let tb = Vec3::new(rng.random_range(1.6..1.95), 0.1, -0.05);
        let cb0: Vec<Vec3> = pb.corners.iter().map(|c| c + tb).collect();
        let a = block(&pa, &ca, Vec3::zeros());
        let p = DetectParams::new(0.01, 0.05);
        let o0 = detect_pair(&a, &block(&pb, &cb0, tb), None, &p);
        if o0.state == ContactState::None {
            continue;
        }
        tried += 1;
        let r = rot(Vec3::new(0.2, -0.4, 1.0), 2e-6);
        let tb1 = tb + Vec3::new(-1e-6, 5e-7, 2e-7);
        let cb1: Vec<Vec3> = pb.corners.iter().map(|c| r * c + tb1).collect();
        let b1 = block(&pb, &cb1, tb1);
        let full = detect_pair(&a, &b1, Some(&o0.history), &p);
        if let Some(rough) = rough_update(&a, &b1, &o0.history, &p) {
            accepted += 1;
            assert!((rough.geometry.gap - full.geometry.gap).abs() < 1e-9);
            assert!((rough.geometry.plane.normal - full.geometry.plane.normal).norm() < 1e-6);
            assert_eq!(
                rough.state == ContactState::Real,
                full.state == ContactState::Real
            );
        }
    }
    assert!(
        accepted > 150,
        "only {accepted} of {tried} rough updates accepted"
    );
}

/// Contact points at their true depth (CPTD, engine.md §4.6), against the original's rule, on
/// a tilted unit cube B whose bottom face rests on the top face (z = 0.5) of a 3 × 3 × 1 slab A.
/// B is turned by θ about x, so its bottom face's low edge (y = −1/2) is sin θ below its high
/// edge; the low edge penetrates the slab by δ. The plane is the slab's (normal +z) halfway
/// between the deepest corners, and gap = −δ (elementary geometry). With the high edge in the
/// band (sin θ < δ) the points are B's four bottom corners, and the true penetration of each is
/// 0.5 − z: δ at the low edge and δ − sin θ at the high edge. The original gives the high edge
/// the mean of the depths plus gap/2, δ − sin θ/2: half the gap as sin θ reaches δ, where the
/// high edge leaves the band and its points vanish; the true depth goes to 0 there.
#[test]
fn contact_points_at_true_depth_are_continuous_as_a_corner_leaves_the_band() {
    let slab = Polyhedron::cuboid(3.0, 3.0, 1.0).expect("slab hull");
    let c = cube();
    let id = Mat3::identity();
    let ca = pose(&slab, &id, Vec3::zeros());
    let a = block(&slab, &ca, Vec3::zeros());
    let delta = 1e-4;
    for frac in [0.3f64, 0.9, 0.999] {
        let theta: f64 = (frac * delta).asin();
        let r = rot(Vec3::x(), theta);
        // The low edge's corners (y = −1/2 before the turn) at z = 0.5 − δ.
        let low = (r * Vec3::new(0.0, -0.5, -0.5)).z;
        let tb = Vec3::new(0.0, 0.0, 0.5 - delta - low);
        let cb = pose(&c, &r, tb);
        let b = block(&c, &cb, tb);
        let plane = CommonPlane {
            normal: Vec3::z(),
            point: Vec3::new(0.0, 0.0, 0.5 - 0.5 * delta),
        };
        let run = |true_depth: bool| {
            let mut out = ContactPoints::new();
            points::contact_points_into(&a, &b, &plane, -delta, 0, 0, true_depth, &mut out);
            let mut pts: Vec<(f64, f64)> = out.iter().map(|p| (p.position.y, p.overlap)).collect();
            pts.sort_by(|x, y| x.0.total_cmp(&y.0));
            pts
        };
        let (t, o) = (run(true), run(false));
        assert_eq!(t.len(), 4, "θ = {theta}: {t:?}");
        assert_eq!(o.len(), 4);
        let s = theta.sin();
        for k in 0..4 {
            let high = t[k].0 > 0.0;
            let want_true = if high { -(delta - s) } else { -delta };
            let want_orig = if high { -(delta - 0.5 * s) } else { -delta };
            assert!(
                (t[k].1 - want_true).abs() < 1e-12,
                "θ = {theta}, point {k}: true depth {} against {want_true}",
                t[k].1
            );
            assert!(
                (o[k].1 - want_orig).abs() < 1e-3 * delta,
                "θ = {theta}, point {k}: original {} against {want_orig}",
                o[k].1
            );
        }
    }
}

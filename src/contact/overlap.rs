//! The overlap of two convex polyhedra, or of one and a wall's half-space (VOLC, engine.md §4.6
//! "The overlap volume"): its volume V, its centroid, and the vector area S of A's surface
//! inside B, S = ∫ n_A dA over ∂A ∩ B. S is the gradient of V with respect to a translation
//! of A (moving A by dx moves that part of its surface out by n_A·dx), so it points from A into
//! B and is the direction in which the overlap grows fastest; |S| is the overlap's projected
//! area. All three are continuous functions of the two poses, however the features of the two
//! bodies meet, which is what the common-plane points are not (engine.md §4.6).
//!
//! Method: the boundary of A ∩ B is A's faces clipped to B's half-spaces plus B's faces clipped
//! to A's (Sutherland–Hodgman, one plane at a time); V and the centroid follow from the
//! divergence theorem as the sum of the tetrahedra from a reference point to each boundary
//! triangle. Against a wall the reference point is on the wall, so the cap on the wall adds
//! nothing and only A's clipped faces are needed. Buffers are per thread: no allocation once
//! warm.

use super::support::PosedBlock;
use super::{CommonPlane, ContactPoint};
use crate::geom::Vec3;
use std::cell::RefCell;

/// What the overlap of A and B is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Overlap {
    /// Volume of A ∩ B (m³).
    pub volume: f64,
    /// Centroid of A ∩ B.
    pub centroid: Vec3,
    /// Vector area of ∂A inside B (m²), pointing from A into B: ∂V/∂x_A.
    pub area: Vec3,
}

/// The running sums over boundary pieces, about the reference point `r`.
struct Sums {
    r: Vec3,
    volume6: f64,
    moment24: Vec3,
    area2: Vec3,
}

impl Sums {
    fn new(r: Vec3) -> Self {
        Sums {
            r,
            volume6: 0.0,
            moment24: Vec3::zeros(),
            area2: Vec3::zeros(),
        }
    }

    /// Adds a convex boundary polygon (outward of the overlap, counter-clockwise seen from
    /// outside): its tetrahedra to `r` and, where `of_a`, its vector area.
    fn add(&mut self, poly: &[Vec3], of_a: bool) {
        if poly.len() < 3 {
            return;
        }
        let p0 = poly[0] - self.r;
        for k in 1..poly.len() - 1 {
            let p1 = poly[k] - self.r;
            let p2 = poly[k + 1] - self.r;
            let c = p1.cross(&p2);
            let v6 = p0.dot(&c);
            self.volume6 += v6;
            // Centroid of the tetrahedron (r, p0, p1, p2) relative to r is (p0 + p1 + p2)/4.
            self.moment24 += (p0 + p1 + p2) * v6;
            if of_a {
                self.area2 += (p1 - p0).cross(&(p2 - p0));
            }
        }
    }

    fn finish(&self) -> Option<Overlap> {
        let volume = self.volume6 / 6.0;
        if volume.is_nan() || volume <= 0.0 {
            return None;
        }
        Some(Overlap {
            volume,
            centroid: self.r + self.moment24 / (4.0 * self.volume6),
            area: self.area2 * 0.5,
        })
    }
}

/// A plane n·x = h with unit outward normal n.
type Plane = (Vec3, f64);

/// Scratch of one thread, reused from call to call.
#[derive(Default)]
struct Scratch {
    /// Planes clipping A's faces (the first the cull plane), and B's.
    clip_a: Vec<Plane>,
    clip_b: Vec<Plane>,
    /// The faces of A and of B that meet the slab the overlap lies in.
    faces_a: Vec<usize>,
    faces_b: Vec<usize>,
    /// n·x of A's and B's corners.
    sa: Vec<f64>,
    sb: Vec<f64>,
    /// The polygon buffers.
    clipper: Clipper,
}

/// A polygon and its clipping buffer.
#[derive(Default)]
struct Clipper {
    poly: Vec<Vec3>,
    tmp: Vec<Vec3>,
}

thread_local! {
    static BUF: RefCell<Scratch> = RefCell::new(Scratch::default());
}

/// Clips the convex polygon in `poly` to n·x ≤ h for every plane, using `tmp` as scratch.
/// Leaves the result in `poly` (empty when nothing is inside).
fn clip(poly: &mut Vec<Vec3>, tmp: &mut Vec<Vec3>, planes: &[Plane]) {
    for &(n, h) in planes {
        if poly.is_empty() {
            return;
        }
        let mut any_out = false;
        let mut any_in = false;
        for p in poly.iter() {
            if n.dot(p) - h > 0.0 {
                any_out = true;
            } else {
                any_in = true;
            }
        }
        if !any_out {
            continue;
        }
        if !any_in {
            poly.clear();
            return;
        }
        tmp.clear();
        let m = poly.len();
        for i in 0..m {
            let p = poly[i];
            let q = poly[(i + 1) % m];
            let dp = n.dot(&p) - h;
            let dq = n.dot(&q) - h;
            if dp <= 0.0 {
                tmp.push(p);
            }
            if (dp <= 0.0) != (dq <= 0.0) {
                let t = dp / (dp - dq);
                tmp.push(p + (q - p) * t);
            }
        }
        std::mem::swap(poly, tmp);
    }
}

impl Clipper {
    /// Clips the faces `faces` of `a` to `planes` and adds the pieces to `sums` (with their
    /// vector area where `of_a`).
    fn add_faces(
        &mut self,
        a: &PosedBlock,
        faces: &[usize],
        planes: &[Plane],
        of_a: bool,
        sums: &mut Sums,
    ) {
        for &f in faces {
            self.poly.clear();
            self.poly
                .extend(a.topology.faces[f].iter().map(|&i| a.corners[i]));
            clip(&mut self.poly, &mut self.tmp, planes);
            sums.add(&self.poly, of_a);
        }
    }
}

/// n·x of every corner of `b` into `out`.
fn heights(b: &PosedBlock, n: &Vec3, out: &mut Vec<f64>) {
    out.clear();
    out.extend(b.corners.iter().map(|x| n.dot(x)));
}

/// The overlap of two convex blocks, with `reference` a point near it (the common plane's
/// point, for round-off) and `normal` a direction from A towards B (the common plane's);
/// `None` when they do not overlap.
///
/// Only the faces that meet the slab min_B n·x ≤ n·x ≤ max_A n·x take part: A ∩ B lies in
/// that slab, and within it a convex body is the intersection of the half-spaces of its faces
/// that meet it (a face that does not cannot bound the body there). So A's faces reaching past
/// min_B n·x are clipped to the slab's side n·x ≥ min_B and to B's faces reaching short of
/// max_A n·x, and the other way round; the result is the same as with every face, for far less
/// work.
pub fn block_overlap(
    a: &PosedBlock,
    b: &PosedBlock,
    reference: Vec3,
    normal: &Vec3,
) -> Option<Overlap> {
    BUF.with_borrow_mut(|w| {
        let n = *normal;
        heights(a, &n, &mut w.sa);
        heights(b, &n, &mut w.sb);
        let max_a = w.sa.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let min_b = w.sb.iter().copied().fold(f64::INFINITY, f64::min);
        if min_b >= max_a {
            return None;
        }
        w.faces_a.clear();
        w.faces_a.extend(
            (0..a.topology.faces.len())
                .filter(|&f| a.topology.faces[f].iter().any(|&i| w.sa[i] > min_b)),
        );
        w.faces_b.clear();
        w.faces_b.extend(
            (0..b.topology.faces.len())
                .filter(|&f| b.topology.faces[f].iter().any(|&i| w.sb[i] < max_a)),
        );
        w.clip_a.clear();
        w.clip_a.push((-n, -min_b));
        w.clip_a.extend(w.faces_b.iter().map(|&f| b.face_plane(f)));
        w.clip_b.clear();
        w.clip_b.push((n, max_a));
        w.clip_b.extend(w.faces_a.iter().map(|&f| a.face_plane(f)));
        let mut sums = Sums::new(reference);
        w.clipper
            .add_faces(a, &w.faces_a, &w.clip_a, true, &mut sums);
        w.clipper
            .add_faces(b, &w.faces_b, &w.clip_b, false, &mut sums);
        sums.finish()
    })
}

/// The overlap of a convex block with the half-space behind a wall: the points x with
/// `facing`·(x − `point`) < 0, `facing` the wall's unit normal on the block's side. `None` when
/// the block does not reach past the wall.
pub fn wall_overlap(a: &PosedBlock, point: Vec3, facing: Vec3) -> Option<Overlap> {
    BUF.with_borrow_mut(|w| {
        let h = facing.dot(&point);
        heights(a, &facing, &mut w.sa);
        w.faces_a.clear();
        w.faces_a.extend(
            (0..a.topology.faces.len())
                .filter(|&f| a.topology.faces[f].iter().any(|&i| w.sa[i] < h)),
        );
        w.clip_a.clear();
        w.clip_a.push((facing, h));
        let mut sums = Sums::new(point);
        w.clipper
            .add_faces(a, &w.faces_a, &w.clip_a, true, &mut sums);
        sums.finish()
    })
}

/// The one contact point of a VOLC contact (engine.md §4.6): at the overlap's centroid, with
/// the depth d = 3V/|S|, on the contact plane through it normal to S, from A towards B.
/// d is a corner's true penetration (the overlap of a corner is a pyramid of height d on the
/// base |S|), half again an edge's (a wedge: V = |S|·h/2) and three times a flat contact's
/// (V = |S|·h), so kn·d keeps the pair's kn for a corner, as the original's points do, and
/// stiffens an edge and a face less than its two and four points. `None` where S vanishes.
pub fn volume_point(o: &Overlap) -> Option<(CommonPlane, ContactPoint)> {
    let s = o.area.norm();
    if s.is_nan() || s <= 0.0 {
        return None;
    }
    Some((
        CommonPlane {
            normal: o.area / s,
            point: o.centroid,
        },
        ContactPoint {
            position: o.centroid,
            overlap: -3.0 * o.volume / s,
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Polyhedron;

    /// An axis-aligned box [lo, hi] as a polyhedron with outward counter-clockwise faces.
    fn cuboid(lo: Vec3, hi: Vec3) -> (Polyhedron, Vec<Vec3>) {
        let c: Vec<Vec3> = (0..8)
            .map(|i| {
                Vec3::new(
                    if i & 1 == 0 { lo.x } else { hi.x },
                    if i & 2 == 0 { lo.y } else { hi.y },
                    if i & 4 == 0 { lo.z } else { hi.z },
                )
            })
            .collect();
        let faces = vec![
            vec![0, 2, 3, 1], // z = lo
            vec![4, 5, 7, 6], // z = hi
            vec![0, 1, 5, 4], // y = lo
            vec![2, 6, 7, 3], // y = hi
            vec![0, 4, 6, 2], // x = lo
            vec![1, 3, 7, 5], // x = hi
        ];
        let p = Polyhedron::from_faces(c.clone(), faces);
        (p, c)
    }

    fn posed<'a>(p: &'a Polyhedron, c: &'a [Vec3]) -> PosedBlock<'a> {
        let centroid = c.iter().sum::<Vec3>() / c.len() as f64;
        let radius = c.iter().map(|x| (x - centroid).norm()).fold(0.0, f64::max);
        PosedBlock::new(p, c, centroid, radius)
    }

    /// A 0.1 m cube pressed δ into a wide slab: V = A·δ with A = 0.01 m², the centroid δ/2
    /// into the slab under the cube's centre, and S = A pointing from the cube into the slab.
    #[test]
    fn a_cube_pressed_into_a_slab_overlaps_by_its_face_area_times_depth() {
        let delta = 1.3e-4;
        let (pc, cc) = cuboid(
            Vec3::new(0.0, 0.0, -delta),
            Vec3::new(0.1, 0.1, 0.1 - delta),
        );
        let (ps, cs) = cuboid(Vec3::new(-1.0, -1.0, -0.5), Vec3::new(1.0, 1.0, 0.0));
        let cube = posed(&pc, &cc);
        let slab = posed(&ps, &cs);
        let o =
            block_overlap(&cube, &slab, Vec3::new(0.05, 0.05, 0.0), &-Vec3::z()).expect("overlap");
        assert!((o.volume / (0.01 * delta) - 1.0).abs() < 1e-9);
        assert!((o.centroid - Vec3::new(0.05, 0.05, -delta / 2.0)).norm() < 1e-12);
        // The cube (A) moving down grows the overlap: S points from A into B, −z.
        assert!((o.area - Vec3::new(0.0, 0.0, -0.01)).norm() < 1e-12);
        // Swapped roles: S is the slab's surface inside the cube, +z.
        let o2 =
            block_overlap(&slab, &cube, Vec3::new(0.05, 0.05, 0.0), &Vec3::z()).expect("overlap");
        assert!((o2.volume / o.volume - 1.0).abs() < 1e-9);
        assert!((o2.area - Vec3::new(0.0, 0.0, 0.01)).norm() < 1e-12);
        // The same against a wall z = 0 facing the cube (+z).
        let w = wall_overlap(&cube, Vec3::zeros(), Vec3::z()).expect("overlap");
        assert!((w.volume / (0.01 * delta) - 1.0).abs() < 1e-9);
        assert!((w.centroid - Vec3::new(0.05, 0.05, -delta / 2.0)).norm() < 1e-12);
        assert!((w.area - Vec3::new(0.0, 0.0, -0.01)).norm() < 1e-12);
        // Apart: none.
        let (pf, cf) = cuboid(Vec3::new(0.0, 0.0, 1e-4), Vec3::new(0.1, 0.1, 0.2));
        assert!(block_overlap(&posed(&pf, &cf), &slab, Vec3::zeros(), &-Vec3::z()).is_none());
        assert!(wall_overlap(&posed(&pf, &cf), Vec3::zeros(), Vec3::z()).is_none());
    }

    /// Two boxes overlapping in a known box: V, centroid and S (the faces of A inside B that
    /// face B: two faces of A, an x face and a y face) against the closed forms.
    #[test]
    fn two_offset_boxes_overlap_in_the_box_they_share() {
        let (pa, ca) = cuboid(Vec3::zeros(), Vec3::new(0.2, 0.1, 0.1));
        let (pb, cb) = cuboid(Vec3::new(0.15, 0.07, -0.1), Vec3::new(0.5, 0.5, 0.5));
        let o = block_overlap(
            &posed(&pa, &ca),
            &posed(&pb, &cb),
            Vec3::new(0.17, 0.08, 0.05),
            &Vec3::new(1.0, 1.0, 0.0).normalize(),
        )
        .expect("overlap");
        // The shared box is [0.15, 0.2] × [0.07, 0.1] × [0, 0.1].
        let v = 0.05 * 0.03 * 0.1;
        assert!((o.volume / v - 1.0).abs() < 1e-9);
        assert!((o.centroid - Vec3::new(0.175, 0.085, 0.05)).norm() < 1e-12);
        // A's faces inside B: x = 0.2 (area 0.03·0.1, +x) and y = 0.1 (0.05·0.1, +y); its
        // z faces inside B cancel (+z and −z, 0.05·0.03 each).
        assert!((o.area - Vec3::new(0.003, 0.005, 0.0)).norm() < 1e-12);
    }

    /// S is ∂V/∂x_A: a central difference of V under small moves of A agrees with it, here for
    /// a rotated cube's corner and edge in a slab (where the common-plane points would change
    /// features as the cube slides).
    #[test]
    fn the_area_vector_is_the_gradient_of_the_volume() {
        let (pc, c0) = cuboid(Vec3::new(-0.05, -0.05, -0.05), Vec3::new(0.05, 0.05, 0.05));
        let rot = nalgebra::UnitQuaternion::from_euler_angles(0.3, 0.5, 0.2);
        let base: Vec<Vec3> = c0.iter().map(|x| rot * x).collect();
        let lowest = base.iter().map(|x| x.z).fold(f64::INFINITY, f64::min);
        let (ps, cs) = cuboid(Vec3::new(-1.0, -1.0, -0.5), Vec3::new(1.0, 1.0, 0.0));
        let slab = posed(&ps, &cs);
        let at = |shift: Vec3| {
            let c: Vec<Vec3> = base
                .iter()
                .map(|x| x + Vec3::new(0.0, 0.0, -lowest - 2e-3) + shift)
                .collect();
            block_overlap(&posed(&pc, &c), &slab, Vec3::zeros(), &-Vec3::z()).expect("overlap")
        };
        let o = at(Vec3::zeros());
        let h = 1e-7;
        for (k, e) in [Vec3::x(), Vec3::y(), Vec3::z()].iter().enumerate() {
            let dv = (at(e * h).volume - at(-e * h).volume) / (2.0 * h);
            assert!(
                (dv - o.area[k]).abs() < 1e-6 * o.area.norm(),
                "dV/dx_{k} = {dv}, S = {}",
                o.area[k]
            );
        }
    }

    /// Continuity (the point of VOLC): a cube sliding along a slab's top face across the
    /// slab's edge, so that the features in contact change from face–face to face–edge; V
    /// falls in proportion to the area still over the slab, with no jump at the edge.
    #[test]
    fn the_overlap_is_continuous_as_a_face_crosses_an_edge() {
        let (ps, cs) = cuboid(Vec3::new(-1.0, -1.0, -0.5), Vec3::new(0.0, 1.0, 0.0));
        let slab = posed(&ps, &cs);
        let delta = 2e-4;
        let mut last: Option<f64> = None;
        for i in 0..=400 {
            let x = -0.12 + 0.14 * i as f64 / 400.0;
            let (pc, cc) = cuboid(Vec3::new(x, 0.0, -delta), Vec3::new(x + 0.1, 0.1, 0.1));
            let v = block_overlap(
                &posed(&pc, &cc),
                &slab,
                Vec3::new(0.0, 0.05, 0.0),
                &-Vec3::z(),
            )
            .map_or(0.0, |o| o.volume);
            let over = (0.0 - x).clamp(0.0, 0.1);
            assert!((v - over * 0.1 * delta).abs() < 1e-12, "x {x}: V {v}");
            if let Some(l) = last {
                assert!((v - l).abs() <= 0.1 * delta * 0.14 / 400.0 * 1.000001);
            }
            last = Some(v);
        }
    }

    /// The depth of the VOLC point (`volume_point`): a cube's corner pressed h into a wall
    /// makes a tetrahedron, V = |S|·h/3, so d = 3V/|S| = h, its true penetration; an edge makes
    /// a wedge, V = |S|·h/2, d = 1.5·h; a face a slab, V = |S|·h, d = 3·h. The point is the
    /// overlap's centroid (for the corner, a tetrahedron's: h/4 below the wall), the normal the
    /// wall's.
    #[test]
    fn the_volume_depth_is_a_corners_penetration() {
        let (pc, c0) = cuboid(Vec3::new(-0.05, -0.05, -0.05), Vec3::new(0.05, 0.05, 0.05));
        let h = 3e-4;
        let cases = [
            // corner down: the diagonal (−1, −1, −1) turned onto −z
            (
                nalgebra::UnitQuaternion::rotation_between(
                    &Vec3::new(-1.0, -1.0, -1.0),
                    &Vec3::new(0.0, 0.0, -1.0),
                )
                .expect("rotation"),
                1.0,
            ),
            // edge down: 45° about x
            (
                nalgebra::UnitQuaternion::from_euler_angles(std::f64::consts::FRAC_PI_4, 0.0, 0.0),
                1.5,
            ),
            // face down
            (nalgebra::UnitQuaternion::identity(), 3.0),
        ];
        for (rot, factor) in cases {
            let turned: Vec<Vec3> = c0.iter().map(|x| rot * x).collect();
            let lowest = turned.iter().map(|x| x.z).fold(f64::INFINITY, f64::min);
            let c: Vec<Vec3> = turned
                .iter()
                .map(|x| x - Vec3::new(0.0, 0.0, lowest + h))
                .collect();
            let o = wall_overlap(&posed(&pc, &c), Vec3::zeros(), Vec3::z()).expect("overlap");
            let (plane, p) = volume_point(&o).expect("point");
            let d = -p.overlap;
            assert!(
                (d / (factor * h) - 1.0).abs() < 1e-6,
                "factor {factor}: d {d}"
            );
            assert!((plane.normal - Vec3::new(0.0, 0.0, -1.0)).norm() < 1e-9);
            if factor == 1.0 {
                // A tetrahedron's centroid is a quarter of the way from its base to its apex.
                assert!((p.position.z + 0.25 * h).abs() < 1e-9 * h / 1e-4);
            }
        }
    }

    /// The overlap does not depend on which body is A: the same V and centroid, and S of B
    /// inside A equal and opposite (the overlap's surface is closed, so ∫ n dA over it is 0),
    /// for two boxes turned at random and pushed into each other; nor on the direction given
    /// for the first cull.
    #[test]
    fn the_overlap_is_the_same_seen_from_either_body() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let (pa, ca0) = cuboid(Vec3::new(-0.05, -0.04, -0.03), Vec3::new(0.05, 0.04, 0.03));
        let (pb, cb0) = cuboid(Vec3::new(-0.03, -0.05, -0.04), Vec3::new(0.03, 0.05, 0.04));
        let mut seen = 0;
        for _ in 0..50 {
            let ra = nalgebra::UnitQuaternion::from_euler_angles(
                rng.random(),
                rng.random(),
                rng.random(),
            );
            let rb = nalgebra::UnitQuaternion::from_euler_angles(
                rng.random(),
                rng.random(),
                rng.random(),
            );
            let shift = Vec3::new(
                rng.random_range(0.03..0.09),
                rng.random_range(-0.02..0.02),
                0.0,
            );
            let ca: Vec<Vec3> = ca0.iter().map(|x| ra * x).collect();
            let cb: Vec<Vec3> = cb0.iter().map(|x| rb * x + shift).collect();
            let r = shift * 0.5;
            let (Some(ab), Some(ba)) = (
                block_overlap(&posed(&pa, &ca), &posed(&pb, &cb), r, &Vec3::x()),
                block_overlap(&posed(&pb, &cb), &posed(&pa, &ca), r, &-Vec3::x()),
            ) else {
                continue;
            };
            seen += 1;
            assert!((ab.volume / ba.volume - 1.0).abs() < 1e-9);
            assert!((ab.centroid - ba.centroid).norm() < 1e-9);
            assert!((ab.area + ba.area).norm() < 1e-9 * ab.area.norm().max(1e-12));
            // The culling planes are supporting planes: any direction gives the same overlap.
            let tilted = Vec3::new(rng.random(), rng.random(), rng.random()).normalize();
            let other = block_overlap(&posed(&pa, &ca), &posed(&pb, &cb), r, &tilted)
                .expect("the same overlap");
            assert!((other.volume / ab.volume - 1.0).abs() < 1e-9);
            assert!((other.area - ab.area).norm() < 1e-9 * ab.area.norm());
        }
        assert!(seen > 20, "{seen} overlapping pairs");
    }

    /// Against an independent method: the volume of A clipped to every one of B's face
    /// half-spaces by `geom::clip::clipped_volume` (a polyhedron cut plane by plane, caps
    /// closed), for random stones pushed into each other; and the faces that meet the slab
    /// alone give what every face gives.
    #[test]
    fn the_volume_agrees_with_clipping_a_by_every_face_of_b() {
        use crate::engine::scenario::random_stone;
        use crate::geom::clip::{HalfSpace, clipped_volume};
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut seen = 0;
        for _ in 0..60 {
            let sa = random_stone(&mut rng, 0.04, 20);
            let sb = random_stone(&mut rng, 0.04, 20);
            let rot = nalgebra::UnitQuaternion::from_euler_angles(
                rng.random(),
                rng.random(),
                rng.random(),
            );
            let dir = Vec3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                0.4,
            )
            .normalize();
            let ca: Vec<Vec3> = sa.corners.clone();
            let shift = dir * rng.random_range(0.01..0.04);
            let cb: Vec<Vec3> = sb.corners.iter().map(|x| rot * x + shift).collect();
            let (a, b) = (posed(&sa, &ca), posed(&sb, &cb));
            let planes: Vec<HalfSpace> = (0..sb.faces.len())
                .map(|f| {
                    let (n, h) = b.face_plane(f);
                    HalfSpace {
                        n: [n.x, n.y, n.z],
                        d: h,
                    }
                })
                .collect();
            let corners: Vec<[f64; 3]> = ca.iter().map(|x| [x.x, x.y, x.z]).collect();
            let want = clipped_volume(&corners, &sa.faces, &planes);
            let n = (b.centroid - a.centroid).normalize();
            let got = block_overlap(&a, &b, (a.centroid + b.centroid) * 0.5, &n)
                .map_or(0.0, |o| o.volume);
            if want > 0.0 {
                seen += 1;
            }
            let brute = {
                let all_a: Vec<usize> = (0..sa.faces.len()).collect();
                let all_b: Vec<usize> = (0..sb.faces.len()).collect();
                let pa: Vec<Plane> = all_a.iter().map(|&f| a.face_plane(f)).collect();
                let pb: Vec<Plane> = all_b.iter().map(|&f| b.face_plane(f)).collect();
                let mut sums = Sums::new((a.centroid + b.centroid) * 0.5);
                let mut c = Clipper::default();
                c.add_faces(&a, &all_a, &pb, true, &mut sums);
                c.add_faces(&b, &all_b, &pa, false, &mut sums);
                sums.finish().map_or(0.0, |o| o.volume)
            };
            assert!(
                (got - brute).abs() <= 1e-12 * brute.max(1e-9),
                "the faces meeting the slab give {got}, every face {brute}"
            );
            assert!(
                (got - want).abs() <= 1e-9 * want.max(1e-9),
                "overlap {got}, clipped {want}"
            );
        }
        assert!(seen > 20, "{seen} overlapping pairs");
    }

    /// Continuity where the common-plane points jump: a cube's corner pressed h into a slab
    /// slides across the slab's edge (corner–face, then corner on the edge, then apart). V
    /// changes by at most |S|·Δx per step (S = ∂V/∂x), and the VOLC point's depth and
    /// position change by no more than the step's order, with no jump at the edge.
    #[test]
    fn the_volume_point_is_continuous_as_a_corner_crosses_an_edge() {
        let (ps, cs) = cuboid(Vec3::new(-1.0, -1.0, -0.5), Vec3::new(0.0, 1.0, 0.0));
        let slab = posed(&ps, &cs);
        let (pc, c0) = cuboid(Vec3::new(-0.05, -0.05, -0.05), Vec3::new(0.05, 0.05, 0.05));
        let rot = nalgebra::UnitQuaternion::rotation_between(
            &Vec3::new(-1.0, -1.0, -1.0),
            &Vec3::new(0.0, 0.0, -1.0),
        )
        .expect("rotation");
        let turned: Vec<Vec3> = c0.iter().map(|x| rot * x).collect();
        let low = turned
            .iter()
            .min_by(|a, b| a.z.total_cmp(&b.z))
            .copied()
            .expect("corners");
        let h = 4e-4;
        let steps = 2000;
        let dx = 4.0 * h / steps as f64;
        let mut last: Option<(f64, f64, Vec3)> = None;
        let mut before_edge = 0.0;
        for i in 0..=steps {
            // The corner runs from 2h inside the slab's edge x = 0 to 2h beyond it.
            let x = -2.0 * h + i as f64 * dx;
            let c: Vec<Vec3> = turned
                .iter()
                .map(|p| p - low + Vec3::new(x, 0.0, -h))
                .collect();
            let o = block_overlap(&posed(&pc, &c), &slab, Vec3::new(x, 0.0, 0.0), &-Vec3::z());
            let (v, d, at) = match o.and_then(|o| volume_point(&o).map(|(_, p)| (o, p))) {
                Some((o, p)) => (o.volume, -p.overlap, p.position),
                None => (0.0, 0.0, Vec3::new(x, 0.0, 0.0)),
            };
            if x < -1.5 * h {
                // Before the pyramid (√2·h across from its apex) reaches the edge: d = h.
                assert!((d / h - 1.0).abs() < 1e-6, "x {x}: d {d}");
                before_edge = v;
            }
            if let Some((lv, ld, lat)) = last {
                let s_max = 3.0 * before_edge / h;
                assert!(
                    (v - lv).abs() <= 1.01 * s_max * dx + 1e-18,
                    "x {x}: V {lv} -> {v}"
                );
                assert!((d - ld).abs() <= 50.0 * dx, "x {x}: d {ld} -> {d}");
                if v > 0.0 && lv > 0.0 {
                    assert!((at - lat).norm() <= 50.0 * dx, "x {x}: point moved");
                }
            }
            last = Some((v, d, at));
        }
        assert_eq!(last.map(|l| l.0), Some(0.0), "apart at the end");
    }
}

//! Exact volume of a convex polyhedron clipped by half-spaces, and the regions the air-void
//! response measures (an axis-aligned box; a vertical cylinder as a fine regular polygon).
//!
//! Clipping by one plane: every face is clipped by Sutherland–Hodgman (its kept part keeps the
//! face's orientation), and the cut closes with a cap polygon, the convex polygon of the points
//! that lie on the plane, ordered counter-clockwise seen from outside the kept part. Planes are
//! applied one after another, so the result is the polyhedron ∩ every half-space. The volume is
//! the divergence-theorem sum over the fan triangles of the faces (tetrahedra with an interior
//! reference point), exact up to rounding for any convex input. Pure functions of their inputs.

/// The half-space `n · x ≤ d` (n need not be of unit length).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfSpace {
    /// Outward normal of the kept region's boundary plane.
    pub n: [f64; 3],
    /// Offset: the plane is `n · x = d`.
    pub d: f64,
}

impl HalfSpace {
    /// Signed distance-like value `n · x − d` (≤ 0 inside).
    fn eval(&self, x: &[f64; 3]) -> f64 {
        dot(&self.n, x) - self.d
    }
}

/// A region made of the intersection of half-spaces, with its own volume.
#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    /// The half-spaces whose intersection is the region.
    pub planes: Vec<HalfSpace>,
    /// The region's volume (m³): for the cylinder, π r² h (see [`Region::cylinder`]).
    pub volume: f64,
}

/// Sides of the polygon that stands in for a cylinder's circle.
pub const CYLINDER_SIDES: usize = 1024;

impl Region {
    /// The box `lo ≤ x ≤ hi` (exact).
    pub fn aabb(lo: [f64; 3], hi: [f64; 3]) -> Region {
        let mut planes = Vec::with_capacity(6);
        for i in 0..3 {
            let mut n = [0.0; 3];
            n[i] = 1.0;
            planes.push(HalfSpace { n, d: hi[i] });
            n[i] = -1.0;
            planes.push(HalfSpace { n, d: -lo[i] });
        }
        Region {
            planes,
            volume: (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]),
        }
    }

    /// The vertical cylinder of axis (cx, cy), radius r, between heights z0 and z1, as a
    /// regular prism of [`CYLINDER_SIDES`] sides whose circumradius R is chosen so that the
    /// prism's cross-section has the circle's area π r² (R = r √(2π / (N sin(2π/N)))).
    ///
    /// The circle and that polygon differ only in slivers between the inscribed (radius
    /// R cos(π/N)) and circumscribed (R) circles, whose area is below (π/N)² ≈ 9.4·10⁻⁶ of
    /// π r² for N = 1024; so the solid volume measured in the cylinder is off by less than
    /// 10⁻⁵ of the cylinder's volume whatever the stones, and the air voids by less than 10⁻⁵.
    pub fn cylinder(cx: f64, cy: f64, r: f64, z0: f64, z1: f64) -> Region {
        let n = CYLINDER_SIDES;
        let step = 2.0 * std::f64::consts::PI / n as f64;
        let big_r = r * (step / step.sin()).sqrt();
        // Distance from the axis to each side (the apothem).
        let apothem = big_r * (step / 2.0).cos();
        let mut planes = Vec::with_capacity(n + 2);
        planes.push(HalfSpace {
            n: [0.0, 0.0, 1.0],
            d: z1,
        });
        planes.push(HalfSpace {
            n: [0.0, 0.0, -1.0],
            d: -z0,
        });
        for k in 0..n {
            let (s, c) = (k as f64 * step).sin_cos();
            planes.push(HalfSpace {
                n: [c, s, 0.0],
                d: c * cx + s * cy + apothem,
            });
        }
        Region {
            planes,
            volume: std::f64::consts::PI * r * r * (z1 - z0),
        }
    }
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn sub(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Volume enclosed by closed, outward-oriented polygons (faces counter-clockwise seen from
/// outside), from tetrahedra with the mean of the polygons' points as apex.
pub fn polygons_volume(polys: &[Vec<[f64; 3]>]) -> f64 {
    let (mut r, mut n) = ([0.0; 3], 0usize);
    for p in polys {
        for x in p {
            for i in 0..3 {
                r[i] += x[i];
            }
            n += 1;
        }
    }
    if n == 0 {
        return 0.0;
    }
    for x in &mut r {
        *x /= n as f64;
    }
    let mut v = 0.0;
    for p in polys {
        if p.len() < 3 {
            continue;
        }
        let a = sub(&p[0], &r);
        for k in 1..p.len() - 1 {
            let b = sub(&p[k], &r);
            let c = sub(&p[k + 1], &r);
            v += dot(&a, &cross(&b, &c)) / 6.0;
        }
    }
    v
}

/// Clips closed convex polygons by one half-space; returns the kept part, closed by its cap.
/// `tol` is a length below which a point counts as on the plane.
fn clip_once(polys: Vec<Vec<[f64; 3]>>, h: &HalfSpace, tol: f64) -> Vec<Vec<[f64; 3]>> {
    let norm = dot(&h.n, &h.n).sqrt();
    let eps = tol * norm;
    let mut out = Vec::with_capacity(polys.len() + 1);
    let mut on_plane: Vec<[f64; 3]> = Vec::new();
    for p in polys {
        let vals: Vec<f64> = p.iter().map(|x| h.eval(x)).collect();
        if vals.iter().all(|&v| v <= eps) {
            for (x, &v) in p.iter().zip(&vals) {
                if v >= -eps {
                    on_plane.push(*x);
                }
            }
            out.push(p);
            continue;
        }
        if vals.iter().all(|&v| v > eps) {
            continue;
        }
        let mut kept = Vec::with_capacity(p.len() + 2);
        for k in 0..p.len() {
            let j = (k + 1) % p.len();
            let (a, b, va, vb) = (p[k], p[j], vals[k], vals[j]);
            let a_in = va <= eps;
            if a_in {
                kept.push(a);
                if va >= -eps {
                    on_plane.push(a);
                }
            }
            // An edge that crosses the plane strictly adds its crossing point.
            if (va < -eps && vb > eps) || (va > eps && vb < -eps) {
                let t = va / (va - vb);
                let x = [
                    a[0] + t * (b[0] - a[0]),
                    a[1] + t * (b[1] - a[1]),
                    a[2] + t * (b[2] - a[2]),
                ];
                kept.push(x);
                on_plane.push(x);
            }
        }
        if kept.len() >= 3 {
            out.push(kept);
        }
    }
    if let Some(cap) = cap_polygon(&on_plane, &h.n, tol) {
        out.push(cap);
    }
    out
}

/// The convex polygon through `pts` (points on a plane of normal `n`), counter-clockwise seen
/// from the side `n` points to; `None` when the points span no area.
fn cap_polygon(pts: &[[f64; 3]], n: &[f64; 3], tol: f64) -> Option<Vec<[f64; 3]>> {
    if pts.len() < 3 {
        return None;
    }
    let len = dot(n, n).sqrt();
    let nu = [n[0] / len, n[1] / len, n[2] / len];
    // A basis (u, v) of the plane with u × v = n.
    let helper = if nu[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let u = {
        let c = cross(&helper, &nu);
        let l = dot(&c, &c).sqrt();
        [c[0] / l, c[1] / l, c[2] / l]
    };
    let v = cross(&nu, &u);
    let m = pts.len() as f64;
    let mut c = [0.0; 3];
    for p in pts {
        for i in 0..3 {
            c[i] += p[i] / m;
        }
    }
    let mut keyed: Vec<(f64, [f64; 3])> = pts
        .iter()
        .map(|p| {
            let d = sub(p, &c);
            (dot(&d, &v).atan2(dot(&d, &u)), *p)
        })
        .collect();
    keyed.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Drop repeats (a corner on the plane is reported by every face around it).
    let mut poly: Vec<[f64; 3]> = Vec::with_capacity(keyed.len());
    for (_, p) in keyed {
        let close = |q: &[f64; 3]| {
            let d = sub(&p, q);
            dot(&d, &d).sqrt() <= tol
        };
        if poly.last().is_some_and(close) {
            continue;
        }
        poly.push(p);
    }
    while poly.len() > 1 && {
        let d = sub(&poly[0], &poly[poly.len() - 1]);
        dot(&d, &d).sqrt() <= tol
    } {
        poly.pop();
    }
    if poly.len() < 3 {
        return None;
    }
    Some(poly)
}

/// Volume of the convex polyhedron (`corners`, `faces` counter-clockwise seen from outside)
/// inside every half-space of `planes`.
///
/// Planes that leave every corner inside are skipped, and a plane with every corner outside
/// gives 0 at once, so a polyhedron far from a region's boundary costs one pass over its
/// corners per plane. Points within 10⁻¹² of the polyhedron's extent of a plane count as on it.
pub fn clipped_volume(corners: &[[f64; 3]], faces: &[Vec<usize>], planes: &[HalfSpace]) -> f64 {
    if corners.is_empty() {
        return 0.0;
    }
    let mut lo = corners[0];
    let mut hi = corners[0];
    for c in corners {
        for i in 0..3 {
            lo[i] = lo[i].min(c[i]);
            hi[i] = hi[i].max(c[i]);
        }
    }
    let extent = dot(&sub(&hi, &lo), &sub(&hi, &lo)).sqrt();
    let tol = 1e-12 * extent.max(f64::MIN_POSITIVE);
    let mut polys: Vec<Vec<[f64; 3]>> = faces
        .iter()
        .map(|f| f.iter().filter_map(|&i| corners.get(i).copied()).collect())
        .collect();
    for h in planes {
        let eps = tol * dot(&h.n, &h.n).sqrt();
        let mut any_out = false;
        let mut any_in = false;
        for p in &polys {
            for x in p {
                let v = h.eval(x);
                any_out |= v > eps;
                any_in |= v < -eps;
            }
        }
        if !any_out {
            continue;
        }
        if !any_in {
            return 0.0;
        }
        polys = clip_once(polys, h, tol);
        if polys.len() < 4 {
            return 0.0;
        }
    }
    polygons_volume(&polys).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube(lo: [f64; 3], side: f64) -> (Vec<[f64; 3]>, Vec<Vec<usize>>) {
        let [x, y, z] = lo;
        let s = side;
        let c = vec![
            [x, y, z],
            [x + s, y, z],
            [x + s, y + s, z],
            [x, y + s, z],
            [x, y, z + s],
            [x + s, y, z + s],
            [x + s, y + s, z + s],
            [x, y + s, z + s],
        ];
        let f = vec![
            vec![0, 3, 2, 1],
            vec![4, 5, 6, 7],
            vec![0, 1, 5, 4],
            vec![1, 2, 6, 5],
            vec![2, 3, 7, 6],
            vec![3, 0, 4, 7],
        ];
        (c, f)
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs().max(1e-300)
    }

    #[test]
    fn a_polyhedron_inside_or_outside_keeps_its_volume_or_none() {
        let (c, f) = cube([0.0; 3], 2.0);
        let inside = Region::aabb([-1.0; 3], [3.0; 3]);
        assert!(close(clipped_volume(&c, &f, &inside.planes), 8.0, 1e-14));
        let outside = Region::aabb([5.0; 3], [6.0; 3]);
        assert_eq!(clipped_volume(&c, &f, &outside.planes), 0.0);
        // A box that only touches a face: nothing inside.
        let touching = Region::aabb([2.0, 0.0, 0.0], [3.0, 2.0, 2.0]);
        assert!(clipped_volume(&c, &f, &touching.planes).abs() < 1e-14);
        // No planes: the polyhedron's own volume (as the unclipped divergence sum).
        assert!(close(clipped_volume(&c, &f, &[]), 8.0, 1e-14));
    }

    #[test]
    fn a_cube_cut_by_an_axis_box_keeps_the_overlap() {
        let (c, f) = cube([0.0; 3], 1.0);
        let r = Region::aabb([0.25, -1.0, 0.5], [2.0, 0.6, 0.9]);
        // 0.75 × 0.6 × 0.4
        assert!(close(clipped_volume(&c, &f, &r.planes), 0.18, 1e-13));
    }

    /// A unit cube cut by x + y + z ≤ t: the kept volume is the CDF of the sum of three
    /// uniforms (Irwin–Hall): t³/6 for t ≤ 1, and 1 − (3 − t)³/6 for t ≥ 2; for 1 ≤ t ≤ 2
    /// (t³ − 3(t − 1)³)/6, the hexagonal cut at t = 1.5 giving 1/2.
    #[test]
    fn a_cube_cut_by_an_oblique_plane_matches_the_irwin_hall_volume() {
        let (c, f) = cube([0.0; 3], 1.0);
        for t in [0.3, 1.0, 1.2, 1.5, 1.9, 2.0, 2.7] {
            let want = if t <= 1.0 {
                t * t * t / 6.0
            } else if t <= 2.0 {
                (t * t * t - 3.0 * (t - 1.0f64).powi(3)) / 6.0
            } else {
                1.0 - (3.0 - t).powi(3) / 6.0
            };
            // The normal need not be of unit length.
            let h = HalfSpace {
                n: [2.0, 2.0, 2.0],
                d: 2.0 * t,
            };
            let v = clipped_volume(&c, &f, &[h]);
            assert!(close(v, want, 1e-12), "t = {t}: {v} against {want}");
            // The other side holds the rest.
            let other = HalfSpace {
                n: [-1.0, -1.0, -1.0],
                d: -t,
            };
            let w = clipped_volume(&c, &f, &[other]);
            assert!(close(v + w, 1.0, 1e-12), "t = {t}: {v} + {w}");
        }
    }

    /// The corner tetrahedron x, y, z ≥ 0, x/a + y/b + z/c ≤ 1 cut from a box: abc/6; then the
    /// tetrahedron (as its own polyhedron) cut by z ≤ h keeps abc/6 (1 − (1 − h/c)³).
    #[test]
    fn a_tetrahedron_corner_and_its_slices() {
        let (a, b, c) = (1.0, 2.0, 3.0);
        let (cc, f) = cube([0.0; 3], 4.0);
        let h = HalfSpace {
            n: [1.0 / a, 1.0 / b, 1.0 / c],
            d: 1.0,
        };
        let v = clipped_volume(&cc, &f, &[h]);
        assert!(close(v, a * b * c / 6.0, 1e-12), "{v}");
        let corners = vec![[0.0, 0.0, 0.0], [a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]];
        let faces = vec![vec![0, 2, 1], vec![0, 1, 3], vec![0, 3, 2], vec![1, 2, 3]];
        for hz in [0.5, 1.5, 2.9] {
            let v = clipped_volume(
                &corners,
                &faces,
                &[HalfSpace {
                    n: [0.0, 0.0, 1.0],
                    d: hz,
                }],
            );
            let want = a * b * c / 6.0 * (1.0 - (1.0 - hz / c).powi(3));
            assert!(close(v, want, 1e-12), "z ≤ {hz}: {v} against {want}");
        }
    }

    /// Successive planes: a cube cut by the eight octant boxes gives eight pieces that add up
    /// to the cube, and a rotated cube inside a slab keeps the slab's share.
    #[test]
    fn pieces_of_a_partition_add_up() {
        let (c, f) = cube([-0.3, -0.2, -0.45], 1.0);
        let mut sum = 0.0;
        for i in 0..8 {
            let lo = [
                if i & 1 == 0 { -5.0 } else { 0.1 },
                if i & 2 == 0 { -5.0 } else { 0.05 },
                if i & 4 == 0 { -5.0 } else { -0.07 },
            ];
            let hi = [
                if i & 1 == 0 { 0.1 } else { 5.0 },
                if i & 2 == 0 { 0.05 } else { 5.0 },
                if i & 4 == 0 { -0.07 } else { 5.0 },
            ];
            let v = clipped_volume(&c, &f, &Region::aabb(lo, hi).planes);
            assert!(v > 0.0);
            sum += v;
        }
        assert!(close(sum, 1.0, 1e-12), "{sum}");
        // The octant x ≥ 0.1, y ≥ 0.05, z ≥ −0.07 of the cube [−0.3, 0.7] × [−0.2, 0.8] ×
        // [−0.45, 0.55]: 0.6 × 0.75 × 0.62.
        let v = clipped_volume(
            &c,
            &f,
            &Region::aabb([0.1, 0.05, -0.07], [5.0, 5.0, 5.0]).planes,
        );
        assert!(close(v, 0.6 * 0.75 * 0.62, 1e-12), "{v}");
    }

    /// A cube well inside a cylinder keeps its volume; a cube covering the disc keeps π r² h,
    /// half and quarter discs and a strip of the disc keep their areas × h, all to the
    /// polygon's stated 10⁻⁵ of the disc.
    #[test]
    fn a_cylinder_region_is_the_disc_to_its_stated_accuracy() {
        let r = 0.15;
        let cyl = Region::cylinder(0.4, 0.5, r, 0.1, 0.7);
        assert!(close(cyl.volume, std::f64::consts::PI * r * r * 0.6, 1e-15));
        let (c, f) = cube([0.35, 0.45, 0.2], 0.1);
        assert!(close(clipped_volume(&c, &f, &cyl.planes), 1e-3, 1e-12));
        // A large cube covering the cylinder in x and y, between z = 0 and 1: π r² × 0.6.
        let (c, f) = cube([0.4 - 0.5, 0.5 - 0.5, 0.0], 1.0);
        let v = clipped_volume(&c, &f, &cyl.planes);
        assert!(close(v, cyl.volume, 1e-5), "{v} against {}", cyl.volume);
        // Half a disc: the cube [0.4, 1.4] in x cuts the cylinder through its axis.
        let (c, f) = cube([0.4, 0.0, 0.0], 1.0);
        let v = clipped_volume(&c, &f, &cyl.planes);
        assert!(close(v, cyl.volume / 2.0, 1e-5), "{v}");
        // A quarter: the cube [0.4, 1.4] × [0.5, 1.5] (a corner on the axis).
        let (c, f) = cube([0.4, 0.5, 0.0], 1.0);
        let v = clipped_volume(&c, &f, &cyl.planes);
        assert!(close(v, cyl.volume / 4.0, 1e-5), "{v}");
        // The strip x ∈ [0.4 + a, 0.4 + b] of the disc: ∫ 2√(r² − x²) dx from a to b, × 0.6.
        let seg = |x: f64| x * (r * r - x * x).sqrt() + r * r * (x / r).asin();
        let (a, b) = (0.05, 0.12);
        let want = (seg(b) - seg(a)) * 0.6;
        let slab = [
            HalfSpace {
                n: [1.0, 0.0, 0.0],
                d: 0.4 + b,
            },
            HalfSpace {
                n: [-1.0, 0.0, 0.0],
                d: -(0.4 + a),
            },
        ];
        let (c, f) = cube([-0.1, -0.1, 0.0], 1.0);
        let mut planes = cyl.planes.clone();
        planes.extend_from_slice(&slab);
        let v = clipped_volume(&c, &f, &planes);
        // The slab's strip has area ~1.3·10⁻² m²; the polygon's error stays below 10⁻⁵ of
        // the disc's area, i.e. ~7·10⁻⁷ m² here: 10⁻⁴ relative to the strip.
        assert!(close(v, want, 1e-4), "{v} against {want}");
    }

    /// A rotated, many-faced convex polyhedron (library 2's first stone, AI 570) cut by
    /// oblique planes: the two sides of each plane add up to the whole, the whole matches the
    /// mass-property volume, and the kept side grows as the plane moves out.
    #[test]
    fn a_library_stone_split_by_planes_adds_up() {
        let lib = crate::shape::Library::read(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/libraries/lib02.lib"
        )))
        .expect("libraries/lib02.lib");
        let p = &lib.particles[0].shape;
        let rot =
            nalgebra::UnitQuaternion::from_scaled_axis(crate::geom::Vec3::new(0.3, -1.1, 0.7));
        let corners: Vec<[f64; 3]> = p
            .corners
            .iter()
            .map(|c| {
                let x = rot * c * 0.05 + crate::geom::Vec3::new(0.2, 0.3, 0.4);
                [x.x, x.y, x.z]
            })
            .collect();
        let whole = crate::geom::mass::mass_properties(p).volume * 0.05f64.powi(3);
        assert!(close(clipped_volume(&corners, &p.faces, &[]), whole, 1e-12));
        let mut last = 0.0;
        for d in [-0.5, -0.2, 0.0, 0.1, 0.45] {
            let n = [0.3, -0.5, 0.8];
            let nc = dot(&n, &[0.2, 0.3, 0.4]);
            let h = HalfSpace {
                n,
                d: nc + d * 0.05,
            };
            let g = HalfSpace {
                n: [-n[0], -n[1], -n[2]],
                d: -(nc + d * 0.05),
            };
            let (a, b) = (
                clipped_volume(&corners, &p.faces, &[h]),
                clipped_volume(&corners, &p.faces, &[g]),
            );
            assert!(
                close(a + b, whole, 1e-12),
                "d = {d}: {a} + {b} against {whole}"
            );
            assert!(a > last && b > 0.0, "d = {d}: {a} after {last}");
            last = a;
        }
    }
}

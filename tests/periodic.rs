//! Periodic boundaries (PBND, engine.md §4.9; issue 19 point 2): a block that leaves the cell
//! enters at the other side with its motion and its contacts, and a periodic slice of a row of
//! blocks carries the loads of the middle of a wide rigid-walled row.

use bloks3d::engine::{BlockSpec, ContactSpec, InitParams, MaterialSpec, Other, World};
use bloks3d::geom::hull::convex_hull;
use bloks3d::geom::{Polyhedron, Vec3};
use nalgebra::UnitQuaternion;

const RHO: f64 = 2600.0;
const C: f64 = 100.0;

/// A world of 1 m blocks: material 0 the blocks, material 1 the floor and walls, with the
/// friction of block–block and block–floor pairs given.
fn world(g: Vec3, mu_blocks: f64, mu_floor: f64, ctdgrt: f64, gldgrt: f64) -> World {
    let init = InitParams {
        gravity: g,
        esizmn: 1.0,
        esizmx: 1.0,
        bsizmn: 1.0,
        bsizav: 1.0,
        ctdgrt,
        gldgrt,
        frac: 0.1,
        power2: 1.0,
        cells: [20, 20, 20],
        bsize: 10.0,
    };
    let mat = MaterialSpec::new(1e9, 0.25, RHO * g.norm());
    World::new(
        init,
        &[mat, mat],
        &[
            ContactSpec::new(1e8, 5e7, mu_blocks),
            ContactSpec::new(1e8, 5e7, mu_floor),
            ContactSpec::new(1e8, 5e7, mu_floor),
        ],
    )
    .expect("world")
}

fn add(w: &mut World, at: Vec3, turn_about_y: f64) -> usize {
    add_cube(w, 1.0, at, turn_about_y)
}

fn add_cube(w: &mut World, a: f64, at: Vec3, turn_about_y: f64) -> usize {
    w.add_block(BlockSpec {
        shape: Polyhedron::cuboid(a, a, a).expect("cube"),
        position: at,
        rotation: UnitQuaternion::from_axis_angle(&Vec3::y_axis(), turn_about_y),
        material: 0,
        fixed: false,
        prototype: None,
    })
    .expect("block")
}

/// The pair force of the real contact between blocks `i` and `j`, if they touch.
fn pair_force(w: &World, i: usize, j: usize) -> Option<(f64, Vec3)> {
    let (a, b) = (i.min(j), i.max(j));
    w.contacts()
        .find(|c| c.a == a && c.b == Other::Block(b as u32))
        .map(|c| (c.normal_sum, if a == i { c.force_a } else { -c.force_a }))
}

/// The floor's vertical reaction on block `i` (plane 0).
fn floor_reaction(w: &World, i: usize) -> f64 {
    w.contacts()
        .filter(|c| c.a == i && c.b == Other::Plane(0))
        .map(|c| c.force_a.z)
        .sum()
}

/// What [`slide`] records: the upper cube's pair normal force at every cycle, each cube's
/// unwrapped centroid x, how often each was wrapped, and the cycles whose stack contact lay
/// across the boundary.
struct Slide {
    normal: Vec<f64>,
    unwrapped: [f64; 2],
    masses: [f64; 2],
    wraps: [u32; 2],
    across: u32,
    t: f64,
    v_low: f64,
}

/// A 0.8 m cube stacked off-centre on a 1 m cube, the pair on a frictionless floor under
/// gravity tilted along x (g_x = 1 m/s²), from x = C + 1.2 for 2.4 s: through the periodic
/// boundary at x = C + 2 of the cell [C − 2, C + 2) when `periodic`, along an unbounded
/// floor otherwise. With the dashpots of each pair's own mass and the blocks' step (CDMP, DTBK).
fn slide(periodic: bool) -> Slide {
    let g = Vec3::new(1.0, 0.0, -9.81);
    let mut w = world(g, 0.5, 0.0, 0.2, 0.0);
    w.add_plane(1, Vec3::new(C, C, C), Vec3::z(), vec![])
        .expect("floor");
    // At their rest overlaps: 4 points of kn + K1 each carry the weight above them.
    let p = w.pairs().props[0];
    let m_top = RHO * 0.512;
    let d1 = (RHO + m_top) * 9.81 / (4.0 * (p.kn + p.k1));
    let d2 = m_top * 9.81 / (4.0 * (p.kn + p.k1));
    let x0 = [C + 1.2, C + 1.45];
    let low = add(&mut w, Vec3::new(x0[0], C, C + 0.5 - d1), 0.0);
    let top = add_cube(&mut w, 0.8, Vec3::new(x0[1], C, C + 1.4 - d1 - d2), 0.0);
    if periodic {
        w.set_periodic(0, Some((C - 2.0, C + 2.0)))
            .expect("periodic");
    }
    w.set_pair_dashpots(0.5).expect("cdmp");
    w.set_time_step_from_blocks(0.9, 4.0).expect("dtbk");
    w.begin_run();
    let dt = w.dt();
    let n = (2.4 / dt) as u64;
    let mut r = Slide {
        normal: Vec::new(),
        unwrapped: x0,
        masses: [w.blocks()[low].mass, w.blocks()[top].mass],
        wraps: [0; 2],
        across: 0,
        t: n as f64 * dt,
        v_low: 0.0,
    };
    let mut last = x0;
    for _ in 0..n {
        w.run(1, |_| true).expect("run");
        for (s, &i) in [low, top].iter().enumerate() {
            let x = w.blocks()[i].position.x;
            if periodic {
                assert!((C - 2.0..C + 2.0).contains(&x), "block {i} at x = {x}");
            }
            if x < last[s] - 2.0 {
                r.wraps[s] += 1;
                r.unwrapped[s] += x + 4.0 - last[s];
            } else {
                r.unwrapped[s] += x - last[s];
            }
            last[s] = x;
        }
        if (w.blocks()[low].position.x - w.blocks()[top].position.x).abs() > 2.0 {
            r.across += 1;
        }
        let (fn_sum, _) = pair_force(&w, low, top).expect("the stacked cubes stay in contact");
        r.normal.push(fn_sum);
    }
    r.v_low = w.blocks()[low].velocity.x;
    r
}

/// Crossing a periodic boundary changes nothing but the coordinates: each cube is wrapped
/// back into the cell once, its stack contact is carried through the cycles when it lies
/// across the boundary, and the contact force at every cycle and the unwrapped motion are
/// those of the same stack on an unbounded floor, to rounding. The floor is frictionless, so
/// the centre of mass accelerates at g_x exactly: Σm·x / Σm = x0 + ½·g_x·t² (with the
/// first-step halving the leapfrog gives it to rounding, Eq. 2.15–2.17). The energy guard
/// (on) sees the potential energy the jumps change balanced by the ledger.
#[test]
fn a_block_leaving_one_side_enters_the_other_with_its_contacts() {
    let per = slide(true);
    let open = slide(false);
    assert_eq!(per.wraps, [1, 1], "each cube crosses the boundary once");
    assert_eq!(open.wraps, [0, 0]);
    assert!(
        per.across > 100,
        "only {} cycles had the contact across the boundary",
        per.across
    );
    let weight = per.masses[1] * 9.81;
    let worst = per
        .normal
        .iter()
        .zip(&open.normal)
        .map(|(a, b)| (a - b).abs() / weight)
        .fold(0.0, f64::max);
    assert!(
        worst < 1e-6,
        "contact forces differ by {worst} of the weight"
    );
    for s in 0..2 {
        assert!((per.unwrapped[s] - open.unwrapped[s]).abs() < 1e-9);
    }
    let mass = per.masses[0] + per.masses[1];
    let x_mean = (per.masses[0] * per.unwrapped[0] + per.masses[1] * per.unwrapped[1]) / mass;
    let x0_mean = (per.masses[0] * (C + 1.2) + per.masses[1] * (C + 1.45)) / mass;
    let want = x0_mean + 0.5 * per.t * per.t;
    assert!(
        (x_mean - want).abs() < 1e-6,
        "centre of mass at {x_mean}, x0 + g t²/2 = {want}"
    );
    assert!((per.v_low - open.v_low).abs() < 1e-9);
}

/// The faces of the wedge [`wedge`] make this angle with the horizontal.
const WEDGE_DEG: f64 = 30.0;

/// A 1 m long prism whose cross-section (x–z) is a triangle with its apex down: top side 1 m,
/// the two lower faces at [`WEDGE_DEG`] to the horizontal.
fn wedge() -> Polyhedron {
    let t = 0.5 * WEDGE_DEG.to_radians().tan();
    let mut pts = Vec::new();
    for y in [-0.5, 0.5] {
        pts.push(Vec3::new(-0.5, y, 0.0));
        pts.push(Vec3::new(0.5, y, 0.0));
        pts.push(Vec3::new(0.0, y, -t));
    }
    convex_hull(&pts).expect("wedge hull")
}

/// The cube–wedge row: 1 m cubes on a frictional floor with pitch p = 1.2 m, and in each gap a
/// wedge ([`wedge`]) resting frictionless on the two top edges beside it. Returns the world,
/// the cube indices and the wedge indices.
fn cube_wedge_row(
    n_cubes: usize,
    wedges: &[f64],
    x_first: f64,
    periodic: Option<(f64, f64)>,
    walls: bool,
) -> (World, Vec<usize>, Vec<usize>) {
    let g = Vec3::new(0.0, 0.0, -9.81);
    let mut w = world(g, 0.0, 0.5, 0.2, 0.3);
    w.add_plane(1, Vec3::new(C, C, C), Vec3::z(), vec![])
        .expect("floor");
    let pitch = 1.2;
    if walls {
        let (lo, hi) = (x_first - 0.5, x_first + (n_cubes - 1) as f64 * pitch + 0.5);
        w.add_plane(1, Vec3::new(lo, C, C), Vec3::x(), vec![])
            .expect("wall");
        w.add_plane(1, Vec3::new(hi, C, C), -Vec3::x(), vec![])
            .expect("wall");
    }
    let cubes: Vec<usize> = (0..n_cubes)
        .map(|i| {
            add(
                &mut w,
                Vec3::new(x_first + i as f64 * pitch, C, C + 0.5),
                0.0,
            )
        })
        .collect();
    // The wedge's lower faces meet the top edges 0.1 m either side of the gap's middle; its
    // centroid is 2/3 of its depth above the apex. Dropped from 1 mm above.
    let tan = WEDGE_DEG.to_radians().tan();
    let depth = 0.5 * tan;
    let z = C + 1.0 - 0.1 * tan + 2.0 * depth / 3.0 + 1e-3;
    let ws: Vec<usize> = wedges
        .iter()
        .map(|&x| {
            w.add_block(BlockSpec {
                shape: wedge(),
                position: Vec3::new(x, C, z),
                rotation: UnitQuaternion::identity(),
                material: 0,
                fixed: false,
                prototype: None,
            })
            .expect("wedge")
        })
        .collect();
    if let Some(cell) = periodic {
        w.set_periodic(0, Some(cell)).expect("periodic");
    }
    // The wedges are light against the cubes' stiffness: dashpots of each pair's own mass and
    // the step of the blocks' eccentric response (CDMP, DTBK) bring them to rest in 3 s.
    w.set_pair_dashpots(0.7).expect("cdmp");
    w.set_time_step_from_blocks(0.9, 2.0).expect("dtbk");
    w.begin_run();
    (w, cubes, ws)
}

/// A periodic cell of three cubes and three wedges, one wedge on the boundary (resting on the
/// first cube and on the image of the last), carries what the middle of a nine-cube row
/// between rigid walls carries. Statics of a frictionless wedge whose faces make θ = 30° with
/// the horizontal: each face presses on its edge with N = W/(2·cos θ) (W the wedge's weight,
/// the normal θ from the vertical), the floor carries a cube's weight plus one wedge's, and the
/// lateral pushes N·sin θ on a cube cancel. The periodic cell and the wide row's middle agree
/// on all of it, and the wedges sit at the same height.
#[test]
fn a_periodic_slice_matches_the_middle_of_a_wide_walled_row() {
    let p = 1.2;
    let x0 = C - 1.5 * p;
    // Periodic cell [x0 − p/2, x0 + 2.5p): cubes at x0, x0 + p, x0 + 2p; wedges at
    // x0 − p/2 (on the boundary), x0 + p/2, x0 + 1.5p.
    let (mut per, pc, pw) = cube_wedge_row(
        3,
        &[x0 - 0.5 * p, x0 + 0.5 * p, x0 + 1.5 * p],
        x0,
        Some((x0 - 0.5 * p, x0 + 2.5 * p)),
        false,
    );
    // Wide row: nine cubes from x0 − 3p, eight wedges between them, walls at the ends.
    let xw = x0 - 3.0 * p;
    let wide_w: Vec<f64> = (0..8).map(|i| xw + (i as f64 + 0.5) * p).collect();
    let (mut wide, wc, ww) = cube_wedge_row(9, &wide_w, xw, None, true);
    let n = (3.0 / per.dt()) as u64;
    per.run(n, |_| true).expect("periodic run");
    wide.run(n, |_| true).expect("wide run");
    let cube_weight = RHO * 9.81;
    let wedge_weight = per.blocks()[pw[0]].mass * 9.81;
    let theta = WEDGE_DEG.to_radians();
    let want_n = wedge_weight / (2.0 * theta.cos());
    // The periodic cube at x0 + p between wedges pw[1], pw[2]; the wide row's middle cube
    // wc[4] (at x0 + p) between ww[3], ww[4].
    let cases = [
        (&per, pc[1], [pw[1], pw[2]]),
        (&wide, wc[4], [ww[3], ww[4]]),
    ];
    let mut heights = Vec::new();
    for (w, cube, ws) in cases {
        for d in ws {
            let (fn_sum, f) = pair_force(w, cube, d).expect("wedge on cube");
            assert!(
                (fn_sum - want_n).abs() < 0.01 * want_n,
                "N = {fn_sum}, W/(2 cos θ) = {want_n}"
            );
            assert!((f.norm() - want_n).abs() < 0.01 * want_n);
            assert!(
                (f.x.abs() - want_n * theta.sin()).abs() < 0.01 * want_n,
                "lateral push {} against N sin θ = {}",
                f.x,
                want_n * theta.sin()
            );
            heights.push(w.blocks()[d].position.z);
        }
        let floor = floor_reaction(w, cube);
        let want_floor = cube_weight + wedge_weight;
        assert!(
            (floor - want_floor).abs() < 0.01 * want_floor,
            "floor carries {floor}, want {want_floor}"
        );
        let lateral: f64 = ws
            .iter()
            .map(|&d| pair_force(w, cube, d).map_or(0.0, |(_, f)| f.x))
            .sum();
        assert!(lateral.abs() < 1e-3 * want_n, "net lateral push {lateral}");
    }
    // The wedge on the periodic boundary rests on both its cubes too.
    let (fa, _) = pair_force(&per, pc[0], pw[0]).expect("boundary wedge on the first cube");
    let (fb, _) = pair_force(&per, pc[2], pw[0]).expect("boundary wedge on the last cube");
    assert!((fa - want_n).abs() < 0.01 * want_n && (fb - want_n).abs() < 0.01 * want_n);
    for h in &heights {
        assert!(
            (h - heights[0]).abs() < 1e-7,
            "wedge heights {heights:?} differ"
        );
    }
}

/// The neighbour search with periodic axes (ghosts of the blocks near a boundary, then one slot
/// per pair) finds exactly the pairs whose bounding spheres, grown by the skin, overlap at the
/// nearest image: a jittered lattice of cubes of two sizes in a cell periodic along x and y,
/// against all pairs by brute force.
#[test]
fn the_candidate_pairs_are_those_near_at_the_nearest_image() {
    let mut w = world(Vec3::new(0.0, 0.0, -9.81), 0.5, 0.5, 0.0, 0.0);
    let (lo, l) = (C - 3.0, 6.0);
    let mut seed = 99u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for i in 0..4 {
        for j in 0..4 {
            for k in 0..3 {
                let at = Vec3::new(
                    lo + 0.75 + 1.5 * i as f64 + 0.3 * (rnd() - 0.5),
                    lo + 0.75 + 1.5 * j as f64 + 0.3 * (rnd() - 0.5),
                    C + 1.5 * k as f64,
                );
                let a = if (i + j + k) % 3 == 0 { 1.0 } else { 0.6 };
                add_cube(&mut w, a, at, rnd());
            }
        }
    }
    for d in 0..2 {
        w.set_periodic(d, Some((lo, lo + l))).expect("periodic");
    }
    w.begin_run();
    w.run(1, |_| true).expect("run");
    let skin = w.params().skin;
    let bs = w.blocks();
    let mut want = Vec::new();
    for a in 0..bs.len() {
        for b in a + 1..bs.len() {
            let mut dv = bs[a].position - bs[b].position;
            for d in 0..2 {
                dv[d] -= (dv[d] / l).round() * l;
            }
            let r = bs[a].radius + bs[b].radius + skin;
            if dv.norm_squared() <= r * r {
                want.push((a, b));
            }
        }
    }
    let got: Vec<(usize, usize)> = w
        .slots()
        .iter()
        .filter_map(|s| match s.b {
            Other::Block(j) => Some((s.a as usize, j as usize)),
            Other::Plane(_) => None,
        })
        .collect();
    let crossing = want
        .iter()
        .filter(|&&(a, b)| (0..2).any(|d| (bs[a].position[d] - bs[b].position[d]).abs() > 0.5 * l))
        .count();
    assert!(crossing >= 5, "only {crossing} pairs across the boundaries");
    assert_eq!(got, want);
}

/// The widths of the blocks are checked against the period: a cell so short that a pair could
/// touch through two images is refused with the blocks named.
#[test]
fn a_period_too_short_for_the_blocks_is_refused() {
    let mut w = world(Vec3::new(0.0, 0.0, -9.81), 0.5, 0.5, 0.0, 0.0);
    add(&mut w, Vec3::new(C, C, C), 0.0);
    add(&mut w, Vec3::new(C + 1.0, C, C), 0.0);
    w.set_periodic(0, Some((C - 1.0, C + 1.0))).expect("set");
    w.begin_run();
    let e = w.run(1, |_| true).expect_err("refused").to_string();
    assert!(
        e.contains("periodic axis x") && e.contains("half the period"),
        "{e}"
    );
    assert!(w.set_periodic(3, Some((0.0, 1.0))).is_err());
    assert!(w.set_periodic(0, Some((1.0, 1.0))).is_err());
}

mod common;
use common::{hash_of, run_cmd};

/// The periodic drop deck (`decks/drop-quick-periodic.deck`: 64 stones on a slippery floor,
/// x and y periodic, gravity tilted) end to end: one and two threads give the same state;
/// a resume from the restart in the middle of the RUNN gives the same state and history as
/// the straight run (the periodic axes are in the restart, format version 7); at the end
/// every stone's centroid is inside the cell, and some stones touch across a boundary.
#[test]
fn the_periodic_drop_deck_resumes_bit_exactly_and_keeps_its_stones_in_the_cell() {
    use bloks3d::commands::session::RestartPayload;
    use bloks3d::io::restart;
    let deck = "decks/drop-quick-periodic.deck";
    let tmp = tempfile::tempdir().unwrap();
    let dir = |n: &str| tmp.path().join(n).to_str().unwrap().to_string();
    let (one, two, resumed) = (dir("one"), dir("two"), dir("resumed"));
    let (code, out1, err) = run_cmd(&["run", deck, "--out", &one, "--quiet", "--threads", "1"]);
    assert_eq!(code, 0, "{err}");
    let (code, out2, err) = run_cmd(&["run", deck, "--out", &two, "--quiet", "--threads", "2"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(hash_of(&out1), hash_of(&out2), "threads changed the result");
    // Resume from the middle of the RUNN into a copy of the run folder up to that point.
    std::fs::create_dir_all(&resumed).unwrap();
    let mid = tmp.path().join("one/drop-quick-periodic_10000");
    let (code, out3, err) = run_cmd(&[
        "resume",
        mid.to_str().unwrap(),
        "--deck",
        deck,
        "--out",
        &resumed,
        "--quiet",
    ]);
    assert_eq!(code, 0, "resume failed: {err}");
    assert_eq!(
        hash_of(&out3),
        hash_of(&out1),
        "the resume changed the result"
    );
    let rows = |d: &str| {
        std::fs::read_to_string(std::path::Path::new(d).join("history.csv"))
            .unwrap()
            .lines()
            .filter(|l| l.split(',').next().and_then(|c| c.parse::<u64>().ok()) > Some(10000))
            .map(String::from)
            .collect::<Vec<_>>()
    };
    assert_eq!(rows(&one), rows(&resumed));
    // The final state.
    let last = tmp.path().join("one/drop-quick-periodic_20000");
    let (_, payload): (_, RestartPayload) = restart::read(&last).expect("restart reads");
    let w = payload.world.as_ref().expect("a world");
    let (lo, hi) = (0.28, 0.52);
    for d in 0..2 {
        assert_eq!(
            w.periodic().axes[d],
            Some((lo, hi)),
            "the restart keeps PBND"
        );
    }
    assert_eq!(w.block_count(), 64, "no stone lost");
    for b in w.blocks() {
        for d in 0..2 {
            assert!(
                (lo..hi).contains(&b.position[d]),
                "centroid {:?} outside the cell",
                b.position
            );
        }
    }
    // Contacts across a boundary, over the restarts of the run.
    let mut across = 0;
    for k in 1..=8 {
        let p = tmp
            .path()
            .join(format!("one/drop-quick-periodic_{}", 2500 * k));
        let (_, payload): (_, RestartPayload) = restart::read(&p).expect("restart reads");
        let w = payload.world.as_ref().expect("a world");
        across += w
            .slots()
            .iter()
            .filter(|s| s.touching())
            .filter(|s| match s.b {
                Other::Block(j) => {
                    let pa = w.blocks()[s.a as usize].position;
                    let pb = w.blocks()[j as usize].position;
                    (0..2).any(|d| (pa[d] - pb[d]).abs() > 0.5 * (hi - lo))
                }
                Other::Plane(_) => false,
            })
            .count();
    }
    assert!(
        across > 0,
        "no contact across a periodic boundary in any restart"
    );
}

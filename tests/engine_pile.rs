//! Many-block behaviour: the cell-grid neighbour search never misses a contact (compared with
//! brute-force all-pairs detection at every step), bit-identical results on 1, 2 and 4 threads,
//! a bit-exact continuation from the serialised state, and a stack of three blocks.
//! Long variants: `cargo test --test engine_pile -- --ignored`.

use bloks3d::contact::wall::{WallPlane, detect_wall};
use bloks3d::contact::{ContactGeometry, ContactState, DetectParams, PosedBlock, detect_pair};
use bloks3d::engine::scenario::{PileSpec, dropped_pile};
use bloks3d::engine::{BlockSpec, ContactSpec, InitParams, MaterialSpec, Other, World};
use bloks3d::geom::Polyhedron;
use bloks3d::geom::Vec3;
use nalgebra::UnitQuaternion;
use std::collections::BTreeSet;

/// Every pair in real contact by brute force (all block pairs whose bounding spheres meet —
/// the sphere holds every corner, so others cannot touch — and every block–plane pair), with
/// cold detection; compared with the engine's contacts.
fn brute_force_contacts(w: &World) -> BTreeSet<(usize, Other)> {
    let mut out = BTreeSet::new();
    let mut params = DetectParams::new(w.params().consts.tolctc, w.params().init.frac);
    params.method = w.params().cp_method;
    let n = w.blocks().len();
    for i in 0..n {
        let a = &w.blocks()[i];
        if !a.alive {
            continue;
        }
        for j in i + 1..n {
            let b = &w.blocks()[j];
            if !b.alive || (a.fixed && b.fixed) {
                continue;
            }
            let r = a.radius + b.radius;
            if (a.position - b.position).norm_squared() > r * r {
                continue;
            }
            let pa = PosedBlock::new(&a.shape, &a.world_corners, a.position, a.radius);
            let pb = PosedBlock::new(&b.shape, &b.world_corners, b.position, b.radius);
            let o = detect_pair(&pa, &pb, None, &params);
            if o.state == ContactState::Real && o.geometry.points.iter().any(|p| p.overlap < 0.0) {
                out.insert((i, Other::Block(j as u32)));
            }
        }
        if a.fixed {
            continue;
        }
        for (k, p) in w.planes().iter().enumerate() {
            if !p.alive {
                continue;
            }
            let mut g = ContactGeometry {
                plane: bloks3d::contact::CommonPlane {
                    normal: p.normal,
                    point: p.point,
                },
                gap: 0.0,
                points: Default::default(),
            };
            let wall = WallPlane {
                point: p.point,
                normal: p.normal,
            };
            if detect_wall(&a.world_corners, &a.position, &wall, params.tolctc, &mut g)
                && !g.points.is_empty()
            {
                out.insert((i, Other::Plane(k as u32)));
            }
        }
    }
    out
}

/// Runs the pile and compares the engine's contact set with brute force at every step.
/// Strict: every brute-force contact is among the engine's candidate pairs (the neighbour
/// search never misses one). The contact sets themselves may differ only where the engine's
/// warm-started search and the cold one disagree on a barely touching pair: such pairs must be
/// shallow (< 1e-3 of the smallest stone) and rare (< 1% of the contacts seen).
fn grid_never_misses(blocks: usize, steps: u64) {
    let mut w = dropped_pile(&PileSpec {
        blocks,
        gravity: 200.0,
        kn: 2e6,
        agitation: 0.2,
        drop_speed: 0.5,
        gldgrt: 0.02,
        ..PileSpec::default()
    })
    .expect("pile");
    w.begin_run();
    let mut max_contacts = 0;
    let mut seen = 0usize;
    let mut disagree = 0usize;
    for step in 0..steps {
        w.step().expect("step");
        let engine: BTreeSet<(usize, Other)> = w
            .slots()
            .iter()
            .filter(|s| s.touching())
            .map(|s| (s.a as usize, s.b))
            .collect();
        let candidates: BTreeSet<(usize, Other)> =
            w.slots().iter().map(|s| (s.a as usize, s.b)).collect();
        let brute = brute_force_contacts(&w);
        max_contacts = max_contacts.max(brute.len());
        seen += brute.len();
        for key in &brute {
            assert!(
                candidates.contains(key),
                "step {step}: contact {key:?} missed by the neighbour search"
            );
        }
        for key in brute.symmetric_difference(&engine) {
            let depth = w
                .slots()
                .iter()
                .find(|s| (s.a as usize, s.b) == *key)
                .map(|s| s.force.max_depth)
                .unwrap_or(0.0);
            assert!(
                depth < 1e-3 * 0.03,
                "step {step}: contact {key:?} in {} only (depth {depth})",
                if engine.contains(key) {
                    "engine"
                } else {
                    "brute force"
                }
            );
            disagree += 1;
        }
    }
    eprintln!(
        "max contacts {max_contacts}, contacts seen {seen}, warm/cold disagreements {disagree}"
    );
    assert!(
        max_contacts > blocks,
        "pile never got dense: {max_contacts} contacts"
    );
    assert!(
        disagree * 100 <= seen,
        "{disagree} disagreements in {seen} contacts"
    );
}

/// CI variant: 64 stones, 6,000 steps (200 m/s² gravity and global damping pack them fast).
#[test]
fn grid_search_matches_brute_force_every_step() {
    grid_never_misses(64, 6_000);
}

/// The full check: 20,000 steps of a 200-stone pile.
#[test]
#[ignore]
fn grid_search_matches_brute_force_every_step_20k() {
    grid_never_misses(200, 20_000);
}

fn hash_after(threads: usize, steps: u64) -> String {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    pool.install(|| {
        let mut w = dropped_pile(&PileSpec {
            blocks: 120,
            gravity: 50.0,
            kn: 2e6,
            ..PileSpec::default()
        })
        .expect("pile");
        w.begin_run();
        w.run(steps, |_| true).expect("run");
        assert!(w.contact_count() > 10, "{}", w.contact_count());
        w.state_hash_hex()
    })
}

/// Issue 3 point 6: the state after N steps is identical to the bit on 1, 2 and 4 threads.
#[test]
fn state_hash_identical_on_1_2_4_threads() {
    let h1 = hash_after(1, 3000);
    assert_eq!(h1, hash_after(2, 3000));
    assert_eq!(h1, hash_after(4, 3000));
}

/// The serialised state is complete: continuing from a bincode round trip gives the same
/// state hash as continuing the original (what an exact restart needs).
#[test]
fn continuation_from_serialised_state_is_bit_exact() {
    let mut w = dropped_pile(&PileSpec {
        blocks: 60,
        gravity: 200.0,
        kn: 2e6,
        agitation: 0.2,
        drop_speed: 0.5,
        gldgrt: 0.02,
        ..PileSpec::default()
    })
    .expect("pile");
    // Cover every kind of state: a fixed block, a master of two blocks, a moving wall.
    w.set_block_fixed(0, true);
    w.add_master_of_blocks(vec![1, 2], 0).expect("master");
    w.set_plane_bcs(
        1,
        vec![bloks3d::engine::PlaneBc {
            direction: Vec3::x(),
            kind: bloks3d::engine::PlaneMotionKind::Sine {
                amplitude: 0.002,
                frequency: 20.0,
            },
            nsteps: 100_000,
        }],
    )
    .expect("plane bcs");
    w.begin_run();
    w.run(2500, |_| true).expect("run");
    let bytes = w.state_bytes();
    let (mut copy, _): (World, usize) =
        bincode::serde::decode_from_slice(&bytes, bincode::config::standard()).expect("decode");
    copy.refresh_derived();
    assert_eq!(copy.state_hash_hex(), w.state_hash_hex());
    w.run(700, |_| true).expect("run");
    copy.run(700, |_| true).expect("run");
    assert_eq!(copy.state_hash_hex(), w.state_hash_hex());
    eprintln!("contacts {}", w.contact_count());
    assert!(w.contact_count() > 20);
}

/// Three equal cubes stacked on a plane stay stacked (static equilibrium; each interface carries
/// the weight above it, so overlaps grow 1 : 2 : 3 from top to bottom with the linear part).
#[test]
fn stack_of_three_blocks_stays_stacked() {
    let init = InitParams {
        gravity: Vec3::new(0.0, 0.0, -9.81),
        esizmn: 1.0,
        esizmx: 1.0,
        bsizmn: 1.0,
        bsizav: 1.0,
        ctdgrt: 0.2,
        gldgrt: 0.0,
        frac: 0.1,
        power2: 1.0,
        cells: [10, 10, 10],
        bsize: 2.0,
    };
    let mut w = World::new(
        init,
        &[MaterialSpec::new(1e9, 0.25, 2600.0 * 9.81)],
        &[ContactSpec::new(1e8, 5e7, 0.5)],
    )
    .expect("w");
    w.add_plane(0, Vec3::new(10.0, 10.0, 5.0), Vec3::z(), vec![])
        .expect("plane");
    let cube = Polyhedron::cuboid(1.0, 1.0, 1.0).expect("cube");
    let mut ids = Vec::new();
    for k in 0..3 {
        ids.push(
            w.add_block(BlockSpec {
                shape: cube.clone(),
                position: Vec3::new(10.0, 10.0, 5.5 + k as f64 * 1.0),
                rotation: UnitQuaternion::identity(),
                material: 0,
                fixed: false,
                prototype: None,
            })
            .expect("block"),
        );
    }
    w.begin_run();
    w.run(4000, |_| true).expect("run");
    for (k, &i) in ids.iter().enumerate() {
        let b = &w.blocks()[i];
        assert!((b.position.x - 10.0).abs() < 1e-6 && (b.position.y - 10.0).abs() < 1e-6);
        assert!(
            (b.position.z - (5.5 + k as f64)).abs() < 1e-3,
            "block {k} at {:?}",
            b.position
        );
        assert!(
            b.velocity.norm() < 1e-4,
            "block {k} moving {:?}",
            b.velocity
        );
        assert!(b.angular_velocity.norm() < 1e-4);
    }
    // Three interfaces in contact, overlaps 3 : 2 : 1 of one weight's (bottom to top).
    assert_eq!(w.contact_count(), 3);
    let z: Vec<f64> = ids.iter().map(|&i| w.blocks()[i].position.z).collect();
    let d1 = 5.5 - z[0];
    let d2 = (z[0] + 1.0) - z[1];
    let d3 = (z[1] + 1.0) - z[2];
    assert!(
        (d1 / d3 - 3.0).abs() < 0.05 && (d2 / d3 - 2.0).abs() < 0.05,
        "{d1} {d2} {d3}"
    );
}

/// Counts heap allocations made on threads that have switched counting on.
struct CountingAlloc;

thread_local! {
    static COUNTING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    static ALLOCS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

unsafe impl std::alloc::GlobalAlloc for CountingAlloc {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            ALLOCS.with(|a| a.set(a.get() + 1));
        }
        unsafe { std::alloc::System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        unsafe { std::alloc::System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: CountingAlloc = CountingAlloc;

/// No allocation in the step loop: after warm-up, 300 cycles of a dense pile (contacts made and
/// broken, neighbour lists rebuilt) allocate nothing on the one worker thread that runs them.
#[test]
fn step_loop_does_not_allocate() {
    let mut w = dropped_pile(&PileSpec {
        blocks: 80,
        gravity: 200.0,
        kn: 2e6,
        agitation: 0.2,
        drop_speed: 0.5,
        gldgrt: 0.02,
        ..PileSpec::default()
    })
    .expect("pile");
    w.begin_run();
    w.run(3000, |_| true).expect("run");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let (allocs, rebuilds) = pool.install(|| {
        w.reset_timings();
        COUNTING.with(|c| c.set(true));
        w.run(300, |_| true).expect("run");
        COUNTING.with(|c| c.set(false));
        (ALLOCS.with(|a| a.get()), w.timings().rebuilds)
    });
    assert!(w.contact_count() > 40, "{}", w.contact_count());
    eprintln!("{allocs} allocations, {rebuilds} rebuilds");
    assert_eq!(
        allocs, 0,
        "{allocs} allocations in 300 cycles ({rebuilds} rebuilds)"
    );
}

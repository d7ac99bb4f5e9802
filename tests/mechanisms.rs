//! The model extensions of issue 16 (HRTZ, WEAR, PLST; docs/mechanisms.md) against analytic
//! results. Each test names the equation it checks.

use bloks3d::contact::{CommonPlane, ContactGeometry, ContactPoint, ContactPoints};
use bloks3d::engine::law::{
    LawConstants, MechInput, ShearHistory, SideMotion, e_star, hertz_force, mech_pair_force,
    worn_tan_phi,
};
use bloks3d::engine::mech::{Hertz, PairMech, Plastic, SlotMech, Wear};
use bloks3d::engine::scenario::{PileSpec, dropped_pile};
use bloks3d::engine::{
    BlockSpec, ContactSpec, InitParams, LawKind, MaterialSpec, PairProps, ScheduledLoad, World,
};
use bloks3d::geom::{Polyhedron, Vec3};
use nalgebra::UnitQuaternion;

const E: f64 = 1e9;
const NU: f64 = 0.25;
const RHO: f64 = 2600.0;

/// One block material and one plane material (same E, ν), pair table kn, ks, tan φ.
fn world(g: f64, kn: f64, ks: f64, tan_phi: f64, gldgrt: f64) -> World {
    let init = InitParams {
        gravity: Vec3::new(0.0, 0.0, -g),
        esizmn: 1.0,
        esizmx: 1.0,
        bsizmn: 1.0,
        bsizav: 1.0,
        ctdgrt: 0.0,
        gldgrt,
        frac: 0.1,
        power2: 1.0,
        cells: [20, 20, 20],
        bsize: 10.0,
    };
    let m = MaterialSpec::new(E, NU, RHO * g);
    let c = ContactSpec::new(kn, ks, tan_phi);
    World::new(init, &[m, m], &[c, c, c]).expect("world")
}

const C: f64 = 100.0;

/// A unit cube of material 0 resting with its bottom face at height `z` above the plane
/// z = C (material 1).
fn cube_on_plane(w: &mut World, z: f64) -> usize {
    w.add_plane(1, Vec3::new(C, C, C), Vec3::z(), vec![])
        .expect("plane");
    w.add_block(BlockSpec {
        shape: Polyhedron::cuboid(1.0, 1.0, 1.0).expect("cube"),
        position: Vec3::new(C, C, C + 0.5 + z),
        rotation: UnitQuaternion::identity(),
        material: 0,
        fixed: false,
        prototype: None,
    })
    .expect("block")
}

fn one_point(d: f64) -> ContactGeometry {
    let mut points = ContactPoints::new();
    points.push(ContactPoint {
        position: Vec3::zeros(),
        overlap: -d,
    });
    ContactGeometry {
        plane: CommonPlane {
            normal: -Vec3::z(),
            point: Vec3::zeros(),
        },
        gap: -d,
        points,
    }
}

fn still(z: f64) -> SideMotion {
    SideMotion {
        centre: Vec3::new(0.0, 0.0, z),
        velocity: Vec3::zeros(),
        angular_velocity: Vec3::zeros(),
    }
}

const K: LawConstants = LawConstants {
    dt: 1e-5,
    aa3: 0.0,
    aa4: 0.0,
    power2: 1.0,
    share_by_depth: false,
};

fn props(kn: f64) -> PairProps {
    PairProps {
        kn,
        ks: 0.5 * kn,
        tan_phi: 0.5,
        k1: 0.0,
    }
}

fn input(mech: PairMech, r_star: f64) -> MechInput {
    let m = bloks3d::engine::Material {
        e: E,
        nu: NU,
        density: RHO,
    };
    MechInput {
        mech,
        e_star: e_star(&m, &m),
        g_star: bloks3d::engine::law::g_star(&m, &m),
        r_star,
        wear_work: 0.0,
    }
}

/// HRTZ, one contact point: Fn = (4/3)·E*·√R*·d^(3/2) (Hertz 1882; Johnson 1985 Eq. 4.23)
/// with 1/E* = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂, exactly, at every overlap.
#[test]
fn hertz_force_overlap_is_exact_for_a_single_contact() {
    let mech = PairMech {
        hertz: Some(Hertz { radius: 0.05 }),
        ..Default::default()
    };
    let mi = input(mech, 0.05);
    let es = 1.0 / (2.0 * (1.0 - NU * NU) / E);
    assert!((mi.e_star - es).abs() <= 1e-6 * es);
    for d in [1e-6, 3e-5, 1e-4, 2.5e-3] {
        let mut h = ShearHistory::default();
        let mut st = SlotMech::default();
        let f = mech_pair_force(
            LawKind::Linear,
            &one_point(d),
            &still(1.0),
            &still(-1.0),
            &props(1e8),
            &mi,
            &K,
            &mut h,
            &mut st,
        );
        let want = 4.0 / 3.0 * mi.e_star * 0.05f64.sqrt() * d.powf(1.5);
        assert!(
            (f.normal_sum - want).abs() <= 1e-12 * want,
            "{d}: {} {want}",
            f.normal_sum
        );
        assert_eq!(f.force_a.z, f.normal_sum);
    }
}

/// HRTZ impact: a cube landing flat on a plane at speed v with R* given is a Hertz impact of
/// m* = m (the plane does not move); its duration is t = 2.87·(m*²/(R*·E*²·v))^(1/5)
/// (Johnson 1985 §11.4, Eq. 11.24), within 2%.
#[test]
fn hertz_impact_duration_matches_theory() {
    let g = 1e-4;
    let r_star = 0.1;
    let v = 0.1;
    let mut w = world(g, 1e8, 5e7, 0.5, 0.0);
    w.set_hertz(1, 0, r_star).expect("hrtz");
    let i = cube_on_plane(&mut w, 1e-4);
    let dt = 1e-5;
    w.set_dt(dt);
    w.begin_run();
    w.step().expect("step");
    w.set_block_motion(i, Vec3::new(0.0, 0.0, -v), Vec3::zeros());
    let (mut first, mut last) = (None, None);
    for c in 0..40_000u64 {
        w.step().expect("step");
        if w.contact_count() > 0 {
            first.get_or_insert(c);
            last = Some(c);
        } else if last.is_some() {
            break;
        }
    }
    let steps = (last.expect("contact") - first.expect("contact") + 1) as f64;
    let t = steps * dt;
    let m = w.blocks()[i].mass;
    let es = e_star(&w.materials()[0], &w.materials()[1]);
    let want = 2.87 * (m * m / (r_star * es * es * v)).powf(0.2);
    eprintln!("Hertz impact: {t:.5} s, theory {want:.5} s");
    assert!(((t - want) / want).abs() < 0.02, "{t} vs {want}");
    // The rebound is elastic (no damping): the speed comes back within 1%.
    let vz = w.blocks()[i].velocity.z;
    assert!((vz - v).abs() < 0.01 * v, "rebound {vz}");
}

/// Settles the world for `n` cycles and returns the block's height.
fn settle(w: &mut World, i: usize, n: u64) -> f64 {
    w.run(n, |_| true).expect("run");
    w.blocks()[i].position.z
}

/// HRTZ under confinement: two cubes stacked on a plane under a top load p; the small-strain
/// stiffness of the column, k = Δp/Δz, grows as p^(1/3) (dFn/dd = 2·E*·√(R*·d) with
/// d ∝ Fn^(2/3)). The exponent fitted over a decade of p is 1/3 within 0.01.
#[test]
fn hertz_stiffness_grows_as_cube_root_of_pressure() {
    // Weights (g = 0.01) negligible beside the loads: each contact carries p.
    let mut w = world(0.01, 1e8, 5e7, 0.5, 3.0);
    w.set_hertz(0, 0, 0.2).expect("hrtz");
    w.set_hertz(1, 0, 0.2).expect("hrtz");
    let b0 = cube_on_plane(&mut w, 0.0);
    let b1 = w
        .add_block(BlockSpec {
            shape: Polyhedron::cuboid(1.0, 1.0, 1.0).expect("cube"),
            position: Vec3::new(C, C, C + 1.5),
            rotation: UnitQuaternion::identity(),
            material: 0,
            fixed: false,
            prototype: None,
        })
        .expect("block");
    let _ = b0;
    w.begin_run();
    let mut pts = Vec::new();
    let mut applied = 0.0;
    let mut cycle = 0u64;
    for p in [1e5, 2e5, 4e5, 8e5, 1.6e6] {
        for (k, load) in [p, 1.01 * p].into_iter().enumerate() {
            w.schedule_load(ScheduledLoad {
                block: b1,
                cycle,
                moment: false,
                vector: Vec3::new(0.0, 0.0, -(load - applied)),
            });
            applied = load;
            cycle += 3000;
            let z = settle(&mut w, b1, 3000);
            pts.push((k, load, z));
        }
    }
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    for pair in pts.chunks(2) {
        let (_, p0, z0) = pair[0];
        let (_, p1, z1) = pair[1];
        let k = (p1 - p0) / (z0 - z1);
        xs.push(p0.ln());
        ys.push(k.ln());
    }
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    let slope = sxy / sxx;
    eprintln!("Hertz column: fitted stiffness exponent {slope:.4} (theory 1/3)");
    assert!((slope - 1.0 / 3.0).abs() < 0.01, "exponent {slope}");
}

/// WEAR: a cube driven back and forth on a plane under its weight N: while it slides, the
/// friction force is tan φ(W)·N with tan φ(W) = r + (tan φ₀ − r)·e^(−W/w0) and W the
/// frictional work booked so far (within 1%); and W follows the sliding distance s as the law
/// integrates: dW/ds = N·tan φ(W), so e^(W/w0) = (1 + (φ₀−r)/r)·e^(N·r·s/w0) − (φ₀−r)/r
/// (within 1%).
#[test]
fn wear_friction_falls_as_the_law_says() {
    let (t0, r, w0) = (0.6, 0.3, 300.0);
    let mut w = world(9.81, 1e9, 5e8, t0, 0.0);
    w.set_wear(1, 0, r, w0).expect("wear");
    let i = cube_on_plane(&mut w, 0.0);
    let dt = 2e-5;
    w.set_dt(dt);
    w.begin_run();
    // Settle on the plane: the vertical velocity is zeroed every cycle (an overdamped descent
    // to the static overlap), so that the normal force is the weight N.
    for _ in 0..20_000 {
        w.set_block_motion(i, Vec3::zeros(), Vec3::zeros());
        w.step().expect("settle");
    }
    let n = w.blocks()[i].mass * 9.81;
    let fns = w.contacts().next().expect("contact").normal_sum;
    assert!((fns - n).abs() < 1e-4 * n, "{fns} vs {n}");
    let v = 0.05;
    let mut s = 0.0;
    let mut checked = 0;
    for c in 0..60_000u64 {
        let dir = if (c / 10_000) % 2 == 0 { 1.0 } else { -1.0 };
        w.set_block_motion(i, Vec3::new(dir * v, 0.0, 0.0), Vec3::zeros());
        let w_before = w.mech_state().friction_work;
        w.step().expect("step");
        let vx = w.blocks()[i].velocity.x;
        let contact = w.contacts().next().expect("contact");
        if contact.slipped {
            s += vx.abs() * dt;
            let mu = contact.shear.norm() / contact.normal_sum;
            let want = worn_tan_phi(t0, &Wear { tan_phi_r: r, w0 }, w_before);
            assert!((mu - want).abs() < 0.01 * want, "{c}: {mu} vs {want}");
            checked += 1;
        }
    }
    assert!(checked > 50_000, "{checked}");
    let wt = w.mech_state().friction_work;
    let a = (t0 - r) / r;
    let want = w0 * ((1.0 + a) * (n * r * s / w0).exp() - a).ln();
    eprintln!("WEAR: s = {s:.4} m, W = {wt:.1} J, theory {want:.1} J");
    assert!(((wt - want) / want).abs() < 0.01, "{wt} vs {want}");
    // Friction fell by a measurable amount.
    let mu_end = worn_tan_phi(t0, &Wear { tan_phi_r: r, w0 }, wt);
    assert!(mu_end < 0.9 * t0);
    // Booked half to each surface.
    let st = w.mech_state();
    assert!((st.block(i) - 0.5 * wt).abs() < 1e-9 * wt);
    assert!((st.plane(0) - 0.5 * wt).abs() < 1e-9 * wt);
}

/// PLST, one contact driven through load cycles (Walton & Braun 1986): loading along kn,
/// unloading and reloading along k_u = k_ratio·kn. A cycle 0 → F → 0 beyond the largest load
/// so far encloses the area ½(F² − F_prev²)(1/kn − 1/k_u), and leaves the permanent overlap
/// F/kn − F/k_u; a cycle to a load reached before encloses none. The plastic work booked is
/// the area (within 1%).
#[test]
fn plastic_hysteresis_loop_has_the_analytic_area() {
    let kn = 1e8;
    let kr = 3.0;
    let ku = kr * kn;
    let mech = PairMech {
        plastic: Some(Plastic { k_ratio: kr }),
        ..Default::default()
    };
    let mi = input(mech, 0.0);
    let mut st = SlotMech::default();
    let mut h = ShearHistory::default();
    let mut force = |d: f64, st: &mut SlotMech| {
        mech_pair_force(
            LawKind::Linear,
            &one_point(d),
            &still(1.0),
            &still(-1.0),
            &props(kn),
            &mi,
            &K,
            &mut h,
            st,
        )
        .normal_sum
    };
    let mut f_prev = 0.0f64;
    for f_peak in [1e4, 1e4, 2.5e4] {
        // Load from the current permanent overlap to the peak, then unload to zero force.
        let d0 = st.plastic;
        let d_peak = if f_peak > f_prev {
            f_peak / kn
        } else {
            d0 + f_peak / ku
        };
        let n = 20_000;
        let mut area = 0.0;
        let mut booked = 0.0;
        let mut last = (d0, force(d0, &mut st));
        let path: Vec<f64> = (1..=n)
            .map(|k| d0 + (d_peak - d0) * k as f64 / n as f64)
            .chain((1..=n).map(|k| d_peak - (d_peak - d0) * k as f64 / n as f64))
            .collect();
        for d in path {
            let f = force(d, &mut st);
            booked += st.plastic_work;
            area += 0.5 * (f + last.1) * (d - last.0);
            last = (d, f);
        }
        // Unload on to zero force: along k_u from the peak.
        let d_end = st.plastic;
        let f_at = force(d_end, &mut st);
        area += 0.5 * (f_at + last.1) * (d_end - last.0);
        let fmax = f_peak.max(f_prev);
        let want = 0.5 * (fmax * fmax - f_prev * f_prev) * (1.0 / kn - 1.0 / ku);
        eprintln!(
            "PLST loop to {f_peak}: area {area:.6} J, theory {want:.6} J, booked {booked:.6}"
        );
        assert!(
            (area - want).abs() <= 0.01 * want.max(1e-3),
            "{area} vs {want}"
        );
        assert!(
            (booked - want).abs() <= 0.01 * want.max(1e-3),
            "{booked} vs {want}"
        );
        let perm = fmax / kn - fmax / ku;
        assert!(
            (st.plastic - perm).abs() < 1e-12,
            "{} vs {perm}",
            st.plastic
        );
        f_prev = fmax;
    }
}

/// PLST, a cube on a plane under a cyclic load with growing peaks F_k (slow, overdamped):
/// after each unloading it has sunk by Δδp = (F_k − F_{k−1})/(4kn)·(1 − 1/k_ratio) more (four
/// equal points, Walton & Braun), and a cycle repeating the last peak sinks it no further.
#[test]
fn plastic_block_ratchets_down_by_the_analytic_amount() {
    let kn = 1e8;
    let kr = 2.5;
    let mut w = world(9.81, kn, 5e7, 0.5, 4.0);
    w.set_plastic(1, 0, kr).expect("plst");
    let i = cube_on_plane(&mut w, 0.0);
    w.begin_run();
    let weight = w.blocks()[i].mass * 9.81;
    let phase = 1500u64;
    let mut z_unloaded = vec![settle(&mut w, i, phase)];
    let peaks = [1e5, 2e5, 2e5, 4e5];
    // AFRC keeps one request (a new one replaces the pending one): one per phase.
    let mut cycle = phase;
    for &f in &peaks {
        for sign in [-1.0, 1.0] {
            w.schedule_load(ScheduledLoad {
                block: i,
                cycle,
                moment: false,
                vector: Vec3::new(0.0, 0.0, sign * f),
            });
            cycle += phase;
            let z = settle(&mut w, i, phase);
            if sign > 0.0 {
                z_unloaded.push(z);
            }
        }
    }
    let mut prev = weight;
    for (k, &f) in peaks.iter().enumerate() {
        let peak = (weight + f).max(prev);
        let want = (peak - prev) / (4.0 * kn) * (1.0 - 1.0 / kr);
        let got = z_unloaded[k] - z_unloaded[k + 1];
        eprintln!("PLST cycle {k}: sank {got:.4e} m, theory {want:.4e} m");
        if want == 0.0 {
            assert!(got.abs() < 1e-3 * 1e5 / (4.0 * kn), "{got}");
        } else {
            assert!(((got - want) / want).abs() < 0.01, "{got} vs {want}");
        }
        prev = peak;
    }
    assert!(w.mech_state().plastic_work > 0.0);
}

/// A world with mechanisms on every pair: the 120-stone pile with HRTZ (R* from the sizes) and
/// WEAR, or PLST and WEAR.
fn pile_with(mech: u8) -> World {
    let mut w = dropped_pile(&PileSpec {
        blocks: 120,
        gravity: 50.0,
        kn: 2e6,
        ..PileSpec::default()
    })
    .expect("pile");
    match mech {
        0 => w.set_hertz(0, 0, 0.0).expect("hrtz"),
        _ => w.set_plastic(0, 0, 2.0).expect("plst"),
    }
    w.set_wear(0, 0, 0.3, 1e-3).expect("wear");
    w
}

fn hash_after(threads: usize, mech: u8, steps: u64) -> String {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    pool.install(|| {
        let mut w = pile_with(mech);
        w.begin_run();
        w.run(steps, |_| true).expect("run");
        assert!(w.contact_count() > 10, "{}", w.contact_count());
        assert!(w.mech_state().friction_work > 0.0);
        w.state_hash_hex()
    })
}

/// Determinism with mechanisms on: the same state to the bit on 1 and 2 threads.
#[test]
fn mechanisms_are_thread_count_independent() {
    for mech in [0, 1] {
        assert_eq!(hash_after(1, mech, 2500), hash_after(2, mech, 2500));
    }
}

/// The serialised state with mechanisms is complete: a bincode round trip mid-run (the restart
/// payload's world) continues to the same state, bit for bit.
#[test]
fn mechanism_state_survives_a_round_trip_bit_exactly() {
    for mech in [0, 1] {
        let mut w = pile_with(mech);
        w.begin_run();
        w.run(2000, |_| true).expect("run");
        assert!(w.mech_state().friction_work > 0.0);
        if mech == 1 {
            assert!(w.slots().iter().any(|s| s.mech.plastic > 0.0));
        }
        let bytes = w.state_bytes();
        let (mut copy, _): (World, usize) =
            bincode::serde::decode_from_slice(&bytes, bincode::config::standard()).expect("decode");
        copy.refresh_derived();
        assert_eq!(copy.state_hash_hex(), w.state_hash_hex());
        assert_eq!(copy.mechanisms(), w.mechanisms());
        w.run(500, |_| true).expect("run");
        copy.run(500, |_| true).expect("run");
        assert_eq!(copy.state_hash_hex(), w.state_hash_hex());
    }
}

/// Every extension is off unless set: a world without mechanisms gives the same state as
/// before they existed (its state hash is over the version-2 layout, and its law is the
/// table's), and the Hertz helper is the formula.
#[test]
fn legacy_worlds_have_no_mechanism_state() {
    let mut w = dropped_pile(&PileSpec {
        blocks: 30,
        ..PileSpec::default()
    })
    .expect("pile");
    w.begin_run();
    w.run(300, |_| true).expect("run");
    assert!(!w.mechanisms().any());
    assert_eq!(w.mech_state().friction_work, 0.0);
    assert!(w.slots().iter().all(|s| s.mech == SlotMech::default()));
    assert_eq!(hertz_force(1.0, 4.0, 1.0), 8.0 / 3.0);
}

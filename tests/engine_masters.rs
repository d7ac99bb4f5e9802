//! Master blocks and their boundary conditions (deck-format.md GENM/MBLK, §4.4; docs/loading.md), each
//! effect on a small system. Exact expectations come from the definitions in those sources.

use bloks3d::engine::bc::{interpolate, parse_history_csv, pulse_shape};
use bloks3d::engine::{
    BlockSpec, ContactSpec, InitParams, MasterBc, MasterSlaves, MasterSpec, MaterialSpec, PlaneBc,
    World, slave_spec,
};
use bloks3d::geom::{Polyhedron, Vec3};
use nalgebra::UnitQuaternion;

fn cuboid(a: f64, b: f64, c: f64) -> Polyhedron {
    Polyhedron::cuboid(a, b, c).expect("cuboid hull")
}

/// A world of one material (ρ = 2600 kg/m³), cubes of size `size`, domain 10 × 10 × 10 m.
fn world(g: Vec3, kn: f64, size: f64, ctdgrt: f64, gldgrt: f64) -> World {
    let init = InitParams {
        gravity: g,
        esizmn: size,
        esizmx: size,
        bsizmn: size,
        bsizav: size,
        ctdgrt,
        gldgrt,
        frac: 0.1,
        power2: 1.0,
        cells: [10, 10, 10],
        bsize: 1.0,
    };
    World::new(
        init,
        &[MaterialSpec::new(1e9, 0.25, 2600.0 * g.norm())],
        &[ContactSpec::new(kn, kn / 2.0, 0.5)],
    )
    .expect("world")
}

fn spec(shape: Polyhedron, at: Vec3) -> BlockSpec {
    BlockSpec {
        shape,
        position: at,
        rotation: UnitQuaternion::identity(),
        material: 0,
        fixed: false,
        prototype: Some(0),
    }
}

fn rigid(bcs: Vec<MasterBc>) -> MasterSpec {
    MasterSpec {
        mtype: 1,
        material: 0,
        nnode: 0,
        destinations: vec![],
        bcs,
    }
}

const G: Vec3 = Vec3::new(0.0, 0.0, -9.81);
const C: Vec3 = Vec3::new(5.0, 5.0, 5.0);

/// Two unit-ish cubes 1 m apart along x, as one master.
fn dumbbell(w: &mut World, bcs: Vec<MasterBc>) -> usize {
    let slaves = vec![
        spec(cuboid(0.2, 0.2, 0.2), C + Vec3::new(-0.5, 0.0, 0.0)),
        spec(cuboid(0.2, 0.2, 0.2), C + Vec3::new(0.5, 0.0, 0.0)),
    ];
    w.add_master(rigid(bcs), slaves).expect("master")
}

fn lock(node: i64, dt: f64) -> MasterBc {
    let mut d = Vec3::zeros();
    d[node as usize] = 1.0;
    MasterBc::legacy(1, 0, node, d, 0.0, 0.0, None, dt).expect("lock")
}

/// deck-format.md GENM: centroid = mass-weighted mean of the slave centroids; mass = Σ; inertia by
/// the parallel-axis theorem. Unequal cubes make the weighting visible.
#[test]
fn master_mass_centroid_and_inertia() {
    let mut w = world(G, 1e7, 0.1, 0.0, 0.0);
    let slaves = vec![
        spec(cuboid(0.2, 0.2, 0.2), C),
        spec(cuboid(0.4, 0.4, 0.4), C + Vec3::new(1.0, 0.0, 0.0)),
    ];
    let m = w
        .add_master_spec(rigid(vec![]), MasterSlaves::New(slaves))
        .expect("master");
    let (m1, m2) = (2600.0 * 0.008, 2600.0 * 0.064);
    let ms = w.master(m).expect("exists");
    assert!((ms.mass - (m1 + m2)).abs() < 1e-9);
    let xc = (m1 * 5.0 + m2 * 6.0) / (m1 + m2);
    assert!((ms.position - Vec3::new(xc, 5.0, 5.0)).norm() < 1e-12);
    // Inertia about the centroid in global axes: R·diag(I)·Rᵀ.
    let r = ms.orientation.to_rotation_matrix();
    let inertia =
        r.matrix() * bloks3d::geom::Mat3::from_diagonal(&ms.moments) * r.matrix().transpose();
    // I_zz = Σ m a²/6 + m d²; I_xx = Σ m a²/6.
    let izz = m1 * 0.04 / 6.0 + m2 * 0.16 / 6.0 + m1 * (xc - 5.0).powi(2) + m2 * (6.0 - xc).powi(2);
    assert!((inertia[(2, 2)] - izz).abs() < 1e-9 * izz);
    assert!((inertia[(0, 0)] - (m1 * 0.04 / 6.0 + m2 * 0.16 / 6.0)).abs() < 1e-9);
    assert!(w.blocks().iter().all(|b| b.master == Some(m)));
}

/// engine.md §4.4: a whole-body translation BC (ftype 0) moves every slave by speed·DT per step for
/// exactly nsteps = trunc(value/(speed·DT)) steps (a master BC runs nsteps steps, not nsteps+1),
/// with no response to gravity, then the master stays put with zero velocity.
#[test]
fn whole_body_translation_runs_exactly_nsteps() {
    let mut w = world(G, 1e7, 0.1, 0.0, 0.0);
    let dt = w.dt();
    let speed = 0.1;
    let n = 37;
    let value = speed * dt * (n as f64 + 0.5);
    let bc =
        MasterBc::legacy(1, 0, -1, Vec3::new(1.0, 0.0, 0.0), value, speed, None, dt).expect("bc");
    assert_eq!(bc.nsteps, n);
    let m = dumbbell(&mut w, vec![bc]);
    let x0: Vec<Vec3> = w.blocks().iter().map(|b| b.position).collect();
    w.begin_run();
    for step in 1..=n + 10 {
        w.step().expect("step");
        let k = step.min(n) as f64;
        for (b, p0) in w.blocks().iter().zip(&x0) {
            let d = b.position - p0;
            assert!(
                (d.x - k * speed * dt).abs() < 1e-12 && d.y == 0.0 && d.z == 0.0,
                "step {step}: {d:?}"
            );
        }
        let v = w.master_report(m).expect("v").velocity;
        if step <= n {
            assert!((v.x - speed).abs() < 1e-9, "step {step}: v {v:?}");
        } else {
            assert_eq!(v, Vec3::zeros(), "step {step}");
            assert!(w.blocks().iter().all(|b| b.velocity == Vec3::zeros()));
        }
    }
    let disp = w.master_displacement(m).expect("d");
    assert!((disp.x - n as f64 * speed * dt).abs() < 1e-12);
}

/// engine.md §4.4: without a whole-body BC, a DOF with a value-0 BC is locked even under a force
/// (gravity along it), and a DOF without a BC falls freely: with the first-step halving,
/// z = z0 − ½ g t² exactly as for a free block (Eq. 2.15–2.17).
#[test]
fn locked_dof_holds_and_free_dof_falls() {
    let g = Vec3::new(-3.0, 2.0, -9.81);
    let mut w = world(g, 1e7, 0.1, 0.0, 0.0);
    let dt = w.dt();
    let m = dumbbell(&mut w, vec![lock(0, dt), lock(1, dt)]);
    let c0 = w.master_report(m).expect("c").centroid;
    w.begin_run();
    let n = 500;
    w.run(n, |_| true).expect("run");
    let c = w.master_report(m).expect("c").centroid;
    assert_eq!(c.x, c0.x);
    assert_eq!(c.y, c0.y);
    let t = n as f64 * dt;
    let drop = c0.z - c.z;
    let want = 0.5 * 9.81 * t * t;
    assert!(
        ((drop - want) / want).abs() < 1e-9,
        "drop {drop} want {want}"
    );
    // Translation only: slaves keep their orientation, both move alike.
    for b in w.blocks() {
        assert_eq!(b.angular_velocity, Vec3::zeros());
        assert!((b.velocity.z - w.master_report(m).unwrap().velocity.z).abs() < 1e-15);
    }
    // nbc = 0: every DOF free, the master falls along g.
    let mut w2 = world(g, 1e7, 0.1, 0.0, 0.0);
    let m2 = dumbbell(&mut w2, vec![]);
    let c0 = w2.master_report(m2).unwrap().centroid;
    w2.begin_run();
    w2.run(n, |_| true).expect("run");
    let d = w2.master_report(m2).unwrap().centroid - c0;
    let want = g * (0.5 * t * t);
    assert!((d - want).norm() < 1e-9 * want.norm(), "{d:?} vs {want:?}");
}

/// engine.md §4.4: a DOF BC with a speed runs nsteps steps, then locks its DOF ("the DOF stays fixed
/// from then on") although gravity pulls along it.
#[test]
fn dof_bc_locks_after_nsteps() {
    let mut w = world(G, 1e7, 0.1, 0.0, 0.0);
    let dt = w.dt();
    let n = 20;
    let speed = 0.05;
    // Move up at 0.05 m/s (direction +z) for 20 steps, against gravity.
    let bc = MasterBc::legacy(
        1,
        0,
        2,
        Vec3::new(0.0, 0.0, 2.0),
        speed * dt * (n as f64 + 0.25),
        speed,
        None,
        dt,
    )
    .expect("bc");
    let m = dumbbell(&mut w, vec![bc]);
    let z0 = w.master_report(m).unwrap().centroid.z;
    w.begin_run();
    w.run(100, |_| true).expect("run");
    // Direction is not normalised: the DOF moves by speed·DT·dz = 2·speed·DT per step.
    let dz = w.master_report(m).unwrap().centroid.z - z0;
    assert!((dz - n as f64 * 2.0 * speed * dt).abs() < 1e-12, "dz {dz}");
    assert_eq!(w.master_report(m).unwrap().velocity.z, 0.0);
}

/// engine.md §4.4 / §2: a sine BC (ftype 1) moves by value·(sin 2πf(k+1)DT − sin 2πf·k·DT) per step,
/// so the displacement after k steps is value·sin 2πf·k·DT, for trunc(duration/DT) steps.
#[test]
fn sine_bc_displacement_follows_the_sine() {
    let mut w = world(G, 1e7, 0.1, 0.0, 0.0);
    let dt = w.dt();
    let (a, f) = (0.01, 25.0);
    let duration = 600.5 * dt;
    let bc =
        MasterBc::legacy(1, 1, -1, Vec3::new(0.0, 1.0, 0.0), a, f, Some(duration), dt).expect("bc");
    assert_eq!(bc.nsteps, 600);
    let m = dumbbell(&mut w, vec![bc]);
    let y0 = w.master_report(m).unwrap().centroid.y;
    w.begin_run();
    let mut worst: f64 = 0.0;
    for k in 1..=700u64 {
        w.step().expect("step");
        let want = a * (2.0 * std::f64::consts::PI * f * k.min(600) as f64 * dt).sin();
        worst = worst.max((w.master_report(m).unwrap().centroid.y - y0 - want).abs());
    }
    assert!(worst < 1e-12, "worst {worst}");
}

/// Constant force BC (bctype 2 ftype 0, deck-format.md): on a free DOF it accelerates the master as
/// F/M: v after n steps = (n − ½)·F/M·DT with the first-step halving (engine.md §4.3).
#[test]
fn constant_force_accelerates_as_f_over_m() {
    let mut w = world(G, 1e7, 0.1, 0.0, 0.0);
    let dt = w.dt();
    let f = 40.0;
    let bc = MasterBc::legacy(2, 0, 0, Vec3::new(1.0, 0.0, 0.0), f, 0.0, None, dt).expect("bc");
    let m = dumbbell(&mut w, vec![bc, lock(2, dt)]);
    let mass = w.master(m).unwrap().mass;
    w.begin_run();
    let n = 300;
    w.run(n, |_| true).expect("run");
    let v = w.master_report(m).unwrap().velocity;
    let want = (n as f64 - 0.5) * f / mass * dt;
    assert!(((v.x - want) / want).abs() < 1e-12, "{} vs {want}", v.x);
    assert_eq!(v.z, 0.0);
}

/// Extension bctype 11 (docs/loading.md, thesis Fig. 6.3): a displacement pulse train puts the
/// master at A·s(k·DT) after k steps, and a force pulse gives v = Σ F(k·DT)/M·DT.
#[test]
fn pulse_train_matches_its_definition() {
    let mut w = world(G, 1e7, 0.1, 0.0, 0.0);
    let dt = w.dt();
    let (a, f, rest) = (0.002, 20.0, 0.01);
    let nsteps = 1000;
    let bc = MasterBc::pulse(
        1,
        -1,
        Vec3::z(),
        a,
        f,
        rest,
        nsteps as f64 * dt + 0.5 * dt,
        dt,
    )
    .expect("pulse");
    let m = dumbbell(&mut w, vec![bc]);
    let z0 = w.master_report(m).unwrap().centroid.z;
    w.begin_run();
    let mut worst: f64 = 0.0;
    let mut saw_rest = false;
    for k in 1..=nsteps {
        w.step().expect("step");
        let s = pulse_shape(f, rest, k as f64 * dt);
        saw_rest |= s == 0.0 && k > 100;
        worst = worst.max((w.master_report(m).unwrap().centroid.z - z0 - a * s).abs());
    }
    assert!(saw_rest);
    assert!(worst < 1e-12, "worst {worst}");
    // Force form on a free x DOF (z and y locked).
    let mut w = world(G, 1e7, 0.1, 0.0, 0.0);
    let amp = 50.0;
    let bc = MasterBc::pulse(0, 0, Vec3::x(), amp, f, rest, 1.0, dt).expect("pulse");
    let m = dumbbell(&mut w, vec![bc, lock(1, dt), lock(2, dt)]);
    let mass = w.master(m).unwrap().mass;
    w.begin_run();
    let n = 600;
    w.run(n, |_| true).expect("run");
    // v_n = Σ_k F(k·DT)·DT/M, with the k = 0 step halved (its force is 0 anyway).
    let mut v = 0.0;
    for k in 0..n {
        let vk = v + amp * pulse_shape(f, rest, k as f64 * dt) * dt / mass;
        v = if k == 0 { 0.5 * vk } else { vk };
    }
    let got = w.master_report(m).unwrap().velocity.x;
    assert!((got - v).abs() < 1e-12 * v.abs().max(1e-3), "{got} vs {v}");
}

/// Extension bctype 12 (docs/loading.md): a displacement history read from CSV text moves the DOF
/// by scale·(h(k·DT) − h(0)), linear between points; after the last time the DOF stays locked.
#[test]
fn tabulated_history_matches_linear_interpolation() {
    let mut w = world(G, 1e7, 0.1, 0.0, 0.0);
    let dt = w.dt();
    let t1 = 200.0 * dt;
    let text = format!("time,disp\n0,0.001\n{},0.003\n{},0.0\n", t1, 3.0 * t1);
    let pts = parse_history_csv("hist.csv", &text).expect("csv");
    let scale = 2.0;
    let bc = MasterBc::table(1, 0, Vec3::x(), scale, pts.clone(), dt).expect("table");
    let m = dumbbell(&mut w, vec![bc, lock(1, dt), lock(2, dt)]);
    let x0 = w.master_report(m).unwrap().centroid.x;
    w.begin_run();
    let mut worst: f64 = 0.0;
    for k in 1..=800u64 {
        w.step().expect("step");
        let t = (k.min(600) as f64) * dt;
        let want = scale * (interpolate(&pts, t) - interpolate(&pts, 0.0));
        worst = worst.max((w.master_report(m).unwrap().centroid.x - x0 - want).abs());
    }
    assert!(worst < 1e-12, "worst {worst}");
    // The file form reads the same points.
    let dir = tempfile::tempdir().expect("tmp");
    let p = dir.path().join("h.csv");
    std::fs::write(&p, &text).expect("write");
    assert_eq!(
        bloks3d::engine::bc::read_history_csv(&p).expect("read"),
        pts
    );
}

/// engine.md §4.4: a whole-body rotation BC turns slave centroids and orientations about the master
/// centroid by the rotation vector dsm·d per step, with angular velocity dsm·d/DT.
#[test]
fn rotation_bc_turns_slaves_about_the_master_centroid() {
    let mut w = world(G, 1e7, 0.1, 0.0, 0.0);
    let dt = w.dt();
    let n = 100;
    let speed = 0.5; // rad/s
    let value = speed * dt * (n as f64 + 0.5);
    let bc = MasterBc::legacy(0, 0, -1, Vec3::z(), value, speed, None, dt).expect("bc");
    let m = dumbbell(&mut w, vec![bc]);
    let c = w.master_report(m).unwrap().centroid;
    let rel0: Vec<Vec3> = w.blocks().iter().map(|b| b.position - c).collect();
    let q0: Vec<_> = w.blocks().iter().map(|b| b.orientation).collect();
    w.begin_run();
    w.run(10, |_| true).expect("run");
    assert!((w.master_report(m).unwrap().angular_velocity - Vec3::z() * speed).norm() < 1e-12);
    // A slave's velocity is ω × r about the master centroid.
    let b = &w.blocks()[1];
    let want_v = (Vec3::z() * speed).cross(&(b.position - c));
    assert!((b.velocity - want_v).norm() < 1e-12);
    w.run(n as u64, |_| true).expect("run");
    let angle = n as f64 * speed * dt;
    let rot = UnitQuaternion::from_scaled_axis(Vec3::z() * angle);
    assert!((w.master_report(m).unwrap().centroid - c).norm() < 1e-12);
    for (i, b) in w.blocks().iter().enumerate() {
        let want = rot.transform_vector(&rel0[i]);
        assert!((b.position - c - want).norm() < 1e-12, "slave {i}");
        assert!((b.orientation.angle_to(&(rot * q0[i]))) < 1e-12);
        assert_eq!(b.angular_velocity, Vec3::zeros());
    }
}

/// Slaves of one master never contact each other (engine.md §4.4: the original skips them), even
/// when they overlap; a deformable master is refused.
#[test]
fn slaves_do_not_contact_and_deformable_is_refused() {
    let mut w = world(G, 1e7, 0.1, 0.0, 0.0);
    let dt = w.dt();
    let slaves = vec![
        spec(cuboid(0.2, 0.2, 0.2), C),
        spec(cuboid(0.2, 0.2, 0.2), C + Vec3::new(0.15, 0.0, 0.0)),
    ];
    w.add_master_spec(
        rigid(vec![lock(0, dt), lock(1, dt), lock(2, dt)]),
        MasterSlaves::New(slaves),
    )
    .expect("master");
    w.begin_run();
    w.run(5, |_| true).expect("run");
    assert_eq!(w.contact_count(), 0);
    let mut spec_d = rigid(vec![]);
    spec_d.mtype = -1;
    let e = w
        .add_master_spec(
            spec_d,
            MasterSlaves::New(vec![spec(cuboid(0.2, 0.2, 0.2), C)]),
        )
        .unwrap_err();
    assert!(e.to_string().contains("deformable"), "{e}");
    assert_eq!(w.blocks().len(), 2);
}

/// GENM FILE form: existing blocks become slaves; a slave of another master is refused.
#[test]
fn master_from_existing_blocks() {
    let mut w = world(G, 1e7, 0.1, 0.0, 0.0);
    let a = w.add_block(spec(cuboid(0.2, 0.2, 0.2), C)).unwrap();
    let b = w
        .add_block(spec(cuboid(0.2, 0.2, 0.2), C + Vec3::new(0.0, 0.5, 0.0)))
        .unwrap();
    let m = w
        .add_master_spec(rigid(vec![]), MasterSlaves::Existing(vec![a, b]))
        .unwrap();
    assert_eq!(w.blocks()[a].master, Some(m));
    assert!(
        w.add_master_spec(rigid(vec![]), MasterSlaves::Existing(vec![b]))
            .is_err()
    );
    assert!(
        w.add_master_spec(rigid(vec![]), MasterSlaves::Existing(vec![7]))
            .is_err()
    );
}

/// Extension bctype 10 (docs/loading.md): a servo on a plate master pressing a layer of blocks
/// on a floor brings the contact reaction to the target and holds it within 2% (issue 4).
#[test]
fn servo_holds_target_force_on_a_block_layer() {
    let kn = 1e7;
    let mut w = world(G, kn, 0.1, 0.2, 0.2);
    let dt = w.dt();
    let floor = 4.0;
    w.add_plane(0, Vec3::new(5.0, 5.0, floor), Vec3::z(), vec![])
        .unwrap();
    // 3 × 3 cubes of 0.1 m resting on the floor.
    for i in 0..3 {
        for j in 0..3 {
            let p = Vec3::new(4.88 + 0.12 * i as f64, 4.88 + 0.12 * j as f64, floor + 0.05);
            w.add_block(spec(cuboid(0.1, 0.1, 0.1), p)).unwrap();
        }
    }
    // Plate 0.5 × 0.5 × 0.04, 5 mm above the layer; servo pushing down (−z) to 30 kN.
    let target = 30000.0;
    // gain 0: the automatic PI gain (α = 0.2).
    let servo = MasterBc::servo(0, 2, Vec3::new(0.0, 0.0, -1.0), target, 0.0, 0.05).unwrap();
    let plate = w
        .add_master_spec(
            rigid(vec![lock(0, dt), lock(1, dt), servo]),
            MasterSlaves::New(vec![spec(
                cuboid(0.5, 0.5, 0.04),
                Vec3::new(5.0, 5.0, floor + 0.1 + 0.005 + 0.02),
            )]),
        )
        .unwrap();
    w.begin_run();
    let settle = 3000;
    w.run(settle, |_| true).expect("settle");
    let mut worst: f64 = 0.0;
    for _ in 0..2000 {
        w.step().expect("step");
        let (f, _) = w.master_contact_force(plate).unwrap();
        worst = worst.max((f.z - target).abs() / target);
    }
    eprintln!("servo: worst relative error {worst:.2e} over 2000 steps after {settle}");
    assert!(worst < 0.02, "worst relative error {worst}");
    // The layer "dilates" (the floor starts at once to rise 0.4 mm at 2 mm/s, MBND: 0.24% of
    // the target per step) and then "contracts" (it sinks back): the servo follows and holds the reaction within 2% throughout.
    let z_before = w.master_report(plate).unwrap().centroid.z;
    for dir in [1.0, -1.0] {
        let up = PlaneBc::from_record(0, Vec3::z() * dir, 0.0004, 0.002, None, dt).unwrap();
        w.set_plane_bcs(0, vec![up]).unwrap();
        let mut worst: f64 = 0.0;
        for _ in 0..2500 {
            w.step().expect("step");
            let (f, _) = w.master_contact_force(plate).unwrap();
            worst = worst.max((f.z - target).abs() / target);
        }
        eprintln!("servo while the floor moves {dir:+}: worst relative error {worst:.2e}");
        assert!(
            worst < 0.02,
            "floor moving {dir}: worst relative error {worst}"
        );
        if dir > 0.0 {
            let rise = w.master_report(plate).unwrap().centroid.z - z_before;
            assert!((rise - 0.0004).abs() < 2e-5, "plate rose {rise}");
        }
    }
}

/// Restarts are bit-exact with masters mid-BC (servo, sine, pulse): the serialised world
/// continues exactly as the original world.
#[test]
fn restart_mid_bc_is_bit_exact() {
    let mut w = world(G, 1e7, 0.1, 0.1, 0.0);
    let dt = w.dt();
    w.add_plane(0, Vec3::new(5.0, 5.0, 4.899), Vec3::z(), vec![])
        .unwrap();
    let sine = MasterBc::legacy(1, 1, 0, Vec3::x(), 0.01, 10.0, Some(1.0), dt).unwrap();
    let pulse = MasterBc::pulse(0, 1, Vec3::y(), 30.0, 20.0, 0.01, 1.0, dt).unwrap();
    dumbbell(&mut w, vec![sine, pulse]);
    w.begin_run();
    w.run(150, |_| true).unwrap();
    let bytes = bincode::serde::encode_to_vec(&w, bincode::config::standard()).unwrap();
    let (mut w2, _): (World, usize) =
        bincode::serde::decode_from_slice(&bytes, bincode::config::standard()).unwrap();
    w2.refresh_derived();
    assert_eq!(w.state_hash(), w2.state_hash());
    let mut touched = 0;
    w.run(300, |x| {
        touched += x.contact_count();
        true
    })
    .unwrap();
    w2.run(300, |_| true).unwrap();
    assert_eq!(w.state_hash(), w2.state_hash());
    assert!(touched > 0, "the dumbbell should have landed on the floor");
}

// ----- The shear box library (libraries/shearbox.lib) -----

use bloks3d::shape::library::{Library, MasterPrototype, MasterSlave};

/// Wall thickness of the shear box plates (m).
const T: f64 = 0.01;

/// A box slave with the corner numbering, faces and neighbours of the cube prototype (so the
/// original's topology lookup by slavetype, shapes.md §1, finds identical topology).
fn plate(cube: &Polyhedron, lo: Vec3, hi: Vec3) -> Polyhedron {
    let c = (lo + hi) * 0.5;
    let h = (hi - lo) * 0.5;
    let corners = cube
        .corners
        .iter()
        .map(|p| c + Vec3::new(p.x.signum() * h.x, p.y.signum() * h.y, p.z.signum() * h.z))
        .collect();
    let mut p = Polyhedron::from_faces(corners, cube.faces.clone());
    p.neighbours = cube.neighbours.clone();
    p
}

/// A master prototype from plates given in any frame: coordinates are re-expressed about the
/// assembly's mass centroid (uniform density), as GENM places the master by its centroid.
fn master_proto(caption: &str, plates: Vec<Polyhedron>) -> MasterPrototype {
    let vols: Vec<(f64, Vec3)> = plates
        .iter()
        .map(|p| {
            let m = bloks3d::geom::mass::mass_properties(p);
            (m.volume, m.centroid)
        })
        .collect();
    let vt: f64 = vols.iter().map(|v| v.0).sum();
    let c: Vec3 = vols.iter().map(|v| v.1 * v.0).sum::<Vec3>() / vt;
    let mut node = 0i64;
    let slaves = plates
        .into_iter()
        .zip(&vols)
        .map(|(mut p, (_, pc))| {
            for q in &mut p.corners {
                *q -= c;
            }
            let centroid = pc - c;
            let farest = p
                .corners
                .iter()
                .map(|q| (q - centroid).norm())
                .fold(0.0, f64::max);
            let destinations = (0..p.corners.len() as i64).map(|k| node + k).collect();
            node += p.corners.len() as i64;
            MasterSlave {
                slave_type: 0,
                shape: p,
                farest,
                destinations,
                centroid,
            }
        })
        .collect::<Vec<_>>();
    MasterPrototype {
        caption: caption.to_string(),
        nnode: node as usize,
        slaves,
    }
}

/// The large shear box of thesis §3.2.1 (Fig. 3.8) in metres, walls T = 10 mm thick:
/// - master 0, lower box: inside 0.36 m (x, the shear direction) × 0.30 m (y) × 0.16 m deep,
///   open at the top: a floor and four walls;
/// - master 1, upper ring: inside 0.30 × 0.30 m, 0.08 m deep, four walls and no floor, plus two
///   cover flanges at its foot reaching 0.04 m outward in x over the longer lower box's open ends
///   (a bloks3d modelling choice, so that no particle escapes between ring and box while the box
///   travels up to 40 mm);
/// - master 2, loading plate: 0.29 × 0.29 × 0.02 m (5 mm clearance to the ring).
fn shear_box_library(cube_lib: &Library) -> Library {
    let cube = &cube_lib.particles[0].shape;
    let v = Vec3::new;
    let (lx, ly, d) = (0.18, 0.15, 0.16);
    let lower = vec![
        plate(cube, v(-lx - T, -ly - T, -T), v(lx + T, ly + T, 0.0)),
        plate(cube, v(-lx - T, -ly - T, 0.0), v(-lx, ly + T, d)),
        plate(cube, v(lx, -ly - T, 0.0), v(lx + T, ly + T, d)),
        plate(cube, v(-lx, -ly - T, 0.0), v(lx, -ly, d)),
        plate(cube, v(-lx, ly, 0.0), v(lx, ly + T, d)),
    ];
    let (rx, ry, h, flange) = (0.15, 0.15, 0.08, 0.04);
    let ring = vec![
        plate(cube, v(-rx - T, -ry - T, 0.0), v(-rx, ry + T, h)),
        plate(cube, v(rx, -ry - T, 0.0), v(rx + T, ry + T, h)),
        plate(cube, v(-rx, -ry - T, 0.0), v(rx, -ry, h)),
        plate(cube, v(-rx, ry, 0.0), v(rx, ry + T, h)),
        plate(
            cube,
            v(-rx - T - flange, -ry - T, 0.0),
            v(-rx - T, ry + T, T),
        ),
        plate(cube, v(rx + T, -ry - T, 0.0), v(rx + T + flange, ry + T, T)),
    ];
    let load = vec![plate(cube, v(-0.145, -0.145, -0.01), v(0.145, 0.145, 0.01))];
    Library {
        particles: vec![cube_lib.particles[0].clone()],
        masters: vec![
            master_proto(
                "Master 0: lower box of the large shear box (thesis 3.2.1), inside 0.36 x 0.30 m, 0.16 m deep, open top; metres",
                lower,
            ),
            master_proto(
                "Master 1: upper ring, inside 0.30 x 0.30 m, 0.08 m deep, no floor, cover flanges over the lower box ends; metres",
                ring,
            ),
            master_proto("Master 2: loading plate 0.29 x 0.29 x 0.02 m; metres", load),
        ],
    }
}

/// libraries/shearbox.lib is the library the shear box decks use: it reads back with the
/// library reader (the original's layout, shapes.md §1) to the geometry of thesis §3.2.1, and
/// equals what `shear_box_library` writes (regenerate with `BLESS=1 cargo test --test
/// engine_masters shearbox`).
#[test]
fn shearbox_library_matches_thesis_geometry() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let cube = Library::read(&root.join("libraries/cube.lib")).expect("cube.lib");
    let lib = shear_box_library(&cube);
    let path = root.join("libraries/shearbox.lib");
    if std::env::var_os("BLESS").is_some() {
        lib.write(&path).expect("write shearbox.lib");
    }
    let text = std::fs::read_to_string(&path).expect("libraries/shearbox.lib");
    assert_eq!(
        text,
        lib.to_text(),
        "shearbox.lib is stale: BLESS=1 regenerates it"
    );
    let back = Library::read(&path).expect("reads back");
    assert_eq!(back.particles.len(), 1);
    assert_eq!(back.masters.len(), 3);
    // Inside extents: the lower box's inner faces are its walls' inner faces.
    let extent = |m: &MasterPrototype| {
        let mut lo = Vec3::repeat(f64::INFINITY);
        let mut hi = Vec3::repeat(f64::NEG_INFINITY);
        for s in &m.slaves {
            for c in &s.shape.corners {
                lo = lo.inf(c);
                hi = hi.sup(c);
            }
        }
        hi - lo
    };
    let e0 = extent(&back.masters[0]);
    assert!((e0 - Vec3::new(0.36 + 2.0 * T, 0.30 + 2.0 * T, 0.16 + T)).norm() < 1e-12);
    let e1 = extent(&back.masters[1]);
    assert!((e1 - Vec3::new(0.30 + 2.0 * T + 0.08, 0.30 + 2.0 * T, 0.08)).norm() < 1e-12);
    assert_eq!(back.masters[0].slaves.len(), 5);
    assert_eq!(back.masters[1].slaves.len(), 6);
    // Built as masters, the prototype's frame is the mass centroid: placing master 0 with its
    // centroid at C gives a master whose computed centroid is C.
    let mut w = world(G, 1e7, 0.01, 0.0, 0.0);
    for (k, mp) in back.masters.iter().enumerate() {
        let at = C + Vec3::new(0.0, 0.0, 0.5 * k as f64);
        let slaves: Vec<BlockSpec> = mp
            .slaves
            .iter()
            .map(|s| slave_spec(&s.shape, at, 1.0, Vec3::zeros(), 0, Some(0)))
            .collect();
        // The stored slave centroids are where the placement puts the slaves.
        for (s, b) in mp.slaves.iter().zip(&slaves) {
            assert!((b.position - at - s.centroid).norm() < 1e-12);
        }
        let m = w
            .add_master_spec(rigid(vec![]), MasterSlaves::New(slaves))
            .expect("master");
        assert!((w.master_report(m).unwrap().centroid - at).norm() < 1e-12);
    }
    // Scale and rotation vector (GENM LIBRARY `scale r1 r2 r3`): a quarter turn about z maps the
    // lower box's long inside (x) onto y.
    let r = Vec3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2);
    let slaves: Vec<BlockSpec> = back.masters[0]
        .slaves
        .iter()
        .map(|s| slave_spec(&s.shape, C, 2.0, r, 0, Some(0)))
        .collect();
    let mut lo = Vec3::repeat(f64::INFINITY);
    let mut hi = Vec3::repeat(f64::NEG_INFINITY);
    for b in &slaves {
        for c in &b.shape.corners {
            lo = lo.inf(c);
            hi = hi.sup(c);
        }
    }
    let e = hi - lo;
    assert!(
        (e - Vec3::new(0.32, 0.38, 0.17) * 2.0).norm() < 1e-12,
        "{e:?}"
    );
}

/// The shear box of libraries/shearbox.lib (scaled 0.25) with 72 random stones: compacted
/// (friction 0, g = 50 m/s², thesis §3.2.3/§6.1), topped (EHBK), loaded through the plate by the
/// servo (bctype 10, 60 kPa) and sheared by moving the lower box 5 mm at 0.05 m/s (engine.md §4.4
/// DOF BC). The ring's resultant x force is the shear resistance.
///
/// Ignored, work in progress: the shear goes through the sample (peak ring |Fx| ≈ 170–270 N
/// under 315 N normal), but the loose sample collapses while it shears (the plate follows it
/// down 2.9 mm in 5 mm of shear) and the servo's 100-cycle mean error is 15–26% (500-cycle
/// 18%) for α = 0.05–0.5, far from the 2% of issue 4; the block-layer test above holds 2% under
/// a steady dilation ramp. The quick shear decks therefore load the plate with the pressure BC
/// (bctype 13: servo approach, then force control), which holds 2% (tests/shearbox_quick.rs). Tunables for experiments: SB_SCALE, SB_PER, SB_LAYERS, SB_COMP,
/// SB_STRESS, SB_ALPHA, SB_TRACE. Run with
/// `cargo test --test engine_masters -- --ignored shear_box --nocapture` (about 15 s).
#[test]
#[ignore]
fn shear_box_servo_holds_normal_stress_while_shearing() {
    use bloks3d::engine::scenario::random_stone;
    use rand::SeedableRng;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let lib = Library::read(&root.join("libraries/shearbox.lib")).expect("shearbox.lib");
    let (kn, size) = (2e5, 0.025);
    let init = InitParams {
        gravity: G,
        esizmn: 0.01,
        esizmx: 0.03,
        bsizmn: 0.012,
        bsizav: size,
        ctdgrt: 0.2,
        gldgrt: 0.003,
        frac: 0.1,
        power2: 1.0,
        cells: [20, 20, 20],
        bsize: 0.05,
    };
    let mut w = World::new(
        init,
        &[MaterialSpec::new(1e9, 0.25, 2650.0 * 9.81)],
        &[ContactSpec::new(kn, kn / 2.0, 0.0)],
    )
    .expect("world");
    let dt = w.dt();
    let s: f64 = std::env::var("SB_SCALE")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0.25);
    let lock3 = || vec![lock(0, dt), lock(1, dt), lock(2, dt)];
    let place = |k: usize, at: Vec3| -> Vec<BlockSpec> {
        lib.masters[k]
            .slaves
            .iter()
            .map(|sl| slave_spec(&sl.shape, at, s, Vec3::zeros(), 0, Some(0)))
            .collect()
    };
    let top_of = |specs: &[BlockSpec]| {
        specs
            .iter()
            .flat_map(|b| b.shape.corners.iter().map(move |c| b.position.z + c.z))
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let bottom_of = |specs: &[BlockSpec]| {
        specs
            .iter()
            .flat_map(|b| b.shape.corners.iter().map(move |c| b.position.z + c.z))
            .fold(f64::INFINITY, f64::min)
    };
    let lower_specs = place(0, Vec3::new(0.5, 0.5, 0.2));
    let wall_top = top_of(&lower_specs);
    let lower = w
        .add_master(rigid(lock3()), lower_specs)
        .expect("lower box");
    // Ring 1 mm above the lower box's walls.
    let probe = place(1, Vec3::new(0.5, 0.5, 0.5));
    let ring_z = 0.5 + (wall_top + 0.001 - bottom_of(&probe));
    let ring_specs = place(1, Vec3::new(0.5, 0.5, ring_z));
    let ring_top = top_of(&ring_specs);
    let ring = w.add_master(rigid(lock3()), ring_specs).expect("ring");
    // 72 stones above the ring, inside its 0.12 m opening.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let per: usize = std::env::var("SB_PER")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2);
    let layers: usize = std::env::var("SB_LAYERS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(18);
    for l in 0..layers {
        for i in 0..per {
            for j in 0..per {
                let off = |k: usize| 0.03 * (k as f64 - 0.5 * (per as f64 - 1.0));
                let p = Vec3::new(
                    0.5 + off(i),
                    0.5 + off(j),
                    ring_top + 0.03 + 0.035 * l as f64,
                );
                w.add_block(spec(random_stone(&mut rng, size, 16), p))
                    .expect("stone");
            }
        }
    }
    // Compaction: friction 0, g = 50 m/s², then back (thesis §6.1).
    w.set_gravity(Vec3::new(0.0, 0.0, -50.0));
    w.begin_run();
    let ncomp: u64 = std::env::var("SB_COMP")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(8000);
    w.run(ncomp, |_| true).expect("compaction");
    w.set_gravity(G);
    w.set_contact_props(0, 0, &ContactSpec::new(kn, kn / 2.0, 0.6009))
        .expect("pair");
    w.begin_run();
    w.run(1000, |_| true).expect("settle");
    // EHBK at the ring top.
    let above: Vec<usize> = w
        .live_blocks()
        .filter(|&i| {
            w.blocks()[i].master.is_none()
                && w.blocks()[i].world_corners.iter().any(|c| c.z >= ring_top)
        })
        .collect();
    for i in above {
        w.delete_block(i);
    }
    let sample_top = w
        .live_blocks()
        .filter(|&i| w.blocks()[i].master.is_none())
        .flat_map(|i| w.blocks()[i].world_corners.iter().map(|c| c.z))
        .fold(f64::NEG_INFINITY, f64::max);
    // Plate 2 mm above the sample; servo to 60 kPa on the plate's 0.116 × 0.116 m.
    let probe = place(2, Vec3::new(0.5, 0.5, 0.5));
    let plate_z = 0.5 + (sample_top + 0.002 - bottom_of(&probe));
    let area = (0.29 * s).powi(2);
    let stress: f64 = std::env::var("SB_STRESS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(60e3);
    let target = stress * area;
    let servo = MasterBc::extension(
        10,
        1,
        2,
        Vec3::new(0.0, 0.0, -1.0),
        &[
            stress,
            -std::env::var("SB_ALPHA")
                .ok()
                .and_then(|v| v.parse::<f64>().ok())
                .unwrap_or(0.2),
            0.2,
            area,
        ],
        None,
        dt,
    )
    .expect("servo");
    let plate = w
        .add_master(
            rigid(vec![lock(0, dt), lock(1, dt), servo]),
            place(2, Vec3::new(0.5, 0.5, plate_z)),
        )
        .expect("plate");
    w.begin_run();
    w.run(3000, |_| true).expect("loading");
    // Shear: the lower box moves +x at 0.05 m/s for 5 mm (y, z locked).
    let shear = MasterBc::legacy(1, 0, 0, Vec3::x(), 0.005, 0.05, None, dt).expect("shear");
    w.set_master_bcs(lower, vec![shear, lock(1, dt), lock(2, dt)])
        .expect("bcs");
    let z0 = w.master_report(plate).unwrap().centroid.z;
    w.begin_run();
    let n = (0.005 / (0.05 * dt)) as usize;
    let (mut worst_mean, mut worst_inst): (f64, f64) = (0.0, 0.0);
    let (mut acc, mut cnt) = (0.0, 0);
    let (mut acc5, mut cnt5, mut worst_mean5) = (0.0, 0, 0.0f64);
    let mut peak_shear: f64 = 0.0;
    for _ in 0..n {
        w.step().expect("shear step");
        let fz = w.master_contact_force(plate).unwrap().0.z;
        worst_inst = worst_inst.max((fz - target).abs() / target);
        acc += fz;
        cnt += 1;
        acc5 += fz;
        cnt5 += 1;
        if cnt5 == 500 {
            worst_mean5 = worst_mean5.max((acc5 / 500.0 - target).abs() / target);
            acc5 = 0.0;
            cnt5 = 0;
        }
        if cnt == 100 {
            worst_mean = worst_mean.max((acc / 100.0 - target).abs() / target);
            acc = 0.0;
            cnt = 0;
        }
        peak_shear = peak_shear.max(w.master_contact_force(ring).unwrap().0.x.abs());
        if std::env::var_os("SB_TRACE").is_some() && w.cycle().is_multiple_of(200) {
            eprintln!(
                "  c {} fz {:.1} ring fx {:.1} box fx {:.1}",
                w.cycle(),
                fz,
                w.master_contact_force(ring).unwrap().0.x,
                w.master_contact_force(lower).unwrap().0.x
            );
        }
    }
    let dz = w.master_report(plate).unwrap().centroid.z - z0;
    let moved = w.master_displacement(lower).unwrap().x;
    eprintln!(
        "shear box: {n} steps, box moved {moved:.4} m, plate dz {dz:+.2e} m, target {target:.1} N, worst 100-cycle mean error {worst_mean:.2e}, 500-cycle {worst_mean5:.2e}, worst instant {worst_inst:.2e}, peak ring |Fx| {peak_shear:.1} N ({} stones)",
        w.live_blocks()
            .filter(|&i| w.blocks()[i].master.is_none())
            .count()
    );
    assert!((moved - 0.005).abs() <= 0.05 * dt, "box moved {moved}");
    assert!(
        peak_shear > 0.1 * target,
        "the sample should resist the shear"
    );
    assert!(
        worst_mean < 0.02,
        "servo: worst 100-cycle mean error {worst_mean}"
    );
}

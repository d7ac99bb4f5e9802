//! Engine checks behind the direct shear test (issue 15 Build point 5), all with the production
//! law (the original's, `LawKind::Bloks3d`, the default) and its contact dashpots on
//! (CTDGRT > 0). Each test names the equation it checks.
//!
//! The production law's shear dashpot adds along the slip velocity up to 1% of a slipping
//! point's shear force (engine.md §4.7: capped at 0.01·|Fs_i| when slipped). At the sliding speeds
//! used here the cap binds, so a sliding contact resists with μN·(1 + 0.01); that factor is
//! part of the equations below, and the plain μN is checked with CTDGRT = 0.

use bloks3d::engine::{BlockSpec, ContactSpec, InitParams, MasterControl, MaterialSpec, World};
use bloks3d::geom::{Polyhedron, Vec3};
use nalgebra::UnitQuaternion;

/// The slipping shear dashpot's cap, as a fraction of the point's shear force (engine.md §4.7).
const SLIP_DASHPOT: f64 = 0.01;
const G: f64 = 9.81;
const RHO: f64 = 2600.0;

fn cuboid(a: f64, b: f64, c: f64) -> Polyhedron {
    Polyhedron::cuboid(a, b, c).expect("cuboid hull")
}

/// A world with `contacts` in lower-triangle order (one material per contact row's index).
fn world(g: Vec3, ctdgrt: f64, materials: usize, contacts: &[ContactSpec], cells: usize) -> World {
    let init = InitParams {
        gravity: g,
        esizmn: 1.0,
        esizmx: 1.0,
        bsizmn: 1.0,
        bsizav: 1.0,
        ctdgrt,
        gldgrt: 0.0,
        frac: 0.1,
        power2: 1.0,
        cells: [cells, cells, cells],
        bsize: 2.0,
    };
    // MaterialSpec takes the unit weight; the density is unit weight / |g|.
    let mats = vec![MaterialSpec::new(1e9, 0.25, RHO * g.norm()); materials];
    World::new(init, &mats, contacts).expect("world")
}

fn add(w: &mut World, shape: Polyhedron, at: Vec3, material: usize, fixed: bool) -> usize {
    w.add_block(BlockSpec {
        shape,
        position: at,
        rotation: UnitQuaternion::identity(),
        material,
        fixed,
        prototype: None,
    })
    .expect("block")
}

fn driven(v: Vec3, w: Vec3) -> MasterControl {
    MasterControl {
        translation: [Some(v.x), Some(v.y), Some(v.z)],
        rotation: Some(w),
        no_spin: None,
    }
}

/// A 1 m cube rests on a fixed 4 × 2 × 1 m block (tan φ = 0.5). The cube is the slave of a
/// master driven at `v` in +x, free in z and held against rotation (as the shear box's lower
/// half is driven). Horizontal equilibrium of the driven block: the master's reaction (its
/// contact force) is F = μN with N = m·g (Coulomb's law, the cap Fs ≤ Fns·tan φ of Eq. 2.10),
/// plus the production law's slipping shear dashpot, at most 0.01·μN (engine.md §4.7). Returns
/// (F / μN, vertical reaction / m·g), averaged over 1 s of steady sliding.
fn driven_ratio(ctdgrt: f64, v: f64) -> (f64, f64) {
    let mu = 0.5;
    let mut w = world(
        Vec3::new(0.0, 0.0, -G),
        ctdgrt,
        1,
        &[ContactSpec::new(1e8, 5e7, mu)],
        20,
    );
    let c = 20.0;
    let base = add(&mut w, cuboid(4.0, 2.0, 1.0), Vec3::new(c, c, c), 0, true);
    let p = w.pairs().props[0];
    let m = RHO;
    let d = m * G / (4.0 * (p.kn + p.k1));
    let cube = add(
        &mut w,
        cuboid(1.0, 1.0, 1.0),
        Vec3::new(c - 1.0, c, c + 1.0 - d),
        0,
        false,
    );
    let mi = w.add_master_of_blocks(vec![cube], 0).expect("master");
    w.set_master_control(
        mi,
        MasterControl {
            translation: [Some(v), Some(0.0), None],
            rotation: Some(Vec3::zeros()),
            no_spin: None,
        },
    );
    w.begin_run();
    let dt = w.dt();
    // The elastic shear μN/ks = 0.26 mm is taken up first; average over t = 1 … 2 s.
    w.run((1.0 / dt) as u64, |_| true).expect("run");
    let x0 = w.blocks()[cube].position.x;
    let n = (1.0 / dt) as u64;
    let (mut fx, mut fz, mut slipped) = (0.0, 0.0, 0u64);
    w.run(n, |w| {
        let f = w.masters()[mi].contact_force;
        fx += f.x;
        fz += f.z;
        slipped += w.contacts().filter(|r| r.slipped).count() as u64;
        true
    })
    .expect("run");
    let moved = w.blocks()[cube].position.x - x0;
    assert!(
        (moved - v * n as f64 * dt).abs() < 1e-9,
        "the driven block moves at v: {moved}"
    );
    assert_eq!(slipped, n, "the contact slips at every step");
    assert!(w.blocks()[base].position.x == c, "the base is fixed");
    // The master's reaction is −F (friction opposes the motion).
    (-fx / n as f64 / (mu * m * G), fz / n as f64 / (m * G))
}

/// F = μN through a driven master's reaction, within 1%: with the production dashpots on,
/// 1 ≤ F/μN ≤ 1.01 (the slipping dashpot's share), at two speeds and two damping ratios, with
/// the contact slipping at every step; and the vertical reaction carries the weight, N = m·g
/// (0.1%). (Undamped, CTDGRT = 0, the block's normal vibration never decays, the cap follows
/// Fns up and down and the mean is not μN; the plain μN is checked by the incline test.)
#[test]
fn block_pushed_across_a_block_by_a_driven_master_gives_f_equals_mu_n() {
    for (ctdgrt, v) in [(0.2, 0.01), (0.2, 1e-3), (0.5, 0.01)] {
        let (r, nz) = driven_ratio(ctdgrt, v);
        eprintln!("CTDGRT {ctdgrt}, v {v}: F/μN = {r:.6}, N/mg = {nz:.6}");
        assert!((nz - 1.0).abs() < 1e-3, "N/mg = {nz}");
        assert!(
            (1.0 - 1e-4..=1.0 + SLIP_DASHPOT + 1e-4).contains(&r),
            "CTDGRT {ctdgrt}, v {v}: F/μN = {r}, want 1 … 1.01"
        );
    }
}

/// A cube sliding down a plane inclined at ψ = 30° with tan φ = 0.3 (gravity tilted instead of
/// the plane). Newton's second law along the slope: a = g·(sin ψ − μ·cos ψ) = 2.3563 m/s² with
/// CTDGRT = 0, and with the original's slipping dashpot a = g·(sin ψ − 1.01·μ·cos ψ) =
/// 2.3308 m/s², the original program's result, asserted to five digits (±5e-5).
#[test]
fn incline_sliding_acceleration_is_the_originals_2_3308_with_dashpots() {
    let accel = |ctdgrt: f64| {
        let psi = 30f64.to_radians();
        let mu = 0.3;
        let mut w = world(
            Vec3::new(psi.sin(), 0.0, -psi.cos()) * G,
            ctdgrt,
            1,
            &[ContactSpec::new(1e8, 5e7, mu)],
            20,
        );
        let c = 20.0;
        w.add_plane(0, Vec3::new(c, c, c), Vec3::z(), vec![])
            .expect("plane");
        let p = w.pairs().props[0];
        let d = RHO * G * psi.cos() / (4.0 * (p.kn + p.k1));
        let i = add(
            &mut w,
            cuboid(1.0, 1.0, 1.0),
            Vec3::new(c - 10.0, c, c + 0.5 - d),
            0,
            false,
        );
        w.begin_run();
        let dt = w.dt();
        w.run((0.5 / dt) as u64, |_| true).expect("run");
        let (v1, t1) = (w.blocks()[i].velocity.x, w.time());
        w.run((2.0 / dt) as u64, |_| true).expect("run");
        let (v2, t2) = (w.blocks()[i].velocity.x, w.time());
        (v2 - v1) / (t2 - t1)
    };
    let psi = 30f64.to_radians();
    let plain = G * (psi.sin() - 0.3 * psi.cos());
    let a0 = accel(0.0);
    assert!(
        (a0 - plain).abs() < 5e-4,
        "CTDGRT 0: a = {a0}, want {plain}"
    );
    let a = accel(0.1);
    let want = G * (psi.sin() - (1.0 + SLIP_DASHPOT) * 0.3 * psi.cos());
    assert!((want - 2.3308).abs() < 5e-5, "the equation gives {want}");
    assert!((a - 2.3308).abs() < 5e-5, "a = {a:.6}, the original 2.3308");
}

/// Normal impact of a cube falling flat onto a plane at 1 m/s with the production law: per
/// point Fn = (kn + K1)·x − clamp(AA3·ẋn, ±0.9·(kn + K1)·x) (engine.md §4.7), four corners, so the
/// cube obeys m·ẍ = −K·x − clamp(C·ẋ, −0.9·K·x, 0.9·K·x) with K = 4(kn + K1), C = 4·AA3 and x
/// the overlap. That equation, integrated here by RK4 with 10⁵ steps, gives the reference
/// restitution e = −ẋ(t_c)/ẋ(0) and contact duration t_c (contact ends at x = 0; the tension
/// cut never acts since Fn ≥ 0.1·K·x). The engine must match both within 1%, for two damping
/// ratios; and e < 1, t_c > π·√(m/K) (damping lengthens the contact).
#[test]
fn restitution_and_contact_duration_with_the_production_law() {
    for ctdgrt in [0.05, 0.3] {
        let mut w = world(
            Vec3::new(0.0, 0.0, -1e-9),
            ctdgrt,
            1,
            &[ContactSpec::new(1e8, 5e7, 0.5)],
            20,
        );
        let c = 20.0;
        w.add_plane(0, Vec3::new(c, c, c), Vec3::z(), vec![])
            .expect("plane");
        let i = add(
            &mut w,
            cuboid(1.0, 1.0, 1.0),
            Vec3::new(c, c, c + 0.5 + 1e-3),
            0,
            false,
        );
        let m = w.blocks()[i].mass;
        let p = w.pairs().props[0];
        let k = 4.0 * (p.kn + p.k1);
        let cdamp = 4.0 * w.params().consts.aa3;
        let t0 = std::f64::consts::PI * (m / k).sqrt();
        w.set_dt(t0 / 4000.0);
        w.begin_run();
        w.step().expect("step");
        w.set_block_motion(i, Vec3::new(0.0, 0.0, -1.0), Vec3::zeros());
        let v_in = 1.0;
        let mut steps = 0u64;
        let mut started = false;
        loop {
            w.step().expect("step");
            if w.contact_count() > 0
                && w.contacts()
                    .any(|r| r.point_forces.iter().any(|f| f.normal > 0.0))
            {
                started = true;
                steps += 1;
            } else if started {
                break;
            }
            assert!(steps < 1_000_000);
        }
        let e = w.blocks()[i].velocity.z / v_in;
        let tc = steps as f64 * w.dt();
        // Reference: RK4 on the overlap ODE.
        let acc = |x: f64, v: f64| {
            if x <= 0.0 {
                0.0
            } else {
                -(k * x + (cdamp * v).clamp(-0.9 * k * x, 0.9 * k * x)) / m
            }
        };
        let (mut x, mut v, mut t) = (0.0f64, v_in, 0.0);
        let h = t0 / 1e5;
        loop {
            let (k1x, k1v) = (v, acc(x, v));
            let (k2x, k2v) = (v + 0.5 * h * k1v, acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v));
            let (k3x, k3v) = (v + 0.5 * h * k2v, acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v));
            let (k4x, k4v) = (v + h * k3v, acc(x + h * k3x, v + h * k3v));
            let xn = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            let vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            if xn <= 0.0 && t > 0.0 {
                // Linear interpolation to x = 0.
                let f = x / (x - xn);
                t += f * h;
                v += f * (vn - v);
                break;
            }
            (x, v, t) = (xn, vn, t + h);
        }
        let e_ref = -v / v_in;
        eprintln!("CTDGRT {ctdgrt}: e = {e:.5} (ODE {e_ref:.5}), t_c = {tc:.6e} (ODE {t:.6e})");
        assert!(e < 1.0 && tc > t0, "e {e}, t_c {tc} vs undamped {t0}");
        assert!(((e - e_ref) / e_ref).abs() < 0.01, "e = {e}, ODE {e_ref}");
        assert!(((tc - t) / t).abs() < 0.01, "t_c = {tc}, ODE {t}");
    }
}

/// A stuck pair (two 1 × 1 × 0.2 m plates, tan φ = 1) carrying a shear force Fs0 = ks·δ, then
/// turned rigidly by Θ about an axis through the contact, both bodies driven masters.
/// Returns (Fs0, final shear, final normal sum, initial normal sum, rotation).
fn stuck_pair_turned(axis: Vec3, theta: f64) -> (Vec3, Vec3, f64, f64, UnitQuaternion<f64>) {
    let (kn, ks) = (1e8, 5e7);
    let mut w = world(
        Vec3::new(0.0, 0.0, -1e-12),
        0.2,
        1,
        &[ContactSpec::new(kn, ks, 1.0)],
        20,
    );
    let c = 20.0;
    let d0 = 2e-4;
    let a = add(&mut w, cuboid(1.0, 1.0, 0.2), Vec3::new(c, c, c), 0, false);
    let b = add(
        &mut w,
        cuboid(1.0, 1.0, 0.2),
        Vec3::new(c, c, c + 0.2 - d0),
        0,
        false,
    );
    let ma = w.add_master_of_blocks(vec![a], 0).expect("master");
    let mb = w.add_master_of_blocks(vec![b], 0).expect("master");
    w.set_master_control(ma, driven(Vec3::zeros(), Vec3::zeros()));
    w.set_master_control(mb, driven(Vec3::zeros(), Vec3::zeros()));
    w.begin_run();
    let dt = w.dt();
    w.run(20, |_| true).expect("run");
    // Shear B by δ = 1 mm in +x at 0.01 m/s, then hold still (the dashpots relax).
    let v = 0.01;
    let n_shear = (1e-3 / (v * dt)).round() as u64;
    w.set_master_control(mb, driven(Vec3::new(v, 0.0, 0.0), Vec3::zeros()));
    w.run(n_shear, |_| true).expect("run");
    w.set_master_control(mb, driven(Vec3::zeros(), Vec3::zeros()));
    w.run(20, |_| true).expect("run");
    let report = |w: &World| w.contacts().next().expect("one contact");
    let r0 = report(&w);
    let (fs0, fn0) = (r0.shear, r0.normal_sum);
    // Turn both rigidly about `axis` through the contact centre O: each step the centroids move
    // along the exact chord of the circle, and both turn by the same rotation vector.
    let o = Vec3::new(c, c, c + 0.1 - 0.5 * d0);
    let steps = 6000u64;
    let wv = axis.normalize() * (theta / (steps as f64 * dt));
    let centres0 = [w.masters()[ma].position, w.masters()[mb].position];
    for s in 0..steps {
        let r_now = UnitQuaternion::from_scaled_axis(wv * (s as f64 * dt));
        let r_next = UnitQuaternion::from_scaled_axis(wv * ((s + 1) as f64 * dt));
        for (m, c0) in [ma, mb].into_iter().zip(centres0) {
            let chord = (r_next * (c0 - o) - r_now * (c0 - o)) / dt;
            w.set_master_control(m, driven(chord, wv));
        }
        w.step().expect("step");
    }
    let r1 = report(&w);
    (
        fs0,
        r1.shear,
        r1.normal_sum,
        fn0,
        UnitQuaternion::from_scaled_axis(axis.normalize() * theta),
    )
}

/// Objectivity of the incremental shear force (Eq. 2.9–2.10 with the old force projected onto
/// the new common plane, engine.md §4.7): a pair that turns rigidly by 30° about a horizontal axis
/// has no relative motion, so its shear force must turn with it, Fs = R·Fs0 (within 1% of
/// |Fs0|), stay in the common plane, keep its magnitude, and the normal force Fns must not
/// change (within 0.1%).
#[test]
fn stuck_pair_turned_rigidly_keeps_its_shear_force() {
    let (fs0, fs1, fn1, fn0, r) = stuck_pair_turned(Vec3::y(), 30f64.to_radians());
    let ks = 5e7;
    assert!(
        ((fs0.norm() - ks * 1e-3) / (ks * 1e-3)).abs() < 0.01,
        "Fs0 = ks·δ: {fs0:?}"
    );
    let want = r * fs0;
    let err = (fs1 - want).norm() / fs0.norm();
    eprintln!("tilt 30°: Fs0 {fs0:?} → {fs1:?}, R·Fs0 {want:?}, error {err:e}");
    assert!(err < 0.01, "Fs = {fs1:?}, R·Fs0 = {want:?}");
    let n = r * Vec3::z();
    assert!(fs1.dot(&n).abs() < 1e-6 * fs0.norm(), "Fs leaves the plane");
    assert!(((fn1 - fn0) / fn0).abs() < 1e-3, "Fns {fn0} → {fn1}");
}

/// The same law has no spin correction about the normal (the original's, engine.md §4.7: only the
/// normal component is removed): a stuck pair twisted rigidly by 30° about its normal keeps its
/// shear force fixed in space (to 1e-4 of |Fs0|), so it turns by −30° relative to the pair. Pinned here
/// and stated in docs/differences-from-bloks3d.md; it matters only for pairs that spin together.
#[test]
fn stuck_pair_twisted_about_its_normal_keeps_the_shear_force_fixed_in_space() {
    let (fs0, fs1, fn1, fn0, _) = stuck_pair_turned(Vec3::z(), 30f64.to_radians());
    assert!(
        (fs1 - fs0).norm() < 1e-4 * fs0.norm(),
        "Fs0 {fs0:?} → {fs1:?}"
    );
    assert!(((fn1 - fn0) / fn0).abs() < 1e-3, "Fns {fn0} → {fn1}");
}

/// A plate (1 × 0.8 × 0.1 m, a master) set 1 mm above one cube with its centre of mass 0.2 m
/// beyond the cube's edge (and 5 cm off in y, so the moments are not symmetric). With the tilt
/// BC (bctype 14, direction z) it turns under its moments about horizontal axes: it tips over
/// the edge towards +x (the weight's moment about the edge, M_y > 0, Euler's I·ω̇ = M, so
/// ω_y > 0), and never spins about z (ω_z = 0 exactly, while friction acts at the contact).
/// Without the BC (the original's master without a whole-body BC, engine.md §4.4) it stays level.
#[test]
fn a_plate_with_the_tilt_bc_tips_about_horizontal_axes_only() {
    use bloks3d::engine::bc::MasterBc;
    let tilt_of = |with_bc: bool| {
        let mut w = world(
            Vec3::new(0.0, 0.0, -G),
            0.2,
            1,
            &[ContactSpec::new(1e8, 5e7, 0.5)],
            20,
        );
        let c = 20.0;
        w.add_plane(0, Vec3::new(c, c, c), Vec3::z(), vec![])
            .expect("plane");
        let p = w.pairs().props[0];
        let d = RHO * G / (4.0 * (p.kn + p.k1));
        add(
            &mut w,
            cuboid(1.0, 1.0, 1.0),
            Vec3::new(c, c, c + 0.5 - d),
            0,
            false,
        );
        // Plate x from c + 0.2 to c + 1.2: its left 0.3 m rests on the cube.
        let plate = add(
            &mut w,
            cuboid(1.0, 0.8, 0.1),
            Vec3::new(c + 0.7, c + 0.05, c + 1.0 + 0.05 + 1e-3),
            0,
            false,
        );
        let m = w.add_master_of_blocks(vec![plate], 0).expect("master");
        if with_bc {
            let bc = MasterBc::tilt(0, -1, Vec3::new(0.0, 0.0, 2.0)).expect("tilt BC");
            w.set_master_bcs(m, vec![bc]).expect("BCs");
        }
        w.begin_run();
        let q0 = w.masters()[m].orientation;
        let mut max_wz: f64 = 0.0;
        let mut max_wy: f64 = 0.0;
        w.run((0.3 / w.dt()) as u64, |w| {
            let ms = &w.masters()[m];
            max_wz = max_wz.max(ms.angular_velocity.z.abs());
            max_wy = max_wy.max(ms.angular_velocity.y);
            true
        })
        .expect("run");
        let ms = &w.masters()[m];
        let axis_z = ms.orientation * (q0.inverse() * Vec3::z());
        (axis_z.z.acos(), max_wy, max_wz)
    };
    let (tilt, wy, wz) = tilt_of(true);
    eprintln!("tilt BC: plate tilted {tilt:.4} rad, max ω_y {wy:.4}, max |ω_z| {wz:e}");
    assert!(tilt > 0.1, "the plate tips: {tilt} rad");
    assert!(wy > 0.0);
    assert_eq!(wz, 0.0, "no spin about z");
    let (tilt, _, _) = tilt_of(false);
    assert!(tilt < 1e-12, "without the BC the plate stays level: {tilt}");
}

//! Analytical verification of the engine (issue 3 point 8). Each test names its source.
//! Long variants are `#[ignore]`d: run them with `cargo test --test engine_physics -- --ignored`.

use bloks3d::engine::{
    BlockSpec, ContactSpec, InitParams, LawKind, MaterialSpec, PointDepth, World,
};
use bloks3d::geom::{Polyhedron, Vec3};
use nalgebra::UnitQuaternion;

fn cuboid(a: f64, b: f64, c: f64) -> Polyhedron {
    Polyhedron::cuboid(a, b, c).expect("cuboid hull")
}

struct Setup {
    g: Vec3,
    rho: f64,
    kn: f64,
    ks: f64,
    tan_phi: f64,
    size: f64,
    ctdgrt: f64,
    gldgrt: f64,
    frac: f64,
    power2: f64,
    cells: usize,
    bsize: f64,
}

impl Default for Setup {
    fn default() -> Self {
        Setup {
            g: Vec3::new(0.0, 0.0, -9.81),
            rho: 2600.0,
            kn: 1e8,
            ks: 5e7,
            tan_phi: 0.5,
            size: 1.0,
            ctdgrt: 0.0,
            gldgrt: 0.0,
            frac: 0.1,
            power2: 1.0,
            cells: 20,
            bsize: 10.0,
        }
    }
}

fn world(s: &Setup) -> World {
    let init = InitParams {
        gravity: s.g,
        esizmn: s.size,
        esizmx: s.size,
        bsizmn: s.size,
        bsizav: s.size,
        ctdgrt: s.ctdgrt,
        gldgrt: s.gldgrt,
        frac: s.frac,
        power2: s.power2,
        cells: [s.cells, s.cells, s.cells],
        bsize: s.bsize,
    };
    World::new(
        init,
        &[MaterialSpec::new(1e9, 0.25, s.rho * s.g.norm())],
        &[ContactSpec::new(s.kn, s.ks, s.tan_phi)],
    )
    .expect("world")
}

fn add(w: &mut World, shape: Polyhedron, at: Vec3) -> usize {
    w.add_block(BlockSpec {
        shape,
        position: at,
        rotation: UnitQuaternion::identity(),
        material: 0,
        fixed: false,
        prototype: None,
    })
    .expect("block")
}

/// The domain centre of a Setup (blocks start there, far from the elimination limits).
fn centre(s: &Setup) -> f64 {
    0.5 * s.cells as f64 * s.bsize
}

/// Free fall from rest: with the original's first-step halving the leapfrog gives
/// z = z0 − ½·g·t² exactly at every step (Eq. 2.15–2.17, engine.md §4.3).
#[test]
fn free_fall_matches_half_g_t_squared() {
    let s = Setup::default();
    let mut w = world(&s);
    let z0 = centre(&s);
    let i = add(&mut w, cuboid(1.0, 1.0, 1.0), Vec3::new(z0, z0, z0));
    w.begin_run();
    let n = 2000;
    w.run(n, |_| true).expect("run");
    let t = n as f64 * w.dt();
    let drop = z0 - w.blocks()[i].position.z;
    let want = 0.5 * 9.81 * t * t;
    assert!(
        ((drop - want) / want).abs() < 1e-9,
        "drop {drop} want {want}"
    );
    // v at t − Δt/2.
    let v = w.blocks()[i].velocity.z;
    let vw = -9.81 * (t - 0.5 * w.dt());
    assert!(((v - vw) / vw).abs() < 1e-9);
    assert!(w.blocks()[i].position.x == z0 && w.blocks()[i].angular_velocity.norm() == 0.0);
}

/// Equilibrium overlap of a cube resting on its four corners with the original's law:
/// 4·(kn·d + K1·d^POWER2) = m·g (engine.md §4.7). POWER2 = 1: d = m·g / (4·(kn + K1)).
fn rest_overlap(w: &World, m: f64, g: f64) -> f64 {
    let p = w.pairs().props[0];
    m * g / (4.0 * (p.kn + p.k1))
}

/// A block at rest on a plane stays at rest, at the static overlap of its force law.
#[test]
fn block_at_rest_on_plane_stays_at_rest() {
    let s = Setup {
        ctdgrt: 0.2,
        ..Setup::default()
    };
    let mut w = world(&s);
    let c = centre(&s);
    w.add_plane(0, Vec3::new(c, c, c), Vec3::z(), vec![])
        .expect("plane");
    let m = s.rho;
    let d = rest_overlap(&w, m, 9.81);
    let i = add(&mut w, cuboid(1.0, 1.0, 1.0), Vec3::new(c, c, c + 0.5 - d));
    w.begin_run();
    w.run(3000, |_| true).expect("run");
    let b = &w.blocks()[i];
    assert!((b.position.x - c).abs() < 1e-12 && (b.position.y - c).abs() < 1e-12);
    assert!(b.angular_velocity.norm() < 1e-9, "{:?}", b.angular_velocity);
    assert!(b.velocity.norm() < 1e-7, "{:?}", b.velocity);
    let overlap = c + 0.5 - b.position.z;
    assert!(
        ((overlap - d) / d).abs() < 0.01,
        "overlap {overlap} static {d}"
    );
    assert_eq!(w.contact_count(), 1);
}

/// An incline tilts gravity instead of the plane (the same problem in the plane's frame):
/// g = 9.81·(sin ψ, 0, −cos ψ), slope downhill along +x.
fn incline(
    psi_deg: f64,
    phi_deg: f64,
    h: f64,
    b: f64,
    ctdgrt: f64,
    gldgrt: f64,
) -> (World, usize, f64) {
    let psi = psi_deg.to_radians();
    let s = Setup {
        g: Vec3::new(psi.sin(), 0.0, -psi.cos()) * 9.81,
        tan_phi: phi_deg.to_radians().tan(),
        size: h,
        kn: 1e8 * h * h,
        ks: 5e7 * h * h,
        ctdgrt,
        gldgrt,
        cells: 10,
        bsize: 20.0 * h,
        ..Setup::default()
    };
    let mut w = world(&s);
    let c = centre(&s);
    w.add_plane(0, Vec3::new(c, c, c), Vec3::z(), vec![])
        .expect("plane");
    let m = s.rho * b * h * h;
    let d = rest_overlap(&w, m, 9.81 * psi.cos());
    let i = add(&mut w, cuboid(b, h, h), Vec3::new(c, c, c + 0.5 * h - d));
    (w, i, m)
}

/// 3DEC verification "block on an inclined plane" after Wyllie & Mah (2004): h = 10 m,
/// φ = 40.1°, ψ = 40°: tan ψ < tan φ, the block sticks. Gravity is applied suddenly, so the
/// shear spring overshoots during the first steps and the block may creep by a fraction of its
/// elastic displacement m·g·sin ψ/ks before it locks; after 1 s it must not move at all. Just
/// below, at φ = 39.9°, the same block keeps sliding. Contact dashpots are off: the original's
/// shear dashpot adds up to 1% of the shear force to a slipping contact (engine.md §4.7), which
/// would lock the φ = 39.9° block. Global damping (GLDGRT 0.5, which leaves friction alone)
/// settles the normal rattling of the suddenly loaded stable block; the sliding one runs
/// undamped.
#[test]
fn incline_stable_block_sticks_and_slides_just_below_phi() {
    for (phi, sticks, gldgrt) in [(40.1, true, 0.5), (39.9, false, 0.0)] {
        let (mut w, i, m) = incline(40.0, phi, 10.0, 10.0, 0.0, gldgrt);
        let x0 = w.blocks()[i].position.x;
        w.begin_run();
        let dt = w.dt();
        w.run((1.0 / dt) as u64, |_| true).expect("run");
        let x1 = w.blocks()[i].position.x;
        w.run((5.0 / dt) as u64, |_| true).expect("run");
        let x2 = w.blocks()[i].position.x;
        let ks = w.pairs().props[0].ks;
        let elastic = m * 9.81 * 40f64.to_radians().sin() / ks;
        if sticks {
            assert!(
                (x1 - x0).abs() < 5.0 * elastic,
                "φ={phi}: crept {}",
                x1 - x0
            );
            assert!((x2 - x1).abs() < 1e-9, "φ={phi}: still moving {}", x2 - x1);
            assert!(w.blocks()[i].velocity.norm() < 1e-9);
        } else {
            let a = 9.81
                * (40f64.to_radians().sin() - phi.to_radians().tan() * 40f64.to_radians().cos());
            // From t = 1 s to 6 s at acceleration a: Δx ≈ ½·a·(6² − 1²).
            assert!(
                x2 - x1 > 0.9 * 0.5 * a * 35.0,
                "φ={phi}: moved only {}",
                x2 - x1
            );
        }
    }
}

/// 3DEC verification after Wyllie & Mah (2004): h = 5 m, φ = 20°, ψ = 40°: the block slides
/// with a = g·(sin ψ − tan φ·cos ψ), within 1%.
#[test]
fn incline_sliding_block_accelerates_at_g_sin_minus_mu_cos() {
    let (mut w, i, _) = incline(40.0, 20.0, 5.0, 5.0, 0.0, 0.0);
    w.begin_run();
    let dt = w.dt();
    let n1 = (0.5 / dt) as u64;
    let n2 = (1.5 / dt) as u64;
    w.run(n1, |_| true).expect("run");
    let (v1, t1) = (w.blocks()[i].velocity.x, w.time());
    w.run(n2 - n1, |_| true).expect("run");
    let (v2, t2) = (w.blocks()[i].velocity.x, w.time());
    let a = (v2 - v1) / (t2 - t1);
    let (psi, phi) = (40f64.to_radians(), 20f64.to_radians());
    let want = 9.81 * (psi.sin() - phi.tan() * psi.cos());
    assert!(((a - want) / want).abs() < 0.01, "a = {a}, want {want}");
}

/// Toppling on an incline with friction holding (Goodman & Bray 1976; Wyllie & Mah 2004
/// Fig. 9.2): a block of base b (along the slope) and height h topples exactly when
/// b/h < tan ψ. ψ = 30°, tan φ = 1.5; b/h = 0.95·tan ψ topples, 1.05·tan ψ stands.
#[test]
fn incline_block_topples_exactly_when_b_over_h_below_tan_psi() {
    let psi = 30.0f64;
    let tan_psi = psi.to_radians().tan();
    for (ratio, topples) in [(0.95, true), (1.05, false)] {
        let h = 1.0;
        let b = ratio * tan_psi * h;
        let (mut w, i, _) = incline(psi, 56.31, h, b, 0.2, 0.0);
        w.begin_run();
        let n = (3.0 / w.dt()) as u64;
        let mut max_tilt: f64 = 0.0;
        let q0 = w.blocks()[i].orientation;
        w.run(n, |w| {
            let tilt = (q0.inverse() * w.blocks()[i].orientation).angle();
            max_tilt = max_tilt.max(tilt);
            tilt < 0.6
        })
        .expect("run");
        // Friction holds: the base does not slide.
        if topples {
            assert!(
                max_tilt > 0.5,
                "b/h = {ratio}·tanψ should topple, tilt {max_tilt}"
            );
        } else {
            assert!(
                max_tilt < 0.01,
                "b/h = {ratio}·tanψ should stand, tilt {max_tilt}"
            );
        }
    }
}

/// Sets a cube at height `gap` above a plane moving down at `v0`, after the first step so the
/// first-step halving does not touch v0. Returns (world, block, mass, z of plane).
fn impact(ctdgrt: f64) -> (World, usize, f64) {
    let s = Setup {
        g: Vec3::new(0.0, 0.0, -1e-9),
        ctdgrt,
        ..Setup::default()
    };
    let mut w = world(&s);
    w.set_law(LawKind::Linear);
    let c = centre(&s);
    w.add_plane(0, Vec3::new(c, c, c), Vec3::z(), vec![])
        .expect("plane");
    let i = add(
        &mut w,
        cuboid(1.0, 1.0, 1.0),
        Vec3::new(c, c, c + 0.5 + 1e-3),
    );
    let m = w.blocks()[i].mass;
    let tc = std::f64::consts::PI * (m / (4.0 * s.kn)).sqrt();
    w.set_dt(tc / 2000.0);
    w.begin_run();
    w.step().expect("step");
    w.set_block_motion(i, Vec3::new(0.0, 0.0, -1.0), Vec3::zeros());
    (w, i, m)
}

/// Runs an impact to separation; returns (rebound speed / impact speed, contact time).
fn bounce(w: &mut World, i: usize) -> (f64, f64) {
    let v_in = -w.blocks()[i].velocity.z;
    let mut steps_in_contact = 0u64;
    let mut started = false;
    loop {
        w.step().expect("step");
        let touching = w.contact_count() > 0;
        if touching {
            started = true;
            steps_in_contact += 1;
        } else if started {
            break;
        }
        assert!(steps_in_contact < 1_000_000);
    }
    (
        w.blocks()[i].velocity.z / v_in,
        steps_in_contact as f64 * w.dt(),
    )
}

/// Undamped normal impact with the linear law (Eq. 2.8, the documented option), a cube flat on
/// a plane: four corner springs give Kn = 4·kn; a linear spring returns the impact speed
/// (restitution 1 ± 0.01) after a contact time π·√(m/Kn) within 2% (Hertz-free harmonic
/// half-period, e.g. Schwager & Pöschel 2007 §2).
#[test]
fn undamped_impact_restitution_one_and_half_period_contact() {
    let (mut w, i, m) = impact(0.0);
    let kn = w.pairs().props[0].kn;
    let (e, tc) = bounce(&mut w, i);
    let want = std::f64::consts::PI * (m / (4.0 * kn)).sqrt();
    assert!((e - 1.0).abs() < 0.01, "restitution {e}");
    assert!(
        ((tc - want) / want).abs() < 0.02,
        "contact time {tc}, want {want}"
    );
}

/// The restitution of a linear spring–dashpot with the tension cut (the contact ends when the
/// force returns to zero), Schwager & Pöschel (2007), Phys. Rev. E 75: with ω_d = ω₀√(1−ζ²) the
/// contact ends at t_e = (π − atan(2ζ√(1−ζ²)/(1−2ζ²)))/ω_d and e = −ẋ(t_e)/v₀.
fn linear_dashpot_restitution(zeta: f64, w0: f64) -> f64 {
    let wd = w0 * (1.0 - zeta * zeta).sqrt();
    let te = (std::f64::consts::PI
        - (2.0 * zeta * (1.0 - zeta * zeta).sqrt() / (1.0 - 2.0 * zeta * zeta)).atan())
        / wd;
    let xdot = (-zeta * w0 * te).exp() * ((wd * te).cos() - zeta * w0 / wd * (wd * te).sin());
    -xdot
}

/// Damped impact, linear spring–dashpot with the tension cut (contact ends when the force
/// returns to zero): Schwager & Pöschel (2007), Phys. Rev. E 75, eq. for the linear dashpot:
/// with ζ = C/(2√(K m)) and ω_d = ω₀√(1−ζ²), the contact ends at
/// t_e = (π − atan(2ζ√(1−ζ²)/(1−2ζ²)))/ω_d and e = −ẋ(t_e)/v₀.
#[test]
fn damped_impact_matches_linear_spring_dashpot_restitution() {
    let (mut w, i, m) = impact(0.05);
    let kn = w.pairs().props[0].kn;
    let c_total = 4.0 * w.params().consts.aa3;
    let k_total = 4.0 * kn;
    let zeta = c_total / (2.0 * (k_total * m).sqrt());
    assert!(zeta > 0.05 && zeta < 0.5, "ζ = {zeta}");
    let e_want = linear_dashpot_restitution(zeta, (k_total / m).sqrt());
    let (e, _) = bounce(&mut w, i);
    assert!(
        ((e - e_want) / e_want).abs() < 0.02,
        "e = {e}, want {e_want} (ζ = {zeta})"
    );
    // The textbook e = exp(−πζ/√(1−ζ²)) (contact ending at zero overlap) is lower.
    assert!(e > (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp());
}

/// A free asymmetric body (1 × 2 × 3 m box) with the given body-frame ω.
fn spinning(w_body: Vec3) -> (World, usize) {
    let s = Setup {
        g: Vec3::new(0.0, 0.0, -1e-12),
        ..Setup::default()
    };
    let mut w = world(&s);
    let c = centre(&s);
    let i = add(&mut w, cuboid(1.0, 2.0, 3.0), Vec3::new(c, c, c));
    let q = w.blocks()[i].orientation;
    w.set_block_motion(i, Vec3::zeros(), q * w_body);
    w.set_dt(1e-3);
    // As after RRST: no first-step halving of the given spin.
    w.mark_restarted();
    (w, i)
}

fn torque_free(steps: u64) {
    let (mut w, i) = spinning(Vec3::new(0.3, 1.0, 0.5));
    let l0 = w.blocks()[i].angular_momentum();
    let e0 = w.blocks()[i].kinetic_energy();
    let mut worst_l: f64 = 0.0;
    let mut worst_e: f64 = 0.0;
    w.run(steps, |w| {
        let b = &w.blocks()[i];
        worst_l = worst_l.max((b.angular_momentum().norm() / l0.norm() - 1.0).abs());
        worst_e = worst_e.max((b.kinetic_energy() / e0 - 1.0).abs());
        true
    })
    .expect("run");
    eprintln!("{steps} steps: max relative |L| drift {worst_l:e}, KE drift {worst_e:e}");
    assert!(worst_l < 1e-9, "|L| drift {worst_l}");
    assert!(worst_e < 1e-6, "KE drift {worst_e}");
    // The body is asymmetric and tumbles: the body-frame ω changed (the test is not trivial).
    let b = &w.blocks()[i];
    let wb = b.orientation.inverse_transform_vector(&b.angular_velocity);
    assert!((wb - Vec3::new(0.3, 1.0, 0.5)).norm() > 0.05);
}

/// Torque-free rigid body (Euler's equations, Landau & Lifshitz §37): |L| and kinetic energy
/// are constant. CI variant: 20,000 steps.
#[test]
fn torque_free_body_keeps_l_and_energy() {
    torque_free(20_000);
}

/// Long variant: 100,000 steps (`cargo test --test engine_physics -- --ignored`).
#[test]
#[ignore]
fn torque_free_body_keeps_l_and_energy_100k_steps() {
    torque_free(100_000);
}

/// Tennis-racket theorem (Ashbaugh, Chicone & Cushman 1991): spin about the intermediate
/// principal axis flips, spin about the smallest or largest axis stays.
#[test]
fn intermediate_axis_flips_others_stable() {
    let eps = 1e-3;
    for (axis, flips) in [(0usize, false), (1, true), (2, false)] {
        let mut wb = Vec3::new(eps, eps, eps);
        wb[axis] = 2.0;
        let (mut w, i) = spinning(wb);
        let mut min_along: f64 = 2.0;
        w.run(20_000, |w| {
            let b = &w.blocks()[i];
            let now = b.orientation.inverse_transform_vector(&b.angular_velocity);
            min_along = min_along.min(now[axis]);
            true
        })
        .expect("run");
        if flips {
            assert!(
                min_along < -1.9,
                "axis {axis}: ω never reversed ({min_along})"
            );
        } else {
            assert!(min_along > 1.99, "axis {axis}: unstable ({min_along})");
        }
    }
}

/// A master block of two cubes side by side (engine.md §4.4 body model) resting on a plane stays at
/// rest at the static overlap of its eight corners: 8·(kn + K1)·d = m·g.
#[test]
fn master_of_two_cubes_rests_on_plane() {
    let s = Setup {
        ctdgrt: 0.2,
        ..Setup::default()
    };
    let mut w = world(&s);
    let c = centre(&s);
    w.add_plane(0, Vec3::new(c, c, c), Vec3::z(), vec![])
        .expect("plane");
    let p = w.pairs().props[0];
    let m = 2.0 * s.rho;
    let d = m * 9.81 / (8.0 * (p.kn + p.k1));
    let a = add(
        &mut w,
        cuboid(1.0, 1.0, 1.0),
        Vec3::new(c - 0.5, c, c + 0.5 - d),
    );
    let b = add(
        &mut w,
        cuboid(1.0, 1.0, 1.0),
        Vec3::new(c + 0.5, c, c + 0.5 - d),
    );
    let mi = w.add_master_of_blocks(vec![a, b], 0).expect("master");
    assert!((w.masters()[mi].mass - m).abs() < 1e-9);
    // Composite inertia about the long axis's perpendicular: 2·(m₁(1+1)/12 + m₁·0.5²).
    let m1 = s.rho;
    assert!((w.masters()[mi].moments.z - 2.0 * (m1 * 2.0 / 12.0 + m1 * 0.25)).abs() < 1e-6);
    w.begin_run();
    w.run(3000, |_| true).expect("run");
    let ms = &w.masters()[mi];
    assert!((ms.position.x - c).abs() < 1e-9 && ms.velocity.norm() < 1e-7);
    let overlap = c + 0.5 - w.blocks()[a].position.z;
    assert!(
        ((overlap - d) / d).abs() < 0.01,
        "overlap {overlap}, static {d}"
    );
    // The resultant contact force on the master carries its weight.
    assert!(((ms.contact_force.z - m * 9.81) / (m * 9.81)).abs() < 1e-3);
}

/// A velocity-controlled master (a plate driven at 0.1 m/s along x) hits a free cube on a
/// frictionless plane. An imposed-velocity body acts as infinite mass, so the cube leaves at
/// (1 + e)·0.1 m/s with 0 ≤ e ≤ 1 (Newton's impact law) and is never behind the plate.
#[test]
fn driven_master_pushes_a_block() {
    let s = Setup {
        ctdgrt: 0.2,
        tan_phi: 0.0,
        ..Setup::default()
    };
    let mut w = world(&s);
    let c = centre(&s);
    w.add_plane(0, Vec3::new(c, c, c), Vec3::z(), vec![])
        .expect("plane");
    let p = w.pairs().props[0];
    let d = s.rho * 9.81 / (4.0 * (p.kn + p.k1));
    let cube = add(&mut w, cuboid(1.0, 1.0, 1.0), Vec3::new(c, c, c + 0.5 - d));
    let plate = add(
        &mut w,
        cuboid(0.2, 1.0, 1.0),
        Vec3::new(c - 0.65, c, c + 0.55),
    );
    let mi = w.add_master_of_blocks(vec![plate], 0).expect("master");
    w.set_master_control(
        mi,
        bloks3d::engine::MasterControl {
            translation: [Some(0.1), Some(0.0), Some(0.0)],
            rotation: Some(Vec3::zeros()),
            no_spin: None,
        },
    );
    w.begin_run();
    let x0 = w.blocks()[cube].position.x;
    let n = (1.0 / w.dt()) as u64;
    w.run(n, |_| true).expect("run");
    let moved = w.blocks()[cube].position.x - x0;
    // The plate reaches the cube after 0.05 m; by 1 s it has pushed it at least 0.05 m.
    let v = w.blocks()[cube].velocity.x;
    assert!(moved > 0.05 - 1e-3, "cube moved {moved}");
    assert!((0.1 - 1e-3..=0.2 + 1e-3).contains(&v), "cube speed {v}");
    let travelled = w.masters()[mi].position.x - (c - 0.65);
    assert!(
        (travelled - 0.1 * n as f64 * w.dt()).abs() < 1e-9,
        "plate moved {travelled}"
    );
}

/// CDMP (engine.md §4.7): the dashpot of each point is 2ζ√(kn·m_pair) with m_pair the pair's
/// eccentric effective mass, against a plane the block's own 1/(1/m + r²/I_min). The cube's
/// normal impact on its four corners is then the linear spring–dashpot of the test above with
/// C = 4·2ζ√(kn·m_pair), K = 4·kn, and its restitution follows the same formula.
#[test]
fn pair_dashpots_give_the_linear_spring_dashpot_restitution_of_their_ratio() {
    let (mut w, i, m) = impact(0.0);
    w.set_pair_dashpots(0.3).expect("cdmp");
    let kn = w.pairs().props[0].kn;
    let b = &w.blocks()[i];
    let m_pair = 1.0 / (1.0 / b.mass + b.radius * b.radius / b.moments.min());
    let c_total = 4.0 * 2.0 * 0.3 * (kn * m_pair).sqrt();
    let k_total = 4.0 * kn;
    let zeta = c_total / (2.0 * (k_total * m).sqrt());
    assert!(zeta > 0.1 && zeta < 0.5, "ζ = {zeta}");
    let e_want = linear_dashpot_restitution(zeta, (k_total / m).sqrt());
    let (e, _) = bounce(&mut w, i);
    assert!(
        ((e - e_want) / e_want).abs() < 0.02,
        "e = {e}, want {e_want} (ζ = {zeta})"
    );
    // Back to the original's dashpots (CTDGRT 0 here): an elastic bounce.
    let (mut w, i, _) = impact(0.0);
    w.set_pair_dashpots(0.3).expect("cdmp");
    w.set_pair_dashpots(0.0).expect("cdmp off");
    let (e, _) = bounce(&mut w, i);
    assert!((e - 1.0).abs() < 0.01, "restitution {e}");
}

/// VOLC (engine.md §4.6): a cube resting flat on a plane, and on a fixed slab block, has one
/// contact point at the overlap's centroid with depth d = 3V/|S| = 3h (a flat overlap of
/// depth h), so it rests where (kn + K1)·3h = m·g (POWER2 1): h = m·g / (3·(kn + K1)), under
/// its centre.
#[test]
fn volume_contact_cube_rests_at_a_third_of_mg_over_kn() {
    for on_block in [false, true] {
        let s = Setup {
            ctdgrt: 0.2,
            ..Setup::default()
        };
        let mut w = world(&s);
        w.set_point_depth(PointDepth::Volume);
        let c = centre(&s);
        if on_block {
            let slab = w
                .add_block(BlockSpec {
                    shape: cuboid(4.0, 4.0, 1.0),
                    position: Vec3::new(c, c, c - 0.5),
                    rotation: UnitQuaternion::identity(),
                    material: 0,
                    fixed: true,
                    prototype: None,
                })
                .expect("slab");
            assert_eq!(slab, 0);
        } else {
            w.add_plane(0, Vec3::new(c, c, c), Vec3::z(), vec![])
                .expect("plane");
        }
        let m = s.rho;
        let p = w.pairs().props[0];
        let h = m * 9.81 / (3.0 * (p.kn + p.k1));
        let i = add(
            &mut w,
            cuboid(1.0, 1.0, 1.0),
            Vec3::new(c, c, c + 0.5 - 0.5 * h),
        );
        w.begin_run();
        w.run(6000, |_| true).expect("run");
        let b = &w.blocks()[i];
        assert!(b.velocity.norm() < 1e-6, "{:?}", b.velocity);
        assert!(b.angular_velocity.norm() < 1e-9, "{:?}", b.angular_velocity);
        assert!((b.position.x - c).abs() < 1e-9 && (b.position.y - c).abs() < 1e-9);
        let pen = c + 0.5 - b.position.z;
        assert!(
            ((pen - h) / h).abs() < 0.01,
            "on a block {on_block}: penetration {pen}, static {h}"
        );
        assert_eq!(w.contact_count(), 1);
    }
}

/// VOLC, undamped normal impact of a cube flat on a plane with the linear law: the force
/// kn·3h is a linear spring of stiffness 3·kn, so the cube rebounds at its impact speed
/// (restitution 1 ± 0.01) after π·√(m / 3kn) (the harmonic half-period, within 2%).
#[test]
fn volume_contact_impact_is_a_linear_spring_of_three_kn() {
    let (mut w, i, m) = impact(0.0);
    w.set_point_depth(PointDepth::Volume);
    let kn = w.pairs().props[0].kn;
    let (e, tc) = bounce(&mut w, i);
    let want = std::f64::consts::PI * (m / (3.0 * kn)).sqrt();
    assert!((e - 1.0).abs() < 0.01, "restitution {e}");
    assert!(
        ((tc - want) / want).abs() < 0.02,
        "contact time {tc}, want {want}"
    );
}

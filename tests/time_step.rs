//! DTBK, the time step from the blocks (engine `set_time_step_from_blocks`, docs/engine.md
//! §4.1): the step it computes by hand for a cube and a slab, and the instability it removes.
//! A light slab lying on a face is four contact points far off its centroid: at the original's
//! DT = FRAC·2√(ρ·BSIZMN³/kn) (sized for a BSIZMN cube on one point) the explicit scheme is
//! unstable on it and throws it off the plane, at the DTBK step it rests (the launches of
//! perf-drop1000, docs/performance.md).

use bloks3d::engine::{BlockSpec, ContactSpec, EngineError, InitParams, MaterialSpec, World};
use bloks3d::geom::{Polyhedron, Vec3};
use nalgebra::UnitQuaternion;

const RHO: f64 = 2650.0;
const G: f64 = 9.81;
const KN: f64 = 2e7;

/// perf-drop1000's INIT (kn 2e7, ks 1e7, tan φ 0.6, CTDGRT 0.2, FRAC 0.15, POWER2 1,
/// BSIZMN 0.03, BSIZAV 0.0375) in a 0.8 m box of cells, with a floor at z = 0.4.
fn world() -> World {
    let init = InitParams {
        gravity: Vec3::new(0.0, 0.0, -G),
        esizmn: 0.03,
        esizmx: 0.045,
        bsizmn: 0.03,
        bsizav: 0.0375,
        ctdgrt: 0.2,
        gldgrt: 0.0,
        frac: 0.15,
        power2: 1.0,
        cells: [16, 16, 16],
        bsize: 0.05,
    };
    let mut w = World::new(
        init,
        &[MaterialSpec::new(9.79e7, 0.25, RHO * G)],
        &[ContactSpec::new(KN, 1e7, 0.6)],
    )
    .expect("world");
    w.add_plane(0, Vec3::new(0.4, 0.4, 0.4), Vec3::z(), vec![])
        .expect("floor");
    w
}

fn add(w: &mut World, a: f64, b: f64, c: f64, at: Vec3) -> usize {
    w.add_block(BlockSpec {
        shape: Polyhedron::cuboid(a, b, c).expect("cuboid"),
        position: at,
        rotation: UnitQuaternion::identity(),
        material: 0,
        fixed: false,
        prototype: None,
    })
    .expect("block")
}

/// The DTBK step by hand (engine.md §4.1): m_e = 1/(1/m + r²/I_min) with r the bounding
/// radius, the pair mass m_e/2, n points of kn + K1 (K1 = 2·kn·0.05/FRAC at POWER2 1), the
/// dashpot AA3 = CTDGRT·(2/ω₀)·kn per point (ω₀ = √(kn/(ρ·BSIZAV³))), both times 1 + α under
/// local damping α, and ω·DT = 2(√(1 + ζ²) − ζ).
fn dtbk_by_hand(m: f64, i_min: f64, r: f64, points: f64, safety: f64, alpha: f64) -> f64 {
    let me = 1.0 / (1.0 / m + r * r / i_min);
    let mp = 0.5 * me;
    let k = (1.0 + alpha) * points * KN * (1.0 + 0.1 / 0.15);
    let omega0 = (KN / (RHO * 0.0375f64.powi(3))).sqrt();
    let c = (1.0 + alpha) * points * 0.2 * 2.0 / omega0 * KN;
    let zeta = c / (2.0 * (k * mp).sqrt());
    safety * 2.0 * ((1.0 + zeta * zeta).sqrt() - zeta) / (k / mp).sqrt()
}

#[test]
fn dtbk_of_a_cube_and_a_slab_is_the_hand_computed_step() {
    let mut w = world();
    let tol = w.params().consts.tolctc;
    let a = 0.04;
    add(&mut w, a, a, a, Vec3::new(0.3, 0.4, 0.5));
    let (frac, k1, aa3) = (
        w.params().init.frac,
        w.pairs().props[0].k1,
        w.params().consts.aa3,
    );
    let old = w.dt();
    let r = w.set_time_step_from_blocks(0.8, 2.0).expect("dtbk");
    let m = RHO * a.powi(3);
    let want = dtbk_by_hand(
        m,
        m * a * a / 6.0,
        3f64.sqrt() / 2.0 * a + tol / 2.0,
        2.0,
        0.8,
        0.0,
    );
    assert!((r.dt - want).abs() / want < 1e-12, "{} vs {want}", r.dt);
    assert_eq!(w.dt(), r.dt);
    assert_eq!(r.old_dt, old);
    assert_eq!(r.block, 0);
    // FRAC, K1, TOLCTC and the dashpots are the deck's; only DT (and AA1, AA2) follow.
    assert_eq!(w.params().init.frac, frac);
    assert_eq!(w.pairs().props[0].k1, k1);
    assert_eq!(w.params().consts.tolctc, tol);
    assert_eq!(w.params().consts.aa3, aa3);

    // A slab 40 × 40 × 8 mm is lighter than the cube and far more eccentric: it sizes DT.
    let i = add(&mut w, 0.04, 0.04, 0.008, Vec3::new(0.5, 0.4, 0.5));
    let r = w.set_time_step_from_blocks(1.0, 4.0).expect("dtbk");
    let m = RHO * 0.04 * 0.04 * 0.008;
    let i_min = m * (0.04f64.powi(2) + 0.008f64.powi(2)) / 12.0;
    let rad = (0.02f64.powi(2) * 2.0 + 0.004f64.powi(2)).sqrt() + tol / 2.0;
    let want = dtbk_by_hand(m, i_min, rad, 4.0, 1.0, 0.0);
    assert_eq!(r.block, i);
    assert!((r.dt - want).abs() / want < 1e-12, "{} vs {want}", r.dt);
    assert!(
        r.dt < 0.3 * old,
        "DTBK {} against the BSIZMN step {old}",
        r.dt
    );
    // Under local damping α the spring and the dashpot count 1 + α times (LDMP scales the
    // resultant while a block moves away from equilibrium; engine.md §4.1).
    w.set_local_damping(0.7).expect("ldmp");
    let r2 = w.set_time_step_from_blocks(1.0, 4.0).expect("dtbk");
    let want = dtbk_by_hand(m, i_min, rad, 4.0, 1.0, 0.7);
    assert!((r2.dt - want).abs() / want < 1e-12, "{} vs {want}", r2.dt);
    assert!(r2.dt < r.dt);
    // Under CDMP the dashpot is the lightest pair's own, 2ζ√(kn·m_pair) per point: far less
    // over-critical than the original's AA3, so a longer step.
    w.set_local_damping(0.0).expect("ldmp off");
    w.set_pair_dashpots(0.2).expect("cdmp");
    let r3 = w.set_time_step_from_blocks(1.0, 4.0).expect("dtbk");
    let me = 1.0 / (1.0 / m + rad * rad / i_min);
    let mp = 0.5 * me;
    let k = 4.0 * KN * (1.0 + 0.1 / 0.15);
    let c = 4.0 * 2.0 * 0.2 * (KN * mp).sqrt();
    let zeta = c / (2.0 * (k * mp).sqrt());
    let want = 2.0 * ((1.0 + zeta * zeta).sqrt() - zeta) / (k / mp).sqrt();
    assert!((r3.dt - want).abs() / want < 1e-12, "{} vs {want}", r3.dt);
    assert!(r3.dt > 2.0 * r.dt, "{} against {}", r3.dt, r.dt);
}

#[test]
fn dtbk_without_a_free_block_is_an_error() {
    let mut w = world();
    match w.set_time_step_from_blocks(0.5, 2.0) {
        Err(EngineError::Setup(msg)) => assert!(msg.contains("free individual block"), "{msg}"),
        other => panic!("expected a setup error, got {other:?}"),
    }
}

/// The slab's largest speed (m/s, translational plus ω × bounding radius) over `cycles`, or
/// the guard's error.
fn slab_run(dtbk: bool, cycles: u64) -> Result<f64, EngineError> {
    let mut w = world();
    // Resting on its big face at the static overlap, with a slight rocking to start it.
    let m = RHO * 0.04 * 0.04 * 0.008;
    let d = m * G / (4.0 * KN * (1.0 + 0.1 / 0.15));
    let i = add(&mut w, 0.04, 0.04, 0.008, Vec3::new(0.4, 0.4, 0.404 - d));
    w.set_block_motion(i, Vec3::zeros(), Vec3::new(0.05, 0.03, 0.0));
    if dtbk {
        w.set_time_step_from_blocks(1.0, 4.0)?;
    }
    w.begin_run();
    let r = w.blocks()[i].radius;
    let mut vmax: f64 = 0.0;
    let mut left = cycles;
    while left > 0 {
        let n = left.min(100);
        w.run(n, |_| true)?;
        left -= n;
        let b = &w.blocks()[i];
        vmax = vmax.max(b.velocity.norm() + b.angular_velocity.norm() * r);
    }
    Ok(vmax)
}

/// Simulated time 0.2 s either way. At the BSIZMN step the rocking grows until the run stops on
/// a guard or the slab moves at more than 0.5 m/s; at the DTBK step it dies out below 0.01 m/s.
#[test]
fn a_slab_the_bsizmn_step_throws_off_rests_at_the_dtbk_step() {
    let w = world();
    let t = 0.2;
    let legacy = slab_run(false, (t / w.dt()) as u64);
    match legacy {
        Err(e) => eprintln!("BSIZMN step: stopped: {e}"),
        Ok(v) => assert!(v > 0.5, "BSIZMN step: the slab stayed at {v} m/s"),
    }
    let mut w2 = world();
    add(&mut w2, 0.04, 0.04, 0.008, Vec3::new(0.4, 0.4, 0.5));
    let dt = w2.set_time_step_from_blocks(1.0, 4.0).expect("dtbk").dt;
    let v = slab_run(true, (t / dt) as u64).expect("DTBK run");
    assert!(v < 0.01, "DTBK step: the slab reached {v} m/s");
}

//! LDMP, local damping of the blocks (docs/engine.md §4.3), against its analytic decay.
//!
//! With F_i − α·|F_i|·sign(v_i), a mass on a linear spring feels the stiffness k(1 − α) while it
//! moves towards equilibrium (the force is along the motion) and k(1 + α) while it moves away
//! (the force opposes it). Energy is conserved on each quarter: ½k(1 − α)A² = ½mv² = ½k(1 + α)B²,
//! so every half cycle the amplitude falls by √((1 − α)/(1 + α)), independently of the frequency
//! (Cundall's local damping). Here: a 1 m cube on its four corners on a floor, undamped
//! otherwise (CTDGRT 0, GLDGRT 0), started 0.5·d above its static overlap d.

use bloks3d::engine::{BlockSpec, ContactSpec, InitParams, MaterialSpec, World};
use bloks3d::geom::{Polyhedron, Vec3};
use nalgebra::UnitQuaternion;

const RHO: f64 = 2600.0;
const G: f64 = 9.81;

fn world() -> World {
    let init = InitParams {
        gravity: Vec3::new(0.0, 0.0, -G),
        esizmn: 1.0,
        esizmx: 1.0,
        bsizmn: 1.0,
        bsizav: 1.0,
        ctdgrt: 0.0,
        gldgrt: 0.0,
        // ω·DT = 0.057 for the cube on four points (K1 = 50·kn at this FRAC).
        frac: 0.002,
        power2: 1.0,
        cells: [20, 20, 20],
        bsize: 10.0,
    };
    World::new(
        init,
        &[MaterialSpec::new(1e9, 0.25, RHO * G)],
        &[ContactSpec::new(1e8, 5e7, 0.5)],
    )
    .expect("world")
}

/// The cube's successive extreme displacements from its static position (m, signed), from a
/// start 0.5·d above it, with local damping α, over `cycles`.
fn extremes(alpha: f64, cycles: usize) -> Vec<f64> {
    let mut w = world();
    let c = 100.0;
    w.add_plane(0, Vec3::new(c, c, c), Vec3::z(), vec![])
        .expect("plane");
    let p = w.pairs().props[0];
    let m = RHO;
    let d = m * G / (4.0 * (p.kn + p.k1));
    let z_eq = c + 0.5 - d;
    let i = w
        .add_block(BlockSpec {
            shape: Polyhedron::cuboid(1.0, 1.0, 1.0).expect("cube"),
            position: Vec3::new(c, c, z_eq + 0.5 * d),
            rotation: UnitQuaternion::identity(),
            material: 0,
            fixed: false,
            prototype: None,
        })
        .expect("cube");
    w.set_local_damping(alpha).expect("alpha");
    w.begin_run();
    let mut out = vec![0.5 * d];
    let mut last_v = 0.0;
    for _ in 0..cycles {
        w.run(1, |_| true).expect("run");
        let b = &w.blocks()[i];
        let v = b.velocity.z;
        if last_v != 0.0 && v != 0.0 && (v > 0.0) != (last_v > 0.0) {
            out.push(b.position.z - z_eq);
        }
        last_v = v;
    }
    out
}

#[test]
fn local_damping_decays_each_half_cycle_by_the_analytic_ratio() {
    for alpha in [0.0f64, 0.3, 0.7] {
        let r = ((1.0 - alpha) / (1.0 + alpha)).sqrt();
        let x = extremes(alpha, 3000);
        assert!(x.len() >= 7, "α = {alpha}: {} extremes", x.len());
        for k in 1..7 {
            // Alternating sides of the static position.
            assert!(x[k] * x[k - 1] < 0.0, "α = {alpha}: {x:?}");
        }
        // The mean ratio over six half cycles (each sampled extreme is off by the step's
        // discretisation, a few per cent at α = 0.7).
        let ratio = (x[6] / x[0]).abs().powf(1.0 / 6.0);
        assert!(
            (ratio - r).abs() < 0.02 * r,
            "α = {alpha}: mean ratio {ratio}, analytic {r}; {x:?}"
        );
    }
}

/// Out-of-range α is refused; 0 switches damping off.
#[test]
fn local_damping_alpha_must_be_below_one() {
    let mut w = world();
    assert!(w.set_local_damping(1.0).is_err());
    assert!(w.set_local_damping(-0.1).is_err());
    w.set_local_damping(0.5).unwrap();
    assert_eq!(w.local_damping(), 0.5);
    w.set_local_damping(0.0).unwrap();
    assert_eq!(w.local_damping(), 0.0);
}

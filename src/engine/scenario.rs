//! Procedural test and benchmark systems: random convex polyhedra of about 24 corners dropped
//! into a box of five planes (the layout of `examples/perf-drop1000.deck`: 0.03–0.045 m stones,
//! kn 2e7, ks 1e7, tan φ 0.6, CTDGRT 0.2, POWER2 1) but FRAC 0.05: the deck's 0.15 sizes DT for a
//! cube of BSIZMN (engine.md §4.1), four times heavier than these stones, and is unstable with them
//! (the energy guard stops it). Seeded (ChaCha8): the same seed
//! gives the same pile, bit for bit.

use super::body::Prototype;
use super::guard::EngineError;
use super::params::{ContactSpec, InitParams, MaterialSpec};
use super::world::World;
use crate::geom::hull::convex_hull;
use crate::geom::{Polyhedron, Vec3};
use nalgebra::UnitQuaternion;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A random convex polyhedron: `corners` points on a sphere of radius `size/2` with radial
/// jitter (0.8–1.0), hulled. Most points are hull corners.
pub fn random_stone(rng: &mut ChaCha8Rng, size: f64, corners: usize) -> Polyhedron {
    loop {
        let pts: Vec<Vec3> = (0..corners)
            .map(|_| {
                let z: f64 = rng.random_range(-1.0..1.0);
                let t: f64 = rng.random_range(0.0..std::f64::consts::TAU);
                let s = (1.0 - z * z).sqrt();
                let r = 0.5 * size * rng.random_range(0.8..1.0);
                Vec3::new(s * t.cos(), s * t.sin(), z) * r
            })
            .collect();
        if let Ok(p) = convex_hull(&pts) {
            return p;
        }
    }
}

/// Settings of a dropped pile.
#[derive(Clone, Debug)]
pub struct PileSpec {
    /// Number of stones.
    pub blocks: usize,
    /// Corners per stone before hulling.
    pub corners: usize,
    /// RNG seed.
    pub seed: u64,
    /// Gravity (m/s²), along −z.
    pub gravity: f64,
    /// Normal stiffness kn (N/m); ks = kn/2.
    pub kn: f64,
    /// Amplitude of the random initial velocity components (m/s).
    pub agitation: f64,
    /// Initial downward speed of every stone (m/s).
    pub drop_speed: f64,
    /// Global damping ratio GLDGRT (settles the pile: α = 2·GLDGRT·√(kn/(ρ·BSIZAV³))).
    pub gldgrt: f64,
    /// 0: every stone its own random shape; n > 0: a library of n random prototypes, each
    /// stone a scaled, rotated copy of one (as GENB LIBRARY builds a deck's stones; the shapes
    /// are shared).
    pub prototypes: usize,
}

impl Default for PileSpec {
    fn default() -> Self {
        PileSpec {
            blocks: 200,
            corners: 24,
            seed: 1,
            gravity: 9.81,
            kn: 2e7,
            agitation: 0.05,
            drop_speed: 0.0,
            gldgrt: 0.01,
            prototypes: 0,
        }
    }
}

/// Builds the pile: stones on a square lattice (no initial overlap, spacing = 1.02 × the largest
/// stone), inside a box of a floor and four walls, with random orientations and small random
/// velocities. Returns the world ready to run (call `begin_run`).
pub fn dropped_pile(spec: &PileSpec) -> Result<World, EngineError> {
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let (smin, smax) = (0.03, 0.045);
    let spacing = 1.02 * smax;
    let side = ((spec.blocks as f64).powf(1.0 / 3.0) * 0.8).ceil().max(2.0) as usize;
    let layers = spec.blocks.div_ceil(side * side);
    let bsize = 0.05;
    let margin = 2.0 * bsize;
    let width = side as f64 * spacing;
    let height = layers as f64 * spacing;
    let cells_xy = ((width + 2.0 * margin) / bsize).ceil() as usize;
    let cells_z = ((height + 2.0 * margin) / bsize).ceil() as usize;
    let gamma = 26000.0;
    let init = InitParams {
        gravity: Vec3::new(0.0, 0.0, -spec.gravity),
        esizmn: smin,
        esizmx: smax,
        bsizmn: smin,
        bsizav: 0.5 * (smin + smax),
        ctdgrt: 0.2,
        gldgrt: spec.gldgrt,
        frac: 0.05,
        power2: 1.0,
        cells: [cells_xy, cells_xy, cells_z],
        bsize,
    };
    let mut w = World::new(
        init,
        &[MaterialSpec {
            e: 9.79e7,
            nu: 0.25,
            unit_weight: gamma * spec.gravity / 9.81,
        }],
        &[ContactSpec {
            kn: spec.kn,
            ks: 0.5 * spec.kn,
            tan_phi: 0.6,
        }],
    )?;
    let (x0, x1) = (margin, margin + width);
    w.add_plane(0, Vec3::new(x0, x0, margin), Vec3::z(), vec![])?;
    w.add_plane(0, Vec3::new(x0, x0, x0), Vec3::x(), vec![])?;
    w.add_plane(0, Vec3::new(x1, x0, x0), -Vec3::x(), vec![])?;
    w.add_plane(0, Vec3::new(x0, x0, x0), Vec3::y(), vec![])?;
    w.add_plane(0, Vec3::new(x0, x1, x0), -Vec3::y(), vec![])?;
    let library: Vec<Prototype> = (0..spec.prototypes)
        .map(|_| Prototype::new(&random_stone(&mut rng, 1.0, spec.corners)))
        .collect();
    for n in 0..spec.blocks {
        let (i, j, k) = (n % side, (n / side) % side, n / (side * side));
        let size = rng.random_range(smin..smax);
        let proto = if library.is_empty() {
            Prototype::new(&random_stone(&mut rng, size, spec.corners))
        } else {
            library[rng.random_range(0..library.len())].clone()
        };
        let scale = if library.is_empty() { 1.0 } else { size };
        let axis = Vec3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let angle = rng.random_range(0.0..std::f64::consts::TAU);
        let rotation = UnitQuaternion::from_scaled_axis(axis.normalize() * angle);
        let at = Vec3::new(
            x0 + (i as f64 + 0.5) * spacing,
            x0 + (j as f64 + 0.5) * spacing,
            margin + (k as f64 + 0.5) * spacing,
        );
        let b = w.add_block_of(&proto, scale, at, rotation, 0, false, None)?;
        let a = spec.agitation;
        let v = Vec3::new(
            rng.random_range(-1.0..1.0) * a,
            rng.random_range(-1.0..1.0) * a,
            rng.random_range(-1.0..1.0) * a - spec.drop_speed,
        );
        w.set_block_motion(b, v, Vec3::zeros());
    }
    w.reset_energy_guard();
    Ok(w)
}

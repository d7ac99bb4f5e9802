//! The eleven representative aggregate shape libraries of thesis Table 3.1 and Fig. 3.7, from
//! cubical-angular to rounded to flat & elongated.
//!
//! What the thesis text gives: library 1 cubical-angular, AI about 670 (§6.3, Fig. 6.12 bar
//! 1); library 2 AI 570 with F&E 1:1 (§6.1, §5.4, Table 6.1 note; §3.2 also quotes 550 and
//! 1.3:1 for the granite it was matched to); library 3 sub-angular to rounded (§6.2); library
//! 4 rounded, AI 390 (§6.1; 391 in Table 6.1's note); library 8 elongated and rounded (§6.2);
//! libraries 5–11 flat & elongated, F&E up to 3:1 (§6.3). The scan of Table 3.1 keeps the AI
//! row "448 390 620 570 454 347 490" and the F&E row "… 1:1 … 3:1 3:1 3:1 3:1". We read the
//! seven AI values as libraries 3–9 (3 = 448 and 4 = 390 agree with the text, and 8 = 347 is
//! the rounded one of the elongated set) and the four 3:1 as libraries 8–11. Our choices for
//! what the scan lost: libraries 10 and 11 AI 600 and 420 (an angular and a rounded 3:1
//! shape); F&E 1.4, 1.5 and 2.0 for libraries 5, 6 and 7; library 8 rod-like (intermediate
//! dimension near the short one), library 10 plate-like, the others in between.

use super::generate::{GenerateError, Generated, ShapeTarget, generate};
use super::library::{Library, ParticlePrototype};

/// One representative library's target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Representative {
    /// Library number, 1–11.
    pub number: usize,
    /// Description.
    pub description: &'static str,
    /// Target indices.
    pub target: ShapeTarget,
    /// Whether the target comes from the thesis (true) or is our choice for the damaged scan.
    pub from_thesis: bool,
}

const fn rep(
    number: usize,
    description: &'static str,
    ai: f64,
    fe: f64,
    flatness: f64,
    from_thesis: bool,
) -> Representative {
    Representative {
        number,
        description,
        target: ShapeTarget { ai, fe, flatness },
        from_thesis,
    }
}

/// Table 3.1 as reconstructed (see the module notes).
pub const REPRESENTATIVES: [Representative; 11] = [
    rep(1, "cubical, angular", 670.0, 1.0, 0.5, true),
    rep(
        2,
        "cubical, angular (crushed granite)",
        570.0,
        1.0,
        0.5,
        true,
    ),
    rep(3, "cubical, sub-angular to rounded", 448.0, 1.0, 0.5, true),
    rep(4, "cubical, rounded", 390.0, 1.0, 0.5, true),
    rep(5, "flat & elongated, angular", 620.0, 1.4, 0.5, false),
    rep(6, "flat & elongated, angular", 570.0, 1.5, 0.5, false),
    rep(7, "flat & elongated, sub-angular", 454.0, 2.0, 0.5, false),
    rep(8, "elongated, rounded", 347.0, 3.0, 0.15, true),
    rep(9, "flat & elongated, sub-angular", 490.0, 3.0, 0.5, true),
    rep(
        10,
        "flat & elongated (plate-like), angular",
        600.0,
        3.0,
        0.8,
        false,
    ),
    rep(11, "flat & elongated, rounded", 420.0, 3.0, 0.5, false),
];

/// Prototypes per library file. GENB LIBRARY in the original picks t = r mod (NPTLIB − 2) and
/// adds 2 when t > 2 (deck-format.md), so it needs NPTLIB ≥ 3 and never picks prototypes 3 and 4;
/// with 6 prototypes it picks 0, 1, 2 and 5.
pub const PROTOTYPES_PER_LIBRARY: usize = 6;

/// Builds representative library `number` (1–11) with `count` prototypes; prototype k uses
/// seed 1000·number + k.
pub fn build(number: usize, count: usize) -> Result<(Library, Vec<Generated>), GenerateError> {
    let r = REPRESENTATIVES
        .iter()
        .find(|r| r.number == number)
        .ok_or_else(|| {
            GenerateError::Target(format!("no representative library {number} (1–11)"))
        })?;
    let mut lib = Library::default();
    let mut gens = Vec::with_capacity(count);
    for k in 0..count {
        let seed = 1000 * number as u64 + k as u64;
        let g = generate(&r.target, seed)?;
        let caption = format!(
            "Library {} prototype {k}: {}; target AI {:.0} F&E {:.1}, achieved AI {:.0} F&E {:.2} \
             (seed {seed}; size 1 = sieve dimension)",
            r.number, r.description, r.target.ai, r.target.fe, g.indices.ai, g.indices.fe
        );
        lib.particles
            .push(ParticlePrototype::from_polyhedron(&caption, &g.shape));
        gens.push(g);
    }
    Ok((lib, gens))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::indices::{ParticleIndices, ViewFrame, sieve_dimension};
    use std::path::Path;

    /// The eleven library files load, hold 6 prototypes each (sieve dimension 1, centroid at
    /// the origin, farest = farthest corner), and their mean indices are within 15 AI and 5 %
    /// F&E of the targets of Table 3.1 as reconstructed.
    #[test]
    fn eleven_libraries_load_and_meet_targets() {
        for r in &REPRESENTATIVES {
            let path = Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("libraries")
                .join(format!("lib{:02}.lib", r.number));
            let lib = Library::read(&path).unwrap();
            assert_eq!(lib.particles.len(), PROTOTYPES_PER_LIBRARY);
            let (mut ai, mut fe) = (0.0, 0.0);
            for p in &lib.particles {
                let m = crate::geom::mass::mass_properties(&p.shape);
                assert!(m.centroid.norm() < 1e-9);
                assert!((p.farest - p.shape.farthest_corner()).abs() < 1e-12);
                let i = ParticleIndices::of_polyhedron(&p.shape, ViewFrame::AsGiven);
                ai += i.ai;
                fe += i.fe;
            }
            assert!((sieve_dimension(&lib.particles[0].shape) - 1.0).abs() < 1e-6);
            let n = lib.particles.len() as f64;
            let (ai, fe) = (ai / n, fe / n);
            assert!(
                (ai - r.target.ai).abs() <= 15.0,
                "library {}: AI {ai}",
                r.number
            );
            assert!(
                (fe / r.target.fe - 1.0).abs() <= 0.05,
                "library {}: F&E {fe}",
                r.number
            );
        }
    }
}

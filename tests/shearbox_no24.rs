//! Issue 15, point 2: the shear decks with a sample like the laboratory's
//! (`decks/shearbox-no24*.deck`, written by `decks/gen-shearbox-no24.py`; docs/shearbox.md). A
//! run takes about 10 minutes, so CI checks what the decks are, not what they measure: the
//! sample's gradation by mass lies in the AREMA No. 24 band of Table 2.1 at every sieve the band
//! names, the stones are library 2's, and the three decks differ only in the normal stress.

use bloks3d::commands::Dialect;
use bloks3d::commands::init::Init;
use bloks3d::commands::registry::{self, ParseOptions};
use bloks3d::deck::SourceFile;
use bloks3d::gradation::{Arema, Gradation, sample_by_count};
use bloks3d::shape::Library;
use bloks3d::shape::indices::sieve_dimension;
use rand::{Rng, SeedableRng};
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn deck_text(name: &str) -> String {
    std::fs::read_to_string(root().join("decks").join(name)).expect("deck present")
}

fn init_of(name: &str) -> Init {
    commands_of(name)
        .iter()
        .find_map(|n| n.get::<Init>())
        .expect("INIT present")
        .clone()
}

fn commands_of(name: &str) -> Vec<bloks3d::commands::Node> {
    let text = deck_text(name);
    let src = SourceFile::new(name, text.as_str());
    let c = registry::check(
        &src,
        &ParseOptions {
            dialect: Dialect::Auto,
        },
    );
    let errs: Vec<String> = c
        .diags
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.headline(&src))
        .collect();
    assert!(errs.is_empty(), "{name}: {}", errs.join("\n"));
    c.listing
        .stages
        .into_iter()
        .flat_map(|s| s.commands)
        .collect()
}

/// GENB LIBRARY draws sizes by count from the INIT gradation (docs/gradations.md), so the deck
/// tabulates the count distribution that makes the mass follow No. 24. Sampled as GENB samples
/// (the original's count rule, a uniformly drawn prototype of the deck's library), 20,000 stones
/// sieved by their sieve dimension and weighed by their volume: the mass passing lies within the
/// band of Table 2.1 at 12.7, 19.1, 38.1, 63.5 and 76.2 mm, every size is within the
/// generator's 25.4-63.5 mm, and at 38.1 mm the mass passing is within 2 percentage points of
/// the band midpoint the generator aims at (42.5 %; library 2's sieve dimension is its size).
#[test]
fn no24_sample_lies_in_the_arema_24_band() {
    let init = init_of("shearbox-no24.deck");
    let sizes: Vec<f64> = init.gradation.iter().map(|p| p.size.value).collect();
    let cum: Vec<f64> = init.gradation.iter().map(|p| p.cumfrac.value).collect();
    let g = Gradation::from_points(&sizes, &cum).expect("a valid gradation");
    let text = deck_text("shearbox-no24.deck");
    assert!(
        text.contains("// bloks3d-library: ../libraries/shearbox-lib02.lib"),
        "the deck names library 2 with the shear box"
    );
    let lib = Library::read(&root().join("libraries/shearbox-lib02.lib")).expect("library");
    let lib02 = Library::read(&root().join("libraries/lib02.lib")).expect("library 2");
    assert_eq!(lib.particles.len(), lib02.particles.len());
    for (a, b) in lib.particles.iter().zip(&lib02.particles) {
        assert_eq!(
            a.shape.corners, b.shape.corners,
            "the stones are library 2's"
        );
    }
    assert_eq!(lib.masters.len(), 3, "lower box, ring and plate");
    let protos: Vec<(f64, f64)> = lib
        .particles
        .iter()
        .map(|q| {
            (
                sieve_dimension(&q.shape),
                bloks3d::geom::mass::mass_properties(&q.shape).volume,
            )
        })
        .collect();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(15);
    let stones: Vec<(f64, f64)> = (0..20_000)
        .map(|_| {
            let s = sample_by_count(&g, &mut rng);
            assert!((0.0254..=0.0635).contains(&s), "size {s}");
            let k = rng.random_range(0..protos.len());
            (s * protos[k].0, s.powi(3) * protos[k].1)
        })
        .collect();
    let total: f64 = stones.iter().map(|s| s.1).sum();
    let passing = |d: f64| stones.iter().filter(|s| s.0 <= d).map(|s| s.1).sum::<f64>() / total;
    let band = Arema::No24.band();
    for i in 0..band.sieves.len() {
        let p = 100.0 * passing(band.sieves[i]);
        assert!(
            (band.lo[i]..=band.hi[i]).contains(&p),
            "{} mm: {p:.1} % passing, band {}-{} %",
            band.sieves[i] * 1e3,
            band.lo[i],
            band.hi[i]
        );
    }
    let p = passing(0.0381);
    assert!(
        (p - 0.425).abs() < 0.02,
        "38.1 mm: {:.1} % passing",
        100.0 * p
    );
}

/// The sample is prepared and rested with the contact points at their true depth (CPTD, from
/// before the first stone), as docs/shearbox.md says it must be to come to rest.
#[test]
fn no24_decks_use_true_depth_contact_points_from_the_start() {
    let cmds = commands_of("shearbox-no24.deck");
    let cptd = cmds
        .iter()
        .position(|n| {
            n.get::<bloks3d::commands::cptd::Cptd>()
                .is_some_and(|c| c.mode.value == 1)
        })
        .expect("CPTD 1 in the deck");
    let genb = cmds
        .iter()
        .position(|n| n.get::<bloks3d::commands::genb::Genb>().is_some())
        .expect("GENB in the deck");
    assert!(cptd < genb, "CPTD comes before the first stone");
    assert!(
        cmds.iter()
            .any(|n| n.get::<bloks3d::commands::rest::Rest>().is_some()),
        "the deck rests the sample before shearing"
    );
}

/// The three decks are one sample at three normal stresses: the same text but for the stress
/// in the plate's pressure BC and the comments that name it.
#[test]
fn no24_decks_differ_only_in_the_normal_stress() {
    let base = deck_text("shearbox-no24.deck");
    for (name, kpa) in [
        ("shearbox-no24-248.deck", 248),
        ("shearbox-no24-317.deck", 317),
    ] {
        let other = deck_text(name);
        let a: Vec<&str> = base.lines().collect();
        let b: Vec<&str> = other.lines().collect();
        assert_eq!(a.len(), b.len(), "{name}");
        for (x, y) in a.iter().zip(&b) {
            if x != y {
                assert!(
                    x.starts_with("//") && y.starts_with("//")
                        || y.contains(&format!("{}", kpa * 1000)),
                    "{name}: `{x}` against `{y}`"
                );
            }
        }
        init_of(name);
    }
}

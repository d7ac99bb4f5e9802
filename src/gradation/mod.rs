//! Gradations: AREMA bands (thesis Table 2.1), the 0.45-power maximum-density line (Eq. 2.1
//! with n = 0.45), the characteristic gradation curves a–f (§5.2, Table 5.1), curves given in
//! INIT (deck-format.md INIT record 6), and block-size sampling so that the generated **mass**
//! follows the curve.
//!
//! Sizes are in metres. A gradation is a list of sieve sizes with the cumulative mass fraction
//! passing each (0–1), interpolated linearly in size between points, as the original reads
//! the INIT table (deck-format.md GENB LIBRARY).
//!
//! **Block size and sieve opening.** GENB LIBRARY multiplies the prototype corners by the
//! block size s. The libraries in `libraries/` are normalised so that a prototype's *sieve
//! dimension* ([`crate::shape::indices::sieve_dimension`]: the side of the smallest square
//! opening it passes through) is 1 at scale 1. A block of size s therefore passes a square
//! sieve of opening d exactly when s ≤ d: the block size **is** the sieve size, and the
//! gradation's sizes can be used as block sizes directly. (cube.lib's unit cube also has sieve
//! dimension 1; poly12.lib's prototypes are normalised to their intermediate extent instead.)

pub mod plot;

use rand::Rng;

/// Why a gradation is not usable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GradationError {
    /// The points are not a cumulative curve.
    #[error("gradation point {index}: {msg}")]
    Point {
        /// 0-based point index.
        index: usize,
        /// What is wrong.
        msg: String,
    },
    /// Too few points, or mismatched lengths.
    #[error("{0}")]
    Shape(String),
}

/// A gradation curve: sieve sizes (m, ascending) and cumulative mass fraction passing (0–1).
#[derive(Clone, Debug, PartialEq)]
pub struct Gradation {
    /// Name for plots and reports.
    pub name: String,
    /// Sieve sizes, ascending, metres.
    pub sizes: Vec<f64>,
    /// Cumulative mass fraction passing each size, non-decreasing, last = 1.
    pub passing: Vec<f64>,
}

impl Gradation {
    /// A gradation from INIT-style points (`size cumfrac`, deck-format.md INIT record 6): sizes
    /// strictly ascending and positive-or-zero, fractions non-decreasing in [0, 1], the last 1.
    pub fn from_points(sizes: &[f64], cumfrac: &[f64]) -> Result<Gradation, GradationError> {
        if sizes.len() != cumfrac.len() {
            return Err(GradationError::Shape(format!(
                "{} sizes but {} cumulative fractions",
                sizes.len(),
                cumfrac.len()
            )));
        }
        if sizes.len() < 2 {
            return Err(GradationError::Shape(format!(
                "a gradation needs at least 2 points; found {}",
                sizes.len()
            )));
        }
        for i in 0..sizes.len() {
            let (s, f) = (sizes[i], cumfrac[i]);
            if !s.is_finite() || s < 0.0 {
                return Err(GradationError::Point {
                    index: i,
                    msg: format!("size must be a finite number ≥ 0; found {s}"),
                });
            }
            if !(0.0..=1.0).contains(&f) {
                return Err(GradationError::Point {
                    index: i,
                    msg: format!("cumulative fraction must lie in 0..1; found {f}"),
                });
            }
            if i > 0 && s <= sizes[i - 1] {
                return Err(GradationError::Point {
                    index: i,
                    msg: format!("sizes must increase; found {s} after {}", sizes[i - 1]),
                });
            }
            if i > 0 && f < cumfrac[i - 1] {
                return Err(GradationError::Point {
                    index: i,
                    msg: format!(
                        "fractions must not decrease; found {f} after {}",
                        cumfrac[i - 1]
                    ),
                });
            }
        }
        let last = cumfrac[cumfrac.len() - 1];
        if (last - 1.0).abs() > 1e-9 {
            return Err(GradationError::Point {
                index: cumfrac.len() - 1,
                msg: format!("the last cumulative fraction must be 1; found {last}"),
            });
        }
        Ok(Gradation {
            name: "INIT".into(),
            sizes: sizes.to_vec(),
            passing: cumfrac.to_vec(),
        })
    }

    /// Renames the curve.
    pub fn named(mut self, name: &str) -> Self {
        self.name = name.to_string();
        self
    }

    /// Mass fraction passing sieve `d` (linear between points; 0 below, 1 above).
    pub fn passing_at(&self, d: f64) -> f64 {
        let n = self.sizes.len();
        if d <= self.sizes[0] {
            return if d < self.sizes[0] {
                0.0
            } else {
                self.passing[0]
            };
        }
        if d >= self.sizes[n - 1] {
            return 1.0;
        }
        let i = self.sizes.partition_point(|&s| s < d);
        let (s0, s1) = (self.sizes[i - 1], self.sizes[i]);
        let (f0, f1) = (self.passing[i - 1], self.passing[i]);
        f0 + (f1 - f0) * (d - s0) / (s1 - s0)
    }

    /// The 0.45-power curve between `dmin` and `dmax` (§5.2): P(d) = (d^0.45 − dmin^0.45) /
    /// (dmax^0.45 − dmin^0.45); with dmin = 0 it is the maximum-density line of Eq. 2.1,
    /// P = (d/D)^0.45. Tabulated at 201 points equally spaced in d^0.45 (linear interpolation
    /// between them is then within 0.02 percentage points of the formula).
    pub fn power_law(dmin: f64, dmax: f64, n: f64) -> Gradation {
        let (a, b) = (dmin.powf(n), dmax.powf(n));
        let k = 200;
        let mut sizes = Vec::with_capacity(k + 1);
        let mut passing = Vec::with_capacity(k + 1);
        for i in 0..=k {
            let x = a + (b - a) * i as f64 / k as f64;
            sizes.push(if i == k {
                dmax
            } else if i == 0 {
                dmin
            } else {
                x.powf(1.0 / n)
            });
            passing.push(i as f64 / k as f64);
        }
        Gradation {
            name: if dmin > 0.0 {
                format!("{n}-power, {:.1}–{:.1} mm", dmin * 1e3, dmax * 1e3)
            } else {
                format!("maximum density ({n}-power), D = {:.1} mm", dmax * 1e3)
            },
            sizes,
            passing,
        }
    }

    /// Maximum-density line (Eq. 2.1, n = 0.45) for maximum size `dmax`.
    pub fn maximum_density(dmax: f64) -> Gradation {
        Self::power_law(0.0, dmax, 0.45)
    }

    /// Characteristic gradation curve `a`–`f` (§5.2, Table 5.1): the 0.45-power line from the
    /// curve's minimum size to the maximum size 76 mm.
    pub fn characteristic(curve: char) -> Option<Gradation> {
        let dmin = CHARACTERISTIC_MIN_SIZES
            .iter()
            .find(|(c, _)| *c == curve.to_ascii_lowercase())?
            .1;
        Some(Self::power_law(dmin, CHARACTERISTIC_MAX_SIZE, 0.45).named(&format!("curve {curve}")))
    }

    /// AREMA gradation (Table 2.1) as the midpoints of its band (see [`Band::midpoint`]).
    pub fn arema(no: Arema) -> Gradation {
        no.band().midpoint()
    }

    /// Looks a curve up by name: `arema24`, `arema25`, `arema3`, `arema4a`, `a`–`f`,
    /// `maxdensity` (D = 76 mm).
    pub fn by_name(name: &str) -> Option<Gradation> {
        let n = name.to_ascii_lowercase().replace([' ', '.', '_', '-'], "");
        match n.as_str() {
            "arema24" | "24" => Some(Self::arema(Arema::No24)),
            "arema25" | "25" => Some(Self::arema(Arema::No25)),
            "arema3" | "3" => Some(Self::arema(Arema::No3)),
            "arema4a" | "4a" => Some(Self::arema(Arema::No4A)),
            "maxdensity" | "maximumdensity" => Some(Self::maximum_density(CHARACTERISTIC_MAX_SIZE)),
            _ if n.len() == 1 => Self::characteristic(n.chars().next()?),
            _ => None,
        }
    }
}

/// Maximum particle size of the characteristic curves (§5.4: 7.6 cm).
pub const CHARACTERISTIC_MAX_SIZE: f64 = 0.076;

/// Minimum particle sizes of the characteristic curves a–f (Table 5.1), metres.
pub const CHARACTERISTIC_MIN_SIZES: [(char, f64); 6] = [
    ('a', 0.022),
    ('b', 0.030),
    ('c', 0.036),
    ('d', 0.041),
    ('e', 0.046),
    ('f', 0.056),
];

/// The AREMA gradations of Table 2.1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arema {
    /// No. 24, 63.5–19.1 mm.
    No24,
    /// No. 25, 63.5–12.7 mm.
    No25,
    /// No. 3, 50.8–25.4 mm.
    No3,
    /// No. 4A, 50.8–19.1 mm.
    No4A,
}

/// A specification band: sieves (m) with the lowest and highest percentage passing allowed.
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    /// Name.
    pub name: String,
    /// Sieve sizes, ascending (m).
    pub sieves: Vec<f64>,
    /// Lower limit of percentage passing.
    pub lo: Vec<f64>,
    /// Upper limit of percentage passing.
    pub hi: Vec<f64>,
    /// The sieve below the smallest listed one at which the midpoint curve is taken to reach
    /// 0 % (the next smaller standard sieve; Table 2.1 gives no value there).
    pub zero_at: f64,
}

impl Arema {
    /// Table 2.1 (AREMA 2000). Sieves 76.2, 63.5, 50.8, 38.1, 25.4, 19.1, 12.7, 9.5, 4.75 mm;
    /// only the sieves the table fills are listed.
    pub fn band(self) -> Band {
        let mm = |v: &[f64]| v.iter().map(|x| x / 1000.0).collect::<Vec<f64>>();
        let (name, sieves, lo, hi, zero) = match self {
            Arema::No24 => (
                "AREMA No. 24",
                mm(&[12.7, 19.1, 38.1, 63.5, 76.2]),
                vec![0.0, 0.0, 25.0, 90.0, 100.0],
                vec![5.0, 10.0, 60.0, 100.0, 100.0],
                9.5,
            ),
            Arema::No25 => (
                "AREMA No. 25",
                mm(&[4.75, 9.5, 12.7, 25.4, 38.1, 50.8, 63.5, 76.2]),
                vec![0.0, 0.0, 5.0, 25.0, 50.0, 60.0, 80.0, 100.0],
                vec![3.0, 10.0, 20.0, 50.0, 70.0, 85.0, 100.0, 100.0],
                2.36,
            ),
            Arema::No3 => (
                "AREMA No. 3",
                mm(&[12.7, 25.4, 38.1, 50.8, 63.5]),
                vec![0.0, 0.0, 35.0, 95.0, 100.0],
                vec![5.0, 15.0, 70.0, 100.0, 100.0],
                9.5,
            ),
            Arema::No4A => (
                "AREMA No. 4A",
                mm(&[9.5, 19.1, 25.4, 38.1, 50.8, 63.5]),
                vec![0.0, 0.0, 10.0, 60.0, 90.0, 100.0],
                vec![3.0, 10.0, 35.0, 90.0, 100.0, 100.0],
                4.75,
            ),
        };
        Band {
            name: name.into(),
            sieves,
            lo,
            hi,
            zero_at: zero / 1000.0,
        }
    }
}

impl Band {
    /// The band's midpoint curve, with 0 % at [`Band::zero_at`].
    pub fn midpoint(&self) -> Gradation {
        let mut sizes = vec![self.zero_at];
        let mut passing = vec![0.0];
        for i in 0..self.sieves.len() {
            sizes.push(self.sieves[i]);
            passing.push((self.lo[i] + self.hi[i]) / 200.0);
        }
        Gradation {
            name: format!("{} (band midpoint)", self.name),
            sizes,
            passing,
        }
    }
}

/// Draws block sizes so that the **mass** of the generated blocks follows a gradation: for
/// blocks of one shape mass ∝ s³, so sizes are drawn from the number density
/// n(s) ∝ m(s)/s³, where m(s) is the curve's mass density (constant on each linear segment).
/// Within a segment [a, b] the inverse CDF is s = (a⁻² − u(a⁻² − b⁻²))^(−1/2).
#[derive(Clone, Debug)]
pub struct SizeSampler {
    segs: Vec<(f64, f64)>, // (a, b) of segments with mass
    cum: Vec<f64>,         // cumulative number weight, last = 1
}

impl SizeSampler {
    /// Builds the sampler. Fails if the curve puts mass at size 0 (infinitely many fines).
    pub fn new(g: &Gradation) -> Result<SizeSampler, GradationError> {
        let mut segs = Vec::new();
        let mut w = Vec::new();
        if g.passing[0] > 0.0 {
            return Err(GradationError::Point {
                index: 0,
                msg: format!(
                    "{:.1} % passes the smallest size {} m; a mass-following sample needs 0 % \
                     there (add a point with fraction 0)",
                    g.passing[0] * 100.0,
                    g.sizes[0]
                ),
            });
        }
        for i in 1..g.sizes.len() {
            let (a, b) = (g.sizes[i - 1], g.sizes[i]);
            let dm = g.passing[i] - g.passing[i - 1];
            if dm <= 0.0 {
                continue;
            }
            if a <= 0.0 {
                return Err(GradationError::Point {
                    index: i,
                    msg: "mass between size 0 and the next point: a mass-following sample \
                          would need infinitely many fine blocks; give a positive minimum size"
                        .into(),
                });
            }
            let density = dm / (b - a);
            w.push(density * (a.powi(-2) - b.powi(-2)) / 2.0);
            segs.push((a, b));
        }
        let total: f64 = w.iter().sum();
        let mut acc = 0.0;
        let cum = w
            .iter()
            .map(|x| {
                acc += x / total;
                acc
            })
            .collect();
        Ok(SizeSampler { segs, cum })
    }

    /// One block size.
    pub fn sample(&self, rng: &mut impl Rng) -> f64 {
        self.size_at(rng.random())
    }

    /// `n` block sizes, stratified: the segment-choice variable runs through the n strata
    /// (k + uₖ)/n and the results are shuffled, which keeps the mass distribution of a finite
    /// sample close to the curve (the heavy large blocks are few, so independent draws
    /// scatter). GENB LIBRARY knows nblk up front and uses this.
    pub fn sample_n(&self, n: usize, rng: &mut impl Rng) -> Vec<f64> {
        let mut out: Vec<f64> = (0..n)
            .map(|k| {
                let u = (k as f64 + rng.random::<f64>()) / n as f64;
                self.size_at(u)
            })
            .collect();
        // Fisher–Yates with the same generator.
        for i in (1..n).rev() {
            let j = rng.random_range(0..=i);
            out.swap(i, j);
        }
        out
    }

    /// Size at number-CDF value `u` ∈ [0, 1).
    fn size_at(&self, u: f64) -> f64 {
        let i = self
            .cum
            .partition_point(|&c| c < u)
            .min(self.segs.len() - 1);
        let c0 = if i == 0 { 0.0 } else { self.cum[i - 1] };
        let t = ((u - c0) / (self.cum[i] - c0)).clamp(0.0, 1.0);
        let (a, b) = self.segs[i];
        let (ia, ib) = (a.powi(-2), b.powi(-2));
        (ia - t * (ia - ib)).powf(-0.5)
    }
}

/// The original's GENB LIBRARY size rule (deck-format.md): p uniform in [0, 1]; the first point i
/// with p ≤ cumfrac[i]; size = SIZ[0] if i = 0, else linear between points i−1 and i. Its
/// sizes follow the curve by **number**, not mass.
pub fn sample_by_count(g: &Gradation, rng: &mut impl Rng) -> f64 {
    let p: f64 = rng.random();
    let i = g.passing.partition_point(|&c| c < p).min(g.sizes.len() - 1);
    if i == 0 {
        return g.sizes[0];
    }
    let (f0, f1) = (g.passing[i - 1], g.passing[i]);
    let t = if f1 > f0 { (p - f0) / (f1 - f0) } else { 1.0 };
    g.sizes[i - 1] + t * (g.sizes[i] - g.sizes[i - 1])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::mass::mass_properties;
    use crate::geom::{Mat3, Polyhedron, Vec3};
    use crate::shape::indices::sieve_dimension;
    use rand::SeedableRng;

    /// Table 2.1 midpoints, e.g. No. 24 at 38.1 mm: (25 + 60)/2 = 42.5 %.
    #[test]
    fn arema_midpoints() {
        let g = Gradation::arema(Arema::No24);
        assert!((g.passing_at(0.0381) - 0.425).abs() < 1e-12);
        assert!((g.passing_at(0.0635) - 0.95).abs() < 1e-12);
        assert_eq!(g.passing_at(0.0095), 0.0);
        let g = Gradation::arema(Arema::No25);
        assert!((g.passing_at(0.0508) - 0.725).abs() < 1e-12);
        for a in [Arema::No24, Arema::No25, Arema::No3, Arema::No4A] {
            let b = a.band();
            let m = b.midpoint();
            assert!(
                Gradation::from_points(&m.sizes, &m.passing).is_ok(),
                "{}",
                b.name
            );
        }
    }

    /// Eq. 2.1 with n = 0.45: (d/D)^0.45; and a truncated characteristic curve is a straight
    /// line in d^0.45 from dmin to 76 mm (§5.2).
    #[test]
    fn power_curves() {
        let g = Gradation::maximum_density(0.076);
        for d in [0.005, 0.019, 0.038, 0.07] {
            assert!(
                (g.passing_at(d) - (d / 0.076f64).powf(0.45)).abs() < 2e-4,
                "{d}"
            );
        }
        let c = Gradation::characteristic('c').unwrap();
        assert_eq!(c.passing_at(0.036), 0.0);
        let mid = ((0.036f64.powf(0.45) + 0.076f64.powf(0.45)) / 2.0).powf(1.0 / 0.45);
        assert!((c.passing_at(mid) - 0.5).abs() < 1e-4);
        assert!(Gradation::characteristic('g').is_none());
    }

    /// INIT points are validated with the offending point named.
    #[test]
    fn init_points_validated() {
        let e = Gradation::from_points(&[0.02, 0.01], &[0.0, 1.0]).unwrap_err();
        assert!(
            e.to_string().contains("point 1: sizes must increase"),
            "{e}"
        );
        let e = Gradation::from_points(&[0.01, 0.02], &[0.0, 0.9]).unwrap_err();
        assert!(
            e.to_string().contains("last cumulative fraction must be 1"),
            "{e}"
        );
        let e = SizeSampler::new(&Gradation::maximum_density(0.076)).unwrap_err();
        assert!(e.to_string().contains("positive minimum size"), "{e}");
    }

    /// The original's count rule: sizes follow the curve by number.
    #[test]
    fn count_rule_follows_number() {
        let g = Gradation::from_points(&[0.01, 0.03], &[0.0, 1.0]).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let n = 20_000;
        let below = (0..n)
            .filter(|_| sample_by_count(&g, &mut rng) <= 0.02)
            .count();
        assert!((below as f64 / n as f64 - 0.5).abs() < 0.02);
    }

    fn rotation(rv: Vec3) -> Mat3 {
        nalgebra::Rotation3::new(rv).into_inner()
    }

    /// Issue 6 sieve test: 2,400 blocks of a generated library (random prototype, size from
    /// the sampler); each block's sieve dimension is its scale × its prototype's measured sieve
    /// dimension (scale-invariant, and rotation-invariant: checked on one rotated block to
    /// 1 %, so the GENB rotation does not enter); its mass is its volume (∝ s³ × prototype
    /// volume). At every sieve of each curve the mass passing is within 3 percentage
    /// points of the curve.
    #[test]
    fn sieved_sample_follows_the_curve() {
        let lib = crate::shape::Library::read(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("libraries/lib02.lib"),
        )
        .unwrap();
        let protos: Vec<(Polyhedron, f64, f64)> = lib
            .particles
            .iter()
            .map(|p| {
                let m = mass_properties(&p.shape);
                (p.shape.clone(), sieve_dimension(&p.shape), m.volume)
            })
            .collect();
        // Rotation invariance of the sieve dimension on one block.
        let (p0, d0, _) = &protos[0];
        let r = rotation(Vec3::new(1.1, -0.4, 2.0));
        let rot = Polyhedron::from_faces(
            p0.corners.iter().map(|c| r * c * 0.05).collect(),
            p0.faces.clone(),
        );
        assert!((sieve_dimension(&rot) / (0.05 * d0) - 1.0).abs() < 0.01);

        let curves = [
            (Gradation::arema(Arema::No24), Arema::No24.band().sieves),
            (Gradation::arema(Arema::No4A), Arema::No4A.band().sieves),
            (
                Gradation::characteristic('a').unwrap(),
                vec![
                    0.022, 0.0254, 0.030, 0.0381, 0.045, 0.0508, 0.060, 0.0635, 0.070, 0.076,
                ],
            ),
        ];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2026);
        for (g, sieves) in &curves {
            let sampler = SizeSampler::new(g).unwrap();
            let n = 2400;
            let sizes = sampler.sample_n(n, &mut rng);
            let blocks: Vec<(f64, f64)> = sizes
                .iter()
                .map(|&s| {
                    let k = rng.random_range(0..protos.len());
                    let (_, d, v) = &protos[k];
                    (s * d, v * s.powi(3))
                })
                .collect();
            let total: f64 = blocks.iter().map(|b| b.1).sum();
            let mut worst: f64 = 0.0;
            for &d in sieves {
                let pass: f64 =
                    blocks.iter().filter(|b| b.0 <= d).map(|b| b.1).sum::<f64>() / total;
                let dev = (pass - g.passing_at(d)).abs() * 100.0;
                worst = worst.max(dev);
            }
            eprintln!(
                "{}: worst deviation {worst:.2} percentage points over {} sieves",
                g.name,
                sieves.len()
            );
            assert!(worst <= 3.0, "{}: {worst:.2} pp", g.name);
        }
    }
}

//! Periodic boundaries (PBND, engine.md §4.9): along an axis made periodic the world repeats
//! with period L = HI − LO. A free individual block whose centroid leaves [LO, HI) re-enters
//! at the other side with its velocity, spin and contacts; every block–block pair is detected
//! between A and the nearest image of B (minimum image), so stones at the two sides touch
//! across the boundary. Fixed blocks, master pieces and planes are never moved by the wrap.
//!
//! Pure functions of positions: the images never enter a restart (they follow from the
//! positions), and a world without periodic axes takes none of these paths.

use crate::geom::Vec3;
use serde::{Deserialize, Serialize};

/// The periodic axes of the world: per axis (x, y, z) the period's [lo, hi), or none.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Periodic {
    /// [lo, hi) of each periodic axis.
    pub axes: [Option<(f64, f64)>; 3],
}

impl Periodic {
    /// Whether some axis is periodic.
    #[inline]
    pub fn any(&self) -> bool {
        self.axes.iter().any(|a| a.is_some())
    }

    /// The periodic axes as (axis, lo, period).
    fn periods(&self) -> impl Iterator<Item = (usize, f64, f64)> + '_ {
        self.axes
            .iter()
            .enumerate()
            .filter_map(|(d, a)| a.map(|(lo, hi)| (d, lo, hi - lo)))
    }

    /// The shift that takes B's centroid `b` to its image nearest to A's centroid `a`
    /// (minimum image: n·L per periodic axis, n = round((a − b)/L)); zero without periodic axes.
    #[inline]
    pub fn image_shift(&self, a: &Vec3, b: &Vec3) -> Vec3 {
        let mut s = Vec3::zeros();
        for (d, _, l) in self.periods() {
            s[d] = ((a[d] - b[d]) / l).round() * l;
        }
        s
    }

    /// The move that brings a centroid `p` back into [lo, hi) on every periodic axis (−n·L,
    /// n = ⌊(p − lo)/L⌋); zero when it is inside.
    pub fn wrap(&self, p: &Vec3) -> Vec3 {
        let mut w = Vec3::zeros();
        for (d, lo, l) in self.periods() {
            let n = ((p[d] - lo) / l).floor();
            if n != 0.0 {
                w[d] = -n * l;
            }
        }
        w
    }

    /// The shifts (other than zero) of the images of a body at `p` that come within `reach`
    /// of the periodic cell [lo, hi): the ghosts the neighbour search must see. Written into
    /// `out` (cleared first), in a fixed order (axis x slowest).
    pub fn ghost_shifts(&self, p: &Vec3, reach: f64, out: &mut Vec<Vec3>) {
        out.clear();
        out.push(Vec3::zeros());
        for (d, lo, l) in self.periods() {
            let hi = lo + l;
            let n_min = ((lo - reach - p[d]) / l).ceil() as i64;
            let n_max = ((hi + reach - p[d]) / l).floor() as i64;
            let base = out.len();
            for i in 0..base {
                for n in n_min..=n_max {
                    if n != 0 {
                        let mut s = out[i];
                        s[d] = n as f64 * l;
                        out.push(s);
                    }
                }
            }
        }
        out.remove(0);
    }
}

/// The half extent of a block's corners about its centroid along axis `d`: how far it reaches
/// across a periodic boundary.
pub fn half_extent(corners: &[Vec3], centre: &Vec3, d: usize) -> f64 {
    corners
        .iter()
        .map(|c| (c[d] - centre[d]).abs())
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn x_periodic(lo: f64, hi: f64) -> Periodic {
        Periodic {
            axes: [Some((lo, hi)), None, None],
        }
    }

    #[test]
    fn the_nearest_image_is_within_half_a_period() {
        let p = x_periodic(0.0, 0.5);
        let a = Vec3::new(0.02, 0.3, 0.1);
        let b = Vec3::new(0.47, -0.2, 0.4);
        let s = p.image_shift(&a, &b);
        assert_eq!(s, Vec3::new(-0.5, 0.0, 0.0));
        assert!(((b + s) - a).x.abs() <= 0.25);
        assert_eq!(p.image_shift(&b, &a), Vec3::new(0.5, 0.0, 0.0));
        assert_eq!(Periodic::default().image_shift(&a, &b), Vec3::zeros());
    }

    #[test]
    fn a_centroid_outside_is_wrapped_by_whole_periods() {
        let p = x_periodic(-0.25, 0.25);
        assert_eq!(
            p.wrap(&Vec3::new(0.26, 1.0, 2.0)),
            Vec3::new(-0.5, 0.0, 0.0)
        );
        assert_eq!(
            p.wrap(&Vec3::new(-0.26, 0.0, 0.0)),
            Vec3::new(0.5, 0.0, 0.0)
        );
        assert_eq!(p.wrap(&Vec3::new(1.3, 0.0, 0.0)), Vec3::new(-1.5, 0.0, 0.0));
        assert_eq!(p.wrap(&Vec3::new(0.1, 0.0, 0.0)), Vec3::zeros());
        // LO belongs to the cell, HI to the next one.
        assert_eq!(p.wrap(&Vec3::new(-0.25, 0.0, 0.0)), Vec3::zeros());
        assert_eq!(
            p.wrap(&Vec3::new(0.25, 0.0, 0.0)),
            Vec3::new(-0.5, 0.0, 0.0)
        );
    }

    #[test]
    fn ghosts_are_the_images_that_reach_the_cell() {
        let p = Periodic {
            axes: [Some((0.0, 1.0)), Some((0.0, 2.0)), None],
        };
        let mut out = Vec::new();
        // Deep inside: no ghost.
        p.ghost_shifts(&Vec3::new(0.5, 1.0, 0.0), 0.1, &mut out);
        assert!(out.is_empty());
        // Near x = lo only: one ghost at +L.
        p.ghost_shifts(&Vec3::new(0.05, 1.0, 0.0), 0.1, &mut out);
        assert_eq!(out, vec![Vec3::new(1.0, 0.0, 0.0)]);
        // Near the corner (x lo, y hi): the two faces and the corner.
        p.ghost_shifts(&Vec3::new(0.05, 1.95, 0.0), 0.1, &mut out);
        assert_eq!(out.len(), 3);
        for s in [
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, -2.0, 0.0),
            Vec3::new(1.0, -2.0, 0.0),
        ] {
            assert!(out.contains(&s), "{s:?} missing from {out:?}");
        }
        // A body whose reach exceeds the period has images on both sides.
        p.ghost_shifts(&Vec3::new(0.5, 1.0, 0.0), 1.2, &mut out);
        assert!(out.contains(&Vec3::new(1.0, 0.0, 0.0)));
        assert!(out.contains(&Vec3::new(-1.0, 0.0, 0.0)));
    }
}

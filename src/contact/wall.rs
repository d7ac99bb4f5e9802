//! Block–plane contact (engine.md §4.5 "Block–wall", §4.6 "Against a wall"): the common plane is the
//! wall itself, facing the block; the gap is the nearest corner's signed distance; there is one
//! contact point per corner past the wall, with overlap = −depth (under VOLC, one point from the
//! block's overlap with the half-space behind the wall, [`wall_volume_point`]).

use super::support::PosedBlock;
use super::{CommonPlane, ContactGeometry, ContactPoint, overlap};
use crate::geom::Vec3;

/// An infinite plane (ABND boundary): a point and a unit normal. Either side can make contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallPlane {
    /// A point on the plane.
    pub point: Vec3,
    /// Unit normal.
    pub normal: Vec3,
}

/// Signed distance of the block centroid from the wall, positive on the normal's side.
#[inline]
pub fn centroid_distance(wall: &WallPlane, centroid: &Vec3) -> f64 {
    wall.normal.dot(&(centroid - wall.point))
}

/// Detects the contact of a block (its global corners and centroid) with a wall, writing the
/// common plane, gap and points into `out` (its point buffer is reused). The block is body A and
/// the wall body B, so the plane normal points from the block towards the wall. Returns `false`
/// (and leaves `out` unspecified) when the pair is dropped: gap > 20·TOLCTC (engine.md §4.5).
pub fn detect_wall(
    corners: &[Vec3],
    centroid: &Vec3,
    wall: &WallPlane,
    tolctc: f64,
    out: &mut ContactGeometry,
) -> bool {
    // The block's side of the wall decides which way the wall faces.
    let side = if centroid_distance(wall, centroid) >= 0.0 {
        1.0
    } else {
        -1.0
    };
    let facing = wall.normal * side;
    let mut gap = f64::INFINITY;
    for c in corners {
        let d = facing.dot(&(c - wall.point));
        if d < gap {
            gap = d;
        }
    }
    if gap > 20.0 * tolctc {
        return false;
    }
    out.plane = CommonPlane {
        normal: -facing,
        point: wall.point,
    };
    out.gap = gap;
    out.points.clear();
    for c in corners {
        let d = facing.dot(&(c - wall.point));
        if d < 0.0 {
            // Room for MAX_CONTACT_POINTS corners, as the original (engine.md §4.6).
            out.points.push(ContactPoint {
                position: c - facing * d,
                overlap: d,
            });
        }
    }
    true
}

/// VOLC (engine.md §4.6) against a wall: after [`detect_wall`] has found the pair, its corner
/// points are replaced by the one point of the block's overlap with the half-space behind the
/// wall ([`super::overlap::volume_point`]).
pub fn wall_volume_point(block: &PosedBlock, out: &mut ContactGeometry) {
    out.points.clear();
    if out.gap >= 0.0 {
        return;
    }
    let facing = -out.plane.normal;
    // The wall stays the contact's plane (S is exactly its normal times the cap's area).
    if let Some((_, p)) = overlap::wall_overlap(block, out.plane.point, facing)
        .and_then(|o| overlap::volume_point(&o))
    {
        out.points.push(p);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corners_past_the_wall_become_points_with_negative_overlap() {
        let wall = WallPlane {
            point: Vec3::zeros(),
            normal: Vec3::z(),
        };
        let corners = [
            Vec3::new(0.0, 0.0, -0.01),
            Vec3::new(1.0, 0.0, 0.02),
            Vec3::new(0.0, 1.0, -0.005),
        ];
        let mut out = ContactGeometry {
            plane: CommonPlane {
                normal: Vec3::z(),
                point: Vec3::zeros(),
            },
            gap: 0.0,
            points: Default::default(),
        };
        assert!(detect_wall(
            &corners,
            &Vec3::new(0.3, 0.3, 0.5),
            &wall,
            1e-3,
            &mut out
        ));
        assert_eq!(out.gap, -0.01);
        assert_eq!(out.points.len(), 2);
        assert_eq!(out.points[0].overlap, -0.01);
        assert_eq!(out.points[0].position, Vec3::zeros());
        // Normal from the block (A) towards the wall (B).
        assert_eq!(out.plane.normal, -Vec3::z());
        // A block on the other side sees the wall facing it.
        let below = [Vec3::new(0.0, 0.0, 0.01)];
        assert!(detect_wall(
            &below,
            &Vec3::new(0.0, 0.0, -0.5),
            &wall,
            1e-3,
            &mut out
        ));
        assert_eq!(out.plane.normal, Vec3::z());
        assert_eq!(out.points.len(), 1);
        // Far away: dropped.
        let far = [Vec3::new(0.0, 0.0, 0.5)];
        assert!(!detect_wall(
            &far,
            &Vec3::new(0.0, 0.0, 1.0),
            &wall,
            1e-3,
            &mut out
        ));
    }
}

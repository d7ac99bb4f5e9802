//! Silhouettes: binary PNG images of a particle's three views (as the UIAIA cameras record
//! them, thesis §2.7 and Fig. 3.1) ↔ outlines.
//!
//! Reading: a pixel belongs to the particle when its luminance is below 128 (dark on light);
//! if most border pixels are dark the image is taken as light on dark and inverted. The outline
//! is traced as the convex hull of the corners of the particle's boundary pixels (pixels with a
//! background 4-neighbour); the thesis's elements are convex, so a non-convex silhouette is
//! replaced by its hull, and [`Silhouette::convexity`] (pixel area / hull area) says by how
//! much. Image rows run downwards; outlines use y upwards, so they stay counter-clockwise.
//!
//! Writing: a pixel is set when its centre lies inside the outline, so an outline whose edges
//! lie on pixel boundaries (e.g. a box aligned with the pixel grid) is reproduced exactly.

use super::indices::{P2, convex_hull_2d, polygon_area};
use image::{GrayImage, Luma};
use std::path::Path;

/// A silhouette's outline and how well its hull represents it.
#[derive(Clone, Debug, PartialEq)]
pub struct Silhouette {
    /// Counter-clockwise convex outline, in units of `pixel` (y up, bounding box centred at 0).
    pub outline: Vec<P2>,
    /// Number of particle pixels × pixel².
    pub pixel_area: f64,
    /// `pixel_area` / hull area (1 for a convex silhouette, less for a non-convex one).
    pub convexity: f64,
}

/// Why a silhouette could not be read.
#[derive(Debug, thiserror::Error)]
pub enum SilhouetteError {
    /// The file could not be opened or decoded.
    #[error("{path}: cannot read the image: {source}")]
    Image {
        /// File.
        path: String,
        /// Cause.
        source: image::ImageError,
    },
    /// No particle pixels.
    #[error("{0}: no particle pixels (expected a dark particle on a light background)")]
    Empty(String),
}

/// Traces the outline of a grey image (see the module notes). `pixel` is the pixel size.
pub fn trace(img: &GrayImage, pixel: f64, name: &str) -> Result<Silhouette, SilhouetteError> {
    let (w, h) = img.dimensions();
    let mut border_dark = 0usize;
    let mut border = 0usize;
    for (x, y, p) in img.enumerate_pixels() {
        if x == 0 || y == 0 || x + 1 == w || y + 1 == h {
            border += 1;
            if p[0] < 128 {
                border_dark += 1;
            }
        }
    }
    let invert = 2 * border_dark > border;
    let inside = |x: i64, y: i64| -> bool {
        if x < 0 || y < 0 || x >= w as i64 || y >= h as i64 {
            return false;
        }
        let dark = img.get_pixel(x as u32, y as u32)[0] < 128;
        dark != invert
    };
    let mut pts = Vec::new();
    let mut count = 0usize;
    for y in 0..h as i64 {
        for x in 0..w as i64 {
            if !inside(x, y) {
                continue;
            }
            count += 1;
            if !(inside(x - 1, y) && inside(x + 1, y) && inside(x, y - 1) && inside(x, y + 1)) {
                // Pixel (x, y) covers [x, x+1] × [h−y−1, h−y] with y up.
                let (fx, fy) = (x as f64, (h as i64 - y) as f64);
                pts.extend([
                    P2::new(fx, fy),
                    P2::new(fx + 1.0, fy),
                    P2::new(fx, fy - 1.0),
                    P2::new(fx + 1.0, fy - 1.0),
                ]);
            }
        }
    }
    if count == 0 {
        return Err(SilhouetteError::Empty(name.to_string()));
    }
    let hull = convex_hull_2d(&pts);
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in &hull {
        x0 = x0.min(p.x);
        x1 = x1.max(p.x);
        y0 = y0.min(p.y);
        y1 = y1.max(p.y);
    }
    let c = P2::new((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let outline: Vec<P2> = hull.iter().map(|p| (p - c) * pixel).collect();
    let pixel_area = count as f64 * pixel * pixel;
    let convexity = pixel_area / polygon_area(&outline);
    Ok(Silhouette {
        outline,
        pixel_area,
        convexity,
    })
}

/// Reads and traces a silhouette PNG.
pub fn read_png(path: &Path, pixel: f64) -> Result<Silhouette, SilhouetteError> {
    let name = path.display().to_string();
    let img = image::open(path)
        .map_err(|source| SilhouetteError::Image {
            path: name.clone(),
            source,
        })?
        .to_luma8();
    trace(&img, pixel, &name)
}

/// Rasterises a convex outline: black particle on white, `margin` background pixels around
/// the outline's bounding box, whose lower-left corner falls on a pixel corner.
pub fn rasterize(outline: &[P2], pixel: f64, margin: u32) -> GrayImage {
    let hull = convex_hull_2d(outline);
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in &hull {
        x0 = x0.min(p.x);
        x1 = x1.max(p.x);
        y0 = y0.min(p.y);
        y1 = y1.max(p.y);
    }
    let nx = ((x1 - x0) / pixel - 1e-9).ceil().max(1.0) as u32;
    let ny = ((y1 - y0) / pixel - 1e-9).ceil().max(1.0) as u32;
    let (w, h) = (nx + 2 * margin, ny + 2 * margin);
    let mut img = GrayImage::from_pixel(w, h, Luma([255]));
    let n = hull.len();
    for row in 0..h {
        for col in 0..w {
            // Centre of the pixel in outline coordinates (y up).
            let px = x0 + (col as f64 - margin as f64 + 0.5) * pixel;
            let py = y0 + ((h - 1 - row) as f64 - margin as f64 + 0.5) * pixel;
            let p = P2::new(px, py);
            let mut inside = n >= 3;
            for i in 0..n {
                let a = hull[i];
                let b = hull[(i + 1) % n];
                if (b - a).perp(&(p - a)) < 0.0 {
                    inside = false;
                    break;
                }
            }
            if inside {
                img.put_pixel(col, row, Luma([0]));
            }
        }
    }
    img
}

/// Rasterises an outline and writes it as a PNG.
pub fn write_png(outline: &[P2], pixel: f64, path: &Path) -> Result<(), image::ImageError> {
    rasterize(outline, pixel, 4).save(path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::hull::convex_hull;
    use crate::geom::mass::mass_properties;
    use crate::geom::{Polyhedron, Vec3};
    use crate::shape::generate::{ShapeTarget, generate, intersect_views};
    use crate::shape::indices::{ParticleIndices, ViewFrame, view_outlines};

    /// Polyhedron → three silhouette PNGs → traced outlines → extruded and intersected.
    fn round_trip(p: &Polyhedron, pixel: f64) -> (Polyhedron, [Silhouette; 3]) {
        let dir = tempfile::tempdir().unwrap();
        let views = view_outlines(p, ViewFrame::AsGiven);
        let sil: Vec<Silhouette> = views
            .iter()
            .enumerate()
            .map(|(k, v)| {
                let path = dir.path().join(format!("view{k}.png"));
                write_png(v, pixel, &path).unwrap();
                read_png(&path, pixel).unwrap()
            })
            .collect();
        let q = intersect_views(&sil[0].outline, &sil[1].outline, &sil[2].outline, 0.02).unwrap();
        let s: [Silhouette; 3] = sil.try_into().unwrap();
        (q, s)
    }

    fn cuboid(a: f64, b: f64, c: f64) -> Polyhedron {
        Polyhedron::cuboid(a, b, c).unwrap()
    }

    /// Issue 6 round trip, box: 60 × 40 × 20 mm at 0.5 mm pixels: the three views determine a
    /// box, and its edges fall on pixel boundaries, so volume (48,000 mm³), AI and F&E (3) come
    /// back exactly.
    #[test]
    fn box_round_trip_is_exact() {
        let b = cuboid(60.0, 40.0, 20.0);
        let (q, sil) = round_trip(&b, 0.5);
        for s in &sil {
            assert_eq!(s.outline.len(), 4);
            assert!((s.convexity - 1.0).abs() < 1e-12);
        }
        assert!((mass_properties(&q).volume - 48_000.0).abs() < 1e-6);
        let i0 = ParticleIndices::of_polyhedron(&b, ViewFrame::AsGiven);
        let i1 = ParticleIndices::of_polyhedron(&q, ViewFrame::AsGiven);
        assert_eq!(i0.ai, i1.ai);
        assert!((i1.fe - 3.0).abs() < 1e-12);
    }

    /// Round trip of a generated element (AI 500, F&E 1.5). A generated element is itself the
    /// intersection of three extrusions, so its views determine it; what is lost is the
    /// rasterisation (sieve dimension 1 = 200 pixels): volume within 1.5 %, F&E within 1.5 %,
    /// AI within 30.
    #[test]
    fn generated_element_round_trip() {
        let g = generate(
            &ShapeTarget {
                ai: 500.0,
                fe: 1.5,
                flatness: 0.5,
            },
            3,
        )
        .unwrap();
        let (q, _) = round_trip(&g.shape, 1.0 / 200.0);
        let v0 = mass_properties(&g.shape).volume;
        let v1 = mass_properties(&q).volume;
        let i0 = ParticleIndices::of_polyhedron(&g.shape, ViewFrame::AsGiven);
        let i1 = ParticleIndices::of_polyhedron(&q, ViewFrame::AsGiven);
        eprintln!(
            "generated round trip: volume {v0:.5} → {v1:.5} ({:+.2} %), AI {:.0} → {:.0}, F&E {:.3} → {:.3}",
            (v1 / v0 - 1.0) * 100.0,
            i0.ai,
            i1.ai,
            i0.fe,
            i1.fe
        );
        assert!((v1 / v0 - 1.0).abs() < 0.015, "volume {v0} → {v1}");
        assert!(
            (i1.fe / i0.fe - 1.0).abs() < 0.015,
            "F&E {} → {}",
            i0.fe,
            i1.fe
        );
        assert!((i1.ai - i0.ai).abs() <= 30.0, "AI {} → {}", i0.ai, i1.ai);
    }

    /// A shape the three views do not determine: the regular octahedron |x|+|y|+|z| ≤ 1
    /// (V = 4/3). Its views are diamonds; their extrusions intersect in
    /// {|x|+|y|, |x|+|z|, |y|+|z| ≤ 1}, V = 2 (8 octants × 6 orderings × 1/24): the visual hull
    /// overstates the volume by 50 %. Silhouettes at 1/200 pixels (400 across) reproduce that
    /// within 2 % (tracing by pixel corners puts the outline up to half a pixel outside).
    #[test]
    fn octahedron_round_trip_states_visual_hull_error() {
        let pts = [
            Vec3::x(),
            -Vec3::x(),
            Vec3::y(),
            -Vec3::y(),
            Vec3::z(),
            -Vec3::z(),
        ];
        let o = convex_hull(&pts).unwrap();
        let [t, f, s] = view_outlines(&o, ViewFrame::AsGiven);
        let exact_hull = intersect_views(&t, &f, &s, 1e-9).unwrap();
        assert!((mass_properties(&exact_hull).volume - 2.0).abs() < 1e-9);
        let (q, _) = round_trip(&o, 0.005);
        let v = mass_properties(&q).volume;
        eprintln!("octahedron round trip: solid 1.3333, visual hull 2, from silhouettes {v:.4}");
        assert!((v / 2.0 - 1.0).abs() < 0.02, "{v}");
    }

    /// Light-on-dark images are inverted; a non-convex L-shaped silhouette is replaced by its
    /// hull and its convexity (pixel area / hull area = 3/3.5) reported.
    #[test]
    fn tracing_inverts_and_reports_convexity() {
        let mut img = GrayImage::from_pixel(40, 40, Luma([0]));
        for y in 10..30 {
            for x in 10..30 {
                if x < 20 || y >= 20 {
                    img.put_pixel(x, y, Luma([255]));
                }
            }
        }
        let s = trace(&img, 1.0, "L").unwrap();
        assert!((s.pixel_area - 300.0).abs() < 1e-12);
        assert!(
            (s.convexity - 300.0 / 350.0).abs() < 1e-12,
            "{}",
            s.convexity
        );
        let e = trace(&GrayImage::from_pixel(5, 5, Luma([255])), 1.0, "blank").unwrap_err();
        assert!(e.to_string().contains("no particle pixels"));
    }
}

//! `bloks3d plot OUT`: charts of every history CSV in a run folder, and a projected picture of
//! the blocks at a snapshot, as PNG and SVG (plotters), for a look without ParaView.
//!
//! Charts: one per column of every `OUT/*.csv`, against `cycle` (or `--x time`; a CSV without
//! that column uses its first column). Long-format files (a `master` or `block` column as in
//! `masters.csv`, `blocks.csv`) get one line per id. Output: `OUT/plots/<csv>_<column>.{png,svg}`.
//!
//! Blocks: the latest event of `OUT/vtk/blocks.pvd`, or `--snapshot FILE` (a blocks `.vtu`
//! written by bloks3d, or the original's plot file, whose last print is used), drawn as shaded
//! faces (painter's algorithm) in an isometric or axis view, coloured by material:
//! `OUT/plots/view_<cycle or file stem>.{png,svg}`.
//!
//! Text uses DejaVu Sans embedded from the `dejavu` crate: no system font is needed.

use crate::geom::Vec3;
pub use crate::io::vtk_read::{DrawBlock, latest_blocks_vtu, read_blocks, vtu_array};
use anyhow::{Context, anyhow, bail};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::fs;
use std::path::{Path, PathBuf};

/// Arguments of `bloks3d plot`.
#[derive(clap::Args)]
pub struct Args {
    /// Run folder (holds the history CSVs and `vtk/`).
    pub out: PathBuf,
    /// Abscissa of the history charts: `cycle` or `time`.
    #[arg(long, default_value = "cycle")]
    pub x: String,
    /// Picture this snapshot instead of the latest VTK event: a blocks `.vtu` or a plot file.
    #[arg(long)]
    pub snapshot: Option<PathBuf>,
    /// Projection of the blocks picture: `iso`, `xz` (front), `xy` (top) or `yz` (side).
    #[arg(long, default_value = "iso")]
    pub view: String,
    /// Image width in pixels.
    #[arg(long, default_value_t = 900)]
    pub width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 600)]
    pub height: u32,
    /// Skip the blocks picture.
    #[arg(long)]
    pub no_blocks: bool,
}

/// Runs the subcommand; returns the exit status.
pub fn run(args: Args) -> anyhow::Result<i32> {
    if args.x != "cycle" && args.x != "time" {
        bail!("--x: expected `cycle` or `time`, found `{}`", args.x);
    }
    let view = View::parse(&args.view)?;
    if !args.out.is_dir() {
        bail!(
            "{}: expected a run folder, found no such directory",
            args.out.display()
        );
    }
    register_font();
    let dir = args.out.join("plots");
    fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let mut csvs: Vec<PathBuf> = fs::read_dir(&args.out)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "csv") && p.is_file())
        .collect();
    csvs.sort();
    let size = (args.width, args.height);
    let mut written = 0usize;
    for csv in &csvs {
        written += plot_csv(csv, &dir, &args.x, size)
            .with_context(|| format!("plotting {}", csv.display()))?;
    }
    if args.out.join("shear.csv").is_file() {
        written += shear_charts(&args.out, &dir, size)?;
    }
    if !args.no_blocks {
        let source = match &args.snapshot {
            Some(p) => Some(p.clone()),
            None => latest_blocks_vtu(&args.out)?,
        };
        if let Some(src) = source {
            let (label, blocks) = read_blocks(&src)?;
            let stem = format!("view_{label}");
            for ext in ["png", "svg"] {
                let path = dir.join(format!("{stem}.{ext}"));
                draw_blocks(
                    &path,
                    &blocks,
                    view,
                    size,
                    &format!("blocks {label} ({})", args.view),
                )?;
                written += 1;
            }
        }
    }
    println!("{written} images in {}", dir.display());
    Ok(0)
}

/// Registers the embedded plot font (see [`crate::plotstyle`]).
pub fn register_font() {
    if !crate::plotstyle::font_available() {
        eprintln!("warning: the embedded font could not be loaded; plots have no text");
    }
}

fn draw_err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e:?}")
}

/// A parsed history CSV: numbers (NaN for an empty cell, and in a text column such as
/// `shear.csv`'s `phase`, which is not charted).
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
    text: Vec<bool>,
}

fn read_table(path: &Path) -> anyhow::Result<Table> {
    let mut rd = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_path(path)
        .with_context(|| format!("opening {}", path.display()))?;
    let header: Vec<String> = rd.headers()?.iter().map(|s| s.trim().to_string()).collect();
    let mut rows = Vec::new();
    // A column whose first cell is a word (not a number) is text.
    let mut text: Vec<Option<bool>> = vec![None; header.len()];
    for (k, rec) in rd.records().enumerate() {
        let rec = rec.with_context(|| format!("{}: row {}", path.display(), k + 2))?;
        let row = rec
            .iter()
            .enumerate()
            .map(|(c, t)| {
                let t = t.trim();
                if t.is_empty() {
                    return Ok(f64::NAN);
                }
                let parsed = t.parse::<f64>();
                let is_text = match text.get_mut(c) {
                    Some(slot) => *slot.get_or_insert(parsed.is_err()),
                    None => false,
                };
                if is_text {
                    return Ok(f64::NAN);
                }
                parsed.map_err(|_| {
                    anyhow!(
                        "{}: line {}, column {} ({}): expected a number, found `{t}`",
                        path.display(),
                        k + 2,
                        c + 1,
                        header.get(c).map_or("?", |s| s.as_str())
                    )
                })
            })
            .collect::<anyhow::Result<Vec<f64>>>()?;
        rows.push(row);
    }
    let text = text.into_iter().map(|t| t.unwrap_or(false)).collect();
    Ok(Table { header, rows, text })
}

/// Plots every column of one CSV; returns the number of images written.
fn plot_csv(path: &Path, dir: &Path, xname: &str, size: (u32, u32)) -> anyhow::Result<usize> {
    let t = read_table(path)?;
    if t.rows.is_empty() || t.header.len() < 2 {
        return Ok(0);
    }
    let stem = path
        .file_stem()
        .map_or("history".into(), |s| s.to_string_lossy().into_owned());
    let xc = t.header.iter().position(|h| h == xname).unwrap_or(0);
    let idc = t.header.iter().position(|h| h == "master" || h == "block");
    let skip = |c: usize| {
        c == xc
            || Some(c) == idc
            || t.text[c]
            || ["cycle", "time", "time_s"].contains(&t.header[c].as_str())
    };
    let mut n = 0;
    for c in (0..t.header.len()).filter(|&c| !skip(c)) {
        // Series: one per id in long format, else one.
        let mut series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
        for r in &t.rows {
            let label = idc.map_or(String::new(), |i| format!("{} {}", t.header[i], r[i]));
            let pt = (r[xc], r[c]);
            if !(pt.0.is_finite() && pt.1.is_finite()) {
                continue;
            }
            match series.iter_mut().find(|(l, _)| *l == label) {
                Some((_, v)) => v.push(pt),
                None => series.push((label, vec![pt])),
            }
        }
        for ext in ["png", "svg"] {
            let out = dir.join(format!("{stem}_{}.{ext}", sanitize(&t.header[c])));
            let title = format!("{stem}: {}", t.header[c]);
            if ext == "png" {
                let root = BitMapBackend::new(&out, size).into_drawing_area();
                chart(&root, &title, &t.header[xc], &t.header[c], &series)?;
                root.present().map_err(draw_err)?;
            } else {
                let root = SVGBackend::new(&out, size).into_drawing_area();
                chart(&root, &title, &t.header[xc], &t.header[c], &series)?;
                root.present().map_err(draw_err)?;
            }
            n += 1;
        }
    }
    Ok(n)
}

/// The direct shear charts of a run folder with `shear.csv`: `plots/shear_stress.{png,svg}`
/// (shear stress, the plate's and the total normal stress, kPa, against shear displacement, mm)
/// and `plots/shear_dilation.{png,svg}` (the plate's rise since the start of shearing, mm: the
/// sample's dilation, positive when it swells). Returns the number of images.
pub fn shear_charts(out: &Path, dir: &Path, size: (u32, u32)) -> anyhow::Result<usize> {
    use crate::io::shear::{Phase, read_shear_csv};
    let rows = read_shear_csv(&out.join("shear.csv")).map_err(anyhow::Error::msg)?;
    let mm_kpa = |f: fn(&crate::io::shear::ShearRow) -> f64| -> Vec<(f64, f64)> {
        rows.iter()
            .map(|r| (r.displacement * 1e3, f(r) / 1e3))
            .collect()
    };
    let stress = vec![
        ("shear stress".to_string(), mm_kpa(|r| r.shear_stress)),
        (
            "normal stress (plate)".to_string(),
            mm_kpa(|r| r.normal_stress),
        ),
        (
            "normal stress (plate + ring uplift)".to_string(),
            mm_kpa(|r| r.normal_stress_total),
        ),
    ];
    // Dilation: the vertical displacement from the last row before shearing.
    let start = rows
        .iter()
        .position(|r| r.phase == Phase::Shearing)
        .map_or(0, |i| i.saturating_sub(1));
    let z0 = rows.get(start).and_then(|r| r.vertical_displacement);
    let dilation: Vec<(f64, f64)> = match z0 {
        Some(z0) => rows[start..]
            .iter()
            .filter_map(|r| Some((r.displacement * 1e3, (r.vertical_displacement? - z0) * 1e3)))
            .collect(),
        None => Vec::new(),
    };
    type Lines = Vec<(String, Vec<(f64, f64)>)>;
    let charts: [(&str, &str, &str, Lines); 2] = [
        (
            "shear_stress",
            "direct shear: stress against shear displacement",
            "stress (kPa)",
            stress,
        ),
        (
            "shear_dilation",
            "direct shear: dilation (plate rise since shearing began)",
            "dilation (mm)",
            vec![("dilation".to_string(), dilation)],
        ),
    ];
    let mut n = 0;
    for (stem, title, ylabel, series) in &charts {
        if series.iter().all(|(_, v)| v.is_empty()) {
            eprintln!(
                "note: {}: no rows{}: no {stem} chart",
                out.join("shear.csv").display(),
                if *stem == "shear_dilation" {
                    " with a vertical displacement (an older shear.csv)"
                } else {
                    ""
                }
            );
            continue;
        }
        let xlabel = "shear displacement (mm)";
        let png = dir.join(format!("{stem}.png"));
        let root = BitMapBackend::new(&png, size).into_drawing_area();
        chart(&root, title, xlabel, ylabel, series)?;
        root.present().map_err(draw_err)?;
        let svg = dir.join(format!("{stem}.svg"));
        let root = SVGBackend::new(&svg, size).into_drawing_area();
        chart(&root, title, xlabel, ylabel, series)?;
        root.present().map_err(draw_err)?;
        n += 2;
    }
    Ok(n)
}

/// One PNG line chart of `series` (label, points) into `png` (used by `bloks3d run --shear`).
pub fn line_chart_png(
    png: &Path,
    title: &str,
    xlabel: &str,
    ylabel: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> anyhow::Result<()> {
    register_font();
    let root = BitMapBackend::new(png, (900, 600)).into_drawing_area();
    chart(&root, title, xlabel, ylabel, series)?;
    root.present().map_err(draw_err)?;
    Ok(())
}

/// A tick label: plain decimal with 4 significant digits for 1e−3 ≤ |v| < 1e5, else exponent.
fn tick(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        return "0".into();
    }
    if (1e-3..1e5).contains(&a) {
        let dec = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        let s = format!("{v:.dec$}");
        return if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        };
    }
    format!("{v:.2e}")
}

fn sanitize(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// A range padded by 5 % (or ±1 around a constant), over the finite values.
fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo <= f64::EPSILON * hi.abs().max(1.0) {
        let d = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
        return (lo - d, hi + d);
    }
    let p = 0.05 * (hi - lo);
    (lo - p, hi + p)
}

use crate::plotstyle::PALETTE;

fn chart<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    xlabel: &str,
    ylabel: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> anyhow::Result<()> {
    root.fill(&WHITE).map_err(draw_err)?;
    let (x0, x1) = range(series.iter().flat_map(|(_, v)| v.iter().map(|p| p.0)));
    let (y0, y1) = range(series.iter().flat_map(|(_, v)| v.iter().map(|p| p.1)));
    let mut ch = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(draw_err)?;
    ch.configure_mesh()
        .x_desc(xlabel)
        .y_desc(ylabel)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .draw()
        .map_err(draw_err)?;
    for (k, (label, pts)) in series.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        let s = ch
            .draw_series(LineSeries::new(pts.iter().copied(), color.stroke_width(2)))
            .map_err(draw_err)?;
        if !label.is_empty() {
            s.label(label.clone()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
        }
    }
    if series.len() > 1 && series.len() <= 12 {
        ch.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(draw_err)?;
    }
    Ok(())
}

/// Projection of the blocks picture: right, up, and towards-viewer unit vectors.
#[derive(Clone, Copy, Debug)]
pub struct View {
    u: Vec3,
    v: Vec3,
    w: Vec3,
    /// Direction towards the light (from above, in front, to the left).
    light: Vec3,
    /// Axis captions.
    names: (&'static str, &'static str),
}

impl View {
    /// `iso`, `xz`, `xy` or `yz`.
    pub fn parse(name: &str) -> anyhow::Result<Self> {
        let (u, v, names) = match name {
            "xz" => (Vec3::x(), Vec3::z(), ("x (m)", "z (m)")),
            "xy" => (Vec3::x(), Vec3::y(), ("x (m)", "y (m)")),
            "yz" => (Vec3::y(), Vec3::z(), ("y (m)", "z (m)")),
            "iso" => {
                let w = Vec3::new(1.0, -1.0, 1.0).normalize();
                let u = Vec3::z().cross(&w).normalize();
                (u, w.cross(&u), ("projected (m)", "projected (m)"))
            }
            other => bail!("--view: expected iso, xz, xy or yz, found `{other}`"),
        };
        let w = u.cross(&v);
        let light = (w + 0.8 * v - 0.4 * u).normalize();
        Ok(View {
            u,
            v,
            w,
            light,
            names,
        })
    }
}

/// Draws the blocks' faces that look towards the viewer, far to near, shaded by their angle to
/// the view direction.
pub fn draw_blocks(
    path: &Path,
    blocks: &[DrawBlock],
    view: View,
    size: (u32, u32),
    title: &str,
) -> anyhow::Result<()> {
    let is_svg = path.extension().is_some_and(|e| e == "svg");
    if is_svg {
        let root = SVGBackend::new(path, size).into_drawing_area();
        blocks_picture(&root, blocks, view, title)?;
        root.present().map_err(draw_err)
    } else {
        let root = BitMapBackend::new(path, size).into_drawing_area();
        blocks_picture(&root, blocks, view, title)?;
        root.present().map_err(draw_err)
    }
}

/// A projected face: depth towards the viewer, 2-D corners, colour.
type Face2d = (f64, Vec<(f64, f64)>, RGBColor);

fn blocks_picture<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    blocks: &[DrawBlock],
    view: View,
    title: &str,
) -> anyhow::Result<()> {
    root.fill(&WHITE).map_err(draw_err)?;
    let mut polys: Vec<Face2d> = Vec::new();
    for b in blocks {
        let base = PALETTE[b.material.rem_euclid(PALETTE.len() as i64) as usize];
        for f in &b.faces {
            if f.len() < 3 {
                continue;
            }
            let p: Vec<Vec3> = f.iter().map(|&i| b.corners[i]).collect();
            let mut n = Vec3::zeros();
            for k in 0..p.len() {
                n += p[k].cross(&p[(k + 1) % p.len()]);
            }
            let nn = n.norm();
            if nn == 0.0 || n.dot(&view.w) <= 0.0 {
                continue;
            }
            let shade = 0.4 + 0.6 * (n.dot(&view.light) / nn).max(0.0);
            let col = RGBColor(
                (base.0 as f64 * shade) as u8,
                (base.1 as f64 * shade) as u8,
                (base.2 as f64 * shade) as u8,
            );
            let depth = p.iter().map(|q| q.dot(&view.w)).sum::<f64>() / p.len() as f64;
            polys.push((
                depth,
                p.iter().map(|q| (q.dot(&view.u), q.dot(&view.v))).collect(),
                col,
            ));
        }
    }
    polys.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (mut u0, mut u1) = range(polys.iter().flat_map(|p| p.1.iter().map(|q| q.0)));
    let (mut v0, mut v1) = range(polys.iter().flat_map(|p| p.1.iter().map(|q| q.1)));
    // Equal scale on both axes: widen the shorter range to the picture's aspect.
    let (w, h) = root.dim_in_pixel();
    let aspect = (w.saturating_sub(100)).max(1) as f64 / (h.saturating_sub(90)).max(1) as f64;
    let (du, dv) = (u1 - u0, v1 - v0);
    if du / dv < aspect {
        let e = (dv * aspect - du) / 2.0;
        u0 -= e;
        u1 += e;
    } else {
        let e = (du / aspect - dv) / 2.0;
        v0 -= e;
        v1 += e;
    }
    let mut ch = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .build_cartesian_2d(u0..u1, v0..v1)
        .map_err(draw_err)?;
    ch.configure_mesh()
        .disable_mesh()
        .x_desc(view.names.0)
        .y_desc(view.names.1)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .draw()
        .map_err(draw_err)?;
    for (_, pts, col) in &polys {
        ch.draw_series(std::iter::once(Polygon::new(pts.clone(), col.filled())))
            .map_err(draw_err)?;
        let mut ring = pts.clone();
        ring.push(pts[0]);
        ch.draw_series(std::iter::once(PathElement::new(
            ring,
            BLACK.mix(0.6).stroke_width(1),
        )))
        .map_err(draw_err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The iso view is right-handed and looks from (+x, −y, +z); xz looks from −y.
    #[test]
    fn views_are_orthonormal_right_handed() {
        for name in ["iso", "xz", "xy", "yz"] {
            let v = View::parse(name).unwrap();
            assert!((v.u.cross(&v.v) - v.w).norm() < 1e-12, "{name}");
            assert!((v.u.norm() - 1.0).abs() < 1e-12 && v.u.dot(&v.v).abs() < 1e-12);
        }
        assert!((View::parse("xz").unwrap().w + Vec3::y()).norm() < 1e-12);
        assert!(View::parse("iso").unwrap().v.z > 0.0);
        assert!(View::parse("persp").is_err());
    }

    /// A bloks3d blocks .vtu and a plot file read back as the blocks they hold.
    #[test]
    fn reads_vtu_and_plot_file() {
        let s = crate::io::snapshot::fixture::two_cubes();
        let mut buf = Vec::new();
        crate::io::vtk::write_blocks(&mut buf, &s).unwrap();
        let b = crate::io::vtk_read::read_vtu_blocks(&String::from_utf8(buf).unwrap()).unwrap();
        assert_eq!(b.len(), 2);
        assert_eq!(b[1].material, 1);
        assert_eq!(b[1].corners, s.blocks[1].corners);
        assert_eq!(b[1].faces, s.blocks[1].faces);
        let mut buf = Vec::new();
        crate::io::legacy::write_plot(&mut buf, &s).unwrap();
        crate::io::legacy::write_plot(&mut buf, &s).unwrap();
        let p = crate::io::vtk_read::read_plot_blocks(&String::from_utf8(buf).unwrap()).unwrap();
        assert_eq!(p.len(), 2);
        assert_eq!(p[0].faces.len(), 6, "hull of a cube: 6 merged faces");
        assert_eq!(p[1].material, 2, "type 3 → index 2");
    }
}

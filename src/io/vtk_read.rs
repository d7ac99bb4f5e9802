//! Reading blocks back from a run folder: bloks3d's ASCII `.vtu` files (through `vtk/blocks.pvd`)
//! and the original's plot file. `bloks3d plot` draws them; campaign responses measure them.

use crate::geom::Vec3;
use anyhow::{Context, anyhow, bail};
use std::fs;
use std::path::{Path, PathBuf};

/// A block to draw: material, corners (global) and faces (CCW from outside).
pub struct DrawBlock {
    /// Material index (colour).
    pub material: i64,
    /// Corners.
    pub corners: Vec<Vec3>,
    /// Faces.
    pub faces: Vec<Vec<usize>>,
}

/// The latest blocks file of `out/vtk/blocks.pvd`, if any.
pub fn latest_blocks_vtu(out: &Path) -> anyhow::Result<Option<PathBuf>> {
    let pvd = out.join("vtk").join("blocks.pvd");
    let Ok(text) = fs::read_to_string(&pvd) else {
        return Ok(None);
    };
    let last = text
        .lines()
        .rev()
        .find_map(|l| l.split("file=\"").nth(1).and_then(|r| r.split('"').next()));
    Ok(last.map(|f| out.join("vtk").join(f)))
}

/// Reads blocks from a bloks3d `.vtu` or the original's plot file; returns a label (the cycle
/// from a `<part>_<cycle>.vtu` name, else the file stem) and the blocks.
pub fn read_blocks(path: &Path) -> anyhow::Result<(String, Vec<DrawBlock>)> {
    let text = fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let stem = path
        .file_stem()
        .map_or("snapshot".into(), |s| s.to_string_lossy().into_owned());
    let label = stem
        .rsplit('_')
        .next()
        .filter(|t| t.chars().all(|c| c.is_ascii_digit()))
        .map_or(stem.clone(), |t| t.to_string());
    let blocks = if text.trim_start().starts_with("<?xml") || text.contains("<VTKFile") {
        read_vtu_blocks(&text).with_context(|| format!("reading {}", path.display()))?
    } else if text.starts_with("ITEMS: PARTICLES") {
        read_plot_blocks(&text).with_context(|| format!("reading {}", path.display()))?
    } else {
        bail!(
            "{}: expected a VTK .vtu or a plot file (`ITEMS: PARTICLES`)",
            path.display()
        );
    };
    Ok((label, blocks))
}

/// The numbers of the DataArray named `name` in a bloks3d ASCII `.vtu`.
pub fn vtu_array(text: &str, name: &str) -> anyhow::Result<Vec<f64>> {
    let key = format!("Name=\"{name}\"");
    let at = text
        .find(&key)
        .ok_or_else(|| anyhow!("expected a DataArray named `{name}`"))?;
    let body = &text[at..];
    let start = body
        .find('>')
        .ok_or_else(|| anyhow!("unterminated DataArray `{name}`"))?
        + 1;
    let end = body
        .find("</DataArray>")
        .ok_or_else(|| anyhow!("unterminated DataArray `{name}`"))?;
    body[start..end]
        .split_whitespace()
        .map(|t| {
            t.parse::<f64>()
                .map_err(|_| anyhow!("DataArray `{name}`: expected a number, found `{t}`"))
        })
        .collect()
}

pub(crate) fn read_vtu_blocks(text: &str) -> anyhow::Result<Vec<DrawBlock>> {
    let pts = vtu_array(text, "Points")?;
    let points: Vec<Vec3> = pts
        .chunks_exact(3)
        .map(|c| Vec3::new(c[0], c[1], c[2]))
        .collect();
    let conn = vtu_array(text, "connectivity")?;
    let offsets = vtu_array(text, "offsets")?;
    let faces = vtu_array(text, "faces")?;
    let faceoffsets = vtu_array(text, "faceoffsets")?;
    let material = vtu_array(text, "material")?;
    if offsets.len() != faceoffsets.len() || material.len() != offsets.len() {
        bail!("expected one offset, face offset and material per cell");
    }
    let idx = |v: f64, n: usize, what: &str| -> anyhow::Result<usize> {
        let i = v as usize;
        if v < 0.0 || i >= n {
            bail!("{what} index {v} out of range 0..{n}")
        } else {
            Ok(i)
        }
    };
    let mut out = Vec::new();
    let (mut c0, mut f0) = (0usize, 0usize);
    for k in 0..offsets.len() {
        let c1 = offsets[k] as usize;
        let ids: Vec<usize> = conn
            .get(c0..c1)
            .ok_or_else(|| anyhow!("bad offsets"))?
            .iter()
            .map(|&v| idx(v, points.len(), "point"))
            .collect::<anyhow::Result<_>>()?;
        let f1 = faceoffsets[k] as usize;
        let stream = faces
            .get(f0..f1)
            .ok_or_else(|| anyhow!("bad faceoffsets"))?;
        let nf = *stream.first().ok_or_else(|| anyhow!("empty face stream"))? as usize;
        let mut pos = 1;
        let mut fl = Vec::new();
        for _ in 0..nf {
            let n = *stream
                .get(pos)
                .ok_or_else(|| anyhow!("short face stream"))? as usize;
            let face = stream
                .get(pos + 1..pos + 1 + n)
                .ok_or_else(|| anyhow!("short face stream"))?;
            // Global point ids → this block's corner numbers.
            let local = face
                .iter()
                .map(|&g| {
                    let g = idx(g, points.len(), "face point")?;
                    ids.iter()
                        .position(|&i| i == g)
                        .ok_or_else(|| anyhow!("face point {g} not in its cell"))
                })
                .collect::<anyhow::Result<Vec<usize>>>()?;
            fl.push(local);
            pos += 1 + n;
        }
        out.push(DrawBlock {
            material: material[k] as i64,
            corners: ids.iter().map(|&i| points[i]).collect(),
            faces: fl,
        });
        c0 = c1;
        f0 = f1;
    }
    Ok(out)
}

/// The last print of an original plot file: each block's corners (rows after the 8 fixed
/// lines up to the next `Element:` line), faces from their convex hull; the type stands in
/// for the material (the file has none).
pub(crate) fn read_plot_blocks(text: &str) -> anyhow::Result<Vec<DrawBlock>> {
    let last = text.rsplit("ITEMS: PARTICLES").next().unwrap_or("");
    let mut out = Vec::new();
    for (k, chunk) in last.split("Element:").skip(1).enumerate() {
        let rows: Vec<&str> = chunk
            .lines()
            .skip(1)
            .filter(|l| !l.trim().is_empty())
            .collect();
        if rows.len() < 8 {
            bail!(
                "block {}: expected `id,mass,type` and 7 rows before the corners",
                k + 1
            );
        }
        let ty: f64 = rows[0]
            .split(',')
            .nth(2)
            .and_then(|t| t.trim().parse().ok())
            .ok_or_else(|| anyhow!("block {}: bad `id,mass,type` line `{}`", k + 1, rows[0]))?;
        let corners = rows[8..]
            .iter()
            .map(|r| {
                let v: Vec<f64> = r.split(',').filter_map(|t| t.trim().parse().ok()).collect();
                if v.len() == 3 {
                    Ok(Vec3::new(v[0], v[1], v[2]))
                } else {
                    Err(anyhow!("block {}: bad corner row `{r}`", k + 1))
                }
            })
            .collect::<anyhow::Result<Vec<Vec3>>>()?;
        let hull = crate::geom::hull::convex_hull(&corners)
            .map_err(|e| anyhow!("block {}: {e}", k + 1))?;
        out.push(DrawBlock {
            material: ty as i64 - 1,
            corners: hull.corners,
            faces: hull.faces,
        });
    }
    Ok(out)
}

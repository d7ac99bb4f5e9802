//! The original program's files, so existing post-processing keeps working:
//! - the **output file**, which gets a contact print every NPRINT (outputs.md (the original's files));
//! - the **plot file**, which gets a block print every NPLOT (outputs.md (the original's files));
//! - `vect.txt`, contact points and forces, the input of the thesis's MATLAB script "Read in
//!   DEM Output" (appendix C.1; the layout of the C copy's OTSC file without its `stage-k` lines);
//! - `v3d.dat`, block corners, the `csvread` input of "Particle Visualization" (appendix C.3;
//!   the 2005 layout `id,1,type` then one `x,y,z` row per corner).
//!
//! Reals in the output and plot files are C's `%18.16lf` (16 decimals), zero forces of a point
//! without penetration are `%f`, as in the original. `vect.txt` and `v3d.dat` use 16 decimals
//! too (the C copy's OTSC wrote `%f`, 6 decimals; both read the same with `fscanf`/`csvread`).

use super::snapshot::{BodyKind, ContactView, Snapshot};
use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// The output file's contact-print header line (outputs.md (the original's files)).
pub const CONTACT_HEADER: &str =
    "ITEM: A B gap slipped CP->N CP->P Fns Fss[3] num_cntpnt overlap pnt[3] Fnc Fsc[3] force";
/// The plot file's per-block caption line (outputs.md (the original's files)).
pub const ELEMENT_LINE: &str =
    "Element: id mass type centriod[3] minertia[3] princpdir[3][3] velocity[2][3] vertex[n][3]";

/// C's `%18.16lf`: 16 decimals, right-aligned in 18 columns; `nan`, `inf` as glibc prints them.
pub fn c_real(x: f64) -> String {
    c_fixed(x, 16, 18)
}

/// C's `%f`: 6 decimals.
pub fn c_f(x: f64) -> String {
    c_fixed(x, 6, 0)
}

fn c_fixed(x: f64, prec: usize, width: usize) -> String {
    let s = if x.is_nan() {
        if x.is_sign_negative() {
            "-nan".to_string()
        } else {
            "nan".to_string()
        }
    } else if x.is_infinite() {
        if x < 0.0 {
            "-inf".to_string()
        } else {
            "inf".to_string()
        }
    } else {
        format!("{x:.prec$}")
    };
    format!("{s:>width$}")
}

fn triple(v: crate::geom::Vec3, sep: &str) -> String {
    format!("{}{sep}{}{sep}{}", c_real(v.x), c_real(v.y), c_real(v.z))
}

/// One contact print of the output file: the header, then every real contact in directory
/// order (outputs.md (the original's files)). Per point with overlap ≥ 0 the forces print as `%f` zeros.
pub fn write_contacts(w: &mut impl Write, s: &Snapshot) -> io::Result<()> {
    writeln!(w, "{CONTACT_HEADER}")?;
    for c in s.real_contacts() {
        writeln!(w, "Pair")?;
        writeln!(w, "{} {}", c.a, c.b)?;
        writeln!(w, "{} {}", c.a_kind.flag(), c.b_kind.flag())?;
        writeln!(w, "{}", c_real(c.gap))?;
        writeln!(w, "{}", c.slipped as i32)?;
        writeln!(w, "{}", triple(c.normal, " "))?;
        writeln!(w, "{}", triple(c.plane_point, " "))?;
        writeln!(w, "{}", c_real(c.normal_force))?;
        writeln!(w, "{}", triple(c.shear_force, " "))?;
        writeln!(w, "{}", c.points.len())?;
        for (k, p) in c.points.iter().enumerate() {
            writeln!(w, "{}", c_real(p.overlap))?;
            writeln!(w, "{}", triple(p.point, " "))?;
            if p.overlap >= 0.0 {
                let z = c_f(0.0);
                writeln!(w, "{z}")?;
                writeln!(w, "{z} {z} {z}")?;
                writeln!(w, "{z} {z} {z}")?;
            } else {
                writeln!(w, "{}", c_real(p.normal_force))?;
                writeln!(w, "{}", triple(p.shear_force, " "))?;
                writeln!(w, "{}", triple(c.force_on_b(k), " "))?;
            }
        }
    }
    Ok(())
}

/// One plot print (outputs.md (the original's files)): `ITEMS: PARTICLES`, the live block count, then per block the
/// caption line, `id,mass,type` (id = index + 1), centroid, principal moments, the three
/// principal axes, velocity, angular velocity and the corners, comma-separated with 16
/// decimals. In 2-D mode the first half of the corners is written twice, the second time at
/// y + 0.001 (engine.md §4.8).
pub fn write_plot(w: &mut impl Write, s: &Snapshot) -> io::Result<()> {
    writeln!(w, "ITEMS: PARTICLES")?;
    writeln!(w, "{}", s.blocks.len())?;
    for b in &s.blocks {
        writeln!(w, "{ELEMENT_LINE}")?;
        writeln!(w, "{},{},{}", b.id + 1, c_real(b.mass), b.legacy_type())?;
        writeln!(w, "{}", triple(b.centroid, ","))?;
        writeln!(w, "{}", triple(b.principal_moments, ","))?;
        for a in &b.principal_axes {
            writeln!(w, "{}", triple(*a, ","))?;
        }
        writeln!(w, "{}", triple(b.velocity, ","))?;
        writeln!(w, "{}", triple(b.angular_velocity, ","))?;
        if s.two_d {
            let half = &b.corners[..b.corners.len() / 2];
            for c in half {
                writeln!(w, "{}", triple(*c, ","))?;
            }
            for c in half {
                writeln!(
                    w,
                    "{}",
                    triple(*c + crate::geom::Vec3::new(0.0, 0.001, 0.0), ",")
                )?;
            }
        } else {
            for c in &b.corners {
                writeln!(w, "{}", triple(*c, ","))?;
            }
        }
    }
    Ok(())
}

/// True when contact `c` involves block `id` as a block (not a wall), the OTSC selection.
fn involves(c: &ContactView, id: usize) -> bool {
    (c.a == id && c.a_kind != BodyKind::Wall) || (c.b == id && c.b_kind != BodyKind::Wall)
}

/// `vect.txt` (appendix C.1): per real contact (all of them, or those of block `only`)
/// `A B`, `Aflag Bflag`, the point count, then per point a point line and a force line (the
/// force on B; zeros for a point without penetration).
pub fn write_vect(w: &mut impl Write, s: &Snapshot, only: Option<usize>) -> io::Result<()> {
    for c in s
        .real_contacts()
        .filter(|c| only.is_none_or(|id| involves(c, id)))
    {
        writeln!(w, "{} {}", c.a, c.b)?;
        writeln!(w, "{} {}", c.a_kind.flag(), c.b_kind.flag())?;
        writeln!(w, "{}", c.points.len())?;
        for (k, p) in c.points.iter().enumerate() {
            writeln!(w, "{}", triple(p.point, " "))?;
            writeln!(w, "{}", triple(c.force_on_b(k), " "))?;
        }
    }
    Ok(())
}

/// `v3d.dat` (appendix C.3, read with `csvread`): per block `id,1,type` (id = index + 1, type
/// as in the plot file), then one `x,y,z` row per corner in global coordinates.
pub fn write_v3d(w: &mut impl Write, s: &Snapshot) -> io::Result<()> {
    for b in &s.blocks {
        writeln!(w, "{},1,{}", b.id + 1, b.legacy_type())?;
        for c in &b.corners {
            writeln!(w, "{}", triple(*c, ","))?;
        }
    }
    Ok(())
}

/// The closing line of the output file: `Time Step:` and DT with 18 decimals (outputs.md (the original's files)).
pub fn write_time_step(w: &mut impl Write, dt: f64) -> io::Result<()> {
    writeln!(w, "Time Step: {}", c_fixed(dt, 18, 0))
}

/// Which of the original's files a run writes (CNFG extension or CLI flag; see docs/outputs.md).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LegacyOptions {
    /// The output file (contact print every NPRINT), when wanted.
    pub output: Option<PathBuf>,
    /// The plot file (block print every NPLOT), when wanted.
    pub plot: Option<PathBuf>,
    /// Write `vect.txt` every NPRINT and `v3d.dat` every NPLOT in the run folder.
    pub matlab: bool,
    /// Restrict `vect.txt` to the contacts of this block (as OTSC does); `None`: all.
    pub vect_block: Option<usize>,
    /// Keep every event's `vect_<cycle>.txt` / `v3d_<cycle>.dat` under `legacy/` besides the
    /// latest `vect.txt` / `v3d.dat`.
    pub keep_series: bool,
}

/// The original's files of one run.
pub struct LegacyFiles {
    out: PathBuf,
    opts: LegacyOptions,
    output: Option<BufWriter<fs::File>>,
    plot: Option<BufWriter<fs::File>>,
}

impl LegacyFiles {
    /// Creates (truncates) the files chosen in `opts`; `vect.txt`/`v3d.dat` go to `out`.
    pub fn create(out: &Path, opts: &LegacyOptions) -> io::Result<Self> {
        Self::open(out, opts, false)
    }

    /// Reopens the output and plot files for appending after a restart (their earlier prints
    /// are kept as they are).
    pub fn resume(out: &Path, opts: &LegacyOptions) -> io::Result<Self> {
        Self::open(out, opts, true)
    }

    fn open(out: &Path, opts: &LegacyOptions, append: bool) -> io::Result<Self> {
        fs::create_dir_all(out)?;
        let open = |p: &Option<PathBuf>| -> io::Result<Option<BufWriter<fs::File>>> {
            p.as_ref()
                .map(|p| {
                    let f = if append {
                        fs::OpenOptions::new().create(true).append(true).open(p)?
                    } else {
                        fs::File::create(p)?
                    };
                    Ok(BufWriter::new(f))
                })
                .transpose()
        };
        Ok(LegacyFiles {
            out: out.to_path_buf(),
            opts: opts.clone(),
            output: open(&opts.output)?,
            plot: open(&opts.plot)?,
        })
    }

    /// A free line (command echo) in the output file.
    pub fn echo(&mut self, line: &str) -> io::Result<()> {
        if let Some(w) = &mut self.output {
            writeln!(w, "{line}")?;
            w.flush()?;
        }
        Ok(())
    }

    /// The NPRINT event: contact print to the output file, and `vect.txt`.
    pub fn on_print(&mut self, s: &Snapshot) -> io::Result<()> {
        if let Some(w) = &mut self.output {
            write_contacts(w, s)?;
            w.flush()?;
        }
        if self.opts.matlab {
            let mut buf = Vec::new();
            write_vect(&mut buf, s, self.opts.vect_block)?;
            self.store("vect.txt", &format!("vect_{:09}.txt", s.cycle), &buf)?;
        }
        Ok(())
    }

    /// The NPLOT event: plot print to the plot file, and `v3d.dat`.
    pub fn on_plot(&mut self, s: &Snapshot) -> io::Result<()> {
        if let Some(w) = &mut self.plot {
            write_plot(w, s)?;
            w.flush()?;
        }
        if self.opts.matlab {
            let mut buf = Vec::new();
            write_v3d(&mut buf, s)?;
            self.store("v3d.dat", &format!("v3d_{:09}.dat", s.cycle), &buf)?;
        }
        Ok(())
    }

    /// The end of the run: the `Time Step:` line in the output file.
    pub fn finish(&mut self, dt: f64) -> io::Result<()> {
        if let Some(w) = &mut self.output {
            write_time_step(w, dt)?;
            w.flush()?;
        }
        if let Some(w) = &mut self.plot {
            w.flush()?;
        }
        Ok(())
    }

    fn store(&self, latest: &str, numbered: &str, bytes: &[u8]) -> io::Result<()> {
        let tmp = self.out.join(format!("{latest}.tmp"));
        fs::write(&tmp, bytes)?;
        fs::rename(&tmp, self.out.join(latest))?;
        if self.opts.keep_series {
            let dir = self.out.join("legacy");
            fs::create_dir_all(&dir)?;
            fs::write(dir.join(numbered), bytes)?;
        }
        Ok(())
    }
}

/// Readers written from the appendix C MATLAB scripts' reading logic (and from outputs.md (the original's files) for the
/// output and plot files), used by the tests to prove the files parse as those scripts parse
/// them.
/// Readers of the original's files, written from the appendix C scripts' reading logic (and
/// outputs.md (the original's files)): for tests, and for comparing with legacy BLOKS3D outputs.
#[allow(missing_docs)]
pub mod readers {
    /// One `vect.txt` record as the C.1 script reads it with `fscanf`.
    #[derive(Debug, PartialEq)]
    pub struct VectRecord {
        pub a: f64,
        pub b: f64,
        pub a_flag: f64,
        pub b_flag: f64,
        /// Rows of X' (2M rows of 3): odd rows (1-based) points, even rows forces.
        pub rows: Vec<[f64; 3]>,
    }

    /// The C.1 loop: `A = fscanf('%f',1); B = fscanf('%f\n',1); a = ...; b = ...;
    /// M = fscanf('%f\n',1); X = fscanf('%g %g %g\n', [3 2M])` until `feof`. `fscanf` skips
    /// any whitespace, so the reader is a number stream; a short read is an error here
    /// (MATLAB would silently give a short matrix).
    pub fn read_vect(text: &str) -> Result<Vec<VectRecord>, String> {
        let mut it = text.split_whitespace().enumerate().map(|(k, t)| {
            t.parse::<f64>()
                .map_err(|_| format!("number {}: expected a real, found `{t}`", k + 1))
        });
        let mut next = |what: &str| -> Result<Option<f64>, String> {
            match it.next() {
                None => Ok(None),
                Some(r) => r.map(Some).map_err(|e| format!("{e} ({what})")),
            }
        };
        let mut out = Vec::new();
        while let Some(a) = next("A")? {
            let need = |v: Option<f64>, what: &str| v.ok_or(format!("file ends before {what}"));
            let b = need(next("B")?, "B")?;
            let a_flag = need(next("Aflag")?, "Aflag")?;
            let b_flag = need(next("Bflag")?, "Bflag")?;
            let m = need(next("M")?, "M")?;
            let mut rows = Vec::new();
            for _ in 0..(2.0 * m) as usize {
                let x = need(next("x")?, "a point or force row")?;
                let y = need(next("y")?, "a point or force row")?;
                let z = need(next("z")?, "a point or force row")?;
                rows.push([x, y, z]);
            }
            out.push(VectRecord {
                a,
                b,
                a_flag,
                b_flag,
                rows,
            });
        }
        Ok(out)
    }

    /// The C.1 script's tallies for master block `m`: the contact points where A or B is `m`
    /// (`cp`), all contact points (`c`), and the force on `m` summed (A: minus the force row,
    /// B: plus, "the force is in the opposite direction").
    pub fn tally(recs: &[VectRecord], m: f64) -> (usize, usize, [f64; 3]) {
        let (mut cp, mut c, mut f) = (0, 0, [0.0; 3]);
        for r in recs {
            let n = r.rows.len() / 2;
            for k in 0..n {
                let force = r.rows[2 * k + 1];
                for (i, fi) in f.iter_mut().enumerate() {
                    if r.a == m {
                        *fi -= force[i];
                    }
                    if r.b == m {
                        *fi += force[i];
                    }
                }
            }
            if r.a == m {
                cp += n;
            }
            if r.b == m {
                cp += n;
            }
            c += n;
        }
        (cp, c, f)
    }

    /// One particle of `v3d.dat`: number, type, vertices.
    pub type V3dParticle = (i64, i64, Vec<[f64; 3]>);

    /// One point of an output-file contact: overlap, point, Fnc, Fsc, force on B.
    pub type OutPoint = (f64, [f64; 3], f64, [f64; 3], [f64; 3]);

    /// `csvread` then the C.3 loop: rows padded with zeros to the widest row; per particle
    /// `partnum = V(m,1)`, `partype = V(m,3)`, `vertn` from the type (the script hard-codes
    /// 8 for type 1 and 10 otherwise; here the caller's library says), vertices
    /// `V(m+1..m+vertn, 1:3)`, then `m = m + vertn + 1`, for `n` particles.
    pub fn read_v3d(
        text: &str,
        n: usize,
        vertn: impl Fn(i64) -> usize,
    ) -> Result<Vec<V3dParticle>, String> {
        let mut v: Vec<Vec<f64>> = Vec::new();
        for (ln, line) in text.lines().enumerate() {
            let row: Result<Vec<f64>, String> = line
                .split(',')
                .map(|t| {
                    t.trim().parse::<f64>().map_err(|_| {
                        format!("line {}: csvread expected a number, found `{t}`", ln + 1)
                    })
                })
                .collect();
            v.push(row?);
        }
        let width = v.iter().map(Vec::len).max().unwrap_or(0);
        for r in &mut v {
            r.resize(width, 0.0);
        }
        let mut out = Vec::new();
        let mut m = 0usize;
        for i in 0..n {
            let head = v
                .get(m)
                .ok_or(format!("particle {}: file ends at row {}", i + 1, m + 1))?;
            let (num, ty) = (head[0] as i64, head[2] as i64);
            let k = vertn(ty);
            let verts = (1..=k)
                .map(|j| {
                    v.get(m + j)
                        .map(|r| [r[0], r[1], r[2]])
                        .ok_or(format!("particle {}: vertex {j} missing", i + 1))
                })
                .collect::<Result<Vec<_>, _>>()?;
            out.push((num, ty, verts));
            m += k + 1;
        }
        if m != v.len() {
            return Err(format!("{} rows left after {n} particles", v.len() - m));
        }
        Ok(out)
    }

    /// A parsed contact of the output file.
    #[derive(Debug)]
    pub struct OutContact {
        pub a: i64,
        pub b: i64,
        pub flags: (i64, i64),
        pub gap: f64,
        pub normal: [f64; 3],
        pub fns: f64,
        /// Per point: overlap, point, Fnc, Fsc, force on B.
        pub points: Vec<OutPoint>,
    }

    fn nums<const N: usize>(line: Option<&str>, what: &str) -> Result<[f64; N], String> {
        let line = line.ok_or(format!("file ends before {what}"))?;
        let v: Vec<f64> = line
            .split_whitespace()
            .map(|t| {
                t.parse::<f64>()
                    .map_err(|_| format!("{what}: expected a real, found `{t}`"))
            })
            .collect::<Result<_, _>>()?;
        v.try_into()
            .map_err(|v: Vec<f64>| format!("{what}: expected {N} values, found {}", v.len()))
    }

    /// Reads every contact print of an output file (outputs.md (the original's files) layout, one item per line).
    pub fn read_output(text: &str) -> Result<Vec<Vec<OutContact>>, String> {
        let mut prints = Vec::new();
        let mut lines = text.lines().peekable();
        while let Some(l) = lines.next() {
            if l != super::CONTACT_HEADER {
                continue;
            }
            let mut cs = Vec::new();
            while lines.peek() == Some(&"Pair") {
                lines.next();
                let [a, b] = nums::<2>(lines.next(), "A B")?;
                let [fa, fb] = nums::<2>(lines.next(), "Aflag Bflag")?;
                let [gap] = nums::<1>(lines.next(), "gap")?;
                let [_slipped] = nums::<1>(lines.next(), "slipped")?;
                let normal = nums::<3>(lines.next(), "CP->N")?;
                let _p = nums::<3>(lines.next(), "CP->P")?;
                let [fns] = nums::<1>(lines.next(), "Fns")?;
                let _fss = nums::<3>(lines.next(), "Fss")?;
                let [np] = nums::<1>(lines.next(), "num_cntpnt")?;
                let mut points = Vec::new();
                for _ in 0..np as usize {
                    let [ov] = nums::<1>(lines.next(), "overlap")?;
                    let p = nums::<3>(lines.next(), "pnt")?;
                    let [fnc] = nums::<1>(lines.next(), "Fnc")?;
                    let fsc = nums::<3>(lines.next(), "Fsc")?;
                    let f = nums::<3>(lines.next(), "force")?;
                    points.push((ov, p, fnc, fsc, f));
                }
                cs.push(OutContact {
                    a: a as i64,
                    b: b as i64,
                    flags: (fa as i64, fb as i64),
                    gap,
                    normal,
                    fns,
                    points,
                });
            }
            prints.push(cs);
        }
        Ok(prints)
    }

    /// One block of a plot print: id, mass, type, the 7 fixed rows, and the corners.
    pub type PlotBlock = (i64, f64, i64, Vec<[f64; 3]>, Vec<[f64; 3]>);

    /// Reads every plot print of a plot file (outputs.md (the original's files)); the corner count of a type comes from
    /// the library, as for any reader of this file.
    pub fn read_plot(
        text: &str,
        corners: impl Fn(i64) -> usize,
    ) -> Result<Vec<Vec<PlotBlock>>, String> {
        let mut prints = Vec::new();
        let mut lines = text.lines();
        let row = |l: Option<&str>, what: &str| -> Result<[f64; 3], String> {
            nums::<3>(
                l.map(|s| s.trim()).map(|s| s.replace(',', " ")).as_deref(),
                what,
            )
        };
        while let Some(l) = lines.next() {
            if l != "ITEMS: PARTICLES" {
                return Err(format!("expected `ITEMS: PARTICLES`, found `{l}`"));
            }
            let [n] = nums::<1>(lines.next(), "block count")?;
            let mut blocks = Vec::new();
            for _ in 0..n as usize {
                if lines.next() != Some(super::ELEMENT_LINE) {
                    return Err("expected the Element: caption line".into());
                }
                let [id, mass, ty] = row(lines.next(), "id,mass,type")?;
                let fixed = (0..7)
                    .map(|_| row(lines.next(), "block row"))
                    .collect::<Result<Vec<_>, _>>()?;
                let cs = (0..corners(ty as i64))
                    .map(|_| row(lines.next(), "corner"))
                    .collect::<Result<Vec<_>, _>>()?;
                blocks.push((id as i64, mass, ty as i64, fixed, cs));
            }
            prints.push(blocks);
        }
        Ok(prints)
    }
}

#[cfg(test)]
mod tests {
    use super::readers::*;
    use super::*;
    use crate::io::snapshot::fixture::two_cubes;

    /// `%18.16lf` and `%f` as C prints them.
    #[test]
    fn c_formats() {
        assert_eq!(c_real(0.5), "0.5000000000000000");
        assert_eq!(c_real(-0.001), "-0.0010000000000000");
        assert_eq!(c_real(1234.5), "1234.5000000000000000");
        assert_eq!(c_f(0.0), "0.000000");
        assert_eq!(c_real(f64::NAN), "               nan");
        let mut b = Vec::new();
        write_time_step(&mut b, 1.25e-5).unwrap();
        assert_eq!(
            String::from_utf8(b).unwrap(),
            "Time Step: 0.000012500000000000\n"
        );
    }

    /// The output file's print (outputs.md (the original's files)): only the real contact, its fields in order, the
    /// point without penetration printed as `%f` zeros, and the force on B = Fnc·n − Fsc.
    #[test]
    fn output_file_print_parses() {
        let s = two_cubes();
        let mut b = Vec::new();
        write_contacts(&mut b, &s).unwrap();
        write_contacts(&mut b, &s).unwrap();
        let text = String::from_utf8(b).unwrap();
        assert!(
            text.contains("\n0.000000\n0.000000 0.000000 0.000000\n0.000000 0.000000 0.000000\n")
        );
        let prints = read_output(&text).unwrap();
        assert_eq!(prints.len(), 2);
        assert_eq!(prints[0].len(), 1, "the potential contact is not printed");
        let c = &prints[0][0];
        assert_eq!((c.a, c.b, c.flags), (1, 0, (0, 1)));
        assert_eq!(c.gap, -0.001);
        assert_eq!(c.normal, [0.0, 0.0, -1.0]);
        assert_eq!(c.fns, 33.0);
        assert_eq!(c.points.len(), 4);
        let (ov, _, fnc, fsc, f) = c.points[2];
        assert_eq!(ov, -0.001);
        assert_eq!(fnc, 12.0);
        assert_eq!(fsc, [1.0, -0.5, 0.0]);
        assert_eq!(f, [-1.0, 0.5, -12.0]);
        assert_eq!(c.points[3].4, [0.0; 3]);
    }

    /// The plot file (outputs.md (the original's files)): count, id = index + 1, mass, type = nbtype + 1, 7 rows,
    /// then the corners; 2-D mode writes the first half of the corners twice.
    #[test]
    fn plot_file_print_parses() {
        let mut s = two_cubes();
        let mut b = Vec::new();
        write_plot(&mut b, &s).unwrap();
        let text = String::from_utf8(b).unwrap();
        let prints = read_plot(&text, |_| 8).unwrap();
        assert_eq!(prints.len(), 1);
        let blocks = &prints[0];
        assert_eq!(blocks.len(), 2);
        assert_eq!((blocks[0].0, blocks[0].2), (1, 1));
        assert_eq!((blocks[1].0, blocks[1].2), (2, 3));
        assert!((blocks[0].1 - s.blocks[0].mass).abs() < 1e-15);
        assert_eq!(blocks[1].3[0], [0.5, 0.5, 0.149], "centroid row");
        assert_eq!(blocks[1].3[5], [0.1, 0.0, -0.2], "velocity row");
        assert_eq!(blocks[1].3[6], [0.0, 0.0, 0.5], "angular velocity row");
        for (k, c) in blocks[1].4.iter().enumerate() {
            let e = s.blocks[1].corners[k];
            assert!((c[0] - e.x).abs() + (c[1] - e.y).abs() + (c[2] - e.z).abs() < 1e-15);
        }
        s.two_d = true;
        let mut b = Vec::new();
        write_plot(&mut b, &s).unwrap();
        let p2 = read_plot(&String::from_utf8(b).unwrap(), |_| 8).unwrap();
        let cs = &p2[0][0].4;
        assert_eq!(cs[0][0], cs[4][0]);
        assert!((cs[4][1] - cs[0][1] - 0.001).abs() < 1e-12);
    }

    /// `vect.txt` read the way appendix C.1 reads it: one pair, flags 0 1, 4 points; for
    /// master block 0 (B here) the script's tallies give cp = 4 points and the summed force.
    #[test]
    fn vect_reads_like_appendix_c1() {
        let s = two_cubes();
        let mut b = Vec::new();
        write_vect(&mut b, &s, None).unwrap();
        let recs = read_vect(&String::from_utf8(b).unwrap()).unwrap();
        assert_eq!(recs.len(), 1);
        let r = &recs[0];
        assert_eq!((r.a, r.b, r.a_flag, r.b_flag), (1.0, 0.0, 0.0, 1.0));
        assert_eq!(r.rows.len(), 8);
        assert_eq!(r.rows[0], [0.45, 0.45, 0.0995]);
        assert_eq!(r.rows[3], [-0.5, 0.25, -11.0]);
        let (cp, c, f) = tally(&recs, 0.0);
        assert_eq!((cp, c), (4, 4));
        assert_eq!(f, [-1.5, 0.75, -33.0]);
        // OTSC-style selection: block 5 has no contact, block 1 has this one.
        let mut b = Vec::new();
        write_vect(&mut b, &s, Some(5)).unwrap();
        assert!(b.is_empty());
        let mut b = Vec::new();
        write_vect(&mut b, &s, Some(1)).unwrap();
        assert_eq!(read_vect(&String::from_utf8(b).unwrap()).unwrap().len(), 1);
    }

    /// `v3d.dat` read as appendix C.3 reads it (`csvread`, then header row + vertn rows per
    /// particle): two particles of 8 vertices, their corners back.
    #[test]
    fn v3d_reads_like_appendix_c3() {
        let s = two_cubes();
        let mut b = Vec::new();
        write_v3d(&mut b, &s).unwrap();
        let parts = read_v3d(&String::from_utf8(b).unwrap(), 2, |_| 8).unwrap();
        assert_eq!(parts.len(), 2);
        assert_eq!((parts[0].0, parts[0].1), (1, 1));
        assert_eq!((parts[1].0, parts[1].1), (2, 3));
        let e = s.blocks[1].corners[6];
        let g = parts[1].2[6];
        assert!((g[0] - e.x).abs() + (g[1] - e.y).abs() + (g[2] - e.z).abs() < 1e-15);
    }

    /// The run's legacy files: output file with echo + print + Time Step, plot file, and the
    /// latest vect.txt / v3d.dat plus the numbered series.
    #[test]
    fn legacy_files_of_a_run() {
        let dir = tempfile::tempdir().unwrap();
        let opts = LegacyOptions {
            output: Some(dir.path().join("run.out")),
            plot: Some(dir.path().join("run.plt")),
            matlab: true,
            vect_block: None,
            keep_series: true,
        };
        let mut s = two_cubes();
        let mut f = LegacyFiles::create(dir.path(), &opts).unwrap();
        f.echo("INIT").unwrap();
        for c in [100, 200] {
            s.cycle = c;
            f.on_print(&s).unwrap();
            f.on_plot(&s).unwrap();
        }
        f.finish(s.dt).unwrap();
        let out = fs::read_to_string(dir.path().join("run.out")).unwrap();
        assert!(out.starts_with("INIT\n"));
        assert!(out.ends_with("Time Step: 0.000100000000000000\n"));
        assert_eq!(read_output(&out).unwrap().len(), 2);
        let plt = fs::read_to_string(dir.path().join("run.plt")).unwrap();
        assert_eq!(read_plot(&plt, |_| 8).unwrap().len(), 2);
        assert!(dir.path().join("vect.txt").exists());
        assert!(dir.path().join("legacy/vect_000000200.txt").exists());
        assert!(dir.path().join("legacy/v3d_000000100.dat").exists());
        drop(f);
        let mut f = LegacyFiles::resume(dir.path(), &opts).unwrap();
        f.on_print(&s).unwrap();
        let out = fs::read_to_string(dir.path().join("run.out")).unwrap();
        assert_eq!(read_output(&out).unwrap().len(), 3, "resume appends");
    }
}

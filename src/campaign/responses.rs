//! Responses: named extractors that read one number from a finished run folder (its
//! `shear.csv`, `masters.csv`, `history.csv` and VTK blocks, docs/outputs.md). They know
//! nothing of campaigns, so any tool that compares runs with measurements can use them.
//!
//! A response is written `name` or `name(key=value, ...)` (positional values fill the keys in
//! the order listed by [`KINDS`]). Values are in the units of the run's files: Pa, m, J, s.

use crate::geom::clip::{Region, clipped_volume};
use crate::io::shear::{Peak, Phase, ShearRow, peak, peak_row, read_shear_csv};
use std::fmt;
use std::path::{Path, PathBuf};

/// Every response kind: name, its keys (in positional order; `?` marks an optional key) and
/// what it is.
pub const KINDS: &[(&str, &str, &str)] = &[
    (
        "peak_shear_stress",
        "",
        "shear.csv shear_stress_pa at the peak while shearing (the maximum, followed by a 2% drop); without a peak within the travel the maximum (peak_found is then 0), Pa",
    ),
    (
        "peak_shear_displacement",
        "",
        "shear_displacement_m at that peak (or maximum), m",
    ),
    (
        "peak_found",
        "",
        "1 when the largest shear stress while shearing is followed by a 2% drop (a peak), 0 when not",
    ),
    (
        "shear_stress_at",
        "mm",
        "shear_stress_pa at a shear displacement in mm (linear between rows), Pa",
    ),
    (
        "normal_stress_mean",
        "",
        "mean shear.csv normal_stress_pa while shearing, Pa",
    ),
    (
        "normal_stress_total_mean",
        "",
        "mean shear.csv normal_stress_total_pa while shearing (plate plus ring uplift, docs/shearbox.md), Pa",
    ),
    (
        "ring_uplift_at_peak",
        "",
        "shear.csv ring_uplift_pa at the peak (or maximum), Pa",
    ),
    (
        "largest_contact_share_at_peak",
        "",
        "shear.csv largest_contact_share at the peak (or maximum): the ring's largest single contact's share of its x force",
    ),
    (
        "settlement",
        "master cycle? loads? hz? from_cycle? from_time?",
        "a master's downward z displacement from its first masters.csv row (or the row at from_cycle, or at simulated time from_time, s) to cycle, or to loads/hz seconds later, m",
    ),
    (
        "air_voids",
        "x0 y0 z0 x1 y1 z1 cycle?",
        "1 − (volume of the free blocks inside the box, each polyhedron clipped exactly to it) / (box volume), latest VTK blocks (or at cycle)",
    ),
    (
        "air_voids_cylinder",
        "x y r z0 z1 cycle?",
        "1 − (volume of the free blocks inside the vertical cylinder of axis (x, y), radius r, z0 ≤ z ≤ z1, each clipped to it) / (π r² (z1 − z0)), latest VTK blocks (or at cycle)",
    ),
    (
        "lateral_resistance",
        "master axis? from_cycle? to_cycle?",
        "a master's peak horizontal reaction |(fx_mean, fy_mean)| (axis=x or y: the magnitude of one component; axis=+x, -x, +y or -y: the reaction against a push along that direction) over masters.csv (the rows from_cycle..=to_cycle), N",
    ),
    (
        "kinetic_energy_final",
        "",
        "history.csv kinetic_energy of the last row, J",
    ),
    ("blocks", "", "history.csv blocks of the last row"),
    (
        "broken_mass",
        "",
        "history.csv broken_mass of the last row, kg (0 for a run without BRKG: nothing can break)",
    ),
];

/// Where `settlement` ends.
#[derive(Clone, Debug, PartialEq)]
pub enum SettleAt {
    /// At a cumulative cycle.
    Cycle(u64),
    /// `loads` load cycles at `hz` after the reference row.
    Loads {
        /// Load cycles.
        loads: f64,
        /// Load frequency (Hz): cycles of the run per load cycle are 1/(hz·DT).
        hz: f64,
    },
}

/// Where `settlement` starts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SettleFrom {
    /// The master's first row.
    First,
    /// A cumulative cycle.
    Cycle(u64),
    /// A simulated time (s): a deck of RUNT stages knows its times, not its cycles.
    Time(f64),
}

/// A parsed response.
#[derive(Clone, Debug, PartialEq)]
pub enum Response {
    /// Peak shear stress while shearing (the maximum when there is no peak).
    PeakShearStress,
    /// Shear displacement at the peak (or the maximum).
    PeakShearDisplacement,
    /// 1 when the maximum is a peak (followed by a drop), else 0.
    PeakFound,
    /// Shear stress at a shear displacement (mm).
    ShearStressAt {
        /// Shear displacement (mm).
        mm: f64,
    },
    /// Mean normal stress while shearing.
    NormalStressMean,
    /// Mean total normal stress (plate plus ring uplift) while shearing.
    NormalStressTotalMean,
    /// Ring uplift at the peak (or maximum).
    RingUpliftAtPeak,
    /// The ring's largest single contact's share of its x force at the peak (or maximum).
    LargestContactShareAtPeak,
    /// A master's settlement.
    Settlement {
        /// The master (its id in masters.csv).
        master: u64,
        /// Where the settlement is read.
        at: SettleAt,
        /// The reference row (default: the master's first row).
        from: SettleFrom,
    },
    /// Air voids of an axis-aligned box.
    AirVoids {
        /// Low corner of the box (m).
        lo: [f64; 3],
        /// High corner of the box (m).
        hi: [f64; 3],
        /// The VTK snapshot's cycle (default: the last).
        cycle: Option<u64>,
    },
    /// Air voids of a vertical cylinder.
    AirVoidsCylinder {
        /// Axis position (x, y) (m).
        axis: [f64; 2],
        /// Radius (m).
        r: f64,
        /// Bottom and top heights (m).
        z: [f64; 2],
        /// The VTK snapshot's cycle (default: the last).
        cycle: Option<u64>,
    },
    /// A master's peak horizontal reaction.
    LateralResistance {
        /// The master (its id in masters.csv).
        master: u64,
        /// Which part of the horizontal reaction; default: its magnitude.
        axis: LateralAxis,
        /// First masters.csv cycle considered (default: the first row).
        from_cycle: Option<u64>,
        /// Last masters.csv cycle considered (default: the last row).
        to_cycle: Option<u64>,
    },
    /// Final kinetic energy.
    KineticEnergyFinal,
    /// Final live block count.
    Blocks,
    /// Broken mass (breakage runs only).
    BrokenMass,
}

/// The part of a master's horizontal reaction (`fx_mean`, `fy_mean`) that
/// `lateral_resistance` takes the peak of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LateralAxis {
    /// |(fx, fy)|.
    Magnitude,
    /// |f| of one component (0 = x, 1 = y).
    Abs(usize),
    /// −sign·f of one component: the reaction against a push along ±x or ±y (a tie pushed one
    /// way; a stone wedged behind it, pushing it along, does not count as resistance).
    Against(usize, f64),
}

/// Why a response could not be read from a run folder.
#[derive(Debug, Clone, PartialEq)]
pub struct ResponseError(pub String);

impl fmt::Display for ResponseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ResponseError {}

fn err<T>(msg: impl Into<String>) -> Result<T, ResponseError> {
    Err(ResponseError(msg.into()))
}

impl Response {
    /// Parses `name` or `name(k=v, ...)`. The error says what was expected and what was found.
    pub fn parse(spec: &str) -> Result<Response, String> {
        let spec = spec.trim();
        let (name, args) = match spec.find('(') {
            Some(p) => {
                let inner = spec[p + 1..]
                    .strip_suffix(')')
                    .ok_or_else(|| format!("expected `)` at the end of `{spec}`"))?;
                (spec[..p].trim(), inner)
            }
            None => (spec, ""),
        };
        let Some(&(_, keys, _)) = KINDS.iter().find(|k| k.0 == name) else {
            let known: Vec<&str> = KINDS.iter().map(|k| k.0).collect();
            return Err(format!(
                "unknown response `{name}` (known: {})",
                known.join(", ")
            ));
        };
        let keys: Vec<(&str, bool)> = keys
            .split_whitespace()
            .map(|k| match k.strip_suffix('?') {
                Some(k) => (k, true),
                None => (k, false),
            })
            .collect();
        let mut vals: Vec<Option<String>> = vec![None; keys.len()];
        let mut positional = 0;
        for (n, a) in args.split(',').map(str::trim).enumerate() {
            if a.is_empty() {
                if args.trim().is_empty() {
                    break;
                }
                return Err(format!("{name}: empty argument {} in `{spec}`", n + 1));
            }
            let (k, v) = match a.split_once('=') {
                Some((k, v)) => {
                    let k = k.trim();
                    let i = keys.iter().position(|x| x.0 == k).ok_or_else(|| {
                        format!(
                            "{name}: unknown key `{k}` (keys: {})",
                            if keys.is_empty() {
                                "none".to_string()
                            } else {
                                keys.iter().map(|x| x.0).collect::<Vec<_>>().join(", ")
                            }
                        )
                    })?;
                    (i, v.trim())
                }
                None => {
                    if positional >= keys.len() {
                        return Err(format!(
                            "{name}: takes {} values, found an extra `{a}`",
                            keys.len()
                        ));
                    }
                    positional += 1;
                    (positional - 1, a)
                }
            };
            if vals[k].is_some() {
                return Err(format!("{name}: `{}` given twice", keys[k].0));
            }
            vals[k] = Some(v.to_string());
        }
        for (i, (k, opt)) in keys.iter().enumerate() {
            if !opt && vals[i].is_none() {
                return Err(format!("{name}: expected a value for `{k}`"));
            }
        }
        let get = |k: &str| -> Option<&str> {
            keys.iter()
                .position(|x| x.0 == k)
                .and_then(|i| vals[i].as_deref())
        };
        let num = |k: &str| -> Result<Option<f64>, String> {
            get(k)
                .map(|v| {
                    v.parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| format!("{name}: {k}: expected a number, found `{v}`"))
                })
                .transpose()
        };
        let count = |k: &str| -> Result<Option<u64>, String> {
            get(k)
                .map(|v| {
                    v.parse::<u64>().map_err(|_| {
                        format!("{name}: {k}: expected a whole number ≥ 0, found `{v}`")
                    })
                })
                .transpose()
        };
        let req = |v: Option<f64>| v.unwrap_or(f64::NAN);
        Ok(match name {
            "peak_shear_stress" => Response::PeakShearStress,
            "peak_shear_displacement" => Response::PeakShearDisplacement,
            "peak_found" => Response::PeakFound,
            "shear_stress_at" => Response::ShearStressAt {
                mm: req(num("mm")?),
            },
            "normal_stress_mean" => Response::NormalStressMean,
            "normal_stress_total_mean" => Response::NormalStressTotalMean,
            "ring_uplift_at_peak" => Response::RingUpliftAtPeak,
            "largest_contact_share_at_peak" => Response::LargestContactShareAtPeak,
            "settlement" => {
                let master = count("master")?.unwrap_or(0);
                let at = match (count("cycle")?, num("loads")?, num("hz")?) {
                    (Some(c), None, None) => SettleAt::Cycle(c),
                    (None, Some(loads), Some(hz)) if hz > 0.0 && loads >= 0.0 => {
                        SettleAt::Loads { loads, hz }
                    }
                    (None, Some(_), Some(hz)) => {
                        return Err(format!(
                            "settlement: expected loads ≥ 0 and hz > 0, found hz = {hz}"
                        ));
                    }
                    _ => {
                        return Err(
                            "settlement: expected either cycle=C or both loads=N and hz=F"
                                .to_string(),
                        );
                    }
                };
                let from = match (count("from_cycle")?, num("from_time")?) {
                    (None, None) => SettleFrom::First,
                    (Some(c), None) => SettleFrom::Cycle(c),
                    (None, Some(t)) if t.is_finite() && t >= 0.0 => SettleFrom::Time(t),
                    (None, Some(t)) => {
                        return Err(format!("settlement: expected from_time ≥ 0 (s), found {t}"));
                    }
                    (Some(_), Some(_)) => {
                        return Err(
                            "settlement: expected from_cycle or from_time, found both".to_string()
                        );
                    }
                };
                if let (SettleFrom::Time(_), SettleAt::Cycle(_)) = (from, &at) {
                    return Err(
                        "settlement: from_time goes with loads=N and hz=F, not with cycle=C"
                            .to_string(),
                    );
                }
                Response::Settlement { master, at, from }
            }
            "air_voids" => {
                let lo = [req(num("x0")?), req(num("y0")?), req(num("z0")?)];
                let hi = [req(num("x1")?), req(num("y1")?), req(num("z1")?)];
                if (0..3).any(|i| hi[i] <= lo[i]) {
                    return Err(format!(
                        "air_voids: expected x0 < x1, y0 < y1, z0 < z1, found {lo:?} to {hi:?}"
                    ));
                }
                Response::AirVoids {
                    lo,
                    hi,
                    cycle: count("cycle")?,
                }
            }
            "air_voids_cylinder" => {
                let (x, y) = (req(num("x")?), req(num("y")?));
                let (r, z0, z1) = (req(num("r")?), req(num("z0")?), req(num("z1")?));
                if r <= 0.0 {
                    return Err(format!(
                        "air_voids_cylinder: r: expected a radius > 0, found {r}"
                    ));
                }
                if z1 <= z0 {
                    return Err(format!(
                        "air_voids_cylinder: expected z0 < z1, found z0 = {z0}, z1 = {z1}"
                    ));
                }
                Response::AirVoidsCylinder {
                    axis: [x, y],
                    r,
                    z: [z0, z1],
                    cycle: count("cycle")?,
                }
            }
            "lateral_resistance" => {
                let axis = match get("axis") {
                    None => LateralAxis::Magnitude,
                    Some("x") => LateralAxis::Abs(0),
                    Some("y") => LateralAxis::Abs(1),
                    Some("+x") => LateralAxis::Against(0, 1.0),
                    Some("-x") => LateralAxis::Against(0, -1.0),
                    Some("+y") => LateralAxis::Against(1, 1.0),
                    Some("-y") => LateralAxis::Against(1, -1.0),
                    Some(v) => {
                        return Err(format!(
                            "lateral_resistance: axis: expected x, y, +x, -x, +y or -y, found `{v}`"
                        ));
                    }
                };
                let (from_cycle, to_cycle) = (count("from_cycle")?, count("to_cycle")?);
                if let (Some(a), Some(b)) = (from_cycle, to_cycle)
                    && b < a
                {
                    return Err(format!(
                        "lateral_resistance: expected from_cycle ≤ to_cycle, found {a} > {b}"
                    ));
                }
                Response::LateralResistance {
                    master: count("master")?.unwrap_or(0),
                    axis,
                    from_cycle,
                    to_cycle,
                }
            }
            "kinetic_energy_final" => Response::KineticEnergyFinal,
            "blocks" => Response::Blocks,
            "broken_mass" => Response::BrokenMass,
            _ => unreachable!("every name of KINDS is matched"),
        })
    }

    /// The response of the run folder `run`.
    pub fn extract(&self, run: &Path) -> Result<f64, ResponseError> {
        match self {
            Response::PeakShearStress => Ok(peak_shear(run)?.point().1),
            Response::PeakShearDisplacement => Ok(peak_shear(run)?.point().0),
            Response::PeakFound => Ok(if peak_shear(run)?.is_peak() { 1.0 } else { 0.0 }),
            Response::ShearStressAt { mm } => shear_stress_at(run, *mm),
            Response::NormalStressMean => shearing_mean(run, |r| r.normal_stress),
            Response::NormalStressTotalMean => shearing_mean(run, |r| r.normal_stress_total),
            Response::RingUpliftAtPeak => at_peak(run, |r| Some(r.ring_uplift)),
            Response::LargestContactShareAtPeak => at_peak(run, |r| r.largest_contact_share),
            Response::Settlement { master, at, from } => settlement(run, *master, at, *from),
            Response::AirVoids { lo, hi, cycle } => air_voids(run, &Region::aabb(*lo, *hi), *cycle),
            Response::AirVoidsCylinder { axis, r, z, cycle } => air_voids(
                run,
                &Region::cylinder(axis[0], axis[1], *r, z[0], z[1]),
                *cycle,
            ),
            Response::LateralResistance {
                master,
                axis,
                from_cycle,
                to_cycle,
            } => lateral(run, *master, *axis, *from_cycle, *to_cycle),
            Response::KineticEnergyFinal => last_of(run, "kinetic_energy"),
            Response::Blocks => last_of(run, "blocks"),
            Response::BrokenMass => {
                // history.csv has the breakage columns only when BRKG is on (docs/outputs.md);
                // without BRKG no stone can break, so the broken mass is 0 — what a model
                // without breakage predicts, and what `bloks3d discrepancy` compares.
                let t = Table::read(&run.join("history.csv"))?;
                if t.col("broken_mass").is_err() {
                    if t.rows.is_empty() {
                        return err(format!("{}: no rows", t.path.display()));
                    }
                    return Ok(0.0);
                }
                last_of(run, "broken_mass")
            }
        }
    }
}

/// A CSV file of a run folder: header and rows of text.
struct Table {
    path: PathBuf,
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn read(path: &Path) -> Result<Table, ResponseError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ResponseError(format!("{}: cannot read: {e}", path.display())))?;
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let header = lines
            .next()
            .ok_or_else(|| ResponseError(format!("{}: empty file", path.display())))?
            .split(',')
            .map(|h| h.trim().to_string())
            .collect();
        let rows = lines
            .map(|l| l.split(',').map(|v| v.trim().to_string()).collect())
            .collect();
        Ok(Table {
            path: path.to_path_buf(),
            header,
            rows,
        })
    }

    fn col(&self, name: &str) -> Result<usize, ResponseError> {
        self.header.iter().position(|h| h == name).ok_or_else(|| {
            ResponseError(format!(
                "{}: expected a column `{name}`, found {}",
                self.path.display(),
                self.header.join(",")
            ))
        })
    }

    fn num(&self, r: usize, c: usize) -> Result<f64, ResponseError> {
        let v = self.rows[r].get(c).map_or("", String::as_str);
        v.parse().map_err(|_| {
            ResponseError(format!(
                "{}: row {}: {}: expected a number, found `{v}`",
                self.path.display(),
                r + 2,
                self.header[c]
            ))
        })
    }
}

/// The rows of `RUN/shear.csv` (this build's column names or the older ones).
fn shear_rows(run: &Path) -> Result<(PathBuf, Vec<ShearRow>), ResponseError> {
    let path = run.join("shear.csv");
    let rows = read_shear_csv(&path).map_err(ResponseError)?;
    Ok((path, rows))
}

fn no_shearing(path: &Path) -> String {
    format!(
        "{}: no row while shearing (phase `shearing`: a shear displacement > 0)",
        path.display()
    )
}

/// The peak while shearing (or the maximum when the curve has no peak within the travel).
fn peak_shear(run: &Path) -> Result<Peak, ResponseError> {
    let (path, rows) = shear_rows(run)?;
    peak(&rows).ok_or_else(|| ResponseError(no_shearing(&path)))
}

/// The mean of one shear.csv column over the shearing rows.
fn shearing_mean(run: &Path, f: fn(&ShearRow) -> f64) -> Result<f64, ResponseError> {
    let (path, rows) = shear_rows(run)?;
    let v: Vec<f64> = rows
        .iter()
        .filter(|r| r.phase == Phase::Shearing)
        .map(f)
        .collect();
    if v.is_empty() {
        return err(no_shearing(&path));
    }
    Ok(v.iter().sum::<f64>() / v.len() as f64)
}

/// One shear.csv column at the row of the peak (or maximum); an error when the file has no
/// such column.
fn at_peak(run: &Path, f: fn(&ShearRow) -> Option<f64>) -> Result<f64, ResponseError> {
    let (path, rows) = shear_rows(run)?;
    let (_, r) = peak_row(&rows).ok_or_else(|| ResponseError(no_shearing(&path)))?;
    f(r).ok_or_else(|| {
        ResponseError(format!(
            "{}: the row of the peak has no value for this response (a file older than the column, \
             or a run without shear-contacts.csv)",
            path.display()
        ))
    })
}

fn shear_stress_at(run: &Path, mm: f64) -> Result<f64, ResponseError> {
    let (path, rows) = shear_rows(run)?;
    let target = mm * 1e-3;
    let pts: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.displacement, r.shear_stress))
        .collect();
    for w in pts.windows(2) {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        if x1 > x0 && x0 <= target && target <= x1 {
            return Ok(y0 + (y1 - y0) * (target - x0) / (x1 - x0));
        }
    }
    let max = pts.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
    err(format!(
        "shear_stress_at: {}: the shear displacement never reaches {mm} mm (largest {} mm)",
        path.display(),
        max * 1e3
    ))
}

/// Rows of one master in masters.csv.
fn master_rows(run: &Path, master: u64) -> Result<(Table, Vec<usize>), ResponseError> {
    let t = Table::read(&run.join("masters.csv"))?;
    let m = t.col("master")?;
    let rows: Vec<usize> = (0..t.rows.len())
        .filter(|&r| t.rows[r].get(m).is_some_and(|v| v == &master.to_string()))
        .collect();
    if rows.is_empty() {
        return err(format!("{}: no row of master {master}", t.path.display()));
    }
    Ok((t, rows))
}

/// Linear interpolation of column `y` against column `x` over `rows` at `at`.
fn interp(t: &Table, rows: &[usize], x: usize, y: usize, at: f64) -> Result<f64, ResponseError> {
    let mut prev: Option<(f64, f64)> = None;
    for &r in rows {
        let (xr, yr) = (t.num(r, x)?, t.num(r, y)?);
        if xr == at {
            return Ok(yr);
        }
        if let Some((x0, y0)) = prev
            && x0 < at
            && at < xr
        {
            return Ok(y0 + (yr - y0) * (at - x0) / (xr - x0));
        }
        prev = Some((xr, yr));
    }
    err(format!(
        "{}: {} = {at} is outside the rows ({} to {})",
        t.path.display(),
        t.header[x],
        t.num(rows[0], x)?,
        t.num(rows[rows.len() - 1], x)?
    ))
}

fn settlement(
    run: &Path,
    master: u64,
    at: &SettleAt,
    from: SettleFrom,
) -> Result<f64, ResponseError> {
    let (t, rows) = master_rows(run, master)?;
    let (c, time, z) = (t.col("cycle")?, t.col("time")?, t.col("z")?);
    let (z0, t0) = match from {
        SettleFrom::First => (t.num(rows[0], z)?, t.num(rows[0], time)?),
        SettleFrom::Cycle(fc) => (
            interp(&t, &rows, c, z, fc as f64)?,
            interp(&t, &rows, c, time, fc as f64)?,
        ),
        SettleFrom::Time(ft) => (interp(&t, &rows, time, z, ft)?, ft),
    };
    let z1 = match at {
        SettleAt::Cycle(cy) => interp(&t, &rows, c, z, *cy as f64)?,
        SettleAt::Loads { loads, hz } => interp(&t, &rows, time, z, t0 + loads / hz)?,
    };
    Ok(z0 - z1)
}

fn lateral(
    run: &Path,
    master: u64,
    axis: LateralAxis,
    from: Option<u64>,
    to: Option<u64>,
) -> Result<f64, ResponseError> {
    let (t, rows) = master_rows(run, master)?;
    let (fx, fy, cy) = (t.col("fx_mean")?, t.col("fy_mean")?, t.col("cycle")?);
    let mut best = f64::NEG_INFINITY;
    for &r in &rows {
        let c = t.num(r, cy)?;
        if from.is_some_and(|f| c < f as f64) || to.is_some_and(|e| c > e as f64) {
            continue;
        }
        let f = [t.num(r, fx)?, t.num(r, fy)?];
        let v = match axis {
            LateralAxis::Magnitude => f[0].hypot(f[1]),
            LateralAxis::Abs(k) => f[k].abs(),
            // The bed pushes back against the push: −F·d.
            LateralAxis::Against(k, sign) => -sign * f[k],
        };
        best = best.max(v);
    }
    if best == f64::NEG_INFINITY {
        return err(format!(
            "lateral_resistance: master {master} has no masters.csv row between cycles {} and {}",
            from.map_or("the first".to_string(), |c| c.to_string()),
            to.map_or("the last".to_string(), |c| c.to_string())
        ));
    }
    Ok(best)
}

fn last_of(run: &Path, column: &str) -> Result<f64, ResponseError> {
    let t = Table::read(&run.join("history.csv"))?;
    let c = t.col(column)?;
    if t.rows.is_empty() {
        return err(format!("{}: no rows", t.path.display()));
    }
    t.num(t.rows.len() - 1, c)
}

/// The blocks file of `run/vtk/blocks.pvd` at `cycle`, or the latest one.
fn blocks_vtu(run: &Path, cycle: Option<u64>) -> Result<PathBuf, ResponseError> {
    let pvd = run.join("vtk").join("blocks.pvd");
    let text = std::fs::read_to_string(&pvd).map_err(|e| {
        ResponseError(format!(
            "air_voids: {}: cannot read ({e}); the run needs its VTK series (no --no-vtk)",
            pvd.display()
        ))
    })?;
    let files: Vec<&str> = text
        .lines()
        .filter_map(|l| l.split("file=\"").nth(1).and_then(|r| r.split('"').next()))
        .collect();
    let pick = match cycle {
        None => files.last().copied(),
        Some(c) => {
            let want = format!("blocks_{c:09}.vtu");
            files.iter().copied().find(|f| f.ends_with(&want))
        }
    };
    pick.map(|f| run.join("vtk").join(f)).ok_or_else(|| {
        ResponseError(match cycle {
            None => format!("air_voids: {}: no blocks file", pvd.display()),
            Some(c) => format!("air_voids: {}: no blocks file at cycle {c}", pvd.display()),
        })
    })
}

/// Volume and centroid of a closed polyhedron with outward (counter-clockwise) faces.
pub fn volume_centroid(corners: &[[f64; 3]], faces: &[Vec<usize>]) -> (f64, [f64; 3]) {
    let (mut v, mut c) = (0.0, [0.0; 3]);
    for f in faces {
        for k in 1..f.len().saturating_sub(1) {
            let (a, b, d) = (corners[f[0]], corners[f[k]], corners[f[k + 1]]);
            // Signed volume of the tetrahedron (origin, a, b, d).
            let vt = (a[0] * (b[1] * d[2] - b[2] * d[1]) - a[1] * (b[0] * d[2] - b[2] * d[0])
                + a[2] * (b[0] * d[1] - b[1] * d[0]))
                / 6.0;
            v += vt;
            for i in 0..3 {
                c[i] += vt * (a[i] + b[i] + d[i]) / 4.0;
            }
        }
    }
    if v != 0.0 {
        for x in &mut c {
            *x /= v;
        }
    }
    (v, c)
}

/// Air voids of `region` in the run's VTK blocks file: 1 − (solid volume inside the region)
/// / (region volume), each free block's polyhedron clipped exactly to the region
/// (`geom::clip`); pieces of masters (walls, plates, ties) are not aggregate.
fn air_voids(run: &Path, region: &Region, cycle: Option<u64>) -> Result<f64, ResponseError> {
    let path = blocks_vtu(run, cycle)?;
    let (_, blocks) = crate::io::vtk_read::read_blocks(&path)
        .map_err(|e| ResponseError(format!("air_voids: {e:#}")))?;
    let text = std::fs::read_to_string(&path)
        .map_err(|e| ResponseError(format!("air_voids: {}: {e}", path.display())))?;
    let master = crate::io::vtk_read::vtu_array(&text, "master")
        .map_err(|e| ResponseError(format!("air_voids: {}: {e}", path.display())))?;
    if master.len() != blocks.len() {
        return err(format!(
            "air_voids: {}: expected one `master` value per block",
            path.display()
        ));
    }
    let mut solid = 0.0;
    for (k, (b, m)) in blocks.iter().zip(&master).enumerate() {
        if *m >= 0.0 {
            continue;
        }
        if let Some(bad) = b.faces.iter().flatten().find(|&&i| i >= b.corners.len()) {
            return err(format!(
                "air_voids: {}: block {k}: a face names corner {bad} of {}",
                path.display(),
                b.corners.len()
            ));
        }
        let corners: Vec<[f64; 3]> = b.corners.iter().map(|p| [p.x, p.y, p.z]).collect();
        solid += clipped_volume(&corners, &b.faces, &region.planes);
    }
    Ok(1.0 - solid / region.volume)
}

#[cfg(test)]
mod tests;

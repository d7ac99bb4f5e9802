//! The direct shear test's curve (thesis §3.2, Fig. 3.9): `OUT/shear.csv` from `OUT/masters.csv`.
//!
//! Columns `cycle,time,shear_displacement,shear_stress,normal_stress` and, from issue 15 on,
//! `ring_uplift,normal_stress_total,largest_contact_share,shear_stress_total`:
//! - the shear displacement is the moving (lower) box's x displacement since the first row;
//! - the shear stress is the x resultant of the contacts on the held (upper) ring over the area;
//! - the normal stress is the z resultant of the contacts on the loading plate over the area
//!   (0 without a plate);
//! - the ring uplift is the z resultant of the contacts on the ring over the area (positive:
//!   the stones push the ring up, and the ring pushes the sample down by as much, a normal load
//!   the plate's reading does not count);
//! - the total normal stress is plate plus ring uplift: the vertical reactions of the upper
//!   half on the sample (the sample's own weight above the shear plane, under 1% of the lowest
//!   stress in the shear decks, is left out);
//! - the largest contact share is |x force of the ring's largest single contact| / |ring x
//!   force| at the print cycle (`shear-contacts.csv`, the law's per-point forces), empty when
//!   the run wrote no `shear-contacts.csv`;
//! - the total shear stress is the x resultant of the contacts on the whole upper half, ring
//!   plus plate, over the area (a plate with friction holds the sample horizontally too).
//!
//! The resultants are the print-interval means of `masters.csv` (`fx_mean`, `fz_mean`: what the
//! laboratory's load cells read), or the values at the print cycle in an older file without them.

use super::csv_out::{CsvHistory, Value};
use std::collections::BTreeMap;
use std::path::Path;

/// Which masters make up the box (`bloks3d run --shear LOWER:UPPER:AREA[:PLATE]`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ShearBox {
    /// The master moved in +x (the lower box).
    pub moving: usize,
    /// The held master whose x reaction is the shear force (the upper ring).
    pub held: usize,
    /// Shear area (m²).
    pub area: f64,
    /// The loading plate, if any.
    pub plate: Option<usize>,
}

impl std::str::FromStr for ShearBox {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let p: Vec<&str> = s.split(':').collect();
        let bad = || format!("expected LOWER:UPPER:AREA[:PLATE] (e.g. 0:1:0.09:2), found '{s}'");
        if !(3..=4).contains(&p.len()) {
            return Err(bad());
        }
        let moving = p[0].parse().map_err(|_| bad())?;
        let held = p[1].parse().map_err(|_| bad())?;
        let area: f64 = p[2].parse().map_err(|_| bad())?;
        if area.is_nan() || area <= 0.0 {
            return Err(format!("the shear area must be positive, found {area}"));
        }
        let plate = match p.get(3) {
            Some(v) => Some(v.parse().map_err(|_| bad())?),
            None => None,
        };
        Ok(ShearBox {
            moving,
            held,
            area,
            plate,
        })
    }
}

/// One row of the curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShearRow {
    /// Cumulative cycle.
    pub cycle: u64,
    /// Time (s).
    pub time: f64,
    /// Shear displacement (m).
    pub displacement: f64,
    /// Shear stress (Pa).
    pub shear_stress: f64,
    /// Normal stress (Pa) read by the plate.
    pub normal_stress: f64,
    /// The ring's vertical contact resultant over the area (Pa; positive up).
    pub ring_uplift: f64,
    /// Plate plus ring uplift (Pa).
    pub normal_stress_total: f64,
    /// The largest single contact's share of the ring's x force, if known.
    pub largest_contact_share: Option<f64>,
    /// Ring plus plate x resultant over the area (Pa).
    pub shear_stress_total: f64,
}

/// Reads `masters.csv` of a run folder and writes `shear.csv`; returns the rows.
pub fn write_shear_csv(out: &Path, b: &ShearBox) -> std::io::Result<Vec<ShearRow>> {
    let text = std::fs::read_to_string(out.join("masters.csv"))?;
    let bad = |m: String| std::io::Error::new(std::io::ErrorKind::InvalidData, m);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = |n: &str| {
        header
            .iter()
            .position(|h| *h == n)
            .ok_or_else(|| bad(format!("masters.csv has no column {n}")))
    };
    let (ci, ti, mi, xi) = (col("cycle")?, col("time")?, col("master")?, col("x")?);
    let (fxi, fzi) = match (col("fx_mean"), col("fz_mean")) {
        (Ok(a), Ok(b)) => (a, b),
        _ => (col("fx")?, col("fz")?),
    };
    // cycle -> (time, x of moving, fx of held, fz of plate, fz of held, fx of plate)
    type Row = (
        f64,
        Option<f64>,
        Option<f64>,
        Option<f64>,
        Option<f64>,
        Option<f64>,
    );
    let mut rows: BTreeMap<u64, Row> = BTreeMap::new();
    for (k, l) in lines.enumerate() {
        let c: Vec<&str> = l.split(',').collect();
        let num = |i: usize| -> std::io::Result<f64> {
            c.get(i).and_then(|v| v.parse().ok()).ok_or_else(|| {
                bad(format!(
                    "masters.csv line {}: bad number in column {}",
                    k + 2,
                    i + 1
                ))
            })
        };
        let cycle = num(ci)? as u64;
        let m = num(mi)? as usize;
        let e = rows
            .entry(cycle)
            .or_insert((num(ti)?, None, None, None, None, None));
        if m == b.moving {
            e.1 = Some(num(xi)?);
        }
        if m == b.held {
            e.2 = Some(num(fxi)?);
            e.4 = Some(num(fzi)?);
        }
        if Some(m) == b.plate {
            e.3 = Some(num(fzi)?);
            e.5 = Some(num(fxi)?);
        }
    }
    let seen: std::collections::BTreeSet<usize> = text
        .lines()
        .skip(1)
        .filter_map(|l| l.split(',').nth(mi)?.parse().ok())
        .collect();
    for (what, id) in [
        ("LOWER", Some(b.moving)),
        ("UPPER", Some(b.held)),
        ("PLATE", b.plate),
    ] {
        if let Some(id) = id
            && !seen.contains(&id)
        {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!(
                    "--shear {what} names master {id}, but the run has no master {id} \
                     (masters.csv lists {})",
                    if seen.is_empty() {
                        "none".to_string()
                    } else {
                        seen.iter()
                            .map(|m| m.to_string())
                            .collect::<Vec<_>>()
                            .join(", ")
                    }
                ),
            ));
        }
    }
    let shares = read_shares(out)?;
    let mut csv = CsvHistory::create(
        &out.join("shear.csv"),
        &[
            "cycle",
            "time",
            "shear_displacement",
            "shear_stress",
            "normal_stress",
            "ring_uplift",
            "normal_stress_total",
            "largest_contact_share",
            "shear_stress_total",
        ],
    )?;
    let mut x0 = None;
    let mut result = Vec::new();
    for (cycle, (time, x, fx, fz, ring_fz, plate_fx)) in rows {
        let (Some(x), Some(fx)) = (x, fx) else {
            continue;
        };
        let x0 = *x0.get_or_insert(x);
        let normal_stress = fz.unwrap_or(0.0) / b.area;
        let ring_uplift = ring_fz.unwrap_or(0.0) / b.area;
        let r = ShearRow {
            cycle,
            time,
            displacement: x - x0,
            shear_stress: fx / b.area,
            normal_stress,
            ring_uplift,
            normal_stress_total: normal_stress + ring_uplift,
            largest_contact_share: shares.get(&cycle).copied(),
            shear_stress_total: (fx + plate_fx.unwrap_or(0.0)) / b.area,
        };
        csv.append(&[
            Value::from(r.cycle),
            Value::from(r.time),
            Value::from(r.displacement),
            Value::from(r.shear_stress),
            Value::from(r.normal_stress),
            Value::from(r.ring_uplift),
            Value::from(r.normal_stress_total),
            r.largest_contact_share.map_or(Value::Empty, Value::from),
            Value::from(r.shear_stress_total),
        ])?;
        result.push(r);
    }
    Ok(result)
}

/// `largest_share` by cycle from `shear-contacts.csv` (empty when the file is absent).
fn read_shares(out: &Path) -> std::io::Result<BTreeMap<u64, f64>> {
    let path = out.join("shear-contacts.csv");
    let mut shares = BTreeMap::new();
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(shares);
    };
    let bad = |m: String| std::io::Error::new(std::io::ErrorKind::InvalidData, m);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = |n: &str| {
        header.iter().position(|h| *h == n).ok_or_else(|| {
            bad(format!(
                "{}: line 1: expected a column {n}, found `{}`",
                path.display(),
                header.join(",")
            ))
        })
    };
    let (ci, si) = (col("cycle")?, col("largest_share")?);
    for (k, l) in lines.enumerate() {
        let c: Vec<&str> = l.split(',').collect();
        let num = |i: usize| -> std::io::Result<f64> {
            let v = c.get(i).copied().unwrap_or("");
            v.parse().map_err(|_| {
                bad(format!(
                    "{}: line {}, column {}: expected a number, found `{v}`",
                    path.display(),
                    k + 2,
                    i + 1
                ))
            })
        };
        shares.insert(num(ci)? as u64, num(si)?);
    }
    Ok(shares)
}

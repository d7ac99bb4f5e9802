//! The direct shear test's curve (thesis §3.2, Fig. 3.9): `OUT/shear.csv` from `OUT/masters.csv`.
//!
//! Columns (units in the names, [`COLUMNS`]; older files without the units are read too):
//! `cycle,time_s,phase,shear_displacement_m,shear_stress_pa,normal_stress_pa,ring_uplift_pa,
//! normal_stress_total_pa,largest_contact_share,shear_stress_total_pa,vertical_displacement_m`:
//! - the phase is `consolidating` until the lower box has moved, `shearing` from then on;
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
//!   plus plate, over the area (a plate with friction holds the sample horizontally too);
//! - the vertical displacement is the plate's z (the ring's without a plate) since the first
//!   row: its change from the start of shearing is the dilation (positive: the sample swells).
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

/// The columns of `shear.csv` this build writes, each with the name older run folders used
/// (before the units went into the names; `phase` and `vertical_displacement_m` are new).
pub const COLUMNS: [(&str, &str); 11] = [
    ("cycle", "cycle"),
    ("time_s", "time"),
    ("phase", "phase"),
    ("shear_displacement_m", "shear_displacement"),
    ("shear_stress_pa", "shear_stress"),
    ("normal_stress_pa", "normal_stress"),
    ("ring_uplift_pa", "ring_uplift"),
    ("normal_stress_total_pa", "normal_stress_total"),
    ("largest_contact_share", "largest_contact_share"),
    ("shear_stress_total_pa", "shear_stress_total"),
    ("vertical_displacement_m", "vertical_displacement"),
];

/// Where `name` (a name of [`COLUMNS`]) is in a `shear.csv` header, by its name or by the name
/// older files used.
pub fn column<S: AsRef<str>>(header: &[S], name: &str) -> Option<usize> {
    let old = COLUMNS.iter().find(|c| c.0 == name).map_or(name, |c| c.1);
    let at = |n: &str| header.iter().position(|h| h.as_ref().trim() == n);
    at(name).or_else(|| at(old))
}

/// Before or during shearing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// The lower box has not moved yet (filling, loading, settling).
    Consolidating,
    /// From the first row where the lower box has moved on.
    Shearing,
}

impl Phase {
    /// The word in the `phase` column.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Consolidating => "consolidating",
            Phase::Shearing => "shearing",
        }
    }
}

/// One row of the curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShearRow {
    /// Cumulative cycle.
    pub cycle: u64,
    /// Time (s).
    pub time: f64,
    /// Consolidating (the lower box has not moved) or shearing.
    pub phase: Phase,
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
    /// The z displacement since the first row of the plate (of the ring without a plate), m;
    /// its change while shearing is the dilation. `None` in files older than the column.
    pub vertical_displacement: Option<f64>,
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
    let (ci, ti, mi, xi, zi) = (
        col("cycle")?,
        col("time")?,
        col("master")?,
        col("x")?,
        col("z")?,
    );
    let (fxi, fzi) = match (col("fx_mean"), col("fz_mean")) {
        (Ok(a), Ok(b)) => (a, b),
        _ => (col("fx")?, col("fz")?),
    };
    /// Per cycle: time and what the box's masters read.
    #[derive(Default)]
    struct Row {
        time: f64,
        x_moving: Option<f64>,
        fx_held: Option<f64>,
        fz_plate: Option<f64>,
        fz_held: Option<f64>,
        fx_plate: Option<f64>,
        z_top: Option<f64>,
    }
    let top = b.plate.unwrap_or(b.held);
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
        let time = num(ti)?;
        let e = rows.entry(cycle).or_insert_with(|| Row {
            time,
            ..Row::default()
        });
        if m == b.moving {
            e.x_moving = Some(num(xi)?);
        }
        if m == b.held {
            e.fx_held = Some(num(fxi)?);
            e.fz_held = Some(num(fzi)?);
        }
        if Some(m) == b.plate {
            e.fz_plate = Some(num(fzi)?);
            e.fx_plate = Some(num(fxi)?);
        }
        if m == top {
            e.z_top = Some(num(zi)?);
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
    let names: Vec<&str> = COLUMNS.iter().map(|c| c.0).collect();
    let mut csv = CsvHistory::create(&out.join("shear.csv"), &names)?;
    let (mut x0, mut z0) = (None, None);
    let mut phase = Phase::Consolidating;
    let mut result = Vec::new();
    for (cycle, r) in rows {
        let (Some(x), Some(fx)) = (r.x_moving, r.fx_held) else {
            continue;
        };
        let x0 = *x0.get_or_insert(x);
        let vertical = r.z_top.map(|z| z - *z0.get_or_insert(z));
        let normal_stress = r.fz_plate.unwrap_or(0.0) / b.area;
        let ring_uplift = r.fz_held.unwrap_or(0.0) / b.area;
        if x - x0 > 0.0 {
            phase = Phase::Shearing;
        }
        let row = ShearRow {
            cycle,
            time: r.time,
            phase,
            displacement: x - x0,
            shear_stress: fx / b.area,
            normal_stress,
            ring_uplift,
            normal_stress_total: normal_stress + ring_uplift,
            largest_contact_share: shares.get(&cycle).copied(),
            shear_stress_total: (fx + r.fx_plate.unwrap_or(0.0)) / b.area,
            vertical_displacement: vertical,
        };
        csv.append(&[
            Value::from(row.cycle),
            Value::from(row.time),
            Value::Word(row.phase.name()),
            Value::from(row.displacement),
            Value::from(row.shear_stress),
            Value::from(row.normal_stress),
            Value::from(row.ring_uplift),
            Value::from(row.normal_stress_total),
            row.largest_contact_share.map_or(Value::Empty, Value::from),
            Value::from(row.shear_stress_total),
            row.vertical_displacement.map_or(Value::Empty, Value::from),
        ])?;
        result.push(row);
    }
    Ok(result)
}

/// Reads a `shear.csv` of this build or an older one (the names without units, without
/// `phase`: the phase is then found as it is written, shearing from the first row with a shear
/// displacement on; without the issue-15 columns: no uplift, the totals equal the plate's
/// readings). Errors name the file, the line and what was expected.
pub fn read_shear_csv(path: &Path) -> Result<Vec<ShearRow>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| format!("{}: empty file", path.display()))?
        .1
        .split(',')
        .collect();
    let need = |n: &str| {
        column(&header, n).ok_or_else(|| {
            format!(
                "{}: line 1: expected a column `{n}`, found `{}`",
                path.display(),
                crate::deck::shorten(&header.join(","), 200)
            )
        })
    };
    let (ci, ti, di, si, ni) = (
        need("cycle")?,
        need("time_s")?,
        need("shear_displacement_m")?,
        need("shear_stress_pa")?,
        need("normal_stress_pa")?,
    );
    let opt = |n: &str| column(&header, n);
    let (pi, ui, nti, li, sti, vi) = (
        opt("phase"),
        opt("ring_uplift_pa"),
        opt("normal_stress_total_pa"),
        opt("largest_contact_share"),
        opt("shear_stress_total_pa"),
        opt("vertical_displacement_m"),
    );
    let mut rows = Vec::new();
    let mut derived = Phase::Consolidating;
    for (k, l) in lines {
        let f: Vec<&str> = l.split(',').map(str::trim).collect();
        let cell = |i: usize| f.get(i).copied().unwrap_or("");
        let num = |i: usize| -> Result<f64, String> {
            let v = cell(i);
            v.parse().map_err(|_| {
                format!(
                    "{}: line {}: {}: expected a number, found `{}`",
                    path.display(),
                    k + 1,
                    header.get(i).map_or("?", |h| h.trim()),
                    crate::deck::shorten(v, 40)
                )
            })
        };
        let maybe = |i: Option<usize>| -> Result<Option<f64>, String> {
            match i {
                Some(i) if !cell(i).is_empty() => num(i).map(Some),
                _ => Ok(None),
            }
        };
        let displacement = num(di)?;
        if displacement > 0.0 {
            derived = Phase::Shearing;
        }
        let phase = match pi.map(cell) {
            None => derived,
            Some("consolidating") => Phase::Consolidating,
            Some("shearing") => Phase::Shearing,
            Some(other) => {
                return Err(format!(
                    "{}: line {}: phase: expected `consolidating` or `shearing`, found `{}`",
                    path.display(),
                    k + 1,
                    crate::deck::shorten(other, 40)
                ));
            }
        };
        let (shear_stress, normal_stress) = (num(si)?, num(ni)?);
        let ring_uplift = maybe(ui)?.unwrap_or(0.0);
        rows.push(ShearRow {
            cycle: num(ci)? as u64,
            time: num(ti)?,
            phase,
            displacement,
            shear_stress,
            normal_stress,
            ring_uplift,
            normal_stress_total: maybe(nti)?.unwrap_or(normal_stress + ring_uplift),
            largest_contact_share: maybe(li)?,
            shear_stress_total: maybe(sti)?.unwrap_or(shear_stress),
            vertical_displacement: maybe(vi)?,
        });
    }
    Ok(rows)
}

/// The drop after the maximum that makes it a peak (a fraction of the maximum).
pub const PEAK_DROP: f64 = 0.02;

/// The peak of a shear curve, in the units of the points given to [`shear_peak`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Peak {
    /// The maximum, followed by a drop of at least [`PEAK_DROP`] of it.
    At {
        /// Shear displacement.
        displacement: f64,
        /// Shear stress.
        stress: f64,
    },
    /// The stress never drops that much after its maximum within the travel.
    NoneWithin {
        /// The travel (the last row's displacement).
        travel: f64,
        /// Where the largest stress is.
        displacement: f64,
        /// The largest stress.
        max: f64,
    },
}

impl Peak {
    /// (displacement, stress) of the peak, or of the largest stress when there is none.
    pub fn point(&self) -> (f64, f64) {
        match *self {
            Peak::At {
                displacement,
                stress,
            } => (displacement, stress),
            Peak::NoneWithin {
                displacement, max, ..
            } => (displacement, max),
        }
    }

    /// Whether the maximum is followed by a drop (a peak).
    pub fn is_peak(&self) -> bool {
        matches!(self, Peak::At { .. })
    }
}

/// The peak of `(displacement, stress)` rows in order of displacement (the first of equal
/// maxima); `None` without rows. The drop must come while the box still moves: a row that
/// advanced less than half the median advance per row (the box stopping at the end of its
/// travel, where the stress relaxes) does not make the maximum a peak.
pub fn shear_peak(rows: &[(f64, f64)]) -> Option<Peak> {
    let (i, &(displacement, stress)) = rows
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.1.total_cmp(&b.1.1).then(b.0.cmp(&a.0)))?;
    let mut steps: Vec<f64> = rows.windows(2).map(|w| w[1].0 - w[0].0).collect();
    steps.sort_by(f64::total_cmp);
    let median = steps.get(steps.len() / 2).copied().unwrap_or(0.0);
    let drop = (i + 1..rows.len()).any(|k| {
        rows[k].1 <= stress - PEAK_DROP * stress.abs() && rows[k].0 - rows[k - 1].0 >= 0.5 * median
    });
    Some(if drop {
        Peak::At {
            displacement,
            stress,
        }
    } else {
        Peak::NoneWithin {
            travel: rows.last().map_or(0.0, |r| r.0),
            displacement,
            max: stress,
        }
    })
}

/// The peak of the shearing rows (m, Pa); `None` when no row is shearing.
pub fn peak(rows: &[ShearRow]) -> Option<Peak> {
    let pts: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.phase == Phase::Shearing)
        .map(|r| (r.displacement, r.shear_stress))
        .collect();
    shear_peak(&pts)
}

/// The peak of the shearing rows and the row it is read at (the first row with that
/// displacement and stress); `None` when no row is shearing.
pub fn peak_row(rows: &[ShearRow]) -> Option<(Peak, &ShearRow)> {
    let p = peak(rows)?;
    let (d, tau) = p.point();
    let r = rows
        .iter()
        .find(|r| r.phase == Phase::Shearing && r.displacement == d && r.shear_stress == tau)?;
    Some((p, r))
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

#[cfg(test)]
mod tests {
    use super::*;

    /// masters.csv of a box: master 0 (lower box) still for two print rows, then moving; master
    /// 1 (ring) and 2 (plate, rising 1 mm while shearing).
    const MASTERS: &str = "cycle,time,master,x,y,z,fx,fz,fx_mean,fz_mean
100,0.1,0,0.5,0,0,0,0,0,0
100,0.1,1,0,0,0.2,0,0,9,-90
100,0.1,2,0,0,0.3,0,0,0,900
200,0.2,0,0.5,0,0,0,0,0,0
200,0.2,1,0,0,0.2,0,0,18,90
200,0.2,2,0,0,0.298,0,0,0,1800
300,0.3,0,0.502,0,0,0,0,0,0
300,0.3,1,0,0,0.2,0,0,270,180
300,0.3,2,0,0,0.299,0,0,9,1800
";

    /// Issue 18 point 14: shear.csv has its units in the column names, a `phase` column and the
    /// plate's vertical displacement; it reads back as written, and a file of the older layout
    /// (no units, no phase) reads with the phase found from the shear displacement.
    #[test]
    fn shear_csv_has_units_in_its_names_and_a_phase() {
        let d = tempfile::tempdir().unwrap();
        std::fs::write(d.path().join("masters.csv"), MASTERS).unwrap();
        let b: ShearBox = "0:1:0.09:2".parse().unwrap();
        let rows = write_shear_csv(d.path(), &b).unwrap();
        let text = std::fs::read_to_string(d.path().join("shear.csv")).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next().unwrap(),
            "cycle,time_s,phase,shear_displacement_m,shear_stress_pa,normal_stress_pa,\
         ring_uplift_pa,normal_stress_total_pa,largest_contact_share,shear_stress_total_pa,\
         vertical_displacement_m"
        );
        let phases: Vec<&str> = lines.map(|l| l.split(',').nth(2).unwrap()).collect();
        assert_eq!(phases, ["consolidating", "consolidating", "shearing"]);
        assert_eq!(read_shear_csv(&d.path().join("shear.csv")).unwrap(), rows);
        assert_eq!(rows[2].shear_stress, 270.0 / 0.09);
        assert_eq!(rows[2].vertical_displacement, Some(0.299 - 0.3));
        // The same rows in the older layout.
        let old = d.path().join("old.csv");
        let mut t = String::from(
            "cycle,time,shear_displacement,shear_stress,normal_stress,ring_uplift,\
         normal_stress_total,largest_contact_share,shear_stress_total\n",
        );
        for r in &rows {
            t += &format!(
                "{},{},{},{},{},{},{},,{}\n",
                r.cycle,
                r.time,
                r.displacement,
                r.shear_stress,
                r.normal_stress,
                r.ring_uplift,
                r.normal_stress_total,
                r.shear_stress_total
            );
        }
        std::fs::write(&old, t).unwrap();
        let back = read_shear_csv(&old).unwrap();
        for (a, b) in back.iter().zip(&rows) {
            assert_eq!((a.phase, a.shear_stress), (b.phase, b.shear_stress));
            assert_eq!(a.vertical_displacement, None);
        }
        // A missing column is named with the file and line.
        std::fs::write(&old, "cycle,time\n1,2\n").unwrap();
        let e = read_shear_csv(&old).unwrap_err();
        assert!(
            e.contains("old.csv: line 1: expected a column `shear_displacement_m`"),
            "{e}"
        );
    }

    /// Issue 18 point 14: the peak is the maximum of the shearing rows only when a drop follows
    /// while the box still moves.
    #[test]
    fn a_rising_curve_has_no_peak_within_the_travel() {
        let row = |d: f64, s: f64| ShearRow {
            cycle: 0,
            time: 0.0,
            phase: if d > 0.0 {
                Phase::Shearing
            } else {
                Phase::Consolidating
            },
            displacement: d,
            shear_stress: s,
            normal_stress: 0.0,
            ring_uplift: 0.0,
            normal_stress_total: 0.0,
            largest_contact_share: None,
            shear_stress_total: s,
            vertical_displacement: None,
        };
        let rising = [row(0.0, 9e5), row(0.001, 1e5), row(0.002, 2e5)];
        let p = peak(&rising).unwrap();
        assert!(!p.is_peak());
        assert_eq!(
            p,
            Peak::NoneWithin {
                travel: 0.002,
                displacement: 0.002,
                max: 2e5
            }
        );
        let peaked = [row(0.0, 9e5), row(0.001, 2e5), row(0.002, 1e5)];
        assert_eq!(peak(&peaked).unwrap().point(), (0.001, 2e5));
        assert!(peak(&peaked[..1]).is_none());
        // Rising to the end of the travel, where the box stops (a short last step) and the
        // stress relaxes: not a peak (the quick shear deck's curve).
        let stopped = [
            row(0.001, 1e5),
            row(0.002, 1.5e5),
            row(0.003, 2e5),
            row(0.0031, 1.5e5),
        ];
        assert_eq!(
            peak(&stopped),
            Some(Peak::NoneWithin {
                travel: 0.0031,
                displacement: 0.003,
                max: 2e5
            })
        );
    }
}

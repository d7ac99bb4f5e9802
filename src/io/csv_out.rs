//! Append-only CSV histories with a fixed header, flushed after every row, reopenable at a
//! given row count (or cycle) for restarts.
//!
//! The run folder's histories (issue 4 §3): `history.csv` (global measures), `masters.csv`
//! (long format, one row per master per NPRINT), `blocks.csv` (tracked blocks) — see
//! [`Histories`]. The run log's thermo table goes to `thermo.csv` (`io::runlog`).
//! Reals are written shortest round-trip ([`fmt_real`]), so a value reads back bit-identical.

use super::snapshot::Snapshot;
use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Header of `history.csv`.
pub const HISTORY_HEADER: [&str; 7] = [
    "cycle",
    "time",
    "kinetic_energy",
    "contacts",
    "blocks",
    "max_overlap",
    "unbalanced_force_ratio",
];
/// Header of `masters.csv` (long format): position, velocity, angular velocity, the
/// resultant contact force and moment (about the centroid) on the master's pieces at the print
/// cycle, and the contact force's mean over the print interval (`fx_mean..`: every cycle since
/// the previous row, RUNN start or restart written; see `commands::session::ForceMeans`).
pub const MASTERS_HEADER: [&str; 21] = [
    "cycle", "time", "master", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "fx", "fy", "fz",
    "mx", "my", "mz", "fx_mean", "fy_mean", "fz_mean",
];
/// Columns `history.csv` gains when the deck makes stones breakable (BRKG; docs/mechanisms.md):
/// mass of the deck's stones that have broken (kg), mass (kg) and number of the fragments
/// removed as fines, number of splits. Rows written before breakage was switched on read 0.
pub const BREAK_COLUMNS: [&str; 4] = ["broken_mass", "fines_mass", "fines_count", "breaks"];

/// Header of `mechanisms.csv` (written only where the deck switches a model extension on:
/// HRTZ, WEAR, PLST; docs/mechanisms.md).
pub const MECH_HEADER: [&str; 6] = [
    "cycle",
    "time",
    "friction_work",
    "plastic_work",
    "max_plastic_overlap",
    "max_surface_wear",
];

/// Header of `periodic.csv` (written only where the deck makes an axis periodic, PBND;
/// docs/engine.md §4.9): per axis the normal force the stones carry across the periodic
/// boundary (compression positive) and the number of contacts across it.
pub const PERIODIC_HEADER: [&str; 8] = [
    "cycle",
    "time",
    "force_x",
    "force_y",
    "force_z",
    "contacts_x",
    "contacts_y",
    "contacts_z",
];

/// Header of `shear-contacts.csv` (the shear box's held master at each print cycle, from the
/// law's per-point forces): its contacts with x force, their summed x force, and the largest
/// single contact's x force and share of the sum.
pub const SHEAR_CONTACTS_HEADER: [&str; 7] = [
    "cycle",
    "time",
    "master",
    "contacts",
    "fx_sum",
    "fx_largest",
    "largest_share",
];
/// Header of `blocks.csv` (tracked blocks: centroid position and velocity).
pub const BLOCKS_HEADER: [&str; 9] = ["cycle", "time", "block", "x", "y", "z", "vx", "vy", "vz"];

/// Formats a real shortest round-trip: plain decimal for 0 and 1e−5 ≤ |x| < 1e16, exponent form
/// (`1.5e-7`) otherwise. Parses back to the same f64 in Rust, Python, C and VTK.
pub fn fmt_real(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-5..1e16).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// One CSV cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// An integer (cycle, index, count).
    Int(i64),
    /// A real.
    Real(f64),
    /// No value (an empty field).
    Empty,
    /// A fixed word (no comma or quote), e.g. the `phase` of `shear.csv`.
    Word(&'static str),
}

impl From<f64> for Value {
    fn from(x: f64) -> Self {
        Value::Real(x)
    }
}
impl From<i64> for Value {
    fn from(x: i64) -> Self {
        Value::Int(x)
    }
}
impl From<u64> for Value {
    fn from(x: u64) -> Self {
        Value::Int(x as i64)
    }
}
impl From<usize> for Value {
    fn from(x: usize) -> Self {
        Value::Int(x as i64)
    }
}

/// An append-only CSV file with a fixed header.
pub struct CsvHistory {
    path: PathBuf,
    header: Vec<String>,
    file: BufWriter<fs::File>,
    rows: u64,
}

fn invalid(path: &Path, msg: String) -> io::Error {
    io::Error::new(
        io::ErrorKind::InvalidData,
        format!("{}: {msg}", path.display()),
    )
}

impl CsvHistory {
    /// Creates (truncates) `path` and writes the header.
    pub fn create(path: &Path, header: &[&str]) -> io::Result<Self> {
        for h in header {
            if h.is_empty() || h.contains([',', '"', '\n', '\r']) {
                return Err(invalid(path, format!("bad column name `{h}`")));
            }
        }
        if let Some(dir) = path.parent() {
            fs::create_dir_all(dir)?;
        }
        let mut file = BufWriter::new(fs::File::create(path)?);
        writeln!(file, "{}", header.join(","))?;
        file.flush()?;
        Ok(CsvHistory {
            path: path.to_path_buf(),
            header: header.iter().map(|s| s.to_string()).collect(),
            file,
            rows: 0,
        })
    }

    /// Reopens `path` for a restart keeping its first `keep_rows` data rows (later rows are
    /// dropped). The file's header must equal `header`, and it must hold at least `keep_rows`
    /// rows. A missing file is created empty when `keep_rows` is 0.
    pub fn reopen(path: &Path, header: &[&str], keep_rows: u64) -> io::Result<Self> {
        Self::reopen_by(path, header, |i, _| i < keep_rows, Some(keep_rows))
    }

    /// Reopens `path` for a restart keeping the rows whose first column (the cycle) is at most
    /// `cycle`.
    pub fn reopen_at_cycle(path: &Path, header: &[&str], cycle: u64) -> io::Result<Self> {
        Self::reopen_by(
            path,
            header,
            |_, line| {
                line.split(',')
                    .next()
                    .and_then(|c| c.parse::<u64>().ok())
                    .is_some_and(|c| c <= cycle)
            },
            None,
        )
    }

    fn reopen_by(
        path: &Path,
        header: &[&str],
        keep: impl Fn(u64, &str) -> bool,
        need: Option<u64>,
    ) -> io::Result<Self> {
        let text = match fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) if e.kind() == io::ErrorKind::NotFound && need.unwrap_or(0) == 0 => {
                return Self::create(path, header);
            }
            Err(e) => return Err(e),
        };
        let mut lines = text.lines();
        let want = header.join(",");
        match lines.next() {
            Some(h) if h == want => {}
            Some(h) => {
                return Err(invalid(
                    path,
                    format!("line 1: expected header `{want}`, found `{h}`"),
                ));
            }
            None => {
                return Err(invalid(
                    path,
                    format!("line 1: expected header `{want}`, found an empty file"),
                ));
            }
        }
        let kept: Vec<&str> = lines
            .enumerate()
            .filter(|(i, l)| keep(*i as u64, l))
            .map(|(_, l)| l)
            .collect();
        if let Some(n) = need
            && (kept.len() as u64) < n
        {
            return Err(invalid(
                path,
                format!(
                    "expected at least {n} data rows to resume from, found {}",
                    kept.len()
                ),
            ));
        }
        let mut out = String::with_capacity(text.len());
        out.push_str(&want);
        out.push('\n');
        for l in &kept {
            out.push_str(l);
            out.push('\n');
        }
        let tmp = path.with_extension("csv.tmp");
        fs::write(&tmp, out)?;
        fs::rename(&tmp, path)?;
        let file = BufWriter::new(fs::OpenOptions::new().append(true).open(path)?);
        Ok(CsvHistory {
            path: path.to_path_buf(),
            header: header.iter().map(|s| s.to_string()).collect(),
            file,
            rows: kept.len() as u64,
        })
    }

    /// Appends `extra` columns to the file's header and `fill` to every row written so far (history.csv when breakage comes on; [`BREAK_COLUMNS`]).
    pub fn widen(&mut self, extra: &[&str], fill: &str) -> io::Result<()> {
        self.file.flush()?;
        let text = fs::read_to_string(&self.path)?;
        let mut out = String::with_capacity(text.len() + (self.rows as usize + 1) * 16);
        for (i, l) in text.lines().enumerate() {
            out.push_str(l);
            for e in extra {
                out.push(',');
                out.push_str(if i == 0 { e } else { fill });
            }
            out.push('\n');
        }
        let tmp = self.path.with_extension("csv.tmp");
        fs::write(&tmp, out)?;
        fs::rename(&tmp, &self.path)?;
        self.header.extend(extra.iter().map(|e| e.to_string()));
        self.file = BufWriter::new(fs::OpenOptions::new().append(true).open(&self.path)?);
        Ok(())
    }

    /// Appends one row (as many values as header columns) and flushes it to the file.
    pub fn append(&mut self, row: &[Value]) -> io::Result<()> {
        if row.len() != self.header.len() {
            return Err(invalid(
                &self.path,
                format!(
                    "expected {} values in a row, found {}",
                    self.header.len(),
                    row.len()
                ),
            ));
        }
        let mut line = String::new();
        for (k, v) in row.iter().enumerate() {
            if k > 0 {
                line.push(',');
            }
            match v {
                Value::Int(i) => line.push_str(&i.to_string()),
                Value::Real(x) => line.push_str(&fmt_real(*x)),
                Value::Empty => {}
                Value::Word(w) => line.push_str(w),
            }
        }
        line.push('\n');
        self.file.write_all(line.as_bytes())?;
        self.file.flush()?;
        self.rows += 1;
        Ok(())
    }

    /// Data rows in the file.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// The file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// The `history.csv` row of a snapshot (columns of [`HISTORY_HEADER`]).
pub fn history_row(s: &Snapshot) -> Vec<Value> {
    let m = s.measures();
    vec![
        s.cycle.into(),
        s.time.into(),
        m.kinetic_energy.into(),
        m.contacts.into(),
        m.blocks.into(),
        m.max_overlap.into(),
        m.unbalanced_force_ratio.into(),
    ]
}

/// The `masters.csv` rows of a snapshot, one per master in index order ([`MASTERS_HEADER`]).
pub fn master_rows(s: &Snapshot) -> Vec<Vec<Value>> {
    s.masters
        .iter()
        .map(|m| {
            let (f, mo) = s.master_resultant(m);
            let mut r: Vec<Value> = vec![s.cycle.into(), s.time.into(), m.id.into()];
            let mean = m.mean_force.unwrap_or(f);
            for v in [m.centroid, m.velocity, m.angular_velocity, f, mo, mean] {
                r.extend([Value::Real(v.x), Value::Real(v.y), Value::Real(v.z)]);
            }
            r
        })
        .collect()
}

/// The `blocks.csv` rows for the tracked block ids that are live in the snapshot
/// ([`BLOCKS_HEADER`]), in the order given.
pub fn block_rows(s: &Snapshot, track: &[usize]) -> Vec<Vec<Value>> {
    track
        .iter()
        .filter_map(|&id| s.block_index(id).map(|i| &s.blocks[i]))
        .map(|b| {
            let mut r: Vec<Value> = vec![s.cycle.into(), s.time.into(), b.id.into()];
            for v in [b.centroid, b.velocity] {
                r.extend([Value::Real(v.x), Value::Real(v.y), Value::Real(v.z)]);
            }
            r
        })
        .collect()
}

/// The `shear-contacts.csv` row of master `held` in a snapshot ([`SHEAR_CONTACTS_HEADER`]), or
/// none when the snapshot has no such master. The x force of each real contact on the master's
/// pieces is summed over its points (the law's per-point forces); the largest is the one of
/// largest magnitude, its share |largest| / |sum| (0 when the sum is 0).
pub fn shear_contacts_row(s: &Snapshot, held: usize) -> Option<Vec<Value>> {
    let m = s.masters.iter().find(|m| m.id == held)?;
    let forces = s.master_contact_forces(m);
    let with_x: Vec<f64> = forces.iter().map(|f| f.x).filter(|x| *x != 0.0).collect();
    // + 0.0 writes an empty sum as 0, not -0.
    let sum: f64 = with_x.iter().sum::<f64>() + 0.0;
    let largest = with_x
        .iter()
        .copied()
        .fold(0.0f64, |a, x| if x.abs() > a.abs() { x } else { a });
    let share = if sum != 0.0 {
        largest.abs() / sum.abs()
    } else {
        0.0
    };
    Some(vec![
        s.cycle.into(),
        s.time.into(),
        held.into(),
        with_x.len().into(),
        sum.into(),
        largest.into(),
        share.into(),
    ])
}

/// A history opened at its first row (`mechanisms.csv`, `periodic.csv`): created in run folder
/// `out`, or, in a run resumed at cycle `resumed_at`, reopened there if the file exists.
fn opened<'a>(
    slot: &'a mut Option<CsvHistory>,
    out: &Path,
    resumed_at: Option<u64>,
    name: &str,
    header: &[&str],
) -> io::Result<&'a mut CsvHistory> {
    let h = match slot.take() {
        Some(h) => h,
        None => {
            let path = out.join(name);
            match resumed_at {
                Some(c) if path.exists() => CsvHistory::reopen_at_cycle(&path, header, c)?,
                _ => CsvHistory::create(&path, header)?,
            }
        }
    };
    Ok(slot.insert(h))
}

/// The histories of a run folder, written every NPRINT: `history.csv`, `masters.csv`,
/// `blocks.csv` when blocks are tracked and `shear-contacts.csv` for a shear box.
pub struct Histories {
    history: CsvHistory,
    masters: CsvHistory,
    blocks: Option<CsvHistory>,
    track: Vec<usize>,
    /// `mechanisms.csv`, opened at the first row with mechanisms.
    mech: Option<CsvHistory>,
    /// `periodic.csv`, opened at the first row with a periodic axis.
    periodic: Option<CsvHistory>,
    /// Whether `history.csv` has the [`BREAK_COLUMNS`] (from the first row with breakage on).
    history_brk: bool,
    /// The run folder, and the cycle a resumed run starts from.
    out: PathBuf,
    resumed_at: Option<u64>,
    shear: Option<(CsvHistory, usize)>,
}

impl Histories {
    /// Creates the files in run folder `out`; `track` lists the block ids for `blocks.csv`
    /// (none: no file), `shear_held` the master of `shear-contacts.csv` (none: no file).
    pub fn create(out: &Path, track: &[usize], shear_held: Option<usize>) -> io::Result<Self> {
        Ok(Histories {
            history: CsvHistory::create(&out.join("history.csv"), &HISTORY_HEADER)?,
            masters: CsvHistory::create(&out.join("masters.csv"), &MASTERS_HEADER)?,
            blocks: if track.is_empty() {
                None
            } else {
                Some(CsvHistory::create(&out.join("blocks.csv"), &BLOCKS_HEADER)?)
            },
            track: track.to_vec(),
            mech: None,
            periodic: None,
            history_brk: false,
            out: out.to_path_buf(),
            resumed_at: None,
            shear: match shear_held {
                Some(m) => Some((
                    CsvHistory::create(&out.join("shear-contacts.csv"), &SHEAR_CONTACTS_HEADER)?,
                    m,
                )),
                None => None,
            },
        })
    }

    /// Reopens the files of `out` for a restart at cycle `cycle` (rows of later cycles dropped).
    pub fn resume(
        out: &Path,
        cycle: u64,
        track: &[usize],
        shear_held: Option<usize>,
    ) -> io::Result<Self> {
        let hpath = out.join("history.csv");
        let history_brk = fs::read_to_string(&hpath)
            .ok()
            .and_then(|t| {
                t.lines()
                    .next()
                    .map(|h| h.split(',').any(|c| c == BREAK_COLUMNS[0]))
            })
            .unwrap_or(false);
        let mut hheader: Vec<&str> = HISTORY_HEADER.to_vec();
        if history_brk {
            hheader.extend(BREAK_COLUMNS);
        }
        Ok(Histories {
            history: CsvHistory::reopen_at_cycle(&hpath, &hheader, cycle)?,
            masters: CsvHistory::reopen_at_cycle(&out.join("masters.csv"), &MASTERS_HEADER, cycle)?,
            blocks: if track.is_empty() {
                None
            } else {
                Some(CsvHistory::reopen_at_cycle(
                    &out.join("blocks.csv"),
                    &BLOCKS_HEADER,
                    cycle,
                )?)
            },
            track: track.to_vec(),
            mech: None,
            periodic: None,
            history_brk,
            out: out.to_path_buf(),
            resumed_at: Some(cycle),
            shear: match shear_held {
                Some(m) => Some((
                    CsvHistory::reopen_at_cycle(
                        &out.join("shear-contacts.csv"),
                        &SHEAR_CONTACTS_HEADER,
                        cycle,
                    )?,
                    m,
                )),
                None => None,
            },
        })
    }

    /// Appends the snapshot's rows to every file.
    pub fn record(&mut self, s: &Snapshot) -> io::Result<()> {
        if s.breakage.is_some() && !self.history_brk {
            self.history.widen(&BREAK_COLUMNS, "0")?;
            self.history_brk = true;
        }
        let mut row = history_row(s);
        if self.history_brk {
            let b = s.breakage.unwrap_or_default();
            row.extend::<[Value; 4]>([
                b.broken_mass.into(),
                b.fines_mass.into(),
                b.fines_count.into(),
                b.breaks.into(),
            ]);
        }
        self.history.append(&row)?;
        if let Some(m) = &s.mech {
            let h = opened(
                &mut self.mech,
                &self.out,
                self.resumed_at,
                "mechanisms.csv",
                &MECH_HEADER,
            )?;
            h.append(&[
                s.cycle.into(),
                s.time.into(),
                m.friction_work.into(),
                m.plastic_work.into(),
                m.max_plastic_overlap.into(),
                m.max_surface_wear.into(),
            ])?;
        }
        if let Some(p) = &s.periodic {
            let h = opened(
                &mut self.periodic,
                &self.out,
                self.resumed_at,
                "periodic.csv",
                &PERIODIC_HEADER,
            )?;
            h.append(&[
                s.cycle.into(),
                s.time.into(),
                p.force[0].into(),
                p.force[1].into(),
                p.force[2].into(),
                p.contacts[0].into(),
                p.contacts[1].into(),
                p.contacts[2].into(),
            ])?;
        }
        for r in master_rows(s) {
            self.masters.append(&r)?;
        }
        if let Some(b) = &mut self.blocks {
            for r in block_rows(s, &self.track) {
                b.append(&r)?;
            }
        }
        if let Some((f, held)) = &mut self.shear
            && let Some(r) = shear_contacts_row(s, *held)
        {
            f.append(&r)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::snapshot::fixture::two_cubes;

    /// Shortest round-trip: every written real parses back to the same bits.
    #[test]
    fn reals_round_trip() {
        for x in [
            0.0,
            -0.0,
            1.0,
            0.1,
            1e-7,
            -3.3e-300,
            1e16,
            123456.789,
            f64::MIN_POSITIVE,
            2.5e20,
        ] {
            let s = fmt_real(x);
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{s}");
            assert!(s.len() < 26, "{s}");
        }
    }

    /// Append, reopen at a row count, append again: the file holds the kept rows then the new.
    #[test]
    fn reopen_keeps_rows_and_checks_header() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("h.csv");
        let mut h = CsvHistory::create(&p, &["cycle", "x"]).unwrap();
        for c in 1..=5u64 {
            h.append(&[c.into(), (c as f64 / 10.0).into()]).unwrap();
        }
        // Flushed after each row: readable while still open.
        assert_eq!(fs::read_to_string(&p).unwrap().lines().count(), 6);
        assert!(h.append(&[1u64.into()]).is_err());
        drop(h);
        let mut h = CsvHistory::reopen(&p, &["cycle", "x"], 3).unwrap();
        assert_eq!(h.rows(), 3);
        h.append(&[9u64.into(), 0.9.into()]).unwrap();
        drop(h);
        assert_eq!(
            fs::read_to_string(&p).unwrap(),
            "cycle,x\n1,0.1\n2,0.2\n3,0.3\n9,0.9\n"
        );
        let e = CsvHistory::reopen(&p, &["cycle", "y"], 1).err().unwrap();
        assert!(e.to_string().contains("expected header `cycle,y`"), "{e}");
        assert!(CsvHistory::reopen(&p, &["cycle", "x"], 10).is_err());
        let h = CsvHistory::reopen_at_cycle(&p, &["cycle", "x"], 2).unwrap();
        assert_eq!(h.rows(), 2);
    }

    /// The fixture's rows: one master, tracked block 1, and the measures in history.csv.
    #[test]
    fn histories_record_the_fixture() {
        let dir = tempfile::tempdir().unwrap();
        let s = two_cubes();
        let mut h = Histories::create(dir.path(), &[1, 7], None).unwrap();
        h.record(&s).unwrap();
        let hist = fs::read_to_string(dir.path().join("history.csv")).unwrap();
        let row: Vec<&str> = hist.lines().nth(1).unwrap().split(',').collect();
        assert_eq!(row[0], "100");
        assert_eq!(row[3], "1");
        assert_eq!(row[4], "2");
        assert_eq!(row[5], "0.001");
        let m = fs::read_to_string(dir.path().join("masters.csv")).unwrap();
        assert_eq!(m.lines().count(), 2);
        // Resultant on the master = the force on B summed over the points: (−1.5, 0.75, −33).
        let mrow: Vec<&str> = m.lines().nth(1).unwrap().split(',').collect();
        assert_eq!(&mrow[12..15], &["-1.5", "0.75", "-33"]);
        let b = fs::read_to_string(dir.path().join("blocks.csv")).unwrap();
        assert_eq!(b.lines().count(), 2, "block 7 is not live: one row");
        assert!(
            b.lines()
                .nth(1)
                .unwrap()
                .starts_with("100,0.01,1,0.5,0.5,0.149,0.1,0,-0.2")
        );
    }
}

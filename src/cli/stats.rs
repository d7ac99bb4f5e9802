//! `bloks3d stats`: the thesis's analyses as `name: value` lines (and optional CSV/PNG/SVG):
//! `envelope` (Mohr–Coulomb), `ftest` (§3.2.3, Table 3.6), `ci` (replicate intervals),
//! `settle` (Eq. 2.2–2.6 with extrapolation), `buckle` (Eq. 6.1), `stiffness` (§2.5.3), `shear`
//! (the direct shear validation summary, §3.2.3).
//!
//! Input CSV files have a header line; columns are chosen by header name or 1-based index.

use crate::stats::plot::{Chart, Series, Style};
use crate::stats::settle::{Law, Obs};
use crate::stats::{buckle, ci, envelope, ftest, settle, shear_validation, stiffness};
use anyhow::{Context, bail};
use std::path::{Path, PathBuf};

/// Arguments of `bloks3d stats`.
#[derive(clap::Args)]
pub struct Args {
    /// The analysis.
    #[command(subcommand)]
    pub cmd: Cmd,
}

/// The analyses.
#[derive(clap::Subcommand)]
pub enum Cmd {
    /// Mohr–Coulomb envelope with and without cohesion: friction angle, cohesion, R².
    Envelope(EnvelopeArgs),
    /// Regression-line comparison F-test (§3.2.3), from sums of squares or raw grouped data.
    Ftest(FtestArgs),
    /// Direct shear validation (§3.2.3): peaks by normal stress, envelopes, and the friction
    /// angle tested against the laboratory's and the thesis DEM's (docs/shearbox.md).
    Shear(ShearArgs),
    /// Mean and 95% interval over replicates: spreadsheet CONFIDENCE (normal) and Student's t.
    Ci(CiArgs),
    /// Permanent-deformation laws (Eq. 2.2–2.6) fitted to settlement against cycles, extrapolated.
    Settle(SettleArgs),
    /// Track buckle resistance, Eq. 6.1.
    Buckle(BuckleArgs),
    /// Contact stiffness estimates: Hertz (Eq. 2.29) and cone on plane (Eq. 2.31), Table 3.2.
    Stiffness(StiffnessArgs),
}

/// `stats envelope`.
#[derive(clap::Args)]
pub struct EnvelopeArgs {
    /// Run folders of direct shear runs: each one's peak from its `shear.csv` (the maximum,
    /// with a note, where the curve has no peak) against its mean normal stress while
    /// shearing, in kPa.
    #[arg(conflicts_with = "csv", required_unless_present = "csv")]
    pub runs: Vec<PathBuf>,
    /// CSV with normal and peak shear stress.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Normal stress column (name or 1-based index).
    #[arg(long, default_value = "1")]
    pub normal: String,
    /// Shear stress column (name or 1-based index).
    #[arg(long, default_value = "2")]
    pub shear: String,
    /// With run folders: the normal stress of the plate (`plate`, its mean while shearing) or
    /// plate plus ring uplift at the peak (`total`, docs/shearbox.md).
    #[arg(long, default_value = "plate", value_parser = ["plate", "total"])]
    pub sigma: String,
    /// Plot (PNG, or SVG by extension).
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// `stats shear`.
#[derive(clap::Args)]
pub struct ShearArgs {
    /// Run folders (holding shear.csv), or folders of them such as a campaign's output folder
    /// (every subfolder holding shear.csv, in name order).
    #[arg(required = true)]
    pub paths: Vec<PathBuf>,
    /// Also write one row per run (name, stresses, peak, uplift, share) to this CSV.
    #[arg(long)]
    pub csv: Option<PathBuf>,
}

/// `stats ftest`.
#[derive(clap::Args)]
pub struct FtestArgs {
    /// SSE of the full model (each data set its own line).
    #[arg(long, requires_all = ["df_full", "sse_reduced", "df_reduced"], conflicts_with = "csv")]
    pub sse_full: Option<f64>,
    /// Degrees of freedom of the full model.
    #[arg(long)]
    pub df_full: Option<f64>,
    /// SSE of the reduced model (one line for all).
    #[arg(long)]
    pub sse_reduced: Option<f64>,
    /// Degrees of freedom of the reduced model.
    #[arg(long)]
    pub df_reduced: Option<f64>,
    /// Raw data: CSV with group, normal stress, shear stress columns.
    #[arg(long, required_unless_present = "sse_full")]
    pub csv: Option<PathBuf>,
    /// Group column (name or 1-based index).
    #[arg(long, default_value = "1")]
    pub group: String,
    /// x column.
    #[arg(long, default_value = "2")]
    pub x: String,
    /// y column.
    #[arg(long, default_value = "3")]
    pub y: String,
    /// Lines through the origin (no cohesion) instead of with intercept.
    #[arg(long)]
    pub through_origin: bool,
}

/// `stats ci`.
#[derive(clap::Args)]
pub struct CiArgs {
    /// CSV: first column the abscissa (e.g. shear displacement), other columns replicates.
    #[arg(long, conflicts_with_all = ["sd", "n"])]
    pub csv: Option<PathBuf>,
    /// Standard deviation (direct form, with --n).
    #[arg(long, requires = "n")]
    pub sd: Option<f64>,
    /// Sample size (direct form).
    #[arg(long, requires = "sd")]
    pub n: Option<usize>,
    /// Significance level α.
    #[arg(long, default_value_t = 0.05)]
    pub alpha: f64,
    /// Output CSV of x, mean, sd, both half-widths.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Plot of mean and both intervals.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// `stats settle`.
#[derive(clap::Args)]
pub struct SettleArgs {
    /// CSV with cycles and settlement (and deviator stress for Eq. 2.6).
    #[arg(long)]
    pub csv: PathBuf,
    /// Cycles column (name or 1-based index).
    #[arg(long, default_value = "1")]
    pub cycles: String,
    /// Settlement column.
    #[arg(long, default_value = "2")]
    pub settlement: String,
    /// Deviator stress column (Eq. 2.6).
    #[arg(long)]
    pub sigma_d: Option<String>,
    /// Law: log (2.2), power (2.3), strain-rate (2.4), rut-rate (2.5), ullidtz (2.6), or all.
    #[arg(long, default_value = "all")]
    pub law: String,
    /// Reference pressure P0 of Eq. 2.6 (units of σd).
    #[arg(long, default_value_t = 100.0)]
    pub p0: f64,
    /// Extrapolate to this many cycles (default: 16 weeks of 42,408 cars, §4.3).
    #[arg(long, default_value_t = 678_528.0)]
    pub extrapolate: f64,
    /// Deviator stress at the extrapolation (Eq. 2.6).
    #[arg(long)]
    pub at_sigma_d: Option<f64>,
    /// Interval level.
    #[arg(long, default_value_t = 0.95)]
    pub level: f64,
    /// Plot against log10 cycles.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// `stats buckle`.
#[derive(clap::Args)]
pub struct BuckleArgs {
    /// Rail lateral bending stiffness EI (N·m²).
    #[arg(long)]
    pub ei: f64,
    /// Tie–ballast lateral resistance S (N).
    #[arg(long)]
    pub s: f64,
    /// Buckled rail length L (m).
    #[arg(long)]
    pub length: f64,
    /// Amplitude A of the sinusoidal buckle (m).
    #[arg(long)]
    pub amplitude: f64,
    /// A second resistance to compare (prints its P and the improvement).
    #[arg(long)]
    pub s2: Option<f64>,
}

/// `stats stiffness` (defaults: Table 3.2).
#[derive(clap::Args)]
pub struct StiffnessArgs {
    /// Aggregate Young's modulus (Pa).
    #[arg(long, default_value_t = 53e9)]
    pub e: f64,
    /// Poisson's ratio.
    #[arg(long, default_value_t = 0.2)]
    pub nu: f64,
    /// Normal contact force P (N).
    #[arg(long, default_value_t = 350.0)]
    pub p: f64,
    /// Aggregate equivalent radius R (m).
    #[arg(long, default_value_t = 0.02)]
    pub r: f64,
    /// Cone angle (degrees).
    #[arg(long, default_value_t = 15.0)]
    pub angle_deg: f64,
}

/// Runs the subcommand; returns the exit status.
pub fn run(args: Args) -> anyhow::Result<i32> {
    match args.cmd {
        Cmd::Envelope(a) => run_envelope(a),
        Cmd::Ftest(a) => run_ftest(a),
        Cmd::Shear(a) => run_shear(a),
        Cmd::Ci(a) => run_ci(a),
        Cmd::Settle(a) => run_settle(a),
        Cmd::Buckle(a) => run_buckle(a),
        Cmd::Stiffness(a) => run_stiffness(a),
    }
}

/// A CSV file with a header: the header and the raw text fields with their line numbers.
struct Table {
    path: PathBuf,
    header: Vec<String>,
    rows: Vec<(u64, Vec<String>)>,
}

impl Table {
    fn read(path: &Path) -> anyhow::Result<Self> {
        let mut r = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .flexible(true)
            .from_path(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let header: Vec<String> = r
            .headers()
            .with_context(|| format!("{}: cannot read the header line", path.display()))?
            .iter()
            .map(str::to_string)
            .collect();
        let mut rows = Vec::new();
        for rec in r.records() {
            let rec = rec.with_context(|| format!("{}: malformed CSV", path.display()))?;
            let line = rec.position().map_or(0, |p| p.line());
            if rec.iter().all(|f| f.is_empty()) {
                continue;
            }
            rows.push((line, rec.iter().map(str::to_string).collect()));
        }
        if rows.is_empty() {
            bail!("{}: no data rows after the header", path.display());
        }
        Ok(Self {
            path: path.to_path_buf(),
            header,
            rows,
        })
    }

    /// Column index from a header name or a 1-based index.
    fn column(&self, key: &str) -> anyhow::Result<usize> {
        if let Some(i) = self.header.iter().position(|h| h.eq_ignore_ascii_case(key)) {
            return Ok(i);
        }
        match key.parse::<usize>() {
            Ok(i) if i >= 1 && i <= self.header.len() => Ok(i - 1),
            _ => bail!(
                "{}: expected a column name among {:?} or an index 1..={}, found {key:?}",
                self.path.display(),
                self.header,
                self.header.len()
            ),
        }
    }

    fn text(&self, row: usize, col: usize) -> anyhow::Result<&str> {
        let (line, fields) = &self.rows[row];
        fields.get(col).map(String::as_str).ok_or_else(|| {
            anyhow::anyhow!(
                "{}:{line}: expected at least {} fields, found {}",
                self.path.display(),
                col + 1,
                fields.len()
            )
        })
    }

    fn num(&self, row: usize, col: usize) -> anyhow::Result<f64> {
        let s = self.text(row, col)?;
        s.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                anyhow::anyhow!(
                    "{}:{}:{}: expected a number in column {:?}, found {s:?}",
                    self.path.display(),
                    self.rows[row].0,
                    col + 1,
                    self.header.get(col).map_or("", String::as_str)
                )
            })
    }

    fn numbers(&self, key: &str) -> anyhow::Result<Vec<f64>> {
        let c = self.column(key)?;
        (0..self.rows.len()).map(|r| self.num(r, c)).collect()
    }
}

fn draw(chart: &Chart, path: &Path) -> anyhow::Result<()> {
    if !chart.draw(path).map_err(anyhow::Error::msg)? {
        eprintln!("warning: the embedded font could not be loaded; plot has no text");
    }
    println!("plot: {}", path.display());
    Ok(())
}

/// (σ, τ) in kPa of each run folder: the mean normal stress while shearing and the peak shear
/// stress (the maximum, with a note on stderr, when the curve has no peak).
fn envelope_points(runs: &[PathBuf], total: bool) -> anyhow::Result<(Vec<f64>, Vec<f64>)> {
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for run in runs {
        if !run.is_dir() {
            bail!(
                "{}: expected a run folder (holding shear.csv), found no such directory",
                run.display()
            );
        }
        let p = run_peak(run)?;
        let sigma = if total { p.sigma_total } else { p.sigma_plate };
        let what = if p.peak_found {
            "peak"
        } else {
            eprintln!(
                "note: {}: no peak within the travel of {:.2} mm; its largest shear stress is used",
                run.join("shear.csv").display(),
                p.travel_mm
            );
            "max"
        };
        println!(
            "run: {} sigma_kpa {sigma:.3} tau_kpa {:.3} ({what} at {:.2} mm)",
            run.display(),
            p.tau,
            p.at_mm
        );
        x.push(sigma);
        y.push(p.tau);
    }
    Ok((x, y))
}

fn run_envelope(a: EnvelopeArgs) -> anyhow::Result<i32> {
    let (x, y) = match &a.csv {
        Some(csv) => {
            let t = Table::read(csv)?;
            (t.numbers(&a.normal)?, t.numbers(&a.shear)?)
        }
        None => {
            let p = envelope_points(&a.runs, a.sigma == "total")?;
            println!("units: kPa");
            p
        }
    };
    let with = envelope::fit(&x, &y, true)?;
    let without = envelope::fit(&x, &y, false)?;
    println!("n: {}", x.len());
    println!("cohesion: {:.6}", with.cohesion);
    println!("phi_deg: {:.4}", with.phi_deg);
    println!("tan_phi: {:.6}", with.tan_phi);
    println!("r2: {:.6}", with.r2);
    println!("phi_deg_no_cohesion: {:.4}", without.phi_deg);
    println!("tan_phi_no_cohesion: {:.6}", without.tan_phi);
    println!("r2_no_cohesion: {:.6}", without.r2);
    println!("r2_no_cohesion_uncentered: {:.6}", without.r2_uncentered);
    if let Some(p) = &a.plot {
        let xmax = x.iter().cloned().fold(0.0, f64::max);
        let line = |c: f64, s: f64| vec![(0.0, c), (xmax, c + s * xmax)];
        let chart = Chart {
            title: "Mohr–Coulomb envelope".into(),
            x_label: if a.csv.is_some() {
                "normal stress".into()
            } else {
                "normal stress (kPa)".into()
            },
            y_label: if a.csv.is_some() {
                "shear stress".into()
            } else {
                "shear stress (kPa)".into()
            },
            series: vec![
                Series {
                    name: "data".into(),
                    points: x.iter().copied().zip(y.iter().copied()).collect(),
                    style: Style::Points,
                },
                Series {
                    name: format!("c = {:.2}, φ = {:.1}°", with.cohesion, with.phi_deg),
                    points: line(with.cohesion, with.tan_phi),
                    style: Style::Line,
                },
                Series {
                    name: format!("c = 0, φ = {:.1}°", without.phi_deg),
                    points: line(0.0, without.tan_phi),
                    style: Style::Line,
                },
            ],
        };
        draw(&chart, p)?;
    }
    Ok(0)
}

/// The run folders named by `paths`: each one holding shear.csv, or each subfolder of it that
/// does.
fn shear_runs(paths: &[PathBuf]) -> anyhow::Result<Vec<PathBuf>> {
    let mut runs = Vec::new();
    for p in paths {
        if p.join("shear.csv").is_file() {
            runs.push(p.clone());
            continue;
        }
        let entries = std::fs::read_dir(p).map_err(|e| {
            anyhow::anyhow!(
                "{}: expected a run folder (holding shear.csv) or a folder of them: {e}",
                p.display()
            )
        })?;
        let dirs: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|d| {
                d.is_dir() && (d.join("run.log").is_file() || d.join("shear.csv").is_file())
            })
            .collect();
        let mut sub: Vec<PathBuf> = dirs
            .iter()
            .filter(|d| d.join("shear.csv").is_file())
            .cloned()
            .collect();
        if sub.len() < dirs.len() {
            // A run folder (one with run.log) that failed or is still running has no
            // shear.csv yet; other folders (plots/) are not runs.
            eprintln!(
                "note: {}: {} of its {} run folders hold no shear.csv (failed or unfinished runs) and are left out",
                p.display(),
                dirs.len() - sub.len(),
                dirs.len()
            );
        }
        if sub.is_empty() {
            bail!(
                "{}: expected a run folder (holding shear.csv) or a folder of them, found neither",
                p.display()
            );
        }
        sub.sort();
        runs.extend(sub);
    }
    Ok(runs)
}

/// One run at its peak, in kPa (docs/shearbox.md): the mean plate stress while shearing, the
/// peak (or maximum), and there the total normal stress, the ring uplift and the largest
/// contact's share.
fn run_peak(run: &Path) -> anyhow::Result<shear_validation::RunPeak> {
    use crate::io::shear::{Phase, peak_row, read_shear_csv};
    let path = run.join("shear.csv");
    let rows = read_shear_csv(&path).map_err(anyhow::Error::msg)?;
    let shearing: Vec<_> = rows.iter().filter(|r| r.phase == Phase::Shearing).collect();
    let Some((p, at)) = peak_row(&rows) else {
        bail!(
            "{}: no row while shearing (phase `shearing`): not a direct shear run?",
            path.display()
        );
    };
    let mean = |f: fn(&crate::io::shear::ShearRow) -> f64| {
        shearing.iter().map(|r| f(r)).sum::<f64>() / shearing.len() as f64 / 1e3
    };
    Ok(shear_validation::RunPeak {
        name: run.display().to_string(),
        sigma_plate: mean(|r| r.normal_stress),
        // The normal stress at failure: the plate's is held (its mean), the ring's uplift is
        // read where the shear stress peaks.
        sigma_total: at.normal_stress_total / 1e3,
        tau: p.point().1 / 1e3,
        at_mm: p.point().0 * 1e3,
        travel_mm: rows.last().map_or(0.0, |r| r.displacement) * 1e3,
        peak_found: p.is_peak(),
        uplift: at.ring_uplift / 1e3,
        share: at.largest_contact_share,
    })
}

fn print_comparison(label: &str, c: &shear_validation::EnvelopeComparison) {
    let (w, o) = (&c.with_cohesion, &c.no_cohesion);
    println!(
        "envelope_{label}: phi_deg {:.2} (95%: {:.1} to {:.1}) cohesion_kpa {:.1} r2 {:.3} | through the origin: phi_deg {:.2}",
        w.phi_deg, c.phi_interval_deg.0, c.phi_interval_deg.1, w.cohesion, w.r2, o.phi_deg
    );
    for (who, t) in [("lab", &c.vs_lab), ("thesis_dem", &c.vs_thesis_dem)] {
        println!(
            "ftest_{label}_phi_vs_{who}: F {:.4} on ({}, {}) df, p {:.4} ({} at 5%)",
            t.f,
            t.df_num,
            t.df_den,
            t.p,
            if t.p < 0.05 {
                "the friction angles differ"
            } else {
                "no difference shown"
            }
        );
    }
}

fn run_shear(a: ShearArgs) -> anyhow::Result<i32> {
    use shear_validation::*;
    let runs: Vec<RunPeak> = shear_runs(&a.paths)?
        .iter()
        .map(|r| run_peak(r))
        .collect::<anyhow::Result<_>>()?;
    if let Some(path) = &a.csv {
        let mut w = csv::Writer::from_path(path)
            .map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", path.display()))?;
        w.write_record([
            "run",
            "sigma_plate_kpa",
            "sigma_total_kpa",
            "tau_peak_kpa",
            "peak_found",
            "ring_uplift_at_peak_kpa",
            "largest_contact_share_at_peak",
        ])?;
        for r in &runs {
            w.write_record([
                r.name.clone(),
                format!("{}", r.sigma_plate),
                format!("{}", r.sigma_total),
                format!("{}", r.tau),
                format!("{}", u8::from(r.peak_found)),
                format!("{}", r.uplift),
                r.share.map_or(String::new(), |s| format!("{s}")),
            ])?;
        }
        w.flush()?;
    }
    let v = validate(&runs)?;
    println!("units: kPa");
    println!("runs: {}", runs.len());
    println!(
        "sigma_plate n tau_peak_mean ±t95 tau/sigma_plate sigma_total tau/sigma_total ring_uplift largest_share_max peaks_found"
    );
    for g in &v.groups {
        println!(
            "{:.1} {} {:.1} {} {:.3} {:.1} {:.3} {:.1} {} {}/{}",
            g.sigma_plate,
            g.n,
            g.tau_mean,
            g.tau_half_width.map_or("-".into(), |h| format!("{h:.1}")),
            g.ratio_plate,
            g.sigma_total,
            g.ratio_total,
            g.uplift,
            g.share_max.map_or("-".into(), |s| format!("{s:.3}")),
            g.peaks_found,
            g.n
        );
    }
    print_comparison("plate", &v.plate);
    print_comparison("total", &v.total);
    let dem = thesis_dem_line();
    println!(
        "reference_lab: phi_deg {LAB_PHI_DEG} r2 {LAB_R2} tests {LAB_TESTS} tan_phi {:.3} (§3.2.1; Table 3.6 residual SS {LAB_SS_RESIDUAL} on 9 df)",
        LAB_PHI_DEG.to_radians().tan()
    );
    println!(
        "reference_thesis_dem: phi_deg {:.2} r2 {:.3} runs {} (from Table 3.6's sums, 6 replicates at 158, 248, 317 kPa); its Table 3.6 test against the lab: F {TABLE_3_6_F}, p {TABLE_3_6_P}",
        dem.slope.atan().to_degrees(),
        DEM_SS_REGRESSION / DEM_SS_TOTAL,
        dem.n
    );
    println!(
        "note: the ftest rows compare friction angles (parallel lines, cohesions free); the thesis's test of coincident lines needs the laboratory's mean stresses, which it does not print"
    );
    Ok(0)
}

fn run_ftest(a: FtestArgs) -> anyhow::Result<i32> {
    let test = if let Some(path) = &a.csv {
        let t = Table::read(path)?;
        let gc = t.column(&a.group)?;
        let (xs, ys) = (t.numbers(&a.x)?, t.numbers(&a.y)?);
        let mut names: Vec<String> = Vec::new();
        let mut groups: Vec<(Vec<f64>, Vec<f64>)> = Vec::new();
        for r in 0..t.rows.len() {
            let g = t.text(r, gc)?.to_string();
            let k = match names.iter().position(|n| *n == g) {
                Some(k) => k,
                None => {
                    names.push(g);
                    groups.push((Vec::new(), Vec::new()));
                    names.len() - 1
                }
            };
            groups[k].0.push(xs[r]);
            groups[k].1.push(ys[r]);
        }
        let c = ftest::compare_lines(&groups, !a.through_origin)?;
        for (name, g) in names.iter().zip(&c.groups) {
            println!("{name}_ss_regression: {:.6}", g.ss_regression);
            println!("{name}_ss_residual: {:.6}", g.ss_residual);
            println!("{name}_df_residual: {}", g.df_residual);
            println!("{name}_ss_total: {:.6}", g.ss_total);
        }
        println!("combined_ss_regression: {:.6}", c.combined.ss_regression);
        println!("combined_ss_residual: {:.6}", c.combined.ss_residual);
        println!("combined_ss_total: {:.6}", c.combined.ss_total);
        println!("sse_full: {:.6}", c.sse_full);
        println!("df_full: {}", c.df_full);
        println!("sse_reduced: {:.6}", c.combined.ss_residual);
        println!("df_reduced: {}", c.combined.df_residual);
        c.test
    } else {
        match (a.sse_full, a.df_full, a.sse_reduced, a.df_reduced) {
            (Some(sf), Some(df), Some(sr), Some(dr)) => ftest::from_sums(sf, df, sr, dr)?,
            _ => bail!("give --sse-full, --df-full, --sse-reduced and --df-reduced, or --csv"),
        }
    };
    println!("F: {:.7}", test.f);
    println!("p: {:.7}", test.p);
    println!("df_numerator: {}", test.df_num);
    println!("df_denominator: {}", test.df_den);
    println!(
        "same_line_at_0.05: {}",
        if test.p > 0.05 {
            "not rejected"
        } else {
            "rejected"
        }
    );
    Ok(0)
}

fn run_ci(a: CiArgs) -> anyhow::Result<i32> {
    if let (Some(sd), Some(n)) = (a.sd, a.n) {
        println!(
            "confidence_normal: {:.9}",
            ci::confidence_normal(a.alpha, sd, n)?
        );
        println!("confidence_t: {:.9}", ci::confidence_t(a.alpha, sd, n)?);
        return Ok(0);
    }
    let Some(path) = &a.csv else {
        bail!("give --csv FILE, or --sd and --n");
    };
    let t = Table::read(path)?;
    if t.header.len() < 3 {
        bail!(
            "{}: expected an abscissa column and at least 2 replicate columns, found {} columns",
            path.display(),
            t.header.len()
        );
    }
    let mut rows = Vec::new();
    for r in 0..t.rows.len() {
        let x = t.num(r, 0)?;
        let vals: Vec<f64> = (1..t.header.len())
            .map(|c| t.num(r, c))
            .collect::<anyhow::Result<_>>()?;
        rows.push((x, ci::interval(&vals, a.alpha)?));
    }
    let n_rep = t.header.len() - 1;
    println!("rows: {}", rows.len());
    println!("replicates: {n_rep}");
    println!("alpha: {}", a.alpha);
    let ratio = rows.first().map_or(f64::NAN, |(_, i)| {
        if i.half_normal > 0.0 {
            i.half_t / i.half_normal
        } else {
            f64::NAN
        }
    });
    println!("t_over_normal_width: {ratio:.6}");
    let mean_sd = rows.iter().map(|(_, i)| i.sd).sum::<f64>() / rows.len() as f64;
    println!("mean_sd: {mean_sd:.6}");
    if let Some(out) = &a.out {
        let mut w = csv::Writer::from_path(out)
            .with_context(|| format!("cannot create {}", out.display()))?;
        w.write_record(["x", "mean", "sd", "half_normal", "half_t"])?;
        for (x, i) in &rows {
            w.write_record(
                [x, &i.mean, &i.sd, &i.half_normal, &i.half_t].map(|v| format!("{v:.9}")),
            )?;
        }
        w.flush()?;
        println!("table: {}", out.display());
    }
    if let Some(p) = &a.plot {
        let s = |name: &str, f: &dyn Fn(&ci::Interval) -> f64| Series {
            name: name.into(),
            points: rows.iter().map(|(x, i)| (*x, f(i))).collect(),
            style: Style::Line,
        };
        let chart = Chart {
            title: format!(
                "Mean and {}% intervals over {n_rep} replicates",
                100.0 * (1.0 - a.alpha)
            ),
            x_label: t.header[0].clone(),
            y_label: "value".into(),
            series: vec![
                s("mean", &|i| i.mean),
                s("CONFIDENCE (normal) upper", &|i| i.mean + i.half_normal),
                s("CONFIDENCE (normal) lower", &|i| i.mean - i.half_normal),
                s("Student t upper", &|i| i.mean + i.half_t),
                s("Student t lower", &|i| i.mean - i.half_t),
            ],
        };
        draw(&chart, p)?;
    }
    Ok(0)
}

fn run_settle(a: SettleArgs) -> anyhow::Result<i32> {
    let t = Table::read(&a.csv)?;
    let n = t.numbers(&a.cycles)?;
    let e = t.numbers(&a.settlement)?;
    let sd = match &a.sigma_d {
        Some(c) => t.numbers(c)?,
        None => vec![0.0; n.len()],
    };
    let data: Vec<Obs> = (0..n.len())
        .map(|i| Obs {
            n: n[i],
            eps: e[i],
            sigma_d: sd[i],
        })
        .collect();
    let laws: Vec<Law> = if a.law == "all" {
        Law::ALL
            .into_iter()
            .filter(|l| *l != Law::Ullidtz || a.sigma_d.is_some())
            .collect()
    } else {
        vec![Law::parse(&a.law)?]
    };
    if laws.contains(&Law::Ullidtz) && a.sigma_d.is_none() {
        bail!("law ullidtz (Eq. 2.6) needs --sigma-d COLUMN");
    }
    let nmax = n.iter().cloned().fold(0.0, f64::max);
    println!("n: {}", data.len());
    println!("cycles_max: {nmax}");
    println!("extrapolate_to: {}", a.extrapolate);
    println!("extrapolation_factor: {:.3}", a.extrapolate / nmax);
    let at_sd = a
        .at_sigma_d
        .unwrap_or_else(|| sd.iter().sum::<f64>() / sd.len() as f64);
    let mut series = vec![Series {
        name: "data".into(),
        points: data.iter().map(|o| (o.n.log10(), o.eps)).collect(),
        style: Style::Points,
    }];
    let single = laws.len() == 1;
    let mut predictions = Vec::new();
    for law in laws {
        let f = settle::fit(law, &data, a.p0)?;
        let pr = f.predict(a.extrapolate, at_sd, a.level)?;
        let k = |name: &str| {
            if single {
                name.to_string()
            } else {
                format!("{}_{name}", law.name())
            }
        };
        println!("{}: {}", k("equation"), law.equation());
        println!("{}: {:.9e}", k("a"), f.a);
        println!("{}: {:.9}", k("b"), f.b);
        if let Some(c) = f.c {
            println!("{}: {:.9}", k("c"), c);
        }
        println!("{}: {:.6}", k("r2"), f.r2);
        println!("{}: {:.6}", k("r2_fit"), f.r2_fit);
        println!("{}: {:.9e}", k("prediction"), pr.value);
        println!(
            "{}: {:.9e} {:.9e}",
            k("prediction_interval"),
            pr.pi.0,
            pr.pi.1
        );
        println!("{}: {:.9e} {:.9e}", k("mean_interval"), pr.ci.0, pr.ci.1);
        println!("{}: {:.6}", k("interval_ratio"), pr.pi.1 / pr.pi.0);
        predictions.push(pr.value);
        let nmin = n.iter().cloned().fold(f64::INFINITY, f64::min).max(1.0);
        let (l0, l1) = (nmin.log10(), a.extrapolate.log10());
        series.push(Series {
            name: format!("Eq. {}", law.equation()),
            points: (0..=200)
                .map(|i| {
                    let x = l0 + (l1 - l0) * i as f64 / 200.0;
                    (x, f.value(10f64.powf(x), at_sd))
                })
                .collect(),
            style: Style::Line,
        });
    }
    if predictions.len() > 1 {
        let lo = predictions.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = predictions
            .iter()
            .cloned()
            .fold(f64::NEG_INFINITY, f64::max);
        println!("law_spread_ratio: {:.6}", hi / lo);
    }
    if let Some(p) = &a.plot {
        let chart = Chart {
            title: format!("Settlement laws extrapolated to {} cycles", a.extrapolate),
            x_label: "log10 cycles".into(),
            y_label: "settlement".into(),
            series,
        };
        draw(&chart, p)?;
    }
    Ok(0)
}

fn run_buckle(a: BuckleArgs) -> anyhow::Result<i32> {
    let b = buckle::resistance(a.ei, a.s, a.length, a.amplitude)?;
    println!("P: {:.1}", b.p);
    println!("euler_term: {:.1}", b.euler);
    println!("ballast_term: {:.1}", b.ballast);
    if let Some(s2) = a.s2 {
        let b2 = buckle::resistance(a.ei, s2, a.length, a.amplitude)?;
        println!("P2: {:.1}", b2.p);
        println!(
            "improvement_percent: {:.2}",
            100.0 * buckle::improvement(b.p, b2.p)
        );
    }
    Ok(0)
}

fn run_stiffness(a: StiffnessArgs) -> anyhow::Result<i32> {
    let inp = stiffness::Inputs {
        e: a.e,
        nu: a.nu,
        p: a.p,
        r: a.r,
        angle_deg: a.angle_deg,
    };
    let (printed, stated) = stiffness::table_3_2(&inp)?;
    for (tag, e) in [("table", printed), ("eq", stated)] {
        println!("{tag}_compliance_a: {:.6e}", e.a);
        println!("{tag}_cone_angle_rad: {:.6}", e.lambda);
        println!("{tag}_hertz_secant: {:.1}", e.hertz.secant);
        println!("{tag}_hertz_tangent: {:.1}", e.hertz.tangent);
        println!("{tag}_cone_secant: {:.1}", e.cone.secant);
        println!("{tag}_cone_tangent: {:.1}", e.cone.tangent);
    }
    Ok(0)
}

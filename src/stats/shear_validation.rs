//! The direct shear validation of §3.2.3 summarised the way the thesis compares its DEM with the
//! laboratory: the peaks grouped by normal stress (mean, Student-t 95% interval, τ/σ), the
//! Mohr–Coulomb envelopes against the plate's and against the total normal stress, and the
//! F-test of the friction angle against the laboratory's and the thesis DEM's envelopes, whose
//! published sums (§3.2.1, Table 3.6) are the constants below.
//!
//! The thesis's own test (Table 3.6) asks whether the two lines coincide; that needs the
//! laboratory's mean σ and τ, which the thesis does not print. Its sums do fix the laboratory
//! line's slope and Sxx, so the test of equal slopes ([`ftest::parallel`]) is what can be
//! computed.

use super::envelope::{self, Envelope};
use super::ftest::{self, FTest, LineSummary};
use super::{StatsError, ci};

/// Laboratory tests on the envelope (§3.2.1).
pub const LAB_TESTS: usize = 11;
/// The laboratory envelope's friction angle, degrees (§3.2.1, Fig. 3.11; printed rounded).
pub const LAB_PHI_DEG: f64 = 44.0;
/// Its coefficient of determination (§3.2.1).
pub const LAB_R2: f64 = 0.93;
/// Table 3.6, LAB: regression sum of squares (kPa², 1 df).
pub const LAB_SS_REGRESSION: f64 = 60664.4;
/// Table 3.6, LAB: residual sum of squares (kPa², 9 df).
pub const LAB_SS_RESIDUAL: f64 = 4881.622;
/// Table 3.6, DEM: regression sum of squares (kPa², 1 df).
pub const DEM_SS_REGRESSION: f64 = 79548.19;
/// Table 3.6, DEM: residual sum of squares (kPa², 16 df).
pub const DEM_SS_RESIDUAL: f64 = 50735.59;
/// Table 3.6, DEM: total sum of squares (kPa², 17 df).
pub const DEM_SS_TOTAL: f64 = 130283.8;
/// The thesis DEM's design: 6 replicates at each actual normal stress (kPa, §3.2.3).
pub const DEM_STRESSES_KPA: [f64; 3] = [158.0, 248.0, 317.0];
/// Replicates per stress of the thesis DEM.
pub const DEM_REPLICATES: usize = 6;
/// Table 3.6: the thesis's F* and p for coincident lines, DEM against LAB.
pub const TABLE_3_6_F: f64 = 1.618642;
/// Table 3.6's p-value.
pub const TABLE_3_6_P: f64 = 0.218255;

/// The laboratory envelope as a line summary: slope tan 44°, Sxx = SSR / slope².
pub fn lab_line() -> LineSummary {
    LineSummary {
        n: LAB_TESTS,
        slope: LAB_PHI_DEG.to_radians().tan(),
        sxx: LAB_SS_REGRESSION / LAB_PHI_DEG.to_radians().tan().powi(2),
        sse: LAB_SS_RESIDUAL,
    }
}

/// The thesis DEM envelope as a line summary: Sxx from its design (6 × 158, 248, 317 kPa), the
/// slope √(SSR / Sxx) (positive: τ rises with σ).
pub fn thesis_dem_line() -> LineSummary {
    let n = DEM_REPLICATES * DEM_STRESSES_KPA.len();
    let mean = DEM_STRESSES_KPA.iter().sum::<f64>() / DEM_STRESSES_KPA.len() as f64;
    let sxx = DEM_REPLICATES as f64
        * DEM_STRESSES_KPA
            .iter()
            .map(|s| (s - mean).powi(2))
            .sum::<f64>();
    LineSummary {
        n,
        slope: (DEM_SS_REGRESSION / sxx).sqrt(),
        sxx,
        sse: DEM_SS_RESIDUAL,
    }
}

/// One direct shear run read at its peak (kPa).
#[derive(Clone, Debug, PartialEq)]
pub struct RunPeak {
    /// The run's name (its folder).
    pub name: String,
    /// Mean plate normal stress while shearing.
    pub sigma_plate: f64,
    /// Total normal stress (plate plus ring uplift) at the peak.
    pub sigma_total: f64,
    /// Peak shear stress (the maximum when there is no peak).
    pub tau: f64,
    /// Shear displacement at the peak (or maximum), mm.
    pub at_mm: f64,
    /// The shear travel (the last row's displacement), mm.
    pub travel_mm: f64,
    /// Whether the maximum is followed by a drop.
    pub peak_found: bool,
    /// Ring uplift at the peak.
    pub uplift: f64,
    /// The ring's largest single contact's share of its x force at the peak, if known.
    pub share: Option<f64>,
}

/// The runs at one normal stress.
#[derive(Clone, Debug, PartialEq)]
pub struct StressGroup {
    /// Runs in the group.
    pub n: usize,
    /// Mean plate normal stress.
    pub sigma_plate: f64,
    /// Mean total normal stress.
    pub sigma_total: f64,
    /// Mean peak shear stress.
    pub tau_mean: f64,
    /// Student-t 95% half-width of the mean peak (None for one run).
    pub tau_half_width: Option<f64>,
    /// Mean of τ/σ_plate.
    pub ratio_plate: f64,
    /// Mean of τ/σ_total.
    pub ratio_total: f64,
    /// Mean ring uplift at the peak.
    pub uplift: f64,
    /// The largest share of one contact at the peak over the group's runs.
    pub share_max: Option<f64>,
    /// Runs whose curve has a peak.
    pub peaks_found: usize,
}

/// Groups runs by their plate stress: sorted, a new group starts more than 5% above the first
/// run of the current one (the pressure boundary holds each run within a fraction of that).
pub fn group_by_stress(runs: &[RunPeak]) -> Vec<StressGroup> {
    let mut sorted: Vec<&RunPeak> = runs.iter().collect();
    sorted.sort_by(|a, b| a.sigma_plate.total_cmp(&b.sigma_plate));
    let mut groups: Vec<Vec<&RunPeak>> = Vec::new();
    for r in sorted {
        match groups.last_mut() {
            Some(g) if r.sigma_plate <= 1.05 * g[0].sigma_plate => g.push(r),
            _ => groups.push(vec![r]),
        }
    }
    groups
        .into_iter()
        .map(|g| {
            let n = g.len();
            let mean = |f: &dyn Fn(&RunPeak) -> f64| g.iter().map(|r| f(r)).sum::<f64>() / n as f64;
            let taus: Vec<f64> = g.iter().map(|r| r.tau).collect();
            StressGroup {
                n,
                sigma_plate: mean(&|r| r.sigma_plate),
                sigma_total: mean(&|r| r.sigma_total),
                tau_mean: mean(&|r| r.tau),
                tau_half_width: ci::interval(&taus, 0.05).ok().map(|i| i.half_t),
                ratio_plate: mean(&|r| r.tau / r.sigma_plate),
                ratio_total: mean(&|r| r.tau / r.sigma_total),
                uplift: mean(&|r| r.uplift),
                share_max: g.iter().filter_map(|r| r.share).reduce(f64::max),
                peaks_found: g.iter().filter(|r| r.peak_found).count(),
            }
        })
        .collect()
}

/// The envelopes of one choice of normal stress and their tests against the references.
#[derive(Clone, Debug)]
pub struct EnvelopeComparison {
    /// With cohesion.
    pub with_cohesion: Envelope,
    /// Through the origin.
    pub no_cohesion: Envelope,
    /// The 95% interval of the friction angle with cohesion (degrees): the slope ± t(0.975,
    /// n − 2) · √(SSE / (n − 2) / Sxx), as angles.
    pub phi_interval_deg: (f64, f64),
    /// Equal friction angle as the laboratory's (cohesions free).
    pub vs_lab: FTest,
    /// Equal friction angle as the thesis DEM's.
    pub vs_thesis_dem: FTest,
}

/// The whole summary.
#[derive(Clone, Debug)]
pub struct Validation {
    /// By normal stress, lowest first.
    pub groups: Vec<StressGroup>,
    /// τ against the plate's stress (what the laboratory reads).
    pub plate: EnvelopeComparison,
    /// τ against plate plus ring uplift.
    pub total: EnvelopeComparison,
}

fn compare(sigma: &[f64], tau: &[f64]) -> Result<EnvelopeComparison, StatsError> {
    let with_cohesion = envelope::fit(sigma, tau, true)?;
    let no_cohesion = envelope::fit(sigma, tau, false)?;
    let own = LineSummary::of_points(sigma, tau)?;
    let df = (own.n - 2) as f64;
    let half = super::regression::t_quantile(0.975, df)? * (own.sse / df / own.sxx).sqrt();
    let angle = |t: f64| t.atan().to_degrees();
    Ok(EnvelopeComparison {
        phi_interval_deg: (angle(own.slope - half), angle(own.slope + half)),
        vs_lab: ftest::parallel(&[own.clone(), lab_line()])?,
        vs_thesis_dem: ftest::parallel(&[own, thesis_dem_line()])?,
        with_cohesion,
        no_cohesion,
    })
}

/// Groups, envelopes and tests of a set of runs (at least three, at two or more stresses).
pub fn validate(runs: &[RunPeak]) -> Result<Validation, StatsError> {
    let groups = group_by_stress(runs);
    if runs.len() < 3 || groups.len() < 2 {
        return Err(StatsError::Invalid(format!(
            "need at least 3 runs at 2 or more normal stresses; found {} run(s) at {} stress(es)",
            runs.len(),
            groups.len()
        )));
    }
    let tau: Vec<f64> = runs.iter().map(|r| r.tau).collect();
    let plate: Vec<f64> = runs.iter().map(|r| r.sigma_plate).collect();
    let total: Vec<f64> = runs.iter().map(|r| r.sigma_total).collect();
    Ok(Validation {
        groups,
        plate: compare(&plate, &tau)?,
        total: compare(&total, &tau)?,
    })
}

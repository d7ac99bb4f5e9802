//! Comparison of regression lines, §3.2.3 (Neter et al. 1974): the full model fits each data set
//! its own line, the reduced model one line to all; `F* = [(SSE(R) − SSE(F)) / (df(R) − df(F))]
//! ÷ [SSE(F) / df(F)]`, and the p-value is the upper tail of F(df(R) − df(F), df(F)) (the
//! spreadsheet's FDIST). Reproduces Table 3.6.

use super::regression::{Line, StatsError, invalid};
use statrs::distribution::{ContinuousCDF, FisherSnedecor};

/// The F-test result.
#[derive(Clone, Debug, PartialEq)]
pub struct FTest {
    /// F*.
    pub f: f64,
    /// p-value, P(F > F*).
    pub p: f64,
    /// Numerator degrees of freedom df(R) − df(F).
    pub df_num: f64,
    /// Denominator degrees of freedom df(F).
    pub df_den: f64,
}

/// F* and p from the sums of squares and degrees of freedom.
pub fn from_sums(
    sse_full: f64,
    df_full: f64,
    sse_reduced: f64,
    df_reduced: f64,
) -> Result<FTest, StatsError> {
    if !(df_reduced > df_full && df_full > 0.0) {
        return invalid(format!(
            "need df(R) > df(F) > 0; found df(F) = {df_full}, df(R) = {df_reduced}"
        ));
    }
    if !(sse_full > 0.0 && sse_reduced >= 0.0) {
        return invalid(format!(
            "need SSE(F) > 0 and SSE(R) ≥ 0; found {sse_full} and {sse_reduced}"
        ));
    }
    let df_num = df_reduced - df_full;
    let f = ((sse_reduced - sse_full) / df_num) / (sse_full / df_full);
    let dist = FisherSnedecor::new(df_num, df_full)
        .map_err(|e| StatsError::Invalid(format!("F distribution: {e}")))?;
    let p = if f <= 0.0 { 1.0 } else { dist.sf(f) };
    Ok(FTest {
        f,
        p,
        df_num,
        df_den: df_full,
    })
}

/// One row of Table 3.6: a data set's regression ANOVA.
#[derive(Clone, Debug, PartialEq)]
pub struct Anova {
    /// Regression sum of squares.
    pub ss_regression: f64,
    /// Residual (error) sum of squares.
    pub ss_residual: f64,
    /// Residual degrees of freedom.
    pub df_residual: usize,
    /// Total sum of squares.
    pub ss_total: f64,
    /// Total degrees of freedom (n − 1 with cohesion, n through the origin).
    pub df_total: usize,
}

/// The full comparison on raw data (one `(x, y)` set per group).
#[derive(Clone, Debug)]
pub struct LineComparison {
    /// Per group (full model).
    pub groups: Vec<Anova>,
    /// All data pooled (reduced model).
    pub combined: Anova,
    /// SSE(F) = Σ SSE of the groups.
    pub sse_full: f64,
    /// df(F).
    pub df_full: usize,
    /// The test.
    pub test: FTest,
}

fn anova(line: &Line, with_intercept: bool) -> Anova {
    let o = &line.ols;
    let (ss_total, df_total) = if with_intercept {
        (o.sst, o.n - 1)
    } else {
        (o.syy0, o.n)
    };
    Anova {
        ss_regression: ss_total - o.sse,
        ss_residual: o.sse,
        df_residual: o.df,
        ss_total,
        df_total,
    }
}

/// Compares the groups' lines (with intercept, or through the origin).
pub fn compare_lines(
    groups: &[(Vec<f64>, Vec<f64>)],
    with_intercept: bool,
) -> Result<LineComparison, StatsError> {
    if groups.len() < 2 {
        return invalid(format!("need at least 2 groups, found {}", groups.len()));
    }
    let fit = |x: &[f64], y: &[f64]| {
        if with_intercept {
            Line::fit(x, y)
        } else {
            Line::fit_origin(x, y)
        }
    };
    let mut rows = Vec::new();
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    for (x, y) in groups {
        rows.push(anova(&fit(x, y)?, with_intercept));
        xs.extend_from_slice(x);
        ys.extend_from_slice(y);
    }
    let combined = anova(&fit(&xs, &ys)?, with_intercept);
    let sse_full: f64 = rows.iter().map(|r| r.ss_residual).sum();
    let df_full: usize = rows.iter().map(|r| r.df_residual).sum();
    let test = from_sums(
        sse_full,
        df_full as f64,
        combined.ss_residual,
        combined.df_residual as f64,
    )?;
    Ok(LineComparison {
        groups: rows,
        combined,
        sse_full,
        df_full,
        test,
    })
}

/// A straight line with intercept known only by what a report prints: the number of points, the
/// slope, Sxx = Σ(x − x̄)² and the residual sum of squares (df n − 2). Enough for the test of
/// equal slopes ([`parallel`]); not for the test of coincident lines, which also needs x̄ and ȳ.
#[derive(Clone, Debug, PartialEq)]
pub struct LineSummary {
    /// Number of points.
    pub n: usize,
    /// Least-squares slope.
    pub slope: f64,
    /// Σ(x − x̄)².
    pub sxx: f64,
    /// Residual sum of squares.
    pub sse: f64,
}

impl LineSummary {
    /// The summary of the least-squares line through the points.
    pub fn of_points(x: &[f64], y: &[f64]) -> Result<Self, StatsError> {
        let line = Line::fit(x, y)?;
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        Ok(Self {
            n: x.len(),
            slope: line.slope,
            sxx: x.iter().map(|v| (v - mean).powi(2)).sum(),
            sse: line.ols.sse,
        })
    }

    /// From a regression ANOVA as printed (Table 3.6: regression and residual sums of squares)
    /// and the line's slope: the regression sum of squares is slope² · Sxx.
    pub fn from_anova(
        n: usize,
        slope: f64,
        ss_regression: f64,
        ss_residual: f64,
    ) -> Result<Self, StatsError> {
        if n < 3 || slope == 0.0 || ss_regression <= 0.0 || ss_residual < 0.0 {
            return invalid(format!(
                "need n ≥ 3, a non-zero slope and SSR > 0, SSE ≥ 0; found n = {n}, slope = \
                 {slope}, SSR = {ss_regression}, SSE = {ss_residual}"
            ));
        }
        Ok(Self {
            n,
            slope,
            sxx: ss_regression / (slope * slope),
            sse: ss_residual,
        })
    }
}

/// The test of parallel lines (Neter et al. 1974, the comparison of §3.2.3 restricted to the
/// slopes): the full model fits each group its own line, the reduced model one common slope
/// with each group's own intercept. SSE(F) = Σ SSEᵢ on Σ(nᵢ − 2) df; SSE(R) = SSE(F) +
/// Σ Sxxᵢ bᵢ² − (Σ Sxxᵢ bᵢ)² / Σ Sxxᵢ on one more df per extra group. For Mohr–Coulomb
/// envelopes it asks whether the friction angles differ, whatever the cohesions.
pub fn parallel(groups: &[LineSummary]) -> Result<FTest, StatsError> {
    if groups.len() < 2 {
        return invalid(format!("need at least 2 lines, found {}", groups.len()));
    }
    if let Some(g) = groups.iter().find(|g| g.n < 3 || g.sxx <= 0.0) {
        return invalid(format!(
            "each line needs n ≥ 3 and Sxx > 0; found n = {}, Sxx = {}",
            g.n, g.sxx
        ));
    }
    let sse_full: f64 = groups.iter().map(|g| g.sse).sum();
    let df_full: usize = groups.iter().map(|g| g.n - 2).sum();
    let sxx: f64 = groups.iter().map(|g| g.sxx).sum();
    let sxy: f64 = groups.iter().map(|g| g.sxx * g.slope).sum();
    let sbb: f64 = groups.iter().map(|g| g.sxx * g.slope * g.slope).sum();
    let sse_reduced = sse_full + (sbb - sxy * sxy / sxx).max(0.0);
    from_sums(
        sse_full,
        df_full as f64,
        sse_reduced,
        (df_full + groups.len() - 1) as f64,
    )
}

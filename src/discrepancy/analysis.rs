//! The method (docs/discrepancy.md): baseline residuals and their tests, each candidate fitted
//! by a bounded search over real runs with a surrogate between them, cross-validated on
//! held-out conditions, the cause named only when its gain is significant, and the gain
//! measured on the held-out conditions by real runs at the parameters fitted without them.

use super::candidates::{Candidate, DeckFacts, Param};
use super::fit::{self, Surrogate, Target, Test};
use super::runs::{Model, Prediction, Request};
use super::study::Study;
use serde::Serialize;

/// Significance level of every decision.
pub const ALPHA: f64 = 0.05;

/// A fitted parameter with its 95% interval.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ParamValue {
    /// Its name.
    pub name: String,
    /// The fitted value.
    pub value: f64,
    /// Lower end of the 95% interval (profile of the fit's objective).
    pub low: f64,
    /// Upper end.
    pub high: f64,
}

/// One candidate's result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Ranked {
    /// The candidate's name.
    pub candidate: String,
    /// False when this build's engine lacks the mechanism (then nothing else is filled).
    pub available: bool,
    /// The parameters fitted on every condition.
    pub parameters: Vec<ParamValue>,
    /// RMS error on the held-out conditions, each predicted by a real run at the parameters
    /// fitted without it.
    pub heldout_rmse: f64,
    /// The held-out RMSE times √(G/(G−k)) (G conditions, k fitted parameters): the ranking.
    pub score: f64,
    /// The fit's improvement over the baseline on all conditions.
    pub improvement: Option<Test>,
    /// Weighted sum of squares of the real runs at the fitted parameters.
    pub sse: f64,
    /// Largest |real − surrogate| at the fitted parameters (before that run joined the
    /// surrogate), in response units.
    pub surrogate_error: f64,
    /// The predictions at the fitted parameters, by condition.
    #[serde(skip)]
    pub fitted: Vec<Prediction>,
    /// The held-out predictions, by condition (None: not held out).
    #[serde(skip)]
    pub heldout: Vec<Option<f64>>,
    /// Why the candidate has no result (empty when it has one).
    pub note: String,
    /// Where runs failed on the search grid and how the bounds were narrowed to the box of
    /// grid points whose runs all succeeded (empty when none failed).
    pub bounds_note: String,
}

impl Ranked {
    /// A candidate without a result: not in the engine (`available` false), or failed.
    fn unavailable(c: Candidate, available: bool) -> Ranked {
        Ranked {
            candidate: c.name().into(),
            available,
            parameters: Vec::new(),
            heldout_rmse: f64::NAN,
            score: f64::INFINITY,
            improvement: None,
            sse: f64::NAN,
            surrogate_error: f64::NAN,
            fitted: Vec::new(),
            heldout: Vec::new(),
            note: String::new(),
            bounds_note: String::new(),
        }
    }
}

/// One condition in the verdict.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ConditionRow {
    /// `var = value, ...`.
    pub condition: String,
    /// Measured mean.
    pub measured: f64,
    /// Standard deviation of the measured mean (None: not known).
    pub measured_sd: Option<f64>,
    /// Baseline mean prediction.
    pub baseline: f64,
    /// Its replicates' standard deviation of the mean.
    pub baseline_sd: f64,
    /// measured − baseline.
    pub residual: f64,
    /// The named cause's prediction at its parameters fitted on every condition.
    pub extended: Option<f64>,
    /// Whether the condition is held out (a given split) — with leave-one-out, all are in turn.
    pub held_out: bool,
}

/// What the analysis found (written as `verdict.json`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Verdict {
    /// The response compared.
    pub response: String,
    /// Whether the baseline disagrees with the measurements (at 5%).
    pub discrepancy: bool,
    /// The p-value of that decision.
    pub p_value: f64,
    /// `none`, or the candidate named as the cause.
    pub cause: String,
    /// The cause's first parameter.
    pub parameter: Option<ParamValue>,
    /// Every parameter of the cause.
    pub parameters: Vec<ParamValue>,
    /// RMS error of the baseline on the held-out conditions.
    pub baseline_heldout_rmse: f64,
    /// RMS error of the extended model on the held-out conditions (the baseline's when the
    /// cause is `none`).
    pub extended_heldout_rmse: f64,
    /// 1 − extended / baseline.
    pub gain: f64,
    /// Every candidate, best first (unavailable ones last).
    pub ranking: Vec<Ranked>,
    /// The residual tests (bias and trends against each numeric condition variable).
    pub tests: Vec<Test>,
    /// How the held-out conditions were chosen.
    pub validation: String,
    /// The conditions.
    pub conditions: Vec<ConditionRow>,
    /// Runs started by this analysis (not counting runs read back from the folder).
    pub runs_started: usize,
}

/// The measured means and the variances of those means: from the `sd` column when every row
/// of a condition has one (var = mean sd² / rows), else from the scatter of repeated rows
/// pooled over conditions, else unknown.
pub fn targets(study: &Study) -> Vec<Target> {
    let mut ss = 0.0;
    let mut df = 0usize;
    for c in &study.conditions {
        if c.measured.len() >= 2 {
            let m = c.measured.iter().sum::<f64>() / c.measured.len() as f64;
            ss += c.measured.iter().map(|v| (v - m).powi(2)).sum::<f64>();
            df += c.measured.len() - 1;
        }
    }
    let pooled = (df > 0).then(|| ss / df as f64);
    study
        .conditions
        .iter()
        .map(|c| {
            let n = c.measured.len() as f64;
            let measured = c.measured.iter().sum::<f64>() / n;
            let measured_var = if c.sd.len() == c.measured.len() {
                Some(c.sd.iter().map(|s| s * s).sum::<f64>() / n / n)
            } else {
                pooled.map(|p| p / n)
            };
            Target {
                measured,
                measured_var,
            }
        })
        .collect()
}

/// The search plan of a candidate: the two-parameter grid and the refinement rounds (the
/// one-parameter grid is the study's `grid`).
const GRID_2D: [usize; 2] = [6, 4];
const REFINE: usize = 3;

struct Fitter<'a> {
    model: &'a mut dyn Model,
    targets: &'a [Target],
    base: &'a [Prediction],
    g: usize,
    grid_1d: usize,
}

/// The fit's objective on the surrogates: the weighted sum of squares over `rows`.
fn objective<'s>(
    targets: &'s [Target],
    sur: &'s [Surrogate],
    pv: &'s [f64],
    rows: &'s [usize],
) -> impl Fn(&[f64]) -> f64 + 's {
    move |u: &[f64]| {
        let preds: Vec<f64> = (0..sur.len())
            .map(|i| {
                if rows.contains(&i) {
                    sur[i].eval(u)
                } else {
                    0.0
                }
            })
            .collect();
        fit::weighted_sse(targets, &preds, pv, rows)
    }
}

/// Real runs of one candidate: (unit coordinates, prediction per condition).
type Runs = Vec<(Vec<f64>, Vec<Prediction>)>;

impl Fitter<'_> {
    fn values(params: &[Param], u: &[f64]) -> Vec<f64> {
        params.iter().zip(u).map(|(p, u)| p.axis.at(*u)).collect()
    }

    fn run_at(
        &mut self,
        c: Candidate,
        params: &[Param],
        u: &[f64],
        rows: &[usize],
    ) -> anyhow::Result<Vec<Prediction>> {
        let v = Self::values(params, u);
        let reqs: Vec<Request> = rows
            .iter()
            .map(|&i| Request {
                condition: i,
                candidate: Some((c, v.clone())),
            })
            .collect();
        self.model.predict(&reqs)
    }

    /// Real runs at every condition for each of `points` (unit coordinates), in one batch,
    /// appended to `runs`.
    fn run_points(
        &mut self,
        c: Candidate,
        params: &[Param],
        points: Vec<Vec<f64>>,
        runs: &mut Runs,
    ) -> anyhow::Result<()> {
        let g = self.g;
        let reqs: Vec<Request> = points
            .iter()
            .flat_map(|u| {
                let v = Self::values(params, u);
                (0..g).map(move |i| Request {
                    condition: i,
                    candidate: Some((c, v.clone())),
                })
            })
            .collect();
        if reqs.is_empty() {
            return Ok(());
        }
        let preds = self.model.predict(&reqs)?;
        for (k, u) in points.into_iter().enumerate() {
            runs.push((u, preds[k * g..(k + 1) * g].to_vec()));
        }
        Ok(())
    }

    fn surrogates(runs: &Runs, g: usize) -> Option<Vec<Surrogate>> {
        (0..g)
            .map(|i| {
                let pts: Vec<(Vec<f64>, f64)> = runs
                    .iter()
                    .filter(|(_, p)| p.len() == g)
                    .map(|(u, p)| (u.clone(), p[i].mean))
                    .collect();
                Surrogate::new(&pts)
            })
            .collect()
    }

    /// The prediction variance used in weights: the mean replicate variance of the runs.
    fn pred_var(runs: &Runs, g: usize) -> Vec<f64> {
        (0..g)
            .map(|i| {
                let v: Vec<f64> = runs
                    .iter()
                    .filter(|(_, p)| p.len() == g)
                    .map(|(_, p)| p[i].var_of_mean)
                    .collect();
                if v.is_empty() {
                    0.0
                } else {
                    v.iter().sum::<f64>() / v.len() as f64
                }
            })
            .collect()
    }

    /// Real runs at every condition for each grid point of `sizes` (points per axis, unit
    /// coordinates i/(n−1)), in one batch. Where a point's runs fail (a run that stops, e.g.
    /// unstable at that parameter value), the search is narrowed to the largest box of grid
    /// points whose runs all succeeded, at least 3 per axis: `params` get the box's bounds and
    /// the runs its coordinates. Returns the runs and a note of what failed (empty if none).
    fn grid_runs(
        &mut self,
        c: Candidate,
        params: &mut [Param],
        sizes: &[usize],
    ) -> anyhow::Result<(Runs, String)> {
        let g = self.g;
        let points: Vec<Vec<usize>> = if sizes.len() == 1 {
            (0..sizes[0]).map(|i| vec![i]).collect()
        } else {
            (0..sizes[0])
                .flat_map(|i| (0..sizes[1]).map(move |j| vec![i, j]))
                .collect()
        };
        let unit = |idx: &[usize], lo: &[usize], hi: &[usize]| -> Vec<f64> {
            (0..idx.len())
                .map(|k| (idx[k] - lo[k]) as f64 / (hi[k] - lo[k]) as f64)
                .collect()
        };
        let full_lo = vec![0; sizes.len()];
        let full_hi: Vec<usize> = sizes.iter().map(|n| n - 1).collect();
        let reqs: Vec<Request> = points
            .iter()
            .flat_map(|idx| {
                let v = Self::values(params, &unit(idx, &full_lo, &full_hi));
                (0..g).map(move |i| Request {
                    condition: i,
                    candidate: Some((c, v.clone())),
                })
            })
            .collect();
        let preds = self.model.predict_each(&reqs)?;
        let mut good: Vec<Option<Vec<Prediction>>> = Vec::new();
        let mut failures: Vec<(Vec<f64>, String)> = Vec::new();
        for (k, idx) in points.iter().enumerate() {
            let row = &preds[k * g..(k + 1) * g];
            match row.iter().find_map(|p| p.as_ref().err()) {
                None => good.push(Some(row.iter().flatten().cloned().collect())),
                Some(e) => {
                    good.push(None);
                    let at = Self::values(params, &unit(idx, &full_lo, &full_hi));
                    failures.push((at, e.clone()));
                }
            }
        }
        if failures.is_empty() {
            let runs = points
                .iter()
                .zip(good)
                .map(|(idx, p)| (unit(idx, &full_lo, &full_hi), p.unwrap_or_default()))
                .collect();
            return Ok((runs, String::new()));
        }
        let names: Vec<&str> = params.iter().map(|p| p.name).collect();
        let first = format!(
            "{} = {:?}: {}",
            names.join(", "),
            failures[0].0,
            failures[0].1.lines().next().unwrap_or("")
        );
        let ok_at = |idx: &[usize]| {
            points
                .iter()
                .position(|x| x == idx)
                .is_some_and(|k| good[k].is_some())
        };
        let Some((lo, hi)) = fit::largest_box(sizes, 3, &ok_at) else {
            anyhow::bail!(
                "runs failed at {} of {} grid points, leaving no box of 3 good points per axis; first at {first}",
                failures.len(),
                points.len()
            );
        };
        let old: Vec<Param> = params.to_vec();
        for (k, p) in params.iter_mut().enumerate() {
            p.axis = fit::Axis {
                lo: old[k].axis.at(lo[k] as f64 / full_hi[k] as f64),
                hi: old[k].axis.at(hi[k] as f64 / full_hi[k] as f64),
                log: old[k].axis.log,
            };
        }
        let runs = points
            .iter()
            .zip(good)
            .filter(|(idx, _)| (0..idx.len()).all(|k| lo[k] <= idx[k] && idx[k] <= hi[k]))
            .map(|(idx, p)| (unit(idx, &lo, &hi), p.unwrap_or_default()))
            .collect();
        let bounds: Vec<String> = params
            .iter()
            .map(|p| format!("{} {:.4e} to {:.4e}", p.name, p.axis.lo, p.axis.hi))
            .collect();
        Ok((
            runs,
            format!(
                "runs failed at {} of {} grid points (first at {first}); the search was narrowed to {}",
                failures.len(),
                points.len(),
                bounds.join(", ")
            ),
        ))
    }

    /// Fits candidate `c` on every condition, then cross-validates it on `folds`.
    fn candidate(
        &mut self,
        c: Candidate,
        mut params: Vec<Param>,
        folds: &[Vec<usize>],
        known: bool,
    ) -> anyhow::Result<Ranked> {
        let g = self.g;
        let all: Vec<usize> = (0..g).collect();
        let dim = params.len();
        // The whole grid in one batch, so the pool keeps every core busy.
        let sizes: Vec<usize> = if dim == 1 {
            vec![self.grid_1d]
        } else {
            GRID_2D.to_vec()
        };
        let (mut runs, bounds_note) = self.grid_runs(c, &mut params, &sizes)?;
        // Refinement: a real run at the surrogate's optimum joins the surrogate, until the
        // optimum stops moving. With two parameters the thin-plate spline between grid points
        // a decade apart is coarse, so each round also runs the optimum's four neighbours at a
        // spacing that halves from round to round (a pattern search with real runs).
        let mut surrogate_error: f64 = 0.0;
        let mut best_u = vec![0.5; dim];
        let mut h: Vec<f64> = if dim == 2 {
            vec![0.5 / (GRID_2D[0] - 1) as f64, 0.5 / (GRID_2D[1] - 1) as f64]
        } else {
            vec![0.0]
        };
        for round in 0..=REFINE {
            let sur = Self::surrogates(&runs, g).ok_or_else(|| {
                anyhow::anyhow!("{}: too few distinct runs for a surrogate", c.name())
            })?;
            let pv = Self::pred_var(&runs, g);
            let (u, _) = fit::minimise(dim, &objective(self.targets, &sur, &pv, &all));
            let mut new_points = vec![u.clone()];
            if dim == 2 {
                for k in 0..2 {
                    for sgn in [-1.0, 1.0] {
                        let mut v = u.clone();
                        v[k] = (v[k] + sgn * h[k]).clamp(0.0, 1.0);
                        new_points.push(v);
                    }
                }
                for x in &mut h {
                    *x *= 0.5;
                }
            }
            new_points.retain(|v| !runs.iter().any(|(x, _)| x == v));
            new_points.dedup();
            self.run_points(c, &params, new_points, &mut runs)?;
            let p = runs
                .iter()
                .find(|(x, _)| x == &u)
                .map(|r| r.1.clone())
                .unwrap_or_default();
            surrogate_error = (0..g)
                .map(|i| (p[i].mean - sur[i].eval(&u)).abs())
                .fold(0.0, f64::max);
            let moved = u
                .iter()
                .zip(&best_u)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            best_u = u;
            if round >= dim && moved < 1e-3 {
                break;
            }
        }
        let fitted = runs
            .iter()
            .find(|(x, _)| x == &best_u)
            .map(|r| r.1.clone())
            .unwrap_or_default();
        let pv_fit: Vec<f64> = fitted.iter().map(|p| p.var_of_mean).collect();
        let means: Vec<f64> = fitted.iter().map(|p| p.mean).collect();
        let sse = fit::weighted_sse(self.targets, &means, &pv_fit, &all);
        let base_means: Vec<f64> = self.base.iter().map(|p| p.mean).collect();
        let base_pv: Vec<f64> = self.base.iter().map(|p| p.var_of_mean).collect();
        let sse0 = fit::weighted_sse(self.targets, &base_means, &base_pv, &all);
        let improvement = fit::improvement_test(sse0, sse, g, dim, known);
        // The 95% interval of each parameter: the profile of the surrogate objective.
        let sur = Self::surrogates(&runs, g).ok_or_else(|| {
            anyhow::anyhow!("{}: too few distinct runs for a surrogate", c.name())
        })?;
        let pv = Self::pred_var(&runs, g);
        let obj = objective(self.targets, &sur, &pv, &all);
        let smin = obj(&best_u).min(sse);
        let thresh = if known {
            smin + fit::chi2_quantile(0.95, 1.0)
        } else {
            let df = g as f64 - dim as f64;
            smin * (1.0 + fit::f_quantile(0.95, 1.0, df.max(1.0)) / df.max(1.0))
        };
        let mut parameters = Vec::new();
        for (k, p) in params.iter().enumerate() {
            let profile = |t: f64| -> f64 {
                if dim == 1 {
                    obj(&[t])
                } else {
                    // Profile: the objective minimised over the other parameter.
                    let other = 1 - k;
                    fit::minimise(1, &|w: &[f64]| {
                        let mut u = vec![0.0; 2];
                        u[k] = t;
                        u[other] = w[0];
                        obj(&u)
                    })
                    .1
                }
            };
            // Walk out in steps of 1/400 of the axis, then bisect the crossing.
            let at = best_u[k];
            let edge = |dir: f64| -> f64 {
                let step = 1.0 / 400.0;
                let (mut inside, mut t) = (at, at);
                loop {
                    let next = (t + dir * step).clamp(0.0, 1.0);
                    if next == t {
                        return t;
                    }
                    if profile(next) > thresh {
                        let (mut a, mut b) = (inside, next);
                        for _ in 0..30 {
                            let m = 0.5 * (a + b);
                            if profile(m) > thresh {
                                b = m;
                            } else {
                                a = m;
                            }
                        }
                        return a;
                    }
                    inside = next;
                    t = next;
                }
            };
            let (lo, hi) = (edge(-1.0), edge(1.0));
            parameters.push(ParamValue {
                name: p.name.to_string(),
                value: p.axis.at(at),
                low: p.axis.at(lo),
                high: p.axis.at(hi),
            });
        }
        // Cross-validation: fit without the fold on the surrogate, predict the fold by real
        // runs there.
        let mut heldout: Vec<Option<f64>> = vec![None; g];
        for fold in folds {
            let train: Vec<usize> = all.iter().copied().filter(|i| !fold.contains(i)).collect();
            let (u, _) = fit::minimise(dim, &objective(self.targets, &sur, &pv, &train));
            let p = self.run_at(c, &params, &u, fold)?;
            for (i, pr) in fold.iter().zip(p) {
                heldout[*i] = Some(pr.mean);
            }
        }
        let rows: Vec<usize> = (0..g).filter(|&i| heldout[i].is_some()).collect();
        let hp: Vec<f64> = heldout.iter().map(|h| h.unwrap_or(f64::NAN)).collect();
        let heldout_rmse = fit::rmse(self.targets, &hp, &rows);
        let score = if g > dim {
            heldout_rmse * (g as f64 / (g - dim) as f64).sqrt()
        } else {
            f64::INFINITY
        };
        Ok(Ranked {
            candidate: c.name().into(),
            available: true,
            parameters,
            heldout_rmse,
            score,
            improvement: Some(improvement),
            sse,
            surrogate_error,
            fitted,
            heldout,
            note: String::new(),
            bounds_note,
        })
    }
}

/// Runs the analysis of `study` with predictions from `model`. `facts` are the deck's (for the
/// candidates' default bounds).
pub fn analyse(study: &Study, facts: &DeckFacts, model: &mut dyn Model) -> anyhow::Result<Verdict> {
    let g = study.conditions.len();
    let targets = targets(study);
    let known = targets.iter().all(|t| t.measured_var.is_some());
    // 1. Baseline.
    let reqs: Vec<Request> = (0..g)
        .map(|i| Request {
            condition: i,
            candidate: None,
        })
        .collect();
    let base = model.predict(&reqs)?;
    let resid: Vec<f64> = (0..g).map(|i| targets[i].measured - base[i].mean).collect();
    let var: Vec<f64> = (0..g)
        .map(|i| targets[i].measured_var.unwrap_or(0.0) + base[i].var_of_mean)
        .collect();
    let known = known && var.iter().all(|v| *v > 0.0);
    // 2. Is anything wrong?
    let mut tests = vec![fit::residual_test(&resid, known.then_some(var.as_slice()))];
    let w: Vec<f64> = if known {
        var.iter().map(|v| 1.0 / v).collect()
    } else {
        vec![1.0; g]
    };
    for v in &study.variables {
        let x: Option<Vec<f64>> = study.conditions.iter().map(|c| c.number(v)).collect();
        if let Some(x) = x {
            tests.extend(fit::trend_tests(v, &x, &resid, &w));
        }
    }
    // With known variances the χ² test sees bias and trend alike; otherwise the bias test and
    // the trend tests are one family (Bonferroni).
    let p_value = if known {
        tests[0].p_value
    } else {
        let m = tests.len() as f64;
        tests
            .iter()
            .map(|t| t.p_value)
            .filter(|p| p.is_finite())
            .fold(1.0, f64::min)
            * m
    }
    .min(1.0);
    let discrepancy = p_value < ALPHA;
    // 3–4. Candidates, cross-validated.
    let (folds, validation): (Vec<Vec<usize>>, String) = if study.held_out.is_empty() {
        (
            (0..g).map(|i| vec![i]).collect(),
            format!("leave one condition out ({g} folds)"),
        )
    } else {
        (
            vec![study.held_out.clone()],
            format!(
                "held out: {}",
                study
                    .held_out
                    .iter()
                    .map(|&i| study.conditions[i].label())
                    .collect::<Vec<_>>()
                    .join("; ")
            ),
        )
    };
    let held_rows: Vec<usize> = folds.iter().flatten().copied().collect();
    let base_means: Vec<f64> = base.iter().map(|p| p.mean).collect();
    let baseline_heldout_rmse = fit::rmse(&targets, &base_means, &held_rows);
    let mut ranking = Vec::new();
    for &c in &study.candidates {
        if !c.available() {
            ranking.push(Ranked {
                note: "not in this build's engine".into(),
                ..Ranked::unavailable(c, false)
            });
            continue;
        }
        let mut params = c.params(facts);
        if let Some((_, lo, hi)) = study.bounds.iter().find(|b| b.0 == c) {
            params[0].axis.lo = *lo;
            params[0].axis.hi = *hi;
        }
        let mut f = Fitter {
            model: &mut *model,
            targets: &targets,
            base: &base,
            g,
            grid_1d: study.grid,
        };
        // A candidate whose runs fail (a mechanism the deck's time step cannot carry, say) is
        // reported with the reason and left out of the ranking; the others go on.
        match f.candidate(c, params, &folds, known) {
            Ok(r) => ranking.push(r),
            Err(e) => ranking.push(Ranked {
                note: format!("failed: {e:#}"),
                ..Ranked::unavailable(c, true)
            }),
        }
    }
    ranking.sort_by(|a, b| {
        b.available
            .cmp(&a.available)
            .then(a.score.total_cmp(&b.score))
    });
    // 4. Name the cause: the best score, better than the baseline on held-out conditions, and a
    // significant improvement of the fit.
    let best = ranking.first().filter(|r| {
        discrepancy
            && r.available
            && r.note.is_empty()
            && r.heldout_rmse < baseline_heldout_rmse
            && r.improvement.as_ref().is_some_and(|t| t.p_value < ALPHA)
    });
    let (cause, parameters, extended_heldout_rmse, extended) = match best {
        Some(r) => {
            let hp: Vec<f64> = r.heldout.iter().map(|h| h.unwrap_or(f64::NAN)).collect();
            (
                r.candidate.clone(),
                r.parameters.clone(),
                fit::rmse(&targets, &hp, &held_rows),
                Some(r.fitted.iter().map(|p| p.mean).collect::<Vec<f64>>()),
            )
        }
        None => ("none".to_string(), Vec::new(), baseline_heldout_rmse, None),
    };
    let gain = 1.0 - extended_heldout_rmse / baseline_heldout_rmse;
    let conditions = (0..g)
        .map(|i| ConditionRow {
            condition: study.conditions[i].label(),
            measured: targets[i].measured,
            measured_sd: targets[i].measured_var.map(f64::sqrt),
            baseline: base[i].mean,
            baseline_sd: base[i].var_of_mean.sqrt(),
            residual: resid[i],
            extended: extended.as_ref().map(|e| e[i]),
            held_out: study.held_out.contains(&i),
        })
        .collect();
    Ok(Verdict {
        response: study.response.clone(),
        discrepancy,
        p_value,
        cause,
        parameter: parameters.first().cloned(),
        parameters,
        baseline_heldout_rmse,
        extended_heldout_rmse,
        gain: if gain.is_finite() { gain } else { 0.0 },
        ranking,
        tests,
        validation,
        conditions,
        runs_started: model.runs_started(),
    })
}

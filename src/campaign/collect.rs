//! `campaign.csv`, `summary.csv` and `plots/` of a campaign output folder, from its members'
//! folders only (the same files after a local pool or a Slurm array).

use super::Plan;
use super::member;
use crate::stats::ci;
use crate::stats::plot::{Chart, Series, Style};
use std::path::Path;

/// One row of campaign.csv.
#[derive(Clone, Debug)]
pub struct Row {
    /// Member id.
    pub id: String,
    /// Parameter set index.
    pub set: usize,
    /// `done`, `failed` or `pending` (no record yet).
    pub status: String,
    /// Each response, in plan order (None: not done, or the extractor's error in `message`).
    pub values: Vec<Option<f64>>,
    /// Failure message, or the response errors of a done member.
    pub message: String,
    /// The member's record, if any.
    pub record: Option<member::Record>,
}

/// What collect found.
#[derive(Debug, Default)]
pub struct Collected {
    /// Every member's row.
    pub rows: Vec<Row>,
    /// Members done, failed, pending.
    pub counts: (usize, usize, usize),
}

fn num(v: f64) -> String {
    format!("{v}")
}

/// Reads every member of `out`, writes `campaign.csv`, `summary.csv` and the plots.
pub fn collect(out: &Path) -> anyhow::Result<Collected> {
    let plan = Plan::read(out)?;
    let mut c = Collected::default();
    for m in &plan.members {
        let responses = plan.member_responses(m)?;
        let dir = out.join(&m.id);
        let record = member::read_record(&dir);
        let status = record
            .as_ref()
            .map_or("pending".to_string(), |r| r.status.clone());
        let mut values = Vec::new();
        let mut message = record.as_ref().map_or(String::new(), |r| r.message.clone());
        if status == "done" {
            let mut errs = Vec::new();
            for (name, r) in &responses {
                match r.extract(&dir) {
                    Ok(v) => values.push(Some(v)),
                    Err(e) => {
                        values.push(None);
                        errs.push(format!("{name}: {e}"));
                    }
                }
            }
            message = errs.join("; ");
            c.counts.0 += 1;
        } else {
            values = vec![None; plan.responses.len()];
            if status == "failed" {
                c.counts.1 += 1;
            } else {
                c.counts.2 += 1;
            }
        }
        c.rows.push(Row {
            id: m.id.clone(),
            set: m.set,
            status,
            values,
            message,
            record,
        });
    }
    write_campaign_csv(&plan, out, &c.rows)?;
    let summary = summarise(&plan, &c.rows)?;
    write_summary_csv(&plan, out, &summary)?;
    plots(&plan, out, &summary)?;
    Ok(c)
}

fn write_campaign_csv(plan: &Plan, out: &Path, rows: &[Row]) -> anyhow::Result<()> {
    let mut w = csv::Writer::from_path(out.join("campaign.csv"))?;
    let mut h = vec!["member".to_string(), "set".into(), "replicate".into()];
    h.extend(plan.params.iter().cloned());
    h.push("seed".into());
    h.extend(plan.responses.iter().map(|r| r.name.clone()));
    h.extend(["wall_s", "state_hash", "status", "message"].map(String::from));
    w.write_record(&h)?;
    for (m, r) in plan.members.iter().zip(rows) {
        let mut rec = vec![m.id.clone(), m.set.to_string(), m.replicate.to_string()];
        rec.extend(m.values.iter().cloned());
        rec.push(m.seed.to_string());
        rec.extend(r.values.iter().map(|v| v.map_or(String::new(), num)));
        let (wall, hash) = r
            .record
            .as_ref()
            .map_or((String::new(), String::new()), |x| {
                (format!("{:.3}", x.wall_s), x.state_hash.clone())
            });
        rec.extend([wall, hash, r.status.clone(), r.message.clone()]);
        w.write_record(&rec)?;
    }
    w.flush()?;
    Ok(())
}

/// One response over a set's replicates: (n, mean, sd, Student-t 95% half-width).
type Stat = (usize, Option<f64>, Option<f64>, Option<f64>);

/// Per parameter set and response: the replicates' values and their interval.
struct SetSummary {
    set: usize,
    values: Vec<String>,
    per_response: Vec<Stat>,
}

fn summarise(plan: &Plan, rows: &[Row]) -> anyhow::Result<Vec<SetSummary>> {
    let nsets = plan.members.iter().map(|m| m.set + 1).max().unwrap_or(0);
    let mut out = Vec::new();
    for s in 0..nsets {
        let Some(first) = plan.members.iter().find(|m| m.set == s) else {
            continue;
        };
        let mut per = Vec::new();
        for k in 0..plan.responses.len() {
            let v: Vec<f64> = rows
                .iter()
                .filter(|r| r.set == s)
                .filter_map(|r| r.values[k])
                .collect();
            let entry = match v.len() {
                0 => (0, None, None, None),
                1 => (1, Some(v[0]), None, None),
                n => {
                    let i = ci::interval(&v, 0.05)?;
                    (n, Some(i.mean), Some(i.sd), Some(i.half_t))
                }
            };
            per.push(entry);
        }
        out.push(SetSummary {
            set: s,
            values: first.values.clone(),
            per_response: per,
        });
    }
    Ok(out)
}

fn write_summary_csv(plan: &Plan, out: &Path, sum: &[SetSummary]) -> anyhow::Result<()> {
    let mut w = csv::Writer::from_path(out.join("summary.csv"))?;
    let mut h = vec!["set".to_string()];
    h.extend(plan.params.iter().cloned());
    for r in &plan.responses {
        for suffix in ["n", "mean", "sd", "ci95_low", "ci95_high"] {
            h.push(format!("{}_{suffix}", r.name));
        }
    }
    w.write_record(&h)?;
    let o = |v: Option<f64>| v.map_or(String::new(), num);
    for s in sum {
        let mut rec = vec![s.set.to_string()];
        rec.extend(s.values.iter().cloned());
        for &(n, mean, sd, half) in &s.per_response {
            let lo = mean.zip(half).map(|(m, h)| m - h);
            let hi = mean.zip(half).map(|(m, h)| m + h);
            rec.extend([n.to_string(), o(mean), o(sd), o(lo), o(hi)]);
        }
        w.write_record(&rec)?;
    }
    w.flush()?;
    Ok(())
}

/// `plots/<response>_vs_<parameter>.png` for each response and each swept numeric parameter:
/// the mean and the Student-t 95% bounds against the parameter, one group of lines per value
/// of the other swept parameters.
fn plots(plan: &Plan, out: &Path, sum: &[SetSummary]) -> anyhow::Result<()> {
    let dir = out.join("plots");
    for p in &plan.swept {
        let pi = plan.params.iter().position(|x| x == p).unwrap_or(0);
        let numeric = sum
            .iter()
            .all(|s| s.values[pi].trim().parse::<f64>().is_ok());
        if !numeric {
            continue;
        }
        for (k, r) in plan.responses.iter().enumerate() {
            // Group by the other swept parameters' values.
            let others: Vec<usize> = plan
                .swept
                .iter()
                .filter(|q| *q != p)
                .filter_map(|q| plan.params.iter().position(|x| x == q))
                .collect();
            let mut groups: Vec<(String, Vec<&SetSummary>)> = Vec::new();
            for s in sum {
                let key = others
                    .iter()
                    .map(|&i| format!("{}={}", plan.params[i], s.values[i]))
                    .collect::<Vec<_>>()
                    .join(", ");
                match groups.iter_mut().find(|g| g.0 == key) {
                    Some(g) => g.1.push(s),
                    None => groups.push((key, vec![s])),
                }
            }
            let mut series = Vec::new();
            for (key, g) in &groups {
                let mut pts: Vec<(f64, Option<f64>, Option<f64>)> = g
                    .iter()
                    .filter_map(|s| {
                        let x = s.values[pi].trim().parse::<f64>().ok()?;
                        let (_, mean, _, half) = s.per_response[k];
                        Some((x, mean, half))
                    })
                    .collect();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                let label = |what: &str| {
                    if key.is_empty() {
                        what.to_string()
                    } else {
                        format!("{what} ({key})")
                    }
                };
                let mean: Vec<(f64, f64)> =
                    pts.iter().filter_map(|&(x, m, _)| Some((x, m?))).collect();
                let band = |sign: f64| -> Vec<(f64, f64)> {
                    pts.iter()
                        .filter_map(|&(x, m, h)| Some((x, m? + sign * h?)))
                        .collect()
                };
                series.push(Series {
                    name: label("mean"),
                    points: mean,
                    style: Style::Points,
                });
                for (sign, what) in [(1.0, "t 95% upper"), (-1.0, "t 95% lower")] {
                    let b = band(sign);
                    if !b.is_empty() {
                        series.push(Series {
                            name: label(what),
                            points: b,
                            style: Style::Line,
                        });
                    }
                }
            }
            if series.iter().all(|s| s.points.is_empty()) {
                continue;
            }
            std::fs::create_dir_all(&dir)?;
            let chart = Chart {
                title: format!("{} against {p}", r.name),
                x_label: p.clone(),
                y_label: format!("{} ({})", r.name, r.spec),
                series,
            };
            chart
                .draw(&dir.join(format!("{}_vs_{p}.png", r.name)))
                .map_err(|e| anyhow::anyhow!("plot {}_vs_{p}: {e}", r.name))?;
        }
    }
    Ok(())
}

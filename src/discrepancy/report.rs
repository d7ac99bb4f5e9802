//! What a study leaves in its folder: `verdict.json`, `report.md`, `plots/*.png` and, when a
//! cause is named, the extended deck (`extended.deck.in`, the template with the mechanism at
//! its fitted parameters, and `extended.deck`, the same for the first condition, runnable as
//! it is).

use super::analysis::{Ranked, Verdict};
use super::candidates::{self, Candidate, DeckFacts};
use super::runs::DemModel;
use super::study::Study;
use crate::stats::plot::{Chart, Series, Style};
use std::fmt::Write as _;
use std::path::Path;

/// Writes every file of the verdict into `out`.
pub fn write(
    study: &Study,
    facts: &DeckFacts,
    v: &Verdict,
    model: &DemModel,
    out: &Path,
) -> anyhow::Result<()> {
    let json = serde_json::to_string_pretty(v)?;
    crate::io::restart::write_atomically(&out.join("verdict.json"), json.as_bytes())?;
    let plots = out.join("plots");
    std::fs::create_dir_all(&plots)?;
    let mut drawn = Vec::new();
    for (name, chart) in charts(study, v) {
        let p = plots.join(&name);
        chart.draw(&p).map_err(|e| anyhow::anyhow!(e))?;
        drawn.push(name);
    }
    let mut extended = None;
    if let Some(c) = Candidate::from_name(&v.cause) {
        let vals: Vec<f64> = v.parameters.iter().map(|p| p.value).collect();
        let deck = c.edit("extended.deck", &model.condition_deck(0)?, facts, &vals)?;
        let head = format!(
            "// bloks3d discrepancy: the study's deck with {} at its fitted parameters, at {}\n",
            c.name(),
            study.conditions[0].label()
        );
        std::fs::write(out.join("extended.deck"), format!("{head}{deck}"))?;
        if let Ok(t) = extended_template(study, facts, c, &vals) {
            std::fs::write(out.join("extended.deck.in"), t)?;
        }
        extended = Some(c);
    }
    std::fs::write(out.join("report.md"), markdown(study, v, &drawn, extended))?;
    Ok(())
}

/// The template with the candidate's edit: each `${name}` stands in for a number of the same
/// length while the deck is parsed, so the edit's spans fall on the template's own text.
pub fn extended_template(
    study: &Study,
    facts: &DeckFacts,
    c: Candidate,
    vals: &[f64],
) -> anyhow::Result<String> {
    let holes = crate::campaign::template::placeholders(&study.deck, &study.deck_text)?;
    let mut probe = study.deck_text.clone();
    for h in holes.iter().rev() {
        let n = h.range.len();
        probe.replace_range(h.range.clone(), &format!("1{}", "0".repeat(n - 1)));
    }
    let edits = c.edits("template", &probe, facts, vals)?;
    for (s, _) in &edits {
        if holes
            .iter()
            .any(|h| s.start < h.range.end && h.range.start < s.end.max(s.start + 1))
        {
            anyhow::bail!("the edit falls on a placeholder");
        }
    }
    Ok(candidates::apply(&study.deck_text, edits))
}

fn charts(study: &Study, v: &Verdict) -> Vec<(String, Chart)> {
    let mut out = Vec::new();
    let idx: Vec<f64> = (0..v.conditions.len()).map(|i| i as f64).collect();
    let mut pred = Chart {
        title: format!("{}: measured and predicted by condition", v.response),
        x_label: "condition (see report.md)".into(),
        y_label: v.response.clone(),
        series: vec![
            Series {
                name: "measured".into(),
                points: idx
                    .iter()
                    .zip(&v.conditions)
                    .map(|(x, c)| (*x, c.measured))
                    .collect(),
                style: Style::Points,
            },
            Series {
                name: "baseline".into(),
                points: idx
                    .iter()
                    .zip(&v.conditions)
                    .map(|(x, c)| (*x, c.baseline))
                    .collect(),
                style: Style::Line,
            },
            Series {
                name: "baseline ± 1.96 sd (replicates)".into(),
                points: idx
                    .iter()
                    .zip(&v.conditions)
                    .flat_map(|(x, c)| {
                        [
                            (*x, c.baseline - 1.96 * c.baseline_sd),
                            (*x, c.baseline + 1.96 * c.baseline_sd),
                        ]
                    })
                    .collect(),
                style: Style::Points,
            },
        ],
    };
    if v.conditions.iter().all(|c| c.extended.is_some()) {
        pred.series.push(Series {
            name: format!("extended ({})", v.cause),
            points: idx
                .iter()
                .zip(&v.conditions)
                .map(|(x, c)| (*x, c.extended.unwrap_or(f64::NAN)))
                .collect(),
            style: Style::Line,
        });
    }
    out.push(("predictions.png".to_string(), pred));
    for var in &study.variables {
        let x: Option<Vec<f64>> = study.conditions.iter().map(|c| c.number(var)).collect();
        let Some(x) = x else { continue };
        out.push((
            format!("residuals_vs_{var}.png"),
            Chart {
                title: format!("baseline residual (measured − predicted) against {var}"),
                x_label: var.clone(),
                y_label: format!("residual of {}", v.response),
                series: vec![
                    Series {
                        name: "residual".into(),
                        points: x
                            .iter()
                            .zip(&v.conditions)
                            .map(|(x, c)| (*x, c.residual))
                            .collect(),
                        style: Style::Points,
                    },
                    Series {
                        name: "zero".into(),
                        points: {
                            let lo = x.iter().copied().fold(f64::INFINITY, f64::min);
                            let hi = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                            vec![(lo, 0.0), (hi, 0.0)]
                        },
                        style: Style::Line,
                    },
                ],
            },
        ));
    }
    let avail: Vec<_> = v
        .ranking
        .iter()
        .filter(|r| r.available && r.note.is_empty())
        .collect();
    let mut bars = vec![Series {
        name: "baseline".into(),
        points: vec![(0.0, v.baseline_heldout_rmse)],
        style: Style::Points,
    }];
    for (i, r) in avail.iter().enumerate() {
        bars.push(Series {
            name: r.candidate.clone(),
            points: vec![(i as f64 + 1.0, r.heldout_rmse)],
            style: Style::Points,
        });
    }
    out.push((
        "candidates.png".to_string(),
        Chart {
            title: "held-out RMS error: baseline and each candidate".into(),
            x_label: "0 = baseline, then candidates in ranking order".into(),
            y_label: format!("held-out RMSE of {}", v.response),
            series: bars,
        },
    ));
    out
}

fn g(x: f64) -> String {
    if !x.is_finite() {
        return "–".into();
    }
    let a = x.abs();
    if a != 0.0 && !(1e-3..1e6).contains(&a) {
        format!("{x:.4e}")
    } else {
        format!("{x:.5}")
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string()
    }
}

fn markdown(study: &Study, v: &Verdict, plots: &[String], extended: Option<Candidate>) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Discrepancy study: {}\n", study.file.display());
    let _ = writeln!(
        s,
        "Deck `{}`, response `{}`, {} conditions × {} replicate(s); validation: {}. Runs started now: {}.\n",
        study.deck.display(),
        v.response,
        v.conditions.len(),
        study.replicates,
        v.validation,
        v.runs_started
    );
    let _ = writeln!(s, "## Verdict\n");
    let _ = writeln!(
        s,
        "- **Discrepancy**: {} (p = {}).",
        if v.discrepancy { "yes" } else { "no" },
        g(v.p_value)
    );
    match &v.parameter {
        Some(p) => {
            let _ = writeln!(
                s,
                "- **Cause**: `{}`, {} = {} (95% interval {} – {}).",
                v.cause,
                p.name,
                g(p.value),
                g(p.low),
                g(p.high)
            );
            for q in v.parameters.iter().skip(1) {
                let _ = writeln!(
                    s,
                    "  and {} = {} ({} – {}).",
                    q.name,
                    g(q.value),
                    g(q.low),
                    g(q.high)
                );
            }
        }
        None => {
            let _ = writeln!(
                s,
                "- **Cause**: none — {}.",
                if v.discrepancy {
                    "no candidate improves the fit significantly and predicts the held-out conditions better than the baseline"
                } else {
                    "the baseline agrees with the measurements within their uncertainty"
                }
            );
        }
    }
    let _ = writeln!(
        s,
        "- **Held-out RMS error**: baseline {}, extended {}; gain {:.1}%.",
        g(v.baseline_heldout_rmse),
        g(v.extended_heldout_rmse),
        100.0 * v.gain
    );
    if let Some(c) = extended {
        let what = match c.command() {
            Some(cmd) => format!("`{cmd}` switched on"),
            None => "the contact table re-fitted".to_string(),
        };
        let _ = writeln!(
            s,
            "- **Extended deck**: `extended.deck` (at {}) and `extended.deck.in` (the template), with {what}.",
            study.conditions[0].label(),
        );
    }
    let _ = writeln!(s, "\n## Conditions\n");
    let _ = writeln!(
        s,
        "| condition | measured | sd | baseline | sd (replicates) | residual | extended |\n|---|---|---|---|---|---|---|"
    );
    for c in &v.conditions {
        let _ = writeln!(
            s,
            "| {}{} | {} | {} | {} | {} | {} | {} |",
            c.condition,
            if c.held_out { " (held out)" } else { "" },
            g(c.measured),
            c.measured_sd.map_or("–".into(), g),
            g(c.baseline),
            g(c.baseline_sd),
            g(c.residual),
            c.extended.map_or("–".into(), g)
        );
    }
    let _ = writeln!(s, "\n## Tests of the baseline residuals\n");
    let _ = writeln!(s, "| test | statistic | p | method |\n|---|---|---|---|");
    for t in &v.tests {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} |",
            t.name,
            g(t.statistic),
            g(t.p_value),
            t.method
        );
    }
    let _ = writeln!(s, "\n## Candidates (best first)\n");
    let _ = writeln!(
        s,
        "| candidate | parameters (95% interval) | held-out RMSE | score | improvement p | surrogate error |\n|---|---|---|---|---|---|"
    );
    for r in &v.ranking {
        if !r.note.is_empty() {
            let _ = writeln!(s, "| {} | {} | – | – | – | – |", r.candidate, r.note);
            continue;
        }
        let ps: Vec<String> = r
            .parameters
            .iter()
            .map(|p| format!("{} = {} ({} – {})", p.name, g(p.value), g(p.low), g(p.high)))
            .collect();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} |",
            r.candidate,
            ps.join("; "),
            g(r.heldout_rmse),
            g(r.score),
            r.improvement.as_ref().map_or("–".into(), |t| g(t.p_value)),
            g(r.surrogate_error)
        );
    }
    let narrowed: Vec<&Ranked> = v
        .ranking
        .iter()
        .filter(|r| !r.bounds_note.is_empty())
        .collect();
    if !narrowed.is_empty() {
        let _ = writeln!(s, "\nSearch bounds narrowed where runs failed:\n");
        for r in narrowed {
            let _ = writeln!(s, "- {}: {}", r.candidate, r.bounds_note);
        }
    }
    let _ = writeln!(s, "\n## Plots\n");
    for p in plots {
        let _ = writeln!(s, "![{p}](plots/{p})");
    }
    s
}

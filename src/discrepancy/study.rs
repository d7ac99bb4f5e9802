//! The study file (`STUDY.toml`) and its measured data (`measured.csv`), read with errors that
//! name the file, the line and the key or column.

use super::candidates::{self, Candidate};
use anyhow::{anyhow, bail};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// The study file as written (docs/discrepancy.md).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyFile {
    deck: Spanned<String>,
    replicates: Option<Spanned<i64>>,
    response: Spanned<String>,
    measured: Spanned<String>,
    held_out: Option<Spanned<Vec<String>>>,
    candidates: Option<Spanned<Vec<String>>>,
    seed: Option<Spanned<i64>>,
    threads: Option<Spanned<i64>>,
    library: Option<Spanned<String>>,
    bounds: Option<indexmap::IndexMap<String, Spanned<Vec<f64>>>>,
    grid: Option<Spanned<i64>>,
}

/// One measured condition: the values of the condition variables (as written, so they go into
/// the deck verbatim) and the measured rows there.
#[derive(Clone, Debug, PartialEq)]
pub struct Condition {
    /// `(variable, value as written)` in the measured file's column order.
    pub values: Vec<(String, String)>,
    /// The measured values.
    pub measured: Vec<f64>,
    /// Their standard deviations, where the file gives them.
    pub sd: Vec<f64>,
}

impl Condition {
    /// `sigma_n = 158000, cycles = 10`.
    pub fn label(&self) -> String {
        self.values
            .iter()
            .map(|(k, v)| format!("{k} = {v}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
    /// The value of variable `k` as a number, if it is one.
    pub fn number(&self, k: &str) -> Option<f64> {
        self.values
            .iter()
            .find(|(n, _)| n == k)
            .and_then(|(_, v)| v.trim().parse().ok())
    }
}

/// A study, read and checked.
#[derive(Clone, Debug)]
pub struct Study {
    /// The study file.
    pub file: PathBuf,
    /// The deck template.
    pub deck: PathBuf,
    /// Its text.
    pub deck_text: String,
    /// Seeds per condition.
    pub replicates: u32,
    /// The campaign response (`peak_shear_stress`, `settlement(master=1)`, ...).
    pub response: String,
    /// The condition variables (the measured file's columns other than `value` and `sd`).
    pub variables: Vec<String>,
    /// The conditions, in the order they first appear in the measured file.
    pub conditions: Vec<Condition>,
    /// Indices of the held-out conditions; empty: leave one condition out in turn.
    pub held_out: Vec<usize>,
    /// The candidates to try.
    pub candidates: Vec<Candidate>,
    /// First seed.
    pub seed: u64,
    /// `--threads` of each run.
    pub threads: usize,
    /// The library (absolute), if any.
    pub library: Option<PathBuf>,
    /// Bounds given for a candidate's first parameter.
    pub bounds: Vec<(Candidate, f64, f64)>,
    /// Points of the first search grid of a one-parameter candidate.
    pub grid: usize,
}

impl Study {
    /// Reads and checks a study file and its measured data.
    pub fn read(file: &Path) -> anyhow::Result<Study> {
        let text = std::fs::read_to_string(file)
            .map_err(|e| anyhow!("{}: cannot read the study file: {e}", file.display()))?;
        let fname = file.display().to_string();
        let at = |span: std::ops::Range<usize>| {
            format!("{fname}:{}", crate::campaign::line_of(&text, span.start))
        };
        let sf: StudyFile = toml::from_str(&text).map_err(|e| {
            let line = e
                .span()
                .map(|s| crate::campaign::line_of(&text, s.start))
                .unwrap_or(1);
            anyhow!("{fname}:{line}: {}", e.message())
        })?;
        let dir = file.parent().unwrap_or(Path::new("."));
        let deck = dir.join(sf.deck.get_ref());
        let deck_text = std::fs::read_to_string(&deck).map_err(|e| {
            anyhow!(
                "{}: deck: cannot read {}: {e}",
                at(sf.deck.span()),
                deck.display()
            )
        })?;
        let replicates = match &sf.replicates {
            None => 1,
            Some(r) if (1..=1000).contains(r.get_ref()) => *r.get_ref() as u32,
            Some(r) => bail!(
                "{}: replicates: expected an integer from 1 to 1000, found {}",
                at(r.span()),
                r.get_ref()
            ),
        };
        let response = sf.response.get_ref().clone();
        crate::campaign::Response::parse(&response)
            .map_err(|e| anyhow!("{}: response: {e}", at(sf.response.span())))?;
        let measured = dir.join(sf.measured.get_ref());
        let (variables, conditions) = read_measured(&measured)?;
        // Every condition variable must be a placeholder of the deck, and the other way round.
        let holes = crate::campaign::template::placeholders(&deck, &deck_text)?;
        for v in &variables {
            if !holes.iter().any(|h| &h.name == v) {
                bail!(
                    "{}: column `{v}` is not a placeholder of the deck {} (expected `${{{v}}}` in the deck)",
                    measured.display(),
                    deck.display()
                );
            }
        }
        if let Some(h) = holes.iter().find(|h| !variables.contains(&h.name)) {
            bail!(
                "{}:{}: placeholder ${{{}}} is not a column of {}",
                deck.display(),
                h.line,
                h.name,
                measured.display()
            );
        }
        let held_out = match &sf.held_out {
            None => Vec::new(),
            Some(h) => {
                let mut out = Vec::new();
                for s in h.get_ref() {
                    let picked = select(&conditions, &variables, s)
                        .map_err(|e| anyhow!("{}: held_out: {e}", at(h.span())))?;
                    out.extend(picked);
                }
                out.sort_unstable();
                out.dedup();
                if out.len() >= conditions.len() {
                    bail!(
                        "{}: held_out: every condition is held out; expected at least one to fit on",
                        at(h.span())
                    );
                }
                out
            }
        };
        if held_out.is_empty() && conditions.len() < 3 {
            bail!(
                "{}: expected at least 3 measured conditions for leave-one-out, found {}",
                measured.display(),
                conditions.len()
            );
        }
        let candidates = match &sf.candidates {
            None => candidates::ALL.to_vec(),
            Some(c) => {
                let mut out = Vec::new();
                for n in c.get_ref() {
                    let k = Candidate::from_name(n).ok_or_else(|| {
                        anyhow!(
                            "{}: candidates: expected one of {}, found `{n}`",
                            at(c.span()),
                            names()
                        )
                    })?;
                    if !out.contains(&k) {
                        out.push(k);
                    }
                }
                if out.is_empty() {
                    bail!(
                        "{}: candidates: expected at least one, found none",
                        at(c.span())
                    );
                }
                out
            }
        };
        let seed = match &sf.seed {
            None => 20100,
            Some(s) if *s.get_ref() >= 0 => *s.get_ref() as u64,
            Some(s) => bail!(
                "{}: seed: expected a non-negative integer, found {}",
                at(s.span()),
                s.get_ref()
            ),
        };
        let threads = match &sf.threads {
            None => 1,
            Some(t) if (1..=1024).contains(t.get_ref()) => *t.get_ref() as usize,
            Some(t) => bail!(
                "{}: threads: expected an integer from 1 to 1024, found {}",
                at(t.span()),
                t.get_ref()
            ),
        };
        let library = match &sf.library {
            None => None,
            Some(l) => {
                let p = dir.join(l.get_ref());
                if !p.is_file() {
                    bail!("{}: library: no such file {}", at(l.span()), p.display());
                }
                Some(std::fs::canonicalize(&p).unwrap_or(p))
            }
        };
        let mut bounds = Vec::new();
        for (name, b) in sf.bounds.iter().flatten() {
            let c = Candidate::from_name(name).ok_or_else(|| {
                anyhow!(
                    "{}: bounds.{name}: expected a candidate ({}), found `{name}`",
                    at(b.span()),
                    names()
                )
            })?;
            match b.get_ref().as_slice() {
                [lo, hi] if lo.is_finite() && hi.is_finite() && lo < hi && *lo > 0.0 => {
                    bounds.push((c, *lo, *hi))
                }
                v => bail!(
                    "{}: bounds.{name}: expected [low, high] with 0 < low < high, found {v:?}",
                    at(b.span())
                ),
            }
        }
        let grid = match &sf.grid {
            None => 7,
            Some(g) if (3..=50).contains(g.get_ref()) => *g.get_ref() as usize,
            Some(g) => bail!(
                "{}: grid: expected an integer from 3 to 50, found {}",
                at(g.span()),
                g.get_ref()
            ),
        };
        Ok(Study {
            file: file.to_path_buf(),
            deck,
            deck_text,
            replicates,
            response,
            variables,
            conditions,
            held_out,
            candidates,
            seed,
            threads,
            library,
            bounds,
            grid,
        })
    }
}

fn names() -> String {
    candidates::ALL
        .iter()
        .map(|c| c.name())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The conditions a `held_out` entry names: `var = value[, var = value]` (numbers compare as
/// numbers).
fn select(conds: &[Condition], vars: &[String], s: &str) -> anyhow::Result<Vec<usize>> {
    let mut want = Vec::new();
    for part in s.split(',') {
        let (k, v) = part
            .split_once('=')
            .ok_or_else(|| anyhow!("expected `variable = value`, found `{s}`"))?;
        let (k, v) = (k.trim(), v.trim());
        if !vars.iter().any(|x| x == k) {
            bail!(
                "`{k}` is not a condition variable (expected one of {})",
                vars.join(", ")
            );
        }
        want.push((k.to_string(), v.to_string()));
    }
    let same = |a: &str, b: &str| match (a.parse::<f64>(), b.parse::<f64>()) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    };
    let out: Vec<usize> = conds
        .iter()
        .enumerate()
        .filter(|(_, c)| {
            want.iter().all(|(k, v)| {
                c.values
                    .iter()
                    .any(|(ck, cv)| ck == k && same(cv.trim(), v))
            })
        })
        .map(|(i, _)| i)
        .collect();
    if out.is_empty() {
        bail!("`{s}` matches no measured condition");
    }
    Ok(out)
}

/// Reads `measured.csv`: a header, then rows of condition values, `value` and optionally `sd`.
pub fn read_measured(path: &Path) -> anyhow::Result<(Vec<String>, Vec<Condition>)> {
    let name = path.display().to_string();
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_path(path)
        .map_err(|e| anyhow!("{name}: cannot read the measured data: {e}"))?;
    let header: Vec<String> = rdr
        .headers()
        .map_err(|e| anyhow!("{name}:1: {e}"))?
        .iter()
        .map(str::to_string)
        .collect();
    let vcol = header
        .iter()
        .position(|h| h == "value")
        .ok_or_else(|| anyhow!("{name}:1: expected a column `value`, found {header:?}"))?;
    let sdcol = header.iter().position(|h| h == "sd");
    let vars: Vec<(usize, String)> = header
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != vcol && Some(*i) != sdcol)
        .map(|(i, h)| (i, h.clone()))
        .collect();
    if vars.is_empty() {
        bail!("{name}:1: expected at least one condition column besides `value` and `sd`");
    }
    let mut conds: Vec<Condition> = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line());
            anyhow!("{name}:{line}: {e}")
        })?;
        let line = rec.position().map_or(0, |p| p.line());
        let num = |i: usize, what: &str| -> anyhow::Result<f64> {
            let t = rec.get(i).unwrap_or("");
            match t.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(anyhow!(
                    "{name}:{line}: column {} (`{what}`): expected a finite number, found `{t}`",
                    i + 1
                )),
            }
        };
        let value = num(vcol, "value")?;
        let sd = match sdcol {
            Some(i) if !rec.get(i).unwrap_or("").is_empty() => {
                let s = num(i, "sd")?;
                if s < 0.0 {
                    bail!(
                        "{name}:{line}: column {} (`sd`): expected sd ≥ 0, found {s}",
                        i + 1
                    );
                }
                Some(s)
            }
            _ => None,
        };
        let values: Vec<(String, String)> = vars
            .iter()
            .map(|(i, h)| (h.clone(), rec.get(*i).unwrap_or("").to_string()))
            .collect();
        if let Some((k, _)) = values.iter().find(|(_, v)| v.is_empty()) {
            bail!("{name}:{line}: column `{k}`: expected a condition value, found nothing");
        }
        match conds.iter_mut().find(|c| c.values == values) {
            Some(c) => {
                c.measured.push(value);
                c.sd.extend(sd);
            }
            None => conds.push(Condition {
                values,
                measured: vec![value],
                sd: sd.into_iter().collect(),
            }),
        }
    }
    if conds.is_empty() {
        bail!("{name}: expected measured rows after the header, found none");
    }
    Ok((vars.into_iter().map(|v| v.1).collect(), conds))
}

//! Campaigns (issue 14): replicates and parameter sweeps of a deck template, run as separate
//! `bloks3d run`/`bloks3d resume` processes on a local pool or as a Slurm job array, and
//! collected into `campaign.csv` and `summary.csv` (docs/campaigns.md).
//!
//! Campaign file → [`Campaign`] (parameter sets, members, responses) → [`Plan`] written into
//! `CAMPAIGN_OUT/campaign-plan.toml` with one folder per member holding its expanded deck →
//! members run ([`member`], [`pool`], [`slurm`]) → [`collect`] reads the members' folders.

pub mod collect;
pub mod member;
pub mod pool;
pub mod responses;
pub mod slurm;
pub mod template;

use anyhow::{Context, anyhow, bail};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use toml::Spanned;

pub use responses::Response;

/// The name of the plan file in a campaign's output folder.
pub const PLAN_FILE: &str = "campaign-plan.toml";

/// A table of parameter values with their spans.
type ParamTable = indexmap::IndexMap<String, Spanned<toml::Value>>;

/// The campaign file as written (see docs/campaigns.md).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CampaignFile {
    deck: Spanned<String>,
    out: Option<Spanned<String>>,
    replicates: Option<Spanned<i64>>,
    seed: Option<Spanned<i64>>,
    threads: Option<Spanned<i64>>,
    library: Option<Spanned<String>>,
    grid: Option<ParamTable>,
    sets: Option<Vec<Spanned<ParamTable>>>,
    responses: Spanned<indexmap::IndexMap<String, Spanned<String>>>,
    slurm: Option<SlurmOptions>,
}

/// `[slurm]`: extra lines of the sbatch script.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SlurmOptions {
    /// `--partition`.
    pub partition: Option<String>,
    /// `--time` per array task (e.g. `"02:00:00"`).
    pub time: Option<String>,
    /// `--mem` per array task (e.g. `"2G"`).
    pub mem: Option<String>,
    /// `--account`.
    pub account: Option<String>,
    /// The most array tasks running at once (`--array=...%N`).
    pub max_running: Option<u32>,
    /// Further `#SBATCH` options, verbatim (e.g. `"--qos=normal"`).
    #[serde(default)]
    pub extra: Vec<String>,
}

/// A parameter value: the text put into the deck, and its number when it is one.
#[derive(Clone, Debug, PartialEq)]
pub struct Value {
    /// What replaces `${name}` (integers as written, floats shortest round-trip).
    pub text: String,
    /// The number, for plots and sorting.
    pub number: Option<f64>,
}

/// One member: a parameter set and a replicate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MemberPlan {
    /// Folder name under the campaign's output folder, `s<set>-r<replicate>`.
    pub id: String,
    /// Index of the parameter set.
    pub set: usize,
    /// Replicate number (0-based).
    pub replicate: u32,
    /// The seed given to `bloks3d run --seed`.
    pub seed: u64,
    /// The parameter values (in [`Plan::params`] order) as put into the deck.
    pub values: Vec<String>,
    /// `--library` (absolute), if any.
    pub library: Option<String>,
}

/// One response column.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ResponseSpec {
    /// Column name (the key in `[responses]`).
    pub name: String,
    /// The extractor, e.g. `shear_stress_at(mm=5)`.
    pub spec: String,
}

/// What a campaign output folder records of its campaign: enough to run any member
/// (`bloks3d campaign member`) and to collect the results without the campaign file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// The campaign file it came from.
    pub campaign: String,
    /// File name of each member's deck.
    pub deck_name: String,
    /// `--threads` of each member.
    pub threads: usize,
    /// Parameter names, in file order (explicit sets' keys first, then the grid's).
    pub params: Vec<String>,
    /// The names of the parameters that take more than one value.
    pub swept: Vec<String>,
    /// Response columns.
    pub responses: Vec<ResponseSpec>,
    /// `[slurm]`.
    pub slurm: SlurmOptions,
    /// Every member.
    pub members: Vec<MemberPlan>,
}

/// A read and checked campaign file.
#[derive(Debug)]
pub struct Campaign {
    /// The campaign file.
    pub file: PathBuf,
    /// The deck template.
    pub template: PathBuf,
    /// The template's text.
    pub template_text: String,
    /// Output folder.
    pub out: PathBuf,
    /// The plan of every member (with the expanded decks beside, in [`Campaign::decks`]).
    pub plan: Plan,
    /// Each member's deck text, in plan order.
    pub decks: Vec<String>,
}

/// 1-based line of byte `at` in `text`.
pub fn line_of(text: &str, at: usize) -> usize {
    text[..at.min(text.len())].matches('\n').count() + 1
}

fn value_of(v: &toml::Value) -> Option<Value> {
    match v {
        toml::Value::Integer(i) => Some(Value {
            text: i.to_string(),
            number: Some(*i as f64),
        }),
        toml::Value::Float(f) if f.is_finite() => Some(Value {
            text: f.to_string(),
            number: Some(*f),
        }),
        toml::Value::String(s) => Some(Value {
            text: s.clone(),
            number: s.trim().parse().ok(),
        }),
        _ => None,
    }
}

fn kind_of(v: &toml::Value) -> &'static str {
    v.type_str()
}

impl Campaign {
    /// Reads and checks a campaign file; `out` overrides its `out`. Every error names the file
    /// and line (and the key).
    pub fn read(file: &Path, out: Option<&Path>) -> anyhow::Result<Campaign> {
        let text = std::fs::read_to_string(file)
            .with_context(|| format!("cannot read the campaign file {}", file.display()))?;
        let fname = file.display().to_string();
        let cf: CampaignFile = toml::from_str(&text).map_err(|e| {
            let at = e
                .span()
                .map_or(String::new(), |s| format!("{}: ", line_of(&text, s.start)));
            anyhow!("{fname}:{at}{}", e.message())
        })?;
        let here = |s: &std::ops::Range<usize>| format!("{fname}:{}", line_of(&text, s.start));
        let dir = file.parent().unwrap_or(Path::new(""));
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };

        // The template.
        let template = dir.join(cf.deck.get_ref());
        let template_text = std::fs::read_to_string(&template).map_err(|e| {
            anyhow!(
                "{}: deck: cannot read the deck template {}: {e}",
                here(&cf.deck.span()),
                template.display()
            )
        })?;
        let holes = template::placeholders(&template, &template_text)?;

        let int = |v: &Option<Spanned<i64>>, key: &str, min: i64, default: i64| match v {
            None => Ok(default),
            Some(s) if *s.get_ref() >= min => Ok(*s.get_ref()),
            Some(s) => Err(anyhow!(
                "{}: {key}: expected an integer ≥ {min}, found {}",
                here(&s.span()),
                s.get_ref()
            )),
        };
        let replicates = int(&cf.replicates, "replicates", 1, 1)? as u32;
        let seed = int(
            &cf.seed,
            "seed",
            0,
            crate::commands::session::DEFAULT_SEED as i64,
        )? as u64;
        let threads = int(&cf.threads, "threads", 1, 1)? as usize;

        // Parameter sets: each explicit set combined with each grid point.
        let mut params: Vec<String> = Vec::new();
        let mut param_line: BTreeMap<String, usize> = BTreeMap::new();
        let mut explicit: Vec<Vec<Value>> = Vec::new();
        if let Some(sets) = &cf.sets {
            if sets.is_empty() {
                bail!("{fname}: sets: expected at least one [[sets]] table, found none");
            }
            for (k, set) in sets.iter().enumerate() {
                let keys: Vec<&String> = set.get_ref().keys().collect();
                if k == 0 {
                    for key in &keys {
                        params.push((*key).clone());
                        param_line.insert((*key).clone(), line_of(&text, set.span().start));
                    }
                } else if keys != params.iter().collect::<Vec<_>>() {
                    bail!(
                        "{}: sets: expected the keys of the first set ({}), found {}",
                        here(&set.span()),
                        params.join(", "),
                        keys.iter()
                            .map(|s| s.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    );
                }
                let mut vals = Vec::new();
                for (key, v) in set.get_ref() {
                    vals.push(value_of(v.get_ref()).ok_or_else(|| {
                        anyhow!(
                            "{}: sets.{key}: expected a number or a string, found {}",
                            here(&v.span()),
                            kind_of(v.get_ref())
                        )
                    })?);
                }
                explicit.push(vals);
            }
        }
        let mut axes: Vec<Vec<Value>> = Vec::new();
        if let Some(grid) = &cf.grid {
            for (key, v) in grid {
                if params.contains(key) {
                    bail!(
                        "{}: grid.{key}: `{key}` is already a key of [[sets]]",
                        here(&v.span())
                    );
                }
                let bad = || {
                    anyhow!(
                        "{}: grid.{key}: expected a non-empty array of numbers or strings, found {}",
                        here(&v.span()),
                        match v.get_ref() {
                            toml::Value::Array(a) if a.is_empty() => "an empty array".to_string(),
                            toml::Value::Array(a) => format!(
                                "an array holding {}",
                                a.iter()
                                    .find(|x| value_of(x).is_none())
                                    .map_or("?", kind_of)
                            ),
                            other => kind_of(other).to_string(),
                        }
                    )
                };
                let toml::Value::Array(a) = v.get_ref() else {
                    return Err(bad());
                };
                let vals: Vec<Value> = a.iter().filter_map(value_of).collect();
                if vals.is_empty() || vals.len() != a.len() {
                    return Err(bad());
                }
                params.push(key.clone());
                param_line.insert(key.clone(), line_of(&text, v.span().start));
                axes.push(vals);
            }
        }
        if explicit.is_empty() {
            explicit.push(Vec::new());
        }
        let mut sets: Vec<Vec<Value>> = Vec::new();
        for e in &explicit {
            let mut acc = vec![e.clone()];
            for axis in &axes {
                acc = acc
                    .into_iter()
                    .flat_map(|s| {
                        axis.iter().map(move |v| {
                            let mut s = s.clone();
                            s.push(v.clone());
                            s
                        })
                    })
                    .collect();
            }
            sets.extend(acc);
        }

        // Placeholders against parameters, both ways.
        for h in &holes {
            if !params.contains(&h.name) {
                bail!(
                    "{}:{}: unknown placeholder ${{{}}}: not a parameter of {} (parameters: {})",
                    template.display(),
                    h.line,
                    h.name,
                    fname,
                    if params.is_empty() {
                        "none".to_string()
                    } else {
                        params.join(", ")
                    }
                );
            }
        }
        for p in &params {
            if !holes.iter().any(|h| &h.name == p) {
                bail!(
                    "{fname}:{}: parameter `{p}` is not used: the template {} has no ${{{p}}}",
                    param_line[p],
                    template.display()
                );
            }
        }

        // Responses.
        let mut resp = Vec::new();
        for (name, spec) in cf.responses.get_ref() {
            // A spec may hold placeholders (`settlement(master=2, loads=1000, hz=${hz})`):
            // it is checked as expanded for every parameter set.
            let at = here(&spec.span());
            let holes = template::placeholders(Path::new(&at), spec.get_ref())
                .map_err(|e| anyhow!("responses.{name}: {e}"))?;
            for h in &holes {
                if !params.contains(&h.name) {
                    bail!(
                        "{at}: responses.{name}: unknown placeholder ${{{}}}: not a parameter",
                        h.name
                    );
                }
            }
            for set in &sets {
                let map: BTreeMap<&str, &str> = params
                    .iter()
                    .map(String::as_str)
                    .zip(set.iter().map(|v| v.text.as_str()))
                    .collect();
                let expanded = template::expand(Path::new(&at), spec.get_ref(), &holes, &map)?;
                Response::parse(&expanded).map_err(|e| anyhow!("{at}: responses.{name}: {e}"))?;
            }
            if !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                bail!(
                    "{}: responses.{name}: expected a column name of letters, digits and _",
                    here(&spec.span())
                );
            }
            resp.push(ResponseSpec {
                name: name.clone(),
                spec: spec.get_ref().clone(),
            });
        }
        if resp.is_empty() {
            bail!(
                "{}: responses: expected at least one response, found none",
                here(&cf.responses.span())
            );
        }
        for r in &resp {
            if params.contains(&r.name) {
                bail!(
                    "{fname}: responses.{}: the name is also a parameter's",
                    r.name
                );
            }
        }

        // The campaign's library key, if any (else each member's deck directive or default).
        let campaign_library = match &cf.library {
            Some(l) => {
                let p = dir.join(l.get_ref());
                if !p.is_file() {
                    bail!("{}: library: no such file {}", here(&l.span()), p.display());
                }
                Some(p)
            }
            None => None,
        };

        let out = match (out, &cf.out) {
            (Some(o), _) => o.to_path_buf(),
            (None, Some(o)) => dir.join(o.get_ref()),
            (None, None) => file.with_extension(""),
        };
        let deck_name = template
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .map(|n| n.strip_suffix(".in").map(str::to_string).unwrap_or(n))
            .unwrap_or_else(|| "member.deck".to_string());

        let swept: Vec<String> = params
            .iter()
            .enumerate()
            .filter(|(i, _)| sets.iter().any(|s| s[*i] != sets[0][*i]))
            .map(|(_, p)| p.clone())
            .collect();
        let ws = (sets.len().max(2) - 1).to_string().len();
        let wr = (replicates.max(2) - 1).to_string().len();
        let mut members = Vec::new();
        let mut decks = Vec::new();
        for (k, set) in sets.iter().enumerate() {
            let map: BTreeMap<&str, &str> = params
                .iter()
                .map(String::as_str)
                .zip(set.iter().map(|v| v.text.as_str()))
                .collect();
            let deck = template::expand(&template, &template_text, &holes, &map)?;
            // The library: the campaign's key, else the expanded deck's `// bloks3d-library:`
            // (relative to the template's folder, so `${shape}.lib` sweeps libraries), else the
            // default library of the template.
            let library = match &campaign_library {
                Some(p) => Some(p.clone()),
                None => {
                    let d = crate::interp::directives::deck_directives(&template, &deck)?;
                    match d.library {
                        Some(p) if !p.is_file() => bail!(
                            "{}: bloks3d-library: no such file {} (parameter set {k})",
                            template.display(),
                            p.display()
                        ),
                        Some(p) => Some(p),
                        None => Some(crate::interp::directives::default_library(&template))
                            .filter(|p| p.is_file()),
                    }
                }
            };
            let library = library
                .map(|p| std::fs::canonicalize(&p).unwrap_or(p))
                .map(|p| p.display().to_string());
            for r in 0..replicates {
                members.push(MemberPlan {
                    id: format!("s{k:0ws$}-r{r:0wr$}"),
                    set: k,
                    replicate: r,
                    seed: seed + r as u64,
                    values: set.iter().map(|v| v.text.clone()).collect(),
                    library: library.clone(),
                });
                decks.push(deck.clone());
            }
        }
        let plan = Plan {
            campaign: std::fs::canonicalize(file)
                .unwrap_or(file.to_path_buf())
                .display()
                .to_string(),
            deck_name,
            threads,
            params,
            swept,
            responses: resp,
            slurm: cf.slurm.unwrap_or_default(),
            members,
        };
        Ok(Campaign {
            file: file.to_path_buf(),
            template,
            template_text,
            out,
            plan,
            decks,
        })
    }

    /// Creates the output folder, the plan file and each member's folder and deck. A member
    /// folder whose deck differs from the new expansion (the campaign or template changed) is
    /// emptied, so no stale result is ever collected or resumed.
    pub fn prepare(&self) -> anyhow::Result<PathBuf> {
        std::fs::create_dir_all(&self.out)
            .with_context(|| format!("cannot create {}", self.out.display()))?;
        let out = std::fs::canonicalize(&self.out)?;
        for (m, deck) in self.plan.members.iter().zip(&self.decks) {
            let dir = out.join(&m.id);
            let path = dir.join(&self.plan.deck_name);
            if dir.is_dir() {
                let same = std::fs::read_to_string(&path).is_ok_and(|t| &t == deck);
                if !same {
                    std::fs::remove_dir_all(&dir)
                        .with_context(|| format!("cannot empty {}", dir.display()))?;
                }
            }
            std::fs::create_dir_all(&dir)?;
            if !path.is_file() {
                crate::io::restart::write_atomically(&path, deck.as_bytes())?;
            }
        }
        let text = toml::to_string(&self.plan)?;
        crate::io::restart::write_atomically(&out.join(PLAN_FILE), text.as_bytes())?;
        Ok(out)
    }
}

impl Plan {
    /// Reads `OUT/campaign-plan.toml`.
    pub fn read(out: &Path) -> anyhow::Result<Plan> {
        let path = out.join(PLAN_FILE);
        let text = std::fs::read_to_string(&path).with_context(|| {
            format!(
                "cannot read {} (is {} a campaign output folder?)",
                path.display(),
                out.display()
            )
        })?;
        toml::from_str(&text).map_err(|e| anyhow!("{}: {e}", path.display()))
    }

    /// The member named `id`.
    pub fn member(&self, id: &str) -> anyhow::Result<&MemberPlan> {
        self.members
            .iter()
            .find(|m| m.id == id)
            .ok_or_else(|| anyhow!("no member `{id}` in this campaign"))
    }

    /// The responses of member `m`, placeholders filled with its parameters.
    pub fn member_responses(&self, m: &MemberPlan) -> anyhow::Result<Vec<(String, Response)>> {
        let map: BTreeMap<&str, &str> = self
            .params
            .iter()
            .map(String::as_str)
            .zip(m.values.iter().map(String::as_str))
            .collect();
        self.responses
            .iter()
            .map(|r| {
                let f = Path::new(&r.name);
                let holes = template::placeholders(f, &r.spec)?;
                let spec = template::expand(f, &r.spec, &holes, &map)?;
                Response::parse(&spec)
                    .map(|p| (r.name.clone(), p))
                    .map_err(|e| anyhow!("responses.{}: {e}", r.name))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests;

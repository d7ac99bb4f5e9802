//! Predictions from real DEM runs: each (condition, candidate, parameters, replicate) is a
//! `bloks3d run` of the expanded and edited deck in its own folder `OUT/runs/<key>`, started
//! by the campaign layer's pool. The key hashes the deck text, the seed and the library, so a
//! run done once (by this study, an earlier attempt, or another study writing into the same
//! folder) is read back instead of run again, and a killed study resumes where it stopped.

use super::candidates::{Candidate, DeckFacts};
use super::study::Study;
use crate::campaign::{self, MemberPlan, Plan, Response, ResponseSpec, SlurmOptions};
use anyhow::{anyhow, bail};
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

/// One prediction asked for: a condition, and a candidate at parameter values (None: the
/// baseline deck).
#[derive(Clone, Debug, PartialEq)]
pub struct Request {
    /// Index of the condition.
    pub condition: usize,
    /// The candidate and its parameter values.
    pub candidate: Option<(Candidate, Vec<f64>)>,
}

/// The replicates' response at one request.
#[derive(Clone, Debug, PartialEq)]
pub struct Prediction {
    /// Mean over replicates.
    pub mean: f64,
    /// Variance of that mean (sample variance / replicates; 0 with one replicate).
    pub var_of_mean: f64,
    /// Each replicate's value.
    pub values: Vec<f64>,
}

impl Prediction {
    /// The prediction of replicate values.
    pub fn of(values: Vec<f64>) -> Prediction {
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let var = if values.len() > 1 {
            values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0) / n
        } else {
            0.0
        };
        Prediction {
            mean,
            var_of_mean: var,
            values,
        }
    }
}

/// What gives predictions: real runs ([`DemModel`]) or, in tests of the method, a formula.
pub trait Model {
    /// The prediction at each of `reqs`, in order, or why its runs failed (a run that stopped,
    /// e.g. unstable at that parameter value); the outer error is one that stops the study
    /// (files that cannot be written, a deck that cannot be made).
    fn predict_each(&mut self, reqs: &[Request])
    -> anyhow::Result<Vec<Result<Prediction, String>>>;
    /// The predictions at `reqs`, in order; the first failed request is an error.
    fn predict(&mut self, reqs: &[Request]) -> anyhow::Result<Vec<Prediction>> {
        self.predict_each(reqs)?
            .into_iter()
            .map(|r| r.map_err(|e| anyhow!(e)))
            .collect()
    }
    /// How many runs it has started (not counting those read back).
    fn runs_started(&self) -> usize {
        0
    }
}

/// Predictions by `bloks3d run` of the study's deck.
pub struct DemModel {
    study: Study,
    facts: DeckFacts,
    holes: Vec<campaign::template::Placeholder>,
    out: PathBuf,
    jobs: usize,
    deck_name: String,
    response: Response,
    /// Each run's response, or why it has none (a failed run is not retried in a study).
    cache: HashMap<String, Result<f64, String>>,
    started: usize,
    /// Print a line per batch on stderr.
    pub verbose: bool,
}

impl DemModel {
    /// A model writing its runs under `out/runs`, `jobs` at a time.
    pub fn new(
        study: &Study,
        facts: DeckFacts,
        out: &Path,
        jobs: usize,
    ) -> anyhow::Result<DemModel> {
        let holes = campaign::template::placeholders(&study.deck, &study.deck_text)?;
        let deck_name = study
            .deck
            .file_name()
            .map(|n| n.to_string_lossy().trim_end_matches(".in").to_string())
            .unwrap_or_else(|| "study.deck".into());
        let response = Response::parse(&study.response).map_err(|e| anyhow!("response: {e}"))?;
        Ok(DemModel {
            study: study.clone(),
            facts,
            holes,
            out: out.to_path_buf(),
            jobs: jobs.max(1),
            deck_name,
            response,
            cache: HashMap::new(),
            started: 0,
            verbose: true,
        })
    }

    /// The deck of a condition (placeholders filled), before any candidate edit.
    pub fn condition_deck(&self, condition: usize) -> anyhow::Result<String> {
        let c = &self.study.conditions[condition];
        let map: BTreeMap<&str, &str> = c
            .values
            .iter()
            .map(|(k, v)| (k.as_str(), v.as_str()))
            .collect();
        campaign::template::expand(&self.study.deck, &self.study.deck_text, &self.holes, &map)
    }

    /// The deck of a request.
    pub fn deck(&self, r: &Request) -> anyhow::Result<String> {
        let base = self.condition_deck(r.condition)?;
        match &r.candidate {
            None => Ok(base),
            Some((c, v)) => c.edit(&self.deck_name, &base, &self.facts, v),
        }
    }

    fn library(&self, deck: &str) -> anyhow::Result<Option<String>> {
        let lib = match &self.study.library {
            Some(p) => Some(p.clone()),
            None => {
                let d = crate::interp::directives::deck_directives(&self.study.deck, deck)?;
                match d.library {
                    Some(p) if !p.is_file() => bail!(
                        "{}: bloks3d-library: no such file {}",
                        self.study.deck.display(),
                        p.display()
                    ),
                    Some(p) => Some(p),
                    None => Some(crate::interp::directives::default_library(&self.study.deck))
                        .filter(|p| p.is_file()),
                }
            }
        };
        Ok(lib
            .map(|p| std::fs::canonicalize(&p).unwrap_or(p))
            .map(|p| p.display().to_string()))
    }
}

impl Model for DemModel {
    fn predict_each(
        &mut self,
        reqs: &[Request],
    ) -> anyhow::Result<Vec<Result<Prediction, String>>> {
        // Every (request, replicate) → member id; runs not yet read are started in one pool.
        let mut ids: Vec<Vec<String>> = Vec::new();
        let mut members: Vec<MemberPlan> = Vec::new();
        for r in reqs {
            let deck = self.deck(r)?;
            let library = self.library(&deck)?;
            let mut row = Vec::new();
            for k in 0..self.study.replicates {
                let seed = self.study.seed + k as u64;
                let key = format!(
                    "{:016x}",
                    crate::engine::hash::fnv1a(
                        format!("{deck}\n--seed {seed}\n--library {library:?}\n").as_bytes()
                    )
                );
                let id = format!("runs/{key}");
                if !self.cache.contains_key(&id) && !members.iter().any(|m| m.id == id) {
                    let dir = self.out.join(&id);
                    std::fs::create_dir_all(&dir)
                        .map_err(|e| anyhow!("{}: cannot create: {e}", dir.display()))?;
                    let path = dir.join(&self.deck_name);
                    if std::fs::read_to_string(&path).ok().as_deref() != Some(deck.as_str()) {
                        std::fs::write(&path, &deck)
                            .map_err(|e| anyhow!("{}: cannot write: {e}", path.display()))?;
                    }
                    let what = match &r.candidate {
                        None => "baseline".to_string(),
                        Some((c, v)) => format!("{} {v:?}", c.name()),
                    };
                    std::fs::write(
                        dir.join("request.txt"),
                        format!(
                            "condition: {}\ncandidate: {what}\nseed: {seed}\n",
                            self.study.conditions[r.condition].label()
                        ),
                    )?;
                    members.push(MemberPlan {
                        id: id.clone(),
                        set: 0,
                        replicate: k,
                        seed,
                        values: Vec::new(),
                        library: library.clone(),
                    });
                }
                row.push(id);
            }
            ids.push(row);
        }
        if !members.is_empty() {
            let plan = Plan {
                campaign: self.study.file.display().to_string(),
                deck_name: self.deck_name.clone(),
                threads: self.study.threads,
                params: Vec::new(),
                swept: Vec::new(),
                responses: vec![ResponseSpec {
                    name: "value".into(),
                    spec: self.study.response.clone(),
                }],
                slurm: SlurmOptions::default(),
                members: members.clone(),
            };
            let t0 = std::time::Instant::now();
            let rep = campaign::pool::run(&plan, &self.out, self.jobs, true)?;
            self.started += rep.done + rep.failed;
            if self.verbose && rep.done + rep.failed > 0 {
                eprintln!(
                    "discrepancy: {} runs in {:.1} s ({} read back)",
                    rep.done + rep.failed,
                    t0.elapsed().as_secs_f64(),
                    rep.skipped
                );
            }
            for m in &members {
                let dir = self.out.join(&m.id);
                let rec = campaign::member::read_record(&dir);
                let value = match rec {
                    Some(r) if r.status == "done" => self
                        .response
                        .extract(&dir)
                        .map_err(|e| format!("run {}: {}: {e}", dir.display(), self.study.response))
                        .and_then(|v| {
                            if v.is_finite() {
                                Ok(v)
                            } else {
                                Err(format!(
                                    "run {}: {} is not a number",
                                    dir.display(),
                                    self.study.response
                                ))
                            }
                        }),
                    Some(r) => Err(format!("run {} failed: {}", dir.display(), r.message)),
                    None => Err(format!("run {} did not finish", dir.display())),
                };
                self.cache.insert(m.id.clone(), value);
            }
        }
        Ok(ids
            .iter()
            .map(|row| {
                let values: Result<Vec<f64>, String> =
                    row.iter().map(|id| self.cache[id].clone()).collect();
                values.map(Prediction::of)
            })
            .collect())
    }

    fn runs_started(&self) -> usize {
        self.started
    }
}

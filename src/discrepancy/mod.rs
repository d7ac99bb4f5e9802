//! `bloks3d discrepancy` (docs/discrepancy.md): given measurements and a deck that models the
//! test, say where and by how much the simulation is wrong, which missing physics or mis-set
//! parameter explains it, and how much better the model predicts conditions it was not fitted
//! on once that is switched on.
//!
//! Study file and measured data ([`study`]) → baseline and candidate predictions from real runs
//! ([`runs`], on the campaign layer's pool) → the method ([`analysis`], its numerics in [`fit`])
//! → `verdict.json`, `report.md`, plots and the extended deck ([`report`]).

pub mod analysis;
pub mod candidates;
pub mod fit;
pub mod report;
pub mod runs;
pub mod study;

#[cfg(test)]
mod tests;

pub use analysis::{Verdict, analyse};
pub use candidates::Candidate;
pub use study::Study;

use std::path::Path;

/// Reads the study, runs the analysis with real runs under `out` (`jobs` at a time) and writes
/// the verdict, the report, the plots and the extended deck there.
pub fn run_study(file: &Path, out: &Path, jobs: usize) -> anyhow::Result<Verdict> {
    let study = Study::read(file)?;
    std::fs::create_dir_all(out)
        .map_err(|e| anyhow::anyhow!("{}: cannot create: {e}", out.display()))?;
    crate::campaign::pool::lock(out)?;
    let res = (|| {
        let first = {
            let m = runs::DemModel::new(&study, dummy_facts(), out, jobs)?;
            m.condition_deck(0)?
        };
        let facts = candidates::deck_facts(&study.deck.display().to_string(), &first)?;
        let mut model = runs::DemModel::new(&study, facts.clone(), out, jobs)?;
        let verdict = analyse(&study, &facts, &mut model)?;
        report::write(&study, &facts, &verdict, &model, out)?;
        Ok(verdict)
    })();
    crate::campaign::pool::unlock(out);
    res
}

/// Facts that only expanding a condition's deck needs (no edit is made with them).
fn dummy_facts() -> candidates::DeckFacts {
    candidates::DeckFacts {
        nmat: 1,
        tan_phi_ref: 1.0,
        kn_ref: 1.0,
        bsizav: 1.0,
        bsizmn: 1.0,
    }
}

//! REST (a bloks3d extension): run cycles until the model is at rest, or fail. Layout:
//! `NCYCLE_MAX NPRINT NPLOT NRESTART UFR_MAX KE_MAX` (line). It runs as RUNN does (the same
//! prints, plots and restarts), and at every print row checks the unbalanced-force ratio and the
//! kinetic energy of that row (`history.csv`); it ends after the first row with both at or below
//! the limits, and stops the run with an error when NCYCLE_MAX cycles pass without one. So a deck
//! can shear a sample only once it is at rest under its load (docs/shearbox.md).

use super::runn::{RestLimits, intervals, run_cycles, run_summary, track_run, validate_intervals};
use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned, fmt_real};

/// REST.
#[derive(Clone, Debug, PartialEq)]
pub struct Rest {
    /// The most cycles to run.
    pub ncycle: Spanned<i64>,
    /// Print (and check) every NPRINT cycles.
    pub nprint: Spanned<i64>,
    /// Plot every NPLOT cycles.
    pub nplot: Spanned<i64>,
    /// Restart file every NRESTART cycles.
    pub nrestart: Spanned<i64>,
    /// Largest unbalanced-force ratio at rest.
    pub ufr_max: Spanned<f64>,
    /// Largest kinetic energy at rest (J).
    pub ke_max: Spanned<f64>,
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec_hint(
        "rest record",
        "REST takes 'NCYCLE_MAX NPRINT NPLOT NRESTART UFR_MAX KE_MAX' on the line after REST",
    );
    let ncycle = r.int("NCYCLE_MAX")?;
    let nprint = r.int("NPRINT")?;
    let nplot = r.int("NPLOT")?;
    let nrestart = r.int("NRESTART")?;
    let ufr_max = r.real("UFR_MAX")?;
    let ke_max = r.real("KE_MAX")?;
    r.end_line();
    Ok(Box::new(Rest {
        ncycle,
        nprint,
        nplot,
        nrestart,
        ufr_max,
        ke_max,
    }))
}

impl Command for Rest {
    /// Runs up to NCYCLE_MAX cycles like RUNN and ends at the first print row at rest (both
    /// criteria met), logging the cycle and both measures; fails naming the last row's measures
    /// when none is.
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let n = u64::try_from(self.ncycle.value).unwrap_or(0);
        let limits = RestLimits {
            ufr: self.ufr_max.value,
            kinetic_energy: self.ke_max.value,
        };
        let eliminated_before = s.world("REST")?.eliminations().len();
        let run = run_cycles(
            s,
            "REST",
            n,
            intervals([&self.nprint, &self.nplot, &self.nrestart]),
            Some(limits),
        )?;
        let summary = run_summary(s, "REST", eliminated_before)?;
        match run.reached {
            Some((c1, m)) => s.log(
                "REST",
                &format!(
                    "at rest after {c1} cycles: unbalanced-force ratio {:e} <= {:e}, kinetic energy {:e} J <= {:e} J; {summary}",
                    m.unbalanced_force_ratio, limits.ufr, m.kinetic_energy, limits.kinetic_energy
                ),
            ),
            None => {
                let last = run.last.map_or_else(
                    || "no print row was checked".to_string(),
                    |m| {
                        format!(
                            "the last print row has unbalanced-force ratio {:e} (limit {:e}) and kinetic energy {:e} J (limit {:e} J)",
                            m.unbalanced_force_ratio,
                            limits.ufr,
                            m.kinetic_energy,
                            limits.kinetic_energy
                        )
                    },
                );
                s.log("REST", &format!("not at rest after {n} cycles: {last}"))?;
                Err(RunError::cmd(
                    "REST",
                    format!(
                        "the model is not at rest after NCYCLE_MAX = {n} cycles: {last}; run longer, damp more, or relax the limits"
                    ),
                ))
            }
        }
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        cx.need_init();
        cx.positive_int(&self.ncycle, "NCYCLE_MAX");
        validate_intervals(
            cx,
            [&self.nprint, &self.nplot, &self.nrestart],
            "REST checks the rest criteria at every print row, as RUNN prints",
        );
        cx.positive(&self.ufr_max, "UFR_MAX");
        cx.positive(&self.ke_max, "KE_MAX");
    }
    fn track(&self, st: &mut DeckState) {
        // At most NCYCLE_MAX cycles; the restarts it may write are RUNN's.
        track_run(st, &self.ncycle, &self.nrestart);
    }
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("NCYCLE_MAX NPRINT NPLOT NRESTART UFR_MAX KE_MAX");
        w.line(format!(
            "{} {} {} {} {} {}",
            self.ncycle.value,
            self.nprint.value,
            self.nplot.value,
            self.nrestart.value,
            fmt_real(self.ufr_max.value),
            fmt_real(self.ke_max.value)
        ));
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "REST",
    layer: Layer::Later2017,
    about: "(bloks3d) run until the unbalanced-force ratio and kinetic energy of a print row are at or below the limits, or fail",
    parse,
    refused: None,
    unparsed: super::Unparsed::KeepsCounts,
    leftover_help: None,
};

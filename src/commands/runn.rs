//! RUNN: run cycles. Layout: `NCYCLE NPRINT NPLOT NRESTART` (line). The cycle counter restarts at
//! 0 for every RUNN; restart `<base>_<c+1>` is written when (c+1) mod NRESTART = 0.

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned};

/// RUNN.
#[derive(Clone, Debug, PartialEq)]
pub struct Runn {
    /// Cycles to run.
    pub ncycle: Spanned<i64>,
    /// Contact print every NPRINT cycles.
    pub nprint: Spanned<i64>,
    /// Plot every NPLOT cycles.
    pub nplot: Spanned<i64>,
    /// Restart file every NRESTART cycles.
    pub nrestart: Spanned<i64>,
}

/// Whether a RUNN with this NRESTART writes the restart `<base>_<c1>` after its cycle `c1`
/// (1-based, at most NCYCLE): every NRESTART cycles; NRESTART 0 writes none (deck-format.md RUNN).
/// The one rule the run, the validation and the messages use.
pub fn restart_due(nrestart: u64, c1: u64) -> bool {
    nrestart > 0 && c1 > 0 && c1.is_multiple_of(nrestart)
}

/// The output intervals `[NPRINT, NPLOT, NRESTART]` as cycle counts (a negative one, refused by
/// validation, counts as 0: never).
pub(super) fn intervals(every: [&Spanned<i64>; 3]) -> [u64; 3] {
    every.map(|v| u64::try_from(v.value).unwrap_or(0))
}

/// Refuses a non-positive NPRINT, NPLOT or NRESTART (`help` says why the command needs it).
pub(super) fn validate_intervals(cx: &mut Validate<'_>, every: [&Spanned<i64>; 3], help: &str) {
    for (v, f) in every.into_iter().zip(["NPRINT", "NPLOT", "NRESTART"]) {
        if v.value <= 0 {
            cx.error_help(v.span, f, format!("must be positive, found {}", v.value), help);
        }
    }
}

/// Books a run of at most `ncycle` cycles writing restarts every `nrestart` into the deck state.
pub(super) fn track_run(st: &mut DeckState, ncycle: &Spanned<i64>, nrestart: &Spanned<i64>) {
    st.cycles += ncycle.value.max(0) as u64;
    st.runs
        .push((ncycle.value.max(0) as u64, nrestart.value.max(0) as u64));
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec_hint(
        "cycle record",
        "RUNN takes 'NCYCLE NPRINT NPLOT NRESTART' on the line after RUNN",
    );
    let ncycle = r.int("NCYCLE")?;
    let nprint = r.int("NPRINT")?;
    let nplot = r.int("NPLOT")?;
    let nrestart = r.int("NRESTART")?;
    r.end_line();
    Ok(Box::new(Runn {
        ncycle,
        nprint,
        nplot,
        nrestart,
    }))
}

impl Command for Runn {
    /// Runs NCYCLE cycles (deck-format.md RUNN, §4.2): the counter c restarts at 0; at the end of cycle
    /// c a plot when (c+1) mod NPLOT = 0, a print when (c+1) mod NPRINT = 0 and the restart
    /// `<base>_<c+1>` when (c+1) mod NRESTART = 0, in that order. A zero interval (the original
    /// divides by zero) means never. Resumed inside this RUNN, it continues at the restart's
    /// cycle.
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let n = u64::try_from(self.ncycle.value).unwrap_or(0);
        let eliminated_before = s.world("RUNN")?.eliminations().len();
        run_cycles(
            s,
            "RUNN",
            n,
            intervals([&self.nprint, &self.nplot, &self.nrestart]),
            None,
        )?;
        let effect = format!("{n} cycles; {}", run_summary(s, "RUNN", eliminated_before)?);
        s.log("RUNN", &effect)
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        cx.need_init();
        cx.positive_int(&self.ncycle, "NCYCLE");
        validate_intervals(
            cx,
            [&self.nprint, &self.nplot, &self.nrestart],
            "the original divides the cycle number by it (a zero divides by zero)",
        );
        if self.nrestart.value > 0
            && self.ncycle.value > 0
            && self.ncycle.value % self.nrestart.value != 0
        {
            cx.warn(
                self.nrestart.span,
                "NRESTART",
                format!(
                    "does not divide NCYCLE: the last restart is written at cycle {}, not {}",
                    self.ncycle.value / self.nrestart.value * self.nrestart.value,
                    self.ncycle.value
                ),
            );
        }
    }
    fn track(&self, st: &mut DeckState) {
        track_run(st, &self.ncycle, &self.nrestart);
    }
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("NCYCLE NPRINT NPLOT NRESTART");
        w.ints(&[
            self.ncycle.value,
            self.nprint.value,
            self.nplot.value,
            self.nrestart.value,
        ]);
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "RUNN",
    layer: Layer::Base2005,
    about: "run NCYCLE cycles, printing, plotting and writing restarts at the given intervals",
    parse,
    refused: None,
    unparsed: super::Unparsed::KeepsCounts,
    leftover_help: None,
};

/// The at-rest criteria of REST: the unbalanced-force ratio and the kinetic energy of a print
/// row (`history.csv`) at or below these, with at least one real contact (a block at the top
/// of a bounce has no contact force to be unbalanced and almost no kinetic energy, and is not
/// at rest).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RestLimits {
    /// Largest unbalanced-force ratio.
    pub ufr: f64,
    /// Largest kinetic energy (J).
    pub kinetic_energy: f64,
}

impl RestLimits {
    /// Whether a print row's measures meet both criteria.
    pub fn reached(&self, m: &crate::io::snapshot::Measures) -> bool {
        m.contacts > 0
            && m.unbalanced_force_ratio <= self.ufr
            && m.kinetic_energy <= self.kinetic_energy
    }
}

/// How a [`run_cycles`] ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CyclesRun {
    /// With REST limits: the command's cycle (1-based) and the print row's measures where both
    /// criteria were first met; `None` when they never were (or without limits).
    pub reached: Option<(u64, crate::io::snapshot::Measures)>,
    /// The measures of the last print row checked (with limits).
    pub last: Option<crate::io::snapshot::Measures>,
}

/// The cycle loop of RUNN and REST (deck-format.md RUNN, §4.2): up to `n` cycles; at the end of
/// cycle c (0-based in the command) a plot when (c+1) mod NPLOT = 0, a print when (c+1) mod
/// NPRINT = 0 and the restart `<base>_<c+1>` when (c+1) mod NRESTART = 0, in that order
/// (`every` = [NPRINT, NPLOT, NRESTART]; 0 means never). With `rest`, each print row's
/// measures are checked and the loop ends after the first cycle whose row meets them. Resumed
/// inside the command, it continues at the restart's cycle.
pub(super) fn run_cycles(
    s: &mut Session,
    cmd: &'static str,
    n: u64,
    every: [u64; 3],
    rest: Option<RestLimits>,
) -> Result<CyclesRun, RunError> {
    use super::session::Progress;
    let [nprint, nplot, nrestart] = every;
    let mut reached = None;
    let mut last = None;
        let due = |k: u64, c1: u64| k > 0 && c1.is_multiple_of(k);
        let start = match s.resume_cycle.take() {
            Some(c) => c,
            None => {
                s.world(cmd)?.begin_run();
                0
            }
        };
        if let Some(o) = &mut s.outputs {
            o.restart_rate(s.state.out_cycle);
        }
        s.force_means.reset();
        let (stage, command) = (s.state.pos.stage, s.state.pos.command);
        s.deck_progress.begin_runn(stage, command, start);
        let bar = (s.progress == Progress::Bar).then(|| {
            let w = s.deck_progress.at(stage, start);
            let b = indicatif::ProgressBar::new(w.total);
            b.set_style(
                indicatif::ProgressStyle::with_template("[{bar:30}] {msg}")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            b.set_position(w.done);
            b.set_message(w.line());
            b
        });
        let mut bar_clock = std::time::Instant::now();
        for c in start..n {
            let w = s.world(cmd)?;
            w.step()?;
            let dt = w.dt();
            if let Some(w) = &s.world {
                s.force_means.add(w);
            }
            s.state.out_cycle += 1;
            s.state.out_time += dt;
            s.cycles_here += 1;
            let c1 = c + 1;
            if due(nplot, c1) {
                let snap = s.snapshot();
                if let Some(o) = &mut s.outputs {
                    o.on_plot(&snap)?;
                }
                s.extra_on_plot()?;
            }
            if due(nprint, c1) {
                let snap = s.print_snapshot();
                if let Some(limits) = &rest {
                    let m = snap.measures();
                    last = Some(m);
                    if limits.reached(&m) {
                        reached = Some((c1, m));
                    }
                }
                s.force_means.reset();
                if let Some(o) = &mut s.outputs {
                    let row = o.on_print(&snap)?;
                    if s.progress == Progress::Lines {
                        use super::progress::{grouped, sig};
                        let w = s.deck_progress.at(stage, c1);
                        eprintln!(
                            "{}: cycle {} ({}/{} of this {cmd}): t = {} s, kinetic energy {} J, {} contacts",
                            w.line(),
                            grouped(snap.cycle),
                            grouped(c1),
                            grouped(n),
                            sig(snap.time, 4),
                            sig(row.kinetic_energy, 4),
                            row.contacts
                        );
                    }
                }
                s.extra_on_print(&snap)?;
            }
            if restart_due(nrestart, c1) {
                s.state.pos.cycle_in_runn = c1;
                s.state.pos.command_done = false;
                let name = format!("{}_{c1}", s.state.restart_base);
                s.write_restart(&name)?;
                s.force_means.reset();
            }
            if let Some(signal) = crate::io::interrupt::pending() {
                if let Some(b) = &bar {
                    b.finish_and_clear();
                }
                s.state.pos.cycle_in_runn = c1;
                s.state.pos.command_done = false;
                let name = format!("{}_{c1}", s.state.restart_base);
                let restart = s.write_restart(&name)?;
                let cycle = s.state.out_cycle;
                s.log(
                    cmd,
                    &format!(
                        "interrupted by {} after cycle {cycle}; restart {} written",
                        crate::io::interrupt::name(signal),
                        restart.display()
                    ),
                )?;
                return Err(RunError::Interrupted {
                    signal,
                    cycle,
                    restart,
                });
            }
            if let Some(b) = &bar
                && (c1 % 64 == 0 || c1 == n)
                && (bar_clock.elapsed().as_millis() >= 500 || c1 == n)
            {
                bar_clock = std::time::Instant::now();
                let w = s.deck_progress.at(stage, c1);
                b.set_position(w.done);
                b.set_message(w.line());
            }
            if s.stop_after_cycles.is_some_and(|k| s.cycles_here >= k) {
                return Err(RunError::Stopped(s.cycles_here));
            }
            if reached.is_some() {
                break;
            }
        }
        if let Some(b) = bar {
            b.finish_and_clear();
        }
    Ok(CyclesRun { reached, last })
}

/// The end-of-command summary RUNN and REST log: cycles in all, blocks, contacts, kinetic
/// energy, and the blocks that left the elimination limits (engine.md §4.2 step 7) since
/// `eliminated_before`.
pub(super) fn run_summary(
    s: &mut Session,
    cmd: &'static str,
    eliminated_before: usize,
) -> Result<String, RunError> {
        let w = s.world(cmd)?;
        let mut effect = format!(
            "{} cycles in all, {} blocks, {} contacts, kinetic energy {:e} J",
            w.total_cycles(),
            w.block_count(),
            w.contact_count(),
            w.kinetic_energy()
        );
        // Blocks that left the elimination limits (engine.md §4.2 step 7) during this RUNN.
        if let Some(first) = w.eliminations().get(eliminated_before) {
            effect += &format!(
                "; {} blocks eliminated outside the domain limits (the first, block {}, at cycle {}, position {:?})",
                w.eliminations().len() - eliminated_before,
                first.block,
                first.cycle,
                [first.position.x, first.position.y, first.position.z]
            );
        }
        Ok(effect)
}

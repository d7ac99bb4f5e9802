//! RUNT [b]: run for a span of simulated time. Layout: `TIME TPRINT TPLOT TRESTART` (line), all
//! in seconds. When it starts, each is turned into whole cycles of the DT then in force,
//! n = max(1, round(t / DT)), and it runs as RUNN with those counts (the same prints, plots,
//! restarts `<base>_<c+1>` and resume). A deck whose DT is set by DTBK (from the blocks it has
//! generated) says how long each stage lasts without knowing the step in advance.

use super::runn::{run_cycles, run_summary};
use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned, fmt_real};

/// RUNT.
#[derive(Clone, Debug, PartialEq)]
pub struct Runt {
    /// Simulated time to run (s).
    pub time: Spanned<f64>,
    /// A print every TPRINT seconds.
    pub tprint: Spanned<f64>,
    /// A plot every TPLOT seconds.
    pub tplot: Spanned<f64>,
    /// A restart every TRESTART seconds.
    pub trestart: Spanned<f64>,
}

/// Whole cycles of `dt` in the span `t` (s): round(t / dt), at least 1. The one conversion
/// RUNT's run length and its output intervals use.
pub fn cycles_in(t: f64, dt: f64) -> u64 {
    let n = (t / dt).round();
    if n >= 1.0 && n.is_finite() {
        n as u64
    } else {
        1
    }
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec_hint(
        "time record",
        "RUNT takes 'TIME TPRINT TPLOT TRESTART' (seconds) on the line after RUNT",
    );
    let time = r.real("TIME")?;
    let tprint = r.real("TPRINT")?;
    let tplot = r.real("TPLOT")?;
    let trestart = r.real("TRESTART")?;
    r.end_line();
    Ok(Box::new(Runt {
        time,
        tprint,
        tplot,
        trestart,
    }))
}

impl Command for Runt {
    /// Converts the spans to cycles of the current DT and runs them as RUNN does; the log
    /// names the cycles and the DT used. Resumed inside it, the restart's DT gives the same
    /// counts, so it continues where it stopped.
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        let dt = s.world("RUNT")?.dt();
        let n = cycles_in(self.time.value, dt);
        let every = [&self.tprint, &self.tplot, &self.trestart].map(|t| cycles_in(t.value, dt));
        let eliminated_before = s.world("RUNT")?.eliminations().len();
        run_cycles(s, "RUNT", n, every, None)?;
        let effect = format!(
            "{} s = {n} cycles of DT = {dt:e} s (print, plot, restart every {}, {}, {} cycles); {}",
            fmt_real(self.time.value),
            every[0],
            every[1],
            every[2],
            run_summary(s, "RUNT", eliminated_before)?
        );
        s.log("RUNT", &effect)
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        cx.need_init();
        let fields = [
            (&self.time, "TIME"),
            (&self.tprint, "TPRINT"),
            (&self.tplot, "TPLOT"),
            (&self.trestart, "TRESTART"),
        ];
        for (v, f) in fields {
            if !(v.value > 0.0 && v.value.is_finite()) {
                cx.error_help(
                    v.span,
                    f,
                    format!("must be a positive number of seconds, found {}", v.value),
                    "RUNT's four values are simulated times in seconds: the run, then the print, plot and restart intervals",
                );
            }
        }
        for (v, f) in &fields[1..] {
            if v.value > self.time.value && self.time.value > 0.0 {
                cx.warn(
                    v.span,
                    f,
                    format!(
                        "is longer than TIME = {}: that output is never written by this RUNT",
                        self.time.value
                    ),
                );
            }
        }
    }
    fn track(&self, st: &mut DeckState) {
        // The cycles depend on the DT when it runs; its restarts' numbers are not known here.
        st.timed_runs += 1;
    }
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("TIME TPRINT TPLOT TRESTART (s)");
        w.line(format!(
            "{} {} {} {}",
            fmt_real(self.time.value),
            fmt_real(self.tprint.value),
            fmt_real(self.tplot.value),
            fmt_real(self.trestart.value)
        ));
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "RUNT",
    layer: Layer::Later2017,
    about: "(bloks3d) run for TIME seconds of simulated time, printing, plotting and writing restarts every TPRINT, TPLOT, TRESTART seconds",
    parse,
    refused: None,
    unparsed: super::Unparsed::KeepsCounts,
    leftover_help: None,
};

#[cfg(test)]
mod tests {
    use super::cycles_in;

    #[test]
    fn spans_become_whole_cycles_of_at_least_one() {
        assert_eq!(cycles_in(1.0, 1e-3), 1000);
        assert_eq!(cycles_in(0.0105, 1e-3), 11);
        assert_eq!(cycles_in(0.0104, 1e-3), 10);
        assert_eq!(cycles_in(1e-9, 1e-3), 1);
        assert_eq!(cycles_in(f64::NAN, 1e-3), 1);
    }
}

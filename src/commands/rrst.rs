//! RRST: read a restart file in place of INIT. Layout: one file name (line).

use super::session::{RunError, Session};
use super::{Command, CommandSpec, DeckState, Layer, ParseCx, Validate};
use crate::deck::{DeckWriter, PResult, Reader, Spanned};

/// RRST.
#[derive(Clone, Debug, PartialEq)]
pub struct Rrst {
    /// The restart file name (`rsts7a_200000`).
    pub file: Spanned<String>,
}

impl Rrst {
    /// Splits `<base>_<cycle>` (`rsts7a_200000` gives `("rsts7a", 200000)`).
    pub fn base_and_cycle(&self) -> Option<(&str, u64)> {
        split_restart_name(&self.file.value)
    }
}

/// Splits a restart name `<base>_<n>` into base and n; `None` without a numeric suffix.
pub fn split_restart_name(name: &str) -> Option<(&str, u64)> {
    let file = name.rsplit('/').next().unwrap_or(name);
    let (base, n) = file.rsplit_once('_')?;
    if base.is_empty() || n.is_empty() || !n.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    Some((base, n.parse().ok()?))
}

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    r.rec("restart file");
    let file = r.word("file")?;
    r.end_line();
    Ok(Box::new(Rrst { file }))
}

impl Command for Rrst {
    fn restart_read(&self) -> Option<&Spanned<String>> {
        Some(&self.file)
    }
    /// Replaces the world by the one in a bloks3d restart, found in OUT first, then beside the
    /// deck (deck-format.md RRST): TIME = 0, every cell re-detected, no first-step halving from now on.
    fn apply(&self, s: &mut Session) -> Result<(), RunError> {
        use super::session::RestartPayload;
        let name = &self.file.value;
        let Some(path) = s.find_restart(name) else {
            return Err(RunError::cmd(
                "RRST",
                format!(
                    "restart '{name}' not found in {} nor beside the deck in {}",
                    s.out().display(),
                    s.deck_dir.display()
                ),
            ));
        };
        let (_h, p): (_, RestartPayload) = crate::io::restart::read(&path)?;
        let Some(mut w) = p.world else {
            return Err(RunError::cmd(
                "RRST",
                format!("{} holds no world (written before INIT)", path.display()),
            ));
        };
        w.refresh_derived();
        w.mark_restarted();
        w.set_model_choices(s.state.cp_method, s.state.two_d);
        s.state.gradation = p.state.gradation;
        s.state.origin = p.state.origin;
        // The file's capacities, but for the last CNFG size keyword of this stage, which wins
        // (deck-format.md CNFG: the original remembers only that one).
        let mut cap = p.state.capacity;
        match s.state.capacity_given {
            Some((0, v)) => cap.0 = v,
            Some((1, v)) => cap.1 = v,
            Some((_, v)) => cap.2 = v,
            None => {}
        }
        s.state.capacity = cap;
        let weight: f64 = w
            .blocks()
            .iter()
            .filter(|b| b.alive && !b.fixed)
            .map(|b| -b.const_force.z)
            .sum();
        let effect = format!(
            "read {}: {} blocks, {} cycles so far, weight {weight:e} N",
            path.display(),
            w.block_count(),
            w.total_cycles()
        );
        s.world = Some(w);
        if let Some(o) = &mut s.outputs {
            o.legacy()
                .echo(&format!("*** Restart *** weight {weight:.6}"))?;
        }
        s.log("RRST", &effect)
    }
    fn validate(&self, cx: &mut Validate<'_>) {
        if cx.st.initialised {
            let at = cx.at;
            cx.error(
                at,
                "order",
                "RRST after INIT or another RRST in the same deck",
            );
        }
    }
    fn track(&self, st: &mut DeckState) {
        st.initialised = true;
    }
    fn fmt_records(&self, w: &mut DeckWriter) {
        w.comment("restart file to read");
        w.line(&self.file.value);
    }
}

/// The table row.
pub const SPEC: CommandSpec = CommandSpec {
    name: "RRST",
    layer: Layer::Base2005,
    about: "read a restart file (replaces INIT)",
    parse,
    refused: None,
    unparsed: super::Unparsed::Initialises,
    leftover_help: None,
};

#[cfg(test)]
mod tests {
    #[test]
    fn restart_names() {
        assert_eq!(
            super::split_restart_name("rsts7a_200000"),
            Some(("rsts7a", 200000))
        );
        assert_eq!(
            super::split_restart_name("out/rst_s7_0"),
            Some(("rst_s7", 0))
        );
        assert_eq!(super::split_restart_name("rsts7a"), None);
        assert_eq!(super::split_restart_name("_5"), None);
    }
}

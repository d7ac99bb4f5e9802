//! One file per deck command: its typed record, how it is read, how it is checked and how it is
//! written back (`fmt`). [`registry`] holds the name → command table and the deck-level loop
//! (job count, stage after stage, restart bases).
//!
//! Adding a command: write `src/commands/<name>.rs` with a record struct implementing
//! [`Command`] and a `pub const SPEC: CommandSpec`, then add its name to the `commands!` list
//! below (which declares the module and its row of [`COMMANDS`]).
//!
//! **Execution.** Each command's effect is [`Command::apply`], written in the same file as its
//! parser, acting on a [`session::Session`] (the world, the library, the RNG, the outputs). The
//! interpreter (`crate::interp`) walks [`registry::Listing::stages`] and calls it on every
//! [`Node::cmd`].
//!
//! **The rule.** A command never touches the engine's state itself: it reads the world through
//! its accessors (`blocks()`, `params()`, ...) and changes it only through engine methods
//! (`set_timestep_fraction`, `copy_blocks`, `add_materials`, ...), so that every formula has one
//! home and an output can never disagree with the physics. The compiler holds the rule: the
//! world's parts are private to `crate::engine`.

pub mod bc;
pub mod extra_files;
pub mod force_means;
pub mod mech_records;
pub mod model_snapshot;
pub mod progress;
pub mod refused;
pub mod registry;
pub mod session;

/// Declares each command's module and the name → command table, in the table's order (which is
/// the order of suggestions and lists in messages): a new command is its file and one name here.
macro_rules! commands {
    ($($m:ident),* $(,)?; refused: $($r:ident),* $(,)?) => {
        $(pub mod $m;)*
        /// The name → command table: every command file's `SPEC`, then the refused commands.
        pub static COMMANDS: &[CommandSpec] = &[$($m::SPEC,)* $(refused::$r,)*];
    };
}

commands!(
    cnfg, init, rrst, wrst, genb, genm, chng, zvel, runn, abnd, ebnd, mbnd, mblk, cblk, amat, afrc,
    ehbk, skct, ebkr, cmbc, otpc, otsc, afdm, ahfdm, hrtz, wear, plst, brkg, rest, dtbk, ldmp, cdmp,
    pbnd, cptd, volc, runt;
    refused: WSNG, MBLKD, RUNSTATIC, RUNDYNAMIC, APIDCF, ACPM
);

use crate::deck::{DeckWriter, Diag, PResult, Reader, Span, Spanned};
use std::any::Any;
use std::fmt;

pub use registry::{Listing, Node, Stage};
pub use session::{RunError, Session};

/// Which layer of the original program a form belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Layer {
    /// The 2005 base (the thesis era).
    Base2005,
    /// The later additions tagged "liwei" (2015–2017).
    Later2017,
}

/// The dialect a deck is read in (`--dialect`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, clap::ValueEnum)]
pub enum Dialect {
    /// The 2005 base: later commands are unknown, EHBK has no direction line.
    #[value(name = "2005")]
    V2005,
    /// The 2005 base plus the later (liwei) forms.
    #[value(name = "2017")]
    V2017,
    /// Decide per deck: a `// bloks3d-dialect: 2005|2017` comment, else the later forms where the
    /// text is unambiguous (with a warning), else 2005.
    #[default]
    #[value(name = "auto")]
    Auto,
}

impl fmt::Display for Dialect {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Dialect::V2005 => "2005",
            Dialect::V2017 => "2017",
            Dialect::Auto => "auto",
        })
    }
}

/// Equality and downcasting for boxed commands (implemented for every `Command + PartialEq`).
pub trait DynCommand {
    /// The record as `Any`, for [`Node::get`].
    fn as_any(&self) -> &dyn Any;
    /// Value equality with another command (spans ignored).
    fn dyn_eq(&self, other: &dyn Command) -> bool;
}

impl<T: Command + PartialEq> DynCommand for T {
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn dyn_eq(&self, other: &dyn Command) -> bool {
        other
            .as_any()
            .downcast_ref::<T>()
            .is_some_and(|o| o == self)
    }
}

/// A parsed deck command. One implementation per file in `src/commands/`.
pub trait Command: fmt::Debug + Send + Sync + DynCommand + 'static {
    /// Checks the values against what the deck has set up before (validation pass; parsing has
    /// already checked the layout).
    fn validate(&self, cx: &mut Validate<'_>);
    /// Records what the command does to the deck state (materials, blocks, restarts written).
    /// Called after `validate`, and while parsing (so that AMAT knows NMAT).
    fn track(&self, st: &mut DeckState);
    /// Writes the records after the command name in canonical form, with field comments.
    fn fmt_records(&self, w: &mut DeckWriter);
    /// Carries the command out on the session (what the original does, deck-format.md).
    fn apply(&self, s: &mut Session) -> Result<(), RunError>;
    /// The restart file the command reads (RRST): stage naming and validation follow it.
    fn restart_read(&self) -> Option<&Spanned<String>> {
        None
    }
    /// The history tables its BC lists read (bctype 12 FILE, relative to the deck's folder),
    /// so that `check` and `run` read them before the first cycle.
    fn tables_read(&self) -> Vec<&Spanned<String>> {
        Vec::new()
    }
    /// The dialect the record's form is written in, where the two dialects read the command
    /// differently (EHBK with or without its direction line); `None` when they agree.
    fn form_dialect(&self) -> Option<Dialect> {
        None
    }
}

/// What the parser of a command may know about the deck so far.
pub struct ParseCx<'a> {
    /// The dialect asked for.
    pub dialect: Dialect,
    /// Auto mode: the deck holds a later (2017) command or a `bloks3d-dialect: 2017` comment.
    pub later_evidence: bool,
    /// What the commands before have set up.
    pub state: &'a DeckState,
}

/// Reads a command's records (the command name has been read and its line discarded).
pub type ParseFn = fn(&mut Reader<'_>, &ParseCx<'_>) -> PResult<Box<dyn Command>>;

/// One row of the command table.
#[derive(Clone, Copy)]
pub struct CommandSpec {
    /// Name as the original spells it.
    pub name: &'static str,
    /// 2005 base or later addition.
    pub layer: Layer,
    /// One line on what it does.
    pub about: &'static str,
    /// Reads the records.
    pub parse: ParseFn,
    /// `Some(reason)` for a command bloks3d refuses (it is reported, never skipped in silence).
    pub refused: Option<&'static str>,
    /// What validation assumes after the command failed to parse.
    pub unparsed: Unparsed,
    /// Help for numbers left over after the command's records (a form the other dialect reads
    /// differently).
    pub leftover_help: Option<&'static str>,
}

/// What a command that failed to parse would have set up, as validation assumes it, so that one
/// error does not cascade.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unparsed {
    /// It initialises the world (INIT, RRST): the world exists, its counts are unknown.
    Initialises,
    /// It changes no counts (ZVEL, RUNN, CHNG, ...): what was known stays known.
    KeepsCounts,
    /// It may change counts (materials, blocks, masters, boundaries): they become unknown.
    ForgetsCounts,
}

impl fmt::Debug for CommandSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("CommandSpec")
            .field("name", &self.name)
            .finish()
    }
}

/// A count that may be unknown (after RRST of a file this listing does not write).
pub type Known = Option<usize>;

/// What the deck has set up so far, as far as the text tells. Used by validation (index ranges)
/// and by parsers that need it (AMAT needs NMAT, GENM FILE needs each slave's corner count).
#[derive(Clone, Debug)]
pub struct DeckState {
    /// INIT or RRST has run in this stage.
    pub initialised: bool,
    /// Number of materials.
    pub nmat: Known,
    /// Cell grid `IX IY IZ BSIZE`.
    pub grid: Option<(i64, i64, i64, f64)>,
    /// Number of gradation points.
    pub npts: Known,
    /// Block slots (deleted blocks keep their slot).
    pub blocks: Known,
    /// Corner count of each block slot, where the deck says it (GENB FILE, CBLK copies).
    pub block_nc: Vec<Option<usize>>,
    /// The master each block slot joins (GENB FILE's nind; −1 individual), where the deck says
    /// it; kept beside `block_nc`.
    pub block_nind: Vec<Option<i64>>,
    /// Masters.
    pub masters: Known,
    /// Boundary slots.
    pub boundaries: Known,
    /// CNFG capacities (blocks, masters, boundaries).
    pub capacity: (usize, usize, usize),
    /// GENB, GENM or CBLK ran in this stage, so `<base>_0` is written.
    pub wrote_zero: bool,
    /// `(NCYCLE, NRESTART)` of each RUNN in this stage: restarts `<base>_<k·NRESTART>`.
    pub runs: Vec<(u64, u64)>,
    /// RUNTs in this stage: their cycles, so their restarts' numbers, depend on the DT when
    /// they run.
    pub timed_runs: usize,
    /// Blocks generated in this stage (GENB, CBLK; GENM LIBRARY slaves are not known here).
    pub generated: usize,
    /// Masters generated in this stage.
    pub masters_generated: usize,
    /// Cycles run in this stage.
    pub cycles: u64,
    /// Materials added in this stage (INIT, AMAT).
    pub materials_added: usize,
    /// An AFRC request is pending.
    pub afrc_pending: bool,
    /// The dialect EHBK was read in, if any EHBK was seen.
    pub dialect: Dialect,
    /// Material pairs (larger index first) given a normal law by HRTZ or PLST, with the
    /// command, so that a pair given both is reported.
    pub normal_laws: Vec<(i64, i64, &'static str)>,
}

impl Default for DeckState {
    fn default() -> Self {
        DeckState {
            initialised: false,
            nmat: None,
            grid: None,
            npts: None,
            blocks: None,
            block_nc: Vec::new(),
            block_nind: Vec::new(),
            masters: None,
            boundaries: None,
            capacity: session::DEFAULT_CAPACITY,
            wrote_zero: false,
            runs: Vec::new(),
            timed_runs: 0,
            generated: 0,
            masters_generated: 0,
            cycles: 0,
            materials_added: 0,
            afrc_pending: false,
            dialect: Dialect::Auto,
            normal_laws: Vec::new(),
        }
    }
}

impl DeckState {
    /// A fresh process: what a new deck of a listing starts from. `prev` is kept to be restored
    /// by an RRST of a restart the previous deck wrote.
    pub fn new_process(&self) -> DeckState {
        DeckState {
            dialect: self.dialect,
            ..DeckState::default()
        }
    }

    /// True when this stage writes the restart `<base>_<n>`.
    pub fn writes(&self, n: u64) -> bool {
        (n == 0 && self.wrote_zero)
            || (n > 0 && self.timed_runs > 0)
            || self
                .runs
                .iter()
                .any(|&(c, k)| n <= c && runn::restart_due(k, n))
    }

    /// The restart suffixes this stage writes, for messages (at most a few).
    pub fn written_names(&self) -> Vec<String> {
        let mut v = Vec::new();
        if self.wrote_zero {
            v.push("_0".to_string());
        }
        for &(c, k) in &self.runs {
            if k > 0 && c >= k {
                if c / k > 2 {
                    v.push(format!("_{k}, ..., _{}", c / k * k));
                } else {
                    v.extend((1..=c / k).map(|i| format!("_{}", i * k)));
                }
            }
        }
        if self.timed_runs > 0 {
            v.push("_N (a RUNT's N follow its DT)".to_string());
        }
        v
    }

    /// Adds `n` block slots with corner counts `nc` (None where unknown).
    pub fn add_blocks(&mut self, nc: impl IntoIterator<Item = Option<usize>>) {
        let before = self.block_nc.len();
        self.block_nc.extend(nc);
        let added = self.block_nc.len() - before;
        self.block_nind.resize(self.block_nc.len(), None);
        self.blocks = self.blocks.map(|b| b + added);
        self.generated += added;
    }
}

/// The validation context handed to [`Command::validate`].
pub struct Validate<'a> {
    /// The state before this command.
    pub st: &'a DeckState,
    /// Where diagnostics go.
    pub diags: &'a mut Vec<Diag>,
    /// The command being checked.
    pub cmd: &'static str,
    /// The command keyword's span.
    pub at: Span,
}

impl Validate<'_> {
    /// An error about `field` at `span`.
    pub fn error(&mut self, span: Span, field: &str, msg: impl AsRef<str>) {
        self.diags.push(
            Diag::error(span, format!("{}: {field}: {}", self.cmd, msg.as_ref()))
                .with_command(self.cmd)
                .with_field(field),
        );
    }
    /// An error with a hint.
    pub fn error_help(
        &mut self,
        span: Span,
        field: &str,
        msg: impl AsRef<str>,
        help: impl Into<String>,
    ) {
        self.error(span, field, msg);
        if let Some(d) = self.diags.last_mut() {
            d.help = Some(help.into());
        }
    }
    /// A warning about `field` at `span`.
    pub fn warn(&mut self, span: Span, field: &str, msg: impl AsRef<str>) {
        self.diags.push(
            Diag::warning(span, format!("{}: {field}: {}", self.cmd, msg.as_ref()))
                .with_command(self.cmd)
                .with_field(field),
        );
    }
    /// A warning with a hint.
    pub fn warn_help(
        &mut self,
        span: Span,
        field: &str,
        msg: impl AsRef<str>,
        help: impl Into<String>,
    ) {
        self.warn(span, field, msg);
        if let Some(d) = self.diags.last_mut() {
            d.help = Some(help.into());
        }
    }

    /// The command needs INIT or RRST before it.
    pub fn need_init(&mut self) -> bool {
        if !self.st.initialised {
            let at = self.at;
            self.error_help(
                at,
                "order",
                "comes before INIT or RRST",
                "every deck must start its work with INIT (a new sample) or RRST (a restart)",
            );
            return false;
        }
        true
    }

    fn index(&mut self, v: &Spanned<i64>, field: &str, what: &str, n: Known, allow_minus1: bool) {
        if allow_minus1 && v.value == -1 {
            return;
        }
        if v.value < 0 {
            self.error(
                v.span,
                field,
                format!("{what} index {} is negative (indices are 0-based)", v.value),
            );
            return;
        }
        if let Some(n) = n
            && v.value as usize >= n
        {
            let range = if n == 0 {
                "there are none".to_string()
            } else {
                format!("valid: 0 to {}", n - 1)
            };
            self.error_help(
                v.span,
                field,
                format!("{what} index {} is out of range ({range})", v.value),
                format!("indices are 0-based; the deck has {n} {what}s at this point"),
            );
        }
    }
    /// A material index in range.
    pub fn material(&mut self, v: &Spanned<i64>, field: &str) {
        let n = self.st.nmat;
        self.index(v, field, "material", n, false);
    }
    /// A block index in range.
    pub fn block(&mut self, v: &Spanned<i64>, field: &str) {
        let n = self.st.blocks;
        self.index(v, field, "block", n, false);
    }
    /// A boundary index in range.
    pub fn boundary(&mut self, v: &Spanned<i64>, field: &str) {
        let n = self.st.boundaries;
        self.index(v, field, "boundary", n, false);
    }
    /// A master index in range.
    pub fn master(&mut self, v: &Spanned<i64>, field: &str) {
        let n = self.st.masters;
        self.index(v, field, "master", n, false);
    }
    /// A value > 0.
    pub fn positive(&mut self, v: &Spanned<f64>, field: &str) {
        if v.value <= 0.0 {
            self.error(
                v.span,
                field,
                format!("must be positive, found {}", v.value),
            );
        }
    }
    /// A value ≥ 0.
    pub fn non_negative(&mut self, v: &Spanned<f64>, field: &str) {
        if v.value < 0.0 {
            self.error(
                v.span,
                field,
                format!("must not be negative, found {}", v.value),
            );
        }
    }
    /// An integer > 0.
    pub fn positive_int(&mut self, v: &Spanned<i64>, field: &str) {
        if v.value <= 0 {
            self.error(
                v.span,
                field,
                format!("must be positive, found {}", v.value),
            );
        }
    }
    /// A vector that is not zero.
    pub fn nonzero_vec(&mut self, v: &[Spanned<f64>; 3], field: &str) {
        if v.iter().all(|c| c.value == 0.0) {
            let span = v[0].span.join(v[2].span);
            self.error(span, field, "must not be the zero vector");
        }
    }
    /// A friction coefficient: the field holds tan φ (used directly as the coefficient).
    pub fn tan_phi(&mut self, v: &Spanned<f64>, field: &str) {
        if v.value < 0.0 {
            self.error(
                v.span,
                field,
                format!("tan φ must not be negative, found {}", v.value),
            );
        } else if v.value > 1.5 {
            let deg = v.value;
            self.warn_help(
                v.span,
                field,
                format!("{deg} looks like an angle in degrees, but the field holds tan φ (the friction coefficient)"),
                format!("for φ = {deg}° write tan φ = {:.4}", deg.to_radians().tan()),
            );
        }
    }
}

/// Shared parse helper: reads a vector of three reals named `{prefix}x`, `{prefix}y`, `{prefix}z`.
pub fn read_xyz(r: &mut Reader<'_>, names: [&str; 3]) -> PResult<[Spanned<f64>; 3]> {
    r.vec3(names)
}

/// The values of three spanned reals.
pub fn v3(v: &[Spanned<f64>; 3]) -> [f64; 3] {
    [v[0].value, v[1].value, v[2].value]
}

/// Lower-triangle pair label `(i, j)` of record `k` (0-based), the original's INIT order.
pub fn lower_triangle(k: usize) -> (usize, usize) {
    let mut i = 0;
    while (i + 1) * (i + 2) / 2 <= k {
        i += 1;
    }
    (i, k - i * (i + 1) / 2)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The original reads the contact table as a lower triangle by rows:
    /// (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (C source facts, INIT row 3).
    #[test]
    fn lower_triangle_by_rows() {
        let got: Vec<_> = (0..6).map(lower_triangle).collect();
        assert_eq!(got, vec![(0, 0), (1, 0), (1, 1), (2, 0), (2, 1), (2, 2)]);
    }
}

//! The command table and the deck-level loop: the job count, then that many commands; several
//! decks one after another in one listing (each with its own job count); the restart base of each
//! deck (stage). Then the validation pass, the `check` summary and the canonical `fmt` text.

use super::{Command, CommandSpec, DeckState, Dialect, Layer, ParseCx, Unparsed, Validate, rrst};
use crate::deck::number::{self, IntPrefix};
use crate::deck::{DeckWriter, Diag, Reader, SourceFile, Span, Spanned};

pub use super::COMMANDS;

/// The table row of a name as the original spells it.
pub fn lookup(name: &str) -> Option<&'static CommandSpec> {
    COMMANDS.iter().find(|c| c.name == name)
}

/// True for a command name in any case (for hints and error recovery).
pub fn is_command_name(word: &str) -> bool {
    COMMANDS.iter().any(|c| c.name.eq_ignore_ascii_case(word))
}

/// True for a word one edit away from a command name (`RUNM`), not itself a keyword.
pub fn near_command_name(word: &str) -> bool {
    word.len() >= 4
        && word.bytes().all(|b| b.is_ascii_alphabetic())
        && COMMANDS
            .iter()
            .any(|c| crate::deck::edit_distance(&word.to_ascii_uppercase(), c.name) <= 1)
}

/// Options of [`parse`].
#[derive(Clone, Copy, Debug, Default)]
pub struct ParseOptions {
    /// The dialect (`--dialect`).
    pub dialect: Dialect,
}

/// One parsed command: the name as written, its table row, its record.
#[derive(Debug)]
pub struct Node {
    /// The command name as written (`INIT`, or `init` with a warning).
    pub keyword: Spanned<String>,
    /// The table row.
    pub spec: &'static CommandSpec,
    /// The record.
    pub cmd: Box<dyn Command>,
}

impl Node {
    /// The record as its concrete type (`node.get::<init::Init>()`).
    pub fn get<T: Command>(&self) -> Option<&T> {
        self.cmd.as_any().downcast_ref::<T>()
    }
    /// The canonical name.
    pub fn name(&self) -> &'static str {
        self.spec.name
    }
}

impl PartialEq for Node {
    fn eq(&self, other: &Self) -> bool {
        self.spec.name == other.spec.name && self.cmd.dyn_eq(other.cmd.as_ref())
    }
}

/// Where a stage's restart base comes from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum BaseOrigin {
    /// From the RRST that the next stage opens with (`rsts7a_200000` gives `rsts7a`).
    NextRrst(Span),
    /// From the file name (the last stage, or no such RRST).
    FileName,
}

/// One deck of a listing: a job count and its commands.
#[derive(Debug)]
pub struct Stage {
    /// 1-based position in the listing.
    pub number: usize,
    /// The first comment line before the job count (e.g. `Copy Particles`), cut at 60 characters.
    pub title: String,
    /// All comment lines before the job count (kept by `fmt`).
    pub leading_comments: Vec<String>,
    /// The job count as written (None where it was missing).
    pub job_count: Option<Spanned<i64>>,
    /// The commands that parsed (a command that failed to parse is not here; its error is).
    pub commands: Vec<Node>,
    /// Commands read, including those that failed.
    pub commands_read: usize,
    /// Commands that failed to parse: (how many parsed commands came before, its table row).
    /// Validation assumes what its [`CommandSpec::unparsed`] says, so that one error does not
    /// cascade.
    pub failed: Vec<(usize, &'static CommandSpec)>,
    /// The restart base: the original names its restarts `<base>_<cycle>`.
    pub restart_base: String,
    /// Where the base comes from.
    pub base_origin: BaseOrigin,
}

impl PartialEq for Stage {
    /// Job count and commands (title and restart base come from comments and the file name).
    fn eq(&self, other: &Self) -> bool {
        self.job_count == other.job_count && self.commands == other.commands
    }
}

/// A parsed deck file: one or more stages.
#[derive(Debug)]
pub struct Listing {
    /// The file.
    pub source: SourceFile,
    /// The dialect asked for.
    pub dialect: Dialect,
    /// The stages, in order.
    pub stages: Vec<Stage>,
}

impl PartialEq for Listing {
    fn eq(&self, other: &Self) -> bool {
        self.stages == other.stages
    }
}

/// Parse and validation diagnostics of one file.
#[derive(Debug)]
pub struct Checked {
    /// The parsed listing.
    pub listing: Listing,
    /// Everything found, parse and validation, in source order.
    pub diags: Vec<Diag>,
    /// One summary per stage.
    pub summaries: Vec<StageSummary>,
}

impl Checked {
    /// Number of errors.
    pub fn errors(&self) -> usize {
        self.diags.iter().filter(|d| d.is_error()).count()
    }
}

/// What `bloks3d check` prints per stage.
#[derive(Clone, Debug, PartialEq)]
pub struct StageSummary {
    /// 1-based stage number.
    pub number: usize,
    /// The stage's title comment (`Copy Particles`), may be empty.
    pub title: String,
    /// Restart base (run name).
    pub restart_base: String,
    /// Where it comes from.
    pub base_origin: BaseOrigin,
    /// Command names, in order.
    pub commands: Vec<&'static str>,
    /// Materials after the stage (None: unknown).
    pub materials: Option<usize>,
    /// Blocks generated in the stage (GENB, CBLK).
    pub blocks_generated: usize,
    /// Masters generated in the stage.
    pub masters_generated: usize,
    /// Block slots after the stage (None: unknown).
    pub blocks_after: Option<usize>,
    /// Cycles run.
    pub cycles: u64,
    /// Restarts the stage writes.
    pub restarts: Vec<String>,
}

impl std::fmt::Display for StageSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let opt = |v: Option<usize>| v.map_or("?".to_string(), |v| v.to_string());
        let origin = match self.base_origin {
            BaseOrigin::NextRrst(_) => "from the next stage's RRST",
            BaseOrigin::FileName => "from the file name",
        };
        let title = if self.title.is_empty() {
            String::new()
        } else {
            format!(" \"{}\"", self.title)
        };
        write!(
            f,
            "stage {}{title}: run {} (restart base, {}): {} commands [{}]; materials {}; blocks to generate {}{}; blocks after {}; cycles {}; restarts {}",
            self.number,
            self.restart_base,
            origin,
            self.commands.len(),
            self.commands.join(" "),
            opt(self.materials),
            self.blocks_generated,
            if self.masters_generated > 0 {
                format!(" (+{} masters)", self.masters_generated)
            } else {
                String::new()
            },
            opt(self.blocks_after),
            self.cycles,
            if self.restarts.is_empty() {
                "none".to_string()
            } else {
                self.restarts
                    .iter()
                    .map(|r| format!("{}{r}", self.restart_base))
                    .collect::<Vec<_>>()
                    .join(", ")
            }
        )
    }
}

/// Finds a `// bloks3d-dialect: 2005|2017` comment.
fn dialect_directive(text: &str) -> Option<Dialect> {
    text.lines().find_map(|l| {
        let l = l.trim_start().strip_prefix("//")?.trim();
        let v = l.strip_prefix("bloks3d-dialect:")?.trim();
        match v {
            "2005" => Some(Dialect::V2005),
            "2017" => Some(Dialect::V2017),
            _ => None,
        }
    })
}

/// True when a line of the text starts with a later (2017) command name.
fn has_later_command(text: &str) -> bool {
    text.lines().any(|l| {
        let t = l.split_whitespace().next().unwrap_or("");
        lookup(t).is_some_and(|s| s.layer == Layer::Later2017)
    })
}

fn lone_int(tok: &str) -> bool {
    matches!(number::int(tok), IntPrefix::Ok(_, n) if n == tok.len())
}

/// Parses a listing: stage after stage, each a job count and that many commands. Errors do not
/// stop it: it goes on at the next command, so that every error is reported.
pub fn parse(src: &SourceFile, opts: &ParseOptions) -> (Listing, Vec<Diag>) {
    let is_cmd = is_command_name;
    let near = near_command_name;
    let mut r = Reader::new(src, &is_cmd);
    r.set_near_command(&near);
    let mut diags = Vec::new();
    let directive = dialect_directive(&src.text);
    // A `bloks3d-dialect` comment only breaks ties in auto mode (an EHBK whose text fits both
    // forms); the flag itself always wins.
    let dialect = opts.dialect;
    let later_evidence = match directive {
        Some(d) => d == Dialect::V2017,
        None => has_later_command(&src.text),
    };
    let mut state = DeckState {
        dialect,
        ..DeckState::default()
    };
    let mut stages: Vec<Stage> = Vec::new();

    loop {
        r.skip();
        if r.at_eof() {
            break;
        }
        let comments: Vec<String> = r
            .take_comments()
            .into_iter()
            .filter(|c| {
                !c.starts_with("bloks3d-dialect")
                    && !c.starts_with("=====")
                    && !c.eq_ignore_ascii_case("njobs")
            })
            .collect();
        let title = comments
            .iter()
            .find(|c| !c.is_empty())
            .map_or(String::new(), |c| {
                if c.chars().count() > 60 {
                    format!("{}...", c.chars().take(57).collect::<String>())
                } else {
                    c.clone()
                }
            });
        let number = stages.len() + 1;
        // The job count.
        let job_count = match r.peek() {
            Some((_, t)) if lone_int_prefix(t) => {
                r.set_command("");
                r.rec("job count");
                match r.int("njobs") {
                    Ok(v) => {
                        r.end_line();
                        Some(v)
                    }
                    Err(e) => {
                        diags.push(*e);
                        r.recover(false);
                        None
                    }
                }
            }
            Some((span, t)) => {
                if number == 1 || !is_command_name(t) {
                    diags.push(
                        Diag::error(span, format!("expected the job count (the number of commands that follow), found '{t}'"))
                            .with_field("njobs")
                            .with_help("a deck starts with its job count, e.g. '4' on the line before INIT"),
                    );
                    if !is_command_name(t) {
                        r.recover(false);
                    }
                    None
                } else {
                    // More commands after the job count is used up: the original ignores them.
                    let start = span;
                    let before = r.pos();
                    skip_to_next_job_count(&mut r);
                    let end = r.pos().max(before);
                    diags.push(
                        Diag::warning(start, format!("stage {} has used up its job count: the original ignores the commands from here on (to line {})", number - 1, src.line_col(end).0))
                            .with_help("raise that stage's job count if these commands are meant to run"),
                    );
                    continue;
                }
            }
            None => break,
        };
        if number > 1 {
            state = state.new_process_keep();
        }
        let wanted = job_count.as_ref().map(|c| c.value.max(0) as usize);
        let mut stage = Stage {
            number,
            title,
            leading_comments: comments,
            job_count,
            commands: Vec::new(),
            commands_read: 0,
            failed: Vec::new(),
            restart_base: String::new(),
            base_origin: BaseOrigin::FileName,
        };
        if let Some(c) = &job_count
            && c.value <= 0
        {
            diags.push(
                Diag::error(
                    c.span,
                    format!("the job count must be positive, found {}", c.value),
                )
                .with_field("njobs"),
            );
        }
        loop {
            if wanted.is_some_and(|w| stage.commands_read >= w) {
                break;
            }
            r.skip();
            let Some((span, tok)) = r.peek() else {
                if let Some(c) = &job_count {
                    diags.push(
                        Diag::error(
                            c.span,
                            format!(
                                "the job count says {} commands, but the deck ends after {}",
                                c.value, stage.commands_read
                            ),
                        )
                        .with_field("njobs")
                        .with_help(
                            "the original would repeat the last command; lower the job count",
                        ),
                    );
                }
                break;
            };
            if wanted.is_none() && lone_int(tok) && stage.commands_read > 0 {
                break; // the next deck's job count
            }
            if lone_int(tok)
                && !tok.starts_with('-')
                && tok.trim_start_matches('+') != "0"
                && stage.commands_read > 0
            {
                let next_is_cmd = r
                    .lookahead(2)
                    .get(1)
                    .and_then(|l| l.tokens.first())
                    .is_some_and(|t| is_command_name(t.1));
                if next_is_cmd {
                    if let Some(c) = &job_count {
                        diags.push(
                            Diag::error(span, format!("expected command {} of {}, found '{tok}', which looks like the next deck's job count", stage.commands_read + 1, c.value))
                                .with_help(format!("this deck has {} commands: its job count {} is too large", stage.commands_read, c.value)),
                        );
                    }
                    break;
                }
            }
            stage.commands_read += 1;
            let name = match r.word("command") {
                Ok(w) => w,
                Err(e) => {
                    diags.push(*e);
                    break;
                }
            };
            let spec = match lookup(&name.value) {
                Some(s) => Some(s),
                None => match COMMANDS
                    .iter()
                    .find(|c| c.name.eq_ignore_ascii_case(&name.value))
                {
                    Some(s) => {
                        diags.push(
                            Diag::warning(name.span, format!("command written '{}': the original knows only '{}' (names are case-sensitive there); bloks3d reads it as {}", name.value, s.name, s.name))
                                .with_command(s.name),
                        );
                        Some(s)
                    }
                    None => None,
                },
            };
            let Some(spec) = spec else {
                if number::starts_number(&name.value) {
                    let prev = stage
                        .commands
                        .last()
                        .map_or("the previous command", |n| n.spec.name);
                    let mut d = Diag::error(
                        name.span,
                        format!("expected a command name, found the number '{}'", name.value),
                    )
                    .with_label("a command name goes here")
                    .with_field("command")
                    .with_help(format!(
                        "{prev} has more data than it reads, or a count before it is too small"
                    ));
                    if let Some(n) = stage.commands.last() {
                        d.message = format!(
                            "{}: data left over: expected the next command name, found the number '{}'",
                            n.spec.name, name.value
                        );
                        d = d.with_command(n.spec.name);
                        if let Some(h) = n.spec.leftover_help {
                            d.help = Some(h.into());
                        }
                    }
                    diags.push(d);
                    r.end_line();
                    r.recover(wanted.is_some_and(|w| stage.commands_read >= w));
                    continue;
                }
                let mut d = Diag::error(name.span, format!("unknown command '{}'", name.value))
                    .with_label("not a BLOKS3D command")
                    .with_field("command");
                let near = crate::deck::nearest(&name.value, COMMANDS.iter().map(|c| c.name));
                d = match near {
                    Some(n) => d.with_help(format!("did you mean '{n}'?")),
                    None => d.with_help(format!(
                        "the commands are {}",
                        COMMANDS
                            .iter()
                            .map(|c| c.name)
                            .collect::<Vec<_>>()
                            .join(", ")
                    )),
                };
                diags.push(d);
                r.end_line();
                r.recover(wanted.is_some_and(|w| stage.commands_read >= w));
                continue;
            };
            r.set_command(spec.name);
            r.end_line();
            if spec.layer == Layer::Later2017 && dialect == Dialect::V2005 {
                diags.push(
                    Diag::error(
                        name.span,
                        format!(
                            "{} is a later (2017, liwei) command, unknown in the 2005 dialect",
                            spec.name
                        ),
                    )
                    .with_command(spec.name)
                    .with_help("pass --dialect 2017 (or auto) to read later commands"),
                );
                r.recover(wanted.is_some_and(|w| stage.commands_read >= w));
                continue;
            }
            if let Some(reason) = spec.refused {
                diags.push(
                    Diag::error(name.span, format!("{}: refused: {reason}", spec.name))
                        .with_command(spec.name)
                        .with_label("not carried out by bloks3d")
                        .with_help("remove it, or run this deck with the original program"),
                );
                r.recover(wanted.is_some_and(|w| stage.commands_read >= w));
                continue;
            }
            let cx = ParseCx {
                dialect,
                later_evidence,
                state: &state,
            };
            match (spec.parse)(&mut r, &cx) {
                Ok(cmd) => {
                    if let Some(file) = cmd.restart_read() {
                        let continues = stage.commands.is_empty()
                            && number > 1
                            && rrst::split_restart_name(&file.value).is_some();
                        if !continues {
                            forget_counts(&mut state);
                        }
                    }
                    cmd.track(&mut state);
                    stage.commands.push(Node {
                        keyword: name,
                        spec,
                        cmd,
                    });
                }
                Err(e) => {
                    diags.push(*e);
                    stage.failed.push((stage.commands.len(), spec));
                    after_failure(&mut state, spec);
                    r.recover(wanted.is_some_and(|w| stage.commands_read >= w));
                }
            }
            diags.append(&mut r.warnings);
        }
        diags.append(&mut r.warnings);
        stages.push(stage);
    }
    diags.append(&mut r.warnings);
    if stages.is_empty() {
        diags.push(
            Diag::error(
                Span::new(0, 0),
                "the file holds no deck (no job count and no command)",
            )
            .with_field("njobs"),
        );
    }
    name_stages(src, &mut stages);
    (
        Listing {
            source: src.clone(),
            dialect,
            stages,
        },
        diags,
    )
}

fn lone_int_prefix(tok: &str) -> bool {
    !matches!(number::int(tok), IntPrefix::None) && !tok.contains(['.', 'e', 'E', 'd', 'D'])
}

/// After the job count is used up: skips to the next line that holds a lone integer followed by
/// a command line (the next deck), or to the end.
fn skip_to_next_job_count(r: &mut Reader<'_>) {
    let lines = r.lookahead(usize::MAX);
    for w in lines.windows(2) {
        let a = &w[0];
        if a.tokens.len() == 1
            && lone_int(a.tokens[0].1)
            && w[1].tokens.first().is_some_and(|t| is_command_name(t.1))
        {
            r.set_pos(a.start);
            return;
        }
    }
    r.set_pos(r.source().text.len());
}

impl DeckState {
    /// The state a new deck of the listing starts from. The counts are kept (an RRST of a
    /// restart the previous deck wrote restores them; see [`restore_or_forget`]).
    fn new_process_keep(&self) -> DeckState {
        let mut s = self.clone();
        s.initialised = false;
        s.capacity = DeckState::default().capacity;
        s.wrote_zero = false;
        s.runs.clear();
        s.timed_runs = 0;
        s.generated = 0;
        s.masters_generated = 0;
        s.cycles = 0;
        s.materials_added = 0;
        s.afrc_pending = false;
        s
    }
}

/// Names each stage: its restart base is the base of the RRST the next stage opens with, else
/// the file's stem (with `-<n>` for a stage that is not the last).
fn name_stages(src: &SourceFile, stages: &mut [Stage]) {
    let stem = src.stem();
    let count = stages.len();
    let next_bases: Vec<Option<(String, Span)>> = (0..count)
        .map(|i| {
            let next = stages.get(i + 1)?;
            let file = next.commands.first()?.cmd.restart_read()?;
            let (base, _) = rrst::split_restart_name(&file.value)?;
            Some((base.to_string(), file.span))
        })
        .collect();
    for (i, st) in stages.iter_mut().enumerate() {
        match &next_bases[i] {
            Some((b, span)) => {
                st.restart_base = b.clone();
                st.base_origin = BaseOrigin::NextRrst(*span);
            }
            None => {
                st.restart_base = if i + 1 == count {
                    stem.clone()
                } else {
                    format!("{stem}-{}", i + 1)
                };
                st.base_origin = BaseOrigin::FileName;
            }
        }
    }
}

/// Restores or forgets what an RRST reads: a restart the previous deck of this listing writes
/// keeps the counts; any other file makes them unknown.
fn restore_or_forget(
    state: &mut DeckState,
    prev: Option<&DeckState>,
    file: &Spanned<String>,
    prev_base: Option<&str>,
    diags: &mut Vec<Diag>,
) {
    let matched = match (prev, rrst::split_restart_name(&file.value), prev_base) {
        (Some(p), Some((base, n)), Some(pb)) if base == pb => {
            if !p.writes(n) {
                diags.push(
                    Diag::warning(
                        file.span,
                        format!(
                            "RRST: file: the previous stage does not write '{}': it writes {}",
                            file.value,
                            {
                                let w = p.written_names();
                                if w.is_empty() {
                                    "no restart".to_string()
                                } else {
                                    w.iter()
                                        .map(|s| format!("{base}{s}"))
                                        .collect::<Vec<_>>()
                                        .join(", ")
                                }
                            }
                        ),
                    )
                    .with_command("RRST")
                    .with_field("file"),
                );
            }
            true
        }
        _ => false,
    };
    if !matched {
        forget_counts(state);
    }
}

/// After a command that failed to parse: what it would have set up, as its table row says.
fn after_failure(state: &mut DeckState, spec: &CommandSpec) {
    match spec.unparsed {
        Unparsed::Initialises => {
            state.initialised = true;
            forget_counts(state);
        }
        Unparsed::ForgetsCounts => forget_counts(state),
        Unparsed::KeepsCounts => {}
    }
}

/// After an RRST of a file this listing does not write: nothing is known.
fn forget_counts(state: &mut DeckState) {
    state.nmat = None;
    state.grid = None;
    state.npts = None;
    state.blocks = None;
    state.block_nc.clear();
    state.block_nind.clear();
    state.masters = None;
    state.boundaries = None;
}

/// The validation pass: every command's checks, in order, with the state it sees.
pub fn validate(listing: &Listing) -> (Vec<Diag>, Vec<StageSummary>) {
    let mut diags = Vec::new();
    let mut summaries = Vec::new();
    let mut state = DeckState {
        dialect: listing.dialect,
        ..DeckState::default()
    };
    let mut prev: Option<DeckState> = None;
    for (si, stage) in listing.stages.iter().enumerate() {
        if si > 0 {
            state = state.new_process_keep();
        }
        for (ci, node) in stage.commands.iter().enumerate() {
            for &(_, spec) in stage.failed.iter().filter(|f| f.0 == ci) {
                after_failure(&mut state, spec);
            }
            if let Some(rr) = node.cmd.restart_read() {
                let prev_base = si
                    .checked_sub(1)
                    .map(|p| listing.stages[p].restart_base.as_str());
                if ci == 0 {
                    restore_or_forget(&mut state, prev.as_ref(), rr, prev_base, &mut diags);
                } else {
                    restore_or_forget(&mut state, None, rr, None, &mut diags);
                }
            }
            let mut cx = Validate {
                st: &state,
                diags: &mut diags,
                cmd: node.spec.name,
                at: node.keyword.span,
            };
            node.cmd.validate(&mut cx);
            node.cmd.track(&mut state);
        }
        for &(_, spec) in stage.failed.iter().filter(|f| f.0 == stage.commands.len()) {
            after_failure(&mut state, spec);
        }
        summaries.push(StageSummary {
            number: stage.number,
            title: stage.title.clone(),
            restart_base: stage.restart_base.clone(),
            base_origin: stage.base_origin.clone(),
            commands: stage.commands.iter().map(|n| n.spec.name).collect(),
            materials: state.nmat,
            blocks_generated: state.generated,
            masters_generated: state.masters_generated,
            blocks_after: state.blocks,
            cycles: state.cycles,
            restarts: state.written_names(),
        });
        prev = Some(state.clone());
    }
    (diags, summaries)
}

/// Parses and validates one file.
pub fn check(src: &SourceFile, opts: &ParseOptions) -> Checked {
    let (listing, mut diags) = parse(src, opts);
    let (vd, summaries) = validate(&listing);
    diags.extend(vd);
    crate::deck::hygiene::review(src, &mut diags);
    diags.sort_by_key(|d| (d.span.start, d.severity));
    Checked {
        listing,
        diags,
        summaries,
    }
}

/// The canonical text of a listing: each stage's title and job count, each command on its own
/// line, its records one per line under `//` comments naming the fields.
pub fn fmt_listing(listing: &Listing) -> String {
    let mut w = DeckWriter::new();
    let uses_later = listing.stages.iter().any(|s| {
        s.commands.iter().any(|n| {
            n.spec.layer == Layer::Later2017 || n.cmd.form_dialect() == Some(Dialect::V2017)
        })
    });
    let uses_2005_form = listing.stages.iter().any(|s| {
        s.commands
            .iter()
            .any(|n| n.cmd.form_dialect() == Some(Dialect::V2005))
    });
    if uses_later || listing.dialect == Dialect::V2017 {
        w.comment("bloks3d-dialect: 2017");
    } else if uses_2005_form || listing.dialect == Dialect::V2005 {
        w.comment("bloks3d-dialect: 2005");
    }
    for (i, st) in listing.stages.iter().enumerate() {
        if i > 0 {
            w.line("");
        }
        w.comment(format!(
            "===== stage {}: restart base {} =====",
            st.number, st.restart_base
        ));
        for c in &st.leading_comments {
            w.comment(c);
        }
        w.comment("njobs");
        w.line(
            st.job_count
                .as_ref()
                .map_or(st.commands.len() as i64, |c| c.value)
                .to_string(),
        );
        for n in &st.commands {
            w.line(n.spec.name);
            n.cmd.fmt_records(&mut w);
        }
    }
    w.finish()
}

/// The deck front end's fuzz property (the libFuzzer target in `fuzz/` and
/// `tests/fuzz_decks.rs` both check it): parse, validate, render and fmt never panic, in every
/// dialect; and where `data` parses without error, `parse(fmt(x)) == parse(x)`. `Err` names what
/// broke.
pub fn front_end_property(data: &[u8]) -> Result<(), String> {
    let text = String::from_utf8_lossy(data).into_owned();
    let src = SourceFile::new("fuzz.deck", text);
    for dialect in [Dialect::Auto, Dialect::V2005, Dialect::V2017] {
        let opts = ParseOptions { dialect };
        let checked = check(&src, &opts);
        let _ = crate::deck::render_all(&checked.diags, &src, false);
        let (listing, diags) = parse(&src, &opts);
        if diags.iter().any(|d| d.is_error()) {
            continue;
        }
        let again = SourceFile::new("fuzz.deck", fmt_listing(&listing));
        let (back, d2) = parse(&again, &opts);
        if d2.iter().any(|d| d.is_error()) {
            return Err(format!(
                "{dialect}: fmt output does not parse:\n{}",
                again.text
            ));
        }
        if back != listing {
            return Err(format!(
                "{dialect}: parse(fmt(x)) != parse(x)\n{}",
                again.text
            ));
        }
    }
    Ok(())
}

//! The cursor over a deck's text that command files read their records with.
//!
//! It follows the original program's `fscanf` + `fgets` reading: a field read skips white space
//! (line breaks included) and takes the number prefix of the next token; [`Reader::end_line`] is
//! the original's discard of the rest of the line. Errors carry the command, the record and the
//! field being read, so every message says what was expected where.

use super::number::{self, IntPrefix};
use super::{Diag, SourceFile, Span, Spanned};

/// The result of a read: the value, or an error diagnostic (boxed: diagnostics are large).
pub type PResult<T> = Result<T, Box<Diag>>;

/// Largest count bloks3d accepts for any looped group (the original's capacities are far below).
pub const MAX_COUNT: i64 = 10_000_000;

/// One lookahead line: where it starts, and its tokens up to any `//` comment.
#[derive(Debug, Clone)]
pub struct PeekLine<'a> {
    /// Byte offset of the line's first token.
    pub start: usize,
    /// The tokens and their spans.
    pub tokens: Vec<(Span, &'a str)>,
}

/// A cursor over one deck file.
pub struct Reader<'a> {
    src: &'a SourceFile,
    text: &'a str,
    pos: usize,
    /// Set by a tolerant skip of a rest of line; cleared by every token read. While set, the next
    /// [`Reader::end_line`] has nothing left to discard.
    skipped_tail: bool,
    command: String,
    record: Option<String>,
    hint: Option<String>,
    is_command: &'a dyn Fn(&str) -> bool,
    near_command: Option<&'a dyn Fn(&str) -> bool>,
    comments: Vec<String>,
    /// Warnings and notes collected while reading.
    pub warnings: Vec<Diag>,
}

fn is_space(c: u8) -> bool {
    matches!(c, b' ' | b'\t' | b'\r' | b'\n' | 0x0b | 0x0c)
}

impl<'a> Reader<'a> {
    /// A reader at the start of `src`. `is_command` tells whether a word is a command name (used
    /// for hints and for error recovery; the reader itself knows no command).
    pub fn new(src: &'a SourceFile, is_command: &'a dyn Fn(&str) -> bool) -> Self {
        Reader {
            src,
            text: &src.text,
            pos: 0,
            skipped_tail: false,
            command: String::new(),
            record: None,
            hint: None,
            is_command,
            near_command: None,
            comments: Vec::new(),
            warnings: Vec::new(),
        }
    }

    /// Also stops error recovery at a line that holds only a word like a misspelt command name
    /// (`RUNM`), so that its own error is reported.
    pub fn set_near_command(&mut self, f: &'a dyn Fn(&str) -> bool) {
        self.near_command = Some(f);
    }

    /// The source being read.
    pub fn source(&self) -> &'a SourceFile {
        self.src
    }
    /// The byte offset of the cursor.
    pub fn pos(&self) -> usize {
        self.pos
    }
    /// Moves the cursor (used to re-read a span, e.g. a deferred GENM FILE body).
    pub fn set_pos(&mut self, pos: usize) {
        self.pos = pos.min(self.text.len());
        self.skipped_tail = false;
    }
    /// An empty span at the cursor.
    pub fn here(&self) -> Span {
        Span::new(self.pos, self.pos)
    }

    // ----- context for messages ---------------------------------------------------------------

    /// Names the command being read (`INIT`); clears the record.
    pub fn set_command(&mut self, name: &str) {
        self.command = name.to_string();
        self.record = None;
        self.hint = None;
    }
    /// True when `word` is a command name (the hook given to [`Reader::new`]).
    pub fn is_command_name(&self, word: &str) -> bool {
        (self.is_command)(word)
    }
    /// The command being read.
    pub fn command(&self) -> &str {
        &self.command
    }
    /// Names the record being read (`contact record 5 of 6 (materials 2 and 1)`).
    pub fn rec(&mut self, record: impl Into<String>) {
        self.record = Some(record.into());
        self.hint = None;
    }
    /// Names the record and gives a hint for errors inside it.
    pub fn rec_hint(&mut self, record: impl Into<String>, hint: impl Into<String>) {
        self.record = Some(record.into());
        self.hint = Some(hint.into());
    }

    fn prefix(&self) -> String {
        match &self.record {
            Some(r) if !self.command.is_empty() => format!("{}: {}: ", self.command, r),
            Some(r) => format!("{r}: "),
            None if !self.command.is_empty() => format!("{}: ", self.command),
            None => String::new(),
        }
    }

    /// An error at `span` whose message starts with the command and record.
    pub fn error(&self, span: Span, message: impl AsRef<str>) -> Box<Diag> {
        let mut d = Diag::error(span, format!("{}{}", self.prefix(), message.as_ref()));
        if !self.command.is_empty() {
            d = d.with_command(&self.command);
        }
        if let Some(h) = &self.hint {
            d = d.with_help(h);
        }
        Box::new(d)
    }
    /// Marks the last warning as a split number ([`super::hygiene::SPLIT_NUMBER`]).
    fn mark_split_number(&mut self) {
        if let Some(d) = self.warnings.last_mut() {
            d.code = Some(super::hygiene::SPLIT_NUMBER);
        }
    }
    /// A warning at `span` whose message starts with the command and record.
    pub fn warn(&mut self, span: Span, message: impl AsRef<str>) {
        let mut d = Diag::warning(span, format!("{}{}", self.prefix(), message.as_ref()));
        if !self.command.is_empty() {
            d = d.with_command(&self.command);
        }
        self.warnings.push(d);
    }

    /// `CMD: record: expected WHAT for FIELD, found 'TOKEN'`, with a hint.
    pub fn expected(&self, what: &str, field: &str, span: Span, found: Option<&str>) -> Box<Diag> {
        let found_text = match found {
            Some(t) => format!("'{t}'"),
            None => "the end of the file".to_string(),
        };
        let mut d = self.error(
            span,
            format!("expected {what} for {field}, found {found_text}"),
        );
        d.field = Some(field.to_string());
        d.label = Some(format!("expected {what} ({field})"));
        let hint = match found {
            None => Some(format!(
                "the deck ends inside {}; a count before this record may be too large",
                if self.command.is_empty() {
                    "the job list"
                } else {
                    &self.command
                }
            )),
            Some(t) if (self.is_command)(t) => Some(format!(
                "'{t}' is a command name: the {} data ends early here; check the counts that \
                 come before this record",
                self.command
            )),
            Some(t) if t.starts_with('(') => Some(
                "text such as '(contact 1 to 1)' is allowed only after a complete record".into(),
            ),
            _ => None,
        };
        if let Some(h) = hint {
            d.help = Some(match d.help.take() {
                Some(rec) => format!("{h}. {rec}"),
                None => h,
            });
        }
        d
    }

    // ----- white space, comments, tokens ------------------------------------------------------

    fn at_line_start(&self, p: usize) -> bool {
        p == 0 || self.text.as_bytes().get(p - 1) == Some(&b'\n')
    }

    fn is_comment_at(&self, p: usize) -> bool {
        let rest = &self.text.as_bytes()[p..];
        rest.starts_with(b"//") || (self.at_line_start(p) && rest.first() == Some(&b'/'))
    }

    fn line_end(&self, p: usize) -> usize {
        self.text[p..].find('\n').map_or(self.text.len(), |i| p + i)
    }

    /// Skips white space and comments from `p`; collects the comments' text if asked.
    fn skip_from(&self, mut p: usize, mut comments: Option<&mut Vec<String>>) -> usize {
        let b = self.text.as_bytes();
        loop {
            while p < b.len() && is_space(b[p]) {
                p += 1;
            }
            if p < b.len() && self.is_comment_at(p) {
                let e = self.line_end(p);
                if let Some(c) = comments.as_deref_mut() {
                    c.push(self.text[p..e].trim_start_matches('/').trim().to_string());
                }
                p = e;
            } else {
                return p;
            }
        }
    }

    fn token_end(&self, p: usize) -> usize {
        let b = self.text.as_bytes();
        let mut e = p;
        while e < b.len() && !is_space(b[e]) {
            e += 1;
        }
        e
    }

    /// Skips white space and comments, remembering the comments (see [`Reader::take_comments`]).
    pub fn skip(&mut self) {
        let mut c = std::mem::take(&mut self.comments);
        self.pos = self.skip_from(self.pos, Some(&mut c));
        self.comments = c;
    }

    /// The comment lines skipped since the last token, oldest first; clears them.
    pub fn take_comments(&mut self) -> Vec<String> {
        std::mem::take(&mut self.comments)
    }

    /// True when only white space and comments are left.
    pub fn at_eof(&self) -> bool {
        self.skip_from(self.pos, None) >= self.text.len()
    }

    /// The next token (after white space and comments), without moving.
    pub fn peek(&self) -> Option<(Span, &'a str)> {
        let p = self.skip_from(self.pos, None);
        let e = self.token_end(p);
        (e > p).then(|| (Span::new(p, e), &self.text[p..e]))
    }

    /// Takes the next token as it is.
    fn take_token(&mut self) -> Option<(Span, &'a str)> {
        self.skip();
        let p = self.pos;
        let e = self.token_end(p);
        if e == p {
            return None;
        }
        self.pos = e;
        self.skipped_tail = false;
        self.comments.clear();
        Some((Span::new(p, e), &self.text[p..e]))
    }

    /// The next non-blank, non-comment lines from the cursor (the rest of the current line first,
    /// if it holds a token), at most `n`.
    pub fn lookahead(&self, n: usize) -> Vec<PeekLine<'a>> {
        let mut out = Vec::new();
        let mut p = self.pos;
        while out.len() < n && p < self.text.len() {
            let e = self.line_end(p);
            let mut toks = Vec::new();
            let mut q = p;
            loop {
                while q < e && is_space(self.text.as_bytes()[q]) {
                    q += 1;
                }
                if q >= e || self.is_comment_at(q) {
                    break;
                }
                let te = self.token_end(q).min(e);
                toks.push((Span::new(q, te), &self.text[q..te]));
                q = te;
            }
            if let Some(first) = toks.first() {
                out.push(PeekLine {
                    start: first.0.start,
                    tokens: toks,
                });
            }
            p = e + 1;
        }
        out
    }

    // ----- field reads ------------------------------------------------------------------------

    /// Reads a C `int` field. Like `scanf("%d")`, a token such as `0.0253` gives 0 and leaves
    /// `.0253` for the next field (with a warning).
    pub fn int(&mut self, field: &str) -> PResult<Spanned<i64>> {
        let Some((span, tok)) = self.peek() else {
            return Err(self.expected("an integer", field, self.eof_span(), None));
        };
        match number::int(tok) {
            IntPrefix::Ok(v, len) => {
                self.take_token();
                let s = Span::new(span.start, span.start + len);
                self.pos = s.end;
                if len < tok.len() {
                    self.warn(
                        span,
                        format!(
                            "integer field {field} written as '{tok}': read as {v} and '{}' is \
                             left for the next field, as the original's scanf does",
                            &tok[len..]
                        ),
                    );
                    self.mark_split_number();
                }
                Ok(Spanned::new(v, s))
            }
            IntPrefix::OutOfRange(_) => {
                let mut e = self.expected("an integer within a C int", field, span, Some(tok));
                e.label = Some("out of range".into());
                Err(e)
            }
            IntPrefix::None => Err(self.expected("an integer", field, span, Some(tok))),
        }
    }

    /// Reads a count: an integer in `0..=max` (a negative count makes no sense for a loop).
    pub fn count(&mut self, field: &str, max: i64) -> PResult<Spanned<usize>> {
        let v = self.int(field)?;
        if v.value < 0 || v.value > max.min(MAX_COUNT) {
            let mut e = self.error(
                v.span,
                format!(
                    "expected a count from 0 to {} for {field}, found {}",
                    max.min(MAX_COUNT),
                    v.value
                ),
            );
            e.field = Some(field.to_string());
            return Err(e);
        }
        Ok(Spanned::new(v.value as usize, v.span))
    }

    /// Reads a real field (`%lf`): the longest number prefix of the next token.
    pub fn real(&mut self, field: &str) -> PResult<Spanned<f64>> {
        let Some((span, tok)) = self.peek() else {
            return Err(self.expected("a number", field, self.eof_span(), None));
        };
        match number::real(tok) {
            Some((v, len)) => {
                self.take_token();
                let s = Span::new(span.start, span.start + len);
                self.pos = s.end;
                if len < tok.len() {
                    self.warn(
                        span,
                        format!(
                            "number field {field} written as '{tok}': read as {v} and '{}' is \
                             left for the next field, as the original's scanf does",
                            &tok[len..]
                        ),
                    );
                    self.mark_split_number();
                }
                Ok(Spanned::new(v, s))
            }
            None => Err(self.expected("a number", field, span, Some(tok))),
        }
    }

    /// Reads three reals (a vector).
    pub fn vec3(&mut self, fields: [&str; 3]) -> PResult<[Spanned<f64>; 3]> {
        Ok([
            self.real(fields[0])?,
            self.real(fields[1])?,
            self.real(fields[2])?,
        ])
    }

    /// Reads one word (`%s`): a file name or a keyword.
    pub fn word(&mut self, field: &str) -> PResult<Spanned<String>> {
        match self.take_token() {
            Some((s, t)) => Ok(Spanned::new(t.to_string(), s)),
            None => Err(self.expected("a word", field, self.eof_span(), None)),
        }
    }

    /// Reads a keyword from `choices`. The original matches exactly; bloks3d also accepts any
    /// case, with a warning. An unknown word is an error that suggests the nearest keyword.
    pub fn keyword(&mut self, field: &str, choices: &[&str]) -> PResult<(usize, Spanned<String>)> {
        let Some((span, tok)) = self.peek() else {
            return Err(self.expected(
                &format!("one of {}", choices.join(", ")),
                field,
                self.eof_span(),
                None,
            ));
        };
        if let Some(i) = choices.iter().position(|c| *c == tok) {
            self.take_token();
            return Ok((i, Spanned::new(tok.to_string(), span)));
        }
        if let Some(i) = choices.iter().position(|c| c.eq_ignore_ascii_case(tok)) {
            self.take_token();
            self.warn(
                span,
                format!(
                    "{field} written '{tok}': the original accepts only '{}'; bloks3d reads it as \
                     '{}'",
                    choices[i], choices[i]
                ),
            );
            return Ok((i, Spanned::new(choices[i].to_string(), span)));
        }
        let mut e = self.expected(
            &format!("one of {}", choices.join(", ")),
            field,
            span,
            Some(tok),
        );
        if let Some(n) = super::nearest(tok, choices.iter().copied()) {
            e.help = Some(format!("did you mean '{n}'?"));
        }
        Err(e)
    }

    /// Where an "end of the file" error points: the last character of the text that is not
    /// white space (so that the snippet shows it).
    fn eof_span(&self) -> Span {
        let b = self.text.as_bytes();
        let mut n = b.len();
        while n > 0 && is_space(b[n - 1]) {
            n -= 1;
        }
        let start = self.text[..n].char_indices().last().map_or(0, |(i, _)| i);
        Span::new(start, n.max(start))
    }

    // ----- ends of records and lines ----------------------------------------------------------

    /// The original's discard: throws away the rest of the current line (after the group's last
    /// value). A rest that starts with a number is reported, since the original ignores it.
    /// At the start of a line (a group that read no value) the original's `fgets` takes the whole
    /// next line; so does this, with a warning.
    pub fn end_line(&mut self) {
        if self.skipped_tail {
            self.skipped_tail = false;
            return;
        }
        let p = self.pos;
        let e = self.line_end(p);
        let rest = self.text[p..e].trim();
        if self.at_line_start(p) && p < self.text.len() {
            if !rest.is_empty() && !rest.starts_with('/') {
                self.warn(
                    Span::new(p, e),
                    format!(
                        "this group read no value, so the original's end-of-line discard \
                         throws away this whole line: '{rest}'"
                    ),
                );
            }
        } else if let Some(first) = rest.split_whitespace().next()
            && number::starts_number(first)
        {
            let s = p + self.text[p..e].find(first).unwrap_or(0);
            self.warn(
                Span::new(s, e),
                format!(
                    "'{rest}' after the end of the record is ignored, as the original ignores \
                     the rest of the line"
                ),
            );
        }
        self.pos = (e + 1).min(self.text.len());
    }

    /// The tolerant rule, between records of a group: if the rest of the line is text that is
    /// not a number (`(contact 1 to 1)`, `// note`), skip it; a number stays to be read.
    pub fn end_record(&mut self) {
        let b = self.text.as_bytes();
        let mut p = self.pos;
        while p < b.len() && matches!(b[p], b' ' | b'\t' | b'\r') {
            p += 1;
        }
        if p >= b.len() || b[p] == b'\n' {
            return;
        }
        let e = self.token_end(p);
        if !self.is_comment_at(p) && number::starts_number(&self.text[p..e]) {
            return;
        }
        self.pos = (self.line_end(p) + 1).min(self.text.len());
        self.skipped_tail = true;
    }

    /// Takes the lines from the cursor up to (not including) the next line that starts with a
    /// command name, as tokens (comments dropped). Used to keep a record body that cannot be read
    /// yet (GENM FILE whose slave corner counts come from the library).
    ///
    /// A line holding one positive integer just before a command line is taken as the next
    /// deck's job count, and stops the body too.
    pub fn take_lines_until_command(&mut self) -> Vec<Vec<Spanned<String>>> {
        let mut out = Vec::new();
        let lines = self.lookahead(usize::MAX);
        let starts_cmd = |l: Option<&PeekLine<'_>>| {
            l.and_then(|l| l.tokens.first())
                .is_some_and(|t| (self.is_command)(t.1))
        };
        for (i, l) in lines.iter().enumerate() {
            let job_count = l.tokens.len() == 1
                && matches!(number::int(l.tokens[0].1), IntPrefix::Ok(v, n) if v > 0 && n == l.tokens[0].1.len())
                && starts_cmd(lines.get(i + 1));
            if starts_cmd(Some(l)) || job_count {
                self.pos = l.start;
                self.skipped_tail = false;
                return out;
            }
            out.push(
                l.tokens
                    .iter()
                    .map(|(s, t)| Spanned::new(t.to_string(), *s))
                    .collect(),
            );
        }
        self.pos = self.text.len();
        out
    }

    // ----- recovery ---------------------------------------------------------------------------

    /// After an error: moves to the next line that starts with a command name, so that later
    /// errors are reported too. When `stage_complete` (the job count is used up), a lone integer
    /// line just before that command is taken as the next deck's job count and recovery stops
    /// there instead.
    pub fn recover(&mut self, stage_complete: bool) {
        let here = self.skip_from(self.pos, None);
        let mut line_start = here;
        while line_start > 0 && self.text.as_bytes()[line_start - 1] != b'\n' {
            line_start -= 1;
        }
        let mut p = line_start;
        let mut pending_int: Option<usize> = None;
        let mut first = true;
        while p < self.text.len() {
            let e = self.line_end(p);
            let ls = self.skip_from(p, None).min(e.max(p));
            let toks: Vec<&str> = if ls >= e || self.is_comment_at(ls) {
                Vec::new()
            } else {
                let line = &self.text[ls..e];
                let cut = line.find("//").unwrap_or(line.len());
                line[..cut].split_whitespace().collect()
            };
            let usable = !first || ls >= here;
            first = false;
            if let Some(&t0) = toks.first()
                && usable
            {
                let near = toks.len() == 1 && self.near_command.is_some_and(|f| f(t0));
                if (self.is_command)(t0) || near {
                    self.pos = match pending_int {
                        Some(ip) if stage_complete => ip,
                        _ => ls,
                    };
                    self.skipped_tail = false;
                    return;
                }
                let lone_int = toks.len() == 1
                    && matches!(number::int(t0), IntPrefix::Ok(_, l) if l == t0.len());
                pending_int = if lone_int { Some(ls) } else { None };
            }
            p = e + 1;
        }
        self.pos = self.text.len();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn never(_: &str) -> bool {
        false
    }
    fn cmds(w: &str) -> bool {
        matches!(w, "INIT" | "ABND" | "RUNN")
    }

    /// Numbers are read across line breaks; the rest of the line is discarded where asked.
    #[test]
    fn fscanf_like_reading() {
        let src = SourceFile::new("t", "1 2\n3 junk\n4 (note)\n5\n");
        let mut r = Reader::new(&src, &never);
        assert_eq!(r.int("a").map(|v| v.value), Ok(1));
        assert_eq!(r.int("b").map(|v| v.value), Ok(2));
        assert_eq!(r.int("c").map(|v| v.value), Ok(3));
        r.end_line();
        assert_eq!(r.int("d").map(|v| v.value), Ok(4));
        r.end_record();
        r.end_line(); // nothing more to discard after the tolerant skip
        assert_eq!(r.int("e").map(|v| v.value), Ok(5));
    }

    /// The appendix's `2000000 1000000 0 (contact 1 to 1)` reads three numbers.
    #[test]
    fn annotation_after_record_is_skipped() {
        let src = SourceFile::new(
            "t",
            "2000000 1000000 0 (contact 1 to 1)\n7 8 9 (contact 1 to 2)\n",
        );
        let mut r = Reader::new(&src, &never);
        for _ in 0..2 {
            r.real("kn").ok();
            r.real("ks").ok();
            r.real("tanphi").ok();
            r.end_record();
        }
        assert!(r.at_eof());
        // Three records on one line are also fine (numbers stay).
        let src = SourceFile::new("t", "1 2 3 4 5 6\n");
        let mut r = Reader::new(&src, &never);
        r.real("a").ok();
        r.real("b").ok();
        r.real("c").ok();
        r.end_record();
        assert_eq!(r.real("d").map(|v| v.value), Ok(4.0));
    }

    /// Column-1 `/` lines and `//` tokens anywhere are comments; an indented absolute path is not.
    #[test]
    fn comments() {
        let src = SourceFile::new("t", "// c\n/x\n  // indented\n  /abs/path 3 // tail\n");
        let mut r = Reader::new(&src, &never);
        assert_eq!(r.word("f").map(|w| w.value), Ok("/abs/path".to_string()));
        assert_eq!(r.int("n").map(|v| v.value), Ok(3));
        assert!(r.at_eof());
    }

    #[test]
    fn int_split_like_scanf() {
        let src = SourceFile::new("t", "1 0.0253 0 0 0");
        let mut r = Reader::new(&src, &never);
        assert_eq!(r.int("a").map(|v| v.value), Ok(1));
        assert_eq!(r.int("b").map(|v| v.value), Ok(0));
        assert_eq!(r.real("c").map(|v| v.value), Ok(0.0253));
        assert_eq!(r.warnings.len(), 1);
    }

    #[test]
    fn error_names_command_record_field_and_found() {
        let src = SourceFile::new("t", "1 2\nABND\n");
        let mut r = Reader::new(&src, &cmds);
        r.set_command("INIT");
        r.rec("contact record 5 of 6 (materials 2 and 1)");
        r.real("Kn").ok();
        r.real("Ks").ok();
        let e = r.real("tanphi").unwrap_err();
        assert_eq!(
            e.message,
            "INIT: contact record 5 of 6 (materials 2 and 1): expected a number for tanphi, \
             found 'ABND'"
        );
        assert_eq!(src.location(e.span.start), "t:2:1");
        assert!(
            e.help
                .as_deref()
                .is_some_and(|h| h.contains("command name"))
        );
    }

    #[test]
    fn recovery_stops_at_next_command_or_job_count() {
        let src = SourceFile::new("t", "x y\n1 2\nRUNN\n1\n");
        let mut r = Reader::new(&src, &cmds);
        r.recover(false);
        assert_eq!(r.peek().map(|t| t.1), Some("RUNN"));
        let src = SourceFile::new("t", "bad\n// c\n3\nINIT\n");
        let mut r = Reader::new(&src, &cmds);
        r.recover(true);
        assert_eq!(r.peek().map(|t| t.1), Some("3"));
    }
}

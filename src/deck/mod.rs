//! The record reader: tokens with spans, number forms, comment and rest-of-line rules,
//! diagnostics. It knows no command: the command files in `crate::commands` read their own
//! records with a [`Reader`].
//!
//! The rules (see `docs/deck-format.md`, "Lexing"):
//! - numbers are read one after another across line breaks, as C `fscanf` reads them;
//! - [`Reader::end_line`] discards the rest of the current line, where the original program does;
//! - [`Reader::end_record`] is the tolerant rule: after a complete record, a rest of line that is
//!   not a number (`(contact 1 to 1)`) is skipped;
//! - a line with `/` in column 1 is a comment (the original); a token that starts with `//` starts
//!   a comment anywhere (bloks3d extension);
//! - every number form of a C or Fortran deck: `1e6`, `1.0E+06`, `1.0D+06`, `.5`, `-0.`, `+3`.

pub mod diag;
pub mod hygiene;
pub mod number;
pub mod reader;
pub mod writer;

pub use diag::{Diag, Severity, render_all};
pub use reader::{PResult, Reader};
pub use writer::{DeckWriter, fmt_real};

use std::fmt;
use std::sync::Arc;

/// A byte range `start..end` in a deck's text.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Span {
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
}

impl Span {
    /// The span `start..end`.
    pub fn new(start: usize, end: usize) -> Self {
        Span { start, end }
    }
    /// The smallest span that covers both.
    pub fn join(self, other: Span) -> Span {
        Span::new(self.start.min(other.start), self.end.max(other.end))
    }
    /// Length in bytes.
    pub fn len(&self) -> usize {
        self.end.saturating_sub(self.start)
    }
    /// True for an empty span.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A value and where it was written. Equality compares the values only, so two trees parsed
/// from differently laid-out texts (`parse(fmt(x))` and `parse(x)`) compare equal.
#[derive(Clone, Copy, Debug, Default)]
pub struct Spanned<T> {
    /// The value.
    pub value: T,
    /// Where it was written.
    pub span: Span,
}

impl<T> Spanned<T> {
    /// A value with its span.
    pub fn new(value: T, span: Span) -> Self {
        Spanned { value, span }
    }
    /// A value with no source (built in code, e.g. by a test).
    pub fn bare(value: T) -> Self {
        Spanned {
            value,
            span: Span::default(),
        }
    }
}

impl<T: PartialEq> PartialEq for Spanned<T> {
    fn eq(&self, other: &Self) -> bool {
        self.value == other.value
    }
}

impl<T> std::ops::Deref for Spanned<T> {
    type Target = T;
    fn deref(&self) -> &T {
        &self.value
    }
}

impl<T: fmt::Display> fmt::Display for Spanned<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.value.fmt(f)
    }
}

/// `text` cut to at most `max` characters for a message: a longer text keeps its first
/// `max` characters and says how long it was (a 100,000-digit token stays one short line).
pub fn shorten(text: &str, max: usize) -> std::borrow::Cow<'_, str> {
    let n = text.chars().count();
    if n <= max {
        return std::borrow::Cow::Borrowed(text);
    }
    let head: String = text.chars().take(max).collect();
    std::borrow::Cow::Owned(format!("{head}… ({n} characters)"))
}

/// A deck file: its name (as given on the command line) and its text.
#[derive(Clone, Debug)]
pub struct SourceFile {
    /// The name shown in diagnostics.
    pub name: String,
    /// The whole text.
    pub text: Arc<str>,
    line_starts: Vec<usize>,
}

impl SourceFile {
    /// A source from a name and its text.
    /// A leading UTF-8 byte order mark is dropped (editors on Windows write one).
    pub fn new(name: impl Into<String>, text: impl Into<Arc<str>>) -> Self {
        let mut text: Arc<str> = text.into();
        if let Some(t) = text.strip_prefix('\u{feff}') {
            text = Arc::from(t);
        }
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        SourceFile {
            name: name.into(),
            text,
            line_starts,
        }
    }

    /// 1-based line and column (in characters) of a byte offset.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let line = match self.line_starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i - 1,
        };
        let start = self.line_starts[line];
        let col = self
            .text
            .get(start..offset)
            .map_or(offset - start, |s| s.chars().count())
            + 1;
        (line + 1, col)
    }

    /// The text of 1-based line `line`, without its line break.
    pub fn line_text(&self, line: usize) -> &str {
        let Some(&start) = self.line_starts.get(line.wrapping_sub(1)) else {
            return "";
        };
        let end = self.line_starts.get(line).map_or(self.text.len(), |&e| e);
        self.text[start..end].trim_end_matches(['\n', '\r'])
    }

    /// `name:line:column` of a byte offset.
    pub fn location(&self, offset: usize) -> String {
        let (l, c) = self.line_col(offset);
        format!("{}:{}:{}", self.name, l, c)
    }

    /// The file name without folders and extension (`decks/shearbox.deck` gives `shearbox`).
    pub fn stem(&self) -> String {
        std::path::Path::new(&self.name)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .filter(|s| !s.is_empty())
            .unwrap_or_else(|| "deck".to_string())
    }
}

/// Levenshtein distance, for "did you mean" suggestions.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for i in 1..=a.len() {
        cur[0] = i;
        for j in 1..=b.len() {
            let sub = prev[j - 1] + usize::from(a[i - 1] != b[j - 1]);
            cur[j] = sub.min(prev[j] + 1).min(cur[j - 1] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// The candidate nearest to `word` (case-insensitive), if it is near enough to suggest.
pub fn nearest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let w = word.to_ascii_uppercase();
    candidates
        .into_iter()
        .map(|c| (edit_distance(&w, &c.to_ascii_uppercase()), c))
        .filter(|(d, c)| *d <= 2.max(c.len() / 3))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_from_one() {
        let s = SourceFile::new("a.deck", "4\nINIT\n  3\n");
        assert_eq!(s.line_col(0), (1, 1));
        assert_eq!(s.line_col(2), (2, 1));
        assert_eq!(s.line_col(9), (3, 3));
        assert_eq!(s.line_text(2), "INIT");
        assert_eq!(s.location(9), "a.deck:3:3");
        assert_eq!(s.stem(), "a");
    }

    #[test]
    fn spanned_equality_ignores_spans() {
        assert_eq!(
            Spanned::new(3, Span::new(0, 1)),
            Spanned::new(3, Span::new(7, 9))
        );
        assert_ne!(
            Spanned::new(3, Span::new(0, 1)),
            Spanned::new(4, Span::new(0, 1))
        );
    }

    #[test]
    fn nearest_command() {
        let cmds = ["INIT", "RUNN", "RRST", "GENB"];
        assert_eq!(nearest("RUNM", cmds), Some("RUNN"));
        assert_eq!(nearest("init", cmds), Some("INIT"));
        assert_eq!(nearest("XYZZYQ", cmds), None);
    }
}

//! Diagnostics: what went wrong, where, and what to do about it. Rendered as a
//! `file:line:column: severity: message` headline over the source line with a caret.

use super::{SourceFile, Span};
use std::fmt;

/// How bad a diagnostic is. Only errors make a deck invalid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Severity {
    /// The deck is invalid.
    Error,
    /// The deck is read, but probably not as meant.
    Warning,
    /// Information (a choice bloks3d made, a dialect detected).
    Note,
}

impl fmt::Display for Severity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Severity::Error => "error",
            Severity::Warning => "warning",
            Severity::Note => "note",
        })
    }
}

/// One diagnostic about a deck.
#[derive(Clone, Debug, PartialEq)]
pub struct Diag {
    /// Error, warning or note.
    pub severity: Severity,
    /// Where (the caret).
    pub span: Span,
    /// The whole message, e.g. `INIT: contact record 5 of 6 (materials 2 and 1): expected a
    /// number for Ks, found 'ABND'`.
    pub message: String,
    /// Short text under the caret.
    pub label: Option<String>,
    /// What to do about it.
    pub help: Option<String>,
    /// The command the diagnostic is about, if any (`INIT`).
    pub command: Option<String>,
    /// The field the diagnostic is about, if any (`Ks`).
    pub field: Option<String>,
    /// A machine-readable kind, where one is needed (e.g. [`super::hygiene::SPLIT_NUMBER`]).
    pub code: Option<&'static str>,
}

impl Diag {
    fn new(severity: Severity, span: Span, message: impl Into<String>) -> Self {
        Diag {
            severity,
            span,
            message: message.into(),
            label: None,
            help: None,
            command: None,
            field: None,
            code: None,
        }
    }
    /// An error at `span`.
    pub fn error(span: Span, message: impl Into<String>) -> Self {
        Self::new(Severity::Error, span, message)
    }
    /// A warning at `span`.
    pub fn warning(span: Span, message: impl Into<String>) -> Self {
        Self::new(Severity::Warning, span, message)
    }
    /// A note at `span`.
    pub fn note(span: Span, message: impl Into<String>) -> Self {
        Self::new(Severity::Note, span, message)
    }
    /// Adds a label under the caret.
    pub fn with_label(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }
    /// Adds a hint.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }
    /// Adds a hint unless one is there.
    pub fn or_help(mut self, help: impl Into<String>) -> Self {
        if self.help.is_none() {
            self.help = Some(help.into());
        }
        self
    }
    /// Names the command.
    pub fn with_command(mut self, command: impl Into<String>) -> Self {
        self.command = Some(command.into());
        self
    }
    /// Names the field.
    pub fn with_field(mut self, field: impl Into<String>) -> Self {
        self.field = Some(field.into());
        self
    }
    /// Sets the machine-readable kind.
    pub fn with_code(mut self, code: &'static str) -> Self {
        self.code = Some(code);
        self
    }
    /// True for an error.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }

    /// `file:line:column: severity: message`.
    pub fn headline(&self, src: &SourceFile) -> String {
        format!(
            "{}: {}: {}",
            src.location(self.span.start),
            self.severity,
            self.message
        )
    }

    /// The headline, then the source line (cut to [`SNIPPET_WIDTH`] characters around the
    /// caret), a caret line with the label, and the hint: the message is said once.
    pub fn render(&self, src: &SourceFile, color: bool) -> String {
        let (line, col) = src.line_col(self.span.start);
        let text: Vec<char> = src.line_text(line).chars().collect();
        let caret_len = src
            .text
            .get(self.span.start..self.span.end.max(self.span.start))
            .map_or(1, |t| t.chars().take_while(|&c| c != '\n').count().max(1));
        let c0 = col - 1;
        let from = c0.saturating_sub(SNIPPET_WIDTH / 4);
        let to = (from + SNIPPET_WIDTH).min(text.len());
        let mut shown: String = text[from.min(to)..to]
            .iter()
            .map(|&c| if c.is_control() { ' ' } else { c })
            .collect();
        if from > 0 {
            shown.insert(0, '…');
        }
        if to < text.len() {
            shown.push('…');
        }
        let pad = c0 - from.min(c0) + usize::from(from > 0);
        let carets = caret_len.min(SNIPPET_WIDTH.saturating_sub(pad).max(1));
        let num = line.to_string();
        let gutter = " ".repeat(num.len());
        let (on, off) = match (color, self.severity) {
            (false, _) => ("", ""),
            (true, Severity::Error) => ("\x1b[1;31m", "\x1b[0m"),
            (true, Severity::Warning) => ("\x1b[1;33m", "\x1b[0m"),
            (true, Severity::Note) => ("\x1b[1;36m", "\x1b[0m"),
        };
        let mut out = self.headline(src);
        out.push('\n');
        out.push_str(&format!(" {num} | {shown}\n"));
        out.push_str(&format!(
            " {gutter} | {}{on}{}{off}",
            " ".repeat(pad),
            "^".repeat(carets)
        ));
        if let Some(l) = &self.label {
            out.push(' ');
            out.push_str(l);
        }
        out.push('\n');
        if let Some(h) = &self.help {
            out.push_str(&format!(" {gutter} = help: {h}\n"));
        }
        out
    }
}

/// Characters of the source line a rendered diagnostic shows.
pub const SNIPPET_WIDTH: usize = 100;

/// Renders every diagnostic, errors and warnings in source order.
pub fn render_all(diags: &[Diag], src: &SourceFile, color: bool) -> String {
    let mut sorted: Vec<&Diag> = diags.iter().collect();
    sorted.sort_by_key(|d| (d.span.start, d.severity));
    sorted
        .iter()
        .map(|d| d.render(src, color))
        .collect::<Vec<_>>()
        .join("\n")
}

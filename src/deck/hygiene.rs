//! Checks of a deck's text as a whole, after parsing: binary files, NUL bytes, CR-only line
//! endings, malformed numbers (a split number is an error unless the deck asks for the
//! original's reading), and long fragments cut short in every message.

use super::{Diag, Severity, SourceFile, Span, shorten};

/// Code of the diagnostic for a number token the C `scanf` reading splits (`1.0.0E+07` read as
/// 1.0, leaving `.0E+07` for the next field).
pub const SPLIT_NUMBER: &str = "split-number";

/// The comment directive that reads split numbers as the original's `scanf` does (a warning
/// instead of an error): `// bloks3d-numbers: scanf`.
pub const SCANF_DIRECTIVE: &str = "bloks3d-numbers: scanf";

/// Longest quoted fragment (`'...'`) a message shows in full.
pub const MAX_QUOTED: usize = 60;

/// True when the deck carries `// bloks3d-numbers: scanf` on a comment line.
pub fn scanf_numbers(text: &str) -> bool {
    text.lines().any(|l| {
        l.trim_start()
            .strip_prefix("//")
            .is_some_and(|c| c.trim() == SCANF_DIRECTIVE)
    })
}

/// Where the text stops being a text: the first NUL byte, or for a text whose bytes are mostly
/// not text (more than one in ten control or undecodable characters), the first such character.
fn binary_at(text: &str) -> Option<(usize, bool)> {
    let bad = |c: char| {
        c == '\u{fffd}' || (c.is_control() && !matches!(c, '\t' | '\n' | '\r' | '\x0b' | '\x0c'))
    };
    let total = text.chars().count();
    let nbad = text.chars().filter(|&c| bad(c)).count();
    if nbad * 10 > total {
        return text
            .char_indices()
            .find(|&(_, c)| bad(c))
            .map(|(i, _)| (i, true));
    }
    text.find('\0').map(|i| (i, false))
}

/// Reviews the diagnostics of a parsed deck: a binary file or a CR-only file gets one clear
/// error instead of the parser's many; split numbers become errors unless the deck carries
/// [`SCANF_DIRECTIVE`]; quoted fragments longer than [`MAX_QUOTED`] are cut short.
pub fn review(src: &SourceFile, diags: &mut Vec<Diag>) {
    let text = &src.text;
    if let Some((at, mostly)) = binary_at(text) {
        let msg = if mostly {
            "this is not a text file: most of its bytes are control bytes or not UTF-8; a deck \
             is a text file"
                .to_string()
        } else {
            "the deck holds a NUL byte (\\0) here: a deck is a text file without NUL bytes"
                .to_string()
        };
        diags.clear();
        diags.push(
            Diag::error(Span::new(at, at), msg)
                .with_label("not text")
                .with_help(
                    "is this the deck file? check the path, or re-save the deck as plain text",
                ),
        );
        return;
    }
    let cr = text.matches('\r').count();
    if cr > 0 && !text.contains('\n') {
        diags.clear();
        let at = text.find('\r').unwrap_or(0);
        diags.push(
            Diag::error(
                Span::new(at, at + 1),
                format!(
                    "the deck's {cr} line break(s) are CR only (old Mac line endings): the \
                     deck reads as one line"
                ),
            )
            .with_label("CR")
            .with_help("convert the line endings to LF or CRLF (e.g. `tr '\\r' '\\n'`)"),
        );
        return;
    }
    let scanf = scanf_numbers(text);
    for d in diags.iter_mut() {
        if d.code == Some(SPLIT_NUMBER) && !scanf && d.severity == Severity::Warning {
            d.severity = Severity::Error;
            d.message = format!("malformed number: {}", d.message);
            d.help = Some(format!(
                "write the number as meant; a deck that must be read as the original reads it \
                 can say `// {SCANF_DIRECTIVE}` (docs/deck-format.md)"
            ));
        }
        d.message = shorten_quoted(&d.message);
        if let Some(h) = &d.help {
            d.help = Some(shorten_quoted(h));
        }
        if let Some(l) = &d.label {
            d.label = Some(shorten_quoted(l));
        }
    }
}

/// `msg` with every `'...'` fragment longer than [`MAX_QUOTED`] characters cut short.
pub fn shorten_quoted(msg: &str) -> String {
    let mut out = String::with_capacity(msg.len().min(4096));
    let mut rest = msg;
    while let Some(open) = rest.find('\'') {
        out.push_str(&rest[..=open]);
        let after = &rest[open + 1..];
        match after.find('\'') {
            Some(close) => {
                out.push_str(&shorten(&after[..close], MAX_QUOTED));
                out.push('\'');
                rest = &after[close + 1..];
            }
            None => {
                out.push_str(&shorten(after, MAX_QUOTED));
                return out;
            }
        }
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_quotes_are_cut() {
        let long = "9".repeat(100_000);
        let m = shorten_quoted(&format!("expected a number for Kn, found '{long}' here"));
        assert!(m.len() < 200, "{}", m.len());
        assert!(
            m.contains("(100000 characters)") && m.ends_with("' here"),
            "{m}"
        );
        assert_eq!(shorten_quoted("found 'ABND'"), "found 'ABND'");
    }

    #[test]
    fn directive_is_read_from_comments() {
        assert!(scanf_numbers("1\n// bloks3d-numbers: scanf\nRUNN\n"));
        assert!(!scanf_numbers("1\nRUNN\n"));
    }
}

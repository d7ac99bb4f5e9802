//! Deck templates: `${name}` placeholders filled from a campaign's parameters.
//!
//! A placeholder is `${` + a name of letters, digits and `_` + `}`. Any other `$` is copied
//! as is. Every placeholder must name a parameter and every parameter must be used, so a typo
//! on either side is an error (naming the file and line) instead of a silently unswept value.

use std::collections::BTreeMap;
use std::path::Path;

/// One `${name}` of a template.
#[derive(Clone, Debug, PartialEq)]
pub struct Placeholder {
    /// The name between the braces.
    pub name: String,
    /// 1-based line of the template.
    pub line: usize,
    /// Byte range of the whole `${name}` in the text.
    pub range: std::ops::Range<usize>,
}

/// The placeholders of a template, in order. A `${` without a valid name and `}` is an error
/// naming the file and line.
pub fn placeholders(file: &Path, text: &str) -> anyhow::Result<Vec<Placeholder>> {
    let mut out = Vec::new();
    let mut line = 1;
    let mut i = 0;
    let b = text.as_bytes();
    while i < b.len() {
        if b[i] == b'\n' {
            line += 1;
        } else if b[i] == b'$' && b.get(i + 1) == Some(&b'{') {
            let start = i + 2;
            let mut j = start;
            while j < b.len() && (b[j].is_ascii_alphanumeric() || b[j] == b'_') {
                j += 1;
            }
            if j == start || b.get(j) != Some(&b'}') {
                let found: String = text[i..]
                    .chars()
                    .take(20)
                    .take_while(|&c| c != '\n')
                    .collect();
                anyhow::bail!(
                    "{}:{line}: expected a placeholder `${{name}}` (letters, digits, _), found `{found}`",
                    file.display()
                );
            }
            out.push(Placeholder {
                name: text[start..j].to_string(),
                line,
                range: i..j + 1,
            });
            i = j + 1;
            continue;
        }
        i += 1;
    }
    Ok(out)
}

/// The template with every placeholder replaced by its value. `values` must hold every
/// placeholder's name (checked when the campaign is read; a missing one here is an error too).
pub fn expand(
    file: &Path,
    text: &str,
    holes: &[Placeholder],
    values: &BTreeMap<&str, &str>,
) -> anyhow::Result<String> {
    let mut s = String::with_capacity(text.len());
    let mut at = 0;
    for h in holes {
        let v = values.get(h.name.as_str()).ok_or_else(|| {
            anyhow::anyhow!(
                "{}:{}: placeholder ${{{}}} has no value",
                file.display(),
                h.line,
                h.name
            )
        })?;
        s.push_str(&text[at..h.range.start]);
        s.push_str(v);
        at = h.range.end;
    }
    s.push_str(&text[at..]);
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_and_fills_placeholders() {
        let t = "1\nINIT\n// $ alone stays\n${a} 0 ${b_2}\n${a}\n";
        let f = Path::new("t.deck.in");
        let h = placeholders(f, t).unwrap();
        let names: Vec<(&str, usize)> = h.iter().map(|p| (p.name.as_str(), p.line)).collect();
        assert_eq!(names, [("a", 4), ("b_2", 4), ("a", 5)]);
        let v = BTreeMap::from([("a", "158000"), ("b_2", "x")]);
        assert_eq!(
            expand(f, t, &h, &v).unwrap(),
            "1\nINIT\n// $ alone stays\n158000 0 x\n158000\n"
        );
        let e = expand(f, t, &h, &BTreeMap::from([("a", "1")]))
            .unwrap_err()
            .to_string();
        assert!(e.contains("t.deck.in:4") && e.contains("${b_2}"), "{e}");
    }

    #[test]
    fn malformed_placeholders_name_the_line() {
        let f = Path::new("t.in");
        for bad in ["1\n${}\n", "1\n${a b}\n", "1\n2\n${abc"] {
            let e = placeholders(f, bad).unwrap_err().to_string();
            assert!(e.starts_with("t.in:") && e.contains("placeholder"), "{e}");
        }
        let e = placeholders(f, "1\n\n${ x}").unwrap_err().to_string();
        assert!(e.starts_with("t.in:3:"), "{e}");
    }
}

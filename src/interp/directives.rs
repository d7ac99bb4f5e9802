//! What a deck says about its own run in `// bloks3d-` comment lines (its library, shear box
//! and tracked blocks), and the library a deck runs with when it says nothing: shared by `run`,
//! `check`, `golden` and campaigns.

use std::path::{Path, PathBuf};

/// The default library of a deck (see `--library`).
pub fn default_library(deck: &Path) -> PathBuf {
    let dir = deck.parent().unwrap_or(Path::new("."));
    let cands = [
        dir.join("libraries/poly12.lib"),
        dir.join("../libraries/poly12.lib"),
        dir.join("poly12.lib"),
    ];
    cands
        .iter()
        .find(|p| p.is_file())
        .cloned()
        .unwrap_or_else(|| cands[0].clone())
}

/// Run settings a deck may carry in comments, so that `bloks3d run DECK` needs no flags (a
/// bloks3d extension; the original skips comments, so a legacy deck means the same):
/// `// bloks3d-library: PATH` (relative to the deck's folder) and
/// `// bloks3d-shear: LOWER:UPPER:AREA[:PLATE]` and `// bloks3d-track: 0,5,7`. The
/// command-line flags override them.
#[derive(Debug, Default, PartialEq)]
pub struct DeckDirectives {
    /// `bloks3d-library:` resolved against the deck's folder.
    pub library: Option<PathBuf>,
    /// `bloks3d-shear:`.
    pub shear: Option<crate::io::shear::ShearBox>,
    /// `bloks3d-track:` block ids (OUT/blocks.csv).
    pub track: Vec<usize>,
}

/// Reads the `// bloks3d-library:`, `// bloks3d-shear:` and `// bloks3d-track:` comments of a
/// deck's text. A malformed value is an error naming the deck line.
pub fn deck_directives(deck: &Path, text: &str) -> anyhow::Result<DeckDirectives> {
    let dir = deck.parent().unwrap_or(Path::new("."));
    let mut d = DeckDirectives::default();
    for (i, l) in text.lines().enumerate() {
        let Some(c) = l.trim_start().strip_prefix("//") else {
            continue;
        };
        let c = c.trim();
        if let Some(v) = c.strip_prefix("bloks3d-library:") {
            let v = v.trim();
            if v.is_empty() {
                anyhow::bail!(
                    "{}:{}: bloks3d-library: expected a library path, found nothing",
                    deck.display(),
                    i + 1
                );
            }
            d.library = Some(dir.join(v));
        } else if let Some(v) = c.strip_prefix("bloks3d-shear:") {
            let b = v.trim().parse().map_err(|e: String| {
                anyhow::anyhow!("{}:{}: bloks3d-shear: {e}", deck.display(), i + 1)
            })?;
            d.shear = Some(b);
        } else if let Some(v) = c.strip_prefix("bloks3d-track:") {
            for t in v.split(',').map(str::trim).filter(|t| !t.is_empty()) {
                let id = t.parse().map_err(|_| {
                    anyhow::anyhow!(
                        "{}:{}: bloks3d-track: expected block ids like 0,5,7, found '{t}'",
                        deck.display(),
                        i + 1
                    )
                })?;
                d.track.push(id);
            }
        }
    }
    Ok(d)
}

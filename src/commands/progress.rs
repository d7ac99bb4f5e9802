//! Deck-level progress a DEM user can plan by: which stage and RUNN of the deck is running, the
//! cycle, the share of the whole deck's cycles done, and an ETA for the rest of the deck from the
//! cost per cycle measured over the last print interval (a cycle costs more as contacts form, so
//! the recent rate predicts better than the mean since the start). Numbers are written with a
//! few significant digits; the files keep full precision.

use std::time::{Duration, Instant};

/// One command of the deck that runs cycles (RUNN, or REST with its most cycles).
#[derive(Clone, Copy, Debug, PartialEq)]
struct RunnAt {
    stage: usize,
    command: usize,
    cycles: u64,
    name: &'static str,
}

/// The deck's stages and RUNNs, and the clock of the cycles run.
#[derive(Clone, Debug, Default)]
pub struct DeckProgress {
    stages: usize,
    runns: Vec<RunnAt>,
    total: u64,
    /// Deck cycles done before the current RUNN.
    before: u64,
    /// Index of the current RUNN.
    current: usize,
    last: Option<(Instant, u64)>,
    rate: Option<f64>,
}

/// Where the deck is, for one progress line.
#[derive(Clone, Debug, PartialEq)]
pub struct Where {
    /// `stage 1/2, RUNN 1/3` (REST counts as a RUNN of its most cycles).
    pub label: String,
    /// Deck cycles done.
    pub done: u64,
    /// Deck cycles in all.
    pub total: u64,
    /// Time left for the deck, once a rate is measured.
    pub eta: Option<Duration>,
    /// Recent cycles per second.
    pub rate: Option<f64>,
}

impl DeckProgress {
    /// The progress of a deck with `stages` stages whose cycle-running commands (RUNN, REST)
    /// are `runs`: (stage, command index, name, cycles), in deck order. The interpreter builds
    /// it from the parsed deck.
    pub fn new(stages: usize, runs: &[(usize, usize, &'static str, i64)]) -> DeckProgress {
        let runns: Vec<RunnAt> = runs
            .iter()
            .map(|&(stage, command, name, cycles)| RunnAt {
                stage,
                command,
                cycles: cycles.max(0) as u64,
                name,
            })
            .collect();
        DeckProgress {
            stages,
            total: runns.iter().map(|r| r.cycles).sum(),
            runns,
            ..DeckProgress::default()
        }
    }

    /// A RUNN at (stage, command) starts (or resumes) at its cycle `start`.
    pub fn begin_runn(&mut self, stage: usize, command: usize, start: u64) {
        let k = self
            .runns
            .iter()
            .position(|r| r.stage == stage && r.command == command);
        self.current = k.unwrap_or(self.runns.len());
        self.before = self.runns[..self.current.min(self.runns.len())]
            .iter()
            .map(|r| r.cycles)
            .sum();
        self.last = Some((Instant::now(), self.before + start));
    }

    /// The progress after cycle `c1` of the current RUNN; updates the measured rate.
    pub fn at(&mut self, stage: usize, c1: u64) -> Where {
        let done = self.before + c1;
        let now = Instant::now();
        if let Some((t, d)) = self.last {
            let dt = now.duration_since(t).as_secs_f64();
            if done > d && dt > 0.0 {
                self.rate = Some((done - d) as f64 / dt);
            }
        }
        self.last = Some((now, done));
        let total = self.total.max(done);
        let eta = self
            .rate
            .filter(|r| *r > 0.0)
            .map(|r| Duration::from_secs_f64((total - done) as f64 / r));
        Where {
            label: format!(
                "stage {}/{}, {} {}/{}",
                stage + 1,
                self.stages.max(stage + 1),
                self.runns.get(self.current).map_or("RUNN", |r| r.name),
                (self.current + 1).min(self.runns.len().max(1)),
                self.runns.len().max(1)
            ),
            done,
            total,
            eta,
            rate: self.rate,
        }
    }
}

/// `x` with `n` significant digits, plain or with an exponent (no 17-digit floats).
pub fn sig(x: f64, n: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let e = x.abs().log10().floor() as i32;
    if (-3..6).contains(&e) {
        let decimals = (n as i32 - 1 - e).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.*e}", n - 1)
    }
}

/// A count with thousands separators: `1,208,878`.
pub fn grouped(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, ch) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(ch);
    }
    out
}

/// `1 h 02 min`, `3 min 05 s`, `12 s`.
pub fn duration(d: Duration) -> String {
    let s = d.as_secs();
    if s >= 3600 {
        format!("{} h {:02} min", s / 3600, (s % 3600) / 60)
    } else if s >= 60 {
        format!("{} min {:02} s", s / 60, s % 60)
    } else {
        format!("{s} s")
    }
}

/// `text` with every long real (more than 8 characters, with a point or an exponent) cut to 4
/// significant digits: the terminal copy of a log line (run.log keeps the full digits).
pub fn short_numbers(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit()
            || (b[i] == b'-' && b.get(i + 1).is_some_and(|c| c.is_ascii_digit()));
        let after_word = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        if starts && !after_word {
            let mut j = i + 1;
            while j < b.len()
                && (b[j].is_ascii_digit()
                    || b[j] == b'.'
                    || ((b[j] == b'e' || b[j] == b'E')
                        && b.get(j + 1)
                            .is_some_and(|c| c.is_ascii_digit() || *c == b'-')))
            {
                j += if b[j] == b'e' || b[j] == b'E' { 2 } else { 1 };
            }
            let tok = &text[i..j.min(b.len())];
            let real = tok.contains('.') || tok.contains('e') || tok.contains('E');
            match tok.parse::<f64>() {
                Ok(v) if real && tok.len() > 8 => out.push_str(&sig(v, 4)),
                _ => out.push_str(tok),
            }
            i = j.min(b.len());
            continue;
        }
        let ch = text[i..].chars().next().unwrap_or(' ');
        out.push(ch);
        i += ch.len_utf8();
    }
    out
}

impl Where {
    /// `stage 1/2, RUNN 1/3, deck 45% (12,000/26,000 cycles), 85,594 cycles/s, ETA 12 s`.
    pub fn line(&self) -> String {
        let pct = if self.total > 0 {
            100.0 * self.done as f64 / self.total as f64
        } else {
            100.0
        };
        let mut s = format!(
            "{}, deck {pct:.0}% ({}/{} cycles)",
            self.label,
            grouped(self.done),
            grouped(self.total)
        );
        if let Some(r) = self.rate {
            s += &format!(", {} cycles/s", grouped(r.round() as u64));
        }
        if let Some(e) = self.eta {
            s += &format!(", ETA {}", duration(e));
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short() {
        assert_eq!(sig(381.35141, 4), "381.4");
        assert_eq!(sig(0.0538346091062039, 4), "0.05383");
        assert_eq!(sig(3.2155787020127973e-25, 4), "3.216e-25");
        assert_eq!(sig(1234567.0, 4), "1.235e6");
        assert_eq!(grouped(1208878), "1,208,878");
        assert_eq!(
            short_numbers(
                "kinetic energy 3.2155787020127973e-25 J, at [0.5099999580897481, -0.1], rsts7a_200000 x2.5"
            ),
            "kinetic energy 3.216e-25 J, at [0.5100, -0.1], rsts7a_200000 x2.5"
        );
        assert_eq!(grouped(999), "999");
        assert_eq!(duration(Duration::from_secs(3725)), "1 h 02 min");
        assert_eq!(duration(Duration::from_secs(185)), "3 min 05 s");
    }

    #[test]
    fn the_deck_share_and_eta_count_every_runn() {
        let mut p = DeckProgress::new(1, &[(0, 1, "RUNN", 1000), (0, 3, "RUNN", 3000)]);
        assert_eq!(p.total, 4000);
        p.begin_runn(0, 3, 0);
        let w = p.at(0, 1500);
        assert_eq!((w.done, w.total), (2500, 4000));
        assert!(
            w.line()
                .starts_with("stage 1/1, RUNN 2/2, deck 62% (2,500/4,000 cycles)"),
            "{}",
            w.line()
        );
    }
}

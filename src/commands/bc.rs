//! Boundary-condition records shared by several commands: the master BC (GENM, MBLK, CMBC) and
//! the boundary BC (ABND, MBND). Not a command.

use super::Validate;
use crate::deck::{DeckWriter, PResult, Reader, Spanned, fmt_real};

/// Which rule decides whether a master BC has a `speed` field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpeedRule {
    /// GENM: no speed for a constant force (bctype 2, ftype 0).
    Genm,
    /// MBLK, CMBC: speed is always read.
    Always,
}

/// A master boundary condition `bctype ftype node dx dy dz value [speed] [duration]`, or a
/// bloks3d extension record (bctype 10 servo, 11 pulse, 12 table, 13 pressure; docs/loading.md) whose fields
/// after `value` are in [`MasterBc::ext`].
#[derive(Clone, Debug, PartialEq)]
pub struct MasterBc {
    /// 0 = rotation, 1 = translation, 2 = force; 10 = servo, 11 = pulse train, 12 = table,
    /// 13 = pressure.
    pub bctype: Spanned<i64>,
    /// 0 = constant rate, 1 = sine.
    pub ftype: Spanned<i64>,
    /// −1 = whole body; rigid master: 0/1/2 = x/y/z DOF; deformable: a node.
    pub node: Spanned<i64>,
    /// Direction (not normalised).
    pub dir: [Spanned<f64>; 3],
    /// Total displacement, rotation (rad) or force; the amplitude for a sine. Extensions: the
    /// servo's target force (N, ftype 0) or stress (Pa, ftype 1), the pulse amplitude, the
    /// table's scale.
    pub value: Spanned<f64>,
    /// Rate (m/s, rad/s) or sine frequency (Hz); absent for a GENM constant force.
    pub speed: Option<Spanned<f64>>,
    /// Duration in s, for ftype 1.
    pub duration: Option<Spanned<f64>>,
    /// The fields after `value` of an extension record (bctype 10–12); `None` for a legacy one
    /// (then `speed` and `duration` hold them; for an extension they are `None`).
    pub ext: Option<ExtBc>,
}

/// The fields after `value` of a bloks3d extension BC record (docs/loading.md).
#[derive(Clone, Debug, PartialEq)]
pub enum ExtBc {
    /// bctype 10: `gain vmax [area]` (area only for ftype 1, a stress target).
    Servo {
        /// G in m/(s·N); ≤ 0 selects the automatic gain α/(K·DT) with α = −gain (0.2 for 0).
        gain: Spanned<f64>,
        /// Maximum servo speed (m/s), > 0.
        vmax: Spanned<f64>,
        /// Loaded area (m²) for a stress target (ftype 1), > 0.
        area: Option<Spanned<f64>>,
    },
    /// bctype 13: `vmax [area]` (pressure with a servo approach; area only for ftype 1).
    Pressure {
        /// Approach speed (m/s), > 0.
        vmax: Spanned<f64>,
        /// Loaded area (m²) for a stress target (ftype 1), > 0.
        area: Option<Spanned<f64>>,
    },
    /// bctype 11: `frequency rest duration` (half-sine pulse train, thesis Fig. 6.3).
    Pulse {
        /// Pulse frequency f (Hz): a pulse lasts 1/(2f) s. > 0.
        frequency: Spanned<f64>,
        /// Rest between pulses (s), ≥ 0.
        rest: Spanned<f64>,
        /// How long the BC runs (s), > 0.
        duration: Spanned<f64>,
    },
    /// bctype 12: `FILE`, a CSV `time,value` history, relative to the deck's folder (read when
    /// the command is applied; the points are stored in the engine BC).
    Table {
        /// The file name as written.
        file: Spanned<String>,
    },
    /// bctype 14: `14 0 -1 dx dy dz` and nothing more: the master turns freely about the axes
    /// perpendicular to d (a plate that may tilt). `value` holds 0 (not written).
    Tilt,
}

impl MasterBc {
    /// Reads one record.
    pub fn parse(r: &mut Reader<'_>, rule: SpeedRule) -> PResult<Self> {
        let bctype = r.int("bctype")?;
        let ftype = r.int("ftype")?;
        let node = r.int("node")?;
        let dir = r.vec3(["dx", "dy", "dz"])?;
        if bctype.value == 14 {
            let value = Spanned {
                value: 0.0,
                span: dir[2].span,
            };
            return Ok(MasterBc {
                bctype,
                ftype,
                node,
                dir,
                value,
                speed: None,
                duration: None,
                ext: Some(ExtBc::Tilt),
            });
        }
        let ext_name = match (bctype.value, ftype.value) {
            (10 | 13, 1) => Some("stress"),
            (10 | 13, _) => Some("force"),
            (11, _) => Some("amplitude"),
            (12, _) => Some("scale"),
            _ => None,
        };
        if let Some(name) = ext_name {
            let value = r.real(name)?;
            let ext = match bctype.value {
                10 => ExtBc::Servo {
                    gain: r.real("gain")?,
                    vmax: r.real("vmax")?,
                    area: if ftype.value == 1 {
                        Some(r.real("area")?)
                    } else {
                        None
                    },
                },
                13 => ExtBc::Pressure {
                    vmax: r.real("vmax")?,
                    area: if ftype.value == 1 {
                        Some(r.real("area")?)
                    } else {
                        None
                    },
                },
                11 => ExtBc::Pulse {
                    frequency: r.real("frequency")?,
                    rest: r.real("rest")?,
                    duration: r.real("duration")?,
                },
                _ => ExtBc::Table {
                    file: r.word("FILE")?,
                },
            };
            return Ok(MasterBc {
                bctype,
                ftype,
                node,
                dir,
                value,
                speed: None,
                duration: None,
                ext: Some(ext),
            });
        }
        let value = r.real("value")?;
        let has_speed = rule == SpeedRule::Always || !(bctype.value == 2 && ftype.value == 0);
        let speed = if has_speed {
            Some(r.real("speed")?)
        } else {
            None
        };
        let duration = if has_speed && ftype.value == 1 {
            Some(r.real("duration")?)
        } else {
            None
        };
        Ok(MasterBc {
            bctype,
            ftype,
            node,
            dir,
            value,
            speed,
            duration,
            ext: None,
        })
    }

    /// Reads `nbc` and that many records (one group: the caller ends the line).
    pub fn parse_list(r: &mut Reader<'_>, rule: SpeedRule, what: &str) -> PResult<Vec<Self>> {
        r.rec(format!("{what}: BC list"));
        let n = r.count("nbc", 10_000)?;
        let mut out = Vec::new();
        for k in 0..n.value {
            r.rec_hint(
                format!("{what}: BC {} of {}", k + 1, n.value),
                "a BC is 'bctype ftype node dx dy dz value', then speed (GENM: not for a \
                 constant force, bctype 2 ftype 0), then duration if ftype is 1; extensions \
                 (docs/loading.md): '10 ftype node dx dy dz target gain vmax [area if ftype 1]', \
                 '11 ftype node dx dy dz amplitude frequency rest duration', \
                 '12 ftype node dx dy dz scale FILE', \
                 '13 ftype node dx dy dz target vmax [area if ftype 1]', \
                 '14 0 -1 dx dy dz' (tilt)",
            );
            out.push(Self::parse(r, rule)?);
            if k + 1 < n.value {
                r.end_record();
            }
        }
        Ok(out)
    }

    /// Writes the list on one line per BC, `nbc` first.
    pub fn fmt_list(list: &[Self], w: &mut DeckWriter) {
        w.comment("nbc, then per BC: bctype ftype node dx dy dz value [speed] [duration]");
        if list.iter().any(|b| b.ext.is_some()) {
            w.comment("extensions: 10: target gain vmax [area]; 11: amplitude frequency rest duration; 12: scale FILE; 13: target vmax [area]; 14: tilt (no value)");
        }
        if list.is_empty() {
            w.line("0");
            return;
        }
        w.line(list.len().to_string());
        for b in list {
            let mut s = format!(
                "{} {} {} {} {} {}",
                b.bctype.value,
                b.ftype.value,
                b.node.value,
                fmt_real(b.dir[0].value),
                fmt_real(b.dir[1].value),
                fmt_real(b.dir[2].value),
            );
            if b.ext != Some(ExtBc::Tilt) {
                s.push(' ');
                s.push_str(&fmt_real(b.value.value));
            }
            for x in [&b.speed, &b.duration].into_iter().flatten() {
                s.push(' ');
                s.push_str(&fmt_real(x.value));
            }
            match &b.ext {
                None => {}
                Some(ExtBc::Servo { gain, vmax, area }) => {
                    for x in [Some(gain), Some(vmax), area.as_ref()]
                        .into_iter()
                        .flatten()
                    {
                        s.push(' ');
                        s.push_str(&fmt_real(x.value));
                    }
                }
                Some(ExtBc::Pressure { vmax, area }) => {
                    for x in [Some(vmax), area.as_ref()].into_iter().flatten() {
                        s.push(' ');
                        s.push_str(&fmt_real(x.value));
                    }
                }
                Some(ExtBc::Pulse {
                    frequency,
                    rest,
                    duration,
                }) => {
                    for x in [frequency, rest, duration] {
                        s.push(' ');
                        s.push_str(&fmt_real(x.value));
                    }
                }
                Some(ExtBc::Table { file }) => {
                    s.push(' ');
                    s.push_str(&file.value);
                }
                Some(ExtBc::Tilt) => {}
            }
            w.line(s);
        }
    }

    /// The history file of a table BC (bctype 12), relative to the deck's folder.
    pub fn table_file(&self) -> Option<&Spanned<String>> {
        match &self.ext {
            Some(ExtBc::Table { file }) => Some(file),
            _ => None,
        }
    }

    /// Checks codes and directions. `rigid`: the master is rigid (node must be −1, 0, 1 or 2).
    pub fn validate(&self, cx: &mut Validate<'_>, rigid: Option<bool>) {
        if !(0..=2).contains(&self.bctype.value) && !(10..=14).contains(&self.bctype.value) {
            cx.error(
                self.bctype.span,
                "bctype",
                format!(
                    "must be 0 (rotation), 1 (translation) or 2 (force), or a bloks3d extension 10 (servo), 11 (pulse train), 12 (table), 13 (pressure) or 14 (tilt), found {}",
                    self.bctype.value
                ),
            );
        }
        if !(0..=1).contains(&self.ftype.value) {
            let codes = match self.bctype.value {
                10 | 13 => "0 (target force) or 1 (target stress)",
                11 | 12 => "0 (force) or 1 (displacement)",
                14 => "0",
                _ => "0 (constant rate) or 1 (sine)",
            };
            cx.error(
                self.ftype.span,
                "ftype",
                format!("must be {codes}, found {}", self.ftype.value),
            );
        }
        if self.node.value < -1 {
            cx.error(
                self.node.span,
                "node",
                format!(
                    "must be -1 (whole body) or a node/DOF number, found {}",
                    self.node.value
                ),
            );
        }
        if rigid == Some(true) && self.node.value > 2 {
            cx.error(
                self.node.span,
                "node",
                format!(
                    "a rigid master has DOFs 0, 1, 2 (x, y, z) or -1 (whole body), found {}",
                    self.node.value
                ),
            );
        }
        cx.nonzero_vec(&self.dir, "direction");
        if rigid == Some(true)
            && (0..=2).contains(&self.node.value)
            && self.dir[self.node.value as usize].value == 0.0
        {
            cx.error(self.dir[self.node.value as usize].span, "direction", "the direction component of the BC's own DOF is zero, which the original treats as fatal");
        }
        if let Some(d) = &self.duration {
            cx.positive(d, "duration");
        }
        match &self.ext {
            None => {}
            Some(ExtBc::Servo { gain, vmax, area }) => {
                for (x, f) in [(&self.value, "target"), (gain, "gain")] {
                    if !x.value.is_finite() {
                        cx.error(x.span, f, format!("must be finite, found {}", x.value));
                    }
                }
                cx.positive(vmax, "vmax");
                if let Some(a) = area {
                    cx.positive(a, "area");
                }
            }
            Some(ExtBc::Pressure { vmax, area }) => {
                cx.positive(&self.value, "target");
                cx.positive(vmax, "vmax");
                if let Some(a) = area {
                    cx.positive(a, "area");
                }
                if !(0..=2).contains(&self.node.value) {
                    cx.error(
                        self.node.span,
                        "node",
                        format!(
                            "a pressure BC (bctype 13) acts on one translation DOF: 0, 1 or 2 (x, y, z), found {}",
                            self.node.value
                        ),
                    );
                }
            }
            Some(ExtBc::Pulse {
                frequency,
                rest,
                duration,
            }) => {
                cx.positive(frequency, "frequency");
                cx.non_negative(rest, "rest");
                cx.positive(duration, "duration");
            }
            Some(ExtBc::Table { .. }) => {}
            Some(ExtBc::Tilt) => {
                if self.ftype.value != 0 {
                    cx.error(
                        self.ftype.span,
                        "ftype",
                        format!(
                            "a tilt BC (bctype 14) is '14 0 -1 dx dy dz': ftype must be 0, found {}",
                            self.ftype.value
                        ),
                    );
                }
                if self.node.value != -1 {
                    cx.error(
                        self.node.span,
                        "node",
                        format!(
                            "a tilt BC (bctype 14) frees the whole body's rotation: node must be -1, found {}",
                            self.node.value
                        ),
                    );
                }
            }
        }
    }
}

/// A boundary BC `ftype dx dy dz value speed [duration if ftype = 1]` (whole-boundary translation).
#[derive(Clone, Debug, PartialEq)]
pub struct BoundaryBc {
    /// 0 = constant rate, 1 = sine.
    pub ftype: Spanned<i64>,
    /// Direction (not normalised).
    pub dir: [Spanned<f64>; 3],
    /// Total displacement (m), or the sine amplitude.
    pub value: Spanned<f64>,
    /// Rate (m/s) or sine frequency (Hz).
    pub speed: Spanned<f64>,
    /// Duration in s, for ftype 1.
    pub duration: Option<Spanned<f64>>,
}

impl BoundaryBc {
    /// Reads one record.
    pub fn parse(r: &mut Reader<'_>) -> PResult<Self> {
        let ftype = r.int("ftype")?;
        let dir = r.vec3(["dx", "dy", "dz"])?;
        let value = r.real("value")?;
        let speed = r.real("speed")?;
        let duration = if ftype.value == 1 {
            Some(r.real("duration")?)
        } else {
            None
        };
        Ok(BoundaryBc {
            ftype,
            dir,
            value,
            speed,
            duration,
        })
    }

    /// The record as one line.
    pub fn line(&self) -> String {
        let mut s = format!(
            "{} {} {} {} {} {}",
            self.ftype.value,
            fmt_real(self.dir[0].value),
            fmt_real(self.dir[1].value),
            fmt_real(self.dir[2].value),
            fmt_real(self.value.value),
            fmt_real(self.speed.value)
        );
        if let Some(d) = &self.duration {
            s.push(' ');
            s.push_str(&fmt_real(d.value));
        }
        s
    }

    /// Checks codes; `later`: this is the second or a later BC of an ABND boundary.
    pub fn validate(&self, cx: &mut Validate<'_>, abnd_later: bool) {
        if !(0..=1).contains(&self.ftype.value) {
            cx.error(
                self.ftype.span,
                "ftype",
                format!(
                    "must be 0 (constant rate) or 1 (sine), found {}",
                    self.ftype.value
                ),
            );
        }
        cx.nonzero_vec(&self.dir, "direction");
        if self.ftype.value == 0 && self.speed.value == 0.0 {
            cx.error_help(
                self.speed.span,
                "speed",
                "is 0: the original computes nsteps = value/(speed·DT) with no guard",
                "to hold a boundary still, give it no BC (nbc 0)",
            );
        }
        if abnd_later && self.dir[0].value != 0.0 {
            cx.warn(
                self.dir[0].span,
                "dx",
                "the original writes the x-direction of ABND's second and later BCs out of bounds, so it stays 0 there (a bug); bloks3d reads the value as given",
            );
        }
        if let Some(d) = &self.duration {
            cx.positive(d, "duration");
        }
    }
}

impl MasterBc {
    /// The engine's BC for this record, with nsteps fixed by `dt` (docs/loading.md). A table BC
    /// (bctype 12) reads its FILE relative to `deck_dir` now; the points go into the engine BC,
    /// so a restart needs no file.
    pub fn to_engine(
        &self,
        cmd: &'static str,
        dt: f64,
        deck_dir: &std::path::Path,
    ) -> Result<crate::engine::bc::MasterBc, super::session::RunError> {
        let b = self.bctype.value;
        let [x, y, z] = super::v3(&self.dir);
        let dir = crate::geom::Vec3::new(x, y, z);
        let err = |e: crate::engine::guard::EngineError| {
            super::session::RunError::cmd(cmd, format!("BC bctype {b}: {e}"))
        };
        let Some(ext) = &self.ext else {
            return crate::engine::bc::MasterBc::legacy(
                b,
                self.ftype.value,
                self.node.value,
                dir,
                self.value.value,
                self.speed.as_ref().map_or(0.0, |v| v.value),
                self.duration.as_ref().map(|v| v.value),
                dt,
            )
            .map_err(err);
        };
        let mut values = vec![self.value.value];
        let mut points = None;
        match ext {
            ExtBc::Tilt => values.clear(),
            ExtBc::Servo { gain, vmax, area } => {
                values.extend([gain.value, vmax.value]);
                values.extend(area.as_ref().map(|a| a.value));
            }
            ExtBc::Pressure { vmax, area } => {
                values.push(vmax.value);
                values.extend(area.as_ref().map(|a| a.value));
            }
            ExtBc::Pulse {
                frequency,
                rest,
                duration,
            } => values.extend([frequency.value, rest.value, duration.value]),
            ExtBc::Table { file } => {
                let path = deck_dir.join(&file.value);
                points = Some(crate::engine::bc::read_history_csv(&path).map_err(|e| {
                    super::session::RunError::cmd(
                        cmd,
                        format!("BC bctype 12 FILE '{}': {e}", file.value),
                    )
                })?);
            }
        }
        crate::engine::bc::MasterBc::extension(
            b,
            self.ftype.value,
            self.node.value,
            dir,
            &values,
            points,
            dt,
        )
        .map_err(err)
    }

    /// Converts a list (see [`MasterBc::to_engine`]).
    pub fn list_to_engine(
        list: &[MasterBc],
        cmd: &'static str,
        dt: f64,
        deck_dir: &std::path::Path,
    ) -> Result<Vec<crate::engine::bc::MasterBc>, super::session::RunError> {
        list.iter()
            .map(|b| b.to_engine(cmd, dt, deck_dir))
            .collect()
    }
}

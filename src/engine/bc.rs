//! Boundary conditions of master blocks (deck-format.md GENM BC list, MBLK, CMBC; §4.4) and the
//! record form of plane BCs (deck-format.md ABND/MBND), plus the bloks3d loading extensions
//! (docs/loading.md): a servo holding a force or stress, a half-sine pulse train (thesis
//! Fig. 6.3) and a tabulated history.
//!
//! A BC acts on one degree of freedom of a rigid master (`node` 0/1/2 = x/y/z translation) or on
//! the whole body (`node` −1). Directions are used as given, not normalised (deck-format.md), except by
//! the servo, which measures and moves along the unit direction.

use super::error::EngineError;
use super::plane::{PlaneBc, PlaneMotionKind};
use crate::geom::Vec3;
use serde::{Deserialize, Serialize};

/// What a BC drives (deck-format.md: bctype 0 rotation, 1 translation, 2 force).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum BcTarget {
    /// bctype 0: prescribed rotation (whole body only), radians along `direction`.
    Rotation,
    /// bctype 1 (and the displacement forms of the extensions): prescribed translation.
    Translation,
    /// bctype 2 (and the force forms of the extensions): an applied force; the DOF stays free.
    Force,
}

/// How the BC's magnitude evolves in time. `k` below is the number of steps the BC has acted
/// (0 at its first step) and t = k·DT.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum BcLaw {
    /// ftype 0. Motion: `speed`·DT per step along the direction (total `value`). Force: the
    /// constant force `value` along the direction.
    Constant {
        /// value: total displacement (or rotation) for motion, the force for bctype 2.
        value: f64,
        /// speed (m/s or rad/s); unused for a force.
        speed: f64,
    },
    /// ftype 1. Motion: value·(sin 2πf(k+1)DT − sin 2πf·k·DT) per step. Force:
    /// value·sin 2πf·k·DT.
    Sine {
        /// Amplitude (m, rad or N).
        amplitude: f64,
        /// Frequency f (Hz).
        frequency: f64,
    },
    /// Extension bctype 10: a servo moves the DOF along the unit direction û at
    /// v = clamp(G·(F* − R), ±vmax), where R = −F_c·û is the reaction of the master's contacts
    /// against the push and F* the target force (N). With the automatic gain the servo is
    /// proportional-integral: v = (α·e + α²/4·Σe)/(K·DT), e = F* − R (docs/loading.md).
    Servo {
        /// Target force F* (N); a stress target is converted with its area when read.
        target: f64,
        /// Gain G (m/(s·N)) when > 0; ≤ 0 selects the automatic gain α/(K·DT) with K the summed
        /// normal stiffness of the master's active contact points and α = −gain (0.2 when 0).
        gain: f64,
        /// Maximum speed vmax (m/s).
        max_speed: f64,
        /// Running sum Σe of the reaction error (N), automatic gain only (servo state).
        integral: f64,
    },
    /// Extension bctype 11: half-sine pulses s(t) = A·sin 2πf·τ for τ = t mod T < 1/(2f), 0 for
    /// the rest of the period T = 1/(2f) + rest (thesis Fig. 6.3: a 1 Hz pulse is a 0.5 s
    /// half-sine followed by 0.5 s rest). Motion: the DOF displacement follows s(t). Force: s(t).
    Pulse {
        /// Amplitude A (m or N).
        amplitude: f64,
        /// Frequency f of the sine (Hz); one pulse lasts 1/(2f).
        frequency: f64,
        /// Rest between pulses (s).
        rest: f64,
    },
    /// Extension bctype 12: a tabulated history h(t), piecewise linear between (time, value)
    /// points, held at the end values outside them. Motion: the DOF displacement since the BC
    /// started is scale·(h(t) − h(0)). Force: scale·h(t).
    Table {
        /// Multiplier of the tabulated values.
        scale: f64,
        /// (time s, value) points, times strictly increasing.
        points: Vec<(f64, f64)>,
    },
    /// Extension bctype 13: a pressure load with a servo approach (the air bladder of the
    /// thesis's shear box, §3.2.1). While the reaction R = −F_c·s (s = ±1 the sign of the
    /// direction on the DOF) is below the target F*, the DOF moves at vmax along s (displacement
    /// control); from the first cycle R reaches F* it is free under the force s·F* − M·g_DOF,
    /// so that in equilibrium the sample carries F* (the master's weight compensated). Under
    /// force control the mean reaction over an interval T is F* − M·Δv/T exactly (Newton).
    /// Kept last: the bincode tags of the older variants stay as they were.
    Pressure {
        /// Target reaction F* (N); a stress target is converted with its area when read.
        target: f64,
        /// Approach speed vmax (m/s).
        max_speed: f64,
        /// Whether the target has been reached (then the DOF is force-controlled for good).
        holding: bool,
    },
    /// Extension bctype 14: the master turns freely under its moments about every axis
    /// perpendicular to the direction d (a loading plate that may tilt: d = (0, 0, 1) frees
    /// the rotations about x and y and keeps the spin about z at zero). Without it a master
    /// with no whole-body BC never turns (engine.md §4.4). Ignored under a whole-body motion BC.
    /// Appended after `Pressure`: the bincode tags of the older variants stay as they were.
    Tilt,
}

/// One master BC with its running state. Serialisable: a restart resumes it bit-exactly.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MasterBc {
    /// The bctype as read (0, 1, 2, or an extension ≥ 10).
    pub bctype: i64,
    /// The ftype as read.
    pub ftype: i64,
    /// What it drives.
    pub target: BcTarget,
    /// The time law.
    pub law: BcLaw,
    /// −1: whole body; 0/1/2: x/y/z translation DOF.
    pub node: i64,
    /// Direction (not normalised).
    pub direction: Vec3,
    /// Steps left (deck-format.md: trunc(value/(speed·DT)) or trunc(duration/DT), with the DT of the
    /// moment the BC was read). A motion BC acts while `nsteps > 0`, so it runs nsteps steps; a
    /// motion DOF BC then locks its DOF (engine.md §4.4). `i64::MAX`: unlimited (constant force,
    /// servo).
    pub nsteps: i64,
    /// Steps acted so far (the BC's own clock).
    pub elapsed: u64,
}

/// Truncation toward zero as C's (int) cast, saturating for out-of-range values.
fn trunc_steps(x: f64) -> i64 {
    if x.is_nan() { 0 } else { x.trunc() as i64 }
}

fn check_node(node: i64) -> Result<(), EngineError> {
    if (-1..=2).contains(&node) {
        Ok(())
    } else {
        Err(EngineError::Setup(format!(
            "BC node must be -1 (whole body) or 0/1/2 (x/y/z DOF) for a rigid master, found {node}"
        )))
    }
}

fn check_finite(what: &str, v: f64) -> Result<(), EngineError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(EngineError::Setup(format!(
            "BC {what} must be a finite number, found {v}"
        )))
    }
}

impl MasterBc {
    /// A legacy BC record `bctype ftype node dx dy dz value [speed [duration]]` (deck-format.md GENM
    /// BC list, MBLK, CMBC). `speed` is ignored for a constant force (GENM does not read it;
    /// MBLK reads it and ignores it); `duration` is needed for ftype 1. nsteps is fixed with
    /// `dt`, the DT of this moment.
    #[allow(clippy::too_many_arguments)]
    pub fn legacy(
        bctype: i64,
        ftype: i64,
        node: i64,
        direction: Vec3,
        value: f64,
        speed: f64,
        duration: Option<f64>,
        dt: f64,
    ) -> Result<MasterBc, EngineError> {
        check_node(node)?;
        for (w, v) in [("value", value), ("speed", speed)] {
            check_finite(w, v)?;
        }
        if !direction.iter().all(|x| x.is_finite()) {
            return Err(EngineError::Setup(format!(
                "BC direction must be finite, found {direction:?}"
            )));
        }
        let target = match bctype {
            0 => BcTarget::Rotation,
            1 => BcTarget::Translation,
            2 => BcTarget::Force,
            _ => {
                return Err(EngineError::Setup(format!(
                    "BC bctype must be 0 (rotation), 1 (translation), 2 (force) or a bloks3d extension 10/11/12, found {bctype}"
                )));
            }
        };
        if target == BcTarget::Rotation && node != -1 {
            return Err(EngineError::Setup(format!(
                "a rotation BC (bctype 0) acts on the whole body and needs node -1, found node {node}"
            )));
        }
        if node >= 0 && direction[node as usize] == 0.0 {
            // engine.md §4.4: a zero direction component on the BC's own DOF is fatal.
            return Err(EngineError::Setup(format!(
                "BC on DOF {node} has a zero direction component on that DOF (direction {:?})",
                direction
            )));
        }
        let (law, nsteps) = match (ftype, target) {
            (0, BcTarget::Force) => (BcLaw::Constant { value, speed }, i64::MAX),
            (0, _) => {
                let n = if speed == 0.0 {
                    0
                } else {
                    trunc_steps(value / (speed * dt))
                };
                (BcLaw::Constant { value, speed }, n)
            }
            (1, _) => {
                let d = duration.ok_or_else(|| {
                    EngineError::Setup(
                        "a sine BC (ftype 1) needs a duration after its speed (frequency)".into(),
                    )
                })?;
                check_finite("duration", d)?;
                (
                    BcLaw::Sine {
                        amplitude: value,
                        frequency: speed,
                    },
                    trunc_steps(d / dt),
                )
            }
            _ => {
                return Err(EngineError::Setup(format!(
                    "BC ftype must be 0 (constant rate) or 1 (sine), found {ftype}"
                )));
            }
        };
        Ok(MasterBc {
            bctype,
            ftype,
            target,
            law,
            node,
            direction,
            nsteps,
            elapsed: 0,
        })
    }

    /// Extension bctype 10: a servo on `node` along `direction` holding the contact reaction at
    /// `target_force` N (ftype 0), or at a stress (ftype 1: pass stress × area as the force).
    pub fn servo(
        ftype: i64,
        node: i64,
        direction: Vec3,
        target_force: f64,
        gain: f64,
        max_speed: f64,
    ) -> Result<MasterBc, EngineError> {
        check_node(node)?;
        for (w, v) in [
            ("target", target_force),
            ("gain", gain),
            ("max speed", max_speed),
        ] {
            check_finite(w, v)?;
        }
        if direction.norm() == 0.0 || !direction.iter().all(|x| x.is_finite()) {
            return Err(EngineError::Setup(format!(
                "servo BC needs a nonzero direction, found {direction:?}"
            )));
        }
        if node >= 0 && direction[node as usize] == 0.0 {
            return Err(EngineError::Setup(format!(
                "servo BC on DOF {node} has a zero direction component on that DOF ({direction:?})"
            )));
        }
        if max_speed <= 0.0 {
            return Err(EngineError::Setup(format!(
                "servo BC max speed must be positive, found {max_speed}"
            )));
        }
        Ok(MasterBc {
            bctype: 10,
            ftype,
            target: BcTarget::Translation,
            law: BcLaw::Servo {
                target: target_force,
                gain,
                max_speed,
                integral: 0.0,
            },
            node,
            direction,
            nsteps: i64::MAX,
            elapsed: 0,
        })
    }

    /// Extension bctype 13: a pressure load on translation DOF `node` with a servo approach at
    /// `max_speed` (see [`BcLaw::Pressure`]); ftype 0 target force, 1 stress (pass stress ×
    /// area as the force).
    pub fn pressure(
        ftype: i64,
        node: i64,
        direction: Vec3,
        target_force: f64,
        max_speed: f64,
    ) -> Result<MasterBc, EngineError> {
        if !(0..=2).contains(&node) {
            return Err(EngineError::Setup(format!(
                "pressure BC (bctype 13) acts on a translation DOF: node must be 0, 1 or 2 (x, y, z), found {node}"
            )));
        }
        check_finite("target", target_force)?;
        check_finite("max speed", max_speed)?;
        if target_force <= 0.0 {
            return Err(EngineError::Setup(format!(
                "pressure BC target must be positive, found {target_force}"
            )));
        }
        if !direction.iter().all(|x| x.is_finite()) || direction[node as usize] == 0.0 {
            return Err(EngineError::Setup(format!(
                "pressure BC on DOF {node} has a zero direction component on that DOF ({direction:?})"
            )));
        }
        if max_speed <= 0.0 {
            return Err(EngineError::Setup(format!(
                "pressure BC max speed must be positive, found {max_speed}"
            )));
        }
        Ok(MasterBc {
            bctype: 13,
            ftype,
            target: BcTarget::Translation,
            law: BcLaw::Pressure {
                target: target_force,
                max_speed,
                holding: false,
            },
            node,
            direction,
            nsteps: i64::MAX,
            elapsed: 0,
        })
    }

    /// Extension bctype 14: free rotation about the axes perpendicular to `direction` (see
    /// [`BcLaw::Tilt`]); `ftype` 0 and `node` −1 (it acts on the whole body's rotation).
    pub fn tilt(ftype: i64, node: i64, direction: Vec3) -> Result<MasterBc, EngineError> {
        if ftype != 0 || node != -1 {
            return Err(EngineError::Setup(format!(
                "tilt BC (bctype 14) is '14 0 -1 dx dy dz' (ftype 0, node -1), found ftype {ftype}, node {node}"
            )));
        }
        if !direction.iter().all(|x| x.is_finite()) || direction.norm() == 0.0 {
            return Err(EngineError::Setup(format!(
                "tilt BC (bctype 14) needs a nonzero direction (the axis it may not spin about), found {direction:?}"
            )));
        }
        Ok(MasterBc {
            bctype: 14,
            ftype,
            target: BcTarget::Rotation,
            law: BcLaw::Tilt,
            node,
            direction,
            nsteps: i64::MAX,
            elapsed: 0,
        })
    }

    /// Extension bctype 11: half-sine pulse train; ftype 0 = force, 1 = displacement, for
    /// `duration` seconds (nsteps = trunc(duration/DT)).
    #[allow(clippy::too_many_arguments)]
    pub fn pulse(
        ftype: i64,
        node: i64,
        direction: Vec3,
        amplitude: f64,
        frequency: f64,
        rest: f64,
        duration: f64,
        dt: f64,
    ) -> Result<MasterBc, EngineError> {
        check_node(node)?;
        for (w, v) in [
            ("amplitude", amplitude),
            ("frequency", frequency),
            ("rest", rest),
            ("duration", duration),
        ] {
            check_finite(w, v)?;
        }
        if frequency <= 0.0 || rest < 0.0 {
            return Err(EngineError::Setup(format!(
                "pulse BC needs frequency > 0 and rest >= 0, found frequency {frequency}, rest {rest}"
            )));
        }
        let target = ext_target(ftype, "pulse (bctype 11)")?;
        Self::ext_dof(node, &direction)?;
        Ok(MasterBc {
            bctype: 11,
            ftype,
            target,
            law: BcLaw::Pulse {
                amplitude,
                frequency,
                rest,
            },
            node,
            direction,
            nsteps: trunc_steps(duration / dt),
            elapsed: 0,
        })
    }

    /// Extension bctype 12: tabulated history (time, value) pairs; ftype 0 = force,
    /// 1 = displacement. Runs until the last time: nsteps = trunc(t_last/DT).
    pub fn table(
        ftype: i64,
        node: i64,
        direction: Vec3,
        scale: f64,
        points: Vec<(f64, f64)>,
        dt: f64,
    ) -> Result<MasterBc, EngineError> {
        check_node(node)?;
        check_finite("scale", scale)?;
        let target = ext_target(ftype, "table (bctype 12)")?;
        Self::ext_dof(node, &direction)?;
        if points.is_empty() {
            return Err(EngineError::Setup(
                "table BC needs at least one (time, value) point".into(),
            ));
        }
        for (i, w) in points.windows(2).enumerate() {
            if w[1].0 <= w[0].0 || w[1].0.is_nan() {
                return Err(EngineError::Setup(format!(
                    "table BC times must increase strictly: point {} has time {} after {}",
                    i + 1,
                    w[1].0,
                    w[0].0
                )));
            }
        }
        if !points.iter().all(|(t, v)| t.is_finite() && v.is_finite()) {
            return Err(EngineError::Setup(
                "table BC points must be finite numbers".into(),
            ));
        }
        let t_last = points[points.len() - 1].0;
        Ok(MasterBc {
            bctype: 12,
            ftype,
            target,
            law: BcLaw::Table { scale, points },
            node,
            direction,
            nsteps: trunc_steps(t_last / dt).max(0),
            elapsed: 0,
        })
    }

    /// How many numbers follow the direction in an extension record (docs/loading.md):
    /// bctype 10: `target gain vmax` (+ `area` for ftype 1); 11: `amplitude frequency rest
    /// duration`; 12: `scale`, then a FILE word; 13: `target vmax` (+ `area` for ftype 1); 14:
    /// none. `None` for a bctype that is not an extension.
    pub fn extension_fields(bctype: i64, ftype: i64) -> Option<usize> {
        match bctype {
            10 => Some(if ftype == 1 { 4 } else { 3 }),
            11 => Some(4),
            12 => Some(1),
            13 => Some(if ftype == 1 { 3 } else { 2 }),
            14 => Some(0),
            _ => None,
        }
    }

    /// An extension record `bctype ftype node dx dy dz values…` (bctype 10, 11, 12;
    /// docs/loading.md), with `values` the numbers after the direction
    /// ([`MasterBc::extension_fields`] of them) and, for bctype 12, the (time, value) points read
    /// from its FILE ([`read_history_csv`]).
    pub fn extension(
        bctype: i64,
        ftype: i64,
        node: i64,
        direction: Vec3,
        values: &[f64],
        points: Option<Vec<(f64, f64)>>,
        dt: f64,
    ) -> Result<MasterBc, EngineError> {
        let want = Self::extension_fields(bctype, ftype).ok_or_else(|| {
            EngineError::Setup(format!(
                "bctype {bctype} is not a bloks3d extension BC (10 servo, 11 pulse, 12 table, 13 pressure, 14 tilt)"
            ))
        })?;
        if values.len() != want {
            return Err(EngineError::Setup(format!(
                "bctype {bctype} ftype {ftype} needs {want} numbers after the direction, found {}",
                values.len()
            )));
        }
        match bctype {
            10 => {
                let force = target_force("servo (bctype 10)", ftype, values[0], values.get(3))?;
                Self::servo(ftype, node, direction, force, values[1], values[2])
            }
            13 => {
                let force = target_force("pressure (bctype 13)", ftype, values[0], values.get(2))?;
                Self::pressure(ftype, node, direction, force, values[1])
            }
            11 => Self::pulse(
                ftype, node, direction, values[0], values[1], values[2], values[3], dt,
            ),
            14 => Self::tilt(ftype, node, direction),
            _ => {
                let pts = points.ok_or_else(|| {
                    EngineError::Setup("table BC (bctype 12) needs the points of its FILE".into())
                })?;
                Self::table(ftype, node, direction, values[0], pts, dt)
            }
        }
    }

    fn ext_dof(node: i64, direction: &Vec3) -> Result<(), EngineError> {
        if node >= 0 && direction[node as usize] == 0.0 {
            return Err(EngineError::Setup(format!(
                "BC on DOF {node} has a zero direction component on that DOF ({direction:?})"
            )));
        }
        Ok(())
    }

    /// Whether the BC prescribes the motion of the whole body (node −1, rotation or translation):
    /// such a master is under pure displacement control (engine.md §4.4).
    pub fn is_whole_body_motion(&self) -> bool {
        self.node == -1 && self.target != BcTarget::Force && self.law != BcLaw::Tilt
    }

    /// Whether the BC is still acting (nsteps > 0).
    pub fn active(&self) -> bool {
        self.nsteps > 0
    }

    /// The scalar increment of a motion BC for its step k = `elapsed` (before it advances);
    /// servo increments are computed by the caller from the measured force.
    pub fn motion_increment(&self, dt: f64) -> f64 {
        let k = self.elapsed as f64;
        match &self.law {
            BcLaw::Constant { value, speed } => {
                if *value == 0.0 {
                    0.0
                } else {
                    speed * dt
                }
            }
            BcLaw::Sine {
                amplitude,
                frequency,
            } => {
                let w = 2.0 * std::f64::consts::PI * frequency;
                amplitude * ((w * (k + 1.0) * dt).sin() - (w * k * dt).sin())
            }
            BcLaw::Pulse {
                amplitude,
                frequency,
                rest,
            } => {
                amplitude
                    * (pulse_shape(*frequency, *rest, (k + 1.0) * dt)
                        - pulse_shape(*frequency, *rest, k * dt))
            }
            BcLaw::Table { scale, points } => {
                scale * (interpolate(points, (k + 1.0) * dt) - interpolate(points, k * dt))
            }
            BcLaw::Servo { .. } | BcLaw::Pressure { .. } | BcLaw::Tilt => 0.0,
        }
    }

    /// The scalar force of a force BC at its step k = `elapsed`.
    pub fn force_value(&self, dt: f64) -> f64 {
        let t = self.elapsed as f64 * dt;
        match &self.law {
            BcLaw::Constant { value, .. } => *value,
            BcLaw::Sine {
                amplitude,
                frequency,
            } => amplitude * (2.0 * std::f64::consts::PI * frequency * t).sin(),
            BcLaw::Pulse {
                amplitude,
                frequency,
                rest,
            } => amplitude * pulse_shape(*frequency, *rest, t),
            BcLaw::Table { scale, points } => scale * interpolate(points, t),
            BcLaw::Servo { .. } | BcLaw::Pressure { .. } | BcLaw::Tilt => 0.0,
        }
    }
}

/// The target force of a servo or pressure record: `value` N for ftype 0, `value` Pa × `area`
/// m² for ftype 1 (a stress target).
fn target_force(
    what: &str,
    ftype: i64,
    value: f64,
    area: Option<&f64>,
) -> Result<f64, EngineError> {
    match (ftype, area) {
        (0, _) => Ok(value),
        (1, Some(&a)) if a > 0.0 => Ok(value * a),
        (1, a) => Err(EngineError::Setup(format!(
            "{what} stress target needs a positive area, found {}",
            a.map_or_else(|| "none".to_string(), |a| a.to_string())
        ))),
        _ => Err(EngineError::Setup(format!(
            "{what} ftype must be 0 (force) or 1 (stress), found {ftype}"
        ))),
    }
}

fn ext_target(ftype: i64, what: &str) -> Result<BcTarget, EngineError> {
    match ftype {
        0 => Ok(BcTarget::Force),
        1 => Ok(BcTarget::Translation),
        _ => Err(EngineError::Setup(format!(
            "{what} ftype must be 0 (force) or 1 (displacement), found {ftype}"
        ))),
    }
}

/// Unit half-sine pulse train at time t (thesis Fig. 6.3): sin 2πf·τ for τ = t mod T below
/// 1/(2f), else 0, with T = 1/(2f) + rest.
pub fn pulse_shape(frequency: f64, rest: f64, t: f64) -> f64 {
    let half = 0.5 / frequency;
    let period = half + rest;
    let tau = t.rem_euclid(period);
    if tau < half {
        (2.0 * std::f64::consts::PI * frequency * tau).sin()
    } else {
        0.0
    }
}

/// Piecewise-linear interpolation in (time, value) points, held constant outside them.
pub fn interpolate(points: &[(f64, f64)], t: f64) -> f64 {
    let Some(first) = points.first() else {
        return 0.0;
    };
    if t <= first.0 {
        return first.1;
    }
    let last = points[points.len() - 1];
    if t >= last.0 {
        return last.1;
    }
    // First point with time > t (exists, t < last.0).
    let j = points.partition_point(|p| p.0 <= t);
    let (a, b) = (points[j - 1], points[j]);
    a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0)
}

/// Reads a (time, value) history from a CSV file: two numeric columns; blank lines and lines
/// starting with `#` are skipped, and a first row (after any such lines) that is not numeric
/// is taken as a header. Errors name the file, line and what was found.
pub fn read_history_csv(path: &std::path::Path) -> Result<Vec<(f64, f64)>, EngineError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| EngineError::Setup(format!("{name}: cannot read the history file: {e}")))?;
    parse_history_csv(&name, &text)
}

/// Parses history CSV text; `name` labels errors. See [`read_history_csv`].
pub fn parse_history_csv(name: &str, text: &str) -> Result<Vec<(f64, f64)>, EngineError> {
    let mut out = Vec::new();
    let mut first_row = true;
    for (i, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let header_allowed = std::mem::replace(&mut first_row, false);
        let cols: Vec<&str> = l
            .split(|c: char| c == ',' || c == ';' || c.is_whitespace())
            .filter(|s| !s.is_empty())
            .collect();
        let parsed: Option<(f64, f64)> = if cols.len() >= 2 {
            match (cols[0].parse::<f64>(), cols[1].parse::<f64>()) {
                (Ok(t), Ok(v)) => Some((t, v)),
                _ => None,
            }
        } else {
            None
        };
        match parsed {
            Some(p) => out.push(p),
            None if header_allowed => {} // header row
            None => {
                return Err(EngineError::Setup(format!(
                    "{name}:{}: expected two numbers `time,value`, found `{l}`",
                    i + 1
                )));
            }
        }
    }
    if out.is_empty() {
        return Err(EngineError::Setup(format!(
            "{name}: the history file has no (time, value) rows"
        )));
    }
    for w in out.windows(2) {
        if w[1].0 <= w[0].0 || w[1].0.is_nan() {
            return Err(EngineError::Setup(format!(
                "{name}: history times must increase strictly, found {} after {}",
                w[1].0, w[0].0
            )));
        }
    }
    Ok(out)
}

impl PlaneBc {
    /// A plane BC record `ftype dx dy dz value speed [duration]` (deck-format.md ABND/MBND): a
    /// whole-plane translation; nsteps = trunc(value/(speed·DT)) for ftype 0, trunc(duration/DT)
    /// for ftype 1, fixed with this `dt`. The original has no guard for speed 0 (a division by
    /// zero); here speed 0 gives nsteps 0, a BC that moves by 0.
    pub fn from_record(
        ftype: i64,
        direction: Vec3,
        value: f64,
        speed: f64,
        duration: Option<f64>,
        dt: f64,
    ) -> Result<PlaneBc, EngineError> {
        for (w, v) in [("value", value), ("speed", speed)] {
            check_finite(w, v)?;
        }
        if !direction.iter().all(|x| x.is_finite()) {
            return Err(EngineError::Setup(format!(
                "plane BC direction must be finite, found {direction:?}"
            )));
        }
        let (kind, nsteps) = match ftype {
            0 => (
                PlaneMotionKind::Constant { speed },
                if speed == 0.0 {
                    0
                } else {
                    trunc_steps(value / (speed * dt))
                },
            ),
            1 => {
                let d = duration.ok_or_else(|| {
                    EngineError::Setup(
                        "a sine plane BC (ftype 1) needs a duration after its speed (frequency)"
                            .into(),
                    )
                })?;
                check_finite("duration", d)?;
                (
                    PlaneMotionKind::Sine {
                        amplitude: value,
                        frequency: speed,
                    },
                    trunc_steps(d / dt),
                )
            }
            _ => {
                return Err(EngineError::Setup(format!(
                    "plane BC ftype must be 0 (constant rate) or 1 (sine), found {ftype}"
                )));
            }
        };
        Ok(PlaneBc {
            direction,
            kind,
            nsteps,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn legacy_nsteps_follow_facts_2() {
        // deck-format.md GENM BC list: nsteps = trunc(value/(speed·DT)); trunc(duration/DT); 0 for
        // speed 0; constant force unlimited.
        let d = Vec3::new(1.0, 0.0, 0.0);
        let b = MasterBc::legacy(1, 0, 0, d, 0.01, 0.1, None, 1e-3).unwrap();
        assert_eq!(b.nsteps, 100);
        let b = MasterBc::legacy(1, 0, 0, d, 0.0105, 0.1, None, 1e-3).unwrap();
        assert_eq!(b.nsteps, 105);
        let b = MasterBc::legacy(1, 0, 0, d, 0.0, 0.0, None, 1e-3).unwrap();
        assert_eq!(b.nsteps, 0);
        let b = MasterBc::legacy(1, 1, -1, d, 0.01, 2.0, Some(0.0255), 1e-3).unwrap();
        assert_eq!(b.nsteps, 25);
        let b = MasterBc::legacy(2, 0, -1, d, 5.0, 0.0, None, 1e-3).unwrap();
        assert_eq!(b.nsteps, i64::MAX);
        assert!(MasterBc::legacy(1, 1, -1, d, 0.01, 2.0, None, 1e-3).is_err());
        // Zero direction component on its own DOF is fatal (engine.md §4.4).
        assert!(MasterBc::legacy(1, 0, 1, d, 0.0, 0.0, None, 1e-3).is_err());
        // Rotation needs the whole body.
        assert!(MasterBc::legacy(0, 0, 2, Vec3::z(), 0.1, 1.0, None, 1e-3).is_err());
        assert!(MasterBc::legacy(3, 0, -1, d, 0.0, 0.0, None, 1e-3).is_err());
    }

    #[test]
    fn extension_records_follow_docs_loading() {
        // docs/loading.md: `10 1 2 0 0 -1 158000 0 0.05 0.09` = servo to 158 kPa × 0.09 m².
        assert_eq!(MasterBc::extension_fields(10, 1), Some(4));
        assert_eq!(MasterBc::extension_fields(10, 0), Some(3));
        assert_eq!(MasterBc::extension_fields(11, 0), Some(4));
        assert_eq!(MasterBc::extension_fields(12, 1), Some(1));
        assert_eq!(MasterBc::extension_fields(1, 0), None);
        let d = Vec3::new(0.0, 0.0, -1.0);
        let b = MasterBc::extension(10, 1, 2, d, &[158000.0, 0.0, 0.05, 0.09], None, 1e-4).unwrap();
        match b.law {
            BcLaw::Servo { target, .. } => assert!((target - 14220.0).abs() < 1e-9),
            _ => panic!("not a servo"),
        }
        assert!(MasterBc::extension(10, 1, 2, d, &[1.0, 0.0, 0.05], None, 1e-4).is_err());
        let b = MasterBc::extension(11, 1, -1, d, &[0.01, 1.0, 0.5, 2.0], None, 0.25).unwrap();
        assert_eq!(b.nsteps, 8);
        assert!(MasterBc::extension(12, 0, 2, d, &[2.0], None, 1e-3).is_err());
        let b = MasterBc::extension(
            12,
            0,
            2,
            d,
            &[2.0],
            Some(vec![(0.0, 1.0), (0.5, 2.0)]),
            0.25,
        )
        .unwrap();
        assert_eq!(b.nsteps, 2);
    }

    #[test]
    fn pulse_shape_is_half_sine_then_rest() {
        // Thesis Fig. 6.3: a 1 Hz pulse = 0.5 s half-sine + 0.5 s rest.
        let s = |t| pulse_shape(1.0, 0.5, t);
        assert!((s(0.25) - 1.0).abs() < 1e-12);
        assert!((s(0.125) - (std::f64::consts::PI / 4.0).sin()).abs() < 1e-12);
        assert_eq!(s(0.75), 0.0);
        assert!((s(1.25) - 1.0).abs() < 1e-12);
        assert_eq!(s(0.0), 0.0);
        // 5 Hz with 0.2 s rest: pulse 0.1 s, period 0.3 s.
        assert!((pulse_shape(5.0, 0.2, 0.35) - 1.0).abs() < 1e-12);
        assert_eq!(pulse_shape(5.0, 0.2, 0.2), 0.0);
    }

    #[test]
    fn table_interpolates_linearly_and_holds_ends() {
        let p = vec![(0.0, 0.0), (1.0, 10.0), (3.0, 0.0)];
        assert_eq!(interpolate(&p, -1.0), 0.0);
        assert!((interpolate(&p, 0.5) - 5.0).abs() < 1e-12);
        assert!((interpolate(&p, 1.0) - 10.0).abs() < 1e-12);
        assert!((interpolate(&p, 2.5) - 2.5).abs() < 1e-12);
        assert_eq!(interpolate(&p, 9.0), 0.0);
    }

    #[test]
    fn history_csv_header_comments_errors() {
        let p = parse_history_csv("h.csv", "time,force\n# c\n0,0\n0.5, 100\n\n1.0;50\n").unwrap();
        assert_eq!(p, vec![(0.0, 0.0), (0.5, 100.0), (1.0, 50.0)]);
        // Comment lines before the header (decks/halftrack-track-load.csv says where it came
        // from): the header is the first row that is not skipped.
        let p =
            parse_history_csv("h.csv", "# made by\n\n# ...\ntime_s,force_n\n0,1\n1,2\n").unwrap();
        assert_eq!(p, vec![(0.0, 1.0), (1.0, 2.0)]);
        // Only that one row: a second non-numeric row is an error at its line.
        let e = parse_history_csv("h.csv", "# c\nt,v\nt,v\n0,0\n").unwrap_err();
        assert!(e.to_string().contains("h.csv:3"), "{e}");
        let e = parse_history_csv("h.csv", "0,0\n0.5,x\n").unwrap_err();
        assert!(e.to_string().contains("h.csv:2"), "{e}");
        assert!(parse_history_csv("h.csv", "0,0\n0,1\n").is_err());
        assert!(parse_history_csv("h.csv", "t,v\n").is_err());
    }

    #[test]
    fn plane_record_nsteps() {
        // deck-format.md ABND: trunc(value/(speed·DT)), trunc(duration/DT).
        let b = PlaneBc::from_record(0, Vec3::z(), 0.02, 0.1, None, 1e-3).unwrap();
        assert_eq!(b.nsteps, 200);
        let b = PlaneBc::from_record(1, Vec3::z(), 0.02, 3.0, Some(0.5), 1e-3).unwrap();
        assert_eq!(b.nsteps, 500);
        assert!(PlaneBc::from_record(2, Vec3::z(), 0.02, 3.0, Some(0.5), 1e-3).is_err());
        let b = PlaneBc::from_record(0, Vec3::z(), 0.02, 0.0, None, 1e-3).unwrap();
        assert_eq!(b.nsteps, 0);
    }
}

//! Central-difference integration of a rigid block (thesis Eq. 2.13–2.17; engine.md §4.3) with the
//! original's damped update v ← (AA1·v + DT·F/m)·AA2 and its first-step halving.
//!
//! Rotation is integrated in the principal frame with the gyroscopic terms
//! T₁ += (I₂−I₃)ω₂ω₃ (cyclic). The original evaluates them with the old ω (explicit); here they
//! are evaluated at the mid-step ω (ω_old + ω_new)/2 and the update is iterated to a fixed point,
//! the implicit midpoint rule, which keeps |L| and the rotational kinetic energy of a torque-free
//! body to round-off (the explicit form drifts by O((ωΔt)²) per step). With damping and torque
//! the update is the original's formula. The orientation is a unit quaternion turned by the
//! exact rotation of Δθ = ω·DT (the original's Rodrigues matrix of the same vector).

use super::body::Block;
use crate::geom::Vec3;
use nalgebra::UnitQuaternion;

/// Upper bound on the implicit-midpoint passes of the gyroscopic update.
const MAX_GYRO_PASSES: usize = 12;

/// Constants of one integration step.
#[derive(Clone, Copy, Debug)]
pub struct StepConstants {
    /// Time step.
    pub dt: f64,
    /// Global damping AA1.
    pub aa1: f64,
    /// Global damping AA2.
    pub aa2: f64,
    /// ZERO: an angular step |Δθ| below it sets ω to 0 (engine.md §4.3).
    pub zero: f64,
    /// Halve the new velocities (c = 0 of a RUNN not after RRST).
    pub halve: bool,
    /// CNFG PROBLEMDIMENSION 2D (engine.md §4.8): y motion and x/z rotation are zeroed.
    pub two_d: bool,
    /// Local damping α of the individual blocks (LDMP; 0: off).
    pub local_damping: f64,
}

/// Local damping (LDMP, engine.md §4.3): each component of the resultant loses α times its
/// magnitude against the direction of the half-step velocity in that component,
/// F_i − α·|F_i|·sign(v_i); a component at rest (v_i = 0) is left alone.
fn locally_damped(f: Vec3, v: &Vec3, alpha: f64) -> Vec3 {
    let damp = |f: f64, v: f64| {
        if v > 0.0 {
            f - alpha * f.abs()
        } else if v < 0.0 {
            f + alpha * f.abs()
        } else {
            f
        }
    };
    Vec3::new(damp(f.x, v.x), damp(f.y, v.y), damp(f.z, v.z))
}

/// Advances one free rigid block by one step from its constant and contact loads, updates its
/// global corners and step move, and clears its contact loads.
pub fn integrate_block(b: &mut Block, k: &StepConstants) {
    let mut f = b.const_force + b.contact_force;
    let mut t = b.const_moment + b.contact_moment;
    if k.two_d {
        // Plane motion in x–z: no y force, rotation about y only (engine.md §4.8).
        f.y = 0.0;
        t.x = 0.0;
        t.z = 0.0;
        b.velocity.y = 0.0;
        b.angular_velocity.x = 0.0;
        b.angular_velocity.z = 0.0;
    }
    if k.local_damping > 0.0 {
        f = locally_damped(f, &b.velocity, k.local_damping);
        t = locally_damped(t, &b.angular_velocity, k.local_damping);
    }
    let (v, w, dtheta) = advance(
        b.velocity,
        b.angular_velocity,
        &b.orientation,
        b.mass,
        &b.moments,
        &f,
        &t,
        k,
    );
    let (mut v, mut w) = (v, w);
    if k.two_d {
        v.y = 0.0;
        w.x = 0.0;
        w.z = 0.0;
    }
    b.velocity = v;
    b.position += v * k.dt;
    b.angular_velocity = w;
    if let Some(dq) = dtheta {
        b.orientation *= dq;
        b.orientation.renormalize();
    }
    b.contact_force = Vec3::zeros();
    b.contact_moment = Vec3::zeros();
    refresh_corners(b);
}

/// Recomputes the global corners and records the largest corner move of the step.
pub fn refresh_corners(b: &mut Block) {
    let r = b.orientation.to_rotation_matrix();
    let n = b.shape.corners.len();
    if b.world_corners.len() != n {
        b.world_corners.resize(n, b.position);
    }
    let mut mv2: f64 = 0.0;
    let rs = r.matrix() * b.scale;
    let pos = b.position;
    for (w, c) in b.world_corners.iter_mut().zip(b.shape.corners.iter()) {
        let nw = pos + rs * c;
        let d2 = (nw - *w).norm_squared();
        // `f64::max` without its NaN branches: a NaN move leaves mv2 as `max` would.
        if d2 > mv2 {
            mv2 = d2;
        }
        *w = nw;
    }
    b.step_move = mv2.sqrt();
}

/// The damped central-difference update of one rigid body (Eq. 2.15–2.16 with engine.md §4.3).
/// Returns the new velocity, the new angular velocity (global) and the body-frame rotation
/// increment (None when |Δθ| < ZERO, which also zeroes ω).
#[allow(clippy::too_many_arguments)]
pub fn advance(
    v: Vec3,
    w_global: Vec3,
    q: &UnitQuaternion<f64>,
    mass: f64,
    moments: &Vec3,
    force: &Vec3,
    torque: &Vec3,
    k: &StepConstants,
) -> (Vec3, Vec3, Option<UnitQuaternion<f64>>) {
    let mut v = (k.aa1 * v + force * (k.dt / mass)) * k.aa2;
    if k.halve {
        v *= 0.5;
    }
    // Principal frame.
    let w0 = q.inverse_transform_vector(&w_global);
    let tb = q.inverse_transform_vector(torque);
    let i = moments;
    let mut w1 = w0;
    // Fixed point of the implicit midpoint; each pass gains a factor ~ω·DT, so a few passes
    // reach round-off. A bounded, input-determined number of passes keeps it deterministic.
    for _ in 0..MAX_GYRO_PASSES {
        let m = (w0 + w1) * 0.5;
        let g = Vec3::new(
            (i.y - i.z) * m.y * m.z,
            (i.z - i.x) * m.z * m.x,
            (i.x - i.y) * m.x * m.y,
        );
        let next = Vec3::new(
            (k.aa1 * w0.x + k.dt * (tb.x + g.x) / i.x) * k.aa2,
            (k.aa1 * w0.y + k.dt * (tb.y + g.y) / i.y) * k.aa2,
            (k.aa1 * w0.z + k.dt * (tb.z + g.z) / i.z) * k.aa2,
        );
        let done = (next - w1).norm_squared() <= 1e-30 * next.norm_squared();
        w1 = next;
        if done {
            break;
        }
    }
    if k.halve {
        w1 *= 0.5;
    }
    let dtheta = w1 * k.dt;
    if dtheta.norm() < k.zero {
        return (v, Vec3::zeros(), None);
    }
    let dq = UnitQuaternion::from_scaled_axis(dtheta);
    // Rotation about ω itself leaves ω unchanged, so old and new frames map it alike.
    (v, q.transform_vector(&w1), Some(dq))
}

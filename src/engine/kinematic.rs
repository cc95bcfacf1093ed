//! Kinematic and force engines (YADE/SudoDEM's `TranslationEngine`, `RotationEngine`,
//! `HarmonicMotionEngine`, `HarmonicRotationEngine`, `HelixEngine`, `CombinedKinematicEngine`,
//! `StepDisplacer`, `ForceEngine`, `TorqueEngine`, `GravityEngine`, `CentralGravityEngine`,
//! `AxialGravityEngine`): they prescribe the velocity, the spin, the displacement or an extra
//! force of a list of bodies every step.
//!
//! A non-dynamic body keeps the velocity it is given and the integrator moves it by that
//! velocity, so walls and facets can be driven; a dynamic body's velocity is overwritten each
//! step before the integrator adds the step's acceleration. The velocity a kinematic engine sets
//! at time t is the one the integrator moves the body with over the step [t, t + dt]: the
//! engines set the mean velocity of the step (the secant of the prescribed trajectory), so that
//! the positions follow the prescribed motion to round-off instead of to O(dt) — a rigid
//! rotation about a point moves the body along the chord of its circle, a harmonic motion by the
//! exact increment of its cosine.
//!
//! Force engines add to the step's forces and torques: place them after `ForceResetter`.

use super::StepContext;
use crate::error::SimError;
use crate::math::{Linear, Real};
use crate::space::Space;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// What a [`KinematicEngine`] prescribes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Motion {
    /// `TranslationEngine`: velocity `velocity · axis/|axis|`.
    Translation {
        /// Speed (signed) along the axis.
        velocity: Real,
        /// Direction (normalised when used; 2D uses x, y).
        axis: [Real; 3],
    },
    /// `RotationEngine`: angular velocity `angular_velocity · axis/|axis|`; with
    /// `around_zero`, also the velocity of a rigid rotation about `zero_point` (the chord of the
    /// step, `(R(ω dt) r − r)/dt` with `r = x − zero_point`; 2D: about z, `axis` unused).
    Rotation {
        /// Spin rate (signed) about the axis.
        angular_velocity: Real,
        /// Axis direction (normalised when used).
        axis: [Real; 3],
        /// Rotate the bodies' positions about `zero_point` too.
        around_zero: bool,
        /// Centre of the rotation.
        zero_point: [Real; 3],
    },
    /// `ForceEngine`: an extra force on each body every step (after `ForceResetter`).
    Force {
        /// The force.
        force: [Real; 3],
    },
    /// `HarmonicMotionEngine`: per component k, the displacement
    /// `x_k(t) − x_k(0) = A_k (cos(2π f_k t + φ_k) − cos φ_k)`, whose velocity is
    /// `−A_k 2π f_k sin(2π f_k t + φ_k)`. The velocity set at time t is its mean over the step,
    /// `−2 A_k sin(2π f_k (t + dt/2) + φ_k) sin(π f_k dt)/dt`. With the default phase π/2 the body
    /// oscillates about its initial position, `−A sin(2π f t)`.
    HarmonicMotion {
        /// Amplitude `A` \[m\].
        amplitude: [Real; 3],
        /// Frequency `f` \[Hz\] (≥ 0).
        frequency: [Real; 3],
        /// Phase `φ` \[rad\].
        phase: [Real; 3],
    },
    /// `HarmonicRotationEngine`: a rotation about `axis` by the angle
    /// `θ(t) = A (cos(2π f t + φ) − cos φ)` (the scalar form of [`Motion::HarmonicMotion`]),
    /// optionally about `zero_point` as in [`Motion::Rotation`].
    HarmonicRotation {
        /// Angular amplitude `A` \[rad\].
        amplitude: Real,
        /// Frequency `f` \[Hz\] (≥ 0).
        frequency: Real,
        /// Phase `φ` \[rad\].
        phase: Real,
        /// Axis direction (normalised when used; 2D: z).
        axis: [Real; 3],
        /// Rotate the bodies' positions about `zero_point` too.
        around_zero: bool,
        /// Centre of the rotation.
        zero_point: [Real; 3],
    },
    /// `HelixEngine`: the rotation of [`Motion::Rotation`] plus a translation at
    /// `linear_velocity` along the rotation axis (3D only: the 2D axis is out of the plane).
    Helix {
        /// Speed (signed) along the axis.
        linear_velocity: Real,
        /// Spin rate (signed) about the axis.
        angular_velocity: Real,
        /// Axis direction (normalised when used).
        axis: [Real; 3],
        /// Rotate the bodies' positions about `zero_point` too.
        around_zero: bool,
        /// Centre of the rotation.
        zero_point: [Real; 3],
        /// Angle turned so far (`angular_velocity · dt` summed over the steps it ran).
        angle_turned: Real,
    },
    /// `CombinedKinematicEngine`: the velocities and spins of the bodies `ids` of the engine are
    /// zeroed, then each part adds its contribution (YADE's semantics). The parts act on the
    /// combined engine's `ids` (their own `ids` are kept, unused, as in YADE where the combined
    /// engine takes the first part's). Parts: [`Motion::Translation`], [`Motion::Rotation`],
    /// [`Motion::HarmonicMotion`], [`Motion::HarmonicRotation`], [`Motion::Helix`].
    Combined(Vec<KinematicEngine>),
    /// `TorqueEngine`: an extra torque on each body every step (2D: the z component).
    Torque {
        /// The torque.
        moment: [Real; 3],
    },
    /// `GravityEngine`: the force `m g` on every dynamic body whose `mask` shares a bit with
    /// `mask` (every dynamic body when `mask` is 0); `ids` is not used.
    Gravity {
        /// Acceleration `g` (2D: x, y).
        gravity: [Real; 3],
        /// Group mask of the bodies it acts on (0: all).
        mask: i32,
    },
    /// `CentralGravityEngine`: the force `m a u` on every dynamic body but `central_body`, `u`
    /// the unit vector from the body to the central body and `a = accel` (or `accel/r²` with
    /// `reciprocal`, r the distance); a body at the central body's position gets no force.
    CentralGravity {
        /// The body all others are attracted to (`None`: not set yet, an error when run).
        central_body: Option<usize>,
        /// Acceleration magnitude (with `reciprocal`: times r²).
        accel: Real,
        /// Acceleration `accel/r²` instead of `accel`.
        reciprocal: bool,
        /// Group mask of the bodies it acts on (0: all).
        mask: i32,
    },
    /// `AxialGravityEngine`: the force `m a u` on every dynamic body, `u` the unit vector from
    /// the body towards the axis through `axis_point` along `axis_direction`, perpendicular to
    /// the axis (`a = acceleration`, independent of the distance); a body on the axis gets none.
    AxialGravity {
        /// A point of the axis.
        axis_point: [Real; 3],
        /// Direction of the axis (normalised when used).
        axis_direction: [Real; 3],
        /// Acceleration magnitude.
        acceleration: Real,
        /// Group mask of the bodies it acts on (0: all).
        mask: i32,
    },
    /// `StepDisplacer`: every step, `pos += mov` and `ori = rot · ori`; with `set_velocities`,
    /// the velocity `mov/dt` and the spin `θ u/dt` (`rot` = rotation by θ about u) instead, so
    /// that the integrator makes the same step (2D: `rot` must be a rotation about z).
    StepDisplacer {
        /// Displacement per step.
        mov: [Real; 3],
        /// Rotation per step, quaternion `w, x, y, z` (normalised when used).
        rot: [Real; 4],
        /// Prescribe the velocities instead of moving the bodies.
        set_velocities: bool,
    },
}

/// An engine prescribing a [`Motion`] of the bodies `ids`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KinematicEngine {
    /// The bodies it drives (unused by the gravity engines, which act on all bodies).
    pub ids: Vec<usize>,
    /// What it prescribes.
    pub motion: Motion,
}

fn unit(a: &[Real; 3], name: &str, class: &str) -> Result<[Real; 3], SimError> {
    // Scale first so that huge or tiny components neither overflow nor underflow.
    let m = a.iter().fold(0.0 as Real, |m, x| m.max(x.abs()));
    if !(m > 0.0 && m.is_finite()) {
        return Err(SimError::range(name, format!("{a:?}"), &format!("{class}: must be a finite non-zero vector")));
    }
    let s = [a[0] / m, a[1] / m, a[2] / m];
    let n = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
    Ok([s[0] / n, s[1] / n, s[2] / n])
}

fn finite3(a: &[Real; 3], name: &str, class: &str) -> Result<(), SimError> {
    if a.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(SimError::range(name, format!("{a:?}"), &format!("{class}: components must be finite")))
    }
}

fn finite(x: Real, name: &str, class: &str) -> Result<(), SimError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(SimError::range(name, x, &format!("{class}: must be finite")))
    }
}

fn frequency_ok(f: Real, name: &str, class: &str) -> Result<(), SimError> {
    if f.is_finite() && f >= 0.0 {
        Ok(())
    } else {
        Err(SimError::range(name, f, &format!("{class}: a frequency must be a finite number >= 0")))
    }
}

/// Mean rate of `θ(t) = A (cos(2π f t + φ) − cos φ)` over `[t, t + dt]`, without cancellation.
fn harmonic_rate(a: Real, f: Real, phase: Real, t: Real, dt: Real) -> Real {
    let w = 2.0 * PI * f;
    -2.0 * a * (w * (t + 0.5 * dt) + phase).sin() * (0.5 * w * dt).sin() / dt
}

/// A 3-vector as an angular quantity of the dimension (2D: its z component).
fn ang<D: Space>(w: &[Real; 3]) -> D::A {
    D::A::from_slice(&w[3 - D::A::LEN..])
}

/// The velocity contribution of a kinematic motion for one step: a uniform velocity, a spin
/// and, for a rotation about a point, that point and the step's rotation.
struct Kin<D: Space> {
    vel: Option<D::V>,
    spin: Option<D::A>,
    about: Option<About<D>>,
}

/// A rotation about a point: the point and the rotation of one step.
type About<D> = (<D as crate::math::Dim>::V, <D as crate::math::Dim>::R);

impl<D: Space> Kin<D> {
    /// The velocity of a body at `x` over the step (None: not prescribed).
    fn velocity(&self, x: &D::V, dt: Real) -> Option<D::V> {
        let chord = self.about.as_ref().map(|(z, r)| {
            let rel = *x - *z;
            (D::rotate(r, &rel) - rel) * (1.0 / dt)
        });
        match (self.vel, chord) {
            (None, None) => None,
            (v, c) => Some(v.unwrap_or_else(D::V::zero) + c.unwrap_or_else(D::V::zero)),
        }
    }
}

/// The spin `w`, and the rotation about `zero` when `around_zero`.
fn spin_about<D: Space>(w: &[Real; 3], around_zero: bool, zero: &[Real; 3], dt: Real) -> (D::A, Option<About<D>>) {
    let wa = ang::<D>(w);
    let about = around_zero.then(|| (D::V::from_slice(&zero[..D::N]), D::integrate_rotation(&D::identity(), &wa, dt)));
    (wa, about)
}

impl Motion {
    /// The axis of a rotation: normalised in 3D, z in 2D.
    fn rotation_axis<D: Space>(axis: &[Real; 3], class: &str) -> Result<[Real; 3], SimError> {
        if D::N == 3 {
            unit(axis, "rotationAxis", class)
        } else {
            Ok([0.0, 0.0, 1.0])
        }
    }

    /// The velocity contribution of a kinematic motion at time `t` (None: not kinematic).
    fn kin<D: Space>(&self, class: &str, t: Real, dt: Real) -> Result<Option<Kin<D>>, SimError> {
        Ok(Some(match self {
            Motion::Translation { velocity, axis } => {
                finite(*velocity, "velocity", class)?;
                let u = unit(axis, "translationAxis", class)?;
                Kin { vel: Some(D::V::from_slice(&u[..D::N]) * *velocity), spin: None, about: None }
            }
            Motion::Rotation { angular_velocity, axis, around_zero, zero_point } => {
                finite(*angular_velocity, "angularVelocity", class)?;
                finite3(zero_point, "zeroPoint", class)?;
                let u = Self::rotation_axis::<D>(axis, class)?;
                let w = u.map(|c| c * angular_velocity);
                let (spin, about) = spin_about::<D>(&w, *around_zero, zero_point, dt);
                Kin { vel: None, spin: Some(spin), about }
            }
            Motion::HarmonicMotion { amplitude, frequency, phase } => {
                finite3(amplitude, "A", class)?;
                finite3(phase, "fi", class)?;
                for f in &frequency[..D::N] {
                    frequency_ok(*f, "f", class)?;
                }
                let mut v = D::V::zero();
                for k in 0..D::N {
                    v.set(k, harmonic_rate(amplitude[k], frequency[k], phase[k], t, dt));
                }
                Kin { vel: Some(v), spin: None, about: None }
            }
            Motion::HarmonicRotation { amplitude, frequency, phase, axis, around_zero, zero_point } => {
                finite(*amplitude, "A", class)?;
                finite(*phase, "fi", class)?;
                frequency_ok(*frequency, "f", class)?;
                finite3(zero_point, "zeroPoint", class)?;
                let u = Self::rotation_axis::<D>(axis, class)?;
                let rate = harmonic_rate(*amplitude, *frequency, *phase, t, dt);
                let (spin, about) = spin_about::<D>(&u.map(|c| c * rate), *around_zero, zero_point, dt);
                Kin { vel: None, spin: Some(spin), about }
            }
            Motion::Helix { linear_velocity, angular_velocity, axis, around_zero, zero_point, .. } => {
                finite(*linear_velocity, "linearVelocity", class)?;
                finite(*angular_velocity, "angularVelocity", class)?;
                finite3(zero_point, "zeroPoint", class)?;
                if D::N == 2 && *linear_velocity != 0.0 {
                    return Err(SimError::range(
                        "linearVelocity",
                        linear_velocity,
                        "HelixEngine in 2D: the rotation axis is z, out of the plane: must be 0 (use a TranslationEngine for an in-plane motion)",
                    ));
                }
                let u = Self::rotation_axis::<D>(axis, class)?;
                let (spin, about) = spin_about::<D>(&u.map(|c| c * angular_velocity), *around_zero, zero_point, dt);
                let vel = D::V::from_slice(&u[..D::N]) * *linear_velocity;
                Kin { vel: Some(vel), spin: Some(spin), about }
            }
            _ => return Ok(None),
        }))
    }

    /// Advance the state a motion keeps (the angle a helix turned) by one step.
    fn advance(&mut self, dt: Real) {
        match self {
            Motion::Helix { angular_velocity, angle_turned, .. } => *angle_turned += *angular_velocity * dt,
            Motion::Combined(parts) => parts.iter_mut().for_each(|p| p.motion.advance(dt)),
            _ => {}
        }
    }

    /// Does the motion act on the bodies `ids` (the gravity engines act on all bodies)?
    pub fn uses_ids(&self) -> bool {
        !matches!(self, Motion::Gravity { .. } | Motion::CentralGravity { .. } | Motion::AxialGravity { .. })
    }

    /// Can the motion be a part of [`Motion::Combined`]?
    pub fn combinable(&self) -> bool {
        matches!(
            self,
            Motion::Translation { .. }
                | Motion::Rotation { .. }
                | Motion::HarmonicMotion { .. }
                | Motion::HarmonicRotation { .. }
                | Motion::Helix { .. }
        )
    }

    /// SudoDEM's class name of the engine with this motion.
    pub fn class_name(&self) -> &'static str {
        match self {
            Motion::Translation { .. } => "TranslationEngine",
            Motion::Rotation { .. } => "RotationEngine",
            Motion::Force { .. } => "ForceEngine",
            Motion::HarmonicMotion { .. } => "HarmonicMotionEngine",
            Motion::HarmonicRotation { .. } => "HarmonicRotationEngine",
            Motion::Helix { .. } => "HelixEngine",
            Motion::Combined(_) => "CombinedKinematicEngine",
            Motion::Torque { .. } => "TorqueEngine",
            Motion::Gravity { .. } => "GravityEngine",
            Motion::CentralGravity { .. } => "CentralGravityEngine",
            Motion::AxialGravity { .. } => "AxialGravityEngine",
            Motion::StepDisplacer { .. } => "StepDisplacer",
        }
    }
}

/// Does a body with group mask `body_mask` belong to an engine's `mask` (0: every body)?
fn in_mask(mask: i32, body_mask: i32) -> bool {
    mask == 0 || mask & body_mask != 0
}

/// The rotation vector (angle · axis) of the quaternion `q = (w, x, y, z)`, angle in [0, π].
fn rotation_vector(q: &[Real; 4], class: &str) -> Result<[Real; 3], SimError> {
    let m = q.iter().fold(0.0 as Real, |m, x| m.max(x.abs()));
    if !(m > 0.0 && m.is_finite()) {
        return Err(SimError::range(
            "rot",
            format!("{q:?}"),
            &format!("{class}: must be a finite non-zero quaternion"),
        ));
    }
    let (mut w, mut v) = (q[0] / m, [q[1] / m, q[2] / m, q[3] / m]);
    if w < 0.0 {
        // q and −q are the same rotation: take the angle in [0, π].
        w = -w;
        v = v.map(|c| -c);
    }
    let s = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if s == 0.0 {
        return Ok([0.0; 3]);
    }
    // atan2 keeps the small angles of a step accurate (2 acos(w) loses half the digits).
    let angle = 2.0 * s.atan2(w);
    Ok(v.map(|c| c / s * angle))
}

impl KinematicEngine {
    /// SudoDEM's class name.
    pub fn class_name(&self) -> &'static str {
        self.motion.class_name()
    }

    /// Apply the motion to the bodies of `ctx`.
    pub fn run<D: Space>(&mut self, ctx: &mut StepContext<'_, D>) -> Result<(), SimError> {
        let class = self.class_name();
        let n = ctx.bodies.len();
        if self.motion.uses_ids() {
            if let Some(&bad) = self.ids.iter().find(|&&i| i >= n) {
                return Err(SimError::range("ids", bad, &format!("{class}: must be body ids (0..{n})")));
            }
        }
        let (t, dt) = (ctx.time, ctx.dt);
        match &self.motion {
            Motion::Combined(parts) => {
                let mut kins = Vec::with_capacity(parts.len());
                for (j, p) in parts.iter().enumerate() {
                    let pc = p.class_name();
                    match p.motion.kin::<D>(pc, t, dt)? {
                        Some(k) => kins.push(k),
                        None => {
                            return Err(SimError::range(
                                &format!("comb[{j}]"),
                                pc,
                                "CombinedKinematicEngine: only TranslationEngine, RotationEngine, HarmonicMotionEngine, HarmonicRotationEngine and HelixEngine can be combined",
                            ))
                        }
                    }
                }
                for &i in &self.ids {
                    let st = &mut ctx.bodies[i].state;
                    let x = st.pos;
                    st.vel = D::V::zero();
                    st.ang_vel = D::A::zero();
                    for k in &kins {
                        if let Some(v) = k.velocity(&x, dt) {
                            st.vel += v;
                        }
                        if let Some(w) = k.spin {
                            st.ang_vel += w;
                        }
                    }
                }
                self.motion.advance(dt);
            }
            Motion::Force { force } => {
                finite3(force, "force", class)?;
                let f = D::V::from_slice(&force[..D::N]);
                for &i in &self.ids {
                    ctx.forces.add_force(i, f, false);
                }
            }
            Motion::Torque { moment } => {
                finite3(moment, "moment", class)?;
                if D::N == 2 && (moment[0] != 0.0 || moment[1] != 0.0) {
                    return Err(SimError::range(
                        "moment",
                        format!("{moment:?}"),
                        "TorqueEngine in 2D: a moment about z (a number)",
                    ));
                }
                let m = ang::<D>(moment);
                for &i in &self.ids {
                    ctx.forces.add_torque(i, m, false);
                }
            }
            Motion::Gravity { gravity, mask } => {
                finite3(gravity, "gravity", class)?;
                let g = D::V::from_slice(&gravity[..D::N]);
                for b in ctx.bodies.iter().filter(|b| b.dynamic && b.clump.is_none() && in_mask(*mask, b.mask)) {
                    ctx.forces.add_force(b.id, g * b.state.mass, false);
                }
            }
            Motion::CentralGravity { central_body, accel, reciprocal, mask } => {
                finite(*accel, "accel", class)?;
                let c = match central_body {
                    Some(c) if *c < n => *c,
                    other => {
                        let v = other.map_or("-1 (not set)".to_string(), |c| c.to_string());
                        return Err(SimError::range("centralBody", v, &format!("{class}: must be a body id (0..{n})")));
                    }
                };
                let pc = ctx.bodies[c].state.pos;
                for b in
                    ctx.bodies.iter().filter(|b| b.dynamic && b.clump.is_none() && b.id != c && in_mask(*mask, b.mask))
                {
                    let d = pc - b.state.pos;
                    let r2 = d.norm2();
                    if r2 == 0.0 {
                        continue;
                    }
                    let r = r2.sqrt();
                    let a = if *reciprocal { accel / r2 } else { *accel };
                    ctx.forces.add_force(b.id, d * (b.state.mass * a / r), false);
                }
            }
            Motion::AxialGravity { axis_point, axis_direction, acceleration, mask } => {
                finite(*acceleration, "acceleration", class)?;
                finite3(axis_point, "axisPoint", class)?;
                let u3 = unit(axis_direction, "axisDirection", class)?;
                let u = D::V::from_slice(&u3[..D::N]);
                if u.norm2() == 0.0 {
                    return Err(SimError::range(
                        "axisDirection",
                        format!("{axis_direction:?}"),
                        "AxialGravityEngine in 2D: must have a non-zero x or y component",
                    ));
                }
                let u = u * (1.0 / u.norm());
                let p = D::V::from_slice(&axis_point[..D::N]);
                for b in ctx.bodies.iter().filter(|b| b.dynamic && b.clump.is_none() && in_mask(*mask, b.mask)) {
                    let r = b.state.pos - p;
                    let perp = r - u * r.dot(&u);
                    let d = perp.norm();
                    if d == 0.0 {
                        continue;
                    }
                    ctx.forces.add_force(b.id, perp * (-b.state.mass * acceleration / d), false);
                }
            }
            Motion::StepDisplacer { mov, rot, set_velocities } => {
                finite3(mov, "mov", class)?;
                let rv = rotation_vector(rot, class)?;
                if D::N == 2 && (rv[0] != 0.0 || rv[1] != 0.0) {
                    return Err(SimError::range(
                        "rot",
                        format!("{rot:?}"),
                        "StepDisplacer in 2D: must be a rotation about z (an angle)",
                    ));
                }
                let m = D::V::from_slice(&mov[..D::N]);
                let w = ang::<D>(&rv);
                for &i in &self.ids {
                    let st = &mut ctx.bodies[i].state;
                    if *set_velocities {
                        st.vel = m * (1.0 / dt);
                        st.ang_vel = w * (1.0 / dt);
                    } else {
                        st.pos += m;
                        st.ori = D::integrate_rotation(&st.ori, &w, 1.0);
                    }
                }
            }
            _ => {
                // A single motion sets what it prescribes and leaves the rest.
                if let Some(k) = self.motion.kin::<D>(class, t, dt)? {
                    for &i in &self.ids {
                        let st = &mut ctx.bodies[i].state;
                        if let Some(v) = k.velocity(&st.pos, dt) {
                            st.vel = v;
                        }
                        if let Some(w) = k.spin {
                            st.ang_vel = w;
                        }
                    }
                    self.motion.advance(dt);
                }
            }
        }
        Ok(())
    }
}

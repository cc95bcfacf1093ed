//! Kinematic and force engines (YADE/SudoDEM's `TranslationEngine`, `RotationEngine`,
//! `ForceEngine`): they prescribe the velocity, the spin or an extra force of a list of bodies
//! every step. A non-dynamic body keeps the velocity it is given and the integrator moves it by
//! that velocity, so walls and facets can be driven; a dynamic body's velocity is overwritten
//! each step before the integrator adds the step's acceleration.

use super::StepContext;
use crate::error::SimError;
use crate::math::{Linear, Real};
use crate::space::Space;
use serde::{Deserialize, Serialize};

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
    /// `around_zero`, also the velocity `ω × (x − zero_point)` of a rigid rotation about
    /// `zero_point` (2D: about z, `axis` unused).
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
}

/// An engine prescribing a [`Motion`] of the bodies `ids`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KinematicEngine {
    /// The bodies it drives.
    pub ids: Vec<usize>,
    /// What it prescribes.
    pub motion: Motion,
}

fn unit(a: &[Real; 3]) -> Result<[Real; 3], SimError> {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    if !(n > 0.0 && n.is_finite()) {
        return Err(SimError::range("axis", format!("{a:?}"), "must be a finite non-zero vector"));
    }
    Ok([a[0] / n, a[1] / n, a[2] / n])
}

impl KinematicEngine {
    /// SudoDEM's class name.
    pub fn class_name(&self) -> &'static str {
        match self.motion {
            Motion::Translation { .. } => "TranslationEngine",
            Motion::Rotation { .. } => "RotationEngine",
            Motion::Force { .. } => "ForceEngine",
        }
    }

    /// Apply the motion to the bodies of `ctx`.
    pub fn run<D: Space>(&self, ctx: &mut StepContext<'_, D>) -> Result<(), SimError> {
        let n = ctx.bodies.len();
        if let Some(&bad) = self.ids.iter().find(|&&i| i >= n) {
            return Err(SimError::range("ids", bad, &format!("{}: must be body ids (0..{n})", self.class_name())));
        }
        match &self.motion {
            Motion::Translation { velocity, axis } => {
                let u = unit(axis)?;
                let v = D::V::from_slice(&u[..D::N]) * *velocity;
                for &i in &self.ids {
                    ctx.bodies[i].state.vel = v;
                }
            }
            Motion::Rotation { angular_velocity, axis, around_zero, zero_point } => {
                let u = if D::N == 3 { unit(axis)? } else { [0.0, 0.0, 1.0] };
                let w3 = [u[0] * angular_velocity, u[1] * angular_velocity, u[2] * angular_velocity];
                let w = D::A::from_slice(&w3[3 - D::A::LEN..]);
                let z = D::V::from_slice(&zero_point[..D::N]);
                for &i in &self.ids {
                    let st = &mut ctx.bodies[i].state;
                    st.ang_vel = w;
                    if *around_zero {
                        st.vel = D::ang_cross(&w, &(st.pos - z));
                    }
                }
            }
            Motion::Force { force } => {
                let f = D::V::from_slice(&force[..D::N]);
                for &i in &self.ids {
                    ctx.forces.add_force(i, f, false);
                }
            }
        }
        Ok(())
    }
}

//! The dynamic state of a body (mass centre, velocities, orientation, inertia, blocked degrees of
//! freedom): all that the narrow phase and the integrator read of a body besides its shape.

use crate::error::SimError;
use crate::math::{Dim, Linear, Real};
use serde::{Deserialize, Serialize};

/// Dynamic state of a body. `pos` is the mass centre; `ori` rotates the principal frame of
/// inertia to the world frame; `inertia` holds the principal moments.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
#[repr(C)] // the fields the integrator and the contacts touch every step come first, together
pub struct State<D: Dim> {
    /// Position of the mass centre.
    pub pos: D::V,
    /// Linear velocity (at the mid-step, leapfrog).
    pub vel: D::V,
    /// Angular velocity, world frame.
    pub ang_vel: D::A,
    /// Mass.
    pub mass: Real,
    /// Orientation (principal frame → world frame).
    pub ori: D::R,
    /// Principal moments of inertia.
    pub inertia: D::A,
    /// Blocked degrees of freedom, one bit per letter of [`Dim::DOF_LETTERS`].
    pub blocked: u8,
    /// Whether the local damping of the integrator applies to this body.
    pub is_damped: bool,
    /// Reference position (for `displ()`).
    pub ref_pos: D::V,
    /// Reference orientation (for `rot()`).
    pub ref_ori: D::R,
}

impl<D: Dim> Default for State<D> {
    fn default() -> Self {
        State {
            pos: D::V::zero(),
            ori: D::identity(),
            vel: D::V::zero(),
            ang_vel: D::A::zero(),
            mass: 0.0,
            inertia: D::A::zero(),
            blocked: 0,
            ref_pos: D::V::zero(),
            ref_ori: D::identity(),
            is_damped: true,
        }
    }
}

impl<D: Dim> State<D> {
    /// Parse a `blockedDOFs` string (subset of `xyzXYZ` in 3D, `xyZ` in 2D).
    pub fn parse_blocked(s: &str) -> Result<u8, SimError> {
        let mut bits = 0u8;
        for c in s.chars() {
            match D::DOF_LETTERS.find(c) {
                Some(i) => bits |= 1 << i,
                None => {
                    return Err(SimError::range(
                        "blockedDOFs",
                        format!("'{s}'"),
                        &format!("letters must be among '{}'", D::DOF_LETTERS),
                    ))
                }
            }
        }
        Ok(bits)
    }
    /// The `blockedDOFs` string.
    pub fn blocked_string(&self) -> String {
        D::DOF_LETTERS.chars().enumerate().filter(|(i, _)| self.blocked & (1 << i) != 0).map(|(_, c)| c).collect()
    }
    /// Is translation along axis `i` blocked?
    #[inline]
    pub fn blocked_trans(&self, i: usize) -> bool {
        self.blocked & (1 << i) != 0
    }
    /// Is rotation component `i` blocked (in 2D the only component is 0)?
    #[inline]
    pub fn blocked_rot(&self, i: usize) -> bool {
        self.blocked & (1 << (D::N + i)) != 0
    }
    /// Rotational kinetic energy ½ ω·Iω (principal frame).
    pub fn rot_kinetic_energy(&self) -> Real {
        let wl = D::inv_rotate_ang(&self.ori, &self.ang_vel);
        0.5 * wl.cmul(&self.inertia).dot(&wl)
    }
    /// Angular momentum I ω in the world frame, from the angular velocity.
    pub fn angular_momentum(&self) -> D::A {
        let wl = D::inv_rotate_ang(&self.ori, &self.ang_vel);
        D::rotate_ang(&self.ori, &wl.cmul(&self.inertia))
    }
}

//! Bodies and their dynamic state.

use crate::error::SimError;
use serde::{Deserialize, Serialize};

/// Identifier of a body: its index in the scene's body list (ids are never reused; erased bodies
/// keep theirs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct BodyId(pub usize);

impl BodyId {
    /// The index in the scene's body list.
    pub fn index(self) -> usize {
        self.0
    }
}

impl From<BodyId> for usize {
    fn from(id: BodyId) -> usize {
        id.0
    }
}

impl std::fmt::Display for BodyId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "#{}", self.0)
    }
}
use crate::math::{Dim, Linear, Real};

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

/// A body: a shape, a material (index into the scene's materials) and a state.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(bound = "")]
#[repr(C)] // state (hot) first
pub struct Body<D: Dim> {
    /// Dynamic state.
    pub state: State<D>,
    /// Integrated by the Newton integrator (false: moves with its prescribed velocity).
    pub dynamic: bool,
    /// Whether the collider bounds it (participates in contact detection).
    pub bounded: bool,
    /// Whether its rotation needs the aspherical (Euler equations) integration.
    pub aspherical: bool,
    /// Erased from the scene (`O.bodies.erase(id)`): its id stays reserved, it takes no part.
    pub erased: bool,
    /// Group mask: two bodies interact only if their masks share a bit.
    pub mask: i32,
    /// Index of the material in the scene's material container.
    pub material: usize,
    /// Shape.
    pub shape: D::Shape,
    /// Index in the scene's body container (set when appended).
    pub id: usize,
    /// Display only (SudoDEM's `shape.wire`): drawn as a wireframe by viewers.
    pub wire: bool,
    /// Display only (SudoDEM's `shape.highlight`): drawn highlighted by viewers.
    pub highlight: bool,
}

impl<D: Dim> Body<D> {
    /// A dynamic, bounded body of mask 1 with the given shape, material and state.
    pub fn new(shape: D::Shape, material: usize, state: State<D>) -> Self {
        Body {
            id: usize::MAX,
            shape,
            material,
            state,
            dynamic: true,
            bounded: true,
            aspherical: false,
            mask: 1,
            erased: false,
            wire: false,
            highlight: false,
        }
    }
}

//! Bodies and their dynamic state.

use crate::space::Space;
pub use crate::state::State;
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

/// A body: a shape, a material (index into the scene's materials) and a state.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(bound = "")]
#[repr(C)] // state (hot) first
pub struct Body<D: Space> {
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
    /// The clump this body is a member of (`clumpId`), if any.
    pub clump: Option<u32>,
}

impl<D: Space> Body<D> {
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
            clump: None,
        }
    }
}

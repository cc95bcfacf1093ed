//! Broad phase: axis-aligned boxes and the sweep-and-prune [`InsertionSortCollider`].

mod periodic;
mod sap;

pub use sap::InsertionSortCollider;

pub use crate::bounding_volume::Aabb;
use crate::math::Real;
use crate::shape::ShapeKind;
use serde::{Deserialize, Serialize};

/// A bounding functor (`Bo1_*_Aabb`): the collider bounds the shapes of its kind. Serialised as
/// the kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct BoundFunctor(pub ShapeKind);

impl BoundFunctor {
    /// The shape kind the functor bounds.
    pub fn kind(self) -> ShapeKind {
        self.0
    }
    /// SudoDEM's class name.
    pub fn name(self) -> &'static str {
        self.0.bound_functor_name()
    }
    /// The functor bounding a kind of shape.
    pub fn for_kind(k: ShapeKind) -> BoundFunctor {
        BoundFunctor(k)
    }
}

/// Do two boxes given as flat `[lo; n]`/`[hi; n]` slices overlap?
#[inline]
pub(crate) fn overlap(lo_a: &[Real], hi_a: &[Real], lo_b: &[Real], hi_b: &[Real]) -> bool {
    lo_a.iter().zip(hi_b).all(|(l, h)| l <= h) && lo_b.iter().zip(hi_a).all(|(l, h)| l <= h)
}

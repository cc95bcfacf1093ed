//! The infinite axis-aligned wall: the plane (3D) or line (2D) `x[axis] = pos[axis]`.

use crate::bounding_volume::Aabb;
use crate::error::SimError;
use crate::math::{Dim, Linear, Real};
use crate::shape::{ContactClass, ShapeGeometry, ShapeKind};
use serde::{Deserialize, Serialize};

/// An infinite axis-aligned wall. `sense` chooses the side that interacts: +1 the positive
/// side, -1 the negative side, 0 both (the side of each particle's centre).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Wall {
    /// Normal axis: 0, 1 (or 2 in 3D).
    pub axis: usize,
    /// Interacting side: -1, 0 or +1.
    pub sense: i32,
    /// Display colour.
    pub color: [Real; 3],
}

impl Wall {
    /// A wall normal to `axis` (< dimension), interacting on side `sense` ∈ {-1, 0, 1}.
    pub fn new(axis: usize, sense: i32, dim: usize) -> Result<Self, SimError> {
        if axis >= dim {
            return Err(SimError::range("axis", axis, &format!("must be 0..{} ({}D)", dim - 1, dim)));
        }
        if !(-1..=1).contains(&sense) {
            return Err(SimError::range("sense", sense, "must be -1, 0 or 1"));
        }
        Ok(Wall { axis, sense, color: [0.6, 0.6, 0.6] })
    }
    /// Box of the wall: flat along its axis, unbounded along the others.
    pub fn aabb<D: Dim>(&self, pos: &D::V) -> Aabb<D> {
        let mut min = D::V::zero();
        let mut max = D::V::zero();
        for i in 0..D::N {
            if i == self.axis {
                min.set(i, pos.get(i));
                max.set(i, pos.get(i));
            } else {
                min.set(i, Real::NEG_INFINITY);
                max.set(i, Real::INFINITY);
            }
        }
        Aabb { min, max }
    }
}

impl<D: Dim> ShapeGeometry<D> for Wall {
    fn kind(&self) -> ShapeKind {
        ShapeKind::Wall
    }
    fn contact_class(&self) -> ContactClass {
        ContactClass::HalfSpace
    }
    fn aabb(&self, pos: &D::V, _ori: &D::R) -> Aabb<D> {
        Wall::aabb::<D>(self, pos)
    }
    fn bounding_radius(&self) -> Option<Real> {
        None
    }
    fn equivalent_radius(&self) -> Option<Real> {
        None
    }
}

//! The finite 2D wall (SudoDEM2D's `Fwall`): the segment from `vertex1` to `vertex2`, a fixed
//! boundary interacting on both sides. The body sits at the segment's midpoint; the vertices are
//! kept relative to it (in the body frame). Its `normal` is the segment direction turned by +90°;
//! contacts take the normal from the wall to the particle, whichever side it is on.

use crate::bounding_volume::Aabb;
use crate::error::SimError;
use crate::math::{Real, Vec2, D2};
use crate::shape::{ContactClass, ShapeGeometry, ShapeKind};
use nalgebra::UnitComplex;
use serde::{Deserialize, Serialize};

/// A segment wall of the plane.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Fwall {
    /// Half of `vertex2 − vertex1` (the vertices are the body position ∓ this).
    pub half: Vec2,
    /// Display colour.
    pub color: [Real; 3],
}

impl Fwall {
    /// The wall from `v1` to `v2` (distinct, finite); returns it with its midpoint.
    pub fn new(v1: Vec2, v2: Vec2) -> Result<(Self, Vec2), SimError> {
        for (name, v) in [("vertex1", v1), ("vertex2", v2)] {
            if !(v.x.is_finite() && v.y.is_finite()) {
                return Err(SimError::range(name, format!("({}, {})", v.x, v.y), "must be finite"));
            }
        }
        let half = 0.5 * (v2 - v1);
        if !(half.norm() > 0.0) {
            return Err(SimError::range("vertex2", format!("({}, {})", v2.x, v2.y), "must differ from vertex1"));
        }
        Ok((Fwall { half, color: [0.6, 0.6, 0.6] }, 0.5 * (v1 + v2)))
    }
    /// World vertices of the wall of a body at `pos` turned by `ori`.
    pub fn vertices(&self, pos: &Vec2, ori: &UnitComplex<Real>) -> [Vec2; 2] {
        let h = ori * self.half;
        [pos - h, pos + h]
    }
    /// Unit normal (the segment direction turned by +90°) in the world.
    pub fn normal(&self, ori: &UnitComplex<Real>) -> Vec2 {
        let d = (ori * self.half).normalize();
        Vec2::new(-d.y, d.x)
    }
}

impl ShapeGeometry<D2> for Fwall {
    fn kind(&self) -> ShapeKind {
        ShapeKind::Fwall
    }
    fn contact_class(&self) -> ContactClass {
        ContactClass::HalfSpace
    }
    fn aabb(&self, pos: &Vec2, ori: &UnitComplex<Real>) -> Aabb<D2> {
        let [a, b] = self.vertices(pos, ori);
        Aabb { min: a.inf(&b), max: a.sup(&b) }
    }
    /// Half the length: the circle about the midpoint enclosing the segment.
    fn bounding_radius(&self) -> Option<Real> {
        Some(self.half.norm())
    }
    /// A wall has no area: its half-length stands for its size (as a facet's in 3D).
    fn equivalent_radius(&self) -> Option<Real> {
        Some(self.half.norm())
    }
    fn smallest_half_length(&self) -> Real {
        0.0
    }
}

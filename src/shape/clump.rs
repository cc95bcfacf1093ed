//! The clump shape (SudoDEM/YADE's `Clump`): a rigid union of member bodies. The clump's body
//! carries the mass, mass centre and principal inertia of the union ([`crate::clump`]); it has no
//! geometry of its own (it is never bounded and takes no contact): its members keep their shapes,
//! take part in the contacts, and ride with the clump at fixed poses in its principal frame.

use crate::bounding_volume::Aabb;
use crate::math::{Dim, Real};
use crate::shape::{ContactClass, ShapeGeometry, ShapeKind};
use serde::{Deserialize, Serialize};

/// The members of a clump and their poses relative to the clump's principal frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Clump<D: Dim> {
    /// Member body ids, in the order their forces are summed.
    pub members: Vec<u32>,
    /// Member mass centres in the clump's principal frame.
    pub rel_pos: Vec<D::V>,
    /// Member orientations relative to the clump's principal frame (q_clump⁻¹ · q_member).
    pub rel_ori: Vec<D::R>,
    /// Display colour (members are drawn with theirs).
    pub color: [Real; 3],
}

impl<D: Dim> Default for Clump<D> {
    fn default() -> Self {
        Clump { members: vec![], rel_pos: vec![], rel_ori: vec![], color: [0.8, 0.8, 0.8] }
    }
}

impl<D: Dim> ShapeGeometry<D> for Clump<D> {
    fn kind(&self) -> ShapeKind {
        ShapeKind::Clump
    }
    fn contact_class(&self) -> ContactClass {
        ContactClass::NoContact
    }
    /// A point at the mass centre (the members are bounded, not the clump).
    fn aabb(&self, pos: &D::V, _ori: &D::R) -> Aabb<D> {
        Aabb { min: *pos, max: *pos }
    }
    fn bounding_radius(&self) -> Option<Real> {
        None
    }
    fn equivalent_radius(&self) -> Option<Real> {
        None
    }
}

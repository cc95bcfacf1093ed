//! Broad phase: axis-aligned boxes and the sweep-and-prune [`InsertionSortCollider`].

mod sap;

pub use sap::InsertionSortCollider;

use crate::math::{Dim, Linear, Real};
use crate::shape::ShapeKind;
use serde::{Deserialize, Serialize};

/// Axis-aligned bounding box (components may be infinite).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb<D: Dim> {
    /// Lower corner.
    pub min: D::V,
    /// Upper corner.
    pub max: D::V,
}

impl<D: Dim> Aabb<D> {
    /// Bounded along every axis?
    pub fn is_finite(&self) -> bool {
        self.min.is_finite() && self.max.is_finite()
    }
}

/// Bounding functors (`Bo1_*`): which shape kinds the collider bounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum BoundFunctor {
    /// `Bo1_Sphere_Aabb`.
    Sphere,
    /// `Bo1_Disk_Aabb` (2D).
    Disk,
    /// `Bo1_Wall_Aabb`.
    Wall,
    /// `Bo1_Superquadrics_Aabb`.
    Superquadrics,
    /// `Bo1_PolySuperellipsoid_Aabb`.
    PolySuperellipsoid,
    /// `Bo1_GJKParticle_Aabb`.
    GjkParticle,
    /// `Bo1_Facet_Aabb`.
    Facet,
}

impl BoundFunctor {
    /// The shape kind the functor bounds.
    pub fn kind(self) -> ShapeKind {
        match self {
            BoundFunctor::Sphere => ShapeKind::Sphere,
            BoundFunctor::Disk => ShapeKind::Disk,
            BoundFunctor::Wall => ShapeKind::Wall,
            BoundFunctor::Superquadrics => ShapeKind::Superellipsoid,
            BoundFunctor::PolySuperellipsoid => ShapeKind::PolySuperellipsoid,
            BoundFunctor::GjkParticle => ShapeKind::GjkParticle,
            BoundFunctor::Facet => ShapeKind::Facet,
        }
    }
    /// SudoDEM's class name.
    pub fn name(self) -> &'static str {
        match self {
            BoundFunctor::Sphere => "Bo1_Sphere_Aabb",
            BoundFunctor::Disk => "Bo1_Disk_Aabb",
            BoundFunctor::Wall => "Bo1_Wall_Aabb",
            BoundFunctor::Superquadrics => "Bo1_Superquadrics_Aabb",
            BoundFunctor::PolySuperellipsoid => "Bo1_PolySuperellipsoid_Aabb",
            BoundFunctor::GjkParticle => "Bo1_GJKParticle_Aabb",
            BoundFunctor::Facet => "Bo1_Facet_Aabb",
        }
    }
    /// The functor bounding a kind of shape.
    pub fn for_kind(k: ShapeKind) -> BoundFunctor {
        match k {
            ShapeKind::Sphere => BoundFunctor::Sphere,
            ShapeKind::Disk => BoundFunctor::Disk,
            ShapeKind::Wall => BoundFunctor::Wall,
            ShapeKind::Superellipsoid => BoundFunctor::Superquadrics,
            ShapeKind::PolySuperellipsoid => BoundFunctor::PolySuperellipsoid,
            ShapeKind::GjkParticle => BoundFunctor::GjkParticle,
            ShapeKind::Facet => BoundFunctor::Facet,
        }
    }
}

/// Do two boxes given as flat `[lo; n]`/`[hi; n]` slices overlap?
#[inline]
pub(crate) fn overlap(lo_a: &[Real], hi_a: &[Real], lo_b: &[Real], hi_b: &[Real]) -> bool {
    lo_a.iter().zip(hi_b).all(|(l, h)| l <= h) && lo_b.iter().zip(hi_a).all(|(l, h)| l <= h)
}

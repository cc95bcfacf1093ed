//! Particle shapes. One file per shape; this module holds the per-dimension shape enums
//! ([`Shape3`], [`Shape2`]), the [`ShapeKind`] tag used by the functor dispatch, and the
//! [`ShapeSet`] trait the generic engine uses.

mod cone;
mod cuboid;
mod cylinder;
mod facet;
mod gjk_particle;
pub mod mass;
mod poly_superellipsoid;
pub mod polyhedron;
mod sphere;
mod superellipsoid;
mod wall;

pub use cone::Cone;
pub use cuboid::Cuboid;
pub use cylinder::Cylinder;
pub use facet::Facet;
pub use gjk_particle::{GjkKernel, GjkParticle};
pub use mass::MassProperties;
pub use poly_superellipsoid::{PolySuperellipsoid, PolySuperellipsoidSpec};
pub use polyhedron::ConvexPolyhedron;
pub use sphere::Sphere;
pub use superellipsoid::{PrincipalCurvatures, Superellipsoid, SuperellipsoidSpec, EPS_MAX, EPS_MIN};
pub use wall::Wall;

use crate::collider::Aabb;
use crate::math::{Dim, Real, D2, D3};
use serde::{de::DeserializeOwned, Deserialize, Serialize};
use std::fmt::Debug;

/// The kind of a shape, as the functors name it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ShapeKind {
    /// A sphere (3D).
    Sphere,
    /// A disk (2D).
    Disk,
    /// An infinite axis-aligned plane (3D) or line (2D).
    Wall,
    /// A superellipsoid (3D; SudoDEM's `Superquadrics`).
    Superellipsoid,
    /// A poly-superellipsoid (3D).
    PolySuperellipsoid,
    /// A GJK particle: polyhedron, cone, cylinder, cuboid or ball kernel with a margin (3D).
    GjkParticle,
    /// A triangular facet (3D boundary).
    Facet,
}

impl ShapeKind {
    /// SudoDEM's class name of the shape.
    pub fn name(self) -> &'static str {
        match self {
            ShapeKind::Sphere => "Sphere",
            ShapeKind::Disk => "Disk",
            ShapeKind::Wall => "Wall",
            ShapeKind::Superellipsoid => "Superquadrics",
            ShapeKind::PolySuperellipsoid => "PolySuperellipsoid",
            ShapeKind::GjkParticle => "GJKParticle",
            ShapeKind::Facet => "Facet",
        }
    }
    /// Number of kinds (for per-kind-pair tables).
    pub const COUNT: usize = 7;
    /// Dense index in `0..COUNT`.
    pub fn index(self) -> usize {
        self as usize
    }
}

/// What the generic engine needs from the shape enum of a dimension.
pub trait ShapeSet<D: Dim>: Clone + Debug + Send + Sync + Serialize + DeserializeOwned + 'static {
    /// The shape's kind.
    fn kind(&self) -> ShapeKind;
    /// Tight axis-aligned box of the shape placed at `pos` with orientation `ori` (may be
    /// unbounded along some axes, as for walls).
    fn aabb(&self, pos: &D::V, ori: &D::R) -> Aabb<D>;
    /// A characteristic radius (used for the relative Verlet distance and as the equivalent
    /// radius of the rolling resistance law, Eq. 5); `None` for unbounded shapes.
    fn radius(&self) -> Option<Real>;
    /// Radius of a sphere about the body's position enclosing the shape (`None`: unbounded);
    /// used to reject far pairs before the narrow phase.
    fn bounding_radius(&self) -> Option<Real> {
        self.radius()
    }
    /// The wall, for wall shapes.
    fn as_wall(&self) -> Option<&Wall>;
    /// Shape colour (RGB in 0..1).
    fn color(&self) -> [Real; 3];
    /// Set the shape colour.
    fn set_color(&mut self, c: [Real; 3]);
}

/// Shapes of the 3D engine.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Shape3 {
    /// Sphere.
    Sphere(Sphere),
    /// Infinite axis-aligned plane.
    Wall(Wall),
    /// Superellipsoid (Eq. 6); boxed so that bodies of small shapes (spheres) stay small.
    Superellipsoid(Box<Superellipsoid>),
    /// Poly-superellipsoid (Eqs. 7–8); boxed like the superellipsoid.
    PolySuperellipsoid(Box<PolySuperellipsoid>),
    /// GJK particle (Section 5): a convex kernel swept by a margin sphere.
    GjkParticle(Box<GjkParticle>),
    /// Triangular facet (a fixed boundary).
    Facet(Box<Facet>),
}

impl From<GjkParticle> for Shape3 {
    fn from(s: GjkParticle) -> Self {
        Shape3::GjkParticle(Box::new(s))
    }
}

impl From<Facet> for Shape3 {
    fn from(s: Facet) -> Self {
        Shape3::Facet(Box::new(s))
    }
}

impl From<Superellipsoid> for Shape3 {
    fn from(s: Superellipsoid) -> Self {
        Shape3::Superellipsoid(Box::new(s))
    }
}

impl From<PolySuperellipsoid> for Shape3 {
    fn from(s: PolySuperellipsoid) -> Self {
        Shape3::PolySuperellipsoid(Box::new(s))
    }
}

impl Shape3 {
    /// Mass properties (density 1, shape frame) of the shapes that have them beyond a sphere's.
    pub fn mass_properties(&self) -> Option<&MassProperties> {
        match self {
            Shape3::Superellipsoid(s) => Some(s.mass_properties()),
            Shape3::PolySuperellipsoid(s) => Some(s.mass_properties()),
            Shape3::GjkParticle(s) => Some(s.mass_properties()),
            _ => None,
        }
    }
}

/// Shapes of the 2D engine.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Shape2 {
    /// Disk (a sphere of the plane).
    Disk(Sphere),
    /// Infinite axis-aligned line.
    Wall(Wall),
}

impl ShapeSet<D3> for Shape3 {
    fn as_wall(&self) -> Option<&Wall> {
        match self {
            Shape3::Wall(w) => Some(w),
            _ => None,
        }
    }
    fn kind(&self) -> ShapeKind {
        match self {
            Shape3::Sphere(_) => ShapeKind::Sphere,
            Shape3::Wall(_) => ShapeKind::Wall,
            Shape3::Superellipsoid(_) => ShapeKind::Superellipsoid,
            Shape3::PolySuperellipsoid(_) => ShapeKind::PolySuperellipsoid,
            Shape3::GjkParticle(_) => ShapeKind::GjkParticle,
            Shape3::Facet(_) => ShapeKind::Facet,
        }
    }
    fn aabb(&self, pos: &<D3 as Dim>::V, ori: &<D3 as Dim>::R) -> Aabb<D3> {
        match self {
            Shape3::Sphere(s) => s.aabb::<D3>(pos),
            Shape3::Wall(w) => w.aabb::<D3>(pos),
            Shape3::Superellipsoid(s) => {
                let (p, q) = s.mass_properties().shape_pose(pos, ori);
                s.aabb(&p, &q)
            }
            Shape3::PolySuperellipsoid(s) => {
                let (p, q) = s.mass_properties().shape_pose(pos, ori);
                s.aabb(&p, &q)
            }
            Shape3::GjkParticle(s) => {
                let (p, q) = s.mass_properties().shape_pose(pos, ori);
                s.aabb(&p, &q)
            }
            Shape3::Facet(f) => f.aabb(pos, ori),
        }
    }
    fn color(&self) -> [Real; 3] {
        match self {
            Shape3::Wall(w) => w.color,
            Shape3::Sphere(s) => s.color,
            Shape3::Superellipsoid(s) => s.color,
            Shape3::PolySuperellipsoid(s) => s.color,
            Shape3::GjkParticle(s) => s.color,
            Shape3::Facet(s) => s.color,
        }
    }
    fn set_color(&mut self, c: [Real; 3]) {
        match self {
            Shape3::Wall(w) => w.color = c,
            Shape3::Sphere(s) => s.color = c,
            Shape3::Superellipsoid(s) => s.color = c,
            Shape3::PolySuperellipsoid(s) => s.color = c,
            Shape3::GjkParticle(s) => s.color = c,
            Shape3::Facet(s) => s.color = c,
        }
    }
    fn radius(&self) -> Option<Real> {
        match self {
            Shape3::Wall(_) => None,
            Shape3::Sphere(s) => Some(s.radius),
            Shape3::Superellipsoid(s) => Some(s.equivalent_radius()),
            Shape3::PolySuperellipsoid(s) => Some(s.equivalent_radius()),
            Shape3::GjkParticle(s) => Some(s.equivalent_radius()),
            Shape3::Facet(f) => Some(f.bounding_radius()),
        }
    }
    fn bounding_radius(&self) -> Option<Real> {
        match self {
            Shape3::Superellipsoid(s) => Some(s.bounding_radius_about_mass_centre()),
            Shape3::PolySuperellipsoid(s) => Some(s.bounding_radius_about_mass_centre()),
            Shape3::GjkParticle(s) => Some(s.bounding_radius_about_mass_centre()),
            _ => self.radius(),
        }
    }
}

impl ShapeSet<D2> for Shape2 {
    fn as_wall(&self) -> Option<&Wall> {
        match self {
            Shape2::Wall(w) => Some(w),
            _ => None,
        }
    }
    fn kind(&self) -> ShapeKind {
        match self {
            Shape2::Disk(_) => ShapeKind::Disk,
            Shape2::Wall(_) => ShapeKind::Wall,
        }
    }
    fn aabb(&self, pos: &<D2 as Dim>::V, _ori: &<D2 as Dim>::R) -> Aabb<D2> {
        match self {
            Shape2::Disk(s) => s.aabb::<D2>(pos),
            Shape2::Wall(w) => w.aabb::<D2>(pos),
        }
    }
    fn color(&self) -> [Real; 3] {
        match self {
            Shape2::Wall(w) => w.color,
            Shape2::Disk(s) => s.color,
        }
    }
    fn set_color(&mut self, c: [Real; 3]) {
        match self {
            Shape2::Wall(w) => w.color = c,
            Shape2::Disk(s) => s.color = c,
        }
    }
    fn radius(&self) -> Option<Real> {
        match self {
            Shape2::Wall(_) => None,
            Shape2::Disk(s) => Some(s.radius),
        }
    }
}

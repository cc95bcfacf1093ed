//! Narrow phase: exact contact geometry of a pair of shapes, dispatched by `match` on the
//! shape pair. One file per pair kind; all computed with the normal from body 1 to body 2.

mod sphere_sphere;
mod wall_sphere;

pub use sphere_sphere::sphere_sphere;
pub use wall_sphere::wall_sphere;

use crate::body::State;
use crate::math::{Dim, Real, D2, D3};
use crate::shape::{Shape2, Shape3, ShapeKind};

/// Result of a narrow-phase query on a touching pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Touch<D: Dim> {
    /// Unit normal from body 1 to body 2.
    pub normal: D::V,
    /// Penetration depth (> 0).
    pub depth: Real,
    /// Point of body 1's surface deepest inside body 2.
    pub point1: D::V,
    /// Point of body 2's surface deepest inside body 1.
    pub point2: D::V,
    /// Contact point (midway between point1 and point2).
    pub contact_point: D::V,
    /// Radii of the two bodies as seen by the rolling law.
    pub radii: [Real; 2],
}

/// Contact detection between two shapes of a dimension.
pub trait NarrowPhase<D: Dim> {
    /// Geometry of the pair (`a` is body 1), or `None` when not touching. Pairs no functor
    /// can handle also give `None` (the interaction loop reports them as errors first).
    fn collide(a: &Self, sa: &State<D>, b: &Self, sb: &State<D>) -> Option<Touch<D>>;
}

/// Rank deciding which body of a pair is body 1 (lower rank first): unbounded shapes such
/// as walls come first, as SudoDEM's `Ig2_Wall_*` functors expect.
pub fn first_rank(k: ShapeKind) -> u8 {
    match k {
        ShapeKind::Wall => 0,
        ShapeKind::Sphere | ShapeKind::Disk => 1,
    }
}

impl NarrowPhase<D3> for Shape3 {
    #[inline]
    fn collide(a: &Self, sa: &State<D3>, b: &Self, sb: &State<D3>) -> Option<Touch<D3>> {
        match (a, b) {
            (Shape3::Sphere(s1), Shape3::Sphere(s2)) => sphere_sphere::<D3>(s1.radius, &sa.pos, s2.radius, &sb.pos),
            (Shape3::Wall(w), Shape3::Sphere(s)) => wall_sphere::<D3>(w, &sa.pos, s.radius, &sb.pos),
            _ => None,
        }
    }
}

impl NarrowPhase<D2> for Shape2 {
    #[inline]
    fn collide(a: &Self, sa: &State<D2>, b: &Self, sb: &State<D2>) -> Option<Touch<D2>> {
        match (a, b) {
            (Shape2::Disk(s1), Shape2::Disk(s2)) => sphere_sphere::<D2>(s1.radius, &sa.pos, s2.radius, &sb.pos),
            (Shape2::Wall(w), Shape2::Disk(s)) => wall_sphere::<D2>(w, &sa.pos, s.radius, &sb.pos),
            _ => None,
        }
    }
}

//! Support maps of convex shapes placed in the world (Sections 4.1 and 5.2 of the paper): the
//! common interface of the PCN, GJK and hybrid narrow phases.
//!
//! A support map gives, for a direction `n`, the point of the shape that maximises `n·x`
//! (Eq. 12, `x = S(n)`; for a smooth shape, the surface point whose outward normal is `n`).
//! Placed in the world with the rotation `T` (world → shape frame) and origin `r`, it is
//! `p(n) = T⁻¹ S(T n) + r` (Eq. 14).

use crate::math::{Quat, Real, Vec3};
use crate::shape::{PolySuperellipsoid, Shape3, Superellipsoid};
use nalgebra::Matrix3;

/// The local shape of a [`Placed`] support map.
#[derive(Clone, Copy, Debug)]
pub enum Local<'a> {
    /// A ball of this radius about the origin.
    Ball(Real),
    /// A superellipsoid (Eq. 6), support of Eq. (37).
    Superellipsoid(&'a Superellipsoid),
    /// A poly-superellipsoid (Eqs. 7–8), support of Eqs. (24), (37).
    PolySuperellipsoid(&'a PolySuperellipsoid),
}

/// A convex shape placed in the world: `p(n) = R S(Rᵀ n) + origin` (Eq. 14 with `R = T⁻¹`).
#[derive(Clone, Copy, Debug)]
pub struct Placed<'a> {
    /// The shape in its own frame.
    pub local: Local<'a>,
    /// World position of the shape frame's origin.
    pub origin: Vec3,
    /// Rotation matrix shape frame → world.
    pub rot: Matrix3<Real>,
    /// World position of the body (its mass centre), the reference of the centre-line direction.
    pub centre: Vec3,
    /// Radius of a ball about `centre` enclosing the shape.
    pub bound: Real,
    /// Smallest half-length: the scale of the erosion margin of the hybrid's GJK stage.
    pub min_size: Real,
    /// Radius of the sphere of equal volume (the radius the rolling law sees).
    pub radius: Real,
}

impl<'a> Placed<'a> {
    /// World support point along `n` (non-zero).
    #[inline]
    pub fn support(&self, n: &Vec3) -> Vec3 {
        match self.local {
            Local::Ball(r) => self.origin + n * (r / n.norm()),
            Local::Superellipsoid(s) => self.origin + self.rot * s.support(&self.rot.tr_mul(n)),
            Local::PolySuperellipsoid(s) => self.origin + self.rot * s.support(&self.rot.tr_mul(n)),
        }
    }

    /// Place a 3D shape whose body state is `pos` (mass centre), `ori` (principal axes).
    /// `None` for shapes without a support map (walls).
    pub fn new(shape: &'a Shape3, pos: &Vec3, ori: &Quat) -> Option<Placed<'a>> {
        match shape {
            Shape3::Sphere(s) => Some(Placed {
                local: Local::Ball(s.radius),
                origin: *pos,
                rot: Matrix3::identity(),
                centre: *pos,
                bound: s.radius,
                min_size: s.radius,
                radius: s.radius,
            }),
            Shape3::Superellipsoid(s) => {
                let mp = s.mass_properties();
                let (o, q) = mp.shape_pose(pos, ori);
                let r = s.radii();
                Some(Placed {
                    local: Local::Superellipsoid(s),
                    origin: o,
                    rot: *q.to_rotation_matrix().matrix(),
                    centre: *pos,
                    bound: s.bounding_radius(&mp.centre),
                    min_size: r.min(),
                    radius: s.equivalent_radius(),
                })
            }
            Shape3::PolySuperellipsoid(s) => {
                let mp = s.mass_properties();
                let (o, q) = mp.shape_pose(pos, ori);
                Some(Placed {
                    local: Local::PolySuperellipsoid(s),
                    origin: o,
                    rot: *q.to_rotation_matrix().matrix(),
                    centre: *pos,
                    bound: s.bounding_radius(&mp.centre),
                    min_size: s.radii_plus().min().min(s.radii_minus().min()),
                    radius: s.equivalent_radius(),
                })
            }
            Shape3::Wall(_) => None,
        }
    }
}

//! Support maps of convex shapes placed in the world (Sections 4.1 and 5.2 of the paper): the
//! common interface of the PCN, GJK and hybrid narrow phases.
//!
//! A support map gives, for a direction `n`, the point of the shape that maximises `n·x`
//! (Eq. 12, `x = S(n)`; for a smooth shape, the surface point whose outward normal is `n`).
//! Placed in the world with the rotation `T` (world → shape frame) and origin `r`, it is
//! `p(n) = T⁻¹ S(T n) + r` (Eq. 14).

use crate::math::{Quat, Real, Vec3};
use crate::shape::{ContactClass, Shape3, ShapeGeometry};
use nalgebra::Matrix3;

/// A convex shape placed in the world: `p(n) = R S(Rᵀ n) + origin` (Eq. 14 with `R = T⁻¹`).
#[derive(Clone, Copy, Debug)]
pub struct Placed<'a> {
    /// The shape (its support map in its own frame, [`crate::shape::SupportMap`]).
    pub shape: &'a Shape3,
    /// World position of the shape frame's origin.
    pub origin: Vec3,
    /// Rotation matrix shape frame → world.
    pub rot: Matrix3<Real>,
    /// World position of the body (its mass centre), the reference of the centre-line direction.
    pub centre: Vec3,
    /// Radius of a ball about `centre` enclosing the shape ([`ShapeGeometry::bounding_radius`]).
    pub bound: Real,
    /// Radius of the sphere of equal volume (the radius the rolling law sees).
    pub radius: Real,
    /// Radius of the sphere swept over the kernel (Eq. 30, [`crate::shape::SupportMap::sweep_radius`]):
    /// a GJK particle's margin (plus its ball kernel's radius), a sphere's radius (its kernel is
    /// the centre), 0 for shapes whose kernel is the whole shape.
    pub margin: Real,
}

/// World placement of a shape's geometric frame, computed once per body and step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// World position of the shape frame's origin.
    pub origin: Vec3,
    /// Rotation matrix shape frame → world.
    pub rot: Matrix3<Real>,
}

impl Default for Pose {
    fn default() -> Self {
        Pose { origin: Vec3::zeros(), rot: Matrix3::identity() }
    }
}

impl Pose {
    /// The placement of the shape frame of a body at `pos` (mass centre) with orientation `ori`
    /// (principal axes): [`Shape3::shape_pose`] as a rotation matrix.
    pub fn of(shape: &Shape3, pos: &Vec3, ori: &Quat) -> Pose {
        let (o, q) = shape.shape_pose(pos, ori);
        Pose { origin: o, rot: *q.to_rotation_matrix().matrix() }
    }
    /// Does a shape need its [`Pose`] placed per step? Not balls (their kernel is the centre)
    /// nor walls (no support map).
    #[inline]
    pub fn needed(shape: &Shape3) -> bool {
        !matches!(shape.contact_class(), ContactClass::Ball | ContactClass::HalfSpace)
    }
}

impl<'a> Placed<'a> {
    /// World support point of the whole shape along `n` (non-zero): kernel plus margin.
    #[inline]
    pub fn support(&self, n: &Vec3) -> Vec3 {
        let k = self.kernel_support(n);
        if self.margin > 0.0 {
            k + n * (self.margin / n.norm())
        } else {
            k
        }
    }

    /// The initial normal guess of a query of `self` (body 1) against `other`: the previous
    /// step's normal `warm` when there is one (Algorithm 1's cached angles), else the unit line of
    /// mass centres (`x` for coincident centres).
    pub fn start_normal(&self, other: &Placed, warm: Option<&Vec3>) -> Vec3 {
        match warm {
            Some(n) if usable_warm(warm) => *n,
            _ => {
                let d = other.centre - self.centre;
                let l = d.norm();
                if l > 0.0 {
                    d / l
                } else {
                    Vec3::x()
                }
            }
        }
    }

    /// First test of a query without a warm contact normal: does the packed direction `hint`
    /// ([`super::encode_direction`], from this shape to `other`) still separate the two by more
    /// than `gap` (the kernels' margins, or 0), `h·(S_other(−h) − S_self(h)) > gap`? `kernels`:
    /// test the kernels. A hint pointing away from `other`'s centre is not tried (no separating
    /// direction of convex shapes does), nor is one with a usable `warm` normal.
    pub fn test_hint(&self, other: &Placed, warm: Option<&Vec3>, hint: u16, gap: Real, kernels: bool) -> HintTest {
        let Some(h) =
            super::decode_direction(hint).filter(|h| !usable_warm(warm) && h.dot(&(other.centre - self.centre)) > 0.0)
        else {
            return HintTest::Spent(0);
        };
        let (sa, sb) = if kernels {
            (self.kernel_support(&h), other.kernel_support(&-h))
        } else {
            (self.support(&h), other.support(&-h))
        };
        if (sb - sa).dot(&h) > gap {
            HintTest::Apart
        } else {
            HintTest::Spent(2)
        }
    }

    /// World support point of the kernel along `n` (the shape without its [`Placed::margin`]).
    #[inline]
    pub fn kernel_support(&self, n: &Vec3) -> Vec3 {
        self.shape.world_kernel_support(&self.origin, &self.rot, n)
    }

    /// Place a 3D shape whose body state is `pos` (mass centre), `ori` (principal axes).
    /// `None` for shapes without a support map (walls).
    pub fn new(shape: &'a Shape3, pos: &Vec3, ori: &Quat) -> Option<Placed<'a>> {
        Self::with_pose(shape, pos, &Pose::of(shape, pos, ori))
    }

    /// Place a 3D shape with mass centre `pos` whose shape frame is at `pose` (see [`Pose::of`];
    /// ignored for shapes that do not need one, [`Pose::needed`]).
    #[inline]
    pub fn with_pose(shape: &'a Shape3, pos: &Vec3, pose: &Pose) -> Option<Placed<'a>> {
        let bound = shape.bounding_radius()?;
        let (origin, rot) = if Pose::needed(shape) { (pose.origin, pose.rot) } else { (*pos, Matrix3::identity()) };
        Some(Placed {
            shape,
            origin,
            rot,
            centre: *pos,
            bound,
            radius: shape.equivalent_radius().unwrap_or(bound),
            margin: shape.sweep_radius(),
        })
    }

    /// Call `f` on the world positions of the kernel's face samples
    /// ([`crate::shape::Convex3::for_each_face_sample`]).
    pub fn for_each_face_sample(&self, mut f: impl FnMut(Vec3)) {
        self.shape.for_each_face_sample(&mut |x| f(self.origin + self.rot * x));
    }
}

/// Is `warm` a normal a query can start from (a unit vector, not a zero placeholder)?
#[inline]
pub fn usable_warm(warm: Option<&Vec3>) -> bool {
    matches!(warm, Some(n) if n.norm_squared() > 0.5)
}

/// What [`Placed::test_hint`] found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HintTest {
    /// The hint proves the pair apart (2 support calls spent).
    Apart,
    /// The search must run; this many support calls were spent on the hint (0 or 2).
    Spent(u32),
}

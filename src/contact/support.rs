//! Support maps of convex shapes placed in the world (Sections 4.1 and 5.2 of the paper): the
//! common interface of the PCN, GJK and hybrid narrow phases.
//!
//! A support map gives, for a direction `n`, the point of the shape that maximises `n·x`
//! (Eq. 12, `x = S(n)`; for a smooth shape, the surface point whose outward normal is `n`).
//! Placed in the world with the rotation `T` (world → shape frame) and origin `r`, it is
//! `p(n) = T⁻¹ S(T n) + r` (Eq. 14).

use crate::math::{Quat, Real, Vec3};
use crate::shape::{Facet, GjkKernel, PolySuperellipsoid, Shape3, Superellipsoid};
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
    /// The kernel of a GJK particle (Eqs. 31–33, polyhedra); the particle adds its margin.
    Kernel(&'a GjkKernel),
    /// A triangular facet.
    Triangle(&'a Facet),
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
    /// Radius of the sphere swept over the kernel (Eq. 30): a GJK particle's margin (plus its
    /// ball kernel's radius), a sphere's radius (its kernel is the centre), 0 for the others
    /// (their kernel is the whole shape).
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
    /// (principal axes); the body frame itself for shapes without mass properties (spheres).
    pub fn of(shape: &Shape3, pos: &Vec3, ori: &Quat) -> Pose {
        if let Shape3::Facet(_) = shape {
            return Pose { origin: *pos, rot: *ori.to_rotation_matrix().matrix() };
        }
        match shape.mass_properties() {
            Some(mp) => {
                let (o, q) = mp.shape_pose(pos, ori);
                Pose { origin: o, rot: *q.to_rotation_matrix().matrix() }
            }
            None => Pose { origin: *pos, rot: *ori.to_rotation_matrix().matrix() },
        }
    }
}

impl<'a> Placed<'a> {
    /// World support point of the whole shape along `n` (non-zero): kernel plus margin.
    #[inline]
    pub fn support(&self, n: &Vec3) -> Vec3 {
        match self.local {
            Local::Ball(r) => self.origin + n * (r / n.norm()),
            Local::Superellipsoid(s) => self.origin + self.rot * s.support(&self.rot.tr_mul(n)),
            Local::PolySuperellipsoid(s) => self.origin + self.rot * s.support(&self.rot.tr_mul(n)),
            Local::Kernel(_) | Local::Triangle(_) => {
                let k = self.kernel_support(n);
                if self.margin > 0.0 {
                    k + n * (self.margin / n.norm())
                } else {
                    k
                }
            }
        }
    }

    /// The initial normal guess of a query of `self` (body 1) against `other`: the previous
    /// step's normal `warm` when there is one (Algorithm 1's cached angles), else the unit line of
    /// mass centres (`x` for coincident centres).
    pub fn start_normal(&self, other: &Placed, warm: Option<&Vec3>) -> Vec3 {
        match warm {
            Some(n) if n.norm_squared() > 0.5 => *n,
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

    /// World support point of the kernel along `n` (the shape without its [`Placed::margin`]).
    #[inline]
    pub fn kernel_support(&self, n: &Vec3) -> Vec3 {
        match self.local {
            Local::Ball(_) => self.origin,
            Local::Kernel(k) => self.origin + self.rot * k.support(&self.rot.tr_mul(n)),
            Local::Triangle(f) => self.origin + self.rot * f.support(&self.rot.tr_mul(n)),
            _ => self.support(n),
        }
    }

    /// Place a 3D shape whose body state is `pos` (mass centre), `ori` (principal axes).
    /// `None` for shapes without a support map (walls).
    pub fn new(shape: &'a Shape3, pos: &Vec3, ori: &Quat) -> Option<Placed<'a>> {
        Self::with_pose(shape, pos, &Pose::of(shape, pos, ori))
    }

    /// Place a 3D shape with mass centre `pos` whose shape frame is at `pose` (see [`Pose::of`]).
    #[inline]
    pub fn with_pose(shape: &'a Shape3, pos: &Vec3, pose: &Pose) -> Option<Placed<'a>> {
        match shape {
            Shape3::Sphere(s) => Some(Placed {
                local: Local::Ball(s.radius),
                origin: *pos,
                rot: Matrix3::identity(),
                centre: *pos,
                bound: s.radius,
                min_size: s.radius,
                radius: s.radius,
                margin: s.radius,
            }),
            Shape3::Superellipsoid(s) => Some(Placed {
                local: Local::Superellipsoid(s),
                origin: pose.origin,
                rot: pose.rot,
                centre: *pos,
                bound: s.bounding_radius_about_mass_centre(),
                min_size: s.radii().min(),
                radius: s.equivalent_radius(),
                margin: 0.0,
            }),
            Shape3::PolySuperellipsoid(s) => Some(Placed {
                local: Local::PolySuperellipsoid(s),
                origin: pose.origin,
                rot: pose.rot,
                centre: *pos,
                bound: s.bounding_radius_about_mass_centre(),
                min_size: s.radii_plus().min().min(s.radii_minus().min()),
                radius: s.equivalent_radius(),
                margin: 0.0,
            }),
            Shape3::GjkParticle(s) => Some(Placed {
                local: Local::Kernel(s.kernel()),
                origin: pose.origin,
                rot: pose.rot,
                centre: *pos,
                bound: s.bounding_radius_about_mass_centre(),
                min_size: s.equivalent_radius(),
                radius: s.equivalent_radius(),
                margin: s.margin() + s.kernel().round_radius(),
            }),
            Shape3::Facet(f) => Some(Placed {
                local: Local::Triangle(f),
                origin: pose.origin,
                rot: pose.rot,
                centre: *pos,
                bound: f.bounding_radius(),
                min_size: 0.0,
                radius: f.bounding_radius(),
                margin: 0.0,
            }),
            Shape3::Wall(_) => None,
        }
    }
}

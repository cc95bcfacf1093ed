//! What a shape tells the engine, in the manner of parry's `SupportMap`/`Shape` traits: each shape
//! file implements these, and the shape enums ([`super::Shape3`], [`super::Shape2`]) dispatch
//! through them in one place (the `shapes!` macro of `shape/mod.rs`).
//!
//! - [`ShapeGeometry`]: kind, contact class, bounding box, bounding and equivalent radii, the
//!   placement of the shape frame — every shape.
//! - [`SupportMap`]: the support function of a convex shape (Eq. 12), as a kernel swept by a
//!   sphere of radius [`SupportMap::sweep_radius`] (Eq. 30; a radius of 0 for shapes whose kernel
//!   is the whole shape). The narrow phases, the exact bounding box and the VTK/POV-Ray
//!   tessellation are built on it, so a new convex shape gets them by implementing it.
//! - [`Solid`]: volume, mass centre and inertia at density 1 (3D).

use super::mass::MassProperties;
use super::ShapeKind;
use crate::bounding_volume::Aabb;
use crate::math::{Dim, Linear, Quat, Real, Vec3};

/// How a shape meets others in the narrow phase: the key of the contact dispatcher
/// (`contact::dispatch`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ContactClass {
    /// A ball (sphere, disk): analytic contacts with balls and walls.
    Ball,
    /// An unbounded half-space (wall): analytic with balls, through the support point otherwise.
    HalfSpace,
    /// A smooth strictly convex support map whose kernel is the whole shape (superellipsoids,
    /// poly-superellipsoids): PCN, GJK or the hybrid (Algorithms 1–3) among themselves and balls.
    Smooth,
    /// A kernel swept by a sphere, possibly with edges and flat faces (GJK particles, capsules,
    /// facets): GJK on the kernels with EPA when they overlap (Section 5, Eq. 30).
    SweptKernel,
    /// No geometry (a clump: its members take the contacts).
    NoContact,
}

/// Geometry every shape of dimension `D` gives the engine.
pub trait ShapeGeometry<D: Dim> {
    /// The shape's kind (functor names, per-kind tables).
    fn kind(&self) -> ShapeKind;
    /// The narrow-phase class (what the contact dispatcher keys on).
    fn contact_class(&self) -> ContactClass;
    /// Tight axis-aligned box of the shape of a body at `pos` (mass centre) with orientation `ori`
    /// (principal axes); unbounded along some axes for walls.
    fn aabb(&self, pos: &D::V, ori: &D::R) -> Aabb<D>;
    /// Radius of the ball about the mass centre (the body's position) enclosing the shape;
    /// `None` for unbounded shapes. Used to reject far pairs before the narrow phase.
    fn bounding_radius(&self) -> Option<Real>;
    /// The shape's characteristic radius: the radius of the ball of equal volume for particles
    /// (the rolling law's radius, Eq. 5, and the scale of the relative Verlet distance); `None`
    /// for unbounded shapes.
    fn equivalent_radius(&self) -> Option<Real>;
    /// Smallest half-length of the shape: the scale of the erosion margin of the hybrid's GJK
    /// stage (Algorithm 3). Defaults to the equivalent radius.
    fn smallest_half_length(&self) -> Real {
        self.equivalent_radius().unwrap_or(0.0)
    }
    /// Whether the shape changes between steps other than by the rigid motion of its body
    /// (membrane triangles): the broad phase then re-checks its box every step.
    fn deforms(&self) -> bool {
        false
    }
}

/// Support map of a convex shape in its own frame (Eq. 12): the shape is its kernel swept by a
/// ball of radius [`SupportMap::sweep_radius`] (Minkowski sum, Eq. 30).
pub trait SupportMap<D: Dim> {
    /// Support point of the kernel along `n` (non-zero, any length), shape frame: the point of
    /// the kernel maximising `n·x`.
    fn kernel_support(&self, n: &D::V) -> D::V;
    /// Radius of the ball swept over the kernel (0: the kernel is the whole shape).
    fn sweep_radius(&self) -> Real {
        0.0
    }
    /// Support point of the whole shape along `n`, shape frame: the kernel's plus `r n/|n|`
    /// (the kernel's alone for a zero direction).
    #[inline]
    fn support(&self, n: &D::V) -> D::V {
        let r = self.sweep_radius();
        let k = self.kernel_support(n);
        if r > 0.0 {
            let l = n.norm();
            if l > 0.0 {
                return k + *n * (r / l);
            }
        }
        k
    }
}

/// Mass properties of a 3D solid at density 1, in the shape frame.
pub trait Solid {
    /// Volume, mass centre, inertia tensor and principal frame at density 1.
    fn mass_properties(&self) -> &MassProperties;
    /// Volume (= mass at density 1).
    fn volume(&self) -> Real {
        self.mass_properties().volume
    }
    /// Mass centre in the shape frame.
    fn mass_centre(&self) -> Vec3 {
        self.mass_properties().centre
    }
    /// World placement `(origin, rotation)` of the shape frame of a body at `pos` (mass centre)
    /// with orientation `ori` (principal axes).
    fn shape_pose(&self, pos: &Vec3, ori: &Quat) -> (Vec3, Quat) {
        self.mass_properties().shape_pose(pos, ori)
    }
}

/// Exact box of a 3D convex solid of a body at `pos` (mass centre), `ori` (principal axes), from
/// its support map: the default [`ShapeGeometry::aabb`] of such shapes.
pub fn solid_aabb<S: Solid + SupportMap<crate::math::D3>>(s: &S, pos: &Vec3, ori: &Quat) -> Aabb<crate::math::D3> {
    let (p, q) = s.shape_pose(pos, ori);
    crate::bounding_volume::aabb_from_support(|d| s.support(d), &p, &q)
}

/// A convex 3D shape: its support map placed in the world, and its mass properties when it has
/// any. Implemented by every 3D shape but the wall.
pub trait Convex3: SupportMap<crate::math::D3> {
    /// Mass properties (density 1, shape frame); `None` for a sphere (its body takes the closed
    /// forms `4/3 π r³ ρ`, `2/5 m r²`) and for fixed boundaries (facets).
    fn solid_properties(&self) -> Option<&MassProperties> {
        None
    }
    /// Call `f` on sample points of the kernel's boundary (shape frame) that span its flat faces,
    /// for shapes with flat faces or straight edges: used to place a face contact's point at the
    /// centre of the pressed face rather than at one of its corners. None by default.
    fn for_each_face_sample(&self, _f: &mut dyn FnMut(Vec3)) {}
    /// World support point of the kernel along `n` for the shape frame at `origin` with rotation
    /// matrix `rot` (shape → world): `origin + rot S_kernel(rotᵀ n)` (Eq. 14).
    #[inline]
    fn world_kernel_support(&self, origin: &Vec3, rot: &nalgebra::Matrix3<Real>, n: &Vec3) -> Vec3 {
        origin + rot * self.kernel_support(&rot.tr_mul(n))
    }
}

//! Particle shapes. One file per shape, each implementing the traits of [`traits`]
//! ([`ShapeGeometry`], [`SupportMap`], [`Solid`]); this module holds the one list of shape kinds
//! ([`ShapeKind`]), the per-dimension shape enums ([`Shape3`], [`Shape2`]) that dispatch through
//! the traits in one place (the `shapes!` macro), and the [`ShapeSet`] trait the generic engine
//! uses.
//!
//! Adding a convex 3D shape: a file implementing [`ShapeGeometry`], [`SupportMap`] and
//! [`Convex3`], a line in `shape_kinds!` (its kind and SudoDEM-style names), one in `shapes!` and
//! one in `convex3!` (its variant); the narrow phase (by its [`ContactClass`]), the bounding box,
//! the mass of its bodies, energy and the VTK/POV-Ray output follow.

/// The methods a superquadric shape takes from its eight octants ([`superellipsoid::Octants`]),
/// written once for the superellipsoid (Eq. 6, the same half-lengths on both sides) and the
/// poly-superellipsoid (Eqs. 7–8, half-lengths `$plus` on the positive sides, `$minus` on the
/// negative ones, chosen by the signs of the point or direction).
macro_rules! octant_shape_methods {
    ($plus:ident, $minus:ident) => {
        /// Inside–outside function, the left side of Eq. (6)/(7) with the half-lengths of the
        /// octant of `x` (Eq. 8): `< 1` inside, `= 1` on the surface.
        pub fn inside_outside(&self, x: &Vec3) -> Real {
            self.oct.inside_outside(&self.$plus, &self.$minus, x)
        }

        /// Surface point of the parametric form Eq. (22) (half-lengths chosen by the signs of
        /// `cos θ`, `sin θ`, `sin φ`), `θ ∈ [0, 2π)`, `φ ∈ [-π/2, π/2]`. Angles are reduced to the
        /// nearest multiple of π/2 before taking sin/cos, so that `fl(π/2)` gives an exact zero
        /// coordinate (otherwise `cos(fl(π/2))^eps1` would be ~0.02 at `eps1 = 0.1`).
        pub fn surface_point(&self, theta: Real, phi: Real) -> Vec3 {
            self.oct.surface_point(&self.$plus, &self.$minus, theta, phi)
        }

        /// Angles `(θ, φ)` of Eq. (22) of the surface point whose outward normal is `n` (Eq. 23,
        /// half-lengths selected by the signs of `n`, Eq. 24; any non-zero length). Note: the
        /// exponent of `|cos θ|` in Eq. (23b) is `(2-eps1)/(2-eps2)`, as follows from the gradient
        /// of Eq. (6) and agrees with Eq. (37).
        pub fn normal_angles(&self, n: &Vec3) -> (Real, Real) {
            self.oct.normal_angles(&self.$plus, &self.$minus, n)
        }

        /// Support function `S(n)` (Eq. 12): the surface point with outward normal `n`, i.e. the
        /// point of the shape maximising `n·x` (Eqs. 22–24 in the closed form of Eq. 37, with
        /// `α2^(eps2/2)` in place of the misprinted `(1-α2)^(eps2/2)` of Eq. 37b). `n` need not be
        /// unit; a zero direction returns the origin.
        pub fn support(&self, n: &Vec3) -> Vec3 {
            self.oct.support(&self.$plus, &self.$minus, n)
        }

        /// Outward unit normal at a surface point `x`: normalised gradient of the function of
        /// Eq. (6)/(7).
        pub fn normal(&self, x: &Vec3) -> Vec3 {
            self.oct.normal(&self.$plus, &self.$minus, x)
        }

        /// Principal curvatures at a surface point `x`, from the gradient and Hessian of Eq. (6)/(7)
        /// in the octant of `x` (see [`PrincipalCurvatures`] for the crests and poles). On a
        /// coordinate plane the half-length for `x_i = 0` is the `+` one; where `eps = 1` the
        /// curvature across such a plane of a poly-superellipsoid jumps between the two pieces and
        /// this is the `+` side's value.
        pub fn curvatures(&self, x: &Vec3) -> PrincipalCurvatures {
            self.oct.curvatures(&self.$plus, &self.$minus, x)
        }

        /// Radius of a sphere about `centre` (shape frame) enclosing the shape: the farthest corner
        /// of the box `[-r-, r+]` on each axis.
        pub fn bounding_radius_about(&self, centre: &Vec3) -> Real {
            let d = |i: usize| (self.$plus[i] - centre[i]).abs().max((self.$minus[i] + centre[i]).abs());
            (d(0).powi(2) + d(1).powi(2) + d(2).powi(2)).sqrt()
        }
    };
}

/// [`ShapeGeometry`] and [`Solid`] of a convex solid that caches its mass properties (`mass`), its
/// equivalent radius (`req`) and its bounding radius about the mass centre (`bound`): kind,
/// contact class, the exact box from the support map, and the expression of its smallest
/// half-length.
macro_rules! cached_solid {
    ($ty:ty, $kind:expr, $class:expr, |$s:ident| $smallest:expr) => {
        impl ShapeGeometry<D3> for $ty {
            fn kind(&self) -> ShapeKind {
                $kind
            }
            fn contact_class(&self) -> ContactClass {
                $class
            }
            /// Exact box from the support function along `±` world axes.
            fn aabb(&self, pos: &Vec3, ori: &Quat) -> Aabb<D3> {
                solid_aabb(self, pos, ori)
            }
            fn bounding_radius(&self) -> Option<Real> {
                Some(self.bound)
            }
            fn equivalent_radius(&self) -> Option<Real> {
                Some(self.req)
            }
            fn smallest_half_length(&self) -> Real {
                let $s = self;
                $smallest
            }
        }

        impl Solid for $ty {
            fn mass_properties(&self) -> &MassProperties {
                &self.mass
            }
        }
    };
}

mod capsule;
mod clump;
mod cone;
mod cuboid;
mod cylinder;
mod facet;
mod fwall;
mod gjk_particle;
pub mod mass;
mod poly_superellipsoid;
pub mod polyhedron;
mod sphere;
mod superellipse;
mod superellipsoid;
pub mod traits;
mod tri_element;
mod wall;

pub use capsule::{Capsule, CapsuleSpec};
pub use clump::Clump;
pub use cone::Cone;
pub use cuboid::Cuboid;
pub use cylinder::Cylinder;
pub use facet::Facet;
pub use fwall::Fwall;
pub use gjk_particle::{GjkKernel, GjkParticle};
pub use mass::MassProperties;
pub use poly_superellipsoid::{PolySuperellipsoid, PolySuperellipsoidSpec};
pub use polyhedron::ConvexPolyhedron;
pub use sphere::Sphere;
pub use superellipse::Superellipse;
pub use superellipsoid::{PrincipalCurvatures, Superellipsoid, SuperellipsoidSpec, EPS_MAX, EPS_MIN};
pub use traits::{solid_aabb, ContactClass, Convex3, ShapeGeometry, Solid, SupportMap};
pub use tri_element::TriElement;
pub use wall::Wall;

use crate::bounding_volume::Aabb;
use crate::math::{Dim, Quat, Real, Vec3, D2, D3};
use serde::{de::DeserializeOwned, Deserialize, Serialize};
use std::fmt::Debug;

/// The one list of shape kinds: variant, SudoDEM's shape class name, the bounding functor's
/// name, and whether the kind is a fixed boundary (walls, facets: body 1 of their pairs, as
/// SudoDEM's `Ig2_Wall_*`/`Ig2_Facet_*` functors expect).
macro_rules! shape_kinds {
    ($($(#[$doc:meta])* $kind:ident => $name:literal, $bo1:literal, boundary: $boundary:literal;)*) => {
        /// The kind of a shape, as the functors name it.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
        pub enum ShapeKind {
            $($(#[$doc])* $kind,)*
        }

        impl ShapeKind {
            /// Every kind, in [`ShapeKind::index`] order.
            pub const ALL: [ShapeKind; ShapeKind::COUNT] = [$(ShapeKind::$kind),*];
            /// Number of kinds (for per-kind-pair tables).
            pub const COUNT: usize = [$($name),*].len();
            /// SudoDEM's class name of the shape.
            pub fn name(self) -> &'static str {
                match self {
                    $(ShapeKind::$kind => $name,)*
                }
            }
            /// Name of the bounding functor (`Bo1_*_Aabb`) of the kind.
            pub fn bound_functor_name(self) -> &'static str {
                match self {
                    $(ShapeKind::$kind => $bo1,)*
                }
            }
            /// Fixed boundaries (walls, facets) come first in their pairs.
            pub fn is_boundary(self) -> bool {
                match self {
                    $(ShapeKind::$kind => $boundary,)*
                }
            }
        }
    };
}

shape_kinds! {
    /// A sphere (3D).
    Sphere => "Sphere", "Bo1_Sphere_Aabb", boundary: false;
    /// A disk (2D).
    Disk => "Disk", "Bo1_Disk_Aabb", boundary: false;
    /// An infinite axis-aligned plane (3D) or line (2D).
    Wall => "Wall", "Bo1_Wall_Aabb", boundary: true;
    /// A superellipsoid (3D; SudoDEM's `Superquadrics`).
    Superellipsoid => "Superquadrics", "Bo1_Superquadrics_Aabb", boundary: false;
    /// A poly-superellipsoid (3D).
    PolySuperellipsoid => "PolySuperellipsoid", "Bo1_PolySuperellipsoid_Aabb", boundary: false;
    /// A GJK particle: polyhedron, cone, cylinder, cuboid or ball kernel with a margin (3D).
    GjkParticle => "GJKParticle", "Bo1_GJKParticle_Aabb", boundary: false;
    /// A triangular facet (3D boundary).
    Facet => "Facet", "Bo1_Facet_Aabb", boundary: true;
    /// A capsule: a segment swept by a ball (3D; an extension, not a SudoDEM shape).
    Capsule => "Capsule", "Bo1_Capsule_Aabb", boundary: false;
    /// A superellipse or poly-superellipse (2D).
    Superellipse => "Superellipse", "Bo1_Superellipse_Aabb", boundary: false;
    /// A finite segment wall (2D boundary; SudoDEM2D's `Fwall`).
    Fwall => "Fwall", "Bo1_Fwall_Aabb", boundary: true;
    /// A clump (3D and 2D): the rigid union of its member bodies; no geometry of its own.
    Clump => "Clump", "(none: clumps are not bounded)", boundary: false;
    /// A membrane triangle (3D): a constant-strain triangle on three nodes (Section 3.3).
    TriElement => "TriElement", "Bo1_TriElement_Aabb", boundary: true;
}

impl ShapeKind {
    /// Dense index in `0..COUNT`.
    pub fn index(self) -> usize {
        self as usize
    }
    /// Is it a kind whose bodies deform (membrane triangles; always body 1 of their pairs)?
    #[inline]
    pub fn deforms_rank(self) -> bool {
        self == ShapeKind::TriElement
    }
    /// Rank deciding which body of a pair is body 1 (lower rank first): boundaries first.
    pub fn first_rank(self) -> u8 {
        if self.is_boundary() {
            0
        } else {
            1
        }
    }
}

/// What the generic engine needs from the shape enum of a dimension.
pub trait ShapeSet<D: Dim>:
    ShapeGeometry<D> + Clone + Debug + Send + Sync + Serialize + DeserializeOwned + 'static
{
    /// The wall, for wall shapes.
    fn as_wall(&self) -> Option<&Wall>;
    /// The clump, for clump shapes.
    fn as_clump(&self) -> Option<&Clump<D>>;
    /// A clump shape.
    fn from_clump(c: Clump<D>) -> Self;
    /// The clump, for clump shapes (mutable).
    fn as_clump_mut(&mut self) -> Option<&mut Clump<D>>;
    /// Shape colour (RGB in 0..1).
    fn color(&self) -> [Real; 3];
    /// Set the shape colour.
    fn set_color(&mut self, c: [Real; 3]);
}

/// Defines a shape enum whose variants each hold one shape type implementing
/// [`ShapeGeometry`], with `From` impls and the dispatch of [`ShapeGeometry`] and [`ShapeSet`]:
/// the one place where the list of a dimension's shapes is written.
macro_rules! shapes {
    ($(#[$edoc:meta])* $enum:ident<$dim:ty> {
        $($(#[$doc:meta])* $var:ident($ty:ty) $(boxed $boxed:tt)?,)*
    }) => {
        $(#[$edoc])*
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        pub enum $enum {
            $($(#[$doc])* $var(shapes!(@ty $ty $(, $boxed)?)),)*
        }

        $(impl From<$ty> for $enum {
            fn from(s: $ty) -> Self {
                $enum::$var(shapes!(@wrap s $(, $boxed)?))
            }
        })*

        impl ShapeGeometry<$dim> for $enum {
            #[inline]
            fn kind(&self) -> ShapeKind {
                match self { $($enum::$var(s) => ShapeGeometry::<$dim>::kind(shapes!(@r s $(, $boxed)?)),)* }
            }
            #[inline]
            fn contact_class(&self) -> ContactClass {
                match self { $($enum::$var(s) => ShapeGeometry::<$dim>::contact_class(shapes!(@r s $(, $boxed)?)),)* }
            }
            fn aabb(&self, pos: &<$dim as Dim>::V, ori: &<$dim as Dim>::R) -> Aabb<$dim> {
                match self { $($enum::$var(s) => ShapeGeometry::<$dim>::aabb(shapes!(@r s $(, $boxed)?), pos, ori),)* }
            }
            #[inline]
            fn bounding_radius(&self) -> Option<Real> {
                match self { $($enum::$var(s) => ShapeGeometry::<$dim>::bounding_radius(shapes!(@r s $(, $boxed)?)),)* }
            }
            #[inline]
            fn equivalent_radius(&self) -> Option<Real> {
                match self { $($enum::$var(s) => ShapeGeometry::<$dim>::equivalent_radius(shapes!(@r s $(, $boxed)?)),)* }
            }
            #[inline]
            fn smallest_half_length(&self) -> Real {
                match self { $($enum::$var(s) => ShapeGeometry::<$dim>::smallest_half_length(shapes!(@r s $(, $boxed)?)),)* }
            }
            #[inline]
            fn deforms(&self) -> bool {
                match self { $($enum::$var(s) => ShapeGeometry::<$dim>::deforms(shapes!(@r s $(, $boxed)?)),)* }
            }
        }

        impl ShapeSet<$dim> for $enum {
            fn as_wall(&self) -> Option<&Wall> {
                match self {
                    $enum::Wall(w) => Some(w),
                    _ => None,
                }
            }
            fn as_clump(&self) -> Option<&Clump<$dim>> {
                match self {
                    $enum::Clump(c) => Some(c),
                    _ => None,
                }
            }
            fn from_clump(c: Clump<$dim>) -> Self {
                $enum::Clump(Box::new(c))
            }
            fn as_clump_mut(&mut self) -> Option<&mut Clump<$dim>> {
                match self {
                    $enum::Clump(c) => Some(c),
                    _ => None,
                }
            }
            fn color(&self) -> [Real; 3] {
                match self { $($enum::$var(s) => s.color,)* }
            }
            fn set_color(&mut self, c: [Real; 3]) {
                match self { $($enum::$var(s) => s.color = c,)* }
            }
        }
    };
    (@ty $ty:ty) => { $ty };
    (@ty $ty:ty, $b:tt) => { Box<$ty> };
    (@wrap $s:ident) => { $s };
    (@wrap $s:ident, $b:tt) => { Box::new($s) };
    (@r $s:ident) => { $s };
    (@r $s:ident, $b:tt) => { &**$s };
}

shapes! {
    /// Shapes of the 3D engine.
    Shape3<D3> {
        /// Sphere.
        Sphere(Sphere),
        /// Infinite axis-aligned plane.
        Wall(Wall),
        /// Superellipsoid (Eq. 6); boxed so that bodies of small shapes (spheres) stay small.
        Superellipsoid(Superellipsoid) boxed 1,
        /// Poly-superellipsoid (Eqs. 7–8); boxed like the superellipsoid.
        PolySuperellipsoid(PolySuperellipsoid) boxed 1,
        /// GJK particle (Section 5): a convex kernel swept by a margin sphere.
        GjkParticle(GjkParticle) boxed 1,
        /// Triangular facet (a fixed boundary).
        Facet(Facet) boxed 1,
        /// Capsule (a segment swept by a ball).
        Capsule(Capsule) boxed 1,
        /// Clump: the rigid union of member bodies.
        Clump(Clump<D3>) boxed 1,
        /// Membrane triangle (moved by its nodes).
        TriElement(TriElement) boxed 1,
    }
}

shapes! {
    /// Shapes of the 2D engine.
    Shape2<D2> {
        /// Disk (a sphere of the plane).
        Disk(Sphere),
        /// Infinite axis-aligned line.
        Wall(Wall),
        /// Superellipse or poly-superellipse (Eqs. 10–11); boxed so that disk bodies stay small.
        Superellipse(Superellipse) boxed 1,
        /// Finite segment wall (a fixed boundary).
        Fwall(Fwall),
        /// Clump: the rigid union of member bodies.
        Clump(Clump<D2>) boxed 1,
    }
}

/// Dispatch over the 3D convex shapes (walls and clumps have no support map and no volume).
macro_rules! convex3 {
    ($self:expr, $s:ident => $e:expr, wall => $w:expr) => {
        match $self {
            Shape3::Sphere($s) => $e,
            Shape3::Superellipsoid($s) => $e,
            Shape3::PolySuperellipsoid($s) => $e,
            Shape3::GjkParticle($s) => $e,
            Shape3::Facet($s) => $e,
            Shape3::Capsule($s) => $e,
            Shape3::TriElement($s) => $e,
            Shape3::Wall(_) | Shape3::Clump(_) => $w,
        }
    };
}

/// The error for a shape that cannot be scaled (walls, facets: boundaries).
fn not_scalable(kind: ShapeKind) -> crate::error::SimError {
    crate::error::SimError::Invalid(format!(
        "a {} cannot be scaled: only particles (spheres, disks, superellipsoids, poly-superellipsoids, GJK particles, capsules) can",
        kind.name()
    ))
}

impl Shape2 {
    /// The shape scaled by `k` about its centre (`k` finite and > 0, named `multiplier`): a disk's
    /// radius times `k`. Walls cannot be scaled (an error names the kind).
    pub fn scaled(&self, k: Real) -> Result<Self, crate::error::SimError> {
        match self {
            Shape2::Disk(s) => Ok(Shape2::Disk(s.scaled(k)?)),
            Shape2::Superellipse(s) => Ok(Shape2::from(s.scaled(k)?)),
            Shape2::Wall(_) => Err(not_scalable(ShapeKind::Wall)),
            Shape2::Fwall(_) => Err(not_scalable(ShapeKind::Fwall)),
            Shape2::Clump(_) => Err(not_scalable(ShapeKind::Clump)),
        }
    }
}

impl Shape3 {
    /// The flat triangle of a facet or a membrane triangle (what the narrow phase treats alike).
    #[inline]
    pub fn facet_geometry(&self) -> Option<&Facet> {
        match self {
            Shape3::Facet(f) => Some(f),
            Shape3::TriElement(t) => Some(t.facet()),
            _ => None,
        }
    }
    /// The shape scaled by `k` about the origin of its frame (`k` finite and > 0, named
    /// `multiplier`): every length times `k`, so volume × k³, principal moments × k⁵ and the mass
    /// centre's offset × k (each shape's `scaled`). Walls and facets cannot be scaled (an error
    /// names the kind).
    pub fn scaled(&self, k: Real) -> Result<Self, crate::error::SimError> {
        Ok(match self {
            Shape3::Sphere(s) => Shape3::Sphere(s.scaled(k)?),
            Shape3::Superellipsoid(s) => Shape3::from(s.scaled(k)?),
            Shape3::PolySuperellipsoid(s) => Shape3::from(s.scaled(k)?),
            Shape3::GjkParticle(s) => Shape3::from(s.scaled(k)?),
            Shape3::Capsule(s) => Shape3::from(s.scaled(k)?),
            Shape3::Wall(_) => return Err(not_scalable(ShapeKind::Wall)),
            Shape3::Facet(_) => return Err(not_scalable(ShapeKind::Facet)),
            Shape3::Clump(_) => return Err(not_scalable(ShapeKind::Clump)),
            Shape3::TriElement(_) => return Err(not_scalable(ShapeKind::TriElement)),
        })
    }
    /// Mass properties (density 1, shape frame) of the shapes that have them beyond a sphere's
    /// (a sphere's body is given `4/3 π r³ ρ` and `2/5 m r²` directly; walls and facets have none).
    pub fn mass_properties(&self) -> Option<&MassProperties> {
        convex3!(self, s => s.solid_properties(), wall => None)
    }
    /// World support point of the kernel along `n` of the shape whose frame is at `origin` with
    /// rotation matrix `rot` (shape → world): `origin + rot S_kernel(rotᵀ n)` (Eq. 14). Walls,
    /// which have no support map, give `origin`.
    #[inline]
    pub fn world_kernel_support(&self, origin: &Vec3, rot: &nalgebra::Matrix3<Real>, n: &Vec3) -> Vec3 {
        convex3!(self, s => s.world_kernel_support(origin, rot, n), wall => *origin)
    }
    /// Face samples of the kernel ([`Convex3::for_each_face_sample`]); none for walls.
    #[inline]
    pub fn for_each_face_sample(&self, f: &mut dyn FnMut(Vec3)) {
        convex3!(self, s => s.for_each_face_sample(f), wall => ())
    }
    /// Radius swept over the kernel ([`SupportMap::sweep_radius`]); 0 for walls.
    #[inline]
    pub fn sweep_radius(&self) -> Real {
        convex3!(self, s => s.sweep_radius(), wall => 0.0)
    }
    /// Support point of the whole shape along `n` in its own frame ([`SupportMap::support`]);
    /// `None` for walls.
    pub fn local_support(&self, n: &Vec3) -> Option<Vec3> {
        convex3!(self, s => Some(s.support(n)), wall => None)
    }
    /// World placement `(origin, rotation)` of the shape frame of a body at `pos`, `ori`
    /// ([`Solid::shape_pose`]; the body frame for shapes without mass properties).
    pub fn shape_pose(&self, pos: &Vec3, ori: &Quat) -> (Vec3, Quat) {
        match self.mass_properties() {
            Some(mp) => mp.shape_pose(pos, ori),
            None => (*pos, *ori),
        }
    }
}

/// The volume a particle's shape fills (3D) or its area (2D): what porosity, void ratio and the
/// servo-controlled box tests count as solid.
pub trait ParticleVolume {
    /// The volume (3D) or area (2D) of the shape; 0 for boundaries (walls, facets).
    fn particle_volume(&self) -> Real;
}

impl ParticleVolume for Shape3 {
    fn particle_volume(&self) -> Real {
        match self {
            Shape3::Sphere(s) => s.volume(),
            s => s.mass_properties().map(|m| m.volume).unwrap_or(0.0),
        }
    }
}

impl ParticleVolume for Shape2 {
    fn particle_volume(&self) -> Real {
        match self {
            Shape2::Disk(s) => s.area(),
            Shape2::Wall(_) => 0.0,
            Shape2::Superellipse(s) => s.area(),
            Shape2::Fwall(_) | Shape2::Clump(_) => 0.0,
        }
    }
}

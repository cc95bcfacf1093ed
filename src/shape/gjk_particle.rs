//! GJK particles (Section 5 of the SudoDEM paper): a convex kernel swept by a sphere of radius
//! `margin` (the "sphero-particle" A' of Eq. 30), SudoDEM's `GJKParticle` shape.
//!
//! The kernel is a ball, a convex polyhedron, a cone (Eq. 31), a cylinder (Eq. 32) or a cuboid
//! (Eq. 33). Contacts are found by GJK on the kernels, the depth being `δA + δB − d_AB` (Eq. 30);
//! the particle's surface is the kernel's grown by the margin, so its support point along `n` is
//! `S_kernel(n) + margin n/‖n‖`.
//!
//! ## Dimensions and mass
//! The dimensions users give (`extent`, `radius`, `height`, the vertices) are those of the
//! **kernel**; the particle is larger by the margin on every side. The mass properties (volume,
//! mass centre, inertia) are those of the **kernel**: the margin is a thin contact skin (SudoDEM's
//! examples use 0.5 mm on 10 mm particles) and does not count in the mass. This is consistent for
//! every kernel (for a cube of half-length `a` it underestimates the swept body's mass by about
//! `3 margin / a`).
//!
//! ## Frames
//! Cones, cylinders and cuboids are defined in their principal frame (mass centre at the origin,
//! axes along the symmetry axes). A polyhedron keeps the frame its vertices were given in; its
//! [`MassProperties`] hold the mass centre and principal axes in that frame, as for the
//! superquadrics.

use crate::collider::Aabb;
use crate::error::{check_nonneg, check_positive, SimError};
use crate::math::{Quat, Real, Vec3, D3};
use crate::shape::mass::MassProperties;
use crate::shape::superellipsoid::aabb_from_support;
use crate::shape::{Cone, ConvexPolyhedron, Cuboid, Cylinder};
use serde::{Deserialize, Serialize};

/// The kernel of a [`GjkParticle`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum GjkKernel {
    /// A ball of this radius (SudoDEM's `GJKSphere`, shape type 0).
    Sphere(Real),
    /// A convex polyhedron (shape type 1).
    Polyhedron(ConvexPolyhedron),
    /// A cone (Eq. 31, shape type 2).
    Cone(Cone),
    /// A cylinder (Eq. 32, shape type 3).
    Cylinder(Cylinder),
    /// A cuboid (Eq. 33, shape type 4).
    Cuboid(Cuboid),
}

impl GjkKernel {
    /// SudoDEM's `m_shapeType` code (0 sphere, 1 polyhedron, 2 cone, 3 cylinder, 4 cuboid).
    pub fn shape_type(&self) -> u8 {
        match self {
            GjkKernel::Sphere(_) => 0,
            GjkKernel::Polyhedron(_) => 1,
            GjkKernel::Cone(_) => 2,
            GjkKernel::Cylinder(_) => 3,
            GjkKernel::Cuboid(_) => 4,
        }
    }
    /// Name of the kernel kind.
    pub fn name(&self) -> &'static str {
        match self {
            GjkKernel::Sphere(_) => "sphere",
            GjkKernel::Polyhedron(_) => "polyhedron",
            GjkKernel::Cone(_) => "cone",
            GjkKernel::Cylinder(_) => "cylinder",
            GjkKernel::Cuboid(_) => "cuboid",
        }
    }
    /// Support point of the kernel along `v` in the shape frame (Eq. 12; Eqs. 31–33). A ball's
    /// support is its centre here: its radius is added to the margin by the narrow phase.
    #[inline]
    pub fn support(&self, v: &Vec3) -> Vec3 {
        match self {
            GjkKernel::Sphere(_) => Vec3::zeros(),
            GjkKernel::Polyhedron(p) => p.support(v),
            GjkKernel::Cone(c) => c.support(v),
            GjkKernel::Cylinder(c) => c.support(v),
            GjkKernel::Cuboid(c) => c.support(v),
        }
    }
    /// Call `f` on sample points of the kernel's boundary (shape frame) that span its flat faces:
    /// a polyhedron's vertices, a cuboid's corners, 16 points on each rim of a cylinder, a cone's
    /// apex and 16 points on its base rim (nothing for a ball). Used to place a face contact's
    /// point at the centre of the pressed face rather than at one of its corners.
    pub fn for_each_sample(&self, mut f: impl FnMut(Vec3)) {
        let rim = |r: Real, z: Real, f: &mut dyn FnMut(Vec3)| {
            for i in 0..16 {
                let a = i as Real * std::f64::consts::PI / 8.0;
                f(Vec3::new(r * a.cos(), r * a.sin(), z));
            }
        };
        match self {
            GjkKernel::Sphere(_) => {}
            GjkKernel::Polyhedron(p) => p.vertices().iter().for_each(|v| f(*v)),
            GjkKernel::Cuboid(c) => {
                let h = c.half_lengths();
                for i in 0..8 {
                    let s = |b: usize| if i & b != 0 { 1.0 } else { -1.0 };
                    f(Vec3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z));
                }
            }
            GjkKernel::Cylinder(c) => {
                rim(c.radius(), 0.5 * c.height(), &mut f);
                rim(c.radius(), -0.5 * c.height(), &mut f);
            }
            GjkKernel::Cone(c) => {
                f(Vec3::new(0.0, 0.0, 0.75 * c.height()));
                rim(c.radius(), -0.25 * c.height(), &mut f);
            }
        }
    }
    /// The part of the kernel that the narrow phase treats as margin (a ball's radius), 0 else.
    #[inline]
    pub fn round_radius(&self) -> Real {
        match self {
            GjkKernel::Sphere(r) => *r,
            _ => 0.0,
        }
    }
    fn mass_properties(&self) -> MassProperties {
        match self {
            GjkKernel::Sphere(r) => {
                let v = 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
                MassProperties::principal(v, Vec3::repeat(0.4 * v * r * r))
            }
            GjkKernel::Polyhedron(p) => *p.mass_properties(),
            GjkKernel::Cone(c) => c.mass_properties(),
            GjkKernel::Cylinder(c) => c.mass_properties(),
            GjkKernel::Cuboid(c) => c.mass_properties(),
        }
    }
}

/// A GJK particle: a convex kernel swept by a sphere of radius `margin` (module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GjkParticle {
    kernel: GjkKernel,
    margin: Real,
    mass: MassProperties,
    /// Radius of the ball about the mass centre enclosing the particle (margin included).
    bound: Real,
    /// Radius of the sphere of the kernel's volume, plus the margin.
    req: Real,
    /// Display colour.
    pub color: [Real; 3],
}

impl GjkParticle {
    /// A particle of the given kernel and margin (`margin >= 0`; a ball kernel needs `radius > 0`).
    pub fn new(kernel: GjkKernel, margin: Real) -> Result<Self, SimError> {
        check_nonneg("margin", margin)?;
        if let GjkKernel::Sphere(r) = kernel {
            check_positive("radius", r)?;
        }
        let mass = kernel.mass_properties();
        let kernel_bound = match &kernel {
            GjkKernel::Sphere(r) => *r,
            GjkKernel::Polyhedron(p) => p.bounding_radius(),
            GjkKernel::Cone(k) => k.bounding_radius(),
            GjkKernel::Cylinder(k) => k.bounding_radius(),
            GjkKernel::Cuboid(k) => k.bounding_radius(),
        };
        let req = (0.75 * mass.volume / std::f64::consts::PI).cbrt() + margin;
        Ok(GjkParticle { kernel, margin, mass, bound: kernel_bound + margin, req, color: [0.8, 0.6, 0.3] })
    }
    /// The kernel.
    pub fn kernel(&self) -> &GjkKernel {
        &self.kernel
    }
    /// The margin (radius of the sweeping sphere) δ of Eq. (30).
    pub fn margin(&self) -> Real {
        self.margin
    }
    /// Support point of the whole particle (kernel swept by the margin) along `v`, shape frame.
    #[inline]
    pub fn support(&self, v: &Vec3) -> Vec3 {
        let r = self.margin + self.kernel.round_radius();
        let n = v.norm();
        let k = self.kernel.support(v);
        if r > 0.0 && n > 0.0 {
            k + v * (r / n)
        } else {
            k
        }
    }
    /// Mass properties of the kernel (density 1, shape frame; module docs).
    pub fn mass_properties(&self) -> &MassProperties {
        &self.mass
    }
    /// Kernel volume.
    pub fn volume(&self) -> Real {
        self.mass.volume
    }
    /// Radius of the sphere of the kernel's volume plus the margin (the rolling law's radius).
    pub fn equivalent_radius(&self) -> Real {
        self.req
    }
    /// Radius of the ball about the mass centre that encloses the particle.
    pub fn bounding_radius_about_mass_centre(&self) -> Real {
        self.bound
    }
    /// Exact axis-aligned box of the particle with its shape frame at `pos`, `ori`.
    pub fn aabb(&self, pos: &Vec3, ori: &Quat) -> Aabb<D3> {
        aabb_from_support(|d| self.support(d), pos, ori)
    }
}

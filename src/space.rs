//! The space a scene lives in: a dimension ([`crate::math::Dim`]) with its kinematics ([`Kinematics`]) and its
//! shapes. The layers below (math, shapes, contacts) know only [`crate::math::Dim`]; bodies, the engines and the
//! scene are generic over [`Space`].

use crate::body::Body;
use crate::contact::NarrowPhase;
use crate::engine::{FemDriver, StepContext};
use crate::error::SimError;
use crate::fem::FemState;
use crate::kinematics::Kinematics;
use crate::math::{Quat, Real, Vec2, Vec3, D2, D3};
use crate::shape::{ParticleVolume, Shape2, Shape3, ShapeSet};
use nalgebra::UnitComplex;

/// A point-inside test of a shape (points of the 3D embedding).
pub type InsideTest<'a> = Box<dyn Fn(&Vec3) -> bool + 'a>;

/// A dimension with its shapes and kinematics: what bodies, engines and scenes are generic over.
/// The conversions to 3D (z = 0, rotations about z in 2D) serve the code written once in 3D
/// terms (clump mass properties).
pub trait Space: Kinematics {
    /// The shapes of this dimension.
    type Shape: ShapeSet<Self> + NarrowPhase<Self> + ParticleVolume;
    /// A rotation as a 3D unit quaternion.
    fn rot_to_quat(q: &Self::R) -> Quat;
    /// A 3D unit quaternion as a rotation (in 2D: its angle about z).
    fn quat_to_rot(q: &Quat) -> Self::R;
    /// Principal moments as a 3-vector (2D: (0, 0, I_zz)).
    fn moments_to3(a: &Self::A) -> Vec3;
    /// A 3-vector of principal moments (2D: its z entry).
    fn moments_from3(v: &Vec3) -> Self::A;
    /// An angular velocity as a 3-vector (2D: (0, 0, ω)).
    fn ang_to3(a: &Self::A) -> Vec3;
    /// A 3D angular velocity (2D: its z entry).
    fn ang_from3(v: &Vec3) -> Self::A;
    /// The inside test of a particle's shape, for points of the 3D embedding (z = 0 in 2D);
    /// always false for boundaries and clumps.
    fn point_inside(b: &Body<Self>) -> InsideTest<'_>;
    /// Velocity and inertia of the point `p` of a deforming body (a membrane triangle: the
    /// barycentric mean of its nodes' velocities, and 1/Σ λᵢ²/mᵢ); `None` for rigid bodies.
    fn deforming_point(b: &Body<Self>, p: &Self::V) -> Option<(Self::V, Real)>;
    /// The step context as a 3D one (`None` in 2D): for the engines that exist only in 3D
    /// (membranes).
    fn context3<'b, 'a>(ctx: &'b mut StepContext<'a, Self>) -> Option<&'b mut StepContext<'a, D3>>;
    /// Place the membrane triangles on their nodes (3D; nothing in 2D).
    fn place_elements(bodies: &mut [Body<Self>], fem: &FemState) -> Result<(), SimError>;
    /// Strain energy stored in the membrane triangles (0 in 2D).
    fn membrane_energy(d: &FemDriver, bodies: &[Body<Self>], fem: &FemState) -> Real;
}

impl Space for D3 {
    type Shape = Shape3;
    fn rot_to_quat(q: &Quat) -> Quat {
        *q
    }
    fn quat_to_rot(q: &Quat) -> Quat {
        *q
    }
    fn moments_to3(a: &Vec3) -> Vec3 {
        *a
    }
    fn moments_from3(v: &Vec3) -> Vec3 {
        *v
    }
    fn ang_to3(a: &Vec3) -> Vec3 {
        *a
    }
    fn ang_from3(v: &Vec3) -> Vec3 {
        *v
    }
    fn point_inside(b: &Body<D3>) -> InsideTest<'_> {
        crate::utils::point_inside(b).unwrap_or_else(|| Box::new(|_| false))
    }
    #[inline]
    fn deforming_point(b: &Body<D3>, p: &Vec3) -> Option<(Vec3, Real)> {
        match &b.shape {
            Shape3::TriElement(t) => Some(t.point_motion(&b.state.pos, p)),
            _ => None,
        }
    }
    fn context3<'b, 'a>(ctx: &'b mut StepContext<'a, D3>) -> Option<&'b mut StepContext<'a, D3>> {
        Some(ctx)
    }
    fn place_elements(bodies: &mut [Body<D3>], fem: &FemState) -> Result<(), SimError> {
        crate::engine::place_elements(bodies, fem)
    }
    fn membrane_energy(d: &FemDriver, bodies: &[Body<D3>], fem: &FemState) -> Real {
        d.elastic_energy(bodies, fem)
    }
}

impl Space for D2 {
    #[inline]
    fn deforming_point(_: &Body<D2>, _: &Vec2) -> Option<(Vec2, Real)> {
        None
    }
    fn context3<'b, 'a>(_: &'b mut StepContext<'a, D2>) -> Option<&'b mut StepContext<'a, D3>> {
        None
    }
    fn place_elements(_: &mut [Body<D2>], _: &FemState) -> Result<(), SimError> {
        Ok(())
    }
    fn membrane_energy(_: &FemDriver, _: &[Body<D2>], _: &FemState) -> Real {
        0.0
    }
    type Shape = Shape2;
    fn rot_to_quat(q: &UnitComplex<Real>) -> Quat {
        Quat::from_axis_angle(&Vec3::z_axis(), q.angle())
    }
    fn quat_to_rot(q: &Quat) -> UnitComplex<Real> {
        UnitComplex::new(2.0 * q.k.atan2(q.w))
    }
    fn moments_to3(a: &Real) -> Vec3 {
        Vec3::new(0.0, 0.0, *a)
    }
    fn moments_from3(v: &Vec3) -> Real {
        v.z
    }
    fn ang_to3(a: &Real) -> Vec3 {
        Vec3::new(0.0, 0.0, *a)
    }
    fn ang_from3(v: &Vec3) -> Real {
        v.z
    }
    fn point_inside(b: &Body<D2>) -> InsideTest<'_> {
        let st = &b.state;
        match &b.shape {
            Shape2::Disk(s) => {
                let (c, r2) = (st.pos, s.radius * s.radius);
                Box::new(move |p: &Vec3| (Vec2::new(p.x, p.y) - c).norm_squared() <= r2)
            }
            Shape2::Superellipse(e) => {
                let o = e.shape_origin(&st.pos, &st.ori);
                let q = st.ori;
                let [xp, xm, yp, ym] = e.rxy();
                let k = 2.0 / e.eps();
                Box::new(move |p: &Vec3| {
                    let x = q.inverse() * (Vec2::new(p.x, p.y) - o);
                    let rx = if x.x >= 0.0 { xp } else { xm };
                    let ry = if x.y >= 0.0 { yp } else { ym };
                    (x.x / rx).abs().powf(k) + (x.y / ry).abs().powf(k) <= 1.0
                })
            }
            _ => Box::new(|_| false),
        }
    }
}

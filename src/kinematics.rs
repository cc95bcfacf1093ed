//! Kinematics of rigid bodies and contact frames, per dimension: the integration of rotations
//! (Eq. 1b) used by the integrator, and the transport of contact-frame quantities (tangential
//! force, rolling moment) used by the laws. Built on the pure algebra of [`crate::math::Dim`].

use crate::math::{Dim, Quat, Real, Vec2, Vec3, D2, D3};
use nalgebra::UnitComplex;

/// Rotation integration and contact-frame transport of a dimension.
pub trait Kinematics: Dim {
    /// Orientation after spinning at `w` (world frame) for `dt`: exp(w dt) q.
    fn integrate_rotation(q: &Self::R, w: &Self::A, dt: Real) -> Self::R;
    /// Carry a tangential vector `t` of the old contact frame (normal `n_old`) into the new
    /// tangent plane of normal `n`, and spin it about `n` by the mean spin of the two bodies
    /// (`twist_angle` = dt · n·(ω1+ω2)/2). Its magnitude is kept (a rigid rotation).
    fn rotate_tangential(t: &Self::V, n_old: &Self::V, n: &Self::V, twist_angle: Real) -> Self::V;
    /// Spin of `w` about the unit axis `n` (n·w in 3D; 0 in 2D, where nothing twists).
    fn spin_about(n: &Self::V, w: &Self::A) -> Real;
    /// Rotation of an aspherical body over `dt` under torque `t` (world frame), Eq. (1b):
    /// returns the new orientation and angular velocity. In 3D the angular momentum is kicked
    /// by the torque, then the torque-free motion is integrated by the symmetric splitting into
    /// exact rotations about the principal axes (1,2,3,2,1), which conserves |L| exactly and
    /// the kinetic energy up to a bounded O(dt²) error.
    fn aspherical_rotation(q: &Self::R, w: &Self::A, inertia: &Self::A, t: &Self::A, dt: Real) -> (Self::R, Self::A);
    /// Component of an angular quantity about the normal `n` (twist), as an angular quantity.
    fn ang_along(a: &Self::A, n: &Self::V) -> Self::A;
    /// Carry an angular quantity attached to a contact frame from normal `n_old` to `n`.
    fn rotate_ang_frame(a: &Self::A, n_old: &Self::V, n: &Self::V) -> Self::A;
}

impl Kinematics for D3 {
    fn integrate_rotation(q: &Quat, w: &Vec3, dt: Real) -> Quat {
        let rv = w * dt;
        let th2 = rv.norm_squared();
        if th2 == 0.0 {
            return *q;
        }
        if th2 < 1e-6 {
            // exp of the rotation vector by its Taylor series (exact to round-off for |θ| < 1e-3):
            // (cos θ/2, sin(θ/2)/θ · θ-vector).
            let x2 = 0.25 * th2;
            let c = 1.0 - x2 / 2.0 + x2 * x2 / 24.0;
            let s = 0.5 * (1.0 - x2 / 6.0 + x2 * x2 / 120.0);
            let dq = nalgebra::Quaternion::new(c, s * rv.x, s * rv.y, s * rv.z);
            // dq is unit to O(θ⁶): renormalise only when round-off has accumulated.
            let p = dq * q.into_inner();
            return if (p.norm_squared() - 1.0).abs() > 1e-12 {
                Quat::new_normalize(p)
            } else {
                Quat::new_unchecked(p)
            };
        }
        Quat::from_scaled_axis(rv) * q
    }
    fn rotate_tangential(t: &Vec3, n_old: &Vec3, n: &Vec3, twist_angle: Real) -> Vec3 {
        // Rotation taking n_old onto n (exact, Rodrigues), then the twist about n by its
        // Taylor series to O(θ⁴) (θ = mean spin·dt is tiny), then the projection onto the tangent
        // plane against round-off. Every step is norm-preserving to round-off, without a sqrt.
        let mut r = rotate_between(t, n_old, n);
        if twist_angle != 0.0 {
            let th2 = twist_angle * twist_angle;
            r = r * (1.0 - 0.5 * th2) + n.cross(&r) * (twist_angle * (1.0 - th2 / 6.0));
        }
        r - n * n.dot(&r)
    }
    fn spin_about(n: &Vec3, w: &Vec3) -> Real {
        n.dot(w)
    }
    fn aspherical_rotation(q: &Quat, w: &Vec3, inertia: &Vec3, t: &Vec3, dt: Real) -> (Quat, Vec3) {
        let l_world = q * q.inverse_transform_vector(w).component_mul(inertia) + t * dt;
        let mut lb = q.inverse_transform_vector(&l_world);
        let mut q = *q;
        let inv = Vec3::new(dt / inertia.x, dt / inertia.y, dt / inertia.z);
        for (axis, frac) in [(0usize, 0.5), (1, 0.5), (2, 1.0), (1, 0.5), (0, 0.5)] {
            let phi = frac * lb[axis] * inv[axis];
            // Rotation by phi about the body axis: half-angle sine/cosine (Taylor series for the
            // small angles of a DEM step, exact to round-off below 1e-3 rad).
            let h = 0.5 * phi;
            let (s, c) = if h.abs() < 1e-3 {
                let h2 = h * h;
                (h * (1.0 - h2 / 6.0 * (1.0 - h2 / 20.0)), 1.0 - h2 / 2.0 * (1.0 - h2 / 12.0))
            } else {
                h.sin_cos()
            };
            let mut v = Vec3::zeros();
            v[axis] = s;
            q *= Quat::new_unchecked(nalgebra::Quaternion::from_parts(c, v));
            // lb in the rotated frame: rotate its other two components by -phi.
            let (cp, sp) = (c * c - s * s, 2.0 * s * c);
            let (j, k) = ((axis + 1) % 3, (axis + 2) % 3);
            let (lj, lk) = (lb[j], lb[k]);
            lb[j] = cp * lj + sp * lk;
            lb[k] = -sp * lj + cp * lk;
        }
        q.renormalize();
        (q, q * lb.component_div(inertia))
    }
    fn ang_along(a: &Vec3, n: &Vec3) -> Vec3 {
        n * n.dot(a)
    }
    fn rotate_ang_frame(a: &Vec3, n_old: &Vec3, n: &Vec3) -> Vec3 {
        rotate_between(a, n_old, n)
    }
}

/// Rotate `v` by the rotation of smallest angle that takes unit `a` onto unit `b`
/// (Rodrigues' formula with the unnormalised axis a × b: v c + (a×b)×v + (a×b)((a×b)·v)/(1+c)).
#[inline]
fn rotate_between(v: &Vec3, a: &Vec3, b: &Vec3) -> Vec3 {
    let axis = a.cross(b);
    let c = a.dot(b);
    if c <= -1.0 + 1e-12 {
        return *v;
    }
    v * c + axis.cross(v) + axis * (axis.dot(v) / (1.0 + c))
}

impl Kinematics for D2 {
    fn integrate_rotation(q: &UnitComplex<Real>, w: &Real, dt: Real) -> UnitComplex<Real> {
        UnitComplex::new(w * dt) * q
    }
    fn rotate_tangential(t: &Vec2, n_old: &Vec2, n: &Vec2, _twist: Real) -> Vec2 {
        // In 2D the tangent is the normal turned by 90°: keep the signed component along it.
        let t_old = Vec2::new(-n_old.y, n_old.x);
        let t_new = Vec2::new(-n.y, n.x);
        t_new * t.dot(&t_old)
    }
    fn spin_about(_n: &Vec2, _w: &Real) -> Real {
        0.0
    }
    fn aspherical_rotation(
        q: &UnitComplex<Real>,
        w: &Real,
        inertia: &Real,
        t: &Real,
        dt: Real,
    ) -> (UnitComplex<Real>, Real) {
        let w = w + t / inertia * dt;
        (UnitComplex::new(w * dt) * q, w)
    }
    fn ang_along(_a: &Real, _n: &Vec2) -> Real {
        0.0
    }
    fn rotate_ang_frame(a: &Real, _n_old: &Vec2, _n: &Vec2) -> Real {
        *a
    }
}

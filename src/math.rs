//! Scalars, vectors and the dimension trait that lets one source serve 2D and 3D.
//!
//! The engine is generic over a marker type implementing [`Dim`] ([`D2`] or [`D3`]). The trait
//! supplies the vector type (`V`), the type of angular quantities (`A`: a scalar in 2D, a
//! vector in 3D — angular velocity, torque, principal inertia) and the rotation type (`R`:
//! `UnitComplex` / `UnitQuaternion`), plus the few operations whose form depends on the
//! dimension (cross products, rotation integration, frame rotation of a tangential vector).

use nalgebra::{UnitComplex, UnitQuaternion, Vector2, Vector3};
use serde::{de::DeserializeOwned, Serialize};
use std::fmt::Debug;
use std::ops::{Add, AddAssign, Index, IndexMut, Mul, Neg, Sub, SubAssign};

/// The floating-point type of every physical quantity.
pub type Real = f64;
/// 3D vector.
pub type Vec3 = Vector3<Real>;
/// 2D vector.
pub type Vec2 = Vector2<Real>;
/// 3D rotation.
pub type Quat = UnitQuaternion<Real>;

/// Operations every vector-like type of the engine supports (nalgebra vectors, and `f64` as a
/// one-component "vector" for 2D angular quantities).
pub trait Linear:
    Copy
    + Debug
    + PartialEq
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Neg<Output = Self>
    + Mul<Real, Output = Self>
    + AddAssign
    + SubAssign
    + Serialize
    + DeserializeOwned
{
    /// Number of components.
    const LEN: usize;
    /// The zero value.
    fn zero() -> Self;
    /// Component `i`.
    fn get(&self, i: usize) -> Real;
    /// Set component `i`.
    fn set(&mut self, i: usize, x: Real);
    /// Scalar product.
    fn dot(&self, o: &Self) -> Real {
        (0..Self::LEN).map(|i| self.get(i) * o.get(i)).sum()
    }
    /// Squared Euclidean norm.
    fn norm2(&self) -> Real {
        self.dot(self)
    }
    /// Euclidean norm.
    fn norm(&self) -> Real {
        self.norm2().sqrt()
    }
    /// Component-wise product.
    fn cmul(&self, o: &Self) -> Self {
        let mut r = *self;
        for i in 0..Self::LEN {
            r.set(i, self.get(i) * o.get(i));
        }
        r
    }
    /// Component-wise quotient.
    fn cdiv(&self, o: &Self) -> Self {
        let mut r = *self;
        for i in 0..Self::LEN {
            r.set(i, self.get(i) / o.get(i));
        }
        r
    }
    /// True when every component is finite.
    fn is_finite(&self) -> bool {
        (0..Self::LEN).all(|i| self.get(i).is_finite())
    }
    /// Components as a vector (for bindings and output).
    fn to_vec(&self) -> Vec<Real> {
        (0..Self::LEN).map(|i| self.get(i)).collect()
    }
    /// Build from a slice of exactly `LEN` components.
    fn from_slice(s: &[Real]) -> Self {
        let mut r = Self::zero();
        for i in 0..Self::LEN {
            r.set(i, s[i]);
        }
        r
    }
}

impl Linear for Real {
    const LEN: usize = 1;
    fn zero() -> Self {
        0.0
    }
    fn get(&self, _i: usize) -> Real {
        *self
    }
    fn set(&mut self, _i: usize, x: Real) {
        *self = x;
    }
    fn dot(&self, o: &Self) -> Real {
        self * o
    }
}

macro_rules! impl_linear_vec {
    ($t:ty, $n:expr) => {
        impl Linear for $t {
            const LEN: usize = $n;
            fn zero() -> Self {
                <$t>::zeros()
            }
            #[inline]
            fn get(&self, i: usize) -> Real {
                self[i]
            }
            #[inline]
            fn set(&mut self, i: usize, x: Real) {
                self[i] = x;
            }
            #[inline]
            fn dot(&self, o: &Self) -> Real {
                nalgebra::Matrix::dot(self, o)
            }
            #[inline]
            fn cmul(&self, o: &Self) -> Self {
                self.component_mul(o)
            }
            #[inline]
            fn cdiv(&self, o: &Self) -> Self {
                self.component_div(o)
            }
        }
    };
}
impl_linear_vec!(Vec2, 2);
impl_linear_vec!(Vec3, 3);

/// The spatial dimension: everything the generic engine needs to know about 2D vs 3D.
pub trait Dim: 'static + Copy + Clone + Debug + Default + Send + Sync + PartialEq {
    /// Number of spatial dimensions.
    const N: usize;
    /// Position / velocity / force vector.
    type V: Linear + Index<usize, Output = Real> + IndexMut<usize>;
    /// Angular quantity: angular velocity, torque, principal inertia (scalar in 2D).
    type A: Linear;
    /// Orientation.
    type R: Copy + Debug + PartialEq + Send + Sync + 'static + Serialize + DeserializeOwned;
    /// The shapes of this dimension.
    type Shape: crate::shape::ShapeSet<Self> + crate::contact::NarrowPhase<Self>;

    /// Unit vector along axis `i`.
    fn unit(i: usize) -> Self::V {
        let mut v = Self::V::zero();
        v.set(i, 1.0);
        v
    }
    /// Torque of force `f` applied at arm `r`: r × f.
    fn cross(r: &Self::V, f: &Self::V) -> Self::A;
    /// Velocity of a point at arm `r` of a body spinning at `w`: w × r.
    fn ang_cross(w: &Self::A, r: &Self::V) -> Self::V;
    /// The identity rotation.
    fn identity() -> Self::R;
    /// Rotate a vector from the body frame to the world frame.
    fn rotate(q: &Self::R, v: &Self::V) -> Self::V;
    /// Rotate a vector from the world frame to the body frame.
    fn inv_rotate(q: &Self::R, v: &Self::V) -> Self::V;
    /// Rotate an angular quantity from body to world frame.
    fn rotate_ang(q: &Self::R, a: &Self::A) -> Self::A;
    /// Rotate an angular quantity from world to body frame.
    fn inv_rotate_ang(q: &Self::R, a: &Self::A) -> Self::A;
    /// Orientation after spinning at `w` (world frame) for `dt`: exp(w dt) q.
    fn integrate_rotation(q: &Self::R, w: &Self::A, dt: Real) -> Self::R;
    /// Renormalise (against round-off drift).
    fn renormalize(q: &mut Self::R);
    /// Are all components of the rotation finite?
    fn rot_is_finite(q: &Self::R) -> bool;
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
    /// Orientation as a list of numbers: `[angle]` in 2D, `[w, x, y, z]` in 3D.
    fn rot_to_vec(q: &Self::R) -> Vec<Real>;
    /// Inverse of [`Dim::rot_to_vec`] (normalises the input).
    fn rot_from_vec(v: &[Real]) -> Self::R;
    /// The rotation's components in a fixed-size array (quaternion `w, x, y, z`; `cos, sin` in 2D).
    fn rot_to_arr(q: &Self::R) -> [Real; 4];
    /// `2 sin(θ/2)` for the angle θ of the rotation from `r` (as [`Dim::rot_to_arr`]) to `q`: the
    /// largest displacement of a point at unit distance from the centre of rotation.
    fn rot_chord(q: &Self::R, r: &[Real; 4]) -> Real;
    /// Name of the dimension ("2D"/"3D") for messages.
    const NAME: &'static str;
    /// DOF letters in `blockedDOFs` order: translations, then rotations (`xyzXYZ` / `xyZ`).
    const DOF_LETTERS: &'static str;
}

/// Marker for the two-dimensional engine.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct D2;
/// Marker for the three-dimensional engine.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct D3;

impl Dim for D3 {
    const N: usize = 3;
    type V = Vec3;
    type A = Vec3;
    type R = Quat;
    type Shape = crate::shape::Shape3;
    const NAME: &'static str = "3D";
    const DOF_LETTERS: &'static str = "xyzXYZ";

    #[inline]
    fn cross(r: &Vec3, f: &Vec3) -> Vec3 {
        r.cross(f)
    }
    #[inline]
    fn ang_cross(w: &Vec3, r: &Vec3) -> Vec3 {
        w.cross(r)
    }
    fn identity() -> Quat {
        Quat::identity()
    }
    #[inline]
    fn rotate(q: &Quat, v: &Vec3) -> Vec3 {
        q * v
    }
    #[inline]
    fn inv_rotate(q: &Quat, v: &Vec3) -> Vec3 {
        q.inverse_transform_vector(v)
    }
    #[inline]
    fn rotate_ang(q: &Quat, a: &Vec3) -> Vec3 {
        q * a
    }
    #[inline]
    fn inv_rotate_ang(q: &Quat, a: &Vec3) -> Vec3 {
        q.inverse_transform_vector(a)
    }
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
    fn renormalize(q: &mut Quat) {
        q.renormalize();
    }
    fn rot_is_finite(q: &Quat) -> bool {
        q.coords.iter().all(|x| x.is_finite())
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
    fn rot_to_vec(q: &Quat) -> Vec<Real> {
        vec![q.w, q.i, q.j, q.k]
    }
    #[inline]
    fn rot_to_arr(q: &Quat) -> [Real; 4] {
        [q.w, q.i, q.j, q.k]
    }
    #[inline]
    fn rot_chord(q: &Quat, r: &[Real; 4]) -> Real {
        // Vector part of conj(r) q: w_r v_q - w_q v_r - v_r × v_q; its norm is sin(θ/2).
        let (wr, vr) = (r[0], Vec3::new(r[1], r[2], r[3]));
        let vq = Vec3::new(q.i, q.j, q.k);
        2.0 * (vq * wr - vr * q.w - vr.cross(&vq)).norm()
    }
    fn rot_from_vec(v: &[Real]) -> Quat {
        Quat::from_quaternion(nalgebra::Quaternion::new(v[0], v[1], v[2], v[3]))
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

impl Dim for D2 {
    const N: usize = 2;
    type V = Vec2;
    type A = Real;
    type R = UnitComplex<Real>;
    type Shape = crate::shape::Shape2;
    const NAME: &'static str = "2D";
    const DOF_LETTERS: &'static str = "xyZ";

    #[inline]
    fn cross(r: &Vec2, f: &Vec2) -> Real {
        r.x * f.y - r.y * f.x
    }
    #[inline]
    fn ang_cross(w: &Real, r: &Vec2) -> Vec2 {
        Vec2::new(-w * r.y, w * r.x)
    }
    fn identity() -> UnitComplex<Real> {
        UnitComplex::identity()
    }
    #[inline]
    fn rotate(q: &UnitComplex<Real>, v: &Vec2) -> Vec2 {
        q * v
    }
    #[inline]
    fn inv_rotate(q: &UnitComplex<Real>, v: &Vec2) -> Vec2 {
        q.inverse_transform_vector(v)
    }
    fn rotate_ang(_q: &UnitComplex<Real>, a: &Real) -> Real {
        *a
    }
    fn inv_rotate_ang(_q: &UnitComplex<Real>, a: &Real) -> Real {
        *a
    }
    fn integrate_rotation(q: &UnitComplex<Real>, w: &Real, dt: Real) -> UnitComplex<Real> {
        UnitComplex::new(w * dt) * q
    }
    fn renormalize(q: &mut UnitComplex<Real>) {
        q.renormalize();
    }
    fn rot_is_finite(q: &UnitComplex<Real>) -> bool {
        q.re.is_finite() && q.im.is_finite()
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
    fn rot_to_vec(q: &UnitComplex<Real>) -> Vec<Real> {
        vec![q.angle()]
    }
    #[inline]
    fn rot_to_arr(q: &UnitComplex<Real>) -> [Real; 4] {
        [q.re, q.im, 0.0, 0.0]
    }
    #[inline]
    fn rot_chord(q: &UnitComplex<Real>, r: &[Real; 4]) -> Real {
        (q.re - r[0]).hypot(q.im - r[1])
    }
    fn rot_from_vec(v: &[Real]) -> UnitComplex<Real> {
        UnitComplex::new(v[0])
    }
}

/// Signum with sign(0) = 0, as used by the local damping of Eq. (2a).
#[inline]
pub fn sign0(x: Real) -> Real {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

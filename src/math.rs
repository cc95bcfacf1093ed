//! Scalars, vectors and the dimension trait that lets one source serve 2D and 3D.
//!
//! The engine is generic over a marker type implementing [`Dim`] ([`D2`] or [`D3`]). The trait
//! supplies the vector type (`V`), the type of angular quantities (`A`: a scalar in 2D, a
//! vector in 3D — angular velocity, torque, principal inertia) and the rotation type (`R`:
//! `UnitComplex` / `UnitQuaternion`), plus the few algebraic operations whose form depends on the
//! dimension (cross products, rotations). The motion-specific operations (rotation integration,
//! transport of contact-frame quantities) are in [`crate::kinematics`]; the shapes of a dimension
//! in [`crate::space`].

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
        for (i, x) in s.iter().enumerate().take(Self::LEN) {
            r.set(i, *x);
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
    /// Renormalise (against round-off drift).
    fn renormalize(q: &mut Self::R);
    /// Are all components of the rotation finite?
    fn rot_is_finite(q: &Self::R) -> bool;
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
    fn renormalize(q: &mut Quat) {
        q.renormalize();
    }
    fn rot_is_finite(q: &Quat) -> bool {
        q.coords.iter().all(|x| x.is_finite())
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

impl Dim for D2 {
    const N: usize = 2;
    type V = Vec2;
    type A = Real;
    type R = UnitComplex<Real>;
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
    fn renormalize(q: &mut UnitComplex<Real>) {
        q.renormalize();
    }
    fn rot_is_finite(q: &UnitComplex<Real>) -> bool {
        q.re.is_finite() && q.im.is_finite()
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

//! Mass properties shared by the superquadric shapes: the Gamma and Beta functions, the closed-form
//! moment integrals of the unit superellipsoid octant, the assembly of volume, mass centre and
//! inertia tensor of an eight-octant shape (superellipsoid, Eq. 6, and poly-superellipsoid, Eqs. 7–8
//! of the SudoDEM paper) and the principal-axes decomposition that places a body's state at its
//! mass centre with principal axes.
//!
//! All quantities are for density 1 (mass = volume); multiply by the density for a material.
//!
//! ## Octant integrals
//! In the first octant the unit superellipsoid of Eq. (6) is `R(u,v)^q + w^q <= 1` with
//! `R = (u^p + v^p)^(1/p)`, `p = 2/eps1`, `q = 2/eps2` (because `eps1/eps2 = q/p`). Its cross
//! section at height `w` is the `p`-norm disk of radius `rho(w) = (1 - w^q)^(1/q)`. The Dirichlet
//! integral `∫_{u,v>=0, u^p+v^p<=1} u^a v^b = Γ((a+1)/p) Γ((b+1)/p) / (p² Γ(1 + (a+b+2)/p))`
//! (Dirichlet 1839; see e.g. Jaklič, Leonardis & Solina, *Segmentation and Recovery of
//! Superquadrics*, 2000, ch. 2) scaled by `rho^(a+b+2)` and integrated over `w` gives
//!
//! `I(a,b,c) = ∫_octant u^a v^b w^c dV
//!           = Γ((a+1)/p) Γ((b+1)/p) / (p² Γ(1+(a+b+2)/p)) · (1/q) B((c+1)/q, (a+b+2)/q + 1)`.
//!
//! An octant with signs `s = (sx, sy, sz)` and half-lengths `(a, b, c)` is the image of the unit
//! octant under `x = (sx a u, sy b v, sz c w)`, so its moments are the unit ones times
//! `abc · (sx a)^i (sy b)^j (sz c)^k`; summing the eight octants factorises per axis.

use crate::math::{Quat, Real, Vec3};
use nalgebra::{Matrix3, Rotation3, SymmetricEigen};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Lanczos coefficients for `g = 7`, `n = 9` (Godfrey's set, as tabulated e.g. in Press et al.,
/// *Numerical Recipes*, 3rd ed., §6.1, and in the Wikipedia article "Lanczos approximation").
const LANCZOS_G: Real = 7.0;
#[allow(clippy::excessive_precision)] // the published digits
const LANCZOS_P: [Real; 9] = [
    0.999_999_999_999_809_93,
    676.520_368_121_885_1,
    -1_259.139_216_722_402_8,
    771.323_428_777_653_13,
    -176.615_029_162_140_59,
    12.507_343_278_686_905,
    -0.138_571_095_265_720_12,
    9.984_369_578_019_571_6e-6,
    1.505_632_735_149_311_6e-7,
];

/// The Gamma function Γ(x) for real `x` (not a non-positive integer), by the Lanczos approximation
/// (C. Lanczos, "A precision approximation of the gamma function", *SIAM J. Numer. Anal. B* 1
/// (1964) 86–96) with `g = 7`, nine coefficients, and the reflection formula
/// `Γ(x) Γ(1-x) = π / sin(πx)` for `x < 1/2`. Relative accuracy about 1e-15 for the arguments the
/// superquadric moments need (0.05 … 6).
pub fn gamma(x: Real) -> Real {
    if x < 0.5 {
        PI / ((PI * x).sin() * gamma(1.0 - x))
    } else {
        let x = x - 1.0;
        let mut a = LANCZOS_P[0];
        for (i, &c) in LANCZOS_P.iter().enumerate().skip(1) {
            a += c / (x + i as Real);
        }
        let t = x + LANCZOS_G + 0.5;
        (2.0 * PI).sqrt() * t.powf(x + 0.5) * (-t).exp() * a
    }
}

/// The Beta function `B(a, b) = Γ(a) Γ(b) / Γ(a + b)` for `a, b > 0` (moderate arguments; it uses
/// [`gamma`] directly, which is exact enough and does not overflow below ~170).
pub fn beta(a: Real, b: Real) -> Real {
    gamma(a) * gamma(b) / gamma(a + b)
}

/// Moments of the first octant (`u, v, w >= 0`) of the unit superellipsoid of Eq. (6) with
/// `rx = ry = rz = 1`: `I(a,b,c) = ∫ u^a v^b w^c dV` for total degree ≤ 2 (closed form above).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct OctantMoments {
    /// Volume `I(0,0,0)` of the octant.
    pub volume: Real,
    /// First moments `[I(1,0,0), I(0,1,0), I(0,0,1)]`.
    pub first: [Real; 3],
    /// Second moments `m[i][j] = ∫ u_i u_j dV` (symmetric).
    pub second: [[Real; 3]; 3],
}

impl OctantMoments {
    /// The unit-octant moments for squareness `eps1`, `eps2` of Eq. (6) (via Beta functions).
    pub fn new(eps1: Real, eps2: Real) -> Self {
        let p = 2.0 / eps1;
        let q = 2.0 / eps2;
        let i = |a: Real, b: Real, c: Real| -> Real {
            let d2 = gamma((a + 1.0) / p) * gamma((b + 1.0) / p) / (p * p * gamma(1.0 + (a + b + 2.0) / p));
            d2 * beta((c + 1.0) / q, (a + b + 2.0) / q + 1.0) / q
        };
        let v = i(0.0, 0.0, 0.0);
        let fx = i(1.0, 0.0, 0.0);
        let fz = i(0.0, 0.0, 1.0);
        let sxx = i(2.0, 0.0, 0.0);
        let szz = i(0.0, 0.0, 2.0);
        let sxy = i(1.0, 1.0, 0.0);
        let sxz = i(1.0, 0.0, 1.0);
        // u and v play symmetric roles (same exponent p), so I(0,1,0) = I(1,0,0), etc.
        OctantMoments { volume: v, first: [fx, fx, fz], second: [[sxx, sxy, sxz], [sxy, sxx, sxz], [sxz, sxz, szz]] }
    }
}

/// Volume, mass centre, inertia tensor and principal frame of a shape of density 1, expressed in the
/// shape's own geometric frame (the frame of Eqs. 6–8, origin at the geometric centre).
///
/// The principal frame has its origin at the mass centre and its axes along the principal axes of
/// inertia; `rotation` maps principal-frame coordinates `y` to shape-frame coordinates:
/// `x = centre + rotation * y`. A body whose state (position `P`, orientation `Q`) sits at the mass
/// centre with principal axes places its shape frame at [`MassProperties::shape_pose`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MassProperties {
    /// Volume (= mass at density 1).
    pub volume: Real,
    /// Mass centre in the shape frame (zero for shapes symmetric about their centre).
    pub centre: Vec3,
    /// Inertia tensor about the mass centre, shape-frame axes, density 1.
    pub inertia: Matrix3<Real>,
    /// Principal moments of inertia (density 1), the eigenvalues of `inertia`.
    pub principal_moments: Vec3,
    /// Rotation from the principal frame to the shape frame: `inertia = R diag(moments) Rᵀ`.
    pub rotation: Quat,
}

impl MassProperties {
    /// Mass properties of an eight-octant superquadric: the octant with signs `(sx, sy, sz)` has the
    /// half-lengths `plus[i]` where the sign is `+` and `minus[i]` where it is `-` (Eqs. 7–8; a
    /// superellipsoid, Eq. 6, has `plus == minus`). Closed form from the unit-octant moments of
    /// [`OctantMoments`] with the per-octant scaling (module docs).
    pub fn from_octants(plus: &Vec3, minus: &Vec3, eps1: Real, eps2: Real) -> Self {
        let m = OctantMoments::new(eps1, eps2);
        // Per-axis sums over the two signs: s0 = Σ r, s1 = Σ s r², s2 = Σ r³.
        let s0 = |i: usize| plus[i] + minus[i];
        let s1 = |i: usize| plus[i] * plus[i] - minus[i] * minus[i];
        let s2 = |i: usize| plus[i].powi(3) + minus[i].powi(3);
        let volume = s0(0) * s0(1) * s0(2) * m.volume;
        let mut first = Vec3::zeros();
        for i in 0..3 {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            first[i] = s1(i) * s0(j) * s0(k) * m.first[i];
        }
        let mut second = Matrix3::zeros();
        for i in 0..3 {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            second[(i, i)] = s2(i) * s0(j) * s0(k) * m.second[i][i];
            // ∫ x_i x_j over an octant is (s_i r_i²)(s_j r_j²) r_k I_ij: s1 on axes i, j and s0 on k.
            let off = s1(i) * s1(j) * s0(k) * m.second[i][j];
            second[(i, j)] = off;
            second[(j, i)] = off;
        }
        let centre = first / volume;
        // Central second moments M = ∫ (x-c)(x-c)ᵀ dV and the inertia tensor tr(M) I - M.
        let central = second - centre * centre.transpose() * volume;
        let inertia = Matrix3::identity() * central.trace() - central;
        let inertia = (inertia + inertia.transpose()) * 0.5;
        let (principal_moments, rotation) = principal_axes(&inertia);
        MassProperties { volume, centre, inertia, principal_moments, rotation }
    }

    /// Mass properties of a shape whose frame is already its principal frame (mass centre at the
    /// origin, principal axes along the frame axes) with the given volume and principal moments.
    pub fn principal(volume: Real, principal_moments: Vec3) -> Self {
        MassProperties {
            volume,
            centre: Vec3::zeros(),
            inertia: Matrix3::from_diagonal(&principal_moments),
            principal_moments,
            rotation: Quat::identity(),
        }
    }

    /// Mass for the given density.
    pub fn mass(&self, density: Real) -> Real {
        self.volume * density
    }

    /// Pose of the shape frame in the world for a body whose state (mass centre `body_pos`, principal
    /// axes `body_ori`) is given: returns `(shape_pos, shape_ori)` with
    /// `world = shape_pos + shape_ori * x_shape`. It is `shape_ori = body_ori * rotation⁻¹`,
    /// `shape_pos = body_pos - shape_ori * centre`.
    pub fn shape_pose(&self, body_pos: &Vec3, body_ori: &Quat) -> (Vec3, Quat) {
        let ori = body_ori * self.rotation.inverse();
        (body_pos - ori * self.centre, ori)
    }

    /// Inverse of [`MassProperties::shape_pose`]: the body state (mass centre, principal axes) of a
    /// shape whose geometric frame is placed at `shape_pos`, `shape_ori`.
    pub fn body_pose(&self, shape_pos: &Vec3, shape_ori: &Quat) -> (Vec3, Quat) {
        (shape_pos + shape_ori * self.centre, shape_ori * self.rotation)
    }
}

/// Principal moments and axes of a symmetric inertia tensor: returns `(moments, R)` with
/// `inertia = R diag(moments) Rᵀ`, `R` a proper rotation (principal frame → tensor's frame).
///
/// A diagonal tensor (off-diagonal terms below 1e-15 of the largest entry) gives `R = identity`.
/// Otherwise the eigenvectors (nalgebra's symmetric QR eigen-solver) are ordered and signed so
/// that `R` is the proper rotation closest to the identity (largest trace), which keeps the
/// principal frame aligned with the shape axes when the asymmetry is small and makes the result
/// deterministic.
pub fn principal_axes(inertia: &Matrix3<Real>) -> (Vec3, Quat) {
    let scale = inertia.amax();
    let off = inertia[(0, 1)].abs().max(inertia[(0, 2)].abs()).max(inertia[(1, 2)].abs());
    if scale == 0.0 || off <= 1e-15 * scale {
        return (inertia.diagonal(), Quat::identity());
    }
    let eig = SymmetricEigen::new(*inertia);
    const PERMS: [[usize; 3]; 6] = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];
    let mut best: Option<(Real, Matrix3<Real>, Vec3)> = None;
    for perm in PERMS {
        let mut r = Matrix3::zeros();
        let mut mom = Vec3::zeros();
        for (col, &src) in perm.iter().enumerate() {
            let mut v = eig.eigenvectors.column(src).into_owned();
            if v[col] < 0.0 {
                v = -v;
            }
            r.set_column(col, &v);
            mom[col] = eig.eigenvalues[src];
        }
        if r.determinant() < 0.0 {
            // Flip the column least aligned with its axis to make the rotation proper.
            let worst = (0..3).min_by(|&a, &b| r[(a, a)].abs().total_cmp(&r[(b, b)].abs())).unwrap_or(0);
            let c = -r.column(worst).into_owned();
            r.set_column(worst, &c);
        }
        let tr = r.trace();
        if best.as_ref().is_none_or(|b| tr > b.0) {
            best = Some((tr, r, mom));
        }
    }
    let (_, r, mom) = best.expect("six permutations");
    let rot = Rotation3::from_matrix_unchecked(r);
    (mom, Quat::from_rotation_matrix(&rot))
}

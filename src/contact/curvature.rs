//! Relative curvatures of two surfaces at a contact (Johnson, *Contact Mechanics*, §4.1): the gap
//! between them near the contact point is `h = A x² + B y²`, where `2A ≤ 2B` are the eigenvalues
//! of the sum of the two surfaces' curvature tensors in the tangent plane. The elliptical Hertz
//! law ([`crate::law::hertz`]) takes `(A, B)`.
//!
//! Per shape at the contact point:
//! - sphere / disk: `1/R` in every direction; wall and facet: 0 (flat);
//! - superellipsoid and poly-superellipsoid: the principal curvatures and directions of the
//!   surface ([`crate::shape::Superellipsoid::curvatures`]), each radius of curvature clamped to
//!   `[r_eq/CLAMP, CLAMP·r_eq]` (`r_eq` the radius of the sphere of equal volume): a crest of
//!   `ε > 1` (infinite curvature) contacts like a rounded edge of radius `r_eq/CLAMP`, a flat
//!   face of small `ε` (zero curvature) like a sphere of radius `CLAMP·r_eq`; the clamp is
//!   continuous, so the stiffness never jumps nor becomes infinite or NaN;
//! - GJK particles and capsules: the rounded margin, `1/r` in every direction with `r` the
//!   radius swept over the kernel ([`crate::shape::SupportMap::sweep_radius`]): edges and vertices
//!   of the kernel contact as spheres of the margin radius (a flat kernel face does the same:
//!   the model does not see the face's extent).

use super::support::Pose;
use crate::math::{Real, Vec3};
use crate::shape::{Shape3, ShapeGeometry};

/// Ratio bounding the radius of curvature of a superquadric surface in units of its equivalent
/// radius (see the module documentation).
pub const CLAMP: Real = 100.0;

/// Curvature of one surface at the contact point: isotropic, or two principal curvatures with
/// their (world) directions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SurfaceCurvature {
    /// The same curvature in every direction.
    Isotropic(Real),
    /// Principal curvatures `k1 ≤ k2` with directions `d1`, `d2`.
    Principal {
        /// Smaller curvature.
        k1: Real,
        /// Its direction.
        d1: Vec3,
        /// Larger curvature.
        k2: Real,
        /// Its direction.
        d2: Vec3,
    },
}

/// The curvature of `shape` (frame at `pose`, mass centre `pos`) at the world point `p` of its
/// surface.
pub fn surface_curvature(shape: &Shape3, pose: &Pose, p: &Vec3) -> SurfaceCurvature {
    let principal = |pc: crate::shape::PrincipalCurvatures, r_eq: Real| {
        let (lo, hi) = (1.0 / (CLAMP * r_eq), CLAMP / r_eq);
        let c = |k: Real| if k.is_nan() { lo } else { k.clamp(lo, hi) };
        SurfaceCurvature::Principal {
            k1: c(pc.min),
            d1: pose.rot * pc.dir_min,
            k2: c(pc.max),
            d2: pose.rot * pc.dir_max,
        }
    };
    let local = || pose.rot.transpose() * (p - pose.origin);
    match shape {
        Shape3::Sphere(s) => SurfaceCurvature::Isotropic(1.0 / s.radius),
        Shape3::Wall(_) | Shape3::Facet(_) | Shape3::Clump(_) | Shape3::TriElement(_) => {
            SurfaceCurvature::Isotropic(0.0)
        }
        Shape3::Superellipsoid(s) => principal(s.curvatures(&local()), shape.equivalent_radius().unwrap_or(1.0)),
        Shape3::PolySuperellipsoid(s) => principal(s.curvatures(&local()), shape.equivalent_radius().unwrap_or(1.0)),
        Shape3::GjkParticle(_) | Shape3::Capsule(_) => {
            let r = shape.sweep_radius();
            let r = if r > 0.0 { r } else { shape.equivalent_radius().unwrap_or(1.0) };
            SurfaceCurvature::Isotropic(1.0 / r)
        }
    }
}

/// Whether the curvature of a shape depends on where it is touched (superquadric surfaces), so
/// that the Hertz coefficients must follow the contact point.
pub fn varies(shape: &Shape3) -> bool {
    matches!(shape, Shape3::Superellipsoid(_) | Shape3::PolySuperellipsoid(_))
}

/// The relative curvatures `(A, B)`, `A ≤ B`, of two surfaces touching with unit normal `n`.
pub fn relative_curvatures(c1: &SurfaceCurvature, c2: &SurfaceCurvature, n: &Vec3) -> (Real, Real) {
    // Curvature tensor sum in a tangent basis (t1, t2).
    let t1 = if n.x.abs() < 0.9 { Vec3::x() } else { Vec3::y() };
    let t1 = (t1 - n * n.dot(&t1)).normalize();
    let t2 = n.cross(&t1);
    let (mut iso, mut a, mut b, mut d) = (0.0, 0.0, 0.0, 0.0);
    for c in [c1, c2] {
        match *c {
            SurfaceCurvature::Isotropic(k) => iso += k,
            SurfaceCurvature::Principal { k1, d1, k2, d2 } => {
                for (k, dir) in [(k1, d1), (k2, d2)] {
                    let (u, v) = (dir.dot(&t1), dir.dot(&t2));
                    // Project, renormalise: the direction is tangent to the body's own surface,
                    // whose normal is within the narrow phase's tolerance of n.
                    let l2 = u * u + v * v;
                    if l2 > 0.0 {
                        a += k * u * u / l2;
                        b += k * u * v / l2;
                        d += k * v * v / l2;
                    }
                }
            }
        }
    }
    let half = 0.5 * (a - d);
    let rad = half.hypot(b);
    let mean = 0.5 * (a + d);
    let (lo, hi) = (iso + mean - rad, iso + mean + rad);
    (0.5 * lo.max(0.0), 0.5 * hi.max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn johnson_formula_for_crossed_cylinders_and_spheres() {
        let n = Vec3::z();
        // Two spheres: A = B = (1/R1 + 1/R2)/2.
        let (a, b) = relative_curvatures(&SurfaceCurvature::Isotropic(2.0), &SurfaceCurvature::Isotropic(0.5), &n);
        assert!((a - 1.25).abs() < 1e-15 && (b - 1.25).abs() < 1e-15);
        // Two cylinders of radius R crossed at angle φ: A + B = 1/R, B − A = cos φ / R (Johnson
        // Eq. 4.3 with κ' = 1/R, κ'' = 0 for each body).
        let r = 0.2;
        for phi in [0.0_f64, 0.3, 1.0, std::f64::consts::FRAC_PI_2] {
            let c1 = SurfaceCurvature::Principal { k1: 0.0, d1: Vec3::y(), k2: 1.0 / r, d2: Vec3::x() };
            let d = Vec3::new(phi.cos(), phi.sin(), 0.0);
            let c2 = SurfaceCurvature::Principal { k1: 0.0, d1: n.cross(&d), k2: 1.0 / r, d2: d };
            let (a, b) = relative_curvatures(&c1, &c2, &n);
            assert!((a + b - 1.0 / r).abs() < 1e-12, "sum at φ = {phi}");
            assert!((b - a - phi.cos().abs() / r).abs() < 1e-12, "difference at φ = {phi}: {a} {b}");
        }
    }
}

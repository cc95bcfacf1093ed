//! The 2D superellipse and poly-superellipse (paper Eqs. 10–11):
//! `|x/rx|^(2/ε) + |y/ry|^(2/ε) = 1`, with half-lengths `rx±`, `ry±` per half-axis for the
//! poly-superellipse (`rx+` for `x > 0`, `rx-` for `x < 0`, likewise y).
//!
//! The shape is the section `z = 0` of the 3D poly-superellipsoid with `ε1 = ε` (Eq. 7): on that
//! plane Eq. (7) reduces to Eq. (11), and by the mirror symmetry `z → −z` the support point of an
//! in-plane direction lies on it. So the support map is the 3D one ([`super::superellipsoid`])
//! restricted to the plane: one source for both dimensions.
//!
//! Mass properties in closed form (per quadrant, by Dirichlet's integral): for the quadrant with
//! half-lengths `a`, `b` and `p = 2/ε`,
//! `∫∫ x^j y^k dA = a^(j+1) b^(k+1) Γ((j+1)/p) Γ((k+1)/p) / (p² Γ(1 + (j+k+2)/p))`,
//! signed by the quadrant for odd powers; area `4 rx ry Γ(1+ε/2)²/Γ(1+ε)` for the symmetric
//! shape. The mass centre (not the geometric centre for a poly shape) and the polar second moment
//! about it follow. A 2D body's inertia is a scalar, so its frame is the shape frame (no principal
//! axes to find): the body sits at the mass centre with the shape's orientation.

use super::mass::gamma;
use super::superellipsoid::{check_eps, Octants};
use crate::bounding_volume::Aabb;
use crate::error::{check_positive, SimError};
use crate::math::{Real, Vec2, Vec3, D2};
use crate::shape::{ContactClass, ShapeGeometry, ShapeKind};
use nalgebra::UnitComplex;
use serde::{Deserialize, Serialize};

/// A 2D superellipse or poly-superellipse (Eqs. 10–11).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Superellipse {
    /// Half-lengths on the positive side, `(rx+, ry+)`.
    plus: Vec2,
    /// Half-lengths on the negative side, `(rx-, ry-)` (equal to `plus` for a superellipse).
    minus: Vec2,
    /// Squareness ε.
    eps: Real,
    /// Area.
    area: Real,
    /// Mass centre in the shape frame.
    centroid: Vec2,
    /// Polar second moment ∫ r² dA about the mass centre.
    polar: Real,
    /// Radius of the circle about the mass centre enclosing the shape.
    bound: Real,
    /// Display colour.
    pub color: [Real; 3],
}

impl Superellipse {
    /// The superellipse of half-lengths `rx`, `ry` (> 0) and squareness `eps` ∈ [0.1, 1.9].
    pub fn new(rx: Real, ry: Real, eps: Real) -> Result<Self, SimError> {
        check_positive("rx", rx)?;
        check_positive("ry", ry)?;
        Self::poly([rx, rx, ry, ry], eps)
    }
    /// The poly-superellipse of half-lengths `[rx+, rx-, ry+, ry-]` (each > 0) and squareness
    /// `eps` ∈ [0.1, 1.9].
    pub fn poly(rxy: [Real; 4], eps: Real) -> Result<Self, SimError> {
        for (name, r) in ["rx+", "rx-", "ry+", "ry-"].iter().zip(rxy) {
            check_positive(name, r)?;
        }
        check_eps("eps", eps)?;
        let (plus, minus) = (Vec2::new(rxy[0], rxy[2]), Vec2::new(rxy[1], rxy[3]));
        let p = 2.0 / eps;
        let g =
            |j: Real, k: Real| gamma((j + 1.0) / p) * gamma((k + 1.0) / p) / (p * p * gamma(1.0 + (j + k + 2.0) / p));
        let (g00, g10, g01, g20, g02) = (g(0.0, 0.0), g(1.0, 0.0), g(0.0, 1.0), g(2.0, 0.0), g(0.0, 2.0));
        let (mut area, mut mx, mut my, mut ixx, mut iyy) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (a, sx) in [(plus.x, 1.0), (minus.x, -1.0)] {
            for (b, sy) in [(plus.y, 1.0), (minus.y, -1.0)] {
                area += a * b * g00;
                mx += sx * a * a * b * g10;
                my += sy * a * b * b * g01;
                ixx += a * a * a * b * g20;
                iyy += a * b * b * b * g02;
            }
        }
        let centroid = Vec2::new(mx / area, my / area);
        let polar = ixx + iyy - area * centroid.norm_squared();
        let mut s = Superellipse { plus, minus, eps, area, centroid, polar, bound: 0.0, color: [0.8, 0.8, 0.8] };
        // The farthest boundary point from the mass centre: the superellipse lies in its
        // bounding box, whose farthest corner bounds it (tight for eps -> 0, safe otherwise).
        let c = centroid;
        let dx = (plus.x - c.x).abs().max((minus.x + c.x).abs());
        let dy = (plus.y - c.y).abs().max((minus.y + c.y).abs());
        s.bound = s.farthest_from_centroid().min(dx.hypot(dy));
        Ok(s)
    }
    /// Half-lengths `[rx+, rx-, ry+, ry-]`.
    pub fn rxy(&self) -> [Real; 4] {
        [self.plus.x, self.minus.x, self.plus.y, self.minus.y]
    }
    /// Whether the four half-lengths are two pairs (a superellipse, not a poly one).
    pub fn is_symmetric(&self) -> bool {
        self.plus == self.minus
    }
    /// Squareness ε.
    pub fn eps(&self) -> Real {
        self.eps
    }
    /// Area.
    pub fn area(&self) -> Real {
        self.area
    }
    /// Mass centre in the shape frame.
    pub fn centroid(&self) -> Vec2 {
        self.centroid
    }
    /// Polar second moment ∫ r² dA about the mass centre (density 1, unit thickness).
    pub fn polar_moment(&self) -> Real {
        self.polar
    }
    /// The shape scaled by `k` (finite, > 0, named `multiplier`).
    pub fn scaled(&self, k: Real) -> Result<Self, SimError> {
        check_positive("multiplier", k)?;
        let r = self.rxy();
        let mut s = Self::poly([r[0] * k, r[1] * k, r[2] * k, r[3] * k], self.eps)?;
        s.color = self.color;
        Ok(s)
    }
    /// Support point along `n` (any non-zero length) in the shape frame: the boundary point
    /// maximising `n·x` (the 3D support of Eq. 37 on the plane z = 0).
    #[inline]
    pub fn support(&self, n: &Vec2) -> Vec2 {
        let oct = Octants::new(self.eps, 1.0);
        let p3 = Vec3::new(self.plus.x, self.plus.y, 1.0);
        let m3 = Vec3::new(self.minus.x, self.minus.y, 1.0);
        let s = oct.support(&p3, &m3, &Vec3::new(n.x, n.y, 0.0));
        Vec2::new(s.x, s.y)
    }
    /// Curvature of the boundary at the shape-frame point `x` (on the boundary): the principal
    /// curvature of the 3D section surface along its in-plane direction (the plane z = 0 is a normal
    /// section, so the two agree). `INFINITY` at the crests of ε > 1 (see
    /// [`crate::shape::PrincipalCurvatures`]).
    pub fn curvature(&self, x: &Vec2) -> Real {
        let oct = Octants::new(self.eps, 1.0);
        let p3 = Vec3::new(self.plus.x, self.plus.y, 1.0);
        let m3 = Vec3::new(self.minus.x, self.minus.y, 1.0);
        let pc = oct.curvatures(&p3, &m3, &Vec3::new(x.x, x.y, 0.0));
        if pc.dir_min.z.abs() <= pc.dir_max.z.abs() {
            pc.min
        } else {
            pc.max
        }
    }
    /// The world support point of the shape whose frame is at `origin`, turned by `rot`.
    #[inline]
    pub fn world_support(&self, origin: &Vec2, rot: &UnitComplex<Real>, n: &Vec2) -> Vec2 {
        origin + rot * self.support(&(rot.inverse() * n))
    }
    /// World placement of the shape frame of a body at `pos` (mass centre) with orientation `ori`.
    #[inline]
    pub fn shape_origin(&self, pos: &Vec2, ori: &UnitComplex<Real>) -> Vec2 {
        pos - ori * self.centroid
    }
    /// Largest distance from the mass centre to the boundary (dense sampling of the support
    /// function refined locally; used for the bounding circle, enlarged by 1e-9 relative).
    fn farthest_from_centroid(&self) -> Real {
        let n = 720;
        let f = |t: Real| (self.support(&Vec2::new(t.cos(), t.sin())) - self.centroid).norm();
        let mut best = (0.0, 0.0);
        for i in 0..n {
            let t = i as Real * std::f64::consts::TAU / n as Real;
            let d = f(t);
            if d > best.1 {
                best = (t, d);
            }
        }
        // Golden-section refinement around the best sample.
        let h = std::f64::consts::TAU / n as Real;
        let (mut a, mut b) = (best.0 - h, best.0 + h);
        let gr = 0.5 * (5.0_f64.sqrt() - 1.0);
        for _ in 0..40 {
            let (c, d) = (b - gr * (b - a), a + gr * (b - a));
            if f(c) > f(d) {
                b = d;
            } else {
                a = c;
            }
        }
        f(0.5 * (a + b)).max(best.1) * (1.0 + 1e-9)
    }
}

impl ShapeGeometry<D2> for Superellipse {
    fn kind(&self) -> ShapeKind {
        ShapeKind::Superellipse
    }
    fn contact_class(&self) -> ContactClass {
        ContactClass::Smooth
    }
    /// The exact box of the rotated shape: the world support points along ±x, ±y.
    fn aabb(&self, pos: &Vec2, ori: &UnitComplex<Real>) -> Aabb<D2> {
        let o = self.shape_origin(pos, ori);
        let s = |n: Vec2| self.world_support(&o, ori, &n);
        Aabb {
            min: Vec2::new(s(Vec2::new(-1.0, 0.0)).x, s(Vec2::new(0.0, -1.0)).y),
            max: Vec2::new(s(Vec2::new(1.0, 0.0)).x, s(Vec2::new(0.0, 1.0)).y),
        }
    }
    fn bounding_radius(&self) -> Option<Real> {
        Some(self.bound)
    }
    /// Radius of the disk of equal area.
    fn equivalent_radius(&self) -> Option<Real> {
        Some((self.area / std::f64::consts::PI).sqrt())
    }
    fn smallest_half_length(&self) -> Real {
        self.plus.min().min(self.minus.min())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ellipse_and_circle_limits() {
        let e = Superellipse::new(0.3, 0.2, 1.0).unwrap();
        let pi = std::f64::consts::PI;
        assert!((e.area() - pi * 0.3 * 0.2).abs() < 1e-14);
        assert!((e.polar_moment() - pi * 0.3 * 0.2 * (0.09 + 0.04) / 4.0).abs() < 1e-15);
        assert!(e.centroid().norm() < 1e-16);
        assert!((e.bounding_radius().unwrap() - 0.3).abs() < 1e-8);
        // A square-ish superellipse tends to the rectangle.
        let sq = Superellipse::new(0.3, 0.2, 0.1).unwrap();
        assert!((sq.area() - 4.0 * 0.3 * 0.2).abs() < 0.02 * 0.24);
        // Support of an ellipse: x = R² n / |R n|.
        let n = Vec2::new(0.6, 0.8);
        let s = e.support(&n);
        let rn = Vec2::new(0.3 * 0.6, 0.2 * 0.8);
        let want = Vec2::new(0.09 * 0.6, 0.04 * 0.8) / rn.norm();
        assert!((s - want).norm() < 1e-14);
        assert!(Superellipse::new(0.3, 0.2, 2.5).is_err() && Superellipse::new(-0.3, 0.2, 1.0).is_err());
    }
}

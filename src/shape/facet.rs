//! Triangular facet (SudoDEM's `Facet`, built by `utils.facet`): a fixed, two-sided triangle used
//! as a boundary. Its vertices are stored relative to the body's position (the triangle's
//! centroid) in the body frame.

use crate::bounding_volume::Aabb;
use crate::error::SimError;
use crate::math::{Quat, Real, Vec3, D3};
use crate::shape::{ContactClass, Convex3, ShapeGeometry, ShapeKind, SupportMap};
use serde::{Deserialize, Serialize};

/// A triangle with vertices relative to its body's position.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Facet {
    vertices: [Vec3; 3],
    normal: Vec3,
    area: Real,
    /// Display colour.
    pub color: [Real; 3],
}

impl Facet {
    /// A facet from three world vertices: returns the facet (vertices relative to the centroid)
    /// and the centroid, where its body goes. Degenerate triangles (area below 1e-12 of the
    /// squared longest edge) are rejected.
    pub fn from_world(v: [Vec3; 3]) -> Result<(Facet, Vec3), SimError> {
        if v.iter().any(|p| !p.iter().all(|x| x.is_finite())) {
            return Err(SimError::Invalid("facet: vertices must be finite".into()));
        }
        let c = (v[0] + v[1] + v[2]) / 3.0;
        let cross = (v[1] - v[0]).cross(&(v[2] - v[0]));
        let edge = (v[1] - v[0]).norm().max((v[2] - v[1]).norm()).max((v[0] - v[2]).norm());
        let twice_area = cross.norm();
        if !(twice_area > 1e-12 * edge * edge) {
            return Err(SimError::Invalid(format!(
                "facet: vertices {:?}, {:?}, {:?} are collinear or coincident (zero area)",
                v[0].as_slice(),
                v[1].as_slice(),
                v[2].as_slice()
            )));
        }
        let facet = Facet {
            vertices: [v[0] - c, v[1] - c, v[2] - c],
            normal: cross / twice_area,
            area: 0.5 * twice_area,
            color: [0.6, 0.6, 0.6],
        };
        Ok((facet, c))
    }
    /// Vertices relative to the body position (body frame).
    pub fn vertices(&self) -> &[Vec3; 3] {
        &self.vertices
    }
    /// Unit normal `(v1 − v0) × (v2 − v0)` normalised (body frame).
    pub fn normal(&self) -> Vec3 {
        self.normal
    }
    /// Area.
    pub fn area(&self) -> Real {
        self.area
    }
    /// Support point (the vertex maximising `v·x`), body frame.
    #[inline]
    pub fn support(&self, v: &Vec3) -> Vec3 {
        let d = [v.dot(&self.vertices[0]), v.dot(&self.vertices[1]), v.dot(&self.vertices[2])];
        let i = if d[0] >= d[1] && d[0] >= d[2] {
            0
        } else if d[1] >= d[2] {
            1
        } else {
            2
        };
        self.vertices[i]
    }
    /// Radius of the ball about the body position enclosing the triangle.
    pub fn bounding_radius(&self) -> Real {
        self.vertices.iter().map(|v| v.norm()).fold(0.0, Real::max)
    }
    /// Axis-aligned box of the facet at `pos`, `ori`.
    pub fn aabb(&self, pos: &Vec3, ori: &Quat) -> Aabb<D3> {
        let mut min = Vec3::repeat(Real::INFINITY);
        let mut max = Vec3::repeat(Real::NEG_INFINITY);
        for v in &self.vertices {
            let w = pos + ori * v;
            min = min.inf(&w);
            max = max.sup(&w);
        }
        Aabb { min, max }
    }
}

impl ShapeGeometry<D3> for Facet {
    fn kind(&self) -> ShapeKind {
        ShapeKind::Facet
    }
    /// A flat kernel (the triangle) with no margin: GJK/EPA against particles.
    fn contact_class(&self) -> ContactClass {
        ContactClass::SweptKernel
    }
    fn aabb(&self, pos: &Vec3, ori: &Quat) -> Aabb<D3> {
        Facet::aabb(self, pos, ori)
    }
    /// Radius of the ball about the centroid (the body's position) enclosing the triangle.
    fn bounding_radius(&self) -> Option<Real> {
        Some(Facet::bounding_radius(self))
    }
    /// A facet has no volume: its bounding radius stands for its size (the relative Verlet
    /// distance; the rolling law takes the particle's radius for facet contacts).
    fn equivalent_radius(&self) -> Option<Real> {
        Some(Facet::bounding_radius(self))
    }
    fn smallest_half_length(&self) -> Real {
        0.0
    }
}

impl SupportMap<D3> for Facet {
    #[inline]
    fn kernel_support(&self, v: &Vec3) -> Vec3 {
        Facet::support(self, v)
    }
}

impl Convex3 for Facet {}

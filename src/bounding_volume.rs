//! Bounding volumes: the axis-aligned box every shape gives the broad phase, and the exact box of
//! a convex shape from its support function.

use crate::math::{Dim, Linear, Quat, Vec3, D3};

/// Axis-aligned bounding box (components may be infinite, as for walls).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb<D: Dim> {
    /// Lower corner.
    pub min: D::V,
    /// Upper corner.
    pub max: D::V,
}

impl<D: Dim> Aabb<D> {
    /// Bounded along every axis?
    pub fn is_finite(&self) -> bool {
        self.min.is_finite() && self.max.is_finite()
    }
}

/// Exact axis-aligned box of a convex shape given by its support function (Eq. 12), placed at
/// `pos` with orientation `ori` (`world = pos + ori * x_local`): along world axis `e_i` the extent
/// is `[-h(-d_i), h(d_i)]` with `d_i = ori⁻¹ e_i` and `h(d) = d · support(d)`.
pub fn aabb_from_support(support: impl Fn(&Vec3) -> Vec3, pos: &Vec3, ori: &Quat) -> Aabb<D3> {
    let rot = ori.to_rotation_matrix();
    let m = rot.matrix();
    let mut min = *pos;
    let mut max = *pos;
    for i in 0..3 {
        // ori⁻¹ e_i is row i of the rotation matrix.
        let d = Vec3::new(m[(i, 0)], m[(i, 1)], m[(i, 2)]);
        max[i] += d.dot(&support(&d));
        min[i] += d.dot(&support(&-d));
    }
    Aabb { min, max }
}

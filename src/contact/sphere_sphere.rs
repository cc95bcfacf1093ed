//! Sphere–sphere (and disk–disk) contact: analytic.

use super::Touch;
use crate::math::{Dim, Linear, Real};

/// Contact of balls of radii `r1`, `r2` centred at `p1`, `p2`: depth r1 + r2 − |p2 − p1|,
/// normal along the line of centres.
#[inline]
pub fn sphere_sphere<D: Dim>(r1: Real, p1: &D::V, r2: Real, p2: &D::V) -> Option<Touch<D>> {
    let d = *p2 - *p1;
    let dist2 = d.norm2();
    let rsum = r1 + r2;
    if dist2 >= rsum * rsum {
        return None;
    }
    let dist = dist2.sqrt();
    let normal = if dist > 0.0 { d * (1.0 / dist) } else { D::unit(0) };
    let depth = rsum - dist;
    let point1 = *p1 + normal * r1;
    let point2 = *p2 - normal * r2;
    Some(Touch { normal, depth, point1, point2, contact_point: *p1 + normal * (r1 - 0.5 * depth), radii: [r1, r2] })
}

//! Wall–sphere (and wall–disk) contact: the wall is body 1.

use super::Touch;
use crate::math::{Dim, Linear, Real};
use crate::shape::Wall;

/// Contact of an infinite wall (position `pw`) with a ball of radius `r` at `p`. The normal
/// points from the wall to the ball: the wall's `sense`, or for `sense = 0` the side of the
/// ball's centre.
#[inline]
pub fn wall_sphere<D: Dim>(w: &Wall, pw: &D::V, r: Real, p: &D::V) -> Option<Touch<D>> {
    let k = w.axis;
    let dx = p.get(k) - pw.get(k);
    let side = match w.sense {
        0 => {
            if dx >= 0.0 {
                1.0
            } else {
                -1.0
            }
        }
        s => s as Real,
    };
    let dist = dx * side;
    let depth = r - dist;
    if depth <= 0.0 {
        return None;
    }
    let normal = D::unit(k) * side;
    let point2 = *p - normal * r;
    let point1 = *p - normal * dist;
    Some(Touch { normal, depth, point1, point2, contact_point: (point1 + point2) * 0.5, radii: [r, r] })
}

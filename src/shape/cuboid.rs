//! Cuboid kernel of a GJK particle (Section 5.2, Eq. 33 of the SudoDEM paper).
//!
//! In its own frame (origin at the centre, axes along the edges) the cuboid is
//! `|x| <= hx, |y| <= hy, |z| <= hz` with the half-lengths `h = l/2` of Eq. (33).

use crate::error::{check_positive, SimError};
use crate::math::{Real, Vec3};
use crate::shape::mass::MassProperties;
use serde::{Deserialize, Serialize};

/// A rectangular box of half-lengths `half` (SudoDEM's `extent`), centred at its frame's origin.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cuboid {
    half: Vec3,
}

impl Cuboid {
    /// A cuboid of half-lengths `half` (each > 0).
    pub fn new(half: Vec3) -> Result<Self, SimError> {
        for (i, n) in ["extent[0]", "extent[1]", "extent[2]"].iter().enumerate() {
            check_positive(n, half[i])?;
        }
        Ok(Cuboid { half })
    }
    /// Half-lengths.
    pub fn half_lengths(&self) -> Vec3 {
        self.half
    }
    /// Support point along `v` (Eq. 33): `(sign(v1) hx, sign(v2) hy, sign(v3) hz)`. A zero
    /// component picks the positive face (any point of that face is a support point).
    #[inline]
    pub fn support(&self, v: &Vec3) -> Vec3 {
        let s = |x: Real, h: Real| if x < 0.0 { -h } else { h };
        Vec3::new(s(v.x, self.half.x), s(v.y, self.half.y), s(v.z, self.half.z))
    }
    /// Volume `8 hx hy hz`.
    pub fn volume(&self) -> Real {
        8.0 * self.half.x * self.half.y * self.half.z
    }
    /// Mass properties (density 1): principal moments `m (h_j² + h_k²)/3` about the centre,
    /// principal axes along the edges.
    pub fn mass_properties(&self) -> MassProperties {
        let v = self.volume();
        let h2 = self.half.component_mul(&self.half);
        MassProperties::principal(v, Vec3::new(h2.y + h2.z, h2.x + h2.z, h2.x + h2.y) * (v / 3.0))
    }
    /// Radius of the ball about the centre that encloses the cuboid.
    pub fn bounding_radius(&self) -> Real {
        self.half.norm()
    }
}

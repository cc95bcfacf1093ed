//! Cylinder kernel of a GJK particle (Section 5.2, Eq. 32 of the SudoDEM paper).
//!
//! In its own frame the cylinder has its axis `v_h` along `z`, its centre (= mass centre) at the
//! origin, radius `r` and height `h`: `x² + y² <= r², |z| <= h/2`.

use crate::error::{check_positive, SimError};
use crate::math::{Real, Vec3};
use crate::shape::mass::MassProperties;
use serde::{Deserialize, Serialize};

/// A circular cylinder of radius `radius` and height `height` along the local `z` axis.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cylinder {
    radius: Real,
    height: Real,
}

/// The in-plane part of the support of a disk of radius `r` in the `xy` plane along `v`: `r` times
/// the unit projection of `v` on the plane, the centre when `v` is along `z`.
#[inline]
pub(crate) fn disk_rim(v: &Vec3, r: Real) -> (Real, Real) {
    let s = v.x.hypot(v.y);
    if s > 0.0 {
        (r * v.x / s, r * v.y / s)
    } else {
        (0.0, 0.0)
    }
}

impl Cylinder {
    /// A cylinder of `radius` and `height` (each > 0).
    pub fn new(radius: Real, height: Real) -> Result<Self, SimError> {
        check_positive("radius", radius)?;
        check_positive("height", height)?;
        Ok(Cylinder { radius, height })
    }
    /// Radius.
    pub fn radius(&self) -> Real {
        self.radius
    }
    /// Height.
    pub fn height(&self) -> Real {
        self.height
    }
    /// Support point along `v` (Eq. 32 with `v_h = z`): `sign(v_z) h/2 v_h + r (v − v_z v_h)/‖v − v_z v_h‖`.
    /// Eq. (32) as printed has the factor `(v_h·v)` for the axial part; the support point of the
    /// cylinder lies on a cap, i.e. the factor is `sign(v_h·v)` (a zero `v_z` picks the top cap).
    #[inline]
    pub fn support(&self, v: &Vec3) -> Vec3 {
        let (x, y) = disk_rim(v, self.radius);
        let z = if v.z < 0.0 { -0.5 * self.height } else { 0.5 * self.height };
        Vec3::new(x, y, z)
    }
    /// Volume `π r² h`.
    pub fn volume(&self) -> Real {
        std::f64::consts::PI * self.radius * self.radius * self.height
    }
    /// Mass properties (density 1): `I_z = m r²/2`, `I_x = I_y = m (3 r² + h²)/12` about the centre.
    pub fn mass_properties(&self) -> MassProperties {
        let m = self.volume();
        let (r2, h2) = (self.radius * self.radius, self.height * self.height);
        let ix = m * (3.0 * r2 + h2) / 12.0;
        MassProperties::principal(m, Vec3::new(ix, ix, 0.5 * m * r2))
    }
    /// Radius of the ball about the centre that encloses the cylinder.
    pub fn bounding_radius(&self) -> Real {
        self.radius.hypot(0.5 * self.height)
    }
}

//! Estimates and warnings about a run: the critical time step of the explicit integration and
//! the bodies that went through a one-sided wall. The [`Scene`](crate::scene::Scene) methods
//! `critical_time_step`, `time_step_warning` and `escaped_warning` use these.

use crate::body::Body;
use crate::material::Material;
use crate::math::Real;
use crate::shape::ShapeGeometry;
use crate::space::Space;

/// `x^½` computed as `pow(x, 0.5)` of the C library, not `sqrt(x)`: the two differ in the last
/// bit for about one value in a thousand, and this is what SudoDEM's Python `utils.PWaveTimeStep`
/// computed (`x ** 0.5`), so that `O.dt = 0.5 * utils.PWaveTimeStep()` gives the same `dt`, bit
/// for bit. The exponent goes through `black_box` so that the compiler does not rewrite
/// `pow(x, 0.5)` as `sqrt(x)`.
fn pow_half(x: Real) -> Real {
    x.powf(std::hint::black_box(0.5))
}

/// The critical time step estimate of one body made of material `m`:
///
/// * for a material with explicit stiffness `Kn` (`RolFrictMat`, `SuperquadricsMat`,
///   `PolySuperellipsoidMat`, `GJKParticleMat`): `sqrt(m / Kn)`, the period scale of the body's
///   mass on a spring of the material's stiffness;
/// * for a material given by Young's modulus `E` (`FrictMat`, and the Hertz–Mindlin materials
///   `SuperquadricsMat2`, `PolySuperellipsoidMat2`, `GJKParticleMat2`, whose `Kn` the law does not
///   use): the P-wave estimate
///   `r · sqrt(ρ / E)`, the time a compression wave takes to cross the radius `r`, with `r` the
///   shape's equivalent radius ([`ShapeGeometry::equivalent_radius`]: the radius of a sphere or
///   disk; of the sphere of equal volume for a superellipsoid, poly-superellipsoid or GJK
///   particle).
///
/// `None` for a body that is not dynamic, has no mass, or has a shape without radius (a wall),
/// and for a material without stiffness (`Kn = 0` or `E = 0`).
pub fn body_critical_time_step<D: Space>(b: &Body<D>, m: &Material) -> Option<Real> {
    let massive = !b.erased && b.dynamic && b.state.mass > 0.0;
    if !massive {
        return None;
    }
    let r = b.shape.equivalent_radius()?;
    match linear_stiffness(m) {
        Some((kn, _)) => (kn > 0.0).then(|| pow_half(b.state.mass / kn)),
        None => {
            let f = m.frict();
            (f.young > 0.0).then(|| r * pow_half(f.density / f.young))
        }
    }
}

/// The explicit stiffnesses of a material whose contacts use them (not the Hertz–Mindlin
/// `...Mat2` materials, whose contacts follow `G` and `nu`).
fn linear_stiffness(m: &Material) -> Option<(Real, Real)> {
    if m.kind().is_elastic() {
        None
    } else {
        m.stiffness()
    }
}

/// The Rayleigh-wave time step estimate of one body (for Hertz–Mindlin contacts, Li et al.,
/// *Powder Technol.* 2005): `π r √(ρ/G) / (0.1631 ν + 0.8766)`, the time a Rayleigh wave takes to
/// travel half the circumference, with `G = E/(2(1 + ν))` from the material's `young` and
/// `poisson` and `r` the (equivalent) radius. `None` as [`body_critical_time_step`], and for a
/// material without a Young's modulus.
pub fn body_rayleigh_time_step<D: Space>(b: &Body<D>, m: &Material) -> Option<Real> {
    let massive = !b.erased && b.dynamic && b.state.mass > 0.0;
    if !massive {
        return None;
    }
    let r = b.shape.equivalent_radius()?;
    let f = m.frict();
    if !(f.young > 0.0) {
        return None;
    }
    let g = f.young / (2.0 * (1.0 + f.poisson));
    Some(std::f64::consts::PI * r * (f.density / g).sqrt() / (0.1631 * f.poisson + 0.8766))
}

/// The stability bound `sqrt(m / k)` of one body: its mass `m` on a spring of its material's
/// contact stiffness `k` (`Kn`, or `E · r` for a Young's modulus material, the stiffness
/// `Ip2_FrictMat_FrictMat_FrictPhys` gives a contact of two equal bodies). It is the critical
/// time step estimate `t` of [`body_critical_time_step`] expressed with the body's mass:
///
/// * `Kn` materials: `t = sqrt(m / Kn)` already, the bound is `t`;
/// * `E` materials: `sqrt(m / (E r)) = r sqrt(ρ / E) · sqrt(m / (ρ r³)) = t · sqrt(m / (ρ r³))`,
///   i.e. `sqrt(4π/3) t ≈ 2.05 t` for a sphere (`m = 4/3 π ρ r³`).
///
/// The leapfrog integration of a spring–mass pair is stable for `ω dt < 2` with
/// `ω = sqrt(2k/m)`, i.e. `dt < 1.41 sqrt(m/k)`: a time step above the bound is close to that.
pub fn body_stability_bound<D: Space>(b: &Body<D>, m: &Material) -> Option<Real> {
    let t = body_critical_time_step(b, m)?;
    Some(match linear_stiffness(m) {
        Some(_) => t,
        None => {
            let r = b.shape.equivalent_radius()?;
            t * (b.state.mass / (m.density() * r * r * r)).sqrt()
        }
    })
}

/// A time step above the stability bound of a body ([`body_stability_bound`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeStepWarning {
    /// The scene's time step.
    pub dt: Real,
    /// The smallest stability bound of the bodies.
    pub bound: Real,
    /// The body that has it.
    pub body: usize,
}

impl std::fmt::Display for TimeStepWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "dt = {:.3e} s is above the stability estimate {:.3e} s = sqrt(m/k) of body #{} (its mass against \
             its material's contact stiffness): the run may blow up",
            self.dt, self.bound, self.body
        )
    }
}

/// Dynamic bodies that went through a one-sided wall during a run and left the box.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EscapedBodies {
    /// Ids of all the escaped bodies (of this run and earlier ones).
    pub ids: Vec<usize>,
}

impl std::fmt::Display for EscapedBodies {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let n = self.ids.len();
        let shown: Vec<String> = self.ids.iter().take(10).map(|i| format!("#{i}")).collect();
        write!(
            f,
            "{n} dynamic bod{} went through a one-sided wall and left the box ({}{}): a time step too large for \
             the contact stiffness, or a wall on the wrong side?",
            if n == 1 { "y" } else { "ies" },
            shown.join(", "),
            if n > 10 { ", ..." } else { "" }
        )
    }
}

//! The Hertz–Mindlin contact law (Eq. 4 of the paper) for every smooth shape: YADE's/SudoDEM's
//! `Law2_ScGeom_MindlinPhys_Mindlin` for spheres and disks, `SuperquadricsLaw2` and its
//! poly-superellipsoid and GJK-particle cousins for the others.
//!
//! - **Normal**: `Fn = kno δ^{3/2}`. Spheres: `kno = (4/3) E* √R*` with
//!   `1/E* = (1 − ν1²)/E1 + (1 − ν2²)/E2` and `R* = R1 R2/(R1 + R2)`; against a wall or facet
//!   `R* = R` (the boundary is a flat elastic half-space of its own material: give it a large
//!   `young` for a rigid plane). Other shapes: the elliptical contact of [`super::elliptic`] from
//!   the relative curvatures at the contact point ([`crate::contact::curvature`]), recomputed
//!   every step as the contact point moves over a superquadric surface.
//! - **Tangential**: Mindlin's no-slip stiffness `ks = kso √δ` (`kso = 8 G* √R*` for spheres,
//!   `1/G* = (2 − ν1)/G1 + (2 − ν2)/G2`; Eq. 4b otherwise), applied incrementally:
//!   `Fs ← rot(Fs)·s − ks Δu`, Coulomb cap `|Fs| ≤ μ Fn` on the total normal force (elastic plus
//!   viscous, never tensile: the linear law caps on the elastic part), so that a sliding impact
//!   transfers the rigid-body tangential impulse μ m̄ (1 + e) vn. The factor `s` is Thornton's rule for
//!   a decreasing overlap (Thornton, Cummins & Cleary, *Powder Technol.* 210 (2011) 189–197):
//!   when the tangential stiffness falls (unloading), the carried elastic shear force is scaled
//!   by `ks_new/ks_old`, so that it never exceeds what the smaller contact can hold elastically
//!   (without it, a contact unloaded in shear ends with a shear force and no normal force, and
//!   Chung & Ooi's sticking-regime curves are missed). `s = 1` while loading.
//! - **Damping** (Tsuji-type): `cn = 2 βn √(m̄ · dFn/dδ)` with the tangent stiffness
//!   `dFn/dδ = 1.5 kno √δ`, i.e. a damping force growing as `δ^{1/4}`, for which the coefficient
//!   of restitution does not depend on the impact speed. The map from a restitution `e` to βn is
//!   [`damping_ratio_for_restitution`]: the exact one for this law (the dimensionless impact
//!   integrated numerically, with the same no-tension cut-off as the law), not the linear-spring
//!   formula `−ln e/√(π² + ln² e)` that overestimates the restitution of a Hertzian contact.
//!   The tangential viscous force `cs = 2 βs √(m̄ ks)` acts while the contact sticks.
//! - **Rolling and twisting** (`includeMoment`): incremental elastic moments with stiffnesses
//!   `krot`, `ktwist` (N·m/rad), the rolling one capped at `eta·R̄·Fn` (`R̄` the mean radius;
//!   `eta = 0`: uncapped).
//! - **Energy**: elastic `(2/5) Fn δ + ½ |Fs|²/ks`; friction and viscous dissipations as the
//!   linear law.

use super::elliptic::{EllipticCoefficients, PairElasticity};
use super::linear::{forces, LawOutput, NormalTerms};
use crate::interaction::{ContactGeom, ContactKinematics, ContactPhys};
use crate::math::{Linear, Real};
use crate::space::Space;
use serde::{Deserialize, Serialize};

/// The parameters of a Hertz–Mindlin physics functor (`Ip2_FrictMat_FrictMat_MindlinPhys`):
/// the damping ratios (from restitution coefficients when given) and the rolling resistance.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MindlinParams {
    /// Normal damping ratio βn; `None`: the larger of the materials' `betan`.
    pub betan: Option<Real>,
    /// Tangential damping ratio βs; `None`: the larger of the materials' `betas`.
    pub betas: Option<Real>,
    /// Rolling stiffness `krot` \[N·m/rad\] (used with `includeMoment`).
    pub krot: Real,
    /// Twisting stiffness `ktwist` \[N·m/rad\].
    pub ktwist: Real,
    /// Rolling moment cap factor `eta`: `|Mr| ≤ eta R̄ Fn` (0: uncapped).
    pub eta: Real,
}

impl Default for MindlinParams {
    fn default() -> Self {
        MindlinParams { betan: None, betas: None, krot: 0.0, ktwist: 0.0, eta: 0.0 }
    }
}

/// The Hertz–Mindlin part of a contact's physics.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct HertzState<D: Space> {
    /// The pair's elastic constants.
    pub elastic: PairElasticity,
    /// `Fn = kno δ^{3/2}`.
    pub kno: Real,
    /// `ks = kso δ^{1/2}`.
    pub kso: Real,
    /// Axis ratio b/a of the contact ellipse (1 for spheres; the next step's warm start).
    pub axis_ratio: Real,
    /// Whether the coefficients follow the contact point (a superquadric surface).
    pub varying: bool,
    /// Total tangential displacement of body 2 relative to body 1 since the contact formed,
    /// carried into the current tangent plane (`usTotal`).
    pub us_total: D::V,
}

impl<D: Space> HertzState<D> {
    /// State with coefficients `c`.
    pub fn new(elastic: PairElasticity, c: EllipticCoefficients, varying: bool) -> Self {
        HertzState { elastic, kno: c.kno, kso: c.kso, axis_ratio: c.axis_ratio, varying, us_total: D::V::zero() }
    }
    /// Set the coefficients from the relative curvatures `(A, B)` of the contact.
    pub fn update(&mut self, a_rel: Real, b_rel: Real) {
        let c = coefficients(&self.elastic, a_rel, b_rel, Some(self.axis_ratio));
        self.kno = c.kno;
        self.kso = c.kso;
        self.axis_ratio = c.axis_ratio;
    }
}

/// The Hertz–Mindlin coefficients for relative curvatures `A ≤ B`: the spherical closed form
/// when they are equal to 1e-12, the elliptical one otherwise. Zero curvatures (two flat
/// surfaces, which only meet when a clamp was bypassed) give zero stiffness, never NaN.
pub fn coefficients(el: &PairElasticity, a_rel: Real, b_rel: Real, guess: Option<Real>) -> EllipticCoefficients {
    if !(a_rel > 0.0 && b_rel.is_finite()) {
        return EllipticCoefficients { kno: 0.0, kso: 0.0, axis_ratio: 1.0 };
    }
    if b_rel - a_rel <= 1e-12 * b_rel {
        el.spherical(1.0 / (a_rel + b_rel))
    } else {
        el.elliptic(a_rel, b_rel, guess)
    }
}

/// Apply the Hertz–Mindlin law to a touching pair whose physics has a [`HertzState`] (the
/// coefficients already updated to this step's curvatures). Arguments as
/// [`super::linear::apply`]; `rolling`: apply the rolling and twisting moments.
pub fn apply<D: Space>(
    g: &ContactGeom<D>,
    k: &ContactKinematics<D>,
    p: &mut ContactPhys<D>,
    pos1: &D::V,
    pos2: &D::V,
    m_eff: Real,
    rolling: bool,
) -> LawOutput<D> {
    let d = g.depth.max(0.0);
    let sd = d.sqrt();
    let Some(h) = p.hertz.as_deref_mut() else {
        return super::linear::apply(g, k, p, pos1, pos2, m_eff, rolling);
    };
    h.us_total = D::rotate_tangential(&h.us_total, &k.prev_normal, &g.normal, k.twist_angle) + g.shear_inc;
    let (kn, ks) = (h.kno * sd, h.kso * sd);
    let shear_scale = if ks < p.ks && p.ks > 0.0 { ks / p.ks } else { 1.0 };
    p.kn = kn;
    p.ks = ks;
    let normal = NormalTerms { elastic: kn * d, damping_stiffness: 1.5 * kn, shear_scale, cap_on_total: true };
    forces(g, k, p, pos1, pos2, m_eff, rolling, normal)
}

/// The normal damping ratio βn that gives a Hertzian contact with the damping of [`apply`] the
/// coefficient of restitution `e` ∈ (0, 1], for any impact speed, stiffness and mass.
///
/// In the units of the overlap scale `L` and time scale `T` for which the approach speed is 1,
/// `m̄ L/T² = kno L^{3/2}`, an impact is `x'' = −max(0, x^{3/2} + c x^{1/4} x')`, `x(0) = 0`,
/// `x'(0) = 1`, with `c = 2 √1.5 βn`; the restitution is `−x'` when `x` is back to 0. This solves
/// it with a fourth-order Runge–Kutta scheme (step 2e-4, the crossing interpolated) and finds βn
/// by bisection (to 1e-10): `e(βn)` is decreasing. Takes a few milliseconds: call it when a
/// functor is configured, not per contact.
pub fn damping_ratio_for_restitution(e: Real) -> Real {
    if e >= 1.0 {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    while restitution_of_damping_ratio(hi) > e {
        hi *= 2.0;
        if hi > 1e6 {
            break;
        }
    }
    while hi - lo > 1e-10 {
        let mid = 0.5 * (lo + hi);
        if restitution_of_damping_ratio(mid) > e {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The coefficient of restitution of a Hertzian impact with normal damping ratio `beta` (see
/// [`damping_ratio_for_restitution`]).
pub fn restitution_of_damping_ratio(beta: Real) -> Real {
    let c = 2.0 * 1.5_f64.sqrt() * beta;
    let acc = |x: Real, v: Real| -> Real {
        let x = x.max(0.0);
        let f = x * x.sqrt() + c * x.sqrt().sqrt() * v;
        -f.max(0.0)
    };
    let h = 2e-4;
    let (mut x, mut v) = (0.0, 1.0);
    for _ in 0..2_000_000 {
        let (k1x, k1v) = (v, acc(x, v));
        let (k2x, k2v) = (v + 0.5 * h * k1v, acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v));
        let (k3x, k3v) = (v + 0.5 * h * k2v, acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v));
        let (k4x, k4v) = (v + h * k3v, acc(x + h * k3x, v + h * k3v));
        let xn = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        let vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        if xn <= 0.0 && vn < 0.0 {
            // Back at zero overlap: interpolate the velocity at the crossing.
            let s = x / (x - xn);
            return -(v + s * (vn - v));
        }
        if vn >= 0.0 && xn < x {
            // Cannot happen (the force is repulsive); guard against an endless loop.
            return 0.0;
        }
        x = xn;
        v = vn;
        if v == 0.0 && x <= 0.0 {
            return 0.0;
        }
    }
    0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undamped_impact_is_elastic_and_the_map_inverts() {
        assert!((restitution_of_damping_ratio(0.0) - 1.0).abs() < 1e-6);
        for e in [0.2, 0.4, 0.6, 0.8, 0.95] {
            let b = damping_ratio_for_restitution(e);
            assert!((restitution_of_damping_ratio(b) - e).abs() < 1e-8, "e = {e}");
        }
        // The linear-spring formula gives a smaller damping ratio than the Hertzian map needs
        // for the same e? It gives a different one: check they differ by more than 1 %.
        let e: Real = 0.5;
        let linear = -e.ln() / (std::f64::consts::PI.powi(2) + e.ln().powi(2)).sqrt();
        let b = damping_ratio_for_restitution(e);
        assert!((b - linear).abs() > 0.01 * b, "{b} vs {linear}");
    }
}

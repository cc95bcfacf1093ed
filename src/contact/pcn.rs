//! The parametric common normal (PCN) algorithm (Section 4, Algorithm 1 of the paper).
//!
//! For a candidate contact normal `c` (from A to B) the candidate contact points are the support
//! points `pA = S_A(c)`, `pB = S_B(−c)` (Eqs. 15–16) and the candidate penetration is
//! `d = pB − pA` (Eq. 17). The contact normal is the `c` minimising `‖d‖` (Eq. 20), where `d` is
//! anti-parallel to `c` (Eq. 19) and the depth is `−d·c`. `d·c > 0` at any `c` proves the shapes
//! apart (Eq. 21: `c` is then a separating axis), which ends most queries of non-touching pairs at
//! the first evaluation.
//!
//! The minimisation is Levenberg–Marquardt over two angles of `c` (Algorithm 1). Instead of the
//! global spherical angles of Eq. (13), which are singular at the poles, each iteration uses a
//! local chart centred on the current normal, `c(δ) = (c + δ₁t₁ + δ₂t₂)/‖·‖` with `t₁, t₂ ⊥ c`:
//! the same search, without the pole. The Jacobian `∂d/∂δ` is taken by forward differences
//! (two extra evaluations of `d`). Damping update and gain ratio follow Nielsen's rule (Algorithm
//! 1, lines 24–28; H. B. Nielsen, "Damping parameter in Marquardt's method", IMM-REP-1999-05).

use crate::contact::support::Placed;
use crate::math::{Real, Vec3};

/// Settings of [`pcn`].
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PcnSettings {
    /// Iteration limit (for the hybrid, the point where PCN counts as converging slowly).
    pub max_iterations: u32,
    /// Converged when the angle between `−d` and `c` is below this \[rad\] (Algorithm 1, line 7).
    pub angle_tol: Real,
    /// Stalled when the LM step is shorter than this \[rad\] (Algorithm 1, line 19).
    pub step_tol: Real,
    /// Initial damping factor relative to the largest diagonal of `JᵀJ` (τ, line 15).
    pub tau: Real,
    /// Forward-difference step of the Jacobian \[rad\].
    pub fd_step: Real,
}

impl Default for PcnSettings {
    fn default() -> Self {
        PcnSettings { max_iterations: 50, angle_tol: 1e-3, step_tol: 1e-12, tau: 1e-3, fd_step: 1e-7 }
    }
}

/// How the search ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// A separating direction was found: not touching (Eq. 21).
    Separated,
    /// Converged to the common normal.
    Touching,
    /// Touching, at a minimum of the overlap where it is not smooth (flat faces, pointy tips):
    /// `d` is not along `c`, but no nearby normal gives a smaller overlap.
    Kink,
    /// Not converged within the iteration limit, or the step stalled (the flat face-to-face case
    /// of Fig. 18): `c` is the best estimate so far.
    Slow,
}

/// Result of a PCN (or hybrid) query.
#[derive(Clone, Copy, Debug)]
pub struct PcnOutput {
    /// Contact normal estimate (unit, from A to B).
    pub c: Vec3,
    /// `S_A(c)`.
    pub pa: Vec3,
    /// `S_B(−c)`.
    pub pb: Vec3,
    /// How it ended.
    pub outcome: Outcome,
    /// Iterations (LM iterations, plus GJK iterations for the hybrid).
    pub iterations: u32,
    /// Evaluations of a support function.
    pub support_calls: u32,
}

impl PcnOutput {
    /// Penetration depth along `c`: `−d·c = (pA − pB)·c` (Algorithm 1, line 29).
    pub fn depth(&self) -> Real {
        (self.pa - self.pb).dot(&self.c)
    }
}

/// Evaluation of the candidate penetration at a normal.
struct Eval {
    c: Vec3,
    pa: Vec3,
    pb: Vec3,
    d: Vec3,
}

/// An orthonormal pair `t1, t2` orthogonal to the unit vector `c`.
#[inline]
pub(crate) fn tangents(c: &Vec3) -> (Vec3, Vec3) {
    // Frisvad-style branch-free basis (Duff et al., "Building an orthonormal basis, revisited", 2017).
    let s = if c.z >= 0.0 { 1.0 } else { -1.0 };
    let a = -1.0 / (s + c.z);
    let b = c.x * c.y * a;
    (Vec3::new(1.0 + s * c.x * c.x * a, s * b, -s * c.x), Vec3::new(b, s + c.y * c.y * a, -c.y))
}

/// PCN search from the initial normal `c0` (unit, A → B; e.g. the cached normal of the contact).
pub fn pcn(a: &Placed, b: &Placed, c0: &Vec3, set: &PcnSettings) -> PcnOutput {
    pcn_from(a, b, c0, None, set)
}

/// [`pcn`] with the support points at `c0` already evaluated (`start = (S_A(c0), S_B(−c0))`), so
/// that a caller that has looked at `c0` does not pay for it twice.
pub fn pcn_from(a: &Placed, b: &Placed, c0: &Vec3, start: Option<(Vec3, Vec3)>, set: &PcnSettings) -> PcnOutput {
    let mut calls = 0u32;
    let mut eval = |c: Vec3| -> Eval {
        calls += 2;
        let pa = a.support(&c);
        let pb = b.support(&-c);
        Eval { c, pa, pb, d: pb - pa }
    };
    let cos_tol = (set.angle_tol).cos();
    let mut cur = match start {
        Some((pa, pb)) => Eval { c: *c0, pa, pb, d: pb - pa },
        None => eval(*c0),
    };
    let mut it = 0u32;
    let mut mu = 0.0;
    let mut nu = 2.0;
    let finish = |e: &Eval, outcome: Outcome, it: u32, calls: u32| PcnOutput {
        c: e.c,
        pa: e.pa,
        pb: e.pb,
        outcome,
        iterations: it,
        support_calls: calls,
    };
    loop {
        let dc = cur.d.dot(&cur.c);
        if dc > 0.0 {
            return finish(&cur, Outcome::Separated, it, calls);
        }
        let dn = cur.d.norm();
        if -dc >= dn * cos_tol || dn == 0.0 {
            return finish(&cur, Outcome::Touching, it, calls);
        }
        if it >= set.max_iterations {
            return finish(&cur, Outcome::Slow, it, calls);
        }
        it += 1;
        let (t1, t2) = tangents(&cur.c);
        let h = set.fd_step;
        let e1 = eval((cur.c + t1 * h).normalize());
        if e1.d.dot(&e1.c) > 0.0 {
            return finish(&e1, Outcome::Separated, it, calls);
        }
        let e2 = eval((cur.c + t2 * h).normalize());
        if e2.d.dot(&e2.c) > 0.0 {
            return finish(&e2, Outcome::Separated, it, calls);
        }
        let j1 = (e1.d - cur.d) / h;
        let j2 = (e2.d - cur.d) / h;
        // Normal equations of min ½‖d‖²: H = JᵀJ, g = Jᵀd.
        let (h11, h12, h22) = (j1.dot(&j1), j1.dot(&j2), j2.dot(&j2));
        let (g1, g2) = (j1.dot(&cur.d), j2.dot(&cur.d));
        if g1.abs().max(g2.abs()) <= 1e-15 * dn * (h11.max(h22)).sqrt() {
            // No gradient of ‖d‖ although d is not along c: the support points do not move with
            // the normal (pointy tips, crests): the LM model is useless here.
            return finish(&cur, Outcome::Slow, it, calls);
        }
        if it == 1 {
            mu = set.tau * h11.max(h22);
        }
        let f0 = 0.5 * dn * dn;
        loop {
            // Solve (H + μI) δ = −g.
            let (a11, a22) = (h11 + mu, h22 + mu);
            let det = a11 * a22 - h12 * h12;
            let d1 = -(a22 * g1 - h12 * g2) / det;
            let d2 = -(a11 * g2 - h12 * g1) / det;
            let step = d1.hypot(d2);
            if !(step > set.step_tol) {
                return finish(&cur, Outcome::Slow, it, calls);
            }
            let trial = eval((cur.c + t1 * d1 + t2 * d2).normalize());
            if trial.d.dot(&trial.c) > 0.0 {
                return finish(&trial, Outcome::Separated, it, calls);
            }
            let f1 = 0.5 * trial.d.norm_squared();
            // Predicted decrease ½ δᵀ(μδ − g).
            let pred = 0.5 * (d1 * (mu * d1 - g1) + d2 * (mu * d2 - g2));
            let rho = (f0 - f1) / pred;
            if rho > 0.0 {
                let r = 2.0 * rho - 1.0;
                mu *= (1.0 - r * r * r).max(1.0 / 3.0);
                nu = 2.0;
                cur = trial;
                break;
            }
            mu *= nu;
            nu *= 2.0;
            if !mu.is_finite() {
                return finish(&cur, Outcome::Slow, it, calls);
            }
        }
    }
}

//! Elliptical Hertz contact (Johnson, *Contact Mechanics*, 1985, §4.2, and Eq. 4 of the paper):
//! the force–overlap relation and Mindlin's tangential stiffness of two smooth convex bodies
//! whose gap near the contact point is `h = A x² + B y²` (A ≤ B, the relative curvatures).
//!
//! With the contact ellipse's semi-axes `a ≥ b`, `k = b/a`, eccentricity `e² = 1 − k²`, and the
//! complete elliptic integrals `K(e)`, `E(e)` written with Carlson's symmetric integrals
//! (`K = R_F(0, k², 1)`, `D = (K − E)/e² = R_D(0, k², 1)/3`, so that nothing cancels as `e → 0`):
//!
//! - the shape of the ellipse: `B/A = (K − D)/(k² D)` (Johnson Eq. 4.39 divided), solved for `k`;
//! - the semi-axis along A: `a = √(δ D / (A K))`, and the normal force
//!   `F = (2π/3) E* δ a / K = kno δ^{3/2}` with `kno = (2π/3) E* √(D/(A K³))` (Eq. 4a; for a
//!   sphere pair `A = B = 1/(2R*)` it is `(4/3) E* √R*`);
//! - Mindlin's no-slip tangential stiffness, Eq. (4b), the mean of the stiffnesses along the two
//!   axes: `kt = π b [1/(μ1 K − μ2 D) + 1/((μ1 − μ2) K + μ2 D)] = kso √δ` with
//!   `μ1 = 1/G1 + 1/G2`, `μ2 = ν1/G1 + ν2/G2` (for a circle `kt = 8 G* a`,
//!   `1/G* = (2 − ν1)/G1 + (2 − ν2)/G2`).

use crate::math::Real;
use std::f64::consts::PI;

/// Carlson's symmetric elliptic integral of the first kind `R_F(x, y, z)` (B. C. Carlson,
/// "Numerical computation of real or complex elliptic integrals", *Numer. Algorithms* 10 (1995)
/// 13–26, Algorithm 1: duplication to a relative spread below 1e-3, then the fifth-order series).
pub fn carlson_rf(x: Real, y: Real, z: Real) -> Real {
    let (mut x, mut y, mut z) = (x, y, z);
    loop {
        let mu = (x + y + z) / 3.0;
        let dx = 1.0 - x / mu;
        let dy = 1.0 - y / mu;
        let dz = 1.0 - z / mu;
        if dx.abs().max(dy.abs()).max(dz.abs()) < 1e-3 {
            let e2 = dx * dy - dz * dz;
            let e3 = dx * dy * dz;
            return (1.0 - e2 / 10.0 + e3 / 14.0 + e2 * e2 / 24.0 - 3.0 * e2 * e3 / 44.0) / mu.sqrt();
        }
        let (sx, sy, sz) = (x.sqrt(), y.sqrt(), z.sqrt());
        let l = sx * sy + sx * sz + sy * sz;
        x = 0.25 * (x + l);
        y = 0.25 * (y + l);
        z = 0.25 * (z + l);
    }
}

/// Carlson's symmetric elliptic integral of the second kind `R_D(x, y, z)` (same reference,
/// Algorithm 4).
pub fn carlson_rd(x: Real, y: Real, z: Real) -> Real {
    let (mut x, mut y, mut z) = (x, y, z);
    let (mut sum, mut fac) = (0.0, 1.0);
    loop {
        let mu = (x + y + 3.0 * z) / 5.0;
        let dx = 1.0 - x / mu;
        let dy = 1.0 - y / mu;
        let dz = 1.0 - z / mu;
        if dx.abs().max(dy.abs()).max(dz.abs()) < 1e-3 {
            let ea = dx * dy;
            let eb = dz * dz;
            let ec = ea - eb;
            let ed = ea - 6.0 * eb;
            let ef = ed + ec + ec;
            let s = 1.0
                + ed * (-3.0 / 14.0 + 9.0 / 88.0 * ed - 4.5 / 26.0 * dz * ef)
                + dz * (ef / 6.0 + dz * (-9.0 / 22.0 * ec + 3.0 / 26.0 * dz * ea));
            return 3.0 * sum + fac * s / (mu * mu.sqrt());
        }
        let (sx, sy, sz) = (x.sqrt(), y.sqrt(), z.sqrt());
        let l = sx * sy + sx * sz + sy * sz;
        sum += fac / (sz * (z + l));
        fac *= 0.25;
        x = 0.25 * (x + l);
        y = 0.25 * (y + l);
        z = 0.25 * (z + l);
    }
}

/// `K(e)` and `D(e) = (K − E)/e²` for the axis ratio `k = b/a = √(1 − e²)` ∈ (0, 1].
pub fn k_and_d(k: Real) -> (Real, Real) {
    let k2 = k * k;
    (carlson_rf(0.0, k2, 1.0), carlson_rd(0.0, k2, 1.0) / 3.0)
}

/// The ratio `B/A` of an ellipse of axis ratio `k` (Johnson Eq. 4.39): `(K − D)/(k² D)`.
pub fn curvature_ratio(k: Real) -> Real {
    let (kk, d) = k_and_d(k);
    (kk - d) / (k * k * d)
}

/// The axis ratio `k = b/a` of the contact ellipse for the curvature ratio `r = B/A ≥ 1`, by
/// safeguarded secant iteration on `ln(B/A)` from `guess` (the previous step's `k`, or the
/// classical estimate `r^(−2/3)`), to a relative error of 1e-12.
pub fn axis_ratio(r: Real, guess: Option<Real>) -> Real {
    if r.is_nan() || r <= 1.0 + 1e-14 {
        return 1.0;
    }
    let target = r.ln();
    let f = |k: Real| curvature_ratio(k).ln() - target;
    // Bracket: f decreases from +∞ (k → 0) to −ln r < 0 (k = 1).
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    let mut k = guess.filter(|g| *g > 0.0 && *g < 1.0).unwrap_or_else(|| r.powf(-2.0 / 3.0)).clamp(1e-12, 1.0);
    let mut fk = f(k);
    // A second point for the secant: k scaled towards the root's side.
    let mut kp = if fk > 0.0 { (k * 1.05).min(1.0) } else { k * 0.95 };
    let mut fp = f(kp);
    for _ in 0..60 {
        if fk > 0.0 {
            lo = lo.max(k);
        } else {
            hi = hi.min(k);
        }
        let mut next = if fk != fp { k - fk * (k - kp) / (fk - fp) } else { 0.5 * (lo + hi) };
        if !(next > lo && next < hi) {
            next = if lo > 0.0 { 0.5 * (lo + hi) } else { 0.5 * hi.min(k) };
        }
        if (next - k).abs() <= 1e-12 * k {
            return next;
        }
        kp = k;
        fp = fk;
        k = next;
        fk = f(k);
    }
    k
}

/// Hertz–Mindlin coefficients of an elliptical contact: `F = kno δ^{3/2}`, `kt = kso δ^{1/2}`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EllipticCoefficients {
    /// Normal coefficient `kno` (Eq. 4a).
    pub kno: Real,
    /// Tangential coefficient `kso` (Eq. 4b).
    pub kso: Real,
    /// Axis ratio `k = b/a` of the contact ellipse.
    pub axis_ratio: Real,
}

/// The elastic constants of a pair that the elliptical Hertz–Mindlin relations need.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PairElasticity {
    /// Contact modulus `E*`: `1/E* = (1 − ν1²)/E1 + (1 − ν2²)/E2`.
    pub e_star: Real,
    /// `μ1 = 1/G1 + 1/G2` of Eq. (4b).
    pub mu1: Real,
    /// `μ2 = ν1/G1 + ν2/G2` of Eq. (4b).
    pub mu2: Real,
}

impl PairElasticity {
    /// From the Young's moduli and Poisson's ratios of the two bodies (an infinite modulus is a
    /// rigid body: it adds no compliance).
    pub fn new(e1: Real, nu1: Real, e2: Real, nu2: Real) -> Self {
        let comp = |e: Real, nu: Real| if e.is_finite() { (1.0 - nu * nu) / e } else { 0.0 };
        let inv_g = |e: Real, nu: Real| if e.is_finite() { 2.0 * (1.0 + nu) / e } else { 0.0 };
        let c = comp(e1, nu1) + comp(e2, nu2);
        PairElasticity {
            e_star: if c > 0.0 { 1.0 / c } else { Real::INFINITY },
            mu1: inv_g(e1, nu1) + inv_g(e2, nu2),
            mu2: nu1 * inv_g(e1, nu1) + nu2 * inv_g(e2, nu2),
        }
    }
    /// `G* = 1/(2 μ1 − μ2)`, the tangential modulus of a circular contact (`kt = 8 G* a`).
    pub fn g_star(&self) -> Real {
        1.0 / (2.0 * self.mu1 - self.mu2)
    }
    /// The coefficients for relative curvatures `a_rel ≤ b_rel` (> 0), warm-started from the
    /// previous axis ratio.
    pub fn elliptic(&self, a_rel: Real, b_rel: Real, guess: Option<Real>) -> EllipticCoefficients {
        let k = axis_ratio(b_rel / a_rel, guess);
        let (kk, d) = k_and_d(k);
        let kno = 2.0 * PI / 3.0 * self.e_star * (d / (a_rel * kk * kk * kk)).sqrt();
        // b/√δ = k a/√δ = k √(D/(A K)).
        let b = k * (d / (a_rel * kk)).sqrt();
        let kso = PI * b * (1.0 / (self.mu1 * kk - self.mu2 * d) + 1.0 / ((self.mu1 - self.mu2) * kk + self.mu2 * d));
        EllipticCoefficients { kno, kso, axis_ratio: k }
    }
    /// The coefficients of two spheres of equivalent radius `r_star` (`A = B = 1/(2R*)`):
    /// `kno = (4/3) E* √R*`, `kso = 8 G* √R*`.
    pub fn spherical(&self, r_star: Real) -> EllipticCoefficients {
        let s = r_star.sqrt();
        EllipticCoefficients { kno: 4.0 / 3.0 * self.e_star * s, kso: 8.0 * self.g_star() * s, axis_ratio: 1.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elliptic_integrals_match_the_arithmetic_geometric_mean() {
        // K(e) = π / (2 AGM(1, k)); E from Legendre's relation is not needed: D is checked
        // against the series K − E = π/2 (m/2 + 3 m²/16 + 15 m³/128 ...) at small m.
        for &k in &[1.0, 0.9, 0.5, 0.2, 0.05] {
            let (mut a, mut g): (f64, f64) = (1.0, k);
            for _ in 0..40 {
                let an = 0.5 * (a + g);
                g = (a * g).sqrt();
                a = an;
            }
            let (kk, _) = k_and_d(k);
            assert!((kk - PI / (2.0 * a)).abs() < 1e-13 * kk, "K at k = {k}");
        }
        let m: f64 = 1e-4;
        let (_, d) = k_and_d((1.0 - m).sqrt());
        let series = PI / 2.0 * (0.5 + 3.0 * m / 16.0 + 15.0 * m * m / 128.0);
        assert!((d - series).abs() < 1e-12);
    }

    #[test]
    fn axis_ratio_inverts_the_curvature_ratio() {
        for &k in &[0.999, 0.8, 0.3, 0.1, 0.02] {
            let r = curvature_ratio(k);
            for guess in [None, Some(0.5), Some(0.999)] {
                let got = axis_ratio(r, guess);
                assert!((got - k).abs() < 1e-9 * k, "k = {k}, r = {r}, got {got}");
            }
        }
        assert_eq!(axis_ratio(1.0, None), 1.0);
    }

    #[test]
    fn sphere_limit_equals_the_sphere_law() {
        let p = PairElasticity::new(7e10, 0.3, 2e11, 0.25);
        let r = 0.01;
        let s = p.spherical(r);
        let e = p.elliptic(0.5 / r, 0.5 / r * (1.0 + 1e-12), None);
        assert!((e.kno - s.kno).abs() < 1e-10 * s.kno);
        assert!((e.kso - s.kso).abs() < 1e-10 * s.kso);
    }
}

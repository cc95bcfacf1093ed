//! Mass properties of superellipsoids (Eq. 6) and poly-superellipsoids (Eqs. 7–9) against an
//! independent numerical integration.
//!
//! The reference uses only the shape definition. In each octant the left side `F` of Eq. (7) is
//! homogeneous of degree `q = 2/eps2` (`F(t x) = t^q F(x)`), so the surface along the unit direction
//! `u` is at `rho(u) = F(u)^(-1/q)` and the volume, first and second moments of the octant are
//! `∫ rho³/3`, `∫ rho⁴/4 u`, `∫ rho⁵/5 u uᵀ` over the octant of the unit sphere
//! (`u = (sx sinθ cosφ, sy sinθ sinφ, sz cosθ)`, `dΩ = sinθ dθ dφ`). Each octant is integrated on
//! its own half-lengths with tensor Gauss–Legendre, split at the crease of the octant
//! (`φ` where `|x/rx| = |y/ry|`, then `θ` where the `xy` and `z` terms of `F` are equal, sharp for
//! blocky shapes) and graded towards every panel end by `t ↦ t³/(t³ + (1-t)³)`, which smooths the
//! `|·|^(2/eps)` endpoint behaviour of pointy shapes. No Beta/Gamma functions, no octant scaling
//! algebra and nothing of the crate enters the reference; it is checked against closed forms
//! (sphere, ellipsoid, eight half-ellipsoid octants, eight tetrahedra at `eps = 2`) and by doubling
//! its order.
//!
//! Sensitivity (the `comparison_detects_wrong_properties` test keeps these as assertions): swapping
//! `rx+` and `rx-`, swapping `eps1` and `eps2`, putting the mass centre at the geometric centre,
//! taking the inertia about the geometric centre, dropping or sign-flipping the products of inertia,
//! an identity or inverted principal rotation, and a volume off by 1e-5 all fail the comparison.
//! Mutations of `src/shape/mass.rs`, tried on a scratch copy, made the quadrature tests fail:
//! `s1 = r-² - r+²`, `central = second` (no centre shift), products set to 0, `p`/`q` from
//! swapped eps, products with the wrong sign, the rotation inverted, the first moment scaled
//! by 1 + 2e-6. The crate agrees with the reference to about 1e-14.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::f64::consts::{FRAC_PI_2, PI};
use std::time::Instant;
use sudodem::shape::{MassProperties, PolySuperellipsoid, Superellipsoid};
#[allow(unused_imports)]
use sudodem::shape::{ShapeGeometry, Solid, SupportMap};

/// Tolerance of the comparison with the crate (relative).
const TOL: f64 = 1e-6;
/// Tolerance of the crate's own principal frame against its own tensor (relative).
const TOL_FRAME: f64 = 1e-9;
/// Gauss–Legendre points per panel of the reference quadrature.
const ORDER: usize = 64;

// ---------------------------------------------------------------------------------------------
// Quadrature.

/// Gauss–Legendre nodes and weights on (0, 1), by Newton's method on the Legendre recurrence.
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let k = k as f64;
                    let p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-15 {
                    break;
                }
            }
            ((1.0 + x) / 2.0, 1.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

/// Graded rule on (0, 1): Gauss–Legendre in `t`, nodes `g(t) = t³/(t³ + (1-t)³)`, weights `w g'(t)`.
fn graded_rule(n: usize) -> Vec<(f64, f64)> {
    gauss_legendre(n)
        .into_iter()
        .map(|(t, w)| {
            let (a, b) = (t * t * t, (1.0 - t).powi(3));
            let dg = 3.0 * t * t * (1.0 - t) * (1.0 - t) / ((a + b) * (a + b));
            (a / (a + b), w * dg)
        })
        .collect()
}

/// Nodes and weights of `rule` on the two panels `[lo, mid]` and `[mid, hi]`.
fn two_panels(rule: &[(f64, f64)], lo: f64, mid: f64, hi: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
    [(lo, mid), (mid, hi)]
        .into_iter()
        .flat_map(move |(a, b)| rule.iter().map(move |&(g, w)| (a + (b - a) * g, (b - a) * w)))
}

/// `(x^p + y^p)^(1/p)` for `x, y >= 0`, scaled so that large `p` cannot overflow.
fn pnorm(x: f64, y: f64, p: f64) -> f64 {
    let m = x.max(y);
    m * ((x / m).powf(p) + (y / m).powf(p)).powf(1.0 / p)
}

/// Volume, mass centre and inertia tensor (about the mass centre, density 1) of a reference.
#[derive(Clone, Copy, Debug)]
struct Reference {
    volume: f64,
    centre: Vector3<f64>,
    inertia: Matrix3<f64>,
    /// Largest half-length, the length scale of the centre comparison.
    length: f64,
}

impl Reference {
    /// From the moments `∫ dV`, `∫ x dV`, `∫ x xᵀ dV` about the geometric centre.
    fn from_moments(volume: f64, first: Vector3<f64>, second: Matrix3<f64>, length: f64) -> Self {
        let centre = first / volume;
        let central = second - centre * centre.transpose() * volume;
        let inertia = Matrix3::identity() * central.trace() - central;
        Reference { volume, centre, inertia, length }
    }

    fn max_off_diagonal(&self) -> f64 {
        off_diagonal(&self.inertia) / self.inertia.amax()
    }
}

fn off_diagonal(m: &Matrix3<f64>) -> f64 {
    m[(0, 1)]
        .abs()
        .max(m[(0, 2)].abs())
        .max(m[(1, 2)].abs())
        .max(m[(1, 0)].abs())
        .max(m[(2, 0)].abs())
        .max(m[(2, 1)].abs())
}

/// Signs `(sx, sy, sz)` of octant `k` and its half-lengths `(rx, ry, rz)` by Eq. (8).
fn octant(k: usize, plus: [f64; 3], minus: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let s = [0, 1, 2].map(|i| if k >> i & 1 == 0 { 1.0 } else { -1.0 });
    let r = [0, 1, 2].map(|i| if s[i] > 0.0 { plus[i] } else { minus[i] });
    (s, r)
}

/// Reference mass properties of the shape of Eqs. (7)–(8) by radial quadrature, `n` points per panel.
fn quadrature(plus: [f64; 3], minus: [f64; 3], eps1: f64, eps2: f64, n: usize) -> Reference {
    let (p, q) = (2.0 / eps1, 2.0 / eps2);
    let rule = graded_rule(n);
    let (mut vol, mut first, mut second) = (0.0, Vector3::zeros(), Matrix3::zeros());
    for k in 0..8 {
        let (s, [a, b, c]) = octant(k, plus, minus);
        let (mut v_o, mut f_o, mut s_o) = (0.0, Vector3::zeros(), Matrix3::zeros());
        for (phi, w_phi) in two_panels(&rule, 0.0, (b / a).atan(), FRAC_PI_2) {
            let (sp, cp) = phi.sin_cos();
            let rxy = pnorm(cp / a, sp / b, p);
            for (theta, w_theta) in two_panels(&rule, 0.0, (1.0 / (c * rxy)).atan(), FRAC_PI_2) {
                let (st, ct) = theta.sin_cos();
                let rho = 1.0 / pnorm(st * rxy, ct / c, q);
                let u = Vector3::new(s[0] * st * cp, s[1] * st * sp, s[2] * ct);
                let w3 = w_phi * w_theta * st * rho.powi(3);
                v_o += w3 / 3.0;
                f_o += u * (w3 * rho / 4.0);
                s_o += u * u.transpose() * (w3 * rho * rho / 5.0);
            }
        }
        vol += v_o;
        first += f_o;
        second += s_o;
    }
    Reference::from_moments(vol, first, second, plus.iter().chain(&minus).fold(0.0, |m: f64, &r| m.max(r)))
}

/// Closed form for eight octant pieces whose unit octant (half-lengths 1) has volume `v`, first
/// moment `f`, second moments `s2` (`∫u²`) and `sxy` (`∫uv`), all the same on every axis.
fn closed_form(plus: [f64; 3], minus: [f64; 3], v: f64, f: f64, s2: f64, sxy: f64) -> Reference {
    let (mut vol, mut first, mut second) = (0.0, Vector3::zeros(), Matrix3::zeros());
    for k in 0..8 {
        let (s, r) = octant(k, plus, minus);
        let jac = r[0] * r[1] * r[2];
        vol += jac * v;
        for i in 0..3 {
            first[i] += jac * s[i] * r[i] * f;
            for j in 0..3 {
                let m = if i == j { s2 } else { sxy };
                second[(i, j)] += jac * s[i] * r[i] * s[j] * r[j] * m;
            }
        }
    }
    Reference::from_moments(vol, first, second, plus.iter().chain(&minus).fold(0.0, |m: f64, &r| m.max(r)))
}

/// Eight half-ellipsoid octants (`eps1 = eps2 = 1`); unit-ball octant: `π/6`, `π/16`, `π/30`, `1/15`.
fn poly_ellipsoid(plus: [f64; 3], minus: [f64; 3]) -> Reference {
    closed_form(plus, minus, PI / 6.0, PI / 16.0, PI / 30.0, 1.0 / 15.0)
}

/// Eight tetrahedra (`eps1 = eps2 = 2`); unit simplex: `1/6`, `1/24`, `1/60`, `1/120`.
fn poly_octahedron(plus: [f64; 3], minus: [f64; 3]) -> Reference {
    closed_form(plus, minus, 1.0 / 6.0, 1.0 / 24.0, 1.0 / 60.0, 1.0 / 120.0)
}

// ---------------------------------------------------------------------------------------------
// Comparison.

/// Relative errors of the crate's mass properties against a reference.
#[derive(Clone, Copy, Debug, Default)]
struct Errors {
    /// `|ΔV| / V`.
    volume: f64,
    /// `max |Δc_i| / L`, `L` the largest half-length.
    centre: f64,
    /// `max |ΔI_ij| / max |I_ij|` over all nine entries.
    inertia: f64,
    /// `max |Δλ_k| / λ_k` over the sorted principal moments.
    moments: f64,
    /// Off-diagonal of `Rᵀ I_ref R` over `max |I_ij|`: how well the crate's frame diagonalises the reference.
    frame: f64,
}

impl Errors {
    fn max(self, o: Errors) -> Errors {
        Errors {
            volume: self.volume.max(o.volume),
            centre: self.centre.max(o.centre),
            inertia: self.inertia.max(o.inertia),
            moments: self.moments.max(o.moments),
            frame: self.frame.max(o.frame),
        }
    }
    fn worst(&self) -> f64 {
        self.volume.max(self.centre).max(self.inertia).max(self.moments).max(self.frame)
    }
}

fn sorted(v: impl IntoIterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = v.into_iter().collect();
    v.sort_by(f64::total_cmp);
    v
}

fn compare(mp: &MassProperties, r: &Reference) -> Errors {
    let scale = r.inertia.amax();
    let ref_moments = sorted(SymmetricEigen::new(r.inertia).eigenvalues.iter().copied());
    let moments = sorted(mp.principal_moments.iter().copied());
    let rot = mp.rotation.to_rotation_matrix().into_inner();
    Errors {
        volume: (mp.volume - r.volume).abs() / r.volume,
        centre: (mp.centre - r.centre).amax() / r.length,
        inertia: (mp.inertia - r.inertia).amax() / scale,
        moments: moments.iter().zip(&ref_moments).map(|(a, b)| (a - b).abs() / b).fold(0.0, f64::max),
        frame: off_diagonal(&(rot.transpose() * r.inertia * rot)) / scale,
    }
}

/// Internal consistency of the crate's principal frame: proper rotation, `Rᵀ I R = diag(moments)`.
fn check_frame(name: &str, mp: &MassProperties) -> f64 {
    let rot = mp.rotation.to_rotation_matrix().into_inner();
    let scale = mp.inertia.amax();
    assert!((mp.rotation.quaternion().norm() - 1.0).abs() < 1e-12, "{name}: quaternion not unit");
    assert!((rot.transpose() * rot - Matrix3::identity()).amax() < 1e-12, "{name}: R not orthogonal");
    assert!((rot.determinant() - 1.0).abs() < 1e-12, "{name}: R not proper");
    let d = rot.transpose() * mp.inertia * rot;
    let err = (d - Matrix3::from_diagonal(&mp.principal_moments)).amax() / scale;
    assert!(err < TOL_FRAME, "{name}: Rᵀ I R differs from diag(principal_moments) by {err:e}\n{d}");
    assert!((mp.inertia - mp.inertia.transpose()).amax() <= 1e-15 * scale, "{name}: inertia not symmetric");
    err
}

// ---------------------------------------------------------------------------------------------
// Shapes.

#[derive(Clone, Copy, Debug)]
enum Kind {
    Super,
    Poly,
    /// `from_principal(l, e)`; `plus = l e`, `minus = l (1 - e)` (Eq. 9).
    Principal([f64; 3], [f64; 3]),
}

#[derive(Clone, Copy, Debug)]
struct Case {
    name: &'static str,
    kind: Kind,
    plus: [f64; 3],
    minus: [f64; 3],
    eps1: f64,
    eps2: f64,
}

impl Case {
    fn props(&self) -> MassProperties {
        let (p, m) = (self.plus, self.minus);
        match self.kind {
            Kind::Super => {
                assert_eq!(p, m);
                *Superellipsoid::new(p[0], p[1], p[2], self.eps1, self.eps2).unwrap().mass_properties()
            }
            Kind::Poly => *PolySuperellipsoid::new([p[0], m[0]], [p[1], m[1]], [p[2], m[2]], self.eps1, self.eps2)
                .unwrap()
                .mass_properties(),
            Kind::Principal(l, e) => {
                *PolySuperellipsoid::from_principal(l, e, self.eps1, self.eps2).unwrap().mass_properties()
            }
        }
    }
    fn reference(&self, n: usize) -> Reference {
        quadrature(self.plus, self.minus, self.eps1, self.eps2, n)
    }
    /// Asymmetric on at least two axes, so the shape-frame inertia has products of inertia.
    fn expects_products(&self) -> bool {
        (0..3).filter(|&i| self.plus[i] != self.minus[i]).count() >= 2
    }
}

fn sup(name: &'static str, r: [f64; 3], eps1: f64, eps2: f64) -> Case {
    Case { name, kind: Kind::Super, plus: r, minus: r, eps1, eps2 }
}

/// `rxyz = [rx+, rx-, ry+, ry-, rz+, rz-]`.
fn poly(name: &'static str, rxyz: [f64; 6], eps1: f64, eps2: f64) -> Case {
    let [xp, xm, yp, ym, zp, zm] = rxyz;
    Case { name, kind: Kind::Poly, plus: [xp, yp, zp], minus: [xm, ym, zm], eps1, eps2 }
}

fn principal(name: &'static str, l: [f64; 3], e: [f64; 3], eps1: f64, eps2: f64) -> Case {
    let plus = [0, 1, 2].map(|i| l[i] * e[i]);
    let minus = [0, 1, 2].map(|i| l[i] * (1.0 - e[i]));
    Case { name, kind: Kind::Principal(l, e), plus, minus, eps1, eps2 }
}

const FIG6: [f64; 6] = [1.0, 0.5, 0.8, 0.9, 0.4, 0.6];
const SKEW: [f64; 6] = [1.0, 0.3, 0.8, 0.2, 0.5, 1.1];

fn cases() -> Vec<Case> {
    let p1 = FIG6.map(|r| 0.08 * r);
    vec![
        sup("sphere", [1.0; 3], 1.0, 1.0),
        sup("small sphere", [0.05; 3], 1.0, 1.0),
        sup("ellipsoid", [1.0, 1.5, 2.0], 1.0, 1.0),
        sup("prolate ellipsoid 5:1", [0.2, 0.2, 1.0], 1.0, 1.0),
        sup("box-like 0.1/0.1", [1.0, 1.5, 2.0], 0.1, 0.1),
        sup("blocky 0.25/0.4", [1.0, 0.8, 0.6], 0.25, 0.4),
        sup("pointy 1.9/1.9", [1.0, 1.5, 2.0], 1.9, 1.9),
        sup("pointy 1.5/1.7", [0.7, 1.0, 0.5], 1.5, 1.7),
        sup("mixed 0.1/1.9", [1.0, 1.5, 2.0], 0.1, 1.9),
        sup("mixed 1.9/0.1", [1.0, 1.5, 2.0], 1.9, 0.1),
        sup("mixed 0.4/1.5", [1.0, 0.5, 0.8], 0.4, 1.5),
        sup("elongated 5:1 blocky", [5.0, 1.0, 1.0], 0.3, 0.3),
        sup("flat 1:5 disc", [1.0, 1.0, 0.2], 1.2, 0.6),
        poly("Fig. 6a 0.4/1.5", FIG6, 0.4, 1.5),
        poly("Fig. 6b 1/1", FIG6, 1.0, 1.0),
        poly("Fig. 6c 1.5/1.5", FIG6, 1.5, 1.5),
        poly("P1 bench 1/1", p1, 1.0, 1.0),
        poly("P1 bench 0.4/1.5", p1, 0.4, 1.5),
        poly("skewed 1/1", SKEW, 1.0, 1.0),
        poly("skewed blocky 0.2/0.3", SKEW, 0.2, 0.3),
        poly("skewed pointy 1.9/1.8", SKEW, 1.9, 1.8),
        poly("skewed mixed 0.1/1.9", SKEW, 0.1, 1.9),
        poly("skewed mixed 1.9/0.1", SKEW, 1.9, 0.1),
        poly("elongated skewed 5:1", [4.0, 1.0, 0.5, 0.3, 0.6, 0.4], 0.6, 0.9),
        poly("egg (x only)", [1.0, 0.4, 0.7, 0.7, 0.6, 0.6], 1.0, 0.8),
        poly("symmetric poly", [1.0, 1.0, 1.5, 1.5, 2.0, 2.0], 0.3, 1.6),
        principal("Eq. 9 principal", [1.0, 0.4, 0.6], [0.8, 0.25, 0.7], 0.7, 1.3),
        principal("Eq. 9 blocky", [2.0, 1.0, 1.5], [0.25, 0.7, 0.35], 0.15, 0.35),
    ]
}

// ---------------------------------------------------------------------------------------------
// Tests of the reference itself.

#[test]
fn gauss_legendre_rules_are_exact() {
    for n in [1, 2, 5, 16, 64, 128] {
        let rule = gauss_legendre(n);
        for k in 0..2 * n {
            let s: f64 = rule.iter().map(|&(t, w)| w * t.powi(k as i32)).sum();
            assert!((s * (k as f64 + 1.0) - 1.0).abs() < 1e-13, "n = {n}, degree {k}: {s}");
        }
    }
    // The graded rule absorbs endpoint powers such as t^(2/1.9) (from |x|^(2/eps) at eps = 1.9), and
    // even a singular derivative.
    for (a, tol) in [(1.05, 1e-15), (0.05, 1e-11)] {
        let s: f64 = graded_rule(ORDER).iter().map(|&(t, w)| w * (t.powf(a) + (1.0 - t).powf(a))).sum();
        assert!((s * (a + 1.0) / 2.0 - 1.0).abs() < tol, "t^{a}: {s}");
    }
}

/// Largest relative difference between two references (volume, centre over length, inertia entries).
fn ref_diff(a: &Reference, b: &Reference) -> f64 {
    let dv = (a.volume - b.volume).abs() / b.volume;
    let dc = (a.centre - b.centre).amax() / b.length;
    let di = (a.inertia - b.inertia).amax() / b.inertia.amax();
    dv.max(dc).max(di)
}

#[test]
fn quadrature_matches_closed_forms() {
    let r = 0.7;
    let sphere = quadrature([r; 3], [r; 3], 1.0, 1.0, ORDER);
    let v = 4.0 / 3.0 * PI * r.powi(3);
    assert!((sphere.volume / v - 1.0).abs() < 1e-13, "{sphere:?}");
    assert!((sphere.inertia - Matrix3::identity() * (0.4 * v * r * r)).amax() < 1e-13 * v * r * r, "{sphere:?}");
    assert!(sphere.centre.amax() < 1e-14);

    let (a, b, c) = (1.0, 1.5, 2.0);
    let ell = quadrature([a, b, c], [a, b, c], 1.0, 1.0, ORDER);
    let v = 4.0 / 3.0 * PI * a * b * c;
    let i = Matrix3::from_diagonal(&Vector3::new(b * b + c * c, a * a + c * c, a * a + b * b)) * (v / 5.0);
    assert!((ell.volume / v - 1.0).abs() < 1e-13);
    assert!((ell.inertia - i).amax() < 1e-13 * i.amax(), "{}\n{}", ell.inertia, i);

    // Asymmetric octants with products of inertia: half-ellipsoids (eps = 1) and tetrahedra (eps = 2).
    for rxyz in [FIG6, SKEW, [4.0, 1.0, 0.5, 0.3, 0.6, 0.4]] {
        let c = poly(" ", rxyz, 1.0, 1.0);
        let ellipsoids = quadrature(c.plus, c.minus, 1.0, 1.0, ORDER);
        let exact = poly_ellipsoid(c.plus, c.minus);
        assert!(exact.max_off_diagonal() > 1e-3);
        let d = ref_diff(&ellipsoids, &exact);
        assert!(d < 1e-12, "{rxyz:?} eps 1: {d:e}");
        let tetrahedra = quadrature(c.plus, c.minus, 2.0, 2.0, ORDER);
        let exact = poly_octahedron(c.plus, c.minus);
        assert!(exact.max_off_diagonal() > 1e-3);
        let d = ref_diff(&tetrahedra, &exact);
        assert!(d < 1e-12, "{rxyz:?} eps 2: {d:e}");
    }
}

#[test]
fn quadrature_converges() {
    // The hardest integrands: the sharpest creases (eps 0.1) and endpoint powers (eps 1.9).
    let hard = [
        sup(" ", [1.0, 1.5, 2.0], 0.1, 0.1),
        sup(" ", [1.0, 1.5, 2.0], 0.1, 1.9),
        sup(" ", [1.0, 1.5, 2.0], 1.9, 0.1),
        sup(" ", [5.0, 1.0, 1.0], 1.9, 1.9),
        poly(" ", SKEW, 0.1, 0.1),
        poly(" ", SKEW, 0.1, 1.9),
        poly(" ", SKEW, 1.9, 0.1),
        poly(" ", [4.0, 1.0, 0.5, 0.3, 0.6, 0.4], 0.1, 0.1),
    ];
    for c in hard {
        let d = ref_diff(&c.reference(ORDER), &c.reference(2 * ORDER));
        println!("order {ORDER} vs {}: {d:.1e}  {c:?}", 2 * ORDER);
        assert!(d < 1e-10, "{c:?}: order {ORDER} vs {} differ by {d:e}", 2 * ORDER);
    }
}

// ---------------------------------------------------------------------------------------------
// The crate against the reference.

#[test]
fn mass_properties_match_quadrature() {
    let start = Instant::now();
    let cases = cases();
    assert!(cases.len() >= 20);
    let mut worst = Errors::default();
    let mut worst_frame = 0.0_f64;
    for c in &cases {
        let mp = c.props();
        let r = c.reference(ORDER);
        let e = compare(&mp, &r);
        let f = check_frame(c.name, &mp);
        println!(
            "{:<24} V {:.1e}  c {:.1e}  I {:.1e}  λ {:.1e}  frame {:.1e}  self {:.1e}  products {:.2e}",
            c.name,
            e.volume,
            e.centre,
            e.inertia,
            e.moments,
            e.frame,
            f,
            r.max_off_diagonal()
        );
        assert!(e.worst() < TOL, "{}: {e:?}\ncrate {mp:?}\nreference {r:?}", c.name);
        worst = worst.max(e);
        worst_frame = worst_frame.max(f);

        let scale = r.inertia.amax();
        if c.expects_products() {
            assert!(r.max_off_diagonal() > 1e-3, "{}: products of inertia negligible: {}", c.name, r.inertia);
            assert!(off_diagonal(&mp.inertia) > 1e-3 * scale, "{}: crate inertia is diagonal", c.name);
            assert!(mp.rotation.angle() > 1e-3, "{}: principal frame is the shape frame", c.name);
        } else {
            assert!(r.max_off_diagonal() < 1e-12, "{}: {}", c.name, r.inertia);
            assert!(off_diagonal(&mp.inertia) < 1e-12 * scale, "{}: {}", c.name, mp.inertia);
        }
        if c.plus == c.minus {
            assert!(mp.centre.amax() < 1e-14 * r.length, "{}: centre {}", c.name, mp.centre);
        } else {
            // Shifted centre: also relative to its own size.
            let d = (mp.centre - r.centre).norm() / r.centre.norm();
            assert!(r.centre.norm() > 1e-2 * r.length && d < TOL, "{}: centre {} vs {}", c.name, mp.centre, r.centre);
        }
    }
    println!("max over {} shapes: {worst:?}, frame self-consistency {worst_frame:.1e}", cases.len());
    println!("{:.2} s", start.elapsed().as_secs_f64());
}

#[test]
fn random_shapes_match_quadrature() {
    let mut rng = Pcg64::seed_from_u64(20_240_917);
    let mut worst = Errors::default();
    for _ in 0..40 {
        let rxyz: [f64; 6] = std::array::from_fn(|_| rng.random_range(0.1..1.0));
        let c = poly("random", rxyz, rng.random_range(0.1..=1.9), rng.random_range(0.1..=1.9));
        let mp = c.props();
        let e = compare(&mp, &c.reference(ORDER));
        check_frame("random", &mp);
        assert!(e.worst() < TOL, "{c:?}: {e:?}");
        worst = worst.max(e);
    }
    println!("max over 40 random shapes: {worst:?}");
}

#[test]
fn poly_with_equal_halves_is_the_superellipsoid() {
    for (r, e1, e2) in [([1.0, 1.5, 2.0], 0.3, 1.7), ([0.2, 0.2, 1.0], 1.0, 1.0), ([5.0, 1.0, 1.0], 1.9, 0.1)] {
        let s = *Superellipsoid::new(r[0], r[1], r[2], e1, e2).unwrap().mass_properties();
        let p = poly(" ", [r[0], r[0], r[1], r[1], r[2], r[2]], e1, e2).props();
        assert!((s.volume - p.volume).abs() < 1e-14 * s.volume);
        assert!((s.inertia - p.inertia).amax() < 1e-14 * s.inertia.amax());
        assert!((p.centre).amax() < 1e-14);
    }
}

/// The comparison fails for plausible wrong implementations (mirrored octants, swapped exponents,
/// geometric instead of mass centre, wrong products of inertia, wrong principal frame).
#[test]
fn comparison_detects_wrong_properties() {
    let fails = |what: &str, e: f64| {
        println!("{what}: {e:.1e}");
        assert!(e > 10.0 * TOL, "{what} not detected: {e:e}");
    };
    for c in [poly(" ", SKEW, 0.4, 1.5), poly(" ", FIG6.map(|r| 0.08 * r), 1.0, 1.0)] {
        let r = c.reference(ORDER);
        let good = c.props();
        assert!(compare(&good, &r).worst() < TOL);

        let mut mirrored = c;
        mirrored.plus[0] = c.minus[0];
        mirrored.minus[0] = c.plus[0];
        let e = compare(&mirrored.props(), &r);
        fails("rx+ <-> rx-: centre", e.centre);
        fails("rx+ <-> rx-: inertia", e.inertia);

        let swapped = Case { eps1: c.eps2, eps2: c.eps1, ..c };
        if c.eps1 != c.eps2 {
            fails("eps1 <-> eps2", compare(&swapped.props(), &r).volume);
        }

        let cc = good.centre;
        let shift = (Matrix3::identity() * cc.norm_squared() - cc * cc.transpose()) * good.volume;
        let about_origin = MassProperties { inertia: good.inertia + shift, ..good };
        fails("inertia about the geometric centre", compare(&about_origin, &r).inertia);
        fails(
            "centre at the geometric centre",
            compare(&MassProperties { centre: Vector3::zeros(), ..good }, &r).centre,
        );

        let diag = MassProperties { inertia: Matrix3::from_diagonal(&good.inertia.diagonal()), ..good };
        fails("products of inertia dropped", compare(&diag, &r).inertia);
        let flipped = Matrix3::from_fn(|i, j| if i == j { good.inertia[(i, j)] } else { -good.inertia[(i, j)] });
        fails(
            "products of inertia with the wrong sign",
            compare(&MassProperties { inertia: flipped, ..good }, &r).inertia,
        );

        let identity = MassProperties { rotation: nalgebra::UnitQuaternion::identity(), ..good };
        fails("identity principal frame", compare(&identity, &r).frame);
        let inverse = MassProperties { rotation: good.rotation.inverse(), ..good };
        fails("inverted principal frame", compare(&inverse, &r).frame);

        let e = compare(&MassProperties { volume: good.volume * (1.0 + 1e-5), ..good }, &r);
        assert!(e.volume > TOL, "volume off by 1e-5 not detected");
        let moments = MassProperties { principal_moments: good.principal_moments * (1.0 + 1e-5), ..good };
        assert!(compare(&moments, &r).moments > TOL, "moments off by 1e-5 not detected");
    }
}

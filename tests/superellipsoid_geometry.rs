//! Geometry of superellipsoids (Eq. 6) and poly-superellipsoids (Eqs. 7–9): mass properties against
//! an independent quadrature, the support function (Eqs. 22–24, 37) against brute-force
//! maximisation over a dense sampling of the surface, the exact AABB of rotated shapes, normals,
//! principal curvatures and the constructors' errors.
//!
//! The references here are written independently of the crate's formulas: the surface is sampled
//! with this file's own copy of the parametric map Eq. (22); the mass properties come from a
//! tanh–sinh (double-exponential) quadrature of the radial map `x = ρ s(θ, φ)` with its Jacobian
//! `ρ² |det(s, s_θ, s_φ)|`, octant by octant on the actual half-lengths (no Beta functions, no octant
//! scaling algebra); curvatures are checked against closed forms (sphere, ellipsoid) and against the
//! first and second fundamental forms of the parametric surface by finite differences.

use nalgebra::Matrix3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::f64::consts::{FRAC_PI_2, PI};
use sudodem::error::SimError;
use sudodem::math::{Quat, Real, Vec3};
use sudodem::shape::mass::{beta, gamma};
use sudodem::shape::{MassProperties, PolySuperellipsoid, PolySuperellipsoidSpec, PrincipalCurvatures, Superellipsoid};
#[allow(unused_imports)]
use sudodem::shape::{ShapeGeometry, Solid, SupportMap};

// ---------------------------------------------------------------------------------------------
// A common view of the two shapes.

#[derive(Clone)]
enum Sh {
    S(Superellipsoid),
    P(PolySuperellipsoid),
}

impl std::fmt::Debug for Sh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (e1, e2) = self.eps();
        match self {
            Sh::S(s) => write!(f, "Superellipsoid(r=({}, {}, {}), eps=({e1}, {e2}))", s.rx(), s.ry(), s.rz()),
            Sh::P(p) => {
                write!(f, "PolySuperellipsoid(rx={:?}, ry={:?}, rz={:?}, eps=({e1}, {e2}))", p.rx(), p.ry(), p.rz())
            }
        }
    }
}

impl Sh {
    fn se(rx: Real, ry: Real, rz: Real, e1: Real, e2: Real) -> Sh {
        Sh::S(Superellipsoid::new(rx, ry, rz, e1, e2).unwrap())
    }
    fn pse(r: [Real; 6], e1: Real, e2: Real) -> Sh {
        Sh::P(PolySuperellipsoid::new([r[0], r[1]], [r[2], r[3]], [r[4], r[5]], e1, e2).unwrap())
    }
    fn plus(&self) -> Vec3 {
        match self {
            Sh::S(s) => s.radii(),
            Sh::P(p) => p.radii_plus(),
        }
    }
    fn minus(&self) -> Vec3 {
        match self {
            Sh::S(s) => s.radii(),
            Sh::P(p) => p.radii_minus(),
        }
    }
    fn eps(&self) -> (Real, Real) {
        match self {
            Sh::S(s) => (s.eps1(), s.eps2()),
            Sh::P(p) => (p.eps1(), p.eps2()),
        }
    }
    fn size(&self) -> Real {
        self.plus().max().max(self.minus().max())
    }
    fn support(&self, d: &Vec3) -> Vec3 {
        match self {
            Sh::S(s) => s.support(d),
            Sh::P(p) => p.support(d),
        }
    }
    fn f(&self, x: &Vec3) -> Real {
        match self {
            Sh::S(s) => s.inside_outside(x),
            Sh::P(p) => p.inside_outside(x),
        }
    }
    fn normal(&self, x: &Vec3) -> Vec3 {
        match self {
            Sh::S(s) => s.normal(x),
            Sh::P(p) => p.normal(x),
        }
    }
    fn curv(&self, x: &Vec3) -> PrincipalCurvatures {
        match self {
            Sh::S(s) => s.curvatures(x),
            Sh::P(p) => p.curvatures(x),
        }
    }
    fn angles(&self, n: &Vec3) -> (Real, Real) {
        match self {
            Sh::S(s) => s.normal_angles(n),
            Sh::P(p) => p.normal_angles(n),
        }
    }
    fn surface_point(&self, t: Real, p: Real) -> Vec3 {
        match self {
            Sh::S(s) => s.surface_point(t, p),
            Sh::P(ps) => ps.surface_point(t, p),
        }
    }
    fn aabb(&self, pos: &Vec3, ori: &Quat) -> (Vec3, Vec3) {
        // The box of the shape frame placed at `pos`, `ori` (the shapes' `aabb` takes the body's
        // mass-centre state instead).
        let b = match self {
            Sh::S(s) => sudodem::bounding_volume::aabb_from_support(|d| s.support(d), pos, ori),
            Sh::P(p) => sudodem::bounding_volume::aabb_from_support(|d| p.support(d), pos, ori),
        };
        (b.min, b.max)
    }
    fn mass(&self) -> MassProperties {
        match self {
            Sh::S(s) => *s.mass_properties(),
            Sh::P(p) => *p.mass_properties(),
        }
    }
    /// This file's own parametric surface, Eq. (22) with the half-lengths of Eq. (8).
    fn param(&self, t: Real, p: Real) -> Vec3 {
        let (e1, e2) = self.eps();
        let (pl, mi) = (self.plus(), self.minus());
        let r = |i: usize, v: Real| if v >= 0.0 { pl[i] } else { mi[i] };
        let (ct, st, cp, sp) = (t.cos(), t.sin(), p.cos(), p.sin());
        let sg = |v: Real| if v < 0.0 { -1.0 } else { 1.0 };
        Vec3::new(
            sg(ct) * r(0, ct) * ct.abs().powf(e1) * cp.abs().powf(e2),
            sg(st) * r(1, st) * st.abs().powf(e1) * cp.abs().powf(e2),
            sg(sp) * r(2, sp) * sp.abs().powf(e2),
        )
    }
}

fn shapes_for_geometry() -> Vec<Sh> {
    vec![
        Sh::se(1.0, 1.0, 1.0, 1.0, 1.0),
        Sh::se(1.0, 1.5, 2.0, 0.4, 1.5),
        Sh::se(0.5, 0.7, 1.2, 0.1, 1.9),
        Sh::se(2.0, 1.0, 0.6, 1.9, 0.1),
        Sh::se(1.0, 1.0, 1.0, 0.1, 0.1),
        Sh::se(0.3, 1.5, 0.3, 1.9, 1.9),
        Sh::pse([1.0, 0.5, 0.8, 0.9, 0.4, 0.6], 0.4, 1.5),
        Sh::pse([1.0, 0.5, 0.8, 0.9, 0.4, 0.6], 1.0, 1.0),
        Sh::pse([1.0, 0.3, 0.7, 0.2, 0.5, 0.9], 0.2, 0.8),
        Sh::pse([1.0, 0.3, 0.7, 0.2, 0.5, 0.9], 1.9, 0.1),
    ]
}

fn random_unit(rng: &mut Pcg64) -> Vec3 {
    loop {
        let v = Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let n = v.norm();
        if n > 1e-3 && n <= 1.0 {
            return v / n;
        }
    }
}

fn random_quat(rng: &mut Pcg64) -> Quat {
    loop {
        let q = nalgebra::Quaternion::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = q.norm();
        if n > 1e-3 && n <= 1.0 {
            return Quat::from_quaternion(q);
        }
    }
}

fn special_dirs() -> Vec<Vec3> {
    let mut v = Vec::new();
    for s in [1.0, -1.0] {
        v.push(Vec3::new(s, 0.0, 0.0));
        v.push(Vec3::new(0.0, s, 0.0));
        v.push(Vec3::new(0.0, 0.0, s));
        v.push(Vec3::new(s, s, 0.0).normalize());
        v.push(Vec3::new(s, 0.0, -s).normalize());
        v.push(Vec3::new(0.0, -s, s).normalize());
        v.push(Vec3::new(s, -s, s).normalize());
        v.push(Vec3::new(1e-9 * s, 1.0, 0.0).normalize());
    }
    v
}

// ---------------------------------------------------------------------------------------------
// Gamma / Beta.

#[test]
#[allow(clippy::excessive_precision)]
fn gamma_and_beta_match_known_values() {
    let cases = [
        (0.5, PI.sqrt()),
        (1.0, 1.0),
        (5.0, 24.0),
        (2.5, 1.329_340_388_179_137_1),
        (1.0 / 3.0, 2.678_938_534_707_747_6),
        (0.25, 3.625_609_908_221_908_3),
        (0.05, 19.470_085_311_255_51),
        (4.75, 16.586_206_539_225_937),
    ];
    for (x, g) in cases {
        let rel = (gamma(x) - g).abs() / g;
        assert!(rel < 1e-13, "Gamma({x}) = {} vs {g}: rel {rel:e}", gamma(x));
    }
    // B(a, b) = ∫_0^1 t^(a-1) (1-t)^(b-1) dt for integer-friendly cases, and B(1/2,1/2) = π.
    assert!((beta(0.5, 0.5) - PI).abs() < 1e-14);
    assert!((beta(2.0, 3.0) - 1.0 / 12.0).abs() < 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Mass properties against an independent quadrature.

/// Tanh–sinh nodes on `[0, L]`: (distance to 0, distance to L, weight), both distances computed
/// without cancellation so that endpoint singularities of the Jacobian are resolved.
fn tanh_sinh(len: Real, h: Real, tmax: Real) -> Vec<(Real, Real, Real)> {
    let n = (tmax / h).ceil() as i64;
    let mut out = Vec::new();
    for k in -n..=n {
        let t = k as Real * h;
        let y = FRAC_PI_2 * t.abs().sinh();
        let e = (-2.0 * y).exp();
        let one_minus = 2.0 * e / (1.0 + e); // 1 - tanh(y)
        let one_plus = 2.0 - one_minus; // 1 + tanh(y)
        let w = h * FRAC_PI_2 * t.cosh() * 4.0 * e / ((1.0 + e) * (1.0 + e));
        let (lo, hi) = if t >= 0.0 { (one_plus, one_minus) } else { (one_minus, one_plus) };
        out.push((0.5 * len * lo, 0.5 * len * hi, 0.5 * len * w));
    }
    out
}

/// Volume, first moments and second moments of the shape by quadrature of the radial map.
fn integrate(sh: &Sh, h: Real) -> (Real, Vec3, Matrix3<Real>) {
    let (e1, e2) = sh.eps();
    let nodes = tanh_sinh(FRAC_PI_2, h, 5.3);
    // Per-node powers: (c^e1, s^e1, c^(e1-1), s^(e1-1), c, s) and the same for φ with e2.
    let pre = |e: Real| -> Vec<[Real; 7]> {
        nodes
            .iter()
            .map(|&(lo, hi, w)| {
                let c = hi.sin(); // cos of the angle
                let s = lo.sin(); // sin of the angle
                [c.powf(e), s.powf(e), c.powf(e - 1.0), s.powf(e - 1.0), c, s, w]
            })
            .collect()
    };
    let th = pre(e1);
    let ph = pre(e2);
    let (pl, mi) = (sh.plus(), sh.minus());
    let mut vol = 0.0;
    let mut first = Vec3::zeros();
    let mut second = Matrix3::zeros();
    for sx in [1.0, -1.0] {
        for sy in [1.0, -1.0] {
            for sz in [1.0, -1.0] {
                let sig = Vec3::new(sx, sy, sz);
                let r = |i: usize| if sig[i] > 0.0 { pl[i] } else { mi[i] };
                let (rx, ry, rz) = (r(0), r(1), r(2));
                let (mut v0, mut v1, mut v2) = (0.0, Vec3::zeros(), Matrix3::zeros());
                for a in &th {
                    let [ce, se, cem, sem, c, s, wt] = *a;
                    for b in &ph {
                        let [cce, sse, ccem, ssem, cc, ss, wp] = *b;
                        let p = Vec3::new(rx * ce * cce, ry * se * cce, rz * sse);
                        let dt = Vec3::new(-rx * e1 * cem * s * cce, ry * e1 * sem * c * cce, 0.0);
                        let dp = Vec3::new(-rx * ce * e2 * ccem * ss, -ry * se * e2 * ccem * ss, rz * e2 * ssem * cc);
                        let jac = p.dot(&dt.cross(&dp)).abs();
                        let w = wt * wp * jac;
                        v0 += w / 3.0;
                        let ps = p.component_mul(&sig);
                        v1 += ps * (w / 4.0);
                        v2 += ps * ps.transpose() * (w / 5.0);
                    }
                }
                vol += v0;
                first += v1;
                second += v2;
            }
        }
    }
    (vol, first, second)
}

fn reference_mass(sh: &Sh, h: Real) -> (Real, Vec3, Matrix3<Real>) {
    let (v, f, s) = integrate(sh, h);
    let c = f / v;
    let m = s - c * c.transpose() * v;
    let inertia = Matrix3::identity() * m.trace() - m;
    (v, c, inertia)
}

#[test]
fn mass_properties_match_independent_quadrature() {
    let shapes = vec![
        Sh::se(1.0, 1.0, 1.0, 1.0, 1.0),
        Sh::se(1.0, 1.5, 2.0, 0.4, 1.5),
        Sh::se(0.5, 0.7, 1.2, 0.1, 1.9),
        Sh::se(2.0, 1.0, 0.6, 1.9, 0.1),
        Sh::se(1.0, 1.0, 1.0, 0.1, 0.1),
        Sh::se(0.8, 0.4, 1.1, 1.3, 0.7),
        Sh::pse([1.0, 0.5, 0.8, 0.9, 0.4, 0.6], 0.4, 1.5),
        Sh::pse([1.0, 0.5, 0.8, 0.9, 0.4, 0.6], 1.0, 1.0),
        Sh::pse([1.0, 0.5, 0.8, 0.9, 0.4, 0.6], 1.5, 1.5),
        Sh::pse([1.0, 0.3, 0.7, 0.2, 0.5, 0.9], 0.2, 0.8),
        Sh::pse([1.0, 0.3, 0.7, 0.2, 0.5, 0.9], 1.9, 0.1),
        Sh::pse([1.0, 0.3, 0.7, 0.2, 0.5, 0.9], 1.0, 1.0),
        Sh::P(PolySuperellipsoid::from_principal([2.0, 1.5, 1.0], [0.7, 0.4, 0.55], 0.6, 1.2).unwrap()),
    ];
    let (mut max_v, mut max_c, mut max_i, mut max_p, mut max_q) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    for sh in &shapes {
        let mp = sh.mass();
        let (v, c, inertia) = reference_mass(sh, 1.0 / 24.0);
        // The quadrature itself is converged: halving the step changes nothing at the 1e-10 level.
        let (v2, c2, i2) = reference_mass(sh, 1.0 / 48.0);
        let conv = ((v2 - v) / v).abs().max((i2 - inertia).amax() / inertia.amax());
        assert!(conv < 1e-10 && (c2 - c).amax() < 1e-10 * sh.size(), "{sh:?}: quadrature not converged {conv:e}");
        let ev = ((mp.volume - v) / v).abs();
        let ec = (mp.centre - c).amax() / sh.size();
        let scale = inertia.amax();
        let ei = (mp.inertia - inertia).amax() / scale;
        let mut ediag = 0.0_f64;
        for k in 0..3 {
            ediag = ediag.max(((mp.inertia[(k, k)] - inertia[(k, k)]) / inertia[(k, k)]).abs());
        }
        // Off-diagonal terms that are not negligible must match relatively too.
        let mut eoff = 0.0_f64;
        for (a, b) in [(0, 1), (0, 2), (1, 2)] {
            if inertia[(a, b)].abs() > 1e-4 * scale {
                eoff = eoff.max(((mp.inertia[(a, b)] - inertia[(a, b)]) / inertia[(a, b)]).abs());
            }
        }
        // Principal decomposition: R diag(m) Rᵀ reproduces the reference tensor, R proper.
        let r = mp.rotation.to_rotation_matrix().into_inner();
        let recon = r * Matrix3::from_diagonal(&mp.principal_moments) * r.transpose();
        let ep = (recon - inertia).amax() / scale;
        let orth = (r.transpose() * r - Matrix3::identity()).amax();
        assert!(orth < 1e-12 && (r.determinant() - 1.0).abs() < 1e-12);
        // Principal moments against the reference eigenvalues.
        let mut ref_eig: Vec<Real> = inertia.symmetric_eigenvalues().iter().copied().collect();
        let mut got: Vec<Real> = mp.principal_moments.iter().copied().collect();
        ref_eig.sort_by(Real::total_cmp);
        got.sort_by(Real::total_cmp);
        let eq = (0..3).map(|k| ((got[k] - ref_eig[k]) / ref_eig[k]).abs()).fold(0.0, Real::max);
        eprintln!(
            "{sh:?}\n  V={:.9} c=({:.6},{:.6},{:.6}) I offdiag=({:.3e},{:.3e},{:.3e}) | rel err V {ev:.1e} c {ec:.1e} I {ei:.1e} diag {ediag:.1e} offdiag {eoff:.1e} R·D·Rᵀ {ep:.1e} moments {eq:.1e}",
            mp.volume, mp.centre.x, mp.centre.y, mp.centre.z, inertia[(0, 1)], inertia[(0, 2)], inertia[(1, 2)]
        );
        for (what, e) in [("volume", ev), ("centre", ec), ("inertia", ei), ("diag", ediag), ("offdiag", eoff)] {
            assert!(e < 1e-6, "{sh:?}: {what} rel error {e:e}");
        }
        assert!(ep < 1e-6 && eq < 1e-6, "{sh:?}: principal decomposition error {ep:e} {eq:e}");
        max_v = max_v.max(ev);
        max_c = max_c.max(ec);
        max_i = max_i.max(ei.max(ediag).max(eoff));
        max_p = max_p.max(ep);
        max_q = max_q.max(eq);
        // Symmetric shapes: centre at the origin, diagonal tensor, identity principal rotation.
        if let Sh::S(_) = sh {
            assert!(mp.centre.norm() == 0.0);
            assert!(mp.inertia[(0, 1)] == 0.0 && mp.inertia[(0, 2)] == 0.0 && mp.inertia[(1, 2)] == 0.0);
            assert!(mp.rotation.angle() == 0.0);
        }
    }
    eprintln!(
        "max rel errors over {} shapes: volume {max_v:.2e}, centre {max_c:.2e}, inertia {max_i:.2e}, R·D·Rᵀ {max_p:.2e}, principal moments {max_q:.2e}",
        shapes.len()
    );
}

#[test]
fn sphere_and_asymmetric_poly_superellipsoid_closed_facts() {
    // Unit sphere: V = 4π/3, I = 2/5 V r².
    let s = Superellipsoid::new(1.3, 1.3, 1.3, 1.0, 1.0).unwrap();
    let v = 4.0 / 3.0 * PI * 1.3_f64.powi(3);
    assert!((s.volume() - v).abs() < 1e-13 * v);
    for k in 0..3 {
        assert!((s.mass_properties().inertia[(k, k)] - 0.4 * v * 1.69).abs() < 1e-13 * v);
    }
    // Ellipsoid volume 4π/3 abc, and the cube limit: eps → small gives a volume close to 8 rx ry rz.
    let e = Superellipsoid::new(1.0, 2.0, 0.5, 1.0, 1.0).unwrap();
    assert!((e.volume() - 4.0 / 3.0 * PI).abs() < 1e-13);
    let c = Superellipsoid::new(1.0, 1.0, 1.0, 0.1, 0.1).unwrap();
    assert!(c.volume() > 7.5 && c.volume() < 8.0);

    // Strongly asymmetric poly-superellipsoid: the mass centre is not the geometric centre and the
    // inertia tensor about it is NOT diagonal in the shape frame (products of inertia nonzero).
    let p = PolySuperellipsoid::new([1.0, 0.3], [0.7, 0.2], [0.5, 0.9], 0.2, 0.8).unwrap();
    let mp = p.mass_properties();
    assert!(mp.centre.x > 0.05 && mp.centre.y > 0.05 && mp.centre.z < -0.05, "centre {:?}", mp.centre);
    let sc = mp.inertia.amax();
    for (a, b) in [(0, 1), (0, 2), (1, 2)] {
        assert!(mp.inertia[(a, b)].abs() > 1e-3 * sc, "I[{a}{b}] = {} should not vanish", mp.inertia[(a, b)]);
    }
    assert!(mp.rotation.angle() > 1e-3);
    // Swapping + and - on x mirrors the centre's x and flips the sign of Ixy, Ixz.
    let q = PolySuperellipsoid::new([0.3, 1.0], [0.7, 0.2], [0.5, 0.9], 0.2, 0.8).unwrap();
    let mq = q.mass_properties();
    assert!((mq.centre.x + mp.centre.x).abs() < 1e-14 && (mq.centre.y - mp.centre.y).abs() < 1e-14);
    assert!((mq.inertia[(0, 1)] + mp.inertia[(0, 1)]).abs() < 1e-14 * sc);
    assert!((mq.inertia[(1, 2)] - mp.inertia[(1, 2)]).abs() < 1e-14 * sc);
    // Eq. (9): r+ = l e, r- = l (1 - e).
    let f = PolySuperellipsoid::from_principal([1.3, 0.9, 1.4], [1.0 / 1.3, 0.7 / 0.9, 0.5 / 1.4], 0.2, 0.8).unwrap();
    for (a, b) in [(f.rx(), [1.0, 0.3]), (f.ry(), [0.7, 0.2]), (f.rz(), [0.5, 0.9])] {
        assert!((a[0] - b[0]).abs() < 1e-15 && (a[1] - b[1]).abs() < 1e-15);
    }
}

#[test]
fn body_frame_at_mass_centre_round_trips() {
    let p = PolySuperellipsoid::new([1.0, 0.3], [0.7, 0.2], [0.5, 0.9], 0.2, 0.8).unwrap();
    let mp = p.mass_properties();
    let mut rng = Pcg64::seed_from_u64(7);
    for _ in 0..20 {
        let bpos = Vec3::new(rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0));
        let bori = random_quat(&mut rng);
        let (spos, sori) = mp.shape_pose(&bpos, &bori);
        // The mass centre of the shape, placed in the world, is the body position.
        assert!((spos + sori * mp.centre - bpos).norm() < 1e-13);
        // In the body (principal) frame the inertia tensor is diagonal.
        let rs = sori.to_rotation_matrix().into_inner();
        let rb = bori.to_rotation_matrix().into_inner();
        let world = rs * mp.inertia * rs.transpose();
        let body = rb.transpose() * world * rb;
        assert!((body - Matrix3::from_diagonal(&mp.principal_moments)).amax() < 1e-13 * mp.inertia.amax());
        let (bp2, bo2) = mp.body_pose(&spos, &sori);
        assert!((bp2 - bpos).norm() < 1e-13 && bo2.angle_to(&bori) < 1e-12);
    }
}

// ---------------------------------------------------------------------------------------------
// Support function.

/// Dense sampling of the surface with this file's parametric map: (θ, φ, point). The latitudes are
/// offset by half a step so that the poles (degenerate points of the map) appear once each.
fn sample(sh: &Sh, nt: usize, np: usize) -> Vec<(Real, Real, Vec3)> {
    let mut v = Vec::with_capacity(nt * np + 2);
    v.push((0.0, FRAC_PI_2, sh.param(0.0, FRAC_PI_2)));
    v.push((0.0, -FRAC_PI_2, sh.param(0.0, -FRAC_PI_2)));
    for i in 0..nt {
        let t = 2.0 * PI * i as Real / nt as Real;
        for j in 0..np {
            let p = -FRAC_PI_2 + PI * (j as Real + 0.5) / np as Real;
            v.push((t, p, sh.param(t, p)));
        }
    }
    v
}

/// The `k` samples with the largest `f`, best first.
fn top_samples(pts: &[(Real, Real, Vec3)], f: impl Fn(&Vec3) -> Real, k: usize) -> Vec<(Real, Real, Real)> {
    let mut v: Vec<(Real, Real, Real)> = pts.iter().map(|(t, p, x)| (*t, *p, f(x))).collect();
    v.sort_by(|a, b| b.2.total_cmp(&a.2));
    v.truncate(k);
    v
}

/// Local maximisation of `f(θ, φ)` by a compass search (8 directions) with shrinking steps.
fn refine_max(f: impl Fn(Real, Real) -> Real, t0: Real, p0: Real, step0: Real) -> Real {
    let (mut t, mut p) = (t0, p0);
    let mut best = f(t, p);
    let mut step = step0;
    let dirs = [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0), (1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)];
    while step > 1e-14 {
        let mut improved = false;
        for (dt, dp) in dirs {
            let (tt, pp) = (t + dt * step, (p + dp * step).clamp(-FRAC_PI_2, FRAC_PI_2));
            let v = f(tt, pp);
            if v > best {
                best = v;
                t = tt;
                p = pp;
                improved = true;
            }
        }
        if !improved {
            step *= 0.5;
        }
    }
    best
}

#[test]
fn support_is_the_maximiser_and_consistent_with_eqs_22_to_24() {
    let mut rng = Pcg64::seed_from_u64(42);
    let (nt, np) = (360, 181);
    let (mut max_gap, mut max_ref, mut max_f, mut max_ang, mut max_par) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    let mut beaten = 0.0_f64;
    for sh in shapes_for_geometry() {
        let pts = sample(&sh, nt, np);
        let size = sh.size();
        let mut dirs = special_dirs();
        dirs.extend((0..40).map(|_| random_unit(&mut rng)));
        for d in dirs {
            let s = sh.support(&d);
            let hs = d.dot(&s);
            // On the surface.
            let ef = (sh.f(&s) - 1.0).abs();
            assert!(ef < 1e-12, "{sh:?} d={d:?}: F(support) - 1 = {ef:e}");
            max_f = max_f.max(ef);
            // Outward normal at the support point is the direction.
            let n = sh.normal(&s);
            let ang = n.cross(&d).norm().atan2(n.dot(&d));
            assert!(ang < 1e-9, "{sh:?} d={d:?}: normal at support off by {ang:e} rad");
            max_ang = max_ang.max(ang);
            // Eq. (23) angles fed to Eq. (22) give the same point.
            let (th, ph) = sh.angles(&d);
            let ep = (sh.surface_point(th, ph) - s).norm() / size;
            assert!(ep < 1e-12, "{sh:?} d={d:?}: Eq. 22(Eq. 23(n)) differs from support by {ep:e}");
            max_par = max_par.max(ep);
            // Brute force: no sample beats the support value (beyond round-off) …
            let top = top_samples(&pts, |x| d.dot(x), 6);
            let bv = top[0].2;
            beaten = beaten.max((bv - hs) / size);
            assert!(bv <= hs + 1e-12 * size, "{sh:?} d={d:?}: sample beats support by {:e}", bv - hs);
            // … the best sample is close (sampling tolerance) …
            let gap = (hs - bv) / size;
            assert!(gap < 2e-2, "{sh:?} d={d:?}: sampling gap {gap:e}");
            max_gap = max_gap.max(gap);
            // … and a local refinement of the best samples (multi-start: the poles are degenerate
            // points of the map where a compass search can stall) converges to the support value.
            let rv = top
                .iter()
                .map(|&(t0, p0, _)| refine_max(|t, p| d.dot(&sh.param(t, p)), t0, p0, PI / np as Real))
                .fold(Real::MIN, Real::max);
            let er = (rv - hs) / size;
            assert!(er < 1e-12, "{sh:?} d={d:?}: refined beats support by {er:e}");
            assert!(er > -1e-9, "{sh:?} d={d:?}: refined value {rv} vs support {hs}: {er:e}");
            max_ref = max_ref.max(er.abs());
        }
        // Scale invariance and zero direction.
        let d = Vec3::new(0.3, -0.5, 0.7);
        assert!((sh.support(&(d * 1e-200)) - sh.support(&d)).norm() < 1e-14 * size);
        assert!((sh.support(&(d * 1e200)) - sh.support(&d)).norm() < 1e-14 * size);
        assert_eq!(sh.support(&Vec3::zeros()), Vec3::zeros());
    }
    eprintln!(
        "support: |F-1| max {max_f:.1e}, normal angle max {max_ang:.1e} rad, Eq.22∘23 vs support {max_par:.1e}, \
         sample gap max {max_gap:.1e}, refined-vs-support max {max_ref:.1e}, best sample above support {beaten:.1e} (rel. to size)"
    );
}

#[test]
fn support_of_poly_superellipsoid_selects_octant_half_lengths() {
    // Along the axes the support point is the tip with the half-length of that side (Eq. 24).
    let p = PolySuperellipsoid::new([1.0, 0.5], [0.8, 0.9], [0.4, 0.6], 0.4, 1.5).unwrap();
    let cases = [
        (Vec3::x(), Vec3::new(1.0, 0.0, 0.0)),
        (-Vec3::x(), Vec3::new(-0.5, 0.0, 0.0)),
        (Vec3::y(), Vec3::new(0.0, 0.8, 0.0)),
        (-Vec3::y(), Vec3::new(0.0, -0.9, 0.0)),
        (Vec3::z(), Vec3::new(0.0, 0.0, 0.4)),
        (-Vec3::z(), Vec3::new(0.0, 0.0, -0.6)),
    ];
    for (d, x) in cases {
        assert!((p.support(&d) - x).norm() < 1e-15, "{d:?}: {:?}", p.support(&d));
    }
    // Inside/outside: the centre is inside, points beyond each tip are outside.
    assert!(p.inside_outside(&Vec3::zeros()) < 1.0);
    assert!(p.inside_outside(&Vec3::new(-0.51, 0.0, 0.0)) > 1.0);
    assert!(p.inside_outside(&Vec3::new(-0.49, 0.0, 0.0)) < 1.0);
    assert!((p.inside_outside(&Vec3::new(0.0, -0.9, 0.0)) - 1.0).abs() < 1e-15);
}

// ---------------------------------------------------------------------------------------------
// AABB.

#[test]
fn aabb_of_rotated_shape_matches_brute_force_extremes() {
    let mut rng = Pcg64::seed_from_u64(3);
    let (nt, np) = (360, 181);
    let (mut max_gap, mut max_ref) = (0.0_f64, 0.0_f64);
    for sh in shapes_for_geometry() {
        let pts = sample(&sh, nt, np);
        let size = sh.size();
        for k in 0..6 {
            let ori = if k == 0 { Quat::identity() } else { random_quat(&mut rng) };
            let pos = Vec3::new(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0));
            let (lo, hi) = sh.aabb(&pos, &ori);
            for axis in 0..3 {
                for sign in [1.0, -1.0] {
                    // Extreme of sign * world coordinate over the samples, then refined.
                    let world = |x: &Vec3| sign * (pos + ori * x)[axis];
                    let top = top_samples(&pts, world, 6);
                    let bv = top[0].2;
                    let bound = if sign > 0.0 { hi[axis] } else { -lo[axis] };
                    assert!(bv <= bound + 1e-12 * size, "{sh:?}: sample outside the AABB by {:e}", bv - bound);
                    let gap = (bound - bv) / size;
                    assert!(gap < 2e-2, "{sh:?}: AABB larger than the samples by {gap:e}");
                    max_gap = max_gap.max(gap);
                    let rv = top
                        .iter()
                        .map(|&(t0, p0, _)| refine_max(|t, p| world(&sh.param(t, p)), t0, p0, PI / np as Real))
                        .fold(Real::MIN, Real::max);
                    let er = (rv - bound) / size;
                    assert!(er < 1e-12 && er > -1e-9, "{sh:?} axis {axis} sign {sign}: refined {rv} vs AABB {bound}");
                    max_ref = max_ref.max(er.abs());
                }
            }
        }
        // Unrotated: the box is exactly [-r-, r+] + pos.
        let pos = Vec3::new(0.5, -1.0, 2.0);
        let (lo, hi) = sh.aabb(&pos, &Quat::identity());
        assert!((hi - pos - sh.plus()).amax() < 1e-15 && (pos - lo - sh.minus()).amax() < 1e-15);
    }
    eprintln!("aabb: sample gap max {max_gap:.1e}, refined-vs-AABB max {max_ref:.1e} (rel. to size)");
}

// ---------------------------------------------------------------------------------------------
// Normals and curvatures.

#[test]
fn normal_is_the_normalised_gradient() {
    // Compare with a central finite difference of F at random surface points.
    let mut rng = Pcg64::seed_from_u64(11);
    for sh in shapes_for_geometry() {
        for _ in 0..30 {
            // Away from the coordinate planes, where the gradient varies too fast for a difference
            // quotient (the normal there is checked exactly by the support test).
            let q = rng.random_range(0..4) as Real * FRAC_PI_2;
            let t = q + rng.random_range(0.3..FRAC_PI_2 - 0.3);
            let p = rng.random_range(0.3..FRAC_PI_2 - 0.3) * if rng.random_bool(0.5) { 1.0 } else { -1.0 };
            let x = sh.param(t, p);
            let h = 1e-6 * sh.size();
            let mut g = Vec3::zeros();
            for i in 0..3 {
                let mut a = x;
                let mut b = x;
                a[i] += h;
                b[i] -= h;
                g[i] = (sh.f(&a) - sh.f(&b)) / (2.0 * h);
            }
            let n = sh.normal(&x);
            assert!((n.norm() - 1.0).abs() < 1e-14);
            let ang = n.cross(&g).norm().atan2(n.dot(&g));
            assert!(ang < 1e-5, "{sh:?} at {x:?}: normal vs FD gradient {ang:e}");
        }
    }
}

fn check_curv(c: &PrincipalCurvatures, kmin: Real, kmax: Real, tol: Real, what: &str) {
    let ok = |a: Real, b: Real| if b.is_infinite() { a == b } else { (a - b).abs() <= tol * b.abs().max(1.0) };
    assert!(ok(c.min, kmin) && ok(c.max, kmax), "{what}: got ({}, {}), expected ({kmin}, {kmax})", c.min, c.max);
}

#[test]
fn curvatures_of_sphere_and_ellipsoid_closed_forms() {
    let mut rng = Pcg64::seed_from_u64(5);
    // Sphere-like case: both curvatures 1/r everywhere, including poles and equator points.
    let r = 1.7;
    let s = Sh::se(r, r, r, 1.0, 1.0);
    let mut dirs = special_dirs();
    dirs.extend((0..100).map(|_| random_unit(&mut rng)));
    for d in &dirs {
        let x = s.support(d);
        check_curv(&s.curv(&x), 1.0 / r, 1.0 / r, 1e-12, "sphere");
    }
    // Ellipsoid at its axis tips: at (a,0,0) the curvatures are a/b² and a/c², etc.
    let (a, b, c) = (2.0, 1.3, 0.7);
    let e = Sh::se(a, b, c, 1.0, 1.0);
    for sgn in [1.0, -1.0] {
        check_curv(&e.curv(&Vec3::new(sgn * a, 0.0, 0.0)), a / (b * b), a / (c * c), 1e-13, "ellipsoid x tip");
        check_curv(&e.curv(&Vec3::new(0.0, sgn * b, 0.0)), b / (a * a), b / (c * c), 1e-13, "ellipsoid y tip");
        check_curv(&e.curv(&Vec3::new(0.0, 0.0, sgn * c)), c / (a * a), c / (b * b), 1e-13, "ellipsoid z pole");
    }
    let pc = e.curv(&Vec3::new(a, 0.0, 0.0));
    assert!(pc.dir_min.cross(&Vec3::y()).norm() < 1e-14 && pc.dir_max.cross(&Vec3::z()).norm() < 1e-14);
    // Ellipsoid at general points: Gaussian curvature 1/(a²b²c² Σ(x_i²/a_i⁴)²) and mean curvature
    // (a²+b²+c²-|x|²) / (2 a²b²c² Σ(x_i²/a_i⁴)^(3/2)).
    let mut max_err = 0.0_f64;
    for _ in 0..200 {
        let x = e.support(&random_unit(&mut rng));
        let sum = x.x * x.x / a.powi(4) + x.y * x.y / b.powi(4) + x.z * x.z / c.powi(4);
        let abc2 = (a * b * c).powi(2);
        let kg = 1.0 / (abc2 * sum * sum);
        let km = (a * a + b * b + c * c - x.norm_squared()) / (2.0 * abc2 * sum.powf(1.5));
        let pc = e.curv(&x);
        let (g, m) = (pc.min * pc.max, 0.5 * (pc.min + pc.max));
        let err = ((g - kg) / kg).abs().max(((m - km) / km).abs());
        max_err = max_err.max(err);
        assert!(err < 1e-11, "ellipsoid at {x:?}: K {g} vs {kg}, H {m} vs {km}");
        // Principal directions: tangent, orthogonal.
        let n = e.normal(&x);
        assert!(pc.dir_min.dot(&n).abs() < 1e-12 && pc.dir_max.dot(&n).abs() < 1e-12);
        assert!(pc.dir_min.dot(&pc.dir_max).abs() < 1e-12);
    }
    // Poly-superellipsoid with eps = 1: in each octant, the ellipsoid of that octant's half-lengths.
    let p = Sh::pse([1.0, 0.5, 0.8, 0.9, 0.4, 0.6], 1.0, 1.0);
    for _ in 0..200 {
        let x = p.support(&random_unit(&mut rng));
        let (pl, mi) = (p.plus(), p.minus());
        let ra = Vec3::from_fn(|i, _| if x[i] >= 0.0 { pl[i] } else { mi[i] });
        let sum = (0..3).map(|i| x[i] * x[i] / ra[i].powi(4)).sum::<Real>();
        let abc2 = (ra.x * ra.y * ra.z).powi(2);
        let kg = 1.0 / (abc2 * sum * sum);
        let km = (ra.norm_squared() - x.norm_squared()) / (2.0 * abc2 * sum.powf(1.5));
        let pc = p.curv(&x);
        let err = ((pc.min * pc.max - kg) / kg).abs().max(((0.5 * (pc.min + pc.max) - km) / km).abs());
        max_err = max_err.max(err);
        assert!(err < 1e-11, "poly ellipsoid at {x:?}");
    }
    eprintln!("curvature: ellipsoid closed forms max rel error {max_err:.1e}");
}

/// Principal curvatures from the fundamental forms of this file's parametric map, by 4th-order
/// central differences.
fn fd_curvatures(sh: &Sh, t: Real, p: Real) -> (Real, Real) {
    let h = 1e-3;
    let d1 = |f: &dyn Fn(Real) -> Vec3, x: Real| -> Vec3 {
        (f(x - 2.0 * h) - f(x + 2.0 * h) + (f(x + h) - f(x - h)) * 8.0) / (12.0 * h)
    };
    let d2 = |f: &dyn Fn(Real) -> Vec3, x: Real| -> Vec3 {
        (-f(x - 2.0 * h) - f(x + 2.0 * h) + (f(x + h) + f(x - h)) * 16.0 - f(x) * 30.0) / (12.0 * h * h)
    };
    let xt = d1(&|tt| sh.param(tt, p), t);
    let xp = d1(&|pp| sh.param(t, pp), p);
    let xtt = d2(&|tt| sh.param(tt, p), t);
    let xpp = d2(&|pp| sh.param(t, pp), p);
    let xtp = d1(&|pp| d1(&|tt| sh.param(tt, pp), t), p);
    let mut n = xt.cross(&xp).normalize();
    if n.dot(&sh.param(t, p)) < 0.0 {
        n = -n;
    }
    let (e, f, g) = (xt.dot(&xt), xt.dot(&xp), xp.dot(&xp));
    let (l, m, nn) = (-xtt.dot(&n), -xtp.dot(&n), -xpp.dot(&n));
    let det = e * g - f * f;
    let kg = (l * nn - m * m) / det;
    let km = (e * nn - 2.0 * f * m + g * l) / (2.0 * det);
    let disc = (km * km - kg).max(0.0).sqrt();
    (km - disc, km + disc)
}

#[test]
fn curvatures_match_fundamental_forms_of_the_parametric_surface() {
    let mut rng = Pcg64::seed_from_u64(9);
    let mut max_err = 0.0_f64;
    let shapes = vec![
        Sh::se(1.0, 1.5, 2.0, 0.4, 1.5),
        Sh::se(0.5, 0.7, 1.2, 0.3, 1.7),
        Sh::se(2.0, 1.0, 0.6, 1.6, 0.5),
        Sh::se(1.0, 1.0, 1.0, 0.8, 1.2),
        Sh::pse([1.0, 0.5, 0.8, 0.9, 0.4, 0.6], 0.4, 1.5),
        Sh::pse([1.0, 0.3, 0.7, 0.2, 0.5, 0.9], 0.6, 0.8),
    ];
    for sh in &shapes {
        for _ in 0..60 {
            // Away from the coordinate planes (where the map or the curvature is singular).
            let q = rng.random_range(0..4) as Real * FRAC_PI_2;
            let t = q + rng.random_range(0.25..FRAC_PI_2 - 0.25);
            let p = rng.random_range(0.25..FRAC_PI_2 - 0.25) * if rng.random_bool(0.5) { 1.0 } else { -1.0 };
            let x = sh.param(t, p);
            let (k1, k2) = fd_curvatures(sh, t, p);
            let c = sh.curv(&x);
            let err = ((c.min - k1).abs().max((c.max - k2).abs())) / k2.abs();
            max_err = max_err.max(err);
            assert!(err < 1e-6, "{sh:?} at θ={t}, φ={p}: ({}, {}) vs fundamental forms ({k1}, {k2})", c.min, c.max);
            assert!(c.min > 0.0 && c.min <= c.max);
        }
    }
    eprintln!("curvature: implicit (gradient/Hessian) vs parametric fundamental forms max rel error {max_err:.1e}");
}

#[test]
fn curvatures_at_crests_tips_and_poles() {
    // eps > 1: the tips are crests in both directions (infinite curvature).
    let s = Sh::se(1.0, 0.8, 0.6, 1.5, 1.5);
    check_curv(&s.curv(&Vec3::new(1.0, 0.0, 0.0)), Real::INFINITY, Real::INFINITY, 0.0, "sharp tip");
    check_curv(&s.curv(&Vec3::new(0.0, 0.0, -0.6)), Real::INFINITY, Real::INFINITY, 0.0, "sharp pole");
    // eps1 = 0.5 (flat in the xy-plane), eps2 = 1: at (rx,0,0) 0 along y, rx/rz² along z.
    let s = Sh::se(1.0, 0.8, 0.6, 0.5, 1.0);
    let c = s.curv(&Vec3::new(1.0, 0.0, 0.0));
    check_curv(&c, 0.0, 1.0 / 0.36, 1e-13, "flat-round tip");
    assert!(c.dir_min.cross(&Vec3::y()).norm() < 1e-14);
    // eps1 = 1.5 (crest across y = 0), eps2 = 0.5 (flat across z = 0).
    let s = Sh::se(1.0, 0.8, 0.6, 1.5, 0.5);
    let c = s.curv(&Vec3::new(-1.0, 0.0, 0.0));
    check_curv(&c, 0.0, Real::INFINITY, 0.0, "crest-flat tip");
    assert!(c.dir_max.cross(&Vec3::y()).norm() < 1e-14 && c.dir_min.cross(&Vec3::z()).norm() < 1e-14);
    // On the crest line y = 0 away from the tips: infinite across, finite along the crest.
    let x = s.param(0.0, 0.6);
    let c = s.curv(&x);
    assert!(c.max.is_infinite() && c.min.is_finite() && c.min > 0.0);
    // Crest y = 0 of eps1 = 1.5, eps2 = 1: the section by the plane y = 0 is the ellipse
    // x²/a² + z²/c² = 1, whose curvature 1/(a²c² (x²/a⁴ + z²/c⁴)^(3/2)) is the finite principal
    // curvature (the plane contains the normal); across the crest the curvature is infinite.
    for sh in [Sh::se(1.0, 0.8, 0.6, 1.5, 1.0), Sh::pse([1.0, 0.7, 0.8, 0.9, 0.6, 0.45], 1.5, 1.0)] {
        for (th, ph) in [(0.0, -1.2), (0.0, -0.5), (0.0, 0.3), (0.0, 1.0), (PI, -1.1), (PI, -0.2), (PI, 0.6), (PI, 1.3)]
        {
            // Point on the crest y = 0 (θ = 0 or π), built exactly (y = 0, not sin(π)).
            let sx: Real = if th == 0.0 { 1.0 } else { -1.0 };
            let a = if sx > 0.0 { sh.plus().x } else { sh.minus().x };
            let c = if ph >= 0.0 { sh.plus().z } else { sh.minus().z };
            let x = Vec3::new(sx * a * Real::cos(ph), 0.0, c * Real::sin(ph));
            let k = 1.0 / ((a * c).powi(2) * (x.x * x.x / a.powi(4) + x.z * x.z / c.powi(4)).powf(1.5));
            let pc = sh.curv(&x);
            check_curv(&pc, k, Real::INFINITY, 1e-12, "crest y = 0");
            assert!(pc.dir_max.cross(&Vec3::y()).norm() < 1e-14 && pc.dir_min.y == 0.0);
        }
    }
    // Just off the crest (y ≈ 7e-19) the small curvature tends to the crest value while the
    // other is ~1e11: no loss of the small one to cancellation.
    let sh = Sh::se(1.0, 0.8, 0.6, 1.5, 1.0);
    let k_crest = sh.curv(&Vec3::new(0.5_f64.cos(), 0.0, 0.6 * 0.5_f64.sin())).min;
    let near = sh.curv(&sh.param(1e-12, 0.5));
    assert!(near.max > 1e10 && ((near.min - k_crest) / k_crest).abs() < 1e-9, "near crest: {near:?} vs {k_crest}");
    // eps2 < 1: flat pole.
    let s = Sh::se(1.0, 0.8, 0.6, 1.5, 0.5);
    check_curv(&s.curv(&Vec3::new(0.0, 0.0, 0.6)), 0.0, 0.0, 0.0, "flat pole");
    // eps2 = 1, eps1 = 0.5 at the pole: extreme normal curvatures rz ‖(cos τ, sin τ)/r‖_4².
    let s = Sh::se(1.0, 1.0, 0.7, 0.5, 1.0);
    check_curv(&s.curv(&Vec3::new(0.0, 0.0, 0.7)), 0.7 * 0.5_f64.sqrt(), 0.7, 1e-12, "round pole, p = 4");
    // Poly-superellipsoid pole with eps = 1: extremes of rz/rx±², rz/ry±².
    let p = Sh::pse([1.0, 0.5, 0.8, 0.9, 0.4, 0.6], 1.0, 1.0);
    let ks = [0.6 / 1.0, 0.6 / 0.25, 0.6 / 0.64, 0.6 / 0.81];
    let (lo, hi) = (ks.iter().copied().fold(Real::MAX, Real::min), ks.iter().copied().fold(0.0, Real::max));
    check_curv(&p.curv(&Vec3::new(0.0, 0.0, -0.6)), lo, hi, 1e-10, "poly ellipsoid pole");
}

// ---------------------------------------------------------------------------------------------
// Constructors.

fn err_name(e: SimError) -> String {
    match e {
        SimError::OutOfRange { name, .. } => name,
        other => panic!("expected OutOfRange, got {other:?}"),
    }
}

#[test]
fn constructors_validate_every_argument() {
    let se = |rx, ry, rz, e1, e2| Superellipsoid::new(rx, ry, rz, e1, e2);
    assert!(se(1.0, 1.0, 1.0, 0.1, 1.9).is_ok());
    assert!(se(1.0, 1.0, 1.0, 1.9, 0.1).is_ok());
    for (r, name) in [
        (se(-1.0, 1.0, 1.0, 1.0, 1.0), "rx"),
        (se(1.0, Real::NAN, 1.0, 1.0, 1.0), "ry"),
        (se(1.0, 1.0, 0.0, 1.0, 1.0), "rz"),
        (se(1.0, 1.0, Real::INFINITY, 1.0, 1.0), "rz"),
        (se(1.0, 1.0, 1.0, 0.05, 1.0), "eps1"),
        (se(1.0, 1.0, 1.0, 2.0, 1.0), "eps1"),
        (se(1.0, 1.0, 1.0, 1.0, 1.95), "eps2"),
        (se(1.0, 1.0, 1.0, 1.0, -0.5), "eps2"),
        (se(1.0, 1.0, 1.0, 1.0, Real::NAN), "eps2"),
    ] {
        let e = r.unwrap_err();
        let msg = e.to_string();
        assert!(msg.starts_with(name), "message {msg:?} should name {name}");
        assert_eq!(err_name(e), name);
    }
    let pse = |r: [Real; 6], e1, e2| PolySuperellipsoid::new([r[0], r[1]], [r[2], r[3]], [r[4], r[5]], e1, e2);
    for (r, name) in [
        (pse([-1.0, 1.0, 1.0, 1.0, 1.0, 1.0], 1.0, 1.0), "rx+"),
        (pse([1.0, -0.5, 1.0, 1.0, 1.0, 1.0], 1.0, 1.0), "rx-"),
        (pse([1.0, 1.0, 0.0, 1.0, 1.0, 1.0], 1.0, 1.0), "ry+"),
        (pse([1.0, 1.0, 1.0, Real::NAN, 1.0, 1.0], 1.0, 1.0), "ry-"),
        (pse([1.0, 1.0, 1.0, 1.0, -2.0, 1.0], 1.0, 1.0), "rz+"),
        (pse([1.0, 1.0, 1.0, 1.0, 1.0, 0.0], 1.0, 1.0), "rz-"),
        (pse([1.0; 6], 0.0, 1.0), "eps1"),
        (pse([1.0; 6], 1.0, 2.5), "eps2"),
    ] {
        let e = r.unwrap_err();
        assert!(e.to_string().starts_with(name), "{e}");
        assert_eq!(err_name(e), name);
    }
    let fp = PolySuperellipsoid::from_principal;
    assert!(fp([1.0, 1.0, 1.0], [0.5, 0.2, 0.9], 1.0, 1.0).is_ok());
    for (r, name) in [
        (fp([0.0, 1.0, 1.0], [0.5; 3], 1.0, 1.0), "lx"),
        (fp([1.0, -1.0, 1.0], [0.5; 3], 1.0, 1.0), "ly"),
        (fp([1.0, 1.0, Real::NAN], [0.5; 3], 1.0, 1.0), "lz"),
        (fp([1.0; 3], [1.0, 0.5, 0.5], 1.0, 1.0), "ex"),
        (fp([1.0; 3], [0.5, 0.0, 0.5], 1.0, 1.0), "ey"),
        (fp([1.0; 3], [0.5, 0.5, 1.5], 1.0, 1.0), "ez"),
        (fp([1.0; 3], [0.5; 3], 1.91, 1.0), "eps1"),
    ] {
        let e = r.unwrap_err();
        assert!(e.to_string().starts_with(name), "{e}");
        assert_eq!(err_name(e), name);
    }
    // Deserialisation goes through the same validation.
    let spec = PolySuperellipsoidSpec {
        rx: [1.0, 1.0],
        ry: [1.0, 1.0],
        rz: [1.0, 1.0],
        eps1: 0.05,
        eps2: 1.0,
        color: [0.5; 3],
    };
    assert_eq!(err_name(PolySuperellipsoid::try_from(spec).unwrap_err()), "eps1");
}

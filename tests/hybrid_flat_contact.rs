//! The flat face-to-face contact of Fig. 18: plain PCN (Algorithm 1) stalls, the hybrid PCN–GJK
//! (Algorithm 3) converges.
//!
//! The reference uses none of the crate's geometry (`tests/common_contact`): the overlap
//! `f(c) = h_A(c) + h_B(−c)` with the support function of the poly-superellipsoid Eqs. (7)–(8)
//! in closed form (Hölder's inequality on the implicit surface equation), minimised globally
//! (cube-map grid of directions, the best grid minima refined by Nelder–Mead) and, as a second
//! method, by a nested grid scan around the face normal; its support values at the minimiser
//! are confirmed by brute-force maximisation of `n·x` over dense samples of the parametric
//! surface Eq. (22) and of the implicit surface. The shapes are placed from the geometric frames
//! the test chooses (only the bodies' states, mass centre and principal axes, come from the
//! crate, to call it). The crate's contact points are checked with the inside–outside function
//! of Eq. (7), its normal against the reference's with the bound of `contact_reference.rs`.

mod common_contact;

use common_contact::{angle, Placed as RefPlaced, RefShape, Reference, SqShape, V3};
use sudodem::contact::{query, Algorithm, Touch};
use sudodem::math::{Quat, Vec3, D3};
use sudodem::shape::{PolySuperellipsoid, Shape3};
#[allow(unused_imports)]
use sudodem::shape::{ShapeGeometry, Solid, SupportMap};

/// Half-lengths (`[+, −]` per axis) and exponents of both bodies.
const RX: [f64; 2] = [1.0, 0.8];
const RY: [f64; 2] = [0.6, 0.6];
const RZ: [f64; 2] = [0.5, 0.7];
const EPS: f64 = 0.3;

fn ref_shape() -> RefShape {
    RefShape::Sq(SqShape::poly(V3::new(RX[0], RY[0], RZ[0]), V3::new(RX[1], RY[1], RZ[1]), EPS, EPS))
}

/// Second minimiser: min over unit `c` near `axis` of `f(c)`, by nested refinement of a grid scan
/// (41 × 41 directions in a chart, the window halved 40 times about the best).
fn nested_scan(a: &RefPlaced, b: &RefPlaced, axis: &V3) -> (f64, V3) {
    let (t1, t2) = common_contact::tangent_basis(axis);
    let at = |u: f64, v: f64| (axis + t1 * u + t2 * v).normalize();
    let (mut cu, mut cv, mut half) = (0.0, 0.0, 0.05);
    let mut best = Reference::overlap(a, b, axis);
    for _ in 0..40 {
        let n = 40;
        let (mut bu, mut bv) = (cu, cv);
        for i in 0..=n {
            for j in 0..=n {
                let u = cu + half * (2.0 * i as f64 / n as f64 - 1.0);
                let v = cv + half * (2.0 * j as f64 / n as f64 - 1.0);
                let o = Reference::overlap(a, b, &at(u, v));
                if o < best {
                    best = o;
                    bu = u;
                    bv = v;
                }
            }
        }
        cu = bu;
        cv = bv;
        half *= 0.5;
    }
    (best, at(cu, cv))
}

/// Geometric checks of a contact: points on the surfaces (inside–outside function), the contact
/// point between them, the depth equal to the points' separation along the normal and to the
/// reference overlap along the normal. Returns the largest residual (length).
fn geometry_residual(t: &Touch<D3>, a: &RefPlaced, b: &RefPlaced) -> f64 {
    let ab = t.point1 - t.point2;
    let s = ((t.contact_point - t.point2).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
    [
        a.surface_offset(&t.point1).abs(),
        b.surface_offset(&t.point2).abs(),
        (t.contact_point - (t.point2 + ab * s)).norm(),
        (t.depth - ab.dot(&t.normal)).abs(),
        (t.depth - Reference::overlap(a, b, &t.normal)).abs(),
    ]
    .into_iter()
    .fold(0.0, f64::max)
}

#[test]
fn hybrid_converges_where_pcn_stalls() {
    // Two blocky poly-superellipsoids (eps = 0.3) side by side, B slightly tilted: a flat
    // face-to-face contact, searched from the line of mass centres as in Fig. 18.
    let shape = || PolySuperellipsoid::new(RX, RY, RZ, EPS, EPS).unwrap();
    let (a, b) = (Shape3::from(shape()), Shape3::from(shape()));
    // Geometric frames: A's at the origin, B's shifted along x (its -x face against A's +x face)
    // and tilted by 3 mrad. The body states (mass centres, offset from the geometric centres)
    // for the crate.
    let (oa, qa0) = (Vec3::zeros(), Quat::identity());
    let (ob, qb0) = (Vec3::new(1.77, 0.25, -0.15), Quat::from_euler_angles(0.002, -0.001, 0.003));
    let mp = match &a {
        Shape3::PolySuperellipsoid(s) => *s.mass_properties(),
        _ => unreachable!(),
    };
    assert!(mp.centre.norm() > 0.05, "the mass centre is off the geometric centre");
    let (pa, qa) = mp.body_pose(&oa, &qa0);
    let (pb, qb) = mp.body_pose(&ob, &qb0);

    // The reference, from the geometric frames.
    let ra = RefPlaced::new(ref_shape(), oa, qa0.to_rotation_matrix().into_inner());
    let rb = RefPlaced::new(ref_shape(), ob, qb0.to_rotation_matrix().into_inner());
    let rc = Reference::new(32, 12).depth(&ra, &rb, &[V3::x()], 1.0);
    let (reference, n_ref) = (rc.depth, rc.normal);
    let (scan, n_scan) = nested_scan(&ra, &rb, &V3::x());
    // Brute-force support values at the minimiser: max of n·x over sampled surfaces.
    let brute = |p: &RefPlaced, c: &V3| match &p.shape {
        RefShape::Sq(s) => c.dot(&p.o) + s.brute_h(&(p.rot.transpose() * c)),
        RefShape::Ball(_) => unreachable!(),
    };
    let brute_depth = brute(&ra, &n_ref) + brute(&rb, &-n_ref);
    eprintln!(
        "reference depth {reference:.12} normal {:?}; nested scan {scan:.12} ({:.1e} rad away); brute-force support \
         values give {brute_depth:.12}",
        n_ref,
        angle(&n_ref, &n_scan)
    );
    assert!(reference > 0.02 && reference < 0.06, "{reference}");
    assert!((scan - reference).abs() < 1e-12, "the two minimisers disagree: {scan} vs {reference}");
    assert!(
        (brute_depth - reference).abs() < 1e-10,
        "closed-form vs brute-force support: {brute_depth} vs {reference}"
    );

    let (tp, sp) = query(&a, &pa, &qa, &b, &pb, &qb, Algorithm::Pcn, None);
    let (th, sh) = query(&a, &pa, &qa, &b, &pb, &qb, Algorithm::Hybrid, None);
    let (tg, sg) = query(&a, &pa, &qa, &b, &pb, &qb, Algorithm::Gjk, None);
    eprintln!("PCN:    {sp:?} depth {:?}", tp.map(|t| t.depth));
    eprintln!("hybrid: {sh:?} depth {:?}", th.map(|t| t.depth));
    eprintln!("GJK:    {sg:?} depth {:?}", tg.map(|t| t.depth));
    // Plain PCN: slow convergence on the flat contact (stops without meeting its criteria).
    assert!(!sp.converged, "PCN was expected to stall on the flat contact: {sp:?}");
    // The hybrid switches to GJK and converges to the reference depth.
    let th = th.expect("the hybrid finds the contact");
    assert!(sh.converged && sh.used_gjk, "{sh:?}");
    assert!(sh.support_calls < sp.support_calls, "hybrid {sh:?} vs PCN {sp:?}");
    let tg = tg.expect("GJK finds the contact");
    // Normal bound of contact_reference.rs (α = 1e-3, ε = 1e-7 of the size ~1.5, floor 1e-8).
    for (name, t) in [("hybrid", &th), ("GJK", &tg)] {
        assert!((t.depth - reference).abs() < 1e-6, "{name} depth {} vs reference {reference}", t.depth);
        let ang = angle(&t.normal, &n_ref);
        let bound = Reference::normal_bound(&ra, &rb, &n_ref, reference, &t.normal, 1e-3, 1.5e-7, 1e-8);
        let res = geometry_residual(t, &ra, &rb);
        eprintln!("{name}: normal {ang:.2e} rad from the reference (bound {bound:.2e}), geometry residual {res:.1e}");
        assert!(ang <= bound, "{name} normal {ang:e} rad from the reference, bound {bound:e}");
        assert!(res < 1e-12, "{name} contact geometry residual {res:e}");
    }
}

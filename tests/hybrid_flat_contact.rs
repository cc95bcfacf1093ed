//! The flat face-to-face contact of Fig. 18: plain PCN (Algorithm 1) stalls, the hybrid PCN–GJK
//! (Algorithm 3) converges. The reference depth is the minimum over normals of the projected
//! overlap, found by a dense scan of directions around the face normal (a different method from
//! either algorithm).

use sudodem::contact::support::Placed;
use sudodem::contact::{query, Algorithm};
use sudodem::math::{Quat, Vec3};
use sudodem::shape::{PolySuperellipsoid, Shape3};

/// min over unit c near `axis` of (S_A(c) − S_B(−c))·c, by nested refinement of a grid scan.
fn reference_depth(a: &Placed, b: &Placed, axis: &Vec3) -> f64 {
    let (t1, t2) = {
        let t1 = axis.cross(&Vec3::z()).normalize();
        (t1, axis.cross(&t1))
    };
    let overlap = |u: f64, v: f64| {
        let c = (axis + t1 * u + t2 * v).normalize();
        (a.support(&c) - b.support(&-c)).dot(&c)
    };
    let (mut cu, mut cv, mut half) = (0.0, 0.0, 0.05);
    let mut best = overlap(0.0, 0.0);
    for _ in 0..40 {
        let n = 20;
        let (mut bu, mut bv) = (cu, cv);
        for i in 0..=n {
            for j in 0..=n {
                let u = cu + half * (2.0 * i as f64 / n as f64 - 1.0);
                let v = cv + half * (2.0 * j as f64 / n as f64 - 1.0);
                let o = overlap(u, v);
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
    best
}

#[test]
fn hybrid_converges_where_pcn_stalls() {
    // Two blocky poly-superellipsoids (eps = 0.3) side by side, B slightly tilted: a flat
    // face-to-face contact, searched from the line of mass centres as in Fig. 18.
    let shape = || PolySuperellipsoid::new([1.0, 0.8], [0.6, 0.6], [0.5, 0.7], 0.3, 0.3).unwrap();
    let (a, b) = (Shape3::from(shape()), Shape3::from(shape()));
    let ca = match &a {
        Shape3::PolySuperellipsoid(s) => s.mass_properties().centre,
        _ => unreachable!(),
    };
    // Body states: A's geometric frame at the origin, B's shifted along x (its -x face against A's
    // +x face) and tilted by 3 mrad; the mass centres are offset from the geometric centres.
    let mp = match &a {
        Shape3::PolySuperellipsoid(s) => *s.mass_properties(),
        _ => unreachable!(),
    };
    let (pa, qa) = mp.body_pose(&Vec3::zeros(), &Quat::identity());
    let tilt = Quat::from_euler_angles(0.002, -0.001, 0.003);
    let (pb, qb) = mp.body_pose(&Vec3::new(1.77, 0.25, -0.15), &tilt);
    assert!(ca.norm() > 0.05, "the mass centre is off the geometric centre");
    let placed_a = Placed::new(&a, &pa, &qa).unwrap();
    let placed_b = Placed::new(&b, &pb, &qb).unwrap();
    let reference = reference_depth(&placed_a, &placed_b, &Vec3::x());

    let (tp, sp) = query(&a, &pa, &qa, &b, &pb, &qb, Algorithm::Pcn, None);
    let (th, sh) = query(&a, &pa, &qa, &b, &pb, &qb, Algorithm::Hybrid, None);
    let (tg, sg) = query(&a, &pa, &qa, &b, &pb, &qb, Algorithm::Gjk, None);
    eprintln!("reference depth {reference:.9}");
    eprintln!("PCN:    {sp:?} depth {:?}", tp.map(|t| t.depth));
    eprintln!("hybrid: {sh:?} depth {:?}", th.map(|t| t.depth));
    eprintln!("GJK:    {sg:?} depth {:?}", tg.map(|t| t.depth));
    assert!(reference > 0.02 && reference < 0.06, "{reference}");
    // Plain PCN: slow convergence on the flat contact (stops without meeting its criteria).
    assert!(!sp.converged, "PCN was expected to stall on the flat contact: {sp:?}");
    // The hybrid switches to GJK and converges to the reference depth.
    let th = th.expect("the hybrid finds the contact");
    assert!(sh.converged && sh.used_gjk, "{sh:?}");
    assert!((th.depth - reference).abs() < 1e-6, "hybrid depth {} vs reference {reference}", th.depth);
    assert!(sh.support_calls < sp.support_calls, "hybrid {sh:?} vs PCN {sp:?}");
    let tg = tg.expect("GJK finds the contact");
    assert!((tg.depth - reference).abs() < 1e-6, "GJK depth {} vs reference {reference}", tg.depth);
}

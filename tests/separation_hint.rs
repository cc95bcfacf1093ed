//! The separation hint (`Interaction::sep_hint`): a query that first tries the direction a pair
//! was last proved apart along must give exactly the answer of a cold query (touching or not, the
//! same contact) whatever the hint — right, stale or wrong — and prove a still-separated pair
//! apart with fewer support calls than a cold start. Poly-superellipsoids (PCN/hybrid) and
//! polyhedra (GJK on the kernels).

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use sudodem::contact::{decode_direction, encode_direction, Algorithm, NarrowPhase, NarrowPhaseSettings, PairQuery};
use sudodem::math::{Quat, Vec3, D3};
use sudodem::shape::{ConvexPolyhedron, GjkKernel, GjkParticle, PolySuperellipsoid, Shape3};
use sudodem::state::State;

fn random_unit(rng: &mut Pcg64) -> Vec3 {
    loop {
        let v = Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let n = v.norm();
        if n > 0.1 && n < 1.0 {
            return v / n;
        }
    }
}

fn random_rotation(rng: &mut Pcg64) -> Quat {
    Quat::from_scaled_axis(random_unit(rng) * rng.random_range(0.0..std::f64::consts::PI))
}

type Answer = (Option<sudodem::contact::Touch<D3>>, u32, u16);

fn collide(a: &Shape3, sa: &State<D3>, b: &Shape3, sb: &State<D3>, hint: u16, algo: Algorithm) -> Answer {
    let settings = NarrowPhaseSettings::default();
    let pa = <Shape3 as NarrowPhase<D3>>::pose(a, sa);
    let pb = <Shape3 as NarrowPhase<D3>>::pose(b, sb);
    let q = PairQuery { warm: None, warm_kink: false, hint, algo, settings: &settings };
    let (t, st) = <Shape3 as NarrowPhase<D3>>::collide(a, sa, &pa, b, sb, &pb, &q);
    let st = st.expect("an iterative pair");
    (t, st.support_calls, st.separation_hint)
}

fn shapes(rng: &mut Pcg64, poly: bool) -> Shape3 {
    if poly {
        let pts: Vec<Vec3> = (0..8).map(|_| random_unit(rng) * 0.015).collect();
        Shape3::from(
            GjkParticle::new(GjkKernel::Polyhedron(ConvexPolyhedron::from_points(&pts).unwrap()), 1e-4).unwrap(),
        )
    } else {
        let r = |rng: &mut Pcg64| rng.random_range(0.004..0.012);
        Shape3::from(
            PolySuperellipsoid::new(
                [r(rng), r(rng)],
                [r(rng), r(rng)],
                [r(rng), r(rng)],
                rng.random_range(0.4..1.6),
                rng.random_range(0.4..1.6),
            )
            .unwrap(),
        )
    }
}

/// Pairs at centre distances from deep overlap to just apart; for each, the cold query, then
/// hinted queries with the hint the cold query produced, a random hint and the reversed one.
fn check(poly: bool, algo: Algorithm) {
    let mut rng = Pcg64::seed_from_u64(if poly { 11 } else { 7 });
    // (plain PCN, and GJK on eroded shapes, may report a stalled search on a pair that is in fact
    // apart as touching; a hint that proves it apart is then right where the cold query is not)
    let mut cold_wrong = 0;
    let (mut touching, mut apart, mut cold_calls, mut warm_calls) = (0, 0, 0u64, 0u64);
    let mut compared = 0;
    for _ in 0..1500 {
        let (a, b) = (shapes(&mut rng, poly), shapes(&mut rng, poly));
        let sa = State::<D3> { pos: Vec3::zeros(), ori: random_rotation(&mut rng), ..Default::default() };
        // (the distance of first touch along a random direction by bisection, then a gap or an
        // overlap of up to a fifth of the smallest size: the range of DEM contacts)
        let (u, ori_b) = (random_unit(&mut rng), random_rotation(&mut rng));
        let at = |d: f64| State::<D3> { pos: u * d, ori: ori_b, ..Default::default() };
        let (mut lo, mut hi) = (0.0, 0.06);
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            if collide(&a, &sa, &b, &at(mid), 0, algo).0.is_some() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let sb = at(lo + rng.random_range(-0.8e-3..0.8e-3));
        let (cold, calls, hint) = collide(&a, &sa, &b, &sb, 0, algo);
        match &cold {
            Some(_) => touching += 1,
            None => {
                apart += 1;
                assert_ne!(hint, 0, "a separated pair reports the direction that proved it");
            }
        }
        let random = encode_direction(&random_unit(&mut rng));
        let reversed = decode_direction(hint).map_or(0, |d| encode_direction(&-d));
        for h in [hint, random, reversed] {
            if h == 0 {
                continue;
            }
            let (warm, wcalls, _) = collide(&a, &sa, &b, &sb, h, algo);
            match (&cold, &warm) {
                (None, None) => {}
                (Some(c), Some(w)) => {
                    // (a hint that no longer separates is dropped: the search is the cold one)
                    assert_eq!(c, w, "hint {h}");
                    compared += 1;
                }
                // (proved apart by the hint's two support points alone)
                (Some(_), None) if algo != Algorithm::Hybrid && wcalls == 2 => cold_wrong += 1,
                _ => panic!("cold {cold:?} but hinted {warm:?} (hint {h}, {algo:?})"),
            }
            if h == hint && cold.is_none() {
                cold_calls += calls as u64;
                warm_calls += wcalls as u64;
            }
        }
    }
    assert!(touching > 200 && apart > 200, "touching {touching}, apart {apart}");
    assert!(compared > 200, "{compared} touching pairs queried with a hint");
    assert!(cold_wrong * 50 <= compared, "{cold_wrong} cold contacts proved apart by a hint ({algo:?})");
    let (c, w) = (cold_calls as f64 / apart as f64, warm_calls as f64 / apart as f64);
    eprintln!(
        "{} ({algo:?}): {touching} touching, {apart} apart; support calls per apart pair cold {c:.2}, hinted {w:.2}; {cold_wrong} cold contacts proved apart by a hint",
        if poly { "polyhedra" } else { "poly-superellipsoids" }
    );
    assert!(w <= 4.0, "hinted queries of apart pairs take {w} support calls");
    assert!(w < 0.6 * c, "the hint must save work: {w} vs cold {c}");
}

#[test]
fn hinted_poly_superellipsoid_queries_match_cold_ones() {
    for algo in [Algorithm::Hybrid, Algorithm::Pcn, Algorithm::Gjk] {
        check(false, algo);
    }
}

#[test]
fn hinted_polyhedron_queries_match_cold_ones() {
    check(true, Algorithm::Hybrid);
}

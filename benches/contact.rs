//! ns per narrow-phase query for each pair kind of superquadrics, cold (from the line of mass
//! centres) and warm-started (from the converged normal, as in a running simulation).
//! `cargo bench --bench contact`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::hint::black_box;
use sudodem::contact::{query, Algorithm};
use sudodem::math::{Quat, Vec3};
use sudodem::shape::{PolySuperellipsoid, Shape3, Sphere, Superellipsoid, Wall};

fn random_quat(r: &mut Pcg64) -> Quat {
    let (u1, u2, u3): (f64, f64, f64) = (r.random(), r.random(), r.random());
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let t2 = 2.0 * std::f64::consts::PI * u2;
    let t3 = 2.0 * std::f64::consts::PI * u3;
    Quat::from_quaternion(nalgebra::Quaternion::new(b * t3.cos(), a * t2.sin(), a * t2.cos(), b * t3.sin()))
}

fn shape(kind: &str, r: &mut Pcg64) -> Shape3 {
    let e = |r: &mut Pcg64| r.random_range(0.4..1.6);
    match kind {
        "se" => Shape3::from(
            Superellipsoid::new(0.1, r.random_range(0.04..0.1), r.random_range(0.04..0.1), e(r), e(r)).unwrap(),
        ),
        "pse" => {
            let mut h = || r.random_range(0.03..0.08);
            let rs = [h(), h(), h(), h(), h(), h()];
            Shape3::from(PolySuperellipsoid::new([rs[0], rs[1]], [rs[2], rs[3]], [rs[4], rs[5]], e(r), e(r)).unwrap())
        }
        "sphere" => Shape3::Sphere(Sphere::new(0.05).unwrap()),
        _ => Shape3::Wall(Wall::new(2, 1, 3).unwrap()),
    }
}

struct Case {
    a: Shape3,
    b: Shape3,
    pa: Vec3,
    qa: Quat,
    pb: Vec3,
    qb: Quat,
    normal: Vec3,
}

/// Touching pairs at a small overlap: B approaches A along a random direction until touching (by
/// bisection on the query), then is pushed in by 2 % of its size.
fn cases(ka: &str, kb: &str, n: usize) -> Vec<Case> {
    let mut r = Pcg64::seed_from_u64(42);
    let mut out = vec![];
    while out.len() < n {
        let (a, b) = (shape(ka, &mut r), shape(kb, &mut r));
        let (qa, qb) = (random_quat(&mut r), random_quat(&mut r));
        let dir = if ka == "wall" {
            Vec3::z()
        } else {
            Vec3::new(r.random_range(-1.0..1.0), r.random_range(-1.0..1.0), r.random_range(-1.0..1.0)).normalize()
        };
        let touch = |s: f64| query(&a, &Vec3::zeros(), &qa, &b, &(dir * s), &qb, Algorithm::Hybrid, None).0.is_some();
        let (mut lo, mut hi) = (0.0, 0.5);
        if !touch(lo) || touch(hi) {
            continue;
        }
        for _ in 0..50 {
            let m = 0.5 * (lo + hi);
            if touch(m) {
                lo = m
            } else {
                hi = m
            }
        }
        let pb = dir * (lo - 0.002);
        let (t, _) = query(&a, &Vec3::zeros(), &qa, &b, &pb, &qb, Algorithm::Hybrid, None);
        if let Some(t) = t {
            out.push(Case { a, b, pa: Vec3::zeros(), qa, pb, qb, normal: t.normal });
        }
    }
    out
}

fn bench(c: &mut Criterion) {
    let kinds = [("se", "se"), ("pse", "pse"), ("se", "pse"), ("se", "sphere"), ("pse", "sphere"), ("wall", "pse")];
    let mut g = c.benchmark_group("contact_query");
    for (ka, kb) in kinds {
        let cs = cases(ka, kb, 64);
        for (label, algo) in [("hybrid", Algorithm::Hybrid), ("pcn", Algorithm::Pcn), ("gjk", Algorithm::Gjk)] {
            if ka == "wall" && algo != Algorithm::Hybrid {
                continue;
            }
            for warm in [false, true] {
                let id = format!("{ka}-{kb}/{label}/{}", if warm { "warm" } else { "cold" });
                g.bench_function(BenchmarkId::from_parameter(id), |bch| {
                    let mut k = 0;
                    bch.iter(|| {
                        let cs = &cs[k % cs.len()];
                        k += 1;
                        let w = warm.then_some(&cs.normal);
                        black_box(query(&cs.a, &cs.pa, &cs.qa, &cs.b, &cs.pb, &cs.qb, algo, w))
                    })
                });
            }
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

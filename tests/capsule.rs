//! The capsule, the shape added to prove that a convex shape is one file: its closed-form mass
//! properties against numerical integration, its contacts with every other kind against parry3d-f64
//! (an independent implementation) and analytic answers, and a capsule resting on a wall.

use parry::math::{Pose as PPose, Rotation as PRot, Vector as PVec};
use parry::shape::{Ball as PBall, Capsule as PCapsule, Cuboid as PCuboid};
use parry3d_f64 as parry;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use sudodem::contact::{query, Algorithm};
use sudodem::math::{Quat, Vec3};
use sudodem::prelude::*;
use sudodem::shape::{Capsule, Cuboid, GjkKernel, GjkParticle};

fn pv(v: &Vec3) -> PVec {
    PVec::new(v.x, v.y, v.z)
}

fn ppose(p: &Vec3, q: &Quat) -> PPose {
    let r = PRot::from_xyzw(q.i, q.j, q.k, q.w);
    PPose::from_parts(pv(p), r)
}

fn random_quat(r: &mut Pcg64) -> Quat {
    let v = loop {
        let v = nalgebra::Vector4::new(
            r.random_range(-1.0..1.0),
            r.random_range(-1.0..1.0),
            r.random_range(-1.0..1.0),
            r.random_range(-1.0..1.0),
        );
        if v.norm() > 0.1 && v.norm() < 1.0 {
            break v;
        }
    };
    Quat::from_quaternion(nalgebra::Quaternion::new(v[0], v[1], v[2], v[3]))
}

#[test]
fn mass_properties_match_numerical_integration() {
    for (r, h) in [(0.01, 0.02), (0.5, 0.0), (0.2, 1.5)] {
        let c = Capsule::new(r, h).unwrap();
        let mp = c.mass_properties();
        // Slices along z: disk of radius rho(z); Simpson's rule on a fine grid.
        let rho2 = |z: f64| {
            let a = z.abs();
            if a <= h {
                r * r
            } else {
                (r * r - (a - h) * (a - h)).max(0.0)
            }
        };
        let n = 200_000;
        let (lo, hi) = (-(h + r), h + r);
        let dz = (hi - lo) / n as f64;
        let (mut v, mut iz, mut ix) = (0.0, 0.0, 0.0);
        for k in 0..=n {
            let z = lo + k as f64 * dz;
            let w = if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let a = std::f64::consts::PI * rho2(z);
            v += w * a;
            iz += w * a * rho2(z) / 2.0;
            ix += w * (a * rho2(z) / 4.0 + a * z * z);
        }
        let (v, iz, ix) = (v * dz / 3.0, iz * dz / 3.0, ix * dz / 3.0);
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        assert!(rel(mp.volume, v) < 1e-7, "volume {} vs {v}", mp.volume);
        assert!(rel(mp.principal_moments.z, iz) < 1e-7, "Iz {} vs {iz}", mp.principal_moments.z);
        assert!(rel(mp.principal_moments.x, ix) < 1e-7, "Ix {} vs {ix}", mp.principal_moments.x);
        assert_eq!(mp.principal_moments.x, mp.principal_moments.y);
        assert_eq!(c.bounding_radius(), Some(h + r));
    }
}

/// Distance of two segments `p ± h q e_z`, by nested ternary searches (the distance is convex in
/// the two segment parameters).
fn segment_distance(pa: &Vec3, qa: &Quat, ha: f64, pb: &Vec3, qb: &Quat, hb: f64) -> (f64, Vec3) {
    let (a0, a1) = (pa - qa * Vec3::z() * ha, pa + qa * Vec3::z() * ha);
    let (b0, b1) = (pb - qb * Vec3::z() * hb, pb + qb * Vec3::z() * hb);
    let f = |s: f64, t: f64| ((a0 + (a1 - a0) * s) - (b0 + (b1 - b0) * t)).norm();
    let argmin = |g: &dyn Fn(f64) -> f64| {
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..200 {
            let (m1, m2) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
            if g(m1) < g(m2) {
                hi = m2
            } else {
                lo = m1
            }
        }
        0.5 * (lo + hi)
    };
    let inner = |s: f64| f(s, argmin(&|t| f(s, t)));
    let s = argmin(&inner);
    let t = argmin(&|t| f(s, t));
    let d = (b0 + (b1 - b0) * t) - (a0 + (a1 - a0) * s);
    (d.norm(), d / d.norm())
}

/// Our depth and normal (from `a` to `b`) against parry's contact of the same shapes.
fn check_against_parry(
    ours: (&Shape3, &Shape3),
    theirs: (&dyn parry::shape::Shape, &dyn parry::shape::Shape),
    n: usize,
    seed: u64,
    size: f64,
) -> (usize, [f64; 2], [f64; 2]) {
    let mut rng = Pcg64::seed_from_u64(seed);
    // Worst errors with the kernels apart [0] (GJK) and overlapping [1] (EPA).
    let (mut touching, mut worst_depth, mut worst_angle) = (0, [0.0_f64; 2], [0.0_f64; 2]);
    for _ in 0..n {
        let (qa, qb) = (random_quat(&mut rng), random_quat(&mut rng));
        let pa = Vec3::zeros();
        let dir = Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let pb = dir * (rng.random_range(0.0..1.2) * size);
        let (t, _) = query(ours.0, &pa, &qa, ours.1, &pb, &qb, Algorithm::Hybrid, None);
        let mut c = parry::query::contact(&ppose(&pa, &qa), theirs.0, &ppose(&pb, &qb), theirs.1, 0.0).unwrap();
        let mut exact_normal = None;
        if let (Shape3::Capsule(ca), Shape3::Capsule(cb)) = ours {
            // Parry's capsule–capsule depth and normal are off by up to ~1e-4 of the size and
            // ~6e-3 rad (checked against this exact segment distance): use the latter.
            let (dist, n) = segment_distance(&pa, &qa, ca.half_length(), &pb, &qb, cb.half_length());
            exact_normal = Some(n);
            c = c.map(|mut c| {
                c.dist = dist - ca.radius() - cb.radius();
                c
            });
        }
        match (t, c) {
            (Some(t), Some(c)) if c.dist < 0.0 => {
                touching += 1;
                let d = -c.dist;
                let k = usize::from(d >= ours.0.sweep_radius() + ours.1.sweep_radius());
                worst_depth[k] = worst_depth[k].max((t.depth - d).abs() / size);
                let pn = exact_normal.unwrap_or(Vec3::new(c.normal1.x, c.normal1.y, c.normal1.z));
                // Only where the depth is not tiny does the normal have to be well defined.
                if d > 1e-3 * size {
                    worst_angle[k] = worst_angle[k].max(t.normal.dot(&pn).clamp(-1.0, 1.0).acos());
                }
            }
            (None, None) => {}
            (None, Some(c)) => assert!(c.dist >= -1e-9 * size, "parry touches by {} where we do not", -c.dist),
            (Some(t), c) => {
                let d = c.map(|c| -c.dist).unwrap_or(0.0);
                assert!(t.depth < 1e-9 * size + d.max(0.0), "we touch by {} where parry gives {d}", t.depth)
            }
        }
    }
    (touching, worst_depth, worst_angle)
}

#[test]
fn contacts_with_every_particle_kind_match_parry() {
    let (r, h) = (0.1, 0.25);
    let cap = Shape3::from(Capsule::new(r, h).unwrap());
    let pcap = PCapsule::new_z(h, r);
    let ball = Shape3::Sphere(Sphere::new(0.15).unwrap());
    let pball = PBall::new(0.15);
    let cube = Shape3::from(
        GjkParticle::new(GjkKernel::Cuboid(Cuboid::new(Vec3::new(0.2, 0.1, 0.15)).unwrap()), 0.0).unwrap(),
    );
    let pcube = PCuboid::new(PVec::new(0.2, 0.1, 0.15));
    let round = Shape3::from(
        GjkParticle::new(GjkKernel::Cuboid(Cuboid::new(Vec3::new(0.2, 0.1, 0.15)).unwrap()), 0.03).unwrap(),
    );
    let pround =
        parry::shape::RoundShape { inner_shape: PCuboid::new(PVec::new(0.17, 0.07, 0.12)), border_radius: 0.03 };
    // A superellipsoid with eps = 1 and equal radii is a ball: the hybrid's Smooth class against
    // a swept kernel.
    let sq_ball = Shape3::from(Superellipsoid::new(0.15, 0.15, 0.15, 1.0, 1.0).unwrap());
    let cases: [(&str, &Shape3, &dyn parry::shape::Shape); 5] = [
        ("capsule", &cap, &pcap),
        ("sphere", &ball, &pball),
        ("cuboid", &cube, &pcube),
        ("rounded cuboid", &round, &pround),
        ("superellipsoid ball", &sq_ball, &pball),
    ];
    for (i, (name, other, pother)) in cases.into_iter().enumerate() {
        for (swap, seed) in [(false, 10 + i as u64), (true, 20 + i as u64)] {
            let (ours, theirs): ((&Shape3, &Shape3), (&dyn parry::shape::Shape, &dyn parry::shape::Shape)) =
                if swap { ((other, &cap), (pother, &pcap)) } else { ((&cap, other), (&pcap, pother)) };
            let (touching, dd, da) = check_against_parry(ours, theirs, 1500, seed, 0.7);
            println!(
                "capsule–{name} (swap {swap}): {touching} touching; worst depth error (of the size) {:.1e} kernels apart, \
                 {:.1e} kernels overlapping; worst normal {:.1e} / {:.1e} rad",
                dd[0], dd[1], da[0], da[1]
            );
            assert!(touching > 300, "{name}: too few touching pairs ({touching})");
            assert!(dd[0] < 1e-9, "{name}: depth error {:e} of the size (kernels apart)", dd[0]);
            assert!(da[0] < 2e-4, "{name}: normal error {:e} rad (kernels apart)", da[0]);
            // EPA on a curved body without margin (the superellipsoid) converges to ~1e-5 of the
            // size only (256 iterations), with a poorly defined normal when a ball's centre is on
            // the capsule's axis; on polytopes and margins it is exact.
            let (tol_d, tol_a) = if i == 4 { (5e-5, 0.5) } else { (1e-9, 2e-4) };
            assert!(dd[1] < tol_d, "{name}: depth error {:e} of the size (kernels overlapping)", dd[1]);
            assert!(da[1] < tol_a, "{name}: normal error {:e} rad (kernels overlapping)", da[1]);
        }
    }
}

#[test]
fn capsule_on_a_wall_has_the_analytic_depth_and_normal() {
    let (r, h) = (0.1, 0.25);
    let cap = Shape3::from(Capsule::new(r, h).unwrap());
    let wall = Shape3::Wall(Wall::new(2, 1, 3).unwrap());
    let mut rng = Pcg64::seed_from_u64(7);
    for _ in 0..200 {
        let q = random_quat(&mut rng);
        let z = rng.random_range(0.0..(h + r));
        let (t, _) = query(
            &wall,
            &Vec3::zeros(),
            &Quat::identity(),
            &cap,
            &Vec3::new(0.3, -0.2, z),
            &q,
            Algorithm::Hybrid,
            None,
        );
        // Lowest point: the lower end of the axis minus r.
        let low = z - h * (q * Vec3::z()).z.abs() - r;
        match t {
            Some(t) => {
                assert!((t.depth + low).abs() < 1e-12, "depth {} vs {}", t.depth, -low);
                assert!((t.normal - Vec3::z()).norm() < 1e-15);
            }
            None => assert!(low >= -1e-12, "missed a contact of depth {}", -low),
        }
    }
}

//! Kernels of the GJK particles (Eqs. 31–33): support functions against a brute-force maximum
//! over dense surface samples, mass properties against closed forms and against Monte Carlo
//! integration of the solid as defined by its inside test (independent of the closed forms).

use nalgebra::{Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use sudodem::shape::{Cone, Cuboid, Cylinder, GjkKernel, GjkParticle};
#[allow(unused_imports)]
use sudodem::shape::{ShapeGeometry, Solid, SupportMap};

type V = Vector3<f64>;

fn random_unit(rng: &mut Pcg64) -> V {
    loop {
        let v = V::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let n = v.norm();
        if n > 1e-3 && n <= 1.0 {
            return v / n;
        }
    }
}

/// Dense boundary samples of a solid of revolution about z: rims of radius `r(z)` at heights `zs`.
fn rim_samples(r_of_z: impl Fn(f64) -> f64, z0: f64, z1: f64) -> Vec<V> {
    let mut pts = vec![];
    for i in 0..=200 {
        let z = z0 + (z1 - z0) * i as f64 / 200.0;
        let r = r_of_z(z);
        for k in 0..720 {
            let a = k as f64 * std::f64::consts::PI / 360.0;
            pts.push(V::new(r * a.cos(), r * a.sin(), z));
        }
    }
    pts
}

fn check_support(name: &str, support: impl Fn(&V) -> V, samples: &[V], tol: f64) {
    let mut rng = Pcg64::seed_from_u64(5);
    let mut worst: f64 = 0.0;
    for _ in 0..2000 {
        let n = random_unit(&mut rng);
        let s = support(&n);
        let best = samples.iter().map(|p| p.dot(&n)).fold(f64::NEG_INFINITY, f64::max);
        // The support point maximises n·x: not below the sampled maximum (up to the sampling
        // resolution) and not above it by more than that resolution (it lies on the solid).
        worst = worst.max((s.dot(&n) - best).abs());
    }
    eprintln!("{name}: max |h(n) − sampled max| = {worst:.3e}");
    assert!(worst < tol, "{name}: support differs from the brute-force maximum by {worst}");
}

#[test]
fn supports_match_brute_force() {
    let (r, h) = (0.3, 1.1);
    let cyl = Cylinder::new(r, h).unwrap();
    let samples = rim_samples(|_| r, -0.5 * h, 0.5 * h);
    // 720 points per rim: angular error ≤ r (1 − cos(π/720)) ≈ 3e-6 r.
    check_support("cylinder", |n| cyl.support(n), &samples, 4e-6);
    let cone = Cone::new(r, h).unwrap();
    // Base at −h/4, apex at 3h/4 (mass centre at the origin).
    let samples = rim_samples(|z| r * (0.75 * h - z) / h, -0.25 * h, 0.75 * h);
    check_support("cone", |n| cone.support(n), &samples, 4e-6);
    let half = V::new(0.2, 0.5, 0.7);
    let cub = Cuboid::new(half).unwrap();
    let corners: Vec<V> = (0..8)
        .map(|i| {
            let s = |b: usize| if i & b != 0 { 1.0 } else { -1.0 };
            V::new(s(1) * half.x, s(2) * half.y, s(4) * half.z)
        })
        .collect();
    check_support("cuboid", |n| cub.support(n), &corners, 1e-15);
}

#[test]
fn cone_mass_centre_is_a_quarter_of_the_height_above_the_base() {
    let (r, h) = (0.4, 1.0);
    let c = Cone::new(r, h).unwrap();
    let up = c.support(&V::z());
    let down = c.support(&-V::z());
    assert!((up.z - 0.75 * h).abs() < 1e-15, "apex at {up:?}");
    assert!((down.z + 0.25 * h).abs() < 1e-15, "base at {down:?}");
    assert!(c.mass_properties().centre.norm() == 0.0);
}

/// Monte Carlo volume, centroid and inertia tensor of the solid `inside` within the box `half`.
fn monte_carlo(inside: impl Fn(&V) -> bool, half: V, n: usize) -> (f64, V, Matrix3<f64>, f64) {
    let mut rng = Pcg64::seed_from_u64(11);
    let box_v = 8.0 * half.x * half.y * half.z;
    let (mut cnt, mut s1, mut s2) = (0usize, V::zeros(), Matrix3::zeros());
    for _ in 0..n {
        let p = V::new(
            rng.random_range(-half.x..half.x),
            rng.random_range(-half.y..half.y),
            rng.random_range(-half.z..half.z),
        );
        if inside(&p) {
            cnt += 1;
            s1 += p;
            s2 += p * p.transpose();
        }
    }
    let f = cnt as f64 / n as f64;
    let vol = f * box_v;
    let c = s1 / cnt as f64;
    let cov = s2 / cnt as f64 - c * c.transpose();
    let inertia = (Matrix3::identity() * cov.trace() - cov) * vol;
    let rel_err = ((1.0 - f) / (f * n as f64)).sqrt();
    (vol, c, inertia, rel_err)
}

/// The mass properties of the particle of outer shape `k` and margin 0.01 are those of `k` (the
/// given, sharp shape): `inside` is its inside test in the particle's shape frame (which is given
/// the particle to place a cone's base).
fn check_mass(name: &str, k: GjkKernel, inside: impl Fn(&V, &GjkParticle) -> bool, half: V) {
    let g = GjkParticle::new(k, 0.01).unwrap();
    let mp = g.mass_properties();
    let inside = |p: &V| inside(p, &g);
    let (vol, c, inertia, rel) = monte_carlo(inside, half, 4_000_000);
    let size = half.norm();
    eprintln!("{name}: V {} (MC {vol}, σ {rel:.1e}), centre MC {c:?}", mp.volume);
    assert!((mp.volume - vol).abs() <= (5.0 * rel).max(1e-12) * vol, "{name}: volume {} vs MC {vol}", mp.volume);
    assert!((mp.centre - c).norm() < 5e-3 * size, "{name}: centre {:?} vs MC {c:?}", mp.centre);
    let scale = inertia.amax();
    let diff = (mp.inertia - inertia).amax();
    assert!(diff < 1e-2 * scale, "{name}: inertia {} vs MC {inertia}", mp.inertia);
}

#[test]
fn mass_properties_closed_forms_and_monte_carlo() {
    let half = V::new(0.2, 0.5, 0.7);
    let cub = Cuboid::new(half).unwrap();
    let mp = cub.mass_properties();
    let v = 8.0 * 0.2 * 0.5 * 0.7;
    assert!((mp.volume - v).abs() < 1e-15);
    // Unit cube of side a: I = m a²/6.
    let cube = Cuboid::new(V::repeat(0.5)).unwrap().mass_properties();
    assert!((cube.principal_moments - V::repeat(1.0 / 6.0)).amax() < 1e-15);
    check_mass("cuboid", GjkKernel::Cuboid(cub), |p, _| p.x.abs() <= 0.2 && p.y.abs() <= 0.5 && p.z.abs() <= 0.7, half);
    let (r, h) = (0.3, 1.1);
    let cyl = Cylinder::new(r, h).unwrap();
    let m = std::f64::consts::PI * r * r * h;
    let mp = cyl.mass_properties();
    assert!((mp.principal_moments.z - 0.5 * m * r * r).abs() < 1e-15);
    check_mass(
        "cylinder",
        GjkKernel::Cylinder(cyl),
        |p, _| p.x * p.x + p.y * p.y <= r * r && p.z.abs() <= 0.5 * h,
        V::new(r, r, 0.5 * h),
    );
    let cone = Cone::new(r, h).unwrap();
    // The inside test in base coordinates (base z' = 0, apex z' = h), the base being the
    // particle's flat bottom (the given base: the kernel's is a margin higher) in the shape frame.
    check_mass(
        "cone",
        GjkKernel::Cone(cone),
        |p, g| {
            let z = p.z - g.support(&-V::z()).z;
            (0.0..=h).contains(&z) && (p.x * p.x + p.y * p.y).sqrt() <= r * (1.0 - z / h)
        },
        V::new(r, r, 0.8 * h),
    );
}

#[test]
fn margin_rounds_the_given_shape_and_keeps_its_mass() {
    // The given cube of half-size 0.5 with a margin 0.1: kernel of half-size 0.4 swept by 0.1.
    let given = GjkKernel::Cuboid(Cuboid::new(V::repeat(0.5)).unwrap());
    let g = GjkParticle::new(given.clone(), 0.1).unwrap();
    let g0 = GjkParticle::new(given, 0.0).unwrap();
    assert_eq!(g.volume(), g0.volume());
    assert!((g.support(&V::x()).x - 0.5).abs() < 1e-15);
    let k = GjkParticle::new(GjkKernel::Cuboid(Cuboid::new(V::repeat(0.4)).unwrap()), 0.0).unwrap();
    let n = V::new(1.0, 2.0, -0.5).normalize();
    assert!(((g.support(&n) - k.support(&n)) - n * 0.1).norm() < 1e-15);
    assert!(GjkParticle::new(GjkKernel::Sphere(1.0), -0.1).is_err());
    assert!(Cuboid::new(V::new(1.0, 0.0, 1.0)).is_err());
    assert!(Cone::new(f64::NAN, 1.0).is_err());
}

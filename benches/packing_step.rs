//! Whole-step bench of the Section 7.3 scene: 500 poly-superellipsoids (random shapes as the
//! paper draws them) on a 5 × 5 × 20 lattice falling into a 1 m × 1 m × 4 m box, taken after
//! 40,000 steps (2 s: most particles in a loose bed, the last ones still falling).
//! `cargo bench --bench packing_step`.

use criterion::{criterion_group, criterion_main, Criterion};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use sudodem::collider::BoundFunctor;
use sudodem::prelude::*;
use sudodem::utils;

fn scene() -> Scene<D3> {
    let mut r = Pcg64::seed_from_u64(7);
    let mut s = Scene::<D3>::new();
    let m = s
        .add_material(Material::PolySuperellipsoid(KnKsMat {
            frict: FrictMat { friction_angle: 0.1f64.atan(), density: 2650.0, ..FrictMat::default() },
            kn: 1e5,
            ks: 7e4,
        }))
        .unwrap();
    s.add_body(utils::wall3(0.0, 2, 1, m).unwrap()).unwrap();
    for (axis, pos, sense) in [(0, 0.0, 1), (0, 1.0, -1), (1, 0.0, 1), (1, 1.0, -1)] {
        s.add_body(utils::wall3(pos, axis, sense, m).unwrap()).unwrap();
    }
    for k in 0..20 {
        for j in 0..5 {
            for i in 0..5 {
                let l = [0.1, r.random_range(0.02..0.1), r.random_range(0.02..0.1)];
                let e = [r.random_range(0.2..0.8), r.random_range(0.2..0.8), r.random_range(0.2..0.8)];
                let sh = PolySuperellipsoid::from_principal(l, e, r.random_range(0.4..1.6), r.random_range(0.4..1.6))
                    .unwrap();
                let q = Quat::from_euler_angles(
                    r.random_range(0.0..6.3),
                    r.random_range(0.0..6.3),
                    r.random_range(0.0..6.3),
                );
                let pos = Vec3::new(0.1 + 0.2 * i as f64, 0.1 + 0.2 * j as f64, 0.1 + 0.2 * k as f64);
                let b = utils::superquadric(&s, Shape3::from(sh), pos, q, m, 1.0).unwrap();
                s.add_body(b).unwrap();
            }
        }
    }
    s.add_engine(Engine::ForceResetter);
    s.add_engine(Engine::Collider(InsertionSortCollider::new(
        vec![BoundFunctor(ShapeKind::PolySuperellipsoid), BoundFunctor(ShapeKind::Wall)],
        0.01,
    )));
    s.add_engine(Engine::InteractionLoop(InteractionLoop::new(
        vec![GeomFunctor::WallPolySuperellipsoid, GeomFunctor::PolySuperellipsoid(Algorithm::Hybrid)],
        vec![PhysFunctor::PolySuperellipsoid],
        vec![LawFunctor::PolySuperellipsoid],
    )));
    s.add_engine(Engine::Newton(NewtonIntegrator::new(0.3, [0.0, 0.0, -9.81])));
    s.dt = 5e-5;
    s
}

fn bench(c: &mut Criterion) {
    let mut s = scene();
    s.run(40_000).unwrap();
    let mut g = c.benchmark_group("packing_7_3");
    g.sample_size(20);
    g.bench_function("step_500_poly_superellipsoids", |b| b.iter(|| s.step().unwrap()));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

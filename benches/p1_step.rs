//! Whole-step bench of reference scene P1 (`../shared/bench`, SudoDEM's own example set-up):
//! 500 poly-superellipsoids of half-lengths 0.08·(1.0, 0.5, 0.8, 0.9, 0.4, 0.6) m in random
//! orientations, dropped from a 5 × 5 × 20 lattice (spacing 0.2 m) into a box of walls x = −0.1,
//! 0.9, y = −0.1, 0.9 and a floor z = −0.1; particles Kn = 1e5, Ks = 7e4, μ = 0.3; side walls
//! Kn = 1e6, μ = 0; floor μ = 1; local damping 0.3, dt = 5e-5, Verlet distance 0.02. Both shape
//! families of the benchmark, ε = (1, 1) and (0.4, 1.5), timed per step after `P1_SETTLE` steps
//! (default 20,000: most of the bed at rest; `bench/p1_psuper.py` settles 50,000 and times 5,000).
//! `cargo bench --bench p1_step`.

use criterion::{criterion_group, criterion_main, Criterion};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use sudodem::collider::BoundFunctor;
use sudodem::prelude::*;
use sudodem::utils;

fn material(kn: f64, ks: f64, mu: f64) -> Material {
    Material::PolySuperellipsoid(KnKsMat {
        frict: FrictMat { friction_angle: mu.atan(), density: 2650.0, ..FrictMat::default() },
        kn,
        ks,
    })
}

fn scene(eps: [f64; 2]) -> Scene<D3> {
    let mut r = Pcg64::seed_from_u64(1);
    let mut s = Scene::<D3>::new();
    let p = s.add_material(material(1e5, 7e4, 0.3)).unwrap();
    let side = s.add_material(material(1e6, 7e5, 0.0)).unwrap();
    let floor = s.add_material(material(1e6, 7e5, 1.0)).unwrap();
    for (axis, pos, sense) in [(0, -0.1, 1), (0, 0.9, -1), (1, -0.1, 1), (1, 0.9, -1)] {
        s.add_body(utils::wall3(pos, axis, sense, side).unwrap()).unwrap();
    }
    s.add_body(utils::wall3(-0.1, 2, 1, floor).unwrap()).unwrap();
    let h = [1.0, 0.5, 0.8, 0.9, 0.4, 0.6].map(|x| 0.08 * x);
    for i in 0..5 {
        for j in 0..5 {
            for k in 0..20 {
                let sh = PolySuperellipsoid::new([h[0], h[1]], [h[2], h[3]], [h[4], h[5]], eps[0], eps[1]).unwrap();
                let q = Quat::from_euler_angles(
                    r.random_range(0.0..6.3),
                    r.random_range(0.0..6.3),
                    r.random_range(0.0..6.3),
                );
                let pos = Vec3::new(0.2 * i as f64, 0.2 * j as f64, 0.2 * k as f64);
                let b = utils::superquadric(&s, Shape3::from(sh), pos, q, p, 1.0).unwrap();
                s.add_body(b).unwrap();
            }
        }
    }
    s.add_engine(Engine::ForceResetter);
    s.add_engine(Engine::Collider(InsertionSortCollider::new(
        vec![BoundFunctor(ShapeKind::PolySuperellipsoid), BoundFunctor(ShapeKind::Wall)],
        0.02,
    )));
    s.add_engine(Engine::InteractionLoop(InteractionLoop::new(
        vec![GeomFunctor::WallPolySuperellipsoid, GeomFunctor::PolySuperellipsoid(Algorithm::Hybrid)],
        vec![PhysFunctor::PolySuperellipsoid],
        vec![LawFunctor::PolySuperellipsoid],
    )));
    s.add_engine(Engine::Newton(NewtonIntegrator::new(0.3, [0.0, 0.0, -9.8])));
    s.dt = 5e-5;
    s
}

fn bench(c: &mut Criterion) {
    let settle = std::env::var("P1_SETTLE").ok().and_then(|v| v.parse().ok()).unwrap_or(20_000);
    let mut g = c.benchmark_group("p1");
    g.sample_size(20);
    for (name, eps) in [("step_eps_1_1", [1.0, 1.0]), ("step_eps_0.4_1.5", [0.4, 1.5])] {
        let mut s = scene(eps);
        s.run(settle).unwrap();
        g.bench_function(name, |b| b.iter(|| s.step().unwrap()));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

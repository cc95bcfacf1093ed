//! Listing 1 of the paper in Rust: a sphere dropped on the ground comes to rest with an
//! overlap of m·g/kn.

use sudodem::collider::BoundFunctor;
use sudodem::law::{GeomFunctor, LawFunctor, PhysFunctor};
use sudodem::prelude::*;

#[test]
fn sphere_rests_on_ground_with_static_overlap() {
    let mut s: Scene<D3> = Scene::new();
    let mat = s
        .add_material(Material::RolFrict(RolFrictMat {
            kn: 1e8,
            ks: 7e7,
            frict: FrictMat { friction_angle: 0.0, density: 2650.0, ..Default::default() },
            ..Default::default()
        }))
        .unwrap();
    let b = sudodem::utils::sphere(&s, [0.0, 0.0, 10.0], 1.0, mat).unwrap();
    let m = b.state.mass;
    s.add_body(b).unwrap();
    s.add_body(sudodem::utils::wall3(0.0, 2, 1, mat).unwrap()).unwrap();
    s.add_engine(Engine::ForceResetter);
    s.add_engine(Engine::Collider(InsertionSortCollider::new(
        vec![BoundFunctor(ShapeKind::Sphere), BoundFunctor(ShapeKind::Wall)],
        -0.5,
    )));
    s.add_engine(Engine::InteractionLoop(InteractionLoop::new(
        vec![GeomFunctor::WallSphere],
        vec![PhysFunctor::RolFrict],
        vec![LawFunctor::RollingResistance { use_rolling_resistance: false }],
    )));
    s.add_engine(Engine::Newton(NewtonIntegrator::new(0.1, [0.0, 0.0, -9.8])));
    s.dt = 1e-5;
    let t0 = std::time::Instant::now();
    s.run(3_000_000).unwrap();
    eprintln!("3e6 steps in {:?}", t0.elapsed());
    let z = s.bodies[0].state.pos.z;
    let expected = m * 9.8 / 1e8;
    let overlap = 1.0 - z;
    eprintln!("overlap {overlap} expected {expected}, v = {}", s.bodies[0].state.vel.norm());
    assert!((overlap - expected).abs() < 0.01 * expected, "overlap {overlap} vs {expected}");
    assert!(s.bodies[0].state.vel.norm() < 1e-4);
}

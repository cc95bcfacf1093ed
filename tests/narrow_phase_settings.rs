//! The narrow phase's tolerances are reachable from Rust and take effect: through
//! `contact::query_with`, and through an interaction loop's `settings`, which a checkpoint keeps.

use sudodem::checkpoint::{load, save};
use sudodem::collider::BoundFunctor;
use sudodem::contact::{query, query_with, Algorithm, NarrowPhaseSettings};
use sudodem::law::{GeomFunctor, LawFunctor, PhysFunctor};
use sudodem::prelude::*;
use sudodem::shape::{Cuboid, GjkKernel, GjkParticle};

#[test]
fn pcn_iteration_limit_and_epa_limit_take_effect() {
    let a = Shape3::from(Superellipsoid::new(1.0, 0.6, 0.8, 0.6, 1.4).unwrap());
    let b = Shape3::from(Superellipsoid::new(0.7, 0.9, 0.5, 1.5, 0.4).unwrap());
    let (qa, qb) = (Quat::from_euler_angles(0.3, -0.2, 0.9), Quat::from_euler_angles(-1.1, 0.4, 0.2));
    let pb = Vec3::new(1.2, 0.5, -0.3);
    let (t, s) = query(&a, &Vec3::zeros(), &qa, &b, &pb, &qb, Algorithm::Pcn, None);
    assert!(t.is_some() && s.converged && s.iterations > 1, "{s:?}");
    let mut set = NarrowPhaseSettings::default();
    set.pcn.max_iterations = 1;
    let (_, s1) = query_with(&a, &Vec3::zeros(), &qa, &b, &pb, &qb, Algorithm::Pcn, None, &set);
    assert!(!s1.converged && s1.iterations <= 1, "{s1:?}");

    // Two cubes whose kernels overlap: EPA gives the depth; with one iteration it cannot converge.
    let cube =
        Shape3::from(GjkParticle::new(GjkKernel::Cuboid(Cuboid::new(Vec3::repeat(0.5)).unwrap()), 0.05).unwrap());
    let q = Quat::from_euler_angles(0.2, 0.1, 0.3);
    let p = Vec3::new(0.7, 0.1, 0.05);
    let (t, s) = query(&cube, &Vec3::zeros(), &Quat::identity(), &cube, &p, &q, Algorithm::Hybrid, None);
    assert!(t.is_some() && s.used_epa && s.converged, "{s:?}");
    let mut set = NarrowPhaseSettings::default();
    set.swept.epa_max_iterations = 1;
    let (_, s1) = query_with(&cube, &Vec3::zeros(), &Quat::identity(), &cube, &p, &q, Algorithm::Hybrid, None, &set);
    assert!(s1.used_epa && !s1.converged, "{s1:?}");
}

#[test]
fn interaction_loop_settings_survive_a_checkpoint() {
    let mut s: Scene<D3> = Scene::new();
    let mut lp = InteractionLoop::new(
        vec![GeomFunctor::WallSphere],
        vec![PhysFunctor::RolFrict],
        vec![LawFunctor::RollingResistance { use_rolling_resistance: false }],
    );
    lp.settings.hybrid.switch_iterations = 7;
    lp.settings.swept.epa_rel_tol = 1e-6;
    s.add_engine(Engine::Collider(InsertionSortCollider::new(vec![BoundFunctor(ShapeKind::Sphere)], -0.5)));
    s.add_engine(Engine::InteractionLoop(lp));
    let bytes = save(&s, &[]).unwrap();
    let (back, _): (Scene<D3>, _) = load(&bytes).unwrap();
    let Engine::InteractionLoop(l) = &back.engines[1].engine else { panic!("not an interaction loop") };
    assert_eq!(l.settings.hybrid.switch_iterations, 7);
    assert_eq!(l.settings.swept.epa_rel_tol, 1e-6);
    assert_eq!(l.settings.pcn, NarrowPhaseSettings::default().pcn);
}

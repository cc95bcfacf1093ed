//! Engines written in Rust (`Engine::Custom`): run on schedule with the step context, like a
//! PyRunner; a checkpoint keeps their name and schedule, and running one without its function
//! after loading is an error naming it.

use sudodem::checkpoint::{load, save};
use sudodem::engine::CustomEngine;
use sudodem::prelude::*;

fn scene_with_push(period: u64) -> (Scene<D3>, BodyId) {
    let mut s: Scene<D3> = Scene::new();
    let frict = FrictMat { density: 1000.0, ..Default::default() };
    let mat =
        s.add_material(Material::RolFrict(RolFrictMat { kn: 1e5, ks: 1e5, frict, ..Default::default() })).unwrap();
    let id = s.add_sphere(Vec3::zeros(), 0.1, mat).unwrap();
    let schedule = PeriodicSchedule { init_run: true, ..PeriodicSchedule::new(period, 0.0, 0.0) };
    // Push body `id` along x with 2 N whenever due (after ForceResetter, before Newton).
    let push = CustomEngine::new::<D3>("push", schedule, move |ctx| {
        ctx.forces.add_force(id.index(), Vec3::new(2.0, 0.0, 0.0), false);
        Ok(())
    });
    s.add_engine(Engine::ForceResetter);
    s.add_engine(Engine::Custom(push));
    s.add_engine(Engine::Newton(NewtonIntegrator::new(0.0, [0.0; 3])));
    s.dt = 1e-3;
    (s, id)
}

#[test]
fn a_rust_engine_pushes_a_body_on_schedule() {
    let (mut s, id) = scene_with_push(1);
    s.run(100).unwrap();
    let b = s.body(id).unwrap();
    // Constant force every step: v = F/m · n dt.
    let v = 2.0 / b.state.mass * 100.0 * 1e-3;
    assert!((b.state.vel.x - v).abs() < 1e-12 * v, "v = {} vs {v}", b.state.vel.x);

    // Every 10th step only: a tenth of the impulse.
    let (mut s, id) = scene_with_push(10);
    s.run(100).unwrap();
    let b = s.body(id).unwrap();
    assert!((b.state.vel.x - v / 10.0).abs() < 1e-12 * v, "v = {} vs {}", b.state.vel.x, v / 10.0);
}

#[test]
fn a_loaded_rust_engine_needs_its_function_again() {
    let (mut s, id) = scene_with_push(1);
    s.run(10).unwrap();
    let bytes = save(&s, &[]).unwrap();
    let (mut back, _): (Scene<D3>, _) = load(&bytes).unwrap();
    let err = back.run(1).unwrap_err().to_string();
    assert!(err.contains("custom engine 'push'") && err.contains("set_function"), "{err}");
    let (mut back, _): (Scene<D3>, _) = load(&bytes).unwrap();
    let Engine::Custom(c) = &mut back.engines[1].engine else { panic!("not the custom engine") };
    assert!(!c.has_function::<D3>());
    c.set_function::<D3>(move |ctx| {
        ctx.forces.add_force(id.index(), Vec3::new(2.0, 0.0, 0.0), false);
        Ok(())
    });
    back.run(10).unwrap();
    s.run(10).unwrap();
    assert_eq!(back.body(id).unwrap().state.vel, s.body(id).unwrap().state.vel);
}

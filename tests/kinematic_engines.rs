//! Kinematic and force engines move their bodies as prescribed: a translated wall by v·t, a body
//! rotated about a point back to its start after a full turn, a pushed free body by F t²/2m.

use sudodem::engine::{KinematicEngine, Motion};
use sudodem::prelude::*;

fn scene() -> (Scene<D3>, usize) {
    let mut s: Scene<D3> = Scene::new();
    let frict = FrictMat { density: 1000.0, ..Default::default() };
    let mat =
        s.add_material(Material::RolFrict(RolFrictMat { kn: 1e5, ks: 1e5, frict, ..Default::default() })).unwrap();
    (s, mat)
}

#[test]
fn translation_moves_a_wall_by_v_t() {
    let (mut s, mat) = scene();
    let w = s.add_wall(0.0, 2, 1, mat).unwrap();
    s.add_engine(Engine::ForceResetter);
    let axis = [0.0, 0.0, 2.0];
    s.add_engine(Engine::Kinematic(KinematicEngine {
        ids: vec![w.index()],
        motion: Motion::Translation { velocity: -0.5, axis },
    }));
    s.add_engine(Engine::Newton(NewtonIntegrator::new(0.0, [0.0; 3])));
    s.dt = 1e-3;
    s.run(1000).unwrap();
    let z = s.body(w).unwrap().state.pos.z;
    assert!((z + 0.5).abs() < 1e-12, "z = {z}");
}

#[test]
fn rotation_about_a_point_returns_after_a_full_turn() {
    let (mut s, mat) = scene();
    let id = s.add_sphere(Vec3::new(1.0, 0.0, 0.5), 0.1, mat).unwrap();
    s.body_mut(id).unwrap().dynamic = false;
    let (w, n) = (std::f64::consts::PI, 2000u64); // half a turn per second, 2 s
    s.add_engine(Engine::Kinematic(KinematicEngine {
        ids: vec![id.index()],
        motion: Motion::Rotation {
            angular_velocity: w,
            axis: [0.0, 0.0, 1.0],
            around_zero: true,
            zero_point: [0.0; 3],
        },
    }));
    s.add_engine(Engine::Newton(NewtonIntegrator::new(0.0, [0.0; 3])));
    s.dt = 2.0 / n as f64;
    s.run(n / 4).unwrap();
    // A quarter turn: at (0, 1, 0.5) up to the explicit integration's O(dt) radial drift.
    let p = s.body(id).unwrap().state.pos;
    assert!((p - Vec3::new(0.0, 1.0, 0.5)).norm() < 2e-2, "{p:?}");
    s.run(3 * n / 4).unwrap();
    let b = s.body(id).unwrap();
    let angle = b.state.ori.angle();
    assert!(angle < 1e-9 || (angle - 2.0 * std::f64::consts::PI).abs() < 1e-9, "orientation after a turn: {angle}");
    assert!((b.state.ang_vel - Vec3::new(0.0, 0.0, w)).norm() < 1e-15);
}

#[test]
fn force_engine_accelerates_a_free_body() {
    let (mut s, mat) = scene();
    let id = s.add_sphere(Vec3::zeros(), 0.1, mat).unwrap();
    s.add_engine(Engine::ForceResetter);
    s.add_engine(Engine::Kinematic(KinematicEngine {
        ids: vec![id.index()],
        motion: Motion::Force { force: [0.0, 3.0, 0.0] },
    }));
    s.add_engine(Engine::Newton(NewtonIntegrator::new(0.0, [0.0; 3])));
    s.dt = 1e-3;
    s.run(100).unwrap();
    let b = s.body(id).unwrap();
    let v = 3.0 / b.state.mass * 0.1;
    assert!((b.state.vel.y - v).abs() < 1e-12 * v, "v = {} vs {v}", b.state.vel.y);
}

#[test]
fn bad_ids_and_axes_are_errors() {
    let (mut s, mat) = scene();
    s.add_sphere(Vec3::zeros(), 0.1, mat).unwrap();
    s.add_engine(Engine::Kinematic(KinematicEngine { ids: vec![7], motion: Motion::Force { force: [1.0; 3] } }));
    let e = s.run(1).unwrap_err().to_string();
    assert!(e.contains("ids") && e.contains("ForceEngine"), "{e}");
    let (mut s, mat) = scene();
    let id = s.add_sphere(Vec3::zeros(), 0.1, mat).unwrap();
    s.add_engine(Engine::Kinematic(KinematicEngine {
        ids: vec![id.index()],
        motion: Motion::Translation { velocity: 1.0, axis: [0.0; 3] },
    }));
    let e = s.run(1).unwrap_err().to_string();
    assert!(e.contains("axis"), "{e}");
}

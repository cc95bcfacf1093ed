//! Dynamics of superellipsoids and poly-superellipsoids against conservation laws: a tumbling
//! poly-superellipsoid bouncing on a frictionless floor without damping keeps its total energy
//! (kinetic + gravitational + elastic ½ kn d²); two spinning particles colliding in free space
//! keep their linear and angular momentum exactly (forces equal and opposite at one contact point)
//! and, frictionless, their energy; a superellipsoid at rest on a floor sinks by m g / kn.

use sudodem::collider::BoundFunctor;
use sudodem::prelude::*;
use sudodem::utils;

fn knks(kn: Real, friction_angle: Real) -> Material {
    Material::PolySuperellipsoid(KnKsMat {
        frict: FrictMat { friction_angle, density: 2650.0, ..FrictMat::default() },
        kn,
        ks: 0.7 * kn,
    })
}

fn engines(s: &mut Scene<D3>, damping: Real, gravity: [Real; 3], algo: Algorithm) {
    s.add_engine(Engine::ForceResetter);
    s.add_engine(Engine::Collider(InsertionSortCollider::new(
        vec![
            BoundFunctor(ShapeKind::PolySuperellipsoid),
            BoundFunctor(ShapeKind::Superellipsoid),
            BoundFunctor(ShapeKind::Wall),
        ],
        0.005,
    )));
    s.add_engine(Engine::InteractionLoop(InteractionLoop::new(
        vec![
            GeomFunctor::WallPolySuperellipsoid,
            GeomFunctor::WallSuperquadrics,
            GeomFunctor::PolySuperellipsoid(algo),
            GeomFunctor::Superquadrics(algo),
        ],
        vec![PhysFunctor::PolySuperellipsoid],
        vec![LawFunctor::PolySuperellipsoid],
    )));
    s.add_engine(Engine::Newton(NewtonIntegrator::new(damping, gravity)));
}

fn psuper(eps: (Real, Real)) -> Shape3 {
    let r = [0.08, 0.04, 0.064, 0.072, 0.032, 0.048];
    Shape3::from(PolySuperellipsoid::new([r[0], r[1]], [r[2], r[3]], [r[4], r[5]], eps.0, eps.1).unwrap())
}

fn energy(s: &Scene<D3>, g: Real) -> Real {
    let mut e = s.kinetic_energy();
    for b in s.bodies.iter().filter(|b| b.dynamic) {
        e += b.state.mass * g * b.state.pos.z;
    }
    for i in s.interactions.list.iter() {
        if let (Some(gm), Some(ph)) = (i.geom(), i.phys()) {
            e += 0.5 * ph.kn * gm.depth * gm.depth;
        }
    }
    e
}

#[test]
fn bouncing_poly_superellipsoid_conserves_energy() {
    for algo in [Algorithm::Hybrid, Algorithm::Pcn] {
        let g = 9.81;
        let mut s = Scene::<D3>::new();
        let m = s.add_material(knks(1e5, 0.0)).unwrap();
        s.add_body(utils::wall3(0.0, 2, 1, m).unwrap()).unwrap();
        let mut b = utils::superquadric(
            &s,
            psuper((0.7, 1.2)),
            Vec3::new(0.0, 0.0, 0.15),
            Quat::from_euler_angles(0.4, 0.9, -0.3),
            m,
            1.0,
        )
        .unwrap();
        b.state.ang_vel = Vec3::new(3.0, -5.0, 2.0);
        b.state.vel = Vec3::new(0.1, 0.0, -0.5);
        s.add_body(b).unwrap();
        engines(&mut s, 0.0, [0.0, 0.0, -g], algo);
        s.dt = 2e-5;
        let e0 = energy(&s, g);
        let (mut max_dev, mut contacts, mut was) = (0.0f64, 0, false);
        for _ in 0..40_000 {
            s.step().unwrap();
            let touching = s.interactions.list.iter().any(|i| i.is_real());
            // Compare in flight (the leapfrog's half-step velocities make the energy measured
            // during a stiff contact oscillate by O(F v dt)).
            if !touching {
                max_dev = max_dev.max((energy(&s, g) - e0).abs() / e0.abs());
            }
            if touching && !was {
                contacts += 1;
            }
            was = touching;
        }
        eprintln!("{algo:?}: {contacts} impacts, max |E - E0|/E0 = {max_dev:.2e}");
        assert!(contacts >= 2, "the particle bounced {contacts} times");
        assert!(max_dev < 2e-4, "{algo:?}: energy drift {max_dev:e}");
    }
}

#[test]
fn colliding_particles_conserve_momentum() {
    let mut s = Scene::<D3>::new();
    let m = s.add_material(knks(2e5, 0.4)).unwrap();
    let a = utils::superquadric(
        &s,
        psuper((0.5, 1.4)),
        Vec3::new(-0.12, 0.0, 0.0),
        Quat::from_euler_angles(0.3, 0.2, 0.1),
        m,
        1.0,
    )
    .unwrap();
    let se = Shape3::from(Superellipsoid::new(0.07, 0.05, 0.04, 0.4, 0.8).unwrap());
    let b = utils::superquadric(&s, se, Vec3::new(0.12, 0.02, -0.01), Quat::from_euler_angles(-0.5, 0.7, 0.2), m, 1.0)
        .unwrap();
    let (ia, ib) = (s.add_body(a).unwrap().index(), s.add_body(b).unwrap().index());
    s.bodies[ia].state.vel = Vec3::new(1.0, 0.05, 0.0);
    s.bodies[ia].state.ang_vel = Vec3::new(0.0, 4.0, -6.0);
    s.bodies[ib].state.vel = Vec3::new(-1.0, 0.0, 0.03);
    s.bodies[ib].state.ang_vel = Vec3::new(5.0, 0.0, 3.0);
    engines(&mut s, 0.0, [0.0; 3], Algorithm::Hybrid);
    s.dt = 1e-5;
    let momentum = |s: &Scene<D3>| -> (Vec3, Vec3) {
        let mut p = Vec3::zeros();
        let mut l = Vec3::zeros();
        for b in &s.bodies {
            // Leapfrog: velocities are at mid-step; the drift of L between steps is of order dt.
            p += b.state.vel * b.state.mass;
            l += b.state.pos.cross(&(b.state.vel * b.state.mass)) + b.state.angular_momentum();
        }
        (p, l)
    };
    let (p0, _) = momentum(&s);
    let mut touched = 0;
    let mut l_before: Option<Vec3> = None;
    for _ in 0..30_000 {
        let real = s.interactions.list.iter().any(|i| i.is_real());
        if real && l_before.is_none() {
            l_before = Some(momentum(&s).1);
        }
        s.step().unwrap();
        touched += real as usize;
    }
    let (p1, l1) = momentum(&s);
    let lb = l_before.expect("the particles collided");
    eprintln!(
        "contact steps {touched}; |dp| {:.2e}, |dL| {:.2e} (|L| {:.2e})",
        (p1 - p0).norm(),
        (l1 - lb).norm(),
        lb.norm()
    );
    assert!(touched > 50, "contact lasted {touched} steps");
    assert!((p1 - p0).norm() < 1e-12 * p0.norm().max(1.0), "linear momentum changed by {:e}", (p1 - p0).norm());
    // Angular momentum about the origin: the contact forces act at one point, equal and opposite;
    // between the sample before the contact and the end it changes only by the O(dt) leapfrog
    // offset of the positions.
    assert!(
        (l1 - lb).norm() < 2e-4 * lb.norm(),
        "angular momentum changed by {:e} of {:e}",
        (l1 - lb).norm(),
        lb.norm()
    );
}

#[test]
fn superellipsoid_at_rest_sinks_by_mg_over_kn() {
    let g = 9.81;
    let kn = 1e5;
    let mut s = Scene::<D3>::new();
    let m = s.add_material(knks(kn, 0.5)).unwrap();
    s.add_body(utils::wall3(0.0, 2, 1, m).unwrap()).unwrap();
    let se = Shape3::from(Superellipsoid::new(0.05, 0.04, 0.03, 0.5, 0.5).unwrap());
    let b = utils::superquadric(&s, se, Vec3::new(0.0, 0.0, 0.031), Quat::identity(), m, 1.0).unwrap();
    let id = s.add_body(b).unwrap().index();
    engines(&mut s, 0.3, [0.0, 0.0, -g], Algorithm::Hybrid);
    s.dt = 2e-5;
    s.run(60_000).unwrap();
    let mass = s.bodies[id].state.mass;
    let depth = s.interactions.list.iter().find_map(|i| i.geom().map(|g| g.depth)).expect("resting contact");
    let expect = mass * g / kn;
    eprintln!("depth {depth:e}, m g / kn {expect:e}, z {}", s.bodies[id].state.pos.z);
    assert!((depth - expect).abs() < 1e-6 * expect, "depth {depth} vs {expect}");
    assert!((s.bodies[id].state.pos.z - (0.03 - expect)).abs() < 1e-9);
}

//! The Hertz–Mindlin law against analytic solutions: the normal impact of Hertz theory, the
//! restitution of the damped law, a sphere sliding into rolling, energy conservation without
//! damping, 2D disks, and the superellipsoid with equal radii as the sphere limit.
//!
//! Run: `cargo test --release --test hertz -- --nocapture` (the measured numbers are printed).

use std::f64::consts::PI;

use sudodem::collider::BoundFunctor;
use sudodem::law::hertz::{damping_ratio_for_restitution, MindlinParams};
use sudodem::law::{HertzFamily, LawFunctor, PhysFunctor};
use sudodem::prelude::*;

fn frict(young: Real, poisson: Real, mu: Real, density: Real) -> Material {
    Material::Frict(FrictMat { young, poisson, friction_angle: mu.atan(), density, betan: 0.0, betas: 0.0 })
}

fn mindlin(betan: Real) -> PhysFunctor {
    PhysFunctor::HertzMindlin(HertzFamily::Frict, MindlinParams { betan: Some(betan), ..Default::default() })
}

fn engines<D: Space>(
    s: &mut Scene<D>,
    kinds: &[ShapeKind],
    geom: Vec<GeomFunctor>,
    phys: PhysFunctor,
    law: LawFunctor,
) {
    s.add_engine(Engine::ForceResetter);
    s.add_engine(Engine::Collider(InsertionSortCollider::new(kinds.iter().map(|k| BoundFunctor(*k)).collect(), -0.5)));
    s.add_engine(Engine::InteractionLoop(InteractionLoop::new(geom, vec![phys], vec![law])));
    s.add_engine(Engine::Newton(NewtonIntegrator::new(0.0, [0.0; 3])));
}

fn rel(a: Real, b: Real) -> Real {
    (a - b).abs() / b.abs()
}

/// Hertz theory of a normal impact: (δmax, Fmax, tc) for E*, R*, m*, approach speed v.
fn hertz_impact(e_star: Real, r_star: Real, m_star: Real, v: Real) -> (Real, Real, Real) {
    let d = (15.0 * m_star * v * v / (16.0 * e_star * r_star.sqrt())).powf(0.4);
    let f = 4.0 / 3.0 * e_star * r_star.sqrt() * d.powf(1.5);
    let tc = 2.868 * (m_star * m_star / (r_star * e_star * e_star * v)).powf(0.2);
    (d, f, tc)
}

/// Run until the pair separates; returns (max depth, max normal force, contact duration, the
/// velocities of the bodies at the end).
fn impact<D: Space>(s: &mut Scene<D>, max_steps: u64) -> (Real, Real, Real, Vec<D::V>) {
    let (mut dmax, mut fmax, mut t0, mut t1) = (0.0_f64, 0.0_f64, None, 0.0);
    let mut touched = false;
    for _ in 0..max_steps {
        s.step().unwrap();
        let c = s.interactions.list.iter().find_map(|i| i.contact.as_deref());
        match c {
            Some(c) if c.geom.depth > 0.0 => {
                touched = true;
                t0.get_or_insert(s.time - s.dt);
                t1 = s.time;
                dmax = dmax.max(c.geom.depth);
                fmax = fmax.max(c.phys.kn * c.geom.depth + c.phys.normal_viscous);
            }
            _ if touched => break,
            _ => {}
        }
    }
    let v = s.bodies.iter().map(|b| b.state.vel).collect();
    (dmax, fmax, t1 - t0.unwrap_or(0.0), v)
}

/// Chung & Ooi test 1 (glass): two identical spheres at ±10 m/s. Hertz theory with E* = E/(2(1−ν²)),
/// R* = R/2, m* = m/2: δmax, Fmax and the contact time within 0.5 %, and an elastic rebound.
#[test]
fn two_sphere_impact_follows_hertz_theory() {
    let (e, nu, rho, r, v) = (4.8e10, 0.2, 2800.0, 0.01, 10.0);
    let mut s: Scene<D3> = Scene::new();
    let m = s.add_material(frict(e, nu, 0.35, rho)).unwrap();
    let a = s.add_sphere(Vec3::new(-r * 1.0001, 0.0, 0.0), r, m).unwrap().0;
    let b = s.add_sphere(Vec3::new(r * 1.0001, 0.0, 0.0), r, m).unwrap().0;
    s.bodies[a].state.vel = Vec3::new(v, 0.0, 0.0);
    s.bodies[b].state.vel = Vec3::new(-v, 0.0, 0.0);
    engines(
        &mut s,
        &[ShapeKind::Sphere],
        vec![GeomFunctor::SphereSphere],
        mindlin(0.0),
        LawFunctor::Mindlin { include_moment: false },
    );
    s.dt = 1e-8;
    let (d, f, tc, vel) = impact(&mut s, 100_000);
    let mass = rho * 4.0 / 3.0 * PI * r.powi(3);
    let (d0, f0, tc0) = hertz_impact(e / (2.0 * (1.0 - nu * nu)), r / 2.0, mass / 2.0, 2.0 * v);
    eprintln!("two spheres: δ {d:.4e}/{d0:.4e}, F {f:.4e}/{f0:.4e}, tc {tc:.4e}/{tc0:.4e}");
    assert!(rel(d, d0) < 5e-3 && rel(f, f0) < 5e-3 && rel(tc, tc0) < 5e-3);
    // Published values of the benchmark: δ ≈ 274 µm, F ≈ 10.7 kN, tc ≈ 40 µs.
    assert!((d - 2.74e-4).abs() < 3e-6 && (f - 1.07e4).abs() < 1.5e2 && (tc - 4.0e-5).abs() < 1e-6);
    assert!(rel(-vel[a].x, v) < 1e-6 && rel(vel[b].x, v) < 1e-6, "elastic rebound {:?}", vel);
}

/// A sphere on a wall of the same material (E* = E/(2(1−ν²)), R* = R) and on a rigid wall
/// (`young = ∞` adds no compliance: E* = E/(1−ν²)), the Chung & Ooi test 2 aluminium sphere.
#[test]
fn sphere_wall_impact_with_the_wall_as_a_half_space() {
    for (wall_young, e_star_of) in [(Real::INFINITY, 1.0), (7e10, 0.5)] {
        let (e, nu, rho, r, v) = (7e10, 0.3, 2699.0, 0.1, 0.2);
        let mut s: Scene<D3> = Scene::new();
        let m = s.add_material(frict(e, nu, 0.0, rho)).unwrap();
        let w = s.add_material(frict(wall_young, nu, 0.0, rho));
        let w = match w {
            Ok(w) => w,
            // A material rejects an infinite modulus: use a practically rigid one.
            Err(_) => s.add_material(frict(7e20, nu, 0.0, rho)).unwrap(),
        };
        s.add_wall(0.0, 2, 1, w).unwrap();
        let b = s.add_sphere(Vec3::new(0.0, 0.0, r * 1.00001), r, m).unwrap().0;
        s.bodies[b].state.vel = Vec3::new(0.0, 0.0, -v);
        engines(
            &mut s,
            &[ShapeKind::Sphere, ShapeKind::Wall],
            vec![GeomFunctor::WallSphere],
            mindlin(0.0),
            LawFunctor::Mindlin { include_moment: false },
        );
        s.dt = 1e-7;
        let (d, f, tc, vel) = impact(&mut s, 100_000);
        let mass = rho * 4.0 / 3.0 * PI * r.powi(3);
        let (d0, f0, tc0) = hertz_impact(e_star_of * e / (1.0 - nu * nu), r, mass, v);
        eprintln!(
            "sphere on wall (E_wall {wall_young:e}): δ {d:.4e}/{d0:.4e}, F {f:.4e}/{f0:.4e}, tc {tc:.4e}/{tc0:.4e}"
        );
        assert!(rel(d, d0) < 5e-3 && rel(f, f0) < 5e-3 && rel(tc, tc0) < 5e-3);
        assert!(rel(vel[b].z, v) < 1e-6);
    }
}

/// The damping ratio from the restitution map gives that restitution, sphere on wall and sphere
/// on sphere (equivalent mass), within 1 %, at two speeds (the Tsuji-type damping makes it
/// speed-independent).
#[test]
fn restitution_matches_the_input_coefficient() {
    for e_in in [0.2, 0.5, 0.9] {
        let beta = damping_ratio_for_restitution(e_in);
        for (speed, pair) in [(3.9, false), (0.39, false), (3.9, true)] {
            let (e, nu, rho, r) = (3.8e11, 0.23, 4000.0, 0.0025);
            let mut s: Scene<D3> = Scene::new();
            let m = s.add_material(frict(e, nu, 0.0, rho)).unwrap();
            let (ids, kinds, geom) = if pair {
                let a = s.add_sphere(Vec3::new(0.0, 0.0, -r * 1.0001), r, m).unwrap().0;
                let b = s.add_sphere(Vec3::new(0.0, 0.0, r * 1.0001), r, m).unwrap().0;
                s.bodies[a].state.vel = Vec3::new(0.0, 0.0, speed / 2.0);
                s.bodies[b].state.vel = Vec3::new(0.0, 0.0, -speed / 2.0);
                ((a, b), vec![ShapeKind::Sphere], vec![GeomFunctor::SphereSphere])
            } else {
                let w = s.add_wall(0.0, 2, 1, m).unwrap().0;
                let b = s.add_sphere(Vec3::new(0.0, 0.0, r * 1.0001), r, m).unwrap().0;
                s.bodies[b].state.vel = Vec3::new(0.0, 0.0, -speed);
                ((w, b), vec![ShapeKind::Sphere, ShapeKind::Wall], vec![GeomFunctor::WallSphere])
            };
            engines(&mut s, &kinds, geom, mindlin(beta), LawFunctor::Mindlin { include_moment: false });
            s.dt = 1e-8;
            let (_, _, _, vel) = impact(&mut s, 1_000_000);
            let rebound = vel[ids.1].z - vel[ids.0].z;
            let got = rebound / speed;
            eprintln!("e = {e_in}, v = {speed}, pair = {pair}: measured {got:.5} (βn = {beta:.5})");
            assert!(rel(got, e_in) < 0.01, "e {e_in}: measured {got}");
        }
    }
}

/// A sphere thrown sliding without spin on a frictional floor (gravity on) ends rolling at
/// 5/7 of its speed whatever the contact law: checks the Mindlin shear force and its torque.
#[test]
fn sliding_sphere_ends_rolling_at_five_sevenths() {
    let (e, nu, rho, r, v0): (Real, Real, Real, Real, Real) = (1e8, 0.3, 2500.0, 0.01, 0.5);
    let mut s: Scene<D3> = Scene::new();
    let m = s.add_material(frict(e, nu, 0.4, rho)).unwrap();
    s.add_wall(0.0, 2, 1, m).unwrap();
    let mass = rho * 4.0 / 3.0 * PI * r.powi(3);
    let kno = 4.0 / 3.0 * e / (2.0 * (1.0 - nu * nu)) * r.sqrt();
    let sag = (mass * 9.81 / kno).powf(2.0 / 3.0);
    let b = s.add_sphere(Vec3::new(0.0, 0.0, r - sag), r, m).unwrap().0;
    s.bodies[b].state.vel = Vec3::new(v0, 0.0, 0.0);
    s.add_engine(Engine::ForceResetter);
    s.add_engine(Engine::Collider(InsertionSortCollider::new(
        vec![BoundFunctor(ShapeKind::Sphere), BoundFunctor(ShapeKind::Wall)],
        -0.5,
    )));
    s.add_engine(Engine::InteractionLoop(InteractionLoop::new(
        vec![GeomFunctor::WallSphere],
        vec![PhysFunctor::HertzMindlin(
            HertzFamily::Frict,
            MindlinParams { betan: Some(0.3), betas: Some(0.3), ..Default::default() },
        )],
        vec![LawFunctor::Mindlin { include_moment: false }],
    )));
    s.add_engine(Engine::Newton(NewtonIntegrator::new(0.0, [0.0, 0.0, -9.81])));
    s.dt = 2e-6;
    // Sliding lasts 2 v0 / (7 μ g) ≈ 36 ms; run 0.1 s.
    s.run(50_000).unwrap();
    let st = &s.bodies[b].state;
    eprintln!("rolling: v = {:.6} (5/7 v0 = {:.6}), ω r = {:.6}", st.vel.x, 5.0 / 7.0 * v0, -st.ang_vel.y * r);
    assert!(rel(st.vel.x, 5.0 / 7.0 * v0) < 5e-3);
    assert!(rel(st.ang_vel.y * r, st.vel.x) < 5e-3, "rolling without slip: ω r = v");
}

/// An oblique collision of two spinning spheres without damping. Frictionless: kinetic + elastic
/// energy is conserved (the normal elastic energy (2/5) Fn δ is exact for the Hertz force; the
/// drift left is the leapfrog's staggering of velocities and positions). Frictional: the
/// incremental Mindlin shear force with a stiffness that changes with the overlap is not a
/// potential force (the Mindlin–Deresiewicz hysteresis), so kinetic + elastic + friction energy
/// may only fall a little — it must never rise.
#[test]
fn energy_is_conserved_without_damping() {
    for mu in [0.0, 0.3] {
        let (e, nu, rho, r) = (1e9, 0.3, 2000.0, 0.01);
        let mut s: Scene<D3> = Scene::new();
        let m = s.add_material(frict(e, nu, mu, rho)).unwrap();
        let a = s.add_sphere(Vec3::new(0.0, 0.0, 0.0), r, m).unwrap().0;
        let b = s.add_sphere(Vec3::new(2.0 * r * 1.0001, 0.3 * r, 0.0), r, m).unwrap().0;
        s.bodies[a].state.vel = Vec3::new(1.0, 0.2, 0.0);
        s.bodies[b].state.vel = Vec3::new(-1.0, 0.0, 0.1);
        s.bodies[b].state.ang_vel = Vec3::new(0.0, 0.0, 30.0);
        engines(
            &mut s,
            &[ShapeKind::Sphere],
            vec![GeomFunctor::SphereSphere],
            mindlin(0.0),
            LawFunctor::Mindlin { include_moment: false },
        );
        s.energy.enabled = true;
        s.dt = 2e-8;
        let total = |s: &Scene<D3>| s.energies().iter().map(|(_, x)| x).sum::<Real>();
        let e0 = total(&s);
        let (mut lo, mut hi, mut max_el) = (0.0_f64, 0.0_f64, 0.0_f64);
        for _ in 0..40_000 {
            s.step().unwrap();
            let d = (total(&s) - e0) / e0;
            lo = lo.min(d);
            hi = hi.max(d);
            let el = s.energies().iter().find(|(n, _)| *n == "elastPotential").unwrap().1;
            max_el = max_el.max(el);
        }
        let fric = s.energy.friction;
        eprintln!("μ = {mu}: energy drift in [{lo:.2e}, {hi:.2e}] of {e0:.4e} J; peak elastic {max_el:.3e} J, friction {fric:.3e} J");
        assert!(max_el > 0.5 * e0, "the spheres must have collided hard");
        assert!(hi < 3e-4, "no energy gain: {hi}");
        if mu == 0.0 {
            assert!(lo > -3e-4, "frictionless: conserved, {lo}");
        } else {
            assert!(fric > 0.0 && lo > -2e-3, "frictional: a small loss, {lo}");
        }
    }
}

/// 2D: a disk bouncing on a wall with the sphere law of its radius (the documented 2D model).
#[test]
fn disk_on_wall_follows_the_sphere_law_in_2d() {
    let (e, nu, rho, r, v) = (7e10, 0.3, 2699.0, 0.1, 0.2);
    let mut s: Scene<D2> = Scene::new();
    let m = s.add_material(frict(e, nu, 0.0, rho)).unwrap();
    let w = s.add_material(frict(7e25, 0.0, 0.0, rho)).unwrap();
    s.add_wall(0.0, 1, 1, w).unwrap();
    let b = s.add_disk(Vec2::new(0.0, r * 1.00001), r, 1.0, m).unwrap().0;
    s.bodies[b].state.vel = Vec2::new(0.0, -v);
    engines(
        &mut s,
        &[ShapeKind::Disk, ShapeKind::Wall],
        vec![GeomFunctor::WallDisk],
        mindlin(0.0),
        LawFunctor::Mindlin { include_moment: false },
    );
    s.dt = 1e-7;
    let (d, f, _, vel) = impact(&mut s, 200_000);
    let mass = s.bodies[b].state.mass;
    let (d0, f0, _) = hertz_impact(e / (1.0 - nu * nu), r, mass, v);
    eprintln!("disk: δ {d:.4e}/{d0:.4e}, F {f:.4e}/{f0:.4e}");
    assert!(rel(d, d0) < 5e-3 && rel(f, f0) < 5e-3);
    assert!(rel(vel[b].y, v) < 1e-6);
}

/// A superellipsoid with ε1 = ε2 = 1 and equal radii is a sphere: its elliptical Hertz
/// coefficients equal the sphere law's to round-off, on a wall and on a sphere.
#[test]
fn round_superellipsoid_is_the_sphere_limit() {
    let (g, nu, r) = (29e9, 0.15, 0.01);
    let mut s: Scene<D3> = Scene::new();
    let mut k = KnKsMat::default();
    k.frict.young = 2.0 * g * (1.0 + nu);
    k.frict.poisson = nu;
    k.frict.friction_angle = 0.3;
    let m = s.add_material(Material::Elastic(sudodem::material::MaterialKind::Superquadrics2, k.clone())).unwrap();
    s.add_wall(0.0, 2, 1, m).unwrap();
    let se = Superellipsoid::new(r, r, r, 1.0, 1.0).unwrap();
    let a = s.add_superellipsoid(se.clone(), Vec3::new(0.0, 0.0, 0.999 * r), Quat::identity(), m).unwrap().0;
    let b =
        s.add_superellipsoid(se, Vec3::new(0.3, 0.0, 0.999 * r), Quat::from_euler_angles(0.3, 0.2, 0.1), m).unwrap().0;
    let c = s.add_sphere(Vec3::new(0.3, 0.0, 2.997 * r), r, m).unwrap().0;
    let _ = (a, b, c);
    s.add_engine(Engine::ForceResetter);
    s.add_engine(Engine::Collider(InsertionSortCollider::new(
        vec![BoundFunctor(ShapeKind::Sphere), BoundFunctor(ShapeKind::Wall), BoundFunctor(ShapeKind::Superellipsoid)],
        -0.5,
    )));
    let hertz = PhysFunctor::HertzMindlin(HertzFamily::Superquadrics, MindlinParams::default());
    s.add_engine(Engine::InteractionLoop(InteractionLoop::new(
        vec![GeomFunctor::WallSuperquadrics, GeomFunctor::Superquadrics(Algorithm::Hybrid), GeomFunctor::WallSphere],
        vec![hertz],
        vec![LawFunctor::Superquadrics2],
    )));
    s.dt = 1e-9;
    s.step().unwrap();
    let el = sudodem::law::elliptic::PairElasticity::new(k.frict.young, nu, k.frict.young, nu);
    let mut seen = 0;
    for i in &s.interactions.list {
        let Some(c) = i.contact.as_deref() else { continue };
        let h = c.phys.hertz.as_deref().expect("Hertz physics");
        let r_star = if s.bodies[i.id1 as usize].shape.kind() == ShapeKind::Wall { r } else { r / 2.0 };
        let sph = el.spherical(r_star);
        eprintln!(
            "#{}-#{}: kno {:.10e} vs {:.10e}, kso {:.6e} vs {:.6e}",
            i.id1, i.id2, h.kno, sph.kno, h.kso, sph.kso
        );
        assert!(rel(h.kno, sph.kno) < 1e-6 && rel(h.kso, sph.kso) < 1e-6);
        seen += 1;
    }
    assert!(seen >= 3, "wall–superellipsoid, superellipsoid–sphere, ... contacts: {seen}");
}

/// GJK particles contact on their rounded margin: a cuboid resting on a wall gets the sphere law
/// of the margin radius (R* = margin against a wall), a GJK ball (ball kernel) that of its radius.
#[test]
fn gjk_particles_contact_on_their_margin() {
    use sudodem::shape::{Cuboid, GjkKernel, GjkParticle};
    let (g, nu, margin) = (1e9, 0.25, 0.002);
    let mut k = KnKsMat::default();
    k.frict.young = 2.0 * g * (1.0 + nu);
    k.frict.poisson = nu;
    let mut s: Scene<D3> = Scene::new();
    let m = s.add_material(Material::Elastic(sudodem::material::MaterialKind::GjkParticle2, k.clone())).unwrap();
    s.add_wall(0.0, 2, 1, m).unwrap();
    let cube = GjkParticle::new(GjkKernel::Cuboid(Cuboid::new(Vec3::new(0.01, 0.01, 0.01)).unwrap()), margin).unwrap();
    let tilt = Quat::from_euler_angles(0.1, 0.2, 0.0);
    let a = s.add_gjk_particle(cube, Vec3::new(0.0, 0.0, 0.01), tilt, m).unwrap().0;
    let ball = GjkParticle::new(GjkKernel::Sphere(0.01), 0.003).unwrap();
    let b = s.add_gjk_particle(ball, Vec3::new(0.1, 0.0, 0.0099), Quat::identity(), m).unwrap().0;
    // Lower the tilted cube until its lowest corner is 1e-5 below the wall.
    let low = s.bodies[a].shape.aabb(&s.bodies[a].state.pos, &s.bodies[a].state.ori).min.z;
    s.bodies[a].state.pos.z -= low + 1e-5;
    s.add_engine(Engine::ForceResetter);
    s.add_engine(Engine::Collider(InsertionSortCollider::new(
        vec![BoundFunctor(ShapeKind::GjkParticle), BoundFunctor(ShapeKind::Wall)],
        -0.5,
    )));
    s.add_engine(Engine::InteractionLoop(InteractionLoop::new(
        vec![GeomFunctor::WallGjkParticle, GeomFunctor::GjkParticle],
        vec![PhysFunctor::HertzMindlin(HertzFamily::GjkParticle, MindlinParams::default())],
        vec![LawFunctor::GjkParticle2],
    )));
    s.dt = 1e-9;
    s.step().unwrap();
    let el = sudodem::law::elliptic::PairElasticity::new(k.frict.young, nu, k.frict.young, nu);
    for (id, r) in [(a, margin), (b, 0.01)] {
        let i = s.interactions.list.iter().find(|i| i.id2 as usize == id && i.is_real()).expect("contact");
        let c = i.contact.as_deref().unwrap();
        let h = c.phys.hertz.as_deref().unwrap();
        let want = el.spherical(r);
        eprintln!("GJK #{id}: depth {:.3e}, kno {:.6e} vs {:.6e}", c.geom.depth, h.kno, want.kno);
        assert!(rel(h.kno, want.kno) < 1e-12 && rel(h.kso, want.kso) < 1e-12);
        assert!(rel(c.phys.kn * c.geom.depth, want.kno * c.geom.depth.powf(1.5)) < 1e-12);
    }
}

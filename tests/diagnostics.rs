//! The run diagnostics of the crate: the critical time step estimate (closed forms for a sphere,
//! a disk, a stiffness material and a superellipsoid's equivalent radius), the time step warning
//! built on it, the gravity lookup, the escaped-body warning, and a run with progress reports.

use std::f64::consts::PI;

use sudodem::material::KnKsMat;
use sudodem::prelude::*;
use sudodem::utils;

fn frict(young: Real, density: Real) -> Material {
    Material::Frict(FrictMat { young, density, ..Default::default() })
}

fn close(a: Real, b: Real) -> bool {
    (a - b).abs() <= 1e-14 * b.abs()
}

#[test]
fn sphere_of_young_modulus_material_gives_r_sqrt_rho_over_e() {
    let mut s = Scene::<D3>::new();
    let m = s.add_material(frict(1e7, 2650.0)).unwrap();
    s.add_body(utils::sphere(&s, [0.0; 3], 0.02, m).unwrap()).unwrap();
    s.add_body(utils::sphere(&s, [1.0, 0.0, 0.0], 0.005, m).unwrap()).unwrap();
    s.add_body(utils::sphere(&s, [2.0, 0.0, 0.0], 0.01, m).unwrap()).unwrap();
    let (dt, id) = s.critical_time_step().unwrap();
    assert!(close(dt, 0.005 * (2650.0_f64 / 1e7).sqrt()), "{dt}");
    assert_eq!(id, 1);
}

#[test]
fn disk_of_young_modulus_material_gives_r_sqrt_rho_over_e() {
    let mut s = Scene::<D2>::new();
    let m = s.add_material(frict(5e8, 1000.0)).unwrap();
    s.add_body(utils::disk(&s, [0.0; 2], 0.03, 1.0, m).unwrap()).unwrap();
    let (dt, id) = s.critical_time_step().unwrap();
    assert!(close(dt, 0.03 * (1000.0_f64 / 5e8).sqrt()));
    assert_eq!(id, 0);
}

#[test]
fn stiffness_material_gives_sqrt_m_over_kn() {
    let mut s = Scene::<D3>::new();
    let rol = RolFrictMat {
        kn: 3e6,
        ks: 1e6,
        frict: FrictMat { density: 2000.0, ..Default::default() },
        ..Default::default()
    };
    let m = s.add_material(Material::RolFrict(rol)).unwrap();
    s.add_body(utils::sphere(&s, [0.0; 3], 0.1, m).unwrap()).unwrap();
    let mass = 2000.0 * 4.0 / 3.0 * PI * 0.1_f64.powi(3);
    let (dt, _) = s.critical_time_step().unwrap();
    assert!(close(dt, (mass / 3e6).sqrt()), "{dt}");
}

#[test]
fn superellipsoid_uses_its_equivalent_radius() {
    let shape = Superellipsoid::new(0.02, 0.01, 0.015, 0.7, 1.3).unwrap();
    let req = ShapeGeometry::<D3>::equivalent_radius(&shape).unwrap();
    assert!((req - (3.0 * shape.volume() / (4.0 * PI)).cbrt()).abs() < 1e-12 * req, "the sphere of equal volume");
    // A FrictMat superellipsoid: the P-wave estimate with the equivalent radius.
    let mut s = Scene::<D3>::new();
    let m = s.add_material(frict(2e8, 3000.0)).unwrap();
    let b = utils::superquadric(
        &s,
        Shape3::Superellipsoid(Box::new(shape.clone())),
        Vec3::zeros(),
        Quat::identity(),
        m,
        1.0,
    )
    .unwrap();
    s.add_body(b).unwrap();
    let (dt, _) = s.critical_time_step().unwrap();
    assert!(close(dt, req * (3000.0_f64 / 2e8).sqrt()), "{dt}");
    // A SuperquadricsMat one: sqrt(m/Kn).
    let mut s = Scene::<D3>::new();
    let knks = KnKsMat { kn: 1e6, frict: FrictMat { density: 3000.0, ..Default::default() }, ..Default::default() };
    let m = s.add_material(Material::Superquadrics(knks)).unwrap();
    let b = utils::superquadric(
        &s,
        Shape3::Superellipsoid(Box::new(shape.clone())),
        Vec3::zeros(),
        Quat::identity(),
        m,
        1.0,
    )
    .unwrap();
    let mass = b.state.mass;
    assert!(close(mass, 3000.0 * shape.volume()));
    s.add_body(b).unwrap();
    let (dt, _) = s.critical_time_step().unwrap();
    assert!(close(dt, (mass / 1e6).sqrt()));
}

#[test]
fn walls_fixed_bodies_and_empty_scenes_have_no_estimate() {
    let mut s = Scene::<D3>::new();
    assert_eq!(s.critical_time_step(), None);
    let m = s.add_material(frict(1e7, 1000.0)).unwrap();
    s.add_body(utils::wall3(0.0, 2, 1, m).unwrap()).unwrap();
    let mut fixed = utils::sphere(&s, [0.0; 3], 0.001, m).unwrap();
    fixed.dynamic = false;
    s.add_body(fixed).unwrap();
    assert_eq!(s.critical_time_step(), None);
    assert_eq!(s.time_step_warning(), None);
    // Young's modulus 0: no stiffness, no estimate.
    let soft = s.add_material(frict(0.0, 1000.0)).unwrap();
    s.add_body(utils::sphere(&s, [1.0, 0.0, 0.0], 0.01, soft).unwrap()).unwrap();
    assert_eq!(s.critical_time_step(), None);
    let b = s.add_body(utils::sphere(&s, [2.0, 0.0, 0.0], 0.01, m).unwrap()).unwrap().index();
    assert_eq!(s.critical_time_step().map(|x| x.1), Some(b));
}

#[test]
fn time_step_warning_above_sqrt_m_over_k() {
    // FrictMat sphere: the bound is sqrt(m/(E r)) = sqrt(4π/3) r sqrt(ρ/E).
    let mut s = Scene::<D3>::new();
    let m = s.add_material(frict(1e9, 2650.0)).unwrap();
    s.add_body(utils::sphere(&s, [0.0; 3], 0.001, m).unwrap()).unwrap();
    let mass = s.bodies[0].state.mass;
    let bound = (mass / (1e9 * 0.001)).sqrt();
    let (crit, _) = s.critical_time_step().unwrap();
    assert!((bound / crit - (4.0 * PI / 3.0).sqrt()).abs() < 1e-12);
    s.dt = 1.001 * bound;
    let w = s.time_step_warning().expect("above the bound");
    assert!((w.bound - bound).abs() < 1e-12 * bound && w.body == 0 && w.dt == s.dt);
    let msg = w.to_string();
    assert!(msg.starts_with("dt = ") && msg.contains("stability estimate") && msg.contains("body #0"), "{msg}");
    s.dt = 0.999 * bound;
    assert_eq!(s.time_step_warning(), None);
    // Kn material: the bound is sqrt(m/Kn), the estimate itself.
    let mut s = Scene::<D3>::new();
    let rol = RolFrictMat { kn: 1e5, ..Default::default() };
    let m = s.add_material(Material::RolFrict(rol)).unwrap();
    s.add_body(utils::sphere(&s, [0.0; 3], 0.01, m).unwrap()).unwrap();
    let (crit, _) = s.critical_time_step().unwrap();
    s.dt = 1.001 * crit;
    assert!(s.time_step_warning().is_some());
    s.dt = 0.999 * crit;
    assert!(s.time_step_warning().is_none());
}

#[test]
fn gravity_of_the_first_integrator() {
    let mut s = Scene::<D3>::new();
    assert_eq!(s.gravity(), None);
    s.add_engine(Engine::ForceResetter);
    assert_eq!(s.gravity(), None);
    s.add_engine(Engine::Newton(NewtonIntegrator::new(0.2, [0.0, -1.0, -9.81])));
    s.add_engine(Engine::Newton(NewtonIntegrator::new(0.2, [5.0, 5.0, 5.0])));
    assert_eq!(s.gravity(), Some(Vec3::new(0.0, -1.0, -9.81)));
    let mut s2 = Scene::<D2>::new();
    s2.add_engine(Engine::Newton(NewtonIntegrator::new(0.0, [0.5, -9.81, 7.0])));
    assert_eq!(s2.gravity(), Some(Vec2::new(0.5, -9.81)));
}

#[test]
fn escaped_warning_counts_new_escapes() {
    let mut s = Scene::<D3>::new();
    let m = s.add_material(frict(1e7, 1000.0)).unwrap();
    s.add_body(utils::wall3(0.0, 2, 1, m).unwrap()).unwrap();
    s.add_body(utils::sphere(&s, [0.0, 0.0, 0.5], 0.01, m).unwrap()).unwrap();
    assert_eq!(s.escaped_warning(0), None);
    s.bodies[1].state.pos = Vec3::new(0.0, 0.0, -0.5);
    let w = s.escaped_warning(0).expect("one body below the floor");
    assert_eq!(w.ids, vec![1]);
    assert!(w.to_string().starts_with("1 dynamic body went through a one-sided wall"), "{w}");
    assert_eq!(s.escaped_warning(1), None);
    for k in 0..11 {
        let b = s.add_body(utils::sphere(&s, [k as Real, 0.0, -1.0], 0.01, m).unwrap()).unwrap().index();
        assert_eq!(b, k + 2);
    }
    let msg = s.escaped_warning(1).unwrap().to_string();
    assert!(msg.starts_with("12 dynamic bodies") && msg.contains("#1, #2") && msg.contains(", ..."), "{msg}");
    assert!(!msg.contains("#11"), "{msg}");
}

#[test]
fn run_with_progress_runs_n_steps_and_stays_quiet_when_short() {
    let mut s = Scene::<D3>::new();
    let m = s.add_material(frict(1e7, 1000.0)).unwrap();
    s.add_body(utils::sphere(&s, [0.0, 0.0, 1.0], 0.01, m).unwrap()).unwrap();
    s.add_engine(Engine::ForceResetter);
    s.add_engine(Engine::Newton(NewtonIntegrator::new(0.0, [0.0, 0.0, -9.81])));
    s.dt = 1e-4;
    let mut reports = vec![];
    s.run_with_progress(50, |r| reports.push(*r)).unwrap();
    assert_eq!(s.iter, 50);
    assert!(reports.is_empty(), "a run far shorter than a second shows no progress");
    s.run_with_progress(7, |_| {}).unwrap();
    assert_eq!(s.iter, 57);
}

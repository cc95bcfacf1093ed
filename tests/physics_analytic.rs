//! Analytic checks of contact physics that `tests/physics.rs` does not cover: twisting and
//! sphere–sphere rolling resistance (Eq. 5), the sticking tangential spring and the Coulomb
//! cap, the tangential viscous force, group masks, and the mixing rule of `betan`/`betas`.
//!
//! Most tests impose the kinematics exactly: the bodies are dynamic (so that the pair interacts)
//! but every DOF is blocked, so they keep the velocities set here (NewtonIntegrator: "blocked
//! DOFs keep their velocity"). The relative rotation / displacement of a contact after N steps is
//! then exactly N·(ω2 − ω1)·dt or N·v·dt and the elastic moments and forces can be compared
//! with the analytic value to round-off.
//!
//! Run: `cargo test --profile fasttest --test physics_analytic -- --nocapture`.

use std::f64::consts::PI;

use sudodem::collider::BoundFunctor;
use sudodem::interaction::Contact;
use sudodem::law::{GeomFunctor, LawFunctor, PhysFunctor};
use sudodem::prelude::*;

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

fn rel(a: Real, b: Real) -> Real {
    (a - b).abs() / b.abs()
}

fn rel_v(a: Vec3, b: Vec3) -> Real {
    (a - b).norm() / b.norm()
}

fn harmonic(a: Real, b: Real) -> Real {
    2.0 * a * b / (a + b)
}

/// RolFrictMat with explicit stiffnesses and the Eq. (5) parameters.
#[allow(clippy::too_many_arguments)]
fn rolfrict(
    kn: Real,
    ks: Real,
    friction_angle: Real,
    alpha_kr: Real,
    alpha_ktw: Real,
    eta_roll: Real,
    eta_twist: Real,
) -> Material {
    Material::RolFrict(RolFrictMat {
        frict: FrictMat { friction_angle, density: 2500.0, betan: 0.0, betas: 0.0, ..Default::default() },
        kn,
        ks,
        alpha_kr,
        alpha_ktw,
        eta_roll,
        eta_twist,
    })
}

fn frict(young: Real, poisson: Real, friction_angle: Real, betan: Real, betas: Real, density: Real) -> Material {
    Material::Frict(FrictMat { young, poisson, friction_angle, density, betan, betas })
}

/// ForceResetter, collider, interaction loop (SphereSphere + WallSphere), Newton without damping.
fn add_engines(s: &mut Scene<D3>, phys: PhysFunctor, law: LawFunctor, gravity: [Real; 3]) {
    s.add_engine(Engine::ForceResetter);
    s.add_engine(Engine::Collider(InsertionSortCollider::new(
        vec![BoundFunctor(ShapeKind::Sphere), BoundFunctor(ShapeKind::Wall)],
        -0.5,
    )));
    s.add_engine(Engine::InteractionLoop(InteractionLoop::new(
        vec![GeomFunctor::SphereSphere, GeomFunctor::WallSphere],
        vec![phys],
        vec![law],
    )));
    s.add_engine(Engine::Newton(NewtonIntegrator::new(0.0, gravity)));
}

const ROLLING: LawFunctor = LawFunctor::RollingResistance { use_rolling_resistance: true };

/// A sphere with every DOF blocked (it keeps the velocities it is given).
fn blocked_sphere(s: &Scene<D3>, c: [Real; 3], r: Real, mat: usize, vel: Vec3, ang_vel: Vec3) -> Body<D3> {
    let mut b = sudodem::utils::sphere(s, c, r, mat).unwrap();
    b.state.blocked = State::<D3>::parse_blocked("xyzXYZ").unwrap();
    b.state.vel = vel;
    b.state.ang_vel = ang_vel;
    b
}

/// The only real contact of the scene.
fn the_contact(s: &Scene<D3>) -> &Contact<D3> {
    let real: Vec<_> = s.interactions.list.iter().filter(|i| i.is_real()).collect();
    assert_eq!(real.len(), 1, "expected exactly one contact");
    real[0].contact.as_deref().unwrap()
}

// ---------------------------------------------------------------------------------------------
// 1. Twisting resistance
// ---------------------------------------------------------------------------------------------

/// Two spheres (r1 = 0.01, r2 = 0.015) pressed together by a fixed overlap δ along x, with an
/// imposed relative spin ω about the normal. Materials differ so that the mixing rules are
/// exercised: ks = harmonic(Ks1, Ks2), β_t = min(alphaKtw), etaTwist = min.
/// Analytic: Mt (on body 2) = −ktw θ x̂ with ktw = 0.5 β_t² ks r1 r2 and θ = N ω dt while
/// |Mt| < etaTwist·fn·r_min (fn = kn δ); then |Mt| = etaTwist·fn·r_min; unloading from the cap
/// is elastic again (Mt = −cap + ktw Δθ).
///
/// Bugs caught: a factor 2 in ktw (0.5 vs 1), kn instead of ks (Kn ≠ Ks here), r² or r_max² instead
/// of r1·r2, the larger β instead of the smaller, the absolute spin of one body instead of the
/// relative one, a moment that helps instead of resists, a cap with the larger radius or the
/// 0.65βμ rule when etaTwist ≥ 0, a total-angle (non-incremental) spring (unloading would stay
/// at the cap).
#[test]
fn twisting_resistance_sphere_sphere_elastic_cap_and_unloading() {
    let (r1, r2, delta) = (0.01, 0.015, 1e-4);
    let mut s: Scene<D3> = Scene::new();
    let m1 = s.add_material(rolfrict(1e5, 4e4, 0.5, 1.0, 0.8, -1.0, 0.3)).unwrap();
    let m2 = s.add_material(rolfrict(2e5, 6e4, 0.5, 1.0, 1.2, -1.0, 0.5)).unwrap();
    let (w1, w2) = (-0.4, 0.6); // relative spin ω = 1 rad/s about +x (the normal 1 → 2)
    let i1 = s.add_body(blocked_sphere(&s, [0.0; 3], r1, m1, Vec3::zeros(), Vec3::new(w1, 0.0, 0.0))).unwrap().index();
    let i2 = s
        .add_body(blocked_sphere(&s, [r1 + r2 - delta, 0.0, 0.0], r2, m2, Vec3::zeros(), Vec3::new(w2, 0.0, 0.0)))
        .unwrap()
        .index();
    add_engines(&mut s, PhysFunctor::RolFrict, ROLLING, [0.0; 3]);
    let dt = 1e-5;
    s.dt = dt;

    let kn = harmonic(1e5, 2e5);
    let ks = harmonic(4e4, 6e4);
    let beta_t = 0.8;
    let ktw = 0.5 * beta_t * beta_t * ks * r1 * r2;
    let fnorm = kn * delta;
    let cap = 0.3 * fnorm * r1.min(r2);
    let omega = w2 - w1;
    eprintln!("twist: ktw = {ktw}, cap = {cap} N·m, elastic up to θ = {:.5} rad", cap / ktw);

    // Elastic: 1000 steps, θ = 0.01 rad (cap reached at θ ≈ 0.0174 rad).
    let n1 = 1000u64;
    s.run(n1).unwrap();
    let c = the_contact(&s);
    assert_eq!(c.iter_made_real, 0, "the contact must exist from the first step");
    assert!(rel(c.phys.kn, kn) < 1e-12 && rel(c.phys.ks, ks) < 1e-12);
    assert!((c.geom.depth - delta).abs() < 1e-15 && (c.geom.normal - Vec3::x()).norm() < 1e-15);
    let rs = c.phys.rolling.as_ref().unwrap();
    assert!(rel(rs.params.ktw, ktw) < 1e-12, "ktw {} vs {ktw}", rs.params.ktw);
    let theta = n1 as Real * omega * dt;
    let mt_exp = Vec3::new(-ktw * theta, 0.0, 0.0);
    eprintln!(
        "twist elastic: Mt = {:?} vs {:?} (rel {:.2e})",
        rs.moment_twist.as_slice(),
        mt_exp.as_slice(),
        rel_v(rs.moment_twist, mt_exp)
    );
    assert!(rel_v(rs.moment_twist, mt_exp) < 1e-6, "Mt {:?} vs {mt_exp:?}", rs.moment_twist);
    // The torques the bodies receive: the twisting moment only (no shear: the contact point is on
    // the spin axis), equal and opposite. The rolling moment stays zero (no rolling).
    assert!(rs.moment_bending.norm() < 1e-18);
    let (t1, t2) = (s.forces.fb[i1].1, s.forces.fb[i2].1);
    assert!(rel_v(t2, mt_exp) < 1e-6, "torque on body 2 {t2:?} vs {mt_exp:?}");
    assert!(rel_v(t1, -mt_exp) < 1e-6, "torque on body 1 {t1:?} vs {:?}", -mt_exp);

    // Beyond the cap: θ = 0.03 rad.
    s.run(2000).unwrap();
    let rs = the_contact(&s).phys.rolling.as_ref().unwrap();
    eprintln!("twist saturated: |Mt| = {:.9e} vs cap {cap:.9e}", rs.moment_twist.norm());
    assert!(rel_v(rs.moment_twist, Vec3::new(-cap, 0.0, 0.0)) < 1e-9, "Mt {:?} vs cap {cap}", rs.moment_twist);

    // Unload: reverse the relative spin for 500 steps (Δθ = −0.005 rad): elastic from the cap.
    s.bodies[i1].state.ang_vel.x = -w1;
    s.bodies[i2].state.ang_vel.x = -w2;
    s.run(500).unwrap();
    let rs = the_contact(&s).phys.rolling.as_ref().unwrap();
    let mt_unload = -cap + ktw * 500.0 * omega * dt;
    eprintln!("twist unloading: Mt = {:.9e} vs {mt_unload:.9e}", rs.moment_twist.x);
    assert!(rel(rs.moment_twist.x, mt_unload) < 1e-6, "Mt {} vs {mt_unload}", rs.moment_twist.x);
}

/// A sphere on a wall with a fixed overlap, spun about the wall normal; etaTwist < 0, so the
/// cap is Eq. (5b)'s 0.65 β_t μ fn r. The wall takes the sphere's radius: ktw = 0.5 β_t² ks r².
/// Bugs caught: the wall's "radius" not being the sphere's (ktw off), the 0.65βμ rule missing μ
/// or β, the cap taken on something else than fn = kn δ.
#[test]
fn twisting_resistance_sphere_on_wall_default_cap() {
    let (r, delta, mu): (Real, Real, Real) = (0.01, 2e-4, 0.4);
    let mut s: Scene<D3> = Scene::new();
    let mw = s.add_material(rolfrict(3e5, 1e5, 0.9, 1.0, 1.5, -1.0, -1.0)).unwrap();
    let ms = s.add_material(rolfrict(1e5, 5e4, mu.atan(), 1.0, 0.9, -1.0, -1.0)).unwrap();
    s.add_body(sudodem::utils::wall3(0.0, 2, 1, mw).unwrap()).unwrap();
    let w = -2.0;
    let id = s
        .add_body(blocked_sphere(&s, [0.0, 0.0, r - delta], r, ms, Vec3::zeros(), Vec3::new(0.0, 0.0, w)))
        .unwrap()
        .index();
    add_engines(&mut s, PhysFunctor::RolFrict, ROLLING, [0.0, 0.0, -9.81]);
    let dt = 1e-5;
    s.dt = dt;
    let (kn, ks, beta) = (harmonic(3e5, 1e5), harmonic(1e5, 5e4), 0.9);
    let ktw = 0.5 * beta * beta * ks * r * r;
    let cap = 0.65 * beta * mu * kn * delta * r;
    eprintln!("wall twist: ktw = {ktw}, cap = {cap}, θ_cap = {}", cap / ktw);
    // θ_cap ≈ 0.0134 rad; 300 steps give |θ| = 0.006 rad.
    s.run(300).unwrap();
    let rs = the_contact(&s).phys.rolling.as_ref().unwrap();
    let mt_exp = -ktw * 300.0 * w * dt;
    assert!(rel(rs.params.ktw, ktw) < 1e-12, "ktw {} vs {ktw}", rs.params.ktw);
    assert!(rel(rs.moment_twist.z, mt_exp) < 1e-6, "Mt {} vs {mt_exp}", rs.moment_twist.z);
    assert!(rel(s.forces.fb[id].1.z, mt_exp) < 1e-6, "torque {:?}", s.forces.fb[id].1);
    s.run(1200).unwrap();
    let rs = the_contact(&s).phys.rolling.as_ref().unwrap();
    eprintln!("wall twist saturated: Mt = {:.9e} vs {cap:.9e}", rs.moment_twist.z);
    assert!(rel(rs.moment_twist.z, cap) < 1e-9, "Mt {} vs cap {cap}", rs.moment_twist.z);
    assert!(rs.moment_twist.x.abs() < 1e-18 && rs.moment_twist.y.abs() < 1e-18);
}

// ---------------------------------------------------------------------------------------------
// 2. Sphere–sphere rolling stiffness
// ---------------------------------------------------------------------------------------------

/// Two spheres (r1 = 0.01, r2 = 0.015) at a fixed overlap along x, with an imposed relative
/// rotation rate (0.5, 0.6, 0.8) rad/s: its component about the normal (x) is a twist, the rest
/// (0, 0.6, 0.8) is rolling. Frictionless (μ = 0): no shear force and a zero twist cap, so the
/// torque on each body is the rolling moment alone.
/// Analytic: Mr (on body 2) = −kr θ_roll with kr = 0.25 β_r² kn r1 r2 (β_r = min alphaKr), while
/// |Mr| < 0.25 ξ β_r fn r_min (ξ = min etaRoll); then |Mr| equals that cap, along −θ_roll.
///
/// Bugs caught: ks instead of kn (Ks ≠ Kn), 0.5 instead of 0.25, r² instead of r1 r2, a twist
/// component left in the rolling moment, max instead of min of β or ξ, the cap with the
/// larger radius or without β.
#[test]
fn rolling_stiffness_sphere_sphere_elastic_and_cap() {
    let (r1, r2, delta) = (0.01, 0.015, 1e-4);
    let mut s: Scene<D3> = Scene::new();
    let m1 = s.add_material(rolfrict(1e5, 3e4, 0.0, 0.5, 1.0, 1.2, -1.0)).unwrap();
    let m2 = s.add_material(rolfrict(2e5, 3e4, 0.0, 0.7, 1.0, 0.8, -1.0)).unwrap();
    let w1 = Vec3::new(-0.2, -0.2, 0.3);
    let w2 = w1 + Vec3::new(0.5, 0.6, 0.8);
    let i1 = s.add_body(blocked_sphere(&s, [0.0; 3], r1, m1, Vec3::zeros(), w1)).unwrap().index();
    let i2 = s.add_body(blocked_sphere(&s, [r1 + r2 - delta, 0.0, 0.0], r2, m2, Vec3::zeros(), w2)).unwrap().index();
    add_engines(&mut s, PhysFunctor::RolFrict, ROLLING, [0.0; 3]);
    let dt = 1e-5;
    s.dt = dt;
    let kn = harmonic(1e5, 2e5);
    let (beta, xi) = (0.5, 0.8);
    let kr = 0.25 * beta * beta * kn * r1 * r2;
    let cap = 0.25 * xi * beta * kn * delta * r1.min(r2);
    let roll_rate = Vec3::new(0.0, 0.6, 0.8);
    eprintln!("rolling: kr = {kr}, cap = {cap}, θ_cap = {:.5} rad", cap / kr);

    let n1 = 500u64; // |θ_roll| = 0.005 rad (cap at ≈ 0.0107 rad)
    s.run(n1).unwrap();
    let rs = the_contact(&s).phys.rolling.as_ref().unwrap();
    assert!(rel(rs.params.kr, kr) < 1e-12, "kr {} vs {kr}", rs.params.kr);
    let mr_exp = roll_rate * (-kr * n1 as Real * dt);
    eprintln!(
        "rolling elastic: Mr = {:?} vs {:?} (rel {:.2e})",
        rs.moment_bending.as_slice(),
        mr_exp.as_slice(),
        rel_v(rs.moment_bending, mr_exp)
    );
    assert!(rel_v(rs.moment_bending, mr_exp) < 1e-6, "Mr {:?} vs {mr_exp:?}", rs.moment_bending);
    assert!(rs.moment_bending.x.abs() < 1e-12 * mr_exp.norm(), "rolling moment has a twist part");
    // μ = 0 → twist cap 0: no twisting moment; torques are ±Mr.
    assert!(rs.moment_twist.norm() < 1e-18);
    assert!(rel_v(s.forces.fb[i2].1, mr_exp) < 1e-6, "torque on 2 {:?}", s.forces.fb[i2].1);
    assert!(rel_v(s.forces.fb[i1].1, -mr_exp) < 1e-6, "torque on 1 {:?}", s.forces.fb[i1].1);

    s.run(1500).unwrap(); // |θ_roll| = 0.02 rad
    let rs = the_contact(&s).phys.rolling.as_ref().unwrap();
    let mr_cap = roll_rate * (-cap / roll_rate.norm());
    eprintln!("rolling saturated: |Mr| = {:.9e} vs cap {cap:.9e}", rs.moment_bending.norm());
    assert!(rel_v(rs.moment_bending, mr_cap) < 1e-9, "Mr {:?} vs {mr_cap:?}", rs.moment_bending);
}

// ---------------------------------------------------------------------------------------------
// 3. Sticking tangential spring, Coulomb cap, tangential viscous force
// ---------------------------------------------------------------------------------------------

/// Sphere (FrictMat, r = 0.01) at a fixed overlap δ on a wall of another FrictMat, moved at a
/// constant tangential velocity v = (0.008, −0.006, 0) (all DOFs blocked).
/// kn = harmonic(E_w r, E_s r), ks = harmonic(E_w ν_w r, E_s ν_s r) (the wall takes the sphere's
/// radius), μ = tan(min φ).
/// Analytic: Fs (on the sphere) = −ks u with u = N v dt while ks |u| < μ kn δ, then
/// |Fs| = μ kn δ along −v̂; the normal force stays kn δ ẑ.
///
/// Bugs caught: a factor 2 in ks, ks = kn, the harmonic mean of E with the mean of ν, the
/// larger friction angle, the cap on something else than kn δ, a shear force in the direction
/// of motion.
#[test]
fn sticking_tangential_spring_then_coulomb_sliding() {
    let (r, delta) = (0.01, 1e-4);
    let (ew, nuw, phiw) = (2e7, 0.4, 0.6);
    let (es, nus, phis) = (1e7, 0.3, 0.5);
    let mut s: Scene<D3> = Scene::new();
    let mw = s.add_material(frict(ew, nuw, phiw, 0.0, 0.0, 2500.0)).unwrap();
    let ms = s.add_material(frict(es, nus, phis, 0.0, 0.0, 2500.0)).unwrap();
    s.add_body(sudodem::utils::wall3(0.0, 2, 1, mw).unwrap()).unwrap();
    let v = Vec3::new(0.008, -0.006, 0.0); // |v| = 0.01 m/s
    let id = s.add_body(blocked_sphere(&s, [0.0, 0.0, r - delta], r, ms, v, Vec3::zeros())).unwrap().index();
    add_engines(&mut s, PhysFunctor::Frict, LawFunctor::CundallStrack, [0.0, 0.0, -9.81]);
    let dt = 1e-5;
    s.dt = dt;
    let kn = harmonic(ew * r, es * r);
    let ks = harmonic(ew * nuw * r, es * nus * r);
    let mu = phis.tan();
    let fn_ = kn * delta;
    eprintln!("shear: kn = {kn}, ks = {ks}, μ Fn = {}, slip at |u| = {:.4e} m", mu * fn_, mu * fn_ / ks);

    let n1 = 1000u64; // |u| = 1e-4 m < μ Fn / ks ≈ 1.67e-4 m
    s.run(n1).unwrap();
    let c = the_contact(&s);
    assert!(rel(c.phys.kn, kn) < 1e-12 && rel(c.phys.ks, ks) < 1e-12, "kn {} ks {}", c.phys.kn, c.phys.ks);
    let u = v * (n1 as Real * dt);
    let fs_exp = -u * ks;
    let f = s.forces.fb[id].0;
    let fs = Vec3::new(f.x, f.y, 0.0);
    eprintln!("sticking: Fs = {:?} vs −ks u = {:?} (rel {:.2e})", fs.as_slice(), fs_exp.as_slice(), rel_v(fs, fs_exp));
    assert!(!c.phys.sliding);
    assert!(rel_v(c.phys.shear_force, fs_exp) < 1e-6, "shear force {:?} vs {fs_exp:?}", c.phys.shear_force);
    assert!(rel_v(fs, fs_exp) < 1e-6, "force on the sphere {fs:?} vs {fs_exp:?}");
    assert!(rel(f.z, fn_) < 1e-12, "normal force {} vs {fn_}", f.z);

    s.run(2000).unwrap(); // |u| = 3e-4 m: sliding
    let c = the_contact(&s);
    let f = s.forces.fb[id].0;
    let fs = Vec3::new(f.x, f.y, 0.0);
    let fs_slide = -v / v.norm() * (mu * fn_);
    eprintln!("sliding: |Fs| = {:.9} vs μ Fn = {:.9}", fs.norm(), mu * fn_);
    assert!(c.phys.sliding);
    assert!(rel_v(fs, fs_slide) < 1e-9, "sliding force {fs:?} vs {fs_slide:?}");
    assert!(rel(f.z, fn_) < 1e-12);
}

/// The tangential viscous force −2βs√(m̄ ks)·vt, βs the larger of the two materials, m̄ the
/// sphere's mass against the fixed wall, applied only while the contact sticks.
/// Same kinematics as above (sphere moved at v on a wall); the wall has βs = 0.3, the sphere 0.1.
/// Analytic: sticking: Fs = −ks N v dt − 2·0.3·√(m ks)·v; sliding: |Fs| = μ kn δ (no viscous part).
///
/// Bugs caught: min instead of max βs, the viscous force kept while sliding, m̄ = m/2 (the
/// two-body formula against a fixed wall), a missing factor 2.
#[test]
fn tangential_viscous_force_larger_betas_only_while_sticking() {
    let (r, delta) = (0.01, 1e-4);
    let mut s: Scene<D3> = Scene::new();
    let mw = s.add_material(frict(1e7, 0.3, 0.5, 0.0, 0.3, 2500.0)).unwrap();
    let ms = s.add_material(frict(1e7, 0.3, 0.5, 0.0, 0.1, 2500.0)).unwrap();
    s.add_body(sudodem::utils::wall3(0.0, 2, 1, mw).unwrap()).unwrap();
    let v = Vec3::new(0.01, 0.0, 0.0);
    let id = s.add_body(blocked_sphere(&s, [0.0, 0.0, r - delta], r, ms, v, Vec3::zeros())).unwrap().index();
    let m = s.bodies[id].state.mass;
    add_engines(&mut s, PhysFunctor::Frict, LawFunctor::CundallStrack, [0.0; 3]);
    let dt = 1e-5;
    s.dt = dt;
    let (kn, ks, mu) = (1e7 * r, 0.3e7 * r, (0.5 as Real).tan());
    let cs = 2.0 * 0.3 * (m * ks).sqrt();
    // |u| = 5e-5 m; elastic 1.5 N, viscous cs·v ≈ 0.034 N, μ kn δ ≈ 5.5 N.
    s.run(500).unwrap();
    let fx = s.forces.fb[id].0.x;
    let fx_exp = -ks * 500.0 * v.x * dt - cs * v.x;
    eprintln!("viscous shear: Fx = {fx:.9} vs {fx_exp:.9} (elastic part {:.9})", -ks * 500.0 * v.x * dt);
    assert!(rel(fx, fx_exp) < 1e-6, "Fx {fx} vs {fx_exp}");
    assert!(rel(the_contact(&s).phys.shear_viscous.x, -cs * v.x) < 1e-9);
    s.run(2000).unwrap(); // |u| = 2.5e-4 m: sliding (slip at μ kn δ / ks ≈ 1.82e-4 m)
    let fx = s.forces.fb[id].0.x;
    assert!(the_contact(&s).phys.sliding);
    assert!(rel(fx, -mu * kn * delta) < 1e-9, "sliding Fx {fx} vs {}", -mu * kn * delta);
}

// ---------------------------------------------------------------------------------------------
// 4. Group masks
// ---------------------------------------------------------------------------------------------

/// Two overlapping spheres (overlap δ) with masks `ma`, `mb`, no gravity: returns (number of
/// potential interactions, force on body 2 after one step, final velocity of body 2).
fn mask_pair(ma: i32, mb: i32) -> (usize, usize, Vec3, Vec3) {
    let (r, delta) = (0.01, 1e-4);
    let mut s: Scene<D3> = Scene::new();
    let mat = s.add_material(frict(1e7, 0.3, 0.5, 0.0, 0.0, 2500.0)).unwrap();
    let mut a = sudodem::utils::sphere(&s, [0.0; 3], r, mat).unwrap();
    let mut b = sudodem::utils::sphere(&s, [2.0 * r - delta, 0.0, 0.0], r, mat).unwrap();
    a.mask = ma;
    b.mask = mb;
    s.add_body(a).unwrap();
    let ib = s.add_body(b).unwrap().index();
    add_engines(&mut s, PhysFunctor::Frict, LawFunctor::CundallStrack, [0.0; 3]);
    s.dt = 1e-6;
    s.step().unwrap();
    let f = s.forces.fb[ib].0;
    let n_pot = s.interactions.len();
    let n_real = s.interactions.count_real();
    s.run(9).unwrap();
    (n_pot, n_real, f, s.bodies[ib].state.vel)
}

/// Masks sharing no bit: no interaction at all, no force, no motion. Sharing a bit (3 & 2,
/// 5 & 4): a contact with Fn = kn δ (kn = E r for equal spheres).
/// Bugs caught: `mask1 | mask2 != 0` (1, 2 would interact), `mask1 == mask2` (3, 2 would not),
/// masks ignored.
#[test]
fn masks_sharing_no_bit_do_not_interact() {
    for (ma, mb) in [(1, 2), (4, 3), (0b1010, 0b0101)] {
        let (n_pot, n_real, f, v) = mask_pair(ma, mb);
        assert_eq!((n_pot, n_real), (0, 0), "masks {ma:#b}, {mb:#b}: {n_pot} interactions");
        assert_eq!(f, Vec3::zeros(), "masks {ma:#b}, {mb:#b}: force {f:?}");
        assert_eq!(v, Vec3::zeros());
    }
    let kn_delta = 1e7 * 0.01 * 1e-4;
    for (ma, mb) in [(3, 2), (5, 4), (1, 1)] {
        let (_, n_real, f, v) = mask_pair(ma, mb);
        assert_eq!(n_real, 1, "masks {ma:#b}, {mb:#b} share a bit");
        assert!(rel(f.x, kn_delta) < 1e-9 && f.y == 0.0 && f.z == 0.0, "masks {ma}, {mb}: force {f:?} vs {kn_delta}");
        assert!(v.x > 0.0);
    }
}

/// A sphere falling onto a wall whose mask shares no bit with its own passes through it; with a
/// shared bit it rests on it.
#[test]
fn mask_against_a_wall() {
    for (wall_mask, stops) in [(2, false), (3, true)] {
        let r = 0.01;
        let mut s: Scene<D3> = Scene::new();
        let mat = s.add_material(frict(1e7, 0.3, 0.5, 0.0, 0.0, 2500.0)).unwrap();
        let mut w = sudodem::utils::wall3(0.0, 2, 1, mat).unwrap();
        w.mask = wall_mask;
        s.add_body(w).unwrap();
        let id = s.add_body(sudodem::utils::sphere(&s, [0.0, 0.0, 1.2 * r], r, mat).unwrap()).unwrap().index();
        s.add_engine(Engine::ForceResetter);
        s.add_engine(Engine::Collider(InsertionSortCollider::new(
            vec![BoundFunctor(ShapeKind::Sphere), BoundFunctor(ShapeKind::Wall)],
            -0.5,
        )));
        s.add_engine(Engine::InteractionLoop(InteractionLoop::new(
            vec![GeomFunctor::SphereSphere, GeomFunctor::WallSphere],
            vec![PhysFunctor::Frict],
            vec![LawFunctor::CundallStrack],
        )));
        s.add_engine(Engine::Newton(NewtonIntegrator::new(0.5, [0.0, 0.0, -9.81])));
        s.dt = 1e-5;
        s.run(20_000).unwrap();
        let z = s.bodies[id].state.pos.z;
        if stops {
            assert!((z - r).abs() < 1e-4, "wall mask {wall_mask}: z = {z}");
        } else {
            assert!(z < -2.0 * r, "wall mask {wall_mask}: the sphere should have fallen through, z = {z}");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 5. betan mixing: the larger of the two materials
// ---------------------------------------------------------------------------------------------

/// Restitution of the 1-DOF oscillator δ'' = −max(δ + 2βδ', 0) (ω0 = 1, δ(0) = 0, δ'(0) = 1):
/// the normal force kn δ + cn δ', cn = 2β√(m̄ kn), is never tensile. Integrated by RK4 with step h
/// until δ returns to 0; returns e = −δ'(end).
fn e_clipped_rk4(beta: Real, h: Real) -> Real {
    let acc = |x: Real, v: Real| -(x + 2.0 * beta * v).max(0.0);
    let (mut x, mut v, mut t) = (0.0f64, 1.0f64, 0.0f64);
    loop {
        let (k1x, k1v) = (v, acc(x, v));
        let (k2x, k2v) = (v + 0.5 * h * k1v, acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v));
        let (k3x, k3v) = (v + 0.5 * h * k2v, acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v));
        let (k4x, k4v) = (v + h * k3v, acc(x + h * k3x, v + h * k3v));
        let xn = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        let vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        if t > 0.0 && xn <= 0.0 {
            let f = x / (x - xn);
            return -(v + f * (vn - v));
        }
        x = xn;
        v = vn;
        t += h;
        assert!(t < 100.0);
    }
}

/// Closed form of the same: the force δ + 2βδ' first vanishes at ωd t_f = π − atan(2βωd/(1 − 2β²))
/// (ωd = √(1 − β²), β < 1/√2); afterwards the bodies coast apart at −δ'(t_f), with
/// δ'(t) = e^{−βt}(cos ωd t − β/ωd sin ωd t).
fn e_clipped_closed(beta: Real) -> Real {
    let wd = (1.0 - beta * beta).sqrt();
    let tf = (PI - (2.0 * beta * wd / (1.0 - 2.0 * beta * beta)).atan()) / wd;
    -(-beta * tf).exp() * ((wd * tf).cos() - beta / wd * (wd * tf).sin())
}

/// Two free spheres (r1 = 0.01, ρ1 = 2500; r2 = 0.015, ρ2 = 5000) head-on along x with materials
/// of βn = `b1` and `b2`, approach speed 1 m/s, zero momentum; returns the restitution coefficient.
fn pair_restitution(b1: Real, b2: Real) -> Real {
    let (r1, r2, young, v0, gap) = (0.01, 0.015, 1e7, 1.0, 1e-4);
    let mut s: Scene<D3> = Scene::new();
    let mat1 = s.add_material(frict(young, 0.3, 0.0, b1, 0.0, 2500.0)).unwrap();
    let mat2 = s.add_material(frict(young, 0.3, 0.0, b2, 0.0, 5000.0)).unwrap();
    let mut a = sudodem::utils::sphere(&s, [0.0; 3], r1, mat1).unwrap();
    let mut b = sudodem::utils::sphere(&s, [r1 + r2 + gap, 0.0, 0.0], r2, mat2).unwrap();
    let (m1, m2) = (a.state.mass, b.state.mass);
    a.state.vel = Vec3::new(v0 * m2 / (m1 + m2), 0.0, 0.0);
    b.state.vel = Vec3::new(-v0 * m1 / (m1 + m2), 0.0, 0.0);
    let ia = s.add_body(a).unwrap().index();
    let ib = s.add_body(b).unwrap().index();
    add_engines(&mut s, PhysFunctor::Frict, LawFunctor::CundallStrack, [0.0; 3]);
    let kn = harmonic(young * r1, young * r2);
    let omega0 = (kn * (m1 + m2) / (m1 * m2)).sqrt();
    s.dt = PI / omega0 / 4000.0;
    let mut touched = false;
    for _ in 0..100_000 {
        s.step().unwrap();
        let real = s.interactions.count_real();
        if real > 0 {
            touched = true;
            let p = the_contact(&s);
            assert!(rel(p.phys.betan, b1.max(b2)) < 1e-15);
        } else if touched {
            break;
        }
    }
    assert!(touched && s.interactions.count_real() == 0, "no complete impact");
    (s.bodies[ib].state.vel.x - s.bodies[ia].state.vel.x) / v0
}

/// βn = 0.1 and 0.4 (either order): e equals the clipped spring–dashpot value for β = 0.4, and
/// differs clearly from the values for min (0.1) and mean (0.25).
/// Bugs caught: min, mean, or the first/second body's material instead of the max; the classic
/// unclipped formula e = exp(−πβ/√(1−β²)) would also be off (tension allowed).
#[test]
fn betan_mixing_uses_the_larger_ratio() {
    // The RK4 integration and the closed form agree.
    for beta in [0.1, 0.25, 0.4] {
        let (a, b) = (e_clipped_rk4(beta, 1e-5), e_clipped_closed(beta));
        assert!(rel(a, b) < 1e-7, "β = {beta}: RK4 {a} vs closed form {b}");
    }
    let e_max = e_clipped_closed(0.4);
    let e_min = e_clipped_closed(0.1);
    let e_mean = e_clipped_closed(0.25);
    let e_classic = (-PI * 0.4 / (1.0 - 0.16 as Real).sqrt()).exp();
    let tol = 0.002;
    assert!(rel(e_min, e_max) > 10.0 * tol && rel(e_mean, e_max) > 10.0 * tol && rel(e_classic, e_max) > 5.0 * tol);
    for (b1, b2) in [(0.1, 0.4), (0.4, 0.1)] {
        let e = pair_restitution(b1, b2);
        eprintln!(
            "betan ({b1}, {b2}): e = {e:.6}; clipped model β=max {e_max:.6} (rel {:.2e}), β=mean {e_mean:.6}, β=min {e_min:.6}, unclipped β=max {e_classic:.6}",
            rel(e, e_max)
        );
        assert!(rel(e, e_max) < tol, "βn ({b1}, {b2}): e = {e} vs {e_max} for β = max");
    }
}

/// The contact point of a sphere–sphere contact in a scene (the engine's `Ig2_Sphere_Sphere`
/// path, which the scene-free `contact::query` does not take): midway into the overlap,
/// c1 + (r1 − δ/2) n, with point1/point2 on the two surfaces. A contact point moved onto one
/// surface survived the first mutation check; with unequal radii it moves the torques too.
#[test]
fn sphere_sphere_contact_point_in_a_scene_is_mid_overlap() {
    let mut s: Scene<D3> = Scene::new();
    let m = s.add_material(frict(1e7, 0.3, 0.5, 0.0, 0.0, 1000.0)).unwrap();
    let n = Vec3::new(2.0, -1.0, 2.0).normalize();
    let c1 = Vec3::new(0.1, 0.2, 0.3);
    let c2 = c1 + n * (0.03 + 0.01 - 0.002); // r1 = 0.03, r2 = 0.01, depth 0.002
    let a = blocked_sphere(&s, [c1.x, c1.y, c1.z], 0.03, m, Vec3::zeros(), Vec3::zeros());
    let b = blocked_sphere(&s, [c2.x, c2.y, c2.z], 0.01, m, Vec3::zeros(), Vec3::zeros());
    let (ia, ib) = (s.add_body(a).unwrap().index(), s.add_body(b).unwrap().index());
    add_engines(&mut s, PhysFunctor::Frict, LawFunctor::CundallStrack, [0.0; 3]);
    s.dt = 1e-7;
    s.step().unwrap();
    let i = s.interactions.get(ia as u32, ib as u32).expect("interaction");
    let g = i.geom().expect("touching");
    let sign = if i.id1 as usize == ia { 1.0 } else { -1.0 };
    assert!((g.depth - 0.002).abs() < 1e-15, "depth {}", g.depth);
    assert!((g.normal * sign - n).norm() < 1e-14);
    let expected = c1 + n * (0.03 - 0.001);
    assert!((g.contact_point - expected).norm() < 1e-15, "contact point {:?} vs {:?}", g.contact_point, expected);
    let (p1, p2) = if sign > 0.0 { (g.point1(), g.point2()) } else { (g.point2(), g.point1()) };
    assert!((p1 - (c1 + n * 0.03)).norm() < 1e-15 && (p2 - (c2 - n * 0.01)).norm() < 1e-15);
}

/// The Coulomb cap acts on the elastic normal force kn·δ (README, Eq. 3), not on the total with
/// the viscous part: two spheres approaching along the normal at vn (βn = 0.5, so the viscous
/// normal force is large) while sliding tangentially. |Fs| = tan φ · kn · δ to round-off at every
/// step. (Survivor of the first mutation check.)
#[test]
fn coulomb_cap_uses_the_elastic_normal_force_while_approaching() {
    let mut s: Scene<D3> = Scene::new();
    let m = s.add_material(frict(1e7, 0.3, 0.4, 0.5, 0.0, 1000.0)).unwrap();
    let r = 0.01;
    let a = blocked_sphere(&s, [0.0, 0.0, 0.0], r, m, Vec3::zeros(), Vec3::zeros());
    // approaching at 0.1 m/s (viscous normal force comparable to the elastic one), sliding at
    // 1 m/s (far beyond the sticking range)
    let b = blocked_sphere(&s, [2.0 * r - 1e-5, 0.0, 0.0], r, m, Vec3::new(-0.1, 1.0, 0.0), Vec3::zeros());
    s.add_body(a).unwrap();
    s.add_body(b).unwrap();
    add_engines(&mut s, PhysFunctor::Frict, LawFunctor::CundallStrack, [0.0; 3]);
    s.dt = 1e-6;
    let mut checked = 0;
    for _ in 0..200 {
        s.step().unwrap();
        let c = the_contact(&s);
        let g = &c.geom;
        let p = &c.phys;
        let elastic = p.kn * g.depth;
        assert!(p.normal_viscous.abs() > 0.3 * elastic, "the viscous normal force must matter");
        if p.sliding {
            assert!(
                rel(p.shear_force.norm(), p.tan_phi * elastic) < 1e-12,
                "{} vs {}",
                p.shear_force.norm(),
                p.tan_phi * elastic
            );
            checked += 1;
        }
    }
    assert!(checked > 150, "sliding in {checked} of 200 steps");
}

/// A sticking shear force turns with the contact when the pair turns rigidly: spun about the
/// normal by θ it becomes R(θ)·Fs (the rotation by the mean spin, README), and its magnitude and
/// its orthogonality to the normal stay. (Survivor of the first mutation check: the shear force
/// not rotated.)
#[test]
fn sticking_shear_force_turns_with_a_rigidly_spinning_pair() {
    let mut s: Scene<D3> = Scene::new();
    let m = s.add_material(frict(1e7, 0.3, 0.5, 0.0, 0.0, 1000.0)).unwrap();
    let r = 0.01;
    let a = blocked_sphere(&s, [0.0, 0.0, 0.0], r, m, Vec3::zeros(), Vec3::zeros());
    let b = blocked_sphere(&s, [2.0 * r - 1e-4, 0.0, 0.0], r, m, Vec3::new(0.0, 1e-3, 0.0), Vec3::zeros());
    let (ia, ib) = (s.add_body(a).unwrap().index(), s.add_body(b).unwrap().index());
    add_engines(&mut s, PhysFunctor::Frict, LawFunctor::CundallStrack, [0.0; 3]);
    s.dt = 1e-6;
    // Load the spring: 100 steps of tangential displacement along y (1e-7 m, sticking).
    for _ in 0..100 {
        s.step().unwrap();
    }
    let f0 = the_contact(&s).phys.shear_force;
    assert!(
        !the_contact(&s).phys.sliding && f0.norm() > 0.0 && (f0.y.abs() - f0.norm()).abs() < 1e-9 * f0.norm(),
        "{f0:?}"
    );
    // Spin both about the line of centres (the normal n, which the loading tilted by 5e-6 from x)
    // at ω: a rigid motion of the pair, no tangential increment.
    let w = 2.0;
    let n = (s.bodies[ib].state.pos - s.bodies[ia].state.pos).normalize();
    s.bodies[ib].state.vel = Vec3::zeros();
    s.bodies[ia].state.ang_vel = n * w;
    s.bodies[ib].state.ang_vel = n * w;
    let n_steps = 100_000; // θ = ω n dt = 0.2 rad
    for _ in 0..n_steps {
        s.step().unwrap();
    }
    let th = w * n_steps as Real * s.dt;
    let fs = the_contact(&s).phys.shear_force;
    // f0 turned about n by θ (Rodrigues)
    let expected = f0 * th.cos() + n.cross(&f0) * th.sin() + n * (n.dot(&f0) * (1.0 - th.cos()));
    // (the per-step rotation is exact to O((ω dt)²): 2e-7 of |Fs| after 1e5 steps, measured)
    assert!(rel(fs.norm(), f0.norm()) < 1e-6, "|Fs| {} vs {}", fs.norm(), f0.norm());
    assert!((fs - expected).norm() < 1e-5 * f0.norm(), "Fs {fs:?} vs {expected:?}");
    assert!(fs.dot(&n).abs() < 1e-12 * f0.norm(), "Fs leaves the tangent plane: {fs:?}");
}

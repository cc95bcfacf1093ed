//! Independent physics verification tests: every test compares the simulation with an analytic
//! (or independently integrated) solution, with a tolerance a wrong implementation would fail.
//!
//! Run: `cargo test --release --test physics -- --nocapture` (the measured numbers are printed).

use std::f64::consts::PI;

use sudodem::collider::BoundFunctor;
use sudodem::law::{GeomFunctor, LawFunctor, PhysFunctor};
use sudodem::prelude::*;

const G: Real = 9.81;

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

fn frict(young: Real, poisson: Real, friction_angle: Real, density: Real, betan: Real) -> Material {
    Material::Frict(FrictMat { young, poisson, friction_angle, density, betan, betas: 0.0 })
}

/// The usual engine list: ForceResetter, collider, interaction loop, Newton.
fn add_engines(
    s: &mut Scene<D3>,
    geom: Vec<GeomFunctor>,
    phys: PhysFunctor,
    law: LawFunctor,
    damping: Real,
    gravity: [Real; 3],
) {
    s.add_engine(Engine::ForceResetter);
    s.add_engine(Engine::Collider(InsertionSortCollider::new(
        vec![BoundFunctor(ShapeKind::Sphere), BoundFunctor(ShapeKind::Wall)],
        -0.5,
    )));
    s.add_engine(Engine::InteractionLoop(InteractionLoop::new(geom, vec![phys], vec![law])));
    s.add_engine(Engine::Newton(NewtonIntegrator::new(damping, gravity)));
}

fn rel(a: Real, b: Real) -> Real {
    (a - b).abs() / b.abs()
}

/// Tiny deterministic PRNG (splitmix64) for initial conditions.
struct Rng(u64);
impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [-1, 1).
    fn sym(&mut self) -> Real {
        (self.next_u64() >> 11) as Real / (1u64 << 53) as Real * 2.0 - 1.0
    }
}

// ---------------------------------------------------------------------------------------------
// 1. Free fall
// ---------------------------------------------------------------------------------------------

/// Free fall without contacts. Analytic: z(t) = z0 − g t²/2, x(t) = x0 + vx t, vz(t) = −g t.
/// Leapfrog from v(−dt/2) = v0 gives exactly z_n = z0 − g dt² n(n+1)/2 = z0 − g t²/2 − g t dt/2,
/// i.e. an O(dt) offset of relative size dt/t of the fall distance.
#[test]
fn free_fall() {
    let mut s: Scene<D3> = Scene::new();
    let mat = s.add_material(frict(1e7, 0.3, 0.5, 2500.0, 0.0)).unwrap();
    let (x0, z0, vx) = (0.3, 10.0, 1.5);
    let mut b = sudodem::utils::sphere(&s, [x0, 0.0, z0], 0.1, mat).unwrap();
    b.state.vel = Vec3::new(vx, 0.0, 0.0);
    s.add_body(b).unwrap();
    add_engines(
        &mut s,
        vec![GeomFunctor::SphereSphere, GeomFunctor::WallSphere],
        PhysFunctor::Frict,
        LawFunctor::CundallStrack,
        0.0,
        [0.0, 0.0, -G],
    );
    let dt = 1e-4;
    let n: u64 = 10_000;
    s.dt = dt;
    s.run(n).unwrap();
    let t = n as Real * dt;
    let st = &s.bodies[0].state;
    let fall = z0 - st.pos.z;
    let fall_exact = 0.5 * G * t * t;
    let nn = n as Real;
    let fall_leapfrog = G * dt * dt * nn * (nn + 1.0) / 2.0;
    eprintln!(
        "free fall: t = {t}, fall = {fall:.9}, analytic {fall_exact:.9} (rel {:.2e}), leapfrog exact {fall_leapfrog:.9}",
        rel(fall, fall_exact)
    );
    assert!((s.time - t).abs() < 1e-9, "scene.time {} vs {t}", s.time);
    assert!(rel(fall, fall_exact) < 1e-3, "fall {fall} vs {fall_exact}");
    // The discrete leapfrog sequence is reproduced to round-off.
    assert!(rel(fall, fall_leapfrog) < 1e-9, "fall {fall} vs leapfrog {fall_leapfrog}");
    assert!(rel(-st.vel.z, G * t) < 1e-9, "vz {} vs {}", st.vel.z, -G * t);
    assert!(rel(st.pos.x - x0, vx * t) < 1e-9, "x {} vs {}", st.pos.x, x0 + vx * t);
    assert_eq!(st.pos.y, 0.0);
    assert_eq!(st.ang_vel, Vec3::zeros());
}

/// Free fall with local damping α: a ← a − α a sign(a v). On the first step v = 0 (no damping),
/// afterwards a·v > 0, so v_n = −g dt − (n−1)(1−α) g dt: the fall follows (1−α) g t²/2 up to
/// O(dt/t). A horizontal velocity with no force stays constant (a = 0 is not damped).
#[test]
fn free_fall_with_local_damping() {
    let alpha = 0.3;
    let mut s: Scene<D3> = Scene::new();
    let mat = s.add_material(frict(1e7, 0.3, 0.5, 2500.0, 0.0)).unwrap();
    let mut b = sudodem::utils::sphere(&s, [0.0, 0.0, 10.0], 0.1, mat).unwrap();
    b.state.vel = Vec3::new(1.5, 0.0, 0.0);
    s.add_body(b).unwrap();
    add_engines(
        &mut s,
        vec![GeomFunctor::SphereSphere],
        PhysFunctor::Frict,
        LawFunctor::CundallStrack,
        alpha,
        [0.0, 0.0, -G],
    );
    let dt = 1e-4;
    let n = 10_000u64;
    s.dt = dt;
    s.run(n).unwrap();
    let t = n as Real * dt;
    let st = &s.bodies[0].state;
    let v_exp = -G * dt - (n as Real - 1.0) * (1.0 - alpha) * G * dt;
    let fall = 10.0 - st.pos.z;
    let fall_exp = 0.5 * (1.0 - alpha) * G * t * t;
    eprintln!("local damping: vz {} vs {v_exp}, fall {fall} vs {fall_exp}", st.vel.z);
    assert!(rel(st.vel.z, v_exp) < 1e-9);
    assert!(rel(fall, fall_exp) < 1e-3);
    assert!(rel(st.vel.x, 1.5) < 1e-15);
}

// ---------------------------------------------------------------------------------------------
// 2. Restitution of the linear spring–dashpot
// ---------------------------------------------------------------------------------------------

/// Classic restitution coefficient of the linear spring–dashpot (tensile force allowed):
/// e = exp(−π β / √(1−β²)).
fn e_classic(beta: Real) -> Real {
    (-PI * beta / (1.0 - beta * beta).sqrt()).exp()
}

/// Dimensionless impact of the 1-DOF oscillator δ'' = −F(δ, δ'), ω0 = 1, δ(0) = 0, δ'(0) = 1,
/// with F = δ + 2βδ' (clipped at 0 when `clip`), integrated by RK4 with step h until δ
/// returns to 0. Returns (e = −δ'(end), contact duration in units of 1/ω0).
fn oscillator_impact(beta: Real, clip: bool, h: Real) -> (Real, Real) {
    let acc = |x: Real, v: Real| {
        let f = x + 2.0 * beta * v;
        if clip {
            -f.max(0.0)
        } else {
            -f
        }
    };
    let (mut x, mut v, mut t) = (0.0f64, 1.0f64, 0.0f64);
    loop {
        let (k1x, k1v) = (v, acc(x, v));
        let (k2x, k2v) = (v + 0.5 * h * k1v, acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v));
        let (k3x, k3v) = (v + 0.5 * h * k2v, acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v));
        let (k4x, k4v) = (v + h * k3v, acc(x + h * k3x, v + h * k3v));
        let xn = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        let vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        if t > 0.0 && xn <= 0.0 {
            // Linear interpolation of the crossing.
            let f = x / (x - xn);
            return (-(v + f * (vn - v)), t + f * h);
        }
        x = xn;
        v = vn;
        t += h;
        assert!(t < 100.0, "oscillator did not leave contact");
    }
}

struct Impact {
    e: Real,
    contact_time: Real,
    omega0: Real,
}

/// Sphere (R = 0.01, ρ = 2500) shot at v0 = 1 m/s onto a wall, no gravity, frictionless, no
/// local damping. kn = E·R (harmonic mean of E·R with itself: the wall takes the sphere's radius).
fn wall_impact(beta: Real) -> Impact {
    let (r, young, v0, gap) = (0.01, 1e7, 1.0, 1e-4);
    let mut s: Scene<D3> = Scene::new();
    let mat = s.add_material(frict(young, 0.3, 0.0, 2500.0, beta)).unwrap();
    s.add_body(sudodem::utils::wall3(0.0, 2, 1, mat).unwrap()).unwrap();
    let mut b = sudodem::utils::sphere(&s, [0.0, 0.0, r + gap], r, mat).unwrap();
    b.state.vel = Vec3::new(0.0, 0.0, -v0);
    let m = b.state.mass;
    let id = s.add_body(b).unwrap().index();
    add_engines(&mut s, vec![GeomFunctor::WallSphere], PhysFunctor::Frict, LawFunctor::CundallStrack, 0.0, [0.0; 3]);
    let kn = young * r;
    let omega0 = (kn / m).sqrt();
    s.dt = PI / omega0 / 4000.0;
    let (steps_in_contact, kn_seen) = run_until_separated(&mut s);
    assert!(rel(kn_seen, kn) < 1e-12, "kn {kn_seen} vs {kn}");
    let vz = s.bodies[id].state.vel.z;
    assert!(vz > 0.0);
    Impact { e: vz / v0, contact_time: steps_in_contact as Real * s.dt, omega0 }
}

/// Two free spheres head-on along x (no gravity, frictionless), different radii and densities,
/// zero total momentum, approach speed v0 = 1 m/s. kn = 2 E r1 r2/(r1 + r2),
/// m_eff = m1 m2/(m1 + m2).
fn pair_impact(beta: Real) -> Impact {
    let (r1, r2, young, v0, gap) = (0.01, 0.015, 1e7, 1.0, 1e-4);
    let mut s: Scene<D3> = Scene::new();
    let mat1 = s.add_material(frict(young, 0.3, 0.0, 2500.0, beta)).unwrap();
    let mat2 = s.add_material(frict(young, 0.3, 0.0, 5000.0, beta)).unwrap();
    let mut b1 = sudodem::utils::sphere(&s, [0.0, 0.0, 0.0], r1, mat1).unwrap();
    let mut b2 = sudodem::utils::sphere(&s, [r1 + r2 + gap, 0.0, 0.0], r2, mat2).unwrap();
    let (m1, m2) = (b1.state.mass, b2.state.mass);
    b1.state.vel = Vec3::new(v0 * m2 / (m1 + m2), 0.0, 0.0);
    b2.state.vel = Vec3::new(-v0 * m1 / (m1 + m2), 0.0, 0.0);
    let i1 = s.add_body(b1).unwrap().index();
    let i2 = s.add_body(b2).unwrap().index();
    add_engines(&mut s, vec![GeomFunctor::SphereSphere], PhysFunctor::Frict, LawFunctor::CundallStrack, 0.0, [0.0; 3]);
    let kn = 2.0 * young * r1 * young * r2 / (young * r1 + young * r2);
    let m_eff = m1 * m2 / (m1 + m2);
    let omega0 = (kn / m_eff).sqrt();
    s.dt = PI / omega0 / 4000.0;
    let (steps_in_contact, kn_seen) = run_until_separated(&mut s);
    assert!(rel(kn_seen, kn) < 1e-12, "kn {kn_seen} vs {kn}");
    let (v1, v2) = (s.bodies[i1].state.vel, s.bodies[i2].state.vel);
    // Momentum stays zero (action = reaction).
    let p = v1 * m1 + v2 * m2;
    assert!(p.norm() < 1e-12 * m1 * v0, "momentum {p:?}");
    assert!(v1.y == 0.0 && v1.z == 0.0 && v2.y == 0.0 && v2.z == 0.0);
    Impact { e: (v2.x - v1.x) / v0, contact_time: steps_in_contact as Real * s.dt, omega0 }
}

/// Step until a contact has formed and ended again; returns (steps with a real contact, kn of
/// the contact).
fn run_until_separated(s: &mut Scene<D3>) -> (u64, Real) {
    let mut in_contact = 0u64;
    let mut kn = Real::NAN;
    for _ in 0..200_000 {
        s.step().unwrap();
        let real: Vec<_> = s.interactions.list.iter().filter(|i| i.is_real()).collect();
        if let Some(i) = real.first() {
            in_contact += 1;
            kn = i.phys().unwrap().kn;
        } else if in_contact > 0 {
            // Separated: a few more steps to be sure nothing else happens.
            s.run(100).unwrap();
            assert_eq!(s.interactions.count_real(), 0);
            return (in_contact, kn);
        }
    }
    panic!("no complete impact");
}

#[test]
fn restitution_sphere_wall_and_sphere_sphere() {
    // Check of the RK4 oscillator against the closed form of the unclipped model
    // (e = exp(−πβ/√(1−β²)), duration π/√(1−β²)).
    for beta in [0.05, 0.3] {
        let (e, tc) = oscillator_impact(beta, false, 1e-5);
        assert!(rel(e, e_classic(beta)) < 1e-7, "RK4 {e} vs {}", e_classic(beta));
        assert!(rel(tc, PI / (1.0 - beta * beta).sqrt()) < 1e-5);
    }
    for beta in [0.05, 0.3] {
        let (e_clip, tc_clip) = oscillator_impact(beta, true, 1e-5);
        let e_cl = e_classic(beta);
        // Closed form of the clipped model: the force kδ + cδ' vanishes first at
        // ωd t_f = π − atan(2β ωd/(1 − 2β²)) (ωd = √(1−β²), ω0 = 1), and e = −δ'(t_f) with
        // δ'(t) = e^{−βt}(cos ωd t − β/ωd sin ωd t); after t_f the bodies coast apart.
        let wd = (1.0 - beta * beta).sqrt();
        let tf = (PI - (2.0 * beta * wd / (1.0 - 2.0 * beta * beta)).atan()) / wd;
        let e_clip_cf = -(-beta * tf).exp() * ((wd * tf).cos() - beta / wd * (wd * tf).sin());
        assert!(rel(e_clip, e_clip_cf) < 1e-7, "RK4 {e_clip} vs closed form {e_clip_cf}");
        assert!(e_clip > e_cl, "clipping must raise e");
        for (name, imp) in [("sphere-wall", wall_impact(beta)), ("sphere-sphere", pair_impact(beta))] {
            let tc = tc_clip / imp.omega0;
            eprintln!(
                "{name} beta={beta}: e_sim = {:.6}, e_clipped_ODE = {e_clip:.6} (rel {:.2e}), e_classic = {e_cl:.6} (sim/classic - 1 = {:+.3}%), contact time sim {:.4e} s vs ODE {tc:.4e} s",
                imp.e,
                rel(imp.e, e_clip),
                (imp.e / e_cl - 1.0) * 100.0,
                imp.contact_time
            );
            assert!(rel(imp.e, e_clip) < 0.005, "{name} beta={beta}: e {} vs clipped-model {e_clip}", imp.e);
            assert!(rel(imp.contact_time, tc) < 0.01, "{name}: contact time {} vs {tc}", imp.contact_time);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 3. Sliding to rolling
// ---------------------------------------------------------------------------------------------

/// A sphere sliding on a floor (v0, ω = 0, friction μ, no damping). While sliding, Coulomb
/// friction μmg gives v = v0 − μ g t and ω R = (5/2) μ g t; pure rolling (v = ωR) is reached at
/// t* = 2 v0/(7 μ g) with v = 5/7 v0, which then stays constant.
#[test]
fn sliding_to_rolling() {
    let (r, young, mu, v0) = (0.01, 1e7, 0.5, 1.0);
    let mut s: Scene<D3> = Scene::new();
    let mat = s.add_material(frict(young, 0.5, (mu as Real).atan(), 2500.0, 0.0)).unwrap();
    s.add_body(sudodem::utils::wall3(0.0, 2, 1, mat).unwrap()).unwrap();
    let kn = young * r;
    let mut b = sudodem::utils::sphere(&s, [0.0, 0.0, r], r, mat).unwrap();
    let m = b.state.mass;
    // Start at the static overlap m g / kn, so that the normal force stays m g.
    b.state.pos.z = r - m * G / kn;
    b.state.vel = Vec3::new(v0, 0.0, 0.0);
    let id = s.add_body(b).unwrap().index();
    add_engines(
        &mut s,
        vec![GeomFunctor::WallSphere],
        PhysFunctor::Frict,
        LawFunctor::CundallStrack,
        0.0,
        [0.0, 0.0, -G],
    );
    let dt = 1e-5;
    s.dt = dt;
    let t_star = 2.0 * v0 / (7.0 * mu * G);
    let n_total = (2.5 * t_star / dt) as u64;
    let mut t_roll = None;
    let mut v_half = None;
    let mut tail = vec![];
    for k in 1..=n_total {
        s.step().unwrap();
        let t = k as Real * dt;
        let st = &s.bodies[id].state;
        let slip = st.vel.x - st.ang_vel.y * r;
        if t_roll.is_none() && slip.abs() < 1e-3 * v0 {
            t_roll = Some(t);
        }
        if v_half.is_none() && t >= 0.5 * t_star {
            v_half = Some((t, st.vel.x));
        }
        if t > 1.5 * t_star {
            tail.push(st.vel.x);
        }
    }
    let t_roll = t_roll.expect("never reached pure rolling");
    let v_final = tail.iter().sum::<Real>() / tail.len() as Real;
    let (th, vh) = v_half.unwrap();
    let vh_exp = v0 - mu * G * th;
    eprintln!(
        "sliding->rolling: t* sim {t_roll:.5} s vs {t_star:.5} s (rel {:.2e}); v_final {v_final:.5} vs {:.5} (rel {:.2e}); v(t*/2) {vh:.5} vs {vh_exp:.5}",
        rel(t_roll, t_star),
        5.0 / 7.0 * v0,
        rel(v_final, 5.0 / 7.0 * v0)
    );
    assert!(rel(v_final, 5.0 / 7.0 * v0) < 0.01);
    assert!(rel(t_roll, t_star) < 0.03);
    // Sliding phase: deceleration μ g.
    assert!(rel(vh, vh_exp) < 0.005, "v(t*/2) {vh} vs {vh_exp}");
    let st = &s.bodies[id].state;
    assert!(st.ang_vel.x.abs() < 1e-9 && st.ang_vel.z.abs() < 1e-9 && st.vel.y.abs() < 1e-9);
}

// ---------------------------------------------------------------------------------------------
// 4. Energy conservation
// ---------------------------------------------------------------------------------------------

/// Undamped, frictionless, elastic spheres in a closed box under gravity. The total energy
/// E = Σ ½ m v² + Σ m g z + Σ_contacts ½ kn δ² is conserved by the (symplectic) leapfrog up to a
/// bounded O(dt²) fluctuation when evaluated at integer steps, with v_n = (v_{n−½} + v_{n+½})/2.
#[test]
fn energy_conservation_in_box() {
    let (r, young, lx, lz) = (0.05, 1e7, 0.6, 0.8);
    let mut s: Scene<D3> = Scene::new();
    let mat = s.add_material(frict(young, 0.3, 0.0, 2500.0, 0.0)).unwrap();
    for (pos, axis, sense) in [(0.0, 0, 1), (lx, 0, -1), (0.0, 1, 1), (lx, 1, -1), (0.0, 2, 1), (lz, 2, -1)] {
        s.add_body(sudodem::utils::wall3(pos, axis, sense, mat).unwrap()).unwrap();
    }
    let mut rng = Rng(12345);
    for i in 0..3 {
        for j in 0..3 {
            for k in 0..4 {
                let c = [0.15 + 0.15 * i as Real, 0.15 + 0.15 * j as Real, 0.15 + 0.15 * k as Real];
                let mut b = sudodem::utils::sphere(&s, c, r, mat).unwrap();
                b.state.vel = Vec3::new(rng.sym(), rng.sym(), rng.sym()) * 1.5;
                s.add_body(b).unwrap();
            }
        }
    }
    add_engines(
        &mut s,
        vec![GeomFunctor::SphereSphere, GeomFunctor::WallSphere],
        PhysFunctor::Frict,
        LawFunctor::CundallStrack,
        0.0,
        [0.0, 0.0, -G],
    );
    // Contact time of a sphere–sphere contact: π/√(kn/m_eff) ≈ 3.6 ms; dt ≈ Tc/180.
    s.dt = 2e-5;
    let nb = s.bodies.len();

    // Energy at x_n: call with positions/velocities saved before the step (x_n, v_{n−½}) and the
    // scene after it (v_{n+½}; the interactions hold the geometry computed from x_n).
    let energy = |s: &Scene<D3>, x: &[Vec3], vm: &[Vec3]| -> (Real, Real, usize) {
        let mut ek = 0.0;
        let mut ep = 0.0;
        for b in s.bodies.iter().filter(|b| b.dynamic) {
            let v = (vm[b.id] + b.state.vel) * 0.5;
            ek += 0.5 * b.state.mass * v.norm_squared() + b.state.rot_kinetic_energy();
            ep += b.state.mass * G * x[b.id].z;
        }
        let mut ec = 0.0;
        let mut nc = 0;
        for i in s.interactions.list.iter().filter(|i| i.is_real()) {
            let (g, p) = (i.geom().unwrap(), i.phys().unwrap());
            ec += 0.5 * p.kn * g.depth * g.depth;
            nc += 1;
        }
        // Independent brute-force overlap energy from x_n (catches missed contacts).
        let mut ec_bf = 0.0;
        let mut nc_bf = 0;
        for a in 6..nb {
            for (pos, axis, sense) in
                [(0.0, 0, 1.0), (lx, 0, -1.0), (0.0, 1, 1.0), (lx, 1, -1.0), (0.0, 2, 1.0), (lz, 2, -1.0)]
            {
                let d = r - (x[a][axis] - pos) * sense;
                if d > 0.0 {
                    ec_bf += 0.5 * young * r * d * d;
                    nc_bf += 1;
                }
            }
            for b in a + 1..nb {
                let d = 2.0 * r - (x[b] - x[a]).norm();
                if d > 0.0 {
                    ec_bf += 0.5 * young * r * d * d;
                    nc_bf += 1;
                }
            }
        }
        assert_eq!(nc, nc_bf, "contacts in the scene vs brute force");
        assert!((ec - ec_bf).abs() <= 1e-9 * ec_bf.max(1e-12), "contact energy {ec} vs {ec_bf}");
        (ek + ep + ec, ec, nc)
    };

    let snap = |s: &Scene<D3>| -> (Vec<Vec3>, Vec<Vec3>) {
        (s.bodies.iter().map(|b| b.state.pos).collect(), s.bodies.iter().map(|b| b.state.vel).collect())
    };
    let (x, vm) = snap(&s);
    s.step().unwrap();
    let (e0, _, _) = energy(&s, &x, &vm);
    let mut max_dev: Real = 0.0;
    let mut max_contacts = 0;
    let mut sum_contact_energy = 0.0;
    let n_samples = 1500; // 1500 × 50 steps = 75 000 steps = 1.5 s
    for _ in 0..n_samples {
        s.run(49).unwrap();
        let (x, vm) = snap(&s);
        s.step().unwrap();
        let (e, ec, nc) = energy(&s, &x, &vm);
        max_dev = max_dev.max((e - e0).abs() / e0);
        max_contacts = max_contacts.max(nc);
        sum_contact_energy += ec;
    }
    let n_made: usize = s.interactions.list.len();
    eprintln!(
        "energy: E0 = {e0:.6} J, max |E-E0|/E0 = {max_dev:.3e} over {} steps, max simultaneous contacts {max_contacts}, mean contact energy {:.3e} J, potential interactions {n_made}",
        s.iter,
        sum_contact_energy / n_samples as Real
    );
    assert!(max_contacts >= 3, "the test needs collisions");
    assert!(max_dev < 1e-3, "energy drift {max_dev}");
    // Frictionless central forces: no spin.
    for b in &s.bodies {
        assert!(b.state.ang_vel.norm() < 1e-12);
    }
}

// ---------------------------------------------------------------------------------------------
// 5. Torque-free asymmetric top
// ---------------------------------------------------------------------------------------------

/// Reference solution of the torque-free rigid body by RK4: Euler's equations in the body frame
/// I ω̇ = (Iω) × ω, and q̇ = ½ q ⊗ (0, ω_body) for the orientation (body → world).
fn euler_rk4(inertia: Vec3, w0_body: Vec3, q0: Quat, dt: Real, n: usize) -> (Vec3, Quat) {
    use nalgebra::Quaternion;
    let f = |w: &Vec3, q: &Quaternion<Real>| -> (Vec3, Quaternion<Real>) {
        let l = w.component_mul(&inertia);
        let wd = l.cross(w).component_div(&inertia);
        let qd = q * Quaternion::new(0.0, w.x, w.y, w.z) * 0.5;
        (wd, qd)
    };
    let mut w = w0_body;
    let mut q = *q0.quaternion();
    for _ in 0..n {
        let (k1w, k1q) = f(&w, &q);
        let (k2w, k2q) = f(&(w + k1w * (0.5 * dt)), &(q + k1q * (0.5 * dt)));
        let (k3w, k3q) = f(&(w + k2w * (0.5 * dt)), &(q + k2q * (0.5 * dt)));
        let (k4w, k4q) = f(&(w + k3w * dt), &(q + k3q * dt));
        w += (k1w + k2w * 2.0 + k3w * 2.0 + k4w) * (dt / 6.0);
        q += (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (dt / 6.0);
        q = q.normalize();
    }
    (w, Quat::from_quaternion(q))
}

/// Torque-free motion of an asymmetric body (I = (1, 2, 3)·I0), ω not along a principal axis:
/// the rotational kinetic energy ½ω·Iω and the angular momentum vector L (world frame) are
/// constants of motion; ω(t) in the body frame and the orientation follow Euler's equations.
#[test]
fn torque_free_asymmetric_body() {
    let mut s: Scene<D3> = Scene::new();
    let mat = s.add_material(frict(1e7, 0.3, 0.5, 1000.0, 0.0)).unwrap();
    let mut b = sudodem::utils::sphere(&s, [0.0, 0.0, 0.0], 0.5, mat).unwrap();
    let i0 = b.state.inertia.x;
    let inertia = Vec3::new(1.0, 2.0, 3.0) * i0;
    b.aspherical = true;
    b.state.inertia = inertia;
    let w0 = Vec3::new(1.0, 0.1, 0.5);
    b.state.ang_vel = w0;
    let id = s.add_body(b).unwrap().index();
    add_engines(&mut s, vec![GeomFunctor::SphereSphere], PhysFunctor::Frict, LawFunctor::CundallStrack, 0.0, [0.0; 3]);
    let dt = 1e-4; // dt |ω| ≈ 1.1e-4
    s.dt = dt;
    let ek0 = s.bodies[id].state.rot_kinetic_energy();
    let l0 = s.bodies[id].state.angular_momentum();
    // Sanity of the accessors at t = 0 (identity orientation: body frame = world frame).
    assert!(rel(ek0, 0.5 * w0.dot(&w0.component_mul(&inertia))) < 1e-14);
    assert!((l0 - w0.component_mul(&inertia)).norm() < 1e-14 * l0.norm());
    let n = 100_000;
    let mut max_dek: Real = 0.0;
    let mut max_dl: Real = 0.0;
    for _ in 0..100 {
        s.run(n / 100).unwrap();
        let st = &s.bodies[id].state;
        max_dek = max_dek.max(rel(st.rot_kinetic_energy(), ek0));
        max_dl = max_dl.max((st.angular_momentum() - l0).norm() / l0.norm());
    }
    let st = &s.bodies[id].state;
    let angle = st.ori.angle();
    let wb = st.ori.inverse_transform_vector(&st.ang_vel);
    let (wb_ref, q_ref) = euler_rk4(inertia, w0, Quat::identity(), dt, n as usize);
    let dw = (wb - wb_ref).norm() / w0.norm();
    let dq = st.ori.angle_to(&q_ref);
    eprintln!(
        "torque-free: max rel dEk = {max_dek:.2e}, max |L-L0|/|L0| = {max_dl:.2e}, |dL|/|L| final = {:.2e}, rotation angle {angle:.3} rad, |w_body - w_RK4|/|w| = {dw:.2e}, orientation error {dq:.2e} rad, w_body = {:?}",
        rel(st.angular_momentum().norm(), l0.norm()),
        wb.as_slice()
    );
    // README: "the energy up to a bounded O(dt²) error (tested: < 1e-9 over 1e5 steps)";
    // measured 1.4e-10 (energy), 3.6e-11 (|L| and the vector L).
    assert!(max_dek < 1e-9, "kinetic energy drift {max_dek}");
    assert!(rel(st.angular_momentum().norm(), l0.norm()) < 1e-9);
    assert!(max_dl < 1e-9, "angular momentum vector drift {max_dl}");
    assert!(angle > 0.5, "the body must have rotated (angle {angle})");
    // ω in the body frame must have changed noticeably (not along a principal axis) …
    assert!((wb - w0).norm() > 0.1 * w0.norm(), "ω_body did not precess");
    // … and follow Euler's equations.
    assert!(dw < 1e-8, "ω_body {wb:?} vs RK4 {wb_ref:?}"); // measured 1.9e-10
    assert!(dq < 1e-8, "orientation off by {dq} rad"); // measured 5.1e-10
    assert_eq!(st.pos, Vec3::zeros());
}

// ---------------------------------------------------------------------------------------------
// 6. Rolling resistance
// ---------------------------------------------------------------------------------------------

struct RollRun {
    /// (t, vx, ωy) samples every 10 steps.
    samples: Vec<(Real, Real, Real)>,
    x_final: Real,
    /// |Mr| / (0.25 ξ β fn r) at mid-run, if in contact.
    cap_ratio: Real,
    m: Real,
}

/// Sphere (R = 0.01) rolling without slip on a floor (RolFrictMat, μ = tan 0.8, no damping),
/// launched with v0 and ω = v0/R, for `t_end` seconds.
fn rolling_run(beta: Real, xi: Real, rolling: bool, v0: Real, t_end: Real) -> RollRun {
    let (r, kn) = (0.01, 1e5);
    let mut s: Scene<D3> = Scene::new();
    let mat = s
        .add_material(Material::RolFrict(RolFrictMat {
            frict: FrictMat { friction_angle: 0.8, density: 2500.0, ..Default::default() },
            kn,
            ks: 5e4,
            alpha_kr: beta,
            eta_roll: xi,
            ..Default::default()
        }))
        .unwrap();
    s.add_body(sudodem::utils::wall3(0.0, 2, 1, mat).unwrap()).unwrap();
    let mut b = sudodem::utils::sphere(&s, [0.0, 0.0, r], r, mat).unwrap();
    let m = b.state.mass;
    b.state.pos.z = r - m * G / kn;
    b.state.vel = Vec3::new(v0, 0.0, 0.0);
    b.state.ang_vel = Vec3::new(0.0, v0 / r, 0.0);
    let id = s.add_body(b).unwrap().index();
    add_engines(
        &mut s,
        vec![GeomFunctor::WallSphere],
        PhysFunctor::RolFrict,
        LawFunctor::RollingResistance { use_rolling_resistance: rolling },
        0.0,
        [0.0, 0.0, -G],
    );
    s.dt = 1e-5;
    let n = (t_end / s.dt) as u64;
    let mut samples = vec![];
    let mut cap_ratio = Real::NAN;
    for k in 0..n / 10 {
        s.run(10).unwrap();
        let st = &s.bodies[id].state;
        samples.push((s.time, st.vel.x, st.ang_vel.y));
        if k == n / 40 {
            let i = s.interactions.list.iter().find(|i| i.is_real()).unwrap();
            let (g, p) = (i.geom().unwrap(), i.phys().unwrap());
            let fnorm = p.kn * g.depth;
            let rs = p.rolling.as_ref().unwrap();
            cap_ratio = rs.moment_bending.norm() / (0.25 * xi * beta * fnorm * r);
            // The rolling stiffness of a wall contact: kr = 0.25 β² kn r².
            assert!(rel(rs.params.kr, 0.25 * beta * beta * kn * r * r) < 1e-12);
        }
    }
    RollRun { samples, x_final: s.bodies[id].state.pos.x, cap_ratio, m }
}

/// Least-squares slope of (t, v).
fn slope(pts: &[(Real, Real)]) -> Real {
    let n = pts.len() as Real;
    let (st, sv) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mt, mv) = (st / n, sv / n);
    let (num, den) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + (p.0 - mt) * (p.1 - mv), a.1 + (p.0 - mt) * (p.0 - mt)));
    num / den
}

/// Rolling resistance: with the plastic rolling moment M = 0.25 ξ β fn r (fn = m g) opposing the
/// rolling, a solid sphere rolling without slip decelerates at
/// a = M / (r (m + I/r²)) = 0.25 ξ β g / 1.4, stops after t = v0/a having travelled v0²/(2a).
#[test]
fn rolling_resistance_deceleration() {
    let (beta, xi, v0) = (0.8, 1.0, 0.5);
    let a_exp = 0.25 * xi * beta * G / 1.4;
    let t_stop = v0 / a_exp;
    let run = rolling_run(beta, xi, true, v0, 1.5 * t_stop);
    let fit: Vec<(Real, Real)> =
        run.samples.iter().filter(|p| p.0 > 0.2 * t_stop && p.0 < 0.7 * t_stop).map(|p| (p.0, p.1)).collect();
    let a = -slope(&fit);
    let last = run.samples.last().unwrap();
    let tail_max = run.samples.iter().filter(|p| p.0 > 1.2 * t_stop).map(|p| p.1.abs()).fold(0.0, Real::max);
    let x_exp = v0 * v0 / (2.0 * a_exp);
    // Rolling without slip during the plastic phase.
    let slip_max =
        run.samples.iter().filter(|p| p.0 < 0.9 * t_stop).map(|p| (p.1 - p.2 * 0.01).abs()).fold(0.0, Real::max);
    eprintln!(
        "rolling resistance: a = {a:.5} m/s² vs {a_exp:.5} (rel {:.2e}); |Mr|/cap = {:.6}; x_final {:.5} vs {x_exp:.5}; max |v| after 1.2 t_stop = {tail_max:.2e}; final v {:.2e}; max slip {slip_max:.2e}; m = {:.5}",
        rel(a, a_exp),
        run.cap_ratio,
        run.x_final,
        last.1,
        run.m
    );
    assert!(rel(a, a_exp) < 0.03, "deceleration {a} vs {a_exp}");
    assert!(rel(run.cap_ratio, 1.0) < 1e-6, "rolling moment not at its cap: {}", run.cap_ratio);
    assert!(tail_max < 0.01 * v0, "does not come to rest: {tail_max}");
    assert!(rel(run.x_final, x_exp) < 0.03, "stopping distance {} vs {x_exp}", run.x_final);
    assert!(slip_max < 0.01 * v0, "slip {slip_max}");

    // Without rolling resistance the sphere keeps rolling at v0.
    let free = rolling_run(beta, xi, false, v0, 0.5 * t_stop);
    let vmin = free.samples.iter().map(|p| p.1).fold(Real::INFINITY, Real::min);
    let vmax = free.samples.iter().map(|p| p.1).fold(Real::NEG_INFINITY, Real::max);
    eprintln!(
        "no rolling resistance: v in [{vmin:.6}, {vmax:.6}], x_final {:.5} vs {:.5}",
        free.x_final,
        v0 * 0.5 * t_stop
    );
    assert!(rel(vmin, v0) < 1e-3 && rel(vmax, v0) < 1e-3);
    assert!(rel(free.x_final, v0 * 0.5 * t_stop) < 1e-3);
}

//! Clumps ([`sudodem::clump`]): mass properties of a union against independent computations (two
//! overlapping spheres as a solid of revolution integrated to 1e-12; non-overlapping
//! superellipsoids as the sum of their exact properties), free flight of an asymmetric clump
//! (angular momentum and energy of one rigid body), a dumbbell dropped on a wall (bounces, rests on
//! both balls, its members never touch each other), and 1 vs 2 threads bit-identical.

use sudodem::prelude::*;
use sudodem::shape::{ShapeSet, Superellipsoid};

fn frict(s: &mut Scene<D3>) -> usize {
    let f = FrictMat { friction_angle: 0.5, density: 1000.0, ..Default::default() };
    s.add_material(Material::PolySuperellipsoid(KnKsMat { frict: f, kn: 1e5, ks: 5e4 })).unwrap()
}

/// Volume, mass centre (x) and inertia (axial, transverse about the centre) of the union of
/// spheres on the x axis (centres `c`, radii `r`): a solid of revolution with section radius
/// ρ(x) = max_i √(r_i² − (x − c_i)²), by composite Simpson on 2·10⁶ intervals.
fn revolution(c: &[Real], r: &[Real]) -> (Real, Real, Real, Real) {
    let lo = c.iter().zip(r).map(|(c, r)| c - r).fold(Real::INFINITY, Real::min);
    let hi = c.iter().zip(r).map(|(c, r)| c + r).fold(Real::NEG_INFINITY, Real::max);
    let rho2 = |x: Real| c.iter().zip(r).map(|(c, r)| r * r - (x - c).powi(2)).fold(0.0, Real::max);
    let n = 2_000_000;
    let h = (hi - lo) / n as Real;
    let mut m = [0.0; 4]; // ∫πρ², ∫πρ²x, ∫πρ²x², ∫πρ⁴/2
    for k in 0..=n {
        let x = lo + k as Real * h;
        let w = if k == 0 || k == n {
            1.0
        } else if k % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let a = std::f64::consts::PI * rho2(x);
        m[0] += w * a;
        m[1] += w * a * x;
        m[2] += w * a * x * x;
        m[3] += w * a * rho2(x) * 0.5;
    }
    let m = m.map(|v| v * h / 3.0);
    let xc = m[1] / m[0];
    let axial = m[3];
    // transverse: ∫ (ρ²/4 + (x − xc)²) dA dx = ∫ πρ⁴/4 + ∫ πρ² (x − xc)²
    let transverse = 0.5 * m[3] + (m[2] - m[0] * xc * xc);
    (m[0], xc, axial, transverse)
}

#[test]
fn two_overlapping_spheres_have_the_mass_of_their_union() {
    let (r1, r2, d) = (0.01, 0.007, 0.012);
    let (v, xc, ia, it) = revolution(&[0.0, d], &[r1, r2]);
    // measured: 6.0e-4 (mass), 1.3e-3 (moments) at the default 60 lines; 6.4e-6, 3.5e-5 at 200
    for (disc, tol_v, tol_i) in [(0usize, 1e-3, 2e-3), (200, 2e-5, 5e-5)] {
        let mut s: Scene<D3> = Scene::new();
        let m = frict(&mut s);
        let a = s.add_sphere(Vec3::new(0.0, 0.0, 0.0), r1, m).unwrap();
        let b = s.add_sphere(Vec3::new(d, 0.0, 0.0), r2, m).unwrap();
        let c = s.clump_bodies(&[a.0, b.0], disc).unwrap();
        let st = &s.bodies[c.0].state;
        let rho = 1000.0;
        let rel = |a: Real, b: Real| (a - b).abs() / b.abs();
        eprintln!(
            "discretization {disc}: mass {:e}, centre {:e}, axial {:e}, transverse {:e}",
            rel(st.mass, rho * v),
            (st.pos.x - xc).abs() / r1,
            rel(st.inertia.max(), rho * it).min(rel(st.inertia.min(), rho * ia)),
            rel(st.inertia.max(), rho * it)
        );
        assert!(rel(st.mass, rho * v) < tol_v, "mass {} vs {}", st.mass, rho * v);
        assert!((st.pos.x - xc).abs() < tol_v * r1 && st.pos.y.abs() < 1e-12 && st.pos.z.abs() < 1e-12);
        // principal moments: the axial one (smallest) and the transverse pair
        let mut mom = [st.inertia.x, st.inertia.y, st.inertia.z];
        mom.sort_by(|a, b| a.total_cmp(b));
        assert!(rel(mom[0], rho * ia) < tol_i, "axial {} vs {}", mom[0], rho * ia);
        assert!(rel(mom[1], rho * it) < tol_i && rel(mom[2], rho * it) < tol_i, "{mom:?} vs {}", rho * it);
        // far from the sum of the two spheres (which would count the lens twice)
        let sum = rho * 4.0 / 3.0 * std::f64::consts::PI * (r1.powi(3) + r2.powi(3));
        assert!(sum - st.mass > 0.9 * (sum - rho * v), "the lens is counted once");
    }
}

#[test]
fn separate_superellipsoids_sum_their_exact_properties() {
    let mut s: Scene<D3> = Scene::new();
    let m = frict(&mut s);
    let shapes = [
        (Superellipsoid::new(0.02, 0.01, 0.015, 0.6, 1.2).unwrap(), Vec3::new(0.0, 0.0, 0.0)),
        (Superellipsoid::new(0.012, 0.018, 0.01, 1.0, 0.5).unwrap(), Vec3::new(0.05, 0.01, -0.02)),
    ];
    let mut ids = vec![];
    let (mut mass, mut mc) = (0.0, Vec3::zeros());
    for (k, (sh, p)) in shapes.iter().enumerate() {
        let q = Quat::from_euler_angles(0.3 * k as Real, 0.5, -0.2 * k as Real);
        let id = s.add_superellipsoid(sh.clone(), *p, q, m).unwrap();
        let b = &s.bodies[id.0];
        mass += b.state.mass;
        mc += b.state.pos * b.state.mass;
        ids.push(id.0);
    }
    mc /= mass;
    // the parallel-axis sum, written out here
    let mut tensor = nalgebra::Matrix3::zeros();
    for &id in &ids {
        let st = &s.bodies[id].state;
        let r = st.ori.to_rotation_matrix();
        let d = st.pos - mc;
        tensor += r.matrix() * nalgebra::Matrix3::from_diagonal(&st.inertia) * r.matrix().transpose()
            + (nalgebra::Matrix3::identity() * d.norm_squared() - d * d.transpose()) * st.mass;
    }
    let c = s.clump_bodies(&ids, 0).unwrap();
    let st = &s.bodies[c.0].state;
    assert!((st.mass - mass).abs() < 1e-15 * mass);
    assert!((st.pos - mc).norm() < 1e-15);
    let r = st.ori.to_rotation_matrix();
    let back = r.matrix() * nalgebra::Matrix3::from_diagonal(&st.inertia) * r.matrix().transpose();
    assert!((back - tensor).norm() < 1e-12 * tensor.norm(), "{back} vs {tensor}");
    assert!(s.bodies[ids[0]].clump == Some(c.0 as u32));
    assert_eq!(s.bodies[c.0].shape.as_clump().unwrap().members, vec![ids[0] as u32, ids[1] as u32]);
}

fn spinning_clump() -> Scene<D3> {
    let mut s: Scene<D3> = Scene::new();
    let m = frict(&mut s);
    let a = s.add_sphere(Vec3::new(0.0, 0.0, 0.0), 0.01, m).unwrap();
    let b = s.add_sphere(Vec3::new(0.03, 0.0, 0.0), 0.006, m).unwrap();
    let c = s.add_sphere(Vec3::new(0.005, 0.025, 0.01), 0.008, m).unwrap();
    let id = s.clump_bodies(&[a.0, b.0, c.0], 0).unwrap();
    s.use_standard_engines(0.0, [0.0; 3]).unwrap();
    s.bodies[id.0].state.ang_vel = Vec3::new(3.0, -5.0, 7.0);
    s.bodies[id.0].state.vel = Vec3::new(0.1, 0.0, -0.05);
    s.dt = 1e-4;
    s
}

fn momentum_energy(s: &Scene<D3>, id: usize) -> (Vec3, Real) {
    let st = &s.bodies[id].state;
    let wl = st.ori.inverse_transform_vector(&st.ang_vel);
    let l = st.ori.transform_vector(&wl.component_mul(&st.inertia));
    (l, 0.5 * wl.dot(&wl.component_mul(&st.inertia)) + 0.5 * st.mass * st.vel.norm_squared())
}

#[test]
fn a_free_clump_keeps_its_angular_momentum_and_energy() {
    let mut s = spinning_clump();
    let id = s.clumps[0] as usize;
    let (l0, e0) = momentum_energy(&s, id);
    let w0 = s.bodies[id].state.ang_vel;
    let mut precession: Real = 0.0;
    for _ in 0..100 {
        s.run(200).unwrap(); // 2 s in all, ~10 turns
        precession = precession.max((s.bodies[id].state.ang_vel - w0).norm());
    }
    let (l1, e1) = momentum_energy(&s, id);
    eprintln!("|ΔL|/|L| = {:e}, ΔE/E = {:e}", (l1 - l0).norm() / l0.norm(), (e1 - e0).abs() / e0);
    assert!((l1 - l0).norm() < 1e-9 * l0.norm());
    assert!((e1 - e0).abs() < 1e-7 * e0);
    // an asymmetric body: the angular velocity precesses
    assert!(precession > 0.1 * w0.norm(), "{precession}");
    // the members ride with it: rigid distances and the rigid velocity field
    let cl = s.bodies[id].shape.as_clump().unwrap().clone();
    let st = s.bodies[id].state.clone();
    for (k, &m) in cl.members.iter().enumerate() {
        let ms = &s.bodies[m as usize].state;
        let r = ms.pos - st.pos;
        assert!((r.norm() - cl.rel_pos[k].norm()).abs() < 1e-12);
        assert!((ms.vel - (st.vel + st.ang_vel.cross(&r))).norm() < 1e-12);
    }
}

fn dumbbell_on_floor() -> (Scene<D3>, usize, [usize; 2]) {
    let mut s: Scene<D3> = Scene::new();
    let m = frict(&mut s);
    s.add_wall(0.0, 2, 1, m).unwrap();
    let a = s.add_sphere(Vec3::new(0.0, 0.0, 0.05), 0.01, m).unwrap();
    let b = s.add_sphere(Vec3::new(0.018, 0.0, 0.056), 0.01, m).unwrap();
    let c = s.clump_bodies(&[a.0, b.0], 0).unwrap();
    s.use_standard_engines(0.2, [0.0, 0.0, -9.81]).unwrap();
    s.dt = 2e-5;
    (s, c.0, [a.0, b.0])
}

#[test]
fn a_dumbbell_dropped_on_a_wall_bounces_and_rests_on_both_balls() {
    let (mut s, c, [a, b]) = dumbbell_on_floor();
    let mut max_up: Real = 0.0;
    let mut touched = false;
    for _ in 0..400 {
        s.run(100).unwrap();
        let v = s.bodies[c].state.vel.z;
        if s.interactions.count_real() > 0 {
            touched = true;
        }
        if touched {
            max_up = max_up.max(v);
        }
        assert!(s.interactions.get(a as u32, b as u32).is_none(), "members interact");
    }
    assert!(touched && max_up > 0.01, "it bounced (max upward speed {max_up})");
    let st = &s.bodies[c].state;
    assert!(st.vel.norm() < 1e-3 && st.ang_vel.norm() < 0.1, "at rest: {:?} {:?}", st.vel, st.ang_vel);
    // resting on both balls: their centres a radius above the floor (less the overlap mg/2kn)
    for m in [a, b] {
        let z = s.bodies[m].state.pos.z;
        assert!((z - 0.01).abs() < 2e-4, "member {m} at z = {z}");
    }
    // the wall carries the clump's weight
    let fz: Real = s.interactions.list.iter().filter_map(|i| i.contact.as_deref()).map(|k| k.force_on_2().z).sum();
    assert!((fz - st.mass * 9.81).abs() < 0.02 * st.mass * 9.81, "{fz} vs {}", st.mass * 9.81);
}

#[test]
fn clumps_run_bit_identically_on_one_and_two_threads() {
    let run = |threads: usize| {
        sudodem::parallel::set_num_threads(threads).unwrap();
        let mut s: Scene<D3> = Scene::new();
        let m = frict(&mut s);
        s.add_wall(0.0, 2, 1, m).unwrap();
        for i in 0..30 {
            let p = Vec3::new(0.03 * (i % 5) as Real, 0.03 * ((i / 5) % 2) as Real, 0.02 + 0.025 * (i / 10) as Real);
            let a = s.add_sphere(p, 0.008, m).unwrap();
            let b = s.add_sphere(p + Vec3::new(0.009, 0.003, 0.004), 0.006, m).unwrap();
            s.clump_bodies(&[a.0, b.0], 0).unwrap();
        }
        s.use_standard_engines(0.7, [0.0, 0.0, -9.81]).unwrap();
        s.dt = 2e-5;
        s.run(15_000).unwrap();
        let v: Vec<u64> = s
            .bodies
            .iter()
            .flat_map(|b| [b.state.pos.x, b.state.pos.y, b.state.pos.z, b.state.vel.z].map(|x| x.to_bits()))
            .collect();
        (v, s.interactions.count_real())
    };
    let (a, b) = (run(1), run(2));
    assert!(a.1 >= 15, "{} contacts", a.1);
    assert!(a == b, "1 and 2 threads differ");
}

#[test]
fn members_moving_rigidly_keep_their_motion_in_the_clump() {
    let mut s: Scene<D3> = Scene::new();
    let m = frict(&mut s);
    let (v0, w0, x0) = (Vec3::new(0.3, -0.1, 0.2), Vec3::new(2.0, 1.0, -3.0), Vec3::new(0.01, 0.0, 0.0));
    let pts = [Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.012, 0.004, 0.0), Vec3::new(0.004, 0.013, 0.006)];
    let ids: Vec<usize> = pts
        .iter()
        .map(|p| {
            let id = s.add_sphere(*p, 0.008, m).unwrap().0;
            s.bodies[id].state.vel = v0 + w0.cross(&(p - x0));
            s.bodies[id].state.ang_vel = w0;
            id
        })
        .collect();
    let c = s.clump_bodies(&ids, 0).unwrap().0;
    let st = &s.bodies[c].state;
    assert!((st.ang_vel - w0).norm() < 1e-12 * w0.norm(), "{:?}", st.ang_vel);
    assert!((st.vel - (v0 + w0.cross(&(st.pos - x0)))).norm() < 1e-12, "{:?}", st.vel);
}

#[test]
fn member_orientations_turn_with_the_clump() {
    let mut s = spinning_clump();
    let id = s.clumps[0] as usize;
    let members = s.bodies[id].shape.as_clump().unwrap().members.clone();
    let q0 = s.bodies[id].state.ori;
    let m0: Vec<Quat> = members.iter().map(|&m| s.bodies[m as usize].state.ori).collect();
    s.run(3000).unwrap();
    let dq = s.bodies[id].state.ori * q0.inverse();
    for (k, &m) in members.iter().enumerate() {
        let dm = s.bodies[m as usize].state.ori * m0[k].inverse();
        assert!(dm.angle_to(&dq) < 1e-12, "member {m} turned differently");
    }
    assert!(dq.angle() > 0.5, "the clump turned ({} rad)", dq.angle());
}

#[test]
fn two_clumps_colliding_off_axis_keep_momentum_and_angular_momentum() {
    let mut s: Scene<D3> = Scene::new();
    let m = frict(&mut s);
    let mut ids = vec![];
    for (k, (c, v)) in [(Vec3::new(0.0, 0.0, 0.0), 0.2), (Vec3::new(0.05, 0.012, 0.004), -0.3)].iter().enumerate() {
        let a = s.add_sphere(*c, 0.01, m).unwrap();
        let b = s.add_sphere(c + Vec3::new(0.0, 0.012, 0.003 * k as Real), 0.008, m).unwrap();
        let id = s.clump_bodies(&[a.0, b.0], 0).unwrap().0;
        s.bodies[id].state.vel = Vec3::new(*v, 0.0, 0.0);
        ids.push(id);
    }
    s.use_standard_engines(0.0, [0.0; 3]).unwrap();
    s.dt = 1e-5;
    let mom = |s: &Scene<D3>| sudodem::measure::momentum(s);
    let ang = |s: &Scene<D3>| sudodem::measure::angular_momentum(s, &Vec3::zeros());
    let (p0, l0) = (mom(&s), ang(&s));
    let mut touched = false;
    for _ in 0..100 {
        s.run(100).unwrap();
        touched |= s.interactions.count_real() > 0;
    }
    let (p1, l1) = (mom(&s), ang(&s));
    assert!(touched, "they collided");
    // they collided off their axes: both spin now
    assert!(ids.iter().all(|&c| s.bodies[c].state.ang_vel.norm() > 0.1));
    assert!((p1 - p0).norm() < 1e-12 * p0.norm().max(1e-3), "momentum {p0:?} -> {p1:?}");
    assert!((l1 - l0).norm() < 1e-6 * l0.norm().max(1e-6), "angular momentum {l0:?} -> {l1:?}");
}

//! Periodic cells (`O.periodic`, [`sudodem::cell`]): a body leaving through one face comes back
//! through the opposite one with its velocity and its contact (same shear history); an isolated
//! periodic gas conserves its momentum to round-off; a constant velocity gradient moves the cell
//! and a contact-free lattice affinely (exactly exp(tL)); a pair across the boundary gets the
//! same contact as the same pair inside the cell, for every pair kind in 3D and 2D; 1 and 2
//! threads bit-identical; a checkpoint of a sheared cell restarts bit-identically; a body too
//! large for the cell is an error naming it.

use sudodem::cell::Mat3;
use sudodem::prelude::*;
use sudodem::shape::{Cuboid, GjkKernel, GjkParticle, Superellipse, Superellipsoid};

use nalgebra::UnitComplex;

fn material3(s: &mut Scene<D3>) -> usize {
    let frict = FrictMat { friction_angle: 0.4, density: 2000.0, betan: 0.2, betas: 0.2, ..Default::default() };
    s.add_material(Material::PolySuperellipsoid(KnKsMat { frict, kn: 1e5, ks: 5e4 })).unwrap()
}

fn periodic3(size: [Real; 3]) -> Scene<D3> {
    let mut s: Scene<D3> = Scene::new();
    s.periodic = true;
    s.cell.set_box(&size).unwrap();
    s
}

fn rel(a: Real, b: Real) -> Real {
    (a - b).abs() / b.abs().max(1e-300)
}

/// Two spheres touching across the x face; the one on the right moves right and out.
#[test]
fn a_body_leaving_through_a_face_comes_back_with_its_velocity_and_contact() {
    let mut s = periodic3([1.0, 1.0, 1.0]);
    let m = material3(&mut s);
    let a = s.add_sphere(Vec3::new(0.9501, 0.5, 0.5), 0.05, m).unwrap().0;
    let b = s.add_sphere(Vec3::new(0.0499, 0.5, 0.5), 0.05, m).unwrap().0;
    s.use_standard_engines(0.0, [0.0; 3]).unwrap();
    s.dt = 1e-5;
    s.bodies[a].state.vel = Vec3::new(0.0, 0.3, 0.0);
    s.bodies[b].state.vel = Vec3::new(0.0, -0.3, 0.0);
    s.step().unwrap();
    let i = s.interactions.get(a as u32, b as u32).expect("the pair across the face");
    assert!(i.is_real(), "touching through the image");
    let sign = if i.id1 == a as u32 { 1 } else { -1 };
    assert_eq!(i.cell_dist, [sign, 0, 0]);
    let g = i.geom().unwrap();
    assert!((g.depth - 2e-4).abs() < 1e-6, "depth {}", g.depth);
    assert!((g.normal.x.abs() - 1.0).abs() < 1e-6);
    // Sliding along y: the shear force builds up; after many steps the same contact persists.
    s.run(200).unwrap();
    let i = s.interactions.get(a as u32, b as u32).unwrap();
    let fs = i.phys().unwrap().shear_force.norm();
    assert!(fs > 0.0);
    // The same pair in the cell's interior, with the same motion: the same forces.
    let mut t = periodic3([1.0, 1.0, 1.0]);
    let m = material3(&mut t);
    let a2 = t.add_sphere(Vec3::new(0.4501, 0.5, 0.5), 0.05, m).unwrap().0;
    let b2 = t.add_sphere(Vec3::new(0.5499, 0.5, 0.5), 0.05, m).unwrap().0;
    t.use_standard_engines(0.0, [0.0; 3]).unwrap();
    t.dt = 1e-5;
    t.bodies[a2].state.vel = Vec3::new(0.0, 0.3, 0.0);
    t.bodies[b2].state.vel = Vec3::new(0.0, -0.3, 0.0);
    t.run(201).unwrap();
    let j = t.interactions.get(a2 as u32, b2 as u32).unwrap();
    assert!(rel(j.phys().unwrap().shear_force.norm(), fs) < 1e-9);
    for k in 0..3 {
        let (va, vb) = (s.bodies[a].state.vel[k], t.bodies[a2].state.vel[k]);
        assert!((va - vb).abs() < 1e-9 * (1.0 + vb.abs()), "velocity {k}: {va} vs {vb}");
    }
    // Now push body a out through the face x = 1 and body b out through x = 0.
    let mut u = periodic3([1.0, 1.0, 1.0]);
    let m = material3(&mut u);
    let p = u.add_sphere(Vec3::new(0.9, 0.5, 0.5), 0.05, m).unwrap().0;
    let q = u.add_sphere(Vec3::new(0.2, 0.52, 0.5), 0.05, m).unwrap().0;
    u.use_standard_engines(0.0, [0.0; 3]).unwrap();
    u.dt = 1e-4;
    u.bodies[p].state.vel = Vec3::new(1.0, 0.0, 0.0);
    u.run(3000).unwrap(); // p crosses x = 1 (≡ 0) at 0.1 s and meets q at x ≈ 1.1 (≡ 0.1)
    assert!(u.bodies[p].state.pos.x > 1.0, "positions are not wrapped: {}", u.bodies[p].state.pos.x);
    assert!(u.bodies[q].state.vel.x > 0.1, "q was pushed through the face: {}", u.bodies[q].state.vel.x);
    let px: Real = u.bodies.iter().map(|b| b.state.mass * b.state.vel.x).sum();
    assert!(rel(px, u.bodies[p].state.mass * 1.0) < 1e-12, "momentum {px}");
}

#[test]
fn an_isolated_periodic_gas_conserves_momentum() {
    let mut s = periodic3([0.6, 0.5, 0.4]);
    let m = material3(&mut s);
    let mut seed = 7u64;
    let mut rnd = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as Real / (1u64 << 53) as Real
    };
    for i in 0..4 {
        for j in 0..4 {
            for k in 0..3 {
                let c = Vec3::new(0.15 * i as Real + 0.07, 0.125 * j as Real + 0.06, 0.133 * k as Real + 0.06);
                let id = s.add_sphere(c, 0.03 + 0.02 * rnd(), m).unwrap().0;
                s.bodies[id].state.vel = Vec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * 2.0;
            }
        }
    }
    s.use_standard_engines(0.0, [0.0; 3]).unwrap();
    s.dt = 2e-5;
    let p = |s: &Scene<D3>| s.bodies.iter().fold(Vec3::zeros(), |a, b| a + b.state.vel * b.state.mass);
    let scale: Real = s.bodies.iter().map(|b| b.state.mass * b.state.vel.norm()).sum();
    let p0 = p(&s);
    let mut collisions = 0;
    let mut across = 0;
    for _ in 0..100 {
        s.run(1000).unwrap();
        collisions += s.interactions.count_real();
        across += s.interactions.list.iter().filter(|i| i.is_real() && i.cell_dist != [0; 3]).count();
    }
    let dp = (p(&s) - p0).norm();
    eprintln!(
        "periodic gas: |Δp| = {dp:.3e} of Σ m|v| = {scale:.3e}; {collisions} contact-samples, {across} across faces"
    );
    assert!(collisions > 50 && across > 5, "the gas collided, also through the faces");
    assert!(dp < 1e-13 * scale, "momentum drift {dp}");
}

#[test]
fn a_constant_velocity_gradient_moves_cell_and_lattice_affinely() {
    let mut s = periodic3([1.0, 1.2, 0.9]);
    let m = material3(&mut s);
    let mut x0 = vec![];
    for i in 0..3 {
        for j in 0..3 {
            for k in 0..3 {
                let c = Vec3::new(0.1 + 0.33 * i as Real, 0.15 + 0.4 * j as Real, 0.1 + 0.3 * k as Real);
                s.add_sphere(c, 0.02, m).unwrap();
                x0.push(c);
            }
        }
    }
    s.use_standard_engines(0.3, [0.0; 3]).unwrap();
    let l = Mat3::new(0.2, 0.5, 0.0, 0.0, -0.1, 0.0, 0.1, 0.0, 0.05);
    s.cell.set_vel_grad(l).unwrap();
    let h0 = s.cell.h;
    s.dt = 1e-3;
    s.run(2000).unwrap();
    let t = s.time;
    let f = (l * t).exp();
    // hSize = exp(tL)·hSize0 up to the flips of the sheared cell: an integer basis change M
    let mm = (f * h0).try_inverse().unwrap() * s.cell.h;
    assert!(mm.iter().all(|x| (x - x.round()).abs() < 1e-10), "hSize = exp(tL) hSize0 M, M integer: {mm}");
    assert!((mm.determinant() - 1.0).abs() < 1e-10);
    assert!(mm != Mat3::identity(), "this shear (γxy = 1) flips the cell");
    assert!((s.cell.trsf - f).norm() < 1e-12);
    for (b, x) in s.bodies.iter().zip(&x0) {
        let want = f * x;
        assert!((b.state.pos - want).norm() < 1e-12, "body {}: {:?} vs {:?}", b.id, b.state.pos, want);
        assert!((b.state.vel - l * b.state.pos).norm() < 1e-12, "mean-field velocity");
    }
    assert_eq!(s.interactions.count_real(), 0);
}

/// The contact of a pair placed in the cell's interior, and of the same pair with body 2 moved by
/// a cell vector (so that the two touch through the faces): the same force after a few steps.
fn same_across<Dm: Space>(mut make: impl FnMut(bool) -> Scene<Dm>, what: &str) {
    let run = |mut s: Scene<Dm>| {
        s.run(20).unwrap();
        let i = s.interactions.list.iter().find(|i| i.is_real()).unwrap_or_else(|| panic!("{what}: no contact"));
        let c = i.contact.as_ref().unwrap();
        (c.geom.depth, c.force_on_2().norm(), i.cell_dist, s.bodies[1].state.vel.norm())
    };
    let (d0, f0, s0, v0) = run(make(false));
    let (d1, f1, s1, v1) = run(make(true));
    eprintln!("{what}: depth {d0:.6e} / {d1:.6e}, force {f0:.6e} / {f1:.6e}, shifts {s0:?} / {s1:?}");
    assert_eq!(s0, [0, 0, 0]);
    assert_ne!(s1, [0, 0, 0], "{what}: across the boundary");
    assert!(rel(d1, d0) < 1e-9 && rel(f1, f0) < 1e-9 && rel(v1, v0) < 1e-9, "{what}");
}

#[test]
fn a_pair_across_the_boundary_equals_the_pair_inside_for_every_3d_kind() {
    type MakeShape = Box<dyn Fn() -> Shape3>;
    let kinds: Vec<(&str, MakeShape)> = vec![
        ("spheres", Box::new(|| Shape3::from(sudodem::shape::Sphere::new(0.05).unwrap()))),
        ("superellipsoids", Box::new(|| Shape3::from(Superellipsoid::new(0.06, 0.04, 0.05, 0.6, 1.3).unwrap()))),
        (
            "poly-superellipsoids",
            Box::new(|| {
                Shape3::from(PolySuperellipsoid::new([0.06, 0.04], [0.05, 0.04], [0.045, 0.05], 0.8, 1.2).unwrap())
            }),
        ),
        (
            "GJK particles",
            Box::new(|| {
                Shape3::from(
                    GjkParticle::new(GjkKernel::Cuboid(Cuboid::new(Vec3::new(0.04, 0.035, 0.03)).unwrap()), 0.005)
                        .unwrap(),
                )
            }),
        ),
    ];
    for (name, shape) in &kinds {
        same_across(
            |shifted| {
                let mut s = periodic3([0.5, 0.4, 0.45]);
                let m = material3(&mut s);
                let q = Quat::from_euler_angles(0.3, -0.2, 0.5);
                let (c1, mut c2) = (Vec3::new(0.2, 0.2, 0.2), Vec3::new(0.25, 0.23, 0.21));
                if shifted {
                    c2 -= Vec3::new(0.5, 0.4, 0.0); // through the x and y faces
                }
                for c in [c1, c2] {
                    match shape() {
                        Shape3::Sphere(sp) => {
                            s.add_sphere(c, sp.radius, m).unwrap();
                        }
                        sh => {
                            s.add_solid(sh, c, q, m).unwrap();
                        }
                    }
                }
                s.use_standard_engines(0.0, [0.0; 3]).unwrap();
                s.bodies[0].state.vel = Vec3::new(0.4, 0.3, 0.1);
                s.bodies[1].state.ang_vel = Vec3::new(0.0, 2.0, -1.0);
                s.dt = 1e-5;
                s
            },
            name,
        );
    }
}

#[test]
fn a_pair_across_the_boundary_equals_the_pair_inside_in_2d() {
    for name in ["disks", "superellipses"] {
        same_across(
            |shifted| {
                let mut s: Scene<D2> = Scene::new();
                s.periodic = true;
                s.cell.set_box(&[0.5, 0.4]).unwrap();
                let frict = FrictMat { friction_angle: 0.4, density: 2000.0, ..Default::default() };
                let m = s.add_material(Material::Superellipse(KnKsMat { frict, kn: 1e5, ks: 5e4 })).unwrap();
                let (c1, mut c2) = (Vec2::new(0.45, 0.05), Vec2::new(0.53, 0.01));
                if shifted {
                    c2 -= Vec2::new(0.5, 0.0);
                }
                for (k, c) in [c1, c2].into_iter().enumerate() {
                    if name == "disks" {
                        s.add_disk(c, 0.045, 1.0, m).unwrap();
                    } else {
                        let sh = Superellipse::poly([0.06, 0.04, 0.035, 0.03], 0.7).unwrap();
                        let st = sudodem::body::State::<D2> {
                            pos: c,
                            ori: UnitComplex::new(0.4 * k as Real - 0.2),
                            mass: 2000.0 * sh.area(),
                            inertia: 2000.0 * sh.polar_moment(),
                            ..Default::default()
                        };
                        s.add_body(sudodem::body::Body::new(Shape2::from(sh), m, st)).unwrap();
                    }
                }
                s.use_standard_engines(0.0, [0.0; 3]).unwrap();
                s.bodies[0].state.vel = Vec2::new(0.4, -0.3);
                s.bodies[1].state.ang_vel = 1.5;
                s.dt = 1e-5;
                s
            },
            name,
        );
    }
}

fn sheared_packing() -> Scene<D3> {
    let mut s = periodic3([0.3, 0.3, 0.3]);
    let m = material3(&mut s);
    for i in 0..6 {
        for j in 0..6 {
            for k in 0..6 {
                let c = Vec3::new(0.05 * i as Real + 0.025, 0.05 * j as Real + 0.025, 0.05 * k as Real + 0.025);
                s.add_sphere(c, 0.0262 + 0.0003 * ((i + 2 * j + 3 * k) % 5) as Real, m).unwrap();
            }
        }
    }
    s.use_standard_engines(0.2, [0.0; 3]).unwrap();
    s.cell.set_vel_grad(Mat3::new(0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -0.3)).unwrap();
    s.dt = 2e-5;
    s
}

fn fingerprint<Dm: Space>(s: &Scene<Dm>) -> Vec<u64> {
    let mut v: Vec<u64> = s
        .bodies
        .iter()
        .flat_map(|b| {
            (0..Dm::N).map(|k| b.state.pos.get(k).to_bits()).chain((0..Dm::N).map(|k| b.state.vel.get(k).to_bits()))
        })
        .collect();
    v.extend(s.cell.h.iter().map(|x| x.to_bits()));
    v
}

#[test]
fn periodic_runs_are_thread_independent_and_restart_bit_identically() {
    let run = |threads: usize| {
        sudodem::parallel::set_num_threads(threads).unwrap();
        let mut s = sheared_packing();
        s.run(600).unwrap();
        (fingerprint(&s), s.interactions.count_real(), s.interactions.len())
    };
    let (a, b) = (run(1), run(2));
    eprintln!("sheared periodic packing: {} real of {} interactions", a.1, a.2);
    assert!(a.1 > 300 && a.2 >= 512);
    assert!(a == b, "1 and 2 threads differ");
    // Checkpoint at 300 steps, then 300 more: the same as 600 straight.
    let mut s = sheared_packing();
    s.run(300).unwrap();
    let bytes = sudodem::checkpoint::save(&s, &[]).unwrap();
    let (mut r, _) = sudodem::checkpoint::load::<D3>(&bytes).unwrap();
    assert!(r.periodic && r.cell == s.cell);
    r.run(300).unwrap();
    assert!(fingerprint(&r) == a.0, "restart differs");
}

#[test]
fn a_body_larger_than_half_the_cell_is_an_error_naming_it() {
    let mut s = periodic3([0.3, 1.0, 1.0]);
    let m = material3(&mut s);
    s.add_sphere(Vec3::new(0.5, 0.5, 0.5), 0.05, m).unwrap();
    let big = s.add_sphere(Vec3::new(0.1, 0.2, 0.3), 0.08, m).unwrap().0;
    s.use_standard_engines(0.0, [0.0; 3]).unwrap();
    s.dt = 1e-5;
    let e = s.step().unwrap_err().to_string();
    assert!(e.contains(&format!("body #{big}")) && e.contains("axis 0"), "{e}");
}

/// A velocity gradient set before the first step: the images move with the cell only from the
/// first integration on (the stored velocities hold no mean field yet), so a pair at rest across
/// the face gets exactly the contact of the same pair inside the cell; the per-body stresses of
/// the two pairs agree too (lever arms through the image).
#[test]
fn a_new_velocity_gradient_gives_the_boundary_pair_the_interior_forces() {
    use sudodem::measure::body_stress_tensors;
    let mut s = periodic3([1.0, 1.0, 1.0]);
    let m = material3(&mut s);
    // pair A across the y face, pair B inside: same relative placement (overlap 0.002 along y)
    let a1 = s.add_sphere(Vec3::new(0.3, 0.97, 0.5), 0.05, m).unwrap().0;
    let a2 = s.add_sphere(Vec3::new(0.3, 0.068, 0.5), 0.05, m).unwrap().0;
    let b1 = s.add_sphere(Vec3::new(0.7, 0.47, 0.5), 0.05, m).unwrap().0;
    let b2 = s.add_sphere(Vec3::new(0.7, 0.568, 0.5), 0.05, m).unwrap().0;
    s.use_standard_engines(0.0, [0.0; 3]).unwrap();
    s.cell.set_vel_grad(Mat3::new(0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)).unwrap();
    s.dt = 1e-5;
    for _ in 0..50 {
        s.step().unwrap();
        let fa = s.interactions.get(a1 as u32, a2 as u32).unwrap().contact.as_ref().unwrap().force_on_2();
        let fb = s.interactions.get(b1 as u32, b2 as u32).unwrap().contact.as_ref().unwrap().force_on_2();
        assert!((fa - fb).norm() <= 1e-9 * fb.norm(), "step {}: {fa:?} vs {fb:?}", s.iter);
    }
    // (the contact point is from the start of the step and the positions from its end: the two
    // pairs move at different mean-field speeds, so the arms differ by ~Δv·dt along x)
    let bs = body_stress_tensors(&s);
    for (p, q) in [(a1, b1), (a2, b2)] {
        let scale = bs[q].iter().flatten().fold(0.0 as Real, |m, x| m.max(x.abs()));
        for r in 0..3 {
            for c in 0..3 {
                let d = (bs[p][r][c] - bs[q][r][c]).abs();
                assert!(d <= 1e-3 * scale, "body stress {p} vs {q}: {:?} vs {:?}", bs[p], bs[q]);
            }
        }
    }
}

#[test]
fn a_flipped_cell_gives_the_same_physics() {
    let mut a = sheared_packing();
    for e in a.engines.iter_mut() {
        if let Engine::Collider(c) = &mut e.engine {
            c.verlet_dist = 0.002; // a tight sweep: room for the doubled spans of the flipped cell
        }
    }
    a.run(200).unwrap();
    let bytes = sudodem::checkpoint::save(&a, &[]).unwrap();
    let (mut b, _) = sudodem::checkpoint::load::<D3>(&bytes).unwrap();
    // an equivalent basis: h2' = h2 − h1 (a skew of −1: the bodies' spans in cell coordinates
    // double, which the Verlet distance of this packing leaves room for)
    let m = b.flip_cell(Some([[1, -1, 0], [0, 1, 0], [0, 0, 1]])).unwrap();
    assert_eq!(m, [[1, -1, 0], [0, 1, 0], [0, 0, 1]]);
    assert!((b.cell.h - a.cell.h * Mat3::new(1.0, -1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)).norm() < 1e-15);
    let crossing = |s: &Scene<D3>| s.interactions.list.iter().filter(|i| i.cell_dist != [0; 3]).count();
    assert!(crossing(&a) > 20);
    // every image is the same point in space: H'·s' = H·s
    for (ia, ib) in a.interactions.list.iter().zip(&b.interactions.list) {
        assert_eq!((ia.id1, ia.id2), (ib.id1, ib.id2));
        let (pa, pb) = (a.cell.shift_vector(&ia.cell_dist), b.cell.shift_vector(&ib.cell_dist));
        assert!((pa - pb).norm() < 1e-15, "{:?} {:?}", ia.cell_dist, ib.cell_dist);
    }
    a.run(300).unwrap();
    b.run(300).unwrap();
    assert_eq!(a.interactions.count_real(), b.interactions.count_real());
    let mut worst: Real = 0.0;
    for (x, y) in a.bodies.iter().zip(&b.bodies) {
        worst = worst.max((x.state.pos - y.state.pos).norm()).max((x.state.vel - y.state.vel).norm() * 1e-3);
    }
    eprintln!("flipped vs straight after 300 steps: largest difference {worst:e} m");
    assert!(worst < 1e-12, "{worst}");
    assert!(a.cell.trsf == b.cell.trsf);
    // the reduced basis of the flipped cell is the original one back
    let back = b.flip_cell(None).unwrap();
    assert!((b.cell.h - a.cell.h).norm() < 1e-12, "{back:?}");
    // a flip of determinant −1 would turn the cell inside out
    assert!(b.flip_cell(Some([[0, 1, 0], [1, 0, 0], [0, 0, 1]])).is_err());
    assert!(b.flip_cell(Some([[2, 0, 0], [0, 1, 0], [0, 0, 1]])).is_err());
}

#[test]
fn an_elongated_cell_flips_only_when_it_shrinks_the_spans() {
    // A 3:1 cell sheared along its long side. At γ = 0.19 the Lagrange–Gauss reduction would
    // already flip (h1 − h2) and widen a body's span along y in cell coordinates from 1 to 1.27:
    // the automatic flip waits until a flip shrinks the spans by 5 %.
    let mut c = sudodem::cell::Cell::new(2);
    c.set_box(&[3.0, 1.0]).unwrap();
    let at = |c: &mut sudodem::cell::Cell, g: Real| c.h = Mat3::new(3.0, g, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
    at(&mut c, 0.19);
    let m = c.reduction().expect("reducible");
    let mf = Mat3::from_fn(|r, q| m[r][q] as Real);
    assert!((c.span_factor(&(c.h * mf)) - 3.81 / 3.0).abs() < 1e-12 && c.span_factor(&c.h) == 1.0);
    assert!(c.auto_flip().is_none());
    let mut first = None;
    for k in 0..400 {
        let g = 0.01 * k as Real;
        at(&mut c, g);
        if let Some(m) = c.auto_flip() {
            let mf = Mat3::from_fn(|r, q| m[r][q] as Real);
            assert!(c.span_factor(&(c.h * mf)) < 0.95 * c.span_factor(&c.h));
            first.get_or_insert(g);
        }
    }
    let g = first.expect("a long enough shear flips");
    assert!(g > 1.0 && g < 1.3, "first automatic flip at γ = {g}");
}

#[test]
fn a_long_simple_shear_flips_the_cell_and_goes_on() {
    let mut s = sheared_packing();
    let rate = 40.0;
    s.cell.set_vel_grad(Mat3::new(0.0, rate, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)).unwrap();
    let mut flips = 0;
    let mut last = s.cell.h[(0, 1)];
    let steps = 4000; // γ = 3.2
    for _ in 0..steps / 50 {
        s.run(50).unwrap();
        let h = s.cell.h;
        if h[(0, 1)] < last {
            flips += 1;
        }
        last = h[(0, 1)];
        // the skew of h2 along h1 stays within the break-even of the automatic flip (γ ≈ 0.54)
        let ratio = h.column(1).dot(&h.column(0)) / h.column(0).norm_squared();
        assert!(ratio.abs() <= 0.54, "{ratio}");
    }
    let gamma = rate * s.dt * steps as Real;
    assert!(rel(s.cell.trsf[(0, 1)], gamma) < 1e-9, "trsf {} vs γ {gamma}", s.cell.trsf[(0, 1)]);
    assert_eq!(flips, 3, "flips at γ = 0.54, 1.54, 2.54");
    assert!(s.interactions.count_real() > 300);
}

//! 2D superellipses and poly-superellipses (Eqs. 10–11): mass properties against an independent
//! quadrature, the support map against a brute-force boundary search, contacts against the
//! analytic disk result and a brute-force minimum translation distance, and dynamics (an ellipse
//! rocking to rest on its flat side, a torque-free spinning superellipse, 1 vs 2 threads).

use sudodem::collider::BoundFunctor;
use sudodem::contact::pcn2d::{pair, Placed2};
use sudodem::law::{GeomFunctor, LawFunctor, PhysFunctor};
use sudodem::prelude::*;
use sudodem::shape::{Shape2, Superellipse};

use nalgebra::UnitComplex;

fn rel(a: Real, b: Real) -> Real {
    (a - b).abs() / b.abs().max(1e-300)
}

/// The boundary radius in direction φ of the quadrant (a, b): r(φ) = (|cos φ/a|^p + |sin φ/b|^p)^(−1/p).
fn radius_at(s: &Superellipse, phi: Real) -> Real {
    let r = s.rxy();
    let (c, sn) = (phi.cos(), phi.sin());
    let a = if c >= 0.0 { r[0] } else { r[1] };
    let b = if sn >= 0.0 { r[2] } else { r[3] };
    let p = 2.0 / s.eps();
    ((c / a).abs().powf(p) + (sn / b).abs().powf(p)).powf(-1.0 / p)
}

/// Area, first and second moments by polar quadrature (composite Gauss–Legendre, 5 points on
/// each of 4,000 panels per quadrant, panels graded towards the axes where r(φ) bends sharply for
/// small ε): ∫ r²/2 dφ, ∫ r³/3 (cos, sin) dφ, ∫ r⁴/4 dφ.
fn quadrature(s: &Superellipse) -> (Real, [Real; 2], Real) {
    let gx = [-0.906_179_845_938_664, -0.538_469_310_105_683, 0.0, 0.538_469_310_105_683, 0.906_179_845_938_664];
    let gw = [
        0.236_926_885_056_189,
        0.478_628_670_499_366,
        0.568_888_888_888_889,
        0.478_628_670_499_366,
        0.236_926_885_056_189,
    ];
    let (mut a, mut mx, mut my, mut j) = (0.0, 0.0, 0.0, 0.0);
    let half = std::f64::consts::FRAC_PI_2;
    let n = 4000;
    for q in 0..4 {
        let base = q as Real * half;
        for i in 0..n {
            // Graded panels: u in [0, 1] mapped by a smooth step that clusters near both ends.
            let map = |u: Real| half * (0.5 - 0.5 * (std::f64::consts::PI * u).cos());
            let (u0, u1) = (i as Real / n as Real, (i + 1) as Real / n as Real);
            let (t0, t1) = (map(u0), map(u1));
            for k in 0..5 {
                let t = 0.5 * (t0 + t1) + 0.5 * (t1 - t0) * gx[k];
                let w = 0.5 * (t1 - t0) * gw[k];
                let phi = base + t;
                let r = radius_at(s, phi);
                a += w * r * r / 2.0;
                mx += w * r * r * r / 3.0 * phi.cos();
                my += w * r * r * r / 3.0 * phi.sin();
                j += w * r.powi(4) / 4.0;
            }
        }
    }
    let c = [mx / a, my / a];
    (a, c, j - a * (c[0] * c[0] + c[1] * c[1]))
}

#[test]
fn mass_properties_match_an_independent_quadrature() {
    let mut worst = 0.0_f64;
    for &eps in &[0.1, 0.2, 0.4, 0.7, 1.0, 1.3, 1.6, 1.9] {
        for rxy in [[0.3, 0.3, 0.2, 0.2], [0.5, 0.5, 0.1, 0.1], [0.3, 0.1, 0.2, 0.15], [0.05, 0.25, 0.02, 0.1]] {
            let s = Superellipse::poly(rxy, eps).unwrap();
            let (a, c, j) = quadrature(&s);
            let scale = rxy.iter().cloned().fold(0.0, Real::max);
            let e = [
                rel(s.area(), a),
                (s.centroid().x - c[0]).abs() / scale,
                (s.centroid().y - c[1]).abs() / scale,
                rel(s.polar_moment(), j),
            ];
            let m = e.iter().cloned().fold(0.0, Real::max);
            worst = worst.max(m);
            assert!(m < 1e-9, "eps {eps} rxy {rxy:?}: errors {e:?}");
        }
    }
    eprintln!("mass properties: worst relative error {worst:.2e}");
}

#[test]
fn support_is_the_farthest_boundary_point() {
    for &eps in &[0.2, 0.5, 1.0, 1.5] {
        let s = Superellipse::poly([0.3, 0.1, 0.2, 0.15], eps).unwrap();
        for k in 0..24 {
            let th = k as Real * 0.2617 + 0.01;
            let n = Vec2::new(th.cos(), th.sin());
            let p = s.support(&n);
            // Brute force over 200,000 boundary points.
            let best = (0..200_000)
                .map(|i| {
                    let phi = i as Real * std::f64::consts::TAU / 200_000.0;
                    let r = radius_at(&s, phi);
                    r * (phi.cos() * n.x + phi.sin() * n.y)
                })
                .fold(Real::NEG_INFINITY, Real::max);
            assert!(n.dot(&p) >= best - 1e-9 && n.dot(&p) - best < 1e-7, "eps {eps} θ {th}: {} vs {best}", n.dot(&p));
            assert!((radius_at(&s, p.y.atan2(p.x)) - p.norm()).abs() < 1e-9, "support on the boundary");
        }
    }
}

#[test]
fn contacts_with_disks_and_each_other() {
    // A circle of radius 0.2 as a superellipse against a disk: the analytic result.
    let c = Superellipse::new(0.2, 0.2, 1.0).unwrap();
    let a = Placed2::Superellipse(&c, Vec2::new(0.0, 0.0), UnitComplex::new(0.7));
    let b = Placed2::Disk(Vec2::new(0.25, 0.1), 0.1);
    let (t, _) = pair(&a, &b, None);
    let t = t.expect("touching");
    let d = Vec2::new(0.25, 0.1).norm();
    assert!((t.depth - (0.3 - d)).abs() < 1e-12, "depth {}", t.depth);
    assert!((t.normal - Vec2::new(0.25, 0.1) / d).norm() < 1e-9);
    // Brute-force MTD for random pairs: min over 20,000 directions of the projection overlap,
    // with supports from dense boundary sampling; both orders agree.
    let shapes = [
        Superellipse::new(0.3, 0.06, 0.3).unwrap(),
        Superellipse::poly([0.2, 0.1, 0.15, 0.05], 0.8).unwrap(),
        Superellipse::new(0.2, 0.15, 1.6).unwrap(),
    ];
    let boundary = |s: &Superellipse| -> Vec<Vec2> {
        (0..4000)
            .map(|i| {
                let phi = i as Real * std::f64::consts::TAU / 4000.0;
                let r = radius_at(s, phi);
                Vec2::new(r * phi.cos(), r * phi.sin())
            })
            .collect()
    };
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as Real / (1u64 << 53) as Real
    };
    let (mut touching, mut worst) = (0, 0.0_f64);
    for k in 0..150 {
        let (sa, sb) = (&shapes[k % 3], &shapes[(k / 3) % 3]);
        let (qa, qb) = (UnitComplex::new(rnd() * 6.3), UnitComplex::new(rnd() * 6.3));
        let ob = Vec2::new(rnd() * 0.5 - 0.25, rnd() * 0.5 - 0.25);
        let (pa, pb) = (Placed2::Superellipse(sa, Vec2::zeros(), qa), Placed2::Superellipse(sb, ob, qb));
        let (ba, bb): (Vec<Vec2>, Vec<Vec2>) =
            (boundary(sa).iter().map(|p| qa * p).collect(), boundary(sb).iter().map(|p| ob + qb * p).collect());
        let mut mtd = Real::INFINITY;
        for i in 0..20_000 {
            let th = i as Real * std::f64::consts::TAU / 20_000.0;
            let n = Vec2::new(th.cos(), th.sin());
            let ha = ba.iter().map(|p| p.dot(&n)).fold(Real::NEG_INFINITY, Real::max);
            let lb = bb.iter().map(|p| p.dot(&n)).fold(Real::INFINITY, Real::min);
            mtd = mtd.min(ha - lb);
        }
        let (t1, _) = pair(&pa, &pb, None);
        let (t2, _) = pair(&pb, &pa, None);
        let size = 0.05;
        match (t1, t2) {
            (Some(t1), Some(t2)) => {
                touching += 1;
                assert!((t1.depth - t2.depth).abs() < 1e-9 && (t1.normal + t2.normal).norm() < 1e-6, "A-B vs B-A");
                worst = worst.max((t1.depth - mtd).abs() / size);
                assert!((t1.depth - mtd).abs() < 1e-3 * size, "pair {k}: depth {} vs brute force {mtd}", t1.depth);
            }
            (None, None) => assert!(mtd < 1e-3 * size, "pair {k}: missed a contact of depth {mtd}"),
            _ => panic!("pair {k}: A-B and B-A disagree on touching"),
        }
    }
    eprintln!("{touching} touching pairs of 150; worst depth error {worst:.2e} of the smaller size");
    assert!(touching > 40);
}

fn scene(shapes: &[(Superellipse, Vec2, Real)], damping: Real, gravity: [Real; 3]) -> Scene<D2> {
    let mut s: Scene<D2> = Scene::new();
    let frict = FrictMat { friction_angle: 0.5, density: 2000.0, betan: 0.3, betas: 0.3, ..Default::default() };
    let m = s.add_material(Material::Superellipse(KnKsMat { frict, kn: 1e6, ks: 5e5 })).unwrap();
    s.add_wall(0.0, 1, 1, m).unwrap();
    for (sh, pos, angle) in shapes {
        let mass = 2000.0 * sh.area();
        let st = sudodem::body::State::<D2> {
            pos: *pos,
            ori: UnitComplex::new(*angle),
            mass,
            inertia: 2000.0 * sh.polar_moment(),
            ..Default::default()
        };
        s.add_body(sudodem::body::Body::new(Shape2::from(sh.clone()), m, st)).unwrap();
    }
    s.add_engine(Engine::ForceResetter);
    s.add_engine(Engine::Collider(InsertionSortCollider::new(
        vec![BoundFunctor(ShapeKind::Superellipse), BoundFunctor(ShapeKind::Wall)],
        -0.5,
    )));
    s.add_engine(Engine::InteractionLoop(InteractionLoop::new(
        vec![GeomFunctor::Superellipse, GeomFunctor::WallSuperellipse],
        vec![PhysFunctor::Superellipse],
        vec![LawFunctor::Superellipse],
    )));
    s.add_engine(Engine::Newton(NewtonIntegrator::new(damping, gravity)));
    s.dt = 2e-5;
    s
}

#[test]
fn ellipse_rocks_to_rest_on_its_flat_side() {
    let e = Superellipse::new(0.3, 0.1, 1.0).unwrap();
    let mut s = scene(&[(e, Vec2::new(0.0, 0.35), 0.4)], 0.3, [0.0, -9.81, 0.0]);
    s.run(200_000).unwrap();
    let st = &s.bodies[1].state;
    let angle = st.ori.angle();
    let a = angle.rem_euclid(std::f64::consts::PI);
    let off = a.min(std::f64::consts::PI - a);
    let sag = st.mass * 9.81 / 1e6;
    eprintln!(
        "ellipse at rest: angle {angle:.5}, y {:.6} (ry − mg/kn = {:.6}), v {:.2e}",
        st.pos.y,
        0.1 - sag,
        st.vel.norm()
    );
    assert!(off < 1e-3, "on its flat side: angle {angle}");
    assert!((st.pos.y - (0.1 - sag)).abs() < 1e-4 && st.vel.norm() < 1e-2);
}

#[test]
fn torque_free_spinning_superellipse_keeps_its_energy() {
    let e = Superellipse::poly([0.3, 0.1, 0.2, 0.15], 0.6).unwrap();
    let mut s = scene(&[(e, Vec2::new(0.0, 5.0), 0.0)], 0.0, [0.0; 3]);
    s.bodies[1].state.ang_vel = 7.0;
    s.bodies[1].state.vel = Vec2::new(0.3, -0.1);
    let k0 = s.kinetic_energy();
    s.run(20_000).unwrap();
    assert!(rel(s.kinetic_energy(), k0) < 1e-12);
    assert!((s.bodies[1].state.ori.angle() - 7.0 * 0.4).abs() < 1e-9);
}

#[test]
fn packing_is_bit_identical_on_one_and_two_threads() {
    let run = |threads: usize| {
        sudodem::parallel::set_num_threads(threads).unwrap();
        let mut shapes = vec![];
        for i in 0..40 {
            for j in 0..32 {
                let eps = [0.4, 1.0, 1.5][(i + j) % 3];
                let sh = Superellipse::poly([0.035, 0.025, 0.025, 0.015], eps).unwrap();
                shapes.push((sh, Vec2::new(0.07 * i as Real, 0.05 + 0.065 * j as Real), 0.37 * (i * j) as Real));
            }
        }
        let mut s = scene(&shapes, 0.2, [0.0, -9.81, 0.0]);
        for (k, b) in s.bodies.iter_mut().skip(1).enumerate() {
            b.state.vel = Vec2::new(((k * 7) % 5) as Real * 0.4 - 0.8, -1.0);
        }
        s.run(3000).unwrap();
        let fp: Vec<u64> = s
            .bodies
            .iter()
            .flat_map(|b| [b.state.pos.x.to_bits(), b.state.pos.y.to_bits(), b.state.ang_vel.to_bits()])
            .collect();
        (fp, s.interactions.count_real(), s.interactions.len())
    };
    let (a, b) = (run(1), run(2));
    eprintln!("2D packing: {} real of {} interactions", a.1, a.2);
    assert!(a.2 >= 512 && a.1 > 50, "enough interactions for the parallel path");
    assert!(a == b, "1 and 2 threads differ");
}

/// 2D Hertz–Mindlin (`SuperellipseMat2`): an ellipse lying on a wall touches it at the end of its
/// minor axis, where the boundary's radius of curvature is rx²/ry: kno = (4/3) E* √(rx²/ry), the
/// sphere law of that radius (E* of two equal half-spaces of the material).
#[test]
fn ellipse_on_a_wall_has_the_hertz_stiffness_of_its_curvature() {
    use sudodem::law::hertz::MindlinParams;
    use sudodem::law::HertzFamily;
    let (g, nu) = (1e8, 0.3);
    let mut k = KnKsMat::default();
    k.frict.young = 2.0 * g * (1.0 + nu);
    k.frict.poisson = nu;
    let mut s: Scene<D2> = Scene::new();
    let m = s.add_material(Material::Elastic(sudodem::material::MaterialKind::Superellipse2, k.clone())).unwrap();
    s.add_wall(0.0, 1, 1, m).unwrap();
    let (rx, ry) = (0.3, 0.1);
    let e = Superellipse::new(rx, ry, 1.0).unwrap();
    let st =
        sudodem::body::State::<D2> { pos: Vec2::new(0.0, ry - 1e-4), mass: 1.0, inertia: 1.0, ..Default::default() };
    s.add_body(sudodem::body::Body::new(Shape2::from(e), m, st)).unwrap();
    s.add_engine(Engine::ForceResetter);
    s.add_engine(Engine::Collider(InsertionSortCollider::new(
        vec![BoundFunctor(ShapeKind::Superellipse), BoundFunctor(ShapeKind::Wall)],
        -0.5,
    )));
    s.add_engine(Engine::InteractionLoop(InteractionLoop::new(
        vec![GeomFunctor::WallSuperellipse],
        vec![PhysFunctor::HertzMindlin(HertzFamily::Superellipse, MindlinParams::default())],
        vec![LawFunctor::Superellipse2],
    )));
    s.dt = 1e-9;
    s.step().unwrap();
    let c = s.interactions.list.iter().find_map(|i| i.contact.as_deref()).expect("contact");
    let h = c.phys.hertz.as_deref().expect("Hertz physics");
    let e_star = k.frict.young / (2.0 * (1.0 - nu * nu));
    let want = 4.0 / 3.0 * e_star * (rx * rx / ry).sqrt();
    eprintln!("ellipse on wall: depth {:.3e}, kno {:.8e} vs {:.8e}", c.geom.depth, h.kno, want);
    assert!((c.geom.depth - 1e-4).abs() < 1e-12);
    assert!(rel(h.kno, want) < 1e-9, "kno {} vs {want}", h.kno);
}

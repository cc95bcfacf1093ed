//! GJK particle dimensions as SudoDEM's scripts mean them: the dimensions given are the
//! particle's outer ones, the kernel is the given shape eroded by the margin, and the mass is the
//! given shape's.
//!
//! The given shape is written down here independently of the particle (closed-form support
//! functions, face planes), and the particle `kernel ⊕ ball(m)` is checked against it:
//! - along every face normal the particle reaches exactly as far as the given shape (1e-12);
//! - along any direction it stays inside it, and at most as far inside as the inner parallel body
//!   allows: for any ball `B(c, ρ)` inside the given shape `K`, `K ⊖ mB ⊇ c + (1 − m/ρ)(K − c)`
//!   (each point of that homothetic copy is a convex combination, weights `1 − m/ρ` and `m/ρ`, of
//!   a point of `K` and the ball, so a ball of radius `m` about it lies in `K`), hence
//!   `h_particle(n) ≥ h_K(n) − (m/ρ)(h_K(n) − n·c) + m`, attained along a cube's diagonals;
//! - mass, volume, inertia and mass centre are the given shape's; bounds are the particle's;
//! - too large margins are errors naming `margin`.

use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use sudodem::prelude::*;
use sudodem::shape::{Cone, ConvexPolyhedron, Cuboid, Cylinder, GjkKernel, GjkParticle};
#[allow(unused_imports)]
use sudodem::shape::{ShapeGeometry, Solid, SupportMap};
use sudodem::utils;

type V = Vector3<f64>;

fn random_unit(rng: &mut Pcg64) -> V {
    loop {
        let v = V::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let n = v.norm();
        if n > 1e-3 && n <= 1.0 {
            return v / n;
        }
    }
}

/// A given shape written out independently of the particle: its support value `h(n)` (unit `n`,
/// shape frame), its face normals, and an inscribed ball `(c, ρ)`.
struct Given {
    name: &'static str,
    h: Box<dyn Fn(&V) -> f64>,
    normals: Vec<V>,
    ball: (V, f64),
    size: f64,
}

/// Support value of the disk of radius `r` at height `z` (normal `z`) along `n`.
fn disk_h(r: f64, z: f64, n: &V) -> f64 {
    r * n.x.hypot(n.y) + z * n.z
}

/// Checks (a) and (b) of the module docs for the particle `g` of margin `m` against `given`.
fn check_rounded(g: &GjkParticle, m: f64, given: &Given) {
    let hp = |n: &V| g.support(n).dot(n);
    let tol = 1e-12 * given.size;
    // (a) Along the face normals: the same reach.
    let mut worst_face: f64 = 0.0;
    for n in &given.normals {
        worst_face = worst_face.max((hp(n) - (given.h)(n)).abs());
    }
    assert!(worst_face <= tol, "{}: along a face normal the particle differs by {worst_face:e}", given.name);
    // (b) Along 1000 random directions: inside the given shape, and no farther inside than the
    // inner parallel body allows.
    let (c, rho) = given.ball;
    let mut rng = Pcg64::seed_from_u64(17);
    let (mut worst_out, mut worst_in, mut max_deficit): (f64, f64, f64) = (f64::NEG_INFINITY, f64::NEG_INFINITY, 0.0);
    for _ in 0..1000 {
        let n = random_unit(&mut rng);
        let (h, hk) = (hp(&n), (given.h)(&n));
        let lower = hk - (m / rho) * (hk - n.dot(&c)) + m;
        worst_out = worst_out.max(h - hk);
        worst_in = worst_in.max(lower - h);
        max_deficit = max_deficit.max(hk - h);
    }
    eprintln!(
        "{}: face normals {worst_face:.1e}; random directions: h_p − h_given ≤ {worst_out:.1e}, \
         lower bound − h_p ≤ {worst_in:.1e}, largest deficit {:.3} m",
        given.name,
        max_deficit / m.max(1e-300)
    );
    assert!(worst_out <= tol, "{}: the particle sticks out of the given shape by {worst_out:e}", given.name);
    assert!(worst_in <= tol, "{}: the particle is {worst_in:e} inside the inner-parallel-body bound", given.name);
    // The bounding radius about the mass centre encloses the particle and is reached.
    let mc = g.mass_properties().centre;
    let mut far: f64 = 0.0;
    for _ in 0..2000 {
        let n = random_unit(&mut rng);
        far = far.max((g.support(&n) - mc).norm());
    }
    let bound = g.bounding_radius().unwrap();
    assert!(far <= bound + tol && far >= 0.99 * bound, "{}: bound {bound} vs sampled {far}", given.name);
}

/// The face normals of a box.
fn box_normals() -> Vec<V> {
    vec![V::x(), -V::x(), V::y(), -V::y(), V::z(), -V::z()]
}

#[test]
fn cuboid_is_the_given_box_rounded() {
    let h = V::new(0.3, 0.5, 0.7);
    let m = 0.1;
    let g = GjkParticle::new(GjkKernel::Cuboid(Cuboid::new(h).unwrap()), m).unwrap();
    match g.kernel() {
        GjkKernel::Cuboid(k) => assert!((k.half_lengths() - h.add_scalar(-m)).amax() < 1e-15),
        k => panic!("kernel {k:?}"),
    }
    let given = Given {
        name: "cuboid",
        h: Box::new(move |n: &V| h.x * n.x.abs() + h.y * n.y.abs() + h.z * n.z.abs()),
        normals: box_normals(),
        ball: (V::zeros(), h.min()),
        size: h.norm(),
    };
    check_rounded(&g, m, &given);
    // The bound is attained along the diagonals of a cube: h − h_p = m (√3 − 1).
    let c = GjkParticle::new(GjkKernel::Cuboid(Cuboid::new(V::repeat(0.5)).unwrap()), m).unwrap();
    let d = V::repeat(1.0).normalize();
    let deficit = 0.5 * 3f64.sqrt() - c.support(&d).dot(&d);
    assert!((deficit - m * (3f64.sqrt() - 1.0)).abs() < 1e-15, "{deficit}");
    // The exact box along the world axes: the outer half-lengths.
    let bb = g.aabb(&V::new(1.0, 2.0, 3.0), &Quat::identity());
    assert!((bb.max - V::new(1.0, 2.0, 3.0) - h).amax() < 1e-15 && (V::new(1.0, 2.0, 3.0) - bb.min - h).amax() < 1e-15);
}

#[test]
fn cylinder_is_the_given_cylinder_rounded() {
    let (r, hh, m) = (0.3, 1.1, 0.05);
    let g = GjkParticle::new(GjkKernel::Cylinder(Cylinder::new(r, hh).unwrap()), m).unwrap();
    match g.kernel() {
        GjkKernel::Cylinder(k) => {
            assert!((k.radius() - (r - m)).abs() < 1e-15 && (k.height() - (hh - 2.0 * m)).abs() < 1e-15)
        }
        k => panic!("kernel {k:?}"),
    }
    // The side is a face too: every horizontal direction is a face normal.
    let mut normals = vec![V::z(), -V::z()];
    normals.extend((0..36).map(|i| {
        let a = i as f64 * std::f64::consts::PI / 18.0;
        V::new(a.cos(), a.sin(), 0.0)
    }));
    let given = Given {
        name: "cylinder",
        h: Box::new(move |n: &V| r * n.x.hypot(n.y) + 0.5 * hh * n.z.abs()),
        normals,
        ball: (V::zeros(), r.min(0.5 * hh)),
        size: r.hypot(0.5 * hh),
    };
    check_rounded(&g, m, &given);
}

/// The given cone of base radius `r`, height `h` whose base lies at height `zb` on the axis `z`.
fn given_cone(r: f64, h: f64, zb: f64, size: f64) -> Given {
    let sa = r / r.hypot(h);
    let ca = h / r.hypot(h);
    // Base normal and the side normals (cos α ρ̂, sin α), α the half-angle at the apex.
    let mut normals = vec![-V::z()];
    normals.extend((0..36).map(|i| {
        let a = i as f64 * std::f64::consts::PI / 18.0;
        V::new(ca * a.cos(), ca * a.sin(), sa)
    }));
    let rho = r * h / (r + r.hypot(h));
    Given {
        name: "cone",
        h: Box::new(move |n: &V| (n.z * (zb + h)).max(disk_h(r, zb, n))),
        normals,
        ball: (V::new(0.0, 0.0, zb + rho), rho),
        size,
    }
}

#[test]
fn cone_is_the_given_cone_rounded_and_keeps_its_mass_centre() {
    let (r, hh, m) = (0.3, 1.1, 0.04);
    let g = GjkParticle::new(GjkKernel::Cone(Cone::new(r, hh).unwrap()), m).unwrap();
    // Kernel: the same apex angle, base m higher, apex m / sin α lower.
    let sa = r / r.hypot(hh);
    let h2 = hh - m - m / sa;
    let k = match g.kernel() {
        GjkKernel::Cone(k) => *k,
        k => panic!("kernel {k:?}"),
    };
    assert!((k.height() - h2).abs() < 1e-15 && (k.radius() - h2 * r / hh).abs() < 1e-15, "{k:?}");
    // In the shape (kernel) frame the kernel's base is at −H'/4, so the given base is m lower.
    let zb = -0.25 * h2 - m;
    check_rounded(&g, m, &given_cone(r, hh, zb, hh));
    // (d) The particle's flat bottom is the given base, and the mass centre is the given cone's:
    // a quarter of the given height above it (not the kernel's, a quarter of H' above its base).
    assert!((g.support(&-V::z()).z - zb).abs() < 1e-15);
    let mp = g.mass_properties();
    assert!((mp.centre - V::new(0.0, 0.0, zb + 0.25 * hh)).norm() < 1e-15, "centre {:?}", mp.centre);
    let vol = std::f64::consts::PI * r * r * hh / 3.0;
    assert!((mp.volume - vol).abs() < 1e-15 * vol);
    let ix = vol * (3.0 * r * r / 20.0 + 3.0 * hh * hh / 80.0);
    assert!((mp.principal_moments - V::new(ix, ix, 0.3 * vol * r * r)).amax() < 1e-15 * ix);
    // In a scene the body's position is that mass centre: resting on its base on a wall at
    // z = 0, the state sits H/4 above the wall (less the elastic overlap), its top at 3H/4.
    let mut s = Scene::<D3>::new();
    let mat = s.add_material(Material::GjkParticle(KnKsMat::default())).unwrap();
    let b = utils::superquadric(&s, Shape3::from(g.clone()), V::new(0.0, 0.0, 0.25 * hh), Quat::identity(), mat, 1.0)
        .unwrap();
    let bb = b.shape.aabb(&b.state.pos, &b.state.ori);
    assert!(bb.min.z.abs() < 1e-15, "bottom at {}", bb.min.z);
    // The rounded apex and rim: the kernel's apex and rim plus the margin.
    assert!((bb.max.z - (hh - m / sa + m)).abs() < 1e-15, "top at {}", bb.max.z);
    assert!((bb.max.x - (k.radius() + m)).abs() < 1e-15, "side at {}", bb.max.x);
}

/// A polyhedron with its face planes (unit outward normals), for the independent description.
fn planes_of(p: &ConvexPolyhedron) -> Vec<(V, f64)> {
    p.face_planes()
}

fn given_polyhedron(name: &'static str, p: &ConvexPolyhedron) -> Given {
    let verts = p.vertices().to_vec();
    let planes = planes_of(p);
    // Any ball inside serves the bound: the mass centre with its distance to the nearest face.
    let c = p.mass_centre();
    let rho = planes.iter().map(|(n, d)| d - n.dot(&c)).fold(f64::INFINITY, f64::min);
    assert!(rho > 0.0);
    let size = verts.iter().map(|v| v.norm()).fold(0.0, f64::max);
    Given {
        name,
        h: Box::new(move |n: &V| verts.iter().map(|v| v.dot(n)).fold(f64::NEG_INFINITY, f64::max)),
        normals: planes.iter().map(|(n, _)| *n).collect(),
        ball: (c, rho),
        size,
    }
}

#[test]
fn polyhedra_are_the_given_polyhedra_rounded() {
    let m = 0.05;
    // A box given by its corners: its erosion is the box of half-lengths − m.
    let h = V::new(0.3, 0.5, 0.7);
    let corners: Vec<V> = (0..8)
        .map(|i| {
            let s = |b: usize| if i & b != 0 { 1.0 } else { -1.0 };
            V::new(s(1) * h.x, s(2) * h.y, s(4) * h.z) + V::new(0.2, -0.1, 0.4)
        })
        .collect();
    let bx = ConvexPolyhedron::from_points(&corners).unwrap();
    let g = GjkParticle::new(GjkKernel::Polyhedron(bx.clone()), m).unwrap();
    let GjkKernel::Polyhedron(k) = g.kernel() else { panic!() };
    assert_eq!(k.num_vertices(), 8);
    for v in k.vertices() {
        let d = v - V::new(0.2, -0.1, 0.4);
        assert!((d.abs() - h.add_scalar(-m)).amax() < 1e-14, "kernel vertex {v:?}");
    }
    check_rounded(&g, m, &given_polyhedron("box polyhedron", &bx));
    // A regular octahedron |x| + |y| + |z| ≤ a: inradius a/√3, the kernel is the octahedron
    // |x| + |y| + |z| ≤ a − m√3 (vertices on the axes).
    let a = 0.8;
    let oct: Vec<V> = [V::x(), -V::x(), V::y(), -V::y(), V::z(), -V::z()].iter().map(|e| e * a).collect();
    let op = ConvexPolyhedron::from_points(&oct).unwrap();
    let (c, rin) = op.inscribed_ball();
    assert!(c.norm() < 1e-14 && (rin - a / 3f64.sqrt()).abs() < 1e-14, "{c:?} {rin}");
    let g = GjkParticle::new(GjkKernel::Polyhedron(op.clone()), m).unwrap();
    let GjkKernel::Polyhedron(k) = g.kernel() else { panic!() };
    assert_eq!(k.num_vertices(), 6);
    for v in k.vertices() {
        assert!((v.amax() - (a - m * 3f64.sqrt())).abs() < 1e-14 && (v.norm() - v.amax()).abs() < 1e-14, "{v:?}");
    }
    check_rounded(&g, m, &given_polyhedron("octahedron", &op));
    // A box with one corner cut off by a small triangle (legs 0.05 < 2m): the small face
    // vanishes under the erosion, the kernel is the eroded box less a smaller cut.
    let mut cut: Vec<V> = corners[..7].to_vec();
    let top = corners[7];
    cut.extend([top - V::x() * 0.05, top - V::y() * 0.05, top - V::z() * 0.05]);
    let cp = ConvexPolyhedron::from_points(&cut).unwrap();
    let g = GjkParticle::new(GjkKernel::Polyhedron(cp.clone()), m).unwrap();
    let GjkKernel::Polyhedron(k) = g.kernel() else { panic!() };
    assert_eq!(k.num_vertices(), 8, "the cut face vanishes: {:?}", k.vertices());
    let giv = given_polyhedron("cut box", &cp);
    // The six box faces survive: exact reach along them (the cut face is checked by (b) only).
    let mut box_only = given_polyhedron("cut box (box faces)", &cp);
    box_only.normals = box_normals();
    check_rounded(&g, m, &box_only);
    check_rounded(&g, m, &giv_without_faces(giv));
    // Random hulls (Section 7.5's rocks: points on a sphere), margins 1–5 % of the size.
    let mut rng = Pcg64::seed_from_u64(3);
    let mut done = 0;
    while done < 20 {
        let k = rng.random_range(8..40);
        let ext = V::new(rng.random_range(0.6..1.0), rng.random_range(0.6..1.0), rng.random_range(0.6..1.0));
        let pts: Vec<V> = (0..k).map(|_| random_unit(&mut rng).component_mul(&ext)).collect();
        let p = ConvexPolyhedron::from_points(&pts).unwrap();
        let m = rng.random_range(0.01..0.05);
        let (_, rin) = p.inscribed_ball();
        if rin <= m {
            continue;
        }
        let g = GjkParticle::new(GjkKernel::Polyhedron(p.clone()), m).unwrap();
        let giv = given_polyhedron("random hull", &p);
        // Faces whose inscribed circle exceeds m survive with their exact reach; smaller ones
        // may vanish. Check the reach along each face normal never exceeds the given one, and
        // equals it for the faces the kernel still has.
        let GjkKernel::Polyhedron(kern) = g.kernel() else { panic!() };
        let kernel_normals: Vec<V> = kern.face_planes().iter().map(|(n, _)| *n).collect();
        let surviving: Vec<V> =
            giv.normals.iter().copied().filter(|n| kernel_normals.iter().any(|kn| (kn - n).norm() < 1e-9)).collect();
        assert!(surviving.len() >= 4, "{} of {} faces survive", surviving.len(), giv.normals.len());
        let mut giv = giv;
        giv.normals = surviving;
        check_rounded(&g, m, &giv);
        // The mass properties are the given polyhedron's, in the frame of its vertices.
        assert_eq!(g.mass_properties(), p.mass_properties());
        done += 1;
    }
}

/// The same given shape, checked along random directions only.
fn giv_without_faces(mut g: Given) -> Given {
    g.normals.clear();
    g
}

#[test]
fn ball_is_the_given_ball() {
    let (r, m) = (0.4, 0.1);
    let g = GjkParticle::new(GjkKernel::Sphere(r), m).unwrap();
    assert_eq!(g.kernel(), &GjkKernel::Sphere(r - m));
    let mut rng = Pcg64::seed_from_u64(1);
    for _ in 0..100 {
        let n = random_unit(&mut rng);
        assert!((g.support(&n).dot(&n) - r).abs() < 1e-15);
    }
    assert!((g.bounding_radius().unwrap() - r).abs() < 1e-15);
    assert!((g.volume() - 4.0 / 3.0 * std::f64::consts::PI * r.powi(3)).abs() < 1e-15);
    // All margin: a point kernel.
    assert_eq!(GjkParticle::new(GjkKernel::Sphere(r), r).unwrap().kernel(), &GjkKernel::Sphere(0.0));
}

#[test]
fn mass_is_the_given_shapes() {
    // SudoDEM's Section 7.1 cube: GJKCuboid([0.005]*3, 0.0005), density 2650 → 2.65 g.
    let mut s = Scene::<D3>::new();
    let mat = s
        .add_material(Material::GjkParticle(KnKsMat {
            frict: FrictMat { density: 2650.0, ..FrictMat::default() },
            ..KnKsMat::default()
        }))
        .unwrap();
    let cube = GjkParticle::new(GjkKernel::Cuboid(Cuboid::new(V::repeat(0.005)).unwrap()), 0.0005).unwrap();
    assert!((cube.volume() - 1e-6).abs() < 1e-21);
    let b = utils::superquadric(&s, Shape3::from(cube.clone()), V::new(0.0, 0.0, 0.005), Quat::identity(), mat, 1.0)
        .unwrap();
    assert!((b.state.mass - 2.65e-3).abs() < 1e-18, "mass {}", b.state.mass);
    // I = m a²/6 for a cube of side a = 10 mm.
    let i = 2.65e-3 * 1e-4 / 6.0;
    assert!((b.state.inertia - V::repeat(i)).amax() < 1e-12 * i, "{:?}", b.state.inertia);
    // Its box and its bound are the rounded cube's: the outer size along the axes, the kernel's
    // corner plus the margin along the diagonals.
    let bb = b.shape.aabb(&b.state.pos, &b.state.ori);
    assert!(bb.min.z.abs() < 1e-17 && (bb.max.z - 0.01).abs() < 1e-17, "{bb:?}");
    let bound = 0.0045 * 3f64.sqrt() + 0.0005;
    assert!((cube.bounding_radius().unwrap() - bound).abs() < 1e-17);
    // The equivalent radius is the sphere of the given volume.
    assert!((cube.equivalent_radius().unwrap() - (0.75e-6 / std::f64::consts::PI).cbrt()).abs() < 1e-17);
    // Every kind: the given shape's volume whatever the margin.
    let vol = |k: GjkKernel, m: f64| GjkParticle::new(k, m).unwrap().volume();
    let pi = std::f64::consts::PI;
    let cyl = GjkKernel::Cylinder(Cylinder::new(0.3, 1.1).unwrap());
    assert!((vol(cyl.clone(), 0.1) - pi * 0.09 * 1.1).abs() < 1e-15 && vol(cyl.clone(), 0.1) == vol(cyl, 0.0));
    let cone = GjkKernel::Cone(Cone::new(0.3, 1.1).unwrap());
    assert!((vol(cone.clone(), 0.05) - pi * 0.09 * 1.1 / 3.0).abs() < 1e-15);
}

#[test]
fn with_kernel_is_the_inverse_of_new() {
    let m = 0.05;
    let kernels = [
        GjkKernel::Cuboid(Cuboid::new(V::new(0.2, 0.3, 0.4)).unwrap()),
        GjkKernel::Cylinder(Cylinder::new(0.2, 0.7).unwrap()),
        GjkKernel::Cone(Cone::new(0.3, 0.8).unwrap()),
        GjkKernel::Sphere(0.3),
        GjkKernel::Polyhedron(
            ConvexPolyhedron::from_points(&[
                V::new(0.0, 0.0, 0.0),
                V::new(1.0, 0.0, 0.1),
                V::new(0.2, 0.9, 0.0),
                V::new(0.3, 0.2, 0.8),
                V::new(0.6, 0.6, 0.5),
            ])
            .unwrap(),
        ),
    ];
    let mut rng = Pcg64::seed_from_u64(9);
    for k in kernels {
        let a = GjkParticle::with_kernel(k.clone(), m).unwrap();
        assert_eq!(a.kernel(), &k);
        let b = GjkParticle::new(a.given().clone(), m).unwrap();
        for _ in 0..200 {
            let n = random_unit(&mut rng);
            let (pa, pb) = (a.support(&n), b.support(&n));
            assert!((pa.dot(&n) - pb.dot(&n)).abs() < 1e-13, "{}: {pa:?} vs {pb:?}", k.name());
        }
        let (ma, mb) = (a.mass_properties(), b.mass_properties());
        assert!((ma.centre - mb.centre).norm() < 1e-13 && (ma.volume - mb.volume).abs() < 1e-13 * ma.volume);
    }
}

#[test]
fn too_large_margins_are_errors_naming_margin() {
    let err = |k: GjkKernel, m: f64| -> String {
        match GjkParticle::new(k, m) {
            Ok(_) => panic!("margin {m} accepted"),
            Err(e) => e.to_string(),
        }
    };
    let cub = GjkKernel::Cuboid(Cuboid::new(V::new(0.005, 0.004, 0.006)).unwrap());
    let e = err(cub.clone(), 0.004);
    assert!(e.starts_with("margin = 0.004") && e.contains("smallest half-extent = 0.004"), "{e}");
    assert!(GjkParticle::new(cub.clone(), 0.0039).is_ok());
    assert!(err(cub, -1e-4).starts_with("margin"));
    let cyl = GjkKernel::Cylinder(Cylinder::new(0.01, 0.004).unwrap());
    let e = err(cyl, 0.002);
    assert!(e.starts_with("margin = 0.002") && e.contains("half the height"), "{e}");
    let cone = Cone::new(0.3, 0.4).unwrap(); // inradius 0.3·0.4 / (0.3 + 0.5) = 0.15
    let e = err(GjkKernel::Cone(cone), 0.15);
    assert!(e.starts_with("margin = 0.15") && e.contains("inradius"), "{e}");
    assert!(GjkParticle::new(GjkKernel::Cone(cone), 0.149).is_ok());
    let oct: Vec<V> = [V::x(), -V::x(), V::y(), -V::y(), V::z(), -V::z()].to_vec();
    let op = GjkKernel::Polyhedron(ConvexPolyhedron::from_points(&oct).unwrap());
    let e = err(op.clone(), 0.6);
    assert!(e.starts_with("margin = 0.6") && e.contains("inradius of the polyhedron"), "{e}");
    assert!(GjkParticle::new(op, 0.57).is_ok());
    let e = err(GjkKernel::Sphere(0.01), 0.011);
    assert!(e.starts_with("margin = 0.011") && e.contains("radius"), "{e}");
    assert!(err(GjkKernel::Sphere(0.01), f64::NAN).starts_with("margin"));
}

//! Checkpoints: save at step k, load, run to step n gives bit-identical positions, velocities and
//! orientations to the straight run to n, for spheres, superellipsoids, poly-superellipsoids and
//! every GJK kernel with walls and facets; truncated, corrupted, newer-version and wrong-dimension
//! files give errors, never a scene.

use sudodem::checkpoint::{load, save, FORMAT_VERSION};
use sudodem::collider::BoundFunctor;
use sudodem::prelude::*;
use sudodem::shape::{Cone, ConvexPolyhedron, Cuboid, Cylinder, GjkKernel, GjkParticle};
use sudodem::utils;

fn knks(kind: fn(KnKsMat) -> Material) -> Material {
    kind(KnKsMat {
        frict: FrictMat { friction_angle: 0.4, density: 2650.0, betan: 0.2, betas: 0.2, ..FrictMat::default() },
        kn: 1e5,
        ks: 7e4,
    })
}

/// A box of walls with a facet ramp, and a heap of every shape falling into it.
fn scene() -> Scene<D3> {
    let mut s = Scene::<D3>::new();
    let m = s.add_material(knks(Material::GjkParticle)).unwrap();
    let rol = s.add_material(Material::RolFrict(RolFrictMat { kn: 1e5, ks: 7e4, ..RolFrictMat::default() })).unwrap();
    s.add_body(utils::wall3(0.0, 2, 1, m).unwrap()).unwrap();
    for (pos, axis, sense) in [(-0.15, 0, 1), (0.15, 0, -1), (-0.15, 1, 1), (0.15, 1, -1)] {
        s.add_body(utils::wall3(pos, axis, sense, m).unwrap()).unwrap();
    }
    let v = |x: Real, y: Real, z: Real| Vec3::new(x, y, z);
    s.add_body(utils::facet([v(-0.15, -0.15, 0.05), v(0.15, -0.15, 0.05), v(-0.15, 0.15, 0.12)], m).unwrap()).unwrap();
    let mut k = 0;
    let mut place = |s: &mut Scene<D3>, shape: Shape3, mat: usize| {
        let (i, j, l) = (k % 3, (k / 3) % 3, k / 9);
        k += 1;
        let pos = v(-0.08 + 0.08 * i as Real, -0.08 + 0.08 * j as Real, 0.2 + 0.07 * l as Real);
        let ori = Quat::from_euler_angles(0.3 * k as Real, 0.7, -0.2 * k as Real);
        let mut b = utils::superquadric(s, shape, pos, ori, mat, 1.0).unwrap();
        b.state.vel = v(0.1 * (k % 3) as Real, -0.05, 0.0);
        b.state.ang_vel = v(1.0, -2.0, 0.5 * k as Real);
        s.add_body(b).unwrap();
    };
    let pts: Vec<Vec3> = (0..10)
        .map(|i| {
            let a = i as Real * 2.399963;
            let z = 1.0 - 2.0 * (i as Real + 0.5) / 10.0;
            let r = (1.0 - z * z).sqrt();
            v(0.03 * r * a.cos(), 0.03 * r * a.sin(), 0.03 * z)
        })
        .collect();
    let kernels = [
        GjkKernel::Polyhedron(ConvexPolyhedron::from_points(&pts).unwrap()),
        GjkKernel::Cuboid(Cuboid::new(v(0.02, 0.015, 0.025)).unwrap()),
        GjkKernel::Cylinder(Cylinder::new(0.015, 0.04).unwrap()),
        GjkKernel::Cone(Cone::new(0.02, 0.04).unwrap()),
        GjkKernel::Sphere(0.02),
    ];
    for kern in kernels {
        place(&mut s, Shape3::from(GjkParticle::new(kern, 0.002).unwrap()), m);
    }
    place(&mut s, Shape3::from(Superellipsoid::new(0.03, 0.02, 0.025, 0.5, 1.4).unwrap()), m);
    place(&mut s, Shape3::from(Superellipsoid::new(0.025, 0.025, 0.025, 1.0, 1.0).unwrap()), m);
    place(
        &mut s,
        Shape3::from(PolySuperellipsoid::new([0.03, 0.015], [0.02, 0.025], [0.02, 0.03], 0.6, 1.2).unwrap()),
        m,
    );
    for i in 0..4 {
        s.add_body(utils::sphere(&s, [-0.05 + 0.03 * i as Real, 0.05, 0.45], 0.015, rol).unwrap()).unwrap();
    }
    s.add_engine(Engine::ForceResetter);
    s.add_engine(Engine::Collider(InsertionSortCollider::new(
        vec![
            BoundFunctor(ShapeKind::GjkParticle),
            BoundFunctor(ShapeKind::Superellipsoid),
            BoundFunctor(ShapeKind::PolySuperellipsoid),
            BoundFunctor(ShapeKind::Sphere),
            BoundFunctor(ShapeKind::Wall),
            BoundFunctor(ShapeKind::Facet),
        ],
        0.005,
    )));
    s.add_engine(Engine::InteractionLoop(InteractionLoop::new(
        vec![
            GeomFunctor::WallGjkParticle,
            GeomFunctor::WallSuperquadrics,
            GeomFunctor::WallPolySuperellipsoid,
            GeomFunctor::WallSphere,
            GeomFunctor::FacetGjkParticle,
            GeomFunctor::FacetSphere,
            GeomFunctor::FacetSuperquadrics,
            GeomFunctor::FacetPolySuperellipsoid,
            GeomFunctor::GjkParticle,
            GeomFunctor::Superquadrics(Algorithm::Hybrid),
            GeomFunctor::PolySuperellipsoid(Algorithm::Hybrid),
            GeomFunctor::SphereSphere,
        ],
        vec![PhysFunctor::GjkParticle],
        vec![LawFunctor::GjkParticle],
    )));
    s.add_engine(Engine::Newton(NewtonIntegrator::new(0.2, [0.0, 0.0, -9.81])));
    s.dt = 2e-5;
    s
}

fn state_bits(s: &Scene<D3>) -> Vec<u64> {
    let mut v = vec![];
    for b in &s.bodies {
        let st = &b.state;
        for x in st.pos.iter().chain(st.vel.iter()).chain(st.ang_vel.iter()).chain(st.ori.coords.iter()) {
            v.push(x.to_bits());
        }
    }
    v
}

#[test]
fn save_load_continue_is_bit_identical() {
    let (k, n) = (30000, 36000);
    let mut straight = scene();
    for _ in 0..k {
        straight.step().unwrap();
    }
    let real = straight.interactions.list.iter().filter(|i| i.geom().is_some()).count();
    assert!(real >= 8, "the heap must be in contact at the checkpoint ({real} contacts)");
    let bytes = save(&straight, b"driver state").unwrap();
    let at_checkpoint = state_bits(&straight);
    for _ in k..n {
        straight.step().unwrap();
    }
    let (mut restarted, extra) = load::<D3>(&bytes).unwrap();
    assert_eq!(extra, b"driver state");
    assert_eq!(restarted.iter, k as u64);
    for _ in k..n {
        restarted.step().unwrap();
    }
    assert_eq!(restarted.iter, straight.iter);
    assert_eq!(restarted.time.to_bits(), straight.time.to_bits());
    let (a, b) = (state_bits(&straight), state_bits(&restarted));
    let differing = a.iter().zip(&b).filter(|(x, y)| x != y).count();
    assert_eq!(differing, 0, "{differing} of {} state words differ after the restart", a.len());
    // The run moved on between the checkpoint and n (so the comparison is not trivial): most
    // state words changed after the checkpoint.
    let changed = a.iter().zip(&at_checkpoint).filter(|(x, y)| x != y).count();
    assert!(changed > a.len() / 2, "only {changed} of {} state words changed after the checkpoint", a.len());
    eprintln!("checkpoint of {} bodies, {real} contacts: {} bytes", straight.bodies.len(), bytes.len());
}

#[test]
fn bad_files_are_errors() {
    let mut s = scene();
    for _ in 0..200 {
        s.step().unwrap();
    }
    let bytes = save(&s, &[]).unwrap();
    assert!(load::<D3>(&bytes).is_ok());
    let msg = |r: Result<(Scene<D3>, Vec<u8>), SimError>| r.err().map(|e| e.to_string()).unwrap_or_default();
    // Truncated anywhere.
    for cut in [0, 10, 24, 25, bytes.len() / 2, bytes.len() - 1] {
        let m = msg(load::<D3>(&bytes[..cut]));
        assert!(m.contains("corrupted") || m.contains("not a sudodem checkpoint"), "cut at {cut}: {m}");
    }
    // A flipped bit in the payload.
    let mut bad = bytes.clone();
    let i = bad.len() - 100;
    bad[i] ^= 0x10;
    assert!(msg(load::<D3>(&bad)).contains("checksum"));
    // A newer format.
    let mut newer = bytes.clone();
    newer[8..12].copy_from_slice(&(FORMAT_VERSION + 1).to_le_bytes());
    assert!(msg(load::<D3>(&newer)).contains("newer sudodem"));
    // The other dimension.
    assert!(msg(load::<D2>(&bytes).map(|_| (Scene::<D3>::new(), vec![]))).contains("3D scene"));
    // Not a checkpoint at all.
    assert!(msg(load::<D3>(b"hello, this is not a checkpoint file at all")).contains("not a sudodem"));
}

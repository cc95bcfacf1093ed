//! Flexible membranes ([`sudodem::fem`], `FEMdriver`): a sphere resting on one fixed triangle
//! loads its nodes by the barycentric coordinates of the contact point; a closed spherical
//! membrane under internal pressure reaches the radius of the analytic equibiaxial solution; a
//! ball bouncing on a drum without damping conserves the total energy (particle, contact, nodes,
//! membrane strain); every particle shape comes to rest on a drum with its weight carried by the
//! fixed rim; 1 vs 2 threads and a checkpoint round trip are bit-identical.

use sudodem::collider::BoundFunctor;
use sudodem::engine::FemDriver;
use sudodem::fem::{add_membrane, Mesh};
use sudodem::prelude::*;

const G: Real = 9.81;

fn rolfrict(s: &mut Scene<D3>, kn: Real, density: Real, phi: Real) -> usize {
    let frict = FrictMat { friction_angle: phi, density, ..Default::default() };
    let m = RolFrictMat { frict, kn, ks: 0.5 * kn, ..Default::default() };
    s.add_material(Material::RolFrict(m)).unwrap()
}

fn engines(s: &mut Scene<D3>, driver: FemDriver, newton_damping: Real, kinds: Vec<ShapeKind>) {
    let mut bf = vec![BoundFunctor(ShapeKind::TriElement)];
    bf.extend(kinds.into_iter().map(BoundFunctor));
    s.add_engine(Engine::ForceResetter);
    s.add_engine(Engine::Collider(InsertionSortCollider::new(bf, -0.2)));
    s.add_engine(Engine::InteractionLoop(InteractionLoop::new(
        vec![
            GeomFunctor::TriElementSphere,
            GeomFunctor::TriElementPolySuperellipsoid,
            GeomFunctor::TriElementSuperquadrics,
            GeomFunctor::TriElementGjkParticle,
        ],
        vec![
            PhysFunctor::RolFrict,
            PhysFunctor::Membrane(sudodem::material::MaterialKind::PolySuperellipsoid, Real::NAN),
            PhysFunctor::Membrane(sudodem::material::MaterialKind::Superquadrics, Real::NAN),
            PhysFunctor::Membrane(sudodem::material::MaterialKind::GjkParticle, Real::NAN),
        ],
        vec![LawFunctor::CundallStrack],
    )));
    s.add_engine(Engine::Fem(Box::new(driver)));
    s.add_engine(Engine::Newton(NewtonIntegrator::new(newton_damping, [0.0, 0.0, -G])));
}

fn driver(young: Real, nu: Real, thickness: Real, damping: Real, g: bool) -> FemDriver {
    FemDriver::new(young, nu, thickness, damping, [0.0, 0.0, if g { -G } else { 0.0 }])
}

/// Block every node on the rim of the square [−a, a]² (z = 0).
fn clamp_rim(s: &mut Scene<D3>, a: Real) {
    for n in &mut s.fem.nodes {
        if (n.pos.x.abs() - a).abs() < 1e-9 || (n.pos.y.abs() - a).abs() < 1e-9 {
            n.blocked = 0b111;
        }
    }
}

#[test]
fn a_resting_sphere_loads_the_nodes_by_its_barycentric_coordinates() {
    let mut s: Scene<D3> = Scene::new();
    let mm = rolfrict(&mut s, 1e5, 1000.0, 0.5);
    let x = [Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.0)];
    let mesh = Mesh { nodes: x.to_vec(), triangles: vec![[0, 1, 2]] };
    add_membrane(&mut s, &mesh, mm, 0.0).unwrap();
    for n in &mut s.fem.nodes {
        n.blocked = 0b111;
    }
    // the sphere's contact point above barycentric (0.5, 0.3, 0.2)
    let p = x[0] * 0.5 + x[1] * 0.3 + x[2] * 0.2;
    let r = 0.05;
    let id = s.add_sphere(p + Vec3::new(0.0, 0.0, r), r, mm).unwrap();
    engines(&mut s, driver(1e6, 0.3, 1e-3, 0.2, false), 0.5, vec![ShapeKind::Sphere]);
    s.dt = 2e-5;
    s.run(20_000).unwrap();
    let w = s.bodies[id.0].state.mass * G;
    let st = &s.bodies[id.0].state;
    assert!(st.vel.norm() < 1e-6, "not at rest: {:?}", st.vel);
    // static overlap m g / kn
    assert!((st.pos.z - (r - w / 1e5)).abs() < 1e-9, "z = {}", st.pos.z);
    for (k, l) in [0.5, 0.3, 0.2].into_iter().enumerate() {
        let f = s.fem.node_forces[k];
        assert!((f.z + l * w).abs() < 1e-9 * w, "node {k}: {:?} vs {}", f, -l * w);
        assert!(f.x.abs() < 1e-9 && f.y.abs() < 1e-9);
    }
}

/// An icosphere of `level` subdivisions of radius `r` (outward normals).
fn icosphere(r: Real, level: usize) -> Mesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut v: Vec<Vec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(a, b, c)| Vec3::new(a, b, c).normalize())
    .collect();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..level {
        let mut mid = std::collections::HashMap::new();
        let mut m = |a: u32, b: u32, v: &mut Vec<Vec3>| -> u32 {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                v.push(((v[a as usize] + v[b as usize]) * 0.5).normalize());
                (v.len() - 1) as u32
            })
        };
        let mut g = vec![];
        for [a, b, c] in f {
            let (ab, bc, ca) = (m(a, b, &mut v), m(b, c, &mut v), m(c, a, &mut v));
            g.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        f = g;
    }
    Mesh { nodes: v.into_iter().map(|p| p * r).collect(), triangles: f }
}

#[test]
fn a_pressurised_spherical_membrane_reaches_the_equibiaxial_radius() {
    // Equilibrium of a thin sphere: tension per length T = p R / 2 = σ t with R = λ R₀ and the
    // equibiaxial Saint Venant–Kirchhoff stress σ = E/(1 − ν) (λ² − 1)/2 (Cauchy = PK2 at
    // constant thickness): E t (λ² − 1) / (1 − ν) = p λ R₀.
    let (r0, young, nu, t, p) = (0.5, 1e6, 0.3, 1e-3, 400.0);
    let mut s: Scene<D3> = Scene::new();
    let mm = rolfrict(&mut s, 1e5, 1000.0, 0.5);
    let mesh = icosphere(r0, 3);
    let (_, elems) = add_membrane(&mut s, &mesh, mm, 0.0).unwrap();
    for &e in &elems {
        if let Shape3::TriElement(t) = &mut s.bodies[e].shape {
            t.surf_load = -p; // a pressure from inside (normals point out)
        }
    }
    engines(&mut s, driver(young, nu, t, 0.3, false), 0.2, vec![]);
    let d = FemDriver::new(young, nu, t, 0.0, [0.0; 3]);
    let dt_crit = d.critical_dt(&s.bodies, &s.materials, &s.fem).unwrap();
    s.dt = 0.3 * dt_crit;
    s.energy.enabled = true;
    s.run(12_000).unwrap();
    // the pressure's work went into strain energy, kinetic energy and the damping
    let e = s.energies();
    let get = |k: &str| e.iter().find(|x| x.0 == k).unwrap().1;
    let (w, el) = (-get("surfLoadWork"), get("elastFEM"));
    let total: Real = e.iter().map(|x| x.1).sum();
    assert!(w > el && el > 0.0, "work {w}, strain energy {el}");
    // measured 3.1e-5
    assert!(total.abs() < 1e-4 * w, "energy balance off by {total} of the load's work {w}");
    let k = young * t / ((1.0 - nu) * p * r0);
    // k (λ² − 1) = λ  →  λ = (1 + √(1 + 4k²)) / (2k)
    let lam = (1.0 + (1.0 + 4.0 * k * k).sqrt()) / (2.0 * k);
    let centre: Vec3 = s.fem.nodes.iter().map(|n| n.pos).sum::<Vec3>() / s.fem.nodes.len() as Real;
    let mean_r = s.fem.nodes.iter().map(|n| (n.pos - centre).norm()).sum::<Real>() / s.fem.nodes.len() as Real;
    let vmax = s.fem.nodes.iter().map(|n| n.vel.norm()).fold(0.0, Real::max);
    assert!(vmax < 1e-4, "not settled: {vmax}");
    // the faceted sphere (642 nodes): measured −2.8e-4
    assert!((mean_r / (lam * r0) - 1.0).abs() < 5e-3, "R = {mean_r}, analytic {} (λ = {lam})", lam * r0);
    assert!(lam - 1.0 > 0.05, "the test must stretch the membrane (λ = {lam})");
    // the sphere stays round: every node within 1 % of the mean radius
    for n in &s.fem.nodes {
        assert!(((n.pos - centre).norm() / mean_r - 1.0).abs() < 1e-2);
    }
}

/// A square drum [−a, a]² of `n × n` cells, rim clamped.
fn drum(s: &mut Scene<D3>, a: Real, n: usize, mat: usize, half_thick: Real) -> Vec<usize> {
    let mesh =
        Mesh::parallelogram(Vec3::new(-a, -a, 0.0), Vec3::new(2.0 * a, 0.0, 0.0), Vec3::new(0.0, 2.0 * a, 0.0), n, n)
            .unwrap();
    let (_, elems) = add_membrane(s, &mesh, mat, half_thick).unwrap();
    clamp_rim(s, a);
    elems
}

#[test]
fn a_ball_bouncing_on_a_drum_conserves_energy_without_damping() {
    let mut s: Scene<D3> = Scene::new();
    let mm = rolfrict(&mut s, 2e4, 1000.0, 0.3);
    drum(&mut s, 0.3, 12, mm, 0.0);
    let id = s.add_sphere(Vec3::new(0.013, -0.021, 0.08), 0.04, mm).unwrap();
    s.bodies[id.0].state.vel = Vec3::new(0.3, 0.1, -1.0);
    engines(&mut s, driver(2e5, 0.3, 1e-3, 0.0, true), 0.0, vec![ShapeKind::Sphere]);
    s.energy.enabled = true;
    s.dt = 2e-5;
    let total = |s: &Scene<D3>| s.energies().iter().map(|e| e.1).sum::<Real>();
    let e0 = total(&s);
    let mut max_fem: Real = 0.0;
    let mut max_dev: Real = 0.0;
    let mut touched = false;
    for _ in 0..100 {
        s.run(100).unwrap();
        let e = s.energies();
        let get = |k: &str| e.iter().find(|x| x.0 == k).unwrap().1;
        max_fem = max_fem.max(get("elastFEM"));
        touched |= get("elastPotential") > 0.0;
        max_dev = max_dev.max((total(&s) - e0).abs());
    }
    let ek0 = 0.5 * s.bodies[id.0].state.mass * 1.1;
    assert!(
        touched && max_fem > 0.05 * ek0,
        "the ball must load the membrane (max strain energy {max_fem}, KE0 {ek0})"
    );
    // measured 3.7e-3 of KE0, halving with dt (the first-order error of the half-step velocities)
    assert!(max_dev < 5e-3 * ek0, "energy drift {max_dev} of the initial kinetic energy {ek0}");
}

fn settle_on_drum(shape: Option<Shape3>) -> (Scene<D3>, usize) {
    let mut s: Scene<D3> = Scene::new();
    let mm = rolfrict(&mut s, 1e5, 1000.0, 0.5);
    drum(&mut s, 0.25, 10, mm, 0.002);
    let pm = {
        let frict = FrictMat { friction_angle: 0.5, density: 2000.0, ..Default::default() };
        s.add_material(Material::PolySuperellipsoid(KnKsMat { frict, kn: 1e5, ks: 5e4 })).unwrap()
    };
    let kinds;
    let id = match shape {
        None => {
            let m = rolfrict(&mut s, 1e5, 2000.0, 0.5);
            kinds = vec![ShapeKind::Sphere];
            s.add_sphere(Vec3::new(0.003, 0.005, 0.045), 0.04, m).unwrap().0
        }
        Some(sh) => {
            kinds = vec![sh.kind()];
            let q = Quat::from_euler_angles(0.3, 0.2, 0.1);
            let b = sudodem::utils::superquadric(&s, sh, Vec3::new(0.003, 0.005, 0.06), q, pm, 1.0).unwrap();
            s.add_body(b).unwrap().0
        }
    };
    engines(&mut s, driver(1e6, 0.3, 1e-3, 0.5, true), 0.5, kinds);
    s.dt = 2e-5;
    (s, id)
}

#[test]
fn every_shape_rests_on_a_drum_with_its_weight_on_the_rim() {
    use sudodem::shape::{Cuboid, GjkKernel, GjkParticle};
    let shapes: Vec<(&str, Option<Shape3>)> = vec![
        ("sphere", None),
        ("superellipsoid", Some(Shape3::from(Superellipsoid::new(0.05, 0.04, 0.03, 0.7, 1.2).unwrap()))),
        (
            "poly-superellipsoid",
            Some(Shape3::from(PolySuperellipsoid::new([0.05, 0.04], [0.04, 0.035], [0.03, 0.025], 0.8, 1.1).unwrap())),
        ),
        (
            "GJK cuboid",
            Some(Shape3::from(
                GjkParticle::new(GjkKernel::Cuboid(Cuboid::new(Vec3::new(0.04, 0.03, 0.025)).unwrap()), 0.004).unwrap(),
            )),
        ),
    ];
    for (name, sh) in shapes {
        let (mut s, id) = settle_on_drum(sh);
        s.run(100_000).unwrap();
        let st = &s.bodies[id].state;
        assert!(st.vel.norm() < 1e-4, "{name}: not at rest, v = {:?}", st.vel);
        let m_nodes: Real = s.fem.nodes.iter().map(|n| n.mass).sum();
        let w = (st.mass + m_nodes) * G;
        let rim: Real =
            s.fem.nodes.iter().zip(&s.fem.node_forces).filter(|(n, _)| n.blocked != 0).map(|(_, f)| f.z).sum();
        let free: Vec3 =
            s.fem.nodes.iter().zip(&s.fem.node_forces).filter(|(n, _)| n.blocked == 0).map(|(_, f)| *f).sum();
        // the rim carries the particle and the membrane (the rim nodes' own weight is in their
        // forces too); the free nodes balance
        assert!((rim + w).abs() < 2e-3 * w, "{name}: rim {rim} vs weight {w}");
        assert!(free.norm() < 2e-3 * w, "{name}: free nodes unbalanced by {free:?}");
        // it sank into the drum: the membrane below it moved down
        let zmin = s.fem.nodes.iter().map(|n| n.pos.z).fold(Real::INFINITY, Real::min);
        assert!(zmin < -0.005, "{name}: the drum did not deflect ({zmin})");
        assert!(st.pos.z > zmin, "{name}: fell through the membrane");
    }
}

#[test]
fn membranes_are_bit_identical_across_threads_and_checkpoints() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let (mut s, _) = settle_on_drum(None);
            s.run(1500).unwrap();
            s
        })
    };
    let (a, b) = (run(1), run(2));
    let key = |s: &Scene<D3>| {
        let mut v: Vec<u64> = s
            .fem
            .nodes
            .iter()
            .flat_map(|n| n.pos.iter().chain(n.vel.iter()).map(|x| x.to_bits()).collect::<Vec<_>>())
            .collect();
        v.extend(s.bodies.iter().flat_map(|b| b.state.pos.iter().map(|x| x.to_bits()).collect::<Vec<_>>()));
        v
    };
    assert_eq!(key(&a), key(&b), "1 vs 2 threads differ");
    // save at 1500, continue to 2500; load the file and continue as well
    let bytes = a.to_checkpoint().unwrap();
    let mut straight = a;
    straight.run(1000).unwrap();
    let mut loaded = Scene::<D3>::from_checkpoint(&bytes).unwrap();
    loaded.run(1000).unwrap();
    assert_eq!(key(&straight), key(&loaded), "checkpoint round trip differs");
}

#[test]
fn bad_membrane_input_is_named() {
    let mut s: Scene<D3> = Scene::new();
    let mm = rolfrict(&mut s, 1e5, 1000.0, 0.5);
    drum(&mut s, 0.25, 2, mm, 0.0);
    engines(&mut s, driver(0.0, 0.3, 1e-3, 0.2, true), 0.2, vec![]);
    s.dt = 1e-5;
    let e = s.run(1).unwrap_err().to_string();
    assert!(e.contains("FEMdriver.young"), "{e}");
    // a triangle naming a node that does not exist
    let e = sudodem::utils::tri_element(&s.fem, [0, 1, 999], mm, 0.0).unwrap_err().to_string();
    assert!(e.contains("node 999"), "{e}");
    // FEMdriver before InteractionLoop
    let mut s2: Scene<D3> = Scene::new();
    let m2 = rolfrict(&mut s2, 1e5, 1000.0, 0.5);
    drum(&mut s2, 0.25, 2, m2, 0.0);
    s2.add_engine(Engine::Fem(Box::new(driver(1e6, 0.3, 1e-3, 0.2, true))));
    s2.add_engine(Engine::InteractionLoop(InteractionLoop::new(vec![], vec![], vec![])));
    s2.dt = 1e-5;
    let e = s2.run(1).unwrap_err().to_string();
    assert!(e.contains("must come after InteractionLoop"), "{e}");
}

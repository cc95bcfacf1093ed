//! Results must not depend on the number of worker threads: the same scene run on 1 and on 2
//! threads gives bit-identical states. The scene is large enough (2000 spheres, tens of
//! thousands of interactions) for the parallel paths of the interaction loop (≥ 512
//! interactions), the force assembly and the integrator / collider (≥ 1024 bodies) to run.
//! Both runs are in one test because the thread pool is global; once with the linear law, once
//! with Hertz–Mindlin.

use sudodem::collider::BoundFunctor;
use sudodem::law::hertz::MindlinParams;
use sudodem::law::{GeomFunctor, HertzFamily, LawFunctor, PhysFunctor};
use sudodem::prelude::*;

struct Rng(u64);
impl Rng {
    fn sym(&mut self) -> Real {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as Real / (1u64 << 53) as Real * 2.0 - 1.0
    }
}

const R: Real = 0.01;
const NX: usize = 10;
const NY: usize = 10;
const NZ: usize = 20;

fn build(hertz: bool) -> Scene<D3> {
    let mut s: Scene<D3> = Scene::new();
    let linear = Material::RolFrict(RolFrictMat {
        kn: 1e5,
        ks: 5e4,
        frict: FrictMat { friction_angle: 0.5, density: 2500.0, betan: 0.2, betas: 0.1, ..Default::default() },
        alpha_kr: 1.0,
        eta_roll: 0.5,
        ..Default::default()
    });
    let elastic = Material::Frict(FrictMat {
        young: 1e8,
        poisson: 0.3,
        friction_angle: 0.5,
        density: 2500.0,
        betan: 0.0,
        betas: 0.0,
    });
    let mat = s.add_material(if hertz { elastic } else { linear }).unwrap();
    let sp = 2.1 * R;
    let lx = NX as Real * sp + 0.2 * R;
    let ly = NY as Real * sp + 0.2 * R;
    for (pos, axis, sense) in [(0.0, 0, 1), (lx, 0, -1), (0.0, 1, 1), (ly, 1, -1), (0.0, 2, 1)] {
        s.add_body(sudodem::utils::wall3(pos, axis, sense, mat).unwrap()).unwrap();
    }
    let mut rng = Rng(2024);
    for k in 0..NZ {
        for j in 0..NY {
            for i in 0..NX {
                let c = [
                    0.1 * R + sp * (i as Real + 0.5) + 0.02 * R * rng.sym(),
                    0.1 * R + sp * (j as Real + 0.5) + 0.02 * R * rng.sym(),
                    sp * (k as Real + 0.5) + 0.02 * R * rng.sym(),
                ];
                let mut b = sudodem::utils::sphere(&s, c, R, mat).unwrap();
                b.state.vel = Vec3::new(rng.sym(), rng.sym(), rng.sym()) * 0.5;
                b.state.ang_vel = Vec3::new(rng.sym(), rng.sym(), rng.sym()) * 20.0;
                s.add_body(b).unwrap();
            }
        }
    }
    s.add_engine(Engine::ForceResetter);
    s.add_engine(Engine::Collider(InsertionSortCollider::new(
        vec![BoundFunctor(ShapeKind::Sphere), BoundFunctor(ShapeKind::Wall)],
        -0.5,
    )));
    s.add_engine(Engine::InteractionLoop(InteractionLoop::new(
        vec![GeomFunctor::SphereSphere, GeomFunctor::WallSphere],
        vec![if hertz {
            let p = MindlinParams { betan: Some(0.2), betas: Some(0.1), krot: 1e-3, ktwist: 1e-3, eta: 0.5 };
            PhysFunctor::HertzMindlin(HertzFamily::Frict, p)
        } else {
            PhysFunctor::RolFrict
        }],
        vec![if hertz {
            LawFunctor::Mindlin { include_moment: true }
        } else {
            LawFunctor::RollingResistance { use_rolling_resistance: true }
        }],
    )));
    s.add_engine(Engine::Newton(NewtonIntegrator::new(0.2, [0.0, 0.0, -9.81])));
    s.dt = 2e-5;
    s
}

/// Every f64 of the state (bodies and interactions) as bits.
fn fingerprint(s: &Scene<D3>) -> Vec<u64> {
    let mut v = vec![];
    for b in &s.bodies {
        let st = &b.state;
        for x in st.pos.iter().chain(st.vel.iter()).chain(st.ang_vel.iter()) {
            v.push(x.to_bits());
        }
        for x in st.ori.coords.iter() {
            v.push(x.to_bits());
        }
    }
    for i in &s.interactions.list {
        v.push(((i.id1 as u64) << 32) | i.id2 as u64);
        if let Some(c) = &i.contact {
            for x in c.phys.shear_force.iter().chain(c.geom.normal.iter()) {
                v.push(x.to_bits());
            }
        }
    }
    // (the forces and torques the last step assembled on every body)
    for (f, t) in &s.forces.fb {
        for x in f.iter().chain(t.iter()) {
            v.push(x.to_bits());
        }
    }
    v
}

struct RunResult {
    fp: Vec<u64>,
    pos_vel: Vec<[u64; 6]>,
    n_inter: usize,
    n_real: usize,
}

fn run(threads: usize, steps: u64, hertz: bool) -> RunResult {
    sudodem::parallel::set_num_threads(threads).expect("thread count");
    assert_eq!(sudodem::parallel::num_threads(), threads);
    let mut s = build(hertz);
    let t0 = std::time::Instant::now();
    s.run(steps).unwrap();
    eprintln!(
        "{threads} thread(s): {steps} steps in {:?}, {} interactions ({} real)",
        t0.elapsed(),
        s.interactions.len(),
        s.interactions.count_real()
    );
    RunResult {
        fp: fingerprint(&s),
        pos_vel: s
            .bodies
            .iter()
            .map(|b| {
                let (p, v) = (b.state.pos, b.state.vel);
                [p.x.to_bits(), p.y.to_bits(), p.z.to_bits(), v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]
            })
            .collect(),
        n_inter: s.interactions.len(),
        n_real: s.interactions.count_real(),
    }
}

#[test]
fn one_and_two_threads_bit_identical() {
    for hertz in [false, true] {
        compare(hertz);
    }
}

/// The linear law with rolling resistance, or Hertz–Mindlin with rolling and twisting moments.
fn compare(hertz: bool) {
    let steps = 1000;
    let a = run(1, steps, hertz);
    let b = run(2, steps, hertz);
    assert!(a.pos_vel.len() >= 2000);
    assert!(a.n_inter >= 512, "too few interactions ({}) for the parallel path", a.n_inter);
    assert!(a.n_real >= 100, "too few real contacts ({})", a.n_real);
    assert_eq!(a.n_inter, b.n_inter);
    assert_eq!(a.n_real, b.n_real);
    let diff = a.pos_vel.iter().zip(&b.pos_vel).position(|(x, y)| x != y);
    assert!(diff.is_none(), "body #{} differs between 1 and 2 threads", diff.unwrap());
    assert_eq!(a.fp.len(), b.fp.len());
    let d = a.fp.iter().zip(&b.fp).filter(|(x, y)| x != y).count();
    assert_eq!(d, 0, "{d} numbers of the state differ between 1 and 2 threads");
}

//! Scene S1 "spheres-10k" (see bench/README.md): reading the settled state and building the
//! scene. Shared by `benches/step.rs` and `examples/s1_bench.rs`.

use std::io::{BufRead, BufReader};

use sudodem::collider::BoundFunctor;
use sudodem::law::{GeomFunctor, LawFunctor, PhysFunctor};
use sudodem::prelude::*;

pub const L: Real = 0.24;
pub const DEFAULT_STATE: &str = "/work/shared/bench/data/s1_settled_state.txt.gz";

/// Read `id x y z radius vx vy vz wx wy wz` rows (ids 0.. in order) from a .txt or .txt.gz file.
pub fn read_state(path: &str) -> Vec<[Real; 10]> {
    let f = std::fs::File::open(path).unwrap_or_else(|e| panic!("cannot open {path}: {e}"));
    let rd: Box<dyn BufRead> = if path.ends_with(".gz") {
        Box::new(BufReader::new(flate2::read::GzDecoder::new(f)))
    } else {
        Box::new(BufReader::new(f))
    };
    rd.lines()
        .map(|l| l.expect("read error"))
        .filter(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .map(|l| {
            let a: Vec<Real> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            assert_eq!(a.len(), 11, "expected 11 columns: {l}");
            let mut r = [0.0; 10];
            r.copy_from_slice(&a[1..]);
            r
        })
        .collect()
}

/// S1: the 5 walls (ids 0..5), then the spheres with their velocities, the engines, dt.
pub fn build(rows: &[[Real; 10]]) -> Scene<D3> {
    let mut s: Scene<D3> = Scene::new();
    let mat = s
        .add_material(Material::RolFrict(RolFrictMat {
            kn: 1e5,
            ks: 7e4,
            frict: FrictMat {
                friction_angle: (0.5 as Real).atan(),
                density: 2650.0,
                betan: 0.0,
                betas: 0.0,
                ..Default::default()
            },
            ..Default::default()
        }))
        .unwrap();
    for (pos, axis, sense) in [(0.0, 2, 1), (0.0, 0, 1), (L, 0, -1), (0.0, 1, 1), (L, 1, -1)] {
        s.add_body(sudodem::utils::wall3(pos, axis, sense, mat).unwrap()).unwrap();
    }
    for r in rows {
        let mut b = sudodem::utils::sphere(&s, [r[0], r[1], r[2]], r[3], mat).unwrap();
        b.state.vel = Vec3::new(r[4], r[5], r[6]);
        b.state.ang_vel = Vec3::new(r[7], r[8], r[9]);
        s.add_body(b).unwrap();
    }
    s.add_engine(Engine::ForceResetter);
    s.add_engine(Engine::Collider(InsertionSortCollider::new(
        vec![BoundFunctor(ShapeKind::Sphere), BoundFunctor(ShapeKind::Wall)],
        -0.5,
    )));
    s.add_engine(Engine::InteractionLoop(InteractionLoop::new(
        vec![GeomFunctor::SphereSphere, GeomFunctor::WallSphere],
        vec![PhysFunctor::RolFrict],
        vec![LawFunctor::RollingResistance { use_rolling_resistance: false }],
    )));
    s.add_engine(Engine::Newton(NewtonIntegrator::new(0.3, [0.0, 0.0, -9.81])));
    s.dt = 1e-5;
    s
}

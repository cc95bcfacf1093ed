//! Scene S1 "spheres-10k" (see bench/README.md): reading the settled state and building the
//! scene. Shared by `benches/step.rs` and `examples/s1_bench.rs`.

#![allow(dead_code)] // shared by two targets that each use part of it

use std::io::{BufRead, BufReader};

use sudodem::collider::BoundFunctor;
use sudodem::law::{GeomFunctor, HertzFamily, LawFunctor, PhysFunctor};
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
    build_with_law(rows, false)
}

/// The Young's modulus of S1's Hertz–Mindlin variant: at the bed's typical overlap (1e-6 m) its
/// contacts have the secant stiffness of the linear law's kn = 1e5 N/m (kno = kn/√δ = 1e8,
/// E* = 0.75 kno/√R* with R* = 2.5 mm, ν = 0.3).
pub const HERTZ_YOUNG: Real = 2.0 * (1.0 - 0.09) * 0.75 * 1e8 / 0.05;

/// S1 with the linear law (`hertz = false`, as [`build`]) or with Hertz–Mindlin
/// (`Ip2_FrictMat_FrictMat_MindlinPhys` + `Law2_ScGeom_MindlinPhys_Mindlin`, `young` =
/// [`HERTZ_YOUNG`], ν = 0.3, the same friction, density, damping and time step).
pub fn build_with_law(rows: &[[Real; 10]], hertz: bool) -> Scene<D3> {
    let mut s: Scene<D3> = Scene::new();
    let frict = FrictMat {
        young: HERTZ_YOUNG,
        poisson: 0.3,
        friction_angle: (0.5 as Real).atan(),
        density: 2650.0,
        betan: 0.0,
        betas: 0.0,
    };
    let linear = Material::RolFrict(RolFrictMat {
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
    });
    let mat = s.add_material(if hertz { Material::Frict(frict) } else { linear }).unwrap();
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
        vec![if hertz {
            PhysFunctor::HertzMindlin(HertzFamily::Frict, Default::default())
        } else {
            PhysFunctor::RolFrict
        }],
        vec![if hertz {
            LawFunctor::Mindlin { include_moment: false }
        } else {
            LawFunctor::RollingResistance { use_rolling_resistance: false }
        }],
    )));
    s.add_engine(Engine::Newton(NewtonIntegrator::new(0.3, [0.0, 0.0, -9.81])));
    s.dt = 1e-5;
    s
}

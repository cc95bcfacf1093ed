//! `FlexCompressionEngine`: a cylindrical specimen of spheres in a flexible membrane
//! (`CylindricalWall` mesh, `FEMdriver`) between two plates is consolidated to a confining
//! pressure and an axial stress, then sheared drained. Checked: the stresses reach their goals and
//! the run stops at a check; in the quasi-static consolidated state the particles' Love–Weber
//! stress over the enclosed volume equals the membrane's lateral stress within 5 %
//! (axially within 10 %: the membrane's share at the ends);
//! the drained shear keeps the lateral stress while the axial one rises and stops at the target
//! strain; the enclosed volume is that of the mesh before anything moves; bad set-ups are named.

use sudodem::collider::BoundFunctor;
use sudodem::engine::{FemDriver, FlexCompressionEngine};
use sudodem::fem::{add_membrane, Mesh};
use sudodem::prelude::*;

const R: Real = 0.04;
const RS: Real = 0.006;
/// Lattice spacing, and the height of six layers of it (the plates touch the column's ends: a gap
/// would let the membrane fold over the top layer and carry part of the axial load).
const D: Real = 2.0 * RS * 1.02;
const H: Real = 2.0 * RS + 5.0 * D + 2e-4;

fn rolfrict(s: &mut Scene<D3>, phi: Real, density: Real) -> usize {
    let frict = FrictMat { friction_angle: phi, density, ..Default::default() };
    s.add_material(Material::RolFrict(RolFrictMat { frict, kn: 2e4, ks: 1e4, ..Default::default() })).unwrap()
}

/// The rig and a jittered simple-cubic lattice of spheres inside (deterministic jitter).
fn specimen(flex: FlexCompressionEngine) -> Scene<D3> {
    let mut s: Scene<D3> = Scene::new();
    let mem = rolfrict(&mut s, 0.0, 2e5);
    let sand = rolfrict(&mut s, 0.3, 2600.0);
    let plate = rolfrict(&mut s, 0.0, 2600.0);
    s.add_body(sudodem::utils::wall3(0.0, 2, 1, plate).unwrap()).unwrap();
    s.add_body(sudodem::utils::wall3(H, 2, -1, plate).unwrap()).unwrap();
    add_membrane(&mut s, &Mesh::cylinder(Vec3::zeros(), R, H, 20).unwrap(), mem, 0.0).unwrap();
    let d = D;
    let k = ((R - RS) / d) as i32;
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as Real / (1u64 << 53) as Real
    };
    for iz in 0..6 {
        for ix in -k..=k {
            for iy in -k..=k {
                let (x, y, z) = (ix as Real * d, iy as Real * d, RS + iz as Real * d);
                if x.hypot(y) < R - RS - 0.002 {
                    let j = 0.1 * RS;
                    let p = [x + j * (2.0 * rnd() - 1.0), y + j * (2.0 * rnd() - 1.0), z];
                    let r = RS * (0.9 + 0.1 * rnd());
                    let b = sudodem::utils::sphere(&s, p, r, sand).unwrap();
                    s.add_body(b).unwrap();
                }
            }
        }
    }
    s.add_engine(Engine::ForceResetter);
    s.add_engine(Engine::Collider(InsertionSortCollider::new(
        vec![BoundFunctor(ShapeKind::Sphere), BoundFunctor(ShapeKind::Wall), BoundFunctor(ShapeKind::TriElement)],
        -0.3,
    )));
    s.add_engine(Engine::InteractionLoop(InteractionLoop::new(
        vec![GeomFunctor::SphereSphere, GeomFunctor::WallSphere, GeomFunctor::TriElementSphere],
        vec![PhysFunctor::RolFrict],
        vec![LawFunctor::CundallStrack],
    )));
    s.add_engine(Engine::FlexCompression(Box::new(flex)));
    s.add_engine(Engine::Fem(Box::new(FemDriver::new(1e6, 0.3, 1e-4, 0.3, [0.0; 3]))));
    s.add_engine(Engine::Newton(NewtonIntegrator::new(0.3, [0.0; 3])));
    s.dt = 2e-5;
    s
}

fn flex(s: &Scene<D3>) -> &FlexCompressionEngine {
    s.engines
        .iter()
        .find_map(|e| match &e.engine {
            Engine::FlexCompression(f) => Some(&**f),
            _ => None,
        })
        .unwrap()
}

fn flex_mut(s: &mut Scene<D3>) -> &mut FlexCompressionEngine {
    s.engines
        .iter_mut()
        .find_map(|e| match &mut e.engine {
            Engine::FlexCompression(f) => Some(&mut **f),
            _ => None,
        })
        .unwrap()
}

#[test]
fn consolidation_then_drained_shear_in_a_membrane() {
    let (pr, pz) = (2e4, 3e4);
    let mut e = FlexCompressionEngine::flexible(pr, pz);
    (e.max_vel, e.unbf_tol, e.echo_interval, e.savedata_interval) = (0.5, 0.01, 0, 0);
    let mut s = specimen(e);
    let n = s.bodies.iter().filter(|b| matches!(b.shape, Shape3::Sphere(_))).count();
    assert!(n > 100, "{n} spheres");
    s.run(1).unwrap();
    // before anything moved: the enclosed volume of the 20-gon prism with staggered rows is
    // between the inscribed prism's and the circumscribed cylinder's
    let v_first = flex(&s).volume;
    let prism = 0.5 * 20.0 * R * R * (2.0 * std::f64::consts::PI / 20.0).sin() * H;
    assert!(v_first > 0.99 * prism && v_first < std::f64::consts::PI * R * R * H, "V = {v_first}");
    s.run(60_000).unwrap();
    let f = flex(&s).clone();
    assert!(s.iter < 60_000, "not consolidated (iter {}): stresses {:?}", s.iter, f.stress);
    assert_eq!(s.iter % 100, 1, "stops right after a check step");
    assert!((f.stress[0] / pr - 1.0).abs() < 0.05, "σr = {}", f.stress[0]);
    assert!((f.stress[1] / pz - 1.0).abs() < 0.05, "σz = {}", f.stress[1]);
    assert!(f.unbalanced_force <= 0.01);
    // quasi-static: Love–Weber over the enclosed volume (compression negative) vs the boundaries
    let lw = sudodem::measure::stress::love_weber_stress(&s, Some(f.volume)).unwrap();
    let lat = -0.5 * (lw[0][0] + lw[1][1]);
    let ax = -lw[2][2];
    assert!((lat / f.stress[0] - 1.0).abs() < 0.05, "Love–Weber lateral {lat} vs membrane {}", f.stress[0]);
    // axially the membrane takes a share: where it wraps the end layers' spheres between the
    // plate and their equators the pressure presses them towards the specimen's middle, so the
    // mean axial stress exceeds the plates' (measured 6.9 % with six layers of spheres)
    assert!(ax > f.stress[1] && ax / f.stress[1] - 1.0 < 0.1, "Love–Weber axial {ax} vs plates {}", f.stress[1]);
    // drained shear
    {
        let e = flex_mut(&mut s);
        e.z_servo = false;
        e.goalz = 0.5;
        e.ramp_interval = 1000;
        e.ramp_chunks = 10;
        e.target_strain = 0.06;
    }
    let it0 = s.iter;
    s.run(100_000).unwrap();
    let f = flex(&s).clone();
    let ez = f.strains()[0];
    assert!((0.06..0.0601).contains(&ez), "εz = {ez}");
    // steps: 0.06 / (0.5 × dt) plus the ramp's deficit (1000 steps at a mean 0.55 of the rate)
    let want = (0.06 / (0.5 * s.dt) + 0.45 * 1000.0) as u64;
    let took = s.iter - it0;
    assert!(took.abs_diff(want) < 30, "took {took} steps, expected about {want}");
    assert!((f.stress[0] / pr - 1.0).abs() < 0.05, "drained: σr = {}", f.stress[0]);
    assert!(f.stress[1] > 1.2 * pz, "the axial stress rises: {}", f.stress[1]);
}

#[test]
fn bad_set_ups_are_named() {
    let run_err = |change: &dyn Fn(&mut FlexCompressionEngine), strip: &dyn Fn(&mut Scene<D3>)| {
        let mut e = FlexCompressionEngine::flexible(1e4, 1e4);
        change(&mut e);
        let mut s = specimen(e);
        strip(&mut s);
        s.run(1).unwrap_err().to_string()
    };
    let e = run_err(&|e| e.is_flexible = false, &|_| {});
    assert!(e.contains("isFlexible = False"), "{e}");
    let e = run_err(&|_| {}, &|s| s.bodies[1].erased = true);
    assert!(e.contains("exactly two walls of axis z"), "{e}");
    let e = run_err(&|e| e.goalr = -1.0, &|_| {});
    assert!(e.contains("goalr"), "{e}");
    let e = run_err(&|e| (e.z_servo, e.goalz) = (false, 0.0), &|_| {});
    assert!(e.contains("strain rate"), "{e}");
}

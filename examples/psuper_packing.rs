//! A small poly-superellipsoid packing (Section 7.2 style): 27 particles of random orientation
//! poured into a box and left to settle.  `cargo run --release --example psuper_packing`
use rand::{Rng, SeedableRng};
use sudodem::material::KnKsMat;
use sudodem::prelude::*;

pub fn main() {
    let mut s: Scene<D3> = Scene::new();
    let frict = FrictMat { friction_angle: 0.3f64.atan(), density: 2650.0, ..Default::default() };
    let mat = s.add_material(Material::PolySuperellipsoid(KnKsMat { frict, kn: 1e5, ks: 7e4 })).unwrap();
    for (pos, axis, sense) in [(0.0, 2, 1), (-0.3, 0, 1), (0.3, 0, -1), (-0.3, 1, 1), (0.3, 1, -1)] {
        s.add_wall(pos, axis, sense, mat).unwrap();
    }
    let mut rng = rand_pcg::Pcg64::seed_from_u64(1);
    let r = [0.08, 0.04, 0.064, 0.072, 0.032, 0.048].map(|x| x * 0.8);
    for k in 0..27 {
        let shape = PolySuperellipsoid::new([r[0], r[1]], [r[2], r[3]], [r[4], r[5]], 0.6, 1.4).unwrap();
        let centre =
            Vec3::new(0.17 * (k % 3) as f64 - 0.17, 0.17 * (k / 3 % 3) as f64 - 0.17, 0.1 + 0.17 * (k / 9) as f64);
        let q =
            Quat::from_euler_angles(rng.random_range(0.0..6.3), rng.random_range(0.0..6.3), rng.random_range(0.0..6.3));
        s.add_poly_superellipsoid(shape, centre, q, mat).unwrap();
    }
    s.use_standard_engines(0.3, [0.0, 0.0, -9.81]).unwrap();
    s.dt = 5e-5;
    s.run(60_000).unwrap();
    let top = s.bodies.iter().skip(5).map(|b| b.state.pos.z).fold(f64::MIN, f64::max);
    let ke = s.kinetic_energy();
    println!(
        "after {} steps: highest centre {top:.3} m, kinetic energy {ke:.3e} J, {} contacts",
        s.iter,
        s.interactions.count_real()
    );
    assert!(top < 0.3, "the packing did not settle below its initial height: {top}");
    assert!(ke < 1e-3, "still moving after {} steps: kinetic energy {ke} J", s.iter);
}

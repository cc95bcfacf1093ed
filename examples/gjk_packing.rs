//! A small GJK packing (Section 7.1 style): cuboids, cylinders, cones and capsules poured on a
//! floor between walls.  `cargo run --release --example gjk_packing`
use sudodem::material::KnKsMat;
use sudodem::prelude::*;
use sudodem::shape::{Cone, Cuboid, Cylinder, GjkKernel, GjkParticle};

pub fn main() {
    let mut s: Scene<D3> = Scene::new();
    let frict = FrictMat { friction_angle: 0.5f64.atan(), density: 2650.0, ..Default::default() };
    let mat = s.add_material(Material::GjkParticle(KnKsMat { frict, kn: 1e4, ks: 7e3 })).unwrap();
    for (pos, axis, sense) in [(0.0, 2, 1), (-0.06, 0, 1), (0.06, 0, -1), (-0.06, 1, 1), (0.06, 1, -1)] {
        s.add_wall(pos, axis, sense, mat).unwrap();
    }
    for k in 0..16 {
        let centre =
            Vec3::new(0.03 * (k % 4) as f64 - 0.045, 0.03 * (k / 4 % 2) as f64 - 0.015, 0.02 + 0.03 * (k / 8) as f64);
        let q = Quat::from_euler_angles(0.3 * k as f64, 0.7 * k as f64, 0.1);
        let kernel = match k % 4 {
            0 => GjkKernel::Cuboid(Cuboid::new(Vec3::new(0.01, 0.007, 0.006)).unwrap()),
            1 => GjkKernel::Cylinder(Cylinder::new(0.007, 0.016).unwrap()),
            2 => GjkKernel::Cone(Cone::new(0.009, 0.018).unwrap()),
            _ => {
                s.add_capsule(0.005, 0.006, centre, q, mat).unwrap();
                continue;
            }
        };
        s.add_gjk_particle(GjkParticle::new(kernel, 5e-4).unwrap(), centre, q, mat).unwrap();
    }
    s.use_standard_engines(0.3, [0.0, 0.0, -9.81]).unwrap();
    s.dt = 2e-5;
    s.run(10_000).unwrap();
    let top = s.bodies.iter().skip(5).map(|b| b.state.pos.z).fold(f64::MIN, f64::max);
    let st = s.contact_stats();
    println!(
        "after {} steps: highest centre {top:.4} m, {} contacts, {} narrow-phase calls ({} EPA)",
        s.iter,
        s.interactions.count_real(),
        st.calls,
        st.epa
    );
    assert!(top < 0.06, "the particles did not fall: highest centre {top}");
}

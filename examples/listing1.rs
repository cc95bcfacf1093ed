//! Listing 1 of the paper in Rust: a sphere dropped on the ground comes to rest with the static
//! overlap m·g/kn.  `cargo run --release --example listing1`
use sudodem::prelude::*;

pub fn main() {
    let mut s: Scene<D3> = Scene::new();
    let frict = FrictMat { friction_angle: 0.0, density: 2650.0, ..Default::default() };
    let mat =
        s.add_material(Material::RolFrict(RolFrictMat { kn: 1e8, ks: 7e7, frict, ..Default::default() })).unwrap();
    let ball = s.add_sphere(Vec3::new(0.0, 0.0, 1.01), 1.0, mat).unwrap();
    s.add_wall(0.0, 2, 1, mat).unwrap();
    s.use_standard_engines(0.3, [0.0, 0.0, -9.8]).unwrap();
    s.dt = 1e-5;
    s.run(400_000).unwrap();
    let b = s.body(ball).unwrap();
    let (overlap, expected) = (1.0 - b.state.pos.z, b.state.mass * 9.8 / 1e8);
    println!("overlap {overlap:.6e} (m g / kn = {expected:.6e}), speed {:.1e}", b.state.vel.norm());
    assert!((overlap - expected).abs() < 0.01 * expected, "overlap {overlap} vs {expected}");
}

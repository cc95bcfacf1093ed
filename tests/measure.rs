//! Stress, fabric, coordination and porosity (`sudodem::measure`) on a simple-cubic lattice of
//! spheres squeezed between six walls, where every contact carries the same force and the answers
//! are known: the Love–Weber stress (Eq. 38) equals the wall stress up to the volume's edge
//! effect, the fabric is diag(1/3), and Z = 6 (n − 1)/n.

#![allow(clippy::needless_range_loop)] // tensor components by index read as the formulas do

use sudodem::measure::{coordination_number, fabric_tensors, love_weber_stress, porosity};
use sudodem::prelude::*;

/// n×n×n spheres of radius r at spacing s = 2r − δ, walls at r − δ from the outer centres: every
/// sphere–sphere and sphere–wall overlap is δ. Returns the scene (after one step, contacts made)
/// and the wall-to-wall size L.
fn lattice(n: usize, r: f64, delta: f64) -> (Scene<D3>, f64) {
    let mut s: Scene<D3> = Scene::new();
    let frict = FrictMat { friction_angle: 0.5, density: 1000.0, ..Default::default() };
    let mat =
        s.add_material(Material::RolFrict(RolFrictMat { kn: 1e5, ks: 1e5, frict, ..Default::default() })).unwrap();
    let sp = 2.0 * r - delta;
    let l = (n - 1) as f64 * sp + 2.0 * (r - delta);
    for axis in 0..3 {
        s.add_wall(-(r - delta), axis, 1, mat).unwrap();
        s.add_wall(l - (r - delta), axis, -1, mat).unwrap();
    }
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                s.add_sphere(Vec3::new(i as f64 * sp, j as f64 * sp, k as f64 * sp), r, mat).unwrap();
            }
        }
    }
    s.use_standard_engines(0.0, [0.0; 3]).unwrap();
    s.dt = 1e-7;
    s.step().unwrap();
    (s, l)
}

#[test]
fn love_weber_stress_matches_the_wall_stress_and_the_closed_form() {
    let (n, r, delta) = (4, 0.01, 1e-5);
    let (s, l) = lattice(n, r, delta);
    assert_eq!(s.interactions.count_real(), 3 * (n - 1) * n * n + 6 * n * n);
    let sigma = love_weber_stress(&s, Some(l * l * l)).unwrap();
    // Closed form: Σ f l = kn δ n³ s over V = L³ (module docs), compression negative.
    let kn_delta = 1e5 * delta;
    let expect = -kn_delta * (n * n * n) as f64 * (2.0 * r - delta) / (l * l * l);
    // Wall stress: n² contacts of kn δ on an L × L wall.
    let wall = -kn_delta * (n * n) as f64 / (l * l);
    for a in 0..3 {
        assert!((sigma[a][a] - expect).abs() < 1e-9 * expect.abs(), "σ{a}{a} = {} vs {expect}", sigma[a][a]);
        // They differ by the factor n s / L = 1 + δ/L only.
        assert!((sigma[a][a] / wall - 1.0).abs() < 2.0 * delta / l, "σ{a}{a} = {} vs wall {wall}", sigma[a][a]);
        for b in 0..3 {
            if a != b {
                assert!(sigma[a][b].abs() < 1e-12 * expect.abs(), "σ{a}{b} = {}", sigma[a][b]);
            }
        }
    }
    // Default volume: the spheres' box, (L + 2δ)³.
    let d = love_weber_stress(&s, None).unwrap();
    let lb = l + 2.0 * delta;
    assert!((d[2][2] - expect * (l / lb).powi(3)).abs() < 1e-9 * expect.abs());
}

#[test]
fn fabric_coordination_and_porosity_of_the_lattice() {
    let (n, r, delta) = (4, 0.01, 1e-5);
    let (s, l) = lattice(n, r, delta);
    let (f, strong, weak) = fabric_tensors(&s, None).unwrap();
    for a in 0..3 {
        for b in 0..3 {
            let want = if a == b { 1.0 / 3.0 } else { 0.0 };
            assert!((f[a][b] - want).abs() < 1e-12, "F{a}{b} = {}", f[a][b]);
            assert!((strong[a][b] + weak[a][b] - f[a][b]).abs() < 1e-15);
        }
    }
    // Every contact carries the same force: none is above the mean.
    assert!(strong.iter().flatten().all(|x| x.abs() < 1e-12));
    // Z = 2 C / N with C = 3 (n − 1) n² particle contacts.
    let z = coordination_number(&s, 0.0, false).unwrap();
    assert!((z - 6.0 * (n - 1) as f64 / n as f64).abs() < 1e-12, "Z = {z}");
    // No rattlers: the mechanical coordination number is the same.
    assert!((coordination_number(&s, 0.0, true).unwrap() - z).abs() < 1e-12);
    // Inner particles only (cutoff 0.3 keeps the 2×2×2 core): C = 3·2·2·1 = 12 among 8.
    assert!((coordination_number(&s, 0.3, false).unwrap() - 3.0).abs() < 1e-12);
    let v = (n * n * n) as f64 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let phi = porosity(&s, Some(l * l * l)).unwrap();
    assert!((phi - (1.0 - v / (l * l * l))).abs() < 1e-12, "porosity {phi}");
}

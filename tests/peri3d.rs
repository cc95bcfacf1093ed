//! The affine stiffness of `Peri3dController` ([`sudodem::engine::peri3d::affine_stiffness`])
//! against an independent finite difference: a random tree of spheres touching with tiny
//! overlaps in random directions (one pair through the cell's faces) is deformed affinely by one
//! small step of each of the six Voigt strain modes (bodies moved by their prescribed mean-field
//! velocity, forces recomputed by the interaction loop), and the change of the cell's Love–Weber
//! stress is compared with C·Δε, coupling terms included.

use rand::{Rng, SeedableRng};
use sudodem::cell::Mat3;
use sudodem::engine::cell_stress;
use sudodem::engine::peri3d::{affine_stiffness, VOIGT};
use sudodem::prelude::*;

const R: Real = 0.05;

fn tree(seed: u64) -> Scene<D3> {
    let mut s: Scene<D3> = Scene::new();
    s.periodic = true;
    s.cell.set_box(&[1.0, 1.0, 1.0]).unwrap();
    let frict = FrictMat { friction_angle: 0.5, density: 2000.0, ..Default::default() };
    let m = s.add_material(Material::PolySuperellipsoid(KnKsMat { frict, kn: 1e6, ks: 4e5 })).unwrap();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let mut pts: Vec<Vec3> = vec![Vec3::new(0.02, 0.5, 0.5)];
    while pts.len() < 24 {
        let from = pts[rng.random_range(0..pts.len())];
        let z: Real = rng.random_range(-1.0..1.0);
        let phi: Real = rng.random_range(0.0..std::f64::consts::TAU);
        let n = Vec3::new((1.0 - z * z).sqrt() * phi.cos(), (1.0 - z * z).sqrt() * phi.sin(), z);
        let p = from + n * (2.0 * R * (1.0 - 1e-6));
        // no accidental contact with the others (nor with their images)
        let clear = pts.iter().all(|q| {
            let mut d = p - q;
            for k in 0..3 {
                d[k] -= d[k].round();
            }
            *q == from || d.norm() > 2.0 * R * 1.05
        });
        if clear && (0..3).all(|k| p[k] > -0.4 && p[k] < 1.4) {
            pts.push(p);
        }
    }
    // two bodies moved by a cell vector: the same configuration, their contacts now through the
    // faces (an image shift)
    pts[5] += Vec3::new(1.0, 0.0, 0.0);
    pts[11] += Vec3::new(0.0, -1.0, 1.0);
    for p in &pts {
        s.add_sphere(*p, R, m).unwrap();
    }
    s.use_standard_engines(0.0, [0.0; 3]).unwrap();
    for b in s.bodies.iter_mut() {
        b.state.blocked = 0b111111; // moved only by the cell
    }
    s.dt = 1e-6;
    s
}

#[test]
#[allow(clippy::needless_range_loop)]
fn affine_stiffness_predicts_the_stress_change_of_an_affine_strain() {
    let base = tree(7);
    let mut probe = base.clone();
    probe.run(1).unwrap();

    let ncont = probe.interactions.count_real();
    let across = probe.interactions.list.iter().filter(|i| i.contact.is_some() && i.cell_dist != [0; 3]).count();
    assert!(ncont >= 23 && across >= 1, "{ncont} contacts, {across} through the faces");
    let v = probe.cell.volume();
    let c = affine_stiffness(&probe.bodies, &probe.interactions, &probe.cell, v);
    let eps = 1e-9;
    let mut worst: Real = 0.0;
    let scale = (0..6).fold(0.0_f64, |m, i| m.max(c[i][i].abs()));
    for j in 0..6 {
        // Voigt mode j: ε_j = eps (an engineering shear γ = eps gives ε_ab = ε_ba = eps/2)
        let mut l = Mat3::zeros();
        let (a, b) = VOIGT[j];
        if a == b {
            l[(a, a)] = eps / base.dt;
        } else {
            l[(a, b)] = 0.5 * eps / base.dt;
            l[(b, a)] = 0.5 * eps / base.dt;
        }
        let mut s = base.clone();
        s.run(1).unwrap(); // forces at the undeformed state (every degree of freedom blocked)
        let s0 = cell_stress(&s.bodies, &s.interactions, &s.cell, s.cell.volume()).0;
        // one step of the velocity gradient: the blocked bodies (no fluctuation) and their images
        // move exactly affinely with the cell
        s.cell.set_vel_grad(l).unwrap();
        s.run(1).unwrap();
        // the forces at the deformed state: the normal springs from the new geometry, the shear
        // springs from the relative velocity the step left (the mean field L·l)
        s.cell.set_vel_grad(Mat3::zeros()).unwrap();
        s.run(1).unwrap();
        let s1 = cell_stress(&s.bodies, &s.interactions, &s.cell, s.cell.volume()).0;
        for i in 0..6 {
            let (p, q) = VOIGT[i];
            let ds = 0.5 * ((s1[p][q] + s1[q][p]) - (s0[p][q] + s0[q][p]));
            let want = c[i][j] * eps;
            worst = worst.max((ds - want).abs() / (scale * eps));
        }
    }
    eprintln!("affine stiffness vs finite difference: worst error {worst:e} of the largest diagonal term");
    assert!(worst < 1e-5, "{worst}"); // measured 1.7e-6: the geometric terms of the tiny overlaps
                                      // symmetry of the affine stiffness (a potential: C_IJ = C_JI)
    for i in 0..6 {
        for j in 0..6 {
            assert!((c[i][j] - c[j][i]).abs() < 1e-12 * scale);
        }
    }
}

//! Convex polyhedron kernel (`ConvexPolyhedron`, Section 5 of the SudoDEM paper): hull topology,
//! exact mass properties (closed forms, Monte Carlo, parry3d-f64 as an independent oracle), the
//! support function of Eq. (12) by hill-climbing against a brute-force scan, and input errors.

use nalgebra::{Matrix3, Rotation3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use sudodem::math::{Quat, Real, Vec3};
use sudodem::shape::ConvexPolyhedron;

fn rel(a: Real, b: Real) -> Real {
    (a - b).abs() / b.abs().max(1e-300)
}

/// Largest |a_ij - b_ij| relative to the largest |b_ij|.
fn mat_rel(a: &Matrix3<Real>, b: &Matrix3<Real>) -> Real {
    (a - b).amax() / b.amax()
}

fn box_corners(half: &Vec3, centre: &Vec3, rot: &Quat) -> Vec<Vec3> {
    let mut v = Vec::new();
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for sz in [-1.0, 1.0] {
                v.push(centre + rot * Vec3::new(sx * half.x, sy * half.y, sz * half.z));
            }
        }
    }
    v
}

fn sorted(v: &Vec3) -> [Real; 3] {
    let mut a = [v.x, v.y, v.z];
    a.sort_by(|a, b| a.total_cmp(b));
    a
}

fn unit_on_sphere(rng: &mut Pcg64) -> Vec3 {
    let z: Real = rng.random_range(-1.0..=1.0);
    let phi: Real = rng.random_range(0.0..std::f64::consts::TAU);
    let s = (1.0 - z * z).sqrt();
    Vec3::new(s * phi.cos(), s * phi.sin(), z)
}

/// Checks every stored hull satisfies: closed oriented surface (Euler V - E + F = 2, each edge in
/// two faces), symmetric adjacency, every input point inside (below every face plane), vertices
/// taken from the input.
fn check_topology(p: &ConvexPolyhedron, input: &[Vec3]) {
    let (v, f, e) = (p.num_vertices(), p.faces().len(), p.num_edges());
    assert_eq!(2 * e, 3 * f, "each edge borders two triangles");
    assert_eq!(v + f, e + 2, "Euler characteristic of a sphere");
    for (i, nb) in p.adjacency().enumerate() {
        assert!(nb.len() >= 3, "vertex {i} has degree {}", nb.len());
        for &j in nb {
            assert!(p.neighbours(j as usize).contains(&(i as u32)), "adjacency not symmetric");
        }
    }
    // Orientation predicate det[b - a, c - a, x - a] <= 0 (up to round-off) for every input x:
    // the faces face outwards and no input point lies outside (slivers of triangulated coplanar
    // faces give det ≈ 0).
    let scale = 2.0 * p.bounding_radius();
    for face in p.faces() {
        let [a, b, c] = face.map(|i| p.vertices()[i as usize]);
        let n = (b - a).cross(&(c - a));
        for x in input {
            assert!(n.dot(&(x - a)) <= 1e-12 * scale.powi(3), "input point outside face plane");
        }
    }
    for x in p.vertices() {
        assert!(input.contains(x), "hull vertex not from the input");
    }
}

#[test]
fn box_from_corners_with_interior_and_duplicate_points() {
    // Cube and rectangular box, off the origin; interior points and duplicated corners added.
    for (half, centre) in
        [(Vec3::new(0.5, 0.5, 0.5), Vec3::new(0.0, 0.0, 0.0)), (Vec3::new(0.7, 0.2, 1.3), Vec3::new(3.0, -2.0, 0.25))]
    {
        let mut pts = box_corners(&half, &centre, &Quat::identity());
        pts.push(centre);
        pts.push(centre + half * 0.3);
        pts.push(centre - half.component_mul(&Vec3::new(0.9, 0.1, 0.5)));
        pts.push(pts[0]);
        pts.push(pts[5]);
        pts.push(centre + Vec3::new(half.x, 0.0, 0.0)); // on a face
        let p = ConvexPolyhedron::from_points(&pts).unwrap();
        assert_eq!(p.num_vertices(), 8);
        assert_eq!(p.faces().len(), 12);
        check_topology(&p, &pts);
        let (a, b, c) = (2.0 * half.x, 2.0 * half.y, 2.0 * half.z);
        let vol = a * b * c;
        let m = p.mass_properties();
        assert!(rel(m.volume, vol) < 1e-12, "volume {} vs {vol}", m.volume);
        assert!((m.centre - centre).norm() < 1e-12 * half.norm(), "centre {:?}", m.centre);
        let exact = Matrix3::from_diagonal(&Vec3::new(b * b + c * c, a * a + c * c, a * a + b * b)) * (vol / 12.0);
        assert!(mat_rel(&m.inertia, &exact) < 1e-12, "inertia {:?}", m.inertia);
        assert!(rel(p.bounding_radius(), half.norm()) < 1e-12);
        assert!(rel(p.equivalent_radius(), (3.0 * vol / (4.0 * std::f64::consts::PI)).cbrt()) < 1e-12);
        // Axis-aligned box: the principal frame is the shape frame.
        assert_eq!(m.rotation, Quat::identity());
    }
}

#[test]
fn tetrahedra_against_closed_forms() {
    // Right-angled tetrahedron (0, a e1, b e2, c e3): V = abc/6, centroid (a, b, c)/4, central
    // inertia I_xx = 3V(b² + c²)/80, product I_xy = +V ab/80 (tensor entry -∫xy = +V ab / 80).
    let (a, b, c) = (1.3, 0.4, 2.1);
    let pts = [Vec3::zeros(), Vec3::new(a, 0.0, 0.0), Vec3::new(0.0, b, 0.0), Vec3::new(0.0, 0.0, c)];
    let p = ConvexPolyhedron::from_points(&pts).unwrap();
    assert_eq!((p.num_vertices(), p.faces().len()), (4, 4));
    check_topology(&p, &pts);
    let m = p.mass_properties();
    let v = a * b * c / 6.0;
    assert!(rel(m.volume, v) < 1e-12);
    assert!((m.centre - Vec3::new(a, b, c) / 4.0).norm() < 1e-12);
    let exact = Matrix3::new(
        3.0 * v * (b * b + c * c) / 80.0,
        v * a * b / 80.0,
        v * a * c / 80.0,
        v * a * b / 80.0,
        3.0 * v * (a * a + c * c) / 80.0,
        v * b * c / 80.0,
        v * a * c / 80.0,
        v * b * c / 80.0,
        3.0 * v * (a * a + b * b) / 80.0,
    );
    assert!(mat_rel(&m.inertia, &exact) < 1e-12, "{:?} vs {exact:?}", m.inertia);

    // Regular tetrahedron of edge L, rotated and translated: spherical inertia V L² / 20.
    let l = 0.8;
    let s = l / (2.0 * 2f64.sqrt());
    let rot = Quat::from_euler_angles(0.3, -1.1, 2.0);
    let t = Vec3::new(-4.0, 1.5, 7.0);
    let pts: Vec<Vec3> = [[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]]
        .iter()
        .map(|q| t + rot * Vec3::new(q[0], q[1], q[2]) * s)
        .collect();
    let p = ConvexPolyhedron::from_points(&pts).unwrap();
    let m = p.mass_properties();
    let v = l.powi(3) / (6.0 * 2f64.sqrt());
    assert!(rel(m.volume, v) < 1e-12);
    assert!((m.centre - t).norm() < 1e-12 * t.norm());
    assert!(mat_rel(&m.inertia, &(Matrix3::identity() * (v * l * l / 20.0))) < 1e-12);
}

#[test]
fn thin_slab_is_a_valid_hull() {
    // A nearly flat (but not coplanar) box, 1 × 1 × 1e-6, tilted: exact volume and thin-axis inertia.
    let half = Vec3::new(0.5, 0.5, 0.5e-6);
    let rot = Quat::from_euler_angles(0.2, 0.5, -0.3);
    let pts = box_corners(&half, &Vec3::new(0.1, 0.2, 0.3), &rot);
    let p = ConvexPolyhedron::from_points(&pts).unwrap();
    assert_eq!(p.num_vertices(), 8);
    check_topology(&p, &pts);
    assert!(rel(p.volume(), 1e-6) < 1e-9, "volume {}", p.volume());
    let got = sorted(&p.mass_properties().principal_moments);
    assert!(rel(got[2], 1e-6 * 2.0 / 12.0) < 1e-9, "{got:?}");
}

#[test]
fn rotated_translated_box_principal_frame() {
    let half = Vec3::new(0.3, 0.8, 0.55);
    let rot = Quat::from_euler_angles(0.7, -0.4, 1.9);
    let t = Vec3::new(10.0, -3.0, 2.5);
    let pts = box_corners(&half, &t, &rot);
    let p = ConvexPolyhedron::from_points(&pts).unwrap();
    let m = p.mass_properties();
    let (a, b, c) = (2.0 * half.x, 2.0 * half.y, 2.0 * half.z);
    let vol = a * b * c;
    let moments = Vec3::new(b * b + c * c, a * a + c * c, a * a + b * b) * (vol / 12.0);
    assert!(rel(m.volume, vol) < 1e-12);
    assert!((m.centre - t).norm() < 1e-12 * t.norm(), "centre {:?}", m.centre);
    let (got, want) = (sorted(&m.principal_moments), sorted(&moments));
    for k in 0..3 {
        assert!(rel(got[k], want[k]) < 1e-12, "principal moments {got:?} vs {want:?}");
    }
    // The tensor decomposes as rotation diag(moments) rotationᵀ, and each principal axis is a box
    // axis (the moments are distinct).
    let r = m.rotation.to_rotation_matrix().into_inner();
    let back = r * Matrix3::from_diagonal(&m.principal_moments) * r.transpose();
    assert!(mat_rel(&back, &m.inertia) < 1e-12);
    let box_axes = rot.to_rotation_matrix().into_inner();
    for k in 0..3 {
        let col = r.column(k);
        let best = (0..3).map(|j| col.dot(&box_axes.column(j)).abs()).fold(0.0, Real::max);
        assert!((best - 1.0).abs() < 1e-12, "principal axis {k} is not a box axis");
    }
    // Re-expressed in the principal frame: the box is axis-aligned about the origin.
    let q = p.to_principal_frame();
    let qm = q.mass_properties();
    assert_eq!((qm.centre, qm.rotation), (Vec3::zeros(), Quat::identity()));
    assert!(rel(q.volume(), vol) < 1e-12);
    for v in q.vertices() {
        let y = v.abs();
        let want = Vec3::new(half[0], half[1], half[2]);
        // Each coordinate is one of the half-lengths (in the principal order).
        for k in 0..3 {
            assert!((0..3).any(|j| (y[k] - want[j]).abs() < 1e-12), "vertex {v:?}");
        }
    }
    // body_pose(shape placed at identity) is the principal frame: mass centre and axes.
    let (bp, bq) = m.body_pose(&Vec3::zeros(), &Quat::identity());
    assert!((bp - t).norm() < 1e-12 * t.norm());
    assert!(bq.angle_to(&m.rotation) < 1e-15);
    // The exact AABB of the shape at rest is the box's.
    let aabb = p.aabb(&Vec3::zeros(), &Quat::identity());
    let ext = Vec3::from_fn(|i, _| pts.iter().map(|x| x[i]).fold(Real::NEG_INFINITY, Real::max));
    assert!((aabb.max - ext).norm() < 1e-12);
}

/// Face planes `(n, d)` with `n·x <= d` inside, skipping zero-area slivers.
fn planes(p: &ConvexPolyhedron) -> Vec<(Vec3, Real)> {
    p.faces()
        .iter()
        .filter_map(|f| {
            let [a, b, c] = f.map(|i| p.vertices()[i as usize]);
            let n = (b - a).cross(&(c - a));
            (n.norm() > 1e-14).then(|| {
                let n = n.normalize();
                (n, n.dot(&a))
            })
        })
        .collect()
}

#[test]
fn random_polyhedra_against_monte_carlo() {
    const SAMPLES: usize = 1_000_000;
    for (k, seed) in [(8usize, 11u64), (20, 12), (100, 13)] {
        let mut rng = Pcg64::seed_from_u64(seed);
        let p = ConvexPolyhedron::random(k, 1.0, &mut rng).unwrap();
        assert!(p.num_vertices() == k, "all points on a sphere are hull vertices");
        check_topology(&p, p.vertices());
        let m = p.mass_properties();
        // The same points (all on the hull) through parry3d-f64's hull and mass properties.
        let gp: Vec<parry3d_f64::math::Vector> =
            p.vertices().iter().map(|x| parry3d_f64::math::Vector::new(x.x, x.y, x.z)).collect();
        let (hv, hi) = parry3d_f64::transformation::convex_hull(&gp);
        let pv = parry3d_f64::mass_properties::MassProperties::from_convex_polyhedron(1.0, &hv, &hi).mass();
        assert!(rel(m.volume, pv) < 1e-9, "k = {k}: volume {} vs parry {pv}", m.volume);
        let pl = planes(&p);
        let (lo, hi) = (Vec3::repeat(-1.0), Vec3::repeat(1.0));
        let box_vol = (hi - lo).product();
        // Sums of f and f² for f = 1, x - c (3), (x - c)(x - c)ᵀ (6 components).
        let c = m.centre;
        let mut s1 = [0.0; 10];
        let mut s2 = [0.0; 10];
        let mut mc = Pcg64::seed_from_u64(seed + 1000);
        for _ in 0..SAMPLES {
            let x = Vec3::new(mc.random_range(lo.x..hi.x), mc.random_range(lo.y..hi.y), mc.random_range(lo.z..hi.z));
            if pl.iter().all(|(n, d)| n.dot(&x) <= *d) {
                let y = x - c;
                let f = [1.0, y.x, y.y, y.z, y.x * y.x, y.y * y.y, y.z * y.z, y.x * y.y, y.x * y.z, y.y * y.z];
                for i in 0..10 {
                    s1[i] += f[i];
                    s2[i] += f[i] * f[i];
                }
            }
        }
        let nn = SAMPLES as Real;
        let est = |i: usize| box_vol * s1[i] / nn;
        let sigma = |i: usize| box_vol * ((s2[i] / nn - (s1[i] / nn).powi(2)) / nn).sqrt();
        let central = m.inertia.trace() / 2.0; // ∫|y|² = tr(I)/2
        let mm = Matrix3::identity() * central - m.inertia; // ∫ y yᵀ
        let exact = [m.volume, 0.0, 0.0, 0.0, mm[(0, 0)], mm[(1, 1)], mm[(2, 2)], mm[(0, 1)], mm[(0, 2)], mm[(1, 2)]];
        let mut worst: Real = 0.0;
        for (i, &ex) in exact.iter().enumerate() {
            let z = (est(i) - ex) / sigma(i);
            worst = worst.max(z.abs());
            assert!(z.abs() < 4.0, "k = {k}, moment {i}: exact {ex} MC {} ± {} ({z:.2} σ)", est(i), sigma(i));
        }
        println!(
            "k = {k}: V = {:.6} (parry rel. diff {:.1e}; MC {:.6} ± {:.1e}), worst |z| = {worst:.2} over 10 moments",
            m.volume,
            rel(m.volume, pv),
            est(0),
            sigma(0)
        );
    }
}

#[test]
fn random_polyhedra_against_parry() {
    use parry3d_f64::mass_properties::MassProperties as PMass;
    use parry3d_f64::math::Vector as PVec;
    for (k, seed) in [(8usize, 21u64), (20, 22), (100, 23), (1000, 24)] {
        let mut rng = Pcg64::seed_from_u64(seed);
        // Points on a sphere and inside the ball, scaled per axis: the hull keeps some of each.
        let mut pts: Vec<Vec3> = (0..k).map(|_| unit_on_sphere(&mut rng) * 0.2).collect();
        pts.extend((0..k).map(|_| unit_on_sphere(&mut rng) * 0.2 * rng.random::<Real>()));
        let extent = Vec3::new(1.0, 0.5, 2.0);
        let pts: Vec<Vec3> = pts.iter().map(|x| x.component_mul(&extent)).collect();
        let p = ConvexPolyhedron::from_points(&pts).unwrap();
        check_topology(&p, &pts);
        let gp: Vec<PVec> = pts.iter().map(|x| PVec::new(x.x, x.y, x.z)).collect();
        let (hv, hi) = parry3d_f64::transformation::convex_hull(&gp);
        let pm = PMass::from_convex_polyhedron(1.0, &hv, &hi);
        let m = p.mass_properties();
        let ev = rel(m.volume, pm.mass());
        let pc = pm.local_com;
        let ec = (m.centre - Vec3::new(pc.x, pc.y, pc.z)).norm() / p.bounding_radius();
        let pi = pm.principal_inertia();
        let (got, want) = (sorted(&m.principal_moments), sorted(&Vec3::new(pi.x, pi.y, pi.z)));
        let ei = (0..3).map(|i| rel(got[i], want[i])).fold(0.0, Real::max);
        println!("k = {k}: {} hull vertices, rel. errors vs parry: volume {ev:.1e}, centre {ec:.1e}, principal moments {ei:.1e}", p.num_vertices());
        assert!(ev < 1e-9, "volume {} vs parry {}", m.volume, pm.mass());
        assert!(ec < 1e-9, "centre {:?} vs parry {pc:?}", m.centre);
        assert!(ei < 1e-9, "principal moments {got:?} vs parry {want:?}");
        assert_eq!(p.num_vertices(), hv.len(), "same hull vertex count as parry");
    }
}

#[test]
fn support_hill_climbing_matches_brute_force() {
    for (k, seed) in [(200usize, 31u64), (1000, 32)] {
        let mut rng = Pcg64::seed_from_u64(seed);
        let base = ConvexPolyhedron::random(k, 1.0, &mut rng).unwrap();
        for p in [base.clone(), base.scaled(&Vec3::new(2.0, 0.3, 1.1)).unwrap()] {
            assert!(p.num_vertices() > sudodem::shape::polyhedron::HILL_CLIMB_MIN_VERTICES);
            let nv = p.num_vertices();
            let mut worst: Real = 0.0;
            let mut prev = 0usize;
            let mut n_prev = unit_on_sphere(&mut rng);
            for it in 0..10_000 {
                let n = unit_on_sphere(&mut rng) * rng.random_range(0.1..10.0);
                let (_, brute) = p.brute_force_support(&n);
                let start = rng.random_range(0..nv);
                let (x, i) = p.support_from(&n, start);
                assert_eq!(x, p.vertices()[i]);
                let (y, j) = p.support_index(&n);
                assert_eq!(y, p.vertices()[j]);
                assert_eq!(p.support(&n), y);
                // Warm start along a slowly turning direction (as between DEM steps).
                let nw = (n_prev + unit_on_sphere(&mut rng) * 0.05).normalize();
                let (_, wi) = p.support_from(&nw, prev);
                let (_, wbrute) = p.brute_force_support(&nw);
                prev = wi;
                n_prev = nw;
                let e = (n.dot(&x) - brute)
                    .abs()
                    .max((n.dot(&y) - brute).abs())
                    .max((nw.dot(&p.vertices()[wi]) - wbrute).abs());
                worst = worst.max(e / n.norm().max(1.0));
                assert!(e <= 1e-12 * n.norm().max(1.0), "k = {k}, direction #{it}: error {e}");
            }
            println!("k = {k} ({nv} vertices): worst |max n·x - brute force| = {worst:.1e}");
        }
    }
}

#[test]
fn support_small_hulls_and_ties() {
    let pts = box_corners(&Vec3::new(1.0, 2.0, 3.0), &Vec3::zeros(), &Quat::identity());
    let p = ConvexPolyhedron::from_points(&pts).unwrap();
    assert_eq!(p.support(&Vec3::new(1.0, 1.0, 1.0)), Vec3::new(1.0, 2.0, 3.0));
    assert_eq!(p.support(&Vec3::new(-0.1, 5.0, -1.0)), Vec3::new(-1.0, 2.0, -3.0));
    // On a face normal every maximiser is a face corner: the value is exact.
    let s = p.support(&Vec3::z());
    assert_eq!(s.z, 3.0);
    // Hill-climbing on a small hull from every start gives the exact maximum too.
    for start in 0..8 {
        for n in [Vec3::x(), -Vec3::y(), Vec3::new(0.3, -0.2, 0.9), Vec3::new(-1.0, -1.0, -1.0)] {
            let (x, _) = p.support_from(&n, start);
            assert_eq!(n.dot(&x), p.brute_force_support(&n).1);
        }
    }
    // AABB of the box rotated by 90° about z: x and y extents swap.
    let q = Quat::from_axis_angle(&Vec3::z_axis(), std::f64::consts::FRAC_PI_2);
    let aabb = p.aabb(&Vec3::new(1.0, 0.0, 0.0), &q);
    assert!((aabb.max - Vec3::new(3.0, 1.0, 3.0)).norm() < 1e-12);
    assert!((aabb.min - Vec3::new(-1.0, -1.0, -3.0)).norm() < 1e-12);
}

#[test]
fn scaled_polyhedron_mass_properties() {
    let mut rng = Pcg64::seed_from_u64(41);
    let p = ConvexPolyhedron::random(30, 0.15, &mut rng).unwrap();
    let e = Vec3::new(1.5, 0.4, 2.2);
    let q = p.scaled(&e).unwrap();
    let r =
        ConvexPolyhedron::from_points(&p.vertices().iter().map(|v| v.component_mul(&e)).collect::<Vec<_>>()).unwrap();
    let (pm, qm, rm) = (p.mass_properties(), q.mass_properties(), r.mass_properties());
    assert!(rel(qm.volume, pm.volume * e.product()) < 1e-12);
    assert!((qm.centre - pm.centre.component_mul(&e)).norm() < 1e-12);
    // ∫ y yᵀ transforms as S M S (times det S): compare with the hull rebuilt from scratch.
    assert!(rel(qm.volume, rm.volume) < 1e-12);
    assert!(mat_rel(&qm.inertia, &rm.inertia) < 1e-12);
    let s = Matrix3::from_diagonal(&e);
    let m_of = |i: &Matrix3<Real>| Matrix3::identity() * (i.trace() / 2.0) - i;
    assert!(mat_rel(&m_of(&qm.inertia), &(s * m_of(&pm.inertia) * s * e.product())) < 1e-12);
    assert!(p.scaled(&Vec3::new(1.0, 0.0, 1.0)).is_err());
    assert!(p.scaled(&Vec3::new(1.0, Real::NAN, 1.0)).is_err());
}

#[test]
fn random_is_deterministic_and_on_the_sphere() {
    let a = ConvexPolyhedron::random(8, 0.15, &mut Pcg64::seed_from_u64(5)).unwrap();
    let b = ConvexPolyhedron::random(8, 0.15, &mut Pcg64::seed_from_u64(5)).unwrap();
    assert_eq!(a, b);
    for v in a.vertices() {
        assert!((v.norm() - 0.15).abs() < 1e-15);
    }
    assert!(a.bounding_radius() <= 0.3);
    assert!(ConvexPolyhedron::random(3, 1.0, &mut Pcg64::seed_from_u64(5)).is_err());
    assert!(ConvexPolyhedron::random(8, 0.0, &mut Pcg64::seed_from_u64(5)).is_err());
}

#[test]
fn degenerate_inputs_are_errors() {
    let msg = |pts: &[Vec3]| ConvexPolyhedron::from_points(pts).unwrap_err().to_string();
    // Fewer than 4 points.
    for n in 0..4 {
        let pts: Vec<Vec3> = (0..n).map(|i| Vec3::new(i as Real, (i * i) as Real, 1.0)).collect();
        let m = msg(&pts);
        assert!(m.contains("vertices"), "{m}");
    }
    // Coplanar (a tilted plane), collinear, all equal, non-finite.
    let rot = Rotation3::from_euler_angles(0.4, 0.2, -0.7);
    let plane: Vec<Vec3> =
        (0..20).map(|i| rot * Vec3::new((i as Real * 0.37).sin(), (i as Real * 1.3).cos(), 0.0) + Vec3::x()).collect();
    let line: Vec<Vec3> = (0..10).map(|i| Vec3::new(1.0, 2.0, 3.0) * i as Real).collect();
    let same = vec![Vec3::new(0.5, 0.5, 0.5); 6];
    let square = vec![Vec3::zeros(), Vec3::x(), Vec3::y(), Vec3::new(1.0, 1.0, 0.0)];
    let mut nan = box_corners(&Vec3::repeat(1.0), &Vec3::zeros(), &Quat::identity());
    nan[3].y = Real::NAN;
    for (name, pts) in
        [("coplanar", plane), ("4 coplanar", square), ("collinear", line), ("identical", same), ("NaN", nan)]
    {
        let m = msg(&pts);
        assert!(m.contains("vertices"), "{name}: {m}");
        println!("{name}: {m}");
    }
}

#[test]
fn parallel_construction_matches_sequential() {
    // Qhull is used through its reentrant library: hulls built on several threads at once are the
    // same as built one by one.
    use rayon::prelude::*;
    let seq: Vec<ConvexPolyhedron> = (0..64u64)
        .map(|s| ConvexPolyhedron::random(8 + s as usize, 0.15, &mut Pcg64::seed_from_u64(s)).unwrap())
        .collect();
    let par: Vec<ConvexPolyhedron> = (0..64u64)
        .into_par_iter()
        .map(|s| ConvexPolyhedron::random(8 + s as usize, 0.15, &mut Pcg64::seed_from_u64(s)).unwrap())
        .collect();
    assert_eq!(seq, par);
}

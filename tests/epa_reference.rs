//! The Expanding Polytope Algorithm (`sudodem::contact::epa`) against exact references.
//!
//! Penetration depth of convex `A`, `B`: `depth = min_{|n|=1} h_A(n) + h_B(−n)`, normal = the
//! minimiser (from A to B), with `h_X(n) = max_{x∈X} n·x`. References, written here independently
//! of the crate:
//!
//! - balls: `rA + rB − |Δ|` along `Δ = cB − cA`;
//! - axis-aligned boxes: the least overlap of the coordinate intervals;
//! - polytope pairs (rotated boxes, hulls of random points): the minimum over the exact
//!   separating-axis candidate set — the face normals of both hulls and the cross products of all
//!   pairs of hull edges, with both signs. The faces of the Minkowski difference are among these,
//!   and `h_A(n) + h_B(−n)` is at least the depth for every unit `n`, so this minimum is exact;
//! - a point kernel in a box: the distance to the nearest face; a segment kernel through a box:
//!   the box's face normals and the cross products of the segment with the box's edges.
//!
//! Support maps: box Eq. (33) of the paper, `S(v) = ½(sgn(v₁) l₁, sgn(v₂) l₂, sgn(v₃) l₃)` with
//! `sgn(0) = 0` (face centres and edge midpoints on ties), rotated and translated; ball
//! `c + r v/|v|`; vertex lists by a linear scan.
//!
//! Environment: `EPA_PAIRS` overrides the number of random pairs per family (default 10⁴).

use nalgebra::{Matrix3, Quaternion, UnitQuaternion};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use rayon::prelude::*;
use std::f64::consts::PI;
use std::panic::{catch_unwind, AssertUnwindSafe};
use sudodem::contact::epa::{epa_penetration, EpaOutput, EpaSettings};
use sudodem::math::Vec3;

// ---------------------------------------------------------------------------------------------
// Shapes and support maps.

fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// A box of edge lengths `l` (Eq. 33), rotated by `r`, centred at `c`.
#[derive(Clone, Copy, Debug)]
struct BoxS {
    c: Vec3,
    r: Matrix3<f64>,
    l: Vec3,
}

impl BoxS {
    fn support(&self, v: &Vec3) -> Vec3 {
        let q = self.r.transpose() * v;
        self.c + self.r * Vec3::new(0.5 * sgn(q.x) * self.l.x, 0.5 * sgn(q.y) * self.l.y, 0.5 * sgn(q.z) * self.l.z)
    }
    fn vertices(&self) -> Vec<Vec3> {
        let mut v = Vec::new();
        for i in 0..8 {
            let s = Vec3::new(
                if i & 1 == 0 { -0.5 } else { 0.5 },
                if i & 2 == 0 { -0.5 } else { 0.5 },
                if i & 4 == 0 { -0.5 } else { 0.5 },
            );
            v.push(self.c + self.r * s.component_mul(&self.l));
        }
        v
    }
    fn axes(&self) -> [Vec3; 3] {
        [self.r.column(0).into(), self.r.column(1).into(), self.r.column(2).into()]
    }
}

fn scan(pts: &[Vec3], v: &Vec3) -> Vec3 {
    let mut best = (pts[0], pts[0].dot(v));
    for p in &pts[1..] {
        let h = p.dot(v);
        if h > best.1 {
            best = (*p, h);
        }
    }
    best.0
}

fn h_of(pts: &[Vec3], v: &Vec3) -> f64 {
    pts.iter().map(|p| p.dot(v)).fold(f64::NEG_INFINITY, f64::max)
}

fn ball(c: Vec3, r: f64) -> impl Fn(&Vec3) -> Vec3 {
    move |n: &Vec3| c + n * (r / n.norm())
}

fn unit(rng: &mut Pcg64) -> Vec3 {
    let z: f64 = rng.random_range(-1.0..1.0);
    let p: f64 = rng.random_range(0.0..2.0 * PI);
    let s = (1.0 - z * z).sqrt();
    Vec3::new(s * p.cos(), s * p.sin(), z)
}

fn rotation(rng: &mut Pcg64) -> Matrix3<f64> {
    loop {
        let q = Quaternion::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = q.norm();
        if n > 0.1 && n < 1.0 {
            return UnitQuaternion::from_quaternion(q).to_rotation_matrix().into_inner();
        }
    }
}

fn angle(a: &Vec3, b: &Vec3) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

fn settings() -> EpaSettings {
    EpaSettings::default()
}

fn pairs() -> usize {
    std::env::var("EPA_PAIRS").ok().and_then(|s| s.parse().ok()).unwrap_or(10_000)
}

fn finite(o: &EpaOutput) -> bool {
    [o.normal, o.pa, o.pb].iter().all(|v| v.iter().all(|x| x.is_finite()))
        && o.depth.is_finite()
        && o.lower.is_finite()
        && (o.normal.norm() - 1.0).abs() < 1e-9
        && o.depth >= 0.0
        && o.lower >= 0.0
        && o.lower <= o.depth
}

/// Mean, median, 99 % quantile and maximum.
fn distribution(v: &mut [f64]) -> String {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return "-".into();
    }
    let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    format!("mean {mean:.2}, median {}, p99 {}, max {}", q(0.5), q(0.99), q(1.0))
}

// ---------------------------------------------------------------------------------------------
// Polytope reference: exact separating-axis candidates.

/// Hull faces (outward unit normals) and hull edges (unit directions) of a point set in general
/// position, by brute force over triples.
fn hull_features(p: &[Vec3]) -> (Vec<Vec3>, Vec<Vec3>) {
    let scale = p.iter().map(|x| x.norm()).fold(0.0, f64::max);
    let mut normals = Vec::new();
    let mut edges = std::collections::BTreeSet::new();
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            for k in j + 1..p.len() {
                let n = (p[j] - p[i]).cross(&(p[k] - p[i]));
                let len = n.norm();
                if len < 1e-12 * scale * scale {
                    continue;
                }
                let n = n / len;
                let (mut above, mut below) = (false, false);
                for (m, q) in p.iter().enumerate() {
                    if m == i || m == j || m == k {
                        continue;
                    }
                    let s = n.dot(&(q - p[i]));
                    above |= s > 1e-12 * scale;
                    below |= s < -1e-12 * scale;
                }
                if above && below {
                    continue;
                }
                normals.push(if above { -n } else { n });
                edges.insert((i, j));
                edges.insert((j, k));
                edges.insert((i, k));
            }
        }
    }
    let edges = edges.into_iter().map(|(i, j)| (p[j] - p[i]).normalize()).collect();
    (normals, edges)
}

/// Exact SAT candidate set of two polytopes from their face normals and edge directions.
fn candidates(fa: &[Vec3], ea: &[Vec3], fb: &[Vec3], eb: &[Vec3]) -> Vec<Vec3> {
    let mut c: Vec<Vec3> = fa.iter().chain(fb).copied().collect();
    for a in ea {
        for b in eb {
            let x = a.cross(b);
            let l = x.norm();
            if l > 1e-9 {
                c.push(x / l);
            }
        }
    }
    let neg: Vec<Vec3> = c.iter().map(|x| -x).collect();
    c.extend(neg);
    c
}

/// Reference penetration of vertex lists `a`, `b` over the candidate normals: `(depth, normal,
/// gap)` with `gap` the margin to the best candidate more than 1e-6 rad from the minimiser.
fn reference(a: &[Vec3], b: &[Vec3], cands: &[Vec3]) -> (f64, Vec3, f64) {
    let f = |n: &Vec3| h_of(a, n) + h_of(b, &-n);
    let vals: Vec<f64> = cands.iter().map(f).collect();
    let (ib, &best) = vals.iter().enumerate().min_by(|x, y| x.1.total_cmp(y.1)).unwrap();
    let nb = cands[ib];
    let second =
        cands.iter().zip(&vals).filter(|(n, _)| angle(n, &nb) > 1e-6).map(|(_, v)| *v).fold(f64::INFINITY, f64::min);
    (best, nb, second - best)
}

// ---------------------------------------------------------------------------------------------
// Tests.

#[test]
fn two_overlapping_balls() {
    let mut rng = Pcg64::seed_from_u64(11);
    let set = EpaSettings { rel_tol: 1e-8, ..settings() };
    // Shallow to moderate overlaps (up to 70 % of the smaller diameter) with the default budget;
    // deep ones (70-99 %, nearly concentric: the overlap is almost the same along every normal, so
    // EPA must refine the whole sphere) with the default budget only as bounds.
    for deep in [false, true] {
        let (mut max_rel, mut max_ang) = (0.0f64, 0.0f64);
        let (mut its, mut calls) = (Vec::new(), Vec::new());
        let mut unconverged = 0;
        let n = 2000;
        for _ in 0..n {
            let ra: f64 = rng.random_range(0.2..2.0);
            let rb: f64 = rng.random_range(0.2..2.0);
            let ca = Vec3::new(rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0));
            let u = unit(&mut rng);
            let frac: f64 = if deep {
                rng.random_range(0.7..0.99)
            } else if rng.random_bool(0.3) {
                10f64.powf(rng.random_range(-6.0..-2.0))
            } else {
                rng.random_range(0.0..0.7)
            };
            let depth = frac * 2.0 * ra.min(rb);
            let dist = ra + rb - depth;
            let cb = ca + u * dist;
            let guess = if rng.random_bool(0.5) { u + unit(&mut rng) * 0.3 } else { unit(&mut rng) };
            let o = epa_penetration(ball(ca, ra), ball(cb, rb), &guess, &set).expect("balls overlap");
            assert!(finite(&o), "{o:?}");
            let rel = (o.depth - depth).abs() / depth;
            // Bounds, up to the round-off of the coordinates (|c| < 10).
            assert!(o.depth >= depth * (1.0 - 1e-12) - 1e-14, "depth is an upper bound: {o:?} vs {depth}");
            assert!(o.lower <= depth * (1.0 + 1e-12) + 1e-14, "lower bound: {o:?} vs {depth}");
            if deep {
                assert!(rel < 1e-3, "deep: depth {} vs {depth}: rel {rel:e} {o:?}", o.depth);
            } else {
                assert!(o.converged && rel < 1e-6, "depth {} vs {depth}: rel {rel:e} {o:?}", o.depth);
                // A normal error θ costs |Δ| θ²/2 of depth: the depth tolerance bounds θ.
                let ang = angle(&o.normal, &u);
                assert!(ang < (2.0 * 1e-6 * depth / dist).sqrt() + 1e-7, "normal {ang:e} {o:?}");
                max_ang = max_ang.max(ang);
            }
            // Witness points lie on (or within tolerance inside) the balls.
            assert!((o.pa - ca).norm() <= ra * (1.0 + 1e-12) && (o.pb - cb).norm() <= rb * (1.0 + 1e-12));
            max_rel = max_rel.max(rel);
            unconverged += (!o.converged) as usize;
            its.push(o.iterations as f64);
            calls.push(o.support_calls as f64);
        }
        eprintln!(
            "balls, {} ({n} pairs, rel_tol 1e-8): max depth rel. error {max_rel:.2e}, {}, not converged \
             {unconverged}\n  iterations: {}\n  support calls: {}",
            if deep { "deep 70-99 %" } else { "overlap up to 70 % of the smaller diameter" },
            if deep { "normal not checked".to_string() } else { format!("max normal angle {max_ang:.2e} rad") },
            distribution(&mut its),
            distribution(&mut calls)
        );
    }
}

#[test]
fn ball_against_box() {
    // A curved set against a polytope: D is a rounded box. Reference: a ball of radius r at local
    // position q of a box of half-lengths h overlaps by r + (distance to the nearest face) when q
    // is inside, by r − |q − clamp(q)| when outside.
    let mut rng = Pcg64::seed_from_u64(17);
    let set = EpaSettings { rel_tol: 1e-8, max_iterations: 2000, max_faces: 8192, ..settings() };
    let (mut max_rel, mut max_ang, mut count) = (0.0f64, 0.0f64, 0);
    let mut its = Vec::new();
    for _ in 0..4000 {
        let bx = BoxS {
            c: Vec3::new(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0)),
            r: rotation(&mut rng),
            l: Vec3::new(rng.random_range(0.2..2.0), rng.random_range(0.2..2.0), rng.random_range(0.2..2.0)),
        };
        let r: f64 = rng.random_range(0.1..1.0);
        let h = bx.l * 0.5;
        let q = Vec3::new(
            rng.random_range(-1.0..1.0) * (h.x + r),
            rng.random_range(-1.0..1.0) * (h.y + r),
            rng.random_range(-1.0..1.0) * (h.z + r),
        );
        let p = bx.c + bx.r * q;
        let clamp = Vec3::new(q.x.clamp(-h.x, h.x), q.y.clamp(-h.y, h.y), q.z.clamp(-h.z, h.z));
        let (depth, n_loc) = if clamp == q {
            let mut best = (f64::INFINITY, Vec3::zeros());
            for k in 0..3 {
                let d = h[k] - q[k].abs();
                if d < best.0 {
                    let mut n = Vec3::zeros();
                    n[k] = -q[k].signum();
                    best = (d, n);
                }
            }
            (r + best.0, best.1)
        } else {
            let off = clamp - q;
            (r - off.norm(), off.normalize())
        };
        let normal = bx.r * n_loc;
        let guess = unit(&mut rng);
        let o = epa_penetration(ball(p, r), |v: &Vec3| bx.support(v), &guess, &set);
        let o2 = epa_penetration(|v: &Vec3| bx.support(v), ball(p, r), &-guess, &set);
        if depth < -1e-9 {
            assert!(o.is_none() && o2.is_none(), "apart by {:e}: {o:?} {o2:?}", -depth);
            continue;
        }
        if depth < 1e-6 {
            continue;
        }
        count += 1;
        for (o, s) in [(o, 1.0), (o2, -1.0)] {
            let o = o.expect("ball overlaps the box");
            assert!(finite(&o) && o.converged, "{o:?}");
            let rel = (o.depth - depth).abs() / depth;
            assert!(rel < 1e-6, "depth {} vs {depth}: rel {rel:e} {o:?}", o.depth);
            let ang = angle(&(o.normal * s), &normal);
            assert!(ang < (2.0 * 1e-6 * depth / r).sqrt() + 1e-7, "normal off by {ang:e}: {o:?} vs {normal:?}");
            max_rel = max_rel.max(rel);
            max_ang = max_ang.max(ang);
            its.push(o.iterations as f64);
        }
    }
    assert!(count > 1000);
    eprintln!(
        "ball against box (rel_tol 1e-8): {count} overlapping pairs, both orders; max depth rel. error {max_rel:.2e}, \
         max normal angle {max_ang:.2e} rad\n  iterations: {}",
        distribution(&mut its)
    );
}

#[test]
fn axis_aligned_boxes_exact() {
    let mut rng = Pcg64::seed_from_u64(12);
    let mut max_err = 0.0f64;
    let mut its = Vec::new();
    for _ in 0..5000 {
        let mk = |rng: &mut Pcg64, c: Vec3| BoxS {
            c,
            r: Matrix3::identity(),
            l: Vec3::new(rng.random_range(0.2..3.0), rng.random_range(0.2..3.0), rng.random_range(0.2..3.0)),
        };
        let ca = Vec3::new(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0), 0.0);
        let a = mk(&mut rng, ca);
        let half = (a.l + Vec3::new(3.0, 3.0, 3.0)) * 0.5;
        let off = Vec3::new(
            rng.random_range(-half.x..half.x),
            rng.random_range(-half.y..half.y),
            rng.random_range(-half.z..half.z),
        );
        let b = mk(&mut rng, a.c + off);
        // Reference: overlap of the intervals, the least one and its direction.
        let mut best = (f64::INFINITY, Vec3::zeros());
        let mut apart = false;
        for k in 0..3 {
            let (amin, amax) = (a.c[k] - 0.5 * a.l[k], a.c[k] + 0.5 * a.l[k]);
            let (bmin, bmax) = (b.c[k] - 0.5 * b.l[k], b.c[k] + 0.5 * b.l[k]);
            for (ov, s) in [(amax - bmin, 1.0), (bmax - amin, -1.0)] {
                apart |= ov < 0.0;
                if ov < best.0 {
                    let mut n = Vec3::zeros();
                    n[k] = s;
                    best = (ov, n);
                }
            }
        }
        let guess = if rng.random_bool(0.5) { b.c - a.c } else { unit(&mut rng) };
        let o = epa_penetration(|v: &Vec3| a.support(v), |v: &Vec3| b.support(v), &guess, &settings());
        if apart {
            assert!(o.is_none(), "apart boxes: {o:?}");
            continue;
        }
        let o = o.expect("overlapping boxes");
        assert!(finite(&o) && o.converged, "{o:?}");
        let err = (o.depth - best.0).abs();
        assert!(err < 1e-12, "depth {} vs {}: {o:?}", o.depth, best.0);
        // The least overlap is unique unless two axes tie.
        let mut ovs = Vec::new();
        for k in 0..3 {
            ovs.push(a.c[k] + 0.5 * a.l[k] - (b.c[k] - 0.5 * b.l[k]));
            ovs.push(b.c[k] + 0.5 * b.l[k] - (a.c[k] - 0.5 * a.l[k]));
        }
        ovs.sort_by(f64::total_cmp);
        if ovs[1] - ovs[0] > 1e-9 {
            assert!((o.normal - best.1).norm() < 1e-12, "normal {:?} vs {:?}", o.normal, best.1);
        }
        // Witness points on the contact faces: pa on A's face along n, pb on B's face along −n.
        assert!((o.normal.dot(&o.pa) - o.normal.dot(&a.support(&o.normal))).abs() < 1e-12);
        assert!((o.normal.dot(&o.pb) - o.normal.dot(&b.support(&-o.normal))).abs() < 1e-12);
        max_err = max_err.max(err);
        its.push(o.iterations as f64);
    }
    eprintln!("axis-aligned boxes: max depth error {max_err:.2e}; iterations: {}", distribution(&mut its));
}

/// A random pair family: vertex lists (world frame) with their SAT candidate set.
struct PolyPair {
    a: Vec<Vec3>,
    b: Vec<Vec3>,
    /// Box supports (Eq. 33) instead of the vertex scan, for the box family.
    boxes: Option<(BoxS, BoxS)>,
    cands: Vec<Vec3>,
    size: f64,
}

fn random_box(rng: &mut Pcg64) -> BoxS {
    BoxS {
        c: Vec3::zeros(),
        r: rotation(rng),
        l: Vec3::new(rng.random_range(0.2..2.0), rng.random_range(0.2..2.0), rng.random_range(0.2..2.0)),
    }
}

fn random_hull(rng: &mut Pcg64) -> Vec<Vec3> {
    let n = rng.random_range(6..=30);
    let ax = Vec3::new(rng.random_range(0.2..1.5), rng.random_range(0.2..1.5), rng.random_range(0.2..1.5));
    let r = rotation(rng);
    let mut p: Vec<Vec3> = (0..n)
        .map(|_| {
            let u = unit(rng) * rng.random::<f64>().cbrt();
            r * u.component_mul(&ax)
        })
        .collect();
    let mean = p.iter().sum::<Vec3>() / n as f64;
    p.iter_mut().for_each(|x| *x -= mean);
    p
}

/// Place the pair: `B` moved from `A`'s centre along a random `u` to `s` times the touching
/// separation (overlap for `s < 1`), both shifted to a random position.
fn place(rng: &mut Pcg64, a0: &[Vec3], b0: &[Vec3], cands: &[Vec3]) -> (Vec3, Vec3, Vec3) {
    let u = unit(rng);
    let t_max = cands
        .iter()
        .filter(|n| n.dot(&u) > 1e-12)
        .map(|n| (h_of(a0, n) + h_of(b0, &-n)) / n.dot(&u))
        .fold(f64::INFINITY, f64::min);
    let r: f64 = rng.random();
    let s = if r < 0.08 {
        1.0 + 10f64.powf(rng.random_range(-6.0..-1.0)) // apart
    } else if r < 0.2 {
        1.0 - 10f64.powf(rng.random_range(-9.0..-3.0)) // shallow
    } else {
        rng.random_range(0.0..1.0)
    };
    let ca = Vec3::new(rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0));
    (ca, ca + u * (t_max * s), u)
}

#[derive(Default)]
struct Report {
    pairs: usize,
    overlapping: usize,
    apart: usize,
    max_rel: f64,
    max_abs: f64,
    max_ang: f64,
    max_sym: f64,
    max_witness: f64,
    unconverged: usize,
    its: Vec<f64>,
    calls: Vec<f64>,
    fails: Vec<String>,
}

/// A boxed support map.
type SupportFn<'a> = Box<dyn Fn(&Vec3) -> Vec3 + 'a>;

fn run_polytopes(name: &str, seed: u64, gen: impl Fn(&mut Pcg64) -> PolyPair + Sync) {
    let n = pairs();
    let reports: Vec<Report> = (0..n)
        .into_par_iter()
        .map(|i| {
            let mut rng = Pcg64::seed_from_u64(seed.wrapping_mul(1_000_003).wrapping_add(i as u64));
            let mut rep = Report::default();
            let pp = gen(&mut rng);
            let (ca, cb, u) = place(&mut rng, &pp.a, &pp.b, &pp.cands);
            let a: Vec<Vec3> = pp.a.iter().map(|x| x + ca).collect();
            let b: Vec<Vec3> = pp.b.iter().map(|x| x + cb).collect();
            let (d_ref, n_ref, gap) = reference(&a, &b, &pp.cands);
            let boxes = pp.boxes.map(|(x, y)| (BoxS { c: ca, ..x }, BoxS { c: cb, ..y }));
            let guess = if rng.random_bool(0.5) { u } else { unit(&mut rng) };
            let run = |flip: bool| {
                catch_unwind(AssertUnwindSafe(|| {
                    let set = settings();
                    let (g, sa, sb): (Vec3, SupportFn, SupportFn) = match boxes {
                        Some((x, y)) => (guess, Box::new(move |v| x.support(v)), Box::new(move |v| y.support(v))),
                        None => (guess, Box::new(|v| scan(&a, v)), Box::new(|v| scan(&b, v))),
                    };
                    if flip {
                        epa_penetration(sb, sa, &-g, &set)
                    } else {
                        epa_penetration(sa, sb, &g, &set)
                    }
                }))
            };
            rep.pairs = 1;
            let size = pp.size;
            for flip in [false, true] {
                let o = match run(flip) {
                    Ok(o) => o,
                    Err(_) => {
                        rep.fails.push(format!("panic (flip {flip}) pair {i}"));
                        continue;
                    }
                };
                if d_ref < -1e-12 * size {
                    if !flip {
                        rep.apart += 1;
                    }
                    if let Some(o) = o {
                        rep.fails.push(format!("pair {i} apart by {:e} but {o:?}", -d_ref));
                    }
                    continue;
                }
                let Some(o) = o else {
                    if d_ref > 1e-12 * size {
                        rep.fails.push(format!("pair {i} (flip {flip}) overlaps by {d_ref:e} but None"));
                    }
                    continue;
                };
                if !finite(&o) {
                    rep.fails.push(format!("pair {i}: non-finite or inconsistent {o:?}"));
                    continue;
                }
                if !flip {
                    rep.overlapping += 1;
                }
                let err = (o.depth - d_ref).abs();
                let rel = err / d_ref.max(1e-300);
                // 1e-9 relative, with a round-off floor of 1e-13 size for the shallowest pairs.
                if err > 1e-9 * d_ref + 1e-13 * size {
                    rep.fails.push(format!("pair {i} (flip {flip}): depth {} vs {d_ref} (rel {rel:e}) {o:?}", o.depth));
                }
                if d_ref > 1e-6 * size {
                    rep.max_rel = rep.max_rel.max(rel);
                }
                rep.max_abs = rep.max_abs.max(err / size);
                let nn = if flip { -o.normal } else { o.normal };
                if gap > 1e-6 * size {
                    let ang = angle(&nn, &n_ref);
                    rep.max_ang = rep.max_ang.max(ang);
                    if ang > 1e-9 {
                        rep.fails.push(format!("pair {i} (flip {flip}): normal off by {ang:e} rad {o:?}"));
                    }
                }
                // Witness points on the supporting planes of the contact faces.
                let (xa, xb) = if flip { (&b, &a) } else { (&a, &b) };
                let wa = (h_of(xa, &o.normal) - o.normal.dot(&o.pa)).abs();
                let wb = (h_of(xb, &-o.normal) + o.normal.dot(&o.pb)).abs();
                rep.max_witness = rep.max_witness.max(wa.max(wb) / size);
                if wa.max(wb) > 1e-9 * size {
                    rep.fails.push(format!("pair {i} (flip {flip}): witness off its plane by {:e}", wa.max(wb)));
                }
                rep.unconverged += (!o.converged) as usize;
                rep.its.push(o.iterations as f64);
                rep.calls.push(o.support_calls as f64);
            }
            // Symmetry: A–B and B–A.
            if let (Ok(Some(x)), Ok(Some(y))) = (run(false), run(true)) {
                let ds = (x.depth - y.depth).abs();
                rep.max_sym = rep.max_sym.max(ds / size);
                if ds > 1e-9 * d_ref.max(0.0) + 1e-13 * size {
                    rep.fails.push(format!("pair {i}: A-B depth {} vs B-A {}", x.depth, y.depth));
                }
                if gap > 1e-6 * size && angle(&x.normal, &-y.normal) > 1e-9 {
                    rep.fails.push(format!("pair {i}: A-B normal {:?} vs B-A {:?}", x.normal, y.normal));
                }
            }
            rep
        })
        .collect();
    let mut t = Report::default();
    for r in reports {
        t.pairs += r.pairs;
        t.overlapping += r.overlapping;
        t.apart += r.apart;
        t.max_rel = t.max_rel.max(r.max_rel);
        t.max_abs = t.max_abs.max(r.max_abs);
        t.max_ang = t.max_ang.max(r.max_ang);
        t.max_sym = t.max_sym.max(r.max_sym);
        t.max_witness = t.max_witness.max(r.max_witness);
        t.unconverged += r.unconverged;
        t.its.extend(r.its);
        t.calls.extend(r.calls);
        t.fails.extend(r.fails);
    }
    eprintln!(
        "{name}: {} pairs ({} overlapping, {} apart), both orders\n  max depth error: {:.2e} relative (depth > 1e-6 \
         size), {:.2e} size; max normal angle {:.2e} rad (unique minima); max A-B/B-A depth difference {:.2e} \
         size; max witness off-plane {:.2e} size; not converged {}\n  iterations: {}\n  support calls: {}",
        t.pairs,
        t.overlapping,
        t.apart,
        t.max_rel,
        t.max_abs,
        t.max_ang,
        t.max_sym,
        t.max_witness,
        t.unconverged,
        distribution(&mut t.its),
        distribution(&mut t.calls)
    );
    for f in t.fails.iter().take(10) {
        eprintln!("  FAIL {f}");
    }
    assert!(t.fails.is_empty(), "{name}: {} failures", t.fails.len());
}

#[test]
fn random_rotated_boxes_vs_sat() {
    run_polytopes("rotated boxes", 13, |rng| {
        let (x, y) = (random_box(rng), random_box(rng));
        let (ax, ay) = (x.axes(), y.axes());
        let cands = candidates(&ax, &ax, &ay, &ay);
        let size = x.l.min().min(y.l.min());
        PolyPair { a: x.vertices(), b: y.vertices(), boxes: Some((x, y)), cands, size }
    });
}

#[test]
fn random_polytopes_vs_sat() {
    run_polytopes("random hulls (6-30 points)", 14, |rng| {
        let (a, b) = (random_hull(rng), random_hull(rng));
        let (fa, ea) = hull_features(&a);
        let (fb, eb) = hull_features(&b);
        let cands = candidates(&fa, &ea, &fb, &eb);
        let ext = |p: &[Vec3]| p.iter().map(|x| x.norm()).fold(0.0, f64::max);
        let size = ext(&a).min(ext(&b));
        PolyPair { a, b, boxes: None, cands, size }
    });
}

#[test]
fn point_kernel_inside_box() {
    let mut rng = Pcg64::seed_from_u64(15);
    let mut max_err = 0.0f64;
    for _ in 0..2000 {
        let bx = BoxS {
            c: Vec3::new(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0)),
            r: rotation(&mut rng),
            l: Vec3::new(rng.random_range(0.2..2.0), rng.random_range(0.2..2.0), rng.random_range(0.2..2.0)),
        };
        let local = Vec3::new(
            rng.random_range(-0.5..0.5) * bx.l.x,
            rng.random_range(-0.5..0.5) * bx.l.y,
            rng.random_range(-0.5..0.5) * bx.l.z,
        );
        let p = bx.c + bx.r * local;
        // Reference: nearest face; the normal from the point (A) to the box (B) is minus its
        // outward normal.
        let ax = bx.axes();
        let mut best = (f64::INFINITY, Vec3::zeros());
        for k in 0..3 {
            for s in [1.0, -1.0] {
                let dist = 0.5 * bx.l[k] - s * local[k];
                if dist < best.0 {
                    best = (dist, -ax[k] * s);
                }
            }
        }
        for flip in [false, true] {
            let guess = unit(&mut rng);
            let o = if flip {
                epa_penetration(|v: &Vec3| bx.support(v), move |_: &Vec3| p, &-guess, &settings())
            } else {
                epa_penetration(move |_: &Vec3| p, |v: &Vec3| bx.support(v), &guess, &settings())
            }
            .expect("point inside");
            assert!(finite(&o) && o.converged, "{o:?}");
            let err = (o.depth - best.0).abs();
            assert!(err < 1e-12 + 1e-9 * best.0, "depth {} vs {}", o.depth, best.0);
            let n = if flip { -o.normal } else { o.normal };
            assert!(angle(&n, &best.1) < 1e-9, "normal {n:?} vs {:?}", best.1);
            let pt = if flip { o.pb } else { o.pa };
            assert!((pt - p).norm() < 1e-12, "witness of the point kernel");
            max_err = max_err.max(err);
        }
    }
    // A point outside.
    let bx = BoxS { c: Vec3::zeros(), r: Matrix3::identity(), l: Vec3::new(1.0, 1.0, 1.0) };
    let p = Vec3::new(0.6, 0.1, 0.0);
    assert!(epa_penetration(move |_: &Vec3| p, |v: &Vec3| bx.support(v), &Vec3::x(), &settings()).is_none());
    eprintln!("point kernel in a box: max depth error {max_err:.2e}");
}

#[test]
fn segment_kernel_through_box() {
    let mut rng = Pcg64::seed_from_u64(16);
    let (mut max_err, mut count, mut its) = (0.0f64, 0, Vec::new());
    for _ in 0..4000 {
        let bx = BoxS {
            c: Vec3::new(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0)),
            r: rotation(&mut rng),
            l: Vec3::new(rng.random_range(0.2..2.0), rng.random_range(0.2..2.0), rng.random_range(0.2..2.0)),
        };
        let mid = bx.c + bx.r * Vec3::new(rng.random_range(-0.6..0.6), rng.random_range(-0.6..0.6), 0.0);
        let dir = unit(&mut rng) * rng.random_range(0.1..2.0);
        let seg = [mid - dir, mid + dir];
        let ax = bx.axes();
        let mut cands: Vec<Vec3> = ax.to_vec();
        for a in &ax {
            let x = a.cross(&dir);
            if x.norm() > 1e-9 {
                cands.push(x.normalize());
            }
        }
        let neg: Vec<Vec3> = cands.iter().map(|x| -x).collect();
        cands.extend(neg);
        let verts = bx.vertices();
        let (d_ref, _, _) = reference(&seg, &verts, &cands);
        let guess = unit(&mut rng);
        let o = epa_penetration(|v: &Vec3| scan(&seg, v), |v: &Vec3| bx.support(v), &guess, &settings());
        let o2 = epa_penetration(|v: &Vec3| bx.support(v), |v: &Vec3| scan(&seg, v), &-guess, &settings());
        if d_ref < -1e-12 {
            assert!(o.is_none() && o2.is_none(), "apart by {:e}: {o:?}", -d_ref);
            continue;
        }
        if d_ref < 1e-12 {
            continue;
        }
        for o in [o, o2] {
            let o = o.expect("segment through the box");
            assert!(finite(&o) && o.converged, "{o:?}");
            let err = (o.depth - d_ref).abs();
            assert!(err < 1e-9 * d_ref + 1e-13, "depth {} vs {d_ref}: {o:?}", o.depth);
            max_err = max_err.max(err / d_ref);
            its.push(o.iterations as f64);
        }
        count += 1;
    }
    assert!(count > 1000);
    eprintln!(
        "segment kernel through a box: {count} overlapping, max depth rel. error {max_err:.2e}; iterations: {}",
        distribution(&mut its)
    );
}

#[test]
fn degenerate_inputs() {
    let set = settings();
    let bx = |c: Vec3, l: f64| BoxS { c, r: Matrix3::identity(), l: Vec3::new(l, l, l) };
    let sup = |b: BoxS| move |v: &Vec3| b.support(v);
    let guesses =
        [Vec3::x(), Vec3::new(1.0, 1.0, 1.0), Vec3::zeros(), Vec3::new(f64::NAN, 0.0, 0.0), Vec3::new(1e300, 0.0, 1.0)];
    let check = |o: &Option<EpaOutput>| {
        if let Some(o) = o {
            assert!(finite(o), "{o:?}");
        }
    };
    for g in &guesses {
        // Identical boxes: depth = edge length along any axis.
        let o = epa_penetration(sup(bx(Vec3::zeros(), 1.0)), sup(bx(Vec3::zeros(), 1.0)), g, &set).unwrap();
        check(&Some(o));
        assert!((o.depth - 1.0).abs() < 1e-12 && o.converged, "identical boxes {o:?}");
        // Coincident balls: depth = rA + rB.
        let o = epa_penetration(ball(Vec3::zeros(), 1.0), ball(Vec3::zeros(), 0.5), g, &set).unwrap();
        check(&Some(o));
        assert!((o.depth - 1.5).abs() < 1e-6, "coincident balls {o:?}");
        // Boxes touching exactly face to face, and at 1e-12 overlap / separation.
        for (gap, expect) in [(0.0, Some(0.0)), (-1e-12, Some(1e-12)), (1e-12, None), (-1e-9, Some(1e-9))] {
            let o = epa_penetration(sup(bx(Vec3::zeros(), 1.0)), sup(bx(Vec3::new(1.0 + gap, 0.3, 0.2), 1.0)), g, &set);
            check(&o);
            match expect {
                Some(d) if d > 0.0 => {
                    let o = o.expect("tiny overlap");
                    assert!((o.depth - d).abs() < 1e-15, "tiny overlap {gap}: {o:?}");
                    assert!(angle(&o.normal, &Vec3::x()) < 1e-9, "{o:?}");
                }
                Some(_) => assert!(o.is_none_or(|o| o.depth < 1e-15), "touching {o:?}"),
                None => assert!(o.is_none(), "apart by 1e-12: {o:?}"),
            }
        }
        // Balls touching and at tiny overlap.
        for (gap, some) in [(0.0, false), (-1e-12, true), (1e-12, false)] {
            let o = epa_penetration(ball(Vec3::zeros(), 1.0), ball(Vec3::new(2.0 + gap, 0.0, 0.0), 1.0), g, &set);
            check(&o);
            if let Some(o) = o {
                assert!(o.depth < 1e-10, "{o:?}");
            } else {
                assert!(!some || gap == 0.0, "tiny ball overlap missed");
            }
        }
        // Point kernels: coincident, apart; point on / off a segment; crossing segments.
        let p = Vec3::new(0.3, -0.2, 0.1);
        let q = p + Vec3::new(1e-3, 0.0, 0.0);
        let pt = |x: Vec3| move |_: &Vec3| x;
        let o = epa_penetration(pt(p), pt(p), g, &set);
        check(&o);
        assert!(o.is_some_and(|o| o.depth == 0.0), "coincident points {o:?}");
        assert!(epa_penetration(pt(p), pt(q), g, &set).is_none(), "points apart");
        let seg = |a: Vec3, b: Vec3| move |v: &Vec3| if v.dot(&(b - a)) > 0.0 { b } else { a };
        let o = epa_penetration(pt(p), seg(p - Vec3::y(), p + Vec3::y() * 2.0), g, &set);
        check(&o);
        assert!(o.is_some_and(|o| o.depth < 1e-12), "point on a segment {o:?}");
        assert!(epa_penetration(pt(q), seg(p - Vec3::y(), p + Vec3::y()), g, &set).is_none());
        let o = epa_penetration(
            seg(p - Vec3::x(), p + Vec3::x()),
            seg(p - Vec3::y() - Vec3::z(), p + Vec3::y() + Vec3::z()),
            g,
            &set,
        );
        check(&o);
        assert!(o.is_some_and(|o| o.depth < 1e-12), "crossing segments {o:?}");
        let o = epa_penetration(
            seg(p - Vec3::x(), p + Vec3::x()),
            seg(q - Vec3::y() + Vec3::z() * 1e-3, q + Vec3::y()),
            g,
            &set,
        );
        assert!(o.is_none(), "skew segments apart {o:?}");
        // A flat square (a face kernel) through a box, and a flat square against a flat square.
        let sq = |c: Vec3| move |v: &Vec3| c + Vec3::new(0.5 * sgn(v.x), 0.5 * sgn(v.y), 0.0);
        let o = epa_penetration(sq(Vec3::new(0.0, 0.0, 0.45)), sup(bx(Vec3::zeros(), 1.0)), g, &set).unwrap();
        check(&Some(o));
        assert!((o.depth - 0.05).abs() < 1e-12, "square through a box {o:?}");
        let o = epa_penetration(sq(Vec3::zeros()), sq(Vec3::new(0.3, 0.2, 0.0)), g, &set);
        check(&o);
        assert!(o.is_some_and(|o| o.depth < 1e-12), "coplanar squares {o:?}");
        // Huge and tiny scales.
        for s in [1e-8, 1e6] {
            let o =
                epa_penetration(sup(bx(Vec3::zeros(), s)), sup(bx(Vec3::new(0.9, 0.3, 0.1) * s, s)), g, &set).unwrap();
            check(&Some(o));
            assert!((o.depth - 0.1 * s).abs() < 1e-12 * s, "scale {s}: {o:?}");
        }
        // Far from the origin.
        let c = Vec3::new(1e4, -2e4, 3e3);
        let o = epa_penetration(sup(bx(c, 1.0)), sup(bx(c + Vec3::new(0.2, 0.95, 0.1), 1.0)), g, &set).unwrap();
        assert!((o.depth - 0.05).abs() < 1e-9, "far {o:?}");
    }
    // Non-finite support points.
    assert!(
        epa_penetration(|_: &Vec3| Vec3::new(f64::NAN, 0.0, 0.0), ball(Vec3::zeros(), 1.0), &Vec3::x(), &set).is_none()
    );
    // Iteration caps: a coarse budget still gives valid bounds.
    let tight = EpaSettings { rel_tol: 0.0, abs_tol: 0.0, max_iterations: 5, max_faces: 16 };
    let o = epa_penetration(ball(Vec3::zeros(), 1.0), ball(Vec3::new(1.5, 0.2, 0.1), 1.0), &Vec3::y(), &tight).unwrap();
    let exact = 2.0 - Vec3::new(1.5, 0.2, 0.1).norm();
    assert!(finite(&o) && !o.converged && o.lower <= exact + 1e-12 && o.depth >= exact - 1e-12, "{o:?}");
}

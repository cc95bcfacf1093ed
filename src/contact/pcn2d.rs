//! The 2D narrow phase of support-map shapes (superellipses, poly-superellipses, disks): the
//! parametric common normal in one parameter, the angle θ of the normal n = (cos θ, sin θ).
//!
//! For two convex shapes A, B with world support maps `p_A`, `p_B`, the overlap of their
//! projections on n is `g(θ) = n·(p_A(n) − p_B(−n))`; they are separated iff `g < 0` for some n,
//! and the penetration depth is the minimum of `g` over θ, reached at the common normal (the
//! minimum translation distance). By the envelope theorem `g'(θ) = t·(p_A(n) − p_B(−n))` with
//! `t = (−sin θ, cos θ)`: the 2D form of the PCN condition (Eq. 16) that the segment joining the
//! two support points is parallel to the common normal. Both come from two support calls.
//!
//! A contact carried from the previous step starts from its normal (Algorithm 1's warm start) and
//! brackets the root of `g'` around it; a new one samples [`SAMPLES`] directions first (every
//! local minimum of `g` is bracketed by the samples for the shapes here: the sample spacing is
//! below the angular width of a superellipse's flattest side at ε ≥ 0.1). The root is found by the
//! Illinois variant of regula falsi to 1e-13 rad.

use super::Touch;
use crate::math::{Real, Vec2, D2};
use crate::shape::{Superellipse, Wall};
use nalgebra::UnitComplex;

/// Directions sampled for a contact without a warm start.
pub const SAMPLES: usize = 64;

/// A 2D shape placed in the world for the narrow phase.
#[derive(Clone, Copy, Debug)]
pub enum Placed2<'a> {
    /// A disk: centre and radius.
    Disk(Vec2, Real),
    /// A (poly-)superellipse: the shape, its frame's origin and rotation.
    Superellipse(&'a Superellipse, Vec2, UnitComplex<Real>),
    /// A segment (a finite wall): its two world vertices.
    Segment(Vec2, Vec2),
}

impl<'a> Placed2<'a> {
    /// The placement of a 2D body's shape (`None` for walls).
    pub fn of(s: &'a crate::shape::Shape2, st: &crate::state::State<D2>) -> Option<Placed2<'a>> {
        match s {
            crate::shape::Shape2::Disk(d) => Some(Placed2::Disk(st.pos, d.radius)),
            crate::shape::Shape2::Superellipse(e) => {
                Some(Placed2::Superellipse(e, e.shape_origin(&st.pos, &st.ori), st.ori))
            }
            crate::shape::Shape2::Fwall(f) => {
                let [a, b] = f.vertices(&st.pos, &st.ori);
                Some(Placed2::Segment(a, b))
            }
            crate::shape::Shape2::Wall(_) | crate::shape::Shape2::Clump(_) => None,
        }
    }
    /// World support point along the unit direction `n`.
    #[inline]
    pub fn support(&self, n: &Vec2) -> Vec2 {
        match self {
            Placed2::Disk(c, r) => c + n * *r,
            Placed2::Superellipse(s, o, q) => s.world_support(o, q, n),
            Placed2::Segment(a, b) => {
                if n.dot(a) >= n.dot(b) {
                    *a
                } else {
                    *b
                }
            }
        }
    }
    /// A point inside the shape (its centre).
    fn centre(&self) -> Vec2 {
        match self {
            Placed2::Disk(c, _) => *c,
            Placed2::Superellipse(s, o, q) => o + q * s.centroid(),
            Placed2::Segment(a, b) => 0.5 * (a + b),
        }
    }
    /// Equivalent radius (for the rolling law).
    fn radius(&self) -> Real {
        match self {
            Placed2::Disk(_, r) => *r,
            Placed2::Superellipse(s, _, _) => (s.area() / std::f64::consts::PI).sqrt(),
            Placed2::Segment(a, b) => 0.5 * (b - a).norm(),
        }
    }
}

/// `(g, g', p_A, p_B)` at angle θ.
#[inline]
fn eval(a: &Placed2, b: &Placed2, th: Real) -> (Real, Real, Vec2, Vec2) {
    let (s, c) = th.sin_cos();
    let n = Vec2::new(c, s);
    let (pa, pb) = (a.support(&n), b.support(&-n));
    let d = pa - pb;
    (n.dot(&d), Vec2::new(-s, c).dot(&d), pa, pb)
}

/// Root of `g'` in `[lo, hi]` (`g'(lo) < 0 < g'(hi)`): a minimum of `g`. Returns the angle and
/// the number of evaluations.
fn refine(a: &Placed2, b: &Placed2, mut lo: Real, mut flo: Real, mut hi: Real, mut fhi: Real) -> (Real, u32) {
    let mut side = 0;
    let mut it = 0;
    let mut x = 0.5 * (lo + hi);
    while it < 80 {
        it += 1;
        x = (lo * fhi - hi * flo) / (fhi - flo);
        if !(x > lo && x < hi) {
            x = 0.5 * (lo + hi);
        }
        let (_, fx, _, _) = eval(a, b, x);
        if fx == 0.0 || hi - lo < 1e-13 {
            break;
        }
        if fx < 0.0 {
            lo = x;
            flo = fx;
            if side == -1 {
                fhi *= 0.5;
            }
            side = -1;
        } else {
            hi = x;
            fhi = fx;
            if side == 1 {
                flo *= 0.5;
            }
            side = 1;
        }
    }
    (x, it)
}

/// Bracket the minimum of `g` nearest to `th0` by walking downhill in steps doubling from 0.02
/// rad; `None` if none is found within a full turn.
fn bracket_from(a: &Placed2, b: &Placed2, th0: Real) -> Option<(Real, Real, Real, Real, u32)> {
    let (_, d0, _, _) = eval(a, b, th0);
    if d0 == 0.0 {
        return Some((th0, -0.0, th0, 0.0, 1));
    }
    let dir = if d0 > 0.0 { -1.0 } else { 1.0 };
    let (mut prev, mut dprev) = (th0, d0);
    let mut step = 0.02;
    let mut n = 1;
    let mut walked = 0.0;
    while walked < std::f64::consts::TAU {
        let th = prev + dir * step;
        let (_, d, _, _) = eval(a, b, th);
        n += 1;
        walked += step;
        if (d > 0.0) != (dprev > 0.0) || d == 0.0 {
            return Some(if dir > 0.0 { (prev, dprev, th, d, n) } else { (th, d, prev, dprev, n) });
        }
        prev = th;
        dprev = d;
        step = (step * 2.0).min(0.5);
    }
    None
}

/// Contact of two placed 2D shapes (A is body 1): the normal from A to B, or `None` when
/// separated. `warm` is the previous step's normal. Also returns the number of evaluations.
pub fn pair(a: &Placed2, b: &Placed2, warm: Option<&Vec2>) -> (Option<Touch<D2>>, u32) {
    let mut evals = 0u32;
    let th = match warm.filter(|n| n.norm_squared() > 0.5) {
        Some(n) => {
            let Some((lo, flo, hi, fhi, k)) = bracket_from(a, b, n.y.atan2(n.x)) else { return (None, 1) };
            evals += k;
            let (th, k) = if hi > lo { refine(a, b, lo, flo, hi, fhi) } else { (lo, 0) };
            evals += k;
            th
        }
        None => {
            let h = std::f64::consts::TAU / SAMPLES as Real;
            let vals: Vec<(Real, Real, Real)> = (0..SAMPLES)
                .map(|i| {
                    let t = i as Real * h;
                    let (g, d, _, _) = eval(a, b, t);
                    (t, g, d)
                })
                .collect();
            evals += SAMPLES as u32;
            if vals.iter().any(|v| v.1 < 0.0) {
                return (None, evals);
            }
            // Every sign change − → + of g' between neighbouring samples brackets a minimum.
            let mut best: Option<(Real, Real)> = None;
            for i in 0..SAMPLES {
                let (t0, _, d0) = vals[i];
                let (_, _, d1) = vals[(i + 1) % SAMPLES];
                if d0 <= 0.0 && d1 > 0.0 {
                    let (t, k) = refine(a, b, t0, d0, t0 + h, d1);
                    evals += k;
                    let (g, _, _, _) = eval(a, b, t);
                    if best.is_none_or(|x| g < x.1) {
                        best = Some((t, g));
                    }
                }
            }
            match best {
                Some((t, _)) => t,
                None => return (None, evals),
            }
        }
    };
    let (g, _, pa, pb) = eval(a, b, th);
    evals += 1;
    if !(g > 0.0) || !g.is_finite() {
        return (None, evals);
    }
    let normal = Vec2::new(th.cos(), th.sin());
    let touch = Touch {
        normal,
        depth: g,
        point1: pa,
        point2: pb,
        contact_point: (pa + pb) * 0.5,
        radii: [a.radius(), b.radius()],
    };
    (Some(touch), evals)
}

/// Contact of an infinite 2D wall (body 1, position `pw`) with a placed shape: the normal is the
/// wall's sense (for `sense = 0` the side of the shape's centre), the deepest point the shape's
/// support along the inward normal.
pub fn wall_pair(w: &Wall, pw: &Vec2, b: &Placed2) -> Option<Touch<D2>> {
    let k = w.axis;
    let side: Real = match w.sense {
        0 => {
            if b.centre()[k] >= pw[k] {
                1.0
            } else {
                -1.0
            }
        }
        s => s as Real,
    };
    let mut normal = Vec2::zeros();
    normal[k] = side;
    let p2 = b.support(&-normal);
    let depth = (pw[k] - p2[k]) * side;
    if !(depth > 0.0) {
        return None;
    }
    let mut p1 = p2;
    p1[k] = pw[k];
    let r = b.radius();
    Some(Touch { normal, depth, point1: p1, point2: p2, contact_point: (p1 + p2) * 0.5, radii: [r, r] })
}

/// Contact of a segment wall (body 1, vertices `a`, `b`) with a disk (centre `c`, radius `r`): the
/// normal from the closest point of the segment to the centre, on either side.
pub fn segment_disk(a: &Vec2, b: &Vec2, c: &Vec2, r: Real) -> Option<Touch<D2>> {
    let ab = b - a;
    let t = ((c - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
    let q = a + ab * t;
    let d = c - q;
    let dist = d.norm();
    let depth = r - dist;
    if !(depth > 0.0) || dist == 0.0 {
        return None;
    }
    let normal = d / dist;
    let point2 = c - normal * r;
    Some(Touch { normal, depth, point1: q, point2, contact_point: (q + point2) * 0.5, radii: [r, r] })
}

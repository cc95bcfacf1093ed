//! The Gilbert–Johnson–Keerthi distance algorithm (Section 5.3, Algorithm 2 of the paper).
//!
//! GJK searches the point `v` of the Minkowski difference `D = A ⊖ B` closest to the origin, by
//! growing and shrinking a simplex of support points `w = S_A(−v) − S_B(v)` of `D`. For disjoint
//! convex sets `‖v‖` is their distance and the simplex's barycentric weights give the closest
//! points. The closest point of a simplex (point, segment, triangle, tetrahedron) is found by
//! Voronoi-region tests (C. Ericson, *Real-Time Collision Detection*, 2005, Sections 5.1.2–5.1.6),
//! which also yield the smallest sub-simplex containing `v` (Algorithm 2, lines 16–18).
//!
//! Sphero-shapes (a kernel swept by a sphere of radius `δ`) use it on the kernels: the penetration
//! depth is `δA + δB − d_AB` (Eq. 30); see [`crate::contact::hybrid`].

use crate::math::{Real, Vec3};

/// How a GJK run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GjkStatus {
    /// The distance is found to the requested relative tolerance.
    Converged,
    /// A lower bound of the distance exceeded the caller's separation threshold (Algorithm 2,
    /// line 9): the sets are farther apart than that; `distance` is a lower bound.
    Separated,
    /// The origin is (within round-off) inside the Minkowski difference: the sets intersect.
    Intersecting,
    /// The iteration limit was reached; the result is the best estimate.
    MaxIterations,
}

/// Result of [`gjk_distance`].
#[derive(Clone, Copy, Debug)]
pub struct GjkOutput {
    /// Distance between the sets (an upper bound within the tolerance; for
    /// [`GjkStatus::Separated`], the lower bound that proved the separation).
    pub distance: Real,
    /// Closest point of `A` (for [`GjkStatus::Separated`]: the simplex's point so far, not the
    /// closest one).
    pub pa: Vec3,
    /// Closest point of `B` (as `pa`).
    pub pb: Vec3,
    /// `pa − pb`, the closest point of `A ⊖ B` to the origin; for [`GjkStatus::Separated`] the
    /// direction (from `B` to `A`) along which the separation was proved, which at the first
    /// iteration is the start direction itself.
    pub v: Vec3,
    /// Iterations (support-point evaluations of `D`).
    pub iterations: u32,
    /// How it ended.
    pub status: GjkStatus,
}

#[derive(Clone, Copy, Debug, Default)]
struct Vertex {
    w: Vec3,
    a: Vec3,
    b: Vec3,
}

/// The current simplex with the barycentric weights of its closest point.
#[derive(Clone, Copy, Debug, Default)]
struct Simplex {
    v: [Vertex; 4],
    lambda: [Real; 4],
    n: usize,
}

impl Simplex {
    fn keep(&mut self, idx: &[usize], lambda: &[Real]) {
        let old = self.v;
        for (k, (&i, &l)) in idx.iter().zip(lambda).enumerate() {
            self.v[k] = old[i];
            self.lambda[k] = l;
        }
        self.n = idx.len();
    }

    fn point(&self) -> Vec3 {
        (0..self.n).fold(Vec3::zeros(), |s, i| s + self.v[i].w * self.lambda[i])
    }

    fn witnesses(&self) -> (Vec3, Vec3) {
        (0..self.n).fold((Vec3::zeros(), Vec3::zeros()), |(pa, pb), i| {
            (pa + self.v[i].a * self.lambda[i], pb + self.v[i].b * self.lambda[i])
        })
    }

    /// Replace the simplex by the smallest sub-simplex containing its point closest to the origin;
    /// returns false when the origin lies inside the (full-dimensional) tetrahedron.
    fn reduce(&mut self) -> bool {
        match self.n {
            1 => {
                self.lambda[0] = 1.0;
                true
            }
            2 => {
                let (idx, l) = segment(&self.v[0].w, &self.v[1].w);
                self.keep_sub(&[0, 1], &idx, &l);
                true
            }
            3 => {
                let (idx, l) = triangle(&self.v[0].w, &self.v[1].w, &self.v[2].w);
                self.keep_sub(&[0, 1, 2], &idx, &l);
                true
            }
            _ => self.reduce_tetrahedron(),
        }
    }

    /// Keep the sub-simplex `sub` of the vertices `of` with weights `lambda`.
    fn keep_sub(&mut self, of: &[usize], sub: &Sub, lambda: &[Real; 3]) {
        let mut idx = [0; 3];
        for k in 0..sub.1 {
            idx[k] = of[sub.0[k]];
        }
        self.keep(&idx[..sub.1], &lambda[..sub.1]);
    }

    fn reduce_tetrahedron(&mut self) -> bool {
        let [p0, p1, p2, p3] = [self.v[0].w, self.v[1].w, self.v[2].w, self.v[3].w];
        // Faces with the vertex opposite to each.
        const FACES: [([usize; 3], usize); 4] = [([0, 1, 2], 3), ([0, 2, 3], 1), ([0, 3, 1], 2), ([1, 3, 2], 0)];
        let pts = [p0, p1, p2, p3];
        let vol = (p1 - p0).cross(&(p2 - p0)).dot(&(p3 - p0));
        let scale = (p1 - p0).norm() * (p2 - p0).norm() * (p3 - p0).norm();
        let degenerate = vol.abs() <= 1e-12 * scale;
        // The closest point of a tetrahedron not containing the origin is the closest of its four
        // faces' closest points; the side tests only decide containment (on slivers they are at
        // round-off level and must not pick the face).
        let mut best: Option<(Real, [usize; 3], Sub, [Real; 3])> = None;
        let mut inside = !degenerate;
        for (f, opp) in FACES {
            let (a, b, c) = (pts[f[0]], pts[f[1]], pts[f[2]]);
            let nrm = (b - a).cross(&(c - a));
            let side_origin = -a.dot(&nrm);
            let side_opp = (pts[opp] - a).dot(&nrm);
            if side_origin * side_opp < 0.0 {
                inside = false; // the origin is beyond this face
            }
            let (sub, l) = triangle(&a, &b, &c);
            let q = (0..sub.1).fold(Vec3::zeros(), |s, k| s + pts[f[sub.0[k]]] * l[k]);
            let d2 = q.norm_squared();
            if best.as_ref().is_none_or(|b| d2 < b.0) {
                best = Some((d2, f, sub, l));
            }
        }
        match if inside { None } else { best } {
            None => {
                // Inside every face: the origin is in the tetrahedron.
                let lam = barycentric_tetra(&pts);
                self.lambda = lam;
                false
            }
            Some((_, f, sub, l)) => {
                self.keep_sub(&f, &sub, &l);
                true
            }
        }
    }
}

/// Indices (into the caller's vertex list) and count of a sub-simplex.
type Sub = ([usize; 3], usize);

/// Closest point of the segment `[a, b]` to the origin: sub-simplex and weights.
fn segment(a: &Vec3, b: &Vec3) -> (Sub, [Real; 3]) {
    let ab = b - a;
    let t = -a.dot(&ab);
    if t <= 0.0 {
        return (([0, 0, 0], 1), [1.0, 0.0, 0.0]);
    }
    let den = ab.norm_squared();
    if t >= den {
        return (([1, 0, 0], 1), [1.0, 0.0, 0.0]);
    }
    let t = t / den;
    (([0, 1, 0], 2), [1.0 - t, t, 0.0])
}

/// Closest point of the triangle `abc` to the origin (Ericson, Section 5.1.5).
fn triangle(a: &Vec3, b: &Vec3, c: &Vec3) -> (Sub, [Real; 3]) {
    let ab = b - a;
    let ac = c - a;
    let d1 = -ab.dot(a);
    let d2 = -ac.dot(a);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (([0, 0, 0], 1), [1.0, 0.0, 0.0]);
    }
    let d3 = -ab.dot(b);
    let d4 = -ac.dot(b);
    if d3 >= 0.0 && d4 <= d3 {
        return (([1, 0, 0], 1), [1.0, 0.0, 0.0]);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (([0, 1, 0], 2), [1.0 - v, v, 0.0]);
    }
    let d5 = -ab.dot(c);
    let d6 = -ac.dot(c);
    if d6 >= 0.0 && d5 <= d6 {
        return (([2, 0, 0], 1), [1.0, 0.0, 0.0]);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (([0, 2, 0], 2), [1.0 - w, w, 0.0]);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (([1, 2, 0], 2), [1.0 - w, w, 0.0]);
    }
    let den = 1.0 / (va + vb + vc);
    let v = vb * den;
    let w = vc * den;
    (([0, 1, 2], 3), [1.0 - v - w, v, w])
}

/// Barycentric coordinates of the origin in the tetrahedron `p`.
fn barycentric_tetra(p: &[Vec3; 4]) -> [Real; 4] {
    let vol = |a: &Vec3, b: &Vec3, c: &Vec3, d: &Vec3| (b - a).cross(&(c - a)).dot(&(d - a));
    let o = Vec3::zeros();
    let total = vol(&p[0], &p[1], &p[2], &p[3]);
    if total == 0.0 {
        return [0.25; 4];
    }
    [
        vol(&o, &p[1], &p[2], &p[3]) / total,
        vol(&p[0], &o, &p[2], &p[3]) / total,
        vol(&p[0], &p[1], &o, &p[3]) / total,
        vol(&p[0], &p[1], &p[2], &o) / total,
    ]
}

/// Settings of a [`gjk_distance`] run.
#[derive(Clone, Copy, Debug)]
pub struct GjkSettings {
    /// Stop when the distance is known to this relative accuracy:
    /// `‖v‖² − v·w ≤ rel_tol · ‖v‖²` (Algorithm 2, line 11).
    pub rel_tol: Real,
    /// Report [`GjkStatus::Separated`] as soon as a lower bound of the distance exceeds this
    /// (Algorithm 2, line 9; `INFINITY` to always compute the distance).
    pub separation: Real,
    /// Treat `‖v‖ ≤ abs_tol` as intersection (Algorithm 2, line 23).
    pub abs_tol: Real,
    /// Iteration limit.
    pub max_iterations: u32,
}

impl Default for GjkSettings {
    fn default() -> Self {
        GjkSettings { rel_tol: 1e-12, separation: Real::INFINITY, abs_tol: 1e-14, max_iterations: 128 }
    }
}

/// Distance between the convex sets with support maps `sa`, `sb` (world frame; `s(n)` maximises
/// `n·x`), starting from the direction guess `v0` (≈ `pa − pb`, e.g. minus the cached contact
/// normal). Algorithm 2 of the paper without the sweeping spheres.
pub fn gjk_distance(sa: impl Fn(&Vec3) -> Vec3, sb: impl Fn(&Vec3) -> Vec3, v0: &Vec3, set: &GjkSettings) -> GjkOutput {
    let mut s = Simplex::default();
    let mut v = if v0.norm_squared() > 0.0 && v0.iter().all(|x| x.is_finite()) { *v0 } else { Vec3::x() };
    let mut first = true;
    let mut iterations = 0;
    let out = |s: &Simplex, v: Vec3, it: u32, status: GjkStatus, dist: Real| {
        let (pa, pb) = s.witnesses();
        GjkOutput { distance: dist, pa, pb, v, iterations: it, status }
    };
    loop {
        iterations += 1;
        let a = sa(&-v);
        let b = sb(&v);
        let w = a - b;
        if first {
            // The guess may already separate the sets: every point x of A ⊖ B has v·x ≥ v·w, so
            // v·w/‖v‖ bounds the distance from below (with the direction of a previous step's
            // separation, most apart pairs end here after one support point of each shape).
            let (vv, vw) = (v.norm_squared(), v.dot(&w));
            if vw > 0.0 && vw * vw > set.separation * set.separation * vv {
                s.v[0] = Vertex { w, a, b };
                s.lambda[0] = 1.0;
                s.n = 1;
                return out(&s, v, iterations, GjkStatus::Separated, vw / vv.sqrt());
            }
            // The first support point defines the initial simplex and v.
            s.v[0] = Vertex { w, a, b };
            s.lambda[0] = 1.0;
            s.n = 1;
            v = w;
            first = false;
            if v.norm() <= set.abs_tol {
                return out(&s, v, iterations, GjkStatus::Intersecting, 0.0);
            }
            continue;
        }
        let vv = v.norm_squared();
        let vw = v.dot(&w);
        if vw > 0.0 && vw * vw > set.separation * set.separation * vv {
            return out(&s, v, iterations, GjkStatus::Separated, vw / vv.sqrt());
        }
        let known = (0..s.n).any(|i| s.v[i].w == w);
        if known || vv - vw <= set.rel_tol * vv {
            return out(&s, v, iterations, GjkStatus::Converged, vv.sqrt());
        }
        let prev = s;
        s.v[s.n] = Vertex { w, a, b };
        s.n += 1;
        if !s.reduce() {
            if vw > 0.0 {
                // A separating plane is known (v·w > 0): the "containment" is round-off on a
                // sliver; the previous iterate stands.
                return out(&prev, v, iterations, GjkStatus::Converged, vv.sqrt());
            }
            return out(&s, Vec3::zeros(), iterations, GjkStatus::Intersecting, 0.0);
        }
        let nv = s.point();
        let nvv = nv.norm_squared();
        if nvv.sqrt() <= set.abs_tol {
            return out(&s, nv, iterations, GjkStatus::Intersecting, 0.0);
        }
        if nvv >= vv {
            // No progress (round-off): the previous iterate is as good as it gets (the new
            // simplex's point is not closer, and may be far off on a sliver).
            return out(&prev, v, iterations, GjkStatus::Converged, vv.sqrt());
        }
        v = nv;
        if iterations >= set.max_iterations {
            return out(&s, v, iterations, GjkStatus::MaxIterations, vv.sqrt());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ball(c: Vec3, r: Real) -> impl Fn(&Vec3) -> Vec3 {
        move |n: &Vec3| c + n * (r / n.norm())
    }

    fn cube(c: Vec3, h: Real) -> impl Fn(&Vec3) -> Vec3 {
        move |n: &Vec3| c + Vec3::new(h * n.x.signum(), h * n.y.signum(), h * n.z.signum())
    }

    #[test]
    fn balls_distance() {
        let o = gjk_distance(
            ball(Vec3::zeros(), 1.0),
            ball(Vec3::new(3.0, 1.0, 0.5), 0.5),
            &Vec3::x(),
            &GjkSettings::default(),
        );
        let d = Vec3::new(3.0, 1.0, 0.5).norm() - 1.5;
        assert!((o.distance - d).abs() < 1e-6, "{o:?}");
        assert!((o.pa.norm() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn cubes_face_to_face_and_intersection() {
        let o = gjk_distance(
            cube(Vec3::zeros(), 1.0),
            cube(Vec3::new(2.5, 0.3, 0.2), 1.0),
            &Vec3::x(),
            &GjkSettings::default(),
        );
        assert_eq!(o.status, GjkStatus::Converged);
        assert!((o.distance - 0.5).abs() < 1e-12, "{o:?}");
        let o = gjk_distance(
            cube(Vec3::zeros(), 1.0),
            cube(Vec3::new(1.5, 0.3, 0.2), 1.0),
            &Vec3::x(),
            &GjkSettings::default(),
        );
        assert_eq!(o.status, GjkStatus::Intersecting);
    }

    #[test]
    fn separation_threshold() {
        let set = GjkSettings { separation: 1.0, ..Default::default() };
        let o = gjk_distance(cube(Vec3::zeros(), 1.0), cube(Vec3::new(5.0, 0.0, 0.0), 1.0), &Vec3::x(), &set);
        assert_eq!(o.status, GjkStatus::Separated);
        assert!(o.distance > 1.0);
    }
}

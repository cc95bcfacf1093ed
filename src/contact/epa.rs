//! The Expanding Polytope Algorithm (EPA): penetration depth of two overlapping convex sets
//! (G. van den Bergen, "Proximity queries and penetration depth computation on 3D game
//! objects", GDC 2001; *Collision Detection in Interactive 3D Environments*, 2003, Section 4.3).
//!
//! GJK ([`crate::contact::gjk`]) gives the distance of disjoint sets; when the kernels of two
//! sphero-shapes overlap, Eq. (30) of the paper has no `d_AB > 0` to work with and EPA gives the
//! depth instead.
//!
//! **Definitions and sign convention.** With `h_X(n) = max_{x∈X} n·x = n·S_X(n)` the support
//! function and `D = A ⊖ B` (Eq. 26), `h_D(n) = h_A(n) + h_B(−n)` is the overlap of `A` and `B`
//! along `n`, `(S_A(n) − S_B(−n))·n`. The penetration depth is the length of the shortest
//! translation of `B` that separates the sets, `depth = min_{‖n‖=1} h_D(n)`, which is the
//! distance from the origin to the boundary of `D` (positive when the origin is inside `D`). The
//! minimiser `n` is the contact normal `c` **from A to B**: translating `B` by `depth·c` leaves
//! the sets touching. `pa` is a point of `A` deepest along `c` (into `B`), `pb` a point of `B`
//! deepest along `−c`.
//!
//! **Algorithm.** A convex polytope `P ⊆ D` with vertices on support points of `D` (each vertex
//! remembers its points of `A` and `B`) is grown until the origin is inside, then expanded
//! towards the boundary of `D` nearest the origin:
//!
//! 1. *Initial polytope*: support points of `D` along `±g, ±t₁, ±t₂` (`g` the normalised guess,
//!    `t₁, t₂ ⊥ g`). If they span fewer than three dimensions, `D` is probed across the span
//!    (`±` the normals of the line or plane); if `D` still has no thickness, it is flat (a
//!    point, segment or flat kernel against a point/segment): the depth is 0, and overlap is
//!    decided by [`gjk_distance`]. Otherwise the hull of a well-conditioned tetrahedron of these
//!    points and the other points is the initial `P`.
//! 2. *Containment*: while the origin lies outside a face of `P` (the face's plane distance
//!    `d_f < 0`), the support point of `D` along that face's normal `n_f` is added; `h_D(n_f) < 0`
//!    proves the sets apart (`n_f` is a separating axis) and gives `None`.
//! 3. *Expansion*: the face `f` of `P` closest to the origin (smallest plane distance `d_f`,
//!    a **lower bound** of the depth since `P ⊆ D`) is replaced by the cone from the new support
//!    point `w = S_D(n_f)` to the horizon of the faces `w` sees; `h_D(n_f) = n_f·w` is an
//!    **upper bound**. It stops when the best upper bound and the lower bound agree to
//!    `max(rel_tol·depth, abs_tol, round-off)`, where the round-off floor is `64 ε` times the size
//!    of `D` plus the magnitude of the support points.
//!
//! **Output.** `normal` is the direction of the smallest upper bound found (ties within the
//! round-off floor going to the face nearest the boundary of `D`), and `depth` the overlap along
//! it, `h_D(normal)`, as in Algorithm 2, line 24: never below the true depth (up to round-off),
//! and above it by at most the tolerance when `converged`; `lower` is the final lower bound.
//! `pa`, `pb` are the EPA barycentric witness points: the projection of the origin on the face of
//! `P` whose normal is `normal`, as the same convex combination of the face's points of `A` and
//! `B` (clamped to the face), so `pa ∈ A`, `pb ∈ B`, and `pa − pb` is the point of that face
//! closest to the origin; `(pa − pb)·normal` is the face's plane offset, `≤ depth`, equal to it up
//! to the tolerance when the search converged on that face (as for polytopes, where `pa`, `pb`
//! then lie in the contact faces of `A` and `B`, in their overlap). When the best upper bound came
//! from a probe or containment direction (no face containing the origin's projection), they are
//! the support points `S_A(normal)`, `S_B(−normal)`.
//!
//! **Robustness.** Visibility tests carry a round-off tolerance; the set of faces `w` sees is
//! grown from `f` through face adjacency (so it is connected) and its horizon must be one simple
//! loop; a new face must be non-degenerate and (in the expansion) keep the origin inside. When an
//! expansion would break these, or the iteration/face limits are reached, the search stops with
//! the current bounds and `converged = false`; it never loops, panics or returns NaN for finite
//! support points. Curved sets (balls, superellipsoids) converge only to the tolerance.

use crate::contact::gjk::{gjk_distance, GjkSettings, GjkStatus};
use crate::contact::pcn::tangents;
use crate::math::{Real, Vec3};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Settings of an [`epa_penetration`] run.
#[derive(Clone, Copy, Debug)]
pub struct EpaSettings {
    /// Stop when the depth is known to this accuracy relative to the depth:
    /// `upper − lower ≤ rel_tol · upper`.
    pub rel_tol: Real,
    /// ... or to this absolute accuracy (a length; 0 relies on `rel_tol` and the round-off floor).
    pub abs_tol: Real,
    /// Limit of the containment and expansion iterations (one support point of `A ⊖ B` each).
    pub max_iterations: u32,
    /// Limit of the number of faces of the polytope.
    pub max_faces: usize,
}

/// `rel_tol = 1e-10`, `abs_tol = 0`, 256 iterations, 1024 faces: polytopes converge to round-off
/// (typically 5–30 iterations); curved sets need about 50 iterations for `1e-8` (balls in shallow
/// contact), so a looser `rel_tol` (e.g. `1e-6`) suits curved kernels.
impl Default for EpaSettings {
    fn default() -> Self {
        EpaSettings { rel_tol: 1e-10, abs_tol: 0.0, max_iterations: 256, max_faces: 1024 }
    }
}

/// Result of [`epa_penetration`] for overlapping sets.
#[derive(Clone, Copy, Debug)]
pub struct EpaOutput {
    /// Contact normal (unit, from A to B): translating B by `depth · normal` separates the sets.
    pub normal: Vec3,
    /// Penetration depth (≥ 0): the overlap `h_A(normal) + h_B(−normal)` along `normal`, an upper
    /// bound of `min_n h_A(n) + h_B(−n)` within the tolerance of it when `converged`.
    pub depth: Real,
    /// A lower bound of the penetration depth (`0 ≤ lower ≤ depth`).
    pub lower: Real,
    /// Point of A deepest along `normal` (EPA barycentric witness, see the module documentation).
    pub pa: Vec3,
    /// Point of B deepest along `−normal`.
    pub pb: Vec3,
    /// Containment and expansion iterations (or GJK iterations for flat Minkowski differences).
    pub iterations: u32,
    /// Evaluations of a support function (`sa` and `sb` count one each).
    pub support_calls: u32,
    /// Whether the bounds met the tolerance (false: limits reached or a degenerate expansion
    /// stopped the search; `depth` and `lower` are still valid bounds).
    pub converged: bool,
}

/// A support point `w = a − b` of `A ⊖ B` with its points of `A` and `B`.
#[derive(Clone, Copy, Debug)]
struct Vert {
    w: Vec3,
    a: Vec3,
    b: Vec3,
}

/// A triangle of the polytope, counter-clockwise seen from outside. Edge `i` runs from `v[i]` to
/// `v[(i+1)%3]`; `adj[i]` is the face across it.
#[derive(Clone, Copy, Debug)]
struct Face {
    v: [usize; 3],
    adj: [usize; 3],
    /// Outward unit normal.
    n: Vec3,
    /// Plane offset `n·x` (distance of the plane from the origin, negative if the origin is
    /// outside the face).
    d: Real,
    alive: bool,
}

/// Support map of `A ⊖ B`, counting calls.
struct Support<FA, FB> {
    sa: FA,
    sb: FB,
    calls: u32,
    /// Largest coordinate magnitude of the support points of `A` and `B` (round-off scale).
    mag: Real,
}

impl<FA: Fn(&Vec3) -> Vec3, FB: Fn(&Vec3) -> Vec3> Support<FA, FB> {
    /// Support point along the unit `n`; `None` if a support map returned a non-finite point.
    fn eval(&mut self, n: &Vec3) -> Option<Vert> {
        let a = (self.sa)(n);
        let b = (self.sb)(&-n);
        self.calls += 2;
        if !(a.iter().chain(b.iter()).all(|x| x.is_finite())) {
            return None;
        }
        self.mag = self.mag.max(a.amax()).max(b.amax());
        Some(Vert { w: a - b, a, b })
    }
}

/// Smallest upper bound `h_D(n)` found so far, with its direction and witness points.
#[derive(Clone, Copy, Debug)]
struct Best {
    upper: Real,
    normal: Vec3,
    pa: Vec3,
    pb: Vec3,
    /// `h_D(n) − d_f` of the face the witnesses come from (infinite for support-point witnesses).
    gap: Real,
}

impl Best {
    /// Take `h` along `n` if it is smaller, or, within `tie` of the best, if its face is tighter
    /// (so that at convergence the witnesses come from a face on the boundary of `D`).
    fn offer(&mut self, h: Real, n: &Vec3, pa: Vec3, pb: Vec3, gap: Real, tie: Real) {
        if h < self.upper - tie || (h <= self.upper + tie && gap < self.gap) {
            *self = Best { upper: h, normal: *n, pa, pb, gap };
        }
    }
}

/// Plane of the triangle `w` (counter-clockwise): outward unit normal and offset, or `None` when
/// the triangle is degenerate (its area at the level of its round-off).
fn plane(w: [&Vec3; 3]) -> Option<(Vec3, Real)> {
    // Pivot at the vertex opposite the longest edge: the smallest product of the edges crossed.
    // Edge i runs from w[i] to w[i+1].
    let e = [w[1] - w[0], w[2] - w[1], w[0] - w[2]];
    let l = [e[0].norm_squared(), e[1].norm_squared(), e[2].norm_squared()];
    let k = if l[0] >= l[1] && l[0] >= l[2] {
        0
    } else if l[1] >= l[2] {
        1
    } else {
        2
    };
    let p = (k + 2) % 3;
    let (x, y) = (e[p], -e[(p + 2) % 3]); // w[p+1] − w[p], w[p+2] − w[p]
    let c = x.cross(&y);
    let len2 = c.norm_squared();
    const THR: Real = 1e3 * Real::EPSILON;
    if !len2.is_finite() || len2 <= THR * THR * l[p] * l[(p + 2) % 3] {
        return None;
    }
    let n = c / len2.sqrt();
    let d = (n.dot(w[0]) + n.dot(w[1]) + n.dot(w[2])) / 3.0;
    Some((n, d))
}

/// A face in the priority queue, ordered so that the smallest plane offset comes first.
struct Entry(Real, usize);

impl PartialEq for Entry {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
}

/// The polytope `P` with scratch space for the expansions.
struct Hull {
    verts: Vec<Vert>,
    faces: Vec<Face>,
    alive: usize,
    /// Live faces by plane offset (dead entries are dropped when they surface).
    queue: BinaryHeap<Entry>,
    mark: Vec<u32>,
    epoch: u32,
    stack: Vec<usize>,
    visible: Vec<usize>,
    /// Horizon edges `(a, b, visible face, edge index in it)`.
    horizon: Vec<(usize, usize, usize, usize)>,
    order: Vec<usize>,
    new_faces: Vec<(usize, usize, Vec3, Real, usize, usize)>,
}

impl Hull {
    /// The tetrahedron of four support points (non-degenerate), or `None` if a face is degenerate.
    fn tetrahedron(mut p: [Vert; 4]) -> Option<Hull> {
        let vol = (p[1].w - p[0].w).cross(&(p[2].w - p[0].w)).dot(&(p[3].w - p[0].w));
        if vol < 0.0 {
            p.swap(1, 2);
        }
        const F: [[usize; 3]; 4] = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]];
        let mut faces = Vec::with_capacity(64);
        for v in F {
            let (n, d) = plane([&p[v[0]].w, &p[v[1]].w, &p[v[2]].w])?;
            faces.push(Face { v, adj: [0; 3], n, d, alive: true });
        }
        // Adjacency: the face holding the reversed edge.
        for f in 0..4 {
            for e in 0..3 {
                let (a, b) = (F[f][e], F[f][(e + 1) % 3]);
                for (g, vg) in F.iter().enumerate() {
                    if (0..3).any(|j| vg[j] == b && vg[(j + 1) % 3] == a) {
                        faces[f].adj[e] = g;
                    }
                }
            }
        }
        let mut verts = Vec::with_capacity(64);
        verts.extend_from_slice(&p);
        let queue = faces.iter().enumerate().map(|(i, f)| Entry(f.d, i)).collect();
        Some(Hull {
            verts,
            faces,
            alive: 4,
            queue,
            mark: Vec::new(),
            epoch: 0,
            stack: Vec::new(),
            visible: Vec::new(),
            horizon: Vec::new(),
            order: Vec::new(),
            new_faces: Vec::new(),
        })
    }

    /// The live face with the smallest plane offset `d` (closest to the origin if it is inside).
    fn closest(&mut self) -> (usize, Real) {
        while let Some(e) = self.queue.peek() {
            if self.faces[e.1].alive {
                return (e.1, e.0);
            }
            self.queue.pop();
        }
        (0, Real::INFINITY)
    }

    /// The live face that sees `w` most (largest `n·w − d`).
    fn most_visible(&self, w: &Vec3) -> (usize, Real) {
        let mut best = (0, Real::NEG_INFINITY);
        for (i, f) in self.faces.iter().enumerate() {
            if f.alive && f.n.dot(w) - f.d > best.1 {
                best = (i, f.n.dot(w) - f.d);
            }
        }
        best
    }

    /// Add the support point `v`, which the face `seed` sees: remove the faces that see it (grown
    /// from `seed` through adjacency; a face sees `w` when `n·w − d > tol_vis`) and cone `w` to
    /// their horizon. With `min_d`, every new face must keep the origin inside (`d ≥ min_d`).
    /// Returns false, leaving the polytope unchanged, when the horizon is not one simple loop or
    /// a new face is degenerate.
    fn insert(&mut self, v: Vert, seed: usize, tol_vis: Real, min_d: Option<Real>) -> bool {
        let w = v.w;
        self.mark.resize(self.faces.len(), 0);
        self.epoch = self.epoch.wrapping_add(1);
        if self.epoch == 0 {
            self.mark.iter_mut().for_each(|m| *m = 0);
            self.epoch = 1;
        }
        let ep = self.epoch;
        self.stack.clear();
        self.visible.clear();
        self.horizon.clear();
        self.mark[seed] = ep;
        self.stack.push(seed);
        while let Some(f) = self.stack.pop() {
            self.visible.push(f);
            for e in 0..3 {
                let g = self.faces[f].adj[e];
                if self.mark[g] == ep {
                    continue;
                }
                let fg = &self.faces[g];
                if fg.n.dot(&w) - fg.d > tol_vis {
                    self.mark[g] = ep;
                    self.stack.push(g);
                } else {
                    let fv = self.faces[f].v;
                    self.horizon.push((fv[e], fv[(e + 1) % 3], f, e));
                }
            }
        }
        // Chain the horizon into one simple loop.
        let k = self.horizon.len();
        if k < 3 {
            return false;
        }
        for i in 0..k {
            if (i + 1..k).any(|j| self.horizon[j].0 == self.horizon[i].0) {
                return false; // a vertex twice on the horizon
            }
        }
        self.order.clear();
        self.order.push(0);
        for _ in 1..k {
            let end = self.horizon[*self.order.last().unwrap_or(&0)].1;
            match (0..k).find(|&j| self.horizon[j].0 == end) {
                Some(j) if j != 0 => self.order.push(j),
                _ => return false, // open, or closed before covering the horizon
            }
        }
        if self.horizon[self.order[k - 1]].1 != self.horizon[0].0 {
            return false;
        }
        // The new faces (a, b, w) with their neighbours across the horizon.
        self.new_faces.clear();
        for &i in &self.order {
            let (a, b, f, e) = self.horizon[i];
            let Some((n, d)) = plane([&self.verts[a].w, &self.verts[b].w, &w]) else {
                return false;
            };
            if min_d.is_some_and(|m| d.is_nan() || d < m) {
                return false;
            }
            let g = self.faces[f].adj[e];
            let vg = self.faces[g].v;
            let Some(j) = (0..3).find(|&j| vg[j] == b && vg[(j + 1) % 3] == a) else {
                return false;
            };
            self.new_faces.push((a, b, n, d, g, j));
        }
        // Commit.
        let nv = self.verts.len();
        self.verts.push(v);
        for &f in &self.visible {
            self.faces[f].alive = false;
        }
        self.alive -= self.visible.len();
        let base = self.faces.len();
        for (i, &(a, b, n, d, g, j)) in self.new_faces.iter().enumerate() {
            let adj = [g, base + (i + 1) % k, base + (i + k - 1) % k];
            self.faces.push(Face { v: [a, b, nv], adj, n, d, alive: true });
            self.queue.push(Entry(d, base + i));
            self.faces[g].adj[j] = base + i;
        }
        self.alive += k;
        true
    }

    /// EPA witness points of face `f`: the projection of the origin on its plane, clamped to the
    /// triangle, as a convex combination of the vertices' points of `A` and `B`.
    fn witness(&self, f: usize) -> (Vec3, Vec3) {
        let face = &self.faces[f];
        let v = face.v.map(|i| self.verts[i]);
        let p = face.n * face.d;
        let area = (v[1].w - v[0].w).cross(&(v[2].w - v[0].w)).dot(&face.n);
        let mut l = [1.0 / 3.0; 3];
        if area > 0.0 {
            let l0 = (v[1].w - p).cross(&(v[2].w - p)).dot(&face.n) / area;
            let l1 = (v[2].w - p).cross(&(v[0].w - p)).dot(&face.n) / area;
            l = [l0, l1, 1.0 - l0 - l1];
        }
        if !l.iter().all(|x| *x >= 0.0 && x.is_finite()) {
            // Outside the triangle: the closest point of its boundary.
            let mut best = (Real::INFINITY, l);
            for i in 0..3 {
                let j = (i + 1) % 3;
                let e = v[j].w - v[i].w;
                let e2 = e.norm_squared();
                let t = if e2 > 0.0 { ((p - v[i].w).dot(&e) / e2).clamp(0.0, 1.0) } else { 0.0 };
                let q2 = (v[i].w + e * t - p).norm_squared();
                if q2 < best.0 {
                    let mut m = [0.0; 3];
                    m[i] = 1.0 - t;
                    m[j] = t;
                    best = (q2, m);
                }
            }
            l = best.1;
        }
        let pa = v[0].a * l[0] + v[1].a * l[1] + v[2].a * l[2];
        let pb = v[0].b * l[0] + v[1].b * l[1] + v[2].b * l[2];
        (pa, pb)
    }
}

/// Penetration depth of the convex sets `A`, `B` with support maps `sa`, `sb` (world frame;
/// `s(n)` maximises `n·x`; called with unit `n`, and with any nonzero `n` by GJK when `A ⊖ B` is
/// flat), and the contact normal from A to B; see the
/// module documentation for the definitions. `guess` is an approximate normal from A to B (e.g.
/// the previous normal, or the centre-to-centre direction; any nonzero vector). Returns `None`
/// only when the sets are apart (a separating axis was found, or for flat Minkowski differences,
/// GJK finds them apart), or when a support map returns a non-finite point.
pub fn epa_penetration(
    sa: impl Fn(&Vec3) -> Vec3,
    sb: impl Fn(&Vec3) -> Vec3,
    guess: &Vec3,
    set: &EpaSettings,
) -> Option<EpaOutput> {
    let gn = guess.norm();
    let g = if gn > 0.0 && gn.is_finite() { guess / gn } else { Vec3::x() };
    let mut sup = Support { sa, sb, calls: 0, mag: 0.0 };
    let mut best = Best { upper: Real::INFINITY, normal: g, pa: Vec3::zeros(), pb: Vec3::zeros(), gap: Real::INFINITY };
    let mut pts: Vec<Vert> = Vec::with_capacity(12);

    // 1. Probes along ±g, ±t1, ±t2.
    let (t1, t2) = tangents(&g);
    let probe = |d: &Vec3, pts: &mut Vec<Vert>, best: &mut Best, sup: &mut Support<_, _>| -> Option<()> {
        let v = sup.eval(d)?;
        best.offer(d.dot(&v.w), d, v.a, v.b, Real::INFINITY, 0.0);
        pts.push(v);
        Some(())
    };
    for d in [g, -g, t1, -t1, t2, -t2] {
        probe(&d, &mut pts, &mut best, &mut sup)?;
    }
    if best.upper < 0.0 {
        return None; // a probe direction separates the sets
    }
    let diameter = |pts: &[Vert]| {
        let mut l: Real = 0.0;
        for (i, p) in pts.iter().enumerate() {
            for q in &pts[i + 1..] {
                l = l.max((p.w - q.w).norm());
            }
        }
        l
    };
    let l0 = diameter(&pts);
    let tol_dim = |l: Real, mag: Real| (1e-11 * l).max(64.0 * Real::EPSILON * (l + mag));
    let (mut i0, mut i1) = (0, 0);
    for i in 0..pts.len() {
        for j in i + 1..pts.len() {
            if (pts[i].w - pts[j].w).norm() >= l0 {
                (i0, i1) = (i, j);
            }
        }
    }
    if l0 <= tol_dim(l0, sup.mag) {
        // D is a point.
        return flat(sup, pts, &g, None, &best, set);
    }
    let u = (pts[i1].w - pts[i0].w) / l0;
    let off_line = |pts: &[Vert]| {
        let mut r = (0, -1.0);
        for (i, p) in pts.iter().enumerate() {
            let x = p.w - pts[i0].w;
            let dist = (x - u * x.dot(&u)).norm();
            if dist > r.1 {
                r = (i, dist);
            }
        }
        r
    };
    let (mut i2, mut dl) = off_line(&pts);
    if dl <= tol_dim(l0, sup.mag) {
        let (v1, v2) = tangents(&u);
        for d in [v1, -v1, v2, -v2] {
            probe(&d, &mut pts, &mut best, &mut sup)?;
        }
        if best.upper < 0.0 {
            return None;
        }
        (i2, dl) = off_line(&pts);
        if dl <= tol_dim(diameter(&pts), sup.mag) {
            // D is a segment along u.
            return flat(sup, pts, &g, Some((u, false)), &best, set);
        }
    }
    let m = (pts[i1].w - pts[i0].w).cross(&(pts[i2].w - pts[i0].w)).normalize();
    let off_plane = |pts: &[Vert]| {
        let mut r = (0, -1.0);
        for (i, p) in pts.iter().enumerate() {
            let dist = m.dot(&(p.w - pts[i0].w)).abs();
            if dist > r.1 {
                r = (i, dist);
            }
        }
        r
    };
    let (mut i3, dp) = off_plane(&pts);
    if dp <= tol_dim(diameter(&pts), sup.mag) {
        for d in [m, -m] {
            probe(&d, &mut pts, &mut best, &mut sup)?;
        }
        if best.upper < 0.0 {
            return None;
        }
        let (j3, dp) = off_plane(&pts);
        if dp <= tol_dim(diameter(&pts), sup.mag) {
            // D is flat, in the plane of normal m.
            return flat(sup, pts, &g, Some((m, true)), &best, set);
        }
        i3 = j3;
    }
    let scale = diameter(&pts);
    let tol_round = 64.0 * Real::EPSILON * (scale + sup.mag);

    let out = |best: &Best, lower: Real, iterations: u32, calls: u32, converged: bool| {
        let depth = best.upper.max(0.0);
        Some(EpaOutput {
            normal: best.normal,
            depth,
            lower: lower.clamp(0.0, depth),
            pa: best.pa,
            pb: best.pb,
            iterations,
            support_calls: calls,
            converged,
        })
    };

    let Some(mut hull) = Hull::tetrahedron([pts[i0], pts[i1], pts[i2], pts[i3]]) else {
        // Unreachable for finite points (the tetrahedron is well conditioned): only bounds.
        return out(&best, 0.0, 0, sup.calls, false);
    };
    for (i, p) in pts.iter().enumerate() {
        if i == i0 || i == i1 || i == i2 || i == i3 {
            continue;
        }
        let (f, s) = hull.most_visible(&p.w);
        if s > tol_round {
            hull.insert(*p, f, tol_round, None);
        }
    }
    let mut iterations = 0u32;

    // 2. Containment: grow P until the origin is inside (within round-off).
    loop {
        let (f, d) = hull.closest();
        if d >= -tol_round {
            break;
        }
        if iterations >= set.max_iterations || hull.alive >= set.max_faces {
            return out(&best, 0.0, iterations, sup.calls, false);
        }
        iterations += 1;
        let n = hull.faces[f].n;
        let v = sup.eval(&n)?;
        let h = n.dot(&v.w);
        if h < 0.0 {
            return None; // n separates the sets
        }
        best.offer(h, &n, v.a, v.b, Real::INFINITY, 0.0);
        if !hull.insert(v, f, tol_round, None) {
            return out(&best, 0.0, iterations, sup.calls, false);
        }
    }

    // 3. Expansion towards the boundary of D nearest the origin. The closest face is evaluated
    // before every stop, so that a converged result takes its witnesses from a face on the
    // boundary of D.
    loop {
        let (f, d) = hull.closest();
        let lower = d.max(0.0);
        if iterations >= set.max_iterations || hull.alive >= set.max_faces {
            return out(&best, lower, iterations, sup.calls, false);
        }
        iterations += 1;
        let n = hull.faces[f].n;
        let v = sup.eval(&n)?;
        let h = n.dot(&v.w);
        if h <= best.upper + tol_round && h - d < best.gap {
            let (pa, pb) = hull.witness(f);
            best.offer(h, &n, pa, pb, h - d, tol_round);
        }
        let tol = (set.rel_tol * best.upper).max(set.abs_tol).max(tol_round);
        if best.upper - lower <= tol || h - d <= tol {
            return out(&best, lower, iterations, sup.calls, true);
        }
        if !hull.insert(v, f, tol_round, Some(-tol_round)) {
            return out(&best, lower, iterations, sup.calls, false);
        }
    }
}

/// A Minkowski difference without thickness: `axis` is the direction of the segment
/// (`(u, false)`) or the normal of the plane (`(m, true)`) containing it, `None` for a point.
/// The depth is 0 (up to the thickness); overlap is decided by GJK.
fn flat<FA: Fn(&Vec3) -> Vec3, FB: Fn(&Vec3) -> Vec3>(
    mut sup: Support<FA, FB>,
    pts: Vec<Vert>,
    g: &Vec3,
    axis: Option<(Vec3, bool)>,
    best: &Best,
    set: &EpaSettings,
) -> Option<EpaOutput> {
    let scale = pts.iter().map(|p| p.w.norm()).fold(0.0, Real::max);
    let gs = GjkSettings {
        rel_tol: 1e-12,
        separation: Real::INFINITY,
        abs_tol: 64.0 * Real::EPSILON * (scale + sup.mag),
        max_iterations: set.max_iterations.max(16),
    };
    let r = gjk_distance(&sup.sa, &sup.sb, &-g, &gs);
    sup.calls += 2 * r.iterations;
    let tol = (1e-11 * scale).max(gs.abs_tol).max(set.abs_tol);
    if r.status != GjkStatus::Intersecting && r.distance > tol {
        return None;
    }
    let mut normal = match axis {
        None => *g,
        Some((u, false)) => {
            let p = g - u * g.dot(&u);
            if p.norm() > 1e-6 {
                p.normalize()
            } else {
                tangents(&u).0
            }
        }
        Some((m, true)) => {
            if m.dot(g) >= 0.0 {
                m
            } else {
                -m
            }
        }
    };
    let mut depth = Real::INFINITY;
    let mut cands = vec![normal];
    if let Some((_, true)) = axis {
        cands.push(-normal); // the other side of the plane, if thinner
    }
    for n in cands {
        let Some(v) = sup.eval(&n) else { break };
        let h = n.dot(&v.w);
        if h < depth - tol {
            (depth, normal) = (h, n);
        }
    }
    let mut out = EpaOutput {
        normal,
        depth: if depth.is_finite() { depth.max(0.0) } else { 0.0 },
        lower: 0.0,
        pa: r.pa,
        pb: r.pb,
        iterations: r.iterations,
        support_calls: sup.calls,
        converged: true,
    };
    // A probe may have found a smaller overlap (the flat set's thickness).
    if best.upper < out.depth {
        out.depth = best.upper.max(0.0);
        out.normal = best.normal;
    }
    Some(out)
}

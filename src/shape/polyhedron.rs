//! Convex polyhedron, the kernel shape of the GJK contact detection (Section 5 of the SudoDEM
//! paper; Algorithm 2 needs only its support function, Eq. 12 / Section 5.2).
//!
//! A [`ConvexPolyhedron`] is the convex hull of a point set, computed once at construction by
//! Qhull (C. B. Barber, D. P. Dobkin, H. Huhdanpaa, "The Quickhull algorithm for convex hulls",
//! *ACM Trans. Math. Softw.* 22 (1996) 469–483) through the `qhull` crate, with Qhull's default
//! pre-merging of nearly coplanar facets and its triangulated output (`Qt`). Points inside the
//! hull, duplicates and points within round-off of a facet are dropped. The hull is kept as its
//! vertices, outward-oriented triangles and the vertex adjacency along hull edges (the edges of
//! the triangulation: the polytope's edges plus the diagonals of its triangulated non-triangular
//! faces, which keeps the hill-climbing of [`ConvexPolyhedron::support_from`] exact).
//!
//! ## Frames
//! As for the superquadrics, the vertices stay in the shape's own frame: the frame of the input
//! points. [`MassProperties`] gives the mass centre and the principal axes in that frame
//! (`x = centre + rotation * y`, `y` in the principal frame), and the engine places the shape with
//! [`MassProperties::shape_pose`] like every other shape. [`ConvexPolyhedron::to_principal_frame`]
//! returns the same solid re-expressed in its principal frame (centre 0, rotation identity).
//!
//! ## Mass properties
//! Exact (to round-off) by decomposition into signed tetrahedra `(r, a, b, c)` from a reference
//! point `r` (the mean of the hull vertices, which keeps the cancellation small) to each outward
//! face triangle `(a, b, c)`. With `p_i` the tetrahedron's vertices relative to `r`:
//! volume `V = det[p_1, p_2, p_3] / 6`, first moment `∫ x dV = V (p_0 + p_1 + p_2 + p_3) / 4`,
//! second moment `∫ x xᵀ dV = V / 20 · (Σ p_i p_iᵀ + (Σ p_i)(Σ p_i)ᵀ)`, the covariance form of the
//! closed-form tetrahedron inertia of F. Tonon, "Explicit exact formulas for the 3-D tetrahedron
//! inertia tensor in terms of its vertex coordinates", *J. Math. Stat.* 1 (2005) 8–11 (the
//! "canonical tetrahedron" covariance method, e.g. J. Blow & A. Binstock, "How to find the inertia
//! tensor of a 3D solid body represented by a triangle mesh", 2004). Density 1 (mass = volume), as
//! in [`crate::shape::mass`].

use crate::bounding_volume::aabb_from_support;
use crate::bounding_volume::Aabb;
use crate::error::{check_positive, SimError};
use crate::math::{Quat, Real, Vec3, D3};
use crate::shape::mass::{principal_axes, MassProperties};
use nalgebra::Matrix3;
use rand::Rng;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// [`ConvexPolyhedron::support`] hill-climbs the vertex adjacency on hulls with more vertices than
/// this and scans all vertices on smaller ones. A scan costs about 1.5 ns per vertex, a climb
/// from the best axis-extreme vertex about 100 ns (measured on random hulls of 20 to 1000 points);
/// a warm-started [`ConvexPolyhedron::support_from`] about 20 ns whatever the size.
pub const HILL_CLIMB_MIN_VERTICES: usize = 64;

/// A convex polyhedron (the convex hull of a point set), for the GJK kernel of Section 5.
///
/// Vertices are in the shape frame (the frame of the input points); faces are triangles whose
/// vertex order is counter-clockwise seen from outside (`(b - a) × (c - a)` points outwards).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConvexPolyhedron {
    /// Hull vertices, shape frame, in input order (of a set of duplicates, Qhull keeps one).
    vertices: Vec<Vec3>,
    /// Outward-oriented triangles (indices into `vertices`).
    faces: Vec<[u32; 3]>,
    /// Adjacency in compressed rows: the neighbours of vertex `i` are
    /// `adj[adj_start[i]..adj_start[i + 1]]` (sorted).
    adj_start: Vec<u32>,
    adj: Vec<u32>,
    /// Vertices extreme along `+x, -x, +y, -y, +z, -z`: start points of the hill-climbing.
    extremes: [u32; 6],
    mass: MassProperties,
    /// Radius of the sphere of equal volume (cached).
    req: Real,
    /// Largest distance of a vertex from the mass centre (cached).
    bound: Real,
    /// Display colour.
    pub color: [Real; 3],
}

/// Error naming the argument `vertices`.
fn bad_vertices(value: impl std::fmt::Display, why: &str) -> SimError {
    SimError::range("vertices", value, why)
}

impl ConvexPolyhedron {
    /// The convex hull of `points` (shape frame). Needs at least 4 finite points that are not all
    /// coplanar; interior, duplicate and (within round-off) coplanar-on-a-facet points are dropped.
    /// Errors name `vertices`: fewer than 4 points, a non-finite coordinate, or points spanning no
    /// volume (all coplanar or collinear).
    pub fn from_points(points: &[Vec3]) -> Result<Self, SimError> {
        if points.len() < 4 {
            return Err(bad_vertices(
                format!("{} point(s)", points.len()),
                "a convex polyhedron needs at least 4 points that are not coplanar",
            ));
        }
        if let Some((i, p)) = points.iter().enumerate().find(|(_, p)| !p.iter().all(|x| x.is_finite())) {
            return Err(bad_vertices(
                format!("point #{i} = ({}, {}, {})", p.x, p.y, p.z),
                "every coordinate must be finite",
            ));
        }
        if points.iter().all(|p| p == &points[0]) {
            return Err(bad_vertices(format!("{} identical points", points.len()), "the points span no volume"));
        }
        let (hull_points, tris) = qhull_triangles(points)?;
        Self::from_hull(hull_points, tris)
    }

    /// The convex hull of `k` points drawn uniformly on the sphere of radius `radius` about the
    /// origin (as the rock particles of Section 7.5: eight vertices on a sphere of 0.15 m).
    /// Deterministic for a seeded generator (e.g. `rand_pcg::Pcg64::seed_from_u64`). Errors:
    /// `k < 4` (naming `vertices`) or `radius` not finite and > 0.
    pub fn random(k: usize, radius: Real, rng: &mut impl Rng) -> Result<Self, SimError> {
        check_positive("radius", radius)?;
        if k < 4 {
            return Err(bad_vertices(format!("{k} point(s)"), "a random polyhedron needs at least 4 points"));
        }
        let points: Vec<Vec3> = (0..k).map(|_| random_on_sphere(rng) * radius).collect();
        Self::from_points(&points)
    }

    /// The polyhedron scaled by `extent[i]` along shape axis `i` (each finite and > 0), as
    /// SudoDEM's `GJKPolyhedron([], extent, ...)` scales a random cell. A positive diagonal map
    /// keeps the hull's faces, orientation and adjacency; the mass properties are recomputed.
    pub fn scaled(&self, extent: &Vec3) -> Result<Self, SimError> {
        for (i, name) in ["extent.x", "extent.y", "extent.z"].iter().enumerate() {
            check_positive(name, extent[i])?;
        }
        let vertices = self.vertices.iter().map(|v| v.component_mul(extent)).collect();
        let mut p = Self::from_hull(vertices, self.faces.clone())?;
        p.color = self.color;
        Ok(p)
    }

    /// The same solid with its vertices expressed in its principal frame (`y = rotationᵀ (x -
    /// centre)`): mass centre at the origin, rotation identity, diagonal inertia (the principal
    /// moments of `self`).
    pub fn to_principal_frame(&self) -> Self {
        let r = self.mass.rotation;
        let c = self.mass.centre;
        let vertices: Vec<Vec3> = self.vertices.iter().map(|v| r.inverse_transform_vector(&(v - c))).collect();
        let m = &self.mass;
        let mass = MassProperties {
            volume: m.volume,
            centre: Vec3::zeros(),
            inertia: Matrix3::from_diagonal(&m.principal_moments),
            principal_moments: m.principal_moments,
            rotation: Quat::identity(),
        };
        let extremes = extreme_vertices(&vertices);
        ConvexPolyhedron { vertices, extremes, mass, ..self.clone() }
    }

    /// Build from hull vertices and outward triangles (validated: closed, consistently oriented,
    /// positive volume), computing adjacency and mass properties.
    fn from_hull(vertices: Vec<Vec3>, faces: Vec<[u32; 3]>) -> Result<Self, SimError> {
        let (adj_start, adj) = adjacency_of(vertices.len(), &faces)?;
        let mass = mass_properties_of(&vertices, &faces);
        if !(mass.volume.is_finite() && mass.volume > 0.0) {
            return Err(bad_vertices(
                format!("hull volume {}", mass.volume),
                "the points span no volume (coplanar or collinear)",
            ));
        }
        let bound = vertices.iter().map(|v| (v - mass.centre).norm()).fold(0.0, Real::max);
        let req = (3.0 * mass.volume / (4.0 * PI)).cbrt();
        let extremes = extreme_vertices(&vertices);
        Ok(ConvexPolyhedron { vertices, faces, adj_start, adj, extremes, mass, req, bound, color: [0.8, 0.8, 0.8] })
    }

    /// Hull vertices (shape frame).
    pub fn vertices(&self) -> &[Vec3] {
        &self.vertices
    }
    /// Number of hull vertices.
    pub fn num_vertices(&self) -> usize {
        self.vertices.len()
    }
    /// Outward-oriented triangular faces: `(b - a) × (c - a)` points out of the solid. Non-triangular
    /// faces of the polytope appear triangulated (possibly with slivers of zero area).
    pub fn faces(&self) -> &[[u32; 3]] {
        &self.faces
    }
    /// Neighbours of vertex `i` along hull edges (edges of the triangulated surface), sorted.
    pub fn neighbours(&self, i: usize) -> &[u32] {
        &self.adj[self.adj_start[i] as usize..self.adj_start[i + 1] as usize]
    }
    /// The adjacency lists of all vertices, in vertex order (see [`ConvexPolyhedron::neighbours`]).
    pub fn adjacency(&self) -> impl ExactSizeIterator<Item = &[u32]> + '_ {
        (0..self.vertices.len()).map(move |i| self.neighbours(i))
    }
    /// Number of edges of the triangulated surface (`3 F / 2`).
    pub fn num_edges(&self) -> usize {
        self.adj.len() / 2
    }

    /// Support function (Eq. 12, Section 5.2): a vertex maximising `n·x` (shape frame; `n` need not
    /// be unit). Hulls with more than [`HILL_CLIMB_MIN_VERTICES`] vertices hill-climb from the best of
    /// the six axis-extreme vertices, smaller ones scan all vertices; both give the exact maximum of
    /// `n·x` over the vertices (on ties, any maximising vertex). A zero `n` returns a vertex.
    pub fn support(&self, n: &Vec3) -> Vec3 {
        self.support_index(n).0
    }

    /// [`ConvexPolyhedron::support`] with the index of the returned vertex (to warm-start
    /// [`ConvexPolyhedron::support_from`] at the next step).
    pub fn support_index(&self, n: &Vec3) -> (Vec3, usize) {
        if self.vertices.len() <= HILL_CLIMB_MIN_VERTICES {
            let (i, _) = self.brute_force_support(n);
            return (self.vertices[i], i);
        }
        let mut start = self.extremes[0] as usize;
        let mut best = n.dot(&self.vertices[start]);
        for &e in &self.extremes[1..] {
            let d = n.dot(&self.vertices[e as usize]);
            if d > best {
                best = d;
                start = e as usize;
            }
        }
        self.support_from(n, start)
    }

    /// Support vertex for direction `n` by steepest-ascent hill-climbing along hull edges from vertex
    /// `start` (e.g. the previous time step's support vertex; out-of-range values start at vertex 0).
    /// On a convex polytope a vertex whose neighbours do not increase `n·x` is a global maximiser, so
    /// the result is exact, whatever the start. Returns the vertex and its index.
    pub fn support_from(&self, n: &Vec3, start: usize) -> (Vec3, usize) {
        let mut i = if start < self.vertices.len() { start } else { 0 };
        let mut best = n.dot(&self.vertices[i]);
        loop {
            let mut next = i;
            for &j in self.neighbours(i) {
                let d = n.dot(&self.vertices[j as usize]);
                if d > best {
                    best = d;
                    next = j as usize;
                }
            }
            if next == i {
                return (self.vertices[i], i);
            }
            i = next;
        }
    }

    /// Index and value of the first vertex maximising `n·x`, by scanning every vertex (the reference
    /// the hill-climbing must match).
    pub fn brute_force_support(&self, n: &Vec3) -> (usize, Real) {
        let mut best = (0, n.dot(&self.vertices[0]));
        for (i, v) in self.vertices.iter().enumerate().skip(1) {
            let d = n.dot(v);
            if d > best.1 {
                best = (i, d);
            }
        }
        best
    }

    /// Exact axis-aligned box of the polyhedron placed with its shape frame at `pos`, orientation
    /// `ori` (`world = pos + ori * x`), from the support function along `±` world axes.
    pub fn aabb(&self, pos: &Vec3, ori: &Quat) -> Aabb<D3> {
        aabb_from_support(|d| self.support(d), pos, ori)
    }

    /// Volume, mass centre, inertia tensor (about the mass centre, shape-frame axes) and principal
    /// frame for density 1, exact by tetrahedral decomposition (module docs). Same meaning as for
    /// the superquadrics: `x_shape = centre + rotation * y_principal`.
    pub fn mass_properties(&self) -> &MassProperties {
        &self.mass
    }
    /// Volume (= mass at density 1).
    pub fn volume(&self) -> Real {
        self.mass.volume
    }
    /// Mass centre in the shape frame.
    pub fn mass_centre(&self) -> Vec3 {
        self.mass.centre
    }
    /// Radius of the sphere of equal volume.
    pub fn equivalent_radius(&self) -> Real {
        self.req
    }
    /// Radius of the smallest sphere about the mass centre enclosing the polyhedron: the largest
    /// vertex distance from the mass centre.
    pub fn bounding_radius(&self) -> Real {
        self.bound
    }

    /// The planes of the faces, `(n, d)` with `n` the unit outward normal and `d = max_v n·v` the
    /// support value along it (so every plane supports the hull exactly): the polyhedron is
    /// `{x : n·x ≤ d}` over all of them. One plane per face of the polytope: the triangles of a
    /// triangulated face (normals within 1e-12) give one plane; slivers (sine of their widest
    /// angle below 1e-10) none.
    pub fn face_planes(&self) -> Vec<(Vec3, Real)> {
        let mut planes: Vec<(Vec3, Real)> = Vec::with_capacity(self.faces.len());
        for f in &self.faces {
            let [a, b, c] = f.map(|i| self.vertices[i as usize]);
            let (e1, e2) = (b - a, c - a);
            let nrm = e1.cross(&e2);
            let len = nrm.norm();
            if !(len > 1e-10 * e1.norm() * e2.norm()) {
                continue;
            }
            let n = nrm / len;
            if planes.iter().all(|(m, _)| (m - n).norm() > 1e-12) {
                planes.push((n, self.brute_force_support(&n).1));
            }
        }
        planes
    }

    /// The largest ball inside the polyhedron (its Chebyshev centre and inradius): maximise `r`
    /// subject to `n·c + r ≤ d` over the [`ConvexPolyhedron::face_planes`], a linear programme in
    /// `(c, r)`, solved by the simplex method on its dual (see [`chebyshev_ball`]). Eroding the
    /// polyhedron by a margin leaves a solid exactly when the margin is below the inradius; the
    /// centre lies inside every erosion that is not empty.
    pub fn inscribed_ball(&self) -> (Vec3, Real) {
        let planes = self.face_planes();
        let c0 = self.mass.centre;
        chebyshev_ball(&planes, &c0).unwrap_or_else(|| {
            // Not reached for a closed hull (its normals span every direction); the mass centre
            // with its distance to the nearest face is a valid, if smaller, inscribed ball.
            (c0, planes.iter().map(|(n, d)| d - n.dot(&c0)).fold(Real::INFINITY, Real::min))
        })
    }

    /// The polyhedron with every face plane moved along its outward normal by `delta`: the
    /// intersection of the half-spaces `n·x ≤ d + delta` over the [`ConvexPolyhedron::face_planes`],
    /// in the same frame. For `delta < 0` it is the inner parallel body (the erosion by a ball of
    /// radius `−delta`: the points at least `−delta` inside every face), whose faces may be fewer
    /// (small faces vanish); for `delta > 0`, the polyhedron whose erosion by `delta` is `self`.
    ///
    /// The vertices come from duality about an interior point `c` (the centre of
    /// [`ConvexPolyhedron::inscribed_ball`]): the half-space `n·x ≤ e` (`e > n·c`) maps to the
    /// point `n / (e − n·c)`; the convex hull of these points (Qhull) has one facet per vertex
    /// of the intersection, the facet plane `a·q = 1` giving the vertex `c + a`.
    /// Errors (naming `delta`) when `delta ≤ −inradius` (nothing or a flat solid left) or when
    /// the result is degenerate.
    pub fn offset_faces(&self, delta: Real) -> Result<ConvexPolyhedron, SimError> {
        let planes = self.face_planes();
        let (c, r) = self.inscribed_ball();
        if !(delta.is_finite() && r + delta > 1e-9 * r) {
            return Err(SimError::range(
                "delta",
                delta,
                &format!("moving the faces inwards by {} leaves no solid: must be > −{r} (minus the inradius)", -delta),
            ));
        }
        let degenerate = |why: String| {
            SimError::range("delta", delta, &format!("the faces moved by it bound a degenerate solid ({why})"))
        };
        let dual: Vec<Vec3> = planes.iter().map(|(n, d)| n / (d + delta - n.dot(&c))).collect();
        let hull = ConvexPolyhedron::from_points(&dual).map_err(|e| degenerate(e.to_string()))?;
        let mut verts = Vec::with_capacity(hull.faces.len());
        for f in &hull.faces {
            let [qa, qb, qc] = f.map(|i| hull.vertices[i as usize]);
            let (e1, e2) = (qb - qa, qc - qa);
            let nrm = e1.cross(&e2);
            // A sliver's plane is ill-defined; the facet's other triangles give its vertex.
            if !(nrm.norm() > 1e-10 * e1.norm() * e2.norm()) {
                continue;
            }
            let e = nrm.dot(&qa);
            if e > 0.0 {
                verts.push(c + nrm / e);
            }
        }
        let mut p = ConvexPolyhedron::from_points(&verts).map_err(|e| degenerate(e.to_string()))?;
        p.color = self.color;
        Ok(p)
    }
}

/// The largest ball `{x : |x − c| ≤ r}` inside `{x : n_i·x ≤ d_i}` (unit `n_i`): `Some((c, r))`,
/// `None` if the half-spaces do not bound a region (or the iteration limit is reached).
///
/// The linear programme `max r s.t. n_i·c + r ≤ d_i` has the dual `min Σ λ_i d_i s.t.
/// Σ λ_i n_i = 0, Σ λ_i = 1, λ ≥ 0` (4 equality rows), solved by the two-phase revised simplex
/// method with Bland's rule (smallest index enters and leaves, which cannot cycle on the many
/// degenerate vertices of symmetric solids); at the optimum the simplex multipliers
/// `y = B⁻ᵀ c_B` are the primal solution `(c, r)` (e.g. V. Chvátal, *Linear Programming*, 1983,
/// ch. 3, 5, 7). Coordinates are taken relative to `origin` and scaled to unit size; the radius
/// returned is recomputed from `c` as the distance to the nearest plane.
pub fn chebyshev_ball(planes: &[(Vec3, Real)], origin: &Vec3) -> Option<(Vec3, Real)> {
    use nalgebra::{Matrix4, Vector4};
    let f = planes.len();
    if f < 4 {
        return None;
    }
    let scale = planes.iter().map(|(n, d)| (d - n.dot(origin)).abs()).fold(0.0, Real::max);
    if !(scale > 0.0 && scale.is_finite()) {
        return None;
    }
    let dd: Vec<Real> = planes.iter().map(|(n, d)| (d - n.dot(origin)) / scale).collect();
    // Columns 0..f: (n_i, 1); columns f..f+4: the artificial unit columns of phase 1.
    let col = |j: usize| -> Vector4<Real> {
        if j < f {
            let n = planes[j].0;
            Vector4::new(n.x, n.y, n.z, 1.0)
        } else {
            let mut e = Vector4::zeros();
            e[j - f] = 1.0;
            e
        }
    };
    let b = Vector4::new(0.0, 0.0, 0.0, 1.0);
    const TOL: Real = 1e-12;
    const PIVOT_TOL: Real = 1e-9;
    let mut basis = [f, f + 1, f + 2, f + 3];
    let max_pivots = 50 * (f + 4);
    let mut pivots = 0;
    // One phase: `cost(j)` (None: column j may not enter). Returns B⁻¹ at the optimum.
    let mut run = |basis: &mut [usize; 4], cost: &dyn Fn(usize) -> Option<Real>| -> Option<Matrix4<Real>> {
        loop {
            let bm = Matrix4::from_columns(&basis.map(col));
            let binv = bm.try_inverse()?;
            let cb = Vector4::from(basis.map(|j| cost(j).unwrap_or(0.0)));
            let y = binv.transpose() * cb;
            let entering =
                (0..f + 4).find(|j| !basis.contains(j) && cost(*j).is_some_and(|c| c - y.dot(&col(*j)) < -TOL));
            let Some(j) = entering else { return Some(binv) };
            let u = binv * col(j);
            let xb = binv * b;
            let mut leave: Option<(usize, Real)> = None;
            for k in 0..4 {
                if u[k] > PIVOT_TOL {
                    let t = xb[k].max(0.0) / u[k];
                    let better = match leave {
                        None => true,
                        Some((l, tl)) => t < tl - TOL || (t <= tl + TOL && basis[k] < basis[l]),
                    };
                    if better {
                        leave = Some((k, t));
                    }
                }
            }
            let (k, _) = leave?; // unbounded dual: the planes bound no region
            basis[k] = j;
            pivots += 1;
            if pivots > max_pivots {
                return None;
            }
        }
    };
    // Phase 1: minimise the artificial variables.
    let binv = run(&mut basis, &|j| Some(if j >= f { 1.0 } else { 0.0 }))?;
    let xb = binv * b;
    let infeasibility: Real = (0..4).filter(|&k| basis[k] >= f).map(|k| xb[k]).sum();
    if infeasibility > 1e-9 {
        return None;
    }
    // Drive the artificial variables left in the basis (at zero) out of it.
    for k in 0..4 {
        if basis[k] >= f {
            let binv = Matrix4::from_columns(&basis.map(col)).try_inverse()?;
            let j = (0..f).find(|j| !basis.contains(j) && (binv * col(*j))[k].abs() > 1e-9)?;
            basis[k] = j;
        }
    }
    // Phase 2: minimise Σ λ_i d_i over the real columns.
    let binv = run(&mut basis, &|j| (j < f).then(|| dd[j]))?;
    let cb = Vector4::from(basis.map(|j| dd[j]));
    let y = binv.transpose() * cb;
    let c = origin + Vec3::new(y[0], y[1], y[2]) * scale;
    let r = planes.iter().map(|(n, d)| d - n.dot(&c)).fold(Real::INFINITY, Real::min);
    (r.is_finite()).then_some((c, r))
}

/// A point uniform on the unit sphere (Archimedes: `z` uniform in [-1, 1], azimuth uniform).
fn random_on_sphere(rng: &mut impl Rng) -> Vec3 {
    let z: Real = rng.random_range(-1.0..=1.0);
    let phi: Real = rng.random_range(0.0..2.0 * PI);
    let s = (1.0 - z * z).max(0.0).sqrt();
    Vec3::new(s * phi.cos(), s * phi.sin(), z)
}

/// Qhull's triangulated hull of `points`: the hull vertices (in input order) and the outward
/// triangles indexing them.
fn qhull_triangles(points: &[Vec3]) -> Result<(Vec<Vec3>, Vec<[u32; 3]>), SimError> {
    let coords: Vec<Real> = points.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
    let qh = qhull::Qh::builder().capture_stderr(true).triangulate(true).build_managed(3, coords).map_err(|e| {
        let msg = e.error_message.as_deref().and_then(|m| m.lines().find(|l| !l.trim().is_empty())).unwrap_or("");
        bad_vertices(
            format!("{} points", points.len()),
            &format!("the points span no volume (coplanar or collinear); qhull: {}", msg.trim()),
        )
    })?;
    let qhull_error = |what: &str| SimError::Invalid(format!("vertices: qhull returned an unusable hull ({what})"));
    let mut tris: Vec<[usize; 3]> = Vec::with_capacity(qh.num_facets());
    for f in qh.facets() {
        let vs: Vec<usize> = match f.vertices() {
            Some(set) => {
                set.iter().map(|v| v.index(&qh)).collect::<Option<Vec<_>>>().ok_or_else(|| qhull_error("vertex"))?
            }
            None => return Err(qhull_error("facet without vertices")),
        };
        if vs.len() != 3 {
            return Err(qhull_error("non-triangular facet"));
        }
        if vs[0] == vs[1] || vs[1] == vs[2] || vs[0] == vs[2] {
            continue; // null facet (repeated vertex): no area, no edge
        }
        // Consistent orientation of a simplicial facet's vertex set (Qhull's qh_facet3vertex with
        // the default qh_ORIENTclock = 0): (v0, v1, v2) if toporient, else (v1, v0, v2). That
        // order turns clockwise seen from outside (Geomview's convention); rather than rely on
        // it, the global sign is fixed below from the signed volume.
        tris.push(if f.top_orient() { [vs[0], vs[1], vs[2]] } else { [vs[1], vs[0], vs[2]] });
    }
    drop(qh);
    // Renumber the hull vertices densely, in input order.
    let mut map = vec![u32::MAX; points.len()];
    for t in &tris {
        for &i in t {
            map[i] = 0;
        }
    }
    let mut hull_points = Vec::new();
    for (i, m) in map.iter_mut().enumerate() {
        if *m == 0 {
            *m = hull_points.len() as u32;
            hull_points.push(points[i]);
        }
    }
    let mut faces: Vec<[u32; 3]> = tris.iter().map(|t| [map[t[0]], map[t[1]], map[t[2]]]).collect();
    // Make the orientation outward: the signed volume from the vertex mean must be positive.
    let r = hull_points.iter().sum::<Vec3>() / hull_points.len().max(1) as Real;
    let signed: Real = faces
        .iter()
        .map(|f| {
            let [a, b, c] = f.map(|i| hull_points[i as usize] - r);
            a.dot(&b.cross(&c))
        })
        .sum();
    if signed < 0.0 {
        for f in &mut faces {
            f.swap(0, 1);
        }
    }
    Ok((hull_points, faces))
}

/// Vertex adjacency (compressed rows, sorted) of a closed, consistently oriented triangulation;
/// errors if some directed edge occurs twice or lacks its reverse.
fn adjacency_of(n: usize, faces: &[[u32; 3]]) -> Result<(Vec<u32>, Vec<u32>), SimError> {
    let mut directed: Vec<(u32, u32)> = Vec::with_capacity(3 * faces.len());
    for f in faces {
        for k in 0..3 {
            let (a, b) = (f[k], f[(k + 1) % 3]);
            if a as usize >= n || b as usize >= n {
                return Err(SimError::Invalid("vertices: face index out of range".into()));
            }
            directed.push((a, b));
        }
    }
    directed.sort_unstable();
    let closed = directed.windows(2).all(|w| w[0] != w[1])
        && directed.iter().all(|&(a, b)| directed.binary_search(&(b, a)).is_ok());
    if faces.len() < 4 || !closed {
        return Err(SimError::Invalid(
            "vertices: the hull is not a closed, consistently oriented surface (degenerate input?)".into(),
        ));
    }
    // Each undirected edge appears once in each direction, so the (a, b) pairs sorted by a are the
    // adjacency lists.
    let mut start = vec![0u32; n + 1];
    for &(a, _) in &directed {
        start[a as usize + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    if (0..n).any(|i| start[i + 1] == start[i]) {
        return Err(SimError::Invalid("vertices: a hull vertex lies on no face".into()));
    }
    Ok((start, directed.into_iter().map(|(_, b)| b).collect()))
}

/// Volume, centroid and inertia (density 1) of the closed outward triangulation, by signed
/// tetrahedra from the vertex mean (module docs), and the principal axes.
fn mass_properties_of(vertices: &[Vec3], faces: &[[u32; 3]]) -> MassProperties {
    let r = vertices.iter().sum::<Vec3>() / vertices.len() as Real;
    let mut volume = 0.0;
    let mut first = Vec3::zeros();
    let mut second = Matrix3::zeros();
    for f in faces {
        let [a, b, c] = f.map(|i| vertices[i as usize] - r);
        let v = a.dot(&b.cross(&c)) / 6.0;
        let s = a + b + c; // the fourth vertex is the reference point, 0
        volume += v;
        first += s * (v / 4.0);
        second += (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose()) * (v / 20.0);
    }
    let d = first / volume;
    let central = second - d * d.transpose() * volume;
    let inertia = Matrix3::identity() * central.trace() - central;
    let inertia = (inertia + inertia.transpose()) * 0.5;
    let (principal_moments, rotation) = principal_axes(&inertia);
    MassProperties { volume, centre: r + d, inertia, principal_moments, rotation }
}

/// Indices of the first vertices extreme along `+x, -x, +y, -y, +z, -z`.
fn extreme_vertices(vertices: &[Vec3]) -> [u32; 6] {
    let mut e = [0u32; 6];
    for axis in 0..3 {
        let (mut imax, mut imin) = (0, 0);
        for (i, v) in vertices.iter().enumerate() {
            if v[axis] > vertices[imax][axis] {
                imax = i;
            }
            if v[axis] < vertices[imin][axis] {
                imin = i;
            }
        }
        e[2 * axis] = imax as u32;
        e[2 * axis + 1] = imin as u32;
    }
    e
}

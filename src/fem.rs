//! Flexible membranes (Section 3.3 of the paper): nodes with lumped masses joined by
//! constant-strain triangles ([`crate::shape::TriElement`]) that contact particles like facets.
//!
//! The in-plane mechanics of a triangle is the constant-strain triangle in its geometrically exact
//! (total Lagrangian) form. With `X₀, X₁, X₂` the reference positions written in an orthonormal
//! basis of the reference plane and `Nᵢ` the linear shape functions, the deformation gradient is
//! the 3 × 2 matrix
//!
//! `F = Σᵢ xᵢ ⊗ ∇Nᵢ`,
//!
//! the Green–Lagrange strain `E = ½(FᵀF − I)` (2 × 2, constant over the triangle), the second
//! Piola–Kirchhoff stress of the plane-stress law `S = E_Y/(1 − ν²) [(1 − ν) E + ν tr(E) I]`
//! (Saint Venant–Kirchhoff), the stored energy `W = A₀ t ½ S : E` and the nodal forces its
//! gradient, `fᵢ = −A₀ t F S ∇Nᵢ`. For small strains this is the linear CST
//! (`σ = D ε`, `f = −K u`); unlike the linear CST it is exactly invariant under rigid rotations,
//! so a membrane may swing and fold without spurious stresses. Plate bending is not modelled (a
//! membrane carries in-plane forces only).
//!
//! **Wrinkling** (`tension_only`, the default): a thin membrane cannot carry compression — it
//! wrinkles. The energy is then Pipkin's relaxation of the Saint Venant–Kirchhoff energy (A. C.
//! Pipkin, IMA J. Appl. Math. 36, 1986), written with the principal Green strains E₁ ≥ E₂:
//! taut (E₂ > −ν E₁, E₁ > 0): `W = c/2 (E₁² + 2ν E₁E₂ + E₂²)`, c = E/(1 − ν²), the
//! energy above; wrinkled (E₁ > 0, E₂ ≤ −ν E₁): `W = E/2 E₁²`, uniaxial tension along the first
//! principal direction; slack (E₁ ≤ 0): `W = 0`. W is continuously differentiable across the
//! regimes, so the forces stay the exact gradient of a stored energy (energy is conserved without
//! damping); the stress is `S = Σ ∂W/∂Eᵢ vᵢ ⊗ vᵢ`. With `tension_only = false` the membrane is
//! the plain Saint Venant–Kirchhoff one in compression too (which softens and becomes unstable
//! past about 42 % compression).

use crate::error::SimError;
use crate::math::{Real, Vec3};
use nalgebra::{Matrix2, Matrix3, Matrix3x2, Vector2};
use serde::{Deserialize, Serialize};

/// A membrane node (SudoDEM's `Node`): a point mass moved by [`crate::engine::FemDriver`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Node {
    /// Position.
    pub pos: Vec3,
    /// Velocity (at the half step, as the bodies').
    pub vel: Vec3,
    /// Reference position (`refPos`; set when the node is made, used by `displ()`).
    pub ref_pos: Vec3,
    /// Lumped mass (0 until the driver's first step gives it ρ t A/3 from each of its triangles).
    pub mass: Real,
    /// Blocked translations, bits 0–2 = x, y, z (a blocked direction keeps its velocity: a fixed
    /// node has all three blocked and zero velocity, a prescribed one its given velocity).
    pub blocked: u8,
    /// Whether the driver's local damping acts on the node (`isDamped`).
    pub is_damped: bool,
    /// `groupMask`.
    pub group_mask: i32,
    /// Step at which the node was made (`iterBorn`).
    pub iter_born: i64,
    /// Time at which the node was made (`timeBorn`).
    pub time_born: Real,
}

impl Node {
    /// A free node at rest at `pos` (its mass comes from its triangles).
    pub fn new(pos: Vec3) -> Self {
        Node {
            pos,
            vel: Vec3::zeros(),
            ref_pos: pos,
            mass: 0.0,
            blocked: 0,
            is_damped: true,
            group_mask: 1,
            iter_born: -1,
            time_born: -1.0,
        }
    }
    /// Is translation `k` (0 = x, 1 = y, 2 = z) blocked?
    #[inline]
    pub fn blocked_trans(&self, k: usize) -> bool {
        self.blocked & (1 << k) != 0
    }
}

/// The nodes of the scene's membranes and their forces (`O.nodes`, `O.nodeforces`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FemState {
    /// The nodes (index = id).
    pub nodes: Vec<Node>,
    /// The total force on each node in the last step: its triangles' elastic forces, the
    /// contact forces its triangles received, surface loads and gravity (`O.nodeforces`).
    pub node_forces: Vec<Vec3>,
    /// Set when nodes were moved or added outside a step: the triangles are placed on their
    /// nodes again before the next step.
    #[serde(skip)]
    pub dirty: bool,
    /// Bumped whenever a node is changed or added outside a step (the driver checks the masses
    /// again).
    #[serde(skip)]
    pub version: u64,
    /// The surface loads' share of `node_forces` in the last step (for their work).
    #[serde(skip)]
    pub load_forces: Vec<Vec3>,
}

impl FemState {
    /// Add a node; returns its id.
    pub fn add_node(&mut self, n: Node) -> Result<usize, SimError> {
        if !(n.pos.iter().chain(n.vel.iter()).all(|x| x.is_finite())) {
            return Err(SimError::Invalid(format!(
                "Node: pos and vel must be finite (got pos {:?}, vel {:?})",
                n.pos.as_slice(),
                n.vel.as_slice()
            )));
        }
        if !(n.mass >= 0.0 && n.mass.is_finite()) {
            return Err(SimError::range("Node.mass", n.mass, "must be ≥ 0 and finite (0: lumped from its triangles)"));
        }
        self.nodes.push(n);
        self.node_forces.push(Vec3::zeros());
        self.dirty = true;
        self.version += 1;
        Ok(self.nodes.len() - 1)
    }
}

/// Elastic constants of the membrane (the `young`, `nu`, `thickness` of the driver).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MembraneElasticity {
    /// Young's modulus \[Pa\].
    pub young: Real,
    /// Poisson's ratio, in [0, 0.5).
    pub nu: Real,
    /// Thickness \[m\].
    pub thickness: Real,
    /// Wrinkle instead of carrying compression (module docs).
    pub tension_only: bool,
}

impl MembraneElasticity {
    /// Checked constants (the names are the driver's attributes).
    pub fn new(young: Real, nu: Real, thickness: Real) -> Result<Self, SimError> {
        if !(young > 0.0 && young.is_finite()) {
            return Err(SimError::range("FEMdriver.young", young, "must be > 0 (Young's modulus of the membrane, Pa)"));
        }
        if !((0.0..0.5).contains(&nu)) {
            return Err(SimError::range("FEMdriver.nu", nu, "must be in [0, 0.5) (Poisson's ratio of the membrane)"));
        }
        if !(thickness > 0.0 && thickness.is_finite()) {
            return Err(SimError::range("FEMdriver.thickness", thickness, "must be > 0 (membrane thickness, m)"));
        }
        Ok(MembraneElasticity { young, nu, thickness, tension_only: true })
    }
    /// Second Piola–Kirchhoff stress of the Green strain `e` (plane stress) and the stored energy
    /// per unit reference volume (module docs: taut, wrinkled or slack with `tension_only`).
    pub fn stress_energy(&self, e: &Matrix2<Real>) -> (Matrix2<Real>, Real) {
        let c = self.young / (1.0 - self.nu * self.nu);
        let taut = || {
            let s = (e * (1.0 - self.nu) + Matrix2::identity() * (self.nu * e.trace())) * c;
            let w = 0.5 * s.component_mul(e).sum();
            (s, w)
        };
        if !self.tension_only {
            return taut();
        }
        // principal strains e1 ≥ e2 of the symmetric 2 × 2 matrix, and the first direction
        let (a, b, d) = (e[(0, 0)], e[(0, 1)], e[(1, 1)]);
        let (m, r) = (0.5 * (a + d), (0.25 * (a - d) * (a - d) + b * b).sqrt());
        let (e1, e2) = (m + r, m - r);
        if e1 <= 0.0 {
            return (Matrix2::zeros(), 0.0);
        }
        if e2 > -self.nu * e1 {
            return taut();
        }
        // wrinkled: uniaxial tension along v1
        let v1 = if r > 0.0 {
            let v = if (a - d) >= 0.0 { Vector2::new(a - e2, b) } else { Vector2::new(b, d - e2) };
            v / v.norm()
        } else {
            Vector2::new(1.0, 0.0)
        };
        (v1 * v1.transpose() * (self.young * e1), 0.5 * self.young * e1 * e1)
    }
    /// Second Piola–Kirchhoff stress of the Green strain `e` ([`Self::stress_energy`]).
    pub fn stress(&self, e: &Matrix2<Real>) -> Matrix2<Real> {
        self.stress_energy(e).0
    }
}

/// The reference configuration of a triangle: its area and the gradients of its shape functions
/// in an orthonormal basis of the reference plane.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Reference {
    /// Reference area A₀.
    pub area: Real,
    /// ∇Nᵢ, i = 0, 1, 2 (they sum to zero).
    pub grad: [Vector2<Real>; 3],
    /// Reference positions of the three nodes (`refPos`).
    pub pos: [Vec3; 3],
}

impl Reference {
    /// The reference configuration of the triangle `x` (an error for a degenerate one).
    pub fn of(x: &[Vec3; 3]) -> Result<Reference, SimError> {
        let (a, b) = (x[1] - x[0], x[2] - x[0]);
        let cross = a.cross(&b);
        let twice = cross.norm();
        let edge = a.norm().max(b.norm()).max((x[2] - x[1]).norm());
        if !(twice > 1e-12 * edge * edge) {
            return Err(SimError::Invalid(format!(
                "TriElement: nodes at {:?}, {:?}, {:?} are collinear or coincident (zero area)",
                x[0].as_slice(),
                x[1].as_slice(),
                x[2].as_slice()
            )));
        }
        // Local basis e1 along edge 0→1, e2 in the plane.
        let e1 = a / a.norm();
        let e2 = (cross / twice).cross(&e1);
        let p = |v: Vec3| Vector2::new(v.dot(&e1), v.dot(&e2));
        let (p1, p2) = (p(a), p(b));
        // Shape functions N = [1 − ξ − η, ξ, η] with [p1 p2] (ξ, η)ᵀ = X − X₀.
        let jac = Matrix2::new(p1.x, p2.x, p1.y, p2.y);
        let inv = jac.try_inverse().ok_or_else(|| SimError::Invalid("TriElement: degenerate reference".into()))?;
        // ∇ξ, ∇η are the rows of J⁻¹.
        let g1 = Vector2::new(inv[(0, 0)], inv[(0, 1)]);
        let g2 = Vector2::new(inv[(1, 0)], inv[(1, 1)]);
        Ok(Reference { area: 0.5 * twice, grad: [-g1 - g2, g1, g2], pos: *x })
    }
    /// Deformation gradient F = Σ xᵢ ⊗ ∇Nᵢ of the current positions `x`.
    pub fn deformation_gradient(&self, x: &[Vec3; 3]) -> Matrix3x2<Real> {
        let mut f = Matrix3x2::zeros();
        for (xi, g) in x.iter().zip(&self.grad) {
            f += xi * g.transpose();
        }
        f
    }
    /// Green–Lagrange strain E = ½(FᵀF − I) at the current positions.
    pub fn green_strain(&self, x: &[Vec3; 3]) -> Matrix2<Real> {
        let f = self.deformation_gradient(x);
        (f.transpose() * f - Matrix2::identity()) * 0.5
    }
    /// Elastic forces on the three nodes, fᵢ = −A₀ t F S ∇Nᵢ, and the stored energy
    /// W = ½ A₀ t S : E.
    pub fn forces(&self, x: &[Vec3; 3], el: &MembraneElasticity) -> ([Vec3; 3], Real) {
        let f = self.deformation_gradient(x);
        let e = (f.transpose() * f - Matrix2::identity()) * 0.5;
        let (s, w) = el.stress_energy(&e);
        let k = self.area * el.thickness;
        let fs = f * s;
        let out = [-(fs * self.grad[0]) * k, -(fs * self.grad[1]) * k, -(fs * self.grad[2]) * k];
        (out, k * w)
    }
    /// Cauchy (true) membrane stress σ = F S Fᵀ / J in world axes, with J = A/A₀ the area ratio
    /// (the thickness taken as constant).
    pub fn cauchy_stress(&self, x: &[Vec3; 3], el: &MembraneElasticity) -> Matrix3<Real> {
        let f = self.deformation_gradient(x);
        let e = (f.transpose() * f - Matrix2::identity()) * 0.5;
        let s = el.stress(&e);
        let area = 0.5 * (x[1] - x[0]).cross(&(x[2] - x[0])).norm();
        f * s * f.transpose() * (self.area / area)
    }
}

/// Barycentric coordinates of the projection of `p` on the plane of triangle `x`, clamped to the
/// triangle (so a contact point just beyond an edge, in the margin, loads the nearest points of
/// the triangle): non-negative, summing to one.
pub fn barycentric_clamped(x: &[Vec3; 3], p: &Vec3) -> [Real; 3] {
    let (a, b, c) = (x[1] - x[0], x[2] - x[0], p - x[0]);
    let (aa, ab, bb, ca, cb) = (a.dot(&a), a.dot(&b), b.dot(&b), c.dot(&a), c.dot(&b));
    let det = aa * bb - ab * ab;
    if !(det > 0.0) {
        return [1.0 / 3.0; 3]; // a collapsed triangle: its centroid
    }
    let (mut u, mut v) = ((bb * ca - ab * cb) / det, (aa * cb - ab * ca) / det);
    if !(u >= 0.0 && v >= 0.0 && u + v <= 1.0) {
        // Outside: the closest point of the triangle lies on an edge.
        let on = |o: Vec3, d: Vec3| ((p - o).dot(&d) / d.dot(&d)).clamp(0.0, 1.0);
        let cands = [
            {
                let t = on(x[0], a);
                (t, 0.0)
            },
            {
                let t = on(x[0], b);
                (0.0, t)
            },
            {
                let t = on(x[1], x[2] - x[1]);
                (1.0 - t, t)
            },
        ];
        let dist = |(s, t): (Real, Real)| (x[0] + a * s + b * t - p).norm_squared();
        let best = cands.into_iter().min_by(|l, r| dist(*l).total_cmp(&dist(*r))).unwrap_or((0.0, 0.0));
        (u, v) = best;
    }
    [1.0 - u - v, u, v]
}

/// A triangulated mesh: node positions and triangles (node indices, counter-clockwise seen
/// from the side the normals point to).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Node positions.
    pub nodes: Vec<Vec3>,
    /// Triangles.
    pub triangles: Vec<[u32; 3]>,
}

impl Mesh {
    /// The parallelogram `origin + s u + t v`, s, t ∈ [0, 1], as `nu × nv` cells each split in two
    /// triangles along alternating diagonals (normals along u × v).
    pub fn parallelogram(origin: Vec3, u: Vec3, v: Vec3, nu: usize, nv: usize) -> Result<Mesh, SimError> {
        if nu == 0 || nv == 0 || nu > 10_000 || nv > 10_000 {
            return Err(SimError::range("resolution", format!("{nu} × {nv}"), "must be 1..10000 cells per side"));
        }
        let id = |i: usize, j: usize| (j * (nu + 1) + i) as u32;
        let mut m = Mesh::default();
        for j in 0..=nv {
            for i in 0..=nu {
                m.nodes.push(origin + u * (i as Real / nu as Real) + v * (j as Real / nv as Real));
            }
        }
        for j in 0..nv {
            for i in 0..nu {
                let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                if (i + j) % 2 == 0 {
                    m.triangles.push([a, b, c]);
                    m.triangles.push([a, c, d]);
                } else {
                    m.triangles.push([a, b, d]);
                    m.triangles.push([b, c, d]);
                }
            }
        }
        Ok(m)
    }

    /// The lateral surface of the cylinder of axis z from `bottom_centre`, `radius`, `height`:
    /// `segments` nodes around, rows spaced about as far apart as the nodes around (at least one
    /// row of cells), normals pointing out. Rows are staggered by half a segment so that the
    /// triangles are nearly equilateral.
    pub fn cylinder(bottom_centre: Vec3, radius: Real, height: Real, segments: usize) -> Result<Mesh, SimError> {
        if !(radius > 0.0 && radius.is_finite()) {
            return Err(SimError::range("radius", radius, "must be > 0"));
        }
        if !(height > 0.0 && height.is_finite()) {
            return Err(SimError::range("height", height, "must be > 0"));
        }
        if !(3..=10_000).contains(&segments) {
            return Err(SimError::range("elm_res", segments, "must be 3..10000 (nodes around the cylinder)"));
        }
        let arc = 2.0 * std::f64::consts::PI / segments as Real;
        let side = radius * arc;
        let rows = ((height / (side * 0.866)).round() as usize).max(1);
        let mut m = Mesh::default();
        for j in 0..=rows {
            let z = height * j as Real / rows as Real;
            let shift = if j % 2 == 1 { 0.5 } else { 0.0 };
            for i in 0..segments {
                let a = (i as Real + shift) * arc;
                m.nodes.push(bottom_centre + Vec3::new(radius * a.cos(), radius * a.sin(), z));
            }
        }
        let id = |i: usize, j: usize| (j * segments + i % segments) as u32;
        for j in 0..rows {
            for i in 0..segments {
                if j % 2 == 0 {
                    // row j unshifted, row j+1 shifted forward by half a segment
                    m.triangles.push([id(i, j), id(i + 1, j), id(i, j + 1)]);
                    m.triangles.push([id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
                } else {
                    m.triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
                    m.triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                }
            }
        }
        Ok(m)
    }
}

/// Add the nodes and triangles of `mesh` to the scene as a membrane of material `mat` with
/// contact margin `half_thick`; returns the ids of the new nodes and of the triangles' bodies.
pub fn add_membrane(
    scene: &mut crate::scene::Scene<crate::math::D3>,
    mesh: &Mesh,
    mat: usize,
    half_thick: Real,
) -> Result<(Vec<usize>, Vec<usize>), SimError> {
    let base = scene.fem.nodes.len();
    if let Some(t) = mesh.triangles.iter().find(|t| t.iter().any(|&k| k as usize >= mesh.nodes.len())) {
        return Err(SimError::NotFound(format!("triangle {t:?}: the mesh has {} nodes", mesh.nodes.len())));
    }
    let mut nodes = Vec::with_capacity(mesh.nodes.len());
    for p in &mesh.nodes {
        let mut n = Node::new(*p);
        n.iter_born = scene.iter as i64;
        n.time_born = scene.time;
        nodes.push(scene.fem.add_node(n)?);
    }
    let mut bodies = Vec::with_capacity(mesh.triangles.len());
    for t in &mesh.triangles {
        let ids = t.map(|k| (k as usize + base) as u32);
        let b = crate::utils::tri_element(&scene.fem, ids, mat, half_thick)?;
        bodies.push(scene.add_body(b)?.0);
    }
    Ok((nodes, bodies))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    fn el() -> MembraneElasticity {
        MembraneElasticity::new(1e6, 0.3, 1e-3).unwrap()
    }

    fn tri() -> [Vec3; 3] {
        [Vec3::new(0.1, -0.2, 0.3), Vec3::new(1.3, 0.1, 0.2), Vec3::new(0.4, 0.9, 0.5)]
    }

    #[test]
    fn shape_function_gradients_reproduce_positions() {
        let x = tri();
        let r = Reference::of(&x).unwrap();
        // F of the reference configuration is the embedding of the plane: FᵀF = I.
        let f = r.deformation_gradient(&x);
        assert!((f.transpose() * f - Matrix2::identity()).norm() < 1e-13);
        assert!((r.grad[0] + r.grad[1] + r.grad[2]).norm() < 1e-13);
        assert!((r.area - 0.5 * (x[1] - x[0]).cross(&(x[2] - x[0])).norm()).abs() < 1e-15);
    }

    #[test]
    fn rigid_motion_gives_no_force() {
        let x = tri();
        let r = Reference::of(&x).unwrap();
        let rot = Rotation3::from_euler_angles(0.7, -1.1, 2.3);
        let y = x.map(|p| rot * p + Vec3::new(3.0, -2.0, 5.0));
        let (f, w) = r.forces(&y, &el());
        for fi in f {
            assert!(fi.norm() < 1e-9, "{fi:?}");
        }
        assert!(w.abs() < 1e-15);
    }

    #[test]
    fn uniaxial_stretch_matches_plane_stress_law() {
        // A right triangle in the xy plane stretched by λ along x, held in y: E11 = (λ² − 1)/2,
        // S11 = E/(1−ν²) E11, S22 = ν S11; the resultant on the edge x = L is S11·λ·t·(edge length).
        let x = [Vec3::new(0.0, 0.0, 0.0), Vec3::new(2.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.0)];
        let r = Reference::of(&x).unwrap();
        let lam = 1.1;
        let y = x.map(|p| Vec3::new(lam * p.x, p.y, p.z));
        let e = r.green_strain(&y);
        let e11 = 0.5 * (lam * lam - 1.0);
        assert!((e[(0, 0)] - e11).abs() < 1e-14 && e[(1, 1)].abs() < 1e-14 && e[(0, 1)].abs() < 1e-14);
        let m = el();
        let (f, w) = r.forces(&y, &m);
        let s11 = m.young / (1.0 - m.nu * m.nu) * e11;
        // Forces balance; node 1 (x = 2λ) is pulled back by the stress over the triangle:
        // f₁ = −A₀ t F S ∇N₁, ∇N₁ = (1/2, 0): f₁x = −A₀ t λ S11 / 2 with A₀ = 1.
        assert!((f[0] + f[1] + f[2]).norm() < 1e-9);
        let want = -m.thickness * lam * s11 * 0.5; // A₀ = 1
        assert!((f[1].x - want).abs() < 1e-9 * want.abs(), "{} vs {want}", f[1].x);
        let w_want = 0.5 * 1.0 * m.thickness * (s11 * e11);
        assert!((w - w_want).abs() < 1e-12 * w_want);
    }

    #[test]
    fn simple_shear_gives_the_shear_modulus() {
        // F = [[1, γ], [0, 1]] in the plane: E12 = γ/2, S12 = E/(1 + ν) E12 (plain law); with
        // tension_only the sheared membrane is wrinkled (principal strains ≈ ±γ/2).
        let x = [Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.0)];
        let r = Reference::of(&x).unwrap();
        let g = 1e-3;
        let y = x.map(|p| Vec3::new(p.x + g * p.y, p.y, 0.0));
        let e = r.green_strain(&y);
        assert!((e[(0, 1)] - g / 2.0).abs() < 1e-15 && (e[(1, 1)] - g * g / 2.0).abs() < 1e-15);
        let plain = MembraneElasticity { tension_only: false, ..el() };
        let s = plain.stress(&e);
        let want = plain.young / (1.0 + plain.nu) * g / 2.0;
        assert!((s[(0, 1)] - want).abs() < 1e-12 * want, "{} vs {want}", s[(0, 1)]);
        let w = el().stress_energy(&e);
        assert!(w.1 < plain.stress_energy(&e).1, "wrinkled shear stores less energy");
    }

    #[test]
    fn forces_are_the_energy_gradient() {
        let x = tri();
        let r = Reference::of(&x).unwrap();
        let y = [x[0] + Vec3::new(0.05, -0.02, 0.1), x[1] + Vec3::new(-0.03, 0.04, 0.0), x[2]];
        let m = el();
        let (f, _) = r.forces(&y, &m);
        let h = 1e-7;
        for i in 0..3 {
            for k in 0..3 {
                let (mut yp, mut ym) = (y, y);
                yp[i][k] += h;
                ym[i][k] -= h;
                let g = (r.forces(&yp, &m).1 - r.forces(&ym, &m).1) / (2.0 * h);
                assert!((f[i][k] + g).abs() < 1e-5 * (1.0 + g.abs()), "node {i} axis {k}: {} vs {}", f[i][k], -g);
            }
        }
    }

    #[test]
    fn the_relaxed_energy_is_continuous_and_its_stress_is_its_gradient() {
        // principal strains (e1, e2) across the taut / wrinkled / slack boundaries, rotated
        let m = el();
        let plain = MembraneElasticity { tension_only: false, ..m };
        let rot = |e1: Real, e2: Real, th: Real| {
            let (c, s) = (th.cos(), th.sin());
            let q = Matrix2::new(c, -s, s, c);
            q * Matrix2::new(e1, 0.0, 0.0, e2) * q.transpose()
        };
        for &(e1, e2) in &[(0.02, 0.01), (0.02, -0.005), (0.02, -0.0061), (0.02, -0.03), (-0.01, -0.02), (0.01, 0.01)] {
            let e = rot(e1, e2, 0.4);
            let (s, w) = m.stress_energy(&e);
            // S = ∂W/∂E by central differences on the symmetric components
            let h = 1e-8;
            for (i, j) in [(0, 0), (1, 1), (0, 1)] {
                let mut d = Matrix2::zeros();
                d[(i, j)] = h;
                d[(j, i)] = h;
                let g = (m.stress_energy(&(e + d)).1 - m.stress_energy(&(e - d)).1) / (2.0 * h);
                let want = if i == j { s[(i, j)] } else { 2.0 * s[(i, j)] };
                assert!((g - want).abs() < 1e-4 * (1.0 + want.abs()), "({e1}, {e2}) [{i}{j}]: {g} vs {want}");
            }
            let taut = e2 > -m.nu * e1 && e1 > 0.0;
            if taut {
                assert_eq!(m.stress_energy(&e), plain.stress_energy(&e));
            } else if e1 > 0.0 {
                // wrinkled: uniaxial tension E e1 along the first direction, less energy than plain
                assert!((w - 0.5 * m.young * e1 * e1).abs() < 1e-9 * w);
                assert!(w <= plain.stress_energy(&e).1 + 1e-12);
                let eig = s.symmetric_eigenvalues();
                assert!(
                    eig.min().abs() < 1e-6 * m.young * e1 && (eig.max() - m.young * e1).abs() < 1e-6 * m.young * e1
                );
            } else {
                assert_eq!(w, 0.0);
            }
        }
        // continuity at the taut/wrinkled boundary e2 = −ν e1
        let (a, b) = (
            m.stress_energy(&rot(0.02, -0.3 * 0.02 + 1e-12, 0.1)),
            m.stress_energy(&rot(0.02, -0.3 * 0.02 - 1e-12, 0.1)),
        );
        assert!((a.1 - b.1).abs() < 1e-9 * a.1 && (a.0 - b.0).norm() < 1e-6 * a.0.norm());
    }

    #[test]
    fn barycentric_inside_and_clamped() {
        let x = [Vec3::zeros(), Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.0)];
        let l = barycentric_clamped(&x, &Vec3::new(0.2, 0.3, 0.7));
        assert!((l[0] - 0.5).abs() < 1e-15 && (l[1] - 0.2).abs() < 1e-15 && (l[2] - 0.3).abs() < 1e-15);
        let l = barycentric_clamped(&x, &Vec3::new(0.5, -0.1, 0.0));
        assert!((l[0] - 0.5).abs() < 1e-15 && (l[1] - 0.5).abs() < 1e-15 && l[2].abs() < 1e-15);
        let l = barycentric_clamped(&x, &Vec3::new(2.0, 2.0, 0.0));
        assert!(l[0].abs() < 1e-15 && (l[1] - 0.5).abs() < 1e-15 && (l[2] - 0.5).abs() < 1e-15);
    }

    #[test]
    fn meshes_cover_their_surfaces_with_outward_normals() {
        let m = Mesh::parallelogram(Vec3::zeros(), Vec3::new(2.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.0), 4, 3).unwrap();
        assert_eq!((m.nodes.len(), m.triangles.len()), (20, 24));
        let area = |m: &Mesh, t: &[u32; 3]| {
            let x = t.map(|k| m.nodes[k as usize]);
            (x[1] - x[0]).cross(&(x[2] - x[0]))
        };
        let total: Vec3 = m.triangles.iter().map(|t| area(&m, t) * 0.5).sum();
        assert!((total - Vec3::new(0.0, 0.0, 2.0)).norm() < 1e-12, "{total:?}");
        let (r, h, n) = (0.5, 1.2, 24);
        let c = Mesh::cylinder(Vec3::new(1.0, 2.0, 3.0), r, h, n).unwrap();
        let mut a = 0.0;
        for t in &c.triangles {
            let x = t.map(|k| c.nodes[k as usize]);
            let cr = area(&c, t);
            let mid = (x[0] + x[1] + x[2]) / 3.0 - Vec3::new(1.0, 2.0, 3.0);
            assert!(cr.dot(&Vec3::new(mid.x, mid.y, 0.0)) > 0.0, "inward triangle {t:?}");
            a += 0.5 * cr.norm();
        }
        // the inscribed prism's area: n chords of 2r sin(π/n) times h
        let want = n as Real * 2.0 * r * (std::f64::consts::PI / n as Real).sin() * h;
        assert!((a - want).abs() < 2e-3 * want, "{a} vs {want}");
    }

    #[test]
    fn bad_constants_are_named() {
        let e = MembraneElasticity::new(0.0, 0.3, 1e-3).unwrap_err().to_string();
        assert!(e.contains("FEMdriver.young"), "{e}");
        let e = MembraneElasticity::new(1e6, 0.5, 1e-3).unwrap_err().to_string();
        assert!(e.contains("FEMdriver.nu"), "{e}");
        let e = MembraneElasticity::new(1e6, 0.3, 0.0).unwrap_err().to_string();
        assert!(e.contains("FEMdriver.thickness"), "{e}");
    }
}

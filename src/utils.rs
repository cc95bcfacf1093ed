//! Helpers to build common bodies (the Rust side of `sudodem.utils`).

use crate::body::{Body, State};
use crate::error::{check_finite, SimError};
use crate::math::{Dim, Linear, Quat, Real, Vec3, D2, D3};
use crate::scene::Scene;
use crate::shape::{Shape2, Shape3, ShapeGeometry, Sphere, Wall};
use crate::space::Space;

/// A dynamic sphere at `center` of radius `radius`, material `mat` (mass from its density).
pub fn sphere(scene: &Scene<D3>, center: [Real; 3], radius: Real, mat: usize) -> Result<Body<D3>, SimError> {
    let s = Sphere::new(radius)?;
    for (i, c) in center.iter().enumerate() {
        check_finite(["center[0]", "center[1]", "center[2]"][i], *c)?;
    }
    let rho = material_density(scene.materials.get(mat).map(|m| m.density()), mat)?;
    let m = rho * s.volume();
    let state = State {
        pos: <D3 as Dim>::V::from_slice(&center),
        mass: m,
        inertia: <D3 as Dim>::A::from_slice(&[s.sphere_inertia(m); 3]),
        ..Default::default()
    };
    Ok(Body::new(Shape3::Sphere(s), mat, state))
}

/// A dynamic disk at `center` of radius `radius` (mass = density · area · `z_dim`).
pub fn disk(scene: &Scene<D2>, center: [Real; 2], radius: Real, z_dim: Real, mat: usize) -> Result<Body<D2>, SimError> {
    let s = Sphere::new(radius)?;
    crate::error::check_positive("z_dim", z_dim)?;
    for (i, c) in center.iter().enumerate() {
        check_finite(["center[0]", "center[1]"][i], *c)?;
    }
    let rho = material_density(scene.materials.get(mat).map(|m| m.density()), mat)?;
    let m = rho * s.area() * z_dim;
    let state =
        State { pos: <D2 as Dim>::V::from_slice(&center), mass: m, inertia: s.disk_inertia(m), ..Default::default() };
    Ok(Body::new(Shape2::Disk(s), mat, state))
}

/// A dynamic superellipsoid, poly-superellipsoid or GJK particle body of material `mat` (any
/// shape with [`Shape3::mass_properties`]): the state sits at the
/// mass centre `pos` with the principal axes of inertia; the shape's geometric frame (Eqs. 6–8)
/// has orientation `shape_ori`. Mass = density × volume, inertia = density × principal moments ×
/// `inertia_scale`; integrated with the aspherical rotation.
pub fn superquadric(
    scene: &Scene<D3>,
    shape: Shape3,
    pos: Vec3,
    shape_ori: Quat,
    mat: usize,
    inertia_scale: Real,
) -> Result<Body<D3>, SimError> {
    shape.mass_properties().ok_or_else(|| {
        SimError::Invalid(
            "superquadric() needs a solid: superellipsoid, poly-superellipsoid, GJK particle or capsule".into(),
        )
    })?;
    crate::error::check_positive("inertiaScale", inertia_scale)?;
    for (i, c) in pos.iter().enumerate() {
        check_finite(["pos[0]", "pos[1]", "pos[2]"][i], *c)?;
    }
    let rho = material_density(scene.materials.get(mat).map(|m| m.density()), mat)?;
    let mut b = solid_body(shape, pos, shape_ori, rho, inertia_scale)?;
    b.material = mat;
    Ok(b)
}

/// A dynamic body of a convex solid (any shape with [`Shape3::mass_properties`]) of density `rho`:
/// the state at the mass centre `pos` with the principal axes (the shape frame turned by
/// `shape_ori`), mass `rho · volume`, inertia `rho · principal moments · inertia_scale`, the
/// aspherical rotation; material 0 until set.
pub fn solid_body(
    shape: Shape3,
    pos: Vec3,
    shape_ori: Quat,
    rho: Real,
    inertia_scale: Real,
) -> Result<Body<D3>, SimError> {
    let mp = *shape
        .mass_properties()
        .ok_or_else(|| SimError::Invalid(format!("a {} has no mass properties: not a solid", shape.kind().name())))?;
    let state = State {
        pos,
        ori: shape_ori * mp.rotation,
        mass: rho * mp.volume,
        inertia: mp.principal_moments * (rho * inertia_scale),
        ..Default::default()
    };
    let mut b = Body::new(shape, 0, state);
    b.aspherical = true;
    Ok(b)
}

fn material_density(d: Option<Real>, mat: usize) -> Result<Real, SimError> {
    d.ok_or_else(|| SimError::range("material", mat, "must be the id of a material of the scene"))
}

/// A fixed triangular facet body from three world vertices (SudoDEM's `utils.facet`); the body
/// sits at the triangle's centroid.
pub fn facet(vertices: [Vec3; 3], mat: usize) -> Result<Body<D3>, SimError> {
    let (f, c) = crate::shape::Facet::from_world(vertices)?;
    let mut b = Body::new(Shape3::from(f), mat, State { pos: c, ..Default::default() });
    b.dynamic = false;
    Ok(b)
}

/// A membrane triangle (SudoDEM's `TriElement` body) on nodes `nodes` of `fem`, contact margin
/// `half_thick` (non-dynamic: its nodes move it).
pub fn tri_element(
    fem: &crate::fem::FemState,
    nodes: [u32; 3],
    mat: usize,
    half_thick: Real,
) -> Result<Body<D3>, SimError> {
    let pos = |n: u32| {
        fem.nodes
            .get(n as usize)
            .map(|x| x.pos)
            .ok_or_else(|| SimError::NotFound(format!("node {n}: the scene has {} nodes (O.nodes)", fem.nodes.len())))
    };
    let x = [pos(nodes[0])?, pos(nodes[1])?, pos(nodes[2])?];
    let (t, c) = crate::shape::TriElement::new(nodes, &x, half_thick)?;
    let mut b = Body::new(Shape3::from(t), mat, State { pos: c, ..Default::default() });
    b.dynamic = false;
    Ok(b)
}

/// An infinite wall (fixed, non-dynamic) at coordinate `position` along `axis`.
pub fn wall<D: Space>(position: Real, axis: usize, sense: i32) -> Result<(Wall, State<D>), SimError> {
    check_finite("position", position)?;
    let w = Wall::new(axis, sense, D::N)?;
    let mut pos = D::V::zero();
    pos.set(axis, position);
    Ok((w, State { pos, ..Default::default() }))
}

/// An infinite 3D wall body.
pub fn wall3(position: Real, axis: usize, sense: i32, mat: usize) -> Result<Body<D3>, SimError> {
    let (w, st) = wall::<D3>(position, axis, sense)?;
    let mut b = Body::new(Shape3::Wall(w), mat, st);
    b.dynamic = false;
    Ok(b)
}

/// An infinite 2D wall body.
pub fn wall2(position: Real, axis: usize, sense: i32, mat: usize) -> Result<Body<D2>, SimError> {
    let (w, st) = wall::<D2>(position, axis, sense)?;
    let mut b = Body::new(Shape2::Wall(w), mat, st);
    b.dynamic = false;
    Ok(b)
}

/// The inside test of a 3D particle's shape for world points: spheres, superellipsoids and
/// poly-superellipsoids (inside–outside function of Eqs. 6–8 ≤ 1), GJK particles and capsules
/// (the kernel's distance to the point at most the margin); `None` for walls, facets and clumps.
pub fn point_inside(b: &crate::body::Body<D3>) -> Option<crate::space::InsideTest<'_>> {
    use crate::shape::Solid;
    Some(match &b.shape {
        Shape3::Sphere(s) => {
            let (c, r2) = (b.state.pos, s.radius * s.radius);
            Box::new(move |p: &Vec3| (p - c).norm_squared() <= r2)
        }
        Shape3::Superellipsoid(s) => {
            let (o, q) = s.mass_properties().shape_pose(&b.state.pos, &b.state.ori);
            Box::new(move |p: &Vec3| s.inside_outside(&q.inverse_transform_vector(&(p - o))) <= 1.0)
        }
        Shape3::PolySuperellipsoid(s) => {
            let (o, q) = s.mass_properties().shape_pose(&b.state.pos, &b.state.ori);
            Box::new(move |p: &Vec3| s.inside_outside(&q.inverse_transform_vector(&(p - o))) <= 1.0)
        }
        Shape3::GjkParticle(_) | Shape3::Capsule(_) => {
            let pose = crate::contact::support::Pose::of(&b.shape, &b.state.pos, &b.state.ori);
            let placed = crate::contact::support::Placed::with_pose(&b.shape, &b.state.pos, &pose)?;
            let margin = b.shape.sweep_radius();
            let set = crate::contact::gjk::GjkSettings { separation: margin, ..Default::default() };
            Box::new(move |p: &Vec3| {
                let o = crate::contact::gjk::gjk_distance(|n| placed.kernel_support(n), |_| *p, &Vec3::x(), &set);
                o.status != crate::contact::gjk::GjkStatus::Separated && o.distance <= margin
            })
        }
        Shape3::Wall(_) | Shape3::Facet(_) | Shape3::Clump(_) | Shape3::TriElement(_) => return None,
    })
}

/// Porosity of the box `[lo, hi]` by voxel sampling (SudoDEM's `utils.voxelPorosity`): the
/// fraction of voxel centres inside no particle, with `resolution` voxels along the box's longest
/// side. Spheres, superellipsoids and poly-superellipsoids (inside–outside function of Eqs. 6–8
/// ≤ 1) and GJK particles (kernel and margin) count; walls and facets do not.
pub fn voxel_porosity(scene: &Scene<D3>, resolution: usize, lo: Vec3, hi: Vec3) -> Result<Real, SimError> {
    use crate::shape::ShapeGeometry;
    if !(1..=2000).contains(&resolution) {
        return Err(SimError::range("resolution", resolution, "must be in 1..=2000"));
    }
    let ext = hi - lo;
    if !(ext.min() > 0.0 && ext.iter().all(|x| x.is_finite())) {
        return Err(SimError::Invalid("voxelPorosity: end must exceed start on every axis".into()));
    }
    let h = ext.max() / resolution as Real;
    let n: [usize; 3] = std::array::from_fn(|i| ((ext[i] / h).round() as usize).max(1));
    let step: [Real; 3] = std::array::from_fn(|i| ext[i] / n[i] as Real);
    let mut filled = vec![false; n[0] * n[1] * n[2]];
    for b in scene.bodies.iter().filter(|b| !b.erased) {
        let Some(inside) = point_inside(b) else { continue };
        let bb = b.shape.aabb(&b.state.pos, &b.state.ori);
        let range = |i: usize| -> (usize, usize) {
            let a = ((bb.min[i] - lo[i]) / step[i] - 0.5).ceil().max(0.0) as usize;
            let z = (((bb.max[i] - lo[i]) / step[i] - 0.5).floor() + 1.0).clamp(0.0, n[i] as Real) as usize;
            (a.min(n[i]), z)
        };
        let (rx, ry, rz) = (range(0), range(1), range(2));
        for k in rz.0..rz.1 {
            for j in ry.0..ry.1 {
                for i in rx.0..rx.1 {
                    let idx = (k * n[1] + j) * n[0] + i;
                    if filled[idx] {
                        continue;
                    }
                    let p = Vec3::new(
                        lo.x + (i as Real + 0.5) * step[0],
                        lo.y + (j as Real + 0.5) * step[1],
                        lo.z + (k as Real + 0.5) * step[2],
                    );
                    if inside(&p) {
                        filled[idx] = true;
                    }
                }
            }
        }
    }
    let solid = filled.iter().filter(|&&f| f).count();
    Ok(1.0 - solid as Real / filled.len() as Real)
}

//! Helpers to build common bodies (the Rust side of `sudodem.utils`).

use crate::body::{Body, State};
use crate::error::{check_finite, SimError};
use crate::math::{Dim, Linear, Quat, Real, Vec3, D2, D3};
use crate::scene::Scene;
use crate::shape::{Shape2, Shape3, Sphere, Wall};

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

/// A dynamic superellipsoid or poly-superellipsoid body of material `mat`: the state sits at the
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
    let mp = *shape
        .mass_properties()
        .ok_or_else(|| SimError::Invalid("superquadric() needs a superellipsoid or poly-superellipsoid".into()))?;
    crate::error::check_positive("inertiaScale", inertia_scale)?;
    for (i, c) in pos.iter().enumerate() {
        check_finite(["pos[0]", "pos[1]", "pos[2]"][i], *c)?;
    }
    let rho = material_density(scene.materials.get(mat).map(|m| m.density()), mat)?;
    let state = State {
        pos,
        ori: shape_ori * mp.rotation,
        mass: rho * mp.volume,
        inertia: mp.principal_moments * (rho * inertia_scale),
        ..Default::default()
    };
    let mut b = Body::new(shape, mat, state);
    b.aspherical = true;
    Ok(b)
}

fn material_density(d: Option<Real>, mat: usize) -> Result<Real, SimError> {
    d.ok_or_else(|| SimError::range("material", mat, "must be the id of a material in O.materials"))
}

/// An infinite wall (fixed, non-dynamic) at coordinate `position` along `axis`.
pub fn wall<D: Dim>(position: Real, axis: usize, sense: i32) -> Result<(Wall, State<D>), SimError> {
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

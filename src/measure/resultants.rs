//! Resultants (YADE's `utils.sumForces`, `sumTorques`, `forcesOnPlane`, `momentum`,
//! `angularMomentum`): forces and torques summed over bodies or over the contacts crossing a
//! plane, and the linear and angular momentum of the bodies.
//!
//! The forces and torques on bodies are those of the force container after the last step
//! (`O.forces.f(id)`, `O.forces.t(id)`): the contacts' and the applied ones (`addF`, force
//! engines), without gravity, which the integrator adds to the acceleration.

use super::stress::contacts_with_branch;
use crate::error::SimError;
use crate::math::{Dim, Linear, Real};
use crate::scene::Scene;
use crate::space::Space;

/// Check that every id of `ids` is a body of the scene that is not erased (errors name
/// `ids[k]`).
fn check_ids<D: Space>(scene: &Scene<D>, ids: &[usize]) -> Result<(), SimError> {
    let n = scene.bodies.len();
    for (k, &id) in ids.iter().enumerate() {
        let allowed = format!("must be the id of a body of the scene (0..{})", n as i64 - 1);
        match scene.bodies.get(id) {
            None => return Err(SimError::range(&format!("ids[{k}]"), id, &allowed)),
            Some(b) if b.erased => {
                return Err(SimError::range(&format!("ids[{k}]"), id, &format!("body #{id} was erased")))
            }
            Some(_) => {}
        }
    }
    Ok(())
}

/// `v / |v|`, or an error naming `what` for a zero or non-finite vector.
fn unit<V: Linear>(v: &V, what: &str) -> Result<V, SimError> {
    let l = v.norm();
    if !(v.is_finite() && l > 0.0) {
        return Err(SimError::range(what, format!("{:?}", v.to_vec()), "must be a finite non-zero vector"));
    }
    Ok(*v * (1.0 / l))
}

/// The force and torque on body `id` of the last step (zero for a body the force container has
/// not reached yet).
fn force_torque<D: Space>(scene: &Scene<D>, id: usize) -> (D::V, D::A) {
    scene.forces.fb.get(id).copied().unwrap_or((D::V::zero(), D::A::zero()))
}

/// `Σ_{b ∈ ids} F_b · d̂`: the force on the bodies `ids` projected on the unit vector of
/// `direction` (YADE's `sumForces`; `direction` need not be unit, it is normalised). Errors name
/// `ids[k]` (not a body, erased) or `direction` (zero or not finite).
pub fn sum_forces<D: Space>(scene: &Scene<D>, ids: &[usize], direction: &D::V) -> Result<Real, SimError> {
    check_ids(scene, ids)?;
    let d = unit(direction, "direction")?;
    Ok(ids.iter().map(|&id| force_torque(scene, id).0.dot(&d)).sum())
}

/// `Σ_{b ∈ ids} (T_b + (x_b − p) × F_b) · â`: the moment about the axis through `point` along the
/// unit vector of `axis` of the forces and torques on the bodies `ids` (YADE's `sumTorques`; in
/// 2D the moment about `point`, `axis` a non-zero number whose sign orients it). Errors name
/// `ids[k]`, `axis` (zero or not finite) or `point` (not finite).
pub fn sum_torques<D: Space>(scene: &Scene<D>, ids: &[usize], axis: &D::A, point: &D::V) -> Result<Real, SimError> {
    check_ids(scene, ids)?;
    let a = unit(axis, "axis")?;
    if !point.is_finite() {
        return Err(SimError::range("axisPt", format!("{:?}", point.to_vec()), "must be finite"));
    }
    let mut m = D::A::zero();
    for &id in ids {
        let (f, t) = force_torque(scene, id);
        m += t + D::cross(&(scene.bodies[id].state.pos - *point), &f);
    }
    Ok(m.dot(&a))
}

/// The force transmitted across the plane through `point` with normal `normal` (YADE's
/// `forcesOnPlane`): the sum, over the contacts whose branch segment (as in the Love–Weber
/// stress: body 1's mass centre, or the contact point for a boundary, to body 2's mass centre)
/// has its two ends strictly on opposite sides (`(x − p)·n > 0` on one end only), of the force
/// the contact applies to the body on the **positive** side (the side `normal` points to), by
/// the body on the negative side: normal and shear parts, elastic and viscous. For a uniform
/// stress `σ` and a plane of area `A` cut by many contacts it tends to `−σ n A` (compression
/// negative: a compressed packing pushes the positive side along `+n`). Errors name `normal`
/// (zero or not finite) or `planePt` (not finite).
pub fn forces_on_plane<D: Space>(scene: &Scene<D>, point: &D::V, normal: &D::V) -> Result<D::V, SimError> {
    let n = unit(normal, "normal")?;
    if !point.is_finite() {
        return Err(SimError::range("planePt", format!("{:?}", point.to_vec()), "must be finite"));
    }
    let mut sum = D::V::zero();
    for (i, c, l) in contacts_with_branch(scene) {
        let x2 = scene.bodies[i.id2 as usize].state.pos + scene.image_shift(i);
        let x1 = x2 - l;
        let (s1, s2) = ((x1 - *point).dot(&n) > 0.0, (x2 - *point).dot(&n) > 0.0);
        if s1 != s2 {
            let f = c.force_on_2();
            sum += if s2 { f } else { -f };
        }
    }
    Ok(sum)
}

/// Linear momentum `Σ m v` of the bodies that are not erased (YADE's `momentum`; non-dynamic
/// bodies count with their mass and prescribed velocity; a clump counts, not its members).
pub fn momentum<D: Space>(scene: &Scene<D>) -> D::V {
    let mut p = D::V::zero();
    // (clump members ride with their clump, which counts for them)
    for b in scene.bodies.iter().filter(|b| !b.erased && b.clump.is_none()) {
        p += b.state.vel * b.state.mass;
    }
    p
}

/// Angular momentum about `origin` of the bodies that are not erased (YADE's `angularMomentum`):
/// `Σ (x − o) × m v + I ω`, the spin part `I ω` in the world frame (principal moments in the
/// body's principal frame, rotated by its orientation; a scalar in 2D).
pub fn angular_momentum<D: Space>(scene: &Scene<D>, origin: &D::V) -> D::A {
    let mut l = D::A::zero();
    for b in scene.bodies.iter().filter(|b| !b.erased && b.clump.is_none()) {
        let st = &b.state;
        l += <D as Dim>::cross(&(st.pos - *origin), &(st.vel * st.mass)) + st.angular_momentum();
    }
    l
}

//! `NewtonIntegrator`: leapfrog integration of Eqs. (1a)–(1b) with the local damping of Eq. (2a).

use super::StepContext;
use crate::cell::{from3, to3, Mat3};
use crate::error::SimError;
use crate::math::{sign0, Linear, Real};
use crate::parallel;
use crate::shape::ShapeGeometry;
use crate::space::Space;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The integrator. Translation: v(t+dt/2) = v(t−dt/2) + a·dt, x += v·dt, with a = F/m + g and
/// each component damped as a ← a − α·a·sign(a·v) (Eq. 2a). Rotation of spherical bodies:
/// ω += (T/I)·dt with the same damping on the torque; aspherical bodies: [`crate::kinematics::Kinematics::aspherical_rotation`].
/// Blocked DOFs keep their velocity; non-dynamic bodies move with their prescribed velocity.
///
/// In a periodic scene the integrator also deforms the cell by its velocity gradient and, with
/// `homoDeform` > 0, integrates the fluctuating velocities about the mean field (the scheme of
/// [`crate::cell`]; the local damping acts on the fluctuation).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct NewtonIntegrator {
    /// Local damping coefficient α_d of Eq. (2a), in [0, 1).
    pub damping: Real,
    /// Gravity acceleration (2D uses the first two components).
    pub gravity: [Real; 3],
    /// Maximum squared speed of the last step (read-only).
    pub max_velocity_sq: Real,
    /// Set all velocities of dynamic bodies to zero at the next step, then clear.
    pub quiet_system_flag: bool,
    /// Accepted for SudoDEM compatibility; any mix of shapes is integrated correctly.
    pub is_superquadrics: i32,
}

impl Default for NewtonIntegrator {
    fn default() -> Self {
        NewtonIntegrator {
            damping: 0.2,
            gravity: [0.0; 3],
            max_velocity_sq: 0.0,
            quiet_system_flag: false,
            is_superquadrics: 0,
        }
    }
}

impl NewtonIntegrator {
    /// Integrator with damping and gravity.
    pub fn new(damping: Real, gravity: [Real; 3]) -> Self {
        NewtonIntegrator { damping, gravity, ..Default::default() }
    }

    /// Advance every body by one time step.
    pub fn run<D: Space>(&mut self, scene: &mut StepContext<'_, D>) -> Result<(), SimError> {
        let dt = scene.dt;
        let alpha = self.damping;
        let g = D::V::from_slice(&self.gravity[..D::N]);
        let quiet = std::mem::take(&mut self.quiet_system_flag);
        let bad = AtomicUsize::new(usize::MAX);
        // Energy tracking: the velocities before the update, to account for what the local
        // damping of Eq. (2a) dissipates (its force times the displacement of this step).
        // Periodic cell: (E = exp(L dt), L, the L the stored velocities include), when the
        // bodies follow the cell.
        let homo = scene.cell.as_deref_mut().and_then(|c| {
            c.take_next_vel_grad();
            (c.homo_deform > 0).then(|| (c.step_map(dt), c.vel_grad, c.prev_vel_grad))
        });
        let homo = homo.as_ref();
        let mean = |x: &D::V, l: &Mat3| -> D::V { from3(&(l * to3(x))) };
        // (with a deforming periodic cell: the fluctuations, which the damping acts on)
        let before: Vec<(D::V, D::A)> = if scene.energy.enabled && !quiet {
            let fluct = |b: &crate::body::Body<D>| match homo {
                Some((_, _, lprev)) if b.dynamic => b.state.vel - mean(&b.state.pos, lprev),
                _ => b.state.vel,
            };
            scene.bodies.iter().map(|b| (fluct(b), b.state.ang_vel)).collect()
        } else {
            vec![]
        };
        // The work of the deforming cell over this step, at its start (left-point sum of
        // the power: the forces, positions and cell the step starts from).
        if scene.energy.enabled && !quiet {
            if let Some(c) = scene.cell.as_deref() {
                scene.energy.vel_grad_work -= cell_work(scene.bodies, scene.interactions, c, homo.is_some()) * dt;
            }
        }
        // Clumps: the members' forces and torques about the clump's centre, summed in order.
        let gathered = crate::clump::gather_forces(scene.bodies, scene.clumps, &mut scene.forces.fb);
        let forces = &scene.forces.fb;
        // Aspherical rotation costs ~10× a sphere's update: split smaller scenes too.
        let threshold = if scene.bodies.len() < 1024 && scene.bodies.iter().any(|b| b.aspherical) { 256 } else { 1024 };
        let vmax2 = parallel::for_each_mut_max(&mut *scene.bodies, threshold, |b, body| {
            let st = &mut body.state;
            if body.clump.is_some() {
                return 0.0; // moved with its clump (below)
            }
            if !body.dynamic {
                if body.shape.deforms() {
                    return 0.0; // a membrane triangle follows its nodes (FEMdriver)
                }
                st.pos += st.vel * dt;
                st.ori = D::integrate_rotation(&st.ori, &st.ang_vel, dt);
                if !(st.pos.is_finite() && D::rot_is_finite(&st.ori)) {
                    bad.fetch_min(b, Ordering::Relaxed);
                }
                return 0.0;
            }
            if let Some((_, _, lprev)) = homo {
                st.vel -= mean(&st.pos, lprev);
            }
            if quiet {
                st.vel = D::V::zero();
                st.ang_vel = D::A::zero();
            }
            let (f, mut t) = forces[b];
            let damp = alpha > 0.0 && st.is_damped;
            for k in 0..D::N {
                if st.blocked_trans(k) {
                    continue;
                }
                let mut a = f.get(k) / st.mass + g.get(k);
                if damp {
                    a -= alpha * a * sign0(a * st.vel.get(k));
                }
                st.vel.set(k, st.vel.get(k) + a * dt);
            }
            match homo {
                Some((e, l, _)) => {
                    st.pos = from3::<D::V>(&(e * to3(&st.pos))) + st.vel * dt;
                    st.vel += mean(&st.pos, l);
                }
                None => st.pos += st.vel * dt,
            }
            let nrot = <D::A as Linear>::LEN;
            if damp {
                for k in 0..nrot {
                    let tk = t.get(k);
                    t.set(k, tk - alpha * tk * sign0(tk * st.ang_vel.get(k)));
                }
            }
            let any_blocked_rot = (0..nrot).any(|k| st.blocked_rot(k));
            if body.aspherical && !any_blocked_rot {
                let (q, w) = D::aspherical_rotation(&st.ori, &st.ang_vel, &st.inertia, &t, dt);
                st.ori = q;
                st.ang_vel = w;
            } else {
                let acc = t.cdiv(&st.inertia);
                for k in 0..nrot {
                    if !st.blocked_rot(k) {
                        st.ang_vel.set(k, st.ang_vel.get(k) + acc.get(k) * dt);
                    }
                }
                st.ori = D::integrate_rotation(&st.ori, &st.ang_vel, dt);
            }
            if !(st.pos.is_finite() && st.vel.is_finite() && st.ang_vel.is_finite() && D::rot_is_finite(&st.ori)) {
                bad.fetch_min(b, Ordering::Relaxed);
            }
            st.vel.norm2()
        });
        let b = bad.into_inner();
        if b != usize::MAX {
            return Err(SimError::NonFinite(format!(
                "body #{b} got a non-finite position or velocity at iteration {} (time step too large for the contact stiffness, or a NaN in the input?)",
                scene.iter
            )));
        }
        self.max_velocity_sq = vmax2;
        crate::clump::update_members(scene.bodies, scene.clumps);
        if let (Some(c), Some((e, _, _))) = (scene.cell.as_deref_mut(), homo) {
            c.integrate(e);
        } else if let Some(c) = scene.cell.as_deref_mut() {
            let e = c.step_map(dt);
            c.integrate(&e);
        }
        if let Some(c) = scene.cell.as_deref_mut() {
            // A sheared cell is flipped to its reduced basis (the same lattice of images) when
            // that shrinks the bodies' spans in cell coordinates: they stay small however long
            // the shear (the interactions' image shifts follow the basis).
            if let Some(m) = c.auto_flip() {
                let minv = c.apply_flip(&m)?;
                scene.interactions.remap_shifts(&minv)?;
            }
        }
        if !before.is_empty() {
            let mut e = 0.0;
            for (body, (v0, w0)) in scene.bodies.iter().zip(&before) {
                let st = &body.state;
                if !body.dynamic || !st.is_damped || body.clump.is_some() {
                    continue;
                }
                let (f, t) = scene.forces.fb[body.id];
                let v1 = match homo {
                    Some((_, l, _)) => st.vel - mean(&st.pos, l),
                    None => st.vel,
                };
                for k in 0..D::N {
                    if st.blocked_trans(k) {
                        continue;
                    }
                    let a = f.get(k) / st.mass + g.get(k);
                    let d = alpha * a * sign0(a * v0.get(k));
                    // The work of the damping force at the mean (fluctuating) velocity of the
                    // step (what the change of the kinetic energy between half steps sees).
                    e += st.mass * d * 0.5 * (v1.get(k) + v0.get(k)) * dt;
                }
                for k in 0..<D::A as Linear>::LEN {
                    if st.blocked_rot(k) {
                        continue;
                    }
                    let tk = t.get(k);
                    e += alpha * tk * sign0(tk * w0.get(k)) * 0.5 * (st.ang_vel.get(k) + w0.get(k)) * dt;
                }
            }
            scene.energy.local_damping += e;
            // The viscous contact forces of this step (stored in the contacts' physics) times the
            // relative displacement of their contact points in this step, at the mean velocity.
            // With a deforming cell the velocities before and after are both taken as
            // fluctuations (the mean field of the step removed from the stored ones) and the
            // relative velocity the mean field gives the contact is added once.
            let mut ev = 0.0;
            let vel_at =
                |b: usize, c: &D::V, v: &D::V, w: &D::A| *v + D::ang_cross(w, &(*c - scene.bodies[b].state.pos));
            let fluct_after = |b: usize| {
                let body = &scene.bodies[b];
                match homo {
                    Some((_, l, _)) if body.dynamic => body.state.vel - mean(&body.state.pos, l),
                    _ => body.state.vel,
                }
            };
            for i in &scene.interactions.list {
                let (Some(gm), Some(ph)) = (i.geom(), i.phys()) else { continue };
                let f = gm.normal * ph.normal_viscous + ph.shear_viscous;
                let (a, b) = (i.id1 as usize, i.id2 as usize);
                let c = gm.contact_point;
                let (sa, sb) = (&scene.bodies[a].state, &scene.bodies[b].state);
                // Body 2 through its periodic image: displaced by H·s.
                let (cb, vmean) = match scene.cell.as_deref() {
                    Some(cl) => (
                        c - from3::<D::V>(&cl.shift_vector(&i.cell_dist)),
                        from3::<D::V>(&mean_field_relative_velocity(
                            scene.bodies,
                            i,
                            cl,
                            &cl.prev_vel_grad,
                            homo.is_some(),
                        )),
                    ),
                    None => (c, D::V::zero()),
                };
                let va =
                    (vel_at(a, &c, &before[a].0, &before[a].1) + vel_at(a, &c, &fluct_after(a), &sa.ang_vel)) * 0.5;
                let vb =
                    (vel_at(b, &cb, &before[b].0, &before[b].1) + vel_at(b, &cb, &fluct_after(b), &sb.ang_vel)) * 0.5;
                ev -= f.dot(&(vb - va + vmean)) * dt;
            }
            scene.energy.viscous += ev;
        }
        crate::clump::release_forces::<D>(scene.clumps, &gathered, &mut scene.forces.fb);
        Ok(())
    }
}

/// The relative velocity the cell's mean field gives body 2 (through its image) with respect
/// to body 1 of an interaction: L·(d₂x₂ + H s − d₁x₁), dᵢ = 1 for a body that follows the cell
/// (`homo`, dynamic), 0 for one that does not (walls, fixed bodies, `homoDeform` = 0: only the
/// images move with the cell).
fn mean_field_relative_velocity<D: Space>(
    bodies: &[crate::body::Body<D>],
    i: &crate::interaction::Interaction<D>,
    cell: &crate::cell::Cell,
    l_grad: &Mat3,
    homo: bool,
) -> crate::math::Vec3 {
    let mut rel = if i.cell_dist != [0; 3] { cell.shift_vector(&i.cell_dist) } else { crate::math::Vec3::zeros() };
    if homo {
        // (a clump member follows the cell with its clump's centre)
        let follows = |b: &crate::body::Body<D>| match b.clump {
            Some(k) => bodies[k as usize].dynamic.then(|| to3(&bodies[k as usize].state.pos)),
            None => b.dynamic.then(|| to3(&b.state.pos)),
        };
        let (b1, b2) = (&bodies[i.id1 as usize], &bodies[i.id2 as usize]);
        if let Some(x) = follows(b2) {
            rel += x;
        }
        if let Some(x) = follows(b1) {
            rel -= x;
        }
    }
    l_grad * rel
}

/// The power the deforming periodic cell puts into the packing: the contact forces on body 2
/// times the relative velocity the cell's mean field imposes on their contact
/// ([`mean_field_relative_velocity`]), −Σ_c f₂·L(x₂ + H s − x₁) = V σ:L for bodies that all
/// follow the cell. Zero for a still cell.
fn cell_work<D: Space>(
    bodies: &[crate::body::Body<D>],
    interactions: &crate::interaction::Interactions<D>,
    cell: &crate::cell::Cell,
    homo: bool,
) -> Real {
    let l_grad = cell.vel_grad;
    if l_grad.iter().all(|x| *x == 0.0) {
        return 0.0;
    }
    let mut p = 0.0;
    for i in interactions.list.iter() {
        let Some(c) = i.contact.as_deref() else { continue };
        p -= to3(&c.force_on_2()).dot(&mean_field_relative_velocity(bodies, i, cell, &l_grad, homo));
    }
    p
}

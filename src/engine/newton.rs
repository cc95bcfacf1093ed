//! `NewtonIntegrator`: leapfrog integration of Eqs. (1a)–(1b) with the local damping of Eq. (2a).

use crate::error::SimError;
use crate::math::{sign0, Dim, Linear, Real};
use crate::parallel;
use crate::scene::Scene;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The integrator. Translation: v(t+dt/2) = v(t−dt/2) + a·dt, x += v·dt, with a = F/m + g and
/// each component damped as a ← a − α·a·sign(a·v) (Eq. 2a). Rotation of spherical bodies:
/// ω += (T/I)·dt with the same damping on the torque; aspherical bodies: [`Dim::aspherical_rotation`].
/// Blocked DOFs keep their velocity; non-dynamic bodies move with their prescribed velocity.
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
    pub fn run<D: Dim>(&mut self, scene: &mut Scene<D>) -> Result<(), SimError> {
        let dt = scene.dt;
        let alpha = self.damping;
        let g = D::V::from_slice(&self.gravity[..D::N]);
        let quiet = std::mem::take(&mut self.quiet_system_flag);
        let bad = AtomicUsize::new(usize::MAX);
        let forces = &scene.forces.fb;
        // Aspherical rotation costs ~10× a sphere's update: split smaller scenes too.
        let threshold = if scene.bodies.len() < 1024 && scene.bodies.iter().any(|b| b.aspherical) { 256 } else { 1024 };
        let vmax2 = parallel::for_each_mut_max(&mut scene.bodies, threshold, |b, body| {
            let st = &mut body.state;
            if !body.dynamic {
                st.pos += st.vel * dt;
                st.ori = D::integrate_rotation(&st.ori, &st.ang_vel, dt);
                if !(st.pos.is_finite() && D::rot_is_finite(&st.ori)) {
                    bad.fetch_min(b, Ordering::Relaxed);
                }
                return 0.0;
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
            st.pos += st.vel * dt;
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
        Ok(())
    }
}

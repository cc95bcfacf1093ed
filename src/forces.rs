//! Force accumulation: per-body forces and torques, the contact forces of a step, and the
//! energy dissipated (what the engines write and the scene keeps).

use crate::body::Body;
use crate::interaction::Interactions;
use crate::math::{Linear, Real};
use crate::space::Space;
use serde::{Deserialize, Serialize};

/// Per-body force and torque accumulators (SudoDEM's `O.forces`).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Forces<D: Space> {
    /// Force and torque of the current step, per body.
    pub fb: Vec<(D::V, D::A)>,
    /// Permanent force and torque, per body (re-applied by `ForceResetter` every step).
    pub perm: Vec<(D::V, D::A)>,
    any_perm: bool,
    /// The interaction loop's buffers, reused from step to step: on several threads, the forces
    /// of the real contacts as consecutive parts (one per fixed chunk of the interaction list;
    /// its force assembly reads them in order). Empty after a one-thread step.
    #[serde(skip)]
    pub records: Vec<Vec<ContactForce<D>>>,
    /// The interaction loop's packed per-body state of the step.
    #[serde(skip)]
    pub hot: Vec<crate::engine::HotBody<D>>,
}

/// Force and torques a contact applies to its two bodies.
#[derive(Clone, Copy, Debug)]
pub struct ContactForce<D: Space> {
    /// Body 1 (gets −force).
    pub id1: u32,
    /// Body 2 (gets +force).
    pub id2: u32,
    /// Force on body 2.
    pub force: D::V,
    /// Torque on body 1.
    pub torque1: D::A,
    /// Torque on body 2.
    pub torque2: D::A,
    /// Energy dissipated by Coulomb sliding in this step (for [`EnergyTracker`]).
    pub friction_dissipation: Real,
}

/// Energies of `O.trackEnergy` / `O.energy` that are not functions of the state: what friction
/// (Coulomb sliding), viscous damping and local (non-viscous) damping dissipated since tracking
/// started. The state functions (kinetic, gravitational, elastic) are computed on demand.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct EnergyTracker {
    /// Accumulate the dissipations (set by `O.trackEnergy`).
    pub enabled: bool,
    /// Energy dissipated by Coulomb sliding (`plastDissip`).
    pub friction: Real,
    /// Energy dissipated by the viscous contact forces (`viscDamp`).
    pub viscous: Real,
    /// Energy dissipated by the local damping of the integrator (`nonviscDamp`).
    pub local_damping: Real,
    /// Minus the work the deforming periodic cell did on the packing (`velGradWork`, YADE's
    /// name and sign: the total of the energies stays constant).
    pub vel_grad_work: Real,
    /// Minus the work of the membranes' surface loads on the nodes (`surfLoadWork`, same sign
    /// convention).
    #[serde(default)]
    pub surface_load_work: Real,
}

impl<D: Space> Default for Forces<D> {
    fn default() -> Self {
        Forces { fb: vec![], perm: vec![], any_perm: false, records: vec![], hot: vec![] }
    }
}

impl<D: Space> Forces<D> {
    /// Make room for `n` bodies.
    pub fn resize(&mut self, n: usize) {
        self.fb.resize(n, (D::V::zero(), D::A::zero()));
        self.perm.resize(n, (D::V::zero(), D::A::zero()));
    }
    /// Zero the forces, then add the permanent ones.
    pub fn reset(&mut self) {
        if self.any_perm {
            self.fb.copy_from_slice(&self.perm);
        } else {
            self.fb.fill((D::V::zero(), D::A::zero()));
        }
    }
    /// Add a force to body `id` (this step, or every step if `permanent`).
    pub fn add_force(&mut self, id: usize, f: D::V, permanent: bool) {
        if permanent {
            self.perm[id].0 += f;
            self.any_perm = true;
        } else {
            self.fb[id].0 += f;
        }
    }
    /// Add a torque to body `id`.
    pub fn add_torque(&mut self, id: usize, t: D::A, permanent: bool) {
        if permanent {
            self.perm[id].1 += t;
            self.any_perm = true;
        } else {
            self.fb[id].1 += t;
        }
    }
}

impl<D: Space> Forces<D> {
    /// Unbalanced force: the mean resultant force on the dynamic bodies of `bodies` (contacts,
    /// applied forces and gravity `g`) over the mean force of the real contacts of
    /// `interactions` (as the last step applied them). NaN when there is no contact.
    pub fn unbalanced(&self, bodies: &[Body<D>], interactions: &Interactions<D>, g: &D::V) -> Real {
        use crate::shape::ShapeSet;
        let mut sum_f = 0.0;
        let mut nb = 0usize;
        for b in bodies.iter().filter(|b| b.dynamic && !b.erased && b.clump.is_none()) {
            let own = |id: usize| self.fb.get(id).map(|x| x.0).unwrap_or(D::V::zero());
            // a clump: its own entry (forces applied to it) and its members' forces
            let f = match b.shape.as_clump() {
                Some(c) => c.members.iter().fold(own(b.id), |a, &m| a + own(m as usize)),
                None => own(b.id),
            } + *g * b.state.mass;
            sum_f += f.norm();
            nb += 1;
        }
        let mut sum_c = 0.0;
        let mut nc = 0usize;
        for c in interactions.list.iter().filter_map(|i| i.contact.as_deref()) {
            sum_c += c.force_on_2().norm();
            nc += 1;
        }
        if nb == 0 || nc == 0 || sum_c == 0.0 {
            return Real::NAN;
        }
        (sum_f / nb as Real) / (sum_c / nc as Real)
    }
}

//! `PeriTriaxController`: stress or strain control of a periodic cell along its axes (YADE's and
//! SudoDEM2D's engine of that name; our own servo, described here).
//!
//! Each step (in a periodic scene) the controller measures the Love–Weber stress of the cell,
//! `σ = −(1/V) Σ_c f ⊗ l` (Eq. 38; `f` the force on body 2, `l` the branch vector to body 2's
//! periodic image; **compression negative**, as the goals of YADE's and SudoDEM's scripts), with
//! `V` the cell's volume — in 2D its area times `z_dim`, the thickness the disks' masses were
//! given with. Along each axis k (the first `D::N`):
//! - **stress-controlled** (bit k of `stressMask` set): the strain increment that would bring
//!   σ_kk to `goal[k]` if the packing deformed affinely, Δε = (goal − σ_kk)/K_k with the affine
//!   stiffness K_k = (1/V) Σ_c k_n n_k² l_k², is applied at the rate
//!   (1 − `growDamping`)·Δε/Δt, capped at `maxStrainRate[k]` (the cap alone while no contact
//!   carries load along k). The strain the cell already went through since the forces were
//!   computed (when the integrator runs between the interaction loop and this engine, as in
//!   SudoDEM's scripts) is subtracted from Δε: without it the two-step delay makes the servo
//!   oscillate. The packing's true stiffness is below the affine one, so the stress approaches its
//!   goal from one side.
//! - **strain-controlled**: the cell is deformed at up to `maxStrainRate[k]` towards the true strain
//!   `goal[k]` = ln F_kk (F = `O.cell.trsf`), reaching it exactly.
//!
//! The rates are the diagonal of `O.cell.velGrad` (off-diagonal terms are left as they are). The
//! state is reached when every stress-controlled axis is within `relStressTol`·|goal| of its goal
//! (`absStressTol` for a zero goal), every strain-controlled axis at its goal, and the unbalanced
//! force below `maxUnbalanced`; the controller then asks for its `doneHook` (run by the Python
//! driver once each time the state is reached). `dynCell` is accepted: the rate always comes from
//! the stiffness as above. `externalWork` accumulates V·σ : L·Δt, the work the cell does on the
//! packing (positive when compressing a compressed packing).

use super::StepContext;
use crate::cell::{from3, Mat3};
use crate::error::SimError;
use crate::math::{Linear, Real};
use crate::shape::ShapeGeometry;
use crate::space::Space;
use serde::{Deserialize, Serialize};

/// The controller (SudoDEM's attribute names in the Python class).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PeriTriaxController {
    /// `dynCell` (accepted; see the module docs).
    pub dyn_cell: bool,
    /// `goal`: stress \[Pa\] (compression negative) or true strain per axis.
    pub goal: [Real; 3],
    /// `stressMask`: bit k set = axis k is stress-controlled.
    pub stress_mask: u32,
    /// `maxStrainRate` \[1/s\] per axis.
    pub max_strain_rate: [Real; 3],
    /// `maxUnbalanced`: largest unbalanced force of the reached state.
    pub max_unbalanced: Real,
    /// `absStressTol` \[Pa\]: tolerance of a zero stress goal.
    pub abs_stress_tol: Real,
    /// `relStressTol`: tolerance of a stress goal relative to it.
    pub rel_stress_tol: Real,
    /// `growDamping`: the fraction of the stiffness-based correction withheld each step, in [0, 1).
    pub grow_damping: Real,
    /// `globUpdate`: the stiffness and the unbalanced force are recomputed every this many steps.
    pub glob_update: u64,
    /// `doneHook`: Python code run when the state is reached.
    pub done_hook: String,
    /// `z_dim`: 2D thickness of the cell for the stress (volume = area × z_dim).
    pub z_dim: Real,
    /// `stressTensor`: the last measured stress (read-only).
    pub stress_tensor: [[Real; 3]; 3],
    /// `stress`: its diagonal (read-only).
    pub stress: [Real; 3],
    /// `strain`: ln F_kk (read-only).
    pub strain: [Real; 3],
    /// `strainRate`: the last diagonal of `velGrad` set (read-only).
    pub strain_rate: [Real; 3],
    /// `stiff`: the affine stiffness K_k × V per axis \[N/m · m\] (read-only).
    pub stiff: [Real; 3],
    /// `currUnbalanced` (read-only; NaN before the first evaluation).
    pub curr_unbalanced: Real,
    /// `externalWork` \[J\] (read-only).
    pub external_work: Real,
    /// Whether the reached state was already reported (the hook runs once per reaching).
    pub reached: bool,
    steps: u64,
}

impl Default for PeriTriaxController {
    fn default() -> Self {
        PeriTriaxController {
            dyn_cell: false,
            goal: [0.0; 3],
            stress_mask: 0,
            max_strain_rate: [1.0; 3],
            max_unbalanced: 1e-4,
            abs_stress_tol: 1e3,
            rel_stress_tol: 3e-5,
            grow_damping: 0.25,
            glob_update: 5,
            done_hook: String::new(),
            z_dim: 1.0,
            stress_tensor: [[0.0; 3]; 3],
            stress: [0.0; 3],
            strain: [0.0; 3],
            strain_rate: [0.0; 3],
            stiff: [0.0; 3],
            curr_unbalanced: Real::NAN,
            external_work: 0.0,
            reached: false,
            steps: 0,
        }
    }
}

/// The Love–Weber stress of a periodic cell of `volume` (compression negative; branch vectors to
/// the periodic images) and the affine stiffness (1/V) Σ_c k_n n_k² l_k² per axis.
#[allow(clippy::needless_range_loop)]
pub fn cell_stress<D: Space>(
    bodies: &[crate::body::Body<D>],
    interactions: &crate::interaction::Interactions<D>,
    cell: &crate::cell::Cell,
    volume: Real,
) -> ([[Real; 3]; 3], [Real; 3]) {
    let n = D::N;
    let mut s = [[0.0; 3]; 3];
    let mut k_aff = [0.0; 3];
    for i in interactions.list.iter() {
        let Some(c) = i.contact.as_deref() else { continue };
        let (b1, b2) = (&bodies[i.id1 as usize], &bodies[i.id2 as usize]);
        let shift: D::V = if i.cell_dist != [0; 3] { from3(&cell.shift_vector(&i.cell_dist)) } else { D::V::zero() };
        let centre = |b: &crate::body::Body<D>| b.clump.map_or(b.state.pos, |k| bodies[k as usize].state.pos);
        let from = if b1.shape.kind().is_boundary() { c.geom.contact_point } else { centre(b1) };
        let l = centre(b2) + shift - from;
        let f = c.force_on_2();
        for a in 0..n {
            for b in 0..n {
                s[a][b] -= f.get(a) * l.get(b) / volume;
            }
            let nk = c.geom.normal.get(a);
            k_aff[a] += c.phys.kn * nk * nk * l.get(a) * l.get(a) / volume;
        }
    }
    (s, k_aff)
}

/// `PeriIsoCompressor` (YADE's): isotropic compression of the periodic cell through a list of
/// stresses (compression negative), the next one once the current one holds within `relStressTol`
/// with the unbalanced force below `maxUnbalanced`; `doneHook` after the last, when the cell stops
/// (the diagonal of `velGrad` is zeroed). The servo of
/// [`PeriTriaxController`] with every axis stress-controlled: with `keepProportions` one strain
/// rate for all axes, from the mean stress and the mean stiffness (the cell keeps its shape; the
/// goal is then reached when the mean stress is within the tolerance); without, each axis by
/// itself. The strain per step is capped at `maxStrainRate`·Δt.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PeriIsoCompressor {
    /// `stresses`: the successive goals \[Pa\] (compression negative).
    pub stresses: Vec<Real>,
    /// `state`: index of the current goal (= `stresses.len()` when done).
    pub state: usize,
    /// `keepProportions`: one rate for all axes.
    pub keep_proportions: bool,
    /// `sigma`: the mean stress (read-only).
    pub sigma: Real,
    /// The servo (its goal, tolerances, damping, `maxUnbalanced`, `doneHook`, `z_dim`, rates).
    pub servo: PeriTriaxController,
}

impl Default for PeriIsoCompressor {
    fn default() -> Self {
        let servo = PeriTriaxController {
            stress_mask: 7,
            rel_stress_tol: 1e-3,
            max_strain_rate: [0.5; 3],
            ..Default::default()
        };
        PeriIsoCompressor { stresses: vec![], state: 0, keep_proportions: true, sigma: 0.0, servo }
    }
}

impl PeriIsoCompressor {
    /// One step.
    pub fn run<D: Space>(&mut self, ctx: &mut StepContext<'_, D>) -> Result<(), SimError> {
        if self.state >= self.stresses.len() {
            return Ok(());
        }
        let goal = self.stresses[self.state];
        let n = D::N;
        self.servo.stress_mask = (1 << n) - 1;
        self.servo.goal = [goal; 3];
        let hook = std::mem::take(&mut self.servo.done_hook);
        let last = self.state + 1 == self.stresses.len();
        if last {
            self.servo.done_hook = hook.clone();
        }
        let was_reached = self.servo.reached;
        let r = self.servo.run_with(ctx, self.keep_proportions);
        if !last {
            self.servo.done_hook = hook;
        }
        r?;
        self.sigma = self.servo.stress[..n].iter().sum::<Real>() / n as Real;
        if self.servo.reached && !was_reached {
            self.state += 1;
            self.servo.reached = false;
            if !last {
                ctx.requests.hook = false;
            } else if let Some(cell) = ctx.cell.as_deref_mut() {
                // Done: the cell stops (its diagonal rates are zeroed).
                let mut l = cell.vel_grad;
                for k in 0..n {
                    l[(k, k)] = 0.0;
                }
                cell.set_vel_grad(l)?;
                self.servo.strain_rate = [0.0; 3];
            }
        }
        Ok(())
    }
}

impl PeriTriaxController {
    /// Is axis k stress-controlled?
    pub fn stress_controlled(&self, k: usize) -> bool {
        self.stress_mask & (1 << k) != 0
    }

    /// The tolerance of the stress goal of axis k.
    fn tolerance(&self, k: usize) -> Real {
        if self.goal[k] != 0.0 {
            self.rel_stress_tol * self.goal[k].abs()
        } else {
            self.abs_stress_tol
        }
    }

    /// One step (module docs). Errors without a periodic cell.
    pub fn run<D: Space>(&mut self, ctx: &mut StepContext<'_, D>) -> Result<(), SimError> {
        self.run_with(ctx, false)
    }

    /// One step; with `isotropic` every stress-controlled axis gets the rate of the mean stress
    /// and the mean stiffness.
    #[allow(clippy::needless_range_loop)] // tensor components by index
    pub fn run_with<D: Space>(&mut self, ctx: &mut StepContext<'_, D>, isotropic: bool) -> Result<(), SimError> {
        let dt = ctx.dt;
        let n = D::N;
        let Some(cell) = ctx.cell.as_deref_mut() else {
            return Err(SimError::Invalid(
                "PeriTriaxController needs a periodic scene: set O.periodic = True and O.cell.setBox(...) first".into(),
            ));
        };
        let volume = cell.volume() * if n == 2 { self.z_dim } else { 1.0 };
        if !(volume.is_finite() && volume > 0.0) {
            return Err(SimError::range("the cell's volume", volume, "must be > 0"));
        }
        let (s, k_aff) = cell_stress(ctx.bodies, ctx.interactions, cell, volume);
        self.stress_tensor = s;
        for k in 0..n {
            self.stress[k] = s[k][k];
            self.strain[k] = cell.trsf[(k, k)].ln();
        }
        if self.steps % self.glob_update.max(1) == 0 || self.curr_unbalanced.is_nan() {
            self.curr_unbalanced = ctx.forces.unbalanced(ctx.bodies, ctx.interactions, &ctx.gravity);
            for k in 0..n {
                self.stiff[k] = k_aff[k] * volume;
            }
        }
        self.steps += 1;
        // The reached state (before this step's correction).
        let mut ok = self.curr_unbalanced.is_finite() && self.curr_unbalanced <= self.max_unbalanced;
        let (mut s, mut k_aff) = (s, k_aff);
        let unseen_of = |k: usize| (cell.h[(k, k)] / cell.h_at_forces[(k, k)]).ln();
        let mut unseen = [unseen_of(0), unseen_of(1), unseen_of(2)];
        if isotropic {
            // One rate for all axes: the mean stress, stiffness and unseen strain on every axis.
            let sm = (0..n).map(|k| s[k][k]).sum::<Real>() / n as Real;
            let km = k_aff[..n].iter().sum::<Real>() / n as Real;
            let um = unseen[..n].iter().sum::<Real>() / n as Real;
            // (the reached state is judged on the mean stress: the cell keeps its proportions,
            // so the axes cannot each be at the goal in an anisotropic packing)
            for k in 0..n {
                s[k][k] = sm;
                k_aff[k] = km;
                unseen[k] = um;
            }
        }
        for k in 0..n {
            let max_rate = self.max_strain_rate[k].abs();
            let rate = if self.stress_controlled(k) {
                let err = self.goal[k] - s[k][k];
                ok &= err.abs() <= self.tolerance(k);
                if k_aff[k] > 0.0 {
                    // The strain the cell went through since the forces were computed (the
                    // integrator ran in between when it comes before this engine) is already on
                    // its way: its affine stress is subtracted from the correction.
                    (1.0 - self.grow_damping) * (err - k_aff[k] * unseen[k]) / (k_aff[k] * dt)
                } else {
                    err.signum() * max_rate
                }
            } else {
                let err = self.goal[k] - self.strain[k];
                ok &= err.abs() <= 1e-12_f64.max(1e-9 * self.goal[k].abs());
                err / dt
            };
            let rate = rate.clamp(-max_rate, max_rate);
            self.strain_rate[k] = rate;
        }
        let mut l: Mat3 = cell.vel_grad;
        for k in 0..n {
            l[(k, k)] = self.strain_rate[k];
        }
        cell.set_vel_grad(l)?;
        let mut power = 0.0;
        for a in 0..n {
            for b in 0..n {
                power += s[a][b] * l[(a, b)];
            }
        }
        self.external_work += volume * power * dt;
        if ok && !self.reached {
            self.reached = true;
            if !self.done_hook.is_empty() {
                ctx.requests.hook = true;
            }
        } else if !ok {
            self.reached = false;
        }
        Ok(())
    }
}

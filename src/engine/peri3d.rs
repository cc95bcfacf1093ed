//! `Peri3dController`: independent control of all six components of the stress or strain of a
//! 3D periodic cell along prescribed paths (YADE's engine of that name; our own predictor,
//! described here).
//!
//! **Components** are in Voigt order (xx, yy, zz, yz, zx, xy); shear strains are engineering
//! strains γ = 2ε. Stress is the cell's Love–Weber stress (Eq. 38, **compression negative**, as
//! [`super::PeriTriaxController`]). `strain` is the integral of the strain rates the controller
//! set, ε = ∫ D dt with D the (spin-free) rate of deformation (the logarithmic strain for coaxial
//! paths); the cell's `velGrad` is the symmetric tensor of those rates.
//!
//! **Paths.** Bit I of `stressMask` set: component I is a stress, else a strain. Its value at
//! progress p = (steps done)/`nSteps` follows the piecewise-linear function `xxPath` … `xyPath`:
//! couples (t, v) whose last couple is the end state, the others relative to it — the value at
//! t_k/t_last·`nSteps` steps is v_k/v_last·`goal[I]` (YADE's convention); the path starts at
//! (0, 0) unless its first couple has t = 0 (e.g. `((0, 1), (1, 1))` holds the goal from the
//! start). The default `((1, 1))` ramps linearly from 0 to the goal.
//!
//! **Predictor** (each step). The strain-controlled components get the rate that brings them to
//! their ideal value at the end of the step. For the stress-controlled ones the mixed problem
//! C_SS Δε_S = Δσ_S − C_SE Δε_E is solved with C the affine stiffness of the contacts,
//! C_ijkl = (1/V) Σ_c l_j l_l K_ik, K = k_n n⊗n + k_s (1 − n⊗n) (symmetrized; l the branch vector
//! to the periodic image), Δσ_S the distance of the stress to its ideal value, less the affine
//! stress of the strain the cell went through since the forces were computed; a fraction `mod`
//! of the correction is withheld (damping). A stress component no contact stiffens yet (zero
//! affine diagonal: a loose packing, contacts opened) uses the isotropic elastic stiffness of
//! `youngEstimation`, `poissonEstimation` instead, its step capped at `maxStrainRate`·Δt — with
//! YADE's default `youngEstimation` = 1e20 such a component hardly moves: give an estimate of the
//! packing's modulus when starting from a loose state. The packing is softer than affine, so the
//! stress approaches its ideal value from one side. All rates are scaled down together when one
//! exceeds `maxStrainRate`.
//!
//! **End.** When the path is done (p ≥ 1) or a strain component exceeds `maxStrain`, the cell
//! stops (`velGrad` zeroed) and the `doneHook` runs; without a hook the engine is set dead
//! (YADE's behaviour).

use super::peri_triax::cell_stress;
use super::StepContext;
use crate::cell::to3;
use crate::cell::Mat3;
use crate::error::SimError;
use crate::math::{Real, Vec3};
use crate::space::Space;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Voigt index → tensor indices (xx, yy, zz, yz, zx, xy).
pub const VOIGT: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (1, 2), (2, 0), (0, 1)];

/// A 6-vector in Voigt order.
pub type Voigt6 = [Real; 6];

/// The controller (YADE's attribute names in the Python class).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Peri3dController {
    /// `goal`: end values (stress \[Pa\] or strain) per Voigt component.
    pub goal: Voigt6,
    /// `stressMask`: bit I set = component I is a stress.
    pub stress_mask: u32,
    /// `nSteps`: steps to the end of the paths.
    pub n_steps: u64,
    /// `mod`: fraction of the stress correction withheld each step, in [0, 1).
    pub modifier: Real,
    /// `maxStrainRate` \[1/s\]: cap of every component's rate.
    pub max_strain_rate: Real,
    /// `maxStrain`: the run ends when a strain component exceeds it.
    pub max_strain: Real,
    /// `youngEstimation` \[Pa\]: the stiffness used before contacts carry load.
    pub young_estimation: Real,
    /// `poissonEstimation`.
    pub poisson_estimation: Real,
    /// `xxPath` … `xyPath`: couples (t, v) (module docs).
    pub paths: [Vec<(Real, Real)>; 6],
    /// `doneHook`: Python code run at the end.
    pub done_hook: String,
    /// `stress` (read-only).
    pub stress: Voigt6,
    /// `strain` (read-only).
    pub strain: Voigt6,
    /// `strainRate` (read-only).
    pub strain_rate: Voigt6,
    /// `stressRate` (read-only): the stress change of the last step over Δt.
    pub stress_rate: Voigt6,
    /// `stressIdeal` (read-only): the values the paths prescribe for the end of this step.
    pub stress_ideal: Voigt6,
    /// `progress` (read-only): steps done / `nSteps`.
    pub progress: Real,
    /// Steps done.
    pub steps: u64,
    /// The end was reached (the engine no longer acts).
    pub done: bool,
}

impl Default for Peri3dController {
    fn default() -> Self {
        Peri3dController {
            goal: [0.0; 6],
            stress_mask: 0,
            n_steps: 1000,
            modifier: 0.1,
            max_strain_rate: 1e3,
            max_strain: 1e6,
            young_estimation: 1e20,
            poisson_estimation: 0.25,
            paths: Default::default(),
            done_hook: String::new(),
            stress: [0.0; 6],
            strain: [0.0; 6],
            strain_rate: [0.0; 6],
            stress_rate: [0.0; 6],
            stress_ideal: [0.0; 6],
            progress: 0.0,
            steps: 0,
            done: false,
        }
    }
}

/// The value at progress `p` of a path with end value `goal` (module docs).
pub fn path_value(path: &[(Real, Real)], goal: Real, p: Real) -> Real {
    let Some(&(t_end, v_end)) = path.last() else { return goal * p.min(1.0) };
    if t_end <= 0.0 || v_end == 0.0 {
        return goal;
    }
    let mut prev = (0.0, 0.0);
    let mut pts = path.iter().map(|&(t, v)| (t / t_end, v / v_end * goal)).peekable();
    if let Some(&(t0, v0)) = pts.peek() {
        if t0 <= 0.0 {
            prev = (0.0, v0);
        }
    }
    for (t, v) in pts {
        if p <= t {
            if t <= prev.0 {
                return v;
            }
            return prev.1 + (v - prev.1) * (p - prev.0) / (t - prev.0);
        }
        prev = (t, v);
    }
    goal
}

/// The affine stiffness of the contacts in Voigt form (engineering shear strains), with the
/// strain columns of shear components for γ (module docs).
#[allow(clippy::needless_range_loop)]
pub fn affine_stiffness<D: Space>(
    bodies: &[crate::body::Body<D>],
    interactions: &crate::interaction::Interactions<D>,
    cell: &crate::cell::Cell,
    volume: Real,
) -> [[Real; 6]; 6] {
    use crate::shape::ShapeGeometry;
    let mut c4 = [[[[0.0; 3]; 3]; 3]; 3];
    for i in interactions.list.iter() {
        let Some(c) = i.contact.as_deref() else { continue };
        let (b1, b2) = (&bodies[i.id1 as usize], &bodies[i.id2 as usize]);
        let centre = |b: &crate::body::Body<D>| b.clump.map_or(b.state.pos, |k| bodies[k as usize].state.pos);
        let image =
            to3(&centre(b2)) + if i.cell_dist != [0; 3] { cell.shift_vector(&i.cell_dist) } else { Vec3::zeros() };
        let from = if b1.shape.kind().is_boundary() { c.geom.contact_point } else { centre(b1) };
        let l = image - to3(&from);
        let n = to3(&c.geom.normal);
        let (kn, ks) = (c.phys.kn, c.phys.ks);
        for a in 0..3 {
            for k in 0..3 {
                let kak = ks * if a == k { 1.0 } else { 0.0 } + (kn - ks) * n[a] * n[k];
                if kak == 0.0 {
                    continue;
                }
                for b in 0..3 {
                    for m in 0..3 {
                        c4[a][b][k][m] += kak * l[b] * l[m] / volume;
                    }
                }
            }
        }
    }
    let mut c = [[0.0; 6]; 6];
    for (ii, &(a, b)) in VOIGT.iter().enumerate() {
        for (jj, &(k, m)) in VOIGT.iter().enumerate() {
            // Symmetrized in (a, b) and (k, m). A shear column acts on γ = 2ε_km: the terms
            // (k, m) and (m, k) of Σ C_abkm ε_km add to 2·s·γ/2 = s·γ.
            let s = 0.25 * (c4[a][b][k][m] + c4[b][a][k][m] + c4[a][b][m][k] + c4[b][a][m][k]);
            c[ii][jj] = s;
        }
    }
    c
}

/// The isotropic elastic stiffness (Voigt, engineering shear strains) of Young's modulus `e` and
/// Poisson's ratio `nu`.
#[allow(clippy::needless_range_loop)]
pub fn isotropic_stiffness(e: Real, nu: Real) -> [[Real; 6]; 6] {
    let lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
    let g = e / (2.0 * (1.0 + nu));
    let mut c = [[0.0; 6]; 6];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = lambda + if i == j { 2.0 * g } else { 0.0 };
        }
        c[i + 3][i + 3] = g;
    }
    c
}

impl Peri3dController {
    /// Is Voigt component I a stress?
    pub fn stress_controlled(&self, i: usize) -> bool {
        self.stress_mask & (1 << i) != 0
    }

    /// The values the paths prescribe at progress `p`.
    pub fn ideal(&self, p: Real) -> Voigt6 {
        std::array::from_fn(|i| path_value(&self.paths[i], self.goal[i], p))
    }

    /// One step (module docs). Errors without a 3D periodic cell.
    #[allow(clippy::needless_range_loop)]
    pub fn run<D: Space>(&mut self, ctx: &mut StepContext<'_, D>) -> Result<(), SimError> {
        if self.done {
            return Ok(());
        }
        let dt = ctx.dt;
        let Some(cell) = ctx.cell.as_deref_mut() else {
            return Err(SimError::Invalid(
                "Peri3dController needs a periodic scene: set O.periodic = True and O.cell.setBox(...) first".into(),
            ));
        };
        if D::N != 3 {
            return Err(SimError::Invalid(
                "Peri3dController is 3D only; in 2D use PeriTriaxController (axes) or O.cell.velGrad".into(),
            ));
        }
        if self.n_steps == 0 {
            return Err(SimError::range("Peri3dController.nSteps", 0, "must be >= 1"));
        }
        let volume = cell.volume();
        let (s, _) = cell_stress(ctx.bodies, ctx.interactions, cell, volume);
        let stress: Voigt6 = std::array::from_fn(|i| {
            let (a, b) = VOIGT[i];
            0.5 * (s[a][b] + s[b][a])
        });
        if self.steps > 0 {
            self.stress_rate = std::array::from_fn(|i| (stress[i] - self.stress[i]) / dt);
        }
        self.stress = stress;
        self.progress = self.steps as Real / self.n_steps as Real;
        if self.progress >= 1.0 || self.strain.iter().any(|e| e.abs() > self.max_strain) {
            return self.finish(ctx.requests, cell);
        }
        let target = self.ideal((self.steps + 1) as Real / self.n_steps as Real);
        self.stress_ideal = target;
        let affine = affine_stiffness(ctx.bodies, ctx.interactions, cell, volume);
        let (stress_idx, strain_idx): (Vec<usize>, Vec<usize>) = (0..6).partition(|&i| self.stress_controlled(i));
        let mut de = [0.0; 6];
        for &i in &strain_idx {
            de[i] = target[i] - self.strain[i];
        }
        if !stress_idx.is_empty() {
            // The strain the cell went through since the forces were computed (Voigt).
            let g = cell.h * cell.h_at_forces.try_inverse().unwrap_or_else(Mat3::identity) - Mat3::identity();
            let unseen: Voigt6 = std::array::from_fn(|i| {
                let (a, b) = VOIGT[i];
                if a == b {
                    g[(a, a)]
                } else {
                    g[(a, b)] + g[(b, a)]
                }
            });
            // Components no contact stiffens (the affine diagonal is zero): the isotropic
            // estimate, uncoupled, capped at maxStrainRate.
            let max_diag = stress_idx.iter().fold(0.0_f64, |m, &i| m.max(affine[i][i]));
            let (loaded, unloaded): (Vec<usize>, Vec<usize>) =
                stress_idx.iter().partition(|&&i| max_diag > 0.0 && affine[i][i] > 1e-9 * max_diag);
            let iso = isotropic_stiffness(self.young_estimation, self.poisson_estimation);
            let cap = self.max_strain_rate * dt;
            for &i in &unloaded {
                de[i] = ((target[i] - stress[i]) / iso[i][i]).clamp(-cap, cap);
            }
            if !loaded.is_empty() {
                let is_loaded = |j: usize| loaded.contains(&j);
                let n = loaded.len();
                let css = DMatrix::from_fn(n, n, |r, q| affine[loaded[r]][loaded[q]]);
                let rhs = DVector::from_fn(n, |r, _| {
                    let i = loaded[r];
                    let mut x = target[i] - stress[i];
                    for j in 0..6 {
                        x -= affine[i][j] * (unseen[j] + if is_loaded(j) { 0.0 } else { de[j] });
                    }
                    x
                });
                let sol = css
                    .clone()
                    .lu()
                    .solve(&rhs)
                    .filter(|x| x.iter().all(|v| v.is_finite()))
                    // a rank-deficient block (e.g. contacts along one plane only): each
                    // component by its own stiffness
                    .unwrap_or_else(|| DVector::from_fn(n, |r, _| rhs[r] / css[(r, r)]));
                for (r, &i) in loaded.iter().enumerate() {
                    de[i] = (1.0 - self.modifier) * sol[r];
                }
            }
        }
        let mut rate: Voigt6 = std::array::from_fn(|i| de[i] / dt);
        let max = rate.iter().fold(0.0_f64, |m, r| m.max(r.abs()));
        if max > self.max_strain_rate {
            let f = self.max_strain_rate / max;
            rate.iter_mut().for_each(|r| *r *= f);
        }
        let mut l = Mat3::zeros();
        for (i, &(a, b)) in VOIGT.iter().enumerate() {
            if a == b {
                l[(a, a)] = rate[i];
            } else {
                l[(a, b)] = 0.5 * rate[i];
                l[(b, a)] = 0.5 * rate[i];
            }
        }
        cell.set_vel_grad(l)?;
        self.strain_rate = rate;
        for i in 0..6 {
            self.strain[i] += rate[i] * dt;
        }
        self.steps += 1;
        Ok(())
    }

    /// The end of the path: the cell stops; the hook (or the engine's death) is requested.
    fn finish(&mut self, requests: &mut super::StepRequests, cell: &mut crate::cell::Cell) -> Result<(), SimError> {
        self.done = true;
        self.strain_rate = [0.0; 6];
        cell.set_vel_grad(Mat3::zeros())?;
        if self.done_hook.is_empty() {
            requests.kill_engine = true;
        } else {
            requests.hook = true;
        }
        Ok(())
    }
}

//! `CompressionEngine`: SudoDEM's servo-controlled rigid box for laboratory tests (paper
//! Section 7.4) — isotropic or anisotropic consolidation to goal stresses, then drained
//! (constant lateral stress) or undrained (constant volume) triaxial compression at a constant
//! axial strain rate.
//!
//! The box is bodies 0–5, six non-dynamic [`crate::shape::Wall`]s in SudoDEM's order: left x,
//! right x, front y, back y, bottom z, top z (axes 0, 0, 1, 1, 2, 2; senses +1, −1, +1, −1, +1,
//! −1 — or 0). The engine runs after the `InteractionLoop` (it reads the walls' contact forces of
//! the step) and before the `NewtonIntegrator`, which moves the walls by the velocity the engine
//! gives them.
//!
//! **Signs**: stresses, goals and strains are **compression positive** (SudoDEM's convention for
//! this engine; `utils.getStress` is compression negative).
//!
//! **Wall stress** of wall k: σ_k = F_k / A_k, F_k the normal force the particles press on it
//! with, A_k the current cross-section of the box normal to its axis.
//!
//! **Servo** (stress control): each step the wall moves inwards by
//! Δu_k = α (σ_goal A_k − F_k) / K_k, with α = `gain_alpha` and K_k = Σ kn of the wall's
//! contacts (a first-order servo reaching α of the remaining force error per step if the
//! specimen were as stiff as the wall's contacts; softer specimens make it converge more slowly,
//! never overshoot), i.e. the velocity Δu_k/dt, capped at `max_vel`. A wall without contact
//! moves inwards at `max_vel` while the goal is compressive.
//!
//! **Consolidated** (checked every `iterate_num_max` steps while `z_servo` is on): every active
//! wall within `f_threshold` of its goal (|σ_k − σ_goal|/σ_goal), the deviatoric stress
//! q = max σ − min σ (axis means) within `fmin_threshold`·p_goal of the goal's, and the
//! unbalanced force below `unbf_tol`. Then, unless `continueFlag`, the run stops after the step
//! and the scene is saved to `final_con.xml.bz2` (the file SudoDEM's shear example loads; the
//! content is sudodem's checkpoint format).
//!
//! **Shear** (`z_servo = False`): `goalz` is the axial strain rate ε̇_z (1/s, > 0 compresses):
//! the bottom and top walls move towards each other at ε̇_z·h₀/2 each (h₀ the height when the
//! shear started; the rate is raised to its value in `ramp_chunks` equal steps over the first
//! `ramp_interval` iterations). The lateral walls keep `goalx`, `goaly` by the servo (drained,
//! `shearMode = 1`) or keep the volume V₀ of the box at the start of the shear (undrained,
//! `shearMode = 2`: their positions are set each step so that w·d·h = V₀ with w/d constant, i.e.
//! ε̇_x = ε̇_y = −ε̇_z/2 to first order, exactly constant volume). The run stops once the axial
//! strain reaches `target_strain`.
//!
//! **Strain control of the whole box** (`hydroStrain = True`): every active wall moves inwards at
//! `hydroStrainRate`·L₀/2 (isotropic strain-controlled compression, no servo).
//!
//! Strains are engineering strains from the box dimensions at the start of the phase
//! (`width0, depth0, height0`): ε_i = (L₀_i − L_i)/L₀_i, ε_v = (V₀ − V)/V₀.

use super::StepContext;
use crate::error::SimError;
use crate::math::{Linear, Real};
use crate::shape::{ParticleVolume, ShapeGeometry, ShapeSet};
use crate::space::Space;
use serde::{Deserialize, Serialize};
use std::io::Write;

/// SudoDEM's names of the six walls, in body order.
pub const WALL_NAMES: [&str; 6] = ["left x", "right x", "front y", "back y", "bottom z", "top z"];

/// The file the engine saves the consolidated specimen to (as SudoDEM's shear example expects).
pub const CONSOLIDATED_FILE: &str = "final_con.xml.bz2";

/// The servo-controlled box (see the module documentation for every formula).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CompressionEngine {
    /// `goalx, goaly, goalz`: goal stresses \[Pa\], compression positive; with `z_servo` off,
    /// `goalz` is the axial strain rate \[1/s\].
    pub goal: [Real; 3],
    /// `gain_alpha`: fraction of the force error the servo corrects per step.
    pub gain_alpha: Real,
    /// `max_vel`: largest wall speed \[m/s\].
    pub max_vel: Real,
    /// `f_threshold`: allowed relative error of each wall stress.
    pub f_threshold: Real,
    /// `fmin_threshold`: allowed error of the deviatoric stress, relative to the goal's mean stress.
    pub fmin_threshold: Real,
    /// `unbf_tol`: allowed unbalanced force.
    pub unbf_tol: Real,
    /// `iterate_num_max`: steps between two checks of the consolidation criterion.
    pub iterate_num_max: u64,
    /// `solve_num_max`: checks without consolidation after which a warning is printed.
    pub solve_num_max: u64,
    /// `z_servo`: the z walls are stress-controlled (consolidation); off: strain-controlled shear.
    pub z_servo: bool,
    /// `shearMode`: 1 drained (lateral stress kept), 2 undrained (volume kept).
    pub shear_mode: u32,
    /// `target_strain`: axial strain at which the shear stops.
    pub target_strain: Real,
    /// `ramp_interval`: iterations over which the strain rate is raised to `goalz`.
    pub ramp_interval: u64,
    /// `ramp_chunks`: number of equal rate increments of the ramp.
    pub ramp_chunks: u64,
    /// `continueFlag`: keep running (servoing at the goals) once consolidated.
    pub continue_flag: bool,
    /// `left/right/front/back/bottom/top_wall_activated`: an inactive wall stays where it is.
    pub wall_activated: [bool; 6],
    /// `echo_interval`: steps between two printed lines (0: never).
    pub echo_interval: u64,
    /// `savedata_interval`: steps between two lines of the record file (0: never).
    pub savedata_interval: u64,
    /// `file`: the record file (appended to; a header line when new).
    pub file: String,
    /// `hydroStrain`: isotropic strain control at `hydroStrainRate` instead of the servo.
    pub hydro_strain: bool,
    /// `hydroStrainRate` \[1/s\].
    pub hydro_strain_rate: Real,
    /// `width0, depth0, height0`: box dimensions at the start of the current phase (0: not started).
    pub size0: [Real; 3],
    /// `width, depth, height`: current box dimensions (read-only).
    pub size: [Real; 3],
    /// Wall stresses of the last step, in wall order \[Pa\], compression positive.
    pub wall_stress: [Real; 6],
    /// `UnbalancedForce` of the last check.
    pub unbalanced_force: Real,
    /// Iteration at which the current phase started (`None`: not started).
    pub phase_start: Option<u64>,
    /// The phase that started then: true for the strain-controlled shear.
    pub phase_is_shear: bool,
    /// Checks of the consolidation criterion since the phase started.
    pub checks: u64,
    /// `externalWork`: work done by the walls on the specimen since the engine started
    /// (Σ_steps Σ_k F_k v_k dt, F_k compressive force, v_k inward speed) \[J\].
    pub external_work: Real,
}

impl Default for CompressionEngine {
    fn default() -> Self {
        CompressionEngine {
            goal: [0.0; 3],
            gain_alpha: 0.5,
            max_vel: 1.0,
            f_threshold: 0.01,
            fmin_threshold: 0.01,
            unbf_tol: 0.01,
            iterate_num_max: 100,
            solve_num_max: 2000,
            z_servo: true,
            shear_mode: 1,
            target_strain: 0.15,
            ramp_interval: 10000,
            ramp_chunks: 400,
            continue_flag: false,
            wall_activated: [true; 6],
            echo_interval: 1000,
            savedata_interval: 12,
            file: "recordData".into(),
            hydro_strain: false,
            hydro_strain_rate: 0.0,
            size0: [0.0; 3],
            size: [0.0; 3],
            wall_stress: [0.0; 6],
            unbalanced_force: 1.0,
            phase_start: None,
            phase_is_shear: false,
            checks: 0,
            external_work: 0.0,
        }
    }
}

/// +1 for the walls that move towards +axis to compress (left, front, bottom), −1 otherwise.
fn inward(k: usize) -> Real {
    if k % 2 == 0 {
        1.0
    } else {
        -1.0
    }
}

/// What the engine measures on the box in one step.
struct BoxState {
    /// Wall positions along their axes.
    pos: [Real; 6],
    /// Compressive normal force on each wall.
    force: [Real; 6],
    /// Σ kn of each wall's contacts.
    stiffness: [Real; 6],
}

impl BoxState {
    fn size(&self) -> [Real; 3] {
        [self.pos[1] - self.pos[0], self.pos[3] - self.pos[2], self.pos[5] - self.pos[4]]
    }
    fn area(&self, k: usize) -> Real {
        let s = self.size();
        let a = k / 2;
        s[(a + 1) % 3] * s[(a + 2) % 3]
    }
}

impl CompressionEngine {
    /// Check the settings (names as SudoDEM's attributes).
    pub fn validate(&self) -> Result<(), SimError> {
        let pos = |name: &str, x: Real| {
            if x.is_finite() && x > 0.0 {
                Ok(())
            } else {
                Err(SimError::range(name, x, "must be a finite number > 0"))
            }
        };
        pos("gain_alpha", self.gain_alpha)?;
        if self.gain_alpha > 1.0 {
            return Err(SimError::range("gain_alpha", self.gain_alpha, "must be in (0, 1]"));
        }
        pos("max_vel", self.max_vel)?;
        pos("f_threshold", self.f_threshold)?;
        pos("fmin_threshold", self.fmin_threshold)?;
        pos("unbf_tol", self.unbf_tol)?;
        pos("target_strain", self.target_strain)?;
        if self.iterate_num_max == 0 {
            return Err(SimError::range("iterate_num_max", 0, "must be >= 1"));
        }
        if !(1..=2).contains(&self.shear_mode) {
            return Err(SimError::range("shearMode", self.shear_mode, "must be 1 (drained) or 2 (undrained)"));
        }
        if self.hydro_strain {
            if !(self.hydro_strain_rate.is_finite() && self.hydro_strain_rate != 0.0) {
                return Err(SimError::range(
                    "hydroStrainRate",
                    self.hydro_strain_rate,
                    "must be a finite non-zero strain rate [1/s] with hydroStrain (> 0 compresses)",
                ));
            }
            return Ok(());
        }
        let names = ["goalx", "goaly", "goalz"];
        let stress_axes = if self.z_servo { 3 } else { 2 };
        for (a, name) in names.iter().enumerate().take(stress_axes) {
            let active = self.wall_activated[2 * a] || self.wall_activated[2 * a + 1];
            let needed = active && (self.z_servo || self.shear_mode == 1);
            if needed && !(self.goal[a].is_finite() && self.goal[a] > 0.0) {
                return Err(SimError::range(
                    name,
                    self.goal[a],
                    "must be a stress > 0 [Pa]: CompressionEngine takes compression as positive (e.g. goalx = 1e5 for 100 kPa)",
                ));
            }
        }
        let rate_ok = self.goal[2].is_finite() && self.goal[2] != 0.0;
        if !self.z_servo && !rate_ok {
            return Err(SimError::range(
                "goalz",
                self.goal[2],
                "with z_servo = False, goalz is the axial strain rate [1/s]: must be finite and non-zero (> 0 compresses)",
            ));
        }
        Ok(())
    }

    /// Check that bodies 0–5 are SudoDEM's box and measure it.
    fn measure<D: Space>(&self, ctx: &StepContext<'_, D>) -> Result<BoxState, SimError> {
        if D::N != 3 {
            return Err(SimError::Invalid("CompressionEngine is a 3D engine (six walls of a box)".into()));
        }
        let mut pos = [0.0; 6];
        for (k, p) in pos.iter_mut().enumerate() {
            let expect = format!(
                "a non-dynamic utils.wall with axis={} and sense={} or 0 ({} wall): CompressionEngine takes bodies 0-5 as \
                 the box (left x, right x, front y, back y, bottom z, top z); create them first",
                k / 2,
                if k % 2 == 0 { "1" } else { "-1" },
                WALL_NAMES[k]
            );
            let bad =
                |what: &str| SimError::Invalid(format!("CompressionEngine: body #{k} {what}; it must be {expect}"));
            let b = ctx.bodies.get(k).ok_or_else(|| bad("does not exist"))?;
            if b.erased {
                return Err(bad("is erased"));
            }
            let w = b.shape.as_wall().ok_or_else(|| bad(&format!("is a {}", b.shape.kind().name())))?;
            if w.axis != k / 2 {
                return Err(bad(&format!("is a wall with axis={}", w.axis)));
            }
            if w.sense as Real == -inward(k) {
                return Err(bad(&format!("is a wall with sense={}", w.sense)));
            }
            if b.dynamic {
                return Err(bad("is dynamic"));
            }
            *p = b.state.pos.get(k / 2);
        }
        for a in 0..3 {
            if !(pos[2 * a + 1] > pos[2 * a]) {
                return Err(SimError::Invalid(format!(
                    "CompressionEngine: the {} wall (body #{}, at {}) must lie below the {} wall (body #{}, at {})",
                    WALL_NAMES[2 * a],
                    2 * a,
                    pos[2 * a],
                    WALL_NAMES[2 * a + 1],
                    2 * a + 1,
                    pos[2 * a + 1]
                )));
            }
        }
        let mut force = [0.0; 6];
        for (k, f) in force.iter_mut().enumerate() {
            // The particles push the left wall towards −x: compressive force = −F_x · inward.
            *f = -ctx.forces.fb.get(k).map(|x| x.0.get(k / 2)).unwrap_or(0.0) * inward(k);
        }
        let mut stiffness = [0.0; 6];
        for i in ctx.interactions.list.iter() {
            if let (Some(ph), true) = (i.phys(), i.id1 < 6) {
                stiffness[i.id1 as usize] += ph.kn;
            }
            if let (Some(ph), true) = (i.phys(), i.id2 < 6) {
                stiffness[i.id2 as usize] += ph.kn;
            }
        }
        Ok(BoxState { pos, force, stiffness })
    }

    /// The servo's inward speed of wall `k` towards the goal stress `goal`.
    fn servo_speed(&self, st: &BoxState, k: usize, goal: Real, dt: Real) -> Real {
        let df = goal * st.area(k) - st.force[k];
        let v = if st.stiffness[k] > 0.0 {
            self.gain_alpha * df / (st.stiffness[k] * dt)
        } else if df > 0.0 {
            self.max_vel
        } else {
            0.0
        };
        v.clamp(-self.max_vel, self.max_vel)
    }

    /// Axial strain rate of the shear at iteration `iter` (with the ramp).
    fn shear_rate(&self, iter: u64) -> Real {
        ramped_rate(self.goal[2], self.phase_start.unwrap_or(iter), iter, self.ramp_interval, self.ramp_chunks)
    }

    /// Engineering strains of the current box from the phase's initial one, and ε_v.
    pub fn strains(&self) -> ([Real; 3], Real) {
        let mut e = [0.0; 3];
        for ((e, l0), l) in e.iter_mut().zip(self.size0).zip(self.size) {
            if l0 > 0.0 {
                *e = (l0 - l) / l0;
            }
        }
        let v0: Real = self.size0.iter().product();
        let v: Real = self.size.iter().product();
        (e, if v0 > 0.0 { (v0 - v) / v0 } else { 0.0 })
    }

    /// Mean wall stress per axis (`getStress()`), compression positive.
    pub fn axis_stress(&self) -> [Real; 3] {
        let s = &self.wall_stress;
        [0.5 * (s[0] + s[1]), 0.5 * (s[2] + s[3]), 0.5 * (s[4] + s[5])]
    }

    /// Run one step (see the module documentation).
    pub fn run<D: Space>(&mut self, ctx: &mut StepContext<'_, D>) -> Result<(), SimError> {
        self.validate()?;
        let st = self.measure(ctx)?;
        let shear = !self.z_servo && !self.hydro_strain;
        if self.phase_start.is_none() || self.phase_is_shear != shear {
            // A new phase: strains and the undrained volume are measured from here.
            self.phase_start = Some(ctx.iter);
            self.phase_is_shear = shear;
            self.size0 = st.size();
            self.checks = 0;
        }
        self.size = st.size();
        for k in 0..6 {
            self.wall_stress[k] = st.force[k] / st.area(k);
        }
        let dt = ctx.dt;
        let mut speed = [0.0; 6];
        if self.hydro_strain {
            for (k, v) in speed.iter_mut().enumerate() {
                *v = 0.5 * self.hydro_strain_rate * self.size0[k / 2];
            }
        } else if !shear {
            for (k, v) in speed.iter_mut().enumerate() {
                *v = self.servo_speed(&st, k, self.goal[k / 2], dt);
            }
        } else {
            let rate = self.shear_rate(ctx.iter);
            let vz = 0.5 * rate * self.size0[2];
            speed[4] = vz;
            speed[5] = vz;
            if self.shear_mode == 1 {
                for (k, v) in speed.iter_mut().enumerate().take(4) {
                    *v = self.servo_speed(&st, k, self.goal[k / 2], dt);
                }
            } else {
                // Constant volume: w'·d'·h' = V₀ with w'/d' = w/d after this step.
                let s = st.size();
                let h_next = s[2]
                    - (if self.wall_activated[4] { vz } else { 0.0 } + if self.wall_activated[5] { vz } else { 0.0 })
                        * dt;
                let v0: Real = self.size0.iter().product();
                let f = (v0 / (h_next * s[0] * s[1])).sqrt();
                for a in 0..2 {
                    let shrink = s[a] * (1.0 - f);
                    let (lo, hi) = (self.wall_activated[2 * a], self.wall_activated[2 * a + 1]);
                    let n = lo as u32 + hi as u32;
                    if n > 0 {
                        let v = shrink / (n as Real * dt);
                        speed[2 * a] = if lo { v } else { 0.0 };
                        speed[2 * a + 1] = if hi { v } else { 0.0 };
                    }
                }
            }
        }
        for (k, &v) in speed.iter().enumerate() {
            if self.wall_activated[k] {
                self.external_work += st.force[k] * v * dt;
            }
            let b = &mut ctx.bodies[k];
            b.state.vel = D::V::zero();
            b.state.ang_vel = D::A::zero();
            if self.wall_activated[k] {
                b.state.vel.set(k / 2, v * inward(k));
            }
        }
        self.after_step(ctx, shear)
    }

    /// Checks, stops, output.
    fn after_step<D: Space>(&mut self, ctx: &mut StepContext<'_, D>, shear: bool) -> Result<(), SimError> {
        let iter = ctx.iter;
        let since = iter - self.phase_start.unwrap_or(iter);
        let check = since % self.iterate_num_max == 0 && since > 0 && !shear && !self.hydro_strain;
        let mut record = self.savedata_interval > 0 && iter % self.savedata_interval == 0;
        let echo = self.echo_interval > 0 && iter % self.echo_interval == 0;
        let target_reached = shear && self.strains().0[2] >= self.target_strain;
        if check || record || echo || target_reached {
            self.unbalanced_force = ctx.forces.unbalanced(ctx.bodies, ctx.interactions, &ctx.gravity);
        }
        let mut consolidated = false;
        if check {
            self.checks += 1;
            consolidated = self.consolidated();
        }
        let stopping = target_reached || (consolidated && !self.continue_flag);
        // The last state of a phase is always recorded.
        record |= stopping && self.savedata_interval > 0;
        if record || echo {
            let (e, ev) = self.strains();
            let (void, z) = void_ratio_and_coordination(ctx, &self.size);
            let s = self.axis_stress();
            if echo {
                println!(
                    "CompressionEngine iter {iter}: stress (x, y, z) = ({:.5e}, {:.5e}, {:.5e}) Pa, strain (x, y, z, v) = \
                     ({:.4e}, {:.4e}, {:.4e}, {:.4e}), void ratio {:.4}, Z {:.3}, unbalanced force {:.3e}",
                    s[0], s[1], s[2], e[0], e[1], e[2], ev, void, z, self.unbalanced_force
                );
            }
            if record {
                self.write_record(&[
                    iter as Real,
                    ctx.time,
                    e[0],
                    e[1],
                    e[2],
                    ev,
                    s[0],
                    s[1],
                    s[2],
                    (s[0] + s[1] + s[2]) / 3.0,
                    s[2] - 0.5 * (s[0] + s[1]),
                    void,
                    z,
                    self.unbalanced_force,
                ])?;
            }
        }
        if target_reached {
            println!(
                "CompressionEngine: target_strain {} reached at iter {iter} (axial strain {:.6}); the run stops",
                self.target_strain,
                self.strains().0[2]
            );
            ctx.requests.stop = true;
        } else if consolidated {
            let s = self.axis_stress();
            println!(
                "CompressionEngine: consolidated at iter {iter}: stress (x, y, z) = ({:.5e}, {:.5e}, {:.5e}) Pa, \
                 unbalanced force {:.3e}{}",
                s[0],
                s[1],
                s[2],
                self.unbalanced_force,
                if self.continue_flag { "" } else { "; the run stops and the scene is saved to final_con.xml.bz2" }
            );
            if !self.continue_flag {
                ctx.requests.stop = true;
                ctx.requests.checkpoint = Some(CONSOLIDATED_FILE.into());
            }
        } else if check && self.checks == self.solve_num_max {
            println!(
                "CompressionEngine: not consolidated after {} checks (iter {iter}): stresses {:?} Pa, goals {:?} Pa, \
                 unbalanced force {:.3e} (unbf_tol {})",
                self.checks, self.wall_stress, self.goal, self.unbalanced_force, self.unbf_tol
            );
        }
        Ok(())
    }

    /// The consolidation criterion on the last measured stresses and unbalanced force.
    pub fn consolidated(&self) -> bool {
        for k in 0..6 {
            if self.wall_activated[k] {
                let g = self.goal[k / 2];
                if !((self.wall_stress[k] - g).abs() <= self.f_threshold * g) {
                    return false;
                }
            }
        }
        let s = self.axis_stress();
        let q =
            s.iter().cloned().fold(Real::NEG_INFINITY, Real::max) - s.iter().cloned().fold(Real::INFINITY, Real::min);
        let qg = self.goal.iter().cloned().fold(Real::NEG_INFINITY, Real::max)
            - self.goal.iter().cloned().fold(Real::INFINITY, Real::min);
        let pg = (self.goal[0] + self.goal[1] + self.goal[2]) / 3.0;
        (q - qg).abs() <= self.fmin_threshold * pg && self.unbalanced_force <= self.unbf_tol
    }

    /// Append one line to the record file (a header first when the file is new or empty).
    fn write_record(&self, row: &[Real]) -> Result<(), SimError> {
        append_record("CompressionEngine", &self.file, RECORD_HEADER, row)
    }
}

/// The shear's strain rate at iteration `iter` of a phase started at `start`: `rate` raised in
/// `chunks` equal steps over the first `interval` iterations (the full rate without a ramp).
pub(crate) fn ramped_rate(rate: Real, start: u64, iter: u64, interval: u64, chunks: u64) -> Real {
    if interval == 0 || chunks <= 1 {
        return rate;
    }
    let chunk = (iter.saturating_sub(start) * chunks / interval + 1).min(chunks);
    rate * chunk as Real / chunks as Real
}

/// Append one line of numbers to the text record `file` of engine `engine`, with `header` first
/// when the file is new or empty (the record files of the triaxial engines).
pub(crate) fn append_record(engine: &str, file: &str, header: &str, row: &[Real]) -> Result<(), SimError> {
    let err = |e: std::io::Error| SimError::Invalid(format!("{engine}: cannot write file {file:?}: {e}"));
    let path = std::path::Path::new(file);
    let new = std::fs::metadata(path).map(|m| m.len() == 0).unwrap_or(true);
    let mut f = std::fs::OpenOptions::new().create(true).append(true).open(path).map_err(err)?;
    let mut line = String::new();
    if new {
        line.push_str(header);
        line.push('\n');
    }
    let cells: Vec<String> = row.iter().map(|x| format!("{x:.10e}")).collect();
    line.push_str(&cells.join(" "));
    line.push('\n');
    f.write_all(line.as_bytes()).map_err(err)
}

/// The record file's header: iteration, time, strains (compression positive), axis stresses,
/// mean stress p, deviator q = σz − (σx + σy)/2 \[Pa\], void ratio, coordination number,
/// unbalanced force.
pub const RECORD_HEADER: &str = "# iter time ex ey ez ev sx sy sz p q e Z unbalanced";

/// Void ratio of the box `size` (V_box / V_solid − 1, exact particle volumes) and coordination
/// number 2C/N of the particles.
fn void_ratio_and_coordination<D: Space>(ctx: &StepContext<'_, D>, size: &[Real; 3]) -> (Real, Real) {
    let particle = |i: u32| crate::measure::is_particle(&ctx.bodies[i as usize]);
    let mut vs = 0.0;
    let mut n = 0usize;
    for b in ctx.bodies.iter().filter(|b| crate::measure::is_particle(b)) {
        vs += b.shape.particle_volume();
        n += 1;
    }
    let c = ctx.interactions.list.iter().filter(|i| i.is_real() && particle(i.id1) && particle(i.id2)).count();
    let vbox: Real = size.iter().product();
    let void = if vs > 0.0 { vbox / vs - 1.0 } else { Real::NAN };
    let z = if n > 0 { 2.0 * c as Real / n as Real } else { 0.0 };
    (void, z)
}

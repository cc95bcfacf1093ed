//! `FlexCompressionEngine`: the triaxial test of a cylindrical specimen in a flexible membrane
//! (SudoDEM's membrane triaxial; paper Section 3.3) — consolidation to a confining pressure and an
//! axial stress, then drained compression at a constant axial strain rate.
//!
//! **Set-up** (3D): the specimen stands between two non-dynamic `utils.wall`s of axis z (the
//! lower one is the bottom plate, the upper one the top plate: exactly two z walls) inside a
//! closed tube of membrane triangles (`CylindricalWall`, normals pointing out) driven by a
//! `FEMdriver`. The engine goes after the `InteractionLoop`, before the `FEMdriver` and the
//! `NewtonIntegrator`.
//!
//! **Confinement**: every membrane triangle carries the pressure `goalr` as a follower load
//! (`surfLoad`: a force −p A n on the current triangle, shared by its nodes), so the lateral
//! stress is applied, not servoed. The nodes of the membrane's bottom and top rings move with
//! their plates along z (blocked in z, given the plate's velocity) and slide freely on them.
//!
//! **Measured** each step: the height h between the plates; the specimen volume enclosed by the
//! membrane and the plates, V = ½ Σ_triangles A (c_x n_x + c_y n_y) (divergence theorem with the
//! field (x, y, 0), exact for flat triangles; the plates contribute nothing); the mean section
//! A = V/h and equivalent radius r = √(A/π); the axial stress σz = mean over the active plates of
//! F/A (compression positive); the lateral stress σr = Σ f·r̂ / Σ A (n·r̂), with f the contact
//! forces the particles press the membrane with, r̂ the outward radial unit vector at the contact
//! point, and the sum below over the triangles (area A, normal n) their area projected on the
//! radial directions (the membrane wrinkles and tilts as the specimen contracts).
//!
//! **Consolidation** (`z_servo = True`): the active plates servo σz to `goalz` as the
//! `CompressionEngine`'s walls do, both at the same inward speed: Δu = α Σ(σ_goal A − F) / Σ K
//! per step (sums over the active plates, K = Σ kn of a plate's contacts), capped at `max_vel`
//! (a common speed: the specimen's rigid motion along z, which no plate force resists, is not
//! excited). Consolidated (checked every `iterate_num_max` steps) when
//! |σz − goalz| ≤ `f_threshold`·goalz, |σr − goalr| ≤ `f_threshold`·goalr and the unbalanced
//! force ≤ `unbf_tol`: the run stops after that step.
//!
//! **Shear** (`z_servo = False`): `goalz` is the axial strain rate ε̇z \[1/s\] (> 0 compresses):
//! the active plates approach each other at ε̇z h₀ in total (h₀ the height when the shear
//! started; raised in `ramp_chunks` steps over `ramp_interval` iterations), the membrane keeps
//! `goalr` (drained). The run stops at the axial strain `target_strain`.
//!
//! **Strains** (compression positive, from the start of the phase): εz = (h₀ − h)/h₀,
//! εr = (r₀ − r)/r₀, εv = (V₀ − V)/V₀.

use super::StepContext;
use crate::error::SimError;
use crate::math::{Real, Vec3, D3};
use crate::shape::{ParticleVolume, Shape3, ShapeSet};
use serde::{Deserialize, Serialize};

/// The record file's header: iteration, time, strains (axial, radial, volumetric; compression
/// positive), lateral and axial stress, p = (2σr + σz)/3, q = σz − σr \[Pa\], void ratio,
/// coordination number, unbalanced force.
pub const FLEX_RECORD_HEADER: &str = "# iter time ez er ev sr sz p q e Z unbalanced";

/// The membrane triaxial engine (see the module documentation).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlexCompressionEngine {
    /// Confining pressure \[Pa\] (`goalr`).
    pub goalr: Real,
    /// Axial goal stress \[Pa\] while `z_servo`; the axial strain rate \[1/s\] otherwise.
    pub goalz: Real,
    /// Servo gain α in (0, 1].
    pub gain_alpha: Real,
    /// Largest plate speed \[m/s\].
    pub max_vel: Real,
    /// Relative stress tolerance of the consolidation.
    pub f_threshold: Real,
    /// Unbalanced-force tolerance of the consolidation.
    pub unbf_tol: Real,
    /// Steps between consolidation checks.
    pub iterate_num_max: u64,
    /// Consolidation checks before a "not consolidated" message.
    pub solve_num_max: u64,
    /// Servo the axial stress (consolidation) or shear at `goalz` (false).
    pub z_servo: bool,
    /// Axial strain at which the shear stops.
    pub target_strain: Real,
    /// Steps of the shear's rate ramp.
    pub ramp_interval: u64,
    /// Steps of the ramp.
    pub ramp_chunks: u64,
    /// Steps between printed lines (0: none).
    pub echo_interval: u64,
    /// Steps between record lines (0: none).
    pub savedata_interval: u64,
    /// The record file.
    pub file: String,
    /// Bottom and top plates moved by the engine.
    pub plate_activated: [bool; 2],
    /// Apply `goalr` to the membrane (`Confining`).
    pub confining: bool,
    /// Plates held still (`fix_wall()` / `free_wall()`).
    pub plates_fixed: bool,
    /// The flexible membrane (must be true: the rigid cylinder is not available).
    pub is_flexible: bool,
    /// Current height, volume, equivalent radius (read-only).
    pub height: Real,
    /// Volume enclosed by the membrane and the plates (`getBoxVolume()`).
    pub volume: Real,
    /// Equivalent radius √(V/(π h)).
    pub radius: Real,
    /// Height, volume and radius at the start of the phase.
    pub start: [Real; 3],
    /// Measured lateral and axial stress \[Pa\], compression positive.
    pub stress: [Real; 2],
    /// Unbalanced force at the last check.
    pub unbalanced_force: Real,
    /// Work of the plates on the specimen, Σ F v dt.
    pub external_work: Real,
    /// Iteration at which the phase started.
    pub phase_start: Option<u64>,
    /// Whether the current phase is the shear.
    pub phase_is_shear: bool,
    /// Checks done in the phase.
    pub checks: u64,
    /// Bottom and top plates, and the membrane's bottom and top ring nodes (set at the first
    /// step).
    rig: Option<Rig>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Rig {
    plates: [usize; 2],
    rings: [Vec<u32>; 2],
    nodes: Vec<u32>,
    elements: Vec<usize>,
    nbodies: usize,
}

impl Default for FlexCompressionEngine {
    fn default() -> Self {
        FlexCompressionEngine {
            goalr: 0.0,
            goalz: 0.0,
            gain_alpha: 0.5,
            max_vel: 1.0,
            f_threshold: 0.05,
            unbf_tol: 0.5,
            iterate_num_max: 100,
            solve_num_max: 2000,
            z_servo: true,
            target_strain: 0.15,
            ramp_interval: 10000,
            ramp_chunks: 400,
            echo_interval: 10,
            savedata_interval: 12,
            file: "recordData".into(),
            plate_activated: [true, true],
            confining: true,
            plates_fixed: false,
            is_flexible: false,
            height: 0.0,
            volume: 0.0,
            radius: 0.0,
            start: [0.0; 3],
            stress: [0.0; 2],
            unbalanced_force: 1.0,
            external_work: 0.0,
            phase_start: None,
            phase_is_shear: false,
            checks: 0,
            rig: None,
        }
    }
}

/// What the engine measured at a step.
struct Measure {
    force: [Real; 2],
    stiffness: [Real; 2],
    lateral_force: Real,
    lateral_area: Real,
}

impl FlexCompressionEngine {
    /// A membrane triaxial (`isFlexible = True`) consolidating to `goalr`, `goalz` \[Pa\], with
    /// SudoDEM's other defaults.
    pub fn flexible(goalr: Real, goalz: Real) -> Self {
        FlexCompressionEngine { is_flexible: true, goalr, goalz, ..Default::default() }
    }

    fn err(what: String) -> SimError {
        SimError::Invalid(format!("FlexCompressionEngine: {what}"))
    }

    /// Find the plates, the membrane and its end rings.
    fn rig(&mut self, ctx: &mut StepContext<'_, D3>) -> Result<(), SimError> {
        if self.rig.as_ref().is_some_and(|r| r.nbodies == ctx.bodies.len()) {
            return Ok(());
        }
        if !self.is_flexible {
            return Err(Self::err(
                "isFlexible = False (a rigid cylindrical wall of radius wall_radius) is not available in sudodem: build \
                 the lateral boundary as a membrane (_fem_utils.CylindricalWall) with a FEMdriver and set isFlexible = True"
                    .into(),
            ));
        }
        let mut walls: Vec<(usize, Real)> = ctx
            .bodies
            .iter()
            .filter(|b| !b.erased)
            .filter_map(|b| b.shape.as_wall().filter(|w| w.axis == 2).map(|_| (b.id, b.state.pos.z)))
            .collect();
        if walls.len() != 2 {
            return Err(Self::err(format!(
                "needs exactly two walls of axis z (the bottom and top plates, utils.wall(z, axis=2)); the scene has {}",
                walls.len()
            )));
        }
        walls.sort_by(|a, b| a.1.total_cmp(&b.1));
        if !(walls[1].1 > walls[0].1) {
            return Err(Self::err("the two z walls are at the same height".into()));
        }
        for &(id, _) in &walls {
            if ctx.bodies[id].dynamic {
                return Err(Self::err(format!("the plate #{id} is dynamic: plates must be utils.wall bodies (fixed)")));
            }
        }
        let elements: Vec<usize> = crate::engine::element_ids(ctx.bodies).collect();
        if elements.is_empty() {
            return Err(Self::err(
                "no membrane: build the specimen's lateral boundary with _fem_utils.CylindricalWall (and a FEMdriver)"
                    .into(),
            ));
        }
        let mut used = vec![false; ctx.fem.nodes.len()];
        for &e in &elements {
            if let Shape3::TriElement(t) = &ctx.bodies[e].shape {
                for &n in &t.nodes {
                    if let Some(u) = used.get_mut(n as usize) {
                        *u = true;
                    }
                }
            }
        }
        let zs: Vec<Real> = (0..used.len()).filter(|&k| used[k]).map(|k| ctx.fem.nodes[k].pos.z).collect();
        let (zmin, zmax) = zs.iter().fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), &z| (a.min(z), b.max(z)));
        let tol = 1e-6 * (zmax - zmin).max(Real::MIN_POSITIVE);
        let ring = |z0: Real| -> Vec<u32> {
            (0..used.len())
                .filter(|&k| used[k] && (ctx.fem.nodes[k].pos.z - z0).abs() <= tol)
                .map(|k| k as u32)
                .collect()
        };
        let rings = [ring(zmin), ring(zmax)];
        if rings[0].len() < 3 || rings[1].len() < 3 {
            return Err(Self::err(
                "the membrane needs a bottom and a top ring of nodes (a tube between the plates)".into(),
            ));
        }
        let nodes = (0..used.len()).filter(|&k| used[k]).map(|k| k as u32).collect();
        self.rig = Some(Rig { plates: [walls[0].0, walls[1].0], rings, nodes, elements, nbodies: ctx.bodies.len() });
        let v = self.enclosed_volume(ctx);
        if !(v > 0.0) {
            return Err(Self::err(format!(
                "the membrane encloses a volume of {v}: its normals must point out of the specimen (as CylindricalWall builds them)"
            )));
        }
        Ok(())
    }

    /// Volume enclosed by the membrane and the plates (module docs).
    fn enclosed_volume(&self, ctx: &StepContext<'_, D3>) -> Real {
        let Some(rig) = &self.rig else { return 0.0 };
        let mut v = 0.0;
        for &e in &rig.elements {
            let b = &ctx.bodies[e];
            if let Shape3::TriElement(t) = &b.shape {
                let x = t.nodes.map(|n| ctx.fem.nodes[n as usize].pos);
                let c = (x[0] + x[1] + x[2]) / 3.0;
                let an = (x[1] - x[0]).cross(&(x[2] - x[0])) * 0.5;
                v += 0.5 * (c.x * an.x + c.y * an.y);
            }
        }
        v
    }

    fn measure(&self, ctx: &StepContext<'_, D3>) -> Measure {
        let rig = self.rig.as_ref().expect("rig set up");
        let [b, t] = rig.plates;
        // particles push the bottom plate down and the top plate up
        let fz = |id: usize| ctx.forces.fb.get(id).map(|f| f.0.z).unwrap_or(0.0);
        let force = [-fz(b), fz(t)];
        let mut stiffness = [0.0; 2];
        let mut lateral_force = 0.0;
        // the axis: the mean of the ring nodes (x, y)
        let axis = {
            let r = &rig.rings[0];
            r.iter().map(|&n| ctx.fem.nodes[n as usize].pos).sum::<Vec3>() / r.len() as Real
        };
        for i in &ctx.interactions.list {
            let Some(c) = i.contact.as_deref() else { continue };
            for (k, &p) in rig.plates.iter().enumerate() {
                if i.id1 as usize == p || i.id2 as usize == p {
                    stiffness[k] += c.phys.kn;
                }
            }
            if matches!(ctx.bodies[i.id1 as usize].shape, Shape3::TriElement(_)) {
                let mut r = c.geom.contact_point - axis;
                r.z = 0.0;
                let n = r.norm();
                if n > 0.0 {
                    // force on the membrane = −(force on the particle, body 2)
                    lateral_force += -c.force_on_2().dot(&(r / n));
                }
            }
        }
        // the membrane's area projected on the radial directions, Σ A (n·r̂)
        let lateral_area = rig
            .elements
            .iter()
            .filter_map(|&e| match &ctx.bodies[e].shape {
                Shape3::TriElement(t) => {
                    let mut r = ctx.bodies[e].state.pos - axis;
                    r.z = 0.0;
                    let n = r.norm();
                    (n > 0.0).then(|| t.area() * t.normal().dot(&(r / n)))
                }
                _ => None,
            })
            .sum();
        Measure { force, stiffness, lateral_force, lateral_area }
    }

    fn shear_rate(&self, iter: u64) -> Real {
        let start = self.phase_start.unwrap_or(iter);
        super::compression::ramped_rate(self.goalz, start, iter, self.ramp_interval, self.ramp_chunks)
    }

    /// Strains (axial, radial, volumetric) from the start of the phase, compression positive.
    pub fn strains(&self) -> [Real; 3] {
        let [h0, v0, r0] = self.start;
        let f = |a: Real, b: Real| if a > 0.0 { (a - b) / a } else { 0.0 };
        [f(h0, self.height), f(r0, self.radius), f(v0, self.volume)]
    }

    fn validate(&self) -> Result<(), SimError> {
        let pos = |name: &str, x: Real| {
            if x > 0.0 && x.is_finite() {
                Ok(())
            } else {
                Err(SimError::range(name, x, "must be a finite number > 0"))
            }
        };
        if !(self.goalr >= 0.0 && self.goalr.is_finite()) {
            return Err(SimError::range(
                "goalr",
                self.goalr,
                "must be a finite confining pressure >= 0 [Pa] (compression positive)",
            ));
        }
        if self.z_servo && !(self.goalz >= 0.0 && self.goalz.is_finite()) {
            return Err(SimError::range(
                "goalz",
                self.goalz,
                "while z_servo = True, must be a finite axial stress >= 0 [Pa] (compression positive)",
            ));
        }
        if !self.z_servo && (self.goalz == 0.0 || !self.goalz.is_finite()) {
            return Err(SimError::range("goalz", self.goalz, "with z_servo = False, goalz is the axial strain rate [1/s]: must be finite and non-zero (> 0 compresses)"));
        }
        if !(self.gain_alpha > 0.0 && self.gain_alpha <= 1.0) {
            return Err(SimError::range("gain_alpha", self.gain_alpha, "must be in (0, 1]"));
        }
        pos("max_vel", self.max_vel)?;
        pos("f_threshold", self.f_threshold)?;
        pos("unbf_tol", self.unbf_tol)?;
        pos("target_strain", self.target_strain)?;
        if self.iterate_num_max == 0 {
            return Err(SimError::range("iterate_num_max", 0, "must be >= 1"));
        }
        Ok(())
    }

    /// Run one step (see the module documentation).
    pub fn run(&mut self, ctx: &mut StepContext<'_, D3>) -> Result<(), SimError> {
        self.validate()?;
        self.rig(ctx)?;
        let rig = self.rig.clone().expect("rig set up");
        // the confining pressure as a follower load on every triangle
        for &e in &rig.elements {
            if let Shape3::TriElement(t) = &mut ctx.bodies[e].shape {
                t.surf_load = if self.confining { self.goalr } else { 0.0 };
            }
        }
        let m = self.measure(ctx);
        let [zb, zt] = rig.plates.map(|p| ctx.bodies[p].state.pos.z);
        self.height = zt - zb;
        self.volume = self.enclosed_volume(ctx);
        let area = self.volume / self.height;
        self.radius = (area / std::f64::consts::PI).sqrt();
        let shear = !self.z_servo;
        if self.phase_start.is_none() || self.phase_is_shear != shear {
            self.phase_start = Some(ctx.iter);
            self.phase_is_shear = shear;
            self.start = [self.height, self.volume, self.radius];
            self.checks = 0;
        }
        let active: Vec<usize> = (0..2).filter(|&k| self.plate_activated[k]).collect();
        self.stress[1] = if active.is_empty() {
            0.5 * (m.force[0] + m.force[1]) / area
        } else {
            active.iter().map(|&k| m.force[k]).sum::<Real>() / (active.len() as Real * area)
        };
        self.stress[0] = if m.lateral_area > 0.0 { m.lateral_force / m.lateral_area } else { 0.0 };
        let dt = ctx.dt;
        // inward speeds of the two plates
        let mut speed = [0.0; 2];
        if !self.plates_fixed {
            if shear {
                let total = self.shear_rate(ctx.iter) * self.start[0];
                for &k in &active {
                    speed[k] = total / active.len() as Real;
                }
            } else if !active.is_empty() {
                // both plates move alike (the specimen's rigid motion along z is not servoed)
                let df: Real = active.iter().map(|&k| self.goalz * area - m.force[k]).sum();
                let kk: Real = active.iter().map(|&k| m.stiffness[k]).sum();
                let v = if kk > 0.0 {
                    self.gain_alpha * df / (kk * dt)
                } else if df > 0.0 {
                    self.max_vel
                } else {
                    0.0
                };
                for &k in &active {
                    speed[k] = v.clamp(-self.max_vel, self.max_vel);
                }
            }
        }
        // The plates bound the membrane: a node that went past a plate is put back on it and
        // moves with it (the membrane slides on the caps, it cannot fold over them).
        let plate_vz = [speed[0], -speed[1]];
        for &k in &rig.nodes {
            let n = &mut ctx.fem.nodes[k as usize];
            if n.pos.z < zb {
                n.pos.z = zb;
                n.vel.z = n.vel.z.max(plate_vz[0]);
            } else if n.pos.z > zt {
                n.pos.z = zt;
                n.vel.z = n.vel.z.min(plate_vz[1]);
            }
        }
        for k in 0..2 {
            let vz = plate_vz[k];
            self.external_work += m.force[k] * speed[k] * dt;
            let b = &mut ctx.bodies[rig.plates[k]];
            b.state.vel = Vec3::new(0.0, 0.0, vz);
            b.state.ang_vel = Vec3::zeros();
            for &n in &rig.rings[k] {
                let node = &mut ctx.fem.nodes[n as usize];
                node.blocked |= 0b100;
                node.vel.z = vz;
            }
        }
        self.after_step(ctx, shear)
    }

    fn after_step(&mut self, ctx: &mut StepContext<'_, D3>, shear: bool) -> Result<(), SimError> {
        let iter = ctx.iter;
        let since = iter - self.phase_start.unwrap_or(iter);
        let check = !shear && since > 0 && since % self.iterate_num_max == 0;
        let mut record = self.savedata_interval > 0 && iter % self.savedata_interval == 0;
        let echo = self.echo_interval > 0 && iter % self.echo_interval == 0;
        let target_reached = shear && self.strains()[0] >= self.target_strain;
        if check || record || echo || target_reached {
            self.unbalanced_force = ctx.forces.unbalanced(ctx.bodies, ctx.interactions, &ctx.gravity);
        }
        let mut consolidated = false;
        if check {
            self.checks += 1;
            let near = |s: Real, g: Real| (s - g).abs() <= self.f_threshold * g.abs().max(Real::MIN_POSITIVE);
            consolidated = near(self.stress[1], self.goalz)
                && near(self.stress[0], self.goalr)
                && self.unbalanced_force <= self.unbf_tol;
        }
        let stopping = target_reached || consolidated;
        record |= stopping && self.savedata_interval > 0;
        if record || echo {
            let e = self.strains();
            let (sr, sz) = (self.stress[0], self.stress[1]);
            let vs: Real =
                ctx.bodies.iter().filter(|b| crate::measure::is_particle(b)).map(|b| b.shape.particle_volume()).sum();
            let void = if vs > 0.0 { self.volume / vs - 1.0 } else { Real::NAN };
            let z = coordination(ctx);
            if echo {
                println!(
                    "FlexCompressionEngine iter {iter}: sr {sr:.5e} sz {sz:.5e} Pa, strains (z, r, v) ({:.4e}, {:.4e}, {:.4e}), void ratio {void:.4}, Z {z:.3}, unbalanced {:.3e}",
                    e[0], e[1], e[2], self.unbalanced_force
                );
            }
            if record {
                self.write_record(&[
                    iter as Real,
                    ctx.time,
                    e[0],
                    e[1],
                    e[2],
                    sr,
                    sz,
                    (2.0 * sr + sz) / 3.0,
                    sz - sr,
                    void,
                    z,
                    self.unbalanced_force,
                ])?;
            }
        }
        if target_reached {
            println!(
                "FlexCompressionEngine: target_strain {} reached at iter {iter}; the run stops",
                self.target_strain
            );
            ctx.requests.stop = true;
        } else if consolidated {
            println!(
                "FlexCompressionEngine: consolidated at iter {iter}: sr {:.5e} Pa, sz {:.5e} Pa, unbalanced {:.3e}; the run stops",
                self.stress[0], self.stress[1], self.unbalanced_force
            );
            ctx.requests.stop = true;
        } else if check && self.checks == self.solve_num_max {
            println!(
                "FlexCompressionEngine: not consolidated after {} checks (iter {iter}): sr {:.5e}, sz {:.5e} Pa (goals {}, {}), unbalanced {:.3e}",
                self.checks, self.stress[0], self.stress[1], self.goalr, self.goalz, self.unbalanced_force
            );
        }
        Ok(())
    }

    fn write_record(&self, row: &[Real]) -> Result<(), SimError> {
        super::compression::append_record("FlexCompressionEngine", &self.file, FLEX_RECORD_HEADER, row)
    }

    /// Total volume of the particles (`getParticleVolume()`).
    pub fn particle_volume(bodies: &[crate::body::Body<D3>]) -> Real {
        bodies.iter().filter(|b| crate::measure::is_particle(b)).map(|b| b.shape.particle_volume()).sum()
    }
}

fn coordination(ctx: &StepContext<'_, D3>) -> Real {
    let particle = |i: u32| crate::measure::is_particle(&ctx.bodies[i as usize]);
    let n = ctx.bodies.iter().filter(|b| crate::measure::is_particle(b)).count();
    let c = ctx.interactions.list.iter().filter(|i| i.is_real() && particle(i.id1) && particle(i.id2)).count();
    if n > 0 {
        2.0 * c as Real / n as Real
    } else {
        0.0
    }
}

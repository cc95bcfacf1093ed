//! The scene: bodies, interactions, materials, engines, forces, time.

use crate::body::{Body, BodyId};
use crate::engine::{Engine, EngineSlot};
use crate::error::SimError;
use crate::interaction::Interactions;
use crate::material::Material;
use crate::math::{Linear, Real};
use crate::parallel;
use crate::shape::ShapeGeometry;
use crate::space::Space;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

pub use crate::forces::{ContactForce, EnergyTracker, Forces};

/// What [`Scene::advance`] stopped at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Yield {
    /// The requested number of steps is done (or a stop was requested / `stop_at_iter` reached).
    Done,
    /// An external engine (index in the engine list) is due; call `advance` again afterwards.
    External(usize),
    /// The time slice elapsed (lets a driver release locks); call `advance` again.
    Slice,
}

/// A simulation scene of dimension `D`.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Scene<D: Space> {
    /// Bodies (index = id).
    pub bodies: Vec<Body<D>>,
    /// Interactions.
    pub interactions: Interactions<D>,
    /// Materials.
    pub materials: Vec<Material>,
    /// Labels of the materials (parallel to `materials`; see [`Scene::material_label`]).
    pub(crate) material_labels: Vec<String>,
    /// Engine list.
    pub engines: Vec<EngineSlot>,
    /// Force accumulators.
    pub forces: Forces<D>,
    /// Time step.
    pub dt: Real,
    /// Simulated time.
    pub time: Real,
    /// Iteration count.
    pub iter: u64,
    /// Stop when reaching this iteration (0: off).
    pub stop_at_iter: u64,
    /// Stop at the end of the first step that reaches this simulated time (0: off).
    pub stop_at_time: Real,
    /// Bumped whenever bodies are added, removed or change how they are bounded.
    pub(crate) bodies_version: u64,
    /// Index of the next engine to run within the current step.
    pub(crate) engine_cursor: usize,
    /// Dissipated energies (`O.trackEnergy`).
    #[serde(default)]
    pub energy: EnergyTracker,
    /// Ids of the clump bodies ([`crate::clump`]), in creation order.
    #[serde(default)]
    pub clumps: Vec<u32>,
    /// The membrane nodes (`O.nodes`, [`crate::fem`]).
    #[serde(default)]
    pub fem: crate::fem::FemState,
    /// `O.periodic`: the scene is periodic in [`Scene::cell`].
    pub periodic: bool,
    /// `O.cell`: the periodic cell (used when [`Scene::periodic`]).
    pub cell: crate::cell::Cell,
    /// What engines asked for at the end of the step (stop, checkpoint).
    #[serde(skip)]
    pub(crate) requests: crate::engine::StepRequests,
    #[serde(skip, default = "Instant::now")]
    clock: Instant,
}

impl<D: Space> Default for Scene<D> {
    fn default() -> Self {
        Scene {
            bodies: vec![],
            interactions: Interactions::default(),
            materials: vec![],
            material_labels: vec![],
            engines: vec![],
            forces: Forces::default(),
            dt: 1e-8,
            time: 0.0,
            iter: 0,
            stop_at_iter: 0,
            stop_at_time: 0.0,
            bodies_version: 0,
            engine_cursor: 0,
            energy: EnergyTracker::default(),
            fem: Default::default(),
            clumps: vec![],
            periodic: false,
            cell: crate::cell::Cell::new(D::N),
            requests: Default::default(),
            clock: Instant::now(),
        }
    }
}

impl<D: Space> Scene<D> {
    /// An empty scene.
    pub fn new() -> Self {
        Self::default()
    }

    /// Add a material; returns its id.
    pub fn add_material(&mut self, m: Material) -> Result<usize, SimError> {
        self.add_material_labeled(m, String::new())
    }

    /// Add a material with a label; returns its id.
    pub fn add_material_labeled(&mut self, m: Material, label: String) -> Result<usize, SimError> {
        m.validate()?;
        self.materials.push(m);
        self.material_labels.push(label);
        Ok(self.materials.len() - 1)
    }

    /// Check a body before adding it.
    pub fn validate_body(&self, b: &Body<D>) -> Result<(), SimError> {
        let st = &b.state;
        if !(st.pos.is_finite() && st.vel.is_finite() && st.ang_vel.is_finite()) {
            return Err(SimError::range("state", "NaN/inf", "position, velocity and angular velocity must be finite"));
        }
        if b.material >= self.materials.len() {
            return Err(SimError::range(
                "material",
                b.material,
                &format!("must be the id of a material of the scene (0..{})", self.materials.len() as i64 - 1),
            ));
        }
        if b.dynamic && b.shape.deforms() {
            return Err(SimError::Invalid(
                "dynamic = True: a membrane triangle cannot be dynamic (FEMdriver moves its nodes)".into(),
            ));
        }
        if b.dynamic {
            if !(st.mass.is_finite() && st.mass > 0.0) {
                return Err(SimError::range("mass", st.mass, "a dynamic body needs a finite mass > 0"));
            }
            for k in 0..<D::A as Linear>::LEN {
                let i = st.inertia.get(k);
                if !(i.is_finite() && i > 0.0) {
                    return Err(SimError::range("inertia", i, "a dynamic body needs finite principal inertia > 0"));
                }
            }
        }
        Ok(())
    }

    /// Add a body; returns its id.
    pub fn add_body(&mut self, mut b: Body<D>) -> Result<BodyId, SimError> {
        self.validate_body(&b)?;
        b.id = self.bodies.len();
        self.bodies.push(b);
        self.forces.resize(self.bodies.len());
        self.bodies_version += 1;
        Ok(BodyId(self.bodies.len() - 1))
    }

    /// The label of material `id` (empty when it has none; `None` for an unknown id).
    pub fn material_label(&self, id: usize) -> Option<&str> {
        self.material_labels.get(id).map(|s| s.as_str())
    }

    /// The id of the material labelled `label`.
    pub fn material_by_label(&self, label: &str) -> Option<usize> {
        self.material_labels.iter().position(|l| l == label)
    }

    /// Changes whenever bodies are added, erased or changed in a way engines must notice.
    pub fn bodies_version(&self) -> u64 {
        self.bodies_version
    }

    /// Whether a step is in progress (an external engine interrupted it; the next
    /// [`Scene::advance`] continues it).
    pub fn mid_step(&self) -> bool {
        self.engine_cursor != 0
    }

    /// The body of an id (`None` for an id never given).
    pub fn body(&self, id: BodyId) -> Option<&Body<D>> {
        self.bodies.get(id.0)
    }

    /// The body of an id, mutable. Changing its shape, mask or `bounded` flag needs
    /// [`Scene::bodies_changed`] afterwards.
    pub fn body_mut(&mut self, id: BodyId) -> Option<&mut Body<D>> {
        self.bodies.get_mut(id.0)
    }

    /// Erase body `id`: it keeps its id (ids are never reused) but leaves every interaction
    /// and takes no further part in the simulation.
    pub fn erase_body(&mut self, id: BodyId) -> Result<(), SimError> {
        let id = id.0;
        let Some(b) = self.bodies.get_mut(id) else {
            return Err(SimError::range("id", id, &format!("must be a body id (0..{})", self.bodies.len())));
        };
        if b.erased {
            return Err(SimError::Invalid(format!("body #{id} is already erased")));
        }
        if let Some(c) = b.clump {
            return Err(SimError::Invalid(format!(
                "body #{id} is a member of clump #{c}: erase the clump (its members go with it)"
            )));
        }
        if let Some(cl) = crate::shape::ShapeSet::as_clump(&b.shape) {
            // a clump goes with its members
            let members = cl.members.clone();
            for m in members {
                self.bodies[m as usize].clump = None;
                self.erase_body(BodyId(m as usize))?;
            }
            self.clumps.retain(|&c| c as usize != id);
        }
        let b = &mut self.bodies[id];
        b.erased = true;
        b.bounded = false;
        b.dynamic = false;
        b.state.vel = D::V::zero();
        b.state.ang_vel = D::A::zero();
        self.interactions.erase_body(id as u32);
        self.bodies_version += 1;
        Ok(())
    }

    /// The world translation of body 2's image seen by interaction `i` (`H·cellDist` in a
    /// periodic scene, zero otherwise): body 2 is at `pos₂ + image_shift(i)` for the contact.
    pub fn image_shift(&self, i: &crate::interaction::Interaction<D>) -> D::V {
        if self.periodic && i.cell_dist != [0; 3] {
            crate::cell::from3(&self.cell.shift_vector(&i.cell_dist))
        } else {
            D::V::zero()
        }
    }

    /// In a periodic scene, the translation that brings a point at `pos` into the cell
    /// (`wrapPt(pos) − pos`, a whole cell vector); zero otherwise. Output uses it to draw the
    /// bodies wrapped.
    pub fn wrap_offset(&self, pos: &D::V) -> D::V {
        if self.periodic {
            let p = crate::cell::to3(pos);
            crate::cell::from3(&(self.cell.wrap_pt(&p) - p))
        } else {
            D::V::zero()
        }
    }

    /// Make the running [`Scene::advance`] return at the end of the current step (a driver
    /// changes something between two steps, e.g. the engine list).
    pub fn request_yield_after_step(&mut self) {
        self.requests.yield_after_step = true;
    }

    /// Tell the engines that bodies changed in a way they must notice (shape, mask, bounded).
    pub fn bodies_changed(&mut self) {
        self.bodies_version += 1;
    }

    /// Append an engine.
    pub fn add_engine(&mut self, e: Engine) {
        self.engines.push(EngineSlot::new(e));
    }

    /// The parts of the scene the engines act on.
    fn step_context(&mut self, gravity: D::V) -> crate::engine::StepContext<'_, D> {
        crate::engine::StepContext {
            gravity,
            requests: &mut self.requests,
            bodies: &mut self.bodies,
            bodies_version: self.bodies_version,
            interactions: &mut self.interactions,
            materials: &self.materials,
            forces: &mut self.forces,
            energy: &mut self.energy,
            cell: if self.periodic { Some(&mut self.cell) } else { None },
            clumps: &self.clumps,
            fem: &mut self.fem,
            dt: self.dt,
            iter: self.iter,
            time: self.time,
        }
    }

    /// Wall-clock seconds since the scene was created or loaded.
    pub fn real_time(&self) -> Real {
        self.clock.elapsed().as_secs_f64()
    }

    /// Check what must hold before stepping.
    fn validate_run(&mut self) -> Result<(), SimError> {
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(SimError::range("dt", self.dt, "must be a finite number > 0"));
        }
        // FEMdriver reads the contact forces of the step: it must follow the interaction loop.
        let pos = |f: fn(&Engine) -> bool| self.engines.iter().position(|e| !e.dead && f(&e.engine));
        if let Some(k) = pos(|e| matches!(e, Engine::Fem(_))) {
            if pos(|e| matches!(e, Engine::InteractionLoop(_))).is_some_and(|l| l > k) {
                return Err(SimError::Invalid(format!(
                    "O.engines: FEMdriver (engine {k}) must come after InteractionLoop (it distributes the contact forces of the step to the membrane nodes)"
                )));
            }
        }
        if self.engine_cursor == 0 && std::mem::take(&mut self.fem.dirty) {
            D::place_elements(&mut self.bodies, &self.fem)?;
        }
        Ok(())
    }

    /// Run one whole time step (external engines are skipped). Rust users' main entry.
    pub fn step(&mut self) -> Result<(), SimError> {
        let target = self.iter + 1;
        loop {
            match self.advance(Some(target), &AtomicBool::new(false), None)? {
                Yield::Done => return self.write_requested_checkpoint(),
                Yield::External(_) | Yield::Slice => continue,
            }
        }
    }

    /// Run `n` steps, calling `on_external(scene, engine_index)` whenever an external engine is due.
    pub fn run_with(
        &mut self,
        n: u64,
        mut on_external: impl FnMut(&mut Self, usize) -> Result<(), SimError>,
    ) -> Result<(), SimError> {
        let target = self.iter + n;
        let stop = AtomicBool::new(false);
        loop {
            match self.advance(Some(target), &stop, None)? {
                Yield::Done => return self.write_requested_checkpoint(),
                Yield::External(i) => on_external(self, i)?,
                Yield::Slice => {}
            }
        }
    }

    /// The checkpoint file an engine asked for (e.g. `CompressionEngine` when consolidated), if
    /// any; taken (asked once). The Python driver writes it with the Python side's state.
    pub fn take_checkpoint_request(&mut self) -> Option<std::path::PathBuf> {
        self.requests.checkpoint.take()
    }

    /// Write the checkpoint an engine asked for, if any ([`Scene::take_checkpoint_request`]).
    fn write_requested_checkpoint(&mut self) -> Result<(), SimError> {
        if let Some(path) = self.take_checkpoint_request() {
            let bytes = crate::checkpoint::save(self, &[])?;
            std::fs::write(&path, bytes)
                .map_err(|e| SimError::Invalid(format!("cannot write checkpoint {}: {e}", path.display())))?;
        }
        Ok(())
    }

    /// Run `n` steps (external engines are skipped).
    pub fn run(&mut self, n: u64) -> Result<(), SimError> {
        self.run_with(n, |_, _| Ok(()))
    }

    /// Advance until iteration `target` (None: unbounded), a stop request, `stop_at_iter`, an
    /// external engine being due, or the optional wall-clock `slice` elapsing. Resumable: a
    /// step interrupted by an external engine continues where it stopped.
    pub fn advance(
        &mut self,
        target: Option<u64>,
        stop: &AtomicBool,
        slice: Option<Duration>,
    ) -> Result<Yield, SimError> {
        self.validate_run()?;
        let t0 = Instant::now();
        let gravity = self.gravity().unwrap_or(D::V::zero());
        let mut engines = std::mem::take(&mut self.engines);
        let r = parallel::install(|| self.advance_inner(&mut engines, target, stop, slice, t0, gravity));
        self.engines = engines;
        r
    }

    fn advance_inner(
        &mut self,
        engines: &mut [EngineSlot],
        target: Option<u64>,
        stop: &AtomicBool,
        slice: Option<Duration>,
        t0: Instant,
        gravity: D::V,
    ) -> Result<Yield, SimError> {
        loop {
            if self.engine_cursor == 0 {
                if target.is_some_and(|t| self.iter >= t)
                    || stop.load(Ordering::Relaxed)
                    || (self.stop_at_iter > 0 && self.iter >= self.stop_at_iter)
                    || (self.stop_at_time > 0.0 && self.time >= self.stop_at_time)
                {
                    return Ok(Yield::Done);
                }
                if slice.is_some_and(|s| t0.elapsed() >= s) {
                    return Ok(Yield::Slice);
                }
            }
            while self.engine_cursor < engines.len() {
                let k = self.engine_cursor;
                self.engine_cursor += 1;
                let slot = &mut engines[k];
                if slot.dead {
                    continue;
                }
                let te = Instant::now();
                let ran: Result<(), SimError> = match &mut slot.engine {
                    Engine::ForceResetter => {
                        self.forces.resize(self.bodies.len());
                        self.forces.reset();
                        Ok(())
                    }
                    Engine::Collider(c) => c.run(
                        &self.bodies,
                        &mut self.interactions,
                        self.bodies_version,
                        self.dt,
                        self.periodic.then_some(&self.cell),
                    ),
                    Engine::InteractionLoop(l) => l.run(&mut self.step_context(gravity)),
                    Engine::Newton(n) => n.run(&mut self.step_context(gravity)),
                    Engine::Kinematic(k) => k.run(&mut self.step_context(gravity)),
                    Engine::Compression(c) => c.run(&mut self.step_context(gravity)),
                    Engine::PeriTriax(c) => c.run(&mut self.step_context(gravity)),
                    Engine::PeriIso(c) => c.run(&mut self.step_context(gravity)),
                    Engine::Peri3d(c) => c.run(&mut self.step_context(gravity)),
                    Engine::Fem(d) => match D::context3(&mut self.step_context(gravity)) {
                        Some(c) => d.run(c),
                        None => Err(SimError::Invalid("FEMdriver: membranes are 3D only".into())),
                    },
                    Engine::FlexCompression(e) => match D::context3(&mut self.step_context(gravity)) {
                        Some(c) => e.run(c),
                        None => Err(SimError::Invalid("FlexCompressionEngine is 3D only".into())),
                    },
                    Engine::Custom(c) => {
                        let real = self.clock.elapsed().as_secs_f64();
                        if !c.schedule.due(self.iter, self.time, real) {
                            continue;
                        }
                        c.run(&mut self.step_context(gravity))
                    }
                    Engine::External { schedule, .. } => {
                        let real = self.clock.elapsed().as_secs_f64();
                        if schedule.due(self.iter, self.time, real) {
                            slot.exec_count += 1;
                            return Ok(Yield::External(k));
                        }
                        continue;
                    }
                };
                if let Err(e) = ran {
                    // The failing engine runs again when the step is resumed (after the script
                    // fixed what the error names); the engines before it keep what they did.
                    self.engine_cursor = k;
                    return Err(e);
                }
                slot.exec_time += te.elapsed().as_nanos() as u64;
                slot.exec_count += 1;
                if std::mem::take(&mut self.requests.kill_engine) {
                    slot.dead = true;
                }
                if std::mem::take(&mut self.requests.hook) {
                    // The engine asked for its hook (it has run: the step resumes after it).
                    return Ok(Yield::External(k));
                }
            }
            self.engine_cursor = 0;
            self.iter += 1;
            self.time += self.dt;
            if std::mem::take(&mut self.requests.stop) {
                return Ok(Yield::Done);
            }
            if std::mem::take(&mut self.requests.yield_after_step) {
                return Ok(Yield::Slice);
            }
        }
    }

    /// Statistics of the iterative narrow phase (PCN/GJK/hybrid) of every interaction loop since
    /// the last [`Scene::reset_contact_stats`].
    pub fn contact_stats(&self) -> crate::contact::ContactStats {
        let mut t = crate::contact::ContactStats::default();
        for e in &self.engines {
            if let Engine::InteractionLoop(l) = &e.engine {
                t += &l.contact_stats();
            }
        }
        t
    }

    /// Zero the narrow-phase statistics.
    pub fn reset_contact_stats(&mut self) {
        for e in &mut self.engines {
            if let Engine::InteractionLoop(l) = &mut e.engine {
                l.reset_contact_stats();
            }
        }
    }

    /// Kinetic energy Σ ½mv² + ½ω·Iω of the dynamic bodies (in a deforming periodic cell, of the
    /// velocity fluctuations: [`Self::fluctuation_velocity`], as YADE).
    pub fn kinetic_energy(&self) -> Real {
        self.bodies
            .iter()
            .filter(|b| b.dynamic && b.clump.is_none())
            .map(|b| 0.5 * b.state.mass * self.fluctuation_velocity(b).norm2() + b.state.rot_kinetic_energy())
            .sum()
    }

    /// Dynamic bodies that went through a one-sided wall: farther than their bounding radius on
    /// the side that does not interact (`sense ≠ 0`), so they have left the box for good.
    pub fn escaped_bodies(&self) -> Vec<usize> {
        use crate::shape::{ShapeGeometry, ShapeSet};
        let walls: Vec<(usize, Real, Real)> = self
            .bodies
            .iter()
            .filter(|b| !b.erased)
            .filter_map(|b| {
                b.shape.as_wall().filter(|w| w.sense != 0).map(|w| (w.axis, b.state.pos.get(w.axis), w.sense as Real))
            })
            .collect();
        if walls.is_empty() {
            return vec![];
        }
        self.bodies
            .iter()
            .filter(|b| b.dynamic && !b.erased)
            .filter(|b| {
                let r = b.shape.bounding_radius().unwrap_or(0.0);
                walls.iter().any(|&(k, p, s)| (b.state.pos.get(k) - p) * s < -r)
            })
            .map(|b| b.id)
            .collect()
    }

    /// The energies of `O.energy`: translational and rotational kinetic energy of the dynamic
    /// bodies (`kinTrans`, `kinRot`), gravitational potential `−Σ m g·x` with the gravity of the
    /// first integrator (`gravPotential`), elastic energy stored in the contact springs
    /// `½ kn δ² + ½ |Fs|²/ks`, `(2/5) kn δ² + ½ |Fs|²/ks` for a Hertzian contact (`elastPotential`), and the dissipations accumulated since
    /// tracking started ([`EnergyTracker`]: `plastDissip`, `viscDamp`, `nonviscDamp`); in a
    /// periodic scene `velGradWork`, minus the work of the cell's deformation, and the kinetic
    /// energy of the fluctuations. With every dissipation tracked their sum stays constant (up
    /// to the time integration's error).
    pub fn energies(&self) -> Vec<(&'static str, Real)> {
        let g = self.gravity().unwrap_or(D::V::zero());
        let (mut kt, mut kr, mut ep) = (0.0, 0.0, 0.0);
        // (clump members ride with their clump: the clump's mass and inertia count, not theirs)
        for b in self.bodies.iter().filter(|b| b.dynamic && b.clump.is_none()) {
            kt += 0.5 * b.state.mass * self.fluctuation_velocity(b).norm2();
            kr += b.state.rot_kinetic_energy();
            ep -= b.state.mass * g.dot(&b.state.pos);
        }
        let mut el = 0.0;
        for i in &self.interactions.list {
            if let (Some(gm), Some(ph)) = (i.geom(), i.phys()) {
                el += ph.elastic_energy(gm.depth);
            }
        }
        let mut e = vec![
            ("kinTrans", kt),
            ("kinRot", kr),
            ("gravPotential", ep),
            ("elastPotential", el),
            ("plastDissip", self.energy.friction),
            ("viscDamp", self.energy.viscous),
            ("nonviscDamp", self.energy.local_damping),
        ];
        if self.periodic {
            e.push(("velGradWork", self.energy.vel_grad_work));
        }
        if !self.fem.nodes.is_empty() {
            // the membranes: the nodes' kinetic energy, the triangles' strain energy and the
            // nodes' potential in the FEMdriver's gravity
            let d = self.engines.iter().find_map(|e| match &e.engine {
                Engine::Fem(d) => Some(d),
                _ => None,
            });
            let (el, pot) = match d {
                Some(d) => (D::membrane_energy(d, &self.bodies, &self.fem), d.potential_energy(&self.fem)),
                None => (0.0, 0.0),
            };
            e.push(("kinFEM", crate::engine::FemDriver::kinetic_energy(&self.fem)));
            e.push(("elastFEM", el));
            e.push(("gravFEM", pot));
            e.push(("surfLoadWork", self.energy.surface_load_work));
        }
        e
    }

    /// `O.cell.flipCell(flip)`: change the periodic cell to an equivalent basis H·M (`m`, or
    /// the reduced basis of [`crate::cell::Cell::reduction`] when None; the identity if the cell
    /// is already reduced), with the interactions' image shifts re-expressed in it. Returns M.
    pub fn flip_cell(&mut self, m: Option<crate::cell::CellFlip>) -> Result<crate::cell::CellFlip, SimError> {
        let m = match m {
            Some(m) => m,
            None => self.cell.reduction().unwrap_or([[1, 0, 0], [0, 1, 0], [0, 0, 1]]),
        };
        let minv = self.cell.apply_flip(&m)?;
        self.interactions.remap_shifts(&minv)?;
        Ok(m)
    }

    /// A body's velocity less the mean field of a deforming periodic cell (`homoDeform` > 0:
    /// v − L·x with the velocity gradient the stored velocities include), its velocity otherwise.
    pub fn fluctuation_velocity(&self, b: &Body<D>) -> D::V {
        if self.periodic && self.cell.homo_deform > 0 {
            let l = &self.cell.prev_vel_grad;
            b.state.vel - crate::cell::from3::<D::V>(&(l * crate::cell::to3(&b.state.pos)))
        } else {
            b.state.vel
        }
    }

    /// Unbalanced force: mean resultant force on dynamic bodies (contacts + applied + gravity
    /// `g`) over the mean contact force magnitude. NaN when there is no contact.
    pub fn unbalanced_force(&self, g: &D::V) -> Real {
        self.forces.unbalanced(&self.bodies, &self.interactions, g)
    }

    /// Bodies with a shape of finite extent (for statistics).
    pub fn finite_bodies(&self) -> impl Iterator<Item = &Body<D>> {
        self.bodies.iter().filter(|b| b.shape.equivalent_radius().is_some())
    }
}

// ---------------------------------------------------------------- gravity, run diagnostics, progress

impl<D: Space> Scene<D> {
    /// The gravity of the first `NewtonIntegrator` of the engine list (`None` without one).
    pub fn gravity(&self) -> Option<D::V> {
        self.engines.iter().find_map(|e| match &e.engine {
            Engine::Newton(n) => Some(D::V::from_slice(&n.gravity[..D::N])),
            _ => None,
        })
    }

    /// The critical time step estimate of the scene and the body that gives it: the smallest
    /// [`crate::diagnostics::body_critical_time_step`] of the dynamic bodies with their own
    /// material — `sqrt(m / Kn)` for a material with explicit stiffness, `r · sqrt(ρ / E)` (the
    /// P-wave estimate, `r` the shape's radius or equivalent radius) for a Young's modulus
    /// material. `None` when no body has an estimate. A time step is usually set to a fraction
    /// of it (`dt = 0.5 · critical_time_step`).
    pub fn critical_time_step(&self) -> Option<(Real, usize)> {
        self.smallest_per_body(crate::diagnostics::body_critical_time_step)
    }

    /// The smallest Rayleigh-wave time step estimate of the dynamic bodies
    /// ([`crate::diagnostics::body_rayleigh_time_step`]) and the body that gives it (`None` when no
    /// body has a Young's modulus material).
    pub fn rayleigh_time_step(&self) -> Option<(Real, usize)> {
        self.smallest_per_body(crate::diagnostics::body_rayleigh_time_step)
    }

    /// A warning when the time step is above the stability bound `sqrt(m / k)` of a body (its
    /// mass on a spring of its material's contact stiffness): the critical time step estimate
    /// of [`Scene::critical_time_step`] expressed with the body's mass, see
    /// [`crate::diagnostics::body_stability_bound`] (`sqrt(4π/3) ≈ 2.05` times the estimate
    /// for a sphere of a Young's modulus material, the estimate itself for a `Kn` material).
    pub fn time_step_warning(&self) -> Option<crate::diagnostics::TimeStepWarning> {
        let (bound, body) = self.smallest_per_body(crate::diagnostics::body_stability_bound)?;
        (self.dt > bound).then_some(crate::diagnostics::TimeStepWarning { dt: self.dt, bound, body })
    }

    /// The smallest `f(body, its material)` over the bodies, and that body's id (the first one
    /// on a tie).
    fn smallest_per_body(&self, f: impl Fn(&Body<D>, &Material) -> Option<Real>) -> Option<(Real, usize)> {
        let mut best: Option<(Real, usize)> = None;
        for b in &self.bodies {
            let Some(t) = self.materials.get(b.material).and_then(|m| f(b, m)) else { continue };
            if best.is_none_or(|x| t < x.0) {
                best = Some((t, b.id));
            }
        }
        best
    }

    /// A warning when more bodies have gone through a one-sided wall ([`Scene::escaped_bodies`])
    /// than the `before` that had before a run.
    pub fn escaped_warning(&self, before: usize) -> Option<crate::diagnostics::EscapedBodies> {
        let ids = self.escaped_bodies();
        (ids.len() > before).then_some(crate::diagnostics::EscapedBodies { ids })
    }

    /// Run `n` steps as [`Scene::run`] does, calling `on_progress` with the progress of the run
    /// when a display of it should be redrawn (see [`crate::progress::Progress`]: not before the
    /// run has lasted a second, then at most every 0.25 s, and once at the end if it was shown).
    pub fn run_with_progress(
        &mut self,
        n: u64,
        mut on_progress: impl FnMut(&crate::progress::ProgressReport),
    ) -> Result<(), SimError> {
        let target = self.iter + n;
        let stop = AtomicBool::new(false);
        let mut progress = crate::progress::Progress::new(self.iter, target);
        loop {
            let y = self.advance(Some(target), &stop, Some(Duration::from_millis(20)))?;
            let done = y == Yield::Done;
            if matches!(y, Yield::Done | Yield::Slice) {
                if let Some(r) = progress.update(self.iter, done) {
                    on_progress(&r);
                }
            }
            if done {
                return Ok(());
            }
        }
    }
}

//! Engines: what a time step runs, in the order of the scene's engine list.

mod compression;
mod custom;
mod fem_driver;
mod flex_compression;
mod interaction_loop;
mod kinematic;
mod newton;
pub mod peri3d;
mod peri_triax;
mod periodic;

pub use crate::collider::InsertionSortCollider;
pub use compression::{CompressionEngine, CONSOLIDATED_FILE, RECORD_HEADER, WALL_NAMES};
pub use custom::CustomEngine;
pub use fem_driver::{element_ids, place_elements, FemDriver};
pub use flex_compression::{FlexCompressionEngine, FLEX_RECORD_HEADER};
pub use interaction_loop::{HotBody, InteractionLoop};
pub use kinematic::{KinematicEngine, Motion};
pub use newton::NewtonIntegrator;
pub use peri3d::Peri3dController;
pub use peri_triax::{cell_stress, PeriIsoCompressor, PeriTriaxController};
pub use periodic::PeriodicSchedule;

use crate::body::Body;
use crate::forces::{EnergyTracker, Forces};
use crate::interaction::Interactions;
use crate::material::Material;
use crate::math::Real;
use crate::space::Space;
use serde::{Deserialize, Serialize};

/// What an engine acts on in one step: the parts of a scene that the engines read and write
/// (the scene builds it for each engine it runs, so engines do not depend on the scene).
pub struct StepContext<'a, D: Space> {
    /// The bodies.
    pub bodies: &'a mut [Body<D>],
    /// Changes whenever bodies were added, erased or changed in a way engines must notice.
    pub bodies_version: u64,
    /// The interactions.
    pub interactions: &'a mut Interactions<D>,
    /// The materials.
    pub materials: &'a [Material],
    /// Force and torque accumulators.
    pub forces: &'a mut Forces<D>,
    /// Dissipated energies.
    pub energy: &'a mut EnergyTracker,
    /// The periodic cell, in a periodic scene.
    pub cell: Option<&'a mut crate::cell::Cell>,
    /// Ids of the clump bodies.
    pub clumps: &'a [u32],
    /// The membrane nodes (`O.nodes`) and their forces.
    pub fem: &'a mut crate::fem::FemState,
    /// Time step.
    pub dt: Real,
    /// Step number.
    pub iter: u64,
    /// Simulated time.
    pub time: Real,
    /// The gravity of the scene's first `NewtonIntegrator` (zero without one).
    pub gravity: D::V,
    /// What the engine asks the scene to do at the end of the step.
    pub requests: &'a mut StepRequests,
}

/// What engines ask the scene to do once the current step is complete.
#[derive(Clone, Debug, Default)]
pub struct StepRequests {
    /// Stop the run (the run returns as if its number of steps were done).
    pub stop: bool,
    /// Write a checkpoint of the scene to this file.
    pub checkpoint: Option<std::path::PathBuf>,
    /// The engine that just ran asks its driver to run its hook (e.g. a controller's
    /// `doneHook`): the scene yields [`crate::scene::Yield::External`] with its index.
    pub hook: bool,
    /// Return from [`crate::scene::Scene::advance`] at the end of this step.
    pub yield_after_step: bool,
    /// The engine that just ran is done for good: it is set dead (YADE's `dead = True`).
    pub kill_engine: bool,
}

/// One engine of the scene's loop.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum Engine {
    /// `ForceResetter`: zero forces and torques, then add the permanent ones.
    ForceResetter,
    /// `InsertionSortCollider`: the broad phase.
    Collider(InsertionSortCollider),
    /// `InteractionLoop`: narrow phase, physics, law and force assembly.
    InteractionLoop(InteractionLoop),
    /// `NewtonIntegrator`: motion.
    Newton(NewtonIntegrator),
    /// An engine run outside the core (e.g. a Python `PyRunner`): the scene yields to its
    /// driver when the schedule is due. `command` is kept for display and checkpoints.
    External {
        /// When it runs.
        schedule: PeriodicSchedule,
        /// What it runs (interpreted by the driver).
        command: String,
    },
    /// A Rust function run on the [`StepContext`] when its schedule is due.
    Custom(CustomEngine),
    /// The kinematic, force and gravity engines (`TranslationEngine`, `HarmonicMotionEngine`,
    /// `GravityEngine`, ...: see [`Motion`]).
    Kinematic(KinematicEngine),
    /// `CompressionEngine`: the servo-controlled box of six walls.
    Compression(Box<CompressionEngine>),
    /// `PeriTriaxController`: stress/strain control of the periodic cell.
    PeriTriax(Box<PeriTriaxController>),
    /// `PeriIsoCompressor`: isotropic compression of the periodic cell through a list of stresses.
    PeriIso(Box<PeriIsoCompressor>),
    /// `Peri3dController`: the six stress/strain components of a 3D periodic cell along paths.
    Peri3d(Box<Peri3dController>),
    /// `FEMdriver`: moves the membrane nodes (3D).
    Fem(Box<FemDriver>),
    /// `FlexCompressionEngine`: the triaxial test in a flexible membrane (3D).
    FlexCompression(Box<FlexCompressionEngine>),
}

/// An engine with its common attributes (`label`, `dead`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct EngineSlot {
    /// The engine.
    pub engine: Engine,
    /// Label (name under which scripts reach it).
    pub label: String,
    /// Skipped when true.
    pub dead: bool,
    /// Number of times it ran.
    pub exec_count: u64,
    /// Total wall-clock time spent in it \[ns\].
    pub exec_time: u64,
}

impl EngineSlot {
    /// A live, unlabelled engine.
    pub fn new(engine: Engine) -> Self {
        EngineSlot { engine, label: String::new(), dead: false, exec_count: 0, exec_time: 0 }
    }
    /// SudoDEM class name of the engine.
    pub fn class_name(&self) -> &'static str {
        match &self.engine {
            Engine::ForceResetter => "ForceResetter",
            Engine::Collider(_) => "InsertionSortCollider",
            Engine::InteractionLoop(_) => "InteractionLoop",
            Engine::Newton(_) => "NewtonIntegrator",
            Engine::External { .. } => "PyRunner",
            Engine::Custom(_) => "CustomEngine",
            Engine::Kinematic(k) => k.class_name(),
            Engine::Compression(_) => "CompressionEngine",
            Engine::PeriTriax(_) => "PeriTriaxController",
            Engine::PeriIso(_) => "PeriIsoCompressor",
            Engine::Peri3d(_) => "Peri3dController",
            Engine::Fem(_) => "FEMdriver",
            Engine::FlexCompression(_) => "FlexCompressionEngine",
        }
    }
}

impl From<Engine> for EngineSlot {
    fn from(e: Engine) -> Self {
        EngineSlot::new(e)
    }
}

//! Building a scene from Rust in one call per body, and the standard engine list: what
//! `sudodem.utils` and a typical `O.engines = [...]` do for a Python script.

use crate::body::BodyId;
use crate::collider::BoundFunctor;
use crate::engine::{Engine, InsertionSortCollider, InteractionLoop, NewtonIntegrator};
use crate::error::SimError;
use crate::law::{GeomFunctor, HertzFamily, LawFunctor, PhysFunctor};
use crate::material::MaterialKind;
use crate::math::{Quat, Real, Vec2, Vec3, D2, D3};
use crate::scene::Scene;
use crate::shape::{Capsule, GjkParticle, PolySuperellipsoid, Shape3, ShapeKind, Superellipsoid};
use crate::space::Space;
use crate::utils;

impl Scene<D3> {
    /// Add a dynamic sphere of `radius` centred at `centre`, of material `material` (an index of
    /// [`Scene::materials`]; mass from its density).
    pub fn add_sphere(&mut self, centre: Vec3, radius: Real, material: usize) -> Result<BodyId, SimError> {
        let b = utils::sphere(self, centre.into(), radius, material)?;
        self.add_body(b)
    }
    /// Add a fixed infinite wall `x[axis] = position`, interacting on the side `sense` (+1, −1,
    /// or 0 for both).
    pub fn add_wall(&mut self, position: Real, axis: usize, sense: i32, material: usize) -> Result<BodyId, SimError> {
        let b = utils::wall3(position, axis, sense, material)?;
        self.add_body(b)
    }
    /// Add a dynamic convex solid (superellipsoid, poly-superellipsoid, GJK particle, capsule)
    /// with its mass centre at `centre` and its shape frame turned by `orientation`.
    pub fn add_solid(
        &mut self,
        shape: impl Into<Shape3>,
        centre: Vec3,
        orientation: Quat,
        material: usize,
    ) -> Result<BodyId, SimError> {
        let b = utils::superquadric(self, shape.into(), centre, orientation, material, 1.0)?;
        self.add_body(b)
    }
    /// Add a dynamic superellipsoid (Eq. 6).
    pub fn add_superellipsoid(
        &mut self,
        shape: Superellipsoid,
        centre: Vec3,
        orientation: Quat,
        material: usize,
    ) -> Result<BodyId, SimError> {
        self.add_solid(shape, centre, orientation, material)
    }
    /// Add a dynamic poly-superellipsoid (Eqs. 7–8).
    pub fn add_poly_superellipsoid(
        &mut self,
        shape: PolySuperellipsoid,
        centre: Vec3,
        orientation: Quat,
        material: usize,
    ) -> Result<BodyId, SimError> {
        self.add_solid(shape, centre, orientation, material)
    }
    /// Add a dynamic GJK particle (Section 5).
    pub fn add_gjk_particle(
        &mut self,
        shape: GjkParticle,
        centre: Vec3,
        orientation: Quat,
        material: usize,
    ) -> Result<BodyId, SimError> {
        self.add_solid(shape, centre, orientation, material)
    }
    /// Add a dynamic capsule of `radius` around a segment of `half_length` along its `z` axis.
    pub fn add_capsule(
        &mut self,
        radius: Real,
        half_length: Real,
        centre: Vec3,
        orientation: Quat,
        material: usize,
    ) -> Result<BodyId, SimError> {
        self.add_solid(Capsule::new(radius, half_length)?, centre, orientation, material)
    }
    /// Add a fixed triangular facet with world vertices `vertices`.
    pub fn add_facet(&mut self, vertices: [Vec3; 3], material: usize) -> Result<BodyId, SimError> {
        let b = utils::facet(vertices, material)?;
        self.add_body(b)
    }
}

impl Scene<D2> {
    /// Add a dynamic disk of `radius` centred at `centre` (mass = density · area · `z_dim`).
    pub fn add_disk(&mut self, centre: Vec2, radius: Real, z_dim: Real, material: usize) -> Result<BodyId, SimError> {
        let b = utils::disk(self, centre.into(), radius, z_dim, material)?;
        self.add_body(b)
    }
    /// Add a fixed infinite wall (a line) `x[axis] = position`.
    pub fn add_wall(&mut self, position: Real, axis: usize, sense: i32, material: usize) -> Result<BodyId, SimError> {
        let b = utils::wall2(position, axis, sense, material)?;
        self.add_body(b)
    }
}

impl<D: Space> Scene<D> {
    /// Replace the engine list by the standard one: `ForceResetter`, the collider bounding every
    /// kind (relative Verlet distance 0.5, SudoDEM's `verletDist=-0.5`), an interaction loop with
    /// every geometry functor and the physics functors of the scene's material kinds with, for linear and for Hertzian contacts, the law
    /// of the first material of that kind (`Law2_ScGeom_FrictPhys_CundallStrack` for `FrictMat`,
    /// `RollingResistanceLaw` without rolling moments for `RolFrictMat`, the shape laws for the
    /// stiffness materials, the Hertz–Mindlin functor and law for the `...Mat2` ones), and `NewtonIntegrator(damping, gravity)` (gravity's first `D::N`
    /// components are used). Errors without a material.
    pub fn use_standard_engines(&mut self, damping: Real, gravity: [Real; 3]) -> Result<(), SimError> {
        if self.materials.is_empty() {
            return Err(SimError::Invalid(
                "the standard engines need a material: add one first (Scene::add_material)".into(),
            ));
        }
        let mut phys: Vec<PhysFunctor> = Vec::new();
        let mut laws: Vec<LawFunctor> = Vec::new();
        for m in &self.materials {
            let p = match m.kind() {
                MaterialKind::Frict => PhysFunctor::Frict,
                MaterialKind::RolFrict => PhysFunctor::RolFrict,
                MaterialKind::Superquadrics => PhysFunctor::Superquadrics,
                MaterialKind::PolySuperellipsoid => PhysFunctor::PolySuperellipsoid,
                MaterialKind::GjkParticle => PhysFunctor::GjkParticle,
                MaterialKind::Superellipse => PhysFunctor::Superellipse,
                MaterialKind::Superquadrics2 => {
                    PhysFunctor::HertzMindlin(HertzFamily::Superquadrics, Default::default())
                }
                MaterialKind::PolySuperellipsoid2 => {
                    PhysFunctor::HertzMindlin(HertzFamily::PolySuperellipsoid, Default::default())
                }
                MaterialKind::GjkParticle2 => PhysFunctor::HertzMindlin(HertzFamily::GjkParticle, Default::default()),
                MaterialKind::Superellipse2 => PhysFunctor::HertzMindlin(HertzFamily::Superellipse, Default::default()),
            };
            if !phys.contains(&p) {
                phys.push(p);
            }
            let law = match m.kind() {
                MaterialKind::Frict => LawFunctor::CundallStrack,
                MaterialKind::RolFrict => LawFunctor::RollingResistance { use_rolling_resistance: false },
                MaterialKind::Superquadrics => LawFunctor::Superquadrics,
                MaterialKind::PolySuperellipsoid => LawFunctor::PolySuperellipsoid,
                MaterialKind::GjkParticle => LawFunctor::GjkParticle,
                MaterialKind::Superellipse => LawFunctor::Superellipse,
                MaterialKind::Superquadrics2 => LawFunctor::Superquadrics2,
                MaterialKind::PolySuperellipsoid2 => LawFunctor::PolySuperellipsoid2,
                MaterialKind::GjkParticle2 => LawFunctor::GjkParticle2,
                MaterialKind::Superellipse2 => LawFunctor::Superellipse2,
            };
            if !laws.iter().any(|l: &LawFunctor| l.is_hertz() == law.is_hertz()) {
                laws.push(law);
            }
        }
        let bounds = ShapeKind::ALL.into_iter().map(BoundFunctor).collect();
        self.engines.clear();
        self.add_engine(Engine::ForceResetter);
        self.add_engine(Engine::Collider(InsertionSortCollider::new(bounds, -0.5)));
        self.add_engine(Engine::InteractionLoop(InteractionLoop::new(GeomFunctor::ALL.to_vec(), phys, laws)));
        self.add_engine(Engine::Newton(NewtonIntegrator::new(damping, gravity)));
        Ok(())
    }
}

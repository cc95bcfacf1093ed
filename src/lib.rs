//! # sudodem
//!
//! A discrete element method (DEM) engine for granular materials, implementing the system of
//! the SudoDEM paper (Zhao & Zhao, Comput. Phys. Commun. 2021). The core is generic over the
//! dimension ([`math::D2`], [`math::D3`]); the Python bindings (cargo feature `python`) mirror
//! SudoDEM's scripting interface.
//!
//! One time step (see [`scene::Scene::step`]): reset forces → broad phase
//! ([`collider::InsertionSortCollider`]) → narrow phase, contact physics and law
//! ([`engine::InteractionLoop`]) → deterministic force assembly → integration
//! ([`engine::NewtonIntegrator`]) → periodic engines.

pub mod body;
pub mod bounding_volume;
pub mod checkpoint;
pub mod collider;
pub mod contact;
pub mod engine;
pub mod error;
pub mod interaction;
pub mod law;
pub mod material;
pub mod math;
pub mod parallel;
pub mod scene;
pub mod shape;
pub mod utils;
pub mod vtk;

#[cfg(feature = "python")]
pub mod python;

/// The names most programs need.
pub mod prelude {
    pub use crate::body::{Body, State};
    pub use crate::contact::Algorithm;
    pub use crate::engine::{Engine, InsertionSortCollider, InteractionLoop, NewtonIntegrator, PeriodicSchedule};
    pub use crate::error::SimError;
    pub use crate::law::{GeomFunctor, LawFunctor, PhysFunctor};
    pub use crate::material::{FrictMat, KnKsMat, Material, RolFrictMat};
    pub use crate::math::{Dim, Linear, Quat, Real, Vec2, Vec3, D2, D3};
    pub use crate::scene::Scene;
    pub use crate::shape::{
        ContactClass, PolySuperellipsoid, Shape2, Shape3, ShapeGeometry, ShapeKind, ShapeSet, Solid, Sphere,
        Superellipsoid, SupportMap, Wall,
    };
}

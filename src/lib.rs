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
//!
//! Shapes implement the traits of [`shape::traits`] ([`shape::ShapeGeometry`],
//! [`shape::SupportMap`], [`shape::Solid`]); the contact dispatcher ([`contact::pair_algorithm`])
//! picks the narrow phase from the two shapes' [`shape::ContactClass`]es.
//!
//! ```
//! use sudodem::collider::BoundFunctor;
//! use sudodem::law::{GeomFunctor, LawFunctor, PhysFunctor};
//! use sudodem::prelude::*;
//!
//! // A capsule lying on the floor comes to rest on its side.
//! let mut s: Scene<D3> = Scene::new();
//! let frict = FrictMat { friction_angle: 0.5, density: 1000.0, ..Default::default() };
//! let mat = s.add_material(Material::GjkParticle(KnKsMat { frict, kn: 1e4, ks: 7e3 })).unwrap();
//! s.add_body(sudodem::utils::wall3(0.0, 2, 1, mat).unwrap()).unwrap();
//! let capsule = Shape3::from(sudodem::shape::Capsule::new(0.01, 0.03).unwrap());
//! let lying = Quat::from_euler_angles(std::f64::consts::FRAC_PI_2, 0.0, 0.0);
//! let b = sudodem::utils::superquadric(&s, capsule, Vec3::new(0.0, 0.0, 0.0105), lying, mat, 1.0).unwrap();
//! let id = s.add_body(b).unwrap();
//! s.add_engine(Engine::ForceResetter);
//! s.add_engine(Engine::Collider(InsertionSortCollider::new(
//!     vec![BoundFunctor(ShapeKind::Capsule), BoundFunctor(ShapeKind::Wall)],
//!     -0.5,
//! )));
//! s.add_engine(Engine::InteractionLoop(InteractionLoop::new(
//!     vec![GeomFunctor::WallGjkParticle],
//!     vec![PhysFunctor::GjkParticle],
//!     vec![LawFunctor::GjkParticle],
//! )));
//! s.add_engine(Engine::Newton(NewtonIntegrator::new(0.3, [0.0, 0.0, -9.81])));
//! s.dt = 1e-5;
//! s.run(40_000).unwrap();
//! let st = &s.body(id).unwrap().state;
//! let sag = st.mass * 9.81 / 1e4; // the static overlap m g / kn
//! assert!((st.pos.z - (0.01 - sag)).abs() < 1e-6, "z = {}", st.pos.z);
//! ```

// `!(x > 0.0)` is how this crate rejects NaN along with non-positive values: on purpose.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
#![warn(missing_docs)]

pub mod body;
pub mod bounding_volume;
pub mod build;
pub mod cell;
pub mod checkpoint;
pub mod clump;
pub mod collider;
pub mod contact;
pub mod diagnostics;
pub mod engine;
pub mod error;
pub mod fem;
pub mod forces;
pub mod interaction;
pub mod kinematics;
pub mod law;
pub mod material;
pub mod math;
pub mod measure;
pub mod parallel;
pub mod progress;
pub mod scene;
pub mod shape;
pub mod space;
pub mod state;
pub mod utils;
pub mod vtk;

#[cfg(feature = "python")]
pub mod python;

/// The names most programs need.
pub mod prelude {
    pub use crate::body::{Body, BodyId, State};
    pub use crate::contact::Algorithm;
    pub use crate::engine::{
        CompressionEngine, Engine, InsertionSortCollider, InteractionLoop, NewtonIntegrator, PeriodicSchedule,
    };
    pub use crate::error::SimError;
    pub use crate::kinematics::Kinematics;
    pub use crate::law::{GeomFunctor, LawFunctor, PhysFunctor};
    pub use crate::material::{FrictMat, KnKsMat, Material, RolFrictMat};
    pub use crate::math::{Dim, Linear, Quat, Real, Vec2, Vec3, D2, D3};
    pub use crate::scene::Scene;
    pub use crate::shape::{
        ContactClass, PolySuperellipsoid, Shape2, Shape3, ShapeGeometry, ShapeKind, ShapeSet, Solid, Sphere,
        Superellipsoid, SupportMap, Wall,
    };
    pub use crate::space::Space;
}

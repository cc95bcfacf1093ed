//! Engines written in Rust: a function run on the [`StepContext`] when its schedule is due — what
//! a `PyRunner` is for a Python script.

use super::{PeriodicSchedule, StepContext};
use crate::error::SimError;
use crate::space::Space;
use serde::{Deserialize, Serialize};
use std::any::Any;
use std::sync::{Arc, Mutex};

/// The function of a [`CustomEngine`] for dimension `D`.
type CustomFn<D> = Mutex<Box<dyn for<'a> FnMut(&mut StepContext<'a, D>) -> Result<(), SimError> + Send>>;

/// A Rust function run as an engine. A checkpoint keeps its name and schedule but not the
/// function: after loading, give it one again with [`CustomEngine::set_function`] (running it
/// without one is an error naming the engine).
#[derive(Clone)]
pub struct CustomEngine {
    /// Name (for display and error messages).
    pub name: String,
    /// When it runs.
    pub schedule: PeriodicSchedule,
    f: Option<Arc<dyn Any + Send + Sync>>,
}

impl CustomEngine {
    /// An engine running `f` on the step context when `schedule` is due, in scenes of
    /// dimension `D`.
    pub fn new<D: Space>(
        name: impl Into<String>,
        schedule: PeriodicSchedule,
        f: impl for<'a> FnMut(&mut StepContext<'a, D>) -> Result<(), SimError> + Send + 'static,
    ) -> Self {
        let mut e = CustomEngine { name: name.into(), schedule, f: None };
        e.set_function(f);
        e
    }
    /// Give the engine its function (after loading a checkpoint, or to replace it).
    pub fn set_function<D: Space>(
        &mut self,
        f: impl for<'a> FnMut(&mut StepContext<'a, D>) -> Result<(), SimError> + Send + 'static,
    ) {
        let b: CustomFn<D> = Mutex::new(Box::new(f));
        self.f = Some(Arc::new(b));
    }
    /// Whether the engine has a function for dimension `D`.
    pub fn has_function<D: Space>(&self) -> bool {
        self.f.as_ref().is_some_and(|a| a.downcast_ref::<CustomFn<D>>().is_some())
    }
    /// Run the function on `ctx`.
    pub fn run<D: Space>(&self, ctx: &mut StepContext<'_, D>) -> Result<(), SimError> {
        let f = self.f.as_ref().and_then(|a| a.downcast_ref::<CustomFn<D>>()).ok_or_else(|| {
            SimError::Invalid(format!(
                "custom engine '{}' has no function for a {} scene (a checkpoint keeps only its name and \
                 schedule: set it again with CustomEngine::set_function)",
                self.name,
                D::NAME
            ))
        })?;
        let mut g =
            f.lock().map_err(|_| SimError::Invalid(format!("custom engine '{}' panicked earlier", self.name)))?;
        (g)(ctx)
    }
}

impl std::fmt::Debug for CustomEngine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CustomEngine")
            .field("name", &self.name)
            .field("schedule", &self.schedule)
            .field("has_function", &self.f.is_some())
            .finish()
    }
}

/// What a checkpoint keeps of a [`CustomEngine`].
#[derive(Serialize, Deserialize)]
struct CustomEngineRecord {
    name: String,
    schedule: PeriodicSchedule,
}

impl Serialize for CustomEngine {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        CustomEngineRecord { name: self.name.clone(), schedule: self.schedule.clone() }.serialize(s)
    }
}

impl<'de> Deserialize<'de> for CustomEngine {
    fn deserialize<De: serde::Deserializer<'de>>(d: De) -> Result<Self, De::Error> {
        let r = CustomEngineRecord::deserialize(d)?;
        Ok(CustomEngine { name: r.name, schedule: r.schedule, f: None })
    }
}

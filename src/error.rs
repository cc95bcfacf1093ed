//! Errors raised by the engine (turned into Python `ValueError`/`TypeError` by the bindings).

use thiserror::Error;

/// Everything that can go wrong while setting up or running a scene.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SimError {
    /// An argument outside its allowed range: names the argument and the range.
    #[error("{name} = {value} is out of range: {allowed}")]
    OutOfRange {
        /// The argument's name.
        name: String,
        /// Its value, as text.
        value: String,
        /// The allowed range, in words.
        allowed: String,
    },
    /// A pair of shapes occurs in the scene but no geometry functor handles it.
    #[error("no Ig2 functor for the shape pair ({0}, {1}) of bodies #{2} and #{3}: add {4} to the InteractionLoop")]
    MissingGeomFunctor(String, String, usize, usize, String),
    /// A pair of materials occurs in a contact but no physics functor handles it.
    #[error("no Ip2 functor for the material pair ({0}, {1}) of bodies #{2} and #{3}: add {4} to the InteractionLoop")]
    MissingPhysFunctor(String, String, usize, usize, String),
    /// A contact physics occurs but no law handles it.
    #[error(
        "no Law2 functor for the contacts (e.g. of bodies #{0} and #{1}): add a law such as {2} to the InteractionLoop"
    )]
    MissingLaw(usize, usize, String),
    /// A body's shape has no bounding functor in the collider.
    #[error("body #{0} has shape {1} but the collider has no {2} functor")]
    MissingBoundFunctor(usize, String, String),
    /// A referenced object does not exist.
    #[error("{0}")]
    NotFound(String),
    /// A value became NaN or infinite during the run.
    #[error("{0}")]
    NonFinite(String),
    /// Anything else the user set up inconsistently.
    #[error("{0}")]
    Invalid(String),
}

impl SimError {
    /// Shorthand for [`SimError::OutOfRange`].
    pub fn range(name: &str, value: impl std::fmt::Display, allowed: &str) -> Self {
        SimError::OutOfRange { name: name.into(), value: value.to_string(), allowed: allowed.into() }
    }
}

/// Check that a number is finite and strictly positive.
pub fn check_positive(name: &str, x: f64) -> Result<(), SimError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(SimError::range(name, x, "must be a finite number > 0"))
    }
}

/// Check that a number is finite and not negative.
pub fn check_nonneg(name: &str, x: f64) -> Result<(), SimError> {
    if x.is_finite() && x >= 0.0 {
        Ok(())
    } else {
        Err(SimError::range(name, x, "must be a finite number >= 0"))
    }
}

/// Check that a number is finite.
pub fn check_finite(name: &str, x: f64) -> Result<(), SimError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(SimError::range(name, x, "must be finite (not NaN or infinite)"))
    }
}

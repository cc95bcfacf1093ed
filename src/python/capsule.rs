//! Capsules from Python (an extension: not a SudoDEM shape): the shape view and the constructor
//! behind `utils.capsule`.

use super::body::{finish_body, BodyInner, PyBody};
use super::constructors::mat_density;
use super::handle::sim_err;
use super::superquadrics::body3;
use super::values::{extract_arr, extract_quat, Vector3};
use crate::body::State;
use crate::math::{Quat, Vec3, D3};
use crate::shape::{Capsule, Shape3, Solid};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;

/// Capsule shape (view on a body): the segment of half-length `halfLength` along the body's
/// `z` axis swept by a ball of `radius`.
#[pyclass(name = "Capsule", module = "sudodem._core")]
pub struct PyCapsule {
    /// The body.
    pub body: Py<PyBody>,
}

impl PyCapsule {
    fn with<R>(&self, py: Python<'_>, f: impl FnOnce(&Capsule, &State<D3>) -> PyResult<R>) -> PyResult<R> {
        let (sh, st) = body3(&self.body.borrow(py), py)?;
        match &sh {
            Shape3::Capsule(c) => f(c, &st),
            _ => Err(PyTypeError::new_err("not a capsule")),
        }
    }
}

#[pymethods]
impl PyCapsule {
    /// Radius of the swept ball.
    #[getter]
    fn radius(&self, py: Python<'_>) -> PyResult<f64> {
        self.with(py, |c, _| Ok(c.radius()))
    }
    /// Half-length of the axis segment.
    #[getter(halfLength)]
    fn half_length(&self, py: Python<'_>) -> PyResult<f64> {
        self.with(py, |c, _| Ok(c.half_length()))
    }
    /// Volume `2πr²h + 4/3 πr³`.
    #[getter]
    fn volume(&self, py: Python<'_>) -> PyResult<f64> {
        self.with(py, |c, _| Ok(c.volume()))
    }
    /// The axis (unit vector along the segment) in the world.
    #[getter]
    fn axis(&self, py: Python<'_>) -> PyResult<Vector3> {
        self.with(py, |_, st| Ok(Vector3::from_arr((st.ori * Vec3::z()).into())))
    }
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        self.with(py, |c, _| Ok(format!("<Capsule radius={} halfLength={}>", c.radius(), c.half_length())))
    }
}

/// A capsule body at `center` (its centre) with `radius` and `half_length`; `orientation` turns
/// its `z` axis. Mass = density × volume, principal inertia in closed form.
#[pyfunction]
#[pyo3(signature = (center, radius, half_length, material, orientation = None, dynamic = None, fixed = false, mask = 1, color = None))]
#[allow(clippy::too_many_arguments)]
pub fn _capsule(
    py: Python<'_>,
    center: &Bound<'_, PyAny>,
    radius: f64,
    half_length: f64,
    material: &Bound<'_, PyAny>,
    orientation: Option<&Bound<'_, PyAny>>,
    dynamic: Option<bool>,
    fixed: bool,
    mask: i32,
    color: Option<(f64, f64, f64)>,
) -> PyResult<PyBody> {
    let c = Capsule::new(radius, half_length).map_err(sim_err)?;
    let pos = Vec3::from(extract_arr::<3>(center, "center")?);
    let q: Quat = match orientation {
        Some(o) => extract_quat(o, "orientation")?,
        None => Quat::identity(),
    };
    let rho = mat_density(py, material)?;
    let mut b = crate::utils::solid_body(Shape3::from(c), pos, q, rho, 1.0).map_err(sim_err)?;
    finish_body(&mut b, dynamic, fixed, mask, color)?;
    Ok(PyBody { inner: std::sync::Mutex::new(BodyInner::Own3(b, Some(material.clone().unbind()))) })
}

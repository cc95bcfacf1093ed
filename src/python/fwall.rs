//! Finite 2D walls from Python: SudoDEM2D's `Fwall` view and the constructor behind
//! `utils.fwall(vertex1, vertex2, ...)`.

use super::body::{body_do, finish_body, BodyInner, PyBody};
use super::handle::{sim_err, AnyScene};
use super::values::{extract_arr, Vector2};
use crate::body::{Body, State};
use crate::math::{Vec2, D2, D3};
use crate::shape::{Fwall, Shape2};
use pyo3::exceptions::{PyIndexError, PyTypeError};
use pyo3::prelude::*;

/// Finite segment wall (view on a 2D body): `vertex1`, `vertex2` (world), `normal` (the segment
/// direction turned by +90°, read-only). It interacts on both sides.
#[pyclass(name = "Fwall", module = "sudodem._core")]
pub struct PyFwall {
    /// The body.
    pub body: Py<PyBody>,
}

trait As2 {
    fn fwall(&self) -> Option<(Fwall, State<D2>)>;
}
impl As2 for Body<D2> {
    fn fwall(&self) -> Option<(Fwall, State<D2>)> {
        match &self.shape {
            Shape2::Fwall(f) => Some((f.clone(), self.state.clone())),
            _ => None,
        }
    }
}
impl As2 for Body<D3> {
    fn fwall(&self) -> Option<(Fwall, State<D2>)> {
        None
    }
}

impl PyFwall {
    fn get(&self, py: Python<'_>) -> PyResult<(Fwall, State<D2>)> {
        let b = self.body.borrow(py);
        body_do!(b, py, body, D => As2::fwall(&*body).ok_or_else(|| PyTypeError::new_err("not a finite wall")))
    }
}

#[pymethods]
impl PyFwall {
    /// First vertex (world).
    #[getter]
    fn vertex1(&self, py: Python<'_>) -> PyResult<Vector2> {
        let (f, st) = self.get(py)?;
        let v = f.vertices(&st.pos, &st.ori)[0];
        Ok(Vector2::from_arr([v.x, v.y]))
    }
    /// Second vertex (world).
    #[getter]
    fn vertex2(&self, py: Python<'_>) -> PyResult<Vector2> {
        let (f, st) = self.get(py)?;
        let v = f.vertices(&st.pos, &st.ori)[1];
        Ok(Vector2::from_arr([v.x, v.y]))
    }
    /// Unit normal: `vertex2 − vertex1` turned by +90°.
    #[getter]
    fn normal(&self, py: Python<'_>) -> PyResult<Vector2> {
        let (f, st) = self.get(py)?;
        let n = f.normal(&st.ori);
        Ok(Vector2::from_arr([n.x, n.y]))
    }
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let (f, st) = self.get(py)?;
        let [a, b] = f.vertices(&st.pos, &st.ori);
        Ok(format!("<Fwall ({}, {}) -> ({}, {})>", a.x, a.y, b.x, b.y))
    }
}

/// A finite wall body from `vertex1` to `vertex2` (fixed unless `fixed=False` and `dynamic`).
#[pyfunction]
#[pyo3(signature = (vertex1, vertex2, material, dynamic = None, fixed = true, mask = 1, color = None))]
pub fn _fwall(
    vertex1: &Bound<'_, PyAny>,
    vertex2: &Bound<'_, PyAny>,
    material: &Bound<'_, PyAny>,
    dynamic: Option<bool>,
    fixed: bool,
    mask: i32,
    color: Option<(f64, f64, f64)>,
) -> PyResult<PyBody> {
    let v1 = Vec2::from(extract_arr::<2>(vertex1, "vertex1")?);
    let v2 = Vec2::from(extract_arr::<2>(vertex2, "vertex2")?);
    let (f, mid) = Fwall::new(v1, v2).map_err(sim_err)?;
    let st = State::<D2> { pos: mid, ..Default::default() };
    let mut b = Body::new(Shape2::Fwall(f), 0, st);
    finish_body(&mut b, dynamic.or(Some(false)), fixed, mask, color)?;
    Ok(PyBody { inner: std::sync::Mutex::new(BodyInner::Own2(b, Some(material.clone().unbind()))) })
}
